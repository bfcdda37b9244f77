"""Self-checks of notebook 06 (from the grid to the real arm).

:func:`check_sample_count` (exercise 06-1), :func:`check_replan_inflated` (06-2) and
:func:`check_capsule_box_clearance` (06-3): the two halves of
:func:`scara_lib.verify_motion` (how many samples a move needs, and the distance
each sample measures) and a re-plan of the paper's rule with fatter links.

Each compares the student's function with the library on fixed and seeded random
cases: :func:`scara_lib.collision.motion.samples_needed`,
:func:`scara_lib.collision.clearance.segment_box_distance` (and its signed
variant), and :func:`scara_lib.plan` of a robot whose moving links are inflated by
half a cell's space diagonal, checked on the real robot with ``verify_motion``.

The notebook's earlier exercises, :func:`check_inflated_radius`,
:func:`check_move_is_safe` and :func:`check_lost_goal_scene`, are kept at the end
of this module (``scara_lib.exercises`` exports them); the notebook no longer uses them.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from .. import _checks
from ..collision.clearance import MOVING_LINKS, moving_link_segments, segment_box_distance, \
    signed_segment_box_distance
from ..collision.motion import max_point_speed, samples_needed, verify_motion
from ..data import Scene, load_robot, load_scene
from ..grid import discretize
from ..kinematics import Scara
from ..planners import plan
from ..planners.dual_grid import PlanResult
from ._report import BadAnswer, Case, CheckReport, as_integer, as_real, block, report_not_set, run, safe_repr

__all__ = ["check_sample_count", "check_replan_inflated", "check_capsule_box_clearance",
           "sample_count_reference", "inflate_robot", "replan_inflated_reference", "capsule_box_clearance_reference",
           "check_inflated_radius", "check_move_is_safe", "check_lost_goal_scene", "inflated_radius_reference"]


def _deg(q) -> str:
    """``(θ1, θ2, d)`` in radians and metres as passed, and the angles in degrees."""
    return (f"({float(q[0]):.9g}, {float(q[1]):.9g}, {float(q[2]):.9g}) "
            f"(θ1 {math.degrees(q[0]):+.3f}°, θ2 {math.degrees(q[1]):+.3f}°, d {float(q[2]):.4f} m)")


# ------------------------------------------------------------------ 06-1: samples per move
def sample_count_reference(robot: Scara, q_a, q_b, tolerance: float) -> int:
    """Steps ``n`` that keep every link point within ``tolerance`` per step on the move ``q_a -> q_b``.

    ``n = max(1, ceil((|Δθ1|·R1 + |Δθ2|·R2 + |Δd|) / tolerance))``, ``R1``, ``R2`` of
    :func:`scara_lib.collision.motion.max_point_speed`: the library's
    :func:`~scara_lib.collision.motion.samples_needed` for one move (the move is
    then sampled at the ``n + 1`` configurations ``s = 0, 1/n, ..., 1``).

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> sample_count_reference(load_robot("cobra600"), (0.0, 0.0, 0.0), (0.01, 0.0, 0.0), 5e-4)  # 6.5 mm / 0.5 mm
    13
    """
    return int(samples_needed(robot, np.asarray(q_a, dtype=float), np.asarray(q_b, dtype=float), tolerance))


def _near_whole(robot: Scara, q_a, q_b, tolerance: float) -> bool:
    """True when the move is within 1e-6 of a whole number of tolerances (but not 0)."""
    R1, R2 = max_point_speed(robot)
    dq = np.abs(np.subtract(q_b, q_a, dtype=float))
    k = (dq[0] * R1 + dq[1] * R2 + dq[2]) / tolerance
    return k > 0 and abs(k - round(k)) < 1e-6


def _thick_quill_robot() -> Scara:
    """The Cobra 600 with a 70 mm quill (a gripper on it): the quill's surface, not link 2's,
    is then the point of the arm farthest from joint 1."""
    cobra = load_robot("cobra600")
    links = dict(cobra.links)
    links["link3"] = dataclasses.replace(links["link3"], radius=0.07)
    return dataclasses.replace(cobra, links=links, name="Cobra 600 with a 70 mm quill")


def _robot_text(robot: Scara) -> str:
    caps = ", ".join(f"{n} {1000 * robot.links[n].radius:g} mm" for n in MOVING_LINKS)
    return f"{robot.name} (a = {robot.a:g} m, c = {robot.c:g} m; radii {caps})"


def check_sample_count(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 06-1: ``sample_count(robot, q_a, q_b, tolerance)`` returns the number of steps ``n``.

    The steps ``verify_motion`` cuts the move ``q_a -> q_b`` into, so that no point
    of a moving link moves more than ``tolerance`` metres per step:
    ``n = max(1, ceil((|Δθ1|·R1 + |Δθ2|·R2 + |Δd|) / tolerance))``, with ``R1``
    (``R2``) the largest distance of a point of a moving link (capsule radius
    included) from the axis of joint 1 (joint 2), computed from the robot's link
    capsules.  Compared exactly with
    :func:`scara_lib.collision.motion.samples_needed`.  Cases: the Cobra 600, the
    paper's SCARA and a Cobra 600 whose quill is thicker than link 2 (its quill,
    not link 2, is then the farthest point from joint 1); moves of one joint, of
    all three, backwards, none, and smaller than the tolerance; seeded random moves.
    No case lies within 1e-6 of a whole number of tolerances, where rounding could
    decide the ceiling.
    """
    cobra, paper, thick = load_robot("cobra600"), load_robot("paper_scara"), _thick_quill_robot()
    r = math.radians
    fixed = [
        (cobra, (0.0, r(60), 0.05), (r(4), r(60), 0.05), 5e-4, "a turn of θ1 only"),
        (cobra, (r(30), r(60), 0.05), (r(27), r(60), 0.05), 5e-4, "θ1 turns back (a negative step)"),
        (cobra, (0.0, r(90), 0.1), (0.0, r(97), 0.1), 5e-4, "a turn of θ2 only"),
        (cobra, (0.0, r(90), 0.0213), (0.0, r(90), 0.1), 5e-4, "the quill alone moves down"),
        (cobra, (r(10), r(-40), 0.1), (r(13), r(-35), 0.12), 5e-4, "all three joints at once"),
        (cobra, (r(10), r(80), 0.02), (r(14), r(71), 0.0), 1e-3, "θ2 and d back while θ1 turns on"),
        (cobra, (r(10), r(80), 0.02), (r(10), r(80), 0.02), 5e-4, "no motion at all"),
        (cobra, (r(10), r(80), 0.02), (r(10.03), r(80), 0.02), 5e-4, "a move smaller than the tolerance"),
        (paper, (r(20), r(30), 0.1), (r(21.5), r(-30), 0.1), 5e-4, "the paper's SCARA: an elbow change"),
        (paper, (r(-50), r(100), 0.2), (r(-45), r(95), 0.15), 2e-3, "the paper's SCARA, a 2 mm tolerance"),
        (thick, (0.0, r(60), 0.05), (r(4), r(60), 0.05), 5e-4, "a thick quill: a turn of θ1 only"),
        (thick, (0.0, r(90), 0.1), (0.0, r(83), 0.1), 5e-4, "a thick quill: θ2 turns back"),
        (cobra, (r(45), r(45), 0.1), (r(46), r(44), 0.1), 1e-4, "a 0.1 mm tolerance"),
    ]
    rng = np.random.default_rng(611)
    robots = (cobra, paper, thick)
    while len(fixed) < 19:
        rb = robots[len(fixed) % 3]
        lo = np.array([rb.theta1_limits[0], rb.theta2_limits[0], rb.d_limits[0]])
        hi = np.array([rb.theta1_limits[1], rb.theta2_limits[1], rb.d_limits[1]])
        a = np.round(rng.uniform(lo, hi), 4)
        b = np.round(np.clip(a + rng.normal(0, [0.1, 0.15, 0.03]), lo, hi), 4)
        tol = float(rng.choice([2e-4, 5e-4, 1e-3]))
        if _near_whole(rb, a, b, tol):
            continue                    # rounding could decide the ceiling: not a fair case
        fixed.append((rb, tuple(float(v) for v in a), tuple(float(v) for v in b), tol,
                      f"random move {len(fixed) - 12} (seed 611)"))
    cases = []
    for rb, a, b, tol, label in fixed:
        exp = sample_count_reference(rb, a, b, tol)

        def verify(ans, exp=exp):
            n = as_integer(ans, kind="a whole number of steps (an int)")
            if n == exp:
                return None
            if n == exp + 1:
                return (f"{n}, expected {exp}: that counts the configurations sampled (n + 1, both ends included); "
                        "the answer is the number of steps n")
            if n < 1:
                return f"{n}, expected {exp}: a move is cut into at least one step, even one that does not move"
            return f"{n}, expected {exp}"

        cases.append(Case(label, (rb, a, b, tol),
                          [("robot", _robot_text(rb)), ("q_a", _deg(a)), ("q_b", _deg(b)),
                           ("tolerance", f"{tol:g} m ({1000 * tol:g} mm)")],
                          str(exp), verify, show=lambda a: f"{a!r}"))
    return run("check_sample_count", student_fn, cases, draw=draw)


# ------------------------------------------------------------------ 06-2: re-plan with fatter links
def inflate_robot(robot: Scara, delta: float) -> Scara:
    """``robot`` with the radius of every moving link (link1, link2, link3) larger by ``delta`` metres.

    The fixed base keeps its radius (it never moves).  The robot's name is kept.

    Examples
    --------
    >>> from scara_lib import load_robot
    >>> big = inflate_robot(load_robot("cobra600"), 0.01)
    >>> [round(big.links[n].radius, 3) for n in ("base", "link1", "link2", "link3")]
    [0.09, 0.07, 0.06, 0.025]
    """
    delta = _checks.real(delta, "delta", nonneg=True, unit="metres")
    links = {n: dataclasses.replace(c, radius=c.radius + delta) if n in MOVING_LINKS else c
             for n, c in robot.links.items()}
    return dataclasses.replace(robot, links=links)


def replan_inflated_reference(robot: Scara, scene: Scene):
    """``(inflated robot, plan result, clearance on the real robot)`` of exercise 06-2.

    The moving links inflated by half the space diagonal of a cell of the scene's
    grid, ``sqrt(2 cell_size² + dz²) / 2``; the paper's rule planned with that robot
    (``allow_robot_mismatch=True``: the scene names the real one); the executed motion
    of its path checked on the real robot, ``verify_motion(robot, scene, joints).clearance``.
    """
    dz = discretize(robot, scene).grid.dz
    big = inflate_robot(robot, 0.5 * math.sqrt(2 * scene.cell_size ** 2 + dz ** 2))
    res = plan(big, scene, allow_robot_mismatch=True)
    cl = verify_motion(robot, scene, res.joints).clearance if res.reached else math.nan
    return big, res, cl


#: (scene, cell size, label): every one reached by the inflated robot, with a path clear on the real robot
_REPLAN_CASES = (
    ("cobra600_elbow_ring", 0.02, "the elbow ring at 2 cm (the paper's path dips into the post)"),
    ("cobra600_elbow_ring", 0.0175, "the elbow ring at 1.75 cm"),
    ("fig08_environment", 0.03, "fig08 at 3 cm"),
    ("fig08_environment", 0.0325, "fig08 at 3.25 cm (the paper's path keeps little room)"),
    ("fig08_environment", 0.04, "fig08 at 4 cm (layers taller than the cells are wide)"),
    ("paper_fig08", 0.035, "the paper's SCARA, its Fig. 8 scene at 3.5 cm"),
    ("paper_fig08", 0.045, "the paper's SCARA, its Fig. 8 scene at 4.5 cm"),
)


@functools.lru_cache(maxsize=None)
def _replan_case(name: str, cell_size: float):
    scene = dataclasses.replace(load_scene(name), cell_size=cell_size)
    robot = load_robot(scene.robot)
    big, res, cl = replan_inflated_reference(robot, scene)
    paper = plan(robot, scene)
    return robot, scene, big, res, cl, paper


def _replan_problem(ans, robot, scene, big, res, cl) -> str | None:
    if not isinstance(ans, (tuple, list)) or len(ans) != 3:
        raise BadAnswer("return three things: (the inflated robot, the plan result, the clearance on the real robot)")
    mine, got, c = ans
    if not isinstance(mine, Scara):
        raise BadAnswer(f"the first thing returned should be a Scara (the inflated robot), got a {type(mine).__name__}")
    for k in ("a", "b", "c", "e", "theta1_limits", "theta2_limits", "d_limits"):
        if getattr(mine, k) != getattr(robot, k):
            return f"your robot's {k} is {getattr(mine, k)!r}, the real robot's {getattr(robot, k)!r}: change only the radii"
    if set(mine.links) != set(robot.links):
        return f"your robot's links are {sorted(mine.links)}, the real robot's {sorted(robot.links)}"
    if mine.links["base"] != robot.links["base"]:
        return "your robot's base is not the real one: the base never moves, keep it as it is"
    for n in MOVING_LINKS:
        m, want = mine.links[n], big.links[n]
        if (m.p0, m.p1, m.frame) != (want.p0, want.p1, want.frame):
            return f"your {n} has another axis or frame than the real one: change only its radius"
        if abs(m.radius - want.radius) > 1e-9:
            r0 = robot.links[n].radius
            return (f"your {n} has a radius of {1000 * m.radius:.3f} mm, expected {1000 * want.radius:.3f} mm (its "
                    f"{1000 * r0:g} mm + half the space diagonal of a cell, {1000 * (want.radius - r0):.3f} mm)")
    if not isinstance(got, PlanResult):
        raise BadAnswer(f"the second thing returned should be the PlanResult of plan(...), got a {type(got).__name__}")
    if got.safe:
        return "this is a safe-mode plan: re-plan with the paper's rule (safe=False), only with the inflated robot"
    if not got.reached:
        return f"your plan does not reach the goal ({got.reason}), the inflated robot's plan does"
    q, want_q = np.asarray(got.joints, dtype=float), np.asarray(res.joints, dtype=float)
    if q.shape != want_q.shape or not np.allclose(q, want_q, rtol=0, atol=1e-9):
        return (f"your path ({len(q)} waypoints) is not the plan of the paper's rule with the inflated robot "
                f"({len(want_q)} waypoints)")
    v = as_real(c, "metres", what="the clearance (the third thing returned)")
    if abs(v - cl) <= 2.5e-4:
        return None
    if abs(v - got.clearance) <= 2.5e-4:
        return (f"{1000 * v:+.3f} mm is the clearance of the inflated robot (result.clearance): check the path on the "
                f"real robot, expected {1000 * cl:+.3f} mm")
    return f"clearance {1000 * v:+.3f} mm, expected {1000 * cl:+.3f} mm (verify_motion of the real robot along the path)"


def check_replan_inflated(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 06-2: ``replan_inflated(robot, scene)`` returns ``(inflated_robot, result, clearance)``.

    ``inflated_robot``: ``robot`` with the radius of each moving link (link1, link2,
    link3) larger by half the space diagonal of a cell, ``sqrt(2 cell_size² + dz²) / 2``
    (``dz`` the layer height of the scene's grid); everything else, the base too,
    unchanged (radii compared within 1e-9 m).  ``result``: the paper's rule planned
    with it, ``plan(inflated_robot, scene, allow_robot_mismatch=True)`` (its waypoints
    compared within 1e-9).  ``clearance``: the certified clearance of that path's
    executed motion on the **real** robot, ``verify_motion(robot, scene,
    result.joints).clearance`` (within 0.25 mm, half the default sampling tolerance).
    Cases: :data:`_REPLAN_CASES`, bundled scenes at cell sizes where the inflated
    robot reaches the goal; on every one its path keeps the real robot clear.
    """
    cases = []
    for name, cs, label in _REPLAN_CASES:
        robot, scene, big, res, cl, paper = _replan_case(name, cs)
        grid = res.grid
        verify = functools.partial(_replan_problem, robot=robot, scene=scene, big=big, res=res, cl=cl)
        state = (f"clearance {1000 * paper.clearance:+.2f} mm on the real robot" if paper.reached
                 else "goal not reached")
        cases.append(Case(label, (robot, scene),
                          [("scene", f"load_scene({name!r}) at cell_size = {cs:g} m (dz = {1000 * grid.dz:.3f} mm)"),
                           ("robot", _robot_text(robot)),
                           ("the paper's rule, real robot", f"{len(paper.joints)} waypoints, {state}")],
                          (f"link radii {', '.join(f'{1000 * big.links[n].radius:.3f}' for n in MOVING_LINKS)} mm; "
                           f"a path of {len(res.joints)} waypoints; clearance {1000 * cl:+.3f} mm on the real robot"),
                          verify, show=_show_replan))
    return run("check_replan_inflated", student_fn, cases, draw=draw)


def _show_replan(ans) -> str:
    if isinstance(ans, (tuple, list)) and len(ans) == 3:
        mine, got, c = ans
        parts = []
        if isinstance(mine, Scara) and all(n in mine.links for n in MOVING_LINKS):
            parts.append(f"link radii {', '.join(f'{1000 * mine.links[n].radius:.3f}' for n in MOVING_LINKS)} mm")
        else:
            parts.append(f"a {type(mine).__name__}")
        if isinstance(got, PlanResult):
            parts.append(f"a path of {len(got.joints)} waypoints" if got.reached else "a plan that did not reach the goal")
        else:
            parts.append(f"a {type(got).__name__}")
        try:
            parts.append(f"clearance {1000 * float(c):+.3f} mm")
        except (TypeError, ValueError):
            parts.append(f"clearance {c!r}")
        return "; ".join(parts)
    if isinstance(ans, (tuple, list)):
        return f"a {type(ans).__name__} of {len(ans)}: " + ", ".join(f"a {type(v).__name__}" for v in ans[:5])
    return safe_repr(ans, 200)


# ------------------------------------------------------------------ 06-3: capsule-box clearance
def capsule_box_clearance_reference(p0, p1, radius: float, lo, hi) -> float:
    """The distance between the axis segment ``p0``-``p1`` and the box ``[lo, hi]``, minus ``radius``.

    ``> 0``: apart by that much; ``0``: touching; ``< 0``: the capsule and the box
    overlap (``-radius`` where the axis itself meets the box).

    Examples
    --------
    >>> round(capsule_box_clearance_reference((2, -1, 0.5), (2, 3, 0.5), 0.25, (0, 0, 0), (1, 1, 1)), 6)
    0.75
    """
    return float(segment_box_distance(p0, p1, lo, hi)) - float(radius)


def _box_text(lo, hi) -> str:
    return f"lo = {_pt(lo)}, hi = {_pt(hi)}"


def _pt(p) -> str:
    return "(" + ", ".join(f"{float(v):.9g}" for v in p) + ")"


def _grazing_segment():
    """A segment that passes 0.02 mm from the post's edge x = 0.5, y = 0.1 at t = 0.4503711:
    sampling it at a thousand points, even ten thousand, misses the closest point."""
    u = np.array([0.8, -0.3, 0.0])
    w = np.array([0.3, 0.8, 0.0]) / math.hypot(0.3, 0.8)     # normal to u, away from the box
    p0 = np.array([0.5, 0.1, 0.3]) + 2e-5 * w - 0.4503711 * u
    return tuple(p0.tolist()), tuple((p0 + u).tolist())


@functools.lru_cache(maxsize=None)
def _capsule_cases() -> tuple:
    """``(p0, p1, radius, (lo, hi), label)`` of every case of :func:`check_capsule_box_clearance`."""
    post = ((0.4, -0.1, 0.0), (0.5, 0.1, 0.6))         # a post 10 x 20 cm, 60 cm high
    fixed = [
        ((0.3, 0.0, 0.3), (0.6, 0.0, 0.3), 0.05, post, "the axis crosses the box (both ends outside it)"),
        ((0.55, -0.3, 0.3), (0.55, 0.3, 0.3), 0.02, post, "parallel to a face, beside it"),
        ((0.55, 0.0, 0.3), (0.8, 0.2, 0.3), 0.02, post, "an end point is the closest point"),
        ((0.6, 0.05, 0.2), (0.45, 0.25, 0.2), 0.03, post, "the closest point is inside the segment, at a vertical edge"),
        ((0.6, -0.05, 0.62), (0.3, 0.25, 0.9), 0.01, post, "skew to the top edge (edge against edge)"),
        ((0.45, 0.3, 0.7), (0.45, 0.3, 0.5), 0.2, post, "touching: the distance equals the radius"),
        ((0.55, -0.05, 0.3), (0.55, 0.05, 0.3), 0.08, post, "the capsule overlaps the box, its axis outside"),
        ((0.5, -0.05, 0.1), (0.5, 0.05, 0.5), 0.02, post, "the axis lies on a face"),
        ((0.45, 0.0, 0.3), (0.8, 0.4, 0.3), 0.05, post, "the axis starts inside the box"),
        ((0.7, 0.3, 0.8), (0.7, 0.3, 0.8), 0.015, post, "a segment of length zero (a ball)"),
        ((0.2, 0.0, 0.65), (0.7, 0.0, 0.65), 0.05, post, "above the box, parallel to its top"),
        (*_grazing_segment(), 0.0, post, "grazing a vertical edge 0.02 mm away (radius 0)"),
    ]
    # a link of the robot: link 2 of the Cobra 600 at the deepest sample of the elbow ring's paper path
    ring = load_scene("cobra600_elbow_ring")
    cobra = load_robot(ring.robot)
    w = plan(cobra, ring).motion.worst
    segs = moving_link_segments(cobra, *w.configuration)
    a, b, r = segs[w.link]
    box = ring.obstacles[w.obstacle_index]
    fixed.append((tuple(a.tolist()), tuple(b.tolist()), r, (box.lo, box.hi),
                  f"the Cobra 600's {w.link} at the worst sample of the elbow ring's paper path"))
    rng = np.random.default_rng(613)
    while len(fixed) < 21:
        lo = np.round(rng.uniform(-0.5, 0.3, 3), 3)
        hi = np.round(lo + rng.uniform(0.02, 0.4, 3), 3)
        p0 = np.round(rng.uniform(-0.6, 0.8, 3), 3)
        p1 = np.round(p0 + rng.normal(0, 0.4, 3), 3)
        r = float(np.round(rng.uniform(0.01, 0.1), 3))
        fixed.append((tuple(p0.tolist()), tuple(p1.tolist()), r, (tuple(lo.tolist()), tuple(hi.tolist())),
                      f"random {len(fixed) - 12} (seed 613)"))
    return tuple(fixed)


def check_capsule_box_clearance(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 06-3: ``capsule_box_clearance(p0, p1, radius, lo, hi)`` in metres.

    The distance between the capsule's axis, the segment ``p0``-``p1``, and the
    axis-aligned box ``[lo, hi]``, minus ``radius`` (:func:`capsule_box_clearance_reference`):
    positive apart, 0 touching, negative when they overlap.  Compared within a
    micrometre (1e-6 m).  Where the axis meets the box, the distance is 0 and the
    answer ``-radius``; the library's signed clearance goes deeper there (minus the
    depth of the axis's deepest point in the box as well), and any value from that
    one up to ``-radius`` is accepted.  Cases: a post and segments crossing it,
    beside a face, closest at an end, at an edge, skew to an edge, touching,
    overlapping, lying on a face, starting inside, of length zero, grazing an edge;
    a link of the Cobra 600 and its box; seeded random segments and boxes.
    """
    cases = []
    for p0, p1, r, (lo, hi), label in _capsule_cases():
        d = float(segment_box_distance(p0, p1, lo, hi))
        exp = d - r
        deepest = float(signed_segment_box_distance(p0, p1, lo, hi)) - r

        def verify(ans, exp=exp, deepest=deepest, r=r, meets=d == 0):
            v = as_real(ans, "metres")
            if abs(v - exp) <= 1e-6 or meets and deepest - 1e-6 <= v <= exp + 1e-6:
                return None
            if exp < 0 and abs(v) <= 1e-6:
                return (f"{v:.7f} m, expected {exp:.7f} m: the capsule overlaps the box, so its clearance is negative "
                        "(the axis's distance minus the radius)")
            if r > 0 and abs(v - (exp + r)) <= 1e-6:
                return f"{v:.7f} m, expected {exp:.7f} m: that is the axis's distance; subtract the radius"
            return f"{v:.7f} m, expected {exp:.7f} m"

        shown = f"{exp:.7f} m" if d > 0 else f"{exp:.7f} m (the axis meets the box: {deepest:.7f} m to {exp:.7f} m accepted)"
        cases.append(Case(label, (p0, p1, r, lo, hi),
                          [("segment", f"p0 = {_pt(p0)}, p1 = {_pt(p1)}, radius = {r:.9g} m"),
                           ("box", _box_text(lo, hi))],
                          shown, verify, show=lambda a: f"{a!r}"))
    return run("check_capsule_box_clearance", student_fn, cases, draw=draw)


# ------------------------------------------------------------------ the notebook's earlier exercises
def inflated_radius_reference(radius: float, cell_size: float, dz: float) -> float:
    """``radius`` + half the space diagonal of a cell ``cell_size`` x ``cell_size`` x ``dz``."""
    return radius + 0.5 * math.sqrt(2 * cell_size ** 2 + dz ** 2)


def check_inflated_radius(student_fn, *, draw: bool = True) -> CheckReport:
    """Formerly exercise 06-1: ``inflated_radius(radius, cell_size, dz)`` in metres.

    The radius a link must be given so that a test of the cell *centres* finds
    every cell its real capsule overlaps (the cells of the paper's rule): the
    radius plus half the cell's space diagonal ``sqrt(2 cell_size² + dz²) / 2``.
    Compared within 1e-9 m.
    """
    fixed = [(0.04, 0.02, 0.02, "paper SCARA link 2, 2 cm cubes"), (0.05, 0.02, 0.021, "Cobra 600, dz = 21 mm"),
             (0.0, 0.02, 0.02, "a zero radius"), (0.015, 0.01, 0.01, "the quill, 1 cm cubes"),
             (0.04, 0.03, 0.0, "flat cells (dz = 0)")]
    rng = np.random.default_rng(601)
    for k in range(8):
        fixed.append((float(np.round(rng.uniform(0.0, 0.08), 4)), float(np.round(rng.uniform(0.005, 0.05), 4)),
                      float(np.round(rng.uniform(0.005, 0.05), 4)), f"random {k + 1} (seed 601)"))
    cases = []
    for r, s, dz, label in fixed:
        exp = inflated_radius_reference(r, s, dz)

        def verify(ans, exp=exp):
            v = as_real(ans, "metres")
            return None if abs(v - exp) <= 1e-9 else f"{v:.6f} m, expected {exp:.6f} m"

        cases.append(Case(label, (r, s, dz), [("input", f"radius = {r:.4f} m, cell_size = {s:.4f} m, dz = {dz:.4f} m")],
                          f"{exp:.6f} m", verify, show=lambda a: f"{a!r}"))
    return run("check_inflated_radius", student_fn, cases, draw=draw)


def _moves(robot, scene, seed: int, n: int, margin: float):
    """Fixed moves of the scene's path and seeded random moves, none within 1 mm of ``margin``."""
    res = plan(robot, scene)
    q = np.asarray(res.joints)
    out = []
    k = int(np.flatnonzero(np.diff(res.elbows) != 0)[0]) if res.switches else 0
    w = res.motion.worst.segment
    # a move that keeps some room but less than the margin: the answer that forgets the margin fails it
    m = int(np.argmin(np.abs(res.motion.segment_clearance - margin / 2)))
    for i, label in ((0, "the first move of the path"), (k, "the elbow change of the path"),
                     (w, "the paper path's worst move"), (w - 3, "a move before the worst one"),
                     (m, "a move with less room than the margin")):
        out.append((label, q[i], q[i + 1]))
    out.append(("the whole way from the start to the goal in one move", q[0], q[-1]))
    out.append(("a long sweep of θ1 with both ends clear", np.array([2.604, -0.232, 0.227]),
                np.array([-0.015, 0.17, 0.227])))
    rng = np.random.default_rng(seed)
    lo = np.array([robot.theta1_limits[0], robot.theta2_limits[0], robot.d_limits[0]])
    hi = np.array([robot.theta1_limits[1], robot.theta2_limits[1], robot.d_limits[1]])
    while len(out) < n:
        a = rng.uniform(lo, hi)
        b = np.clip(a + rng.normal(0, [0.3, 0.4, 0.05]), lo, hi)
        out.append((f"random move {len(out) - 6} (seed {seed})", a, b))
    cases = []
    for label, a, b in out:
        cl = verify_motion(robot, scene.obstacles, [a, b]).clearance
        if abs(cl - margin) >= 1e-3:
            cases.append((label, a, b, cl))
    return cases


def check_move_is_safe(student_fn, *, margin: float = 0.005, draw: bool = True) -> CheckReport:
    """Formerly exercise 06-2: ``move_is_safe(robot, scene, q_a, q_b, margin)`` returns True or False.

    True when the executed motion from ``q_a`` to ``q_b`` (linear in joint
    space) keeps a clearance of at least ``margin`` metres from every box:
    compared with ``verify_motion(robot, scene, [q_a, q_b]).clearance >= margin``
    on moves of the Fig. 15 scene and seeded random moves, none of them within
    1 mm of the margin (so that any sampling finer than 1 mm decides them right).
    ``margin`` must be a finite number of metres, not negative.
    """
    margin = _checks.real(margin, "margin", nonneg=True, unit="metres")
    scene = load_scene("fig15_elbow_change")
    robot = load_robot(scene.robot)
    cases = []
    for label, a, b, cl in _moves(robot, scene, 602, 17, margin):
        exp = bool(cl >= margin)

        def verify(ans, exp=exp):
            if not isinstance(ans, (bool, np.bool_)):
                raise BadAnswer(f"the answer should be True or False, got {ans!r}")
            return None if bool(ans) == exp else f"{bool(ans)}, expected {exp}"

        deg = lambda q: f"(θ1 {math.degrees(q[0]):+.2f}°, θ2 {math.degrees(q[1]):+.2f}°, d {q[2]:.4f} m)"
        cases.append(Case(label, (robot, scene, tuple(float(v) for v in a), tuple(float(v) for v in b), margin),
                          [("q_a", deg(a)), ("q_b", deg(b)), ("margin", f"{1000 * margin:.1f} mm"),
                           ("clearance of the move", f"{1000 * cl:+.1f} mm")],
                          str(exp), verify))
    return run("check_move_is_safe", student_fn, cases, draw=draw)


def check_lost_goal_scene(scene, *, draw: bool = True) -> CheckReport:
    """Formerly exercise 06-3: a Scene whose goal the paper's cell rule loses although the real arm reaches it.

    Planned twice with the scene's robot and cell size: :func:`scara_lib.plan` (the
    paper's rule) must not reach the goal, ``plan(..., safe=True)`` (the real geometry,
    margin 0) must.  The Fig. 15 scene (its boxes, at any cell size) is the notebook's
    own example and does not count.
    """
    name = "check_lost_goal_scene"
    _checks.flag(draw, "draw")
    if scene is None:
        return report_not_set(name, "scene", "Set scene = a Scene (e.g. dataclasses.replace(load_scene(...), ...)) "
                                             "between the markers, run that cell, then run the check again.")
    problem = None
    if not isinstance(scene, Scene):
        problem = f"scene should be a scara_lib Scene, got {type(scene).__name__}"
    elif tuple(scene.obstacles) == tuple(load_scene("fig15_elbow_change").obstacles):
        problem = "this is the Fig. 15 scene, the notebook's own example: build another one"
    else:
        try:
            robot = load_robot(scene.robot)
            paper = plan(robot, scene)
            safe = plan(robot, scene, safe=True)
        except (ValueError, FileNotFoundError) as exc:
            problem = f"the planner refused this scene: {exc}"
        else:
            if paper.reached:
                problem = (f"the paper's rule reaches this goal ({paper.summary()}): move a box closer to the goal "
                           "or to a narrow passage, so that the cells it overlaps catch a link")
            elif not safe.reached:
                problem = (f"the real arm cannot reach it either (safe mode: {safe.reason}): the goal must be "
                           "reachable on the real geometry")
            else:
                text = (f"{name}: the case passed. Well done!\n"
                        f"  {scene.name!r} at {scene.cell_size:.3f} m cells: the paper's rule: {paper.reason}; "
                        f"safe mode: {safe.summary()}")
                print(text)
                return CheckReport(name, 1, 1, None, "passed", text)
    lines = [f"{name}: 0 of 1 cases passed.", "First failing case: case 1 of 1, your scene",
             block("expected", "a goal the paper's rule does not reach and safe mode (the real geometry) does"),
             block("problem", problem)]
    text = "\n".join(lines)
    print(text)
    return CheckReport(name, 0, 1, "\n".join(lines[1:]), "failed", text)
