"""scara_lib.search: Dijkstra / A* on the dual grid against an independent heap Dijkstra, plan(), verify_motion."""
import functools
import heapq
import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from scara_lib import Box, load_robot, load_scene, plan, verify_motion
from scara_lib.search import MOVES_26, certify_segments, dual_grid, moves_of, plan_metric

from test_planner import random_scene

SCENES = sorted(p.stem for p in (Path(__file__).resolve().parents[1] / "data" / "scenes").glob("*.json"))
TOL = 5e-4
# (robot, seed, cell): small grids (about 12 x 12 x 4 cells)
RANDOM = [("cobra600", s, 0.11) for s in (3, 7, 19)] + [("paper_scara", s, 0.12) for s in (5, 32, 40)]


@functools.lru_cache(maxsize=None)
def _scene(robot_name, seed, cell):
    return random_scene(robot_name, seed, cell)


@functools.lru_cache(maxsize=None)
def _bundled(name):
    scene = load_scene(name)
    return load_robot(scene.robot), scene


# ---------------------------------------------------------------- the independent oracle
def oracle_dijkstra(free, cross, start_state, goal_cell, relation, dz, connectivity, unit=False, switch_cost=0.0):
    """Plain heap Dijkstra over (k, f, c, h) with dicts, written from the problem statement:
    moves to the free neighbours of the 3x3x3 block (or the 6 faces) in the same matrix, costing
    the distance between the cell centres (or 1); an elbow change at a cell where ``cross`` holds
    and both elbows are free, not out of the start state.  Returns the optimal cost (or None)."""
    K, F, C, H = free.shape
    offsets = [m for m in itertools.product((-1, 0, 1), repeat=3) if any(m)]
    if connectivity == 6:
        offsets = [m for m in offsets if sum(abs(v) for v in m) == 1]
    cr = cross if cross.ndim == 3 else np.repeat(cross[:, :, None], H, axis=2)
    best = {start_state: 0.0}
    heap = [(0.0, start_state)]
    done = set()
    while heap:
        g, s = heapq.heappop(heap)
        if s in done:
            continue
        done.add(s)
        k, f, c, h = s
        if (f, c, h) == tuple(goal_cell):
            return g
        nbrs = []
        for df, dc, dh in offsets:
            n = (k, f + df, c + dc, h + dh)
            if 0 <= n[1] < F and 0 <= n[2] < C and 0 <= n[3] < H and free[n]:
                step = 1.0 if unit else math.sqrt((df * df + dc * dc) * relation ** 2 + dh * dh * dz ** 2)
                nbrs.append((n, step))
        if s != start_state and cr[f, c, h] and free[0, f, c, h] and free[1, f, c, h]:
            nbrs.append(((1 - k, f, c, h), switch_cost))
        for n, step in nbrs:
            if n not in done and g + step < best.get(n, math.inf):
                best[n] = g + step
                heapq.heappush(heap, (g + step, n))
    return None


def _oracle_for(robot, scene, connectivity, unit=False, switch_cost=0.0):
    dg = dual_grid(robot, scene)
    ws = dg.workspace
    s0 = (ws.start_elbow.index,) + tuple(int(v) for v in ws.start_cell)
    return oracle_dijkstra(np.asarray(dg.free), np.asarray(dg.cross), s0, tuple(int(v) for v in ws.goal_cell),
                           ws.grid.relation, ws.grid.dz, connectivity, unit, switch_cost)


@pytest.mark.parametrize("case", RANDOM, ids=lambda c: f"{c[0]}-{c[1]}")
@pytest.mark.parametrize("connectivity", [26, 6])
def test_astar_and_dijkstra_match_the_oracle(case, connectivity):
    robot, scene = _scene(*case)
    want = _oracle_for(robot, scene, connectivity)
    for method in ("astar", "dijkstra"):
        res = plan_metric(robot, scene, method=method, connectivity=connectivity)
        assert res.reached == (want is not None), (method, res.summary())
        if want is not None:
            assert res.cost == pytest.approx(want, abs=1e-9), method
            assert res.cost == pytest.approx(_path_cost(res), abs=1e-12)


def test_the_random_cases_are_not_trivial():
    """The oracle comparison must see long paths and elbow changes, or it proves little."""
    res = [plan_metric(*_scene(*c), connectivity=26) for c in RANDOM]
    assert sum(r.reached for r in res) >= 5 and not all(r.reached for r in res)
    assert max(r.iterations or 0 for r in res) >= 8
    assert sum(r.switches > 0 for r in res) >= 1, [r.switches for r in res]


def test_switch_cost_is_paid_per_switch():
    """With a positive switch cost the oracle (which pays it too) still agrees."""
    for case in RANDOM:
        robot, scene = _scene(*case)
        free_cost = plan_metric(robot, scene)
        if not free_cost.reached or free_cost.switches == 0:
            continue
        res = plan_metric(robot, scene, switch_cost=0.5)
        assert res.cost == pytest.approx(_oracle_for(robot, scene, 26, switch_cost=0.5), abs=1e-9)
        assert res.cost >= free_cost.cost - 1e-12 and res.switches <= free_cost.switches
        break
    else:
        pytest.fail("no random case with an elbow change")


def _path_cost(res):
    """The cost of res's path recomputed from its cells."""
    g = res.grid
    d = np.diff(res.cells, axis=0)
    same = d[:, 3] == 0
    if res.costs == "unit":
        steps = np.where(same, 1.0, res.switch_cost)
    else:
        steps = np.where(same, np.sqrt((d[:, 0] ** 2 + d[:, 1] ** 2) * g.relation ** 2 + d[:, 2] ** 2 * g.dz ** 2),
                         res.switch_cost)
    return float(steps.sum())


# ---------------------------------------------------------------- A* expands fewer states
@pytest.mark.parametrize("case", RANDOM, ids=lambda c: f"{c[0]}-{c[1]}")
def test_astar_expands_no_more_than_dijkstra(case):
    robot, scene = _scene(*case)
    for conn, costs in ((26, "euclidean"), (6, "euclidean"), (6, "unit")):
        a = plan_metric(robot, scene, method="astar", connectivity=conn, costs=costs)
        d = plan_metric(robot, scene, method="dijkstra", connectivity=conn, costs=costs)
        assert a.n_expanded <= d.n_expanded, (conn, costs)
        assert a.n_expanded == int(a.expanded.sum()) and d.n_expanded == int(d.expanded.sum())
        if a.reached:
            assert a.cost == pytest.approx(d.cost, abs=1e-9)


@pytest.mark.parametrize("name", ["fig08_environment", "fig14_path_a", "paper_fig08", "fig14_path_b"])
def test_astar_expands_far_fewer_on_the_bundled_scenes(name, capsys):
    robot, scene = _bundled(name)
    a = plan_metric(robot, scene)
    d = plan_metric(robot, scene, method="dijkstra")
    fill = plan(robot, scene)
    with capsys.disabled():
        print(f"\n{name}: flood fill reached {fill.n_reached} states, Dijkstra expanded {d.n_expanded}, "
              f"A* {a.n_expanded} ({a.n_expanded / d.n_expanded:.1%}); cost {a.cost:.3f} m in {a.iterations} moves "
              f"vs the fill's {fill.iterations} moves, {fill.path_length:.3f} m")
    assert a.reached and d.reached and a.cost == pytest.approx(d.cost, abs=1e-9)
    assert a.n_expanded < 0.5 * d.n_expanded
    # 26 neighbours cut corners: never longer than the fill's 6-connected path through cell centres
    assert a.cost <= fill.iterations * max(fill.grid.relation, fill.grid.dz) + 1e-9


# ---------------------------------------------------------------- the paper's fill is the 6-connected unit case
@pytest.mark.parametrize("name", SCENES)
def test_six_connected_unit_costs_give_plans_iterations(name):
    robot, scene = _bundled(name)
    want = plan(robot, scene)
    for method in ("astar", "dijkstra"):
        res = plan_metric(robot, scene, method=method, connectivity=6, costs="unit")
        assert res.reached == want.reached
        if want.reached:
            assert res.iterations == want.iterations == len(res.cells) - 1 - res.switches
            assert res.cost == want.iterations
            # among the shortest paths both prefer the fewest elbow changes
            assert res.switches == want.switches
        else:
            assert res.reason == want.reason
            # a fill that fails expands every reachable state, as the flood fill does
            assert res.n_expanded == res.n_reached == want.n_reached


@pytest.mark.parametrize("case", RANDOM[::2], ids=lambda c: f"{c[0]}-{c[1]}")
def test_six_connected_unit_costs_give_plans_iterations_on_random_scenes(case):
    robot, scene = _scene(*case)
    for safe in (False, True):
        want = plan(robot, scene, safe=safe)
        res = plan_metric(robot, scene, connectivity=6, costs="unit", safe=safe)
        assert res.reached == want.reached
        if want.reached:
            assert (res.iterations, res.switches) == (want.iterations, want.switches)


def test_dual_grid_builds_plans_masks():
    for name in ("fig15_elbow_change", "cobra600_elbow_ring"):
        robot, scene = _bundled(name)
        for safe in (False, True):
            dg, p = dual_grid(robot, scene, safe=safe), plan(robot, scene, safe=safe)
            np.testing.assert_array_equal(dg.free, p.free)
            np.testing.assert_array_equal(dg.cross, p.cross)
            assert (dg.edges is None) == (not safe)


# ---------------------------------------------------------------- paths by their properties
def _check_path(res, robot, scene):
    ws, cells = res.workspace, res.cells
    assert cells.dtype.kind == "i" and cells.shape[1] == 4
    np.testing.assert_array_equal(cells[0], [*ws.start_cell, ws.start_elbow.value])
    np.testing.assert_array_equal(cells[-1, :3], ws.goal_cell)
    assert np.all((cells[:, :3] >= 0) & (cells[:, :3] < np.array(ws.grid.shape)))
    assert np.all(res.free[cells[:, 3] - 1, cells[:, 0], cells[:, 1], cells[:, 2]])
    np.testing.assert_allclose(res.joints[0], ws.start_q)
    np.testing.assert_allclose(res.points, robot.fk(*res.joints.T))
    cross = res.cross if res.cross.ndim == 3 else np.repeat(res.cross[:, :, None], ws.grid.shape[2], axis=2)
    d = np.diff(cells, axis=0)
    move = d[:, 3] == 0
    step = np.abs(d[move, :3])
    assert np.all(step.max(axis=1) == 1)
    if res.connectivity == 6:
        assert np.all(step.sum(axis=1) == 1)
    sw = np.flatnonzero(~move)
    assert np.all(np.abs(d[sw, :3]).sum(axis=1) == 0) and np.all(np.abs(d[sw, 3]) == 1)
    for i in sw:
        f, c, h = cells[i, :3]
        assert i > 0 and cross[f, c, h] and res.free[:, f, c, h].all()
    assert res.switches == sw.size and res.iterations == int(move.sum())
    assert len({tuple(r) for r in cells}) == len(cells)                       # no state twice
    assert res.cost == pytest.approx(_path_cost(res), abs=1e-12)


@pytest.mark.parametrize("case", RANDOM, ids=lambda c: f"{c[0]}-{c[1]}")
def test_paths_have_the_right_properties(case):
    robot, scene = _scene(*case)
    for conn in (26, 6):
        res = plan_metric(robot, scene, connectivity=conn)
        if res.reached:
            _check_path(res, robot, scene)
            assert res.motion is not None and res.clearance == res.motion.clearance


def test_bundled_paths_have_the_right_properties():
    for name in ("fig15_elbow_change", "fig14_path_b"):
        robot, scene = _bundled(name)
        res = plan_metric(robot, scene)
        _check_path(res, robot, scene)
    assert res.summary().startswith("A* (26-connected, euclidean costs): reached in")


# ---------------------------------------------------------------- safe mode
SAFE = [("cobra600", 3, 0.11, 0.0), ("cobra600", 11, 0.11, 0.01), ("paper_scara", 21, 0.12, 0.0),
        ("paper_scara", 40, 0.12, 0.005)]


@pytest.mark.parametrize("case", SAFE, ids=lambda c: f"{c[0]}-{c[1]}-m{c[3]:g}")
def test_safe_paths_pass_verify_motion(case):
    robot, scene = _scene(*case[:3])
    margin = case[3]
    dg = dual_grid(robot, scene, safe=True, margin=margin)
    for conn in (26, 6):
        res = plan_metric(robot, scene, connectivity=conn, safe=True, margin=margin)
        if not res.reached:
            assert not plan(robot, scene, safe=True, margin=margin).reached
            continue
        _check_path(res, robot, scene)
        check = verify_motion(robot, scene, res.joints, tolerance=TOL)
        assert res.clearance >= margin and check.within_limits
        # the masks certified the face moves and swings: verify's bound is within tol/2 of the truth
        assert check.clearance >= margin - TOL / 2
        d = np.diff(res.cells, axis=0)
        for i in range(len(d)):
            if d[i, 3] == 0 and np.abs(d[i, :3]).sum() > 1:             # a diagonal: certified by verify_motion
                seg = verify_motion(robot, scene, res.joints[i:i + 2], tolerance=TOL)
                assert seg.clearance >= margin, i
                assert check.segment_clearance[i] >= margin
            elif d[i, 3] == 0:                                              # a face move: plan's safe edges
                k, (f, c, h) = res.cells[i, 3] - 1, res.cells[i, :3]
                mi = int(np.flatnonzero((moves_of(6) == d[i, :3]).all(axis=1))[0])
                assert dg.edges[k, mi, f, c, h]


def safe_oracle(robot, scene, dg, margin):
    """Heap Dijkstra of the safe 26-connected graph, written from its definition: face moves and
    swings as the safe masks (plan(safe=True)'s graph) allow them, a diagonal move when
    verify_motion of its two configurations (the start's own out of the start) keeps the margin.
    Returns (cost or None, diagonals refused)."""
    ws, ik = dg.workspace, dg.ik
    F, C, H = ws.grid.shape
    rel, dz = ws.grid.relation, ws.grid.dz
    s0 = (ws.start_elbow.index,) + tuple(int(v) for v in ws.start_cell)
    faces = [tuple(m) for m in moves_of(6)]
    q = lambda s: ws.start_q if s == s0 else (ik.theta1[s[0], s[1], s[2]], ik.theta2[s[0], s[1], s[2]], ik.d[s[3]])
    best, heap, done, refused = {s0: 0.0}, [(0.0, s0)], set(), 0
    while heap:
        g, s = heapq.heappop(heap)
        if s in done:
            continue
        done.add(s)
        k, f, c, h = s
        if (f, c, h) == tuple(ws.goal_cell):
            return g, refused
        for m in itertools.product((-1, 0, 1), repeat=3):
            n = (k, f + m[0], c + m[1], h + m[2])
            if not any(m) or n in done or not (0 <= n[1] < F and 0 <= n[2] < C and 0 <= n[3] < H) or not dg.free[n]:
                continue
            step = math.sqrt((m[0] ** 2 + m[1] ** 2) * rel ** 2 + m[2] ** 2 * dz ** 2)
            if g + step >= best.get(n, math.inf):
                continue
            if m in faces:
                ok = dg.edges[(k, faces.index(m), f, c, h)]
            else:
                ok = verify_motion(robot, scene, [q(s), q(n)], tolerance=TOL).clearance >= margin
                refused += not ok
            if ok:
                best[n] = g + step
                heapq.heappush(heap, (g + step, n))
        n = (1 - k, f, c, h)
        if s != s0 and dg.cross[f, c, h] and dg.free[n] and n not in done and g < best.get(n, math.inf):
            best[n] = g
            heapq.heappush(heap, (g, n))
    return None, refused


@pytest.mark.parametrize("case", [("paper_scara", 21, 0.09, 0.0), ("paper_scara", 40, 0.09, 0.005)],
                         ids=lambda c: f"{c[0]}-{c[1]}")
def test_safe_search_matches_the_safe_oracle(case):
    robot, scene = _scene(*case[:3])
    margin = case[3]
    dg = dual_grid(robot, scene, safe=True, margin=margin)
    want, refused = safe_oracle(robot, scene, dg, margin)
    assert refused > 0                       # diagonals with both ends free that verify_motion refuses
    for method in ("astar", "dijkstra"):
        res = plan_metric(robot, scene, method=method, safe=True, margin=margin)
        assert res.reached == (want is not None)
        if want is not None:
            assert res.cost == pytest.approx(want, abs=1e-9)


def test_certify_segments_is_verify_motions_verdict():
    """Random straight motions near a box, some within the tolerance of the margin."""
    robot = load_robot("cobra600")
    boxes = [Box((0.30, -0.06, 0.0), (0.42, 0.10, 0.22), "A"), Box((-0.2, 0.35, 0.0), (-0.1, 0.45, 0.5), "B")]
    rng = np.random.default_rng(5)
    lim = np.array([robot.theta1_limits, robot.theta2_limits, robot.d_limits])
    while True:                                   # a start 1-8 cm from the boxes
        q_a = rng.uniform(lim[:, 0], lim[:, 1])
        if 0.01 < verify_motion(robot, boxes, [q_a]).clearance < 0.08:
            break
    q_b = q_a + rng.normal(0, [0.4, 0.4, 0.05], (60, 3))
    q_b = np.clip(q_b, lim[:, 0], lim[:, 1])
    exact = np.array([verify_motion(robot, boxes, [q_a, qb], tolerance=TOL).clearance for qb in q_b])
    for margin in (0.0, 0.01, float(np.median(exact)), float(exact[3]) + 1e-5):
        got = certify_segments(robot, boxes, q_a, q_b, margin=margin, tolerance=TOL)
        np.testing.assert_array_equal(got, exact >= margin)
        cl = verify_motion(robot, boxes, np.vstack([q_a, q_b]), tolerance=TOL).waypoint_clearance
        got2 = certify_segments(robot, boxes, q_a, q_b, margin=margin, tolerance=TOL, clearance_from=cl[0],
                                clearance_to=cl[1:])
        np.testing.assert_array_equal(got2, exact >= margin)
    assert 0 < np.count_nonzero(exact >= 0.01) < len(exact)


def test_safe_bundled_astar_passes_verify_motion(capsys):
    robot, scene = _bundled("fig08_environment")
    res = plan_metric(robot, scene, safe=True)
    six = plan_metric(robot, scene, safe=True, connectivity=6, method="dijkstra")
    with capsys.disabled():
        print(f"\nsafe fig08: A* 26 {res.n_expanded} expanded, {res.edge_checks} diagonal checks, "
              f"{res.timings['search']:.2f} s; Dijkstra 6 {six.n_expanded} expanded, {six.timings['search']:.2f} s")
    check = verify_motion(robot, scene, res.joints)
    assert res.reached and check.safe and check.clearance >= -TOL / 2
    assert res.cost <= six.cost + 1e-12


def test_safe_start_without_margin_is_not_reached():
    robot, scene = _bundled("fig08_environment")
    start_cl = verify_motion(robot, scene, [scene.start]).clearance
    res = plan_metric(robot, scene, safe=True, margin=start_cl + 0.01)
    assert not res.reached and "start configuration keeps only" in res.reason
    assert res.cells.shape == (0, 4) and math.isnan(res.cost)


# ---------------------------------------------------------------- results and errors
def test_results_are_read_only():
    robot, scene = _scene(*RANDOM[0])
    res = plan_metric(robot, scene)
    for name in ("cells", "joints", "points", "expanded", "free", "cross"):
        with pytest.raises(ValueError):
            getattr(res, name)[...] = 0
    with pytest.raises(Exception):
        res.cost = 0.0
    with pytest.raises(TypeError):
        res.timings["search"] = 0.0


def test_moves_26():
    assert MOVES_26.shape == (26, 3) and len({tuple(m) for m in MOVES_26}) == 26
    assert not MOVES_26.flags.writeable and np.all(np.abs(MOVES_26).max(axis=1) == 1)


@pytest.mark.parametrize("kwargs, match", [
    (dict(method="bfs"), "method must be 'astar' or 'dijkstra'"),
    (dict(method=None), "method must be"),
    (dict(method="A*"), "method must be"),
    (dict(connectivity=8), "connectivity must be 6"),
    (dict(connectivity=6.5), "connectivity must be an integer"),
    (dict(connectivity="26"), "connectivity must be an integer"),
    (dict(connectivity=True), "connectivity must be an integer"),
    (dict(costs="manhattan"), "costs must be 'euclidean' or 'unit'"),
    (dict(costs=1), "costs must be"),
    (dict(switch_cost=-1.0), "switch_cost must not be negative"),
    (dict(switch_cost="0"), "switch_cost must be a number"),
    (dict(switch_cost=math.nan), "switch_cost must be a finite number"),
    (dict(margin=0.01), "margin is kept only by the safe planner"),
    (dict(safe=1), "safe must be True or False"),
    (dict(tolerance=0.0), "tolerance must be positive"),
    (dict(goal=(5.0, 0.0, 0.0)), "goal: point"),
    (dict(goal="abc"), "goal must be three finite numbers"),
    (dict(start=(0.0, 0.0, 1.0)), "outside the joint limits"),
    (dict(memory_limit=1000), "over the limit"),
])
def test_bad_inputs_are_clear_errors(kwargs, match):
    robot, scene = _bundled("fig08_environment")
    with pytest.raises(ValueError, match=match):
        plan_metric(robot, scene, **kwargs)


def test_bad_robot_scene_and_mismatch():
    robot, scene = _bundled("fig08_environment")
    with pytest.raises(ValueError, match="robot must be a Scara"):
        plan_metric("cobra600", scene)
    with pytest.raises(ValueError, match="scene must be a Scene"):
        plan_metric(robot, "fig08_environment")
    other = load_robot("paper_scara")
    with pytest.raises(ValueError, match="allow_robot_mismatch=True"):
        plan_metric(other, scene)
    with pytest.raises(ValueError) as err:                    # allowed: the next check speaks (the arm is longer)
        plan_metric(other, scene, allow_robot_mismatch=True)
    assert "allow_robot_mismatch" not in str(err.value) and "cut the arm off" in str(err.value)


def test_start_in_collision_is_the_plan_error():
    robot, scene = _bundled("fig08_environment")
    with pytest.raises(ValueError) as want:
        plan(robot, scene, start=(0.4, 1.5, 0.2))
    with pytest.raises(ValueError) as got:
        plan_metric(robot, scene, start=(0.4, 1.5, 0.2))
    assert str(got.value) == str(want.value) and "inside an obstacle" in str(got.value)


def test_memory_limit_counts_the_search():
    robot, scene = _bundled("fig08_environment")
    n = dual_grid(robot, scene).grid.n_cells
    plan(robot, scene, memory_limit=n * 100)                 # enough for the fill ...
    with pytest.raises(ValueError, match="over the limit"):
        plan_metric(robot, scene, memory_limit=n * 100)      # ... not for the search's arrays
