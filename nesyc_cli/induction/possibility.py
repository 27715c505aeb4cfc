"""What a refinement must leave possible, when working memory M's fresh failures are its only evidence.

A constraint that explains fresh failures is one of many that do, and the few failures cannot say
which. Two tests, on the action's examples and on sampled groundings (an example's objects in another
observed situation, or with one object swapped for another seen in that position), keep the ones a
changed world can have made true:

- **A way out for the failed objects.** A static constraint (one that names no fluent, so that no
  action can lift it) supported by fresh failures alone (it blocks no failure of the seed set T) must
  not forbid a failed action's objects outright along an argument it does not name. After one failure of `grasp(disc_1,standard)`, `:- grasp(O,G), smaller(O,Y1), not
  tile(Y1).` forbids every grip on discs, though only one was tried: some grounding that keeps the
  objects of the arguments it names (`disc_1`) and varies the others must stay admitted. A constraint
  that names every argument generalises over none of them and is not tested; nor is one that names a
  fluent, whose way out is a change of state that M may never have seen (a drawer that stayed closed,
  for `:- pick_up(O,R), holds(is_closed(R),T)`; hands kept free, for `holds(handsfree(A),T)`).
- **The action stays possible.** An action that M saw only fail, though T saw it succeed, may be one a
  shift gave a new precondition. T's successes are then evidence of the old world (`search.Objective`
  keeps M's share of f_TPR for it, at its vacuous 1), and every literal that held in all of them and in
  all of the fresh failures explains the failures equally well: `handsfree(A)`, but also `A != M2`, or
  the negation of a precondition the action already has. A new precondition that a shift added is one
  some state satisfies, so no constraint may leave the action no admitted example or sampled grounding.
  The same test replaces, for such actions, the refusal of a refinement that admits no example of
  T ∪ M (`loop._admitting`), since a shift may have made every one of those examples fail.

Offline (no M) neither test applies, so `nesyc induce` is unchanged.
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Sequence

import numpy as np

from nesyc_cli import asp, scoring
from nesyc_cli.formats.records import Example
from nesyc_cli.induction.evidence import _names_fluent, observed_situations
from nesyc_cli.induction.lifting import Unit
from nesyc_cli.induction.pool import Candidate, SchemaState
from nesyc_cli.logic.terms import named_constants, parse_atom

SAMPLES = 600  # sampled groundings over all observed situations, beyond those around M's own tries
PER_SITUATION = 200  # groundings of a stale action tried in one situation at most
GROUNDINGS = 6000  # and in all


def stale(state: SchemaState, examples: Sequence[Example]) -> bool:
    """T saw the action succeed, M tried it and saw it only fail."""
    seen = {(examples[i].source, bool(examples[i].label)) for i in state.members}
    return ("T", True) in seen and ("M", False) in seen and ("M", True) not in seen


def fresh(state: SchemaState, examples: Sequence[Example]) -> bool:
    """M saw the action fail."""
    return any(examples[i].source == "M" and not examples[i].label for i in state.members)


class Possible:
    """The action's examples and sampled groundings, and which of them each candidate blocks."""

    def __init__(self, state: SchemaState, example_set: scoring.ExampleSet, seed: int):
        examples = example_set.examples
        self.state, self.example_set = state, example_set
        self.stale = stale(state, examples)
        self.members = np.zeros(len(examples), dtype=bool)
        self.members[state.members] = True
        (of, count), first = observed_situations(examples)
        mine = [i for i in state.members if examples[i].source == "M"]
        columns = [
            sorted(c) for c in zip(*(_objects(examples[i].action) for i in state.members), strict=True)
        ]
        around: list[tuple[tuple[str, ...], int]] = []
        for i in mine:  # M's tries with one object swapped, in their own situation
            args = _objects(examples[i].action)
            around += [(args[:p] + (c,) + args[p + 1 :], of[i]) for p, col in enumerate(columns) for c in col]
        now = sorted({of[i] for i, e in enumerate(examples) if e.source == "M"})
        around += [(_objects(examples[i].action), where) for i in mine for where in now]
        if self.stale:
            pairs = list(dict.fromkeys(around + _every_grounding(examples, first, columns)))
        else:
            tuples = sorted({_objects(examples[i].action) for i in state.members})
            total = len(tuples) * count
            rng = random.Random(seed)
            drawn = range(total) if total <= SAMPLES else sorted(rng.sample(range(total), SAMPLES))
            pairs = list(dict.fromkeys(around + [(tuples[p // count], p % count) for p in drawn]))
        name = state.schema.name
        self.args = [args for args, _ in pairs]
        failed = {(_objects(examples[i].action), of[i]) for i in mine if not examples[i].label}
        # a grounding M tried and saw fail is no way out
        self.untried = np.array([pair not in failed for pair in pairs], dtype=bool)
        self.variants = [
            (first[where], f"{name}({','.join(args)})" if args else name) for args, where in pairs
        ]
        self._sampled: dict[Unit, np.ndarray] = {}

    def rows(self, candidates: Sequence[Candidate]) -> np.ndarray:
        """Per candidate, the examples of the action it blocks, then the sampled groundings."""
        units = {u: c for c in candidates if len(c.body) == 1 for u in c.body}
        for c in candidates:
            for unit in c.body:
                units.setdefault(unit, Candidate((unit,), np.zeros(0, dtype=bool)))
        self._evaluate([c for u, c in units.items() if u not in self._sampled])
        size = int(self.members.sum())
        out = np.ones((len(candidates), size + len(self.variants)), dtype=bool)
        for k, c in enumerate(candidates):
            out[k, :size] = c.covers[self.members]
            for unit in c.body:
                out[k, size:] &= self._sampled[unit]
        return out

    def admits(self, candidate: Candidate, chosen: Sequence[Candidate], failed: Sequence[int]) -> bool:
        """Whether adding `candidate` to `chosen` passes both tests; `failed` are the fresh failures it
        newly blocks, by example index, when it blocks no failure of T. A way out is a grounding that
        keeps a failure's objects where the candidate names them, that the rules so far admit and M has
        not seen fail: the candidate is refused if it blocks every one there is."""
        rows = self.rows([candidate, *chosen])
        blocked = rows.any(axis=0)
        if self.stale and blocked.all():
            return False
        named = _named(candidate, self.state.variables)
        if not failed or len(named) == len(self.state.variables) or _names_fluent(candidate):
            return True
        size = int(self.members.sum())
        before = np.zeros(len(self.variants), dtype=bool)
        if chosen:
            before |= rows[1:, size:].any(axis=0)
        ways = self.untried & ~before  # groundings the rules so far admit and M has not seen fail
        for i in failed:
            args = _objects(self.example_set.examples[i].action)
            keep = ways & [all(a[p] == args[p] for p in named) for a in self.args]
            if keep.any() and rows[0, size:][keep].all():
                return False
        return True

    def _evaluate(self, candidates: list[Candidate]) -> None:
        if not candidates:
            return
        records = [c.record(self.state.action) for c in candidates]
        blocked = asp.evaluate_variants(records, self.example_set.facts, self.variants)
        for index, c in enumerate(candidates):
            sampled = np.zeros(len(self.variants), dtype=bool)
            sampled[sorted(blocked.get(index, ()))] = True
            self._sampled[c.body[0]] = sampled


def with_way_out(chosen: list[Candidate], table: Possible) -> list[Candidate]:
    """The constraints the evidence stage added (`evidence.py`) held to the way-out test too: the literal
    that every success satisfied (`not disc(O)` where T never grasped a disc) blocks a fresh failure as
    the search's constraints do."""
    examples = table.example_set.examples
    fresh = np.array([e.source == "M" and not e.label for e in examples], dtype=bool) & table.members
    old_failures = np.array([e.source != "M" and not e.label for e in examples], dtype=bool) & table.members
    kept = [c for c in chosen if not c.evidence]
    for candidate in chosen:
        if not candidate.evidence:
            continue
        blocked = np.zeros(len(examples), dtype=bool)
        for other in kept:
            blocked |= other.covers
        new = candidate.covers & ~blocked
        failed = [] if (new & old_failures).any() else [int(i) for i in np.flatnonzero(new & fresh)]
        if not failed or table.admits(candidate, kept, failed):
            kept.append(candidate)
    return [c for c in chosen if any(c is k for k in kept)]


def possible(chosen: Sequence[Candidate], table: Possible) -> bool:
    """Whether the constraints together leave some example or sampled grounding of the action admitted."""
    return not chosen or not table.rows(chosen).any(axis=0).all()


def _named(candidate: Candidate, variables: Sequence[str]) -> list[int]:
    """The argument positions the constraint says something about; a comparison with an object the
    action does not name (`Y1 != G`) says nothing about G's kind."""
    names = {
        v
        for unit in candidate.body
        for literal in unit.literals
        if not literal.is_comparison or literal.variables <= set(variables)
        for v in literal.variables
    }
    return [p for p, v in enumerate(variables) if v in names]


def _every_grounding(
    examples: Sequence[Example], first: list[int], columns: list[list[str]]
) -> list[tuple[tuple[str, ...], int]]:
    """Every grounding of the action over the constants seen in its positions that a situation names,
    in every situation, up to GROUNDINGS: whether some state the agent has seen admits the action at all
    is a question about all of them (the one state where a tool was held is enough)."""
    out: list[tuple[tuple[str, ...], int]] = []
    for where, i in enumerate(first):
        named = named_constants([*examples[i].state, *examples[i].statics])
        options = [[c for c in column if c in named] for column in columns]
        out += [(args, where) for args in itertools.islice(itertools.product(*options), PER_SITUATION)]
        if len(out) >= GROUNDINGS:
            break
    return out


def _objects(action: str) -> tuple[str, ...]:
    return tuple(str(a) for a in parse_atom(action).args)
