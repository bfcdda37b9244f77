"""Safe mode against the paper's mode, and the safe A* (a script, not a test): targets 1 and 4 of issue 23.

    python tests/benchmarks/bench_safe.py [--repeat 7] [--no-fine] [--no-astar] [--no-hugepages]

Prints, each comparison measured in this one process (paper and safe runs
alternate, so a burst of load on a shared machine hits both):

1. ``plan(robot, scene)`` and ``plan(robot, scene, safe=True)`` on the Cobra 600
   scene ``fig08_environment`` at 2 cm, 1 cm and 5 mm cells (frame offsets
   recomputed, as ``bench_planner.py`` does), with the **default memory limit**
   (a plan over it is refused, and the row says so): the median wall-clock time
   with its range, the ratio of the median CPU times (user + system) and of the
   user times alone (system time is the kernel's: page faults on fresh memory, which
   on the issue's host add 0.1-0.4 s to a safe 5 mm run: see below), and the
   tracemalloc peak of one more run of each.  Targets: safe at most 2x paper at every size; safe
   at 5 mm in < 300 MB and <= 2 s.
2. ``plan_metric(robot, scene, safe=True)`` (A*, 26 neighbours, Euclidean costs)
   on every bundled scene at 2 cm cells: median time and range.  Target: <= 1 s
   on every scene.

Each target is printed with its value and PASS / FAIL.

Below the first table the script prints the median system time of each mode at
each size and the machine's counters over each row's timed runs (the whole
machine's, so another process's count too): huge pages faulted in and compaction
stalls (``/proc/vmstat``) and, in a virtual machine that hands freed memory back
to its host, the MiB reported (``page_reporting``).  numpy advises huge pages on
every array of 4 MB or more, so where the kernel's THP mode is ``madvise`` a first
touch of such an array faults in 2 MB pages.  On the shared host of issue 23 (a
Firecracker virtual machine) no compaction stall was ever counted: the system
time is the faults themselves, and one costs there from 0.2 ms to 5 ms (a 76 MB
``np.full``: 0.2 s the first time in a process, 8 ms after, 40 ms in 4 KB pages),
most likely the virtual machine's price for memory its host has to back again: safe
5 mm plans run back to back took 0.07-0.09 s of system time each, and 0.26-0.31 s
each after a 4 s pause.  Safe mode, the larger of the two, pays most of it.

``--no-hugepages`` runs the same measurements with numpy's transparent-huge-page
advice off (``NUMPY_MADVISE_HUGEPAGE=0``, numpy's own switch, set before numpy is
imported): a diagnosis of the system time, not a setting of the library's.
"""
from __future__ import annotations

import os
import sys

if __name__ == "__main__" and "--no-hugepages" in sys.argv[1:]:
    os.environ["NUMPY_MADVISE_HUGEPAGE"] = "0"          # read once, when numpy is imported

import argparse
import dataclasses
import resource
import statistics
import time
import tracemalloc

from scara_lib import load_robot, load_scene, plan, plan_metric
from scara_lib.data import DATA_DIR


def _thp() -> str:
    """The kernel's transparent-huge-page modes (enabled, defrag), as the bracketed words of sysfs."""
    out = []
    for name in ("enabled", "defrag"):
        try:
            text = open(f"/sys/kernel/mm/transparent_hugepage/{name}").read()
            out.append(f"{name} {text[text.index('[') + 1:text.index(']')]}")
        except (OSError, ValueError):
            out.append(f"{name} unknown")
    return ", ".join(out)


_VMSTAT = ("thp_fault_alloc", "compact_stall")
_REPORTED = "/sys/module/page_reporting/parameters/reported_kib"


def _vmstat() -> dict | None:
    """The machine's counts of huge pages faulted in, of compaction stalls and (in a virtual
    machine that reports free memory to its host) of the KiB reported (None off Linux)."""
    try:
        with open("/proc/vmstat") as f:
            rows = dict(line.split()[:2] for line in f if line.split()[0] in _VMSTAT)
        out = {k: int(rows[k]) for k in _VMSTAT}
    except (OSError, KeyError, ValueError):
        return None
    try:
        with open(_REPORTED) as f:
            out["reported_kib"] = int(f.read())
    except (OSError, ValueError):
        pass
    return out


def timed(fn, repeat, vm=None):
    """(wall-clock seconds of each run, (user, system) CPU seconds of each run, the last result).

    With a dict ``vm``, the /proc/vmstat counters' increase during the runs is added to it."""
    wall, cpu, out = [], [], None
    for _ in range(repeat):
        v0 = _vmstat() if vm is not None else None
        t, c = time.perf_counter(), resource.getrusage(resource.RUSAGE_SELF)
        out = fn()
        wall.append(time.perf_counter() - t)
        e = resource.getrusage(resource.RUSAGE_SELF)
        cpu.append((e.ru_utime - c.ru_utime, e.ru_stime - c.ru_stime))
        v1 = _vmstat() if v0 is not None else None
        if v1 is not None:
            for k in v1.keys() & v0.keys():
                vm[k] = vm.get(k, 0) + v1[k] - v0[k]
    return wall, cpu, out


def peak_mb(fn) -> float:
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1] / 1e6
    finally:
        tracemalloc.stop()


def verdict(ok: bool) -> str:
    return "PASS" if ok else "FAIL"


def spread(v) -> str:
    return f"{statistics.median(v):6.3f} s ({min(v):.3f}-{max(v):.3f})"


def safe_vs_paper(repeat: int, fine: bool) -> list[bool]:
    robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    plan(robot, dataclasses.replace(scene, cell_size=0.04, c1=None, c2=None), safe=True)   # lambdify once
    print("1. safe mode against the paper's (Cobra 600, fig08_environment, default memory limit)")
    print(f"{'cells':>6} {'runs':>4} {'paper wall':>26} {'safe wall':>26} {'ratio':>6} {'CPU ratio':>9} {'user':>6} "
          f"{'paper MB':>9} {'safe MB':>8}  target")
    results, system = [], []
    for cs in (0.02, 0.01) + ((0.005,) if fine else ()):
        sc = dataclasses.replace(scene, cell_size=cs, c1=None, c2=None)
        n = repeat if cs >= 0.01 else max(1, min(repeat, 3))
        try:
            plan(robot, sc, safe=True)                                   # the first run, untimed
        except ValueError as exc:                                        # over the memory limit
            print(f"{cs * 100:5.1f}cm  safe mode refused: {exc}  FAIL")
            results.append(False)
            continue
        pw, pc, sw, sc_, pv, sv = [], [], [], [], {}, {}
        for _ in range(n):                                               # alternate: the same load on both
            w, c, _ = timed(lambda: plan(robot, sc), 1, pv)
            pw += w
            pc += c
            w, c, res = timed(lambda: plan(robot, sc, safe=True), 1, sv)
            sw += w
            sc_ += c
        system.append((cs, statistics.median(y for _, y in pc), statistics.median(y for _, y in sc_), pv, sv))
        ratio = statistics.median(sw) / statistics.median(pw)
        cpu_ratio = statistics.median(u + y for u, y in sc_) / statistics.median(u + y for u, y in pc)
        user_ratio = statistics.median(u for u, _ in sc_) / statistics.median(u for u, _ in pc)
        mp, ms = peak_mb(lambda: plan(robot, sc)), peak_mb(lambda: plan(robot, sc, safe=True))
        ok = ratio <= 2.0
        line = (f"{cs * 100:5.1f}cm {n:4d} {spread(pw):>26} {spread(sw):>26} {ratio:5.2f}x {cpu_ratio:8.2f}x {user_ratio:5.2f}x "
                f"{mp:9.1f} {ms:8.1f}  <= 2x {verdict(ok)}")
        if cs == 0.005:
            t5 = statistics.median(sw)
            ok_mem, ok_time = ms < 300, t5 <= 2.0
            line += f"; < 300 MB {verdict(ok_mem)}; <= 2 s {verdict(ok_time)}"
            results += [ok_mem, ok_time]
        results.append(ok)
        print(line + ("" if res.reached else "  (goal not reached!)"))
    print("system time (medians), and the machine's counters over each row's timed runs (/proc/vmstat):")
    for cs, p_sys, s_sys, pv, sv in system:
        line = f"{cs * 100:5.1f}cm  system paper {p_sys:.3f} s, safe {s_sys:.3f} s"
        if pv and sv:
            line += (f";  huge pages faulted in: paper {pv['thp_fault_alloc']}, safe {sv['thp_fault_alloc']}; "
                     f"compaction stalls {pv['compact_stall'] + sv['compact_stall']}")
            if "reported_kib" in pv and "reported_kib" in sv:       # reported later, by a kernel worker: the row's sum
                line += f"; freed memory reported to the VM's host {(pv['reported_kib'] + sv['reported_kib']) / 1024:.0f} MiB"
        print(line)
    return results


def safe_astar(repeat: int) -> list[bool]:
    print()
    print("4. safe A* (plan_metric, 26 neighbours, Euclidean costs) on every bundled scene at 2 cm cells")
    print(f"{'scene':>22} {'runs':>4} {'time':>26} {'expanded':>9}  target <= 1 s")
    results = []
    for path in sorted((DATA_DIR / "scenes").glob("*.json")):
        scene = load_scene(path)
        robot = load_robot(scene.robot)
        sc = dataclasses.replace(scene, cell_size=0.02, c1=None, c2=None)
        try:
            plan_metric(robot, sc, safe=True)                            # the first run, untimed
        except ValueError as exc:
            print(f"{scene.name:>22}  refused: {exc}")
            continue
        wall, _, res = timed(lambda: plan_metric(robot, sc, safe=True), repeat)
        ok = statistics.median(wall) <= 1.0
        results.append(ok)
        print(f"{scene.name:>22} {repeat:4d} {spread(wall):>26} {res.n_expanded:9d}  {verdict(ok)}"
              + ("" if res.reached else f"  (not reached: {res.reason_code})"))
    return results


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7, help="timed runs per row (3 at most at 5 mm)")
    ap.add_argument("--no-fine", action="store_true", help="skip the 5 mm row (about 0.6 GB and a few seconds)")
    ap.add_argument("--no-astar", action="store_true", help="skip the safe A* rows")
    ap.add_argument("--no-hugepages", action="store_true",
                    help="numpy's huge-page advice off (NUMPY_MADVISE_HUGEPAGE=0): a diagnosis of the system time")
    args = ap.parse_args(argv)
    if args.no_hugepages and os.environ.get("NUMPY_MADVISE_HUGEPAGE") != "0":
        ap.error("--no-hugepages works when the script is run, not imported (numpy reads the switch on import)")
    print(f"numpy's huge-page advice: {'off' if os.environ.get('NUMPY_MADVISE_HUGEPAGE') == '0' else 'on'}; "
          f"THP {_thp()}")
    results = safe_vs_paper(args.repeat, not args.no_fine)
    if not args.no_astar:
        results += safe_astar(max(1, min(args.repeat, 3)))
    print()
    print(f"{sum(results)} of {len(results)} targets met")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
