"""Drawings of the workspace matrices and planned paths (scara_lib.plotting.planner),
the occupancy module, the planner / cell widgets and the paper's scenes."""
import base64
import io
import math
import re

import matplotlib
import matplotlib.text

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402
from matplotlib.artist import Artist  # noqa: E402

from scara_lib import load_robot, load_scene, plan  # noqa: E402
from scara_lib.collision import link_occupancy  # noqa: E402
from matplotlib.colors import same_color  # noqa: E402
from scara_lib.plotting import (PALETTES, animate_motion, animate_path, draw_joint_trajectory,  # noqa: E402
                                draw_matrices_fig12, draw_occupied_cells, draw_path_3d, draw_path_top,
                                label_boxes_top)
from scara_lib.literal.cells import cell_is_free  # noqa: E402
from scara_lib.widgets import cell_widget, planner_text, planner_widget  # noqa: E402

LINE = ("iterations = {n}, path length = {len:.3f} m, elbow switches = {s}, planning time = ")


def _artists(a):
    return len(a) > 0 and all(isinstance(x, Artist) for x in a)


# ---------------------------------------------------------------- drawings
def test_fig12_3d_and_layer(fig08):
    robot, scene, res = fig08
    assert _artists(draw_matrices_fig12(res))
    assert _artists(draw_matrices_fig12(res.workspace))
    fig, axes = plt.subplots(1, 2)
    h = int(res.workspace.goal_cell[2])
    arts = draw_matrices_fig12(res, layer=h, axes=axes, values=True)
    assert _artists(arts)
    assert all(a.figure is fig for a in arts)
    with pytest.raises(ValueError):
        draw_matrices_fig12(res, layer=10_000, axes=axes)


def test_occupied_cells_accepts_ax(fig08):
    robot, scene, res = fig08
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    occ = link_occupancy(robot, res.grid, res.workspace.obstacle_cells, tuple(res.workspace.goal_cell), 1)
    arts = draw_occupied_cells(robot, res.grid, res.workspace.obstacle_cells, occ, ax=ax)
    assert _artists(arts) and all(a.axes is ax or a.figure is fig for a in arts)


@pytest.mark.parametrize("palette", sorted(PALETTES))
def test_path_drawings(fig15, palette):
    robot, scene, res = fig15
    fig = plt.figure()
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    a3 = draw_path_3d(res, ax=ax3, palette=palette, obstacles=scene.obstacles, robot=robot)
    a2 = draw_path_top(res, ax=ax2, palette=palette, obstacles=scene.obstacles, robot=robot)
    assert _artists(a3) and _artists(a2)
    # both solutions drawn, with different colours AND line styles
    lines = [ln for ln in ax2.get_lines() if ln.get_linestyle() in ("-", "--") and len(ln.get_xdata()) > 1]
    styles = {(ln.get_color(), ln.get_linestyle()) for ln in lines if ln.get_color() in
              (PALETTES[palette][1][0], PALETTES[palette][2][0])}
    assert len({s[0] for s in styles}) == 2 and len({s[1] for s in styles}) == 2


def test_bad_palette(fig15):
    with pytest.raises(ValueError):
        draw_path_top(fig15[2], palette="rainbow")


def test_joint_trajectory_marks_switch(fig15):
    robot, scene, res = fig15
    fig, axes = plt.subplots(3, 1)
    arts = draw_joint_trajectory(res, axes=axes)
    assert _artists(arts)
    vlines = [ln for ln in axes[1].get_lines() if ln.get_linestyle() == ":" and len(set(ln.get_xdata())) == 1]
    assert len(vlines) == res.switches == 1


def _jshtml_frames(html):
    """The PNG frames embedded in a to_jshtml player, decoded (independently of matplotlib's writer)."""
    from PIL import Image
    found = re.findall(r'frames\[\d+\] = "data:image/png;base64,(.*?)"', html, flags=re.S)
    return [Image.open(io.BytesIO(base64.b64decode(f.replace("\\\n", "")))) for f in found]


def test_animation(fig15):
    robot, scene, res = fig15
    anim = animate_path(robot, scene, res, max_frames=4)
    assert isinstance(anim, FuncAnimation)
    frames = list(anim._iter_gen())
    assert len(frames) == 4
    titles = [anim.show_frame(k)._suptitle.get_text() for k in range(4)]
    n = len(res.waypoints)
    assert titles[0].startswith(f"waypoint 0/{n - 1}: elbow solution 1") and titles[-1].startswith(f"waypoint {n - 1}/")
    html = anim.to_jshtml()
    pngs = _jshtml_frames(html)
    assert len(pngs) == 4
    # readable frames: at least 800 pixels wide, as big as the figure says
    assert all(im.size[0] >= 800 and im.size == (840, 400) for im in pngs)
    assert len(html) < 400_000                # small enough for a stored notebook (palette PNGs)
    with pytest.raises(ValueError, match="frame must be in"):
        anim.show_frame(4)


def test_animation_canvas_and_fonts(fig15):
    robot, scene, res = fig15
    fig = animate_path(robot, scene, res, max_frames=3).show_frame(1)
    fig.canvas.draw()
    w, h = fig.canvas.get_width_height()
    assert w >= 800 and (w, h) == (840, 400)
    ax2, ax3 = fig.axes
    sizes = [t.get_fontsize() for ax in (ax2, ax3) for t in ax.get_xticklabels() + ax.get_yticklabels()]
    sizes += [ax2.xaxis.label.get_fontsize(), ax2.yaxis.label.get_fontsize(), fig._suptitle.get_fontsize()]
    assert sizes and min(sizes) >= 9
    (legend,) = fig.legends
    labels = [t.get_text() for t in legend.get_texts()]
    assert labels[:2] == ["solution 1", "solution 2"] and {"start", "goal", "box"} <= set(labels)
    # the legend's solution lines are styled like the trails
    for line, k in zip(legend.get_lines()[:2], (1, 2)):
        assert same_color(line.get_color(), PALETTES["colorblind"][k][0])
        assert line.get_linestyle() == {"-": "-", "--": "--"}[PALETTES["colorblind"][k][1]]


def _trail_lines(fig):
    """[(T, xyz (m, 3))] of the trail lines of the animation's 3-D panel, checked against the top view's."""
    ax2, ax3 = fig.axes
    top = [ln for ln in ax2.get_lines() if (ln.get_gid() or "").startswith("trail")]
    side = [ln for ln in ax3.get_lines() if (ln.get_gid() or "").startswith("trail")]
    assert [ln.get_gid() for ln in top] == [ln.get_gid() for ln in side]
    out = []
    for a, b in zip(top, side):
        xyz = np.array(b.get_data_3d(), float).T
        assert np.allclose(np.c_[a.get_xdata(), a.get_ydata()], xyz[:, :2])      # the same trail from above
        assert a.get_linestyle() == b.get_linestyle() and same_color(a.get_color(), b.get_color())
        out.append((int(a.get_gid().split()[1]), a, xyz))
    return out


def _check_trail(fig, P, elbows, upto, palette="colorblind"):
    """Every segment j -> j + 1 of the trail P[:upto] is drawn once, in the style of elbows[j]."""
    pal = PALETTES[palette]
    drawn = []
    for T, ln, xyz in _trail_lines(fig):
        assert same_color(ln.get_color(), pal[T][0]) and ln.get_linestyle() == pal[T][1], T
        for a, b in zip(xyz[:-1], xyz[1:]):
            js = np.flatnonzero(np.all(np.isclose(P[:upto - 1], a), axis=1) & np.all(np.isclose(P[1:upto], b), axis=1))
            js = [j for j in js if j not in drawn]
            assert js, (a, b)
            assert elbows[js[0]] == T, (js[0], elbows[js[0]], T)
            drawn.append(int(js[0]))
    assert sorted(drawn) == list(range(upto - 1))


def test_animation_trail_keeps_each_segments_elbow(fig15):
    robot, scene, res = fig15
    assert res.switches == 1                     # solution 1 first, then solution 2
    anim = animate_path(robot, scene, res, max_frames=6)
    n = len(res.joints)
    P = robot.fk(*res.joints.T)
    fig = anim.show_frame(5)                     # the goal: the whole trail
    _check_trail(fig, P, res.elbows, n)
    assert [T for T, _, _ in _trail_lines(fig)] == [1, 2]
    # the last frame before the elbow change: the trail so far is one blue solid run
    sw = int(np.flatnonzero(np.diff(res.elbows))[0]) + 1
    shown = [int(anim.show_frame(k)._suptitle.get_text().split()[1].split("/")[0]) for k in range(6)]
    k = max(i for i, w in enumerate(shown) if w < sw)
    assert shown[k] == sw - 1                    # animate_path always shows both sides of a change
    anim.show_frame(k)
    _check_trail(fig, P, res.elbows, sw)
    assert [T for T, _, _ in _trail_lines(fig)] == [1]


def test_animate_motion_titles_and_trail():
    from scara_lib import solution_of, time_parameterize
    from scara_lib.planners.metric import plan_metric
    ring = load_scene("cobra600_elbow_ring")
    cobra = load_robot(ring.robot)
    timed = time_parameterize(cobra, plan_metric(cobra, ring).joints)
    anim = animate_motion(cobra, ring, timed, frames=5, trail_samples=60)
    t = np.linspace(0.0, timed.cycle_time, 5)
    for k in range(5):
        title = anim.show_frame(k)._suptitle.get_text()
        q = timed.sample(t[k:k + 1])[0][0]
        assert title.startswith(f"t = {t[k]:.2f} s of {timed.cycle_time:.2f} s: elbow solution "
                                f"{int(solution_of(q[1]))}"), title
    # the last frame: the whole executed motion as the trail, each piece in its elbow's style
    tt = np.union1d(np.linspace(0.0, timed.cycle_time, 60), t)
    qq = timed.sample(tt)[0]
    elbows = solution_of(qq[:, 1]).astype(int)
    assert set(elbows) == {1, 2}                 # this motion changes elbow
    _check_trail(anim.figure, cobra.fk(*qq.T), elbows, len(tt))


def test_path_top_writes_each_boxs_z_range(fig15):
    robot, scene, res = fig15
    _, ax = plt.subplots(figsize=(6, 6))
    arts = draw_path_top(res, ax=ax, obstacles=scene.obstacles, robot=robot)
    texts = sorted(a.get_text() for a in arts if isinstance(a, matplotlib.text.Text) and a.get_text())
    want = sorted(f"{b.name}, z {b.lo[2]:.2f}–{b.hi[2]:.2f} m" for b in scene.obstacles)
    assert texts == want
    _, ax = plt.subplots()
    arts = draw_path_top(res, ax=ax, obstacles=scene.obstacles, heights=False)
    assert sorted(a.get_text() for a in arts if isinstance(a, matplotlib.text.Text)) == \
        sorted(b.name for b in scene.obstacles)


def test_label_boxes_top_names_the_range_of_unnamed_boxes_too():
    from scara_lib.data import Box
    boxes = [Box((0.3, 0.0, 0.05), (0.4, 0.1, 0.15)), Box((-0.3, 0.0, 0.0), (-0.2, 0.1, 0.3), "tall")]
    _, ax = plt.subplots()
    ax.set_xlim(-0.6, 0.6)
    ax.set_ylim(-0.6, 0.6)
    texts = [t.get_text() for t in label_boxes_top(ax, boxes)]
    assert texts == ["z 0.05–0.15 m", "tall, z 0.00–0.30 m"]
    assert [t.get_text() for t in label_boxes_top(ax, boxes, sep="\n")] == ["z 0.05–0.15 m", "tall\nz 0.00–0.30 m"]
    assert [t.get_text() for t in label_boxes_top(ax, boxes, heights=False)] == ["tall"]


def test_animation_top_view_writes_the_z_ranges(fig15):
    robot, scene, res = fig15
    ax2 = animate_path(robot, scene, res, max_frames=2).show_frame(0).axes[0]
    assert sorted(t.get_text() for t in ax2.texts) == sorted(f"{b.name}\nz {b.lo[2]:.2f}–{b.hi[2]:.2f} m"
                                                             for b in scene.obstacles)
    ax2 = animate_path(robot, scene, res, max_frames=2, heights=False).show_frame(0).axes[0]
    assert sorted(t.get_text() for t in ax2.texts) == sorted(b.name for b in scene.obstacles)


# ---------------------------------------------------------------- occupancy = planner's rule
def test_occupancy_matches_planner_and_reference(fig15):
    robot, scene, res = fig15
    rng = np.random.default_rng(1)
    ws = res.workspace
    cells = [tuple(int(v) for v in res.waypoints[i, :3]) for i in range(0, len(res.waypoints), 7)]
    cells += [tuple(int(rng.integers(0, n)) for n in res.grid.shape) for _ in range(40)]
    for cell in cells:
        for k in (1, 2):
            occ = link_occupancy(robot, res.grid, ws.obstacle_cells, cell, k)
            assert occ.free == bool(res.free[(k - 1,) + cell])
            assert occ.free == cell_is_free(robot, res.grid, ws.obstacle_cells, cell, k)[0]


def test_occupancy_at_goal_of_fig15(fig15):
    robot, scene, res = fig15
    g = tuple(res.workspace.goal_cell)
    o1, o2 = (link_occupancy(robot, res.grid, res.workspace.obstacle_cells, g, k) for k in (1, 2))
    assert not o1.free and "link2" in o1.colliding_links       # the blue post is on link 2
    assert o2.free and o2.describe().endswith("free")


# ---------------------------------------------------------------- widgets
def test_planner_widget_line_matches_plan(fig08):
    robot, scene, _ = fig08
    w = planner_widget(robot, scene)
    w.sliders["goal_x"].value = 0.05            # triggers a replan
    res = plan(robot, w.scene())
    assert res.reached and w.scene().goal[0] == 0.05
    assert w.last_text.startswith(LINE.format(n=res.iterations, len=res.path_length, s=res.switches))
    assert w.last_text.endswith(" ms") and "\n" not in w.last_text
    w.sliders["cell_size"].value = 0.04
    res = plan(robot, w.scene())
    assert w.last_text.startswith(LINE.format(n=res.iterations, len=res.path_length, s=res.switches))
    w.sliders["crossover_deg"].value = 0.0
    res = plan(robot, w.scene(), crossover_deg=0.0)
    assert w.last_text.startswith(LINE.format(n=res.iterations, len=res.path_length, s=res.switches))


def test_planner_widget_error_instead_of_raise(fig08):
    robot, scene, _ = fig08
    w = planner_widget(robot, scene)
    w.sliders["goal_x"].value = w.sliders["goal_x"].max       # outside the grid
    assert w.last_text.startswith("error: goal: point") and w.last_result is None
    w.sliders["goal_x"].value = 0.30
    assert w.last_text.startswith("iterations = ")


def test_planner_widget_not_reached():
    scene = load_scene("unreachable_goal")
    w = planner_widget(load_robot(scene.robot), scene)
    assert w.last_text == "goal not reached: the goal is cut off: no collision-free path leads to it"
    assert planner_text(w.last_result) == w.last_text


def test_cell_widget(fig15):
    robot, scene, _ = fig15
    w = cell_widget(robot, scene)
    lines = w.last_text.splitlines()
    assert len(lines) == 3 and lines[1].startswith("solution 1") and lines[2].endswith("free")
    w.sliders["h"].value = 0
    assert len(w.last_result) == 2


# ---------------------------------------------------------------- the scenes
def test_fig15_needs_the_elbow_change(fig15):
    robot, scene, res = fig15
    assert res.reached and res.switches >= 1
    assert set(res.waypoints[:, 3].tolist()) == {1, 2}
    g = tuple(res.workspace.goal_cell)
    assert not res.free[(0,) + g] and res.free[(1,) + g]      # only solution 2 fits at the goal
    i = int(np.flatnonzero(np.diff(res.waypoints[:, 3]))[0]) + 1
    assert abs(math.degrees(res.joints[i, 1])) <= 10.0 + 1e-9   # the change happens in the band


def test_unreachable_scene():
    scene = load_scene("unreachable_goal")
    res = plan(load_robot(scene.robot), scene)
    assert not res.reached and res.iterations is None
    assert res.reason == "the goal is cut off: no collision-free path leads to it"


@pytest.mark.parametrize("name,robot,switches", [("fig14_path_a", "cobra600", 0), ("fig14_path_b", "paper_scara", 0),
                                                 ("paper_fig08", "paper_scara", 0),
                                                 ("cobra600_elbow_ring", "cobra600", 1)])
def test_paper_scenes_reach(name, robot, switches):
    scene = load_scene(name)
    assert scene.robot == robot
    r = load_robot(robot)
    res = plan(r, scene)
    assert res.reached and res.switches == switches
    z_lo, z_hi = r.b - r.e - r.d_limits[1], r.b - r.e - r.d_limits[0]
    assert z_lo - 1e-9 <= scene.goal[2] <= z_hi + 1e-9


def test_fig14_b_uses_solution_2():
    scene = load_scene("fig14_path_b")
    res = plan(load_robot(scene.robot), scene)
    assert set(res.waypoints[:, 3].tolist()) == {2}


def test_cobra_ring_is_narrow():
    scene = load_scene("cobra600_elbow_ring")
    robot = load_robot(scene.robot)
    res = plan(robot, scene)
    y_f, x_c, _ = res.grid.axes_0()
    f, c = np.nonzero(res.cross.any(axis=2))            # the band's columns
    r = np.hypot(x_c[c], y_f[f])
    ring_in = math.hypot(robot.a + robot.c * math.cos(math.radians(10)), robot.c * math.sin(math.radians(10)))
    assert np.all(r >= ring_in - 1e-9) and np.all(r <= robot.a + robot.c + 1e-9)
    assert 0.002 < robot.a + robot.c - ring_in < 0.003
