"""Joint-space flood fill: the planner of the textbooks, on the paper's scenes.

The paper fills two *Cartesian* matrices, one per elbow, and links them in a
crossover band.  The classic alternative (Corke's distance transform on a
configuration grid, PythonRobotics' arm navigation, LaValle's configuration
space) fills one grid over the joints themselves, (θ1, θ2, d):

- **the grid**: along each joint, nodes ``lo + k·step`` for ``k = 0 .. n - 1``,
  with ``n - 1 = ceil((hi - lo) / step)`` intervals, so the first node is the
  lower joint limit and the last one the upper limit *exactly*; the step
  actually used, ``(hi - lo) / (n - 1)``, is at most the one asked for
  (:class:`JointGrid`, like the layers of :class:`scara_lib.grid.WorkspaceGrid`);
- **the moves**: 6-connected, one joint index ± 1 per move (the paper's Step 3
  in joint space); the joint limits are the grid's edges (no wrap-around: a
  real joint cannot pass through its stops);
- **elbows**: there is no second matrix and no crossover band.  A node with
  θ2 < 0 is elbow 2, θ2 >= 0 elbow 1 (:class:`scara_lib.Elbow`); a path changes
  elbow simply by stepping θ2 through 0 (the stretched arm), as the executed
  motion of :func:`scara_lib.verify_motion` does;
- **the start**: the start configuration is snapped to its nearest node (per
  joint); the first waypoint of the path is the exact start configuration, as
  in :func:`scara_lib.plan`;
- **the goal** (either elbow): the *goal set* is every node whose end effector
  (eq. 8) lies within ``goal_tolerance`` of the goal point.  By default
  ``goal_tolerance = ((a + c)·Δθ1 + c·Δθ2 + Δd) / 2``: the end effector moves
  by at most ``(a + c)|Δθ1| + c|Δθ2| + |Δd|`` for a joint change, and the
  nearest node to any configuration is at most half a step away on every
  joint, so whenever the goal has an inverse kinematics solution inside the
  joint limits (with either elbow) the goal set holds a node next to it;
- **the fill**: level by level from the start node (Steps 1-6 with one
  matrix), vectorised on flat indices like :func:`scara_lib.planner.dual_fill`,
  stopping after the first level that holds a goal node; the path is walked
  back through decreasing levels (Step 7) from the goal node of that level
  nearest to the goal point.

Collision model
---------------
``safe=False`` (the paper's cell model, as :func:`scara_lib.plan` in paper
mode): the scene's boxes are voxelised on the workspace grid of
``scene.cell_size`` (:func:`scara_lib.grid.discretize`) and a node is free when
no moving link *occupies* an obstacle cell or a cell outside the matrix (a
link occupies a cell when the cell's centre lies inside its capsule,
:mod:`scara_lib.collision.cells`) and the end effector's own cell is not an
obstacle.  The test is made at the node's configuration itself (the dual grid
makes it at the IK of each cell's centre).  Moves are not checked.

``safe=True``: a node is kept when :func:`~scara_lib.collision.verify_motion`
of that configuration alone certifies at least ``margin`` (its exact
clearance, :func:`~scara_lib.collision.configuration_clearance`, is at least
``margin + tolerance / 2``), and a move when ``verify_motion`` of that move
alone certifies at least ``margin``.  The path's motion is the union of its
moves, so ``verify_motion`` of the returned path certifies at least
``margin`` too (its bound is within ``tolerance / 2`` of the true minimum).
The moves are decided vectorised over all edges: refused when an end is
refused; accepted when the Lipschitz bound ``min(end clearances) - δ/2``
(``δ`` the largest displacement of a link point, :func:`~scara_lib.collision.max_point_speed`)
already certifies it; otherwise ``verify_motion``'s own samples of the move are
evaluated, coarse to fine, until the bound decides or all have been seen.

Examples
--------
>>> import math
>>> from scara_lib import load_robot, load_scene
>>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
>>> res = plan_joint_space(robot, scene, resolution=(math.radians(3), math.radians(3), 0.03))
>>> res.reached, res.iterations == len(res.joints) - 1, res.shape
(True, True, (71, 106, 8))
>>> bool(np.all(np.abs(np.diff(res.nodes, axis=0)).sum(axis=1) == 1))   # one joint index per move
True
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from . import _checks
from .collision.cells import EPS2, _seg_dist2, capsule_cells
from .collision.clearance import MOVING_LINKS, as_box_arrays, min_clearance_over_boxes, moving_link_segments
from .collision.motion import MotionCheck, max_point_speed, samples_needed, verify_motion
from .collision.swept import _arm_clearance, _gap_z, _quill_clearance, _rect_distance, quill_span
from .data import Scene, as_scene
from .grid import DEFAULT_MEMORY_LIMIT, Workspace, WorkspaceGrid, discretize, nearest_index
from .kinematics import IKReason, Scara, as_robot, solution_of
from .planner import MOVES, _check_robot_matches

__all__ = ["JointGrid", "JointPlanResult", "plan_joint_space", "paper_free_nodes", "node_clearance",
           "safe_edges", "goal_nodes", "default_resolution", "default_goal_tolerance", "joint_fill", "joint_backtrack",
           "BYTES_PER_NODE", "SAFE_BYTES_PER_NODE", "BYTES_PER_CELL"]

#: bytes a paper-mode joint-space plan needs per node (free mask and its padded
#: copy, the int32 levels, the goal mask, the end-effector arrays and the fill's
#: temporaries): an upper estimate of the tracemalloc peak (measured 15-35 B on
#: the bundled scenes from 10^5 to 7·10^6 nodes, the chunked buffers apart)
BYTES_PER_NODE = 48
#: the same with ``safe=True`` (float64 clearances of the nodes and the quill, the
#: six edge masks and their padded copy; measured 30-55 B)
SAFE_BYTES_PER_NODE = 112
#: bytes per cell of the workspace grid the collision model needs (the voxelised
#: obstacles, the quill's int32 prefix sums and the float64 slack of links 1-2)
BYTES_PER_CELL = 24
#: element budget of the chunked loops (point-segment pairs, quill cells, samples)
_CHUNK = 1 << 20
#: tracemalloc's measure of one chunk element's temporaries (bytes), counted in the limit
_CHUNK_BYTES = 48


# ---------------------------------------------------------------- the grid over the joints
@dataclass(frozen=True)
class JointGrid:
    """Nodes along each joint: ``axes[j][k] = lo_j + k · step_j``, ``k = 0 .. n_j - 1``.

    Attributes
    ----------
    lo, hi : (3,) tuple of float
        The joint limits (θ1, θ2 in radians, d in metres): the first and the
        last node of each axis, exactly.
    steps : (3,) tuple of float
        The step actually used, ``(hi - lo) / (n - 1)``: at most the step asked
        for (``requested``).  A joint with ``lo == hi`` has one node.
    requested : (3,) tuple of float
        The resolution asked for.
    shape : (n1, n2, n3)

    Examples
    --------
    >>> import math
    >>> from scara_lib import load_robot
    >>> g = JointGrid.for_robot(load_robot("cobra600"), (math.radians(4), math.radians(4), 0.05))
    >>> g.shape, [round(math.degrees(s), 3) for s in g.steps[:2]], round(g.steps[2], 4)
    ((54, 80, 6), [3.962, 3.987], 0.042)
    >>> g.node((0.0, 0.0, 0.1)), g.configuration((0, 79, 5)) == (g.lo[0], g.hi[1], g.hi[2])
    ((26, 40, 2), True)
    """

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]
    steps: tuple[float, float, float]
    requested: tuple[float, float, float]
    shape: tuple[int, int, int]

    @classmethod
    def for_robot(cls, robot: Scara, resolution) -> "JointGrid":
        """The grid of ``resolution = (Δθ1, Δθ2, Δd)`` (radians, radians, metres) inside the joint limits."""
        as_robot(robot)
        res = _checks.vector(resolution, "resolution", 3,
                             what="numbers (θ1 step, θ2 step in radians, d step in metres)")
        names = ("θ1 step (radians)", "θ2 step (radians)", "d step (metres)")
        for i, v in enumerate(res):
            if not v > 0:
                raise _checks.InputError(f"resolution[{i}], the {names[i]}, must be positive, got {v!r}")
        lims = (robot.theta1_limits, robot.theta2_limits, robot.d_limits)
        shape, steps = [], []
        for i, ((lo, hi), s) in enumerate(zip(lims, res)):
            span = hi - lo
            intervals = 0 if span <= 0 else max(1, math.ceil(span / s - 1e-9))
            if intervals + 1 > 100_000:
                raise _checks.InputError(f"resolution[{i}] = {s!r} is too fine for the {names[i][:8]}range of "
                                         f"{span:.4g}: {intervals + 1} nodes on one axis")
            shape.append(intervals + 1)
            steps.append(span / intervals if intervals else s)
        return cls(lo=tuple(float(l) for l, _ in lims), hi=tuple(float(h) for _, h in lims), steps=tuple(steps),
                   requested=res, shape=tuple(shape))

    @property
    def axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The node values along each joint (read-only arrays of shape (n_j,))."""
        out = []
        for lo, hi, n in zip(self.lo, self.hi, self.shape):
            a = np.linspace(lo, hi, n) if n > 1 else np.array([lo])
            a.setflags(write=False)
            out.append(a)
        return tuple(out)

    @property
    def n_nodes(self) -> int:
        n1, n2, n3 = self.shape
        return n1 * n2 * n3

    def node(self, q) -> tuple[int, int, int]:
        """The nearest node to a configuration (per joint, clipped to the limits)."""
        q = _checks.vector(q, "q", 3, what="numbers (θ1, θ2 in radians, d in metres)")
        out = []
        for v, lo, s, n in zip(q, self.lo, self.steps, self.shape):
            out.append(int(min(max(round((v - lo) / s), 0), n - 1)) if n > 1 else 0)
        return tuple(out)

    def configuration(self, node) -> tuple[float, float, float]:
        """(θ1, θ2, d) of a node (i, j, k)."""
        idx = _checks.cell(node, "node")
        for i, (v, n) in enumerate(zip(idx, self.shape)):
            if not 0 <= v < n:
                raise _checks.InputError(f"node[{i}] = {v} is outside the joint grid of shape {self.shape}")
        return tuple(float(ax[v]) for ax, v in zip(self.axes, idx))


def default_resolution(robot: Scara, cell_size: float) -> tuple[float, float, float]:
    """Steps that move the end effector by at most one cell: ``(s / (a + c), s / c, s)``."""
    reach = robot.reach()[1]
    return (cell_size / reach, cell_size / robot.c, cell_size)


def default_goal_tolerance(robot: Scara, jgrid: JointGrid) -> float:
    """``((a + c)·Δθ1 + c·Δθ2 + Δd) / 2``: no configuration is farther from its nearest node,
    in end-effector metres (module docstring), so a goal with a solution inside the limits
    always has a goal node."""
    s1, s2, s3 = jgrid.steps
    return 0.5 * (robot.reach()[1] * s1 + robot.c * s2 + s3)


def _check_structure(robot: Scara) -> None:
    """The vectorised tests rely on the SCARA's structure (as the robot loader enforces)."""
    for name, cap in robot.links.items():
        if cap.frame in (1, 2) and abs(cap.p0[2] - cap.p1[2]) > 1e-12:
            raise ValueError(f"plan_joint_space needs horizontal links in frames 1 and 2: {name!r} is tilted")
        if cap.frame == 3 and any(abs(v) > 1e-12 for v in (*cap.p0[:2], *cap.p1[:2])):
            raise ValueError(f"plan_joint_space needs the quill on frame 3's axis: {name!r} is off it")
    missing = [n for n in MOVING_LINKS if n not in robot.links]
    if missing:
        raise ValueError(f"plan_joint_space needs the links {list(MOVING_LINKS)}; the robot lacks {missing}")


# ---------------------------------------------------------------- paper mode: the cell model per node
def _grid_size(grid: WorkspaceGrid) -> np.ndarray:
    return np.array([grid.relation, grid.relation, grid.dz])


def _outside_hits(grid: WorkspaceGrid, p0: np.ndarray, p1: np.ndarray, r: float) -> np.ndarray:
    """(S,) True where a capsule holds the centre of a cell outside the matrix.

    Only capsules whose bounding box reaches the first row of cells beyond the
    matrix can; those (none for the bundled grids, which hold the whole arm) are
    tested exactly with :func:`~scara_lib.collision.capsule_cells`."""
    size = _grid_size(grid)
    pe0, pe1 = grid.zero_to_e(p0), grid.zero_to_e(p1)
    lo = (np.minimum(pe0, pe1) - r) / size
    hi = (np.maximum(pe0, pe1) + r) / size
    top = np.array(grid.shape) - 1
    near = np.any(lo <= -1 + 1e-6, axis=-1) | np.any(hi >= top + 1 - 1e-6, axis=-1)
    hit = np.zeros(len(p0), dtype=bool)
    for i in np.flatnonzero(near):
        cells = capsule_cells(grid, p0[i], p1[i], r)
        hit[i] = not np.all(grid.contains_index(cells[:, 0], cells[:, 1], cells[:, 2]))
    return hit


def _horizontal_hits(grid: WorkspaceGrid, obstacles: np.ndarray, p0: np.ndarray, p1: np.ndarray, r: float,
                     chunk: int) -> np.ndarray:
    """(S,) True where a horizontal capsule (axis p0-p1 at one height, frame 0) holds the
    centre of an obstacle cell or of a cell outside the matrix (the rule of
    :func:`~scara_lib.collision.capsule_cells`, computed in frame "e")."""
    size = _grid_size(grid)
    pe0, pe1 = grid.zero_to_e(p0), grid.zero_to_e(p1)
    z_link = float(pe0[0, 2])
    F, C, H = grid.shape
    zc = np.arange(H) * grid.dz
    dz2 = (zc - z_link) ** 2
    near = dz2 <= r * r + EPS2
    # per obstacle column the largest horizontal slack r² - Δz² over its layers near the link
    slack = np.full((F, C), -np.inf)
    for h in np.flatnonzero(near):
        slack = np.where(obstacles[:, :, h], np.maximum(slack, r * r - dz2[h]), slack)
    of, oc = np.nonzero(np.isfinite(slack))
    hit = np.zeros(len(p0), dtype=bool)
    if of.size:
        ox, oy, os2 = of * size[0], oc * size[1], slack[of, oc] + EPS2
        ax, ay, bx, by = pe0[:, 0], pe0[:, 1], pe1[:, 0], pe1[:, 1]
        step = max(1, chunk // of.size)
        for i in range(0, len(p0), step):
            s = slice(i, i + step)
            d2 = _seg_dist2(ox[None, :], oy[None, :], ax[s, None], ay[s, None], bx[s, None], by[s, None])
            hit[s] = np.any(d2 <= os2[None, :], axis=1)
    return hit | _outside_hits(grid, p0, p1, r)


def _quill_hits(grid: WorkspaceGrid, obstacles: np.ndarray, ee_e: np.ndarray, ze: np.ndarray, lo: float, hi: float,
                r: float, chunk: int) -> np.ndarray:
    """(S, K) True where a vertical capsule, axis from z_e + lo to z_e + hi above the end
    effector (ee_e (S, 2): its x_e, y_e; ze (K,): its z_e), holds the centre of an obstacle
    cell or of a cell outside the matrix.

    A cell centre at horizontal distance ρ from the axis is inside when its height
    is within ``w = sqrt(r² + EPS2 - ρ²)`` of the axis' span: a run of layers,
    counted with prefix sums along h."""
    F, C, H = grid.shape
    s, dz = grid.relation, grid.dz
    M = int(math.ceil(r / s))
    cs = np.zeros((F, C, H + 1), dtype=np.int32)
    np.cumsum(obstacles, axis=2, out=cs[..., 1:])
    S, K = len(ee_e), len(ze)
    out = np.zeros((S, K), dtype=bool)
    fe, ce = ee_e[:, 0] / s, ee_e[:, 1] / s
    f0, c0 = np.floor(fe).astype(np.int64), np.floor(ce).astype(np.int64)
    offs = np.arange(-M, M + 2)
    for u in offs:
        for v in offs:
            f, c = f0 + u, c0 + v
            rho2 = (f * s - ee_e[:, 0]) ** 2 + (c * s - ee_e[:, 1]) ** 2
            idx = np.flatnonzero(rho2 <= r * r + EPS2)
            if idx.size == 0:
                continue
            w = np.sqrt(r * r + EPS2 - rho2[idx])
            inside_col = (f[idx] >= 0) & (f[idx] < F) & (c[idx] >= 0) & (c[idx] < C)
            fi, ci = np.clip(f[idx], 0, F - 1), np.clip(c[idx], 0, C - 1)
            step = max(1, chunk // max(1, K))
            for b in range(0, idx.size, step):
                sl = slice(b, b + step)
                kmin = np.ceil((ze[None, :] + lo - w[sl, None]) / dz).astype(np.int64)
                kmax = np.floor((ze[None, :] + hi + w[sl, None]) / dz).astype(np.int64)
                some = kmin <= kmax
                lo_c, hi_c = np.clip(kmin, 0, H), np.clip(kmax + 1, 0, H)
                count = cs[fi[sl, None], ci[sl, None], hi_c] - cs[fi[sl, None], ci[sl, None], lo_c]
                leaves = ~inside_col[sl, None] | (kmin < 0) | (kmax >= H)
                out[idx[sl]] |= some & (leaves | (count > 0))
    return out


def paper_free_nodes(robot: Scara, jgrid: JointGrid, grid: WorkspaceGrid, obstacles: np.ndarray, *,
                     chunk: int = _CHUNK) -> np.ndarray:
    """The cell model (paper mode) at every node of the joint grid.

    Parameters
    ----------
    robot : Scara
    jgrid : JointGrid
    grid : WorkspaceGrid
        The workspace grid of the collision model (``scene.cell_size``).
    obstacles : ndarray of bool, (F, C, H)
        Its obstacle cells (:meth:`~scara_lib.grid.WorkspaceGrid.voxelize`).
    chunk : int
        Bound on the elements evaluated at once (memory).

    Returns
    -------
    ndarray of bool, (n1, n2, n3)
        True where no moving link occupies an obstacle cell or a cell outside
        the matrix and the end effector's cell is not an obstacle.

    Examples
    --------
    >>> import math
    >>> from scara_lib import load_robot, load_scene, discretize
    >>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    >>> ws = discretize(robot, scene)
    >>> jg = JointGrid.for_robot(robot, (math.radians(5), math.radians(5), 0.05))
    >>> free = paper_free_nodes(robot, jg, ws.grid, ws.obstacles)
    >>> free.shape, bool(0.5 < free.mean() < 1.0)
    ((43, 64, 6), True)
    """
    if not isinstance(jgrid, JointGrid):
        raise _checks.InputError(f"jgrid must be a JointGrid (JointGrid.for_robot(robot, resolution)), "
                                 f"got {_checks.show(jgrid)}")
    _checks.mask(obstacles, "obstacles", grid.shape)
    chunk = _checks.integer(chunk, "chunk", positive=True)
    _check_structure(robot)
    t1, t2, d = jgrid.axes
    n1, n2, n3 = jgrid.shape
    T1, T2 = np.meshgrid(t1, t2, indexing="ij")
    arm_hit = np.zeros((n1, n2), dtype=bool)
    for name, cap in robot.links.items():
        if cap.frame == 1:
            p0, p1, r = robot.link_segments(t1, 0.0, 0.0)[name]
            arm_hit |= _horizontal_hits(grid, obstacles, p0, p1, r, chunk)[:, None]
        elif cap.frame == 2:
            p0, p1, r = robot.link_segments(T1, T2, 0.0)[name]
            arm_hit |= _horizontal_hits(grid, obstacles, p0.reshape(-1, 3), p1.reshape(-1, 3), r,
                                        chunk).reshape(n1, n2)
    free = np.broadcast_to(~arm_hit[..., None], (n1, n2, n3)).copy()
    # the end effector: its cell (eqs. 14, 11-13) in frame "e", and the quill above it
    ee = robot.fk(T1, T2, 0.0).reshape(-1, 3)
    ee[:, 2] = 0.0
    ee_e = grid.zero_to_e(ee)[:, :2]
    ze = grid.zero_to_e(np.stack([np.zeros(n3), np.zeros(n3), robot.z_of_d(d)], axis=-1))[:, 2]
    size = _grid_size(grid)
    fc = nearest_index(ee_e / size[:2])
    hh = nearest_index(ze / size[2])
    F, C, H = grid.shape
    col_in = (fc[:, 0] >= 0) & (fc[:, 0] < F) & (fc[:, 1] >= 0) & (fc[:, 1] < C)
    lay_in = (hh >= 0) & (hh < H)
    cell_ok = col_in[:, None] & lay_in[None, :]
    fi, ci = np.clip(fc[:, 0], 0, F - 1), np.clip(fc[:, 1], 0, C - 1)
    cell_ok &= ~obstacles[fi[:, None], ci[:, None], np.clip(hh, 0, H - 1)[None, :]]
    free &= cell_ok.reshape(n1, n2, n3)
    for name, cap in robot.links.items():
        if cap.frame == 3:
            lo, hi = -max(cap.p0[2], cap.p1[2]), -min(cap.p0[2], cap.p1[2])
            free &= ~_quill_hits(grid, obstacles, ee_e, ze, lo, hi, cap.radius, chunk).reshape(n1, n2, n3)
    return free


# ---------------------------------------------------------------- safe mode: exact clearance of nodes and moves
def _node_parts(robot: Scara, jgrid: JointGrid, B, chunk: int):
    """Clearance of links 1-2 per (θ1, θ2) (n1, n2) and of the quill per node (n1, n2, n3).

    Links 1 and 2 do not depend on d (exact, :func:`~scara_lib.collision.min_clearance_over_boxes`).
    The quill is a vertical capsule: its distance to a box is ``sqrt(dxy² + dz²)``
    (``dxy`` from its axis to the box's footprint, ``dz`` the vertical gap), the
    exact distance wherever it is positive; where the axis enters a box the exact
    signed value is computed instead."""
    t1, t2, d = jgrid.axes
    n1, n2, n3 = jgrid.shape
    l1 = moving_link_segments(robot, t1, 0.0, 0.0)["link1"]
    c1 = min_clearance_over_boxes(l1[0], l1[1], l1[2], B)[0]                          # (n1,)
    T1, T2 = np.meshgrid(t1, t2, indexing="ij")
    l2 = moving_link_segments(robot, T1, T2, 0.0)["link2"]
    c2 = min_clearance_over_boxes(l2[0], l2[1], l2[2], B)[0]                          # (n1, n2)
    arm = np.minimum(c1[:, None], c2)
    q_lo, q_hi, r_q = quill_span(robot)
    z = robot.z_of_d(d)
    dz = _gap_z(z + q_lo, z + q_hi, B.lo, B.hi)                                        # (n3, B)
    ee = robot.fk(T1, T2, 0.0)
    dxy = _rect_distance(ee[..., 0], ee[..., 1], B.lo, B.hi)                           # (n1, n2, B)
    quill = np.empty((n1, n2, n3))
    rows = max(1, chunk // max(1, n2 * n3 * max(1, len(B.lo))))
    for i in range(0, n1, rows):
        sl = slice(i, i + rows)
        quill[sl] = _quill_clearance(dxy[sl, :, None, :], dz[None, None], r_q)
    inside = np.argwhere(quill <= -r_q)                 # the axis meets a box: its exact (negative) value
    if inside.size:
        q3 = moving_link_segments(robot, t1[inside[:, 0]], t2[inside[:, 1]], d[inside[:, 2]])["link3"]
        quill[tuple(inside.T)] = min_clearance_over_boxes(q3[0], q3[1], q3[2], B)[0]
    return arm, quill


def node_clearance(robot: Scara, jgrid: JointGrid, boxes, *, chunk: int = _CHUNK) -> np.ndarray:
    """Exact clearance (metres) of every node's configuration.

    The values of :func:`~scara_lib.collision.configuration_clearance` (the
    minimum over links 1-3 and the boxes of ``sd - radius``, equal up to
    rounding), computed where each link varies: link 1 per θ1, link 2 per
    (θ1, θ2), the quill, a vertical capsule, from its horizontal and vertical
    distances to each box.

    Returns
    -------
    ndarray of float, (n1, n2, n3)
        ``+inf`` without obstacles.

    Examples
    --------
    >>> import math
    >>> from scara_lib import load_robot, load_scene
    >>> from scara_lib.collision import configuration_clearance
    >>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    >>> jg = JointGrid.for_robot(robot, (math.radians(15), math.radians(15), 0.1))
    >>> cl = node_clearance(robot, jg, scene)
    >>> q = np.stack(np.meshgrid(*jg.axes, indexing="ij"), axis=-1)
    >>> bool(np.allclose(cl, configuration_clearance(robot, scene, *np.moveaxis(q, -1, 0)).clearance, atol=1e-12))
    True
    """
    _check_structure(robot)
    arm, quill = _node_parts(robot, jgrid, as_box_arrays(boxes), _checks.integer(chunk, "chunk", positive=True))
    return np.minimum(arm[..., None], quill)


def _decide(evaluate, n, delta, low, thr, chunk):
    """Which moves keep every one of verify_motion's samples at clearance >= thr.

    ``n`` (E,) the steps of each move (:func:`~scara_lib.collision.samples_needed`),
    ``delta`` (E,) the largest displacement of a point over it, ``low`` (E,) the
    smaller clearance of its two ends; ``evaluate(e, s)`` gives the clearance of
    moves ``e`` at fractions ``s`` (len(e), m).  Coarse to fine: the samples
    ``j = rint(i n / m)``, ``i = 1 .. m - 1`` (verify_motion's own, every one once
    ``m >= n``) refuse a move as soon as one is below ``thr``, and accept it as
    soon as ``min - δ · (largest gap) / (2 n) >= thr`` (or all have been seen)."""
    E = len(n)
    ok = np.zeros(E, dtype=bool)
    todo = np.arange(E)
    m = 4
    while todo.size:
        nt = n[todo]
        full = m >= nt
        i = np.arange(1, m)
        j = np.clip(np.rint(i[None, :] * nt[:, None] / m).astype(np.int64), 1, np.maximum(nt - 1, 1)[:, None])
        cmin = low[todo].copy()
        rows = max(1, chunk // (m - 1))
        for b in range(0, todo.size, rows):
            sl = slice(b, b + rows)
            cl = evaluate(todo[sl], j[sl] / nt[sl, None])
            cl = np.where(nt[sl, None] > 1, cl, np.inf)        # a single step has no inner sample
            cmin[sl] = np.minimum(cmin[sl], cl.min(axis=1))
        gaps = np.diff(np.concatenate([np.zeros((todo.size, 1), np.int64), j, nt[:, None]], axis=1), axis=1)
        lb = cmin - delta[todo] * gaps.max(axis=1) / (2 * nt)
        refused = cmin < thr
        accepted = ~refused & (full | (lb >= thr))
        ok[todo[accepted]] = True
        todo = todo[~refused & ~accepted]
        m *= 4
    return ok


def _safe(robot: Scara, jgrid: JointGrid, boxes, margin: float, tolerance: float, chunk: int):
    """(clearance (n1, n2, n3), edges (6, n1, n2, n3)): see :func:`safe_edges`."""
    _check_structure(robot)
    B = as_box_arrays(boxes)
    thr = margin + tolerance / 2
    axes = jgrid.axes
    t1, t2, d = axes
    shape = jgrid.shape
    arm, quill = _node_parts(robot, jgrid, B, chunk)
    clearance = np.minimum(arm[..., None], quill)
    q_lo, q_hi, r_q = quill_span(robot)
    R = np.array((*max_point_speed(robot), 1.0))
    edges = np.zeros((6,) + tuple(shape), dtype=bool)

    def config(idx):
        return np.stack([axes[k][idx[:, k]] for k in range(3)], axis=-1)

    for axis in range(3):
        n_ax = shape[axis]
        if n_ax < 2:
            continue
        sa, sb = [slice(None)] * 3, [slice(None)] * 3
        sa[axis], sb[axis] = slice(0, n_ax - 1), slice(1, n_ax)
        sa, sb = tuple(sa), tuple(sb)
        bshape = [1, 1, 1]
        bshape[axis] = n_ax - 1
        delta = (np.abs(np.diff(axes[axis])) * R[axis]).reshape(bshape)
        free_a, free_b = clearance[sa] >= thr, clearance[sb] >= thr
        if axis < 2:
            # links 1-2 move and do not depend on d: decide them per (θ1, θ2) move
            a2, b2 = arm[sa[:2]], arm[sb[:2]]
            d2 = delta[..., 0]
            arm_ok = (a2 >= thr) & (b2 >= thr)
            und = np.argwhere(arm_ok & (np.minimum(a2, b2) - d2 / 2 < thr) & np.any(free_a & free_b, axis=2))
            arm_ok &= np.minimum(a2, b2) - d2 / 2 >= thr
            if und.size:
                ib = und.copy()
                ib[:, axis] += 1
                qa = np.stack([t1[und[:, 0]], t2[und[:, 1]], np.zeros(len(und))], axis=-1)
                qb = np.stack([t1[ib[:, 0]], t2[ib[:, 1]], np.zeros(len(und))], axis=-1)

                def arm_at(e, s, qa=qa, qb=qb):
                    cfg = qa[e][:, None, :] + s[..., None] * (qb[e] - qa[e])[:, None, :]
                    return _arm_clearance(robot, B, cfg[..., 0], cfg[..., 1], thr)

                n = samples_needed(robot, qa, qb, tolerance)
                dl = np.abs(qb[:, axis] - qa[:, axis]) * R[axis]
                good = _decide(arm_at, n, dl, np.minimum(arm[tuple(und.T)], arm[tuple(ib.T)]), thr, chunk)
                arm_ok[tuple(und[good].T)] = True
            ok = free_a & free_b & arm_ok[..., None]
        else:
            ok = free_a & free_b                   # links 1-2 stand still: their clearance is the nodes'
        # the quill, move by move
        qa_c, qb_c = quill[sa], quill[sb]
        und = np.argwhere(ok & (np.minimum(qa_c, qb_c) - delta / 2 < thr))
        if und.size:
            ib = und.copy()
            ib[:, axis] += 1
            qa, qb = config(und), config(ib)

            def quill_at(e, s, qa=qa, qb=qb):
                cfg = qa[e][:, None, :] + s[..., None] * (qb[e] - qa[e])[:, None, :]
                ee = robot.fk(cfg[..., 0], cfg[..., 1], 0.0)
                z = robot.z_of_d(cfg[..., 2])
                return _quill_clearance(_rect_distance(ee[..., 0], ee[..., 1], B.lo, B.hi),
                                        _gap_z(z + q_lo, z + q_hi, B.lo, B.hi), r_q)

            n = samples_needed(robot, qa, qb, tolerance)
            dl = np.abs(qb[:, axis] - qa[:, axis]) * R[axis]
            good = _decide(quill_at, n, dl, np.minimum(quill[tuple(und.T)], quill[tuple(ib.T)]), thr, chunk)
            ok[tuple(und[~good].T)] = False
        plus = int(np.flatnonzero((MOVES == np.eye(3, dtype=int)[axis]).all(axis=1))[0])
        minus = int(np.flatnonzero((MOVES == -np.eye(3, dtype=int)[axis]).all(axis=1))[0])
        edges[(plus,) + sa] = ok
        edges[(minus,) + sb] = ok
    return clearance, edges


def safe_edges(robot: Scara, jgrid: JointGrid, boxes, *, margin: float = 0.0, tolerance: float = 5e-4,
               chunk: int = _CHUNK) -> np.ndarray:
    """The moves whose executed motion :func:`~scara_lib.collision.verify_motion` certifies at ``margin``.

    A move is allowed when ``verify_motion(robot, boxes, [q_a, q_b],
    tolerance=tolerance).clearance >= margin``, i.e. when every one of its
    samples has clearance ``>= margin + tolerance / 2``; decided without
    sampling where the Lipschitz bound suffices (module docstring).  Links 1-2
    are decided once per (θ1, θ2) move (they do not depend on d), the quill per
    move from its horizontal and vertical distances to the boxes.

    Parameters
    ----------
    robot : Scara
    jgrid : JointGrid
    boxes : Scene, sequence of Box or BoxArrays
    margin, tolerance : float
        Metres, as for :func:`~scara_lib.collision.verify_motion`.

    Returns
    -------
    ndarray of bool, (6, n1, n2, n3)
        ``edges[i, a, b, c]``: the move from node (a, b, c) by ``MOVES[i]``
        (:data:`scara_lib.planner.MOVES`) is allowed (both directions of a move
        are the same motion).

    Examples
    --------
    >>> import math
    >>> from scara_lib import load_robot, load_scene, verify_motion
    >>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    >>> jg = JointGrid.for_robot(robot, (math.radians(15), math.radians(15), 0.1))
    >>> edges = safe_edges(robot, jg, scene)
    >>> qa, qb = jg.configuration((3, 4, 1)), jg.configuration((3, 5, 1))     # MOVES[2]: θ2 + 1
    >>> bool(edges[2, 3, 4, 1]) == (verify_motion(robot, scene, [qa, qb]).clearance >= 0)
    True
    """
    margin = _checks.real(margin, "margin", nonneg=True, unit="metres")
    tolerance = _checks.real(tolerance, "tolerance", positive=True, unit="metres")
    return _safe(robot, jgrid, boxes, margin, tolerance, _checks.integer(chunk, "chunk", positive=True))[1]


# ---------------------------------------------------------------- the goal set
def goal_nodes(robot: Scara, jgrid: JointGrid, goal, tolerance: float) -> np.ndarray:
    """(n1, n2, n3) bool: the nodes whose end effector (eq. 8) is within ``tolerance`` of ``goal``.

    Examples
    --------
    >>> import math
    >>> from scara_lib import load_robot
    >>> robot = load_robot("cobra600")
    >>> jg = JointGrid.for_robot(robot, (math.radians(5), math.radians(5), 0.05))
    >>> g = goal_nodes(robot, jg, (0.3, 0.32, 0.2), default_goal_tolerance(robot, jg))
    >>> theta2 = jg.axes[1][np.nonzero(g)[1]]
    >>> bool((theta2 > 0).any() and (theta2 < 0).any())          # both elbows
    True
    """
    gx, gy, gz = _checks.vector(goal, "goal", 3, what="numbers (x, y, z) in metres")
    t1, t2, d = jgrid.axes
    p = robot.fk(t1[:, None], t2[None, :], 0.0)
    dxy2 = (p[..., 0] - gx) ** 2 + (p[..., 1] - gy) ** 2
    dz2 = (robot.z_of_d(d) - gz) ** 2
    return dxy2[..., None] + dz2[None, None, :] <= tolerance * tolerance


# ---------------------------------------------------------------- the fill and the walk back
def joint_fill(free: np.ndarray, start, goal_mask: np.ndarray, *, edges: np.ndarray | None = None):
    """Level-by-level fill of the joint grid from ``start`` until a level holds a goal node.

    Parameters
    ----------
    free : ndarray of bool, (n1, n2, n3)
        Nodes that may be entered.
    start : (i, j, k)
        The start node (entered whether free or not).
    goal_mask : ndarray of bool, (n1, n2, n3)
    edges : ndarray of bool, (6, n1, n2, n3), optional
        Allowed moves (:func:`safe_edges`); by default every move into a free node.

    Returns
    -------
    dist : ndarray of int32, (n1, n2, n3)
        Moves from the start, -1 where not reached (the fill stops after the
        level that first holds a goal node: that whole level is labelled).
    reached_at : int or None
        That level.
    levels : int
        The number of levels filled.

    Examples
    --------
    >>> free = np.ones((4, 3, 1), bool); free[1, :2] = False
    >>> goal = np.zeros_like(free); goal[3, 0, 0] = True
    >>> dist, at, _ = joint_fill(free, (0, 0, 0), goal)
    >>> at, dist[:, :, 0].tolist()
    (7, [[0, 1, 2], [-1, -1, 3], [6, 5, 4], [7, 6, 5]])
    """
    n1, n2, n3 = free.shape
    P = (n1 + 2, n2 + 2, n3 + 2)
    freep = np.zeros(P, dtype=bool)
    freep[1:-1, 1:-1, 1:-1] = free
    goalp = np.zeros(P, dtype=bool)
    goalp[1:-1, 1:-1, 1:-1] = goal_mask
    freef, goalf = freep.reshape(-1), goalp.reshape(-1)
    if edges is not None:
        edgep = np.zeros(P + (6,), dtype=bool)
        edgep[1:-1, 1:-1, 1:-1] = np.moveaxis(edges, 0, -1)
        edgef = edgep.reshape(-1, 6)
    strides = np.array([P[1] * P[2], P[2], 1])
    offs = (MOVES @ strides).astype(np.int64)
    dist = np.full(freef.size, -1, dtype=np.int32)
    s = int(np.dot(np.asarray(start) + 1, strides))
    dist[s] = 0
    frontier = np.array([s], dtype=np.int64)
    level, reached_at = 0, None
    while frontier.size:
        if goalf[frontier].any():
            reached_at = level
            break
        level += 1
        nb = frontier[:, None] + offs[None, :]
        nb = nb[edgef[frontier]] if edges is not None else nb.ravel()
        nb = nb[freef[nb]]
        nb = nb[dist[nb] < 0]
        dist[nb] = level                          # duplicates write the same value
        frontier = np.flatnonzero(dist == level) if nb.size > 0.02 * dist.size else np.unique(nb)
    inner = dist.reshape(P)[1:-1, 1:-1, 1:-1]
    return np.ascontiguousarray(inner), reached_at, level


def joint_backtrack(dist: np.ndarray, start, end, *, edges: np.ndarray | None = None) -> np.ndarray:
    """Step 7 in joint space: from ``end`` through decreasing levels back to ``start``.

    At each node the first move of :data:`scara_lib.planner.MOVES` that comes
    from a node one level lower (and, with ``edges``, is allowed) is taken.

    Returns
    -------
    ndarray of int64, (L + 1, 3)
        The nodes (i, j, k), start first.

    Examples
    --------
    >>> free = np.ones((4, 3, 1), bool); free[1, :2] = False
    >>> goal = np.zeros_like(free); goal[3, 0, 0] = True
    >>> dist, at, _ = joint_fill(free, (0, 0, 0), goal)
    >>> joint_backtrack(dist, (0, 0, 0), (3, 0, 0))[:, :2].tolist()
    [[0, 0], [0, 1], [0, 2], [1, 2], [2, 2], [2, 1], [2, 0], [3, 0]]
    """
    shape = np.array(dist.shape)
    cur = np.array(end, dtype=np.int64)
    start = np.array(start, dtype=np.int64)
    v = int(dist[tuple(cur)])
    if v < 0:
        raise ValueError(f"end node {tuple(int(x) for x in cur)} was not reached by the fill")
    path = [cur]
    while v > 0:
        for i, mv in enumerate(MOVES):
            p = cur - mv
            if np.all(p >= 0) and np.all(p < shape) and dist[tuple(p)] == v - 1 and \
                    (edges is None or edges[(i,) + tuple(p)]):
                cur, v = p, v - 1
                path.append(cur)
                break
        else:
            raise AssertionError(f"no node one level lower leads to {tuple(cur)}")
    if not np.array_equal(cur, start):
        raise AssertionError("the walk back did not end at the start node")
    return np.array(path[::-1], dtype=np.int64)


# ---------------------------------------------------------------- the result
@dataclass(frozen=True)
class JointPlanResult:
    """The outcome of :func:`plan_joint_space` (fields named as in :class:`scara_lib.planner.PlanResult`).

    Attributes
    ----------
    reached : bool
    iterations : int or None
        Number of joint moves (= the level at which the goal set was reached).
    nodes : ndarray (N, 3) int
        Node indices (i, j, k) of the path, start node first.
    joints : ndarray (N, 3)
        ``(θ1, θ2, d)`` per waypoint (``joints[0]`` is the start configuration
        itself, the others their node's configuration).
    points : ndarray (N, 3)
        Frame-0 end-effector points, FK of ``joints``.
    dist : ndarray (n1, n2, n3) int32
        The filled levels (-1 never reached).
    free : ndarray (n1, n2, n3) bool
        Nodes the collision model accepts.
    goal_mask : ndarray (n1, n2, n3) bool
        The goal set (nodes whose end effector is within ``goal_tolerance`` of the goal).
    joint_grid : JointGrid
        The grid: ``joint_grid.shape``, ``joint_grid.steps``, ``joint_grid.axes``.
    grid : WorkspaceGrid
        The workspace grid of the collision model.
    workspace : Workspace
    switches : int
        Elbow changes along the path (sign changes of θ2, :func:`scara_lib.solution_of`).
    reason : str
        Why the goal was not reached ("" when reached).
    n_expanded : int
        Nodes the fill reached (``n_reached`` is the same number, as PlanResult calls it).
    start_node : (i, j, k)
    goal_tolerance : float
        Metres.
    safe, margin, tolerance : bool, float, float
    clearance : float
        Certified lower bound (metres) of the clearance of the executed motion
        (:func:`~scara_lib.collision.verify_motion` of ``joints``); at least
        ``margin`` in safe mode.  NaN when not reached.
    motion : MotionCheck or None
    timings : mapping
        Seconds spent in "discretisation", "masks", "fill", "backtrack", "verify".

    All arrays are read-only.
    """

    reached: bool
    iterations: int | None
    nodes: np.ndarray
    joints: np.ndarray
    points: np.ndarray
    dist: np.ndarray
    free: np.ndarray
    goal_mask: np.ndarray
    joint_grid: JointGrid
    grid: WorkspaceGrid
    workspace: Workspace
    switches: int
    reason: str
    n_expanded: int
    start_node: tuple[int, int, int]
    goal_tolerance: float
    safe: bool = False
    margin: float = 0.0
    tolerance: float = 5e-4
    clearance: float = math.nan
    motion: MotionCheck | None = None
    timings: dict = field(default_factory=dict)

    def __post_init__(self):
        _checks.freeze_result(self, ("nodes", "joints", "points", "dist", "free", "goal_mask"))

    @property
    def shape(self) -> tuple[int, int, int]:
        """The joint grid's shape (n1, n2, n3)."""
        return self.joint_grid.shape

    @property
    def resolution(self) -> tuple[float, float, float]:
        """The steps used (Δθ1, Δθ2 radians, Δd metres)."""
        return self.joint_grid.steps

    @property
    def n_reached(self) -> int:
        """The same as ``n_expanded`` (PlanResult's name)."""
        return self.n_expanded

    @property
    def path_length(self) -> float:
        """Length of the end-effector polyline through the waypoints, metres (as PlanResult)."""
        if len(self.points) < 2:
            return 0.0
        return float(np.sum(np.linalg.norm(np.diff(self.points, axis=0), axis=1)))

    @property
    def joint_travel(self) -> tuple[float, float, float]:
        """``sum |Δq|`` per joint along the waypoints: (θ1 rad, θ2 rad, d m)."""
        if len(self.joints) < 2:
            return (0.0, 0.0, 0.0)
        return tuple(float(v) for v in np.abs(np.diff(self.joints, axis=0)).sum(axis=0))

    def summary(self) -> str:
        """One line: moves, length, joint travel and elbow switches (or the reason)."""
        if not self.reached:
            return f"goal not reached: {self.reason} ({self.n_expanded} nodes reached)"
        t1, t2, d = self.joint_travel
        line = (f"reached in {self.iterations} joint moves, path length {self.path_length:.3f} m, "
                f"joint travel {math.degrees(t1):.1f}°, {math.degrees(t2):.1f}°, {d:.3f} m, "
                f"{self.switches} elbow switch{'es' if self.switches != 1 else ''}")
        if self.motion is not None and self.clearance < 0:
            line += "; on the real arm it " + self.motion.describe()
        return line


# ---------------------------------------------------------------- the planner
def plan_joint_space(robot: Scara, scene: Scene, *, resolution=None, safe: bool = False, margin: float = 0.0,
                     tolerance: float = 5e-4, goal=None, start=None, goal_tolerance: float | None = None,
                     memory_limit: int | None = DEFAULT_MEMORY_LIMIT,
                     allow_robot_mismatch: bool = False) -> JointPlanResult:
    """Plan from the start configuration to the goal on a grid over the joints (module docstring).

    Parameters
    ----------
    robot : Scara
    scene : Scene
    resolution : (Δθ1, Δθ2, Δd), optional
        Joint steps asked for (radians, radians, metres); each axis uses the
        largest step not above it that divides its joint range
        (:class:`JointGrid`).  Default: ``(s / (a + c), s / c, s)`` with
        ``s = scene.cell_size``: one step moves the end effector by at most a cell.
    safe : bool
        False: the paper's cell model at every node (moves unchecked).  True:
        nodes and moves certified by :func:`~scara_lib.collision.verify_motion`
        at ``margin`` (module docstring).
    margin : float
        Clearance safe mode keeps, metres (>= 0; only with ``safe``).
    tolerance : float
        :func:`~scara_lib.collision.verify_motion`'s sampling tolerance, metres.
    goal : (x, y, z), optional
        Overrides ``scene.goal`` (frame 0, metres).
    start : (θ1, θ2, d), optional
        Overrides ``scene.start``.
    goal_tolerance : float, optional
        Radius (metres) of the goal set around the goal; default
        :func:`default_goal_tolerance` (half a joint step's end-effector motion).
    memory_limit : int or None
        Bytes the plan may need (:data:`BYTES_PER_NODE` or
        :data:`SAFE_BYTES_PER_NODE` per node, :data:`BYTES_PER_CELL` per
        workspace cell and the chunked loops' buffers); a larger plan raises
        before allocation.
    allow_robot_mismatch : bool
        As for :func:`scara_lib.plan`.

    Returns
    -------
    JointPlanResult

    Raises
    ------
    ValueError
        A bad argument (the message names it), the start outside the joint
        limits or (paper mode) its node in collision, start or goal outside
        the workspace grid, an obstacle on the base, a robot other than the
        scene's, or a plan over the memory limit.
    """
    as_robot(robot)
    as_scene(scene)
    safe = _checks.flag(safe, "safe")
    margin = _checks.real(margin, "margin", nonneg=True, unit="metres")
    tolerance = _checks.real(tolerance, "tolerance", positive=True, unit="metres")
    memory_limit = _checks.memory_limit(memory_limit)
    if goal_tolerance is not None:
        goal_tolerance = _checks.real(goal_tolerance, "goal_tolerance", positive=True, unit="metres")
    if not _checks.flag(allow_robot_mismatch, "allow_robot_mismatch"):
        _check_robot_matches(robot, scene)
    if margin and not safe:
        raise ValueError("margin is kept only by the safe planner: pass safe=True as well")
    _check_structure(robot)
    t0 = time.perf_counter()
    jgrid = JointGrid.for_robot(robot, default_resolution(robot, scene.cell_size) if resolution is None
                                else resolution)
    wshape = WorkspaceGrid.for_robot(robot, scene.cell_size, c1=scene.c1, c2=scene.c2, memory_limit=None).shape
    n_cells = wshape[0] * wshape[1] * wshape[2]
    per_node = SAFE_BYTES_PER_NODE if safe else BYTES_PER_NODE
    need = jgrid.n_nodes * per_node + n_cells * BYTES_PER_CELL
    chunk = _CHUNK
    if memory_limit is not None:
        spare = memory_limit - need
        if spare < 65_536 * _CHUNK_BYTES:
            n1, n2, n3 = jgrid.shape
            raise ValueError(f"a joint grid of {n1} x {n2} x {n3} nodes (resolution {_show_res(jgrid.steps)}) with "
                             f"a workspace grid of {n_cells} cells needs about "
                             f"{(need + 65_536 * _CHUNK_BYTES) / 2**20:.0f} MiB, over memory_limit = "
                             f"{memory_limit / 2**20:.0f} MiB; use coarser steps or raise memory_limit")
        chunk = int(min(_CHUNK, spare // _CHUNK_BYTES))
    ws = discretize(robot, scene, goal=goal, start=start, memory_limit=None)
    grid = ws.grid
    goal_tol = default_goal_tolerance(robot, jgrid) if goal_tolerance is None else goal_tolerance
    start_node = jgrid.node(ws.start_q)
    t1 = time.perf_counter()
    edges = None
    start_cl = math.inf
    if safe:
        cl, edges = _safe(robot, jgrid, scene.obstacles, margin, tolerance, chunk)
        free = cl >= margin + tolerance / 2
        del cl
        start_cl = verify_motion(robot, scene.obstacles, [ws.start_q], tolerance=tolerance).clearance
        _edges_from_start(robot, scene.obstacles, jgrid, free, edges, start_node, ws.start_q, margin, tolerance)
    else:
        free = paper_free_nodes(robot, jgrid, grid, ws.obstacles, chunk=chunk)
        if not free[start_node]:
            raise ValueError(_start_problem(robot, grid, ws, jgrid, start_node))
    gmask = goal_nodes(robot, jgrid, ws.goal, goal_tol)
    t2 = time.perf_counter()
    if safe and start_cl < margin:
        dist = np.full(jgrid.shape, -1, np.int32)
        dist[start_node] = 0
        reached_at = None
    else:
        dist, reached_at, _ = joint_fill(free, start_node, gmask, edges=edges)
    t3 = time.perf_counter()
    n_expanded = int(np.count_nonzero(dist >= 0))
    common = dict(dist=dist, free=free, goal_mask=gmask, joint_grid=jgrid, grid=grid, workspace=ws,
                  n_expanded=n_expanded, start_node=start_node, goal_tolerance=float(goal_tol), safe=safe,
                  margin=float(margin), tolerance=float(tolerance))
    if reached_at is None:
        if safe and start_cl < margin:
            reason = (f"the start configuration keeps only {start_cl * 1e3:.1f} mm of certified clearance, less "
                      f"than the margin of {margin * 1e3:.1f} mm")
        else:
            reason = _goal_problem(robot, ws, jgrid, free, gmask, goal_tol, safe, margin)
        return JointPlanResult(reached=False, iterations=None, nodes=np.zeros((0, 3), np.int64),
                               joints=np.zeros((0, 3)), points=np.zeros((0, 3)), switches=0, reason=reason,
                               **common, timings={"discretisation": t1 - t0, "masks": t2 - t1, "fill": t3 - t2,
                                                  "backtrack": 0.0, "verify": 0.0})
    # the goal node of the last level nearest to the goal point (ties: the lowest flat index)
    cand = np.flatnonzero((dist.reshape(-1) == reached_at) & gmask.reshape(-1))
    cidx = np.stack(np.unravel_index(cand, jgrid.shape), axis=-1)
    axes = jgrid.axes
    q_c = np.stack([axes[k][cidx[:, k]] for k in range(3)], axis=-1)
    err = np.linalg.norm(robot.fk(*q_c.T) - np.asarray(ws.goal), axis=-1)
    end = tuple(int(v) for v in cidx[int(np.argmin(err))])
    nodes = joint_backtrack(dist, start_node, end, edges=edges)
    joints = np.stack([axes[k][nodes[:, k]] for k in range(3)], axis=-1)
    joints[0] = ws.start_q
    t4 = time.perf_counter()
    motion = verify_motion(robot, scene.obstacles, joints, tolerance=tolerance)
    t5 = time.perf_counter()
    switches = int(np.count_nonzero(np.diff(solution_of(joints[:, 1]).astype(np.int64)) != 0))
    return JointPlanResult(reached=True, iterations=int(reached_at), nodes=nodes, joints=joints,
                           points=robot.fk(*joints.T), switches=switches, reason="", clearance=float(motion.clearance),
                           motion=motion, **common,
                           timings={"discretisation": t1 - t0, "masks": t2 - t1, "fill": t3 - t2,
                                    "backtrack": t4 - t3, "verify": t5 - t4})


def _show_res(steps) -> str:
    return f"{math.degrees(steps[0]):.3g}°, {math.degrees(steps[1]):.3g}°, {steps[2]:.3g} m"


def _edges_from_start(robot, boxes, jgrid: JointGrid, free, edges, start_node, start_q, margin, tolerance):
    """The moves out of the start node checked from the start configuration itself (the
    path's first waypoint), in place."""
    node = np.array(start_node)
    shape = np.array(jgrid.shape)
    for i, mv in enumerate(MOVES):
        n = node + mv
        edges[(i,) + tuple(node)] = False
        if not (np.all(n >= 0) and np.all(n < shape) and free[tuple(n)]):
            continue
        cl = verify_motion(robot, boxes, [start_q, jgrid.configuration(n)], tolerance=tolerance).clearance
        edges[(i,) + tuple(node)] = cl >= margin


def _start_problem(robot, grid, ws: Workspace, jgrid: JointGrid, node) -> str:
    q = jgrid.configuration(node)
    where = (f"start configuration (θ1 = {math.degrees(ws.start_q[0]):.2f}°, θ2 = {math.degrees(ws.start_q[1]):.2f}°, "
             f"d = {ws.start_q[2]:.4f} m), snapped to node {tuple(node)} (θ1 = {math.degrees(q[0]):.2f}°, "
             f"θ2 = {math.degrees(q[1]):.2f}°, d = {q[2]:.4f} m)")
    ee = grid.to_cell(*robot.fk(*q), check=False)
    if grid.contains_index(*ee) and ws.obstacles[tuple(ee)]:
        return f"{where}: the end effector is inside an obstacle cell"
    hits = []
    for name, (p0, p1, r) in robot.link_segments(*q).items():
        if name == "base":
            continue
        cells = capsule_cells(grid, p0, p1, r)
        inside = grid.contains_index(cells[:, 0], cells[:, 1], cells[:, 2])
        if not inside.all() or ws.obstacles[tuple(cells[inside].T)].any():
            hits.append(name)
    return f"{where}: the robot's links collide with an obstacle there ({', '.join(hits) or 'cell model'})"


def _goal_problem(robot, ws: Workspace, jgrid: JointGrid, free, gmask, goal_tol, safe, margin) -> str:
    keep = ("keeps a clearance of " f"{margin * 1e3:.1f} mm" if margin else "stays clear of the obstacles")
    if not gmask.any():
        q, valid, reason = robot.ik(*ws.goal)
        if np.all(reason == IKReason.OUT_OF_REACH):
            return "the goal is outside the robot's reach"
        if not valid.any():
            return "the goal needs joint values outside the limits (" + ", ".join(
                f"solution {k + 1}: {IKReason(int(r)).label}" for k, r in enumerate(reason)) + ")"
        return (f"no node of the joint grid has its end effector within {goal_tol * 1e3:.1f} mm of the goal: "
                "use a finer resolution or a larger goal_tolerance")
    if not (gmask & free).any():
        if safe:
            return f"safe mode: no goal node {keep} on the real geometry"
        return (f"no goal node is free: the links collide at all {int(gmask.sum())} nodes within "
                f"{goal_tol * 1e3:.1f} mm of the goal")
    if safe:
        return f"safe mode: no motion through the joint grid that {keep} leads to the goal"
    return "the goal is cut off: no collision-free path through the joint grid leads to it"
