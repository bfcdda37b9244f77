"""Notebook 07's course material: its self-checks, its widget's helpers, its benchmark and its scaffolding.

Each check must pass the notebook's own solution (run from the notebook's exercise cells) and fail
plausible wrong ones (the classic mistakes), naming the failing case.  The references agree with
the library: the farthest-safe step with a plain loop over ``verify_motion`` (the check itself
decides with ``certify_segments``), the joint mask with ``safe_node_masks``, the synchronised move
with ``segment_time`` and a brute-force search over (T, ρ), A*'s problems with ``plan_metric`` and
the library's heap search.  No test here pins the notebook's prose: its numbers are outputs of its
cells, which nbval compares.
"""
from __future__ import annotations

import contextlib
import heapq
import importlib.util
import io
import json
import math
import re

import numpy as np
import pytest

from scara_lib import load_robot, load_scene, plan, time_parameterize, verify_motion
from scara_lib.collision.clearance import configuration_clearance
from scara_lib.exercises import check_astar_heuristic, check_farthest_safe, check_trapezoid_time
from scara_lib.exercises.nb07_beyond import (_JOINT_CASES, _SHORTCUT_CASES, AStarProblem, _astar_cases, _joint_case,
                                              _sync_fixed, astar_heuristic_reference, astar_problem, case_path,
                                              check_astar, check_joint_free_mask, check_synchronised_move,
                                              example_astar_problem, farthest_safe_reference,
                                              joint_free_mask_reference, synchronised_move_reference)
from scara_lib.resources import data_dir
from tools import NOTEBOOKS
from scara_lib.smoothing import shortcut
from scara_lib.timing import segment_time
from scara_lib.timing import trapezoid_time as library_trapezoid_time
from scara_lib.widgets.beyond import PLANNERS, beyond_text

NB07 = NOTEBOOKS / "07_beyond_the_paper.ipynb"
BENCH = NOTEBOOKS.parent / "tests" / "benchmarks" / "bench_scaling.py"


def _cells():
    return json.loads(NB07.read_text(encoding="utf-8"))["cells"]


def _src(cell) -> str:
    return "".join(cell["source"])


@pytest.fixture(scope="module")
def solutions() -> dict:
    """What the exercise cells of notebook 07 define (solutions included, checks left out): the
    exercise cells run on their own, as tests/test_exercises.py runs them."""
    ns: dict = {}
    for cell in _cells():
        src = _src(cell)
        if (cell["cell_type"] == "code" and "exercises" in cell["metadata"].get("tags", [])
                and not src.lstrip().startswith("check_")):
            with contextlib.redirect_stdout(io.StringIO()):
                exec(compile(src, str(NB07), "exec"), ns)
    return ns


def _quiet(fn, *args):
    with contextlib.redirect_stdout(io.StringIO()) as out:
        rep = fn(*args, draw=False)
    return rep, out.getvalue()


def _assert_separates(check, right, wrongs):
    """``check`` passes the notebook's solution and fails each wrong answer with a first
    failing case (and, for a pair ``(fn, word)``, a report that says ``word``)."""
    rep, _ = _quiet(check, right)
    assert rep.ok, rep.text
    for wrong in wrongs:
        wrong, word = wrong if isinstance(wrong, tuple) else (wrong, "")
        rep, text = _quiet(check, wrong)
        assert not rep.ok and rep.status == "failed", wrong.__name__
        assert "First failing case" in text and word in text, text


# ------------------------------------------------------------------ 07-1: the heuristic
def h_manhattan(cell, goal, relation, dz):
    """Manhattan distance in metres: overestimates along a diagonal (not admissible)."""
    df, dc, dh = (abs(a - b) for a, b in zip(cell, goal))
    return (df + dc) * relation + dh * dz


def h_no_dz(cell, goal, relation, dz):
    """Layers taken as `relation` apart, too."""
    return relation * math.dist(cell, goal)


def h_moves(cell, goal, relation, dz):
    """The number of 26-connected moves (unit costs), not metres."""
    return float(max(abs(a - b) for a, b in zip(cell, goal)))


def test_heuristic_check_passes_the_notebook_and_fails_wrong_ones(solutions):
    _assert_separates(check_astar_heuristic, solutions["astar_heuristic"],
                      ((h_manhattan, "not admissible"), (h_no_dz, "expected"), (h_moves, "expected")))


def test_heuristic_reference_is_the_librarys_heuristic():
    """The same number as plan_metric's A* heap starts with: the distance the search computes."""
    for cell, goal, rel, dz in (((0, 0, 0), (3, 4, 0), 0.02, 0.021), ((1, 2, 3), (3, 2, 1), 0.025, 0.01)):
        centres = np.array([np.multiply(cell, (rel, rel, dz)), np.multiply(goal, (rel, rel, dz))])
        assert astar_heuristic_reference(cell, goal, rel, dz) == pytest.approx(np.linalg.norm(np.diff(centres, axis=0)))


# ------------------------------------------------------------------ trapezoid time (a former exercise)
def tt_right(distance, v_max, a_max):
    d = abs(distance)
    return d / v_max + v_max / a_max if d >= v_max ** 2 / a_max else 2.0 * math.sqrt(d / a_max)


def tt_always_cruise(distance, v_max, a_max):
    return abs(distance) / v_max + v_max / a_max


def tt_always_triangle(distance, v_max, a_max):
    return 2.0 * math.sqrt(abs(distance) / a_max)


def tt_signed(distance, v_max, a_max):
    """Forgets |distance|: a move backwards gets a negative time (or a math domain error)."""
    if distance >= v_max ** 2 / a_max:
        return distance / v_max + v_max / a_max
    return 2.0 * math.sqrt(distance / a_max)


def test_trapezoid_check_passes_the_formula_and_fails_wrong_ones():
    """check_trapezoid_time is no longer an exercise of the notebook (exercise 07-4 times a whole
    synchronised segment); it stays a public checker."""
    _assert_separates(check_trapezoid_time, tt_right, (tt_always_cruise, tt_always_triangle, tt_signed))


# ------------------------------------------------------------------ 07-3: farthest safe waypoint
def fs_forward(robot, scene, joints, i, margin):
    """Scans forward and stops at the first unsafe waypoint (assumes safety is monotone)."""
    j = i + 1
    while j + 1 < len(joints) and verify_motion(robot, scene, [joints[i], joints[j + 1]]).clearance >= margin:
        j += 1
    return j


def fs_ends_only(robot, scene, joints, i, margin):
    """Checks the waypoint's own configuration, not the motion to it."""
    for j in range(len(joints) - 1, i + 1, -1):
        if verify_motion(robot, scene, [joints[j]]).clearance >= margin:
            return j
    return i + 1


def fs_last(robot, scene, joints, i, margin):
    return len(joints) - 1


def test_farthest_safe_check_passes_the_notebook_and_fails_wrong_ones(solutions):
    _assert_separates(check_farthest_safe, solutions["farthest_safe"], (fs_forward, fs_ends_only, fs_last))


def test_farthest_safe_reference_against_a_plain_verify_motion_loop():
    """The reference (certify_segments) against the literal definition, on every case of the check,
    and its first step from the start is the first jump of `shortcut`."""
    for name, i, margin, _ in _SHORTCUT_CASES:
        robot, scene, q = case_path(name)
        want = next((j for j in range(len(q) - 1, i + 1, -1)
                     if verify_motion(robot, scene, [q[i], q[j]]).clearance >= margin), i + 1)
        assert farthest_safe_reference(robot, scene, q, i, margin) == want, (name, i, margin)
        if i == 0 and margin == 0.0:
            assert shortcut(robot, scene, q).kept[1] == want
    # the cases separate the forward scan from the right answer (safety is not monotone there)
    robot, scene, q = case_path("fig08_environment")
    assert fs_forward(robot, scene, q, 0, 0.0) != farthest_safe_reference(robot, scene, q, 0, 0.0)


# ------------------------------------------------------------------ 07-2: the joint grid's free nodes
def _axes(robot, shape, **kw):
    lims = (robot.theta1_limits, robot.theta2_limits, robot.d_limits)
    return [np.linspace(lo, hi, n, **kw) for (lo, hi), n in zip(lims, shape)]


def _clearance(robot, scene, axes, indexing="ij"):
    return configuration_clearance(robot, scene, *np.meshgrid(*axes, indexing=indexing)).clearance


def jm_no_margin(robot, scene, shape, margin):
    return _clearance(robot, scene, _axes(robot, shape)) >= 0.0


def jm_strict(robot, scene, shape, margin):
    return _clearance(robot, scene, _axes(robot, shape)) > margin


def jm_xy(robot, scene, shape, margin):
    """np.meshgrid's default indexing: θ1 and θ2 swapped."""
    return _clearance(robot, scene, _axes(robot, shape), indexing="xy") >= margin


def jm_endpoint(robot, scene, shape, margin):
    """The upper joint limits left out (endpoint=False)."""
    return _clearance(robot, scene, _axes(robot, shape, endpoint=False)) >= margin


def jm_arange(robot, scene, shape, margin):
    lims = (robot.theta1_limits, robot.theta2_limits, robot.d_limits)
    axes = [np.arange(lo, hi, (hi - lo) / (n - 1)) for (lo, hi), n in zip(lims, shape)]
    return _clearance(robot, scene, axes) >= margin


def jm_zeros_ones(robot, scene, shape, margin):
    return (_clearance(robot, scene, _axes(robot, shape)) >= margin).astype(int)


def test_joint_free_mask_check_passes_the_notebook_and_fails_wrong_ones(solutions):
    _assert_separates(check_joint_free_mask, solutions["joint_free_mask"],
                      ((jm_no_margin, "the margin is ignored"), (jm_strict, "so it is free (>=)"),
                       (jm_xy, "θ1 and θ2 are swapped"), (jm_endpoint, "short of the upper joint limits"),
                       (jm_arange, "expected (12, 16, 4)"), (jm_zeros_ones, "boolean array")))


def test_joint_mask_reference_is_the_librarys_safe_node_mask():
    """Each case's nodes are those of a JointGrid, its clearance that of safe_node_masks (the
    planner's own), and the masks agree wherever the clearance is not within the library's
    tolerance of the threshold; the tie case has nodes exactly at the margin, which are free."""
    from scara_lib.collision.swept import safe_node_masks
    from scara_lib.grid import JointGrid
    tol = 0.01                     # the moves' sampling tolerance; the nodes' threshold is margin + tol / 2
    for rname, sname, shape, margin, label in _JOINT_CASES:
        robot, scene, margin, cl = _joint_case(rname, sname, shape, margin)
        lims = (robot.theta1_limits, robot.theta2_limits, robot.d_limits)
        jg = JointGrid.for_robot(robot, [(hi - lo) / (n - 1) for (lo, hi), n in zip(lims, shape)])
        assert jg.shape == shape, label
        for ax, mine in zip(jg.axes, _axes(robot, shape)):
            assert np.array_equal(ax, mine), label
        lib = safe_node_masks(robot, jg, scene, margin=margin - tol / 2, tolerance=tol)
        assert np.allclose(lib.clearance[0], cl, rtol=0, atol=1e-9), label
        ref = joint_free_mask_reference(robot, scene, shape, margin)
        away = np.abs(cl - margin) > 1e-9             # the two clearances are equal up to rounding
        assert np.array_equal(ref[away], lib.free[0][away]) and away.mean() > 0.9, label
        assert 0 < ref.sum() < ref.size, label
    robot, scene, margin, cl = _joint_case(*_JOINT_CASES[-1][:4])
    assert np.any(cl == margin) and joint_free_mask_reference(robot, scene, _JOINT_CASES[-1][2], margin)[cl == margin].all()


# ------------------------------------------------------------------ 07-4: the synchronised move
def sm_max_alone(delta, v, a):
    """The slowest joint's own trapezoid (time and ramp): the other joints may not keep up."""
    times = [library_trapezoid_time(x, vv, aa) for x, vv, aa in zip(delta, v, a)]
    k = int(np.argmax(times))
    T = times[k]
    if T == 0:
        return 0.0, 0.5
    return T, (0.5 if abs(delta[k]) < v[k] ** 2 / a[k] else (v[k] / a[k]) / T)


def sm_per_joint(delta, v, a):
    """Each joint its own time: not synchronised."""
    return [library_trapezoid_time(x, vv, aa) for x, vv, aa in zip(delta, v, a)], [0.5, 0.5, 0.5]


def sm_always_cruise(delta, v, a):
    """The triangle case mishandled: always V + A/V."""
    D = np.abs(delta)
    V, A = max(D / np.array(v)), max(D / np.array(a))
    if V == 0:
        return 0.0, 0.5
    T = V + A / V
    return T, 1 - V / T


def sm_path_parameter(delta, v, a):
    """The path parameter's limits v_k / |Δ_k|: right, but divides by a joint that does not move."""
    vs = min(vv / abs(x) for x, vv in zip(delta, v))
    acc = min(aa / abs(x) for x, aa in zip(delta, a))
    T = library_trapezoid_time(1.0, vs, acc)
    return T, (0.5 if 1.0 < vs * vs / acc else (vs / acc) / T)


def sm_biggest_joint(delta, v, a):
    """The joint that moves most decides (its limits are not the others')."""
    k = int(np.argmax(np.abs(delta)))
    T = library_trapezoid_time(delta[k], v[k], a[k])
    return T, (0.5 if T == 0 or abs(delta[k]) < v[k] ** 2 / a[k] else (v[k] / a[k]) / T)


def test_synchronised_move_check_passes_the_notebook_and_fails_wrong_ones(solutions):
    _assert_separates(check_synchronised_move, solutions["synchronised_move"],
                      ((sm_max_alone, "would need speed"), (sm_per_joint, "one time per joint"),
                       (sm_always_cruise, "ramp fraction"), (sm_path_parameter, "ZeroDivisionError"),
                       (sm_biggest_joint, "would need acceleration")))


def _brute_force(delta, v, a):
    """min over ρ of the shortest T that ρ allows: max(V / (1 - ρ), sqrt(A / (ρ (1 - ρ)))), on a fine grid."""
    D = np.abs(delta)
    V, A = float(np.max(D / np.asarray(v))), float(np.max(D / np.asarray(a)))
    rho = np.linspace(1e-6, 0.5, 200_001)
    T = np.maximum(V / (1 - rho), np.sqrt(A / (rho * (1 - rho))))
    k = int(np.argmin(T))
    return float(T[k]), float(rho[k])


def test_synchronised_reference_is_segment_time_and_the_optimum(solutions):
    """The reference is segment_time; on every fixed case and on random segments it is the smallest
    feasible T of a brute-force search over ρ, and the notebook's closed form gives the same."""
    rng = np.random.default_rng(17)
    segs = [(d, v, a) for d, v, a, _ in _sync_fixed()]
    segs += [(tuple(rng.uniform(-3, 3, 3) * (rng.random(3) < 0.8)), tuple(rng.uniform(0.2, 8, 3)),
              tuple(rng.uniform(1, 40, 3))) for _ in range(40)]
    for d, v, a in segs:
        T, rho = synchronised_move_reference(d, v, a)
        Tl, rl = segment_time([d], v, a)
        assert (T, rho) == (float(Tl[0]), float(rl[0]))
        Ts, rs = solutions["synchronised_move"](d, v, a)
        if T == 0:
            assert Ts == 0 and not np.any(d)
            continue
        assert Ts == pytest.approx(T, rel=1e-9) and rs == pytest.approx(rho, abs=1e-9)
        Tb, rb = _brute_force(d, v, a)
        assert T <= Tb * (1 + 1e-12) and Tb == pytest.approx(T, rel=1e-5) and rb == pytest.approx(rho, abs=1e-2)
        D = np.abs(d)                                  # every joint keeps its limits (within rounding)
        assert np.all(D / ((1 - rho) * T) <= np.asarray(v) * (1 + 1e-9))
        assert np.all(D / (rho * (1 - rho) * T * T) <= np.asarray(a) * (1 + 1e-9))


# ------------------------------------------------------------------ 07-5: A* on the dual grid
def _make_astar(heuristic=None, cost=None, closed_list=True, goal_on_push=False):
    """A* with one thing changed (the default: right, from a textbook)."""
    def astar(problem):
        goal, rel, dz = problem.goal, problem.relation, problem.dz
        H = heuristic(problem) if heuristic else (lambda s: astar_heuristic_reference(s[:3], goal, rel, dz))
        c = cost(problem) if cost else (lambda x, y: astar_heuristic_reference(x[:3], y[:3], rel, dz))
        start = problem.start
        g, parent, closed = {start: 0.0}, {start: None}, set()

        def back(s):
            path = [s]
            while parent[path[-1]] is not None:
                path.append(parent[path[-1]])
            return path[::-1]

        heap = [(H(start), 0.0, start)]
        while heap:
            _, gs, s = heapq.heappop(heap)
            if closed_list and s in closed:
                continue
            if not goal_on_push and problem.is_goal(s):
                return back(s)
            closed.add(s)
            for n in problem.neighbours(s):
                if closed_list and n in closed:
                    continue
                ng = gs + c(s, n)
                if ng < g.get(n, math.inf):
                    g[n], parent[n] = ng, s
                    if goal_on_push and problem.is_goal(n):
                        return back(n)
                    heapq.heappush(heap, (ng + H(n), ng, n))
        return None
    return astar


astar_textbook = _make_astar()
astar_dijkstra = _make_astar(heuristic=lambda p: (lambda s: 0.0))
astar_manhattan = _make_astar(heuristic=lambda p: (
    lambda s: (abs(s[0] - p.goal[0]) + abs(s[1] - p.goal[1])) * p.relation + abs(s[2] - p.goal[2]) * p.dz))
astar_in_cells = _make_astar(heuristic=lambda p: (lambda s: math.dist(s[:3], p.goal)))
astar_unit_costs = _make_astar(cost=lambda p: (lambda x, y: p.relation if x[:3] != y[:3] else 0.0))
astar_no_closed_list = _make_astar(closed_list=False)
astar_goal_on_push = _make_astar(goal_on_push=True)


def astar_reversed(problem):
    path = astar_textbook(problem)
    return path[::-1] if path else path


def astar_no_path(problem):
    problem.neighbours(problem.start)
    return None


def test_astar_check_passes_the_notebook_and_fails_wrong_ones(solutions):
    _assert_separates(check_astar, solutions["astar"],
                      ((astar_dijkstra, "Dijkstra, in order of g alone, expands"),
                       (astar_manhattan, "g + H ="), (astar_in_cells, "g + H ="),
                       (astar_unit_costs, "every move cost the distance between its cell centres"),
                       (astar_no_closed_list, "keep a closed list"),
                       (astar_goal_on_push, "Test for the goal as you pop a state"),
                       (astar_reversed, "not at the start"), (astar_no_path, "you returned no path")))
    rep, _ = _quiet(check_astar, astar_textbook)      # another right A* (a different heap entry, ties)
    assert rep.ok


def test_astar_cases_agree_with_plan_metric_and_the_librarys_search():
    """The scene cases are plan_metric's searches (the same optimal cost, A* and Dijkstra); on every
    case the full Dijkstra of the check gives the library's cost at the goal, its reference path is
    legal, and the states the library's own A* expands (its tie-breaking, its heuristic array) are
    all among those the check allows."""
    import dataclasses

    from scara_lib.exercises.nb07_beyond import _ASTAR_SCENES
    from scara_lib.planners.metric import plan_metric
    for name, size in _ASTAR_SCENES:
        scene = dataclasses.replace(load_scene(name), cell_size=size)
        robot = load_robot(scene.robot)
        case = next(ref for label, _, ref in _astar_cases() if label.startswith(f"scene {name!r} at {100 * size:g} cm"))
        for method in ("astar", "dijkstra"):
            assert plan_metric(robot, scene, method=method).cost == pytest.approx(case.cost, abs=1e-9), (name, method)
        assert astar_problem(robot, scene).start == case.path[0]
    from scara_lib.search import StateGraph, flat, heap_search
    from scara_lib.grid import moves_of
    n_unreachable = 0
    for label, args, ref in _astar_cases():
        p = AStarProblem(*args)
        goal_costs = [ref.g[s] for s in ref.g if p.is_goal(s)]
        if ref.path is None:
            n_unreachable += 1
            assert not goal_costs, label
            continue
        assert min(goal_costs) == pytest.approx(ref.cost, abs=1e-12), label
        assert ref.path[0] == p.start and p.is_goal(ref.path[-1]), label
        assert all(b in p._moves(a) for a, b in zip(ref.path, ref.path[1:])), label
        # the library's A*: every state it expands (but the goal) is allowed
        moves = moves_of(3)
        goals = np.zeros(p.free.shape, bool)
        for k in (0, 1):
            goals[(k,) + p.goal] = p.free[(k,) + p.goal]
        f, c, h, T = p.start
        fg = flat(StateGraph(free=p.free.copy(), moves=moves, start=(T - 1, f, c, h), goals=goals,
                             linked=np.ascontiguousarray(p.cross)))
        idx = np.indices(fg.padded, dtype=float) - 1
        scale = np.array([p.relation, p.relation, p.dz])[:, None, None, None]
        H = np.sqrt((((idx - np.array(p.goal, float)[:, None, None, None]) * scale) ** 2).sum(axis=0)).reshape(-1)
        r = heap_search(fg, costs=np.sqrt(((moves * scale[:, 0, 0, 0]) ** 2).sum(axis=1)), heuristic=H)
        assert r.cost == pytest.approx(ref.cost, abs=1e-12), label
        popped = {(int(s[1]), int(s[2]), int(s[3]), int(s[0]) + 1) for s in fg.unflat(np.flatnonzero(r.closed))}
        popped = {s for s in popped if not p.is_goal(s)}
        assert popped <= ref.allowed and len(ref.allowed) < ref.n_dijkstra + 1, label
    assert n_unreachable == 1


def test_astar_problem_gives_the_legal_moves_and_refuses_bad_states():
    p = example_astar_problem()
    assert (p.start, p.goal, p.free.shape) == ((0, 0, 0, 1), (0, 7, 1), (2, 6, 8, 2))
    assert not p.free.flags.writeable and not p.cross.flags.writeable
    assert p.is_goal((0, 7, 1, 1)) and p.is_goal((0, 7, 1, 2)) and not p.is_goal((0, 7, 0, 1))
    assert (0, 2, 0, 2) in p.neighbours((0, 2, 0, 1))              # an elbow change in the band
    assert (0, 0, 0, 2) not in p.neighbours((0, 0, 0, 1))          # never out of the start
    assert all(n[3] == 1 and p.free[0][n[:3]] for n in p.neighbours((3, 3, 1, 1)))
    assert len(p.neighbours((2, 2, 0, 2))) == 17 + 1               # 17 in-grid neighbours at h = 0, and the switch
    assert p.cost((0, 0, 0, 1), (1, 1, 1, 1)) == pytest.approx(math.sqrt(2 * 0.02 ** 2 + 0.021 ** 2))
    for bad in ((0, 0, 0), (0, 0, 0, 3), (9, 0, 0, 1), (0.5, 0, 0, 1), "abcd", None):
        with pytest.raises(ValueError, match="a state is"):
            p.neighbours(bad)
    with pytest.raises(ValueError, match="free must be"):
        AStarProblem(np.ones((3, 2, 2, 1), bool), np.zeros((2, 2, 1), bool), (0, 0, 0, 1), (1, 1, 0), 0.02, 0.02)
    with pytest.raises(ValueError, match="not free"):
        AStarProblem(np.zeros((2, 2, 2, 1), bool), np.zeros((2, 2, 1), bool), (0, 0, 0, 1), (1, 1, 0), 0.02, 0.02)
    rep, text = _quiet(check_astar, lambda problem: problem.neighbours((99, 0, 0, 1)))
    assert rep.status == "failed" and "your code raised InputError" in text


def test_astar_check_reports_the_stub_and_wrong_kinds():
    def stub(problem):
        raise NotImplementedError()
    rep, text = _quiet(check_astar, stub)
    assert rep.status == "not implemented" and "is not implemented yet" in text

    def gen(problem):
        yield problem.start
    for student, words in ((gen, "an iterator"), (lambda p: [(0, 0), (1, 1)], "should be a list of cells of 4"),
                           (lambda p: "path", "should be a list of cells")):
        rep, text = _quiet(check_astar, student)
        assert rep.status == "failed" and words in text, text


# ------------------------------------------------------------------ the widget's helpers
def test_every_planner_returns_a_path_to_the_goal_and_its_line():
    """The planners of the comparison give one result type: a path that ends at the goal, its joint travel,
    its states expanded, and the widget's line with the same numbers."""
    scene = load_scene("fig08_environment")
    robot = load_robot(scene.robot)
    for label, planner in PLANNERS.items():
        res = planner(robot, scene)
        assert res.reached and res.goal_error < 1e-9, label
        assert np.allclose(res.joint_travel, np.abs(np.diff(res.joints, axis=0)).sum(axis=0))
        assert 0 < res.n_expanded <= res.n_reached
        assert set(res.elbows.tolist()) <= {1, 2} and len(res.elbows) == len(res.joints) == len(res.points)
        line = beyond_text(label, res)
        assert line.startswith(f"{label}: path length {res.path_length:.3f} m, ")
        assert f"clearance {1000 * res.clearance:+.1f} mm" in line and f"{res.n_expanded} states expanded" in line


def test_the_synchronised_move_is_longer_than_its_slowest_joint():
    """Section 4's example: two joints sharing one ramp fraction take longer than either alone."""
    T, rho = segment_time([[1.0, 1.0, 0.0]], (1.0, 10.0, 1.0), (4.0, 2.0, 10.0))
    alone = max(library_trapezoid_time(1.0, v, a) for v, a in ((1.0, 4.0), (10.0, 2.0)))
    assert T[0] == pytest.approx(1.5, abs=1e-9) and rho[0] == pytest.approx(1 / 3, abs=1e-9)
    assert alone == pytest.approx(math.sqrt(2)) and T[0] > alone


def test_the_timed_motion_of_section_4_stays_within_the_limits():
    ring = load_scene("cobra600_elbow_ring")
    cobra = load_robot(ring.robot)
    res = plan(cobra, ring, safe=True)
    timed = time_parameterize(cobra, shortcut(cobra, ring, res.joints).joints)
    assert timed.times[0] == 0.0 and np.allclose(timed.joints[[0, -1]], res.joints[[0, -1]])
    assert np.all(timed.peak_velocity() <= np.asarray(cobra.velocity_limits) * (1 + 1e-9))
    assert np.all(timed.peak_acceleration() <= np.asarray(cobra.acceleration_limits) * (1 + 1e-9))


# ------------------------------------------------------------------ the benchmark of section 6
def _bench_module():
    spec = importlib.util.spec_from_file_location("bench_scaling", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_benchmark_plans_the_notebooks_planners():
    assert list(_bench_module().PLANNERS) == list(PLANNERS)


def test_the_scaling_file_has_every_planner_at_every_size():
    """What notebook 07's sections 1 and 6 read from data/benchmarks/scaling.json."""
    bench = json.loads((data_dir() / "benchmarks" / "scaling.json").read_text(encoding="utf-8"))
    assert list(bench["planners"]) == list(PLANNERS)
    sizes = bench["planners"]["paper dual grid"]["cell_size"]
    assert sizes == sorted(sizes, reverse=True) and min(sizes) <= 0.005 + 1e-12
    for label, rows in bench["planners"].items():
        n = len(rows["cell_size"])
        assert all(len(rows[k]) == n for k in ("time_s", "cpu_s", "peak_mb", "reached", "n_expanded")), label
        assert rows["cell_size"] == sizes[:n] and all(rows["reached"]), label
    for name in ("fig08_environment", "fig15_elbow_change", "cobra600_elbow_ring"):
        assert list(bench["table"][name]) == list(PLANNERS), name
    for key in ("date", "table_date", "machine", "load_average_start", "load_average_end"):
        assert key in bench, key


# ------------------------------------------------------------------ scaffolding
def test_notebook_07_scaffolding():
    cells = _cells()
    md = [_src(c) for c in cells if c["cell_type"] == "markdown"]
    first, last = md[0], md[-1]
    assert first.startswith("# 07 · ")
    assert re.search(r"\*\*Estimated time:\*\* \d+ minutes", first)
    assert "## Learning objectives" in first and "## Prerequisites" in first
    prereq = first.split("## Prerequisites")[1]
    assert "(05_scara_dual_grid_planner.ipynb)" in prereq and "(06_from_grid_to_real_arm.ipynb)" in prereq
    assert "## Summary" in last
    assert last.rstrip().endswith("**Previous:** [06 · From the grid to the real arm](06_from_grid_to_real_arm.ipynb)"
                                  " · **Next:** none — back to the [README](../README.md)")
    text = "\n".join(md)
    assert "../README.md#glossary" in text and "../README.md#departures-from-the-paper" in text
    assert cells[1]["id"] == "colab-setup"


def test_notebook_07_figures_are_followed_by_what_to_notice_and_widgets_are_ignored():
    cells = _cells()
    for i, c in enumerate(cells):
        src = _src(c)
        if c["cell_type"] == "code" and "plt.show()" in src:
            assert src.rstrip().endswith("plt.show()"), i
            nxt = cells[i + 1]
            assert nxt["cell_type"] == "markdown" and _src(nxt).startswith("What to notice:"), i
        shows_timing = any("print" in line and ("seconds[" in line or "peak_mb" in line or "perf_counter" in line)
                           for line in src.splitlines())
        if c["cell_type"] == "code" and ("widget(" in src or "to_jshtml" in src or shows_timing):
            assert src.startswith("# NBVAL_IGNORE_OUTPUT"), i


def test_notebook_07_uses_the_current_api_and_stores_its_sentences():
    """No removed name in a code cell; every cell that says a sentence (``say(...)``) has it stored
    (a cell stored without outputs would not be compared by nbval)."""
    removed = ("scara_lib.cspace", "scara_lib.search import plan_metric", "plan_numbers", "as_drawable",
               "sampled_motion", "goal_tolerance", ".cells", "connectivity=6", "26-conn.", "6-conn.")
    for i, c in enumerate(_cells()):
        src = _src(c)
        if c["cell_type"] != "code":
            continue
        for name in removed:
            assert name not in src, (i, name)
        if any(line.startswith("say(") for line in src.splitlines()):
            kinds = [o.get("data", {}) for o in c.get("outputs", []) if o.get("output_type") in
                     ("execute_result", "display_data")]
            assert any("text/markdown" in d and "text/plain" in d for d in kinds), i
            assert c.get("execution_count") is not None, i


def test_notebook_07_exercises_have_markers_labels_and_checks():
    cells = _cells()
    heads = [re.match(r"### Exercise (\d) \((easy|medium|hard)\)", _src(c)) for c in cells if c["cell_type"] == "markdown"]
    assert [(m.group(1), m.group(2)) for m in heads if m] == [("1", "easy"), ("2", "medium"), ("3", "medium"),
                                                              ("4", "medium"), ("5", "hard"), ("6", "medium")]
    sols = [c for c in cells if "### BEGIN SOLUTION" in _src(c)]
    assert len(sols) == 6 and all("### END SOLUTION" in _src(c) for c in sols)
    checks = [c for c in cells if _src(c).lstrip().startswith("check_")]
    assert [_src(c).strip() for c in checks] == ["check_astar_heuristic(astar_heuristic).assert_ok()",
                                                 "check_joint_free_mask(joint_free_mask).assert_ok()",
                                                 "check_farthest_safe(farthest_safe).assert_ok()",
                                                 "check_synchronised_move(synchronised_move).assert_ok()",
                                                 "check_astar(astar).assert_ok()",
                                                 "check_rrt_extend(rrt_extend).assert_ok()"]
    # nbgrader: the points follow the difficulty (1 easy, 2 medium, 3 hard), each check after its solution
    assert [c["metadata"]["nbgrader"]["points"] for c in checks] == [1, 2, 2, 2, 3, 2]
    for sol in sols:
        assert sol["metadata"]["nbgrader"]["solution"] and "exercises" in sol["metadata"]["tags"]
    for c in checks:
        i = cells.index(c)
        assert "### BEGIN SOLUTION" in _src(cells[i - 1]) and c["metadata"]["nbgrader"]["grade"]


def test_the_widget_draws_every_planner_and_follows_its_dropdowns():
    """Every planner of the dropdown draws (safe mode's (F, C, H) crossings included) and the
    printed line is the one of the plan made here."""
    from scara_lib.widgets import beyond_widget
    w = beyond_widget(scene="cobra600_elbow_ring")
    ring = load_scene("cobra600_elbow_ring")
    robot = load_robot(ring.robot)
    for label in PLANNERS:
        w.sliders["planner"].value = label
        assert w.last_result is not None, (label, w.output.outputs)
        assert w.last_text == beyond_text(label, PLANNERS[label](robot, ring))
        kinds = [o.get("output_type") for o in w.output.outputs]
        assert kinds == ["stream", "display_data"], (label, kinds)


# ------------------------------------------------------------------ answers that are numbers
def test_heuristic_accepts_any_real_number_type(solutions):
    """sympy's numbers (``sympy.sqrt(2) * 0.02``), numpy's, fractions: the same distance."""
    import fractions

    import sympy as sp
    right = solutions["astar_heuristic"]

    def h_sympy(cell, goal, relation, dz):
        df, dc, dh = (int(a) - int(b) for a, b in zip(cell, goal))
        return sp.sqrt((df * relation) ** 2 + (dc * relation) ** 2 + (dh * dz) ** 2)

    for student in (h_sympy, lambda *a: sp.Float(right(*a)), lambda *a: np.float64(right(*a)),
                    lambda *a: fractions.Fraction(right(*a)), lambda *a: np.array(right(*a)),
                    lambda *a: sp.Float(right(*a)) * sp.sqrt(2) / sp.sqrt(2)):
        rep, text = _quiet(check_astar_heuristic, student)
        assert rep.ok, text


@pytest.mark.parametrize("answer, words", [
    (math.nan, "not finite"), (math.inf, "not finite"), (1 + 2j, "complex"), (True, "True/False"),
    ("0.1", "text"), (None, "NoneType"), (-math.nan, "not finite"),
])
def test_heuristic_refuses_what_is_not_a_finite_real_number(answer, words):
    rep, text = _quiet(check_astar_heuristic, lambda *a: answer)
    assert rep.status == "failed" and "should be a finite real number of metres" in text and words in text
    assert "admissible" not in text                # NaN is not called admissible any more


def test_trapezoid_and_farthest_safe_refuse_wrong_kinds(solutions):
    for answer in (math.nan, "1.0", True, 1j):
        rep, text = _quiet(check_trapezoid_time, lambda *a, v=answer: v)
        assert rep.status == "failed" and "should be a finite real number of seconds" in text
    right = solutions["farthest_safe"]
    rep, _ = _quiet(check_farthest_safe, lambda *a: np.int64(right(*a)))
    assert rep.ok
    for answer in (2.5, "3", True, math.nan):
        rep, text = _quiet(check_farthest_safe, lambda *a, v=answer: v)
        assert rep.status == "failed" and "should be a waypoint index (an int)" in text
