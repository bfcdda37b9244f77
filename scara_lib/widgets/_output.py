"""Put a widget callback's text and figure into an ``ipywidgets.Output``, in one step.

Why not ``with out: print(...); plt.show()``?  That routes the outputs by the kernel's
*parent message*: the frontend shows in the Output what carries the message id the
Output holds.  In a slider callback that id changes with every comm message, and with
ipykernel 7 a figure sent while the next message is being handled sometimes carries the
other id; the figure then lands in JupyterLab's log console, where the student never
sees it (seen in 3 of 4 runs of the browser tests).  Setting ``out.outputs``
is a plain widget-state update: no routing, nothing can land elsewhere, and the text and
the picture change together (no flicker between a cleared and a redrawn output).
"""
from __future__ import annotations

import base64
import functools
import traceback

import ipywidgets as W

import matplotlib.pyplot as plt

__all__ = ["show_in", "show_error", "guarded", "wire"]


#: the look of every slider of the course's widgets (a wide label, no update while dragging);
#: the layout is a dict, not a ``W.Layout``: each widget gets a layout of its own, so that
#: closing one (``W.Widget.close_all()``, a notebook's clean-up) cannot break the next widget
SLIDER_STYLE = dict(continuous_update=False, style={"description_width": "110px"}, layout={"width": "480px"})
#: the same for dropdowns (which have no ``continuous_update``)
DROPDOWN_STYLE = {k: v for k, v in SLIDER_STYLE.items() if k != "continuous_update"}


def _png(fig) -> str:
    # the inline backend's own renderer (tight bounding box), so a widget's figure looks
    # like the figures of the notebook's cells
    from IPython.core.pylabtools import print_figure
    return base64.b64encode(print_figure(fig, "png")).decode("ascii")


def show_in(out, text: str = "", fig=None) -> None:
    """Replace everything ``out`` shows by ``text`` (stdout) and ``fig`` (a PNG); close ``fig``.

    Parameters
    ----------
    out : ipywidgets.Output
    text : str
        Printed as one stdout stream (a final newline is added).
    fig : matplotlib.figure.Figure, optional
        Rendered, then closed: a callback never leaves a figure open.
    """
    outputs = []
    if text:
        outputs.append({"output_type": "stream", "name": "stdout",
                        "text": text if text.endswith("\n") else text + "\n"})
    if fig is not None:
        try:
            w, h = fig.get_size_inches() * fig.dpi
            outputs.append({"output_type": "display_data", "metadata": {},
                            "data": {"image/png": _png(fig),
                                     "text/plain": f"<Figure size {w:.0f}x{h:.0f} with "
                                                   f"{len(fig.axes)} Axes>"}})
        finally:
            plt.close(fig)
    out.outputs = tuple(outputs)


def show_error(out, exc: BaseException) -> None:
    """Show ``exc`` with its traceback in ``out`` (instead of the log console)."""
    tb = traceback.format_exception(type(exc), exc, exc.__traceback__)
    out.outputs = ({"output_type": "error", "ename": type(exc).__name__, "evalue": str(exc),
                    "traceback": [line.rstrip("\n") for line in tb]},)


def guarded(out):
    """Decorate a callback so an exception in it is shown in ``out``, not lost.

    Figures the callback left open are closed.
    """
    def wrap(fn):
        @functools.wraps(fn)
        def callback(*args, **kwargs):
            open_before = set(plt.get_fignums())
            try:
                return fn(*args, **kwargs)
            except Exception as exc:        # shown to the student, not swallowed
                for num in set(plt.get_fignums()) - open_before:
                    plt.close(num)
                show_error(out, exc)
        return callback
    return wrap


def wire(box, sliders: dict, out, refresh, **extra):
    """Redraw on every change of ``sliders``; give ``box`` the attributes tests use.

    ``box.sliders``, ``box.output``, ``box.refresh``, ``box.last_text`` (and ``extra``
    as further attributes); then draws once, so the widget opens showing its state.
    """
    for s in sliders.values():
        s.observe(refresh, names="value")
    box.sliders, box.output, box.refresh, box.last_text = sliders, out, refresh, ""
    for name, value in extra.items():
        setattr(box, name, value)
    refresh()
    return box
