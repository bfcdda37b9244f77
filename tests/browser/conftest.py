"""Fixtures for the browser tests: one JupyterLab server and one Chromium per session.

The tests run the notebooks' widget cells in a real JupyterLab (in a temporary *copy*
of ``notebooks/``, so autosave never touches the stored files), move the widgets as
a student would, and read what the page shows.  They do not run the notebooks
themselves: nbval executes each notebook once per test run, and each widget test
opens a small notebook it writes into that copy, a set-up cell of its own and the
notebook's widget cells verbatim (``jlab_driver.widget_notebook``, whose module
docstring says why).

Run them alone with ``pytest tests/browser -q``; exclude them with
``pytest -m "not browser"``.  Without Chromium or playwright they are skipped,
unless ``SCARA_REQUIRE_BROWSER=1`` (CI) makes that a failure.
"""
from __future__ import annotations

import json
import os
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from dataclasses import dataclass
from pathlib import Path

import pytest

import jlab_driver as jd

REPO = Path(__file__).resolve().parents[2]
NOTEBOOKS = REPO / "notebooks"

NO_BROWSER_REASON = ("Chromium not found: install Debian's chromium package "
                     "(apt-get install chromium) to run the browser tests")

CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync",
                 # no host but 127.0.0.1 resolves: nothing can leave the machine, and a
                 # page that asks for another host fails at once instead of waiting
                 "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1"]

SERVER_START_TIMEOUT = 60.0

# screenshots taken during the session, listed in the terminal summary
_SCREENSHOTS: list[tuple[str, Path]] = []


# ----------------------------------------------------------------------------- hooks
def pytest_configure(config):
    config.addinivalue_line(
        "markers", "browser: drives the notebooks' widgets in JupyterLab + headless Chromium "
                   "(tests/browser; deselect with -m 'not browser')")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    rep = outcome.get_result()
    if rep.failed:
        item._scara_failed = True       # the shared page is not reused after it (``page``)
    if rep.when != "call" or not rep.failed:
        return
    page = getattr(item, "_scara_page", None)
    shot_dir = getattr(item, "_scara_shot_dir", None)
    if page is None or shot_dir is None:
        return
    path = Path(shot_dir) / f"FAILED-{_safe(item.name)}.png"
    try:
        page.screenshot(path=str(path), full_page=True)
    except Exception as exc:  # the page may be gone; never hide the real failure
        rep.sections.append(("screenshot", f"could not save a failure screenshot: {exc!r}"))
        return
    record_screenshot(f"failure of {item.nodeid}", path)
    rep.sections.append(("screenshot", f"failure screenshot: {path}"))


def pytest_terminal_summary(terminalreporter):
    if not _SCREENSHOTS:
        return
    terminalreporter.section("browser screenshots")
    for what, path in _SCREENSHOTS:
        terminalreporter.write_line(f"{what}: {path}")


def record_screenshot(what: str, path: Path) -> None:
    _SCREENSHOTS.append((what, Path(path)))


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


# -------------------------------------------------------------------------- fixtures
@pytest.fixture(scope="session")
def browser_required():
    """The one place that decides: run, skip, or (``SCARA_REQUIRE_BROWSER=1``) fail.

    Returns the path of the Chromium executable.
    """
    reason = None
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError as exc:
        reason = f"{NO_BROWSER_REASON} (the playwright package is not importable: {exc})"
    chromium = shutil.which("chromium")
    if reason is None and chromium is None:
        reason = NO_BROWSER_REASON
    if reason is not None:
        if os.environ.get("SCARA_REQUIRE_BROWSER") == "1":
            pytest.fail(f"{reason} [SCARA_REQUIRE_BROWSER=1]", pytrace=False)
        pytest.skip(reason)
    return chromium


@dataclass
class LabServer:
    base_url: str
    token: str
    root: Path          # the temporary copy of notebooks/ the server serves
    log: Path
    proc: subprocess.Popen
    runtime: Path       # the server's runtime dir: the kernels' connection files
    #: the one kernel the tests' notebooks share (``jlab_driver.use_shared_kernel``), once started
    kernel_id: str | None = None

    def url(self, path: str) -> str:
        sep = "&" if "?" in path else "?"
        return f"{self.base_url}{path}{sep}token={self.token}"

    def api(self, path: str, method: str = "GET", body: dict | None = None):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.url(path), method=method, data=data,
                                     headers={"Content-Type": "application/json"} if data else {})
        with urllib.request.urlopen(req, timeout=10) as r:
            body = r.read()
        return json.loads(body) if body else None

    def log_tail(self, n: int = 60) -> str:
        try:
            return "\n".join(self.log.read_text(errors="replace").splitlines()[-n:])
        except OSError:
            return "(no server log)"


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _write_json(path: Path, obj) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(obj, indent=1))


def _isolated_jupyter_dirs(base: Path) -> dict[str, str]:
    """Config, data, runtime and IPython dirs under ``base``, with quiet lab settings."""
    dirs = {name: base / sub for name, sub in [("JUPYTER_CONFIG_DIR", "config"),
                                               ("JUPYTER_DATA_DIR", "data"),
                                               ("JUPYTER_RUNTIME_DIR", "runtime"),
                                               ("IPYTHONDIR", "ipython")]}
    for d in dirs.values():
        d.mkdir(parents=True, exist_ok=True)
    cfg = dirs["JUPYTER_CONFIG_DIR"]
    # no "build recommended" dialog, no announcements / news plugin
    _write_json(cfg / "labconfig" / "page_config.json", {
        "buildCheck": False, "buildAvailable": False,
        "disabledExtensions": {"@jupyterlab/apputils-extension:announcements": True},
    })
    user = cfg / "lab" / "user-settings" / "@jupyterlab"
    _write_json(user / "apputils-extension" / "notification.jupyterlab-settings",
                {"fetchNews": "false", "checkForUpdates": False})
    # every cell and output stays in the DOM (no virtual scrolling of the notebook)
    _write_json(user / "notebook-extension" / "tracker.jupyterlab-settings",
                {"windowingMode": "none", "autoStartDefaultKernel": True})
    return {k: str(v) for k, v in dirs.items()}


@pytest.fixture(scope="session")
def lab_server(browser_required, tmp_path_factory):
    """One JupyterLab for the session, serving a temporary copy of ``notebooks/``."""
    base = tmp_path_factory.mktemp("jupyterlab")
    root = base / "notebooks"
    if NOTEBOOKS.is_dir():
        shutil.copytree(NOTEBOOKS, root, ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
    else:
        root.mkdir()
    env = dict(os.environ)
    env.update(_isolated_jupyter_dirs(base))
    # the venv's kernelspec and the ipywidgets lab extension (share/jupyter/labextensions)
    share = str(Path(sys.prefix) / "share" / "jupyter")
    env["JUPYTER_PATH"] = os.pathsep.join([share] + [p for p in env.get("JUPYTER_PATH", "").split(os.pathsep) if p])
    for var in ("JUPYTER_TOKEN", "JUPYTER_PREFER_ENV_PATH"):
        env.pop(var, None)
    env.pop("MPLBACKEND", None)   # Agg would stop the kernel from displaying figures
    port = _free_port()
    token = secrets.token_hex(24)
    cmd = [sys.executable, "-m", "jupyterlab", "--no-browser", "--allow-root",
           "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}",
           "--ServerApp.port_retries=0",
           f"--IdentityProvider.token={token}",
           "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
           "--LabApp.news_url=None",
           "--LabApp.expose_app_in_browser=True",
           f"--ServerApp.root_dir={root}"]
    log = base / "jupyterlab.log"
    logf = open(log, "wb")
    proc = subprocess.Popen(cmd, cwd=root, env=env, stdout=logf, stderr=subprocess.STDOUT)
    server = LabServer(base_url=f"http://127.0.0.1:{port}", token=token, root=root,
                       log=log, proc=proc, runtime=Path(env["JUPYTER_RUNTIME_DIR"]))
    try:
        deadline = time.monotonic() + SERVER_START_TIMEOUT
        while True:
            if proc.poll() is not None:
                raise RuntimeError(f"JupyterLab exited with code {proc.returncode}:\n{server.log_tail()}")
            try:
                server.api("/api/status")
                break
            except (urllib.error.URLError, ConnectionError, OSError):
                if time.monotonic() > deadline:
                    raise RuntimeError(f"JupyterLab not ready after {SERVER_START_TIMEOUT:.0f} s:\n"
                                       f"{server.log_tail()}")
                time.sleep(0.1)
        yield server
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=15)
        logf.close()


@pytest.fixture(scope="session")
def browser(browser_required):
    """One headless Chromium (the system one, never a downloaded browser)."""
    from playwright.sync_api import sync_playwright
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=browser_required, args=CHROMIUM_ARGS)
        try:
            yield b
        finally:
            b.close()


@pytest.fixture(scope="session")
def screenshot_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("screenshots")


@pytest.fixture(scope="session")
def lab_context(browser, lab_server):
    """One browser context for the JupyterLab tests: its HTTP cache keeps JupyterLab's
    scripts, so each test's page loads them once, not once per test (a fresh context per
    test cost about 2 s of CPU each).  Each test still gets its own page and workspace."""
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    context.set_default_timeout(60_000)
    try:
        yield context
    finally:
        context.close()


@pytest.fixture(scope="session")
def _lab_pages(lab_context):
    """The page the JupyterLab tests share, once opened (``[]`` before the first test)."""
    pages: list = []
    yield pages
    for pg in pages:
        pg.close()


@pytest.fixture
def page(request, lab_context, lab_server, screenshot_dir, _lab_pages):
    """The JupyterLab page; only 127.0.0.1 can be reached (Chromium's own resolver refuses every
    other host: ``--host-resolver-rules`` in ``CHROMIUM_ARGS``, no request goes through Python).

    The tests share one page, so JupyterLab loads once (about 3 s of a core a test):
    each test's notebook is opened in it after the last one's documents were closed
    (``jlab_driver.open_notebook``).  After a failed test the page is closed, and the
    next test starts on a fresh one, so no failure leaves a dialog or a half-open panel
    to the next.
    """
    if not _lab_pages:
        pg = lab_context.new_page()
        # the handler reads the attribute each time: each test gets its own list below
        pg.on("pageerror", lambda exc, pg=pg: pg.scara_page_errors.append(str(exc)))
        _lab_pages.append(pg)
    pg = _lab_pages[0]
    pg.scara_page_errors = []
    request.node._scara_page = pg
    request.node._scara_shot_dir = screenshot_dir
    try:
        yield pg
    finally:
        fresh = getattr(request.node, "_scara_failed", False)
        if not fresh:
            try:
                jd.close_documents(pg)
            except Exception:
                fresh = True
        if fresh:
            _lab_pages.clear()
            pg.close()
        # the shared kernel is emptied for the next test (or stopped, if that fails); any
        # other kernel is stopped: later notebooks get the machine to themselves
        jd.reset_shared_kernel(lab_server)
        try:
            for s in lab_server.api("/api/sessions"):
                if s["kernel"]["id"] != lab_server.kernel_id:
                    lab_server.api(f"/api/sessions/{s['id']}", method="DELETE")
        except Exception:
            pass
