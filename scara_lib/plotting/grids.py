"""Drawing flood-fill matrices: cells with their numbers, walls, robots, paths.

Every function takes ``ax=None`` (a new figure and axes when omitted) and returns the
artists it made; none of them computes a plan.  Cell ``(r, c)`` is drawn centred at
``x = c, y = r`` with row 0 at the top, like the paper's tables.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.patches import FancyArrowPatch, Rectangle

from . import palette as P

__all__ = ["CODE_COLORS", "CODE_TEXT_COLORS", "WAVE_RANGE", "BOX_LABELS", "draw_matrix", "draw_walls",
           "draw_path_arrows", "draw_footprint", "draw_boxes", "draw_cell_mask"]

#: colours of the paper's codes, from the course palette (:mod:`scara_lib.plotting.palette`):
#: free white, obstacle dark grey, robot / start black, destination yellow.  (The paper's
#: Fig. 3 draws them blue, red and green; the course keeps one meaning per colour.)
CODE_COLORS = {0: P.FREE, -1: P.OBSTACLE, -2: P.START, -3: P.GOAL}

#: colour of the number written in a cell of each code (readable on its fill)
CODE_TEXT_COLORS = {-1: "white", -2: "white", -3: "black"}

#: the part of :data:`~scara_lib.plotting.palette.WAVE_CMAP` used for step values 1 .. vmax:
#: light blues only, so black numbers stay readable and the path on top stays visible
WAVE_RANGE = (0.12, 0.55)


def _axes(ax, shape=None):
    if ax is None:
        size = (0.55 * shape[1] + 1, 0.55 * shape[0] + 0.6) if shape is not None else None
        _, ax = plt.subplots(figsize=size)
    return ax


def _cell_rgba(values, vmax):
    rgba = np.ones(values.shape + (4,))
    for code, colour in CODE_COLORS.items():
        rgba[values == code] = plt.matplotlib.colors.to_rgba(colour)
    steps = values > 0
    if steps.any():
        t = values[steps] / max(vmax, 1)
        lo, hi = WAVE_RANGE
        rgba[steps] = plt.get_cmap(P.WAVE_CMAP)(lo + (hi - lo) * t)
    return rgba


def draw_matrix(values, *, ax=None, path=None, walls=None, numbers=True, vmax=None,
                fontsize=None, grid=True, title=None):
    """Draw a 2-D flood-fill matrix with its numbers in the cells.

    Parameters
    ----------
    values : array_like of int, shape (R, C)
        The paper's encoding plus step numbers (e.g. ``FloodFillResult.values``): 0 free
        (white), -1 obstacle (dark grey), -2 start (black), -3 destination (yellow), step
        values 1, 2, ... in light blues, darker for later steps.
    ax : matplotlib Axes, optional
    path : array_like of int, shape (N, 2), optional
        Drawn as arrows (:func:`draw_path_arrows`).
    walls : (walls_h, walls_v), optional
        Wall arrays of a :class:`~scara_lib.floodfill.WallMaze` (:func:`draw_walls`).
    numbers : bool, default True
        Write each cell's value in it (0 cells are left blank).
    vmax : int, optional
        Step value of the darkest colour (default: the largest value).
    title : str, optional

    Returns
    -------
    dict
        ``"image"``, ``"texts"`` (list), ``"grid"``, and ``"walls"`` / ``"path"`` when drawn.
    """
    values = np.asarray(values)
    if values.ndim != 2:
        raise ValueError(f"draw_matrix draws 2-D matrices, got shape {values.shape}")
    R, C = values.shape
    ax = _axes(ax, values.shape)
    vmax = int(values.max()) if vmax is None else vmax
    out = {"image": ax.imshow(_cell_rgba(values, vmax), interpolation="nearest")}
    texts = []
    if numbers:
        fs = fontsize or (9 if max(R, C) <= 14 else 6)
        for (r, c), v in np.ndenumerate(values):
            if v != 0:
                colour = CODE_TEXT_COLORS.get(int(v), "black")
                texts.append(ax.text(c, r, str(int(v)), ha="center", va="center",
                                     fontsize=fs, color=colour))
    out["texts"] = texts
    if grid:
        segs = [[(c - 0.5, -0.5), (c - 0.5, R - 0.5)] for c in range(C + 1)]
        segs += [[(-0.5, r - 0.5), (C - 0.5, r - 0.5)] for r in range(R + 1)]
        out["grid"] = ax.add_collection(LineCollection(segs, colors="0.75", linewidths=0.6))
    if walls is not None:
        out["walls"] = draw_walls(*walls, ax=ax)
    if path is not None and len(path) > 1:
        out["path"] = draw_path_arrows(path, ax=ax)
    ax.set_xticks(range(C))
    ax.set_yticks(range(R))
    ax.tick_params(length=0, labelsize=7)
    ax.set_xlim(-0.5, C - 0.5)
    ax.set_ylim(R - 0.5, -0.5)
    if title:
        ax.set_title(title, fontsize=10)
    return out


def draw_walls(walls_h, walls_v, *, ax=None, color=P.OBSTACLE, linewidth=2.5):
    """Draw maze walls (and the outer border) on cell edges, in the obstacle colour.

    Parameters
    ----------
    walls_h : array_like of bool, shape (R - 1, C)
        Wall between ``(r, c)`` and ``(r + 1, c)``.
    walls_v : array_like of bool, shape (R, C - 1)
        Wall between ``(r, c)`` and ``(r, c + 1)``.

    Returns
    -------
    LineCollection
    """
    wh, wv = np.asarray(walls_h, bool), np.asarray(walls_v, bool)
    R, C = wv.shape[0], wh.shape[1]
    ax = _axes(ax, (R, C))
    segs = [[(-0.5, -0.5), (C - 0.5, -0.5)], [(-0.5, R - 0.5), (C - 0.5, R - 0.5)],
            [(-0.5, -0.5), (-0.5, R - 0.5)], [(C - 0.5, -0.5), (C - 0.5, R - 0.5)]]
    segs += [[(c - 0.5, r + 0.5), (c + 0.5, r + 0.5)] for r, c in np.argwhere(wh)]
    segs += [[(c + 0.5, r - 0.5), (c + 0.5, r + 0.5)] for r, c in np.argwhere(wv)]
    lc = LineCollection(segs, colors=color, linewidths=linewidth, capstyle="projecting")
    return ax.add_collection(lc)


def draw_path_arrows(path, *, ax=None, color=P.PATH, linewidth=2.2, offset=(0.0, 0.0),
                     linestyle="-", label=None):
    """Draw a path of cells as one arrow per step (Step 5 / Fig. 2).

    Parameters
    ----------
    path : array_like of int, shape (N, 2)
        Cells ``(r, c)`` from start to destination.
    offset : (float, float)
        Shift ``(dr, dc)`` added to every point, e.g. to draw the centre of a footprint.
    color : colour, default the path colour (reddish purple)
    linestyle : str, default "-"
    label : str, optional
        Legend label, given to the first arrow only.

    Returns
    -------
    list of FancyArrowPatch
    """
    p = np.asarray(path, dtype=float) + np.asarray(offset, dtype=float)
    ax = _axes(ax)
    arrows = []
    for i, ((r0, c0), (r1, c1)) in enumerate(zip(p[:-1], p[1:])):
        a = FancyArrowPatch((c0, r0), (c1, r1), arrowstyle="-|>", mutation_scale=12,
                            color=color, linewidth=linewidth, linestyle=linestyle,
                            shrinkA=2, shrinkB=2, zorder=5, label=label if i == 0 else None)
        arrows.append(ax.add_patch(a))
    return arrows


def draw_footprint(footprint, at, *, ax=None, color=P.START, linewidth=2.0, fill=False,
                   alpha=1.0, linestyle="-", label=None):
    """Outline the robot's cells with its reference at ``at`` (the paper's black square).

    Parameters
    ----------
    footprint : array_like of int, shape (m, 2)
        Offsets from the reference (``FloodFillResult.footprint``).
    at : (int, int)
        Reference cell.
    color : colour, default the start colour (black)
        E.g. the path colour for the robot at the end of its path.
    label : str, optional
        Legend label, given to the first cell only.

    Returns
    -------
    list of Rectangle
    """
    ax = _axes(ax)
    cells = np.asarray(footprint) + np.asarray(at)
    return [ax.add_patch(Rectangle((c - 0.5, r - 0.5), 1, 1, fill=fill, edgecolor=color,
                                   facecolor=color if fill else "none", linewidth=linewidth,
                                   linestyle=linestyle, alpha=alpha, zorder=4,
                                   label=label if i == 0 else None))
            for i, (r, c) in enumerate(cells)]


def draw_cell_mask(mask, *, ax=None, color=P.WARN, alpha=0.45, hatch="//", label=None):
    """Shade the True cells of a 2-D boolean mask (e.g. where the reference may not go).

    The default colour is the palette's orange (a collision: the robot would hit
    something there), hatched, so the cells never look like obstacles.

    Returns
    -------
    list of Rectangle
    """
    mask = np.asarray(mask, dtype=bool)
    ax = _axes(ax, mask.shape)
    return [ax.add_patch(Rectangle((c - 0.5, r - 0.5), 1, 1, facecolor=color, alpha=alpha,
                                   hatch=hatch, edgecolor=color, linewidth=0, zorder=3,
                                   label=label if i == 0 else None))
            for i, (r, c) in enumerate(np.argwhere(mask))]


#: legend labels of the kinds of :func:`draw_boxes`
BOX_LABELS = {"obstacles": "obstacle", "robot": "robot (start)", "destination": "destination"}


def draw_boxes(boxes, shape, *, ax=None, grid=True, alpha=0.85, fill=True, edgecolor=None,
               linestyle="-", labels=None):
    """Draw a continuous world of rectangles (Fig. 3a) over the cell grid.

    Parameters
    ----------
    boxes : dict
        ``{"obstacles": [...], "robot": [...], "destination": [...]}``, rectangles
        ``(x0, y0, x1, y1)`` in cell units (x along columns, y along rows), as taken by
        :func:`scara_lib.worlds.rasterize_boxes`.  Colours: obstacles dark grey, robot
        black (the start), destination yellow with a black edge.
    shape : (int, int)
        Rows and columns of the grid.
    fill : bool, default True
        False: outlines only (e.g. the robot where it arrives, with ``edgecolor``).
    edgecolor : colour, optional
        Outline colour of every rectangle (default: none when filled, else the kind's colour).
    labels : dict, optional
        Legend label per kind, given to its first rectangle (default :data:`BOX_LABELS`;
        ``{}`` for none).

    Returns
    -------
    list of artists
    """
    R, C = shape
    ax = _axes(ax, shape)
    colours = {"obstacles": CODE_COLORS[-1], "robot": CODE_COLORS[-2],
               "destination": CODE_COLORS[-3]}
    labels = BOX_LABELS if labels is None else labels
    arts = []
    for kind, rects in boxes.items():
        if kind not in colours:
            raise ValueError(f"unknown kind of box {kind!r}: expected one of {sorted(colours)}")
        for i, (x0, y0, x1, y1) in enumerate(rects):
            if fill:
                edge = edgecolor or ("black" if kind == "destination" else "none")
            else:
                edge = edgecolor or colours[kind]
            arts.append(ax.add_patch(Rectangle(
                (x0, y0), x1 - x0, y1 - y0, alpha=alpha, fill=fill,
                facecolor=colours[kind] if fill else "none", edgecolor=edge,
                linewidth=1.0 if fill else 2.0, linestyle=linestyle,
                label=labels.get(kind) if i == 0 else None)))
    if grid:
        segs = [[(c, 0), (c, R)] for c in range(C + 1)] + [[(0, r), (C, r)] for r in range(R + 1)]
        arts.append(ax.add_collection(LineCollection(segs, colors="0.6", linewidths=0.6)))
    ax.set_xlim(0, C)
    ax.set_ylim(R, 0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (columns)")
    ax.set_ylabel("y (rows)")
    return arts
