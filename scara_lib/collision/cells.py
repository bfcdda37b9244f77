"""Collisions of the robot: the one module that decides what touches what.

The cell model of the paper (Steps 3 and 5)
-------------------------------------------
The end effector is put on the centre of a cell with one elbow (eq. 23), the
links are placed with those joints (eqs. 15-17) and each link *occupies* the
cells whose **centres** lie inside its capsule: within ``radius`` (plus
``EPS2`` in squared metres) of its axis segment (eqs. 11-13).  A cell is free
for an elbow when its IK is valid, it is not an obstacle cell and no moving
link occupies an obstacle cell or a cell outside the matrix.  The fixed base
is not tested here (an obstacle overlapping it is a scene error, see
:func:`scara_lib.grid.discretize`).

- :func:`capsule_cells`: the rule for one capsule;
- :func:`collision_masks`: the rule for every cell and both elbows at once,
  vectorised (links 1 and 2 are horizontal, so their cells depend only on the
  column (f, c) and the elbow; the quill is vertical above the end effector,
  so its test is a run of layers in the columns around (f, c));
- :func:`link_occupancy`: the rule for one cell, as a report the widgets and
  :func:`scara_lib.plotting.draw_occupied_cells` draw.

The literal per-cell version of the same rule, written independently from
the paper's text, is :func:`scara_lib.reference_planner.cell_is_free`.

Examples
--------
>>> from scara_lib import load_robot, load_scene, discretize
>>> from scara_lib.collision import link_occupancy
>>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
>>> ws = discretize(robot, scene)
>>> occ = link_occupancy(robot, ws.grid, ws.obstacles, tuple(ws.goal_cell), 1)
>>> occ.free, sorted(occ.cells)
(True, ['link1', 'link2', 'link3'])
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import _checks
from ..grid import WorkspaceGrid
from ..kinematics import Elbow, IKReason, Scara, as_robot

__all__ = ["EPS2", "ColumnIK", "column_ik", "capsule_cells", "collision_masks", "Occupancy", "link_occupancy"]

#: squared-distance slack (m²) so that a cell centre exactly on a capsule's
#: surface counts as inside
EPS2 = 1e-12


def capsule_cells(grid: WorkspaceGrid, p0, p1, radius: float) -> np.ndarray:
    """The cells whose centres lie inside a capsule given in frame 0 (eqs. 14, 11-13).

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
        ``(f, c, h)`` of every such cell, in lexicographic order; cells
        outside the matrix are included (they count as collisions).

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> grid = WorkspaceGrid.for_robot(load_robot("cobra600"), 0.02)
    >>> p = grid.to_point(30, 30, 10)
    >>> round(grid.dz, 6)                            # the layers are a little further apart
    0.021
    >>> capsule_cells(grid, p, p, 0.02).shape       # the centre and its 4 horizontal neighbours
    (5, 3)
    """
    pe0, pe1 = grid.zero_to_e(p0), grid.zero_to_e(p1)
    size = np.array([grid.relation, grid.relation, grid.dz])
    lo = np.floor((np.minimum(pe0, pe1) - radius) / size).astype(np.int64) - 1
    hi = np.ceil((np.maximum(pe0, pe1) + radius) / size).astype(np.int64) + 1
    idx = np.stack(np.meshgrid(*(np.arange(l, h + 1) for l, h in zip(lo, hi)), indexing="ij"), -1).reshape(-1, 3)
    centre = idx * size
    axis = pe1 - pe0
    L2 = float(axis @ axis)
    t = np.zeros(len(idx)) if L2 == 0 else np.clip((centre - pe0) @ axis / L2, 0.0, 1.0)
    gap = centre - pe0 - t[:, None] * axis
    return idx[np.einsum("ij,ij->i", gap, gap) <= radius * radius + EPS2]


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

    def reason_at(self, elbow, f: int, c: int, h: int) -> IKReason:
        """The IK reason code of one elbow at one cell."""
        k = Elbow.coerce(elbow).index
        r = IKReason(int(self.reason[k, f, c]))
        if r == IKReason.OK and not self.d_ok[h]:
            return IKReason.D_LIMIT
        return r


def column_ik(robot: Scara, grid: WorkspaceGrid) -> ColumnIK:
    """IK (eq. 23) for every column and layer, exploiting that θ1, θ2 depend on
    (x, y) only and d on z only."""
    as_robot(robot)
    _as_grid(grid)
    F, C, H = grid.shape
    f, c = np.meshgrid(np.arange(F), np.arange(C), indexing="ij")
    p = grid.e_to_0(grid.cell_to_e(f, c, 0))
    z_mid = float(robot.z_of_d(0.5 * (robot.d_limits[0] + robot.d_limits[1])))
    q, valid, reason = robot.ik(p[..., 0], p[..., 1], z_mid)
    z_h = grid.e_to_0(grid.cell_to_e(0, 0, np.arange(H)))[:, 2]
    d_h = robot.d_of_z(z_h)                                               # eq. 23: d(z)
    return ColumnIK(theta1=q[..., 0], theta2=q[..., 1], reason=reason, d=d_h,
                    d_ok=robot.within(d_h, robot.d_limits))


def _as_grid(grid) -> WorkspaceGrid:
    if not isinstance(grid, WorkspaceGrid):
        raise _checks.InputError(f"grid must be a WorkspaceGrid (e.g. WorkspaceGrid.for_robot(robot, 0.02)), "
                                 f"got {_checks.show(grid)}")
    return grid


def _seg_dist2(px, py, ax, ay, bx, by):
    """Squared distance from points (px, py) to segments a-b, broadcasting."""
    ux, uy = bx - ax, by - ay
    L2 = ux * ux + uy * uy
    t = ((px - ax) * ux + (py - ay) * uy) / np.where(L2 > 0, L2, 1.0)
    t = np.clip(t, 0.0, 1.0)
    dx, dy = px - ax - t * ux, py - ay - t * uy
    return dx * dx + dy * dy


#: point-segment pairs the collision test evaluates at once, by default and at least
DEFAULT_CHUNK, MIN_CHUNK = 1_000_000, 65_536
#: bytes live per pair in those loops (float64 temporaries of ``_seg_dist2``; measured
#: ~38 B with tracemalloc): the planner counts ``chunk · PAIR_BYTES`` in its memory limit
PAIR_BYTES = 48


def collision_masks(robot: Scara, grid: WorkspaceGrid, obstacles: np.ndarray, *,
                    ik: ColumnIK | None = None, chunk: int = DEFAULT_CHUNK) -> np.ndarray:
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
        ``free[elbow.index]`` is where the end effector can be with that
        elbow: the IK is valid there (eq. 23) and no link overlaps an obstacle
        cell or leaves the matrix.
    """
    as_robot(robot)
    _as_grid(grid)
    _checks.mask(obstacles, "obstacles", grid.shape)
    chunk = _checks.integer(chunk, "chunk", positive=True)
    F, C, H = grid.shape
    ik = column_ik(robot, grid) if ik is None else ik
    col_ok = ik.reason == IKReason.OK                                   # (2, F, C)
    free = col_ok[..., None] & ik.d_ok[None, None, None, :] & ~obstacles[None]
    occupied = obstacles
    # -- links 1 and 2: horizontal capsules, depend on (f, c) and the solution only
    free &= ~_arm_collisions(robot, grid, occupied, ik, col_ok, chunk)[..., None]
    # -- the quill: vertical capsule above the end effector, the same for both solutions
    cap = robot.links.get("link3")
    if cap is not None:
        # frame 3 has z pointing down: frame-0 heights z_ee - p.z
        lo = -max(cap.p0[2], cap.p1[2])
        hi = -min(cap.p0[2], cap.p1[2])
        free &= ~_quill_collisions(occupied, grid, lo, hi, cap.radius)[None]
    return free


def _arm_collisions(robot: Scara, grid: WorkspaceGrid, occupied: np.ndarray, ik: ColumnIK,
                    col_ok: np.ndarray, chunk: int) -> np.ndarray:
    """(2, F, C) True where link 1 or link 2 of that solution has an obstacle cell's
    centre inside its capsule.

    A link is horizontal, so an obstacle column (f', c') matters only through its
    largest horizontal slack ``r² - Δz²`` over its obstacle layers; the test is then
    a point-segment distance in the plane, ``d² <= slack + EPS2``.  Only the
    configurations whose segment's bounding box, grown by the largest slack's root
    and two cells, holds an obstacle column can pass it (a summed-area table counts
    them); the exact test runs on those alone, in chunks of ``chunk`` pairs.
    """
    F, C, H = grid.shape
    y_f, x_c, z_h = grid.axes_0()
    arm_hit = np.zeros((2, F, C), dtype=bool)
    kk, ff, cc = np.nonzero(col_ok)                 # the configurations to test
    if kk.size == 0:
        return arm_hit
    t1, t2 = ik.theta1[kk, ff, cc], ik.theta2[kk, ff, cc]
    s = grid.relation
    # index-space maps of frame-0 x and y (columns c follow x, rows f follow y)
    sx = (x_c[-1] - x_c[0]) / (C - 1) if C > 1 else s
    sy = (y_f[-1] - y_f[0]) / (F - 1) if F > 1 else s
    for cap in robot.links.values():
        if cap.frame not in (1, 2):
            continue
        r = cap.radius
        # the link's height, from the first column's configuration as the grid-wide test does
        T0 = robot.frame(cap.frame, np.where(col_ok[0, 0, 0], ik.theta1[0, 0, 0], 0.0),
                         np.where(col_ok[0, 0, 0], ik.theta2[0, 0, 0], 0.0), 0.0)
        z_link = float((T0[..., :3, :3] @ np.asarray(cap.p0, float) + T0[..., :3, 3])[2])
        # per obstacle column, the largest horizontal slack r² - Δz² over its obstacle layers
        dz2 = (z_h - z_link) ** 2
        layers = np.flatnonzero(dz2 <= r * r + EPS2)
        if layers.size == 0:
            continue
        slack = np.where(occupied[:, :, layers], r * r - dz2[layers][None, None, :], -np.inf).max(axis=2)
        obst = np.isfinite(slack)
        of, oc = np.nonzero(obst)
        if of.size == 0:
            continue
        ox, oy, os2 = x_c[oc], y_f[of], slack[of, oc] + EPS2
        todo = np.flatnonzero(~arm_hit[kk, ff, cc])
        if todo.size == 0:
            continue
        T = robot.frame(cap.frame, t1[todo], t2[todo], 0.0)
        p0 = T[..., :3, :3] @ np.asarray(cap.p0, float) + T[..., :3, 3]
        p1 = T[..., :3, :3] @ np.asarray(cap.p1, float) + T[..., :3, 3]
        ax, ay, bx, by = p0[:, 0], p0[:, 1], p1[:, 0], p1[:, 1]
        # cheap necessary condition: an obstacle column in the grown bounding box
        grow = math.sqrt(float(os2.max())) / s + 2.0
        ca, cb = (ax - x_c[0]) / sx, (bx - x_c[0]) / sx
        fa, fb = (ay - y_f[0]) / sy, (by - y_f[0]) / sy
        c_lo = np.clip(np.floor(np.minimum(ca, cb) - grow), 0, C).astype(np.intp)
        c_hi = np.clip(np.ceil(np.maximum(ca, cb) + grow) + 1, 0, C).astype(np.intp)
        f_lo = np.clip(np.floor(np.minimum(fa, fb) - grow), 0, F).astype(np.intp)
        f_hi = np.clip(np.ceil(np.maximum(fa, fb) + grow) + 1, 0, F).astype(np.intp)
        sat = np.zeros((F + 1, C + 1), dtype=np.int64)
        sat[1:, 1:] = obst.cumsum(axis=0).cumsum(axis=1)
        count = sat[f_hi, c_hi] - sat[f_lo, c_hi] - sat[f_hi, c_lo] + sat[f_lo, c_lo]
        near = np.flatnonzero(count > 0)
        if near.size == 0:
            continue
        ax, ay, bx, by = ax[near], ay[near], bx[near], by[near]
        hit = np.zeros(near.size, dtype=bool)
        step = max(1, chunk // max(1, of.size))
        for i in range(0, near.size, step):
            sl = slice(i, i + step)
            d2 = _seg_dist2(ox[None, :], oy[None, :], ax[sl, None], ay[sl, None], bx[sl, None], by[sl, None])
            hit[sl] = np.any(d2 <= os2[None, :], axis=1)
        sel = todo[near[hit]]
        arm_hit[kk[sel], ff[sel], cc[sel]] = True
    return arm_hit


def _quill_collisions(occupied: np.ndarray, grid: WorkspaceGrid, lo: float, hi: float, r: float) -> np.ndarray:
    """(F, C, H) True where a vertical capsule from z_ee + lo to z_ee + hi
    (radius r) above the cell's centre meets an obstacle cell or leaves the matrix.

    The capsule over cell (f, c, h) holds the centres of the cells (f + u, c + v,
    h + k) with ``kmin(u, v) <= k <= kmax(u, v)`` (a window of layers that narrows
    as the horizontal offset grows).  Out of the matrix counts as obstacle, so:

    * a layer h is hit in every column when a window leaves the layers 0..H-1;
    * a column is hit on every layer when an offset leaves the matrix sideways;
    * an obstacle run of layers a..b in column (f', c') hits the column
      (f' - u, c' - v) on the layers ``a - kmax .. b - kmin`` (one interval per
      run and offset, merged with a difference array along h).
    """
    F, C, H = grid.shape
    s, dz = grid.relation, grid.dz
    m = int(math.floor(r / s + 1e-9))
    offsets = []
    for u in range(-m, m + 1):
        for v in range(-m, m + 1):
            h2 = (u * u + v * v) * s * s
            if h2 > r * r + EPS2:
                continue
            w = math.sqrt(r * r + EPS2 - h2)
            kmin = math.ceil((lo - w) / dz - 1e-9)
            kmax = math.floor((hi + w) / dz + 1e-9)
            if kmin <= kmax:                    # an empty window of layers never hits
                offsets.append((u, v, kmin, kmax))
    hit = np.zeros((F, C, H), dtype=bool)
    if not offsets:
        return hit
    off = np.array(offsets, dtype=np.int64)                       # (n, 4): u, v, kmin, kmax
    hh = np.arange(H)
    hit[:, :, (hh < -off[:, 2].min()) | (hh > H - 1 - off[:, 3].max())] = True
    side = np.zeros((F, C), dtype=bool)
    for u, v in off[:, :2].tolist():
        side[:max(0, -u), :] = True
        side[F - max(0, u):, :] = True
        side[:, :max(0, -v)] = True
        side[:, C - max(0, v):] = True
    hit[side] = True
    # obstacle runs of layers, column by column (only the columns holding one)
    flat = occupied.reshape(F * C, H)
    cols = np.flatnonzero(flat.any(axis=1))
    if cols.size == 0:
        return hit
    edge = np.diff(flat[cols].astype(np.int8), axis=1, prepend=0, append=0)
    ri, a = np.nonzero(edge == 1)                                 # run starts (row-major order)
    _, b = np.nonzero(edge == -1)                                 # one past each run's end
    fr, cr = np.divmod(cols[ri], C)
    u, v, kmin, kmax = (x[:, None] for x in off.T)
    ft, ct = fr[None, :] - u, cr[None, :] - v                     # (n_offsets, n_runs)
    h_lo = np.maximum(a[None, :] - kmax, 0)
    h_hi = np.minimum(b[None, :] - 1 - kmin, H - 1)
    ok = (ft >= 0) & (ft < F) & (ct >= 0) & (ct < C) & (h_lo <= h_hi)
    target = (ft * C + ct)[ok]
    tgt, ti = np.unique(target, return_inverse=True)
    diff = np.zeros((tgt.size, H + 1), dtype=np.int32)
    np.add.at(diff, (ti, h_lo[ok]), 1)
    np.add.at(diff, (ti, h_hi[ok] + 1), -1)
    hit.reshape(F * C, H)[tgt] |= np.cumsum(diff[:, :H], axis=1) > 0
    return hit


# ---------------------------------------------------------------- one cell, as a report
@dataclass(frozen=True)
class Occupancy:
    """The links' cells for one cell and one solution.

    Attributes
    ----------
    cell : (f, c, h)
    elbow : Elbow
    point : (3,) ndarray
        The cell's centre in frame 0 (eqs. 19-22).
    q : (θ1, θ2, d) or None
        The joints of that solution (None when the IK fails).
    reason : IKReason
        Why the IK of that solution fails (``IKReason.OK`` when it does not).
    cells : dict name -> ndarray (n, 3) int
        Cells occupied by each moving link (may lie outside the matrix).
    hits : dict name -> ndarray (n,) bool
        Which of those cells are obstacle cells or outside the matrix.
    ee_in_obstacle : bool
        The cell itself is an obstacle cell (-1).
    free : bool
        The planner's verdict: IK valid, the cell not an obstacle and no link
        on an obstacle cell or outside the matrix.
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
        """Names of the links with at least one cell on an obstacle or outside the matrix."""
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
    """The cells each moving link occupies with the end effector on ``cell``.

    Parameters
    ----------
    robot : Scara
    grid : WorkspaceGrid
    obstacles : ndarray of bool, (F, C, H)
    cell : (f, c, h), 0-based
    elbow : Elbow (or 1 / 2)

    Returns
    -------
    Occupancy
        ``cells`` is empty when the IK of that solution fails.

    Raises
    ------
    ValueError
        If ``cell`` lies outside the matrix or ``elbow`` is not an elbow.
    """
    as_robot(robot)
    _as_grid(grid)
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
    F, C, H = grid.shape
    cells, hits = {}, {}
    for name, (p0, p1, radius) in robot.link_segments(*qk).items():
        if name == "base":
            continue                                       # the base never moves
        arr = capsule_cells(grid, p0, p1, radius)
        inside = grid.contains_index(arr[:, 0], arr[:, 1], arr[:, 2])
        hit = ~inside
        hit[inside] = obstacles[arr[inside, 0], arr[inside, 1], arr[inside, 2]]
        cells[name], hits[name] = arr, hit
    free = not ee_obst and not any(np.any(v) for v in hits.values())
    return Occupancy(cell=(f, c, h), elbow=elbow, point=point, q=qk, reason=IKReason.OK, cells=cells, hits=hits,
                     ee_in_obstacle=ee_obst, free=free)
