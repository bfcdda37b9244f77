"""Dijkstra and A* over the paper's dual grid, with moves that cost their length.

The flood fill counts *moves*: every face move costs 1 and the fill numbers
every state nearer than the goal, in every direction.  Here the same graph
(the two elbow matrices of :func:`~scara_lib.planners.dual_grid.dual_grid`:
the same free states, the same crossover band, the same start and goal
states) is searched with a priority queue (:mod:`scara_lib.search.heap`):

- **moves** inside a matrix: the neighbours of ``connectivity`` 1 (the six face
  moves), 2 (18, with the edge diagonals) or 3 (all 26, the default) — the
  convention of :func:`scara_lib.flood_fill`; a move of ``k_xy`` unit steps along
  x/y and ``k_z`` along z costs the distance between the two cell centres,
  ``sqrt(k_xy·relation² + k_z·dz²)`` metres, or 1 with ``costs="unit"``;
- **elbow changes**: the same cell in the other matrix, where the band links
  them; cost ``switch_cost`` (default 0, as the paper gives the partner the same value);
- **A***'s heuristic ``H``: the straight-line distance from a cell's centre to
  the goal cell's centre (``costs="unit"``: the fewest moves the grid needs).
  Every move costs at least the drop of ``H`` along it (the triangle
  inequality), an elbow change keeps the cell: ``H`` is *consistent*, which A*
  with a closed list needs to return a path of the same optimal cost as
  Dijkstra (an *admissible* ``H``, one that never overestimates, is not enough
  once a closed state is never reopened).

The cost is the search's own measure, the grid's: the start and goal states
count from their cells' centres (the path itself begins at the start
configuration and ends at the goal's).

Collision checks of the moves: in the paper's model a move is allowed when
its *end state* is free (a diagonal too: the motion between two cells is not
checked, as the paper does not check the face moves either).  With
``safe=True`` the face moves and elbow changes are those of the safe masks
(:func:`scara_lib.plan` with ``safe=True`` has the same graph) and a diagonal
move is certified, as :func:`~scara_lib.verify_motion` would, when the search first
expands a state near it (:func:`~scara_lib.collision.motion.certify_pairs`: every move out
of a block of 8 x 8 x 8 cells in one batch; a move and its reverse once).

A goal that is cut off makes the search expand every state it can reach.  When
no goal state can be reached even with every move between two free states
allowed (a breadth-first test from both ends, a few milliseconds), those states
are found level by level on whole arrays instead, each by one allowed move: the
same states, the same counts, without the priority queue.

Examples
--------
>>> from scara_lib import load_robot, load_scene, plan
>>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
>>> a = plan_metric(robot, scene)
>>> d = plan_metric(robot, scene, method="dijkstra")
>>> a.reached, abs(a.cost - d.cost) < 1e-9, a.n_expanded < d.n_expanded
(True, True, True)
>>> unit = plan_metric(robot, scene, connectivity=1, costs="unit")
>>> unit.iterations == plan(robot, scene).iterations
True
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .. import _checks, budget
from ..collision.motion import certify_pairs
from ..data import Scene
from ..grid import Workspace, WorkspaceGrid, moves_of
from ..kinematics import Scara
from ..search import flat, heap_search, path_of
from ..search.heap import HeapResult
from .dual_grid import DualGrid, dual_grid
from .result import PathResult, Unreached, as_waypoints, empty_path, finish, unreached_reason

__all__ = ["MetricPlanResult", "plan_metric"]


@dataclass(frozen=True, eq=False, kw_only=True)
class MetricPlanResult(PathResult):
    """The outcome of :func:`plan_metric`: a :class:`~scara_lib.planners.result.PathResult` and the search's own.

    Attributes (besides those of every result)
    ------------------------------------------
    waypoints : ndarray (N, 4) int
        ``(f, c, h, T)``, start first.
    cost : float
        The search's cost of the path (module docstring): metres (``"euclidean"``)
        or moves (``"unit"``), plus ``switch_cost`` per elbow change; NaN when not reached.
    expanded : ndarray of bool, (2, F, C, H)
        The states the search expanded.
    free : ndarray of bool, (2, F, C, H)
    cross : ndarray of bool, (F, C, H)
    workspace : Workspace
    method : str
        "astar" or "dijkstra".
    connectivity : int
        1, 2 or 3 (6, 18 or 26 neighbours).
    costs : str
        "euclidean" or "unit".
    switch_cost : float
    edge_checks : int
        Safe mode: diagonal moves certified during the search (a block of cells at a
        time, so also moves out of states the search never expands; a move and its
        reverse once).  For a goal cut off even from the free states, the moves
        certified to find the reachable states level by level (far fewer).
    """

    cost: float
    expanded: np.ndarray
    free: np.ndarray
    cross: np.ndarray
    workspace: Workspace
    method: str
    connectivity: int
    costs: str
    switch_cost: float = 0.0
    edge_checks: int = 0

    _arrays = PathResult._arrays + ("expanded", "free", "cross")

    @property
    def grid(self) -> WorkspaceGrid:
        return self.workspace.grid

    @property
    def label(self) -> str:
        """E.g. ``"A* (26 neighbours, euclidean costs)"``."""
        name = {"astar": "A*", "dijkstra": "Dijkstra"}[self.method]
        n = (6, 18, 26)[self.connectivity - 1]
        return f"{name} ({n} neighbours, {self.costs} costs{', safe' if self.safe else ''})"

    def _summary_extra(self) -> str:
        unit = " m" if self.costs == "euclidean" else ""
        return f", cost {self.cost:.3f}{unit}, {self.n_expanded} states expanded"

    def summary(self) -> str:
        return f"{self.label}: {super().summary()}"


class _BlockMoves:
    """The moves out of an expanded state that may be taken (the heap search's ``allowed``).

    Face moves: the dual grid's ``edges`` (safe mode, the seam).  Other moves:
    certified in safe mode; never across the θ1 seam.  The verdicts are the same as
    one :func:`~scara_lib.collision.certify_segments` per expanded state would give
    (the same samples, motion by motion), but they are decided for a whole block
    of ``BLOCK``³ cells the first time the search expands a state in it: a search
    expands its states in patches, and one batch of a thousand motions costs about
    what a batch of twenty does.  A move and its reverse are one straight segment,
    decided once, in the block first decided (the same samples, taken from the
    other end: equal up to rounding)."""

    BLOCK = 8

    def __init__(self, robot, dg: DualGrid, moves, fg):
        self.robot, self.dg, self.moves, self.fg = robot, dg, np.asarray(moves), fg
        self.blocks = {}
        self.rows = {}                   # the same verdicts as bytes, one row of M per cell: cheap to index
        self.checked = 0
        self.Pn, (_, self.Cp, self.Hp) = fg.Pn, fg.padded        # plain integers, read once (Pn is a property)
        self.reverse = np.array([int(np.flatnonzero((self.moves == -v).all(axis=1))[0]) for v in self.moves])
        b = self.BLOCK
        self.in_block = np.argwhere(np.ones((b, b, b), bool))                      # (b³, 3) the cells of a block
        self.move_lin = self.moves @ np.array([b * b, b, 1])                        # a move's change of cell number

    def __call__(self, s):
        """The verdicts of the M moves out of flat state ``s``: a row of bytes, 1 where allowed."""
        # the flat state's (k, f, c, h) in plain integers: fg.unflat costs 40 µs a call here
        k, p = divmod(s, self.Pn)
        f, r = divmod(p, self.Cp * self.Hp)
        c, h = divmod(r, self.Hp)
        f, c, h = f - 1, c - 1, h - 1
        b = self.BLOCK
        key = (k, f // b, c // b, h // b)
        rows = self.rows.get(key)
        if rows is None:
            out = self.blocks[key] = self._block(*key)
            M = out.shape[-1]
            buf = out.tobytes()
            rows = self.rows[key] = [buf[i:i + M] for i in range(0, len(buf), M)]
        return rows[((f % b) * b + c % b) * b + h % b]

    def _block(self, k, bf, bc, bh):
        """Verdicts (BLOCK, BLOCK, BLOCK, M) of every move out of the block's free states
        into a free state (the others are never asked for)."""
        dg, moves, b = self.dg, self.moves, self.BLOCK
        shape = np.array(dg.grid.shape)
        out = np.zeros((b, b, b, len(moves)), dtype=bool)
        lo = np.array([bf, bc, bh]) * b
        cells = lo + self.in_block
        cells = cells[(cells < shape).all(axis=1)]
        cells = cells[dg.free[(k,) + tuple(cells.T)]]                               # (P, 3)
        if not len(cells):
            return out
        at = cells - lo
        if dg.edges is not None:                         # the face moves: the masks' (safe mode, the seam)
            out[..., :6][tuple(at.T)] = dg.edges[(k, slice(0, 6)) + tuple(cells.T)]               # (P, 6)
        # the moves into free states, looked up in the flat graph (its padding is never free, so a
        # move off the grid needs no bounds test): (P, M)
        flat_cells = k * self.Pn + ((cells[:, 0] + 1) * self.Cp + cells[:, 1] + 1) * self.Hp + cells[:, 2] + 1
        ask = self.fg.allowed[flat_cells[:, None] + self.fg.steps[None]]
        if dg.edges is not None:
            ask[:, :6] = False
        r, j = np.nonzero(ask)
        if not r.size:
            return out
        tgt = cells[r] + moves[j]
        tb = tgt // b
        inside = (tb == (bf, bc, bh)).all(axis=1)
        verdict = np.zeros(len(r), dtype=bool)
        # the reverse of a move into a block already decided: its verdict there
        reused = np.zeros(len(r), dtype=bool)
        out_idx = np.flatnonzero(~inside)
        code = (tb[out_idx] - (bf, bc, bh) + 1) @ np.array([9, 3, 1])       # which of the 26 neighbour blocks
        for c in np.unique(code):
            other = self.blocks.get((k, bf + c // 9 - 1, bc + c // 3 % 3 - 1, bh + c % 3 - 1))
            if other is not None:
                sel = out_idx[code == c]
                verdict[sel] = other[tuple((tgt[sel] % b).T) + (self.reverse[j[sel]],)]
                reused[sel] = True
        # inside the block: the move from the lower cell number; its reverse is copied below
        copied = inside & (self.move_lin[j] < 0)         # the target's cell number below the source's
        todo = ~reused & ~copied
        kk = np.full((int(todo.sum()), 1), k)
        verdict[todo], checked = _move_verdicts(self.robot, dg, np.hstack([kk, cells[r[todo]]]),
                                                np.hstack([kk, tgt[todo]]), j[todo])
        self.checked += checked
        out[tuple(at[r].T) + (j,)] = verdict
        cp = np.flatnonzero(copied)
        out[tuple(at[r[cp]].T) + (j[cp],)] = out[tuple((tgt[cp] - lo).T) + (self.reverse[j[cp]],)]
        return out


def _move_verdicts(robot, dg: DualGrid, a, b, j):
    """The verdicts (P,) of moves ``j`` (P,) from states ``a`` to ``b`` ((P, 4) rows ``(k, f, c, h)``),
    none of them a face move the masks decide: never across the θ1 seam; in safe mode the other moves
    (``j >= 6``) certified.  Returns ``(verdicts, number certified)``."""
    q_a, q_b = dg.joints_of(a), dg.joints_of(b)
    verdict = ~(np.abs(q_b[:, 0] - q_a[:, 0]) > math.pi)
    if not dg.safe:
        return verdict, 0
    cert = verdict & (j >= 6)
    verdict[cert] = certify_pairs(robot, dg.workspace.boxes, q_a[cert], q_b[cert], dg.clearance[tuple(a[cert].T)],
                                  dg.clearance[tuple(b[cert].T)], margin=dg.margin, tolerance=dg.tolerance)
    return verdict, int(cert.sum())


def _component(fg, decide=None):
    """The states reachable from the start, level by level (a breadth-first search on whole arrays).

    ``decide(src, j, n)``: which moves ``j`` from flat states ``src`` into the free,
    unvisited states ``n`` may be taken, beyond the flat graph's own (its ``open_moves``
    and elbow changes; None: those alone).  Returns the (K·Pn,) bool mask, or None as
    soon as a goal state is reached (the start itself is not tested: :func:`_cut_off`
    has said it is no goal).  A state is reached by one allowed move: ``decide`` is
    asked for each new state's moves in turn, the next only where the one before was
    refused."""
    free, steps, half, s0 = fg.allowed, fg.steps, fg.Pn, fg.start
    M = len(steps)
    visited = np.zeros(free.size, dtype=bool)
    visited[s0] = True
    frontier = np.array([s0], dtype=np.int64)
    got = np.zeros(free.size, dtype=bool)                 # reached at this level
    while frontier.size:
        src = np.repeat(frontier, M)
        j = np.tile(np.arange(M), frontier.size)
        n = src + steps[j]
        keep = free[n] & ~visited[n]
        if fg.open_moves is not None:
            keep &= fg.open_moves[j, src]
        src, j, n = src[keep], j[keep], n[keep]
        new = []
        if fg.linked is not None:                         # elbow changes: never out of the start itself
            sw = frontier[(frontier != s0) & fg.linked[frontier % half]]
            other = np.where(sw >= half, sw - half, sw + half)
            new.append(other[free[other] & ~visited[other]])
        if decide is None:
            new.append(n)
        else:
            order = np.argsort(n, kind="stable")
            src, j, n = src[order], j[order], n[order]
            first = np.r_[True, n[1:] != n[:-1]] if n.size else np.zeros(0, bool)
            rank = np.arange(n.size) - np.maximum.accumulate(np.where(first, np.arange(n.size), 0))
            for c in new:
                got[c] = True
            for r in range(int(rank.max()) + 1 if n.size else 0):
                sel = np.flatnonzero((rank == r) & ~got[n])
                if sel.size:
                    ok = decide(src[sel], j[sel], n[sel])
                    got[n[sel[ok]]] = True
                    new.append(n[sel[ok]])
        new = np.unique(np.concatenate(new)) if new else np.zeros(0, np.int64)
        got[new] = False
        if fg.goal[new].any():
            return None
        visited[new] = True
        frontier = new
    return visited


def _cut_off(fg) -> bool:
    """True when no goal state can be reached even if every move between two free states were allowed
    (a graph that holds the search's): breadth-first from the start and, backwards, from the goals at
    once, one level of the smaller frontier at a time, until a side runs out (cut off) or the two meet.
    The moves are their own reverses; an elbow change is one too, except that none leaves the start
    (so the goals' side never steps onto the start by one)."""
    free, steps, half = fg.allowed, fg.steps, fg.Pn
    goals = fg.goal_states
    if not goals.size:
        return True
    seen = [np.zeros(free.size, dtype=bool), np.zeros(free.size, dtype=bool)]
    seen[0][fg.start] = True
    seen[1][goals] = True
    if seen[1][fg.start]:
        return False
    front = [np.array([fg.start], dtype=np.int64), goals.astype(np.int64)]
    while front[0].size and front[1].size:
        side = 0 if front[0].size <= front[1].size else 1
        f = front[side]
        n = (f[:, None] + steps[None, :]).reshape(-1)
        if fg.linked is not None:                         # elbow changes, never out of the start itself
            sw = f[fg.linked[f % half]]
            sw = np.where(sw >= half, sw - half, sw + half)
            n = np.concatenate([n, sw[sw != fg.start] if side else sw[f[fg.linked[f % half]] != fg.start]])
        n = np.unique(n[free[n] & ~seen[side][n]])
        if seen[1 - side][n].any():
            return False
        seen[side][n] = True
        front[side] = n
    return True


def _decider(robot, dg: DualGrid, fg):
    """``decide`` of :func:`_component` with :class:`_BlockMoves`'s verdicts (the face moves of the
    masks, then :func:`_move_verdicts`); ``decide.checked`` counts the certified moves."""

    def decide(src, j, n):
        a, b = fg.unflat(src), fg.unflat(n)
        out = np.zeros(len(j), dtype=bool)
        masks = (j < 6) if dg.edges is not None else np.zeros(len(j), dtype=bool)
        if dg.edges is not None:
            out[masks] = dg.edges[(a[masks, 0], j[masks]) + tuple(a[masks, 1:].T)]
        out[~masks], checked = _move_verdicts(robot, dg, a[~masks], b[~masks], j[~masks])
        decide.checked += checked
        return out

    decide.checked = 0
    return decide


def diagonals_cross_seam(dg: DualGrid, moves) -> bool:
    """True when a move other than a face move may join two states whose θ1 differ by more than π:
    columns compared where both hold a free state (θ1 does not depend on h), and the start's and
    the goal's own configurations with their neighbours."""
    t1 = np.where(dg.free.any(axis=-1), dg.ik.theta1, np.nan)              # (2, F, C)
    F, C = t1.shape[1:]
    for df, dc in {(int(m[0]), int(m[1])) for m in moves[6:]} - {(0, 0)}:
        a = t1[:, max(0, -df):F - max(0, df), max(0, -dc):C - max(0, dc)]
        b = t1[:, max(0, df):F - max(0, -df), max(0, dc):C - max(0, -dc)]
        with np.errstate(invalid="ignore"):
            if np.any(np.abs(b - a) > math.pi):
                return True
    shape = np.array(dg.grid.shape)
    g = tuple(int(v) for v in dg.workspace.goal_cell)
    for st in [dg.start_state] + [(k,) + g for k in (0, 1) if dg.goal_ok[k]]:
        q1 = dg.configuration(*st)[0]
        for m in moves[6:]:
            n = np.array(st[1:]) + m
            if np.all(n >= 0) and np.all(n < shape) and dg.free[(st[0],) + tuple(int(v) for v in n)]:
                if abs(dg.configuration(st[0], *(int(v) for v in n))[0] - q1) > math.pi:
                    return True
    return False


def plan_metric(robot: Scara, scene: Scene, *, method: str = "astar", connectivity: int = 3,
                costs: str = "euclidean", switch_cost: float = 0.0, goal=None, start=None,
                crossover_deg: float = 10.0, safe: bool = False, margin: float = 0.0, tolerance: float = 5e-4,
                memory_limit: int | None = budget.DEFAULT_MEMORY_LIMIT,
                allow_robot_mismatch: bool = False) -> MetricPlanResult:
    """Dijkstra or A* from the start configuration to the goal on the dual grid (module docstring).

    Parameters
    ----------
    robot : Scara
    scene : Scene
    method : {"astar", "dijkstra"}
    connectivity : {3, 2, 1}
        Moves inside a matrix: 26, 18 or the 6 face moves (:func:`~scara_lib.grid.moves_of`).
    costs : {"euclidean", "unit"}
        Step cost: the distance between the cell centres (metres), or 1 per move.
    switch_cost : float
        Cost of an elbow change (>= 0, in the unit of ``costs``).
    goal, start, crossover_deg, safe, margin, tolerance, memory_limit, allow_robot_mismatch
        As for :func:`scara_lib.plan`; ``memory_limit`` also counts the search's own
        arrays (:data:`scara_lib.budget.METRIC_SEARCH`).

    Returns
    -------
    MetricPlanResult

    Notes
    -----
    A pure-Python heap search: about a second per 10⁵ expanded states; fine for the
    teaching grids (2 cm cells), slow at 5 mm.  A goal cut off even from the free
    states is answered without it (module docstring).
    """
    if not isinstance(method, str) or method not in ("astar", "dijkstra"):
        raise _checks.InputError(f"method must be 'astar' or 'dijkstra', got {_checks.show(method)}")
    if not isinstance(costs, str) or costs not in ("euclidean", "unit"):
        raise _checks.InputError(f"costs must be 'euclidean' or 'unit', got {_checks.show(costs)}")
    moves = moves_of(connectivity)
    switch_cost = _checks.real(switch_cost, "switch_cost", nonneg=True)
    dg = dual_grid(robot, scene, goal=goal, start=start, crossover_deg=crossover_deg, safe=safe, margin=margin,
                   tolerance=tolerance, memory_limit=memory_limit, allow_robot_mismatch=allow_robot_mismatch,
                   extra_bytes_per_cell=budget.METRIC_SEARCH)
    ws, grid = dg.workspace, dg.grid
    t2 = time.perf_counter()
    graph = dg.graph(moves)
    fg = flat(graph)
    common = dict(workspace=ws, method=method, connectivity=int(_checks.integer(connectivity, "connectivity")),
                  costs=costs, switch_cost=float(switch_cost), safe=dg.safe, margin=dg.margin, tolerance=dg.tolerance,
                  free=dg.free, cross=dg.cross, goal=tuple(ws.goal))
    if dg.problem is not None and dg.problem[0] is Unreached.START_BELOW_MARGIN:
        code, detail = dg.problem
        return MetricPlanResult(reached=False, reason=unreached_reason(code, safe=dg.safe, margin=dg.margin,
                                                                         detail=detail),
                                reason_code=code, **empty_path(4), cost=math.nan, n_reached=1, n_expanded=0,
                                expanded=np.zeros(dg.free.shape, bool), **common,
                                timings={**dg.timings, "search": 0.0, "backtrack": 0.0, "verify": 0.0})
    scale = np.array([grid.relation, grid.relation, grid.dz])
    unit = costs == "unit"
    w = np.ones(len(moves)) if unit else np.sqrt(((moves * scale) ** 2).sum(axis=1))
    h = None
    if method == "astar":
        # per axis the padded cells' distance to the goal cell, combined by broadcasting: one
        # (F, C, H) array, not the (3, F, C, H) ones of np.indices (about 1 GB at 5 mm cells)
        df, dc, dh = (np.abs(np.arange(n, dtype=np.float64) - (g + 1)).reshape(shape)
                      for n, g, shape in zip(fg.padded, np.asarray(ws.goal_cell, float),
                                             ((-1, 1, 1), (1, -1, 1), (1, 1, -1))))
        if not unit:
            h = (df * scale[0]) ** 2 + (dc * scale[1]) ** 2 + (dh * scale[2]) ** 2
            np.sqrt(h, out=h)
        elif common["connectivity"] == 1:
            h = df + dc + dh
        elif common["connectivity"] == 3:
            h = np.maximum(np.maximum(df, dc), dh)
        else:
            h = np.maximum(np.maximum(np.maximum(df, dc), dh), np.ceil((df + dc + dh) / 2))
        h = h.reshape(-1)
    # the paper's model without a θ1 seam needs no check beyond the free states (a diagonal can
    # cross the seam where no face move does: the two columns of a corner straddle it)
    lazy = _BlockMoves(robot, dg, moves, fg) if len(moves) > 6 and (
        dg.safe or dg.edges is not None or diagonals_cross_seam(dg, moves)) else None
    # a goal cut off even where every move into a free state were allowed is cut off: the search would
    # expand every state it can reach, one by one; the same states, level by level on whole arrays
    out = None
    # (the heap search never reaches a state whose cost would overflow to inf: with costs that high,
    # it is the one to ask)
    if _cut_off(fg) and (switch_cost + float(w.max())) * fg.allowed.size < 1e300:
        decide = _decider(robot, dg, fg) if lazy is not None else None
        closed = _component(fg, decide)            # never None: no goal is reachable even with every move
        count = int(closed.sum())
        out = HeapResult(goal_state=None, cost=math.nan, n_expanded=count, n_reached=count, closed=closed,
                         parent=np.zeros(0, dtype=np.int64))
        lazy = decide
    if out is None:
        out = heap_search(fg, costs=w, switch_cost=float(switch_cost), heuristic=h, allowed=lazy)
    t3 = time.perf_counter()
    expanded = np.array(fg.inner(out.closed))
    n_expanded = out.n_expanded - (1 if out.goal_state is not None else 0)
    if out.goal_state is not None:         # the goal is popped, not expanded: as n_expanded counts it
        expanded[tuple(fg.unflat([out.goal_state])[0])] = False
    checks = lazy.checked if lazy is not None else 0
    if out.goal_state is None:
        code, detail = dg.problem if dg.problem is not None else (Unreached.CUT_OFF, "")
        return MetricPlanResult(reached=False, reason=unreached_reason(code, safe=dg.safe, margin=dg.margin,
                                                                         detail=detail),
                                reason_code=code, **empty_path(4), cost=math.nan,
                                n_reached=out.n_reached, n_expanded=n_expanded, expanded=expanded, edge_checks=checks,
                                **common, timings={**dg.timings, "search": t3 - t2, "backtrack": 0.0, "verify": 0.0})
    states, joints = dg.path_joints(fg.unflat(path_of(out)))
    t4 = time.perf_counter()
    path = finish(robot, ws.boxes, as_waypoints(states), joints, states[:, 0] + 1, dg.tolerance, dg.safe, dg.margin)
    t5 = time.perf_counter()
    moves_on_path = int(np.count_nonzero(np.abs(np.diff(states[:, 1:], axis=0)).sum(axis=1)))
    return MetricPlanResult(reached=True, reason="", reason_code=None, iterations=moves_on_path, **path,
                            cost=float(out.cost), n_reached=out.n_reached, n_expanded=n_expanded, expanded=expanded,
                            edge_checks=checks, **common,
                            timings={**dg.timings, "search": t3 - t2, "backtrack": t4 - t3, "verify": t5 - t4})
