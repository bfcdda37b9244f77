"""scara_lib.collision.swept and plan(..., safe=True): every state and move as verify_motion decides it.

The safe masks' semantics: a state is free iff ``verify_motion`` of its configuration
alone certifies ``margin`` (clearance >= margin + tolerance / 2); a face move or an
elbow change iff ``verify_motion`` of its joint-linear motion certifies ``margin``.
Checked here against verify_motion itself, move by move, on small grids (cells of
0.12-0.13 m), and against the literal safe planner (one verify_motion per move, a
plain BFS).  Then the paths: a safe path's own verify_motion keeps the margin, and
an independent dense sampling of its motion never comes below it.
"""
import functools
import math

import numpy as np
import pytest

from helpers import dense_min_clearance, random_scene, replace_cell

from scara_lib import load_robot, load_scene, plan, verify_motion
from scara_lib.collision import configuration_clearance, safe_cell_masks, safe_node_masks
from scara_lib.data import DATA_DIR
from scara_lib.grid import MOVES, JointGrid, column_ik, discretize
from scara_lib.kinematics import IKReason
from scara_lib.literal.dual_grid import DIRECTIONS
from scara_lib.literal.safe import literal_safe_plan
from scara_lib.planners import crossover_mask

SCENES = sorted(p.stem for p in (DATA_DIR / "scenes").glob("*.json"))
TOL = 5e-4
BAND = 35.0                       # a wide crossover band: the small grids meet elbow changes

# (robot, seed, cell, margin): seeded scenes of 4-7 boxes (random_scene(..., n_boxes=(4, 8)))
MASK_CASES = [("cobra600", 57, 0.12, 0.0), ("cobra600", 53, 0.12, 0.005), ("paper_scara", 53, 0.12, 0.0),
              ("paper_scara", 54, 0.13, 0.005)]
CROWDED = (4, 8)


def _mid(c):
    return f"{c[0]}-seed{c[1]}-{c[2]}-margin{c[3] * 1e3:g}mm"


@functools.lru_cache(maxsize=None)
def _masks(robot_name, seed, cell, margin):
    robot, scene = random_scene(robot_name, seed, cell, n_boxes=CROWDED)
    grid = discretize(robot, scene).grid
    ik = column_ik(robot, grid)
    both = (ik.reason == IKReason.OK).all(axis=0)
    band = crossover_mask(np.where(np.isnan(ik.theta2[0]), 0.0, ik.theta2[0]), BAND) & both
    masks = safe_cell_masks(robot, grid, scene.obstacles, ik, band, margin=margin, tolerance=TOL)
    valid = (ik.reason == IKReason.OK)[..., None] & ik.d_ok[None, None, None, :]
    q = np.stack(np.broadcast_arrays(ik.theta1[..., None], ik.theta2[..., None], ik.d[None, None, None, :]),
                 axis=-1)                                                           # (2, F, C, H, 3)
    return robot, scene, grid, band, masks, valid, q


def _certified(robot, scene, joints, margin):
    return bool(verify_motion(robot, scene.obstacles, joints, tolerance=TOL).clearance >= margin)


@pytest.mark.parametrize("case", MASK_CASES, ids=[_mid(c) for c in MASK_CASES])
def test_safe_states_are_verify_motions_of_one_configuration(case):
    robot, scene, grid, band, masks, valid, q = _masks(*case)
    margin = case[3]
    k, f, c, h = np.nonzero(valid)
    exact = configuration_clearance(robot, scene.obstacles, *q[k, f, c, h].T).clearance
    want = np.zeros(valid.shape, bool)
    want[k, f, c, h] = exact - TOL / 2 >= margin            # verify_motion of one configuration
    tie = np.zeros(valid.shape, bool)
    tie[k, f, c, h] = np.abs(exact - TOL / 2 - margin) < 1e-12
    np.testing.assert_array_equal(masks.free & ~tie, want & ~tie)
    assert want.sum() > 50 and (valid & ~want).sum() > 10
    # a few through verify_motion itself
    rng = np.random.default_rng(0)
    for i in rng.choice(len(k), 12, replace=False):
        st = (k[i], f[i], c[i], h[i])
        assert bool(masks.free[st]) == _certified(robot, scene, [q[st]], margin)
    # the reported clearance is the exact one near the margin (a lower bound beyond 3 cm)
    near = exact < margin + TOL / 2 + 0.03
    np.testing.assert_allclose(masks.clearance[k, f, c, h][near], exact[near], atol=1e-12)
    assert np.all(masks.clearance[k, f, c, h] <= exact + 1e-12)
    assert np.all(masks.clearance[~valid] == -np.inf)


def _moves(grid, masks, valid):
    """Every face move (k, i, cell, target) with both ends valid configurations, as arrays."""
    F, C, H = grid.shape
    out = []
    for i, mv in enumerate(MOVES):
        k, f, c, h = np.nonzero(valid)
        n = np.stack([f, c, h], axis=1) + mv
        inside = np.all((n >= 0) & (n < (F, C, H)), axis=1)
        k, f, c, h, n = k[inside], f[inside], c[inside], h[inside], n[inside]
        ok = valid[k, n[:, 0], n[:, 1], n[:, 2]]
        out += [(int(a), i, (int(b), int(cc), int(d)), tuple(int(v) for v in m))
                for a, b, cc, d, m in zip(k[ok], f[ok], c[ok], h[ok], n[ok])]
    return out


@pytest.mark.parametrize("case", MASK_CASES, ids=[_mid(c) for c in MASK_CASES])
def test_safe_moves_are_verify_motions_of_the_move(case):
    """The face moves and the elbow changes, each against its own verify_motion: every move
    between free states the masks refuse, up to 25 of those near an obstacle, 10 others."""
    robot, scene, grid, band, masks, valid, q = _masks(*case)
    margin = case[3]
    moves = _moves(grid, masks, valid)
    rng = np.random.default_rng(1)
    both_free = [m for m in moves if masks.free[(m[0],) + m[2]] and masks.free[(m[0],) + m[3]]]
    refused_by_masks = [m for m in both_free if not masks.edges[(m[0], m[1]) + m[2]]]
    close = [m for m in both_free if min(masks.clearance[(m[0],) + m[2]], masks.clearance[(m[0],) + m[3]])
             < margin + 0.02 and m not in refused_by_masks]
    rest = [m for m in both_free if m not in close and m not in refused_by_masks]
    picked = refused_by_masks + close[:25] + [rest[i] for i in rng.choice(len(rest), min(10, len(rest)),
                                                                            replace=False)]
    refused = 0
    for k, i, a, b in picked:
        want = _certified(robot, scene, [q[(k,) + a], q[(k,) + b]], margin)
        assert bool(masks.edges[(k, i) + a]) == want, (k, i, a, b)
        refused += not want
    assert refused >= 3, "the moves compared must include refused ones"
    # a move out of or into a state that is not free is never allowed; both directions agree
    for k, i, a, b in moves:
        e = bool(masks.edges[(k, i) + a])
        assert e == bool(masks.edges[(k, i ^ 1) + b])
        if e:
            assert masks.free[(k,) + a] and masks.free[(k,) + b]
    F, C, H = grid.shape
    assert not masks.edges[:, 0, F - 1].any() and not masks.edges[:, 1, 0].any()     # never off the grid
    assert not masks.edges[:, 4, :, :, H - 1].any() and not masks.edges[:, 5, :, :, 0].any()
    # the elbow changes: the swing from solution 1 to solution 2 at a band cell
    cells = [tuple(int(v) for v in cell) for cell in np.argwhere(band[..., None] & masks.free.all(axis=0))]
    assert not (masks.swing & ~band[..., None]).any()
    refused_swings = [cell for cell in cells if not masks.swing[cell]]
    for cell in refused_swings[:4] + cells[:: max(1, len(cells) // 8)]:
        want = _certified(robot, scene, [q[(0,) + cell], q[(1,) + cell]], margin)
        assert bool(masks.swing[cell]) == want, cell


def test_the_mask_cases_meet_swings():
    """The swing comparison must see elbow changes allowed and refused."""
    allowed = sum(int(_masks(*c)[4].swing.sum()) for c in MASK_CASES)
    assert allowed >= 10, allowed
    refused = sum(int((_masks(*c)[3][..., None] & _masks(*c)[4].free.all(axis=0) & ~_masks(*c)[4].swing).sum())
                  for c in MASK_CASES)
    assert refused >= 1, refused


def test_the_quill_inside_a_box_has_the_general_kernels_signed_distance():
    """The closed form for a vertical axis that meets a box (max of the face excesses, the z ones
    at the box's mid-height clipped to the axis) against the general segment-box kernel."""
    from scara_lib.collision.clearance import min_clearance_over_boxes
    from scara_lib.collision.swept import _quill_inside
    from scara_lib.data import as_box_arrays
    rng = np.random.default_rng(11)
    lo = rng.uniform(-1, 1, (5, 3))
    B = as_box_arrays((lo, lo + rng.uniform(0.05, 0.6, (5, 3))))
    k = rng.integers(0, 5, 4000)                       # axes through box k: inside its footprint
    x, y = (rng.uniform(B.lo[k, i], B.hi[k, i]) for i in (0, 1))
    z0 = rng.uniform(B.lo[k, 2] - 0.5, B.hi[k, 2])
    z1 = z0 + rng.uniform(0.0, 0.8, 4000)
    z1 = np.maximum(z1, B.lo[k, 2])                    # the axis reaches the box's height range
    got = _quill_inside(x, y, z0, z1, B)
    p0, p1 = np.stack([x, y, z0], -1), np.stack([x, y, z1], -1)
    want = min_clearance_over_boxes(p0, p1, 0.0, B)[0]
    assert (want <= 1e-12).all() and (want < -1e-3).mean() > 0.8       # (touching a face: 0 up to rounding)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)
    # the z excess matters: with the x, y excess alone the values would differ
    assert (np.abs(got - np.maximum(np.maximum(B.lo[k, 0] - x, x - B.hi[k, 0]),
                                    np.maximum(B.lo[k, 1] - y, y - B.hi[k, 1]))) > 1e-3).any()


def test_safe_cell_arrays_are_the_masks_arrays():
    from scara_lib.collision.swept import safe_cell_arrays
    robot, scene, grid, band, masks, valid, q = _masks(*MASK_CASES[1])
    ik = column_ik(robot, grid)
    free, edges, swing, cl = safe_cell_arrays(robot, grid, scene.obstacles, ik, band, margin=MASK_CASES[1][3],
                                              tolerance=TOL)
    for got, want in ((free, masks.free), (edges, masks.edges), (swing, masks.swing), (cl, masks.clearance)):
        assert got.flags.writeable and not want.flags.writeable
        np.testing.assert_array_equal(got, want)


@pytest.mark.parametrize("case", MASK_CASES[:3], ids=[_mid(c) for c in MASK_CASES[:3]])
def test_the_clearance_by_link_is_the_clearance_array(case):
    """safe_cell_arrays(by_link=True) keeps the clearance as links 1-2 per column and the quill
    per cell: every state's value, and the array it forms, equal the (2, F, C, H) array bit for
    bit; a state's own value (the start's, a goal's) replaces its cell's, in both."""
    from scara_lib.collision.swept import CellClearance, safe_cell_arrays
    robot, scene, grid, band, masks, valid, q = _masks(*case)
    ik = column_ik(robot, grid)
    free, edges, swing, by_link = safe_cell_arrays(robot, grid, scene.obstacles, ik, band, margin=case[3],
                                                   tolerance=TOL, by_link=True)
    assert isinstance(by_link, CellClearance)
    for got, want in ((free, masks.free), (edges, masks.edges), (swing, masks.swing)):
        np.testing.assert_array_equal(got, want)
    full = by_link.array()
    assert full.shape == masks.clearance.shape and full.flags.writeable
    assert full.tobytes() == masks.clearance.tobytes()
    rng = np.random.default_rng(7)
    states = [tuple(int(rng.integers(n)) for n in full.shape) for _ in range(200)]
    assert all(by_link[st] == masks.clearance[st] for st in states)
    by_link[states[0]] = -0.5
    by_link[states[0]] = 0.125                                  # the last value given counts
    assert by_link[states[0]] == 0.125 and by_link.array()[states[0]] == 0.125
    assert by_link[states[1]] == masks.clearance[states[1]]
    other = by_link.array()
    other[states[0]] = masks.clearance[states[0]]
    assert other.tobytes() == masks.clearance.tobytes()       # only that state changed


@pytest.mark.parametrize("seed", range(6))
def test_the_masks_are_decided_layer_by_layer_on_the_stroke(seed):
    """safe_cell_arrays computes the quill and the moves only on the layers between the first
    and the last that d can reach (elsewhere no state is free).  With the stroke cut down to a
    random set of layers (gaps inside, none at the ends), every state, horizontal move and elbow
    change of a layer kept is the full stroke's, bit for bit, a vertical move is where both its
    layers are kept, and everything at the other layers is False (clearance -inf)."""
    import dataclasses
    from scara_lib.collision.swept import safe_cell_arrays
    robot, scene = random_scene(["cobra600", "paper_scara"][seed % 2], 60 + seed, 0.03, n_boxes=CROWDED)
    grid = discretize(robot, scene).grid
    ik = column_ik(robot, grid)
    band = crossover_mask(np.where(np.isnan(ik.theta2[0]), 0.0, ik.theta2[0]), BAND) & (ik.reason == IKReason.OK).all(0)
    rng = np.random.default_rng(seed)
    stroke = np.flatnonzero(ik.d_ok)
    keep = ik.d_ok.copy()
    keep[stroke[0]] = keep[stroke[-1]] = keep[stroke[len(stroke) // 2]] = False   # both ends and a gap
    extra = rng.random(keep.shape) < 0.25
    if (keep & ~extra).sum() >= 2:
        keep &= ~extra
    assert keep.sum() >= 2 and (ik.d_ok & ~keep).sum() >= 3
    cut = dataclasses.replace(ik, d_ok=keep)
    full = safe_cell_arrays(robot, grid, scene.obstacles, ik, band, margin=0.002, tolerance=TOL)
    part = safe_cell_arrays(robot, grid, scene.obstacles, cut, band, margin=0.002, tolerance=TOL)
    lay = keep[None, None, None, :]
    np.testing.assert_array_equal(part[0], full[0] & lay)
    both = np.zeros((2, 6) + grid.shape, bool)
    both[:, :4] = lay[:, None]                                 # horizontal moves: their own layer
    up, down = MOVES.tolist().index([0, 0, 1]), MOVES.tolist().index([0, 0, -1])
    both[:, up, ..., :-1] = keep[:-1] & keep[1:]
    both[:, down, ..., 1:] = keep[1:] & keep[:-1]
    np.testing.assert_array_equal(part[1], full[1] & both)
    np.testing.assert_array_equal(part[2], full[2] & keep)
    assert part[3].tobytes() == np.where(lay, full[3], -np.inf).tobytes()
    assert part[0].any() and (full[0] & ~lay).any()           # the cut removes free states, not all


def test_safe_node_masks_are_verify_motions():
    robot, scene = random_scene("paper_scara", 53, 0.13, n_boxes=CROWDED)
    jg = JointGrid.for_robot(robot, (math.radians(20), math.radians(20), 0.1))
    m = safe_node_masks(robot, jg, scene.obstacles, margin=0.005, tolerance=TOL)
    nodes = np.argwhere(np.ones(jg.shape, bool))
    rng = np.random.default_rng(2)
    checked = 0
    for node in nodes[rng.choice(len(nodes), 20, replace=False)]:
        qa = jg.configuration(tuple(node))
        assert bool(m.free[(0,) + tuple(node)]) == _certified(robot, scene, [qa], 0.005)
        for i, mv in enumerate(MOVES):
            nb = node + mv
            if np.all(nb >= 0) and np.all(nb < jg.shape) and m.free[(0,) + tuple(node)] and m.free[(0,) + tuple(nb)]:
                want = _certified(robot, scene, [qa, jg.configuration(tuple(nb))], 0.005)
                assert bool(m.edges[(0, i) + tuple(node)]) == want, (node, i)
                checked += 1
    assert checked >= 15


# ---------------------------------------------------------------- the literal safe planner
def test_the_literal_planner_orders_the_moves_like_the_masks():
    np.testing.assert_array_equal(np.array(DIRECTIONS), MOVES)


LITERAL = [("cobra600", 11, 0.13, 0.0)]


@pytest.mark.parametrize("case", LITERAL, ids=[_mid(c) for c in LITERAL])
def test_safe_plan_equals_the_literal_safe_bfs(case):
    robot_name, seed, cell, margin = case
    robot, scene = random_scene(robot_name, seed, cell, n_boxes=(1, 5) if seed < 50 else CROWDED)
    lit = literal_safe_plan(robot, scene, margin=margin, tolerance=TOL, crossover_deg=BAND)
    res = plan(robot, scene, safe=True, margin=margin, tolerance=TOL, crossover_deg=BAND)
    assert res.reached == lit["reached"]
    assert res.iterations == lit["iterations"]
    # the fast planner's free states are the literal ones (the start's and the goal's their own)
    np.testing.assert_array_equal(res.free, lit["free"])
    if res.reached:
        assert res.clearance >= margin


# ---------------------------------------------------------------- safe paths keep the margin
def _check_path(robot, scene, res, margin):
    assert res.safe and res.margin == margin
    check = verify_motion(robot, scene.obstacles, res.joints, tolerance=res.tolerance)
    assert check.clearance >= margin, check.describe()
    assert res.clearance == check.clearance and res.motion == check
    dense = dense_min_clearance(robot, scene.obstacles, res.joints)
    assert dense >= margin, (dense, margin)
    assert dense >= res.clearance - 1e-12                     # the samples lie on the motion


#: 2 cm for the two elbow-change scenes (their safe paths change elbow there), 3 cm for the others
BUNDLED = [(name, 0.02 if name in ("cobra600_elbow_ring", "fig15_elbow_change") else 0.03) for name in SCENES]


@functools.lru_cache(maxsize=None)
def _bundled_plan(name, cell, safe):
    scene = replace_cell(load_scene(name), cell)
    robot = load_robot(scene.robot)
    return robot, scene, plan(robot, scene, safe=safe)


@pytest.mark.parametrize("name, cell", BUNDLED, ids=[f"{n}-{c}" for n, c in BUNDLED])
def test_bundled_safe_paths_keep_their_clearance(name, cell):
    robot, scene, res = _bundled_plan(name, cell, True)
    if res.reached:
        _check_path(robot, scene, res, 0.0)
    else:
        assert res.reason and math.isnan(res.clearance) and res.reason_code is not None
    # the paper's rule, by contrast, keeps the waypoints clear (it checks poses) but not the moves
    robot, scene, paper = _bundled_plan(name, cell, False)
    if paper.reached:
        assert paper.motion.waypoint_clearance.min() >= -1e-9, name
        if paper.clearance < 0:
            assert paper.motion.describe() in paper.summary() and paper.motion.worst.link in paper.summary()


@pytest.mark.parametrize("name", ["cobra600_elbow_ring", "fig15_elbow_change"])
def test_safe_paths_change_elbow_where_the_masks_certified_it(name):
    robot, scene, res = _bundled_plan(name, 0.02, True)
    assert res.reached and res.switches >= 1
    i = int(np.flatnonzero(np.diff(res.waypoints[:, 3]))[0])
    cell = tuple(int(v) for v in res.waypoints[i, :3])
    assert tuple(res.waypoints[i + 1, :3]) == cell                  # an elbow change keeps the cell
    assert res.cross[cell]                                          # the swing there is certified
    swing = verify_motion(robot, scene.obstacles, res.joints[i:i + 2], tolerance=res.tolerance)
    assert swing.clearance >= 0


@pytest.mark.parametrize("name", ["fig08_environment", "fig14_path_b"])
def test_a_large_margin_is_a_reason_not_an_error(name):
    scene = replace_cell(load_scene(name), 0.05)
    res = plan(load_robot(scene.robot), scene, safe=True, margin=0.2)
    assert not res.reached and res.iterations is None and math.isnan(res.clearance)
    assert "200.0 mm" in res.reason and "200.0 mm" in res.summary()


@pytest.mark.parametrize("kwargs, name", [(dict(safe="yes"), "safe"), (dict(safe=1), "safe"),
                                          (dict(safe=True, margin=-1), "margin"),
                                          (dict(safe=True, margin=float("nan")), "margin"),
                                          (dict(safe=True, margin=float("inf")), "margin"),
                                          (dict(safe=True, margin="1"), "margin"),
                                          (dict(safe=True, tolerance=0), "tolerance"),
                                          (dict(safe=True, tolerance=-1e-3), "tolerance"),
                                          (dict(safe=True, tolerance=float("nan")), "tolerance"),
                                          (dict(margin=0.01), "margin")],
                         ids=lambda v: repr(v) if isinstance(v, dict) else v)
def test_bad_safe_arguments_raise_naming_them(kwargs, name):
    scene = load_scene("fig08_environment")
    with pytest.raises(ValueError, match=name):
        plan(load_robot(scene.robot), scene, **kwargs)


RANDOM = [("cobra600", 200 + s, 0.05 + 0.01 * (s % 2)) for s in range(2)] + \
         [("paper_scara", 210 + s, 0.05 + 0.01 * (s % 2)) for s in range(2)]


@functools.lru_cache(maxsize=None)
def _random_plan(robot_name, seed, cell, margin):
    robot, scene = random_scene(robot_name, seed, cell)
    return robot, scene, plan(robot, scene, safe=True, margin=margin, crossover_deg=20.0)


@pytest.mark.parametrize("margin", [0.0, 0.005], ids=["margin0", "margin5mm"])
@pytest.mark.parametrize("robot_name, seed, cell", RANDOM, ids=[f"{r}-seed{s}-{c:g}" for r, s, c in RANDOM])
def test_random_safe_paths_keep_the_margin(robot_name, seed, cell, margin):
    robot, scene, res = _random_plan(robot_name, seed, cell, margin)
    if res.reached:
        _check_path(robot, scene, res, margin)
    else:
        assert res.reason


def test_random_safe_paths_reach_often():
    """The path checks above must meet real paths."""
    res = [_random_plan(*c, m)[2] for c in RANDOM for m in (0.0, 0.005)]
    assert sum(r.reached for r in res) >= 4
