"""Drawings of the SCARA arm, its obstacles and its workspace (notebook 03).

Every function takes ``ax=None`` (a new figure and axes are made when it is
omitted; 3-D axes where the drawing is 3-D), only *draws* what the robot model
(:class:`scara_lib.kinematics.Scara`) computes, and returns the list of
artists it added.  Angles are radians in every argument; degrees appear only
in titles and labels.

Functions
---------
draw_robot          the arm in 3-D: links as thick lines, joints, end effector, frames
draw_robot_top      the arm seen from above: each capsule's footprint
draw_boxes_3d       obstacle boxes (frame 0) as translucent 3-D cuboids
                    (``scara_lib.plotting.draw_boxes`` is the 2-D grid version)
draw_boxes_top      the boxes' footprints seen from above, each with its z range
box_z_text          a box's height range as written on the top views, e.g. "z 0.00–0.15 m"
draw_scene          Fig. 7/8: robot, obstacles, goal, equal aspect
draw_scene_top      Fig. 8 seen from above, with the heights written on it
draw_workspace_top  the region reachable within the joint limits, from above
draw_ik_solutions   both inverse-kinematics solutions of a point, side by side

Colours are those of :mod:`scara_lib.plotting.palette`: the arm is drawn in
the colour of its arrival solution (``ELBOW1`` blue, ``ELBOW2`` vermillion and
dashed where both appear), the goal is a yellow star with a black edge, the end
effector a white cross with a black edge, obstacles dark grey; regions are
light tints (``region_colour``) so that an arm drawn on them stays visible.
"""
from __future__ import annotations

import math

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.colors import ListedColormap, to_rgba
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Polygon, Rectangle
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from ..kinematics import Elbow, IKReason
from .axes import axes_2d, axes_3d, frame0_axes_3d, is_3d, stadium
from .palette import ELBOW1, ELBOW_STYLE, GHOST, GOAL, OBSTACLE, WARN, region_colour

__all__ = ["draw_robot", "draw_robot_top", "draw_boxes_3d", "draw_boxes_top", "box_z_text",
           "draw_scene", "draw_scene_top", "draw_workspace_top", "draw_ik_solutions"]

#: linewidth (points) per metre of capsule radius in the 3-D drawing
LW_PER_METRE = 120.0
#: colours of the frame axes x, y, z: one dark ink (each axis is named at its tip,
#: e.g. "x1", so colour is not needed to tell them apart, and none is the arm's blue)
AXIS_COLORS = ("0.1", "0.1", "0.1")
#: frame 0's axes are this many times longer than the other frames' (frames 0 and 1
#: share their origin: different lengths keep "x0" and "x1", "z0" and "z1" apart)
FRAME0_SCALE = 1.7
#: the end effector's marker: a white cross with a black edge, visible on every arm colour
EE_COLOR = "white"
#: the light tint behind "both arrival solutions allowed" (a neutral grey, no palette meaning)
BOTH_REGION = region_colour("#000000", 0.09)
#: drawing order of the links (bottom to top as seen from above)
_LINK_ORDER = ("base", "link1", "link2", "link3")


def _scalar_q(theta1, theta2, d):
    q = tuple(float(np.asarray(v, dtype=float)) for v in (theta1, theta2, d))
    if not all(math.isfinite(v) for v in q):
        raise ValueError(f"configuration must be finite, got {q}")
    return q


def _ordered_links(segments):
    names = [n for n in _LINK_ORDER if n in segments]
    return names + sorted(set(segments) - set(names))


# ---------------------------------------------------------------- the arm in 3-D
def draw_robot(robot, theta1, theta2, d, *, ax=None, color=ELBOW1, alpha=1.0, label=None,
               frames=False, frame_length=0.08, lw_per_metre=LW_PER_METRE,
               ee_color=EE_COLOR):
    """Draw the arm at ``(θ1, θ2, d)`` in 3-D (eqs. 2-8).

    Each link's capsule (:meth:`Scara.link_segments`) is drawn as a thick line
    whose width grows with the capsule's radius; the joints are dots and the
    end effector (eq. 8, :meth:`Scara.fk`) a white ``X`` with a black edge.

    Parameters
    ----------
    robot : Scara
    theta1, theta2 : float, radians
    d : float, metres
    ax : 3-D Axes, optional
    color, alpha : the links' colour (default ``palette.ELBOW1``) and opacity
    label : str, optional
        Legend label (put on the first link only).
    frames : bool
        Also draw the x, y, z axes of frames 0-3 (:meth:`Scara.frame`),
        ``frame_length`` metres long (frame 0, the base frame, ``FRAME0_SCALE``
        times longer: frames 0 and 1 share their origin, and the longer axes
        keep their labels apart), each named at its tip (``x1`` is frame 1's x
        axis).  Tips that still fall together get one label (``x0, x1``), so no
        label hides another.
    lw_per_metre : float
        Line width in points per metre of radius.

    Returns
    -------
    list of artists
    """
    ax = axes_3d(ax)
    q = _scalar_q(theta1, theta2, d)
    segs = robot.link_segments(*q)
    artists = []
    for i, name in enumerate(_ordered_links(segs)):
        p0, p1, r = segs[name]
        (ln,) = ax.plot(*np.stack([p0, p1]).T, color=color, alpha=alpha,
                        lw=max(2.5, r * lw_per_metre), solid_capstyle="round",
                        label=label if i == 0 else None)
        artists.append(ln)
    joints = [segs["link1"][0], segs["link2"][0], segs["link2"][1]] if {"link1", "link2"} <= set(segs) else []
    if joints:
        J = np.stack(joints)
        artists.append(ax.scatter(J[:, 0], J[:, 1], J[:, 2], s=28, color="k", alpha=alpha,
                                  depthshade=False, zorder=5))
    ee = robot.fk(*q)
    artists.append(ax.scatter([ee[0]], [ee[1]], [ee[2]], marker="X", s=80, color=ee_color,
                              edgecolors="k", linewidths=0.5, alpha=alpha, depthshade=False,
                              zorder=6))
    if frames:
        tips = []                                   # [label position, [names], exact]
        for k in range(4):
            T = robot.frame(k, *q)
            o = T[:3, 3]
            length = frame_length * (FRAME0_SCALE if k == 0 else 1.0)
            for j in range(3):
                tip = o + length * T[:3, j]
                (ln,) = ax.plot(*np.stack([o, tip]).T, color=AXIS_COLORS[j], lw=1.6 if k == 0 else 1.3)
                artists.append(ln)
                where = o + (length + 0.3 * frame_length) * T[:3, j]
                name = f"{'xyz'[j]}_{k}"
                for t in tips:                      # coincident or close tips share a label
                    gap = np.linalg.norm(t[0] - where)
                    if gap < 0.3 * frame_length:
                        t[1].append(name)
                        t[2] = t[2] and gap < 1e-9
                        break
                else:
                    tips.append([where, [name], True])
        for where, names, exact in tips:
            text = "$" + (" = " if exact else ", ").join(names) + "$"
            artists.append(ax.text(*where, text, fontsize=9, color="k", ha="center", va="center"))
    return artists


# ---------------------------------------------------------------- the arm from above
def draw_robot_top(robot, theta1, theta2, d, *, ax=None, color=ELBOW1, alpha=0.55, label=None,
                   ee_color=EE_COLOR):
    """Draw the arm at ``(θ1, θ2, d)`` seen from above (the x0-y0 plane).

    Each capsule is drawn as its true footprint (a circle for the vertical
    base and quill, a rounded bar for links 1 and 2), joints as dots and the
    end effector as a white ``X`` with a black edge.

    Returns
    -------
    list of artists
    """
    ax = axes_2d(ax)
    q = _scalar_q(theta1, theta2, d)
    segs = robot.link_segments(*q)
    artists = []
    for i, name in enumerate(_ordered_links(segs)):
        p0, p1, r = segs[name]
        poly = Polygon(stadium(p0[:2], p1[:2], r), closed=True, facecolor=color, alpha=alpha,
                       edgecolor="k", lw=0.8, label=label if i == 0 else None, zorder=3 + i)
        ax.add_patch(poly)
        artists.append(poly)
    if {"link1", "link2"} <= set(segs):
        J = np.stack([segs["link1"][0], segs["link2"][0], segs["link2"][1]])
        (ln,) = ax.plot(J[:, 0], J[:, 1], "o-", color="k", ms=4, lw=1.0, zorder=8)
        artists.append(ln)
    ee = robot.fk(*q)
    (m,) = ax.plot([ee[0]], [ee[1]], "X", color=ee_color, mec="k", mew=0.5, ms=9, zorder=9)
    artists.append(m)
    ax.set_aspect("equal")
    ax.autoscale_view()
    return artists


# ---------------------------------------------------------------- obstacles
def _box_faces(lo, hi):
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = np.array([[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
                  [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]])
    idx = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    return [v[list(f)] for f in idx]


def draw_boxes_3d(boxes, *, ax=None, color=OBSTACLE, alpha=0.3, edgecolor="k", labels=False):
    """Draw obstacle boxes (frame 0, eq. 9) as translucent dark grey cuboids.

    Parameters
    ----------
    boxes : iterable of Box (anything with ``lo``, ``hi`` and optionally ``name``)
    ax : 3-D Axes, optional
    labels : bool
        Write each box's name above it.

    Returns
    -------
    list of artists (one Poly3DCollection per box, plus the labels)
    """
    ax = axes_3d(ax)
    artists = []
    corners = []
    for b in boxes:
        lo, hi = np.asarray(b.lo, float), np.asarray(b.hi, float)
        pc = Poly3DCollection(_box_faces(lo, hi), facecolor=color, alpha=alpha,
                              edgecolor=edgecolor, linewidths=0.6)
        ax.add_collection3d(pc)
        artists.append(pc)
        corners += [lo, hi]
        if labels and getattr(b, "name", ""):
            artists.append(ax.text((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, hi[2] + 0.02,
                                   b.name, fontsize=8, ha="center"))
    if corners:
        C = np.stack(corners)
        ax.auto_scale_xyz(C[:, 0], C[:, 1], C[:, 2], had_data=True)
    return artists


def box_z_text(box) -> str:
    """The height range of ``box`` as the top views write it: ``"z 0.00–0.15 m"`` (frame 0, metres).

    Seen from above, an arm drawn across a box's footprint may pass above it: the
    range tells.

    Examples
    --------
    >>> from scara_lib.data import Box
    >>> box_z_text(Box((0.3, 0.0, 0.0), (0.4, 0.1, 0.15)))
    'z 0.00–0.15 m'
    """
    return f"z {float(box.lo[2]):.2f}–{float(box.hi[2]):.2f} m"


def draw_boxes_top(boxes, *, ax=None, color=OBSTACLE, alpha=0.45, labels=True, heights=True):
    """Draw the footprints of obstacle boxes seen from above (dark grey hatched rectangles).

    Parameters
    ----------
    boxes : iterable of Box (anything with ``lo``, ``hi`` and optionally ``name``)
    ax : 2-D Axes, optional
    labels : bool
        Write each box's name above it (with ``heights``, on a second line, its z range,
        :func:`box_z_text`; a box without a name gets its z range alone).
    heights : bool
        With ``labels``: write the z ranges too.

    Returns
    -------
    list of artists (one Rectangle per box, then the labels)
    """
    ax = axes_2d(ax)
    artists = []
    texts = []
    for b in boxes:
        lo, hi = b.lo, b.hi
        r = Rectangle((lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1], facecolor=color, alpha=alpha,
                      edgecolor="k", hatch="//", lw=0.8, zorder=2)
        ax.add_patch(r)
        artists.append(r)
        name = getattr(b, "name", "") or ""
        text = "\n".join(t for t in (name, box_z_text(b) if heights else "") if t)
        if labels and text:
            texts.append(ax.text((lo[0] + hi[0]) / 2, hi[1] + 0.01, text, fontsize=8,
                                 ha="center", va="bottom", zorder=10))
    ax.autoscale_view()
    return artists + texts


# ---------------------------------------------------------------- Fig. 7 / 8
def _arm_style(q):
    """(colour, line style, elbow) of the arm at ``q``: the colour of its arrival solution."""
    elbow = Elbow.of(q[1])
    colour, ls = ELBOW_STYLE[int(elbow)]
    return colour, ls, elbow


def _goal_handle():
    return Line2D([], [], marker="*", ls="", ms=13, color=GOAL, mec="k", mew=0.8, label="goal")


def _ee_handle(label="end effector"):
    return Line2D([], [], marker="X", ls="", ms=8, color=EE_COLOR, mec="k", mew=0.8, label=label)


def draw_scene(robot, scene, *, ax=None, q=None, frames=False, labels=True, shadow=True,
               view=(22, -50)):
    """The operating environment like the paper's Fig. 8.

    The robot at the scene's start configuration (or ``q``) in the colour of
    its arrival solution (blue for solution 1, vermillion for 2), the obstacle
    boxes (translucent dark grey), the end effector (white ``X``) and the goal
    (yellow star with a black edge); equal aspect (the box aspect follows the
    data ranges).  A 3-D view hides depth: pair it with :func:`draw_scene_top`.

    Parameters
    ----------
    robot : Scara
    scene : Scene
    ax : 3-D Axes, optional
    q : (θ1, θ2, d), optional
        Radians and metres; default ``scene.start``.
    frames : bool
        Also draw frames 0-3 (Fig. 7).
    labels : bool
        Write the obstacles' names.
    shadow : bool
        Draw the arm's footprint on the floor (light grey) and a dotted drop line
        from the end effector, which makes depth easier to read.
    view : (elevation, azimuth) in degrees, or None to keep the axes' view
        The drawing uses an orthographic projection.

    Returns
    -------
    list of artists
    """
    ax = axes_3d(ax)
    q = _scalar_q(*(scene.start if q is None else q))
    colour, _, elbow = _arm_style(q)
    arm_label = f"{robot.name} (solution {int(elbow)})"
    artists = draw_boxes_3d(scene.obstacles, ax=ax, labels=labels)
    artists += draw_robot(robot, *q, ax=ax, color=colour, label=arm_label, frames=frames)
    if shadow:   # the arm's footprint on the floor, to read depth
        for p0, p1, r in robot.link_segments(*q).values():
            (ln,) = ax.plot([p0[0], p1[0]], [p0[1], p1[1]], [0.0, 0.0], color=GHOST,
                            lw=max(2.5, r * LW_PER_METRE), alpha=0.6, solid_capstyle="round")
            artists.append(ln)
        ee = robot.fk(*q)
        (ln,) = ax.plot([ee[0], ee[0]], [ee[1], ee[1]], [0.0, ee[2]], ":", color="k", lw=1)
        artists.append(ln)
    g = np.asarray(scene.goal, float)
    artists.append(ax.scatter([g[0]], [g[1]], [g[2]], marker="*", s=300, color=GOAL,
                              edgecolors="k", linewidths=0.8, depthshade=False, label="goal",
                              zorder=7))
    # limits: everything drawn, padded; the floor z = 0 included
    pts = [g]
    for p0, p1, r in robot.link_segments(*q).values():
        pts += [np.asarray(p0) - r, np.asarray(p0) + r, np.asarray(p1) - r, np.asarray(p1) + r]
    for b in scene.obstacles:
        pts += [np.asarray(b.lo, float), np.asarray(b.hi, float)]
    P = np.stack(pts)
    lo, hi = P.min(axis=0) - 0.05, P.max(axis=0) + 0.05
    lo[2] = 0.0                                   # the floor (frame 0's x-y plane)
    frame0_axes_3d(ax, lo, hi, view)
    handles = [Line2D([], [], color=colour, lw=4, label=arm_label), _ee_handle(), _goal_handle(),
               Patch(facecolor=OBSTACLE, alpha=0.3, edgecolor="k", label="obstacles")]
    artists.append(ax.legend(handles=handles, loc="upper left", fontsize=8))
    return artists


def draw_scene_top(robot, scene, *, ax=None, q=None, heights=True):
    """The scene of :func:`draw_scene` seen from above, with the heights written on it.

    A 3-D view cannot show how far away a thing is; from above, the x0-y0
    positions are exact: the boxes' footprints (dark grey, hatched), the arm's
    capsules at ``q`` (default ``scene.start``) in the colour of its arrival
    solution, the end effector (white ``X``) and the goal (yellow star).  With
    ``heights`` each box is labelled with its z range (:func:`box_z_text`, e.g.
    ``z 0.00–0.22 m``) and the goal and the end effector with their ``z0``, so the
    third coordinate is read, not guessed.

    Parameters
    ----------
    robot : Scara
    scene : Scene
    ax : 2-D Axes, optional
    q : (θ1, θ2, d), optional
        Radians and metres; default ``scene.start``.
    heights : bool
        Write the heights (metres).

    Returns
    -------
    list of artists
    """
    ax = axes_2d(ax)
    q = _scalar_q(*(scene.start if q is None else q))
    colour, ls, elbow = _arm_style(q)
    artists = draw_boxes_top(scene.obstacles, ax=ax, labels=False)
    for b in scene.obstacles:
        name = getattr(b, "name", "") or "box"
        text = f"{name}\n{box_z_text(b)}" if heights else name
        artists.append(ax.text((b.lo[0] + b.hi[0]) / 2, b.hi[1] + 0.012, text, fontsize=8,
                               ha="center", va="bottom", zorder=10))
    arm = draw_robot_top(robot, *q, ax=ax, color=colour, alpha=0.6)
    for a in arm:
        if isinstance(a, Polygon):
            a.set_linestyle(ls)
    artists += arm
    (base,) = ax.plot([0], [0], "+", color="k", ms=10, zorder=9)
    artists.append(base)
    g = np.asarray(scene.goal, float)
    (gs,) = ax.plot([g[0]], [g[1]], "*", color=GOAL, mec="k", mew=0.8, ms=17, zorder=11)
    artists.append(gs)
    ee = robot.fk(*q)
    if heights:
        artists.append(ax.annotate(f"goal\nz0 = {g[2]:.2f} m", g[:2], xytext=(10, -4),
                                   textcoords="offset points", fontsize=8, ha="left", va="top",
                                   zorder=11))
        artists.append(ax.annotate(f"end effector\nz0 = {ee[2]:.2f} m", ee[:2], xytext=(0, -14),
                                   textcoords="offset points", fontsize=8, ha="center", va="top",
                                   zorder=11))
    # limits: the boxes, the arm, the goal, padded (labels sit above the boxes)
    pts = [g[:2], ee[:2], np.zeros(2)]
    for p0, p1, r in robot.link_segments(*q).values():
        pts += [np.asarray(p0)[:2] - r, np.asarray(p0)[:2] + r, np.asarray(p1)[:2] - r,
                np.asarray(p1)[:2] + r]
    for b in scene.obstacles:
        pts += [np.asarray(b.lo[:2], float), np.asarray(b.hi[:2], float)]
    P = np.stack(pts)
    lo, hi = P.min(axis=0) - 0.06, P.max(axis=0) + 0.06
    hi[1] += 0.06                                  # room for the boxes' labels
    hi[0] += 0.08                                  # and the goal's
    lo[1] -= 0.06                                  # and the end effector's
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x0 (m)")
    ax.set_ylabel("y0 (m)")
    handles = [Patch(facecolor=to_rgba(colour, 0.6), edgecolor="k", ls=ls,
                     label=f"arm (solution {int(elbow)})"), _ee_handle(), _goal_handle(),
               Patch(facecolor=to_rgba(OBSTACLE, 0.45), edgecolor="k", hatch="//", label="obstacles")]
    # below the axes, where it can hide nothing of the scene
    artists.append(ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=2,
                             fontsize=8, frameon=False))
    return artists


# ---------------------------------------------------------------- workspace from above
def _workspace_boundary(robot, ax, n=181, color="0.25"):
    """Boundary curves of the reachable area: each joint at each of its limits
    while the other sweeps, and the fully stretched arm (θ2 = 0)."""
    t1 = np.linspace(*robot.theta1_limits, n)
    t2 = np.linspace(*robot.theta2_limits, n)
    d0 = robot.d_limits[0]
    curves = [robot.fk(robot.theta1_limits[0], t2, d0), robot.fk(robot.theta1_limits[1], t2, d0),
              robot.fk(t1, robot.theta2_limits[0], d0), robot.fk(t1, robot.theta2_limits[1], d0)]
    if robot.within(0.0, robot.theta2_limits):
        curves.append(robot.fk(t1, 0.0, d0))
    out = []
    for P in curves:
        (ln,) = ax.plot(P[:, 0], P[:, 1], color=color, lw=0.9, zorder=2)
        out.append(ln)
    return out


def _solution_ok(robot, n):
    """Grid (n, n) over the square of the reach: which IK solutions respect the
    θ1 and θ2 limits (the height is taken inside the stroke).

    Returns ``(lo, hi), ok, same`` with ``ok`` (2, n, n) per solution and
    ``same`` (n, n) where the two solutions are one configuration (θ2 = 0 or π)."""
    R = robot.reach()[1] * 1.05
    xs = np.linspace(-R, R, n)
    X, Y = np.meshgrid(xs, xs)
    z = robot.fk(0.0, 0.0, float(np.mean(robot.d_limits)))[2]
    q, valid, reason = robot.ik(X, Y, z)
    ok = valid | (reason == IKReason.D_LIMIT)
    same = np.all(np.isclose(q[0], q[1], atol=1e-9), axis=-1) & ok[0]
    return (-R, R), ok, same


def _solution_count(robot, n):
    """Grid (n, n) over the square of the reach: how many IK solutions respect
    the θ1 and θ2 limits (the height is taken inside the stroke)."""
    extent, ok, same = _solution_ok(robot, n)
    # where θ2 = 0 or π the two solutions are the same configuration: count it once
    return extent, ok.sum(axis=0) - same


#: codes of the regions of :func:`draw_workspace_top` (the image's values)
REGION_SOLUTION1, REGION_BOTH, REGION_SOLUTION2 = 1, 2, 3


def _solution_regions(robot, n):
    """Grid (n, n): 0 unreachable, 1 only solution 1 allowed, 2 both, 3 only solution 2."""
    extent, ok, same = _solution_ok(robot, n)
    both = ok[0] & ok[1] & ~same
    region = np.zeros(ok.shape[1:], dtype=np.int8)
    region[ok[0] & ~both] = REGION_SOLUTION1          # θ2 = 0 or π: one configuration, solution 1
    region[ok[1] & ~ok[0]] = REGION_SOLUTION2
    region[both] = REGION_BOTH
    return extent, region


def draw_workspace_top(robot, *, ax=None, scene=None, q=None, n=301, title=True):
    """The workspace seen from above.

    The area the end effector reaches within the θ1 and θ2 limits, in light
    tints by which of the two IK solutions (eq. 23) are allowed there: a blue
    tint where only solution 1 is, a vermillion tint where only solution 2 is,
    light grey where both are (the image's values 1, 3 and 2); with its
    boundary curves (each joint at a limit, and the stretched arm, from
    :meth:`Scara.fk`); the obstacles' footprints and the goal when ``scene`` is
    given; the arm from above at ``q`` (default ``scene.start``; no arm if both
    are None), in the full colour of its arrival solution.  Equal aspect.

    Returns
    -------
    list of artists
    """
    ax = axes_2d(ax)
    (lo, hi), region = _solution_regions(robot, n)
    tints = [region_colour(ELBOW_STYLE[1][0], 0.28), BOTH_REGION, region_colour(ELBOW_STYLE[2][0], 0.28)]
    cmap = ListedColormap(tints)
    shown = np.ma.masked_equal(region, 0)
    artists = [ax.imshow(shown, origin="lower", extent=(lo, hi, lo, hi), cmap=cmap, vmin=0.5, vmax=3.5,
                         interpolation="nearest", zorder=0)]
    artists += _workspace_boundary(robot, ax)
    (base,) = ax.plot([0], [0], "+", color="k", ms=10, zorder=3)
    artists.append(base)
    handles = [Patch(facecolor=tints[0], edgecolor="0.5", label="solution 1 only"),
               Patch(facecolor=tints[1], edgecolor="0.5", label="both solutions"),
               Patch(facecolor=tints[2], edgecolor="0.5", label="solution 2 only")]
    if scene is not None:
        artists += draw_boxes_top(scene.obstacles, ax=ax)
        g = scene.goal
        (gs,) = ax.plot([g[0]], [g[1]], "*", color=GOAL, mec="k", mew=0.8, ms=17, zorder=10)
        artists.append(gs)
        handles.append(_goal_handle())
        if q is None:
            q = scene.start
    if q is not None:
        q = _scalar_q(*q)
        colour, ls, elbow = _arm_style(q)
        arm = draw_robot_top(robot, *q, ax=ax, color=colour, alpha=0.75)
        for a in arm:
            if isinstance(a, Polygon):
                a.set_linestyle(ls)
        artists += arm
        handles.append(Patch(facecolor=to_rgba(colour, 0.75), edgecolor="k", ls=ls,
                             label=f"arm (solution {int(elbow)})"))
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ax.set_aspect("equal")
    ax.set_xlabel("x0 (m)")
    ax.set_ylabel("y0 (m)")
    if title:
        artists.append(ax.set_title(f"{robot.name}: workspace from above"))
    artists.append(ax.legend(handles=handles, loc="lower left", fontsize=8))
    return artists


# ---------------------------------------------------------------- both IK solutions
def draw_ik_solutions(robot, point, *, axes=None, figsize=(10.5, 5.0)):
    """Both inverse-kinematics solutions of ``point`` (eq. 23), side by side, from above.

    Each axes shows the workspace boundary, the target (black ``+``) and the
    arm of one solution, titled ``"solution k (θ2 = ..°)"``: solution 1 blue,
    solution 2 vermillion with dashed outlines (``palette.ELBOW_STYLE``).  An
    invalid solution is drawn faint and hatched in orange (``palette.WARN``,
    "what went wrong"), and its title, on an orange tint, ends with the reason
    (:attr:`IKReason.label`).

    Parameters
    ----------
    robot : Scara
    point : (x, y, z), frame 0, metres
    axes : two 2-D Axes, optional

    Returns
    -------
    list of artists
    """
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=figsize)
    axes = list(np.ravel(axes))
    if len(axes) != 2 or any(is_3d(a) for a in axes):
        raise ValueError("draw_ik_solutions needs two 2-D axes")
    p = np.asarray(point, dtype=float).reshape(3)
    q, valid, reason = robot.ik(*p)
    R = robot.reach()[1] * 1.1
    artists = []
    for k, ax in enumerate(axes):
        artists += _workspace_boundary(robot, ax)
        qk = q[k]
        ok = bool(valid[k])
        colour, ls = ELBOW_STYLE[k + 1]
        if np.all(np.isfinite(qk)):
            arm = draw_robot_top(robot, *qk, ax=ax, color=colour, alpha=0.6)
            for a in arm:
                if isinstance(a, Polygon):
                    a.set_linestyle(ls)
                    if not ok:      # faint, hatched in the "went wrong" colour
                        a.set_alpha(None)
                        a.set_facecolor(to_rgba(colour, 0.2))
                        a.set_edgecolor(WARN)
                        a.set_hatch("xx")
            artists += arm
            # rounded to 1e-9° first: the two solutions' θ2 = ±78.75° must not print as +78.7° and -78.8°
            t2 = f"{round(math.degrees(qk[1]), 9):+.1f}°"
        else:
            t2 = "n/a"
        (tp,) = ax.plot([p[0]], [p[1]], "+", color="k", ms=16, mew=2, zorder=12)
        artists.append(tp)
        title = f"solution {k + 1} (θ2 = {t2})"
        if not ok:
            title += f" — {IKReason(int(reason[k])).label}"
        t = ax.set_title(title, color="k")
        if not ok:
            t.set_bbox(dict(boxstyle="round,pad=0.25", facecolor=region_colour(WARN, 0.35),
                            edgecolor=WARN))
        artists.append(t)
        ax.set_xlim(-R, R)
        ax.set_ylim(-R, R)
        ax.set_aspect("equal")
        ax.set_xlabel("x0 (m)")
        ax.set_ylabel("y0 (m)")
    return artists
