"""Effect learning: lifted add and delete lists from positive transitions, conditional where needed.

A change whose fluent mentions only action arguments lifts directly (`holding(O)`). A change that
mentions another constant is bound through the state: `go_to(L)` deletes `robot_at(Y1)` where
`holds(robot_at(Y1),T)` held, `Y1 != L`. Candidates are scored by one batch solve; each is kept when
its predicted changes are right often enough, and otherwise refined by one condition literal.
Positives with no change at all are left out of the precision estimate: they are most often failed
actions recorded as successes (label noise), and an action that never changes anything has no
candidates in the first place.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field

from nesyc_cli import asp
from nesyc_cli.formats.records import Example
from nesyc_cli.induction.lifting import Vocabulary, _marks_to, _mentions, _wrap, lift_fact
from nesyc_cli.logic.terms import parse_atom, substitute, unify

# literals tying a new constant to the action's arguments kept per constant: bounds the effect search
MAX_TIE_LITERALS = 6


@dataclass(frozen=True, order=True)
class EffectCandidate:
    kind: str  # asp.ADD or asp.DELETE
    fluent: str
    conditions: tuple[str, ...] = ()
    constants: int = 0  # non-argument constants kept in the fluent; fewer is more general

    def text(self, head: str) -> str:
        target = f"holds({self.fluent},T+1)" if self.kind == asp.ADD else f"-holds({self.fluent},T+1)"
        return f"{target} :- {', '.join((head, *self.conditions))}."


@dataclass
class EffectStats:
    hits: set = field(default_factory=set)  # (example position, fluent) changes predicted rightly
    wrong: int = 0
    misses: list = field(default_factory=list)  # (example position, fluent) changes predicted wrongly

    @property
    def correct(self) -> int:
        return len(self.hits)

    @property
    def precision(self) -> float:
        return self.correct / (self.correct + self.wrong) if self.correct + self.wrong else 0.0


def _binding(example: Example, variables: list[str]) -> dict[str, str]:
    binding: dict[str, str] = {}
    for constant, variable in zip((str(a) for a in parse_atom(example.action).args), variables, strict=True):
        binding.setdefault(constant, variable)
    return binding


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
            out.add(EffectCandidate(kind, _ground_rest(lifted, fresh), constants=len(fresh)))
            if len(fresh) != 1:
                continue
            fluent = _marks_to(lifted, "Y")
            binders = (
                [f"holds({fluent},T)"]
                if kind == asp.DELETE
                else _binders(fresh[0], facts, binding, vocabulary.variables)
            )
            for binder in binders:
                out.add(EffectCandidate(kind, fluent, (binder,)))
                for variable in vocabulary.variables:
                    out.add(EffectCandidate(kind, fluent, (binder, f"Y1 != {variable}")))
    return out


def _ground_rest(lifted: str, fresh: list[str]) -> str:
    """Keep non-argument constants as they are (e.g. a fixed `agent` or `table`)."""
    import re

    return re.sub(r"@(\d+)", lambda m: fresh[int(m.group(1)) - 1], lifted)


def _binders(constant: str, facts, binding: dict[str, str], variables: list[str]) -> list[str]:
    """Literals that tie a new constant to the action's arguments, e.g. holds(on(O,Y1),T)."""
    out = []
    local = dict(binding, **{constant: "Y1"})
    for fact, fluent in facts:
        fresh: list[str] = []
        lifted = lift_fact(fact, local, fresh)
        if not fresh and "Y1" in lifted and _mentions(lifted, variables):
            out.append(_wrap(lifted, fluent))
    return sorted(set(out))[:MAX_TIE_LITERALS]


def evaluate(
    candidates: Sequence[EffectCandidate], head: str, facts: str, examples: Sequence[tuple[int, Example]]
) -> list[EffectStats]:
    """Right and wrong predicted changes of each candidate over positive transitions (one batch solve)."""
    if not candidates:
        return []
    program = asp.load_rules("\n".join(c.text(head) for c in candidates), "<effect candidates>")
    outcome = asp.evaluate_batch(program.rules, facts)
    stats = [EffectStats() for _ in candidates]
    for index, (candidate, rule) in enumerate(zip(candidates, program.rules, strict=True)):
        predictions = (outcome.adds if rule.kind == asp.ADD else outcome.deletes).get(index, {})
        for position, example in examples:
            state, after = set(example.state), set(example.next_state)
            if state == after:
                continue
            for fluent in predictions.get(position, ()):
                if (candidate.kind == asp.ADD) == (fluent in state):
                    continue  # no change predicted
                truly = fluent in after if candidate.kind == asp.ADD else fluent not in after
                if truly:
                    stats[index].hits.add((position, fluent))
                else:
                    stats[index].wrong += 1
                    stats[index].misses.append((position, fluent))
    return stats


@dataclass
class EffectSettings:
    min_precision: float = 0.9
    min_support: int = 1


def learn(
    vocabulary: Vocabulary, positives: Sequence[tuple[int, Example]], facts: str, settings: EffectSettings
) -> list[tuple[EffectCandidate, EffectStats]]:
    """The effect rules of one action schema."""
    with_next = [(i, e) for i, e in positives if e.next_state is not None]
    candidates: set[EffectCandidate] = set()
    for _, example in with_next:
        candidates |= propose(example, vocabulary)
    ordered = sorted(candidates)
    stats = evaluate(ordered, vocabulary.head, facts, with_next)
    pool = list(zip(ordered, stats, strict=True))
    conditions = _bound_conditions(vocabulary) + _linked_conditions(with_next, vocabulary.variables)
    by_position = dict(with_next)
    refined = sorted(
        {
            r
            for c, st in _weakest(pool, settings)
            for r in _refine(c, st, conditions, by_position, vocabulary.variables, settings)
        }
    )
    pool += list(zip(refined, evaluate(refined, vocabulary.head, facts, with_next), strict=True))
    return _choose(pool, with_next, settings)


MAX_CONDITIONS = 3  # condition literals an effect may gain
MAX_WEAK = 12  # imprecise candidates refined per action
FIRST_CHOICES = 3  # alternatives kept for the first condition


def _weakest(pool, settings: EffectSettings) -> list[tuple[EffectCandidate, EffectStats]]:
    """The imprecise candidates worth a condition: those that predict the most right changes."""
    weak = [(c, s) for c, s in pool if s.correct >= 2 and s.precision < settings.min_precision]
    weak.sort(key=lambda cs: (-cs[1].correct, -cs[1].precision, cs[0]))
    return weak[:MAX_WEAK]


def _bound_conditions(vocabulary: Vocabulary) -> list[str]:
    return [
        u.text
        for u in vocabulary.all_units()
        if u.size == 1
        and not u.existentials
        and "!=" not in u.text
        and not re.fullmatch(r"[A-Z]\w* = [A-Z]\w*", u.text)
    ]


def _linked_conditions(examples: Sequence[tuple[int, Example]], variables: list[str]) -> list[str]:
    """Literals over Y1, the object an effect is bound to through the state, and the action's arguments:
    `not holds(holding(Y1),T)`, `holds(on(Y1,O),T)`. Both signs, from the facts of the positives."""
    out: set[str] = set()
    for _, example in examples:
        binding = _binding(example, variables)
        facts = [(f, True) for f in example.state] + [(f, False) for f in example.statics]
        for fact, fluent in facts:
            fresh: list[str] = []
            lifted = lift_fact(fact, binding, fresh)
            if len(fresh) == 1:
                literal = _wrap(_marks_to(lifted, "Y"), fluent)
                out |= {literal, f"not {literal}"}
    return sorted(out)


def _refine(
    candidate: EffectCandidate,
    stats: EffectStats,
    conditions: list[str],
    by_position: dict,
    variables: list[str],
    settings: EffectSettings,
) -> list[EffectCandidate]:
    """Conditional effects: add the literal that best separates the candidate's right predictions from its
    wrong ones, up to MAX_CONDITIONS of them. Each prediction is checked here against its own example, so
    only the refined rules go to clingo. The first step keeps a few alternatives."""
    predictions = [(p, f, True) for p, f in sorted(stats.hits)] + [(p, f, False) for p, f in stats.misses]
    options = [c for c in conditions if "Y1" not in c or "Y1" in candidate.fluent]
    frontier, out = [(candidate, predictions)], []
    for depth in range(MAX_CONDITIONS):
        following = []
        for current, kept in frontier:
            ranked = _rank_conditions(current, kept, options, by_position, variables)
            for score, condition, survivors in ranked[: FIRST_CHOICES if depth == 0 else 1]:
                refined = EffectCandidate(
                    current.kind, current.fluent, current.conditions + (condition,), current.constants
                )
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
    ranked.sort(key=lambda item: (-item[0][0], -item[0][1], item[1]))
    return ranked


def _holds(condition: str, pattern: str, prediction, by_position, variables) -> bool:
    """Whether a condition literal is true in the example of one prediction, with the effect's variables
    bound by the action and by the predicted fluent."""
    position, fluent, _ = prediction
    example = by_position[position]
    binding = {v: c for c, v in reversed(list(_binding(example, variables).items()))}
    if not unify(parse_atom(pattern), parse_atom(fluent), binding):
        return False
    negated = condition.startswith("not ")
    literal = condition.removeprefix("not ")
    if literal.startswith("holds("):
        atom, facts = literal[len("holds(") : -len(",T)")], example.state
    else:
        atom, facts = literal, example.statics
    ground = substitute(parse_atom(atom), binding)
    return (ground in set(facts)) != negated


def _choose(pool, examples, settings: EffectSettings):
    """Greedy cover of the observed changes by precise candidates: most new changes first, simplest on ties."""
    good = [
        (c, s) for c, s in pool if s.correct >= settings.min_support and s.precision >= settings.min_precision
    ]
    chosen: list[tuple[EffectCandidate, EffectStats]] = []
    explained: set = set()
    while True:
        best, best_key = None, None
        for candidate, stat in good:
            new = len(stat.hits - explained)
            if new < settings.min_support:
                continue
            key = (new, -candidate.constants, -len(candidate.conditions), stat.precision)
            if best_key is None or key > best_key or (key == best_key and candidate < best[0]):
                best, best_key = (candidate, stat), key
        if best is None:
            return _guard_toggles(sorted(chosen, key=lambda cs: cs[0]))
        chosen.append(best)
        explained |= best[1].hits


def _guard_toggles(chosen):
    """Where an action both adds and deletes a fluent of one predicate (a toggle), condition the add on the
    fluent being false and the delete on it being true: each is a no-op otherwise, and together they
    would contradict each other in a successor state."""

    def predicate(c: EffectCandidate) -> tuple[str, int]:
        return parse_atom(c.fluent).signature

    adds = {predicate(c) for c, _ in chosen if c.kind == asp.ADD}
    dels = {predicate(c) for c, _ in chosen if c.kind == asp.DELETE}
    out = []
    for candidate, stat in chosen:
        if predicate(candidate) in adds & dels:
            guard = (
                f"not holds({candidate.fluent},T)"
                if candidate.kind == asp.ADD
                else f"holds({candidate.fluent},T)"
            )
            if guard not in candidate.conditions:
                candidate = EffectCandidate(
                    candidate.kind, candidate.fluent, candidate.conditions + (guard,), candidate.constants
                )
        out.append((candidate, stat))
    return out
