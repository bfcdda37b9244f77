"""Drawing functions.  They take ``ax=None`` (a new axes is made when omitted),
never compute a plan themselves, and return the artists they made.

One submodule per notebook topic; everything is re-exported here.
"""
from .robot import *  # noqa: F401,F403  (notebook 03: arm, obstacles, workspace, IK)
from .grids import (CODE_COLORS, draw_boxes, draw_cell_mask, draw_footprint, draw_matrix,
                    draw_path_arrows, draw_walls)
from .planner import *  # noqa: F401,F403  (notebooks 04-05: matrices, occupied cells, paths)
from .real_arm import *  # noqa: F401,F403  (notebook 06: the real arm against the real boxes)
from .workspace import *  # noqa: F401,F403  (notebook 04: frame e, the matrix, the test of one cell)
from . import palette  # noqa: F401  (one colour, one meaning, in every notebook)
from .trajectory import *  # noqa: F401,F403  (notebook 07: joint speeds, rest-to-rest vs blended; the tool's path)
