"""The safe planner's masks and fill written literally: one cell, one move at a time.

This is the oracle of ``plan(..., safe=True)`` (:mod:`scara_lib.collision.swept`
and :func:`scara_lib.planner.dual_fill` with ``edges``).  It is written from
the definitions only, without the fast masks' decomposition (links 1-2 per
column, the quill's horizontal distance, the cheap ``δ/2`` bound, adaptive
sampling):

- a cell is free for an elbow when the inverse kinematics of the cell's centre
  is valid (angle *and* stroke limits) and the exact clearance of that
  configuration (:func:`~scara_lib.collision.configuration_clearance`) is
  ``>= margin``;
- a face move from a cell to a neighbour inside the grid, with one elbow, is
  allowed when both ends are free and the certified clearance of the executed
  motion between the two centre configurations
  (:func:`~scara_lib.collision.verify_motion`) is ``>= margin``;
- the elbow change (swing) at a cell is allowed when θ2 of solution 1 is in the
  crossover band (:func:`~scara_lib.reference_planner.in_crossover_band`),
  both elbows are free there and ``verify_motion([q_1, q_2])`` keeps ``margin``.

``verify_motion`` and the fast masks are both certified lower bounds of the
same true minimum but not the same number: within ``tolerance`` of the margin
the two may decide a move differently.  :func:`compare_safe_masks` applies the
rule that matters (the fast masks never over-claim, and are complete up to the
tolerance) and counts the moves in between.

It is slow (one ``verify_motion`` per move, ~5 ms each): small grids only
(cell sizes 0.10-0.13 m).
"""
from __future__ import annotations

from collections import deque

import numpy as np

from .collision import as_box_arrays, configuration_clearance, verify_motion
from .kinematics import Scara
from .reference_planner import DIRECTIONS, in_crossover_band, literal_discretize

__all__ = ["literal_safe_masks", "literal_safe_plan", "compare_safe_masks"]


def literal_safe_masks(robot: Scara, scene, *, margin: float = 0.0, tolerance: float = 5e-4,
                       crossover_deg: float = 10.0, goal=None, start=None) -> dict:
    """The safe masks, cell by cell and move by move.

    Returns
    -------
    dict
        ``free`` (2, F, C, H) bool, ``edges`` (2, 6, F, C, H) bool in the order
        of :data:`scara_lib.reference_planner.DIRECTIONS` (that of
        ``planner.MOVES``), ``swing`` (F, C, H) bool; the numbers behind them:
        ``cell_clearance`` (2, F, C, H) (``-inf`` where the IK fails),
        ``edge_clearance`` (2, 6, F, C, H) and ``swing_clearance`` (F, C, H)
        (``verify_motion``'s clearance, NaN where the motion was not checked:
        an end not free, the neighbour outside the grid, a cell outside the
        band); ``q`` (2, F, C, H, 3) the centre configurations; ``ws`` the
        :func:`~scara_lib.reference_planner.literal_discretize` dict.
    """
    ws = literal_discretize(robot, scene, goal=goal, start=start)
    grid = ws["grid"]
    boxes = as_box_arrays(scene.obstacles)
    F, C, H = grid.shape
    # every cell's centre and both IK solutions there (one evaluation per cell,
    # batched: the same function applied to each centre)
    f, c, h = np.meshgrid(np.arange(F), np.arange(C), np.arange(H), indexing="ij")
    centre = grid.to_point(f, c, h)                                   # (F, C, H, 3)
    q, valid, _ = robot.ik(centre[..., 0], centre[..., 1], centre[..., 2])   # (2, F, C, H, 3), (2, F, C, H)
    cell_cl = np.full((2, F, C, H), -np.inf)
    for k in (0, 1):
        qk = q[k][valid[k]]
        if qk.size:
            cell_cl[k][valid[k]] = configuration_clearance(robot, boxes, qk[:, 0], qk[:, 1], qk[:, 2]).clearance
    free = valid & (cell_cl >= margin)

    edge_cl = np.full((2, 6, F, C, H), np.nan)
    swing_cl = np.full((F, C, H), np.nan)
    for k in (0, 1):
        for fi in range(F):
            for ci in range(C):
                for hi in range(H):
                    if not free[k, fi, ci, hi]:
                        continue
                    for i, (df, dc, dh) in enumerate(DIRECTIONS):
                        n = (fi + df, ci + dc, hi + dh)
                        if not (0 <= n[0] < F and 0 <= n[1] < C and 0 <= n[2] < H) or not free[(k,) + n]:
                            continue
                        edge_cl[k, i, fi, ci, hi] = verify_motion(
                            robot, boxes, [q[k, fi, ci, hi], q[(k,) + n]], tolerance=tolerance).clearance
    for fi in range(F):
        for ci in range(C):
            for hi in range(H):
                if not (free[0, fi, ci, hi] and free[1, fi, ci, hi]):
                    continue
                if not in_crossover_band(float(q[0, fi, ci, hi, 1]), crossover_deg):
                    continue
                swing_cl[fi, ci, hi] = verify_motion(
                    robot, boxes, [q[0, fi, ci, hi], q[1, fi, ci, hi]], tolerance=tolerance).clearance
    with np.errstate(invalid="ignore"):
        edges = edge_cl >= margin                                     # NaN compares False
        swing = swing_cl >= margin
    return {"free": free, "edges": edges, "swing": swing, "cell_clearance": cell_cl,
            "edge_clearance": edge_cl, "swing_clearance": swing_cl, "q": q, "ws": ws,
            "margin": float(margin), "tolerance": float(tolerance)}


def literal_safe_plan(robot: Scara, scene, *, margin: float = 0.0, tolerance: float = 5e-4,
                      crossover_deg: float = 10.0, masks: dict | None = None) -> dict:
    """Breadth-first search over the states (elbow, f, c, h) with the literal masks.

    A face move costs 1 (allowed by ``edges``; out of the start state the move
    is checked from the start configuration ``scene.start`` itself to the
    neighbour's centre configuration, as :func:`scara_lib.plan` does); an elbow
    change at a ``swing`` cell costs 0 (not at the start state: the robot is
    not at the start cell's centre configuration there).  A start whose own
    clearance is below ``margin`` reaches nothing.

    Returns
    -------
    dict
        ``reached``, ``iterations`` (the distance to the goal cell in either
        elbow, None if not reached), ``dist`` (2, F, C, H) (-1 never reached),
        ``start_clearance``, ``start_edge_clearance`` (6,) (NaN: not checked)
        and ``masks`` (:func:`literal_safe_masks`).
    """
    if masks is None:
        masks = literal_safe_masks(robot, scene, margin=margin, tolerance=tolerance, crossover_deg=crossover_deg)
    free, edges, swing, q, ws = masks["free"], masks["edges"], masks["swing"], masks["q"], masks["ws"]
    boxes = as_box_arrays(scene.obstacles)
    K, F, C, H = free.shape
    start_q = tuple(float(v) for v in ws["start_q"])
    sk = ws["start_elbow"] - 1
    s0 = (sk,) + tuple(int(v) for v in ws["start_cell"])
    goal = tuple(int(v) for v in ws["goal_cell"])
    dist = np.full((2, F, C, H), -1, dtype=np.int64)
    start_cl = float(verify_motion(robot, boxes, [start_q], tolerance=tolerance).clearance)
    start_edge_cl = np.full(6, np.nan)
    out = {"reached": False, "iterations": None, "dist": dist, "start_clearance": start_cl,
           "start_edge_clearance": start_edge_cl, "masks": masks}
    dist[s0] = 0
    if start_cl < margin:
        return out
    start_moves = []
    for i, (df, dc, dh) in enumerate(DIRECTIONS):
        n = (s0[1] + df, s0[2] + dc, s0[3] + dh)
        if 0 <= n[0] < F and 0 <= n[1] < C and 0 <= n[2] < H and free[(sk,) + n]:
            start_edge_cl[i] = verify_motion(robot, boxes, [start_q, q[(sk,) + n]], tolerance=tolerance).clearance
            if start_edge_cl[i] >= margin:
                start_moves.append((sk,) + n)
    queue = deque([s0])
    done = set()
    while queue:
        st = queue.popleft()
        if st in done:
            continue
        done.add(st)
        k, f, c, h = st
        d = int(dist[st])
        if (f, c, h) == goal:
            out.update(reached=True, iterations=d)
            return out
        nxt = []
        if st == s0:
            nxt = [(n, 1) for n in start_moves]
        else:
            for i, (df, dc, dh) in enumerate(DIRECTIONS):
                if edges[k, i, f, c, h]:
                    nxt.append(((k, f + df, c + dc, h + dh), 1))
            if swing[f, c, h]:
                nxt.append(((1 - k, f, c, h), 0))
        for n, w in nxt:
            if dist[n] < 0 or dist[n] > d + w:
                dist[n] = d + w
                (queue.appendleft if w == 0 else queue.append)(n)
    return out


def compare_safe_masks(fast_free, fast_edges, fast_swing, lit: dict) -> dict:
    """The fast masks against :func:`literal_safe_masks` under the tolerance rule.

    - ``over_claim``: moves (and swings) the fast masks allow although their
      ``verify_motion`` clearance is below ``margin - tolerance`` or was never
      checked (an end not free): must be 0;
    - ``missed``: moves the literal allows with clearance ``>= margin + tolerance``
      that the fast masks refuse: must be 0;
    - ``between``: moves decided differently whose clearance lies within
      ``tolerance`` of the margin (both answers are right);
    - ``free_diff``: cells whose freedom differs although their exact clearance
      is more than 1e-9 m from the margin: must be 0.

    Returns a dict of those counts (``edges_*`` and ``swing_*``) and the numbers
    of allowed moves on either side.
    """
    m, tol = lit["margin"], lit["tolerance"]
    out = {}
    with np.errstate(invalid="ignore"):
        near = np.abs(lit["cell_clearance"] - m) <= 1e-9
        out["free_diff"] = int(np.count_nonzero((np.asarray(fast_free) != lit["free"]) & ~near))
        out["free_near"] = int(np.count_nonzero((np.asarray(fast_free) != lit["free"]) & near))
        out["free_cells"] = int(np.count_nonzero(lit["free"]))
        for name, fast, cl in (("edges", fast_edges, lit["edge_clearance"]),
                               ("swing", fast_swing, lit["swing_clearance"])):
            fast = np.asarray(fast, dtype=bool)
            checked = ~np.isnan(cl)
            out[f"{name}_fast"] = int(np.count_nonzero(fast))
            out[f"{name}_literal"] = int(np.count_nonzero(cl >= m))
            out[f"{name}_over_claim"] = int(np.count_nonzero(fast & (~checked | (cl < m - tol))))
            out[f"{name}_missed"] = int(np.count_nonzero(~fast & (cl >= m + tol)))
            out[f"{name}_between"] = int(np.count_nonzero((fast != (cl >= m)) & (cl >= m - tol) & (cl < m + tol)))
            out[f"{name}_near_margin"] = int(np.count_nonzero((cl >= m - tol) & (cl < m + tol)))
    return out

