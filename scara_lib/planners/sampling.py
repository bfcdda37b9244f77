"""Sampling-based planning over the joints: RRT-Connect and PRM, every edge certified on the real arm.

The grid planners of the course fill every cell (or joint node) up to the goal.
A *sampling* planner (LaValle, *Planning Algorithms*, ch. 5) draws random
configurations ``q = (θ1, θ2, d)`` inside the joint limits instead, and links
them by straight joint motions — the motion the robot executes between two
waypoints anyway (:mod:`scara_lib.collision.motion`).  Two classics:

- **RRT-Connect** (Kuffner and LaValle, 2000): one tree grows from the start
  configuration, one from the goal's configurations (both elbows, eq. 23).
  Each round draws a sample, *extends* one tree one step toward it
  (:func:`rrt_extend`: the nearest node, then at most ``step`` toward the sample),
  then lets the other tree *connect*: extend toward that new node again and
  again until it gets there (the trees meet: a path) or an obstacle stops it.
  Then the trees *swap* roles.
- **PRM** (probabilistic roadmap, Kavraki et al., 1996): draw free
  configurations in batches, *connect* each to its ``k`` nearest nodes within
  ``radius``, and *search* the graph (Dijkstra) from the start to a goal
  configuration; draw more while none is reached.

The joint metric
----------------
Both measure distances with the bound that :func:`~scara_lib.verify_motion`
samples by (:func:`~scara_lib.collision.max_point_speed`): no point of a link
moves more than

    ``|Δθ1|·R1 + |Δθ2|·R2 + |Δd|``  metres

on a straight joint motion.  So ``step`` and ``radius`` are metres of link
motion, the three joints are comparable (a radian of θ1 moves the arm about
twice as far as a radian of θ2), and the work of certifying an edge is
proportional to its length.

Certification
-------------
A node is kept only when its clearance (:func:`~scara_lib.collision.configuration_clearance`)
is at least the threshold below, and an edge only when
:func:`~scara_lib.collision.certify_segments` accepts its straight motion,
which is ``verify_motion``'s verdict on that motion.  ``safe=True``: every
edge keeps ``margin`` (``verify_motion(...).clearance >= margin``; threshold
``margin + tolerance / 2`` on every sample).  ``safe=False``: every one of
verify_motion's samples at ``tolerance`` is collision-free (clearance ``>= 0``;
between samples the arm may come within ``tolerance / 2`` of touching, so
verify_motion's bound is ``>= -tolerance / 2``).  The path is a chain of
accepted edges, so its whole executed motion is certified.

Randomness: one ``numpy.random.default_rng(seed)`` draws every sample, and
nothing else is random, so the same seed gives the same path, node for node.

Examples
--------
>>> from scara_lib import load_robot, load_scene, verify_motion
>>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
>>> res = plan_sampling(robot, scene, method="rrt_connect", seed=1, safe=True)
>>> res.reached, res.goal_error < 1e-9, verify_motion(robot, scene, res.joints).clearance >= 0
(True, True, True)
>>> res == plan_sampling(robot, scene, method="rrt_connect", seed=1, safe=True)     # repeatable
True
"""
from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..collision.clearance import MOVING_LINKS, configuration_clearance
from ..collision.motion import certify_segments, max_point_speed
from ..data import Scene, as_box_arrays
from ..kinematics import Scara
from .result import (PathResult, Unreached, check_planner_options, elbows_of, empty_path, finish, goal_configurations,
                     goal_problem, mm, unreached_reason)

__all__ = ["METHODS", "SamplingPlanResult", "plan_sampling", "rrt_extend", "metric_weights", "joint_distance"]

#: the methods of :func:`plan_sampling`
METHODS = ("rrt_connect", "prm")

#: RRT-Connect: the outcome of one extension
TRAPPED, ADVANCED, REACHED = "trapped", "advanced", "reached"


# ---------------------------------------------------------------- the metric and the extend step
def metric_weights(robot: Scara) -> np.ndarray:
    """``(R1, R2, 1)``: metres of link motion per radian of θ1, per radian of θ2, per metre of d.

    The lever arms of :func:`~scara_lib.collision.max_point_speed` (module docstring).

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> metric_weights(load_robot("cobra600")).round(3).tolist()
    [0.65, 0.325, 1.0]
    """
    R1, R2 = max_point_speed(robot)
    return np.array([R1, R2, 1.0])


def joint_distance(q_a, q_b, weights) -> np.ndarray:
    """The joint metric: ``sum(weights · |q_a - q_b|)`` over the last axis, metres.

    Parameters
    ----------
    q_a, q_b : array_like, (..., 3)
        Configurations (θ1, θ2, d), broadcast together.
    weights : (3,) array_like
        :func:`metric_weights` of the robot.

    Returns
    -------
    ndarray, (...)

    Examples
    --------
    >>> float(joint_distance([0.0, 0.0, 0.0], [0.1, -0.2, 0.05], [0.65, 0.325, 1.0]))
    0.18
    """
    delta = np.abs(np.asarray(q_a, dtype=float) - np.asarray(q_b, dtype=float))
    return np.sum(np.asarray(weights, dtype=float) * delta, axis=-1)


def rrt_extend(nodes, q_sample, step: float, weights) -> tuple[int, np.ndarray]:
    """RRT's extend step: the node nearest to a sample, and a new configuration at most ``step`` toward it.

    Parameters
    ----------
    nodes : array_like, (M, 3)
        The tree's configurations (θ1, θ2, d), M >= 1.
    q_sample : array_like, (3,)
        The configuration to grow toward.
    step : float
        The longest move, metres of the joint metric (> 0).
    weights : (3,) array_like
        The metric's weights (:func:`metric_weights`).

    Returns
    -------
    nearest : int
        Index of the node nearest to ``q_sample`` by :func:`joint_distance` (the
        first one on a tie).
    q_new : ndarray, (3,)
        ``q_sample`` itself when it is at most ``step`` from the nearest node; else the
        point of the straight motion from the nearest node toward it that is exactly
        ``step`` away (by the same metric).  No collision test: the planner certifies
        the motion ``nodes[nearest] -> q_new`` afterwards.

    Examples
    --------
    >>> w = [1.0, 1.0, 1.0]
    >>> i, q = rrt_extend([[0, 0, 0], [1, 0, 0]], [3.0, 0, 0], 0.5, w)   # nearest: node 1, then 0.5 further
    >>> i, q.tolist()
    (1, [1.5, 0.0, 0.0])
    >>> rrt_extend([[0, 0, 0], [1, 0, 0]], [0.2, 0.1, 0], 0.5, w)[1].tolist()   # close: the sample itself
    [0.2, 0.1, 0.0]
    """
    # validated here, not deep in numpy: this is also the reference of notebook 07's exercise 6
    nodes = _checks.joints(nodes, "nodes")
    q_sample = np.array(_checks.vector(q_sample, "q_sample", 3))
    weights = np.array(_checks.vector(weights, "weights", 3))
    step = _checks.real(step, "step", positive=True, unit="m")
    dist = joint_distance(nodes, q_sample, weights)
    nearest = int(np.argmin(dist))              # argmin: the first of equally near nodes
    if dist[nearest] <= step:                   # close enough: take the sample itself, not a step past it
        return nearest, q_sample.copy()
    # move along the straight joint motion, a fraction step / distance of the way: the metric
    # is a weighted sum of |Δq|, so it scales with the fraction and the new node is exactly step away
    return nearest, nodes[nearest] + (step / dist[nearest]) * (q_sample - nodes[nearest])


# ---------------------------------------------------------------- the result
@dataclass(frozen=True, eq=False, kw_only=True)
class SamplingPlanResult(PathResult):
    """The outcome of :func:`plan_sampling`: a :class:`~scara_lib.planners.result.PathResult` and its graph.

    Attributes (besides those of every result)
    ------------------------------------------
    method : str
        ``"rrt_connect"`` or ``"prm"``.
    seed : int
    n_samples : int
        Random configurations drawn (at most ``max_samples``).
    nodes : ndarray (M, 3)
        Every node the planner kept: both trees (RRT-Connect: the start first, then the
        goal's configurations, then in the order they were added) or the roadmap (PRM:
        the start, the goal's configurations, then the free samples).
    edges : ndarray (E, 2) int
        The certified straight motions between them (``nodes`` indices): the trees'
        (parent, child) links or the roadmap's edges.
    waypoints : ndarray (N, 1) int
        The path as indices into ``nodes``, start first.
    n_checks : int
        Straight motions given to the certifier (accepted or not).
    step, radius : float
        RRT-Connect's extension length and PRM's connection radius (metres of the joint
        metric; the one the method does not use is NaN).
    """

    method: str
    seed: int
    n_samples: int
    nodes: np.ndarray
    edges: np.ndarray
    n_checks: int
    step: float
    radius: float

    _arrays = PathResult._arrays + ("nodes", "edges")
    _move_word = "straight joint motions"

    @property
    def label(self) -> str:
        name = {"rrt_connect": "RRT-Connect", "prm": "PRM"}[self.method]
        return f"{name}, safe" if self.safe else name

    @property
    def n_nodes(self) -> int:
        """Nodes kept (``len(nodes)``)."""
        return int(len(self.nodes))

    def _summary_extra(self) -> str:
        return f", {self.n_samples} samples, {self.n_nodes} nodes"


# ---------------------------------------------------------------- certification
class _Certifier:
    """Decides configurations and straight motions as verify_motion does (module docstring)."""

    def __init__(self, robot, boxes, *, safe: bool, margin: float, tolerance: float):
        self.robot, self.boxes, self.tolerance = robot, boxes, tolerance
        # certify_segments asks every sample for margin + tolerance / 2; safe=False asks for 0
        self.margin = margin if safe else -tolerance / 2
        self.threshold = self.margin + tolerance / 2
        self.n_checks = 0

    def clearance(self, q) -> np.ndarray:
        """Exact clearances of configurations (n, 3) -> (n,)."""
        q = np.asarray(q, dtype=float).reshape(-1, 3)
        return configuration_clearance(self.robot, self.boxes, q[:, 0], q[:, 1], q[:, 2]).clearance

    def motions(self, q_from, cl_from: float, q_to, cl_to) -> np.ndarray:
        """Which straight motions ``q_from -> q_to[m]`` are accepted (their ends' clearances known)."""
        q_to = np.asarray(q_to, dtype=float).reshape(-1, 3)
        self.n_checks += len(q_to)
        return certify_segments(self.robot, self.boxes, q_from, q_to, margin=self.margin, tolerance=self.tolerance,
                                clearance_from=cl_from, clearance_to=np.asarray(cl_to, dtype=float).reshape(-1))


def _sample(rng, lo: np.ndarray, hi: np.ndarray, n: int | None = None) -> np.ndarray:
    """Uniform configurations in the box of the joint limits: (3,) or (n, 3)."""
    return rng.uniform(lo, hi, size=None if n is None else (n, 3))


# ---------------------------------------------------------------- RRT-Connect
class _Trees:
    """Both trees of RRT-Connect in one list of nodes: each node has a configuration, its exact
    clearance, a parent (-1 for a root) and the tree it belongs to (0 grows from the start,
    1 from the goal's configurations)."""

    def __init__(self):
        self.q = np.empty((256, 3))
        self.clearance = np.empty(256)
        self.parent = np.empty(256, dtype=np.int64)
        self.tree = np.empty(256, dtype=np.int64)
        self.n = 0
        self.attempts = 0                               # extensions tried (the search's effort)

    def add(self, q, clearance: float, parent: int, tree: int) -> int:
        if self.n == len(self.q):                       # full: double the storage
            for name in ("q", "clearance", "parent", "tree"):
                a = getattr(self, name)
                setattr(self, name, np.concatenate([a, np.empty_like(a)]))
        self.q[self.n], self.clearance[self.n], self.parent[self.n], self.tree[self.n] = q, clearance, parent, tree
        self.n += 1
        return self.n - 1

    def members(self, tree: int) -> np.ndarray:
        """Indices of the nodes of one tree."""
        return np.flatnonzero(self.tree[:self.n] == tree)

    def branch(self, i: int) -> list[int]:
        """Node ``i`` and its ancestors, up to its root."""
        out = [i]
        while self.parent[out[-1]] >= 0:
            out.append(int(self.parent[out[-1]]))
        return out


def _extend(trees: _Trees, tree: int, q_target, step, weights, cert: _Certifier) -> tuple[str, int]:
    """One step of ``tree`` toward ``q_target``: (REACHED | ADVANCED | TRAPPED, the node it ends at)."""
    members = trees.members(tree)
    k, q_new = rrt_extend(trees.q[members], q_target, step, weights)
    near = int(members[k])
    if np.array_equal(q_new, trees.q[near]):            # the target is a node already: nothing to add
        return REACHED, near
    trees.attempts += 1
    cl_new = float(cert.clearance(q_new)[0])
    if cl_new < cert.threshold or not cert.motions(trees.q[near], trees.clearance[near], q_new, cl_new)[0]:
        return TRAPPED, near                            # the step is blocked: the tree stays as it was
    i = trees.add(q_new, cl_new, near, tree)
    # rrt_extend returns the target itself when it is within step: then the tree got there
    return (REACHED if np.array_equal(q_new, q_target) else ADVANCED), i


def _connect(trees: _Trees, tree: int, q_target, step, weights, cert: _Certifier) -> tuple[str, int]:
    """RRT-Connect's greedy step: extend ``tree`` toward ``q_target`` until it gets there or is stopped."""
    while True:
        status, i = _extend(trees, tree, q_target, step, weights, cert)
        if status != ADVANCED:
            return status, i


def _rrt_connect(q_start, cl_start, goals, goal_cl, rng, lo, hi, *, max_samples, step, weights, cert):
    """Grow the two trees; returns (the path as node indices or None, samples drawn, the trees)."""
    trees = _Trees()
    trees.add(q_start, cl_start, -1, 0)
    for q, cl in zip(goals, goal_cl):                   # the goal tree has a root per goal configuration
        trees.add(q, cl, -1, 1)
    grow, other = 0, 1                                  # the tree extended toward the sample, and the other
    for n in range(1, max_samples + 1):
        q_rand = _sample(rng, lo, hi)
        status, i = _extend(trees, grow, q_rand, step, weights, cert)
        if status != TRAPPED:
            # the other tree tries to reach the new node (or the node the step ended at)
            status, j = _connect(trees, other, trees.q[i], step, weights, cert)
            if status == REACHED:
                # i and j are the same configuration, one in each tree: join the two branches
                from_start, to_goal = (i, j) if grow == 0 else (j, i)
                return trees.branch(from_start)[::-1] + trees.branch(to_goal)[1:], n, trees
        grow, other = other, grow                       # swap: the trees take turns to explore
    return None, max_samples, trees


# ---------------------------------------------------------------- PRM
class _Roadmap:
    """PRM's graph: configurations, their clearances, and certified edges (adjacency lists with
    the joint distance as cost).  Nodes 0 .. n_fixed - 1 are the start and the goal's
    configurations."""

    def __init__(self, q, clearance):
        self.q = np.array(q, dtype=float).reshape(-1, 3)
        self.clearance = np.array(clearance, dtype=float).reshape(-1)
        self.adjacent: list[dict[int, float]] = [{} for _ in range(len(self.q))]
        self.tried: set[tuple[int, int]] = set()       # pairs already given to the certifier

    def add(self, q, clearance) -> range:
        first = len(self.q)
        self.q = np.concatenate([self.q, q])
        self.clearance = np.concatenate([self.clearance, clearance])
        self.adjacent += [{} for _ in range(len(q))]
        return range(first, len(self.q))

    def edges(self) -> np.ndarray:
        return np.array([(i, j) for i, nb in enumerate(self.adjacent) for j in nb if i < j],
                        dtype=np.int64).reshape(-1, 2)


def _connect_roadmap(roadmap: _Roadmap, new, k: int, radius: float, weights, cert: _Certifier) -> None:
    """Link each new node to its ``k`` nearest nodes within ``radius`` by certified straight motions."""
    for i in new:
        dist = joint_distance(roadmap.q, roadmap.q[i], weights)
        order = np.argsort(dist, kind="stable")         # stable: equal distances in index order
        near = [int(j) for j in order if j != i and dist[j] <= radius][:k]
        # a pair is certified once, whichever of its nodes asks
        near = [j for j in near if (min(i, j), max(i, j)) not in roadmap.tried]
        if not near:
            continue
        roadmap.tried.update((min(i, j), max(i, j)) for j in near)
        ok = cert.motions(roadmap.q[i], roadmap.clearance[i], roadmap.q[near], roadmap.clearance[near])
        for j, accepted in zip(near, ok):
            if accepted:
                roadmap.adjacent[i][j] = roadmap.adjacent[j][i] = float(dist[j])


def _shortest_path(roadmap: _Roadmap, start: int, goals: set[int]) -> tuple[list[int] | None, int]:
    """Dijkstra from ``start`` to the nearest of ``goals`` (joint metric): (nodes or None, nodes settled)."""
    best = {start: 0.0}
    parent = {start: -1}
    heap = [(0.0, start)]
    settled = set()
    while heap:
        d, i = heapq.heappop(heap)
        if i in settled:
            continue                                    # an older, longer entry of a node settled already
        settled.add(i)
        if i in goals:
            path = [i]
            while parent[path[-1]] >= 0:
                path.append(parent[path[-1]])
            return path[::-1], len(settled)
        for j, cost in roadmap.adjacent[i].items():
            if d + cost < best.get(j, math.inf):
                best[j], parent[j] = d + cost, i
                heapq.heappush(heap, (d + cost, j))
    return None, len(settled)


def _prm(q_start, cl_start, goals, goal_cl, rng, lo, hi, *, max_samples, k, radius, batch, weights, cert):
    """Sample, connect, search, and sample more while no goal is reached; returns
    (path as node indices or None, samples drawn, roadmap, nodes settled by the last search)."""
    roadmap = _Roadmap(np.vstack([q_start, goals]), np.concatenate([[cl_start], goal_cl]))
    goal_nodes = set(range(1, 1 + len(goals)))
    _connect_roadmap(roadmap, range(len(roadmap.q)), k, radius, weights, cert)
    drawn = 0
    while True:
        path, settled = _shortest_path(roadmap, 0, goal_nodes)
        if path is not None or drawn >= max_samples:
            return path, drawn, roadmap, settled
        qs = _sample(rng, lo, hi, min(batch, max_samples - drawn))
        drawn += len(qs)
        cl = cert.clearance(qs)
        free = cl >= cert.threshold                     # a node below the threshold fails every motion from it
        new = roadmap.add(qs[free], cl[free])
        _connect_roadmap(roadmap, new, k, radius, weights, cert)


# ---------------------------------------------------------------- the planner
def _start_collision(robot: Scara, boxes, q) -> str:
    cc = configuration_clearance(robot, boxes, *q)
    return (f"start configuration (θ1 = {math.degrees(q[0]):.2f}°, θ2 = {math.degrees(q[1]):.2f}°, d = {q[2]:.4f} m) "
            f"collides: {MOVING_LINKS[int(cc.link)]} is {mm(-float(cc.clearance))} into "
            f"{boxes.names[int(cc.box)]!r}")


def plan_sampling(robot: Scara, scene: Scene, *, method: str = "rrt_connect", seed: int = 0, safe: bool = True,
                  margin: float = 0.0, tolerance: float = 5e-4, max_samples: int = 2000, step: float = 0.3,
                  radius: float = 0.5, k: int = 10, batch: int = 100, goal=None, start=None,
                  allow_robot_mismatch: bool = False) -> SamplingPlanResult:
    """Plan from the start configuration to the goal with RRT-Connect or a PRM (module docstring).

    Parameters
    ----------
    robot : Scara
    scene : Scene
    method : {"rrt_connect", "prm"}
    seed : int
        Seed of ``numpy.random.default_rng``, >= 0: the same seed gives the same path.
    safe, margin, tolerance
        ``safe=True``: every edge keeps ``margin`` metres as
        :func:`~scara_lib.verify_motion` certifies it at ``tolerance``; ``safe=False``
        (``margin`` must be 0): every one of verify_motion's samples is collision-free.
    max_samples : int
        The budget: random configurations drawn (RRT-Connect: one per round; PRM:
        free or not) before giving up.
    step : float
        RRT-Connect: the longest extension, metres of the joint metric
        (:func:`joint_distance`).
    radius, k : float, int
        PRM: each node is linked to its ``k`` nearest nodes within ``radius`` (metres
        of the joint metric).
    batch : int
        PRM: samples drawn between two graph searches.
    goal, start, allow_robot_mismatch
        As for :func:`scara_lib.plan`: override the scene's goal (x, y, z) and start
        configuration (θ1, θ2, d).

    Returns
    -------
    SamplingPlanResult
        ``joints`` begins at the start configuration itself and ends exactly at one of
        the goal's configurations (eq. 23); ``reached=False`` with ``reason`` when the
        start or the goal is not free, or when the budget runs out (``reason_code``
        ``Unreached.BUDGET``; the reason then says that more samples may succeed).

    Raises
    ------
    ValueError
        A bad ``method``, ``seed``, ``margin``, budget or length (InputError), a start
        outside the joint limits, or (``safe=False``) a start that collides.
    """
    try:                                                # every bad option is an InputError (a ValueError)
        _, safe, margin, tolerance, _ = check_planner_options(robot, scene, 10.0, safe, margin, tolerance, None,
                                                              allow_robot_mismatch)
        if not isinstance(method, str) or method not in METHODS:
            raise _checks.InputError(f"method must be one of {', '.join(map(repr, METHODS))}, "
                                     f"got {_checks.show(method)}")
        seed = _checks.integer(seed, "seed", nonneg=True)
        max_samples = _checks.integer(max_samples, "max_samples", positive=True)
        step = _checks.real(step, "step", positive=True, unit="metres")
        radius = _checks.real(radius, "radius", positive=True, unit="metres")
        k = _checks.integer(k, "k", positive=True)
        batch = _checks.integer(batch, "batch", positive=True)
        goal = scene.goal if goal is None else _checks.vector(goal, "goal", 3, what="numbers (x, y, z) in metres")
        q_start = np.array(scene.start if start is None else
                           _checks.vector(start, "start", 3, what="numbers (θ1, θ2 in radians, d in metres)"))
    except _checks.InputError:
        raise
    except ValueError as exc:
        raise _checks.InputError(str(exc)) from None
    if not robot.joints_within_limits(*q_start):
        raise ValueError(f"start configuration (θ1 = {math.degrees(q_start[0]):.2f}°, θ2 = "
                         f"{math.degrees(q_start[1]):.2f}°, d = {q_start[2]:.4f} m) is outside the joint limits")
    t0 = time.perf_counter()
    boxes = as_box_arrays(scene.obstacles)
    cert = _Certifier(robot, boxes, safe=safe, margin=margin, tolerance=tolerance)
    weights = metric_weights(robot)
    lo, hi = (np.array([robot.theta1_limits[s], robot.theta2_limits[s], robot.d_limits[s]]) for s in (0, 1))

    # the start and the goal's configurations (both elbows) must be free themselves
    problem = None
    cl_start = float(cert.clearance(q_start)[0])
    if cl_start < cert.threshold:
        if not safe:
            raise ValueError(_start_collision(robot, boxes, q_start))
        problem = (Unreached.START_BELOW_MARGIN, mm(cl_start))
    goal_q, goal_valid, goal_reason = goal_configurations(robot, goal)
    goal_cl = np.where(goal_valid, cert.clearance(np.nan_to_num(goal_q)), -np.inf)
    goal_ok = goal_valid & (goal_cl >= cert.threshold)
    if goal_ok.all() and np.array_equal(goal_q[0], goal_q[1]):
        goal_ok[1] = False                              # the stretched arm: both solutions are one configuration
    if problem is None and not goal_ok.any():
        problem = goal_problem(robot, boxes, goal, goal_valid & (goal_cl >= cert.threshold), goal_reason)
    goals, goals_cl = goal_q[goal_ok], goal_cl[goal_ok]
    t1 = time.perf_counter()

    rng = np.random.default_rng(seed)
    ids, drawn, nodes, edges, n_expanded = None, 0, np.array([q_start]), np.zeros((0, 2), np.int64), 0
    if problem is None and method == "rrt_connect":
        ids, drawn, trees = _rrt_connect(q_start, cl_start, goals, goals_cl, rng, lo, hi, max_samples=max_samples,
                                         step=step, weights=weights, cert=cert)
        nodes = trees.q[:trees.n].copy()
        child = np.flatnonzero(trees.parent[:trees.n] >= 0)
        edges = np.stack([trees.parent[child], child], axis=1)
        n_expanded = trees.attempts
    elif problem is None:
        ids, drawn, roadmap, n_expanded = _prm(q_start, cl_start, goals, goals_cl, rng, lo, hi,
                                               max_samples=max_samples, k=k, radius=radius, batch=batch,
                                               weights=weights, cert=cert)
        nodes, edges = roadmap.q, roadmap.edges()
    t2 = time.perf_counter()

    common = dict(method=method, seed=seed, n_samples=int(drawn), nodes=nodes, edges=edges.astype(np.int64),
                  n_checks=cert.n_checks, step=step if method == "rrt_connect" else math.nan,
                  radius=radius if method == "prm" else math.nan, goal=tuple(float(v) for v in goal), safe=safe,
                  margin=float(margin), tolerance=float(tolerance), n_reached=int(len(nodes)),
                  n_expanded=int(n_expanded))
    timings = {"setup": t1 - t0, "search": t2 - t1}
    if ids is None:
        if problem is not None:
            code, detail = problem
            reason = unreached_reason(code, safe=safe, margin=margin, detail=detail)
        else:
            code = Unreached.BUDGET
            what = "the trees did not meet" if method == "rrt_connect" else "the roadmap links no goal to the start"
            reason = (f"the budget ran out: {what} after {drawn} samples ({len(nodes)} nodes); the goal may still "
                      "be reachable: try more samples (max_samples), another seed or another step")
        return SamplingPlanResult(reached=False, reason=reason, reason_code=code, **empty_path(1), **common,
                                  timings={**timings, "verify": 0.0})
    joints = nodes[ids].copy()                          # the start and the goal configuration exactly, at the ends
    path = finish(robot, boxes, np.array(ids, dtype=np.int64)[:, None], joints, elbows_of(joints), tolerance, safe,
                  margin)
    t3 = time.perf_counter()
    return SamplingPlanResult(reached=True, reason="", reason_code=None, iterations=len(ids) - 1, **path, **common,
                              timings={**timings, "verify": t3 - t2})
