"""The SCARA fast path of configuration_clearance against the general kernel (the oracle).

``_configuration_clearance_general`` is the old path: the general segment-box
kernel for every (link, box) pair.  The fast path runs that kernel's own
operations on the SCARA's structure (links 1-2 horizontal, the quill vertical),
so batched results must be equal bit for bit (same numpy functions on both
sides); single calls evaluate the end points with ``math`` instead of numpy,
which can differ by an ulp on some builds, so they are held to 1e-12 m (and are
bit-equal where numpy's sin/cos are the C library's, as checked here too).
"""
import dataclasses
import inspect
import math
from pathlib import Path

import numpy as np
import pytest

from scara_lib import Box, load_robot, load_scene
from scara_lib.collision import clearance as C
from scara_lib.collision.clearance import _configuration_clearance_general as general
from scara_lib.collision.clearance import configuration_clearance as fast
from scara_lib.data import BoxArrays, as_box_arrays

SCENES = sorted(p.stem for p in (Path(__file__).resolve().parents[1] / "data" / "scenes").glob("*.json"))
ROBOTS = sorted(p.stem for p in (Path(__file__).resolve().parents[1] / "data" / "robots").glob("*.json"))
ATOL = 1e-12      # single calls (the end points through math instead of numpy)


def _random_q(robot, n, seed, *, beyond=0.0):
    """(3, n) seeded configurations within the joint limits (``beyond``: widened by that much)."""
    rng = np.random.default_rng(seed)
    return np.array([rng.uniform(lo - beyond, hi + beyond, n)
                     for lo, hi in (robot.theta1_limits, robot.theta2_limits, robot.d_limits)])


def _same(a, b):
    """Bitwise equal results: values (NaN-aware), links, boxes, shapes and dtypes."""
    for x, y in zip(a, b):
        assert x.shape == y.shape and x.dtype == y.dtype
        np.testing.assert_array_equal(x, y)


def _close(a, b):
    """Single-call results: values to ATOL, links and boxes equal, same shapes and dtypes."""
    for x, y in zip(a, b):
        assert x.shape == y.shape and x.dtype == y.dtype
    np.testing.assert_allclose(a.clearance, b.clearance, rtol=0, atol=ATOL)
    np.testing.assert_array_equal(a.link, b.link)
    np.testing.assert_array_equal(a.box, b.box)


def _penetrating_q(robot, scene, n, seed):
    """Configurations whose end effector is inside a box's footprint at a height inside the
    box (the quill's axis in the box), plus ones with the quill just beside a box (the
    capsule touching or overlapping while the axis stays outside)."""
    rng = np.random.default_rng(seed)
    B = as_box_arrays(scene)
    out = []
    k = rng.integers(0, len(B.lo), n)
    lo, hi = B.lo[k], B.hi[k]
    zlo = np.maximum(lo[:, 2], robot.b - robot.e - robot.d_limits[1])
    zhi = np.minimum(hi[:, 2], robot.b - robot.e - robot.d_limits[0])
    ok = zlo < zhi
    inside = rng.uniform(lo, hi)
    inside[:, 2] = rng.uniform(zlo, np.where(ok, zhi, zlo + 1e-3))
    beside = inside.copy()
    r3 = robot.links["link3"].radius
    beside[:, 0] = hi[:, 0] + rng.uniform(-0.5, 1.5, n) * r3          # axis at -0.5 r .. 1.5 r outside x = hi
    for pts in (inside[ok], beside[ok]):
        q, valid = robot.ik(pts[:, 0], pts[:, 1], pts[:, 2])[:2]
        out.append(q[valid])
    return np.concatenate(out).T


# ---------------------------------------------------------------- every robot x scene
@pytest.mark.parametrize("name", SCENES)
def test_batched_is_bitwise_the_general_path(name):
    scene = load_scene(name)
    robot = load_robot(scene.robot)
    assert C._fast_structure(robot) is not None
    q = np.concatenate([_random_q(robot, 6000, 1, beyond=0.5), _penetrating_q(robot, scene, 1500, 2)], axis=1)
    a, b = fast(robot, scene, *q), general(robot, scene, *q)
    _same(a, b)
    # the cases asked for are really there: overlaps, the quill's axis inside a box, all links
    assert np.any(b.clearance < 0) and np.any(b.clearance > 0)
    segs = C.moving_link_segments(robot, *q)
    p0, p1, _ = segs["link3"]
    axis_inside = np.zeros(q.shape[1], dtype=bool)
    for lo, hi in zip(*as_box_arrays(scene)[:2]):
        axis_inside |= C.signed_segment_box_distance(p0, p1, lo, hi) < 0
    assert np.any(axis_inside) and np.all(b.clearance[axis_inside] < -robot.links["link3"].radius)
    # every link decides somewhere (in the elbow ring the tall box always meets link 2,
    # which ends on the quill's axis with a larger radius, before the quill)
    assert set(np.unique(b.link)) == ({0, 1} if name == "cobra600_elbow_ring" else {0, 1, 2})


@pytest.mark.parametrize("name", SCENES)
def test_single_calls_match_the_general_path(name):
    scene = load_scene(name)
    robot = load_robot(scene.robot)
    q = np.concatenate([_random_q(robot, 60, 3), _penetrating_q(robot, scene, 30, 4)], axis=1)
    worst = 0.0
    for t1, t2, d in q.T.tolist():
        a, b = fast(robot, scene, t1, t2, d), general(robot, scene, t1, t2, d)
        assert a.clearance.shape == () and a.link.dtype == np.intp and a.box.dtype == np.intp
        _close(a, b)
        worst = max(worst, abs(float(a.clearance) - float(b.clearance)))
    if all(np.sin(v) == math.sin(v) and np.cos(v) == math.cos(v) for v in q[:2].ravel().tolist()):
        assert worst == 0.0             # numpy's sin/cos are libm's here: the same bits


@pytest.mark.parametrize("name", SCENES)
def test_single_equals_batched(name):
    scene = load_scene(name)
    robot = load_robot(scene.robot)
    q = _random_q(robot, 80, 5)
    many = fast(robot, scene, *q)
    for i, (t1, t2, d) in enumerate(q.T.tolist()):
        one = fast(robot, scene, t1, t2, d)
        assert abs(float(one.clearance) - many.clearance[i]) <= ATOL
        assert int(one.link) == many.link[i] and int(one.box) == many.box[i]


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_every_robot_against_every_scene(robot_name):
    """Any robot with any scene's boxes (not only the scene's own robot)."""
    robot = load_robot(robot_name)
    q = _random_q(robot, 3000, 6)
    for name in SCENES:
        scene = load_scene(name)
        _same(fast(robot, scene, *q), general(robot, scene, *q))
        for t1, t2, d in q[:, :15].T.tolist():
            _close(fast(robot, scene, t1, t2, d), general(robot, scene, t1, t2, d))


# ---------------------------------------------------------------- ties, no boxes, shapes
def test_exact_ties_go_to_the_first_box_and_link():
    scene = load_scene("paper_fig08")
    robot = load_robot(scene.robot)
    obs = list(scene.obstacles)
    q = np.concatenate([_random_q(robot, 3000, 7), _penetrating_q(robot, scene, 800, 8)], axis=1)
    for boxes in (obs + obs[:1], obs[:1] + obs, obs + obs, [obs[1], obs[1], obs[1]]):
        a, b = fast(robot, boxes, *q), general(robot, boxes, *q)
        _same(a, b)
        # the duplicate is never reported: the first copy wins the tie
        first = [next(i for i, o in enumerate(boxes) if o == box) for box in boxes]
        assert np.array_equal(np.asarray(first)[a.box], a.box)
        for t1, t2, d in q[:, ::200].T.tolist():
            _close(fast(robot, boxes, t1, t2, d), general(robot, boxes, t1, t2, d))
    # the box (0.30-0.42, -0.06-0.10) split in two halves that touch at x = 0.36:
    # distances to the shared face tie exactly (same numbers on both sides)
    halves = [Box((0.30, -0.06, 0.0), (0.36, 0.10, 0.22)), Box((0.36, -0.06, 0.0), (0.42, 0.10, 0.22))]
    cobra = load_robot("cobra600")
    q = _random_q(cobra, 4000, 9)
    _same(fast(cobra, halves, *q), general(cobra, halves, *q))


def test_no_boxes():
    robot = load_robot("cobra600")
    q = _random_q(robot, 50, 10)
    for boxes in ([], (), BoxArrays(np.zeros((0, 3)), np.zeros((0, 3)), ())):
        a = fast(robot, boxes, *q)
        _same(a, general(robot, boxes, *q))
        assert np.all(a.clearance == np.inf) and np.all(a.link == 0) and np.all(a.box == -1)
        one = fast(robot, boxes, 0.1, 0.2, 0.05)
        _same(one, general(robot, boxes, 0.1, 0.2, 0.05))
        assert one.clearance.shape == () and float(one.clearance) == math.inf and int(one.box) == -1


def test_shapes_and_broadcasting():
    scene = load_scene("fig15_elbow_change")
    robot = load_robot(scene.robot)
    rng = np.random.default_rng(11)
    t1, t2, d = rng.uniform(-2, 2, (7, 1)), rng.uniform(-2, 2, (1, 5)), 0.1
    a = fast(robot, scene, t1, t2, d)
    assert a.clearance.shape == a.link.shape == a.box.shape == (7, 5)
    _same(a, general(robot, scene, t1, t2, d))
    t3, d3 = rng.uniform(-2, 2, (2, 1, 3)), rng.uniform(0, 0.3, (4, 1, 1, 1))
    a = fast(robot, scene, t3, t3[..., ::-1], d3)
    assert a.clearance.shape == (4, 2, 1, 3)
    _same(a, general(robot, scene, t3, t3[..., ::-1], d3))
    # one configuration in every form: Python and numpy scalars, 0-d and size-1 arrays, lists
    q = (0.3, -1.1, 0.12)
    ref = general(robot, scene, *q)
    forms = [q, tuple(np.float64(v) for v in q), tuple(np.float32(v) for v in q), tuple(np.asarray(v) for v in q),
             (np.array([q[0]]), q[1], q[2]), ([q[0]], [[q[1]]], q[2]), (1, 0, 0), (q[0], q[1], np.array([[[q[2]]]]))]
    for f in forms:
        a, b = fast(robot, scene, *f), general(robot, scene, *f)
        _close(a, b)
        assert a.clearance.shape == np.broadcast_shapes(*(np.shape(v) for v in f))
    one = fast(robot, scene, *q)
    assert one.clearance.shape == () and abs(float(one.clearance) - float(ref.clearance)) <= ATOL
    # no configurations at all
    e = fast(robot, scene, np.zeros(0), 0.0, 0.0)
    _same(e, general(robot, scene, np.zeros(0), 0.0, 0.0))
    assert e.clearance.shape == (0,)
    # shapes that do not broadcast: the general path's error
    with pytest.raises(ValueError) as fe:
        fast(robot, scene, np.zeros(2), np.zeros(3), 0.0)
    with pytest.raises(ValueError) as ge:
        general(robot, scene, np.zeros(2), np.zeros(3), 0.0)
    assert str(fe.value) == str(ge.value)


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")    # NaN joints, general path
def test_configurations_the_kernels_do_not_assume():
    """Axes static along a whole block (θ1 = 0: link 1 along x; θ1 + θ2 = 0 for link 2;
    a stroke so long the quill has no length in floating point), non-finite joints: the
    general kernel's per-block choices are followed exactly."""
    scene = load_scene("fig08_environment")
    robot = load_robot(scene.robot)
    n = 300
    rng = np.random.default_rng(12)
    t1 = rng.uniform(-1.5, 1.5, n)
    t2 = rng.uniform(-2, 2, n)
    d = rng.uniform(0, 0.2, n)
    zero = np.zeros(n)
    cases = [(zero, t2, d), (t1, -t1, d), (zero, zero, d), (t1, t2, np.full(n, 1e17)),
             (np.pi / 2 + zero, t2, d)]
    nan = t1.copy()
    nan[::7] = np.nan
    inf = d.copy()
    inf[::5] = np.inf
    cases += [(nan, t2, d), (t1, np.where(np.arange(n) % 3 == 0, np.nan, t2), d), (t1, t2, inf), (t1, -inf, d)]
    for case in cases:
        _same(fast(robot, scene, *case), general(robot, scene, *case))
        for one in np.array(case)[:, :25].T.tolist():
            _close(fast(robot, scene, *one), general(robot, scene, *one))
    # mixed blocks: one static block among moving ones (small blocks exercise it cheaply)
    mixed = (np.concatenate([t1, zero, t1]), np.concatenate([t2, t2, t2]), np.concatenate([d, d, inf]))
    _same(fast(robot, scene, *mixed), general(robot, scene, *mixed))


def test_blocks(monkeypatch):
    """Small blocks: every block decides its own kernel choices, as in the general path."""
    monkeypatch.setattr(C, "_BLOCK", 40)
    scene = load_scene("unreachable_goal")
    robot = load_robot(scene.robot)
    q = _random_q(robot, 1000, 13, beyond=0.3)
    q[0, 40:80] = 0.0                    # a whole block with link 1 along x (y static)
    q[0, 130] = 0.0                      # and one configuration so in a moving block
    q[1, 200:240] = -q[0, 200:240]       # link 2 along x
    q[2, 300] = np.nan
    _same(fast(robot, scene, *q), general(robot, scene, *q))


@pytest.mark.parametrize("name", SCENES)
def test_a_few_configurations_one_by_one_are_the_columns_bits(name, monkeypatch):
    """Up to ``_FEW`` configurations go one by one through the Python kernels from numpy's
    end points: bitwise the column path and the general path, overlaps, the quill's axis
    inside a box and exact ties included; a batch with a configuration the kernels do not assume
    (a link static along an axis, a joint not finite) keeps the column path, whose
    per-block choices the general path shares."""
    scene = load_scene(name)
    robot = load_robot(scene.robot)
    q = np.concatenate([_random_q(robot, 90, 21, beyond=0.5), _penetrating_q(robot, scene, 30, 22)], axis=1)
    q = q[:, :C._FEW]
    taken, few, real = [], C._FEW, C._clearance_few

    def spy(*args):
        out = real(*args)
        taken.append(out is not None)
        return out

    monkeypatch.setattr(C, "_clearance_few", spy)
    for n in (2, 7, q.shape[1]):             # (one configuration takes the math path)
        qn = q[:, :n]
        a = fast(robot, scene, *qn)
        _same(a, general(robot, scene, *qn))
        monkeypatch.setattr(C, "_FEW", 0)
        _same(a, fast(robot, scene, *qn))                  # the column path
        monkeypatch.setattr(C, "_FEW", few)
    assert taken == [True, True, True] and q.shape[1] > 7
    b = general(robot, scene, *q)
    assert np.any(b.clearance < 0) and np.any(b.clearance > 0)
    # exact ties: the first box twice (its copy is never the one reported)
    boxes = list(scene.obstacles) + list(scene.obstacles[:1])
    a = fast(robot, boxes, *q)
    _same(a, general(robot, boxes, *q))
    assert taken[-1] and np.any(a.box == 0) and not np.any(a.box == len(boxes) - 1)
    # configurations the kernels do not assume: the column path, the general path's bits
    for i, j, v in ((0, 3, 0.0), (1, 4, -q[0, 4]), (2, 5, 1e17), (0, 6, np.nan), (2, 2, np.inf)):
        qb = q.copy()
        qb[i, j] = v
        taken.clear()
        with np.errstate(invalid="ignore"):
            _same(fast(robot, scene, *qb), general(robot, scene, *qb))
        assert taken == [False]


# ---------------------------------------------------------------- robots off the structure
def test_a_robot_whose_links_are_not_horizontal_takes_the_general_path(monkeypatch):
    cobra = load_robot("cobra600")
    links = dict(cobra.links)
    def moved(name, **ends):
        return dataclasses.replace(cobra, links={**links, name: dataclasses.replace(links[name], **ends)})

    tilted = moved("link2", p1=(0.275, 0.0, -0.08))          # link 2 slopes down
    raised = moved("link1", p0=(0.0, 0.0, 0.3))              # link 1 slopes up
    slanted = moved("link3", p1=(0.02, 0.0, -0.265))         # the quill leans
    scene = load_scene("fig08_environment")
    q = _random_q(cobra, 500, 14)
    for robot in (tilted, raised, slanted):
        assert C._fast_structure(robot) is None
        calls = []
        real = C._configuration_clearance_general
        monkeypatch.setattr(C, "_configuration_clearance_general", lambda *a: calls.append(1) or real(*a))
        a = fast(robot, scene, *q)
        b = fast(robot, scene, *q[:, 0])
        monkeypatch.setattr(C, "_configuration_clearance_general", real)
        assert len(calls) == 2
        _same(a, general(robot, scene, *q))
        _same(b, general(robot, scene, *q[:, 0]))
        # and the geometry really changed (the test is not vacuous)
        assert not np.array_equal(a.clearance, general(cobra, scene, *q).clearance)
    # a quill offset from frame 3's axis but still vertical fits the structure
    offset = moved("link3", p0=(0.01, -0.02, 0.0), p1=(0.01, -0.02, -0.265))
    assert C._fast_structure(offset) is not None
    _same(fast(offset, scene, *q), general(offset, scene, *q))
    for one in q[:, :30].T.tolist():
        _close(fast(offset, scene, *one), general(offset, scene, *one))


def test_boxes_the_bounds_do_not_assume():
    """A hand-made BoxArrays with lo > hi, a NaN or an infinite corner: the general path."""
    robot = load_robot("cobra600")
    q = _random_q(robot, 300, 18)
    lo = np.array([[0.30, -0.06, 0.0], [0.12, 0.30, 0.0]])
    hi = np.array([[0.42, 0.10, 0.22], [0.22, 0.42, 0.30]])
    for change in ((0, 0, 0.5), (1, 2, np.nan), (0, 1, -np.inf)):
        lo2 = lo.copy()
        lo2[change[:2]] = change[2]
        boxes = BoxArrays(lo2, hi, ("a", "b"))
        with np.errstate(invalid="ignore"):
            _same(fast(robot, boxes, *q), general(robot, boxes, *q))
            for one in q[:, :20].T.tolist():
                _same(fast(robot, boxes, *one), general(robot, boxes, *one))


# ---------------------------------------------------------------- the pieces
def test_math_and_numpy_end_points_are_the_same_code():
    for name in ROBOTS:
        robot = load_robot(name)
        st = C._fast_structure(robot)
        src_m, src_n = inspect.getsource(st.math_fn), inspect.getsource(st.numpy_fn)
        assert src_m == src_n                 # the same printed expressions: the same operations
        q = _random_q(robot, 20, 15)
        for t1, t2, d in q.T.tolist():
            np.testing.assert_allclose(st.math_fn(t1, t2, d), st.numpy_fn(t1, t2, d), rtol=0, atol=1e-15)


def _segments(rng, n):
    """Horizontal (z constant) and vertical (x, y constant) segments around the unit box,
    many ending on its faces, edges or extended planes."""
    grid = np.array([-0.5, 0.0, 0.25, 0.5, 1.0, 1.5])
    p0 = rng.uniform(-1, 2, (n, 3))
    p1 = rng.uniform(-1, 2, (n, 3))
    snap = rng.random((n, 3)) < 0.3
    p0[snap] = rng.choice(grid, snap.sum())
    snap = rng.random((n, 3)) < 0.3
    p1[snap] = rng.choice(grid, snap.sum())
    flat_ = p1.copy()
    flat_[:, 2] = p0[:, 2]
    vert = p1.copy()
    vert[:, :2] = p0[:, :2]
    return p0, flat_, vert, p1


def test_python_and_column_kernels_are_bitwise_the_general_kernel():
    rng = np.random.default_rng(16)
    lo, hi = np.array([0.0, 0.0, 0.0]), np.array([1.0, 0.5, 1.0])
    p0, flat_, vert, p1 = _segments(rng, 3000)
    for q1 in (flat_, vert, p1, p0):                      # p0: points
        ref = C._segment_box_dist2(p0, q1, lo, hi) if q1 is not p0 else None
        for i in range(0, len(p0), 7):
            one = C._segment_box_dist2(p0[i:i + 1], q1[i:i + 1], lo, hi)[0]     # the general kernel on one
            assert C._d2_py(p0[i].tolist(), q1[i].tolist(), lo.tolist(), hi.tolist()) == one
    # the specialised kernels (their axes moving in every row, as the fast path calls them)
    ez = p0[:, 2] - np.clip(p0[:, 2], lo[2], hi[2])
    u = flat_ - p0
    ok = (u[:, 0] != 0) & (u[:, 1] != 0)
    for z in np.unique(p0[ok, 2])[:40]:
        rows = np.flatnonzero(ok & (p0[:, 2] == z))
        ref = C._segment_box_dist2(p0[rows], flat_[rows], lo, hi)
        static = float(ez[rows[0]] ** 2)
        got = C._d2_flat_np(p0[rows, 0], p0[rows, 1], u[rows, 0], u[rows, 1], 0.0, 1.0, 0.0, 0.5, static)
        assert np.array_equal(got, ref)
        for r, want in zip(rows, ref):
            assert C._d2_flat_py(p0[r, 0], p0[r, 1], u[r, 0], u[r, 1], 0.0, 1.0, 0.0, 0.5, static) == want
    uz = vert[:, 2] - p0[:, 2]
    rows = np.flatnonzero(uz != 0)
    ex = p0[rows, :2] - np.clip(p0[rows, :2], lo[:2], hi[:2])
    static = ex[:, 0] * ex[:, 0] + ex[:, 1] * ex[:, 1]
    ref = C._segment_box_dist2(p0[rows], vert[rows], lo, hi)
    assert np.array_equal(C._d2_vert_np(p0[rows, 2], uz[rows], 0.0, 1.0, static), ref)
    for r, s, want in zip(rows, static, ref):
        assert C._d2_vert_py(p0[r, 2], uz[r], 0.0, 1.0, s) == want
    # many more rows for the column kernels (cheap), snapped to the box's planes
    A, Z = rng.uniform(-1, 2, (2, 400_000, 3))
    grid = np.array([-0.5, 0.0, 0.1, 0.25, 0.3, 0.5, 0.7, 1.0, 1.5])
    for p in (A, Z):
        snap = rng.random(p.shape) < 0.4
        p[snap] = rng.choice(grid, snap.sum())
    A[:, 2] = Z[:, 2] = 2.0                              # above the box: static excess 1.0
    U = Z - A
    moving = (U[:, 0] != 0) & (U[:, 1] != 0)
    got = C._d2_flat_np(A[moving, 0], A[moving, 1], U[moving, 0], U[moving, 1], 0.0, 1.0, 0.0, 0.5, 1.0)
    assert np.array_equal(got, C._segment_box_dist2(A[moving], Z[moving], lo, hi))
    # segments that touch a corner, where rounding in the minimiser t* leaves a candidate
    # smaller than f(t*): the kernel's min over the candidates decides (found by search)
    for x0, y0, x1, y1 in [(0.25, 0.5000035125474522, 1.293483935480288, 0.5),
                           (1.8640548970464828, -0.8509379921532622, 1.0, 0.5),
                           (-0.5, -0.6994926277395946, 0.0, 0.5), (-0.9404103787675496, -0.770328753457428, 0.0, 0.5),
                           (-0.20380745290273006, -0.7360809497194424, 0.0, 0.5)]:
        a, b = np.array([[x0, y0, 0.3]]), np.array([[x1, y1, 0.3]])
        want = C._segment_box_dist2(a, b, lo, hi)[0]
        assert C._d2_flat_py(x0, y0, x1 - x0, y1 - y0, 0.0, 1.0, 0.0, 0.5, 0.0) == want
        assert C._d2_flat_np(a[:, 0], a[:, 1], (b - a)[:, 0], (b - a)[:, 1], 0.0, 1.0, 0.0, 0.5, 0.0)[0] == want
        assert C._d2_py(a[0].tolist(), b[0].tolist(), lo.tolist(), hi.tolist()) == want
    # the inside depth of one segment (single calls whose axis meets a box)
    lo2, hi2 = lo.tolist(), hi.tolist()
    pts = rng.uniform(-0.2, 1.2, p0.shape)
    for q1 in (flat_, vert, p1):
        ends = q1.copy()
        ends[::3] = pts[::3]                                     # many segments inside the box
        want = C._inside_depth(pts, ends, lo, hi)
        got = [C._inside_depth_py(a, b, lo2, hi2) for a, b in zip(pts.tolist(), ends.tolist())]
        assert np.array_equal(got, want)
    # and the general kernel is the true distance (so these are not rounding games)
    np.testing.assert_allclose(np.sqrt(ref), C.segment_box_distance(p0[rows], vert[rows], lo, hi), atol=0)


def test_the_culling_bounds_are_bounds():
    """The lower bounds that cull pairs, against the exact signed distances (random
    configurations of every scene): no pair is ever dropped that could win."""
    adds = False                        # the normal gap improves on the bounding boxes somewhere
    for name in SCENES:
        scene = load_scene(name)
        robot = load_robot(scene.robot)
        q = _random_q(robot, 2000, 17, beyond=0.5)
        segs = C.moving_link_segments(robot, *q)
        B = as_box_arrays(scene)
        for j, link in enumerate(C.MOVING_LINKS):
            p0, p1, r = segs[link]
            for k in range(len(B.lo)):
                sd = C.signed_segment_box_distance(p0, p1, B.lo[k], B.hi[k])
                # the bounding-box (or the quill's footprint) distance, the normal gap
                if j < 2:
                    bb_lo, bb_hi = np.minimum(p0, p1), np.maximum(p0, p1)
                    gap = np.maximum(np.maximum(B.lo[k] - bb_hi, bb_lo - B.hi[k]), 0.0)
                    assert np.all(np.sqrt((gap ** 2).sum(axis=1)) <= np.maximum(sd, 0) + 1e-12)
                    # the gap along the line's unit normal: between the line and the footprint's corners
                    u = (p1 - p0)[:, :2]
                    nrm = np.stack([-u[:, 1], u[:, 0]], axis=1) / np.linalg.norm(u, axis=1)[:, None]
                    corners = np.array([[x, y] for x in (B.lo[k, 0], B.hi[k, 0]) for y in (B.lo[k, 1], B.hi[k, 1])])
                    along = nrm @ corners.T                                   # (n, 4)
                    off = (nrm * p0[:, :2]).sum(axis=1)
                    gn = np.maximum(np.maximum(along.min(axis=1) - off, off - along.max(axis=1)), 0.0)
                    assert np.all(gn <= np.maximum(sd, 0) + 1e-12)
                    adds |= np.any(gn > np.sqrt((gap ** 2).sum(axis=1)) + 0.01)
                else:
                    dxy = C.rect_distance(p0[:, 0], p0[:, 1], B.lo[k:k + 1], B.hi[k:k + 1])[:, 0]
                    dz = C.gap_z(np.minimum(p0[:, 2], p1[:, 2]), np.maximum(p0[:, 2], p1[:, 2]),
                                 B.lo[k:k + 1], B.hi[k:k + 1])[:, 0]
                    np.testing.assert_allclose(np.hypot(dxy, dz), np.maximum(sd, 0), atol=1e-12)
    assert adds


# ---------------------------------------------------------------- inputs
def _error(fn, *args):
    try:
        fn(*args)
    except Exception as exc:    # noqa: BLE001 - the type and message are compared
        return type(exc), str(exc)
    return None


def test_validation_is_the_general_paths():
    robot = load_robot("cobra600")
    scene = load_scene("fig08_environment")
    bad = [("not a robot", scene, 0.0, 0.0, 0.0), (robot, "boxes", 0.0, 0.0, 0.0), (robot, None, 0.0, 0.0, 0.0),
           (robot, [1, 2], 0.0, 0.0, 0.0), (robot, (np.zeros((2, 3)), np.ones((3, 3))), 0.0, 0.0, 0.0),
           (robot, scene, None, 0.0, 0.0), (robot, scene, 0.0, "x", 0.0), (robot, scene, 0.0, 0.0, True),
           (robot, scene, [0.0, [1.0]], 0.0, 0.0), (robot, scene, np.array(["a"]), 0.0, 0.0),
           (robot, scene, 0.0, 0.0, np.bool_(False)), (robot, "boxes", None, 0.0, 0.0),
           (robot, scene, 10 ** 400, 0.0, 0.0), (robot, scene, 0.0, [0.1, 0.2], np.zeros(3))]
    for args in bad:
        got = _error(fast, *args)
        assert got is not None and got == _error(general, *args), args


@pytest.mark.parametrize("block", [1, 7, 1 << 15])
@pytest.mark.parametrize("shapes", [((6, 5, 1, 3), (1, 1, 4, 3)), ((9, 1, 2), (1, 8, 2)), ((5, 3), (3,)),
                                    ((4,), (4,)), ((7, 1, 0), (1, 2, 0)), ((0, 3, 2), (1, 1, 2)),
                                    ((4, 1), (3,)), ((4, 3), (1,))])
def test_vertical_clearance_in_blocks_is_the_plain_formula(monkeypatch, block, shapes):
    """vertical_clearance makes its result in blocks of the first axis (the quill over a 5 mm
    grid); in blocks of any size it is min over boxes of sqrt(dxy² + dz²) - r, bit for bit."""
    rng = np.random.default_rng(len(shapes[0]) + block)
    dxy, dz = (np.where(rng.random(s) < 0.3, 0.0, rng.random(s)) for s in shapes)
    monkeypatch.setattr(C, "_VC_BLOCK", block)
    got = C.vertical_clearance(dxy, dz, 0.025)
    shape = np.broadcast_shapes(dxy.shape, dz.shape)
    if shape[-1]:
        want = np.sqrt((dxy * dxy + dz * dz).min(axis=-1)) - 0.025
    else:
        want = np.full(shape[:-1], np.inf)
    assert got.shape == want.shape and np.array_equal(got, want)
