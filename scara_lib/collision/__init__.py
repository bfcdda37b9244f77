"""Collisions of the robot with the scene: the one package that decides what touches what.

``clearance``  exact capsule-to-box distances on the real geometry (and the SCARA's
               structure: links 1-2 per (θ1, θ2), the quill a vertical capsule)
``cells``      the paper's cell model: a pose is refused when a link overlaps a -1 cell
               (Steps 3 and 5), at any configuration, every cell, every joint node
``motion``     the certified clearance of an executed motion (:func:`verify_motion`)
               and the one certifier of straight joint motions (:func:`certify_motions`)
``swept``      the safe planners' masks: states and moves that keep a margin
"""
from .clearance import (MOVING_LINKS, ConfigurationClearance, CSpaceSlice, arm_clearance, configuration_clearance,
                        cspace_slice, gap_z,
                        min_clearance_over_boxes, moving_link_segments, point_box_distance, quill_span,
                        rect_distance, segment_box_distance, signed_segment_box_distance, vertical_clearance)
from .cells import TOUCH, Occupancy, cell_masks, inside_matrix, link_cells, link_occupancy, node_masks, pose_free
from .motion import (MAX_SAMPLES, MIN_TOLERANCE, MotionCheck, Worst, certify_motions, certify_segments,
                     link_travel, max_point_speed, samples_needed, verify_motion)
from .swept import SafeMasks, node_clearance, safe_cell_masks, safe_node_masks

__all__ = ["MOVING_LINKS", "ConfigurationClearance", "CSpaceSlice", "arm_clearance", "configuration_clearance",
           "cspace_slice", "gap_z",
           "min_clearance_over_boxes", "moving_link_segments", "point_box_distance", "quill_span", "rect_distance",
           "segment_box_distance", "signed_segment_box_distance", "vertical_clearance", "TOUCH", "Occupancy",
           "cell_masks", "inside_matrix", "link_cells", "link_occupancy", "node_masks", "pose_free", "MAX_SAMPLES",
           "MIN_TOLERANCE", "MotionCheck", "Worst", "certify_motions", "certify_segments", "link_travel",
           "max_point_speed", "samples_needed", "verify_motion", "SafeMasks", "node_clearance", "safe_cell_masks",
           "safe_node_masks"]
