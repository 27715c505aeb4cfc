"""Continual mode: the old rules of a refined file are kept, dropped or carried over under their names.

Old preconditions start the search and stay unless the evidence now refutes them; rules of actions that
no example exercises stay as they were; a schema keeps the argument names the old file gave it, so a
refined file diffs cleanly.
"""

from __future__ import annotations

from nesyc_cli import asp, scoring
from nesyc_cli.induction.lifting import Schema
from nesyc_cli.induction.pool import Candidate, SchemaState, coverage, unit_of
from nesyc_cli.induction.rendering import LearnedRule
from nesyc_cli.logic import rules
from nesyc_cli.logic.rules import TIME
from nesyc_cli.logic.terms import Term


def old_variables(schema: Schema, old: asp.Program | None) -> list[str] | None:
    """The argument names the old rules use for this action."""
    for rule in old.rules if old else []:
        if rule.action != schema.name:
            continue
        try:
            parsed = rules.parse_rule(rule.text)
        except rules.RuleSyntaxError:
            continue
        literal = next((lit for lit in parsed.body if lit.action is not None), None)
        if literal is None or literal.atom.args[1] != TIME:
            continue
        args = literal.atom.args[0].args if isinstance(literal.atom.args[0], Term) else ()
        names = [str(a) for a in args]
        if (
            args
            and len(args) == schema.arity
            and len(set(names)) == len(names)
            and all(isinstance(a, Term) and a.is_variable and a.name[0] not in "_TY" for a in args)
        ):
            return names
    return None


def old_preconditions(
    old: asp.Program | None,
    states: dict[Schema, SchemaState],
    example_set: scoring.ExampleSet,
    bk_rules: list[asp.Rule],
) -> dict[Schema, list[Candidate]]:
    """The old constraints as candidates the search starts from."""
    if old is None:
        return {}
    records = old.of_kind(asp.PRECONDITION)
    out: dict[Schema, list[Candidate]] = {}
    by_name = {s.name: s for s in states}
    for record, cover in zip(records, coverage(records, example_set, bk_rules), strict=True):
        schema = by_name.get(record.action or "")
        if schema is not None:
            out.setdefault(schema, []).append(Candidate((unit_of(record),), cover, outside=record, old=True))
    return out


def untouched_old_rules(old: asp.Program | None, states: dict[Schema, SchemaState]) -> list[LearnedRule]:
    """Rules for actions that no example exercises stay as they were."""
    if old is None:
        return []
    names = {s.name for s in states}
    return [
        LearnedRule(r, f"{r.action}", r.comment or "% kept: no examples of this action")
        for r in old.rules
        if r.kind != asp.BACKGROUND and r.action not in names
    ]


def old_effects(old: asp.Program | None, schema: Schema) -> list[LearnedRule]:
    """An action's old effects, where no transition of it was observed."""
    if old is None:
        return []
    return [
        LearnedRule(r, str(schema), r.comment or "% kept: no transitions observed")
        for r in old.of_kind(asp.ADD, asp.DELETE)
        if r.action == schema.name
    ]


def dropped_old_rules(old: asp.Program | None, learned: list[LearnedRule]) -> list[str]:
    """The texts of the old rules that the new hypothesis no longer contains."""
    if old is None:
        return []
    new = {rules.canonical(r.text) for r in learned}
    return [r.text for r in old.rules if r.kind != asp.BACKGROUND and rules.canonical(r.text) not in new]
