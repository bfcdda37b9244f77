"""Sampling-based planning over the joints (scara_lib.planners.sampling): RRT-Connect and PRM.

Every safe path is re-checked by verify_motion (a path of certified edges must keep the margin as a
whole), starts at the start configuration itself and ends exactly at one of the goal's inverse
kinematics; a plain RRT written here loop by loop is the oracle of the library's extend step; the
result is repeatable by seed.  Small budgets and seeds that succeed keep the file to a few seconds.
"""
from __future__ import annotations

import functools
import math
import pickle

import numpy as np
import pytest

from scara_lib import load_robot, load_scene, verify_motion
from scara_lib._checks import InputError
from scara_lib.collision.clearance import configuration_clearance
from scara_lib.planners.result import PathResult, Unreached, goal_configurations
from scara_lib.planners.sampling import (METHODS, SamplingPlanResult, joint_distance, metric_weights, plan_sampling,
                                         rrt_extend)
from scara_lib.smoothing import shortcut

#: (scene, method, seed, margin m, options): seeds that succeed within the budget in well under a
#: second (fig15: the teaching SCARA must change elbow at full reach; the Cobra ring: an elbow change too)
CASES = (("fig15_elbow_change", "rrt_connect", 0, 0.0, (("step", 0.4),)),
         ("fig15_elbow_change", "prm", 0, 0.0, (("radius", 0.8), ("batch", 50))),
         ("cobra600_elbow_ring", "rrt_connect", 5, 0.01, ()), ("cobra600_elbow_ring", "prm", 0, 0.01, ()),
         ("cobra600_elbow_ring", "rrt_connect", 7, 0.01, ()), ("cobra600_elbow_ring", "prm", 2, 0.01, ()))


@functools.lru_cache(maxsize=None)
def _setup(name):
    scene = load_scene(name)
    return load_robot(scene.robot), scene


@functools.lru_cache(maxsize=None)
def _plan(name, method, seed, margin, options=(), safe=True):
    robot, scene = _setup(name)
    return plan_sampling(robot, scene, method=method, seed=seed, safe=safe, margin=margin, **dict(options))


@pytest.mark.parametrize("name, method, seed, margin, options", CASES)
def test_safe_path_is_certified_and_joins_the_start_to_the_goal(name, method, seed, margin, options):
    robot, scene = _setup(name)
    res = _plan(name, method, seed, margin, options)
    assert isinstance(res, SamplingPlanResult) and isinstance(res, PathResult)
    assert res.reached and res.reason == "" and res.reason_code is None
    q = np.asarray(res.joints)
    # the start configuration itself, and exactly one of the goal's configurations (both elbows allowed)
    assert np.array_equal(q[0], scene.start)
    goal_q, valid, _ = goal_configurations(robot, scene.goal)
    assert any(v and np.array_equal(q[-1], g) for g, v in zip(goal_q, valid))
    assert np.linalg.norm(robot.fk(*q[-1]) - np.asarray(scene.goal)) < 1e-9 and res.goal_error < 1e-9
    # the whole executed motion, re-checked independently
    check = verify_motion(robot, scene, q, tolerance=res.tolerance)
    assert check.safe and check.clearance >= margin
    assert res.clearance == check.clearance
    assert robot.joints_within_limits(*q.T).all()
    # the bookkeeping: the waypoints index the nodes, the path is a chain of the graph's edges
    assert np.array_equal(res.nodes[res.waypoints[:, 0]], q)
    # (by configuration: where RRT-Connect's trees meet, one configuration is a node of each tree)
    motions = {tuple(np.r_[res.nodes[a], res.nodes[b]]) for e in res.edges for a, b in (e, e[::-1])}
    assert all(tuple(np.r_[qa, qb]) in motions for qa, qb in zip(q[:-1], q[1:]))
    assert res.iterations == len(q) - 1 and res.n_nodes == len(res.nodes) and res.n_samples <= 2000
    assert res.switches % 2 == 1                   # both scenes need the other elbow at the goal
    assert res.label in ("RRT-Connect, safe", "PRM, safe")


@pytest.mark.parametrize("name, method, seed, margin, options", CASES[:4])
def test_shortcut_works_on_the_output(name, method, seed, margin, options):
    robot, scene = _setup(name)
    res = _plan(name, method, seed, margin, options)
    short = shortcut(robot, scene, res.joints, margin=margin)
    assert short.clearance >= margin and short.kept[0] == 0 and short.kept[-1] == len(res.joints) - 1
    assert np.array_equal(short.joints[-1], res.joints[-1]) and len(short.joints) <= len(res.joints)


def test_every_edge_of_the_graph_is_certified_and_as_long_as_allowed():
    """Not only the path: each tree link (at most ``step``) and roadmap edge (at most ``radius``)."""
    for method, seed in (("rrt_connect", 5), ("prm", 0)):
        robot, scene = _setup("cobra600_elbow_ring")
        res = _plan("cobra600_elbow_ring", method, seed, 0.01)
        w = metric_weights(robot)
        a, b = res.nodes[res.edges[:, 0]], res.nodes[res.edges[:, 1]]
        length = joint_distance(a, b, w)
        limit = res.step if method == "rrt_connect" else res.radius
        assert len(res.edges) > 0 and np.all(length <= limit + 1e-12)
        for qa, qb in zip(a[::3], b[::3]):        # every third edge, by verify_motion itself
            assert verify_motion(robot, scene, [qa, qb]).clearance >= 0.01


def test_unsafe_mode_keeps_every_sample_free():
    """safe=False: every sample verify_motion takes is collision-free (its bound then >= -tolerance / 2)."""
    robot, scene = _setup("cobra600_elbow_ring")
    res = _plan("cobra600_elbow_ring", "rrt_connect", 5, 0.0, (), False)
    check = verify_motion(robot, scene, res.joints, tolerance=res.tolerance)
    assert res.reached and not res.safe and res.label == "RRT-Connect"
    assert check.worst.clearance >= 0 and check.clearance >= -res.tolerance / 2


def test_same_seed_same_path_other_seed_other_path():
    a = _plan("cobra600_elbow_ring", "rrt_connect", 5, 0.01)
    robot, scene = _setup("cobra600_elbow_ring")
    again = plan_sampling(robot, scene, method="rrt_connect", seed=5, margin=0.01)
    assert again == a and np.array_equal(again.joints, a.joints) and np.array_equal(again.nodes, a.nodes)
    for method, s1, s2 in (("rrt_connect", 5, 7), ("prm", 0, 2)):
        p, q = _plan("cobra600_elbow_ring", method, s1, 0.01), _plan("cobra600_elbow_ring", method, s2, 0.01)
        assert p != q and (p.joints.shape != q.joints.shape or not np.array_equal(p.joints, q.joints))


def test_result_pickles_and_is_read_only():
    res = _plan("cobra600_elbow_ring", "prm", 0, 0.01)
    back = pickle.loads(pickle.dumps(res))
    assert back == res and not back.nodes.flags.writeable and not res.joints.flags.writeable
    assert "samples" in res.summary() and "nodes" in res.summary()


# ---------------------------------------------------------------- the extend step, against a plain RRT
def _plain_extend(nodes, q_sample, step, w):
    """The textbook step, one loop at a time: nearest by sum_k w_k |Δq_k|, then at most `step` toward the sample."""
    best, best_d = None, math.inf
    for i, q in enumerate(nodes):
        d = sum(wk * abs(a - b) for wk, a, b in zip(w, q, q_sample))
        if d < best_d:                             # strictly: the first of equally near nodes stays
            best, best_d = i, d
    q = nodes[best]
    if best_d <= step:
        return best, list(q_sample)
    f = step / best_d
    return best, [a + f * (b - a) for a, b in zip(q, q_sample)]


def test_extend_step_matches_a_plain_rrt_on_the_same_samples():
    robot = load_robot("cobra600")
    w = metric_weights(robot).tolist()
    lo = [robot.theta1_limits[0], robot.theta2_limits[0], robot.d_limits[0]]
    hi = [robot.theta1_limits[1], robot.theta2_limits[1], robot.d_limits[1]]
    for step in (0.05, 0.3):
        rng = np.random.default_rng(2024)
        plain, lib = [list(np.array([0.0, 1.0, 0.1]))], np.array([[0.0, 1.0, 0.1]])
        for _ in range(300):                       # an obstacle-free RRT grown twice from the same samples
            s = rng.uniform(lo, hi)
            i, q = _plain_extend(plain, s.tolist(), step, w)
            j, q_lib = rrt_extend(lib, s, step, w)
            assert i == j and np.allclose(q, q_lib, rtol=0, atol=1e-12)
            d = joint_distance(lib[j], q_lib, w)
            assert d <= step + 1e-12
            if joint_distance(lib[j], s, w) > step:
                assert d == pytest.approx(step, abs=1e-12)     # a full step...
            else:
                assert np.array_equal(q_lib, s)                 # ...or exactly the sample
            plain.append(q)
            lib = np.vstack([lib, q_lib])


def test_extend_step_edge_cases():
    w = [0.65, 0.325, 1.0]
    nodes = np.array([[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [0.2, 0.0, 0.0]])
    i, q = rrt_extend(nodes, [1.0, 0.0, 0.0], 0.13, w)      # a tie: the first of the equal nodes
    assert i == 1 and q.tolist() == pytest.approx([0.4, 0.0, 0.0])
    s = np.array([0.2, 0.4, 0.0])                           # exactly step away: the sample itself
    i, q = rrt_extend(nodes, s, 0.13, w)
    assert i == 1 and np.array_equal(q, s) and q is not s
    before = nodes.copy()
    rrt_extend(nodes, [5.0, 5.0, 5.0], 0.1, w)
    assert np.array_equal(nodes, before)                    # inputs never mutated
    with pytest.raises(InputError, match=r"nodes must have shape \(N, 3\) with N >= 1"):
        rrt_extend(np.zeros((0, 3)), [0, 0, 0], 0.1, w)


# ---------------------------------------------------------------- not reached, and bad input
def test_budget_runs_out_with_a_clear_reason():
    robot, scene = _setup("unreachable_goal")               # the goal is caged: no method can reach it
    for method in METHODS:
        res = plan_sampling(robot, scene, method=method, seed=0, max_samples=20)
        assert not res.reached and res.reason_code is Unreached.BUDGET and res.n_samples == 20
        assert "budget ran out" in res.reason and "max_samples" in res.reason
        assert res.joints.shape == (0, 3) and math.isnan(res.clearance) and math.isnan(res.goal_error)


def test_start_and_goal_problems_are_reported():
    robot, scene = _setup("cobra600_elbow_ring")
    res = plan_sampling(robot, scene, margin=0.5, max_samples=5)          # the start keeps less than 0.5 m
    assert not res.reached and res.reason_code is Unreached.START_BELOW_MARGIN and res.n_samples == 0
    res = plan_sampling(robot, scene, goal=(2.0, 0.0, 0.25), max_samples=5)
    assert res.reason_code is Unreached.GOAL_OUT_OF_REACH
    robot2, fig15 = _setup("fig15_elbow_change")            # the goal keeps about 1.5 mm, not 10 mm
    res = plan_sampling(robot2, fig15, method="prm", margin=0.01, max_samples=5)
    assert res.reason_code is Unreached.GOAL_COLLIDES and "10.0 mm" in res.reason
    post = next(b for b in scene.obstacles)                 # a start inside the post, in unsafe mode: an error
    cx, cy = (post.lo[0] + post.hi[0]) / 2, (post.lo[1] + post.hi[1]) / 2
    q, ok, _ = robot.ik(cx, cy, 0.25)
    start = q[0] if ok[0] else q[1]
    assert configuration_clearance(robot, scene, *start).clearance < 0
    with pytest.raises(ValueError, match="start configuration .* collides"):
        plan_sampling(robot, scene, safe=False, start=tuple(start))


@pytest.mark.parametrize("kw, match", [
    (dict(method="rrt"), "method must be one of"), (dict(method=None), "method must be one of"),
    (dict(seed=-1), "seed must not be negative"), (dict(seed=1.5), "seed must be an integer"),
    (dict(seed=True), "seed must be an integer"), (dict(seed="0"), "seed must be an integer"),
    (dict(margin=-0.01), "margin must not be negative"), (dict(margin=0.01, safe=False), "safe=True"),
    (dict(max_samples=0), "max_samples must be a positive integer"), (dict(step=0.0), "step must be positive"),
    (dict(radius=-1.0), "radius must be positive"), (dict(k=0), "k must be a positive integer"),
    (dict(tolerance=0.0), "tolerance"), (dict(safe=1), "safe must be True or False"),
    (dict(start=(0.0, 0.0, 5.0)), "outside the joint limits")])
def test_bad_input_is_refused(kw, match):
    robot, scene = _setup("cobra600_elbow_ring")
    with pytest.raises(ValueError, match=match):
        plan_sampling(robot, scene, **kw)
    if "start" not in kw:
        with pytest.raises(InputError):
            plan_sampling(robot, scene, **kw)


def test_the_scene_is_for_its_robot():
    robot, _ = _setup("fig15_elbow_change")                 # the teaching SCARA, not the Cobra 600
    with pytest.raises(ValueError, match="is made for"):
        plan_sampling(robot, load_scene("cobra600_elbow_ring"))
