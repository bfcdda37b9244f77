"""The self-check of notebook 07's RRT exercise (scara_lib.exercises.nb07_rrt.check_rrt_extend).

The check must pass a right solution (the one the notebook shows) and the library's own step, and
fail each classic wrong answer with a first failing case that says what is wrong.
"""
from __future__ import annotations

import contextlib
import io

import numpy as np
import pytest

from scara_lib.exercises.nb07_rrt import check_rrt_extend, rrt_extend_reference
from scara_lib.planners.sampling import rrt_extend


def solution(nodes, q_sample, step, weights):
    """The notebook's solution."""
    nodes, q_sample, weights = np.asarray(nodes, float), np.asarray(q_sample, float), np.asarray(weights, float)
    dist = np.sum(weights * np.abs(nodes - q_sample), axis=1)      # the joint metric to every node
    i = int(np.argmin(dist))
    if dist[i] <= step:
        return i, q_sample.copy()
    return i, nodes[i] + (step / dist[i]) * (q_sample - nodes[i])


def loop_solution(nodes, q_sample, step, weights):
    """Right too, with plain loops and tuples."""
    best, best_d = 0, float("inf")
    for k, q in enumerate(nodes):
        d = sum(w * abs(a - b) for w, a, b in zip(weights, q, q_sample))
        if d < best_d:
            best, best_d = k, d
    if best_d <= step:
        return best, tuple(q_sample)
    f = step / best_d
    return best, tuple(a + f * (b - a) for a, b in zip(nodes[best], q_sample))


def no_clamp(nodes, q_sample, step, weights):
    """Returns the sample even when it is farther than step."""
    i, _ = solution(nodes, q_sample, step, weights)
    return i, np.array(q_sample, float)


def always_full_step(nodes, q_sample, step, weights):
    """Always moves a full step: overshoots a sample closer than step."""
    nodes, q_sample = np.asarray(nodes, float), np.asarray(q_sample, float)
    dist = np.sum(np.asarray(weights) * np.abs(nodes - q_sample), axis=1)
    i = int(np.argmin(dist))
    if dist[i] == 0:
        return i, q_sample.copy()
    return i, nodes[i] + (step / dist[i]) * (q_sample - nodes[i])


def plain_metric(nodes, q_sample, step, weights):
    """Nearest and step by the plain Euclidean distance of the joint values (no weights)."""
    return _euclid(nodes, q_sample, step, np.ones(3))


def _euclid(nodes, q_sample, step, weights):
    nodes, q_sample = np.asarray(nodes, float), np.asarray(q_sample, float)
    dist = np.linalg.norm(np.asarray(weights) * (nodes - q_sample), axis=1)
    i = int(np.argmin(dist))
    if dist[i] <= step:
        return i, q_sample.copy()
    return i, nodes[i] + (step / dist[i]) * (q_sample - nodes[i])


def weighted_euclid(nodes, q_sample, step, weights):
    """The weights, but the Euclidean norm of the weighted steps instead of their sum."""
    return _euclid(nodes, q_sample, step, weights)


def last_node(nodes, q_sample, step, weights):
    """Grows from the last node added, not the nearest."""
    nodes = np.asarray(nodes, float)
    i = len(nodes) - 1
    rest = solution(nodes[i:], q_sample, step, weights)[1]
    return i, rest


def root_node(nodes, q_sample, step, weights):
    """Grows from the root (node 0) every time."""
    return 0, solution(np.asarray(nodes, float)[:1], q_sample, step, weights)[1]


def unit_step_in_plain_norm(nodes, q_sample, step, weights):
    """The right nearest node, but the step measured by the plain Euclidean norm of Δq."""
    nodes, q_sample = np.asarray(nodes, float), np.asarray(q_sample, float)
    i, _ = solution(nodes, q_sample, step, weights)
    delta = q_sample - nodes[i]
    n = np.linalg.norm(delta)
    if np.sum(np.asarray(weights) * np.abs(delta)) <= step:
        return i, q_sample.copy()
    return i, nodes[i] + step * delta / n


def _quiet(fn):
    with contextlib.redirect_stdout(io.StringIO()) as out:
        rep = check_rrt_extend(fn, draw=False)
    return rep, out.getvalue()


def test_right_solutions_pass():
    for fn in (solution, loop_solution, rrt_extend, rrt_extend_reference):
        rep, text = _quiet(fn)
        assert rep.ok and rep.n_cases >= 14, text


@pytest.mark.parametrize("wrong, word", [
    (no_clamp, "more than step"), (always_full_step, "overshoots"), (plain_metric, "same metric"),
    (weighted_euclid, "nearest = 0, expected 1"), (last_node, "nearest = "), (root_node, "nearest = 0"),
    (unit_step_in_plain_norm, "same metric")])
def test_each_classic_mistake_fails_with_a_reason(wrong, word):
    rep, text = _quiet(wrong)
    assert not rep.ok and rep.status == "failed", wrong.__name__
    assert "First failing case" in text and word in text, text


def test_wrong_kinds_and_the_stub_are_reported():
    def stub(nodes, q_sample, step, weights):
        raise NotImplementedError()

    rep, text = _quiet(stub)
    assert rep.status == "not implemented" and "not implemented yet" in text
    rep, text = _quiet(lambda *a: np.zeros(3))
    assert rep.status == "failed" and "pair (nearest, q_new)" in text
    rep, text = _quiet(lambda *a: (0.5, [0, 0, 0]))
    assert rep.status == "failed" and "node index" in text


def test_the_reference_is_the_planners_step():
    """The check compares with the very function plan_sampling grows its trees with."""
    assert rrt_extend_reference is rrt_extend
