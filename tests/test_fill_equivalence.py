"""The fast fill (``scara_lib.search.bfs`` and ``flat``) against the code it replaced, kept here as the oracle.

The level loop was made faster and smaller (issue 23): the band looked up layer by layer
instead of ``state % half``, one boolean compress for "unvisited and open", ``take`` for the open
moves, a scalar test for a single goal state, the goal kept as its states, the partners of the
band merged without a second de-duplication, and ``flat`` filling each padded array once (or
using the buffers of ``edge_array`` and ``state_array``).  None of that may change an output: every level (its
states and their order), the distances, ``reached`` and ``stopped`` must be those of the old
code below (copied verbatim from the version before the change), on seeded random graphs of
every kind the course fills (one layer or two linked ones, with and without edges, no goal,
one goal, many goals, ``max_levels``).
"""
from __future__ import annotations

import numpy as np
import pytest

from scara_lib.floodfill import flood_fill
from scara_lib.grid import MOVES, MOVES_26
from scara_lib.search import StateGraph, bfs, fill_levels, flat
from scara_lib.search.graph import edge_array, state_array


# ----------------------------------------------------------------------------- the oracle (old code)
def _old_unique_states(states):
    if states.size <= 1:
        return states
    states = np.sort(states)
    first = np.empty(states.size, dtype=bool)
    first[0] = True
    np.not_equal(states[1:], states[:-1], out=first[1:])
    return states[first]


def old_bfs(allowed, start, goal, steps, *, open_moves=None, linked=None, max_levels=None, dist=None):
    half = allowed.size // 2
    unvisited = allowed.copy()
    unvisited[start] = False
    if dist is not None:
        dist[start] = 0
    this_level = np.array([start], dtype=np.int64)
    levels = [this_level]
    reached = bool(goal[start])
    goal_states = np.flatnonzero(goal & allowed)
    move_column = np.asarray(steps, dtype=np.int64)[:, None]
    while not reached:
        if max_levels is not None and len(levels) > max_levels:
            return levels, False, True
        cand = move_column + this_level
        cand = cand[open_moves[:, this_level]] if open_moves is not None else cand.ravel()
        next_level = _old_unique_states(cand[unvisited[cand]])
        if linked is not None and next_level.size:
            here = next_level[linked[next_level % half]]
            other = np.where(here >= half, here - half, here + half)
            next_level = _old_unique_states(np.concatenate([next_level, other[unvisited[other]]]))
        if next_level.size == 0:
            break
        unvisited[next_level] = False
        if dist is not None:
            dist[next_level] = len(levels)
        levels.append(next_level)
        reached = bool(goal_states.size) and not unvisited[goal_states].all()
        this_level = next_level
    return levels, reached, False


def _old_pad(a, lead):
    return np.pad(a, [(0, 0)] * lead + [(1, 1)] * (a.ndim - lead))


def old_flat_arrays(graph):
    """allowed, goal, open_moves, linked of the old ``flat``."""
    allowed = _old_pad(graph.free, 1).reshape(-1)
    goal = _old_pad(graph.goals & graph.free, 1).reshape(-1)
    open_moves = None
    if graph.edges is not None:
        open_moves = np.ascontiguousarray(np.moveaxis(_old_pad(graph.edges, 2), 1, 0)).reshape(len(graph.moves), -1)
    linked = None
    if graph.linked is not None:
        linked = _old_pad(graph.linked & graph.free[0] & graph.free[1], 0).reshape(-1)
    return allowed, goal, open_moves, linked


# ----------------------------------------------------------------------------- seeded random graphs
def random_graph(seed):
    """A random StateGraph: 1 or 2 layers, 2-D or 3-D, face or full moves, optional edges and band."""
    rng = np.random.default_rng(seed)
    three_d = rng.random() < 0.6
    shape = tuple(int(n) for n in rng.integers(2, 9, size=3 if three_d else 2))
    K = int(rng.integers(1, 3))
    if three_d:
        moves = np.asarray(MOVES if rng.random() < 0.7 else MOVES_26)
    else:
        moves = np.array([[1, 0], [-1, 0], [0, 1], [0, -1]] + ([[1, 1], [-1, -1]] if rng.random() < 0.3 else []))
    free = rng.random((K,) + shape) < rng.uniform(0.5, 0.95)
    start = tuple(int(rng.integers(n)) for n in (K,) + shape)
    free[start] = True
    n_goals = int(rng.choice([0, 1, 1, 1, 3, 20]))
    goals = np.zeros_like(free)
    for _ in range(n_goals):
        goals[tuple(int(rng.integers(n)) for n in (K,) + shape)] = True
    if rng.random() < 0.15:
        goals[start] = True                               # the start is a goal: level 0 only
    edges = rng.random((K, len(moves)) + shape) < 0.8 if rng.random() < 0.5 else None
    linked = rng.random(shape) < 0.4 if K == 2 and rng.random() < 0.8 else None
    return StateGraph(free=free, moves=moves, start=start, goals=goals, edges=edges, linked=linked)


def _same_levels(a, b):
    return len(a) == len(b) and all(x.dtype == y.dtype and np.array_equal(x, y) for x, y in zip(a, b))


@pytest.mark.parametrize("seed", range(150))
def test_flat_equals_the_old_layout(seed):
    g = random_graph(seed)
    fg = flat(g)
    for name, old in zip(("allowed", "goal", "open_moves", "linked"), old_flat_arrays(g)):
        new = getattr(fg, name)
        if old is None:
            assert new is None, name
        else:
            assert new.dtype == old.dtype and new.shape == old.shape and new.flags.c_contiguous, name
            assert np.array_equal(new, old), name


@pytest.mark.parametrize("seed", range(40))
def test_edges_written_through_edge_array_are_laid_out_without_a_copy(seed):
    """Safe mode writes its edges through edge_array: flat() then uses that buffer as
    open_moves (no copy), with the same values as the old layout, read-only; a buffer
    whose padding was written (not an edge of the grid) is copied instead, padding dropped."""
    g = random_graph(seed)
    if g.edges is None:
        g = StateGraph(free=g.free, moves=g.moves, start=g.start, goals=g.goals,
                       edges=np.random.default_rng(seed).random((g.layers, len(g.moves)) + g.shape) < 0.8,
                       linked=g.linked)
    old = old_flat_arrays(g)[2]
    e = edge_array(g.layers, len(g.moves), g.shape)
    assert e.shape == g.edges.shape and e.dtype == bool and not e.any()
    e[...] = g.edges
    fg = flat(StateGraph(free=g.free, moves=g.moves, start=g.start, goals=g.goals, edges=e, linked=g.linked))
    assert np.shares_memory(fg.open_moves, e) and not fg.open_moves.flags.writeable
    assert fg.open_moves.flags.c_contiguous and np.array_equal(fg.open_moves, old)
    # a plain array with the same values: copied, the same layout
    plain = flat(g).open_moves
    assert not np.shares_memory(plain, g.edges) and np.array_equal(plain, old)
    # the padding written behind the view's back: not used as is
    e.base[(0, 0) + (0,) * len(g.shape)] = True
    fg = flat(StateGraph(free=g.free, moves=g.moves, start=g.start, goals=g.goals, edges=e, linked=g.linked))
    assert not np.shares_memory(fg.open_moves, e) and np.array_equal(fg.open_moves, old)
    # a view of the buffer that is not the inner part (one layer of it): copied
    if g.layers == 2:
        sub = e[:1]
        one = StateGraph(free=g.free[:1], moves=g.moves, start=(0,) + g.start[1:], goals=g.goals[:1], edges=sub)
        assert not np.shares_memory(flat(one).open_moves, e)


@pytest.mark.parametrize("seed", range(150))
def test_goal_states_are_the_old_goal_mask(seed):
    """flat() keeps the goal as its states: sorted, int64, exactly the old padded mask's nonzero
    entries; ``goal``, formed from them when asked for, is that mask (read-only, formed once)."""
    g = random_graph(seed)
    fg = flat(g)
    old_goal = old_flat_arrays(g)[1]
    assert fg.goal_states.dtype == np.int64
    assert np.array_equal(fg.goal_states, np.flatnonzero(old_goal))
    assert np.array_equal(fg.goal, old_goal) and not fg.goal.flags.writeable and fg.goal is fg.goal


@pytest.mark.parametrize("seed", range(40))
def test_free_written_through_state_array_is_laid_out_without_a_copy(seed):
    """Safe mode writes ``free`` through state_array: flat() then uses that buffer as ``allowed``
    (no copy), read-only, with the old layout's values; a buffer whose padding was written, a
    view that is not its inner part, or a plain array is copied instead."""
    g = random_graph(seed)
    old = old_flat_arrays(g)[0]
    f = state_array(g.layers, g.shape)
    assert f.shape == g.free.shape and f.dtype == bool and not f.any()
    f[...] = g.free
    fg = flat(StateGraph(free=f, moves=g.moves, start=g.start, goals=g.goals, edges=g.edges, linked=g.linked))
    assert np.shares_memory(fg.allowed, f) and not fg.allowed.flags.writeable
    assert fg.allowed.flags.c_contiguous and np.array_equal(fg.allowed, old)
    lv, lv_plain = fill_levels(StateGraph(free=f, moves=g.moves, start=g.start, goals=g.goals, edges=g.edges,
                                          linked=g.linked)), fill_levels(g)
    assert np.array_equal(lv.flat_dist, lv_plain.flat_dist) and np.array_equal(f, g.free)   # not modified
    assert not np.shares_memory(flat(g).allowed, g.free)
    f.base[(0,) * (1 + len(g.shape))] = True                  # the padding written behind the view's back
    fg = flat(StateGraph(free=f, moves=g.moves, start=g.start, goals=g.goals, edges=g.edges, linked=g.linked))
    assert not np.shares_memory(fg.allowed, f) and np.array_equal(fg.allowed, old)
    if g.layers == 2:
        one = StateGraph(free=f[:1], moves=g.moves, start=(0,) + g.start[1:], goals=g.goals[:1])
        assert not np.shares_memory(flat(one).allowed, f)


@pytest.mark.parametrize("seed", range(300))
def test_bfs_equals_the_old_loop(seed):
    g = random_graph(seed)
    fg = flat(g)
    rng = np.random.default_rng(10_000 + seed)
    max_levels = None if rng.random() < 0.7 else int(rng.integers(0, 6))
    kw = dict(open_moves=fg.open_moves, linked=fg.linked, max_levels=max_levels)
    d_old = np.full(fg.allowed.size, -1, np.int32)
    d_new = np.full(fg.allowed.size, -1, np.int32)
    allowed_before = fg.allowed.copy()
    old = old_bfs(fg.allowed, fg.start, fg.goal, fg.steps, dist=d_old, **kw)
    new = bfs(fg.allowed, fg.start, fg.goal, fg.steps, dist=d_new, **kw)
    assert _same_levels(old[0], new[0])
    assert old[1:] == new[1:]
    assert np.array_equal(d_old, d_new)
    assert np.array_equal(fg.allowed, allowed_before)          # the input is not modified
    # without ``dist`` the levels are the same too
    assert _same_levels(bfs(fg.allowed, fg.start, fg.goal, fg.steps, **kw)[0], old[0])
    # the goal given as its states (fill_levels' way) instead of a mask: the same fill
    d_states = np.full(fg.allowed.size, -1, np.int32)
    by_states = bfs(fg.allowed, fg.start, fg.goal_states, fg.steps, dist=d_states, **kw)
    assert _same_levels(by_states[0], old[0]) and by_states[1:] == old[1:] and np.array_equal(d_states, d_old)


def test_random_graphs_cover_every_case():
    """The seeds above do reach the cases the changes touch (else the comparison proves little)."""
    seen = set()
    for seed in range(300):
        g = random_graph(seed)
        lv = fill_levels(g)
        n_goal = int(np.count_nonzero(g.goals & g.free))
        seen.add(("goals", min(n_goal, 2)))
        seen.add(("linked", g.linked is not None))
        seen.add(("edges", g.edges is not None))
        seen.add(("reached", lv.reached_at is not None))
        if g.linked is not None and lv.reached_at is not None:
            d = lv.dist
            # a state reached through the band: same level in both layers at a linked cell
            seen.add(("band used", bool(np.any((d[0] >= 1) & (d[0] == d[1]) & g.linked))))
    assert seen >= {("goals", 0), ("goals", 1), ("goals", 2), ("linked", True), ("linked", False),
                    ("edges", True), ("edges", False), ("reached", True), ("reached", False), ("band used", True)}


@pytest.mark.parametrize("seed", range(40))
def test_flood_fill_equals_the_old_loop(seed):
    """flood_fill's distances and frontiers, from a 2-D or 3-D world, equal the old loop's levels."""
    rng = np.random.default_rng(seed)
    shape = tuple(int(n) for n in rng.integers(3, 30, size=int(rng.integers(2, 4))))
    world = np.where(rng.random(shape) < 0.25, -1, 0)
    cells = [tuple(int(rng.integers(n)) for n in shape) for _ in range(1 + int(rng.integers(3)))]
    world[cells[0]] = -2
    for c in cells[1:] or [tuple(n - 1 for n in shape)]:
        if c != cells[0]:
            world[c] = -3
    if not (world == -3).any():
        world[tuple(n - 1 for n in shape) if cells[0] != tuple(n - 1 for n in shape) else (0,) * len(shape)] = -3
    connectivity = int(rng.integers(1, len(shape) + 1))
    res = flood_fill(world, connectivity=connectivity)
    # the old loop on the same padded layout
    pshape = tuple(n + 2 for n in shape)
    inner = tuple(slice(1, -1) for _ in shape)
    allowed = np.zeros(pshape, bool)
    allowed[inner] = world != -1
    goal = np.zeros(pshape, bool)
    goal[inner] = world == -3
    goal &= allowed
    from scara_lib.floodfill import neighbour_offsets
    strides = np.array([int(np.prod(pshape[d + 1:])) for d in range(len(shape))])
    steps = neighbour_offsets(len(shape), connectivity) @ strides
    d = np.full(allowed.size, -1, np.int32)
    levels, reached, _ = old_bfs(allowed.ravel(), int(np.dot(np.add(cells[0], 1), strides)), goal.ravel(), steps, dist=d)
    assert np.array_equal(res.steps, d.reshape(pshape)[inner])
    assert res.reached == reached and (res.iterations == len(levels) - 1 if reached else res.iterations is None)
    old_frontiers = [np.stack(np.unravel_index(v, pshape), axis=-1) - 1 for v in levels]
    assert len(res.frontiers) == len(old_frontiers)
    assert all(np.array_equal(a, b) for a, b in zip(res.frontiers, old_frontiers))


def test_fill_levels_leaves_dist_writeable_only_when_asked():
    """plan() owns the fill's distances and writes the matrices over them; every other caller
    gets them read-only."""
    g = random_graph(3)
    ro, rw = fill_levels(g), fill_levels(g, writeable=True)
    assert not ro.dist.flags.writeable and not ro.flat_dist.flags.writeable
    assert rw.dist.flags.writeable and rw.flat_dist.flags.writeable
    assert np.array_equal(ro.flat_dist, rw.flat_dist)
    rw.dist[...] = 5
    assert (rw.flat_dist.reshape((g.layers,) + tuple(n + 2 for n in g.shape))[:, 0] == -1).all()
