"""Certified plans against OMPL's uncertified ones: target 5 of issue 23 (a script, not a test).

    python tests/benchmarks/bench_vs_ompl.py [--seeds 5] [--scenes ...] [--no-install]

On the bundled Cobra 600 scenes it compares, run by run in this one process:

- **OMPL**: RRTConnect over (θ1, θ2, d) with the state validity of **FCL**
  (python-fcl: the three moving link capsules against the boxes), motions
  checked at 0.1 % of the space's extent, **plus** :func:`scara_lib.verify_motion`
  of the path it returns (OMPL checks states along its edges, not the motion
  between them, so its path is not certified until verify_motion has looked at
  it: the ``unsafe`` column counts the paths verify_motion finds colliding);
- **the dual grid**: ``plan(robot, scene, safe=True)`` at 2 cm cells, every state
  and move certified, **plus** :func:`scara_lib.shortcut` of its path.

Printed per scene: the median time and its range, the median cycle time after
:func:`scara_lib.time_parameterize` of the path each returns (OMPL's as it
returns it, the grid's after the shortcut) and the target with PASS / FAIL: the
certified grid plan in less time and with a shorter cycle time than OMPL's.
For reference the script also prints one validity query of FCL against one
exact clearance of :func:`scara_lib.collision.configuration_clearance`.

The yardsticks (``ompl``, ``python-fcl``) are the benchmark's, never the
library's: when they are not importable the script installs them with pip into
a cache directory of its own (``~/.cache/scara_lib-bench/py3.X``, added to
``sys.path``; ``--no-install`` only says so and stops).  OMPL seeds its random
generator once per process, so its runs differ by order.
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))           # bench_ompl's OMPL set-up, written once
from _yardsticks import importable                                                  # noqa: E402
from scara_lib import load_robot, load_scene, plan, time_parameterize, verify_motion   # noqa: E402
from scara_lib.collision.clearance import MOVING_LINKS, configuration_clearance                        # noqa: E402
from scara_lib.data import as_box_arrays                                                 # noqa: E402
from scara_lib.smoothing import shortcut                                                 # noqa: E402

RESOLUTION = 0.001
GRID_CELL = 0.02


def yardsticks(install: bool) -> bool:
    """Make ``ompl`` and ``fcl`` importable (installing them into the benchmark's own cache if asked)."""
    return importable(("ompl.base", "fcl"), ("ompl", "python-fcl"), install)


class FclValidity:
    """``q -> bool``: no moving link capsule of the robot overlaps a box, decided by FCL.

    A fair yardstick is a fast one: the link end points come from the library's
    own symbolic model (T1-T3 of :mod:`scara_lib.symbolic`, eqs. 2-7, with the
    robot's numbers) lambdified with ``math`` (no numpy overhead per query), and
    the boxes sit in one FCL broad-phase manager."""

    def __init__(self, robot, scene):
        import fcl
        import sympy as sp
        from scara_lib import symbolic as S
        self.fcl = fcl
        B = as_box_arrays(scene)
        self.manager = fcl.DynamicAABBTreeCollisionManager()
        self.manager.registerObjects([fcl.CollisionObject(fcl.Box(*(hi - lo)), fcl.Transform((lo + hi) / 2))
                                      for lo, hi in zip(B.lo, B.hi)])
        self.manager.setup()
        frames = {1: S.T1(), 2: S.T2(), 3: S.T3()}
        params = {S.a: robot.a, S.b: robot.b, S.c: robot.c, S.e: robot.e}
        exprs, self.links = [], []
        for name in MOVING_LINKS:
            cap = robot.links[name]
            M = frames[cap.frame].subs(params)
            for p in (cap.p0, cap.p1):
                exprs.extend(M[:3, :] * sp.Matrix([*map(sp.Float, p), 1]))
            length = float(np.linalg.norm(np.subtract(cap.p1, cap.p0)))
            self.links.append(fcl.CollisionObject(fcl.Capsule(cap.radius, length)))
        self.ends = sp.lambdify((S.theta1, S.theta2, S.d), exprs, "math", cse=True)

    def __call__(self, q) -> bool:
        fcl = self.fcl
        v = self.ends(float(q[0]), float(q[1]), float(q[2]))
        for j, obj in enumerate(self.links):
            x0, y0, z0, x1, y1, z1 = v[6 * j:6 * j + 6]
            L = math.dist((x0, y0, z0), (x1, y1, z1))
            ux, uy, uz = (x1 - x0) / L, (y1 - y0) / L, (z1 - z0) / L
            # the rotation taking the capsule's own axis (z) to u, as a quaternion (w, x, y, z)
            if uz > -1 + 1e-12:
                n = math.sqrt((1 + uz) ** 2 + ux * ux + uy * uy)
                w = [(1 + uz) / n, -uy / n, ux / n, 0.0]
            else:
                w = [0.0, 1.0, 0.0, 0.0]
            obj.setTransform(fcl.Transform(w, [(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2]))
            data = fcl.CollisionData()
            self.manager.collide(obj, data, fcl.defaultCollisionCallback)
            if data.result.is_collision:
                return False
        return True


def spread(v) -> str:
    return f"{statistics.median(v):7.3f} s ({min(v):.3f}-{max(v):.3f})"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5, help="runs per planner and scene")
    ap.add_argument("--scenes", nargs="*", default=None, help="default: the Cobra 600 scenes of bench_ompl.py")
    ap.add_argument("--no-install", action="store_true", help="do not install the yardsticks")
    args = ap.parse_args(argv)
    if not yardsticks(not args.no_install):
        return 0
    import bench_ompl
    from ompl import util as ou
    ou.setLogLevel(ou.LogLevel.LOG_ERROR)
    ou.RNG.setSeed(bench_ompl.OMPL_SEED)
    scenes = args.scenes or list(bench_ompl.COBRA_SCENES)
    results = []
    for name in scenes:
        scene = load_scene(name)
        robot = load_robot(scene.robot)
        grid_scene = dataclasses.replace(scene, cell_size=GRID_CELL, c1=None, c2=None)
        valid = FclValidity(robot, scene)
        plan(robot, grid_scene, safe=True)                                   # the lambdified functions once
        rng = np.random.default_rng(0)
        qs = np.column_stack([rng.uniform(*robot.theta1_limits, 300), rng.uniform(*robot.theta2_limits, 300),
                              rng.uniform(*robot.d_limits, 300)])
        agree = sum(valid(q) == bool(configuration_clearance(robot, scene, *q).clearance >= 0) for q in qs)
        t_f, t_c = [], []
        for q in qs:
            t = time.perf_counter()
            valid(q)
            t_f.append(time.perf_counter() - t)
            t = time.perf_counter()
            configuration_clearance(robot, scene, *q)
            t_c.append(time.perf_counter() - t)
        print(f"\n{name} ({robot.name}), {args.seeds} runs each; one query: FCL validity "
              f"{statistics.median(t_f) * 1e6:.0f} µs, exact clearance {statistics.median(t_c) * 1e6:.0f} µs "
              f"(verdicts agree on {agree} of {len(qs)} random configurations)")
        o_t, o_cycle, o_unsafe, g_t, g_cycle = [], [], 0, [], []
        for _ in range(args.seeds):                   # alternate: the same load on both
            t = time.perf_counter()
            q = bench_ompl.ompl_rrt_connect(robot, scene, RESOLUTION, valid=valid)
            check = verify_motion(robot, scene, q) if q is not None else None
            o_t.append(time.perf_counter() - t)
            if q is not None:
                o_unsafe += not check.safe
                o_cycle.append(time_parameterize(robot, q).cycle_time)
            t = time.perf_counter()
            g = plan(robot, grid_scene, safe=True)
            short = shortcut(robot, scene, g.joints) if g.reached else None
            g_t.append(time.perf_counter() - t)
            if short is not None:
                g_cycle.append(time_parameterize(robot, short.joints).cycle_time)
        print(f"  {'OMPL RRTConnect 0.1% (FCL) + verify_motion':46s} {spread(o_t)}  found {len(o_cycle)}/"
              f"{args.seeds}, unsafe {o_unsafe}, cycle {statistics.median(o_cycle) if o_cycle else float('nan'):.3f} s")
        print(f"  {'plan(safe) 2 cm + shortcut (certified)':46s} {spread(g_t)}  found {len(g_cycle)}/"
              f"{args.seeds}, unsafe 0, cycle {statistics.median(g_cycle) if g_cycle else float('nan'):.3f} s")
        if o_cycle and g_cycle:
            faster = statistics.median(g_t) < statistics.median(o_t)
            shorter = statistics.median(g_cycle) < statistics.median(o_cycle)
            print(f"  target: less time {'PASS' if faster else 'FAIL'} ({statistics.median(g_t) / statistics.median(o_t):.2f}x), "
                  f"shorter cycle {'PASS' if shorter else 'FAIL'} "
                  f"({statistics.median(g_cycle):.3f} s against {statistics.median(o_cycle):.3f} s)")
            results += [faster, shorter]
    print(f"\n{sum(results)} of {len(results)} targets met")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
