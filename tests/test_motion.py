"""scara_lib.collision.motion: verify_motion's certified bound, the one certifier, and bad input.

verify_motion promises ``clearance <= true minimum <= clearance + tolerance / 2`` over
the executed motion (joint-linear between waypoints).  The true minimum is
estimated here by an independent dense sampler (this file's own lever arms, a
step of :data:`DENSE_STEP` of point displacement); certify_segments and
certify_motions must give verify_motion's verdict exactly, which is checked
motion by motion against verify_motion itself and against a brute force over
every sample.
"""
import math
import time

import numpy as np
import pytest

from helpers import random_scene

from scara_lib import Box, InputError, load_robot, verify_motion
from scara_lib.collision import (MAX_SAMPLES, MIN_TOLERANCE, certify_motions, certify_segments,
                                 configuration_clearance, samples_needed)

TOL = 5e-4
#: metres of link-point displacement between two samples of the dense check (0.1 mm)
DENSE_STEP = 1e-4


def lever_arms(robot):
    """Upper bounds of how far a link point is from the z0 axis and from the joint-2 axis,
    written from the geometry: the quill and link 2 end at most a + c out, plus any radius
    (0.1 m covers every link's radius; the arms only set the dense check's resolution)."""
    return robot.a + robot.c + 0.1, robot.c + 0.1


def dense_clearances(robot, boxes, joints, step=DENSE_STEP):
    """Exact clearance at samples at most ``step`` of point displacement apart, per segment."""
    q = np.asarray(joints, float)
    R1, R2 = lever_arms(robot)
    out = []
    for a, b in zip(q[:-1], q[1:]):
        dq = np.abs(b - a)
        n = max(1, math.ceil((dq[0] * R1 + dq[1] * R2 + dq[2]) / step))
        s = np.linspace(0.0, 1.0, n + 1)[:, None]
        cfg = a + s * (b - a)
        out.append(float(configuration_clearance(robot, boxes, *cfg.T).clearance.min()))
    return np.array(out)


def _wall():
    return [Box((0.62, -0.5, 0.0), (0.7, 0.5, 0.6), "wall")]


def _near_motions(robot, boxes, seed, n_from, n_to, reach=0.35, band=(-0.01, 0.04)):
    """Seeded motions (q_from, (n_to, 3) q_to) near the boxes: short joint moves between
    configurations whose exact clearance lies in ``band`` (metres)."""
    rng = np.random.default_rng(seed)
    lims = np.array([robot.theta1_limits, robot.theta2_limits, robot.d_limits])
    q = rng.uniform(lims[:, 0], lims[:, 1], (4000, 3))
    c = configuration_clearance(robot, boxes, *q.T).clearance
    starts = q[(c > band[0]) & (c < band[1])][:n_from]
    assert len(starts) == n_from, "pick another seed: too few configurations near the boxes"
    out = []
    for q0 in starts:
        cand = np.clip(q0 + rng.uniform(-1, 1, (60, 3)) * [reach, reach, 0.08], lims[:, 0], lims[:, 1])
        cc = configuration_clearance(robot, boxes, *cand.T).clearance
        near = cand[(cc > band[0]) & (cc < band[1])]
        out.append((q0, np.concatenate([near[: n_to // 2], cand[: n_to - min(len(near), n_to // 2)]])))
    return out


# ---------------------------------------------------------------- the bound of verify_motion
BOUND_CASES = [("cobra600", 3, TOL), ("cobra600", 4, 0.01), ("paper_scara", 6, 0.03)]


@pytest.mark.parametrize("robot_name, seed, tolerance", BOUND_CASES,
                         ids=[f"{r}-seed{s}-tol{t:g}" for r, s, t in BOUND_CASES])
def test_verify_motion_bound_holds_against_dense_sampling(robot_name, seed, tolerance):
    robot, scene = random_scene(robot_name, seed, 0.1)
    boxes = scene.obstacles
    for q_from, q_to in _near_motions(robot, boxes, seed, 3, 3):
        for qb in q_to:
            joints = np.array([q_from, qb, q_from + 0.5 * (qb - q_from) + [0.05, -0.05, 0.0]])
            check = verify_motion(robot, boxes, joints, tolerance=tolerance)
            dense = dense_clearances(robot, boxes, joints)
            # dense samples lie on the motion: never below the certified bound
            assert dense.min() >= check.clearance - 1e-12, (dense.min(), check.clearance)
            assert np.all(dense >= check.segment_clearance - 1e-12)
            # and the bound is within tolerance / 2 of the true minimum (dense is within
            # DENSE_STEP / 2 of it)
            assert check.clearance >= dense.min() - tolerance / 2 - DENSE_STEP / 2 - 1e-12
            assert np.all(check.segment_clearance >= dense - tolerance / 2 - DENSE_STEP / 2 - 1e-12)
            # the reported numbers: the sampled minimum, less tolerance / 2
            assert check.worst.clearance - tolerance / 2 == pytest.approx(check.clearance, abs=1e-15)
            assert check.clearance == pytest.approx(check.segment_clearance.min(), abs=1e-15)
            wp = configuration_clearance(robot, boxes, *joints.T).clearance
            np.testing.assert_allclose(check.waypoint_clearance, wp, atol=1e-12)
            assert check.samples == int(samples_needed(robot, joints[:-1], joints[1:], tolerance).sum()) + 1


def test_verify_motion_bound_is_not_loose_by_more_than_half_the_tolerance():
    """A swing along a wall: the bound must be within tolerance / 2 of the true minimum,
    so a coarse tolerance gives a lower, still valid, bound."""
    robot = load_robot("cobra600")
    joints = [[-0.5, 0.0, 0.0], [0.5, 0.0, 0.0]]        # the stretched arm swings past the wall
    true_min = dense_clearances(robot, _wall(), joints).min()
    assert true_min == pytest.approx(-0.03, abs=1e-6)    # link 2 (radius 50 mm) 30 mm into the wall
    for tol in (1e-4, TOL, 0.01, 0.05):
        c = verify_motion(robot, _wall(), joints, tolerance=tol).clearance
        assert true_min - tol / 2 - 1e-9 <= c <= true_min + 1e-12, tol


def test_single_waypoint_is_its_own_clearance():
    robot, scene = random_scene("paper_scara", 8, 0.1)
    q = np.array([[0.3, -1.1, 0.12]])
    check = verify_motion(robot, scene.obstacles, q, tolerance=TOL)
    exact = float(configuration_clearance(robot, scene.obstacles, *q[0]).clearance)
    assert check.clearance == pytest.approx(exact - TOL / 2, abs=1e-15)
    assert check.segment_clearance.shape == (0,) and check.samples == 1


def test_no_obstacles_is_infinite_clearance():
    check = verify_motion(load_robot("cobra600"), [], [[0, 0, 0], [1, 1, 0.1]])
    assert check.clearance == math.inf and check.safe and check.worst is None


# ---------------------------------------------------------------- certify_segments == verify_motion
SEG_CASES = [(r, s, m) for r, s in (("cobra600", 11), ("cobra600", 12), ("paper_scara", 13), ("paper_scara", 14))
             for m in (0.0, 0.005)]


@pytest.mark.parametrize("robot_name, seed, margin", SEG_CASES,
                         ids=[f"{r}-seed{s}-margin{m * 1e3:g}mm" for r, s, m in SEG_CASES])
def test_certify_segments_verdict_is_verify_motions(robot_name, seed, margin):
    robot, scene = random_scene(robot_name, seed, 0.1)
    boxes = scene.obstacles
    verdicts, near = [], 0
    for q_from, q_to in _near_motions(robot, boxes, seed, 6, 6, band=(margin - 0.004, margin + 0.012)):
        got = certify_segments(robot, boxes, q_from, q_to, margin=margin, tolerance=TOL)
        assert got.dtype == bool and got.shape == (len(q_to),)
        for qb, g in zip(q_to, got):
            cl = verify_motion(robot, boxes, [q_from, qb], tolerance=TOL).clearance
            if abs(cl - margin) < 1e-12:
                continue                                   # a floating-point tie: either verdict
            assert bool(g) == (cl >= margin), (q_from, qb, cl)
            verdicts.append(bool(g))
            near += abs(cl - margin) < 0.005
        # the ends' clearances given or computed: the same verdicts
        again = certify_segments(robot, boxes, q_from, q_to, margin=margin, tolerance=TOL,
                                 clearance_from=float(configuration_clearance(robot, boxes, *q_from).clearance),
                                 clearance_to=configuration_clearance(robot, boxes, *q_to.T).clearance)
        np.testing.assert_array_equal(again, got)
    # both verdicts occur, and many motions come within 5 mm of the margin
    assert 5 <= sum(verdicts) <= len(verdicts) - 5, sum(verdicts)
    assert near >= 5, near


def test_certify_segments_without_motions():
    out = certify_segments(load_robot("cobra600"), _wall(), [0, 0, 0], np.zeros((0, 3)))
    assert out.shape == (0,) and out.dtype == bool


# ---------------------------------------------------------------- certify_motions on a synthetic function
def _synthetic(seed, E, T=()):
    """Clearance along motion e: 1-Lipschitz in point displacement (``delta[e]`` over the motion),
    wiggling at several frequencies around ``base``; seeded."""
    rng = np.random.default_rng(seed)
    n = rng.integers(1, 400, E)
    delta = rng.uniform(0.0, 0.2, E)
    base = rng.uniform(-0.01, 0.04, (E,) + T)
    amp = rng.uniform(0.0, 1.0, (E,) + T)
    freq = rng.uniform(1.0, 40.0, (E,) + T)
    phase = rng.uniform(0, 2 * np.pi, (E,) + T)

    def clearance(e, s):
        """(len(e), m, *T) at fractions s (len(e), m)."""
        e = np.asarray(e)
        sh = (len(e), s.shape[1]) + (1,) * len(T)
        ss = s.reshape(sh)
        k = (slice(None), None)
        return base[e][k] + delta[e].reshape((-1, 1) + (1,) * len(T)) * amp[e][k] * np.sin(
            freq[e][k] * ss + phase[e][k]) / freq[e][k]

    return n, delta, clearance


@pytest.mark.parametrize("seed, T", [(0, ()), (1, ()), (2, (3,)), (3, (2, 2))], ids=["flat-0", "flat-1", "T3", "T2x2"])
def test_certify_motions_equals_the_brute_force_over_every_sample(seed, T):
    E = 300
    n, delta, clearance = _synthetic(seed, E, T)
    threshold = 0.01
    ends = np.stack([clearance(np.arange(E), np.zeros((E, 1)))[:, 0], clearance(np.arange(E), np.ones((E, 1)))[:, 0]])
    low = ends.min(axis=0)
    asked = []

    def evaluate(e, s):
        asked.append((np.asarray(e).copy(), s.copy()))
        return clearance(e, s)

    got = certify_motions(evaluate, n, delta, low, threshold)
    want = np.array([clearance(np.full(k + 1, e), (np.arange(k + 1) / k)[:, None] if k else np.zeros((1, 1)))[:, 0]
                     .min(axis=0) >= threshold for e, k in enumerate(n)])
    np.testing.assert_array_equal(got, want)
    # only verify_motion's own samples s = j / n (0 < j < n) are evaluated
    for e, s in asked:
        j = s * n[e][:, None]
        inner = n[e] > 1                                   # a single step has no inner sample (masked)
        assert np.allclose(j, np.rint(j), atol=1e-9)
        assert (j[inner] > 0.5).all() and (j[inner] < n[e][inner, None] - 0.5).all()
    # the bounds decide many motions without every sample
    evaluated = sum(s.size for _, s in asked)
    assert evaluated < 0.5 * int(np.sum(np.maximum(n - 1, 0)))
    assert 0 < got.sum() < got.size


@pytest.mark.parametrize("seed", [10, 11, 12])
def test_certify_motions_with_both_ends_equals_the_brute_force(seed):
    """``ends=`` (each end's own clearance, not only the lower) bounds each gap from its two ends:
    the same verdicts as every sample, with no more samples evaluated than from ``low`` alone."""
    E = 300
    n, delta, clearance = _synthetic(seed, E)
    threshold = 0.01
    first = clearance(np.arange(E), np.zeros((E, 1)))[:, 0]
    last = clearance(np.arange(E), np.ones((E, 1)))[:, 0]
    counts = []
    for ends in (None, (first, last)):
        asked = []

        def evaluate(e, s):
            asked.append(s.size)
            return clearance(e, s)

        got = certify_motions(evaluate, n, delta, np.minimum(first, last), threshold, ends=ends)
        want = np.array([clearance(np.full(k + 1, e), (np.arange(k + 1) / k)[:, None] if k else np.zeros((1, 1)))[:, 0]
                         .min(axis=0) >= threshold for e, k in enumerate(n)])
        np.testing.assert_array_equal(got, want)
        counts.append(sum(asked))
    assert counts[1] < counts[0]
    assert 0 < want.sum() < want.size


@pytest.mark.parametrize("seed, T", [(4, ()), (5, (3,)), (6, (2, 2))], ids=["flat", "T3", "T2x2"])
def test_certify_motions_reduced_equals_the_full_evaluation(seed, T):
    """reduced=True (the evaluator returns the minimum over the samples) gives the same verdicts
    as the full (len, m, *T) evaluation, whatever the chunk sizes."""
    E = 300
    n, delta, clearance = _synthetic(seed, E, T)
    low = np.minimum(clearance(np.arange(E), np.zeros((E, 1)))[:, 0], clearance(np.arange(E), np.ones((E, 1)))[:, 0])
    full = certify_motions(clearance, n, delta, low, 0.01)
    reduced = certify_motions(lambda e, s: clearance(e, s).min(axis=1), n, delta, low, 0.01, reduced=True,
                              width=1, per_motion=int(np.prod(T, dtype=int)))
    np.testing.assert_array_equal(reduced, full)
    assert 0 < full.sum() < full.size
    # a wrong reduction (the last sample instead of the minimum) is caught: the test can fail
    wrong = certify_motions(lambda e, s: clearance(e, s)[:, -1], n, delta, low, 0.01, reduced=True)
    assert (wrong != full).any()


def test_certify_motions_need_leaves_the_others_false():
    E = 200
    n, delta, clearance = _synthetic(7, E)
    low = np.minimum(clearance(np.arange(E), np.zeros((E, 1)))[:, 0], clearance(np.arange(E), np.ones((E, 1)))[:, 0])
    full = certify_motions(clearance, n, delta, low, 0.0)
    need = np.random.default_rng(7).random(E) < 0.5
    part = certify_motions(clearance, n, delta, low, 0.0, need=need)
    np.testing.assert_array_equal(part, full & need)
    assert (full & ~need).any()                           # the mask really left some out


# ---------------------------------------------------------------- hardening
BAD_TOLERANCES = [1e-300, 0, -1, float("nan"), float("inf"), "5e-4", True, None, 1e-9]


@pytest.mark.parametrize("tolerance", BAD_TOLERANCES, ids=repr)
@pytest.mark.parametrize("fn", ["verify_motion", "certify_segments", "samples_needed"])
def test_bad_tolerance_is_an_error_naming_it(fn, tolerance):
    robot = load_robot("cobra600")
    call = {"verify_motion": lambda: verify_motion(robot, _wall(), [[0, 0, 0], [0.1, 0, 0]], tolerance=tolerance),
            "certify_segments": lambda: certify_segments(robot, _wall(), [0, 0, 0], [[0.1, 0, 0]],
                                                         tolerance=tolerance),
            "samples_needed": lambda: samples_needed(robot, [0, 0, 0], [0.1, 0, 0], tolerance)}[fn]
    with pytest.raises(ValueError, match="tolerance") as err:
        call()
    # the library's convention: InputError for the wrong kind of value, ValueError for a bad number
    assert isinstance(err.value, InputError) == isinstance(tolerance, (str, bool, type(None)))


def test_min_tolerance_is_accepted_and_named_when_undercut():
    robot = load_robot("cobra600")
    check = verify_motion(robot, _wall(), [[0, 0, 0], [1e-4, 0, 0]], tolerance=MIN_TOLERANCE)
    # R1 = 0.65 m: 65 µm of point motion at 1 µm per step (66 if 65 rounds up by an ulp), plus the end
    assert check.samples in (66, 67)
    with pytest.raises(ValueError, match="MIN_TOLERANCE"):
        verify_motion(robot, _wall(), [[0, 0, 0], [1e-4, 0, 0]], tolerance=MIN_TOLERANCE / 2)


@pytest.mark.parametrize("case", ["theta1-1e7", "many-revolutions-at-min-tolerance", "certify-theta1-1e7"])
def test_motions_beyond_max_samples_are_refused_quickly(case):
    robot = load_robot("cobra600")
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match="MAX_SAMPLES"):
        if case == "theta1-1e7":
            verify_motion(robot, _wall(), [[0, 0, 0], [1e7, 0, 0]])
        elif case == "many-revolutions-at-min-tolerance":
            verify_motion(robot, _wall(), [[-1.8, 0, 0], [1.8, 0, 0]] * 20, tolerance=MIN_TOLERANCE)
        else:
            certify_segments(robot, _wall(), [0, 0, 0], [[1e7, 0, 0]])
    assert time.perf_counter() - t0 < 1.0, "the refusal must come before any sampling"
    assert MAX_SAMPLES <= 1e8


BAD_JOINTS = {"a-string": "0 0 0", "strings": [["0", 0, 0], [0, 0, 0]], "a-bool": True,
              "booleans": [[True, False, True]], "ragged": [[0, 0, 0], [1, 2]], "flat-3": [0.0, 0.5, 0.1],
              "four-columns": [[0, 0, 0, 0]], "nan": [[0, 0, float("nan")]], "none": None, "empty": np.zeros((0, 3)),
              "objects": np.array([[0, 0, 0]], dtype=object)}


@pytest.mark.parametrize("name", list(BAD_JOINTS))
def test_bad_joints_are_input_errors(name):
    with pytest.raises(InputError, match="joints"):
        verify_motion(load_robot("cobra600"), _wall(), BAD_JOINTS[name])


@pytest.mark.parametrize("name", ["strings", "booleans", "ragged", "flat-3", "four-columns", "nan", "none"])
def test_bad_targets_of_certify_segments_are_input_errors(name):
    with pytest.raises(InputError, match="q_to"):
        certify_segments(load_robot("cobra600"), _wall(), [0, 0, 0], BAD_JOINTS[name])


@pytest.mark.parametrize("q_from", ["000", [0, 0], [True, 0, 0], [[0, 0, 0]], [0, 0, float("nan")]], ids=repr)
def test_bad_origin_of_certify_segments_is_an_input_error(q_from):
    with pytest.raises(InputError, match="q_from"):
        certify_segments(load_robot("cobra600"), _wall(), q_from, [[0.1, 0, 0]])


@pytest.mark.parametrize("clearance_to", [[0.1], [0.1, 0.2, 0.3], [[0.1, 0.2]], ["a", "b"]], ids=repr)
def test_clearance_to_must_match_the_motions(clearance_to):
    with pytest.raises(InputError, match="clearance_to"):
        certify_segments(load_robot("cobra600"), _wall(), [0, 0, 0], [[0.1, 0, 0], [0.2, 0, 0]],
                         clearance_to=clearance_to)


def test_certify_pairs_cuts_a_large_batch_into_runs_that_each_fit(monkeypatch):
    """certify_pairs cuts its batch so that no run needs more than MAX_SAMPLES samples: with
    MAX_SAMPLES = 310, motions of 156, 310 and 100 samples each fit alone, so the batch must
    give each one's own verdict (a cut at half the budget put 156 + 310 in one run and raised)."""
    from scara_lib.collision import motion
    from scara_lib.collision.clearance import configuration_clearance
    from scara_lib.collision.motion import certify_pairs
    robot, boxes = load_robot("cobra600"), _wall()
    q_a = np.array([[0.3, 0.4, 0.0], [0.3, 0.4, 0.0], [0.3, 0.4, 0.0], [-0.4, 1.9, 0.0]])
    q_b = q_a + np.array([[0, 0, 0.07775], [0, 0, 0.15475], [0, 0, 0.04975], [0, 0, 0.1]])  # d moves alone
    assert motion.samples_needed(robot, q_a, q_b, 5e-4).tolist() == [156, 310, 100, 200]
    cl = [configuration_clearance(robot, boxes, *np.asarray(q).T).clearance for q in (q_a, q_b)]
    monkeypatch.setattr(motion, "MAX_SAMPLES", 310)
    alone = [bool(certify_pairs(robot, boxes, q_a[i:i + 1], q_b[i:i + 1], cl[0][i:i + 1], cl[1][i:i + 1])[0])
             for i in range(len(q_a))]
    assert certify_pairs(robot, boxes, q_a, q_b, cl[0], cl[1]).tolist() == alone
    with pytest.raises(ValueError, match="MAX_SAMPLES"):               # one motion over it still raises
        certify_pairs(robot, boxes, q_a[:1], q_a[:1] + [0, 0, 0.2], cl[0][:1], cl[0][:1])
