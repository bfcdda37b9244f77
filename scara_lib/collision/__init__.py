"""Collisions of the robot with the scene: the one module that decides what touches what.

``cells``      the paper's cell model: a link occupies the cells whose centres lie in
               its capsule (Steps 3 and 5), for one cell or all cells at once
``clearance``  exact capsule-to-box distances on the real geometry
``motion``     the certified clearance of a path's executed motion (:func:`verify_motion`)
``swept``      the safe planner's masks: exact clearance of every cell and every move
"""
from .cells import EPS2, ColumnIK, Occupancy, capsule_cells, collision_masks, column_ik, link_occupancy
from .clearance import (MOVING_LINKS, BoxArrays, ConfigurationClearance, as_box_arrays, configuration_clearance,
                        min_clearance_over_boxes, moving_link_segments, point_box_distance, segment_box_distance,
                        signed_segment_box_distance)
from .motion import MotionCheck, Worst, max_point_speed, samples_needed, verify_motion
from .swept import SafeMasks, safe_masks

__all__ = ["EPS2", "ColumnIK", "Occupancy", "capsule_cells", "collision_masks", "column_ik", "link_occupancy",
           "MOVING_LINKS", "BoxArrays", "ConfigurationClearance", "as_box_arrays", "configuration_clearance",
           "min_clearance_over_boxes", "moving_link_segments", "point_box_distance", "segment_box_distance",
           "signed_segment_box_distance", "MotionCheck", "Worst", "max_point_speed", "samples_needed",
           "verify_motion", "SafeMasks", "safe_masks"]
