"""The workspace matrix of the paper (Figs. 9-11, eqs. 10-22).

A frame "e" sits at one corner of the workspace (eq. 10):
``T0 = Rz(π/2) · Trans(c1, -c2, c3)``, so ``x_e = c2 - y0``, ``y_e = x0 + c1``
and ``z_e = z0 + c3``.  Cells are counted from that corner: row ``f`` along
``x_e``, column ``c`` along ``y_e``, height ``h`` along ``z_e`` (eqs. 11-13,
0-based here; the paper counts from 1):

    f · relation = x_e,    c · relation = y_e,    h · dz = z_e

This module owns the grids the planners search: the workspace matrix, its
geometry (:class:`WorkspaceGrid`) and a scene put into it (:class:`Workspace`,
:func:`discretize`: obstacles -1, start -2, goal -3 as in Figs. 11-12); the
moves between cells (:data:`MOVES`, the paper's "one component along one
axis", and :data:`MOVES_26`); and the grid over the joints (:class:`JointGrid`)
of the joint-space planner.

Going back from "e" to 0 uses the true inverse of T0 (the paper's eq. 22
writes ``T0ᵀ``, which loses the translation).

The height layers are spaced ``dz`` (the stroke divided into a whole number
of layers, as close to ``relation`` as possible) and offset by ``c3`` so that
the end effector's heights at both ends of the stroke, ``d = 0`` and
``d = d_max``, are layer centres.  The grid holds every cell that a link of
the robot can occupy (reach plus link radius, floor to the top of the quill),
not only the end effector's reach.

Examples
--------
>>> from scara_lib import load_robot, load_scene
>>> from scara_lib.grid import WorkspaceGrid
>>> robot = load_robot("cobra600")
>>> grid = WorkspaceGrid.for_robot(robot, cell_size=0.02)
>>> grid.shape
(67, 67, 34)
>>> f, c, h = grid.to_cell(0.0, 0.0, robot.z_of_d(0.0))      # the origin column, d = 0
>>> grid.to_point(f, c, h).round(3).tolist()
[0.0, 0.0, 0.387]
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from . import _checks, budget
from .data import BoxArrays, Scene, as_box_arrays, as_boxes, as_scene
from .kinematics import Elbow, IKReason, Scara, as_robot, numeric

__all__ = ["MOVES", "MOVES_26", "moves_of", "move_index", "WorkspaceGrid", "ColumnIK", "column_ik", "Workspace", "discretize",
           "nearest_index", "robot_extent", "JointGrid", "default_resolution"]

#: the six face moves of Step 3 ("a displacement ... in all the directions", one
#: component along one axis), in the order every fill and backtrack uses
MOVES = _checks.frozen_array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], "MOVES")


def _moves_26() -> np.ndarray:
    edges = [m for m in itertools.product((-1, 0, 1), repeat=3) if sum(map(abs, m)) == 2]
    corners = [m for m in itertools.product((-1, 0, 1), repeat=3) if sum(map(abs, m)) == 3]
    return _checks.frozen_array(np.concatenate([np.asarray(MOVES), np.array(edges), np.array(corners)]), "MOVES_26")


#: the 26 moves of the 3×3×3 block: the 6 face moves first (:data:`MOVES` order), then
#: the 12 edge diagonals and the 8 corner diagonals, each in lexicographic order
MOVES_26 = _moves_26()


def moves_of(connectivity) -> np.ndarray:
    """The moves of a ``connectivity``, as in :func:`scara_lib.flood_fill` and ``scipy.ndimage``:
    the moves with at most that many nonzero components.

    ``1``: the 6 face moves (:data:`MOVES`); ``2``: also the 12 edge diagonals (18);
    ``3``: all 26 neighbours.

    Examples
    --------
    >>> moves_of(1).shape, moves_of(2).shape, moves_of(3).shape, bool((moves_of(3)[:6] == MOVES).all())
    ((6, 3), (18, 3), (26, 3), True)
    """
    n = _checks.integer(connectivity, "connectivity")
    if n not in (1, 2, 3):
        raise _checks.InputError(f"connectivity must be 1 (the 6 face moves), 2 (18, with the edge diagonals) or 3 "
                                 f"(all 26 neighbours), got {connectivity!r}")
    return MOVES_26[:(6, 18, 26)[n - 1]]


def move_index(axis: int, sign: int) -> int:
    """The index in :data:`MOVES` of one step along ``axis`` (0, 1, 2) in direction ``sign`` (+1 / -1).

    Examples
    --------
    >>> move_index(0, 1), move_index(0, -1), move_index(2, 1)
    (0, 1, 4)
    """
    return 2 * int(axis) + (0 if sign > 0 else 1)


_EPS = 1e-9


def robot_extent(robot: Scara) -> tuple[float, float, float]:
    """Horizontal radius and height range any moving link can reach, metres.

    Returns
    -------
    (R, z_lo, z_hi)
        ``R``: largest horizontal distance from the z0 axis of a point of a
        link; ``z_lo``, ``z_hi``: lowest and highest height of a point of a
        link over the whole stroke (the base starts on the floor, ``z = 0``).

    Notes
    -----
    Frame origins come from the kinematic model (eqs. 5-8), not from the
    parameters: joint 2 at ``T2(0, 0)``'s origin, the end effector at its
    reach and at ``z(d)`` for both ends of the stroke.
    """
    R = 0.0
    z_lo, z_hi = 0.0, 0.0
    j2 = robot.joint2_origin()
    r_j2, z_j2 = float(np.hypot(j2[0], j2[1])), float(j2[2])
    for name, cap in robot.links.items():
        p0, p1 = np.asarray(cap.p0), np.asarray(cap.p1)
        r_local = max(np.hypot(*p0[:2]), np.hypot(*p1[:2])) + cap.radius
        if cap.frame in (0, 1):
            # frames 0 and 1 share the z0 axis and the floor as origin
            R = max(R, r_local)
            z_hi = max(z_hi, p0[2] + cap.radius, p1[2] + cap.radius)
            if cap.frame == 1:
                z_lo = min(z_lo, p0[2] - cap.radius, p1[2] - cap.radius)
        elif cap.frame == 2:
            R = max(R, r_j2 + r_local)
            z_hi = max(z_hi, z_j2 + p0[2] + cap.radius, z_j2 + p1[2] + cap.radius)
            z_lo = min(z_lo, z_j2 + p0[2] - cap.radius, z_j2 + p1[2] - cap.radius)
        else:
            # frame 3: the end effector, z3 pointing down; over the whole stroke
            R = max(R, robot.reach()[1] + r_local)
            for z_ee in robot.z_of_d(np.asarray(robot.d_limits)):
                for p in (p0, p1):
                    z_hi = max(z_hi, z_ee - p[2] + cap.radius)
                    z_lo = min(z_lo, z_ee - p[2] - cap.radius)
    return float(R), float(z_lo), float(z_hi)


def nearest_index(q) -> np.ndarray:
    """Grid coordinates in cells (eqs. 14, 11-13 before rounding) to the nearest index.

    A point on a cell edge (``q = k + 1/2``, e.g. a start at x0 = -0.05 m on a 2 cm grid)
    must land in the same cell whatever the last bit of sin and cos: numpy versions
    differ by an ulp there, and plain rounding would pick either neighbour.  Within
    1e-9 cell of an edge, ``q`` is put exactly on it, then rounded half to even.

    Parameters
    ----------
    q : array_like of float, any shape

    Returns
    -------
    ndarray of int64, the shape of ``q``

    Examples
    --------
    >>> nearest_index([34.5, 34.5 + 1e-12, 17.5 - 1e-12, 2.4]).tolist()
    [34, 34, 18, 2]
    """
    q = np.asarray(q, dtype=float)
    half = np.floor(q) + 0.5
    return np.rint(np.where(np.abs(q - half) < 1e-9, half, q)).astype(np.int64)


@dataclass(frozen=True)
class WorkspaceGrid:
    """The discretised workspace: geometry of the matrix, no contents.

    Attributes
    ----------
    relation : float
        Cell size along x_e and y_e (the paper's "relation"), metres.
    dz : float
        Layer spacing along z_e, metres.
    c1, c2, c3 : float
        Offsets of frame "e" (eq. 10).
    shape : (F, C, H)
        Rows, columns and heights of the matrix.
    """

    relation: float
    dz: float
    c1: float
    c2: float
    c3: float
    shape: tuple[int, int, int]

    def __post_init__(self):
        for k in ("relation", "dz"):
            object.__setattr__(self, k, _checks.real(getattr(self, k), f"WorkspaceGrid.{k}", positive=True,
                                                     unit="metres"))
        for k in ("c1", "c2", "c3"):
            object.__setattr__(self, k, _checks.real(getattr(self, k), f"WorkspaceGrid.{k}", unit="metres"))
        shape = self.shape
        if isinstance(shape, (str, bytes)) or not hasattr(shape, "__len__") or len(shape) != 3:
            raise ValueError(f"WorkspaceGrid.shape must be three cell counts (F, C, H), got {_checks.show(shape)}")
        shape = tuple(_checks.integer(n, f"WorkspaceGrid.shape[{i}]", positive=True) for i, n in enumerate(shape))
        if shape[0] * shape[1] * shape[2] > budget.MAX_CELLS:
            raise ValueError(f"WorkspaceGrid.shape {shape} has more than {budget.MAX_CELLS} cells")
        object.__setattr__(self, "shape", shape)

    # ------------------------------------------------------------ construction
    @classmethod
    def for_robot(cls, robot: Scara, cell_size: float, *, c1=None, c2=None) -> "WorkspaceGrid":
        """The smallest grid that holds every cell the robot's links can occupy.

        Parameters
        ----------
        robot : Scara
        cell_size : float
            The paper's "relation", metres.
        c1, c2 : float, optional
            Frame "e" offsets (eq. 10); by default the links' horizontal reach
            rounded up to whole cells, which puts the robot's axis on a cell
            centre.  Given values must be at least that reach.

        Raises
        ------
        ValueError
            For a non-positive cell size, offsets that cut off part of the
            links' reach, or a grid of more than :data:`scara_lib.budget.MAX_CELLS`
            cells (the planners check their memory budget against
            :attr:`n_cells` before they allocate anything, :mod:`scara_lib.budget`).
        """
        as_robot(robot)
        s = _checks.real(cell_size, "cell_size", positive=True, unit="metres")
        R, z_lo, z_hi = robot_extent(robot)
        MAX_CELLS = budget.MAX_CELLS
        d0, d1 = robot.d_limits
        # the cell counts are computed in floats first: a tiny cell or a huge robot must
        # be refused here, not overflow (or allocate terabytes) further on
        n_axis = (R + R) / s + 3.0
        n_stroke_f = (d1 - d0) / s
        if not (math.isfinite(n_axis) and math.isfinite(n_stroke_f)) or n_axis > MAX_CELLS or \
                n_stroke_f > MAX_CELLS:
            raise ValueError(f"cell_size = {s!r} m is too small for a robot of reach {R:.4g} m: "
                             "the grid would have more cells than can be indexed; use larger cells")
        auto = math.ceil(R / s - _EPS) * s
        c1 = auto if c1 is None else _checks.real(c1, "c1", positive=True, unit="metres")
        c2 = auto if c2 is None else _checks.real(c2, "c2", positive=True, unit="metres")
        for k, v in (("c1", c1), ("c2", c2)):
            if v < R - _EPS:
                raise ValueError(f"workspace offset {k} = {v:.4f} m is smaller than the robot's reach "
                                 f"with its links ({R:.4f} m): the grid would cut the arm off")
            if (v + R) / s > MAX_CELLS:
                raise ValueError(f"workspace offset {k} = {v:.4g} m makes the grid too large to index "
                                 f"at cell_size = {s} m")
        n_stroke = max(1, round(n_stroke_f))
        dz = (d1 - d0) / n_stroke if d1 > d0 else s
        z_bottom = float(robot.z_of_d(d1))          # end effector at full stroke: a layer centre
        below = math.ceil((z_bottom - min(z_lo, 0.0)) / dz - _EPS)
        above = math.ceil((z_hi - z_bottom) / dz - _EPS)
        c3 = below * dz - z_bottom                    # layer 0 at z0 = -c3, at or below the floor
        F = math.ceil((c2 + R) / s - _EPS) + 1
        C = math.ceil((c1 + R) / s - _EPS) + 1
        H = below + above + 1
        n = F * C * H                                 # Python ints: no overflow
        if n > MAX_CELLS:
            raise ValueError(f"a grid of {F} x {C} x {H} cells at cell_size = {s} m has more than "
                             f"{MAX_CELLS} cells; use larger cells")
        return cls(relation=s, dz=float(dz), c1=float(c1), c2=float(c2), c3=float(c3), shape=(F, C, H))

    # ------------------------------------------------------------ transforms
    @property
    def T0(self) -> np.ndarray:
        """Eq. (10), frame 0 → "e", shape (4, 4)."""
        return numeric()["T0"](self.c1, self.c2, self.c3)

    @property
    def T0_inverse(self) -> np.ndarray:
        """The true inverse of T0, "e" → frame 0 (the corrected eq. 22), shape (4, 4)."""
        return numeric()["T0_inverse"](self.c1, self.c2, self.c3)

    @property
    def n_cells(self) -> int:
        F, C, H = self.shape
        return F * C * H

    def cell_to_e(self, f, c, h) -> np.ndarray:
        """Eqs. (19)-(21): a cell's centre in frame "e", shape (..., 3)."""
        f, c, h = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (f, c, h)))
        return np.stack([f * self.relation, c * self.relation, h * self.dz], axis=-1)

    def e_to_0(self, p_e) -> np.ndarray:
        """Eq. (22) done right: ``p_0 = T0⁻¹ · p_e``, (..., 3) → (..., 3)."""
        Ti = self.T0_inverse
        return np.asarray(p_e, float) @ Ti[:3, :3].T + Ti[:3, 3]

    def zero_to_e(self, p_0) -> np.ndarray:
        """Eq. (14): ``p_e = T0 · p_0``, (..., 3) → (..., 3)."""
        T = self.T0
        return np.asarray(p_0, float) @ T[:3, :3].T + T[:3, 3]

    def to_point(self, f, c, h) -> np.ndarray:
        """Centre of cell (f, c, h) in frame 0 (eqs. 19-22), shape (..., 3).

        Raises
        ------
        ValueError
            If an index lies outside the matrix.
        """
        f, c, h = (_checks.index_array(v, k) for k, v in (("f", f), ("c", c), ("h", h)))
        self._check_indices(f, c, h)
        return self.e_to_0(self.cell_to_e(f, c, h))

    def to_cell(self, x, y, z, *, check: bool = True) -> np.ndarray:
        """The cell holding the frame-0 point (x, y, z) (eqs. 14, 11-13 rounded).

        Returns
        -------
        ndarray of int, shape (..., 3)
            ``(f, c, h)`` indices.

        Raises
        ------
        ValueError
            If a point lies outside the grid (no silent clipping) and ``check``.
        """
        p0 = np.stack(np.broadcast_arrays(*(_checks.float_array(v, k, finite=True)
                                            for k, v in (("x", x), ("y", y), ("z", z)))), axis=-1)
        pe = self.zero_to_e(p0)
        idx = nearest_index(pe / np.array([self.relation, self.relation, self.dz]))
        if check:
            inside = self.contains_index(idx[..., 0], idx[..., 1], idx[..., 2])
            if not np.all(inside):
                bad = p0[~inside].reshape(-1, 3)[0]
                raise ValueError(f"point ({bad[0]:.4f}, {bad[1]:.4f}, {bad[2]:.4f}) m lies outside the "
                                 f"workspace grid (x0 in [{-self.c1:.3f}, {self.x_max:.3f}], "
                                 f"y0 in [{self.y_min:.3f}, {self.c2:.3f}], z0 in [{-self.c3:.3f}, {self.z_max:.3f}])")
        return idx

    @property
    def x_max(self) -> float:
        return -self.c1 + (self.shape[1] - 1) * self.relation

    @property
    def y_min(self) -> float:
        return self.c2 - (self.shape[0] - 1) * self.relation

    @property
    def z_max(self) -> float:
        return -self.c3 + (self.shape[2] - 1) * self.dz

    def contains_index(self, f, c, h) -> np.ndarray:
        """True where (f, c, h) is a cell of the matrix."""
        F, C, H = self.shape
        f, c, h = (np.asarray(v) for v in (f, c, h))
        return (f >= 0) & (f < F) & (c >= 0) & (c < C) & (h >= 0) & (h < H)

    def _check_indices(self, f, c, h):
        inside = self.contains_index(f, c, h)
        if not np.all(inside):
            bad = np.stack(np.broadcast_arrays(f, c, h), axis=-1)[~inside].reshape(-1, 3)[0]
            raise ValueError(f"cell (f, c, h) = ({bad[0]}, {bad[1]}, {bad[2]}) is outside the matrix "
                             f"of shape {self.shape}")

    def axes_0(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Frame-0 coordinates of the cell centres along each axis.

        Returns
        -------
        (y_of_f, x_of_c, z_of_h)
            Row f is at ``y0 = c2 - f·relation``, column c at
            ``x0 = -c1 + c·relation``, height h at ``z0 = -c3 + h·dz``.
        """
        F, C, H = self.shape
        p_f = self.e_to_0(self.cell_to_e(np.arange(F), 0, 0))
        p_c = self.e_to_0(self.cell_to_e(0, np.arange(C), 0))
        p_h = self.e_to_0(self.cell_to_e(0, 0, np.arange(H)))
        return p_f[:, 1], p_c[:, 0], p_h[:, 2]

    def bounds_0(self) -> tuple[np.ndarray, np.ndarray]:
        """The matrix as one box in frame 0: ``(lo, hi)``, (3,) each, the outer faces of its outer cells."""
        y_f, x_c, z_h = self.axes_0()
        hs, hz = self.relation / 2, self.dz / 2
        lo = np.array([min(x_c[0], x_c[-1]) - hs, min(y_f[0], y_f[-1]) - hs, min(z_h[0], z_h[-1]) - hz])
        hi = np.array([max(x_c[0], x_c[-1]) + hs, max(y_f[0], y_f[-1]) + hs, max(z_h[0], z_h[-1]) + hz])
        return lo, hi

    # ------------------------------------------------------------ obstacles
    def box_cells(self, boxes) -> np.ndarray:
        """The block of cells each box overlaps (eq. 14, Fig. 11), as index ranges.

        A cell belongs to a box's block when the box and the cell's volume overlap
        with positive volume (a box that only touches a face does not count): in
        the limit of densely sampled obstacle points, the cells those points are
        rounded to (eqs. 11-13).

        Returns
        -------
        ndarray of int64, (B, 2, 3)
            ``[lo, hi]`` (inclusive) of ``(f, c, h)`` per box; both rows are -1
            for a box that overlaps no cell of the matrix.
        """
        boxes = as_boxes(boxes, "boxes")
        y_f, x_c, z_h = self.axes_0()
        hs, hz = self.relation / 2, self.dz / 2
        out = np.full((len(boxes), 2, 3), -1, dtype=np.int64)
        for i, box in enumerate(boxes):
            lo, hi = box.lo, box.hi
            fr = np.flatnonzero((y_f - hs < hi[1] - _EPS) & (y_f + hs > lo[1] + _EPS))
            cr = np.flatnonzero((x_c - hs < hi[0] - _EPS) & (x_c + hs > lo[0] + _EPS))
            hr = np.flatnonzero((z_h - hz < hi[2] - _EPS) & (z_h + hz > lo[2] + _EPS))
            if fr.size and cr.size and hr.size:
                out[i] = [[fr[0], cr[0], hr[0]], [fr[-1], cr[-1], hr[-1]]]
        return out

    def voxelize(self, boxes) -> np.ndarray:
        """Boolean (F, C, H) mask of the obstacle cells: the cells a box overlaps (:meth:`box_cells`)."""
        occ = np.zeros(self.shape, dtype=bool)
        for lo, hi in self.box_cells(boxes):
            if lo[0] >= 0:
                occ[lo[0]:hi[0] + 1, lo[1]:hi[1] + 1, lo[2]:hi[2] + 1] = True
        return occ

    def cell_boxes(self, boxes) -> BoxArrays:
        """Each box grown to the cells it overlaps: its block of obstacle cells as one box, frame 0.

        The paper's collision rule asks whether a link touches a cell that holds
        obstacle points; the union of those cells is, box by box, a box aligned
        with the grid, so the rule is a distance test against these boxes
        (:mod:`scara_lib.collision.cells`).  Boxes that overlap no cell are left out.

        Returns
        -------
        BoxArrays
            ``lo``, ``hi`` (B', 3) metres; names ``"<box name> (cells)"``.

        Examples
        --------
        >>> from scara_lib import load_robot, Box
        >>> grid = WorkspaceGrid.for_robot(load_robot("cobra600"), 0.02)
        >>> cb = grid.cell_boxes([Box((0.301, 0.1, 0.0), (0.359, 0.15, 0.2), "post")])
        >>> cb.lo[0, :2].round(3).tolist(), cb.hi[0, :2].round(3).tolist(), cb.names
        ([0.29, 0.09], [0.37, 0.15], ('post (cells)',))
        """
        boxes = as_boxes(boxes, "boxes")
        y_f, x_c, z_h = self.axes_0()
        hs, hz = self.relation / 2, self.dz / 2
        lo, hi, names = [], [], []
        for box, (a, b) in zip(boxes, self.box_cells(boxes)):
            if a[0] < 0:
                continue
            ys = (y_f[a[0]], y_f[b[0]])
            lo.append((x_c[a[1]] - hs, min(ys) - hs, z_h[a[2]] - hz))
            hi.append((x_c[b[1]] + hs, max(ys) + hs, z_h[b[2]] + hz))
            names.append(f"{box.name or 'box'} (cells)")
        return BoxArrays(np.array(lo, dtype=float).reshape(-1, 3), np.array(hi, dtype=float).reshape(-1, 3),
                         tuple(names))


# ---------------------------------------------------------------- the IK of every cell (eqs. 19-23)
@dataclass(frozen=True, eq=False)
class ColumnIK(_checks.ArrayEq):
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

    def reason_at(self, elbow, f: int, c: int, h: int) -> IKReason:
        """The IK reason code of one elbow at one cell."""
        k = Elbow.coerce(elbow).index
        r = IKReason(int(self.reason[k, f, c]))
        if r == IKReason.OK and not self.d_ok[h]:
            return IKReason.D_LIMIT
        return r


def column_ik(robot: Scara, grid: "WorkspaceGrid") -> ColumnIK:
    """IK (eq. 23) of every cell's centre (eqs. 19-22), per column and per layer:
    θ1 and θ2 depend on (x, y) only, d on z only.

    Returns
    -------
    ColumnIK
    """
    as_robot(robot)
    if not isinstance(grid, WorkspaceGrid):
        raise _checks.InputError(f"grid must be a WorkspaceGrid (e.g. WorkspaceGrid.for_robot(robot, 0.02)), "
                                 f"got {_checks.show(grid)}")
    F, C, H = grid.shape
    f, c = np.meshgrid(np.arange(F), np.arange(C), indexing="ij")
    p = grid.e_to_0(grid.cell_to_e(f, c, 0))
    z_mid = float(robot.z_of_d(0.5 * (robot.d_limits[0] + robot.d_limits[1])))
    q, valid, reason = robot.ik(p[..., 0], p[..., 1], z_mid)
    z_h = grid.e_to_0(grid.cell_to_e(0, 0, np.arange(H)))[:, 2]
    d_h = robot.d_of_z(z_h)                                               # eq. 23: d(z)
    return ColumnIK(theta1=q[..., 0], theta2=q[..., 1], reason=reason, d=d_h,
                    d_ok=robot.within(d_h, robot.d_limits))



# ---------------------------------------------------------------- a scene in the matrix (Figs. 11, 12)
@dataclass(frozen=True, eq=False)
class Workspace(_checks.ArrayEq):
    """A scene discretised for a robot (Fig. 11).

    Attributes
    ----------
    grid : WorkspaceGrid
    boxes : BoxArrays
        The scene's obstacle boxes (eq. 9: given in frame 0).
    obstacle_cells : ndarray of bool, (F, C, H)
        The cells a box overlaps (-1 in the paper's matrices).
    cell_boxes : BoxArrays
        The same cells, box by box grown into one box each
        (:meth:`WorkspaceGrid.cell_boxes`): what the paper's rule tests against.
    start_q : (θ1, θ2, d)
        Start configuration.
    start_cell, goal_cell : (3,) int arrays
        The cell holding the start's end-effector point and the cell holding the goal point.
    start_elbow : Elbow
        The arrival solution (elbow) of the start configuration.
    goal : (x, y, z)
        The goal point, frame 0.
    """

    grid: WorkspaceGrid
    boxes: BoxArrays
    obstacle_cells: np.ndarray
    cell_boxes: BoxArrays
    start_q: tuple[float, float, float]
    start_cell: np.ndarray
    start_elbow: Elbow
    goal_cell: np.ndarray
    goal: tuple[float, float, float]

    def __post_init__(self):
        for a in (self.obstacle_cells, self.start_cell, self.goal_cell, *self.boxes[:2], *self.cell_boxes[:2]):
            a.setflags(write=False)

    def __setstate__(self, state):          # unpickled arrays come back writable: freeze them again
        self.__dict__.update(state)
        self.__post_init__()

    def matrices(self, *, over: np.ndarray | None = None) -> np.ndarray:
        """The two matrices of Fig. 12 before the fill, (2, F, C, H) int32.

        -1 obstacle, -2 the start (in its solution's matrix only), -3 the goal
        (in both), 0 elsewhere.

        Parameters
        ----------
        over : ndarray of int32, (2, F, C, H), optional
            A fill's levels (-1 where not reached), writeable: the matrices
            *after* the fill are written over it and it is returned, each state's
            level where it is > 0 and the value before the fill elsewhere (no
            second array: 74 MB at 5 mm cells).

        Examples
        --------
        >>> from scara_lib import load_robot, load_scene
        >>> ws = discretize(load_robot("cobra600"), load_scene("fig08_environment"))
        >>> m = ws.matrices()
        >>> m.shape, sorted(np.unique(m).tolist())
        ((2, 69, 69, 34), [-3, -2, -1, 0])
        """
        if over is None:
            m = np.zeros((2,) + self.obstacle_cells.shape, dtype=np.int32)
            m[:, self.obstacle_cells] = -1
        else:
            m = over
            if m.shape != (2,) + self.obstacle_cells.shape or m.dtype != np.int32:
                raise _checks.InputError(f"over must be an int32 array of shape {(2,) + self.obstacle_cells.shape}, "
                                         f"got {m.dtype} {m.shape}")
            np.maximum(m, 0, out=m)                     # not reached (-1) and the start (0): 0, the levels kept
            for k in (0, 1):
                np.copyto(m[k], -1, where=self.obstacle_cells & (m[k] == 0))
        # a level > 0 is kept at the goal and at the start too (only a fill's array has one)
        for k in (0, 1):
            if m[(k,) + tuple(self.goal_cell)] <= 0:
                m[(k,) + tuple(self.goal_cell)] = -3
        m[(self.start_elbow.index,) + tuple(self.start_cell)] = -2
        return m


def discretize(robot: Scara, scene: Scene, *, goal=None, start=None,
               memory_limit: int | None = budget.DEFAULT_MEMORY_LIMIT) -> Workspace:
    """Put a scene into the matrix (Figs. 9-11): obstacles -1, start -2, goal -3.

    Parameters
    ----------
    robot : Scara
    scene : Scene
    goal : (x, y, z), optional
        Overrides ``scene.goal`` (frame 0, metres).
    start : (θ1, θ2, d), optional
        Overrides ``scene.start`` (radians, metres).
    memory_limit : int or None
        Bytes the obstacle mask may take (:func:`scara_lib.budget.check`); the
        planners check their own, larger need before they call this.

    Raises
    ------
    ValueError
        Start outside the joint limits, start or goal outside the grid, an
        obstacle overlapping the fixed base column, or a grid over the
        memory limit (raised before the grid is allocated).
    """
    as_robot(robot)
    as_scene(scene)
    goal = scene.goal if goal is None else _checks.vector(goal, "goal", 3, what="numbers (x, y, z) in metres")
    start = scene.start if start is None else _checks.vector(start, "start", 3,
                                                             what="numbers (θ1, θ2 in radians, d in metres)")
    if not robot.joints_within_limits(*start):
        raise ValueError(f"start configuration (θ1 = {math.degrees(start[0]):.2f}°, "
                         f"θ2 = {math.degrees(start[1]):.2f}°, d = {start[2]:.4f} m) is outside the joint limits")
    grid = WorkspaceGrid.for_robot(robot, scene.cell_size, c1=scene.c1, c2=scene.c2)
    budget.check(grid.n_cells, budget.MASK_BYTES_PER_CELL, limit=memory_limit,
                 what=f"the obstacle cells of a {' x '.join(map(str, grid.shape))} grid at cell_size = "
                      f"{grid.relation} m")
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
    return Workspace(grid=grid, boxes=as_box_arrays(scene.obstacles), obstacle_cells=grid.voxelize(scene.obstacles),
                     cell_boxes=grid.cell_boxes(scene.obstacles), start_q=start, start_cell=start_cell,
                     start_elbow=Elbow.of(start[1]), goal_cell=goal_cell, goal=goal)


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
    """Joint steps that move the end effector by at most about one cell: ``(s / (a + c), s / c, s)``.

    A step of θ1 moves the end effector along a circle of radius at most
    ``a + c``, a step of θ2 along one of radius ``c``, a step of d vertically;
    for the Cobra 600 at 2 cm cells that is 1.9°, 4.2° and 2 cm.

    Examples
    --------
    >>> import math
    >>> from scara_lib import load_robot
    >>> [round(math.degrees(v), 2) for v in default_resolution(load_robot("cobra600"), 0.02)[:2]]
    [1.91, 4.17]
    """
    as_robot(robot)
    s = _checks.real(cell_size, "cell_size", positive=True, unit="metres")
    reach = robot.reach()[1]
    return (s / reach, s / robot.c, s)
