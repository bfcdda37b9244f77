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

import math
from functools import lru_cache
from typing import NamedTuple

import numpy as np
import sympy as sp

from .. import _checks
from .. import symbolic as S
from ..data import Box, BoxArrays, Scene, as_box_arrays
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

#: up to this many configurations, :func:`configuration_clearance` computes them
#: one by one in Python floats (about 5 µs each with four boxes) rather than in
#: columns, whose numpy calls cost about 1 ms a call below a few hundred
#: configurations (the motion certificates ask for a few tens at a time)
_FEW = 128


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
    return sp.lambdify((S.theta1, S.theta2, S.d), _endpoint_exprs(a, b, c, e, caps), "numpy", cse=True)


@lru_cache(maxsize=16)
def _endpoint_exprs(a: float, b: float, c: float, e: float, caps: tuple) -> tuple:
    """The 18 sympy expressions behind :func:`_endpoints_function`: for each capsule
    in ``caps`` the x, y, z of ``p0`` then of ``p1`` in frame 0."""
    frames = {0: sp.eye(4), 1: S.T1(), 2: S.T2(), 3: S.T3()}
    params = {S.a: a, S.b: b, S.c: c, S.e: e}
    exprs = []
    for cap in caps:
        M = frames[cap.frame].subs(params)
        for p in (cap.p0, cap.p1):
            exprs.extend(M[:3, :] * sp.Matrix([*map(sp.Float, p), 1]))
    return tuple(exprs)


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

    The SCARA's structure makes this fast (links 1 and 2 horizontal, the quill
    vertical: see *The fast path* below); the values are those of the general
    segment-box kernel for every (link, box) pair,
    :func:`_configuration_clearance_general`, bit for bit.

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
        index into :data:`MOVING_LINKS`, ``box`` (...) index of the box.  Ties go
        to the first link, then to the first box (-1 and link 0 without boxes).
        Scalar inputs give 0-d arrays.

    Notes
    -----
    *The fast path.*  Links 1 and 2 stay at constant heights (T1 and T2 rotate
    about z) and the quill is vertical, so the general kernel
    (:func:`_segment_box_dist2`) only ever moves along x and y for links 1-2
    (z is a constant excess, the vertical gap) and along z for the quill (x and
    y are the constant horizontal distance of its axis to the box's footprint).
    The fast path runs exactly these operations of that kernel, in the same
    order, and only for the (link, box) pairs that can decide the minimum:
    every pair first gets a cheap lower bound of its clearance (the distance
    from the segment's bounding box, or the gap along its normal, to the box;
    for the quill ``sqrt(dxy² + dz²)``); the pair with the smallest bound is
    computed exactly, and then only the pairs whose bound does not exceed the
    smallest clearance found, since the others can neither be the minimum nor
    tie with it.  Pairs where the axis meets the box (distance 0) take the
    general inside depth (:func:`_inside_depth`).  One configuration is done
    in Python floats (no numpy overhead; the end points from the same sympy
    expressions lambdified with ``math``, which gives numpy's values wherever
    numpy's sin and cos are the C library's), many column by column in blocks
    of ``_BLOCK`` configurations, the general path's blocks; up to ``_FEW``
    configurations one by one in Python floats again, from the end points numpy
    evaluated (the column path's bits, without its per-call numpy overhead).
    A robot whose link capsules do not fit this structure
    (:func:`_fast_structure`) takes the general path.

    Examples
    --------
    >>> import numpy as np
    >>> from scara_lib import load_robot, load_scene
    >>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    >>> cc = configuration_clearance(robot, scene, *np.array(scene.start)[:, None])
    >>> cc.clearance.shape, bool(cc.clearance[0] > 0)
    ((1,), True)
    >>> one = configuration_clearance(robot, scene, *scene.start)          # one configuration: 0-d arrays
    >>> one.clearance.shape, float(one.clearance) == float(cc.clearance[0])
    ((), True)
    """
    as_robot(robot)
    if type(theta1) in _SCALAR_TYPES and type(theta2) in _SCALAR_TYPES and type(d) in _SCALAR_TYPES:
        # one configuration given as numbers (float_array would take them as they are)
        hit = _PREPARED.get((id(robot), id(boxes)))
        if hit is None or hit[0] is not robot or hit[1] is not boxes:
            hit = _prepare(robot, boxes)                     # raises what as_box_arrays raises
        st, B, table = hit[2:]
        t1, t2, dd = float(theta1), float(theta2), float(d)
        if st is not None and math.isfinite(t1) and math.isfinite(t2) and math.isfinite(dd):
            c, j, k = _clearance_one(st, table, t1, t2, dd)
            return ConfigurationClearance(np.array(c), np.array(j, _INTP), np.array(k, _INTP))
        return _configuration_clearance_general(robot, B, t1, t2, dd)
    st = _fast_structure(robot)
    B = as_box_arrays(boxes)
    theta1, theta2, d = (_checks.float_array(v, k) for k, v in (("theta1", theta1), ("theta2", theta2), ("d", d)))
    if st is None:
        return _configuration_clearance_general(robot, B, theta1, theta2, d)
    th = np.broadcast_arrays(theta1, theta2, d)          # the general path's broadcasting (and its errors)
    shape = th[0].shape
    table = _box_table(st, B)
    if table is None:
        return _configuration_clearance_general(robot, B, theta1, theta2, d)
    if th[0].size == 1:
        t1, t2, dd = (float(v.reshape(())) for v in th)
        if math.isfinite(t1) and math.isfinite(t2) and math.isfinite(dd):
            c, j, k = _clearance_one(st, table, t1, t2, dd)
            return ConfigurationClearance(np.full(shape, c), np.full(shape, j, dtype=np.intp),
                                          np.full(shape, k, dtype=np.intp))
        return _configuration_clearance_general(robot, B, theta1, theta2, d)
    return _clearance_many(st, B, th, shape, table)


def _configuration_clearance_general(robot: Scara, boxes, theta1, theta2, d) -> ConfigurationClearance:
    """:func:`configuration_clearance` by the general kernel for every (link, box) pair.

    Any robot; the oracle of the fast path (the same values, bit for bit).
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


# ---------------------------------------------------------------- the fast path
#: inputs taken as one configuration without numpy: ``float_array`` would keep
#: them as they are (ints, bools and other types take the array path, its checks)
_SCALAR_TYPES = frozenset({float, np.float64})
_INTP = np.dtype(np.intp)

#: the bounds that cull (link, box) pairs carry rounding errors of about
#: 1e-16 m: a pair is dropped only when its lower bound exceeds the smallest
#: clearance by more than this (metres); and a pair whose lower bound of the
#: distance is below it may touch or enter the box (a negative signed
#: distance, below any distance bound), so it is always computed
_SLACK = 1e-9


class _Structure(NamedTuple):
    """What the fast path needs of a robot (:func:`_fast_structure`)."""

    math_fn: object          # the 18 end-point coordinates, lambdified with "math"
    numpy_fn: object         # the same, with "numpy" (:func:`_endpoints_function`)
    z: tuple                 # the constant heights of links 1 and 2
    radii: tuple             # of links 1, 2, 3


_STRUCTURES: dict = {}       # id(robot) -> (robot, _Structure or None); robots are immutable
_PREPARED: dict = {}         # (id(robot), id(boxes)) -> _prepare(robot, boxes)


def _fast_structure(robot: Scara):
    """The fast path's view of ``robot``, or None when its capsules do not fit it.

    It fits when, in the sympy end-point expressions of :func:`_endpoints_function`
    (the ones the general path evaluates), link 1 and link 2 have the same constant
    z at both ends and different (x, y) ends, and the quill (link 3) has the same x
    and y expressions at both ends and different z: then the general kernel's
    arithmetic for them is exactly the one the fast path runs (x, y moving and z
    static, or z moving and x, y static), and the lambdified "math" and "numpy"
    functions evaluate the same code.
    """
    hit = _STRUCTURES.get(id(robot))
    if hit is not None and hit[0] is robot:
        return hit[1]
    try:
        caps = tuple(robot.links[name] for name in MOVING_LINKS)
    except KeyError:                 # the general path raises it, after checking the inputs
        return None
    ex = _endpoint_exprs(robot.a, robot.b, robot.c, robot.e, caps)
    ok = True
    for j in (0, 1):
        z0, z1 = ex[6 * j + 2], ex[6 * j + 5]
        ok &= bool(z0.is_number and z1.is_number and z0 == z1)
        ok &= not (ex[6 * j] == ex[6 * j + 3] and ex[6 * j + 1] == ex[6 * j + 4])
    ok &= bool(ex[12] == ex[15] and ex[13] == ex[16] and ex[14] != ex[17])
    st = None
    if ok:
        numpy_fn = _endpoints_function(robot.a, robot.b, robot.c, robot.e, caps)
        math_fn = sp.lambdify((S.theta1, S.theta2, S.d), ex, "math", cse=True)
        # the constants exactly as the general path gets them from its function
        const = numpy_fn(0.0, 0.0, 0.0)
        st = _Structure(math_fn, numpy_fn, (float(const[2]), float(const[8])),
                        tuple(float(cap.radius) for cap in caps))
    if len(_STRUCTURES) > 64:
        _STRUCTURES.clear()
    _STRUCTURES[id(robot)] = (robot, st)
    return st


def _prepare(robot: Scara, boxes) -> tuple:
    """``(robot, boxes, structure, BoxArrays, box table)`` for one-configuration calls.

    Raises what :func:`as_box_arrays` raises.  Kept (in ``_PREPARED``) when the boxes
    are a Scene or a tuple of Box: robots, scenes and boxes are immutable, so the
    entry cannot go stale, and holding them keeps their ids from being reused.
    """
    st = _fast_structure(robot)
    B = as_box_arrays(boxes)
    table = None if st is None else _box_table(st, B)
    out = (robot, boxes, None if table is None else st, B, table)
    if type(boxes) is Scene or (type(boxes) is tuple and boxes and all(type(b) is Box for b in boxes)):
        if len(_PREPARED) > 64:
            _PREPARED.clear()
        _PREPARED[id(robot), id(boxes)] = out
    return out


def _box_table(st: _Structure, B: BoxArrays) -> list:
    """One row per box for :func:`_clearance_one`:
    ``(lx, hx, ly, hy, lz, hz, ea, e2a, eb, e2b)``, the corners as floats, the
    vertical excess of links 1 and 2 (their constant z against the box's height
    range) and its square, the general kernel's static part, computed as there.
    None when a box is not finite with ``lo <= hi`` (a hand-made BoxArrays): the
    culling bounds assume it, the general path does not."""
    rows = []
    for (lx, ly, lz), (hx, hy, hz) in zip(B.lo.tolist(), B.hi.tolist()):
        if not (-math.inf < lx <= hx < math.inf and -math.inf < ly <= hy < math.inf
                and -math.inf < lz <= hz < math.inf):
            return None
        ez = []
        for z in st.z:
            e = z - min(max(z, lz), hz)       # as the kernel: p0_z - clip(p0_z, lo_z, hi_z)
            ez += (abs(e), e * e)
        rows.append((lx, hx, ly, hy, lz, hz, *ez))
    return rows


# -- the general kernel's arithmetic in Python floats (one segment, one box)
def _d2_py(p0, p1, lo, hi) -> float:
    """:func:`_segment_box_dist2` for one segment and one box, the same operations
    in the same order on Python floats (IEEE doubles like numpy's), so the same
    bits.  An axis is static when the segment does not move along it."""
    u = [p1[i] - p0[i] for i in range(3)]
    moving = [i for i in range(3) if u[i] != 0]
    static = 0.0
    for i in range(3):
        if u[i] == 0:
            e = p0[i] - min(max(p0[i], lo[i]), hi[i])
            static += e * e
    if not moving:
        return static
    T = [0.0, 1.0]
    for i in moving:
        T.append(min(max((lo[i] - p0[i]) / u[i], 0.0), 1.0))
        T.append(min(max((hi[i] - p0[i]) / u[i], 0.0), 1.0))

    def excess(t):
        g = f = 0.0
        for i in moving:
            q = p0[i] + t * u[i]
            e = q - min(max(q, lo[i]), hi[i])
            g += e * u[i]
            f += e * e
        return g, f

    G, F = zip(*(excess(t) for t in T))
    ta = max([t for t, g in zip(T, G) if g <= 0], default=-1.0)
    tb = min([t for t, g in zip(T, G) if g >= 0], default=2.0)
    has_a, has_b = ta >= 0, tb <= 1
    ta, tb = (ta if has_a else 0.0), (tb if has_b else 1.0)
    ga, gb = excess(ta)[0], excess(tb)[0]
    denom = gb - ga
    t_star = min(max(ta - (tb - ta) * ga / denom, ta), tb) if (tb > ta and denom > 0) else tb
    t_star = (t_star if has_a else 0.0) if has_b else 1.0
    return min(excess(t_star)[1], min(F)) + static


def _inside_depth_py(p0, p1, lo, hi) -> float:
    """:func:`_inside_depth` of one segment (3-sequences of floats), the same
    operations in Python floats: the same bits."""
    u = [p1[i] - p0[i] for i in range(3)]
    alpha = [lo[i] - p0[i] for i in range(3)] + [p0[i] - hi[i] for i in range(3)]
    beta = [-u[i] for i in range(3)] + u
    T = [0.0, 1.0]
    for j in range(6):
        for k in range(j + 1, 6):
            db = beta[j] - beta[k]
            t = (alpha[k] - alpha[j]) / db if db != 0 else 0.0
            T.append(min(max(t, 0.0), 1.0))
    return min(max(a + t * b for a, b in zip(alpha, beta)) for t in T)


def _d2_flat_py(x0, y0, ux, uy, lx, hx, ly, hy, static) -> float:
    """:func:`_d2_py` of a segment moving along x and y (``ux``, ``uy`` != 0) with z
    static (its excess² ``static``): the same bits, fewer operations.

    A breakpoint clipped to 0 or 1 evaluates exactly like the candidate 0 or 1
    (``x0 + 0.0 * ux == x0``, ``x0 + 1.0 * ux == x0 + ux``), so only the interior
    ones are evaluated; the derivative at ``ta`` and ``tb`` is the one of their
    candidate (the same expression of the same numbers).  A candidate with
    ``f == 0`` (on the box) makes the kernel's ``min(f(t*), min f) + static``
    exactly ``static``: the rest is skipped."""
    # candidate t = 0
    ex = x0 - lx if x0 < lx else (x0 - hx if x0 > hx else 0.0)
    ey = y0 - ly if y0 < ly else (y0 - hy if y0 > hy else 0.0)
    fmin = ex * ex + ey * ey
    if fmin == 0:
        return static
    g = ex * ux + ey * uy
    # ta: the largest candidate with f' <= 0 (-1: none), tb: the smallest with f' >= 0 (2: none)
    if g > 0:
        ta, ga, tb, gb = -1.0, 0.0, 0.0, g
    else:
        ta, ga = 0.0, g
        tb, gb = (0.0, g) if g == 0 else (2.0, 0.0)
    # candidate t = 1
    q = x0 + ux
    ex = q - lx if q < lx else (q - hx if q > hx else 0.0)
    q = y0 + uy
    ey = q - ly if q < ly else (q - hy if q > hy else 0.0)
    f = ex * ex + ey * ey
    if f < fmin:
        if f == 0:
            return static
        fmin = f
    g = ex * ux + ey * uy
    if g <= 0:
        ta, ga = 1.0, g
    if g >= 0 and tb > 1.0:
        tb, gb = 1.0, g
    # the interior breakpoints
    for t in ((lx - x0) / ux, (hx - x0) / ux, (ly - y0) / uy, (hy - y0) / uy):
        if 0.0 < t < 1.0:
            q = x0 + t * ux
            ex = q - lx if q < lx else (q - hx if q > hx else 0.0)
            q = y0 + t * uy
            ey = q - ly if q < ly else (q - hy if q > hy else 0.0)
            f = ex * ex + ey * ey
            if f < fmin:
                if f == 0:
                    return static
                fmin = f
            g = ex * ux + ey * uy
            if g > 0:
                if t < tb:
                    tb, gb = t, g
            else:
                if t > ta:
                    ta, ga = t, g
                if g == 0 and t < tb:
                    tb, gb = t, g
    t = _t_star(ta, ga, tb, gb)
    q = x0 + t * ux
    ex = q - lx if q < lx else (q - hx if q > hx else 0.0)
    q = y0 + t * uy
    ey = q - ly if q < ly else (q - hy if q > hy else 0.0)
    f = ex * ex + ey * ey
    return (f if f < fmin else fmin) + static


def _t_star(ta, ga, tb, gb):
    """The kernel's minimiser from the bracket: 1 (0) when f' < 0 (> 0) on all of [0, 1],
    else the zero of f' by linear interpolation, clipped to [ta, tb]."""
    if tb > 1:
        return 1.0
    if ta < 0:
        return 0.0
    denom = gb - ga
    if tb > ta and denom > 0:
        t = ta - (tb - ta) * ga / denom
        return ta if t < ta else (tb if t > tb else t)
    return tb


def _d2_vert_py(z0, uz, lz, hz, static) -> float:
    """:func:`_d2_py` of a segment moving along z only (``uz`` != 0), x and y static
    (their excess² summed, ``static``): the same bits (see :func:`_d2_flat_py`)."""
    e = z0 - lz if z0 < lz else (z0 - hz if z0 > hz else 0.0)
    fmin = e * e
    if fmin == 0:
        return static
    g = e * uz
    if g > 0:
        ta, ga, tb, gb = -1.0, 0.0, 0.0, g
    else:
        ta, ga = 0.0, g
        tb, gb = (0.0, g) if g == 0 else (2.0, 0.0)
    q = z0 + uz
    e = q - lz if q < lz else (q - hz if q > hz else 0.0)
    f = e * e
    if f < fmin:
        if f == 0:
            return static
        fmin = f
    g = e * uz
    if g <= 0:
        ta, ga = 1.0, g
    if g >= 0 and tb > 1.0:
        tb, gb = 1.0, g
    for t in ((lz - z0) / uz, (hz - z0) / uz):
        if 0.0 < t < 1.0:
            q = z0 + t * uz
            e = q - lz if q < lz else (q - hz if q > hz else 0.0)
            f = e * e
            if f < fmin:
                if f == 0:
                    return static
                fmin = f
            g = e * uz
            if g > 0:
                if t < tb:
                    tb, gb = t, g
            else:
                if t > ta:
                    ta, ga = t, g
                if g == 0 and t < tb:
                    tb, gb = t, g
    q = z0 + _t_star(ta, ga, tb, gb) * uz
    e = q - lz if q < lz else (q - hz if q > hz else 0.0)
    f = e * e
    return (f if f < fmin else fmin) + static


def _clearance_one(st: _Structure, table: list, t1: float, t2: float, d: float):
    """One finite configuration: ``(clearance, link, box)`` as Python numbers.

    Every (link, box) pair gets a lower bound of its clearance (its ``key``); the
    pairs are computed exactly from the smallest key on, as long as the key does
    not exceed the smallest clearance found (the pairs left cannot be the minimum
    nor tie with it); then the general rule picks among the computed pairs: per
    link the first box of the smallest signed distance, over links the first of
    the smallest clearance.
    """
    if not table:
        return math.inf, 0, -1
    return _clearance_of_ends(st, table, st.math_fn(t1, t2, d))


def _clearance_of_ends(st: _Structure, table: list, v) -> tuple:
    """:func:`_clearance_one` from the 18 end-point coordinates ``v`` (the order of
    :func:`_endpoints_function`), whichever function evaluated them."""
    ra, rb, rq = radii = st.radii
    ax0, ay0, ax1, ay1 = v[0], v[1], v[3], v[4]
    bx0, by0, bx1, by1 = v[6], v[7], v[9], v[10]
    qx, qy, qz0, qz1 = v[12], v[13], v[14], v[17]
    a_xl, a_xh = (ax0, ax1) if ax0 <= ax1 else (ax1, ax0)
    a_yl, a_yh = (ay0, ay1) if ay0 <= ay1 else (ay1, ay0)
    b_xl, b_xh = (bx0, bx1) if bx0 <= bx1 else (bx1, bx0)
    b_yl, b_yh = (by0, by1) if by0 <= by1 else (by1, by0)
    q_zl, q_zh = (qz0, qz1) if qz0 <= qz1 else (qz1, qz0)
    sqrt, slack, ninf = math.sqrt, _SLACK, -math.inf
    ka, kb, kq = ra + slack, rb + slack, rq + slack
    keys = []                  # of pair p = 3 k + j (j: 0, 1 links 1 and 2, 2 the quill)
    statics = []               # the general kernel's static excess² of pair p
    hypot = math.hypot
    for lx, hx, ly, hy, lz, hz, ea, e2a, eb, e2b in table:
        # links 1 and 2: the distance of their bounding boxes (z: the constant excess)
        gx = lx - a_xh if a_xh < lx else (a_xl - hx if a_xl > hx else 0.0)
        gy = ly - a_yh if a_yh < ly else (a_yl - hy if a_yl > hy else 0.0)
        la = hypot(gx, gy, ea)
        gx = lx - b_xh if b_xh < lx else (b_xl - hx if b_xl > hx else 0.0)
        gy = ly - b_yh if b_yh < ly else (b_yl - hy if b_yl > hy else 0.0)
        lb = hypot(gx, gy, eb)
        # the quill: the horizontal excess of its axis (exactly the kernel's static part),
        # the vertical gap
        gx = lx - qx if qx < lx else (qx - hx if qx > hx else 0.0)
        gy = ly - qy if qy < ly else (qy - hy if qy > hy else 0.0)
        e2q = gx * gx + gy * gy
        gz = lz - q_zh if q_zh < lz else (q_zl - hz if q_zl > hz else 0.0)
        lq = sqrt(e2q + gz * gz)
        # below the slack a pair may touch or enter the box (a negative signed distance)
        keys += (la - ka if la > slack else ninf, lb - kb if lb > slack else ninf, lq - kq if lq > slack else ninf)
        statics += (e2a, e2b, e2q)
    # per link (segment start, direction), for the exact kernels
    links = ((ax0, ay0, ax1 - ax0, ay1 - ay0), (bx0, by0, bx1 - bx0, by1 - by0))
    best = math.inf
    pick = [(math.inf, -1)] * 3        # per link: the smallest signed distance and its box
    n_done = 0
    for p in sorted(range(len(keys)), key=keys.__getitem__):
        if keys[p] > best:
            break
        k, j = divmod(p, 3)
        lx, hx, ly, hy, lz, hz = table[k][:6]
        if j == 2:
            uz = qz1 - qz0
            if uz != 0:
                d2 = _d2_vert_py(qz0, uz, lz, hz, statics[p])
            else:
                d2 = _d2_py(v[12:15], v[15:18], (lx, ly, lz), (hx, hy, hz))
        else:
            x0, y0, ux, uy = links[j]
            if n_done:
                # before the exact work, a second lower bound: the gap along the line's
                # normal (a separating axis the bounding boxes miss for slanted links)
                length = sqrt(ux * ux + uy * uy)
                nx, ny = -uy / length, ux / length
                off = nx * x0 + ny * y0
                a_, b_, c_, d_ = nx * lx, nx * hx, ny * ly, ny * hy
                cmin = (a_ if a_ < b_ else b_) + (c_ if c_ < d_ else d_)
                cmax = (a_ if a_ > b_ else b_) + (c_ if c_ > d_ else d_)
                gn = cmin - off if cmin > off else (off - cmax if off > cmax else 0.0)
                lb = sqrt(gn * gn + statics[p])
                if lb > slack and lb - radii[j] - slack > best:
                    continue
            if ux != 0 and uy != 0:
                d2 = _d2_flat_py(x0, y0, ux, uy, lx, hx, ly, hy, statics[p])
            else:
                d2 = _d2_py(v[6 * j:6 * j + 3], v[6 * j + 3:6 * j + 6], (lx, ly, lz), (hx, hy, hz))
        s = sqrt(d2)
        if s == 0:                 # the axis meets the box: the general inside depth
            s = _inside_depth_py(v[6 * j:6 * j + 3], v[6 * j + 3:6 * j + 6], (lx, ly, lz), (hx, hy, hz))
        n_done += 1
        # the general rule, per link: the first box of the smallest signed distance
        sj, kj = pick[j]
        if s < sj or (s == sj and k < kj):
            pick[j] = (s, k)
        c = s - radii[j]
        if c < best:
            best = c
    # over links, the first of the smallest clearance (links without a computed pair
    # are larger than the minimum)
    out = None
    for j in range(3):
        s, k = pick[j]
        c = s - radii[j]
        if out is None or c < out[0]:
            out = (c, j, k)
    return out


def _excess_np(q, lo, hi):
    """``q - clip(q, lo, hi)``, as the general kernel writes it."""
    return q - np.clip(q, lo, hi)


def _d2_flat_np(x0, y0, ux, uy, lx, hx, ly, hy, static):
    """:func:`_segment_box_dist2` of segments moving along x and y with z static (its
    excess² ``static``, a number), on (m,) columns: the same operations, so the same
    bits, on (6, m) candidate arrays instead of (m, 6) ones."""
    m = len(x0)
    T = np.empty((6, m))
    T[0], T[1] = 0.0, 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        np.divide(lx - x0, ux, out=T[2])
        np.divide(hx - x0, ux, out=T[3])
        np.divide(ly - y0, uy, out=T[4])
        np.divide(hy - y0, uy, out=T[5])
    T[2:] = np.fmin(np.fmax(T[2:], 0.0), 1.0)
    Ex = _excess_np(x0 + T * ux, lx, hx)
    Ey = _excess_np(y0 + T * uy, ly, hy)
    g = Ex * ux + Ey * uy
    f = Ex * Ex + Ey * Ey
    ta = np.max(np.where(g <= 0, T, -1.0), axis=0)
    tb = np.min(np.where(g >= 0, T, 2.0), axis=0)
    has_a, has_b = ta >= 0, tb <= 1
    ta, tb = np.where(has_a, ta, 0.0), np.where(has_b, tb, 1.0)
    ga = _excess_np(x0 + ta * ux, lx, hx) * ux + _excess_np(y0 + ta * uy, ly, hy) * uy
    gb = _excess_np(x0 + tb * ux, lx, hx) * ux + _excess_np(y0 + tb * uy, ly, hy) * uy
    denom = gb - ga
    with np.errstate(divide="ignore", invalid="ignore"):
        t_lin = ta - (tb - ta) * ga / denom
    t_star = np.where((tb > ta) & (denom > 0), np.clip(t_lin, ta, tb), tb)
    t_star = np.where(has_b, np.where(has_a, t_star, 0.0), 1.0)
    ex = _excess_np(x0 + t_star * ux, lx, hx)
    ey = _excess_np(y0 + t_star * uy, ly, hy)
    return np.minimum(ex * ex + ey * ey, f.min(axis=0)) + static


def _d2_vert_np(z0, uz, lz, hz, static):
    """:func:`_segment_box_dist2` of segments moving along z with x and y static
    (their summed excess² ``static``, (m,)), on (m,) columns: the same bits."""
    m = len(z0)
    T = np.empty((4, m))
    T[0], T[1] = 0.0, 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        np.divide(lz - z0, uz, out=T[2])
        np.divide(hz - z0, uz, out=T[3])
    T[2:] = np.fmin(np.fmax(T[2:], 0.0), 1.0)
    E = _excess_np(z0 + T * uz, lz, hz)
    g = E * uz
    f = E * E
    ta = np.max(np.where(g <= 0, T, -1.0), axis=0)
    tb = np.min(np.where(g >= 0, T, 2.0), axis=0)
    has_a, has_b = ta >= 0, tb <= 1
    ta, tb = np.where(has_a, ta, 0.0), np.where(has_b, tb, 1.0)
    ga = _excess_np(z0 + ta * uz, lz, hz) * uz
    gb = _excess_np(z0 + tb * uz, lz, hz) * uz
    denom = gb - ga
    with np.errstate(divide="ignore", invalid="ignore"):
        t_lin = ta - (tb - ta) * ga / denom
    t_star = np.where((tb > ta) & (denom > 0), np.clip(t_lin, ta, tb), tb)
    t_star = np.where(has_b, np.where(has_a, t_star, 0.0), 1.0)
    e = _excess_np(z0 + t_star * uz, lz, hz)
    return np.minimum(e * e, f.min(axis=0)) + static


def _gap(a_lo, a_hi, lo, hi):
    """max(lo - a_hi, a_lo - hi, 0): the gap of intervals [a_lo, a_hi] to [lo, hi]
    (for a point ``a_lo == a_hi`` its excess, as magnitude, exactly)."""
    return np.maximum(np.maximum(lo - a_hi, a_lo - hi), 0.0)


def _clearance_few(st: _Structure, table: list, flat, cols):
    """``(clearance, link, box)`` lists of a few configurations, one by one in Python
    floats (:func:`_clearance_of_ends`) from the end points numpy evaluated
    (``cols``, the 18 (n,) columns): the bits of the column kernels below, at a
    fraction of their numpy overhead.  None when a configuration is not one the
    fast kernels assume (a joint not finite, a link 1 or 2 static along x or y, a
    quill of no length): the general kernel then decides its moving axes over a
    whole block, not per configuration, so those take the column path.
    """
    t1, t2, d = (f.tolist() for f in flat)
    if not all(map(math.isfinite, t1 + t2 + d)):
        return None
    ends = list(zip(*(v.tolist() for v in cols)))
    for v in ends:
        if not (v[3] - v[0] != 0 and v[4] - v[1] != 0 and v[9] - v[6] != 0 and v[10] - v[7] != 0
                and v[17] - v[14] != 0):
            return None
    return tuple(zip(*(_clearance_of_ends(st, table, v) for v in ends)))


def _clearance_many(st: _Structure, B: BoxArrays, th, shape, table=None) -> ConfigurationClearance:
    """Many configurations (``th``: the broadcast joint arrays of shape ``shape``),
    block by block like the general path (:func:`min_clearance_over_boxes`), whose
    blocks decide which axes its kernel treats as moving: a block where a link
    does not move as the fast kernels assume (an axis static for every
    configuration of it, non-finite joints) takes the general kernel for that link.
    With the box ``table`` (:func:`_box_table`), up to ``_FEW`` configurations the
    fast kernels assume are computed one by one (:func:`_clearance_few`)."""
    n = int(np.prod(shape))
    nb = len(B.lo)
    if nb == 0:
        return ConfigurationClearance(np.full(shape, np.inf), np.zeros(shape, dtype=np.intp),
                                      np.full(shape, -1, dtype=np.intp))
    values = st.numpy_fn(*th)
    cols = [np.broadcast_to(np.asarray(v, dtype=float), shape).reshape(-1) for v in values]
    flat = [t.reshape(-1) for t in th]
    if 0 < n <= _FEW and table is not None:
        few = _clearance_few(st, table, flat, cols)
        if few is not None:
            return ConfigurationClearance(*(np.array(a, dtype=t).reshape(shape)
                                            for a, t in zip(few, (float, np.intp, np.intp))))
    radii = st.radii
    best = np.empty(n)
    link = np.empty(n, dtype=np.intp)
    box = np.empty(n, dtype=np.intp)
    lo_l, hi_l = B.lo.tolist(), B.hi.tolist()
    # links 1 and 2: the excess² of their constant z against each box's heights, the
    # kernel's static part (as numbers, and as a column for the bounds)
    link_static_l = [[e * e for e in (z - min(max(z, lo[2]), hi[2]) for lo, hi in zip(lo_l, hi_l))]
                     for z in st.z]
    link_static = [np.array(v) for v in link_static_l]
    for s in range(0, n, _BLOCK):
        blk = slice(s, s + _BLOCK)
        c = [v[blk] for v in cols]
        m = len(c[0])
        finite = bool(np.all(np.isfinite(flat[0][blk])) and np.all(np.isfinite(flat[1][blk]))
                      and np.all(np.isfinite(flat[2][blk])))
        with np.errstate(invalid="ignore"):      # inf - inf: non-finite joints, the general path's then
            u = [[c[6 * j + 3 + i] - c[6 * j + i] for i in range(3)] for j in range(3)]
        fast = [finite and bool(np.any(u[j][0] != 0) and np.any(u[j][1] != 0)) for j in (0, 1)]
        fast.append(finite and not np.any(u[2][0] != 0) and not np.any(u[2][1] != 0)
                    and bool(np.any(u[2][2] != 0)))
        per_link = [None, None, None]          # (box, clearance) per link
        ub = np.full(m, np.inf)                # an upper bound of the clearance
        for j in range(3):
            if not fast[j]:
                p0 = np.stack(c[6 * j:6 * j + 3], axis=-1)
                p1 = np.stack(c[6 * j + 3:6 * j + 6], axis=-1)
                cj, kj = min_clearance_over_boxes(p0, p1, radii[j], B)
                per_link[j] = (kj, cj)
                ub = np.fmin(ub, cj)
        # the (link, box) pairs, box by box and in each the quill before links 1 and 2
        order = ([2] if fast[2] else []) + [j for j in (0, 1) if fast[j]]
        pairs = [(j, k) for k in range(nb) for j in order]
        if fast[0] or fast[1]:
            # the links' end points (x, y), and their bounding boxes
            ends = {j: (c[6 * j], c[6 * j + 1], c[6 * j + 3], c[6 * j + 4]) for j in (0, 1) if fast[j]}
            bbox = {j: (np.minimum(e[0], e[2]), np.maximum(e[0], e[2]), np.minimum(e[1], e[3]),
                        np.maximum(e[1], e[3])) for j, e in ends.items()}
            # the unit normal of each link's line and the line's offset along it
            normal = {}
            for j in ends:
                length = np.hypot(u[j][0], u[j][1])
                nx, ny = -u[j][1] / length, u[j][0] / length
                normal[j] = (nx, ny, nx * ends[j][0] + ny * ends[j][1])
        if fast[2]:
            qx, qy, qz0, qz1 = c[12], c[13], c[14], c[17]
            q_zlo, q_zhi = np.minimum(qz0, qz1), np.maximum(qz0, qz1)
            quill_static = np.empty((nb, m))          # the kernel's static part, exactly
        # the lower bound of each pair's clearance (its key), for a chunk of boxes at a
        # time: (boxes, m) arrays of at most about _BLOCK values, as (m,) ones were
        keys = np.empty((nb, len(order), m))
        per = max(1, _BLOCK // m)
        for k0 in range(0, nb, per):
            ks = slice(k0, k0 + per)
            (lx, ly, lz), (hx, hy, hz) = (B.lo[ks, i, None] for i in range(3)), (B.hi[ks, i, None] for i in range(3))
            if fast[2]:
                ex, ey = _gap(qx, qx, lx, hx), _gap(qy, qy, ly, hy)
                sq = ex * ex + ey * ey
                gz = _gap(q_zlo, q_zhi, lz, hz)
                lb = np.sqrt(sq + gz * gz)
                keys[ks, order.index(2)] = np.where(lb > _SLACK, lb - radii[2] - _SLACK, -np.inf)
                quill_static[ks] = sq
            for j in (0, 1):
                if not fast[j]:
                    continue
                ez2 = link_static[j][ks, None]
                # the horizontal distance is at least the gap along x, y (the bounding
                # boxes) and along the line's normal (separating axes); when all are 0
                # the segment crosses the footprint and the distance is the vertical gap
                xl, xh, yl, yh = bbox[j]
                gx, gy = _gap(xl, xh, lx, hx), _gap(yl, yh, ly, hy)
                g2 = gx * gx + gy * gy
                nx, ny, off = normal[j]
                ax, bx, ay, by = nx * lx, nx * hx, ny * ly, ny * hy
                gn = _gap(np.minimum(ax, bx) + np.minimum(ay, by), np.maximum(ax, bx) + np.maximum(ay, by),
                          off, off)
                lb = np.sqrt(np.maximum(g2, gn * gn) + ez2)
                keys[ks, order.index(j)] = np.where(lb > _SLACK, lb - radii[j] - _SLACK, -np.inf)
        keys = keys.reshape(len(pairs), m)
        sd = {j: np.full((m, nb), np.inf) for j in order}

        def exact(j, k, idx):
            """The general kernel's signed distance of pair (j, k) at rows ``idx`` (None: all)."""
            (lx, ly, lz), (hx, hy, hz) = lo_l[k], hi_l[k]
            sel = slice(None) if idx is None else idx
            if j == 2:
                d2 = _d2_vert_np(c[14][sel], u[2][2][sel], lz, hz, quill_static[k][sel])
            else:
                d2 = _d2_flat_np(c[6 * j][sel], c[6 * j + 1][sel], u[j][0][sel], u[j][1][sel],
                                 lx, hx, ly, hy, link_static_l[j][k])
            dk = np.sqrt(d2)
            hit = dk == 0
            if np.any(hit):                 # the axis meets the box: the general inside depth
                rows = np.flatnonzero(hit) if idx is None else idx[hit]
                P0 = np.stack([v[rows] for v in c[6 * j:6 * j + 3]], axis=-1)
                P1 = np.stack([v[rows] for v in c[6 * j + 3:6 * j + 6]], axis=-1)
                dk[hit] = _inside_depth(P0, P1, B.lo[k], B.hi[k])
            sd[j][sel, k] = dk
            return dk

        if pairs:
            # first the pair of the smallest lower bound of each configuration: its
            # clearance bounds the minimum from above, much closer than ``ub``
            first = np.argmin(keys, axis=0)
            for i in np.flatnonzero(np.bincount(first, minlength=len(pairs))).tolist():
                j, k = pairs[i]
                idx = np.flatnonzero(first == i)
                ub[idx] = np.fmin(ub[idx], exact(j, k, idx) - radii[j])
            # then every other pair that may reach it
            may = keys <= ub
            may[first, np.arange(m)] = False
            for i in np.flatnonzero(may.any(axis=1)).tolist():
                j, k = pairs[i]
                idx = np.flatnonzero(may[i])
                if idx.size > m // 2:       # most of them: all rows, no gathering (exact everywhere)
                    exact(j, k, None)
                else:
                    exact(j, k, idx)
        for j in sd:
            kj = np.argmin(sd[j], axis=1)          # the first box of the smallest
            bj = sd[j][np.arange(m), kj]
            kj[bj == np.inf] = -1
            per_link[j] = (kj, bj - radii[j])
        # over links, the first of the smallest clearance (strict <, like the general path)
        k_, b_ = per_link[0]
        l_ = np.zeros(m, dtype=np.intp)
        for j in (1, 2):
            kj, cj = per_link[j]
            better = cj < b_
            b_ = np.where(better, cj, b_)
            l_ = np.where(better, j, l_)
            k_ = np.where(better, kj, k_)
        best[blk], link[blk], box[blk] = b_, l_, k_
    return ConfigurationClearance(best.reshape(shape), link.reshape(shape), box.reshape(shape))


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
    """min over boxes of sqrt(dxy² + dz²) - radius, broadcasting (..., B) -> (...).

    One box at a time, the minimum of the squares before the one square root (the
    same numbers: the root is monotonic): the (..., B) temporaries of a broadcast
    over the grid's layers would be a gigabyte at 5 mm cells.  A large result is
    made in blocks along its first axis, each small enough to stay in the cache
    while every box passes over it (at 5 mm cells, half the time of whole-array
    passes); the numbers are the same either way."""
    dxy, dz = np.asarray(dxy, dtype=float), np.asarray(dz, dtype=float)
    shape = np.broadcast_shapes(dxy.shape, dz.shape)
    nd, n_box = len(shape), shape[-1]
    # the squares, unbroadcast but for the box axis (views: a size-1 box axis is repeated)
    xx = (dxy * dxy).reshape((1,) * (nd - dxy.ndim) + dxy.shape)
    zz = (dz * dz).reshape((1,) * (nd - dz.ndim) + dz.shape)
    xx, zz = (np.broadcast_to(v, v.shape[:-1] + (n_box,)) for v in (xx, zz))
    best = np.empty(shape[:-1])
    if n_box == 0 or best.size == 0:
        best.fill(np.inf)
    elif nd == 1:
        best[...] = np.min(xx + zz)
    else:
        per_row = max(1, best[0].size)
        rows = max(1, _VC_BLOCK // per_row)
        tmp = np.empty((min(rows, shape[0]),) + shape[1:-1])
        for i in range(0, shape[0], rows):
            a = xx[i:i + rows] if xx.shape[0] > 1 else xx
            b = zz[i:i + rows] if zz.shape[0] > 1 else zz
            out = best[i:i + rows]
            t = tmp[:len(out)]
            np.add(a[..., 0], b[..., 0], out=out)
            for k in range(1, n_box):
                np.add(a[..., k], b[..., k], out=t)
                np.minimum(out, t, out=out)
    np.sqrt(best, out=best)
    best -= radius
    return best


#: elements of one block of :func:`vertical_clearance` (a few hundred kB of float64)
_VC_BLOCK = 1 << 15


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
