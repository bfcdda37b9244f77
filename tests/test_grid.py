"""The workspace matrix: eqs. 10-22, the e frame and voxelisation; the moves; what the grid refuses."""
import dataclasses
import pickle
import tracemalloc

import numpy as np
import pytest

from scara_lib import Box, budget
from scara_lib.grid import MOVES, MOVES_26, WorkspaceGrid, discretize, moves_of, robot_extent

@pytest.mark.parametrize("cell", [0.05, 0.02, 0.01])
def test_both_ends_of_the_stroke_are_layer_centres(robot, cell):
    g = WorkspaceGrid.for_robot(robot, cell)
    for d in robot.d_limits:
        z = robot.b - robot.e - d
        idx = g.to_cell(0.3, 0.1, z)
        assert g.to_point(*idx)[2] == pytest.approx(z, abs=1e-12)
    assert g.dz == pytest.approx(cell, rel=0.5)


def test_e_frame_axes_and_paper_one_based_relations(cobra):
    r = cobra
    g = WorkspaceGrid.for_robot(r, 0.02)
    # eq. 10: x_e runs along -y0, y_e along +x0; "e" sits at the corner (-c1, c2)
    np.testing.assert_allclose(g.to_point(0, 0, 0)[:2], [-g.c1, g.c2], atol=1e-12)
    np.testing.assert_allclose(g.to_point(1, 0, 0) - g.to_point(0, 0, 0), [0, -0.02, 0], atol=1e-12)
    np.testing.assert_allclose(g.to_point(0, 1, 0) - g.to_point(0, 0, 0), [0.02, 0, 0], atol=1e-12)
    # eqs. 11-13 in the paper's 1-based form: (f - 1)·relation = x_e
    f, c, h = 12, 30, 7
    pe = g.zero_to_e(g.to_point(f, c, h))
    F1, C1, H1 = f + 1, c + 1, h + 1
    np.testing.assert_allclose(pe, [(F1 - 1) * g.relation, (C1 - 1) * g.relation, (H1 - 1) * g.dz], atol=1e-12)
    # the robot's axis is on a cell centre (default offsets are whole cells)
    idx = g.to_cell(0.0, 0.0, 0.2)
    np.testing.assert_allclose(g.to_point(*idx)[:2], [0, 0], atol=1e-12)


def test_cell_point_round_trip_vectorised(robot):
    g = WorkspaceGrid.for_robot(robot, 0.03)
    rng = np.random.default_rng(0)
    idx = np.stack([rng.integers(0, n, 500) for n in g.shape], axis=-1)
    p = g.to_point(idx[:, 0], idx[:, 1], idx[:, 2])
    assert p.shape == (500, 3)
    np.testing.assert_array_equal(g.to_cell(p[:, 0], p[:, 1], p[:, 2]), idx)
    # a point within half a cell maps to the same cell
    jitter = rng.uniform(-0.49, 0.49, (500, 3)) * [g.relation, g.relation, g.dz]
    np.testing.assert_array_equal(g.to_cell(*(p + jitter).T), idx)


def test_points_outside_are_an_error_not_a_clip(robot):
    g = WorkspaceGrid.for_robot(robot, 0.02)
    with pytest.raises(ValueError, match="outside the workspace grid"):
        g.to_cell(5.0, 0.0, 0.2)
    with pytest.raises(ValueError, match="outside the workspace grid"):
        g.to_cell(0.0, 0.0, -1.0)
    with pytest.raises(ValueError, match="outside the matrix"):
        g.to_point(g.shape[0], 0, 0)


def test_grid_holds_every_cell_the_links_can_occupy(robot):
    g = WorkspaceGrid.for_robot(robot, 0.02)
    rng = np.random.default_rng(1)
    n = 200
    q = [rng.uniform(*lim, n) for lim in (robot.theta1_limits, robot.theta2_limits, robot.d_limits)]
    q[0][:4] = robot.theta1_limits * 2
    q[2][:4] = [robot.d_limits[0], robot.d_limits[1]] * 2
    for name, P in robot.link_points(*q, spacing=0.02).items():
        idx = g.to_cell(*P.reshape(-1, 3).T, check=False)
        # the floor (z = 0) is the bottom of the world: the base may reach below layer 0's centre
        above_floor = P.reshape(-1, 3)[:, 2] >= 0
        assert g.contains_index(*idx[above_floor].T).all(), name


def test_offsets_too_small_and_too_many_cells_raise_before_allocating(cobra):
    r = cobra
    with pytest.raises(ValueError, match="smaller than the robot's reach"):
        WorkspaceGrid.for_robot(r, 0.02, c1=0.3)
    with pytest.raises(ValueError, match=r"has more than \d+ cells"):
        WorkspaceGrid.for_robot(r, 0.0005)          # ~9e9 cells: must not try to allocate
    with pytest.raises(ValueError, match="positive"):
        WorkspaceGrid.for_robot(r, -0.01)
    R, _, _ = robot_extent(r)
    assert R == pytest.approx(0.325 + 0.275 + 0.05)


def test_voxelize_marks_cells_overlapping_a_box(cobra):
    r = cobra
    g = WorkspaceGrid.for_robot(r, 0.02)
    box = Box((0.30, -0.05, 0.0), (0.40, 0.05, 0.20))
    occ = g.voxelize([box])
    f, c, h = np.nonzero(occ)
    centres = g.to_point(f, c, h)
    half = np.array([g.relation, g.relation, g.dz]) / 2
    # every marked cell overlaps the box; every cell whose centre is inside is marked
    assert np.all(centres + half > box.lo) and np.all(centres - half < box.hi)
    allc = np.stack(np.nonzero(np.ones(g.shape, bool)), -1)
    P = g.to_point(*allc.T)
    inside = np.all((P > np.array(box.lo) + 1e-9) & (P < np.array(box.hi) - 1e-9), axis=1)
    assert occ.reshape(-1)[inside].all()
    # a box that only touches a cell face does not mark it
    x0 = g.to_point(0, 40, 0)[0] + g.relation / 2
    thin = Box((x0, 0.0, 0.0), (x0 + 0.02, 0.02, 0.1))
    cols = np.unique(np.nonzero(g.voxelize([thin]))[1])
    assert cols.tolist() == [41]


# ---------------------------------------------------------------- the moves and the workspace stay as they are
@pytest.mark.parametrize("attack", [
    pytest.param(lambda: MOVES.__setitem__((0, 0), 7), id="MOVES[0, 0] = 7"),
    pytest.param(lambda: MOVES.sort(axis=0), id="MOVES.sort"),
    pytest.param(lambda: MOVES_26.__setitem__(slice(None), 0), id="MOVES_26[:] = 0"),
    pytest.param(lambda: moves_of(2).__setitem__((1, 1), 3), id="moves_of(2)[1, 1] = 3"),
    pytest.param(lambda: np.copyto(MOVES, 0), id="np.copyto(MOVES, 0)"),
])
def test_the_moves_cannot_be_changed(attack):
    with pytest.raises((AttributeError, TypeError, ValueError)):
        attack()
    _assert_moves_intact()


def _assert_moves_intact():
    assert MOVES.tolist() == [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
    assert MOVES_26.shape == (26, 3) and (MOVES_26[:6] == MOVES).all()
    assert [len(moves_of(k)) for k in (1, 2, 3)] == [6, 18, 26]


@pytest.mark.parametrize("constant", ["MOVES", "MOVES_26"])
@pytest.mark.parametrize("attribute, value", [("shape", (-1,)), ("dtype", np.int32)], ids=["shape", "dtype"])
def test_the_moves_cannot_be_reshaped_in_place(constant, attribute, value):
    arr = {"MOVES": MOVES, "MOVES_26": MOVES_26}[constant]
    shape, dtype = arr.shape, arr.dtype
    try:
        with pytest.raises((AttributeError, TypeError, ValueError)):
            setattr(arr, attribute, value)
    finally:                                    # put it back: the rest of the session plans with it
        arr.dtype, arr.shape = dtype, shape
    _assert_moves_intact()


@pytest.mark.parametrize("attack", [
    pytest.param(lambda: MOVES.resize((3, 6)), id="MOVES.resize"),
    pytest.param(lambda: setattr(MOVES.flags, "writeable", True), id="MOVES.flags.writeable = True"),
    pytest.param(lambda: MOVES.setflags(write=True), id="MOVES.setflags(write=True)"),
    pytest.param(lambda: np.asarray(MOVES).setflags(write=True), id="np.asarray(MOVES).setflags"),
    pytest.param(lambda: setattr(MOVES_26, "strides", (8, 8)), id="MOVES_26.strides ="),
])
def test_the_moves_cannot_be_resized_or_made_writable(attack):
    with pytest.raises((AttributeError, ValueError)):
        attack()
    _assert_moves_intact()


def test_the_moves_stay_arrays_that_pickle_and_compute():
    back = pickle.loads(pickle.dumps(MOVES))
    assert back.tolist() == MOVES.tolist() and not back.flags.writeable
    with pytest.raises(AttributeError, match="read-only constant"):
        back.shape = (-1,)
    assert type(np.asarray(MOVES)) is np.ndarray and type(MOVES + 1) is np.ndarray
    assert repr(MOVES).startswith("array(")
    flat = np.reshape(MOVES, -1)             # a view and a copy may be changed; MOVES is not
    flat.shape = (6, 3)
    copy = MOVES.copy()
    copy[0, 0] = 9
    copy.shape = (-1,)
    _assert_moves_intact()


@pytest.mark.parametrize("connectivity", [0, 4, 6, 26, 1.5, True, "1", None], ids=repr)
def test_moves_of_takes_a_connectivity_1_2_or_3(connectivity):
    with pytest.raises(ValueError, match="connectivity must be"):
        moves_of(connectivity)


def test_a_workspace_is_read_only(cobra, fig08_scene):
    ws = discretize(cobra, dataclasses.replace(fig08_scene, cell_size=0.05))
    arrays = {"obstacle_cells": ws.obstacle_cells, "start_cell": ws.start_cell, "goal_cell": ws.goal_cell,
              "boxes.lo": ws.boxes.lo, "boxes.hi": ws.boxes.hi, "cell_boxes.lo": ws.cell_boxes.lo,
              "cell_boxes.hi": ws.cell_boxes.hi}
    for name, arr in arrays.items():
        with pytest.raises(ValueError, match="read-only"):
            arr.flat[0] = 0
    with pytest.raises(dataclasses.FrozenInstanceError):
        ws.obstacle_cells = np.zeros_like(ws.obstacle_cells)
    assert ws.obstacle_cells.any() and ws == discretize(cobra, dataclasses.replace(fig08_scene, cell_size=0.05))


# ---------------------------------------------------------------- grid indices are whole cells
@pytest.mark.parametrize("bad", [1.5, "1", None, True, [0.5, 1.0], float("nan"), np.float64(1.5)], ids=repr)
@pytest.mark.parametrize("axis", ["f", "c", "h"])
def test_grid_indices_must_be_whole_cells(cobra, axis, bad):
    grid = WorkspaceGrid.for_robot(cobra, 0.05)
    idx = {"f": 2, "c": 3, "h": 1, axis: bad}
    with pytest.raises(ValueError, match=f"{axis} must be an integer index"):
        grid.to_point(idx["f"], idx["c"], idx["h"])


def test_whole_numbers_of_any_type_are_indices(cobra):
    grid = WorkspaceGrid.for_robot(cobra, 0.05)
    want = grid.to_point(2, 3, 1)
    for f in (2.0, np.int64(2), np.int8(2), np.float32(2.0), np.array(2)):
        np.testing.assert_array_equal(grid.to_point(f, 3, 1), want)
    with pytest.raises(ValueError, match=r"cell \(f, c, h\) = \(99, 0, 0\) is outside"):
        grid.to_point(99, 0, 0)
    with pytest.raises(ValueError, match="outside"):
        grid.to_point(-1, 0, 0)


@pytest.mark.parametrize("bad", [None, "x", float("nan"), float("inf"), True, [0.1, None]], ids=repr)
@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_points_must_be_finite_numbers(cobra, axis, bad):
    grid = WorkspaceGrid.for_robot(cobra, 0.05)
    p = {"x": 0.3, "y": 0.0, "z": 0.2, axis: bad}
    with pytest.raises(ValueError, match=f"{axis} must"):
        grid.to_cell(p["x"], p["y"], p["z"])


# ---------------------------------------------------------------- construction checks
@pytest.mark.parametrize("shape", [(-1, 5, 5), (0, 5, 5), (2.5, 5, 5), (5, 5), (5, 5, 5, 5), "abc", None,
                                   (True, 5, 5), (10**6, 10**6, 10**6)], ids=repr)
def test_a_workspace_grid_of_impossible_shape_is_refused(shape):
    with pytest.raises(ValueError, match="WorkspaceGrid.shape"):
        WorkspaceGrid(relation=0.1, dz=0.1, c1=0.5, c2=0.5, c3=0.0, shape=shape)


@pytest.mark.parametrize("field, value", [
    ("relation", 0.0), ("relation", -0.1), ("relation", True), ("relation", float("inf")), ("dz", -1.0),
    ("dz", None), ("c1", float("nan")), ("c2", "0.5"), ("c3", "0"), ("c3", [0.0]),
], ids=lambda v: repr(v))
def test_grid_construction_checks_its_numbers(field, value):
    args = dict(relation=0.1, dz=0.1, c1=0.5, c2=0.5, c3=0.0, shape=(5, 5, 5))
    args[field] = value
    with pytest.raises(ValueError, match=f"WorkspaceGrid.{field}"):
        WorkspaceGrid(**args)


NOT_BOXES = {"a dict": [{"lo": (0, 0, 0), "hi": (1, 1, 1)}], "a pair of corners": [((0, 0, 0), (1, 1, 1))],
             "None": None, "5": 5, "'box'": "box", "a Box and an int": [Box((0, 0, 0), (1, 1, 1)), 3]}


@pytest.mark.parametrize("bad", NOT_BOXES.values(), ids=NOT_BOXES.keys())
@pytest.mark.parametrize("method", ["voxelize", "box_cells", "cell_boxes"])
def test_voxelize_refuses_what_is_not_a_box(cobra, method, bad):
    grid = WorkspaceGrid.for_robot(cobra, 0.05)
    with pytest.raises(ValueError, match="boxes"):
        getattr(grid, method)(bad)


@pytest.mark.parametrize("lo, hi", [((0, 0, 0), (0.1, 0.1, 0.0)), ((0, 0.2, 0), (0.1, 0.2, 0.1)),
                                    ((0.3, 0, 0), (0.3, 0.1, 0.1)), ((0.3, 0.2, 0.1), (0.3, 0.2, 0.1))],
                         ids=["flat in z", "flat in y", "flat in x", "a point"])
def test_a_flat_box_is_refused_so_every_model_sees_the_same_obstacles(lo, hi):
    with pytest.raises(ValueError, match="a box needs a positive volume"):
        Box(lo, hi)


# ---------------------------------------------------------------- tiny cells
@pytest.mark.parametrize("cell", [1e-300, 5e-324, 1e-12, 1e-6, 3e-4], ids=repr)
@pytest.mark.parametrize("limit", [budget.DEFAULT_MEMORY_LIMIT, None], ids=["default limit", "no limit"])
def test_tiny_cells_are_refused_before_anything_is_allocated(cobra, fig08_scene, cell, limit):
    scene = dataclasses.replace(fig08_scene, cell_size=cell)
    tracemalloc.start()
    try:
        with pytest.raises(ValueError, match="too small|more than"):
            WorkspaceGrid.for_robot(cobra, cell)
        with pytest.raises(ValueError, match="too small|more than"):
            discretize(cobra, scene, memory_limit=limit)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 2**20, f"{peak / 2**20:.1f} MiB allocated before the refusal"


def test_a_workspace_over_its_memory_limit_is_refused_before_the_mask_is_allocated(cobra, fig08_scene):
    scene = dataclasses.replace(fig08_scene, cell_size=0.005)            # ~9e6 cells, a 9 MB mask
    tracemalloc.start()
    try:
        with pytest.raises(ValueError, match="over memory_limit"):
            discretize(cobra, scene, memory_limit=2**20)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 2**20, f"{peak / 2**20:.1f} MiB allocated before the refusal"


@pytest.mark.parametrize("seed", range(12))
def test_matrices_over_a_fill_are_the_matrices_with_its_levels(seed):
    """``matrices(over=dist)`` writes the filled matrices over ``dist`` and returns it: each
    level > 0 kept (at obstacle cells, the start and the goal too), the values before the
    fill elsewhere -- what ``m = matrices(); m[dist > 0] = dist[dist > 0]`` gives."""
    from scara_lib import load_robot, load_scene
    rng = np.random.default_rng(seed)
    robot = load_robot("cobra600")
    scene = dataclasses.replace(load_scene("fig08_environment"), cell_size=float(rng.choice([0.04, 0.05])))
    ws = discretize(robot, scene)
    shape = (2,) + ws.obstacle_cells.shape
    dist = np.where(rng.random(shape) < 0.4, -1, rng.integers(1, 60, size=shape)).astype(np.int32)
    s0 = (ws.start_elbow.index,) + tuple(ws.start_cell)
    dist[s0] = 0
    g = tuple(ws.goal_cell)
    for k in (0, 1):                                  # the goal reached in one matrix, not (or maybe) in the other
        dist[(k,) + g] = [int(rng.integers(1, 60)), -1][k] if seed % 2 else -1
    want = ws.matrices()
    mark = dist > 0
    want[mark] = dist[mark]
    buf = dist.copy()
    got = ws.matrices(over=buf)
    assert got is buf and got.dtype == np.int32 and np.array_equal(got, want)
    assert (mark & ws.obstacle_cells[None]).any() and (~mark & ws.obstacle_cells[None]).any()
    # over a strided view (plan's: the fill's padded buffer) too
    padded = np.full((2,) + tuple(n + 2 for n in shape[1:]), 7, np.int32)
    view = padded[:, 1:-1, 1:-1, 1:-1]
    view[...] = dist
    assert np.array_equal(ws.matrices(over=view), want) and (padded[:, 0] == 7).all()


def test_matrices_over_a_wrong_array_raise_naming_it():
    from scara_lib import load_robot, load_scene
    ws = discretize(load_robot("cobra600"), dataclasses.replace(load_scene("fig08_environment"), cell_size=0.05))
    shape = (2,) + ws.obstacle_cells.shape
    for bad in (np.zeros(shape, np.int64), np.zeros(shape[1:], np.int32), np.zeros((1,) + shape[1:], np.int32)):
        before = bad.copy()
        with pytest.raises(ValueError, match="over must be an int32 array of shape"):
            ws.matrices(over=bad)
        assert np.array_equal(bad, before)
