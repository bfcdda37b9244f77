"""The repository keeps its promises: the quick start, CI and pinned versions."""
import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def quick_start_commands():
    text = (ROOT / "README.md").read_text()
    quick = text.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```bash\n(.+?)\n```", quick)


def test_readme_quick_start_is_two_commands_and_ci_runs_the_second_verbatim():
    cmds = quick_start_commands()
    assert len(cmds) == 2
    assert "jupyter lab" in cmds[0] and "pytest" in cmds[1]
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert cmds[1] in ci


def test_requirements_pin_exact_versions():
    lines = [l.split("#")[0].strip() for l in (ROOT / "requirements.txt").read_text().splitlines()]
    lines = [l for l in lines if l]
    assert "-e ." in lines
    pinned = {re.split(r"[=;<> ]", l)[0].lower() for l in lines if "==" in l}
    for pkg in ("numpy", "sympy", "matplotlib", "ipywidgets", "jupyterlab", "jupyter", "nbval", "pytest"):
        assert pkg in pinned, pkg
    assert all("==" in l for l in lines if l != "-e ."), "every requirement is pinned exactly"
    assert "ipywidgets==8.1.8" in lines


def test_readme_lists_every_notebook_and_they_are_stored_executed():
    readme = (ROOT / "README.md").read_text()
    nbs = sorted((ROOT / "notebooks").glob("*.ipynb"))
    assert len(nbs) >= 5
    for p in nbs:
        assert p.name in readme, p.name
        nb = json.loads(p.read_text())
        code = [c for c in nb["cells"] if c["cell_type"] == "code" and c["source"]]
        counts = [c["execution_count"] for c in code]
        assert None not in counts, f"{p.name}: cells stored unexecuted (nbval would compare nothing)"
        assert counts == sorted(counts), f"{p.name}: cells executed out of order"
        assert any(c.get("outputs") for c in code)
