"""Symbolic and numeric SCARA kinematics (eqs. 1-10, 22, 23); a robot no caller can change."""
import copy
import dataclasses
import json
import pickle
import sys

import numpy as np
import pytest
import sympy as sp

from scara_lib import IKReason, load_robot, solution_of
from scara_lib import symbolic as S
from scara_lib.data import DATA_DIR, robot_from_dict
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


# ---------------------------------------------------------------- the derivations kept on disk
#: every builder whose result is kept on disk, with its arguments
ON_DISK = [("T2", ()), ("T3", ()), ("end_effector", ()), ("horizontal_reach", ()),
           ("T0_inverse", ()), ("T0_transpose_error", ()), ("to_e", ("T3",)),
           ("ik_solution", ()), ("fk_ik_residual", ()), ("jacobian", ()), ("jacobian_det", ())]


def _uncached(name):
    """The builder behind the process's lru_cache: the disk cache, then sympy."""
    return getattr(S, name).__wrapped__


def _entry(where, name, args=()):
    return where / f"symbolic-{S._source_key()}" / ("-".join([name, *args]) + ".srepr")


@pytest.mark.parametrize("name, args", ON_DISK, ids=[n for n, _ in ON_DISK])
def test_what_the_disk_gives_back_is_what_sympy_derives(name, args, tmp_path, monkeypatch):
    monkeypatch.setenv("SCARA_LIB_CACHE_DIR", str(tmp_path))
    derived = _uncached(name).__wrapped__(*args)          # sympy's work, no cache at all
    written = _uncached(name)(*args)                      # derives and writes the entry
    entry = _entry(tmp_path, name, args)
    assert entry.read_text(encoding="utf-8") == sp.srepr(derived)
    read = _uncached(name)(*args)                         # read back from the entry
    assert read is not written
    assert sp.srepr(read) == sp.srepr(derived) and read == derived
    assert type(read) is type(derived)


def test_a_later_process_reads_the_entry_instead_of_deriving(tmp_path, monkeypatch):
    # an entry that sympy would never derive shows that it is what was read
    monkeypatch.setenv("SCARA_LIB_CACHE_DIR", str(tmp_path))
    entry = _entry(tmp_path, "horizontal_reach")
    entry.parent.mkdir(parents=True)
    entry.write_text(sp.srepr(S.a + 7 * S.c), encoding="utf-8")
    assert _uncached("horizontal_reach")() == S.a + 7 * S.c


@pytest.mark.parametrize("damage", ["ImmutableDenseMatrix([[cos(Symbol('theta1'", "1", "[Integer(1)]",
                                    "{'theta1': 2}", "__import__('os').getcwd()", ""])
def test_a_damaged_entry_is_derived_again_and_replaced(damage, tmp_path, monkeypatch):
    monkeypatch.setenv("SCARA_LIB_CACHE_DIR", str(tmp_path))
    entry = _entry(tmp_path, "T2")
    entry.parent.mkdir(parents=True)
    entry.write_text(damage, encoding="utf-8")
    assert _uncached("T2")() == S.T2()
    assert entry.read_text(encoding="utf-8") == sp.srepr(S.T2())


def test_an_unusable_cache_only_means_deriving(tmp_path, monkeypatch):
    blocker = tmp_path / "a file"
    blocker.write_text("not a directory")
    monkeypatch.setenv("SCARA_LIB_CACHE_DIR", str(blocker))
    assert _uncached("T2")() == S.T2()
    assert blocker.read_text() == "not a directory"
    monkeypatch.setenv("SCARA_LIB_CACHE_DIR", "")       # empty: nothing is kept
    assert S.cache_dir() is None
    assert _uncached("T2")() == S.T2()


def test_an_argument_never_becomes_a_path(tmp_path, monkeypatch):
    # were the name a path, "to_e-../../../evil.srepr" would lead out of the entries to a
    # file of someone else's choosing, evaluated before to_e could refuse the name
    monkeypatch.setenv("SCARA_LIB_CACHE_DIR", str(tmp_path))
    (_entry(tmp_path, "to_e-..")).with_suffix("").mkdir(parents=True)
    (tmp_path / "evil.srepr").write_text("Integer(1)")
    with pytest.raises(ValueError, match="unknown name"):
        _uncached("to_e")("../../../evil")
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["evil.srepr", f"symbolic-{S._source_key()}",
                                                           "to_e-.."]


def test_the_cache_follows_the_source_and_sympy(monkeypatch):
    key = S._source_key()
    assert key == S._source_key.__wrapped__()
    monkeypatch.setattr(sp, "__version__", sp.__version__ + ".other")
    assert S._source_key.__wrapped__() != key


def test_the_default_cache_is_the_users(monkeypatch, tmp_path):
    monkeypatch.delenv("SCARA_LIB_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    if sys.platform != "win32":
        assert S.cache_dir() == tmp_path / "scara_lib"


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


# ---------------------------------------------------------------- the Jacobian
def test_the_jacobian_is_the_hand_derived_one_and_its_determinant_minus_a_c_sin_theta2():
    t1, t2 = S.theta1, S.theta2
    by_hand = sp.Matrix([[-S.a * sp.sin(t1) - S.c * sp.sin(t1 + t2), -S.c * sp.sin(t1 + t2), 0],
                         [S.a * sp.cos(t1) + S.c * sp.cos(t1 + t2), S.c * sp.cos(t1 + t2), 0],
                         [0, 0, -1]])
    assert sp.simplify(S.jacobian() - by_hand) == sp.zeros(3, 3)
    assert sp.simplify(S.jacobian_det() + S.a * S.c * sp.sin(t2)) == 0
    # the planar block alone: a·c·sin θ2 (Lynch & Park ch. 5)
    assert sp.simplify(S.jacobian()[:2, :2].det() - S.a * S.c * sp.sin(t2)) == 0


def test_the_lambdified_jacobian_is_the_numeric_derivative_of_fk(robot):
    t1, t2, d = random_q(robot, 200, seed=7)
    J = robot.jacobian(t1, t2, d)
    assert J.shape == (200, 3, 3)
    h = 1e-6
    for k in range(3):
        step = [np.zeros(200)] * 3
        step[k] = np.full(200, h)
        plus = robot.fk(t1 + step[0], t2 + step[1], d + step[2])
        minus = robot.fk(t1 - step[0], t2 - step[1], d - step[2])
        np.testing.assert_allclose(J[:, :, k], (plus - minus) / (2 * h), atol=1e-8)


def test_the_jacobian_broadcasts_and_its_determinant_is_the_manipulability(robot):
    J = robot.jacobian(np.zeros((4, 1)), np.linspace(-3, 3, 5), 0.1)
    assert J.shape == (4, 5, 3, 3)
    w = robot.manipulability(np.zeros((4, 1)), np.linspace(-3, 3, 5), 0.1)
    assert w.shape == (4, 5)
    np.testing.assert_allclose(w, np.abs(np.linalg.det(J)), atol=1e-12)
    np.testing.assert_allclose(w, np.sqrt(np.linalg.det(J @ np.swapaxes(J, -1, -2))), atol=1e-9)
    # singular stretched (θ2 = 0) and folded (θ2 = π); largest, a·c, at θ2 = ±π/2
    np.testing.assert_allclose(robot.manipulability(0.3, [0.0, np.pi, -np.pi], 0.0), 0.0, atol=1e-15)
    np.testing.assert_allclose(robot.manipulability(0.3, [np.pi / 2, -np.pi / 2], 0.0), robot.a * robot.c, rtol=1e-12)
    # at the singularity J loses a rank: no joint speed moves the end effector along the stretched arm
    Js = robot.jacobian(0.4, 0.0, 0.0)
    assert np.linalg.matrix_rank(Js) == 2
    along = robot.fk(0.4, 0.0, 0.0)[:2] / np.linalg.norm(robot.fk(0.4, 0.0, 0.0)[:2])
    np.testing.assert_allclose(along @ Js[:2, :2], 0.0, atol=1e-12)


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


# ---------------------------------------------------------------- a robot is immutable
def _pristine_robot(name):
    """The robot as its file says, built without the loader's cache."""
    p = DATA_DIR / "robots" / f"{name}.json"
    return robot_from_dict(json.loads(p.read_text()), where=str(p))


HOSTILE_ON_ROBOT = {
    "links.clear": lambda r: r.links.clear(),
    "links[link1] = None": lambda r: r.links.__setitem__("link1", None),
    "links.pop": lambda r: r.links.pop("link2"),
    "links.update": lambda r: r.links.update({}),
    "robot.a = 5": lambda r: setattr(r, "a", 5.0),
    "link2.radius = 0": lambda r: setattr(r.links["link2"], "radius", 0.0),
    "local_points[0, 0] = 9": lambda r: r.links["link3"].local_points(0.01).__setitem__((0, 0), 9.0),
    "links._items = {}": lambda r: setattr(r.links, "_items", {}),
}


@pytest.mark.parametrize("attack", HOSTILE_ON_ROBOT.values(), ids=HOSTILE_ON_ROBOT.keys())
def test_a_loaded_robot_survives_a_hostile_caller(attack):
    robot = load_robot("cobra600")
    with pytest.raises((AttributeError, TypeError, ValueError, dataclasses.FrozenInstanceError)):
        attack(robot)
    assert load_robot("cobra600") == _pristine_robot("cobra600")
    assert len(load_robot("cobra600").links) == 4


@pytest.mark.parametrize("name", ["cobra600", "paper_scara"])
def test_a_robot_is_still_copyable_picklable_and_equal(name):
    robot = load_robot(name)
    assert pickle.loads(pickle.dumps(robot)) == robot
    assert copy.deepcopy(robot) == robot
    assert dict(robot.links) == dict(_pristine_robot(name).links)
    # a replaced robot is a new, valid, equally frozen robot
    other = dataclasses.replace(robot, links={k: v for k, v in robot.links.items() if k != "base"})
    assert "base" not in other.links and "base" in robot.links
    with pytest.raises(AttributeError):
        other.links.clear()


@pytest.mark.parametrize("attack", [
    pytest.param(lambda m: m.pop("fk"), id="pop"),
    pytest.param(lambda m: m.__setitem__("fk", None), id="setitem"),
    pytest.param(lambda m: m.__delitem__("T3"), id="delitem"),
    pytest.param(lambda m: m.clear(), id="clear"),
])
def test_the_lambdified_functions_cannot_be_replaced(attack, cobra):
    with pytest.raises((AttributeError, TypeError, ValueError)):
        attack(numeric())
    assert {"fk", "T1", "T2", "T3", "T0", "T0_inverse"} <= set(numeric())
    np.testing.assert_allclose(cobra.fk(0, 0, 0), [0.600, 0.0, 0.387], atol=1e-12)


@pytest.mark.parametrize("change, match", [
    (dict(a=1e300), "not the size of a robot"), (dict(c=float("inf")), "finite"),
    (dict(b=float("nan")), "Scara.b"), (dict(e=-1.0), "must not be negative"),
    (dict(a=-1.0), "positive"), (dict(d_limits=(0.0, 1e9)), "not the stroke"),
    (dict(theta1_limits=(1.0, -1.0)), "reversed"), (dict(theta2_limits=(0, 7.0)), r"within \[-π, π\]"),
    (dict(a=True), "must be a number"), (dict(a=np.bool_(True)), "must be a number"),
    (dict(a=1 + 0j), "must be a number"), (dict(links={"x": 1}), "Capsule"),
], ids=lambda v: repr(v)[:28] if isinstance(v, dict) else None)
def test_absurd_robots_are_refused_when_built(cobra, change, match):
    with pytest.raises(ValueError, match=match):
        dataclasses.replace(cobra, **change)


# ---------------------------------------------------------------- numbers, and what is not one
@pytest.mark.parametrize("scalar", [np.float32, np.float64, np.int64, np.int8], ids=lambda t: t.__name__)
def test_numpy_scalars_are_numbers(cobra, scalar):
    one, zero = scalar(1), scalar(0)
    np.testing.assert_allclose(cobra.fk(one, zero, zero), cobra.fk(1.0, 0.0, 0.0), atol=1e-12)
    np.testing.assert_allclose(cobra.T3(one, zero, zero), cobra.T3(1.0, 0.0, 0.0), atol=1e-12)
    np.testing.assert_allclose(cobra.T2(one, one), cobra.T2(1.0, 1.0), atol=1e-12)
    q, valid, reason = cobra.ik(zero, scalar(0.5) if scalar(0.5) else one, zero)
    q_ref, valid_ref, reason_ref = cobra.ik(0.0, float(scalar(0.5) or 1), 0.0)
    np.testing.assert_allclose(q, q_ref, atol=1e-6)
    assert valid.tolist() == valid_ref.tolist() and reason.tolist() == reason_ref.tolist()
    # a robot built from numpy scalars holds plain floats
    r = dataclasses.replace(cobra, a=scalar(1), d_limits=(zero, cobra.d_limits[1]))
    assert r.a == 1.0 and type(r.a) is float and all(type(v) is float for v in r.d_limits)


NOT_NUMBERS = {"None": None, "'0.3'": "0.3", "[0.1, None]": [0.1, None], "dict": {"a": 1}, "True": True,
               "object()": object()}
#: (call with the bad value first, the name the message must give)
KINEMATICS_CALLS = {
    "fk": (lambda r, v: r.fk(v, 0.0, 0.0), "theta1"),
    "fk d": (lambda r, v: r.fk(0.0, 0.0, v), "d"),
    "ik": (lambda r, v: r.ik(v, 0.0, 0.2), "x"),
    "ik z": (lambda r, v: r.ik(0.3, 0.0, v), "z"),
    "T1": (lambda r, v: r.T1(v), "theta1"),
    "T3": (lambda r, v: r.T3(v, 0.0, 0.0), "theta1"),
    "link_segments": (lambda r, v: r.link_segments(v, 0.0, 0.0), "theta1"),
    "jacobian": (lambda r, v: r.jacobian(0.0, v, 0.0), "theta2"),
    "manipulability": (lambda r, v: r.manipulability(0.0, 0.0, v), "d"),
}


@pytest.mark.parametrize("bad", NOT_NUMBERS.values(), ids=NOT_NUMBERS.keys())
@pytest.mark.parametrize("call, name", KINEMATICS_CALLS.values(), ids=KINEMATICS_CALLS.keys())
def test_kinematics_refuses_what_is_not_a_number(cobra, call, name, bad):
    with pytest.raises(ValueError, match=f"^{name} must"):
        call(cobra, bad)


def test_arrays_that_do_not_broadcast_are_an_error(cobra):
    with pytest.raises(ValueError, match="do not broadcast"):
        cobra.fk([0.1, 0.2], [0.1, 0.2, 0.3], 0.0)
    with pytest.raises(ValueError, match="do not broadcast"):
        cobra.ik([0.1, 0.2], [0.1, 0.2, 0.3], 0.2)
