"""scara_lib: SCARA path planning with a modified flood fill.

A teaching library that follows the paper *Scara Robot Path Planning Through
Flood Fill Algorithm*, one module per idea:

``symbolic``   the sympy model: T1, T2, T3 (eqs. 5-7), T0 (eq. 10), IK (eq. 23)
``kinematics`` numeric FK / IK lambdified from it, the :class:`Scara` robot
``data``       robot and scene files (``data/``), :class:`Box`, :class:`Scene`
``floodfill``  flood fill in 2-D / 3-D with a robot footprint (Figs. 1-6, 13)
``reference``  the paper's pseudocode written literally (the tests' oracle)
``grid``       the workspace matrix and cell <-> point (eqs. 11-22)
``planner``    the dual-grid modified flood fill for the SCARA (Steps 1-7)
``plotting``   drawings (never plan); ``widgets`` wire the two together

Angles are radians everywhere in the API.
"""
from .kinematics import Capsule, IKReason, Scara, solution_of
from .data import Box, Scene, load_robot, load_scene

__version__ = "0.1.0"
from .grid import WorkspaceGrid
from .planner import PlanResult, discretize, joint_trajectory, plan
from .floodfill import FloodFillResult, WallMaze, flood_fill, markable_mask, wall_flood_fill
from .worlds import load_maze, load_world
from .reference import flood_fill_literal
from . import symbolic
