"""Acting under partial observability: what the agent does not know yet, and how it plans to find out.

The senses come from the templates, never from the env: a sentence that retracts `P(_,{r})` ("In the
{r}, you see nothing.") states everything `P` places at `r`, so `P` is a *located* predicate and `r` has
been *searched*; a sentence that retracts `Q(_)` and asserts `Q({x})` ("You arrive at the {x}.") makes
`Q` the agent's *position*.

A goal thing the agent has never seen, or whose last known place was found without it, is *lost*. The
planner then plans over an assumption, optimistically and in a fixed order: the lost thing is at one
place not searched yet (the places where the seed set T showed things of its kind first), with the unary
statics every thing of its kind had in T. The plan's first steps go there and make it visible; the
observation then confirms or refutes the assumption, and either way the agent replans from what it
saw. Since every refutation marks a place searched, the search ends; when every place was searched the
marks are cleared, for events may have moved the thing. Assumed facts never enter the agent's state,
its working memory or its rules: they are premises of one plan only.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property

from nesyc_cli.formats.records import Example
from nesyc_cli.logic.terms import named_constants, parse_atom
from nesyc_cli.templates import TemplateSet, unbrace

ASSUMPTION_TRIES = 3  # places tried, each as one planning call, before a plain search step


def kind(constant: str) -> str:
    """`mug_2` -> `mug`, `loc_2_1` -> `loc`: the name a thing shares with others like it (every index goes,
    or each row of a grid would be a kind of its own, and a row where T saw nothing never searched)."""
    return re.sub(r"(_\d+)+$", "", constant)


def _split(atom: str) -> tuple[str, tuple[str, ...]]:
    term = parse_atom(atom)
    return term.name, tuple(str(a) for a in term.args)


@dataclass(frozen=True)
class Senses:
    """What the templates say about the agent's senses: located predicates, position predicates."""

    located: frozenset[str]
    position: frozenset[str]

    @classmethod
    def of(cls, templates: TemplateSet) -> Senses:
        located, position = set(), set()
        for t in templates.observations:
            for pattern in t.remove:
                name, args = _split(unbrace(pattern))
                if len(args) == 2 and args[0] == "_" and args[1] != "_":
                    located.add(name)
                if args == ("_",) and any(_split(unbrace(a))[0] == name for a in t.add):
                    position.add(name)
        return cls(frozenset(located), frozenset(position))

    def places(self, closures: Iterable[str]) -> set[tuple[str, str]]:
        """(predicate, place) of each closure `P(_,place)` of a located predicate."""
        out = set()
        for closure in closures:
            name, args = _split(closure)
            if name in self.located and len(args) == 2 and args[0] == "_":
                out.add((name, args[1]))
        return out

    def located_things(self, facts: Iterable[str]) -> set[str]:
        return {args[0] for name, args in map(_split, facts) if name in self.located and len(args) == 2}


@dataclass
class Priors:
    """What the seed set says about kinds: where things of a kind were, and their unary statics."""

    places: dict[str, Counter] = field(default_factory=dict)  # kind of thing -> (pred, kind of place) counts
    place_kinds: Counter = field(default_factory=Counter)  # (pred, kind of place) -> count
    statics: dict[str, set[str]] = field(default_factory=dict)  # kind -> unary static predicates

    @classmethod
    def of(cls, senses: Senses, examples: Sequence[Example]) -> Priors:
        priors = cls()
        seen_states: set[tuple[str, ...]] = set()
        per_constant: dict[str, set[str]] = {}
        for example in examples:
            key = tuple(example.state)
            if key in seen_states:
                continue
            seen_states.add(key)
            for name, args in map(_split, example.state):
                if name in senses.located and len(args) == 2:
                    place = (name, kind(args[1]))
                    priors.places.setdefault(kind(args[0]), Counter())[place] += 1
                    priors.place_kinds[place] += 1
            for name, args in map(_split, example.statics):
                if len(args) == 1:
                    per_constant.setdefault(args[0], set()).add(name)
        for constant, names in per_constant.items():
            k = kind(constant)
            priors.statics[k] = priors.statics[k] & names if k in priors.statics else set(names)
        return priors


@dataclass
class Search:
    """One episode's search: the places searched and the things lost, updated from each observation."""

    senses: Senses
    priors: Priors
    searched: set[tuple[str, str]] = field(default_factory=set)
    refuted: set[str] = field(default_factory=set)  # things whose known place was found without them
    uncovered: set[str] = field(default_factory=set)  # places the agent tried to see into (opened)

    def observe(self, closures: Iterable[str], before: set[str], after: set[str]) -> None:
        places = self.senses.places(closures)
        # a place it tried to see into whose own state changed (unlocked, say) may open now: it is
        # neither uncovered nor searched any more, unless its inside is in view
        changed = {
            args[0]
            for name, args in map(_split, before ^ after)
            if len(args) == 1 and name not in self.senses.position
        }
        reopened = (changed & self.uncovered) - {place for _, place in places}
        self.uncovered -= changed
        self.searched = {pp for pp in self.searched if pp[1] not in reopened} | places
        for fact in before - after:
            name, args = _split(fact)
            if (name, args[-1] if args else "") in places and len(args) == 2:
                self.refuted.add(args[0])
        self.refuted -= self.senses.located_things(after)

    def lost(self, goal: Iterable[str], state: set[str], statics: set[str]) -> list[str]:
        """Goal things the agent cannot place: never seen, or refuted where it last saw them."""
        located = self.senses.located_things(state)
        known = named_constants(state | statics)
        return sorted(
            c for c in named_constants(goal) if c not in located and (c not in known or c in self.refuted)
        )

    def _places(self, state: set[str], statics: set[str]) -> set[tuple[str, str]]:
        things = self.senses.located_things(state)
        return {
            (pred, p)
            for p in named_constants(statics | state) - things
            for pred in self.senses.located
            if self.priors.place_kinds[(pred, kind(p))] or not self.priors.place_kinds
        }

    def unsearched(self, state: set[str], statics: set[str]) -> bool:
        """Whether some place has not been searched since the last time every place was."""
        return any(pp not in self.searched for pp in self._places(state, statics))

    def candidates(self, thing: str, state: set[str], statics: set[str]) -> list[tuple[str, str]]:
        """(predicate, place) where `thing` may be, best first; searched places are left out."""
        counts = self.priors.places.get(kind(thing), Counter())
        places = self._places(state, statics)
        fresh = [pp for pp in places if pp not in self.searched]
        if not fresh:  # all searched: events may have moved it since, so look again
            self.searched = {pp for pp in self.searched if self._here(pp[1], state)}
            fresh = [pp for pp in places if pp not in self.searched]
        return sorted(
            fresh,
            key=lambda pp: (
                -counts[(pp[0], kind(pp[1]))],
                -self.priors.place_kinds[(pp[0], kind(pp[1]))],
                pp[1],
                pp[0],
            ),
        )

    def assumptions(self, goal: Iterable[str], state: set[str], statics: set[str]) -> list[Assumption]:
        """For each try, where the lost things are assumed to be and what they are assumed to be."""
        lost = self.lost(goal, state, statics)
        if not lost:
            return []
        options = {t: self.candidates(t, state, statics)[:ASSUMPTION_TRIES] for t in lost}
        tries = []
        for i in range(max((len(o) for o in options.values()), default=0)):
            fluents, assumed_statics = set(), set()
            for thing, places in options.items():
                if not places:
                    continue
                pred, place = places[min(i, len(places) - 1)]
                fluents.add(f"{pred}({thing},{place})")
                assumed_statics |= {f"{s}({thing})" for s in self.priors.statics.get(kind(thing), ())}
            tries.append(Assumption(frozenset(fluents), frozenset(assumed_statics - statics)))
        return tries

    def unseen_here(self, state: set[str]) -> set[str]:
        """Places the agent is at whose inside it has not seen."""
        here = {p for f in state for q in self.senses.position if (p := _inside(q, f))}
        return {p for p in here if not any((pred, p) in self.searched for pred in self.senses.located)}

    def give_up(self, assumption: Assumption) -> None:
        """The agent stands where it assumed things and does not see them there: count those searched."""
        for fact in assumption.fluents:
            name, args = _split(fact)
            self.searched.add((name, args[1]))

    def goals_at(self, places: Iterable[str], state: set[str]) -> list[list[str]]:
        """Goals that put the agent at one of these places."""
        return [
            [f"{q}({p})"]
            for p in sorted(places)
            for q in sorted(self.senses.position)
            if f"{q}({p})" not in state
        ]

    def search_goals(self, goal: Iterable[str], state: set[str], statics: set[str]) -> list[list[str]]:
        """Goals that take the agent to an unsearched place, best first (for things no plan reaches)."""
        things = self.lost(goal, state, statics) or [""]
        out: list[list[str]] = []
        for thing in things:
            for _pred, place in self.candidates(thing, state, statics):
                if place in self.uncovered:
                    continue  # been there, opened it or tried to, and saw nothing it needs
                for position in sorted(self.senses.position):
                    wanted = [f"{position}({place})"]
                    if wanted[0] not in state and wanted not in out:
                        out.append(wanted)
        return out[:ASSUMPTION_TRIES]

    def _here(self, place: str, state: set[str]) -> bool:
        return any(f"{q}({place})" in state for q in self.senses.position)

    def places_here(self, places: Iterable[str], state: set[str]) -> set[str]:
        return {p for p in places if self._here(p, state)}


@dataclass(frozen=True)
class Assumption:
    fluents: frozenset[str]
    statics: frozenset[str]

    @cached_property
    def text(self) -> str:
        return ", ".join(sorted(self.fluents))

    @property
    def places(self) -> set[str]:
        return {_split(f)[1][1] for f in self.fluents}

    def at(self, places: set[str]) -> Assumption:
        """The part of the assumption that puts things at these places."""
        return Assumption(frozenset(f for f in self.fluents if _split(f)[1][1] in places), frozenset())


def _inside(predicate: str, fact: str) -> str | None:
    name, args = _split(fact)
    return args[0] if name == predicate and len(args) == 1 else None


def revealed(
    closures: Iterable[str],
    senses: Senses,
    before: set[str],
    after: set[str],
    expected: set[str],
    known: set[str],
) -> set[str]:
    """The changes an observation revealed rather than the action made: facts under one of its closures
    (`at(_,drawer_1)`) that the rules did not predict, and facts about things not `known` before."""
    places = {place for _pred, place in senses.places(closures)}
    out = set()
    for fact in (before ^ after) - (before ^ expected):
        name, args = _split(fact)
        if (name in senses.located and len(args) == 2 and args[1] in places) or not (
            named_constants([fact]) <= known
        ):
            out.add(fact)
    return out
