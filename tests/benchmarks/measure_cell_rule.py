"""What the paper's cell rule guarantees and costs, measured: every bundled scene, four cell sizes, both modes.

    .venv/bin/python tests/benchmarks/measure_cell_rule.py            # prints the tables, writes the JSON
    .venv/bin/python tests/benchmarks/measure_cell_rule.py --random 40

For each bundled scene at 1, 1.5, 2 and 3 cm cells, planned with the paper's
rule (``plan``) and with the safe mode (``plan(safe=True)``, margin 0):

- reached or not, iterations, elbow switches;
- the **exact** clearance at the waypoints (the smallest of
  ``motion.waypoint_clearance``: what the rule promises to keep positive) and
  the certified clearance along the executed motion (``motion.clearance``),
  with where the worst point is (a move, or an elbow swing through θ2 = 0);
- what the rule costs: the states the safe mode's exact test allows but the
  paper's rule refuses (over-approximation by whole cells), and the converse.

Then seeded random scenes at 2 cm (fraction reached, fraction of paper paths
whose waypoints, moves or swings collide), and which of the paper's figures the
rule reproduces at which cell size: Fig. 14 (a) one path with solution 1 only,
(b) one with solution 2 only; Fig. 15 the same scene as ``paper_fig08`` with the
post moved, reached with exactly one elbow change where ``paper_fig08`` needs none.

Writes ``data/benchmarks/cell_rule.json`` (read by notebook 06).
"""
from __future__ import annotations

import argparse
import dataclasses
import datetime
import json
import sys
import time
from pathlib import Path

import numpy as np

from scara_lib import Box, Scene, load_robot, load_scene, plan
from scara_lib.collision import pose_free
from scara_lib.data import DATA_DIR
from scara_lib.grid import discretize

SIZES = (0.01, 0.015, 0.02, 0.03)
OUT = Path(__file__).resolve().parents[2] / "data" / "benchmarks" / "cell_rule.json"


def worst_kind(res) -> str:
    """Where the motion's worst point is: "waypoint", "move" or "swing" (an elbow change)."""
    w = res.motion.worst
    if w is None:
        return "none"
    if w.fraction in (0.0, 1.0):
        return "waypoint"
    return "swing" if res.elbows[w.segment] != res.elbows[w.segment + 1] else "move"


def row(res) -> dict:
    if not res.reached:
        return {"reached": False, "reason": res.reason_code.name if res.reason_code else ""}
    m = res.motion
    seg = np.asarray(m.segment_clearance)
    swing = np.flatnonzero(np.diff(res.elbows) != 0)
    return {"reached": True, "iterations": res.iterations, "switches": res.switches,
            "length_m": round(res.path_length, 4),
            "waypoint_clearance_mm": round(1e3 * float(np.min(m.waypoint_clearance)), 3),
            "motion_clearance_mm": round(1e3 * float(m.clearance), 3),
            "swing_clearance_mm": round(1e3 * float(seg[swing].min()), 3) if swing.size else None,
            "worst": worst_kind(res), "worst_where": m.worst.where if m.worst else "",
            "worst_link": m.worst.link if m.worst else "", "worst_obstacle": m.worst.obstacle if m.worst else ""}


def bundled(sizes=SIZES) -> dict:
    table = {}
    for path in sorted((DATA_DIR / "scenes").glob("*.json")):
        base = load_scene(path.stem)
        robot = load_robot(base.robot)
        for cs in sizes:
            sc = dataclasses.replace(base, cell_size=cs)
            t0 = time.perf_counter()
            p = plan(robot, sc)
            t1 = time.perf_counter()
            s = plan(robot, sc, safe=True)
            t2 = time.perf_counter()
            lost = int(np.count_nonzero(s.free & ~p.free))
            extra = int(np.count_nonzero(p.free & ~s.free))
            table[f"{path.stem}@{cs}"] = {"scene": path.stem, "cell_size": cs, "paper": row(p), "safe": row(s),
                                          "states_safe_not_paper": lost, "states_paper_not_safe": extra,
                                          "seconds": [round(t1 - t0, 3), round(t2 - t1, 3)]}
            print(f"  {path.stem:22s} {cs:5.3f}: paper {fmt(row(p))} | safe {fmt(row(s))} | lost {lost}",
                  flush=True)
    return table


def fmt(r: dict) -> str:
    if not r["reached"]:
        return f"{'not reached':>46s}"
    sw = "" if r["swing_clearance_mm"] is None else f", swing {r['swing_clearance_mm']:+7.2f}"
    return (f"{r['iterations']:4d} it, {r['switches']} sw, waypoints {r['waypoint_clearance_mm']:+7.2f}, "
            f"motion {r['motion_clearance_mm']:+7.2f} ({r['worst']}){sw}")


def random_scene(robot_name: str, seed: int, cell: float):
    """Boxes away from the base, a start the paper's rule allows, a goal the grid can reach."""
    robot = load_robot(robot_name)
    rng = np.random.default_rng(seed)
    reach = robot.a + robot.c
    base_r = robot.links["base"].radius
    boxes = []
    while len(boxes) < rng.integers(1, 5):
        centre = rng.uniform(-reach, reach, 2)
        if np.hypot(*centre) < base_r + 0.15:
            continue
        half = rng.uniform(0.03, 0.12, 2)
        top = rng.uniform(0.1, robot.b + 0.1)
        boxes.append(Box((*(centre - half), 0.0), (*(centre + half), top), name=f"box{len(boxes)}"))
    for _ in range(200):
        q = tuple(rng.uniform(*lim) for lim in (robot.theta1_limits, robot.theta2_limits, robot.d_limits))
        q_goal = tuple(rng.uniform(*lim) for lim in (robot.theta1_limits, robot.theta2_limits, robot.d_limits))
        scene = Scene(robot=robot_name, obstacles=tuple(boxes), cell_size=cell, start=q, goal=tuple(robot.fk(*q_goal)))
        try:
            ws = discretize(robot, scene)
        except ValueError:
            continue
        if pose_free(robot, ws, *q) and pose_free(robot, ws, *q_goal):
            return robot, scene
    raise RuntimeError(f"seed {seed}: no free start found")


def random_scenes(n: int, cell: float = 0.02) -> dict:
    counts = {"scenes": 0, "paper_reached": 0, "safe_reached": 0, "paper_waypoints_collide": 0,
              "paper_motion_collides": 0, "paper_worst_in_swing": 0, "paper_worst_in_move": 0,
              "safe_motion_collides": 0, "safe_not_paper": 0, "paper_not_safe": 0}
    for seed in range(n):
        robot, scene = random_scene(("cobra600", "paper_scara")[seed % 2], 1000 + seed, cell)
        p, s = plan(robot, scene), plan(robot, scene, safe=True)
        counts["scenes"] += 1
        counts["paper_reached"] += p.reached
        counts["safe_reached"] += s.reached
        counts["safe_not_paper"] += s.reached and not p.reached
        counts["paper_not_safe"] += p.reached and not s.reached
        if p.reached:
            counts["paper_waypoints_collide"] += bool(np.min(p.motion.waypoint_clearance) < 0)
            collide = p.motion.worst is not None and p.motion.worst.clearance < 0
            counts["paper_motion_collides"] += collide
            if collide:
                counts[f"paper_worst_in_{'swing' if worst_kind(p) == 'swing' else 'move'}"] += 1
        if s.reached:
            counts["safe_motion_collides"] += bool(s.motion.worst is not None and s.motion.worst.clearance < 0)
    return counts


def figures(table: dict) -> dict:
    """Which of the paper's figures the rule reproduces, per cell size (paper mode)."""
    out = {}
    for cs in SIZES:
        a, b = table[f"fig14_path_a@{cs}"]["paper"], table[f"fig14_path_b@{cs}"]["paper"]
        f15, f08 = table[f"fig15_elbow_change@{cs}"]["paper"], table[f"paper_fig08@{cs}"]["paper"]
        out[str(cs)] = {"fig14a": bool(a["reached"] and a["switches"] == 0),
                        "fig14b": bool(b["reached"] and b["switches"] == 0),
                        "fig15": bool(f15["reached"] and f15["switches"] == 1 and f08["reached"]
                                      and f08["switches"] == 0)}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--random", type=int, default=40, help="seeded random scenes at 2 cm (default 40)")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    print("bundled scenes (clearances in mm: exact at the waypoints, certified along the motion):")
    table = bundled()
    print(f"seeded random scenes at 2 cm ({args.random}):")
    rand = random_scenes(args.random)
    for k, v in rand.items():
        print(f"  {k:26s} {v}")
    figs = figures(table)
    print("the paper's figures, reproduced with its rule:")
    for cs, f in figs.items():
        print(f"  {float(cs) * 100:4.1f} cm: Fig. 14 (a) {f['fig14a']}, (b) {f['fig14b']}, Fig. 15 {f['fig15']}")
    data = {"script": "tests/benchmarks/measure_cell_rule.py",
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "bundled": table, "random_2cm": rand, "figures": figs}
    OUT.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {OUT.relative_to(Path.cwd()) if OUT.is_relative_to(Path.cwd()) else OUT} "
          f"in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
