"""Notebook 06's exercises: their three self-checks pass the notebook's own solutions (run from its exercise
cells) and fail the classic wrong answers, naming the failing case; the references agree with the library and
with independent oracles; the notebook's exercise cells have their markers, labels, points and check cells.

The checkers of the notebook's earlier exercises (kept in the module, exported by ``scara_lib.exercises``)
are tested at the end.
"""
import contextlib
import dataclasses
import io
import json
import math
import re

import pytest

import numpy as np

from scara_lib import Box, load_robot, load_scene, plan
from scara_lib.collision.clearance import point_box_distance, segment_box_distance, signed_segment_box_distance
from scara_lib.collision.motion import max_point_speed, samples_needed, verify_motion
from scara_lib.exercises import check_inflated_radius, check_lost_goal_scene, check_move_is_safe
from scara_lib.exercises.nb06_real_arm import (_REPLAN_CASES, _capsule_cases, _near_whole, _replan_case,
                                               _thick_quill_robot, capsule_box_clearance_reference,
                                               check_capsule_box_clearance, check_replan_inflated,
                                               check_sample_count, inflate_robot, inflated_radius_reference,
                                               sample_count_reference)
from scara_lib.grid import discretize
from tools import NOTEBOOKS

NB06 = NOTEBOOKS / "06_from_grid_to_real_arm.ipynb"


def _cells():
    return json.loads(NB06.read_text(encoding="utf-8"))["cells"]


def _src(cell) -> str:
    return "".join(cell["source"])


@pytest.fixture(scope="module")
def solutions() -> dict:
    """What the exercise cells of notebook 06 define (solutions included, checks left out)."""
    ns: dict = {}
    for cell in _cells():
        src = _src(cell)
        if (cell["cell_type"] == "code" and "exercises" in cell["metadata"].get("tags", [])
                and not src.lstrip().startswith("check_")):
            with contextlib.redirect_stdout(io.StringIO()):
                exec(compile(src, str(NB06), "exec"), ns)
    return ns


def _quiet(check, fn):
    with contextlib.redirect_stdout(io.StringIO()) as out:
        rep = check(fn, draw=False)
    return rep, out.getvalue()


def _assert_separates(check, right, wrongs):
    """``check`` passes ``right`` and fails each wrong answer ``(fn, case label, words)`` at that first case."""
    rep, text = _quiet(check, right)
    assert rep.ok, text
    for fn, label, words in wrongs:
        rep, text = _quiet(check, fn)
        assert not rep.ok and rep.status == "failed", fn.__name__
        first = rep.first_failure.splitlines()[0]
        assert first.startswith("First failing case: case ") and first.endswith(label), (fn.__name__, first)
        assert words in rep.first_failure, (fn.__name__, rep.first_failure)


def stub(*args):
    raise NotImplementedError()


# ------------------------------------------------------------------ 06-1: samples per move
def _wrong_count(formula):
    """A sample count from (robot, R1, R2, joint steps (signed), tolerance), R1 and R2 the library's."""
    def sample_count(robot, q_a, q_b, tolerance):
        R1, R2 = max_point_speed(robot)
        return formula(robot, R1, R2, [b - a for a, b in zip(q_a, q_b)], tolerance)
    return sample_count


def _move(R1, R2, d):
    return abs(d[0]) * R1 + abs(d[1]) * R2 + abs(d[2])


count_no_abs = _wrong_count(lambda rb, R1, R2, d, t: max(1, math.ceil((d[0] * R1 + d[1] * R2 + d[2]) / t)))
count_link_lengths = _wrong_count(lambda rb, R1, R2, d, t: max(1, math.ceil(_move(rb.a + rb.c, rb.c, d) / t)))
count_floor = _wrong_count(lambda rb, R1, R2, d, t: max(1, math.floor(_move(R1, R2, d) / t)))
count_per_joint_max = _wrong_count(
    lambda rb, R1, R2, d, t: max(1, math.ceil(max(abs(d[0]) * R1, abs(d[1]) * R2, abs(d[2])) / t)))
count_configurations = _wrong_count(lambda rb, R1, R2, d, t: max(1, math.ceil(_move(R1, R2, d) / t)) + 1)
count_zero_for_no_move = _wrong_count(lambda rb, R1, R2, d, t: math.ceil(_move(R1, R2, d) / t))
count_link2_always = _wrong_count(   # the farthest point taken to be link 2's, whatever the quill
    lambda rb, R1, R2, d, t: max(1, math.ceil(_move(rb.a + rb.c + rb.links["link2"].radius,
                                                     rb.c + rb.links["link2"].radius, d) / t)))


def test_sample_count_check_passes_the_notebook_and_fails_classic_mistakes(solutions):
    _assert_separates(check_sample_count, solutions["sample_count"], [
        (count_no_abs, "θ1 turns back (a negative step)", "expected"),
        (count_link_lengths, "a turn of θ1 only", "expected"),
        (count_floor, "a turn of θ1 only", "expected"),
        (count_per_joint_max, "all three joints at once", "expected"),
        (count_configurations, "a turn of θ1 only", "counts the configurations"),
        (count_zero_for_no_move, "no motion at all", "at least one step"),
        (count_link2_always, "a thick quill: a turn of θ1 only", "expected"),
    ])


def test_sample_count_solution_and_reference_are_the_librarys_count(solutions):
    """The notebook's R1, R2 and count on seeded random moves of three robots: the library's samples_needed
    (its R1, R2 are max_point_speed's), and a step of that size moves no point of the arm more than the
    tolerance (dense points of the capsules, moved by forward kinematics: an independent oracle)."""
    mine = solutions["sample_count"]
    rng = np.random.default_rng(61)
    robots = (load_robot("cobra600"), load_robot("paper_scara"), _thick_quill_robot())
    for k in range(150):
        rb = robots[k % 3]
        a = rng.uniform(-1, 1, 3) * (2.0, 2.5, 0.1) + (0, 0, 0.1)
        b = a + rng.normal(0, (0.2, 0.3, 0.05))
        tol = float(rng.choice((1e-4, 5e-4, 2e-3)))
        want = int(samples_needed(rb, a, b, tol))
        assert sample_count_reference(rb, a, b, tol) == want
        if not _near_whole(rb, a, b, tol):
            assert mine(rb, tuple(a), tuple(b), tol) == want, (rb.name, a, b, tol)
    assert max_point_speed(robots[2]) == pytest.approx((0.325 + 0.275 + 0.07, 0.275 + 0.07))
    # the displacement bound: the largest move of a capsule point over one step, never above the tolerance
    rb = robots[2]
    a, b, tol = np.array([0.2, 1.1, 0.05]), np.array([0.5, 0.7, 0.09]), 5e-3
    n = mine(rb, tuple(a), tuple(b), tol)
    q = a + np.linspace(0, 1, 4 * n + 1)[:, None] * (b - a)          # quarter steps
    pts = rb.link_points(q[:, 0], q[:, 1], q[:, 2], spacing=0.02)
    # four quarter-step chords are at most the path of a point over one step, which the bound bounds
    worst = max(4 * float(np.linalg.norm(np.diff(pts[name], axis=0), axis=-1).max())
                for name in ("link1", "link2", "link3"))
    assert 0 < worst <= tol


def test_sample_count_cases_are_away_from_whole_numbers_of_tolerances():
    """No fixed case of the check lies where the rounding of a sum could decide the ceiling."""
    import scara_lib.exercises.nb06_real_arm as M
    seen = []
    orig = M.run
    try:
        M.run = lambda name, fn, cases, draw=True: seen.extend(cases) or orig(name, fn, cases, draw=draw)
        _quiet(M.check_sample_count, stub)
    finally:
        M.run = orig
    assert len(seen) >= 15
    assert not [c.label for c in seen if _near_whole(*c.args)]


def test_sample_count_refuses_what_is_not_a_whole_number(solutions):
    right = solutions["sample_count"]
    for answer, words in ((lambda *a: float(right(*a)) + 0.5, "a whole number of steps"),
                          (lambda *a: str(right(*a)), "a whole number of steps"), (lambda *a: True, "True/False")):
        rep, text = _quiet(check_sample_count, answer)
        assert rep.status == "failed" and words in text
    assert _quiet(check_sample_count, lambda *a: np.int64(right(*a)))[0].ok
    assert _quiet(check_sample_count, lambda *a: float(right(*a)))[0].ok


# ------------------------------------------------------------------ 06-2: re-plan with fatter links
def _replan_with(delta_of, *, links=("link1", "link2", "link3"), safe=False, real=True, replan=True):
    def replan_inflated(robot, scene):
        dz = discretize(robot, scene).grid.dz
        delta = delta_of(scene.cell_size, dz)
        caps = dict(robot.links)
        for name in links:
            caps[name] = dataclasses.replace(caps[name], radius=caps[name].radius + delta)
        fat = dataclasses.replace(robot, links=caps)
        result = plan(fat, scene, allow_robot_mismatch=True, safe=safe) if replan else plan(robot, scene)
        return fat, result, verify_motion(robot if real else fat, scene, result.joints).clearance
    return replan_inflated


def _half_diagonal(s, dz):
    return 0.5 * math.sqrt(2 * s * s + dz * dz)


RING = "the elbow ring at 2 cm (the paper's path dips into the post)"


@pytest.fixture
def ring_case_only(monkeypatch):
    """The re-plan check on its first case only (every wrong answer below fails there): a full check of a
    wrong answer would plan all its cases."""
    import scara_lib.exercises.nb06_real_arm as M
    monkeypatch.setattr(M, "_REPLAN_CASES", M._REPLAN_CASES[:1])


def test_replan_check_passes_the_notebook(solutions):
    rep, text = _quiet(check_replan_inflated, solutions["replan_inflated"])
    assert rep.ok and rep.n_cases == len(_REPLAN_CASES) >= 6, text


def test_replan_check_fails_classic_mistakes(solutions, ring_case_only):
    nb = solutions["replan_inflated"]

    def result_clearance(robot, scene):            # the fat robot's own clearance, not the real one's
        fat, result, _ = nb(robot, scene)
        return fat, result, result.clearance

    def two_things(robot, scene):
        return nb(robot, scene)[:2]

    _assert_separates(check_replan_inflated, nb, [
        (_replan_with(lambda s, dz: s / 2), RING, "expected 77.614 mm"),                       # half a side
        (_replan_with(lambda s, dz: math.sqrt(3) * s / 2), RING, "half the space diagonal"),   # a cube's, dz ignored
        (_replan_with(_half_diagonal, links=("link2",)), RING, "your link1 has a radius of 60.000 mm"),
        (_replan_with(_half_diagonal, links=("base", "link1", "link2", "link3")), RING, "the base never moves"),
        (_replan_with(_half_diagonal, replan=False), RING, "is not the plan of the paper's rule"),
        (_replan_with(_half_diagonal, safe=True), RING, "safe-mode plan"),
        (_replan_with(_half_diagonal, real=False), RING, "the clearance of the inflated robot"),
        (result_clearance, RING, "check the path on the real robot"),
        (two_things, RING, "return three things"),
    ])


def test_replan_check_passes_other_ways_of_writing_the_radius():
    """The same radius by another formula (a rounding apart) gives the same plan: not an unfair failure."""
    other = _replan_with(lambda s, dz: math.hypot(s, s, dz) / 2)
    rep, text = _quiet(check_replan_inflated, other)
    assert rep.ok, text


def test_replan_reference_inflates_by_half_a_cell_diagonal_and_keeps_the_real_robot_clear():
    """Every case: the reference's radii are the old exercise's inflated radius, only the moving links change,
    the fat robot reaches the goal and its path keeps the real robot clear; the path differs from the paper's
    rule with the real links, and on the first case that one collides (what the exercise repairs)."""
    for k, (name, cs, _) in enumerate(_REPLAN_CASES):
        robot, scene, big, res, cl, paper = _replan_case(name, cs)
        dz = res.grid.dz
        assert dz == discretize(robot, scene).grid.dz
        assert big.links["base"] == robot.links["base"]
        for link in ("link1", "link2", "link3"):
            assert big.links[link].radius == pytest.approx(
                inflated_radius_reference(robot.links[link].radius, cs, dz), abs=1e-12)
            assert big.links[link].p0 == robot.links[link].p0 and big.links[link].p1 == robot.links[link].p1
        assert res.reached and not res.safe and cl >= 0
        assert cl == verify_motion(robot, scene, res.joints).clearance
        assert res.joints.shape != paper.joints.shape or not np.allclose(res.joints, paper.joints)
        # the real robot keeps what the fat one keeps, and half a diagonal more (up to the sampling)
        assert cl >= res.clearance + _half_diagonal(cs, dz) - 5e-4
        if k == 0:
            assert paper.reached and paper.clearance < 0
    with pytest.raises(ValueError, match="delta must not be negative"):
        inflate_robot(load_robot("cobra600"), -0.01)


def test_replan_check_reports_answers_of_the_wrong_kind(solutions, ring_case_only):
    nb = solutions["replan_inflated"]
    for answer, words in ((lambda r, s: None, "return three things"),
                          (lambda r, s: ("robot", nb(r, s)[1], 0.0), "should be a Scara"),
                          (lambda r, s: (nb(r, s)[0], nb(r, s)[1].joints, 0.0), "should be the PlanResult"),
                          (lambda r, s: (*nb(r, s)[:2], "19 mm"), "the clearance (the third thing returned)")):
        rep, text = _quiet(check_replan_inflated, answer)
        assert rep.status == "failed" and words in text and len(text) < 4000, text


# ------------------------------------------------------------------ 06-3: capsule-box clearance
def cb_ends_only(p0, p1, radius, lo, hi):
    return min(float(point_box_distance(p0, lo, hi)), float(point_box_distance(p1, lo, hi))) - radius


def cb_midpoint(p0, p1, radius, lo, hi):
    return float(point_box_distance(np.add(p0, p1) / 2, lo, hi)) - radius


def cb_no_radius(p0, p1, radius, lo, hi):
    return float(segment_box_distance(p0, p1, lo, hi))


def cb_never_negative(p0, p1, radius, lo, hi):
    return max(0.0, float(segment_box_distance(p0, p1, lo, hi)) - radius)


def cb_bounding_box(p0, p1, radius, lo, hi):
    """The distance between the segment's bounding box and the box: too small for a diagonal segment."""
    gap = np.maximum(0.0, np.maximum(np.subtract(lo, np.maximum(p0, p1)), np.subtract(np.minimum(p0, p1), hi)))
    return float(np.linalg.norm(gap)) - radius


def cb_sampled(p0, p1, radius, lo, hi, n=10_000):
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return float(point_box_distance(np.asarray(p0) + t * np.subtract(p1, p0), lo, hi).min()) - radius


def _ternary(f, a, b, steps=200):
    for _ in range(steps):
        m1, m2 = a + (b - a) / 3, b - (b - a) / 3
        a, b = (a, m2) if f(m1) <= f(m2) else (m1, b)
    return (a + b) / 2


def cb_whole_line(p0, p1, radius, lo, hi):
    """The distance of the infinite line through p0 and p1, not of the segment."""
    f = lambda t: float(point_box_distance(np.asarray(p0) + t * np.subtract(p1, p0), lo, hi))
    return f(_ternary(f, -20.0, 21.0)) - radius


def cb_ternary(p0, p1, radius, lo, hi):
    """A right answer by another road: the distance is convex along the segment."""
    f = lambda t: float(point_box_distance(np.asarray(p0) + t * np.subtract(p1, p0), lo, hi))
    return min(f(0.0), f(1.0), f(_ternary(f, 0.0, 1.0))) - radius


def cb_library_signed(p0, p1, radius, lo, hi):
    return float(signed_segment_box_distance(p0, p1, lo, hi)) - radius


def test_capsule_box_check_passes_the_notebook_and_fails_classic_mistakes(solutions):
    _assert_separates(check_capsule_box_clearance, solutions["capsule_box_clearance"], [
        (cb_ends_only, "the axis crosses the box (both ends outside it)", "expected -0.0500000 m"),
        (cb_midpoint, "an end point is the closest point", "expected 0.0300000 m"),
        (cb_no_radius, "the axis crosses the box (both ends outside it)", "negative"),
        (cb_never_negative, "the axis crosses the box (both ends outside it)", "negative"),
        (cb_bounding_box, "the closest point is inside the segment, at a vertical edge", "expected 0.0200000 m"),
        (cb_sampled, "grazing a vertical edge 0.02 mm away (radius 0)", "expected 0.0000200 m"),
        (cb_whole_line, "an end point is the closest point", "expected 0.0300000 m"),
    ])
    # forgetting the radius is named as such where the capsule does not overlap
    rep, text = _quiet(check_capsule_box_clearance,
                       lambda p0, p1, r, lo, hi: cb_no_radius(p0, p1, r, lo, hi) if r < 0.03 else -r)
    assert "subtract the radius" in text


def test_capsule_box_check_passes_other_right_answers():
    for right in (cb_ternary, cb_library_signed, capsule_box_clearance_reference):
        assert _quiet(check_capsule_box_clearance, right)[0].ok, right.__name__


def _dense_oracle(p0, p1, lo, hi, n=2_001):
    """The segment-box distance from dense samples, refined around the best one (an upper bound, close)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    t = np.linspace(0, 1, n)
    d = point_box_distance(p0 + t[:, None] * (p1 - p0), lo, hi)
    k = int(np.argmin(d))
    f = lambda s: float(point_box_distance(p0 + s * (p1 - p0), lo, hi))
    s = _ternary(f, t[max(k - 1, 0)], t[min(k + 1, n - 1)], steps=80)
    return min(float(d[k]), f(s))


def test_capsule_box_solution_and_reference_agree_with_an_oracle(solutions):
    """The notebook's solution and the reference (the library) on the check's cases and on seeded random
    segments, boxes and degenerate cases; both within 1e-9 m of a dense-sampling oracle."""
    mine = solutions["capsule_box_clearance"]
    rng = np.random.default_rng(63)
    cases = [(p0, p1, r, lo, hi) for p0, p1, r, (lo, hi), _ in _capsule_cases()]
    for _ in range(150):
        lo = rng.uniform(-1, 1, 3)
        hi = lo + rng.uniform(0, 1, 3) * (rng.random(3) > 0.1)        # some flat boxes
        p0 = rng.uniform(-2, 2, 3)
        p1 = p0 + rng.normal(0, 1, 3) * (rng.random(3) > 0.2)         # axis-parallel and zero-length segments
        cases.append((p0, p1, float(rng.uniform(0, 0.2)), lo, hi))
    for p0, p1, r, lo, hi in cases:
        ref = capsule_box_clearance_reference(p0, p1, r, lo, hi)
        assert mine(p0, p1, r, lo, hi) == pytest.approx(ref, abs=1e-12)
        assert ref + r == pytest.approx(_dense_oracle(p0, p1, lo, hi), abs=1e-9)


def test_capsule_box_cases_cover_the_situations_the_exercise_names():
    cases = {label: (p0, p1, r, lo, hi) for p0, p1, r, (lo, hi), label in _capsule_cases()}
    d = {k: float(segment_box_distance(p0, p1, lo, hi)) for k, (p0, p1, r, lo, hi) in cases.items()}
    r = {k: v[2] for k, v in cases.items()}
    assert d["the axis crosses the box (both ends outside it)"] == 0.0
    assert d["touching: the distance equals the radius"] == pytest.approx(r["touching: the distance equals the radius"])
    overlap = "the capsule overlaps the box, its axis outside"
    assert 0 < d[overlap] < r[overlap]
    assert d["grazing a vertical edge 0.02 mm away (radius 0)"] == pytest.approx(2e-5, rel=1e-6)
    assert len(cases) >= 20 and sum(v < 0 for v in (d[k] - r[k] for k in d)) >= 4


# ------------------------------------------------------------------ every new check
@pytest.mark.parametrize("check", [check_sample_count, check_replan_inflated, check_capsule_box_clearance],
                         ids=lambda c: c.__name__)
def test_a_stub_is_not_implemented_and_an_error_is_reported(check):
    rep, text = _quiet(check, stub)
    assert rep.status == "not implemented" and "is not implemented yet" in text

    def broken(*args):
        return 1 / 0
    rep, text = _quiet(check, broken)
    assert rep.status == "failed" and "ZeroDivisionError" in rep.first_failure and "0x" not in text


def test_notebook_06_exercises_have_markers_labels_points_and_checks():
    cells = _cells()
    heads = [re.match(r"### Exercise (\d) \((easy|medium|hard)\)", _src(c)) for c in cells
             if c["cell_type"] == "markdown"]
    assert [(m.group(1), m.group(2)) for m in heads if m] == [("1", "medium"), ("2", "medium"), ("3", "hard")]
    sols = [c for c in cells if "### BEGIN SOLUTION" in _src(c)]
    assert len(sols) == 3 and all("### END SOLUTION" in _src(c) for c in sols)
    checks = [(_src(c).strip(), c["metadata"]["nbgrader"]["points"]) for c in cells
              if _src(c).lstrip().startswith("check_")]
    assert checks == [("check_sample_count(sample_count).assert_ok()", 2),
                      ("check_replan_inflated(replan_inflated).assert_ok()", 2),
                      ("check_capsule_box_clearance(capsule_box_clearance).assert_ok()", 3)]
    # the exercises' prose quotes no number the code computes (the ones it names are inputs or definitions)
    exercises = "\n".join(_src(c) for c in cells if c["cell_type"] == "markdown"
                          and "exercises" in c["metadata"].get("tags", []))
    assert not re.findall(r"\d+\.\d+\s*(?:mm|m\b)", exercises)


# ------------------------------------------------------------------ the notebook's earlier exercises
# (their checkers are kept in scara_lib.exercises; the notebook no longer uses them)
def inflated_radius(radius, cell_size, dz):
    return radius + 0.5 * math.sqrt(2 * cell_size ** 2 + dz ** 2)


def move_is_safe(robot, scene, q_a, q_b, margin):
    return bool(verify_motion(robot, scene, [q_a, q_b]).clearance >= margin)


def ring_post_moved(shift=(-0.0012, 0.0016, 0.0)):
    """The ring's post moved 2 mm towards the goal: a goal the paper's rule loses."""
    ring = load_scene("cobra600_elbow_ring")
    post = ring.obstacles[0]
    moved = Box(tuple(np.add(post.lo, shift)), tuple(np.add(post.hi, shift)), post.name)
    return dataclasses.replace(ring, obstacles=(moved,) + tuple(ring.obstacles[1:]), name="ring, post moved")


def test_earlier_checkers_pass_right_answers(capsys):
    assert check_inflated_radius(inflated_radius).ok
    assert check_move_is_safe(move_is_safe).ok
    assert check_lost_goal_scene(ring_post_moved()).ok
    assert check_move_is_safe(move_is_safe_sampled).ok


def move_is_safe_sampled(robot, scene, q_a, q_b, margin):
    """The student's own sampling: the sampled minimum, 0.2 mm apart."""
    from scara_lib.collision.clearance import configuration_clearance
    from scara_lib.data import as_box_arrays
    from scara_lib.collision.motion import samples_needed
    n = int(samples_needed(robot, q_a, q_b, 2e-4))
    s = np.linspace(0, 1, n + 1)[:, None]
    q = np.asarray(q_a) + s * (np.asarray(q_b) - np.asarray(q_a))
    c = configuration_clearance(robot, as_box_arrays(scene), q[:, 0], q[:, 1], q[:, 2]).clearance
    return bool(c.min() >= margin)


@pytest.mark.parametrize("wrong, label", [
    (lambda r, s, dz: r + s / 2, "paper SCARA link 2"),                                   # half a side
    (lambda r, s, dz: r + 0.5 * math.sqrt(3) * s, "Cobra 600, dz = 21 mm"),              # a cube's diagonal
    (lambda r, s, dz: r + math.sqrt(2 * s ** 2 + dz ** 2), "paper SCARA link 2"),        # the whole diagonal
])
def test_inflated_radius_wrong(wrong, label, capsys):
    rep = check_inflated_radius(wrong)
    assert rep.status == "failed" and label in rep.first_failure


@pytest.mark.parametrize("wrong, label", [
    (lambda robot, scene, a, b, m: True, "the paper path's worst move"),
    # only the two ends: misses what happens between them
    (lambda robot, scene, a, b, m: bool(verify_motion(robot, scene, [a]).clearance >= m
                                        and verify_motion(robot, scene, [b]).clearance >= m), "a long sweep of θ1 with both ends clear"),
    # forgets the margin
    (lambda robot, scene, a, b, m: bool(verify_motion(robot, scene, [a, b]).clearance >= 0),
     "a move with less room than the margin"),
])
def test_move_is_safe_wrong(wrong, label, capsys):
    rep = check_move_is_safe(wrong)
    assert rep.status == "failed" and label in rep.first_failure


def test_move_is_safe_error_is_reported(capsys):
    def broken(robot, scene, a, b, m):
        return 1 / 0
    rep = check_move_is_safe(broken)
    assert rep.status == "failed" and "ZeroDivisionError" in rep.first_failure


@pytest.mark.parametrize("scene, words", [
    (None, None),
    ("fig15_elbow_change", "should be a scara_lib Scene"),
    # the notebook's own example, at a cell size where the rule loses the goal: refused
    (dataclasses.replace(load_scene("fig15_elbow_change"), cell_size=0.015), "the notebook's own example"),
    # the rule reaches it: not a lost goal
    (load_scene("fig08_environment"), "the paper's rule reaches this goal"),
    # lost by both: the real arm cannot reach it either
    (load_scene("unreachable_goal"), "the real arm cannot reach it either"),
    # the post moved the other way: its cells leave the goal free, the rule still reaches it
    (ring_post_moved((0.0012, -0.0016, 0.0)), "the paper's rule reaches this goal"),
])
def test_lost_goal_scene_wrong(scene, words, capsys):
    rep = check_lost_goal_scene(scene)
    assert not rep.ok
    if words is None:
        assert rep.status == "not implemented"
    else:
        assert words in rep.first_failure


# ------------------------------------------------------------------ answers and arguments of the checks
@pytest.mark.parametrize("margin, words", [
    (float("nan"), "margin must be a finite number"), (float("inf"), "margin must be a finite number"),
    ("5mm", "margin must be a number"), (True, "margin must be a number"), (None, "margin must be a number"),
    (-0.001, "margin must not be negative"), ([0.005], "margin must be a number"),
])
def test_move_is_safe_refuses_a_margin_that_is_not_one(margin, words, capsys):
    with pytest.raises(ValueError, match=words):     # the library's InputError for a wrong kind
        check_move_is_safe(move_is_safe, margin=margin)
    assert capsys.readouterr().out == ""          # refused before any case, never "passed"


def test_move_is_safe_at_other_margins(capsys):
    import numpy as np
    for margin in (0.0, np.float64(0.01)):
        rep = check_move_is_safe(move_is_safe, margin=margin)
        assert rep.ok and rep.n_cases >= 10


@pytest.mark.parametrize("answer, words", [
    (lambda r, s, dz: str(inflated_radius(r, s, dz)), "text: return the number itself"),
    (lambda r, s, dz: math.nan, "not finite"), (lambda r, s, dz: math.inf, "not finite"),
    (lambda r, s, dz: complex(inflated_radius(r, s, dz)), "complex"), (lambda r, s, dz: True, "True/False"),
    (lambda r, s, dz: [inflated_radius(r, s, dz)], "a list"),
])
def test_inflated_radius_answers_must_be_real_numbers(answer, words, capsys):
    rep = check_inflated_radius(answer)
    assert rep.status == "failed" and "should be a finite real number of metres" in rep.text and words in rep.text


def test_inflated_radius_accepts_any_real_number_type(capsys):
    import fractions

    import numpy as np
    import sympy as sp
    for convert in (np.float64, sp.Float, fractions.Fraction, np.array,
                    lambda v: sp.sqrt(sp.Float(v) ** 2)):
        assert check_inflated_radius(lambda r, s, dz: convert(inflated_radius(r, s, dz))).ok
    assert check_inflated_radius(lambda r, s, dz: r + sp.sqrt(2 * s ** 2 + dz ** 2) / 2).ok
