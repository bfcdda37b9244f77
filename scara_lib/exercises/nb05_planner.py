"""Self-checks of notebook 05 (the dual-grid planner, Steps 1-7).

:func:`check_crossover_band`, :func:`check_elbow_goal`, :func:`check_fewest_switches`,
and :func:`example_switch_problem`, the small problem exercise 05-3 starts from.
States and waypoints are ``(f, c, h, T)`` throughout, ``T`` the elbow
(:class:`~scara_lib.kinematics.Elbow`, equal to the plain integer 1 or 2).
"""
from __future__ import annotations

import math

import numpy as np

from ..data import load_robot, load_scene
from ..kinematics import Elbow, IKReason
from ..planner import backtrack, crossover_mask, dual_fill, plan
from ._report import (BadAnswer, Case, CheckReport, as_cells, block, fmt_cell, fmt_cells, fmt_matrix, inside,
                      report_not_set, run)

__all__ = ["check_crossover_band", "check_elbow_goal", "check_fewest_switches", "example_switch_problem"]


def check_crossover_band(student_fn, *, band_deg: float = 10.0, draw: bool = True) -> CheckReport:
    """Exercise 05-1: ``in_crossover_band(theta2, band_deg)`` returns True or False.

    True when θ2 (radians, in (-π, π]) lies within ``band_deg`` degrees of 0° or
    of ±180°: where the two elbow solutions nearly coincide.
    """
    rng = np.random.default_rng(501)
    degs = [0.0, 5.0, -5.0, 9.99, -9.99, 10.01, -10.01, 90.0, -90.0, 169.99, -169.99, 170.01, -170.01,
            175.0, -175.0, 180.0, 45.0, -135.0]
    degs += [float(v) for v in np.round(rng.uniform(-180, 180, 10), 3)]
    cases = []
    for d in degs:
        t = math.radians(d)
        exp = bool(crossover_mask(np.array(t), band_deg))

        def verify(ans, exp=exp):
            if not isinstance(ans, (bool, np.bool_)):
                raise BadAnswer(f"the answer should be True or False, got {ans!r}")
            return None if bool(ans) == exp else f"{bool(ans)}, expected {exp}"

        cases.append(Case(f"θ2 = {d:g}°", (t, band_deg),
                          [("input", f"theta2 = {t:+.6f} rad ({d:g}°), band_deg = {band_deg:g}")],
                          str(exp), verify))
    return run("check_crossover_band", student_fn, cases, draw=draw)


def check_elbow_goal(goal, *, robot: str = "cobra600", scene: str = "fig08_environment",
                     draw: bool = True) -> CheckReport:
    """Exercise 05-2: a goal point (x, y, z) whose planned path needs an elbow change.

    The goal is planned with :func:`scara_lib.plan` in the scene ``scene``; it passes
    when the goal is reached and the path (which has the fewest switches among the
    shortest ones) changes elbow at least once.
    """
    name = "check_elbow_goal"
    if goal is None:
        return report_not_set(name, "goal", "Set goal = (x, y, z) in metres between the markers, run that "
                                            "cell, then run the check again.")
    R, Sc = load_robot(robot), load_scene(scene)
    problem, detail = None, ""
    try:
        g = tuple(float(v) for v in goal)
        if len(g) != 3 or not all(math.isfinite(v) for v in g):
            raise ValueError
    except (TypeError, ValueError):
        problem = f"goal should be three numbers (x, y, z) in metres, got {goal!r}"
    else:
        try:
            res = plan(R, Sc, goal=g)
        except ValueError as exc:
            problem = f"the planner refused this goal: {exc}"
        else:
            q, valid, reason = R.ik(*g)
            detail = "; ".join(f"solution {int(e)}: {IKReason(int(reason[e.index])).label}" for e in Elbow)
            if not res.reached:
                problem = f"the goal is not reached: {res.reason}"
            elif res.switches == 0:
                problem = (f"{res.summary()}: this goal does not need an elbow change. The start uses "
                           f"solution {int(res.workspace.start_elbow)}; try a point that only the other "
                           "solution can reach")
            else:
                text = (f"{name}: the case passed. Well done!\n"
                        f"  goal ({g[0]:+.3f}, {g[1]:+.3f}, {g[2]:+.3f}) m: {res.summary()}\n"
                        f"  IK at the goal: {detail}")
                print(text)
                return CheckReport(name, 1, 1, None, "passed", text)
    lines = [f"{name}: 0 of 1 cases passed.",
             f"First failing case: case 1 of 1, your goal in scene {scene!r}",
             block("goal", repr(goal)),
             block("expected", "a reachable goal whose path has at least 1 elbow switch"),
             block("problem", problem)]
    if detail:
        lines.append(block("IK at the goal", detail))
    failure = "\n".join(lines[1:])
    text = "\n".join(lines)
    print(text)
    return CheckReport(name, 0, 1, failure, "failed", text)


def _switch_problems(seed: int, n: int):
    """Small dual-fill problems: (label, dist, cross, start, goal) with the goal reached.

    ``start = (f, c, h, T)`` (``T`` an :class:`Elbow`), ``goal = (f, c, h)``.
    """
    rng = np.random.default_rng(seed)
    out = []
    # fixed: a corridor where matrix 1 is blocked in the middle, crossings at both ends
    free = np.ones((2, 1, 9, 1), dtype=bool)
    free[0, 0, 4, 0] = False
    cross = np.zeros((1, 9), dtype=bool)
    cross[0, [1, 2, 6, 7]] = True
    dist, at, _ = dual_fill(free, cross, Elbow.ONE, (0, 0, 0), (0, 8, 0))
    out.append(("a corridor blocked in matrix 1", dist, cross, (0, 0, 0, Elbow.ONE), (0, 8, 0)))
    while len(out) < n:
        F, C, H = int(rng.integers(3, 7)), int(rng.integers(4, 9)), int(rng.integers(1, 3))
        free = rng.random((2, F, C, H)) > rng.uniform(0.1, 0.35)
        cross = np.zeros((F, C), dtype=bool)
        cols = rng.choice(C, size=int(rng.integers(1, max(2, C // 2))), replace=False)
        cross[:, cols] = rng.random((F, len(cols))) < 0.8
        elbow = Elbow.from_index(int(rng.integers(2)))
        fs = np.argwhere(free[elbow.index])
        if len(fs) < 2:
            continue
        s = tuple(int(v) for v in fs[rng.integers(len(fs))])
        g = tuple(int(v) for v in (rng.integers(F), rng.integers(C), rng.integers(H)))
        if g == s or not free[:, g[0], g[1], g[2]].any():
            continue
        dist, at, _ = dual_fill(free, cross, elbow, s, g)
        if at is None:
            continue
        out.append((f"random problem {len(out)} (seed {seed})", dist, cross, (*s, elbow), g))
    return out


def example_switch_problem():
    """A small problem for exercise 05-3: ``(dist, cross, start, goal)``.

    A 1 x 9 x 1 corridor: matrix 1 is blocked at column 4, crossings at columns
    1, 2, 6, 7.  The start is ``(f, c, h, T) = (0, 0, 0, Elbow.ONE)``, the goal (0, 8, 0).

    Examples
    --------
    >>> dist, cross, start, goal = example_switch_problem()
    >>> dist.shape, start == (0, 0, 0, 1), goal
    ((2, 1, 9, 1), True, (0, 8, 0))
    """
    _, dist, cross, start, goal = _switch_problems(0, 1)[0]
    return dist, cross, start, goal


def _switch_path_problem(dist, cross, start, goal, path, best) -> str | None:
    """Why ``path`` (waypoints (f, c, h, T)) is not a shortest path with ``best`` switches."""
    K, F, C, H = dist.shape
    if not path:
        return "your path is empty"
    for p in path:
        if p[3] not in (1, 2) or not inside(p[:3], (F, C, H)):
            return f"waypoint {fmt_cell(p)} is not a cell (f, c, h) of the grid with T = 1 or 2"
    s = tuple(int(v) for v in start)
    if tuple(path[0]) != s:
        return f"the path starts at {fmt_cell(path[0])}, not at the start {fmt_cell(s)}"
    if tuple(path[-1][:3]) != tuple(goal):
        return f"the path ends at {fmt_cell(path[-1])}, not at the goal cell {fmt_cell(goal)}"
    L = int(max(dist[0][goal], dist[1][goal]))
    moves = switches = 0
    for i in range(1, len(path)):
        a, b = path[i - 1], path[i]
        va, vb = int(dist[(Elbow(a[3]).index,) + a[:3]]), int(dist[(Elbow(b[3]).index,) + b[:3]])
        if a[:3] == b[:3] and a[3] != b[3]:
            if not (cross[a[0], a[1]] and va == vb >= 0):
                return (f"step {i}: the elbow change at {fmt_cell(a[:3])} is not allowed (the column is "
                        "not in the crossover band, or the two matrices hold different values there)")
            switches += 1
            continue
        d = np.abs(np.subtract(a[:3], b[:3]))
        if a[3] != b[3] or d.sum() != 1:
            return f"step {i} from {fmt_cell(a)} to {fmt_cell(b)} is neither a unit move nor an elbow change"
        if va < 0 or vb != va + 1:
            return (f"step {i} from {fmt_cell(a)} (value {va}) to {fmt_cell(b)} (value {vb}): the values "
                    "must go up by one at every move")
        moves += 1
    if moves != L:
        return f"the path makes {moves} moves; the shortest makes {L}"
    if switches != best:
        return f"the path has {switches} elbow switches; the fewest possible is {best}"
    return None


def check_fewest_switches(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 05-3: ``fewest_switches_path(dist, cross, start, goal)``, Step 7 with fewest switches.

    ``dist`` (2, F, C, H): the steps of the dual fill in matrix 1 (``dist[0]``) and
    matrix 2 (``dist[1]``), -1 where not reached; ``cross`` (F, C): the columns in the
    crossover band; ``start = (f, c, h, T)`` with ``T`` the start's elbow (an
    :class:`~scara_lib.kinematics.Elbow`, i.e. 1 or 2); ``goal = (f, c, h)``.  Return the
    waypoints ``(f, c, h, T)`` from the start to the goal (``T`` as 1 / 2 or an
    ``Elbow``): unit moves in one matrix with values going up by one, elbow changes
    (same cell, other T) only in the band where both matrices hold the same value.
    Among the shortest paths, the one with the fewest elbow changes.
    """
    cases = []
    for label, dist, cross, start, goal in _switch_problems(503, 14):
        ref = [tuple(int(v) for v in p) for p in backtrack(dist, cross, start[3], start[:3], goal)]
        best = sum(1 for a, b in zip(ref, ref[1:]) if a[3] != b[3])

        def verify(ans, dist=dist, cross=cross, start=start, goal=goal, best=best):
            return _switch_path_problem(dist, cross, start, goal, as_cells(ans, 4), best)

        cases.append(Case(label, (dist, cross, start, goal),
                          [("dist[0] (matrix 1)", fmt_matrix(dist[0])),
                           ("dist[1] (matrix 2)", fmt_matrix(dist[1])),
                           ("cross (1 = in the band)", fmt_matrix(cross.astype(int))),
                           ("start (f, c, h, T), goal (f, c, h)", f"{fmt_cell(start)}, {fmt_cell(goal)}")],
                          f"{len(ref) - best - 1} moves and {best} elbow switch{'es' if best != 1 else ''}, "
                          f"for example\n{fmt_cells(ref, 40)}", verify,
                          show=lambda a: fmt_cells(as_cells(a, 4), 40)))
    return run("check_fewest_switches", student_fn, cases, draw=draw)
