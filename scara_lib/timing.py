"""Timed motion: when the arm reaches each waypoint, within its joint speed and
acceleration limits.

The planners return waypoints, not a motion in time (notebook 05 plots them
against the waypoint index).  Here every segment between two waypoints is
driven as the library's collision checks assume it is executed (a straight line
in joint space, :func:`scara_lib.verify_motion`): all three joints start and stop
together (*synchronised*), each following the same trapezoidal speed profile —
accelerate for a fraction ρ of the segment's time, cruise, decelerate for ρ —
scaled by its own displacement.  The arm stops at every waypoint (a grid path
turns corners there).

For one segment with displacements Δ_k, speed limits v_k and acceleration
limits a_k, a duration T and a ramp fraction ρ are feasible when for every joint

    |Δ_k| / ((1 - ρ) T) <= v_k        (the cruise speed)
    |Δ_k| / (ρ (1 - ρ) T²) <= a_k     (the acceleration)

:func:`time_parameterize` finds the shortest feasible T of every segment (with
the best ρ for it).  For a single joint it is the textbook rest-to-rest time,
:func:`trapezoid_time`: ``|Δ|/v + v/a`` when the joint reaches full speed
(``|Δ| >= v²/a``), else the triangular ``2·sqrt(|Δ|/a)``.

Examples
--------
>>> import numpy as np
>>> from scara_lib import load_robot
>>> robot = load_robot("cobra600")
>>> timed = time_parameterize(robot, [[0.0, 1.0, 0.05], [0.5, 1.0, 0.05]])   # θ1 moves 0.5 rad
>>> v, a = robot.velocity_limits[0], robot.acceleration_limits[0]
>>> bool(np.isclose(timed.cycle_time, trapezoid_time(0.5, v, a)))
True
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _checks
from .collision.motion import MAX_SAMPLES, check_tolerance, max_point_speed, mm_text, verify_motion
from .kinematics import Elbow, IKReason, as_robot

__all__ = ["TimedPath", "time_parameterize", "trapezoid_time", "segment_time", "joint_trajectory",
           "BlendedPath", "blend_via_points", "TrajectoryCheck", "trajectory_samples", "verify_trajectory",
           "cartesian_line", "line_deviation"]

_JOINTS = ("θ1", "θ2", "d")


def trapezoid_time(distance: float, v_max: float, a_max: float) -> float:
    """Shortest rest-to-rest time of one joint over ``distance`` (trapezoidal profile).

    Examples
    --------
    >>> trapezoid_time(1.0, 1.0, 1.0)      # reaches full speed exactly at the middle
    2.0
    >>> trapezoid_time(3.0, 1.0, 1.0)      # 1 s up, 2 s cruise, 1 s down
    4.0
    """
    d = abs(_checks.real(distance, "distance"))
    v = _checks.real(v_max, "v_max", positive=True)
    a = _checks.real(a_max, "a_max", positive=True)
    if d >= v * v / a:
        return d / v + v / a
    return 2.0 * math.sqrt(d / a)


def _best_ramp(T, D, v, a):
    """For durations T (S,), the largest feasible ramp fraction and whether T is feasible.

    D (S, 3) absolute displacements; v, a (3,)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        rho = np.minimum(0.5, np.min(1.0 - D / (T[:, None] * v), axis=1))
        need = np.max(D / (a * T[:, None] ** 2), axis=1)
    ok = (rho > 0) & (rho * (1 - rho) >= need * (1 - 1e-12))
    return rho, ok


def segment_time(delta, velocity_limits, acceleration_limits) -> tuple[np.ndarray, np.ndarray]:
    """The shortest synchronised durations and ramp fractions of segments.

    All joints of a segment start and stop together and share one ramp fraction
    ρ (the *synchronised* trapezoid: each joint accelerates for ``ρT``, cruises,
    and decelerates for ``ρT``); the shortest ``T`` for which every joint stays
    within its limits is found by bisection.  It can be longer than the slowest
    joint's own trapezoid: the joints must share ρ.

    Parameters
    ----------
    delta : array_like, (S, 3)
        Joint displacements (Δθ1, Δθ2, Δd) of each segment.
    velocity_limits, acceleration_limits : (3,)
        Positive numbers (rad/s, rad/s, m/s and rad/s², rad/s², m/s²).

    Returns
    -------
    T : ndarray (S,)
        Seconds; 0 for a segment that does not move.
    rho : ndarray (S,)
        The fraction of ``T`` spent accelerating (and the same decelerating), in (0, 0.5].
    """
    d = _checks.float_array(delta, "delta")
    if not np.all(np.isfinite(d)):            # an input error like the limits' (not a bare ValueError)
        raise _checks.InputError(f"delta must be finite joint displacements, got {_checks.show(delta)}")
    if d.ndim not in (1, 2) or d.shape[-1] != 3:
        raise _checks.InputError(f"delta must be joint displacements of shape (S, 3), got shape {d.shape}")
    D = np.abs(d.reshape(-1, 3))
    v = np.array(_limits(velocity_limits, None, "velocity_limits", "rad/s, rad/s, m/s"))
    a = np.array(_limits(acceleration_limits, None, "acceleration_limits", "rad/s², rad/s², m/s²"))
    S = len(D)
    moving = np.any(D > 0, axis=1)
    T = np.zeros(S)
    rho = np.full(S, 0.5)
    if not moving.any():
        return T, rho
    Dm = D[moving]
    # each joint alone needs at least its own trapezoid time: a lower bound
    alone = np.where(Dm >= v * v / a, Dm / v + v / a, 2.0 * np.sqrt(Dm / a))
    lo = alone.max(axis=1)
    hi = lo.copy()
    for _ in range(64):                          # grow until feasible (factor 2 is almost always enough)
        _, ok = _best_ramp(hi, Dm, v, a)
        if ok.all():
            break
        hi = np.where(ok, hi, 2.0 * hi)
    _, ok_lo = _best_ramp(lo, Dm, v, a)
    hi = np.where(ok_lo, lo, hi)
    for _ in range(60):                          # bisection: feasibility is monotone in T
        mid = 0.5 * (lo + hi)
        _, ok = _best_ramp(mid, Dm, v, a)
        hi = np.where(ok, mid, hi)
        lo = np.where(ok, lo, mid)
    r, _ = _best_ramp(hi, Dm, v, a)
    T[moving], rho[moving] = hi, r
    return T, rho


@dataclass(frozen=True, eq=False)
class TimedPath(_checks.ArrayEq):
    """A joint path with the time of every waypoint (see the module's docstring).

    Attributes
    ----------
    joints : ndarray (N, 3)
        The waypoints (θ1, θ2, d).
    times : ndarray (N,)
        When each waypoint is reached, seconds; ``times[0] = 0``.
    durations, ramp : ndarray (N - 1,)
        Each segment's duration and ramp fraction ρ.
    velocity_limits, acceleration_limits : (3,) tuples
        The limits respected (rad/s, m/s; rad/s², m/s²).
    """

    joints: np.ndarray
    times: np.ndarray
    durations: np.ndarray
    ramp: np.ndarray
    velocity_limits: tuple
    acceleration_limits: tuple

    def __post_init__(self):
        _checks.freeze_result(self, ("joints", "times", "durations", "ramp"))

    def __setstate__(self, state):          # unpickled arrays come back writable: freeze them again
        self.__dict__.update(state)
        self.__post_init__()

    @property
    def cycle_time(self) -> float:
        """Seconds from the first waypoint to the last."""
        return float(self.times[-1])

    def sample(self, t):
        """Joints, velocities and accelerations at times ``t`` (clipped to the path).

        Returns
        -------
        q, qd, qdd : ndarray, shape ``np.shape(t) + (3,)``
        """
        t = np.clip(_checks.float_array(t, "t", finite=True), 0.0, self.cycle_time)
        shape = t.shape
        t = t.reshape(-1)
        if len(self.durations) == 0:
            q = np.broadcast_to(self.joints[0], (len(t), 3)).copy()
            z = np.zeros_like(q)
            return q.reshape(shape + (3,)), z.reshape(shape + (3,)), z.reshape(shape + (3,))
        i = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.durations) - 1)
        T, rho = self.durations[i], self.ramp[i]
        u = t - self.times[i]
        with np.errstate(divide="ignore", invalid="ignore"):
            ta = rho * T
            sdd = np.where(T > 0, 1.0 / (rho * (1 - rho) * T * T), 0.0)
            sd_max = sdd * ta
            up, down = u < ta, u > T - ta
            s = np.where(up, 0.5 * sdd * u * u,
                         np.where(down, 1.0 - 0.5 * sdd * (T - u) ** 2, 0.5 * sdd * ta * ta + sd_max * (u - ta)))
            sd = np.where(up, sdd * u, np.where(down, sdd * (T - u), sd_max))
            s2 = np.where(up, sdd, np.where(down, -sdd, 0.0))
        s = np.where(T > 0, s, 1.0)
        delta = self.joints[i + 1] - self.joints[i]
        q = self.joints[i] + s[:, None] * delta
        return (q.reshape(shape + (3,)), (sd[:, None] * delta).reshape(shape + (3,)),
                (s2[:, None] * delta).reshape(shape + (3,)))

    def peak_velocity(self) -> np.ndarray:
        """The largest |speed| of each joint over the path, (3,) (analytic, per segment)."""
        if len(self.durations) == 0:
            return np.zeros(3)
        d = np.abs(np.diff(self.joints, axis=0))
        with np.errstate(divide="ignore", invalid="ignore"):
            sd = np.where(self.durations > 0, 1.0 / ((1 - self.ramp) * self.durations), 0.0)
        return (d * sd[:, None]).max(axis=0)

    def peak_acceleration(self) -> np.ndarray:
        """The largest |acceleration| of each joint over the path, (3,)."""
        if len(self.durations) == 0:
            return np.zeros(3)
        d = np.abs(np.diff(self.joints, axis=0))
        with np.errstate(divide="ignore", invalid="ignore"):
            sdd = np.where(self.durations > 0,
                           1.0 / (self.ramp * (1 - self.ramp) * self.durations ** 2), 0.0)
        return (d * sdd[:, None]).max(axis=0)

    def summary(self) -> str:
        """One line: the cycle time and the peak speeds as fractions of the limits."""
        frac = self.peak_velocity() / np.asarray(self.velocity_limits)
        return (f"{len(self.joints)} waypoints in {self.cycle_time:.3f} s; peak speed "
                + ", ".join(f"{n} {100 * f:.0f} %" for n, f in zip(_JOINTS, frac)) + " of the limits")


def _limits(value, default, name: str, unit: str):
    if value is None:
        value = default
    if value is None:
        raise _checks.InputError(f"{name} are needed: the robot file gives none, so pass {name}=(θ1, θ2, d) "
                                 f"in {unit}")
    v = _checks.vector(value, name, 3, what=f"positive numbers ({unit})")
    if min(v) <= 0:
        raise _checks.InputError(f"{name} must be positive ({unit}), got {v}")
    return v


def time_parameterize(robot, joints, *, velocity_limits=None, acceleration_limits=None) -> TimedPath:
    """The time of every waypoint of a joint path, within the joints' limits.

    Parameters
    ----------
    robot : Scara
        Its ``velocity_limits`` and ``acceleration_limits`` (from the robot
        file) are used unless given here.
    joints : array_like, (N, 3)
        Waypoints (θ1, θ2, d), e.g. ``plan(robot, scene).joints``.
    velocity_limits, acceleration_limits : (3,), optional
        Override the robot's (rad/s, rad/s, m/s and rad/s², rad/s², m/s²).

    Returns
    -------
    TimedPath
        Rest-to-rest synchronised trapezoidal segments, each the shortest the
        limits allow; ``cycle_time`` is the whole motion's duration.

    Raises
    ------
    ValueError
        ``joints`` not an (N, 3) array of finite numbers (N >= 1), limits
        missing, not positive or not three numbers.
    """
    as_robot(robot)
    q = _checks.joints(joints)
    v = _limits(velocity_limits, robot.velocity_limits, "velocity_limits", "rad/s, rad/s, m/s")
    a = _limits(acceleration_limits, robot.acceleration_limits, "acceleration_limits", "rad/s², rad/s², m/s²")
    T, rho = segment_time(np.diff(q, axis=0), v, a)
    times = np.concatenate([[0.0], np.cumsum(T)])
    return TimedPath(joints=q.copy(), times=times, durations=T, ramp=rho, velocity_limits=v, acceleration_limits=a)


def joint_trajectory(joints, elbows, *, step_time: float = 1.0, switch_time: float | None = None):
    """The waypoints' joints against a plain clock: one move per ``step_time``.

    The teaching view of notebook 05 (every move takes the same time, an elbow
    change ``switch_time``); :func:`time_parameterize` gives the real times
    within the joints' limits.

    Parameters
    ----------
    joints : array_like, (N, 3)
        E.g. ``result.joints``.
    elbows : array_like of int, (N,)
        The elbow of each waypoint (``result.elbows``): a change between two
        waypoints is an elbow change.
    step_time : float
        Seconds per move.
    switch_time : float, optional
        Seconds per elbow change (default ``step_time``).

    Returns
    -------
    t : ndarray (N,)
        The time of each waypoint.
    q : ndarray (N, 3)
        ``(θ1, θ2, d)``.
    switches : ndarray of int
        Indices ``i`` where the elbow changes between waypoint ``i - 1`` and ``i``.

    Examples
    --------
    >>> t, q, sw = joint_trajectory([[0, 1, 0], [0.1, 1, 0], [0.1, -1, 0]], [1, 1, 2], switch_time=3.0)
    >>> t.tolist(), sw.tolist()
    ([0.0, 1.0, 4.0], [2])
    """
    q = _checks.joints(joints, min_rows=0)
    T = _checks.index_array(elbows, "elbows").reshape(-1)
    if len(T) != len(q):
        raise _checks.InputError(f"elbows must give one elbow per waypoint ({len(q)}), got {len(T)}")
    if not np.isin(T, (1, 2)).all():
        raise _checks.InputError(f"elbows must be 1 or 2 (the paper's solutions, Elbow.ONE / Elbow.TWO), "
                                 f"got {_checks.show(elbows)}")
    step_time = _checks.real(step_time, "step_time", positive=True, unit="seconds")
    switch_time = step_time if switch_time is None else _checks.real(switch_time, "switch_time", positive=True,
                                                                     unit="seconds")
    sw = np.flatnonzero(np.diff(T) != 0) + 1
    dt = np.full(max(len(T) - 1, 0), float(step_time))
    dt[sw - 1] = switch_time
    t = np.concatenate([[0.0], np.cumsum(dt)]) if len(T) else np.zeros(0)
    return t, q.copy(), sw


def _timed_joints_at(self, t):
    """The joints (θ1, θ2, d) at times ``t``, shape ``np.shape(t) + (3,)`` (``sample(t)[0]``)."""
    return self.sample(t)[0]


TimedPath.joints_at = _timed_joints_at


# ================================================================ via-point blending
#: relative slack of the blending constraints (rounding of the durations)
_SLACK = 1e-12
#: the smallest gain (relative to the motion's duration) the pattern search takes: a gain of rounding
#: size would steer the search by the machine's arithmetic (two machines would end at two motions)
_GAIN = 1e-9
#: (damping, iterations) of the fixed-point start, tried in turn until one converges: 0.5 converges in
#: 50 to 650 iterations where it converges at all (past 400, 0.02 is tried instead); where it oscillates
#: (on most grid paths of the bundled scenes), 0.02 converges in 1,300 to 5,000
_FIXED_POINT_TRIES = ((0.5, 400), (0.02, 5000))


def _link_weights(robot) -> np.ndarray:
    """(R1, R2, 1): a joint step (Δθ1, Δθ2, Δd) moves no point of a moving link (nor the tool) farther than
    ``R1 |Δθ1| + R2 |Δθ2| + |Δd|`` (:func:`scara_lib.collision.motion.max_point_speed`)."""
    R1, R2 = max_point_speed(robot)
    return np.array([R1, R2, 1.0])


def _blend_state(D, moving, T, a):
    """Velocities, blend half-widths and blend velocity changes of durations T.

    D (S, 3) displacements, T (S,) via-to-via durations (those of segments that do
    not move are ignored and returned as the sum of their two blends)."""
    S = len(D)
    V = np.zeros((S, 3))
    V[moving] = D[moving] / T[moving, None]
    Vp = np.zeros((S + 2, 3))
    Vp[1:-1] = V
    dV = np.diff(Vp, axis=0)                                   # (S + 1, 3): the change at each via point
    tau = np.max(np.abs(dV) / (2.0 * a), axis=1)               # the shortest blend that stays within a
    T = np.where(moving, T, tau[:-1] + tau[1:])                # a segment that does not move: a stop
    return T, Vp, dV, tau


def _total(T, tau):
    return float(tau[0] + np.sum(T) + tau[-1])


def _descend(T, D, moving, L, a, w, cap, exact, *, candidates=9, max_sweeps=60):
    """Shorten the durations one segment at a time while every constraint holds (a pattern search).

    Segments k and k + 3 share no constraint, so a third of them move at once."""
    S = len(D)
    T, Vp, dV, tau = _blend_state(D, moving, T, a)
    total = _total(T, tau)
    f = 2.0
    sweeps = 0
    idx = np.flatnonzero(moving)
    while f > 1.0 + 1e-6 and sweeps < max_sweeps:
        before = total
        for colour in range(3):
            ks = idx[idx % 3 == colour]
            if len(ks) == 0:
                continue
            F = f ** np.linspace(-1.0, 1.0, candidates)
            Tc = T[ks, None] * F                                   # (M, B)
            Vk = D[ks, None, :] / Tc[..., None]                    # (M, B, 3)
            dA = Vk - Vp[ks][:, None, :]                           # the change at via k
            dB = Vp[ks + 2][:, None, :] - Vk                       # at via k + 1
            ta = np.max(np.abs(dA) / (2 * a), axis=2)
            tb = np.max(np.abs(dB) / (2 * a), axis=2)
            ok = (Tc >= L[ks, None] * (1 - _SLACK)) & (ta + tb <= Tc * (1 + _SLACK))
            obj = Tc.copy()
            prev, nxt = ks - 1, ks + 1
            has_prev, has_next = prev >= 0, nxt <= S - 1
            pm = has_prev & moving[np.maximum(prev, 0)]
            nm = has_next & moving[np.minimum(nxt, S - 1)]
            ok &= ~pm[:, None] | (tau[np.maximum(prev, 0)][:, None] + ta
                                  <= T[np.maximum(prev, 0)][:, None] * (1 + _SLACK))
            ok &= ~nm[:, None] | (tb + tau[np.minimum(ks + 2, S)][:, None]
                                  <= T[np.minimum(nxt, S - 1)][:, None] * (1 + _SLACK))
            pz = has_prev & ~pm                                     # a stop before: its duration follows
            nz = has_next & ~nm
            obj += np.where(pz[:, None], tau[np.maximum(prev, 0)][:, None] + ta, 0.0)
            obj += np.where(nz[:, None], tb + tau[np.minimum(ks + 2, S)][:, None], 0.0)
            obj += np.where((ks == 0)[:, None], ta, 0.0)              # the start blend counts in the time
            obj += np.where((ks == S - 1)[:, None], tb, 0.0)
            if cap is not None:
                for dX, tX, via in ((dA, ta, ks), (dB, tb, ks + 1)):
                    off = np.sum(w * np.abs(dX), axis=2) * tX / 4.0
                    ok &= exact[via][:, None] | (off <= cap * (1 + _SLACK))
            obj = np.where(ok, obj, np.inf)
            best = np.argmin(obj, axis=1)
            here = candidates // 2                                  # F = 1: the current durations
            gain = obj[np.arange(len(ks)), here] - obj[np.arange(len(ks)), best]
            move = np.isfinite(obj[np.arange(len(ks)), best]) & (gain > _GAIN * total)
            if move.any():
                T = T.copy()
                T[ks[move]] = Tc[np.flatnonzero(move), best[move]]
                T, Vp, dV, tau = _blend_state(D, moving, T, a)
        total = _total(T, tau)
        sweeps += 1
        if before - total <= _GAIN * max(total, 1e-300):
            f = math.sqrt(f)
    return T


def _fixed_point(T, D, moving, L, a, w, cap, exact, *, iterations, damping):
    """Iterate ``T_k <- max(L_k, τ_k + τ_{k+1})`` (damped): every segment as short as its own constraints
    allow, given its neighbours (a fixed point meets every constraint).  Returns ``(T, converged)``.

    The iteration need not converge within ``iterations``: it may oscillate, and then where it stops
    depends on the rounding of the machine's arithmetic (a start made of it would make the motion differ
    from machine to machine, and under changes of the waypoints of 1e-14), or creep; a smaller
    ``damping`` converges where a larger one oscillates, in more iterations."""
    for _ in range(iterations):
        _, _, dV, tau = _blend_state(D, moving, T, a)
        new = np.maximum(L, tau[:-1] + tau[1:])
        if cap is not None:
            off = np.where(exact, 0.0, np.sum(w * np.abs(dV), axis=1) * tau / 4.0)
            new = np.maximum(new, T * np.sqrt(np.maximum(off[:-1], off[1:]) / cap))
        Tn = np.where(moving, (1 - damping) * T + damping * new, 0.0)
        done = np.max(np.abs(Tn - T)) <= 1e-13 * np.max(T)
        T = Tn
        if done:
            return T, True
    return T, False


def _feasible(T, D, moving, L, a, w, cap, exact, *, best_scale=False):
    """``λ T`` with the smallest λ (>= 1 unless ``best_scale``) that meets every constraint: each scales as
    a power of λ (the speeds as 1/λ, the blends' overlap as 1/λ², the offsets as 1/λ²).  With
    ``best_scale``, the λ that gives the shortest motion (``λ ΣT + (ends and stops) / λ``)."""
    m = moving
    T, _, dV, tau = _blend_state(D, moving, np.where(m, T, 1.0), a)
    need = [0.0 if best_scale else 1.0, np.max(L[m] / T[m]) ** 2, np.max((tau[:-1][m] + tau[1:][m]) / T[m])]
    if cap is not None and (~exact).any():
        need.append(np.max((np.sum(w * np.abs(dV), axis=1) * tau / 4.0)[~exact]) / cap)
    lam = math.sqrt(max(need))
    if best_scale:
        A = float(np.sum(T[m]))
        B = float(tau[0] + tau[-1] + np.sum((tau[:-1] + tau[1:])[~m]))
        lam = max(lam, math.sqrt(B / A))
    if lam != 1.0:
        T = np.where(m, lam * (1 + 4 * _SLACK) * T, 0.0)
    T, _, _, tau = _blend_state(D, moving, T, a)
    return T


def _blend_durations(D, v, a, w, cap):
    """The via-to-via durations (S,) of the blended motion (see :func:`blend_via_points`).

    Up to four starts (the rest-to-rest durations of :func:`segment_time` relaxed by :func:`_fixed_point`
    with the first damping of :data:`_FIXED_POINT_TRIES` that converges, and, each scaled by its best
    factor, the rest-to-rest durations, their cruise parts and the speed-limited durations), each made
    feasible; the shortest (the first of a tie) is shortened by :func:`_descend`."""
    S = len(D)
    absD = np.abs(D)
    moving = np.any(absD > 0, axis=1)
    exact = np.ones(S + 1, dtype=bool)                         # vias the path passes exactly
    if S >= 2:
        exact[1:-1] = ~(moving[:-1] & moving[1:])
    if not moving.any():
        return np.zeros(S), exact
    args = (D, moving, np.max(absD / v, axis=1), a, w, cap, exact)
    L = args[2]
    T_rr, rho = segment_time(D, v, a)
    starts = []
    for damping, iterations in _FIXED_POINT_TRIES:             # the first that converges (none: no such start)
        fixed, converged = _fixed_point(np.where(moving, T_rr, 0.0), *args, damping=damping, iterations=iterations)
        if converged:
            starts.append(_feasible(fixed, *args))
            break
    for s in (T_rr, (1 - rho) * T_rr, np.maximum(L, 1e-300)):
        starts.append(_feasible(np.where(moving, s, 0.0), *args, best_scale=True))
    totals = [_total(T, _blend_state(D, moving, T, a)[3]) for T in starts]
    best = starts[int(np.flatnonzero(np.array(totals) <= min(totals) * (1 + _GAIN))[0])]   # ties: the first
    return _feasible(_descend(best, *args), *args), exact          # (_feasible: rounding)


def _closest_approach(vin, A, tau, w) -> tuple[float, float]:
    """min over u in [-τ, τ] of Σ w_j |p_j(u)|, p(u) = vin u + A/2 (u + τ)² (the blend about its via point).

    Exact: the weighted sum is a quadratic between the roots of the p_j, so the minimum is at an end, a
    root, or the vertex of one of those quadratics.  Returns (minimum, u where it is)."""
    if tau <= 0.0:
        return 0.0, 0.0
    al, be, ga = A / 2.0, vin + A * tau, A * tau * tau / 2.0     # p_j = al u² + be u + ga
    cand = [-tau, tau]
    for j in range(3):
        if al[j] != 0.0:
            disc = be[j] ** 2 - 4 * al[j] * ga[j]
            if disc >= 0:
                r = math.sqrt(disc)
                qq = -0.5 * (be[j] + math.copysign(r, be[j]))
                if qq != 0.0:
                    cand += [qq / al[j], ga[j] / qq]
                else:
                    cand.append(0.0)
        elif be[j] != 0.0:
            cand.append(-ga[j] / be[j])
    cuts = np.unique(np.clip(cand, -tau, tau))
    allc = list(cuts)
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        mid = 0.5 * (lo + hi)
        sig = np.sign(al * mid * mid + be * mid + ga)
        a2, b2 = float(np.sum(w * sig * al)), float(np.sum(w * sig * be))
        if a2 > 0:
            u = -b2 / (2 * a2)
            if lo < u < hi:
                allc.append(u)
    u = np.array(allc)
    p = al * u[:, None] ** 2 + be * u[:, None] + ga
    f = np.sum(w * np.abs(p), axis=1)
    i = int(np.argmin(f))
    return float(f[i]), float(u[i])


@dataclass(frozen=True, eq=False)
class BlendedPath(_checks.ArrayEq):
    """A joint path driven through its via points without stopping (:func:`blend_via_points`).

    Attributes
    ----------
    joints : ndarray (N, 3)
        The waypoints (θ1, θ2, d): the first and the last are reached at rest,
        the interior ones (via points) are passed near, not through.
    times : ndarray (N,)
        0, the via points' times ``t_k`` (the middle of each blend), the duration.
    durations : ndarray (N - 1,)
        ``t_{k+1} - t_k`` between the blends' middles (``T_k`` of the equations).
    blend : ndarray (N,)
        Half-width ``τ_k`` of each blend, seconds (the blend at via k lasts
        ``[t_k - τ_k, t_k + τ_k]``; the first and the last are the start's
        acceleration and the end's deceleration; 0: no change of velocity there).
    velocities : ndarray (N - 1, 3)
        The constant joint velocity ``v_k = (q_{k+1} - q_k) / T_k`` of each linear part.
    accelerations : ndarray (N, 3)
        The constant acceleration of each blend, ``(v_k - v_{k-1}) / (2 τ_k)``.
    deviation : ndarray (N,)
        How close the motion comes to each waypoint, metres: the smallest
        ``R1 |θ1(t) - θ1_k| + R2 |θ2(t) - θ2_k| + |d(t) - d_k|`` over the blend
        at via k (the weights of :func:`scara_lib.collision.motion.max_point_speed`):
        at the path's closest pose no point of a moving link (nor the tool) is
        farther than this from where it is at the via point.  0 at the two ends
        and where the arm stops (a repeated waypoint).
    via_offset : ndarray (N, 3)
        ``q(t_k) - q_k``, the pose at the via point's time minus the via point
        (``(v_k - v_{k-1}) τ_k / 4``; 0 at the two ends).
    velocity_limits, acceleration_limits : (3,) tuples
        The limits respected.
    weights : (3,) tuple
        ``(R1, R2, 1)`` of ``deviation``.
    max_deviation : float or None
        The ``blend`` it was asked to keep (metres), None for none.
    """

    joints: np.ndarray
    times: np.ndarray
    durations: np.ndarray
    blend: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    deviation: np.ndarray
    via_offset: np.ndarray
    velocity_limits: tuple
    acceleration_limits: tuple
    weights: tuple
    max_deviation: float | None = None

    def __post_init__(self):
        _checks.freeze_result(self, ("joints", "times", "durations", "blend", "velocities", "accelerations",
                                     "deviation", "via_offset"))

    def __setstate__(self, state):          # unpickled arrays come back writable: freeze them again
        self.__dict__.update(state)
        self.__post_init__()

    @property
    def centres(self) -> np.ndarray:
        """The middle ``t_k`` of every blend (N,) (``times`` except at the two ends)."""
        c = np.concatenate([[self.blend[0]], self.blend[0] + np.cumsum(self.durations)])
        return c

    @property
    def duration(self) -> float:
        """Seconds from rest at the first waypoint to rest at the last."""
        return float(self.times[-1])

    cycle_time = duration

    def sample(self, t):
        """Joints, velocities and accelerations at times ``t`` (clipped to [0, duration]).

        Returns
        -------
        q, qd, qdd : ndarray, shape ``np.shape(t) + (3,)``
        """
        t = np.clip(_checks.float_array(t, "t", finite=True), 0.0, self.duration)
        shape = t.shape
        t = t.reshape(-1)
        Q, tau, A = self.joints, self.blend, self.accelerations
        N = len(Q)
        c = self.centres
        Vp = np.zeros((N + 1, 3))
        Vp[1:-1] = self.velocities
        j = np.clip(np.searchsorted(c, t, side="right") - 1, 0, N - 1)      # the last blend middle <= t
        in_j = t <= c[j] + tau[j]
        jn = np.minimum(j + 1, N - 1)
        in_n = ~in_j & (j + 1 <= N - 1) & (t >= c[jn] - tau[jn])
        k = np.where(in_n, jn, j)
        blend = in_j | in_n
        u = (t - c[k])[:, None]
        ub = u + tau[k][:, None]
        qb = Q[k] + Vp[k] * u + 0.5 * A[k] * ub * ub
        qdb = Vp[k] + A[k] * ub
        s = np.minimum(j, max(N - 2, 0))                                     # linear part of segment j
        ql = Q[s] + Vp[s + 1] * (t - c[s])[:, None]
        b = blend[:, None]
        q = np.where(b, qb, ql)
        qd = np.where(b, qdb, Vp[s + 1])
        qdd = np.where(b, A[k], 0.0)
        q[t <= 0.0] = Q[0]
        q[t >= self.duration] = Q[-1]                                       # exact ends, no rounding
        return q.reshape(shape + (3,)), qd.reshape(shape + (3,)), qdd.reshape(shape + (3,))

    def joints_at(self, t):
        """The joints (θ1, θ2, d) at times ``t``, shape ``np.shape(t) + (3,)`` (``sample(t)[0]``)."""
        return self.sample(t)[0]

    def peak_velocity(self) -> np.ndarray:
        """The largest |speed| of each joint, (3,): a linear part's (the blends interpolate between them)."""
        if len(self.velocities) == 0:
            return np.zeros(3)
        return np.abs(self.velocities).max(axis=0)

    def peak_acceleration(self) -> np.ndarray:
        """The largest |acceleration| of each joint, (3,): a blend's."""
        return np.abs(self.accelerations).max(axis=0)

    def summary(self) -> str:
        """One line: the duration, the largest deviation and the peak speeds as fractions of the limits."""
        frac = self.peak_velocity() / np.asarray(self.velocity_limits)
        k = int(np.argmax(self.deviation))
        return (f"{len(self.joints)} waypoints in {self.duration:.3f} s without stopping; the farthest "
                f"via point is missed by {1e3 * self.deviation[k]:.2f} mm (waypoint {k}); peak speed "
                + ", ".join(f"{n} {100 * f:.0f} %" for n, f in zip(_JOINTS, frac)) + " of the limits")


def blend_via_points(robot, joints, *, velocity_limits=None, acceleration_limits=None,
                     blend: float | None = None) -> BlendedPath:
    """Drive a joint path through its via points without stopping: linear segments, parabolic blends.

    The textbook *linear function with parabolic blends through via points*
    (Craig, *Introduction to Robotics*, § 7.3; Spong, Hutchinson & Vidyasagar
    § 5.6), with the blends of all joints synchronised.  Via point ``k``
    (waypoint ``q_k``) gets a time ``t_k``; between two via points every joint
    moves at the constant velocity

        v_k = (q_{k+1} - q_k) / T_k,      T_k = t_{k+1} - t_k,

    so outside the blends the arm moves on the straight joint segment from
    ``q_k`` to ``q_{k+1}`` (the motion :func:`scara_lib.verify_motion` checks).
    Around each via point, for ``|t - t_k| <= τ_k``, the velocity changes from
    ``v_{k-1}`` to ``v_k`` at the constant acceleration

        A_k = (v_k - v_{k-1}) / (2 τ_k),
        q(t) = q_k + v_{k-1} (t - t_k) + A_k (t - t_k + τ_k)² / 2,

    which is tangent to both lines (position and velocity are continuous).  The
    two ends are blends from and to rest (``v_{-1} = v_{N-1} = 0``): the motion
    starts at ``q_0`` at ``t = t_0 - τ_0 = 0`` and stops at ``q_{N-1}`` at
    ``t_{N-1} + τ_{N-1}``, the duration ``τ_0 + Σ T_k + τ_{N-1}``.  An interior
    blend adds no time, but the arm does not reach the via point: at ``t_k`` it
    is at ``q_k + (v_k - v_{k-1}) τ_k / 4`` (``via_offset``), and ``deviation``
    is how close it comes (exact minimum over the blend).  Repeat a waypoint to
    make the arm stop there exactly (a segment that does not move is a stop).

    Limits, for every joint j: ``|v_kj| <= v_max,j`` (the blends interpolate the
    velocity, so this is the peak), ``|A_kj| <= a_max,j``, which gives the
    shortest blend ``τ_k = max_j |v_kj - v_{k-1,j}| / (2 a_max,j)``, and the
    blends of a segment must not overlap: ``τ_k + τ_{k+1} <= T_k``.  The
    durations ``T_k`` are the shortest found by scaling four starting guesses (the
    rest-to-rest times of :func:`time_parameterize`, their cruise parts, the
    speed-limited times) by the best factor (every constraint scales as a power
    of it), then shortening the segments one at a time while every constraint
    holds.  That is a local search: the result always meets the limits, but is
    not proven the shortest possible.

    Every joint stays between the smallest and the largest value it has at the
    waypoints (a blend lies inside the corner of its two lines), so a motion
    through waypoints within the joint limits stays within them.

    Parameters
    ----------
    robot : Scara
        Its ``velocity_limits`` and ``acceleration_limits`` are used unless given here.
    joints : array_like, (N, 3)
        Waypoints (θ1, θ2, d), e.g. ``shortcut(...).joints`` (N >= 1).
    velocity_limits, acceleration_limits : (3,), optional
        Override the robot's (rad/s, rad/s, m/s and rad/s², rad/s², m/s²).
    blend : float, optional
        The largest allowed ``R1 |Δθ1| + R2 |Δθ2| + |Δd|`` of ``via_offset``
        (metres, > 0): no interior via point is missed by more (``deviation <=
        blend``); the motion is slowed where it must be.  At a stop (a repeated
        waypoint) the arm reaches the via point exactly, at ``t_k ± τ_k`` rather
        than at ``t_k``, so ``via_offset`` may exceed ``blend`` there while
        ``deviation`` is 0.  None (default): as fast
        as the limits allow.

    Returns
    -------
    BlendedPath

    Raises
    ------
    ValueError
        ``joints`` not an (N, 3) array of finite numbers, limits missing, not
        positive or not three numbers, ``blend`` not a positive number.

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> robot = load_robot("cobra600")
    >>> q = [[0.0, 1.0, 0.05], [0.6, 1.0, 0.05], [0.6, 1.6, 0.05]]       # θ1 turns, then θ2
    >>> path = blend_via_points(robot, q)
    >>> bool(path.duration < time_parameterize(robot, q).cycle_time)     # no stop at the corner
    True
    >>> path.deviation.tolist()[::2]                                   # the ends are reached
    [0.0, 0.0]
    >>> bool(blend_via_points(robot, q, blend=1e-3).deviation[1] <= 1e-3)
    True
    """
    as_robot(robot)
    q = _checks.joints(joints)
    v = _limits(velocity_limits, robot.velocity_limits, "velocity_limits", "rad/s, rad/s, m/s")
    a = _limits(acceleration_limits, robot.acceleration_limits, "acceleration_limits", "rad/s², rad/s², m/s²")
    cap = None if blend is None else _checks.real(blend, "blend", positive=True, unit="metres")
    w = _link_weights(robot)
    va, aa = np.array(v), np.array(a)
    D = np.diff(q, axis=0)
    T, exact = _blend_durations(D, va, aa, w, cap)
    moving = np.any(D != 0, axis=1)
    T, Vp, dV, tau = _blend_state(D, moving, T, aa) if len(D) else (T, np.zeros((2, 3)), np.zeros((1, 3)),
                                                                    np.zeros(1))
    N = len(q)
    with np.errstate(divide="ignore", invalid="ignore"):
        A = np.where(tau[:, None] > 0, dV / (2 * tau[:, None]), 0.0)
    centres = tau[0] + np.concatenate([[0.0], np.cumsum(T)])
    duration = float(centres[-1] + tau[-1])
    times = centres.copy()
    times[0], times[-1] = 0.0, duration
    offset = dV * tau[:, None] / 4.0
    offset[0] = offset[-1] = 0.0
    dev = np.zeros(N)
    for k in range(1, N - 1):
        if not exact[k]:
            dev[k] = _closest_approach(Vp[k], A[k], float(tau[k]), w)[0]
    return BlendedPath(joints=q.copy(), times=times, durations=T, blend=tau, velocities=Vp[1:-1].copy(),
                       accelerations=A, deviation=dev, via_offset=offset, velocity_limits=v,
                       acceleration_limits=a, weights=tuple(float(x) for x in w), max_deviation=cap)


# ================================================================ checking a timed motion on the exact geometry
@dataclass(frozen=True, eq=False)
class TrajectoryCheck(_checks.ArrayEq):
    """The result of :func:`verify_trajectory`.

    Attributes
    ----------
    motion : MotionCheck
        :func:`scara_lib.verify_motion` of the samples (its waypoints are the samples).
    times : ndarray (M,)
        The time of each sample, seconds.
    within_limits : bool
        Every waypoint of the path within the joint limits (then so is the whole
        motion: each joint stays between its smallest and largest waypoint value).
    safe : bool
        ``clearance >= 0`` and ``within_limits``.
    worst_time : float or None
        When the smallest sampled clearance occurs, seconds (None without obstacles).
    """

    motion: object
    times: np.ndarray
    within_limits: bool
    safe: bool
    worst_time: float | None

    def __post_init__(self):
        _checks.freeze_result(self, ("times",))

    def __setstate__(self, state):
        self.__dict__.update(state)
        self.__post_init__()

    @property
    def clearance(self) -> float:
        """Certified lower bound of the clearance over the whole timed motion, metres."""
        return self.motion.clearance

    def describe(self) -> str:
        """One line, e.g. ``clear: 4.1 mm (link2 to 'blue post' at t = 1.234 s)``."""
        limits = "" if self.within_limits else "; a waypoint is outside the joint limits"
        w, m = self.motion.worst, self.motion
        if w is None:
            return ("clear: no obstacles" if self.safe else "unsafe: no obstacles") + limits
        at = f"at t = {self.worst_time:.3f} s"
        if w.clearance < 0:
            return f"collides: {w.link} {mm_text(-w.clearance)} mm into {w.obstacle!r} {at}" + limits
        if m.clearance < 0:
            return (f"not certified: sampled minimum {mm_text(w.clearance)} mm ({w.link} to {w.obstacle!r} {at}) but "
                    f"the bound is {mm_text(m.clearance)} mm; lower the tolerance") + limits
        head = "clear" if self.safe else "unsafe"
        return f"{head}: {mm_text(m.clearance)} mm ({w.link} to {w.obstacle!r} {at})" + limits


def trajectory_samples(robot, path, *, tolerance: float = 5e-4) -> np.ndarray:
    """Times at which to sample a timed path so that :func:`scara_lib.verify_motion` certifies it.

    A :class:`TimedPath` moves on straight joint segments: its waypoint times
    (``verify_motion`` samples the segments itself).  A :class:`BlendedPath`
    also moves straight between its blends, so only the blends need samples:
    blend k is cut into ``n_k = ceil(2 τ_k · max(|v_{k-1}|_w, |v_k|_w) / tolerance)``
    equal steps, ``|v|_w = R1 |θ1'| + R2 |θ2'| + |d'|`` with the lever arms of
    :func:`scara_lib.collision.motion.max_point_speed`.  The velocity is linear in
    time in a blend and ``|·|_w`` is convex, so ``|v_{k-1}|_w`` and ``|v_k|_w``
    bound the speed of every link point there: between two samples no link
    point moves more than ``tolerance`` (along the curve, and so along the chord
    ``verify_motion`` interpolates).

    Returns
    -------
    ndarray (M,)
        Non-decreasing times, the first 0 and the last the duration.
    """
    as_robot(robot)
    tol = check_tolerance(tolerance)
    if isinstance(path, TimedPath):
        return np.asarray(path.times, dtype=float).copy()
    if not isinstance(path, BlendedPath):
        raise _checks.InputError(f"path must be a TimedPath (time_parameterize) or a BlendedPath "
                                 f"(blend_via_points), got {_checks.show(path)}")
    w = _link_weights(robot)
    N = len(path.joints)
    Vp = np.zeros((N + 1, 3))
    Vp[1:-1] = path.velocities
    speed = np.sum(w * np.abs(Vp), axis=1)                             # (N + 1,)
    arc = 2 * path.blend * np.maximum(speed[:-1], speed[1:])
    n = np.maximum(np.ceil(arc / tol), 1).astype(np.int64)
    if float(np.sum(n)) > MAX_SAMPLES:
        raise ValueError(f"the motion needs {float(np.sum(n)):.3g} samples at tolerance = {tol:g} m, more than "
                         f"MAX_SAMPLES = {MAX_SAMPLES:.0e}; use a larger tolerance")
    c = path.centres
    parts = [c[k] - path.blend[k] + 2 * path.blend[k] * np.arange(n[k] + 1) / n[k] for k in range(N)]
    t = np.concatenate(parts)
    t = np.clip(t, 0.0, path.duration)
    t[0], t[-1] = 0.0, path.duration
    t = np.maximum.accumulate(t)
    keep = np.r_[True, np.diff(t) > 0]
    return t[keep] if len(t) > 1 else t


def verify_trajectory(robot, boxes, path, *, tolerance: float = 5e-4) -> TrajectoryCheck:
    """Certified clearance of a timed motion (blended or rest-to-rest) on the exact geometry.

    The recipe: sample the path at :func:`trajectory_samples` and call
    :func:`scara_lib.verify_motion` on the samples with the same ``tolerance``.
    Every configuration of the motion is within ``tolerance / 2`` of link-point
    displacement of a sample (a blend: the curve between two samples is at most
    ``tolerance`` long; a linear part: it is the chord ``verify_motion``
    samples), so the clearance returned is a lower bound of the true minimum
    (module :mod:`scara_lib.collision.motion`).

    Parameters
    ----------
    robot : Scara
    boxes : Scene, sequence of Box or BoxArrays
    path : TimedPath or BlendedPath
    tolerance : float
        Metres (at least ``MIN_TOLERANCE``), as for ``verify_motion``.

    Returns
    -------
    TrajectoryCheck

    Examples
    --------
    >>> from scara_lib import load_robot, Box
    >>> robot = load_robot("cobra600")
    >>> q = [[-0.4, 0.0, 0.0], [0.0, 0.6, 0.0], [0.4, 0.0, 0.0]]
    >>> far = Box((0.7, -0.1, 0.0), (0.8, 0.1, 0.3), "far")
    >>> check = verify_trajectory(robot, [far], blend_via_points(robot, q))
    >>> check.safe, check.motion.samples > 3
    (True, True)
    """
    t = trajectory_samples(robot, path, tolerance=tolerance)
    q = path.joints_at(t)
    motion = verify_motion(robot, boxes, q, tolerance=tolerance)
    wp = path.joints
    within = bool(np.all(robot.joints_within_limits(wp[:, 0], wp[:, 1], wp[:, 2])))
    w, when = motion.worst, None
    if w is not None:
        if len(t) == 1:
            when = float(t[0])
        elif isinstance(path, TimedPath):               # the fraction of a trapezoid segment, back to its time
            when = float(t[w.segment] + _trapezoid_time_at(path.durations[w.segment], path.ramp[w.segment],
                                                           w.fraction))
        else:                                           # constant velocity between samples (a blend's are 0 or 1)
            when = float(t[w.segment] + w.fraction * (t[w.segment + 1] - t[w.segment]))
    return TrajectoryCheck(motion=motion, times=t, within_limits=within,
                           safe=bool(motion.clearance >= 0 and within and motion.within_limits), worst_time=when)


def _trapezoid_time_at(T: float, rho: float, s: float) -> float:
    """When a synchronised trapezoid segment (duration T, ramp fraction ρ) is at fraction s of its way."""
    if T <= 0:
        return 0.0
    ta = rho * T
    sdd = 1.0 / (rho * (1 - rho) * T * T)
    s_a = 0.5 * sdd * ta * ta
    if s <= s_a:
        return math.sqrt(2 * s / sdd)
    if s >= 1 - s_a:
        return T - math.sqrt(max(2 * (1 - s) / sdd, 0.0))
    return ta + (s - s_a) / (sdd * ta)


# ================================================================ straight lines of the tool (MOVES)
def _chord_bound(robot, q) -> np.ndarray:
    """Per step of ``q`` (n, 3): a bound of how far the tool, moving straight in joint space over the step,
    leaves the chord between its two ends: ``(a Δθ1² + c (Δθ1 + Δθ2)²) / 8`` metres (|p''| <= a Δθ1² +
    c (Δθ1 + Δθ2)² along the step, z is linear in d)."""
    dq = np.diff(q, axis=0)
    return (robot.a * dq[:, 0] ** 2 + robot.c * (dq[:, 0] + dq[:, 1]) ** 2) / 8.0


def cartesian_line(robot, q_a, q_b, *, n: int | None = None, tolerance: float = 1e-4, elbow=None) -> np.ndarray:
    """Configurations whose tool point moves on the straight line from ``fk(q_a)`` to ``fk(q_b)`` (a MOVES).

    The points ``p(s) = (1 - s) fk(q_a) + s fk(q_b)`` at ``s = 0, 1/(n-1), ..., 1``
    are solved by inverse kinematics (eq. 23) with one elbow solution, q_a's, and
    θ1 followed continuously.  Joint interpolation from q_a to q_b (what
    :func:`scara_lib.verify_motion` assumes) moves the tool on a curve instead
    (:func:`line_deviation`); executed straight in joint space between
    consecutive rows, this path leaves the line by at most
    ``max (a Δθ1² + c (Δθ1 + Δθ2)²) / 8`` over its steps (the tool's
    acceleration along a straight joint step is at most ``a Δθ1² + c (Δθ1 +
    Δθ2)²``; z follows d linearly).

    Parameters
    ----------
    robot : Scara
    q_a, q_b : (3,)
        The two ends (θ1, θ2, d), within the joint limits, the same elbow.
    n : int, optional
        Number of configurations (>= 2).  None (default): the fewest equal
        steps (doubling from one per centimetre) for which the bound above is at
        most ``tolerance``.
    tolerance : float
        Metres, > 0 (only with ``n=None``).
    elbow : Elbow or 1 or 2, optional
        The elbow solution to follow; default q_a's (``Elbow.of(θ2_a)``, or
        q_b's when q_a is stretched, θ2 = 0).

    Returns
    -------
    ndarray (n, 3)
        ``[0]`` is q_a and ``[-1]`` is q_b exactly.

    Raises
    ------
    ValueError
        A point of the line out of reach or outside a joint limit with that
        elbow (the message names the fraction s and the point, and says when the
        other elbow would reach it: the elbow would have to change), q_b on the
        other elbow, θ1 having to pass ±180°, bad arguments.

    Examples
    --------
    >>> import numpy as np
    >>> from scara_lib import load_robot
    >>> robot = load_robot("cobra600")
    >>> q = cartesian_line(robot, [-0.5, 1.2, 0.05], [0.4, 0.9, 0.1], n=11)
    >>> p = robot.fk(q[:, 0], q[:, 1], q[:, 2])
    >>> a, b = p[0], p[-1]
    >>> off = np.cross(p - a, b - a) / np.linalg.norm(b - a)    # distance from the line
    >>> bool(np.abs(off).max() < 1e-9)
    True
    """
    as_robot(robot)
    qa = np.array(_checks.vector(q_a, "q_a", 3, what="joint values (θ1, θ2 in radians, d in metres)"))
    qb = np.array(_checks.vector(q_b, "q_b", 3, what="joint values (θ1, θ2 in radians, d in metres)"))
    if n is not None:
        n = _checks.integer(n, "n")
        if not 2 <= n <= MAX_LINE:
            raise _checks.InputError(f"n must be from 2 (the two ends) to {MAX_LINE:,}, got {n}")
    tolerance = _checks.real(tolerance, "tolerance", positive=True, unit="metres")
    flat = 1e-12
    if elbow is None:
        elbow = Elbow.of(qa[1]) if abs(qa[1]) > flat or abs(qb[1]) <= flat else Elbow.of(qb[1])
    else:
        elbow = Elbow.coerce(elbow)
    for name, q in (("q_a", qa), ("q_b", qb)):
        if abs(q[1]) > flat and abs(abs(q[1]) - math.pi) > flat and Elbow.of(q[1]) is not elbow:
            raise _checks.InputError(
                f"{name} = {q.tolist()} is elbow {int(Elbow.of(q[1]))} but the line follows elbow {int(elbow)}: a "
                "straight line of the tool keeps the elbow (an elbow change passes through θ2 = 0, the stretched "
                "arm); change it with a joint move first")
    pa = robot.fk(*qa)
    pb = robot.fk(*qb)

    def solve(m):
        s = np.linspace(0.0, 1.0, m)
        p = pa + s[:, None] * (pb - pa)
        Q, valid, reason = robot.ik(p[:, 0], p[:, 1], p[:, 2])
        k = elbow.index
        bad = np.flatnonzero(~valid[k])
        if len(bad):
            i = int(bad[0])
            why = IKReason(int(reason[k, i])).label
            other = valid[1 - k, i]
            hint = (f"; elbow {int(elbow.other)} reaches it, so the elbow would have to change, which a straight "
                    "line cannot do" if other else "")
            raise _checks.InputError(
                f"the line from {np.round(pa, 4).tolist()} to {np.round(pb, 4).tolist()} leaves what elbow "
                f"{int(elbow)} reaches at s = {s[i]:.3f} (point {np.round(p[i], 4).tolist()}): {why}{hint}")
        q = Q[k].copy()
        jump = np.flatnonzero(np.abs(np.diff(q[:, 0])) > math.pi)
        if len(jump):
            raise _checks.InputError(f"θ1 would have to pass ±180° between s = {s[jump[0]]:.3f} and "
                                     f"s = {s[jump[0] + 1]:.3f}: the line goes behind the robot")
        for name, want, got in (("q_a", qa, q[0]), ("q_b", qb, q[-1])):
            if not np.allclose(want, got, atol=1e-7):
                raise _checks.InputError(f"{name} = {want.tolist()} is not the elbow-{int(elbow)} solution of its "
                                         f"own point (that is {got.tolist()})")
        q[0], q[-1] = qa, qb
        return q

    if n is not None:
        return solve(n)
    m = max(2, int(math.ceil(float(np.linalg.norm(pb - pa)) / 0.01)) + 1)
    while m <= MAX_LINE:                        # a bound on the memory, not only on the time
        q = solve(m)
        if _chord_bound(robot, q).max(initial=0.0) <= tolerance:
            return q
        m = 2 * m - 1
    raise _checks.InputError(f"the line needs more than {m} configurations for tolerance = {tolerance:g} m "
                             "(it passes too close to the stretched arm, θ2 = 0); pass n or a larger tolerance")


#: the most configurations :func:`cartesian_line` returns (near the stretched arm a tight
#: tolerance would otherwise ask for millions of rows)
MAX_LINE = 100_000


def line_deviation(robot, joints, *, samples: int = 64) -> float:
    """How far the tool leaves the straight line from its first to its last point, metres.

    The path is executed straight in joint space between consecutive rows
    (:func:`scara_lib.verify_motion`'s motion); each step is sampled at
    ``samples`` equal fractions and the largest distance of ``fk`` from the
    segment ``fk(joints[0])``-``fk(joints[-1])`` returned (a sampled maximum:
    between samples it can be larger by at most the tool's travel over
    ``1 / (2 samples)`` of a step).

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> robot = load_robot("cobra600")
    >>> q_a, q_b = [-0.5, 1.2, 0.05], [0.4, 0.9, 0.1]
    >>> round(1e3 * line_deviation(robot, [q_a, q_b]), 1)                     # joint interpolation, mm
    39.7
    >>> bool(line_deviation(robot, cartesian_line(robot, q_a, q_b)) < 1e-4)    # the straight line
    True
    """
    as_robot(robot)
    q = _checks.joints(joints)
    samples = _checks.integer(samples, "samples", positive=True)
    if len(q) == 1:
        return 0.0
    s = np.arange(samples + 1) / samples
    dense = (q[:-1, None, :] + s[None, :, None] * np.diff(q, axis=0)[:, None, :]).reshape(-1, 3)
    p = robot.fk(dense[:, 0], dense[:, 1], dense[:, 2])
    a, b = robot.fk(*q[0]), robot.fk(*q[-1])
    ab = b - a
    L2 = float(ab @ ab)
    u = np.zeros(len(p)) if L2 == 0 else np.clip((p - a) @ ab / L2, 0.0, 1.0)
    return float(np.max(np.linalg.norm(p - (a + u[:, None] * ab), axis=1)))
