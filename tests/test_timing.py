"""Timed motion (scara_lib.timing): the textbook trapezoid for one joint, an
independent scan over the ramp fraction as the oracle for synchronised segments,
sampled speeds and accelerations within the limits, and clear errors."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import scara_lib as sl
from scara_lib.timing import segment_time, time_parameterize, trapezoid_time


@pytest.fixture(scope="module")
def cobra():
    return sl.load_robot("cobra600")


def _oracle_time(delta, v, a, n=200_001):
    """min over ρ of the smallest T that satisfies every joint's speed and acceleration
    constraint for that ρ (written from the constraints, not from the library)."""
    rho = np.linspace(1e-6, 0.5, n)
    T = np.zeros_like(rho)
    for dk, vk, ak in zip(np.abs(delta), v, a):
        T = np.maximum(T, dk / (vk * (1 - rho)))
        T = np.maximum(T, np.sqrt(dk / (ak * rho * (1 - rho))))
    return float(T.min())


def test_the_robot_files_carry_the_limits(cobra):
    v, a = cobra.velocity_limits, cobra.acceleration_limits
    assert np.allclose(np.degrees(v[:2]), [386.0, 720.0]) and v[2] == pytest.approx(1.1)
    assert all(x > 0 for x in a)
    paper = sl.load_robot("paper_scara")
    assert paper.velocity_limits is not None and paper.acceleration_limits is not None


@pytest.mark.parametrize("d, v, a, expected", [
    (1.0, 1.0, 1.0, 2.0), (3.0, 1.0, 1.0, 4.0), (0.25, 1.0, 1.0, 1.0), (0.0, 2.0, 5.0, 0.0),
    (2.0, 0.5, 4.0, 2.0 / 0.5 + 0.5 / 4.0),
])
def test_trapezoid_time_by_hand(d, v, a, expected):
    assert trapezoid_time(d, v, a) == pytest.approx(expected)
    assert trapezoid_time(-d, v, a) == pytest.approx(expected)


@pytest.mark.parametrize("joint", [0, 1, 2])
@pytest.mark.parametrize("distance", [1e-4, 0.01, 0.3, 2.0])
def test_a_one_joint_move_takes_the_trapezoid_time(cobra, joint, distance):
    q0 = np.array([0.0, 0.5, 0.05])
    q1 = q0.copy()
    q1[joint] += distance if joint < 2 else min(distance, 0.15)
    timed = time_parameterize(cobra, [q0, q1])
    expected = trapezoid_time(q1[joint] - q0[joint], cobra.velocity_limits[joint], cobra.acceleration_limits[joint])
    assert timed.cycle_time == pytest.approx(expected, rel=1e-9)


def test_synchronised_segments_match_the_oracle_and_respect_the_limits():
    rng = np.random.default_rng(20261215)
    for _ in range(40):
        v = rng.uniform(0.5, 8.0, 3)
        a = rng.uniform(1.0, 40.0, 3)
        delta = rng.normal(0.0, 1.0, 3) * rng.choice([0.001, 0.1, 1.0, 3.0], 3)
        (T,), (rho,) = segment_time([delta], v, a)
        assert T == pytest.approx(_oracle_time(delta, v, a), rel=1e-4)
        assert T >= max(trapezoid_time(d, vk, ak) for d, vk, ak in zip(delta, v, a)) * (1 - 1e-12)
        # the profile meets every limit (with rounding)
        assert np.all(np.abs(delta) / ((1 - rho) * T) <= v * (1 + 1e-9))
        assert np.all(np.abs(delta) / (rho * (1 - rho) * T * T) <= a * (1 + 1e-9))


def test_sampled_motion_reaches_every_waypoint_within_the_limits(cobra):
    rng = np.random.default_rng(7)
    lo = np.array([cobra.theta1_limits[0], cobra.theta2_limits[0], cobra.d_limits[0]])
    hi = np.array([cobra.theta1_limits[1], cobra.theta2_limits[1], cobra.d_limits[1]])
    q = rng.uniform(lo, hi, (12, 3))
    q[5] = q[4]                                       # a waypoint repeated: a segment that does not move
    timed = time_parameterize(cobra, q)
    assert timed.times[0] == 0.0 and np.all(np.diff(timed.times) >= 0) and timed.durations[4] == 0.0
    qs, qd, qdd = timed.sample(timed.times)
    assert np.allclose(qs, q, atol=1e-12)
    t = np.linspace(0.0, timed.cycle_time, 20001)
    qs, qd, qdd = timed.sample(t)
    v, a = np.array(cobra.velocity_limits), np.array(cobra.acceleration_limits)
    assert np.all(np.abs(qd) <= v * (1 + 1e-9))
    assert np.all(np.abs(qdd) <= a * (1 + 1e-9))
    assert np.all(timed.peak_velocity() <= v * (1 + 1e-9)) and np.all(timed.peak_acceleration() <= a * (1 + 1e-9))
    # velocity is the derivative of position (a finite-difference check away from the joints)
    dt = t[1] - t[0]
    fd = np.gradient(qs, dt, axis=0)
    inner = np.all(np.abs(np.diff(qd, axis=0)) < 0.05 * v, axis=1)
    assert np.allclose(fd[1:][inner], qd[1:][inner], atol=1e-2 * v.max())
    # at least one joint uses its full speed or acceleration on every moving segment (the time is minimal)
    moving = timed.durations > 0
    d = np.abs(np.diff(q, axis=0))[moving]
    T, rho = timed.durations[moving], timed.ramp[moving]
    use_v = d / ((1 - rho) * T)[:, None] / v
    use_a = d / (rho * (1 - rho) * T ** 2)[:, None] / a
    assert np.all(np.maximum(use_v, use_a).max(axis=1) > 1 - 1e-6)


def test_a_planned_path_gets_a_real_cycle_time(cobra):
    res = sl.plan(cobra, sl.load_scene("fig08_environment"))
    timed = time_parameterize(cobra, res.joints)
    assert len(timed.times) == len(res.joints)
    assert 0.5 < timed.cycle_time < 60.0
    assert "waypoints in" in timed.summary()
    # one cell move is short: the joints never reach full speed, so the accelerations set
    # the time (halving them lengthens the motion by sqrt 2) and the speeds do not
    weak = time_parameterize(cobra, res.joints, acceleration_limits=np.array(cobra.acceleration_limits) / 2)
    assert weak.cycle_time == pytest.approx(math.sqrt(2) * timed.cycle_time, rel=1e-6)
    slow = time_parameterize(cobra, res.joints, velocity_limits=np.array(cobra.velocity_limits) / 2)
    assert slow.cycle_time == pytest.approx(timed.cycle_time, rel=1e-9)
    assert np.all(timed.peak_velocity() < np.array(cobra.velocity_limits))
    with pytest.raises(ValueError, match="read-only"):
        timed.times[0] = 1.0


def test_bad_input_is_a_clear_error(cobra):
    for joints, match in ((None, "joints"), ("abc", "joints"), ([[0, 0]], r"\(N, 3\)"), ([], r"\(N, 3\)"),
                          ([[0, np.nan, 0]], "joints must be finite")):
        with pytest.raises(ValueError, match=match):
            time_parameterize(cobra, joints)
    for kw, match in ((dict(velocity_limits=(1, 0, 1)), "velocity_limits must be positive"),
                      (dict(velocity_limits="fast"), "velocity_limits"),
                      (dict(acceleration_limits=(1, 2)), "acceleration_limits"),
                      (dict(acceleration_limits=(1, -2, 3)), "acceleration_limits must be positive")):
        with pytest.raises(ValueError, match=match):
            time_parameterize(cobra, [[0, 0, 0], [1, 0, 0]], **kw)
    bare = dataclasses.replace(cobra, velocity_limits=None)
    with pytest.raises(ValueError, match="the robot file gives none"):
        time_parameterize(bare, [[0, 0, 0], [1, 0, 0]])
    with pytest.raises(ValueError, match="robot must be a Scara"):
        time_parameterize("cobra600", [[0, 0, 0]])
    with pytest.raises(ValueError, match="Scara.velocity_limits"):
        dataclasses.replace(cobra, velocity_limits=(1.0, -1.0, 1.0))


def test_a_robot_file_with_bad_motion_fields_is_an_error(tmp_path):
    import json
    obj = json.loads((sl.data.DATA_DIR / "robots" / "cobra600.json").read_text())
    obj["motion"]["max_speed"]["theta1_deg_s"] = -5
    f = tmp_path / "r.json"
    f.write_text(json.dumps(obj))
    with pytest.raises(ValueError, match="motion.max_speed.theta1_deg_s"):
        sl.load_robot(f)
    obj["motion"]["max_speed"]["theta1_deg_s"] = 5
    obj["motion"]["max_speed"]["theta_1"] = 5
    f.write_text(json.dumps(obj))
    with pytest.raises(ValueError, match="unknown field 'motion.max_speed.theta_1'"):
        sl.load_robot(f)
