"""Drawings of the real arm against the real boxes (notebook 06).

Every function takes ``ax=None`` (a new figure and axes are made when it is
omitted), only *draws* what :func:`scara_lib.plan`,
:func:`scara_lib.collision.verify_motion` and the robot model computed, never
plans, and returns the list of artists it added.  Angles are radians in every
argument, degrees only on screen; clearances are drawn in millimetres.

Functions
---------
draw_link_in_box_top    zoomed top view: the arm at one configuration, the boxes, the
                        grid's obstacle cells and the cells the link occupies
draw_link_in_box_side   the vertical cut through the link's deepest point, across the link
draw_elbow_swing        frames of one linearly interpolated move (the elbow change
                        through θ2 = 0) and the end effector's trace
draw_segment_clearance  certified clearance per path segment, several plans, zero and margin lines
draw_joint_steps        max |Δθ1|, |Δθ2| of every path segment as bars (degrees)
draw_worst_top          a plan from above with the arm drawn at its worst configuration
"""
from __future__ import annotations

import math

import numpy as np
from matplotlib.patches import Circle, Rectangle

from ..collision.cells import capsule_cells
from .planner import PALETTES, draw_path_top
from .robot import _axes2d, draw_boxes_top, draw_robot_top

__all__ = ["draw_link_in_box_top", "draw_link_in_box_side", "draw_elbow_swing", "draw_segment_clearance",
           "draw_joint_steps", "draw_worst_top"]

#: colours: the grid's obstacle cells, the link's occupied cells, the worst link
OBSTACLE_CELL_COLOR, LINK_CELL_COLOR, WORST_COLOR = "0.15", "#009E73", "#D55E00"


def _signed_point_box(p, lo, hi):
    """Signed distance of points (..., 3) to a box: negative inside (depth to the nearest face)."""
    p = np.asarray(p, float)
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    e = p - np.clip(p, lo, hi)
    out = np.sqrt(np.sum(e * e, axis=-1))
    depth = np.min(np.minimum(p - lo, hi - p), axis=-1)
    return np.where(out > 0, out, -depth)


def _deepest_axis_point(p0, p1, box, n=401):
    """The point of the segment p0-p1 with the smallest signed distance to ``box``."""
    t = np.linspace(0.0, 1.0, n)[:, None]
    pts = np.asarray(p0, float) + t * (np.asarray(p1, float) - np.asarray(p0, float))
    s = _signed_point_box(pts, box.lo, box.hi)
    k = int(np.argmin(s))
    return pts[k], float(s[k])


def _layer_of(grid, z):
    """The layer h whose centre is nearest to height z (clipped to the grid)."""
    _, _, z_h = grid.axes_0()
    return int(np.argmin(np.abs(z_h - z)))


def draw_link_in_box_top(robot, q, boxes, *, ax=None, link="link2", box=None, grid=None,
                         obstacle_cells=None, half_width=0.12, color="#0072B2"):
    """Zoomed top view of the arm at ``q`` = (θ1, θ2, d) next to (or in) a box.

    Parameters
    ----------
    robot : Scara
    q : (3,) the configuration, e.g. ``result.motion.worst.configuration``
    boxes : sequence of Box (all are drawn)
    link : str
        The link of interest: its axis is drawn, and with ``grid`` its cells.
    box : Box, optional
        The box to centre the zoom on (default: the first box).
    grid : WorkspaceGrid, optional
        With ``obstacle_cells`` (F, C, H) bool (e.g. ``result.workspace.obstacles``):
        the obstacle cells of the layer at the link's height are drawn as dark
        squares, and the centres of the cells the link occupies (the paper's
        cell-centre rule, :func:`scara_lib.collision.capsule_cells`) as dots.
    half_width : float
        Half the side of the zoomed window, metres.

    Returns
    -------
    list of artists
    """
    ax = _axes2d(ax)
    artists = list(draw_boxes_top(boxes, ax=ax))
    segs = robot.link_segments(*q)
    p0, p1, r = segs[link]
    if grid is not None and obstacle_cells is not None:
        h = _layer_of(grid, 0.5 * (p0[2] + p1[2]))
        y_f, x_c, _ = grid.axes_0()
        s = grid.relation
        for f, c in np.argwhere(obstacle_cells[:, :, h]):
            rect = Rectangle((x_c[c] - s / 2, y_f[f] - s / 2), s, s, facecolor=OBSTACLE_CELL_COLOR, alpha=0.25,
                             edgecolor=OBSTACLE_CELL_COLOR, lw=0.5, zorder=1)
            ax.add_patch(rect)
            artists.append(rect)
        cells = capsule_cells(grid, p0, p1, r)
        cells = cells[cells[:, 2] == h]
        inside = grid.contains_index(cells[:, 0], cells[:, 1], cells[:, 2])
        cells = cells[inside]
        pts = grid.to_point(cells[:, 0], cells[:, 1], cells[:, 2]) if len(cells) else np.zeros((0, 3))
        hit = obstacle_cells[cells[:, 0], cells[:, 1], cells[:, 2]] if len(cells) else np.zeros(0, bool)
        artists.append(ax.scatter(pts[~hit, 0], pts[~hit, 1], s=14, c=LINK_CELL_COLOR, edgecolors="k",
                                  linewidths=0.4, zorder=11, label=f"cells {link} occupies (layer h = {h})"))
        if hit.any():
            artists.append(ax.scatter(pts[hit, 0], pts[hit, 1], s=30, c="r", marker="s", zorder=12,
                                      label="occupied obstacle cell"))
    artists += draw_robot_top(robot, *q, ax=ax, color=color, alpha=0.45)
    (ax_ln,) = ax.plot([p0[0], p1[0]], [p0[1], p1[1]], "-", color=WORST_COLOR, lw=1.5, zorder=10,
                       label=f"{link} axis")
    artists.append(ax_ln)
    b = box if box is not None else boxes[0]
    cx, cy = (b.lo[0] + b.hi[0]) / 2, (b.lo[1] + b.hi[1]) / 2
    ax.set_xlim(cx - half_width, cx + half_width)
    ax.set_ylim(cy - half_width, cy + half_width)
    ax.set_aspect("equal")
    ax.set_xlabel("x0 (m)")
    ax.set_ylabel("y0 (m)")
    artists.append(ax.legend(loc="lower left", fontsize=7))
    return artists


def draw_link_in_box_side(robot, q, box, *, ax=None, link="link2", grid=None, obstacle_cells=None,
                          half_width=0.1):
    """The vertical plane through the link's deepest point in ``box``, across the link.

    The plane contains z0 and is perpendicular to the (horizontal) link's axis,
    so the link's capsule is cut in a disc of its radius and the box in a
    rectangle; the horizontal coordinate ``s`` is measured along the plane from
    the deepest axis point.  With ``grid`` and ``obstacle_cells`` the centres of
    the grid's obstacle cells lying within half a cell of the plane are drawn
    as dark dots: the paper's rule calls the link in collision only if one of
    them falls inside the disc.

    Returns
    -------
    list of artists
    """
    ax = _axes2d(ax, figsize=(5.0, 5.0))
    p0, p1, r = robot.link_segments(*q)[link]
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    u = p1 - p0
    u[2] = 0.0
    u /= np.linalg.norm(u)
    n = np.array([-u[1], u[0], 0.0])
    pc, sd = _deepest_axis_point(p0, p1, box)
    artists = []
    # the box cut by the vertical line pc + s n: an interval of s (the footprint is a rectangle)
    lo_s, hi_s = -np.inf, np.inf
    for i in (0, 1):
        if abs(n[i]) < 1e-12:
            if not (box.lo[i] <= pc[i] <= box.hi[i]):
                lo_s, hi_s = 1.0, 0.0
            continue
        a, b = (box.lo[i] - pc[i]) / n[i], (box.hi[i] - pc[i]) / n[i]
        lo_s, hi_s = max(lo_s, min(a, b)), min(hi_s, max(a, b))
    if lo_s < hi_s:
        rect = Rectangle((lo_s, box.lo[2]), hi_s - lo_s, box.hi[2] - box.lo[2], facecolor="0.35", alpha=0.45,
                         edgecolor="k", hatch="//", lw=0.8, zorder=2, label=f"{box.name or 'box'} (cut)")
        ax.add_patch(rect)
        artists.append(rect)
    disc = Circle((0.0, pc[2]), r, facecolor="#0072B2", alpha=0.45, edgecolor="k", lw=0.8, zorder=4,
                  label=f"{link} (cut), radius {1000 * r:.0f} mm")
    ax.add_patch(disc)
    artists.append(disc)
    (c,) = ax.plot([0.0], [pc[2]], "+", color="k", ms=8, zorder=5)
    artists.append(c)
    if grid is not None and obstacle_cells is not None:
        idx = np.argwhere(obstacle_cells)
        pts = grid.to_point(idx[:, 0], idx[:, 1], idx[:, 2])
        along = (pts - pc) @ u
        s = (pts - pc) @ n
        near = (np.abs(along) <= grid.relation / 2) & (np.abs(s) <= half_width) & \
               (np.abs(pts[:, 2] - pc[2]) <= half_width)
        artists.append(ax.scatter(s[near], pts[near, 2], s=12, c=OBSTACLE_CELL_COLOR, zorder=6,
                                  label="obstacle-cell centres near the cut"))
    ax.set_xlim(-half_width, half_width)
    ax.set_ylim(pc[2] - half_width, pc[2] + half_width)
    ax.set_aspect("equal")
    ax.set_xlabel("s across the link (m)")
    ax.set_ylabel("z0 (m)")
    artists.append(ax.legend(loc="lower left", fontsize=7))
    return artists


def draw_elbow_swing(robot, q_a, q_b, *, ax=None, frames=8, grid=None, cell=None, center=None,
                     half_width=None, n_trace=401):
    """One move executed by linear interpolation in joint space, from above.

    ``frames`` arms (light to dark) at ``s = 0, 1/(frames - 1), ..., 1``, the
    end effector's trace (``n_trace`` samples), the full-reach circle
    ``r = a + c`` and, with ``grid`` and ``cell`` = (f, c, h), the end
    effector's cell (a square).  With ``center`` (x, y) and ``half_width`` the
    view is zoomed there.

    Returns
    -------
    list of artists
    """
    ax = _axes2d(ax)
    q_a, q_b = np.asarray(q_a, float), np.asarray(q_b, float)
    artists = []
    for k, s in enumerate(np.linspace(0.0, 1.0, frames)):
        q = q_a + s * (q_b - q_a)
        alpha = 0.1 + 0.35 * k / max(frames - 1, 1)
        artists += draw_robot_top(robot, *q, ax=ax, color="#0072B2", alpha=alpha, ee_color="tab:red")
    s = np.linspace(0.0, 1.0, n_trace)[:, None]
    qs = q_a + s * (q_b - q_a)
    ee = robot.fk(qs[:, 0], qs[:, 1], qs[:, 2])
    (tr,) = ax.plot(ee[:, 0], ee[:, 1], "-", color=WORST_COLOR, lw=2.0, zorder=12, label="end-effector trace")
    artists.append(tr)
    R = robot.a + robot.c
    t = np.linspace(0, 2 * np.pi, 3601)
    (circ,) = ax.plot(R * np.cos(t), R * np.sin(t), ":", color="k", lw=1.0, label="full reach a + c")
    artists.append(circ)
    if grid is not None and cell is not None:
        p = grid.to_point(*cell)
        w = grid.relation
        sq = Rectangle((p[0] - w / 2, p[1] - w / 2), w, w, fill=False, edgecolor="k", lw=1.5, ls="--",
                       zorder=11, label="the end effector's cell")
        ax.add_patch(sq)
        artists.append(sq)
    ax.set_aspect("equal")
    if center is not None and half_width is not None:
        ax.set_xlim(center[0] - half_width, center[0] + half_width)
        ax.set_ylim(center[1] - half_width, center[1] + half_width)
    else:
        ax.set_xlim(-R - 0.05, R + 0.05)
        ax.set_ylim(-R - 0.05, R + 0.05)
    ax.set_xlabel("x0 (m)")
    ax.set_ylabel("y0 (m)")
    artists.append(ax.legend(loc="lower left", fontsize=7))
    return artists


def draw_segment_clearance(results, *, ax=None, margin=None, styles=None):
    """Certified clearance (mm) of every path segment of each plan.

    Parameters
    ----------
    results : dict label -> PlanResult
        Reached plans (``result.motion.segment_clearance``).
    margin : float, optional
        Metres; drawn as a dashed horizontal line.
    styles : dict label -> (colour, linestyle), optional

    Returns
    -------
    list of artists
    """
    ax = _axes2d(ax, figsize=(8.0, 3.5))
    default = [PALETTES["colorblind"][1], PALETTES["colorblind"][2], ("0.3", ":")]
    artists = [ax.axhline(0.0, color="k", lw=1.0, label="0 (touching)")]
    if margin is not None:
        artists.append(ax.axhline(1000 * margin, color="#CC79A7", lw=1.2, ls="--",
                                  label=f"margin {1000 * margin:.1f} mm"))
    for i, (label, res) in enumerate(results.items()):
        if res.motion is None:
            continue
        col, ls = (styles or {}).get(label, default[i % len(default)])
        y = 1000 * np.asarray(res.motion.segment_clearance)
        (ln,) = ax.step(np.arange(len(y)), y, where="post", color=col, ls=ls, lw=1.6,
                        label=f"{label}: min {1000 * res.clearance:+.1f} mm")
        artists.append(ln)
        k = int(np.argmin(y))
        (m,) = ax.plot([k + 0.5], [y[k]], "v", color=col, mec="k", ms=8, zorder=5)
        artists.append(m)
    ax.set_xlabel("segment i (waypoint i to i + 1)")
    ax.set_ylabel("certified clearance (mm)")
    ax.grid(alpha=0.3)
    artists.append(ax.legend(loc="upper right", fontsize=8))
    return artists


def draw_joint_steps(result, *, ax=None):
    """Bars of |Δθ1| and |Δθ2| (degrees) of every segment of ``result``'s path;
    the elbow changes (T changes) are marked with a grey band.

    Returns
    -------
    list of artists
    """
    ax = _axes2d(ax, figsize=(8.0, 3.0))
    dq = np.degrees(np.abs(np.diff(np.asarray(result.joints)[:, :2], axis=0)))
    i = np.arange(len(dq))
    artists = []
    for k in np.flatnonzero(np.diff(result.cells[:, 3]) != 0):
        artists.append(ax.axvspan(k - 0.5, k + 0.5, color="0.85", zorder=0))
    artists.append(ax.bar(i - 0.2, dq[:, 0], width=0.4, color="#0072B2", label="|Δθ1|"))
    artists.append(ax.bar(i + 0.2, dq[:, 1], width=0.4, color="#E69F00", label="|Δθ2|"))
    ax.set_xlabel("segment i (waypoint i to i + 1); grey: elbow change")
    ax.set_ylabel("joint step (deg)")
    ax.grid(alpha=0.3, axis="y")
    artists.append(ax.legend(loc="upper left", fontsize=8))
    return artists


def draw_worst_top(result, *, robot, obstacles, ax=None, title=None):
    """The plan from above (:func:`draw_path_top`) and the arm at its worst
    configuration (``result.motion.worst``), the worst link's axis highlighted.

    Returns
    -------
    list of artists
    """
    ax = _axes2d(ax)
    artists = []
    if not result.reached:
        artists += draw_boxes_top(obstacles, ax=ax)
        R = robot.reach()[1]
        ax.set_xlim(-R, R)
        ax.set_ylim(-R, R)
        ax.set_aspect("equal")
        if title:
            ax.set_title(title, fontsize=9)
        return artists
    artists += draw_path_top(result, ax=ax, obstacles=obstacles, robot=robot, show_cross=False, lw=2.0)
    w = result.motion.worst if result.motion is not None else None
    if w is not None:
        col = WORST_COLOR if w.clearance < 0 else "#009E73"
        artists += draw_robot_top(robot, *w.configuration, ax=ax, color=col, alpha=0.6)
        p0, p1, _ = robot.link_segments(*w.configuration)[w.link]
        (ln,) = ax.plot([p0[0], p1[0]], [p0[1], p1[1]], "-", color="k", lw=2.5, zorder=11)
        artists.append(ln)
    if title:
        ax.set_title(title, fontsize=9)
    return artists
