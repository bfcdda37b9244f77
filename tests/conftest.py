"""Fixtures shared by several test files.

Session-scoped: the robots, scenes and plans are immutable (frozen dataclasses) or only
read by the tests, so one copy serves every test file.  ``tests/browser/conftest.py``
adds the browser fixtures.
"""
import os
import shutil
import sys
import tempfile

import pytest

from scara_lib import flood_fill, load_robot, load_scene, plan

ROBOTS = ["cobra600", "paper_scara"]

# ``--doctest-modules`` (pyproject's addopts) would import this file as a test module
# named ``conftest``, a name ``tests/browser/conftest.py`` already holds in sys.modules
# (neither folder is a package): "import file mismatch".  It has no doctests; it is
# still loaded as a conftest, only not collected as a module.
collect_ignore = ["conftest.py"]


def pytest_configure(config):
    """One symbolic cache for the run, of its own (:func:`scara_lib.symbolic.cache_dir`).

    The first process that derives the kinematics (a worker, a notebook's kernel) keeps
    sympy's results there and every later one reads them back, about 1.5 s less each;
    the user's own cache is neither read nor written, so no earlier run can decide what
    this one computes.  Set before pytest-xdist starts its workers and the kernels
    their processes: they inherit it.
    """
    if hasattr(config, "workerinput") or "SCARA_LIB_CACHE_DIR" in os.environ:
        return
    config._scara_cache = tempfile.mkdtemp(prefix="scara-symbolic-")
    os.environ["SCARA_LIB_CACHE_DIR"] = config._scara_cache


def pytest_unconfigure(config):
    where = getattr(config, "_scara_cache", None)
    if where is not None:
        os.environ.pop("SCARA_LIB_CACHE_DIR", None)
        shutil.rmtree(where, ignore_errors=True)


@pytest.hookimpl(optionalhook=True)
def pytest_xdist_make_scheduler(config, log):
    """pyproject's ``--dist loadscope``, with every test of ``tests/browser`` one unit.

    Each unit goes to one worker whole (a notebook's cells, a test module).  The browser
    tests of three modules would otherwise start a JupyterLab server and a Chromium on each
    worker they land on; as one unit they share one of each, and one JupyterLab page.
    """
    if config.getvalue("dist") != "loadscope":
        return None
    from xdist.scheduler import LoadScopeScheduling

    class BrowserTogether(LoadScopeScheduling):
        def _split_scope(self, nodeid: str) -> str:
            if nodeid.startswith("tests/browser/"):
                return "tests/browser"
            return super()._split_scope(nodeid)

    return BrowserTogether(config, log)


#: the units handed out right after the browser tests (see ``pytest_collection_modifyitems``)
WAITING_UNITS = ("tests/test_selfcheck_limits.py",)


def pytest_collection_modifyitems(config, items):
    """The self-check limit tests, right after the browser tests.

    They wait for deadlines by design (a minute of waiting, a quarter of it on a core): beside
    the browser tests, whose Chromium, JupyterLab and kernel keep a core busy, that wait
    costs the run nothing; at the end of the run it was a minute of one idle core.
    pytest-xdist hands the units out in this order (pyproject: ``--no-loadscope-reorder``).
    """
    waiting = [it for it in items if it.nodeid.split("::")[0] in WAITING_UNITS]
    if not waiting:
        return
    rest = [it for it in items if it.nodeid.split("::")[0] not in WAITING_UNITS]
    browser = [i for i, it in enumerate(rest) if it.nodeid.startswith("tests/browser/")]
    at = browser[-1] + 1 if browser else 0
    items[:] = rest[:at] + waiting + rest[at:]


def _close_all_figures():
    plt = sys.modules.get("matplotlib.pyplot")       # not imported here: a test that draws nothing pays nothing
    if plt is not None:
        plt.close("all")


@pytest.fixture(autouse=True)
def _no_figure_left_open():
    """Every test starts with no pyplot figure open and leaves none.  Several tests assert that a
    widget closed its figures (``plt.get_fignums() == []``); with pytest-xdist any item may run
    before them in the same worker, and a figure it left open failed them (seen once in a fresh
    clone: test_widget_cspace after the doctest of ``draw_manipulability``, which did not close
    its figure, and doctests are outside this folder's fixtures)."""
    _close_all_figures()
    yield
    _close_all_figures()


@pytest.fixture(scope="session", params=ROBOTS)
def robot(request):
    """Each robot of ``data/robots`` used by the tests, in turn."""
    return load_robot(request.param)


@pytest.fixture(scope="session")
def cobra():
    """The Adept Cobra 600 (θ1 ±105°, θ2 ±157.5°, d in [0, 0.21] m)."""
    return load_robot("cobra600")


@pytest.fixture(scope="session")
def paper_robot():
    """The teaching SCARA after the paper's Figs. 7-8 (θ1, θ2 ±170°, d in [0, 0.3] m)."""
    return load_robot("paper_scara")


@pytest.fixture(scope="session")
def fig08_scene():
    return load_scene("fig08_environment")


def _planned(scene_name):
    scene = load_scene(scene_name)
    robot = load_robot(scene.robot)
    return robot, scene, plan(robot, scene)


@pytest.fixture(scope="session")
def fig08():
    """(robot, scene, plan result) of ``fig08_environment``."""
    return _planned("fig08_environment")


@pytest.fixture(scope="session")
def fig15():
    """(robot, scene, plan result) of ``fig15_elbow_change``."""
    return _planned("fig15_elbow_change")


def _iteration_line(world, k, **kwargs):
    r = flood_fill(world, max_iterations=k, **kwargs)
    line = f"iteration k = {k}: {r.n_reached} cells reached, frontier {len(r.frontiers[-1])}"
    if r.reached and r.iterations == k:
        line += "; destination reached"
    return line


@pytest.fixture(scope="session")
def expected_iteration_line():
    """``f(world, k, **flood_fill_kwargs)``: the line a flood-fill widget must print at
    iteration ``k``, computed independently of the widgets' ``iteration_line``: a fill
    stopped after ``k`` iterations (``max_iterations=k``), formatted here by hand."""
    return _iteration_line
