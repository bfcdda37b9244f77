"""The dual-grid modified flood fill for a SCARA robot (paper, Steps 1-7).

Two matrices, one per arrival solution (elbow): matrix 1 for θ2 in
[0°, 180°], matrix 2 for θ2 in (180°, 360°).  A cell can be marked in a
matrix only if the inverse kinematics of that solution is valid at the cell's
point and no link of the robot, placed there (eqs. 15-17) and mapped to cells
(eqs. 11-13), lies on an obstacle cell or outside the matrix.  Where θ2 is
within ±``crossover_deg`` of 0° or 180° the two solutions nearly coincide, so
a cell marked in one matrix is also marked, with the same value, in the other
one (when it is free there): that is where the robot can change elbow.

The fast planner here is vectorised with numpy; :mod:`scara_lib.reference_planner`
is the literal, loop-by-loop version of the same steps, used as its oracle.

The collision test of every cell (the cells whose *centres* lie inside a
link's capsule) is :func:`scara_lib.collision.collision_masks`; the matrix
itself and the scene put into it are :mod:`scara_lib.grid`.

Examples
--------
>>> from scara_lib import load_robot, load_scene, plan
>>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
>>> result = plan(robot, scene)
>>> result.reached, result.iterations == len(result.cells) - 1 - result.switches
(True, True)
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from . import _checks
from .collision import ColumnIK, collision_masks, column_ik
from .collision.cells import DEFAULT_CHUNK, MIN_CHUNK, PAIR_BYTES
from .collision.motion import MotionCheck, verify_motion
from .collision.swept import safe_masks
from .data import Scene, as_scene
from .grid import BYTES_PER_CELL, DEFAULT_MEMORY_LIMIT, SAFE_BYTES_PER_CELL, Workspace, WorkspaceGrid, discretize
from .kinematics import Elbow, IKReason, Scara, as_robot

__all__ = ["crossover_mask", "DualGrid", "dual_grid", "PlanResult", "plan", "joint_trajectory", "dual_fill", "backtrack", "MOVES"]
#: the six face moves (Step 3: one component along one axis)
MOVES = _checks.frozen_array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])


# ---------------------------------------------------------------- the crossover band
def crossover_mask(theta2: np.ndarray, crossover_deg: float) -> np.ndarray:
    """True where θ2 lies within ±crossover_deg of 0° or 180° (the paper's 10° band)."""
    band = math.radians(_checks.real(crossover_deg, "crossover_deg", lo=0, hi=90, unit="degrees"))
    t = np.abs(_checks.float_array(theta2, "theta2"))
    # acos near ±1 carries ~1e-8 rad of rounding, so the band edges get a 1e-7 rad tolerance
    return (t <= band + 1e-7) | (t >= math.pi - band - 1e-7)


# ---------------------------------------------------------------- the dual fill (Steps 1-6)
def _check_fill_args(free, cross, start_cell, goal_cell, edges, *, cross_name="cross"):
    """The arrays and cells of dual_fill / backtrack, checked (clear errors, not numpy's)."""
    if not isinstance(free, np.ndarray) or free.dtype != bool or free.ndim != 4 or free.shape[0] != 2:
        raise _checks.InputError(f"free must be a boolean array of shape (2, F, C, H), got {_checks.show(free)}")
    _, F, C, H = free.shape
    if not isinstance(cross, np.ndarray) or cross.dtype != bool or cross.shape not in ((F, C), (F, C, H)):
        raise _checks.InputError(f"{cross_name} must be a boolean array of shape ({F}, {C}) or ({F}, {C}, {H}), "
                                 f"got {_checks.show(cross)}")
    cells = []
    for name, cell in (("start_cell", start_cell), ("goal_cell", goal_cell)):
        cell = _checks.cell(cell, name)
        if not all(0 <= v < n for v, n in zip(cell, (F, C, H))):
            raise _checks.InputError(f"{name} {cell} is outside the matrices of shape {(F, C, H)}")
        cells.append(cell)
    if edges is not None:
        if not isinstance(edges, np.ndarray) or edges.dtype != bool or edges.shape != (2, 6, F, C, H):
            raise _checks.InputError(f"edges must be a boolean array of shape (2, 6, {F}, {C}, {H}), "
                                     f"got {_checks.show(edges)}")
    return free, cross, cells[0], cells[1], edges


def dual_fill(free: np.ndarray, cross: np.ndarray, start_elbow, start_cell, goal_cell, *, edges=None):
    """Steps 1-6: level-by-level fill of the two matrices with elbow crossings.

    Parameters
    ----------
    free : ndarray of bool, (2, F, C, H)
        Where each elbow can be (``free[elbow.index]``), e.g. from
        :func:`scara_lib.collision.collision_masks`.
    cross : ndarray of bool, (F, C) or (F, C, H)
        Columns (or cells) in the crossover band (a state there is marked in
        the other matrix too, with the same value, where that one is free).
    start_elbow : Elbow (or 1 / 2)
    start_cell, goal_cell : (f, c, h)
    edges : ndarray of bool, (2, 6, F, C, H), optional
        Which moves are allowed (``edges[k, i, f, c, h]``: from (f, c, h) by
        ``MOVES[i]`` with elbow ``k``); by default every move into a free cell
        (the paper's model).  The safe planner passes its swept-motion masks.

    Returns
    -------
    dist : ndarray of int32, (2, F, C, H)
        Steps from the start, -1 where never reached.
    reached_at : int or None
        The level at which the goal was reached in either matrix.
    levels : int
        The number of levels filled.

    Examples
    --------
    >>> import numpy as np
    >>> free = np.ones((2, 1, 5, 1), bool); free[0, 0, 2] = False
    >>> cross = np.zeros((1, 5), bool); cross[0, 1] = cross[0, 3] = True
    >>> dist, at, _ = dual_fill(free, cross, 1, (0, 0, 0), (0, 4, 0))
    >>> at, dist[:, 0, :, 0].tolist()
    (4, [[0, 1, -1, 3, 4], [2, 1, 2, 3, 4]])
    """
    start_k = Elbow.coerce(start_elbow, "start_elbow").index
    free, cross, start_cell, goal_cell, edges = _check_fill_args(free, cross, start_cell, goal_cell, edges)
    dp, reached_at, level = _dual_fill_padded(free, cross, start_k, start_cell, goal_cell, edges)
    return np.ascontiguousarray(dp[:, 1:-1, 1:-1, 1:-1]), reached_at, level


def _dual_fill_padded(free, cross, start_k, start_cell, goal_cell, edges):
    """:func:`dual_fill` on checked arguments; the distances stay in their padded
    (2, F + 2, C + 2, H + 2) array (a border of -1), which :func:`_backtrack_padded` reads."""
    K, F, C, H = free.shape
    # pad so that neighbours of any cell are valid flat indices
    P = (F + 2, C + 2, H + 2)
    Pn = P[0] * P[1] * P[2]
    freep = np.zeros((2,) + P, dtype=bool)
    freep[:, 1:-1, 1:-1, 1:-1] = free
    crossp = np.zeros(P, dtype=bool)
    crossp[1:-1, 1:-1, 1:-1] = (cross[..., None] if cross.ndim == 2 else cross) & free[0] & free[1]
    freef = freep.reshape(-1)
    crossf = crossp.reshape(-1)                   # one matrix: index it with state % Pn
    if edges is not None:
        # (state, move) -> allowed, padded like the states; rows are flat states
        edgep = np.zeros((2,) + P + (6,), dtype=bool)
        edgep[:, 1:-1, 1:-1, 1:-1] = np.moveaxis(edges, 1, -1)
        edgef = edgep.reshape(-1, 6)
    dist = np.full(2 * Pn, -1, dtype=np.int32)
    strides = np.array([P[1] * P[2], P[2], 1])
    offs = (MOVES @ strides).astype(np.int64)
    flat = lambda k, cell: k * Pn + int(np.dot(np.asarray(cell) + 1, strides))
    s = flat(start_k, start_cell)
    goals = np.array([flat(0, goal_cell), flat(1, goal_cell)])
    dist[s] = 0
    frontier = np.array([s], dtype=np.int64)     # the start is not cross-marked
    level, reached_at = 0, None
    while frontier.size:
        if np.any(dist[goals] >= 0):
            reached_at = level
            break
        level += 1
        nb = frontier[:, None] + offs[None, :]
        nb = nb[edgef[frontier]] if edges is not None else nb.ravel()
        nb = nb[freef[nb]]
        nb = nb[dist[nb] < 0]
        dist[nb] = level                          # duplicates write the same value
        if nb.size > 0.02 * dist.size:
            nb = np.flatnonzero(dist == level)
        else:                                     # unique, sorted (np.unique's work without its overhead)
            nb.sort()
            nb = nb[np.concatenate(([True], nb[1:] != nb[:-1]))] if nb.size else nb
        # crossings: same cell, other matrix, same value
        cr = nb[crossf[nb % Pn]]
        partner = np.where(cr >= Pn, cr - Pn, cr + Pn)
        partner = partner[dist[partner] < 0]
        dist[partner] = level
        frontier = np.concatenate([nb, partner]) if partner.size else nb
    return dist.reshape((2,) + P), reached_at, level


# ---------------------------------------------------------------- backtracking (Step 7)
def backtrack(dist: np.ndarray, cross_ok: np.ndarray, start_elbow, start_cell, goal_cell, *,
              edges=None) -> np.ndarray:
    """Step 7: backtrack from the goal through decreasing values, switching
    matrix where needed; among shortest paths the one with fewest switches.

    Parameters
    ----------
    dist : ndarray of int32, (2, F, C, H)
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

    1. Walk back from the goal over the states that lie on *some* shortest
       path (a neighbour one value lower in the same matrix, or the same
       cell in the other matrix inside the crossover band).
    2. On those states only, count forward from the start the fewest elbow
       changes ``sw`` needed to get there.
    3. Walk back from the goal following ``sw``: a move whenever one keeps the
       count, an elbow change (switch of T) where none does.
    """
    start_k = Elbow.coerce(start_elbow, "start_elbow").index
    if not isinstance(dist, np.ndarray) or dist.ndim != 4 or dist.shape[0] != 2 or dist.dtype.kind not in "iu":
        raise _checks.InputError(f"dist must be the (2, F, C, H) integer matrices of dual_fill, got {_checks.show(dist)}")
    _, cross_ok, start_cell, goal_cell, edges = _check_fill_args(dist >= 0, cross_ok, start_cell, goal_cell, edges,
                                                                 cross_name="cross_ok")
    if max(dist[(0,) + goal_cell], dist[(1,) + goal_cell]) < 0:
        raise ValueError(f"the goal cell {goal_cell} was not reached in dist: there is no path to backtrack")
    if dist[(start_k,) + start_cell] != 0:
        raise ValueError(f"the start state (cell {start_cell}, elbow {start_k + 1}) does not hold 0 in dist")
    K, F, C, H = dist.shape
    # a padded flat layout (a border of -1 around both matrices): the six neighbours
    # of any state are plain offsets, with no bounds checks
    dp = np.full((2, F + 2, C + 2, H + 2), -1, dtype=np.int32)
    dp[:, 1:-1, 1:-1, 1:-1] = dist
    return _backtrack_padded(dp, cross_ok, start_k, start_cell, goal_cell, edges)


def _backtrack_padded(dp, cross_ok, start_k, start_cell, goal_cell, edges) -> np.ndarray:
    """:func:`backtrack` on checked arguments and the padded distances of :func:`_dual_fill_padded`.

    The fewest-switches counts are kept only for the states on shortest paths (one
    sorted array per level), not for the whole grid: memory in proportion to those states."""
    P = dp.shape[1:]
    Pn = P[0] * P[1] * P[2]
    d = dp.reshape(-1)
    crossp = np.zeros(P, dtype=bool)
    crossp[1:-1, 1:-1, 1:-1] = cross_ok[..., None] if cross_ok.ndim == 2 else cross_ok
    cross_f = crossp.reshape(-1)
    if edges is not None:
        # edge_f[state, i]: the move MOVES[i] out of that (padded, flat) state is allowed
        edgep = np.zeros((2,) + P + (6,), dtype=bool)
        edgep[:, 1:-1, 1:-1, 1:-1] = np.moveaxis(edges, 1, -1)
        edge_f = edgep.reshape(-1, 6)
    strides = np.array([P[1] * P[2], P[2], 1])
    offs = (MOVES @ strides).astype(np.int64)
    flat = lambda k, cell: k * Pn + int(np.dot(np.asarray(cell) + 1, strides))
    goals = [flat(k, goal_cell) for k in (0, 1)]
    L = int(max(d[goals[0]], d[goals[1]]))

    def other(states):
        return np.where(states >= Pn, states - Pn, states + Pn)

    def partners(states, v):
        p = other(states)
        return p[cross_f[states % Pn] & (d[p] == v)]

    def predecessors(states, v):
        """(len(states), 6): the state one move back along each MOVES[i], and whether that
        move is on a shortest path (value v there, the move allowed)."""
        pn = states[:, None] - offs[None, :]
        hit = d[pn] == v
        if edges is not None:
            hit &= edge_f[pn, np.arange(6)[None, :]]
        return pn, hit

    def unique(a):
        a = np.sort(a)
        return a[np.concatenate(([True], a[1:] != a[:-1]))] if a.size else a

    # 1. the states on shortest paths, level by level from the goal
    level = [None] * (L + 1)
    cur = np.array([st for st in goals if d[st] == L], dtype=np.int64)
    level[L] = unique(np.concatenate([cur, partners(cur, L)]))
    for v in range(L, 0, -1):
        pn, hit = predecessors(level[v], v - 1)
        prev = unique(pn[hit])
        level[v - 1] = unique(np.concatenate([prev, partners(prev, v - 1)]))
    # 2. fewest switches from the start, forward over those states; sw[v][j] belongs to
    #    level[v][j] (every predecessor on a shortest path is in the level below, and
    #    every crossing partner in the same level, so a sorted search finds them)
    INF = np.iinfo(np.int32).max // 4
    s0 = flat(start_k, start_cell)
    sw = [None] * (L + 1)
    sw[0] = np.where(level[0] == s0, 0, INF).astype(np.int32)
    for v in range(1, L + 1):
        S = level[v]
        pn, hit = predecessors(S, v - 1)
        below = np.full(pn.shape, INF, dtype=np.int32)
        below[hit] = sw[v - 1][np.searchsorted(level[v - 1], pn[hit])]
        best = below.min(axis=1)
        p = other(S)
        can = cross_f[S % Pn] & (d[p] == v)
        out = best.copy()
        out[can] = np.minimum(best[can], best[np.searchsorted(S, p[can])] + 1)
        sw[v] = out

    def sw_of(state):
        v = int(d[state])
        j = int(np.searchsorted(level[v], state))
        return int(sw[v][j]) if j < level[v].size and level[v][j] == state else INF

    # 3. the walk back
    ends = [st for st in goals if d[st] == L]
    state = min(ends, key=lambda st: (sw_of(st), (st // Pn, st % Pn)))
    path = [state]
    while state != s0:
        v = int(d[state])
        here = sw_of(state)
        nxt = None
        for i, off in enumerate(offs):
            q = state - int(off)
            if d[q] == v - 1 and (edges is None or edge_f[q, i]) and sw_of(q) == here:
                nxt = q
                break
        if nxt is None:
            # no lower neighbour on the best route in this matrix: change elbow here (Step 7)
            nxt = state - Pn if state >= Pn else state + Pn
            assert sw_of(nxt) == here - 1 and d[nxt] == v
        state = int(nxt)
        path.append(state)
    path = np.array(path[::-1], dtype=np.int64)
    k = path // Pn
    f, c, h = np.unravel_index(path % Pn, P)
    return np.stack([f - 1, c - 1, h - 1, k + 1], axis=-1).astype(np.int64)


# ---------------------------------------------------------------- the public planner
@dataclass(frozen=True)
class PlanResult:
    """The outcome of :func:`plan`.

    Attributes
    ----------
    reached : bool
    iterations : int or None
        Number of cell moves (= the value reached at the goal).
    cells : ndarray (N, 4) int
        ``(f, c, h, T)`` waypoints, start first; an elbow change is two
        consecutive waypoints at the same cell with different ``T``.
    joints : ndarray (N, 3)
        ``(θ1, θ2, d)`` per waypoint (``joints[0]`` is the start
        configuration itself, the others the IK of their cell's point).
    points : ndarray (N, 3)
        Frame-0 end-effector points, FK of ``joints``.
    values : ndarray (2, F, C, H) int32
        The two filled matrices in the paper's encoding (-1 obstacle, -2
        start, -3 goal where not reached, step counts elsewhere, 0 unreached).
    free : ndarray (2, F, C, H) bool
        Where each solution can be without collision.
    grid : WorkspaceGrid
    workspace : Workspace
    switches : int
        Number of elbow changes on the path.
    reason : str
        Why the goal was not reached ("" when reached).
    cross : ndarray (F, C) bool, or (F, C, H) in safe mode
        Where the two matrices are linked: the crossover band's columns (in
        safe mode, the cells whose elbow change keeps the margin).
    n_reached : int
        States (cell, elbow) the fill reached.
    crossover_deg : float
        The half-width of the crossover band used, degrees.
    safe, margin : bool, float
        The mode planned in, and the clearance (m) safe mode had to keep.
    clearance : float
        Certified lower bound (metres) of the clearance of the executed motion
        on the real geometry (:func:`~scara_lib.collision.verify_motion`;
        in safe mode at least ``margin``, which the masks certified); negative:
        the path collides that deep.  NaN when not reached.
    motion : MotionCheck or None
        The full check of the executed motion (worst point, per segment).
    timings : mapping
        Seconds spent in "discretisation", "masks", "fill", "backtrack".

    All arrays are read-only.
    """

    reached: bool
    iterations: int | None
    cells: np.ndarray
    joints: np.ndarray
    points: np.ndarray
    values: np.ndarray
    free: np.ndarray
    grid: WorkspaceGrid
    workspace: Workspace
    switches: int
    reason: str
    cross: np.ndarray
    n_reached: int
    crossover_deg: float = 10.0
    safe: bool = False
    margin: float = 0.0
    clearance: float = math.nan
    motion: MotionCheck | None = None
    timings: dict = field(default_factory=dict)

    def __post_init__(self):
        # results are read-only, like FloodFillResult's: a plot or a student
        # cannot change what the planner found
        _checks.freeze_result(self, ("cells", "joints", "points", "values", "free", "cross"))

    @property
    def path_length(self) -> float:
        """Length of the end-effector path through the waypoints, metres."""
        if len(self.points) < 2:
            return 0.0
        return float(np.sum(np.linalg.norm(np.diff(self.points, axis=0), axis=1)))

    def summary(self) -> str:
        """One line: iterations, length and elbow switches (or the reason)."""
        if not self.reached:
            return f"goal not reached: {self.reason} ({self.n_reached} cells reached)"
        line = (f"reached in {self.iterations} iterations, path length {self.path_length:.3f} m, "
                f"{self.switches} elbow switch{'es' if self.switches != 1 else ''}")
        if self.motion is not None and self.clearance < 0:
            line += "; on the real arm it " + self.motion.describe()
        return line


# ---------------------------------------------------------------- the dual grid (before Step 1)
@dataclass(frozen=True)
class DualGrid:
    """The dual grid of a scene, as :func:`scara_lib.plan` builds it (all arrays read-only).

    Attributes
    ----------
    workspace : Workspace
    ik : ColumnIK
    free : ndarray of bool, (2, F, C, H)
        Where each elbow can be.
    cross : ndarray of bool, (F, C) or, in safe mode, (F, C, H)
        Where the elbow may change (the crossover band's columns where both
        elbows are valid; in safe mode the cells whose swing keeps the margin).
    edges : ndarray of bool, (2, 6, F, C, H) or None
        Safe mode: the face moves (``MOVES`` order) that keep the margin, the
        moves out of the start taken from the start configuration (exactly
        the graph of ``plan(safe=True)``); None in the paper's model.
    cell_clearance : ndarray, (2, F, C, H) or None
        Safe mode: clearance of each cell's configuration (a lower bound).
    start_clearance : float
        Safe mode: exact clearance of the start configuration; NaN otherwise.
    safe, margin, tolerance, crossover_deg
        How the grid was built.
    timings : mapping
        Seconds for "discretisation" and "masks".
    """

    workspace: Workspace
    ik: ColumnIK
    free: np.ndarray
    cross: np.ndarray
    edges: np.ndarray | None
    cell_clearance: np.ndarray | None
    start_clearance: float
    safe: bool
    margin: float
    tolerance: float
    crossover_deg: float
    timings: dict = field(default_factory=dict)

    def __post_init__(self):
        _checks.freeze_result(self, ("free", "cross", "edges", "cell_clearance"))

    @property
    def grid(self) -> WorkspaceGrid:
        return self.workspace.grid


def dual_grid(robot: Scara, scene: Scene, *, goal=None, start=None, crossover_deg: float = 10.0,
              safe: bool = False, margin: float = 0.0, tolerance: float = 5e-4,
              memory_limit: int | None = DEFAULT_MEMORY_LIMIT, extra_bytes_per_cell: float = 0.0,
              allow_robot_mismatch: bool = False) -> DualGrid:
    """Discretise a scene and build the masks of the dual grid, the way :func:`scara_lib.plan` does.

    The same steps as ``plan`` before its fill: :func:`~scara_lib.grid.discretize`,
    :func:`~scara_lib.collision.column_ik`, :func:`~scara_lib.planner.crossover_mask`,
    then :func:`~scara_lib.collision.collision_masks` (paper mode) or
    :func:`~scara_lib.collision.safe_masks` (``safe=True``).  Same arguments
    and errors as ``plan``; ``extra_bytes_per_cell`` is what the caller needs
    per cell on top (counted in ``memory_limit``).

    Returns
    -------
    DualGrid

    Examples
    --------
    >>> from scara_lib import load_robot, load_scene
    >>> g = dual_grid(load_robot("cobra600"), load_scene("fig08_environment"))
    >>> g.free.shape, g.cross.shape, g.edges is None
    ((2, 69, 69, 34), (69, 69), True)
    """
    as_robot(robot)
    as_scene(scene)
    crossover_deg = _checks.real(crossover_deg, "crossover_deg", lo=0, hi=90, unit="degrees")
    safe = _checks.flag(safe, "safe")
    margin = _checks.real(margin, "margin", nonneg=True, unit="metres")
    tolerance = _checks.real(tolerance, "tolerance", positive=True, unit="metres")
    memory_limit = _checks.memory_limit(memory_limit)
    extra = _checks.real(extra_bytes_per_cell, "extra_bytes_per_cell", nonneg=True, unit="bytes")
    if not _checks.flag(allow_robot_mismatch, "allow_robot_mismatch"):
        _check_robot_matches(robot, scene)
    if margin and not safe:
        raise ValueError("margin is kept only by the safe planner: pass safe=True as well")
    t0 = time.perf_counter()
    per_cell = ((SAFE_BYTES_PER_CELL + 32 * len(scene.obstacles)) if safe else BYTES_PER_CELL) + extra
    ws = discretize(robot, scene, goal=goal, start=start, memory_limit=memory_limit,
                    bytes_per_cell=per_cell, extra_bytes=MIN_CHUNK * PAIR_BYTES)
    grid = ws.grid
    chunk = DEFAULT_CHUNK if memory_limit is None else int(
        min(DEFAULT_CHUNK, max(MIN_CHUNK, (memory_limit - grid.n_cells * per_cell) // PAIR_BYTES)))
    t1 = time.perf_counter()
    ik = column_ik(robot, grid)
    both = (ik.reason == IKReason.OK).all(axis=0)
    band = crossover_mask(np.where(np.isnan(ik.theta2[0]), 0.0, ik.theta2[0]), crossover_deg) & both
    state0 = (ws.start_elbow.index,) + tuple(int(v) for v in ws.start_cell)
    if safe:
        masks = safe_masks(robot, grid, scene.obstacles, ik, band, margin=margin, tolerance=tolerance)
        free, cross, cl = masks.free, masks.swing, masks.cell_clearance
        start_cl = float(verify_motion(robot, scene.obstacles, [ws.start_q], tolerance=tolerance).clearance)
        edges = _edges_from_start(robot, scene.obstacles, ik, masks, ws, margin, tolerance)
    else:
        free, cross, cl, edges = collision_masks(robot, grid, ws.obstacles, ik=ik, chunk=chunk), band, None, None
        start_cl = math.nan
        if not free[state0]:
            raise ValueError(_start_problem(robot, ws, ik, free))
    t2 = time.perf_counter()
    return DualGrid(workspace=ws, ik=ik, free=free, cross=cross, edges=edges, cell_clearance=cl,
                    start_clearance=start_cl, safe=safe, margin=float(margin), tolerance=float(tolerance),
                    crossover_deg=float(crossover_deg), timings={"discretisation": t1 - t0, "masks": t2 - t1})


def plan(robot: Scara, scene: Scene, *, goal=None, start=None, crossover_deg: float = 10.0,
         safe: bool = False, margin: float = 0.0, tolerance: float = 5e-4,
         memory_limit: int | None = DEFAULT_MEMORY_LIMIT, allow_robot_mismatch: bool = False) -> PlanResult:
    """Plan the end effector from the start configuration to the goal (Steps 1-7).

    Parameters
    ----------
    robot : Scara
    scene : Scene
    goal : (x, y, z), optional
        Overrides ``scene.goal`` (frame 0, metres).
    start : (θ1, θ2, d), optional
        Overrides ``scene.start`` (radians, metres).
    crossover_deg : float
        Half-width of the band around θ2 = 0° and 180° where the two
        matrices are linked (the paper uses 10°).
    safe : bool
        False (default): the paper's cell model, exactly (a link occupies the
        cells whose centres lie in its capsule; moves are not checked).  True:
        every cell and every move of the returned path keeps at least
        ``margin`` clearance on the real geometry along its executed motion
        (:mod:`scara_lib.collision.swept`), by construction.
    margin : float
        Clearance the safe planner keeps, metres (>= 0; only with ``safe``).
    tolerance : float
        Largest displacement of a link point between two samples of a motion
        (safe masks and :func:`~scara_lib.collision.verify_motion`), metres.
    memory_limit : int or None
        Bytes the plan may need (its arrays and the working buffers of its
        chunked loops, see :data:`scara_lib.grid.BYTES_PER_CELL`); a larger
        grid raises before allocation.
    allow_robot_mismatch : bool
        A scene names the robot it is made for (``scene.robot``); planning it
        with a different robot is an error unless this is True (e.g. to try
        a modified arm on a bundled scene on purpose).

    Returns
    -------
    PlanResult
        In both modes ``clearance`` and ``motion`` say how close the executed
        path comes to the obstacles on the real geometry.

    Raises
    ------
    ValueError
        Start outside the joint limits (or, in paper mode, in collision),
        start or goal outside the grid, an obstacle on the base, a bad
        ``crossover_deg``, ``margin`` or ``tolerance``, or a grid over the
        memory limit.
    """
    dg = dual_grid(robot, scene, goal=goal, start=start, crossover_deg=crossover_deg, safe=safe, margin=margin,
                   tolerance=tolerance, memory_limit=memory_limit, allow_robot_mismatch=allow_robot_mismatch)
    t2 = time.perf_counter()
    ws, grid, ik, free, cross, edges = dg.workspace, dg.grid, dg.ik, dg.free, dg.cross, dg.edges
    safe, margin, tolerance, crossover_deg, start_cl = dg.safe, dg.margin, dg.tolerance, dg.crossover_deg, \
        dg.start_clearance
    start_elbow = ws.start_elbow
    state0 = (start_elbow.index,) + tuple(int(v) for v in ws.start_cell)
    if safe and start_cl < margin:
        dist, reached_at = np.full(free.shape, -1, np.int32), None
        dist[state0] = 0
    else:
        dpad, reached_at, _ = _dual_fill_padded(free, cross, start_elbow.index, tuple(int(v) for v in ws.start_cell),
                                                tuple(int(v) for v in ws.goal_cell), edges)
        dist = dpad[:, 1:-1, 1:-1, 1:-1]           # a view: no copy of the largest array
    t3 = time.perf_counter()
    values = ws.matrices()
    mark = dist > 0
    values[mark] = dist[mark]
    n_reached = int(np.count_nonzero(dist >= 0))
    common = dict(values=values, free=free, grid=grid, workspace=ws, cross=cross, n_reached=n_reached,
                  crossover_deg=float(crossover_deg), safe=bool(safe), margin=float(margin))
    if reached_at is None:
        reason = _goal_problem(ws, ik, free)
        if safe:
            reason = (f"the start configuration keeps only {start_cl * 1e3:.1f} mm of clearance, less than "
                      f"the margin of {margin * 1e3:.1f} mm" if start_cl < margin else _safe_problem(reason, margin))
        return PlanResult(reached=False, iterations=None, cells=np.zeros((0, 4), np.int64),
                          joints=np.zeros((0, 3)), points=np.zeros((0, 3)), switches=0, reason=reason,
                          clearance=math.nan, motion=None, **common,
                          timings={**dg.timings, "fill": t3 - t2,
                                   "backtrack": 0.0, "verify": 0.0})
    cells = _backtrack_padded(dpad, cross, start_elbow.index, tuple(int(v) for v in ws.start_cell),
                              tuple(int(v) for v in ws.goal_cell), edges)
    joints = _joints_of(robot, grid, ik, cells, ws.start_q)
    t4 = time.perf_counter()
    motion = verify_motion(robot, scene.obstacles, joints, tolerance=tolerance)
    # both are certified lower bounds; in safe mode the masks certified every motion >= margin
    clearance = max(motion.clearance, float(margin)) if safe else motion.clearance
    t5 = time.perf_counter()
    switches = int(np.count_nonzero(np.diff(cells[:, 3]) != 0))
    return PlanResult(reached=True, iterations=int(reached_at), cells=cells, joints=joints,
                      points=robot.fk(*joints.T), switches=switches, reason="",
                      clearance=float(clearance), motion=motion, **common,
                      timings={**dg.timings, "fill": t3 - t2,
                               "backtrack": t4 - t3, "verify": t5 - t4})


def _check_robot_matches(robot: Scara, scene: Scene) -> None:
    """A scene is made for the robot it names: another one is an error (unless asked for)."""
    try:
        own = scene.load_robot()
    except ValueError:
        own = None
    if own is not None and own == robot:
        return
    if own is None and scene.robot == robot.name:
        return
    named = f"robot file {scene.robot!r}" + (f" ({own.name})" if own is not None else " (which cannot be loaded)")
    raise ValueError(f"scene {scene.name!r} is made for {named}, not for the robot given ({robot.name}); "
                     f"plan it with load_robot({scene.robot!r}) — or pass allow_robot_mismatch=True "
                     "to plan it with this robot on purpose")


def _edges_from_start(robot, boxes, ik: ColumnIK, masks, ws: Workspace, margin, tolerance) -> np.ndarray:
    """The safe masks' moves, with the moves out of the start taken from the start
    configuration itself (not the start cell's centre, which the robot is not at)."""
    edges = masks.edges.copy()
    k = ws.start_elbow.index
    cell = np.asarray(ws.start_cell)
    F, C, H = ws.grid.shape
    for i, mv in enumerate(MOVES):
        n = cell + mv
        edges[(k, i) + tuple(cell)] = False
        if not (np.all(n >= 0) and np.all(n < (F, C, H)) and masks.free[(k,) + tuple(n)]):
            continue
        q_n = (ik.theta1[k, n[0], n[1]], ik.theta2[k, n[0], n[1]], ik.d[n[2]])
        cl = verify_motion(robot, boxes, [ws.start_q, q_n], tolerance=tolerance).clearance
        edges[(k, i) + tuple(cell)] = cl >= margin
    return edges


def _safe_problem(reason: str, margin: float) -> str:
    """The paper-model reason, said for the safe planner."""
    keep = f"keeps a clearance of {margin * 1e3:.1f} mm" if margin else "stays clear of the obstacles"
    if reason.startswith("no solution is free at the goal"):
        return f"safe mode: no configuration at the goal {keep} on the real geometry"
    if reason.startswith("the goal is cut off"):
        return (f"safe mode: no motion that {keep} on the real geometry leads to the goal "
                "(a passage is narrower than the arm plus the margin, or the elbow cannot change)")
    return reason


def _joints_of(robot, grid, ik: ColumnIK, cells, start_q) -> np.ndarray:
    f, c, h, T = cells.T
    k = T - 1
    joints = np.stack([ik.theta1[k, f, c], ik.theta2[k, f, c], ik.d[h]], axis=-1)
    joints[0] = start_q
    return joints


def _start_problem(robot, ws: Workspace, ik: ColumnIK, free) -> str:
    k = ws.start_elbow.index
    f, c, h = (int(v) for v in ws.start_cell)
    q = ws.start_q
    where = (f"start configuration (θ1 = {math.degrees(q[0]):.2f}°, θ2 = {math.degrees(q[1]):.2f}°, "
             f"d = {q[2]:.4f} m) in cell (f, c, h) = ({f}, {c}, {h}), solution {k + 1}")
    if ws.obstacles[f, c, h]:
        return f"{where}: the end effector is inside an obstacle"
    r = ik.reason_at(ws.start_elbow, f, c, h)
    if r != IKReason.OK:
        return f"{where}: the cell's centre is not reachable with this elbow ({r.label})"
    return f"{where}: the robot's links collide with an obstacle there"


def _goal_problem(ws: Workspace, ik: ColumnIK, free) -> str:
    f, c, h = (int(v) for v in ws.goal_cell)
    if ws.obstacles[f, c, h]:
        return "the goal is inside an obstacle"
    reasons = [ik.reason_at(elbow, f, c, h) for elbow in Elbow]
    if all(r == IKReason.OUT_OF_REACH for r in reasons):
        return "the goal is outside the robot's reach"
    if all(r != IKReason.OK for r in reasons):
        return "the goal needs joint values outside the limits (" + ", ".join(
            f"solution {k + 1}: {r.label}" for k, r in enumerate(reasons)) + ")"
    if not free[:, f, c, h].any():
        return "no solution is free at the goal: the links collide with an obstacle there"
    return "the goal is cut off: no collision-free path leads to it"


# ---------------------------------------------------------------- joint trajectory
def joint_trajectory(result: PlanResult, *, step_time: float = 1.0, switch_time: float | None = None):
    """The waypoints' joints as a trajectory against time.

    Parameters
    ----------
    result : PlanResult
    step_time : float
        Time for one cell move, seconds.
    switch_time : float, optional
        Time for an elbow change (defaults to ``step_time``).

    Returns
    -------
    t : ndarray (N,)
        Time of each waypoint.
    q : ndarray (N, 3)
        ``(θ1, θ2, d)``.
    switches : ndarray of int
        Indices ``i`` where the elbow changes between waypoint ``i - 1`` and ``i``.
    """
    if not isinstance(result, PlanResult):
        raise _checks.InputError(f"result must be a PlanResult (from plan), got {_checks.show(result)}")
    step_time = _checks.real(step_time, "step_time", positive=True, unit="seconds")
    switch_time = step_time if switch_time is None else _checks.real(switch_time, "switch_time", positive=True,
                                                                     unit="seconds")
    T = result.cells[:, 3]
    sw = np.flatnonzero(np.diff(T) != 0) + 1
    dt = np.full(max(len(T) - 1, 0), float(step_time))
    dt[sw - 1] = switch_time
    t = np.concatenate([[0.0], np.cumsum(dt)]) if len(T) else np.zeros(0)
    return t, result.joints.copy(), sw
