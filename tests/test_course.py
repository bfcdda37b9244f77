"""The course as a whole: every notebook has its objectives, prerequisites, time, summary
and navigation; the glossary and the departures table exist and every link to them
resolves; the README's times are the notebooks' times; one palette in the drawing code."""
from __future__ import annotations

import json
import re
import unicodedata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _cells(path):
    return json.loads(path.read_text(encoding="utf-8"))["cells"]


def _text(cell):
    src = cell["source"]
    return "".join(src) if isinstance(src, list) else src


def _markdown(path):
    return [_text(c) for c in _cells(path) if c["cell_type"] == "markdown"]


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to '-'."""
    s = heading.strip().lower()
    s = "".join(ch for ch in s if ch in " -_" or unicodedata.category(ch)[0] in "LN")
    return s.replace(" ", "-")


README_ANCHORS = {_slug(m.group(1)) for m in re.finditer(r"^#+\s+(.+)$", README, flags=re.M)}


def test_there_are_seven_notebooks():
    assert [p.name[:2] for p in NOTEBOOKS] == ["01", "02", "03", "04", "05", "06", "07"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name[:2])
def test_each_notebook_opens_with_time_objectives_and_prerequisites(path):
    first = _markdown(path)[0]
    assert first.startswith(f"# {path.name[:2]} · "), first[:60]
    time = re.search(r"\*\*Estimated time:\*\* (\d+) minutes", first)
    assert time and 20 <= int(time.group(1)) <= 180
    assert "## Learning objectives" in first and "## Prerequisites" in first
    objectives = first.split("## Learning objectives")[1].split("## Prerequisites")[0]
    assert 3 <= len(re.findall(r"^\s*[-*] ", objectives, flags=re.M)) <= 8
    prereq = first.split("## Prerequisites")[1].split("\n## ")[0]
    # a bullet runs to the next bullet: its link may be on its second line
    items = [b.strip() for b in re.split(r"^\s*[-*] ", prereq, flags=re.M)[1:]]
    assert items, "no prerequisites listed"
    pointed = [it for it in items if "](" in it or it.lower().startswith(("no ", "none"))]
    assert len(pointed) == len(items), [it for it in items if it not in pointed]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name[:2])
def test_each_notebook_ends_with_a_summary_and_links_to_its_neighbours(path):
    last = _markdown(path)[-1]
    assert "## Summary" in last
    nav = re.search(r"\*\*Previous:\*\* (.+?) · \*\*Next:\*\* (.+)", last)
    assert nav, last[-300:]
    i = NOTEBOOKS.index(path)
    prev_expected = NOTEBOOKS[i - 1].name if i > 0 else None
    next_expected = NOTEBOOKS[i + 1].name if i + 1 < len(NOTEBOOKS) else None
    for got, want in ((nav.group(1), prev_expected), (nav.group(2), next_expected)):
        if want is None:
            assert got.lower().startswith("none")
        else:
            assert f"({want})" in got, (got, want)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name[:2])
def test_every_link_to_the_readme_and_to_notebooks_resolves(path):
    text = "\n".join(_markdown(path))
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if target.startswith(("http://", "https://", "#")):
            continue
        file, _, anchor = target.partition("#")
        resolved = (path.parent / file).resolve()
        assert resolved.exists(), f"{path.name}: broken link {target}"
        if anchor and resolved.name == "README.md":
            assert anchor in README_ANCHORS, f"{path.name}: no README section #{anchor}"


def test_glossary_and_departures_exist_and_are_linked_from_the_notebooks():
    assert "glossary" in README_ANCHORS and "departures-from-the-paper" in README_ANCHORS
    glossary = README.split("## Glossary")[1].split("\n## ")[0]
    for term in ("wavefront", "footprint", "reference cell", "capsule", "arrival solution", "crossover band",
                 "column", "stack", "singular (stretched) configuration", "configuration space",
                 "resolution completeness"):
        assert f"**{term}" in glossary or f"{term}**" in glossary or term in glossary.lower(), term
    departures = README.split("## Departures from the paper")[1].split("\n## ")[0]
    for item in ("finish the level", "step 7", "fewest elbow switches", "T0⁻¹", "c3", "0-based", "dz",
                 "11 iterations", "19 iterations", "all situations"):
        assert item.lower() in departures.lower(), item
    linking = [p.name for p in NOTEBOOKS if "README.md#departures-from-the-paper" in "\n".join(_markdown(p))]
    assert len(linking) >= 5, linking
    assert all("README.md#glossary" in "\n".join(_markdown(p)) for p in NOTEBOOKS)


def test_the_readme_table_gives_each_notebooks_time():
    for path in NOTEBOOKS:
        minutes = re.search(r"\*\*Estimated time:\*\* (\d+) minutes", _markdown(path)[0]).group(1)
        row = next(line for line in README.splitlines() if line.startswith(f"| [`{path.name}`]"))
        assert f"| {minutes} min |" in row, (path.name, minutes, row)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name[:2])
def test_every_exercise_has_an_honest_difficulty_label(path):
    heads = [re.match(r"#+ Exercise \d+ \((\w+)\)", t) for t in _markdown(path)]
    labels = [m.group(1) for m in heads if m]
    assert labels, f"{path.name}: no exercise headings"
    assert set(labels) <= {"easy", "medium", "hard"}, labels


def test_one_palette_in_the_drawing_code():
    """The old colour pairs (red start / green goal, gold stars, tab: colours) are gone
    from the drawing code; colours come from scara_lib.plotting.palette."""
    banned = re.compile(r"""["'](limegreen|gold|tab:red|tab:green|tab:blue|#d62728|#2ca02c|#3b6fb6)["']""")
    offenders = []
    for py in sorted((ROOT / "scara_lib" / "plotting").glob("*.py")) + \
            sorted((ROOT / "scara_lib" / "widgets").glob("*.py")):
        for n, line in enumerate(py.read_text(encoding="utf-8").splitlines(), start=1):
            if banned.search(line) and "the paper's" not in line:   # palette="paper" reproduces the paper
                offenders.append(f"{py.name}:{n}: {line.strip()}")
    assert not offenders, "\n".join(offenders)


# ---------------------------------------------------------------- figures and what to notice
def _notice_after_figure(cells, i):
    """The "What to notice:" that follows the figure of code cell ``i``: a sentence the cell
    itself displays after its picture (``say(...)``), or the next markdown cell's text."""
    outputs = cells[i].get("outputs", [])
    last_png = max(k for k, o in enumerate(outputs) if "image/png" in o.get("data", {}))
    for o in outputs[last_png + 1:]:
        text = "".join(o.get("data", {}).get("text/markdown", ""))
        if "What to notice:" in text:
            return text
    nxt = next((c for c in cells[i + 1:] if c["cell_type"] == "markdown"), None)
    if nxt is not None and _text(nxt).lstrip("*").startswith("What to notice:"):
        return _text(nxt)
    return None


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name[:2])
def test_every_figure_is_followed_by_what_to_notice(path):
    cells = _cells(path)
    figures = [i for i, c in enumerate(cells) if c["cell_type"] == "code"
               and any("image/png" in o.get("data", {}) for o in c.get("outputs", []))
               and not _text(c).lstrip().startswith("check_")]          # a self-check's picture is its report
    assert figures, path.name
    missing = [f"cell {i}: {_text(cells[i])[:60]!r}" for i in figures if _notice_after_figure(cells, i) is None]
    assert not missing, f"{path.name}: figures without 'What to notice:' after them: {missing}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name[:2])
def test_every_plot_cell_ends_with_plt_show(path):
    cells = _cells(path)
    bad = [f"cell {i}" for i, c in enumerate(cells) if c["cell_type"] == "code"
           and re.search(r"plt\.(subplots|figure)\(", _text(c)) and "plt.show()" not in _text(c)]
    assert not bad, f"{path.name}: plot cells without plt.show(): {bad}"
