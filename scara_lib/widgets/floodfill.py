"""Flood-fill widgets: replay a fill iteration by iteration, try robots and references.

Only wiring: the planning is :func:`scara_lib.floodfill.flood_fill`, the drawing
:mod:`scara_lib.plotting.grids`.  Each callback prints one checkable line such as
``iteration k = 2: 7 cells reached, frontier 3``.
"""
from __future__ import annotations

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np

from ..floodfill import WallMaze, flood_fill
from ..plotting.grids import draw_footprint, draw_matrix
from ..worlds import FOOTPRINTS, list_worlds, load_world, place_robot
from ._output import guarded, show_in, wire

__all__ = ["iteration_line", "iteration_slider", "footprint_explorer"]


def iteration_line(result, k: int) -> str:
    """The checkable line for iteration ``k`` of a :class:`FloodFillResult`."""
    k = min(max(int(k), 0), result.n_steps)
    line = (f"iteration k = {k}: {result.n_reached_after(k)} cells reached, "
            f"frontier {len(result.frontiers[k])}")
    if result.reached and k == result.iterations:
        line += "; destination reached"
    return line


def _draw_state(result, k, *, walls=None, ax=None, show_robot=True, title=None):
    """Draw the matrix after ``k`` iterations, the robot on the newest cell, and the
    backtracked path once the destination has been reached."""
    done = result.reached and k >= result.iterations
    out = draw_matrix(result.values_after(k), ax=ax, walls=walls,
                      path=result.path if done else None, vmax=max(result.n_steps, 1),
                      title=title)
    if show_robot and len(result.footprint) > 1:
        draw_footprint(result.footprint, result.reference, ax=out["image"].axes, color="black")
    return out


def iteration_slider(world, *, reference=None, connectivity=1, figsize=None, description="k"):
    """An IntSlider that replays a flood fill, one iteration per step.

    Parameters
    ----------
    world : ndarray of int (2-D) or WallMaze
        A matrix in the paper's encoding, or a wall maze.
    reference, connectivity
        Passed to :func:`~scara_lib.floodfill.flood_fill` (matrices only).
    figsize : (float, float), optional

    Returns
    -------
    ipywidgets.VBox
        The slider and an ``Output``; the callback prints :func:`iteration_line` and
        draws :func:`~scara_lib.plotting.grids.draw_matrix`.  ``.result`` holds the fill.
    """
    if isinstance(world, WallMaze):
        result = world.flood_fill()
        walls = (world.walls_h, world.walls_v)
    else:
        result = flood_fill(world, reference=reference, connectivity=connectivity)
        walls = None
    slider = widgets.IntSlider(value=0, min=0, max=result.n_steps, step=1,
                               description=description, continuous_update=False)

    out = widgets.Output()

    @guarded(out)
    def show(_change=None):
        k = slider.value
        fig, ax = plt.subplots(figsize=figsize)
        _draw_state(result, k, walls=walls, ax=ax)
        show_in(out, iteration_line(result, k), fig)

    box = widgets.VBox([slider, out])
    return wire(box, {"k": slider}, out, show, result=result)


def footprint_explorer(worlds=None, footprints=None, *, figsize=(5.5, 6.0)):
    """Choose a world, a robot footprint, its reference cell and the iteration.

    The robot's corner is kept where the world's own robot starts (the top-left of its
    -2 cells); the reference is any cell of the new robot.

    Parameters
    ----------
    worlds : list of str, optional
        Names in ``data/worlds/`` (2-D ones; default all 2-D worlds).
    footprints : dict, optional
        Name -> boolean mask (default :data:`scara_lib.worlds.FOOTPRINTS`).  The explorer
        opens on the "2x2 square" (the paper's robot) when there is one, else on the first.

    Returns
    -------
    ipywidgets.VBox

    Raises
    ------
    ValueError
        If ``worlds`` or ``footprints`` is empty.
    """
    if worlds is None:
        names = [n for n in list_worlds() if load_world(n).ndim == 2]
        worlds = sorted(names, key=lambda n: n != "paper_fig13")  # the paper's world first
    footprints = FOOTPRINTS if footprints is None else footprints
    if len(worlds) == 0:
        raise ValueError("footprint_explorer needs at least one world")
    if len(footprints) == 0:
        raise ValueError("footprint_explorer needs at least one footprint")
    first = "2x2 square" if "2x2 square" in footprints else next(iter(footprints))
    w_dd = widgets.Dropdown(options=list(worlds), description="world")
    f_dd = widgets.Dropdown(options=list(footprints), description="footprint", value=first)
    r_dd = widgets.Dropdown(options=[], description="reference")
    k_sl = widgets.IntSlider(value=0, min=0, max=1, description="k", continuous_update=False)
    out = widgets.Output()
    state = {}

    @guarded(out)
    def rebuild_world(*_):
        base = load_world(w_dd.value)
        anchor = tuple(int(x) for x in np.argwhere(base == -2).min(axis=0))
        try:
            world = place_robot(base, footprints[f_dd.value], anchor)
            state["error"] = None
        except ValueError as e:
            world, state["error"] = base, str(e)
        state["world"] = world
        state["cells"] = [tuple(int(x) for x in c) for c in np.argwhere(world == -2)]
        state["building"] = True  # one refill below, not one per trait change
        r_dd.options = [(str(c), i) for i, c in enumerate(state["cells"])]
        r_dd.value = 0
        state["building"] = False
        refill()

    @guarded(out)
    def refill(*_):
        if state.get("building"):
            return
        state["result"] = flood_fill(state["world"], reference=state["cells"][r_dd.value])
        k_sl.max = max(state["result"].n_steps, 1)
        k_sl.value = min(k_sl.value, k_sl.max)
        redraw()

    @guarded(out)
    def redraw(*_):
        res = state["result"]
        lines = []
        if state["error"]:
            lines.append(f"robot does not fit: {state['error']}; using the world's own robot")
        fp = "point" if len(res.footprint) == 1 else f"{len(res.footprint)} cells"
        outcome = (f"destination reached after {res.iterations} iterations" if res.reached
                   else f"destination unreachable ({res.n_reached} cells reached)")
        lines.append(f"{w_dd.value}, {f_dd.value} ({fp}), reference {res.reference}: {outcome}")
        lines.append(iteration_line(res, k_sl.value))
        fig, ax = plt.subplots(figsize=figsize)
        _draw_state(res, k_sl.value, ax=ax)
        show_in(out, "\n".join(lines), fig)

    w_dd.observe(rebuild_world, names="value")
    f_dd.observe(rebuild_world, names="value")
    r_dd.observe(refill, names="value")
    k_sl.observe(redraw, names="value")
    rebuild_world()
    return widgets.VBox([widgets.HBox([w_dd, f_dd]), widgets.HBox([r_dd, k_sl]), out])
