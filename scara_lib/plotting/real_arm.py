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
draw_swing_excursion    along that move: the end effector's distance from its cell centre
                        and from the full-reach circle
draw_segment_clearance  certified clearance per path segment, several plans, zero and margin lines
draw_joint_steps        max |Δθ1|, |Δθ2| of every path segment as bars (degrees)
draw_worst_top          a plan from above with the arm drawn at its worst configuration
draw_cspace             the (θ1, θ2) plane at one stroke d: C-obstacles, both elbow halves, the
                        crossover band, the singular line θ2 = 0, and paths drawn in it
draw_cspace_slices      several such planes side by side, at the strokes d where they change
                        (``cspace_slice_ds``: one per kind, the start's and goal's d)

Colours are the course palette (:mod:`scara_lib.plotting.palette`): the arm blue
(solution 1) or vermillion (solution 2), boxes a light tint of the obstacle grey
with the grid's obstacle cells dark grey on them, the cells a link occupies white
dots, the worst link's axis and a collision orange, the end-effector trace
reddish purple, the margin a dashed purple line.
"""
from __future__ import annotations


import numpy as np
from matplotlib.patches import Polygon, Rectangle

from ..collision.cells import link_cells
from ..collision.clearance import cspace_slice, quill_span
from . import palette as _PAL
from .planner import draw_path_top
from .axes import axes_2d
from .robot import draw_boxes_top, draw_robot_top

__all__ = ["draw_link_in_box_top", "draw_link_in_box_side", "draw_elbow_swing", "draw_swing_excursion",
           "draw_segment_clearance",
           "draw_joint_steps", "draw_worst_top", "draw_cspace", "draw_cspace_slices", "cspace_slice_ds",
           "cspace_critical_d"]

#: colours: the grid's obstacle cells, the link's occupied cells, the worst link / a collision
OBSTACLE_CELL_COLOR, LINK_CELL_COLOR, WORST_COLOR = _PAL.OBSTACLE, _PAL.FREE, _PAL.WARN
#: the boxes are light tints of the obstacle grey, so the cells and the arm drawn on them stay visible
BOX_TINT = _PAL.region_colour(_PAL.OBSTACLE, 0.35)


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
                         obstacle_cells=None, half_width=0.12, color=_PAL.ELBOW1):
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
        With ``obstacle_cells`` (F, C, H) bool (e.g. ``result.workspace.obstacle_cells``):
        the obstacle cells of the layer at the link's height are drawn as dark
        squares, and the cells the link overlaps (the paper's rule,
        :func:`scara_lib.collision.link_cells`) as white dots at their centres.
    half_width : float
        Half the side of the zoomed window, metres.

    Returns
    -------
    list of artists
    """
    ax = axes_2d(ax)
    artists = list(draw_boxes_top(boxes, ax=ax, color=BOX_TINT, alpha=1.0, labels=False))
    segs = robot.link_segments(*q)
    p0, p1, r = segs[link]
    if grid is not None and obstacle_cells is not None:
        h = _layer_of(grid, 0.5 * (p0[2] + p1[2]))
        y_f, x_c, _ = grid.axes_0()
        ff, cc = np.nonzero(obstacle_cells[:, :, h])
        artists.append(ax.scatter(x_c[cc], y_f[ff], s=16, c=OBSTACLE_CELL_COLOR, marker="s", zorder=11,
                                  label="obstacle-cell centres (same layer)"))
        cells = link_cells(grid, p0, p1, r)
        cells = cells[cells[:, 2] == h]
        inside = grid.contains_index(cells[:, 0], cells[:, 1], cells[:, 2])
        cells = cells[inside]
        pts = grid.to_point(cells[:, 0], cells[:, 1], cells[:, 2]) if len(cells) else np.zeros((0, 3))
        hit = obstacle_cells[cells[:, 0], cells[:, 1], cells[:, 2]] if len(cells) else np.zeros(0, bool)
        artists.append(ax.scatter(pts[~hit, 0], pts[~hit, 1], s=14, c=LINK_CELL_COLOR, edgecolors="k",
                                  linewidths=0.4, zorder=11, label=f"cells {link} overlaps (layer h = {h})"))
        if hit.any():
            artists.append(ax.scatter(pts[hit, 0], pts[hit, 1], s=30, c=WORST_COLOR, marker="s", zorder=12,
                                      label="obstacle cell it overlaps"))
    artists += draw_robot_top(robot, *q, ax=ax, color=color, alpha=0.45)
    (ax_ln,) = ax.plot([p0[0], p1[0]], [p0[1], p1[1]], "-", color=WORST_COLOR, lw=1.5, zorder=10,
                       label=f"{link} axis")
    artists.append(ax_ln)
    b = box if box is not None else boxes[0]
    pc, _ = _deepest_axis_point(p0, p1, b)
    near = np.clip(pc, b.lo, b.hi)
    cx, cy = (pc[0] + near[0]) / 2, (pc[1] + near[1]) / 2
    if b.name:
        artists.append(ax.text((b.lo[0] + b.hi[0]) / 2, b.hi[1] + 0.005, b.name, fontsize=8, ha="center",
                               va="bottom", zorder=13, clip_on=True))
    ax.set_xlim(cx - half_width, cx + half_width)
    ax.set_ylim(cy - half_width, cy + half_width)
    ax.set_aspect("equal")
    ax.set_xlabel("x0 (m)")
    ax.set_ylabel("y0 (m)")
    artists.append(ax.legend(loc="upper left", fontsize=7))
    return artists


def draw_link_in_box_side(robot, q, box, *, ax=None, link="link2", grid=None, obstacle_cells=None,
                          half_width=0.1):
    """Side view of the link and ``box``, looking horizontally across the penetration.

    The horizontal axis ``s`` runs along the horizontal direction from the
    link axis's deepest point (nearest to ``box``) to the box's nearest point;
    everything is projected on the vertical plane through that point along that
    direction: the link as its capsule's outline, the box as a rectangle.  With
    ``grid`` and ``obstacle_cells`` the centres of the grid's obstacle cells
    lying within half a cell of that plane are dark squares and the centres of
    the cells the link overlaps (same slab) white dots: the paper's rule calls
    the link in collision when a white dot sits on a dark square.

    Returns
    -------
    list of artists
    """
    ax = axes_2d(ax, figsize=(5.0, 5.0))
    p0, p1, r = robot.link_segments(*q)[link]
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    pc, sd = _deepest_axis_point(p0, p1, box)
    d = np.clip(pc, box.lo, box.hi) - pc
    d[2] = 0.0
    if np.linalg.norm(d) < 1e-9:                     # axis inside the footprint: look across the link
        u = p1 - p0
        d = np.array([-u[1], u[0], 0.0])
    d /= np.linalg.norm(d)
    n = np.array([-d[1], d[0], 0.0])                 # the viewing direction (horizontal)
    proj = lambda P: ((np.asarray(P, float) - pc) @ d, np.asarray(P, float)[..., 2])
    artists = []
    corners = np.array([[x, y, 0.0] for x in (box.lo[0], box.hi[0]) for y in (box.lo[1], box.hi[1])])
    cs = (corners - pc) @ d
    rect = Rectangle((cs.min(), box.lo[2]), cs.max() - cs.min(), box.hi[2] - box.lo[2], facecolor=BOX_TINT,
                     edgecolor="k", hatch="//", lw=0.8, zorder=2, label=box.name or "box")
    ax.add_patch(rect)
    artists.append(rect)
    (s0, z0), (s1, z1) = proj(p0), proj(p1)
    ang = np.linspace(0, 2 * np.pi, 181)
    L = np.hypot(s1 - s0, z1 - z0)
    if L > 1e-12:
        e = np.array([s1 - s0, z1 - z0]) / L
        nrm = np.array([-e[1], e[0]])
        half = np.linspace(-np.pi / 2, np.pi / 2, 61)
        cap1 = np.array([s1, z1]) + r * (np.cos(half)[:, None] * e + np.sin(half)[:, None] * nrm)
        cap0 = np.array([s0, z0]) - r * (np.cos(half)[:, None] * e + np.sin(half)[:, None] * nrm)
        outline = np.vstack([cap1, cap0])
    else:
        outline = np.stack([s0 + r * np.cos(ang), z0 + r * np.sin(ang)], axis=-1)

    poly = Polygon(outline, closed=True, facecolor=_PAL.ELBOW1, alpha=0.45, edgecolor="k", lw=0.8, zorder=4,
                   label=f"{link}, radius {1000 * r:.0f} mm")
    ax.add_patch(poly)
    artists.append(poly)
    (axl,) = ax.plot([s0, s1], [z0, z1], "-", color=WORST_COLOR, lw=1.5, zorder=5, label=f"{link} axis")
    artists.append(axl)
    if grid is not None and obstacle_cells is not None:
        slab = grid.relation / 2
        idx = np.argwhere(obstacle_cells)
        pts = grid.to_point(idx[:, 0], idx[:, 1], idx[:, 2])
        near = (np.abs((pts - pc) @ n) <= slab) & (np.abs((pts - pc) @ d) <= half_width) & \
               (np.abs(pts[:, 2] - pc[2]) <= half_width)
        artists.append(ax.scatter(((pts - pc) @ d)[near], pts[near, 2], s=16, c=OBSTACLE_CELL_COLOR, marker="s",
                                  zorder=6, label="obstacle-cell centres"))
        cells = link_cells(grid, p0, p1, r)
        cells = cells[grid.contains_index(cells[:, 0], cells[:, 1], cells[:, 2])]
        if len(cells):
            cp = grid.to_point(cells[:, 0], cells[:, 1], cells[:, 2])
            keep = np.abs((cp - pc) @ n) <= slab
            artists.append(ax.scatter(((cp - pc) @ d)[keep], cp[keep, 2], s=14, c=LINK_CELL_COLOR,
                                      edgecolors="k", linewidths=0.4, zorder=7, label=f"cells {link} overlaps"))
    ax.set_xlim(-half_width, half_width)
    ax.set_ylim(pc[2] - half_width, pc[2] + half_width)
    ax.set_aspect("equal")
    ax.set_xlabel("s (m), horizontal, towards the box")
    ax.set_ylabel("z0 (m)")
    artists.append(ax.legend(loc="lower left", fontsize=7, framealpha=0.9))
    return artists


def draw_elbow_swing(robot, q_a, q_b, *, ax=None, frames=8, grid=None, cell=None, center=None,
                     half_width=None, n_trace=401, boxes=None, legend=True):
    """One move executed by linear interpolation in joint space, from above.

    ``frames`` arms (their links' axes, light to dark; the two ends also as
    light capsules) at ``s = 0, 1/(frames - 1), ..., 1``, each in the colour
    and line style of its elbow (blue solid θ2 >= 0, vermillion dashed θ2 < 0), the end
    effector's trace (``n_trace`` samples, reddish purple), the full-reach circle
    ``r = a + c`` and, with ``grid`` and ``cell`` = (f, c, h), the end
    effector's cell (a square).  With ``center`` (x, y) and ``half_width`` the
    view is zoomed there.  With ``boxes`` (a sequence of Box) the boxes are drawn
    from above (light grey) and the quill's outline (a circle of its radius around
    the end effector) at every frame, to show where the quill meets a box.

    Returns
    -------
    list of artists
    """
    ax = axes_2d(ax)
    q_a, q_b = np.asarray(q_a, float), np.asarray(q_b, float)
    artists = []
    if boxes:
        artists += list(draw_boxes_top(boxes, ax=ax, color=BOX_TINT, alpha=1.0, labels=False))
        r3 = robot.links["link3"].radius
        ang = np.linspace(0.0, 2 * np.pi, 181)
        for k, s in enumerate(np.linspace(0.0, 1.0, frames)):
            q = q_a + s * (q_b - q_a)
            colour, ls = _PAL.ELBOW_STYLE[1 if q[1] >= 0 else 2]
            e = robot.fk(*q)
            (qc,) = ax.plot(e[0] + r3 * np.cos(ang), e[1] + r3 * np.sin(ang), ls=ls, color=colour, lw=1.0,
                            alpha=0.35 + 0.65 * k / max(frames - 1, 1), zorder=10,
                            label="the quill's outline" if k == frames // 2 else None)
            artists.append(qc)
    for k, s in enumerate(np.linspace(0.0, 1.0, frames)):
        q = q_a + s * (q_b - q_a)
        colour, ls = _PAL.ELBOW_STYLE[1 if q[1] >= 0 else 2]
        if k in (0, frames - 1):                 # the two ends as capsules, light
            artists += draw_robot_top(robot, *q, ax=ax, color=colour, alpha=0.18)
        segs = robot.link_segments(*q)
        for name in ("link1", "link2"):          # every frame as the axes of links 1-2
            p0, p1, _ = segs[name]
            (ln,) = ax.plot([p0[0], p1[0]], [p0[1], p1[1]], ls=ls, color=colour, lw=1.4,
                            alpha=0.35 + 0.65 * k / max(frames - 1, 1), zorder=9,
                            label=(f"links 1-2, solution {1 if q[1] >= 0 else 2}"
                                   if name == "link1" and k in (0, frames - 1) else None))
            artists.append(ln)
    s = np.linspace(0.0, 1.0, n_trace)[:, None]
    qs = q_a + s * (q_b - q_a)
    ee = robot.fk(qs[:, 0], qs[:, 1], qs[:, 2])
    (tr,) = ax.plot(ee[:, 0], ee[:, 1], "-", color=_PAL.PATH, lw=2.0, zorder=12, label="end-effector trace")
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
    if legend:
        artists.append(ax.legend(loc="lower left", fontsize=7))
    return artists


def draw_swing_excursion(robot, q_a, q_b, *, grid, cell, ax=None, n=401):
    """Along one move (linear in joint space, ``s`` from 0 to 1): how far the end
    effector is from the centre of its ``cell`` and from the full-reach circle, mm.

    Reddish purple: the distance from the cell centre (the end effector's trace);
    green dashed: the distance to full reach (where the crossover band lies);
    dotted: half the cell's side (inside it the end effector is surely in its
    cell's stack).

    Returns
    -------
    list of artists
    """
    ax = axes_2d(ax, figsize=(6.0, 3.5))
    q_a, q_b = np.asarray(q_a, float), np.asarray(q_b, float)
    s = np.linspace(0.0, 1.0, n)
    qs = q_a + s[:, None] * (q_b - q_a)
    ee = robot.fk(qs[:, 0], qs[:, 1], qs[:, 2])
    c = grid.to_point(*cell)
    off = 1000 * np.linalg.norm(ee - c, axis=1)
    gap = 1000 * (robot.a + robot.c - np.hypot(ee[:, 0], ee[:, 1]))
    artists = []
    (a,) = ax.plot(s, off, color=_PAL.PATH, lw=2, label="distance from the cell centre")
    (b,) = ax.plot(s, gap, color=_PAL.CROSSOVER, lw=2, ls="--", label="distance to full reach a + c")
    artists += [a, b]
    w = 1000 * grid.relation
    artists.append(ax.axhline(w / 2, color="0.4", ls=":", lw=1, label=f"half a cell ({w / 2:.0f} mm)"))
    ax.set_xlabel("s along the move")
    ax.set_ylabel("mm")
    ax.grid(alpha=0.3)
    artists.append(ax.legend(loc="center right", fontsize=8))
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
        Default: the first plan orange solid (the paper's, which may collide),
        the second black dashed, a third grey dotted.

    Returns
    -------
    list of artists
    """
    ax = axes_2d(ax, figsize=(8.0, 3.5))
    default = [(_PAL.WARN, "-"), ("k", "--"), ("0.5", ":")]
    artists = [ax.axhline(0.0, color="0.45", lw=1.0, label="0 (touching)")]
    if margin is not None:
        artists.append(ax.axhline(1000 * margin, color=_PAL.MARGIN, lw=1.2, ls="--",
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
    the elbow changes (T changes) are marked with a light green band (the
    crossover band is where they happen).

    Returns
    -------
    list of artists
    """
    ax = axes_2d(ax, figsize=(8.0, 3.0))
    dq = np.degrees(np.abs(np.diff(np.asarray(result.joints)[:, :2], axis=0)))
    i = np.arange(len(dq))
    artists = []
    for k in np.flatnonzero(np.diff(result.elbows) != 0):
        artists.append(ax.axvspan(k - 0.5, k + 0.5, color=_PAL.region_colour(_PAL.CROSSOVER, 0.25), zorder=0))
    artists.append(ax.bar(i - 0.2, dq[:, 0], width=0.4, color="0.25", label="|Δθ1|"))
    artists.append(ax.bar(i + 0.2, dq[:, 1], width=0.4, color=_PAL.GHOST, edgecolor="0.25", lw=0.5,
                          label="|Δθ2|"))
    ax.set_xlabel("segment i (waypoint i to i + 1); light green: elbow change")
    ax.set_ylabel("joint step (deg)")
    ax.grid(alpha=0.3, axis="y")
    artists.append(ax.legend(loc="upper left", fontsize=8))
    return artists


def draw_worst_top(result, *, robot, obstacles, ax=None, title=None):
    """The plan from above (:func:`draw_path_top`) and the arm at its worst
    configuration (``result.motion.worst``), the worst link's axis highlighted
    in black; that arm is orange when it collides, else in its elbow's colour.

    Returns
    -------
    list of artists
    """
    ax = axes_2d(ax)
    artists = []
    if not result.reached:
        artists += draw_boxes_top(obstacles, ax=ax, color=_PAL.OBSTACLE, alpha=0.6)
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
        col = WORST_COLOR if w.clearance < 0 else _PAL.ELBOW_STYLE[1 if w.configuration[1] >= 0 else 2][0]
        artists += draw_robot_top(robot, *w.configuration, ax=ax, color=col, alpha=0.6)
        p0, p1, _ = robot.link_segments(*w.configuration)[w.link]
        (ln,) = ax.plot([p0[0], p1[0]], [p0[1], p1[1]], "-", color="k", lw=2.5, zorder=11)
        artists.append(ln)
    if title:
        ax.set_title(title, fontsize=9)
    return artists


def draw_cspace(cs, *, ax=None, paths=None, start=None, goal=None, band_deg=10.0, near_d=None, legend=True):
    """The (θ1, θ2) plane of a :class:`~scara_lib.collision.CSpaceSlice`, in degrees.

    The C-obstacles (clearance < 0) in the obstacle grey; the crossover band (θ2 within
    ``band_deg`` of 0°) tinted green; the singular line θ2 = 0 (the stretched arm)
    dashed.  Elbow solution 1 is the upper half (θ2 ≥ 0), solution 2 the lower one.

    Parameters
    ----------
    cs : CSpaceSlice
    paths : dict label -> result or (N, 3) joints, optional
        Each drawn as its (θ1, θ2), one colour each.  A path's d may change along it:
        the slice shows the C-obstacles at ``cs.d`` only (the title says so).
    start, goal : (θ1, θ2, d), optional
        Drawn as a black dot and a yellow star.
    near_d : float, optional
        Metres: the waypoints of ``paths`` whose d is within ``near_d`` of ``cs.d`` are
        drawn as dots (the only ones this slice's C-obstacles are exact for).
    legend : bool
        Draw the legend (upper right).

    Returns
    -------
    list of artists (the image of the C-obstacles first: its array (n2, n1, 4) is
    opaque exactly where ``cs.obstacle.T``)
    """
    ax = axes_2d(ax, figsize=(7.0, 5.6))
    t1, t2 = np.degrees(cs.theta1), np.degrees(cs.theta2)
    # pixel edges half a step beyond the first and last grid point, so each pixel is centred on its point
    h1, h2 = (t1[1] - t1[0]) / 2, (t2[1] - t2[0]) / 2
    rgba = np.zeros(cs.obstacle.T.shape + (4,))
    rgba[cs.obstacle.T] = _PAL.region_colour(_PAL.OBSTACLE, 0.8)[:3] + (1.0,)
    artists = [ax.imshow(rgba, origin="lower", extent=(t1[0] - h1, t1[-1] + h1, t2[0] - h2, t2[-1] + h2),
                         aspect="auto", interpolation="nearest", zorder=1)]
    artists.append(ax.axhspan(-band_deg, band_deg, color=_PAL.region_colour(_PAL.CROSSOVER, 0.3), zorder=0,
                              label=f"crossover band (θ2 within ±{band_deg:g}° of 0°)"))
    artists.append(ax.axhline(0.0, color="k", ls="--", lw=1.0, zorder=2, label="θ2 = 0: singular (stretched arm)"))
    artists.append(ax.add_patch(Rectangle((0, 0), 0, 0, color=_PAL.region_colour(_PAL.OBSTACLE, 0.8),
                                          label=f"C-obstacle at d = {cs.d:.3f} m")))
    colours = [_PAL.PATH, _PAL.ELBOW1, _PAL.WARN, "k", _PAL.WAVE]
    for i, (label, path) in enumerate((paths or {}).items()):
        q = np.asarray(getattr(path, "joints", path), dtype=float)
        if q.ndim != 2 or len(q) == 0:
            continue
        (ln,) = ax.plot(np.degrees(q[:, 0]), np.degrees(q[:, 1]), color=colours[i % len(colours)], lw=2.0,
                        zorder=3, label=label)
        artists.append(ln)
        if near_d is not None:
            at = np.abs(q[:, 2] - cs.d) <= float(near_d)
            if np.any(at):
                artists += ax.plot(np.degrees(q[at, 0]), np.degrees(q[at, 1]), "o", ms=5, mfc="w",
                                   mec=colours[i % len(colours)], mew=1.5, zorder=3.5,
                                   label=f"{label}: waypoints at d = {cs.d:.3f} ± {float(near_d):.3f} m")
    if start is not None:
        artists += ax.plot(np.degrees(start[0]), np.degrees(start[1]), "o", color=_PAL.START, ms=8, zorder=4,
                           label="start")
    if goal is not None:
        artists += ax.plot(np.degrees(goal[0]), np.degrees(goal[1]), "*", color=_PAL.GOAL, mec="k", ms=14,
                           zorder=4, label="goal")
    ax.text(0.01, 0.99, "elbow solution 1 (θ2 ≥ 0)", transform=ax.transAxes, va="top", fontsize=8)
    ax.text(0.01, 0.01, "elbow solution 2 (θ2 < 0)", transform=ax.transAxes, va="bottom", fontsize=8)
    ax.set_xlim(t1[0] - h1, t1[-1] + h1)
    ax.set_ylim(t2[0] - h2, t2[-1] + h2)
    ax.set_xlabel("θ1 (°)")
    ax.set_ylabel("θ2 (°)")
    if legend:
        artists.append(ax.legend(loc="upper right", fontsize=7, framealpha=0.9))
    return artists


def cspace_critical_d(robot, boxes):
    """The strokes d at which the C-obstacles of the (θ1, θ2) plane change their kind, sorted.

    Only the quill (link 3) moves with d: its capsule spans the heights
    ``z(d) + lo - r`` to ``z(d) + hi + r`` (:func:`scara_lib.collision.clearance.quill_span`,
    ``z(d) = b - e - d``).  Where its bottom passes a box's top, or its top a box's
    bottom, that box starts or stops blocking the quill: these are the strokes
    returned, those within ``robot.d_limits`` (the limits themselves not included).

    Returns
    -------
    ndarray (k,), metres

    Examples
    --------
    >>> from scara_lib import load_robot, load_scene
    >>> scene = load_scene("fig15_elbow_change")
    >>> cspace_critical_d(load_robot(scene.robot), scene.obstacles).round(3).tolist()
    [0.085, 0.135]
    """
    lo_q, hi_q, r = quill_span(robot)
    z0 = float(robot.z_of_d(0.0))                       # z(d) = z0 - d
    d_lo, d_hi = robot.d_limits
    ds = []
    for b in boxes:
        ds += [z0 + lo_q - r - float(b.hi[2]), z0 + hi_q + r - float(b.lo[2])]
    ds = np.unique(np.round([d for d in ds if d_lo < d < d_hi], 12))
    return ds


def cspace_slice_ds(robot, scene, *, start=None, goal=None):
    """One stroke d per kind of (θ1, θ2) slice, "where d matters", and a label for each.

    The stroke range is cut at :func:`cspace_critical_d`; each piece gets the start's d
    when it holds it, else the goal's, else its middle.

    Returns
    -------
    list of (d, label), sorted by d; labels like ``"start"``, ``"goal"`` or ``""``

    Examples
    --------
    >>> from scara_lib import load_robot, load_scene
    >>> scene = load_scene("fig15_elbow_change")
    >>> [(round(d, 4), lab) for d, lab in cspace_slice_ds(load_robot(scene.robot), scene)]
    [(0.0425, ''), (0.1, 'start'), (0.2, 'goal')]
    """
    start = scene.start if start is None else start
    goal_d = float(robot.d_of_z(scene.goal[2])) if goal is None else float(goal[2])
    d_lo, d_hi = robot.d_limits
    cuts = [d_lo, *cspace_critical_d(robot, scene.obstacles), d_hi]
    out = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        last = b == d_hi
        inside = lambda d: a <= d < b or (last and d == b)      # noqa: E731
        if inside(float(start[2])):
            out.append((float(start[2]), "start"))
        elif inside(goal_d):
            out.append((goal_d, "goal"))
        else:
            out.append((float(a + b) / 2, ""))
    return out


def draw_cspace_slices(robot, scene, ds=None, *, axes=None, paths=None, start=None, goal=None, n1=91, n2=91,
                       band_deg=10.0):
    """Several (θ1, θ2) slices of configuration space side by side, at the strokes d where it changes.

    Parameters
    ----------
    robot : Scara
    scene : Scene
    ds : sequence of float, optional
        The strokes, metres; default :func:`cspace_slice_ds`: one per kind of slice (the
        quill above or beside each box), the start's and the goal's d where they fall.
    axes : sequence of 2-D Axes, one per d, optional
    paths, start, goal : as :func:`draw_cspace` (``start`` defaults to ``scene.start``;
        ``goal`` to the IK of the goal point, solution of the last waypoint of the first path)
    n1, n2 : int
        The grid of each slice (:func:`scara_lib.collision.cspace_slice`).

    Each slice is titled with its d, the height of the quill's lowest point and the
    boxes whose tops lie above it (those the quill can meet from the side); the
    waypoints of the paths within 10 mm of that d (or less, half the gap to the next
    d) are dots; one legend for all, under the figure.

    Returns
    -------
    list of artists
    """
    import matplotlib.pyplot as plt

    labels = {}
    if ds is None:
        chosen = cspace_slice_ds(robot, scene, start=start)
        ds = [d for d, _ in chosen]
        labels = {d: lab for d, lab in chosen}
    ds = [float(d) for d in np.atleast_1d(np.asarray(ds, float))]
    if not ds:
        raise ValueError("draw_cspace_slices needs at least one d")
    made = axes is None
    if made:
        _, axes = plt.subplots(1, len(ds), figsize=(4.6 * len(ds), 4.6), squeeze=False)
    axes = list(np.ravel(axes))
    if len(axes) != len(ds):
        raise ValueError(f"draw_cspace_slices needs one axes per d: {len(ds)} d, {len(axes)} axes")
    start = scene.start if start is None else start
    if goal is None and paths:
        first = next(iter(paths.values()))
        q = np.asarray(getattr(first, "joints", first), float)
        if q.ndim == 2 and len(q):
            goal = q[-1]
    lo_q, _, r = quill_span(robot)
    near = min(np.diff(sorted(set(ds))).min() / 2 if len(set(ds)) > 1 else 0.01, 0.01)
    artists = []
    for k, (ax, d) in enumerate(zip(axes, ds)):
        cs = cspace_slice(robot, scene, d, n1=n1, n2=n2)
        artists += draw_cspace(cs, ax=ax, paths=paths, start=start, goal=goal, band_deg=band_deg,
                               near_d=near, legend=False)
        bottom = float(robot.z_of_d(d)) + lo_q - r
        side = [b.name or "box" for b in scene.obstacles if b.hi[2] > bottom]
        tag = f" ({labels[d]})" if labels.get(d) else ""
        artists.append(ax.set_title(f"d = {d:.3f} m{tag}: quill down to z = {bottom:.2f} m\n"
                                    + (f"below the top of {', '.join(side)}" if side else "above every box"),
                                    fontsize=9))
    # one legend for all, under the slices (the inline backend's tight bounding box keeps it)
    seen = {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab.startswith("C-obstacle"):
                lab = "C-obstacle (at the slice's d)"
            elif ": waypoints at d = " in lab:
                lab = lab.split(": waypoints")[0] + f": waypoints within {1000 * near:.0f} mm of the slice's d"
            seen.setdefault(lab, h)
    fig = axes[0].figure
    if made:
        fig.tight_layout()
    artists.append(fig.legend(list(seen.values()), list(seen), loc="upper center", bbox_to_anchor=(0.5, 0.0),
                              ncol=min(3, len(seen)), fontsize=8, frameon=False))
    return artists
