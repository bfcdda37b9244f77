"""Re-execute every notebook in place so their stored outputs are fresh.

    python -m scara_lib.execute_notebooks            # all of notebooks/
    python -m scara_lib.execute_notebooks 03 05      # those whose names start so

Deterministic: cells run top to bottom in a fresh kernel from the notebook's
folder, timing metadata is not recorded, figures are PNG (their bytes do not
change from run to run), and ``MPLBACKEND`` is removed from the kernel's
environment (with it set, inline figures would not be stored).
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"


def execute(path: Path, timeout: int = 600) -> None:
    """Execute one notebook in place."""
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=timeout, kernel_name="python3", record_timing=False,
                            resources={"metadata": {"path": str(path.parent)}})
    client.execute()
    nbformat.write(nb, path)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("prefixes", nargs="*", help="only notebooks whose file names start with these")
    args = parser.parse_args(argv)
    os.environ.pop("MPLBACKEND", None)
    paths = sorted(NOTEBOOKS.glob("*.ipynb"))
    if args.prefixes:
        paths = [p for p in paths if any(p.name.startswith(x) for x in args.prefixes)]
    if not paths:
        print("no notebooks matched", file=sys.stderr)
        return 1
    for p in paths:
        print(f"executing {p.name} ...", flush=True)
        execute(p)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
