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
from dataclasses import dataclass

from nesyc_cli.formats.records import Example
from nesyc_cli.logic.terms import Term, constant_names, parse_atom

MAX_CATEGORY_VALUES = 6


@dataclass(frozen=True, order=True)
class Unit:
    """A conjunct of a constraint body, with the number of literals it costs."""

    text: str
    size: int
    existentials: int = 0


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


def _lift(term: Term | int, binding: dict[str, str], fresh: list[str]) -> str:
    """Replace bound constants by their variables and others by @1, @2... (same constant, same mark)."""
    if isinstance(term, int):
        return str(term)
    if not term.args:
        key = term.name
        if key in binding:
            return binding[key]
        if key not in fresh:
            fresh.append(key)
        return f"@{fresh.index(key) + 1}"
    return f"{term.name}({','.join(_lift(a, binding, fresh) for a in term.args)})"


def lift_fact(fact: str, binding: dict[str, str], fresh: list[str]) -> str:
    """A fact with its constants lifted; a fact without arguments (`hand_empty`) stays as it is."""
    term = parse_atom(fact)
    return term.name if not term.args else _lift(term, binding, fresh)


def _wrap(fact: str, fluent: bool) -> str:
    return f"holds({fact},T)" if fluent else fact


class Vocabulary:
    """Collects the units found in the bottom clauses of one action schema's examples."""

    def __init__(self, schema: Schema, variables: list[str], max_existentials: int = 1):
        self.schema, self.variables = schema, variables
        self.max_existentials = max_existentials
        self.units: set[Unit] = set()
        self.categories: dict[int, Counter] = defaultdict(Counter)

    @property
    def head(self) -> str:
        args = ",".join(self.variables)
        return f"action({self.schema.name}({args}),T)" if args else f"action({self.schema.name},T)"

    def add_example(self, example: Example) -> None:
        action = parse_atom(example.action)
        constants = [str(a) for a in action.args]
        binding: dict[str, str] = {}
        for constant, variable in zip(constants, self.variables, strict=True):
            binding.setdefault(constant, variable)
        mentioned = set().union(*(constant_names(f) for f in (*example.state, *example.statics)))
        self._argument_relations(constants, mentioned)
        facts = [(f, True) for f in example.state] + [(f, False) for f in example.statics]
        anchors: dict[str, list[str]] = defaultdict(list)
        for fact, fluent in facts:
            fresh: list[str] = []
            lifted = lift_fact(fact, binding, fresh)
            if not fresh:
                self.units.add(Unit(_wrap(lifted, fluent), 1))
                self.units.add(Unit("not " + _wrap(lifted, fluent), 1))
            elif len(fresh) <= self.max_existentials:
                # a static about other objects only ("some block exists") tells worlds apart, not states
                if fluent or _mentions(lifted, self.variables):
                    self.units.add(Unit(_wrap(_marks_to(lifted, "Y"), fluent), 1, len(fresh)))
                if len(fresh) == 1 and _mentions(lifted, self.variables):  # joined to the action's arguments
                    anchors[fresh[0]].append(_wrap(_marks_to(lifted, "Y"), fluent))
        for constant, anchor_texts in anchors.items():
            self._linked_pairs(constant, anchor_texts, facts, binding)

    def _argument_relations(self, constants: list[str], mentioned: set[str]) -> None:
        for i, ci in enumerate(constants):
            if ci not in mentioned:  # a parameter such as a grip or a direction, not an object of the world
                self.categories[i][ci] += 1
            for j in range(i + 1, len(constants)):
                a, b = self.variables[i], self.variables[j]
                self.units.add(Unit(f"{a} = {b}" if ci == constants[j] else f"{a} != {b}", 1))

    def _linked_pairs(self, constant: str, anchor_texts: list[str], facts, binding: dict[str, str]) -> None:
        """Two literals joined through one non-argument constant, e.g. at(O,Y1) and opened(Y1)."""
        local = dict(binding, **{constant: "Y1"})
        partners: list[str] = []
        for fact, fluent in facts:
            if constant not in constant_names(fact):
                continue
            fresh: list[str] = []
            lifted = lift_fact(fact, local, fresh)
            if not fresh:
                partners.append(_wrap(lifted, fluent))
        for anchor in anchor_texts:
            for variable in self.variables:
                self.units.add(Unit(f"{anchor}, Y1 != {variable}", 2, 1))
            for other in partners:
                if other != anchor:
                    self.units.add(Unit(f"{anchor}, {other}", 2, 1))
                    self.units.add(Unit(f"{anchor}, not {other}", 2, 1))

    def category_units(self) -> list[Unit]:
        """`G = power` units for argument positions that take few distinct values."""
        out = []
        for position, counts in self.categories.items():
            if 1 < len(counts) <= MAX_CATEGORY_VALUES and sum(counts.values()) >= 2 * len(counts):
                for value in counts:
                    if re.fullmatch(r"[a-z][A-Za-z0-9_]*|-?\d+", value):
                        out.append(Unit(f"{self.variables[position]} = {value}", 1))
        return out

    def all_units(self) -> list[Unit]:
        return sorted(self.units | set(self.category_units()))


def _mentions(lifted: str, variables: Iterable[str]) -> bool:
    names = set(re.findall(r"\b[A-Z][A-Za-z0-9_]*\b", lifted))
    return bool(names & set(variables))


def _marks_to(lifted: str, prefix: str) -> str:
    return re.sub(r"@(\d+)", lambda m: f"{prefix}{m.group(1)}", lifted)


def group_by_schema(examples: Iterable[Example]) -> dict[Schema, list[int]]:
    groups: dict[Schema, list[int]] = defaultdict(list)
    for index, example in enumerate(examples):
        groups[schema_of(example.action)].append(index)
    return dict(sorted(groups.items(), key=lambda kv: (kv[0].name, kv[0].arity)))
