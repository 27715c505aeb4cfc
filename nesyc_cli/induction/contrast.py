"""Near misses in the working memory: an action failed, and the same action with one argument varied
succeeded (the agent's experiment, `agent/experiment.py`). One failure is too little evidence for the
search, which needs support; yet the contrast names what differs: a type of the varied argument that
the failing constant has and the succeeding one lacks. The constraint joining it with a type of an
argument both share (`:- action(grasp(O,G),T), disc(O), firm_grip(G).`) is the narrowest the pair
supports: it leaves the succeeding variant admitted, so it never bans the action outright, and it is
kept only if it blocks no success in T ∪ M.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from nesyc_cli import asp, scoring
from nesyc_cli.formats.records import Example
from nesyc_cli.induction.pool import LEARNER, Candidate, SchemaState, coverage, mask, unit_of
from nesyc_cli.logic.terms import parse_atom


def with_contrasts(
    chosen: list[Candidate], state: SchemaState, example_set: scoring.ExampleSet
) -> list[Candidate]:
    """`chosen` and, for each failure in M that it leaves admitted beside a success in M that differs
    from it in one argument, the narrowest contrast constraint that blocks it and no success."""
    examples = example_set.examples
    members = mask(state.members, len(examples))
    blocked = np.zeros(len(examples), dtype=bool)
    for candidate in chosen:
        blocked |= candidate.covers
    successes = members & np.array([bool(e.label) for e in examples])
    out = list(chosen)
    for index in state.members:
        failure = examples[index]
        if failure.label or failure.source != "M" or blocked[index]:
            continue
        rules = _contrasts(failure, [examples[i] for i in state.members], state)
        fitting = [
            (int(covers.sum()), rule.text, rule, covers)
            for rule, covers in zip(rules, coverage(rules, example_set), strict=True)
            if covers[index] and not (covers & successes).any()
        ]
        if fitting:
            _, _, rule, covers = min(fitting, key=lambda f: f[:2])
            out.append(Candidate((unit_of(rule),), covers, outside=rule))
            blocked |= covers
    return out


def _contrasts(failure: Example, examples: Sequence[Example], state: SchemaState) -> list[asp.Rule]:
    """The constraints a success in M beside `failure` supports."""
    failed = [str(a) for a in parse_atom(failure.action).args]
    texts: set[str] = set()
    for success in examples:
        if not success.label or success.source != "M":
            continue
        varied = [str(a) for a in parse_atom(success.action).args]
        differing = [i for i, (f, s) in enumerate(zip(failed, varied, strict=True)) if f != s]
        if len(differing) != 1:
            continue
        (i,) = differing
        lacking = _types(failed[i], failure.statics) - _types(varied[i], success.statics)
        for j, constant in enumerate(failed):
            if j == i:
                continue
            for shared in sorted(_types(constant, failure.statics)):
                for kind in sorted(lacking):
                    head = f"action({state.action},T)"
                    body = f"{shared}({state.variables[j]}), {kind}({state.variables[i]})"
                    texts.add(f":- {head}, {body}.")
    return [asp.Rule(t, asp.PRECONDITION, state.schema.name, origin=LEARNER) for t in sorted(texts)]


def _types(constant: str, statics: Sequence[str]) -> set[str]:
    """The unary statics of a constant: `disc` for `disc(disc_1)`."""
    return {s.split("(")[0] for s in statics if s.endswith(f"({constant})") and "," not in s}
