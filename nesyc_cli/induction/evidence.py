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
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence

import numpy as np

from nesyc_cli import asp, scoring
from nesyc_cli.formats.records import Example
from nesyc_cli.induction.effects import EffectCandidate, EffectStats
from nesyc_cli.induction.lifting import Schema, Unit
from nesyc_cli.induction.pool import Candidate, SchemaState, coverage, mask
from nesyc_cli.logic.terms import Term, parse_atom

MISLABELLED = 0.02  # ε: the share of successes that are failures recorded as successes
SAMPLES = 400  # sampled groundings per action schema
# prior probability that a one-literal unit of each shape is a precondition (positive: the literal must
# hold; negative: it must not)
PRIORS = {"fluent": 0.5, "not fluent": 0.3, "static": 0.3, "not static": 0.15}


def prior(unit: Unit) -> float:
    """The prior of the precondition a one-literal constraint states (its literal, negated)."""
    literal = unit.literals[0]
    shape = "fluent" if literal.fluent is not None else "static"
    return PRIORS[shape if literal.negated else f"not {shape}"]


def log_factor(k: int, m: int, q: float) -> float:
    """log P(successes | precondition) / P(successes | irrelevant)."""
    return m * math.log((1 - MISLABELLED) / q) + (k - m) * math.log(MISLABELLED / (1 - q))


def samples(examples: Sequence[Example], state: SchemaState, rng: random.Random) -> list[Example]:
    """Groundings of the action over the constants seen in each argument position, in observed states."""
    situations = sorted({(tuple(e.state), tuple(e.statics)) for e in examples})
    columns = [sorted(c) for c in _seen_constants(examples, state)]
    if not situations or any(not c for c in columns):
        return []
    out = []
    for index in range(SAMPLES):
        state_facts, statics = situations[rng.randrange(len(situations))]
        args = [c[rng.randrange(len(c))] for c in columns]
        atom = f"{state.schema.name}({','.join(args)})" if args else state.schema.name
        out.append(Example(f"sample{index}", 0, atom, list(state_facts), list(statics)))
    return out


def _seen_constants(examples: Sequence[Example], state: SchemaState) -> list[set[str]]:
    columns: list[set[str]] = [set() for _ in range(state.schema.arity)]
    for i in state.members:
        for position, arg in enumerate(parse_atom(examples[i].action).args):
            columns[position].add(str(arg))
    return columns


def candidates(state: SchemaState, chosen: list[Candidate], adds: set[Term]) -> list[Unit]:
    """One literal over the action's arguments, not yet chosen. Left out: argument relations (`O != R`),
    which depend on the grounding alone and which a collector's near misses test directly; and "what the
    action adds must not hold yet", since successes where it already held would be actions that change
    nothing, which an expert does not take whether or not they can run."""
    bodies = {c.body for c in chosen}
    return sorted(
        u
        for u in state.units
        if len(u.literals) == 1
        and not u.existentials
        and not u.literals[0].is_comparison
        and not (not u.literals[0].negated and u.literals[0].fluent in adds)
        and (u,) not in bodies
    )


def _evidence(unit: Unit, state: SchemaState, positives: np.ndarray, examples: Sequence[Example]):
    """(k, m): the successes, and those the literal held in. A static literal is the same fact in every
    success over the same objects, so it counts the distinct objects it was seen true of, once each."""
    blocked = state.units[unit].covers & positives
    literal = unit.literals[0]
    if literal.fluent is not None:
        return int(positives.sum()), int(positives.sum() - blocked.sum())
    positions = [i for i, v in enumerate(state.variables) if v in literal.variables]

    def key(i: int) -> tuple:
        args = parse_atom(examples[i].action).args
        return tuple(str(args[p]) for p in positions)

    seen = {key(int(i)) for i in np.flatnonzero(positives)}
    refuted = {key(int(i)) for i in np.flatnonzero(blocked)}
    return len(seen), len(seen - refuted)


def with_evidence(
    choice: dict[Schema, list[Candidate]],
    states: dict[Schema, SchemaState],
    examples: Sequence[Example],
    effects: dict[Schema, list[tuple[EffectCandidate, EffectStats]]],
    seed: int,
) -> dict[Schema, list[Candidate]]:
    """Each schema's constraints with the literals the Bayes factor keeps added (marked `evidence`)."""
    rng = random.Random(seed)
    drawn = {s: samples(examples, st, rng) for s, st in states.items()}
    drawn = {s: d for s, d in drawn.items() if d}
    if not drawn:
        return choice
    pool = [e for d in drawn.values() for e in d]
    jobs: list[tuple[Schema, Unit | None, Candidate]] = []
    for s in drawn:
        jobs += [(s, None, c) for c in choice.get(s, [])]
        adds = {e.fluent for e, _ in effects.get(s, []) if e.kind == asp.ADD}
        jobs += [(s, u, states[s].units[u]) for u in candidates(states[s], choice.get(s, []), adds)]
    covers = coverage([c.record(states[s].action) for s, _, c in jobs], scoring.ExampleSet(pool))
    offsets, start = {}, 0
    for s, d in drawn.items():
        offsets[s] = (start, start + len(d))
        start += len(d)
    admitted = {s: np.ones(len(d), dtype=bool) for s, d in drawn.items()}
    sampled: dict[Schema, dict[Unit, np.ndarray]] = {s: {} for s in drawn}
    for (s, unit, _), cover in zip(jobs, covers, strict=True):
        low, high = offsets[s]
        if unit is None:
            admitted[s] &= ~cover[low:high]
        else:
            sampled[s][unit] = cover[low:high]
    out = dict(choice)
    for s in drawn:
        out[s] = _add(list(choice.get(s, [])), states[s], sampled[s], admitted[s], examples)
    return out


def _add(
    chosen: list[Candidate],
    state: SchemaState,
    sampled: dict[Unit, np.ndarray],
    admitted: np.ndarray,
    examples: Sequence[Example],
) -> list[Candidate]:
    """Add the unit of the highest posterior log odds while it is positive; re-estimate q after each."""
    labels = np.array([bool(e.label) for e in examples])
    positives = mask(state.members, len(examples)) & labels
    if not positives.any():
        return chosen
    counts = {u: _evidence(u, state, positives, examples) for u in sampled}
    while True:
        best, best_score = None, 0.0
        n = int(admitted.sum())
        for unit, blocks in sampled.items():
            k, m = counts[unit]
            if m * 2 <= k:
                continue
            q = (int((admitted & ~blocks).sum()) + 1) / (n + 2)
            score = math.log(prior(unit) / (1 - prior(unit))) + log_factor(k, m, q)
            if score > best_score + 1e-9:
                best, best_score = unit, score
        if best is None:
            return chosen
        full = state.units[best]
        chosen.append(Candidate(full.body, full.covers, evidence=True))
        admitted = admitted & ~sampled.pop(best)
