"""Safe mode: the exact clearance of every state and the certified motion of every move.

The paper's rule (:mod:`scara_lib.collision.cells`) keeps the waypoints clear
of the boxes but never looks at the motion between them.  The safe planners
(``safe=True``) use these masks instead; a state or a move is allowed exactly
when :func:`~scara_lib.collision.verify_motion` certifies ``margin`` for it:

- a state (a cell's configuration, or a joint-grid node) when the exact
  clearance of its configuration, capsules against the boxes themselves, is
  at least ``margin + tolerance / 2``;
- a move (the six face moves, the elbow change in the crossover band) when
  every sample verify_motion takes of its executed motion (linear in joint
  space) is, decided by :func:`~scara_lib.collision.certify_motions`.

So a safe path's own ``verify_motion`` certifies at least ``margin``.  The
structure of the arm keeps this vectorised: links 1 and 2 depend only on
(θ1, θ2), so a move that keeps d is decided for them once and for the quill
layer by layer; the quill is a vertical capsule, whose distance to a box is
``sqrt(dxy² + dz²)`` (``dxy`` from its axis to the box's footprint, ``dz`` the
vertical gap of the two height ranges).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..data import BoxArrays, as_box_arrays
from ..grid import ColumnIK, JointGrid, WorkspaceGrid, move_index
from ..kinematics import IKReason, Scara, as_robot
from ..search.graph import edge_array, state_array
from .clearance import (arm_clearance, gap_z, min_clearance_over_boxes, moving_link_segments, quill_span,
                        rect_distance, vertical_clearance)
from .motion import check_tolerance, certify_motions, link_travel, samples_needed

__all__ = ["SafeMasks", "CellClearance", "safe_cell_masks", "safe_cell_arrays", "safe_node_masks", "node_clearance"]


@dataclass(frozen=True, eq=False)
class SafeMasks(_checks.ArrayEq):
    """The masks of a safe planner (all read-only).

    Attributes
    ----------
    free : ndarray of bool, (K, *shape)
        The states whose configuration keeps ``margin`` (K = 2 elbows on the
        workspace grid, 1 on a joint grid).
    edges : ndarray of bool, (K, 6, *shape)
        ``edges[k, i, *cell]``: the move by ``MOVES[i]`` out of that state keeps ``margin``.
    swing : ndarray of bool, shape, or None
        The elbow change at this cell keeps ``margin`` (the workspace grid's
        crossover band; False elsewhere); None on a joint grid.
    clearance : ndarray, (K, *shape)
        The clearance of each state's configuration (metres, exact up to
        ``margin + 0.03`` m and a lower bound above; ``-inf`` where the IK fails).
    margin, tolerance : float
    """

    free: np.ndarray
    edges: np.ndarray
    swing: np.ndarray | None
    clearance: np.ndarray
    margin: float
    tolerance: float

    def __post_init__(self):
        for a in (self.free, self.edges, self.swing, self.clearance):
            if a is not None:
                a.setflags(write=False)


def _planar_moves(robot, B: BoxArrays, qa, qb, z, low_arm, low_quill, need, thr, tolerance):
    """Motions that keep d: (θ1, θ2) from ``qa`` to ``qb`` (E, 2), the end effector at the
    heights ``z`` (T,); which keep every sample ``>= thr``, (E, T).

    Links 1 and 2 are decided once per motion (they do not depend on d), the quill
    then layer by layer, only where the arm passed."""
    E = len(qa)
    if E == 0:
        return np.zeros(need.shape, dtype=bool)
    zeros = np.zeros((E, 1))
    qa3, qb3 = np.hstack([qa, zeros]), np.hstack([qb, zeros])
    delta = link_travel(robot, qa3, qb3)
    n = samples_needed(robot, qa3, qb3, tolerance)
    q_lo, q_hi, r_q = quill_span(robot)
    dz = gap_z(z + q_lo, z + q_hi, B.lo, B.hi)                                        # (T, B)

    def along(e, s):
        return qa[e][:, None, :] + s[..., None] * (qb[e] - qa[e])[:, None, :]          # (len, m, 2)

    def arm_at(e, s):
        cfg = along(e, s)
        return arm_clearance(robot, B, cfg[..., 0], cfg[..., 1], thr)

    def quill_min(e, s):
        """min over the samples s of the quill's clearance, (len, T).  The layers differ
        only by dz, which the samples do not change, and sqrt(dxy² + dz²) rises with dxy:
        the minimum over the samples is taken on dxy first (the same numbers, bit for
        bit, since every rounding step is monotonic), sparing the (len, m, T, B) product."""
        cfg = along(e, s)
        ee = robot.fk(cfg[..., 0], cfg[..., 1], 0.0)
        dxy = rect_distance(ee[..., 0], ee[..., 1], B.lo, B.hi).min(axis=1)            # (len, B)
        return vertical_clearance(dxy[:, None, :], dz[None], r_q)                     # (len, T)

    arm_ok = certify_motions(arm_at, n, delta, low_arm, thr, need=need.any(axis=1))
    return certify_motions(quill_min, n, delta, low_quill, thr, need=need & arm_ok[:, None], reduced=True,
                           width=max(1, len(B.lo)), per_motion=len(z) * max(1, len(B.lo)))


#: elements of one block of the row-wise passes below (about 1 MB of float64: they stay in the cache)
_BLOCK = 1 << 17


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """``(start, stop)`` of each run of True in the 1-D ``mask``."""
    edges = np.flatnonzero(np.diff(np.concatenate([[False], np.asarray(mask, bool), [False]]).astype(np.int8)))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist()))


def _vertical_moves(robot, B: BoxArrays, x, y, z, quill, need, thr, tolerance):
    """Moves of d alone between the heights ``z[t]`` and ``z[t + 1]`` (T - 1) of the end
    effector above the points ``(x, y)`` (E,): only the quill moves, from its clearance
    ``quill[e, t]`` to ``quill[e, t + 1]`` (E, T).  (E, T - 1)."""
    E, T1 = need.shape
    if E == 0 or T1 == 0:
        return np.zeros(need.shape, dtype=bool)
    q_lo, q_hi, r_q = quill_span(robot)
    step = np.abs(np.diff(z))                                                         # (T - 1,): |Δd| = |Δz|
    # certify_motions' own first test, taken here on the whole (E, T - 1) array (in blocks of
    # rows that stay in the cache; the same arithmetic, so the same verdicts): most moves
    # are far from every box and pass it, and only the others need index arrays
    ok = np.empty(need.shape, dtype=bool)
    rows, open_ = max(1, _BLOCK // max(1, T1)), []
    for i in range(0, E, rows):
        qb = quill[i:i + rows]
        lb = np.minimum(qb[:, :-1], qb[:, 1:])                                        # the lower end
        nb = need[i:i + rows] & (lb >= thr)
        ob = ok[i:i + rows]
        np.greater_equal(lb - step / 2, thr, out=ob)
        ob &= nb
        open_.append(np.flatnonzero(nb & ~ob) + i * T1)
    ee, tt = np.divmod(np.concatenate(open_), T1)
    if not ee.size:
        return ok
    dxy = rect_distance(np.asarray(x, float), np.asarray(y, float), B.lo, B.hi)      # (E, B)
    # one "motion" per (column, layer pair): flattened, the trailing axis gone
    n = np.maximum(np.ceil(step[tt] / tolerance), 1).astype(np.int64)
    za, zb = z[tt], z[tt + 1]

    def quill_at(e, s):
        zs = za[e][:, None] + s * (zb[e] - za[e])[:, None]                            # (len, m)
        return vertical_clearance(dxy[ee[e]][:, None, :], gap_z(zs + q_lo, zs + q_hi, B.lo, B.hi), r_q)

    low = np.minimum(quill[ee, tt], quill[ee, tt + 1])
    ok[ee, tt] = certify_motions(quill_at, n, step[tt], low, thr, width=max(1, len(B.lo)))
    return ok


def _quill_inside(x, y, z0, z1, B: BoxArrays):
    """Signed distance ``sd`` of vertical segments ``(x, y, z0..z1)`` (n,) to the nearest box,
    for segments that meet a box (n,).

    Inside a box ``φ`` is the largest of the six face excesses; along a vertical axis the
    four of x and y are constant and the two of z form a V whose bottom is the box's
    mid-height, clipped to the segment: ``sd = max(φ_xy, φ_z(clip(mid, z0, z1)))``.  For a
    box the segment misses the same expression is its positive L∞ distance, which never
    wins the minimum against the box it meets (``sd <= 0``)."""
    lo, hi = B.lo[None], B.hi[None]                                                   # (1, B, 3)
    x, y, z0, z1 = (v[:, None] for v in (x, y, z0, z1))
    phi_xy = np.maximum(np.maximum(lo[..., 0] - x, x - hi[..., 0]), np.maximum(lo[..., 1] - y, y - hi[..., 1]))
    zc = np.clip((lo[..., 2] + hi[..., 2]) / 2, z0, z1)
    phi_z = np.maximum(lo[..., 2] - zc, zc - hi[..., 2])
    return np.maximum(phi_xy, phi_z).min(axis=1)


def safe_cell_masks(robot: Scara, grid: WorkspaceGrid, boxes, ik: ColumnIK, band: np.ndarray, *,
                    margin: float = 0.0, tolerance: float = 5e-4) -> SafeMasks:
    """The dual grid in safe mode: every cell, face move and elbow change that keeps ``margin``.

    Parameters
    ----------
    robot : Scara
    grid : WorkspaceGrid
    boxes : Scene, sequence of Box or BoxArrays
    ik : ColumnIK
        :func:`scara_lib.grid.column_ik` of the grid.
    band : ndarray of bool, (F, C)
        The crossover band's columns (both elbows valid there).
    margin, tolerance : float
        Metres, as for :func:`~scara_lib.collision.verify_motion`.

    Returns
    -------
    SafeMasks
        ``free`` (2, F, C, H), ``edges`` (2, 6, F, C, H), ``swing`` (F, C, H),
        ``clearance`` (2, F, C, H).
    """
    free, edges, swing, cl = safe_cell_arrays(robot, grid, boxes, ik, band, margin=margin, tolerance=tolerance)
    tolerance = check_tolerance(tolerance)
    return SafeMasks(free=free, edges=edges, swing=swing, clearance=cl, margin=float(margin),
                     tolerance=float(tolerance))


class CellClearance:
    """The clearance of the dual grid's states kept by link: ``min(arm[k, f, c], quill[f, c, h])``.

    Links 1-2 depend on the column only (``arm`` (2, F, C)), the quill on the cell;
    it is kept for the layers ``h0 <= h < h0 + quill.shape[-1]`` of the ``H`` (the
    stroke's: the quill is ``-inf`` at every other layer, where d is outside its
    limits).  The (2, F, C, H) array they make (147 MB at 5 mm cells) is formed only
    by :meth:`array`.  A state may be given its own value (``cl[k, f, c, h] = v``: the
    start's and the goal's configurations).

    Examples
    --------
    >>> cl = CellClearance(np.array([[[0.1]], [[0.3]]]), np.array([[[0.2, 0.05]]]), h0=1, H=3)
    >>> float(cl[1, 0, 0, 1]), float(cl[0, 0, 0, 2]), float(cl[1, 0, 0, 0])
    (0.2, 0.05, -inf)
    >>> cl[1, 0, 0, 1] = 0.25
    >>> cl.array()[:, 0, 0].tolist()
    [[-inf, 0.1, 0.05], [-inf, 0.25, 0.05]]
    """

    def __init__(self, arm: np.ndarray, quill: np.ndarray, *, h0: int = 0, H: int | None = None):
        self.arm, self.quill, self._own = arm, quill, {}
        self.h0, self.H = int(h0), int(quill.shape[-1] if H is None else H)

    def _quill_at(self, f, c, h):
        inside = self.h0 <= h < self.h0 + self.quill.shape[-1]
        return self.quill[f, c, h - self.h0] if inside else -np.inf

    def __getitem__(self, state) -> np.float64:
        k, f, c, h = (int(v) for v in state)
        if not 0 <= h < self.H:
            raise IndexError(f"layer {h} is outside the {self.H} layers")
        if (k, f, c, h) in self._own:
            return self._own[(k, f, c, h)]
        return np.minimum(self.arm[k, f, c], self._quill_at(f, c, h))

    def __setitem__(self, state, value) -> None:
        self._own[tuple(int(v) for v in state)] = np.float64(value)

    def array(self) -> np.ndarray:
        """The (2, F, C, H) array of every state's clearance (a new, writeable array)."""
        quill = np.full(self.arm.shape[1:] + (self.H,), -np.inf)
        quill[..., self.h0:self.h0 + self.quill.shape[-1]] = self.quill
        out = np.minimum(self.arm[..., None], quill[None])
        for state, value in self._own.items():
            out[state] = value
        return out


def safe_cell_arrays(robot: Scara, grid: WorkspaceGrid, boxes, ik: ColumnIK, band: np.ndarray, *,
                     margin: float = 0.0, tolerance: float = 5e-4, by_link: bool = False) -> tuple:
    """:func:`safe_cell_masks` as four writeable arrays ``(free, edges, swing, clearance)``
    (the same parameters, the same shapes), which
    :func:`~scara_lib.planners.dual_grid.dual_grid` owns and edits without copying them
    (hundreds of MB at 5 mm cells).  With ``by_link``, ``clearance`` is a
    :class:`CellClearance` instead (the (2, F, C, H) array not formed)."""
    as_robot(robot)
    tolerance = check_tolerance(tolerance)
    B = as_box_arrays(boxes)
    thr = margin + tolerance / 2
    F, C, H = grid.shape
    y_f, x_c, z_h = grid.axes_0()
    q_lo, q_hi, r_q = quill_span(robot)
    col_ok = ik.reason == IKReason.OK                                                  # (2, F, C)
    t1, t2 = np.where(col_ok, ik.theta1, 0.0), np.where(col_ok, ik.theta2, 0.0)
    # only the layers of the stroke can hold a free state (elsewhere d is outside its limits:
    # the quill's clearance is -inf there), so the quill and every move are computed on the
    # slab of layers h0 <= h < h1 that holds them (a third of the grid's at 5 mm cells); the
    # rest of free, edges and swing stays False
    stroke = np.flatnonzero(ik.d_ok)
    h0, h1 = (int(stroke[0]), int(stroke[-1]) + 1) if stroke.size else (0, H)
    z_s = z_h[h0:h1]
    Hs = h1 - h0
    # -- cells: the clearance of each configuration (exact below thr + 3 cm)
    arm = np.where(col_ok, arm_clearance(robot, B, t1, t2, thr), -np.inf)           # (2, F, C)
    X, Y = np.meshgrid(x_c, y_f)                                                       # (F, C)
    dxy = rect_distance(X, Y, B.lo, B.hi)                                             # (F, C, B)
    quill = vertical_clearance(dxy[:, :, None, :], gap_z(z_s + q_lo, z_s + q_hi, B.lo, B.hi)[None, None], r_q)
    # the axis meets a box: its exact (negative) value.  Only where the axis is over a box's
    # footprint (dxy = 0) can it be; the columns first, so the layers of the others are not scanned
    f_col, c_col = np.nonzero((dxy == 0).any(axis=-1))
    i_col, h_in = np.nonzero(quill[f_col, c_col] <= -r_q)
    f_in, c_in = f_col[i_col], c_col[i_col]
    if f_in.size:
        quill[f_in, c_in, h_in] = _quill_inside(X[f_in, c_in], Y[f_in, c_in], z_s[h_in] + q_lo, z_s[h_in] + q_hi,
                                                B) - r_q
    for a, b in _runs(~ik.d_ok[h0:h1]):                                                # (F, C, Hs)
        quill[:, :, a:b] = -np.inf                      # slices: a boolean index is 5x slower here
    slab = (slice(h0, h1),)
    # min(arm, quill) >= thr, without the (2, F, C, H) float array; laid out for the fill
    free = state_array(2, (F, C, H))
    np.logical_and((arm >= thr)[..., None], (quill >= thr)[None], out=free[..., h0:h1])   # (2, F, C, Hs)
    edges = edge_array(2, 6, (F, C, H))               # laid out for the fill: no copy there
    # -- horizontal moves: along f (axis 0) and c (axis 1), elbow by elbow.  certify_motions'
    # first test (both ends at least delta / 2 above the threshold: no sample between them is
    # below it) decides almost every move (at 5 mm cells, all but 2 %); it is taken here, layer
    # by layer, in blocks of rows that stay in the cache, and written straight into ``edges``.
    # Only the column pairs it leaves open go to _planar_moves, with just the layers left open:
    # its verdict on a layer does not depend on the other layers it is given.  (The blocks and
    # the batches of pairs are sized by H, not Hs: the same pairs go together as on the whole grid.)
    pairs = max(1, (1 << 18) // max(1, H))
    for axis in (0, 1):
        a = (slice(None), slice(0, F - 1), slice(None)) if axis == 0 else (slice(None), slice(None), slice(0, C - 1))
        b = (slice(None), slice(1, F), slice(None)) if axis == 0 else (slice(None), slice(None), slice(1, C))
        Fp, Cp = (F - 1, C) if axis == 0 else (F, C - 1)
        # the same arithmetic as _planar_moves' and certify_motions', so the same verdicts
        half = link_travel(robot, np.stack([t1[a], t2[a], np.zeros(t1[a].shape)], axis=-1),
                           np.stack([t1[b], t2[b], np.zeros(t1[b].shape)], axis=-1)) / 2     # (2, F', C')
        arm_fast = np.minimum(arm[a], arm[b]) - half >= thr                             # (2, F', C')
        out = edges[(slice(None), move_index(axis, +1)) + a[1:] + slab]                 # (2, F', C', Hs), a view
        slow = []                                                                       # (k, f, c, layers left)
        step = max(1, _BLOCK // max(1, Cp * H))
        for f0 in range(0, Fp, step):
            f1 = min(f0 + step, Fp)
            if axis == 0:
                ia, ib = (slice(f0, f1), slice(None)), (slice(f0 + 1, f1 + 1), slice(None))
            else:
                ia, ib = (slice(f0, f1), slice(0, C - 1)), (slice(f0, f1), slice(1, C))
            q_pair = np.minimum(quill[ia], quill[ib])                                   # (rows, C', Hs)
            for k in (0, 1):
                need = free[k][ia + slab] & free[k][ib + slab]
                o = out[k, f0:f1]
                np.greater_equal(q_pair - half[k, f0:f1, :, None], thr, out=o)
                o &= need
                o &= arm_fast[k, f0:f1, :, None]
                left = need & ~o
                ff, cc = np.nonzero(left.any(axis=-1))
                if ff.size:
                    slow.append((np.full(ff.size, k), ff + f0, cc, left[ff, cc]))
        if slow:
            KK, FF, CC, LEFT = (np.concatenate(v) for v in zip(*slow))
            for s in range(0, KK.size, pairs):
                kk, ff, cc = KK[s:s + pairs], FF[s:s + pairs], CC[s:s + pairs]
                fb, cb = (ff + 1, cc) if axis == 0 else (ff, cc + 1)
                qa = np.stack([t1[kk, ff, cc], t2[kk, ff, cc]], axis=-1)
                qb = np.stack([t1[kk, fb, cb], t2[kk, fb, cb]], axis=-1)
                out[kk, ff, cc] |= _planar_moves(robot, B, qa, qb, z_s, np.minimum(arm[kk, ff, cc], arm[kk, fb, cb]),
                                                 np.minimum(quill[ff, cc], quill[fb, cb]), LEFT[s:s + pairs], thr,
                                                 tolerance)
        # one motion serves both directions of the move
        edges[(slice(None), move_index(axis, -1)) + b[1:] + slab] = out
    # -- vertical moves: only the quill slides (links 1-2 keep their clearance, the cells'),
    # so a move's verdict does not depend on the elbow: decided once for both matrices
    need = [free[k, :, :, h0:h1 - 1] & free[k, :, :, h0 + 1:h1] for k in (0, 1)]
    ok = _vertical_moves(robot, B, X.reshape(-1), Y.reshape(-1), z_s, quill.reshape(F * C, Hs),
                         (need[0] | need[1]).reshape(F * C, max(0, Hs - 1)), thr, tolerance).reshape(F, C, -1)
    for k in (0, 1):
        np.logical_and(ok, need[k], out=edges[k, move_index(2, +1), :, :, h0:h1 - 1])
        edges[k, move_index(2, -1), :, :, h0 + 1:h1] = edges[k, move_index(2, +1), :, :, h0:h1 - 1]
    del need, ok
    # -- elbow changes: the swing through θ2 = 0 at the columns of the band
    swing = np.zeros((F, C, H), dtype=bool)
    ff, cc = np.nonzero(band & col_ok.all(axis=0))
    if ff.size:
        qa = np.stack([t1[0, ff, cc], t2[0, ff, cc]], axis=-1)
        qb = np.stack([t1[1, ff, cc], t2[1, ff, cc]], axis=-1)
        swing[ff, cc, h0:h1] = _planar_moves(robot, B, qa, qb, z_s, np.minimum(arm[0, ff, cc], arm[1, ff, cc]),
                                             quill[ff, cc], free[0, ff, cc, h0:h1] & free[1, ff, cc, h0:h1], thr,
                                             tolerance)
    cl = CellClearance(arm, quill, h0=h0, H=H)
    return free, edges, swing, (cl if by_link else cl.array())


# ---------------------------------------------------------------- the joint grid
def _node_parts(robot: Scara, jgrid: JointGrid, B: BoxArrays):
    """Clearance of links 1-2 per (θ1, θ2) (n1, n2) and of the quill per node (n1, n2, n3)."""
    t1, t2, d = jgrid.axes
    n1, n2, n3 = jgrid.shape
    T1, T2 = np.meshgrid(t1, t2, indexing="ij")
    l1 = moving_link_segments(robot, t1, 0.0, 0.0)["link1"]
    c1 = min_clearance_over_boxes(l1[0], l1[1], l1[2], B)[0]                          # (n1,)
    l2 = moving_link_segments(robot, T1, T2, 0.0)["link2"]
    arm = np.minimum(c1[:, None], min_clearance_over_boxes(l2[0], l2[1], l2[2], B)[0])
    q_lo, q_hi, r_q = quill_span(robot)
    z = robot.z_of_d(d)
    dz = gap_z(z + q_lo, z + q_hi, B.lo, B.hi)                                        # (n3, B)
    ee = robot.fk(T1, T2, 0.0)
    dxy = rect_distance(ee[..., 0], ee[..., 1], B.lo, B.hi)                           # (n1, n2, B)
    quill = np.empty((n1, n2, n3))
    rows = max(1, (1 << 20) // max(1, n2 * n3 * max(1, len(B.lo))))
    for i in range(0, n1, rows):
        quill[i:i + rows] = vertical_clearance(dxy[i:i + rows, :, None, :], dz[None, None], r_q)
    inside = np.argwhere(quill <= -r_q)              # the axis meets a box: its exact (negative) value
    if inside.size:
        q3 = moving_link_segments(robot, t1[inside[:, 0]], t2[inside[:, 1]], d[inside[:, 2]])["link3"]
        quill[tuple(inside.T)] = min_clearance_over_boxes(q3[0], q3[1], q3[2], B)[0]
    return arm, quill


def node_clearance(robot: Scara, jgrid: JointGrid, boxes) -> np.ndarray:
    """Exact clearance (metres) of every node's configuration, (n1, n2, n3).

    The values of :func:`~scara_lib.collision.configuration_clearance` (equal up
    to rounding), computed where each link varies: link 1 per θ1, link 2 per
    (θ1, θ2), the quill per node.  ``+inf`` without obstacles.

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
    as_robot(robot)
    arm, quill = _node_parts(robot, jgrid, as_box_arrays(boxes))
    return np.minimum(arm[..., None], quill)


def safe_node_masks(robot: Scara, jgrid: JointGrid, boxes, *, margin: float = 0.0,
                    tolerance: float = 5e-4) -> SafeMasks:
    """The joint grid in safe mode: every node and move whose motion keeps ``margin``.

    Returns
    -------
    SafeMasks
        ``free`` (1, n1, n2, n3), ``edges`` (1, 6, n1, n2, n3) (both directions of a
        move are the same motion), ``swing`` None, ``clearance`` (1, n1, n2, n3).

    Examples
    --------
    >>> import math
    >>> from scara_lib import load_robot, load_scene, verify_motion
    >>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    >>> jg = JointGrid.for_robot(robot, (math.radians(15), math.radians(15), 0.1))
    >>> m = safe_node_masks(robot, jg, scene)
    >>> qa, qb = jg.configuration((3, 4, 1)), jg.configuration((3, 5, 1))     # MOVES[2]: θ2 + 1
    >>> bool(m.edges[0, 2, 3, 4, 1]) == (verify_motion(robot, scene, [qa, qb]).clearance >= 0)
    True
    """
    as_robot(robot)
    tolerance = check_tolerance(tolerance)
    B = as_box_arrays(boxes)
    thr = margin + tolerance / 2
    t1, t2, d = jgrid.axes
    n1, n2, n3 = jgrid.shape
    arm, quill = _node_parts(robot, jgrid, B)
    cl = np.minimum(arm[..., None], quill)
    free = cl >= thr
    edges = np.zeros((6, n1, n2, n3), dtype=bool)
    z = robot.z_of_d(d)
    # moves of θ1 and θ2: planar motions, the quill layer by layer over d
    for axis in (0, 1):
        if jgrid.shape[axis] < 2:
            continue
        a = (slice(0, n1 - 1), slice(None)) if axis == 0 else (slice(None), slice(0, n2 - 1))
        b = (slice(1, n1), slice(None)) if axis == 0 else (slice(None), slice(1, n2))
        need = free[a] & free[b]                                                       # (n1', n2', n3)
        ii, jj = np.nonzero(need.any(axis=-1))
        ib, jb = (ii + 1, jj) if axis == 0 else (ii, jj + 1)
        qa, qb = np.stack([t1[ii], t2[jj]], axis=-1), np.stack([t1[ib], t2[jb]], axis=-1)
        ok = np.zeros(need.shape, dtype=bool)
        ok[ii, jj] = _planar_moves(robot, B, qa, qb, z, np.minimum(arm[ii, jj], arm[ib, jb]),
                                   np.minimum(quill[ii, jj], quill[ib, jb]), need[ii, jj], thr, tolerance)
        edges[(move_index(axis, +1),) + a] = ok
        edges[(move_index(axis, -1),) + b] = ok
    # moves of d: the quill slides above a fixed end-effector point
    if n3 > 1:
        T1, T2 = np.meshgrid(t1, t2, indexing="ij")
        ee = robot.fk(T1, T2, 0.0).reshape(-1, 3)
        need = (free[..., :-1] & free[..., 1:]).reshape(n1 * n2, n3 - 1)
        ok = _vertical_moves(robot, B, ee[:, 0], ee[:, 1], z, quill.reshape(n1 * n2, n3), need, thr,
                             tolerance).reshape(n1, n2, n3 - 1)
        edges[move_index(2, +1), :, :, :-1] = ok
        edges[move_index(2, -1), :, :, 1:] = ok
    return SafeMasks(free=free[None], edges=edges[None], swing=None, clearance=cl[None], margin=float(margin),
                     tolerance=float(tolerance))
