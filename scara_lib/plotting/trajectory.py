"""Drawings of timed motions (notebook 07): joint speeds against time, and the tool's path seen from above.

Every function takes ``ax=None`` (new axes are made when omitted), only draws
what :mod:`scara_lib.timing` computed, and returns the list of artists it added.

Functions
---------
draw_joint_speeds   each joint's speed as a percentage of its limit, against time
draw_tool_paths     the tool's path (x, y) of joint paths executed straight in joint space
draw_manipulability the manipulability |det J| / (a·c) along timed motions, against time
"""
from __future__ import annotations

import numpy as np

from .axes import axes_2d
from .robot import draw_boxes_top
from .. import _checks
from .._checks import InputError

__all__ = ["draw_joint_speeds", "draw_tool_paths", "draw_manipulability"]

_JOINT_NAMES = ("θ1", "θ2", "d")
_JOINT_COLOURS = ("#0072B2", "#D55E00", "#009E73")     # Okabe-Ito blue, vermillion, green


def draw_joint_speeds(path, *, ax=None, label: str = "", linestyle: str = "-", samples: int = 2000):
    """Each joint's speed ``|q̇_j(t)| / v_max,j`` in percent against time.

    Parameters
    ----------
    path : TimedPath or BlendedPath
        Anything with ``sample(t)``, ``cycle_time`` and ``velocity_limits``.
    ax : Axes, optional
    label : str
        Prefix of the legend entries (e.g. ``"rest-to-rest"``).
    linestyle : str
        To tell two paths apart on one axes (e.g. ``"--"`` for the second).
    samples : int
        Times sampled over the motion.

    Returns
    -------
    list of Line2D
    """
    samples = _checks.integer(samples, "samples", positive=True)
    ax = axes_2d(ax, figsize=(7.5, 3.2))
    t = np.linspace(0.0, float(path.cycle_time), samples)
    _, qd, _ = path.sample(t)
    v = np.asarray(path.velocity_limits, dtype=float)
    lines = []
    for j in range(3):
        (ln,) = ax.plot(t, 100 * np.abs(qd[:, j]) / v[j], color=_JOINT_COLOURS[j], ls=linestyle, lw=1.4,
                        label=f"{label} {_JOINT_NAMES[j]}".strip())
        lines.append(ln)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("speed (% of the joint's limit)")
    ax.set_ylim(0, 105)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2, loc="best")
    return lines


def draw_tool_paths(robot, paths, *, ax=None, labels=None, scene=None, samples: int = 40):
    """The tool's (x, y) along joint paths executed straight in joint space between their rows.

    Parameters
    ----------
    robot : Scara
    paths : sequence of (N, 3) array_like
        Joint paths (e.g. ``[[q_a, q_b], cartesian_line(robot, q_a, q_b)]``).
    labels : sequence of str, optional
    scene : Scene, optional
        Its boxes are drawn from above (:func:`scara_lib.plotting.robot.draw_boxes_top`).
    samples : int
        Samples per row-to-row step.

    Returns
    -------
    list of artists
    """
    # checked before drawing: a bad argument names itself instead of failing inside numpy
    paths = [_checks.joints(q, f"paths[{i}]") for i, q in enumerate(paths)]
    if not paths:
        raise InputError("draw_tool_paths: paths is empty; give at least one joint path")
    labels = list(labels) if labels is not None else [f"path {i}" for i in range(len(paths))]
    if len(labels) != len(paths):
        raise InputError(f"draw_tool_paths: {len(paths)} paths but {len(labels)} labels")
    samples = _checks.integer(samples, "samples", positive=True)
    ax = axes_2d(ax)
    artists = []
    if scene is not None:
        artists += draw_boxes_top(scene.obstacles, ax=ax, labels=True)
    styles = ("-", "--", ":", "-.")
    colours = ("#CC79A7", "#0072B2", "#E69F00", "#009E73")
    for i, q in enumerate(paths):
        s = np.arange(samples + 1) / samples
        dense = (q[:-1, None, :] + s[None, :, None] * np.diff(q, axis=0)[:, None, :]).reshape(-1, 3) \
            if len(q) > 1 else q
        p = robot.fk(dense[:, 0], dense[:, 1], dense[:, 2])
        (ln,) = ax.plot(p[:, 0], p[:, 1], color=colours[i % 4], ls=styles[i % 4], lw=2.0, label=labels[i])
        artists.append(ln)
    ends = robot.fk(*np.asarray(paths[0], dtype=float)[[0, -1]].T)
    artists.append(ax.scatter(ends[:1, 0], ends[:1, 1], s=40, color="k", zorder=5, label="start"))
    artists.append(ax.scatter(ends[1:, 0], ends[1:, 1], s=120, marker="*", color="#F0E442", edgecolor="k",
                              zorder=5, label="end"))
    ax.set_aspect("equal")
    ax.set_xlabel("x0 (m)")
    ax.set_ylabel("y0 (m)")
    ax.grid(alpha=0.3)
    artists.append(ax.legend(fontsize=8, loc="best"))
    return artists


def draw_manipulability(robot, paths, *, ax=None, labels=None, styles=None, samples: int = 2000):
    """The manipulability along timed motions, ``|det J| / (a·c) = |sin θ2|``, against time.

    :meth:`Scara.manipulability` of the configurations the arm passes through, divided by
    its largest value a·c (θ2 = ±90°): 1 where the end effector moves most freely, 0 at the
    stretched arm θ2 = 0, where every elbow change passes (notebook 03, section 8).

    Parameters
    ----------
    robot : Scara
    paths : sequence of TimedPath or BlendedPath
        Anything with ``sample(t)`` and ``cycle_time``.
    ax : Axes, optional
    labels : sequence of str, optional
        One legend entry per path.
    styles : sequence of dict, optional
        Keyword arguments of ``ax.plot`` per path (colour, line style).
    samples : int
        Times sampled over each motion.

    Returns
    -------
    list of Line2D
        One line per path.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from scara_lib import load_robot, time_parameterize
    >>> robot = load_robot("cobra600")
    >>> timed = time_parameterize(robot, [[0.0, 1.5, 0.1], [0.5, -1.5, 0.1]])
    >>> (line,) = draw_manipulability(robot, [timed])
    >>> bool(line.get_ydata().min() < 0.01)     # θ2 passes 0: the stretched arm
    True
    >>> import matplotlib.pyplot as plt
    >>> plt.close(line.figure)
    """
    samples = _checks.integer(samples, "samples", positive=True)
    ax = axes_2d(ax, figsize=(7.5, 3.2))
    paths = list(paths)
    labels = list(labels) if labels is not None else [None] * len(paths)
    styles = list(styles) if styles is not None else [{} for _ in paths]
    if len(labels) != len(paths) or len(styles) != len(paths):
        raise InputError(f"draw_manipulability: {len(paths)} paths but {len(labels)} labels and "
                         f"{len(styles)} styles; give one of each per path")
    peak = float(robot.a) * float(robot.c)
    lines = []
    for path, label, style in zip(paths, labels, styles):
        t = np.linspace(0.0, float(path.cycle_time), int(samples))
        q, _, _ = path.sample(t)
        w = robot.manipulability(q[:, 0], q[:, 1], q[:, 2]) / peak
        (ln,) = ax.plot(t, w, label=label, **{"lw": 1.5, **style})
        lines.append(ln)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("manipulability |det J| / (a·c)")
    ax.set_ylim(0, 1.05)
    ax.grid(alpha=0.3)
    if any(label for label in labels):
        ax.legend(fontsize=8, loc="best")
    return lines
