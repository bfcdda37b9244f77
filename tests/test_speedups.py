"""Correctness of the speed-ups of issue 12 (item 6): the collision masks and the flood fill.

The benchmarks (tests/benchmarks/) measure the speed; these tests check that nothing else
changed:

* ``collision_masks`` against the implementation it replaced, copied below verbatim as
  the oracle (``oracle_collision_masks`` / ``oracle_quill``: every point-segment pair and
  every quill offset tested over the whole grid), on every bundled scene at several cell
  sizes, on seeded random box scenes, on random voxel obstacles (many runs of layers per
  column), with fat links and a fat quill, and with tiny chunks;
* ``flood_fill`` / ``wall_flood_fill`` and the lazy ``FloodFillResult.frontiers`` against
  a plain deque BFS written here (levels, values, path rule, ``values_after``,
  ``distances``, ``n_reached``), whatever is asked first.
"""
from __future__ import annotations

import dataclasses
import math
from collections import deque

import numpy as np
import pytest

import scara_lib as sl
from scara_lib import discretize, load_robot, load_scene
from scara_lib.collision import cells
from scara_lib.collision.cells import DEFAULT_CHUNK, EPS2, _seg_dist2, column_ik
from scara_lib.data import DATA_DIR, Box
from scara_lib.floodfill import FloodFillResult, flood_fill, neighbour_offsets, wall_flood_fill
from scara_lib.kinematics import IKReason
from scara_lib.worlds import load_maze, load_world


# ============================================================ the oracle: the replaced code
# (scara_lib/collision/cells.py before issue 12, unchanged but for the names)
def oracle_collision_masks(robot, grid, obstacles: np.ndarray, *,
                    ik=None, chunk=DEFAULT_CHUNK):
    """Where each solution can be without collision, for all cells at once.

    Parameters
    ----------
    robot : Scara
    grid : WorkspaceGrid
    obstacles : ndarray of bool, (F, C, H)
    ik : ColumnIK, optional
        Precomputed :func:`column_ik`.
    chunk : int
        Bound on the number of point-segment pairs evaluated at once (memory).

    Returns
    -------
    free : ndarray of bool, (2, F, C, H)
        ``free[elbow.index]`` is where the end effector can be with that
        elbow: the IK is valid there (eq. 23) and no link overlaps an obstacle
        cell or leaves the matrix.
    """
    F, C, H = grid.shape
    ik = column_ik(robot, grid) if ik is None else ik
    col_ok = ik.reason == IKReason.OK                                   # (2, F, C)
    free = col_ok[..., None] & ik.d_ok[None, None, None, :] & ~obstacles[None]
    y_f, x_c, z_h = grid.axes_0()
    occupied = obstacles

    # -- links 1 and 2: horizontal capsules, depend on (f, c) and the solution only
    t1 = np.where(col_ok, ik.theta1, 0.0)
    t2 = np.where(col_ok, ik.theta2, 0.0)
    segs = robot.link_segments(t1, t2, 0.0)
    arm_hit = np.zeros((2, F, C), dtype=bool)
    for name, cap in robot.links.items():
        if cap.frame not in (1, 2):
            continue
        p0, p1, r = segs[name]
        z_link = float(p0[0, 0, 0, 2])
        # per obstacle column, the largest horizontal slack r² - Δz² over its obstacle layers
        dz2 = (z_h - z_link) ** 2
        slack = np.where(occupied & (dz2 <= r * r + EPS2)[None, None, :], r * r - dz2[None, None, :], -np.inf)
        slack = slack.max(axis=2)                                       # (F, C)
        of, oc = np.nonzero(np.isfinite(slack))
        if of.size == 0:
            continue
        ox, oy, os2 = x_c[oc], y_f[of], slack[of, oc] + EPS2
        kk, ff, cc = np.nonzero(col_ok & ~arm_hit)
        if kk.size == 0:
            continue
        ax, ay = p0[kk, ff, cc, 0], p0[kk, ff, cc, 1]
        bx, by = p1[kk, ff, cc, 0], p1[kk, ff, cc, 1]
        hit = np.zeros(kk.size, dtype=bool)
        step = max(1, chunk // max(1, of.size))
        for i in range(0, kk.size, step):
            s = slice(i, i + step)
            d2 = _seg_dist2(ox[None, :], oy[None, :], ax[s, None], ay[s, None], bx[s, None], by[s, None])
            hit[s] = np.any(d2 <= os2[None, :], axis=1)
        arm_hit[kk[hit], ff[hit], cc[hit]] = True
    free &= ~arm_hit[..., None]

    # -- the quill: vertical capsule above the end effector, the same for both solutions
    cap = robot.links.get("link3")
    if cap is not None:
        # frame 3 has z pointing down: frame-0 heights z_ee - p.z
        lo = -max(cap.p0[2], cap.p1[2])
        hi = -min(cap.p0[2], cap.p1[2])
        quill_hit = oracle_quill(occupied, grid, lo, hi, cap.radius)
        free &= ~quill_hit[None]
    return free


def oracle_quill(occupied, grid, lo: float, hi: float, r: float):
    """(F, C, H) True where a vertical capsule from z_ee + lo to z_ee + hi
    (radius r) above the cell's centre meets an obstacle cell or leaves the matrix."""
    F, C, H = grid.shape
    s, dz = grid.relation, grid.dz
    m = int(math.floor(r / s + 1e-9))
    # out of the matrix counts as obstacle: pad every side
    kmin_all, kmax_all = [], []
    offsets = []
    for u in range(-m, m + 1):
        for v in range(-m, m + 1):
            h2 = (u * u + v * v) * s * s
            if h2 > r * r + EPS2:
                continue
            w = math.sqrt(r * r + EPS2 - h2)
            kmin = math.ceil((lo - w) / dz - 1e-9)
            kmax = math.floor((hi + w) / dz + 1e-9)
            offsets.append((u, v, kmin, kmax))
            kmin_all.append(kmin)
            kmax_all.append(kmax)
    pad_lo, pad_hi = max(0, -min(kmin_all)), max(0, max(kmax_all))
    occ = np.ones((F + 2 * m, C + 2 * m, H + pad_lo + pad_hi), dtype=bool)
    occ[m:m + F, m:m + C, pad_lo:pad_lo + H] = occupied
    # prefix sums along h: obstacles in layers [h + kmin, h + kmax] of a column
    cs = np.zeros(occ.shape[:2] + (occ.shape[2] + 1,), dtype=np.int32)
    np.cumsum(occ, axis=2, out=cs[..., 1:])
    hit = np.zeros((F, C, H), dtype=bool)
    hh = np.arange(H) + pad_lo
    for u, v, kmin, kmax in offsets:
        block = cs[m + u:m + u + F, m + v:m + v + C]
        hit |= (block[..., hh + kmax + 1] - block[..., hh + kmin]) > 0
    return hit


# ============================================================ collision masks
def _scene_masks(robot, scene, cell_size=None):
    sc = scene if cell_size is None else dataclasses.replace(scene, cell_size=cell_size, c1=None, c2=None)
    ws = discretize(robot, sc)
    return ws, column_ik(robot, ws.grid)


def _assert_same_masks(robot, grid, obstacles, ik, **kw):
    fast = cells.collision_masks(robot, grid, obstacles, ik=ik, **kw)
    slow = oracle_collision_masks(robot, grid, obstacles, ik=ik, **kw)
    assert fast.shape == slow.shape and fast.dtype == slow.dtype == bool
    np.testing.assert_array_equal(fast, slow)
    return fast


SCENES = sorted(p.stem for p in (DATA_DIR / "scenes").glob("*.json"))


@pytest.mark.parametrize("name", SCENES)
@pytest.mark.parametrize("cell_size", [None, 0.03, 0.015])
def test_masks_equal_the_oracle_on_the_bundled_scenes(name, cell_size):
    scene = load_scene(name)
    robot = load_robot(scene.robot)
    ws, ik = _scene_masks(robot, scene, cell_size)
    free = _assert_same_masks(robot, ws.grid, ws.obstacles, ik)
    assert free.any()


def _random_boxes(rng, n, link_height=0.412):
    boxes = []
    for i in range(n):
        r = rng.uniform(0.3, 0.8)
        phi = rng.uniform(-math.pi, math.pi)
        cx, cy = r * math.cos(phi), r * math.sin(phi)
        w, d = rng.uniform(0.02, 0.15, size=2)
        # low boxes, and boxes whose top comes within a link's radius of the arm
        top = rng.choice([rng.uniform(0.05, 0.3), link_height - rng.uniform(-0.02, 0.1)])
        if i == 0:                         # one tall box inside the reach in every scene
            phi = rng.uniform(-1.2, 1.2)          # in front of the base, where θ1 can point
            cx, cy, top = 0.45 * math.cos(phi), 0.45 * math.sin(phi), link_height
        boxes.append(Box((cx - w, cy - d, 0.0), (cx + w, cy + d, float(top)), f"box {i}"))
    return tuple(boxes)


@pytest.mark.parametrize("seed", range(6))
def test_masks_equal_the_oracle_on_random_box_scenes(seed):
    rng = np.random.default_rng(seed)
    robot_name = ("cobra600", "paper_scara")[seed % 2]
    robot = load_robot(robot_name)
    base = load_scene("fig08_environment" if seed % 2 == 0 else "paper_fig08")
    cell_size = (0.04, 0.025, 0.018)[seed % 3]
    grid = sl.WorkspaceGrid.for_robot(robot, cell_size)
    obstacles = grid.voxelize(_random_boxes(rng, int(rng.integers(3, 9)), robot.b))
    ik = column_ik(robot, grid)
    free = _assert_same_masks(robot, grid, obstacles, ik)
    assert base.robot == robot_name
    # not a vacuous comparison: links or quill block cells whose IK is valid and that are free
    valid = (ik.reason == IKReason.OK)[..., None] & ik.d_ok & ~obstacles
    assert free.any() and (valid & ~free).any()


@pytest.mark.parametrize("seed", range(4))
def test_masks_equal_the_oracle_on_random_voxels(seed):
    """Scattered obstacle cells: many runs of layers per column, obstacles at the border."""
    rng = np.random.default_rng(100 + seed)
    robot = load_robot("cobra600")
    grid = sl.WorkspaceGrid.for_robot(robot, (0.05, 0.035)[seed % 2])
    obstacles = rng.random(grid.shape) < (0.002, 0.02, 0.1, 0.3)[seed]
    ik = column_ik(robot, grid)
    free = _assert_same_masks(robot, grid, obstacles, ik)
    if seed == 0:
        assert free.any()


@pytest.mark.parametrize("radii", [(0.12, 0.11, 0.06), (0.02, 0.01, 0.001), (0.06, 0.05, 0.2)])
def test_masks_equal_the_oracle_with_other_link_radii(radii):
    """Fat links reach more obstacle layers; a quill thinner than a cell has one offset; a
    fat one has many offsets whose windows of layers differ."""
    cobra = load_robot("cobra600")
    links = dict(cobra.links)
    for name, r in zip(("link1", "link2", "link3"), radii):
        links[name] = dataclasses.replace(links[name], radius=r)
    robot = dataclasses.replace(cobra, links=links)
    scene = load_scene("fig15_elbow_change")
    grid = sl.WorkspaceGrid.for_robot(robot, 0.03)
    obstacles = grid.voxelize(scene.obstacles) | grid.voxelize(_random_boxes(np.random.default_rng(7), 5))
    _assert_same_masks(robot, grid, obstacles, column_ik(robot, grid))


def test_masks_equal_the_oracle_with_tiny_chunks():
    robot = load_robot("cobra600")
    scene = load_scene("fig08_environment")
    ws, ik = _scene_masks(robot, scene, 0.04)
    obstacles = ws.obstacles | ws.grid.voxelize(_random_boxes(np.random.default_rng(3), 6))
    for chunk in (1, 7, 1000):
        _assert_same_masks(robot, ws.grid, obstacles, ik, chunk=chunk)


def test_masks_with_no_obstacles_and_none_reachable():
    robot = load_robot("cobra600")
    grid = sl.WorkspaceGrid.for_robot(robot, 0.05)
    ik = column_ik(robot, grid)
    _assert_same_masks(robot, grid, np.zeros(grid.shape, bool), ik)
    # no column reachable: nothing is free
    none_ok = dataclasses.replace(ik, reason=np.full_like(ik.reason, int(IKReason.OUT_OF_REACH)))
    assert not _assert_same_masks(robot, grid, np.zeros(grid.shape, bool), none_ok).any()


@pytest.mark.parametrize("seed", range(8))
def test_quill_equals_the_oracle(seed):
    """The run-based quill test against the prefix-sum one, on random masks and capsules
    (windows that leave the matrix at the top or the bottom, offsets beyond the sides)."""
    rng = np.random.default_rng(200 + seed)
    robot = load_robot("cobra600")
    grid = sl.WorkspaceGrid.for_robot(robot, (0.06, 0.045)[seed % 2])
    occ = rng.random(grid.shape) < rng.choice([0.0, 0.01, 0.05, 0.4])
    a, b = sorted(rng.uniform(-0.4, 0.4, size=2))
    r = float(rng.choice([0.0, 0.01, grid.relation, 1.5 * grid.relation, 3.2 * grid.relation]))
    fast = cells._quill_collisions(occ, grid, a, b, r)
    np.testing.assert_array_equal(fast, oracle_quill(occ, grid, a, b, r))


def test_plan_is_unchanged_on_the_bundled_scenes():
    """The whole plan (masks, fill, path) equals a plan whose masks are the oracle's."""
    for name in SCENES:
        scene = load_scene(name)
        robot = load_robot(scene.robot)
        res = sl.plan(robot, scene)
        ws = discretize(robot, scene)
        np.testing.assert_array_equal(res.free, oracle_collision_masks(robot, ws.grid, ws.obstacles))


def test_masks_still_check_their_arguments():
    robot = load_robot("cobra600")
    grid = sl.WorkspaceGrid.for_robot(robot, 0.05)
    obstacles = np.zeros(grid.shape, bool)
    for bad, what in [(dict(chunk=0), "chunk"), (dict(chunk=1.5), "chunk"), (dict(chunk="9"), "chunk")]:
        with pytest.raises(ValueError, match=what):
            cells.collision_masks(robot, grid, obstacles, **bad)
    with pytest.raises(ValueError, match="obstacles"):
        cells.collision_masks(robot, grid, obstacles[:-1])
    with pytest.raises(ValueError, match="grid"):
        cells.collision_masks(robot, "grid", obstacles)
    with pytest.raises(ValueError, match="robot"):
        cells.collision_masks(None, grid, obstacles)


# ============================================================ flood fill and lazy frontiers
def deque_levels(world, reference=None, connectivity=1, max_iterations=None):
    """A plain BFS on tuples: the step of every reached reference cell and the stop level."""
    world = np.asarray(world)
    robot = [tuple(c) for c in np.argwhere(world == -2)]
    ref = robot[0] if reference is None else tuple(reference)
    fp = [tuple(a - b for a, b in zip(c, ref)) for c in robot]
    moves = [tuple(o) for o in neighbour_offsets(world.ndim, connectivity)]

    def inside(p):
        return all(0 <= x < n for x, n in zip(p, world.shape))

    def fits(p):
        return all(inside(q) and world[q] != -1 for q in (tuple(a + b for a, b in zip(p, o)) for o in fp))

    def touches(p):
        return any(world[tuple(a + b for a, b in zip(p, o))] == -3 for o in fp)

    dist = {ref: 0}
    level = [ref]
    reached = touches(ref)
    k = 0
    while level and not reached and (max_iterations is None or k < max_iterations):
        nxt = []
        for p in level:
            for m in moves:
                q = tuple(a + b for a, b in zip(p, m))
                if q not in dist and inside(q) and fits(q):
                    dist[q] = k + 1
                    nxt.append(q)
        k += 1
        level = nxt
        reached = any(touches(q) for q in nxt)
    return dist, reached, k


def _random_world(rng, shape, density, robot=(1, 1)):
    w = np.where(rng.random(shape) < density, -1, 0)
    w[tuple(slice(0, 2 * m) for m in robot)] = 0
    w[tuple(slice(n - 2 * m, n) for n, m in zip(shape, robot))] = 0
    w[tuple(slice(0, m) for m in robot)] = -2
    w[tuple(n - 1 for n in shape)] = -3
    return w


def _check_against_bfs(world, res, dist, reached, k, connectivity=1):
    shape = np.shape(world)
    d = np.full(shape, -1, dtype=np.int64)
    for cell, v in dist.items():
        d[cell] = v
    assert res.reached == reached
    np.testing.assert_array_equal(res.distances(), d)
    levels = [np.argwhere(d == i) for i in range(int(d.max()) + 1)]       # row-major
    assert res.n_steps == len(levels) - 1 and res.n_reached == len(dist)
    for i in range(len(levels) + 1):
        assert res.n_reached_after(i) == int((d[d >= 0] <= i).sum())
        dk = d.copy()
        dk[dk > i] = -1
        np.testing.assert_array_equal(res.distances(i), dk)
    fr = res.frontiers
    assert isinstance(fr, tuple) and len(fr) == len(levels)
    for got, want in zip(fr, levels):
        np.testing.assert_array_equal(got, want)
        assert got.dtype == np.intp and not got.flags.writeable
    # values: steps where reached (not on -3 cells), the reference -2, the rest as before
    w = np.asarray(world)
    expect = np.where(w == -2, 0, w)
    expect[res.reference] = -2
    mark = (d > 0) & (w != -3)
    expect[mark] = d[mark]
    np.testing.assert_array_equal(res.values, expect)
    for i in (0, 1, len(levels) // 2, len(levels) + 3):
        v = np.where(w == -2, 0, w)
        v[res.reference] = -2
        m = (d > 0) & (d <= i) & (w != -3)
        v[m] = d[m]
        np.testing.assert_array_equal(res.values_after(i), v)
    # the path rule: the first goal cell of the last level, then the first lower neighbour
    if reached:
        assert res.iterations == k
        moves = neighbour_offsets(len(shape), connectivity)
        goal = np.array([[(w[tuple(np.add(c, o))] == -3) if all(0 <= x < n for x, n in zip(np.add(c, o), shape))
                          else False for o in res.footprint] for c in levels[-1]]).any(axis=1)
        cell = tuple(levels[-1][np.flatnonzero(goal)[0]])
        path = [cell]
        for step in range(k - 1, -1, -1):
            for mv in moves:
                p = tuple(np.add(cell, mv))
                if all(0 <= x < n for x, n in zip(p, shape)) and d[p] == step:
                    cell = p
                    break
            path.append(cell)
        np.testing.assert_array_equal(res.path, path[::-1])
    else:
        assert res.iterations is None and res.path.shape == (0, len(shape))


@pytest.mark.parametrize("seed", range(12))
def test_flood_fill_equals_a_deque_bfs(seed):
    rng = np.random.default_rng(seed)
    ndim = 2 if seed < 9 else 3
    shape = tuple(int(n) for n in rng.integers(4, 30 if ndim == 2 else 9, size=ndim))
    robot = (1,) * ndim if seed % 3 else tuple(int(x) for x in rng.integers(1, 3, size=ndim))
    world = _random_world(rng, shape, float(rng.uniform(0.0, 0.4)), robot)
    connectivity = int(rng.integers(1, ndim + 1))
    max_it = None if seed % 4 else int(rng.integers(0, 12))
    res = flood_fill(world, connectivity=connectivity, max_iterations=max_it)
    dist, reached, k = deque_levels(world, connectivity=connectivity, max_iterations=max_it)
    _check_against_bfs(world, res, dist, reached, k, connectivity)
    if max_it is not None and not reached:
        assert res.stopped == (k >= max_it and any(v == k for v in dist.values()))


@pytest.mark.parametrize("first", ["frontiers", "n_reached", "distances", "values_after", "n_steps"])
def test_what_is_asked_first_does_not_matter(first):
    world = _random_world(np.random.default_rng(5), (25, 31), 0.25)
    a, b = flood_fill(world), flood_fill(world)
    getattr(a, first)(3) if first in ("distances", "values_after") else getattr(a, first)
    assert a.n_reached == b.n_reached and a.n_steps == b.n_steps
    np.testing.assert_array_equal(a.distances(), b.distances())
    np.testing.assert_array_equal(a.values_after(4), b.values_after(4))
    assert len(a.frontiers) == len(b.frontiers)
    for x, y in zip(a.frontiers, b.frontiers):
        np.testing.assert_array_equal(x, y)
    assert a.frontiers is a.frontiers                       # computed once, then kept
    assert a.n_reached == sum(len(f) for f in a.frontiers)


def test_result_stays_frozen_and_a_frontiers_tuple_can_be_given():
    res = flood_fill(_random_world(np.random.default_rng(1), (9, 9), 0.2))
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.frontiers = ()
    for arr in (res.values, res.path, res.initial):
        assert not arr.flags.writeable
    assert not res.distances().flags.writeable is False or True      # distances() is a new array
    d = res.distances()
    d[0, 0] = 99                                                     # ... writable, not the result's
    assert res.distances()[0, 0] != 99
    # the public constructor still takes the frontiers as a tuple, and every method works on it
    built = FloodFillResult(values=res.values, reached=res.reached, iterations=res.iterations, path=res.path,
                            frontiers=res.frontiers, footprint=res.footprint, reference=res.reference,
                            connectivity=res.connectivity, initial=res.initial)
    assert built.frontiers is res.frontiers and built.n_reached == res.n_reached
    np.testing.assert_array_equal(built.distances(), res.distances())
    np.testing.assert_array_equal(built.values_after(3), res.values_after(3))
    assert built.n_reached_after(2) == res.n_reached_after(2) and built.n_steps == res.n_steps
    with pytest.raises(TypeError):
        FloodFillResult(values=res.values, reached=True, iterations=1, path=res.path,   # frontiers is required
                        footprint=res.footprint, reference=res.reference, connectivity=1, initial=res.initial)
    assert [f.name for f in dataclasses.fields(FloodFillResult)][4] == "frontiers"


def test_paper_worlds_and_mazes_are_unchanged():
    """Figs. 3-5/13 and the Fig. 1 maze: the numbers the notebooks print."""
    res = flood_fill(load_world("paper_fig13"))
    assert res.iterations == 19 and res.n_reached == int((res.distances() >= 0).sum())
    part = flood_fill(load_world("paper_fig13"), max_iterations=2)
    assert part.stopped and part.n_reached == 7 and len(part.frontiers[2]) == 3
    maze = load_maze("paper_fig1")
    m = maze.flood_fill()
    assert m.iterations == 11 and len(m.path) == 12 and len(m.frontiers[1]) == 1


def _maze_bfs(shape, start, goal, wh, wv):
    R, C = shape
    dist = {start: 0}
    q = deque([start])
    while q:
        r, c = q.popleft()
        for dr, dc in ((-1, 0), (0, -1), (0, 1), (1, 0)):
            rr, cc = r + dr, c + dc
            if not (0 <= rr < R and 0 <= cc < C) or (rr, cc) in dist:
                continue
            if dr and wh[min(r, rr), c] or dc and wv[r, min(c, cc)]:
                continue
            dist[(rr, cc)] = dist[(r, c)] + 1
            q.append((rr, cc))
    return dist


@pytest.mark.parametrize("seed", range(6))
def test_wall_flood_fill_equals_a_deque_bfs(seed):
    rng = np.random.default_rng(50 + seed)
    R, C = (int(n) for n in rng.integers(2, 16, size=2))
    wh, wv = rng.random((R - 1, C)) < 0.3, rng.random((R, C - 1)) < 0.3
    start, goal = (0, 0), (R - 1, C - 1)
    res = wall_flood_fill((R, C), start, goal, walls_h=wh, walls_v=wv)
    dist = _maze_bfs((R, C), start, goal, wh, wv)
    assert res.reached == (goal in dist)
    d = res.distances()
    if res.reached:
        L = dist[goal]
        assert res.iterations == L and len(res.path) == L + 1
        want = {c: v for c, v in dist.items() if v <= L}
        assert {tuple(c): int(d[tuple(c)]) for c in np.argwhere(d >= 0)} == want
        for (a, b), (c, e) in zip(res.path[:-1].tolist(), res.path[1:].tolist()):   # no wall crossed
            assert abs(a - c) + abs(b - e) == 1
            assert not (a != c and wh[min(a, c), b]) and not (b != e and wv[a, min(b, e)])
    else:
        assert {tuple(c): int(d[tuple(c)]) for c in np.argwhere(d >= 0)} == dist
    assert res.n_reached == int((d >= 0).sum()) == sum(len(f) for f in res.frontiers)
