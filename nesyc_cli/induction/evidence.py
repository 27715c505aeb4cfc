"""Preconditions that no near miss separates: a Bayesian keep-or-drop choice per literal.

The search adds a constraint only where a failure shows it, so with thin data a true precondition
that no failure violated is missing and the rules admit actions that cannot run. Each one-literal unit
over the action's arguments that held in the successes is weighed by two hypotheses:

- H1, the literal is a precondition: every success satisfies it, but for a mislabelled one (rate ε);
- H0, it is irrelevant: a success satisfies it as often as an action the rules already admit would,
  q, estimated on sampled groundings of the action in the observed states.

The log Bayes factor is m·log((1−ε)/q) + (k−m)·log(ε/(1−q)) over the k successes, m of which satisfy
the literal; with the log prior odds of the literal's shape it decides. Literals are added one at a time,
strongest first, and q is re-estimated among the groundings the rules then admit, so a literal implied by
those already kept (q near 1) earns nothing: the choice is safe where the data say nothing else (few
successes, a literal rare among admitted groundings is kept) and general where they do (a literal that
holds anyway, or that successes contradict, is dropped).

A literal that successes contradict may still hold wherever one of its arguments has a type: `clear(B)`
before a placement onto a peg, though never before one onto the table. Each such guarded literal is
weighed by the same factor among the successes and samples where its guard holds (`Guard`).
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from nesyc_cli import asp, scoring
from nesyc_cli.formats.records import Example
from nesyc_cli.induction.effects import EffectCandidate, EffectStats
from nesyc_cli.induction.lifting import Schema, Unit, lift_fact, wrap
from nesyc_cli.induction.pool import Candidate, SchemaState, constraint_record, coverage, mask
from nesyc_cli.logic.rules import Literal, holds
from nesyc_cli.logic.terms import Term, constant_names, parse_atom, substitute

MISLABELLED = 0.001  # ε: the share of successes left mislabelled after label repair (labels.py)
SAMPLES = 600  # sampled groundings per action schema
# prior probability that a one-literal unit of each shape is a precondition (positive: the literal must
# hold; negative: it must not)
# shape weights of the prior: negative preconditions are rarer than positive ones, and a fluent over none
# of the action's objects (`hand_empty`) says least about them; a fluent the action deletes held before it
SHAPES = {"fluent": 1.0, "not fluent": 0.5, "static": 1.0, "not static": 0.5, "global": 0.25, "deleted": 4.0}
SHAPES["type"] = 0.25  # a property of one argument beyond the type that with_typing gave it
# a literal that successes contradict, required only of one type of object: it names a type as well, and
# the contradictions make a precondition of it less likely to begin with
SHAPES["guarded"] = 0.25
# contradicting successes before a literal is weighed under a guard: one may be a mislabelling that label
# repair missed, and a guard around it would carve the rule around noise
CONTRADICTIONS = 2
SHRINK = (
    4.0  # pseudo-groundings: where the rules admit few sampled groundings, q is mostly the rate among all
)


def prior(unit: Unit, candidates: int, missing: float, deleted: set[Term]) -> float:
    """The prior that the precondition a one-literal constraint states (its literal, negated) is one: of
    the candidates, `missing` are expected to be, so each is less likely the more there are (the MDL cost
    of naming one), weighted by its shape."""
    literal = unit.literals[0]
    fluent = literal.fluent
    if fluent is None:
        shape = "not static" if not literal.negated else "type" if _is_type(unit) else "static"
    elif fluent in deleted and literal.negated:
        shape = "deleted"
    elif not fluent.args:
        shape = "global"
    else:
        shape = "fluent" if literal.negated else "not fluent"
    return min(0.5, missing * SHAPES[shape] / max(candidates, 1))


def _is_static(unit: Unit) -> bool:
    return all(literal.fluent is None for literal in unit.literals)


def _is_type(unit: Unit) -> bool:
    return _is_static(unit) and len(unit.literals[0].atom.args) == 1


def expected_missing(state: SchemaState, chosen: list[Candidate]) -> float:
    """Preconditions the search is expected to have missed: a STRIPS action has about one per argument and
    one more; those it found are not missing. Where no failure showed any, all are: the choice is safe
    where evidence is absent, and general where the near misses already explain the action."""
    found = sum(1 for c in chosen if not c.typing)
    return max(1.0, 1.0 + state.schema.arity - found)


def log_factor(k: int, m: int, q: float) -> float:
    """log P(successes | precondition) / P(successes | irrelevant)."""
    return m * math.log((1 - MISLABELLED) / q) + (k - m) * math.log(MISLABELLED / (1 - q))


def samples(
    examples: Sequence[Example], state: SchemaState, rng: random.Random, situations: Situations
) -> list[Sample]:
    """Groundings like the successes: each success's objects in another observed state ("moved"), and its
    state with one object swapped for another seen in that position ("swapped"). H0 asks how often a
    literal holds among such groundings that the rules admit; groundings drawn at random would seldom be
    admitted at all. A literal is tested by swaps of the objects it names, and a fluent also by moves; a
    static, or a fluent that never changed, cannot differ between states."""
    of, count = situations
    columns = [sorted(c) for c in _seen_constants(examples, state)]
    successes: set[tuple] = set()  # their objects, to be moved to every situation
    swapped: set[tuple] = set()  # other objects in the same state
    for i in state.members:
        e = examples[i]
        if not e.label:
            continue
        args = tuple(str(a) for a in parse_atom(e.action).args)
        successes.add(args)
        for position, column in enumerate(columns):
            for constant in column:
                other = args[:position] + (constant,) + args[position + 1 :]
                if other != args:
                    swapped.add((position, other, of[i]))
    out: list[Sample] = []
    # the moves are every success's objects in every situation: in sorted order, move p is objects
    # p // count in situation p % count, so a sample of positions draws the moves without listing them
    # (millions, on a large set)
    objects, total = sorted(successes), len(successes) * count
    for p in range(total) if total <= SAMPLES // 2 else rng.sample(range(total), SAMPLES // 2):
        out.append((MOVED, objects[p // count], p % count))
    others = sorted(swapped)  # situations are numbered in their sorted order, so this is the order of states
    out += others if len(others) <= SAMPLES // 2 else rng.sample(others, SAMPLES // 2)
    return out


Sample = tuple[int, tuple[str, ...], int]  # (kind, the action's objects, situation)
Situations = tuple[list[int], int]  # each example's situation, and how many there are


def observed_situations(examples: Sequence[Example]) -> tuple[Situations, list[int]]:
    """The distinct (state, statics) of the examples, numbered in sorted order: each example's number, how
    many there are, and for each number the first example in that situation."""
    keys = [(tuple(e.state), tuple(e.statics)) for e in examples]
    number = {key: n for n, key in enumerate(sorted(set(keys)))}
    of = [number[key] for key in keys]
    first = [0] * len(number)
    for i in reversed(range(len(of))):
        first[of[i]] = i
    return (of, len(number)), first


MOVED = -1  # the kind of a moved sample; a swapped one's kind is the position swapped


def _seen_constants(examples: Sequence[Example], state: SchemaState) -> list[set[str]]:
    columns: list[set[str]] = [set() for _ in range(state.schema.arity)]
    for i in state.members:
        for position, arg in enumerate(parse_atom(examples[i].action).args):
            columns[position].add(str(arg))
    return columns


def candidates(state: SchemaState, chosen: list[Candidate]) -> list[Unit]:
    """One literal over the action's arguments, not yet chosen. Left out: argument relations (`O != R`),
    which depend on the grounding alone and which a collector's near misses test directly. "What the
    action adds must not hold yet" is weighed among the groundings where the action changes something
    (`_useful`)."""
    bodies = {c.body for c in chosen}
    return sorted(
        u
        for u in state.units
        if len(u.literals) == 1
        and not u.existentials
        and not u.literals[0].is_comparison
        and (u,) not in bodies
    )


def _useful(
    effects: list[EffectCandidate], drawn: list[Sample], states: list[frozenset[str]], variables: list[str]
) -> np.ndarray:
    """Per sample, whether the action would change the state there, as its learned effects say. An
    expert never takes an action that changes nothing, whether or not it can run, so such groundings
    say nothing of how often its successes would find an add already true (gripper's `move(R,R)`, to
    the room it is in). An effect with a condition, or over another object, may change anything."""
    if any(not _plain(e) for e in effects):
        return np.ones(len(drawn), dtype=bool)
    out = np.zeros(len(drawn), dtype=bool)
    for n, (_, args, where) in enumerate(drawn):
        binding = dict(zip(variables, args, strict=True))
        ground = [(e.kind, substitute(e.fluent, binding)) for e in effects]
        adds = {f for kind, f in ground if kind == asp.ADD}
        out[n] = bool(adds - states[where]) or any(
            kind == asp.DELETE and f in states[where] and f not in adds for kind, f in ground
        )
    return out


def unseen(
    state: SchemaState, examples: Sequence[Example], known: dict[str, list[str]], adds: set[Term]
) -> list[Unit]:
    """`holds(visited(C2),T)`: a fluent the action adds that was never true at one of its examples,
    though it was seen true of its objects in some state. Its bottom clauses never name it, so nothing
    else would weigh "it must not hold yet": an expert that never moves to a city it visited leaves no
    example where it did. A fluent the action does not touch is left out: that it never held there is
    the expert's order of steps as often as a precondition (satellite's turns, always after the power is
    spent). `known` maps each constant to the observed fluents over it."""
    out: set[Unit] = set()
    for i in state.members:
        example = examples[i]
        args = _objects(example.action)
        binding: dict[str, str] = {}
        for constant, variable in zip(args, state.variables, strict=True):
            binding.setdefault(constant, variable)
        held = set(example.state)
        for fact in sorted({f for a in set(args) for f in known.get(a, ())} - held):
            fresh: list[str] = []
            lifted = lift_fact(fact, binding, fresh)
            unit = Unit.of([wrap(lifted, True)])
            if not fresh and lifted in adds and unit not in state.units:
                out.add(unit)
    return sorted(out)


def _known_fluents(examples: Sequence[Example]) -> dict[str, list[str]]:
    """Each constant's fluents, as seen true in some observed state."""
    out: dict[str, set[str]] = {}
    for fact in {f for e in examples for f in e.state}:
        for name in constant_names(fact):
            out.setdefault(name, set()).add(fact)
    return {name: sorted(facts) for name, facts in out.items()}


def with_unseen(
    states: dict[Schema, SchemaState], example_set: scoring.ExampleSet, adds: dict[Schema, set[Term]]
) -> dict[Schema, set[Unit]]:
    """Each schema's pool with its unseen adds (`unseen`) added in place, their coverage solved once."""
    known = _known_fluents(example_set.examples)
    new = [(s, u) for s, st in states.items() for u in unseen(st, example_set.examples, known, adds[s])]
    covers = coverage([constraint_record(states[s].action, [u]) for s, u in new], example_set)
    out: dict[Schema, set[Unit]] = {s: set() for s in states}
    for (s, unit), cover in zip(new, covers, strict=True):
        states[s].units[unit] = Candidate((unit,), cover)
        out[s].add(unit)
    return out


def _complement(unit: Unit) -> Unit:
    """The unit of the literal negated: never kept beside a constraint of it, since with both no state
    would admit the action (a shift's new `:- holds(handsfree(A),T)` and the old successes'
    `not holds(handsfree(A),T)`)."""
    (literal,) = unit.literals
    return Unit.of([Literal(literal.atom, not literal.negated)])


def _evidence(unit: Unit, state: SchemaState, positives: np.ndarray, examples: Sequence[Example], varying):
    """(k, m, fixed, positions): the independent witnesses among the successes, those in which the literal
    held, whether its facts were fixed (the same in every observed state), and the argument positions it
    names.

    Successes over the same objects are one witness where the literal's fact cannot differ between them:
    a static, or a fluent that was the same in every observed state (a fridge that is always plugged in).
    A fluent seen to change makes every success over it a witness of its own. A success that contradicts
    the literal always counts alone: under H1 each such success is a mislabelling of its own."""
    blocked = state.units[unit].covers & positives
    literal = unit.literals[0]
    positions = [i for i, v in enumerate(state.variables) if v in literal.variables]

    def key(i: int) -> tuple:
        args = _objects(examples[i].action)
        objects = tuple(args[p] for p in positions)
        fluent = literal.fluent
        if fluent is None:
            return objects
        ground = substitute(fluent, dict(zip(state.variables, args, strict=True)))
        return (objects, i) if str(ground) in varying else objects

    seen = {key(int(i)) for i in np.flatnonzero(positives)}
    refuted = {key(int(i)) for i in np.flatnonzero(blocked)}
    fixed = all(not (len(k) == 2 and isinstance(k[1], int)) for k in seen) if positions else False
    supported = len(seen - refuted)
    return supported + int(blocked.sum()), supported, fixed, positions


@lru_cache(maxsize=100_000)
def _objects(action: str) -> tuple[str, ...]:
    return tuple(str(a) for a in parse_atom(action).args)


def _rate(blocks: np.ndarray, admits: tuple[np.ndarray, np.ndarray], within: np.ndarray) -> float:
    """q: how often the literal holds among the sampled groundings that test it and that the rules admit,
    shrunk towards how often it holds among those the static constraints admit. A swapped object is
    seldom held or at hand, so fluent constraints can block nearly every swap; the statics' rate is then
    the measure of how common the literal is among objects of the right kinds."""
    admitted, by_statics = admits
    typed = within & by_statics
    overall = (int((typed & ~blocks).sum()) + 1) / (int(typed.sum()) + 2)
    base = within & admitted
    return (int((base & ~blocks).sum()) + SHRINK * overall) / (int(base.sum()) + SHRINK)


def _testing(kinds: np.ndarray, fixed: bool, positions: list[int]) -> np.ndarray:
    """The samples that test a literal: swaps of the objects it names, and moves unless it never changed."""
    within = np.isin(kinds, positions)
    return within | (kinds == MOVED) if not fixed else within


def _varying(examples: Sequence[Example]) -> set[str]:
    """The fluents true in some observed states and false in others."""
    states = [set(e.state) for e in examples]
    every = set.intersection(*states) if states else set()
    return set().union(*states) - every if states else set()


def without_success(chosen: list[Candidate], state: SchemaState, labels: np.ndarray) -> list[Candidate]:
    """An action seen only to fail is forbidden outright. The safe hypothesis requires every literal that
    held at every success, which of no success is every literal: no grounding is known to be admissible,
    and each literal's Bayes factor is 1 (nothing weighs it). The search's constraints explain the
    failures only (parking's two failed `move_car_to_car`, both with `at_curb(C2)`, blocked no move that
    could run and admitted 27 that could not). The agent still tries the action: it knows no effect of
    it (`Agent._experiment`); a refinement keeps the rules it had (`loop._admitting`)."""
    members = mask(state.members, len(labels))
    if (members & labels).any() or not members.any():
        return chosen
    forbid = Candidate((Unit.of(()),), members, evidence=True)
    return [c for c in chosen if c.old] + [forbid]


def with_evidence(
    choice: dict[Schema, list[Candidate]],
    states: dict[Schema, SchemaState],
    example_set: scoring.ExampleSet,
    effects: dict[Schema, list[tuple[EffectCandidate, EffectStats]]],
    seed: int,
) -> dict[Schema, list[Candidate]]:
    """Each schema's constraints with the literals the Bayes factor keeps added (marked `evidence`).

    A constraint of the search that what the action adds must not hold yet is weighed like the others,
    and put back only where it blocks a failure that nothing else kept blocks: a failure where the add
    held may have failed for another reason (a calibration pointed elsewhere, at an instrument already
    calibrated), and that the add never held at a success is the expert's habit of never taking a step
    that changes nothing."""
    adds = {s: {e.fluent for e, _ in effects.get(s, []) if e.kind == asp.ADD} for s in states}
    habits = {s: [c for c in choice.get(s, []) if _searched_add(c, adds[s])] for s in states}
    trial = {s: [c for c in chosen if not _searched_add(c, adds[s])] for s, chosen in choice.items()}
    out = _with_evidence(trial, states, example_set, effects, seed, adds)
    failures = np.array([not e.label for e in example_set.examples])
    for s, found in habits.items():
        if not found:
            continue
        added = out[s][len(trial[s]) :]
        dropped = [h for h in found if not _still_needed(h, out[s], failures, states[s])]
        # a habit the Bayes factor kept stays the search's own, in its place
        out[s] = [c for c in choice[s] if not any(c is h for h in dropped)]
        out[s] += [c for c in added if all(c.body != h.body for h in found)]
    return out


def _still_needed(
    habit: Candidate, weighed: list[Candidate], failures: np.ndarray, state: SchemaState
) -> bool:
    """Whether the Bayes factor kept the habit's literal, or it blocks a failure nothing else does."""
    others = np.zeros_like(failures)
    for c in weighed:
        if c.body == habit.body:
            return True
        others |= c.covers
    return bool((habit.covers & failures & ~others & mask(state.members, len(failures))).any())


def _searched_add(candidate: Candidate, adds: set[Term]) -> bool:
    searched = not (candidate.old or candidate.typing or candidate.deleted or candidate.evidence)
    return searched and len(candidate.body) == 1 and _adds(candidate.body[0], adds)


def _with_evidence(
    choice: dict[Schema, list[Candidate]],
    states: dict[Schema, SchemaState],
    example_set: scoring.ExampleSet,
    effects: dict[Schema, list[tuple[EffectCandidate, EffectStats]]],
    seed: int,
    adds: dict[Schema, set[Term]],
) -> dict[Schema, list[Candidate]]:
    examples = example_set.examples
    beside = with_unseen(states, example_set, adds)
    rng = random.Random(seed)
    situations, first = observed_situations(examples)
    drawn = {s: samples(examples, st, rng, situations) for s, st in states.items()}
    drawn = {s: d for s, d in drawn.items() if d}
    if not drawn:
        return choice
    labels = np.array([bool(e.label) for e in examples])
    # a guess must not forbid what the working memory just saw succeed: the agent's answer to it (--ask)
    now = labels & np.array([e.source == "M" for e in examples])
    varying = _varying(examples)
    counts: dict[Schema, dict[Unit, tuple]] = {}
    guards: dict[Schema, dict[Unit, Guard]] = {}
    jobs: list[tuple[Schema, Unit | None, Candidate]] = []
    for s in drawn:
        positives = mask(states[s].members, len(examples)) & labels
        units = [
            u for u in candidates(states[s], choice.get(s, [])) if not (states[s].units[u].covers & now).any()
        ]
        counts[s] = {u: _evidence(u, states[s], positives, examples, varying) for u in units}
        guards[s] = guarded(units, states[s], positives, examples, varying, counts[s], choice.get(s, []))
        bases = {g.base for g in guards[s].values()}
        jobs += [(s, None, c) for c in choice.get(s, [])]
        jobs += [(s, u, states[s].units[u]) for u in units if _weighed(counts[s][u]) or u in bases]
    variants = [
        (first[where], f"{s.name}({','.join(args)})" if args else s.name)
        for s, d in drawn.items()
        for _, args, where in d
    ]
    violations = asp.evaluate_variants(
        [c.record(states[s].action) for s, _, c in jobs], example_set.facts, variants
    )
    offsets, start = {}, 0
    for s, d in drawn.items():
        offsets[s] = (start, start + len(d))
        start += len(d)
    admitted = {s: np.ones(len(d), dtype=bool) for s, d in drawn.items()}
    by_statics = {s: np.ones(len(d), dtype=bool) for s, d in drawn.items()}
    sampled: dict[Schema, dict[Unit, np.ndarray]] = {s: {} for s in drawn}
    for index, (s, unit, candidate) in enumerate(jobs):
        low, high = offsets[s]
        cover = np.zeros(high - low, dtype=bool)
        cover[[v - low for v in violations[index]]] = True
        if unit is None:
            admitted[s] &= ~cover
            if not _names_fluent(candidate):
                by_statics[s] &= ~cover
        else:
            sampled[s][unit] = cover
    out = dict(choice)
    statics = [frozenset(examples[i].statics) for i in first]
    fluents = [frozenset(examples[i].state) for i in first]
    for s in drawn:
        kinds = np.array([kind for kind, _, _ in drawn[s]], dtype=int)
        useful = _useful([e for e, _ in effects.get(s, [])], drawn[s], fluents, states[s].variables)
        deleted = {e.fluent for e, stats in effects.get(s, []) if e.kind == asp.DELETE and stats.support > 1}
        admits = (admitted[s], by_statics[s])
        for unit, guard in guards[s].items():
            guard.holds = _guard_holds(guard, states[s], drawn[s], statics)
            sampled[s][unit] = sampled[s][guard.base] & guard.holds
            counts[s][unit] = guard.count
        weighed = {u: b for u, b in sampled[s].items() if u in guards[s] or _weighed(counts[s][u])}
        bodies = {c.body for c in choice.get(s, [])}
        weighed = {u: b for u, b in weighed.items() if len(u.literals) > 1 or (_complement(u),) not in bodies}
        chosen = list(choice.get(s, []))
        tested = {u: useful for u in counts[s] if _adds(u, adds[s])}
        tested |= {u: useful for u, g in guards[s].items() if _adds(g.base, adds[s])}
        out[s] = _add(
            chosen, states[s], weighed, admits, counts[s], kinds, deleted, guards[s], tested, beside[s]
        )
    return out


@dataclass
class Guard:
    """A fluent literal required only of the objects of one type: `peg(B), not holds(clear(B),T)` where
    successes onto the table, which is never clear, contradict `not holds(clear(B),T)` alone. It is
    weighed among the successes and samples where the guard holds; naming the guard costs the log of the
    number of types over the literal's variables (its prior is divided by them)."""

    base: Unit  # the one-literal unit
    guard: Unit  # a type of one of its variables: `peg(B)`
    count: tuple  # the evidence among the successes where the guard holds
    choices: int
    holds: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))  # per sample

    @property
    def unit(self) -> Unit:
        return Unit.of(self.guard.literals + self.base.literals)

    def prior(self, candidates: int, missing: float, deleted: set[Term]) -> float:
        return prior(self.base, candidates, missing, deleted) * SHAPES["guarded"] / self.choices

    def candidate(self, state: SchemaState) -> Candidate:
        return Candidate((self.unit,), state.units[self.base].covers & state.units[self.guard].covers)


def guarded(
    units: list[Unit],
    state: SchemaState,
    positives: np.ndarray,
    examples: Sequence[Example],
    varying: set[str],
    counts: dict[Unit, tuple],
    chosen: list[Candidate],
) -> dict[Unit, Guard]:
    """The guarded versions of each fluent literal that some successes contradict: one per type of one of
    its variables under which fewer successes contradict it and most satisfy it. Every type over its
    variables is a choice the guard names, whether or not the data favour it."""
    bodies = {c.body for c in chosen}
    types = [
        u for u in sorted(state.units) if _is_type(u) and not u.literals[0].negated and not u.existentials
    ]
    out: dict[Unit, Guard] = {}
    for base in units:
        k, m, _, _ = counts[base]
        if _is_static(base) or k - m < CONTRADICTIONS:
            continue
        over = [t for t in types if t.literals[0].variables <= base.literals[0].variables]
        for guard in over:
            count = _evidence(base, state, positives & state.units[guard].covers, examples, varying)
            g = Guard(base, guard, count, len(over))
            if count[0] - count[1] < k - m and _weighed(count) and (g.unit,) not in bodies:
                out[g.unit] = g
    return out


def _guard_holds(
    guard: Guard, state: SchemaState, drawn: list[Sample], statics: list[frozenset[str]]
) -> np.ndarray:
    """Per sample, whether the guard's type holds of its object in the sample's situation."""
    literal = guard.guard.literals[0]
    (variable,) = literal.variables
    atom = literal.atom
    position = state.variables.index(variable)
    return np.array(
        [f"{atom.name}({args[position]})" in statics[where] for _, args, where in drawn], dtype=bool
    )


def _weighed(count: tuple) -> bool:
    """Whether a literal of these counts can be kept: one that most witnesses contradict is not (see
    _add), so its samples need no solving."""
    k, m, _, _ = count
    return m * 2 > k


def _uncontrasted(unit: Unit, blocks: np.ndarray, count: tuple, kinds: np.ndarray, typed: np.ndarray) -> bool:
    """A relation between the action's objects that held in every success and in every grounding the
    problem offers that the static constraints kept admit (`typed`): the data cannot say it is
    irrelevant, and where there is only one satellite, an instrument on board it is a coincidence of
    this problem only if the relation is no precondition. The safe choice keeps it, so the rules carry to
    problems with more objects. Where the only pairs without a road are a city and itself, a searched
    `C = C2` and the road explain the same failures; the road is kept beside it."""
    if not _is_static(unit) or not unit.literals[0].negated or _is_type(unit):
        return False
    k, m, fixed, positions = count
    return m == k and not (blocks & _testing(kinds, fixed, positions) & typed).any()


def _plain(effect: EffectCandidate) -> bool:
    """An effect over the action's objects whose only condition is whether its fluent held."""
    about = {holds(effect.fluent), holds(effect.fluent, negated=True)}
    return not effect.existential and set(effect.conditions) <= about


def _adds(unit: Unit, adds: set[Term]) -> bool:
    """Whether the unit says that a fluent the action adds holds (the constraint: it must not yet)."""
    literal = unit.literals[0]
    return len(unit.literals) == 1 and not literal.negated and literal.fluent in adds


def _names_fluent(candidate: Candidate) -> bool:
    return any(literal.fluent is not None for unit in candidate.body for literal in unit.literals)


def _add(
    chosen: list[Candidate],
    state: SchemaState,
    sampled: dict[Unit, np.ndarray],
    admits: tuple[np.ndarray, np.ndarray],
    counts: dict[Unit, tuple],
    kinds: np.ndarray,
    deleted: set[Term],
    guards: dict[Unit, Guard],
    useful: dict[Unit, np.ndarray],
    beside: set[Unit],
) -> list[Candidate]:
    """Add the unit of the highest posterior log odds while it is positive; re-estimate q after each.
    `counts` holds every candidate unit, `sampled` those that can be kept, with the samples they block.
    A guarded literal is weighed where its guard holds: its witnesses, and q among those samples."""
    admitted, by_statics = admits
    missing = expected_missing(state, chosen)
    # unary statics are argument types, which with_typing already weighs: they do not dilute the prior,
    # nor do the literals weighed beside those the bottom clauses offer (fluents never seen at the
    # action's examples, and what it adds), so that offering them leaves the others' priors as they were
    relations = sum(
        1 for u in counts if not _is_type(u) and u not in guards and u not in useful and u not in beside
    )
    weigh = {u: g.prior for u, g in guards.items()}
    priors = {
        u: weigh[u](relations, missing, deleted) if u in weigh else prior(u, relations, missing, deleted)
        for u in sampled
    }
    odds = {u: math.log(p / (1 - p)) for u, p in priors.items()}
    for unit in sorted(u for u in sampled if _uncontrasted(u, sampled[u], counts[u], kinds, by_statics)):
        chosen.append(Candidate(state.units[unit].body, state.units[unit].covers, evidence=True))
        blocks = sampled.pop(unit)
        admitted, by_statics = admitted & ~blocks, by_statics & ~blocks
    while True:
        best, best_score = None, 0.0
        for unit, blocks in sampled.items():
            k, m, fixed, positions = counts[unit]
            within = _testing(kinds, fixed, positions)
            within = within & guards[unit].holds if unit in guards else within
            if unit in useful:
                within = within & useful[unit]
                if not (within & admitted & blocks).any():
                    continue  # it held only where the action would change nothing: no evidence
            q = _rate(blocks, (admitted, by_statics), within)
            if _is_static(unit) and not _is_type(unit):
                # which exceptions of a static relation the fluent rules happen to block is a fact of
                # this problem's states, not of the domain: it is also weighed against the statics alone
                # (argument types are with_typing's to weigh)
                q = min(q, _rate(blocks, (by_statics, by_statics), within))
            score = odds[unit] + log_factor(k, m, q)
            if score > best_score + 1e-9:
                best, best_score = unit, score
        if best is None:
            return chosen
        full = guards[best].candidate(state) if best in guards else state.units[best]
        chosen.append(Candidate(full.body, full.covers, evidence=True))
        blocks = sampled.pop(best)
        admitted = admitted & ~blocks
        if _is_static(best):
            by_statics = by_statics & ~blocks
