"""Rule F1 against reference (expert) rules, in the manner of the paper's Tables 13–14.

Two rules match when they behave the same on the examples given: a precondition rejects exactly the
same examples, an effect predicts exactly the same changes. So `holds(holding(Y1),T)` matches the
expert's `not holds(hand_empty,T)` wherever the two never disagree, and renamed variables never matter.
"""

from __future__ import annotations

from collections.abc import Sequence

from nesyc_cli import asp
from nesyc_cli.formats.records import Example
from nesyc_cli.scoring import ExampleSet


def _behaviour(program: asp.Program, examples: ExampleSet) -> list[tuple[str, str | None, frozenset]]:
    rules = program.of_kind(asp.PRECONDITION, asp.ADD, asp.DELETE)
    outcome = asp.evaluate_batch(rules, examples.facts)
    out = []
    for index, rule in enumerate(rules):
        seen: frozenset
        if rule.kind == asp.PRECONDITION:
            seen = frozenset(outcome.violations.get(index, ()))
        else:
            table = outcome.adds if rule.kind == asp.ADD else outcome.deletes
            seen = frozenset((e, f) for e, fluents in table.get(index, {}).items() for f in fluents)
        out.append((rule.kind, rule.action, seen))
    return out


def rule_f1(learned: asp.Program, reference: asp.Program, examples: Sequence[Example]) -> dict:
    """Precision, recall and F1 of the learned rules against the reference rules (behavioural match)."""
    prepared = ExampleSet(examples)
    ours, theirs = _behaviour(learned, prepared), _behaviour(reference, prepared)
    unmatched = list(theirs)
    matched = 0
    for item in ours:
        if item in unmatched:
            unmatched.remove(item)
            matched += 1
    precision = matched / len(ours) if ours else 0.0
    recall = matched / len(theirs) if theirs else 0.0
    f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
    return {
        "precision": round(precision, 4),
        "recall": round(recall, 4),
        "f1": round(f1, 4),
        "matched": matched,
        "learned": len(ours),
        "reference": len(theirs),
    }
