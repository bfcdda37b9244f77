"""Self-check of notebook 07's RRT exercise: one extend step of RRT-Connect.

:func:`check_rrt_extend` compares the student's ``rrt_extend(nodes, q_sample, step, weights)``
with the library's own step, :func:`scara_lib.planners.sampling.rrt_extend` (the one
:func:`scara_lib.planners.sampling.plan_sampling` grows its trees with), on fixed and
seeded random cases in the Cobra 600's joint space.
"""
from __future__ import annotations

import numpy as np

from ..data import load_robot
from ..planners.sampling import joint_distance, metric_weights, rrt_extend
from ._report import BadAnswer, Case, CheckReport, as_integer, as_reals, fmt_matrix, run

__all__ = ["check_rrt_extend", "rrt_extend_reference"]

#: the reference is the planner's own step
rrt_extend_reference = rrt_extend


def _answer(ans):
    """``(nearest, q_new)`` from the student's answer, or BadAnswer."""
    if isinstance(ans, (str, bytes, dict, set)) or not hasattr(ans, "__len__") or len(ans) != 2:
        raise BadAnswer("the answer should be a pair (nearest, q_new): the index of the nearest node and the "
                        f"new configuration (three numbers), got {ans!r}"[:300])
    return (as_integer(ans[0], what="nearest", kind="a node index (an int)"),
            as_reals(ans[1], 3, what="q_new", names=("θ1", "θ2", "d")))


def _fixed_cases() -> list[tuple]:
    """(nodes, q_sample, step, label): each aimed at a classic mistake."""
    root = [0.0, 1.0, 0.1]
    return [
        ([root], [1.0, 1.0, 0.1], 0.1, "one node, the sample far along θ1 (a step of 0.1 m, not the whole way)"),
        ([root], [0.05, 1.0, 0.1], 0.1, "one node, the sample closer than step (the sample itself)"),
        ([root], [0.0, 1.0, 0.2], 0.3, "the quill only, 0.1 m away, step 0.3 m (no overshoot past the sample)"),
        ([root, [0.5, 1.0, 0.1]], [0.5, 1.0, 0.3], 0.2,
         "the sample a step from node 1, along the quill (<= step: the sample itself)"),
        # plain |Δq|: node 1 (0.3 rad) is nearest; by the metric node 2 (0.5 rad of θ2 = 0.1625 m,
        # less than 0.3 rad of θ1 = 0.195 m)
        ([[1.0, -1.0, 0.0], [1.3, 0.0, 0.0], [1.0, 0.5, 0.0]], [1.0, 0.0, 0.0], 0.05,
         "nearest by the joint metric, not by the plain distance of the joint values"),
        # the weighted sum: node 1 (0.17 m of quill); the Euclidean norm of the weighted steps would pick
        # node 0 (0.0975 m and 0.0975 m: 0.138 m, but 0.195 m as a sum)
        ([[0.35, 0.7, 0.1], [0.5, 1.0, 0.27]], [0.5, 1.0, 0.1], 0.05,
         "the weighted sum |Δθ1|·R1 + |Δθ2|·R2 + |Δd|, not the Euclidean norm of the weighted steps"),
        ([[0.0, 0.0, 0.0], [0.3, 0.0, 0.0], [0.6, 0.0, 0.0], [0.9, 0.0, 0.0]], [0.35, 0.2, 0.0], 0.05,
         "four nodes: the nearest is neither the first (the root) nor the last added"),
        ([[0.0, 0.0, 0.0], [0.12, 0.0, 0.0], [0.0, 0.25, 0.0]], [0.12, 0.4, 0.0], 0.1,
         "the step measured by the joint metric too (0.1 m of it, toward the sample)"),
        ([[0.2, -0.4, 0.05], [-0.6, 1.2, 0.15]], [-1.5, 2.5, 0.0], 0.25,
         "all three joints move at once: the new node is on the straight motion toward the sample"),
        ([[0.2, -0.4, 0.05], [-0.6, 1.2, 0.15]], [-0.6, 1.2, 0.15], 0.1, "the sample is a node already"),
    ]


def check_rrt_extend(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 07-6: ``rrt_extend(nodes, q_sample, step, weights)`` returns ``(nearest, q_new)``.

    ``nodes`` (M, 3) configurations ``(θ1, θ2, d)`` of the tree, ``q_sample`` (3,), ``step``
    metres, ``weights`` ``(R1, R2, 1)`` (:func:`scara_lib.planners.sampling.metric_weights`).
    ``nearest``: the index of the node with the smallest joint metric
    ``sum(weights · |node - q_sample|)`` (the first on a tie); ``q_new``: ``q_sample``
    itself when it is at most ``step`` from that node, else the point ``step`` along the
    straight motion from the node toward the sample.  Compared within 1e-9.
    """
    robot = load_robot("cobra600")
    w = metric_weights(robot)                           # (R1, R2, 1) of the Cobra 600
    fixed = _fixed_cases()
    lo = np.array([robot.theta1_limits[0], robot.theta2_limits[0], robot.d_limits[0]])
    hi = np.array([robot.theta1_limits[1], robot.theta2_limits[1], robot.d_limits[1]])
    rng = np.random.default_rng(704)
    for n in range(6):
        m = int(rng.integers(3, 9))
        nodes = np.round(rng.uniform(lo, hi, (m, 3)), 4).tolist()
        sample = np.round(rng.uniform(lo, hi), 4).tolist()
        step = float(np.round(rng.uniform(0.05, 0.6), 3))
        fixed.append((nodes, sample, step, f"random {n + 1} (seed 704), {m} nodes"))
    weights = tuple(float(v) for v in w)
    cases = []
    for nodes, sample, step, label in fixed:
        nodes_a, sample_a = np.array(nodes, dtype=float), np.array(sample, dtype=float)
        exp_i, exp_q = rrt_extend(nodes_a, sample_a, step, w)
        dist = joint_distance(nodes_a, sample_a, w)

        def verify(ans, exp_i=exp_i, exp_q=exp_q, nodes_a=nodes_a, sample_a=sample_a, step=step, dist=dist):
            i, q = _answer(ans)
            if not 0 <= i < len(nodes_a):
                return f"nearest = {i} is not a node index (0 .. {len(nodes_a) - 1})"
            if i != exp_i:
                plain = int(np.argmin(np.linalg.norm(nodes_a - sample_a, axis=1)))
                hint = (" (it is the nearest by the plain distance of the joint values: weigh |Δθ1|, |Δθ2|, |Δd| "
                        "by the weights and add them)" if i == plain else "")
                return (f"nearest = {i}, expected {exp_i}: node {i} is {dist[i]:.4f} m from the sample by the "
                        f"joint metric, node {exp_i} only {dist[exp_i]:.4f} m{hint}")
            if np.allclose(q, exp_q, rtol=0, atol=1e-9):
                return None
            moved = float(joint_distance(nodes_a[i], q, w))
            if dist[i] <= step:
                return (f"q_new = {np.round(q, 6).tolist()}: the sample is only {dist[i]:.4f} m from node {i}, at "
                        f"most step = {step} m, so q_new is the sample itself (a full step overshoots it)")
            if moved > step + 1e-9:
                return (f"q_new = {np.round(q, 6).tolist()} is {moved:.4f} m from node {i}, more than step = {step} m "
                        "(move at most step toward the sample)")
            if abs(moved - step) > 1e-9:
                return (f"q_new = {np.round(q, 6).tolist()} is {moved:.4f} m from node {i} by the joint metric, "
                        f"expected exactly step = {step} m (measure the step with the same metric)")
            return (f"q_new = {np.round(q, 6).tolist()}, expected {np.round(exp_q, 6).tolist()}: not on the "
                    f"straight motion from node {i} toward the sample")

        cases.append(Case(label, (nodes_a, sample_a, step, weights),
                          [("nodes", fmt_matrix(nodes_a)), ("q_sample", str(sample_a.tolist())),
                           ("step", f"{step} m"), ("weights", f"({', '.join(f'{v:.4f}' for v in weights)})"),
                           ("joint metric to the sample", ", ".join(f"node {k}: {d:.4f} m"
                                                                    for k, d in enumerate(dist)))],
                          f"({exp_i}, {np.round(exp_q, 6).tolist()})", verify,
                          show=lambda a: f"{a!r}"))
    return run("check_rrt_extend", student_fn, cases, draw=draw)
