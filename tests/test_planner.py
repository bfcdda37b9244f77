"""The dual-grid planner (Steps 1-7): oracles, path properties and errors."""
import dataclasses
import heapq
import math

import numpy as np
import pytest

from scara_lib import Box, Scene, joint_trajectory, load_robot, load_scene, plan
from scara_lib.collision import collision_masks, column_ik
from scara_lib.grid import discretize
from scara_lib.planner import MOVES
from scara_lib.reference_planner import DIRECTIONS, cell_is_free, in_crossover_band, literal_plan


# ---------------------------------------------------------------- random small scenes
def random_scene(robot_name, seed, cell):
    """Boxes away from the base, a collision-free start, a goal among free cells."""
    robot = load_robot(robot_name)
    rng = np.random.default_rng(seed)
    reach = robot.a + robot.c
    base_r = robot.links["base"].radius
    boxes = []
    while len(boxes) < rng.integers(1, 5):
        centre = rng.uniform(-reach, reach, 2)
        if np.hypot(*centre) < base_r + 0.15:
            continue
        half = rng.uniform(0.03, 0.12, 2)
        top = rng.uniform(0.1, robot.b + 0.1)
        boxes.append(Box((*(centre - half), 0.0), (*(centre + half), top), name=f"box{len(boxes)}"))
    for _ in range(200):
        q = tuple(rng.uniform(*lim) for lim in (robot.theta1_limits, robot.theta2_limits, robot.d_limits))
        scene = Scene(robot=robot_name, obstacles=tuple(boxes), cell_size=cell, start=q, goal=robot.fk(*q))
        ws = discretize(robot, scene)
        free = collision_masks(robot, ws.grid, ws.obstacles)
        if free[(ws.start_elbow.index,) + tuple(ws.start_cell)]:
            break
    else:
        raise AssertionError(f"seed {seed}: no free start found; pick another pinned seed")
    k, f, c, h = np.nonzero(free)
    i = rng.integers(0, f.size)
    goal = ws.grid.to_point(f[i], c[i], h[i])
    return robot, dataclasses.replace(scene, goal=tuple(goal))


# ---------------------------------------------------------------- an independent oracle
def oracle(free, cross, start_k, start_cell, goal_cell):
    """Dijkstra on (moves, switches) over the two-matrix graph, written from the
    problem statement: face moves inside a matrix, a switch at a cell in the
    crossover band where both are free (not at the start itself).

    ``free`` (2, F, C, H) and ``cross`` (F, C, H) come from the literal model
    (:func:`literal_masks`), never from the planner under test."""
    K, F, C, H = free.shape
    s = (start_k,) + tuple(int(v) for v in start_cell)
    best = {s: (0, 0)}
    heap = [((0, 0), s)]
    while heap:
        cost, st = heapq.heappop(heap)
        if best.get(st) != cost:
            continue
        k, f, c, h = st
        if (f, c, h) == tuple(goal_cell):
            return cost
        nxt = []
        for df, dc, dh in DIRECTIONS:
            n = (k, f + df, c + dc, h + dh)
            if 0 <= n[1] < F and 0 <= n[2] < C and 0 <= n[3] < H and free[n]:
                nxt.append((n, (cost[0] + 1, cost[1])))
        if st != s and cross[f, c, h] and free[0, f, c, h] and free[1, f, c, h]:
            nxt.append(((1 - k, f, c, h), (cost[0], cost[1] + 1)))
        for n, nc in nxt:
            if nc < best.get(n, (math.inf, math.inf)):
                best[n] = nc
                heapq.heappush(heap, (nc, n))
    return None


def literal_masks(robot, ws, res, *, sample=60, seed=0):
    """The oracle's masks for grids too large for the literal model in Python:
    the planner's own masks, after checking them against the literal test
    (reference_planner.cell_is_free, in_crossover_band) on ``sample`` random
    cells and on every cell of the path.  Small grids use
    ``literal_plan``'s own ``free`` and ``cross``.
    """
    F, C, H = ws.grid.shape
    rng = np.random.default_rng(seed)
    cells = [tuple(int(v) for v in rng.integers(0, (F, C, H))) for _ in range(sample)]
    cells += [tuple(int(v) for v in row[:3]) for row in res.cells]
    for cell in cells:
        for k in (1, 2):
            lit = cell_is_free(robot, ws.grid, ws.obstacles, cell, k)
            assert res.free[(k - 1,) + cell] == lit[0], (cell, k)
        both = res.free[(0,) + cell] and res.free[(1,) + cell]
        lit_band = both and in_crossover_band(cell_is_free(robot, ws.grid, ws.obstacles, cell, 1)[1][1],
                                              res.crossover_deg)
        assert bool(res.cross[cell[:2]] and both) == lit_band, cell
    return res.free, np.broadcast_to(res.cross[..., None], (F, C, H)) & res.free[0] & res.free[1]


def check_path(robot, scene, res, masks=None):
    """Every property a returned path must have; ``masks`` = the oracle's (free, cross)."""
    ws, grid, cells = res.workspace, res.grid, res.cells
    masks = literal_masks(robot, ws, res) if masks is None else masks
    assert cells.shape == (res.iterations + res.switches + 1, 4)
    assert tuple(cells[0, :3]) == tuple(ws.start_cell) and cells[0, 3] == ws.start_elbow
    assert tuple(cells[-1, :3]) == tuple(ws.goal_cell)
    steps = np.diff(cells, axis=0)
    moves = np.abs(steps[:, :3]).sum(axis=1)
    switch = steps[:, 3] != 0
    assert np.all((moves == 1) & ~switch | (moves == 0) & switch), "a step is one face move or one elbow switch"
    for i in np.flatnonzero(switch):
        f, c, h, _ = cells[i]
        assert res.cross[f, c], "elbow switches only inside the crossover band"
    assert np.count_nonzero(moves) == res.iterations
    assert res.free[cells[:, 3] - 1, cells[:, 0], cells[:, 1], cells[:, 2]].all()
    # joints: the start itself, then the IK of each cell's point, within the limits
    np.testing.assert_allclose(res.joints[0], ws.start_q)
    P = grid.to_point(cells[1:, 0], cells[1:, 1], cells[1:, 2])
    q, valid, _ = robot.ik(P[:, 0], P[:, 1], P[:, 2])
    k = cells[1:, 3] - 1
    np.testing.assert_allclose(res.joints[1:], q[k, np.arange(len(k))], atol=1e-12)
    assert valid[k, np.arange(len(k))].all()
    assert robot.joints_within_limits(*res.joints.T).all()
    np.testing.assert_allclose(res.points, robot.fk(*res.joints.T), atol=1e-12)
    np.testing.assert_allclose(res.points[1:], P, atol=1e-9)
    # the matrices in the paper's encoding
    g = tuple(ws.goal_cell)
    assert max(res.values[0][g], res.values[1][g]) == res.iterations
    assert (res.values[:, ws.obstacles] == -1).all()
    assert res.values[(ws.start_elbow.index,) + tuple(ws.start_cell)] == -2
    # shortest in the two-matrix graph, then fewest switches
    cost = oracle(*masks, ws.start_elbow.index, ws.start_cell, ws.goal_cell)
    assert cost == (res.iterations, res.switches)


# (robot, seed, cell size, crossover band): the wide bands make the paths change elbow
SMALL = [("cobra600", 11, 0.13, 10.0), ("cobra600", 13, 0.13, 10.0), ("cobra600", 40, 0.12, 35.0),
         ("paper_scara", 21, 0.13, 10.0), ("paper_scara", 22, 0.13, 10.0), ("paper_scara", 49, 0.12, 35.0),
         ("paper_scara", 32, 0.12, 35.0)]


@pytest.mark.parametrize("robot_name, seed, cell, band", SMALL)
def test_fast_planner_equals_the_literal_one(robot_name, seed, cell, band):
    robot, scene = random_scene(robot_name, seed, cell=cell)
    lit = literal_plan(robot, scene, crossover_deg=band)
    res = plan(robot, scene, crossover_deg=band)
    np.testing.assert_array_equal(res.free, lit["free"])
    np.testing.assert_array_equal(res.values, lit["values"])
    assert res.reached == lit["reached"] and res.iterations == lit["iterations"]
    assert res.switches == lit["switches"]
    masks = lit["free"], lit["cross"]           # the literal model's, not the planner's
    if res.reached:
        check_path(robot, scene, res, masks)
        np.testing.assert_array_equal(res.cells, lit["cells"])
    if band > 10:
        assert res.switches > 0


@pytest.mark.parametrize("robot_name, seed", [("cobra600", s) for s in range(5)] + [("paper_scara", s) for s in range(5, 12)])
def test_paths_on_random_scenes_have_every_property(robot_name, seed):
    robot, scene = random_scene(robot_name, 100 + seed, cell=0.04)
    res = plan(robot, scene, crossover_deg=[10.0, 20.0, 5.0][seed % 3])
    if res.reached:
        check_path(robot, scene, res)
    else:
        masks = literal_masks(robot, res.workspace, res)
        cost = oracle(*masks, res.workspace.start_elbow.index, res.workspace.start_cell, res.workspace.goal_cell)
        assert cost is None and res.reason


@pytest.mark.parametrize("seed", [507, 512])
def test_random_paths_that_change_elbow(seed):
    """The property tests must meet elbow changes, or they prove little (seeds pinned:
    these scenes need a switch with a 15° band)."""
    robot, scene = random_scene("paper_scara", seed, cell=0.05)
    res = plan(robot, scene, crossover_deg=15.0)
    assert res.reached and res.switches > 0
    check_path(robot, scene, res)


def test_fig08_scene_reference_values():
    robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    res = plan(robot, scene)
    assert res.reached and res.iterations == 39 and res.switches == 0
    check_path(robot, scene, res)


def test_collision_masks_against_the_literal_test_at_2cm_on_a_slab():
    """At a realistic cell size, the literal per-cell test on a band of cells."""
    from scara_lib.reference_planner import cell_is_free
    robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    ws = discretize(robot, scene)
    free = collision_masks(robot, ws.grid, ws.obstacles)
    rng = np.random.default_rng(7)
    F, C, H = ws.grid.shape
    for _ in range(120):
        cell = (int(rng.integers(F)), int(rng.integers(C)), int(rng.integers(H)))
        for k in (1, 2):
            assert free[(k - 1,) + cell] == cell_is_free(robot, ws.grid, ws.obstacles, cell, k)[0], (cell, k)


def test_no_obstacles_means_free_wherever_ik_is_valid():
    robot = load_robot("paper_scara")
    scene = Scene(robot="paper_scara", obstacles=(), cell_size=0.05, start=(0.1, 0.5, 0.1), goal=(0.4, 0.2, 0.3))
    ws = discretize(robot, scene)
    ik = column_ik(robot, ws.grid)
    free = collision_masks(robot, ws.grid, ws.obstacles, ik=ik)
    expect = (ik.reason == 0)[..., None] & ik.d_ok[None, None, None, :]
    np.testing.assert_array_equal(free, expect)


def test_quill_under_a_floating_box_collides():
    robot = load_robot("cobra600")
    # a thin shelf above the end effector but below the top of the quill (which rises above the arm)
    shelf = Box((0.38, -0.06, 0.45), (0.50, 0.06, 0.47))
    scene = Scene(robot="cobra600", obstacles=(), cell_size=0.02, start=(0.0, 1.0, 0.1), goal=(0.3, 0.3, 0.3))
    ws = discretize(robot, scene)
    free0 = collision_masks(robot, ws.grid, ws.obstacles)
    occ = ws.grid.voxelize([shelf])
    free1 = collision_masks(robot, ws.grid, occ)
    f, c, h = ws.grid.to_cell(0.44, 0.0, 0.30)
    assert free0[0, f, c, h] and not free1[0, f, c, h] and not free1[1, f, c, h]


# ---------------------------------------------------------------- unreachable goals: reasons, not errors
@pytest.fixture
def open_scene():
    return Scene(robot="paper_scara", obstacles=(), cell_size=0.04, start=(0.2, 0.8, 0.1), goal=(0.4, 0.3, 0.3))


def test_goal_inside_an_obstacle(open_scene):
    robot = load_robot("paper_scara")
    s = dataclasses.replace(open_scene, obstacles=[Box((0.35, 0.25, 0.0), (0.45, 0.35, 0.35))])
    res = plan(robot, s)
    assert not res.reached and res.reason == "the goal is inside an obstacle"
    assert res.cells.shape == (0, 4) and res.iterations is None


def test_goal_out_of_reach(open_scene):
    robot = load_robot("paper_scara")
    res = plan(robot, open_scene, goal=(0.7, 0.7, 0.3))
    assert not res.reached and res.reason == "the goal is outside the robot's reach"
    res = plan(robot, open_scene, goal=(0.4, 0.3, 0.5))
    assert not res.reached and "joint values outside the limits" in res.reason and "d limit" in res.reason


def test_goal_cut_off_by_a_shell(open_scene):
    robot = load_robot("paper_scara")
    g = (0.40, 0.30, 0.20)
    walls = [Box((0.30, 0.20, 0.0), (0.50, 0.22, 0.30)), Box((0.30, 0.38, 0.0), (0.50, 0.40, 0.30)),
             Box((0.30, 0.20, 0.0), (0.32, 0.40, 0.30)), Box((0.48, 0.20, 0.0), (0.50, 0.40, 0.30)),
             Box((0.30, 0.20, 0.28), (0.50, 0.40, 0.30))]
    res = plan(robot, dataclasses.replace(open_scene, obstacles=walls), goal=g)
    # the quill rises through the lid whatever the elbow: links 1-2 pass above the walls
    assert not res.reached
    assert res.reason == "no solution is free at the goal: the links collide with an obstacle there"


# ---------------------------------------------------------------- bad input raises clearly
def test_bad_inputs_raise(open_scene):
    robot = load_robot("paper_scara")
    with pytest.raises(ValueError, match="goal: point .* outside the workspace grid"):
        plan(robot, open_scene, goal=(3.0, 0.0, 0.2))
    with pytest.raises(ValueError, match="outside the joint limits"):
        plan(robot, open_scene, start=(0.0, 3.1, 0.1))
    with pytest.raises(ValueError, match="overlaps the robot's fixed base"):
        plan(robot, dataclasses.replace(open_scene, obstacles=[Box((-0.05, -0.05, 0), (0.05, 0.05, 0.1))]))
    with pytest.raises(ValueError, match="links collide|inside an obstacle"):
        p = robot.fk(*open_scene.start)
        plan(robot, dataclasses.replace(open_scene, obstacles=[Box(p - 0.05, p + 0.05)]))
    with pytest.raises(ValueError, match="over the limit"):
        plan(robot, dataclasses.replace(open_scene, cell_size=0.001))
    with pytest.raises(ValueError, match="crossover_deg"):
        plan(robot, open_scene, crossover_deg=-1)
    with pytest.raises(ValueError, match="goal must be three finite numbers"):
        plan(robot, open_scene, goal=(0.1, float("nan"), 0.2))


def test_plan_does_not_mutate_the_scene(open_scene):
    robot = load_robot("paper_scara")
    before = dataclasses.asdict(open_scene)
    plan(robot, open_scene)
    assert dataclasses.asdict(open_scene) == before


def test_joint_trajectory_marks_the_switch():
    robot, scene = random_scene("paper_scara", 903, cell=0.05)        # pinned: a path with a switch
    res = plan(robot, scene, crossover_deg=15.0)
    assert res.reached and res.switches > 0
    t, q, sw = joint_trajectory(res, step_time=0.5, switch_time=2.0)
    assert t.shape == (len(res.cells),) and q.shape == (len(res.cells), 3)
    assert np.all(np.diff(t) > 0)
    assert len(sw) == res.switches
    for i in sw:
        assert res.cells[i, 3] != res.cells[i - 1, 3]
        assert t[i] - t[i - 1] == pytest.approx(2.0)
        assert np.sign(q[i, 1]) != np.sign(q[i - 1, 1]) or abs(q[i, 1]) < 1e-9 or abs(q[i - 1, 1]) < 1e-9


# ---------------------------------------------------------------- the crossover band, directly
@pytest.mark.parametrize("deg, inside", [(0.0, True), (9.99, True), (10.0, True), (10.01, False), (-10.0, True),
                                         (-10.01, False), (90.0, False), (-90.0, False), (169.99, False),
                                         (170.0, True), (180.0, True), (-180.0, True), (-170.0, True),
                                         (-169.99, False), (45.0, False)])
def test_crossover_mask_band_edges(deg, inside):
    from scara_lib.planner import crossover_mask
    t = math.radians(deg)
    assert bool(crossover_mask(np.array(t), 10.0)) is inside
    assert in_crossover_band(t, 10.0) is inside          # the literal test agrees


def test_crossover_mask_broadcasts_and_widths():
    from scara_lib.planner import crossover_mask
    t = np.radians([[0.0, 20.0], [-160.0, 100.0]])
    np.testing.assert_array_equal(crossover_mask(t, 25.0), [[True, True], [True, False]])
    np.testing.assert_array_equal(crossover_mask(t, 0.0), [[True, False], [False, False]])
    assert crossover_mask(np.radians(np.linspace(-180, 180, 361)), 90.0).all()
