"""Benchmark: sampling planners over the joints against OMPL and the dual grid (a script, not a test).

    python tests/benchmarks/bench_ompl.py [--seeds 5] [--scenes fig08_environment ...] [--out data/benchmarks/ompl.json]

On the bundled Cobra 600 scenes, over several seeds, each planner's row prints:
success rate, median planning time, median path length as joint travel
(Σ|Δθ1| rad, Σ|Δθ2| rad, Σ|Δd| m), the worst (smallest) clearance of the executed
motion after :func:`scara_lib.verify_motion`, the number of runs whose motion it
does not certify, and the median cycle time after :func:`scara_lib.time_parameterize`
(rest-to-rest at each waypoint, so fewer and longer motions are faster) and
waypoint count, both of the planner's raw path and after :func:`scara_lib.shortcut`
(``margin=0``; every row is shortcut the same way, so the cycle times compare
paths, not post-processing).  Planners:

- OMPL's RRTConnect over (θ1, θ2, d), validity from the exact configuration
  clearance, motions checked at 1 % and 0.1 % of the space's extent, then
  verify_motion (an OMPL path may collide between the states it checked: the
  ``unsafe`` column counts those);
- :func:`scara_lib.planners.sampling.plan_sampling`, ``rrt_connect`` and ``prm``
  (safe, every edge certified);
- the dual grid ``plan(safe=True)`` at 2 cm, then :func:`scara_lib.shortcut`
  (deterministic: the same path every run; it is run once per seed for the
  timing).  Its row's time includes the shortcut, and its travel, clearance and
  ``unsafe`` describe the shortcut path (``path_measured: "shortcut"`` in the JSON);
  the other rows' describe the planner's own path (``"raw"``) and their time does
  not include the shortcut (``shortcut_time_median_s`` gives it).

Times include the certification (verify_motion is not in them).  Without ompl
installed (``pip install -e ".[ompl]"``) its rows are skipped with a message.
OMPL seeds its random generator once per process (``ompl.util.RNG.setSeed``), so
its runs differ by order, not by a seed each.

With ``--out PATH`` the rows are also written as JSON (``data/benchmarks/ompl.json``)
with the machine, the load average before and after, the date and the versions,
in the style of ``tests/benchmarks/bench_scaling.py``.
"""
from __future__ import annotations

import argparse
import dataclasses
import datetime as _dt
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np

from scara_lib import load_robot, load_scene, plan, time_parameterize, verify_motion
from scara_lib.collision.clearance import configuration_clearance
from scara_lib.planners.result import goal_configurations
from scara_lib.planners.sampling import plan_sampling
from scara_lib.smoothing import joint_travel, shortcut

try:
    from ompl import base as ob, geometric as og, util as ou
except ImportError:                                   # the optional extra is not installed
    ob = None

ROOT = Path(__file__).resolve().parents[2]
COBRA_SCENES = ("fig08_environment", "fig14_path_a", "cobra600_elbow_ring")
OMPL_SEED = 1
OMPL_SECONDS = 20.0
#: the row labels, in order (the OMPL ones only with ompl installed)
OMPL_ROWS = ((0.01, "OMPL RRTConnect 1%"), (0.001, "OMPL RRTConnect 0.1%"))
SAMPLING_METHODS = ("rrt_connect", "prm")
GRID_ROW = "plan(safe) 2 cm + shortcut"


def exact_validity(robot, scene):
    """q -> bool: the exact configuration clearance is >= 0 (scara_lib's own geometry)."""
    return lambda q: bool(configuration_clearance(robot, scene, q[0], q[1], q[2]).clearance >= 0)


def ompl_rrt_connect(robot, scene, resolution, seconds=OMPL_SECONDS, valid=None):
    """OMPL's RRTConnect in the joint space; joints (N, 3) or None.

    ``valid(q) -> bool`` is the state validity (default :func:`exact_validity`; the
    target-5 benchmark passes an FCL checker); the start and goal configurations
    must pass it."""
    valid = exact_validity(robot, scene) if valid is None else valid
    space = ob.RealVectorStateSpace(3)
    bounds = ob.RealVectorBounds(3)
    for i, (lo, hi) in enumerate((robot.theta1_limits, robot.theta2_limits, robot.d_limits)):
        bounds.setLow(i, lo)
        bounds.setHigh(i, hi)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: valid((s[0], s[1], s[2])))
    si.setStateValidityCheckingResolution(resolution)
    si.setup()

    def state(q):
        s = space.allocState()
        for i in range(3):
            s[i] = float(q[i])
        return s

    pdef = ob.ProblemDefinition(si)
    pdef.addStartState(state(scene.start))
    goals = ob.GoalStates(si)
    goal_q, ok, _ = goal_configurations(robot, scene.goal)
    for q, v in zip(goal_q, ok):
        if v and valid(q):
            goals.addState(state(q))
    pdef.setGoal(goals)
    planner = og.RRTConnect(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    if str(planner.solve(seconds)) != "Exact solution":
        return None
    path = pdef.getSolutionPath()
    return np.array([[path.getState(k)[i] for i in range(3)] for k in range(path.getStateCount())])


def run_rows(robot, scene, seeds):
    """{row name: [(seconds, joints or None), ...]}, one entry per seed (per run for the grid)."""
    rows = {}
    if ob is not None:
        for res, label in OMPL_ROWS:
            out = []
            for _ in seeds:
                t = time.perf_counter()
                q = ompl_rrt_connect(robot, scene, res)
                out.append((time.perf_counter() - t, q))
            rows[label] = out
    for method in SAMPLING_METHODS:
        out = []
        for seed in seeds:
            t = time.perf_counter()
            r = plan_sampling(robot, scene, method=method, seed=seed, safe=True)
            out.append((time.perf_counter() - t, np.array(r.joints) if r.reached else None))
        rows[f"plan_sampling {method}"] = out
    out = []
    grid_scene = dataclasses.replace(scene, cell_size=0.02, c1=None, c2=None)
    for _ in seeds:                                   # deterministic: repeated for the timing only
        t = time.perf_counter()
        g = plan(robot, grid_scene, safe=True)
        q = np.array(shortcut(robot, scene, g.joints).joints) if g.reached else None
        out.append((time.perf_counter() - t, q, np.array(g.joints) if g.reached else None))
    rows[GRID_ROW] = out
    return rows


def summarize(robot, scene, scene_name, label, runs) -> dict:
    """One row of the JSON file: the numbers of one planner's runs on one scene."""
    times = [r[0] for r in runs]
    grid = label == GRID_ROW
    found = [r for r in runs if r[1] is not None]
    row = {"scene": scene_name, "planner": label, "seeds": len(runs), "successes": len(found),
           "time_median_s": round(statistics.median(times), 5), "time_min_s": round(min(times), 5),
           "time_max_s": round(max(times), 5), "path_measured": "shortcut" if grid else "raw",
           "joint_travel_median": None, "min_clearance_mm": None, "unsafe": 0,
           "cycle_time_raw_median_s": None, "cycle_time_shortcut_median_s": None,
           "waypoints_raw_median": None, "waypoints_shortcut_median": None,
           "shortcut_time_median_s": None, "min_clearance_shortcut_mm": None}
    if not found:
        return row
    measured = [r[1] for r in found]                 # the path the row describes
    raw = [r[2] for r in found] if grid else measured
    if grid:
        short, short_t = measured, None
    else:
        short, short_t = [], []
        for q in raw:
            t = time.perf_counter()
            short.append(np.array(shortcut(robot, scene, q).joints))
            short_t.append(time.perf_counter() - t)
    checks = [verify_motion(robot, scene, q) for q in measured]
    short_cl = [verify_motion(robot, scene, q).clearance for q in short]
    row.update(
        joint_travel_median=[round(float(v), 5) for v in np.median([joint_travel(q) for q in measured], axis=0)],
        min_clearance_mm=round(min(c.clearance for c in checks) * 1e3, 4),
        unsafe=sum(not c.safe for c in checks),
        cycle_time_raw_median_s=round(statistics.median(time_parameterize(robot, q).cycle_time for q in raw), 5),
        cycle_time_shortcut_median_s=round(statistics.median(time_parameterize(robot, q).cycle_time
                                                             for q in short), 5),
        waypoints_raw_median=float(statistics.median(len(q) for q in raw)),
        waypoints_shortcut_median=float(statistics.median(len(q) for q in short)),
        shortcut_time_median_s=None if short_t is None else round(statistics.median(short_t), 5),
        min_clearance_shortcut_mm=round(min(short_cl) * 1e3, 4))
    return row


def _load() -> list | None:
    """The 1, 5 and 15 minute load averages (None where the system does not give them)."""
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except OSError:
        return None


def _version(dist: str) -> str | None:
    try:
        return version(dist)
    except PackageNotFoundError:
        return None


def _machine() -> dict:
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                text=True, timeout=10).stdout.strip() or None
        # the library measured may hold changes not committed yet
        dirty = bool(subprocess.run(["git", "status", "--porcelain", "--", "scara_lib"], cwd=ROOT,
                                    capture_output=True, text=True, timeout=10).stdout.strip()) if commit else None
    except (OSError, subprocess.SubprocessError):
        commit = dirty = None
    return {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
            "cpu_count": os.cpu_count(), "python": platform.python_version(), "numpy": np.__version__,
            "ompl": _version("ompl") if ob is not None else None, "commit": commit,
            "library_uncommitted_changes": dirty}


def _cell(v, fmt):
    return "-" if v is None else format(v, fmt)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--scenes", nargs="*", default=list(COBRA_SCENES))
    ap.add_argument("--out", type=Path, default=None, help="also write the rows as JSON here (default: do not)")
    args = ap.parse_args(argv)
    seeds = list(range(args.seeds))
    if ob is None:
        print("ompl is not installed (pip install -e \".[ompl]\"): the OMPL rows are skipped")
    else:
        ou.setLogLevel(ou.LogLevel.LOG_ERROR)
        ou.RNG.setSeed(OMPL_SEED)
    started = _dt.datetime.now(_dt.timezone.utc)
    out = {"what": "OMPL RRTConnect against scara_lib's sampling planners and the safe dual grid + shortcut",
           "script": "tests/benchmarks/bench_ompl.py", "scenes": list(args.scenes), "n_seeds": args.seeds,
           "ompl_seed": OMPL_SEED if ob is not None else None, "ompl_time_limit_s": OMPL_SECONDS,
           "grid_cell_size": 0.02, "verify_tolerance": 5e-4, "shortcut_margin": 0.0,
           "date": started.strftime("%Y-%m-%d %H:%M UTC"), "machine": _machine(), "load_average_start": _load(),
           "columns": {
               "seeds": "runs (seeds 0..n-1; OMPL: runs in one seeded process; the grid: the same run repeated)",
               "successes": "runs that found a path",
               "time_*_s": "planning time over all runs (grid row: plan + shortcut)",
               "path_measured": "which path joint_travel_median, min_clearance_mm and unsafe describe",
               "joint_travel_median": "median [Σ|Δθ1| rad, Σ|Δθ2| rad, Σ|Δd| m] over successful runs",
               "min_clearance_mm": "smallest verify_motion clearance over successful runs (negative: collides)",
               "unsafe": "successful runs whose verify_motion is not safe",
               "cycle_time_*_median_s": "median time_parameterize cycle time, raw path / after shortcut",
               "waypoints_*_median": "median waypoint count, raw path / after shortcut",
               "shortcut_time_median_s": "median seconds of shortcut (None: inside time_*_s)",
               "min_clearance_shortcut_mm": "smallest verify_motion clearance of the shortcut paths"},
           "rows": []}
    m = out["machine"]
    print(f"{m['processor']}, {m['cpu_count']} cpus, Python {m['python']}, numpy {m['numpy']}, ompl {m['ompl']}; "
          f"load {out['load_average_start']}")
    head = (f"{'planner':28s} {'ok':>5s} {'time s':>8s} {'Σ|Δθ1|':>7s} {'Σ|Δθ2|':>7s} {'Σ|Δd|':>6s} "
            f"{'min cl mm':>9s} {'unsafe':>6s} {'cycle raw':>9s} {'cyc short':>9s} {'wp raw':>6s} {'wp sh':>5s}")
    for name in args.scenes:
        scene = load_scene(name)
        robot = load_robot(scene.robot)
        plan_sampling(robot, scene, max_samples=1)           # build the lambdified functions once
        print(f"\n{name} ({robot.name}), {len(seeds)} seeds")
        print(head, flush=True)
        for label, runs in run_rows(robot, scene, seeds).items():
            row = summarize(robot, scene, name, label, [r if len(r) == 3 else (*r, None) for r in runs])
            out["rows"].append(row)
            ok = f"{row['successes']:>2d}/{row['seeds']:<2d}"
            if not row["successes"]:
                print(f"{label:28s} {ok} {row['time_median_s']:8.3f}   (no path)", flush=True)
                continue
            tr = row["joint_travel_median"]
            print(f"{label:28s} {ok} {row['time_median_s']:8.3f} {tr[0]:7.3f} {tr[1]:7.3f} {tr[2]:6.3f} "
                  f"{row['min_clearance_mm']:9.2f} {row['unsafe']:>6d} {row['cycle_time_raw_median_s']:9.3f} "
                  f"{row['cycle_time_shortcut_median_s']:9.3f} {row['waypoints_raw_median']:6.0f} "
                  f"{row['waypoints_shortcut_median']:5.0f}", flush=True)
    print("\nok: paths found; time: median planning time; Σ|Δq|: median joint travel (rad, rad, m); "
          "min cl: the smallest verify_motion clearance over the runs (negative: collides); unsafe: runs whose "
          "executed motion verify_motion does not certify; cycle raw / short: median time_parameterize cycle "
          "time of the planner's path / after shortcut; wp raw / sh: median waypoints of the same. "
          f"The '{GRID_ROW}' row's travel and clearance are of its shortcut path.")
    out["finished"] = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    out["load_average_end"] = _load()
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(out, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
        print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
