"""Notebooks 01 and 02 as a course (issue 11): scaffolding, figures, palette, honest claims.

What is checked here is what a student or an instructor relies on: the opening and closing
cells of each notebook, a "What to notice" after every figure, no wall of library source,
the course palette in the flood-fill drawings, and the claims the notebooks make about the
paper's Fig. 1 maze, Fig. 3 world and the footprints that fit the Fig. 13 table.
"""
import itertools
import json
import re

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402

from tools import NOTEBOOKS  # noqa: E402
from scara_lib.floodfill import flood_fill  # noqa: E402
from scara_lib.plotting import palette as P  # noqa: E402
from scara_lib.plotting.grids import (CODE_COLORS, WAVE_RANGE, draw_boxes, draw_cell_mask,  # noqa: E402
                                      draw_footprint, draw_matrix, draw_path_arrows, draw_walls)
from scara_lib.worlds import FIG3_BOXES, load_maze, load_world  # noqa: E402

NB01 = NOTEBOOKS / "01_flood_fill_2d.ipynb"
NB02 = NOTEBOOKS / "02_robot_footprint_flood_fill.ipynb"
DEPARTURES = "(../README.md#departures-from-the-paper)"


def _cells(path):
    return json.loads(path.read_text())["cells"]


def _src(cell):
    return "".join(cell["source"])


def _markdown(path):
    return [_src(c) for c in _cells(path) if c["cell_type"] == "markdown"]


def _bullets(text, heading):
    """The bullet lines of the section that starts with ``heading`` (up to the next heading)."""
    part = text.split(heading, 1)[1]
    part = re.split(r"\n#{1,3} ", part, maxsplit=1)[0]
    bullets = []
    for ln in part.splitlines():
        if re.match(r"^[-*] ", ln):
            bullets.append(ln)
        elif bullets and ln.startswith("  ") and ln.strip():
            bullets[-1] += " " + ln.strip()                 # a bullet's continuation line
    return bullets


# =============================================================== scaffolding
@pytest.mark.parametrize("path, number", [(NB01, "01"), (NB02, "02")])
def test_first_cell_has_title_time_objectives_and_prerequisites(path, number):
    first = _markdown(path)[0]
    lines = first.splitlines()
    assert lines[0].startswith(f"# {number} · ")
    m = re.search(r"^\*\*Estimated time:\*\* (\d+) minutes$", first, re.M)
    assert m and 30 <= int(m.group(1)) <= 120
    i_time, i_obj, i_pre = (first.index(s) for s in ("**Estimated time:**", "## Learning objectives",
                                                      "## Prerequisites"))
    assert i_time < i_obj < i_pre
    assert "After this notebook you can" in first
    assert 3 <= len(_bullets(first, "## Learning objectives")) <= 6
    prereq = _bullets(first, "## Prerequisites")
    assert prereq
    for b in prereq[:-1] if number == "01" else prereq:    # 01's last bullet: "no robotics"
        assert re.search(r"\[[^\]]+\]\([^)]+\)", b), b       # each names where it is taught


def test_prerequisites_point_to_notebook_01_from_02():
    first = _markdown(NB02)[0]
    assert "[notebook 01](01_flood_fill_2d.ipynb)" in first


@pytest.mark.parametrize("path, nav", [
    (NB01, "**Previous:** none · **Next:** [02 · Flood fill for a robot with a footprint]"
           "(02_robot_footprint_flood_fill.ipynb)"),
    (NB02, "**Previous:** [01 · Flood fill in 2-D: the idea](01_flood_fill_2d.ipynb) · "
           "**Next:** [03 · "),
])
def test_last_cell_has_summary_and_navigation(path, nav):
    last = _markdown(path)[-1]
    assert last.startswith("## Summary")
    assert 3 <= len(_bullets(last, "## Summary")) <= 6
    nav_line = last.strip().splitlines()[-1]
    assert nav_line.startswith(nav)
    for target in re.findall(r"\]\(([^)#]+\.ipynb)\)", nav_line):
        assert (NOTEBOOKS / target).is_file(), target


@pytest.mark.parametrize("path", [NB01, NB02])
def test_no_printed_wall_of_source(path):
    for c in _cells(path):
        if c["cell_type"] != "code":
            continue
        assert "print(inspect.getsource" not in _src(c)
        for o in c.get("outputs", []):
            if o.get("output_type") == "stream" and ("def " in o["text"] or "    " in o["text"]):
                n = len("".join(o["text"]).splitlines())
                if "getsource" in _src(c) or "region(" in _src(c):
                    assert n <= 20, f"{_src(c)[:60]!r} prints {n} lines of source"


def test_02_links_the_modules_whose_source_it_excerpts():
    text = "\n".join(_markdown(NB02))
    assert "(../scara_lib/literal/floodfill.py)" in text and "(../scara_lib/search/levels.py)" in text


@pytest.mark.parametrize("path, words", [
    (NB01, ["reconstructed", "eleven iterations"]),
    (NB02, ["reconstructed", "19 iterations", "Fig. 13"]),
])
def test_reconstructed_figures_say_so_and_link_the_departures(path, words):
    md = _markdown(path)
    where = [m for m in md if "reconstructed" in m.lower() and DEPARTURES in m]
    assert where, "no cell says the figure was reconstructed and links the departures table"
    assert all(w.lower() in where[0].lower() for w in words), where[0]


@pytest.mark.parametrize("path", [NB01, NB02])
def test_finishing_the_iteration_links_the_departures(path):
    md = [m for m in _markdown(path) if "Step 3" in m and DEPARTURES in m]
    assert md, "the finish-the-iteration rule is not linked to the departures table"


@pytest.mark.parametrize("path, word", [(NB02, "dilation"), (NB02, "flat index"), (NB02, "Padding")])
def test_jargon_is_explained_where_it_is_used(path, word):
    text = "\n".join(_markdown(path))
    assert word in text
    explained = {"dilation": "In plain words", "flat index": "read row after row",
                 "Padding": "adding a border of extra cells"}[word]
    assert explained in text


def test_01_explains_the_codes_the_walls_and_connectivity():
    text = "\n".join(_markdown(NB01))
    assert "−2" in text and "−3" in text and "`distances()`" in text      # codes vs the paper's 0
    assert "exactly one less" in text and "across a wall" in text          # backtracking and walls
    assert "inside a pocket" not in text and "beyond the\npocket's closed end" in text
    assert "orthogonal steps" in text and "scipy.ndimage" in text and "scikit-image" in text
    code = "\n".join(_src(c) for c in _cells(NB01) if c["cell_type"] == "code")
    assert "centre_field[4, 4] = -2" in code                               # diamonds from a centre start


def test_difficulty_labels():
    def labels(path):
        return re.findall(r"^### Exercise \d \((easy|medium|hard)\)", "\n".join(_markdown(path)), re.M)
    assert labels(NB01) == ["easy", "easy", "medium", "hard"]
    assert labels(NB02) == ["easy", "easy", "hard"]


def test_02_exercise_3_names_neighbour_offsets_by_keyword():
    cells = _cells(NB02)
    text = "\n".join(_src(c) for c in cells)
    assert "neighbour_offsets(2)" not in text
    assert "neighbour_offsets(ndim=2, connectivity=1)" in text


# =============================================================== the notebooks' claims
def test_fig1_maze_gives_eleven_iterations_and_the_goal_has_lower_neighbours_across_walls():
    maze = load_maze("paper_fig1")
    res = maze.flood_fill()
    assert res.iterations == 11
    d = res.distances()
    goal = tuple(int(x) for x in maze.goal[0])
    lower_across_walls = [(1, 2), (2, 1)]                   # walls_h above, walls_v to the left
    assert maze.walls_h[1, 2] and maze.walls_v[2, 1] and not maze.walls_v[2, 2]
    assert all(0 <= d[n] < d[goal] - 1 for n in lower_across_walls)
    assert d[2, 3] == d[goal] - 1 and tuple(res.path[-2]) == (2, 3)


def _footprints_matching_fig13(candidates, max_extra):
    world = load_world("paper_fig13")
    fig13 = flood_fill(world, max_iterations=2).values
    empty = np.where(world == -2, 0, world)
    p0 = (8, 0)
    found = []
    for n in range(max_extra + 1):
        for extra in itertools.combinations(candidates, n):
            cells = [(p0[0] + dr, p0[1] + dc) for dr, dc in [(0, 0), *extra]]
            if any(empty[c] != 0 for c in cells):
                continue                                    # the robot would not fit at its start
            w = empty.copy()
            for c in cells:
                w[c] = -2
            if (np.array_equal(flood_fill(w, reference=p0, max_iterations=2).values, fig13)
                    and flood_fill(w, reference=p0).iterations == 19):
                found.append(sorted([(0, 0), *extra]))
    return found


def test_search_over_all_small_footprints_without_pruning():
    """Independent of the notebook's pruning: every footprint of up to three cells anywhere in
    the matrix; only the square without its bottom-left cell gives the table and 19."""
    every_offset = [(r - 8, c) for r, c in np.ndindex(12, 7) if (r, c) != (8, 0)]
    assert _footprints_matching_fig13(every_offset, 2) == [[(0, 0), (0, 1), (1, 1)]]


def test_notebook_02_reports_the_two_footprints():
    out = "".join("".join(o.get("text", "")) for c in _cells(NB02)
                  if "itertools.combinations" in _src(c) for o in c.get("outputs", []))
    assert "giving Fig. 13 and 19 iterations: 2" in out
    assert "3 cells: [(0, 0), (0, 1), (1, 1)]" in out
    assert "4 cells: [(0, 0), (0, 1), (1, 0), (1, 1)]" in out
    assert "exhaustive search over all footprints of up to" not in "\n".join(_markdown(NB02))


# =============================================================== the palette in the drawings
def test_code_colours_are_the_course_palette():
    assert CODE_COLORS == {0: P.FREE, -1: P.OBSTACLE, -2: P.START, -3: P.GOAL}
    src = (NOTEBOOKS.parent / "scara_lib" / "plotting" / "grids.py").read_text()
    for old in ("#d62728", "#2ca02c", "#3b6fb6", "YlOrBr", "#7b2d8b"):   # red, green, blue, ...
        assert old not in src


def test_draw_matrix_colours_each_code_and_the_wavefront():
    values = np.array([[-2, 1, 2], [-1, 0, 4], [0, 0, -3]])
    out = draw_matrix(values)
    rgba = out["image"].get_array()
    assert np.allclose(rgba[0, 0], to_rgba(P.START)) and np.allclose(rgba[1, 0], to_rgba(P.OBSTACLE))
    assert np.allclose(rgba[2, 2], to_rgba(P.GOAL)) and np.allclose(rgba[1, 1], to_rgba(P.FREE))
    blues = plt.get_cmap(P.WAVE_CMAP)
    lo, hi = WAVE_RANGE
    assert np.allclose(rgba[0, 1], blues(lo + (hi - lo) * 1 / 4))
    assert np.allclose(rgba[1, 2], blues(hi))                           # the latest step, vmax = 4
    assert rgba[1, 2][:3].sum() < rgba[0, 1][:3].sum()                  # later = darker
    texts = {t.get_text(): t.get_color() for t in out["texts"]}
    assert texts["-2"] == "white" and texts["-1"] == "white" and texts["-3"] == "black"


def test_paths_walls_masks_and_boxes_use_the_palette():
    fig, ax = plt.subplots()
    arrows = draw_path_arrows([(0, 0), (0, 1), (1, 1)], ax=ax)
    assert len(arrows) == 2 and all(np.allclose(a.get_edgecolor(), to_rgba(P.PATH)) for a in arrows)
    walls = draw_walls(np.zeros((1, 2), bool), np.ones((2, 1), bool), ax=ax)
    assert np.allclose(walls.get_colors()[0], to_rgba(P.OBSTACLE))
    patches = draw_cell_mask(np.eye(2, dtype=bool), ax=ax)
    assert len(patches) == 2 and np.allclose(patches[0].get_facecolor()[:3], to_rgba(P.WARN)[:3])
    outline = draw_footprint([(0, 0), (0, 1)], (1, 0), ax=ax)
    assert np.allclose(outline[0].get_edgecolor(), to_rgba(P.START))
    arts = draw_boxes(FIG3_BOXES, (12, 7), ax=plt.subplots()[1])
    colours = {a.get_label(): a.get_facecolor()[:3] for a in arts if a.get_label() in
               ("obstacle", "robot (start)", "destination")}
    assert np.allclose(colours["obstacle"], to_rgba(P.OBSTACLE)[:3])
    assert np.allclose(colours["robot (start)"], to_rgba(P.START)[:3])
    assert np.allclose(colours["destination"], to_rgba(P.GOAL)[:3])
    outlined = draw_boxes({"robot": [(0, 0, 2, 2)]}, (3, 3), fill=False, edgecolor=P.PATH, grid=False,
                          labels={})
    assert not outlined[0].get_fill() and np.allclose(outlined[0].get_edgecolor()[:3], to_rgba(P.PATH)[:3])
    with pytest.raises(ValueError, match="unknown kind of box"):
        draw_boxes({"robots": [(0, 0, 1, 1)]}, (2, 2))
