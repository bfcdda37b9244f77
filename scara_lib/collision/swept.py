"""Safe-mode masks: exact clearance of every cell and of every move's swept motion.

The paper's cell model (:mod:`scara_lib.collision.cells`) lets a link sink up
to about half a cell into a box unseen and never looks at the motion between
two cells.  The safe planner (``plan(..., safe=True)``) uses these masks
instead:

- a cell is free for an elbow when the IK of its centre is valid and the
  *exact* clearance (:mod:`scara_lib.collision.clearance`: capsules against
  the boxes themselves, not voxels) of that configuration is ``>= margin``;
- a move (the six face moves, and the elbow change at a cell of the crossover
  band) is allowed when the certified clearance of its executed motion
  (linear interpolation in joint space, :mod:`scara_lib.collision.motion`) is
  ``>= margin``.

The structure of the arm keeps this vectorised and cheap:

- links 1 and 2 depend only on the column (f, c) and the elbow, so their
  clearance along a horizontal move or an elbow change is a 2-D problem;
- the quill is a vertical capsule under the end effector: its distance to a
  box is ``sqrt(dxy² + dz²)`` with ``dxy`` the horizontal distance of its
  axis to the box's footprint and ``dz`` the vertical gap, so the minimum over
  the samples of a horizontal motion is taken over ``dxy`` once per box and
  then combined with every layer's ``dz``;
- a vertical move slides the quill along its own axis: its swept volume is one
  longer vertical capsule, whose clearance is exact without sampling.

A horizontal move is first bounded cheaply: every point moves at most
``δ = |Δθ1| R1 + |Δθ2| R2`` (:func:`~scara_lib.collision.motion.max_point_speed`),
so the clearance along it is at least ``min(end clearances) - δ / 2``.  Only
the moves this bound cannot clear (those near an obstacle) are sampled at
``n`` equal steps, with the bound ``min(samples) - δ / (2n)``; ``n`` grows
(4, 16, 64, ...) only while the bound is undecided, up to steps of
``tolerance`` displacement.  Every mask is a certified lower bound: a move
marked allowed has at least ``margin`` clearance along all of its motion.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..grid import WorkspaceGrid
from ..kinematics import as_robot, Scara
from .cells import ColumnIK
from .clearance import BoxArrays, as_box_arrays, min_clearance_over_boxes, moving_link_segments
from .motion import max_point_speed, samples_needed

__all__ = ["SafeMasks", "safe_masks", "quill_span"]

#: sampled configurations per block when refining moves (bounds memory)
_BLOCK = 1 << 16


@dataclass(frozen=True)
class SafeMasks:
    """The masks of the safe planner (all read-only).

    Attributes
    ----------
    free : ndarray of bool, (2, F, C, H)
        Exact clearance of the cell's configuration ``>= margin``, per elbow.
    edges : ndarray of bool, (2, 6, F, C, H)
        ``edges[k, i, f, c, h]``: the move from (f, c, h) by ``MOVES[i]`` with
        elbow ``k`` keeps ``>= margin`` along its executed motion.
    swing : ndarray of bool, (F, C, H)
        The elbow change at this cell (a swing through θ2 = 0) keeps
        ``>= margin``; only computed inside ``band`` (False elsewhere).
    cell_clearance : ndarray, (2, F, C, H)
        Clearance of each cell's configuration (metres; ``-inf`` where the IK
        fails): exact up to ``margin + 0.1`` m, a lower bound above that.
    refined : int
        Moves whose cheap bound did not suffice and that were sampled.
    """

    free: np.ndarray
    edges: np.ndarray
    swing: np.ndarray
    cell_clearance: np.ndarray
    refined: int


def quill_span(robot: Scara) -> tuple[float, float, float]:
    """The quill (link 3) as a vertical capsule: ``(lo, hi, radius)``.

    Its axis runs from ``z_ee + lo`` to ``z_ee + hi`` straight above the end
    effector (frame 3's z axis points down, eq. 7).

    Raises
    ------
    ValueError
        If the robot's ``link3`` capsule is not on frame 3's z axis (the safe
        planner's decomposition needs a vertical quill).
    """
    cap = robot.links["link3"]
    if cap.frame != 3 or any(abs(v) > 1e-12 for v in (*cap.p0[:2], *cap.p1[:2])):
        raise ValueError("safe mode needs the quill (link3) on frame 3's z axis: p0 and p1 of the form (0, 0, z)")
    zs = (-cap.p0[2], -cap.p1[2])
    return min(zs), max(zs), cap.radius


def _rect_distance(x, y, lo, hi):
    """Horizontal distance of points (x, y) (...) to the boxes' footprints, (..., B)."""
    dx = np.maximum(np.maximum(lo[:, 0] - x[..., None], x[..., None] - hi[:, 0]), 0.0)
    dy = np.maximum(np.maximum(lo[:, 1] - y[..., None], y[..., None] - hi[:, 1]), 0.0)
    return np.hypot(dx, dy)


def _gap_z(z0, z1, lo, hi):
    """Vertical gap of intervals [z0, z1] (...) to the boxes' height ranges, (..., B)."""
    return np.maximum(np.maximum(lo[:, 2] - z1[..., None], z0[..., None] - hi[:, 2]), 0.0)


def _quill_clearance(dxy, dz, radius):
    """min over boxes of sqrt(dxy² + dz²) - radius, broadcasting (..., B) -> (...)."""
    if dxy.shape[-1] == 0:
        return np.full(np.broadcast_shapes(dxy.shape, dz.shape)[:-1], np.inf)
    return np.sqrt(dxy * dxy + dz * dz).min(axis=-1) - radius


#: (configuration, box) pairs whose cheap distance bound exceeds the margin
#: by this much keep the bound instead of the exact distance (metres)
_FAR = 0.03


def _arm_clearance(robot, boxes, theta1, theta2, margin=0.0):
    """A lower bound of the clearance of links 1 and 2 (exact where it is
    below ``margin + _FAR``), shape of theta1; they do not depend on d.

    The exact segment-box distance is the expensive part, so it is computed
    only for the (configuration, box) pairs a cheap bound cannot decide: the
    distance of a segment to a box is at least the vertical gap (links 1 and
    2 stay at fixed heights: T1, T2 rotate about z), and at least the
    horizontal distance of its midpoint to the box's footprint less half its
    length.  Pairs with ``bound - radius >= margin + _FAR`` count as that
    bound."""
    segs = moving_link_segments(robot, theta1, theta2, 0.0)
    out = np.full(np.shape(theta1), np.inf)
    for name in ("link1", "link2"):
        p0, p1, r = segs[name]
        p0, p1 = p0.reshape(-1, 3), p1.reshape(-1, 3)
        mid, half = (p0 + p1) / 2, np.linalg.norm((p1 - p0)[:, :2], axis=1) / 2
        z0, z1 = np.minimum(p0[:, 2], p1[:, 2]), np.maximum(p0[:, 2], p1[:, 2])
        bound = np.maximum(_gap_z(z0, z1, boxes.lo, boxes.hi),
                           _rect_distance(mid[:, 0], mid[:, 1], boxes.lo, boxes.hi) - half[:, None]) - r   # (n, B)
        for k in range(len(boxes.lo)):
            idx = np.flatnonzero(bound[:, k] < margin + _FAR)
            if idx.size:
                one = BoxArrays(boxes.lo[k:k + 1], boxes.hi[k:k + 1], boxes.names[k:k + 1])
                bound[idx, k] = min_clearance_over_boxes(p0[idx], p1[idx], r, one)[0]    # exact there
        best = bound.min(axis=1) if bound.shape[1] else np.full(len(p0), np.inf)
        out = np.minimum(out, best.reshape(np.shape(theta1)))
    return out


def _sampled(robot, boxes, qa, qb, n, z_lo, z_hi, r_q, arm_needed, margin):
    """Motions qa -> qb (M, 2) (θ1, θ2; d fixed) sampled at s = j/n, j = 0..n:
    the smallest clearance of links 1-2 (M,; +inf where not ``arm_needed``)
    and of the quill per layer (M, H) over the samples, and the slack
    δ/(2n) (M,) that certifies them."""
    M = len(qa)
    R1, R2 = max_point_speed(robot)
    slack = (np.abs(qb[:, 0] - qa[:, 0]) * R1 + np.abs(qb[:, 1] - qa[:, 1]) * R2) / (2 * n)
    arm = np.full(M, np.inf)
    dxy_min = np.full((M, len(boxes.lo)), np.inf)
    # every sample of every motion, flattened, then reduced per motion
    counts = n + 1
    owner_all = np.repeat(np.arange(M), counts)
    j_all = np.arange(owner_all.size) - np.repeat(np.cumsum(counts) - counts, counts)
    for b0 in range(0, owner_all.size, _BLOCK):
        owner, j = owner_all[b0:b0 + _BLOCK], j_all[b0:b0 + _BLOCK]
        q = qa[owner] + (j / n[owner])[:, None] * (qb[owner] - qa[owner])
        # links 1-2 are the expensive part: only where their cheap bound did not decide
        sel = arm_needed[owner]
        if sel.any():
            np.minimum.at(arm, owner[sel], _arm_clearance(robot, boxes, q[sel, 0], q[sel, 1], margin))
        ee = robot.fk(q[:, 0], q[:, 1], 0.0)
        np.minimum.at(dxy_min, owner, _rect_distance(ee[:, 0], ee[:, 1], boxes.lo, boxes.hi))
    dz = _gap_z(z_lo, z_hi, boxes.lo, boxes.hi)                      # (H, B)
    quill = _quill_clearance(dxy_min[:, None, :], dz[None], r_q)      # (M, H)
    return arm, quill, slack


def _certify(robot, boxes, qa, qb, need, margin, tolerance, z_lo, z_hi, r_q, arm_ok=None):
    """Which layers of motions qa -> qb (M, 2) keep ``margin`` all along, (M, H) bool.

    Adaptive: a motion is sampled coarsely first; it is accepted as soon as
    ``min(samples) - δ/(2n) >= margin``, refused as soon as a sample is below
    the margin, and sampled four times finer otherwise, up to the ``n`` at
    which samples are ``tolerance`` apart (then an undecided motion is refused:
    it is within ``tolerance`` of the margin).  ``need`` (M, H): the layers
    that matter (both ends free); ``arm_ok`` (M,): links 1-2 already known to
    keep the margin (then only the quill is sampled).
    """
    M, H = need.shape
    ok = np.zeros((M, H), dtype=bool)
    arm_needed = np.ones(M, dtype=bool) if arm_ok is None else ~arm_ok
    n_max = samples_needed(robot, np.c_[qa, np.zeros(M)], np.c_[qb, np.zeros(M)], tolerance)
    n = np.minimum(n_max, 4)
    todo = np.flatnonzero(need.any(axis=1))
    while todo.size:
        arm, quill, slack = _sampled(robot, boxes, qa[todo], qb[todo], n[todo], z_lo, z_hi, r_q, arm_needed[todo],
                                     margin)
        lb = np.minimum(arm[:, None], quill) - slack[:, None]
        sample_min = np.minimum(arm[:, None], quill)
        nd = need[todo]
        accepted = nd & (lb >= margin)
        refused = nd & (sample_min < margin)
        ok[todo] |= accepted              # layers accepted in an earlier pass stay accepted
        undecided = nd & ~accepted & ~refused
        again = undecided.any(axis=1) & (n[todo] < n_max[todo])
        need = need.copy()
        need[todo] = undecided
        todo = todo[again]
        n[todo] = np.minimum(n[todo] * 4, n_max[todo])
    return ok


def safe_masks(robot: Scara, grid: WorkspaceGrid, boxes, ik: ColumnIK, band: np.ndarray, *,
               margin: float = 0.0, tolerance: float = 5e-4) -> SafeMasks:
    """Cells, moves and elbow changes that keep ``margin`` on the real geometry.

    Parameters
    ----------
    robot : Scara
    grid : WorkspaceGrid
    boxes : Scene, sequence of Box or BoxArrays
    ik : ColumnIK
        :func:`scara_lib.collision.column_ik` of the grid.
    band : ndarray of bool, (F, C)
        Columns in the crossover band (both elbows valid there).
    margin : float
        Clearance every cell and every motion must keep, metres (>= 0).
    tolerance : float
        Largest displacement of a link point between two samples of a refined
        motion, metres.

    Returns
    -------
    SafeMasks
    """
    from ..planner import MOVES                      # the face moves, in the fill's order

    as_robot(robot)
    B = as_box_arrays(boxes)
    F, C, H = grid.shape
    y_f, x_c, z_h = grid.axes_0()
    q_lo, q_hi, r_q = quill_span(robot)
    z_lo, z_hi = z_h + q_lo, z_h + q_hi                             # the quill's axis per layer
    col_ok = ik.reason == 0                                          # (2, F, C)
    t1 = np.where(col_ok, ik.theta1, 0.0)
    t2 = np.where(col_ok, ik.theta2, 0.0)
    R1, R2 = max_point_speed(robot)

    # -- cells: clearance of each configuration (exact below margin + _FAR)
    arm = np.where(col_ok, _arm_clearance(robot, B, t1, t2, margin), -np.inf)    # (2, F, C)
    Y, X = np.meshgrid(y_f, x_c, indexing="ij")
    dxy = _rect_distance(X, Y, B.lo, B.hi)                                       # (F, C, B)
    dz = _gap_z(z_lo, z_hi, B.lo, B.hi)                                          # (H, B)
    quill = _quill_clearance(dxy[:, :, None, :], dz[None, None], r_q)            # (F, C, H)
    quill = np.where(ik.d_ok[None, None, :], quill, -np.inf)
    cell_cl = np.minimum(arm[..., None], quill[None])                            # (2, F, C, H)
    free = cell_cl >= margin

    edges = np.zeros((2, 6, F, C, H), dtype=bool)
    refined = 0
    # -- horizontal moves: along f (axis 0) and c (axis 1), elbow by elbow
    for axis in (0, 1):
        sl_a = (slice(None), slice(0, F - 1), slice(None)) if axis == 0 else (slice(None), slice(None), slice(0, C - 1))
        sl_b = (slice(None), slice(1, F), slice(None)) if axis == 0 else (slice(None), slice(None), slice(1, C))
        ok_cols = col_ok[sl_a] & col_ok[sl_b]
        d1 = np.abs(t1[sl_b] - t1[sl_a])
        d2 = np.abs(t2[sl_b] - t2[sl_a])
        delta = d1 * R1 + d2 * R2                                                 # (2, F', C')
        arm_lb = np.minimum(arm[sl_a], arm[sl_b]) - delta / 2
        qa, qb = quill[sl_a[1:]], quill[sl_b[1:]]                                 # (F', C', H)
        quill_lb = np.minimum(qa, qb)[None] - delta[..., None] / 2                # (2, F', C', H)
        both = free[sl_a] & free[sl_b]                                            # (2, F', C', H)
        ok = both & (arm_lb[..., None] >= margin) & (quill_lb >= margin)
        # the cheap bound failed but both ends keep the margin: sample the motion
        todo = ok_cols & np.any(both & ~ok, axis=-1)
        kk, ff, cc = np.nonzero(todo)
        if kk.size:
            refined += int(kk.size)
            fb, cb = (ff + 1, cc) if axis == 0 else (ff, cc + 1)
            A = np.stack([t1[kk, ff, cc], t2[kk, ff, cc]], axis=-1)
            Bq = np.stack([t1[kk, fb, cb], t2[kk, fb, cb]], axis=-1)
            need = both[kk, ff, cc] & ~ok[kk, ff, cc]
            ok[kk, ff, cc] |= _certify(robot, B, A, Bq, need, margin, tolerance, z_lo, z_hi, r_q,
                                       arm_ok=arm_lb[kk, ff, cc] >= margin)
        # the same motion serves both directions of the edge
        i_plus = int(np.flatnonzero((MOVES == np.eye(3, dtype=int)[axis]).all(axis=1))[0])
        i_minus = int(np.flatnonzero((MOVES == -np.eye(3, dtype=int)[axis]).all(axis=1))[0])
        edges[(slice(None), i_plus) + sl_a[1:]] = ok
        edges[(slice(None), i_minus) + sl_b[1:]] = ok

    # -- vertical moves: the quill slides along its axis, swept exactly
    sweep = _quill_clearance(dxy[:, :, None, :], _gap_z(z_lo[:-1], z_hi[1:], B.lo, B.hi)[None, None], r_q)
    ok_v = free[..., :-1] & free[..., 1:] & (sweep[None] >= margin)
    i_up = int(np.flatnonzero((MOVES == [0, 0, 1]).all(axis=1))[0])
    i_down = int(np.flatnonzero((MOVES == [0, 0, -1]).all(axis=1))[0])
    edges[:, i_up, :, :, :-1] = ok_v
    edges[:, i_down, :, :, 1:] = ok_v

    # -- elbow changes: the swing through θ2 = 0 at the columns of the band
    swing = np.zeros((F, C, H), dtype=bool)
    ff, cc = np.nonzero(band & col_ok.all(axis=0))
    if ff.size:
        A = np.stack([t1[0, ff, cc], t2[0, ff, cc]], axis=-1)
        Bq = np.stack([t1[1, ff, cc], t2[1, ff, cc]], axis=-1)
        swing[ff, cc] = _certify(robot, B, A, Bq, free[0, ff, cc] & free[1, ff, cc], margin, tolerance,
                                 z_lo, z_hi, r_q)
    for a in (free, edges, swing, cell_cl):
        a.setflags(write=False)
    return SafeMasks(free=free, edges=edges, swing=swing, cell_clearance=cell_cl, refined=refined)
