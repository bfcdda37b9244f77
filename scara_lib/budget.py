"""How much memory a plan needs, in one place.

Every planner allocates arrays whose size is the number of states it searches
(workspace cells, joint-grid nodes) times a few bytes, plus working buffers of
fixed size.  Before it allocates anything it asks :func:`check` whether that
fits in ``memory_limit`` (bytes; ``None``: no limit), so that a cell size of
1e-6 m is refused with a message, not a ``MemoryError`` from deep inside
numpy.  The figures are upper estimates of the peak that ``tracemalloc``
measures on the bundled scenes (``tests/test_budget.py`` checks that no plan
needs more than its estimate).

Examples
--------
>>> check(10**6, DUAL_GRID_PAPER, limit=10**9, what="a test grid")
>>> check(10**9, DUAL_GRID_PAPER, limit=10**9, what="a test grid")
Traceback (most recent call last):
...
ValueError: a test grid needs about 68729 MiB, over memory_limit = 954 MiB; use larger cells (or coarser joint steps) or raise memory_limit
"""
from __future__ import annotations

import math

from . import _checks

__all__ = ["DEFAULT_MEMORY_LIMIT", "MAX_CELLS", "MASK_BYTES_PER_CELL", "DUAL_GRID_PAPER", "DUAL_GRID_SAFE",
           "DUAL_GRID_SAFE_PER_BOX", "JOINT_GRID_PAPER", "JOINT_GRID_SAFE", "METRIC_SEARCH", "WORK_BYTES",
           "check", "dual_grid_bytes", "joint_grid_bytes"]

#: default limit on the memory a plan may allocate (bytes)
DEFAULT_MEMORY_LIMIT = 2 * 1024**3
#: no grid may have more cells than this, whatever the memory limit (indices stay int32-safe)
MAX_CELLS = 2**31 - 1

#: bytes per workspace cell of :func:`scara_lib.discretize` alone (the obstacle mask and its temporaries)
MASK_BYTES_PER_CELL = 4
#: bytes per workspace cell of a dual-grid plan in the paper's cell model (two int32
#: distance matrices and their padded copy, the value matrices, the free and goal
#: masks, the fill's temporaries)
DUAL_GRID_PAPER = 72
#: the same with ``safe=True`` (the masks of every move too, the clearance of every
#: state), plus per box.  Measured: about 31-34 bytes a cell for ``plan`` at 1 cm and 5 mm
#: cells (4 boxes; it keeps no clearance array), 16 more where the array is kept
#: (``dual_grid``, the metric search); the constants stay on the safe side
DUAL_GRID_SAFE, DUAL_GRID_SAFE_PER_BOX = 96, 2
#: bytes per node of a joint-space plan (free mask, levels, goal mask, clearances)
JOINT_GRID_PAPER, JOINT_GRID_SAFE = 48, 112
#: bytes per workspace cell the metric search (Dijkstra, A*) adds to the dual grid's
#: (cost, parent, switches, closed flags, the heuristic, heap entries)
METRIC_SEARCH = 192
#: the working buffers of the chunked loops (bounded whatever the grid), bytes
WORK_BYTES = 64 * 2**20


def check(n_items: int, per_item: float, *, extra: float = WORK_BYTES, limit: int | None, what: str) -> None:
    """Raise ``ValueError`` if ``n_items · per_item + extra`` bytes exceed ``limit``.

    Parameters
    ----------
    n_items : int
        States (cells, nodes) the plan holds.
    per_item : float
        Bytes per state (the constants of this module).
    extra : float
        Fixed buffers, bytes.
    limit : int or None
        The caller's ``memory_limit`` (checked with :func:`scara_lib._checks.memory_limit`).
    what : str
        Named in the message, e.g. ``"a 67 x 67 x 34 grid at cell_size = 0.02 m"``.
    """
    limit = _checks.memory_limit(limit)
    try:
        need = float(n_items) * float(per_item) + float(extra)
    except OverflowError:                      # an int beyond float's range, e.g. 10**400 cells
        need = math.inf
    if not math.isfinite(need):
        raise ValueError(f"{what} is too large to count")
    if limit is not None and need > limit:
        raise ValueError(f"{what} needs about {_size(need)}, over memory_limit = {_size(limit)}; "
                         "use larger cells (or coarser joint steps) or raise memory_limit")


def _size(n_bytes: float) -> str:
    """``"84 MiB"``, or bytes below a MiB (a limit of 1000 bytes is not "0 MiB")."""
    return f"{n_bytes / 2**20:.0f} MiB" if n_bytes >= 2**20 else f"{n_bytes:.0f} bytes"


def dual_grid_bytes(safe: bool, n_boxes: int, extra_per_cell: float = 0.0) -> float:
    """Bytes per workspace cell of a dual-grid plan (paper or safe mode, the metric search's ``extra_per_cell``)."""
    per = (DUAL_GRID_SAFE + DUAL_GRID_SAFE_PER_BOX * n_boxes) if safe else DUAL_GRID_PAPER
    return per + extra_per_cell


def joint_grid_bytes(safe: bool) -> float:
    """Bytes per node of a joint-space plan."""
    return JOINT_GRID_SAFE if safe else JOINT_GRID_PAPER
