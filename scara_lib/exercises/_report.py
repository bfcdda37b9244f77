"""The report machinery shared by every checker.

A checker builds a list of :class:`Case` objects and hands them to :func:`run`,
which calls the student's function on each case, judges the answers, prints the
report and returns a :class:`CheckReport`.  An exception in the student's code is
caught and described with the line of the student's code where it happened;
``NotImplementedError`` (the stub of the student release) gives a friendly
"not implemented yet".  The student's code runs under a time limit that it cannot
beat: in a forked child process killed at the deadline where the system can fork,
else in this process under :func:`_deadline` (see :func:`run`).  This module also
holds the rules for answers that are numbers (:func:`as_real`, :func:`as_integer`,
:func:`as_reals`), the formatting of cells, matrices and numbers used in the
reports, and the drawing of a failing path.
"""
from __future__ import annotations

import builtins
import contextlib
import copy
import decimal
import faulthandler
import functools
import gc
import io
import math
import numbers
import os
import pickle
import re
import signal
import sys
import sysconfig
import threading
import time
import traceback
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import matplotlib
import numpy as np

from .. import _checks
from ..floodfill import DESTINATION, OBSTACLE

__all__ = ["CheckReport", "Case", "BadAnswer", "run", "report_not_set", "set_time_limit", "time_limit",
           "safe_repr", "as_real", "as_integer", "as_reals", "block", "fmt_cell", "fmt_cells",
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
        """True when every case passed (and there was at least one)."""
        return self.status == "passed" and self.n_passed == self.n_cases > 0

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
    ok = [v if math.isfinite(v) and v > 0 else None for v in parts]
    per = ok[0] if ok and ok[0] is not None else 10.0
    total = ok[1] if len(ok) > 1 and ok[1] is not None else max(60.0, per)
    return per, total


_LIMITS = dict(zip(("per_call", "total"), _limits_from_env()))
#: largest report text (characters): a huge answer must not flood the notebook
MAX_REPORT = 4000
MAX_SHOWN = 1200
#: most characters of what the student's code prints (per stream) that a check passes on
MAX_PRINTED = 20000


def set_time_limit(per_call: float | None = None, total: float | None = None) -> dict:
    """Change how long a self-check lets the student's code run (seconds).

    ``per_call``: one call of the student's function (default 10 s);
    ``total``: all the calls of one check together (default 60 s).  ``None``
    keeps a value.  The defaults can also be set with the environment variable
    ``SCARA_CHECK_TIME_LIMIT="10,60"``.  Returns the limits now in force.

    The limit holds whatever the student's code does (see :func:`run`): on Linux
    and macOS the code runs in a child process that is killed at the deadline.

    Examples
    --------
    >>> old = set_time_limit()
    >>> set_time_limit(per_call=5)["per_call"]
    5.0
    >>> _ = set_time_limit(**old)
    """
    for key, v in (("per_call", per_call), ("total", total)):
        if v is not None:
            # a real number (numpy scalars too), never a bool: np.bool_ is not a numbers.Real
            if isinstance(v, bool) or not isinstance(v, numbers.Real) or not 0 < float(v) < math.inf:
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
    that a student's ``except Exception`` cannot swallow it).  Every deadline raises
    a subclass of its own, so that nested deadlines tell theirs from another's."""


# ------------------------------------------------------------- the in-process limit
# Used where no child process can be forked (Windows), for the library's own
# bounded steps (drawing a failing case) and, inside a check's child process, for
# showing an answer.  Its limits are documented in _deadline.
def _noop():
    pass


_HERE = _noop.__code__.co_filename
_CONTEXTLIB = contextlib.contextmanager.__code__.co_filename
_RETRY = 0.05      # seconds between two interrupts once a deadline has passed
_EPS = 1e-3        # a timer may fire this much early


def _ours(frame) -> bool:
    """A frame of this module (the runner) or of contextlib: never interrupted by a deadline."""
    name = frame.f_code.co_filename
    return name == _HERE or name == _CONTEXTLIB


def _call_handler(handler, signum, frame) -> None:
    """Do what ``handler`` (a value of ``signal.getsignal``) does when ``signum`` arrives."""
    if callable(handler):
        handler(signum, frame)
    elif handler == signal.SIG_DFL:
        signal.signal(signum, signal.SIG_DFL)
        signal.raise_signal(signum)


class _KillSwitch:
    """After a deadline: at the next line of code outside this module, raise again.

    A bare ``except:`` around ``time.sleep`` swallows the interrupt; with the switch
    on, the next line it runs (its ``except:`` line) raises again, from inside the
    handler, so the exception leaves that ``try`` and its loop.  Python removes a
    trace function that raised, so the deadline's handler turns the switch on again
    at each later interrupt (every _RETRY s).  What it cannot end: a catch-all
    nested in another catch-all (the outer one catches the second exception, and
    the next interrupt lands in the inner ``try`` again).
    """

    def __init__(self, expired: type):
        self.expired, self.on, self.saved, self.old_trace = expired, False, [], None
        # Made when the block is entered (in the limit's generator, under contextlib's
        # __enter__): the frames that opened the block, which stay on the stack below it.
        # A deadline stops the code inside the block, never the code that opened it: a
        # raise at the ``with`` line itself, as the block ends, would skip the limit's own
        # exit (its handler and its watchdog would outlive the block).
        # The frames themselves are held, not only their ids: a frame that ends gives its
        # id to the next one made (contextlib's __enter__ frame, to the student's).
        frame, self.outer = sys._getframe(2), {}
        while frame is not None:
            self.outer[id(frame)] = frame
            frame = frame.f_back

    def spares(self, frame) -> bool:
        """True for a frame no deadline interrupts: the runner's, contextlib's, or one that
        opened the block."""
        return _ours(frame) or self.outer.get(id(frame)) is frame

    def arm(self, frame) -> None:
        if not self.on:
            self.on, self.old_trace = True, sys.gettrace()
        sys.settrace(self._global)
        saved = {id(f) for f, _ in self.saved}
        # the frames already running inside the block need their own hook
        while frame is not None and self.outer.get(id(frame)) is not frame:
            if id(frame) not in saved:
                self.saved.append((frame, frame.f_trace))
            frame.f_trace = self._local
            frame = frame.f_back

    def _global(self, frame, event, arg):
        return self._local

    def _local(self, frame, event, arg):
        if self.on and event == "line" and not self.spares(frame):
            raise self.expired()
        return self._local

    def disarm(self) -> None:
        self.outer = {}                         # the block ends: its callers' frames are let go
        if not self.on:
            return
        self.on = False
        sys.settrace(self.old_trace)
        for f, t in self.saved:
            f.f_trace = t
        self.saved.clear()


@contextmanager
def _alarm_limit(seconds: float, expired: type):
    """The limit as a SIGALRM timer (the main thread on Unix); the caller's own timer and
    handler are given back exactly, and the caller's alarm, if it falls due inside the
    block, still fires at its time and runs the caller's handler."""
    now = time.monotonic()
    end = now + seconds
    # stopping the caller's timer and reading it is one call, so no alarm is lost in between
    c_delay, c_interval = signal.setitimer(signal.ITIMER_REAL, 0)
    c_end = now + c_delay if c_delay > 0 else None
    c_handler = signal.getsignal(signal.SIGALRM)
    state = {"expired": False, "exiting": False, "c_end": c_end}
    switch = _KillSwitch(expired)

    def arm():
        t = time.monotonic()
        nxt = t + _RETRY if state["expired"] else end
        if state["c_end"] is not None:
            nxt = min(nxt, state["c_end"])
        signal.setitimer(signal.ITIMER_REAL, max(nxt - t, 1e-6))

    def handler(signum, frame):
        if state["exiting"]:
            return
        t = time.monotonic()
        due = state["c_end"]
        if due is not None and t >= due - _EPS:
            # the caller's alarm: its handler runs now, as it would have without this block
            state["c_end"] = due + c_interval if c_interval > 0 else None
            arm()
            _call_handler(c_handler, signum, frame)
        if t < end - _EPS:
            arm()                               # not this block's deadline yet
            return
        state["expired"] = True
        arm()                                   # and again every _RETRY s until the block ends
        if switch.spares(frame):                # the runner itself: the next interrupt will do
            return
        switch.arm(frame)
        raise expired()

    signal.signal(signal.SIGALRM, handler)
    try:
        arm()
        yield
    finally:
        state["exiting"] = True
        switch.disarm()
        signal.setitimer(signal.ITIMER_REAL, 0)
        # signal.signal runs a pending handler first: ours, which now does nothing
        signal.signal(signal.SIGALRM, c_handler)
        if state["c_end"] is not None:
            signal.setitimer(signal.ITIMER_REAL, max(state["c_end"] - time.monotonic(), 1e-6), c_interval)


def _interrupt_main_thread() -> None:
    """A real SIGINT for the main thread, which also wakes it from ``time.sleep``
    (``_thread.interrupt_main`` only sets Python's flag; on Windows the C handler that
    ``raise_signal`` runs sets the event ``time.sleep`` waits on)."""
    if hasattr(signal, "pthread_kill"):
        signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)
    else:
        signal.raise_signal(signal.SIGINT)


@contextmanager
def _interrupt_limit(seconds: float, expired: type):
    """The limit as a watchdog thread that interrupts the main thread (Windows: no SIGALRM).

    The watchdog sends SIGINT to the main thread (:func:`_interrupt_main_thread`), which
    runs our SIGINT handler there; a real Ctrl+C still reaches the caller's handler.
    """
    c_handler = signal.getsignal(signal.SIGINT)
    state = {"expired": False, "exiting": False}
    switch = _KillSwitch(expired)
    lock, done = threading.Lock(), threading.Event()

    def handler(signum, frame):
        if state["exiting"]:
            return
        if not state["expired"]:
            _call_handler(c_handler, signum, frame)     # not ours: the student pressed stop
            return
        if switch.spares(frame):
            return
        switch.arm(frame)
        raise expired()

    def watch():
        if done.wait(seconds):
            return
        state["expired"] = True
        while True:
            with lock:
                if done.is_set():
                    return
                _interrupt_main_thread()
            if done.wait(_RETRY):
                return

    signal.signal(signal.SIGINT, handler)
    threading.Thread(target=watch, daemon=True, name="scara-check-deadline").start()
    try:
        yield
    finally:
        state["exiting"] = True
        # the switch first: while it is on, any Python code outside this module (Event.set
        # is threading.py's) would raise the deadline here and skip the rest of this exit
        switch.disarm()
        with lock:
            done.set()
        signal.signal(signal.SIGINT, c_handler)   # a pending interrupt reaches ours first


@contextmanager
def _async_limit(seconds: float, expired: type):
    """The limit in a thread other than the main one (no signals there): a watchdog raises
    ``expired`` in this thread asynchronously, again every _RETRY s until the block ends."""
    try:
        import ctypes
        set_async = ctypes.pythonapi.PyThreadState_SetAsyncExc
    except (ImportError, AttributeError):       # not CPython: no limit is possible here
        yield
        return
    tid = ctypes.c_ulong(threading.get_ident())
    lock, done = threading.Lock(), threading.Event()
    ended: list[None] = []      # the block's end, set by one C call (list.append)

    def watch():
        if done.wait(seconds):
            return
        while True:
            with lock:
                if ended:
                    return
                set_async(tid, ctypes.py_object(expired))
            if done.wait(_RETRY):
                return

    threading.Thread(target=watch, daemon=True, name="scara-check-deadline").start()
    try:
        yield
    finally:
        # A sent exception is raised at this thread's next check of the eval breaker, which
        # may be right after any call below (``threading.Event.set`` is Python code: even
        # inside it).  So the end is marked first, by a C call that completes before any
        # check, and every raise that can still come is inside a ``try``: the one pending
        # when the block ended, and one the watchdog sent after its last look (waiting for
        # its lock makes sure that send is done).  Had the end been marked later, an
        # exception raised before it would leave the watchdog sending to this thread id
        # for good (and CPython gives a dead thread's id to a new thread).
        try:
            ended.append(None)
            with lock:
                pass
            _noop()                             # one still pending is raised here at the latest
        except expired:                         # (clearing it with SetAsyncExc(NULL) would leave
            try:                                # Python 3.11's eval breaker set: a hang)
                with lock:
                    pass
                _noop()
            except expired:
                pass
        done.set()                              # wakes the watchdog (it would stop at its next look)


@contextmanager
def _deadline(seconds: float | None):
    """Interrupt the code in the block after ``seconds``, in this process.

    Yields the exception class the block is interrupted with (a subclass of
    :class:`_TookTooLong` of its own: catch it with ``isinstance``).  ``None`` or
    ``0``: no limit.  The best a process can do to itself:

    * Main thread on Unix: a SIGALRM timer, fired again every 50 ms once the
      deadline has passed; the caller's timer and handler are given back exactly
      (its alarm still fires at its own time, with its own handler).
    * Main thread elsewhere (Windows): a watchdog thread that sends SIGINT to the
      main thread, again every 50 ms; a real Ctrl+C still reaches the caller.
    * In both, once the deadline has passed, the next line of code outside this
      module raises again (:class:`_KillSwitch`), so that a bare ``except:`` loop
      around ``time.sleep`` or a busy loop is ended too.
    * Other threads: the exception is raised asynchronously in the thread, again
      every 50 ms (``PyThreadState_SetAsyncExc``).

    What it cannot stop, and why a check runs the student's code in a child
    process wherever it can (:func:`run`): a catch-all nested in another
    catch-all (each interrupt is caught by one of them); code that never returns
    to Python (a long computation in C); in a thread other than the main one, a
    blocking call (``time.sleep(60)`` runs to its end) and any catch-all loop;
    on Python 3.10, a loop whose body is a ``try`` with no call in it
    (``while True: try: x += 1 except Exception: pass``): its interpreter checks for
    signals and asynchronous exceptions at no instruction of such a loop (the jump
    back lands on ``SETUP_FINALLY``, where it never checks; 3.11's zero-cost ``try``
    removed that instruction).  The caller's own trace function (a debugger,
    coverage) is set aside once the deadline has passed, until the block ends.
    """
    expired = type("_TookTooLong", (_TookTooLong,), {})
    if seconds is None or not seconds > 0:
        yield expired
        return
    seconds = min(float(seconds), 1e6)
    if threading.current_thread() is threading.main_thread():
        if hasattr(signal, "setitimer") and signal.getsignal(signal.SIGALRM) is not None:
            limit = _alarm_limit
        elif signal.getsignal(signal.SIGINT) is not None:
            limit = _interrupt_limit
        else:
            limit = _async_limit
    else:
        limit = _async_limit
    with limit(seconds, expired):
        yield expired


# ------------------------------------------------------------ the child process
# A check runs the student's code in a forked child process (POSIX): the parent
# waits on a pipe with a timeout and kills the child (SIGKILL, its whole process
# group) at the deadline, which no code in the child can prevent or delay.  The
# child runs the cases one after another; it marks each case it starts in memory
# shared with the parent, and sends a message only for a case that fails, with
# just what the report needs (texts made in the child): nothing of the student's
# has to be pickled, and no student code runs in the caller's process.
_FORK = hasattr(os, "fork") and os.environ.get("SCARA_CHECK_FORK", "1").strip() != "0"
_IN_CHILD = False          # True in a check's child process
_TIMEOUT = ("timeout",)
_SHOW_WAIT = 6.0           # s for a failing answer to be shown (2 s show, 2 s repr, pickling)
_MAX_BLOB = 8 * 2 ** 20    # largest answer sent back to be drawn (bytes)

#: what an answer sent back to be drawn may hold (nothing that runs code when loaded)
_SAFE_GLOBALS = frozenset(
    [("builtins", n) for n in ("list", "tuple", "dict", "set", "frozenset", "int", "float", "complex",
                               "bool", "str", "bytes", "bytearray", "slice", "range")]
    + [(m, n) for m in ("numpy.core.multiarray", "numpy._core.multiarray") for n in ("_reconstruct", "scalar")]
    + [(m, "_frombuffer") for m in ("numpy.core.numeric", "numpy._core.numeric")]
    + [("numpy", "ndarray"), ("numpy", "dtype"),
       ("scara_lib.kinematics", "Elbow"), ("scara_lib.kinematics", "IKReason")])


class _SafeUnpickler(pickle.Unpickler):
    def find_class(self, module, name):
        if (module, name) in _SAFE_GLOBALS or (module == "numpy.dtypes" and name.endswith("DType")):
            return super().find_class(module, name)
        raise pickle.UnpicklingError(f"{module}.{name} is not sent back by a check")


def _loads(data: bytes):
    return _SafeUnpickler(io.BytesIO(data)).load()


class _Pipe:
    """One end of an ``os.pipe``: length-prefixed messages (multiprocessing.connection's
    framing without its import, 15 ms in a fresh kernel)."""

    def __init__(self, fd: int):
        self.fd = fd

    def send_bytes(self, data: bytes) -> None:
        view = memoryview(len(data).to_bytes(8, "little") + data)
        while view:
            view = view[os.write(self.fd, view):]

    def _read(self, n: int) -> bytes:
        parts, left = [], n
        while left:
            chunk = os.read(self.fd, min(left, 1 << 20))
            if not chunk:
                raise EOFError
            parts.append(chunk)
            left -= len(chunk)
        return b"".join(parts)

    def recv_bytes(self) -> bytes:
        return self._read(int.from_bytes(self._read(8), "little"))

    def poll(self, timeout: float) -> bool:
        """True when a message (or the end of the pipe) can be read."""
        import select
        p = select.poll()
        p.register(self.fd, select.POLLIN)
        return bool(p.poll(max(0, math.ceil(timeout * 1000))))

    def close(self) -> None:
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1


# The child's progress, in memory shared with the parent: one aligned 64-bit word (so
# that it is written and read whole), the case in the high 16 bits, the time it
# started (µs since the child was made) in the low 48.
_T_BITS, _T_MASK = 48, (1 << 48) - 1
_MAX_CASES = 1 << 15


def _now_us() -> int:
    return time.monotonic_ns() // 1000


class _Sender:
    """The child's end of the pipe: messages, what the student's code prints, and its
    progress (the case it runs now, since when), written to memory shared with the
    parent, so that a case that passes costs no message and no wake-up."""

    def __init__(self, conn, mem, base_us: int):
        self.conn, self.pid, self.lock = conn, os.getpid(), threading.RLock()
        self.word, self.base_us = memoryview(mem).cast("q"), base_us
        self.buf = {"out": [], "err": []}
        self.sent = {"out": 0, "err": 0}

    def progress(self, k: int) -> None:
        """Case ``k`` starts now (after any message about the case before).

        What the code printed in the cases before is sent first: the parent takes a
        case as passed once the word says the next one runs, and may kill this child
        at any moment after that (the last case, a later case's deadline), so text
        still held here would be lost, or printed after the report.
        """
        if os.getpid() != self.pid:             # a process forked by the student's code
            os._exit(0)
        with self.lock:
            self._flush()
        self.word[0] = (k << _T_BITS) | ((_now_us() - self.base_us) & _T_MASK)

    def __call__(self, *msg) -> None:
        with self.lock:
            self._flush()
            self._send(msg)

    def _send(self, msg) -> None:
        if os.getpid() != self.pid:             # a process forked by the student's code
            os._exit(0)
        self.conn.send_bytes(pickle.dumps(msg, protocol=4))

    def write(self, kind: str, text: str) -> None:
        with self.lock:
            left = MAX_PRINTED - self.sent[kind]
            if left <= 0:
                return
            if len(text) >= left:
                text = text[:left] + "\n... (more of what your code printed is not shown)\n"
            self.sent[kind] += len(text)
            self.buf[kind].append(text)
            # line-buffered, as a terminal is: a line the code printed just before it hung
            # must reach the caller before the child is killed at its deadline
            if "\n" in text or sum(map(len, self.buf[kind])) > 2000:
                self._flush()

    def _flush(self) -> None:
        for kind, parts in self.buf.items():
            if parts:
                text = "".join(parts)
                parts.clear()
                self._send((kind, text))


class _Capture(io.TextIOBase):
    """``sys.stdout`` / ``sys.stderr`` of the child: passed on to the caller's own."""

    def __init__(self, send: _Sender, kind: str):
        super().__init__()
        self._send, self._kind = send, kind

    @property
    def encoding(self):
        return "utf-8"

    def writable(self):
        return True

    def write(self, text):
        if not isinstance(text, str):
            raise TypeError(f"write() argument must be str, not {type(text).__name__}")
        self._send.write(self._kind, text)
        return len(text)

    def flush(self):
        with self._send.lock:
            self._send._flush()


def _no_input(prompt=""):
    raise EOFError("input() cannot be used while a self-check runs your function")


def _child_main(reader, writer, mem, base_us: int, body, leader: bool) -> None:
    """The forked child: run ``body(send)``, then end without running any of the parent's
    clean-up (``os._exit``: no atexit handlers, no flushing of the parent's buffers)."""
    global _IN_CHILD
    code = 0
    try:
        reader.close()
        if leader:                              # one process group for everything under it
            try:
                os.setpgid(0, 0)
            except OSError:
                pass
        _IN_CHILD = True
        # a crash of the student's code here is the report's to tell ("killed by SIGSEGV"):
        # the parent's fault handler (pytest's, ipykernel's) would print a C-level dump of
        # this copy's frames into the parent's terminal as well
        faulthandler.disable()
        gc.freeze()                             # the parent's objects: no copy-on-write by the gc
        try:
            signal.set_wakeup_fd(-1)            # the parent's event loop (Jupyter) is not ours
        except (ValueError, OSError):
            pass
        send = _Sender(writer, mem, base_us)
        sys.stdout, sys.stderr = _Capture(send, "out"), _Capture(send, "err")
        # nothing to read: in a kernel, input() would use the kernel's sockets from this copy
        sys.stdin, builtins.input = io.StringIO(), _no_input
        body(send)
        with send.lock:
            send._flush()
    except BaseException:  # noqa: BLE001 - the child must end here, whatever happened
        code = 1
    finally:
        os._exit(code)


_UNREAPED: list[int] = []   # children killed but not yet waited for (reaped at the next fork)


def _reap_old() -> None:
    for pid in list(_UNREAPED):
        try:
            done, _ = os.waitpid(pid, os.WNOHANG)
        except ChildProcessError:
            done = pid
        if done:
            _UNREAPED.remove(pid)


class _Child:
    """A forked process that runs ``body(send)``; :meth:`read` returns its messages and
    :meth:`progress` the case it runs (``start`` until it says otherwise)."""

    def __init__(self, body: Callable, start: int = 0):
        import mmap
        _reap_old()
        mem = mmap.mmap(-1, mmap.PAGESIZE)      # anonymous, shared with the child
        word, base_us = memoryview(mem).cast("q"), _now_us()
        word[0] = start << _T_BITS
        r, w = os.pipe()
        reader, writer = _Pipe(r), _Pipe(w)
        leader = not _IN_CHILD
        try:
            with warnings.catch_warnings():
                # Python 3.12+ warns (DeprecationWarning) that fork() in a process with
                # threads may deadlock the child, if the child takes a lock that another
                # thread held at the fork.  A Jupyter kernel always has threads (IOPub,
                # heartbeat, control), so the warning would be printed in the notebook at
                # every check.  The child here runs the student's function and this
                # module's code, with stdout/stderr replaced first and none of the kernel's
                # sockets touched; and a child that did hang is killed at the deadline like
                # a slow answer.  So the warning is silenced, for this one call only.
                warnings.filterwarnings("ignore", message=r".*fork\(\)", category=DeprecationWarning)
                pid = os.fork()
        except BaseException:
            reader.close()
            writer.close()
            word.release()
            mem.close()
            raise
        if pid == 0:
            _child_main(reader, writer, mem, base_us, body, leader)     # never returns
        writer.close()
        if leader:
            try:
                os.setpgid(pid, pid)            # set on both sides: no kill can come before it
            except OSError:
                pass
        self.pid, self.conn, self.mem, self.leader, self.alive = pid, reader, mem, leader, True
        self.word, self.base_us = word, base_us

    def progress(self) -> tuple[int, float]:
        """``(k, t)``: the child runs case ``k`` since ``time.monotonic() == t``."""
        w = self.word[0]
        return w >> _T_BITS, (self.base_us + (w & _T_MASK)) / 1e6

    def read(self, timeout: float):
        """The next message within ``timeout`` s (None if none came; ``("eof",)`` when the
        child closed its pipe); what the child printed is written out meanwhile."""
        end = time.monotonic() + timeout
        while True:
            left = end - time.monotonic()
            if not self.conn.poll(max(0.0, min(left, 3600.0))):
                if left <= 0:
                    return None
                continue
            try:
                msg = _loads(self.conn.recv_bytes())
                kind = msg[0]
            except Exception:  # noqa: BLE001 - EOF: the child ended (or wrote garbage)
                return ("eof",)
            if kind in ("out", "err"):
                stream = sys.stdout if kind == "out" else sys.stderr
                try:
                    stream.write(msg[1])
                except Exception:  # noqa: BLE001 - a closed or odd stream must not stop the check
                    pass
                continue
            return msg

    def wait(self, timeout: float):
        """The next message; ``_TIMEOUT``; or ``("died", status)`` when the child ended."""
        msg = self.read(timeout)
        if msg is None:
            return _TIMEOUT
        if msg[0] == "eof":
            return ("died", self.reap())
        return msg

    def reap(self):
        """The exit status of a child that closed its pipe (None if it had to be killed)."""
        for _ in range(200):
            try:
                pid, status = os.waitpid(self.pid, os.WNOHANG)
            except ChildProcessError:
                pid, status = self.pid, None
            if pid:
                self.alive = False
                self._kill()                    # whatever it started (still in its group)
                return status
            time.sleep(0.005)
        self._kill()                            # it closed the pipe and goes on: killed
        self.alive = False
        _UNREAPED.append(self.pid)
        return None

    def _kill(self) -> None:
        try:
            if self.leader:
                os.killpg(self.pid, signal.SIGKILL)
            elif self.alive:
                os.kill(self.pid, signal.SIGKILL)
        except OSError:
            if self.alive:
                try:
                    os.kill(self.pid, signal.SIGKILL)
                except OSError:
                    pass

    def close(self) -> None:
        """Kill the child and everything it started; it is reaped now or at the next fork
        (waiting for the system to tear it down would cost every check milliseconds)."""
        if self.alive:
            self._kill()
            self.alive = False
            try:
                done, _ = os.waitpid(self.pid, os.WNOHANG)
            except ChildProcessError:
                done = self.pid
            if not done:
                _UNREAPED.append(self.pid)
        self.conn.close()
        self.word.release()
        self.mem.close()


def _new_child(body: Callable, start: int = 0):
    """A :class:`_Child`, or None when this process cannot fork (then run here)."""
    if not _FORK:
        return None
    try:
        return _Child(body, start)
    except OSError:                             # out of processes or memory: the fallback
        return None


def _died_text(status) -> str:
    if status is not None and os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        try:
            name = signal.Signals(sig).name
        except ValueError:
            name = f"signal {sig}"
        return (f"the process running your code was killed by {name} (a crash in compiled code, "
                "or too much memory?)")
    code = os.WEXITSTATUS(status) if status is not None and os.WIFEXITED(status) else None
    how = f" with exit code {code}" if code is not None else ""
    return (f"your code ended the process running it{how} (os._exit() or the like) instead of "
            "returning an answer")


# ------------------------------------------------------------------- safe repr
_PLAIN = (int, float, complex, str, bytes, bool, type(None))


def _plain(value, depth: int = 0) -> bool:
    """A value whose ``repr`` is the interpreter's own (no code of the student's runs)."""
    t = type(value)
    if t in _PLAIN or isinstance(value, np.generic) and value.dtype.kind in "biufcUSmM":
        return True
    if t is np.ndarray:
        return value.dtype.kind in "biufcUSmM"
    if t in (tuple, list) and depth < 2 and len(value) <= 1000:
        return all(_plain(v, depth + 1) for v in value)
    return False


def _type_name(value) -> str:
    try:
        return _clip(type(value).__name__, 60)
    except Exception:  # noqa: BLE001
        return "object"


def _repr_here(value, limit: int) -> str:
    expired = None
    try:
        with _deadline(2.0) as expired:
            text = repr(value)
    except _TookTooLong as exc:
        if expired is None or not isinstance(exc, expired):
            raise
        text = f"<a {_type_name(value)} whose repr() failed>"
    except (Exception, SystemExit):  # noqa: BLE001
        text = f"<a {_type_name(value)} whose repr() failed>"
    return _clip(text, limit)


def safe_repr(value, limit: int = MAX_SHOWN) -> str:
    """``repr(value)`` shortened to ``limit`` characters; never raises and always
    returns (a student's object may have a ``__repr__`` that raises or never ends:
    it runs in a child process, where one can be stopped)."""
    if _plain(value):
        return _clip(repr(value), limit)
    if not _IN_CHILD:
        child = _new_child(lambda send: send("repr", _repr_here(value, limit)))
        if child is not None:
            try:
                msg = child.wait(3.0)
            finally:
                child.close()
            if msg[0] == "repr" and isinstance(msg[1], str):
                return msg[1]
            return f"<a {_type_name(value)} whose repr() failed>"
    return _repr_here(value, limit)


def _clip(text, limit: int) -> str:
    try:
        text = str(text)
    except Exception:  # noqa: BLE001
        text = "<text that cannot be shown>"
    if len(text) > limit:
        text = text[:limit] + f" ... ({len(text) - limit} more characters)"
    return text


# ============================================================ the student's answers
def _number_problem(ans) -> tuple[float | None, str]:
    """``(value, "")`` for a finite real number, else ``(None, why)``."""
    if isinstance(ans, (bool, np.bool_)):
        return None, " (True/False, not a number)"
    if isinstance(ans, (str, bytes)):
        return None, " (text: return the number itself)"
    if isinstance(ans, np.ndarray):
        if ans.ndim != 0:
            return None, f" (an array of shape {ans.shape})"
        return _number_problem(ans[()])
    try:
        if isinstance(ans, numbers.Real) or isinstance(ans, decimal.Decimal):
            v = float(ans)
        elif isinstance(ans, numbers.Complex):
            return None, " (a complex number)"
        elif type(ans).__module__.split(".")[0] == "sympy" and getattr(ans, "is_number", False):
            c = complex(ans.evalf())            # sympy.sqrt(2) * 0.02, pi / 4, ...
            if c.imag != 0 and not math.isnan(c.imag):
                return None, " (a complex number)"
            v = c.real
        else:
            return None, f" (a {_type_name(ans)})"
    except (OverflowError, ValueError, TypeError, ArithmeticError):
        return None, " (it has no finite float value)"
    if not math.isfinite(v):
        return None, " (not finite)"
    return v, ""


def as_real(ans, unit: str = "", *, what: str = "the answer") -> float:
    """``ans`` as a float when it is a finite real number, else :class:`BadAnswer`.

    Any real number type is accepted: Python's, numpy's (scalars and 0-d arrays),
    sympy's (``sympy.sqrt(2) * 0.02``), fractions and decimals; never a bool, a
    string, a complex number, NaN or an infinity.

    Examples
    --------
    >>> import sympy
    >>> round(as_real(sympy.sqrt(2) * 0.02), 6)
    0.028284
    >>> as_real("0.1", "metres")
    Traceback (most recent call last):
    ...
    scara_lib.exercises._report.BadAnswer: the answer should be a finite real number of metres, got '0.1' (text: return the number itself)
    """
    v, why = _number_problem(ans)
    if v is None:
        of = f" of {unit}" if unit else ""
        raise BadAnswer(f"{what} should be a finite real number{of}, got {safe_repr(ans, 120)}{why}")
    return v


def as_integer(ans, *, what: str = "the answer", kind: str = "a whole number") -> int:
    """``ans`` as an int when it is a whole real number (``3``, ``np.int64(3)``, ``3.0``,
    ``sympy.Integer(3)``), else :class:`BadAnswer` (``3.5``, ``"3"``, ``True``, NaN)."""
    if isinstance(ans, numbers.Integral) and not isinstance(ans, (bool, np.bool_)):
        return int(ans)
    v, why = _number_problem(ans)
    if v is None or v != math.floor(v):
        raise BadAnswer(f"{what} should be {kind}, got {safe_repr(ans, 120)}{why}")
    return int(v)


def as_reals(ans, n: int, unit: str = "", *, what: str = "the answer", names: str = "") -> np.ndarray:
    """``ans`` (a sequence or array of ``n`` values) as a float array of shape ``(n,)``; each
    value must be a finite real number (:func:`as_real`), else :class:`BadAnswer`."""
    count = {1: "one", 2: "two", 3: "three", 4: "four"}.get(n, str(n))
    head = f"{what} should be {count} numbers" + (f" ({', '.join(names)})" if names else "")
    if isinstance(ans, (str, bytes, dict, set, frozenset)) or ans is None:
        raise BadAnswer(f"{head}, got {safe_repr(ans, 120)}")
    try:
        arr = np.asarray(ans)
    except Exception:  # noqa: BLE001 - ragged lists, hostile sequences
        raise BadAnswer(f"{head}, got {safe_repr(ans, 120)}") from None
    flat = arr.reshape(-1)
    if flat.shape != (n,):
        raise BadAnswer(f"{head}, got shape {flat.shape}")
    if arr.dtype.kind in "iuf" and np.all(np.isfinite(flat)):
        return flat.astype(float)
    return np.array([as_real(v, unit, what=(names[i] if names else f"value {i}"))
                     for i, v in enumerate(flat.tolist())])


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


@dataclass
class _Outcome:
    """One case judged: ``kind`` is "ok", "failed", "timeout", "died" or "notimpl"."""

    kind: str
    problem: str | None = None
    have_answer: bool = False
    answer: Any = None
    type_name: str = ""
    detail: Any = None


def _plain_call(fn, args):
    return fn(*args)


def _judge(student, case: Case, call: Callable, *, limit: float | None, catch_all: bool) -> _Outcome:
    """Call the student's function on one case and judge the answer, in this process.

    ``limit``: the in-process deadline (None in a child, which its parent kills);
    ``catch_all``: report any BaseException of the student's (in a child) rather
    than let it through (in the caller's process, where it may be the caller's own).
    """
    answer, problem, have_answer, expired = None, None, False, None
    try:
        with _deadline(limit) as expired:
            answer = call(student, _copy_args(case.args))
            if isinstance(answer, Iterator):
                raise BadAnswer(f"your function returned a {type(answer).__name__} (an iterator, "
                                "e.g. from `yield` or a generator expression); return the answer "
                                "itself: a number, a list or an array")
            have_answer = True
            problem = case.verify(answer)
    except _TookTooLong as exc:
        if expired is None or not isinstance(exc, expired):
            raise
        return _Outcome("timeout")
    except BadAnswer as exc:
        problem = _clip(exc, 600)
    except NotImplementedError:
        if not have_answer:
            return _Outcome("notimpl")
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
    except BaseException as exc:  # noqa: BLE001 - e.g. GeneratorExit, in a child only
        if not catch_all:
            raise
        problem = (f"your answer could not be checked ({type(exc).__name__})" if have_answer
                   else _describe_exception(exc))
    if problem is None:
        return _Outcome("ok", None, True, answer)
    return _Outcome("failed", _clip(problem, 1000), have_answer, answer,
                    _type_name(answer) if have_answer else "")


def _show(case: Case, answer) -> str:
    """The student's answer as the case shows it (its ``repr`` if that fails)."""
    expired = None
    try:
        with _deadline(2.0) as expired:
            return _clip(case.show(answer), MAX_SHOWN)
    except _TookTooLong as exc:
        if expired is None or not isinstance(exc, expired):
            raise
    except (Exception, SystemExit):  # noqa: BLE001
        pass
    return safe_repr(answer)


def _check_body(send: _Sender, student, cases: list[Case], call: Callable, start: int, failed: bool,
                want_draw: bool) -> None:
    """The child of a check: cases ``start``, ``start + 1``, ... one after another.

    A case that passes is only marked as done (:meth:`_Sender.progress`); for one
    that does not, ``("verdict", k, kind, problem, have_answer, type_name)``, and
    after the first failing case with an answer, ``("shown", k, text, pickled
    answer or None)``; at the end ``("done",)``.
    """
    for k in range(start, len(cases)):
        send.progress(k)
        try:
            out = _judge(student, cases[k], call, limit=None, catch_all=True)
        except KeyboardInterrupt:
            send("interrupt", k)
            return
        if out.kind == "notimpl":
            send("notimpl", k, _clip(_fn_name(student), 80))
            return
        if out.kind == "ok":
            continue
        send("verdict", k, out.kind, out.problem, out.have_answer, out.type_name)
        if not failed:
            failed = True
            if out.have_answer:
                shown = _show(cases[k], out.answer)
                blob = None
                if want_draw and cases[k].draw is not None:
                    try:
                        blob = pickle.dumps(out.answer, protocol=4)
                    except BaseException:  # noqa: BLE001 - not picklable: not drawn
                        blob = None
                    if blob is not None and len(blob) > _MAX_BLOB:
                        blob = None
                send("shown", k, shown, blob)
    send("done", len(cases))
    send.progress(len(cases))


class _LocalRunner:
    """The cases run in this process, under :func:`_deadline` (no fork: Windows)."""

    def __init__(self, student, cases, call):
        self.student, self.cases, self.call = student, cases, call

    def case(self, k: int, limit: float) -> _Outcome:
        out = _judge(self.student, self.cases[k], self.call, limit=limit, catch_all=False)
        if out.kind == "notimpl":
            out.detail = _clip(_fn_name(self.student), 80)
        return out

    def shown(self, k: int, out: _Outcome):
        """``(text, answer to draw, drawable)``."""
        return _show(self.cases[k], out.answer), out.answer, True

    def close(self):
        pass


class _ForkRunner:
    """The cases run in a child process, killed at a deadline (and a new one started)."""

    def __init__(self, student, cases, call, want_draw: bool):
        self.args = (student, cases, call)
        self.want_draw, self.failed, self.child, self.local = want_draw, False, None, None
        self.msgs, self.done, self.eof, self.status = {}, False, False, None

    def _start(self, k: int) -> bool:
        student, cases, call = self.args
        self.msgs, self.done, self.eof, self.status = {}, False, False, None
        self.child = _new_child(functools.partial(_check_body, student=student, cases=cases, call=call, start=k,
                                                  failed=self.failed, want_draw=self.want_draw), k)
        if self.child is None:                  # fork failed: the rest of the check runs here
            self.local = _LocalRunner(*self.args)
        return self.child is not None

    def _take(self, msg) -> None:
        kind = msg[0]
        if kind == "eof":
            self.eof, self.status = True, self.child.reap()
        elif kind == "done":
            self.done = True
        else:
            self.msgs[(kind, msg[1])] = msg

    def _drain(self) -> bool:
        """Read what the child has sent already; True if there was anything."""
        got = False
        while not self.eof:
            msg = self.child.read(0.0)
            if msg is None:
                break
            self._take(msg)
            got = True
        return got

    def case(self, k: int, limit: float) -> _Outcome:
        if len(self.args[1]) >= _MAX_CASES and self.local is None:
            self.local = _LocalRunner(*self.args)  # more cases than the progress word can count
        if self.local is not None or self.child is None and not self._start(k):
            return self.local.case(k, limit)
        while True:
            msg = self.msgs.pop(("verdict", k), None)
            if msg is not None:
                _, _, verdict, problem, have_answer, type_name = msg
                self.failed = True
                return _Outcome(verdict, problem, have_answer, None, type_name)
            if ("interrupt", k) in self.msgs:
                self._drop()
                raise KeyboardInterrupt
            if ("notimpl", k) in self.msgs:
                fname = self.msgs[("notimpl", k)][2]
                self._drop()
                self.failed = True
                return _Outcome("notimpl", detail=fname)
            idx, t0 = self.child.progress()
            if idx > k or self.done:
                if self._drain():               # a message about case k may be in the pipe still
                    continue
                return _Outcome("ok", None, True)
            if self.eof:                        # it ended during case k
                status = self.status
                self._drop()
                self.failed = True
                return _Outcome("died", detail=status)
            left = t0 + limit - time.monotonic()
            if left <= 0:
                if self._drain() or self.child.progress()[0] != idx:
                    continue
                self._drop()
                self.failed = True
                return _Outcome("timeout")
            msg = self.child.read(left)
            if msg is not None:
                self._take(msg)

    def shown(self, k: int, out: _Outcome):
        if self.local is not None:
            return self.local.shown(k, out)
        end = time.monotonic() + _SHOW_WAIT
        while self.child is not None:
            msg = self.msgs.pop(("shown", k), None)
            if msg is not None:
                answer, drawable = None, False
                if msg[3] is not None:
                    try:
                        answer, drawable = _loads(msg[3]), True
                    except Exception:  # noqa: BLE001 - an answer we do not load: not drawn
                        pass
                return msg[2], answer, drawable
            left = end - time.monotonic()
            if self.eof or left <= 0:
                break
            msg = self.child.read(left)
            if msg is not None:
                self._take(msg)
        self._drop()
        return f"<a {out.type_name or 'value'} whose repr() failed>", None, False

    def _drop(self):
        if self.child is not None:
            self.child.close()
            self.child = None
        self.msgs = {}

    def close(self):
        self._drop()


def run(name: str, student, cases: list[Case], *, call: Callable | None = None,
        draw: bool = True) -> CheckReport:
    """Run ``student`` on every case, print the report and return it.

    The student's code runs under a time limit (:func:`set_time_limit`: 10 s a
    call and 60 s a check by default), its exceptions (``SystemExit`` too) are
    reported and never raised, a generator or an answer whose ``repr`` fails is
    reported, and the report is kept short whatever the answer's size.

    Where the operating system can fork (Linux, macOS), the cases run in a child
    process, one after another, and the check waits for each answer's verdict
    until the deadline, then kills the child (and whatever it started) and goes
    on in a new one: no code can beat that limit (a bare ``except:`` around
    ``time.sleep``, a call from a thread, a student function that forks), and the
    caller's own timers and signal handlers are not touched.  The answers are
    judged in the child; only the texts of the report come back (and the failing
    answer, when it is drawn).  The child is a copy of this process, so what the
    student's code changes (its own globals, its arguments, the library) is not
    seen afterwards; what it prints is passed on line by line, before the report
    (up to 20,000 characters a stream; a line cut off by the deadline is lost).  The
    environment variable ``SCARA_CHECK_FORK=0`` runs the cases in this process
    instead, as where fork is missing (Windows): see :func:`_deadline` for what
    that limit cannot stop.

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
    draw = _checks.flag(draw, "draw")
    if not callable(student):
        text = (f"{name}: give the check your function itself, e.g. {name}(my_function) "
                f"(got {safe_repr(student, 80)}, which cannot be called).")
        print(text)
        return CheckReport(name, 0, len(cases), text, "failed", text)
    n = len(cases)
    if n == 0:
        text = f"{name}: no case was checked (this check has 0 cases), so it cannot pass."
        print(text)
        return CheckReport(name, 0, 0, text, "failed", text)
    call = call or _plain_call
    per_call, total = _LIMITS["per_call"], _LIMITS["total"]
    # the failing answer comes back from the child only for a case that can be drawn (whether
    # a figure is drawn is decided after the report, as before: asking matplotlib's backend
    # now would import it, half a second in a fresh kernel)
    want_draw = draw and any(c.draw is not None for c in cases)
    runner = _ForkRunner(student, cases, call, want_draw) if _FORK else _LocalRunner(student, cases, call)
    t_start = time.monotonic()
    n_passed, failure, fail_case, fail_answer, drawable = 0, None, None, None, False
    try:
        for i, case in enumerate(cases, start=1):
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
            out = runner.case(i - 1, limit)
            if out.kind == "notimpl":
                return _not_implemented(name, out.detail, n)
            if out.kind == "ok":
                n_passed += 1
                continue
            if out.kind == "timeout":
                out.problem = (f"your code took longer than {limit:g} s on this case (a loop that never ends? "
                               "see scara_lib.exercises.set_time_limit to allow more)")
            elif out.kind == "died":
                out.problem = _died_text(out.detail)
            if failure is None:
                lines = [f"First failing case: case {i} of {n}, {case.label}"]
                lines += [block(k, v) for k, v in case.inputs]
                lines.append(block("expected", case.expected))
                if out.have_answer:
                    shown, fail_answer, drawable = runner.shown(i - 1, out)
                    lines.append(block("your answer", shown))
                lines.append(block("problem", _clip(out.problem, 1000)))
                failure, fail_case = _clip("\n".join(lines), MAX_REPORT), case
    finally:
        runner.close()
    if failure is None:
        text = f"{name}: all {n} cases passed. Well done!" if n > 1 else f"{name}: the case passed. Well done!"
        status = "passed"
    else:
        text = f"{name}: {n_passed} of {n} cases passed.\n{failure}"
        status = "failed"
    print(text)
    if failure is not None and draw and drawable and fail_case.draw is not None:
        expired = None
        try:
            with _deadline(5.0) as expired:
                fail_case.draw(fail_answer)
        except _TookTooLong as exc:
            if expired is None or not isinstance(exc, expired):
                raise
        except Exception:  # noqa: BLE001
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
    if not np.issubdtype(got.dtype, np.number) or np.issubdtype(got.dtype, np.complexfloating):
        raise BadAnswer("your matrix should hold integers")
    if np.issubdtype(got.dtype, np.floating) and not np.all(np.isfinite(got) & (got == np.round(got))):
        raise BadAnswer("your matrix should hold integers (it holds fractions, NaN or infinities)")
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
