"""Self-checks of notebook 07 (beyond the paper).

====  ==============================  =====================================================
07-1  :func:`check_astar_heuristic`   A*'s straight-line heuristic between two cell centres
07-2  :func:`check_joint_free_mask`   the free nodes of a (θ1, θ2, d) joint grid, from the
                                      exact clearance
07-3  :func:`check_farthest_safe`     one greedy step of :func:`scara_lib.smoothing.shortcut`
07-4  :func:`check_synchronised_move` one synchronised trapezoidal move: its duration and
                                      the ramp fraction all joints share
07-5  :func:`check_astar`             A* itself on the dual grid (a :class:`AStarProblem`)
====  ==============================  =====================================================

Each compares the student's function with the library on fixed and seeded random
cases: the Euclidean heuristic of :func:`scara_lib.planners.plan_metric`, the
clearance of :func:`scara_lib.collision.clearance.configuration_clearance` on the
nodes of a :class:`~scara_lib.grid.JointGrid`, the verdicts of
:func:`scara_lib.collision.certify_segments`, the durations of
:func:`scara_lib.timing.segment_time` and the optimal cost of
:func:`scara_lib.search.heap_search` (the search of ``plan_metric``).
:func:`check_trapezoid_time` (one joint's rest-to-rest time) is an earlier exercise,
kept for its callers; :func:`example_astar_problem` and :func:`astar_problem` are the
problems exercise 07-5 starts from.
"""
from __future__ import annotations

import functools
import heapq
import math

import numpy as np

from .. import _checks
from ..data import load_robot, load_scene
from ..collision import certify_segments
from ..collision.clearance import configuration_clearance
from ..grid import moves_of
from ..planners import plan
from ..planners.dual_grid import dual_grid
from ..planners.metric import diagonals_cross_seam
from ..search import StateGraph, flat, heap_search, path_of
from ..timing import segment_time, trapezoid_time
from ._report import (BadAnswer, Case, CheckReport, as_cells, as_integer, as_real, as_reals, fmt_cell, fmt_cells,
                      inside, run, safe_repr)

__all__ = ["check_astar_heuristic", "check_joint_free_mask", "check_farthest_safe", "check_synchronised_move",
           "check_astar", "check_trapezoid_time", "astar_heuristic_reference", "joint_free_mask_reference",
           "farthest_safe_reference", "synchronised_move_reference", "AStarProblem", "example_astar_problem",
           "astar_problem"]


# ------------------------------------------------------------------ 07-1: A*'s heuristic
def astar_heuristic_reference(cell, goal_cell, relation: float, dz: float) -> float:
    """Straight-line distance (metres) between the centres of two cells ``(f, c, h)``.

    Rows and columns are ``relation`` apart, layers ``dz`` (eqs. 11-13).

    Examples
    --------
    >>> astar_heuristic_reference((0, 0, 0), (3, 4, 0), 0.02, 0.021)
    0.1
    """
    df, dc, dh = (int(a) - int(b) for a, b in zip(cell, goal_cell))
    return math.sqrt((df * relation) ** 2 + (dc * relation) ** 2 + (dh * dz) ** 2)


def check_astar_heuristic(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 07-1: ``astar_heuristic(cell, goal_cell, relation, dz)`` in metres.

    The Euclidean distance between the centres of ``cell`` and ``goal_cell``
    (rows and columns ``relation`` apart, layers ``dz``); compared within 1e-9 m.
    A larger value is reported as not admissible (it can overestimate the cost
    still to go), a smaller one as admissible but not the heuristic asked for.
    """
    fixed = [((5, 5, 3), (5, 5, 3), 0.02, 0.021, "the goal cell itself"),
             ((0, 0, 0), (3, 4, 0), 0.02, 0.021, "a move in one layer (3-4-5)"),
             ((7, 2, 0), (7, 2, 6), 0.02, 0.021, "straight up: only layers, dz = 21 mm"),
             ((1, 1, 1), (2, 2, 2), 0.02, 0.021, "one diagonal move of the 26"),
             ((30, 12, 4), (10, 40, 1), 0.025, 0.02625, "Cobra 600 at 2.5 cm"),
             ((2, 9, 5), (9, 2, 0), 0.03, 0.01, "flat cells (dz much smaller)")]
    rng = np.random.default_rng(701)
    for k in range(8):
        a = tuple(int(v) for v in rng.integers(0, 60, 3))
        b = tuple(int(v) for v in rng.integers(0, 60, 3))
        rel = float(np.round(rng.uniform(0.005, 0.04), 4))
        dz = float(np.round(rng.uniform(0.005, 0.04), 4))
        fixed.append((a, b, rel, dz, f"random {k + 1} (seed 701)"))
    cases = []
    for a, b, rel, dz, label in fixed:
        exp = astar_heuristic_reference(a, b, rel, dz)

        def verify(ans, exp=exp):
            v = as_real(ans, "metres")
            if abs(v - exp) <= 1e-9:
                return None
            if v > exp:
                return (f"{v:.6f} m, expected {exp:.6f} m: more than the straight-line distance, so it can "
                        "overestimate the cost still to go (not admissible)")
            return (f"{v:.6f} m, expected {exp:.6f} m: admissible but lower than the distance between the "
                    "cell centres (A* then expands more states)")

        cases.append(Case(label, (a, b, rel, dz),
                          [("input", f"cell = {a}, goal_cell = {b}, relation = {rel:.4f} m, dz = {dz:.4f} m")],
                          f"{exp:.6f} m", verify, show=lambda a: f"{a!r}"))
    return run("check_astar_heuristic", student_fn, cases, draw=draw)


# ------------------------------------------------------------------ 07-2: trapezoidal profile
def check_trapezoid_time(student_fn, *, draw: bool = True) -> CheckReport:
    """The former exercise 07-2 (kept for older copies of the notebook): ``trapezoid_time(distance, v_max, a_max)`` in seconds.

    The shortest rest-to-rest time of one joint over ``|distance|`` with speed
    limit ``v_max`` and acceleration limit ``a_max``
    (:func:`scara_lib.timing.trapezoid_time`): ``|D|/v + v/a`` when the joint
    reaches full speed (``|D| >= v²/a``), else ``2·sqrt(|D|/a)``.  Compared
    within a relative 1e-9.
    """
    cobra = load_robot("cobra600")
    v1, a1 = cobra.velocity_limits[0], cobra.acceleration_limits[0]
    v3, a3 = cobra.velocity_limits[2], cobra.acceleration_limits[2]
    fixed = [(3.0, 1.0, 1.0, "cruises: 1 s up, 2 s at full speed, 1 s down"),
             (0.25, 1.0, 1.0, "too short to reach full speed (a triangle)"),
             (1.0, 1.0, 1.0, "reaches full speed exactly at the middle"),
             (0.0, 2.0, 5.0, "no motion"),
             (-1.5, 1.0, 2.0, "a negative displacement (the joint moves back)"),
             (math.radians(90.0), v1, a1, "Cobra 600 joint 1 turns 90°"),
             (math.radians(5.0), v1, a1, "Cobra 600 joint 1 turns 5°"),
             (0.21, v3, a3, "Cobra 600 quill, the whole stroke")]
    rng = np.random.default_rng(702)
    for k in range(6):
        d = float(np.round(rng.uniform(-3.0, 3.0), 4))
        v = float(np.round(rng.uniform(0.2, 8.0), 3))
        a = float(np.round(rng.uniform(1.0, 40.0), 3))
        fixed.append((d, v, a, f"random {k + 1} (seed 702)"))
    cases = []
    for d, v, a, label in fixed:
        exp = trapezoid_time(d, v, a)

        def verify(ans, exp=exp):
            t = as_real(ans, "seconds")
            return None if abs(t - exp) <= 1e-9 * max(1.0, exp) else f"{t:.6f} s, expected {exp:.6f} s"

        cases.append(Case(label, (d, v, a),
                          [("input", f"distance = {d:.6g}, v_max = {v:.6g} /s, a_max = {a:.6g} /s²"),
                           ("full speed needs", f"|distance| >= v_max²/a_max = {v * v / a:.6g}")],
                          f"{exp:.6f} s", verify, show=lambda t: f"{t!r}"))
    return run("check_trapezoid_time", student_fn, cases, draw=draw)


# ------------------------------------------------------------------ 07-3: one shortcut step
def farthest_safe_reference(robot, scene, joints, i: int, margin: float) -> int:
    """The largest ``j > i + 1`` whose straight motion ``joints[i] -> joints[j]`` keeps ``margin``, else ``i + 1``.

    Decided as :func:`scara_lib.verify_motion` decides it (through
    :func:`scara_lib.collision.certify_segments`, whose verdicts are verify_motion's).
    """
    q = np.asarray(joints, dtype=float)
    if i + 2 >= len(q):
        return i + 1
    js = np.arange(i + 2, len(q))
    ok = certify_segments(robot, scene.obstacles, q[i], q[js], margin=margin)
    return int(js[ok][-1]) if ok.any() else i + 1


#: (scene, waypoint i, margin m, label): moves of the safe plans of two Cobra 600 scenes
_SHORTCUT_CASES = (
    ("fig08_environment", 0, 0.0, "the start of the fig08 path (the farthest is not the first gap)"),
    ("fig08_environment", 21, 0.0, "halfway along the fig08 path"),
    ("fig08_environment", 0, 0.03, "the start of the fig08 path, keeping 30 mm"),
    ("cobra600_elbow_ring", 0, 0.0, "the start of the elbow-ring path"),
    ("cobra600_elbow_ring", 39, 0.0, "the elbow-ring path before its elbow change"),
    ("cobra600_elbow_ring", 44, 0.0, "the elbow-ring path after its elbow change"),
    ("cobra600_elbow_ring", 59, 0.0, "two waypoints before the goal"),
    ("cobra600_elbow_ring", 60, 0.0, "the last move (nothing to skip)"),
)


@functools.lru_cache(maxsize=None)
def case_path(name: str):
    """``(robot, scene, joints)``: the safe plan of a bundled scene whose waypoints the
    cases of :func:`check_farthest_safe` refer to (planned once; ``joints`` read-only)."""
    scene = load_scene(name)
    robot = load_robot(scene.robot)
    joints = np.array(plan(robot, scene, safe=True).joints)
    joints.setflags(write=False)
    return robot, scene, joints


def check_farthest_safe(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 07-3: ``farthest_safe(robot, scene, joints, i, margin)`` returns an index ``j``.

    The greedy step of :func:`scara_lib.smoothing.shortcut`: the **farthest**
    later waypoint ``j > i + 1`` such that the straight joint motion from
    ``joints[i]`` to ``joints[j]`` keeps ``margin``
    (``verify_motion(robot, scene, [joints[i], joints[j]]).clearance >= margin``),
    or ``i + 1`` when none does.  Cases: waypoints of the safe plans of two
    Cobra 600 scenes.  Safety is not monotone along the path (a motion to ``j``
    may clear an obstacle that the motion to ``j - 1`` hits), so a scan that stops
    at the first unsafe ``j`` can return too little.
    """
    cases = []
    for name, i, margin, label in _SHORTCUT_CASES:
        robot, scene, q = case_path(name)
        exp = farthest_safe_reference(robot, scene, q, i, margin)

        def verify(ans, exp=exp, i=i, n=len(q)):
            j = as_integer(ans, kind="a waypoint index (an int)")
            if not i < j < n:
                return f"{j} is not a later waypoint of this path (expected {i} < j < {n})"
            if j == exp:
                return None
            if j < exp:
                return (f"{j}, expected {exp}: the straight motion to waypoint {exp} keeps the margin too, and it "
                        "is farther")
            return f"{j}, expected {exp}: the straight motion to waypoint {j} does not keep the margin"

        cases.append(Case(label, (robot, scene, q, i, margin),
                          [("path", f"plan(robot, load_scene({name!r}), safe=True).joints, {len(q)} waypoints"),
                           ("i", str(i)), ("margin", f"{1000 * margin:.1f} mm")],
                          str(exp), verify, show=lambda a: f"{a!r}"))
    return run("check_farthest_safe", student_fn, cases, draw=draw)


# ------------------------------------------------------------------ 07-2: the joint grid's free nodes
def _joint_axes(robot, shape, *, endpoint: bool = True):
    """The node values of each joint: ``n_j`` nodes from the lower to the upper limit (``endpoint``:
    the upper limit included, as :attr:`scara_lib.grid.JointGrid.axes`)."""
    lims = (robot.theta1_limits, robot.theta2_limits, robot.d_limits)
    return [np.linspace(lo, hi, n, endpoint=endpoint) if n > 1 else np.array([lo]) for (lo, hi), n in zip(lims, shape)]


def _node_clearance(robot, scene, shape, *, endpoint: bool = True) -> np.ndarray:
    """:func:`configuration_clearance` of every node, (n1, n2, n3) metres."""
    t1, t2, d = _joint_axes(robot, shape, endpoint=endpoint)
    T1, T2, D = np.meshgrid(t1, t2, d, indexing="ij")
    return configuration_clearance(robot, scene, T1, T2, D).clearance


def joint_free_mask_reference(robot, scene, shape, margin: float) -> np.ndarray:
    """The free nodes of a joint grid: ``clearance >= margin`` at every node, (n1, n2, n3) bool.

    Node ``(i, j, k)`` is the configuration ``(θ1[i], θ2[j], d[k])``, each joint's
    ``n`` nodes evenly spaced from its lower to its upper limit, both included (the
    nodes of :class:`scara_lib.grid.JointGrid`); the clearance is the exact one of
    :func:`scara_lib.collision.clearance.configuration_clearance` (metres).

    Examples
    --------
    >>> from scara_lib import load_robot, load_scene
    >>> m = joint_free_mask_reference(load_robot("cobra600"), load_scene("fig08_environment"), (9, 11, 3), 0.0)
    >>> m.shape, m.dtype, bool(m.any() and not m.all())
    ((9, 11, 3), dtype('bool'), True)
    """
    return _node_clearance(robot, scene, tuple(int(n) for n in shape)) >= margin


#: (robot, scene, shape, margin m, label); margin None: the clearance of one node (a tie)
_JOINT_CASES = (
    ("cobra600", "fig08_environment", (12, 16, 4), 0.0, "Cobra 600 in fig08, a coarse grid, margin 0"),
    ("cobra600", "fig08_environment", (12, 16, 4), 0.02, "the same grid keeping 20 mm"),
    ("cobra600", "fig08_environment", (20, 20, 5), 0.01, "a square θ1 x θ2 grid (20 x 20), keeping 10 mm"),
    ("cobra600", "fig08_environment", (10, 14, 2), 0.0, "two nodes of d: the two ends of the stroke"),
    ("cobra600", "cobra600_elbow_ring", (25, 37, 6), 0.005, "the elbow-ring scene, keeping 5 mm"),
    ("paper_scara", "fig15_elbow_change", (24, 30, 8), 0.0, "the paper's arm in Fig. 15's scene"),
    ("paper_scara", "paper_fig08", (16, 22, 5), 0.03, "the paper's arm in Fig. 8, keeping 30 mm"),
    ("cobra600", "fig08_environment", (15, 21, 4), None, "a margin equal to the clearance of one node"),
)


@functools.lru_cache(maxsize=None)
def _joint_case(robot_name: str, scene_name: str, shape: tuple, margin):
    """``(robot, scene, margin, clearance)`` of one case (the tie's margin picked from the clearance)."""
    robot, scene = load_robot(robot_name), load_scene(scene_name)
    cl = _node_clearance(robot, scene, shape)
    if margin is None:                  # a node with clearance in the middle of the positive ones
        pos = np.sort(cl[cl > 0].ravel())
        margin = float(pos[len(pos) // 2])
    cl.setflags(write=False)
    return robot, scene, float(margin), cl


def _node_text(robot, shape, node, cl) -> str:
    t1, t2, d = (ax[v] for ax, v in zip(_joint_axes(robot, shape), node))
    return (f"node {fmt_cell(node)}: θ1 = {math.degrees(t1):.2f}°, θ2 = {math.degrees(t2):.2f}°, d = {d:.4f} m, "
            f"clearance {1000 * cl[node]:+.3f} mm")


def _joint_mask_problem(robot, scene, shape, margin, cl, ans) -> str | None:
    """Why the mask ``ans`` differs from ``cl >= margin`` (None if it does not)."""
    try:
        m = np.asarray(ans)
    except Exception:  # noqa: BLE001
        raise BadAnswer("return a boolean numpy array of shape (n1, n2, n3): True where a node is free") from None
    n1, n2, n3 = shape
    if m.dtype != bool:
        raise BadAnswer(f"return a boolean array (True = free), got an array of dtype {m.dtype} and shape "
                        f"{m.shape}")
    if m.shape != shape:
        if m.shape == (n2, n1, n3):
            return (f"your mask has shape {m.shape}, expected {shape} = (n1, n2, n3): θ1 and θ2 are swapped "
                    "(np.meshgrid's default indexing is 'xy'; use indexing='ij')")
        return f"your mask has shape {m.shape}, expected {shape} = (n1, n2, n3), node [i, j, k] = (θ1[i], θ2[j], d[k])"
    exp = cl >= margin
    diff = np.argwhere(m != exp)
    if not len(diff):
        return None
    if n1 == n2 and np.array_equal(m, exp.transpose(1, 0, 2)):
        return ("your mask is the right one with θ1 and θ2 swapped (node [i, j, k] must be (θ1[i], θ2[j], d[k]): "
                "np.meshgrid(..., indexing='ij'))")
    node = tuple(int(v) for v in diff[0])
    text = (f"{len(diff)} of {m.size} nodes differ, e.g. {_node_text(robot, shape, node, cl)}: expected "
            f"{'free' if exp[node] else 'not free'} at margin {1000 * margin:.3f} mm")
    if margin > 0 and np.array_equal(m, cl >= 0):
        text += ". Your mask is clearance >= 0: the margin is ignored"
    elif np.array_equal(m, cl > margin):
        text += (". Your mask is clearance > margin: a node whose clearance equals the margin keeps the margin, "
                 "so it is free (>=)")
    elif np.array_equal(m, _node_clearance(robot, scene, shape, endpoint=False) >= margin):
        text += (". Your nodes stop one step short of the upper joint limits: each axis runs from the lower "
                 "to the upper limit, both included (np.linspace(lo, hi, n))")
    return text


def check_joint_free_mask(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 07-2: ``joint_free_mask(robot, scene, shape, margin)`` returns a boolean (n1, n2, n3) array.

    ``shape = (n1, n2, n3)`` nodes along θ1, θ2 and d, each evenly spaced from the
    joint's lower to its upper limit, both included (``robot.theta1_limits``,
    ``robot.theta2_limits``, ``robot.d_limits``: the nodes of
    :class:`~scara_lib.grid.JointGrid`); ``mask[i, j, k]`` is True when the exact
    clearance of the configuration ``(θ1[i], θ2[j], d[k])``
    (:func:`~scara_lib.collision.clearance.configuration_clearance`) is at least
    ``margin`` metres.  Reference: :func:`joint_free_mask_reference`.  A mask with
    θ1 and θ2 swapped, the margin ignored, ``>`` instead of ``>=`` or nodes that stop
    short of the upper limits is named as such.
    """
    cases = []
    for rname, sname, shape, margin, label in _JOINT_CASES:
        robot, scene, margin, cl = _joint_case(rname, sname, shape, margin)
        exp = cl >= margin

        def verify(ans, robot=robot, scene=scene, shape=shape, margin=margin, cl=cl):
            return _joint_mask_problem(robot, scene, shape, margin, cl, ans)

        def show(ans):
            m = np.asarray(ans)
            if m.dtype != bool:
                return safe_repr(ans, 200)
            return f"a boolean array of shape {m.shape}, {int(m.sum())} nodes free"

        inputs = [("robot, scene", f"load_robot({rname!r}), load_scene({sname!r}) ({len(scene.obstacles)} boxes)"),
                  ("shape", f"{shape} nodes along (θ1, θ2, d)"),
                  ("margin", f"{margin!r} m ({1000 * margin:.3f} mm)")]
        cases.append(Case(label, (robot, scene, shape, margin), inputs,
                          f"a boolean array of shape {shape}, {int(exp.sum())} of {exp.size} nodes free",
                          verify, show=show))
    return run("check_joint_free_mask", student_fn, cases, draw=draw)


# ------------------------------------------------------------------ 07-4: the synchronised trapezoid
def synchronised_move_reference(delta, v_max, a_max) -> tuple[float, float]:
    """``(T, ρ)`` of one segment: :func:`scara_lib.timing.segment_time` of a single segment.

    Examples
    --------
    >>> T, rho = synchronised_move_reference((1.0, 1.0, 0.0), (1.0, 10.0, 1.0), (4.0, 2.0, 10.0))
    >>> round(T, 9), round(rho, 9)
    (1.5, 0.333333333)
    """
    T, rho = segment_time([delta], v_max, a_max)
    return float(T[0]), float(rho[0])


def _limit_breach(delta, v, a, T: float, rho: float) -> str | None:
    """The first joint whose speed or acceleration limit ``(T, ρ)`` exceeds, as a sentence."""
    names = ("θ1", "θ2", "d")
    for k in range(3):
        D = abs(delta[k])
        if D == 0:
            continue
        if not (0 < rho <= 0.5) or T <= 0:
            return None
        speed, acc = D / ((1 - rho) * T), D / (rho * (1 - rho) * T * T)
        if speed > v[k] * (1 + 1e-9):
            return f"with T and ρ joint {k + 1} ({names[k]}) would need speed {speed:.6g} > v_max = {v[k]:.6g}"
        if acc > a[k] * (1 + 1e-9):
            return (f"with T and ρ joint {k + 1} ({names[k]}) would need acceleration {acc:.6g} > "
                    f"a_max = {a[k]:.6g}")
    return None


def _sync_problem(delta, v, a, exp_T, exp_rho, ans) -> str | None:
    try:
        per_joint = (isinstance(ans, (tuple, list)) and len(ans) == 2 and np.size(ans[0]) > 1) or \
            (isinstance(ans, np.ndarray) and ans.ndim == 2 and ans.shape[0] == 2)
    except Exception:  # noqa: BLE001 - an answer numpy cannot size: as_reals says what is wrong
        per_joint = False
    if per_joint:
        return ("your T is one time per joint: the joints of a synchronised move start and stop together, so "
                "the move has one duration T (and one ramp fraction ρ)")
    T, rho = as_reals(ans, 2, what="the answer", names=("T", "rho"))
    tol = 1e-9 * max(1.0, exp_T)
    if exp_T == 0.0:
        if T != 0.0:
            return f"T = {T!r}, expected 0: no joint moves"
        return None if 0.0 <= rho <= 0.5 else f"ρ = {rho!r}: a ramp fraction lies in [0, 0.5]"
    if abs(T - exp_T) <= tol and abs(rho - exp_rho) <= 1e-9:
        return None
    head = f"T = {T:.9f} s, ρ = {rho:.9f}; expected T = {exp_T:.9f} s, ρ = {exp_rho:.9f}"
    breach = _limit_breach(delta, v, a, T, rho)
    if breach is not None:
        return f"{head}: {breach}"
    if not 0 < rho <= 0.5:
        return f"{head}: the ramp fraction ρ lies in (0, 0.5] (accelerate for ρT, cruise, brake for ρT)"
    if T > exp_T + tol:
        return f"{head}: your move keeps every limit but is slower than it needs to be"
    return f"{head}: for this T the shortest move has the ramp fraction {exp_rho:.9f}"


def _sync_fixed():
    """The fixed cases of :func:`check_synchronised_move`: ``(Δ, v_max, a_max, label)``."""
    cobra = load_robot("cobra600")
    v, a = tuple(cobra.velocity_limits), tuple(cobra.acceleration_limits)
    return [
        ((1.0, 1.0, 0.0), (1.0, 10.0, 1.0), (4.0, 2.0, 10.0),
         "section 4's example: longer than either joint alone (they must share ρ)"),
        ((3.0, 0.0, 0.0), (1.0, 1.0, 1.0), (1.0, 1.0, 1.0), "one joint moves, the others stand still (it cruises)"),
        ((0.0, 0.0, 0.25), (1.0, 1.0, 1.0), (1.0, 1.0, 1.0), "only d moves, too little to reach full speed"),
        ((0.0, 0.0, 0.0), (1.0, 2.0, 0.5), (5.0, 5.0, 2.0), "no joint moves"),
        ((2.0, 2.0, 2.0), (1.0, 1.0, 1.0), (1.0, 1.0, 1.0), "three equal joints: one trapezoid"),
        ((-1.5, 0.5, 0.0), (1.0, 1.0, 1.0), (2.0, 2.0, 2.0), "a negative displacement (the joint moves back)"),
        ((0.2, 0.2, 0.0), (1.0, 1.0, 1.0), (10.0, 0.1, 1.0), "joint 2 accelerates slowly: a triangle (ρ = ½)"),
        ((0.5, 0.01, 0.0), (2.0, 0.01, 1.0), (100.0, 100.0, 1.0), "joint 2 barely moves but is slow: it decides"),
        ((math.radians(90.0), math.radians(-40.0), 0.05), v, a, "Cobra 600: a long move"),
        ((math.radians(5.0), math.radians(3.0), 0.0), v, a, "Cobra 600: a short move"),
        ((math.radians(2.0), 0.0, 0.21), v, a, "Cobra 600: the quill's whole stroke"),
    ]


def check_synchronised_move(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 07-4: ``synchronised_move(delta, v_max, a_max)`` returns ``(T, rho)``.

    One segment of a joint path, executed as :mod:`scara_lib.timing` executes it:
    every joint ``k`` moves by ``delta[k]`` with the same trapezoidal profile scaled
    by its displacement (all start and stop together, accelerate for ``ρT``, cruise,
    brake for ``ρT``), within ``|Δ_k| / ((1 - ρ) T) <= v_k`` and
    ``|Δ_k| / (ρ (1 - ρ) T²) <= a_k``.  ``T`` is the shortest such duration (seconds)
    and ``ρ`` its ramp fraction, in (0, 0.5]; a segment that does not move has
    ``T = 0`` (any ρ in [0, 0.5]).  Reference: :func:`scara_lib.timing.segment_time`;
    compared within a relative 1e-9 (``T``) and 1e-9 (``ρ``).  A wrong answer is
    told which joint's limit it breaks, or that it is slower than needed.
    """
    fixed = _sync_fixed()
    rng = np.random.default_rng(704)
    for k in range(6):
        d = np.round(rng.uniform(-3.0, 3.0, 3), 4) * (rng.random(3) < 0.8)
        v = np.round(rng.uniform(0.2, 8.0, 3), 3)
        a = np.round(rng.uniform(1.0, 40.0, 3), 3)
        fixed.append((tuple(float(x) for x in d), tuple(float(x) for x in v), tuple(float(x) for x in a),
                      f"random {k + 1} (seed 704)"))
    cases = []
    for d, v, a, label in fixed:
        T, rho = synchronised_move_reference(d, v, a)

        def verify(ans, d=d, v=v, a=a, T=T, rho=rho):
            return _sync_problem(d, v, a, T, rho, ans)

        Dm = np.abs(d)
        inputs = [("delta", f"({', '.join(f'{x:.6g}' for x in d)})"),
                  ("v_max", f"({', '.join(f'{x:.6g}' for x in v)}) per second"),
                  ("a_max", f"({', '.join(f'{x:.6g}' for x in a)}) per second²"),
                  ("each joint alone", ", ".join(f"{trapezoid_time(x, vv, aa):.6f} s" for x, vv, aa in zip(Dm, v, a)))]
        cases.append(Case(label, (d, v, a), inputs, f"T = {T:.9f} s, rho = {rho:.9f}", verify,
                          show=lambda ans: safe_repr(ans, 200)))
    return run("check_synchronised_move", student_fn, cases, draw=draw)


# ------------------------------------------------------------------ 07-5: A* on the dual grid
#: the 26 moves of the 3 x 3 x 3 block (:func:`scara_lib.grid.moves_of` (3) order)
_MOVES_26 = tuple(tuple(int(v) for v in m) for m in moves_of(3))


def _as_state(state, shape) -> tuple[int, int, int, int]:
    """``state`` as four plain ints ``(f, c, h, T)`` inside the grid, else an InputError."""
    try:
        s = tuple(int(v) for v in state)
        ok = len(s) == 4 and all(float(v) == float(w) for v, w in zip(state, s))
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok or s[3] not in (1, 2) or not inside(s[:3], shape):
        raise _checks.InputError(f"a state is (f, c, h, T) with the cell inside the grid of shape {shape} and "
                                 f"T = 1 or 2, got {safe_repr(state, 80)}")
    return s


class AStarProblem:
    """One search on the paper's dual grid: what exercise 07-5's A* is given.

    A state is ``(f, c, h, T)``: the cell ``(f, c, h)`` in matrix ``T`` (1 or 2,
    the elbow solution), as in every exercise of the course.

    Parameters and attributes
    -------------------------
    free : ndarray of bool, (2, F, C, H)
        ``free[T - 1][f, c, h]``: state ``(f, c, h, T)`` may be entered (read-only).
    cross : ndarray of bool, (F, C, H)
        The crossover band: where the two matrices are linked (read-only).
    start : (f, c, h, T)
        A free state.
    goal : (f, c, h)
        The goal cell; the goal states are the goal cell in each matrix where it is free.
    relation, dz : float
        Metres between the centres of neighbouring rows and columns, and of layers.

    Notes
    -----
    :meth:`neighbours` gives the legal moves, those of
    :func:`scara_lib.planners.plan_metric` (26 neighbours, the paper's rule): the
    26 neighbours inside the grid and free in the same matrix, and the elbow change
    (the same cell in the other matrix) where the cell is in the band and free in
    both matrices, never out of the start itself.  A move costs the distance between
    the two cell centres (an elbow change, which keeps the cell, costs 0).  Every
    call of :meth:`neighbours` counts as one *expansion* of its state: the check
    counts them.

    Examples
    --------
    >>> p = example_astar_problem()
    >>> p.start, p.goal, p.free.shape, p.is_goal((0, 7, 1, 2))
    ((0, 0, 0, 1), (0, 7, 1), (2, 6, 8, 2), True)
    >>> sorted(p.neighbours((0, 0, 0, 1)))
    [(0, 0, 1, 1), (0, 1, 0, 1), (0, 1, 1, 1), (1, 0, 0, 1), (1, 0, 1, 1), (1, 1, 0, 1), (1, 1, 1, 1)]
    """

    def __init__(self, free, cross, start, goal, relation: float, dz: float):
        free = np.array(free, dtype=bool)
        if free.ndim != 4 or free.shape[0] != 2:
            raise _checks.InputError(f"free must be a boolean array of shape (2, F, C, H), got shape {free.shape}")
        shape = free.shape[1:]
        cross = np.array(cross, dtype=bool)
        if cross.shape != shape:
            raise _checks.InputError(f"cross must be a boolean array of shape {shape}, got shape {cross.shape}")
        self.start = _as_state(start, shape)
        goal = _checks.cell(goal, "goal")
        if not inside(goal, shape):
            raise _checks.InputError(f"goal {goal} is outside the grid of shape {shape}")
        if not free[(self.start[3] - 1,) + self.start[:3]]:
            raise _checks.InputError(f"the start state {self.start} is not free")
        self.goal = tuple(int(v) for v in goal)
        self.relation = _checks.real(relation, "relation", positive=True, unit="metres")
        self.dz = _checks.real(dz, "dz", positive=True, unit="metres")
        free.setflags(write=False)
        cross.setflags(write=False)
        self.free, self.cross, self.shape = free, cross, shape
        self._free = free.tolist()                          # plain lists: the moves are looked up per state
        self._link = (cross & free[0] & free[1]).tolist()
        self._expanded: list = []

    def __repr__(self) -> str:
        return (f"AStarProblem(grid {self.shape}, start {self.start}, goal {self.goal}, relation {self.relation} m, "
                f"dz {self.dz} m)")

    def _moves(self, s) -> list[tuple[int, int, int, int]]:
        """The states one legal move away from state ``s`` (four ints, not counted)."""
        f, c, h, T = s
        F, C, H = self.shape
        fr = self._free[T - 1]
        out = [(a, b, e, T) for a, b, e in ((f + df, c + dc, h + dh) for df, dc, dh in _MOVES_26)
               if 0 <= a < F and 0 <= b < C and 0 <= e < H and fr[a][b][e]]
        if s != self.start and self._link[f][c][h]:
            out.append((f, c, h, 3 - T))
        return out

    def neighbours(self, state) -> list[tuple[int, int, int, int]]:
        """The states ``(f, c, h, T)`` one legal move away from ``state`` (one expansion of it)."""
        s = _as_state(state, self.shape)
        self._expanded.append(s)
        return self._moves(s)

    def is_goal(self, state) -> bool:
        """True for the goal cell in a matrix where it is free."""
        f, c, h, T = _as_state(state, self.shape)
        return (f, c, h) == self.goal and bool(self._free[T - 1][f][c][h])

    def cost(self, a, b) -> float:
        """The cost of a move: the distance (metres) between the centres of the cells of states ``a`` and ``b``."""
        return _centre_distance(a, b, self.relation, self.dz)


def _centre_distance(a, b, relation, dz) -> float:
    return math.sqrt(((a[0] - b[0]) * relation) ** 2 + ((a[1] - b[1]) * relation) ** 2 + ((a[2] - b[2]) * dz) ** 2)


def example_astar_problem() -> AStarProblem:
    """A small problem for exercise 07-5: a 6 x 8 x 2 dual grid, relation 2 cm, dz 2.1 cm.

    Matrix 1 has a wall across columns 4 with a gap in rows 4-5; matrix 2 is free;
    the band holds columns 2 and 6.  Start ``(0, 0, 0, 1)``, goal cell ``(0, 7, 1)``
    (free in both matrices): round the wall in matrix 1, or over to matrix 2 at
    column 2 and straight on.
    """
    free = np.ones((2, 6, 8, 2), dtype=bool)
    free[0, :4, 4, :] = False
    cross = np.zeros((6, 8, 2), dtype=bool)
    cross[:, [2, 6], :] = True
    return AStarProblem(free, cross, (0, 0, 0, 1), (0, 7, 1), 0.02, 0.021)


def astar_problem(robot, scene) -> AStarProblem:
    """The search of :func:`scara_lib.planners.plan_metric` (paper's rule, 26 neighbours) as a problem.

    The free states, band, start state and goal cell of
    :func:`scara_lib.planners.dual_grid.dual_grid`; the optimal cost of a path is
    ``plan_metric(robot, scene).cost``.  Keep the cells coarse (a pure-Python A*
    expands some 10⁴ to 10⁵ states a second).

    Raises
    ------
    ValueError
        As :func:`scara_lib.plan`; also for a grid whose moves can cross the θ1 seam
        (``plan_metric`` refuses those moves: :meth:`AStarProblem.neighbours` does not know them).

    Examples
    --------
    >>> import dataclasses
    >>> from scara_lib import load_robot, load_scene
    >>> p = astar_problem(load_robot("cobra600"), dataclasses.replace(load_scene("fig08_environment"), cell_size=0.08))
    >>> p.free.shape, p.start, p.goal
    ((2, 18, 18, 11), (12, 14, 5, 1), (5, 12, 3))
    """
    dg = dual_grid(robot, scene)
    if dg.edges is not None or diagonals_cross_seam(dg, moves_of(3)):
        raise _checks.InputError(f"the dual grid of scene {scene.name!r} at cell_size = {scene.cell_size} m has moves "
                                 "across the θ1 seam, which AStarProblem does not model: try another cell size")
    k, f, c, h = dg.start_state
    return AStarProblem(dg.free, dg.cross, (f, c, h, k + 1), tuple(int(v) for v in dg.workspace.goal_cell),
                        dg.grid.relation, dg.grid.dz)


def _library_search(p: AStarProblem, *, unit: bool = False):
    """``(cost, path of states (f, c, h, T), n_expanded without the goal)`` of the library's Dijkstra
    (:func:`scara_lib.search.heap_search`, plan_metric's search) on ``p``; cost NaN when unreachable."""
    moves = moves_of(3)
    goals = np.zeros(p.free.shape, dtype=bool)
    for k in (0, 1):
        goals[(k,) + p.goal] = p.free[(k,) + p.goal]
    f, c, h, T = p.start
    graph = StateGraph(free=p.free.copy(), moves=moves, start=(T - 1, f, c, h), goals=goals,
                       linked=np.ascontiguousarray(p.cross))
    fg = flat(graph)
    w = np.ones(len(moves)) if unit else np.sqrt(((moves * np.array([p.relation, p.relation, p.dz])) ** 2).sum(axis=1))
    r = heap_search(fg, costs=w)
    if r.goal_state is None:
        return math.nan, None, r.n_expanded
    path = [(int(s[1]), int(s[2]), int(s[3]), int(s[0]) + 1) for s in fg.unflat(path_of(r))]
    return float(r.cost), path, r.n_expanded - 1


def _costs_from_start(p: AStarProblem) -> dict:
    """The optimal cost g* of every state reachable from the start (a full Dijkstra, metres)."""
    g = {p.start: 0.0}
    heap = [(0.0, p.start)]
    done = set()
    while heap:
        d, s = heapq.heappop(heap)
        if s in done:
            continue
        done.add(s)
        for n in p._moves(s):
            nd = d + _centre_distance(s, n, p.relation, p.dz)
            if nd < g.get(n, math.inf):
                g[n] = nd
                heapq.heappush(heap, (nd, n))
    return g


class _AStarCase:
    """The reference answers of one A* case (computed once)."""

    def __init__(self, args):
        p = AStarProblem(*args)
        self.cost, self.path, self.n_dijkstra = _library_search(p)
        self.unit_cost = _library_search(p, unit=True)[0]
        g = _costs_from_start(p)
        self.g = g
        self.h = {s: _centre_distance(s, p.goal, p.relation, p.dz) for s in g}
        tol = 1e-9 * max(1.0, self.cost) if self.cost == self.cost else 0.0
        self.allowed = {s for s in g if not p.is_goal(s) and g[s] + self.h[s] <= self.cost + tol}
        self.tol = tol


def _astar_call(student, args):
    """The student's A* on a fresh problem: ``(answer, expanded states in order)``."""
    p = AStarProblem(*args)
    ans = student(p)
    if hasattr(ans, "__next__"):
        raise BadAnswer(f"your function returned a {type(ans).__name__} (an iterator); return the path itself: "
                        "a list of states (f, c, h, T), or None")
    return ans, tuple(s for s in p._expanded if not p.is_goal(s))


def _step_problem(p: AStarProblem, i: int, a, b) -> str | None:
    if b in p._moves(a):
        return None
    if a[:3] == b[:3] and a[3] != b[3]:
        why = ("out of the start itself" if a == p.start else
               "where the cell is not in the band or not free in both matrices")
        return f"step {i} from {fmt_cell(a)} to {fmt_cell(b)} is an elbow change {why}"
    if max(abs(x - y) for x, y in zip(a[:3], b[:3])) > 1 or a[3] != b[3]:
        return f"step {i} from {fmt_cell(a)} to {fmt_cell(b)} is not a move to one of the 26 neighbours in one matrix"
    if a[:3] == b[:3]:
        return f"step {i} stays at {fmt_cell(a)}"
    return f"step {i} from {fmt_cell(a)} to {fmt_cell(b)} enters a state that is not free"


def _astar_problem_text(p: AStarProblem, ref: _AStarCase, answer) -> str | None:
    ans, expanded = answer
    path = None if ans is None else as_cells(ans, 4)
    if path is not None and not path:
        path = None
    if path is not None:
        for s in path:
            if s[3] not in (1, 2) or not inside(s[:3], p.shape):
                return f"state {fmt_cell(s)} is not a state (f, c, h, T) of the grid {p.shape} with T = 1 or 2"
    reachable = ref.cost == ref.cost
    if not reachable and path is not None:
        return ("the goal cannot be reached here (no path leads to a free goal state): return None once the open "
                "list is empty")
    if reachable and path is None:
        text = f"you returned no path, but there is one of cost {ref.cost:.6f} m"
        if p.is_goal(p.start):
            text += (": the start state is a goal state here. Test for the goal as you pop a state (the start is "
                     "popped first), not as you push its neighbours")
        return text
    if path is not None:
        if path[0] != p.start:
            return f"the path starts at {fmt_cell(path[0])}, not at the start {fmt_cell(p.start)}"
        if not p.is_goal(path[-1]):
            return (f"the path ends at {fmt_cell(path[-1])}, not at a goal state (the goal cell {fmt_cell(p.goal)} "
                    "in a matrix where it is free)")
        for i in range(1, len(path)):
            bad = _step_problem(p, i, path[i - 1], path[i])
            if bad:
                return bad
    seen, twice = set(), None
    for s in expanded:
        if s in seen:
            twice = s
            break
        seen.add(s)
    if twice is not None:
        n = sum(1 for s in expanded if s == twice)
        return (f"state {fmt_cell(twice)} was expanded {n} times (problem.neighbours called on it {n} times): keep "
                "a closed list, and skip a popped state that is already in it (a state popped once has its "
                "shortest cost already)")
    if path is None:
        return None
    cost = sum(_centre_distance(a, b, p.relation, p.dz) for a, b in zip(path, path[1:]))
    if cost > ref.cost + ref.tol:
        moves = sum(1 for a, b in zip(path, path[1:]) if a[:3] != b[:3])
        text = f"your path costs {cost:.6f} m ({moves} moves), the shortest {ref.cost:.6f} m"
        if moves == round(ref.unit_cost):
            return (text + ": yours has the fewest moves but not the shortest length. Does every move cost the "
                    "distance between its cell centres (a diagonal in a layer √2·relation, a corner diagonal "
                    "sqrt(2·relation² + dz²))?")
        return (text + ". A* returns a shortest path when it tests for the goal as it pops a state (not as it "
                "pushes one), when every move costs the distance between its cell centres and when its heuristic "
                "never overestimates the cost still to go (the straight-line distance of exercise 1)")
    for s in expanded:
        if s not in ref.allowed:
            g, h = ref.g[s], ref.h[s]
            return (f"you expanded {len(expanded)} states; state {fmt_cell(s)} has g = {g:.6f} m and H = {h:.6f} m, "
                    f"g + H = {g + h:.6f} m > {ref.cost:.6f} m, the cost of the goal: A* pops states in order of "
                    f"g + H and stops at the goal, so it never expands that state (here at most {len(ref.allowed)} "
                    f"qualify; Dijkstra, in order of g alone, expands {ref.n_dijkstra}). Is the priority g + H, "
                    "with g the sum of the move costs (the distances between cell centres) and H the straight-line "
                    "distance to the goal cell of exercise 1 (not 0, not a smaller or a larger estimate)?")
    return None


def _astar_show(answer) -> str:
    ans, expanded = answer
    if ans is None:
        return f"None, after {len(expanded)} expansions"
    try:
        path = as_cells(ans, 4)
    except BadAnswer:
        return safe_repr(ans, 200)
    return f"{len(path)} states, {fmt_cells(path, 10)}; {len(expanded)} expansions"


def _astar_fixed():
    """The hand-made problems: (label, args) with args those of :class:`AStarProblem`."""
    out = []
    p = example_astar_problem()
    out.append(("the example problem (a wall in matrix 1, the band at columns 2 and 6)",
                (p.free, p.cross, p.start, p.goal, p.relation, p.dz)))
    free = np.ones((2, 3, 3, 1), dtype=bool)
    out.append(("the start cell is the goal cell", (free, np.zeros((3, 3, 1), bool), (1, 1, 0, 1), (1, 1, 0),
                                                   0.02, 0.02)))
    free = np.ones((2, 4, 6, 2), dtype=bool)
    free[:, :, 3, :] = False
    cross = np.zeros((4, 6, 2), dtype=bool)
    cross[:, 1, :] = True
    out.append(("the goal walled off in both matrices (no path)", (free, cross, (0, 0, 0, 1), (2, 5, 1), 0.02, 0.021)))
    free = np.ones((2, 5, 7, 2), dtype=bool)
    free[0, :, 6, :] = False
    free[1, 1:4, 2:5, :] = False
    cross = np.zeros((5, 7, 2), dtype=bool)
    cross[:, 1, :] = cross[4, 3, :] = True
    out.append(("the goal free in matrix 2 only (an elbow change is needed)",
                (free, cross, (2, 0, 0, 1), (2, 6, 1), 0.025, 0.02)))
    free = np.ones((2, 5, 5, 6), dtype=bool)
    free[1] = False
    free[0, 1:4, 1:4, :5] = False
    out.append(("flat layers: dz much smaller than relation (over the block)",
                (free, np.zeros((5, 5, 6), bool), (0, 0, 0, 1), (4, 4, 0), 0.03, 0.004)))
    free = np.ones((2, 7, 9, 1), dtype=bool)
    free[1] = False
    free[0, 2:6, 3, 0] = free[0, 1, 5:8, 0] = False
    out.append(("one matrix, one layer: walls and diagonals", (free, np.zeros((7, 9, 1), bool), (3, 0, 0, 1),
                                                                (0, 8, 0), 0.02, 0.02)))
    return out


#: (scene, cell size m): the searches of plan_metric on bundled scenes at coarse cells
_ASTAR_SCENES = (("fig08_environment", 0.05), ("fig14_path_a", 0.05), ("paper_fig08", 0.06),
                 ("fig08_environment", 0.08))


@functools.lru_cache(maxsize=None)
def _astar_cases():
    """``(label, args, reference)`` of every case of :func:`check_astar` (built once)."""
    import dataclasses
    out = list(_astar_fixed())
    for name, size in _ASTAR_SCENES:
        scene = dataclasses.replace(load_scene(name), cell_size=size)
        p = astar_problem(load_robot(scene.robot), scene)
        out.append((f"scene {name!r} at {100 * size:g} cm cells, grid {p.shape}",
                    (p.free, p.cross, p.start, p.goal, p.relation, p.dz)))
    rng = np.random.default_rng(705)
    k = 0
    while k < 6:
        F, C, H = int(rng.integers(4, 10)), int(rng.integers(4, 10)), int(rng.integers(1, 4))
        free = rng.random((2, F, C, H)) > rng.uniform(0.1, 0.35)
        cross = rng.random((F, C, H)) < rng.uniform(0.1, 0.4)
        T = int(rng.integers(1, 3))
        fs = np.argwhere(free[T - 1])
        if len(fs) < 2:
            continue
        s = tuple(int(v) for v in fs[rng.integers(len(fs))])
        g = tuple(int(v) for v in (rng.integers(F), rng.integers(C), rng.integers(H)))
        if max(abs(a - b) for a, b in zip(g, s)) < 3:
            continue                                  # a goal at least three moves away
        rel, dz = float(np.round(rng.uniform(0.02, 0.05), 3)), float(np.round(rng.uniform(0.01, 0.04), 3))
        k += 1
        out.append((f"random problem {k} (seed 705), grid {(F, C, H)}", (free, cross, s + (T,), g, rel, dz)))
    for a in out:
        a[1][0].setflags(write=False)
        a[1][1].setflags(write=False)
    return tuple((label, args, _AStarCase(args)) for label, args in out)


def check_astar(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 07-5: ``astar(problem)`` returns the path of states ``(f, c, h, T)``, or None.

    ``problem`` is an :class:`AStarProblem`: ``problem.start``, ``problem.goal``,
    ``problem.relation``, ``problem.dz``, ``problem.neighbours(state)`` (the legal
    moves: one call is one expansion), ``problem.is_goal(state)``.  The path must
    run from the start to a goal state by legal moves and cost (the sum of the
    distances between consecutive cell centres) what the library's Dijkstra finds
    (:func:`scara_lib.search.heap_search`, the search of
    :func:`~scara_lib.planners.plan_metric`), within 1e-9; None when no path exists.
    Expansions: no state twice (a closed list), and none with ``g* + H > C*``
    (``g*`` the state's optimal cost, ``H`` the straight-line distance to the goal
    cell, ``C*`` the goal's cost): A* with that consistent heuristic never needs
    them, Dijkstra expands them.  Cases: hand-made grids, the dual grids of
    four bundled scenes at coarse cells, seeded random grids.
    """
    cases = []
    for label, args, ref in _astar_cases():
        free, cross, start, goal, rel, dz = args

        def verify(answer, args=args, ref=ref):
            return _astar_problem_text(AStarProblem(*args), ref, answer)

        inputs = [("problem", f"AStarProblem: grid (F, C, H) = {free.shape[1:]}, "
                              f"{int(free[0].sum())} / {int(free[1].sum())} free states in matrix 1 / 2, "
                              f"{int(cross.sum())} band cells, relation {rel:g} m, dz {dz:g} m"),
                  ("start (f, c, h, T), goal (f, c, h)", f"{fmt_cell(start)}, {fmt_cell(goal)}")]
        if ref.path is None:
            expected = "None: no path reaches a free goal state"
        else:
            expected = (f"a path of cost {ref.cost:.6f} m (the shortest), e.g. {len(ref.path)} states "
                        f"{fmt_cells(ref.path, 8)}; no state expanded twice, none with g + H > {ref.cost:.6f} m "
                        f"({len(ref.allowed)} states qualify; Dijkstra expands {ref.n_dijkstra})")
        cases.append(Case(label, args, inputs, expected, verify, show=_astar_show))
    return run("check_astar", student_fn, cases, call=_astar_call, draw=draw)
