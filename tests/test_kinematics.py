"""Symbolic and numeric SCARA kinematics (eqs. 1-10, 22, 23)."""
import numpy as np
import pytest
import sympy as sp

from scara_lib import IKReason, solution_of
from scara_lib import symbolic as S
from scara_lib.kinematics import numeric

def random_q(robot, n, seed):
    rng = np.random.default_rng(seed)
    return (rng.uniform(*robot.theta1_limits, n), rng.uniform(*robot.theta2_limits, n),
            rng.uniform(*robot.d_limits, n))


# ---------------------------------------------------------------- symbolic model
def test_T3_closed_form_translation():
    T3 = S.T3()
    assert sp.simplify(T3[0, 3] - (S.a * sp.cos(S.theta1) + S.c * sp.cos(S.theta1 + S.theta2))) == 0
    assert sp.simplify(T3[1, 3] - (S.a * sp.sin(S.theta1) + S.c * sp.sin(S.theta1 + S.theta2))) == 0
    assert sp.simplify(T3[2, 3] - (S.b - S.e - S.d)) == 0
    # the tool frame points down (Rx(π)): z3 = -z0
    assert T3[2, 2] == -1


def test_fk_ik_residual_is_zero_symbolically():
    assert S.fk_ik_residual() == (0, 0, 0)


def test_T0_inverse_is_the_rigid_inverse_and_not_the_transpose():
    T0, Ti = S.T0(), S.T0_inverse()
    assert sp.simplify(T0 * Ti - sp.eye(4)) == sp.zeros(4, 4)
    R, t = T0[:3, :3], T0[:3, 3]
    assert sp.simplify(Ti[:3, :3] - R.T) == sp.zeros(3, 3)
    assert sp.simplify(Ti[:3, 3] + R.T * t) == sp.zeros(3, 1)
    err = S.T0_transpose_error()
    assert err[:3, :3] == sp.zeros(3, 3)          # rotation block agrees
    assert err[3, :3] != sp.zeros(1, 3)           # translation lands in the bottom row


def test_to_e_rejects_unknown_name():
    with pytest.raises(ValueError, match="unknown name"):
        S.to_e("T4")


def test_symbolic_equals_lambdified_at_random_configurations(robot):
    t1, t2, d = random_q(robot, 20, seed=1)
    subs_par = {S.a: robot.a, S.b: robot.b, S.c: robot.c, S.e: robot.e}
    T3n = robot.T3(t1, t2, d)
    for k in range(5):
        vals = {S.theta1: t1[k], S.theta2: t2[k], S.d: d[k], **subs_par}
        T3s = np.array(S.T3().subs(vals).evalf(), dtype=float)
        T2s = np.array(S.T2().subs(vals).evalf(), dtype=float)
        np.testing.assert_allclose(T3n[k], T3s, atol=1e-12)
        np.testing.assert_allclose(robot.T2(t1[k], t2[k]), T2s, atol=1e-12)


# ---------------------------------------------------------------- numeric FK
def test_fk_matches_hand_derived_closed_form(robot):
    t1, t2, d = random_q(robot, 1000, seed=2)
    p = robot.fk(t1, t2, d)
    a, c = robot.a, robot.c
    np.testing.assert_allclose(p[:, 0], a * np.cos(t1) + c * np.cos(t1 + t2), atol=1e-12)
    np.testing.assert_allclose(p[:, 1], a * np.sin(t1) + c * np.sin(t1 + t2), atol=1e-12)
    np.testing.assert_allclose(p[:, 2], robot.b - robot.e - d, atol=1e-12)


def test_cobra600_reference_values(cobra):
    r = cobra
    np.testing.assert_allclose(r.fk(0, 0, 0), [0.600, 0.0, 0.387], atol=1e-12)
    np.testing.assert_allclose(r.fk(np.pi / 2, -np.pi / 2, 0.21), [0.275, 0.325, 0.177], atol=1e-12)


def test_fk_broadcasts_any_shape(robot):
    p = robot.fk(np.zeros((4, 1, 2)), np.linspace(0, 1, 3)[:, None], 0.1)
    assert p.shape == (4, 3, 2, 3)
    T = robot.T3(np.zeros((2, 5)), 0.3, 0.0)
    assert T.shape == (2, 5, 4, 4)
    np.testing.assert_allclose(T[..., 3, :], np.broadcast_to([0, 0, 0, 1], (2, 5, 4)))


def test_homogeneous_transforms_are_rigid(robot):
    t1, t2, d = random_q(robot, 50, seed=3)
    for T in (robot.T1(t1), robot.T2(t1, t2), robot.T3(t1, t2, d)):
        R = T[..., :3, :3]
        np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), np.broadcast_to(np.eye(3), R.shape), atol=1e-12)
        Ti = np.linalg.inv(T)
        np.testing.assert_allclose(T @ Ti, np.broadcast_to(np.eye(4), T.shape), atol=1e-12)


# ---------------------------------------------------------------- numeric IK
def test_fk_of_ik_is_identity_for_both_branches(robot):
    t1, t2, d = random_q(robot, 5000, seed=4)
    p = robot.fk(t1, t2, d)
    q, valid, reason = robot.ik(p[:, 0], p[:, 1], p[:, 2])
    assert q.shape == (2, 5000, 3) and valid.shape == reason.shape == (2, 5000)
    for k in range(2):
        finite = np.isfinite(q[k, :, 0])
        assert finite.all()
        np.testing.assert_allclose(robot.fk(*q[k].T), p, atol=1e-9)
    # the branch that has the sampled θ2's sign gives back the sampled joints
    k = np.where(t2 >= 0, 0, 1)
    got = q[k, np.arange(5000)]
    np.testing.assert_allclose(got, np.stack([t1, t2, d], -1), atol=1e-9)
    assert valid[k, np.arange(5000)].all()
    assert (q[0, :, 1] >= 0).all() and (q[1, :, 1] <= 0).all()


def test_ik_flags_out_of_reach(robot):
    lo, hi = robot.reach()
    q, valid, reason = robot.ik([hi + 0.01, lo * 0.5, 0.0], [0.0, 0.0, 0.0], [0.2, 0.2, 0.2])
    assert not valid[:, :2].any()
    assert (reason[:, :2] == IKReason.OUT_OF_REACH).all()
    assert np.isnan(q[:, :2, :2]).all()


def test_ik_flags_each_joint_limit(cobra):
    r = cobra                    # θ1 ±105°, θ2 ±157.5°, d in [0, 0.21]
    z_ok = r.b - r.e - 0.1
    # θ1 limit: a point straight behind the robot (θ1 ≈ 180° for both elbows)
    q, valid, reason = r.ik(-0.5, 0.0, z_ok)
    assert reason.tolist() == [IKReason.THETA1_LIMIT] * 2
    # θ2 limit: a point close to the base needs |θ2| > 157.5°
    p = r.fk(0.0, np.radians(165.0), 0.1)
    q, valid, reason = r.ik(*p)
    assert reason.tolist() == [IKReason.THETA2_LIMIT] * 2
    # d limit: a point above the top of the stroke, and one below its bottom
    for zz in (r.b - r.e + 0.01, r.b - r.e - 0.22):
        q, valid, reason = r.ik(0.4, 0.1, zz)
        assert reason.tolist() == [IKReason.D_LIMIT] * 2
    # one valid, one invalid: θ1 of solution 2 beyond +105°
    p = r.fk(np.radians(100.0), np.radians(60.0), 0.05)
    q, valid, reason = r.ik(*p)
    assert valid.tolist() == [True, False] and reason[1] == IKReason.THETA1_LIMIT
    assert IKReason(reason[1]).label == "θ1 limit"


def test_ik_reason_labels():
    assert [IKReason(k).label for k in range(5)] == ["ok", "out of reach", "θ1 limit", "θ2 limit", "d limit"]


@pytest.mark.parametrize("deg, expected", [(0, 1), (90, 1), (180, 1), (270, 2), (-90, 2), (-180, 1), (359, 2)])
def test_branch_classification(deg, expected):
    assert solution_of(np.radians(deg)) == expected


def test_ik_at_theta2_zero_gives_one_solution_twice(robot):
    # arm stretched out: the end effector at a + c from the z0 axis, both solutions coincide
    p = robot.fk(0.2, 0.0, 0.1)
    assert np.hypot(p[0], p[1]) == pytest.approx(robot.a + robot.c, abs=1e-12)
    q, valid, reason = robot.ik(*p)
    np.testing.assert_allclose(q[0], q[1], atol=1e-6)
    np.testing.assert_allclose(q[0], [0.2, 0.0, 0.1], atol=1e-6)
    assert valid.tolist() == [True, True] and reason.tolist() == [IKReason.OK] * 2
    assert solution_of(q[:, 1]).tolist() == [1, 1]


def test_ik_at_theta2_pi_gives_one_solution_twice_beyond_the_theta2_limit(robot):
    # arm folded back (θ2 = π): the end effector at |a - c| from the z0 axis; both IK
    # solutions coincide at θ2 = π, solution 1 (θ2 in [0°, 180°]).  Both robots stop
    # θ2 short of π (paper_scara ±170°, cobra600 ±157.5°): the point is in reach but
    # neither solution is valid, and the reason is the θ2 limit.
    assert robot.theta2_limits[1] < np.pi
    expect = np.array([0.2, np.pi, 0.1])
    p = robot.fk(*expect)
    assert np.hypot(p[0], p[1]) == pytest.approx(abs(robot.a - robot.c), abs=1e-12)
    q, valid, reason = robot.ik(*p)
    np.testing.assert_allclose(q[0], expect, atol=1e-6)
    np.testing.assert_allclose(q[1], expect, atol=1e-6)
    assert valid.tolist() == [False, False]
    assert reason.tolist() == [IKReason.THETA2_LIMIT] * 2
    assert solution_of(q[:, 1]).tolist() == [1, 1]
    # the contrast: folded up to the limit itself, solution 1 is still valid
    _, valid, _ = robot.ik(*robot.fk(0.2, robot.theta2_limits[1], 0.1))
    assert valid[0]


# ---------------------------------------------------------------- T0 and its inverse, numerically
def test_T0_inverse_round_trips_points_and_transpose_does_not():
    f = numeric()
    c1, c2, c3 = 0.7, 0.65, 0.01
    T0, T0i = f["T0"](c1, c2, c3), f["T0_inverse"](c1, c2, c3)
    rng = np.random.default_rng(5)
    p0 = np.c_[rng.uniform(-0.6, 0.6, (100, 3)), np.ones(100)]
    pe = p0 @ T0.T
    np.testing.assert_allclose(pe @ T0i.T, p0, atol=1e-12)
    back_with_transpose = pe @ T0       # (T0ᵀ · p_e) for each row, the paper's eq. 22
    assert np.abs(back_with_transpose - p0).max() > 0.1
    # "e" axes: x_e along -y0, y_e along +x0, origin of "e" at frame-0 point (-c1, c2, -c3)
    np.testing.assert_allclose(T0i @ [0, 0, 0, 1], [-c1, c2, -c3, 1], atol=1e-12)
    np.testing.assert_allclose(T0 @ [0, -1, 0, 0], [1, 0, 0, 0], atol=1e-12)


# ---------------------------------------------------------------- link shapes
def test_link_segments_follow_the_frames(robot):
    t1, t2, d = 0.4, -0.7, 0.08
    seg = robot.link_segments(t1, t2, d)
    assert set(seg) == {"base", "link1", "link2", "link3"}
    ee = robot.fk(t1, t2, d)
    j2 = robot.T2(t1, t2)[:3, 3]
    np.testing.assert_allclose(seg["link1"][1], j2, atol=1e-12)          # link 1 ends at joint 2
    np.testing.assert_allclose(seg["link2"][1][:2], ee[:2], atol=1e-12)  # link 2 ends over the quill
    np.testing.assert_allclose(seg["link3"][0], ee, atol=1e-12)          # the quill's tip is the end effector
    top = seg["link3"][1]
    assert top[2] > ee[2] and np.allclose(top[:2], ee[:2])               # the quill rises vertically
    # the quill's top rises as d shrinks
    assert robot.link_segments(t1, t2, 0.0)["link3"][1][2] > robot.link_segments(t1, t2, 0.2)["link3"][1][2]
    np.testing.assert_allclose(seg["base"][0], [0, 0, 0])


def test_link_points_lie_inside_their_capsules(robot):
    pts = robot.link_points(np.array([0.1, -0.3]), 0.5, 0.05, spacing=0.01)
    seg = robot.link_segments(np.array([0.1, -0.3]), 0.5, 0.05)
    for name, P in pts.items():
        p0, p1, r = seg[name]
        assert P.shape[0] == 2 and P.shape[-1] == 3
        ax = p1 - p0
        u = np.clip(np.einsum("knj,kj->kn", P - p0[:, None], ax) / np.einsum("kj,kj->k", ax, ax)[:, None], 0, 1)
        dist = np.linalg.norm(P - (p0[:, None] + u[..., None] * ax[:, None]), axis=-1)
        assert dist.max() <= r + 1e-9
        assert dist.min() < 1e-9                 # the axis itself is sampled


def test_link_points_rejects_bad_spacing(robot):
    with pytest.raises(ValueError, match="spacing"):
        robot.link_points(0, 0, 0, spacing=0)
