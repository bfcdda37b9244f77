"""scara_lib: SCARA path planning with a modified flood fill.

A teaching library that follows the paper *Scara Robot Path Planning Through
Flood Fill Algorithm*, one module per idea:

``symbolic``    the sympy model: T1, T2, T3 (eqs. 5-7), T0 (eq. 10), IK (eq. 23)
``kinematics``  numeric FK / IK lambdified from it, :class:`Scara`, :class:`Elbow`
``data``        robot and scene files, :class:`Box`, :class:`Scene`
``grid``        the workspace matrix, cell <-> point, a scene in it (eqs. 10-22); the moves; the joint grid
``floodfill``   flood fill in 2-D / 3-D with a robot footprint (Figs. 1-6, 13); ``worlds`` its worlds
``search``      the searches every planner shares: the level-by-level fill, the walk back, Dijkstra/A*
``collision``   what touches what: the paper's cell rule, exact clearance, the executed motion, safe masks
``planners``    the dual grid (:func:`plan`, Steps 1-7), the joint grid, the metric search, RRT-Connect and PRM;
                one result type
``literal``     the paper's algorithms written literally, one file each: the oracles of the fast code
``smoothing``   shortcuts of a path, each certified; ``timing`` the time of every waypoint, blends
                through via points, straight lines of the tool
``plotting``    drawings (never plan); ``widgets`` wire the two together; ``exercises`` the self-checks
``show``        what the notebooks show: regions of the library's code, sentences computed from outputs
``budget``      the memory a plan needs; ``resources`` where the bundled data files are
(the student release, the reading site, the badges and re-execution are the repository's ``tools/``)

Angles are radians everywhere in the API.
"""
from ._checks import InputError
from .kinematics import Capsule, Elbow, IKReason, Scara, solution_of
from .data import Box, BoxArrays, Scene, load_robot, load_scene
from .grid import JointGrid, Workspace, WorkspaceGrid, discretize
from .floodfill import FloodFillResult, WallMaze, flood_fill, markable_mask, wall_flood_fill
from .worlds import load_maze, load_world
from .collision import MotionCheck, certify_segments, verify_motion
from .planners import (JointPlanResult, MetricPlanResult, PathResult, PlanResult, SamplingPlanResult, Unreached,
                       plan, plan_joint_space, plan_metric, plan_sampling)
from .smoothing import ShortcutResult, shortcut
from .timing import (BlendedPath, TimedPath, TrajectoryCheck, blend_via_points, cartesian_line, joint_trajectory,
                     line_deviation, time_parameterize, verify_trajectory)
from .literal.floodfill import flood_fill_literal
from . import symbolic

__version__ = "0.1.0"
