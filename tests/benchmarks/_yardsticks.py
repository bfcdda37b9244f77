"""The benchmarks' yardsticks (ompl, python-fcl, numba): importable from a cache of their own, never the library's.

A yardstick that is not importable is installed with pip into
``~/.cache/scara_lib-bench/py3.X`` (``$XDG_CACHE_HOME`` if set), which is added to
``sys.path``; the environment the course runs in is never changed.
"""
from __future__ import annotations

import importlib
import os
import subprocess
import sys
from pathlib import Path

CACHE = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "scara_lib-bench" / \
    f"py{sys.version_info.major}.{sys.version_info.minor}"


def importable(modules, packages, install: bool) -> bool:
    """Make ``modules`` importable, installing ``packages`` into :data:`CACHE` if needed and ``install``."""
    def ok():
        try:
            for name in modules:
                importlib.import_module(name)
            return True
        except ImportError:
            return False

    if ok():
        return True
    if str(CACHE) not in sys.path:
        sys.path.insert(0, str(CACHE))
    importlib.invalidate_caches()
    if ok():
        return True
    names = " and ".join(packages)
    if not install:
        print(f"{names} not importable (and not in {CACHE}); run without --no-install")
        return False
    print(f"installing the yardsticks {names} into {CACHE} (the benchmark's own directory)", flush=True)
    # --no-deps: numpy is the environment's already (a second copy in the cache would shadow it)
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                           "--target", str(CACHE), *packages], check=False)
    importlib.invalidate_caches()
    if done.returncode != 0 or not ok():
        print(f"could not install {names} for this Python (no wheel?): the comparison is skipped")
        return False
    return True
