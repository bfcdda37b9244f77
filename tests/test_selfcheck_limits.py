"""The self-checks' time limit cannot be beaten, and the checkers' own rules (issue: hostile review).

Class by class, with several inputs each: student code that swallows the interrupt
(bare ``except:`` loops around ``time.sleep`` and around busy loops, ``except
BaseException``, catch-alls nested in catch-alls, ``finally: continue``, signals
ignored or blocked); a check called from a thread; a caller with its own SIGALRM
timer and handler, which must get both back exactly and still fire on time; nested
checks; student code that forks, starts processes or threads, or ends its process;
the environment variable of the limits.  Most run in both ways a check can run the
student's code: in a forked child process (the default where the system can fork)
and in this process (the fallback where it cannot, e.g. Windows), whose reports
must be the same.  The last part: the rules for answers that are numbers and for the
checkers' own arguments, shared by every checker.
"""
from __future__ import annotations

import contextlib
import decimal
import fractions
import io
import math
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from scara_lib import exercises as ex
from scara_lib._checks import InputError
from scara_lib.exercises import _report
from scara_lib.exercises import (check_astar_heuristic, check_inflated_radius, check_neighbours,
                                 check_trapezoid_time, set_time_limit, time_limit)
from scara_lib.exercises._report import BadAnswer, Case, CheckReport, as_integer, as_real, as_reals, run
from scara_lib.exercises.nb06_real_arm import inflated_radius_reference
from scara_lib.floodfill import neighbour_offsets
from scara_lib.timing import trapezoid_time

FAST = dict(per_call=0.3, total=0.6)
#: seconds a check with the FAST limits may take at most: 0.6 s of limits, the rest for a busy
#: machine (a check that is not stopped takes 10 s or never ends)
BOUND = 6.0


@pytest.fixture(params=["fork", "in-process"])
def mode(request, monkeypatch):
    """Each test runs the student's code in a child process, then in this process."""
    if request.param == "fork" and not hasattr(os, "fork"):
        pytest.skip("no fork on this system")
    monkeypatch.setattr(_report, "_FORK", request.param == "fork")
    return request.param


def _quiet(fn, *args, **kwargs):
    with contextlib.redirect_stdout(io.StringIO()) as out:
        rep = fn(*args, **kwargs)
    return rep, out.getvalue()


def _timed_check(student, check=check_neighbours, limits=FAST):
    t0 = time.monotonic()
    with time_limit(**limits):
        rep, out = _quiet(check, student, draw=False)
    return rep, out, time.monotonic() - t0


def _alive(pid: int) -> bool:
    """True while ``pid`` runs (a zombie waiting for its parent counts as ended)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return False
    return state not in ("Z", "X")


def _wait_gone(pids, seconds=3.0) -> list:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        alive = [p for p in pids if _alive(p)]
        if not alive:
            return []
        time.sleep(0.05)
    return alive


# right answers, to build students that pass only if the check lets them finish
def neighbours(cell, shape, connectivity=1):
    return [tuple(int(v) for v in np.add(cell, o)) for o in neighbour_offsets(2, connectivity)
            if all(0 <= x < n for x, n in zip(np.add(cell, o), shape))]


def inflated_radius(radius, cell_size, dz):
    return inflated_radius_reference(radius, cell_size, dz)


# ============================================================ students that swallow the interrupt
def bare_except_sleep(*a):
    while True:
        try:
            time.sleep(1)
        except:  # noqa: E722 - the point of the test
            pass


def bare_except_busy(*a):
    while True:
        try:
            x = 0
            while True:
                x += 1
        except:  # noqa: E722
            pass


def base_exception_sleep(*a):
    while True:
        try:
            time.sleep(0.2)
        except BaseException:
            continue


def nested_catch_alls(*a):
    while True:
        try:
            while True:
                try:
                    while True:
                        try:
                            time.sleep(0.5)
                        except:  # noqa: E722
                            pass
                except:  # noqa: E722
                    pass
        except BaseException:
            pass


def finally_continue(*a):
    while True:
        try:
            time.sleep(0.5)
        finally:
            continue  # noqa: B012 - swallows every exception


def ignores_signals(*a):
    for s in (signal.SIGALRM, signal.SIGINT, signal.SIGTERM):
        signal.signal(s, signal.SIG_IGN)
    signal.setitimer(signal.ITIMER_REAL, 0)
    while True:
        time.sleep(0.1)


def blocks_signals(*a):
    signal.pthread_sigmask(signal.SIG_BLOCK, set(signal.Signals) - {signal.SIGKILL, signal.SIGSTOP})
    while True:
        try:
            time.sleep(0.1)
        except:  # noqa: E722
            pass


SWALLOWERS = [bare_except_sleep, bare_except_busy, base_exception_sleep, nested_catch_alls, finally_continue,
              ignores_signals, blocks_signals]
#: what the in-process fallback can stop (the others are documented in _report._deadline)
IN_PROCESS_STOPS = {"bare_except_sleep", "bare_except_busy", "base_exception_sleep"}


# every swallower against one check, and the two hardest against the other kinds of check
# (a value check, a heuristic check): each case waits for the 0.6 s total limit
@pytest.mark.parametrize("student, check", [(f, check_neighbours) for f in SWALLOWERS] +
                         [(f, c) for f in (nested_catch_alls, blocks_signals)
                          for c in (check_inflated_radius, check_astar_heuristic)],
                         ids=lambda v: v.__name__)
def test_code_that_swallows_the_interrupt_is_stopped_in_a_child(student, check):
    rep, out, took = _timed_check(student, check)
    assert rep.status == "failed" and not rep.ok
    assert "took longer than 0.3 s on this case" in rep.text and "longer than 0.6 s in total" in rep.text
    assert took < BOUND, f"{student.__name__}: {took:.1f} s"


@pytest.mark.parametrize("student", [f for f in SWALLOWERS if f.__name__ in IN_PROCESS_STOPS],
                         ids=lambda f: f.__name__)
def test_the_in_process_fallback_stops_a_single_catch_all(student, monkeypatch):
    monkeypatch.setattr(_report, "_FORK", False)
    rep, out, took = _timed_check(student)
    assert rep.status == "failed" and "took longer than 0.3 s on this case" in rep.text
    assert took < BOUND, f"{student.__name__}: {took:.1f} s"


def busy(*a):
    x = 0
    while True:
        try:
            x += 1
        except Exception:                        # the limit is no Exception
            pass


# Python 3.10 never checks for a signal or an asynchronous exception inside ``busy``'s loop
# (documented in _report._deadline): there it would run for ever, so it is left out
TRY_LOOP = (busy,) if sys.version_info >= (3, 11) else ()


def test_the_in_process_fallback_by_interrupt_and_by_async_exception():
    """The two other in-process limits (the Windows one and the thread one), forced here;
    documented: the thread one cannot stop a catch-all loop or a blocking call."""
    for limit, students in ((_report._interrupt_limit, (bare_except_busy, base_exception_sleep) + TRY_LOOP),
                            (_report._async_limit, TRY_LOOP)):
        for student in students:
            t0 = time.monotonic()
            with pytest.raises(_report._TookTooLong):
                with limit(0.3, type("E", (_report._TookTooLong,), {})):
                    student()
            assert time.monotonic() - t0 < BOUND, (limit.__name__, student.__name__)
    old = signal.getsignal(signal.SIGINT)
    with _report._interrupt_limit(5.0, type("E", (_report._TookTooLong,), {})):
        pass
    assert signal.getsignal(signal.SIGINT) is old


def _watchdogs():
    return [t for t in threading.enumerate() if t.name == "scara-check-deadline" and t.is_alive()]


def _gone(deadline=2.0):
    """Wait until no watchdog of _async_limit is left; True if none is."""
    end = time.monotonic() + deadline
    while _watchdogs() and time.monotonic() < end:
        time.sleep(0.01)
    return not _watchdogs()


def sleeper(*a):
    while True:
        time.sleep(0.01)


@pytest.mark.parametrize("limit", [_report._interrupt_limit, _report._alarm_limit],
                         ids=["interrupt", "alarm"])
def test_a_deadline_never_stops_the_code_that_opened_the_block(limit):
    """The kill switch hooks only the frames running inside the block.  It used to hook the
    caller's frames too, and raise again at the caller's own ``with`` line as the block
    ended, which skipped the limit's exit while the first exception kept its frames alive
    (here ``info``): the limit's handler and watchdog outlived the block, and a later check
    swallowed the stop a student pressed."""
    handlers = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGALRM)
    trace = sys.gettrace()
    E = type("E", (_report._TookTooLong,), {})
    with pytest.raises(E) as info:              # ``info`` keeps the block's frames alive
        with limit(0.05, E):
            sleeper()
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGALRM)) == handlers
    assert sys.gettrace() is trace
    assert info.value.__context__ is None       # the block's own exception, not a second one
    assert _gone()


class _LockRaisingOnce:
    """A lock whose first ``with`` in the checked thread raises ``expired``: an exception the
    watchdog sent, raised at that call (where the eval breaker may raise it, any time)."""

    def __init__(self, expired):
        self._lock, self._expired, self._raised = threading.Lock(), expired, False
        self._owner = threading.get_ident()

    def __enter__(self):
        self._lock.acquire()
        if not self._raised and threading.get_ident() == self._owner:
            self._raised = True
            self._lock.release()
            raise self._expired()
        return self

    def __exit__(self, *exc):
        self._lock.release()


def test_the_thread_limit_stops_its_watchdog_whenever_the_last_exception_lands(monkeypatch):
    """An exception of the watchdog's raised while the block ends is swallowed there, and
    the watchdog stops: one left running would send its exception to this thread (or to
    a later thread given the same id) every 50 ms, in whatever runs next."""
    assert _gone()
    expired = type("E", (_report._TookTooLong,), {})
    fake = type(threading)("threading")
    fake.__dict__.update(vars(threading))
    fake.Lock = lambda: _LockRaisingOnce(expired)
    monkeypatch.setattr(_report, "threading", fake)
    with _report._async_limit(30.0, expired):
        pass
    assert _gone()


# ======================================================================= a check in a thread
@pytest.mark.parametrize("student", [bare_except_sleep, bare_except_busy, finally_continue],
                         ids=lambda f: f.__name__)
def test_a_check_called_from_a_thread_has_its_limit(student):
    box = {}

    def body():
        box["report"] = _timed_check(student)

    t = threading.Thread(target=body, daemon=True)
    t.start()
    t.join(10.0)
    assert not t.is_alive(), "the check in a thread never returned"
    rep, out, took = box["report"]
    assert rep.status == "failed" and "took longer than 0.3 s" in rep.text and took < BOUND


def test_a_check_in_a_thread_runs_right_code_to_the_end():
    box = {}
    t = threading.Thread(target=lambda: box.setdefault("r", _quiet(check_neighbours, neighbours)[0]))
    t.start()
    t.join(20.0)
    assert box["r"].ok


# ======================================================================= the caller's own alarm
@pytest.fixture
def own_alarm():
    """A caller's SIGALRM handler and timer (as pytest-timeout's): given back afterwards."""
    fired = []

    def handler(signum, frame):
        fired.append(time.monotonic())

    old = signal.signal(signal.SIGALRM, handler)
    yield handler, fired
    signal.setitimer(signal.ITIMER_REAL, 0)
    signal.signal(signal.SIGALRM, old)


@pytest.mark.parametrize("student", [bare_except_sleep, neighbours, "hostile repr"],
                         ids=lambda s: getattr(s, "__name__", s))
def test_the_callers_timer_and_handler_are_given_back(mode, own_alarm, student):
    handler, fired = own_alarm
    # the alarm falls due well after the check (its 0.6 s total limit, and the 2 s a repr may
    # take to be cut), with room for a loaded machine: it must not fire during the check
    due = 2.0
    if student == "hostile repr":
        student = lambda *a: _HostileRepr()  # noqa: E731
        due = 4.0
    t0 = time.monotonic()
    signal.setitimer(signal.ITIMER_REAL, due)
    rep, _, _ = _timed_check(student)
    elapsed = time.monotonic() - t0
    delay, interval = signal.getitimer(signal.ITIMER_REAL)
    assert signal.getsignal(signal.SIGALRM) is handler
    assert delay == pytest.approx(due - elapsed, abs=0.15) and interval == 0.0
    assert fired == []
    time.sleep(delay + 0.2)
    assert len(fired) == 1 and fired[0] - t0 == pytest.approx(due, abs=0.15)


def test_a_periodic_caller_timer_keeps_its_interval(mode, own_alarm):
    handler, fired = own_alarm
    signal.setitimer(signal.ITIMER_REAL, 2.5, 0.5)
    _timed_check(bare_except_busy)
    delay, interval = signal.getitimer(signal.ITIMER_REAL)
    assert interval == pytest.approx(0.5) and 0 < delay < 2.5
    assert signal.getsignal(signal.SIGALRM) is handler


def test_a_caller_alarm_that_falls_due_during_the_check_fires_on_time(mode, own_alarm):
    handler, fired = own_alarm
    t0 = time.monotonic()
    signal.setitimer(signal.ITIMER_REAL, 0.45)
    rep, _, took = _timed_check(bare_except_sleep, limits=dict(per_call=0.3, total=0.9))
    assert rep.status == "failed" and took < BOUND
    assert len(fired) == 1 and fired[0] - t0 == pytest.approx(0.45, abs=0.15)
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
    assert signal.getsignal(signal.SIGALRM) is handler


def test_the_in_process_limit_restores_a_handler_it_did_not_install(monkeypatch):
    monkeypatch.setattr(_report, "_FORK", False)
    for h in (signal.SIG_IGN, signal.SIG_DFL):
        old = signal.signal(signal.SIGALRM, h)
        try:
            _timed_check(bare_except_sleep, limits=dict(per_call=0.2, total=0.3))
            assert signal.getsignal(signal.SIGALRM) == h
            assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
        finally:
            signal.signal(signal.SIGALRM, old)


# ============================================================================= nested checks
def test_nested_checks_keep_their_own_limits(mode):
    """A student function that runs a check itself: the inner limit stops the inner loop,
    the outer check goes on and passes."""
    calls = []

    def student(radius, cell_size, dz):
        if not calls:
            calls.append(1)
            with time_limit(per_call=0.2, total=0.5):
                check_neighbours(bare_except_busy, draw=False)
        return inflated_radius(radius, cell_size, dz)

    rep, out, took = _timed_check(student, check_inflated_radius, dict(per_call=5.0, total=20.0))
    assert rep.ok, out
    assert "check_neighbours: 0 of 14 cases passed, then the check stopped" in out
    assert out.index("check_neighbours:") < out.index("check_inflated_radius: all 13 cases passed")
    assert took < BOUND


def test_an_outer_deadline_inside_an_inner_check_is_the_outers(mode, tmp_path):
    pidfile = tmp_path / "pids"

    def looper(*a):
        with open(pidfile, "a") as f:
            f.write(f"{os.getpid()}\n")
        bare_except_busy()

    def student(radius, cell_size, dz):
        with time_limit(per_call=30.0, total=60.0):
            check_neighbours(looper, draw=False)
        return inflated_radius(radius, cell_size, dz)

    rep, out, took = _timed_check(student, check_inflated_radius, dict(per_call=0.5, total=1.0))
    assert rep.status == "failed" and "took longer than 0.5 s on this case" in rep.text
    assert took < BOUND
    pids = [int(p) for p in pidfile.read_text().split()]
    assert _wait_gone([p for p in pids if p != os.getpid()]) == []


# ======================================================== student code that forks, threads, exits
def _pid_logger(tmp_path):
    pidfile = tmp_path / "pids"

    def log(pid):
        with open(pidfile, "a") as f:
            f.write(f"{pid}\n")

    return pidfile, log


def test_a_student_fork_that_returns_too_does_not_count_twice(tmp_path):
    pidfile, log = _pid_logger(tmp_path)

    def student(cell, shape, connectivity=1):
        pid = os.fork()
        if pid:
            log(pid)
        return neighbours(cell, shape, connectivity)     # both processes return

    rep, out, took = _timed_check(student, limits=dict(per_call=5, total=30))
    assert rep.ok and out.count("check_neighbours:") == 1, out
    assert _wait_gone([int(p) for p in pidfile.read_text().split()]) == []


@pytest.mark.parametrize("how", ["os.fork", "multiprocessing", "thread", "daemon thread"])
def test_what_the_student_starts_is_ended_with_the_check(tmp_path, how):
    pidfile, log = _pid_logger(tmp_path)

    def forever():
        log(os.getpid())
        while True:
            try:
                time.sleep(0.1)
            except:  # noqa: E722
                pass

    def student(cell, shape, connectivity=1):
        if how == "os.fork":
            if os.fork() == 0:
                forever()
        elif how == "multiprocessing":
            import multiprocessing
            multiprocessing.get_context("fork").Process(target=forever).start()
        else:
            threading.Thread(target=forever, daemon=how == "daemon thread").start()
        return neighbours(cell, shape, connectivity)

    rep, out, took = _timed_check(student, limits=dict(per_call=5, total=30))
    assert rep.ok, out
    time.sleep(0.2)
    pids = {int(p) for p in pidfile.read_text().split()}
    assert os.getpid() not in pids                     # nothing of the student's ran here
    assert _wait_gone(pids) == []
    assert threading.active_count() < 10


@pytest.mark.parametrize("student, words", [
    (lambda *a: os._exit(3), "ended the process running it with exit code 3"),
    (lambda *a: os.kill(os.getpid(), signal.SIGSEGV), "killed by SIGSEGV"),
    (lambda *a: os.kill(os.getpid(), signal.SIGKILL), "killed by SIGKILL"),
    (lambda *a: os.abort(), "killed by SIGABRT"),
], ids=["os._exit", "SIGSEGV", "SIGKILL", "abort"])
def test_a_student_that_ends_its_process_is_reported_and_the_check_goes_on(student, words):
    calls = []

    def sometimes(cell, shape, connectivity=1):
        calls.append(1)
        if len(calls) == 2:                    # the second case of each child
            student()
        return neighbours(cell, shape, connectivity)

    rep, out, took = _timed_check(sometimes, limits=dict(per_call=5, total=30))
    assert rep.status == "failed" and words in rep.text, rep.text
    assert "First failing case: case 2 of 14" in rep.text
    assert rep.n_passed == 7                   # every child dies at its 2nd case; the next one goes on
    assert took < 10.0


def test_a_crash_in_the_child_prints_no_fault_dump_into_the_callers_terminal():
    """The report says the student's code was killed; the fault handler the caller enabled
    (pytest and ipykernel do) must not print the child's C-level dump beside it."""
    code = textwrap.dedent("""
        import os, signal
        from scara_lib.exercises import check_neighbours
        rep = check_neighbours(lambda *a: os.kill(os.getpid(), signal.SIGSEGV), draw=False)
        print("killed by SIGSEGV" in rep.text)
    """)
    r = subprocess.run([sys.executable, "-X", "faulthandler", "-c", code], capture_output=True, text=True,
                       timeout=120, env={**os.environ, "MPLBACKEND": "Agg"})
    assert r.returncode == 0 and r.stdout.split()[-1] == "True", r.stdout + r.stderr
    assert "Fatal Python error" not in r.stderr, r.stderr


def test_what_the_student_prints_is_passed_on_in_order(mode, capsys):
    def student(cell, shape, connectivity=1):
        print("looking at", cell)
        print("a warning", file=sys.stderr)
        return neighbours(cell, shape, connectivity)

    rep = check_neighbours(student, draw=False)
    out, err = capsys.readouterr()
    assert rep.ok
    assert out.count("looking at") == 14 and out.index("looking at (0, 0)") < out.index("check_neighbours:")
    assert err.count("a warning") == 14


@pytest.mark.skipif(not _report._FORK, reason="the cases run in a child process only where it can fork")
def test_what_the_child_prints_reaches_the_caller_even_when_its_pipe_is_slow(monkeypatch, capsys):
    """The parent takes the last case as passed as soon as the child's progress word moves
    on, and then kills the child: text the child still held (or had not yet written to the
    pipe) would be lost. Found on CI, where it happened now and then under load. Here the
    child holds every message of printed text back 0.2 s, and the parent looks at the word
    first after 0.05 s: with the word moved on before the text was sent, the text is lost
    every time; the fix makes the timing irrelevant."""
    send, progress, looked = _report._Sender._send, _report._Child.progress, []

    def slow_send(self, msg):                   # the child's
        if msg[0] in ("out", "err"):
            time.sleep(0.2)
        send(self, msg)

    def late_progress(self):                    # the parent's
        if not looked:
            looked.append(1)
            time.sleep(0.05)
        return progress(self)

    monkeypatch.setattr(_report._Sender, "_send", slow_send)   # forked: the child has it too
    monkeypatch.setattr(_report._Child, "progress", late_progress)

    calls = []

    def student(cell, shape, connectivity=1):
        calls.append(cell)                      # in the child: its own list
        if len(calls) in (1, 14):               # the first and the last of the 14 cases
            print("call", len(calls))
        return neighbours(cell, shape, connectivity)

    rep = check_neighbours(student, draw=False)
    out = capsys.readouterr().out
    assert rep.ok and rep.n_passed == 14
    assert "call 1\n" in out and "call 14\n" in out, out
    assert out.index("call 1\n") < out.index("call 14\n") < out.index("check_neighbours:")


def test_a_line_printed_just_before_a_hang_is_shown(mode):
    """A student finds an endless loop by printing: the line printed before it must be shown
    beside the report, also when the child running the code is killed at its deadline."""
    def student(cell, shape, connectivity=1):
        print("starting", cell)
        while True:
            pass

    rep, out, took = _timed_check(student)
    assert rep.status == "failed" and "took longer than" in rep.text
    assert out.startswith("starting (0, 0)\n"), out
    assert out.index("starting (0, 0)") < out.index("check_neighbours:")
    assert took < BOUND


def test_input_is_refused_in_the_child():
    rep, out, took = _timed_check(lambda *a: input("cell? "), limits=dict(per_call=5, total=10))
    assert rep.status == "failed" and "EOFError: input() cannot be used while a self-check runs" in rep.text
    rep, out, took = _timed_check(lambda *a: sys.stdin.read(), limits=dict(per_call=5, total=10))
    assert rep.status == "failed" and "your list of neighbours should be a list of cells" in rep.text


def test_a_flood_of_printing_is_cut(capsys):
    def student(cell, shape, connectivity=1):
        for _ in range(20000):
            print("x" * 50)
        return neighbours(cell, shape, connectivity)

    rep = check_neighbours(student, draw=False)
    out = capsys.readouterr().out
    assert rep.ok and len(out) < _report.MAX_PRINTED + 2000
    assert "more of what your code printed is not shown" in out


@pytest.fixture
def sigint_raises():
    """SIGINT raises KeyboardInterrupt, as in a terminal or a Jupyter kernel.  A process that a
    non-interactive shell starts in the background (``cmd &``, as CI's jobs may be) inherits
    SIGINT ignored, and Python then leaves it ignored: there no stop can be pressed at all."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)


def test_stop_in_the_caller_stops_the_check_and_the_child(mode, tmp_path, sigint_raises):
    pidfile, log = _pid_logger(tmp_path)

    def student(*a):
        log(os.getpid())
        while True:
            time.sleep(0.1)

    main = threading.main_thread().ident

    def press_stop():
        # once the student's code runs (on a loaded machine the check may take a while to
        # start it), as a student would press stop
        end = time.monotonic() + BOUND
        while time.monotonic() < end and not (pidfile.exists() and pidfile.read_text().strip()):
            time.sleep(0.02)
        time.sleep(0.3)
        signal.pthread_kill(main, signal.SIGINT)

    threading.Thread(target=press_stop, daemon=True).start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        with time_limit(per_call=30, total=60):
            _quiet(check_neighbours, student, draw=False)
    assert time.monotonic() - t0 < BOUND
    pids = [int(p) for p in pidfile.read_text().split()]
    assert _wait_gone([p for p in pids if p != os.getpid()]) == []


# ======================================================================= the reports are the same
class _HostileRepr:
    def __repr__(self):
        while True:
            try:
                time.sleep(1)
            except:  # noqa: E722
                pass


class _Unpicklable:
    def __init__(self):
        self.lock = threading.Lock()

    def __repr__(self):
        return "Unpicklable()"


def _bad_str(*a):
    class E(Exception):
        def __str__(self):
            raise RuntimeError("bad str")
    raise E()


def _deep(*a):
    def f(n):
        return f(n + 1)
    return f(0)


STUDENTS = {
    "right": neighbours,
    "wrong": lambda cell, shape, connectivity=1: neighbours(cell, shape, connectivity)[1:],
    "generator": lambda *a: (i for i in iter(int, 1)),
    "exit": lambda *a: sys.exit(3),
    "not implemented": lambda *a: (_ for _ in ()).throw(NotImplementedError()),
    "huge": lambda *a: list(range(300_000)),
    "bad str": _bad_str,
    "recursion": _deep,
    "unpicklable": lambda *a: _Unpicklable(),
    "hostile repr": lambda *a: _HostileRepr(),
    "loop": bare_except_sleep,
}


@pytest.mark.parametrize("kind", list(STUDENTS))
def test_a_child_and_this_process_give_the_same_report(kind, monkeypatch):
    reports = {}
    for fork in (True, False):
        monkeypatch.setattr(_report, "_FORK", fork)
        limits = dict(per_call=0.5, total=2.0) if kind == "loop" else dict(per_call=5.0, total=20.0)
        rep, out, took = _timed_check(STUDENTS[kind], limits=limits)
        reports[fork] = (rep, out)
        assert took < 30.0, (fork, took)              # not a test of speed: a machine may be busy
    (a, out_a), (b, out_b) = reports[True], reports[False]
    assert a.text == b.text and out_a == out_b
    assert (a.status, a.n_passed, a.n_cases, a.first_failure) == (b.status, b.n_passed, b.n_cases, b.first_failure)
    assert len(a.text) < 6000


def test_an_answer_whose_showing_never_ends_is_cut(monkeypatch):
    monkeypatch.setattr(_report, "_SHOW_WAIT", 1.0)
    t0 = time.monotonic()

    class Nested:
        def __repr__(self):
            return repr(nested_catch_alls())

    rep, out, took = _timed_check(lambda *a: Nested(), limits=dict(per_call=1.0, total=5.0))
    assert "<a Nested whose repr() failed>" in rep.text and took < BOUND
    assert time.monotonic() - t0 < BOUND


def test_safe_repr_of_a_repr_that_never_ends():
    t0 = time.monotonic()
    assert _report.safe_repr(_HostileRepr()) == "<a _HostileRepr whose repr() failed>"
    assert time.monotonic() - t0 < BOUND
    assert _report.safe_repr((1, "a", np.arange(3))) == "(1, 'a', array([0, 1, 2]))"


def test_the_failing_answer_comes_back_to_be_drawn():
    drawn = []
    for answer, expect in (([(0, 1), (np.int64(2), 3)], [(0, 1), (2, 3)]),
                           (np.array([[1, 2], [3, 4]]), [[1, 2], [3, 4]]),
                           ({"path": (ex.nb05_planner.Elbow.ONE,)}, {"path": (1,)}),
                           (_Unpicklable(), None)):
        drawn.clear()
        cases = [Case("c", (), [], "x", lambda a: "wrong", draw=drawn.append)]
        rep, _ = _quiet(run, "check_x", lambda: answer, cases)
        assert rep.status == "failed"
        if expect is None:
            assert drawn == []                   # not sent back: not drawn, the report as ever
        elif isinstance(expect, dict):
            assert drawn == [expect]
        else:
            assert len(drawn) == 1 and np.asarray(drawn[0]).tolist() == np.asarray(expect).tolist()


def test_only_plain_data_is_loaded_from_a_child():
    import pickle
    for ok in ([1, (2.5, "a")], np.arange(4), np.float32(1.5), ex.nb05_planner.Elbow.TWO):
        assert repr(_report._loads(pickle.dumps(ok, protocol=4))) == repr(ok)
    for bad in (len, eval, os.system, Path("x"), fractions.Fraction(1, 3), threading.Event):
        with pytest.raises(pickle.UnpicklingError):
            _report._loads(pickle.dumps(bad, protocol=4))


# ==================================================================== fork: warnings, failures
def test_the_fork_warning_of_python_3_12_is_not_shown(monkeypatch):
    real_fork = os.fork

    def warning_fork():
        pid = real_fork()
        if pid:                                   # as CPython 3.12+: in the parent, after the fork
            warnings.warn("This process (pid=1) is multi-threaded, use of fork() may lead to deadlocks "
                          "in the child.", DeprecationWarning, stacklevel=2)
        return pid

    monkeypatch.setattr(os, "fork", warning_fork)
    before = list(warnings.filters)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        rep, out = _quiet(check_neighbours, neighbours)
        assert _report.safe_repr(_HostileRepr()).endswith("whose repr() failed>")
    assert rep.ok and seen == []
    assert warnings.filters == before
    with pytest.warns(DeprecationWarning, match="use of fork"):      # other code still sees it
        pid = os.fork()
        if pid == 0:
            os._exit(0)
    os.waitpid(pid, 0)


def test_a_check_still_runs_when_fork_fails(monkeypatch):
    def no_fork():
        raise BlockingIOError(11, "Resource temporarily unavailable")

    monkeypatch.setattr(os, "fork", no_fork)
    rep, out = _quiet(check_neighbours, neighbours)
    assert rep.ok
    rep, out, took = _timed_check(bare_except_sleep)
    assert rep.status == "failed" and "took longer than 0.3 s" in rep.text and took < BOUND


def test_the_student_state_stays_in_the_child(tmp_path):
    """Each case gets its own copies of the arguments (as before); and now the caller's
    process never sees what the student's code changed (a global, a robot)."""
    seen = tmp_path / "seen"
    globals_seen = []

    def student(cell, shape, connectivity):
        with open(seen, "a") as f:
            f.write(f"{len(shape)}\n")
        if isinstance(shape, list):
            shape.clear()
        globals_seen.append(cell)
        return []

    _quiet(check_neighbours, student, draw=False)
    assert seen.read_text().split() == ["2"] * 14
    assert globals_seen == []


# ================================================================================ the limits
@pytest.mark.parametrize("value, expected", [
    ("0.4", (0.4, 60.0)), ("0.4,1.5", (0.4, 1.5)), ("90", (90.0, 90.0)), ("abc", (10.0, 60.0)),
    ("-1", (10.0, 60.0)), ("inf", (10.0, 60.0)), ("nan,nan", (10.0, 60.0)), ("0,0", (10.0, 60.0)),
    ("", (10.0, 60.0)), ("5,inf", (5.0, 60.0)),
])
def test_the_limit_environment_variable(value, expected, monkeypatch):
    monkeypatch.setenv("SCARA_CHECK_TIME_LIMIT", value)
    assert _report._limits_from_env() == expected


def test_the_limit_environment_variable_is_the_limit_of_a_check():
    """Read when scara_lib is imported: a new interpreter, with the variable set."""
    code = ("import time\n"
            "from scara_lib.exercises import check_neighbours\n"
            "def loop(*a):\n"
            "    while True:\n"
            "        try:\n"
            "            time.sleep(1)\n"
            "        except:\n"
            "            pass\n"
            "t = time.monotonic(); check_neighbours(loop); print('took', time.monotonic() - t)\n")
    env = {**os.environ, "SCARA_CHECK_TIME_LIMIT": "0.4,0.7"}
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert "took longer than 0.4 s on this case" in proc.stdout and "longer than 0.7 s in total" in proc.stdout
    assert float(proc.stdout.split("took ")[-1]) < BOUND


@pytest.mark.parametrize("bad", [0, -1, "10", True, float("nan"), float("inf"), [1]])
def test_set_time_limit_refuses_what_is_not_a_time(bad):
    with pytest.raises(ValueError, match="positive number of seconds"):
        set_time_limit(per_call=bad)
    with pytest.raises(ValueError, match="positive number of seconds"):
        set_time_limit(total=bad)


# ================================================================== answers that are numbers
RIGHT_TYPES = [lambda v: v, np.float64, np.longdouble, lambda v: np.array(v), sp.Float,
               lambda v: sp.Float(v, 30), fractions.Fraction, lambda v: decimal.Decimal(repr(v)),
               lambda v: sp.sqrt(sp.Float(v) ** 2)]
WRONG = [(float("nan"), "not finite"), (float("inf"), "not finite"), (-math.inf, "not finite"),
         (complex(0.1, 0.2), "complex"), (True, "True/False"), (np.bool_(False), "True/False"), ("0.1", "text"),
         (b"0.1", "text"), (None, "NoneType"), ([0.1], "list"), (np.array([0.1, 0.2]), "array of shape"),
         (sp.I * 2, "complex"), (sp.nan, "not finite"), (sp.oo, "not finite"), (sp.Symbol("x"), "Symbol"),
         (10 ** 400, "no finite float"), (decimal.Decimal("NaN"), "not finite"), (np.complex128(1), "complex")]


@pytest.mark.parametrize("convert", RIGHT_TYPES, ids=range(len(RIGHT_TYPES)))
def test_every_real_number_type_is_a_number(convert):
    assert as_real(convert(0.25)) == pytest.approx(0.25, abs=1e-15)
    assert as_integer(convert(3.0)) == 3


@pytest.mark.parametrize("value, why", WRONG, ids=[repr(w[0])[:20] for w in WRONG])
def test_what_is_not_a_finite_real_number_is_a_bad_answer(value, why):
    with pytest.raises(BadAnswer, match="should be a finite real number of metres") as err:
        as_real(value, "metres")
    assert why in str(err.value)
    if not isinstance(value, int):               # 10 ** 400 is a whole number, if not a float
        with pytest.raises(BadAnswer, match="should be a whole number"):
            as_integer(value)


@pytest.mark.parametrize("value", [3.5, "3", True, float("nan"), 2 ** 0.5, np.float64("inf"), sp.Rational(1, 2)])
def test_a_whole_number_is_whole(value):
    with pytest.raises(BadAnswer):
        as_integer(value)
    assert as_integer(np.int64(7)) == 7 and as_integer(sp.Integer(7)) == 7 and as_integer(7.0) == 7


def test_three_numbers():
    assert as_reals((1, np.float32(2), sp.Rational(1, 2)), 3).tolist() == [1.0, 2.0, 0.5]
    assert as_reals(np.array([[1.0], [2.0], [3.0]]), 3).tolist() == [1.0, 2.0, 3.0]
    for bad, words in ((("0.1", 0.2, 0.3), "x should be a finite real number"), ((1, np.nan, 3), "y should be a finite real number of metres, got nan (not finite)"),
                       ([True, False, True], "True/False"), ((1, 2), "got shape (2,)"), ("abc", "got 'abc'"),
                       ((1, 2j, 3), "complex"), ([[1, 2], [3]], "three numbers")):
        with pytest.raises(BadAnswer, match=None) as err:
            as_reals(bad, 3, "metres", names="xyz")
        assert words in str(err.value), str(err.value)


# one checker of each notebook whose answer is a number: the shared rule applies to all
NUMBER_CHECKS = [
    (check_inflated_radius, inflated_radius),
    (check_astar_heuristic, lambda c, g, r, dz: math.sqrt(((c[0] - g[0]) * r) ** 2 + ((c[1] - g[1]) * r) ** 2
                                                          + ((c[2] - g[2]) * dz) ** 2)),
    (check_trapezoid_time, trapezoid_time),
]


@pytest.mark.parametrize("check, right", NUMBER_CHECKS, ids=lambda x: getattr(x, "__name__", ""))
def test_number_checks_accept_any_real_type_and_refuse_the_rest(check, right):
    for convert in (np.float64, sp.Float, lambda v: sp.Float(v) * sp.sqrt(2) / sp.sqrt(2), fractions.Fraction,
                    lambda v: np.array(v)):
        rep, out = _quiet(check, lambda *a: convert(right(*a)), draw=False)
        assert rep.ok, out
    for wrong, words in (("nan", "not finite"), ("str", "text: return the number itself"),
                         ("complex", "complex"), ("bool", "True/False"), ("inf", "not finite")):
        def student(*a, wrong=wrong):
            v = right(*a)
            return {"nan": math.nan, "str": str(v), "complex": complex(v, 1e-3), "bool": v > 0,
                    "inf": math.inf}[wrong]
        rep, out = _quiet(check, student, draw=False)
        assert rep.status == "failed" and "should be a finite real number" in out and words in out, out


# ================================================================ the checkers' own arguments
def test_a_check_of_no_cases_never_passes(capsys):
    rep = run("check_x", lambda: 1, [])
    assert rep.status == "failed" and not rep.ok and "0 cases" in rep.text
    assert not CheckReport("check_x", 0, 0, None, "passed", "check_x: all 0 cases passed.").ok
    with pytest.raises(AssertionError):
        rep.assert_ok()


@pytest.mark.parametrize("draw", ["yes", 1, None, 0.0])
def test_draw_must_be_true_or_false(draw, capsys):
    for check, arg in ((check_neighbours, neighbours), (ex.check_elbow_goal, (0.3, 0.3, 0.2)),
                       (ex.check_lost_goal_scene, None)):
        with pytest.raises(InputError, match="draw must be True or False"):
            check(arg, draw=draw)
