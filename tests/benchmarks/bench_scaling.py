"""How every planner scales with the cell size (a script, not a test; notebook 07 plots its output).

    python tests/benchmarks/bench_scaling.py [--out data/benchmarks/scaling.json] [--repeat 3]
                                             [--budget 120] [--sizes 0.03,0.025,...]
                                             [--planners "A* (26 neighbours),..."] [--merge] [--no-table]

The Cobra 600 scene ``fig08_environment`` (with the frame offsets c1, c2
recomputed for each cell size, as ``bench_planner.py`` does) is planned at
cell sizes from 3 cm down to 5 mm by each planner of notebook 07, the calls of
:data:`scara_lib.widgets.beyond.PLANNERS` (the same labels, the same options;
here with ``memory_limit=None``, since a 5 mm grid is over the default limit):

- the paper's dual grid, ``plan(robot, scene)``, and its safe mode, ``safe=True``;
- the joint-space grid, ``plan_joint_space`` (paper and safe mode; its default
  resolution follows the cell size, ``(s / (a + c), s / c, s)``: one joint step
  moves the end effector by at most about a cell);
- A* and Dijkstra over the dual grid (``plan_metric``, paper mode, 26 neighbours,
  Euclidean costs) and the safe A* with the 6 face moves (``connectivity=1``).

For each (planner, cell size) it records the wall-clock time and the CPU time
(``time.process_time``) of the whole plan (the medians of ``--repeat`` runs; one run
below 1 cm) and the seconds of each of its stages (``result.timings`` of the last
timed run), the peak memory the plan
allocates (``tracemalloc``, which numpy reports to; a separate run before the
timed ones, so that tracing does not slow them and they do not pay for the
first touch of a larger grid's memory), whether the goal was reached, the
states expanded (``result.n_expanded``: the states whose moves the search
generated, the same meaning for every planner) and reached
(``result.n_reached``), the moves and the path length.  A planner whose run
took longer than ``--budget`` seconds is not run at the finer sizes (recorded
as skipped).  The load average of the machine is recorded before and after: on a
shared machine the wall-clock time counts the waits for a CPU, the CPU time does not.
The table is printed and written as JSON with the machine and the date, for
notebook 07 to plot (``data/benchmarks/scaling.json``); re-run this script on
your machine to refresh it (2.5 minutes on the quiet 2-core machine that wrote it, several times
longer on a loaded one: tracing a pure-Python heap search with tracemalloc is
slow).  With ``--merge`` only the planners and sizes asked for are measured and
written into the existing file (the rest is kept).

It also measures the time and peak of every planner on the three scenes of
notebook 07's comparison table (``fig08_environment``, ``fig15_elbow_change``,
``cobra600_elbow_ring``) at their own cell size, stored under ``"table"``
(``--no-table`` skips it): the notebook prints its own times but reads the
memory from here, since a traced heap search takes a minute.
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
import tracemalloc
from pathlib import Path

import numpy as np

from scara_lib import load_robot, load_scene, plan, plan_joint_space, plan_metric
from scara_lib.widgets.beyond import PLANNERS as NOTEBOOK_PLANNERS

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_OUT = ROOT / "data" / "benchmarks" / "scaling.json"
SIZES = (0.03, 0.025, 0.02, 0.015, 0.01, 0.0075, 0.005)
SCENE = "fig08_environment"
TABLE_SCENES = ("fig08_environment", "fig15_elbow_change", "cobra600_elbow_ring")

#: name -> plan(robot, scene): the calls of notebook 07 (scara_lib.widgets.beyond.PLANNERS), without a memory limit
PLANNERS = {
    "paper dual grid": lambda r, s: plan(r, s, memory_limit=None),
    "safe dual grid": lambda r, s: plan(r, s, safe=True, memory_limit=None),
    "joint space (paper)": lambda r, s: plan_joint_space(r, s, memory_limit=None),
    "joint space (safe)": lambda r, s: plan_joint_space(r, s, safe=True, memory_limit=None),
    "A* (26 neighbours)": lambda r, s: plan_metric(r, s, memory_limit=None),
    "Dijkstra (26 neighbours)": lambda r, s: plan_metric(r, s, method="dijkstra", memory_limit=None),
    "A* safe (6 neighbours)": lambda r, s: plan_metric(r, s, safe=True, connectivity=1, memory_limit=None),
}
if list(PLANNERS) != list(NOTEBOOK_PLANNERS):
    raise SystemExit(f"bench_scaling: the planners {list(PLANNERS)} are not notebook 07's {list(NOTEBOOK_PLANNERS)}")


def _load() -> list | None:
    """The 1, 5 and 15 minute load averages (None where the system does not give them)."""
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except OSError:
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
            "commit": commit, "library_uncommitted_changes": dirty}


def measure(name, robot, scene, repeat):
    """(median wall-clock seconds, median CPU seconds, tracemalloc peak MB, the result of the last timed run)
    of one planner on one scene.

    The CPU time (``time.process_time``: this process's, all its threads) is the one to compare on a shared
    machine: the wall-clock time also counts the time the process waited for a CPU that others held."""
    fn = PLANNERS[name]
    # the traced run first, untimed: it also pays for the first touch of the memory a larger grid
    # needs, which on this course's virtual machines made a single 5 mm run of the paper's mode
    # 0.8 s instead of 0.3 s (page faults count as CPU time too)
    tracemalloc.start()
    try:
        fn(robot, scene)
        peak = tracemalloc.get_traced_memory()[1] / 1e6
    finally:
        tracemalloc.stop()
    times, cpu = [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        res = fn(robot, scene)
        times.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return statistics.median(times), statistics.median(cpu), peak, res


def _numbers(res) -> dict:
    """What a row records of a result besides its time and memory."""
    return {"reached": bool(res.reached), "n_expanded": int(res.n_expanded), "n_reached": int(res.n_reached),
            "iterations": res.iterations, "path_length_m": round(res.path_length, 5) if res.reached else None,
            "stages_s": {k: round(float(v), 5) for k, v in res.timings.items()}}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT, help="the JSON file to write")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs per point at 1 cm and coarser")
    ap.add_argument("--budget", type=float, default=120.0,
                    help="seconds: a planner slower than this is not run at finer sizes")
    ap.add_argument("--sizes", default=",".join(f"{s:g}" for s in SIZES), help="cell sizes, metres")
    ap.add_argument("--planners", default=",".join(PLANNERS), help="comma-separated planner names")
    ap.add_argument("--merge", action="store_true", help="update the existing --out file instead of replacing it")
    ap.add_argument("--no-table", action="store_true", help="skip the scenes of notebook 07's table")
    args = ap.parse_args(argv)
    sizes = sorted((float(v) for v in args.sizes.split(",") if v.strip()), reverse=True)
    names = [n.strip() for n in args.planners.split(",") if n.strip()]
    unknown = [n for n in names if n not in PLANNERS]
    if unknown:
        ap.error(f"unknown planners {unknown}; choose from {list(PLANNERS)}")
    base = load_scene(SCENE)
    robot = load_robot(base.robot)
    plan(robot, base)                                     # build the lambdified functions once
    started = _dt.datetime.now(_dt.timezone.utc)
    old = json.loads(args.out.read_text(encoding="utf-8")) if args.merge and args.out.exists() else None
    out = {"what": "time and tracemalloc peak of one full plan against the cell size",
           "script": "tests/benchmarks/bench_scaling.py", "scene": SCENE, "robot": base.robot,
           "n_expanded": "states whose moves the search generated (result.n_expanded)",
           "repeat": args.repeat, "budget_s": args.budget, "date": started.strftime("%Y-%m-%d %H:%M UTC"),
           "machine": _machine(), "load_average_start": _load(), "planners": {}}
    print(f"{SCENE} ({base.robot}); {out['machine']['processor']}, {out['machine']['cpu_count']} cpus, "
          f"Python {out['machine']['python']}, numpy {out['machine']['numpy']}")
    print(f"{'planner':>24} {'cell':>7} {'time s':>9} {'CPU s':>9} {'peak MB':>9} {'reached':>8} {'expanded':>10}")
    if old is not None:
        out["planners"] = old.get("planners", {})
        out["table"] = old.get("table", {})
        out["merged"] = old.get("merged", []) + [out["date"]]
        out["date"] = old.get("date", out["date"])
    for name in names:
        rows = {"cell_size": [], "time_s": [], "cpu_s": [], "peak_mb": [], "reached": [], "n_expanded": [],
                "n_reached": [], "iterations": [], "path_length_m": [], "stages_s": [], "skipped": []}
        if old is not None and name in out["planners"]:
            prev = out["planners"][name]
            for k in rows:
                if k != "skipped":
                    rows[k] = [v for v, cs in zip(prev.get(k, [None] * len(prev["cell_size"])), prev["cell_size"])
                               if cs not in sizes]
        too_slow = False
        for cs in sizes:
            if too_slow:
                rows["skipped"].append(cs)
                print(f"{name:>24} {cs * 1e3:5.1f}mm   skipped (slower than {args.budget:.0f} s at a coarser size)")
                continue
            sc = dataclasses.replace(base, cell_size=cs, c1=None, c2=None)
            t, cpu, peak, res = measure(name, robot, sc, args.repeat if cs >= 0.01 - 1e-12 else 1)
            for key, v in {"cell_size": cs, "time_s": round(t, 5), "cpu_s": round(cpu, 5), "peak_mb": round(peak, 2),
                           **_numbers(res)}.items():
                rows[key].append(v)
            print(f"{name:>24} {cs * 1e3:5.1f}mm {t:9.3f} {cpu:9.3f} {peak:9.1f} {str(res.reached):>8} "
                  f"{res.n_expanded:10d}", flush=True)
            too_slow = t > args.budget
        order = np.argsort(rows["cell_size"])[::-1]
        out["planners"][name] = {k: ([rows[k][i] for i in order] if k != "skipped" else rows[k]) for k in rows}
    if not args.no_table:
        table = out.setdefault("table", {})
        out["table_date"] = started.strftime("%Y-%m-%d %H:%M UTC")
        for scene_name in TABLE_SCENES:
            sc = load_scene(scene_name)
            rb = load_robot(sc.robot)
            for name in names:
                t, cpu, peak, res = measure(name, rb, sc, args.repeat)
                table.setdefault(scene_name, {})[name] = {"cell_size": sc.cell_size, "time_s": round(t, 5),
                                                          "cpu_s": round(cpu, 5), "peak_mb": round(peak, 2),
                                                          **_numbers(res)}
                print(f"{scene_name:>22} {name:>24} {t:9.3f} s {peak:9.1f} MB", flush=True)
    out["finished"] = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    out["load_average_end"] = _load()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
