"""What every planner returns: one result type, the path under one name, reasons as data.

Every planner of the course ends the same way: the path's states are turned
back into joints (the start configuration first, the goal's own configuration
last, the cells' or nodes' configurations between), their end-effector points
computed (eq. 8), and the executed motion checked on the real arm
(:func:`~scara_lib.collision.verify_motion`).  :class:`PathResult` holds that,
whatever the planner; :class:`scara_lib.PlanResult` (the dual grid),
:class:`scara_lib.JointPlanResult` and :class:`scara_lib.MetricPlanResult` add
only what their planner has of its own.

Results are read-only (their arrays too), compare with ``==`` (True when every
field is equal), and pickle (so ``multiprocessing.Pool.map(plan, ...)`` returns
them).

Examples
--------
>>> import pickle
>>> from scara_lib import load_robot, load_scene, plan
>>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
>>> res = plan(robot, scene)
>>> res.reached, res.goal_error < 1e-9, pickle.loads(pickle.dumps(res)) == res
(True, True, True)
"""
from __future__ import annotations

import dataclasses
import enum
import math
from dataclasses import dataclass, field

import numpy as np

from .. import _checks
from ..collision.cells import TOUCH
from ..collision.clearance import MOVING_LINKS, configuration_clearance
from ..collision.motion import MotionCheck, check_tolerance, verify_motion
from ..data import as_scene
from ..grid import Workspace
from ..kinematics import IKReason, Scara, as_robot, solution_of

__all__ = ["Unreached", "PathResult", "goal_configurations", "check_robot_matches", "unreached_reason"]


class Unreached(enum.Enum):
    """Why a planner did not reach the goal (``result.reason_code``; ``result.reason`` says it in words)."""

    START_BELOW_MARGIN = "start below margin"
    GOAL_OUT_OF_REACH = "goal out of reach"
    GOAL_JOINT_LIMITS = "goal beyond the joint limits"
    GOAL_IN_OBSTACLE = "goal in an obstacle"
    GOAL_COLLIDES = "goal pose collides"
    CUT_OFF = "goal cut off"
    BUDGET = "sampling budget exhausted"  # a sampling planner stopped; the goal may still be reachable


def goal_configurations(robot: Scara, goal) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The goal point's inverse kinematics (eq. 23): ``(q (2, 3), valid (2,), reason (2,))``,
    one row per elbow (``Elbow.ONE`` first)."""
    q, valid, reason = robot.ik(*goal)
    return np.asarray(q, dtype=float).reshape(2, 3), np.asarray(valid, dtype=bool).reshape(2), \
        np.asarray(reason).reshape(2)


def unreached_reason(code: Unreached, *, safe: bool, margin: float, detail: str = "") -> str:
    """The words for a reason code, in the mode planned in."""
    keep = f"keeps a clearance of {margin * 1e3:.1f} mm" if margin else "stays clear of the obstacles"
    if code is Unreached.START_BELOW_MARGIN:
        return f"the start configuration keeps only {detail} of clearance, less than the margin of " \
               f"{margin * 1e3:.1f} mm"
    if code is Unreached.GOAL_OUT_OF_REACH:
        return "the goal is outside the robot's reach"
    if code is Unreached.GOAL_JOINT_LIMITS:
        return f"the goal needs joint values outside the limits ({detail})"
    if code is Unreached.GOAL_IN_OBSTACLE:
        return "the goal is inside an obstacle"
    if code is Unreached.GOAL_COLLIDES:
        if safe:
            return f"safe mode: no configuration at the goal {keep} on the real geometry"
        return "no elbow is free at the goal: a link overlaps an obstacle cell there (the paper's cell rule)"
    if safe:
        return (f"safe mode: no motion that {keep} on the real geometry leads to the goal "
                "(a passage is narrower than the arm plus the margin, or the elbow cannot change)")
    return "the goal is cut off: no collision-free path leads to it"


def goal_problem(robot: Scara, boxes, goal, goal_ok: np.ndarray, reason: np.ndarray) -> tuple[Unreached, str] | None:
    """Why no goal configuration exists, or None when one of them does (``goal_ok``)."""
    if any(all(lo <= v <= hi for lo, v, hi in zip(b_lo, goal, b_hi)) for b_lo, b_hi in zip(boxes.lo, boxes.hi)):
        return Unreached.GOAL_IN_OBSTACLE, ""
    if np.all(reason == IKReason.OUT_OF_REACH):
        return Unreached.GOAL_OUT_OF_REACH, ""
    if not np.any(reason == IKReason.OK):
        return Unreached.GOAL_JOINT_LIMITS, ", ".join(
            f"solution {k + 1}: {IKReason(int(r)).label}" for k, r in enumerate(reason))
    if not np.any(goal_ok):
        return Unreached.GOAL_COLLIDES, ""
    return None


def check_robot_matches(robot: Scara, scene) -> None:
    """A scene is made for the robot it names: another one is an error (unless asked for)."""
    try:
        own = scene.load_robot()
    except ValueError:
        own = None
    if own is not None and own == robot:
        return
    if own is None and scene.robot == robot.name:
        return
    named = f"robot file {scene.robot!r}" + (f" ({own.name})" if own is not None else " (which cannot be loaded)")
    raise ValueError(f"scene {scene.name!r} is made for {named}, not for the robot given ({robot.name}); "
                     f"plan it with load_robot({scene.robot!r}) — or pass allow_robot_mismatch=True "
                     "to plan it with this robot on purpose")


@dataclass(frozen=True, eq=False, kw_only=True)
class PathResult:
    """What every planner returns (the subclasses add their own fields).

    Attributes
    ----------
    reached : bool
    reason : str
        Why the goal was not reached, in words ("" when reached).
    reason_code : Unreached or None
        The same as data (None when reached).
    iterations : int or None
        Moves on the path (elbow changes not counted): the level at which the
        goal was reached for a flood fill.
    waypoints : ndarray of int, (N, k)
        The path's states in the planner's own grid, start first: ``(f, c, h, T)``
        cells with their elbow for the dual grid (the paper's Step 7), ``(i, j, k)``
        nodes for the joint grid.
    joints : ndarray, (N, 3)
        ``(θ1, θ2, d)`` of each waypoint: the start configuration itself first, the
        goal's own configuration (its inverse kinematics, eq. 23) last, the grid's
        configurations between.
    points : ndarray, (N, 3)
        Frame-0 end-effector points, the forward kinematics (eq. 8) of ``joints``;
        ``points[-1]`` is the goal asked for.
    elbows : ndarray of int, (N,)
        The elbow of each waypoint (1 or 2, :class:`~scara_lib.Elbow`).
    switches : int
        Elbow changes along the path.
    clearance : float
        Certified lower bound (metres) of the clearance of the executed motion on
        the real arm (:func:`~scara_lib.collision.verify_motion` of ``joints``);
        negative: the path collides that deep.  NaN when not reached.
    motion : MotionCheck or None
        The full check of the executed motion (worst point, per segment).
    goal : (x, y, z)
        The goal point asked for, frame 0.
    safe, margin, tolerance : bool, float, float
        The mode planned in: the paper's cell rule (``safe=False``) or every state
        and move certified to keep ``margin`` (metres); ``tolerance`` is
        verify_motion's sampling tolerance.
    n_reached : int
        States the search gave a value (a level, a cost).
    n_expanded : int
        States whose moves the search generated.
    timings : mapping
        Seconds spent in each stage.

    All arrays are read-only.
    """

    reached: bool
    reason: str
    reason_code: Unreached | None
    iterations: int | None
    waypoints: np.ndarray
    joints: np.ndarray
    points: np.ndarray
    elbows: np.ndarray
    switches: int
    clearance: float
    motion: MotionCheck | None
    goal: tuple
    safe: bool
    margin: float
    tolerance: float
    n_reached: int
    n_expanded: int
    timings: _checks.FrozenMap = field(default_factory=_checks.FrozenMap)

    #: the result's arrays (frozen on creation and after unpickling)
    _arrays = ("waypoints", "joints", "points", "elbows")

    def __post_init__(self):
        for name in self._arrays:
            a = getattr(self, name)
            if isinstance(a, np.ndarray):
                a.setflags(write=False)
        if not isinstance(self.timings, _checks.FrozenMap):
            object.__setattr__(self, "timings", _checks.FrozenMap(self.timings))

    def __setstate__(self, state):          # unpickled arrays come back writable: freeze them again
        self.__dict__.update(state)
        self.__post_init__()

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return all(_checks.equal(getattr(self, f.name), getattr(other, f.name)) for f in dataclasses.fields(self)
                   if f.name != "timings")          # the same plan, timed twice, is the same plan

    __hash__ = None

    # ---------------------------------------------------------------- what every path has
    @property
    def label(self) -> str:
        """The planner, e.g. ``"dual grid (paper's cell rule)"``."""
        return "planner"

    @property
    def path_length(self) -> float:
        """Length of the end-effector polyline through the waypoints, metres."""
        if len(self.points) < 2:
            return 0.0
        return float(np.sum(np.linalg.norm(np.diff(self.points, axis=0), axis=1)))

    @property
    def joint_travel(self) -> tuple[float, float, float]:
        """``sum |Δq|`` per joint along the waypoints: (θ1 rad, θ2 rad, d m)."""
        if len(self.joints) < 2:
            return (0.0, 0.0, 0.0)
        return tuple(float(v) for v in np.abs(np.diff(self.joints, axis=0)).sum(axis=0))

    @property
    def goal_error(self) -> float:
        """Distance from the path's last point to the goal asked for, metres (NaN when not reached)."""
        if not self.reached or len(self.points) == 0:
            return math.nan
        return float(np.linalg.norm(self.points[-1] - np.asarray(self.goal, dtype=float)))

    def summary(self) -> str:
        """One line: moves, length, elbow switches (or the reason), and the real arm if it collides."""
        if not self.reached:
            return f"goal not reached: {self.reason} ({self.n_reached} states reached)"
        line = (f"reached in {self.iterations} {self._move_word}, path length {self.path_length:.3f} m, "
                f"{self.switches} elbow switch{'es' if self.switches != 1 else ''}{self._summary_extra()}")
        if self.motion is not None and self.clearance < 0:
            line += "; on the real arm: " + self.motion.describe()
        return line

    _move_word = "moves"

    def _summary_extra(self) -> str:
        return ""


def finish(robot: Scara, boxes, waypoints: np.ndarray, joints: np.ndarray, elbows: np.ndarray, tolerance: float,
           safe: bool, margin: float):
    """The common end of every reached plan: points, switches, and the executed motion checked.

    Returns ``dict(waypoints, joints, points, elbows, switches, clearance, motion)``."""
    motion = verify_motion(robot, boxes, joints, tolerance=tolerance)
    return dict(waypoints=waypoints, joints=joints, points=robot.fk(*joints.T), elbows=elbows.astype(np.int64),
                switches=int(np.count_nonzero(np.diff(elbows) != 0)), clearance=float(motion.clearance),
                motion=motion)


def empty_path(n_index: int) -> dict:
    """The fields of an unreached result's (empty) path."""
    return dict(iterations=None, waypoints=np.zeros((0, n_index), np.int64), joints=np.zeros((0, 3)),
                points=np.zeros((0, 3)), elbows=np.zeros(0, np.int64), switches=0, clearance=math.nan, motion=None)


def elbows_of(joints: np.ndarray) -> np.ndarray:
    """The elbow (1 or 2) of each configuration, from the sign of θ2 (:func:`~scara_lib.solution_of`)."""
    return solution_of(joints[:, 1]).astype(np.int64) if len(joints) else np.zeros(0, np.int64)


def mm(metres: float) -> str:
    """A clearance for a reason text: ``"3.2 mm"``."""
    return f"{metres * 1e3:.1f} mm"


# ---------------------------------------------------------------- shared by the planners
def check_planner_options(robot, scene, crossover_deg, safe, margin, tolerance, memory_limit, allow_robot_mismatch):
    """The arguments every planner shares, checked once, at the door."""
    as_robot(robot)
    as_scene(scene)
    crossover_deg = _checks.real(crossover_deg, "crossover_deg", lo=0, hi=90, unit="degrees")
    safe = _checks.flag(safe, "safe")
    margin = _checks.real(margin, "margin", nonneg=True, unit="metres")
    tolerance = check_tolerance(tolerance)
    memory_limit = _checks.memory_limit(memory_limit)
    if not _checks.flag(allow_robot_mismatch, "allow_robot_mismatch"):
        check_robot_matches(robot, scene)
    if margin and not safe:
        raise _checks.InputError("margin is kept only by the safe planner: pass safe=True as well")
    return crossover_deg, safe, margin, tolerance, memory_limit


def start_collision_message(robot: Scara, ws: Workspace) -> str:
    """The start configuration collides by the paper's rule: a message that says where and which link."""
    q = ws.start_q
    f, c, h = (int(v) for v in ws.start_cell)
    where = (f"start configuration (θ1 = {math.degrees(q[0]):.2f}°, θ2 = {math.degrees(q[1]):.2f}°, "
             f"d = {q[2]:.4f} m) in cell (f, c, h) = ({f}, {c}, {h}), solution {ws.start_elbow.index + 1}")
    cc = configuration_clearance(robot, ws.cell_boxes, *q)
    if float(cc.clearance) < -TOUCH:
        return (f"{where}: {MOVING_LINKS[int(cc.link)]} overlaps an obstacle cell of "
                f"{ws.cell_boxes.names[int(cc.box)]!r} (the paper's cell rule)")
    return f"{where}: a link leaves the matrix (the paper's cell rule)"


def as_waypoints(states: np.ndarray) -> np.ndarray:
    """States (k, f, c, h) as the paper's waypoints (f, c, h, T)."""
    return np.concatenate([states[:, 1:], states[:, :1] + 1], axis=1).astype(np.int64)
