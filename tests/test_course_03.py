"""Notebook 03 as a course unit (issue 11): scaffolding, the paper's equations, the
arrival-solution convention, honest difficulty labels, and readable figures of
scara_lib.plotting.robot in the one palette."""
from __future__ import annotations

import itertools
import math
import re

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import nbformat  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import same_color, to_rgb, to_rgba  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402
from matplotlib.text import Text  # noqa: E402

from scara_lib import solution_of  # noqa: E402
from tools import NOTEBOOKS  # noqa: E402
from scara_lib.exercises import check_arrival_solution  # noqa: E402
from scara_lib.kinematics import Elbow  # noqa: E402
from scara_lib.plotting import palette  # noqa: E402
from scara_lib.plotting.robot import (draw_boxes_3d, draw_boxes_top, draw_ik_solutions,  # noqa: E402
                                      draw_robot, draw_scene, draw_scene_top, draw_workspace_top)
from tools.release import BEGIN, END  # noqa: E402

PATH = NOTEBOOKS / "03_scara_kinematics.ipynb"


@pytest.fixture(scope="module")
def nb():
    return nbformat.read(PATH, as_version=4)


def _markdown(nb):
    return [c for c in nb.cells if c.cell_type == "markdown"]


def _bullets(text):
    return [line for line in text.splitlines() if line.startswith("* ")]


def _section(text, heading):
    """The lines of ``text`` after ``heading`` up to the next heading."""
    lines = text.splitlines()
    i = lines.index(heading)
    out = []
    for line in lines[i + 1:]:
        if line.startswith("#"):
            break
        out.append(line)
    return "\n".join(out)


# =============================================================== scaffolding
def test_first_cell_has_title_time_objectives_prerequisites(nb):
    first = _markdown(nb)[0].source
    lines = first.splitlines()
    assert lines[0].startswith("# 03 · ")
    assert re.fullmatch(r"\*\*Estimated time:\*\* \d+ minutes", lines[2])
    headings = [line for line in lines if line.startswith("## ")]
    assert headings == ["## Learning objectives", "## Prerequisites"]
    objectives = _bullets(_section(first, "## Learning objectives"))
    assert 3 <= len(objectives) <= 6
    assert all(b.startswith("* After this notebook you can ") for b in objectives)
    prerequisites = _bullets(_section(first, "## Prerequisites"))
    assert len(prerequisites) >= 3
    items = re.split(r"\n(?=\* )", _section(first, "## Prerequisites").strip())
    assert all(re.search(r"\]\((https?://|0\d_)", item) for item in items), "each names where it is taught"


def test_last_cell_has_summary_and_navigation(nb):
    last = _markdown(nb)[-1].source
    assert nb.cells[-1].source == last, "the summary is the notebook's last cell"
    assert last.startswith("## Summary")
    assert 3 <= len(_bullets(last)) <= 6
    nav = last.strip().splitlines()[-1]
    m = re.fullmatch(r"\*\*Previous:\*\* \[02 · [^]]+\]\((\S+)\) · \*\*Next:\*\* \[04 · [^]]+\]\((\S+)\)", nav)
    assert m, nav
    for target in m.groups():
        assert (NOTEBOOKS / target).exists(), target


def test_the_flood_fill_is_pointed_to_notebook_05(nb):
    text = "\n".join(c.source for c in _markdown(nb))
    assert "next notebook" not in text
    assert "(05_scara_dual_grid_planner.ipynb)" in _markdown(nb)[-1].source


def test_departures_are_linked_where_the_notebook_departs(nb):
    link = "[departures from the paper](../README.md#departures-from-the-paper)"
    c3 = [c.source for c in _markdown(nb) if "$c_3 = 0$" in c.source]
    eq22 = [c.source for c in _markdown(nb) if r"(T_0)^T \cdot p_e" in c.source]
    assert c3 and eq22
    assert link in c3[0] and link in eq22[0]
    assert "[glossary](../README.md#glossary)" in "\n".join(c.source for c in _markdown(nb))


# =============================================================== equations
@pytest.mark.parametrize("lhs, rhs, number", [
    ("P_{link1_0}", r"T_1 \cdot P_{link1}", 2), ("P_{link2_0}", r"T_2 \cdot P_{link2}", 3),
    ("P_{link3_0}", r"T_3 \cdot P_{link3}", 4), ("P_{obstacles_0}", "P_{obstacles}", 9)])
def test_equations_2_to_4_and_9_are_numbered_display_equations(nb, lhs, rhs, number):
    text = "\n".join(c.source for c in _markdown(nb))
    displays = re.findall(r"\$\$(.+?)\$\$", text, flags=re.S)
    want = f"{lhs} = {rhs} \\qquad ({number})"
    assert any(d.strip() == want for d in displays), want


# =============================================================== the arrival solution
def test_one_arrival_convention_and_it_is_the_library_s(nb):
    text = "\n".join(c.source for c in _markdown(nb))
    # solution 2 is the open range everywhere the notebook states it (the paper's closed
    # ranges are quoted once, as the paper's)
    assert "[180°, 360°)" not in text
    stated = re.findall(r"solution 2\s+(?:for\s+)?\$\\theta_2 \\in ([(\[])180°, 360°([)\]])\$", text)
    assert stated and all(s == ("(", ")") for s in stated), stated
    # the library: 0° and 180° are solution 1, just beyond 180° and just below 360° solution 2
    deg = np.array([0.0, 1e-6, 90.0, 180.0, 180.0 + 1e-6, 270.0, 360.0 - 1e-6, 360.0])
    assert solution_of(np.radians(deg)).tolist() == [1, 1, 1, 1, 2, 2, 2, 1]
    assert Elbow.of(math.pi) is Elbow.ONE and Elbow.of(0.0) is Elbow.ONE


def test_the_self_check_follows_the_stated_convention():
    def as_stated(theta2_deg):                  # [0°, 180°] -> 1, (180°, 360°) -> 2
        return 1 if theta2_deg % 360.0 <= 180.0 else 2

    def paper_half_open(theta2_deg):            # the old cell: [180°, 360°) -> 2
        return 2 if 180.0 <= theta2_deg % 360.0 else 1

    assert check_arrival_solution(as_stated, draw=False).ok
    assert not check_arrival_solution(paper_half_open, draw=False).ok


# =============================================================== exercises
def _solution_lines(source):
    lines = source.splitlines()
    marks = [i for i, line in enumerate(lines) if line.strip() in (BEGIN, END)]
    return sum(len([x for x in lines[a + 1:b] if x.strip() and not x.strip().startswith("#")])
               for a, b in zip(marks[::2], marks[1::2]))


def test_difficulty_labels_match_the_work(nb):
    labels = []
    for i, cell in enumerate(nb.cells):
        m = re.match(r"### Exercise \d+ \((easy|medium|hard)\)", cell.source)
        if cell.cell_type == "markdown" and m:
            solution = next(c for c in nb.cells[i + 1:] if c.cell_type == "code")
            labels.append((m.group(1), _solution_lines(solution.source)))
    assert len(labels) == 3
    for label, n in labels:
        if n <= 3:
            assert label == "easy", (label, n)
        else:
            assert label != "easy", (label, n)


# =============================================================== flow
def test_plot_cells_end_with_show_and_no_output_is_a_wall(nb):
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        if "plt." in cell.source and "plt.show()" in cell.source:
            assert cell.source.rstrip().endswith("plt.show()")
        for out in cell.get("outputs", []):
            if out.get("output_type") == "stream":
                assert out["text"].count("\n") <= 20, cell.source[:80]


# =============================================================== figures and palette
def _dash(patch):
    """A patch's line style as "-" or "--"."""
    return {"solid": "-", "-": "-", "dashed": "--", "--": "--"}[patch.get_linestyle()]


def _colour_distance(a, b):
    return float(np.linalg.norm(np.subtract(to_rgb(a), to_rgb(b))))


def test_scene_uses_the_palette(cobra, fig08_scene):
    ax = plt.figure().add_subplot(projection="3d")
    arts = draw_scene(cobra, fig08_scene, ax=ax)
    stars = [a for a in arts if hasattr(a, "get_offsets") and a.get_label() == "goal"]
    assert len(stars) == 1
    assert same_color(stars[0].get_facecolor()[0], palette.GOAL)
    assert same_color(stars[0].get_edgecolor()[0], "k")
    links = [a for a in arts if isinstance(a, matplotlib.lines.Line2D) and a.get_linewidth() > 5
             and not same_color(a.get_color(), palette.GHOST)]            # the floor shadow is light grey
    assert links and all(same_color(a.get_color(), palette.ELBOW1) for a in links)     # start: solution 1
    ax2 = plt.figure().add_subplot(projection="3d")
    arts2 = draw_scene(cobra, fig08_scene, ax=ax2, q=(0.3, -1.0, 0.1))                  # solution 2
    assert any(isinstance(a, matplotlib.lines.Line2D) and same_color(a.get_color(), palette.ELBOW2)
               for a in arts2)
    for a in arts:
        if isinstance(a, matplotlib.lines.Line2D):
            assert not same_color(a.get_color(), "tab:red") and not same_color(a.get_color(), "limegreen")


def test_obstacles_are_dark_grey(fig08_scene):
    ax = plt.figure().add_subplot(projection="3d")
    cuboids = [a for a in draw_boxes_3d(fig08_scene.obstacles, ax=ax) if not isinstance(a, Text)]
    assert all(same_color(to_rgb(c.get_facecolor()[0]), palette.OBSTACLE) for c in cuboids)
    _, ax2 = plt.subplots()
    rects = [a for a in draw_boxes_top(fig08_scene.obstacles, ax=ax2) if not isinstance(a, Text)]
    assert all(same_color(to_rgb(r.get_facecolor()), palette.OBSTACLE) and r.get_hatch() for r in rects)


@pytest.mark.parametrize("q", [(-1.0471975511965976, 1.2217304763960306, 0.1), (0.4, -0.8, 0.05)])
def test_the_arm_is_never_the_colour_of_the_region_behind_it(cobra, fig08_scene, q):
    _, ax = plt.subplots()
    arts = draw_workspace_top(cobra, ax=ax, scene=fig08_scene, q=q, n=201)
    img = ax.images[0]
    tints = img.get_cmap().colors
    assert all(min(to_rgb(t)) >= 0.7 for t in tints), "regions are light tints"
    arm = [a for a in arts if isinstance(a, Polygon)]
    want = palette.ELBOW_STYLE[int(Elbow.of(q[1]))]
    assert all(same_color(to_rgb(a.get_facecolor()), want[0]) and _dash(a) == want[1] for a in arm)
    # the region under the end effector, and every tint: far from the arm's colour
    lo, hi = img.get_extent()[:2]
    x, y, _ = cobra.fk(*q)
    data = img.get_array()
    n = data.shape[0]
    i, j = (int(round((v - lo) / (hi - lo) * (n - 1))) for v in (y, x))
    assert not np.ma.is_masked(data[i, j])
    for t in tints:
        assert _colour_distance(t, want[0]) > 0.3


def test_workspace_regions_name_the_solution(cobra):
    _, ax = plt.subplots()
    draw_workspace_top(cobra, ax=ax, n=151)
    data = ax.images[0].get_array()
    R = cobra.reach()[1] * 1.05
    xs = np.linspace(-R, R, data.shape[0])

    def region_at(x, y):
        return int(data[np.argmin(abs(xs - y)), np.argmin(abs(xs - x))])

    q, valid, _ = cobra.ik(-0.25, 0.3, 0.3)       # behind, to the left: only solution 1
    assert valid[0] and not valid[1] and region_at(-0.25, 0.3) == 1
    q, valid, _ = cobra.ik(-0.25, -0.3, 0.3)      # behind, to the right: only solution 2
    assert valid[1] and not valid[0] and region_at(-0.25, -0.3) == 3
    assert region_at(0.4, 0.0) == 2               # in front: both
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[:3] == ["solution 1 only", "both solutions", "solution 2 only"]


def test_ik_solutions_blue_and_dashed_vermillion(cobra):
    arts = draw_ik_solutions(cobra, (0.35, 0.25, 0.30))
    axes = arts[0].figure.axes
    for k, ax in enumerate(axes):
        colour, ls = palette.ELBOW_STYLE[k + 1]
        polys = [p for p in ax.patches if isinstance(p, Polygon)]
        assert polys and all(same_color(to_rgb(p.get_facecolor()), colour) for p in polys)
        assert all(_dash(p) == ls for p in polys)


def _overlaps(boxes):
    return [(a, b) for (a, ba), (b, bb) in itertools.combinations(boxes, 2) if ba.overlaps(bb)]


def _label_boxes_3d(ax, texts, renderer):
    """Display-space boxes of 3-D labels: their size from matplotlib, their place projected."""
    from mpl_toolkits.mplot3d import proj3d
    out = []
    for t in texts:
        x, y, z = t._x, t._y, t._z
        px, py, _ = proj3d.proj_transform(x, y, z, ax.get_proj())
        cx, cy = ax.transData.transform((px, py))
        bb = t.get_window_extent(renderer)
        w, h = bb.width, bb.height
        out.append((t.get_text(), matplotlib.transforms.Bbox([[cx - w / 2, cy - h / 2], [cx + w / 2, cy + h / 2]])))
    return out


def test_fig7_frame_labels_do_not_hide_each_other(cobra):
    """Frames 0 and 1 share their origin: their labels must stay apart (issue 11); in Fig. 7's
    pose (θ1 = 20°, the notebook's view) no label overlaps another."""
    for theta1 in (0.0, math.radians(20.0), math.radians(60.0)):
        fig = plt.figure(figsize=(6.5, 6.0))
        ax = fig.add_subplot(projection="3d")
        arts = draw_robot(cobra, theta1, math.radians(60.0), 0.05, ax=ax, frames=True, frame_length=0.11)
        ax.set_xlim(-0.15, 0.55); ax.set_ylim(-0.15, 0.55); ax.set_zlim(0.0, 0.6)
        ax.set_box_aspect((0.7, 0.7, 0.6)); ax.set_proj_type("ortho")
        fig.canvas.draw()
        texts = [a for a in arts if isinstance(a, Text)]
        boxes = _label_boxes_3d(ax, texts, fig.canvas.get_renderer())
        assert all(fig.bbox.contains(bb.x0, bb.y0) and fig.bbox.contains(bb.x1, bb.y1) for _, bb in boxes)
        clashes = _overlaps(boxes)
        if theta1 != math.radians(20.0):          # other poses: frames 0 and 1 (same origin) only
            clashes = [(a, b) for a, b in clashes if re.search("_[01]", a) and re.search("_[01]", b)]
        assert not clashes, (math.degrees(theta1), clashes)
        names = [t.get_text() for t in texts]
        assert any("x_0" in s for s in names) and any("x_1" in s for s in names)
        plt.close(fig)


def test_scene_top_writes_heights_and_keeps_labels_inside(cobra, fig08_scene):
    fig, ax = plt.subplots(figsize=(5.5, 5.8))
    arts = draw_scene_top(cobra, fig08_scene, ax=ax)
    texts = [a.get_text() for a in arts if isinstance(a, Text)]
    for b in fig08_scene.obstacles:
        assert any(b.name in t and f"{b.hi[2]:.2f} m" in t for t in texts), b.name
    assert any(t.startswith("goal") and f"{fig08_scene.goal[2]:.2f} m" in t for t in texts)
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    inside = ax.get_window_extent(r)
    for a in arts:
        if isinstance(a, Text) and a.get_text():
            bb = a.get_window_extent(r)
            assert inside.x0 <= bb.x0 and bb.x1 <= inside.x1 and inside.y0 <= bb.y0 and bb.y1 <= inside.y1, \
                a.get_text()
    star = [ln for ln in ax.lines if ln.get_marker() == "*"]
    assert len(star) == 1 and same_color(star[0].get_markerfacecolor(), palette.GOAL)
    assert same_color(to_rgba(star[0].get_markeredgecolor()), "k")
