"""STRIPS priors on top of the search: a type for each argument, and the preconditions that deletes imply."""

from __future__ import annotations

from collections.abc import Sequence

from nesyc_cli import asp
from nesyc_cli.formats.records import Example
from nesyc_cli.induction.effects import EffectCandidate, EffectStats
from nesyc_cli.induction.lifting import Unit
from nesyc_cli.induction.pool import Candidate, SchemaState, mask
from nesyc_cli.induction.search import Objective
from nesyc_cli.logic.rules import Literal, holds
from nesyc_cli.logic.terms import Term, parse_atom

MIN_DELETE_SUPPORT = 3  # successes that showed the delete, before it counts as evidence of a precondition


def static_extension(examples: Sequence[Example]) -> dict[str, set[str]]:
    """The constants each unary static holds of."""
    members: dict[str, set[str]] = {}
    for e in examples:
        for fact in e.statics:
            name, _, rest = fact.partition("(")
            if rest and "," not in rest and "(" not in rest:
                members.setdefault(name, set()).add(rest.rstrip(")"))
    return members


def with_typing(
    chosen: list[Candidate], state: SchemaState, examples: Sequence[Example], extension: dict[str, set[str]]
) -> list[Candidate]:
    """Add a type for each argument: of the unary statics true of it in every admissible example, the
    narrowest that still holds of every constant seen in that position, failures included.

    The most general hypothesis leaves arguments untyped where no failure says otherwise, and a planner
    then flies a package as if it were an airplane. The narrowest static that covers everything tried in
    the position is the best guess at its declared type; a property that some tried constant lacks (say
    `openable` for `open`) is left to the search, which weighs the failures it explains."""
    positives = [examples[i] for i in state.members if examples[i].label]
    if len(positives) < 2:
        return chosen
    out = list(chosen)
    bodies = {c.body for c in chosen}
    for position, variable in enumerate(state.variables):
        seen = {_argument(examples[i].action, position) for i in state.members}
        common = None
        for e in positives:
            arg = _argument(e.action, position)
            having = {f.partition("(")[0] for f in e.statics if f == f"{f.partition('(')[0]}({arg})"}
            common = having if common is None else common & having
        covering = [n for n in sorted(common or ()) if seen <= extension.get(n, set())]
        if not covering:
            continue
        best = min(covering, key=lambda n: len(extension[n]))
        unit = Unit.of([Literal(Term(best, (Term(variable),)), negated=True)])
        candidate = state.units.get(unit)
        if candidate is not None and (unit,) not in bodies:
            out.append(Candidate(candidate.body, candidate.covers, typing=True))
    return out


def with_deleted(
    chosen: list[Candidate],
    state: SchemaState,
    effects: list[tuple[EffectCandidate, EffectStats]],
    objective: Objective,
) -> list[Candidate]:
    """Add, as a precondition, each fluent over the action's arguments that the action always deletes,
    where no success lacked it, some failure did, and at least three successes showed the delete (one
    could be a delete of what merely happened to hold): in STRIPS an action deletes only what held, so
    `move(F,T2,D)` deleting `at(F)` is itself the evidence that it needs `at(F)`, even where another
    rule happened to reject the same failures first."""
    members = mask(state.members, len(objective.labels))
    bodies = {c.body for c in chosen}
    out = list(chosen)
    for effect, stat in effects:
        if (
            effect.kind != asp.DELETE
            or effect.existential
            or not effect.unconditional
            or stat.correct < MIN_DELETE_SUPPORT
        ):
            continue
        unit = Unit.of([holds(effect.fluent, negated=True)])
        candidate = state.units.get(unit)
        if candidate is None or (unit,) in bodies:
            continue
        covers = candidate.covers & members
        if not (covers & objective.labels).any() and (covers & ~objective.labels).any():
            out.append(Candidate(candidate.body, candidate.covers, deleted=True))
    return out


def _argument(action: str, position: int) -> str:
    term = parse_atom(action)
    return str(term.args[position]) if term.args else ""
