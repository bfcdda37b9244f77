"""Binder: repo2docker's own plan for this repository, and its install steps replayed.

repo2docker (what mybinder.org builds images with) is run with ``--no-build --no-run
--debug``: it detects the Python and prints the Dockerfile it would build, offline and
without Docker.  The tests read that plan (one Python, the one of binder/runtime.txt;
one pip step, binder/requirements.txt, run after the whole repository is copied in; no
second, non-editable ``pip install .``), then replay its pip steps in a fresh venv of
that Python, from a copy of the checkout as the image's home folder, and check that
the library works there the way the notebooks use it.

Slow (a venv and the whole quick-start install, ~1-2 min) and it needs the package
index: run by ``.ci/run`` (``pytest tests/ecosystem``), not by the README's command.
repo2docker itself is taken from ``SCARA_REPO2DOCKER`` or PATH, else installed into a
temporary venv (``jupyter-repo2docker==REPO2DOCKER``).  Without it, or without an
interpreter of the runtime's version, the tests are skipped, unless
``SCARA_ECOSYSTEM=1`` (CI) makes that a failure.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import textwrap
import venv
from dataclasses import dataclass
from pathlib import Path

import pytest
from packaging.version import Version

from _interpreters import find_interpreter
from test_versions import pins_for

ROOT = Path(__file__).resolve().parents[2]
#: the repo2docker release the plan is checked against (mybinder.org's of 2026-04)
REPO2DOCKER = "2026.4.0"
PIP = "${KERNEL_PYTHON_PREFIX}/bin/pip"
#: not copied into the replay's image folder (what a clean clone does not have)
_IGNORE_NAMES = (".git", ".venv*", "__pycache__", "*.pyc", "*.egg-info",
                 "build", "dist", ".ipynb_checkpoints", ".pytest_cache")
_IGNORE = shutil.ignore_patterns(*_IGNORE_NAMES)


def _missing(reason: str):
    if os.environ.get("SCARA_ECOSYSTEM") == "1":
        pytest.fail(reason)
    pytest.skip(reason)


def _clean_env() -> dict[str, str]:
    """This process's environment without the venv and pip settings of the test run."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("PYTHON", "VIRTUAL_ENV", "PIP_REQUIRE", "COV_CORE"))}
    env["MPLBACKEND"] = "Agg"
    return env


def runtime_python() -> str:
    """``3.11`` from binder/runtime.txt (``python-3.11``)."""
    text = (ROOT / "binder" / "runtime.txt").read_text().strip()
    m = re.fullmatch(r"python-(3\.\d+)", text)
    assert m, f"binder/runtime.txt: {text!r} is not python-3.X"
    return m.group(1)


@dataclass
class Plan:
    log: str          # what repo2docker printed, the Dockerfile included
    python: str       # "3.11": the conda environment it builds
    lines: list[str]  # the Dockerfile, joined continuation lines

    def runs(self, pattern: str) -> list[tuple[int, str]]:
        return [(i, l) for i, l in enumerate(self.lines) if l.startswith("RUN ") and re.search(pattern, l)]


@pytest.fixture(scope="module")
def repo2docker(tmp_path_factory) -> str:
    exe = os.environ.get("SCARA_REPO2DOCKER") or shutil.which("repo2docker")
    if exe:
        return exe
    env_dir = tmp_path_factory.mktemp("r2d") / "venv"
    venv.create(env_dir, with_pip=True)
    proc = subprocess.run([str(env_dir / "bin" / "python"), "-m", "pip", "install", "-q",
                           f"jupyter-repo2docker=={REPO2DOCKER}"],
                          capture_output=True, text=True, timeout=600, env=_clean_env())
    if proc.returncode != 0:
        _missing(f"could not install jupyter-repo2docker {REPO2DOCKER}: {proc.stderr[-500:]}")
    return str(env_dir / "bin" / "repo2docker")


def plan_of(repo2docker: str, folder: Path) -> Plan:
    proc = subprocess.run([repo2docker, "--no-build", "--no-run", "--debug", "."], cwd=folder,
                          capture_output=True, text=True, timeout=300, env=_clean_env())
    log = proc.stdout + proc.stderr
    assert proc.returncode == 0, log
    m = re.search(r"Building conda environment for python=(\d+\.\d+)", log)
    assert m, log
    dockerfile = log[log.index("FROM "):]
    lines = re.sub(r"\\\n\s*", " ", dockerfile).splitlines()
    return Plan(log=log, python=m.group(1), lines=[l.strip() for l in lines])


@pytest.fixture(scope="module")
def plan(repo2docker) -> Plan:
    return plan_of(repo2docker, ROOT)


def test_without_binder_folder_repo2docker_would_guess_and_install_twice(repo2docker, tmp_path):
    """What binder/ is for (and that the checks below can fail): the issue's two failures."""
    bare = tmp_path / "repo"
    shutil.copytree(ROOT, bare, ignore=shutil.ignore_patterns("binder", *_IGNORE_NAMES))
    guessed = plan_of(repo2docker, bare)
    assert "Python version unspecified" in guessed.log and guessed.python == "3.10"
    assert [l.split("/bin/pip ", 1)[1] for _, l in guessed.runs(r"/bin/pip install")] == [
        'install --no-cache-dir -r "requirements.txt"', "install --no-cache-dir ."]


def test_repo2docker_uses_the_runtime_python(plan):
    assert plan.python == runtime_python()
    assert "Python version unspecified" not in plan.log  # not guessed from requires-python
    # the image's environment is repo2docker's lock file of that Python (its file name
    # escaped in the build context as repo2docker does: "." -> "-2e", "-" -> "-2d")
    lock = "".join(c if c.isalnum() else f"-{ord(c):02x}"
                   for c in f"environment.py-{plan.python}-linux-64.lock")
    assert any(l.startswith("COPY ") and lock in l and l.endswith(" /tmp/env/environment.lock")
               for l in plan.lines), lock


def test_repo2docker_installs_once_from_binder_requirements_after_copying_the_repo(plan):
    pip_runs = plan.runs(r"/bin/pip install")
    assert [l for _, l in pip_runs] == [f'RUN {PIP} install --no-cache-dir -r "binder/requirements.txt"']
    assert not plan.runs(r"pip install( --no-cache-dir)? \.\s*$")   # no wheel replacing `-e .`
    (copy_at,) = [i for i, l in enumerate(plan.lines) if re.fullmatch(r"COPY \S+ src/ \$\{REPO_DIR\}/", l)]
    assert copy_at < pip_runs[0][0], "requirements.txt's `-e .` needs the whole repository in place"
    workdir = [l for l in plan.lines[:pip_runs[0][0]] if l.startswith("WORKDIR ")]
    assert workdir[-1] == "WORKDIR ${REPO_DIR}"                   # pip runs from the root


CHILD = textwrap.dedent("""
    import json, sys
    from importlib.metadata import version
    import scara_lib
    from scara_lib import load_robot, load_scene, plan
    from scara_lib.data import DATA_DIR
    robot = load_robot("cobra600")
    scene = load_scene("fig08_environment")
    result = plan(load_robot(scene.robot), scene)
    print(json.dumps({"file": scara_lib.__file__, "data": str(DATA_DIR), "a": robot.a,
                      "reached": bool(result.reached), "prefix": sys.prefix,
                      "versions": {p: version(p) for p in
                                   ("ipywidgets", "jupyterlab", "ipykernel", "numpy", "nbval")}}))
""")

NOTEBOOK_CELL = "import scara_lib; print(scara_lib.__file__); print(scara_lib.load_robot('cobra600').a)"


def test_replayed_install_gives_the_checkouts_library_with_its_data(plan, tmp_path):
    python = find_interpreter(plan.python)
    if python is None:
        _missing(f"no Python {plan.python} here (pyenv install {plan.python})")
    home = tmp_path / "home" / "jovyan"              # ${REPO_DIR}: the repository, copied in
    shutil.copytree(ROOT, home, ignore=_IGNORE)
    env_dir = tmp_path / "srv" / "conda" / "envs" / "notebook"
    proc = subprocess.run([python, "-m", "venv", str(env_dir)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    py = env_dir / "bin" / "python"
    env = _clean_env() | {"KERNEL_PYTHON_PREFIX": str(env_dir), "NB_PYTHON_PREFIX": str(env_dir)}
    for _, line in plan.runs(r"/bin/pip install"):
        # repo2docker's command as planned, but keeping pip's cache (CI runs it often)
        cmd = line.removeprefix("RUN ").replace(" --no-cache-dir", "") + " -q"
        step = subprocess.run(["bash", "-c", cmd], cwd=home, capture_output=True, text=True,
                              timeout=900, env=env)
        assert step.returncode == 0, f"{cmd}\n{step.stdout[-3000:]}\n{step.stderr[-3000:]}"

    check = subprocess.run([str(py), "-m", "pip", "check"], capture_output=True, text=True, env=env)
    assert check.returncode == 0, check.stdout + check.stderr

    work = tmp_path / "elsewhere"                     # not the repository: nothing on sys.path
    work.mkdir()
    out = subprocess.run([str(py), "-I", "-c", CHILD], cwd=work, capture_output=True,
                         text=True, timeout=300, env=env)
    assert out.returncode == 0, out.stdout + out.stderr
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert Path(got["prefix"]).resolve() == env_dir.resolve()
    assert Path(got["file"]).resolve() == (home / "scara_lib" / "__init__.py").resolve()  # editable
    assert Path(got["data"]).resolve() == (home / "data").resolve()
    assert got["reached"] is True
    assert got["a"] == pytest.approx(0.325)           # the Cobra 600's link 1, from data/robots
    # the quick start's pins for that Python (tests/ecosystem/test_versions.py reads them)
    pins = pins_for(ROOT / "requirements.txt", plan.python)
    assert {p: Version(v) for p, v in got["versions"].items()} == {p: pins[p] for p in got["versions"]}

    # a notebook's kernel (started in notebooks/, as JupyterLab does) sees the same library
    nb = subprocess.run(
        [str(py), "-c", textwrap.dedent(f"""
            import nbformat
            from nbclient import NotebookClient
            nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell({NOTEBOOK_CELL!r})])
            NotebookClient(nb, kernel_name="python3", timeout=120,
                           resources={{"metadata": {{"path": {str(home / 'notebooks')!r}}}}}).execute()
            print("".join(o["text"] for o in nb.cells[0].outputs if o["output_type"] == "stream"))
        """)], cwd=home / "notebooks", capture_output=True, text=True, timeout=300, env=env)
    assert nb.returncode == 0, nb.stdout + nb.stderr
    file, a = nb.stdout.strip().splitlines()
    assert Path(file).resolve() == (home / "scara_lib" / "__init__.py").resolve()
    assert float(a) == pytest.approx(0.325)
