"""Restorers: which adds of a fluent can matter in a shortest plan, for the planner's relevance.

A fluent f that the relevant actions only ever need true (never false) is worth adding only where it is
false: after a step has made it false, or, when f is false at the start, before it is first added.
Take such a step, an action d that deletes f, and the fluents Q(d) it leaves true that no action makes
false without surely adding f back: d's sure adds and the needed preconditions it does not delete (for
the start: what holds at the start). Until f is added again, Q(d) holds. So the first
action b that adds f after d runs in a state where Q(d) and b's needed preconditions hold together,
and b can follow d only when no pair of them is a mutex (planning/mutex.py) and b does not need f.

The planner's relevance then counts an add of f only for the actions that may follow a relevant
deleter of f this way. This keeps every shortest plan: the plan without the actions it cuts reaches
the same relevant fluents, each needed-true one at least as often (an adder it cuts only ever adds f
where f already holds), so with a cut action a plan would not be shortest. In a household task, a
pick deletes the empty hand and leaves the object held until a put of that object; only that put can
empty the hand again, so the picks and puts of objects no goal names are not relevant.

The mutexes are computed over the fluents the question names only (every other pair is taken as
reachable, which can only find fewer mutexes), so that big tasks stay cheap.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from nesyc_cli.planning import mutex

START = ""  # the deleter of a fluent false at the start: the start itself
MAX_FACTS = 200_000  # above this many facts of compatible restorers the cut is not worth its grounding


@dataclass(frozen=True)
class GroundTask:
    """The relaxed ground task of the relevant actions, as the planner's base grounding gives it."""

    init: frozenset[str]
    actions: Sequence[str]
    needs: Mapping[str, Sequence[str]]  # fluents each action needs true (a subset of its preconditions)
    adds: Mapping[str, Sequence[str]]  # fluents it may add (a superset)
    sure_adds: Mapping[str, Sequence[str]]  # fluents it surely adds (a subset)
    deletes: Mapping[str, Sequence[str]]  # fluents it may delete (a superset)
    sure_deletes: Mapping[str, Sequence[str]]  # fluents it surely deletes and does not add (a subset)
    needed_true: frozenset[str]  # fluents some relevant action or the goal needs true
    needed_false: frozenset[str]  # fluents some relevant action needs false (or needs exactly)


@dataclass(frozen=True)
class Restorers:
    """For each fluent cut this way: its deleters with the id of their Q set, and per id the adders that
    may follow them."""

    fluents: tuple[str, ...]
    after: tuple[tuple[str, str, int], ...]  # (fluent, deleter or START, set id)
    may_follow: tuple[tuple[int, str], ...]  # (set id, adder)


def restorers(task: GroundTask, max_work: float = mutex.MAX_WORK) -> Restorers | None:
    """The restorers of the fluents only needed true: first those that hold at the start, then, if the
    question stays small enough, the others too; None when there is no such fluent or the question is
    too big."""
    candidates = sorted(task.needed_true - task.needed_false)
    sure_adds = {a: set(task.sure_adds.get(a, ())) for a in task.actions}
    deleters_of: dict[str, list[str]] = defaultdict(list)  # those that may make it false
    adders_of: dict[str, list[str]] = defaultdict(list)
    for a in task.actions:
        for f in task.deletes.get(a, ()):
            if f not in sure_adds[a]:
                deleters_of[f].append(a)
        for f in task.adds.get(a, ()):
            adders_of[f].append(a)
    kept: dict[tuple[str, str], frozenset[str]] = {}  # (fluent, deleter) -> Q
    restoring: dict[str, set[str] | None] = {}  # q -> what every action that may make q false adds surely
    lefts: dict[str, set[str]] = {}  # d -> what holds after d: its sure adds and its needs it keeps

    def persistent(f: str, q: str) -> bool:
        """No action makes q false without adding f."""
        if q not in restoring:
            deleters = deleters_of[q]
            restoring[q] = set.intersection(*(sure_adds[c] for c in deleters)) if deleters else None
        restored = restoring[q]
        return restored is None or f in restored

    def questions(f: str) -> dict[tuple[str, str], frozenset[str]]:
        out = {}
        for d in deleters_of[f]:
            if d not in lefts:
                lefts[d] = sure_adds[d] | (set(task.needs.get(d, ())) - set(task.deletes.get(d, ())))
            out[f, d] = frozenset(q for q in lefts[d] if persistent(f, q))
        if f not in task.init:  # until it is first added, what holds at the start and persists holds
            out[f, START] = frozenset(q for q in task.init if persistent(f, q))
        return out

    fluents: list[str] = []
    asked: set[str] = set()
    for tier in ([f for f in candidates if f in task.init], [f for f in candidates if f not in task.init]):
        if not tier or mutex.too_big(len(task.actions), len(asked | set(tier))):
            break
        found = {k: v for f in tier for k, v in questions(f).items()}
        more = asked | set(tier) | {q for qs in found.values() for q in qs}
        more |= {p for f in tier for b in adders_of[f] for p in task.needs.get(b, ())}
        if mutex.too_big(len(task.actions), len(more)):
            break
        fluents, asked = fluents + tier, more
        kept |= found
    if not fluents:
        return None
    pairs = _mutexes(task, asked, max_work)
    if pairs is None:
        return None
    partners: dict[str, set[str]] = defaultdict(set)
    for p, q in pairs:
        partners[p].add(q)
        partners[q].add(p)
    needing: dict[str, set[str]] = defaultdict(set)  # fluent -> the actions that need it
    for a in task.actions:
        for p in task.needs.get(a, ()):
            needing[p].add(a)
    ids: dict[tuple[str, frozenset[str]], int] = {}
    after, follow = [], []
    for (f, d), qs in sorted(kept.items()):
        if (f, qs) not in ids:
            ids[f, qs] = len(ids)
            barred = set(needing[f]).union(*(needing[p] for q in qs for p in partners[q]))
            follow += [(ids[f, qs], b) for b in adders_of[f] if b not in barred]
            if len(follow) > MAX_FACTS:
                return None
        after.append((f, d, ids[f, qs]))
    return Restorers(tuple(fluents), tuple(after), tuple(sorted(follow)))


def _mutexes(task: GroundTask, fluents: set[str], max_work: float) -> set[tuple[str, str]] | None:
    """The h^2 mutexes among `fluents`, every action read on these fluents only (identical ones once)."""
    seen: set[tuple] = set()
    needs: dict[str, list[str]] = {}
    adds: dict[str, list[str]] = {}
    sure: dict[str, list[str]] = {}
    for a in task.actions:
        row = tuple(tuple(sorted(fluents.intersection(m.get(a, ())))) for m in (task.needs, task.adds))
        gone = tuple(sorted(fluents.intersection(task.sure_deletes.get(a, ()))))
        if not row[1] or (*row, gone) in seen:  # an action that adds none of them makes no new pair
            continue
        seen.add((*row, gone))
        needs[a], adds[a], sure[a] = list(row[0]), list(row[1]), list(gone)
    if not adds:
        return set()
    found = mutex.never(task.init & fluents, needs, adds, sure, max_work)
    return None if found is None else set(found)


def facts(found: Restorers) -> str:
    """The restorers as facts of the planner's relevance part (`__rstore`, `__rqof`, `__rcomp`)."""
    lines = [f"__rstore({f})." for f in found.fluents]
    lines += [f"__rqof({f},{d},{i})." if d != START else f"__rfrom({f},{i})." for f, d, i in found.after]
    lines += [f"__rcomp({i},{b})." for i, b in found.may_follow]
    return "\n".join(lines) + "\n"


def by_action(pairs: Iterable[tuple[str, ...]]) -> dict[str, list[str]]:
    """(action, fluent) rows as each action's fluents."""
    out: dict[str, list[str]] = defaultdict(list)
    for action, fluent in pairs:
        out[action].append(fluent)
    return dict(out)
