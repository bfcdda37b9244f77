"""Dijkstra and A* on the dual grid, :func:`scara_lib.plan_metric`.

What is proved here, and against what:

- **the optimal cost** against an independent Dijkstra over the DualGrid's graph
  (``helpers.two_matrix_dijkstra`` with the 26, 18 or 6 moves, each costing the distance
  between the cell centres, or 1; elbow changes ``switch_cost``): A* and Dijkstra both
  return it, on seeded random scenes with long paths and elbow changes;
- A* expands no more states than Dijkstra (far fewer on the bundled scenes);
- six face moves at unit cost are the paper's fill: the cost is :func:`scara_lib.plan`'s
  iterations, with its elbow changes;
- **safe mode**: every motion of the path certified (``verify_motion``), the cost equal
  to a lazy Dijkstra that certifies each diagonal with ``verify_motion``;
- the path's properties (its cost recomputed from its cells), reasons, errors.
"""
import dataclasses
import functools
import heapq
import math
import pickle

import numpy as np
import pytest

from helpers import random_scene, two_matrix_dijkstra
from scara_lib import (Box, InputError, MetricPlanResult, Scene, Unreached, load_robot, load_scene, plan, plan_metric,
                       verify_motion)
from scara_lib.grid import moves_of
from scara_lib.planners.dual_grid import dual_grid

TOL = 5e-4


@functools.lru_cache(maxsize=None)
def _scene(robot_name, seed, cell):
    return random_scene(robot_name, seed, cell)


@functools.lru_cache(maxsize=None)
def _dual_grid(robot_name, seed, cell, safe=False, margin=0.0):
    return dual_grid(*_scene(robot_name, seed, cell), safe=safe, margin=margin)


@functools.lru_cache(maxsize=None)
def _bundled(name):
    scene = load_scene(name)
    return load_robot(scene.robot), scene


def move_costs(dg, moves, unit=False):
    """Metres between the cell centres of each move (or 1)."""
    g = dg.grid
    if unit:
        return [1.0] * len(moves)
    return [math.sqrt((m[0] ** 2 + m[1] ** 2) * g.relation ** 2 + m[2] ** 2 * g.dz ** 2) for m in moves]


def oracle_edges(dg, moves):
    """(2, M, F, C, H): the moves the paper-mode graph allows out of each state, from its rules:
    the face moves of the DualGrid (``edges``, the θ1 seam), any other move whose two
    configurations' θ1 differ by at most π (no move turns the arm the long way round)."""
    F, C, H = dg.grid.shape
    t1 = np.broadcast_to(dg.ik.theta1[..., None], dg.free.shape).copy()
    t1[dg.start_state] = dg.workspace.start_q[0]
    g = tuple(int(v) for v in dg.workspace.goal_cell)
    for k in (0, 1):
        if dg.goal_ok[k]:
            t1[(k,) + g] = dg.goal_q[k][0]
    E = np.zeros((2, len(moves), F, C, H), bool)
    for i, mv in enumerate(moves):
        if i < 6 and dg.edges is not None:
            E[:, i] = dg.edges[:, i]
            continue
        src = tuple(slice(max(0, -m), n - max(0, m)) for m, n in zip(mv, (F, C, H)))
        dst = tuple(slice(max(0, m), n - max(0, -m)) for m, n in zip(mv, (F, C, H)))
        with np.errstate(invalid="ignore"):
            E[(slice(None), i) + src] = ~(np.abs(t1[(slice(None),) + dst] - t1[(slice(None),) + src]) > math.pi)
    return E


def oracle(robot, scene, connectivity, *, unit=False, switch_cost=0.0, crossover_deg=10.0, dg=None):
    """The optimal (cost, switches) of the paper-mode graph (that of ``dg`` if given), or None."""
    dg = dual_grid(robot, scene, crossover_deg=crossover_deg) if dg is None else dg
    moves = [tuple(int(v) for v in m) for m in moves_of(connectivity)]
    goals = {tuple(int(v) for v in s) for s in np.argwhere(dg.goals)}
    return two_matrix_dijkstra(dg.free, dg.cross, dg.start_state, goals, edges=oracle_edges(dg, moves), moves=moves,
                               costs=move_costs(dg, moves, unit), switch_cost=switch_cost)


def path_cost(res) -> float:
    """The cost of a result's path recomputed from its waypoints."""
    g = res.grid
    d = np.diff(res.waypoints, axis=0)
    move = d[:, 3] == 0
    if res.costs == "unit":
        steps = np.where(move, 1.0, res.switch_cost)
    else:
        steps = np.where(move, np.sqrt((d[:, 0] ** 2 + d[:, 1] ** 2) * g.relation ** 2 + d[:, 2] ** 2 * g.dz ** 2),
                         res.switch_cost)
    if len(res.waypoints) == 2 and not d.any():
        return 0.0                                 # the start cell is the goal cell
    return float(steps.sum())


def cell_path_cost(res) -> float:
    """Metres between the cell centres along a flood-fill path (its face moves)."""
    steps = np.abs(np.diff(res.waypoints[:, :3], axis=0))
    return float((steps[:, :2].sum(axis=1) * res.grid.relation + steps[:, 2] * res.grid.dz).sum())


def check_path(robot, res, dg, verify=False):
    """Every property of a reached metric path; ``dg`` the DualGrid it searched."""
    ws, wp = res.workspace, res.waypoints
    assert res.reached and res.reason_code is None and wp.dtype.kind == "i" and wp.shape[1] == 4
    np.testing.assert_array_equal(wp[0], [*ws.start_cell, ws.start_elbow.value])
    np.testing.assert_array_equal(wp[-1, :3], ws.goal_cell)
    assert np.all((wp[:, :3] >= 0) & (wp[:, :3] < np.array(ws.grid.shape)))
    assert np.all(res.free[wp[:, 3] - 1, wp[:, 0], wp[:, 1], wp[:, 2]])
    d = np.diff(wp, axis=0)
    move = d[:, 3] == 0
    step = np.abs(d[move, :3])
    if len(wp) == 2 and not d.any():              # the start cell is the goal cell: one move inside it
        assert res.iterations == 0 and res.cost == 0.0
        step = np.ones((1, 3), int)
    assert np.all(step.max(axis=1) == 1) and np.all(step.sum(axis=1) <= res.connectivity)
    sw = np.flatnonzero(~move)
    assert np.all(np.abs(d[sw, :3]).sum(axis=1) == 0) and np.all(np.abs(d[sw, 3]) == 1)
    for i in sw:
        f, c, h = wp[i, :3]
        assert i > 0 and res.cross[f, c, h] and res.free[:, f, c, h].all()
    assert res.switches == sw.size and res.iterations == int(np.count_nonzero(np.abs(d[:, :3]).sum(axis=1)))
    assert len({tuple(r) for r in wp}) == len(wp) or res.iterations == 0    # no state twice
    assert np.all(np.abs(np.diff(res.joints[:, 0]))[move] <= math.pi), "no move turns the arm the long way round"
    assert res.cost == pytest.approx(path_cost(res), abs=1e-12)
    # the ends: the start configuration, the goal's own
    np.testing.assert_array_equal(res.joints[0], ws.start_q)
    np.testing.assert_allclose(res.joints[-1], dg.goal_q[wp[-1, 3] - 1], atol=1e-12)
    assert np.linalg.norm(res.points[-1] - np.asarray(res.goal)) < 1e-6 and res.goal_error < 1e-6
    np.testing.assert_allclose(res.points, robot.fk(*res.joints.T), atol=1e-12)
    for i in range(1, len(wp) - 1):
        np.testing.assert_allclose(res.joints[i], dg.configuration(wp[i, 3] - 1, *wp[i, :3]), atol=1e-12)
    assert res.motion is not None and res.clearance == res.motion.clearance
    if res.safe or verify:                 # the executed motion measured again, here (0.2 s on 7 cm cells)
        check = verify_motion(robot, ws.boxes, res.joints, tolerance=res.tolerance)
        assert res.motion == check
        assert not res.safe or check.clearance >= res.margin, check.describe()


# ---------------------------------------------------------------- the optimal cost against the oracle
# (robot, seed) at 7 cm: paths of 8-16 moves, half of them with an elbow change (pinned; paper_scara-213,
# whose only 26-neighbour path crossed the θ1 seam, is below)
RANDOM = [("cobra600", 206), ("cobra600", 208), ("cobra600", 211), ("paper_scara", 203), ("paper_scara", 206),
          ("paper_scara", 207)]
CELL = 0.07


SEARCHES = [(3, "euclidean"), (2, "euclidean"), (1, "euclidean"), (3, "unit"), (1, "unit")]


@pytest.mark.parametrize("connectivity, costs", SEARCHES, ids=[f"{(6, 18, 26)[n - 1]}-{c}" for n, c in SEARCHES])
@pytest.mark.parametrize("robot_name, seed", RANDOM[1:4], ids=[f"{r}-{s}" for r, s in RANDOM[1:4]])
def test_astar_and_dijkstra_return_the_oracles_cost(robot_name, seed, connectivity, costs):
    robot, scene = _scene(robot_name, seed, CELL)
    dg = _dual_grid(robot_name, seed, CELL)
    want = oracle(robot, scene, connectivity, unit=costs == "unit", dg=dg)
    assert want is not None                                  # every RANDOM case is reached
    for method in ("astar", "dijkstra"):
        # (a coarse tolerance: in the paper's model it only sets how finely the result's motion is measured)
        res = plan_metric(robot, scene, method=method, connectivity=connectivity, costs=costs, tolerance=5e-3)
        assert (res.method, res.connectivity, res.costs) == (method, connectivity, costs)
        assert res.reached and res.cost == pytest.approx(want[0], abs=1e-9), method
        check_path(robot, res, dg, verify=method == "astar" and connectivity == 3)


def test_the_random_cases_are_not_trivial():
    """The oracle comparison must see long paths and elbow changes, or it proves little."""
    res = [plan_metric(*_scene(r, s, CELL)) for r, s in RANDOM]
    assert max(r.iterations for r in res) >= 12
    assert sum(r.switches > 0 for r in res) >= 3, [r.switches for r in res]


def test_switch_cost_is_paid_per_switch():
    """With a positive switch cost the oracle (which pays it too) still agrees."""
    done = 0
    for case in RANDOM:
        robot, scene = _scene(*case, CELL)
        free = plan_metric(robot, scene)
        if free.switches == 0:
            continue
        res = plan_metric(robot, scene, switch_cost=0.5)
        assert res.switch_cost == 0.5
        assert res.cost == pytest.approx(oracle(robot, scene, 3, switch_cost=0.5)[0], abs=1e-9)
        assert res.cost >= free.cost - 1e-12 and res.switches <= free.switches
        assert res.cost == pytest.approx(path_cost(res), abs=1e-12)
        done += 1
    assert done >= 2


def test_a_diagonal_never_turns_the_arm_the_long_way_round():
    """paper_scara-213: the only 26-neighbour way to the goal is a diagonal between two columns on
    either side of the θ1 seam (θ1 -158° and +166°, no face move joins them): there is no path."""
    robot, scene = _scene("paper_scara", 213, CELL)
    assert oracle(robot, scene, 3) is None
    dg = dual_grid(robot, scene)
    assert dg.edges is None                                     # no face move crosses the seam here
    for method in ("astar", "dijkstra"):
        res = plan_metric(robot, scene, method=method)
        assert not res.reached and res.reason_code is Unreached.CUT_OFF, res.summary()
    assert not plan(robot, scene).reached


def test_a_wider_band_never_costs_more():
    robot, scene = _scene("paper_scara", 203, CELL)
    narrow, wide = plan_metric(robot, scene), plan_metric(robot, scene, crossover_deg=25)
    assert wide.cost <= narrow.cost + 1e-12
    assert wide.cost == pytest.approx(oracle(robot, scene, 3, crossover_deg=25)[0], abs=1e-9)


# ---------------------------------------------------------------- A* expands fewer states
@pytest.mark.parametrize("robot_name, seed", RANDOM[::2], ids=[f"{r}-{s}" for r, s in RANDOM[::2]])
def test_astar_expands_no_more_than_dijkstra(robot_name, seed):
    robot, scene = _scene(robot_name, seed, CELL)
    for conn, costs in ((3, "euclidean"), (1, "euclidean"), (1, "unit")):
        a = plan_metric(robot, scene, method="astar", connectivity=conn, costs=costs)
        d = plan_metric(robot, scene, method="dijkstra", connectivity=conn, costs=costs)
        assert a.n_expanded <= d.n_expanded, (conn, costs)
        assert a.n_expanded == int(a.expanded.sum()) and d.n_expanded == int(d.expanded.sum())
        assert a.cost == pytest.approx(d.cost, abs=1e-9)


@pytest.mark.parametrize("name", ["fig08_environment", "paper_fig08"])
def test_astar_expands_far_fewer_on_the_bundled_scenes(name):
    robot, scene = _bundled(name)
    a = plan_metric(robot, scene)
    d = plan_metric(robot, scene, method="dijkstra")
    fill = plan(robot, scene)
    assert a.reached and d.reached and a.cost == pytest.approx(d.cost, abs=1e-9)
    assert a.n_expanded < 0.5 * d.n_expanded
    # the fill's path is a path of this graph too: the optimum is never longer
    assert a.cost <= cell_path_cost(fill) + 1e-9
    check_path(robot, a, dual_grid(robot, scene))
    assert a.summary().startswith("A* (26 neighbours, euclidean costs): reached in")
    assert d.label == "Dijkstra (26 neighbours, euclidean costs)"


# ---------------------------------------------------------------- the paper's fill is the 6-connected unit case
@pytest.mark.parametrize("name", ["fig08_environment", "fig15_elbow_change", "cobra600_elbow_ring",
                                  "unreachable_goal"])
def test_six_face_moves_at_unit_cost_are_the_fill(name):
    robot, scene = _bundled(name)
    want = plan(robot, scene)
    res = plan_metric(robot, scene, connectivity=1, costs="unit")
    assert res.reached == want.reached == (name != "unreachable_goal")
    if want.reached:
        assert res.iterations == want.iterations == len(res.waypoints) - 1 - res.switches
        assert res.cost == want.iterations
        assert res.switches == want.switches          # among the shortest paths both prefer the fewest changes
    else:
        assert res.reason_code is want.reason_code and res.reason == want.reason


def test_a_search_that_fails_expands_what_the_fill_reaches(cobra):
    """A cut-off goal: Dijkstra on the six face moves numbers every state the flood fill does."""
    wall = Box((0.15, -0.02, 0.0), (0.8, 0.02, 0.7), "wall")
    goal = tuple(float(v) for v in cobra.fk(math.radians(-60), math.radians(-30), 0.1))
    scene = Scene(robot="cobra600", obstacles=(wall,), cell_size=0.04, start=(math.radians(60), math.radians(30), 0.1),
                  goal=goal, name="split")
    fill = plan(cobra, scene)
    for method in ("astar", "dijkstra"):
        res = plan_metric(cobra, scene, method=method, connectivity=1, costs="unit")
        assert not res.reached and res.reason_code is Unreached.CUT_OFF and res.reason == fill.reason
        assert res.n_expanded == res.n_reached == fill.n_reached
        assert math.isnan(res.cost) and res.waypoints.shape == (0, 4)
        np.testing.assert_array_equal(res.expanded, (fill.values > 0) | (fill.values == -2))


@pytest.mark.parametrize("robot_name, seed", [("cobra600", 208), ("paper_scara", 203)],
                         ids=["cobra600-208", "paper_scara-203"])
def test_six_face_moves_at_unit_cost_are_the_fill_in_safe_mode(robot_name, seed):
    robot, scene = _scene(robot_name, seed, CELL)
    want = plan(robot, scene, safe=True)
    res = plan_metric(robot, scene, connectivity=1, costs="unit", safe=True)
    assert want.reached and res.reached
    assert (res.iterations, res.switches, res.cost) == (want.iterations, want.switches, want.iterations)


# ---------------------------------------------------------------- safe mode
def safe_oracle(robot, scene, dg, margin):
    """A lazy Dijkstra of the safe 26-neighbour graph, written from its definition: face moves and
    elbow changes as the safe DualGrid allows them (plan(safe=True)'s graph), a diagonal when
    verify_motion of its two configurations keeps the margin (and θ1 turns at most π).
    Returns (cost or None, diagonals refused)."""
    F, C, H = dg.grid.shape
    s0 = dg.start_state
    goals = {tuple(int(v) for v in s) for s in np.argwhere(dg.goals)}
    moves = [tuple(int(v) for v in m) for m in moves_of(3)]
    w = move_costs(dg, moves)
    best, heap, done, refused = {s0: 0.0}, [(0.0, s0)], set(), 0
    while heap:
        g, s = heapq.heappop(heap)
        if s in done:
            continue
        done.add(s)
        if s in goals:
            return g, refused
        k, f, c, h = s
        for i, m in enumerate(moves):
            n = (k, f + m[0], c + m[1], h + m[2])
            if n in done or not (0 <= n[1] < F and 0 <= n[2] < C and 0 <= n[3] < H) or not dg.free[n]:
                continue
            if g + w[i] >= best.get(n, math.inf):
                continue
            if i < 6:
                ok = dg.edges[(k, i, f, c, h)]
            else:
                qa, qb = dg.configuration(*s), dg.configuration(*n)
                ok = abs(qb[0] - qa[0]) <= math.pi and \
                    verify_motion(robot, scene, [qa, qb], tolerance=TOL).clearance >= margin
                refused += not ok
            if ok:
                best[n] = g + w[i]
                heapq.heappush(heap, (g + w[i], n))
        n = (1 - k, f, c, h)
        if s != s0 and dg.cross[f, c, h] and dg.free[n] and n not in done and g < best.get(n, math.inf):
            best[n] = g
            heapq.heappush(heap, (g, n))
    return None, refused


def test_safe_search_matches_the_lazy_safe_oracle():
    robot, scene = _scene("paper_scara", 213, 0.09)
    margin = 0.005
    dg = dual_grid(robot, scene, safe=True, margin=margin)
    want, refused = safe_oracle(robot, scene, dg, margin)
    assert want is not None and refused > 0            # diagonals between free states that verify_motion refuses
    for method in ("astar", "dijkstra"):
        res = plan_metric(robot, scene, method=method, safe=True, margin=margin)
        assert res.reached and res.cost == pytest.approx(want, abs=1e-9)
        assert res.edge_checks > 0
        check_path(robot, res, dg)


SAFE = [("cobra600", 208, 0.0), ("paper_scara", 207, 0.005)]


@pytest.mark.parametrize("robot_name, seed, margin", SAFE, ids=[f"{r}-{s}-m{m:g}" for r, s, m in SAFE])
def test_safe_paths_pass_verify_motion(robot_name, seed, margin):
    robot, scene = _scene(robot_name, seed, CELL)
    dg = _dual_grid(robot_name, seed, CELL, True, margin)
    for conn in (3, 1):
        res = plan_metric(robot, scene, connectivity=conn, safe=True, margin=margin)
        assert res.reached, res.reason                      # both are reached
        check_path(robot, res, dg)
        d = np.diff(res.waypoints, axis=0)
        for i in range(len(d)):
            if d[i, 3] == 0 and np.abs(d[i, :3]).sum() > 1:         # a diagonal: certified by verify_motion
                assert verify_motion(robot, scene, res.joints[i:i + 2], tolerance=TOL).clearance >= margin, i
            elif d[i, 3] == 0:                                      # a face move: the safe grid's edges
                k, (f, c, h) = res.waypoints[i, 3] - 1, res.waypoints[i, :3]
                mi = [tuple(m) for m in moves_of(1)].index(tuple(int(v) for v in d[i, :3]))
                assert dg.edges[k, mi, f, c, h]
        assert res.label.endswith(", safe)")
        if conn == 1:
            assert res.edge_checks == 0                              # the face moves are in the masks
        else:
            fill = plan(robot, scene, safe=True, margin=margin)      # its path is a path of this graph too
            assert res.edge_checks > 0 and res.cost <= cell_path_cost(fill) + 1e-9


def test_safe_start_without_the_margin_is_not_reached():
    robot, scene = _bundled("fig08_environment")
    start_cl = verify_motion(robot, scene, [scene.start]).clearance
    res = plan_metric(robot, scene, safe=True, margin=start_cl + 0.01)
    assert not res.reached and res.reason_code is Unreached.START_BELOW_MARGIN
    assert "start configuration keeps only" in res.reason
    assert res.waypoints.shape == (0, 4) and math.isnan(res.cost)


def test_unreachable_goals_give_the_plans_reasons():
    robot, scene = _bundled("fig08_environment")
    for goal, code in (((0.0, 0.66, 0.2), Unreached.GOAL_OUT_OF_REACH), ((-0.45, 0.0, 0.2), Unreached.GOAL_JOINT_LIMITS)):
        res, want = plan_metric(robot, scene, goal=goal), plan(robot, scene, goal=goal)
        assert not res.reached and res.reason_code is want.reason_code is code and res.reason == want.reason


def test_a_goal_in_the_start_cell(fig08):
    robot, scene, _ = fig08
    ws = dual_grid(robot, scene).workspace
    p = robot.fk(*scene.start)
    goal = tuple(float(v) for v in p + 0.4 * (ws.grid.to_point(*ws.start_cell) - p))
    res = plan_metric(robot, scene, goal=goal)
    assert res.reached and res.cost == 0.0 and res.iterations == 0 and len(res.waypoints) == 2
    check_path(robot, res, dual_grid(robot, scene, goal=goal))


# ---------------------------------------------------------------- results and errors
def test_results_are_read_only_and_pickle():
    robot, scene = _scene(*RANDOM[0], CELL)
    res = plan_metric(robot, scene)
    assert isinstance(res, MetricPlanResult)
    for name in ("waypoints", "joints", "points", "expanded", "free", "cross"):
        with pytest.raises(ValueError):
            getattr(res, name)[...] = 0
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.cost = 0.0
    with pytest.raises(TypeError):
        res.timings["search"] = 0.0
    assert pickle.loads(pickle.dumps(res)) == res


@pytest.mark.parametrize("kwargs, match", [
    (dict(method="bfs"), "method must be 'astar' or 'dijkstra'"),
    (dict(method=None), "method must be"),
    (dict(method="A*"), "method must be"),
    (dict(connectivity=6), r"connectivity must be 1 .* 2 .* or 3"),
    (dict(connectivity=26), r"connectivity must be 1 .* 2 .* or 3"),
    (dict(connectivity=0), r"connectivity must be 1"),
    (dict(connectivity=2.5), "connectivity must be an integer"),
    (dict(connectivity="3"), "connectivity must be an integer"),
    (dict(connectivity=True), "connectivity must be an integer"),
    (dict(costs="manhattan"), "costs must be 'euclidean' or 'unit'"),
    (dict(costs=1), "costs must be"),
    (dict(switch_cost=-1.0), "switch_cost must not be negative"),
    (dict(switch_cost=math.inf), "switch_cost must be a finite number"),
    (dict(switch_cost="1"), "switch_cost must be a number"),
    (dict(crossover_deg=95), "crossover_deg must lie in"),
    (dict(margin=0.01), "margin is kept only by the safe planner"),
    (dict(tolerance=1e-7), "below the smallest tolerance"),
    (dict(memory_limit=10**400), "memory_limit is too large"),
    (dict(memory_limit=10**6), "needs about .* MiB, over memory_limit"),
    (dict(memory_limit=0), "memory_limit must be positive"),
])
def test_bad_arguments_name_themselves(kwargs, match):
    robot, scene = _bundled("fig08_environment")
    with pytest.raises(ValueError, match=match):
        plan_metric(robot, scene, **kwargs)


@pytest.mark.parametrize("kwargs", [dict(connectivity=6), dict(method="bfs"), dict(costs="metres"),
                                    dict(memory_limit=10**400)], ids=lambda kw: next(iter(kw)))
def test_bad_choices_are_input_errors_not_overflows(kwargs):
    """An InputError (both a ValueError and a TypeError), raised before any grid is built."""
    robot, scene = _bundled("fig08_environment")
    with pytest.raises(InputError, match=next(iter(kwargs))):
        plan_metric(robot, scene, **kwargs)


@pytest.mark.parametrize("name, cell", [("fig08_environment", 0.06), ("fig15_elbow_change", 0.07)])
def test_block_verdicts_are_those_of_one_certify_segments_per_state(name, cell):
    """The safe search decides the moves out of a whole block of cells at once (issue 23); each
    verdict must be the one certify_segments gives for the moves of that state alone (the search
    before), the face moves the masks', never one across the θ1 seam: states drawn from every
    part of the grid, edge blocks (few cells, fewer moves) included."""
    from scara_lib.collision import certify_segments
    from scara_lib.planners.metric import _BlockMoves
    from scara_lib.search import flat
    scene = dataclasses.replace(load_scene(name), cell_size=cell, c1=None, c2=None)
    robot = load_robot(scene.robot)
    dg = dual_grid(robot, scene, safe=True)
    moves = moves_of(3)
    fg = flat(dg.graph(moves))
    blocks = _BlockMoves(robot, dg, moves, fg)
    states = np.argwhere(dg.free)
    near = states[dg.clearance[tuple(states.T)] < 0.03]            # where the certificates decide
    rng = np.random.default_rng(5)
    shape = np.array(dg.grid.shape)
    refused = compared = 0
    picks = np.concatenate([near[rng.choice(len(near), 40, replace=False)],
                            states[rng.choice(len(states), 20, replace=False)]])
    for k, f, c, h in picks:
        s = int(k) * fg.Pn + int(np.ravel_multi_index((f + 1, c + 1, h + 1), fg.padded))
        asked, want = [], []
        q_a = dg.configuration(int(k), int(f), int(c), int(h))
        for j, m in enumerate(moves):
            n = np.array([f, c, h]) + m
            if not ((n >= 0).all() and (n < shape).all() and dg.free[(k,) + tuple(n)]):
                continue
            asked.append(j)
            q_b = dg.configuration(int(k), *(int(v) for v in n))
            if j < 6:
                want.append(bool(dg.edges[k, j, f, c, h]))
            elif abs(q_b[0] - q_a[0]) > math.pi:
                want.append(False)
            else:
                want.append(bool(certify_segments(robot, scene, q_a, [q_b], margin=dg.margin, tolerance=dg.tolerance,
                                                  clearance_from=dg.clearance[k, f, c, h],
                                                  clearance_to=[dg.clearance[(k,) + tuple(n)]])[0]))
        verdicts = blocks(s)
        assert [verdicts[j] == 1 for j in asked] == want, (k, f, c, h)
        refused += want.count(False)
        compared += len(want)
    assert compared > 500 and refused > 10               # real verdicts both ways


# ---------------------------------------------------------------- a cut-off goal, level by level
def _random_graph(seed, shape=(7, 6, 5), p_free=0.55):
    from scara_lib.search import StateGraph, flat
    rng = np.random.default_rng(seed)
    free = rng.random((2,) + shape) < p_free
    free[0, 0, 0, 0] = True
    goals = np.zeros_like(free)
    g = tuple(rng.integers(0, s) for s in shape)
    goals[(slice(None),) + g] = True
    graph = StateGraph(free=free, moves=moves_of(3), start=(0, 0, 0, 0), goals=goals,
                       linked=rng.random(shape) < 0.3)
    return flat(graph)


def _bfs_oracle(fg, allowed):
    """The states a plain queue reaches from the start with ``allowed(s, j)`` (j = -1: the elbow change)."""
    from collections import deque
    seen, queue = {fg.start}, deque([fg.start])
    while queue:
        s = queue.popleft()
        nexts = [(s + int(o), j) for j, o in enumerate(fg.steps)]
        if fg.linked is not None and s != fg.start and fg.linked[s % fg.Pn]:
            nexts.append((s - fg.Pn if s >= fg.Pn else s + fg.Pn, -1))
        for n, j in nexts:
            if fg.allowed[n] and n not in seen and (j < 0 or allowed(s, j)):
                seen.add(n)
                queue.append(n)
    return seen


@pytest.mark.parametrize("seed", range(12))
def test_cut_off_and_component_against_a_plain_queue(seed):
    """_cut_off (both sides at once, every move between free states) is the plain queue's "no goal
    reached"; _component with a verdict per move (seeded, not symmetric) reaches the queue's states."""
    from scara_lib.planners.metric import _component, _cut_off
    fg = _random_graph(seed)
    every = _bfs_oracle(fg, lambda s, j: True)
    assert _cut_off(fg) == (not any(fg.goal[s] for s in every))
    rng = np.random.default_rng(100 + seed)
    verdict = rng.random((len(fg.steps), fg.allowed.size)) < 0.5
    want = _bfs_oracle(fg, lambda s, j: bool(verdict[j, s]))
    got = _component(fg, lambda src, j, n: verdict[j, src])
    if any(fg.goal[s] for s in want):
        assert got is None
    else:
        assert set(np.flatnonzero(got).tolist()) == want
    assert (_component(fg) is None) == (not _cut_off(fg))


def test_both_outcomes_occur_among_the_random_graphs():
    """The test above sees cut-off goals and reached ones (it can fail both ways)."""
    from scara_lib.planners.metric import _cut_off
    outcomes = {_cut_off(_random_graph(seed)) for seed in range(12)}
    assert outcomes == {True, False}


@pytest.mark.parametrize("name, cell, safe, connectivity",
                         [("unreachable_goal", 0.04, True, 3), ("unreachable_goal", 0.04, False, 3),
                          ("unreachable_goal", 0.04, True, 1), ("fig15_elbow_change", 0.08, False, 3)],
                         ids=["safe-26", "paper-26", "safe-6", "paper-seam-26"])
def test_a_cut_off_goal_expands_what_the_exhaustive_search_expands(name, cell, safe, connectivity):
    """A cut-off goal: the search is skipped for the level-by-level component (issue 23); the result
    is the heap search's own, run to exhaustion over the same graph and verdicts (fig15 at 8 cm in
    paper mode: diagonals across the θ1 seam refused, no masks)."""
    from scara_lib.planners.metric import _BlockMoves, diagonals_cross_seam
    from scara_lib.search import flat, heap_search
    scene = dataclasses.replace(load_scene(name), cell_size=cell, c1=None, c2=None)
    robot = load_robot(scene.robot)
    res = plan_metric(robot, scene, safe=safe, connectivity=connectivity)
    dg = dual_grid(robot, scene, safe=safe)
    moves = moves_of(connectivity)
    fg = flat(dg.graph(moves))
    lazy = _BlockMoves(robot, dg, moves, fg) if len(moves) > 6 else None
    if name == "fig15_elbow_change":
        assert dg.edges is None and diagonals_cross_seam(dg, moves)
    out = heap_search(fg, costs=np.ones(len(moves)), allowed=lazy)
    assert out.goal_state is None and not res.reached
    assert res.reason_code is (dg.problem[0] if dg.problem is not None else Unreached.CUT_OFF)
    assert res.n_expanded == out.n_expanded and res.n_reached == out.n_reached
    np.testing.assert_array_equal(res.expanded, fg.inner(out.closed))
    assert res.n_expanded > 500
