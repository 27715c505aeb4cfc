"""Solving: a thin wrapper of clingo.Control that answers in plain data."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache

import clingo
from clingo._internal import _c_call, _lib
from clingo.statistics import StatisticsMap

from nesyc_cli.asp.limits import (
    Exceeded,
    GroundCounter,
    Limits,
    current,
    heaviest_statement,
    inside_clingo,
    limit_error,
)
from nesyc_cli.asp.program import Log, refuse_non_ascii
from nesyc_cli.errors import LimitError, NesycError, RuleError


def symbol_value(symbol: clingo.Symbol):
    """A clingo symbol as plain data: int, str, or (name, args) tuples."""
    if symbol.type == clingo.SymbolType.Number:
        return symbol.number
    if symbol.type == clingo.SymbolType.String:
        return symbol.string
    if symbol.type == clingo.SymbolType.Function:
        if not symbol.arguments:
            return ("-" if symbol.negative else "") + symbol.name
        return (
            ("-" if symbol.negative else "") + symbol.name,
            tuple(symbol_value(a) for a in symbol.arguments),
        )
    return str(symbol)


@dataclass
class SolveResult:
    satisfiable: bool | None
    models: list[list[str]]
    timed_out: bool = False
    statistics: dict = field(default_factory=dict)


class Solver:
    """A thin wrapper of clingo.Control for multi-shot solving with plain-data answers.

    Every grounding and solving of one Solver shares its limits (default: those in force, see
    `limits.use`): the time limit counts from the Solver's creation, the size limit counts all ground rules.
    """

    def __init__(self, options: Iterable[str] = (), limits: Limits | None = None):
        self.limits = limits or current()
        self._deadline = None if self.limits.seconds is None else time.monotonic() + self.limits.seconds
        self._log = Log()
        self._parts: list[tuple[str, Sequence[str], str, bool]] = []
        self._describe: list[Callable[[int], tuple[str, str]] | None] = []
        self._grounds: list[list[tuple[str, Sequence[int]]]] = []
        self._counter: GroundCounter | None = None
        self._pending: dict[str, list[tuple]] = {}  # part -> the add() calls it waits for (lazy)
        try:
            self._control = clingo.Control(["--warn=none", *options], logger=self._log, message_limit=5)
        except RuntimeError as exc:
            raise NesycError(f"bad clingo option in {' '.join(options)}: {exc}") from None

    def restart(self, limits: Limits) -> None:
        """Count time and ground rules afresh from here, under `limits`."""
        self.limits = limits
        self._deadline = None if limits.seconds is None else time.monotonic() + limits.seconds
        self._counter = None

    def add(
        self,
        text: str,
        part: str = "base",
        params: Sequence[str] = (),
        origin: str = "<program>",
        describe: Callable[[int], tuple[str, str]] | None = None,
        lazy: bool = False,
    ) -> None:
        """Add program text; `describe(line)` gives (FILE:LINE, rule text) of the rule behind a line of it.

        With `lazy` the text is parsed only when its part is first grounded (parsing costs more than a
        small grounding, so parts a solve may never need wait)."""
        if lazy:
            self._pending.setdefault(part, []).append((text, part, params, origin, describe))
            return
        self._add(text, part, params, origin)
        self._parts.append((part, tuple(params), text, True))
        self._describe.append(describe or _line_describer(text, origin))

    def add_facts(self, text: str, origin: str = "<facts>") -> None:
        """Ground facts of nesyc's own making (bounded by its input) at once, before any rule is grounded.

        They are not counted against the size limit, so the observer only sees the rules' output.
        """
        self._add(text, "__nesyc_facts", (), origin)
        self._parts.append(("__nesyc_facts", (), text, False))
        self._describe.append(None)
        try:
            with inside_clingo(self._deadline, self._stuck_message()):
                self._control.ground([("__nesyc_facts", [])])
        except RuntimeError:
            raise self._failed(origin) from None
        self._grounds.append([("__nesyc_facts", [])])

    def _add(self, text: str, part: str, params: Sequence[str], origin: str) -> None:
        refuse_non_ascii(text, origin)
        try:
            self._control.add(part, list(params), text)
        except RuntimeError:
            raise self._log.first_error(origin) or RuleError("syntax error", origin) from None

    def ground(self, parts: Sequence[tuple[str, Sequence[int]]], origin: str = "<program>") -> None:
        if self._counter is None:
            self._counter = GroundCounter(self.limits.ground_rules, self._deadline)
            self._counter.register(self._control)
        call: list[tuple[str, Sequence[int]]] = [(name, list(args)) for name, args in parts]
        for name, _ in call:
            for pending in self._pending.pop(name, ()):
                self.add(*pending)
        self._grounds.append(call)
        try:
            with inside_clingo(self._deadline, self._stuck_message()):
                self._control.ground([(name, [clingo.Number(a) for a in args]) for name, args in call])
        except RuntimeError:
            raise self._failed(origin) from None

    def _failed(self, origin: str) -> NesycError:
        """Why a grounding failed: a limit the counter hit (a Ctrl-C there is raised), or clingo's error."""
        try:
            if self._counter is not None:
                self._counter.raise_error()
        except Exceeded as exc:
            return self._limit_error(exc.kind)
        return self._log.first_error(origin) or RuleError("grounding failed", origin)

    def grounded_part(self, name: str) -> bool:
        """Whether a part of this name has been grounded."""
        return any(part == name for call in self._grounds for part, _ in call)

    def _stuck_message(self) -> str:
        if self.limits.seconds is None:
            return ""
        return f"{limit_error(self.limits, 'time', 'grounding')} (clingo did not stop in time)"

    def _limit_error(self, kind: str) -> LimitError:
        found = heaviest_statement([p[:3] for p in self._parts], self._grounds, [p[3] for p in self._parts])
        if found is None:
            return limit_error(self.limits, kind, "grounding")
        part, line = found
        describe = self._describe[part]
        return limit_error(self.limits, kind, "grounding", describe(line) if describe else None)

    def set_external(self, atom: str, value: bool | None) -> None:
        symbol = _term(atom)
        if value is None:
            self._control.release_external(symbol)
        else:
            self._control.assign_external(symbol, value)

    def solve(
        self,
        models: int = 1,
        timeout: float | None = None,
        shown_only: bool = True,
        clock: Callable[[], float] = time.monotonic,
    ) -> SolveResult:
        """Solve; past `timeout` seconds of `clock` the result says timed_out, past the time limit
        LimitError."""
        self._models(models)
        found: list[list[str]] = []
        stop = None if timeout is None else clock() + timeout

        def on_model(model: clingo.Model) -> None:
            found.append(sorted(str(s) for s in model.symbols(shown=shown_only, atoms=not shown_only)))

        with self._control.solve(on_model=on_model, async_=True) as handle:
            # short waits return to Python, so Ctrl-C and the clock are seen while clingo searches
            while not handle.wait(_WAIT):
                if stop is not None and clock() >= stop:
                    handle.cancel()
                    return SolveResult(None, found, timed_out=True)
                if self._deadline is not None and time.monotonic() >= self._deadline:
                    handle.cancel()
                    raise limit_error(self.limits, "time", "solving")
            outcome = handle.get()
        return SolveResult(bool(outcome.satisfiable), found)

    def symbols(self, models: int = 1) -> list[list[clingo.Symbol]]:
        """The shown symbols of up to `models` answer sets (for callers that read them as clingo terms)."""
        self._models(models)
        found: list[list[clingo.Symbol]] = []

        def on_model(model: clingo.Model) -> None:
            found.append(list(model.symbols(shown=True)))

        with self._control.solve(on_model=on_model, async_=True) as handle:
            while not handle.wait(_WAIT):
                if self._deadline is not None and time.monotonic() >= self._deadline:
                    handle.cancel()
                    raise limit_error(self.limits, "time", "solving")
            handle.get()
        return found

    def search_counts(self) -> dict[str, int]:
        """Of the last solve: its choices and conflicts, and the variables and constraints it searched.

        Unlike its time, these do not depend on the machine's load: with one thread and fixed options the
        same program gives the same counts."""
        statistics = _statistics(self._control)
        solvers, generator = statistics["solving"]["solvers"], statistics["problem"]["generator"]
        return {
            "choices": int(solvers["choices"]),
            "conflicts": int(solvers["conflicts"]),
            "variables": int(generator["vars"]),
            "constraints": int(generator["constraints"]),
        }

    def _models(self, models: int) -> None:
        solve = self._control.configuration.solve
        assert isinstance(solve, clingo.Configuration)
        solve.models = models

    def grounded_count(self) -> int:
        """How many atoms the grounding holds so far."""
        return len(self._control.symbolic_atoms)

    def grounded_atoms(self, atoms: Iterable[str]) -> list[bool]:
        """For each ground atom text, whether the grounder produced it (it may be true in some answer)."""
        symbolic = self._control.symbolic_atoms
        return [_term(a) in symbolic for a in atoms]

    def grounded_numbers(self, name: str) -> list[int]:
        """The numbers N of the ground atoms name(N) (for the planner's bounds)."""
        return [
            atom.symbol.arguments[0].number
            for atom in self._control.symbolic_atoms.by_signature(name, 1)
            if atom.symbol.arguments[0].type == clingo.SymbolType.Number
        ]

    def grounded_size(self, name: str, arity: int) -> int:
        """How many ground atoms name/arity the grounding holds."""
        return sum(1 for _ in self._control.symbolic_atoms.by_signature(name, arity))

    def grounded_args(self, name: str, arity: int, facts: bool = False) -> list[tuple[str, ...]]:
        """The arguments, as text, of every ground atom name/arity (with `facts`, of those that are facts)."""
        return [
            _arguments(atom.symbol, len(name), arity)
            for atom in self._control.symbolic_atoms.by_signature(name, arity)
            if not facts or atom.is_fact
        ]

    def grounded_at(self, name: str, arity: int, time: int, positive: bool = True) -> set[str]:
        """First arguments of the ground atoms name(X,...,time) (classically negated with positive=False)."""
        out = set()
        for atom in self._control.symbolic_atoms.by_signature(name, arity, positive):
            args = atom.symbol.arguments
            if args[-1].type == clingo.SymbolType.Number and args[-1].number == time:
                out.add(str(args[0]))
        return out


_WAIT = 0.05
# the planner asks for the same goal atoms and externals at every step, and parsing costs more than asking
_term = lru_cache(maxsize=1 << 14)(clingo.parse_term)


def _statistics(control: clingo.Control) -> StatisticsMap:
    """The statistics of the last solve, read lazily (clingo's Control.statistics copies them all)."""
    rep = _c_call("clingo_statistics_t*", _lib.clingo_control_statistics, control._rep)
    return StatisticsMap(rep, _c_call("uint64_t", _lib.clingo_statistics_root, rep))


def _arguments(symbol: clingo.Symbol, name_length: int, arity: int) -> tuple[str, ...]:
    """The arguments of name(A1,..,An) as text, split from the symbol's text at the commas outside
    brackets (reading each argument's symbol costs twice as much on big groundings)."""
    text = str(symbol)
    if '"' in text or text.startswith("-"):  # a string may hold brackets and commas
        return tuple(str(a) for a in symbol.arguments)
    inner = text[name_length + 1 : -1]
    out, start, at = [], 0, inner.find(",")
    while at >= 0:
        head = inner[start:at]
        if head.count("(") == head.count(")"):
            out.append(head)
            start = at + 1
        at = inner.find(",", at + 1)
    out.append(inner[start:])
    if len(out) != arity:  # a negated or unusual symbol: read it the slow way
        return tuple(str(a) for a in symbol.arguments)
    return tuple(out)


def _line_describer(text: str, origin: str) -> Callable[[int], tuple[str, str]]:
    lines = text.splitlines()

    def describe(line: int) -> tuple[str, str]:
        return f"{origin}:{line}", lines[line - 1].strip() if 0 < line <= len(lines) else "?"

    return describe


def solve_text(text: str, options: Iterable[str] = (), models: int = 1) -> SolveResult:
    solver = Solver(options)
    solver.add(text)
    solver.ground([("base", [])])
    return solver.solve(models=models)
