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

__all__ = ["CODE_COLORS", "draw_matrix", "draw_walls", "draw_path_arrows", "draw_footprint",
           "draw_boxes", "draw_cell_mask"]

#: colours of the paper's codes: obstacles blue, robot red, destination green (Fig. 3)
CODE_COLORS = {0: "#ffffff", -1: "#3b6fb6", -2: "#d62728", -3: "#2ca02c"}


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
        rgba[steps] = plt.get_cmap("YlOrBr")(0.12 + 0.45 * t)
    return rgba


def draw_matrix(values, *, ax=None, path=None, walls=None, numbers=True, vmax=None,
                fontsize=None, grid=True, title=None):
    """Draw a 2-D flood-fill matrix with its numbers in the cells.

    Parameters
    ----------
    values : array_like of int, shape (R, C)
        The paper's encoding plus step numbers (e.g. ``FloodFillResult.values``).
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
                colour = "white" if v in (-1, -2, -3) else "black"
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


def draw_walls(walls_h, walls_v, *, ax=None, color="black", linewidth=2.5):
    """Draw maze walls (and the outer border) on cell edges.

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


def draw_path_arrows(path, *, ax=None, color="#7b2d8b", linewidth=1.8, offset=(0.0, 0.0)):
    """Draw a path of cells as one arrow per step (Step 5 / Fig. 2).

    Parameters
    ----------
    path : array_like of int, shape (N, 2)
        Cells ``(r, c)`` from start to destination.
    offset : (float, float)
        Shift ``(dr, dc)`` added to every point, e.g. to draw the centre of a footprint.

    Returns
    -------
    list of FancyArrowPatch
    """
    p = np.asarray(path, dtype=float) + np.asarray(offset, dtype=float)
    ax = _axes(ax)
    arrows = []
    for (r0, c0), (r1, c1) in zip(p[:-1], p[1:]):
        a = FancyArrowPatch((c0, r0), (c1, r1), arrowstyle="-|>", mutation_scale=11,
                            color=color, linewidth=linewidth, shrinkA=2, shrinkB=2, zorder=5)
        arrows.append(ax.add_patch(a))
    return arrows


def draw_footprint(footprint, at, *, ax=None, color="black", linewidth=2.0, fill=False,
                   alpha=1.0):
    """Outline the robot's cells with its reference at ``at`` (the paper's black square).

    Parameters
    ----------
    footprint : array_like of int, shape (m, 2)
        Offsets from the reference (``FloodFillResult.footprint``).
    at : (int, int)
        Reference cell.

    Returns
    -------
    list of Rectangle
    """
    ax = _axes(ax)
    cells = np.asarray(footprint) + np.asarray(at)
    return [ax.add_patch(Rectangle((c - 0.5, r - 0.5), 1, 1, fill=fill, edgecolor=color,
                                   facecolor=color if fill else "none", linewidth=linewidth,
                                   alpha=alpha, zorder=4))
            for r, c in cells]


def draw_cell_mask(mask, *, ax=None, color="#888888", alpha=0.35, hatch="//"):
    """Shade the True cells of a 2-D boolean mask (e.g. where the reference may not go).

    Returns
    -------
    list of Rectangle
    """
    mask = np.asarray(mask, dtype=bool)
    ax = _axes(ax, mask.shape)
    return [ax.add_patch(Rectangle((c - 0.5, r - 0.5), 1, 1, facecolor=color, alpha=alpha,
                                   hatch=hatch, edgecolor="0.3", linewidth=0, zorder=3))
            for r, c in np.argwhere(mask)]


def draw_boxes(boxes, shape, *, ax=None, grid=True, alpha=0.85):
    """Draw a continuous world of rectangles (Fig. 3a) over the cell grid.

    Parameters
    ----------
    boxes : dict
        ``{"obstacles": [...], "robot": [...], "destination": [...]}``, rectangles
        ``(x0, y0, x1, y1)`` in cell units (x along columns, y along rows), as taken by
        :func:`scara_lib.worlds.rasterize_boxes`.
    shape : (int, int)
        Rows and columns of the grid.

    Returns
    -------
    list of artists
    """
    R, C = shape
    ax = _axes(ax, shape)
    colours = {"obstacles": CODE_COLORS[-1], "robot": CODE_COLORS[-2],
               "destination": CODE_COLORS[-3]}
    arts = []
    for kind, rects in boxes.items():
        for x0, y0, x1, y1 in rects:
            arts.append(ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, alpha=alpha,
                                               facecolor=colours[kind], edgecolor="none")))
    if grid:
        segs = [[(c, 0), (c, R)] for c in range(C + 1)] + [[(0, r), (C, r)] for r in range(R + 1)]
        arts.append(ax.add_collection(LineCollection(segs, colors="0.6", linewidths=0.6)))
    ax.set_xlim(0, C)
    ax.set_ylim(R, 0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (columns)")
    ax.set_ylabel("y (rows)")
    return arts
