"""Seeded random worlds in the paper's encoding, the cases of notebooks 01 and 02."""
from __future__ import annotations

import numpy as np

from ..floodfill import DESTINATION, OBSTACLE, ROBOT
from ._report import inside

__all__ = ["random_world"]


def random_world(rng, shape, density, *, footprint=None) -> np.ndarray:
    """Random obstacles, a robot (point or ``footprint`` of offsets) and one destination.

    Parameters
    ----------
    rng : numpy.random.Generator
    shape : (int, int)
    density : float
        The chance of each cell to be an obstacle (-1).
    footprint : array of int, (m, 2), optional
        The robot's offsets from its reference; a point robot by default.

    Returns
    -------
    ndarray of int64
        The world: 0 free, -1 obstacles, -2 the robot (placed where the whole
        footprint lies inside the matrix), -3 the destination.
    """
    w = np.where(rng.random(shape) < density, OBSTACLE, 0).astype(np.int64)
    fp = np.zeros((1, 2), dtype=int) if footprint is None else np.asarray(footprint)
    for _ in range(200):
        ref = (int(rng.integers(shape[0])), int(rng.integers(shape[1])))
        cells = [(ref[0] + o[0], ref[1] + o[1]) for o in fp]
        if all(inside(c, shape) for c in cells):
            break
    for c in cells:
        w[c] = ROBOT
    free = np.argwhere(w == 0)
    dest = tuple(free[rng.integers(len(free))])
    w[dest] = DESTINATION
    return w
