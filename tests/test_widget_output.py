"""The widgets' Output handling (scara_lib/widgets/_output.py) and the flood-fill widgets."""
import ipywidgets as W
import matplotlib.pyplot as plt
import pytest

from scara_lib import load_world
from scara_lib.widgets import iteration_slider
from scara_lib.widgets._output import guarded, show_in


def test_show_in_replaces_everything_and_closes_the_figure():
    out = W.Output()
    out.outputs = ({"output_type": "stream", "name": "stdout", "text": "old\n"},)
    fig, ax = plt.subplots()
    ax.plot([0, 1])
    show_in(out, "line one\nline two", fig)
    stream, image = out.outputs
    assert stream == {"output_type": "stream", "name": "stdout", "text": "line one\nline two\n"}
    assert image["data"]["image/png"].startswith("iVBOR")
    assert image["data"]["text/plain"] == "<Figure size 640x480 with 1 Axes>"
    assert not plt.fignum_exists(fig.number)
    show_in(out, "just text")
    assert [o["output_type"] for o in out.outputs] == ["stream"]


def test_an_error_in_a_callback_is_shown_in_the_output():
    out = W.Output()

    @guarded(out)
    def callback(change=None):
        plt.figure()
        return {"a": 1}["b"]              # a bug in the callback

    assert callback() is None             # nothing raised into the kernel's comm handler
    (err,) = out.outputs
    assert err["output_type"] == "error" and err["ename"] == "KeyError"
    assert any("return {\"a\": 1}[\"b\"]" in line for line in err["traceback"])
    assert plt.get_fignums() == []        # the half-drawn figure was closed


@pytest.mark.parametrize("k, line", [(0, "iteration k = 0: 1 cells reached, frontier 1"),
                                     (1, "iteration k = 1: 4 cells reached, frontier 3"),
                                     (7, "iteration k = 7: 24 cells reached, frontier 2"),
                                     (19, "iteration k = 19: 36 cells reached, frontier 1; destination reached")])
def test_iteration_slider_shows_the_line_of_k(k, line, expected_iteration_line):
    world = load_world("paper_fig13")
    w = iteration_slider(world)
    slider, out = w.children
    assert slider.max == w.result.n_steps == 19
    slider.value = k
    stream, image = out.outputs
    # the expectation comes from a fill stopped after k iterations (and the paper_fig13
    # numbers written out), not from the widget's own iteration_line
    assert expected_iteration_line(world, k) == line
    assert stream["text"] == line + "\n"
    assert image["output_type"] == "display_data"
    assert plt.get_fignums() == []


def test_widgets_still_work_after_every_widget_was_closed():
    # W.Widget.close_all() is a notebook's usual clean-up; no widget of the course may share
    # a part (a Layout) that it closes, or the next widget would fail to open
    from scara_lib import load_robot
    from scara_lib.widgets import teach_widget
    world = load_world("paper_fig13")
    first = iteration_slider(world)
    W.Widget.close_all()
    second = iteration_slider(world)
    assert second is not first and second.children[0].layout.comm is not None
    teach = teach_widget(load_robot("cobra600"), None)
    sliders = [w for w in teach.children if isinstance(w, W.FloatSlider)]
    assert sliders and len({id(w.layout) for w in sliders}) == len(sliders)
    assert all(w.layout.width == "480px" for w in sliders)
