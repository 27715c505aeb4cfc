"""The hypothesis interpreter Ψ_interp: HI score, confusion counts and feedback (paper eq. 5, app. C.1).

A positive example is a true positive when the hypothesis admits its action; a negative example is a
false positive when the hypothesis admits an action that in fact failed.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache

from nesyc_cli import asp
from nesyc_cli.formats.records import Example
from nesyc_cli.logic.terms import parse_atom

SOURCES = ("T", "M")


@dataclass
class Counts:
    tp: float = 0.0
    fp: float = 0.0
    tn: float = 0.0
    fn: float = 0.0

    def add(self, label: int, admitted: bool, weight: float = 1.0) -> None:
        if label:
            if admitted:
                self.tp += weight
            else:
                self.fn += weight
        elif admitted:
            self.fp += weight
        else:
            self.tn += weight

    @property
    def positives(self) -> float:
        return self.tp + self.fn

    @property
    def negatives(self) -> float:
        return self.fp + self.tn


def _weighted_rate(hits: dict[str, float], totals: dict[str, float], lam: float) -> float:
    """λ·hits_T/|T| + (1−λ)·hits_M/|M|, dropping an empty set and renormalising the weights."""
    weights = {"T": lam, "M": 1.0 - lam}
    present = [s for s in SOURCES if totals[s] > 0]
    norm = sum(weights[s] for s in present)
    if not present:
        return 0.0
    if len(present) == 1 or norm == 0:  # one set left: its rate alone, weights renormalised to 1
        return sum(hits[s] / totals[s] for s in present) / len(present)
    return sum(weights[s] * hits[s] / totals[s] for s in present) / norm


def hi_score(
    by_source: dict[str, Counts], alpha: float = 0.5, lam: float = 0.5
) -> tuple[float, float, float]:
    """(HI, f_TPR, f_FPR) from weighted counts per source."""
    tpr = _weighted_rate(
        {s: by_source[s].tp for s in SOURCES}, {s: by_source[s].positives for s in SOURCES}, lam
    )
    fpr = _weighted_rate(
        {s: by_source[s].fp for s in SOURCES}, {s: by_source[s].negatives for s in SOURCES}, lam
    )
    return alpha * tpr - (1 - alpha) * fpr, tpr, fpr


# ---------------------------------------------------------------- evaluation


@dataclass
class ExampleResult:
    admitted: bool
    blocked_by: list[int] = field(default_factory=list)
    adds: set[str] = field(default_factory=set)
    deletes: set[str] = field(default_factory=set)


class ExampleSet:
    """Examples prepared once for batch evaluation of many rule sets."""

    def __init__(self, examples: Sequence[Example]):
        self.examples = list(examples)
        self.facts = asp.batch_facts((e.state, e.action, e.statics) for e in self.examples)

    def __len__(self) -> int:
        return len(self.examples)


def evaluate(
    program: asp.Program, examples: ExampleSet, exact: bool = False, options: Iterable[str] = ()
) -> list[ExampleResult]:
    """Admission and predicted effects of every example under the program's rules."""
    if exact:
        return [_evaluate_one(program, e, options) for e in examples.examples]
    outcome = asp.evaluate_batch(program.rules, examples.facts, options)
    results = [ExampleResult(admitted=i not in outcome.background_violations) for i in range(len(examples))]
    for index, hits in outcome.violations.items():
        for e in hits:
            results[e].blocked_by.append(index)
            results[e].admitted = False
    for per_example in outcome.adds.values():
        for e, fluents in per_example.items():
            results[e].adds |= fluents
    for per_example in outcome.deletes.values():
        for e, fluents in per_example.items():
            results[e].deletes |= fluents
    for r in results:
        r.blocked_by.sort()
        r.deletes -= r.adds  # PDDL applies deletes before adds: a fluent both deleted and added stays
    return results


def _evaluate_one(program: asp.Program, example: Example, options: Iterable[str]) -> ExampleResult:
    admitted, adds, deletes = asp.evaluate_one(
        program.text, example.state, example.action, example.statics, options
    )
    return ExampleResult(admitted=admitted, adds=adds, deletes=deletes)


def predicted_next_state(example: Example, result: ExampleResult) -> set[str]:
    return (set(example.state) - result.deletes) | result.adds


def _changes(before: Iterable[str], after: Iterable[str]) -> set[tuple[str, str]]:
    before, after = set(before), set(after)
    return {("+", f) for f in after - before} | {("-", f) for f in before - after}


@lru_cache(maxsize=65536)
def action_name(atom: str) -> str:
    return parse_atom(atom).name


# ---------------------------------------------------------------- summaries


def _confusion(counts: Counts) -> dict:
    return {"tp": _num(counts.tp), "fp": _num(counts.fp), "tn": _num(counts.tn), "fn": _num(counts.fn)}


def _num(value: float) -> float | int:
    return int(value) if float(value).is_integer() else round(value, 6)


def _ratio(a: float, b: float) -> float | None:
    return round(a / b, 6) if b else None


def summarize(
    examples: Sequence[Example], results: Sequence[ExampleResult], alpha: float = 0.5, lam: float = 0.5
) -> dict:
    """The `nesyc score --json` object."""
    unweighted = {s: Counts() for s in SOURCES}
    weighted = {s: Counts() for s in SOURCES}
    per_action: dict[str, Counts] = {}
    for example, result in zip(examples, results, strict=True):
        unweighted[example.source].add(example.label, result.admitted)
        weighted[example.source].add(example.label, result.admitted, example.weight)
        per_action.setdefault(action_name(example.action), Counts()).add(example.label, result.admitted)
    hi, tpr, fpr = hi_score(weighted, alpha, lam)
    total = Counts(*(sum(getattr(unweighted[s], k) for s in SOURCES) for k in ("tp", "fp", "tn", "fn")))
    by_source = {}
    for s in SOURCES:
        c = unweighted[s]
        if c.positives + c.negatives:
            by_source[s] = {
                **_confusion(c),
                "tpr": _ratio(weighted[s].tp, weighted[s].positives),
                "fpr": _ratio(weighted[s].fp, weighted[s].negatives),
            }
    by_action = {
        name: {**_confusion(c), "precision": _ratio(c.tp, c.tp + c.fp), "recall": _ratio(c.tp, c.positives)}
        for name, c in sorted(per_action.items())
    }
    return {
        "hi": round(hi, 6),
        "tpr": round(tpr, 6),
        "fpr": round(fpr, 6),
        **_confusion(total),
        "examples": len(examples),
        "alpha": alpha,
        "lambda": lam,
        "by_source": by_source,
        "by_action": by_action,
        "effects": effect_quality(examples, results),
    }


def effect_quality(examples: Sequence[Example], results: Sequence[ExampleResult]) -> dict:
    """Precision and recall of the predicted changes (added and deleted fluents) on positives."""
    hits = predicted = actual = exact = scored = 0
    for example, result in zip(examples, results, strict=True):
        if not example.label or example.next_state is None:
            continue
        scored += 1
        state = set(example.state)
        truth = _changes(state, example.next_state)
        guess = _changes(state, (state - result.deletes) | result.adds)
        hits += len(truth & guess)
        predicted += len(guess)
        actual += len(truth)
        exact += truth == guess
    return {
        "precision": _ratio(hits, predicted),
        "recall": _ratio(hits, actual),
        "exact": _ratio(exact, scored),
        "examples": scored,
    }


def explain(program: asp.Program, examples: Sequence[Example], results: Sequence[ExampleResult]) -> str:
    """Feedback text: which examples each rule wrongly blocks, and which negatives nothing rejects."""
    lines: list[str] = []
    for index, rule in enumerate(program.rules):
        if rule.kind != asp.PRECONDITION:
            continue
        wrong = [examples[i].id for i, r in enumerate(results) if index in r.blocked_by and examples[i].label]
        if wrong:
            lines.append(
                f"Rule `{rule.text}` (line {rule.line}) wrongly blocks {len(wrong)} admissible "
                f"action{'s' if len(wrong) > 1 else ''}: {_listing(wrong, examples)}"
            )
    missed: dict[str, list[str]] = {}
    for example, result in zip(examples, results, strict=True):
        if not example.label and result.admitted:
            missed.setdefault(action_name(example.action), []).append(example.id)
    for name, ids in sorted(missed.items()):
        lines.append(
            f"No rule rejects {len(ids)} failed `{name}` action{'s' if len(ids) > 1 else ''}: "
            f"{_listing(ids, examples)}"
        )
    for example, result in zip(examples, results, strict=True):
        if example.label and example.next_state is not None:
            truth = _changes(example.state, example.next_state)
            guess = _changes(example.state, predicted_next_state(example, result))
            if truth != guess:
                lines.append(
                    f"Effects of {example.action} in {example.id}: missing "
                    f"{_signed(truth - guess)}, wrong {_signed(guess - truth)}"
                )
    return "\n".join(lines) + ("\n" if lines else "")


def _listing(ids: list[str], examples: Sequence[Example], limit: int = 5) -> str:
    by_id = {e.id: e for e in examples}
    shown = [f"{i} ({by_id[i].action} in state {{{', '.join(sorted(by_id[i].state))}}})" for i in ids[:limit]]
    more = f"; and {len(ids) - limit} more" if len(ids) > limit else ""
    return "; ".join(shown) + more


def _signed(changes: set[tuple[str, str]]) -> str:
    return "{" + ", ".join(f"{sign}{f}" for sign, f in sorted(changes, key=lambda c: (c[1], c[0]))) + "}"
