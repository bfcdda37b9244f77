"""plan_joint_space: the literal reference, an independent BFS, path properties, safety, errors."""
import dataclasses
import functools
import math
from collections import deque

import numpy as np
import pytest

from scara_lib import Box, Scene, load_robot, load_scene, verify_motion
from scara_lib.collision import collision_masks, column_ik, configuration_clearance
from scara_lib.cspace import (JointGrid, JointPlanResult, default_goal_tolerance, goal_nodes, joint_backtrack,
                              joint_fill, node_clearance, paper_free_nodes, plan_joint_space, safe_edges)
from scara_lib.grid import discretize
from scara_lib.kinematics import IKReason
from scara_lib.planner import MOVES
from scara_lib.reference_cspace import literal_axes, literal_node_is_free, literal_plan_joint_space
from scara_lib.reference_planner import DIRECTIONS

from test_planner import random_scene

TOL = 5e-4
COARSE = (math.radians(15), math.radians(15), 0.1)


# ---------------------------------------------------------------- an independent BFS, written here
def bfs_to_goal(free, edges, start, goal_mask, start_q=None):
    """Fewest moves from ``start`` to any goal node over free nodes (and allowed moves)."""
    shape = free.shape
    dist = {start: 0}
    queue = deque([start])
    while queue:
        u = queue.popleft()
        if goal_mask[u]:
            return dist[u]
        for i, mv in enumerate(MOVES):
            v = tuple(int(a + b) for a, b in zip(u, mv))
            if not all(0 <= v[k] < shape[k] for k in range(3)) or v in dist or not free[v]:
                continue
            if edges is not None and not edges[(i,) + u]:
                continue
            dist[v] = dist[u] + 1
            queue.append(v)
    return None


def check_path(robot, res: JointPlanResult):
    """Right ends, unit steps in index space, inside the limits, free nodes, allowed moves."""
    assert res.reached
    n = res.nodes
    assert tuple(n[0]) == res.start_node
    np.testing.assert_array_equal(res.joints[0], res.workspace.start_q)
    assert res.goal_mask[tuple(n[-1])] and res.dist[tuple(n[-1])] == res.iterations
    assert len(n) == res.iterations + 1
    steps = np.abs(np.diff(n, axis=0))
    assert np.all(steps.sum(axis=1) == 1), "one joint index per move"
    assert np.all(n >= 0) and np.all(n < np.array(res.shape))
    assert robot.joints_within_limits(*res.joints.T).all()
    axes = res.joint_grid.axes
    for k in range(3):
        np.testing.assert_array_equal(res.joints[1:, k], axes[k][n[1:, k]])
    assert all(res.free[tuple(v)] for v in n[1:])
    np.testing.assert_allclose(res.points, robot.fk(*res.joints.T))
    err = np.linalg.norm(res.points[-1] - np.asarray(res.workspace.goal)) if len(n) > 1 else 0.0
    assert err <= res.goal_tolerance + 1e-12
    t2_sign = np.where(res.joints[:, 1] < 0, 2, 1)
    assert res.switches == int(np.count_nonzero(np.diff(t2_sign)))
    np.testing.assert_allclose(res.joint_travel, np.abs(np.diff(res.joints, axis=0)).sum(axis=0))


# ---------------------------------------------------------------- the grid
@pytest.mark.parametrize("res", [(0.1, 0.2, 0.05), (math.radians(7), math.radians(3), 0.013), (5.0, 10.0, 1.0)])
def test_the_grid_spans_the_limits_with_steps_not_above_the_request(robot, res):
    g = JointGrid.for_robot(robot, res)
    lims = (robot.theta1_limits, robot.theta2_limits, robot.d_limits)
    for ax, (lo, hi), want, step, n in zip(g.axes, lims, res, g.steps, g.shape):
        assert ax[0] == lo and ax[-1] == hi and len(ax) == n >= 2
        assert step <= want + 1e-15
        np.testing.assert_allclose(np.diff(ax), step, rtol=1e-9)
        assert n - 1 == math.ceil((hi - lo) / want - 1e-9)       # the fewest intervals not wider than asked
    for a, b in zip(g.axes, literal_axes(robot, res)):
        np.testing.assert_array_equal(a, b)


def test_snapping_picks_the_nearest_node(cobra):
    g = JointGrid.for_robot(cobra, (0.1, 0.1, 0.02))
    rng = np.random.default_rng(3)
    for _ in range(50):
        q = [rng.uniform(*lim) for lim in (cobra.theta1_limits, cobra.theta2_limits, cobra.d_limits)]
        node = g.node(q)
        for k, ax in enumerate(g.axes):
            assert abs(ax[node[k]] - q[k]) == pytest.approx(np.min(np.abs(ax - q[k])), abs=1e-15)


# ---------------------------------------------------------------- the collision model, node by node
def test_the_node_rule_is_plans_cell_model_at_cell_centres(cobra, fig08_scene):
    """At the IK of a cell's centre the literal node rule says what plan's masks say."""
    ws = discretize(cobra, fig08_scene)
    free = collision_masks(cobra, ws.grid, ws.obstacles)
    ik = column_ik(cobra, ws.grid)
    rng = np.random.default_rng(0)
    ok = np.argwhere((ik.reason == IKReason.OK)[..., None] & ik.d_ok[None, None, None, :])
    picks = ok[rng.choice(len(ok), 150, replace=False)]
    picks = np.concatenate([picks, np.argwhere(~free & (ik.reason == IKReason.OK)[..., None]
                                               & ik.d_ok)[::997][:60]])
    seen = set()
    for k, f, c, h in picks:
        q = (ik.theta1[k, f, c], ik.theta2[k, f, c], ik.d[h])
        verdict = literal_node_is_free(cobra, ws.grid, ws.obstacles, q)
        seen.add(verdict)
        assert verdict == free[k, f, c, h], (k, f, c, h)
    assert seen == {True, False}


CASES = [("cobra600", 3, 0.05), ("paper_scara", 7, 0.05), ("cobra600", 12, 0.04), ("paper_scara", 21, 0.06)]


@pytest.mark.parametrize("robot_name, seed, cell", CASES)
def test_fast_free_nodes_equal_the_literal_rule(robot_name, seed, cell):
    robot, scene = random_scene(robot_name, seed, cell)
    ws = discretize(robot, scene)
    jg = JointGrid.for_robot(robot, (math.radians(9), math.radians(9), 0.07))
    free = paper_free_nodes(robot, jg, ws.grid, ws.obstacles)
    rng = np.random.default_rng(seed)
    idx = np.stack([rng.integers(0, n, 300) for n in jg.shape], axis=-1)
    got = [literal_node_is_free(robot, ws.grid, ws.obstacles, jg.configuration(i)) for i in idx]
    np.testing.assert_array_equal(free[tuple(idx.T)], got)
    assert 0 < np.mean(got) < 1


def test_nodes_outside_the_matrix_collide(cobra):
    """A workspace grid cut close to the arm: the links leave the matrix at some nodes."""
    scene = Scene(robot="cobra600", obstacles=(), cell_size=0.05, start=(0.0, 0.5, 0.05), goal=(0.3, 0.3, 0.2),
                  c1=0.66, c2=0.66)
    ws = discretize(cobra, scene)
    jg = JointGrid.for_robot(cobra, (math.radians(10), math.radians(10), 0.1))
    free = paper_free_nodes(cobra, jg, ws.grid, ws.obstacles)
    got = np.array([[literal_node_is_free(cobra, ws.grid, ws.obstacles, jg.configuration((i, j, 1)))
                     for j in range(jg.shape[1])] for i in range(jg.shape[0])])
    np.testing.assert_array_equal(free[:, :, 1], got)
    assert free.all()                       # this grid still holds the arm; see the next case


def test_a_low_grid_top_makes_the_quill_leave_the_matrix(cobra):
    ws = discretize(cobra, Scene(robot="cobra600", obstacles=(), cell_size=0.05, start=(0.0, 0.5, 0.05),
                                 goal=(0.3, 0.3, 0.2)))
    top = int(np.flatnonzero(ws.grid.axes_0()[2] <= 0.56)[-1]) + 1    # links 1-2 inside, the quill's top not always
    grid = dataclasses.replace(ws.grid, shape=(ws.grid.shape[0], ws.grid.shape[1], top))
    obst = np.zeros(grid.shape, bool)
    # node (7, 7, k) is the stretched arm, θ1 = θ2 = 0: the quill right above a column's centres
    jg = JointGrid.for_robot(cobra, (math.radians(15), math.radians(22.5), 0.03))
    free = paper_free_nodes(cobra, jg, grid, obst)
    assert abs(jg.configuration((7, 7, 0))[0]) < 1e-12 and abs(jg.configuration((7, 7, 0))[1]) < 1e-12
    got = np.array([literal_node_is_free(cobra, grid, obst, jg.configuration((7, 7, k))) for k in range(jg.shape[2])])
    np.testing.assert_array_equal(free[7, 7], got)
    assert got.any() and not got.all()
    assert not got[0] and got[-1]                 # the quill's top leaves the matrix at small d


# ---------------------------------------------------------------- safe mode: nodes and moves against verify_motion
@pytest.mark.parametrize("robot_name, seed, cell", CASES[:2])
def test_node_clearance_is_configuration_clearance(robot_name, seed, cell):
    robot, scene = random_scene(robot_name, seed, cell)
    jg = JointGrid.for_robot(robot, (math.radians(10), math.radians(10), 0.05))
    cl = node_clearance(robot, jg, scene)
    q = np.stack(np.meshgrid(*jg.axes, indexing="ij"), axis=-1)
    ref = configuration_clearance(robot, scene, q[..., 0], q[..., 1], q[..., 2]).clearance
    np.testing.assert_allclose(cl, ref, rtol=0, atol=1e-12)
    assert (ref < 0).any() and (ref > 0).any()


@pytest.mark.parametrize("margin", [0.0, 0.01])
@pytest.mark.parametrize("robot_name, seed, cell", CASES[:2])
def test_safe_edges_are_verify_motion_of_each_move(robot_name, seed, cell, margin):
    robot, scene = random_scene(robot_name, seed, cell)
    jg = JointGrid.for_robot(robot, (math.radians(6), math.radians(6), 0.04))
    edges = safe_edges(robot, jg, scene, margin=margin)
    rng = np.random.default_rng(seed)
    # moves near the obstacles (where the check is hard) and random ones
    cl = node_clearance(robot, jg, scene)
    near = np.argwhere((cl > margin) & (cl < margin + 0.03))
    picks = np.concatenate([near[rng.choice(len(near), 120)], np.stack([rng.integers(0, n, 60) for n in jg.shape], -1)])
    verdicts = []
    for node in picks:
        i = int(rng.integers(0, 6))
        other = node + MOVES[i]
        if np.any(other < 0) or np.any(other >= jg.shape):
            continue
        c = verify_motion(robot, scene, [jg.configuration(node), jg.configuration(other)], tolerance=TOL).clearance
        if abs(c - margin) < 1e-9:
            continue                        # a tie at the threshold may go either way
        verdicts.append(c >= margin)
        assert edges[(i,) + tuple(node)] == (c >= margin), (node, i, c)
        j = int(np.flatnonzero((MOVES == -MOVES[i]).all(axis=1))[0])
        assert edges[(j,) + tuple(other)] == edges[(i,) + tuple(node)]      # the same motion back
    assert True in verdicts and False in verdicts


# ---------------------------------------------------------------- fast planner vs the literal reference
@functools.lru_cache(maxsize=None)
def _pair(robot_name, seed, cell, safe, margin):
    robot, scene = random_scene(robot_name, seed, cell)
    lit = literal_plan_joint_space(robot, scene, resolution=COARSE, safe=safe, margin=margin, tolerance=TOL)
    fast = plan_joint_space(robot, scene, resolution=COARSE, safe=safe, margin=margin, tolerance=TOL)
    return robot, scene, lit, fast


PAIRS = [("cobra600", 3, 0.05, False, 0.0), ("paper_scara", 5, 0.06, False, 0.0), ("cobra600", 12, 0.04, True, 0.0),
         ("paper_scara", 5, 0.06, True, 0.01)]


@pytest.mark.parametrize("case", PAIRS, ids=lambda c: f"{c[0]}-{c[1]}-{'safe' if c[3] else 'paper'}-m{c[4]:g}")
def test_fast_planner_equals_the_literal_bfs(case):
    robot, scene, lit, fast = _pair(*case)
    assert fast.reached == lit["reached"]
    assert fast.iterations == lit["iterations"]
    assert fast.n_expanded == lit["n_expanded"]
    assert fast.start_node == lit["start_node"]
    np.testing.assert_array_equal(fast.goal_mask, lit["goal_set"])
    np.testing.assert_array_equal(fast.dist, lit["dist"])         # the same levels, node by node
    for node, verdict in lit["tested"].items():
        if node != fast.start_node:
            assert fast.free[node] == verdict, node
    if fast.reached:
        assert len(lit["nodes"]) == len(fast.nodes)
        check_path(robot, fast)


@pytest.mark.slow
@pytest.mark.parametrize("robot_name, seed, cell", [("cobra600", 30 + s, 0.05) for s in range(3)]
                         + [("paper_scara", 40 + s, 0.05) for s in range(3)])
@pytest.mark.parametrize("safe, margin", [(False, 0.0), (True, 0.005)])
def test_fast_planner_equals_the_literal_bfs_more_cases(robot_name, seed, cell, safe, margin):
    robot, scene = random_scene(robot_name, seed, cell)
    try:
        lit = literal_plan_joint_space(robot, scene, resolution=COARSE, safe=safe, margin=margin)
    except ValueError:
        with pytest.raises(ValueError, match="start"):
            plan_joint_space(robot, scene, resolution=COARSE, safe=safe, margin=margin)
        return
    fast = plan_joint_space(robot, scene, resolution=COARSE, safe=safe, margin=margin)
    assert (fast.reached, fast.iterations, fast.n_expanded) == (lit["reached"], lit["iterations"], lit["n_expanded"])
    np.testing.assert_array_equal(fast.dist, lit["dist"])


# ---------------------------------------------------------------- properties over seeded random scenes
RANDOM = [("cobra600", 100 + s, 0.04) for s in range(4)] + [("paper_scara", 110 + s, 0.04) for s in range(4)]


@pytest.mark.parametrize("robot_name, seed, cell", RANDOM)
def test_paper_paths_are_shortest_and_well_formed(robot_name, seed, cell):
    robot, scene = random_scene(robot_name, seed, cell)
    try:
        res = plan_joint_space(robot, scene, resolution=(math.radians(6), math.radians(6), 0.05))
    except ValueError as exc:                     # the start's node (not its cell) collides
        assert "snapped to node" in str(exc)
        return
    best = bfs_to_goal(res.free, None, res.start_node, res.goal_mask)
    assert res.iterations == best
    if res.reached:
        check_path(robot, res)
        assert res.motion is not None and res.clearance == res.motion.clearance
    else:
        assert res.reason and math.isnan(res.clearance) and len(res.joints) == 0


@pytest.mark.parametrize("margin", [0.0, 0.005])
@pytest.mark.parametrize("robot_name, seed, cell", RANDOM[::2])
def test_safe_paths_pass_verify_motion(robot_name, seed, cell, margin):
    robot, scene = random_scene(robot_name, seed, cell)
    res = plan_joint_space(robot, scene, resolution=(math.radians(6), math.radians(6), 0.05), safe=True,
                           margin=margin)
    # over the kept nodes with every move allowed no path can be longer than the safe one
    lower = bfs_to_goal(res.free, None, res.start_node, res.goal_mask)
    if res.reached:
        check_path(robot, res)
        check = verify_motion(robot, scene, res.joints, tolerance=TOL)
        assert check.safe and check.clearance >= margin, check.describe()
        assert res.clearance == check.clearance >= margin
        assert res.iterations >= lower
    else:
        assert res.reason


def test_the_safe_fill_is_shortest_over_its_own_moves(cobra, fig08_scene):
    jg_res = (math.radians(5), math.radians(5), 0.05)
    res = plan_joint_space(cobra, fig08_scene, resolution=jg_res, safe=True, margin=0.01)
    jg = res.joint_grid
    from scara_lib.cspace import _edges_from_start, _safe
    cl, edges = _safe(cobra, jg, fig08_scene.obstacles, 0.01, TOL, 1 << 20)
    _edges_from_start(cobra, fig08_scene.obstacles, jg, cl >= 0.01 + TOL / 2, edges, res.start_node,
                      res.workspace.start_q, 0.01, TOL)
    assert res.iterations == bfs_to_goal(res.free, edges, res.start_node, res.goal_mask)
    check_path(cobra, res)


# ---------------------------------------------------------------- the goal set
def test_the_default_goal_set_is_never_empty_for_a_reachable_goal(robot):
    rng = np.random.default_rng(5)
    jg = JointGrid.for_robot(robot, (math.radians(8), math.radians(11), 0.06))
    tol = default_goal_tolerance(robot, jg)
    for _ in range(40):
        q = [rng.uniform(*lim) for lim in (robot.theta1_limits, robot.theta2_limits, robot.d_limits)]
        g = goal_nodes(robot, jg, robot.fk(*q), tol)
        assert g.any()
        # and the goal set has a node next to *both* solutions where both are within the limits
        sol, valid, _ = robot.ik(*robot.fk(*q))
        t2 = jg.axes[1][np.nonzero(g)[1]]
        if valid.all() and min(abs(sol[0][1]), abs(sol[1][1])) > 2 * jg.steps[1]:
            assert (t2 > 0).any() and (t2 < 0).any()


def test_a_smaller_goal_tolerance_can_empty_the_goal_set(cobra, fig08_scene):
    res = plan_joint_space(cobra, fig08_scene, resolution=COARSE, goal_tolerance=1e-4)
    assert not res.reached and "goal_tolerance" in res.reason


# ---------------------------------------------------------------- the fill and the walk back
def test_fill_and_backtrack_on_a_maze_against_the_bfs():
    rng = np.random.default_rng(9)
    for _ in range(20):
        free = rng.random((7, 6, 3)) > 0.3
        free[0, 0, 0] = True
        goal = np.zeros_like(free)
        goal[tuple(rng.integers(0, s) for s in free.shape)] = True
        edges = rng.random((6,) + free.shape) > 0.2
        for e in (None, edges):
            dist, at, _ = joint_fill(free, (0, 0, 0), goal, edges=e)
            assert at == bfs_to_goal(free, e, (0, 0, 0), goal)
            if at is not None:
                end = tuple(np.argwhere(goal & (dist == at))[0])
                path = joint_backtrack(dist, (0, 0, 0), end, edges=e)
                assert len(path) == at + 1 and np.all(np.abs(np.diff(path, axis=0)).sum(axis=1) == 1)
                for a, b in zip(path[:-1], path[1:]):
                    i = int(np.flatnonzero((MOVES == b - a).all(axis=1))[0])
                    assert free[tuple(b)] and (e is None or e[(i,) + tuple(a)])


def test_moves_are_the_papers_directions():
    np.testing.assert_array_equal(np.array(DIRECTIONS), MOVES)


# ---------------------------------------------------------------- the bundled scenes
BUNDLED = [("fig08_environment", "cobra600"), ("fig15_elbow_change", "paper_scara"),
           ("cobra600_elbow_ring", "cobra600")]


@functools.lru_cache(maxsize=None)
def _bundled(name, safe):
    scene = load_scene(name)
    return plan_joint_space(load_robot(scene.robot), scene, safe=safe)


@pytest.mark.parametrize("name, robot_name", BUNDLED)
@pytest.mark.parametrize("safe", [False, True])
def test_bundled_scenes_are_reached(name, robot_name, safe):
    robot = load_robot(robot_name)
    res = _bundled(name, safe)
    assert res.reached, res.reason
    check_path(robot, res)
    if safe:
        assert res.clearance >= 0 and res.motion.safe
    assert res.summary().startswith(f"reached in {res.iterations} joint moves")


def test_the_elbow_scenes_change_elbow_in_safe_mode():
    """fig15 and the Cobra's ring need the other elbow at the goal: θ2 goes through 0."""
    for name in ("fig15_elbow_change", "cobra600_elbow_ring"):
        res = _bundled(name, True)
        assert res.switches >= 1
        assert np.sign(res.joints[0, 1]) != np.sign(res.joints[-1, 1])


def test_paper_mode_reports_what_the_real_arm_does():
    """The cell model lets link 2 sink into the post in fig15: the result says so."""
    res = _bundled("fig15_elbow_change", False)
    assert res.clearance < 0 and "on the real arm it collides" in res.summary()


def test_field_by_field_like_plan(fig08):
    robot, scene, p = fig08
    j = _bundled("fig08_environment", False)
    for name in ("reached", "iterations", "joints", "points", "clearance", "motion", "switches", "reason",
                 "n_reached", "grid", "workspace", "safe", "margin", "path_length", "timings"):
        assert hasattr(j, name) and hasattr(p, name), name
    assert set(j.timings) == set(p.timings)
    assert j.grid == p.grid
    np.testing.assert_array_equal(j.joints[0], p.joints[0])
    assert np.linalg.norm(j.points[-1] - p.points[-1]) < j.goal_tolerance + p.grid.relation


def test_unreachable_goals_give_reasons(cobra):
    base = load_scene("fig08_environment")
    fine = (math.radians(3), math.radians(3), 0.03)          # a goal set of radius 38 mm
    far = plan_joint_space(cobra, base, goal=(0.0, 0.66, 0.2), resolution=fine)
    assert not far.reached and "outside the robot's reach" in far.reason
    behind = plan_joint_space(cobra, base, goal=(-0.45, 0.0, 0.2), resolution=fine)   # θ1 beyond ±105°
    assert not behind.reached and "joint values outside the limits" in behind.reason
    box = Box((0.25, 0.25, 0.0), (0.35, 0.35, 0.30), "over the goal")
    covered = plan_joint_space(cobra, dataclasses.replace(base, obstacles=(box,)), goal=(0.3, 0.3, 0.2),
                               resolution=fine)
    assert not covered.reached and "no goal node is free" in covered.reason
    wall = Box((0.05, 0.15, 0.0), (0.6, 0.2, 0.6), "wall")
    cut = plan_joint_space(cobra, dataclasses.replace(base, obstacles=(wall,), start=(-0.5, 0.5, 0.1)),
                           goal=(0.3, 0.45, 0.2), resolution=COARSE)
    assert not cut.reached and "cut off" in cut.reason, cut.reason
    safe = plan_joint_space(cobra, base, resolution=COARSE, safe=True, margin=0.3)
    assert not safe.reached and "margin" in safe.reason


def test_results_are_read_only(fig08):
    res = _bundled("fig08_environment", False)
    for name in ("nodes", "joints", "points", "dist", "free", "goal_mask"):
        with pytest.raises(ValueError):
            getattr(res, name)[0] = 0
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.reached = False
    with pytest.raises(TypeError):
        res.timings["fill"] = 0


def test_inputs_are_not_mutated(cobra, fig08_scene):
    resolution = [math.radians(15), math.radians(15), 0.1]
    start = np.array(fig08_scene.start)
    plan_joint_space(cobra, fig08_scene, resolution=resolution, start=start)
    assert resolution == [math.radians(15), math.radians(15), 0.1]
    np.testing.assert_array_equal(start, fig08_scene.start)


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, name", [
    (dict(resolution=(0.1, 0.1)), "resolution"), (dict(resolution="abc"), "resolution"),
    (dict(resolution=(0.1, -0.1, 0.05)), r"resolution\[1\]"), (dict(resolution=(0.0, 0.1, 0.05)), r"resolution\[0\]"),
    (dict(resolution=(0.1, 0.1, float("nan"))), "resolution"), (dict(resolution=(True, 0.1, 0.1)), "resolution"),
    (dict(resolution=(1e-7, 0.1, 0.05)), r"resolution\[0\]"),
    (dict(safe=1), "safe"), (dict(safe="yes"), "safe"),
    (dict(margin=0.01), "margin"), (dict(safe=True, margin=-0.01), "margin"), (dict(safe=True, margin="1"), "margin"),
    (dict(tolerance=0), "tolerance"), (dict(tolerance=None), "tolerance"),
    (dict(goal_tolerance=0.0), "goal_tolerance"), (dict(goal_tolerance="0.1"), "goal_tolerance"),
    (dict(memory_limit=1000), "memory_limit"), (dict(memory_limit=-1), "memory_limit"),
    (dict(goal=(5.0, 0.0, 0.1)), "goal"), (dict(goal="xyz"), "goal"),
    (dict(start=(3.0, 0.0, 0.1)), "start"), (dict(start=(0.0, 0.0)), "start"),
    (dict(allow_robot_mismatch="no"), "allow_robot_mismatch"),
])
def test_bad_arguments_name_themselves(cobra, fig08_scene, kwargs, name):
    kwargs.setdefault("resolution", COARSE)
    with pytest.raises(ValueError, match=name):
        plan_joint_space(cobra, fig08_scene, **kwargs)


def test_bad_robot_and_scene(cobra, paper_robot, fig08_scene):
    with pytest.raises(ValueError, match="robot"):
        plan_joint_space("cobra600", fig08_scene)
    with pytest.raises(ValueError, match="scene"):
        plan_joint_space(cobra, "fig08_environment")
    scene = dataclasses.replace(fig08_scene, c1=None, c2=None)       # fig08's workspace is cut for the Cobra
    with pytest.raises(ValueError, match="allow_robot_mismatch"):
        plan_joint_space(paper_robot, scene, resolution=COARSE)
    res = plan_joint_space(paper_robot, scene, resolution=COARSE, allow_robot_mismatch=True)
    assert isinstance(res, JointPlanResult)


def test_a_start_in_collision_is_an_error_in_paper_mode(cobra, fig08_scene):
    # the end effector down inside block A
    q, valid, _ = cobra.ik(0.36, 0.02, 0.2)
    start = tuple(q[0])
    with pytest.raises(ValueError, match="start configuration"):
        plan_joint_space(cobra, fig08_scene, start=start, resolution=COARSE)
    res = plan_joint_space(cobra, fig08_scene, start=start, resolution=COARSE, safe=True)
    assert not res.reached and "start configuration" in res.reason


def test_the_memory_limit_is_checked_before_allocating(cobra, fig08_scene):
    with pytest.raises(ValueError, match="memory_limit"):
        plan_joint_space(cobra, fig08_scene, resolution=(1e-4, 1e-4, 1e-4))
    with pytest.raises(ValueError, match="MiB"):
        plan_joint_space(cobra, fig08_scene, resolution=COARSE, memory_limit=4 * 2**20)


def test_joint_grid_errors(cobra):
    g = JointGrid.for_robot(cobra, COARSE)
    with pytest.raises(ValueError, match="node"):
        g.configuration((0, 0, 99))
    with pytest.raises(ValueError, match="robot"):
        JointGrid.for_robot(None, COARSE)
    with pytest.raises(ValueError, match="jgrid"):
        paper_free_nodes(cobra, COARSE, None, None)
