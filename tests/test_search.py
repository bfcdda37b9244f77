"""scara_lib.search: the robot-free kernels (StateGraph, fill_levels, walk_back, heap_search).

Every search is checked against an oracle written from the problem statement in
``tests/helpers.py``: ``bfs_levels`` (a plain deque BFS) for one layer,
``two_matrix_dijkstra`` (a dict-and-heap Dijkstra on (cost, switches)) for the
paper's two linked matrices (Steps 3, 5 and 7).  The graphs are seeded random
grids: small enough to run in milliseconds, varied enough (walls, one-way moves,
sparse links) that the paths turn, switch layer and sometimes cannot reach.
"""
import itertools
import math

import numpy as np
import pytest

from helpers import FACE_MOVES, bfs_levels, two_matrix_dijkstra

from scara_lib import InputError
from scara_lib.search import StateGraph, fill_levels, flat, heap_search, path_of, walk_back

MOVES_2D = np.array([[1, 0], [-1, 0], [0, 1], [0, -1]])
MOVES_2D_8 = np.array([m for m in itertools.product((-1, 0, 1), repeat=2) if any(m)])
MOVES_3D = np.array(FACE_MOVES)
MOVES_3D_26 = np.array([m for m in itertools.product((-1, 0, 1), repeat=3) if any(m)])


def _goals(shape, *states):
    g = np.zeros(shape, dtype=bool)
    for s in states:
        g[tuple(s)] = True
    return g


def _graph_1d_line():
    """The doctest's line: layer 0 blocked at j = 2, linked at j = 1 and 3, goal (0, 0, 4)."""
    free = np.ones((2, 1, 5), bool)
    free[0, 0, 2] = False
    linked = np.zeros((1, 5), bool)
    linked[0, 1] = linked[0, 3] = True
    return StateGraph(free=free, moves=MOVES_2D, start=(0, 0, 0), goals=_goals(free.shape, (0, 0, 4)),
                      linked=linked)


# ---------------------------------------------------------------- StateGraph validation
def _ok_kwargs():
    free = np.ones((2, 3, 4), bool)
    return dict(free=free, moves=MOVES_2D, start=(0, 0, 0), goals=np.zeros_like(free),
                edges=np.ones((2, 4, 3, 4), bool), linked=np.ones((3, 4), bool))


BAD_GRAPHS = {
    "free-not-bool": (dict(free=np.ones((2, 3, 4), int)), "free"),
    "free-a-list": (dict(free=[[[True]]]), "free"),
    "free-1d": (dict(free=np.ones(4, bool)), "free"),
    "moves-float": (dict(moves=MOVES_2D.astype(float)), "moves"),
    "moves-wrong-width": (dict(moves=MOVES_3D), "moves"),
    "moves-1d": (dict(moves=np.array([1, -1])), "moves"),
    "goals-wrong-shape": (dict(goals=np.zeros((2, 4, 3), bool)), "goals"),
    "goals-not-bool": (dict(goals=np.zeros((2, 3, 4), np.uint8)), "goals"),
    "start-too-short": (dict(start=(0, 0)), "start"),
    "start-outside": (dict(start=(0, 3, 0)), "start"),
    "start-negative": (dict(start=(0, -1, 0)), "start"),
    "start-layer-outside": (dict(start=(2, 0, 0)), "start"),
    "start-fractional": (dict(start=(0, 1.5, 0)), "start"),
    "start-a-string": (dict(start="000"), "start"),
    "edges-wrong-shape": (dict(edges=np.ones((2, 6, 3, 4), bool)), "edges"),
    "edges-not-bool": (dict(edges=np.ones((2, 4, 3, 4), int)), "edges"),
    "linked-wrong-shape": (dict(linked=np.ones((4, 3), bool)), "linked"),
    "linked-not-bool": (dict(linked=np.ones((3, 4), int)), "linked"),
    "linked-with-one-layer": (dict(free=np.ones((1, 3, 4), bool), goals=np.zeros((1, 3, 4), bool),
                                   edges=None), "linked"),
}


@pytest.mark.parametrize("name", list(BAD_GRAPHS))
def test_state_graph_refuses_bad_fields_with_a_clear_error(name):
    change, field = BAD_GRAPHS[name]
    with pytest.raises(InputError, match=field):
        StateGraph(**{**_ok_kwargs(), **change})


def test_state_graph_accepts_the_good_fields():
    g = StateGraph(**_ok_kwargs())
    assert g.layers == 2 and g.shape == (3, 4)
    assert g.start == (0, 0, 0) and all(type(v) is int for v in g.start)
    # numpy integers and a list for start are fine
    g = StateGraph(**{**_ok_kwargs(), "start": [np.int64(1), 2, np.int32(3)]})
    assert g.start == (1, 2, 3)


# ---------------------------------------------------------------- one layer: fill_levels == BFS
def _one_layer_case(seed, shape, moves, with_edges):
    rng = np.random.default_rng(seed)
    free = rng.random(shape) < rng.uniform(0.55, 0.85)
    start = tuple(int(rng.integers(n)) for n in shape)
    free[start] = True
    cells = np.argwhere(free)
    goal = tuple(int(v) for v in cells[rng.integers(len(cells))]) if seed % 4 else None   # every 4th: no goal
    edges = rng.random((len(moves),) + shape) < 0.75 if with_edges else None
    return free, start, goal, edges


ONE_LAYER = ([("2d-4", s, (9, 11), MOVES_2D) for s in range(8)]
             + [("2d-8", s, (8, 9), MOVES_2D_8) for s in range(4)]
             + [("3d-6", s, (6, 5, 4), MOVES_3D) for s in range(8)]
             + [("3d-26", s, (5, 4, 4), MOVES_3D_26) for s in range(4)])


@pytest.mark.parametrize("with_edges", [False, True], ids=["no-edges", "edges"])
@pytest.mark.parametrize("kind, seed, shape, moves", ONE_LAYER, ids=[f"{c[0]}-seed{c[1]}" for c in ONE_LAYER])
def test_fill_levels_equals_a_plain_bfs(kind, seed, shape, moves, with_edges):
    free, start, goal, edges = _one_layer_case(seed, shape, moves, with_edges)
    want = bfs_levels(free, start, [tuple(m) for m in moves], goal=goal, edges=edges)
    goals = _goals((1,) + shape, *([(0,) + goal] if goal else []))
    g = StateGraph(free=free[None], moves=moves, start=(0,) + start, goals=goals,
                   edges=None if edges is None else edges[None])
    lv = fill_levels(g)
    got = {tuple(int(v) for v in idx[1:]): int(lv.dist[tuple(idx)]) for idx in np.argwhere(lv.dist >= 0)}
    assert got == want
    assert lv.n_reached == len(want)
    assert lv.n_levels == max(want.values()) + 1
    if goal is not None and goal in want:
        assert lv.reached_at == want[goal]
    else:
        assert lv.reached_at is None
    assert lv.dist.dtype == np.int32 and lv.dist.shape == (1,) + shape
    assert not lv.dist.flags.writeable
    if lv.reached_at is not None:
        # one layer: the walk back is a shortest path by allowed moves (Step 5)
        path = walk_back(g, lv)
        assert len(path) - 1 == lv.reached_at
        one = None if edges is None else edges[None]
        assert _check_path(path, free[None], np.zeros(shape, bool), (0,) + start, {(0,) + goal}, one, moves) == 0


def test_the_one_layer_cases_are_not_trivial():
    """The BFS comparison must meet long fills, unreached goals and cut-off states."""
    reached, depth, cut = 0, 0, 0
    for kind, seed, shape, moves in ONE_LAYER:
        free, start, goal, edges = _one_layer_case(seed, shape, moves, True)
        want = bfs_levels(free, start, [tuple(m) for m in moves], goal=goal, edges=edges)
        reached += goal is not None and goal in want
        depth = max(depth, max(want.values()))
        cut += int(free.sum()) > len(want)
    assert reached >= 8 and depth >= 10 and cut >= 5, (reached, depth, cut)


# ---------------------------------------------------------------- two linked layers
def _two_layer_case(seed, shape=(6, 7, 3), with_edges=False):
    """A seeded two-matrix problem: each layer with its own walls, a sparse crossover band."""
    rng = np.random.default_rng(1000 + seed)
    free = rng.random((2,) + shape) < rng.uniform(0.5, 0.8)
    cross = rng.random(shape) < rng.uniform(0.1, 0.4)
    start = (int(rng.integers(2)),) + tuple(int(rng.integers(n)) for n in shape)
    free[start] = True
    cells = np.argwhere(free)
    goals = [tuple(int(v) for v in cells[i]) for i in rng.choice(len(cells), size=int(rng.integers(1, 4)))]
    edges = rng.random((2, 6) + shape) < 0.8 if with_edges else None
    return free, cross, start, goals, edges


def _graph(free, cross, start, goals, edges, moves=MOVES_3D):
    return StateGraph(free=free, moves=moves, start=start, goals=_goals(free.shape, *goals), edges=edges,
                      linked=cross)


def _check_path(path, free, cross, start, goals, edges, moves=MOVES_3D):
    """The properties every walk back must have; returns the number of layer switches."""
    path = np.asarray(path)
    assert path.ndim == 2 and path.shape[1] == free.ndim and path.dtype.kind == "i"
    assert tuple(path[0]) == tuple(start)
    assert tuple(path[-1]) in set(goals)
    switches = 0
    for a, b in zip(path[:-1], path[1:]):
        a, b = tuple(int(v) for v in a), tuple(int(v) for v in b)
        assert free[b], f"{b} is not free"
        if a[0] != b[0]:
            assert a[1:] == b[1:], f"a layer change must keep the cell: {a} -> {b}"
            assert cross[a[1:]] and free[a] and free[b], f"layer change at {a[1:]}, which is not linked"
            switches += 1
        else:
            step = tuple(y - x for x, y in zip(a[1:], b[1:]))
            j = [tuple(m) for m in moves].index(step)          # raises if not one of the moves
            assert edges is None or edges[(a[0], j) + a[1:]], f"move {step} out of {a} is not allowed"
    return switches


TWO_LAYER = [(s, e) for s in range(16) for e in (False, True)]


@pytest.mark.parametrize("seed, with_edges", TWO_LAYER,
                         ids=[f"seed{s}-{'edges' if e else 'free-moves'}" for s, e in TWO_LAYER])
def test_two_layer_fill_and_walk_back_equal_the_brute_force(seed, with_edges):
    free, cross, start, goals, edges = _two_layer_case(seed, with_edges=with_edges)
    real_goals = {g for g in goals if free[g]}
    want = two_matrix_dijkstra(free, cross, start, real_goals, edges=edges)
    g = _graph(free, cross, start, goals, edges)
    lv = fill_levels(g)
    if want is None:
        assert lv.reached_at is None
        with pytest.raises(ValueError, match="not reached"):
            walk_back(g, lv)
        return
    cost, fewest = want
    assert lv.reached_at == int(cost)
    path = walk_back(g, lv)
    switches = _check_path(path, free, cross, start, real_goals, edges)
    assert len(path) - 1 == lv.reached_at + switches
    assert switches == fewest, "walk_back must take the fewest layer changes among the shortest paths"
    # the walk goes down one level per move and stays on its level across a switch
    d = [int(lv.dist[tuple(s)]) for s in path]
    for (a, b), (da, db) in zip(zip(path[:-1], path[1:]), zip(d[:-1], d[1:])):
        assert db == da + (0 if a[0] != b[0] else 1)


def test_two_layer_levels_equal_the_brute_force_state_by_state():
    """Without goals the fill numbers every reachable state: each one's level is its
    unit-cost distance (switches free) from the start."""
    for seed in range(6):
        free, cross, start, _, edges = _two_layer_case(seed, with_edges=bool(seed % 2))
        lv = fill_levels(_graph(free, cross, start, [], edges))
        assert lv.reached_at is None
        states = [tuple(int(v) for v in s) for s in np.argwhere(free)]
        for st in states[:: max(1, len(states) // 40)]:            # 40 states per case
            want = two_matrix_dijkstra(free, cross, start, {st}, edges=edges)
            assert int(lv.dist[st]) == (-1 if want is None else int(want[0])), (seed, st)


def test_the_two_layer_cases_are_not_trivial():
    """The comparison must see paths that switch layers (more than once), and goals cut off."""
    sw, unreached, long = [], 0, 0
    for seed, with_edges in TWO_LAYER:
        free, cross, start, goals, edges = _two_layer_case(seed, with_edges=with_edges)
        want = two_matrix_dijkstra(free, cross, start, {g for g in goals if free[g]}, edges=edges)
        if want is None:
            unreached += 1
        else:
            sw.append(want[1])
            long += want[0] >= 6
    assert unreached >= 1 and long >= 8, (unreached, long)
    assert sum(s >= 1 for s in sw) >= 6 and max(sw) >= 2, sw


def test_walk_back_prefers_a_move_to_a_switch_on_the_doctest_line():
    g = _graph_1d_line()
    lv = fill_levels(g)
    assert lv.reached_at == 4
    assert walk_back(g, lv).tolist() == [[0, 0, 0], [0, 0, 1], [1, 0, 1], [1, 0, 2], [1, 0, 3], [0, 0, 3],
                                         [0, 0, 4]]
    # the partner is reached at the same level (Steps 3 and 5), a blocked state never
    assert lv.dist.tolist() == [[[0, 1, -1, 3, 4]], [[2, 1, 2, 3, 4]]]


# ---------------------------------------------------------------- heap_search: Dijkstra and A*
def _manhattan_heuristic(fg, goal_cells, costs):
    """A consistent H on the padded cells: sum over the axes of |Δ| times the cheaper of the
    two face moves along that axis, the smallest over the goal cells."""
    idx = np.indices(fg.padded).reshape(len(fg.padded), -1).T - 1          # padded -> grid indices
    per_axis = np.array([min(costs[2 * a], costs[2 * a + 1]) for a in range(len(fg.padded))])
    h = np.full(len(idx), np.inf)
    for gc in goal_cells:
        h = np.minimum(h, (np.abs(idx - np.asarray(gc)) * per_axis).sum(axis=1))
    return h


HEAP = list(range(12))


@pytest.mark.parametrize("seed", HEAP, ids=[f"seed{s}" for s in HEAP])
def test_heap_search_equals_the_brute_force(seed):
    rng = np.random.default_rng(seed)
    free, cross, start, goals, edges = _two_layer_case(seed, with_edges=bool(seed % 2))
    real_goals = {g for g in goals if free[g]}
    g = _graph(free, cross, start, goals, edges)
    fg = flat(g)
    # integer costs: equal-cost paths are exact ties, so the switch counts are comparable
    costs = rng.integers(1, 5, size=6).astype(float)
    switch_cost = float(rng.choice([0.0, 1.0, 2.5]))
    want = two_matrix_dijkstra(free, cross, start, real_goals, edges=edges, costs=costs, switch_cost=switch_cost)
    h = _manhattan_heuristic(fg, {gl[1:] for gl in real_goals}, costs) if real_goals else None
    for name, heuristic in (("dijkstra", None), ("astar", h)):
        r = heap_search(fg, costs=costs, switch_cost=switch_cost, heuristic=heuristic)
        if want is None:
            assert r.goal_state is None and math.isnan(r.cost), name
            with pytest.raises(ValueError, match="not reached"):
                path_of(r)
            continue
        assert r.cost == pytest.approx(want[0], abs=1e-12), name
        path = fg.unflat(path_of(r))
        switches = _check_path(path, free, cross, start, real_goals, edges)
        # the path's own cost is the cost reported
        own = sum(switch_cost if a[0] != b[0] else costs[[tuple(m) for m in MOVES_3D].index(tuple(b[1:] - a[1:]))]
                  for a, b in zip(path[:-1], path[1:]))
        assert own == pytest.approx(r.cost, abs=1e-12), name
        assert switches == want[1], f"{name}: among equal costs the fewer switches"
        assert r.n_expanded <= r.n_reached and int(r.closed.sum()) == r.n_expanded
        # the parents: -1 at the start, and every other expanded state's parent expanded before it
        assert r.parent[fg.start] == -1, name
        others = np.flatnonzero(r.closed)
        others = others[others != fg.start]
        assert (r.parent[others] >= 0).all() and r.closed[r.parent[others]].all(), name


@pytest.mark.parametrize("seed", range(6), ids=[f"seed{s}" for s in range(6)])
def test_astar_with_a_consistent_heuristic_expands_no_more_than_dijkstra(seed):
    free, cross, start, goals, edges = _two_layer_case(seed)
    real_goals = {g for g in goals if free[g]}
    if not real_goals:
        pytest.skip("no free goal")
    fg = flat(_graph(free, cross, start, goals, edges))
    costs = np.ones(6)
    d = heap_search(fg, costs=costs)
    a = heap_search(fg, costs=costs, heuristic=_manhattan_heuristic(fg, {gl[1:] for gl in real_goals}, costs))
    assert (a.goal_state is None) == (d.goal_state is None)
    if d.goal_state is not None:
        assert a.cost == d.cost
        assert a.n_expanded <= d.n_expanded


def test_heap_search_with_euclidean_costs_and_diagonals_equals_the_brute_force():
    moves = MOVES_3D_26
    costs = np.sqrt((moves.astype(float) ** 2 * [0.05 ** 2, 0.05 ** 2, 0.07 ** 2]).sum(axis=1))
    for seed in range(4):
        free, cross, start, goals, _ = _two_layer_case(seed, shape=(5, 5, 3))
        real_goals = {g for g in goals if free[g]}
        want = two_matrix_dijkstra(free, cross, start, real_goals, moves=[tuple(m) for m in moves], costs=costs)
        fg = flat(_graph(free, cross, start, goals, None, moves=moves))
        r = heap_search(fg, costs=costs)
        if want is None:
            assert r.goal_state is None
        else:
            assert r.cost == pytest.approx(want[0], abs=1e-9)


def test_heap_search_allowed_callback_equals_the_edges_mask():
    """``allowed`` (checked lazily) and ``edges`` (given up front) are the same graph."""
    for seed in range(4):
        free, cross, start, goals, edges = _two_layer_case(seed, with_edges=True)
        with_mask = flat(_graph(free, cross, start, goals, edges))
        lazy = flat(_graph(free, cross, start, goals, None))
        open_moves = with_mask.open_moves
        asked = []

        def allowed(state):
            asked.append(state)
            return open_moves[:, state].tolist()

        costs = np.array([1.0, 1.0, 2.0, 2.0, 3.0, 3.0])
        a = heap_search(with_mask, costs=costs)
        b = heap_search(lazy, costs=costs, allowed=allowed)
        assert a.goal_state == b.goal_state
        assert (math.isnan(a.cost) and math.isnan(b.cost)) or a.cost == b.cost
        if a.goal_state is not None:
            assert path_of(a) == path_of(b)
        assert asked and len(set(asked)) == len(asked)                  # once per expanded state


# ---------------------------------------------------------------- the edge cases of the doctests
def test_start_is_a_goal():
    free = np.ones((2, 3, 3), bool)
    linked = np.ones((3, 3), bool)
    g = StateGraph(free=free, moves=MOVES_2D, start=(1, 1, 1), goals=_goals(free.shape, (1, 1, 1), (0, 2, 2)),
                   linked=linked)
    lv = fill_levels(g)
    assert lv.reached_at == 0 and lv.n_levels == 1 and lv.n_reached == 1
    assert walk_back(g, lv).tolist() == [[1, 1, 1]]
    r = heap_search(flat(g), costs=np.ones(4))
    assert r.cost == 0.0 and r.n_expanded == 1
    assert flat(g).unflat(path_of(r)).tolist() == [[1, 1, 1]]


def test_no_switch_out_of_the_start_itself():
    """The start's partner is not reached at level 0: the start is a configuration of one elbow."""
    free = np.ones((2, 1, 3), bool)
    free[1, 0, 1:] = True
    linked = np.ones((1, 3), bool)
    g = StateGraph(free=free, moves=MOVES_2D, start=(0, 0, 0), goals=_goals(free.shape, (1, 0, 0)), linked=linked)
    lv = fill_levels(g)
    # out to (0, 0, 1) (level 1, its partner too), back to (1, 0, 0) at level 2
    assert lv.reached_at == 2
    path = walk_back(g, lv).tolist()
    assert path[0] == [0, 0, 0] and path[-1] == [1, 0, 0] and len(path) == 4
    assert heap_search(flat(g), costs=np.ones(4)).cost == 2.0


def test_unreachable_goal():
    free = np.ones((1, 3, 4), bool)
    free[0, 1, :] = False                                    # a full wall
    g = StateGraph(free=free, moves=MOVES_2D, start=(0, 0, 0), goals=_goals(free.shape, (0, 2, 0)))
    lv = fill_levels(g)
    assert lv.reached_at is None
    assert lv.n_reached == 4 and lv.n_levels == 4             # the first row, then no state holds the value
    assert (lv.dist[0, 1:] == -1).all()
    with pytest.raises(ValueError, match="not reached"):
        walk_back(g, lv)
    r = heap_search(flat(g), costs=np.ones(4))
    assert r.goal_state is None and math.isnan(r.cost) and r.n_expanded == 4


def test_a_goal_that_is_not_free_is_never_reached():
    free = np.ones((1, 2, 3), bool)
    free[0, 1, 2] = False
    g = StateGraph(free=free, moves=MOVES_2D, start=(0, 0, 0), goals=_goals(free.shape, (0, 1, 2)))
    assert fill_levels(g).reached_at is None
    assert heap_search(flat(g), costs=np.ones(4)).goal_state is None


def test_empty_levels_a_boxed_in_start():
    free = np.zeros((1, 3, 3), bool)
    free[0, 1, 1] = True
    free[0, 0, 0] = True                                     # free, but not a neighbour
    g = StateGraph(free=free, moves=MOVES_2D, start=(0, 1, 1), goals=_goals(free.shape, (0, 0, 0)))
    lv = fill_levels(g, keep_frontiers=True)
    assert lv.reached_at is None and lv.n_levels == 1 and lv.n_reached == 1
    assert len(lv.frontiers) == 1 and lv.frontiers[0].tolist() == [flat(g).start]
    assert (lv.dist >= 0).sum() == 1


def test_max_levels_stops_the_fill():
    free = np.ones((1, 1, 10), bool)
    g = StateGraph(free=free, moves=MOVES_2D, start=(0, 0, 0), goals=_goals(free.shape, (0, 0, 9)))
    assert fill_levels(g).reached_at == 9
    lv = fill_levels(g, max_levels=3)
    assert lv.reached_at is None and lv.dist.max() <= 4


def test_the_fill_finishes_the_goal_level():
    """Stops after the level holding the goal: the whole level is numbered, nothing beyond."""
    free = np.ones((1, 5, 5), bool)
    g = StateGraph(free=free, moves=MOVES_2D, start=(0, 2, 2), goals=_goals(free.shape, (0, 2, 3)))
    lv = fill_levels(g)
    assert lv.reached_at == 1 and lv.n_levels == 2
    assert sorted(map(tuple, np.argwhere(lv.dist[0] == 1))) == [(1, 2), (2, 1), (2, 3), (3, 2)]
    assert lv.dist.max() == 1
