"""The configuration-space widget (``scara_lib.widgets.cspace.cspace_widget``), driven in JupyterLab
by headless Chromium.

No course notebook holds its cell yet, so the test writes its own small notebook (like
``test_infrastructure_slider_renders_and_updates``): one cell that opens the widget as a
student's cell would.  The stroke slider ``d (m)`` is moved with the keyboard and by typing
into its readout; each time the printed line must be the one formatted here from the test's
own :func:`scara_lib.collision.clearance.cspace_slice` at that d, and the picture must change.
"""
from __future__ import annotations

import math

import nbformat
import numpy as np
import pytest

import jlab_driver as jd
from conftest import record_screenshot

pytestmark = pytest.mark.browser

NAME = "_widgets_cspace.ipynb"
SCENE = "fig15_elbow_change"
CELL = ("# NBVAL_IGNORE_OUTPUT\n"
        "from scara_lib.widgets.cspace import cspace_widget\n"
        f"cspace_widget(scene={SCENE!r}, planner=None)")


def _line(robot, scene, d):
    """The widget's line at stroke ``d``, formatted here from the test's own slice."""
    from scara_lib.collision.clearance import cspace_slice
    cs = cspace_slice(robot, scene.obstacles, d, n1=91, n2=91)
    z = robot.b - robot.e - d                                    # eq. 8
    return (f"d = {d:.3f} m (end effector at z = {z:.3f} m): "
            f"{100 * np.count_nonzero(cs.clearance < 0) / cs.clearance.size:.1f} % of the (θ1, θ2) plane "
            "in a C-obstacle")


def test_cspace_widget_moves_d(page, lab_server, screenshot_dir):
    from scara_lib import load_robot, load_scene
    scene = load_scene(SCENE)
    robot = load_robot(scene.robot)

    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = [nbformat.v4.new_code_cell(CELL)]
    nbformat.write(nb, lab_server.root / NAME)
    jd.run_notebook(page, lab_server, NAME)

    s = jd.slider(page, "d (m)")
    cell = jd.cell_of(page, s)
    seen = set()

    def shows(d):
        want = _line(robot, scene, d)

        def check():
            text = jd.output_text(cell).strip()
            ok = text == want and jd.readout(s) == f"{d:.3f}" and jd.output_images(cell) == 1
            return ok, f"wanted {want!r} at readout {d:.3f}; readout {jd.readout(s)!r}, text {text!r}, " \
                       f"mimes {jd.output_mimes(cell)}"
        jd.wait_until(check, f"the line for d = {d:.3f} m and one picture")
        seen.add(jd.image_srcs(cell)[0])

    d0 = scene.start[2]
    shows(d0)                                        # as it opens: the start's stroke
    jd.press(s, "ArrowRight")                        # one step of 5 mm
    shows(d0 + 0.005)
    jd.type_value(s, 0.2)                            # the goal's stroke: the quill below two more box tops
    shows(0.2)
    jd.press(s, "Home")                              # the quill all the way up
    shows(robot.d_limits[0])
    assert len(seen) == 4, f"{len(seen)} distinct pictures for 4 strokes"
    assert not math.isclose(d0, 0.2)

    shot = screenshot_dir / "cspace_widget.png"
    jd.screenshot(page, shot)
    record_screenshot(NAME, shot)
    jd.assert_no_errors(page)
    n = jd.log_console_count(page)
    assert not n, f"{n} kernel output(s) reached no cell:\n{jd.log_console_text(page)[:4000]}"
