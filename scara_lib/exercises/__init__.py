"""Self-checks for the exercises at the end of notebooks 01-07.

Every ``check_...`` function runs a student's function on fixed and seeded random
cases, compares each answer with the library (the reference), prints a short report
and returns a :class:`CheckReport`:

* how many cases passed;
* for the first failing case: its input, the expected answer and the student's
  answer (and, for paths, a small drawing of both);
* an exception raised inside the student's code is caught and shown with the line
  of the student's code where it happened; ``NotImplementedError`` (the stub of the
  student release) gives a friendly "not implemented yet".

A wrong answer is reported, never raised.  Paths that are not unique are checked by
their properties (right ends, unit steps, values one apart, shortest length, fewest
elbow switches), not by equality with the library's path.  Reports are deterministic
(fixed formats, seeded cases, no addresses, no timings), so they can be stored in
the notebooks and compared by nbval.  Cells and waypoints of the 3-D grid are
``(f, c, h)`` and ``(f, c, h, T)`` in every exercise, ``T`` the elbow
(:class:`~scara_lib.kinematics.Elbow` or the plain integer 1 / 2).

Checkers per notebook (one module each)
---------------------------------------
01  :mod:`.nb01_flood_fill`: :func:`check_neighbours`, :func:`check_iteration_counts`,
    :func:`check_backtrack`, :func:`check_fill`
02  :mod:`.nb02_footprint`: :func:`check_footprint`, :func:`check_markable`,
    :func:`check_footprint_fill`
03  :mod:`.nb03_kinematics`: :func:`check_arrival_solution`, :func:`check_T2`,
    :func:`check_ik_branch`
04  :mod:`.nb04_workspace`: :func:`check_cell_to_point`, :func:`check_point_to_cell`,
    :func:`check_cell_collision`
05  :mod:`.nb05_planner`: :func:`check_crossover_band`, :func:`check_elbow_goal`,
    :func:`check_dual_fill`, :func:`check_fewest_switches`
06  :mod:`.nb06_real_arm`: :func:`check_capsule_box_clearance`, :func:`check_sample_count`,
    :func:`check_replan_inflated` (and the earlier :func:`check_inflated_radius`,
    :func:`check_move_is_safe`, :func:`check_lost_goal_scene`)
07  :mod:`.nb07_beyond`: :func:`check_astar_heuristic`, :func:`check_joint_free_mask`,
    :func:`check_farthest_safe`, :func:`check_synchronised_move`, :func:`check_astar` (and the
    earlier :func:`check_trapezoid_time`); :mod:`.nb07_rrt`: :func:`check_rrt_extend`

The runner, the report and its formatting are in :mod:`._report`.

Examples
--------
>>> from scara_lib.exercises import check_neighbours
>>> def neighbours(cell, shape, connectivity=1):
...     raise NotImplementedError()
>>> report = check_neighbours(neighbours)
check_neighbours: neighbours is not implemented yet (0 of 14 cases checked).
  Replace `raise NotImplementedError()` with your code, run that cell, then run the check again.
>>> report.ok, report.status
(False, 'not implemented')
"""
from ._report import CheckReport, set_time_limit, time_limit
from .nb01_flood_fill import check_backtrack, check_fill, check_iteration_counts, check_neighbours, example_world
from .nb02_footprint import check_footprint, check_footprint_fill, check_markable
from .nb03_kinematics import check_arrival_solution, check_ik_branch, check_T2
from .nb04_workspace import check_cell_collision, check_cell_to_point, check_point_to_cell
from .nb05_planner import (check_crossover_band, check_dual_fill, check_elbow_goal, check_fewest_switches,
                           example_dual_fill_problem, example_switch_problem)
from .nb06_real_arm import (check_capsule_box_clearance, check_inflated_radius, check_lost_goal_scene,
                            check_move_is_safe, check_replan_inflated, check_sample_count)
from .nb07_beyond import (check_astar, check_astar_heuristic, check_farthest_safe, check_joint_free_mask,
                          check_synchronised_move, check_trapezoid_time)
from .nb07_rrt import check_rrt_extend

__all__ = [
    "CheckReport", "set_time_limit", "time_limit",
    "check_neighbours", "check_iteration_counts", "check_backtrack", "check_fill",
    "check_footprint", "check_markable", "check_footprint_fill",
    "check_arrival_solution", "check_T2", "check_ik_branch",
    "check_cell_to_point", "check_point_to_cell", "check_cell_collision",
    "check_crossover_band", "check_elbow_goal", "check_dual_fill", "check_fewest_switches",
    "check_capsule_box_clearance", "check_sample_count", "check_replan_inflated",
    "check_inflated_radius", "check_move_is_safe", "check_lost_goal_scene",
    "check_astar_heuristic", "check_joint_free_mask", "check_farthest_safe", "check_synchronised_move",
    "check_astar", "check_trapezoid_time", "check_rrt_extend",
    "example_world", "example_dual_fill_problem", "example_switch_problem",
]
