"""The cells the robot's links occupy for one cell and one solution (Steps 3 and 5).

This is the collision test of the planner made visible: the end effector is
put on the centre of cell ``(f, c, h)`` with one arrival solution (eq. 23),
the links are placed with those joints (eqs. 15-17) and each link occupies
the cells whose *centres* lie within its capsule radius (``+ planner.EPS2``)
of its axis segment (eqs. 11-13).  The rule is the one of
:func:`scara_lib.reference_planner.cell_is_free` and of
:func:`scara_lib.planner.collision_masks`; the capsule-to-cells step reuses
:func:`scara_lib.reference_planner._cells_of_capsule`.

Pure functions: nothing is drawn or cached.

Examples
--------
>>> from scara_lib import load_robot, load_scene, discretize
>>> from scara_lib.occupancy import link_occupancy
>>> robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
>>> ws = discretize(robot, scene)
>>> occ = link_occupancy(robot, ws.grid, ws.obstacles, tuple(ws.goal_cell), 1)
>>> occ.free, sorted(occ.cells)
(True, ['link1', 'link2', 'link3'])
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .kinematics import IKReason, Scara
from .reference_planner import _cells_of_capsule

__all__ = ["Occupancy", "link_occupancy"]


@dataclass(frozen=True)
class Occupancy:
    """The links' cells for one cell and one solution.

    Attributes
    ----------
    cell : (f, c, h)
    solution : 1 or 2
    point : (3,) ndarray
        The cell's centre in frame 0 (eqs. 19-22).
    q : (θ1, θ2, d) or None
        The joints of that solution (None when the IK fails).
    reason : IKReason
        Why the IK of that solution fails (``IKReason.OK`` when it does not).
    cells : dict name -> ndarray (n, 3) int
        Cells occupied by each moving link (may lie outside the matrix).
    hits : dict name -> ndarray (n,) bool
        Which of those cells are obstacle cells or outside the matrix.
    ee_in_obstacle : bool
        The cell itself is an obstacle cell (-1).
    free : bool
        The planner's verdict: IK valid, the cell not an obstacle and no link
        on an obstacle cell or outside the matrix.
    """

    cell: tuple[int, int, int]
    solution: int
    point: np.ndarray
    q: tuple[float, float, float] | None
    reason: IKReason
    cells: dict = field(default_factory=dict)
    hits: dict = field(default_factory=dict)
    ee_in_obstacle: bool = False
    free: bool = False

    @property
    def colliding_links(self) -> list[str]:
        """Names of the links with at least one cell on an obstacle or outside the matrix."""
        return [name for name, h in self.hits.items() if np.any(h)]

    def describe(self) -> str:
        """One line such as ``solution 2: θ1 = +12.3°, θ2 = -45.6°, d = 0.100 m — free``."""
        head = f"solution {self.solution}: "
        if self.q is None:
            return head + f"no configuration — {self.reason.label}"
        t1, t2, d = self.q
        head += f"θ1 = {np.degrees(t1):+.1f}°, θ2 = {np.degrees(t2):+.1f}°, d = {d:.3f} m — "
        if self.ee_in_obstacle:
            return head + "the cell is an obstacle"
        if self.free:
            return head + "free"
        return head + "collides (" + ", ".join(self.colliding_links) + ")"


def link_occupancy(robot: Scara, grid, obstacles: np.ndarray, cell, solution: int) -> Occupancy:
    """The cells each moving link occupies with the end effector on ``cell``.

    Parameters
    ----------
    robot : Scara
    grid : WorkspaceGrid
    obstacles : ndarray of bool, (F, C, H)
    cell : (f, c, h), 0-based
    solution : 1 or 2

    Returns
    -------
    Occupancy
        ``cells`` is empty when the IK of that solution fails.

    Raises
    ------
    ValueError
        If ``cell`` lies outside the matrix or ``solution`` is not 1 or 2.
    """
    if solution not in (1, 2):
        raise ValueError(f"solution must be 1 or 2, got {solution!r}")
    f, c, h = (int(v) for v in cell)
    point = grid.to_point(f, c, h)                         # raises outside the matrix
    q, valid, reason = robot.ik(*point)
    k = solution - 1
    ee_obst = bool(obstacles[f, c, h])
    if not valid[k]:
        return Occupancy((f, c, h), solution, point, None, IKReason(int(reason[k])), ee_in_obstacle=ee_obst)
    qk = tuple(float(v) for v in q[k])
    F, C, H = grid.shape
    cells, hits = {}, {}
    for name, (p0, p1, radius) in robot.link_segments(*qk).items():
        if name == "base":
            continue                                       # the base never moves
        arr = np.array(_cells_of_capsule(grid, p0, p1, radius), dtype=np.int64).reshape(-1, 3)
        inside = grid.contains_index(arr[:, 0], arr[:, 1], arr[:, 2])
        hit = ~inside
        hit[inside] = obstacles[arr[inside, 0], arr[inside, 1], arr[inside, 2]]
        cells[name], hits[name] = arr, hit
    free = not ee_obst and not any(np.any(v) for v in hits.values())
    return Occupancy((f, c, h), solution, point, qk, IKReason.OK, cells, hits, ee_obst, free)
