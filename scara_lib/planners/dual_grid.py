"""The paper's planner: two matrices, one per elbow, filled together (Steps 1-7).

Matrix 1 holds the states of arrival solution 1 (θ2 in [0°, 180°]), matrix 2
those of solution 2 (θ2 in (180°, 360°)).  :func:`plan` reads like the paper:

1. **discretise** the scene (Figs. 9-12, :func:`scara_lib.discretize`);
2. **mark the free states**: a cell is free for an elbow when the IK of its
   centre is valid (eq. 23) and the pose passes the collision rule — the
   paper's cell rule (:mod:`scara_lib.collision.cells`: no link overlaps a -1
   cell) or, with ``safe=True``, the exact clearance with every move certified
   (:mod:`scara_lib.collision.swept`);
3. **link the two matrices** where θ2 is within ±``crossover_deg`` of 0° or
   180° (the crossover band): a state reached there is reached, with the same
   value, in the other matrix too (Steps 3 and 5);
4. **fill** level by level until the goal is reached (Steps 1-6,
   :func:`scara_lib.search.fill_levels`);
5. **walk back** through decreasing values, changing matrix where needed, with
   the fewest elbow switches among the shortest paths (Step 7,
   :func:`scara_lib.search.walk_back`);
6. **check on the real arm**: the joints of the path, its executed motion
   (:func:`~scara_lib.collision.verify_motion`).

The start and the goal are configurations, not cell centres: the start state
is the start configuration itself (in the cell that holds its end effector),
the goal states are the goal point's own configurations, one per elbow (eq. 23,
in the cell that holds the goal): the path begins at the start and ends
exactly at the goal asked for, and both are checked like every other state
(and, in safe mode, every move into or out of them is certified from them).

A face move is a small motion of the arm: between two neighbouring cells whose
θ1 differ by more than 180° (the two sides of the ±180° seam, on a robot whose
joint 1 can turn that far) the arm would turn the long way round, so the
grid has no move there.

Examples
--------
>>> from scara_lib import load_robot, load_scene
>>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
>>> res = plan(robot, scene)
>>> res.reached, res.iterations == len(res.waypoints) - 1 - res.switches, res.goal_error < 1e-9
(True, True, True)
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .. import _checks, budget
from ..collision.cells import cell_masks, pose_free
from ..collision.clearance import configuration_clearance
from ..collision.motion import certify_segments
from ..collision.swept import CellClearance, safe_cell_arrays
from ..data import Scene
from ..grid import MOVES, ColumnIK, Workspace, WorkspaceGrid, column_ik, discretize, move_index
from ..kinematics import Elbow, IKReason, Scara
from ..search import Levels, StateGraph, fill_levels, flat, walk_back
from .result import (PathResult, Unreached, as_waypoints, check_planner_options, empty_path, finish,
                     goal_configurations, goal_problem, mm, start_collision_message, unreached_reason)

__all__ = ["crossover_mask", "DualGrid", "dual_grid", "PlanResult", "plan", "dual_fill", "backtrack"]


# ---------------------------------------------------------------- the crossover band
def crossover_mask(theta2: np.ndarray, crossover_deg: float) -> np.ndarray:
    """True where θ2 lies within ±crossover_deg of 0° or 180° (the paper's 10° band)."""
    band = math.radians(_checks.real(crossover_deg, "crossover_deg", lo=0, hi=90, unit="degrees"))
    t = np.abs(_checks.float_array(theta2, "theta2"))
    # acos near ±1 carries ~1e-8 rad of rounding, so the band edges get a 1e-7 rad tolerance
    return (t <= band + 1e-7) | (t >= math.pi - band - 1e-7)


# ---------------------------------------------------------------- the dual grid
@dataclass(frozen=True, eq=False)
class DualGrid(_checks.ArrayEq):
    """The paper's two matrices of a scene, as a graph (all arrays read-only).

    Attributes
    ----------
    workspace : Workspace
    ik : ColumnIK
        The IK of every cell's centre.
    free : ndarray of bool, (2, F, C, H)
        The states that may be entered (the start state and the goal states are
        the start and goal configurations).
    goals : ndarray of bool, (2, F, C, H)
        The goal states: the goal cell with each elbow whose goal configuration is free.
    cross : ndarray of bool, (F, C, H)
        Where the two matrices are linked (the band's cells; in safe mode the cells
        whose elbow change keeps the margin).
    edges : ndarray of bool, (2, 6, F, C, H) or None
        The allowed face moves (:data:`~scara_lib.grid.MOVES` order); None: every
        move into a free state (the paper's model).
    band : ndarray of bool, (F, C)
        The crossover band's columns (both elbows valid, θ2 in the band).
    goal_q, goal_ok : (2, 3), (2,)
        The goal's configuration per elbow and whether it is a goal state.
    start_clearance : float
        The exact clearance of the start configuration (metres).
    clearance : ndarray, (2, F, C, H) or None
        Safe mode: the clearance of each state's configuration (metres), the
        start's and the goal's their own; None in the paper's model.
    problem : (Unreached, str) or None
        Why the goal cannot be reached before any search (no free goal
        configuration, the start below the margin).
    safe, margin, tolerance, crossover_deg
        How the grid was built.
    timings : mapping
        Seconds for "discretisation" and "masks".
    """

    workspace: Workspace
    ik: ColumnIK
    free: np.ndarray
    goals: np.ndarray
    cross: np.ndarray
    edges: np.ndarray | None
    band: np.ndarray
    goal_q: np.ndarray
    goal_ok: np.ndarray
    start_clearance: float
    clearance: np.ndarray | None
    problem: tuple | None
    safe: bool
    margin: float
    tolerance: float
    crossover_deg: float
    timings: _checks.FrozenMap = field(default_factory=_checks.FrozenMap)

    def __post_init__(self):
        for a in (self.free, self.goals, self.cross, self.edges, self.band, self.goal_q, self.goal_ok,
                  self.clearance):
            if a is not None:
                a.setflags(write=False)
        object.__setattr__(self, "timings", _checks.FrozenMap(self.timings))

    @property
    def grid(self) -> WorkspaceGrid:
        return self.workspace.grid

    @property
    def start_state(self) -> tuple[int, int, int, int]:
        """``(k, f, c, h)`` of the start."""
        return (self.workspace.start_elbow.index,) + tuple(int(v) for v in self.workspace.start_cell)

    def graph(self, moves=MOVES) -> StateGraph:
        """The graph the searches fill (with other ``moves`` the face-move ``edges`` are not used)."""
        same = np.array_equal(moves, MOVES)
        return StateGraph(free=self.free, moves=moves, start=self.start_state, goals=self.goals,
                          edges=self.edges if same else None, linked=self.cross)

    def configuration(self, k: int, f: int, c: int, h: int) -> tuple[float, float, float]:
        """The joints of state ``(k, f, c, h)``: the start or goal configuration there, else the cell centre's IK."""
        if (k, f, c, h) == self.start_state:
            return tuple(float(v) for v in self.workspace.start_q)
        if (f, c, h) == tuple(int(v) for v in self.workspace.goal_cell) and self.goal_ok[k]:
            return tuple(float(v) for v in self.goal_q[k])
        return (float(self.ik.theta1[k, f, c]), float(self.ik.theta2[k, f, c]), float(self.ik.d[h]))

    def joints_of(self, states: np.ndarray) -> np.ndarray:
        """(N, 3) joints of states ``(k, f, c, h)`` (N, 4)."""
        states = np.asarray(states, dtype=np.int64).reshape(-1, 4)
        k, f, c, h = states.T
        joints = np.stack([self.ik.theta1[k, f, c], self.ik.theta2[k, f, c], self.ik.d[h]], axis=-1)
        g = np.array([int(v) for v in self.workspace.goal_cell])
        # only the start and the goal states are not their cell centres' IK
        special = (states == self.start_state).all(axis=1) | (states[:, 1:] == g).all(axis=1)
        for i in np.flatnonzero(special):
            joints[i] = self.configuration(*(int(v) for v in states[i]))
        return joints

    def path_joints(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(states, joints)`` of a found path of states (N, 4), from the start state to a
        goal state: a path of one state (the start cell is the goal cell) becomes one move
        inside that cell, from the start configuration to the goal configuration."""
        if len(states) == 1:
            states = np.repeat(states, 2, axis=0)
        joints = self.joints_of(states)
        if len(states) == 2 and (states[0] == states[1]).all():
            joints[-1] = self.goal_q[states[-1, 0]]
        return states, joints


def _seam_moves(ik: ColumnIK, shape) -> np.ndarray | None:
    """(2, 6, F, C, H) False for the face moves between columns whose θ1 differ by more than π; None if there are none."""
    F, C, H = shape
    seam = np.zeros((2, 6, F, C), dtype=bool)
    for axis in (0, 1):
        a = (slice(None), slice(0, F - 1), slice(None)) if axis == 0 else (slice(None), slice(None), slice(0, C - 1))
        b = (slice(None), slice(1, F), slice(None)) if axis == 0 else (slice(None), slice(None), slice(1, C))
        valid = (ik.reason[a] == IKReason.OK) & (ik.reason[b] == IKReason.OK)
        with np.errstate(invalid="ignore"):
            far = valid & (np.abs(ik.theta1[b] - ik.theta1[a]) > math.pi)
        seam[(slice(None), move_index(axis, +1)) + a[1:]] = far
        seam[(slice(None), move_index(axis, -1)) + b[1:]] = far
    if not seam.any():
        return None
    return np.broadcast_to(~seam[..., None], (2, 6, F, C, H)).copy()


def dual_grid(robot: Scara, scene: Scene, *, goal=None, start=None, crossover_deg: float = 10.0,
              safe: bool = False, margin: float = 0.0, tolerance: float = 5e-4,
              memory_limit: int | None = budget.DEFAULT_MEMORY_LIMIT, allow_robot_mismatch: bool = False,
              extra_bytes_per_cell: float = 0.0) -> DualGrid:
    """The two matrices of a scene as :func:`plan` fills them (Steps 1-7 before the fill).

    Same arguments and errors as :func:`plan`; ``extra_bytes_per_cell`` is what a
    caller (the metric search) needs per cell on top, counted in ``memory_limit``.

    Returns
    -------
    DualGrid

    Examples
    --------
    >>> from scara_lib import load_robot, load_scene
    >>> g = dual_grid(load_robot("cobra600"), load_scene("fig08_environment"))
    >>> g.free.shape, g.cross.shape, g.edges is None, int(g.goals.sum())
    ((2, 69, 69, 34), (69, 69, 34), True, 2)
    """
    return _dual_grid(robot, scene, goal=goal, start=start, crossover_deg=crossover_deg, safe=safe, margin=margin,
                      tolerance=tolerance, memory_limit=memory_limit, allow_robot_mismatch=allow_robot_mismatch,
                      extra_bytes_per_cell=extra_bytes_per_cell, keep_clearance=True)


def _dual_grid(robot, scene, *, goal, start, crossover_deg, safe, margin, tolerance, memory_limit,
               allow_robot_mismatch, extra_bytes_per_cell, keep_clearance) -> DualGrid:
    """:func:`dual_grid`; without ``keep_clearance`` the grid's ``clearance`` is None in safe
    mode too (:func:`plan` does not need the (2, F, C, H) array: 147 MB at 5 mm cells)."""
    crossover_deg, safe, margin, tolerance, memory_limit = check_planner_options(
        robot, scene, crossover_deg, safe, margin, tolerance, memory_limit, allow_robot_mismatch)
    t0 = time.perf_counter()
    size = WorkspaceGrid.for_robot(robot, scene.cell_size, c1=scene.c1, c2=scene.c2)
    budget.check(size.n_cells, budget.dual_grid_bytes(safe, len(scene.obstacles), extra_bytes_per_cell),
                 limit=memory_limit, what=f"a dual grid of {' x '.join(map(str, size.shape))} cells at cell_size = "
                                          f"{size.relation} m")
    ws = discretize(robot, scene, goal=goal, start=start, memory_limit=None)
    grid = ws.grid
    t1 = time.perf_counter()
    ik = column_ik(robot, grid)
    both = (ik.reason == IKReason.OK).all(axis=0)
    band = crossover_mask(np.where(np.isnan(ik.theta2[0]), 0.0, ik.theta2[0]), crossover_deg) & both
    s0 = (ws.start_elbow.index,) + tuple(int(v) for v in ws.start_cell)
    g = tuple(int(v) for v in ws.goal_cell)
    goal_q, goal_valid, goal_reason = goal_configurations(robot, ws.goal)
    thr = margin + tolerance / 2
    start_cl = float(configuration_clearance(robot, ws.boxes, *ws.start_q).clearance)
    problem = None
    if safe:
        # the masks' own arrays, edited in place (copies would be hundreds of MB at 5 mm cells)
        free, edges, cross, by_link = safe_cell_arrays(robot, grid, ws.boxes, ik, band, margin=margin,
                                                        tolerance=tolerance, by_link=True)
        goal_cl = np.array([float(configuration_clearance(robot, ws.boxes, *q).clearance) for q in goal_q])
        goal_ok = goal_valid & (goal_cl >= thr)
        by_link[s0] = start_cl
        for k in (0, 1):
            if goal_ok[k]:
                by_link[(k,) + g] = goal_cl[k]
        clearance = by_link.array() if keep_clearance else None
        if start_cl < thr:
            problem = (Unreached.START_BELOW_MARGIN, mm(start_cl))
    else:
        if not pose_free(robot, ws, *ws.start_q):
            raise ValueError(start_collision_message(robot, ws))
        free = cell_masks(robot, ws, ik)
        cross = np.broadcast_to(band[..., None], free.shape[1:]).copy()
        edges, clearance, by_link = None, None, None
        goal_ok = goal_valid & np.array([bool(pose_free(robot, ws, *q)) for q in goal_q])
    seam = _seam_moves(ik, grid.shape)
    if seam is not None:
        edges = seam if edges is None else np.logical_and(edges, seam, out=edges)     # in place: the fill's layout
    # the start and goal states are their own configurations (module docstring)
    free[s0] = True
    for k in (0, 1):
        free[(k,) + g] = goal_ok[k] if (k,) + g != s0 else True
    cross[g] = False                       # both goal states are goals: no elbow change there
    goals = np.zeros(free.shape, dtype=bool)
    for k in (0, 1):
        goals[(k,) + g] = goal_ok[k]
    if s0[1:] == g and goal_ok[s0[0]] and safe:
        # the start cell is the goal cell: the move inside it must keep the margin too
        goals[s0] = bool(certify_segments(robot, ws.boxes, ws.start_q, goal_q[s0[0]][None], margin=margin,
                                          tolerance=tolerance)[0])
    if problem is None and not goals.any():
        problem = goal_problem(robot, ws.boxes, ws.goal, goal_ok, goal_reason)
    parts = dict(workspace=ws, ik=ik, free=free, goals=goals, cross=cross, band=band, goal_q=goal_q,
                 goal_ok=goal_ok, start_clearance=start_cl, clearance=clearance, problem=problem, safe=safe,
                 margin=float(margin), tolerance=float(tolerance), crossover_deg=float(crossover_deg))
    if safe and (problem is None or problem[0] is not Unreached.START_BELOW_MARGIN):
        # certified on a grid without edges (a DualGrid makes its arrays read-only), in place
        _certify_around(robot, DualGrid(edges=None, **parts), edges, [s0] + [(k,) + g for k in (0, 1) if goal_ok[k]],
                        by_link)
    dg = DualGrid(edges=edges, **parts)
    t2 = time.perf_counter()
    object.__setattr__(dg, "timings", _checks.FrozenMap({"discretisation": t1 - t0, "masks": t2 - t1}))
    return dg


def _certify_around(robot: Scara, dg: DualGrid, edges: np.ndarray, special, clearance: CellClearance) -> None:
    """Safe mode: the moves into and out of the start and goal states, certified from their own
    configurations (the masks certified the cell centres', which the robot is not at), in place."""
    F, C, H = dg.grid.shape
    for st in special:
        k, cell = st[0], np.array(st[1:])
        q_a = dg.configuration(*st)
        targets, moves = [], []
        for i, mv in enumerate(MOVES):
            n = cell + mv
            edges[(k, i) + tuple(cell)] = False
            if np.all(n >= 0) and np.all(n < (F, C, H)) and dg.free[(k,) + tuple(n)]:
                targets.append(dg.configuration(k, *(int(v) for v in n)))
                moves.append((i, tuple(int(v) for v in n)))
        if not targets:
            continue
        targets = np.array(targets)
        ok = certify_segments(robot, dg.workspace.boxes, q_a, targets, margin=dg.margin, tolerance=dg.tolerance,
                              clearance_from=clearance[st],
                              clearance_to=[clearance[(k,) + n] for _, n in moves])
        ok &= np.abs(targets[:, 0] - q_a[0]) <= math.pi          # no move across the θ1 seam
        for (i, n), allowed in zip(moves, ok):
            edges[(k, i) + tuple(cell)] = bool(allowed)
            edges[(k, i ^ 1) + n] = bool(allowed)        # MOVES pairs each move with its opposite: i ^ 1


# ---------------------------------------------------------------- the fill and the walk back on bare arrays
def _graph_of(free, cross, start_elbow, start_cell, goal_cell, edges) -> StateGraph:
    """The StateGraph of :func:`dual_fill`'s arguments, checked (clear errors, not numpy's)."""
    if not isinstance(free, np.ndarray) or free.dtype != bool or free.ndim != 4 or free.shape[0] != 2:
        raise _checks.InputError(f"free must be a boolean array of shape (2, F, C, H), got {_checks.show(free)}")
    _, F, C, H = free.shape
    if not isinstance(cross, np.ndarray) or cross.dtype != bool or cross.shape not in ((F, C), (F, C, H)):
        raise _checks.InputError(f"cross must be a boolean array of shape ({F}, {C}) or ({F}, {C}, {H}), "
                                 f"got {_checks.show(cross)}")
    cells = []
    for name, cell in (("start_cell", start_cell), ("goal_cell", goal_cell)):
        cell = _checks.cell(cell, name)
        if not all(0 <= v < n for v, n in zip(cell, (F, C, H))):
            raise _checks.InputError(f"{name} {cell} is outside the matrices of shape {(F, C, H)}")
        cells.append(cell)
    k = Elbow.coerce(start_elbow, "start_elbow").index
    goals = np.zeros(free.shape, dtype=bool)
    goals[(slice(None),) + cells[1]] = True
    linked = np.broadcast_to(cross[..., None], (F, C, H)) if cross.ndim == 2 else cross
    start_free = free.copy()
    start_free[(k,) + cells[0]] = True                       # the start is entered whether free or not
    return StateGraph(free=start_free, moves=MOVES, start=(k,) + cells[0], goals=goals, edges=edges,
                      linked=np.ascontiguousarray(linked))


def dual_fill(free: np.ndarray, cross: np.ndarray, start_elbow, start_cell, goal_cell, *, edges=None):
    """Steps 1-6 on bare arrays: the two matrices filled level by level, linked in the band.

    Parameters
    ----------
    free : ndarray of bool, (2, F, C, H)
        Where each elbow can be (``free[elbow.index]``).
    cross : ndarray of bool, (F, C) or (F, C, H)
        Columns (or cells) of the crossover band: a state reached there is also
        reached, with the same value, in the other matrix, where that one is free.
    start_elbow : Elbow (or 1 / 2)
    start_cell, goal_cell : (f, c, h)
    edges : ndarray of bool, (2, 6, F, C, H), optional
        The allowed moves (``edges[k, i, f, c, h]``: from (f, c, h) by ``MOVES[i]``
        with elbow ``k``); by default every move into a free cell.

    Returns
    -------
    dist : ndarray of int32, (2, F, C, H)
        Steps from the start, -1 where never reached.
    reached_at : int or None
        The level at which the goal cell was reached in either matrix.
    levels : int
        The number of levels filled.

    Examples
    --------
    >>> free = np.ones((2, 1, 5, 1), bool); free[0, 0, 2] = False
    >>> cross = np.zeros((1, 5), bool); cross[0, 1] = cross[0, 3] = True
    >>> dist, at, _ = dual_fill(free, cross, 1, (0, 0, 0), (0, 4, 0))
    >>> at, dist[:, 0, :, 0].tolist()
    (4, [[0, 1, -1, 3, 4], [2, 1, 2, 3, 4]])
    """
    lv = fill_levels(_graph_of(free, cross, start_elbow, start_cell, goal_cell, edges))
    return np.array(lv.dist), lv.reached_at, lv.n_levels


def backtrack(dist: np.ndarray, cross_ok: np.ndarray, start_elbow, start_cell, goal_cell, *,
              edges=None) -> np.ndarray:
    """Step 7 on bare arrays: from the goal through decreasing values, the fewest elbow switches.

    Parameters
    ----------
    dist : ndarray of int, (2, F, C, H)
        The filled matrices of :func:`dual_fill` (-1 never reached).
    cross_ok : ndarray of bool, (F, C) or (F, C, H)
        The crossover columns (or cells) given to :func:`dual_fill`.
    start_elbow : Elbow (or 1 / 2)
    start_cell, goal_cell : (f, c, h); the goal must have been reached.
    edges : ndarray of bool, (2, 6, F, C, H), optional
        The allowed moves given to :func:`dual_fill`; the path uses no other.

    Returns
    -------
    ndarray of int64, (N, 4)
        Waypoints ``(f, c, h, T)``, start first, ``T`` the elbow (1 or 2).
    """
    if not isinstance(dist, np.ndarray) or dist.ndim != 4 or dist.shape[0] != 2 or dist.dtype.kind not in "iu":
        raise _checks.InputError(f"dist must be the (2, F, C, H) integer matrices of dual_fill, "
                                 f"got {_checks.show(dist)}")
    graph = _graph_of(dist >= 0, cross_ok, start_elbow, start_cell, goal_cell, edges)
    goal_cell = _checks.cell(goal_cell, "goal_cell")
    if max(dist[(0,) + goal_cell], dist[(1,) + goal_cell]) < 0:
        raise ValueError(f"the goal cell {goal_cell} was not reached in dist: there is no path to backtrack")
    if dist[graph.start] != 0:
        raise ValueError(f"the start state (cell {graph.start[1:]}, elbow {graph.start[0] + 1}) does not hold 0 in dist")
    fg = flat(graph)
    d = np.full(fg.allowed.size, -1, dtype=np.int32)
    fg.inner(d)[...] = dist
    end = int(max(dist[(0,) + goal_cell], dist[(1,) + goal_cell]))
    states = walk_back(graph, Levels(dist=dist, reached_at=end, n_levels=end + 1, n_reached=0, flat=fg, flat_dist=d))
    return as_waypoints(states)


# ---------------------------------------------------------------- the result
@dataclass(frozen=True, eq=False, kw_only=True)
class PlanResult(PathResult):
    """The outcome of :func:`plan`: a :class:`~scara_lib.planners.result.PathResult` and the paper's matrices.

    Attributes (besides those of every result)
    ------------------------------------------
    waypoints : ndarray (N, 4) int
        ``(f, c, h, T)``, start first; an elbow change is two consecutive waypoints
        at the same cell with different ``T``.
    values : ndarray (2, F, C, H) int32
        The two filled matrices in the paper's encoding (-1 obstacle, -2 start,
        -3 goal where not reached, step counts elsewhere, 0 unreached); written
        over the fill's own distances (a view of its padded buffer, not a copy).
    free : ndarray (2, F, C, H) bool
        The states the collision rule allows.
    cross : ndarray (F, C, H) bool
        Where the two matrices are linked.
    workspace : Workspace
    crossover_deg : float
    """

    values: np.ndarray
    free: np.ndarray
    cross: np.ndarray
    workspace: Workspace
    crossover_deg: float = 10.0

    _arrays = PathResult._arrays + ("values", "free", "cross")
    _move_word = "iterations"

    @property
    def grid(self) -> WorkspaceGrid:
        return self.workspace.grid

    @property
    def label(self) -> str:
        return "dual grid, safe" if self.safe else "dual grid"


def plan(robot: Scara, scene: Scene, *, goal=None, start=None, crossover_deg: float = 10.0,
         safe: bool = False, margin: float = 0.0, tolerance: float = 5e-4,
         memory_limit: int | None = budget.DEFAULT_MEMORY_LIMIT, allow_robot_mismatch: bool = False) -> PlanResult:
    """Plan the end effector from the start configuration to the goal (Steps 1-7, module docstring).

    Parameters
    ----------
    robot : Scara
    scene : Scene
    goal : (x, y, z), optional
        Overrides ``scene.goal`` (frame 0, metres).
    start : (θ1, θ2, d), optional
        Overrides ``scene.start`` (radians, metres).
    crossover_deg : float
        Half-width of the band around θ2 = 0° and 180° where the two matrices
        are linked (the paper uses 10°).
    safe : bool
        False (default): the paper's cell rule (no link overlaps a -1 cell: every
        waypoint clear of the boxes; the motion between waypoints unchecked).
        True: every state and every move keeps ``margin`` on the real geometry
        along its executed motion, certified as :func:`~scara_lib.verify_motion` does.
    margin : float
        Clearance the safe planner keeps, metres (>= 0; only with ``safe``).
    tolerance : float
        :func:`~scara_lib.verify_motion`'s sampling tolerance, metres.
    memory_limit : int or None
        Bytes the plan may need (:mod:`scara_lib.budget`); a larger grid raises
        before allocation.
    allow_robot_mismatch : bool
        A scene names the robot it is made for (``scene.robot``); planning it with
        another robot is an error unless this is True.

    Returns
    -------
    PlanResult
        ``clearance`` and ``motion`` say how close the executed path comes to the
        obstacles on the real geometry; a reached path ends at the goal asked for.

    Raises
    ------
    ValueError
        Start outside the joint limits (or, in the paper's model, in collision),
        start or goal outside the grid, an obstacle on the base, a bad argument
        (the message names it), or a grid over the memory limit.
    """
    dg = _dual_grid(robot, scene, goal=goal, start=start, crossover_deg=crossover_deg, safe=safe, margin=margin,
                    tolerance=tolerance, memory_limit=memory_limit, allow_robot_mismatch=allow_robot_mismatch,
                    extra_bytes_per_cell=0.0, keep_clearance=False)
    ws = dg.workspace
    t2 = time.perf_counter()
    graph = dg.graph()
    # the fill runs even when no goal state exists (Step 2: until no cell holds the value), so the
    # matrices show how far the robot gets; only a start below the margin cannot move at all
    if dg.problem is not None and dg.problem[0] is Unreached.START_BELOW_MARGIN:
        dist = np.full(dg.free.shape, -1, np.int32)
        dist[dg.start_state] = 0
        reached_at, n_reached, n_expanded = None, 1, 0
    else:
        lv = fill_levels(graph, writeable=True)
        dist, reached_at, n_reached = lv.dist, lv.reached_at, lv.n_reached
        n_expanded = n_reached - (int(np.count_nonzero(lv.dist == lv.n_levels - 1)) if lv.n_levels > 1 else 0)
    t3 = time.perf_counter()
    common = dict(free=dg.free, cross=dg.cross, workspace=ws, crossover_deg=dg.crossover_deg,
                  goal=tuple(ws.goal), safe=dg.safe, margin=dg.margin, tolerance=dg.tolerance, n_reached=n_reached,
                  n_expanded=n_expanded)
    if reached_at is None:
        common["values"] = ws.matrices(over=dist)
        code, detail = dg.problem if dg.problem is not None else (Unreached.CUT_OFF, "")
        return PlanResult(reached=False, reason=unreached_reason(code, safe=dg.safe, margin=dg.margin, detail=detail),
                          reason_code=code, **empty_path(4), **common,
                          timings={**dg.timings, "fill": t3 - t2, "backtrack": 0.0, "verify": 0.0})
    states, joints = dg.path_joints(walk_back(graph, lv))
    common["values"] = ws.matrices(over=dist)          # the levels are no longer needed: the matrices in place
    t4 = time.perf_counter()
    path = finish(robot, ws.boxes, as_waypoints(states), joints, states[:, 0] + 1, dg.tolerance, dg.safe, dg.margin)
    t5 = time.perf_counter()
    return PlanResult(reached=True, reason="", reason_code=None, iterations=int(reached_at), **path, **common,
                      timings={**dg.timings, "fill": t3 - t2, "backtrack": t4 - t3, "verify": t5 - t4})
