"""The dual-grid modified flood fill for a SCARA robot (paper, Steps 1-7).

Two matrices, one per arrival solution (elbow): matrix 1 for θ2 in
[0°, 180°], matrix 2 for θ2 in [180°, 360°).  A cell can be marked in a
matrix only if the inverse kinematics of that solution is valid at the cell's
point and no link of the robot, placed there (eqs. 15-17) and mapped to cells
(eqs. 11-13), lies on an obstacle cell or outside the matrix.  Where θ2 is
within ±``crossover_deg`` of 0° or 180° the two solutions nearly coincide, so
a cell marked in one matrix is also marked, with the same value, in the other
one (when it is free there): that is where the robot can change elbow.

The fast planner here is vectorised with numpy; :mod:`scara_lib.reference_planner`
is the literal, loop-by-loop version of the same steps, used as its oracle.

Cells occupied by a link are the cells whose *centres* lie inside its capsule
(within ``radius`` of its axis segment).  For the vectorised test the model's
structure is used: links 1 and 2 are horizontal, so their cells depend only on
the column (f, c) and the solution; the quill is vertical above the end
effector, so its test is a run of layers in the columns around (f, c).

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

from .data import Scene
from .grid import DEFAULT_MEMORY_LIMIT, WorkspaceGrid
from .kinematics import Elbow, IKReason, Scara, numeric, solution_of

__all__ = ["Workspace", "discretize", "collision_masks", "crossover_mask", "PlanResult", "plan",
           "joint_trajectory", "dual_fill", "backtrack", "EPS2", "MOVES"]

#: squared-distance slack (m²) so that a cell centre exactly on a capsule's
#: surface counts as inside, the same way in the fast and the literal tests
EPS2 = 1e-12
#: the six face moves (Step 3: one component along one axis)
MOVES = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])


# ---------------------------------------------------------------- discretisation (Fig. 11, 12)
@dataclass(frozen=True)
class Workspace:
    """A scene discretised for a robot (Fig. 11).

    Attributes
    ----------
    grid : WorkspaceGrid
    obstacles : ndarray of bool, (F, C, H)
        Cells an obstacle box overlaps (-1 in the paper's matrices).
    start_q : (θ1, θ2, d)
        Start configuration.
    start_cell, goal_cell : (3,) int arrays
        The cell holding the start's end-effector point and the goal cell.
    start_solution : int
        1 or 2, the arrival solution of the start configuration.
    goal : (x, y, z)
        The goal point, frame 0.
    """

    grid: WorkspaceGrid
    obstacles: np.ndarray
    start_q: tuple[float, float, float]
    start_cell: np.ndarray
    start_solution: int
    goal_cell: np.ndarray
    goal: tuple[float, float, float]

    def matrices(self) -> np.ndarray:
        """The two matrices of Fig. 12 before the fill, (2, F, C, H) int32.

        -1 obstacle, -2 the start (in its solution's matrix only), -3 the goal
        (in both), 0 elsewhere.
        """
        m = np.where(self.obstacles, -1, 0).astype(np.int32)
        m = np.stack([m, m.copy()])
        m[(slice(None),) + tuple(self.goal_cell)] = -3
        m[(self.start_solution - 1,) + tuple(self.start_cell)] = -2
        return m


def discretize(robot: Scara, scene: Scene, *, goal=None, start=None,
               memory_limit: int | None = DEFAULT_MEMORY_LIMIT) -> Workspace:
    """Put a scene into the matrix (Figs. 9-11): obstacles -1, start -2, goal -3.

    Raises
    ------
    ValueError
        Start outside the joint limits, start or goal outside the grid, an
        obstacle overlapping the fixed base column, or a grid over the
        memory limit (raised before the grid is allocated).
    """
    goal = scene.goal if goal is None else tuple(float(v) for v in goal)
    start = scene.start if start is None else tuple(float(v) for v in start)
    if len(goal) != 3 or not all(math.isfinite(v) for v in goal):
        raise ValueError(f"goal must be three finite numbers (x, y, z) in metres, got {goal!r}")
    if len(start) != 3 or not all(math.isfinite(v) for v in start):
        raise ValueError(f"start must be three finite numbers (θ1, θ2, d), got {start!r}")
    if not robot.joints_within_limits(*start):
        raise ValueError(f"start configuration (θ1 = {math.degrees(start[0]):.2f}°, "
                         f"θ2 = {math.degrees(start[1]):.2f}°, d = {start[2]:.4f} m) is outside the joint limits")
    grid = WorkspaceGrid.for_robot(robot, scene.cell_size, c1=scene.c1, c2=scene.c2, memory_limit=memory_limit)
    obstacles = grid.voxelize(scene.obstacles)
    _check_base(robot, grid, scene.obstacles)
    p_start = robot.fk(*start)
    try:
        start_cell = grid.to_cell(*p_start)
    except ValueError as exc:
        raise ValueError(f"start: {exc}") from None
    try:
        goal_cell = grid.to_cell(*goal)
    except ValueError as exc:
        raise ValueError(f"goal: {exc}") from None
    return Workspace(grid=grid, obstacles=obstacles, start_q=start, start_cell=start_cell,
                     start_solution=int(solution_of(start[1])), goal_cell=goal_cell, goal=goal)


def _check_base(robot: Scara, grid: WorkspaceGrid, boxes) -> None:
    """An obstacle that overlaps the fixed base column is an error in the scene."""
    base = robot.links.get("base")
    if base is None:
        return
    p0, p1 = np.asarray(base.p0, float), np.asarray(base.p1, float)
    for box in boxes:
        # closest point of the box to the base axis, sampled finely along the axis
        t = np.linspace(0.0, 1.0, 64)[:, None]
        axis = p0 + t * (p1 - p0)
        closest = np.clip(axis, box.lo, box.hi)
        if np.min(np.sum((axis - closest) ** 2, axis=1)) < base.radius**2:
            raise ValueError(f"obstacle {box.name or box} overlaps the robot's fixed base column "
                             f"(radius {base.radius} m around the z0 axis): move it away from the base")


# ---------------------------------------------------------------- collision masks
@dataclass(frozen=True)
class ColumnIK:
    """Inverse kinematics of every column (f, c), both solutions.

    ``theta1``, ``theta2``: (2, F, C) radians (NaN out of reach);
    ``reason``: (2, F, C) :class:`IKReason` codes of the angle checks;
    ``d``: (H,) the stroke each layer needs; ``d_ok``: (H,) bool.
    """

    theta1: np.ndarray
    theta2: np.ndarray
    reason: np.ndarray
    d: np.ndarray
    d_ok: np.ndarray

    def reason_at(self, k: int, f: int, c: int, h: int) -> IKReason:
        """The IK reason code of solution ``k`` (0 or 1) at one cell."""
        r = IKReason(int(self.reason[k, f, c]))
        if r == IKReason.OK and not self.d_ok[h]:
            return IKReason.D_LIMIT
        return r


def column_ik(robot: Scara, grid: WorkspaceGrid) -> ColumnIK:
    """IK (eq. 23) for every column and layer, exploiting that θ1, θ2 depend on
    (x, y) only and d on z only."""
    F, C, H = grid.shape
    f, c = np.meshgrid(np.arange(F), np.arange(C), indexing="ij")
    p = grid.e_to_0(grid.cell_to_e(f, c, 0))
    z_mid = robot.b - robot.e - 0.5 * (robot.d_limits[0] + robot.d_limits[1])
    q, valid, reason = robot.ik(p[..., 0], p[..., 1], z_mid)
    z_h = grid.e_to_0(grid.cell_to_e(0, 0, np.arange(H)))[:, 2]
    d_h = np.asarray(numeric()["d"](z_h, robot.b, robot.e), dtype=float)      # eq. 23: d(z)
    return ColumnIK(theta1=q[..., 0], theta2=q[..., 1], reason=reason, d=d_h,
                    d_ok=robot.within(d_h, robot.d_limits))


def crossover_mask(theta2: np.ndarray, crossover_deg: float) -> np.ndarray:
    """True where θ2 lies within ±crossover_deg of 0° or 180° (the paper's 10° band)."""
    band = math.radians(crossover_deg)
    t = np.abs(theta2)
    # acos near ±1 carries ~1e-8 rad of rounding, so the band edges get a 1e-7 rad tolerance
    return (t <= band + 1e-7) | (t >= math.pi - band - 1e-7)


def _seg_dist2(px, py, ax, ay, bx, by):
    """Squared distance from points (px, py) to segments a-b, broadcasting."""
    ux, uy = bx - ax, by - ay
    L2 = ux * ux + uy * uy
    t = ((px - ax) * ux + (py - ay) * uy) / np.where(L2 > 0, L2, 1.0)
    t = np.clip(t, 0.0, 1.0)
    dx, dy = px - ax - t * ux, py - ay - t * uy
    return dx * dx + dy * dy


def collision_masks(robot: Scara, grid: WorkspaceGrid, obstacles: np.ndarray, *,
                    ik: ColumnIK | None = None, chunk: int = 4_000_000) -> np.ndarray:
    """Where each solution can be without collision, for all cells at once.

    Parameters
    ----------
    robot : Scara
    grid : WorkspaceGrid
    obstacles : ndarray of bool, (F, C, H)
    ik : ColumnIK, optional
        Precomputed :func:`column_ik`.
    chunk : int
        Bound on the number of point-segment pairs evaluated at once (memory).

    Returns
    -------
    free : ndarray of bool, (2, F, C, H)
        ``free[k]`` is where the end effector can be with solution ``k + 1``:
        the IK is valid there (eq. 23) and no link overlaps an obstacle cell.
    """
    F, C, H = grid.shape
    ik = column_ik(robot, grid) if ik is None else ik
    col_ok = ik.reason == IKReason.OK                                   # (2, F, C)
    free = col_ok[..., None] & ik.d_ok[None, None, None, :] & ~obstacles[None]
    y_f, x_c, z_h = grid.axes_0()
    occupied = obstacles

    # -- links 1 and 2: horizontal capsules, depend on (f, c) and the solution only
    t1 = np.where(col_ok, ik.theta1, 0.0)
    t2 = np.where(col_ok, ik.theta2, 0.0)
    segs = robot.link_segments(t1, t2, 0.0)
    arm_hit = np.zeros((2, F, C), dtype=bool)
    for name, cap in robot.links.items():
        if cap.frame not in (1, 2):
            continue
        p0, p1, r = segs[name]
        z_link = float(p0[0, 0, 0, 2])
        # per obstacle column, the largest horizontal slack r² - Δz² over its obstacle layers
        dz2 = (z_h - z_link) ** 2
        slack = np.where(occupied & (dz2 <= r * r + EPS2)[None, None, :], r * r - dz2[None, None, :], -np.inf)
        slack = slack.max(axis=2)                                       # (F, C)
        of, oc = np.nonzero(np.isfinite(slack))
        if of.size == 0:
            continue
        ox, oy, os2 = x_c[oc], y_f[of], slack[of, oc] + EPS2
        kk, ff, cc = np.nonzero(col_ok & ~arm_hit)
        if kk.size == 0:
            continue
        ax, ay = p0[kk, ff, cc, 0], p0[kk, ff, cc, 1]
        bx, by = p1[kk, ff, cc, 0], p1[kk, ff, cc, 1]
        hit = np.zeros(kk.size, dtype=bool)
        step = max(1, chunk // max(1, of.size))
        for i in range(0, kk.size, step):
            s = slice(i, i + step)
            d2 = _seg_dist2(ox[None, :], oy[None, :], ax[s, None], ay[s, None], bx[s, None], by[s, None])
            hit[s] = np.any(d2 <= os2[None, :], axis=1)
        arm_hit[kk[hit], ff[hit], cc[hit]] = True
    free &= ~arm_hit[..., None]

    # -- the quill: vertical capsule above the end effector, the same for both solutions
    cap = robot.links.get("link3")
    if cap is not None:
        # frame 3 has z pointing down: frame-0 heights z_ee - p.z
        lo = -max(cap.p0[2], cap.p1[2])
        hi = -min(cap.p0[2], cap.p1[2])
        quill_hit = _quill_collisions(occupied, grid, lo, hi, cap.radius)
        free &= ~quill_hit[None]
    return free


def _quill_collisions(occupied: np.ndarray, grid: WorkspaceGrid, lo: float, hi: float, r: float) -> np.ndarray:
    """(F, C, H) True where a vertical capsule from z_ee + lo to z_ee + hi
    (radius r) above the cell's centre meets an obstacle cell or leaves the matrix."""
    F, C, H = grid.shape
    s, dz = grid.relation, grid.dz
    m = int(math.floor(r / s + 1e-9))
    # out of the matrix counts as obstacle: pad every side
    kmin_all, kmax_all = [], []
    offsets = []
    for u in range(-m, m + 1):
        for v in range(-m, m + 1):
            h2 = (u * u + v * v) * s * s
            if h2 > r * r + EPS2:
                continue
            w = math.sqrt(r * r + EPS2 - h2)
            kmin = math.ceil((lo - w) / dz - 1e-9)
            kmax = math.floor((hi + w) / dz + 1e-9)
            offsets.append((u, v, kmin, kmax))
            kmin_all.append(kmin)
            kmax_all.append(kmax)
    pad_lo, pad_hi = max(0, -min(kmin_all)), max(0, max(kmax_all))
    occ = np.ones((F + 2 * m, C + 2 * m, H + pad_lo + pad_hi), dtype=bool)
    occ[m:m + F, m:m + C, pad_lo:pad_lo + H] = occupied
    # prefix sums along h: obstacles in layers [h + kmin, h + kmax] of a column
    cs = np.zeros(occ.shape[:2] + (occ.shape[2] + 1,), dtype=np.int32)
    np.cumsum(occ, axis=2, out=cs[..., 1:])
    hit = np.zeros((F, C, H), dtype=bool)
    hh = np.arange(H) + pad_lo
    for u, v, kmin, kmax in offsets:
        block = cs[m + u:m + u + F, m + v:m + v + C]
        hit |= (block[..., hh + kmax + 1] - block[..., hh + kmin]) > 0
    return hit


# ---------------------------------------------------------------- the dual fill (Steps 1-6)
def dual_fill(free: np.ndarray, cross: np.ndarray, start_elbow, start_cell, goal_cell):
    """Steps 1-6: level-by-level fill of the two matrices with elbow crossings.

    Parameters
    ----------
    free : ndarray of bool, (2, F, C, H)
        Where each elbow can be (``free[elbow.index]``), e.g. from
        :func:`scara_lib.collision.collision_masks`.
    cross : ndarray of bool, (F, C)
        Columns in the crossover band (a state there is marked in the other
        matrix too, with the same value, where that one is free).
    start_elbow : Elbow (or 1 / 2)
    start_cell, goal_cell : (f, c, h)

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
    K, F, C, H = free.shape
    # pad so that neighbours of any cell are valid flat indices
    P = (F + 2, C + 2, H + 2)
    Pn = P[0] * P[1] * P[2]
    freep = np.zeros((2,) + P, dtype=bool)
    freep[:, 1:-1, 1:-1, 1:-1] = free
    crossp = np.zeros(P, dtype=bool)
    crossp[1:-1, 1:-1, 1:-1] = cross[..., None] & free[0] & free[1]
    freef = freep.reshape(-1)
    crossf = np.concatenate([crossp.reshape(-1)] * 2)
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
        nb = (frontier[:, None] + offs[None, :]).ravel()
        nb = nb[freef[nb]]
        nb = nb[dist[nb] < 0]
        dist[nb] = level                          # duplicates write the same value
        nb = np.flatnonzero(dist == level) if nb.size > 0.02 * dist.size else np.unique(nb)
        # crossings: same cell, other matrix, same value
        cr = nb[crossf[nb]]
        partner = np.where(cr >= Pn, cr - Pn, cr + Pn)
        partner = partner[dist[partner] < 0]
        dist[partner] = level
        frontier = np.concatenate([nb, partner]) if partner.size else nb
    inner = dist.reshape((2,) + P)[:, 1:-1, 1:-1, 1:-1]
    return np.ascontiguousarray(inner), reached_at, level


# ---------------------------------------------------------------- backtracking (Step 7)
def backtrack(dist: np.ndarray, cross_ok: np.ndarray, start_elbow, start_cell, goal_cell) -> np.ndarray:
    """Step 7: backtrack from the goal through decreasing values, switching
    matrix where needed; among shortest paths the one with fewest switches.

    Parameters
    ----------
    dist : ndarray of int32, (2, F, C, H)
        The filled matrices of :func:`dual_fill` (-1 never reached).
    cross_ok : ndarray of bool, (F, C)
        The crossover columns given to :func:`dual_fill`.
    start_elbow : Elbow (or 1 / 2)
    start_cell, goal_cell : (f, c, h); the goal must have been reached.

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
    K, F, C, H = dist.shape
    N = F * C * H
    d = dist.reshape(-1)
    cross_f = np.broadcast_to(cross_ok[..., None], (F, C, H)).reshape(-1)
    strides = np.array([C * H, H, 1])
    offs = MOVES @ strides
    g = int(np.dot(goal_cell, strides))
    L = int(max(dist[(0,) + tuple(goal_cell)], dist[(1,) + tuple(goal_cell)]))
    shape = np.array([F, C, H])

    def partners(states, v):
        p = np.where(states >= N, states - N, states + N)
        keep = cross_f[states % N] & (d[p] == v)
        return p[keep]

    def neighbours(states, v):
        cell = np.stack(np.unravel_index(states % N, (F, C, H)), axis=-1)
        out = []
        for mv, off in zip(MOVES, offs):
            n = cell - mv
            ok = np.all((n >= 0) & (n < shape), axis=1)
            cand = states[ok] - off
            out.append(cand[d[cand] == v])
        return np.unique(np.concatenate(out))

    # 1. the states on shortest paths, level by level from the goal
    level = [None] * (L + 1)
    cur = np.array([k * N + g for k in (0, 1) if d[k * N + g] == L], dtype=np.int64)
    level[L] = np.unique(np.concatenate([cur, partners(cur, L)]))
    for v in range(L, 0, -1):
        prev = neighbours(level[v], v - 1)
        level[v - 1] = np.unique(np.concatenate([prev, partners(prev, v - 1)]))
    # 2. fewest switches from the start, forward over those states
    INF = np.iinfo(np.int32).max // 4
    sw_arr = np.full(2 * N, INF, dtype=np.int32)
    s0 = start_k * N + int(np.dot(start_cell, strides))
    sw_arr[s0] = 0
    for v in range(1, L + 1):
        S = level[v]
        cell = np.stack(np.unravel_index(S % N, (F, C, H)), axis=-1)
        best = np.full(S.size, INF, dtype=np.int32)
        for mv, off in zip(MOVES, offs):
            n = cell - mv
            ok = np.all((n >= 0) & (n < shape), axis=1)
            idx = np.flatnonzero(ok)
            pn = S[idx] - off
            hit = d[pn] == v - 1
            best[idx[hit]] = np.minimum(best[idx[hit]], sw_arr[pn[hit]])
        sw_arr[S] = best
        p = np.where(S >= N, S - N, S + N)
        can = cross_f[S % N] & (d[p] == v)
        sw_arr[S[can]] = np.minimum(best[can], sw_arr[p[can]] + 1)
    # 3. the walk back
    ends = [k * N + g for k in (0, 1) if d[k * N + g] == L]
    state = min(ends, key=lambda st: (sw_arr[st], st))
    path = [state]
    while state != s0:
        v = int(d[state])
        here = sw_arr[state]
        cell = np.array(np.unravel_index(state % N, (F, C, H)))
        nxt = None
        for mv, off in zip(MOVES, offs):
            n = cell - mv
            if np.all((n >= 0) & (n < shape)) and d[state - off] == v - 1 and sw_arr[state - off] == here:
                nxt = state - off
                break
        if nxt is None:
            # no lower neighbour on the best route in this matrix: change elbow here (Step 7)
            nxt = state - N if state >= N else state + N
            assert sw_arr[nxt] == here - 1 and d[nxt] == v
        state = int(nxt)
        path.append(state)
    path = np.array(path[::-1], dtype=np.int64)
    f, c, h = np.unravel_index(path % N, (F, C, H))
    return np.stack([f, c, h, path // N + 1], axis=-1).astype(np.int64)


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
    cross : ndarray (F, C) bool
        Columns in the crossover band where both matrices are linked.
    timings : dict
        Seconds spent in "discretisation", "masks", "fill", "backtrack".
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
    timings: dict = field(default_factory=dict)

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
        return (f"reached in {self.iterations} iterations, path length {self.path_length:.3f} m, "
                f"{self.switches} elbow switch{'es' if self.switches != 1 else ''}")


def plan(robot: Scara, scene: Scene, *, goal=None, start=None, crossover_deg: float = 10.0,
         memory_limit: int | None = DEFAULT_MEMORY_LIMIT) -> PlanResult:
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
    memory_limit : int or None
        Bytes the grid may need; a larger grid raises before allocation.

    Returns
    -------
    PlanResult

    Raises
    ------
    ValueError
        Start outside the joint limits or in collision, start or goal
        outside the grid, an obstacle on the base, a bad ``crossover_deg``,
        or a grid over the memory limit.
    """
    if not (isinstance(crossover_deg, (int, float)) and 0 <= crossover_deg <= 90):
        raise ValueError(f"crossover_deg must be a number of degrees in [0, 90], got {crossover_deg!r}")
    t0 = time.perf_counter()
    ws = discretize(robot, scene, goal=goal, start=start, memory_limit=memory_limit)
    grid = ws.grid
    t1 = time.perf_counter()
    ik = column_ik(robot, grid)
    free = collision_masks(robot, grid, ws.obstacles, ik=ik)
    both = (ik.reason == IKReason.OK).all(axis=0)
    cross = crossover_mask(np.where(np.isnan(ik.theta2[0]), 0.0, ik.theta2[0]), crossover_deg) & both
    t2 = time.perf_counter()
    sk = ws.start_solution - 1
    sc = tuple(ws.start_cell)
    if not free[(sk,) + sc]:
        raise ValueError(_start_problem(robot, ws, ik, free))
    dist, reached_at, _ = dual_fill(free, cross, Elbow.from_index(sk), ws.start_cell, ws.goal_cell)
    t3 = time.perf_counter()
    values = ws.matrices()
    mark = dist > 0
    values[mark] = dist[mark]
    n_reached = int(np.count_nonzero(dist >= 0))
    if reached_at is None:
        reason = _goal_problem(ws, ik, free)
        e3 = np.zeros((0, 3))
        return PlanResult(False, None, np.zeros((0, 4), np.int64), e3, e3, values, free, grid, ws, 0,
                          reason, cross, n_reached,
                          {"discretisation": t1 - t0, "masks": t2 - t1, "fill": t3 - t2, "backtrack": 0.0})
    cells = backtrack(dist, cross, Elbow.from_index(sk), ws.start_cell, ws.goal_cell)
    joints = _joints_of(robot, grid, ik, cells, ws.start_q)
    t4 = time.perf_counter()
    switches = int(np.count_nonzero(np.diff(cells[:, 3]) != 0))
    return PlanResult(True, int(reached_at), cells, joints, robot.fk(*joints.T), values, free, grid, ws,
                      switches, "", cross, n_reached,
                      {"discretisation": t1 - t0, "masks": t2 - t1, "fill": t3 - t2, "backtrack": t4 - t3})


def _joints_of(robot, grid, ik: ColumnIK, cells, start_q) -> np.ndarray:
    f, c, h, T = cells.T
    k = T - 1
    joints = np.stack([ik.theta1[k, f, c], ik.theta2[k, f, c], ik.d[h]], axis=-1)
    joints[0] = start_q
    return joints


def _start_problem(robot, ws: Workspace, ik: ColumnIK, free) -> str:
    k = ws.start_solution - 1
    f, c, h = (int(v) for v in ws.start_cell)
    q = ws.start_q
    where = (f"start configuration (θ1 = {math.degrees(q[0]):.2f}°, θ2 = {math.degrees(q[1]):.2f}°, "
             f"d = {q[2]:.4f} m) in cell (f, c, h) = ({f}, {c}, {h}), solution {k + 1}")
    if ws.obstacles[f, c, h]:
        return f"{where}: the end effector is inside an obstacle"
    r = ik.reason_at(k, f, c, h)
    if r != IKReason.OK:
        return f"{where}: the cell's centre is not reachable with this elbow ({r.label})"
    return f"{where}: the robot's links collide with an obstacle there"


def _goal_problem(ws: Workspace, ik: ColumnIK, free) -> str:
    f, c, h = (int(v) for v in ws.goal_cell)
    if ws.obstacles[f, c, h]:
        return "the goal is inside an obstacle"
    reasons = [ik.reason_at(k, f, c, h) for k in (0, 1)]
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
    switch_time = step_time if switch_time is None else switch_time
    T = result.cells[:, 3]
    sw = np.flatnonzero(np.diff(T) != 0) + 1
    dt = np.full(max(len(T) - 1, 0), float(step_time))
    dt[sw - 1] = switch_time
    t = np.concatenate([[0.0], np.cumsum(dt)]) if len(T) else np.zeros(0)
    return t, result.joints.copy(), sw
