"""Whether the rules of an action leave it possible somewhere, for actions the world may have changed.

An action that working memory M saw only fail, though the seed set T saw it succeed, may be one a shift
gave a new precondition. T's successes are then evidence of the old world (`search.Objective` keeps
M's share of f_TPR for it, at its vacuous 1), and every literal that held in all of them and in all of
the fresh failures explains the failures equally well: `handsfree(A)`, but also `A != M2`, which
forbids the action outright, or the negation of a precondition it already has. They differ in what
they leave possible. A new precondition that a shift added is one some state of the world satisfies,
so a constraint is refused when, with the rules chosen so far, it would block every example of the
action and every sampled grounding: the objects of each of the action's examples in each observed
situation (state and statics). The same test replaces, for such actions, the refusal of a refinement
that admits no example of T ∪ M (`loop._admitting`), since a shift may well have made every one of
those examples fail.
"""

from __future__ import annotations

import random
from collections.abc import Sequence

import numpy as np

from nesyc_cli import asp, scoring
from nesyc_cli.formats.records import Example
from nesyc_cli.induction.evidence import observed_situations
from nesyc_cli.induction.lifting import Unit
from nesyc_cli.induction.pool import Candidate, SchemaState
from nesyc_cli.logic.terms import parse_atom

SAMPLES = 600  # sampled groundings at most, beyond those of working memory in its own situations


def stale(state: SchemaState, examples: Sequence[Example]) -> bool:
    """T saw the action succeed, M tried it and saw it only fail."""
    seen = {(examples[i].source, bool(examples[i].label)) for i in state.members}
    return ("T", True) in seen and ("M", False) in seen and ("M", True) not in seen


class Possible:
    """The action's examples and sampled groundings, and which of them each candidate blocks."""

    def __init__(self, state: SchemaState, example_set: scoring.ExampleSet, seed: int):
        examples = example_set.examples
        self.state, self.example_set = state, example_set
        self.members = np.zeros(len(examples), dtype=bool)
        self.members[state.members] = True
        (of, count), first = observed_situations(examples)
        tuples = sorted({_objects(examples[i].action) for i in state.members})
        # the current world first: the objects M tried the action with, in every situation M saw
        now = sorted({of[i] for i, e in enumerate(examples) if e.source == "M"})
        tried = sorted({_objects(examples[i].action) for i in state.members if examples[i].source == "M"})
        rng = random.Random(seed)
        total = len(tuples) * count
        drawn = range(total) if total <= SAMPLES else sorted(rng.sample(range(total), SAMPLES))
        pairs = [(args, where) for args in tried for where in now]
        pairs = list(dict.fromkeys(pairs + [(tuples[p // count], p % count) for p in drawn]))
        name = state.schema.name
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
        out = np.ones((len(candidates), int(self.members.sum()) + len(self.variants)), dtype=bool)
        for k, c in enumerate(candidates):
            out[k, : int(self.members.sum())] = c.covers[self.members]
            for unit in c.body:
                out[k, int(self.members.sum()) :] &= self._sampled[unit]
        return out

    def _evaluate(self, candidates: list[Candidate]) -> None:
        if not candidates:
            return
        records = [c.record(self.state.action) for c in candidates]
        blocked = asp.evaluate_variants(records, self.example_set.facts, self.variants)
        for index, c in enumerate(candidates):
            sampled = np.zeros(len(self.variants), dtype=bool)
            sampled[sorted(blocked.get(index, ()))] = True
            self._sampled[c.body[0]] = sampled


def possible(chosen: Sequence[Candidate], table: Possible) -> bool:
    """Whether the constraints together leave some example or sampled grounding of the action admitted."""
    return not chosen or not table.rows(chosen).any(axis=0).all()


def _objects(action: str) -> tuple[str, ...]:
    return tuple(str(a) for a in parse_atom(action).args)
