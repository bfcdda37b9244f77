"""One palette, one meaning per colour, in every notebook.

The colours are Okabe and Ito's colour-blind-safe set (Okabe & Ito, *Color
Universal Design*, 2008), plus greys for what is not the robot.  Each colour has
exactly one meaning across the course, so a student who has learnt "blue is the
arm with elbow solution 1" in notebook 03 reads every later figure the same way:

==================  =========  ====================================================
name                colour     meaning
==================  =========  ====================================================
``ELBOW1``          blue       the arm, and everything of arrival solution 1
``ELBOW2``          vermillion the arm with arrival solution 2 (dashed where lines)
``START``           black      the start (a filled black circle / the start pose)
``GOAL``            yellow     the goal / destination (a star with a black edge)
``PATH``            purple     a backtracked path (reddish purple)
``WAVE``            sky blue   cells reached by the wavefront (a sequential map)
``OBSTACLE``        dark grey  obstacles, walls and boxes (hatched where filled)
``FREE``            white      free cells
``CROSSOVER``       green      the crossover band / the cells where elbows change
``WARN``            orange     a collision, the worst point, what went wrong
``MARGIN``          purple     a safety margin line (dashed, never beside a path)
``GHOST``           light grey a pose drawn only for reference (e.g. the start pose
                               behind a later pose): never the obstacle grey
==================  =========  ====================================================

The start is never drawn in obstacle grey and the arm never in the colour of the
region behind it: draw regions with ``region_colour`` (light tints), arms with
the full colours.
"""
from __future__ import annotations

__all__ = ["ELBOW1", "ELBOW2", "START", "GOAL", "PATH", "WAVE", "OBSTACLE", "FREE", "CROSSOVER",
           "WARN", "MARGIN", "GHOST", "WAVE_CMAP", "ELBOW_STYLE", "region_colour"]

# Okabe-Ito
ELBOW1 = "#0072B2"      # blue
ELBOW2 = "#D55E00"      # vermillion
START = "#000000"       # black
GOAL = "#F0E442"        # yellow (with a black edge)
PATH = "#CC79A7"        # reddish purple
WAVE = "#56B4E9"        # sky blue
CROSSOVER = "#009E73"   # bluish green
WARN = "#E69F00"        # orange
MARGIN = "#CC79A7"      # the margin line is dashed reddish purple (never near a path)
# greys
OBSTACLE = "#4D4D4D"
FREE = "#FFFFFF"
GHOST = "#BBBBBB"

#: a sequential colour map for wavefront values (light = early, dark = late)
WAVE_CMAP = "Blues"

#: (colour, line style) of each arrival solution; solution 2 is also dashed so
#: the two differ without colour
ELBOW_STYLE = {1: (ELBOW1, "-"), 2: (ELBOW2, "--")}


def region_colour(colour: str, strength: float = 0.25) -> tuple:
    """A light tint of ``colour`` for regions, so an arm drawn on it stays visible.

    Examples
    --------
    >>> region_colour("#0072B2", 0.0)
    (1.0, 1.0, 1.0, 1.0)
    """
    from matplotlib.colors import to_rgb
    r, g, b = to_rgb(colour)
    s = float(strength)
    return (1 - s * (1 - r), 1 - s * (1 - g), 1 - s * (1 - b), 1.0)
