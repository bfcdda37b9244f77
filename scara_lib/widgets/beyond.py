"""The comparison widget of notebook 07: pick a scene and a planner, see its path and its numbers.

It only wires the planners (:func:`scara_lib.plan`, :func:`scara_lib.cspace.plan_joint_space`,
:func:`scara_lib.search.plan_metric`) to :func:`scara_lib.plotting.draw_path_top`; no planning
or drawing code lives here.  :data:`PLANNERS` holds the calls notebook 07 compares (the same
labels as ``tests/benchmarks/bench_scaling.py``), :func:`plan_numbers` the numbers of its table.

The widget returned is an ``ipywidgets.VBox`` with ``sliders`` (dict name -> control: the
``scene`` and ``planner`` dropdowns), ``output``, ``last_text`` (the line of the last redraw),
``last_result`` (the last result, None after an error) and ``refresh()``.
"""
from __future__ import annotations

import math
from types import SimpleNamespace

import ipywidgets as W
import matplotlib.pyplot as plt
import numpy as np

from ..cspace import plan_joint_space
from ..data import load_robot, load_scene
from ..kinematics import solution_of
from ..planner import plan
from ..plotting.planner import draw_path_top
from ..search import plan_metric
from ..smoothing import joint_travel
from ._output import guarded, show_in, wire
from .teach import _SLIDER

_DROPDOWN = {k: v for k, v in _SLIDER.items() if k != "continuous_update"}   # a Dropdown has no such trait

__all__ = ["PLANNERS", "BEYOND_SCENES", "JOINT_GOAL_TOLERANCE", "plan_numbers", "beyond_text", "as_drawable",
           "sampled_motion", "beyond_widget"]

#: the goal set's radius of the joint-space planner in every comparison (metres): the same for all scenes
JOINT_GOAL_TOLERANCE = 0.02

#: label -> ``fn(robot, scene)``: the planners notebook 07 compares, each at the scene's own cell size
PLANNERS = {
    "paper dual grid": lambda robot, scene: plan(robot, scene),
    "safe dual grid": lambda robot, scene: plan(robot, scene, safe=True),
    "joint space (paper)": lambda robot, scene: plan_joint_space(robot, scene, goal_tolerance=JOINT_GOAL_TOLERANCE),
    "joint space (safe)": lambda robot, scene: plan_joint_space(robot, scene, safe=True,
                                                                goal_tolerance=JOINT_GOAL_TOLERANCE),
    "A* (26-conn.)": lambda robot, scene: plan_metric(robot, scene),
    "Dijkstra (26-conn.)": lambda robot, scene: plan_metric(robot, scene, method="dijkstra"),
    "A* safe (6-conn.)": lambda robot, scene: plan_metric(robot, scene, safe=True, connectivity=6),
}

#: the scenes the widget offers (bundled scene names)
BEYOND_SCENES = ("fig08_environment", "fig15_elbow_change", "cobra600_elbow_ring", "fig14_path_a", "fig14_path_b")


def plan_numbers(result) -> dict:
    """The numbers of notebook 07's table for a result of any of the :data:`PLANNERS`.

    Returns
    -------
    dict
        ``reached`` (bool), ``length`` (end-effector metres through the waypoints),
        ``travel`` ((3,) ndarray: Σ|Δθ1| rad, Σ|Δθ2| rad, Σ|Δd| m), ``switches``,
        ``clearance`` (metres, certified on the real arm; NaN when not reached) and
        ``expanded`` (states the search expanded: every state a fill reached, the
        states a heap search popped).
    """
    expanded = getattr(result, "n_expanded", None)
    if expanded is None:
        expanded = result.n_reached             # a flood fill expands every state it reaches
    reached = bool(result.reached)
    return {"reached": reached, "length": float(result.path_length) if reached else math.nan,
            "travel": joint_travel(result.joints) if reached else np.full(3, math.nan),
            "switches": int(result.switches) if reached else 0,
            "clearance": float(result.clearance) if reached else math.nan, "expanded": int(expanded)}


def beyond_text(name: str, result) -> str:
    """One line, e.g. ``A* (26-conn.): path length 0.642 m, joint travel 51.3°, 40.0°, 0.000 m, 0 elbow
    switches, clearance +42.0 mm, 1373 states expanded`` or ``<name>: goal not reached: <reason>``."""
    n = plan_numbers(result)
    if not n["reached"]:
        return f"{name}: goal not reached: {result.reason} ({n['expanded']} states expanded)"
    t = n["travel"]
    return (f"{name}: path length {n['length']:.3f} m, joint travel {math.degrees(t[0]):.1f}°, "
            f"{math.degrees(t[1]):.1f}°, {t[2]:.3f} m, {n['switches']} elbow "
            f"switch{'' if n['switches'] == 1 else 'es'}, clearance {1000 * n['clearance']:+.1f} mm, "
            f"{n['expanded']} states expanded")


def as_drawable(result):
    """What :func:`~scara_lib.plotting.draw_path_top` and ``draw_path_3d`` draw, for any planner's result.

    A :class:`~scara_lib.planner.PlanResult` or a ``MetricPlanResult`` is returned as it is.  A
    :class:`~scara_lib.cspace.JointPlanResult` has no cells and no crossover band: it is given
    ``cells`` whose last column is the elbow of each waypoint (:func:`scara_lib.solution_of`; the
    cell columns are -1, not used by the drawings) and an empty band.
    """
    if hasattr(result, "cells"):
        return result
    T = solution_of(np.asarray(result.joints)[:, 1]).astype(np.int64) if len(result.joints) else np.zeros(0, int)
    cells = np.full((len(T), 4), -1, dtype=np.int64)
    cells[:, 3] = T
    return SimpleNamespace(cells=cells, joints=result.joints, points=result.points, grid=result.grid,
                           workspace=result.workspace, switches=result.switches, reached=result.reached,
                           cross=np.zeros(result.grid.shape[:2], dtype=bool))


def sampled_motion(robot, timed, like, *, n: int = 30):
    """The timed motion at ``n`` evenly spaced instants, drawable like a plan (for ``animate_path``).

    Parameters
    ----------
    robot : Scara
    timed : TimedPath
        From :func:`scara_lib.time_parameterize`.
    like : result
        The plan the motion belongs to (its ``grid`` and ``workspace`` are used).
    n : int
        Instants from 0 to ``timed.cycle_time`` (>= 2).

    Returns
    -------
    SimpleNamespace
        ``times`` (n,) seconds, ``joints`` (n, 3) from :meth:`TimedPath.sample`, ``points``
        (their FK), ``cells`` (the elbow in the last column, :func:`as_drawable`), ``grid``,
        ``workspace``, ``switches``, ``reached`` and an empty ``cross``.
    """
    t = np.linspace(0.0, timed.cycle_time, int(n))
    q = timed.sample(t)[0]
    cells = np.full((len(t), 4), -1, dtype=np.int64)
    cells[:, 3] = solution_of(q[:, 1]).astype(np.int64)
    return SimpleNamespace(times=t, joints=q, points=robot.fk(*q.T), cells=cells, grid=like.grid,
                           workspace=like.workspace, switches=int(np.count_nonzero(np.diff(cells[:, 3]))),
                           reached=True, cross=np.zeros(like.grid.shape[:2], dtype=bool))


def beyond_widget(*, scenes=BEYOND_SCENES, planners=None, scene="fig15_elbow_change", planner="A* (26-conn.)"):
    """Scene and planner → the path from above and its numbers.

    Controls: ``scene`` (a dropdown of bundled scene names) and ``planner`` (a dropdown
    of the labels of :data:`PLANNERS`).  Each change plans the scene (with its own
    robot and cell size), prints :func:`beyond_text` and draws the path from above with
    the arm at the start and at the goal.  A ``ValueError`` of a planner prints
    ``error: <message>``.
    """
    planners = dict(PLANNERS if planners is None else planners)
    sliders = {
        "scene": W.Dropdown(options=list(scenes), value=scene, description="scene", **_DROPDOWN),
        "planner": W.Dropdown(options=list(planners), value=planner, description="planner", **_DROPDOWN),
    }
    out = W.Output()
    box = W.VBox(list(sliders.values()) + [out])

    @guarded(out)
    def refresh(_change=None):
        sc = load_scene(sliders["scene"].value)
        robot = load_robot(sc.robot)
        name = sliders["planner"].value
        try:
            res = planners[name](robot, sc)
        except ValueError as exc:
            box.last_text, box.last_result = f"error: {exc}", None
            show_in(out, box.last_text)
            return
        text = beyond_text(name, res)
        fig, ax = plt.subplots(figsize=(6.2, 5.6))
        drawn = as_drawable(res)
        # the band is drawn per stack; draw_path_top cannot draw the (F, C, H) crossings of safe mode
        draw_path_top(drawn, ax=ax, obstacles=sc.obstacles, robot=robot, show_cross=np.ndim(drawn.cross) == 2)
        ax.set_title(f"{sc.name}: {name}", fontsize=10)
        fig.tight_layout()
        box.last_text, box.last_result = text, res
        show_in(out, text, fig)

    return wire(box, sliders, out, refresh, last_result=None)
