"""Drawings of the arm (scara_lib.plotting.robot) and the teach / IK widgets."""
import copy
import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.artist import Artist  # noqa: E402
from matplotlib.legend import Legend  # noqa: E402

from scara_lib import IKReason  # noqa: E402
from scara_lib import plotting  # noqa: E402
from scara_lib.plotting import palette  # noqa: E402
from scara_lib.plotting import (draw_boxes_3d, draw_boxes_top, draw_ik_solutions,  # noqa: E402
                                draw_robot, draw_robot_top, draw_scene, draw_workspace_top)
from scara_lib.widgets import ik_widget, teach_widget  # noqa: E402


@pytest.fixture(scope="module")
def scene(fig08_scene):
    return fig08_scene


def _all_artists(artists):
    return len(artists) > 0 and all(isinstance(a, Artist) for a in artists)


def ax3d():
    return plt.figure().add_subplot(projection="3d")


# ---------------------------------------------------------------- drawings
def test_reexported():
    for name in ("draw_robot", "draw_robot_top", "draw_boxes_3d", "draw_boxes_top", "draw_scene",
                 "draw_workspace_top", "draw_ik_solutions"):
        assert getattr(plotting, name).__module__ == "scara_lib.plotting.robot"


def test_draw_robot_on_given_axes(cobra):
    ax = ax3d()
    arts = draw_robot(cobra, 0.3, 1.0, 0.05, ax=ax, color="C1", alpha=0.5, label="arm")
    assert _all_artists(arts)
    assert all(a.axes is ax for a in arts)
    # one thick line per link, widths ordered like the radii
    lines = [a for a in arts if isinstance(a, matplotlib.lines.Line2D)]
    assert len(lines) == len(cobra.links)
    assert lines[0].get_linewidth() > lines[-1].get_linewidth()
    assert lines[0].get_label() == "arm"


def test_draw_robot_link_ends_follow_link_segments(cobra):
    ax = ax3d()
    q = (0.3, -1.0, 0.1)
    arts = draw_robot(cobra, *q, ax=ax)
    segs = cobra.link_segments(*q)
    for line, name in zip(arts, ("base", "link1", "link2", "link3")):
        xs, ys, zs = line.get_data_3d()
        np.testing.assert_allclose(np.c_[xs, ys, zs], np.stack(segs[name][:2]), atol=1e-12)


def test_draw_robot_frames_and_new_axes(cobra):
    n_plain = len(draw_robot(cobra, 0.0, 0.5, 0.0))
    arts = draw_robot(cobra, 0.0, 0.5, 0.0, frames=True)
    assert arts[0].axes.name == "3d"
    added = arts[n_plain:]
    lines = [a for a in added if isinstance(a, matplotlib.lines.Line2D)]
    texts = [a.get_text() for a in added if isinstance(a, matplotlib.text.Text)]
    assert len(lines) == 4 * 3 and len(lines) + len(texts) == len(added)    # 3 axes per frame
    # every axis is named at its tip exactly once ("$x_1$"; tips that fall together share a label)
    names = sorted(n.strip() for t in texts for n in t.strip("$").replace("=", ",").split(","))
    assert names == sorted(f"{ax}_{k}" for k in range(4) for ax in "xyz")


def test_draw_robot_rejects_2d_axes(cobra):
    _, ax = plt.subplots()
    with pytest.raises(ValueError, match="3-D"):
        draw_robot(cobra, 0, 0, 0, ax=ax)


def test_draw_robot_top(cobra):
    _, ax = plt.subplots()
    arts = draw_robot_top(cobra, 0.2, 0.8, 0.0, ax=ax)
    assert _all_artists(arts) and all(a.axes is ax for a in arts)
    x, y, _ = cobra.fk(0.2, 0.8, 0.0)
    ee = arts[-1]
    np.testing.assert_allclose([ee.get_xdata()[0], ee.get_ydata()[0]], [x, y])


def test_draw_boxes(scene):
    ax = ax3d()
    boxes = copy.deepcopy(scene.obstacles)
    arts = draw_boxes_3d(scene.obstacles, ax=ax, labels=True)
    assert len(arts) == 2 * len(scene.obstacles)
    assert _all_artists(arts)
    assert scene.obstacles == boxes
    _, ax2 = plt.subplots()
    assert _all_artists(draw_boxes_top(scene.obstacles, ax=ax2))


def _z(b):
    """A box's z range, written out here (not by scara_lib's box_z_text)."""
    return "z %.2f\u2013%.2f m" % (b.lo[2], b.hi[2])


def test_box_z_text_and_the_top_views_labels(scene):
    from matplotlib.patches import Rectangle
    from matplotlib.text import Text
    from scara_lib.data import Box
    from scara_lib.plotting.robot import box_z_text
    assert box_z_text(Box((0, 0, 0.05), (1, 1, 0.1234))) == "z 0.05\u20130.12 m"
    assert box_z_text(Box((0, 0, 0.0), (1, 1, 0.3))) == "z 0.00\u20130.30 m"
    _, ax = plt.subplots()
    boxes = list(scene.obstacles) + [Box((-0.5, -0.5, 0.1), (-0.4, -0.4, 0.2))]          # one without a name
    arts = draw_boxes_top(boxes, ax=ax)
    rects = [a for a in arts if isinstance(a, Rectangle)]
    texts = [a.get_text() for a in arts if isinstance(a, Text)]
    assert len(rects) == len(boxes)
    assert texts == [f"{b.name}\n{_z(b)}" for b in scene.obstacles] + ["z 0.10\u20130.20 m"]
    assert [a.get_text() for a in draw_boxes_top(boxes, ax=ax, heights=False) if isinstance(a, Text)] == \
        [b.name for b in scene.obstacles]
    assert not [a for a in draw_boxes_top(boxes, ax=ax, labels=False) if isinstance(a, Text)]


def test_scene_top_writes_each_boxs_z_range(cobra, scene):
    from matplotlib.text import Text
    _, ax = plt.subplots()
    texts = [a.get_text() for a in plotting.draw_scene_top(cobra, scene, ax=ax) if isinstance(a, Text)]
    for b in scene.obstacles:
        assert f"{b.name}\n{_z(b)}" in texts, (b.name, texts)
    _, ax = plt.subplots()
    texts = [a.get_text() for a in plotting.draw_scene_top(cobra, scene, ax=ax, heights=False)
             if isinstance(a, Text)]
    assert sorted(texts) == sorted(b.name for b in scene.obstacles)


def test_draw_scene_equal_aspect(cobra, scene):
    ax = ax3d()
    before = copy.deepcopy(scene)
    arts = draw_scene(cobra, scene, ax=ax)
    assert _all_artists(arts)
    assert any(isinstance(a, Legend) for a in arts)
    assert scene == before
    ranges = np.array([np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())])
    aspect = ax.get_box_aspect()
    np.testing.assert_allclose(aspect / aspect[0], ranges / ranges[0], rtol=1e-6)
    lims = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])
    assert np.all((lims[:, 0] < scene.goal) & (np.array(scene.goal) < lims[:, 1]))
    assert lims[2, 0] == 0.0                         # the floor


def test_draw_scene_with_q_and_new_axes(cobra, scene):
    arts = draw_scene(cobra, scene, q=(0.0, 0.0, 0.0))
    assert arts[0].axes.name == "3d"


def test_draw_workspace_top(cobra, scene):
    _, ax = plt.subplots()
    arts = draw_workspace_top(cobra, ax=ax, scene=scene, n=101)
    assert _all_artists(arts) and ax.get_aspect() == 1.0
    img = ax.images[0].get_array()
    # the shaded area is an annulus: the centre is not reachable, a point at
    # mid-reach straight ahead is reachable with both elbows
    assert np.ma.is_masked(img[50, 50])
    inner, outer = cobra.reach()
    col = int(round(50 + 50 * (0.5 * (inner + outer)) / (1.05 * outer)))
    assert img[50, col] == 2


def test_draw_workspace_top_without_scene(paper_robot):
    arts = draw_workspace_top(paper_robot, q=(0.5, 1.0, 0.1), n=51)
    assert _all_artists(arts)


def test_draw_ik_solutions_titles(cobra):
    fig, axes = plt.subplots(1, 2)
    p = cobra.fk(0.2, 1.2, 0.05)
    arts = draw_ik_solutions(cobra, p, axes=axes)
    assert _all_artists(arts)
    t1, t2 = (ax.get_title() for ax in axes)
    assert t1 == "solution 1 (θ2 = +68.8°)"
    assert t2.startswith("solution 2 (θ2 = -68.8°)")


def test_draw_ik_solutions_invalid_in_warn_colour(cobra):
    # solution 2 of this point needs θ1 = +130°, beyond the ±105° limit
    p = cobra.fk(math.radians(50.0), math.radians(89.43), 0.1)
    q, valid, reason = cobra.ik(*p)
    assert valid[0] and not valid[1] and reason[1] == IKReason.THETA1_LIMIT
    arts = draw_ik_solutions(cobra, p)
    axes = arts[0].figure.axes
    assert axes[1].get_title().endswith("— θ1 limit")
    # the invalid solution's title sits on the palette's "what went wrong" colour (orange)
    assert matplotlib.colors.same_color(axes[1].title.get_bbox_patch().get_edgecolor(), palette.WARN)
    assert axes[0].title.get_bbox_patch() is None
    assert not axes[0].get_title().endswith("limit")


def test_draw_ik_solutions_out_of_reach(cobra):
    arts = draw_ik_solutions(cobra, (2.0, 0.0, 0.3))
    titles = [ax.get_title() for ax in arts[0].figure.axes]
    assert titles == ["solution 1 (θ2 = n/a) — out of reach", "solution 2 (θ2 = n/a) — out of reach"]


def test_point_not_mutated(cobra):
    p = np.array([0.3, 0.2, 0.3])
    draw_ik_solutions(cobra, p)
    np.testing.assert_array_equal(p, [0.3, 0.2, 0.3])


# ---------------------------------------------------------------- widgets
def _fk_line(robot, t1_deg, t2_deg, d, k):
    x, y, z = robot.fk(math.radians(t1_deg), math.radians(t2_deg), d)
    return f"end effector: x = {x:+.4f} m, y = {y:+.4f} m, z = {z:+.4f} m  (solution {k})"


def test_teach_widget_sliders(cobra, scene):
    w = teach_widget(cobra, scene)
    s1, s2, s3, out = w.children
    assert (s1.description, s2.description, s3.description) == ("θ1 (deg)", "θ2 (deg)", "d (m)")
    assert (s1.min, s1.max) == pytest.approx((-105.0, 105.0))
    assert (s2.min, s2.max) == pytest.approx((-157.5, 157.5))
    assert (s3.min, s3.max) == pytest.approx((0.0, 0.21))
    assert not any(s.continuous_update for s in (s1, s2, s3))
    assert s1.value == pytest.approx(-60.0) and s2.value == pytest.approx(70.0)
    assert w.last_text == _fk_line(cobra, -60.0, 70.0, 0.10, 1)


def test_teach_widget_prints_fk_line(cobra):
    w = teach_widget(cobra)
    w.children[0].value = 30.0
    w.children[1].value = -45.0
    w.children[2].value = 0.05
    expected = _fk_line(cobra, 30.0, -45.0, 0.05, 2)
    assert w.last_text == expected
    assert w.last_text == "end effector: x = +0.5471 m, y = +0.0913 m, z = +0.3370 m  (solution 2)"
    # the Output shows exactly the line and one PNG (set as widget state, see widgets/_output.py)
    stream, image = w.children[3].outputs
    assert stream["text"] == expected + "\n"
    assert image["data"]["image/png"].startswith("iVBOR")       # base64 of a PNG header
    assert plt.get_fignums() == []          # old figures are closed


def test_ik_widget_reasons(cobra):
    w = ik_widget(cobra)
    sx, sy, sz, out = w.children
    assert [s.description for s in (sx, sy, sz)] == ["x (m)", "y (m)", "z (m)"]
    assert w.last_text.count("— ok") == 2
    p = cobra.fk(math.radians(50.0), math.radians(89.43), 0.1)
    sz.value = float(p[2])
    sx.value = float(p[0])
    sy.value = float(p[1])
    lines = w.last_text.splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("solution 1: θ1 = +50.0") and lines[0].endswith("— ok")
    assert lines[1].startswith("solution 2: θ1 = +130.0") and lines[1].endswith("— θ1 limit")
    sx.value = sx.max
    sy.value = sy.max
    assert w.last_text.splitlines()[0].endswith("— out of reach")
    assert plt.get_fignums() == []


def test_ik_widget_d_limit(cobra):
    w = ik_widget(cobra)
    w.children[2].value = w.children[2].min          # below the stroke
    assert all(line.endswith("— d limit") for line in w.last_text.splitlines())
