"""The flood-fill explorer widget (scara_lib/widgets/floodfill.py: footprint_explorer).

The widget is driven as a student would, by setting its dropdowns' and slider's
``.value``; what it shows (the Output's text and picture) is checked against a fill
computed here with :func:`scara_lib.flood_fill` and formatted by hand.
"""
import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from scara_lib import flood_fill  # noqa: E402
from scara_lib.widgets import footprint_explorer  # noqa: E402
from scara_lib.worlds import FOOTPRINTS, load_world, place_robot  # noqa: E402


def _parts(w):
    (world_dd, fp_dd), (ref_dd, k_sl) = (box.children for box in w.children[:2])
    return world_dd, fp_dd, ref_dd, k_sl, w.children[2]


def _shown(out):
    """The lines the Output prints; it must also show exactly one picture."""
    stream, image = out.outputs
    assert stream["output_type"] == "stream" and stream["name"] == "stdout"
    assert image["output_type"] == "display_data" and image["data"]["image/png"].startswith("iVBOR")
    assert plt.get_fignums() == []               # the callback closed its figure
    return stream["text"].splitlines()


def _placed(world_name, footprint_name):
    """The world with the footprint's corner where the world's own robot starts."""
    base = load_world(world_name)
    anchor = tuple(int(x) for x in np.argwhere(base == -2).min(axis=0))
    return place_robot(base, FOOTPRINTS[footprint_name], anchor)


def _robot_cells(world):
    return [tuple(int(x) for x in c) for c in np.argwhere(world == -2)]


def _header(world_name, footprint_name, world, ref):
    r = flood_fill(world, reference=ref)
    n = int((world == -2).sum())
    fp = "point" if n == 1 else f"{n} cells"
    outcome = (f"destination reached after {r.iterations} iterations" if r.reached
               else f"destination unreachable ({r.n_reached} cells reached)")
    return f"{world_name}, {footprint_name} ({fp}), reference {ref}: {outcome}"


def test_explorer_opens_on_the_paper_world_with_the_2x2_robot():
    w = footprint_explorer()
    world_dd, fp_dd, ref_dd, k_sl, out = _parts(w)
    assert (world_dd.value, fp_dd.value, ref_dd.value, k_sl.value) == ("paper_fig13", "2x2 square", 0, 0)
    assert world_dd.options[0] == "paper_fig13" and "tunnel_3d" not in world_dd.options   # 2-D worlds only
    assert list(fp_dd.options) == list(FOOTPRINTS)
    # the reference choices are the cells of the 2x2 robot put at the world's robot corner (8, 0)
    assert list(ref_dd.options) == [("(8, 0)", 0), ("(8, 1)", 1), ("(9, 0)", 2), ("(9, 1)", 3)]
    assert k_sl.max == 19                          # Fig. 13 with a 2x2 robot: 19 iterations
    assert _shown(out) == ["paper_fig13, 2x2 square (4 cells), reference (8, 0): "
                           "destination reached after 19 iterations",
                           "iteration k = 0: 1 cells reached, frontier 1"]


@pytest.mark.parametrize("ref_index, k", [(0, 2), (1, 5), (2, 19), (3, 11)])
def test_reference_and_iteration_lines_match_an_independent_fill(ref_index, k, expected_iteration_line):
    w = footprint_explorer()
    _, _, ref_dd, k_sl, out = _parts(w)
    world = _placed("paper_fig13", "2x2 square")
    ref = _robot_cells(world)[ref_index]
    ref_dd.value = ref_index
    k_sl.value = k
    assert _shown(out) == [_header("paper_fig13", "2x2 square", world, ref),
                           expected_iteration_line(world, k, reference=ref)]


def test_the_last_iteration_says_the_destination_is_reached():
    w = footprint_explorer()
    *_, k_sl, out = _parts(w)
    k_sl.value = 19
    assert _shown(out)[1] == "iteration k = 19: 36 cells reached, frontier 1; destination reached"
    k_sl.value = 25                                # beyond the slider's max: clamped to 19
    assert k_sl.value == 19


@pytest.mark.parametrize("footprint", ["point", "1x2 bar", "2x1 bar", "L (3 cells)"])
def test_other_footprints(footprint, expected_iteration_line):
    w = footprint_explorer()
    _, fp_dd, ref_dd, k_sl, out = _parts(w)
    fp_dd.value = footprint
    world = _placed("paper_fig13", footprint)
    cells = _robot_cells(world)
    assert list(ref_dd.options) == [(str(c), i) for i, c in enumerate(cells)]
    assert ref_dd.value == 0
    res = flood_fill(world, reference=cells[-1])
    ref_dd.value = len(cells) - 1
    assert k_sl.max == res.n_steps
    k_sl.value = 3
    assert _shown(out) == [_header("paper_fig13", footprint, world, cells[-1]),
                           expected_iteration_line(world, 3, reference=cells[-1])]


def test_point_robot_on_fig13_needs_17_iterations():
    w = footprint_explorer()
    _, fp_dd, ref_dd, k_sl, out = _parts(w)
    fp_dd.value = "point"
    assert list(ref_dd.options) == [("(8, 0)", 0)] and k_sl.max == 17
    assert _shown(out)[0] == "paper_fig13, point (point), reference (8, 0): destination reached after 17 iterations"


def test_unreachable_world_and_a_shorter_fill_clamps_k(expected_iteration_line):
    w = footprint_explorer()
    world_dd, fp_dd, _, k_sl, out = _parts(w)
    k_sl.value = 19
    fp_dd.value = "3x3 square"                     # too big for Fig. 13's corridor: 6 iterations
    world = _placed("paper_fig13", "3x3 square")
    res = flood_fill(world)
    assert not res.reached and res.n_steps == 6
    assert (k_sl.max, k_sl.value) == (6, 6)
    assert _shown(out) == [f"paper_fig13, 3x3 square (9 cells), reference (8, 0): "
                           f"destination unreachable ({res.n_reached} cells reached)",
                           expected_iteration_line(world, 6)]
    world_dd.value = "unreachable"
    fp_dd.value = "point"
    world = _placed("unreachable", "point")
    res = flood_fill(world)
    assert not res.reached
    assert _shown(out) == [f"unreachable, point (point), reference (0, 0): "
                           f"destination unreachable ({res.n_reached} cells reached)",
                           expected_iteration_line(world, k_sl.value)]


def test_a_robot_that_does_not_fit_falls_back_to_the_worlds_own_robot(expected_iteration_line):
    w = footprint_explorer()
    world_dd, fp_dd, ref_dd, k_sl, out = _parts(w)
    world_dd.value = "dead_end"
    fp_dd.value = "3x3 square"                     # at (3, 0) it would cover an obstacle
    base = load_world("dead_end")
    with pytest.raises(ValueError) as e:
        _placed("dead_end", "3x3 square")
    res = flood_fill(base)
    assert res.reached
    assert list(ref_dd.options) == [("(3, 0)", 0)]
    assert k_sl.max == res.n_steps == 15
    k_sl.value = 4
    assert _shown(out) == [f"robot does not fit: {e.value}; using the world's own robot",
                           f"dead_end, 3x3 square (point), reference (3, 0): "
                           f"destination reached after {res.iterations} iterations",
                           expected_iteration_line(base, 4)]
    assert str(e.value) == "the robot at (3, 0) would cover an obstacle or the destination"
    fp_dd.value = "point"                          # a robot that fits: the warning goes away
    assert not any(line.startswith("robot does not fit") for line in _shown(out))


def test_custom_footprints_without_the_2x2_square():
    """Footprints without a "2x2 square" key: the explorer opens on the first one
    (it used to start at None and raise KeyError(None))."""
    fps = {"bar of 3": np.ones((1, 3), dtype=bool), "point": np.ones((1, 1), dtype=bool)}
    w = footprint_explorer(worlds=["open_field"], footprints=fps)
    world_dd, fp_dd, ref_dd, k_sl, out = _parts(w)
    assert (world_dd.value, fp_dd.value) == ("open_field", "bar of 3")
    world = place_robot(load_world("open_field"), fps["bar of 3"], (0, 0))
    res = flood_fill(world)
    assert list(ref_dd.options) == [("(0, 0)", 0), ("(0, 1)", 1), ("(0, 2)", 2)]
    assert k_sl.max == res.n_steps
    lines = _shown(out)
    assert lines[0].startswith("open_field, bar of 3 (3 cells), reference (0, 0): ")
    assert lines[0] == _header("open_field", "bar of 3", world, (0, 0))
    fp_dd.value = "point"                          # the other custom footprint works too
    assert _shown(out)[0] == _header("open_field", "point", load_world("open_field"), (0, 0))


def test_empty_choices_are_refused():
    with pytest.raises(ValueError, match="at least one footprint"):
        footprint_explorer(footprints={})
    with pytest.raises(ValueError, match="at least one world"):
        footprint_explorer(worlds=[])
