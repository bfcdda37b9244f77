"""Where the shipped data files are: the one place that locates them.

The repository keeps its data in the top-level ``data/`` folder (robots, scenes,
flood-fill worlds).  A wheel carries that folder inside the package as
``scara_lib/_data/`` (``pyproject.toml`` maps the package ``scara_lib._data`` to
``data/``).  :func:`data_dir` finds whichever of the two is there:

1. the installed copy, ``importlib.resources.files("scara_lib") / "_data"``
   (a regular install from a wheel or an sdist);
2. otherwise the source checkout's ``data/`` folder beside the package
   (an editable install, ``pip install -e .``, or running from the checkout
   without installing).

``scara_lib.data.DATA_DIR`` and ``scara_lib.worlds.WORLDS_DIR`` come from here.

Examples
--------
>>> from scara_lib.resources import data_dir
>>> sorted(p.name for p in data_dir().iterdir() if p.is_dir())
['benchmarks', 'robots', 'scenes', 'worlds']
>>> (data_dir() / "robots" / "cobra600.json").is_file()
True
"""
from __future__ import annotations

from functools import lru_cache
from importlib.resources import files
from pathlib import Path

__all__ = ["data_dir", "SUBFOLDERS"]

#: the folders of ``data/`` that are shipped
SUBFOLDERS = ("robots", "scenes", "worlds")


def _is_data_dir(p: Path) -> bool:
    return p.is_dir() and all((p / sub).is_dir() for sub in SUBFOLDERS)


@lru_cache(maxsize=None)
def data_dir() -> Path:
    """The folder that holds ``robots/``, ``scenes/`` and ``worlds/``.

    Returns
    -------
    pathlib.Path
        ``<site-packages>/scara_lib/_data`` when scara_lib was installed from a
        wheel (or sdist); the checkout's ``data/`` folder for an editable install
        or a source checkout.  If neither exists, the installed location is
        returned anyway, so that loaders raise their usual "no robot file ..."
        error naming it.

    Notes
    -----
    The package ``scara_lib`` itself is asked (``importlib.resources.files``)
    rather than ``scara_lib._data``: the latter has no ``__init__.py`` and
    resolving such a namespace package is unreliable on Python 3.10.  The data
    must be on the file system (the loaders glob and ``open`` it), which holds for
    every ordinary install; a zipped import is not supported.

    Examples
    --------
    >>> d = data_dir()
    >>> d.is_absolute(), (d / "worlds" / "paper_fig13.txt").is_file()
    (True, True)
    """
    installed = Path(str(files("scara_lib") / "_data"))
    if _is_data_dir(installed):
        return installed.resolve()
    checkout = Path(__file__).resolve().parent.parent / "data"
    if _is_data_dir(checkout):
        return checkout
    return installed
