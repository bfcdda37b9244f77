"""The paper's SCARA algorithm written literally: Steps 1-7 with plain loops.

This is what a student reads next to the pseudocode of the section
"Modified flood fill applied to Scara robot".  Every cell is tested the way
the paper describes: one inverse kinematics (eq. 23) and one placement of the
links (eqs. 15-17) per cell and solution, the links mapped to cells
(eqs. 11-13), the cell refused if one of them is -1 or outside the matrix.

It is slow (pure Python) and meant for small grids: it is the oracle that
:func:`scara_lib.planner.plan` is tested against.
"""
from __future__ import annotations

import math

import numpy as np

from .grid import WorkspaceGrid
from .kinematics import Scara, numeric, solution_of

__all__ = ["cell_is_free", "literal_plan", "literal_discretize", "in_crossover_band"]

# The constants below are read from the paper's text, not imported from the
# fast planner, so that a slip there cannot hide in its oracle.
#: "a displacement ... in all the directions": one step along one of the three axes
DIRECTIONS = ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))
#: "a range of 10 degrees in a positive and negative direction" around 0° and 180°
BAND_DEG = 10.0
#: a cell centre exactly on a capsule's surface counts as inside (m²)
ON_SURFACE = 1e-12
#: band edges: acos near ±1 rounds by ~1e-8 rad, so an edge gets 1e-7 rad of slack
BAND_SLACK_DEG = math.degrees(1e-7)


def in_crossover_band(theta2: float, band_deg: float = BAND_DEG) -> bool:
    """θ2 (radians) within ±band_deg of 0° or 180°: where the two matrices meet.

    Examples
    --------
    >>> [in_crossover_band(math.radians(t)) for t in (0, 9.9, 10.1, 90, 175, -180)]
    [True, True, False, False, True, True]
    """
    t = abs(math.degrees(theta2))
    return t <= band_deg + BAND_SLACK_DEG or t >= 180.0 - band_deg - BAND_SLACK_DEG


def _point_of_cell(grid, f, c, h):
    """Eqs. 19-22: the cell's centre in frame 0, with the true inverse of T0."""
    p_e = np.array([f * grid.relation, c * grid.relation, h * grid.dz, 1.0])     # eqs. 19-21
    T0_inv = numeric()["T0_inverse"](grid.c1, grid.c2, grid.c3)                  # eq. 22, corrected
    return (T0_inv @ p_e)[:3]


def _cell_of_point(grid, p0):
    """Eqs. 14, 11-13: the frame-0 point in "e", divided by the relation and rounded."""
    T0 = numeric()["T0"](grid.c1, grid.c2, grid.c3)
    x_e, y_e, z_e = (T0 @ np.append(np.asarray(p0, float), 1.0))[:3]
    return (_nearest(x_e / grid.relation), _nearest(y_e / grid.relation), _nearest(z_e / grid.dz))


def _nearest(q):
    """Round to the nearest index; within 1e-9 of a cell edge, on the edge, then half to even."""
    edge = math.floor(q) + 0.5
    if abs(q - edge) < 1e-9:
        q = edge
    return int(round(q))          # Python's round: half to even, like numpy's rint


def _inside(grid, f, c, h):
    F, C, H = grid.shape
    return 0 <= f < F and 0 <= c < C and 0 <= h < H


def literal_discretize(robot: Scara, scene, *, goal=None, start=None):
    """Figs. 9-12 cell by cell: the grid's geometry, the obstacle cells, the start and goal cells.

    A cell is an obstacle (-1) when a box overlaps the cell's volume with
    positive volume.  The grid's size and offsets (c1, c2, c3, dz) are taken
    from :meth:`WorkspaceGrid.for_robot`; everything that is put in it is
    computed here, one cell at a time.

    Returns
    -------
    dict
        ``grid``, ``obstacles`` (F, C, H) bool, ``start_q``, ``start_cell``,
        ``start_elbow`` (1 or 2), ``goal_cell``.
    """
    goal = scene.goal if goal is None else tuple(goal)
    start = scene.start if start is None else tuple(start)
    grid = WorkspaceGrid.for_robot(robot, scene.cell_size, c1=scene.c1, c2=scene.c2)
    F, C, H = grid.shape
    half = np.array([grid.relation, grid.relation, grid.dz]) / 2
    obstacles = np.zeros((F, C, H), dtype=bool)
    for f in range(F):
        for c in range(C):
            for h in range(H):
                centre = _point_of_cell(grid, f, c, h)
                for box in scene.obstacles:
                    lo, hi = np.asarray(box.lo), np.asarray(box.hi)
                    overlap = np.minimum(hi, centre + half) - np.maximum(lo, centre - half)
                    if np.all(overlap > 1e-9):
                        obstacles[f, c, h] = True
                        break
    return {"grid": grid, "obstacles": obstacles, "start_q": start,
            "start_cell": _cell_of_point(grid, robot.fk(*start)),
            "start_elbow": int(solution_of(start[1])), "goal_cell": _cell_of_point(grid, goal)}


def _cells_of_capsule(grid, p0, p1, radius):
    """The cells whose centres lie inside a capsule given in frame 0 (eqs. 14, 11-13)."""
    T0 = numeric()["T0"](grid.c1, grid.c2, grid.c3)
    pe0, pe1 = ((T0 @ np.append(np.asarray(p, float), 1.0))[:3] for p in (p0, p1))
    size = np.array([grid.relation, grid.relation, grid.dz])
    lo = np.floor((np.minimum(pe0, pe1) - radius) / size).astype(int) - 1
    hi = np.ceil((np.maximum(pe0, pe1) + radius) / size).astype(int) + 1
    axis = pe1 - pe0
    L2 = float(axis @ axis)
    cells = []
    for f in range(lo[0], hi[0] + 1):
        for c in range(lo[1], hi[1] + 1):
            for h in range(lo[2], hi[2] + 1):
                centre = np.array([f, c, h]) * size
                t = 0.0 if L2 == 0 else min(1.0, max(0.0, float((centre - pe0) @ axis) / L2))
                gap = centre - pe0 - t * axis
                if float(gap @ gap) <= radius * radius + ON_SURFACE:
                    cells.append((f, c, h))
    return cells


def cell_is_free(robot: Scara, grid, obstacles: np.ndarray, cell, solution: int):
    """The collision test of Steps 3 and 5 for one cell and one solution.

    Parameters
    ----------
    robot : Scara
    grid : WorkspaceGrid
    obstacles : ndarray of bool, (F, C, H)
    cell : (f, c, h)
    solution : 1 or 2

    Returns
    -------
    free : bool
    q : (θ1, θ2, d) or None
        The joints of that solution at the cell's point.
    """
    f, c, h = cell
    if obstacles[f, c, h]:
        return False, None
    # eqs. 19-22: the cell's point in frame 0 (with the true inverse of T0)
    x0, y0, z0 = _point_of_cell(grid, f, c, h)
    # eq. 23: [θ1, θ2, d, err1, θ12, θ22, err2] = invk(x0n, y0n, z0n)
    q, valid, _ = robot.ik(x0, y0, z0)
    k = int(solution) - 1
    if not valid[k]:
        return False, None                     # unreachable or beyond a joint limit
    theta1, theta2, d = (float(v) for v in q[k])
    # eqs. 15-17: the links placed with these joints, then eqs. 11-13: their cells
    for name, (p0, p1, radius) in robot.link_segments(theta1, theta2, d).items():
        if name == "base":
            continue                           # the base never moves
        for (fi, ci, hi) in _cells_of_capsule(grid, p0, p1, radius):
            if not _inside(grid, fi, ci, hi) or obstacles[fi, ci, hi]:
                return False, None             # a link on a -1 cell, or out of the matrix
    return True, (theta1, theta2, d)


def literal_plan(robot: Scara, scene, *, goal=None, start=None, crossover_deg: float = BAND_DEG):
    """Steps 1-7 of the paper, loop by loop.

    Returns
    -------
    dict
        ``values`` (2, F, C, H) the two filled matrices, ``free`` (2, F, C, H)
        the collision test of every cell, ``cross`` (F, C, H) the cells where
        both matrices are free and θ2 is in the band, ``reached``, ``iterations``,
        ``cells`` (N, 4) the path (f, c, h, T) and ``switches``.
    """
    ws = literal_discretize(robot, scene, goal=goal, start=start)
    grid, obstacles = ws["grid"], ws["obstacles"]
    F, C, H = grid.shape
    goal_cell, start_cell = ws["goal_cell"], ws["start_cell"]
    start_k = ws["start_elbow"] - 1
    for name, cell in (("start", start_cell), ("goal", goal_cell)):
        if not _inside(grid, *cell):
            raise ValueError(f"{name} cell {cell} is outside the matrix")
    # Fig. 12: -1 obstacles, -2 the start (its solution's matrix), -3 the goal (both)
    values = np.where(obstacles, -1, 0).astype(np.int32)
    values = np.stack([values, values.copy()])
    values[(slice(None),) + goal_cell] = -3
    values[(start_k,) + start_cell] = -2
    free = np.zeros((2, F, C, H), dtype=bool)
    theta2 = np.full((2, F, C, H), np.nan)
    for f in range(F):
        for c in range(C):
            for h in range(H):
                for k in (0, 1):
                    ok, q = cell_is_free(robot, grid, obstacles, (f, c, h), k + 1)
                    free[k, f, c, h] = ok
                    if ok:
                        theta2[k, f, c, h] = q[1]
    if not free[(start_k,) + start_cell]:
        raise ValueError("start configuration collides")
    steps = np.zeros((2, F, C, H), dtype=np.int64) - 1  # steps taken to reach a cell; -1: not yet
    steps[(start_k,) + start_cell] = 0

    def in_band(f, c, h):
        # the paper compares θ2 with 0° and 180° (both solutions' θ2 must be valid)
        t = theta2[0, f, c, h]
        return bool(free[0, f, c, h] and free[1, f, c, h] and in_crossover_band(t, crossover_deg))

    # Step 1: an integer variable equal to 0
    variable = 0
    reached = False
    while True:
        found_any = False
        # Steps 2-3 for "solution 1", then Steps 4-5 for "solution 2"
        for k in (0, 1):
            for f in range(F):
                for c in range(C):
                    for h in range(H):
                        if steps[k, f, c, h] != variable:
                            continue
                        found_any = True
                        for mv in DIRECTIONS:
                            n = (f + mv[0], c + mv[1], h + mv[2])
                            if not (0 <= n[0] < F and 0 <= n[1] < C and 0 <= n[2] < H):
                                continue
                            # only cells that do not collide and are still zero are marked
                            if free[(k,) + n] and steps[(k,) + n] < 0:
                                steps[(k,) + n] = variable + 1
                                # θ2 in the band: mark the same position in the other matrix
                                if in_band(*n) and steps[(1 - k,) + n] < 0:
                                    steps[(1 - k,) + n] = variable + 1
                                if n == goal_cell:
                                    reached = True   # finish this iteration, then go to Step 7
        if reached:
            break
        if not found_any:
            break                                # no cell with the variable in either matrix
        # Step 6: variable = variable + 1
        variable += 1
    mark = steps > 0
    values[mark] = steps[mark]
    band = np.array([[[in_band(f, c, h) for h in range(H)] for c in range(C)] for f in range(F)], dtype=bool)
    out = {"values": values, "free": free, "cross": band, "reached": reached, "iterations": None,
           "cells": np.zeros((0, 4), dtype=np.int64), "switches": 0}
    if not reached:
        return out
    L = variable + 1
    # Step 7: from the goal, move to a cell one lower; change matrix (T) where
    # no lower cell exists in the current one.  Counting changes first, so that
    # among the shortest paths the one with the fewest elbow changes is taken.
    INF = 10**9
    best = np.full((2, F, C, H), INF, dtype=np.int64)
    best[(start_k,) + start_cell] = 0
    for v in range(1, L + 1):
        for k in (0, 1):
            for f in range(F):
                for c in range(C):
                    for h in range(H):
                        if steps[k, f, c, h] != v:
                            continue
                        for mv in DIRECTIONS:
                            p = (f - mv[0], c - mv[1], h - mv[2])
                            if 0 <= p[0] < F and 0 <= p[1] < C and 0 <= p[2] < H and steps[(k,) + p] == v - 1:
                                best[k, f, c, h] = min(best[k, f, c, h], best[(k,) + p])
        for k in (0, 1):
            for f in range(F):
                for c in range(C):
                    for h in range(H):
                        if steps[k, f, c, h] == v and steps[1 - k, f, c, h] == v and in_band(f, c, h):
                            best[k, f, c, h] = min(best[k, f, c, h], best[1 - k, f, c, h] + 1)
    ends = [k for k in (0, 1) if steps[(k,) + goal_cell] == L]
    k = min(ends, key=lambda kk: (best[(kk,) + goal_cell], kk))
    cur, v = goal_cell, L
    path = [cur + (k + 1,)]
    while not (v == 0 and k == start_k and cur == start_cell):
        moved = False
        for mv in DIRECTIONS:
            p = (cur[0] - mv[0], cur[1] - mv[1], cur[2] - mv[2])
            if (0 <= p[0] < F and 0 <= p[1] < C and 0 <= p[2] < H and steps[(k,) + p] == v - 1
                    and best[(k,) + p] == best[(k,) + cur]):
                cur, v, moved = p, v - 1, True
                break
        if not moved:
            k = 1 - k                            # same position, the opposite matrix
        path.append(cur + (k + 1,))
    cells = np.array(path[::-1], dtype=np.int64)
    out.update(iterations=L, cells=cells, switches=int(np.count_nonzero(np.diff(cells[:, 3]))))
    return out
