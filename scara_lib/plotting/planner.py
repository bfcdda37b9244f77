"""Drawings of the discretised workspace and of planned paths (notebooks 04 and 05).

Every function takes ``ax=None`` / ``axes=None`` (new axes are made when
omitted), only *draws* what :mod:`scara_lib.planners` and
:mod:`scara_lib.collision` computed, never plans, and returns the list of
artists it added.

Functions
---------
draw_matrices_fig12    the two matrices of Fig. 12 (obstacles, start, goal), 3-D or one layer
draw_occupied_cells    the cells the links occupy for one cell and one solution
draw_path_3d           Fig. 14: the path, solution 1 and solution 2 segments told apart
draw_path_top          the same path seen from above, with the crossover cells
label_boxes_top        the boxes' names and z ranges beside their footprints, not overlapping
draw_joint_trajectory  θ1, θ2 (degrees) and d against time, elbow changes marked
animate_path           a FuncAnimation of the arm moving along the path

Colours
-------
The course's palette (:mod:`scara_lib.plotting.palette`): ``palette="colorblind"``
(default) draws solution 1 in Okabe-Ito blue with a solid line and solution 2 in
Okabe-Ito vermillion with a dashed line, so the two stay apart in any
colour-vision deficiency and in grey print; ``palette="paper"`` uses the paper's
green / red (still solid / dashed).  Whatever the palette: the start is black
(its pose light grey, ``GHOST``), the goal a yellow star, obstacles dark grey,
the crossover band green, step counts the "Blues" map.
"""
from __future__ import annotations

import base64
import warnings
from io import BytesIO
from pathlib import Path
from tempfile import TemporaryDirectory

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.animation import FuncAnimation, HTMLWriter
from matplotlib.cm import ScalarMappable
from matplotlib.colors import BoundaryNorm, ListedColormap, to_rgb, to_rgba
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Polygon
from matplotlib.ticker import MaxNLocator
from PIL import Image

from . import palette as _PAL

from ..kinematics import solution_of
from ..timing import joint_trajectory
from .axes import axes_2d, axes_3d, frame0_axes_3d, is_3d, set_equal_3d
from .robot import box_z_text, draw_boxes_3d, draw_boxes_top, draw_robot, draw_robot_top

__all__ = ["PALETTES", "draw_matrices_fig12", "draw_occupied_cells", "draw_path_3d", "draw_path_top",
           "draw_joint_trajectory", "animate_path", "animate_motion", "label_boxes_top",
           "ANIMATION_FIGSIZE", "ANIMATION_DPI"]

#: line styles of solution 1 and solution 2 per palette: (colour, linestyle)
PALETTES = {
    "colorblind": dict(_PAL.ELBOW_STYLE),                          # Okabe-Ito blue, vermillion
    "paper": {1: ("#2ca02c", "-"), 2: ("#d62728", "--")},         # the paper's green, red
}
#: Fig. 11/12 colours (the course palette): obstacles, start, goal
OBSTACLE_COLOR, START_COLOR, GOAL_COLOR = _PAL.OBSTACLE, _PAL.START, _PAL.GOAL
#: marker of each link's cells in the occupancy drawing (all in the elbow's colour)
LINK_MARKERS = {"link1": "s", "link2": "o", "link3": "^"}


def _wave_cmap(vmax):
    """The "Blues" map from a light blue up (white stays for unreached cells), one colour per step."""
    base = plt.get_cmap(_PAL.WAVE_CMAP)
    n = max(int(vmax), 1)
    cmap = ListedColormap(base(np.linspace(0.18, 1.0, n)))
    norm = BoundaryNorm(np.arange(0.5, n + 1.5), n)
    return cmap, norm


def label_boxes_top(ax, boxes, *, avoid=(), heights=True, fontsize=8, sep=", "):
    """Write each box's name (and its z range) beside its footprint, seen from above.

    With ``heights`` a label reads ``"block A, z 0.00–0.25 m"`` (:func:`box_z_text`;
    a box without a name gets its z range alone): seen from above an arm drawn
    across a box may pass over it, and the range says whether it can.  Without
    ``heights``, the name alone (boxes without a name get no label).  Each label
    goes above, below, right or left of its box (eight places), wherever it covers
    the fewest other labels, boxes and ``avoid`` points ((n, 2): the first one,
    e.g. the goal, never if it can; the others, e.g. the path, as few as it can).
    ``sep`` goes between the name and the range (``"\\n"``: two lines, a narrower
    label).  Call it after the axes' limits are set.

    Returns
    -------
    list of artists (one Text per labelled box, in the boxes' order)
    """
    ax.apply_aspect()
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    bb = ax.get_window_extent()
    sx, sy = (x1 - x0) / max(bb.width, 1), (y1 - y0) / max(bb.height, 1)    # data units per pixel
    px = ax.figure.dpi / 72.0 * fontsize
    gm = 9 * ax.figure.dpi / 72.0 * max(sx, sy)
    rects = [(b.lo[0], b.lo[1], b.hi[0], b.hi[1]) for b in boxes]
    pts = np.asarray(avoid, float).reshape(-1, 2) if len(avoid) else np.zeros((0, 2))
    placed, artists = [], []

    def overlap(a, b):
        return max(0.0, min(a[2], b[2]) - max(a[0], b[0])) * max(0.0, min(a[3], b[3]) - max(a[1], b[1]))

    for i, b in enumerate(boxes):
        name = getattr(b, "name", "") or ""
        text = sep.join(t for t in (name, box_z_text(b) if heights else "") if t)
        if not text:
            continue
        lines = text.split("\n")
        w, h = 0.56 * px * max(map(len, lines)) * sx, 1.25 * px * len(lines) * sy
        lo, hi = b.lo, b.hi
        cx, cy, g = (lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.008
        cands = [(cx - w / 2, hi[1] + g, "center", "bottom"), (cx - w / 2, lo[1] - g - h, "center", "top"),
                 (hi[0] + g, cy - h / 2, "left", "center"), (lo[0] - g - w, cy - h / 2, "right", "center"),
                 (lo[0], hi[1] + g, "left", "bottom"), (hi[0] - w, hi[1] + g, "right", "bottom"),
                 (lo[0], lo[1] - g - h, "left", "top"), (hi[0] - w, lo[1] - g - h, "right", "top")]
        best = None
        for order, (lx, ly, ha, va) in enumerate(cands):
            r = (lx, ly, lx + w, ly + h)
            area = w * h
            cost = sum(overlap(r, q) for q in placed) * 4 + sum(overlap(r, q) for j, q in enumerate(rects) if j != i)
            # the first avoid point (the goal, a star about 9 points across) must never be covered;
            # the others (the path) preferably not
            m = np.where(np.arange(len(pts)) == 0, gm, g)[:, None] if len(pts) else np.zeros((0, 1))
            inside = np.all((pts > np.array(r[:2]) - m) & (pts < np.array(r[2:]) + m), axis=1)
            cost += (3.0 * inside[:1].sum() + 0.25 * inside[1:].sum()) * area
            if r[0] < x0 or r[2] > x1 or r[1] < y0 or r[3] > y1:
                cost += 2.0 * area
            cost += order * 1e-6 * area
            if best is None or cost < best[0]:
                best = (cost, r, ha, va)
        _, r, ha, va = best
        placed.append(r)
        x = {"center": (r[0] + r[2]) / 2, "left": r[0], "right": r[2]}[ha]
        y = {"bottom": r[1], "top": r[3], "center": (r[1] + r[3]) / 2}[va]
        artists.append(ax.text(x, y, text, fontsize=fontsize, ha=ha, va=va, zorder=12,
                               bbox=dict(boxstyle="round,pad=0.15", fc="w", ec="none", alpha=0.75)))
    return artists


def _palette(name):
    try:
        return PALETTES[name]
    except KeyError:
        raise ValueError(f"palette must be one of {sorted(PALETTES)}, got {name!r}") from None


def _result_parts(obj):
    """(workspace, result or None) from a Workspace or a PlanResult."""
    if hasattr(obj, "workspace"):
        return obj.workspace, obj
    if hasattr(obj, "matrices"):
        return obj, None
    raise TypeError(f"expected a Workspace or a PlanResult, got {type(obj).__name__}")


def _cell_points(grid, cells):
    """Frame-0 centres of cells (n, 3), also for cells outside the matrix."""
    cells = np.asarray(cells).reshape(-1, 3)
    return grid.e_to_0(grid.cell_to_e(cells[:, 0], cells[:, 1], cells[:, 2]))


# ---------------------------------------------------------------- Fig. 12
def draw_matrices_fig12(workspace_or_result, *, layer=None, axes=None, values=False, max_obstacles=6000,
                        show_cross=None, colorbar=None):
    """The two matrices of Fig. 12: (a) arrival solution 1, (b) arrival solution 2.

    Cells are drawn at their indices, like the paper (which draws obstacles
    black, the start red and the goal green); here in the course palette:
    obstacles (-1) dark grey, the start (-2, in its own solution's matrix
    only) black, the goal (-3, in both) a yellow star.

    Parameters
    ----------
    workspace_or_result : Workspace or PlanResult
    layer : int, optional
        Draw only height ``h = layer`` as an image (rows f down, columns c
        across); default: all cells as a 3-D scatter over (f, c, h).
    axes : two Axes (3-D without ``layer``, 2-D with it), optional
    values : bool
        With a PlanResult and a ``layer``: show the filled step counts too.
    max_obstacles : int
        In 3-D, draw at most this many obstacle cells (the ones on the
        obstacles' surfaces first), to keep the figure light.
    show_cross : bool, optional
        With a PlanResult and a ``layer``: outline the cells of the crossover
        band (``result.cross``) in green.  Default: with ``values``.
    colorbar : bool, optional
        With ``values`` and a ``layer``: a colour bar of the step counts
        ("Blues", light = early).  Default: with ``values``.

    Returns
    -------
    list of artists
    """
    ws, res = _result_parts(workspace_or_result)
    M = ws.matrices()
    if values and res is not None:
        M = res.values
    F, C, H = M.shape[1:]
    if axes is None:
        fig = plt.figure(figsize=(10.5, 4.8))
        proj = None if layer is not None else "3d"
        axes = [fig.add_subplot(1, 2, k + 1, projection=proj) for k in range(2)]
    axes = list(np.ravel(axes))
    if len(axes) != 2:
        raise ValueError("draw_matrices_fig12 needs two axes")
    artists = []
    if layer is not None:
        layer = int(layer)
        if not 0 <= layer < H:
            raise ValueError(f"layer must be in [0, {H - 1}], got {layer}")
        filled = values and res is not None
        show_cross = filled if show_cross is None else (bool(show_cross) and res is not None)
        colorbar = filled if colorbar is None else (bool(colorbar) and filled)
        vmax = max(1, int(M.max()))
        cmap, norm = _wave_cmap(vmax)
        start_k = ws.start_elbow.index
        for k, ax in enumerate(axes):
            if is_3d(ax):
                raise ValueError("a layer is drawn on 2-D axes")
            S = M[k, :, :, layer]
            rgb = np.ones(S.shape + (3,))
            if filled:
                pos = S > 0
                rgb[pos] = cmap(norm(S[pos]))[:, :3]
            rgb[S == -1] = to_rgb(OBSTACLE_COLOR)
            artists.append(ax.imshow(rgb, origin="upper", interpolation="nearest",
                                     extent=(-0.5, C - 0.5, F - 0.5, -0.5)))
            handles = [Line2D([], [], marker="s", ls="", ms=8, color=OBSTACLE_COLOR, label="obstacle (−1)")]
            if show_cross and np.any(res.cross):
                cr = res.cross if res.cross.ndim == 2 else res.cross[:, :, layer]
                ff, cc = np.nonzero(cr)
                artists.append(ax.scatter(cc, ff, s=22, marker="s", facecolors="none", edgecolors=_PAL.CROSSOVER,
                                          linewidths=1.3, zorder=4))
                handles.append(Line2D([], [], marker="s", ls="", ms=7, mfc="none", mec=_PAL.CROSSOVER, mew=1.3,
                                      label="crossover band"))
            s = ws.start_cell
            if k == start_k and int(s[2]) == layer:
                artists.append(ax.scatter([s[1]], [s[0]], s=45, marker="o", c=START_COLOR, zorder=6))
                handles.append(Line2D([], [], marker="o", ls="", color=START_COLOR, label="start (−2)"))
            g = ws.goal_cell
            if int(g[2]) == layer:
                artists.append(ax.scatter([g[1]], [g[0]], s=160, marker="*", c=GOAL_COLOR, edgecolors="k",
                                          linewidths=0.8, zorder=7))
                handles.append(Line2D([], [], marker="*", ls="", ms=11, color=GOAL_COLOR, mec="k",
                                      label="goal (−3)" if not filled else "goal"))
            ax.set_xlabel("column c (along $y_e$ = +x0)")
            ax.set_ylabel("row f (along $x_e$ = −y0)")
            artists.append(ax.set_title(f"({'ab'[k]}) solution {k + 1}, layer h = {layer}", fontsize=10))
            artists.append(ax.legend(handles=handles, loc="lower left", fontsize=7, framealpha=0.9))
        if colorbar:
            cb = axes[0].figure.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes, shrink=0.85, pad=0.02,
                                         ticks=np.unique(np.linspace(1, vmax, min(vmax, 8)).round().astype(int)))
            cb.set_label("steps from the start (value of the cell)")
            artists.append(cb.ax)
    else:
        obst = ws.obstacle_cells
        # surface cells of the obstacles first (interior cells are hidden anyway)
        pad = np.pad(obst, 1, constant_values=False)
        inner = obst.copy()
        for ax_ in range(3):
            for sh in (1, -1):
                inner &= np.roll(pad, sh, axis=ax_)[1:-1, 1:-1, 1:-1]
        surf = np.argwhere(obst & ~inner)
        if len(surf) > max_obstacles:
            surf = surf[np.linspace(0, len(surf) - 1, max_obstacles).astype(int)]
        for k, ax in enumerate(axes):
            if not is_3d(ax):
                raise ValueError("the 3-D view needs 3-D axes (or give a layer)")
            artists.append(ax.scatter(surf[:, 0], surf[:, 1], surf[:, 2], s=4, c=OBSTACLE_COLOR,
                                      marker="s", alpha=0.35, depthshade=False, label="obstacle (−1)"))
            for val, col, mk, sz, lab in ((-2, START_COLOR, "o", 90, "start (−2)"),
                                          (-3, GOAL_COLOR, "*", 260, "goal (−3)")):
                Q = np.argwhere(M[k] == val)
                if len(Q):
                    artists.append(ax.scatter(Q[:, 0], Q[:, 1], Q[:, 2], s=sz, c=col, marker=mk,
                                              edgecolors="k", depthshade=False, label=lab, zorder=10))
            ax.set_xlim(0, F - 1)
            ax.set_ylim(0, C - 1)
            ax.set_zlim(0, H - 1)
            ax.set_box_aspect((F, C, H * ws.grid.dz / ws.grid.relation))
            ax.set_xlabel("f")
            ax.set_ylabel("c")
            ax.set_zlabel("h")
            ax.view_init(elev=25, azim=-130)
            artists.append(ax.set_title(f"({'ab'[k]}) matrix of arrival solution {k + 1}", fontsize=10))
            artists.append(ax.legend(loc="upper left", fontsize=8))
    return artists


# ---------------------------------------------------------------- occupied cells
def draw_occupied_cells(robot, grid, obstacles, occupancy, *, ax=None, near=0.12, title=True):
    """The cells the links occupy for one cell and one elbow, as computed.

    Parameters
    ----------
    robot : Scara
    grid : WorkspaceGrid
    obstacles : ndarray of bool, (F, C, H)
    occupancy : Occupancy
        From :func:`scara_lib.collision.link_occupancy` (the planner's rule);
        this function only draws it.

    Notes
    -----
    The arm and its links' cells are drawn in the elbow's colour (blue for
    solution 1, vermillion for solution 2), one marker per link (link 1
    squares, link 2 circles, link 3 triangles); the cells on an obstacle or
    outside the matrix are orange crosses; obstacle cells within ``near``
    metres of the arm are dark grey; the tested cell's centre is a white
    square.  Frame-0 coordinates.

    Returns
    -------
    list of artists
    """
    ax = axes_3d(ax)
    occ = occupancy
    colour = _PAL.ELBOW_STYLE[int(occ.elbow)][0]
    artists = []
    pts_all = [occ.point]
    for name, cells in occ.cells.items():
        Q = _cell_points(grid, cells)
        pts_all.append(Q)
        hit = occ.hits[name]
        if np.any(~hit):
            artists.append(ax.scatter(*Q[~hit].T, s=10, marker=LINK_MARKERS.get(name, "s"), c=colour,
                                      alpha=0.5, depthshade=False, label=f"{name} cells"))
        if np.any(hit):
            artists.append(ax.scatter(*Q[hit].T, s=40, marker="x", c=_PAL.WARN, linewidths=2, depthshade=False,
                                      label=f"{name} on obstacle / outside", zorder=8))
    Q = np.concatenate([p.reshape(-1, 3) for p in pts_all])
    lo, hi = Q.min(axis=0) - near, Q.max(axis=0) + near
    ob = np.argwhere(obstacles)
    if len(ob):
        Q = _cell_points(grid, ob)
        keep = np.all((Q >= lo) & (Q <= hi), axis=1)
        if np.any(keep):
            artists.append(ax.scatter(*Q[keep].T, s=6, marker="s", c=OBSTACLE_COLOR, alpha=0.25,
                                      depthshade=False, label="obstacle cells"))
    if occ.q is not None:
        artists += draw_robot(robot, *occ.q, ax=ax, color=colour, alpha=0.6)
    artists.append(ax.scatter(*occ.point, s=70, marker="s", c="w", edgecolors="k", depthshade=False,
                              zorder=9, label=f"cell {occ.cell}"))
    lo[2] = min(lo[2], 0.0)
    frame0_axes_3d(ax, lo, hi, (28, -60))
    if title:
        ok = occ.free
        artists.append(ax.set_title(occ.describe() if ok else "✗ " + occ.describe(), fontsize=9, color="k"))
    artists.append(ax.legend(loc="upper left", fontsize=7))
    return artists


# ---------------------------------------------------------------- Fig. 14
def _segments(result):
    """Runs of waypoints with the same T: list of (T, points (m, 3))."""
    T, pts = result.elbows, result.points
    runs = []
    if len(T) == 0:
        return runs
    start = 0
    for i in range(1, len(T) + 1):
        if i == len(T) or T[i] != T[start]:
            # a run ends at i-1 and reaches on to the next waypoint (on the dual grid an elbow
            # change stays in its cell, a zero-length step; in joint space it crosses θ2 = 0)
            runs.append((int(T[start]), pts[start:i + 1]))
            start = i
    return runs


def _path_handles(pal, result):
    h = [Line2D([], [], color=pal[1][0], ls=pal[1][1], lw=2.5, label="arrival solution 1"),
         Line2D([], [], color=pal[2][0], ls=pal[2][1], lw=2.5, label="arrival solution 2"),
         Line2D([], [], marker="o", ls="", color=START_COLOR, label="start"),
         Line2D([], [], marker="*", ls="", ms=13, color=GOAL_COLOR, mec="k", label="goal")]
    if result.switches:
        h.append(Line2D([], [], marker="D", ls="", color="w", mec="k", label="elbow change"))
    return h


def draw_path_3d(result, *, ax=None, palette="colorblind", obstacles=None, robot=None, lw=2.5,
                 view=(25, -55)):
    """Fig. 14: the planned path in 3-D.

    Segments travelled with arrival solution 1 and 2 in two colours and two
    line styles (see ``palette``), the start a circle, the goal an asterisk,
    elbow changes diamonds, the obstacles' boxes (``obstacles``: a sequence
    of Box, e.g. ``scene.obstacles``, dark grey) and, with ``robot``, the arm
    at the start (light grey, ``GHOST``: a reference pose).

    Returns
    -------
    list of artists
    """
    ax = axes_3d(ax)
    pal = _palette(palette)
    artists = []
    if obstacles:
        artists += draw_boxes_3d(obstacles, ax=ax, color=OBSTACLE_COLOR)
    if robot is not None and len(result.joints):
        artists += draw_robot(robot, *result.joints[0], ax=ax, color=_PAL.GHOST, alpha=0.8)
    for T, P in _segments(result):
        col, ls = pal[T]
        (ln,) = ax.plot(*P.T, color=col, ls=ls, lw=lw, marker=".", ms=4)
        artists.append(ln)
    g = np.asarray(result.goal, float)
    if len(result.points):
        s = result.points[0]
        artists.append(ax.scatter(*s, s=60, marker="o", c=START_COLOR, depthshade=False, zorder=9))
        sw = np.flatnonzero(np.diff(result.elbows) != 0) + 1
        if sw.size:
            artists.append(ax.scatter(*result.points[sw].T, s=70, marker="D", c="w", edgecolors="k",
                                      depthshade=False, zorder=9))
    artists.append(ax.scatter(*g, s=260, marker="*", c=GOAL_COLOR, edgecolors="k", depthshade=False, zorder=10))
    grid = result.grid
    R = max(abs(grid.c1), abs(grid.c2))
    frame0_axes_3d(ax, (-R, -R, 0.0), (R, R, max(grid.z_max, 0.1)), view)
    ax.set_box_aspect(ax._box_aspect, zoom=0.9)           # room for the z label at the right
    artists.append(ax.legend(handles=_path_handles(pal, result), loc="upper left", fontsize=8))
    return artists


def draw_path_top(result, *, ax=None, palette="colorblind", obstacles=None, robot=None, show_cross=True,
                  lw=2.5, legend=True, labels=True, heights=True):
    """The planned path seen from above (x0-y0), like :func:`draw_path_3d`.

    With ``show_cross`` the columns of the crossover band (``result.cross``:
    both matrices linked, the elbow can change there) are small green dots;
    with ``robot`` the arm at the start (light grey, ``GHOST``) and at the goal
    (a light tint of its solution's colour) are drawn from above, and the reach
    circle.  Boxes are dark grey and labelled (``labels``) with their name and,
    with ``heights``, their z range (e.g. ``"block A, z 0.00–0.25 m"``): seen
    from above, a link drawn across a box may pass above it.

    Returns
    -------
    list of artists
    """
    ax = axes_2d(ax)
    pal = _palette(palette)
    grid = result.grid
    artists = []
    if obstacles:
        artists += draw_boxes_top(obstacles, ax=ax, color=OBSTACLE_COLOR, alpha=0.6, labels=False)
    if robot is not None:
        R = robot.reach()[1]
        t = np.linspace(0, 2 * np.pi, 361)
        (ln,) = ax.plot(R * np.cos(t), R * np.sin(t), ":", color="0.4", lw=0.8)
        artists.append(ln)
        if len(result.joints):
            artists += draw_robot_top(robot, *result.joints[0], ax=ax, color=_PAL.GHOST, alpha=0.55)
            artists += draw_robot_top(robot, *result.joints[-1], ax=ax, color=pal[int(result.elbows[-1])][0],
                                      alpha=0.25)
    # only the dual grid's results have a crossover band (the joint grid changes elbow through θ2 = 0)
    show_cross = show_cross and hasattr(result, "cross") and bool(np.any(result.cross))
    if show_cross:
        y_f, x_c, _ = grid.axes_0()
        cross = np.any(result.cross, axis=2)          # the linked cells, seen from above
        f, c = np.nonzero(cross)
        artists.append(ax.scatter(x_c[c], y_f[f], s=12, c=_PAL.CROSSOVER, marker="o", zorder=6,
                                  label="crossover band"))
    for T, P in _segments(result):
        col, ls = pal[T]
        (ln,) = ax.plot(P[:, 0], P[:, 1], color=col, ls=ls, lw=lw, zorder=7)
        artists.append(ln)
    if len(result.points):
        (s,) = ax.plot(*result.points[0, :2], "o", color=START_COLOR, ms=8, zorder=9)
        artists.append(s)
        sw = np.flatnonzero(np.diff(result.elbows) != 0) + 1
        if sw.size:
            (m,) = ax.plot(result.points[sw, 0], result.points[sw, 1], "D", color="w", mec="k", ms=8, zorder=9)
            artists.append(m)
    g = result.goal
    (gs,) = ax.plot([g[0]], [g[1]], "*", color=GOAL_COLOR, mec="k", ms=16, zorder=10)
    artists.append(gs)
    ax.set_xlim(-grid.c1, grid.x_max)
    ax.set_ylim(grid.y_min, grid.c2)
    ax.set_aspect("equal")
    ax.set_xlabel("x0 (m)")
    ax.set_ylabel("y0 (m)")
    if obstacles and labels:
        avoid = [np.asarray(g[:2], float)]
        if len(result.points):
            avoid += list(result.points[:, :2])
        if robot is not None and len(result.joints):
            t = np.linspace(0.0, 1.0, 12)[:, None]
            for q in (result.joints[0], result.joints[-1]):          # the start and goal poses drawn
                for p0, p1, _ in robot.link_segments(*q).values():
                    avoid += list((np.asarray(p0) + t * (np.asarray(p1) - np.asarray(p0)))[:, :2])
        artists += label_boxes_top(ax, obstacles, avoid=np.array(avoid), heights=heights)
    if legend:
        h = _path_handles(pal, result)
        if show_cross:
            h.append(Line2D([], [], marker="o", ls="", ms=4, color=_PAL.CROSSOVER, label="crossover band"))
        artists.append(ax.legend(handles=h, loc="lower left", fontsize=8))
    return artists


# ---------------------------------------------------------------- joint trajectory
def draw_joint_trajectory(result, *, axes=None, step_time=1.0, palette="colorblind"):
    """θ1, θ2 (degrees) and d (metres) along the path (:func:`scara_lib.joint_trajectory`).

    Waypoints are coloured by arrival solution; every elbow change is a
    vertical dotted line on the three axes.  With the default ``step_time=1``
    the horizontal axis is the waypoint index (one unit per cell move or elbow
    change), not seconds: the waypoints carry no timing.

    Returns
    -------
    list of artists
    """
    if axes is None:
        _, axes = plt.subplots(3, 1, figsize=(7.5, 6.0), sharex=True)
    axes = list(np.ravel(axes))
    if len(axes) != 3:
        raise ValueError("draw_joint_trajectory needs three axes")
    pal = _palette(palette)
    t, q, sw = joint_trajectory(result.joints, result.elbows, step_time=step_time)
    T = result.elbows
    series = [(np.degrees(q[:, 0]) if len(q) else q, "θ1 (deg)"),
              (np.degrees(q[:, 1]) if len(q) else q, "θ2 (deg)"),
              (q[:, 2] if len(q) else q, "d (m)")]
    artists = []
    for ax, (y, lab) in zip(axes, series):
        if len(t):
            (ln,) = ax.plot(t, y, color="0.5", lw=1.0, zorder=1)
            artists.append(ln)
            for k in (1, 2):
                m = T == k
                if np.any(m):
                    artists.append(ax.scatter(t[m], y[m], s=12, color=pal[k][0],
                                              marker="o" if k == 1 else "^", zorder=3,
                                              label=f"solution {k}"))
        for i in sw:
            artists.append(ax.axvline(t[i], color="k", ls=":", lw=1.2))
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    if step_time == 1.0:
        axes[-1].set_xlabel("waypoint index (one unit per cell move or elbow change; not seconds)")
    else:
        axes[-1].set_xlabel(f"time (s) if every cell move took {step_time:g} s (a uniform placeholder, "
                            "not a timed trajectory)")
    if len(sw):
        axes[0].plot([], [], color="k", ls=":", label="elbow change")
    artists.append(axes[0].legend(loc="best", fontsize=8))
    return artists


# ---------------------------------------------------------------- animation
#: the size of an animation's frames: 840 × 400 pixels (inches × dots per inch), text of 9 points and more
ANIMATION_FIGSIZE, ANIMATION_DPI = (8.4, 4.0), 100
#: font sizes (points) of the animations: ticks and axis labels, the frame's title
_ANIM_FONT, _ANIM_TITLE_FONT = 9, 11


def animate_path(robot, scene, result, *, interval=150, max_frames=30, figsize=ANIMATION_FIGSIZE, dpi=ANIMATION_DPI,
                 palette="colorblind", heights=True):
    """The arm moving along a planned path, waypoint by waypoint: top view and 3-D side by side.

    At most ``max_frames`` waypoints are shown (evenly spaced, the start,
    the goal and every elbow change always included), each frame titled
    ``"waypoint i/n: elbow solution k, end effector at z = .. m"``.  The trail
    behind the arm is drawn segment by segment in the style of the elbow that
    segment used (solution 1 blue solid, solution 2 vermillion dashed, see
    ``palette``), the whole path ahead light grey; with ``heights`` each box's
    z range is written beside it in the top view.  One legend, under both
    panels.  The frames are ``figsize × dpi`` pixels (default 840 × 400).  The
    figure is closed before returning, so only the animation is displayed.

    Returns
    -------
    PathAnimation
        A ``FuncAnimation`` (its ``to_jshtml`` stores compact palette PNG frames).
    """
    if not result.reached or len(result.joints) == 0:
        raise ValueError("animate_path needs a plan that reached its goal")
    n = len(result.joints)
    keep = set(np.linspace(0, n - 1, min(n, max_frames)).round().astype(int).tolist())
    sw = np.flatnonzero(np.diff(result.elbows) != 0) + 1
    for i in sw:
        keep |= {int(i - 1), int(i)}
    frames = sorted(keep)
    while len(frames) > max_frames:             # drop evenly spaced frames that are not switches
        must = {0, n - 1} | {int(i) for i in sw} | {int(i - 1) for i in sw}
        drop = [f for f in frames if f not in must]
        if not drop:
            break
        frames.remove(drop[len(drop) // 2])
    joints = np.asarray(result.joints, float)
    elbows = np.asarray(result.elbows).astype(np.int64)
    titles = [f"waypoint {i}/{n - 1}" for i in frames]
    return _animate(robot, scene, joints[frames], elbows[frames], titles, joints, elbows,
                    [i + 1 for i in frames], interval=interval, figsize=figsize, dpi=dpi, palette=palette,
                    heights=heights)


def animate_motion(robot, scene, timed, *, frames=30, interval=150, figsize=ANIMATION_FIGSIZE, dpi=ANIMATION_DPI,
                   palette="colorblind", heights=True, trail_samples=400):
    """The arm moving along a timed path (:func:`scara_lib.time_parameterize`), at ``frames`` evenly
    spaced instants, each frame titled by its time (``"t = 1.25 s of 3.40 s: ..."``).

    The trail is the executed motion itself (``trail_samples`` instants over the
    cycle, plus the frames' own), each piece in the style of the elbow it is in
    (:func:`scara_lib.solution_of` of its θ2): blue solid for solution 1,
    vermillion dashed for solution 2.  Otherwise like :func:`animate_path`.

    Returns
    -------
    PathAnimation
        A ``FuncAnimation`` (its ``to_jshtml`` stores compact palette PNG frames).
    """
    t = np.linspace(0.0, timed.cycle_time, int(frames))
    q = timed.sample(t)[0]
    elbows = solution_of(q[:, 1]).astype(np.int64)
    titles = [f"t = {v:.2f} s of {timed.cycle_time:.2f} s" for v in t]
    tt = np.union1d(np.linspace(0.0, timed.cycle_time, max(int(trail_samples), 2)), t)
    trail = timed.sample(tt)[0]
    upto = np.searchsorted(tt, t) + 1
    return _animate(robot, scene, q, elbows, titles, trail, solution_of(trail[:, 1]).astype(np.int64), upto,
                    interval=interval, figsize=figsize, dpi=dpi, palette=palette, heights=heights)


class _PalettePNGWriter(HTMLWriter):
    """The ``to_jshtml`` writer, with each PNG frame stored as a palette image of at most
    ``colours`` colours (lossless enough for line drawings, about a quarter of the bytes)."""

    colours = 128

    def grab_frame(self, **savefig_kwargs):
        if not self.embed_frames or self.frame_format != "png":
            return super().grab_frame(**savefig_kwargs)
        if self._hit_limit:
            return
        buf = BytesIO()
        self.fig.savefig(buf, format="png", dpi=self.dpi, **savefig_kwargs)
        img = Image.open(BytesIO(buf.getvalue())).convert("RGB")
        out = BytesIO()
        img.quantize(self.colours, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE).save(
            out, format="png", optimize=True)
        data = base64.encodebytes(out.getvalue()).decode("ascii")
        self._total_bytes += len(data)
        if self._total_bytes >= self._bytes_limit:
            self._hit_limit = True          # like HTMLWriter: this and later frames are dropped
            warnings.warn(f"the animation reached {self._total_bytes} bytes, over animation.embed_limit: "
                          "this and further frames are dropped", stacklevel=2)
        else:
            self._saved_frames.append(data)


class PathAnimation(FuncAnimation):
    """A :class:`~matplotlib.animation.FuncAnimation` whose :meth:`to_jshtml` stores its PNG frames
    as palette images (at most 128 colours, no dithering): a quarter of the bytes in a notebook.

    ``figure`` is the figure the frames are drawn on; ``show_frame(k)`` draws frame ``k`` on it
    (e.g. for a still, ``anim.show_frame(0).savefig(...)``) and returns it.
    """

    @property
    def figure(self):
        """The figure the frames are drawn on."""
        return self._fig

    def show_frame(self, k):
        """Draw frame ``k`` (0 to the number of frames - 1) on :attr:`figure`; return the figure."""
        n = len(self._frame_list)
        k = int(k)
        if not 0 <= k < n:
            raise ValueError(f"frame must be in [0, {n - 1}], got {k}")
        self._func(self._frame_list[k])
        self._draw_was_started = True           # a frame was drawn: no "deleted without rendering" warning
        return self._fig

    def to_jshtml(self, fps=None, embed_frames=True, default_mode=None):
        """The animation as an HTML player with its frames embedded (like ``FuncAnimation.to_jshtml``)."""
        if fps is None and hasattr(self, "_interval"):
            fps = 1000 / self._interval
        if default_mode is None:
            default_mode = "loop" if getattr(self, "_repeat", False) else "once"
        if not hasattr(self, "_html_representation"):
            with TemporaryDirectory() as tmp:
                path = Path(tmp, "animation.html")
                writer = _PalettePNGWriter(fps=fps, embed_frames=embed_frames, default_mode=default_mode)
                self.save(str(path), writer=writer)
                self._html_representation = path.read_text()
        return self._html_representation


def _trail_runs(elbows, upto):
    """Runs of the first ``upto`` trail points with one elbow: ``[(T, a, b)]``, points ``a..b`` inclusive.

    The segment from point j to j + 1 belongs to point j's elbow, so each run
    reaches on to the first point of the next run (like :func:`_segments`).

    >>> _trail_runs([1, 1, 2, 2, 1], 5)
    [(1, 0, 2), (2, 2, 4)]
    >>> _trail_runs([1, 1, 2], 2), _trail_runs([1, 2], 1)
    ([(1, 0, 1)], [])
    """
    T = np.asarray(elbows)[:upto]
    cuts = np.flatnonzero(np.diff(T) != 0) + 1
    starts, ends = np.r_[0, cuts], np.r_[cuts, len(T) - 1]
    return [(int(T[a]), int(a), int(b)) for a, b in zip(starts, ends) if b > a]


def _animate(robot, scene, poses, pose_elbows, titles, trail_q, trail_elbows, upto, *, interval, figsize, dpi,
             palette, heights):
    """Frame k: the arm at ``poses[k]`` (elbow ``pose_elbows[k]``, title ``titles[k]``), the trail
    ``trail_q[:upto[k]]`` drawn run by run in the style of each run's elbow (``trail_elbows``)."""
    pal = _palette(palette)
    poses = np.asarray(poses, float)
    trail_elbows = np.asarray(trail_elbows)
    P = robot.fk(*np.asarray(trail_q, float).T)                 # the trail's end-effector points
    boxes = list(scene.obstacles)
    goal = np.asarray(scene.goal, float)
    fig = plt.figure(figsize=figsize, dpi=dpi)
    ax2 = fig.add_subplot(1, 2, 1)
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    fig.subplots_adjust(left=0.07, right=0.97, bottom=0.24, top=0.9, wspace=0.05)
    R = robot.reach()[1] + max(c.radius for c in robot.links.values())
    z_top = robot.b + 0.1
    # the top view: square, around everything it shows (the trail, every pose's links, the boxes, the goal)
    pts = [P[:, :2], goal[None, :2], np.zeros((1, 2))]
    for q in poses:
        for p0, p1, r in robot.link_segments(*q).values():
            pts.append(np.array([p0[:2], p1[:2]]) + np.array([[-r], [r]]))
            pts.append(np.array([p0[:2], p1[:2]]) - np.array([[-r], [r]]))
    for b in boxes:
        pts.append(np.array([b.lo[:2], b.hi[:2]], float))
    pts = np.vstack(pts)
    mid, half = (pts.min(axis=0) + pts.max(axis=0)) / 2, (pts.max(axis=0) - pts.min(axis=0)).max() / 2 + 0.06
    used = sorted({int(k) for k in trail_elbows} | {int(k) for k in pose_elbows})
    handles = [Line2D([], [], color=pal[k][0], ls=pal[k][1], lw=2.2, label=f"solution {k}") for k in used]
    handles += [Line2D([], [], color=_PAL.GHOST, lw=1.5, label="whole path"),
                Line2D([], [], marker="o", ls="", color=START_COLOR, label="start"),
                Line2D([], [], marker="*", ls="", ms=12, color=GOAL_COLOR, mec="k", label="goal"),
                Patch(facecolor=to_rgba(OBSTACLE_COLOR, 0.6), edgecolor="k", hatch="//", label="box")]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=_ANIM_FONT, frameon=False,
               handlelength=2.4, columnspacing=1.4, title="arm and trail in the colour of their elbow",
               title_fontsize=_ANIM_FONT)
    title = fig.suptitle("", fontsize=_ANIM_TITLE_FONT)

    def draw(k):
        ax2.cla()
        ax3.cla()
        T = int(pose_elbows[k])
        col, ls = pal[T]
        q = poses[k]
        draw_boxes_top(boxes, ax=ax2, color=OBSTACLE_COLOR, alpha=0.6, labels=False)
        ax2.plot(P[:, 0], P[:, 1], color=_PAL.GHOST, lw=1.5, zorder=3)
        for Tr, a, b in _trail_runs(trail_elbows, upto[k]):
            ax2.plot(P[a:b + 1, 0], P[a:b + 1, 1], color=pal[Tr][0], ls=pal[Tr][1], lw=2.2, zorder=7,
                     gid=f"trail {Tr}")
        arm = draw_robot_top(robot, *q, ax=ax2, color=col, alpha=0.5)
        for a_ in arm:
            if isinstance(a_, Polygon):
                a_.set_linestyle(ls)
        ax2.plot(*P[0, :2], "o", color=START_COLOR, ms=7, zorder=10)
        ax2.plot(*goal[:2], "*", color=GOAL_COLOR, mec="k", ms=14, zorder=10)
        ax2.set_xlim(mid[0] - half, mid[0] + half)
        ax2.set_ylim(mid[1] - half, mid[1] + half)
        ax2.set_aspect("equal")
        ax2.xaxis.set_major_locator(MaxNLocator(5))
        ax2.yaxis.set_major_locator(MaxNLocator(5))
        ax2.set_xlabel("x0 (m)", fontsize=_ANIM_FONT, labelpad=1)
        ax2.set_ylabel("y0 (m)", fontsize=_ANIM_FONT, labelpad=1)
        ax2.tick_params(labelsize=_ANIM_FONT)
        if boxes:
            label_boxes_top(ax2, boxes, avoid=np.vstack([goal[:2], P[:, :2]]), heights=heights,
                            fontsize=_ANIM_FONT, sep="\n")
        draw_boxes_3d(boxes, ax=ax3, color=OBSTACLE_COLOR)
        draw_robot(robot, *q, ax=ax3, color=col, lw_per_metre=60)
        ax3.plot(*P.T, color=_PAL.GHOST, lw=1.2)
        for Tr, a, b in _trail_runs(trail_elbows, upto[k]):
            ax3.plot(*P[a:b + 1].T, color=pal[Tr][0], ls=pal[Tr][1], lw=1.8, gid=f"trail {Tr}")
        ax3.scatter(*P[0], s=40, marker="o", c=START_COLOR, depthshade=False)
        ax3.scatter(*goal, s=130, marker="*", c=GOAL_COLOR, edgecolors="k", depthshade=False)
        set_equal_3d(ax3, (-R, -R, 0.0), (R, R, z_top))
        ax3.set_box_aspect((2 * R, 2 * R, z_top), zoom=1.05)
        ax3.set_proj_type("ortho")
        ax3.view_init(elev=25, azim=-55)
        ax3.tick_params(labelsize=_ANIM_FONT, pad=0)
        for axis in (ax3.xaxis, ax3.yaxis, ax3.zaxis):
            axis.set_major_locator(MaxNLocator(3))
        for name in ("x", "y", "z"):
            getattr(ax3, f"set_{name}label")(f"{name}0 (m)", fontsize=_ANIM_FONT, labelpad=2)
        z = robot.fk(*q)[2]
        title.set_text(f"{titles[k]}: elbow solution {T}, end effector at z = {z:.2f} m")
        return []

    anim = PathAnimation(fig, draw, frames=len(poses), interval=interval, blit=False, repeat=True)
    anim._frame_list = list(range(len(poses)))
    plt.close(fig)
    return anim
