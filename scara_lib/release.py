"""Write the student release of the notebooks: solutions replaced by stubs.

Usage::

    python -m scara_lib.release <out_dir> [--source notebooks/]

Every notebook (``*.ipynb``) of the source folder (default: the repository's
``notebooks/``) is written to ``out_dir`` with, as nbgrader does:

* in code cells, every block between ``### BEGIN SOLUTION`` and ``### END SOLUTION``
  (marker lines included) replaced by ``# YOUR CODE HERE`` and
  ``raise NotImplementedError()`` at the indentation of the ``### BEGIN SOLUTION``
  line;
* in markdown cells, every such block replaced by ``YOUR ANSWER HERE``;
* the outputs and execution counts of the code cells that held a solution cleared.

Everything else is kept as it is (the JSON is written the way nbformat writes it, so
an untouched notebook comes out byte for byte identical).  The source notebooks are
only read.  ``out_dir`` must not be the source folder.  Running twice gives
identical files.

Examples
--------
>>> strip_solutions(["def f(x):", "    ### BEGIN SOLUTION", "    return x", "    ### END SOLUTION"])
['def f(x):', '    # YOUR CODE HERE', '    raise NotImplementedError()']
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

__all__ = ["BEGIN", "END", "strip_solutions", "release_notebook", "release", "main", "NOTEBOOKS_DIR"]

BEGIN = "### BEGIN SOLUTION"
END = "### END SOLUTION"
CODE_STUB = ("# YOUR CODE HERE", "raise NotImplementedError()")
MARKDOWN_STUB = ("YOUR ANSWER HERE",)
#: the repository's notebooks folder
from .execute_notebooks import NOTEBOOKS as NOTEBOOKS_DIR  # noqa: E402  (one place says where)


class ReleaseError(ValueError):
    """A notebook or an output folder the release cannot handle."""


def strip_solutions(lines: list[str], stub=CODE_STUB, where: str = "cell") -> list[str]:
    """Replace every ``BEGIN``/``END SOLUTION`` block of ``lines`` (no line ends) by ``stub``.

    Raises
    ------
    ReleaseError
        For an unclosed block, an ``END`` without ``BEGIN`` or nested blocks.
    """
    out: list[str] = []
    inside = False
    for n, line in enumerate(lines, start=1):
        marker = line.strip()
        if marker == BEGIN:
            if inside:
                raise ReleaseError(f"{where}, line {n}: nested '{BEGIN}'")
            inside = True
            indent = line[: len(line) - len(line.lstrip())]
            out.extend(indent + s for s in stub)
        elif marker == END:
            if not inside:
                raise ReleaseError(f"{where}, line {n}: '{END}' without '{BEGIN}'")
            inside = False
        elif not inside:
            out.append(line)
    if inside:
        raise ReleaseError(f"{where}: '{BEGIN}' is never closed by '{END}'")
    return out


def _source_lines(cell) -> list[str]:
    src = cell.get("source", "")
    text = "".join(src) if isinstance(src, list) else src
    return text.split("\n")


def _set_source(cell, lines: list[str]) -> None:
    text = "\n".join(lines)
    if isinstance(cell.get("source"), list):
        # the on-disk form: one string per line, each but the last ending in "\n"
        cell["source"] = text.splitlines(keepends=True)
    else:
        cell["source"] = text


def release_notebook(nb: dict, name: str = "notebook") -> tuple[dict, int]:
    """The student version of one notebook (a JSON dict); returns it and the number of blocks."""
    n_blocks = 0
    for i, cell in enumerate(nb.get("cells", [])):
        lines = _source_lines(cell)
        if not any(ln.strip() == BEGIN for ln in lines):
            if any(ln.strip() == END for ln in lines):
                raise ReleaseError(f"{name}, cell {i}: '{END}' without '{BEGIN}'")
            continue
        kind = cell.get("cell_type")
        if kind not in ("code", "markdown"):
            raise ReleaseError(f"{name}, cell {i}: solution markers in a {kind} cell")
        stub = CODE_STUB if kind == "code" else MARKDOWN_STUB
        _set_source(cell, strip_solutions(lines, stub, where=f"{name}, cell {i}"))
        n_blocks += sum(1 for ln in lines if ln.strip() == BEGIN)
        if kind == "code":
            cell["outputs"] = []
            cell["execution_count"] = None
    return nb, n_blocks


def _dumps(nb: dict) -> str:
    # exactly how nbformat writes a notebook (nbformat.writes: sort_keys, indent=1)
    return json.dumps(nb, sort_keys=True, indent=1, ensure_ascii=False) + "\n"


def release(out_dir, source=None) -> list[Path]:
    """Write the student release of every notebook of ``source`` into ``out_dir``.

    Returns the paths written.

    Raises
    ------
    ReleaseError
        If ``out_dir`` is the source folder, the source has no notebooks, or a
        notebook has unbalanced solution markers (nothing is written then).
    """
    src = Path(NOTEBOOKS_DIR if source is None else source)
    out = Path(out_dir)
    if not src.is_dir():
        raise ReleaseError(f"source folder {str(src)!r} does not exist")
    if out.exists() and out.resolve() == src.resolve():
        raise ReleaseError(f"the output folder {str(out)!r} is the notebooks folder itself: "
                           "the release would overwrite the solutions; choose another folder")
    if out.exists() and not out.is_dir():
        raise ReleaseError(f"the output {str(out)!r} exists and is not a folder")
    notebooks = sorted(p for p in src.glob("*.ipynb") if p.is_file())
    if not notebooks:
        raise ReleaseError(f"no notebooks (*.ipynb) in {str(src)!r}")
    # build everything first, so that a bad notebook leaves nothing half written
    texts = []
    for p in notebooks:
        nb = json.loads(p.read_text(encoding="utf-8"))
        nb, _ = release_notebook(nb, name=p.name)
        texts.append((p.name, _dumps(nb)))
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in texts:
        target = out / name
        target.write_text(text, encoding="utf-8")
        written.append(target)
    return written


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m scara_lib.release",
        description="Write the student release of the notebooks: every '### BEGIN SOLUTION' ... "
                    "'### END SOLUTION' block replaced by 'raise NotImplementedError()'.")
    parser.add_argument("out_dir", help="folder for the student notebooks (not the notebooks folder)")
    parser.add_argument("--source", default=None,
                        help=f"folder of the instructor notebooks (default: {NOTEBOOKS_DIR})")
    args = parser.parse_args(argv)
    try:
        written = release(args.out_dir, args.source)
    except ReleaseError as exc:
        print(f"release: error: {exc}", file=sys.stderr)
        return 2
    for p in written:
        print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
