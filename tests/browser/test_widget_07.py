"""Notebook 07's widget (pick a scene and a planner), driven in JupyterLab by headless Chromium.

The notebook is opened in the session's JupyterLab (the fixtures of ``conftest.py``), run, and the
``scene`` and ``planner`` dropdowns are changed as a student would; each time the printed line must
be the one formatted here by hand from a plan made in this process, with one picture beside it.
"""
from __future__ import annotations

import math
import re

import pytest

import jlab_driver as jd
from conftest import record_screenshot

pytestmark = pytest.mark.browser

NAME = "07_beyond_the_paper.ipynb"
LINE_RE = re.compile(r"^(.+?): path length (\d+\.\d{3}) m, joint travel (-?\d+\.\d)°, (-?\d+\.\d)°, (\d+\.\d{3}) m, "
                     r"(\d+) elbow switch(?:es)?, clearance ([+-]\d+\.\d) mm, (\d+) states expanded$")


def _line(label, res):
    """The widget's line, formatted here independently of scara_lib.widgets.beyond."""
    if not res.reached:
        return None
    dq = [sum(abs(b - a) for a, b in zip(res.joints[:-1, k], res.joints[1:, k])) for k in range(3)]
    n_exp = getattr(res, "n_expanded", res.n_reached)
    sw = "switch" if res.switches == 1 else "switches"
    return (f"{label}: path length {res.path_length:.3f} m, joint travel {math.degrees(dq[0]):.1f}°, "
            f"{math.degrees(dq[1]):.1f}°, {dq[2]:.3f} m, {res.switches} elbow {sw}, "
            f"clearance {1000 * res.clearance:+.1f} mm, {n_exp} states expanded")


def test_07_widget_scene_and_planner(page, lab_server, screenshot_dir):
    from scara_lib import load_robot, load_scene, plan
    from scara_lib.cspace import plan_joint_space
    from scara_lib.search import plan_metric

    path = lab_server.root / NAME
    if not path.exists():
        pytest.skip(f"notebooks/{NAME} does not exist yet")

    def planned(scene_name, label):
        sc = load_scene(scene_name)
        rb = load_robot(sc.robot)
        calls = {"A* (26-conn.)": lambda: plan_metric(rb, sc),
                 "joint space (safe)": lambda: plan_joint_space(rb, sc, safe=True, goal_tolerance=0.02),
                 "safe dual grid": lambda: plan(rb, sc, safe=True)}
        return _line(label, calls[label]())

    steps = [("fig15_elbow_change", "A* (26-conn.)"),          # as the widget opens
             ("fig15_elbow_change", "joint space (safe)"),     # the planner changed
             ("cobra600_elbow_ring", "joint space (safe)"),    # the scene changed
             ("cobra600_elbow_ring", "safe dual grid")]
    want = {s: planned(*s) for s in steps}
    assert all(want.values()) and len(set(want.values())) == len(steps), want    # each step shows another line

    jd.open_notebook(page, lab_server, NAME)
    jd.run_all(page)
    jd.assert_no_errors(page)
    missing = jd.not_run_cells(page)
    assert not missing, f"cells that did not run: {missing}"
    cell = jd.cell_with_source(page, "beyond_widget(scene=")
    scene_dd = jd.dropdown(cell, "scene")
    planner_dd = jd.dropdown(cell, "planner")

    def shows(step):
        def check():
            text = jd.output_text(cell).strip()
            return (text == want[step] and bool(LINE_RE.match(text)) and jd.output_images(cell) == 1
                    and scene_dd.input_value() is not None), f"{text!r}; mimes {jd.output_mimes(cell)}"
        jd.wait_until(check, f"the line {want[step]!r} and one picture")

    shows(steps[0])
    for (prev_scene, prev_planner), step in zip(steps, steps[1:]):
        scene_name, label = step
        if label != prev_planner:
            planner_dd.select_option(label=label)
        if scene_name != prev_scene:
            scene_dd.select_option(label=scene_name)
        shows(step)

    shot = screenshot_dir / "07_beyond_the_paper.png"
    jd.screenshot(page, shot)
    record_screenshot(NAME, shot)
    jd.assert_no_errors(page)
    n = jd.log_console_count(page)
    assert not n, f"{n} kernel output(s) reached no cell:\n{jd.log_console_text(page)[:4000]}"
