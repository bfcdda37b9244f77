"""plan(..., safe=True): oracles (the literal reference), an independent dense sampler, errors."""
import dataclasses
import functools
import math
from pathlib import Path

import numpy as np
import pytest

from scara_lib import load_robot, load_scene, plan
from scara_lib.collision import column_ik, configuration_clearance
from scara_lib.collision.swept import safe_masks
from scara_lib.grid import discretize
from scara_lib.kinematics import IKReason
from scara_lib.planner import MOVES, crossover_mask
from scara_lib.reference_planner import DIRECTIONS
from scara_lib.reference_safe import compare_safe_masks, literal_safe_masks, literal_safe_plan

from test_planner import random_scene

SCENES = sorted(p.stem for p in (Path(__file__).resolve().parents[1] / "data" / "scenes").glob("*.json"))
TOL = 5e-4


def test_reference_orders_the_moves_like_the_planner():
    np.testing.assert_array_equal(np.array(DIRECTIONS), MOVES)


# ---------------------------------------------------------------- fast masks vs the literal reference
# (robot, seed, cell, band, margin): small grids; the wide 35° bands make swings occur
SMALL = [("cobra600", 11, 0.13, 10.0, 0.0), ("cobra600", 40, 0.12, 35.0, 0.0), ("cobra600", 13, 0.13, 35.0, 0.01),
         ("paper_scara", 21, 0.13, 10.0, 0.0), ("paper_scara", 49, 0.12, 35.0, 0.005),
         ("paper_scara", 32, 0.12, 35.0, 0.0)]


@functools.lru_cache(maxsize=None)
def _case(robot_name, seed, cell, band, margin):
    """The scene, the literal reference (masks and BFS) and the fast masks and plan."""
    robot, scene = random_scene(robot_name, seed, cell)
    lit_masks = literal_safe_masks(robot, scene, margin=margin, tolerance=TOL, crossover_deg=band)
    lit = literal_safe_plan(robot, scene, margin=margin, tolerance=TOL, crossover_deg=band, masks=lit_masks)
    grid = discretize(robot, scene).grid
    ik = column_ik(robot, grid)
    both = (ik.reason == IKReason.OK).all(axis=0)
    band_mask = crossover_mask(np.where(np.isnan(ik.theta2[0]), 0.0, ik.theta2[0]), band) & both
    fast = safe_masks(robot, grid, scene.obstacles, ik, band_mask, margin=margin, tolerance=TOL)
    res = plan(robot, scene, safe=True, margin=margin, tolerance=TOL, crossover_deg=band)
    return robot, scene, lit, fast, res


@pytest.mark.parametrize("case", SMALL, ids=lambda c: f"{c[0]}-{c[1]}-{c[2]}-{c[3]:g}deg-m{c[4]:g}")
def test_fast_masks_never_over_claim(case):
    robot, scene, lit, fast, res = _case(*case)
    cmp = compare_safe_masks(fast.free, fast.edges, fast.swing, lit["masks"])
    assert cmp["free_diff"] == 0, cmp
    assert cmp["edges_over_claim"] == 0 and cmp["swing_over_claim"] == 0, cmp
    # plan() uses the same masks: its free cells and swing cells are the fast ones
    np.testing.assert_array_equal(res.free, fast.free)
    np.testing.assert_array_equal(res.cross, fast.swing)


@pytest.mark.parametrize("case", SMALL, ids=lambda c: f"{c[0]}-{c[1]}-{c[2]}-{c[3]:g}deg-m{c[4]:g}")
def test_fast_masks_complete_up_to_the_tolerance(case):
    robot, scene, lit, fast, res = _case(*case)
    cmp = compare_safe_masks(fast.free, fast.edges, fast.swing, lit["masks"])
    assert cmp["edges_missed"] == 0 and cmp["swing_missed"] == 0, cmp
    assert cmp["edges_between"] + cmp["swing_between"] <= 0.01 * (cmp["edges_literal"] + 1), cmp


def test_the_small_cases_meet_swings():
    """The comparison must see elbow changes, or it proves little about them."""
    swings = [int(_case(*c)[2]["masks"]["swing"].sum()) for c in SMALL if c[3] > 10]
    assert sum(s > 0 for s in swings) >= 2, swings


def _near_margin(lit, margin):
    m = lit["masks"]
    cl = np.concatenate([m["edge_clearance"].ravel(), m["swing_clearance"].ravel(), lit["start_edge_clearance"]])
    return int(np.count_nonzero((cl >= margin - TOL) & (cl < margin + TOL)))


@pytest.mark.parametrize("case", SMALL, ids=lambda c: f"{c[0]}-{c[1]}-{c[2]}-{c[3]:g}deg-m{c[4]:g}")
def test_safe_plan_equals_the_literal_bfs(case):
    robot, scene, lit, fast, res = _case(*case)
    margin = case[4]
    if _near_margin(lit, margin) == 0:
        assert res.reached == lit["reached"]
        assert res.iterations == lit["iterations"]
    else:
        # moves within the tolerance of the margin may go either way: the fast
        # planner lies between the BFS that refuses all of them and the one that allows them
        m = lit["masks"]
        bounds = []
        for shift in (-TOL, TOL):
            with np.errstate(invalid="ignore"):
                mm = dict(m, edges=m["edge_clearance"] >= margin + shift, swing=m["swing_clearance"] >= margin + shift)
            bounds.append(literal_safe_plan(robot, scene, margin=margin + shift, tolerance=TOL, masks=mm))
        loose, strict = bounds
        if strict["reached"]:
            assert res.reached and loose["iterations"] <= res.iterations <= strict["iterations"]
        if not loose["reached"]:
            assert not res.reached
    if res.reached:
        assert res.clearance >= margin


# ---------------------------------------------------------------- an independent dense sampler
#: largest point displacement between two samples of the dense check (0.1 mm)
DENSE_STEP = 1e-4


def dense_min_clearance(robot, scene, joints):
    """Exact clearance at samples of every segment at most 0.1 mm of point displacement apart.

    The displacement bound is this test's own: |Δθ1|·(a + c + 0.1) + |Δθ2|·(c + 0.1) + |Δd|
    (0.1 m covers the links' radii and the quill's offset; the bound only sets the
    resolution).  The samples are configurations of the motion, so their minimum
    is an upper estimate of the true minimum."""
    q = np.asarray(joints, float)
    if len(q) == 1:
        return float(configuration_clearance(robot, scene.obstacles, *q.T).clearance.min())
    dq = np.abs(np.diff(q, axis=0))
    move = dq[:, 0] * (robot.a + robot.c + 0.1) + dq[:, 1] * (robot.c + 0.1) + dq[:, 2]
    n = np.maximum(np.ceil(move / DENSE_STEP), 1).astype(int)
    seg = np.repeat(np.arange(len(n)), n + 1)
    s = np.concatenate([np.arange(k + 1) / k for k in n])
    cfg = q[seg] + s[:, None] * (q[seg + 1] - q[seg])
    return float(configuration_clearance(robot, scene.obstacles, *cfg.T).clearance.min())


def _check_dense(robot, scene, res, margin):
    dense = dense_min_clearance(robot, scene, res.joints)
    # the masks certified the true minimum >= margin and the samples lie on the motion
    assert dense >= margin - 1e-9, (dense, margin)
    assert res.clearance <= dense + 1e-9, (res.clearance, dense)
    assert res.clearance >= margin


@pytest.mark.parametrize("name", SCENES)
@pytest.mark.parametrize("cell", [0.01, 0.015, 0.02, 0.03])
def test_bundled_safe_paths_keep_their_clearance(name, cell):
    scene = dataclasses.replace(load_scene(name), cell_size=cell)
    robot = load_robot(scene.robot)
    res = plan(robot, scene, safe=True)
    if res.reached:
        _check_dense(robot, scene, res, 0.0)
    else:
        assert res.reason and math.isnan(res.clearance)


RANDOM = ([("cobra600", 200 + s, 0.04 + 0.01 * (s % 2)) for s in range(4)]
          + [("paper_scara", 210 + s, 0.04 + 0.01 * (s % 2)) for s in range(4)])


@pytest.mark.parametrize("margin", [0.0, 0.005])
@pytest.mark.parametrize("robot_name, seed, cell", RANDOM)
def test_random_safe_paths_keep_the_margin(robot_name, seed, cell, margin):
    robot, scene = random_scene(robot_name, seed, cell)
    res = plan(robot, scene, safe=True, margin=margin, crossover_deg=20.0)
    if res.reached:
        _check_dense(robot, scene, res, margin)
        assert res.motion.clearance <= res.clearance
    else:
        assert res.reason


def test_random_safe_paths_reach_often():
    """The dense check above must meet real paths."""
    reached = 0
    for robot_name, seed, cell in RANDOM:
        robot, scene = random_scene(robot_name, seed, cell)
        reached += plan(robot, scene, safe=True, crossover_deg=20.0).reached
    assert reached >= 4


# ---------------------------------------------------------------- the known collisions of paper mode
KNOWN = [("fig15_elbow_change", "link2", "blue post"), ("cobra600_elbow_ring", "link2", "post"),
         ("fig14_path_b", "link3", "block E")]


@pytest.mark.parametrize("name, link, obstacle", KNOWN)
def test_paper_mode_collides_and_safe_mode_does_not(name, link, obstacle):
    scene = load_scene(name)
    robot = load_robot(scene.robot)
    paper = plan(robot, scene)
    assert paper.reached and paper.clearance < 0
    text = paper.summary()
    assert link in text and obstacle in text, text
    safe = plan(robot, scene, safe=True)
    assert safe.reached and safe.clearance >= 0
    assert "collides" not in safe.summary()
    _check_dense(robot, scene, safe, 0.0)


@pytest.mark.parametrize("name", ["fig15_elbow_change", "cobra600_elbow_ring"])
def test_safe_mode_changes_elbow(name):
    scene = dataclasses.replace(load_scene(name), cell_size=0.02)
    robot = load_robot(scene.robot)
    res = plan(robot, scene, safe=True)
    assert res.reached and res.switches >= 1
    T = res.cells[:, 3]
    i = int(np.flatnonzero(np.diff(T))[0])
    assert res.cross[tuple(res.cells[i, :3])]          # the swing cell is one the masks certified


# ---------------------------------------------------------------- unreachable margins, bad arguments
@pytest.mark.parametrize("name", ["fig08_environment", "fig14_path_b"])
def test_a_large_margin_is_a_reason_not_an_error(name):
    scene = load_scene(name)
    res = plan(load_robot(scene.robot), scene, safe=True, margin=0.2)
    assert not res.reached and res.iterations is None and math.isnan(res.clearance)
    assert "margin" in res.reason or "safe mode" in res.reason, res.reason
    assert "200.0 mm" in res.reason
    assert "200.0 mm" in res.summary()


@pytest.mark.parametrize("kwargs, name", [(dict(safe="yes"), "safe"), (dict(safe=1), "safe"),
                                          (dict(safe=True, margin=-1), "margin"),
                                          (dict(safe=True, margin=float("nan")), "margin"),
                                          (dict(safe=True, margin=float("inf")), "margin"),
                                          (dict(safe=True, margin="1"), "margin"),
                                          (dict(safe=True, tolerance=0), "tolerance"),
                                          (dict(safe=True, tolerance=-1e-3), "tolerance"),
                                          (dict(safe=True, tolerance=float("nan")), "tolerance"),
                                          (dict(margin=0.01), "margin")])
def test_bad_arguments_raise(kwargs, name):
    scene = load_scene("fig08_environment")
    with pytest.raises(ValueError, match=name):
        plan(load_robot(scene.robot), scene, **kwargs)


def test_safe_results_are_read_only():
    scene = load_scene("fig08_environment")
    res = plan(load_robot(scene.robot), scene, safe=True)
    for arr in (res.joints, res.cells, res.points, res.free, res.cross, res.values):
        with pytest.raises(ValueError):
            arr.flat[0] = 1
    with pytest.raises(ValueError):
        res.joints[0, 0] = 1
    with pytest.raises(TypeError):
        res.timings["fill"] = 0.0
