"""Bounds on clingo: a time limit and a size limit on each program's grounding and solving, and Ctrl-C.

Clingo cannot be interrupted from Python while it grounds, but it calls a ground-program observer for every
ground rule it outputs. The observer counts rules and reads the clock, and raises to stop the grounding; a
pending SIGINT also surfaces there as KeyboardInterrupt. A grounding that loops without output never calls the
observer, so a watchdog thread ends the process when such a grounding is past its time limit or ignores
Ctrl-C; that is the one case with no clean way back to Python.
"""

from __future__ import annotations

import os
import pickle
import select
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from typing import TypeVar

import clingo
import clingo.ast as cast
import clingo.backend
from clingo._internal import _ffi, _handle_error, _lib

from nesyc_cli.errors import LimitError

DEFAULT_SECONDS = 120.0
DEFAULT_GROUND_RULES = 2_000_000
_STUCK_GRACE = 2.0  # seconds past the limit before the watchdog gives up on clingo returning
_INTERRUPT_GRACE = 0.5
_DIAGNOSIS_RULES = 100_000
_DIAGNOSIS_SECONDS = 1.0
T = TypeVar("T")


@dataclass(frozen=True)
class Limits:
    """How long one program may take to ground and solve, and how many ground rules it may have.

    None means no limit. The option names go into messages, so they say what to raise.
    """

    seconds: float | None = DEFAULT_SECONDS
    ground_rules: int | None = DEFAULT_GROUND_RULES
    time_option: str = "--time-limit"
    size_option: str = "--ground-limit"


_DEFAULTS = Limits()
_current: ContextVar[Limits | None] = ContextVar("nesyc_limits", default=None)


def current() -> Limits:
    """The limits in force: those of the innermost `use`, else the defaults."""
    return _current.get() or _DEFAULTS


def set_current(limits: Limits | None) -> None:
    """Apply `limits` from here on (a command sets them once, before its work); None restores the defaults."""
    _current.set(limits)


@contextmanager
def use(limits: Limits) -> Iterator[Limits]:
    """Apply `limits` to every program solved inside the block (a command sets them once)."""
    token = _current.set(limits)
    try:
        yield limits
    finally:
        _current.reset(token)


class Exceeded(Exception):
    """Raised inside clingo's callback to stop a grounding; the solver turns it into a LimitError."""

    def __init__(self, kind: object):
        # clingo re-raises a callback's exception as type(e)(e), so the kind must survive str()
        super().__init__(str(kind))
        self.kind = str(kind)


_RULE = "bool(bool, clingo_atom_t const *, size_t, clingo_literal_t const *, size_t, void *)"
_WEIGHT_RULE = "bool(bool, clingo_atom_t const *, size_t, clingo_weight_t, clingo_weighted_literal_t const *, size_t, void *)"


class GroundCounter:
    """Stops a Control's grounding at a rule count or a deadline: a ground-program observer of rules only.

    It is a bare C callback, not a clingo.backend.Observer: that one copies every rule's atoms into Python
    lists, which cost as much again as the count (planning a 3-block task took 40 % longer to ground with
    it than without an observer, 25 % longer with this one). The exception that stops the grounding waits
    in `error` (clingo raises a RuntimeError in its place)."""

    def __init__(self, limit: int | None, deadline: float | None):
        self.count = 0
        self.limit = limit if limit is not None else sys.maxsize
        self.deadline = deadline if deadline is not None else float("inf")
        self.error: BaseException | None = None
        self._callbacks = (
            _ffi.callback(_RULE, self._rule, onerror=self._stop),
            _ffi.callback(_WEIGHT_RULE, self._weight_rule, onerror=self._stop),
        )
        self._observer = _ffi.new("clingo_ground_program_observer_t*")
        self._observer.rule, self._observer.weight_rule = self._callbacks

    def register(self, control: clingo.Control) -> None:
        _handle_error(_lib.clingo_control_register_observer(control._rep, self._observer, False, _ffi.NULL))

    def raise_error(self) -> None:
        """Raise the exception that stopped the grounding, if one did."""
        error, self.error = self.error, None
        if error is not None:
            raise error

    def _rule(
        self, choice: bool, head: object, head_size: int, body: object, body_size: int, data: object
    ) -> bool:
        self.count += 1
        if self.count > self.limit:
            raise Exceeded("size")
        if not self.count & 255 and time.monotonic() > self.deadline:
            raise Exceeded("time")
        return True

    def _weight_rule(self, choice: bool, head: object, size: int, lower: int, *rest: object) -> bool:
        return self._rule(choice, head, size, None, 0, None)

    def _stop(self, kind: type, error: BaseException, traceback: object) -> bool:
        """cffi's handler of an exception in the callback (a limit, or Ctrl-C surfacing there)."""
        self.error = error
        _lib.clingo_set_error(_lib.clingo_error_runtime, str(error).encode())
        return False


# ---------------------------------------------------------------- the watchdog


class _Watchdog:
    """Ends the process when the main thread is stuck in clingo past its limit or after Ctrl-C."""

    def __init__(self) -> None:
        self.inside: tuple[float | None, str] | None = None  # (deadline, message) while in clingo
        self.interrupted_at: float | None = None
        self.previous_fd = -1
        self.read_fd = -1
        self.started = False

    def start(self) -> None:
        if self.started or threading.current_thread() is not threading.main_thread():
            return
        self.started = True
        read_fd, write_fd = os.pipe()
        os.set_blocking(write_fd, False)
        try:
            self.previous_fd = signal.set_wakeup_fd(write_fd, warn_on_full_buffer=False)
            self.read_fd = read_fd
        except ValueError:  # signals are not ours to watch (e.g. another thread owns them)
            os.close(read_fd)
            os.close(write_fd)
        threading.Thread(target=self._run, name="nesyc-clingo-watchdog", daemon=True).start()

    def _run(self) -> None:
        while True:
            if self.read_fd < 0:
                time.sleep(0.1)
            elif select.select([self.read_fd], [], [], 0.1)[0]:
                data = os.read(self.read_fd, 64)
                if self.previous_fd >= 0:
                    os.write(self.previous_fd, data)
                if signal.SIGINT in data and self.inside is not None:
                    self.interrupted_at = time.monotonic()
            self._check(time.monotonic())

    def _check(self, now: float) -> None:
        inside = self.inside
        if inside is None:
            self.interrupted_at = None
            return
        deadline, message = inside
        if self.interrupted_at is not None and now - self.interrupted_at > _INTERRUPT_GRACE:
            self._exit("nesyc: interrupted", 130)
        if deadline is not None and now > deadline + _STUCK_GRACE:
            self._exit(f"nesyc: error: {message}", 1)

    @staticmethod
    def _exit(line: str, code: int) -> None:
        try:
            sys.stdout.flush()
        except (OSError, ValueError):
            pass
        os.write(2, (line + "\n").encode())
        os._exit(code)


_watchdog = _Watchdog()


@contextmanager
def inside_clingo(deadline: float | None, message: str) -> Iterator[None]:
    """Mark a call into clingo from the main thread, so the watchdog can end it if it never returns."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _watchdog.start()
    _watchdog.inside = (deadline, message)
    try:
        yield
    finally:
        _watchdog.inside = None


# ---------------------------------------------------------------- a child process


def run_in_child(work: Callable[[], T], deadline: float | None, limits: Limits) -> T:
    """The result of `work()`, computed in a forked child that the parent ends at the deadline or on Ctrl-C.

    The child starts from a copy of this process, so state prepared here (e.g. facts already grounded) is
    there at no cost, and whatever it grounds vanishes with it. Exceptions come back and are raised here.
    Without fork (e.g. on Windows) `work` runs here.
    """
    if not hasattr(os, "fork"):
        return work()
    read_fd, write_fd = os.pipe()
    pid = 0
    # a Ctrl-C from just before the fork until the parent holds the child's pid, or while the child is
    # being ended, waits: so the cleanup always ends the child
    with _DeferredInterrupt() as interrupt:
        try:
            pid = os.fork()
            if pid == 0:
                _child(work, read_fd, write_fd, interrupt)
            os.close(write_fd)
            interrupt.raise_now()  # the child can be ended now: Ctrl-C interrupts the wait below
            data = _read_until(read_fd, deadline, limits)
        finally:
            interrupt.defer()
            if pid:
                _end(pid)
            os.close(read_fd)
    if not data:
        raise LimitError(
            f"clingo's process ended without an answer (out of memory?); lower the examples or raise {limits.size_option}",
            "size",
        )
    ok, value = pickle.loads(data)
    if ok:
        return value
    raise value


def _child(work: Callable[[], object], read_fd: int, write_fd: int, interrupt: _DeferredInterrupt) -> None:
    """The forked child: send work()'s result or exception up the pipe and exit; never returns."""
    try:
        signal.signal(signal.SIGINT, signal.SIG_DFL)  # the parent reports the interrupt
        os.close(read_fd)
        if interrupt.interrupted:
            os._exit(130)
        try:
            payload = pickle.dumps((True, work()))
        except BaseException as exc:
            payload = _pickled_error(exc)
        with os.fdopen(write_fd, "wb") as pipe:
            pipe.write(payload)
    finally:
        os._exit(0)


class _DeferredInterrupt:
    """A context in which SIGINT is deferred: a Ctrl-C only sets `interrupted`. `raise_now()`, and the
    exit, put the handler back and let it take a Ctrl-C deferred (Python's raises KeyboardInterrupt there);
    `defer()` defers again. Outside the main thread, where no handler runs, it does nothing."""

    def __init__(self) -> None:
        self.interrupted = False
        self.deferring = False
        self.previous: object = None

    def __enter__(self) -> _DeferredInterrupt:
        self.defer()
        return self

    def __exit__(self, *exc: object) -> None:
        self.raise_now()

    def defer(self) -> None:
        if not self.deferring and threading.current_thread() is threading.main_thread():
            self.previous = signal.signal(signal.SIGINT, self._note)
            self.deferring = True

    def _note(self, signum: int, frame: object) -> None:
        self.interrupted = True

    def raise_now(self) -> None:
        if self.deferring:
            self.deferring = False
            signal.signal(signal.SIGINT, self.previous)  # type: ignore[arg-type]
        if self.interrupted:
            self.interrupted = False
            if callable(self.previous):  # Python's own handler raises KeyboardInterrupt
                self.previous(signal.SIGINT, None)
            elif self.previous == signal.SIG_DFL:
                signal.raise_signal(signal.SIGINT)


def _pickled_error(exc: BaseException) -> bytes:
    try:
        return pickle.dumps((False, exc))
    except Exception:
        return pickle.dumps((False, RuntimeError(f"{type(exc).__name__}: {exc}")))


def _read_until(fd: int, deadline: float | None, limits: Limits) -> bytes:
    chunks: list[bytes] = []
    stop = None if deadline is None else deadline + _STUCK_GRACE  # the child's own limit speaks first
    while True:
        wait = 0.1 if stop is None else max(0.0, min(0.1, stop - time.monotonic()))
        if select.select([fd], [], [], wait)[0]:
            chunk = os.read(fd, 1 << 16)
            if not chunk:
                return b"".join(chunks)
            chunks.append(chunk)
        elif stop is not None and time.monotonic() >= stop:
            raise limit_error(limits, "time", "grounding")


def _end(pid: int) -> None:
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    os.waitpid(pid, 0)


# ---------------------------------------------------------------- naming the statement that explodes

_MARKER = "__nesyc_statement"


def heaviest_statement(
    parts: Sequence[tuple[str, Sequence[str], str]],
    grounds: Sequence[Sequence[tuple[str, Sequence[int]]]],
    marked: Sequence[bool],
) -> tuple[int, int] | None:
    """(part index, statement line) of the statement that grounds to the most rules.

    `parts` are the (name, params, text) added to a solver, `grounds` its ground calls, and `marked` says
    which parts hold rules (the others are plain facts). Each rule gets a body atom `__nesyc_statement(i)`
    that is a free choice, so its ground rules keep that atom and can be counted; the replay of the ground
    calls stops after a bounded number of rules or seconds.
    """
    statements: list[tuple[int, int]] = []
    control = clingo.Control(["--warn=none"], message_limit=0)
    with cast.ProgramBuilder(control) as builder:
        for index, (name, params, text) in enumerate(parts):
            builder.add(cast.Program(_LOCATION, name, [cast.Id(_LOCATION, p) for p in params]))
            collected: list[cast.AST] = []
            cast.parse_string(text, collected.append, message_limit=0)
            for statement in collected:
                if marked[index] and statement.ast_type == cast.ASTType.Rule:
                    statement = statement.update(body=[*statement.body, _marker(len(statements))])
                    statements.append((index, statement.location.begin.line))
                if statement.ast_type != cast.ASTType.Program:
                    builder.add(statement)
        builder.add(cast.Program(_LOCATION, "__nesyc_markers", []))
        for i in range(len(statements)):
            builder.add(_choice(i))
    control.ground([("__nesyc_markers", [])])
    literals = {}
    for i in range(len(statements)):
        atom = control.symbolic_atoms[clingo.Function(_MARKER, [clingo.Number(i)])]
        if atom is not None:
            literals[atom.literal] = i
    counter = _StatementCounter(literals, time.monotonic() + _DIAGNOSIS_SECONDS)
    control.register_observer(counter)
    try:
        for call in grounds:
            control.ground([(name, [clingo.Number(a) for a in args]) for name, args in call])
    except (Exceeded, RuntimeError):
        pass
    if not counter.counts:
        return None
    top = max(counter.counts, key=lambda i: (counter.counts[i], -i))
    return statements[top]


_POSITION = cast.Position("<nesyc>", 1, 1)
_LOCATION = cast.Location(_POSITION, _POSITION)


def _marker_atom(i: int) -> cast.AST:
    number = cast.SymbolicTerm(_LOCATION, clingo.Number(i))
    return cast.SymbolicAtom(cast.Function(_LOCATION, _MARKER, [number], 0))


def _marker(i: int) -> cast.AST:
    return cast.Literal(_LOCATION, cast.Sign.NoSign, _marker_atom(i))


def _choice(i: int) -> cast.AST:
    element = cast.ConditionalLiteral(
        _LOCATION, cast.Literal(_LOCATION, cast.Sign.NoSign, _marker_atom(i)), []
    )
    return cast.Rule(_LOCATION, cast.Aggregate(_LOCATION, None, [element], None), [])


class _StatementCounter(clingo.backend.Observer):
    def __init__(self, literals: dict[int, int], deadline: float):
        self.literals, self.deadline = literals, deadline
        self.counts: dict[int, int] = {}
        self.total = 0

    def rule(self, choice: bool, head: Sequence[int], body: Sequence[int]) -> None:
        for literal in body:
            index = self.literals.get(literal)
            if index is not None:
                self.counts[index] = self.counts.get(index, 0) + 1
                break
        self.total += 1
        if self.total > _DIAGNOSIS_RULES or time.monotonic() > self.deadline:
            raise Exceeded("diagnosis")

    def weight_rule(self, choice: bool, head: Sequence[int], lower: int, body: Sequence) -> None:
        self.rule(choice, head, [literal for literal, _ in body])


def limit_error(limits: Limits, kind: str, what: str, statement: tuple[str, str] | None = None) -> LimitError:
    """The LimitError for a limit hit in `what` (e.g. "grounding"); `statement` is (where, rule) when known."""
    if kind == "size":
        reason = f"{what} passed {limits.size_option} {limits.ground_rules} ground rules"
        fix = f"raise {limits.size_option} or bound the rule's variables"
    else:
        reason = f"{what} passed {limits.time_option} {limits.seconds:g}s"
        fix = f"raise {limits.time_option}" + (
            " or bound the rule's variables" if what == "grounding" else ""
        )
    if statement:
        where, rule = statement
        return LimitError(f"{where}: {reason}, mostly from the rule `{rule}`; {fix}", kind)
    return LimitError(f"{reason}; {fix}", kind)
