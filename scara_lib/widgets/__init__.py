"""ipywidgets front ends: they only wire :mod:`scara_lib` planning to
:mod:`scara_lib.plotting`; no planning or drawing code lives here.
"""
from .teach import *  # noqa: F401,F403  (notebook 03: teach pendant, IK explorer)
from .floodfill import footprint_explorer, iteration_line, iteration_slider
from .planner import *  # noqa: F401,F403  (notebooks 04-05: planner widget, cell occupancy)
from .real_arm import real_arm_widget, real_arm_text  # (notebook 06: paper vs safe mode on the real arm)
from .beyond import beyond_widget, beyond_text  # (notebook 07: pick a scene and a planner)
from .cspace import cspace_widget, cspace_text  # (notebook 07: configuration space, move the stroke d)
