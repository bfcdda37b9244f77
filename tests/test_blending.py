"""Via-point blending, Cartesian straight lines and the check of a timed motion (scara_lib.timing):
a one-joint case worked out by hand, properties over seeded random waypoint sets (continuity, the
limits, rest at both ends, never slower than rest-to-rest, each joint inside its waypoints' range),
the deviation at every via point against the sampled path, the tool on the line for both elbows,
clear errors for lines that leave the reach or would need an elbow change, and the blended motion
of a bundled scene's plan checked on the exact geometry (including a blend that cuts a corner into a
box, found by the check and confirmed by dense sampling)."""
from __future__ import annotations

import math
import pickle

import matplotlib
import numpy as np
import pytest

import scara_lib as sl
from scara_lib.collision.clearance import configuration_clearance
from scara_lib.collision.motion import max_point_speed
from scara_lib.timing import (BlendedPath, blend_via_points, cartesian_line, line_deviation, time_parameterize,
                              trajectory_samples, verify_trajectory)

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def cobra():
    return sl.load_robot("cobra600")


def _limits_box(robot):
    lo = np.array([robot.theta1_limits[0], robot.theta2_limits[0], robot.d_limits[0]])
    hi = np.array([robot.theta1_limits[1], robot.theta2_limits[1], robot.d_limits[1]])
    return lo, hi


# ---------------------------------------------------------------- worked by hand
def test_one_joint_reversal_by_hand(cobra):
    """θ1: 0 -> 1 -> 0 rad, v_max = 10 rad/s (never reached), a_max = 1 rad/s².

    With via-to-via times T0, T1 the velocities are v0 = 1/T0, v1 = -1/T1; the shortest blends are
    τ0 = v0/2 (from rest), τ1 = |v1 - v0|/2 = (1/T0 + 1/T1)/2, τ2 = |v1|/2.  The blends may not overlap:
    τ0 + τ1 <= T0 and τ1 + τ2 <= T1, i.e. T0 >= 1/T0 + 1/(2 T1) and T1 >= 1/T1 + 1/(2 T0).  Adding
    them, T0 + T1 >= 1.5 (1/T0 + 1/T1) >= 6 / (T0 + T1), so s = T0 + T1 >= sqrt 6.  The duration is
    τ0 + T0 + T1 + τ2 = s + (1/T0 + 1/T1)/2 >= s + 2/s (AM-HM), increasing for s > sqrt 2, so it is at
    least sqrt 6 + 2/sqrt 6 = 3.2660 s, reached at T0 = T1 = sqrt 1.5 (both constraints tight).  Rest to
    rest takes 2 + 2 = 4 s.  The blend at the via point is symmetric (τ1 = 1/T, A = -1): θ1 turns back at
    t1 at 1 - (v1 - v0) τ1 / 4 ... = 1 - (2/T)(1/T)/4 = 1 - 1/3 = 2/3 rad, missing the via point by 1/3 rad."""
    q = [[0.0, 1.0, 0.05], [1.0, 1.0, 0.05], [0.0, 1.0, 0.05]]
    path = blend_via_points(cobra, q, velocity_limits=(10, 10, 10), acceleration_limits=(1, 1, 1))
    T = math.sqrt(1.5)
    assert path.duration == pytest.approx(math.sqrt(6) + 2 / math.sqrt(6), rel=1e-9)
    assert path.durations == pytest.approx([T, T], rel=1e-9)
    assert path.blend == pytest.approx([1 / (2 * T), 1 / T, 1 / (2 * T)], rel=1e-9)
    assert path.accelerations[:, 0] == pytest.approx([1, -1, 1], rel=1e-9)
    assert path.via_offset[1] == pytest.approx([-1 / 3, 0, 0], abs=1e-9)
    R1, _ = max_point_speed(cobra)
    assert path.deviation == pytest.approx([0, R1 / 3, 0], abs=1e-9)
    assert time_parameterize(cobra, q, velocity_limits=(10, 10, 10), acceleration_limits=(1, 1, 1)).cycle_time \
        == pytest.approx(4.0)
    t = np.linspace(0, path.duration, 20001)
    qs = path.joints_at(t)
    assert qs[:, 0].max() == pytest.approx(2 / 3, abs=1e-6)
    assert t[np.argmax(qs[:, 0])] == pytest.approx(path.times[1], abs=2 * (t[1] - t[0]))


def test_one_joint_straight_on_needs_no_blend(cobra):
    """θ1: 0 -> 1 -> 2 rad, v_max = a_max = 1: the two segments at full speed have the same velocity, so the
    via point needs no blend (τ1 = 0, passed exactly) and the motion is the one trapezoid over 2 rad,
    2/1 + 1/1 = 3 s: the shortest any motion of 2 rad from rest to rest can take.  Rest to rest: 2 + 2 s."""
    q = [[0.0, 1.0, 0.05], [1.0, 1.0, 0.05], [2.0, 1.0, 0.05]]
    path = blend_via_points(cobra, q, velocity_limits=(1, 1, 1), acceleration_limits=(1, 1, 1))
    assert path.duration == pytest.approx(3.0, rel=1e-9)
    assert path.blend == pytest.approx([0.5, 0.0, 0.5], abs=1e-9)
    assert path.deviation == pytest.approx([0, 0, 0], abs=1e-12)
    assert np.allclose(path.joints_at(path.times), q, atol=1e-9)


def test_two_waypoints_are_the_rest_to_rest_trapezoid(cobra):
    rng = np.random.default_rng(3)
    lo, hi = _limits_box(cobra)
    for _ in range(10):
        q = rng.uniform(lo, hi, (2, 3))
        path = blend_via_points(cobra, q)
        assert path.duration == pytest.approx(time_parameterize(cobra, q).cycle_time, rel=1e-9)
    one = blend_via_points(cobra, [[0.1, 0.2, 0.03]])
    assert one.duration == 0.0 and np.allclose(one.joints_at([0.0, 1.0]), [[0.1, 0.2, 0.03]] * 2)


# ---------------------------------------------------------------- properties over random waypoints
def _random_paths(robot, rng, count):
    lo, hi = _limits_box(robot)
    for _ in range(count):
        n = int(rng.integers(3, 10))
        scale = rng.choice([0.01, 0.1, 1.0])
        q = rng.uniform(lo, hi, (1, 3)) + np.cumsum(rng.normal(0, scale, (n, 3)) * rng.choice([0, 1], (n, 3)), axis=0)
        yield np.clip(q, lo, hi)


@pytest.mark.parametrize("name", ["cobra600", "paper_scara"])
def test_blended_motion_properties(name):
    robot = sl.load_robot(name)
    rng = np.random.default_rng(20261224)
    v, a = np.array(robot.velocity_limits), np.array(robot.acceleration_limits)
    w = np.array([*max_point_speed(robot), 1.0])
    for q in _random_paths(robot, rng, 12):
        path = blend_via_points(robot, q)
        rr = time_parameterize(robot, q).cycle_time
        # never slower than stopping at every waypoint (not proven in general: asserted on these cases,
        # and it held on 1,200 others of two robots and random limits, tests/benchmarks-style)
        assert path.duration <= rr * (1 + 1e-9)
        t = np.linspace(0.0, path.duration, 40001)
        dt = t[1] - t[0]
        qs, qd, qdd = path.sample(t)
        # rest at the first and the last waypoint
        assert np.array_equal(qs[0], q[0]) and np.array_equal(qs[-1], q[-1])
        assert np.allclose(qd[[0, -1]], 0.0, atol=1e-9 * v.max())
        # the limits (velocity and acceleration), with rounding
        assert np.all(np.abs(qd) <= v * (1 + 1e-9)) and np.all(np.abs(qdd) <= a * (1 + 1e-9))
        assert np.all(path.peak_velocity() <= v * (1 + 1e-9))
        assert np.all(path.peak_acceleration() <= a * (1 + 1e-9))
        # continuity: position moves at most v dt per step, velocity changes at most a dt
        assert np.all(np.abs(np.diff(qs, axis=0)) <= v * dt * (1 + 1e-6) + 1e-12)
        assert np.all(np.abs(np.diff(qd, axis=0)) <= a * dt * (1 + 1e-6) + 1e-12)
        # ... also exactly at the ends of every blend
        c, tau = path.centres, path.blend
        for edge in np.concatenate([c - tau, c + tau]):
            if 0 < edge < path.duration:
                (q0, q1), (v0, v1), _ = path.sample([edge - 1e-10, edge + 1e-10])
                assert np.allclose(q0, q1, atol=1e-8) and np.allclose(v0, v1, atol=1e-7 * v.max())
        # velocity is the derivative of position
        fd = np.gradient(qs, dt, axis=0)
        assert np.allclose(fd[1:-1], qd[1:-1], atol=2 * a.max() * dt)
        # every joint stays within the range of its waypoints (so within the joint limits)
        assert np.all(qs >= q.min(axis=0) - 1e-12) and np.all(qs <= q.max(axis=0) + 1e-12)
        # the deviation of every via point is the distance of the sampled blend to it
        for k in range(1, len(q) - 1):
            tk = np.linspace(c[k] - tau[k], c[k] + tau[k], 4001)
            pk = path.joints_at(tk)
            dist = np.sum(w * np.abs(pk - q[k]), axis=1)
            speed = float(np.sum(w * np.abs(path.velocities[k - 1:k + 1]), axis=1).max())
            assert dist.min() >= path.deviation[k] - 1e-12
            assert dist.min() <= path.deviation[k] + speed * (tk[1] - tk[0]) + 1e-12
            assert path.deviation[k] <= np.sum(w * np.abs(path.via_offset[k])) + 1e-12
            assert np.allclose(path.joints_at(c[k]) - q[k], path.via_offset[k], atol=1e-9)


def test_a_repeated_waypoint_is_an_exact_stop(cobra):
    q = np.array([[-0.5, 1.0, 0.02], [0.0, 1.4, 0.05], [0.0, 1.4, 0.05], [0.4, 0.8, 0.1]])
    path = blend_via_points(cobra, q)
    assert path.deviation[1] == 0.0 and path.deviation[2] == 0.0
    t = np.linspace(0, path.duration, 20001)
    qs, qd, _ = path.sample(t)
    i = np.argmin(np.abs(qs - q[1]).sum(axis=1))
    assert np.allclose(qs[i], q[1], atol=1e-6) and np.allclose(qd[i], 0.0, atol=1e-2)
    # and without the repetition the arm passes by
    assert blend_via_points(cobra, q[[0, 1, 3]]).deviation[1] > 0.01


def test_blend_caps_the_deviation(cobra):
    q = [[-0.8, 1.0, 0.02], [0.0, 1.6, 0.08], [0.7, 0.6, 0.02], [0.0, 0.3, 0.1]]
    free = blend_via_points(cobra, q)
    assert free.deviation.max() > 0.02
    previous = free.duration
    for cap in (0.02, 0.005, 0.001):
        path = blend_via_points(cobra, q, blend=cap)
        w = np.array(path.weights)
        assert np.all(np.sum(w * np.abs(path.via_offset), axis=1) <= cap * (1 + 1e-9))
        assert np.all(path.deviation <= cap * (1 + 1e-9)) and path.max_deviation == cap
        assert path.duration >= previous * (1 - 1e-9)                # keeping closer costs time
        previous = path.duration


def test_results_are_frozen_and_pickle(cobra):
    path = blend_via_points(cobra, [[0, 1, 0], [0.5, 1, 0], [0.5, 1.5, 0]])
    with pytest.raises(ValueError, match="read-only"):
        path.blend[0] = 1.0
    again = pickle.loads(pickle.dumps(path))
    assert again == path and isinstance(again, BlendedPath)
    with pytest.raises(ValueError, match="read-only"):
        again.times[0] = 1.0
    assert "without stopping" in path.summary()


# ---------------------------------------------------------------- checked on the exact geometry
@pytest.fixture(scope="module")
def fig15():
    scene = sl.load_scene("fig15_elbow_change")
    robot = sl.load_robot(scene.robot)
    return robot, scene, sl.plan(robot, scene, safe=True)


def test_the_brief_s_margin_does_not_reach_fig15(fig15):
    """plan(..., safe=True, margin=0.005) finds no path in fig15_elbow_change (the gap next to the
    blue post is narrower): the tests below use the safe plan with margin 0."""
    robot, scene, res = fig15
    assert not sl.plan(robot, scene, safe=True, margin=0.005).reached
    assert res.reached and res.switches == 1


def test_the_blended_plan_is_certified_and_the_bound_holds(fig15):
    robot, scene, res = fig15
    path = blend_via_points(robot, res.joints)
    rr = time_parameterize(robot, res.joints)
    assert path.duration < 0.5 * rr.cycle_time                     # 76 grid waypoints: no 75 stops
    check = verify_trajectory(robot, scene, path)
    assert check.safe and check.clearance >= 0 and "clear" in check.describe()
    # the bound against dense sampling of the real motion (an independent oracle)
    t = np.linspace(0.0, path.duration, 100001)
    q = path.joints_at(t)
    dense = configuration_clearance(robot, scene, q[:, 0], q[:, 1], q[:, 2]).clearance
    assert dense.min() >= check.clearance
    assert dense.min() <= check.clearance + check.motion.tolerance / 2 + 1e-6
    at = path.joints_at(check.worst_time)                           # the worst sample's time is right
    assert np.allclose(at, check.motion.worst.configuration, atol=1e-9)
    # the samples: every blend cut so that no link point moves more than the tolerance between two
    ts = trajectory_samples(robot, path)
    assert ts[0] == 0.0 and ts[-1] == path.duration and np.all(np.diff(ts) > 0)
    assert np.array_equal(check.times, ts)


@pytest.mark.parametrize("name", ["fig15_elbow_change", "cobra600_elbow_ring", "paper_fig08"])
def test_the_blended_motion_does_not_depend_on_rounding(name):
    """The same motion for waypoints moved by rounding-size amounts (1e-14, relative): what another
    machine's arithmetic does to them.  On these safe plans the damped fixed-point iteration of the
    durations oscillates at its first damping: its end moved fig15's cycle time by 2 % and the largest
    via-point miss from 25 to 33 mm (notebook 07 printed another number on another machine), and
    cobra600_elbow_ring's cycle by 0.7 %."""
    scene = sl.load_scene(name)
    robot = sl.load_robot(scene.robot)
    q = np.asarray(sl.plan(robot, scene, safe=True).joints)
    ref = blend_via_points(robot, q)
    rng = np.random.default_rng(7)
    for _ in range(4):
        other = blend_via_points(robot, q * (1 + 1e-14 * rng.standard_normal(q.shape)))
        assert other.duration == pytest.approx(ref.duration, rel=1e-9)
        assert np.allclose(other.durations, ref.durations, rtol=1e-8, atol=1e-12)
        assert np.allclose(other.deviation, ref.deviation, rtol=1e-7, atol=1e-10)


def test_blending_the_shortcut_cuts_a_corner_into_the_blue_post(fig15):
    """A real finding: the shortcut path (5 waypoints) is safe when the arm stops at its corners, but
    blended it swings link 2 into the blue post.  verify_trajectory says so; dense sampling agrees; a
    stop at that corner, or a cap on the deviation, makes it safe again."""
    robot, scene, res = fig15
    short = sl.shortcut(robot, scene, res.joints).joints
    assert sl.verify_motion(robot, scene, short).safe
    assert verify_trajectory(robot, scene, time_parameterize(robot, short)).safe
    path = blend_via_points(robot, short)
    check = verify_trajectory(robot, scene, path)
    assert not check.safe and check.motion.worst.obstacle == "blue post" and check.motion.worst.link == "link2"
    assert check.describe().startswith("collides: link2")
    t = np.linspace(0.0, path.duration, 50001)
    q = path.joints_at(t)
    dense = configuration_clearance(robot, scene, q[:, 0], q[:, 1], q[:, 2]).clearance
    assert dense.min() < -0.005 and dense.min() >= check.clearance
    k = int(np.argmin(np.abs(path.times - check.worst_time)))       # the corner it cuts
    stop = np.insert(short, k, short[k], axis=0)
    assert verify_trajectory(robot, scene, blend_via_points(robot, stop)).safe
    capped = blend_via_points(robot, short, blend=0.02)
    assert verify_trajectory(robot, scene, capped).safe


def test_a_rest_to_rest_motion_checks_as_verify_motion(fig15):
    robot, scene, res = fig15
    timed = time_parameterize(robot, res.joints)
    check = verify_trajectory(robot, scene, timed)
    plain = sl.verify_motion(robot, scene, res.joints)
    assert check.clearance == plain.clearance and check.safe == plain.safe
    # the time of the worst sample, from the fraction of its trapezoid segment back to seconds
    at = timed.joints_at(check.worst_time)
    assert np.allclose(at, plain.worst.configuration, atol=1e-9)
    assert 0 < check.worst_time < timed.cycle_time


# ---------------------------------------------------------------- Cartesian straight lines
def _distance_to_segment(p, a, b):
    ab = b - a
    u = np.clip((p - a) @ ab / (ab @ ab), 0, 1)
    return np.linalg.norm(p - (a + u[:, None] * ab), axis=1)


@pytest.mark.parametrize("elbow", [1, 2])
def test_the_tool_stays_on_the_line(cobra, elbow):
    rng = np.random.default_rng(11 + elbow)
    lo, hi = _limits_box(cobra)
    done = 0
    while done < 12:
        qa, qb = rng.uniform(lo, hi, (2, 3))
        qa[1], qb[1] = (abs(qa[1]), abs(qb[1])) if elbow == 1 else (-abs(qa[1]), -abs(qb[1]))
        try:
            q = cartesian_line(cobra, qa, qb)
        except ValueError:
            continue                                     # a line that leaves the reach: tested below
        done += 1
        p = cobra.fk(q[:, 0], q[:, 1], q[:, 2])
        a, b = cobra.fk(*qa), cobra.fk(*qb)
        assert np.array_equal(q[0], qa) and np.array_equal(q[-1], qb)
        assert _distance_to_segment(p, a, b).max() < 1e-9
        assert np.all(np.sign(q[1:-1, 1]) == (1 if elbow == 1 else -1))
        s = np.linalg.norm(p - a, axis=1) / np.linalg.norm(b - a)
        assert np.allclose(s, np.linspace(0, 1, len(q)), atol=1e-9)    # equal steps along the line
        assert np.all(cobra.joints_within_limits(q[:, 0], q[:, 1], q[:, 2]))
        # executed straight in joint space between the rows, the tool stays within the tolerance
        assert line_deviation(cobra, q) <= 1e-4
        assert sl.verify_motion(cobra, [], q).safe


def test_joint_interpolation_moves_the_tool_on_an_arc(cobra):
    """θ1 alone turns by Δ: the tool runs on a circle of radius r, the chord's sagitta is r (1 - cos(Δ/2))."""
    qa, qb = np.array([-0.6, 0.9, 0.05]), np.array([0.6, 0.9, 0.05])
    r = float(np.hypot(*cobra.fk(*qa)[:2]))
    assert line_deviation(cobra, [qa, qb]) == pytest.approx(r * (1 - math.cos(0.6)), rel=1e-9)
    q = cartesian_line(cobra, qa, qb, n=21)
    assert line_deviation(cobra, q) < 0.01 * line_deviation(cobra, [qa, qb])
    assert line_deviation(cobra, cartesian_line(cobra, qa, qb, tolerance=1e-5)) <= 1e-5


@pytest.mark.parametrize("qa, qb, match", [
    ([1.3, -0.82, 0.1], [-1.29, -1.88, 0.1], r"elbow 2 reaches at s = 0\.3.*θ1 limit; elbow 1 reaches it, so the "
                                             r"elbow would have to change"),
    ([-1.5, -2.28, 0.1], [1.03, -0.8, 0.1], r"at s = 0\.1.*θ2 limit$"),
    ([0.3, 1.0, 0.1], [0.3, -1.0, 0.1], "q_b = .* is elbow 2 but the line follows elbow 1"),
], ids=["elbow-change", "theta2-limit", "other-elbow"])
def test_a_line_the_arm_cannot_follow_is_a_clear_error(cobra, qa, qb, match):
    with pytest.raises(sl.InputError, match=match):
        cartesian_line(cobra, qa, qb)


def test_a_line_through_the_inner_hole_is_out_of_reach():
    robot = sl.load_robot("paper_scara")                         # θ2 up to 170°: the hole is reached first
    qa, qb = robot.ik([0.3, -0.3], [0.01, 0.01], [0.1, 0.1])[0][0]          # elbow 1 of both points
    with pytest.raises(sl.InputError, match=r"leaves what elbow 1 reaches at s = 0\.\d+ .*: (out of reach|θ2 limit)"):
        cartesian_line(robot, qa, qb, n=101)


@pytest.mark.parametrize("kwargs, match", [
    (dict(n=1), "n must be from 2"), (dict(n=10**6), r"n must be from 2 \(the two ends\) to 100,000"), (dict(n=2.5), "n must be"), (dict(tolerance=0), "tolerance must be positive"),
    (dict(q_a=[0, 1]), "q_a must be three"), (dict(q_b="abc"), "q_b must be three"), (dict(elbow=3), "elbow must be"),
], ids=["n-one", "n-huge", "n-fraction", "tolerance-zero", "qa-two", "qb-str", "elbow-three"])
def test_cartesian_line_names_a_bad_argument(cobra, kwargs, match):
    args = dict(q_a=[0.0, 1.0, 0.05], q_b=[0.3, 1.2, 0.05])
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        cartesian_line(cobra, args.pop("q_a"), args.pop("q_b"), **args)


# ---------------------------------------------------------------- bad input, drawings
def test_bad_input_is_a_clear_error(cobra):
    for joints, match in ((None, "joints"), ([[0, 0]], r"\(N, 3\)"), ([[0, np.nan, 0]], "joints must be finite")):
        with pytest.raises(ValueError, match=match):
            blend_via_points(cobra, joints)
    q = [[0, 1, 0], [1, 1, 0]]
    for kw, match in ((dict(blend=0), "blend must be positive"), (dict(blend="1"), "blend must be a number"),
                      (dict(velocity_limits=(1, 0, 1)), "velocity_limits must be positive"),
                      (dict(acceleration_limits=(1, 2)), "acceleration_limits")):
        with pytest.raises(ValueError, match=match):
            blend_via_points(cobra, q, **kw)
    with pytest.raises(ValueError, match="robot must be a Scara"):
        blend_via_points("cobra600", q)
    with pytest.raises(ValueError, match="path must be a TimedPath"):
        verify_trajectory(cobra, [], q)
    with pytest.raises(ValueError, match="tolerance"):
        verify_trajectory(cobra, [], blend_via_points(cobra, q), tolerance=1e-9)
    with pytest.raises(ValueError, match="samples must be a positive integer"):
        line_deviation(cobra, q, samples=0)


def test_the_drawings_return_their_artists(cobra):
    import matplotlib.pyplot as plt
    from scara_lib.plotting.trajectory import draw_joint_speeds, draw_tool_paths
    q = [[-0.5, 1.2, 0.05], [0.0, 1.5, 0.05], [0.4, 0.9, 0.1]]
    fig, (ax1, ax2) = plt.subplots(1, 2)
    lines = draw_joint_speeds(time_parameterize(cobra, q), ax=ax1, label="rest-to-rest")
    lines += draw_joint_speeds(blend_via_points(cobra, q), ax=ax1, label="blended", linestyle="--")
    assert len(lines) == 6 and all(np.nanmax(ln.get_ydata()) <= 100 + 1e-6 for ln in lines)
    art = draw_tool_paths(cobra, [q[:2], cartesian_line(cobra, q[0], q[1])], ax=ax2, labels=["joint", "line"])
    assert len(art) >= 4
    plt.close(fig)


# ---------------------------------------------------------------- the manipulability along a motion
def test_draw_manipulability_draws_sin_theta2_of_the_sampled_motion():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scara_lib import load_robot, time_parameterize
    from scara_lib.plotting import draw_manipulability

    robot = load_robot("cobra600")
    timed = time_parameterize(robot, [[0.0, 1.5, 0.1], [0.5, -1.5, 0.1], [0.2, -0.4, 0.15]])
    fig, ax = plt.subplots()
    (line,) = draw_manipulability(robot, [timed], ax=ax, labels=["path"], samples=501)
    t = np.linspace(0.0, timed.cycle_time, 501)
    q = timed.sample(t)[0]
    # |det J| / (a c) = |sin θ2| (det J = -a c sin θ2), computed here without the Jacobian
    np.testing.assert_allclose(line.get_xdata(), t)
    np.testing.assert_allclose(line.get_ydata(), np.abs(np.sin(q[:, 1])), atol=1e-12)
    assert ax.get_legend() is not None and [x.get_text() for x in ax.get_legend().get_texts()] == ["path"]
    with pytest.raises(sl.InputError, match="2 paths but 1 labels"):
        draw_manipulability(robot, [timed, timed], ax=ax, labels=["one"])
    plt.close(fig)


def test_draw_tool_paths_names_a_bad_argument():
    import matplotlib.pyplot as plt
    from scara_lib.plotting import draw_tool_paths

    robot = sl.load_robot("cobra600")
    q = [[0.0, 1.0, 0.05], [0.3, 1.2, 0.05]]
    for kwargs, match in ((dict(paths=[]), "paths is empty"), (dict(paths=[q, q], labels=["one"]), "2 paths but 1 labels"),
                          (dict(paths=[[0.0, 1.0, 0.05]]), r"paths\[0\] must have shape \(N, 3\)"),
                          (dict(paths=[q], samples=0), "samples must be a positive integer")):
        with pytest.raises(ValueError, match=match):
            draw_tool_paths(robot, **kwargs)
    plt.close("all")
