"""Solving: a thin wrapper of clingo.Control that answers in plain data."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import clingo

from nesyc_cli.asp.program import Log
from nesyc_cli.errors import NesycError, RuleError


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
    """A thin wrapper of clingo.Control for multi-shot solving with plain-data answers."""

    def __init__(self, options: Iterable[str] = ()):
        self._log = Log()
        try:
            self._control = clingo.Control(["--warn=none", *options], logger=self._log, message_limit=5)
        except RuntimeError as exc:
            raise NesycError(f"bad clingo option in {' '.join(options)}: {exc}") from None

    def add(
        self, text: str, part: str = "base", params: Sequence[str] = (), origin: str = "<program>"
    ) -> None:
        try:
            self._control.add(part, list(params), text)
        except RuntimeError:
            raise self._log.first_error(origin) or RuleError("syntax error", origin) from None

    def ground(self, parts: Sequence[tuple[str, Sequence[int]]], origin: str = "<program>") -> None:
        try:
            self._control.ground([(name, [clingo.Number(a) for a in args]) for name, args in parts])
        except RuntimeError:
            raise self._log.first_error(origin) or RuleError("grounding failed", origin) from None

    def set_external(self, atom: str, value: bool | None) -> None:
        symbol = clingo.parse_term(atom)
        if value is None:
            self._control.release_external(symbol)
        else:
            self._control.assign_external(symbol, value)

    def solve(self, models: int = 1, timeout: float | None = None, shown_only: bool = True) -> SolveResult:
        self._control.configuration.solve.models = models
        found: list[list[str]] = []

        def on_model(model: clingo.Model) -> None:
            found.append(sorted(str(s) for s in model.symbols(shown=shown_only, atoms=not shown_only)))

        with self._control.solve(on_model=on_model, async_=True) as handle:
            finished = handle.wait(timeout) if timeout is not None else (handle.wait() or True)
            if not finished:
                handle.cancel()
                return SolveResult(None, found, timed_out=True)
            outcome = handle.get()
        return SolveResult(bool(outcome.satisfiable), found)

    def grounded_count(self) -> int:
        """How many atoms the grounding holds so far."""
        return len(self._control.symbolic_atoms)

    def grounded_atoms(self, atoms: Iterable[str]) -> list[bool]:
        """For each ground atom text, whether the grounder produced it (it may be true in some answer)."""
        symbolic = self._control.symbolic_atoms
        return [clingo.parse_term(a) in symbolic for a in atoms]

    def grounded_at(self, name: str, arity: int, time: int, positive: bool = True) -> set[str]:
        """First arguments of the ground atoms name(X,...,time) (classically negated with positive=False)."""
        out = set()
        for atom in self._control.symbolic_atoms.by_signature(name, arity, positive):
            args = atom.symbol.arguments
            if args[-1].type == clingo.SymbolType.Number and args[-1].number == time:
                out.add(str(args[0]))
        return out


def solve_text(text: str, options: Iterable[str] = (), models: int = 1) -> SolveResult:
    solver = Solver(options)
    solver.add(text)
    solver.ground([("base", [])])
    return solver.solve(models=models)
