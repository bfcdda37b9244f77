"""Dijkstra and A*: the states in order of their cost, with a priority queue (:mod:`heapq`).

The flood fill (:mod:`scara_lib.search.levels`) counts *moves*: every move
costs 1 and the fill visits every state nearer than the goal.  Here every move
``j`` costs ``costs[j]`` (e.g. its length in metres) and a change of layer
(where the layers are linked) ``switch_cost``:

- **Dijkstra** pops the states in order of their cost from the start ``g``;
- **A*** in order of ``g + H``, where the heuristic ``H`` estimates the cost
  still to go.  With a *consistent* ``H`` (``H(u) <= cost(u, v) + H(v)`` for
  every move, ``H = 0`` at the goal) a state popped once is never improved
  later, so a closed state is never reopened and A* returns a path of the same
  optimal cost as Dijkstra.  (An *admissible* ``H``, one that never
  overestimates, is not enough with a closed list.)

Among paths of equal cost the heap prefers the fewer layer changes: it is
ordered by ``(g + H, switches, state)``, the state number breaking the last ties.

Examples
--------
>>> import numpy as np
>>> from scara_lib.search import StateGraph, flat
>>> free = np.ones((1, 3, 3), bool); free[0, 1, 1] = False
>>> goals = np.zeros_like(free); goals[0, 2, 2] = True
>>> moves = np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1]])                   # one diagonal
>>> g = StateGraph(free=free, moves=moves, start=(0, 0, 0), goals=goals)
>>> r = heap_search(flat(g), costs=np.array([1, 1, 1, 1, 1.5]))
>>> r.cost, r.n_expanded <= 9
(3.5, True)
"""
from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from .graph import FlatGraph

__all__ = ["HeapResult", "heap_search", "path_of"]


@dataclass(frozen=True, eq=False)
class HeapResult:
    """The outcome of :func:`heap_search`.

    ``goal_state`` (flat) or None, its ``cost`` (NaN when not reached),
    ``n_expanded`` states popped and expanded (the goal included), ``n_reached``
    states given a cost, ``closed`` (K·Pn,) bool the expanded states, ``parent``
    the flat parent of every reached state (-1 for the start).
    """

    goal_state: int | None
    cost: float
    n_expanded: int
    n_reached: int
    closed: np.ndarray
    parent: np.ndarray


def heap_search(fg: FlatGraph, *, costs, switch_cost: float = 0.0, heuristic=None, allowed=None) -> HeapResult:
    """Dijkstra (``heuristic=None``) or A* over a flat graph (module docstring).

    Parameters
    ----------
    fg : FlatGraph
    costs : array_like, (M,)
        The cost of each move (>= 0).
    switch_cost : float
        The cost of a change of layer (>= 0).
    heuristic : ndarray, (Pn,), optional
        ``H`` per padded cell (the same in both layers); it must be consistent.
    allowed : callable, optional
        ``allowed(state) -> verdicts`` indexed by move: ``verdicts[j]`` is true when move
        ``j`` out of the expanded ``state`` may be taken (read only for the moves into
        free states not yet expanded; decided lazily, e.g. motions certified only when
        the search reaches them); default: every move into an allowed state (and open,
        with ``fg.open_moves``).

    Returns
    -------
    HeapResult
    """
    S, half = fg.allowed.size, fg.Pn
    # plain Python containers and memoryviews: the loop below runs once per state, and indexing
    # them costs less than numpy scalars
    free, goal = _byte_copy(fg.allowed), _byte_copy(fg.goal)
    link = _byte_copy(fg.linked) if fg.linked is not None else None
    opened = [_byte_copy(row) for row in fg.open_moves] if fg.open_moves is not None else None
    offs = [(j, int(o), float(c)) for j, (o, c) in enumerate(zip(fg.steps, np.asarray(costs, dtype=float)))]
    h = memoryview(np.ascontiguousarray(heuristic, dtype=float).reshape(-1)) if heuristic is not None else None
    INF = math.inf
    # the per-state arrays start as zeros (np.zeros: pages the system gives on first touch), so a search
    # touches the memory of the states it reaches, not of the whole grid (hundreds of MB at 5 mm cells):
    # a state is reached when sw1, its layer changes + 1, is not 0; its cost g is valid only then
    g_arr, sw1_arr, parent_arr = np.zeros(S), np.zeros(S, dtype=np.int32), np.zeros(S, dtype=np.int64)
    g, sw1, parent = memoryview(g_arr), memoryview(sw1_arr), memoryview(parent_arr)
    closed = bytearray(S)                # (1 byte a state: a bytearray, the fastest to test)
    s0 = fg.start
    g[s0], sw1[s0], parent[s0] = 0.0, 1, -1
    heap = [(h[s0 % half] if h is not None else 0.0, 0, s0)]
    push, pop = heapq.heappush, heapq.heappop
    n_exp, n_reached, goal_state = 0, 1, None
    while heap:
        _, s_sw, s = pop(heap)
        if closed[s]:
            continue                                   # a stale entry: s was popped cheaper before
        closed[s] = 1
        n_exp += 1
        if goal[s]:
            goal_state = s
            break
        gs = g[s]
        # (the loop runs once per expanded state: one sum per move, the open test only with open moves)
        if opened is None:
            cand = [(n, gs + c, j) for j, off, c in offs if free[n := s + off] and not closed[n]]
        else:
            cand = [(n, gs + c, j) for j, off, c in offs if free[n := s + off] and not closed[n] and opened[j][s]]
        if allowed is not None and cand:
            verdict = allowed(s)
            cand = [t for t in cand if verdict[t[2]]]
        # the elbow change: the same cell in the other layer (never out of the start itself)
        if link is not None and s != s0 and link[s % half]:
            n = s - half if s >= half else s + half
            if free[n] and not closed[n]:
                cand.append((n, gs + switch_cost, -1))
        for n, ng, j in cand:
            nsw = s_sw + 1 if j < 0 else s_sw
            seen = sw1[n]
            if seen:
                gn = g[n]
                if not (ng < gn or (ng == gn and nsw + 1 < seen)):
                    continue
            elif ng < INF:                             # as if an unreached state's cost were inf
                n_reached += 1
            else:
                continue
            g[n] = ng
            sw1[n] = nsw + 1
            parent[n] = s
            push(heap, (ng + h[n % half] if h is not None else ng, nsw, n))
    cost = g[goal_state] if goal_state is not None else math.nan
    closed_np = np.frombuffer(closed, dtype=bool)
    closed_np.flags.writeable = False
    return HeapResult(goal_state=goal_state, cost=cost, n_expanded=n_exp, n_reached=n_reached, closed=closed_np,
                      parent=parent_arr)


def _byte_copy(a: np.ndarray) -> bytearray:
    """A bool array as a bytearray, one byte a state (one copy: the array's buffer, read directly)."""
    return bytearray(memoryview(np.ascontiguousarray(a)).cast("B"))


def path_of(result: HeapResult) -> list[int]:
    """The flat states from the start to the goal, following the parents."""
    if result.goal_state is None:
        raise ValueError("the goal was not reached: there is no path")
    path = [result.goal_state]
    while (p := int(result.parent[path[-1]])) >= 0:
        path.append(p)
    return path[::-1]
