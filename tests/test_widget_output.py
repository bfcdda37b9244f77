"""The widgets' Output handling (scara_lib/widgets/_output.py) and the flood-fill widgets."""
import ipywidgets as W
import matplotlib.pyplot as plt
import pytest

from scara_lib import load_world
from scara_lib.widgets import iteration_line, iteration_slider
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


@pytest.mark.parametrize("k", [0, 1, 7, 19])
def test_iteration_slider_shows_the_line_of_k(k):
    w = iteration_slider(load_world("paper_fig13"))
    slider, out = w.children
    assert slider.max == w.result.n_steps == 19
    slider.value = k
    stream, image = out.outputs
    assert stream["text"] == iteration_line(w.result, k) + "\n"
    assert image["output_type"] == "display_data"
    assert plt.get_fignums() == []
