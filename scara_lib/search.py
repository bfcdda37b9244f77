"""Dijkstra and A* over the paper's dual Cartesian grid, with metric step costs.

The flood fill of :mod:`scara_lib.planner` counts *moves*: every face move
costs 1 and the fill visits every state nearer than the goal, in every
direction.  Here the same graph (the two elbow matrices, the same free cells,
the same crossover band) is searched with a priority queue (:mod:`heapq`):

- **states** ``(f, c, h, T)``: a cell and an elbow, free in that elbow's
  matrix (the masks :func:`scara_lib.plan` uses: :func:`~scara_lib.collision.collision_masks`
  in the paper's model, :func:`~scara_lib.collision.safe_masks` with ``safe=True``);
- **moves** inside a matrix: the 6 face moves (``connectivity=6``) or all 26
  neighbours of the 3×3×3 block (``connectivity=26``); a move of ``k_xy``
  unit steps along x/y and ``k_z`` along z costs the Euclidean distance
  between the two cell centres, ``sqrt(k_xy·relation² + k_z·dz²)`` metres
  (``relation`` and ``dz`` of the :class:`~scara_lib.grid.WorkspaceGrid`), or
  1 with ``costs="unit"``;
- **elbow changes**: the same cell in the other matrix, where the crossover
  band allows it (as in :func:`~scara_lib.planner.dual_fill`, not out of the
  start state itself); cost ``switch_cost`` (default 0: the paper gives the
  partner the same value).  Among paths of equal cost the search prefers the
  fewer elbow changes (the heap is ordered by ``(cost + heuristic, switches)``).

**Dijkstra** pops states in order of their cost from the start; **A*** in
order of cost plus a heuristic ``H`` (an estimate of the cost still to go):

- ``costs="euclidean"``: ``H`` = the straight-line distance from the cell's
  centre to the goal cell's centre.  Every move costs exactly the distance
  between its two cell centres, so by the triangle inequality
  ``H(u) <= cost(u, v) + H(v)`` for every move (an elbow change keeps the
  cell: ``H`` equal, cost >= 0): ``H`` is *consistent*, hence *admissible*
  (never more than the true cost to go: a path's cost is the length of a
  polyline from the cell to the goal, at least the straight distance).  A*
  then returns a path of the same optimal cost as Dijkstra.
- ``costs="unit"``: ``H`` = the number of moves the grid needs at least:
  ``|Δf| + |Δc| + |Δh|`` with 6-connectivity, ``max(|Δf|, |Δc|, |Δh|)`` with
  26 (one move changes every index by at most 1, and with 6 only one index).

(The goal *point* lies within half a cell of its cell's centre; the path ends
at the cell's centre, so that is what ``H`` measures to.)

``n_expanded`` counts the states popped from the heap and expanded (the goal
state included, stale heap entries not): the figure that shows a flood fill
(or Dijkstra) expanding everything nearer than the goal while A* expands few.

Collision checks of the moves
-----------------------------
- Paper mode (``safe=False``): as in the paper's model a move is allowed when
  its *end cell* is free; with 26-connectivity a diagonal move too is checked
  only at its end cell (the motion between the two cells is not checked, as
  the paper does not check the face moves either).
- ``safe=True``: a state's cell keeps ``margin`` on the real geometry and
  the face moves and elbow changes are those of the safe masks, exactly the
  graph of ``plan(safe=True)`` (:attr:`DualGrid.edges`, :attr:`DualGrid.cross`;
  their motion is certified by :mod:`scara_lib.collision.swept`).  A diagonal
  move (26-connectivity) has no mask: it is allowed only if
  ``verify_motion(robot, scene, [q_from, q_to], tolerance=tolerance).clearance
  >= margin``, decided lazily (only for the moves the search wants to relax,
  once each, batched per expanded state: :func:`certify_segments`).  Every
  motion of a safe path thus keeps ``margin``; ``verify_motion`` of the whole
  path reports at least ``margin`` on the diagonal segments and at least
  ``margin - tolerance / 2`` on the others (its bound is within
  ``tolerance / 2`` of the true minimum the masks certified).  The lazy
  checks cost time: with 26-connectivity a safe A* takes 4-25 s on most
  bundled scenes (about 75 s on ``fig15_elbow_change``, 90 s to find that
  ``unreachable_goal`` cannot be reached), a safe Dijkstra minutes;
  ``connectivity=6`` needs no check and is as fast as the paper mode.

Examples
--------
>>> from scara_lib import load_robot, load_scene, plan
>>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
>>> a = plan_metric(robot, scene)
>>> d = plan_metric(robot, scene, method="dijkstra")
>>> a.reached, abs(a.cost - d.cost) < 1e-9, a.n_expanded < d.n_expanded
(True, True, True)
>>> unit = plan_metric(robot, scene, connectivity=6, costs="unit")
>>> unit.iterations == plan(robot, scene).iterations
True
"""
from __future__ import annotations

import heapq
import itertools
import math
import time
from array import array
from dataclasses import dataclass, field

import numpy as np

from . import _checks
from .collision.motion import MotionCheck, max_point_speed, verify_motion
from .data import Scene
from .grid import DEFAULT_MEMORY_LIMIT, Workspace, WorkspaceGrid
from .kinematics import Scara
# the dual grid is built once, in the planner, for plan() and for the searches here
from .planner import MOVES, DualGrid, _goal_problem, _joints_of, _safe_problem, dual_grid

__all__ = ["DualGrid", "dual_grid", "MetricPlanResult", "plan_metric", "certify_segments", "moves_of",
           "SEARCH_BYTES_PER_CELL", "MOVES_26"]


def _moves_26() -> np.ndarray:
    """The 26 neighbours: the 6 face moves first (in :data:`scara_lib.planner.MOVES` order), then the
    12 edge and 8 corner diagonals in lexicographic order."""
    rest = [m for m in itertools.product((-1, 0, 1), repeat=3)
            if any(m) and sum(map(abs, m)) > 1]
    return _checks.frozen_array(np.concatenate([np.asarray(MOVES), np.array(rest)]))


#: the 26 moves of the 3×3×3 block (the first 6 are the face moves, ``MOVES``)
MOVES_26 = _moves_26()

#: bytes the search needs per cell on top of the masks (two states per cell: cost, parent, switches,
#: closed and free flags, the heuristic and its temporaries, the heap's entries): the peak measured
#: with tracemalloc on the bundled scenes is 60-65 B (Dijkstra) and about 100 B (A*); the rest is
#: room for a large heap
SEARCH_BYTES_PER_CELL = 192

_SLACK = 1e-9          # metres: certificates never rest on a rounding error


def moves_of(connectivity) -> np.ndarray:
    """The moves of a connectivity: (6, 3) face moves or (26, 3) with the diagonals.

    Examples
    --------
    >>> moves_of(6).shape, moves_of(26).shape, bool((moves_of(26)[:6] == moves_of(6)).all())
    ((6, 3), (26, 3), True)
    """
    n = _checks.integer(connectivity, "connectivity")
    if n not in (6, 26):
        raise ValueError(f"connectivity must be 6 (face moves) or 26 (with the diagonals), got {connectivity!r}")
    return MOVES_26[:n]


# ---------------------------------------------------------------- certified straight joint motions
def certify_segments(robot: Scara, boxes, q_from, q_to, *, margin: float = 0.0, tolerance: float = 5e-4,
                     clearance_from=None, clearance_to=None, coarse: float = 64.0) -> np.ndarray:
    """Which straight joint-space motions ``q_from -> q_to[m]`` keep ``margin``, decided as
    :func:`scara_lib.verify_motion` decides them.

    The verdict of motion ``m`` is exactly ``verify_motion(robot, boxes, [q_from, q_to[m]],
    tolerance=tolerance).clearance >= margin``; it is reached in up to three
    stages, each a certificate that implies the same verdict (so only the
    undecided motions go on):

    1. from known clearances of the two ends (``clearance_from``,
       ``clearance_to``): every link point moves at most ``δ = |Δθ1| R1 +
       |Δθ2| R2 + |Δd|`` (:func:`~scara_lib.collision.max_point_speed`), so
       the motion keeps ``min(ends) - δ/2``; if that is ``>= margin +
       tolerance/2`` the fine check's samples all are, and it accepts;
    2. ``verify_motion`` of all of them at once at a coarse tolerance
       (``coarse · tolerance``; one call, the motions as the even segments
       of the path ``q_from, q_to[0], q_from, q_to[1], ...``): a coarse bound
       ``>= margin + tolerance/2`` accepts, a coarse *sample* below ``margin``
       refuses (the fine bound is at most the true minimum, at most that
       sample);
    3. ``verify_motion`` at ``tolerance`` of the rest (the same samples as the
       two-waypoint call, so the same number).

    Parameters
    ----------
    robot : Scara
    boxes : Scene or sequence of Box
    q_from : (3,) array_like
    q_to : (M, 3) array_like
    margin, tolerance : float
        Metres.
    clearance_from : float, optional
    clearance_to : (M,) array_like, optional
        Lower bounds of the clearance of the ends (e.g. exact configuration
        clearances); without them stage 1 is skipped.
    coarse : float
        Tolerance factor of stage 2 (>= 1).

    Returns
    -------
    ndarray of bool, (M,)

    Examples
    --------
    >>> from scara_lib import load_robot, Box
    >>> robot = load_robot("cobra600")
    >>> wall = Box((0.62, -0.5, 0.0), (0.7, 0.5, 0.6), "wall")
    >>> certify_segments(robot, [wall], [-0.5, 0.0, 0.0], [[0.5, 0.0, 0.0], [-0.5, 1.0, 0.0]]).tolist()
    [False, True]
    """
    q_a = np.asarray(q_from, dtype=float).reshape(3)
    q_b = np.asarray(q_to, dtype=float).reshape(-1, 3)
    margin = _checks.real(margin, "margin", unit="metres")
    tolerance = _checks.real(tolerance, "tolerance", positive=True, unit="metres")
    coarse = _checks.real(coarse, "coarse", lo=1.0, hi=math.inf, finite=True)
    M = len(q_b)
    verdict = np.zeros(M, dtype=bool)
    todo = np.ones(M, dtype=bool)
    accept_at = margin + tolerance / 2 + _SLACK
    if clearance_from is not None and clearance_to is not None and M:
        R1, R2 = max_point_speed(robot)
        dq = np.abs(q_b - q_a)
        delta = dq[:, 0] * R1 + dq[:, 1] * R2 + dq[:, 2]
        lb = np.minimum(float(clearance_from), np.asarray(clearance_to, dtype=float)) - delta / 2
        verdict |= lb >= accept_at
        todo &= ~verdict
    # the coarse stages: factors coarse, coarse/8, ... above 1, then the fine check
    factors = []
    f = coarse
    while f > 1.0 + 1e-12:
        factors.append(f)
        f /= 8.0
    for tol in [tolerance * f for f in factors] + [tolerance]:
        idx = np.flatnonzero(todo)
        if idx.size == 0:
            break
        path = np.empty((2 * idx.size, 3))
        path[0::2] = q_a
        path[1::2] = q_b[idx]
        seg = verify_motion(robot, boxes, path, tolerance=tol).segment_clearance[0::2]
        if tol == tolerance:
            verdict[idx] = seg >= margin
            todo[idx] = False
        else:
            yes, no = seg >= accept_at, seg + tol / 2 < margin - _SLACK
            verdict[idx[yes]] = True
            todo[idx[yes | no]] = False
    return verdict


# ---------------------------------------------------------------- the result
@dataclass(frozen=True)
class MetricPlanResult:
    """The outcome of :func:`plan_metric`, field by field comparable with :class:`~scara_lib.planner.PlanResult`.

    Attributes
    ----------
    reached : bool
    iterations : int or None
        Number of cell moves on the path (as ``PlanResult.iterations``;
        elbow changes not counted).
    cells : ndarray (N, 4) int
        ``(f, c, h, T)`` waypoints, start first.
    joints : ndarray (N, 3)
        ``(θ1, θ2, d)``: the start configuration, then the IK of each cell's centre.
    points : ndarray (N, 3)
        FK of ``joints``, frame 0.
    cost : float
        The search's cost of the path: metres (``costs="euclidean"``) or moves
        (``"unit"``), plus ``switch_cost`` per elbow change; NaN when not reached.
    switches : int
    n_expanded : int
        States popped from the heap and expanded (the goal included).
    n_reached : int
        States the search reached (given a cost).
    expanded : ndarray of bool, (2, F, C, H)
        The expanded states (for drawing what the search looked at).
    free : ndarray of bool, (2, F, C, H)
    cross : ndarray of bool, (F, C) or (F, C, H)
    grid : WorkspaceGrid
    workspace : Workspace
    method : str
        "astar" or "dijkstra".
    connectivity : int
        6 or 26.
    costs : str
        "euclidean" or "unit".
    switch_cost : float
    safe, margin : bool, float
    clearance : float
        Certified lower bound of the clearance of the executed motion, metres:
        ``motion.clearance``, in safe mode at least ``margin`` (which the
        masks and the diagonal checks certified, as ``PlanResult.clearance``);
        NaN when not reached.
    motion : MotionCheck or None
        :func:`scara_lib.verify_motion` of ``joints``, as ``plan`` reports it.
    reason : str
        Why the goal was not reached ("" when reached).
    edge_checks : int
        Safe mode: moves whose motion was certified during the search.
    timings : mapping
        Seconds for "discretisation", "masks", "search", "backtrack", "verify".

    All arrays are read-only.
    """

    reached: bool
    iterations: int | None
    cells: np.ndarray
    joints: np.ndarray
    points: np.ndarray
    cost: float
    switches: int
    n_expanded: int
    n_reached: int
    expanded: np.ndarray
    free: np.ndarray
    cross: np.ndarray
    grid: WorkspaceGrid
    workspace: Workspace
    method: str
    connectivity: int
    costs: str
    switch_cost: float = 0.0
    safe: bool = False
    margin: float = 0.0
    clearance: float = math.nan
    motion: MotionCheck | None = None
    reason: str = ""
    edge_checks: int = 0
    timings: dict = field(default_factory=dict)

    def __post_init__(self):
        _checks.freeze_result(self, ("cells", "joints", "points", "expanded", "free", "cross"))

    @property
    def path_length(self) -> float:
        """Length of the end-effector path through the waypoints, metres (as ``PlanResult.path_length``)."""
        if len(self.points) < 2:
            return 0.0
        return float(np.sum(np.linalg.norm(np.diff(self.points, axis=0), axis=1)))

    @property
    def label(self) -> str:
        """E.g. ``"A* (26-connected, euclidean costs)"``."""
        name = {"astar": "A*", "dijkstra": "Dijkstra"}[self.method]
        return f"{name} ({self.connectivity}-connected, {self.costs} costs{', safe' if self.safe else ''})"

    def summary(self) -> str:
        """One line: moves, cost, length, switches and expanded states (or the reason)."""
        if not self.reached:
            return (f"{self.label}: goal not reached: {self.reason} "
                    f"({self.n_expanded} states expanded)")
        unit = " m" if self.costs == "euclidean" else ""
        line = (f"{self.label}: reached in {self.iterations} moves, cost {self.cost:.3f}{unit}, "
                f"path length {self.path_length:.3f} m, {self.switches} elbow "
                f"switch{'es' if self.switches != 1 else ''}, {self.n_expanded} states expanded")
        if self.motion is not None and self.clearance < 0:
            line += "; on the real arm it " + self.motion.describe()
        return line


# ---------------------------------------------------------------- the search
def plan_metric(robot: Scara, scene: Scene, *, method: str = "astar", connectivity: int = 26,
                costs: str = "euclidean", switch_cost: float = 0.0, goal=None, start=None,
                crossover_deg: float = 10.0, safe: bool = False, margin: float = 0.0, tolerance: float = 5e-4,
                memory_limit: int | None = DEFAULT_MEMORY_LIMIT,
                allow_robot_mismatch: bool = False) -> MetricPlanResult:
    """Dijkstra or A* from the start configuration to the goal on the dual grid (module docstring).

    Parameters
    ----------
    robot : Scara
    scene : Scene
    method : {"astar", "dijkstra"}
        A* with the heuristic of the module docstring, or Dijkstra (heuristic 0).
    connectivity : {26, 6}
        Moves inside a matrix: the 3×3×3 neighbourhood or the face moves only.
    costs : {"euclidean", "unit"}
        Step cost: the distance between the cell centres (metres), or 1 per move.
    switch_cost : float
        Cost of an elbow change (>= 0, in the unit of ``costs``); default 0.
    goal, start, crossover_deg, safe, margin, tolerance, memory_limit, allow_robot_mismatch
        As in :func:`scara_lib.plan`.  ``memory_limit`` also counts the
        search's own arrays (:data:`SEARCH_BYTES_PER_CELL`).

    Returns
    -------
    MetricPlanResult

    Raises
    ------
    ValueError
        The errors of ``plan``, and a bad ``method``, ``connectivity``,
        ``costs`` or ``switch_cost``.

    Notes
    -----
    A pure-Python heap search: about a second per 10⁵ expanded states with
    26-connectivity in the paper's model; fine for the teaching grids (2 cm
    cells), slow at 5 mm.  In safe mode the diagonal moves' checks dominate
    (module docstring).
    """
    if not isinstance(method, str) or method not in ("astar", "dijkstra"):
        raise _checks.InputError(f"method must be 'astar' or 'dijkstra', got {_checks.show(method)}")
    if not isinstance(costs, str) or costs not in ("euclidean", "unit"):
        raise _checks.InputError(f"costs must be 'euclidean' or 'unit', got {_checks.show(costs)}")
    moves = moves_of(connectivity)
    switch_cost = _checks.real(switch_cost, "switch_cost", nonneg=True)
    dg = dual_grid(robot, scene, goal=goal, start=start, crossover_deg=crossover_deg, safe=safe, margin=margin,
                   tolerance=tolerance, memory_limit=memory_limit, extra_bytes_per_cell=SEARCH_BYTES_PER_CELL,
                   allow_robot_mismatch=allow_robot_mismatch)
    ws, grid = dg.workspace, dg.grid
    t2 = time.perf_counter()
    common = dict(grid=grid, workspace=ws, method=method, connectivity=int(len(moves)), costs=costs,
                  switch_cost=float(switch_cost), safe=dg.safe, margin=dg.margin, free=dg.free, cross=dg.cross)
    if dg.safe and dg.start_clearance < dg.margin:
        exp = np.zeros(dg.free.shape, bool)
        return MetricPlanResult(
            reached=False, iterations=None, cells=np.zeros((0, 4), np.int64), joints=np.zeros((0, 3)),
            points=np.zeros((0, 3)), cost=math.nan, switches=0, n_expanded=0, n_reached=1, expanded=exp,
            reason=(f"the start configuration keeps only {dg.start_clearance * 1e3:.1f} mm of clearance, less "
                    f"than the margin of {dg.margin * 1e3:.1f} mm"), **common,
            timings={**dg.timings, "search": 0.0, "backtrack": 0.0, "verify": 0.0})
    out = _search(robot, scene, dg, moves, method == "astar", costs == "unit", float(switch_cost))
    t3 = time.perf_counter()
    goal_state, cost, n_exp, n_reached, expanded, parent, checks = out
    if goal_state is None:
        reason = _goal_problem(ws, dg.ik, dg.free)
        if dg.safe:
            reason = _safe_problem(reason, dg.margin)
        return MetricPlanResult(
            reached=False, iterations=None, cells=np.zeros((0, 4), np.int64), joints=np.zeros((0, 3)),
            points=np.zeros((0, 3)), cost=math.nan, switches=0, n_expanded=n_exp, n_reached=n_reached,
            expanded=expanded, reason=reason, edge_checks=checks, **common,
            timings={**dg.timings, "search": t3 - t2, "backtrack": 0.0, "verify": 0.0})
    cells = _walk_back(parent, goal_state, grid.shape)
    joints = _joints_of(robot, grid, dg.ik, cells, ws.start_q)
    t4 = time.perf_counter()
    motion = verify_motion(robot, scene.obstacles, joints, tolerance=dg.tolerance)
    t5 = time.perf_counter()
    switches = int(np.count_nonzero(np.diff(cells[:, 3]) != 0))
    return MetricPlanResult(
        reached=True, iterations=int(len(cells) - 1 - switches), cells=cells, joints=joints,
        points=robot.fk(*joints.T), cost=float(cost), switches=switches, n_expanded=n_exp, n_reached=n_reached,
        expanded=expanded, clearance=float(max(motion.clearance, dg.margin) if dg.safe else motion.clearance),
        motion=motion, reason="", edge_checks=checks,
        **common, timings={**dg.timings, "search": t3 - t2, "backtrack": t4 - t3, "verify": t5 - t4})


def _padded(a: np.ndarray) -> np.ndarray:
    """(..., F, C, H) -> (..., F + 2, C + 2, H + 2), zero border."""
    pad = [(0, 0)] * (a.ndim - 3) + [(1, 1)] * 3
    return np.pad(a, pad)


def _search(robot, scene, dg: DualGrid, moves, astar: bool, unit: bool, switch_cost: float):
    """The heap search on flat indices.

    A state is ``2 · p + k``: ``p`` the flat index of its cell in the grid
    padded by one cell on every side (so that every neighbour of a cell of
    the grid is an index, never free on the border), ``k`` the elbow's index;
    the other elbow of the same cell is ``state ^ 1``.
    """
    grid, ws = dg.grid, dg.workspace
    F, C, H = grid.shape
    P = (F + 2, C + 2, H + 2)
    Pn = P[0] * P[1] * P[2]
    strides = np.array([P[1] * P[2], P[2], 1])
    free_np = np.moveaxis(_padded(dg.free), 0, -1).reshape(-1)               # (2 Pn,) interleaved
    free = bytearray(free_np.tobytes())
    cross_np = dg.cross[..., None] if dg.cross.ndim == 2 else dg.cross
    cross_np = np.broadcast_to(cross_np, grid.shape) & dg.free[0] & dg.free[1]
    cross = bytearray(_padded(cross_np).reshape(-1).tobytes())
    # step costs: the distance between cell centres (or 1)
    scale = np.array([grid.relation, grid.relation, grid.dz])
    w = np.ones(len(moves)) if unit else np.sqrt(((moves * scale) ** 2).sum(axis=1))
    offs = [(int(2 * o), float(c)) for o, c in zip(moves @ strides, w)]
    # heuristic per padded cell
    gcell = tuple(int(v) + 1 for v in ws.goal_cell)
    if astar:
        idx = np.indices(P, dtype=np.float64)
        diff = np.abs(idx - np.array(gcell, float)[:, None, None, None])
        if unit:
            hnp = diff.sum(axis=0) if len(moves) == 6 else diff.max(axis=0)
        else:
            hnp = np.sqrt(((diff * scale[:, None, None, None]) ** 2).sum(axis=0))
        hcell = array("d", hnp.reshape(-1).tobytes())
        del idx, diff, hnp
    else:
        hcell = None
    g_goal = int(np.dot(gcell, strides))
    s0 = 2 * int(np.dot(np.asarray(ws.start_cell) + 1, strides)) + ws.start_elbow.index
    INF = math.inf
    g = array("d", [INF]) * (2 * Pn)
    sw = array("i", [0]) * (2 * Pn)
    parent = array("q", [-1]) * (2 * Pn)
    closed = bytearray(2 * Pn)
    g[s0] = 0.0
    heap = [(hcell[s0 >> 1] if astar else 0.0, 0, s0)]
    push, pop = heapq.heappush, heapq.heappop
    n_exp = 0
    n_reached = 1
    goal_state = None
    checker = _SafeMoves(robot, scene, dg, moves, P, s0) if dg.safe else None
    while heap:
        _, sws, s = pop(heap)
        if closed[s]:
            continue
        closed[s] = 1
        n_exp += 1
        if s >> 1 == g_goal:
            goal_state = s
            break
        gs = g[s]
        if checker is None:
            for off, c in offs:
                n = s + off
                if free[n] and not closed[n]:
                    ng = gs + c
                    gn = g[n]
                    if ng < gn or (ng == gn and sws < sw[n]):
                        if gn == INF:
                            n_reached += 1
                        g[n] = ng
                        sw[n] = sws
                        parent[n] = s
                        push(heap, (ng + hcell[n >> 1] if astar else ng, sws, n))
            switch_ok = s != s0 and cross[s >> 1]
        else:
            cand = []
            for i, (off, c) in enumerate(offs):
                n = s + off
                if free[n] and not closed[n]:
                    ng = gs + c
                    gn = g[n]
                    if ng < gn or (ng == gn and sws < sw[n]):
                        cand.append((i, n, ng))
            if cand:
                ok = checker.moves_allowed(s, [i for i, _, _ in cand])
                for (i, n, ng), allowed in zip(cand, ok):
                    if allowed:
                        if g[n] == INF:
                            n_reached += 1
                        g[n] = ng
                        sw[n] = sws
                        parent[n] = s
                        push(heap, (ng + hcell[n >> 1] if astar else ng, sws, n))
            switch_ok = s != s0 and cross[s >> 1]
        if switch_ok:
            n = s ^ 1
            if free[n] and not closed[n]:
                ng = gs + switch_cost
                gn = g[n]
                nsw = sws + 1
                if (ng < gn or (ng == gn and nsw < sw[n])):
                    if gn == INF:
                        n_reached += 1
                    g[n] = ng
                    sw[n] = nsw
                    parent[n] = s
                    push(heap, (ng + hcell[n >> 1] if astar else ng, nsw, n))
    exp = np.frombuffer(bytes(closed), dtype=bool).reshape(P + (2,))
    expanded = np.ascontiguousarray(np.moveaxis(exp[1:-1, 1:-1, 1:-1], -1, 0))
    cost = g[goal_state] if goal_state is not None else math.nan
    checks = checker.checked if checker is not None else 0
    return goal_state, cost, n_exp, n_reached, expanded, (parent, P), checks


def _walk_back(parent_info, goal_state: int, shape) -> np.ndarray:
    """The path of parents from the goal state back to the start, as (N, 4) ``(f, c, h, T)``."""
    parent, P = parent_info
    path = [goal_state]
    while parent[path[-1]] >= 0:
        path.append(parent[path[-1]])
    st = np.array(path[::-1], dtype=np.int64)
    f, c, h = np.unravel_index(st >> 1, P)
    return np.stack([f - 1, c - 1, h - 1, (st & 1) + 1], axis=-1).astype(np.int64)


class _SafeMoves:
    """Safe mode: the moves out of an expanded state whose motion keeps the margin (lazy, batched).

    Face moves must be allowed by the safe masks (``dg.edges``) and
    diagonal ones start with both ends free; all are then certified by
    :func:`certify_segments` (the verdict of :func:`scara_lib.verify_motion`).
    The moves out of the start state leave from the start configuration.
    """

    def __init__(self, robot, scene, dg: DualGrid, moves, P, s0):
        self.robot, self.boxes, self.dg, self.moves, self.P, self.s0 = robot, scene.obstacles, dg, moves, P, s0
        self.ik = dg.ik
        self.checked = 0

    def _cell(self, s):
        p = s >> 1
        f, rest = divmod(p, self.P[1] * self.P[2])
        c, h = divmod(rest, self.P[2])
        return s & 1, f - 1, c - 1, h - 1

    def _q(self, k, f, c, h):
        ik = self.ik
        return (float(ik.theta1[k, f, c]), float(ik.theta2[k, f, c]), float(ik.d[h]))

    def _state(self, s):
        k, f, c, h = self._cell(s)
        if s == self.s0:
            return k, (f, c, h), self.dg.workspace.start_q, self.dg.start_clearance
        return k, (f, c, h), self._q(k, f, c, h), float(self.dg.cell_clearance[k, f, c, h])

    def moves_allowed(self, s, move_ids):
        k, (f, c, h), q_a, cl_a = self._state(s)
        edges = self.dg.edges
        keep, q_b, cl_b = [], [], []
        out = [False] * len(move_ids)
        for j, i in enumerate(move_ids):
            # face moves: the safe masks decide them (out of the start: plan's start edges), as in plan(safe=True)
            if i < 6:
                out[j] = bool(edges[k, i, f, c, h])
                continue
            fn, cn, hn = (int(v) for v in np.array((f, c, h)) + self.moves[i])
            keep.append(j)
            q_b.append(self._q(k, fn, cn, hn))
            cl_b.append(float(self.dg.cell_clearance[k, fn, cn, hn]))
        if keep:
            self.checked += len(keep)
            ok = certify_segments(self.robot, self.boxes, q_a, np.array(q_b), margin=self.dg.margin,
                                  tolerance=self.dg.tolerance, clearance_from=cl_a, clearance_to=cl_b)
            for j, v in zip(keep, ok):
                out[j] = bool(v)
        return out
