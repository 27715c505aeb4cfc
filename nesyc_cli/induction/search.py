"""Precondition search: pick constraint bodies by HI gain, over coverage computed by the batch scorer.

HI is linear in the weighted TP and FP counts, so blocking an example changes HI by a fixed amount:
a blocked positive costs α·λ_s/|E+_s|, a blocked negative gains (1−α)·λ_s/|E−_s|. The gain of a
candidate constraint is the sum over the examples it newly blocks, and rules of one action touch only
that action's examples, so each action schema is searched on its own.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np

from nesyc_cli.formats.records import Example
from nesyc_cli.induction.pool import Candidate
from nesyc_cli.scoring import SOURCES

EPSILON = 1e-9


class Objective:
    """Per-example HI value of being blocked.

    HI is normalised within each group of examples (an action schema's): a blocked positive of an action
    costs α·λ_s/|E+_s| of that action's positives, so a rarely seen action's few successes weigh as much
    as a common action's many, and are never traded for its failures."""

    def __init__(
        self,
        examples: Sequence[Example],
        alpha: float,
        lam: float,
        groups: Sequence[Sequence[int]] | None = None,
    ):
        self.labels = np.array([e.label for e in examples], dtype=bool)
        self.weights = np.array([e.weight for e in examples], dtype=float)
        sources = np.array([e.source for e in examples])
        self.memory = sources == "M"
        self.value = np.zeros(len(examples))
        share = {"T": lam, "M": 1.0 - lam}
        for group in groups if groups is not None else [range(len(examples))]:
            inside = np.zeros(len(examples), dtype=bool)
            inside[list(group)] = True
            for positive, scale in ((True, -alpha), (False, 1.0 - alpha)):
                mask = inside & (self.labels == positive)
                totals = {s: self.weights[mask & (sources == s)].sum() for s in SOURCES}
                present = [s for s in SOURCES if totals[s] > 0]
                norm = sum(share[s] for s in present)
                for s in present:
                    weight = share[s] / norm if len(present) > 1 and norm > 0 else 1.0 / len(present)
                    selected = mask & (sources == s)
                    self.value[selected] = scale * weight * self.weights[selected] / totals[s]

    def gain(self, newly_blocked: np.ndarray) -> float:
        return float(self.value[newly_blocked].sum())


@dataclass
class SearchSettings:
    bias: str = "general"
    min_support: int = 1
    min_purity: float = 0.75
    significance: float = 0.05
    tests: dict = field(default_factory=dict)  # candidates of each kind in the pool, set per search
    max_units: int = 2
    max_pair_pool: int = 400


def select(
    units: list[Candidate],
    objective: Objective,
    members: np.ndarray,
    settings: SearchSettings,
    start: list[Candidate] | None = None,
) -> list[Candidate]:
    """Choose constraints for one action schema; `members` masks that schema's examples."""
    labels = objective.labels
    if settings.bias == "safe":
        return [u for u in units if u.body[0].size == 1 and not (u.covers & members & labels).any()]
    pool = [u for u in units if (u.covers & members & ~labels).any()]
    if settings.max_units > 1:
        pool += _conjunctions(pool, members, labels, settings.max_pair_pool)
    kinds = [_kind(c) for c in pool]
    settings = replace(settings, tests={k: kinds.count(k) for k in set(kinds)})
    chosen = _greedy(pool, objective, members, settings, list(start or []))
    return _improve(chosen, pool, objective, members, settings, list(start or []))


def rule_set_value(chosen: list[Candidate], objective: Objective, members: np.ndarray) -> tuple[float, int]:
    """HI gain of a rule set, then (on ties) fewer admissible examples blocked."""
    blocked = np.zeros_like(members)
    for rule in chosen:
        blocked |= rule.covers & members
    return round(objective.gain(blocked), 9), -int((blocked & objective.labels).sum())


def _improve(chosen, pool, objective, members, settings, start, rounds: int = 3) -> list[Candidate]:
    """Local search: drop one chosen rule from the pool and re-run the greedy; keep what scores higher."""
    best, best_value = chosen, rule_set_value(chosen, objective, members)
    for _ in range(rounds):
        improved = False
        for rule in list(best):
            if rule.old:
                continue
            same = rule.covers & members
            rest = [c for c in pool if not np.array_equal(c.covers & members, same)]
            alternative = _greedy(rest, objective, members, settings, list(start))
            value = rule_set_value(alternative, objective, members)
            if value > best_value:
                best, best_value, pool, improved = alternative, value, rest, True
                break
        if not improved:
            break
    return best


@lru_cache(maxsize=100_000)
def fisher_p(hits: int, fired: int, negatives: int, total: int) -> float:
    """One-sided Fisher exact test: the chance that a rule firing on `fired` examples at random would
    catch at least `hits` of the `negatives` failures among `total` examples."""
    if fired == 0:
        return 1.0
    denominator = math.comb(total, fired)
    return (
        sum(
            math.comb(negatives, h) * math.comb(total - negatives, fired - h)
            for h in range(hits, min(fired, negatives) + 1)
        )
        / denominator
    )


def _significant(
    candidate: Candidate,
    objective: Objective,
    unexplained: np.ndarray,
    new: np.ndarray,
    settings: SearchSettings,
) -> bool:
    """Evidence from the experience set must beat chance; a failure in working memory is trusted as is.

    The test asks whether the rule separates the failures that the rules chosen so far leave unexplained
    from the successes better than a random rule would: a static that covers the five failures nothing
    else explains is significant even where most failures have other causes. The level is corrected by
    the square root of the number of candidates of the kind: the candidates are strongly correlated (a
    literal and its negation, one predicate on each argument), so a full Bonferroni would over-correct.
    One fluent literal over the action's own arguments (the simplest kind, plausible a priori) is held to
    the test only once the data allow it, that is once a rule firing on exactly the unexplained failures
    would pass: before that it is accepted on its HI gain alone."""
    if (new & ~objective.labels & objective.memory).any():
        return True
    kind = _kind(candidate)
    fired = candidate.covers & unexplained
    negatives = unexplained & ~objective.labels
    level = settings.significance / math.sqrt(max(settings.tests.get(kind, 1), 1))
    n_neg, total = int(negatives.sum()), int(unexplained.sum())
    if kind == "fluent" and fisher_p(n_neg, n_neg, n_neg, total) > level:
        return True
    return fisher_p(int((fired & negatives).sum()), int(fired.sum()), n_neg, total) <= level


def _needs_both(
    candidate: Candidate, objective: Objective, unexplained: np.ndarray, settings: SearchSettings
) -> bool:
    """A conjunction earns its second literal only if each part alone would also block significantly
    more successes: otherwise it is carving around a few mislabelled examples."""
    labels = objective.labels
    inside = candidate.covers & unexplained
    for part in candidate.parts:
        extra = part.covers & unexplained & ~candidate.covers
        union = inside | extra
        positives = int((union & labels).sum())
        p = fisher_p(int((extra & labels).sum()), int(extra.sum()), positives, int(union.sum()))
        if p > settings.significance:
            return False
    return True


def _kind(candidate: Candidate) -> str:
    """fluent: one fluent literal over the action's own arguments; static: one static literal; global: one
    fluent without arguments (`hand_empty`), which says nothing about the action's objects; else complex."""
    unit = candidate.body[0]
    if len(candidate.body) == 1 and unit.size == 1 and not unit.existentials:
        if not unit.literals:  # a rule from outside that forbids the action outright
            return "static"
        literal = unit.literals[0]
        if literal.is_comparison:
            return "complex"
        if literal.fluent is None:
            return "static"
        return "fluent" if literal.fluent.args else "global"
    return "complex"


def _greedy(pool, objective, members, settings, chosen: list[Candidate]) -> list[Candidate]:
    labels = objective.labels
    blocked = np.zeros_like(members)
    for rule in chosen:
        blocked |= rule.covers & members
    while True:
        best, best_key = None, None
        for candidate in pool:
            new = candidate.covers & members & ~blocked
            new_negatives = int((new & ~labels).sum())
            # a conjunction fits more by chance than a single unit, so it needs more evidence
            if new_negatives < settings.min_support + (len(candidate.body) > 1):
                continue
            if new_negatives < settings.min_purity * int(new.sum()):
                continue
            gain = objective.gain(new)
            if gain <= EPSILON or not _significant(candidate, objective, members & ~blocked, new, settings):
                continue
            if candidate.parts and not _needs_both(candidate, objective, members & ~blocked, settings):
                continue
            # on ties: simpler, then the rule that rejects more failures in all (more evidence for it)
            key = (
                round(gain, 12),
                -candidate.size,
                -sum(u.existentials for u in candidate.body),
                int((candidate.covers & members & ~labels).sum()),
                _sort_text(candidate),
            )
            if best_key is None or key > best_key:
                best, best_key = candidate, key
        if best is None:
            break
        chosen.append(best)
        blocked |= best.covers & members
    return _prune(chosen, objective, members)


def _sort_text(candidate: Candidate) -> tuple:
    # prefer, at equal gain, the lexicographically smallest body; negate characters to flip max()
    return tuple(-ord(c) for c in " ".join(u.text for u in candidate.body))


def _conjunctions(
    pool: list[Candidate], members: np.ndarray, labels: np.ndarray, limit: int
) -> list[Candidate]:
    """Pairs of units whose conjunction blocks fewer positives than either alone."""
    impure = [u for u in pool if (u.covers & members & labels).any()]
    impure.sort(key=lambda u: (-int((u.covers & members & ~labels).sum()), u.body))
    impure = impure[:limit]
    out = []
    for i, a in enumerate(impure):
        for b in impure[i + 1 :]:
            both = a.covers & b.covers
            if not (both & members & ~labels).any():
                continue
            if (both & members & labels).sum() < min(
                (a.covers & members & labels).sum(), (b.covers & members & labels).sum()
            ):
                out.append(Candidate(a.body + b.body, both, parts=(a, b)))
    return out


def _prune(chosen: list[Candidate], objective: Objective, members: np.ndarray) -> list[Candidate]:
    """Drop rules whose examples are all blocked by the others anyway."""
    kept = list(chosen)
    for rule in reversed(chosen):
        others = np.zeros_like(members)
        for other in kept:
            if other is not rule:
                others |= other.covers & members
        gain = objective.gain(rule.covers & members & ~others)
        # a rule carried over is kept unless the evidence now refutes it; a new one must earn its place
        if gain < -EPSILON if rule.old else gain <= EPSILON:
            kept.remove(rule)
    return kept
