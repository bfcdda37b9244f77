"""Certified clearance along the motion the robot really executes.

Definitions
-----------
*Executed motion.*  A path's ``joints`` (N, 3) rows ``q_i = (θ1, θ2, d)`` are
executed by linear interpolation in joint space between consecutive rows:
``q(i + s) = q_i + s (q_{i+1} - q_i)``, ``s`` in [0, 1] on segment ``i``.
An elbow change (θ2 from one sign to the other) is then a swing through
θ2 = 0, the stretched arm: the end effector leaves its cell for the
full-reach circle and comes back.  A single waypoint (N = 1) is a motion of
one configuration.

*Clearance* of a configuration (:mod:`scara_lib.collision.clearance`): the
minimum over the moving links 1-3 (not the fixed base) and the obstacle boxes
of ``sd(S, B) - r``, where ``S`` is the link capsule's axis segment, ``r`` its
radius and ``sd`` the signed segment-box distance (the Euclidean distance
when apart, minus the depth of the segment's deepest point when the axis
enters the box).  ``clearance > 0``: apart by that much; ``== 0``: touching;
``< 0``: the capsule and the box overlap with positive volume, ``-clearance``
deep (a lower bound of the translation that would separate them).

*Certified clearance of the motion.*  Every point of a link moves, for joint
steps (Δθ1, Δθ2, Δd), by at most ``|Δθ1|·R1 + |Δθ2|·R2 + |Δd|``
(:func:`max_point_speed`).  Each segment is sampled at ``n`` equal steps
(:func:`samples_needed`) so that this displacement is at most ``tolerance``
per step.  Any configuration of the motion is then at most ``tolerance / 2``
of point displacement away from a sample, and the clearance is 1-Lipschitz in
the displacement of the links' points, so

    ``true minimum  >=  min(sample clearances) - tolerance / 2  =  clearance``

and, the samples being configurations of the motion,
``clearance <= true minimum <= clearance + tolerance / 2``.

Examples
--------
>>> from scara_lib import load_robot, load_scene, plan
>>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
>>> check = verify_motion(robot, scene, plan(robot, scene).joints)
>>> check.safe, check.clearance > 0
(True, True)
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .. import _checks
from ..kinematics import Scara, as_robot
from .clearance import MOVING_LINKS, as_box_arrays, configuration_clearance, moving_link_segments

__all__ = ["MotionCheck", "Worst", "TIE", "verify_motion", "max_point_speed", "link_travel", "samples_needed",
           "certify_motions", "certify_segments", "certify_pairs", "MIN_TOLERANCE", "MAX_SAMPLES", "CHUNK"]

#: configurations evaluated per chunk: bounds memory whatever the path length
#: and the tolerance
CHUNK = 200_000
#: the smallest tolerance (metres) a motion is sampled at: one micrometre, far below
#: any model error, and far above the rounding of the distances (about 1e-16 m)
MIN_TOLERANCE = 1e-6
#: the most configurations one check may sample (about a minute of work); a finer
#: tolerance, or a motion that turns a joint through many revolutions, is refused
#: with a message instead of running for hours
MAX_SAMPLES = 50_000_000


def check_tolerance(tolerance, name: str = "tolerance") -> float:
    """A sampling tolerance in metres: a finite number of at least :data:`MIN_TOLERANCE`."""
    t = _checks.real(tolerance, name, positive=True, unit="metres")    # InputError: not a number
    if t < MIN_TOLERANCE:
        raise ValueError(f"{name} = {t!r} m is below the smallest tolerance, MIN_TOLERANCE = "
                                 f"{MIN_TOLERANCE} m (a micrometre)")
    return t


def max_point_speed(robot: Scara) -> tuple[float, float]:
    """Lever arms (R1, R2) bounding how fast a point of a moving link moves.

    A point of a moving link at distance ``ρ0`` from the z0 axis and ``ρ2``
    from the joint-2 axis moves, for joint rates (θ1', θ2', d'), at speed at
    most ``|θ1'| ρ0 + |θ2'| ρ2 + |d'|`` (the velocities of the three joints
    add up; θ2 does not move link 1, d moves only the quill, so this is an
    upper bound for every link).

    Returns
    -------
    R1 : float
        ``max ρ0`` over the capsules of links 1-3 (metres): for a link in
        frame ``k`` it is ``o_k + max(|p0_xy|, |p1_xy|) + radius``, with the
        frame's origin at most ``o_1 = 0``, ``o_2 = a``, ``o_3 = a + c``
        from the z0 axis (the capsule's points are within ``radius`` of its
        axis, whose points are no farther out than its ends).
    R2 : float
        ``max ρ2`` over the capsules of link 2 and the quill: the same with
        ``o_2 = 0``, ``o_3 = c`` from the joint-2 axis.

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> R1, R2 = max_point_speed(load_robot("cobra600"))   # a + c + link 2's radius, c + 0.05
    >>> round(R1, 6), round(R2, 6)
    (0.65, 0.325)
    """
    origin0 = {1: 0.0, 2: robot.a, 3: robot.a + robot.c}
    origin2 = {2: 0.0, 3: robot.c}
    R1 = R2 = 0.0
    for name in MOVING_LINKS:
        cap = robot.links[name]
        if cap.frame not in origin0:
            raise ValueError(f"link {name!r} is in frame {cap.frame}; a moving link is in frame 1, 2 or 3")
        arm = max(math.hypot(*cap.p0[:2]), math.hypot(*cap.p1[:2])) + cap.radius
        R1 = max(R1, origin0[cap.frame] + arm)
        if cap.frame in origin2:
            R2 = max(R2, origin2[cap.frame] + arm)
    return R1, R2


def link_travel(robot: Scara, q_a, q_b) -> np.ndarray:
    """The largest speed of a point of a moving link's axis along straight joint
    motions ``q_a -> q_b``, in metres per unit of the motion's ``s``: between
    ``s`` and ``s'`` no such point travels farther than this times ``|s' - s|``
    (the bound the certifiers use between two samples).

    A link's clearance is its axis segment's signed distance to the boxes minus
    its radius, a constant, so it changes no faster than the axis's points move.
    Along the motion the joints turn at constant rates ``(Δθ1, Δθ2, Δd)`` per
    unit of ``s``.  A point of link 1 at ``ρ`` from the z0 axis moves at
    ``|Δθ1| ρ``.  A point of link 2 or of the quill sits at a vector ``u``
    (length ``ρ``) from the elbow, which is at ``e`` (length ``a``) from the z0
    axis; ``e`` turns at ``Δθ1`` and ``u`` at the link's own rate ``Δθ1 + Δθ2``,
    and the angle between them is ``θ2 + φ`` (``φ``: the point's angle seen from
    the elbow when θ2 = 0).  Its horizontal speed is therefore

        ``|v|² = Δθ1² a² + (Δθ1 + Δθ2)² ρ² + 2 Δθ1 (Δθ1 + Δθ2) a ρ cos(θ2 + φ)``

    (plus ``Δd²`` for the quill, which moves along z), largest where the cosine
    is, over the range of θ2 the motion sweeps.  The speed is a convex function
    of the point, so over an axis segment it is largest at one of its two ends:
    the bound is the largest of these ends' speeds, the motion's own maximum
    (up to rounding).  It is never more than :func:`max_point_speed`'s
    ``|Δθ1| R1 + |Δθ2| R2 + |Δd|``, which sets the number of samples
    (:func:`samples_needed`; that sum adds the speeds as if every arm pointed
    the same way and counts the radii), and mostly less than half of it: a
    median of 0.4 on the diagonal moves the safe A* certifies at 2 cm cells on
    the bundled Cobra scenes.  A smaller bound settles more gaps between samples
    without evaluating them (:func:`certify_motions`); the samples, and so the
    verdicts, stay the same.

    Parameters
    ----------
    robot : Scara
    q_a, q_b : array_like, shape (..., 3)
        The motions' ends (θ1, θ2, d), radians and metres (broadcast together).

    Returns
    -------
    ndarray of float, shape (...)
        Metres.

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> robot = load_robot("cobra600")       # a = 0.325, link 2's axis 0.275 long, the quill at its end
    >>> R1, R2 = max_point_speed(robot)
    >>> round(0.1 * R1 + 0.1 * R2, 6)         # the bound that sets the samples, θ1 and θ2 by 0.1 rad
    0.0975
    >>> # stretched (θ2 = 0), the arm turns as one: its tip, at a + c = 0.6 m, moves 0.1 · 0.6
    >>> round(float(link_travel(robot, [0.0, 0.0, 0.0], [0.1, 0.0, 0.0])), 6)
    0.06
    >>> # θ2 = 90°, θ1 and θ2 turning opposite ways: link 2 translates, its points by 0.1 · a
    >>> round(float(link_travel(robot, [0.0, 1.5707963, 0.0], [0.1, 1.4707963, 0.0])), 6)
    0.0325
    """
    as_robot(robot)
    q_a, q_b = (_checks.float_array(q, name) for q, name in ((q_a, "q_a"), (q_b, "q_b")))
    if q_a.shape[-1:] != (3,) or q_b.shape[-1:] != (3,):
        raise _checks.InputError(f"q_a and q_b must be joint rows (θ1, θ2, d), shape (..., 3), "
                                 f"got {q_a.shape} and {q_b.shape}")
    try:
        np.broadcast_shapes(q_a.shape, q_b.shape)
    except ValueError:
        raise _checks.InputError(f"q_a and q_b must broadcast together, got {q_a.shape} and {q_b.shape}") from None
    return _link_travel(robot, q_a, q_b)


def _link_travel(robot: Scara, q_a, q_b) -> np.ndarray:
    """:func:`link_travel` of checked float arrays (motion by motion, on the certifiers' hot path)."""
    q_a, q_b = np.broadcast_arrays(q_a, q_b)
    w1, w2, wd = np.moveaxis(q_b - q_a, -1, 0)
    w12 = w1 + w2
    g = w1 * w12
    up = g >= 0                                  # the speed rises with the cosine: its largest value counts
    extreme = np.where(up, 1.0, -1.0)            # the cosine's extreme to look for,
    shift = np.where(up, 0.0, math.pi)           # at a multiple of 2π past this
    lo2, hi2 = np.minimum(q_a[..., 1], q_b[..., 1]), np.maximum(q_a[..., 1], q_b[..., 1])
    a, rho1, ends = _axis_geometry(robot)
    out = np.abs(w1) * rho1                                                          # link 1's axis
    base = w1 * w1 * (a * a)                                                         # the elbow's speed²
    with np.errstate(invalid="ignore"):          # joints not finite: the bound is not either
        for rho, phi, with_d in ends:
            v2 = base
            if rho > 0:
                lo, hi = lo2 + phi, hi2 + phi
                c_lo, c_hi = np.cos(lo), np.cos(hi)
                cos = np.where(up, np.maximum(c_lo, c_hi), np.minimum(c_lo, c_hi))
                # that extreme where the range swept holds it
                inside = np.floor((hi - shift) / (2 * math.pi)) >= np.ceil((lo - shift) / (2 * math.pi))
                cos = np.where(inside, extreme, cos)
                v2 = np.maximum(base + w12 * w12 * (rho * rho) + (2 * a * rho) * g * cos, 0.0)
            if with_d:
                v2 = v2 + wd * wd
            out = np.maximum(out, np.sqrt(v2))
    return out


_AXES: dict = {}                                 # _axis_geometry's, per robot geometry


def _axis_geometry(robot: Scara):
    """``(a, ρ1, ends)`` of :func:`link_travel`, read from the robot's own transforms at
    θ1 = θ2 = d = 0 (once per robot): the elbow's distance from the z0 axis; the
    farthest end of link 1's axis from it; for the ends of the other moving links'
    axes, ``(ρ, φ, with_d)`` each once: the distance from the joint-2 axis, the angle
    from the elbow's direction, and whether d moves it (the quill)."""
    caps = tuple(robot.links[name] for name in MOVING_LINKS)
    key = (robot.a, robot.b, robot.c, robot.e, caps)
    if key in _AXES:
        return _AXES[key]
    base = robot.frame(1, 0.0, 0.0, 0.0)[:2, 3]
    elbow = robot.frame(2, 0.0, 0.0, 0.0)[:2, 3]
    u = elbow - base
    rho1, ends = 0.0, {}
    for cap, (p0, p1, _) in zip(caps, moving_link_segments(robot, 0.0, 0.0, 0.0).values()):
        for p in (p0, p1):
            x = p[:2] - (base if cap.frame == 1 else elbow)
            rho = float(math.hypot(*x))
            if cap.frame == 1:
                rho1 = max(rho1, rho)
                continue
            phi = float(math.atan2(u[0] * x[1] - u[1] * x[0], u @ x)) if rho > 0 else 0.0
            ends[rho, phi] = ends.get((rho, phi), False) or cap.frame == 3
    if len(_AXES) >= 64:                         # a few robots in practice; never unbounded
        _AXES.clear()
    out = _AXES[key] = (float(math.hypot(*u)), rho1, tuple((r, f, d) for (r, f), d in ends.items()))
    return out


def _sample_counts(robot, q_a, q_b, tolerance):
    """``(move, n)``: the largest displacement of a link point along each segment and its step
    count as floats, unchecked (:func:`samples_needed` checks the total)."""
    R1, R2 = max_point_speed(robot)
    dq = np.abs(np.asarray(q_b, dtype=float) - np.asarray(q_a, dtype=float))
    move = dq[..., 0] * R1 + dq[..., 1] * R2 + dq[..., 2]
    # (rounding of move / tolerance can leave move / n above tolerance by one
    # ulp, 1e-16 relative: far below anything the bound resolves)
    return move, np.maximum(np.ceil(move / tolerance), 1.0)


def samples_needed(robot: Scara, q_a, q_b, tolerance: float) -> np.ndarray:
    """Steps per segment so that no link point moves more than ``tolerance`` per step.

    Parameters
    ----------
    robot : Scara
    q_a, q_b : array_like, shape (..., 3)
        Segment ends (θ1, θ2, d), radians and metres.
    tolerance : float
        Largest displacement of a link point between samples, metres
        (at least :data:`MIN_TOLERANCE`).

    Returns
    -------
    ndarray of int64, shape (...)
        ``n >= 1`` with ``(|Δθ1| R1 + |Δθ2| R2 + |Δd|) / n <= tolerance``; a
        segment is sampled at ``s = 0, 1/n, ..., 1`` (``n + 1`` configurations).

    Raises
    ------
    ValueError
        If the segments together need more than :data:`MAX_SAMPLES` samples (the
        count is computed in floating point first, so it can never overflow).

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> robot = load_robot("cobra600")
    >>> samples_needed(robot, [[0, 0, 0], [0, 0, 0]], [[0.01, 0, 0], [0, 0, 0]], 5e-4).tolist()
    [13, 1]
    """
    tolerance = check_tolerance(tolerance)
    move, n = _sample_counts(robot, q_a, q_b, tolerance)
    total = float(np.sum(n)) if n.size else 0.0
    if not math.isfinite(total) or total > MAX_SAMPLES:
        worst = int(np.argmax(n)) if n.ndim else 0
        raise ValueError(
            f"the motion needs {total:.3g} samples at tolerance = {tolerance:g} m, more than MAX_SAMPLES = "
            f"{MAX_SAMPLES:.0e} (segment {worst} moves a link point by up to {float(np.ravel(move)[worst]):.3g} m); "
            "use a larger tolerance, or check the joint values")
    return n.astype(np.int64)


def mm_text(metres: float) -> str:
    """Millimetres, with enough digits that a small penetration does not read 0.0."""
    mm = metres * 1e3
    return f"{mm:.1f}" if abs(mm) >= 1 else f"{mm:.2g}"


#: metres: samples whose clearances differ by less than this are a tie (rounding differs from
#: machine to machine by ~1e-16 m; a tie is broken by the rule of :class:`Worst`, not by noise)
TIE = 1e-9


class Worst(NamedTuple):
    """Where the smallest sampled clearance of a motion is.

    ``segment`` i (the motion from waypoint i to i + 1; 0 for a single
    waypoint), ``fraction`` s in [0, 1] along it, ``link`` and ``obstacle``
    names, ``obstacle_index``, ``configuration`` (θ1, θ2, d) and the
    ``clearance`` there (metres, exact at that configuration: a negative value
    is a real penetration of at least that depth).

    Ties are broken by an explicit rule: of the samples within :data:`TIE` of the
    smallest clearance, the first along the motion.  ``last_waypoint`` is the end of
    the run of consecutive waypoints tied with it when the worst sample is a
    waypoint (a link sliding along a face), else equal to it.
    """

    segment: int
    fraction: float
    link: str
    obstacle: str
    obstacle_index: int
    configuration: tuple[float, float, float]
    clearance: float
    last_waypoint: int | None = None

    @property
    def where(self) -> str:
        """``"waypoint 63"``, ``"waypoints 66-71"`` or ``"40% of the way from waypoint 63 to 64"``."""
        if self.fraction in (0, 1):
            first = self.segment + (1 if self.fraction == 1 else 0)
            last = first if self.last_waypoint is None else self.last_waypoint
            return f"waypoint {first}" if last == first else f"waypoints {first}-{last}"
        return f"{self.fraction:.0%} of the way from waypoint {self.segment} to {self.segment + 1}"


@dataclass(frozen=True, eq=False)
class MotionCheck(_checks.ArrayEq):
    """The result of :func:`verify_motion`.

    Attributes
    ----------
    clearance : float
        Certified lower bound of the clearance over the whole executed motion,
        metres: ``min(sample clearances) - tolerance / 2`` (module docstring);
        ``+inf`` without obstacles.
    safe : bool
        ``clearance >= 0`` and every waypoint within the joint limits (then
        the whole motion is: the limits are intervals and the motion
        interpolates linearly).
    within_limits : bool
        Every waypoint within the joint limits.
    limit_violations : tuple of int
        Waypoints outside the joint limits.
    worst : Worst or None
        The sample with the smallest clearance (None without obstacles).
    segment_clearance : ndarray, shape (N - 1,)
        Certified clearance of each segment (same bound, per segment).
    waypoint_clearance : ndarray, shape (N,)
        Exact clearance at each waypoint.
    samples : int
        Configurations evaluated.
    tolerance : float
        The displacement between samples, metres.
    """

    clearance: float
    safe: bool
    within_limits: bool
    limit_violations: tuple[int, ...]
    worst: Worst | None
    segment_clearance: np.ndarray
    waypoint_clearance: np.ndarray
    samples: int
    tolerance: float

    def __post_init__(self):
        for a in (self.segment_clearance, self.waypoint_clearance):
            a.setflags(write=False)

    def __setstate__(self, state):          # unpickled arrays come back writable: freeze them again
        self.__dict__.update(state)
        self.__post_init__()

    def describe(self) -> str:
        """One line, e.g. ``collides: link2 10.2 mm into 'blue post' at waypoint 63``."""
        limits = ("" if self.within_limits else
                  f"; outside the joint limits at waypoint(s) {list(self.limit_violations)[:5]}")
        w = self.worst
        if w is None:
            return ("clear: no obstacles" if self.within_limits else "unsafe: no obstacles") + limits
        if w.clearance < 0:
            return f"collides: {w.link} {mm_text(-w.clearance)} mm into {w.obstacle!r} at {w.where}" + limits
        if self.clearance < 0:
            return (f"not certified: sampled minimum {mm_text(w.clearance)} mm ({w.link} to {w.obstacle!r} at "
                    f"{w.where}) but the bound is {mm_text(self.clearance)} mm; lower the tolerance") + limits
        head = "clear" if self.within_limits else "unsafe"
        return f"{head}: {mm_text(self.clearance)} mm ({w.link} to {w.obstacle!r} at {w.where})" + limits


def verify_motion(robot: Scara, boxes, joints, *, tolerance: float = 5e-4) -> MotionCheck:
    """Certified clearance of a path's executed motion (module docstring).

    Parameters
    ----------
    robot : Scara
    boxes : Scene, sequence of Box or BoxArrays
        The obstacles (a Scene's ``.obstacles``).
    joints : array_like, shape (N, 3)
        Waypoints (θ1, θ2, d), radians and metres, N >= 1 (e.g.
        :attr:`scara_lib.planners.PathResult.joints`).
    tolerance : float, keyword-only
        Largest displacement of a link point between two samples, metres
        (at least :data:`MIN_TOLERANCE`); the bound returned is within
        ``tolerance / 2`` of the true minimum.

    Returns
    -------
    MotionCheck

    Raises
    ------
    ValueError
        ``joints`` not an (N, 3) array of finite numbers, ``tolerance`` not a
        number of at least :data:`MIN_TOLERANCE`, a motion that needs more than
        :data:`MAX_SAMPLES` samples, or obstacles that are not boxes.

    Examples
    --------
    >>> from scara_lib import load_robot, Box
    >>> robot = load_robot("cobra600")
    >>> wall = Box((0.62, -0.5, 0.0), (0.7, 0.5, 0.6), "wall")   # 20 mm beyond full reach (0.6 m)
    >>> check = verify_motion(robot, [wall], [[-0.5, 0.0, 0.0], [0.5, 0.0, 0.0]])  # stretched swing
    >>> check.describe()                                          # link 2's radius is 50 mm
    "collides: link2 30.0 mm into 'wall' at 50% of the way from waypoint 0 to 1"
    >>> check.safe, check.samples
    (False, 1301)
    """
    as_robot(robot)
    q = _checks.joints(joints)
    tolerance = check_tolerance(tolerance)
    boxes = as_box_arrays(boxes)
    ok = robot.joints_within_limits(q[:, 0], q[:, 1], q[:, 2])
    violations = tuple(int(i) for i in np.flatnonzero(~ok))
    N = len(q)
    if N > 1:
        steps = samples_needed(robot, q[:-1], q[1:], tolerance)     # (N - 1,)
    else:
        steps = np.zeros(0, dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(steps)])               # first sample of each segment
    total = int(starts[-1]) + 1                                     # + the last waypoint
    seg_min = np.full(N - 1, np.inf)
    wp = np.full(N, np.inf)
    best = (np.inf, None)
    for s0 in range(0, total, CHUNK):
        k = np.arange(s0, min(s0 + CHUNK, total))
        # sample k is step j of segment i; the very last one is waypoint N - 1
        i = np.minimum(np.searchsorted(starts, k, side="right") - 1, max(N - 2, 0))
        j = k - starts[i]
        if N > 1:
            s = j / steps[i]
            cfg = q[i] + s[:, None] * (q[i + 1] - q[i])
            cfg[j == steps[i]] = q[-1]                              # exact end, no rounding
        else:
            s, cfg = np.zeros(len(k)), q[[0] * len(k)]
        cc = configuration_clearance(robot, boxes, cfg[:, 0], cfg[:, 1], cfg[:, 2])
        c = cc.clearance
        # waypoints: step 0 of each segment and the final sample
        at_wp = j == 0
        wp[i[at_wp]] = c[at_wp]
        if N == 1 or k[-1] == total - 1:
            wp[-1] = c[-1]
        if N > 1:
            # samples come sorted by segment: one reduceat per chunk
            cuts = np.flatnonzero(np.r_[True, i[1:] != i[:-1]])
            np.minimum.at(seg_min, i[cuts], np.minimum.reduceat(c, cuts))
        # the first sample (along the motion) within TIE of the smallest so far: an explicit tie rule
        lowest = float(c.min())
        if lowest < best[0] - TIE or best[1] is None:
            m = int(np.flatnonzero(c <= lowest + TIE)[0])
            best = (lowest, (int(i[m]), float(s[m]), int(cc.link[m]), int(cc.box[m]), cfg[m]))
        elif lowest < best[0]:
            best = (lowest, best[1])
    if N > 1:
        # a segment's last step ends at the next waypoint, a sample of the next segment
        seg_min = np.minimum(seg_min, wp[1:])
    half = tolerance / 2
    value, info = best
    if info is None or not np.isfinite(value):                      # no obstacles
        worst, clearance = None, math.inf
    else:
        seg, frac, li, bi, cfg = info
        last = None
        if frac in (0.0, 1.0):                                      # a waypoint: the run of waypoints tied with it
            first = seg + (1 if frac == 1.0 else 0)
            last = first
            while last + 1 < N and wp[last + 1] <= value + TIE:
                last += 1
        worst = Worst(seg, frac, MOVING_LINKS[li], boxes.names[bi], bi, tuple(float(v) for v in cfg), value, last)
        clearance = value - half
    seg_clear = seg_min - half
    return MotionCheck(clearance=clearance, safe=bool(clearance >= 0 and not violations),
                       within_limits=not violations, limit_violations=violations, worst=worst,
                       segment_clearance=seg_clear, waypoint_clearance=wp, samples=total,
                       tolerance=tolerance)


# ---------------------------------------------------------------- certifying straight motions
def certify_motions(evaluate, n: np.ndarray, delta: np.ndarray, low: np.ndarray, threshold: float, *,
                    need: np.ndarray | None = None, width: int = 1, reduced: bool = False,
                    per_motion: int = 0, ends=None) -> np.ndarray:
    """Which straight joint motions keep every one of :func:`verify_motion`'s samples ``>= threshold``.

    The one certifier of the library: the safe masks of the dual grid and of the
    joint grid, the lazy checks of the metric search and the shortcuts of
    :func:`scara_lib.shortcut` all decide a motion with it, so they all give
    :func:`verify_motion`'s verdict.  Motion ``e`` is sampled by ``verify_motion`` at
    ``s = j / n[e]``, ``j = 0 .. n[e]``.  Coarse to fine, ``m = 4, 16, 64, ...``, the
    samples ``j = rint(i n / m)`` (a subset of those) are evaluated; a motion is

    - **refused** as soon as one of them is below ``threshold`` (it is one of
      verify_motion's samples);
    - **accepted** as soon as ``min - delta · (largest gap) / (2 n) >= threshold``
      (every point moves at most ``delta`` over the motion, so no sample between
      two evaluated ones is lower than that), or when all have been seen.

    With one value per motion and sample (no trailing axes, not ``reduced``) the
    gaps are bounded one by one instead, from the values at their own two ends,
    and only the gaps not yet settled are halved (:func:`_certify_by_gaps`): the
    same verdicts from fewer samples.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(e, s)`` -> clearances ``(len(e), m, *T)`` of motions ``e`` (int
        array) at fractions ``s`` (len(e), m).
    n : ndarray of int, (E,)
        :func:`samples_needed` of each motion.
    delta : ndarray, (E,)
        The largest displacement of a link point over each motion, metres
        (:func:`link_travel`; any upper bound gives the same verdicts, a
        tighter one from fewer samples).
    low : ndarray, (E, *T)
        The smaller clearance of each motion's two ends (samples ``j = 0`` and ``n``).
    threshold : float
        ``margin + tolerance / 2``: verify_motion certifies ``margin`` exactly when
        every sample is at least this.
    need : ndarray of bool, (E, *T), optional
        The entries to decide (default: all); the others come back False.
    width : int
        Values ``evaluate`` holds per motion and sample (``prod(T)`` times its own
        inner loop), to size the chunks (memory stays bounded).
    reduced : bool
        ``evaluate(e, s)`` returns the minimum over the samples already, shape
        ``(len(e), *T)``: only the minimum is used, and an evaluator that can
        take it before the trailing axes are formed saves their product with
        the samples (the quill's layers, :mod:`scara_lib.collision.swept`).
    per_motion : int
        Values ``evaluate`` holds per motion whatever the number of samples
        (with ``reduced``), to size the chunks.
    ends : (ndarray (E,), ndarray (E,)), optional
        The clearances at the two ends (samples ``j = 0`` and ``n``; ``low`` is their
        minimum): with one value per motion and sample, each gap is bounded from its
        own two ends (below).

    Returns
    -------
    ndarray of bool, (E, *T)
    """
    n = np.asarray(n, dtype=np.int64)
    delta = np.asarray(delta, dtype=float)
    low = np.asarray(low, dtype=float)
    need = np.ones(low.shape, dtype=bool) if need is None else np.array(need, dtype=bool)
    need &= low >= threshold                               # an end below it is a sample below it
    trailing = low.shape[1:]
    # the whole motion as one gap first: no sample is below min(ends) - delta / 2
    ok = need & (low - delta.reshape((-1,) + (1,) * len(trailing)) / 2 >= threshold)
    need &= ~ok
    if not reduced and not trailing:
        first, last = (low, low) if ends is None else (np.asarray(ends[0], float), np.asarray(ends[1], float))
        ok[need] = _certify_by_gaps(evaluate, np.flatnonzero(need), n, delta, first, last, threshold,
                                    rows=max(1, CHUNK // max(1, width)))
        return ok
    todo = np.flatnonzero(need.reshape(len(n), -1).any(axis=1))
    m = 4
    while todo.size:
        nt = n[todo]
        full = m >= nt
        i = np.arange(1, m)
        j = np.clip(np.rint(i[None, :] * nt[:, None] / m).astype(np.int64), 1, np.maximum(nt - 1, 1)[:, None])
        inner = nt > 1                                      # a single step has no inner sample
        cmin = low[todo].copy()
        rows = max(1, CHUNK // ((m - 1) * max(1, width) + max(0, per_motion)))
        for b in range(0, todo.size, rows):
            sl = slice(b, b + rows)
            cl = evaluate(todo[sl], j[sl] / nt[sl, None])
            if not reduced:
                cl = cl.min(axis=1)
            cl = np.where(inner[sl].reshape((-1,) + (1,) * len(trailing)), cl, np.inf)
            cmin[sl] = np.minimum(cmin[sl], cl)
        gaps = np.diff(np.concatenate([np.zeros((todo.size, 1), np.int64), j, nt[:, None]], axis=1), axis=1)
        slack = (delta[todo] * gaps.max(axis=1) / (2 * nt)).reshape((-1,) + (1,) * len(trailing))
        nd = need[todo]
        refused = nd & (cmin < threshold)
        accepted = nd & ~refused & (full.reshape((-1,) + (1,) * len(trailing)) | (cmin - slack >= threshold))
        ok[todo] |= accepted
        need[todo] = nd & ~refused & ~accepted
        todo = todo[need[todo].reshape(todo.size, -1).any(axis=1)]
        m *= 4
    return ok


#: the slack of the gap bound, in units of the sizes it adds (a few ulps of float64)
_ULPS = 8 * np.finfo(float).eps


def _certify_by_gaps(evaluate, idx, n, delta, first, last, threshold, rows=CHUNK) -> np.ndarray:
    """:func:`certify_motions` of motions ``idx`` (one value per motion and sample), by bisection.

    Each motion starts as one gap between its two ends (values ``first``, ``last``).
    A gap ``[j_l, j_r]`` with values ``c_l, c_r`` is **settled** when it holds no
    inner sample, or when ``(c_l + c_r - delta (j_r - j_l) / n) / 2 >= threshold``:
    each point moves at most ``delta (j_r - j_l) / n`` over it, so no sample between
    its ends is lower (a bound at least as high as the coarse-to-fine one's, which
    takes the lower end for both).  An unsettled gap is cut at its middle sample;
    only the unsettled halves are cut again, so a motion that passes near an
    obstacle over a short stretch is sampled finely there only.  A motion is
    refused at its first sample below ``threshold`` and accepted when every gap is
    settled: ``verify_motion``'s verdict either way (the bound is taken a few ulps
    short, so that its own rounding never settles a gap whose lowest sample is a
    rounding below ``threshold``).  ``rows``: motions per call of ``evaluate``.
    Returns (len(idx),) bool."""
    refused = np.zeros(len(n), dtype=bool)
    ge = idx.astype(np.int64)                                   # the gaps: motion, ends, values
    gl, gr = np.zeros(len(ge), dtype=np.int64), n[ge].astype(np.int64)
    cl, cr = first[ge], last[ge]
    while ge.size:
        step = delta[ge] * (gr - gl) / n[ge]
        # (infinite clearances, no obstacle at all, never come here: certify_motions accepts them first)
        bound = (cl + cr - step) / 2 - _ULPS * (np.abs(cl) + np.abs(cr) + step)
        open_ = (gr - gl >= 2) & (bound < threshold) & ~refused[ge]
        ge, gl, gr, cl, cr = ge[open_], gl[open_], gr[open_], cl[open_], cr[open_]
        if not ge.size:
            break
        mid = (gl + gr) // 2
        cm = np.empty(len(ge))
        for b in range(0, ge.size, rows):
            sl = slice(b, b + rows)
            cm[sl] = evaluate(ge[sl], (mid[sl] / n[ge[sl]])[:, None])[:, 0]
        refused[ge[cm < threshold]] = True
        ge, gl, gr = np.r_[ge, ge], np.r_[gl, mid], np.r_[mid, gr]
        cl, cr = np.r_[cl, cm], np.r_[cm, cr]
    return ~refused[idx]


def certify_segments(robot: Scara, boxes, q_from, q_to, *, margin: float = 0.0, tolerance: float = 5e-4,
                     clearance_from=None, clearance_to=None) -> np.ndarray:
    """Which straight joint-space motions ``q_from -> q_to[m]`` keep ``margin``, as
    :func:`verify_motion` decides them.

    The verdict of motion ``m`` is exactly ``verify_motion(robot, boxes, [q_from, q_to[m]],
    tolerance=tolerance).clearance >= margin``, reached with :func:`certify_motions`
    (without evaluating every sample where a bound already decides).

    Parameters
    ----------
    robot : Scara
    boxes : Scene, sequence of Box or BoxArrays
    q_from : (3,) array_like
    q_to : (M, 3) array_like
    margin, tolerance : float
        Metres.
    clearance_from : float, optional
    clearance_to : (M,) array_like, optional
        The exact clearances of the ends, if known (computed otherwise).

    Returns
    -------
    ndarray of bool, (M,)

    Examples
    --------
    >>> from scara_lib import load_robot, Box
    >>> robot = load_robot("cobra600")
    >>> wall = Box((0.62, -0.5, 0.0), (0.7, 0.5, 0.6), "wall")
    >>> certify_segments(robot, [wall], [-0.5, 0.0, 0.0], [[0.5, 0.0, 0.0], [-0.5, 1.0, 0.0]]).tolist()
    [False, True]
    """
    as_robot(robot)
    B = as_box_arrays(boxes)
    q_a = np.array(_checks.vector(q_from, "q_from", 3, what="numbers (θ1, θ2 in radians, d in metres)"))
    q_b = _checks.joints(q_to, "q_to", min_rows=0)
    margin = _checks.real(margin, "margin", unit="metres")
    tolerance = check_tolerance(tolerance)
    M = len(q_b)
    if M == 0:
        return np.zeros(0, dtype=bool)
    if clearance_from is None:
        clearance_from = float(configuration_clearance(robot, B, *q_a).clearance)
    else:
        clearance_from = _checks.real(clearance_from, "clearance_from", finite=False)
    if clearance_to is None:
        clearance_to = configuration_clearance(robot, B, *q_b.T).clearance
    else:
        clearance_to = _checks.float_array(clearance_to, "clearance_to")
        if clearance_to.shape != (M,):
            raise _checks.InputError(f"clearance_to must have one value per motion, shape ({M},), "
                                     f"got {clearance_to.shape}")
    return _certify(robot, B, q_a, q_b, clearance_from, clearance_to, margin, tolerance)


def _certify(robot, B, q_a, q_b, clearance_from, clearance_to, margin, tolerance):
    """The verdicts of motions ``q_a -> q_b``, checked arguments: ``q_a`` (3,) (one start for
    all) or (M, 3) (one each), ``q_b`` (M, 3), the ends' clearances (M,) or scalars."""
    delta = _link_travel(robot, q_a, q_b)
    one = q_a.ndim == 1

    def evaluate(e, s):
        a = q_a if one else q_a[e][:, None, :]
        cfg = a + s[..., None] * (q_b[e] - (q_a if one else q_a[e]))[:, None, :]
        return configuration_clearance(robot, B, cfg[..., 0], cfg[..., 1], cfg[..., 2]).clearance

    c_a, c_b = np.broadcast_arrays(np.asarray(clearance_from, float), np.asarray(clearance_to, float))
    return certify_motions(evaluate, samples_needed(robot, np.broadcast_to(q_a, q_b.shape), q_b, tolerance), delta,
                           np.minimum(c_a, c_b), margin + tolerance / 2, ends=(c_a, c_b))


def certify_pairs(robot: Scara, boxes, q_from, q_to, clearance_from, clearance_to, *, margin: float = 0.0,
                  tolerance: float = 5e-4) -> np.ndarray:
    """Which straight joint-space motions ``q_from[m] -> q_to[m]`` keep ``margin``:
    :func:`certify_segments` with a start of its own for each motion, the same verdicts
    (the same arithmetic, motion by motion), decided in one batch.

    Parameters
    ----------
    robot : Scara
    boxes : Scene, sequence of Box or BoxArrays
    q_from, q_to : (M, 3) array_like
    clearance_from, clearance_to : (M,) array_like
        The exact clearances of the ends (:func:`configuration_clearance`).
    margin, tolerance : float
        Metres.

    Returns
    -------
    ndarray of bool, (M,)

    Examples
    --------
    >>> import numpy as np
    >>> from scara_lib import load_robot, Box
    >>> from scara_lib.collision import configuration_clearance
    >>> robot = load_robot("cobra600")
    >>> wall = Box((0.62, -0.5, 0.0), (0.7, 0.5, 0.6), "wall")
    >>> qa, qb = np.array([[-0.5, 0.0, 0.0], [-0.5, 0.0, 0.0]]), np.array([[0.5, 0.0, 0.0], [-0.5, 1.0, 0.0]])
    >>> cl = lambda q: configuration_clearance(robot, [wall], *q.T).clearance
    >>> certify_pairs(robot, [wall], qa, qb, cl(qa), cl(qb)).tolist()
    [False, True]
    """
    as_robot(robot)
    B = as_box_arrays(boxes)
    q_a = _checks.joints(q_from, "q_from", min_rows=0)
    q_b = _checks.joints(q_to, "q_to", min_rows=0)
    if q_a.shape != q_b.shape:
        raise _checks.InputError(f"q_from and q_to must have the same shape (M, 3), got {q_a.shape} and {q_b.shape}")
    margin = _checks.real(margin, "margin", unit="metres")
    tolerance = check_tolerance(tolerance)
    M = len(q_b)
    ends = []
    for name, v in (("clearance_from", clearance_from), ("clearance_to", clearance_to)):
        v = _checks.float_array(v, name)
        if v.shape != (M,):
            raise _checks.InputError(f"{name} must have one value per motion, shape ({M},), got {v.shape}")
        ends.append(v)
    if M == 0:
        return np.zeros(0, dtype=bool)
    # samples_needed refuses a batch over MAX_SAMPLES in total: cut the batch greedily into runs
    # that stay within it (a single motion over it still raises)
    cs = np.cumsum(_sample_counts(robot, q_a, q_b, tolerance)[1])
    out = np.zeros(M, dtype=bool)
    lo = 0
    while lo < M:
        done = int(cs[lo - 1]) if lo else 0
        hi = max(lo + 1, int(np.searchsorted(cs, done + MAX_SAMPLES, side="right")))
        out[lo:hi] = _certify(robot, B, q_a[lo:hi], q_b[lo:hi], ends[0][lo:hi], ends[1][lo:hi], margin, tolerance)
        lo = hi
    return out
