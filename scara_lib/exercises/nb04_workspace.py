"""Self-checks of notebook 04 (the discretisation of the workspace).

:func:`check_cell_to_point`, :func:`check_point_to_cell`.
"""
from __future__ import annotations

import numpy as np

from ..data import load_robot
from ..grid import WorkspaceGrid
from ._report import BadAnswer, Case, CheckReport, as_cells, fmt_cell, run

__all__ = ["check_cell_to_point", "check_point_to_cell"]


def _grids():
    return [("the Cobra 600 grid, cells of 0.02 m", WorkspaceGrid.for_robot(load_robot("cobra600"), 0.02)),
            ("the paper's SCARA, cells of 0.05 m", WorkspaceGrid.for_robot(load_robot("paper_scara"), 0.05)),
            ("a made-up grid", WorkspaceGrid(relation=0.1, dz=0.05, c1=0.7, c2=0.9, c3=0.2, shape=(20, 18, 10)))]


def _fmt_grid(grid) -> str:
    return (f"relation = {grid.relation:g} m, dz = {grid.dz:.6g} m, c1 = {grid.c1:.6g}, "
            f"c2 = {grid.c2:.6g}, c3 = {grid.c3:.6g}, shape = {grid.shape}")


def check_cell_to_point(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 04-1: ``cell_to_point(grid, f, c, h)`` returns the frame-0 point (x, y, z).

    Eqs. (19)-(21) give the cell's centre in frame "e"; the *true inverse* of T0
    (not its transpose, eq. 22) brings it back to frame 0.
    """
    rng = np.random.default_rng(401)
    cases = []
    for label, grid in _grids():
        F, C, H = grid.shape
        cells = [(0, 0, 0), (F - 1, C - 1, H - 1)]
        cells += [tuple(int(rng.integers(n)) for n in grid.shape) for _ in range(4)]
        for cell in cells:
            exp = grid.to_point(*cell)

            def verify(ans, exp=exp):
                got = np.asarray(ans, dtype=float).reshape(-1)
                if got.shape != (3,):
                    raise BadAnswer(f"the answer should be three numbers (x, y, z), got shape {got.shape}")
                if np.allclose(got, exp, atol=1e-9):
                    return None
                if np.allclose(got, exp[[1, 0, 2]], atol=1e-9):
                    return "x and y are swapped"
                return "the point is off by " + ", ".join(f"{n} {d:+.4f} m" for n, d in zip("xyz", got - exp))

            cases.append(Case(f"{label}, cell {fmt_cell(cell)}", (grid, *cell),
                              [("grid", _fmt_grid(grid)), ("cell (f, c, h)", fmt_cell(cell))],
                              "(" + ", ".join(f"{v:+.4f}" for v in exp) + ") m", verify,
                              show=lambda a: "(" + ", ".join(f"{float(v):+.4f}" for v in np.ravel(a)) + ") m"))
    return run("check_cell_to_point", student_fn, cases, draw=draw)


def check_point_to_cell(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 04-2: ``point_to_cell(grid, x, y, z)`` returns the cell (f, c, h) holding the point.

    ``p_e = T0 · p_0`` (eq. 14), then eqs. (11)-(13) rounded to the nearest cell.
    Points are inside the grid; no checking is needed.
    """
    rng = np.random.default_rng(402)
    cases = []
    for label, grid in _grids():
        size = np.array([grid.relation, grid.relation, grid.dz])
        for _ in range(6):
            cell = tuple(int(rng.integers(1, n - 1)) for n in grid.shape)
            centre = grid.to_point(*cell)
            pe = grid.zero_to_e(centre) + rng.uniform(-0.45, 0.45, 3) * size
            p = tuple(float(v) for v in grid.e_to_0(pe))
            exp = tuple(int(v) for v in grid.to_cell(*p, check=False))

            def verify(ans, exp=exp):
                got = as_cells([ans], 3, "cell")[0]
                return None if got == exp else f"cell {fmt_cell(got)}, expected {fmt_cell(exp)}"

            cases.append(Case(f"{label}, a point near cell {fmt_cell(exp)}", (grid, *p),
                              [("grid", _fmt_grid(grid)),
                               ("point", "(" + ", ".join(f"{v:+.5f}" for v in p) + ") m")],
                              fmt_cell(exp), verify, show=lambda a: fmt_cell(as_cells([a], 3)[0])))
    return run("check_point_to_cell", student_fn, cases, draw=draw)
