"""The graph every planner of the course searches: states on a grid, moves between them.

A planner turns a scene into a :class:`StateGraph` and hands it to a search
(:func:`~scara_lib.search.fill_levels`, :func:`~scara_lib.search.heap_search`);
the search knows nothing of robots:

- **states** ``(k, i_1, ..., i_n)``: a cell (or a joint-grid node) ``i`` of an
  n-dimensional grid, in one of ``K`` layers (the paper's two matrices, one per
  elbow: ``K = 2``; one grid: ``K = 1``);
- ``free`` (K, *shape): the states that may be entered;
- ``moves`` (M, n): the index steps of a move inside a layer (the six face
  moves of Step 3, or the 26 neighbours);
- ``edges`` (K, M, *shape), optional: which moves out of which state are
  allowed (walls between cells, the safe planner's certified motions); without
  it every move into a free state is;
- ``linked`` (*shape), optional (K = 2): the cells where the two layers are
  joined (the crossover band): a state reached there is reached, at the same
  level, in the other layer too, where that one is free;
- ``start`` and ``goals`` (K, *shape): where the search begins and what it looks for.

Internally the searches use a flat, padded layout (:func:`flat`): one border
cell of blocked states around the grid, so that every neighbour of a state of
the grid is a valid flat index (a move never wraps around a row) and no bounds
are checked in the loops.

Examples
--------
>>> import numpy as np
>>> free = np.ones((1, 3, 4), bool); free[0, 1, :3] = False
>>> goals = np.zeros_like(free); goals[0, 2, 0] = True
>>> g = StateGraph(free=free, moves=np.array([[1, 0], [-1, 0], [0, 1], [0, -1]]), start=(0, 0, 0), goals=goals)
>>> g.shape, g.layers
((3, 4), 1)
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .. import _checks

__all__ = ["StateGraph", "FlatGraph", "flat", "edge_array", "state_array"]


@dataclass(frozen=True, eq=False)
class StateGraph:
    """States on a grid and the moves between them (module docstring).

    Attributes
    ----------
    free : ndarray of bool, (K, *shape)
    moves : ndarray of int, (M, n)
    start : tuple of int, (k, i_1, ..., i_n)
    goals : ndarray of bool, (K, *shape)
    edges : ndarray of bool, (K, M, *shape) or None
    linked : ndarray of bool, shape or None
    """

    free: np.ndarray
    moves: np.ndarray
    start: tuple
    goals: np.ndarray
    edges: np.ndarray | None = None
    linked: np.ndarray | None = None

    def __post_init__(self):
        free, goals = self.free, self.goals
        if not isinstance(free, np.ndarray) or free.dtype != bool or free.ndim < 2:
            raise _checks.InputError(f"free must be a boolean array of shape (K, *shape), got {_checks.show(free)}")
        K, shape = free.shape[0], free.shape[1:]
        moves = np.asarray(self.moves)
        if moves.ndim != 2 or moves.shape[1] != len(shape) or moves.dtype.kind not in "iu":
            raise _checks.InputError(f"moves must be an integer array of shape (M, {len(shape)}), "
                                     f"got {_checks.show(self.moves)}")
        if not isinstance(goals, np.ndarray) or goals.dtype != bool or goals.shape != free.shape:
            raise _checks.InputError(f"goals must be a boolean array of shape {free.shape}, got {_checks.show(goals)}")
        try:
            start = _checks.cell(self.start, "start", n=len(shape) + 1)
        except _checks.InputError:
            raise
        except ValueError as exc:            # _checks.integer's plain ValueError (e.g. 1.5): an input error
            raise _checks.InputError(str(exc)) from None
        if not all(0 <= v < n for v, n in zip(start, free.shape)):
            raise _checks.InputError(f"start {start} is outside the states of shape {free.shape}")
        if self.edges is not None:
            e = self.edges
            if not isinstance(e, np.ndarray) or e.dtype != bool or e.shape != (K, len(moves)) + shape:
                raise _checks.InputError(f"edges must be a boolean array of shape {(K, len(moves)) + shape}, "
                                         f"got {_checks.show(e)}")
        if self.linked is not None:
            ln = self.linked
            if K != 2 or not isinstance(ln, np.ndarray) or ln.dtype != bool or ln.shape != shape:
                raise _checks.InputError(f"linked must be a boolean array of shape {shape} (with K = 2 layers), "
                                         f"got {_checks.show(ln)}")
        object.__setattr__(self, "moves", moves)
        object.__setattr__(self, "start", start)

    @property
    def layers(self) -> int:
        """K, the number of layers."""
        return self.free.shape[0]

    @property
    def shape(self) -> tuple:
        """The grid's shape (without the layer axis)."""
        return self.free.shape[1:]


@dataclass(frozen=True, eq=False)
class FlatGraph:
    """A :class:`StateGraph` in the searches' flat, padded layout.

    State ``s = k · Pn + p``: ``p`` the flat index of the cell in the grid padded
    by one cell on every side (``padded`` its shape, ``Pn`` its size), ``k`` the
    layer.  ``steps`` (M,) are the moves as flat offsets; ``allowed`` (K·Pn,) and
    ``linked`` (Pn,) the masks; ``goal_states`` (G,) the allowed goal states, sorted
    (``goal``, the (K·Pn,) mask, is formed when first asked for); ``open_moves``
    (M, K·Pn) or None: ``open_moves[j, s]`` the move ``j`` out of ``s`` is allowed.
    """

    allowed: np.ndarray
    goal_states: np.ndarray
    steps: np.ndarray
    open_moves: np.ndarray | None
    linked: np.ndarray | None
    start: int
    padded: tuple
    layers: int

    @property
    def Pn(self) -> int:
        return int(np.prod(self.padded))

    @functools.cached_property
    def goal(self) -> np.ndarray:
        """(K·Pn,) bool: the goal states as a mask (read-only)."""
        g = np.zeros(self.allowed.size, dtype=bool)
        g[self.goal_states] = True
        g.setflags(write=False)
        return g

    def unflat(self, states) -> np.ndarray:
        """Flat states (N,) back to ``(k, i_1, ..., i_n)`` rows (N, 1 + n) of the unpadded grid."""
        states = np.asarray(states, dtype=np.int64)
        k, p = np.divmod(states, self.Pn)
        idx = np.unravel_index(p, self.padded)
        return np.stack([k] + [i - 1 for i in idx], axis=-1).astype(np.int64)

    def inner(self, flat_values: np.ndarray) -> np.ndarray:
        """A (K·Pn,) array as (K, *shape), the padding cut off (a view)."""
        v = flat_values.reshape((self.layers,) + self.padded)
        return v[(slice(None),) + tuple(slice(1, -1) for _ in self.padded)]


def _padded(lead: tuple, padded: tuple) -> tuple[np.ndarray, tuple]:
    """A False array of shape ``lead + padded`` and the index of its inner part (the grid).

    Filled in place (``out[inner] = ...``): one copy of the grid, where ``np.pad`` then
    ``np.moveaxis`` and a contiguous copy made up to three."""
    out = np.zeros(lead + padded, dtype=bool)
    return out, (slice(None),) * len(lead) + tuple(slice(1, -1) for _ in padded)


def edge_array(K: int, M: int, shape: tuple) -> np.ndarray:
    """An all-False ``edges`` array (K, M, *shape) that :func:`flat` lays out without a copy.

    It is a view of the padded (M, K, *padded) buffer that ``FlatGraph.open_moves``
    is a reshape of, the padding outside the view (and so False).  A graph whose
    edges were written through it costs :func:`flat` no (M, K·Pn) copy: 115 MB at
    5 mm cells in safe mode.

    Examples
    --------
    >>> e = edge_array(2, 6, (3, 4, 5))
    >>> e.shape, bool(e.any())
    ((2, 6, 3, 4, 5), False)
    """
    padded = tuple(int(n) + 2 for n in shape)
    buf, inner = _padded((int(M), int(K)), padded)
    return np.moveaxis(buf[inner], 0, 1)


def state_array(K: int, shape: tuple) -> np.ndarray:
    """An all-False ``free`` array (K, *shape) that :func:`flat` lays out without a copy.

    A view of the padded (K, *padded) buffer that ``FlatGraph.allowed`` is a reshape
    of, as :func:`edge_array` is for ``edges`` (19 MB at 5 mm cells).

    Examples
    --------
    >>> f = state_array(2, (3, 4, 5))
    >>> f.shape, bool(f.any())
    ((2, 3, 4, 5), False)
    """
    buf, inner = _padded((int(K),), tuple(int(n) + 2 for n in shape))
    return buf[inner]


def _laid_out(a: np.ndarray, lead: tuple, padded: tuple) -> np.ndarray:
    """``a`` (*lead, *shape) in the searches' layout: (*lead, *padded) with False padding,
    reshaped to (*lead[:-1], lead[-1]·Pn).

    When ``a`` is exactly the inner view of such a buffer (:func:`state_array`,
    :func:`edge_array`) and the padding is still all False, the buffer itself is
    returned, read-only; else a padded copy."""
    full = lead + padded
    base = a.base
    out = None
    if isinstance(base, np.ndarray) and base.dtype == bool and base.shape == full and base.flags.c_contiguous:
        inner = base[(slice(None),) * len(lead) + tuple(slice(1, -1) for _ in padded)]
        if inner.shape == a.shape and inner.strides == a.strides and inner.ctypes.data == a.ctypes.data:
            faces = [(slice(None),) * d + (end,) for d in range(len(lead), len(full)) for end in (0, -1)]
            if not any(base[f].any() for f in faces):      # the padding: both end faces of each grid axis
                out = base.view()
                out.setflags(write=False)
    if out is None:
        out, inner = _padded(lead, padded)
        out[inner] = a
    return out.reshape(lead[:-1] + (-1,))


def flat(graph: StateGraph) -> FlatGraph:
    """The flat, padded layout of a graph (module docstring)."""
    K, shape = graph.layers, graph.shape
    padded = tuple(n + 2 for n in shape)
    strides = np.array([int(np.prod(padded[d + 1:])) for d in range(len(shape))], dtype=np.int64)
    steps = (graph.moves @ strides).astype(np.int64)
    allowed = _laid_out(graph.free, (K,), padded)
    # the goal states themselves: a goal is one cell or a few, its (K·Pn,) mask would be 19 MB at 5 mm
    goal_idx = np.unravel_index(np.flatnonzero(graph.goals), graph.goals.shape)   # 1-D nonzero: 5x faster
    at = graph.free[goal_idx]
    goal_states = np.ravel_multi_index(tuple(i[at] + (0 if d == 0 else 1) for d, i in enumerate(goal_idx)),
                                       (K,) + padded).astype(np.int64)        # sorted, as the cells are
    open_moves = None
    if graph.edges is not None:
        # (K, M, *shape) -> (M, K, *padded) -> (M, K·Pn): row j is move j out of every state
        open_moves = _laid_out(np.moveaxis(graph.edges, 1, 0), (len(steps), K), padded)
    linked = None
    if graph.linked is not None:
        linked, inner_l = _padded((), padded)
        np.logical_and(graph.linked, graph.free[0], out=linked[inner_l])
        linked[inner_l] &= graph.free[1]
        linked = linked.reshape(-1)
    Pn = int(np.prod(padded))
    k, *idx = graph.start
    start = int(k) * Pn + int(np.dot(np.add(idx, 1), strides))
    return FlatGraph(allowed=allowed, goal_states=goal_states, steps=steps, open_moves=open_moves,
                     linked=linked, start=start, padded=padded, layers=K)
