"""Benchmark: the library's fills against a compiled BFS doing the same work (issue 23, target 2).

Run:  python tests/benchmarks/bench_compiled_bfs.py  [--repeat 7] [--no-fine]

The yardstick is a plain queue BFS written in C below, compiled with ``gcc -O2`` into a
temporary directory and loaded with ctypes; it lives in this script only (the library
stays numpy).  Each comparison checks that both compute the same thing before timing:

(a) ``scara_lib.flood_fill`` on a 1000 x 1000 world, 20 % random obstacles (the world
    maker of ``bench_floodfill.py``), a point robot, 4-connected.  The C code takes the
    same int64 matrix and does the same work: find the first -2 cell, the padded
    "markable" and "destination" masks, the BFS until the level that reaches a -3 cell
    is complete, then the walk back of Step 5 (the first move in the same order that
    lands one level lower).  Asserted equal: the step matrix (``res.steps``), the path
    and the iteration count.
(b) the dual fill of ``plan()`` (the paper's two matrices, Cobra 600 in the scene of
    Fig. 8) at 2 cm, 1 cm and 5 mm cells, paper mode and safe mode.  The C code runs over
    exactly the library's flat graph (``scara_lib.search.flat``: the free states, the
    six face moves with their ``open_moves`` masks, the elbow change ``linked`` joining
    the two matrices at the same cell), with the library's rule of finishing the level
    that reaches the goal.  Asserted equal: the level of every state.  Timed: the fill
    as ``plan()`` times it (``timings["fill"]``: the graph, its flat layout, the fill)
    and the bare ``bfs`` kernel on the flat arrays, each against the C BFS on the flat
    arrays.

Targets: (a) within 2x of the C BFS; (b) within 3x.  Medians (and min-max ranges) of
``--repeat`` runs in this one process, library and C alternating so that a load change
on the shared machine hits both.  A script, not a test: timings depend on the machine.
"""
from __future__ import annotations

import argparse
import ctypes
import dataclasses
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import types
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_floodfill import make_world  # noqa: E402

from scara_lib import load_robot, load_scene, plan  # noqa: E402
from scara_lib.floodfill import flood_fill, neighbour_offsets  # noqa: E402
from scara_lib.planners.dual_grid import dual_grid  # noqa: E402
from scara_lib.search import bfs, fill_levels  # noqa: E402

C_SOURCE = r"""
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* The library's fill on its flat graph: level by level (a FIFO queue visits the levels in
   order), the link to the other layer at the same level, and the level that reaches a goal
   finished before stopping.  dist (S) is written here (-1 unreached).  Returns the level
   of the goal (-1: not reached); *n_levels the number of levels filled. */
int64_t flat_bfs(int64_t S, const uint8_t *allowed, int64_t start, const uint8_t *goal,
                 int M, const int64_t *steps, const uint8_t *open_moves, const uint8_t *linked,
                 int32_t *dist, int64_t *n_levels)
{
    int64_t half = S / 2, head = 0, tail = 0, reach = -1, last = 0;
    int64_t *queue = (int64_t *)malloc(sizeof(int64_t) * (size_t)S);
    for (int64_t i = 0; i < S; i++) dist[i] = -1;
    dist[start] = 0;
    queue[tail++] = start;
    if (goal[start]) reach = 0;
    while (head < tail && reach != 0) {
        int64_t s = queue[head++];
        int32_t d = dist[s];
        if (reach >= 0 && d >= reach) break;
        for (int j = 0; j < M; j++) {
            if (open_moves && !open_moves[(int64_t)j * S + s]) continue;
            int64_t q = s + steps[j];
            if (!allowed[q] || dist[q] >= 0) continue;
            dist[q] = d + 1; queue[tail++] = q; last = d + 1;
            if (goal[q]) reach = d + 1;
            if (linked) {
                int64_t p = q >= half ? q - half : q;
                if (linked[p]) {
                    int64_t o = q >= half ? q - half : q + half;
                    if (allowed[o] && dist[o] < 0) {
                        dist[o] = d + 1; queue[tail++] = o;
                        if (goal[o]) reach = d + 1;
                    }
                }
            }
        }
    }
    free(queue);
    *n_levels = (reach >= 0 ? reach : last) + 1;
    return reach;
}

/* flood_fill of a point robot, 4-connected, on the paper's matrix (R x C, int64): the
   padded masks, the BFS above, the walk back.  steps_out (R x C int32) the step matrix,
   path (up to R*C rows of 2) the reference cells start first.  Returns the iterations
   (-1: not reached); *path_len the number of path rows. */
int64_t world_fill(const int64_t *world, int64_t R, int64_t C, int32_t *steps_out,
                   int64_t *path, int64_t *path_len)
{
    int64_t W = C + 2, S = (R + 2) * W, start = -1;
    uint8_t *allowed = (uint8_t *)calloc((size_t)S, 1), *goal = (uint8_t *)calloc((size_t)S, 1);
    int32_t *dist = (int32_t *)malloc(sizeof(int32_t) * (size_t)S);
    for (int64_t r = 0; r < R; r++)
        for (int64_t c = 0; c < C; c++) {
            int64_t v = world[r * C + c], p = (r + 1) * W + c + 1;
            allowed[p] = v != -1;
            goal[p] = v == -3;
            if (v == -2 && start < 0) start = p;
        }
    /* neighbour_offsets(2): (-1, 0), (0, -1), (0, 1), (1, 0) */
    int64_t steps[4] = {-W, -1, 1, W}, n_levels;
    int64_t reach = flat_bfs(S, allowed, start, goal, 4, steps, NULL, NULL, dist, &n_levels);
    *path_len = 0;
    if (reach >= 0) {
        int64_t end = -1;
        for (int64_t p = 0; p < S; p++)           /* the first (row-major) goal state of the last level */
            if (goal[p] && dist[p] == reach) { end = p; break; }
        int64_t state = end, n = reach + 1;
        path[2 * reach] = state / W - 1; path[2 * reach + 1] = state % W - 1;
        for (int64_t v = reach - 1; v >= 0; v--) {
            for (int j = 0; j < 4; j++)
                if (dist[state + steps[j]] == v) { state += steps[j]; break; }
            path[2 * v] = state / W - 1; path[2 * v + 1] = state % W - 1;
        }
        *path_len = n;
    }
    for (int64_t r = 0; r < R; r++)
        memcpy(steps_out + r * C, dist + (r + 1) * W + 1, sizeof(int32_t) * (size_t)C);
    free(allowed); free(goal); free(dist);
    return reach;
}
"""


# ------------------------------------------------------------------------ the compiled yardstick
def compile_bfs(tmp: Path):
    """The C BFS as a ctypes library, or None (with the reason printed) without gcc."""
    gcc = shutil.which("gcc")
    if gcc is None:
        print("SKIP: no C compiler (gcc) on PATH: the compiled yardstick cannot be built")
        return None
    src, lib = tmp / "bfs.c", tmp / "libbfs.so"
    src.write_text(C_SOURCE)
    out = subprocess.run([gcc, "-O2", "-shared", "-fPIC", str(src), "-o", str(lib)], capture_output=True, text=True)
    if out.returncode != 0:
        print(f"SKIP: gcc -O2 failed:\n{out.stderr}")
        return None
    so = ctypes.CDLL(str(lib))
    ptr = np.ctypeslib.ndpointer
    so.flat_bfs.restype = ctypes.c_int64
    so.flat_bfs.argtypes = [ctypes.c_int64, ptr(np.uint8, flags="C"), ctypes.c_int64, ptr(np.uint8, flags="C"),
                            ctypes.c_int, ptr(np.int64, flags="C"), ctypes.c_void_p, ctypes.c_void_p,
                            ptr(np.int32, flags="C"), ctypes.POINTER(ctypes.c_int64)]
    so.world_fill.restype = ctypes.c_int64
    so.world_fill.argtypes = [ptr(np.int64, flags="C"), ctypes.c_int64, ctypes.c_int64, ptr(np.int32, flags="C"),
                              ptr(np.int64, flags="C"), ctypes.POINTER(ctypes.c_int64)]
    return so


def c_world_fill(so, world):
    """The C flood fill of a point robot: (steps matrix, path, iterations or None)."""
    R, C = world.shape
    steps = np.empty((R, C), dtype=np.int32)
    path = np.empty((R * C, 2), dtype=np.int64)
    n = ctypes.c_int64()
    reach = so.world_fill(world, R, C, steps, path, ctypes.byref(n))
    return steps, path[:n.value], (None if reach < 0 else int(reach))


def c_flat_bfs(so, fg):
    """The C BFS over a FlatGraph: (flat dist, goal level or None, levels filled)."""
    S = fg.allowed.size
    dist = np.empty(S, dtype=np.int32)
    n = ctypes.c_int64()
    keep = [np.ascontiguousarray(a, dtype=np.uint8) if a is not None else None
            for a in (fg.allowed, fg.goal, fg.open_moves, fg.linked)]
    allowed, goal, open_moves, linked = (a.view(np.uint8) if a is not None else None for a in keep)
    reach = so.flat_bfs(S, allowed, fg.start, goal, len(fg.steps), np.ascontiguousarray(fg.steps, dtype=np.int64),
                        None if open_moves is None else open_moves.ctypes.data,
                        None if linked is None else linked.ctypes.data, dist, ctypes.byref(n))
    return dist, (None if reach < 0 else int(reach)), int(n.value)


def as_u8(fg):
    """The FlatGraph's masks as contiguous uint8 (a bool array's bytes, no copy where possible), with its
    start and steps: what :func:`c_flat_bfs` reads (the goal mask formed once, here, not in the timed C run)."""
    conv = {name: (None if getattr(fg, name) is None else np.ascontiguousarray(getattr(fg, name)).view(np.uint8))
            for name in ("allowed", "goal", "open_moves", "linked")}
    return types.SimpleNamespace(start=fg.start, steps=fg.steps, **conv)


# ------------------------------------------------------------------------------------- timing
def alternate(fns, repeat):
    """Run each of ``fns`` in turn, ``repeat`` rounds; per function (median, min, max) seconds and last output."""
    times = [[] for _ in fns]
    outs = [None] * len(fns)
    for _ in range(repeat):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            outs[i] = fn()
            times[i].append(time.perf_counter() - t0)
    return [(statistics.median(t), min(t), max(t)) for t in times], outs


def ms(stat):
    med, lo, hi = stat
    return f"{med * 1e3:8.2f} ms [{lo * 1e3:.2f}-{hi * 1e3:.2f}]"


def verdict(ratio, target):
    return f"{ratio:5.2f}x (target <= {target:g}x) " + ("PASS" if ratio <= target else "FAIL")


def plan_fill(dg):
    """The fill exactly as :func:`plan` times it (``timings["fill"]``): the graph, fill_levels, n_expanded."""
    graph = dg.graph()
    lv = fill_levels(graph)
    n_expanded = lv.n_reached - (int(np.count_nonzero(lv.dist == lv.n_levels - 1)) if lv.n_levels > 1 else 0)
    return lv, n_expanded


# ---------------------------------------------------------------------------------------- (a)
def bench_2d(so, repeat):
    world = make_world((1000, 1000), 0.20)
    res = flood_fill(world)                               # warm up, and the reference output
    c_steps, c_path, c_iter = c_world_fill(so, world)
    assert np.array_equal(c_steps, res.steps), "the C step matrix differs from flood_fill's"
    assert c_iter == res.iterations and np.array_equal(c_path, res.path), "the C path differs"
    assert np.array_equal(neighbour_offsets(2), [[-1, 0], [0, -1], [0, 1], [1, 0]])   # the C move order
    (t_lib, t_c), _ = alternate([lambda: flood_fill(world), lambda: c_world_fill(so, world)], repeat)
    ratio = t_lib[0] / t_c[0]
    print("(a) flood_fill, 1000 x 1000, 20 % obstacles, point robot, 4-connected "
          f"({res.iterations} iterations, {res.n_reached} cells reached)")
    print(f"    library {ms(t_lib)}   C {ms(t_c)}   ratio {verdict(ratio, 2)}")
    return ratio


# ---------------------------------------------------------------------------------------- (b)
def dual_fill_rows(fine):
    """The rows of (b): ``(safe, cell size, plan()'s result, its dual grid, plan_fill's Levels)`` for
    paper and safe mode at 2 cm, 1 cm (and 5 mm), after checking that plan_fill is plan()'s fill."""
    robot, scene = load_robot("cobra600"), load_scene("fig08_environment")
    plan(robot, scene)                                    # build the lambdified functions once
    for safe in (False, True):
        for cs in (0.02, 0.01) + ((0.005,) if fine else ()):
            sc = dataclasses.replace(scene, cell_size=cs, c1=None, c2=None)
            res = plan(robot, sc, safe=safe, memory_limit=None)
            dg = dual_grid(robot, sc, safe=safe, memory_limit=None)
            lv, _ = plan_fill(dg)
            assert np.array_equal(lv.dist[res.values > 0], res.values[res.values > 0]), "plan_fill is not plan's fill"
            yield safe, cs, res, dg, lv
            dg = lv = None                                # free the 5 mm arrays before the next row


def bench_3d(so, repeat, fine):
    print("(b) the dual fill of plan(), Cobra 600, fig08_environment")
    print(f"    {'mode':<6}{'cells':>7} {'states':>10} {'levels':>6}  {'plan fill':>28}  {'bfs kernel':>28}  "
          f"{'C BFS':>28}  fill / C, bfs / C")
    worst = 0.0
    for safe, cs, res, dg, lv in dual_fill_rows(fine):
        fg = lv.flat
        fg8 = as_u8(fg)
        c_dist, c_reach, c_levels = c_flat_bfs(so, fg8)
        assert np.array_equal(c_dist, lv.flat_dist), f"C levels differ ({'safe' if safe else 'paper'}, {cs})"
        assert (c_reach, c_levels) == (lv.reached_at, lv.n_levels)

        def kernel():
            d = np.full(fg.allowed.size, -1, dtype=np.int32)
            return bfs(fg.allowed, fg.start, fg.goal_states, fg.steps, open_moves=fg.open_moves, linked=fg.linked,
                       dist=d)

        (t_fill, t_bfs, t_c), _ = alternate([lambda: plan_fill(dg), kernel, lambda: c_flat_bfs(so, fg8)], repeat)
        r_fill, r_bfs = t_fill[0] / t_c[0], t_bfs[0] / t_c[0]
        worst = max(worst, r_fill)
        print(f"    {'safe' if safe else 'paper':<6}{cs * 1e3:5.0f}mm {fg.allowed.size:>10} {lv.n_levels:>6}  "
              f"{ms(t_fill)}  {ms(t_bfs)}  {ms(t_c)}  {verdict(r_fill, 3)}, {r_bfs:.2f}x   "
              f"(plan() timed {res.timings['fill'] * 1e3:.1f} ms)")
        sys.stdout.flush()
        dg = lv = fg = fg8 = None                          # free the 5 mm arrays before the next row
    return worst


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--no-fine", action="store_true", help="skip the 5 mm rows (they need ~1 GB)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        so = compile_bfs(Path(tmp))
        if so is None:
            return
        r2 = bench_2d(so, args.repeat)
        print()
        r3 = bench_3d(so, max(3, args.repeat // 2) if not args.no_fine else args.repeat, not args.no_fine)
    print()
    print(f"target 2 (issue 23): 2-D fill within 2x of the C BFS: {verdict(r2, 2)}")
    print(f"                     3-D dual fill within 3x (worst row, plan's fill): {verdict(r3, 3)}")
    print("\nC: gcc -O2, a FIFO queue over the same flat padded layout; medians [min-max] of the runs.")


if __name__ == "__main__":
    main()
