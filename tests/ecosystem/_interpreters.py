"""Where the ecosystem tests find the other Pythons (pyenv's, or ``python3.X`` on PATH)."""
from __future__ import annotations

import os
import re
import shutil
import sys
from pathlib import Path


def find_interpreter(minor: str) -> str | None:
    """A CPython of version ``minor`` (``3.11``): this one, pyenv's, or ``python3.11`` on PATH."""
    if f"{sys.version_info.major}.{sys.version_info.minor}" == minor:
        return sys.executable
    roots = [os.environ.get("PYENV_ROOT"), str(Path.home() / ".pyenv")]
    for root in filter(None, roots):
        found = sorted(Path(root, "versions").glob(f"{minor}.*/bin/python"),
                       key=lambda p: [int(x) for x in re.findall(r"\d+", p.parent.parent.name)])
        if found:
            return str(found[-1])
    return shutil.which(f"python{minor}")
