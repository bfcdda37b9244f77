"""Exact clearance between the robot's link capsules and the obstacle boxes.

The cell model (:mod:`scara_lib.collision.cells`) decides collisions on cell
centres, so a path it accepts can still touch a box between the centres.
This module measures the real thing, in metres, without any grid.

Signed distance of a segment to a box
-------------------------------------
For a point ``x`` and a closed axis-aligned box ``B = [lo, hi]`` let
``φ(x)`` be the *signed distance*: the Euclidean distance to ``B`` when ``x``
is outside, ``-(distance to the nearest face)`` when it is inside (``0`` on the
surface).  ``φ`` is convex and 1-Lipschitz.  For a segment ``S``

    ``sd(S, B) = min over x in S of φ(x)``,

so ``sd`` is the ordinary segment-box distance when they are apart and
``-(depth of the deepest point of S inside B)`` when ``S`` enters ``B``.

Clearance
---------
A link is a capsule (the points within ``r`` of a segment ``S``).  Its
clearance to a box is ``sd(S, B) - r``; the clearance of a configuration is the
minimum over the moving links ``link1``, ``link2``, ``link3`` (the fixed
``base`` is never part of it) and the boxes.  For boxes with a non-empty
interior:

- ``clearance > 0``: the capsule and the box are apart by that much;
- ``clearance == 0``: they touch (no common interior);
- ``clearance < 0``: they overlap with positive volume.  When the axis stays
  outside the box ``-clearance = r - distance`` is how deep the capsule
  reaches into the box; when the axis enters the box it is ``r + depth`` of
  the deepest axis point.  Either way ``-clearance`` is a lower bound of the
  translation needed to pull the capsule out of the box, and the clearance
  is 1-Lipschitz in the displacement of the capsule's points (which is what
  :mod:`scara_lib.collision.motion` relies on).

How the minimum along the segment is found exactly
--------------------------------------------------
Along ``p(t) = p0 + t (p1 - p0)``, ``t`` in [0, 1], the squared distance to the
box ``f(t) = Σ_i (p_i(t) - clip(p_i(t), lo_i, hi_i))²`` is convex, continuously
differentiable and piecewise quadratic, with breakpoints where a coordinate
crosses ``lo_i`` or ``hi_i``.  Its derivative is therefore continuous,
non-decreasing and *linear between breakpoints*: evaluating it at ``t = 0, 1``
and the (up to six) breakpoints brackets its zero between two neighbouring
candidates, where one linear interpolation finds it exactly (up to
rounding).  Inside the box ``φ(p(t))`` is the maximum of six linear functions
of ``t``, whose minimum on [0, 1] lies at an end or where two of them cross.
No iteration, no sorting; everything broadcasts.

Examples
--------
>>> from scara_lib import load_robot, Box
>>> robot = load_robot("cobra600")
>>> post = Box((0.40, 0.10, 0.0), (0.50, 0.20, 0.50), "post")
>>> cc = configuration_clearance(robot, [post], 0.0, 0.0, 0.0)   # stretched along +x
>>> round(float(cc.clearance), 6), MOVING_LINKS[int(cc.link)]     # link 2: gap 0.10 - radius 0.05
(0.05, 'link2')
"""
from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np
import sympy as sp

from .. import _checks
from .. import symbolic as S
from ..data import BoxArrays, as_box_arrays
from ..kinematics import Scara, as_robot

__all__ = ["MOVING_LINKS", "BoxArrays", "ConfigurationClearance", "as_box_arrays", "point_box_distance",
           "segment_box_distance", "signed_segment_box_distance", "min_clearance_over_boxes",
           "configuration_clearance", "moving_link_segments", "quill_span", "rect_distance", "gap_z", "vertical_clearance",
           "arm_clearance", "CSpaceSlice", "cspace_slice"]

#: the links whose clearance counts, in the order of the ``link`` indices
#: returned here (the fixed ``base`` never moves: an obstacle touching it is a
#: scene error, see :func:`scara_lib.grid.discretize`)
MOVING_LINKS = ("link1", "link2", "link3")

#: configurations per block in the vectorised loops: bounds the temporaries
#: (about 30 float64 arrays of 8 x 3 values per element) to a few tens of MB,
#: and keeps them cache-friendly
_BLOCK = 1 << 14


# ---------------------------------------------------------------- distances
def point_box_distance(p, lo, hi) -> np.ndarray:
    """Euclidean distance from points to axis-aligned boxes (0 inside).

    Parameters
    ----------
    p, lo, hi : array_like, shape (..., 3)
        Points and box corners, broadcast together.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> float(point_box_distance([4.0, 5.0, 0.5], [0, 0, 0], [1, 1, 1]))
    5.0
    """
    p = np.asarray(p, dtype=float)
    e = p - np.clip(p, lo, hi)
    return np.sqrt(np.sum(e * e, axis=-1))


def _check(p0, p1, lo, hi):
    arrs = [np.asarray(v, dtype=float) for v in (p0, p1, lo, hi)]
    for name, a in zip(("p0", "p1", "lo", "hi"), arrs):
        if a.ndim == 0 or a.shape[-1] != 3:
            raise ValueError(f"{name} must have shape (..., 3), got {a.shape}")
    return arrs


def _segment_box_dist2(p0, p1, lo, hi) -> np.ndarray:
    """Squared exact segment-box distance.

    ``p0``, ``p1``: (n, 3); ``lo``, ``hi``: (3,) (one box, the planner's case:
    scalars broadcast for free) or (n, 3).  Works column by column (x, y, z)
    on (n, k) arrays, which numpy runs much faster than (n, k, 3) ones.
    """
    n = p0.shape[0]
    u = p1 - p0
    col = (lambda v, i: v[i]) if lo.ndim == 1 else (lambda v, i: v[:, i, None])
    # Axes along which no segment moves (u_i == 0 everywhere: z of the
    # horizontal links, x and y of the vertical quill) have no breakpoints and
    # a constant excess: they are added once, 2 or 4 candidates instead of 8.
    moving, static = [], np.zeros(n)
    for i in range(3):
        if np.any(u[:, i] != 0):
            moving.append(i)
        else:
            ei = p0[:, i] - np.clip(p0[:, i], lo[..., i], hi[..., i])
            static += ei * ei
    if not moving:                        # points, or every segment degenerate
        return static
    # candidate parameters: both ends and where a coordinate crosses lo or hi
    T = np.empty((n, 2 + 2 * len(moving)))
    T[:, 0], T[:, 1] = 0.0, 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        for m, i in enumerate(moving):
            T[:, 2 + 2 * m] = (lo[..., i] - p0[:, i]) / u[:, i]
            T[:, 3 + 2 * m] = (hi[..., i] - p0[:, i]) / u[:, i]
    # fmax/fmin map the NaN of 0/0 (a degenerate segment on a face) to 0
    T = np.fmin(np.fmax(T, 0.0), 1.0)
    g = np.zeros_like(T)                  # f'(t) / 2 at the candidates
    f = np.zeros_like(T)                  # f(t) of the moving axes
    for i in moving:
        P = p0[:, i, None] + T * u[:, i, None]
        E = P - np.clip(P, col(lo, i), col(hi, i))
        g += E * u[:, i, None]
        f += E * E
    # f' is continuous, non-decreasing and linear between candidates: its zero
    # lies between the last candidate with g <= 0 and the first with g >= 0
    ta = np.max(np.where(g <= 0, T, -1.0), axis=1)
    tb = np.min(np.where(g >= 0, T, 2.0), axis=1)
    has_a, has_b = ta >= 0, tb <= 1
    ta, tb = np.where(has_a, ta, 0.0), np.where(has_b, tb, 1.0)

    def excess(t):
        """Excess (list over moving axes, (n,)) and f'/2 at parameters t (n,)."""
        es, gt = [], np.zeros(n)
        for i in moving:
            q = p0[:, i] + t * u[:, i]
            e = q - np.clip(q, lo[..., i], hi[..., i])
            es.append(e)
            gt += e * u[:, i]
        return es, gt

    _, ga = excess(ta)
    _, gb = excess(tb)
    denom = gb - ga
    with np.errstate(divide="ignore", invalid="ignore"):
        t_lin = ta - (tb - ta) * ga / denom
    # tb <= ta (or a flat f') means f' == 0 on [tb, ta]: tb is a minimiser
    t_star = np.where((tb > ta) & (denom > 0), np.clip(t_lin, ta, tb), tb)
    t_star = np.where(has_b, np.where(has_a, t_star, 0.0), 1.0)    # f' > 0 / f' < 0 on all of [0, 1]
    es, _ = excess(t_star)
    f_star = sum(e * e for e in es)
    # every candidate is a point of the segment, so taking their min too only
    # guards against rounding in t_star
    return np.minimum(f_star, f.min(axis=1)) + static


def _inside_depth(p0, p1, lo, hi) -> np.ndarray:
    """min over t in [0, 1] of max_i max(lo_i - p_i(t), p_i(t) - hi_i); (n, 3) arrays.

    This is ``φ`` along the segment where it is <= 0 (inside the box), so it is
    ``sd(S, B)`` for a segment that meets the box.
    """
    u = p1 - p0
    # the six linear functions alpha + beta t
    alpha = np.concatenate([lo - p0, p0 - hi], axis=1)               # (n, 6)
    beta = np.concatenate([-u, u], axis=1)
    cols = [np.zeros(len(u)), np.ones(len(u))]
    with np.errstate(divide="ignore", invalid="ignore"):
        for j in range(6):
            for k in range(j + 1, 6):
                db = beta[:, j] - beta[:, k]
                ok = db != 0
                cols.append(np.where(ok, (alpha[:, k] - alpha[:, j]) / np.where(ok, db, 1.0), 0.0))
    T = np.clip(np.stack(cols, axis=1), 0.0, 1.0)                   # (n, 17)
    vals = np.max(alpha[:, None, :] + T[:, :, None] * beta[:, None, :], axis=2)
    return vals.min(axis=1)


def _blocked(fn, p0, p1, lo, hi):
    """Apply a kernel block by block (bounded temporaries) after broadcasting."""
    if lo.shape == hi.shape == (3,):          # one box for all: keep it (3,)
        p0, p1 = np.broadcast_arrays(p0, p1)
    else:
        p0, p1, lo, hi = np.broadcast_arrays(p0, p1, lo, hi)
    shape = p0.shape[:-1]
    a, b = p0.reshape(-1, 3), p1.reshape(-1, 3)
    if lo.ndim > 1:
        lo, hi = lo.reshape(-1, 3), hi.reshape(-1, 3)
    out = np.empty(a.shape[0])
    for s in range(0, a.shape[0], _BLOCK):
        blk = slice(s, s + _BLOCK)
        out[blk] = fn(a[blk], b[blk], lo if lo.ndim == 1 else lo[blk], hi if hi.ndim == 1 else hi[blk])
    return out.reshape(shape)


def segment_box_distance(p0, p1, lo, hi) -> np.ndarray:
    """Exact Euclidean distance between segments and axis-aligned boxes.

    Parameters
    ----------
    p0, p1 : array_like, shape (..., 3)
        Segment end points (``p0 == p1``: the point's distance).
    lo, hi : array_like, shape (..., 3)
        Box corners, ``lo <= hi``.  Everything broadcasts: segments (n, 1, 3)
        against boxes (B, 3) give (n, B).

    Returns
    -------
    ndarray, shape (...)
        The distance, 0 where the segment meets the closed box.

    Examples
    --------
    >>> import numpy as np
    >>> lo, hi = np.zeros(3), np.ones(3)
    >>> float(segment_box_distance([2.0, -1.0, 0.5], [2.0, 3.0, 0.5], lo, hi))  # parallel to the face x = 1
    1.0
    >>> segment_box_distance([[-1, 0.5, 0.5], [3, 3, 3]], [[2, 0.5, 0.5], [4, 4, 4]], lo, hi).round(6)
    array([0.      , 3.464102])
    """
    return np.sqrt(_blocked(_segment_box_dist2, *_check(p0, p1, lo, hi)))


def _signed(p0, p1, lo, hi):
    d = np.sqrt(_segment_box_dist2(p0, p1, lo, hi))
    hit = d == 0
    if np.any(hit):
        if lo.ndim == 1:
            d[hit] = _inside_depth(p0[hit], p1[hit], lo, hi)
        else:
            d[hit] = _inside_depth(p0[hit], p1[hit], lo[hit], hi[hit])
    return d


def signed_segment_box_distance(p0, p1, lo, hi) -> np.ndarray:
    """Signed distance ``sd(S, B)``: the distance when apart, minus the depth of
    the segment's deepest point when it enters the box (module docstring).

    Parameters
    ----------
    p0, p1, lo, hi : array_like, shape (..., 3)
        As for :func:`segment_box_distance`, broadcast together.

    Returns
    -------
    ndarray, shape (...)
        ``> 0`` apart, ``0`` touching, ``< 0`` the segment enters the box's interior.

    Examples
    --------
    >>> import numpy as np
    >>> lo, hi = np.zeros(3), np.ones(3)
    >>> float(signed_segment_box_distance([-1, 0.5, 0.5], [2, 0.5, 0.5], lo, hi))  # through the centre
    -0.5
    >>> float(signed_segment_box_distance([0.1, 0.2, 0.3], [0.1, 0.2, 0.3], lo, hi))  # a point inside
    -0.1
    """
    return _blocked(_signed, *_check(p0, p1, lo, hi))


# ---------------------------------------------------------------- links
def min_clearance_over_boxes(p0, p1, radius: float, boxes) -> tuple[np.ndarray, np.ndarray]:
    """Clearance of one link's capsules to the nearest of many boxes.

    The planner's helper: ``p0``, ``p1`` are the link's axis ends for many
    configurations (:func:`moving_link_segments`).

    Parameters
    ----------
    p0, p1 : array_like, shape (..., 3)
        Axis end points in frame 0, metres.
    radius : float
        The capsule's radius, metres.
    boxes : Scene, sequence of Box, (lo, hi) arrays or BoxArrays
        See :func:`as_box_arrays`.

    Returns
    -------
    clearance : ndarray, shape (...)
        ``min over boxes of sd(S, B) - radius`` (metres); ``+inf`` without boxes.
    box : ndarray of int, shape (...)
        Index of the nearest box (-1 without boxes).

    Examples
    --------
    >>> from scara_lib import Box
    >>> c, k = min_clearance_over_boxes([[0, 0, 0]], [[1, 0, 0]], 0.1,
    ...                                 [Box((3, -1, -1), (4, 1, 1)), Box((0, 0.5, -1), (1, 1, 1))])
    >>> c.round(6).tolist(), k.tolist()
    ([0.4], [1])
    """
    B = as_box_arrays(boxes)
    p0, p1 = np.broadcast_arrays(np.asarray(p0, dtype=float), np.asarray(p1, dtype=float))
    if p0.ndim == 0 or p0.shape[-1] != 3:
        raise ValueError(f"p0 and p1 must have shape (..., 3), got {p0.shape}")
    shape = p0.shape[:-1]
    a, b = p0.reshape(-1, 3), p1.reshape(-1, 3)
    n = a.shape[0]
    best = np.full(n, np.inf)
    arg = np.full(n, -1, dtype=np.intp)
    for s in range(0, n, _BLOCK):
        sa, sb = a[s:s + _BLOCK], b[s:s + _BLOCK]
        # a loop over the (few) boxes keeps the temporaries one block in size
        for k in range(len(B.lo)):
            c = _signed(sa, sb, B.lo[k], B.hi[k])
            better = c < best[s:s + _BLOCK]
            best[s:s + _BLOCK][better] = c[better]
            arg[s:s + _BLOCK][better] = k
    return (best - float(radius)).reshape(shape), arg.reshape(shape)


def moving_link_segments(robot: Scara, theta1, theta2, d) -> dict[str, tuple[np.ndarray, np.ndarray, float]]:
    """Axis ends (frame 0) of the moving links only: like
    :meth:`~scara_lib.kinematics.Scara.link_segments` without the fixed base.

    Returns
    -------
    dict name -> (p0 (..., 3), p1 (..., 3), radius), names in :data:`MOVING_LINKS` order

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> segs = moving_link_segments(load_robot("cobra600"), [0.0, 0.1], 0.0, 0.0)
    >>> list(segs), segs["link2"][1].shape
    (['link1', 'link2', 'link3'], (2, 3))
    """
    th = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (theta1, theta2, d)))
    shape = th[0].shape
    caps = tuple(robot.links[name] for name in MOVING_LINKS)
    values = _endpoints_function(robot.a, robot.b, robot.c, robot.e, caps)(*th)
    out = {}
    for j, (name, cap) in enumerate(zip(MOVING_LINKS, caps)):
        ends = [np.stack([np.broadcast_to(np.asarray(values[6 * j + 3 * m + i], dtype=float), shape)
                          for i in range(3)], axis=-1) for m in (0, 1)]
        out[name] = (ends[0], ends[1], cap.radius)
    return out


@lru_cache(maxsize=16)
def _endpoints_function(a: float, b: float, c: float, e: float, caps: tuple):
    """The moving links' axis ends in frame 0, ``T_k · p`` (eqs. 2-7), lambdified
    once per robot from :mod:`scara_lib.symbolic` with the numbers put in and
    common subexpressions shared (cos θ1, sin θ1, cos(θ1 + θ2), ... once):
    ten times faster than building (..., 4, 4) matrices for millions of
    configurations.  Coordinates that are constant (z of the horizontal links)
    come out as exact constants, and the quill's two ends share x and y
    exactly, which the distance kernel turns into fewer candidates.
    """
    frames = {0: sp.eye(4), 1: S.T1(), 2: S.T2(), 3: S.T3()}
    params = {S.a: a, S.b: b, S.c: c, S.e: e}
    exprs = []
    for cap in caps:
        M = frames[cap.frame].subs(params)
        for p in (cap.p0, cap.p1):
            exprs.extend(M[:3, :] * sp.Matrix([*map(sp.Float, p), 1]))
    return sp.lambdify((S.theta1, S.theta2, S.d), exprs, "numpy", cse=True)


class ConfigurationClearance(NamedTuple):
    """Clearance of configurations (module docstring) and where it is attained.

    ``clearance`` (...) metres; ``link`` (...) index into :data:`MOVING_LINKS`;
    ``box`` (...) index of the box (-1 without boxes).
    """

    clearance: np.ndarray
    link: np.ndarray
    box: np.ndarray


def configuration_clearance(robot: Scara, boxes, theta1, theta2, d) -> ConfigurationClearance:
    """Clearance of configurations: min over links 1-3 and the boxes of ``sd - radius``.

    Parameters
    ----------
    robot : Scara
    boxes : Scene, sequence of Box, (lo, hi) arrays or BoxArrays
    theta1, theta2 : array_like, radians
    d : array_like, metres
        Broadcast together to the shape ``...``.

    Returns
    -------
    ConfigurationClearance
        ``clearance`` (...) in metres (``+inf`` without boxes), ``link`` (...)
        index into :data:`MOVING_LINKS`, ``box`` (...) index of the box.

    Examples
    --------
    >>> import numpy as np
    >>> from scara_lib import load_robot, load_scene
    >>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    >>> cc = configuration_clearance(robot, scene, *np.array(scene.start)[:, None])
    >>> cc.clearance.shape, bool(cc.clearance[0] > 0)
    ((1,), True)
    """
    as_robot(robot)
    B = as_box_arrays(boxes)
    theta1, theta2, d = (_checks.float_array(v, k) for k, v in (("theta1", theta1), ("theta2", theta2), ("d", d)))
    segs = moving_link_segments(robot, theta1, theta2, d)
    best = link = box = None
    for j, name in enumerate(MOVING_LINKS):
        p0, p1, r = segs[name]
        c, k = min_clearance_over_boxes(p0, p1, r, B)
        if best is None:
            best, link, box = c, np.zeros(c.shape, dtype=np.intp), k
        else:
            better = c < best
            best = np.where(better, c, best)
            link = np.where(better, j, link)
            box = np.where(better, k, box)
    return ConfigurationClearance(best, link, box)


class CSpaceSlice(NamedTuple):
    """The (θ1, θ2) plane of configuration space at one quill stroke ``d`` (:func:`cspace_slice`).

    ``theta1`` (n1,) and ``theta2`` (n2,) radians, the axes; ``d`` metres; ``clearance``,
    ``link``, ``box`` (n1, n2): :func:`configuration_clearance` of configuration
    ``(theta1[i], theta2[j], d)`` at ``[i, j]``.  The C-obstacles are where
    ``clearance < 0``.
    """

    theta1: np.ndarray
    theta2: np.ndarray
    d: float
    clearance: np.ndarray
    link: np.ndarray
    box: np.ndarray

    @property
    def obstacle(self) -> np.ndarray:
        """(n1, n2) bool: the configurations whose arm overlaps a box (the C-obstacles)."""
        return self.clearance < 0


def cspace_slice(robot: Scara, boxes, d, *, n1: int = 181, n2: int = 181) -> CSpaceSlice:
    """The configuration space of the arm in the (θ1, θ2) plane at a fixed stroke ``d``.

    Every configuration of an ``n1 × n2`` grid over the joint limits gets its exact
    clearance (:func:`configuration_clearance`); the C-obstacles (LaValle, *Planning
    Algorithms*, ch. 4) are the configurations where it is negative.  Elbow solution 1
    is the half θ2 ≥ 0, solution 2 the half θ2 < 0; the line θ2 = 0 is the singular,
    stretched arm (``det J = 0``, :meth:`Scara.jacobian`).

    Parameters
    ----------
    robot : Scara
    boxes : Scene, sequence of Box, (lo, hi) arrays or BoxArrays
    d : float
        The quill stroke, metres, within ``robot.d_limits``.
    n1, n2 : int, at least 2
        Grid points along θ1 and θ2 (the limits are the first and last).

    Returns
    -------
    CSpaceSlice

    Examples
    --------
    >>> from scara_lib import load_robot, load_scene
    >>> scene = load_scene("fig15_elbow_change")
    >>> cs = cspace_slice(load_robot(scene.robot), scene, 0.1, n1=61, n2=61)
    >>> cs.clearance.shape, bool(cs.obstacle.any()), bool((~cs.obstacle).any())
    ((61, 61), True, True)
    """
    robot = as_robot(robot)
    d = _checks.real(d, "d")
    lo, hi = robot.d_limits
    if not lo <= d <= hi:
        raise _checks.InputError(f"d must be within the robot's stroke [{lo:g}, {hi:g}] m, got {d:g}")
    n1, n2 = _checks.integer(n1, "n1"), _checks.integer(n2, "n2")
    for name, n in (("n1", n1), ("n2", n2)):
        if not 2 <= n <= 2001:
            raise _checks.InputError(f"{name} must be an integer from 2 to 2001, got {n}")
    theta1 = np.linspace(*robot.theta1_limits, n1)
    theta2 = np.linspace(*robot.theta2_limits, n2)
    cc = configuration_clearance(robot, boxes, theta1[:, None], theta2[None, :], d)
    shape = (n1, n2)
    return CSpaceSlice(theta1, theta2, d, *(np.broadcast_to(a, shape).copy() for a in cc))


# ---------------------------------------------------------------- the SCARA's structure
def quill_span(robot: Scara) -> tuple[float, float, float]:
    """The quill (link 3) as a vertical capsule: ``(lo, hi, radius)``.

    Its axis runs from ``z_ee + lo`` to ``z_ee + hi`` straight above the end
    effector (frame 3's z axis points down, eq. 7).

    Raises
    ------
    ValueError
        If the robot's ``link3`` capsule is not on frame 3's z axis (the vectorised
        tests treat it as a vertical capsule).
    """
    cap = robot.links["link3"]
    if cap.frame != 3 or any(abs(v) > 1e-12 for v in (*cap.p0[:2], *cap.p1[:2])):
        raise ValueError("the collision tests need the quill (link3) on frame 3's z axis: p0 and p1 of the form (0, 0, z)")
    zs = (-cap.p0[2], -cap.p1[2])
    return min(zs), max(zs), cap.radius


def rect_distance(x, y, lo, hi):
    """Horizontal distance of points (x, y) (...) to the boxes' footprints, (..., B)."""
    dx = np.maximum(np.maximum(lo[:, 0] - x[..., None], x[..., None] - hi[:, 0]), 0.0)
    dy = np.maximum(np.maximum(lo[:, 1] - y[..., None], y[..., None] - hi[:, 1]), 0.0)
    return np.hypot(dx, dy)


def gap_z(z0, z1, lo, hi):
    """Vertical gap of intervals [z0, z1] (...) to the boxes' height ranges, (..., B)."""
    return np.maximum(np.maximum(lo[:, 2] - z1[..., None], z0[..., None] - hi[:, 2]), 0.0)


def vertical_clearance(dxy, dz, radius):
    """min over boxes of sqrt(dxy² + dz²) - radius, broadcasting (..., B) -> (...)."""
    if dxy.shape[-1] == 0:
        return np.full(np.broadcast_shapes(dxy.shape, dz.shape)[:-1], np.inf)
    return np.sqrt(dxy * dxy + dz * dz).min(axis=-1) - radius


#: (configuration, box) pairs whose cheap distance bound exceeds the margin
#: by this much keep the bound instead of the exact distance (metres)
_FAR = 0.03


def arm_clearance(robot, boxes, theta1, theta2, margin=0.0):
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
        bound = np.maximum(gap_z(z0, z1, boxes.lo, boxes.hi),
                           rect_distance(mid[:, 0], mid[:, 1], boxes.lo, boxes.hi) - half[:, None]) - r   # (n, B)
        for k in range(len(boxes.lo)):
            idx = np.flatnonzero(bound[:, k] < margin + _FAR)
            if idx.size:
                one = BoxArrays(boxes.lo[k:k + 1], boxes.hi[k:k + 1], boxes.names[k:k + 1])
                bound[idx, k] = min_clearance_over_boxes(p0[idx], p1[idx], r, one)[0]    # exact there
        best = bound.min(axis=1) if bound.shape[1] else np.full(len(p0), np.inf)
        out = np.minimum(out, best.reshape(np.shape(theta1)))
    return out
