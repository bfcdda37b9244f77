"""Benchmark: configuration_clearance (the SCARA fast path) vs the general kernel.

Run:  python tests/benchmarks/bench_clearance.py  [--repeat 3] [--single 2000] [--batch 100000]

For every bundled scene (data/scenes/*.json, with the robot its ``robot`` field
names), seeded random configurations within the robot's joint limits:

- single calls: one configuration per call (Python floats, as the planners pass
  them), the median and the range over the configurations, in µs;
- batched: one call on ``--batch`` configurations, µs per configuration (the
  median of ``--repeat`` runs).

The old general path (``_configuration_clearance_general``, the oracle) is timed
in the same run on the same configurations, and the two are checked to return
the same values, links and boxes.  Issue 23, target 3: a single call <= 20 µs
(median), batched <= 2 µs per configuration.  A script, not a test: timings
depend on the machine (and its load).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from scara_lib import load_robot, load_scene
from scara_lib.collision.clearance import _configuration_clearance_general, configuration_clearance

SINGLE_TARGET_US = 20.0
BATCH_TARGET_US = 2.0


def configurations(robot, n, seed):
    """``n`` seeded random configurations within the robot's joint limits, (3, n)."""
    rng = np.random.default_rng(seed)
    return np.array([rng.uniform(*lim, n) for lim in (robot.theta1_limits, robot.theta2_limits, robot.d_limits)])


def single_times(fn, robot, scene, q):
    """Seconds of one call per configuration (columns of ``q``), Python floats in."""
    out = []
    for t1, t2, d in q.T.tolist():
        t0 = time.perf_counter()
        fn(robot, scene, t1, t2, d)
        out.append(time.perf_counter() - t0)
    return out


def pct(seconds, q):
    """The ``q``-th percentile of a list of seconds, in µs."""
    return float(np.percentile(seconds, q)) * 1e6


def batched_time(fn, robot, scene, q, repeat):
    times, res = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = fn(robot, scene, *q)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="batched runs per path (median), default 3")
    ap.add_argument("--single", type=int, default=2000, help="configurations for the single calls, default 2000")
    ap.add_argument("--single-general", type=int, default=200,
                    help="of these, for the (slow) general path, default 200")
    ap.add_argument("--batch", type=int, default=100_000, help="configurations of the batched call, default 100000")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    scenes = sorted(p.stem for p in (Path(__file__).resolve().parents[2] / "data" / "scenes").glob("*.json"))
    print(f"single: median [min, 90 %, max] µs over {args.single} configurations (general: {args.single_general}); "
          f"batched: µs/config, {args.batch} configurations, median of {args.repeat}")
    print(f"targets: single <= {SINGLE_TARGET_US:g} µs (median), batched <= {BATCH_TARGET_US:g} µs/config")
    print(f"{'scene':20s} {'boxes':>5s} | {'fast single':>29s} {'batch':>6s} | "
          f"{'general single':>31s} {'batch':>6s} |")
    ok = True
    for name in scenes:
        scene = load_scene(name)
        robot = load_robot(scene.robot)
        q1 = configurations(robot, args.single, args.seed)
        qb = configurations(robot, args.batch, args.seed + 1)
        configuration_clearance(robot, scene, *q1[:, 0])                      # warm up (lambdify, caches)
        _configuration_clearance_general(robot, scene, *q1[:, 0])
        fs = single_times(configuration_clearance, robot, scene, q1)
        gs = single_times(_configuration_clearance_general, robot, scene, q1[:, :args.single_general])
        fb, rf = batched_time(configuration_clearance, robot, scene, qb, args.repeat)
        gb, rg = batched_time(_configuration_clearance_general, robot, scene, qb, args.repeat)
        same = all(np.array_equal(a, b) for a, b in zip(rf, rg))
        f_med, g_med = statistics.median(fs) * 1e6, statistics.median(gs) * 1e6
        f_b, g_b = fb / args.batch * 1e6, gb / args.batch * 1e6
        pass_single, pass_batch = f_med <= SINGLE_TARGET_US, f_b <= BATCH_TARGET_US
        ok &= pass_single and pass_batch and same
        print(f"{name:20s} {len(scene.obstacles):5d} | {f_med:6.1f} [{min(fs) * 1e6:4.1f}, {pct(fs, 90):5.1f}, "
              f"{max(fs) * 1e6:6.1f}] {f_b:6.2f} | {g_med:6.0f} [{min(gs) * 1e6:5.0f}, {pct(gs, 90):5.0f}, "
              f"{max(gs) * 1e6:6.0f}] {g_b:6.2f} | "
              f"single {'PASS' if pass_single else 'FAIL'}, batch {'PASS' if pass_batch else 'FAIL'}"
              f"{'' if same else ', RESULTS DIFFER'}  (x{g_med / f_med:.0f}, x{g_b / f_b:.1f})")
    print("all targets met, results identical" if ok else "some target missed (or results differ)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
