"""Driving a notebook in JupyterLab with playwright: compose, open, run all, move widgets, read.

**What is executed.**  The tests never open a course notebook itself and run it all: nbval
already executes every notebook once per test run (``pytest`` with the pyproject's
``--nbval``); running each one a second time here, only to reach its widgets, made the
README's test command too slow for its budget (under 5 minutes).  Instead
:func:`widget_notebook` writes a *small notebook* into the lab server's temporary copy of
``notebooks/``: one set-up cell written by the test, which defines exactly the names the
widget cells use, built by the same library calls as the notebook (e.g. ``ring =
load_scene("cobra600_elbow_ring"); cobra = load_robot(ring.robot)``), then the notebook's
own widget cell(s), copied verbatim from ``notebooks/NN_*.ipynb`` (found by a marker such
as ``"real_arm_widget("``), so that a change of a widget cell is what gets tested.
A widget cell that reads a name the set-up does not define fails the test with a message
naming it, once before the browser opens (a static check of the sources) and again at run
time (a ``NameError`` in the cell, :func:`run_notebook`).

Everything waits explicitly (``wait_for_function`` / a short polling loop with a
deadline); nothing relies on a fixed sleep.
"""
from __future__ import annotations

import builtins
import itertools
import json
import re
import symtable
import time
from pathlib import Path
from typing import Callable, Sequence

import nbformat
import pytest

TIMEOUT_MS = 60_000
#: the course's notebooks (the widget cells are read from here, at test time)
NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"
#: the small notebooks of :func:`widget_notebook` are called ``_widgets_<source notebook>``
WIDGET_PREFIX = "_widgets_"
#: names a kernel defines without an import (IPython's own); everything else a cell reads
#: must come from the set-up cell or the widget cells
_KERNEL_NAMES = frozenset(dir(builtins)) | {"display", "get_ipython", "In", "Out", "exit", "quit",
                                            "_", "__", "___", "_ih", "_oh", "_dh", "_i", "_ii", "_iii"}
_workspace_ids = itertools.count(1)

# JS: the current notebook panel, or null
_PANEL_JS = """
(() => {
  const p = window.jupyterapp && window.jupyterapp.shell && window.jupyterapp.shell.currentWidget;
  return (p && p.content && p.content.widgets && p.sessionContext) ? p : null;
})
"""

# JS: the open notebook's code cells as [{source, count}]
_CELLS_JS = f"""
(() => {{
  const panel = {_PANEL_JS}();
  if (!panel) return null;
  return panel.content.widgets
    .filter(c => c.model.type === 'code')
    .map(c => ({{source: c.model.sharedModel.getSource(),
                 count: c.model.executionCount}}));
}})
"""


def _command(page, command: str) -> None:
    """Start a JupyterLab command without awaiting its promise (``evaluate`` has no
    timeout: a command that never settles, e.g. behind a dialog, would hang the test)."""
    page.evaluate("(cmd) => { window.jupyterapp.commands.execute(cmd); }", command)


#: run in the shared kernel after each test: no widget, figure or name of one test is seen by
#: the next (``%reset -f`` empties the namespace; the modules stay imported, which is the point)
_RESET = ("import ipywidgets as _w, matplotlib.pyplot as _plt\n"
          "_w.Widget.close_all(); _plt.close('all')\n"
          "%reset -f\n")


def use_shared_kernel(server, name: str) -> None:
    """Give notebook ``name`` the kernel the tests share, before JupyterLab opens it.

    Each test's notebook used to start a kernel of its own, which then imported numpy,
    matplotlib, sympy and ``scara_lib`` again: about 2 s of a core per test.  One kernel
    serves them all instead: its session is moved to ``name`` (JupyterLab, finding a
    session at the path it opens, connects the notebook to that session's kernel), and
    after each test :func:`reset_shared_kernel` empties it.  The first test starts it.
    """
    if server.kernel_id is not None:
        for s in server.api("/api/sessions"):
            if s["kernel"]["id"] == server.kernel_id:
                server.api(f"/api/sessions/{s['id']}", method="PATCH", body={"path": name, "name": name})
                return
    s = server.api("/api/sessions", method="POST",
                   body={"path": name, "name": name, "type": "notebook", "kernel": {"name": "python3"}})
    server.kernel_id = s["kernel"]["id"]


def reset_shared_kernel(server, timeout: float = 30.0) -> None:
    """Empty the shared kernel (:data:`_RESET`); stop it if that fails, so that the next
    test starts a fresh one rather than inherit a kernel in an unknown state."""
    if server.kernel_id is None:
        return
    from jupyter_client import BlockingKernelClient
    kc = None
    try:
        kc = BlockingKernelClient(connection_file=str(server.runtime / f"kernel-{server.kernel_id}.json"))
        kc.load_connection_file()
        kc.start_channels()
        reply = kc.execute_interactive(_RESET, timeout=timeout, output_hook=lambda msg: None)
        if reply["content"]["status"] != "ok":
            raise RuntimeError(f"the reset failed: {reply['content']}")
    except Exception:
        try:
            server.api(f"/api/kernels/{server.kernel_id}", method="DELETE")
        except Exception:
            pass
        server.kernel_id = None
    finally:
        if kc is not None:
            kc.stop_channels()


def open_notebook(page, server, name: str) -> None:
    """Open ``name`` on the tests' shared kernel (:func:`use_shared_kernel`) and wait for the
    kernel to be idle.

    A page that already runs JupyterLab (the tests share one, ``conftest.page``) opens it with
    ``docmanager:open`` after :func:`close_documents`: loading JupyterLab itself again took
    about 3 s a test.  A fresh page loads JupyterLab in a new, empty workspace.
    """
    loaded = page.url.startswith(server.base_url) and page.evaluate("() => !!window.jupyterapp")
    if loaded:
        close_documents(page)
    use_shared_kernel(server, name)
    if loaded:
        page.evaluate("(path) => { window.jupyterapp.commands.execute('docmanager:open', {path}); }", name)
    else:
        ws = f"browser-test-{next(_workspace_ids)}"
        page.goto(server.url(f"/lab/workspaces/{ws}/tree/{name}"), wait_until="domcontentloaded")
    page.wait_for_function(f"(path) => {{ const p = {_PANEL_JS}(); return p !== null && p.context.path === path; }}",
                           arg=name, timeout=TIMEOUT_MS)
    page.locator(".jp-Notebook").first.wait_for(state="visible", timeout=TIMEOUT_MS)
    wait_kernel_idle(page)


def close_documents(page) -> None:
    """Close every document and panel of the page's JupyterLab without a "save?" dialog
    (a notebook that ran is modified: it is marked clean first; the files are the tests'
    own copies) and wait until none is left."""
    page.evaluate("""() => {
      const app = window.jupyterapp;
      for (const w of Array.from(app.shell.widgets('main'))) {
        if (w.context && w.context.model) { w.context.model.dirty = false; }
      }
      app.commands.execute('application:close-all');
    }""")
    page.wait_for_function("""() => Array.from(window.jupyterapp.shell.widgets('main'))
                                 .every(w => !w.context && !w.node.classList.contains('jp-LogConsolePanel'))""",
                           timeout=TIMEOUT_MS)


def wait_kernel_idle(page, timeout: float = TIMEOUT_MS / 1000) -> None:
    """Wait until the notebook's kernel runs and is idle.

    The toolbar's ``.jp-Notebook-ExecutionIndicator`` says ``idle`` already *before*
    a kernel exists, so the session itself is asked too.  A "Select Kernel" dialog
    (JupyterLab shows it when the kernel specs arrive late) is accepted: its
    preselected choice is the notebook's own kernel, the venv's python3.
    """
    def state():
        st = page.evaluate(f"""() => {{
          const p = {_PANEL_JS}();
          const k = p && p.sessionContext.session && p.sessionContext.session.kernel;
          const dlg = document.querySelector('.jp-Dialog');
          const ind = document.querySelector('.jp-Notebook-ExecutionIndicator[data-status="idle"]');
          return {{ready: !!(p && p.sessionContext.isReady), kernel: k ? k.name : null,
                   status: k ? k.status : null, indicator: ind !== null,
                   dialog: dlg ? dlg.innerText : null}};
        }}""")
        if st["dialog"] and "Select Kernel" in st["dialog"]:
            page.locator(".jp-Dialog .jp-mod-accept").click()
        return (st["ready"] and st["status"] == "idle" and st["indicator"]
                and not st["dialog"]), st
    wait_until(state, "an idle kernel", timeout=timeout, poll=0.1)


def run_all(page) -> None:
    """Clear the stored outputs, run all cells, wait until every code cell has run.

    Clearing first matters: the stored notebook already carries execution counts and
    outputs, which would satisfy the wait (and the checks) before anything ran.
    Stops waiting early when a cell shows an error (run-all stops there), so the
    error assertions can report it.
    """
    _command(page, "notebook:clear-all-cell-outputs")
    page.wait_for_function(
        f"() => {_CELLS_JS}().every(c => c.count === null)", timeout=TIMEOUT_MS)
    _command(page, "notebook:run-all-cells")
    page.wait_for_function(
        f"""() => {{
          const cells = {_CELLS_JS}();
          const done = cells.filter(c => c.source.trim() !== '').every(c => c.count !== null);
          const p = {_PANEL_JS}();
          const k = p.sessionContext.session && p.sessionContext.session.kernel;
          const idle = k && k.status === 'idle' && document.querySelector(
              '.jp-Notebook-ExecutionIndicator[data-status="idle"]') !== null;
          const err = document.querySelector('.jp-Notebook .jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]');
          const failed = err !== null && /Traceback|Error/.test(err.textContent);
          return idle && (done || failed);
        }}""", timeout=TIMEOUT_MS)


def run_notebook(page, server, name: str) -> None:
    """Open ``name``, run all its cells, and fail unless every code cell ran without an error.

    A ``NameError`` gets its own message: in a notebook of :func:`widget_notebook` it means
    that a widget cell reads a name the test's set-up cell does not define.
    """
    open_notebook(page, server, name)
    run_all(page)
    errs = error_outputs(page)
    undefined = sorted({m for e in errs for m in re.findall(r"NameError: name '(\w+)' is not defined", e)})
    if undefined:
        raise AssertionError(
            f"{name}: a widget cell reads {', '.join(map(repr, undefined))}, which the test's set-up cell "
            f"does not define (add it to the set-up, built as the notebook builds it):\n"
            + "\n----\n".join(e[:3000] for e in errs))
    assert_no_errors(page)
    missing = not_run_cells(page)
    assert not missing, f"cells that did not run: {missing}"


# ------------------------------------------------------- the notebooks the tests run
def _read_notebook(path: Path, timeout: float = 20.0):
    """``nbformat.read`` of ``path``, retried for a while: another process may be rewriting
    the notebook (an editor's save, a re-execution) and leave it half-written for a moment."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            return nbformat.read(path, as_version=4)
        except (json.JSONDecodeError, nbformat.reader.NotJSONError, nbformat.ValidationError):
            if time.monotonic() > deadline:
                raise
            time.sleep(0.2)


def widget_cells(source: Path, markers: Sequence[str]) -> list[str]:
    """The sources, verbatim, of the code cells of ``source`` that contain each marker
    (one cell per marker, exactly one, in the order of ``markers``)."""
    nb = _read_notebook(source)
    code = [(i, c.source) for i, c in enumerate(nb.cells) if c.cell_type == "code"]
    found = []
    for marker in markers:
        hits = [(i, src) for i, src in code if marker in src]
        assert len(hits) == 1, (f"notebooks/{source.name}: expected one code cell containing {marker!r} "
                                f"(the widget cell), found cells {[i for i, _ in hits]}")
        found.append(hits[0][1])
    return found


def as_python(source: str) -> str:
    """A cell's source as plain Python (IPython's ``%magic`` lines become calls)."""
    from IPython.core.inputtransformer2 import TransformerManager
    return TransformerManager().transform_cell(source)


def _names(source: str) -> tuple[set[str], set[str]]:
    """(names the code defines at module level, module-level names it reads), by ``symtable``."""
    top = symtable.symtable(as_python(source), "<cell>", "exec")
    defined = {s.get_name() for s in top.get_symbols() if s.is_assigned() or s.is_imported()}
    read: set[str] = set()

    def walk(table):
        for s in table.get_symbols():
            if s.is_referenced() and (table is top or s.is_global()):
                read.add(s.get_name())
        for child in table.get_children():
            walk(child)
    walk(top)
    return defined, read


def check_setup_names(setup: str, cells: Sequence[str], where: str = "the widget cells") -> None:
    """Fail unless ``setup`` defines exactly the names ``cells`` read and do not define
    themselves: none missing (named in the message), none unused."""
    set_def, set_read = _names(setup)
    own = sorted(set_read - set_def - _KERNEL_NAMES)
    if own:
        raise AssertionError(f"the test's set-up cell reads {', '.join(map(repr, own))} without defining "
                             f"it; the set-up is:\n{setup}")
    cells_def, cells_read = set(), set()
    for src in cells:
        d, r = _names(src)
        cells_read |= r - cells_def         # a name a cell reads before a later cell defines it counts
        cells_def |= d
    missing = sorted(cells_read - cells_def - set_def - _KERNEL_NAMES)
    if missing:
        raise AssertionError(f"{where} read {', '.join(map(repr, missing))}, which the test's set-up cell does "
                             f"not define; the set-up is:\n{setup}")
    unused = sorted(set_def - set_read - cells_read)
    if unused:
        raise AssertionError(f"the test's set-up cell defines {', '.join(map(repr, unused))}, which {where} "
                             f"do not use; the set-up is:\n{setup}")


def widget_notebook(server, source_name: str, setup: str, markers: Sequence[str]) -> str:
    """Write the small notebook a widget test runs; return its name (in ``server.root``).

    Its cells: ``setup`` (written by the test; omitted when empty), then the code cells of
    ``notebooks/<source_name>`` that contain each of ``markers``, verbatim (see the module
    docstring).  Skips the test when the source notebook does not exist; fails when a marker
    does not find exactly one cell, or when the set-up does not define exactly the names
    the widget cells read (:func:`check_setup_names`).
    """
    source = NOTEBOOKS / source_name
    if not source.exists():
        pytest.skip(f"notebooks/{source_name} does not exist yet")
    cells = widget_cells(source, markers)
    check_setup_names(setup, cells, where=f"the widget cells of notebooks/{source_name}")
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = ([nbformat.v4.new_code_cell(setup.strip())] if setup.strip() else []) + \
        [nbformat.v4.new_code_cell(src) for src in cells]
    name = WIDGET_PREFIX + source_name
    nbformat.write(nb, Path(server.root) / name)
    return name


def error_outputs(page) -> list[str]:
    """Texts of outputs that show an error: stderr with Traceback/Error, or any Traceback."""
    return page.evaluate("""() => {
      const found = [];
      for (const el of document.querySelectorAll(
            '.jp-Notebook .jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]')) {
        if (/Traceback|Error/.test(el.textContent)) found.push(el.textContent);
      }
      for (const el of document.querySelectorAll(
            '.jp-Notebook .jp-OutputArea-output, .jp-Notebook .widget-output')) {
        if (/Traceback/.test(el.textContent) && !found.includes(el.textContent))
          found.push(el.textContent);
      }
      // a widget that failed to render shows this instead of the widget
      for (const el of document.querySelectorAll('.jp-Notebook .jp-RenderedText')) {
        if (/Error displaying widget|Error rendering/.test(el.textContent)) found.push(el.textContent);
      }
      return found;
    }""")


def assert_no_errors(page) -> None:
    errs = error_outputs(page)
    assert not errs, "the notebook shows errors:\n" + "\n----\n".join(e[:3000] for e in errs)


def not_run_cells(page) -> list[str]:
    cells = page.evaluate(_CELLS_JS) or []
    return [c["source"][:80] for c in cells if c["source"].strip() and c["count"] is None]


# --------------------------------------------------------------------------- widgets
def _page_of(scope):
    """The page of a locator (``has=`` locators must be built from the page)."""
    from playwright.sync_api import Locator
    return scope.page if isinstance(scope, Locator) else scope


def slider(scope, label: str):
    """The ``.widget-slider`` inside ``scope`` (a page or a cell) whose description is
    ``label`` (exactly one)."""
    loc = scope.locator(".widget-slider").filter(
        has=_page_of(scope).locator(".widget-label", has_text=re.compile(rf"^\s*{re.escape(label)}\s*$")))
    loc.first.wait_for(state="visible", timeout=TIMEOUT_MS)
    n = loc.count()
    assert n == 1, f"expected one slider labelled {label!r}, found {n}"
    return loc


def cell_of(page, widget):
    """The notebook cell that contains ``widget`` (a locator)."""
    return page.locator(".jp-Cell").filter(has=widget)


def press(slider_loc, key: str, times: int = 1) -> None:
    """Focus the slider's handle and press ``key`` (ArrowRight, ArrowLeft, PageUp, ...)."""
    handle = slider_loc.locator(".noUi-handle[role=slider]")
    handle.focus()
    for _ in range(times):
        handle.press(key)


def type_value(slider_loc, value) -> None:
    """Type ``value`` into the slider's readout and press Enter, as a student would."""
    readout = slider_loc.locator(".widget-readout")
    readout.dblclick()
    readout.press("Control+A")
    readout.press_sequentially(str(value))
    readout.press("Enter")


def readout(slider_loc) -> str:
    """The readout's text, with the typographic minus (U+2212) of d3-format as ``-``."""
    return slider_loc.locator(".widget-readout").inner_text().strip().replace("\u2212", "-")


def output_text(scope) -> str:
    """All printed text of the ``.widget-output`` areas inside ``scope``."""
    return "\n".join(scope.locator(".widget-output .jp-RenderedText pre").all_inner_texts())


def output_images(scope) -> int:
    return scope.locator(".widget-output .jp-RenderedImage img").count()


def wait_until(fn: Callable[[], object], what: str, timeout: float = 60.0, poll: float = 0.05):
    """Call ``fn`` until it returns something truthy; fail with ``what`` and its last value.

    ``fn`` may return ``(ok, detail)``; ``detail`` is shown on timeout.
    """
    deadline = time.monotonic() + timeout
    detail = None
    while True:
        res = fn()
        if isinstance(res, tuple):
            ok, detail = res
        else:
            ok, detail = res, res
        if ok:
            return detail
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout:.0f} s waiting for {what}; "
                                 f"last seen:\n{detail}")
        time.sleep(poll)


def screenshot(page, path) -> None:
    page.screenshot(path=str(path), full_page=True)


def cell_with_source(page, text: str):
    """The notebook cell (locator) whose source contains ``text`` (exactly one)."""
    idx = page.evaluate(f"""(text) => {{
      const p = {_PANEL_JS}();
      return p.content.widgets.map((c, i) => [i, c.model.sharedModel.getSource()])
              .filter(([i, s]) => s.includes(text)).map(([i, s]) => i);
    }}""", text)
    assert len(idx) == 1, f"expected one cell containing {text!r}, found cells {idx}"
    return page.locator(".jp-Notebook .jp-Cell").nth(idx[0])


def dropdown(scope, label: str):
    """The ``<select>`` of the ipywidgets Dropdown labelled ``label`` inside ``scope``."""
    loc = scope.locator(".widget-dropdown").filter(
        has=_page_of(scope).locator(".widget-label", has_text=re.compile(rf"^\s*{re.escape(label)}\s*$")))
    loc.first.wait_for(state="visible", timeout=TIMEOUT_MS)
    assert loc.count() == 1, f"expected one dropdown labelled {label!r}, found {loc.count()}"
    return loc.locator("select")


def image_srcs(scope) -> list[str]:
    return [img.get_attribute("src") or "" for img in
            scope.locator(".widget-output .jp-RenderedImage img").all()]


def output_mimes(scope) -> list[str]:
    """The mime types of the outputs inside the ``.widget-output`` areas of ``scope``
    (for failure messages: what is shown instead of the expected text + picture)."""
    return scope.locator(".widget-output .jp-OutputArea-output").evaluate_all(
        "els => els.map(e => e.dataset.mimeType || e.className)")


def log_console_text(page) -> str:
    """Open JupyterLab's log console for the current notebook and return its text.

    Kernel output that belongs to no cell lands there and nowhere else, notably the
    traceback of an exception raised in a widget's ``observe`` callback (only an
    ``interact`` / ``interactive_output`` callback shows it in the widget's Output).
    Call this last: the log console panel takes the focus.
    """
    _command(page, "logconsole:open")
    panel = page.locator(".jp-LogConsolePanel")
    panel.first.wait_for(state="visible", timeout=TIMEOUT_MS)
    # the entries are rendered right away; wait for the level selector = panel ready
    page.locator(".jp-LogConsolePanel .jp-LogConsole, .jp-LogConsolePanel .jp-OutputArea, "
                 ".jp-LogConsolePanel .jp-LogConsoleListPlaceholder").first.wait_for(
        state="attached", timeout=TIMEOUT_MS)
    entries = page.locator(".jp-LogConsolePanel .jp-OutputArea-output").evaluate_all(
        "els => els.map(e => `[${e.dataset.mimeType || 'output'}] ${e.textContent.trim().slice(0, 2000)}`)")
    return "\n".join(entries)


def wait_changed(scope, before: str, what: str) -> str:
    """Wait until the printed text in ``scope`` differs from ``before`` and one picture
    is shown (a change settled); return the new text."""
    def check():
        text = output_text(scope)
        return text != before and output_images(scope) == 1, (
            f"outputs {output_mimes(scope)}; text {text!r}")
    wait_until(check, what)
    return output_text(scope)


def log_console_count(page) -> int | None:
    """The number of log console messages shown in the status bar, None if absent."""
    txt = page.evaluate("""() => {
      const el = document.querySelector('.jp-LogConsoleStatusItem');
      return el ? el.textContent : null; }""")
    if txt is None:
        return None
    m = re.search(r"\d+", txt)
    return int(m.group()) if m else 0
