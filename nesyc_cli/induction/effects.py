"""Effect learning: lifted add and delete lists from positive transitions, conditional where needed.

A change whose fluent mentions only action arguments lifts directly (`holding(O)`). A change that
mentions one other constant is bound through the state: `go_to(L)` deletes `robot_at(Y1)` where
`holds(robot_at(Y1),T)` held, `Y1 != L`. Effects are lifted only: a change over constants that neither
the action nor the state ties to the action's objects (an exogenous event in the same step) is none of
the action's, and a change tied to the action's objects by neither its fluent nor a condition (`move_to(R)` dropping
what was held, Y1 bound by holding(Y1) alone) needs two transitions that show it: in one, the object may
have changed on its own. A change that names the action's objects is the action's from its first
success (a seed set may show `heat`, or `close` emptying what it closes, once). Candidates are scored by one batch solve; each is kept when
its predicted changes are right often enough, and otherwise refined by one condition literal.
Positives with no change at all are left out of the precision estimate: they are most often failed
actions recorded as successes (label noise), and an action that never changes anything has no
candidates in the first place.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property, lru_cache

from nesyc_cli import asp
from nesyc_cli.formats.records import Example
from nesyc_cli.induction.lifting import Vocabulary, existential, existential_index, lift_fact, mentions, wrap
from nesyc_cli.induction.pool import as_record
from nesyc_cli.logic import rules, terms
from nesyc_cli.logic.rules import Literal, comparison, holds
from nesyc_cli.logic.terms import Term, parse_atom, substitute, unify

# literals tying a new constant to the action's arguments kept per constant: bounds the effect search
MAX_TIE_LITERALS = 6


@dataclass(frozen=True)
class EffectCandidate:
    kind: str  # asp.ADD or asp.DELETE
    fluent: Term
    conditions: tuple[Literal, ...] = ()

    def rule(self, action: Term) -> rules.Rule:
        return rules.effect(action, self.fluent, self.kind == asp.DELETE, self.conditions)

    @cached_property
    def sort_key(self) -> tuple:
        """Candidates sort as their text does, so ties break the same way in every run."""
        return self.kind, str(self.fluent), tuple(str(c) for c in self.conditions)

    def __lt__(self, other: EffectCandidate) -> bool:
        return self.sort_key < other.sort_key

    @property
    def unconditional(self) -> bool:
        """No condition but, for a delete, that the fluent held."""
        return self.conditions in ((), (holds(self.fluent),))

    def detached(self, variables: Sequence[str]) -> bool:
        """Whether neither the fluent nor a condition names one of the action's arguments: a change tied to
        the action's objects by nothing but that it happened in the same step."""
        named = terms.variables(self.fluent).union(*(c.variables for c in self.conditions))
        return bool(terms.variables(self.fluent)) and not named & set(variables)

    @property
    def existential(self) -> bool:
        """Whether the fluent mentions an object other than the action's arguments (bound by the state)."""
        return any(existential_index(v) is not None for v in terms.variables(self.fluent))


@dataclass
class EffectStats:
    hits: set = field(default_factory=set)  # (example position, fluent) changes predicted rightly
    wrong: int = 0
    misses: list = field(default_factory=list)  # (example position, fluent) changes predicted wrongly
    on_held: set = field(default_factory=set)  # (example position, fluent) predicted for a fluent that held

    @property
    def correct(self) -> int:
        return len(self.hits)

    @property
    def support(self) -> int:
        """The transitions that showed a predicted change: one is a coincidence as often as an effect."""
        return len({position for position, _ in self.hits})

    @property
    def precision(self) -> float:
        return self.correct / (self.correct + self.wrong) if self.correct + self.wrong else 0.0


def _binding(example: Example, variables: list[str]) -> dict[str, str]:
    binding: dict[str, str] = {}
    for constant, variable in zip(_action_arguments(example.action), variables, strict=True):
        binding.setdefault(constant, variable)
    return binding


@lru_cache(maxsize=65536)
def _action_arguments(action: str) -> tuple[str, ...]:
    return tuple(str(a) for a in parse_atom(action).args)


def propose(example: Example, vocabulary: Vocabulary) -> set[EffectCandidate]:
    """Lifted add and delete candidates from one positive transition."""
    binding = _binding(example, vocabulary.variables)
    state, after = set(example.state), set(example.next_state or ())
    facts = [(f, True) for f in example.state] + [(f, False) for f in example.statics]
    out: set[EffectCandidate] = set()
    for kind, changed in ((asp.ADD, after - state), (asp.DELETE, state - after)):
        for fact in sorted(changed):
            fresh: list[str] = []
            lifted = lift_fact(fact, binding, fresh)
            if not fresh:
                out.add(EffectCandidate(kind, lifted))
                continue
            if len(fresh) != 1:
                continue  # effects are lifted: a change over other constants is not the action's
            binders = (
                [holds(lifted)]
                if kind == asp.DELETE
                else _binders(fresh[0], facts, binding, vocabulary.variables)
            )
            for binder in binders:
                out.add(EffectCandidate(kind, lifted, (binder,)))
                for variable in vocabulary.variables:
                    out.add(EffectCandidate(kind, lifted, (binder, _apart(variable))))
    return out


def _apart(variable: str) -> Literal:
    return comparison(existential(1), "!=", Term(variable))


def _binders(constant: str, facts, binding: dict[str, str], variables: list[str]) -> list[Literal]:
    """Literals that tie a new constant to the action's arguments, e.g. holds(on(O,Y1),T)."""
    out = set()
    y1 = str(existential(1))
    local = dict(binding, **{constant: y1})
    for fact, fluent in facts:
        fresh: list[str] = []
        lifted = lift_fact(fact, local, fresh)
        if not fresh and y1 in terms.variables(lifted) and mentions(lifted, variables):
            out.add(wrap(lifted, fluent))
    return sorted(out, key=str)[:MAX_TIE_LITERALS]


def evaluate_rules(
    records: Sequence[asp.Rule], facts: str, examples: Sequence[tuple[int, Example]]
) -> list[EffectStats]:
    """Right and wrong predicted changes of each add or delete rule (the learner's own or a model's) over
    positive transitions, in one batch solve."""
    return _evaluate_groups([(list(records), examples)], facts)[0]


def _evaluate_groups(
    groups: Sequence[tuple[list[asp.Rule], Sequence[tuple[int, Example]]]], facts: str
) -> list[list[EffectStats]]:
    """Each group's rules over its own transitions, all groups in one batch solve."""
    records = [record for group, _ in groups for record in group]
    if not records:
        return [[] for _ in groups]
    only = {position for _, examples in groups for position, _ in examples}
    outcome = asp.evaluate_batch(records, facts, only=only)
    out, offset = [], 0
    for group, examples in groups:
        out.append([_stats(record, offset + i, outcome, examples) for i, record in enumerate(group)])
        offset += len(group)
    return out


def _stats(
    record: asp.Rule, index: int, outcome: asp.BatchOutcome, examples: Sequence[tuple[int, Example]]
) -> EffectStats:
    stats = EffectStats()
    predictions = (outcome.adds if record.kind == asp.ADD else outcome.deletes).get(index, {})
    for position, example in examples:
        state, after = set(example.state), set(example.next_state or ())
        stats.on_held |= {(position, f) for f in predictions.get(position, ()) if f in state}
        if state == after:
            continue
        for fluent in predictions.get(position, ()):
            if (record.kind == asp.ADD) == (fluent in state):
                continue  # no change predicted
            truly = fluent in after if record.kind == asp.ADD else fluent not in after
            if truly:
                stats.hits.add((position, fluent))
            else:
                stats.wrong += 1
                stats.misses.append((position, fluent))
    return stats


@dataclass
class EffectSettings:
    min_precision: float = 0.9
    min_support: int = 2  # transitions showing a change that names none of the action's objects


def learn(
    vocabulary: Vocabulary, positives: Sequence[tuple[int, Example]], facts: str, settings: EffectSettings
) -> list[tuple[EffectCandidate, EffectStats]]:
    """The effect rules of one action schema."""
    return learn_all([(vocabulary, positives)], facts, settings)[0]


def learn_all(
    schemas: Sequence[tuple[Vocabulary, Sequence[tuple[int, Example]]]], facts: str, settings: EffectSettings
) -> list[list[tuple[EffectCandidate, EffectStats]]]:
    """The effect rules of each (vocabulary, positives): the candidates of all schemas are scored in one
    batch solve, and so are their refinements."""
    withs = [[(i, e) for i, e in positives if e.next_state is not None] for _, positives in schemas]
    ordered = [
        sorted(set().union(*(propose(e, vocabulary) for _, e in with_next)))
        for (vocabulary, _), with_next in zip(schemas, withs, strict=True)
    ]
    stats = _evaluate_candidates(ordered, schemas, withs, facts)
    pools = [list(zip(o, st, strict=True)) for o, st in zip(ordered, stats, strict=True)]
    refined = [
        _refinements(vocabulary, with_next, pool, settings)
        for (vocabulary, _), with_next, pool in zip(schemas, withs, pools, strict=True)
    ]
    more = _evaluate_candidates(refined, schemas, withs, facts)
    out = []
    for (vocabulary, _), with_next, pool, r, st in zip(schemas, withs, pools, refined, more, strict=True):
        pool += list(zip(r, st, strict=True))
        out.append(_guard_toggles(_choose(pool, with_next, settings, vocabulary.variables), dict(with_next)))
    return out


def _evaluate_candidates(candidates, schemas, withs, facts: str) -> list[list[EffectStats]]:
    groups = [
        ([as_record(c.rule(vocabulary.action)) for c in chosen], with_next)
        for chosen, (vocabulary, _), with_next in zip(candidates, schemas, withs, strict=True)
    ]
    return _evaluate_groups(groups, facts)


def _refinements(
    vocabulary: Vocabulary, with_next: list[tuple[int, Example]], pool: list, settings: EffectSettings
) -> list[EffectCandidate]:
    conditions = _bound_conditions(vocabulary) + _linked_conditions(with_next, vocabulary.variables)
    by_position = dict(with_next)
    return sorted(
        {
            r
            for c, st in _weakest(pool, settings)
            for r in _refine(c, st, conditions, by_position, vocabulary.variables, settings)
        }
    )


MAX_CONDITIONS = 3  # condition literals an effect may gain
MAX_WEAK = 12  # imprecise candidates refined per action
FIRST_CHOICES = 3  # alternatives kept for the first condition


def _weakest(pool, settings: EffectSettings) -> list[tuple[EffectCandidate, EffectStats]]:
    """The imprecise candidates worth a condition: those that predict the most right changes."""
    weak = [(c, s) for c, s in pool if s.correct >= 2 and s.precision < settings.min_precision]
    weak.sort(key=lambda cs: (-cs[1].correct, -cs[1].precision, cs[0]))
    return weak[:MAX_WEAK]


def _bound_conditions(vocabulary: Vocabulary) -> list[Literal]:
    """One-literal units over the action's arguments, but for argument relations (`O != C`, `O = C`)."""
    return [
        u.literals[0]
        for u in vocabulary.all_units()
        if len(u.literals) == 1 and not u.existentials and not _relates_arguments(u.literals[0])
    ]


def _relates_arguments(literal: Literal) -> bool:
    if not literal.is_comparison:
        return False
    left, right = literal.atom.args
    return literal.atom.name == "!=" or all(isinstance(t, Term) and t.is_variable for t in (left, right))


def _linked_conditions(examples: Sequence[tuple[int, Example]], variables: list[str]) -> list[Literal]:
    """Literals over Y1, the object an effect is bound to through the state, and the action's arguments:
    `not holds(holding(Y1),T)`, `holds(on(Y1,O),T)`. Both signs, from the facts of the positives."""
    by_binding: dict[tuple, tuple[set[str], set[str]]] = {}  # examples of one binding share most facts
    for _, example in examples:
        fluents, statics = by_binding.setdefault(tuple(_binding(example, variables).items()), (set(), set()))
        fluents.update(example.state)
        statics.update(example.statics)
    out: set[Literal] = set()
    lifted_as: set[tuple] = set()  # (fact, fluent?, its constants' variables): the same lifted literals
    for key, facts in by_binding.items():
        binding = dict(key)
        for fluent, known in zip((True, False), facts, strict=True):
            for fact in known:
                bound = tuple(binding.get(c) for c in _constant_names(fact))
                if bound.count(None) != 1 or (fact, fluent, bound) in lifted_as:  # no Y1, or a Y2 too
                    continue
                lifted_as.add((fact, fluent, bound))
                fresh: list[str] = []
                lifted = lift_fact(fact, binding, fresh)
                if len(fresh) == 1:
                    out |= {wrap(lifted, fluent), wrap(lifted, fluent, negated=True)}
    return sorted(out, key=str)


@lru_cache(maxsize=65536)
def _constant_names(fact: str) -> tuple[str, ...]:
    """The names of a fact's constants, the candidates for Y1."""
    return tuple(sorted({c.name for c in terms.constants(parse_atom(fact)) if isinstance(c, Term)}))


def _refine(
    candidate: EffectCandidate,
    stats: EffectStats,
    conditions: list[Literal],
    by_position: dict,
    variables: list[str],
    settings: EffectSettings,
) -> list[EffectCandidate]:
    """Conditional effects: add the literal that best separates the candidate's right predictions from its
    wrong ones, up to MAX_CONDITIONS of them. Each prediction is checked here against its own example, so
    only the refined rules go to clingo. The first step keeps a few alternatives."""
    predictions = [(p, f, True) for p, f in sorted(stats.hits)] + [(p, f, False) for p, f in stats.misses]
    bound = terms.variables(candidate.fluent)
    options = [c for c in conditions if _existentials(c) <= bound]
    frontier, out = [(candidate, predictions)], []
    for depth in range(MAX_CONDITIONS):
        following = []
        for current, kept in frontier:
            ranked = _rank_conditions(current, kept, options, by_position, variables)
            for score, condition, survivors in ranked[: FIRST_CHOICES if depth == 0 else 1]:
                refined = EffectCandidate(current.kind, current.fluent, current.conditions + (condition,))
                out.append(refined)
                if score[0] < settings.min_precision:
                    following.append((refined, survivors))
        frontier = following
    return out


def _rank_conditions(candidate, predictions, options, by_position, variables):
    """Conditions that raise the precision and keep at least two right predictions, best first."""
    right = sum(truly for *_, truly in predictions)
    base = right / len(predictions) if predictions else 0.0
    ranked = []
    for condition in options:
        if condition in candidate.conditions:
            continue
        survivors = [
            pr for pr in predictions if _holds(condition, candidate.fluent, pr, by_position, variables)
        ]
        kept_right = sum(truly for *_, truly in survivors)
        if kept_right < 2 or not survivors:
            continue
        precision = kept_right / len(survivors)
        if precision > base:
            ranked.append(((precision, kept_right), condition, survivors))
    ranked.sort(key=lambda item: (-item[0][0], -item[0][1], str(item[1])))
    return ranked


def _existentials(literal: Literal) -> set[str]:
    return {v for v in literal.variables if existential_index(v) is not None}


def _holds(condition: Literal, pattern: Term, prediction, by_position, variables) -> bool:
    """Whether a condition literal is true in the example of one prediction, with the effect's variables
    bound by the action and by the predicted fluent."""
    position, fluent, _ = prediction
    example = by_position[position]
    binding = {v: c for c, v in reversed(list(_binding(example, variables).items()))}
    if not unify(pattern, parse_atom(fluent), binding):
        return False
    if condition.is_comparison:
        left, right = (substitute(t, binding) for t in condition.atom.args)
        equal = (left == right) == (condition.atom.name == "=")
        return equal != condition.negated
    fluent_atom = condition.fluent
    atom, facts = (
        (fluent_atom, example.state) if fluent_atom is not None else (condition.atom, example.statics)
    )
    return (substitute(atom, binding) in set(facts)) != condition.negated


def _choose(pool, examples, settings: EffectSettings, variables: Sequence[str]):
    """Greedy cover of the observed changes by precise candidates: most new changes first, simplest on ties."""
    good = [
        (c, s)
        for c, s in pool
        if s.support >= (settings.min_support if c.detached(variables) else 1)
        and s.precision >= settings.min_precision
    ]
    chosen: list[tuple[EffectCandidate, EffectStats]] = []
    explained: set = set()
    while True:
        best: tuple[EffectCandidate, EffectStats] | None = None
        best_key: tuple = ()  # below every key
        for candidate, stat in good:
            new = len(stat.hits - explained)
            if new < 1:
                continue
            key = (new, -len(candidate.conditions), stat.precision)
            if key > best_key or (best is not None and key == best_key and candidate < best[0]):
                best, best_key = (candidate, stat), key
        if best is None:
            return sorted(chosen, key=lambda cs: cs[0])
        chosen.append(best)
        explained |= best[1].hits


def _guard_toggles(chosen, by_position: dict):
    """Where an action both adds and deletes a fluent of one predicate (a toggle), condition the delete on
    the fluent being true, and the add on it being false unless the examples say the add wins.

    Deletes apply before adds (PDDL), so where both fire on a fluent that held, an unguarded add keeps
    it (`move(a,a)`) and a guarded one lets the delete remove it (a switch that flips). The examples
    where both fire decide; without any, the add is guarded."""

    def predicate(c: EffectCandidate) -> tuple[str, int]:
        return c.fluent.signature

    adds = {predicate(c) for c, _ in chosen if c.kind == asp.ADD}
    dels = {predicate(c) for c, _ in chosen if c.kind == asp.DELETE}
    deleted = {hit for c, s in chosen if c.kind == asp.DELETE for hit in s.on_held}
    out = []
    for candidate, stat in chosen:
        if predicate(candidate) in adds & dels and not (
            candidate.kind == asp.ADD and _add_wins(stat.on_held & deleted, by_position)
        ):
            guard = holds(candidate.fluent, negated=candidate.kind == asp.ADD)
            if guard not in candidate.conditions:
                candidate = EffectCandidate(candidate.kind, candidate.fluent, candidate.conditions + (guard,))
        out.append((candidate, stat))
    return out


def _add_wins(clashes: set, by_position: dict) -> bool:
    """Whether the fluents that an add and a delete both hit mostly stay true in the next state."""
    stays = sum(fluent in by_position[position].next_state for position, fluent in clashes)
    return stays > len(clashes) - stays
