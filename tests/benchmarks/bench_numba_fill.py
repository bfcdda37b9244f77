"""What a compiled fill would buy the library: the numbers behind target 2 of issue 23 (a script, not a test).

    python tests/benchmarks/bench_numba_fill.py [--repeat 7] [--no-fine] [--no-install]

The library's fills are numpy, level by level (:func:`scara_lib.search.bfs`), and
:mod:`bench_compiled_bfs` measures them against a queue BFS in C.  Target 2 asks
for 2x (2-D) and 3x (3-D) of that C code, and lets the library take a dependency
only if it earns its place.  The dependency that would meet it is numba; this
script measures what it would give and what it would cost, so the choice can be
made on figures:

- **cost**: numba's and llvmlite's size on disk, the time to import numba, the
  kernel's first call in a process (compiling it) and in a new process (loading
  it from numba's cache);
- **(a)** ``flood_fill`` on bench_compiled_bfs's 1000 x 1000 world as the library
  runs it, and with a numba queue BFS in place of its ``bfs`` kernel (the padding,
  the values and the walk back stay the library's numpy), against the C fill;
- **(b)** the dual fill of ``plan()`` (Cobra 600, fig08_environment, paper and
  safe mode, 2 cm, 1 cm, 5 mm): ``plan()``'s fill as it runs it, and the graph and
  flat layout plus the numba kernel, against the C BFS; and the fill's share of
  the whole ``plan()`` (its ``timings``), which bounds what any faster fill can
  save a user.

Each numba result is asserted equal to the library's (the step matrix and the path
in (a), every state's level in (b)) before it is timed; the runs alternate, in
this one process.  numba is the benchmark's yardstick, never the library's: when
it is not importable the script installs ``numba`` and ``llvmlite`` with pip into
the benchmark cache of bench_vs_ompl.py (``~/.cache/scara_lib-bench/py3.X``,
added to ``sys.path``; ``--no-install`` only says so and stops).  numba's compiled
kernels go to a temporary directory (``NUMBA_CACHE_DIR``), removed at the end.
"""
from __future__ import annotations

import argparse
import importlib
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_compiled_bfs as C  # noqa: E402
from _yardsticks import importable  # noqa: E402
from bench_floodfill import make_world  # noqa: E402

import scara_lib.floodfill as floodfill_module  # noqa: E402
from scara_lib.floodfill import flood_fill  # noqa: E402
from scara_lib.search import flat  # noqa: E402


def _flat_bfs(allowed, start, goal, steps, open_moves, has_open, linked, has_linked, dist, queue):
    """The C code's ``flat_bfs`` (bench_compiled_bfs.py) line by line, for numba: a FIFO queue over the
    flat states, the link to the other layer at the same level, the goal's level finished.
    Returns (goal level or -1, levels filled, states queued); ``queue[:tail]`` holds them level by level."""
    half = allowed.size // 2
    head, tail, reach, last = 0, 0, -1, 0
    dist[:] = -1
    dist[start] = 0
    queue[tail] = start
    tail += 1
    if goal[start]:
        reach = 0
    while head < tail and reach != 0:
        s = queue[head]
        head += 1
        d = dist[s]
        if reach >= 0 and d >= reach:
            break
        for j in range(steps.size):
            if has_open and not open_moves[j, s]:
                continue
            q = s + steps[j]
            if not allowed[q] or dist[q] >= 0:
                continue
            dist[q] = d + 1
            queue[tail] = q
            tail += 1
            last = d + 1
            if goal[q]:
                reach = d + 1
            if has_linked:
                p = q - half if q >= half else q
                if linked[p]:
                    o = q - half if q >= half else q + half
                    if allowed[o] and dist[o] < 0:
                        dist[o] = d + 1
                        queue[tail] = o
                        tail += 1
                        if goal[o]:
                            reach = d + 1
    return reach, (reach if reach >= 0 else last) + 1, tail


def yardstick(install: bool):
    """numba, importable (installed into the benchmark's cache if asked), or None."""
    return importlib.import_module("numba") if importable(("numba",), ("numba", "llvmlite"), install) else None


def _tiny_call(kernel):
    """One call of the kernel on a 100-state line (compiles it, or loads it from numba's cache)."""
    allowed = np.zeros(100, bool)
    allowed[1:99] = True
    goal = np.zeros(100, bool)
    goal[50] = True
    kernel(allowed, 1, goal, np.array([-1, 1], np.int64), np.zeros((1, 1), bool), False, np.zeros(1, bool), False,
           np.empty(100, np.int32), np.empty(100, np.int64))


def child() -> None:
    """In a new process: import numba, load the kernel from the cache the parent wrote, print both times."""
    t0 = time.perf_counter()
    numba = yardstick(False)
    t1 = time.perf_counter()
    kernel = numba.njit(cache=True)(_flat_bfs)
    _tiny_call(kernel)
    print(f"{t1 - t0:.6f} {time.perf_counter() - t1:.6f}")


def size_mb(*modules) -> float:
    """Megabytes on disk of the packages of ``modules`` (wherever they were imported from)."""
    return sum(p.stat().st_size for m in modules for p in Path(m.__file__).parent.rglob("*") if p.is_file()) / 1e6


def numba_flat(kernel, fg):
    """The numba BFS over a FlatGraph: (flat dist, goal level or None, levels filled)."""
    dist, queue = np.empty(fg.allowed.size, np.int32), np.empty(fg.allowed.size, np.int64)
    none2, none1 = np.zeros((1, 1), bool), np.zeros(1, bool)
    reach, n_levels, _ = kernel(fg.allowed, fg.start, fg.goal, np.asarray(fg.steps, np.int64),
                                none2 if fg.open_moves is None else fg.open_moves, fg.open_moves is not None,
                                none1 if fg.linked is None else fg.linked, fg.linked is not None, dist, queue)
    return dist, (None if reach < 0 else int(reach)), int(n_levels)


def numba_bfs(kernel):
    """A drop-in for the library's ``bfs`` (no ``linked``, no ``max_levels``: what flood_fill asks of it
    here), its sorted levels cut out of the queue."""
    def bfs(allowed, start, goal, steps, *, open_moves=None, linked=None, max_levels=None, dist=None):
        assert linked is None and max_levels is None
        dist = np.empty(allowed.size, np.int32) if dist is None else dist
        queue = np.empty(allowed.size, np.int64)
        reach, _, tail = kernel(allowed, start, goal, np.asarray(steps, np.int64),
                                np.zeros((1, 1), bool) if open_moves is None else open_moves, open_moves is not None,
                                np.zeros(1, bool), False, dist, queue)
        q = queue[:tail]
        levels = [np.sort(v) for v in np.split(q, np.flatnonzero(np.diff(dist[q])) + 1)]
        return levels, reach >= 0, False
    return bfs


def bench_2d(so, kernel, repeat) -> float:
    world = make_world((1000, 1000), 0.20)
    lib_bfs, fast_bfs = floodfill_module.bfs, numba_bfs(kernel)

    def with_numba():
        floodfill_module.bfs = fast_bfs
        try:
            return flood_fill(world)
        finally:
            floodfill_module.bfs = lib_bfs

    ref, got = flood_fill(world), with_numba()
    assert np.array_equal(ref.steps, got.steps) and np.array_equal(ref.path, got.path), "numba's fill differs"
    assert ref.iterations == got.iterations
    (t_lib, t_nb, t_c), _ = C.alternate([lambda: flood_fill(world), with_numba, lambda: C.c_world_fill(so, world)],
                                        repeat)
    print("(a) flood_fill, 1000 x 1000, 20 % obstacles, point robot, 4-connected")
    print(f"    library {C.ms(t_lib)}   with the numba kernel {C.ms(t_nb)}   C {C.ms(t_c)}")
    print(f"    library / C {C.verdict(t_lib[0] / t_c[0], 2)};   with numba / C {C.verdict(t_nb[0] / t_c[0], 2)}")
    return t_nb[0] / t_c[0]


def bench_3d(so, kernel, repeat, fine) -> float:
    print("(b) the dual fill of plan(), Cobra 600, fig08_environment")
    print(f"    {'mode':<6}{'cells':>6}  {'plan fill':>27}  {'graph + numba':>27}  {'C BFS':>27}  "
          f"{'fill / C':>8}  {'numba / C':>27}  fill's share of plan()")
    worst = 0.0
    for safe, cs, res, dg, lv in C.dual_fill_rows(fine):
        fg = lv.flat
        dist, reach, n_levels = numba_flat(kernel, fg)
        assert np.array_equal(dist, lv.flat_dist) and (reach, n_levels) == (lv.reached_at, lv.n_levels), \
            f"numba's levels differ ({'safe' if safe else 'paper'}, {cs})"
        fg8 = C.as_u8(fg)

        def with_numba():                             # what plan()'s fill would be: the graph, its layout, numba
            return numba_flat(kernel, flat(dg.graph()))

        (t_fill, t_nb, t_c), _ = C.alternate([lambda: C.plan_fill(dg), with_numba, lambda: C.c_flat_bfs(so, fg8)],
                                             repeat)
        share = res.timings["fill"] / sum(res.timings.values())
        r_nb = t_nb[0] / t_c[0]
        worst = max(worst, r_nb)
        print(f"    {'safe' if safe else 'paper':<6}{cs * 1e3:4.0f}mm  {C.ms(t_fill)}  {C.ms(t_nb)}  {C.ms(t_c)}  "
              f"{t_fill[0] / t_c[0]:7.2f}x  {C.verdict(r_nb, 3)}  {share:5.1%} of {sum(res.timings.values()):.3f} s")
        sys.stdout.flush()
        dg = lv = fg = fg8 = None                     # free the 5 mm arrays before the next row
    return worst


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--no-fine", action="store_true", help="skip the 5 mm rows (they need ~1 GB)")
    ap.add_argument("--no-install", action="store_true", help="do not install the yardstick")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        child()
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["NUMBA_CACHE_DIR"] = str(Path(tmp) / "numba")          # read when numba is imported
        numba = yardstick(not args.no_install)
        if numba is None:
            return 0
        import llvmlite
        kernel = numba.njit(cache=True)(_flat_bfs)
        t0 = time.perf_counter()
        _tiny_call(kernel)
        t_compile = time.perf_counter() - t0
        out = subprocess.run([sys.executable, __file__, "--child"], capture_output=True, text=True, check=True)
        t_import, t_load = (float(v) for v in out.stdout.split()[-2:])
        print(f"numba {numba.__version__} (llvmlite {llvmlite.__version__}): {size_mb(numba, llvmlite):.0f} MB "
              f"on disk in {Path(numba.__file__).parent.parent}")
        print(f"    in a new process (numpy and scara_lib imported already): import numba {t_import:.2f} s, the "
              f"kernel's first call {t_load:.2f} s (from numba's cache); compiling it took {t_compile:.2f} s")
        print()
        so = C.compile_bfs(Path(tmp))
        if so is None:
            return 0
        r2 = bench_2d(so, kernel, args.repeat)
        print()
        r3 = bench_3d(so, kernel, max(3, args.repeat // 2) if not args.no_fine else args.repeat, not args.no_fine)
    print()
    print(f"target 2 with a numba kernel: 2-D {C.verdict(r2, 2)}; 3-D, worst row {C.verdict(r3, 3)}")
    print("C: gcc -O2 (bench_compiled_bfs.py); medians [min-max] of the runs, alternating in this one process.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
