"""The paper's cell model (Steps 3 and 5, eqs. 11-17): which poses the grid refuses.

The rule, as the paper states it
--------------------------------
The points that represent each link are carried to frame "e" (eqs. 15-17)
and through eqs. 11-13 to ``(f, c, h)`` values, which are rounded: a link
*occupies* the cells that hold its points.  The obstacles' points are
rounded the same way and marked -1 (eq. 9, Fig. 11).  A pose is refused when
one of the cells a link occupies holds -1, or lies outside the matrix.  The
literal version, points sampled and rounded one by one, is
:mod:`scara_lib.literal.cells`.

Its exact limit, computed here
------------------------------
With densely sampled points a link occupies every cell its capsule
*overlaps* (the distance from its axis to the cell's box is less than its
radius) and an obstacle every cell it overlaps (with positive volume:
:meth:`~scara_lib.grid.WorkspaceGrid.box_cells`); a solid that only touches a
cell's face does not occupy it (no point of it lies inside the cell).  The cells of one box form
a block aligned with the grid, so the union of the cells a box leaves -1 is
one box, the box *grown to whole cells*
(:attr:`~scara_lib.grid.Workspace.cell_boxes`).  A link overlaps a -1 cell
exactly when its capsule overlaps one of those grown boxes: the rule is the
exact clearance of :mod:`scara_lib.collision.clearance`, taken against the
grown boxes, negative (below ``-TOUCH``) for a collision.  A link overlaps a
cell outside the matrix when its capsule crosses the matrix's outer faces.

What it guarantees, and what not
--------------------------------
Every real box lies inside its grown box, so a pose the rule accepts keeps a
clearance of at least zero to the real boxes: **no waypoint of a path
overlaps a box** (up to a cell of room is lost: a passage narrower than the
arm plus the cells it overlaps is closed).  The rule looks at poses only: the
motion between two waypoints (joint interpolation, the elbow swing through
θ2 = 0) is not checked; :func:`~scara_lib.collision.verify_motion` measures
it and the safe planner (``safe=True``) certifies it.

The functions
-------------
- :func:`pose_free`: the rule at any configurations (the start, the goal,
  joint-grid nodes);
- :func:`cell_masks`: the rule at every cell of the matrix and both elbows at
  once (the dual grid), vectorised with the arm's structure (links 1 and 2
  depend on the column (f, c) and the elbow only; the quill is a vertical
  capsule above the end effector);
- :func:`node_masks`: the rule at every node of a joint grid;
- :func:`link_cells` and :func:`link_occupancy`: the cells a link overlaps, for
  one pose, as a report (notebook 04, the widgets).

Examples
--------
>>> from scara_lib import load_robot, load_scene, discretize
>>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
>>> ws = discretize(robot, scene)
>>> occ = link_occupancy(robot, ws.grid, ws.obstacle_cells, tuple(ws.goal_cell), 1)
>>> occ.free, sorted(occ.cells)
(True, ['link1', 'link2', 'link3'])
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _checks
from ..data import BoxArrays
from ..grid import ColumnIK, JointGrid, Workspace, WorkspaceGrid
from ..kinematics import Elbow, IKReason, Scara, as_robot
from ..search.graph import state_array
from .clearance import (arm_clearance, configuration_clearance, moving_link_segments, quill_span, rect_distance,
                        segment_box_distance)

__all__ = ["TOUCH", "pose_free", "inside_matrix", "cell_masks", "node_masks", "link_cells", "Occupancy",
           "link_occupancy"]

#: metres: a capsule that reaches less than this into a cell only touches it (rounding
#: of a tangency, e.g. a link radius equal to half a cell, is not an overlap)
TOUCH = 1e-9


def _as_workspace(ws) -> Workspace:
    if not isinstance(ws, Workspace):
        raise _checks.InputError(f"ws must be a Workspace (scara_lib.discretize(robot, scene)), got {_checks.show(ws)}")
    return ws


# ---------------------------------------------------------------- any configuration
def inside_matrix(grid: WorkspaceGrid, p0, p1, radius: float) -> np.ndarray:
    """True where a capsule overlaps no cell outside the matrix (its axis ends at least
    ``radius - TOUCH`` inside every outer face of :meth:`~scara_lib.grid.WorkspaceGrid.bounds_0`).

    Parameters
    ----------
    grid : WorkspaceGrid
    p0, p1 : array_like, (..., 3)
        Axis ends, frame 0, metres.
    radius : float

    Returns
    -------
    ndarray of bool, (...)
    """
    lo, hi = grid.bounds_0()
    room = np.inf
    for p in (np.asarray(p0, float), np.asarray(p1, float)):
        room = np.minimum(room, np.minimum(p - lo, hi - p).min(axis=-1))
    return room >= radius - TOUCH


def pose_free(robot: Scara, ws: Workspace, theta1, theta2, d) -> np.ndarray:
    """The paper's rule at configurations: no link overlaps a -1 cell or leaves the matrix.

    Parameters
    ----------
    robot : Scara
    ws : Workspace
        The scene in the matrix (:func:`scara_lib.discretize`).
    theta1, theta2, d : array_like
        Radians and metres, broadcast together to the shape ``...``.

    Returns
    -------
    ndarray of bool, (...)
        Joint limits are not part of the rule (the IK and the grids keep them).

    Examples
    --------
    >>> from scara_lib import load_robot, load_scene, discretize
    >>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    >>> bool(pose_free(robot, discretize(robot, scene), *scene.start))
    True
    """
    as_robot(robot)
    _as_workspace(ws)
    th = [_checks.float_array(v, k) for k, v in (("theta1", theta1), ("theta2", theta2), ("d", d))]
    ok = configuration_clearance(robot, ws.cell_boxes, *th).clearance >= -TOUCH
    for p0, p1, r in moving_link_segments(robot, *th).values():
        ok &= inside_matrix(ws.grid, p0, p1, r)
    ee = robot.fk(*th)
    return ok & ~_in_boxes(ee, ws.cell_boxes)


def _in_boxes(p: np.ndarray, boxes: BoxArrays) -> np.ndarray:
    """(...) True where a point lies inside a box (more than TOUCH inside every face)."""
    if len(boxes.lo) == 0:
        return np.zeros(p.shape[:-1], dtype=bool)
    depth = np.minimum(p[..., None, :] - boxes.lo, boxes.hi - p[..., None, :]).min(axis=-1)
    return (depth > TOUCH).any(axis=-1)


def _vertical_hits(x, y, z, span, radius: float, boxes: BoxArrays) -> np.ndarray:
    """(n, K) True where a vertical capsule overlaps a box.

    The capsule's axis runs from ``z[k] + span[0]`` to ``z[k] + span[1]`` above
    the point ``(x[i], y[i])``.  Its distance to a box is ``sqrt(dxy² + dz²)``:
    ``dxy`` from the axis to the box's footprint, ``dz`` the vertical gap of the
    two height ranges; below ``radius - TOUCH`` on the columns near a box, the
    heights that overlap form one interval.
    """
    x, y, z = (np.asarray(v, float).reshape(-1) for v in (x, y, z))
    hit = np.zeros((x.size, z.size), dtype=bool)
    reach = radius - TOUCH
    if reach <= 0:
        # a point (radius 0): inside a box, more than TOUCH from its faces
        for k in range(len(boxes.lo)):
            inside = (np.minimum.reduce([x - boxes.lo[k, 0], boxes.hi[k, 0] - x, y - boxes.lo[k, 1],
                                         boxes.hi[k, 1] - y]) > TOUCH)
            zin = (z + span[1] > boxes.lo[k, 2] + TOUCH) & (z + span[0] < boxes.hi[k, 2] - TOUCH)
            hit |= inside[:, None] & zin[None, :]
        return hit
    for k in range(len(boxes.lo)):
        dxy = rect_distance(x, y, boxes.lo[k:k + 1], boxes.hi[k:k + 1])[:, 0]
        near = np.flatnonzero(dxy < reach)
        if near.size == 0:
            continue
        w = np.sqrt(reach * reach - dxy[near] ** 2)[:, None]                            # (n', 1)
        # gap(z) < w  <=>  z + span[1] > lo_z - w  and  z + span[0] < hi_z + w
        hit[near] |= (z[None, :] + span[1] > boxes.lo[k, 2] - w) & (z[None, :] + span[0] < boxes.hi[k, 2] + w)
    return hit


def _vertical_inside(grid: WorkspaceGrid, x, y, z, span, radius: float) -> np.ndarray:
    """(n, K) True where that vertical capsule overlaps no cell outside the matrix."""
    lo, hi = grid.bounds_0()
    x, y, z = (np.asarray(v, float).reshape(-1) for v in (x, y, z))
    side = np.minimum.reduce([x - lo[0], hi[0] - x, y - lo[1], hi[1] - y])[:, None]
    up = np.minimum(z + span[0] - lo[2], hi[2] - (z + span[1]))[None, :]
    return np.minimum(side, up) >= radius - TOUCH


# ---------------------------------------------------------------- every cell of the matrix
def cell_masks(robot: Scara, ws: Workspace, ik: ColumnIK) -> np.ndarray:
    """Where each elbow can be by the paper's rule, for every cell at once.

    Parameters
    ----------
    robot : Scara
    ws : Workspace
    ik : ColumnIK
        :func:`scara_lib.grid.column_ik` of ``ws.grid``.

    Returns
    -------
    free : ndarray of bool, (2, F, C, H)
        ``free[elbow.index]``: with the end effector on the cell's centre and that
        elbow the IK is valid (eq. 23) and no link overlaps a -1 cell or leaves the
        matrix (equal to :func:`pose_free` at the cell's IK; the cell itself is
        not -1).
    """
    as_robot(robot)
    _as_workspace(ws)
    grid = ws.grid
    F, C, H = grid.shape
    col_ok = ik.reason == IKReason.OK                                            # (2, F, C)
    free = state_array(2, (F, C, H))                  # laid out for the fill: no copy there
    np.logical_and(col_ok[..., None] & ik.d_ok[None, None, None, :], ~ws.obstacle_cells[None], out=free)
    # links 1 and 2: horizontal capsules, one configuration per column and elbow
    t1, t2 = np.where(col_ok, ik.theta1, 0.0), np.where(col_ok, ik.theta2, 0.0)
    arm_ok = arm_clearance(robot, ws.cell_boxes, t1, t2) >= -TOUCH
    segs = moving_link_segments(robot, t1, t2, 0.0)
    for name in ("link1", "link2"):
        arm_ok &= inside_matrix(grid, *segs[name])
    free &= arm_ok[..., None]
    # the quill: a vertical capsule above the end effector, the same for both elbows
    y_f, x_c, z_h = grid.axes_0()
    X, Y = np.meshgrid(x_c, y_f)                       # (F, C): column c at x_c[c], row f at y_f[f]
    lo, hi, r = quill_span(robot)
    quill_ok = ~_vertical_hits(X, Y, z_h, (lo, hi), r, ws.cell_boxes)
    quill_ok &= _vertical_inside(grid, X, Y, z_h, (lo, hi), r)
    free &= quill_ok.reshape(F, C, H)[None]
    return free


# ---------------------------------------------------------------- every node of a joint grid
def node_masks(robot: Scara, ws: Workspace, jgrid: JointGrid) -> np.ndarray:
    """The paper's rule at every node of a joint grid (the joint-space planner's paper mode).

    Returns
    -------
    ndarray of bool, (n1, n2, n3)
        Equal to :func:`pose_free` at the nodes' configurations, computed where each
        link varies: link 1 per θ1, link 2 per (θ1, θ2), the quill per node.

    Examples
    --------
    >>> import math
    >>> from scara_lib import load_robot, load_scene, discretize
    >>> from scara_lib.grid import JointGrid
    >>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    >>> jg = JointGrid.for_robot(robot, (math.radians(5), math.radians(5), 0.05))
    >>> free = node_masks(robot, discretize(robot, scene), jg)
    >>> free.shape, bool(0.5 < free.mean() < 1.0)
    ((43, 64, 6), True)
    """
    as_robot(robot)
    _as_workspace(ws)
    if not isinstance(jgrid, JointGrid):
        raise _checks.InputError(f"jgrid must be a JointGrid (JointGrid.for_robot(robot, resolution)), "
                                 f"got {_checks.show(jgrid)}")
    t1, t2, d = jgrid.axes
    n1, n2, n3 = jgrid.shape
    T1, T2 = np.meshgrid(t1, t2, indexing="ij")
    arm_ok = arm_clearance(robot, ws.cell_boxes, T1, T2) >= -TOUCH
    segs = moving_link_segments(robot, T1, T2, 0.0)
    for name in ("link1", "link2"):
        arm_ok &= inside_matrix(ws.grid, *segs[name])
    ee = robot.fk(T1, T2, 0.0)
    z = robot.z_of_d(d)
    lo, hi, r = quill_span(robot)
    ok = ~_vertical_hits(ee[..., 0], ee[..., 1], z, (lo, hi), r, ws.cell_boxes)
    ok &= _vertical_inside(ws.grid, ee[..., 0], ee[..., 1], z, (lo, hi), r)
    ok &= ~_vertical_hits(ee[..., 0], ee[..., 1], z, (0.0, 0.0), 0.0, ws.cell_boxes)   # the end effector itself
    return arm_ok[..., None] & ok.reshape(n1, n2, n3)


# ---------------------------------------------------------------- one pose, as a report
def link_cells(grid: WorkspaceGrid, p0, p1, radius: float) -> np.ndarray:
    """The cells a capsule overlaps (the exact limit of its points rounded, eqs. 14, 11-13).

    Parameters
    ----------
    grid : WorkspaceGrid
    p0, p1 : (3,) array_like
        The capsule's axis end points, frame 0, metres.
    radius : float
        Metres.

    Returns
    -------
    ndarray of int64, (n, 3)
        ``(f, c, h)`` of every cell whose box lies closer than ``radius`` (- :data:`TOUCH`)
        to the axis, in lexicographic order; cells outside the matrix are included.

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> grid = WorkspaceGrid.for_robot(load_robot("cobra600"), 0.02)
    >>> p = grid.to_point(30, 30, 10) + [0.001, 0.002, 0.0]    # a ball 1 mm along x0, 2 mm along y0 off a centre
    >>> link_cells(grid, p, p, 0.005).tolist()                 # radius 5 mm: its own cell only
    [[30, 30, 10]]
    >>> link_cells(grid, p, p, 0.0085).tolist()                # 8.5 mm: the face 8 mm away (row f - 1) too
    [[29, 30, 10], [30, 30, 10]]
    """
    p0, p1 = (np.asarray(_checks.vector(p, name, 3), float) for name, p in (("p0", p0), ("p1", p1)))
    radius = _checks.real(radius, "radius", nonneg=True, unit="metres")
    size = np.array([grid.relation, grid.relation, grid.dz])
    pe0, pe1 = grid.zero_to_e(p0), grid.zero_to_e(p1)
    lo = np.floor((np.minimum(pe0, pe1) - radius) / size).astype(np.int64) - 1
    hi = np.ceil((np.maximum(pe0, pe1) + radius) / size).astype(np.int64) + 1
    idx = np.stack(np.meshgrid(*(np.arange(a, b + 1) for a, b in zip(lo, hi)), indexing="ij"), -1).reshape(-1, 3)
    # each candidate cell's box in frame "e", and the axis' distance to it
    c_lo, c_hi = (idx - 0.5) * size, (idx + 0.5) * size
    dist = segment_box_distance(pe0[None], pe1[None], c_lo, c_hi)
    return idx[dist < radius - TOUCH]


@dataclass(frozen=True)
class Occupancy:
    """The cells each moving link overlaps for one cell and one elbow (the paper's rule, one pose).

    Attributes
    ----------
    cell : (f, c, h)
    elbow : Elbow
    point : (3,) ndarray
        The cell's centre in frame 0 (eqs. 19-22).
    q : (θ1, θ2, d) or None
        The joints of that elbow (None when the IK fails).
    reason : IKReason
        Why the IK of that elbow fails (``IKReason.OK`` when it does not).
    cells : dict name -> ndarray (n, 3) int
        Cells each moving link overlaps (may lie outside the matrix).
    hits : dict name -> ndarray (n,) bool
        Which of those cells hold -1 (an obstacle's points) or lie outside the matrix.
    ee_in_obstacle : bool
        The cell itself is -1.
    free : bool
        The planner's verdict (:func:`cell_masks` at this cell and elbow).
    """

    cell: tuple[int, int, int]
    elbow: Elbow
    point: np.ndarray
    q: tuple[float, float, float] | None
    reason: IKReason
    cells: dict = field(default_factory=dict)
    hits: dict = field(default_factory=dict)
    ee_in_obstacle: bool = False
    free: bool = False

    @property
    def colliding_links(self) -> list[str]:
        """Names of the links with at least one cell on -1 or outside the matrix."""
        return [name for name, h in self.hits.items() if np.any(h)]

    def describe(self) -> str:
        """One line such as ``solution 2: θ1 = +12.3°, θ2 = -45.6°, d = 0.100 m — free``."""
        head = f"solution {int(self.elbow)}: "
        if self.q is None:
            return head + f"no configuration — {self.reason.label}"
        t1, t2, d = self.q
        head += f"θ1 = {np.degrees(t1):+.1f}°, θ2 = {np.degrees(t2):+.1f}°, d = {d:.3f} m — "
        if self.ee_in_obstacle:
            return head + "the cell is an obstacle"
        if self.free:
            return head + "free"
        return head + "collides (" + ", ".join(self.colliding_links) + ")"


def link_occupancy(robot: Scara, grid: WorkspaceGrid, obstacles: np.ndarray, cell, elbow) -> Occupancy:
    """The cells each moving link overlaps with the end effector on ``cell`` and ``elbow``.

    Parameters
    ----------
    robot : Scara
    grid : WorkspaceGrid
    obstacles : ndarray of bool, (F, C, H)
        The -1 cells (e.g. ``discretize(robot, scene).obstacle_cells``).
    cell : (f, c, h), 0-based
    elbow : Elbow (or 1 / 2)

    Returns
    -------
    Occupancy
        ``cells`` is empty when the IK of that elbow fails.  With the obstacle
        cells of a scene, ``free`` is :func:`cell_masks` at that cell and elbow.

    Raises
    ------
    ValueError
        If ``cell`` lies outside the matrix or ``elbow`` is not an elbow.
    """
    as_robot(robot)
    if not isinstance(grid, WorkspaceGrid):
        raise _checks.InputError(f"grid must be a WorkspaceGrid, got {_checks.show(grid)}")
    _checks.mask(obstacles, "obstacles", grid.shape)
    elbow = Elbow.coerce(elbow)
    f, c, h = _checks.cell(cell, "cell")
    point = grid.to_point(f, c, h)                         # raises outside the matrix
    q, valid, reason = robot.ik(*point)
    k = elbow.index
    ee_obst = bool(obstacles[f, c, h])
    if not valid[k]:
        return Occupancy(cell=(f, c, h), elbow=elbow, point=point, q=None, reason=IKReason(int(reason[k])),
                         ee_in_obstacle=ee_obst)
    qk = tuple(float(v) for v in q[k])
    cells, hits = {}, {}
    for name, (p0, p1, radius) in moving_link_segments(robot, *qk).items():
        arr = link_cells(grid, p0, p1, radius)
        inside = grid.contains_index(arr[:, 0], arr[:, 1], arr[:, 2])
        hit = ~inside
        hit[inside] = obstacles[arr[inside, 0], arr[inside, 1], arr[inside, 2]]
        cells[name], hits[name] = arr, hit
    free = not ee_obst and not any(np.any(v) for v in hits.values())
    return Occupancy(cell=(f, c, h), elbow=elbow, point=point, q=qk, reason=IKReason.OK, cells=cells, hits=hits,
                     ee_in_obstacle=ee_obst, free=free)
