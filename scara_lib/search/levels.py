"""The flood fill: states numbered level by level from the start (the paper's Steps 1-6).

Level 0 is the start.  Level ``v + 1`` is every state not yet reached that one
allowed move leads to from a state of level ``v`` (Step 3: "a displacement ...
in all the directions", marked with variable + 1), and, where the layers are
linked, the same cell in the other layer (the elbow change of the crossover
band, marked with the same value).  The fill stops after the level that holds
a goal state (the whole level is numbered first, so the values do not depend
on the order the states of a level are visited), or when a level is empty
(Step 2: "if no cell with the desired value is found, the program must be
terminated").

This is a breadth-first search: the level of a state is the fewest moves from
the start.  Everything a planner of this course fills goes through
:func:`bfs`: the 2-D and 3-D flood fills of notebooks 01-02
(:func:`scara_lib.flood_fill`), the paper's two matrices and the joint grid.

Examples
--------
>>> import numpy as np
>>> from scara_lib.search import StateGraph
>>> free = np.ones((1, 3, 4), bool); free[0, 1, :3] = False       # a wall with a gap on the right
>>> goals = np.zeros_like(free); goals[0, 2, 0] = True
>>> moves = np.array([[1, 0], [-1, 0], [0, 1], [0, -1]])
>>> lv = fill_levels(StateGraph(free=free, moves=moves, start=(0, 0, 0), goals=goals))
>>> lv.reached_at, lv.dist[0].tolist()
(8, [[0, 1, 2, 3], [-1, -1, -1, 4], [8, 7, 6, 5]])
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .graph import FlatGraph, StateGraph, flat

__all__ = ["Levels", "fill_levels", "bfs"]


@dataclass(frozen=True, eq=False)
class Levels:
    """The outcome of :func:`fill_levels`.

    Attributes
    ----------
    dist : ndarray of int32, (K, *shape)
        The level of every state, -1 where never reached (a view, read-only
        unless :func:`fill_levels` was asked otherwise).
    reached_at : int or None
        The level of the first goal state reached (None: the goal cannot be reached).
    n_levels : int
        Levels filled (the last one included).
    n_reached : int
        States the fill numbered.
    flat : FlatGraph
        The graph in the searches' layout, for :func:`~scara_lib.search.walk_back`.
    flat_dist : ndarray of int32, (K·Pn,)
        ``dist`` in that layout.
    frontiers : list of ndarray or None
        Each level's flat states (sorted), when asked for.
    """

    dist: np.ndarray
    reached_at: int | None
    n_levels: int
    n_reached: int
    flat: FlatGraph
    flat_dist: np.ndarray
    frontiers: list | None = None


def fill_levels(graph: StateGraph, *, keep_frontiers: bool = False, max_levels: int | None = None,
                writeable: bool = False) -> Levels:
    """Number the states of ``graph`` level by level until a goal state is reached (module docstring).

    Parameters
    ----------
    graph : StateGraph
    keep_frontiers : bool
        Keep each level's states (``Levels.frontiers``).
    max_levels : int, optional
        Stop after this many levels.
    writeable : bool
        Leave ``dist`` writeable (the caller owns it: :func:`~scara_lib.plan` turns
        it into the paper's matrices once the path is walked back).

    Returns
    -------
    Levels
    """
    fg = flat(graph)
    dist = np.full(fg.allowed.size, -1, dtype=np.int32)
    levels, reached, _ = bfs(fg.allowed, fg.start, fg.goal_states, fg.steps, open_moves=fg.open_moves, linked=fg.linked,
                             max_levels=max_levels, dist=dist)
    dist.setflags(write=writeable)
    return Levels(dist=fg.inner(dist), reached_at=len(levels) - 1 if reached else None, n_levels=len(levels),
                  n_reached=int(sum(len(v) for v in levels)), flat=fg, flat_dist=dist,
                  frontiers=levels if keep_frontiers else None)


def bfs(allowed: np.ndarray, start: int, goal: np.ndarray, steps: np.ndarray, *, open_moves=None, linked=None,
        max_levels: int | None = None, dist: np.ndarray | None = None):
    """The level-by-level fill on flat states (the kernel behind every fill of the course).

    Parameters
    ----------
    allowed : ndarray of bool, (S,)
        States that may be entered; the padding border is False, so ``state + step``
        never wraps around a row.  Not modified.
    start : int
    goal : ndarray of bool, (S,), or of int, (G,)
        States at which the goal counts as reached: a mask, or the states themselves.
    steps : ndarray of int, (M,)
        Flat offsets of the moves.
    open_moves : ndarray of bool, (M, S), optional
        ``open_moves[j, s]``: the move ``steps[j]`` out of state ``s`` is allowed.
    linked : ndarray of bool, (S / 2,), optional
        Two layers (states ``p`` and ``p + S/2``): where a state reached at level
        ``v`` is also reached, at level ``v``, in the other layer (if allowed there).
    max_levels : int, optional
    dist : ndarray of int32, (S,), optional
        Filled with -1 by the caller; each state's level is written into it.

    Returns
    -------
    levels : list of ndarray of int64
        The states of each level, sorted; ``levels[0] == [start]``.
    reached : bool
    stopped : bool
        True when ``max_levels`` ended the fill.
    """
    unvisited = allowed.copy()            # a blocked state counts as visited: never entered
    unvisited[start] = False
    if dist is not None:
        dist[start] = 0
    this_level = np.array([start], dtype=np.int64)
    levels = [this_level]
    goal = np.asarray(goal)
    goal_states = np.flatnonzero(goal) if goal.dtype == bool else goal.astype(np.int64).reshape(-1)
    reached = bool(np.any(goal_states == start))
    goal_states = goal_states[allowed[goal_states]]      # a blocked goal is never reached
    if goal_states.size == 1:             # one goal state (the usual case): a lookup, not a gather (~30x)
        g = int(goal_states[0])

        def goal_reached():
            return not unvisited[g]
    else:
        def goal_reached():
            return not unvisited[goal_states].all()
    move_column = np.asarray(steps, dtype=np.int64)[:, None]
    half = allowed.size // 2
    # region the level loop
    while not reached:
        if max_levels is not None and len(levels) > max_levels:
            return levels, False, True
        # Step 3: one move in every direction from every state of this level at once
        cand = move_column + this_level                     # row j: move j from every state
        new = unvisited[cand]                               # not reached yet, not blocked
        if open_moves is not None:
            new &= open_moves.take(this_level, axis=1)      # and the move itself allowed
        next_level = unique_states(cand[new])               # several parents may find the same state
        unvisited[next_level] = False
        if linked is not None and next_level.size:
            # the crossover band: the same cell in the other layer, the same value
            next_level = with_partners(next_level, linked, unvisited, half)
        if next_level.size == 0:                            # Step 2: no state holds the value
            break
        if dist is not None:
            dist[next_level] = len(levels)
        levels.append(next_level)
        # finish the level, then stop: the values do not depend on the order of the scan
        reached = goal_reached()
        this_level = next_level
    # endregion
    return levels, reached, False


def with_partners(states: np.ndarray, linked: np.ndarray, unvisited: np.ndarray, half: int) -> np.ndarray:
    """``states`` (sorted, just marked visited) and, where ``linked``, their unvisited partners in the other layer.

    ``linked`` (S / 2,) is the band of one layer (state ``p`` and ``p + half``).  The
    partners found are marked visited too; the result is sorted.  A partner is never one
    of ``states`` (those are visited already), and two states have two different
    partners, so no de-duplication is needed: the two sorted runs are merged (timsort's
    "stable").
    """
    k = np.searchsorted(states, half)                       # states[:k] in layer 1, states[k:] in layer 2
    one, two = states[:k], states[k:]
    # one layer's band, looked up per layer: no (S,) copy of it, no ``state % half``
    one, two = one[linked[one]], two[linked[two - half]]
    other = np.concatenate([two - half, one + half])        # sorted, as states is
    other = other[unvisited[other]]
    unvisited[other] = False
    return np.sort(np.concatenate([states, other]), kind="stable")


def unique_states(states: np.ndarray) -> np.ndarray:
    """The distinct states of ``states``, sorted (np.unique's result, without its overhead)."""
    if states.size <= 1:
        return states
    # "stable" is timsort here, which merges the already sorted runs a fill produces (one per
    # move: a level is sorted, a move adds a constant) instead of sorting from scratch: 3x faster
    states = states.copy()
    states.sort(kind="stable")
    first = np.empty(states.size, dtype=bool)
    first[0] = True
    np.not_equal(states[1:], states[:-1], out=first[1:])
    return states[first]
