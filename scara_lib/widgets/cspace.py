"""The configuration-space widget (notebook 07): move the quill stroke d, see the (θ1, θ2) plane change.

It only wires :func:`scara_lib.collision.clearance.cspace_slice` (the exact clearance of a
grid of configurations at one d) to :func:`scara_lib.plotting.real_arm.draw_cspace`; no
planning or drawing code lives here.  A planner of :data:`scara_lib.widgets.beyond.PLANNERS`
is run once, when the widget opens, and its path is drawn in every slice.

The widget returned is an ``ipywidgets.VBox`` with ``sliders`` (dict name -> control: the
``d`` slider), ``output``, ``last_text`` (the line of the last redraw), ``last_slice`` (the
:class:`~scara_lib.collision.CSpaceSlice` drawn last), ``last_image`` (the RGBA array of the
C-obstacle image drawn last, (n2, n1, 4): opaque exactly where ``last_slice.obstacle.T``),
``paths`` (label -> joints (N, 3)) and ``refresh()``.
"""
from __future__ import annotations

import ipywidgets as W
import matplotlib.pyplot as plt
import numpy as np

from .. import _checks
from ..collision.clearance import cspace_slice
from ..data import load_robot, load_scene
from ..kinematics import as_robot
from ..plotting.real_arm import draw_cspace
from ._output import SLIDER_STYLE, guarded, show_in, wire
from .beyond import PLANNERS

__all__ = ["CSPACE_GRID", "cspace_text", "cspace_widget"]

#: grid points along θ1 and θ2 of each slice: 91 × 91 configurations, one redraw in about 0.1 s
CSPACE_GRID = 91


def cspace_text(robot, cs, paths=None, *, near_d=0.005) -> str:
    """One line, e.g. ``d = 0.100 m (end effector at z = 0.300 m): 21.3 % of the (θ1, θ2) plane in a
    C-obstacle; safe dual grid: 12 of 85 waypoints within 5 mm of this d``.

    Parameters
    ----------
    robot : Scara
    cs : CSpaceSlice
    paths : dict label -> result or (N, 3) joints, optional
    near_d : float
        Metres: a waypoint counts as "at this d" within this distance.

    Examples
    --------
    >>> from scara_lib import load_robot, load_scene
    >>> from scara_lib.collision.clearance import cspace_slice
    >>> scene = load_scene("fig15_elbow_change")
    >>> robot = load_robot(scene.robot)
    >>> print(cspace_text(robot, cspace_slice(robot, scene, 0.1, n1=11, n2=11), {"start": [scene.start]}))
    ... # doctest: +NORMALIZE_WHITESPACE
    d = 0.100 m (end effector at z = 0.300 m): 9.9 % of the (θ1, θ2) plane in a C-obstacle;
    start: 1 of 1 waypoints within 5 mm of this d
    """
    text = (f"d = {cs.d:.3f} m (end effector at z = {float(robot.z_of_d(cs.d)):.3f} m): "
            f"{100 * cs.obstacle.mean():.1f} % of the (θ1, θ2) plane in a C-obstacle")
    for label, path in (paths or {}).items():
        q = np.asarray(getattr(path, "joints", path), dtype=float).reshape(-1, 3)
        at = int(np.count_nonzero(np.abs(q[:, 2] - cs.d) <= near_d))
        text += f"; {label}: {at} of {len(q)} waypoints within {1000 * near_d:g} mm of this d"
    return text


def cspace_widget(robot=None, scene="fig15_elbow_change", *, planner="safe dual grid", paths=None, d=None,
                  step=0.005, n1=CSPACE_GRID, n2=CSPACE_GRID, band_deg=10.0):
    """A slider for the stroke d → the (θ1, θ2) plane of configuration space at that d.

    The C-obstacles change with d only through the quill (link 3), the one link that
    moves up and down: a box the quill's lowest point is above does not block it.
    Each release of the slider computes :func:`~scara_lib.collision.clearance.cspace_slice`
    at the new d on an ``n1 × n2`` grid and draws it (:func:`~scara_lib.plotting.real_arm.draw_cspace`)
    with the paths, the start (black dot) and the goal (yellow star, the last waypoint of the
    first path); the waypoints whose d lies within one slider step of the slider's d are dots.

    Parameters
    ----------
    robot : Scara, optional
        Default: ``load_robot(scene.robot)``.
    scene : Scene or str
        A scene, or the name of a bundled one.
    planner : str or None
        A label of :data:`scara_lib.widgets.beyond.PLANNERS`: its plan of the scene is made
        once and drawn (None: no plan).  Ignored when ``paths`` is given.
    paths : dict label -> result or (N, 3) joints, optional
        Paths to draw instead of a planner's.
    d : float, optional
        The stroke the slider opens on, metres (default: the start's d).
    step : float
        The slider's step, metres (positive, at most the stroke).
    n1, n2 : int
        Grid points along θ1 and θ2 (2 to 2001).

    Raises
    ------
    InputError
        On a robot that is not a Scara, an unknown planner label, a d outside the stroke,
        a step that is not positive or a grid size out of range.
    """
    scene = load_scene(scene) if isinstance(scene, str) else scene
    if not hasattr(scene, "obstacles") or not hasattr(scene, "start"):
        raise _checks.InputError(f"scene must be a Scene or a bundled scene's name, got {_checks.show(scene)}")
    robot = as_robot(load_robot(scene.robot) if robot is None else robot)
    lo, hi = (float(v) for v in robot.d_limits)
    n1, n2 = _checks.integer(n1, "n1"), _checks.integer(n2, "n2")
    for name, n in (("n1", n1), ("n2", n2)):
        if not 2 <= n <= 2001:
            raise _checks.InputError(f"{name} must be an integer from 2 to 2001, got {n}")
    step = _checks.real(step, "step")
    if not 0 < step <= hi - lo:
        raise _checks.InputError(f"step must be positive and at most the stroke {hi - lo:g} m, got {step:g}")
    d = float(scene.start[2]) if d is None else _checks.real(d, "d")
    if not lo <= d <= hi:
        raise _checks.InputError(f"d must be within the robot's stroke [{lo:g}, {hi:g}] m, got {d:g}")
    if paths is None:
        if planner is None:
            paths = {}
        elif planner not in PLANNERS:
            raise _checks.InputError(f"planner must be one of {list(PLANNERS)} or None, got {planner!r}")
        else:
            res = PLANNERS[planner](robot, scene)
            paths = {planner: res} if res.reached else {}
    if not isinstance(paths, dict):
        raise _checks.InputError(f"paths must be a dict label -> result or (N, 3) joints, got {_checks.show(paths)}")
    shown = {label: _checks.joints(getattr(p, "joints", p), f"paths[{label!r}]") for label, p in paths.items()}
    goal = next((q[-1] for q in shown.values() if len(q)), None)

    sliders = {"d": W.FloatSlider(value=d, min=lo, max=hi, step=step, description="d (m)", readout_format=".3f",
                                  **SLIDER_STYLE)}
    out = W.Output()
    box = W.VBox(list(sliders.values()) + [out])

    @guarded(out)
    def refresh(_change=None):
        cs = cspace_slice(robot, scene, float(sliders["d"].value), n1=n1, n2=n2)
        text = cspace_text(robot, cs, shown, near_d=step)
        fig, ax = plt.subplots(figsize=(8.4, 5.8))
        artists = draw_cspace(cs, ax=ax, paths=shown, start=scene.start, goal=goal, band_deg=band_deg,
                              near_d=step)
        ax.set_title(f"{scene.name} ({robot.name}): the (θ1, θ2) plane at d = {cs.d:.3f} m", fontsize=10)
        fig.tight_layout()
        box.last_text, box.last_slice = text, cs
        box.last_image = np.array(artists[0].get_array())
        show_in(out, text, fig)

    return wire(box, sliders, out, refresh, last_slice=None, last_image=None, paths=shown)
