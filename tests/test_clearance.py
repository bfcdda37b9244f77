"""Exact clearance (scara_lib.collision.clearance) and the certified check of a
path's executed motion (scara_lib.collision.motion), against brute force."""
import math

import numpy as np
import pytest

from scara_lib import Box, load_robot, load_scene, plan
from scara_lib.collision.clearance import (MOVING_LINKS, as_box_arrays, configuration_clearance, cspace_slice,
                                           min_clearance_over_boxes, moving_link_segments, point_box_distance,
                                           segment_box_distance, signed_segment_box_distance)
from scara_lib.collision.motion import link_travel, max_point_speed, samples_needed, verify_motion

LO, HI = np.zeros(3), np.array([1.0, 0.5, 2.0])


def _dense_points(p0, p1, n):
    t = np.linspace(0.0, 1.0, n)
    return p0[..., None, :] + t[:, None] * (p1 - p0)[..., None, :]


def _phi(P, lo, hi):
    """Signed distance of points to a box: outside distance, minus depth inside."""
    out = point_box_distance(P, lo, hi)
    inside = np.max(np.maximum(lo - P, P - hi), axis=-1)
    return np.where(out > 0, out, inside)


# ---------------------------------------------------------------- segment-box distance
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_segment_box_distance_matches_dense_oracle(seed):
    rng = np.random.default_rng(seed)
    n, m = 1500, 1001
    p0 = rng.uniform(-2, 3, (n, 3))
    # a third of the segments degenerate or axis-parallel, like the robot's links
    p1 = rng.uniform(-2, 3, (n, 3))
    p1[: n // 6] = p0[: n // 6]
    p1[n // 6: n // 3, 2] = p0[n // 6: n // 3, 2]
    exact = segment_box_distance(p0, p1, LO, HI)
    oracle = point_box_distance(_dense_points(p0, p1, m), LO, HI).min(axis=1)
    # the oracle samples points at most L / (m - 1) apart, so it overshoots by <= half of that
    err = np.linalg.norm(p1 - p0, axis=1) / (m - 1) / 2
    assert np.all(exact <= oracle + 1e-12)
    assert np.all(oracle - exact <= err + 1e-12)
    signed = signed_segment_box_distance(p0, p1, LO, HI)
    s_oracle = _phi(_dense_points(p0, p1, m), LO, HI).min(axis=1)
    assert np.all(signed <= s_oracle + 1e-12)
    assert np.all(s_oracle - signed <= err + 1e-12)
    assert np.array_equal(signed > 0, exact > 0) and np.all(signed[exact > 0] == exact[exact > 0])


def test_segment_box_distance_broadcasts_over_boxes():
    rng = np.random.default_rng(5)
    p0, p1 = rng.uniform(-1, 2, (50, 1, 3)), rng.uniform(-1, 2, (50, 1, 3))
    lo = rng.uniform(-1, 1, (4, 3))
    hi = lo + rng.uniform(0.1, 0.5, (4, 3))
    d = segment_box_distance(p0, p1, lo, hi)
    assert d.shape == (50, 4)
    for k in range(4):
        np.testing.assert_allclose(d[:, k], segment_box_distance(p0[:, 0], p1[:, 0], lo[k], hi[k]), atol=1e-15)


@pytest.mark.parametrize("p0, p1, expected", [
    ((2.0, -1.0, 0.5), (2.0, 3.0, 0.5), 1.0),                # parallel to the face x = 1, 1 m away
    ((1.5, 0.1, -1.0), (1.5, 0.4, 3.0), 0.5),                # parallel to an edge direction (z)
    ((-1.0, 0.25, 1.0), (2.0, 0.25, 1.0), 0.0),              # crossing through the box
    ((1.0, -1.0, 1.0), (1.0, 2.0, 1.0), 0.0),                # lying in the face x = 1
    ((2.0, 0.0, 1.0), (1.0, 0.0, 1.0), 0.0),                 # ending on the face x = 1 (touching)
    ((1.0, 0.5, -1.0), (1.0, 0.5, 3.0), 0.0),                # along an edge
    ((2.0, 1.5, 3.0), (1.0, 0.5, 2.0), 0.0),                 # ending on the corner (1, 0.5, 2)
    ((0.2, 0.1, 0.3), (0.8, 0.4, 1.9), 0.0),                 # fully inside
    ((3.0, 2.5, 4.0), (3.0, 2.5, 4.0), math.sqrt(12.0)),     # degenerate: a point off the corner
    ((0.5, 0.2, 3.0), (0.5, 0.2, 3.0), 1.0),                 # degenerate: a point above the top face
    ((2.0, 1.5, 3.0), (5.0, 4.5, 6.0), math.sqrt(3.0)),      # far along the diagonal: nearest end to corner
    ((3.0, -1.0, 1.0), (-1.0, 3.0, 1.0), 0.5 / math.sqrt(2)),  # skew past the z-edge at (1, 0.5), line x + y = 2
])
def test_segment_box_distance_hand_cases(p0, p1, expected):
    assert segment_box_distance(p0, p1, LO, HI) == pytest.approx(expected, abs=1e-12)
    assert segment_box_distance(p1, p0, LO, HI) == pytest.approx(expected, abs=1e-12)


def test_signed_distance_inside_is_minus_depth():
    # through the box along x at y = 0.1, z = 1: deepest points are 0.1 from the face y = 0
    assert signed_segment_box_distance((-1, 0.1, 1.0), (2, 0.1, 1.0), LO, HI) == pytest.approx(-0.1)
    # along the box's long axis through its centre: depth min(0.5, 0.25) = 0.25
    assert signed_segment_box_distance((0.5, 0.25, -1), (0.5, 0.25, 3), LO, HI) == pytest.approx(-0.25)
    # a diagonal through the inside: deepest point is the centre (0.5, 0.25, 1), depth 0.25
    assert signed_segment_box_distance((0, 0, 0), (1, 0.5, 2), LO, HI) == pytest.approx(-0.25)
    # touching a face from outside: 0, not negative
    assert signed_segment_box_distance((2.0, 0.2, 1.0), (1.0, 0.2, 1.0), LO, HI) == 0.0


def test_bad_shapes_name_the_argument():
    with pytest.raises(ValueError, match="p1"):
        segment_box_distance([0, 0, 0], [0, 0], LO, HI)
    with pytest.raises(ValueError, match="lo"):
        signed_segment_box_distance([0, 0, 0], [1, 0, 0], 0.0, HI)


# ---------------------------------------------------------------- configurations
def test_configuration_clearance_hand_value():
    robot = load_robot("cobra600")                 # stretched along +x: link 2 from x = 0.325 to 0.6, z = 0.412
    post = Box((0.40, 0.10, 0.0), (0.50, 0.20, 0.50), "post")
    cc = configuration_clearance(robot, [post], 0.0, 0.0, 0.0)
    # link 2: 0.10 m gap to the face y = 0.1, radius 0.05; link 1: corner (0.325..0.4, 0.1) gap 0.125, r 0.06
    assert float(cc.clearance) == pytest.approx(0.10 - 0.05, abs=1e-12)
    assert MOVING_LINKS[int(cc.link)] == "link2" and int(cc.box) == 0
    per_link = {name: float(min_clearance_over_boxes(p0, p1, r, [post])[0])
                for name, (p0, p1, r) in moving_link_segments(robot, 0.0, 0.0, 0.0).items()}
    assert per_link["link1"] == pytest.approx(math.hypot(0.075, 0.10) - 0.06, abs=1e-12)
    assert per_link["link3"] == pytest.approx(math.hypot(0.10, 0.10) - 0.015, abs=1e-12)
    # a box through link 2's axis: -(depth of the axis + radius); the axis at y = 0 is 0.05 deep
    block = Box((0.40, -0.05, 0.30), (0.50, 0.05, 0.50), "block")
    assert float(configuration_clearance(robot, [block], 0.0, 0.0, 0.0).clearance) == pytest.approx(-0.05 - 0.05)


def test_moving_link_segments_match_link_segments():
    robot = load_robot("paper_scara")
    rng = np.random.default_rng(3)
    q = [rng.uniform(-3, 3, 100), rng.uniform(-3, 3, 100), rng.uniform(0, 0.3, 100)]
    ours, ref = moving_link_segments(robot, *q), robot.link_segments(*q)
    assert list(ours) == list(MOVING_LINKS)
    for name in MOVING_LINKS:
        for k in (0, 1):
            np.testing.assert_allclose(ours[name][k], ref[name][k], atol=1e-15)


def test_no_boxes_is_infinite_clearance():
    robot = load_robot("cobra600")
    cc = configuration_clearance(robot, [], [0.0, 0.1], 0.2, 0.0)
    assert np.all(np.isinf(cc.clearance)) and np.all(cc.box == -1)
    check = verify_motion(robot, [], [[0, 0, 0], [0.1, 0.2, 0.0]])
    assert check.safe and check.clearance == math.inf and check.describe() == "clear: no obstacles"


# ---------------------------------------------------------------- motion
def _dense_min(robot, boxes, joints, tolerance, factor=10):
    """Clearance minimum over each segment sampled ``factor`` times more densely."""
    q = np.asarray(joints, float)
    if len(q) == 1:
        return float(configuration_clearance(robot, boxes, *q.T).clearance.min())
    n = samples_needed(robot, q[:-1], q[1:], tolerance) * factor
    cfg = np.concatenate([q[i] + np.linspace(0, 1, n[i] + 1)[:, None] * (q[i + 1] - q[i]) for i in range(len(n))])
    return float(configuration_clearance(robot, boxes, *cfg.T).clearance.min())


def _assert_certified(robot, boxes, joints, tolerance):
    check = verify_motion(robot, boxes, joints, tolerance=tolerance)
    dense = _dense_min(robot, boxes, joints, tolerance)
    assert check.clearance <= dense + 1e-12
    assert check.clearance >= dense - tolerance - 1e-9
    if len(joints) > 1:
        assert check.segment_clearance.shape == (len(joints) - 1,)
        assert check.segment_clearance.min() == pytest.approx(check.clearance, abs=1e-15)
    return check


def test_max_point_speed_and_samples():
    robot = load_robot("paper_scara")        # a = 0.40, c = 0.30, link 2 radius 0.04, quill 0.015
    R1, R2 = max_point_speed(robot)
    assert R1 == pytest.approx(0.40 + 0.30 + 0.04) and R2 == pytest.approx(0.30 + 0.04)
    n = samples_needed(robot, np.zeros((2, 3)), [[0.1, -0.2, 0.05], [0, 0, 0]], 1e-3)
    assert n.tolist() == [math.ceil((0.1 * R1 + 0.2 * R2 + 0.05) / 1e-3), 1]
    # the bound is a real bound: no link point moves farther than |Δθ1| R1 + |Δθ2| R2 + |Δd|
    rng = np.random.default_rng(8)
    qa = rng.uniform([-2.9, -2.9, 0], [2.9, 2.9, 0.3], (600, 3))
    qb = qa + rng.normal(0, 1e-3, (600, 3))
    bound = np.abs(qb - qa) @ [R1, R2, 1.0]
    pa, pb = robot.link_points(*qa.T, spacing=0.025), robot.link_points(*qb.T, spacing=0.025)
    for name in MOVING_LINKS:
        assert np.all(np.linalg.norm(pb[name] - pa[name], axis=-1).max(axis=-1) <= bound * (1 + 1e-9) + 1e-15)


def test_link_travel_hand_values():
    robot = load_robot("paper_scara")   # a = 0.40, c = 0.30; link 1's axis 0.40 long, link 2's 0.30
    # θ1 alone, stretched: the arm turns as one, its tip at a + c
    assert link_travel(robot, [0.0, 0.0, 0.0], [0.1, 0.0, 0.0]) == pytest.approx(0.1 * 0.70)
    # folded back (θ2 = π), θ1 alone: the tip is at a - c, the elbow farther out, at a
    assert link_travel(robot, [0.0, math.pi, 0.0], [0.1, math.pi, 0.0]) == pytest.approx(0.1 * 0.40)
    # θ2 = 90°, Δθ2 = -Δθ1: link 2 keeps its direction and translates with the elbow; the quill adds Δd
    # along z, at right angles: sqrt((0.1 a)² + 0.05²)
    q = [0.0, math.pi / 2, 0.0]
    assert link_travel(robot, q, [0.1, math.pi / 2 - 0.1, 0.05]) == pytest.approx(math.hypot(0.04, 0.05))
    # θ2 alone, at 90°: link 2 turns about the elbow, its tip by 0.1 c
    assert link_travel(robot, q, [0.0, math.pi / 2 + 0.1, 0.0]) == pytest.approx(0.1 * 0.30)
    # a motion that sweeps θ2 through 0 takes the stretched arm's speed, not the ends'
    sweep = link_travel(robot, [0.0, -0.5, 0.0], [0.2, 0.5, 0.0])
    assert sweep == pytest.approx(math.sqrt((0.2 * 0.4) ** 2 + (1.2 * 0.3) ** 2 + 2 * 0.2 * 1.2 * 0.4 * 0.3))
    assert link_travel(robot, np.zeros((2, 3)), [[0.1, 0.0, 0.0], [0.0, 0.0, -0.2]]).tolist() == \
        pytest.approx([0.07, 0.2])


def test_link_travel_refuses_bad_input():
    from scara_lib._checks import InputError
    robot = load_robot("cobra600")
    with pytest.raises(InputError, match=r"shape \(\.\.\., 3\)"):
        link_travel(robot, [0.0, 0.0], [0.1, 0.0])
    with pytest.raises(InputError, match="broadcast together"):
        link_travel(robot, np.zeros((2, 3)), np.zeros((3, 3)))
    with pytest.raises(InputError, match="q_b must be a number"):
        link_travel(robot, [0.0, 0.0, 0.0], None)
    with pytest.raises(InputError, match="robot must be a Scara"):
        link_travel("cobra600", [0.0, 0.0, 0.0], [0.1, 0.0, 0.0])


@pytest.mark.parametrize("name", ["paper_scara", "cobra600"])
def test_link_travel_is_the_axes_largest_speed(name):
    """No point of a moving link's axis travels farther along a straight joint motion than
    link_travel says (its path measured over fine steps), which is never more than
    max_point_speed's sum (the samples' bound) and close to what the fastest point travels."""
    robot = load_robot(name)
    R1, R2 = max_point_speed(robot)
    rng = np.random.default_rng(5)
    qa = rng.uniform([-2.9, -2.9, 0], [2.9, 2.9, 0.3], (300, 3))
    dq = rng.normal(0, 0.2, (300, 3))
    bound = link_travel(robot, qa, qa + dq)
    assert bound.shape == (300,) and np.all(bound <= np.abs(dq) @ [R1, R2, 1.0])
    t = np.linspace(0, 1, 9)[:, None]

    def axis_points(q):
        segs = moving_link_segments(robot, *q.T)
        return np.concatenate([p0[:, None] + t * (p1 - p0)[:, None] for p0, p1, _ in segs.values()], axis=1)

    prev, travelled = axis_points(qa), 0.0
    for i in range(1, 65):
        cur = axis_points(qa + dq * i / 64)
        travelled = travelled + np.linalg.norm(cur - prev, axis=-1)                      # (300, points)
        prev = cur
    most = travelled.max(axis=1)
    assert np.all(most <= bound * (1 + 1e-9))
    assert np.median(most / bound) > 0.97


def test_link_travel_bounds_how_fast_the_clearance_changes():
    """What the certifiers rely on: along a motion the clearance changes by at most
    link_travel times the fraction of the motion (radii included: only the axes count)."""
    robot = load_robot("cobra600")
    rng = np.random.default_rng(11)
    boxes = [Box(lo, lo + rng.uniform(0.05, 0.3, 3), f"b{k}")
             for k, lo in enumerate(rng.uniform([-0.7, -0.7, 0.0], [0.5, 0.5, 0.4], (6, 3)))]
    qa = rng.uniform([-1.8, -2.7, 0.0], [1.8, 2.7, 0.21], (200, 3))
    qb = qa + rng.normal(0, 0.15, (200, 3))
    s = np.linspace(0, 1, 201)
    q = qa[:, None] + s[None, :, None] * (qb - qa)[:, None]
    cl = configuration_clearance(robot, boxes, q[..., 0], q[..., 1], q[..., 2]).clearance        # (200, 201)
    rate = np.abs(np.diff(cl, axis=1)).max(axis=1) / (s[1] - s[0])
    bound = link_travel(robot, qa, qb)
    assert np.all(rate <= bound * (1 + 1e-9) + 1e-12)
    assert np.max(rate / bound) > 0.9            # some motion comes close: the bound is not loose


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_verify_motion_random_paths(seed):
    rng = np.random.default_rng(seed)
    robot = load_robot("cobra600" if seed % 2 else "paper_scara")
    boxes = [Box(lo, lo + rng.uniform(0.05, 0.2, 3), f"b{k}")
             for k, lo in enumerate(rng.uniform([-0.6, -0.6, 0.1], [0.6, 0.6, 0.5], (4, 3)))]
    lim = np.array([robot.theta1_limits, robot.theta2_limits, robot.d_limits])
    joints = rng.uniform(lim[:, 0], lim[:, 1], (6, 3))
    tol = [5e-4, 2e-3, 1e-2, 5e-3][seed]
    _assert_certified(robot, boxes, joints, tol)


def test_single_waypoint_is_one_configuration():
    robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    check = verify_motion(robot, scene, [scene.start])
    exact = float(configuration_clearance(robot, scene, *np.array(scene.start)[:, None]).clearance[0])
    assert check.samples == 1 and check.segment_clearance.shape == (0,)
    assert check.clearance == pytest.approx(exact - 2.5e-4) and check.worst.where == "waypoint 0"


PLAN_SCENES = ["fig08_environment", "paper_fig08", "fig14_path_a", "fig14_path_b",
               "fig15_elbow_change", "cobra600_elbow_ring"]


@pytest.fixture(scope="module")
def plans():
    out = {}
    for name in PLAN_SCENES:
        scene = load_scene(name)
        robot = scene.load_robot()
        out[name] = (robot, scene, plan(robot, scene))
    return out


@pytest.mark.parametrize("name", PLAN_SCENES)
def test_verify_motion_real_plans(plans, name):
    robot, scene, result = plans[name]
    assert result.reached
    check = _assert_certified(robot, scene, result.joints, 5e-4)
    assert check.within_limits


@pytest.mark.parametrize("name", PLAN_SCENES)
def test_the_paper_rule_keeps_every_waypoint_off_the_boxes(plans, name):
    """The rule refuses a pose whose links overlap the boxes grown to whole cells: no waypoint overlaps a box."""
    robot, scene, result = plans[name]
    assert result.motion.waypoint_clearance.min() >= -1e-9


def test_the_known_collision_between_waypoints(plans):
    """The elbow ring at 2 cm: two waypoints that touch the post (its faces lie on cell faces), and link 2's
    round end dips into it on the arc between them: the motion the rule never checks."""
    robot, scene, result = plans["cobra600_elbow_ring"]
    check = verify_motion(robot, scene, result.joints)
    w = check.worst
    assert not check.safe and check.describe().startswith("collides: link2 ")
    assert (w.link, w.obstacle) == ("link2", "post")
    assert 0.05 < -w.clearance * 1e3 < 0.5 and 0.2 < w.fraction < 0.8
    assert min(check.waypoint_clearance[w.segment], check.waypoint_clearance[w.segment + 1]) >= -1e-9
    assert check.clearance == pytest.approx(w.clearance - check.tolerance / 2)


def test_a_gap_below_the_tolerance_is_not_certified(plans):
    """Fig. 15 at 2 cm: link 2 passes the blue post 0.13 mm away, less than tolerance / 2 = 0.25 mm."""
    robot, scene, result = plans["fig15_elbow_change"]
    check = verify_motion(robot, scene, result.joints)
    assert 0 < check.worst.clearance < check.tolerance / 2 and check.clearance < 0 and not check.safe
    assert check.describe().startswith("not certified: ") and check.worst.obstacle == "blue post"
    fine = verify_motion(robot, scene, result.joints, tolerance=1e-4)
    assert fine.safe and fine.clearance > 0


@pytest.mark.parametrize("name", ["fig08_environment", "paper_fig08", "fig14_path_a", "fig14_path_b"])
def test_clear_plans_are_safe(plans, name):
    robot, scene, result = plans[name]
    check = verify_motion(robot, scene, result.joints)
    assert check.safe and check.describe().startswith("clear: ")


def test_joint_limits_are_checked_at_waypoints():
    robot = load_robot("cobra600")
    check = verify_motion(robot, [], [[0, 0, 0], [0, 3.0, 0]])      # θ2 = 3 rad > 157.5°
    assert not check.safe and check.limit_violations == (1,) and "joint limits" in check.describe()


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("joints", [np.zeros((3, 2)), np.zeros(3), np.zeros((0, 3)), [[0, 0, np.nan]],
                                    [[0, 0, np.inf], [0, 0, 0]], "abc", [[0, "x", 0]]])
def test_bad_joints(joints):
    with pytest.raises(ValueError, match="joints"):
        verify_motion(load_robot("cobra600"), [], joints)


@pytest.mark.parametrize("tolerance", [0, -1e-3, np.nan, np.inf, "1", True])
def test_bad_tolerance(tolerance):
    with pytest.raises(ValueError, match="tolerance"):
        verify_motion(load_robot("cobra600"), [], [[0, 0, 0]], tolerance=tolerance)


def test_bad_boxes():
    with pytest.raises(ValueError, match="boxes"):
        verify_motion(load_robot("cobra600"), [((0, 0, 0), (1, 1, 1))], [[0, 0, 0]])
    with pytest.raises(ValueError, match="boxes"):
        as_box_arrays(3)


# ---------------------------------------------------------------- the (θ1, θ2) slice of configuration space
@pytest.mark.parametrize("scene_name, d", [("fig15_elbow_change", 0.1), ("cobra600_elbow_ring", 0.05)])
def test_the_cspace_slice_is_dense_sampling_of_the_arm_at_every_grid_point(scene_name, d):
    """Oracle: each link's axis from the robot's frames (``Scara.link_segments``), 801 points
    along it, and the plain point-to-box distance: its minimum minus the radius is at least
    the exact clearance and at most half a point spacing above it."""
    scene = load_scene(scene_name)
    robot = load_robot(scene.robot)
    cs = cspace_slice(robot, scene, d, n1=41, n2=37)
    assert cs.theta1.shape == (41,) and cs.theta2.shape == (37,) and cs.clearance.shape == (41, 37)
    assert (cs.theta1[0], cs.theta1[-1]) == robot.theta1_limits and (cs.theta2[0], cs.theta2[-1]) == robot.theta2_limits
    assert cs.obstacle.any() and (~cs.obstacle).any()
    lo = np.array([b.lo for b in scene.obstacles])
    hi = np.array([b.hi for b in scene.obstacles])
    rng = np.random.default_rng(5)
    for i, j in zip(rng.integers(0, 41, 60), rng.integers(0, 37, 60)):
        segs = robot.link_segments(cs.theta1[i], cs.theta2[j], d)
        sampled, spacing = np.inf, 0.0
        for name in MOVING_LINKS:
            p0, p1, r = segs[name]
            P = _dense_points(np.asarray(p0, float), np.asarray(p1, float), 801)          # (801, 3)
            gap = np.maximum(np.maximum(lo[None] - P[:, None], P[:, None] - hi[None]), 0.0)  # (801, B, 3)
            inside = np.max(np.maximum(lo[None] - P[:, None], P[:, None] - hi[None]), axis=-1)
            phi = np.where(np.linalg.norm(gap, axis=-1) > 0, np.linalg.norm(gap, axis=-1), inside)
            sampled = min(sampled, float(phi.min()) - r)
            spacing = max(spacing, float(np.linalg.norm(np.subtract(p1, p0))) / 800)
        exact = cs.clearance[i, j]
        assert exact <= sampled + 1e-12 and sampled - exact <= spacing / 2 + 1e-12, (i, j, exact, sampled)


def test_the_cspace_slice_puts_theta1_on_rows_and_theta2_on_columns():
    scene = load_scene("fig15_elbow_change")
    robot = load_robot(scene.robot)
    cs = cspace_slice(robot, scene, 0.2, n1=7, n2=5)
    for i, j in [(0, 4), (6, 0), (3, 2)]:
        one = configuration_clearance(robot, scene, cs.theta1[i], cs.theta2[j], 0.2)
        assert (cs.clearance[i, j], cs.link[i, j], cs.box[i, j]) == (one.clearance, one.link, one.box)


@pytest.mark.parametrize("kwargs, match", [
    (dict(d=0.5), r"^d must be within the robot's stroke \[0, 0\.3\] m, got 0\.5"),
    (dict(d="x"), "^d must"),
    (dict(d=0.1, n1=1), "^n1 must be an integer from 2 to 2001, got 1"),
    (dict(d=0.1, n2=10 ** 6), "^n2 must be an integer from 2 to 2001"),
    (dict(d=0.1, n2=2.5), "^n2 must be an integer"),
])
def test_the_cspace_slice_refuses_bad_arguments(kwargs, match):
    scene = load_scene("fig15_elbow_change")
    with pytest.raises(ValueError, match=match):        # InputError is a ValueError
        cspace_slice(load_robot(scene.robot), scene, **kwargs)


def test_draw_cspace_draws_the_slice_and_the_paths():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scara_lib.plotting import draw_cspace
    scene = load_scene("fig15_elbow_change")
    robot = load_robot(scene.robot)
    cs = cspace_slice(robot, scene, scene.start[2], n1=31, n2=31)
    res = plan(robot, scene, safe=True)
    fig, ax = plt.subplots()
    try:
        artists = draw_cspace(cs, ax=ax, paths={"safe dual grid": res}, start=scene.start, goal=res.joints[-1])
        image = artists[0].get_array()
        assert image.shape == (31, 31, 4)
        assert np.array_equal(image[..., 3] > 0, cs.obstacle.T)          # θ2 up, θ1 across
        (line,) = [a for a in artists if getattr(a, "get_label", lambda: "")() == "safe dual grid"]
        np.testing.assert_allclose(line.get_xydata(), np.degrees(res.joints[:, :2]))
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert "start" in labels and "goal" in labels and any(lb.startswith("C-obstacle at d = ") for lb in labels)
    finally:
        plt.close(fig)
