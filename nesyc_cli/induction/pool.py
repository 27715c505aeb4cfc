"""The candidate pool: per action schema, the units of its lifted bottom clauses and the rules proposed
from outside, each with the examples it blocks.

The learner's own candidates are rules as data (`nesyc_cli.logic.rules`), handed to the scorer as
records without being parsed again; only a model's text goes through `asp.load_rules`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from nesyc_cli import asp, scoring
from nesyc_cli.formats.records import Example
from nesyc_cli.induction.lifting import Schema, Unit, Vocabulary, existential, existential_index
from nesyc_cli.logic import rules
from nesyc_cli.logic.terms import Term, variables

LEARNER = "<learner>"
MODEL_BACKGROUND = "<model background>"  # the origin of background rules the model wrote (prompt 1)


@dataclass
class Guidance:
    """What the interpreter hands the generator for round b (paper Algorithm 1): the hypothesis
    H_{b-1} per schema, its HI, and the feedback about it (scoring.explain)."""

    hi: float | None = None
    feedback: str = ""
    previous: dict[Schema, list[str]] = field(default_factory=dict)


class Proposer(Protocol):
    """A model-backed generator: constraints and effect rules for a schema, and background rules."""

    def propose(
        self, schema: Schema, head: str, examples: list[Example], guidance: Guidance
    ) -> list[str]: ...

    def background_rules(self) -> list[str]: ...


@dataclass
class Candidate:
    body: tuple[Unit, ...]
    covers: np.ndarray  # bool per example: the constraint fires (blocks the action)
    outside: asp.Rule | None = None  # the rule as read, for rules from outside (old rules, a model)
    old: bool = False
    typing: bool = False
    deleted: bool = False  # added because the action deletes the fluent
    evidence: bool = False  # added by the Bayes factor of its literal (induction/evidence.py)
    parts: tuple = ()  # for a conjunction: the single-unit candidates it joins

    @property
    def size(self) -> int:
        return sum(u.size for u in self.body)

    def record(self, action: Term) -> asp.Rule:
        return self.outside or constraint_record(action, self.body)


def constraint_record(action: Term, body: Sequence[Unit]) -> asp.Rule:
    return as_record(rules.constraint(action, _renumber(body)))


def as_record(rule: rules.Rule) -> asp.Rule:
    """One of the learner's rules as the record asp scores: its text printed, its kind from its shape."""
    action = rule.action.name if rule.action else None
    if rule.head is None:
        return asp.Rule(str(rule), asp.PRECONDITION, action, origin=LEARNER)
    target = rule.head.atom.args[0] if rule.deletes else rule.head.atom  # holds(F,T+1)
    assert isinstance(target, Term)
    kind = asp.DELETE if rule.deletes else asp.ADD
    return asp.Rule(str(rule), kind, action, str(target.args[0]), origin=LEARNER)


def _renumber(units: Sequence[Unit]) -> list[rules.Literal]:
    """Give each unit's existential variables their own names (Y1, Y2, ...) within one body."""
    out: list[rules.Literal] = []
    offset = 0
    for unit in units:
        used = sorted({n for lit in unit.literals for v in lit.variables if (n := existential_index(v))})
        mapping: dict[str, Term | int] = {
            str(existential(n)): existential(offset + k + 1) for k, n in enumerate(used)
        }
        out += [literal.renamed(mapping) for literal in unit.literals]
        offset += len(used)
    return out


def unit_of(rule: asp.Rule) -> Unit:
    """A rule from outside as one unit: its body but the action (for the search's priors) and its size."""
    try:
        parsed = rules.parse_rule(rule.text)
    except rules.RuleSyntaxError:
        return Unit.of(())
    bound = variables(parsed.action) if parsed.action else set()
    conditions = parsed.conditions
    free = set().union(*(c.variables for c in conditions)) - bound - {"T", "_"}
    return Unit.of(conditions, len(free))


class SchemaState:
    """The pool of one action schema."""

    def __init__(self, schema: Schema, members: list[int], variables: list[str], max_existentials: int):
        self.schema = schema
        self.members = members
        self.variables = variables
        self.vocabulary = Vocabulary(schema, variables, max_existentials)
        self.units: dict[Unit, Candidate] = {}
        self.proposed: dict[str, Candidate] = {}
        self.proposed_effects: dict[str, asp.Rule] = {}  # the model's add and delete rules, by text

    @property
    def action(self) -> Term:
        return self.vocabulary.action

    def simple(self) -> list[Candidate]:
        """The pool's constraints of one literal over the action's arguments."""
        return [c for u, c in sorted(self.units.items()) if len(u.literals) == 1 and not u.existentials]

    def candidates(self, generator: str) -> list[Candidate]:
        if generator == "symbolic":
            return list(self.units.values())
        if generator == "llm":
            return list(self.proposed.values())
        return list(self.units.values()) + list(self.proposed.values())


def grow(
    states: dict[Schema, SchemaState],
    batch: list[int],
    examples: Sequence[Example],
    example_set: scoring.ExampleSet,
    generator: str,
    bk_rules: list[asp.Rule],
    proposer: Proposer | None,
    guidance: Guidance,
) -> None:
    """Add the batch's bottom-clause units and the model's proposals to each schema's pool; the model's
    background rules join `bk_rules` (in place) before anything is scored."""
    units: list[tuple[SchemaState, Unit]] = []
    proposals: list[tuple[SchemaState, str]] = []
    for schema, state in states.items():
        members = set(state.members)
        in_batch = [i for i in batch if i in members]
        if generator in ("symbolic", "hybrid"):
            for i in in_batch:
                state.vocabulary.add_example(examples[i])
            units += [(state, u) for u in state.vocabulary.all_units() if u not in state.units]
        if generator in ("llm", "hybrid") and proposer is not None and in_batch:
            for text in proposer.propose(
                schema, str(state.vocabulary.head), [examples[i] for i in in_batch], guidance
            ):
                if text not in state.proposed and text not in state.proposed_effects:
                    proposals.append((state, text))
    if proposer is not None:
        known = {r.text for r in bk_rules}
        new_bk = [t for t in proposer.background_rules() if t not in known]
        bk_rules += asp.load_rules("\n".join(new_bk), MODEL_BACKGROUND).rules if new_bk else []
    loaded = asp.load_rules("\n".join(t for _, t in proposals), "<model>").rules if proposals else []
    for (state, text), record in zip(proposals, loaded, strict=True):
        if record.kind != asp.PRECONDITION:
            state.proposed_effects[text] = record
    proposals = [(st, t) for (st, t), r in zip(proposals, loaded, strict=True) if r.kind == asp.PRECONDITION]
    outside = [r for r in loaded if r.kind == asp.PRECONDITION]
    own = [constraint_record(state.action, [u]) for state, u in units]
    covers = coverage(own + outside, example_set, bk_rules)
    for (state, unit), cover in zip(units, covers[: len(own)], strict=True):
        state.units[unit] = Candidate((unit,), cover)
    for (state, text), record, cover in zip(proposals, outside, covers[len(own) :], strict=True):
        state.proposed[text] = Candidate((unit_of(record),), cover, outside=record)


def coverage(
    records: list[asp.Rule], example_set: scoring.ExampleSet, bk_rules: Sequence[asp.Rule] = ()
) -> list[np.ndarray]:
    """Which examples each constraint blocks, from one batch solve of all of them."""
    if not records:
        return []
    outcome = asp.evaluate_batch([*bk_rules, *records], example_set.facts)
    out = []
    for index in range(len(bk_rules), len(bk_rules) + len(records)):
        covers = np.zeros(len(example_set), dtype=bool)
        covers[list(outcome.violations.get(index, ()))] = True
        out.append(covers)
    return out


def hypothesis(states: dict[Schema, SchemaState], choice, bk_rules: list[asp.Rule]) -> asp.Program:
    """The program of the chosen constraints and the background knowledge."""
    records = [c.record(states[s].action) for s, chosen in choice.items() for c in chosen]
    return asp.Program(records + bk_rules)


def mask(indices: list[int], n: int) -> np.ndarray:
    out = np.zeros(n, dtype=bool)
    out[indices] = True
    return out
