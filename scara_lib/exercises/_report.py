"""The report machinery shared by every checker.

A checker builds a list of :class:`Case` objects and hands them to :func:`run`,
which calls the student's function on each case, judges the answers, prints the
report and returns a :class:`CheckReport`.  An exception in the student's code is
caught and described with the line of the student's code where it happened;
``NotImplementedError`` (the stub of the student release) gives a friendly
"not implemented yet".  This module also holds the formatting of cells, matrices
and numbers used in the reports, and the drawing of a failing path.
"""
from __future__ import annotations

import _thread
import copy
import os
import re
import signal
import sysconfig
import threading
import time
import traceback
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import matplotlib
import numpy as np

from ..floodfill import DESTINATION, OBSTACLE

__all__ = ["CheckReport", "Case", "BadAnswer", "run", "report_not_set", "set_time_limit", "time_limit",
           "safe_repr", "block", "fmt_cell", "fmt_cells",
           "fmt_matrix", "fmt_num", "as_cells", "inside", "values_problem", "draw_paths"]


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

    def assert_ok(self) -> None:
        """Raise ``AssertionError`` unless every case passed; the report is already printed.

        The grade cells of the notebooks call it (``check_fill(fill).assert_ok()``): a
        self-check reports a wrong answer and never raises, so nbgrader's autograder,
        which gives a test cell its points when it raises nothing, would give an empty
        stub full marks.  The message is the report's first line.

        Examples
        --------
        >>> CheckReport("check_x", 3, 3, None, "passed", "check_x: all 3 cases passed.").assert_ok()
        >>> CheckReport("check_x", 1, 3, "case 2", "failed", "check_x: 1 of 3 cases passed.\\ncase 2").assert_ok()
        Traceback (most recent call last):
        ...
        AssertionError: check_x: 1 of 3 cases passed.
        """
        if not self.ok:
            first = self.text.splitlines()[0] if self.text.strip() else f"{self.name}: {self.status}"
            raise AssertionError(first)

    def __str__(self) -> str:
        return self.text

    def _ipython_display_(self):
        """The report is printed by the checker; show nothing more in a notebook."""


class Case:
    """One case: the arguments, how to show them, and how to judge an answer.

    Parameters
    ----------
    label : str
        Names the case in the report (``"case 3 of 14, <label>"``).
    args : tuple
        The arguments of the student's function (arrays are copied for each call).
    inputs : list of (str, str)
        ``(name, text)`` pairs showing the input in the report.
    expected : str
        The right answer, as shown in the report.
    verify : callable
        ``verify(answer)`` returns None for a right answer or a sentence saying
        what is wrong; it may raise :class:`BadAnswer` for an answer of the wrong kind.
    show : callable, optional
        ``show(answer)``, the student's answer as shown in the report.
    draw : callable or None, optional
        ``draw(answer)`` draws the failing case (notebooks only).
    """

    def __init__(self, label: str, args: tuple, inputs: list[tuple[str, str]], expected: str,
                 verify: Callable[[Any], str | None], show: Callable[[Any], str] = repr,
                 draw: Callable[[Any], None] | None = None):
        self.label, self.args, self.inputs = label, args, inputs
        self.expected, self.verify, self.show, self.draw = expected, verify, show, draw


class BadAnswer(Exception):
    """The answer has the wrong type or shape (a message for the student)."""


# ======================================================== the student's exceptions
_LIB_DIR = Path(__file__).resolve().parents[1]        # scara_lib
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
    try:
        msg = _clip(str(exc), 300)
    except Exception:  # noqa: BLE001 - an exception whose __str__ raises
        msg = "<a message that cannot be shown>"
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


# ======================================================================= time limits
def _limits_from_env() -> tuple[float, float]:
    """``SCARA_CHECK_TIME_LIMIT="10"`` or ``"10,60"``: seconds per call and in total."""
    raw = os.environ.get("SCARA_CHECK_TIME_LIMIT", "")
    try:
        parts = [float(v) for v in raw.split(",") if v.strip()]
    except ValueError:
        parts = []
    per = parts[0] if parts and parts[0] > 0 else 10.0
    total = parts[1] if len(parts) > 1 and parts[1] > 0 else max(60.0, per)
    return per, total


_LIMITS = dict(zip(("per_call", "total"), _limits_from_env()))
#: largest report text (characters): a huge answer must not flood the notebook
MAX_REPORT = 4000
MAX_SHOWN = 1200


def set_time_limit(per_call: float | None = None, total: float | None = None) -> dict:
    """Change how long a self-check lets the student's code run (seconds).

    ``per_call``: one call of the student's function (default 10 s);
    ``total``: all the calls of one check together (default 60 s).  ``None``
    keeps a value.  The defaults can also be set with the environment variable
    ``SCARA_CHECK_TIME_LIMIT="10,60"``.  Returns the limits now in force.

    Examples
    --------
    >>> old = set_time_limit()
    >>> set_time_limit(per_call=5)["per_call"]
    5.0
    >>> _ = set_time_limit(**old)
    """
    for key, v in (("per_call", per_call), ("total", total)):
        if v is not None:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
                raise ValueError(f"{key} must be a positive number of seconds, got {v!r}")
            _LIMITS[key] = float(v)
    return dict(_LIMITS)


@contextmanager
def time_limit(per_call: float | None = None, total: float | None = None):
    """``with time_limit(per_call=2):`` the checks inside use these limits."""
    old = dict(_LIMITS)
    set_time_limit(per_call, total)
    try:
        yield dict(_LIMITS)
    finally:
        _LIMITS.update(old)


class _TookTooLong(BaseException):
    """Raised inside the student's code when its time is up (a BaseException, so
    that a student's ``except Exception`` cannot swallow it)."""


@contextmanager
def _deadline(seconds: float):
    """Interrupt the code in the block after ``seconds``.

    In the main thread on Unix (a Jupyter kernel) a SIGALRM timer raises
    :class:`_TookTooLong` wherever the student's code is, even in
    ``while True: pass`` or ``time.sleep``.  Elsewhere (Windows) a watchdog
    thread interrupts the main thread.  In other threads no limit is possible
    and none is applied.
    """
    if threading.current_thread() is not threading.main_thread() or seconds <= 0:
        yield
        return
    if hasattr(signal, "setitimer"):
        def _alarm(signum, frame):
            raise _TookTooLong()
        old = signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, seconds)
        try:
            yield
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old)
        return
    fired, done = threading.Event(), threading.Event()

    def _watch():
        if not done.wait(seconds):
            fired.set()
            _thread.interrupt_main()

    threading.Thread(target=_watch, daemon=True).start()
    try:
        yield
    except KeyboardInterrupt:
        if fired.is_set():
            raise _TookTooLong() from None
        raise
    finally:
        done.set()


def safe_repr(value, limit: int = MAX_SHOWN) -> str:
    """``repr(value)`` shortened to ``limit`` characters; never raises (a student's
    object may have a ``__repr__`` that raises or never ends)."""
    try:
        with _deadline(2.0):
            text = repr(value)
    except (_TookTooLong, Exception, SystemExit):  # noqa: BLE001
        text = f"<a {type(value).__name__} whose repr() failed>"
    return _clip(text, limit)


def _clip(text, limit: int) -> str:
    try:
        text = str(text)
    except Exception:  # noqa: BLE001
        text = "<text that cannot be shown>"
    if len(text) > limit:
        text = text[:limit] + f" ... ({len(text) - limit} more characters)"
    return text


# ============================================================================ the runner
def _indent(text: str, n: int) -> str:
    pad = " " * n
    return "\n".join(pad + ln if ln else ln for ln in text.splitlines())


def block(label: str, text: str, n: int = 2) -> str:
    """``label: text`` on one line, or the label and the text indented below it.

    Examples
    --------
    >>> print(block("expected", "[1 2]\\n[3 4]"))
      expected:
          [1 2]
          [3 4]
    """
    if "\n" in text:
        return " " * n + f"{label}:\n" + _indent(text, n + 4)
    return " " * n + f"{label}: {text}"


def _copy_args(args: tuple) -> tuple:
    # every call gets its own copies: a student's function that changes its
    # arguments (a matrix, a robot's parts) cannot change the next case or the library
    out = []
    for a in args:
        if isinstance(a, np.ndarray):
            a = a.copy()
        elif not callable(a):
            try:
                a = copy.deepcopy(a)
            except Exception:  # noqa: BLE001 - objects that cannot be copied are passed as they are
                pass
        out.append(a)
    return tuple(out)


def _fn_name(fn) -> str:
    return getattr(fn, "__name__", type(fn).__name__)


def _not_implemented(name: str, fname: str, n: int) -> CheckReport:
    text = (f"{name}: {fname} is not implemented yet (0 of {n} cases checked).\n"
            "  Replace `raise NotImplementedError()` with your code, run that cell, "
            "then run the check again.")
    print(text)
    return CheckReport(name, 0, n, None, "not implemented", text)


def report_not_set(name: str, what: str, hint: str, n: int = 1) -> CheckReport:
    """Print and return the "not set yet" report of an exercise that asks for a value."""
    text = f"{name}: {what} is not set yet (0 of {n} cases checked).\n  {hint}"
    print(text)
    return CheckReport(name, 0, n, None, "not implemented", text)


def run(name: str, student, cases: list[Case], *, call: Callable | None = None,
        draw: bool = True) -> CheckReport:
    """Run ``student`` on every case, print the report and return it.

    The student's code runs under a time limit (:func:`set_time_limit`: 10 s a
    call and 60 s a check by default), its exceptions (``SystemExit`` too) are
    reported and never raised, a generator or an answer whose ``repr`` fails is
    reported, and the report is kept short whatever the answer's size.

    Parameters
    ----------
    name : str
        The checker's name, the first word of the report.
    student : callable
        The student's function.
    cases : list of Case
    call : callable, optional
        ``call(student, args)`` returns the answer of one case; by default
        ``student(*args)``.  It may raise :class:`BadAnswer`.
    draw : bool
        Draw the first failing case, when it can be drawn.

    Returns
    -------
    CheckReport
    """
    if not callable(student):
        text = (f"{name}: give the check your function itself, e.g. {name}(my_function) "
                f"(got {safe_repr(student, 80)}, which cannot be called).")
        print(text)
        return CheckReport(name, 0, len(cases), text, "failed", text)
    call = call or (lambda fn, args: fn(*args))
    fname = _clip(_fn_name(student), 80)
    n = len(cases)
    per_call, total = _LIMITS["per_call"], _LIMITS["total"]
    t_start = time.monotonic()
    n_passed, failure, fail_case, fail_answer = 0, None, None, None
    for i, case in enumerate(cases, start=1):
        answer, problem, have_answer = None, None, False
        left = total - (time.monotonic() - t_start)
        if left <= 0:
            text = (f"{name}: {n_passed} of {n} cases passed, then the check stopped: your code took "
                    f"longer than {total:g} s in total (the limit of one check; see "
                    "scara_lib.exercises.set_time_limit).")
            if failure is not None:
                text += "\n" + failure
            print(text)
            return CheckReport(name, n_passed, n, failure or text, "failed", text)
        limit = min(per_call, left)
        try:
            with _deadline(limit):
                answer = call(student, _copy_args(case.args))
                if isinstance(answer, Iterator):
                    raise BadAnswer(f"your function returned a {type(answer).__name__} (an iterator, "
                                    "e.g. from `yield` or a generator expression); return the answer "
                                    "itself: a number, a list or an array")
                have_answer = True
                problem = case.verify(answer)
        except _TookTooLong:
            problem = (f"your code took longer than {limit:g} s on this case (a loop that never ends? "
                       "see scara_lib.exercises.set_time_limit to allow more)")
        except BadAnswer as exc:
            problem = _clip(exc, 600)
        except NotImplementedError:
            if not have_answer:
                return _not_implemented(name, fname, n)
            problem = "your answer could not be checked (NotImplementedError)"
        except SystemExit as exc:
            problem = f"your code called exit() / raised SystemExit({_clip(exc.code, 60)!s})"
        except KeyboardInterrupt:
            raise  # the student pressed stop: stop the check too
        except Exception as exc:  # the student's code failed: report, do not raise
            if have_answer:
                problem = f"your answer could not be checked ({type(exc).__name__}: {_clip(exc, 300)})"
            else:
                problem = _describe_exception(exc)
        if problem is None:
            n_passed += 1
            continue
        if failure is None:
            lines = [f"First failing case: case {i} of {n}, {case.label}"]
            lines += [block(k, v) for k, v in case.inputs]
            lines.append(block("expected", case.expected))
            if have_answer:
                try:
                    with _deadline(2.0):
                        shown = _clip(case.show(answer), MAX_SHOWN)
                except (_TookTooLong, Exception, SystemExit):  # noqa: BLE001
                    shown = safe_repr(answer)
                lines.append(block("your answer", shown))
            lines.append(block("problem", _clip(problem, 1000)))
            failure, fail_case, fail_answer = "\n".join(lines), case, (answer if have_answer else None)
            failure = _clip(failure, MAX_REPORT)
    if failure is None:
        text = f"{name}: all {n} cases passed. Well done!" if n > 1 else f"{name}: the case passed. Well done!"
        status = "passed"
    else:
        text = f"{name}: {n_passed} of {n} cases passed.\n{failure}"
        status = "failed"
    print(text)
    if failure is not None and draw and fail_case.draw is not None:
        try:
            with _deadline(5.0):
                fail_case.draw(fail_answer)
        except (_TookTooLong, Exception):  # noqa: BLE001
            pass  # a drawing is a bonus; never let it hide the report
    return CheckReport(name, n_passed, n, failure, status, text)


# ============================================================================ formatting
def fmt_cell(cell) -> str:
    """``(1, 2, 3)``: a cell (or any tuple of integers) as shown in the reports.

    Examples
    --------
    >>> fmt_cell(np.array([0, 4, 1]))
    '(0, 4, 1)'
    """
    return "(" + ", ".join(str(int(v)) for v in cell) + ")"


def fmt_cells(cells, limit: int = 12) -> str:
    """A list of cells, the first ``limit`` of them shown."""
    cells = list(cells)
    shown = ", ".join(fmt_cell(c) for c in cells[:limit])
    more = f", ... ({len(cells)} cells)" if len(cells) > limit else ""
    return "[" + shown + more + "]"


def fmt_matrix(a) -> str:
    """A 2-D matrix in full; a 3-D one layer ``h`` by layer."""
    a = np.asarray(a)
    if a.ndim == 3:
        return "\n".join(f"layer h = {h}:\n" + fmt_matrix(a[..., h]) for h in range(a.shape[2]))
    return np.array2string(a, separator=" ", max_line_width=200, threshold=10**6)


def fmt_num(v) -> str:
    """A number with its sign and six decimals."""
    return f"{float(v):+.6f}"


def as_cells(answer, ndim: int, what: str = "path") -> list[tuple]:
    """A list of integer cells from a list of tuples/lists or an (N, ndim) array.

    Raises
    ------
    BadAnswer
        When ``answer`` is not a list of cells of ``ndim`` integers each.
    """
    try:
        arr = np.asarray(answer)
    except Exception:
        raise BadAnswer(f"your {what} is not a list of cells") from None
    if arr.ndim == 1 and arr.size == 0:
        return []
    if arr.ndim != 2 or arr.shape[1] != ndim:
        raise BadAnswer(f"your {what} should be a list of cells of {ndim} integers each "
                        f"(got an array of shape {arr.shape})")
    if not np.issubdtype(arr.dtype, np.number) or not np.all(np.equal(np.mod(arr, 1), 0)):
        raise BadAnswer(f"your {what} should hold integer cell indices")
    return [tuple(int(v) for v in row) for row in arr]


def inside(cell, shape) -> bool:
    """True when every index of ``cell`` lies in ``0 .. n - 1`` of ``shape``."""
    return all(0 <= v < n for v, n in zip(cell, shape))


def values_problem(expected, got) -> str | None:
    """Why the filled matrix ``got`` differs from ``expected`` (None if it does not).

    The checks of the fill (notebook 01) and of the footprint fill (notebook 02).

    Raises
    ------
    BadAnswer
        When ``got`` has the wrong shape or does not hold numbers.
    """
    got = np.asarray(got)
    if got.shape != expected.shape:
        raise BadAnswer(f"your matrix has shape {got.shape}, the world has shape {expected.shape}")
    if not np.issubdtype(got.dtype, np.number):
        raise BadAnswer("your matrix should hold integers")
    diff = np.argwhere(got != expected)
    if len(diff) == 0:
        return None
    cells = [tuple(int(v) for v in d) for d in diff]
    first = cells[0]
    return (f"{len(cells)} cell{'s' if len(cells) != 1 else ''} differ, e.g. {fmt_cell(first)} holds "
            f"{int(got[first])} instead of {int(expected[first])}; all differing cells: "
            f"{fmt_cells(cells, 8)}")


# =============================================================================== drawing
def _can_draw() -> bool:
    backend = matplotlib.get_backend().lower()
    return "inline" in backend or "ipympl" in backend or "widget" in backend


def draw_paths(values, expected, yours, title):
    """The matrix with the expected path and the student's path (notebooks only)."""
    if not _can_draw():
        return
    # pyplot is imported only here, when a figure is drawn: importing it sets up a
    # backend, and the package must import (and the checks run) without a display
    import matplotlib.pyplot as plt
    v = np.asarray(values)
    fig, ax = plt.subplots(figsize=(0.45 * v.shape[1] + 1.6, 0.45 * v.shape[0] + 1.0))
    shade = np.where(v == OBSTACLE, 0.25, np.where(v == DESTINATION, 0.75, 1.0))
    ax.imshow(shade, cmap="gray", vmin=0, vmax=1)
    for (r, c), x in np.ndenumerate(v):
        ax.text(c, r, str(int(x)), ha="center", va="center", fontsize=7, color="0.35")
    for path, style, label in ((expected, "-", "a right path"), (yours, "--", "your path")):
        p = [q for q in path if inside(q, v.shape)]
        if p:
            p = np.array(p)
            ax.plot(p[:, 1], p[:, 0], style, lw=2.2, label=label)
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8)
    plt.show()
