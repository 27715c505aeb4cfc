"""Precondition search: pick constraint bodies by HI gain, over coverage computed by the batch scorer.

HI is linear in the weighted TP and FP counts, so blocking an example changes HI by a fixed amount:
a blocked positive costs α·λ_s/|E+_s|, a blocked negative gains (1−α)·λ_s/|E−_s|. The gain of a
candidate constraint is the sum over the examples it newly blocks, and rules of one action touch only
that action's examples, so each action schema is searched on its own.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache
from itertools import combinations

import numpy as np
from threadpoolctl import ThreadpoolController

from nesyc_cli.formats.records import Example
from nesyc_cli.induction.pool import Candidate
from nesyc_cli.induction.possibility import Possible
from nesyc_cli.scoring import SOURCES

EPSILON = 1e-9
# the search ranks by gains summed in another order than Objective.gain sums them, and sums exactly every
# candidate within TOLERANCE of the best: far above that rounding error, so the choice is the exact one
TOLERANCE = 1e-7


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
        # T's successes of an action M saw only fail are evidence of a world that may have changed. For a
        # constraint that explains every fresh failure of the action (the precondition a shift added),
        # working memory keeps its share of f_TPR at its vacuous 1 (and `_Matrix.scores` leaves T's
        # successes out of the purity of such a constraint, for any action, if it blocks no success M
        # saw); other constraints are valued as before, with the shares renormalised over the sources
        # that have examples of each label
        self.renormalised = np.zeros(len(examples))
        share = {"T": lam, "M": 1.0 - lam}
        for group in groups if groups is not None else [range(len(examples))]:
            inside = np.zeros(len(examples), dtype=bool)
            inside[list(group)] = True
            tried = {s for s in SOURCES if (inside & (sources == s)).any()}
            for positive, scale in ((True, -alpha), (False, 1.0 - alpha)):
                mask = inside & (self.labels == positive)
                totals = {s: self.weights[mask & (sources == s)].sum() for s in SOURCES}
                present = [s for s in SOURCES if totals[s] > 0]
                vacuous = sorted({"M"} & tried - set(present)) if positive else []
                for s in present:
                    selected = mask & (sources == s)
                    for value, heard in ((self.value, present + vacuous), (self.renormalised, present)):
                        norm = sum(share[h] for h in heard)
                        weight = share[s] / norm if len(heard) > 1 and norm > 0 else 1.0 / len(present)
                        value[selected] = scale * weight * self.weights[selected] / totals[s]

    def gain(self, newly_blocked: np.ndarray) -> float:
        return float(self.value[newly_blocked].sum())


@dataclass
class SearchSettings:
    bias: str = "general"
    min_support: int = 1
    min_purity: float = 0.75
    significance: float = 0.05
    tests: dict = field(default_factory=dict)  # candidates of each kind in the pool, set per search
    max_units: int = 3
    max_pair_pool: int = 400
    objects: bool = True  # whether the action names objects: without, every fluent is over its arguments


def select(
    units: list[Candidate],
    objective: Objective,
    members: np.ndarray,
    settings: SearchSettings,
    start: list[Candidate] | None = None,
    possible: Possible | None = None,
) -> list[Candidate]:
    """Choose constraints for one action schema; `members` masks that schema's examples. With `possible`
    (an action the world may have changed, `induction/possibility.py`), no constraint is added that
    would leave the action no admitted example or sampled grounding."""
    labels = objective.labels
    if settings.bias == "safe":
        return [u for u in units if u.body[0].size == 1 and not (u.covers & members & labels).any()]
    # the matrix products are small: BLAS threads would spend more CPU waiting than they save
    with _blas().limit(limits=1, user_api="blas"):
        return _select(units, objective, members, settings, start or [], possible)


def _select(units, objective, members, settings, start, possible) -> list[Candidate]:
    labels = objective.labels
    columns = np.flatnonzero(members)
    rows = _rows(units, columns)
    failing = (rows & ~labels[columns]).any(axis=1)
    pool = [u for u, keep in zip(units, failing, strict=True) if keep]
    rows = rows[failing]
    singles, single_rows = pool, rows
    if settings.max_units > 1:
        pairs, pair_rows = _conjunctions(pool, rows, labels[columns], settings.max_pair_pool)
        pool, rows = pool + pairs, np.concatenate([rows, pair_rows])
    if settings.max_units > 2:
        triples, triple_rows = _exclusions(singles, single_rows, labels[columns], settings)
        pool, rows = pool + triples, np.concatenate([rows, triple_rows])
    kinds = [_kind(c, settings.objects) for c in pool]
    settings = replace(settings, tests={k: kinds.count(k) for k in set(kinds)})
    matrix = _Matrix(pool, rows, kinds, objective, columns, possible)
    everything = np.arange(len(pool))
    chosen = _greedy(matrix, everything, settings, list(start))
    return _improve(chosen, matrix, everything, settings, list(start))


@lru_cache(maxsize=1)
def _blas() -> ThreadpoolController:
    return ThreadpoolController()


def _rows(candidates: Sequence[Candidate], columns: np.ndarray) -> np.ndarray:
    """The candidates' coverage restricted to `columns`, one row each."""
    if not candidates:
        return np.zeros((0, len(columns)), dtype=bool)
    return np.stack([c.covers[columns] for c in candidates])


class _Matrix:
    """A schema's pool as a matrix, candidates × the schema's examples, so that one greedy step scores the
    whole pool in a few array operations. The counts it ranks by are exact integers; gains are ranked
    approximately and recomputed as `Objective.gain` sums them for the few candidates that tie for the
    best, so that the choice is the one a per-candidate loop makes."""

    def __init__(
        self,
        pool: list[Candidate],
        rows: np.ndarray,
        kinds: list[str],
        objective: Objective,
        columns: np.ndarray,
        table: Possible | None = None,
    ):
        self.pool, self.rows, self.kinds = pool, rows, kinds
        self.labels = objective.labels[columns]
        self.value = objective.value[columns]
        self.renormalised = objective.renormalised[columns]
        self.memory_failures = (objective.memory & ~objective.labels)[columns]
        self.old_successes = (~objective.memory & objective.labels)[columns]
        self.memory_successes = (objective.memory & objective.labels)[columns]
        self.columns = columns
        self.conjunction = np.array([len(c.body) - 1 for c in pool], dtype=int)
        self.failures = (rows & ~self.labels).sum(axis=1)
        self.dense = rows.astype(float)  # for matrix products; counts of 0/1 entries are exact in floats
        self._tails: dict[int, tuple] = {}
        self.table = table

    def admits(self, index: int, chosen: Sequence[Candidate], new: np.ndarray) -> bool:
        """Whether the candidate leaves what `induction/possibility.py` asks possible."""
        if self.table is None:
            return True
        fresh = new & self.memory_failures
        if not fresh.any():
            return not self.table.stale or self.table.admits(self.pool[index], chosen, [])
        old_failures = new & ~self.labels & ~self.memory_failures
        failed = [] if old_failures.any() else [int(c) for c in self.columns[fresh]]
        return self.table.admits(self.pool[index], chosen, failed)

    def scores(self, blocked: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per candidate, of the examples it would newly block: how many, how many failures, their gain.
        A candidate that explains every fresh failure left is valued as `Objective` says; if it blocks no
        success M saw either, the successes of T it blocks are of a world that M no longer shows (a log
        could be picked up; now only the grass can), and its purity is counted without them."""
        open_ = ~blocked
        fresh = open_ & self.memory_failures
        columns = [open_, open_ & ~self.labels, np.where(open_, self.value, 0.0)]
        columns += [np.where(open_, self.renormalised, 0.0), fresh]
        columns += [open_ & self.old_successes, open_ & self.memory_successes]
        stacked = (self.dense @ np.stack(columns, axis=1)).T
        fired, hits, gains, renormalised, explained, old_successes, memory_successes = stacked
        shift = self._shift(explained, int(fresh.sum()))
        unopposed = shift & (memory_successes == 0)
        return np.where(unopposed, fired - old_successes, fired), hits, np.where(shift, gains, renormalised)

    @staticmethod
    def _shift(explained, fresh: int):
        return (explained >= fresh) & (fresh > 0)

    def candidate_gain(self, new: np.ndarray, unexplained: np.ndarray) -> float:
        fresh = int((unexplained & self.memory_failures).sum())
        if self._shift(int((new & self.memory_failures).sum()), fresh):
            return self.gain(new)
        return float(self.renormalised[new].sum())

    def row(self, candidate: Candidate) -> np.ndarray:
        return candidate.covers[self.columns]

    def blocked_by(self, chosen: Sequence[Candidate]) -> np.ndarray:
        blocked = np.zeros(len(self.columns), dtype=bool)
        for rule in chosen:
            blocked |= self.row(rule)
        return blocked

    def gain(self, newly_blocked: np.ndarray) -> float:
        # the same elements in the same order as Objective.gain sums: the same float
        return float(self.value[newly_blocked].sum())

    def tail(self, index: int) -> tuple:
        """The tie-breaks after the gain: simpler, then the rule that rejects more failures in all (more
        evidence for it), then the lexicographically smallest body."""
        if index not in self._tails:
            candidate = self.pool[index]
            self._tails[index] = (
                -candidate.size,
                -sum(u.existentials for u in candidate.body),
                int(self.failures[index]),
                _sort_text(candidate),
            )
        return self._tails[index]


def rule_set_value(chosen: list[Candidate], objective: Objective, members: np.ndarray) -> tuple[float, int]:
    """HI gain of a rule set, then (on ties) fewer admissible examples blocked."""
    blocked = np.zeros_like(members)
    for rule in chosen:
        blocked |= rule.covers & members
    return round(objective.gain(blocked), 9), -int((blocked & objective.labels).sum())


def _set_value(chosen: list[Candidate], matrix: _Matrix) -> tuple[float, int]:
    blocked = matrix.blocked_by(chosen)
    return round(matrix.gain(blocked), 9), -int((blocked & matrix.labels).sum())


def _improve(chosen, matrix: _Matrix, active, settings, start, rounds: int = 3) -> list[Candidate]:
    """Local search: drop one chosen rule from the pool and re-run the greedy; keep what scores higher.
    A rule carried over is kept unless it blocks a success; then it is dropped the same way, from the
    start too, when the set without it scores higher: a put blamed on a clean sponge gives way to the
    closed cabinet once a clean sponge went in."""
    best, best_value = chosen, _set_value(chosen, matrix)
    for _ in range(rounds):
        improved = False
        for rule in list(best):
            if rule.old and not (matrix.row(rule) & matrix.labels).any():
                continue
            rest = active[~(matrix.rows[active] == matrix.row(rule)).all(axis=1)]
            kept = [s for s in start if s is not rule]
            alternative = _greedy(matrix, rest, settings, list(kept))
            value = _set_value(alternative, matrix)
            if value > best_value:
                best, best_value, active, start, improved = alternative, value, rest, kept, True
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
    kind: str, new: np.ndarray, matrix: _Matrix, failures: int, total: int, settings: SearchSettings
) -> bool:
    """Evidence from the experience set must beat chance; a failure in working memory is trusted as is.

    The test asks whether the rule separates the failures that the rules chosen so far leave unexplained
    (`failures` of the `total` unexplained examples) from the successes better than a random rule would:
    a static that covers the five failures nothing else explains is significant even where most failures
    have other causes. The level is corrected by the square root of the number of candidates of the kind:
    the candidates are strongly correlated (a literal and its negation, one predicate on each argument),
    so a full Bonferroni would over-correct. One fluent literal over the action's own arguments (the
    simplest kind, plausible a priori; for an action without arguments, any fluent) is held to the test
    only once the data allow it, that is once a rule firing on exactly the unexplained failures would
    pass: before that it is accepted on its HI gain alone."""
    if (new & matrix.memory_failures).any():
        return True
    level = settings.significance / math.sqrt(max(settings.tests.get(kind, 1), 1))
    if kind == "fluent" and fisher_p(failures, failures, failures, total) > level:
        return True
    return fisher_p(int((new & ~matrix.labels).sum()), int(new.sum()), failures, total) <= level


def _needs_both(
    candidate: Candidate, matrix: _Matrix, unexplained: np.ndarray, settings: SearchSettings
) -> bool:
    """A conjunction earns its second literal only if each part alone would also block significantly
    more successes: otherwise it is carving around a few mislabelled examples."""
    labels = matrix.labels
    covers = matrix.row(candidate)
    inside = covers & unexplained
    for part in candidate.parts:
        extra = matrix.row(part) & unexplained & ~covers
        union = inside | extra
        positives = int((union & labels).sum())
        p = fisher_p(int((extra & labels).sum()), int(extra.sum()), positives, int(union.sum()))
        if p > settings.significance:
            return False
    return True


def _kind(candidate: Candidate, objects: bool = True) -> str:
    """fluent: one fluent literal over the action's own arguments; static: one static literal; global: one
    fluent without arguments (`hand_empty`), which says nothing about the action's objects; exclusion: a
    type of one argument and types another is not (`_exclusions`), a family of its own; else complex."""
    if len(candidate.body) > 2:
        return "exclusion"
    unit = candidate.body[0]
    if len(candidate.body) == 1 and unit.size == 1 and not unit.existentials:
        if not unit.literals:  # a rule from outside that forbids the action outright
            return "static"
        literal = unit.literals[0]
        if literal.is_comparison:
            return "complex"
        if literal.fluent is None:
            return "static"
        # a fluent over no object says least about an action's objects, unless the action has none
        return "fluent" if literal.fluent.args or not objects else "global"
    return "complex"


def _greedy(matrix: _Matrix, active: np.ndarray, settings: SearchSettings, chosen: list[Candidate]):
    """Add the best constraint until none gains."""
    blocked = matrix.blocked_by(chosen)
    # a conjunction fits more by chance than a single unit, so it needs more evidence
    needed = settings.min_support + matrix.conjunction[active]
    while True:
        fired, hits, gains = (score[active] for score in matrix.scores(blocked))
        eligible = (hits >= needed) & (hits >= settings.min_purity * fired) & (gains > EPSILON - TOLERANCE)
        best = _best(matrix, active, np.flatnonzero(eligible), gains, blocked, settings, chosen)
        if best is None:
            break
        chosen.append(matrix.pool[best])
        blocked |= matrix.rows[best]
    return _prune(chosen, matrix)


def _best(
    matrix: _Matrix,
    active: np.ndarray,
    eligible: np.ndarray,
    gains: np.ndarray,
    blocked: np.ndarray,
    settings: SearchSettings,
    chosen: Sequence[Candidate] = (),
) -> int | None:
    """The candidate with the highest (gain, tie-breaks) that passes the tests, earlier in the pool on a
    full tie. Candidates are tried by falling approximate gain, so only those that tie for the best
    are tested and summed exactly."""
    unexplained = ~blocked
    failures, total = int((unexplained & ~matrix.labels).sum()), int(unexplained.sum())
    best, best_key = None, None
    ranked = eligible[np.argsort(-gains[eligible], kind="stable")]
    if matrix.table is not None and len(ranked):  # the tied best in one solve
        tied = ranked[gains[ranked] >= gains[ranked[0]] - TOLERANCE]
        matrix.table.rows([matrix.pool[int(active[p])] for p in tied])
    for position in ranked:
        if best_key is not None and gains[position] < best_key[0] - TOLERANCE:
            break
        index = int(active[position])
        new = matrix.rows[index] & unexplained
        gain = matrix.candidate_gain(new, unexplained)
        if gain <= EPSILON or not _significant(matrix.kinds[index], new, matrix, failures, total, settings):
            continue
        candidate = matrix.pool[index]
        if candidate.parts and not _needs_both(candidate, matrix, unexplained, settings):
            continue
        if not matrix.admits(index, chosen, new):
            continue
        key = (round(gain, 12), *matrix.tail(index), -int(position))
        if best_key is None or key > best_key:
            best, best_key = index, key
    return best


def _sort_text(candidate: Candidate) -> tuple:
    # prefer, at equal gain, the lexicographically smallest body; negate characters to flip max()
    return tuple(-ord(c) for c in " ".join(u.text for u in candidate.body))


def _conjunctions(
    pool: list[Candidate], rows: np.ndarray, labels: np.ndarray, limit: int
) -> tuple[list[Candidate], np.ndarray]:
    """Pairs of units whose conjunction blocks fewer positives than either alone, with their rows; the
    counts of every pair come from two matrix products."""
    admitted, rejected = (rows & labels).sum(axis=1), (rows & ~labels).sum(axis=1)
    impure = np.array(
        sorted(np.flatnonzero(admitted > 0), key=lambda i: (-int(rejected[i]), pool[i].body))[:limit],
        dtype=int,
    )
    shown = rows[impure][:, labels].astype(np.float32)  # counts below 2**24 are exact
    failed = rows[impure][:, ~labels].astype(np.float32)
    fewer = shown @ shown.T < np.minimum.outer(admitted[impure], admitted[impure])
    later = np.triu(np.ones((len(impure), len(impure)), dtype=bool), 1)
    first, second = np.nonzero(later & (failed @ failed.T > 0) & fewer)
    a_rows, b_rows = impure[first], impure[second]
    covers = np.stack([c.covers for c in pool]) if pool else np.zeros((0, 0), dtype=bool)
    both = covers[a_rows] & covers[b_rows]
    pairs = [
        Candidate(pool[a].body + pool[b].body, cover, parts=(pool[a], pool[b]))
        for a, b, cover in zip(a_rows, b_rows, both, strict=True)
    ]
    return pairs, rows[a_rows] & rows[b_rows]


def _unary_static(candidate: Candidate) -> tuple[str, bool] | None:
    """(V, negated) for a single static literal over one argument variable, such as `not peg(B)`."""
    unit = candidate.body[0]
    if len(candidate.body) > 1 or unit.size > 1 or unit.existentials or len(unit.literals) != 1:
        return None
    literal = unit.literals[0]
    if literal.is_comparison or literal.fluent is not None or len(literal.atom.args) != 1:
        return None
    (variable,) = literal.variables or {""}
    return (variable, literal.negated) if variable else None


def _exclusions(
    pool: list[Candidate], rows: np.ndarray, labels: np.ndarray, settings: SearchSettings
) -> tuple[list[Candidate], np.ndarray]:
    """Triples `p(V), not q(W), not r(W)`: a type of one argument and two types that another argument is
    not ("a piece goes onto a peg or a piece": the rule forbids what is neither). Only triples that
    block enough failures, purely enough, and fewer successes than each pair of their literals: every
    literal must be needed. Their parts are those three pairs, which `_needs_both` tests."""
    typed: dict[tuple[str, bool], list[int]] = defaultdict(list)
    for index, candidate in enumerate(pool):
        if (key := _unary_static(candidate)) is not None:
            typed[key].append(index)
    covers = np.stack([c.covers for c in pool]) if pool else np.zeros((0, 0), dtype=bool)
    found: list[tuple[int, int, int]] = []
    for (variable, negated), excluded in sorted(typed.items()):
        if not negated:
            continue
        types = [i for (v, neg), idx in sorted(typed.items()) if v != variable and not neg for i in idx]
        if not types:
            continue
        type_rows = rows[types]
        for a, b in combinations(excluded, 2):
            neither = rows[a] & rows[b]
            if not (neither & ~labels).any():
                continue
            both = type_rows & neither
            hits, admitted = (both & ~labels).sum(axis=1), (both & labels).sum(axis=1)
            fewer = np.minimum.reduce(
                [(type_rows & rows[a] & labels).sum(axis=1), (type_rows & rows[b] & labels).sum(axis=1)]
            )
            fewer = np.minimum(fewer, int((neither & labels).sum()))
            keep = (hits >= settings.min_support + 2) & (hits >= settings.min_purity * (hits + admitted))
            found += [(types[k], a, b) for k in np.flatnonzero(keep & (admitted < fewer))]
    triples = []
    for k, a, b in found:
        parts = tuple(
            Candidate(pool[x].body + pool[y].body, covers[x] & covers[y]) for x, y in ((k, a), (k, b), (a, b))
        )
        body = pool[k].body + tuple(sorted(pool[a].body + pool[b].body))
        triples.append(Candidate(body, parts[0].covers & covers[b], parts=parts))
    out_rows = np.stack([rows[k] & rows[a] & rows[b] for k, a, b in found]) if found else rows[:0]
    return triples, out_rows


def _prune(chosen: list[Candidate], matrix: _Matrix) -> list[Candidate]:
    """Drop rules whose examples are all blocked by the others anyway."""
    rows = {id(rule): matrix.row(rule) for rule in chosen}
    kept = list(chosen)
    for rule in reversed(chosen):
        others = np.zeros(len(matrix.columns), dtype=bool)
        for other in kept:
            if other is not rule:
                others |= rows[id(other)]
        gain = matrix.gain(rows[id(rule)] & ~others)
        # a rule carried over is kept unless the evidence now refutes it; a new one must earn its place
        if gain < -EPSILON if rule.old else gain <= EPSILON:
            kept.remove(rule)
    return kept


def without_redundant(
    chosen: list[Candidate], objective: Objective, members: np.ndarray, simple: Sequence[Candidate] = ()
) -> list[Candidate]:
    """Drop the complex constraints of the search (existentials, conjunctions) whose examples the others,
    the literals the Bayes factor added among them, block anyway, and put the simplest of `simple` (one
    literal over the action's arguments) in place of one whose remaining failures it blocks as well.
    The greedy search prefers the simpler of two rules only where they tie when it compares them; once
    the other rules are in, a complex rule may explain nothing they and one literal do not:
    `holds(at(Y1,L3),T), not obj(Y1)` (nothing else stands where a truck drives to, in a problem with one
    truck and one driver) once `driving(D,L)` is kept. Unlike a single literal, which the Bayes factor
    weighs on its own, such a claim about other objects has nothing else to support it. The most complex
    goes first."""
    kept = list(chosen)
    for rule in sorted((c for c in chosen if _complex(c)), key=_complexity):
        others = np.zeros_like(members)
        for other in kept:
            if other is not rule:
                others |= other.covers
        open_ = members & ~others
        gain = objective.gain(rule.covers & open_)
        index = kept.index(rule)
        if gain <= EPSILON:
            kept.pop(index)
            continue
        better = [c for c in simple if objective.gain(c.covers & open_) >= gain - EPSILON]
        if better:
            kept[index] = min(better, key=lambda c: (-objective.gain(c.covers & open_), _sort_text(c)))
    return kept


def _complexity(candidate: Candidate) -> tuple[int, int]:
    return -candidate.size, -sum(u.existentials for u in candidate.body)


def _complex(candidate: Candidate) -> bool:
    searched = not (candidate.old or candidate.typing or candidate.deleted or candidate.evidence)
    return searched and (len(candidate.body) > 1 or any(u.existentials or u.size > 1 for u in candidate.body))
