"""OMPL (optional extra ``ompl``) in the library's joint space: its RRTConnect with a state validity
checker built on the exact configuration clearance, its path then post-checked by verify_motion.

OMPL checks a motion only at states ``resolution · (the space's extent)`` apart, so its path may
collide *between* the states it checked: the post-check measures that and reports it (printed, run
with ``-s``), it does not require a collision-free motion.  Skipped when ompl is not installed
(``pip install -e ".[ompl]"``).
"""
from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

ompl = pytest.importorskip("ompl")
from ompl import util as ou  # noqa: E402

from scara_lib import load_robot, load_scene, verify_motion  # noqa: E402
from scara_lib.collision.clearance import configuration_clearance  # noqa: E402
from scara_lib.planners.result import goal_configurations  # noqa: E402
from scara_lib.smoothing import shortcut  # noqa: E402

pytestmark = pytest.mark.ompl
BENCH = Path(__file__).parent / "benchmarks" / "bench_ompl.py"


def _bench():
    """The benchmark script, whose ``ompl_rrt_connect`` is the one OMPL set-up (written once)."""
    spec = importlib.util.spec_from_file_location("bench_ompl", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def ompl_rrt_connect(robot, scene, *, resolution=0.01, seconds=10.0):
    """OMPL's RRTConnect over (θ1, θ2, d) within the joint limits, to either goal configuration.

    Returns (solved exactly, joints (N, 3))."""
    q = _bench().ompl_rrt_connect(robot, scene, resolution, seconds)
    return (q is not None), (np.zeros((0, 3)) if q is None else q)


@pytest.fixture(scope="module", autouse=True)
def _quiet_ompl():
    ou.setLogLevel(ou.LogLevel.LOG_ERROR)
    ou.RNG.setSeed(7)                  # OMPL takes one seed per process: the first planner's


@pytest.mark.parametrize("name", ["cobra600_elbow_ring", "fig08_environment"])
def test_ompl_rrt_connect_in_the_joint_space_then_verify_motion(name):
    scene = load_scene(name)
    robot = load_robot(scene.robot)
    solved, q = ompl_rrt_connect(robot, scene)
    assert solved and len(q) >= 2
    # OMPL's path: from the start, to exactly one of the goal's configurations, every state valid
    assert np.allclose(q[0], scene.start, atol=1e-12)
    goal_q, ok, _ = goal_configurations(robot, scene.goal)
    assert any(v and np.allclose(q[-1], g, atol=1e-12) for g, v in zip(goal_q, ok))
    assert np.linalg.norm(robot.fk(*q[-1]) - np.asarray(scene.goal)) < 1e-9
    assert robot.joints_within_limits(*q.T).all()
    assert np.all(configuration_clearance(robot, scene, *q.T).clearance >= 0)
    # the post-check: between its states OMPL's motion may collide (reported, not required)
    check = verify_motion(robot, scene, q)
    print(f"\n{name}: OMPL RRTConnect, {len(q)} states; verify_motion: "
          f"{check.describe()}")
    assert np.isfinite(check.clearance) and len(check.segment_clearance) == len(q) - 1
    if check.safe:                     # a certified OMPL path can be shortened by the library too
        assert shortcut(robot, scene, q).clearance >= 0
