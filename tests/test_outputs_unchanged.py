"""The planners' outputs are the same before and after a speed-up.

``tests/reference/planner_outputs.json`` holds a digest of what every planner
returns on every bundled scene (the integers and booleans exactly, as SHA-256
of their bytes; the joints rounded to 1e-9 rad / m, then digested; the clearance to 1e-9 m),
written by the library *before* the performance work of issue 23 with

    python tests/test_outputs_unchanged.py --write

Each test recomputes one case and compares it field by field, so a faster
mask, fill or search that changed a single cell, edge or waypoint fails here
and names what changed.  Regenerate the file only for a change of results
that is meant (and say so in the commit).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from scara_lib import load_robot, load_scene, plan, plan_joint_space, plan_metric
from scara_lib.data import DATA_DIR
from scara_lib.planners.dual_grid import dual_grid

REFERENCE = Path(__file__).resolve().parent / "reference" / "planner_outputs.json"
SCENES = sorted(p.stem for p in (DATA_DIR / "scenes").glob("*.json"))

#: (label, planner, cell size or None for the scene's own, options)
CASES = [("paper", "plan", None, {}),
         ("safe", "plan", None, {"safe": True}),
         ("safe-margin", "plan", 0.03, {"safe": True, "margin": 0.01}),
         ("joint-safe", "plan_joint_space", None, {"safe": True}),
         ("astar", "plan_metric", 0.04, {}),
         ("astar-safe", "plan_metric", 0.05, {"safe": True})]
PLANNERS = {"plan": plan, "plan_joint_space": plan_joint_space, "plan_metric": plan_metric}


def sha(a) -> str:
    a = np.ascontiguousarray(a)
    if a.dtype.kind in "iu":
        a = a.astype(np.int64)                      # the same digest whatever the platform's int
    return hashlib.sha256(str(a.shape).encode() + a.tobytes()).hexdigest()[:16]


def digest(scene_name: str, label: str) -> dict:
    """What one planner returns on one scene, as JSON-able numbers and digests."""
    _, planner, cell, options = next(c for c in CASES if c[0] == label)
    scene = load_scene(scene_name)
    robot = load_robot(scene.robot)
    if cell is not None:
        scene = dataclasses.replace(scene, cell_size=cell, c1=None, c2=None)
    res = PLANNERS[planner](robot, scene, **options)
    out = {"reached": bool(res.reached), "reason_code": None if res.reason_code is None else res.reason_code.name,
           "iterations": None if res.iterations is None else int(res.iterations),
           "n_reached": int(res.n_reached), "n_expanded": int(res.n_expanded),
           "waypoints": sha(np.asarray(res.waypoints)), "elbows": sha(np.asarray(res.elbows)),
           # + 0.0: -0.0 and 0.0 are the same joint, not the same bytes
           "joints": sha(np.round(np.asarray(res.joints, dtype=float), 9) + 0.0),
           "clearance": None if not np.isfinite(res.clearance) else round(float(res.clearance), 9),
           "free": sha(res.free)}
    if planner == "plan":
        out["values"] = sha(res.values)
        out["cross"] = sha(res.cross)
        if options.get("safe"):
            dg = dual_grid(robot, scene, **options)
            out["edges"] = sha(dg.edges)
    elif planner == "plan_joint_space":
        out["dist"] = sha(res.dist)
    else:
        out["cost"] = None if not res.reached else round(float(res.cost), 9)
        out["expanded"] = sha(res.expanded)
    return out


def _reference() -> dict:
    if not REFERENCE.exists():
        pytest.fail(f"{REFERENCE} is missing: write it with `python {Path(__file__).name} --write`")
    return json.loads(REFERENCE.read_text(encoding="utf-8"))


@pytest.mark.parametrize("label", [c[0] for c in CASES])
@pytest.mark.parametrize("scene_name", SCENES)
def test_the_outputs_are_those_of_the_reference(scene_name, label):
    want = _reference()["cases"][f"{scene_name}/{label}"]
    got = digest(scene_name, label)
    changed = [k for k in sorted(set(want) | set(got)) if want.get(k) != got.get(k)]
    assert not changed, f"{scene_name}, {label}: {', '.join(changed)} changed"


def test_every_case_is_in_the_reference():
    cases = _reference()["cases"]
    assert sorted(cases) == sorted(f"{s}/{c[0]}" for s in SCENES for c in CASES)
    # the digests are of real outputs: some reached, some not, some paths with elbow changes
    assert any(v["reached"] for v in cases.values()) and not all(v["reached"] for v in cases.values())


def _write() -> None:
    cases = {}
    for s in SCENES:
        for c in CASES:
            cases[f"{s}/{c[0]}"] = digest(s, c[0])
            print(s, c[0], cases[f"{s}/{c[0]}"]["reached"], flush=True)
    REFERENCE.parent.mkdir(exist_ok=True)
    REFERENCE.write_text(json.dumps({"about": "digests of the planners' outputs (tests/test_outputs_unchanged.py)",
                                     "cases": cases}, indent=1, sort_keys=True) + "\n", encoding="utf-8")


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        raise SystemExit(f"usage: python {sys.argv[0]} --write")
    _write()
