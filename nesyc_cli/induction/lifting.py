"""Lifted bottom clauses: the literals of an example turned into candidate rule bodies.

For an example whose action is `pick_up(mug_1,countertop_1)`, the action's arguments become variables
(O, C, ...), and each fact of the state and statics becomes a literal over those variables. Constants
that are not action arguments become existential variables, bounded per candidate. The candidate
"units" built here are what the θ-subsumption search combines:

- a bound literal, positive or negated: `holds(at(O,C),T)`, `not openable(C)`;
- an existential literal: `holds(holding(Y1),T)` ("holding anything");
- a linked pair sharing an existential: `holds(at(O,Y1),T), not holds(opened(Y1),T)`, or with an
  inequality `holds(robot_at(Y1),T), Y1 != C`;
- argument relations: `O = C`, `O != C`, and `G = power` for categorical argument positions.
"""

from __future__ import annotations

import re
from collections import Counter, defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from nesyc_cli.formats.records import Example
from nesyc_cli.logic.rules import Literal, action_literal, comparison, holds, print_body
from nesyc_cli.logic.terms import Term, constant_names, parse_atom, parse_term, variables

MAX_CATEGORY_VALUES = 6


@dataclass(frozen=True, order=True)
class Unit:
    """A conjunct of a constraint body, with the number of literals it costs.

    Units compare, hash and sort by their printed text, so pools and ties are ordered as the files are."""

    text: str
    size: int
    existentials: int = 0
    literals: tuple[Literal, ...] = field(default=(), compare=False)

    @classmethod
    def of(cls, literals: Sequence[Literal], existentials: int = 0) -> Unit:
        return cls(print_body(literals), max(1, len(literals)), existentials, tuple(literals))


@dataclass(frozen=True)
class Schema:
    name: str
    arity: int

    def __str__(self) -> str:
        return f"{self.name}/{self.arity}"


def schema_of(atom: str) -> Schema:
    term = parse_atom(atom)
    return Schema(term.name, term.arity)


def _initial(constant: str) -> str:
    letter = re.sub(r"[^A-Za-z]", "", constant)[:1].upper()
    return letter if letter and letter not in "TY" else "X"  # T is time, Y1, Y2... are existentials


def variable_names(schema: Schema, examples: Sequence[Example]) -> list[str]:
    """Readable, deterministic variable names per argument position (O for objects, R for receptacles...)."""
    names: list[str] = []
    for position in range(schema.arity):
        common: Counter[str] = Counter()
        for example in examples:
            arg = str(parse_atom(example.action).args[position])
            unary = {parse_atom(s).name for s in example.statics if s.endswith(f"({arg})")}
            common.update(unary)
        typed = sorted(n for n, c in common.items() if c == len(examples))
        base = _initial(typed[0]) if typed else "ABCDEFGHKLMNPQRS"[position % 16]
        name, k = base, 1
        while name in names:
            k += 1
            name = f"{base}{k}"
        names.append(name)
    return names


EXISTENTIAL = "Y"


def existential(index: int) -> Term:
    """The variable of the index-th constant that is not an action argument: Y1, Y2..."""
    return Term(f"{EXISTENTIAL}{index}")


def existential_index(name: str) -> int | None:
    digits = name[len(EXISTENTIAL) :]
    return int(digits) if name.startswith(EXISTENTIAL) and digits.isdigit() else None


def _lift(term: Term | int, binding: dict[str, str], fresh: list[str]) -> Term | int:
    if isinstance(term, int):
        return term
    if not term.args:
        if term.name in binding:
            return Term(binding[term.name])
        if term.name not in fresh:
            fresh.append(term.name)
        return existential(fresh.index(term.name) + 1)
    return Term(term.name, tuple(_lift(a, binding, fresh) for a in term.args))


def lift_fact(fact: str, binding: dict[str, str], fresh: list[str]) -> Term:
    """A fact with its bound constants replaced by their variables and the others by Y1, Y2... in order
    (same constant, same variable), which `fresh` collects; a fact without arguments stays as it is."""
    term = parse_atom(fact)
    lifted = _lift(term, binding, fresh) if term.args else term
    assert isinstance(lifted, Term)
    return lifted


def wrap(lifted: Term, fluent: bool, negated: bool = False) -> Literal:
    return holds(lifted, negated=negated) if fluent else Literal(lifted, negated)


class Vocabulary:
    """Collects the units found in the bottom clauses of one action schema's examples."""

    def __init__(self, schema: Schema, variables: list[str], max_existentials: int = 1):
        self.schema, self.variables = schema, variables
        self.max_existentials = max_existentials
        self.units: set[Unit] = set()
        self.categories: dict[int, Counter] = defaultdict(Counter)
        self.action = Term(schema.name, tuple(Term(v) for v in variables))

    @property
    def head(self) -> Literal:
        return action_literal(self.action)

    def add_example(self, example: Example) -> None:
        action = parse_atom(example.action)
        constants = [str(a) for a in action.args]
        binding: dict[str, str] = {}
        for constant, variable in zip(constants, self.variables, strict=True):
            binding.setdefault(constant, variable)
        mentioned = set().union(*(constant_names(f) for f in (*example.state, *example.statics)))
        self._argument_relations(constants, mentioned)
        facts = [(f, True) for f in example.state] + [(f, False) for f in example.statics]
        anchors: dict[str, list[Literal]] = defaultdict(list)
        for fact, fluent in facts:
            fresh: list[str] = []
            lifted = lift_fact(fact, binding, fresh)
            if not fresh:
                self.units.add(Unit.of([wrap(lifted, fluent)]))
                self.units.add(Unit.of([wrap(lifted, fluent, negated=True)]))
            elif len(fresh) <= self.max_existentials:
                # a static about other objects only ("some block exists") tells worlds apart, not states
                joined = mentions(lifted, self.variables)
                if fluent or joined:
                    self.units.add(Unit.of([wrap(lifted, fluent)], len(fresh)))
                # joined to the action's arguments; an action without arguments has nothing to join, so
                # its fluents anchor (`holds(holding(Y1),T), piece(Y1)` for letting go)
                if len(fresh) == 1 and (joined or (fluent and not self.variables)):
                    anchors[fresh[0]].append(wrap(lifted, fluent))
        for constant, anchor_literals in anchors.items():
            self._linked_pairs(constant, anchor_literals, facts, binding)

    def _argument_relations(self, constants: list[str], mentioned: set[str]) -> None:
        for i, ci in enumerate(constants):
            if ci not in mentioned:  # a parameter such as a grip or a direction, not an object of the world
                self.categories[i][ci] += 1
            for j in range(i + 1, len(constants)):
                a, b = Term(self.variables[i]), Term(self.variables[j])
                self.units.add(Unit.of([comparison(a, "=" if ci == constants[j] else "!=", b)]))

    def _linked_pairs(self, constant: str, anchors: list[Literal], facts, binding: dict[str, str]) -> None:
        """Two literals joined through one non-argument constant, e.g. at(O,Y1) and opened(Y1)."""
        local = dict(binding, **{constant: str(existential(1))})
        partners: list[tuple[Term, bool]] = []
        for fact, fluent in facts:
            if constant not in constant_names(fact):
                continue
            fresh: list[str] = []
            lifted = lift_fact(fact, local, fresh)
            if not fresh:
                partners.append((lifted, fluent))
        for anchor in anchors:
            for variable in self.variables:
                self.units.add(Unit.of([anchor, comparison(existential(1), "!=", Term(variable))], 1))
            for lifted, fluent in partners:
                other = wrap(lifted, fluent)
                if other != anchor:
                    self.units.add(Unit.of([anchor, other], 1))
                    self.units.add(Unit.of([anchor, wrap(lifted, fluent, negated=True)], 1))

    def category_units(self) -> list[Unit]:
        """`G = power` units for argument positions that take few distinct values."""
        out = []
        for position, counts in self.categories.items():
            if 1 < len(counts) <= MAX_CATEGORY_VALUES and sum(counts.values()) >= 2 * len(counts):
                for value in counts:
                    if re.fullmatch(r"[a-z][A-Za-z0-9_]*|-?\d+", value):
                        variable = Term(self.variables[position])
                        out.append(Unit.of([comparison(variable, "=", parse_term(value))]))
        return out

    def all_units(self) -> list[Unit]:
        return sorted(self.units | set(self.category_units()))


def mentions(lifted: Term, names: Iterable[str]) -> bool:
    return bool(variables(lifted) & set(names))


def group_by_schema(examples: Iterable[Example]) -> dict[Schema, list[int]]:
    groups: dict[Schema, list[int]] = defaultdict(list)
    for index, example in enumerate(examples):
        groups[schema_of(example.action)].append(index)
    return dict(sorted(groups.items(), key=lambda kv: (kv[0].name, kv[0].arity)))
