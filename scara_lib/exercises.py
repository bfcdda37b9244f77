"""Self-checks for the exercises at the end of notebooks 01-05.

Every ``check_...`` function runs a student's function on fixed and seeded random
cases, compares each answer with the library (the reference), prints a short report
and returns a :class:`CheckReport`:

* how many cases passed;
* for the first failing case: its input, the expected answer and the student's
  answer (and, for paths, a small drawing of both);
* an exception raised inside the student's code is caught and shown with the line
  of the student's code where it happened; ``NotImplementedError`` (the stub of the
  student release) gives a friendly "not implemented yet".

A wrong answer is reported, never raised.  Paths that are not unique are checked by
their properties (right ends, unit steps, values one apart, shortest length, fewest
elbow switches), not by equality with the library's path.  Reports are deterministic
(fixed formats, seeded cases, no addresses, no timings), so they can be stored in
the notebooks and compared by nbval.

Checkers per notebook
---------------------
01  :func:`check_neighbours`, :func:`check_iteration_counts`, :func:`check_backtrack`,
    :func:`check_fill`
02  :func:`check_footprint`, :func:`check_markable`, :func:`check_footprint_fill`
03  :func:`check_arrival_solution`, :func:`check_T2`, :func:`check_ik_branch`
04  :func:`check_cell_to_point`, :func:`check_point_to_cell`
05  :func:`check_crossover_band`, :func:`check_elbow_goal`, :func:`check_fewest_switches`

Examples
--------
>>> from scara_lib.exercises import check_neighbours
>>> def neighbours(cell, shape, connectivity=1):
...     raise NotImplementedError()
>>> report = check_neighbours(neighbours)
check_neighbours: neighbours is not implemented yet (0 of 14 cases checked).
  Replace `raise NotImplementedError()` with your code, run that cell, then run the check again.
>>> report.ok, report.status
(False, 'not implemented')
"""
from __future__ import annotations

import math
import re
import sysconfig
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .floodfill import DESTINATION, OBSTACLE, ROBOT, flood_fill, markable_mask
from .kinematics import IKReason, solution_of

__all__ = [
    "CheckReport",
    "check_neighbours", "check_iteration_counts", "check_backtrack", "check_fill",
    "check_footprint", "check_markable", "check_footprint_fill",
    "check_arrival_solution", "check_T2", "check_ik_branch",
    "check_cell_to_point", "check_point_to_cell",
    "check_crossover_band", "check_elbow_goal", "check_fewest_switches",
    "example_world", "example_switch_problem",
]


# =============================================================================== report
@dataclass(frozen=True)
class CheckReport:
    """The outcome of one self-check.

    Attributes
    ----------
    name : str
        The checker, e.g. ``"check_backtrack"``.
    n_passed, n_cases : int
    first_failure : str or None
        The text describing the first failing case (None when all passed or when
        nothing was implemented).
    status : str
        ``"passed"``, ``"failed"`` or ``"not implemented"``.
    text : str
        The whole printed report.
    """

    name: str
    n_passed: int
    n_cases: int
    first_failure: str | None
    status: str
    text: str = ""

    @property
    def ok(self) -> bool:
        """True when every case passed."""
        return self.status == "passed" and self.n_passed == self.n_cases

    def __str__(self) -> str:
        return self.text

    def _ipython_display_(self):
        """The report is printed by the checker; show nothing more in a notebook."""


class _Case:
    """One case: the arguments, how to show them, and how to judge an answer.

    ``verify(answer)`` returns None for a right answer or a sentence saying what is
    wrong; it may raise ``_BadAnswer`` for an answer of the wrong kind.
    """

    def __init__(self, label: str, args: tuple, inputs: list[tuple[str, str]], expected: str,
                 verify: Callable[[Any], str | None], show: Callable[[Any], str] = repr,
                 draw: Callable[[Any], None] | None = None):
        self.label, self.args, self.inputs = label, args, inputs
        self.expected, self.verify, self.show, self.draw = expected, verify, show, draw


class _BadAnswer(Exception):
    """The answer has the wrong type or shape (a message for the student)."""


_LIB_DIR = Path(__file__).resolve().parent
_OTHER_LIBS = {Path(p).resolve() for k in ("stdlib", "platstdlib", "purelib", "platlib")
               if (p := sysconfig.get_paths().get(k))}


def _is_library_file(filename: str) -> bool:
    """Frames in scara_lib, the standard library or installed packages are not the student's."""
    if filename.startswith("<") and "ipython-input" not in filename:
        return True  # <frozen ...>, <string> from library code
    try:
        p = Path(filename).resolve()
    except (OSError, ValueError):
        return False
    for lib in (_LIB_DIR, *_OTHER_LIBS):
        if p == lib or lib in p.parents:
            return True
    return False


def _where(filename: str) -> str:
    if re.search(r"ipykernel_\d+|ipython-input-", filename):
        return "a notebook cell"
    return f'file "{Path(filename).name}"'


def _describe_exception(exc: BaseException) -> str:
    """``IndexError: ...`` and the last line of the student's code that was running."""
    msg = str(exc)
    head = f"{type(exc).__name__}: {msg}" if msg else type(exc).__name__
    frames = traceback.extract_tb(exc.__traceback__)
    mine = [f for f in frames if not _is_library_file(f.filename)]
    frame = mine[-1] if mine else None
    if frame is None:
        return f"your code raised {head}"
    line = (frame.line or "").strip()
    return (f"your code raised {head}\n"
            f"    in {_where(frame.filename)}, line {frame.lineno}, in {frame.name}:\n"
            f"        {line}")


def _indent(text: str, n: int) -> str:
    pad = " " * n
    return "\n".join(pad + ln if ln else ln for ln in text.splitlines())


def _block(label: str, text: str, n: int = 2) -> str:
    """``label: text`` on one line, or the label and the text indented below it."""
    if "\n" in text:
        return " " * n + f"{label}:\n" + _indent(text, n + 4)
    return " " * n + f"{label}: {text}"


def _copy_args(args: tuple) -> tuple:
    return tuple(a.copy() if isinstance(a, np.ndarray) else a for a in args)


def _fn_name(fn) -> str:
    return getattr(fn, "__name__", type(fn).__name__)


def _run(name: str, student, cases: list[_Case], *, call: Callable | None = None,
         draw: bool = True) -> CheckReport:
    """Run ``student`` on every case, print the report and return it."""
    call = call or (lambda fn, args: fn(*args))
    fname = _fn_name(student)
    n = len(cases)
    n_passed, failure, fail_case, fail_answer = 0, None, None, None
    for i, case in enumerate(cases, start=1):
        answer, problem, have_answer = None, None, False
        try:
            answer = call(student, _copy_args(case.args))
            have_answer = True
        except _BadAnswer as exc:
            problem = str(exc)
        except NotImplementedError:
            text = (f"{name}: {fname} is not implemented yet (0 of {n} cases checked).\n"
                    "  Replace `raise NotImplementedError()` with your code, run that cell, "
                    "then run the check again.")
            print(text)
            return CheckReport(name, 0, n, None, "not implemented", text)
        except Exception as exc:  # the student's code failed: report, do not raise
            problem = _describe_exception(exc)
        if have_answer:
            try:
                problem = case.verify(answer)
            except _BadAnswer as exc:
                problem = str(exc)
            except Exception as exc:
                problem = f"your answer could not be checked ({type(exc).__name__}: {exc})"
        if problem is None:
            n_passed += 1
            continue
        if failure is None:
            lines = [f"First failing case: case {i} of {n}, {case.label}"]
            lines += [_block(k, v) for k, v in case.inputs]
            lines.append(_block("expected", case.expected))
            if have_answer:
                try:
                    shown = case.show(answer)
                except Exception:
                    shown = repr(answer)
                lines.append(_block("your answer", shown))
            lines.append(_block("problem", problem))
            failure, fail_case, fail_answer = "\n".join(lines), case, (answer if have_answer else None)
    if failure is None:
        text = f"{name}: all {n} cases passed. Well done!" if n > 1 else f"{name}: the case passed. Well done!"
        status = "passed"
    else:
        text = f"{name}: {n_passed} of {n} cases passed.\n{failure}"
        status = "failed"
    print(text)
    if failure is not None and draw and fail_case.draw is not None:
        try:
            fail_case.draw(fail_answer)
        except Exception:
            pass  # a drawing is a bonus; never let it hide the report
    return CheckReport(name, n_passed, n, failure, status, text)


# ============================================================================ formatting
def _fmt_cell(cell) -> str:
    return "(" + ", ".join(str(int(v)) for v in cell) + ")"


def _fmt_cells(cells, limit: int = 12) -> str:
    cells = list(cells)
    shown = ", ".join(_fmt_cell(c) for c in cells[:limit])
    more = f", ... ({len(cells)} cells)" if len(cells) > limit else ""
    return "[" + shown + more + "]"


def _fmt_matrix(a) -> str:
    a = np.asarray(a)
    if a.ndim == 3:
        return "\n".join(f"layer h = {h}:\n" + _fmt_matrix(a[..., h]) for h in range(a.shape[2]))
    return np.array2string(a, separator=" ", max_line_width=200, threshold=10**6)


def _fmt_num(v) -> str:
    return f"{float(v):+.6f}"


def _as_cells(answer, ndim: int, what: str = "path") -> list[tuple]:
    """A list of integer cells from a list of tuples/lists or an (N, ndim) array."""
    try:
        arr = np.asarray(answer)
    except Exception:
        raise _BadAnswer(f"your {what} is not a list of cells") from None
    if arr.ndim == 1 and arr.size == 0:
        return []
    if arr.ndim != 2 or arr.shape[1] != ndim:
        raise _BadAnswer(f"your {what} should be a list of cells of {ndim} integers each "
                         f"(got an array of shape {arr.shape})")
    if not np.issubdtype(arr.dtype, np.number) or not np.all(np.equal(np.mod(arr, 1), 0)):
        raise _BadAnswer(f"your {what} should hold integer cell indices")
    return [tuple(int(v) for v in row) for row in arr]


def _inside(cell, shape) -> bool:
    return all(0 <= v < n for v, n in zip(cell, shape))


def _can_draw() -> bool:
    import matplotlib
    backend = matplotlib.get_backend().lower()
    return "inline" in backend or "ipympl" in backend or "widget" in backend


def _draw_paths(values, expected, yours, title):
    """The matrix with the expected path and the student's path (notebooks only)."""
    if not _can_draw():
        return
    import matplotlib.pyplot as plt
    v = np.asarray(values)
    fig, ax = plt.subplots(figsize=(0.45 * v.shape[1] + 1.6, 0.45 * v.shape[0] + 1.0))
    shade = np.where(v == OBSTACLE, 0.25, np.where(v == DESTINATION, 0.75, 1.0))
    ax.imshow(shade, cmap="gray", vmin=0, vmax=1)
    for (r, c), x in np.ndenumerate(v):
        ax.text(c, r, str(int(x)), ha="center", va="center", fontsize=7, color="0.35")
    for path, style, label in ((expected, "-", "a right path"), (yours, "--", "your path")):
        p = [q for q in path if _inside(q, v.shape)]
        if p:
            p = np.array(p)
            ax.plot(p[:, 1], p[:, 0], style, lw=2.2, label=label)
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8)
    plt.show()


# ============================================================================ world cases
def example_world() -> np.ndarray:
    """A small 6 x 7 world with a point robot (-2) and a destination (-3), for examples."""
    return np.array([[-2, 0, 0, 0, -1, 0, 0],
                     [0, -1, -1, 0, -1, 0, 0],
                     [0, 0, -1, 0, 0, 0, -1],
                     [-1, 0, -1, -1, -1, 0, 0],
                     [0, 0, 0, 0, -1, 0, 0],
                     [0, -1, -1, 0, 0, 0, -3]], dtype=np.int64)


def _fixed_point_worlds() -> list[tuple[str, np.ndarray]]:
    from .worlds import load_world
    # the first row's path must not "wrap" to the last row (negative indices)
    wrap = np.array([[0, 0, 0, -2],
                     [0, -1, -1, -1],
                     [0, 0, 0, 0],
                     [-3, -1, -1, 0]], dtype=np.int64)
    two_rows = np.array([[0, 0, -3],
                         [-2, -1, -1]], dtype=np.int64)
    edge = np.array([[-3, 0, 0, 0, 0, -2]], dtype=np.int64)
    column = np.array([[-2], [0], [0], [-3]], dtype=np.int64)
    return [("the example world", example_world()),
            ('world "open_field"', load_world("open_field")),
            ('world "dead_end"', load_world("dead_end")),
            ("a world where the path runs along the matrix edges", wrap),
            ("a two-row world", two_rows),
            ("a single-row world", edge),
            ("a single-column world", column)]


def _random_world(rng, shape, density, *, footprint=None) -> np.ndarray:
    """Random obstacles, a robot (point or ``footprint`` of offsets) and one destination."""
    w = np.where(rng.random(shape) < density, OBSTACLE, 0).astype(np.int64)
    fp = np.zeros((1, 2), dtype=int) if footprint is None else np.asarray(footprint)
    for _ in range(200):
        ref = (int(rng.integers(shape[0])), int(rng.integers(shape[1])))
        cells = [(ref[0] + o[0], ref[1] + o[1]) for o in fp]
        if all(_inside(c, shape) for c in cells):
            break
    for c in cells:
        w[c] = ROBOT
    free = np.argwhere(w == 0)
    dest = tuple(free[rng.integers(len(free))])
    w[dest] = DESTINATION
    return w


def _random_point_worlds(seed: int, n: int, *, reached_only: bool) -> list[tuple[str, np.ndarray]]:
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        shape = (int(rng.integers(3, 9)), int(rng.integers(3, 10)))
        w = _random_world(rng, shape, float(rng.uniform(0.1, 0.35)))
        if reached_only and not flood_fill(w).reached:
            continue
        out.append((f"random world {len(out) + 1} (seed {seed})", w))
    return out


# ============================================================================ notebook 01
def check_neighbours(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 01-1: ``neighbours(cell, shape, connectivity=1)``.

    The cells next to ``cell`` that lie inside a matrix of ``shape``: the 4 face
    neighbours for ``connectivity = 1``, the 8 neighbours (diagonals too) for
    ``connectivity = 2``; any order, no duplicates, never the cell itself.
    """
    from .floodfill import neighbour_offsets
    rng = np.random.default_rng(101)
    items = [((0, 0), (4, 5), 1, "the top-left corner"), ((3, 4), (4, 5), 1, "the bottom-right corner"),
             ((2, 2), (5, 5), 1, "a cell in the middle"), ((0, 2), (4, 5), 1, "a cell on the top edge"),
             ((2, 0), (4, 5), 2, "a cell on the left edge, connectivity 2"),
             ((2, 2), (5, 5), 2, "a cell in the middle, connectivity 2"),
             ((0, 0), (1, 1), 2, "the only cell of a 1 x 1 matrix"),
             ((0, 3), (1, 6), 1, "a single-row matrix")]
    for _ in range(6):
        shape = (int(rng.integers(1, 7)), int(rng.integers(1, 7)))
        cell = (int(rng.integers(shape[0])), int(rng.integers(shape[1])))
        items.append((cell, shape, int(rng.integers(1, 3)), "a random cell (seed 101)"))
    cases = []
    for cell, shape, conn, label in items:
        exp = sorted(tuple(int(v) for v in np.add(cell, o)) for o in neighbour_offsets(2, conn)
                     if _inside(np.add(cell, o), shape))

        def verify(ans, exp=exp, shape=shape, cell=cell):
            got = _as_cells(ans, 2, "list of neighbours")
            if len(set(got)) != len(got):
                return "your list has duplicate cells"
            missing, extra = sorted(set(exp) - set(got)), sorted(set(got) - set(exp))
            parts = []
            if missing:
                parts.append("missing " + _fmt_cells(missing))
            if extra:
                why = []
                for e in extra:
                    if not _inside(e, shape):
                        why.append(f"{_fmt_cell(e)} is outside the matrix")
                    elif tuple(e) == tuple(cell):
                        why.append(f"{_fmt_cell(e)} is the cell itself")
                    else:
                        why.append(f"{_fmt_cell(e)} is not a neighbour with this connectivity")
                parts.append("; ".join(why))
            return "; ".join(parts) if parts else None

        cases.append(_Case(label, (cell, shape, conn),
                           [("input", f"cell = {_fmt_cell(cell)}, shape = {_fmt_cell(shape)}, "
                                      f"connectivity = {conn}")],
                           f"{_fmt_cells(exp)} (in any order)", verify,
                           show=lambda a: _fmt_cells(_as_cells(a, 2))))
    return _run("check_neighbours", student_fn, cases, draw=draw)


def check_iteration_counts(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 01-2: ``iteration_counts(world)`` returns ``(n4, n8)``.

    The number of iterations the fill needs to reach the destination with
    connectivity 1 (4 neighbours) and with connectivity 2 (8 neighbours).
    """
    worlds = _fixed_point_worlds()[:3] + _random_point_worlds(102, 5, reached_only=True)
    cases = []
    for label, w in worlds:
        exp = (flood_fill(w, connectivity=1).iterations, flood_fill(w, connectivity=2).iterations)

        def verify(ans, exp=exp):
            try:
                got = tuple(int(v) for v in ans)
            except (TypeError, ValueError):
                raise _BadAnswer("your answer should be a pair of integers (n4, n8)") from None
            if len(got) != 2:
                raise _BadAnswer(f"your answer should be a pair (n4, n8), got {len(got)} values")
            if got == exp:
                return None
            if got == exp[::-1]:
                return "the two counts are swapped: connectivity 1 comes first"
            wrong = [f"n{k} = {g} should be {e}" for k, g, e in zip((4, 8), got, exp) if g != e]
            return "; ".join(wrong)

        cases.append(_Case(label, (w,), [("world", _fmt_matrix(w))], f"(n4, n8) = {exp}", verify,
                           show=lambda a: f"(n4, n8) = {tuple(a)!r}"))
    return _run("check_iteration_counts", student_fn, cases, draw=draw)


def _path_problem(values, path, start, end, n_moves, connectivity=1) -> str | None:
    """Why ``path`` is not a shortest path of the fill (None if it is one)."""
    shape = np.shape(values)
    if not path:
        return "your path is empty"
    for q in path:
        if not _inside(q, shape):
            return f"cell {_fmt_cell(q)} is outside the matrix (a negative or too large index)"
    if tuple(path[0]) != tuple(start):
        return f"the path starts at {_fmt_cell(path[0])}, not at the start cell {_fmt_cell(start)}"
    if tuple(path[-1]) != tuple(end):
        return f"the path ends at {_fmt_cell(path[-1])}, not at the end cell {_fmt_cell(end)}"
    if len(path) != n_moves + 1:
        return (f"the path has {len(path)} cells; a shortest path has {n_moves + 1} "
                f"(the start, {n_moves - 1} cells marked 1 .. {n_moves - 1} and the end)")
    for i in range(1, len(path)):
        d = np.abs(np.subtract(path[i], path[i - 1]))
        if d.max() != 1 or np.count_nonzero(d) > connectivity:
            return (f"step {i} from {_fmt_cell(path[i - 1])} to {_fmt_cell(path[i])} is not a move "
                    f"to a neighbour (connectivity {connectivity})")
    for i in range(1, len(path) - 1):
        if int(values[path[i]]) != i:
            return (f"cell {i} of the path, {_fmt_cell(path[i])}, holds {int(values[path[i]])}; "
                    f"it should hold {i} (values must go down by one towards the start)")
    return None


def check_backtrack(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 01-3: ``backtrack(values, end, iterations)``, Step 5.

    ``values`` is the filled matrix (the start -2, cells marked 1, 2, ..., the
    destination -3), ``end`` the cell where the fill stopped and ``iterations`` the
    value of the end.  Return the path as a list of cells from the start to ``end``.
    Any shortest path is right: it must start at the -2 cell, end at ``end``, make
    unit moves (4 neighbours) and go through the values 1, 2, ..., iterations - 1.
    """
    worlds = _fixed_point_worlds() + _random_point_worlds(103, 8, reached_only=True)
    cases = []
    for label, w in worlds:
        res = flood_fill(w)
        values = np.array(res.values)
        end, k = tuple(int(v) for v in res.path[-1]), int(res.iterations)
        ref_path = [tuple(int(v) for v in p) for p in res.path]
        start = tuple(res.reference)

        def verify(ans, values=values, start=start, end=end, k=k):
            return _path_problem(values, _as_cells(ans, 2), start, end, k)

        def show_draw(ans, values=values, ref=ref_path, label=label):
            _draw_paths(values, ref, _as_cells(ans, 2), f"check_backtrack: {label}")

        cases.append(_Case(label, (values, end, k),
                           [("values", _fmt_matrix(values)),
                            ("end, iterations", f"{_fmt_cell(end)}, {k}")],
                           f"a path of {k + 1} cells from {_fmt_cell(start)} to {_fmt_cell(end)}, "
                           f"for example\n{_fmt_cells(ref_path, 40)}", verify,
                           show=lambda a: _fmt_cells(_as_cells(a, 2), 40), draw=show_draw))
    return _run("check_backtrack", student_fn, cases, draw=draw)


def _values_problem(expected, got) -> str | None:
    got = np.asarray(got)
    if got.shape != expected.shape:
        raise _BadAnswer(f"your matrix has shape {got.shape}, the world has shape {expected.shape}")
    if not np.issubdtype(got.dtype, np.number):
        raise _BadAnswer("your matrix should hold integers")
    diff = np.argwhere(got != expected)
    if len(diff) == 0:
        return None
    cells = [tuple(int(v) for v in d) for d in diff]
    first = cells[0]
    return (f"{len(cells)} cell{'s' if len(cells) != 1 else ''} differ, e.g. {_fmt_cell(first)} holds "
            f"{int(got[first])} instead of {int(expected[first])}; all differing cells: "
            f"{_fmt_cells(cells, 8)}")


def check_fill(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 01-4: ``fill(world)``, Steps 1-4 for a point robot (4 neighbours).

    Return the filled matrix: the start keeps -2, obstacles -1, the destination -3,
    every reached cell the iteration at which it was reached, the others 0.  The
    iteration that reaches the destination is finished before stopping.
    """
    worlds = _fixed_point_worlds() + _random_point_worlds(104, 6, reached_only=False)
    from .worlds import load_world
    worlds.insert(3, ('world "unreachable"', load_world("unreachable")))
    cases = []
    for label, w in worlds:
        exp = np.array(flood_fill(w).values)
        cases.append(_Case(label, (w,), [("world", _fmt_matrix(w))], _fmt_matrix(exp),
                           lambda ans, exp=exp: _values_problem(exp, ans),
                           show=lambda a: _fmt_matrix(np.asarray(a))))
    return _run("check_fill", student_fn, cases, draw=draw)


# ============================================================================ notebook 02
_FOOTPRINTS = [np.array(o) for o in (
    [[0, 0], [0, 1], [1, 0], [1, 1]],       # 2 x 2 square
    [[0, 0], [0, 1]],                        # 1 x 2 bar
    [[0, 0], [1, 0], [2, 0]],                # 3 x 1 bar
    [[0, 0], [1, -1], [1, 0]],               # an L whose second row goes left
    [[0, 0], [0, 1], [0, 2], [1, 1]],        # a T
    [[0, 0]],                                # a point robot
)]


def _footprint_worlds(seed: int, n: int, *, reached_only: bool = False):
    from .worlds import load_world
    out = [('world "paper_fig13" (a 2 x 2 robot)', load_world("paper_fig13"))]
    rng = np.random.default_rng(seed)
    while len(out) < n:
        fp = _FOOTPRINTS[len(out) % len(_FOOTPRINTS)]
        shape = (int(rng.integers(4, 9)), int(rng.integers(4, 10)))
        w = _random_world(rng, shape, float(rng.uniform(0.05, 0.25)), footprint=fp)
        if (w == ROBOT).sum() != len(fp):
            continue
        if reached_only and not flood_fill(w).reached:
            continue
        out.append((f"random world {len(out)} with a {len(fp)}-cell robot (seed {seed})", w))
    return out


def check_footprint(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 02-1: ``footprint_of(world)`` returns ``(reference, offsets)``.

    ``reference`` is the first -2 cell in row-major order (the one the fill moves,
    Fig. 4); ``offsets`` the list of ``(row, column)`` offsets of all -2 cells from
    it (the zero offset included, any order).
    """
    cases = []
    for label, w in _footprint_worlds(201, 10):
        robot = np.argwhere(w == ROBOT)
        ref = tuple(int(v) for v in robot[0])
        offs = sorted(tuple(int(v) for v in r - robot[0]) for r in robot)

        def verify(ans, ref=ref, offs=offs):
            try:
                r, o = ans
            except (TypeError, ValueError):
                raise _BadAnswer("your answer should be a pair (reference, offsets)") from None
            r = _as_cells([r], 2, "reference")[0]
            got = sorted(_as_cells(o, 2, "list of offsets"))
            if r != ref:
                return (f"the reference is {_fmt_cell(r)}; it should be the first -2 cell in "
                        f"row-major order, {_fmt_cell(ref)}")
            if got != offs:
                return f"the offsets are {_fmt_cells(got)}, expected {_fmt_cells(offs)} (in any order)"
            return None

        def show(ans):
            r, o = ans
            return f"reference {_fmt_cell(_as_cells([r], 2)[0])}, offsets {_fmt_cells(_as_cells(o, 2))}"

        cases.append(_Case(label, (w,), [("world", _fmt_matrix(w))],
                           f"reference {_fmt_cell(ref)}, offsets {_fmt_cells(offs)} (in any order)",
                           verify, show=show))
    return _run("check_footprint", student_fn, cases, draw=draw)


def check_markable(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 02-2: ``is_markable(world, footprint, cell)``, the collision test.

    True when, with the reference on ``cell``, every robot cell ``cell + offset``
    lies inside the matrix and on no obstacle (-1).  ``footprint`` is an (m, 2)
    array of offsets.  One case is one world: the function is asked about every
    cell of it.
    """
    cases = []
    for label, w in _footprint_worlds(202, 10):
        robot = np.argwhere(w == ROBOT)
        fp = (robot - robot[0]).astype(np.intp)
        exp = markable_mask(w, fp)

        def verify(ans, exp=exp):
            got = np.asarray(ans)
            wrong = np.argwhere(got != exp)
            if len(wrong) == 0:
                return None
            c = tuple(int(v) for v in wrong[0])
            return (f"for cell {_fmt_cell(c)} your function says {bool(got[c])}, expected {bool(exp[c])}; "
                    f"{len(wrong)} of {exp.size} cells are wrong: {_fmt_cells(wrong, 8)}")

        cases.append(_Case(label, (w, fp), [("world", _fmt_matrix(w)), ("footprint", _fmt_cells(fp))],
                           "markable cells (1):\n" + _fmt_matrix(exp.astype(int)), verify,
                           show=lambda a: "markable cells (1):\n" + _fmt_matrix(np.asarray(a).astype(int))))
    return _run("check_markable", student_fn, cases, draw=draw,
                call=lambda fn, args: _markable_call(fn, args))


def _markable_call(fn, args):
    world, footprint = args
    out = np.zeros(world.shape, dtype=bool)
    for cell in np.ndindex(world.shape):
        r = fn(world.copy(), footprint.copy(), cell)
        if not isinstance(r, (bool, np.bool_)):
            raise _BadAnswer(f"is_markable(world, footprint, {_fmt_cell(cell)}) should return True or "
                             f"False, got {r!r}")
        out[cell] = bool(r)
    return out


def check_footprint_fill(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 02-3: ``footprint_fill(world)`` returns ``(values, iterations)``.

    The paper's Steps 1-4 for a robot of several -2 cells: all -2 cells but the
    reference become 0 (Fig. 4); a cell is marked when the whole robot fits there
    (inside the matrix, on no -1); the destination is reached when a robot cell
    lies on a -3 cell; the last iteration is finished.  ``iterations`` is None when
    the destination cannot be reached.
    """
    cases = []
    for label, w in _footprint_worlds(203, 9):
        res = flood_fill(w)
        exp_v, exp_k = np.array(res.values), res.iterations

        def verify(ans, exp_v=exp_v, exp_k=exp_k):
            try:
                v, k = ans
            except (TypeError, ValueError):
                raise _BadAnswer("your answer should be a pair (values, iterations)") from None
            p = _values_problem(exp_v, v)
            if p is not None:
                return p
            if (k is None) != (exp_k is None) or (k is not None and int(k) != exp_k):
                return f"iterations = {k!r}, expected {exp_k!r}"
            return None

        cases.append(_Case(label, (w,), [("world", _fmt_matrix(w))],
                           f"iterations = {exp_k!r}, values =\n{_fmt_matrix(exp_v)}", verify,
                           show=lambda a: f"iterations = {a[1]!r}, values =\n{_fmt_matrix(np.asarray(a[0]))}"))
    return _run("check_footprint_fill", student_fn, cases, draw=draw)


# ============================================================================ notebook 03
def check_arrival_solution(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 03-1: ``arrival_solution(theta2_deg)`` returns 1 or 2.

    Solution 1 for θ2 in [0°, 180°], solution 2 for θ2 in (180°, 360°); any angle
    (negative, or beyond 360°) is first brought into [0°, 360°).
    """
    rng = np.random.default_rng(301)
    angles = [0.0, 45.0, 90.0, 180.0, 181.0, 270.0, 359.0, -30.0, -90.0, -180.0, 360.0, 400.0, -400.0]
    angles += [float(a) for a in np.round(rng.uniform(-540, 540, 11), 2)]
    cases = []
    for a in angles:
        exp = int(solution_of(math.radians(a)))

        def verify(ans, exp=exp):
            if isinstance(ans, bool) or not isinstance(ans, (int, np.integer)):
                raise _BadAnswer(f"the answer should be the integer 1 or 2, got {ans!r}")
            return None if int(ans) == exp else f"solution {int(ans)}, expected solution {exp}"

        cases.append(_Case(f"θ2 = {a:g}°", (a,), [("input", f"theta2_deg = {a:g}")], str(exp), verify))
    return _run("check_arrival_solution", student_fn, cases, draw=draw)


def check_T2(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 03-2: ``derive_T2()`` returns the sympy 4 x 4 matrix of eq. (6).

    Build it from the elementary transforms (``S.rot_z``, ``S.trans``) and the
    symbols ``S.theta1, S.theta2, S.a, S.b``.  Checked numerically at seeded random
    joint values and link sizes, then symbolically against ``S.T2()``.
    """
    import sympy as sp

    from . import symbolic as S
    names = {"theta1": S.theta1, "theta2": S.theta2, "a": S.a, "b": S.b}
    rng = np.random.default_rng(302)
    points = [dict(theta1=0.0, theta2=0.0, a=0.3, b=0.4), dict(theta1=math.pi / 2, theta2=0.0, a=1.0, b=0.0)]
    for _ in range(6):
        points.append(dict(theta1=float(rng.uniform(-3, 3)), theta2=float(rng.uniform(-3, 3)),
                           a=float(rng.uniform(0.1, 1)), b=float(rng.uniform(0.1, 1))))
    ref = S.T2()

    def as_matrix(ans):
        if not isinstance(ans, sp.MatrixBase):
            raise _BadAnswer(f"derive_T2 should return a sympy Matrix, got {type(ans).__name__}")
        if ans.shape != (4, 4):
            raise _BadAnswer(f"T2 is a 4 x 4 matrix, yours has shape {ans.shape}")
        unknown = sorted(str(s) for s in ans.free_symbols if str(s) not in names)
        if unknown:
            raise _BadAnswer(f"your matrix uses symbols {unknown}; T2 depends only on theta1, theta2, a, b")
        # symbols with the same name but other assumptions count as the same symbol
        return ans.subs({s: names[str(s)] for s in ans.free_symbols}, simultaneous=True)

    def show(ans):
        return sp.sstr(as_matrix(ans).applyfunc(sp.simplify)).replace("], [", "],\n [")

    cases = []
    for pt in points:
        sub = {names[k]: v for k, v in pt.items()}
        exp = np.array(ref.subs(sub).evalf(), dtype=float)

        def verify(ans, sub=sub, exp=exp):
            got = np.array(as_matrix(ans).subs(sub).evalf(), dtype=float)
            if np.allclose(got, exp, atol=1e-9):
                return None
            i, j = np.unravel_index(np.argmax(np.abs(got - exp)), exp.shape)
            return f"entry [{i}, {j}] is {got[i, j]:+.6f}, expected {exp[i, j]:+.6f}"

        txt = ", ".join(f"{k} = {v:+.4f}" for k, v in pt.items())
        cases.append(_Case(f"numeric values {txt}", (), [("at", txt)],
                           np.array2string(exp, precision=6, suppress_small=True, floatmode="fixed"),
                           verify, show=show))

    def verify_sym(ans):
        diff = (as_matrix(ans) - ref).applyfunc(sp.simplify)
        return None if diff == sp.zeros(4, 4) else "your matrix differs from T2 symbolically"

    cases.append(_Case("symbolic comparison with scara_lib.symbolic.T2()", (), [("input", "none")],
                       sp.sstr(ref).replace("], [", "],\n ["), verify_sym, show=show))
    return _run("check_T2", student_fn, cases, draw=draw)


def _ik_cases(seed: int):
    """(label, robot, point, solution) cases: reachable, out of reach, beyond each limit."""
    from .data import load_robot
    rng = np.random.default_rng(seed)
    cobra, paper = load_robot("cobra600"), load_robot("paper_scara")
    items = []
    r = cobra
    z_mid = r.b - r.e - 0.1
    fixed = [("a point in front of the robot", (0.45, 0.1, z_mid)),
             ("a point too far away (out of reach)", (0.7, 0.2, z_mid)),
             ("a point too close to the axis (out of reach)", (0.02, 0.01, z_mid)),
             ("a point behind the robot (a θ1 limit)", (-0.45, -0.05, z_mid)),
             ("a point above the top of the stroke (a d limit)", (0.4, 0.2, r.b - r.e + 0.05)),
             ("a point below the bottom of the stroke (a d limit)", (0.4, 0.2, r.b - r.e - 0.25)),
             ("a point to the right, elbow 1 beyond its θ1 limit", (0.0, -0.5, z_mid))]
    for label, p in fixed:
        for sol in (1, 2):
            items.append((f"{label}, solution {sol}", r, p, sol))
    for robot in (cobra, paper):
        for _ in range(5):
            q = [rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi),
                 rng.uniform(robot.d_limits[0] - 0.03, robot.d_limits[1] + 0.03)]
            p = tuple(float(v) for v in robot.fk(*q))
            items.append((f"random point of robot {robot.name!r} (seed {seed})", robot, p,
                          int(rng.integers(1, 3))))
    return items


def check_ik_branch(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 03-3: ``ik_branch(robot, x, y, z, solution)``, eq. (23) for one elbow.

    Return ``(theta1, theta2, d, reason)``: the joints of ``solution`` (1: θ2 in
    [0, π], 2: θ2 < 0), radians and metres, and an :class:`IKReason`: the first
    problem in the order out of reach, θ1 limit, θ2 limit, d limit, or ``IKReason.OK``.
    Out of reach, the joints are not compared (return NaN or anything).
    """
    cases = []
    for label, robot, p, sol in _ik_cases(303):
        q, _, reason = robot.ik(*p)
        exp_q, exp_r = q[sol - 1], IKReason(int(reason[sol - 1]))

        def verify(ans, exp_q=exp_q, exp_r=exp_r):
            try:
                t1, t2, d, rr = ans
            except (TypeError, ValueError):
                raise _BadAnswer("the answer should be (theta1, theta2, d, reason)") from None
            try:
                rr = IKReason(int(rr))
            except (TypeError, ValueError):
                raise _BadAnswer(f"reason should be an IKReason (or its number 0-4), got {rr!r}") from None
            if rr != exp_r:
                return f"reason {rr.name} ({rr.label}), expected {exp_r.name} ({exp_r.label})"
            if exp_r == IKReason.OUT_OF_REACH:
                return None
            wrong = []
            for name, g, e, is_angle in (("theta1", t1, exp_q[0], True), ("theta2", t2, exp_q[1], True),
                                         ("d", d, exp_q[2], False)):
                diff = float(g) - e
                if is_angle:
                    diff = (diff + math.pi) % (2 * math.pi) - math.pi
                if not abs(diff) < 1e-6:
                    wrong.append(f"{name} = {float(g):+.6f}, expected {e:+.6f}")
            return "; ".join(wrong) if wrong else None

        def show(ans):
            t1, t2, d, rr = ans
            try:
                rtxt = IKReason(int(rr)).name
            except Exception:
                rtxt = repr(rr)
            return f"theta1 = {_fmt_num(t1)}, theta2 = {_fmt_num(t2)}, d = {_fmt_num(d)}, reason {rtxt}"

        exp_txt = (f"reason {exp_r.name}" if exp_r == IKReason.OUT_OF_REACH else
                   f"theta1 = {_fmt_num(exp_q[0])}, theta2 = {_fmt_num(exp_q[1])}, "
                   f"d = {_fmt_num(exp_q[2])}, reason {exp_r.name}")
        limits = (f"θ1 in [{math.degrees(robot.theta1_limits[0]):.1f}°, {math.degrees(robot.theta1_limits[1]):.1f}°], "
                  f"θ2 in [{math.degrees(robot.theta2_limits[0]):.1f}°, {math.degrees(robot.theta2_limits[1]):.1f}°], "
                  f"d in [{robot.d_limits[0]:.3f}, {robot.d_limits[1]:.3f}] m")
        cases.append(_Case(label, (robot, *p, sol),
                           [("robot", f"{robot.name!r}: a = {robot.a}, c = {robot.c}, b = {robot.b}, "
                                      f"e = {robot.e}; {limits}"),
                            ("point, solution", f"({p[0]:+.4f}, {p[1]:+.4f}, {p[2]:+.4f}) m, solution {sol}")],
                           exp_txt, verify, show=show))
    return _run("check_ik_branch", student_fn, cases, draw=draw)


# ============================================================================ notebook 04
def _grids():
    from .data import load_robot
    from .grid import WorkspaceGrid
    return [("the Cobra 600 grid, cells of 0.02 m", WorkspaceGrid.for_robot(load_robot("cobra600"), 0.02)),
            ("the paper's SCARA, cells of 0.05 m", WorkspaceGrid.for_robot(load_robot("paper_scara"), 0.05)),
            ("a made-up grid", WorkspaceGrid(relation=0.1, dz=0.05, c1=0.7, c2=0.9, c3=0.2, shape=(20, 18, 10)))]


def _fmt_grid(grid) -> str:
    return (f"relation = {grid.relation:g} m, dz = {grid.dz:.6g} m, c1 = {grid.c1:.6g}, "
            f"c2 = {grid.c2:.6g}, c3 = {grid.c3:.6g}, shape = {grid.shape}")


def check_cell_to_point(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 04-1: ``cell_to_point(grid, f, c, h)`` returns the frame-0 point (x, y, z).

    Eqs. (19)-(21) give the cell's centre in frame "e"; the *true inverse* of T0
    (not its transpose, eq. 22) brings it back to frame 0.
    """
    rng = np.random.default_rng(401)
    cases = []
    for label, grid in _grids():
        F, C, H = grid.shape
        cells = [(0, 0, 0), (F - 1, C - 1, H - 1)]
        cells += [tuple(int(rng.integers(n)) for n in grid.shape) for _ in range(4)]
        for cell in cells:
            exp = grid.to_point(*cell)

            def verify(ans, exp=exp):
                got = np.asarray(ans, dtype=float).reshape(-1)
                if got.shape != (3,):
                    raise _BadAnswer(f"the answer should be three numbers (x, y, z), got shape {got.shape}")
                if np.allclose(got, exp, atol=1e-9):
                    return None
                if np.allclose(got, exp[[1, 0, 2]], atol=1e-9):
                    return "x and y are swapped"
                return "the point is off by " + ", ".join(f"{n} {d:+.4f} m" for n, d in zip("xyz", got - exp))

            cases.append(_Case(f"{label}, cell {_fmt_cell(cell)}", (grid, *cell),
                               [("grid", _fmt_grid(grid)), ("cell (f, c, h)", _fmt_cell(cell))],
                               "(" + ", ".join(f"{v:+.4f}" for v in exp) + ") m", verify,
                               show=lambda a: "(" + ", ".join(f"{float(v):+.4f}" for v in np.ravel(a)) + ") m"))
    return _run("check_cell_to_point", student_fn, cases, draw=draw)


def check_point_to_cell(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 04-2: ``point_to_cell(grid, x, y, z)`` returns the cell (f, c, h) holding the point.

    ``p_e = T0 · p_0`` (eq. 14), then eqs. (11)-(13) rounded to the nearest cell.
    Points are inside the grid; no checking is needed.
    """
    rng = np.random.default_rng(402)
    cases = []
    for label, grid in _grids():
        size = np.array([grid.relation, grid.relation, grid.dz])
        for _ in range(6):
            cell = tuple(int(rng.integers(1, n - 1)) for n in grid.shape)
            centre = grid.to_point(*cell)
            pe = grid.zero_to_e(centre) + rng.uniform(-0.45, 0.45, 3) * size
            p = tuple(float(v) for v in grid.e_to_0(pe))
            exp = tuple(int(v) for v in grid.to_cell(*p, check=False))

            def verify(ans, exp=exp):
                got = _as_cells([ans], 3, "cell")[0]
                return None if got == exp else f"cell {_fmt_cell(got)}, expected {_fmt_cell(exp)}"

            cases.append(_Case(f"{label}, a point near cell {_fmt_cell(exp)}", (grid, *p),
                               [("grid", _fmt_grid(grid)),
                                ("point", "(" + ", ".join(f"{v:+.5f}" for v in p) + ") m")],
                               _fmt_cell(exp), verify, show=lambda a: _fmt_cell(_as_cells([a], 3)[0])))
    return _run("check_point_to_cell", student_fn, cases, draw=draw)


# ============================================================================ notebook 05
def check_crossover_band(student_fn, *, band_deg: float = 10.0, draw: bool = True) -> CheckReport:
    """Exercise 05-1: ``in_crossover_band(theta2, band_deg)`` returns True or False.

    True when θ2 (radians, in (-π, π]) lies within ``band_deg`` degrees of 0° or
    of ±180°: where the two elbow solutions nearly coincide.
    """
    from .planner import crossover_mask
    rng = np.random.default_rng(501)
    degs = [0.0, 5.0, -5.0, 9.99, -9.99, 10.01, -10.01, 90.0, -90.0, 169.99, -169.99, 170.01, -170.01,
            175.0, -175.0, 180.0, 45.0, -135.0]
    degs += [float(v) for v in np.round(rng.uniform(-180, 180, 10), 3)]
    cases = []
    for d in degs:
        t = math.radians(d)
        exp = bool(crossover_mask(np.array(t), band_deg))

        def verify(ans, exp=exp):
            if not isinstance(ans, (bool, np.bool_)):
                raise _BadAnswer(f"the answer should be True or False, got {ans!r}")
            return None if bool(ans) == exp else f"{bool(ans)}, expected {exp}"

        cases.append(_Case(f"θ2 = {d:g}°", (t, band_deg),
                           [("input", f"theta2 = {t:+.6f} rad ({d:g}°), band_deg = {band_deg:g}")],
                           str(exp), verify))
    return _run("check_crossover_band", student_fn, cases, draw=draw)


def check_elbow_goal(goal, *, robot: str = "cobra600", scene: str = "fig08_environment",
                     draw: bool = True) -> CheckReport:
    """Exercise 05-2: a goal point (x, y, z) whose planned path needs an elbow change.

    The goal is planned with :func:`scara_lib.plan` in the scene ``scene``; it passes
    when the goal is reached and the path (which has the fewest switches among the
    shortest ones) changes elbow at least once.
    """
    from .data import load_robot, load_scene
    from .planner import plan
    name = "check_elbow_goal"
    if goal is None:
        text = (f"{name}: goal is not set yet (0 of 1 cases checked).\n"
                "  Set goal = (x, y, z) in metres between the markers, run that cell, then run the check again.")
        print(text)
        return CheckReport(name, 0, 1, None, "not implemented", text)
    R, Sc = load_robot(robot), load_scene(scene)
    problem, detail = None, ""
    try:
        g = tuple(float(v) for v in goal)
        if len(g) != 3 or not all(math.isfinite(v) for v in g):
            raise ValueError
    except (TypeError, ValueError):
        problem = f"goal should be three numbers (x, y, z) in metres, got {goal!r}"
    else:
        try:
            res = plan(R, Sc, goal=g)
        except ValueError as exc:
            problem = f"the planner refused this goal: {exc}"
        else:
            q, valid, reason = R.ik(*g)
            detail = "; ".join(f"solution {k + 1}: {IKReason(int(reason[k])).label}" for k in (0, 1))
            if not res.reached:
                problem = f"the goal is not reached: {res.reason}"
            elif res.switches == 0:
                problem = (f"{res.summary()}: this goal does not need an elbow change. The start uses "
                           f"solution {res.workspace.start_solution}; try a point that only the other "
                           "solution can reach")
            else:
                text = (f"{name}: the case passed. Well done!\n"
                        f"  goal ({g[0]:+.3f}, {g[1]:+.3f}, {g[2]:+.3f}) m: {res.summary()}\n"
                        f"  IK at the goal: {detail}")
                print(text)
                return CheckReport(name, 1, 1, None, "passed", text)
    lines = [f"{name}: 0 of 1 cases passed.",
             f"First failing case: case 1 of 1, your goal in scene {scene!r}",
             _block("goal", repr(goal)),
             _block("expected", "a reachable goal whose path has at least 1 elbow switch"),
             _block("problem", problem)]
    if detail:
        lines.append(_block("IK at the goal", detail))
    failure = "\n".join(lines[1:])
    text = "\n".join(lines)
    print(text)
    return CheckReport(name, 0, 1, failure, "failed", text)


def _switch_problems(seed: int, n: int):
    """Small dual-fill problems: (label, dist, cross, start, goal) with the goal reached."""
    from .planner import dual_fill as _dual_fill
    rng = np.random.default_rng(seed)
    out = []
    # fixed: a corridor where matrix 1 is blocked in the middle, crossings at both ends
    free = np.ones((2, 1, 9, 1), dtype=bool)
    free[0, 0, 4, 0] = False
    cross = np.zeros((1, 9), dtype=bool)
    cross[0, [1, 2, 6, 7]] = True
    dist, at, _ = _dual_fill(free, cross, 1, (0, 0, 0), (0, 8, 0))
    out.append(("a corridor blocked in matrix 1", dist, cross, (1, 0, 0, 0), (0, 8, 0)))
    while len(out) < n:
        F, C, H = int(rng.integers(3, 7)), int(rng.integers(4, 9)), int(rng.integers(1, 3))
        free = rng.random((2, F, C, H)) > rng.uniform(0.1, 0.35)
        cross = np.zeros((F, C), dtype=bool)
        cols = rng.choice(C, size=int(rng.integers(1, max(2, C // 2))), replace=False)
        cross[:, cols] = rng.random((F, len(cols))) < 0.8
        sk = int(rng.integers(2))
        fs = np.argwhere(free[sk])
        if len(fs) < 2:
            continue
        s = tuple(int(v) for v in fs[rng.integers(len(fs))])
        g = tuple(int(v) for v in (rng.integers(F), rng.integers(C), rng.integers(H)))
        if g == s or not free[:, g[0], g[1], g[2]].any():
            continue
        dist, at, _ = _dual_fill(free, cross, sk + 1, s, g)
        if at is None:
            continue
        out.append((f"random problem {len(out)} (seed {seed})", dist, cross, (sk + 1, *s), g))
    return out


def example_switch_problem():
    """A small problem for exercise 05-3: ``(dist, cross, start, goal)``.

    A 1 x 9 x 1 corridor: matrix 1 is blocked at column 4, crossings at columns
    1, 2, 6, 7.  The start is ``(T, f, c, h) = (1, 0, 0, 0)``, the goal (0, 8, 0).
    """
    _, dist, cross, start, goal = _switch_problems(0, 1)[0]
    return dist, cross, start, goal


def _switch_path_problem(dist, cross, start, goal, path, best) -> str | None:
    K, F, C, H = dist.shape
    if not path:
        return "your path is empty"
    for p in path:
        if p[3] not in (1, 2) or not _inside(p[:3], (F, C, H)):
            return f"waypoint {_fmt_cell(p)} is not a cell (f, c, h) of the grid with T = 1 or 2"
    s = (start[1], start[2], start[3], start[0])
    if tuple(path[0]) != s:
        return f"the path starts at {_fmt_cell(path[0])}, not at the start {_fmt_cell(s)}"
    if tuple(path[-1][:3]) != tuple(goal):
        return f"the path ends at {_fmt_cell(path[-1])}, not at the goal cell {_fmt_cell(goal)}"
    L = int(max(dist[0][goal], dist[1][goal]))
    moves = switches = 0
    for i in range(1, len(path)):
        a, b = path[i - 1], path[i]
        va, vb = int(dist[(a[3] - 1,) + a[:3]]), int(dist[(b[3] - 1,) + b[:3]])
        if a[:3] == b[:3] and a[3] != b[3]:
            if not (cross[a[0], a[1]] and va == vb >= 0):
                return (f"step {i}: the elbow change at {_fmt_cell(a[:3])} is not allowed (the column is "
                        "not in the crossover band, or the two matrices hold different values there)")
            switches += 1
            continue
        d = np.abs(np.subtract(a[:3], b[:3]))
        if a[3] != b[3] or d.sum() != 1:
            return f"step {i} from {_fmt_cell(a)} to {_fmt_cell(b)} is neither a unit move nor an elbow change"
        if va < 0 or vb != va + 1:
            return (f"step {i} from {_fmt_cell(a)} (value {va}) to {_fmt_cell(b)} (value {vb}): the values "
                    "must go up by one at every move")
        moves += 1
    if moves != L:
        return f"the path makes {moves} moves; the shortest makes {L}"
    if switches != best:
        return f"the path has {switches} elbow switches; the fewest possible is {best}"
    return None


def check_fewest_switches(student_fn, *, draw: bool = True) -> CheckReport:
    """Exercise 05-3: ``fewest_switches_path(dist, cross, start, goal)``, Step 7 with fewest switches.

    ``dist`` (2, F, C, H): the steps of the dual fill in matrix 1 (``dist[0]``) and
    matrix 2 (``dist[1]``), -1 where not reached; ``cross`` (F, C): the columns in the
    crossover band; ``start = (T, f, c, h)``; ``goal = (f, c, h)``.  Return the
    waypoints ``(f, c, h, T)`` from the start to the goal: unit moves in one matrix
    with values going up by one, elbow changes (same cell, other T) only in the band
    where both matrices hold the same value.  Among the shortest paths, the one with
    the fewest elbow changes.
    """
    from .planner import backtrack as _backtrack
    cases = []
    for label, dist, cross, start, goal in _switch_problems(503, 14):
        ref = [tuple(int(v) for v in p) for p in _backtrack(dist, cross, start[0], start[1:], goal)]
        best = sum(1 for a, b in zip(ref, ref[1:]) if a[3] != b[3])

        def verify(ans, dist=dist, cross=cross, start=start, goal=goal, best=best):
            return _switch_path_problem(dist, cross, start, goal, _as_cells(ans, 4), best)

        cases.append(_Case(label, (dist, cross, start, goal),
                           [("dist[0] (matrix 1)", _fmt_matrix(dist[0])),
                            ("dist[1] (matrix 2)", _fmt_matrix(dist[1])),
                            ("cross (1 = in the band)", _fmt_matrix(cross.astype(int))),
                            ("start (T, f, c, h), goal (f, c, h)", f"{_fmt_cell(start)}, {_fmt_cell(goal)}")],
                           f"{len(ref) - best - 1} moves and {best} elbow switch{'es' if best != 1 else ''}, "
                           f"for example\n{_fmt_cells(ref, 40)}", verify,
                           show=lambda a: _fmt_cells(_as_cells(a, 4), 40)))
    return _run("check_fewest_switches", student_fn, cases, draw=draw)
