"""Interchangeable objects of a planning task, for the planner's symmetry reduction.

Objects a and b are interchangeable when swapping them maps the state, the statics and the goal each
onto itself, and the rules name neither. Then swapping them in any plan gives a plan of the same length,
and, since swaps compose, the objects fall into classes where any permutation does the same. The planner
keeps one plan of each class of plans: the one whose objects are first used in the order of their names.

The same holds later in a plan: when the state at some step treats a and b alike (swapping them maps it
onto itself), swapping them in the rest of the plan gives a plan as short. So the planner also keeps
only the plans whose steps touch b without a only where the state tells a and b apart (`swaps` gives
the fluent pairs it compares). Both reductions keep a shortest plan together: make the plan's objects
first used in name order, then go through its steps in order, swapping a step's b for a in the rest of
the plan wherever the state treats them alike; each swap leaves the steps before it and the order of
first uses as they were.
"""

from __future__ import annotations

import re
from collections import defaultdict
from collections.abc import Iterable, Sequence

from nesyc_cli.logic.terms import Term, constants, parse_atom

_NAME = re.compile(r"^[a-z][A-Za-z0-9_]*$")


def _swapped(term: Term | int, a: str, b: str) -> Term | int:
    if isinstance(term, int):
        return term
    if not term.args:
        return Term(b) if term.name == a else Term(a) if term.name == b else term
    return Term(term.name, tuple(_swapped(x, a, b) for x in term.args))


def _objects(term: Term | int) -> set[str]:
    return {c.name for c in constants(term) if isinstance(c, Term)}


def classes(fact_sets: Sequence[Iterable[str]], pinned: Iterable[str] = ()) -> list[list[str]]:
    """The classes (two or more objects, sorted by name) of interchangeable objects of the fact sets.

    `pinned` are the names no object may be swapped for (the constants the rules name)."""
    sets = [frozenset(parse_atom(a) for a in facts) for facts in fact_sets]
    mentions: dict[str, list[tuple[int, Term]]] = defaultdict(list)
    for index, facts in enumerate(sets):
        for fact in facts:
            for name in _objects(fact):
                mentions[name].append((index, fact))
    pinned = set(pinned)
    # a profile (each fact with the object blanked out) is the same for interchangeable objects
    groups: dict[tuple, list[str]] = defaultdict(list)
    for name in sorted(mentions):
        if _NAME.match(name) and name not in pinned:
            profile = sorted((i, str(_swapped(f, name, "\0"))) for i, f in mentions[name])
            groups[tuple(profile)].append(name)
    out = []
    for names in groups.values():
        found: list[list[str]] = []
        for name in names:
            home = next((c for c in found if _swap_keeps(sets, mentions, c[0], name)), None)
            if home is None:
                found.append([name])
            else:
                home.append(name)
        out += [c for c in found if len(c) > 1]
    return sorted(out)


def _swap_keeps(sets: list[frozenset], mentions: dict, a: str, b: str) -> bool:
    return all(_swapped(f, a, b) in sets[i] for i, f in (*mentions[a], *mentions[b]))


def swaps(pairs: Iterable[tuple[str, str]], fluents: Iterable[str]) -> list[tuple[str, str, str, str]]:
    """(a, b, f, g) for each pair (a, b) of interchangeable objects and each fluent f that names one of
    them and that swapping them changes, into g: the state treats a and b alike when for each such f, f
    and g hold alike."""
    pairs = list(pairs)
    members = {n for pair in pairs for n in pair}
    named = re.compile("|".join(re.escape(n) for n in sorted(members)) or "(?!)")
    naming: dict[str, list[tuple[str, Term]]] = defaultdict(list)  # object -> the fluents that name it
    for text in sorted(set(fluents)):
        if named.search(text):  # parsing every fluent costs more
            term = parse_atom(text)
            for name in _objects(term) & members:
                naming[name].append((str(term), term))
    out = []
    for a, b in pairs:
        for text, term in sorted(dict(naming[a] + naming[b]).items()):
            if (swapped := str(_swapped(term, a, b))) != text:
                out.append((a, b, text, swapped))
    return out
