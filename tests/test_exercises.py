"""Tests of the exercise self-checks (scara_lib.exercises).

Each checker must pass the right solution (the one stored in the notebooks, run from
there) and fail deliberately wrong ones, with a report that names the failing case; an exception in
the student's code is reported with its line, never raised; a stub that raises
NotImplementedError gets the "not implemented yet" report.  A hostile student function
(endless loops, sleeps, sys.exit, objects that refuse repr, huge answers, attacks on the
robot or on its arguments) gets a short report within the time limits, which are
configurable and checked; a check given no function says so.
"""
from __future__ import annotations

import contextlib
import dataclasses
import io
import itertools
import json
import math
import sys
import time
import types

import numpy as np
import pytest
import sympy as sp

from scara_lib import Box, IKReason, exercises as ex, load_robot, plan
from scara_lib import symbolic as S
from scara_lib.data import DATA_DIR, robot_from_dict
from tools import NOTEBOOKS
from scara_lib.floodfill import flood_fill
from scara_lib.kinematics import Elbow


# =============================================================== right solutions: the notebooks' own
def _notebook_solutions() -> dict:
    """Run the exercise cells of notebooks 01-05 (solutions included, self-checks left
    out), each notebook in a namespace of its own, and collect what they define: the
    right answers tested here are the very ones a student's instructor hands out."""
    found = {}
    for path in sorted(NOTEBOOKS.glob("0*.ipynb")):
        ns: dict = {}
        for cell in json.loads(path.read_text())["cells"]:
            src = "".join(cell["source"])
            if (cell["cell_type"] == "code" and "exercises" in cell["metadata"].get("tags", [])
                    and not src.lstrip().startswith("check_")):
                with contextlib.redirect_stdout(io.StringIO()):
                    exec(compile(src, str(path), "exec"), ns)
        found.update({k: v for k, v in ns.items() if not k.startswith("_")})
    return found


@pytest.fixture(scope="module")
def nb() -> dict:
    """What the exercise cells of notebooks 01-05 define (run once for this module)."""
    return _notebook_solutions()


# =============================================================== wrong solutions
# (those built on a right solution are made by the fixture `wrong` below)
def neighbours_no_edges(cell, shape, connectivity=1):
    r, c = cell
    return [(r - 1, c), (r, c - 1), (r, c + 1), (r + 1, c)]


def iteration_counts_same(world):
    n = flood_fill(world).iterations
    return n, n


def backtrack_wraps(values, end, iterations):
    """Ignores the matrix edge: values[r - 1, c] at r = 0 reads the last row."""
    path = [tuple(end)]
    for v in list(range(iterations - 1, 0, -1)) + [-2]:
        r, c = path[-1]
        for nr, nc in ((r - 1, c), (r, c - 1), (r, c + 1), (r + 1, c)):
            try:
                if values[nr, nc] == v:
                    path.append((nr, nc))
                    break
            except IndexError:
                pass
    return path[::-1]


def backtrack_crashes(values, end, iterations):
    path = [end]
    r, c = end
    if values[r + 1, c] == iterations - 1:   # IndexError on the last row
        path.append((r + 1, c))
    return path


def footprint_of_last(world):
    robot = [tuple(int(v) for v in c) for c in np.argwhere(world == -2)]
    ref = robot[-1]
    return ref, [(r - ref[0], c - ref[1]) for r, c in robot]


def footprint_of_absolute(world):
    robot = [tuple(int(v) for v in c) for c in np.argwhere(world == -2)]
    return robot[0], robot


def is_markable_no_edge(world, footprint, cell):
    """Ignores the matrix edge: negative indices wrap, too large ones are skipped."""
    for dr, dc in footprint:
        try:
            if world[cell[0] + dr, cell[1] + dc] == -1:
                return False
        except IndexError:
            pass
    return True


def is_markable_reference_only(world, footprint, cell):
    return bool(world[cell] != -1)


def is_markable_crashes(world, footprint, cell):
    for dr, dc in footprint:
        if world[cell[0] + dr, cell[1] + dc] == -1:
            return False
    return True


def arrival_solution_no_wrap(theta2_deg):
    return 1 if 0 <= theta2_deg <= 180 else 2


def arrival_solution_sign(theta2_deg):
    return 1 if theta2_deg >= 0 else 2


def derive_T2_wrong_order():
    return S.rot_z(S.theta1) * S.rot_z(S.theta2) * S.trans(S.a, 0, S.b)


def derive_T2_no_b():
    return S.rot_z(S.theta1) * S.trans(S.a, 0, 0) * S.rot_z(S.theta2)


def derive_T2_own_symbols():
    t1, t2, a, b = sp.symbols("theta1 theta2 a b")      # no assumptions: still accepted
    return S.rot_z(t1) * S.trans(a, 0, b) * S.rot_z(t2)


def cell_to_point_transpose(grid, f, c, h):
    """The paper's eq. 22 as printed: T0 transposed instead of inverted."""
    p_e = np.array([f * grid.relation, c * grid.relation, h * grid.dz, 1.0])
    return (grid.T0.T @ p_e)[:3]


def cell_to_point_no_dz(grid, f, c, h):
    p_e = np.array([f * grid.relation, c * grid.relation, h * grid.relation, 1.0])
    return (np.linalg.inv(grid.T0) @ p_e)[:3]


def point_to_cell_floor(grid, x, y, z):
    p_e = grid.T0 @ np.array([x, y, z, 1.0])
    return tuple(int(v) for v in np.floor(p_e[:3] / [grid.relation, grid.relation, grid.dz]))


def point_to_cell_inverse(grid, x, y, z):
    p_e = np.linalg.inv(grid.T0) @ np.array([x, y, z, 1.0])
    return tuple(int(v) for v in np.rint(p_e[:3] / [grid.relation, grid.relation, grid.dz]))


def in_band_zero_only(theta2, band_deg=10.0):
    return abs(theta2) <= math.radians(band_deg)


def in_band_no_abs(theta2, band_deg=10.0):
    band = math.radians(band_deg)
    return -band <= theta2 <= band or theta2 >= math.pi - band


def fewest_switches_greedy(dist, cross, start, goal):
    """Walks back from the goal and stays in its matrix as long as it can."""
    F, C, H = dist.shape[1:]
    L = int(max(dist[0][goal], dist[1][goal]))
    k = 0 if dist[0][goal] == L else 1
    cur, v = tuple(goal), L
    path = [cur + (k + 1,)]
    s = tuple(start[:3])                                 # start = (f, c, h, T)
    while not (v == 0 and k == start[3] - 1 and cur == s):
        moved = False
        for mv in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)):
            p = (cur[0] - mv[0], cur[1] - mv[1], cur[2] - mv[2])
            if 0 <= p[0] < F and 0 <= p[1] < C and 0 <= p[2] < H and dist[(k,) + p] == v - 1:
                cur, v, moved = p, v - 1, True
                break
        if not moved:
            k = 1 - k
        path.append(cur + (k + 1,))
        if len(path) > 4 * (L + 5):
            break
    return path[::-1]


def stub(*args):
    raise NotImplementedError()


# =============================================================== wrong solutions built on the right ones
def _wrong_from_notebooks(nb: dict) -> dict:
    """The wrong solutions that call (or reuse the code of) the notebooks' right ones."""
    neighbours, iteration_counts, backtrack = nb["neighbours"], nb["iteration_counts"], nb["backtrack"]
    footprint_of, is_markable, footprint_fill = nb["footprint_of"], nb["is_markable"], nb["footprint_fill"]
    ik_branch, fewest_switches_path = nb["ik_branch"], nb["fewest_switches_path"]

    def neighbours_four_always(cell, shape, connectivity=1):
        return neighbours(cell, shape, 1)

    def iteration_counts_swapped(world):
        n4, n8 = iteration_counts(world)
        return n8, n4

    def backtrack_off_by_one(values, end, iterations):
        return backtrack(values, end, iterations)[1:]       # forgets the start

    def backtrack_not_reversed(values, end, iterations):
        return backtrack(values, end, iterations)[::-1]

    def fill_stops_early(world):
        """Stops at the first -3 found instead of finishing the iteration."""
        values = world.copy()
        variable = 0
        while True:
            wanted = -2 if variable == 0 else variable
            located = [tuple(c) for c in np.argwhere(values == wanted)]
            if not located:
                return values
            for cell in located:
                for n in neighbours(cell, values.shape):
                    if values[n] == -3:
                        return values
                    if values[n] == 0:
                        values[n] = variable + 1
            variable += 1

    def fill_diagonal(world):
        values = world.copy()
        variable = 0
        reached = False
        while not reached:
            wanted = -2 if variable == 0 else variable
            located = [tuple(c) for c in np.argwhere(values == wanted)]
            if not located:
                break
            for cell in located:
                for n in neighbours(cell, values.shape, 2):
                    if values[n] == 0:
                        values[n] = variable + 1
                    elif values[n] == -3:
                        reached = True
            variable += 1
        return values

    def footprint_fill_point(world):
        """Treats the robot as a point: forgets the footprint."""
        ref, _ = footprint_of(world)
        w = np.where(world == -2, 0, world)
        w[ref] = -2
        return footprint_fill(w)

    def footprint_fill_no_contact(world):
        """Reaches the destination only when the reference itself is on a -3 cell.

        The notebook's own footprint_fill, run with a footprint_of that gives the
        reference alone (so its contact test looks at the reference only) and an
        is_markable that still tests the whole robot."""
        ref, footprint = footprint_of(world)
        names = dict(footprint_fill.__globals__,
                     footprint_of=lambda w: (ref, [(0, 0)]),
                     is_markable=lambda w, _reference_only, cell: is_markable(w, footprint, cell))
        return types.FunctionType(footprint_fill.__code__, names)(world)

    def ik_branch_wrong_sign(robot, x, y, z, solution):
        return ik_branch(robot, x, y, z, 2 if solution == 1 else 1)

    def ik_branch_no_limits(robot, x, y, z, solution):
        t1, t2, d, r = ik_branch(robot, x, y, z, solution)
        return t1, t2, d, (IKReason.OUT_OF_REACH if r == IKReason.OUT_OF_REACH else IKReason.OK)

    def ik_branch_d_sign(robot, x, y, z, solution):
        t1, t2, d, r = ik_branch(robot, x, y, z, solution)
        return t1, t2, -d, r

    def fewest_switches_no_switch(dist, cross, start, goal):
        path = fewest_switches_path(dist, cross, start, goal)
        return [(f, c, h, start[3]) for f, c, h, _ in path]      # start = (f, c, h, T)

    return {fn.__name__: fn for fn in (
        neighbours_four_always, iteration_counts_swapped, backtrack_off_by_one, backtrack_not_reversed,
        fill_stops_early, fill_diagonal, footprint_fill_point, footprint_fill_no_contact,
        ik_branch_wrong_sign, ik_branch_no_limits, ik_branch_d_sign, fewest_switches_no_switch)}


_INDEPENDENT = (neighbours_no_edges, iteration_counts_same, backtrack_wraps, footprint_of_last,
                footprint_of_absolute, is_markable_no_edge, is_markable_reference_only,
                arrival_solution_no_wrap, arrival_solution_sign, derive_T2_wrong_order, derive_T2_no_b,
                cell_to_point_transpose, cell_to_point_no_dz, point_to_cell_floor, point_to_cell_inverse,
                in_band_zero_only, in_band_no_abs, fewest_switches_greedy)


@pytest.fixture(scope="module")
def wrong(nb) -> dict:
    """Every wrong solution of the table, by name."""
    return {**{fn.__name__: fn for fn in _INDEPENDENT}, **_wrong_from_notebooks(nb)}


# =============================================================== the table
#: checker (a public name of scara_lib.exercises): (the notebook function it checks, wrong solutions)
CHECKERS = {
    "check_neighbours": ("neighbours", ["neighbours_no_edges", "neighbours_four_always"]),
    "check_iteration_counts": ("iteration_counts", ["iteration_counts_swapped", "iteration_counts_same"]),
    "check_backtrack": ("backtrack", ["backtrack_off_by_one", "backtrack_not_reversed", "backtrack_wraps"]),
    "check_fill": ("fill", ["fill_stops_early", "fill_diagonal"]),
    "check_footprint": ("footprint_of", ["footprint_of_last", "footprint_of_absolute"]),
    "check_markable": ("is_markable", ["is_markable_no_edge", "is_markable_reference_only"]),
    "check_footprint_fill": ("footprint_fill", ["footprint_fill_point", "footprint_fill_no_contact"]),
    "check_arrival_solution": ("arrival_solution", ["arrival_solution_no_wrap", "arrival_solution_sign"]),
    "check_T2": ("derive_T2", ["derive_T2_wrong_order", "derive_T2_no_b"]),
    "check_ik_branch": ("ik_branch", ["ik_branch_wrong_sign", "ik_branch_no_limits", "ik_branch_d_sign"]),
    "check_cell_to_point": ("cell_to_point", ["cell_to_point_transpose", "cell_to_point_no_dz"]),
    "check_point_to_cell": ("point_to_cell", ["point_to_cell_floor", "point_to_cell_inverse"]),
    # the wrong solutions of notebook 04's collision test are in tests/test_course_04.py
    "check_cell_collision": ("cell_is_free", []),
    "check_crossover_band": ("in_crossover_band", ["in_band_zero_only", "in_band_no_abs"]),
    "check_fewest_switches": ("fewest_switches_path", ["fewest_switches_greedy", "fewest_switches_no_switch"]),
}


def test_the_table_names_every_checker_and_wrong_solution(nb, wrong):
    from scara_lib.exercises import nb06_real_arm         # notebook 06's: tests/test_exercises_06.py
    from scara_lib.exercises import nb07_beyond           # notebook 07's: tests/test_course_07.py
    from scara_lib.exercises import nb07_rrt              # notebook 07's RRT step: tests/test_exercises_rrt.py
    checkers = {n for n in ex.__all__ if n.startswith("check_")} - set(nb06_real_arm.__all__)
    checkers -= set(nb07_beyond.__all__) | set(nb07_rrt.__all__)
    checkers -= {"check_dual_fill"}                        # exercise 05-3's: tests/test_course_05.py
    assert set(CHECKERS) | {"check_elbow_goal"} == checkers
    for name, (right, wrongs) in CHECKERS.items():
        assert callable(nb[right]) and all(w in wrong for w in wrongs), name
    assert sorted(wrong) == sorted(w for _, ws in CHECKERS.values() for w in ws)


@pytest.mark.parametrize("name", sorted(CHECKERS))
def test_right_solution_passes(name, nb, capsys):
    checker, right = getattr(ex, name), nb[CHECKERS[name][0]]
    report = checker(right)
    out = capsys.readouterr().out
    assert report.ok, out
    assert report.name == name and report.n_passed == report.n_cases >= 5
    assert out.strip() == f"{name}: all {report.n_cases} cases passed. Well done!"
    assert report.first_failure is None


@pytest.mark.parametrize("name,wrong_name", [(n, w) for n in sorted(CHECKERS) for w in CHECKERS[n][1]])
def test_wrong_solution_fails_with_named_case(name, wrong_name, wrong, capsys):
    checker = getattr(ex, name)
    report = checker(wrong[wrong_name], draw=False)
    out = capsys.readouterr().out
    assert not report.ok and report.status == "failed"
    assert report.n_passed < report.n_cases
    assert out.startswith(f"{name}: {report.n_passed} of {report.n_cases} cases passed.")
    assert "First failing case: case " in out and "expected" in out and "problem:" in out
    assert report.first_failure in out
    assert "0x" not in out       # no addresses


@pytest.mark.parametrize("name", sorted(CHECKERS))
def test_stub_is_not_implemented(name, capsys):
    checker = getattr(ex, name)
    report = checker(stub)
    out = capsys.readouterr().out
    assert report.status == "not implemented" and not report.ok and report.n_passed == 0
    assert "is not implemented yet" in out and "raise NotImplementedError()" in out


def test_reports_are_deterministic(wrong, capsys):
    for name in ("check_backtrack", "check_fewest_switches", "check_ik_branch"):
        checker, first_wrong = getattr(ex, name), wrong[CHECKERS[name][1][0]]
        a, b = checker(first_wrong, draw=False), checker(first_wrong, draw=False)
        assert a.text == b.text
    capsys.readouterr()


def test_exception_in_student_code_is_reported_with_its_line(capsys):
    report = ex.check_backtrack(backtrack_crashes, draw=False)
    out = capsys.readouterr().out
    assert report.status == "failed"
    assert "your code raised IndexError" in out
    assert 'in file "test_exercises.py", line' in out and "in backtrack_crashes" in out
    assert "if values[r + 1, c] == iterations - 1:" in out


def test_exception_inside_a_per_cell_loop_is_reported(capsys):
    report = ex.check_markable(is_markable_crashes, draw=False)
    out = capsys.readouterr().out
    assert report.status == "failed" and "your code raised IndexError" in out
    assert "if world[cell[0] + dr, cell[1] + dc] == -1:" in out


def test_own_sympy_symbols_are_accepted(capsys):
    assert ex.check_T2(derive_T2_own_symbols).ok


def test_specific_messages(wrong, capsys):
    ex.check_backtrack(wrong["backtrack_off_by_one"], draw=False)
    assert "not at the start cell" in capsys.readouterr().out
    ex.check_backtrack(backtrack_wraps, draw=False)
    assert "outside the matrix" in capsys.readouterr().out
    ex.check_markable(is_markable_no_edge, draw=False)
    out = capsys.readouterr().out
    assert "your function says True, expected False" in out
    ex.check_ik_branch(wrong["ik_branch_wrong_sign"], draw=False)
    assert "theta2 = " in capsys.readouterr().out
    ex.check_fewest_switches(fewest_switches_greedy, draw=False)
    assert "the fewest possible is" in capsys.readouterr().out
    ex.check_iteration_counts(wrong["iteration_counts_swapped"], draw=False)
    assert "swapped" in capsys.readouterr().out
    ex.check_cell_to_point(cell_to_point_transpose, draw=False)
    assert "off by" in capsys.readouterr().out


def test_wrong_answer_type_is_reported(capsys):
    report = ex.check_neighbours(lambda cell, shape, connectivity=1: "north")
    out = capsys.readouterr().out
    assert report.status == "failed" and "should be a list of cells" in out
    report = ex.check_markable(lambda w, fp, cell: 1)
    assert "should return True or False" in capsys.readouterr().out


def test_elbows_are_accepted_as_well_as_ints(nb, capsys):
    arrival, path = nb["arrival_solution"], nb["fewest_switches_path"]
    assert ex.check_arrival_solution(lambda theta2_deg: Elbow(arrival(theta2_deg))).ok
    assert ex.check_fewest_switches(lambda dist, cross, start, goal: [
        (f, c, h, Elbow(t)) for f, c, h, t in path(dist, cross, start, goal)]).ok
    capsys.readouterr()


def test_check_elbow_goal(nb, capsys):
    report = ex.check_elbow_goal(nb["goal"])                  # the notebook's answer
    out = capsys.readouterr().out
    assert report.ok and "1 elbow switch" in out
    report = ex.check_elbow_goal((0.30, 0.32, 0.20))          # the scene's own goal: no switch
    out = capsys.readouterr().out
    assert not report.ok and "does not need an elbow change" in out
    report = ex.check_elbow_goal((-0.4, 0.2, 0.2))            # beyond the θ1 limit for both
    out = capsys.readouterr().out
    assert not report.ok and "not reached" in out
    report = ex.check_elbow_goal((5.0, 0.0, 0.2))             # outside the grid
    assert not report.ok and "refused" in capsys.readouterr().out
    report = ex.check_elbow_goal("here")
    assert not report.ok and "three numbers" in capsys.readouterr().out
    report = ex.check_elbow_goal(None)
    assert report.status == "not implemented" and "not set yet" in capsys.readouterr().out


def test_examples_are_small_and_valid(nb):
    w = ex.example_world()
    assert w.shape == (6, 7) and (w == -2).sum() == 1 and (w == -3).sum() == 1
    dist, cross, start, goal = ex.example_switch_problem()
    assert dist.shape == (2, 1, 9, 1) and start == (0, 0, 0, 1) and goal == (0, 8, 0)   # start (f, c, h, T)
    assert start[3] is Elbow.ONE
    path = nb["fewest_switches_path"](dist, cross, start, goal)
    assert sum(a[3] != b[3] for a, b in zip(path, path[1:])) == 1


def test_report_object_shows_nothing_extra_in_ipython(nb, capsys):
    """The report was printed by the check; displaying it again adds no output."""
    from IPython.core.interactiveshell import InteractiveShell
    from IPython.display import display
    from IPython.utils.capture import capture_output
    report = ex.check_neighbours(nb["neighbours"])
    capsys.readouterr()
    InteractiveShell.instance()
    with capture_output() as cap:
        display(report)
    assert cap.outputs == [] and cap.stdout == ""
    with capture_output() as cap:
        display(object())                        # the same call does show an ordinary object
    assert len(cap.outputs) == 1
    assert str(report) == report.text


# =============================================================== hostile student functions
def test_a_student_function_that_attacks_the_robot_changes_nothing(cobra, fig08_scene, capsys):
    def ik_branch(robot, x, y, z, solution):
        robot.links.clear()                       # the attack
        return 0.0, 0.0, 0.0, 0

    report = ex.check_ik_branch(ik_branch, draw=False)
    assert not report.ok and "FrozenMap" in report.text
    p = DATA_DIR / "robots" / "cobra600.json"
    assert load_robot("cobra600") == robot_from_dict(json.loads(p.read_text()), where=str(p))
    # plan still runs normally, and the base-overlap check still fires
    assert plan(cobra, fig08_scene).reached
    on_base = dataclasses.replace(fig08_scene, obstacles=[Box((-0.02, -0.02, 0.0), (0.02, 0.02, 0.1))])
    with pytest.raises(ValueError, match="overlaps the robot's fixed base"):
        plan(cobra, on_base)


def test_a_student_function_that_changes_its_arguments_changes_no_other_case(capsys, tmp_path):
    # the student's code runs in a child process: what it saw is written to a file
    seen = tmp_path / "seen"

    def neighbours(cell, shape, connectivity):
        with open(seen, "a") as f:
            f.write(f"{len(cell)},{len(shape)}\n")
        if isinstance(shape, list):
            shape.clear()
        if isinstance(cell, list):
            cell.clear()
        return []

    ex.check_neighbours(neighbours, draw=False)
    rows = seen.read_text().split()
    assert len(rows) >= 5 and set(rows) == {"2,2"}


def _loop(*a):
    while True:
        pass


def _sleeper(*a):
    time.sleep(60)


def _generator(*a):
    return (i for i in iter(int, 1))          # endless


def _exits(*a):
    sys.exit(3)


class _Hostile:
    def __repr__(self):
        raise RuntimeError("no repr for you")

    def __eq__(self, other):
        raise RuntimeError("no comparison either")

    __hash__ = None

    def __len__(self):
        raise RuntimeError("no len")

    def __iter__(self):
        raise RuntimeError("no iteration")


def _hostile(*a):
    return _Hostile()


def _huge(*a):
    return list(range(2_000_000))


def _raises_with_bad_str(*a):
    class E(Exception):
        def __str__(self):
            raise RuntimeError("bad str")
    raise E()


#: a hostile student function, and what the report must say about it
HOSTILE_STUDENTS = {"loop": (_loop, "took longer than"), "sleep": (_sleeper, "took longer than"),
                    "generator": (_generator, "generator"), "exit": (_exits, "SystemExit"),
                    "hostile": (_hostile, ""), "huge": (_huge, ""),
                    "bad str": (_raises_with_bad_str, "cannot be shown")}


@pytest.mark.parametrize("check", [ex.check_neighbours, ex.check_backtrack, ex.check_crossover_band],
                         ids=lambda c: c.__name__)
@pytest.mark.parametrize("student, expected", HOSTILE_STUDENTS.values(), ids=HOSTILE_STUDENTS.keys())
def test_a_self_check_reports_every_hostile_student_function(check, student, expected, capsys):
    t0 = time.monotonic()
    with ex.time_limit(per_call=0.2, total=0.5):
        report = check(student, draw=False)
    took = time.monotonic() - t0
    printed = capsys.readouterr().out
    assert report.status == "failed" and not report.ok
    assert took < 5.0, f"the check took {took:.1f} s"
    assert len(report.text) < 6000 and len(printed) < 6000, "the report floods the notebook"
    assert expected in report.text


@pytest.mark.parametrize("value", [_Hostile(), (i for i in iter(int, 1)), "abc", 5, {"x": 1},
                                   (0.3, float("nan"), 0.2), (0.3, 0.1)],
                         ids=["hostile object", "endless generator", "'abc'", "5", "a dict", "a NaN", "two numbers"])
def test_value_checks_report_hostile_values(value, capsys):
    report = ex.check_elbow_goal(value, draw=False)
    assert report.status == "failed" and "three numbers" in report.text and len(report.text) < 3000
    report = ex.check_lost_goal_scene(value, draw=False)
    assert report.status == "failed" and "should be a scara_lib Scene" in report.text


# =============================================================== time limits, and no function at all
def test_time_limits_are_configurable():
    old = ex.set_time_limit()
    try:
        assert ex.set_time_limit(per_call=2)["per_call"] == 2.0
        assert ex.set_time_limit(total=np.float64(30))["total"] == 30.0
        assert ex.set_time_limit(per_call=None) == {**old, "per_call": 2.0, "total": 30.0}    # None keeps a value
    finally:
        ex.set_time_limit(**old)
    assert ex.set_time_limit() == old
    with ex.time_limit(per_call=0.5):
        assert ex.set_time_limit()["per_call"] == 0.5
    assert ex.set_time_limit() == old                  # the context manager puts the old limits back


@pytest.mark.parametrize("bad", [0, -1, "10", True, float("nan"), [1], np.bool_(True)], ids=repr)
@pytest.mark.parametrize("which", ["per_call", "total"])
def test_time_limits_are_checked(which, bad):
    old = ex.set_time_limit()
    try:
        with pytest.raises(ValueError, match="positive number of seconds"):
            ex.set_time_limit(**{which: bad})
    finally:
        ex.set_time_limit(**old)
    assert ex.set_time_limit() == old


@pytest.mark.parametrize("seconds", [np.float32(2), np.int64(2)], ids=lambda v: type(v).__name__)
def test_a_numpy_scalar_is_a_number_of_seconds(seconds):
    old = ex.set_time_limit()
    try:
        assert ex.set_time_limit(per_call=seconds)["per_call"] == 2.0
    finally:
        ex.set_time_limit(**old)


def test_an_infinite_time_limit_is_refused_or_means_no_limit(capsys):
    def neighbours(cell, shape, connectivity=1):          # a right answer, written here
        steps = [s for s in itertools.product((-1, 0, 1), repeat=2) if 0 < sum(map(abs, s)) <= connectivity]
        cells = [(cell[0] + a, cell[1] + b) for a, b in steps]
        return [(r, c) for r, c in cells if 0 <= r < shape[0] and 0 <= c < shape[1]]

    assert ex.check_neighbours(neighbours, draw=False).ok
    old = ex.set_time_limit()
    try:
        ex.set_time_limit(per_call=float("inf"), total=float("inf"))
    except ValueError as exc:
        assert "positive number of seconds" in str(exc)
    else:
        report = ex.check_neighbours(neighbours, draw=False)
        assert report.ok, report.text
    finally:
        ex.set_time_limit(**old)


@pytest.mark.parametrize("thing", [5, None, "fill", [1, 2], np.zeros(3)], ids=["5", "None", "'fill'", "a list",
                                                                             "an array"])
@pytest.mark.parametrize("check", [ex.check_neighbours, ex.check_backtrack, ex.check_ik_branch],
                         ids=lambda c: c.__name__)
def test_a_check_given_no_function_says_so(check, thing, capsys):
    report = check(thing, draw=False)
    assert report.status == "failed" and "give the check your function itself" in report.text


# =============================================================== answers that are numbers, arguments
def _as(kind):
    """Wrap a right answer's numbers: ``kind(v)`` for each number the answer holds."""
    import fractions
    return {"sympy": sp.Float, "numpy": np.float64, "fraction": fractions.Fraction, "sympy int": sp.Integer,
            "str": str, "half": lambda v: v + 0.5, "bool": lambda v: bool(v), "nan": lambda v: math.nan}[kind]


@pytest.mark.parametrize("kind, ok", [("sympy int", True), ("numpy", True), ("str", False), ("half", False),
                                      ("bool", False), ("nan", False)])
def test_counts_and_solutions_are_whole_numbers(nb, kind, ok, capsys):
    """Counts were truncated by int(): (n4 + 0.5, n8 + 0.5) and ("3", "5") passed."""
    f = _as(kind)
    counts, arrival, fp_fill = nb["iteration_counts"], nb["arrival_solution"], nb["footprint_fill"]
    reports = [ex.check_iteration_counts(lambda w: tuple(f(v) for v in counts(w)), draw=False),
               ex.check_footprint_fill(lambda w: (fp_fill(w)[0], None if fp_fill(w)[1] is None else f(fp_fill(w)[1])),
                                       draw=False)]
    if kind not in ("half", "bool"):                   # 1.5 and True are no solution numbers either
        reports.append(ex.check_arrival_solution(lambda t: f(int(arrival(t))), draw=False))
    out = capsys.readouterr().out
    for rep in reports:
        assert rep.ok == ok, out
        if not ok:
            assert "should be a whole number" in rep.text or "should be the integer 1 or 2" in rep.text, rep.text


@pytest.mark.parametrize("kind, ok", [("sympy", True), ("numpy", True), ("fraction", True), ("str", False),
                                      ("nan", False)])
def test_coordinates_and_joints_are_real_numbers(nb, kind, ok, capsys):
    f = _as(kind)
    to_point, ik = nb["cell_to_point"], nb["ik_branch"]

    def ik_wrapped(robot, x, y, z, solution):
        t1, t2, d, reason = ik(robot, x, y, z, solution)
        if int(reason) == int(IKReason.OUT_OF_REACH):
            return t1, t2, d, reason                   # not compared there
        return f(t1), f(t2), f(d), reason

    reports = [ex.check_cell_to_point(lambda g, i, j, k: tuple(f(float(v)) for v in to_point(g, i, j, k)), draw=False),
               ex.check_ik_branch(ik_wrapped, draw=False)]
    out = capsys.readouterr().out
    for rep in reports:
        assert rep.ok == ok, out
        if not ok:
            assert "should be a finite real number" in rep.text


def test_an_ik_reason_is_a_reason(nb, capsys):
    ik = nb["ik_branch"]
    for wrap in (lambda r: bool(r), lambda r: str(int(r)), lambda r: int(r) + 0.5):
        rep = ex.check_ik_branch(lambda *a: (*ik(*a)[:3], wrap(ik(*a)[3])), draw=False)
        assert rep.status == "failed" and "reason should be an IKReason" in rep.text
    assert ex.check_ik_branch(lambda *a: (*ik(*a)[:3], np.int64(ik(*a)[3])), draw=False).ok


@pytest.mark.parametrize("band", [float("nan"), "10", True, None, -1.0, 91.0])
def test_crossover_band_refuses_a_band_that_is_not_one(nb, band):
    with pytest.raises(ValueError, match="band_deg must"):
        ex.check_crossover_band(nb["in_crossover_band"], band_deg=band)


def test_crossover_band_at_other_widths(nb, capsys):
    for band in (0, 5.0, np.float32(20.0), 45):
        assert ex.check_crossover_band(nb["in_crossover_band"], band_deg=band).ok


def test_a_goal_of_sympy_numbers_is_a_goal(nb, capsys):
    goal = tuple(sp.Float(v) for v in nb["goal"])
    assert ex.check_elbow_goal(goal).ok
    assert ex.check_elbow_goal([sp.Rational(int(round(v * 1000)), 1000) for v in nb["goal"]]).ok
    assert "three numbers" in ex.check_elbow_goal((nb["goal"][0], "0.3", nb["goal"][2])).text


def test_matrices_of_fractions_are_not_integers(nb, capsys):
    fill = nb["fill"]
    for wrap in (lambda m: np.asarray(m, float) + 0.25, lambda m: np.where(np.asarray(m) == 1, np.nan, m),
                 lambda m: np.asarray(m) + 0j):
        rep = ex.check_fill(lambda w: wrap(fill(w)), draw=False)
        assert rep.status == "failed" and "should hold integers" in rep.text
    assert ex.check_fill(lambda w: np.asarray(fill(w), float), draw=False).ok
