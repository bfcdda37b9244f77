"""Tests of scara_lib.floodfill against real oracles.

Oracles: the literal Steps 1-5 implementation (scara_lib.reference), an independent
collections.deque BFS written here, the paper's Fig. 13 table typed in by hand, and the
iteration counts the paper states (19 for Figs. 3-5, 11 for Fig. 1).
"""
from __future__ import annotations

import itertools
from collections import deque

import numpy as np
import pytest

from scara_lib.floodfill import FloodFillResult, flood_fill, neighbour_offsets, wall_flood_fill
from scara_lib.reference import flood_fill_literal
from scara_lib.worlds import load_maze, load_world

# The paper's Fig. 13: the matrix after two iterations (typed from the paper).
FIG13 = np.array([
    [0, 0, 0, 0, 0, 0, 0],
    [0, 0, 0, 0, 0, 0, 0],
    [-3, -3, -1, -1, -1, 0, 0],
    [-3, -3, -1, -1, -1, 0, 0],
    [-3, -3, -1, -1, -1, 0, 0],
    [-1, -1, -1, -1, -1, 0, 0],
    [-1, -1, -1, -1, 0, 0, 0],
    [1, 0, -1, 0, 0, 0, 0],
    [-2, 1, 2, 0, 0, 0, 0],
    [1, 2, 0, 0, 0, 0, 0],
    [2, 0, 0, 0, 0, 0, 0],
    [0, 0, 0, 0, 0, 0, 0],
])


# ------------------------------------------------------------- independent oracles
def moves(ndim, connectivity):
    return [m for m in itertools.product((-1, 0, 1), repeat=ndim)
            if 0 < sum(x != 0 for x in m) <= connectivity]


def deque_bfs(world, reference, connectivity=1):
    """Plain BFS over the cells where the whole robot fits; returns (iterations, n_cells).

    Written from the problem statement, not from the library: a cell is free for the
    reference when every robot cell is inside and not -1; the goal is a free cell where
    a robot cell lies on a -3.
    """
    shape = world.shape
    robot = [tuple(c) for c in np.argwhere(world == -2)]
    fp = [tuple(a - b for a, b in zip(c, reference)) for c in robot]

    def cells(p):
        return [tuple(a + b for a, b in zip(p, o)) for o in fp]

    def fits(p):
        return all(all(0 <= x < n for x, n in zip(c, shape)) and world[c] != -1
                   for c in cells(p))

    def goal(p):
        return any(world[c] == -3 for c in cells(p))

    dist = {reference: 0}
    queue = deque([reference])
    best = None
    while queue:
        p = queue.popleft()
        if best is not None and dist[p] >= best:
            break
        for m in moves(len(shape), connectivity):
            q = tuple(a + b for a, b in zip(p, m))
            if q in dist or not all(0 <= x < n for x, n in zip(q, shape)) or not fits(q):
                continue
            dist[q] = dist[p] + 1
            if goal(q) and best is None:
                best = dist[q]
            queue.append(q)
    return best, len(dist)


def random_world(rng, ndim):
    """A random world: random size, obstacle density, footprint, robot place, goals."""
    shape = tuple(rng.integers(3, 12 if ndim == 2 else 6, size=ndim))
    density = rng.choice([0.0, 0.1, 0.25, 0.4, 0.55])
    world = np.where(rng.random(shape) < density, -1, 0)
    box = rng.integers(1, 4 if ndim == 2 else 3, size=ndim)
    mask = rng.random(tuple(box)) < 0.6
    mask.flat[rng.integers(mask.size)] = True
    fp = np.argwhere(mask)
    hi = np.array(shape) - fp.max(axis=0)
    anchor = np.array([rng.integers(0, max(h, 1)) for h in hi])
    cells = fp + anchor
    cells = cells[(cells < np.array(shape)).all(axis=1)]
    world[tuple(cells.T)] = -2
    free = np.argwhere(world == 0)
    if len(free) == 0:
        world.flat[-1] = -3 if world.flat[-1] != -2 else world.flat[-1]
        free = np.argwhere(world == 0)
    for g in free[rng.choice(len(free), size=min(len(free), rng.integers(1, 4)), replace=False)]:
        world[tuple(g)] = -3
    return world


def random_cases(n, seed):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        ndim = 2 if rng.random() < 0.7 else 3
        w = random_world(rng, ndim)
        if not (w == -3).any() or not (w == -2).any():
            continue
        robot = np.argwhere(w == -2)
        ref = None if rng.random() < 0.5 else tuple(int(x) for x in robot[rng.integers(len(robot))])
        conn = int(rng.integers(1, ndim + 1)) if rng.random() < 0.3 else 1
        out.append((w, ref, conn))
    return out


CASES = random_cases(300, seed=20240613)


def check_path(res: FloodFillResult, world, path=None):
    """Every path: from the start to the destination, neighbour steps, collision-free.

    ``path`` defaults to ``res.path``; pass the literal implementation's path to check it.
    """
    path = res.path if path is None else np.array(path).reshape(-1, world.ndim)
    if not res.reached:
        assert path.shape == (0, world.ndim)
        return
    assert len(path) == res.iterations + 1
    assert tuple(path[0]) == res.reference
    steps = np.diff(path, axis=0)
    nonzero = (steps != 0).sum(axis=1)
    assert (np.abs(steps) <= 1).all() and (nonzero >= 1).all()
    assert (nonzero <= res.connectivity).all()
    for k, p in enumerate(path):
        cells = p + res.footprint
        assert (cells >= 0).all() and (cells < np.array(world.shape)).all(), "robot leaves the matrix"
        under = world[tuple(cells.T)]
        assert (under != -1).all(), f"collision at step {k}"
        if k < len(path) - 1:  # reaching it earlier would have ended the fill earlier
            assert not (under == -3).any()
        else:
            assert (under == -3).any(), "the last cell does not reach the destination"
    # the path follows the values down (Step 5)
    for k, p in enumerate(path[1:-1], start=1):
        assert res.values[tuple(p)] == k


# --------------------------------------------------------------------- agreement
@pytest.mark.parametrize("i", range(len(CASES)))
def test_fast_equals_literal_reference(i):
    world, ref, conn = CASES[i]
    before = world.copy()
    res = flood_fill(world, reference=ref, connectivity=conn)
    values, iterations, path = flood_fill_literal(world, reference=ref, connectivity=conn)
    np.testing.assert_array_equal(res.values, values)
    assert res.iterations == iterations
    assert res.reached == (iterations is not None)
    np.testing.assert_array_equal(world, before)
    check_path(res, world)
    check_path(res, world, path)  # the literal Step 5 path is a valid plan too


@pytest.mark.parametrize("i", range(0, len(CASES), 3))
def test_iterations_equal_deque_bfs(i):
    world, ref, conn = CASES[i]
    res = flood_fill(world, reference=ref, connectivity=conn)
    ref = res.reference
    best, n = deque_bfs(world, ref, conn)
    assert res.iterations == best
    if best is None:  # the whole reachable component was filled
        assert res.n_reached == n


@pytest.mark.parametrize("i", range(0, len(CASES), 7))
def test_max_iterations_and_values_after(i):
    world, ref, conn = CASES[i]
    full = flood_fill(world, reference=ref, connectivity=conn)
    for k in range(0, full.n_steps + 2):
        part = flood_fill(world, reference=ref, connectivity=conn, max_iterations=k)
        np.testing.assert_array_equal(part.values, full.values_after(k))
        lit, _, _ = flood_fill_literal(world, reference=ref, connectivity=conn, max_iterations=k)
        np.testing.assert_array_equal(part.values, lit)
        assert part.n_reached == full.n_reached_after(k)


def test_frontiers_partition_the_reached_cells():
    res = flood_fill(load_world("paper_fig13"))
    d = res.distances()
    for k, f in enumerate(res.frontiers):
        assert (d[tuple(f.T)] == k).all()
    assert res.n_reached == int((d >= 0).sum())
    assert res.n_reached == int((res.values > 0).sum()) + 1 + int(
        ((res.values == -3) & (d >= 0)).sum())


# ------------------------------------------------------------------- the paper
def test_fig13_after_two_iterations():
    world = load_world("paper_fig13")
    res = flood_fill(world, max_iterations=2)
    np.testing.assert_array_equal(res.values, FIG13)
    assert not res.reached and res.stopped
    assert res.n_reached == 7 and len(res.frontiers[2]) == 3
    # the cell inside the robot's square that could not take 2
    assert res.values[7, 1] == 0


def test_figs3_5_reached_after_19_iterations():
    world = load_world("paper_fig13")
    res = flood_fill(world)
    assert res.reached and res.iterations == 19
    np.testing.assert_array_equal(res.footprint, [[0, 0], [0, 1], [1, 0], [1, 1]])
    assert res.reference == (8, 0)
    check_path(res, world)
    values, iterations, _ = flood_fill_literal(world)
    assert iterations == 19
    np.testing.assert_array_equal(values, res.values)


def test_fig1_maze_reached_after_11_iterations():
    maze = load_maze("paper_fig1")
    res = maze.flood_fill()
    assert res.reached and res.iterations == 11
    assert len(res.path) == 12
    # the start's first move can only be vertical (Fig. 1a)
    assert len(res.frontiers[1]) == 1 and res.frontiers[1][0][1] == maze.start[1]
    check_wall_path(res.path, maze.walls_h, maze.walls_v)


def test_point_robot_is_classic_flood_fill():
    world = np.array([[-2, 0, 0], [-1, -1, 0], [-3, 0, 0]])
    res = flood_fill(world)
    np.testing.assert_array_equal(res.values, [[-2, 1, 2], [-1, -1, 3], [-3, 5, 4]])
    assert res.iterations == 6


def test_eight_connectivity_is_shorter():
    world = np.zeros((6, 6), dtype=int)
    world[0, 0], world[5, 5] = -2, -3
    assert flood_fill(world).iterations == 10
    assert flood_fill(world, connectivity=2).iterations == 5


def test_unreachable_is_not_an_error():
    res = flood_fill(load_world("unreachable"))
    assert not res.reached and res.iterations is None and not res.stopped
    assert res.path.shape == (0, 2)
    assert res.n_reached == 31


def test_3d_world():
    world = load_world("tunnel_3d")
    res = flood_fill(world)
    assert world.ndim == 3 and res.iterations == deque_bfs(world, res.reference)[0] == 14
    check_path(res, world)


def test_result_is_read_only():
    res = flood_fill(load_world("paper_fig13"))
    with pytest.raises(ValueError):
        res.values[0, 0] = 5
    v = res.values_after(3)
    v[0, 0] = 5  # a copy


# --------------------------------------------------------------------- wall mazes
def check_wall_path(path, walls_h, walls_v):
    for (r0, c0), (r1, c1) in zip(path[:-1], path[1:]):
        assert abs(r0 - r1) + abs(c0 - c1) == 1
        if r0 != r1:
            assert not walls_h[min(r0, r1), c0]
        else:
            assert not walls_v[r0, min(c0, c1)]


def deque_wall_bfs(shape, start, goal, walls_h, walls_v):
    R, C = shape
    dist = {start: 0}
    queue = deque([start])
    while queue:
        r, c = queue.popleft()
        if (r, c) in goal:
            return dist[(r, c)]
        nbrs = []
        if r > 0 and not walls_h[r - 1, c]:
            nbrs.append((r - 1, c))
        if r < R - 1 and not walls_h[r, c]:
            nbrs.append((r + 1, c))
        if c > 0 and not walls_v[r, c - 1]:
            nbrs.append((r, c - 1))
        if c < C - 1 and not walls_v[r, c]:
            nbrs.append((r, c + 1))
        for q in nbrs:
            if q not in dist:
                dist[q] = dist[(r, c)] + 1
                queue.append(q)
    return None


@pytest.mark.parametrize("seed", range(60))
def test_wall_fill_equals_deque_bfs(seed):
    rng = np.random.default_rng(seed)
    R, C = rng.integers(1, 9, size=2)
    p = rng.choice([0.1, 0.3, 0.5])
    wh = rng.random((R - 1, C)) < p
    wv = rng.random((R, C - 1)) < p
    start = (int(rng.integers(R)), int(rng.integers(C)))
    goal = {(int(rng.integers(R)), int(rng.integers(C)))}
    wh0, wv0 = wh.copy(), wv.copy()
    res = wall_flood_fill((R, C), start, sorted(goal), walls_h=wh, walls_v=wv)
    assert res.iterations == deque_wall_bfs((R, C), start, goal, wh, wv)
    np.testing.assert_array_equal(wh, wh0)
    np.testing.assert_array_equal(wv, wv0)
    if res.reached:
        assert tuple(res.path[0]) == start and tuple(res.path[-1]) in goal
        check_wall_path(res.path, wh, wv)
        assert len(res.path) == res.iterations + 1


def test_wall_fill_example():
    res = wall_flood_fill((2, 2), (0, 0), (0, 1), walls_v=[[True], [False]])
    assert res.iterations == 3
    np.testing.assert_array_equal(res.distances(), [[0, 3], [1, 2]])


@pytest.mark.parametrize("kwargs, match", [
    (dict(shape=(2, 2), start=(0, 0), goal=(1, 1), walls_h=np.zeros((2, 2), bool)), "walls_h must have shape"),
    (dict(shape=(2, 2), start=(0, 0), goal=(1, 1), walls_v=np.zeros((1, 2), bool)), "walls_v must have shape"),
    (dict(shape=(2, 2), start=(2, 0), goal=(1, 1)), "start .* outside"),
    (dict(shape=(2, 2), start=(0, 0), goal=(5, 1)), "goal .* outside"),
    (dict(shape=(2,), start=(0, 0), goal=(1, 1)), "shape must be"),
])
def test_wall_fill_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        wall_flood_fill(kwargs.pop("shape"), kwargs.pop("start"), kwargs.pop("goal"), **kwargs)


# --------------------------------------------------------------------- bad inputs
GOOD = np.array([[-2, 0, -3]])


@pytest.mark.parametrize("world, kwargs, match", [
    (np.array([[0, 0, -3]]), {}, r"world has no robot cell \(-2\)"),
    (np.array([[-2, 0, 0]]), {}, r"world has no destination cell \(-3\)"),
    (np.array([[-2, 1, -3]]), {}, r"values outside \{0, -1, -2, -3\}: 1"),
    (np.array([[-2, -4, -3]]), {}, r"values outside .*: -4"),
    (np.array([[-2.0, 0.0, -3.0]]), {}, "must be an integer array, got dtype float64"),
    (np.array([[True, False]]), {}, "must be an integer array"),
    (np.zeros((0, 3), dtype=int), {}, "world is empty"),
    (np.array(-2), {}, "world is empty"),
    (GOOD, dict(reference=(0, 1)), r"reference \(0, 1\) is not a robot cell \(-2\)"),
    (GOOD, dict(reference=(0, 7)), r"reference \(0, 7\) is outside"),
    (GOOD, dict(reference=(0,)), "must have 2 coordinates"),
    (GOOD, dict(reference="ab"), "must be a sequence of 2 integers"),
    (GOOD, dict(connectivity=0), r"connectivity must be an integer in 1\.\.2"),
    (GOOD, dict(connectivity=3), r"connectivity must be an integer in 1\.\.2 for a 2-D world, got 3"),
    (GOOD, dict(connectivity=1.0), "connectivity must be an integer"),
    (GOOD, dict(max_iterations=-1), "max_iterations must be None or an integer >= 0"),
])
def test_bad_input_raises(world, kwargs, match):
    before = world.copy()
    with pytest.raises(ValueError, match=match):
        flood_fill(world, **kwargs)
    np.testing.assert_array_equal(world, before)


def test_input_never_modified():
    world = load_world("paper_fig13")
    before = world.copy()
    flood_fill(world, max_iterations=3)
    flood_fill(world, reference=(9, 1), connectivity=2)
    np.testing.assert_array_equal(world, before)


def test_neighbour_offsets():
    assert len(neighbour_offsets(2, 1)) == 4 and len(neighbour_offsets(2, 2)) == 8
    assert [len(neighbour_offsets(3, k)) for k in (1, 2, 3)] == [6, 18, 26]
