"""data/benchmarks/ompl.json, written by tests/benchmarks/bench_ompl.py (run where ompl is installed).

No test here runs a planner or needs ompl: they read the stored file and check it is whole and
self-consistent — every planner row on every Cobra 600 scene, counts and medians that agree with
each other, the library's planners certified on every run — and that it matches the script that
writes it (its scenes and row labels).
"""
from __future__ import annotations

import importlib.util
import json
import math
from pathlib import Path

import pytest

from scara_lib.resources import data_dir

ROOT = Path(__file__).resolve().parent.parent
BENCH = ROOT / "tests" / "benchmarks" / "bench_ompl.py"
FILE = data_dir() / "benchmarks" / "ompl.json"
OMPL_ROWS = ("OMPL RRTConnect 1%", "OMPL RRTConnect 0.1%")
LIBRARY_ROWS = ("plan_sampling rrt_connect", "plan_sampling prm", "plan(safe) 2 cm + shortcut")
ROW_FIELDS = ("scene", "planner", "seeds", "successes", "time_median_s", "time_min_s", "time_max_s",
              "path_measured", "joint_travel_median", "min_clearance_mm", "unsafe", "cycle_time_raw_median_s",
              "cycle_time_shortcut_median_s", "waypoints_raw_median", "waypoints_shortcut_median",
              "shortcut_time_median_s", "min_clearance_shortcut_mm")


@pytest.fixture(scope="module")
def bench() -> dict:
    return json.loads(FILE.read_text(encoding="utf-8"))


def _cobra_scenes() -> list[str]:
    """The bundled scenes of the Cobra 600, read from data/scenes (not from the script)."""
    return sorted(p.stem for p in (data_dir() / "scenes").glob("*.json")
                  if json.loads(p.read_text(encoding="utf-8")).get("robot") == "cobra600")


def _script():
    spec = importlib.util.spec_from_file_location("bench_ompl", BENCH)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)                       # defines only; ompl is optional there
    return mod


def test_the_file_matches_the_script():
    mod = _script()
    assert sorted(mod.COBRA_SCENES) == _cobra_scenes()
    labels = [label for _, label in mod.OMPL_ROWS] + [f"plan_sampling {m}" for m in mod.SAMPLING_METHODS] \
        + [mod.GRID_ROW]
    assert labels == list(OMPL_ROWS + LIBRARY_ROWS)


def test_metadata(bench):
    for key in ("what", "script", "scenes", "n_seeds", "ompl_seed", "date", "finished", "machine",
                "load_average_start", "load_average_end", "columns", "rows"):
        assert key in bench, key
    assert bench["script"] == "tests/benchmarks/bench_ompl.py"
    machine = bench["machine"]
    for key in ("platform", "processor", "cpu_count", "python", "numpy", "ompl", "commit"):
        assert key in machine, key
    assert isinstance(machine["cpu_count"], int) and machine["cpu_count"] >= 1
    assert machine["ompl"], "the file was written without ompl: its OMPL rows are missing"
    for load in (bench["load_average_start"], bench["load_average_end"]):
        assert load is None or (len(load) == 3 and all(v >= 0 for v in load))
    assert bench["n_seeds"] >= 1
    assert set(bench["columns"]) >= {"seeds", "successes", "unsafe", "min_clearance_mm", "path_measured"}


def test_every_planner_at_every_cobra_scene(bench):
    assert sorted(bench["scenes"]) == _cobra_scenes()
    pairs = [(r["scene"], r["planner"]) for r in bench["rows"]]
    assert len(pairs) == len(set(pairs)), "a (scene, planner) row twice"
    assert sorted(pairs) == sorted((s, p) for s in _cobra_scenes() for p in OMPL_ROWS + LIBRARY_ROWS)
    for r in bench["rows"]:
        assert tuple(r) == ROW_FIELDS, (r["scene"], r["planner"])


def test_the_numbers_agree(bench):
    for r in bench["rows"]:
        where = (r["scene"], r["planner"])
        assert r["seeds"] == bench["n_seeds"], where
        assert 0 <= r["successes"] <= r["seeds"], where
        assert 0 < r["time_min_s"] <= r["time_median_s"] <= r["time_max_s"], where
        assert 0 <= r["unsafe"] <= r["successes"], where
        assert r["path_measured"] == ("shortcut" if r["planner"] == LIBRARY_ROWS[-1] else "raw"), where
        if not r["successes"]:
            assert r["min_clearance_mm"] is None and r["joint_travel_median"] is None, where
            continue
        assert len(r["joint_travel_median"]) == 3 and all(v >= 0 for v in r["joint_travel_median"]), where
        assert math.isfinite(r["min_clearance_mm"]), where
        # at least one run collides exactly when the worst certified clearance is negative
        assert (r["unsafe"] > 0) == (r["min_clearance_mm"] < 0), where
        assert 2 <= r["waypoints_shortcut_median"] <= r["waypoints_raw_median"], where
        # rest-to-rest at each waypoint: dropping waypoints never lengthens the cycle (the trapezoid
        # time is subadditive), so the shortcut path is at most as slow as the raw one
        assert 0 < r["cycle_time_shortcut_median_s"] <= r["cycle_time_raw_median_s"] + 1e-9, where
        if r["path_measured"] == "shortcut":
            assert r["min_clearance_shortcut_mm"] == r["min_clearance_mm"], where
            assert r["shortcut_time_median_s"] is None, where
        else:
            assert r["shortcut_time_median_s"] > 0, where


def test_the_library_planners_are_safe_on_every_run(bench):
    """plan_sampling(safe=True) and plan(safe=True) certify every edge: no run may be unsafe."""
    for r in bench["rows"]:
        if r["planner"] in LIBRARY_ROWS:
            where = (r["scene"], r["planner"])
            assert r["successes"] == r["seeds"], where       # these scenes are solvable: every run finds a path
            assert r["unsafe"] == 0 and r["min_clearance_mm"] >= 0, where
            assert r["min_clearance_shortcut_mm"] >= 0, where    # shortcut at margin 0 keeps it
