"""OMPL (optional extra ``ompl``) in the library's joint space: its RRTConnect with a state validity
checker built on the exact configuration clearance, its path then post-checked by verify_motion.

OMPL checks a motion only at states ``resolution · (the space's extent)`` apart, so its path may
collide *between* the states it checked: the post-check measures that and reports it (printed, run
with ``-s``), it does not require a collision-free motion.  Skipped when ompl is not installed
(``pip install -e ".[ompl]"``).
"""
from __future__ import annotations

import numpy as np
import pytest

ompl = pytest.importorskip("ompl")
from ompl import base as ob, geometric as og, util as ou  # noqa: E402

from scara_lib import load_robot, load_scene, verify_motion  # noqa: E402
from scara_lib.collision.clearance import configuration_clearance  # noqa: E402
from scara_lib.planners.result import goal_configurations  # noqa: E402
from scara_lib.smoothing import shortcut  # noqa: E402

pytestmark = pytest.mark.ompl


def ompl_rrt_connect(robot, scene, *, resolution=0.01, seconds=10.0):
    """OMPL's RRTConnect over (θ1, θ2, d) within the joint limits, to either goal configuration.

    Returns (solved exactly, joints (N, 3), states checked by the validity checker)."""
    space = ob.RealVectorStateSpace(3)
    bounds = ob.RealVectorBounds(3)
    for i, (lo, hi) in enumerate((robot.theta1_limits, robot.theta2_limits, robot.d_limits)):
        bounds.setLow(i, lo)
        bounds.setHigh(i, hi)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    checked = [0]

    def valid(s):
        checked[0] += 1
        return bool(configuration_clearance(robot, scene, s[0], s[1], s[2]).clearance >= 0)

    si.setStateValidityChecker(valid)
    si.setStateValidityCheckingResolution(resolution)     # a fraction of the space's extent
    si.setup()

    def state(q):
        s = space.allocState()
        for i in range(3):
            s[i] = float(q[i])
        return s

    pdef = ob.ProblemDefinition(si)
    pdef.addStartState(state(scene.start))
    goals = ob.GoalStates(si)
    goal_q, ok, _ = goal_configurations(robot, scene.goal)
    for q, v in zip(goal_q, ok):
        if v and valid(q):
            goals.addState(state(q))
    pdef.setGoal(goals)
    planner = og.RRTConnect(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    status = planner.solve(seconds)
    exact = str(status) == "Exact solution"
    if not exact:
        return False, np.zeros((0, 3)), checked[0]
    path = pdef.getSolutionPath()
    q = np.array([[path.getState(k)[i] for i in range(3)] for k in range(path.getStateCount())])
    return True, q, checked[0]


@pytest.fixture(scope="module", autouse=True)
def _quiet_ompl():
    ou.setLogLevel(ou.LogLevel.LOG_ERROR)
    ou.RNG.setSeed(7)                  # OMPL takes one seed per process: the first planner's


@pytest.mark.parametrize("name", ["cobra600_elbow_ring", "fig08_environment"])
def test_ompl_rrt_connect_in_the_joint_space_then_verify_motion(name):
    scene = load_scene(name)
    robot = load_robot(scene.robot)
    solved, q, checked = ompl_rrt_connect(robot, scene)
    assert solved and checked > 0
    # OMPL's path: from the start, to exactly one of the goal's configurations, every state valid
    assert np.allclose(q[0], scene.start, atol=1e-12)
    goal_q, ok, _ = goal_configurations(robot, scene.goal)
    assert any(v and np.allclose(q[-1], g, atol=1e-12) for g, v in zip(goal_q, ok))
    assert np.linalg.norm(robot.fk(*q[-1]) - np.asarray(scene.goal)) < 1e-9
    assert robot.joints_within_limits(*q.T).all()
    assert np.all(configuration_clearance(robot, scene, *q.T).clearance >= 0)
    # the post-check: between its states OMPL's motion may collide (reported, not required)
    check = verify_motion(robot, scene, q)
    print(f"\n{name}: OMPL RRTConnect, {len(q)} states, {checked} validity checks; verify_motion: "
          f"{check.describe()}")
    assert np.isfinite(check.clearance) and len(check.segment_clearance) == len(q) - 1
    if check.safe:                     # a certified OMPL path can be shortened by the library too
        assert shortcut(robot, scene, q).clearance >= 0
