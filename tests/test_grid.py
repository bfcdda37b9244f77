"""The workspace matrix: eqs. 10-22, the e frame and voxelisation."""
import numpy as np
import pytest

from scara_lib import Box
from scara_lib.grid import WorkspaceGrid, robot_extent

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


def test_offsets_too_small_and_memory_limit_raise_before_allocating(cobra):
    r = cobra
    with pytest.raises(ValueError, match="smaller than the robot's reach"):
        WorkspaceGrid.for_robot(r, 0.02, c1=0.3)
    with pytest.raises(ValueError, match=r"needs about \d+ MiB, over the limit"):
        WorkspaceGrid.for_robot(r, 0.0005)          # ~8e9 cells: must not try to allocate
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
