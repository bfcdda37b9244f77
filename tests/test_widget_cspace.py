"""The configuration-space widget (scara_lib.widgets.cspace) and the slices "where d matters"
(scara_lib.plotting.real_arm.draw_cspace_slices), without a browser."""
import base64
import io

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from scara_lib import load_robot, load_scene  # noqa: E402
from scara_lib._checks import InputError  # noqa: E402
from scara_lib.collision.clearance import cspace_slice  # noqa: E402
from scara_lib.plotting.real_arm import cspace_critical_d, cspace_slice_ds, draw_cspace_slices  # noqa: E402
from scara_lib.widgets.cspace import cspace_widget  # noqa: E402

NAME = "fig15_elbow_change"


@pytest.fixture(scope="module")
def fig15_scene():
    scene = load_scene(NAME)
    return load_robot(scene.robot), scene


@pytest.fixture(scope="module")
def path(fig15_scene):
    """A made-up joint path: from the start, d down to 0.2 m, then θ1 on (no planner needed)."""
    _, scene = fig15_scene
    t1, t2, d = scene.start
    return np.array([[t1, t2, d], [t1, t2, 0.2], [t1 + 0.5, t2, 0.2]])


def test_the_slider_redraws_the_slice_at_its_d(fig15_scene, path):
    robot, scene = fig15_scene
    w = cspace_widget(scene=NAME, paths={"made up": path})
    s = w.sliders["d"]
    assert (s.min, s.max, s.value) == (*robot.d_limits, scene.start[2])
    seen = []
    for d in (scene.start[2], 0.2, 0.03):
        s.value = d
        own = cspace_slice(robot, scene.obstacles, d, n1=91, n2=91)       # the test's own call
        assert w.last_slice.d == pytest.approx(d)
        # the image drawn is opaque exactly on the C-obstacles of the slice at d (θ2 up, θ1 across)
        assert w.last_image.shape == (91, 91, 4)
        assert np.array_equal(w.last_image[..., 3] > 0, own.obstacle.T)
        stream, image = w.output.outputs
        assert stream["text"].startswith(f"d = {d:.3f} m (end effector at z = {float(robot.z_of_d(d)):.3f} m): "
                                         f"{100 * own.obstacle.mean():.1f} % of the (θ1, θ2) plane")
        at = int(np.count_nonzero(np.abs(path[:, 2] - d) <= 0.005))
        assert stream["text"].rstrip().endswith(f"made up: {at} of 3 waypoints within 5 mm of this d")
        png = Image.open(io.BytesIO(base64.b64decode(image["data"]["image/png"])))
        assert png.size[0] >= 600
        seen.append(own.obstacle)
    # d matters here: the three slices differ
    assert not np.array_equal(seen[0], seen[1]) and not np.array_equal(seen[1], seen[2])
    assert plt.get_fignums() == []


def test_the_planners_path_is_drawn(fig15_scene):
    robot, scene = fig15_scene
    from scara_lib.planners.metric import plan_metric
    w = cspace_widget(robot, load_scene(NAME), planner="A* (26 neighbours)")
    assert list(w.paths) == ["A* (26 neighbours)"]
    assert np.array_equal(w.paths["A* (26 neighbours)"], plan_metric(robot, scene).joints)
    assert "A* (26 neighbours): " in w.last_text
    assert list(cspace_widget(scene=NAME, planner=None).paths) == []


@pytest.mark.parametrize("kwargs, match", [
    (dict(planner="flood fill of my own"), "planner must be one of"),
    (dict(d=0.5), r"d must be within the robot's stroke \[0, 0.3\] m, got 0.5"),
    (dict(step=0.0), "step must be positive"),
    (dict(n1=1), "n1 must be an integer from 2 to 2001, got 1"),
    (dict(n2=2.5), "n2 must be an integer, got 2.5"),     # a wrong value, not a wrong kind: a ValueError
    (dict(robot="cobra600"), "robot must be a Scara"),
    (dict(scene=42), "scene must be a Scene"),
    (dict(paths=[[0.0, 1.0, 0.1]]), "paths must be a dict"),
    (dict(paths={"mine": [0.0, 1.0, 0.1]}), r"paths\['mine'\] must have shape \(N, 3\)"),
])
def test_bad_input_is_refused(kwargs, match):
    with pytest.raises(ValueError if "n2" in kwargs else InputError, match=match):
        cspace_widget(**{"scene": NAME, "planner": None, **kwargs})


def test_an_unknown_scene_name_is_an_error():
    with pytest.raises(ValueError):
        cspace_widget(scene="no_such_scene", planner=None)


def test_critical_d_are_where_the_quill_passes_the_box_tops(fig15_scene):
    robot, scene = fig15_scene
    # by hand, from data/scenes/fig15_elbow_change.json and the teaching SCARA: the end effector is at
    # z = 0.4 - d, the quill's capsule (radius 15 mm) starts at the end effector; the tops of
    # block A (0.25 m) and block B (0.30 m) are passed at d = 0.4 - 0.015 - top; post C and the blue
    # post are taller than the quill's lowest point ever gets (0.085 m at d = 0.3)
    assert cspace_critical_d(robot, scene.obstacles) == pytest.approx([0.085, 0.135])
    # on both sides of each, the slices differ; the start (d = 0.1) and goal (z = 0.2: d = 0.2) are chosen
    for d in (0.085, 0.135):
        a = cspace_slice(robot, scene, d - 0.01, n1=61, n2=61).obstacle
        b = cspace_slice(robot, scene, d + 0.01, n1=61, n2=61).obstacle
        assert b.sum() > a.sum()                 # deeper: the quill meets one more box
    assert cspace_slice_ds(robot, scene) == [(pytest.approx(0.0425), ""), (0.1, "start"), (pytest.approx(0.2), "goal")]


def test_slices_side_by_side(fig15_scene, path):
    robot, scene = fig15_scene
    arts = draw_cspace_slices(robot, scene, paths={"made up": path}, n1=31, n2=31)
    fig = plt.gcf()
    assert len(fig.axes) == 3
    titles = [ax.get_title() for ax in fig.axes]
    assert titles[0].startswith("d = 0.043 m: quill down to z = 0.34 m")
    assert titles[1].startswith("d = 0.100 m (start): quill down to z = 0.28 m\nbelow the top of block B, post C")
    assert titles[2].startswith("d = 0.200 m (goal): quill down to z = 0.18 m\nbelow the top of block A, block B")
    for ax, d in zip(fig.axes, (0.0425, 0.1, 0.2)):
        own = cspace_slice(robot, scene, d, n1=31, n2=31)
        assert np.array_equal(ax.images[0].get_array()[..., 3] > 0, own.obstacle.T)
    (legend,) = fig.legends
    assert legend in arts
    labels = [t.get_text() for t in legend.get_texts()]
    assert "C-obstacle (at the slice's d)" in labels and "made up" in labels
    # given ds, one axes each; a mismatch is an error
    _, axes = plt.subplots(1, 2)
    draw_cspace_slices(robot, scene, [0.0, 0.3], axes=axes, n1=11, n2=11)
    assert [ax.get_title().split(":")[0] for ax in axes] == ["d = 0.000 m", "d = 0.300 m"]
    with pytest.raises(ValueError, match="one axes per d"):
        draw_cspace_slices(robot, scene, [0.1], axes=axes, n1=11, n2=11)
