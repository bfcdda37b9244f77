"""The joint-space flood fill written literally: one node at a time, a deque BFS.

This is :func:`scara_lib.cspace.plan_joint_space` as a student would write it
from its description, with plain loops: the nodes of each joint listed one by
one, every node tested when the search first looks at it, a first-in
first-out queue.  It is slow and meant for coarse grids: it is the oracle the
vectorised planner is tested against.

- paper mode: a node is free when the end effector's cell (eqs. 14, 11-13) is
  an obstacle-free cell of the matrix and no moving link's capsule holds the
  centre of an obstacle cell or of a cell outside the matrix
  (:func:`scara_lib.collision.capsule_cells`, the rule of
  :func:`scara_lib.collision.link_occupancy`);
- safe mode: a node is kept when :func:`scara_lib.verify_motion` of it alone
  certifies ``margin``, a move when ``verify_motion`` of the move alone does
  (the moves out of the start node start from the start configuration).
"""
from __future__ import annotations

import math
from collections import deque

import numpy as np

from .collision.cells import capsule_cells
from .collision.motion import verify_motion
from .grid import discretize
from .reference_planner import DIRECTIONS, _cell_of_point, _inside

__all__ = ["literal_axes", "literal_node_is_free", "literal_plan_joint_space"]


def literal_axes(robot, resolution):
    """The nodes of each joint: ``lo + k·h`` with ``h = (hi - lo) / ceil((hi - lo) / step)``, the last one ``hi``.

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> ax = literal_axes(load_robot("cobra600"), (1.0, 1.0, 0.1))
    >>> [len(a) for a in ax], [round(v, 6) for v in ax[2]]
    ([5, 7, 4], [0.0, 0.07, 0.14, 0.21])
    """
    limits = (robot.theta1_limits, robot.theta2_limits, robot.d_limits)
    axes = []
    for (lo, hi), step in zip(limits, resolution):
        if hi <= lo:
            axes.append([lo])
            continue
        k = max(1, math.ceil((hi - lo) / step - 1e-9))
        h = (hi - lo) / k
        axes.append([lo + i * h for i in range(k)] + [hi])
    return axes


def literal_node_is_free(robot, grid, obstacles, q) -> bool:
    """The cell model at one configuration ``q = (θ1, θ2, d)`` (paper mode)."""
    cell = _cell_of_point(grid, robot.fk(*q))
    if not _inside(grid, *cell) or obstacles[cell]:
        return False                              # the end effector on a -1 cell (or off the matrix)
    for name, (p0, p1, radius) in robot.link_segments(*q).items():
        if name == "base":
            continue                              # the base never moves
        for f, c, h in capsule_cells(grid, p0, p1, radius):
            if not _inside(grid, f, c, h) or obstacles[f, c, h]:
                return False
    return True


def literal_plan_joint_space(robot, scene, *, resolution, safe=False, margin=0.0, tolerance=5e-4,
                             goal_tolerance=None, goal=None, start=None):
    """Breadth-first search over the joint grid, loop by loop.

    Returns
    -------
    dict
        ``axes`` (three lists), ``dist`` (n1, n2, n3) int (-1 not reached),
        ``goal_set`` (n1, n2, n3) bool, ``reached``, ``iterations``,
        ``n_expanded``, ``start_node``, ``nodes`` (N, 3) the path and
        ``joints`` (N, 3) (the first one the start configuration), ``tested``
        the nodes whose collision test was run and their verdicts.
    """
    ws = discretize(robot, scene, goal=goal, start=start)
    grid, obstacles = ws.grid, ws.obstacles
    axes = literal_axes(robot, resolution)
    shape = tuple(len(a) for a in axes)
    steps = [(a[-1] - a[0]) / (len(a) - 1) if len(a) > 1 else s for a, s in zip(axes, resolution)]
    if goal_tolerance is None:
        goal_tolerance = 0.5 * ((robot.a + robot.c) * steps[0] + robot.c * steps[1] + steps[2])

    def q_of(node):
        return tuple(axes[k][node[k]] for k in range(3))

    # the start's nearest node, joint by joint
    start_node = tuple(min(range(len(a)), key=lambda i: abs(a[i] - v)) for a, v in zip(axes, ws.start_q))
    # the goal set: every node whose end effector is within the tolerance of the goal
    goal_set = np.zeros(shape, dtype=bool)
    g = np.asarray(ws.goal)
    for i in range(shape[0]):
        for j in range(shape[1]):
            for k in range(shape[2]):
                p = robot.fk(axes[0][i], axes[1][j], axes[2][k])
                goal_set[i, j, k] = math.dist(p, g) <= goal_tolerance

    tested = {}

    def node_ok(node):
        if node not in tested:
            q = q_of(node)
            if safe:
                tested[node] = verify_motion(robot, scene.obstacles, [q], tolerance=tolerance).clearance >= margin
            else:
                tested[node] = literal_node_is_free(robot, grid, obstacles, q)
        return tested[node]

    def move_ok(u, v):
        if not safe:
            return True
        qa = ws.start_q if u == start_node else q_of(u)
        return verify_motion(robot, scene.obstacles, [qa, q_of(v)], tolerance=tolerance).clearance >= margin

    out = {"axes": axes, "goal_set": goal_set, "start_node": start_node, "tested": tested}
    if not safe and not node_ok(start_node):
        raise ValueError("the start node collides")
    dist = {start_node: 0}
    parent = {}
    L = 0 if goal_set[start_node] else None
    if safe and verify_motion(robot, scene.obstacles, [ws.start_q], tolerance=tolerance).clearance < margin:
        L, queue = None, deque()
    else:
        queue = deque([start_node])
    while queue:
        u = queue.popleft()
        if L is not None and dist[u] >= L:
            break                                 # every node of the goal's level has been found
        for mv in DIRECTIONS:
            v = (u[0] + mv[0], u[1] + mv[1], u[2] + mv[2])
            if not all(0 <= v[k] < shape[k] for k in range(3)) or v in dist:
                continue
            if not node_ok(v) or not move_ok(u, v):
                continue
            dist[v] = dist[u] + 1
            parent[v] = u
            queue.append(v)
            if L is None and goal_set[v]:
                L = dist[v]
    D = np.full(shape, -1, dtype=np.int64)
    for node, v in dist.items():
        D[node] = v
    out.update(dist=D, n_expanded=len(dist), reached=L is not None, iterations=L)
    if L is None:
        out.update(nodes=np.zeros((0, 3), np.int64), joints=np.zeros((0, 3)))
        return out
    ends = [n for n, v in dist.items() if v == L and goal_set[n]]
    end = min(ends, key=lambda n: (math.dist(robot.fk(*q_of(n)), g), n))
    path = [end]
    while path[-1] != start_node:
        path.append(parent[path[-1]])
    path.reverse()
    joints = np.array([q_of(n) for n in path])
    joints[0] = ws.start_q
    out.update(nodes=np.array(path, dtype=np.int64), joints=joints)
    return out
