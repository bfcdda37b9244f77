"""Walking back from the goal to the start through decreasing levels (the paper's Step 5 / Step 7).

    "Then, it must be moved to a cell that has been marked with a lower value
    than the current one [...] If in the process of displacement a cell
    containing a lower value than the current one is not found, it means that it
    is time to start decreasing in the same position, but in the opposite
    matrix" (Step 7).

One layer (``K = 1``) or no links: from the goal, take at each state the first
move (in the graph's ``moves`` order) that comes from a state one level lower:
a shortest path.  Two linked layers: among all shortest paths, the one with the
fewest layer changes (elbow switches), in three passes:

1. from the goal, the states that lie on *some* shortest path, level by level
   (a predecessor one level lower by an allowed move, or the same cell in the
   other layer at the same level where the layers are linked);
2. on those states only, from the start, the fewest switches ``sw`` needed to
   get there;
3. from the goal, a move whenever one keeps ``sw``, a switch where none does.

Examples
--------
>>> import numpy as np
>>> from scara_lib.search import StateGraph, fill_levels
>>> free = np.ones((2, 1, 5), bool); free[0, 0, 2] = False          # matrix 1 blocked in the middle
>>> linked = np.zeros((1, 5), bool); linked[0, 1] = linked[0, 3] = True
>>> goals = np.zeros_like(free); goals[0, 0, 4] = True                 # the goal in layer 1 only
>>> g = StateGraph(free=free, moves=np.array([[0, 1], [0, -1]]), start=(0, 0, 0), goals=goals, linked=linked)
>>> walk_back(g, fill_levels(g)).tolist()      # (k, i, j): over to layer 2 at j = 1, and back at j = 3
[[0, 0, 0], [0, 0, 1], [1, 0, 1], [1, 0, 2], [1, 0, 3], [0, 0, 3], [0, 0, 4]]
"""
from __future__ import annotations

import numpy as np

from .graph import FlatGraph, StateGraph
from .levels import Levels, unique_states

__all__ = ["walk_back", "greedy_walk"]


def walk_back(graph: StateGraph, levels: Levels) -> np.ndarray:
    """The path of Step 5 / Step 7 from the filled levels (module docstring).

    Parameters
    ----------
    graph : StateGraph
        The graph :func:`~scara_lib.search.fill_levels` filled.
    levels : Levels
        Its result; the goal must have been reached.

    Returns
    -------
    ndarray of int64, (L + 1 + switches, 1 + n)
        The states ``(k, i_1, ..., i_n)``, start first; a layer change is two
        consecutive rows with the same cell and different ``k``.
    """
    if levels.reached_at is None:
        raise ValueError("the goal was not reached: there is no path to walk back")
    fg, d = levels.flat, levels.flat_dist
    end_level = levels.reached_at
    goals = fg.goal_states[d[fg.goal_states] == end_level]
    if fg.linked is None or fg.layers == 1:
        path = _greedy(fg, d, int(goals[0]))
    else:
        path = _fewest_switches(fg, d, goals, end_level)
    return fg.unflat(path)


def _greedy(fg: FlatGraph, d: np.ndarray, end: int) -> list[int]:
    """One layer: at each state the first move (in ``moves`` order) from a state one level lower."""
    steps = [int(v) for v in fg.steps]
    back_open = None
    if fg.open_moves is not None:
        # back_open[j, s]: the move j *into* s is open, i.e. move j out of its predecessor s - steps[j]
        # (np.roll(a, k)[s] == a[s - k]; the wrap-around only touches the padding, never a path's state).
        # Not the opposite move out of s: edges may be one-way.
        back_open = np.stack([np.roll(row, v) for row, v in zip(fg.open_moves, steps)])
    return greedy_walk(d, end, [-v for v in steps], back_open)


def greedy_walk(dist: np.ndarray, end: int, back_steps, back_open=None) -> list[int]:
    """Step 5 on flat states: from ``end`` down through levels ``L - 1, ..., 0``.

    At each state the first of ``back_steps`` (flat offsets to a predecessor) that
    lands on a state one level lower, with ``back_open[j, state]`` (if given) True,
    is taken.  One state at a time with Python integers: a path is short, and numpy
    calls on a few elements would cost more than the lookups themselves.

    Returns
    -------
    list of int
        The flat states, start first.
    """
    steps = [int(v) for v in back_steps]
    d = dist.tolist() if dist.size <= 4096 else dist     # tiny grids: list lookups are faster
    state, path = int(end), [int(end)]
    for v in range(int(dist[end]) - 1, -1, -1):
        for j, s in enumerate(steps):
            prev = state + s
            if d[prev] == v and (back_open is None or back_open[j, state]):
                state = prev
                break
        else:
            raise AssertionError(f"no state of level {v} leads to state {state}")
        path.append(state)
    return path[::-1]


def _fewest_switches(fg: FlatGraph, d: np.ndarray, goals: np.ndarray, end_level: int) -> list[int]:
    """Two linked layers: the shortest path with the fewest layer changes (passes 1-3)."""
    half = fg.Pn
    steps = fg.steps.astype(np.int64)
    M = len(steps)

    def other(states):
        return np.where(states >= half, states - half, states + half)

    def partners(states, v):
        """The same cell in the other layer, at level v, where the layers are linked."""
        p = other(states)
        return p[fg.linked[states % half] & (d[p] == v)]

    def predecessors(states, v):
        """(len(states), M): the state one move back along each move, and whether it is at
        level v with that move allowed out of it."""
        back = states[:, None] - steps[None, :]
        hit = d[back] == v
        if fg.open_moves is not None:
            hit &= fg.open_moves[np.arange(M)[None, :], back]
        return back, hit

    # 1. the states on shortest paths, level by level from the goal
    on_path = [None] * (end_level + 1)
    on_path[end_level] = unique_states(np.concatenate([goals, partners(goals, end_level)]))
    for v in range(end_level, 0, -1):
        back, hit = predecessors(on_path[v], v - 1)
        prev = unique_states(back[hit])
        on_path[v - 1] = unique_states(np.concatenate([prev, partners(prev, v - 1)]))
    # 2. the fewest switches from the start, forward over those states; sw[v][j] belongs to
    #    on_path[v][j] (a predecessor is in the level below, a partner in the same level)
    never = np.iinfo(np.int32).max // 4
    sw = [np.where(on_path[0] == fg.start, 0, never).astype(np.int32)]
    for v in range(1, end_level + 1):
        here = on_path[v]
        back, hit = predecessors(here, v - 1)
        below = np.full(back.shape, never, dtype=np.int32)
        below[hit] = sw[v - 1][np.searchsorted(on_path[v - 1], back[hit])]
        best = below.min(axis=1)
        p = other(here)
        can = fg.linked[here % half] & (d[p] == v)
        out = best.copy()
        out[can] = np.minimum(best[can], best[np.searchsorted(here, p[can])] + 1)
        sw.append(out)

    def switches_to(state):
        v = int(d[state])
        j = int(np.searchsorted(on_path[v], state))
        return int(sw[v][j]) if j < on_path[v].size and on_path[v][j] == state else never

    # 3. the walk back: a move whenever one keeps the count, else a switch (Step 7)
    state = min((int(g) for g in goals), key=lambda g: (switches_to(g), g))
    path = [state]
    while state != fg.start:
        v, count = int(d[state]), switches_to(state)
        nxt = None
        for j, s in enumerate(steps):
            prev = state - int(s)
            if d[prev] == v - 1 and (fg.open_moves is None or fg.open_moves[j, prev]) \
                    and switches_to(prev) == count:
                nxt = prev
                break
        if nxt is None:            # no lower state on the best route here: the other layer
            nxt = state - half if state >= half else state + half
            if not (switches_to(nxt) == count - 1 and d[nxt] == v):
                raise AssertionError(f"the walk back is stuck at state {state}")
        state = int(nxt)
        path.append(state)
    return path[::-1]
