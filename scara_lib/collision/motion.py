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

from ..kinematics import Scara, as_robot
from .clearance import MOVING_LINKS, as_box_arrays, configuration_clearance

__all__ = ["MotionCheck", "Worst", "verify_motion", "max_point_speed", "samples_needed", "CHUNK"]

#: configurations evaluated per chunk: bounds memory whatever the path length
#: and the tolerance
CHUNK = 200_000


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


def samples_needed(robot: Scara, q_a, q_b, tolerance: float) -> np.ndarray:
    """Steps per segment so that no link point moves more than ``tolerance`` per step.

    Parameters
    ----------
    robot : Scara
    q_a, q_b : array_like, shape (..., 3)
        Segment ends (θ1, θ2, d), radians and metres.
    tolerance : float
        Largest displacement of a link point between samples, metres.

    Returns
    -------
    ndarray of int64, shape (...)
        ``n >= 1`` with ``(|Δθ1| R1 + |Δθ2| R2 + |Δd|) / n <= tolerance``; a
        segment is sampled at ``s = 0, 1/n, ..., 1`` (``n + 1`` configurations).

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> robot = load_robot("cobra600")
    >>> samples_needed(robot, [[0, 0, 0], [0, 0, 0]], [[0.01, 0, 0], [0, 0, 0]], 5e-4).tolist()
    [13, 1]
    """
    R1, R2 = max_point_speed(robot)
    dq = np.abs(np.asarray(q_b, dtype=float) - np.asarray(q_a, dtype=float))
    move = dq[..., 0] * R1 + dq[..., 1] * R2 + dq[..., 2]
    # (rounding of move / tolerance can leave move / n above tolerance by one
    # ulp, 1e-16 relative: far below anything the bound resolves)
    n = np.ceil(move / tolerance)
    return np.maximum(n, 1).astype(np.int64)


def _mm(metres: float) -> str:
    """Millimetres, with enough digits that a small penetration does not read 0.0."""
    mm = metres * 1e3
    return f"{mm:.1f}" if abs(mm) >= 1 else f"{mm:.2g}"


class Worst(NamedTuple):
    """Where the smallest sampled clearance of a motion is.

    ``segment`` i (the motion from waypoint i to i + 1; 0 for a single
    waypoint), ``fraction`` s in [0, 1] along it, ``link`` and ``obstacle``
    names, ``obstacle_index``, ``configuration`` (θ1, θ2, d) and the
    ``clearance`` there (metres, exact at that configuration: a negative value
    is a real penetration of at least that depth).
    """

    segment: int
    fraction: float
    link: str
    obstacle: str
    obstacle_index: int
    configuration: tuple[float, float, float]
    clearance: float

    @property
    def where(self) -> str:
        """``"waypoint 63"`` or ``"40% of the way from waypoint 63 to 64"``."""
        if self.fraction == 0:
            return f"waypoint {self.segment}"
        if self.fraction == 1:
            return f"waypoint {self.segment + 1}"
        return f"{self.fraction:.0%} of the way from waypoint {self.segment} to {self.segment + 1}"


@dataclass(frozen=True)
class MotionCheck:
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

    def describe(self) -> str:
        """One line, e.g. ``collides: link2 10.2 mm into 'blue post' at waypoint 63``."""
        limits = ("" if self.within_limits else
                  f"; outside the joint limits at waypoint(s) {list(self.limit_violations)[:5]}")
        w = self.worst
        if w is None:
            return ("clear: no obstacles" if self.within_limits else "unsafe: no obstacles") + limits
        if w.clearance < 0:
            return f"collides: {w.link} {_mm(-w.clearance)} mm into {w.obstacle!r} at {w.where}" + limits
        if self.clearance < 0:
            return (f"not certified: sampled minimum {_mm(w.clearance)} mm ({w.link} to {w.obstacle!r} at "
                    f"{w.where}) but the bound is {_mm(self.clearance)} mm; lower the tolerance") + limits
        head = "clear" if self.within_limits else "unsafe"
        return f"{head}: {_mm(self.clearance)} mm ({w.link} to {w.obstacle!r} at {w.where})" + limits


def _joints_array(joints) -> np.ndarray:
    try:
        q = np.array(joints, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"joints must be an (N, 3) array of numbers (θ1, θ2, d), got {type(joints).__name__}") \
            from None
    if q.ndim != 2 or q.shape[1] != 3 or q.shape[0] < 1:
        raise ValueError(f"joints must have shape (N, 3) with N >= 1, got {q.shape}")
    if not np.all(np.isfinite(q)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(q), axis=1))[0])
        raise ValueError(f"joints must be finite; row {bad} is {q[bad].tolist()}")
    return q


def verify_motion(robot: Scara, scene_or_boxes, joints, *, tolerance: float = 5e-4) -> MotionCheck:
    """Certified clearance of a path's executed motion (module docstring).

    Parameters
    ----------
    robot : Scara
    scene_or_boxes : Scene or sequence of Box
        The obstacles (a Scene's ``.obstacles``).
    joints : array_like, shape (N, 3)
        Waypoints (θ1, θ2, d), radians and metres, N >= 1 (e.g.
        :attr:`scara_lib.planner.PlanResult.joints`).
    tolerance : float, keyword-only
        Largest displacement of a link point between two samples, metres;
        the bound returned is within ``tolerance / 2`` of the true minimum.

    Returns
    -------
    MotionCheck

    Raises
    ------
    ValueError
        ``joints`` not an (N, 3) array of finite numbers, ``tolerance`` not a
        positive number, or obstacles that are not boxes.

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
    q = _joints_array(joints)
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float, np.floating, np.integer)) \
            or not (math.isfinite(tolerance) and tolerance > 0):
        raise ValueError(f"tolerance must be a positive number of metres, got {tolerance!r}")
    tolerance = float(tolerance)
    boxes = as_box_arrays(scene_or_boxes)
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
        m = int(np.argmin(c))
        if c[m] < best[0]:
            best = (float(c[m]), (int(i[m]), float(s[m]), int(cc.link[m]), int(cc.box[m]), cfg[m]))
    if N > 1:
        # a segment's last step ends at the next waypoint, a sample of the next segment
        seg_min = np.minimum(seg_min, wp[1:])
    half = tolerance / 2
    value, info = best
    if info is None or not np.isfinite(value):                      # no obstacles
        worst, clearance = None, math.inf
    else:
        seg, frac, li, bi, cfg = info
        worst = Worst(seg, frac, MOVING_LINKS[li], boxes.names[bi], bi, tuple(float(v) for v in cfg), value)
        clearance = value - half
    seg_clear = seg_min - half
    seg_clear.setflags(write=False)
    wp.setflags(write=False)
    return MotionCheck(clearance=clearance, safe=bool(clearance >= 0 and not violations),
                       within_limits=not violations, limit_violations=violations, worst=worst,
                       segment_clearance=seg_clear, waypoint_clearance=wp, samples=total,
                       tolerance=tolerance)
