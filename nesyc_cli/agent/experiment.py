"""Experiments: how the agent recovers an action the seed set never showed succeeding.

With no plan under the rules, the agent tries an action whose effects it does not know. Which one, on
what, and where:

- *What*: the action kinds with no learned effect that no example showed succeeding. When a goal atom's
  predicate is one no rule adds, the action must name that atom's objects (an effect is about the
  action's objects), else one of the focus (the last action's, the failures', the goal's objects).
- *On what*: every known constant of a fitting kind fills a slot (the unary statics every constant seen
  in that slot had, `slot_types`); a slot the data never showed takes any constant. The template's own
  constants (the agent) fill only the slots they name, and the arguments are distinct. A missing goal
  atom's objects come first; then names are the cheapest prior, as they are a language model's: an
  action named like the goal's fluent (`clean`, `is_clean`), an action named like a fluent that stood
  in a failed action's way, on that fluent's objects (`unlock` a locked cabinet that would not open),
  a constant with a descriptor named like the action or the slot (`islog` for `{log}`); then the
  focus, then rarer descriptors (a unary static or fluent few constants have), then the name. Each
  slot keeps PER_SLOT constants and each call TRIALS actions, in that fixed order: no sampling, same
  inputs, same experiment.
- *Known actions too*: a fluent that holds and that a precondition of a failed action forbids (a
  locked table) is ended by a known action (`unlock`) that the rules may forbid here only because the
  seed set showed it on other things; such actions are tried after those that may make a goal atom.
- *Known actions on bound things*: an action the rules know, on a thing an unmet goal atom's object
  is bound to (the closed cabinet the mug is inside), which the rules say ends one of that thing's
  states and the episode has not done to it, may do what no example showed to what is bound to it
  (opening the cabinet brings the mug within reach), and the rules may forbid it only for want of
  such a try (a fridge opened once, and plugged in); such actions are tried after those that end a
  blocker.
- *Where*: an unknown action likely needs what a known action of similar arguments needs. The positive
  preconditions of each known action, its arguments mapped onto the trial's by kind, are *staging*
  goals; the agent plans to one with its rules and then tries the action there. Already met, the
  action is tried here; where no trial can be staged (the rules block the way: a closed drawer holds
  the mug), the first untried one is tried here.
"""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from difflib import SequenceMatcher

from nesyc_cli import asp
from nesyc_cli.formats.records import Example
from nesyc_cli.logic.rules import RuleSyntaxError, parse_rule
from nesyc_cli.logic.terms import Term, constants, named_constants, parse_atom, substitute, variables
from nesyc_cli.templates import TemplateSet

PER_SLOT = 3  # constants kept per open slot of a trial
TRIALS = 8  # trial actions ranked per call, of those that may make a missing goal atom and of the rest
STAGINGS = 3  # staging goals tried per trial action
STAGING_PLANS = 10  # plans to staging goals per call, over all trials
SHARED_NAME = 4  # characters two names share (or a whole word of the shorter) to be named alike


@dataclass(frozen=True)
class Signature:
    """An action the templates can say: its name, each slot's name, and the templates' own constants."""

    name: str
    slots: tuple[str, ...]  # "" where the template names a constant
    fixed: tuple[str | None, ...]

    @classmethod
    def all_of(cls, templates: TemplateSet) -> list[Signature]:
        return [
            cls(name, tuple(slot for slot, _ in args), tuple(fixed for _, fixed in args))
            for (name, _), args in templates.action_arguments().items()
        ]


def named_alike(a: str, b: str) -> bool:
    """Whether two predicate or action names share a word: `clean`/`is_clean`, `craftplank`/`isplanks`."""
    match = SequenceMatcher(None, a, b, autojunk=False).find_longest_match(0, len(a), 0, len(b))
    words = [w for w in (*a.split("_"), *b.split("_")) if len(w) >= 3]
    return match.size >= SHARED_NAME or any(w in a and w in b for w in words)


def descriptors(state: Iterable[str], statics: Iterable[str]) -> dict[str, set[str]]:
    """Constant -> the names of the unary statics and fluents about it."""
    out: dict[str, set[str]] = {}
    for fact in (*statics, *state):
        name, _, rest = fact.partition("(")
        if rest and "," not in rest and "(" not in rest:
            out.setdefault(rest.rstrip(")"), set()).add(name)
    return out


def related(focus: Sequence[str], state: Iterable[str]) -> list[str]:
    """The focus, then the constants a fluent binds to a focus constant (the drawer a lost mug is in)."""
    near = [c for fact in sorted(state) if named_constants([fact]) & set(focus) for c in _ordered(fact)]
    return list(dict.fromkeys([*focus, *near]))


def bound(goal: Iterable[str], state: set[str]) -> list[str]:
    """The constants a fluent binds to an unmet goal atom's objects, not themselves goal objects (the
    closed cabinet the mug to be stored is inside)."""
    objects = [c for g in goal if g not in state for c in _ordered(g)]
    return [c for c in related(objects, state) if c not in objects]


def unexplained(goal: Iterable[str], state: set[str], rules: asp.Program) -> list[str]:
    """Goal atoms not yet true whose predicate no add rule makes true."""
    added = {parse_atom(r.fluent).name for r in rules.of_kind(asp.ADD) if r.fluent}
    return [g for g in goal if g not in state and parse_atom(g).name not in added]


def masked(successes: Iterable[Example], missing: Sequence[str]) -> set[str]:
    """Action kinds each of whose successes found an atom of a missing goal atom's predicate already
    holding on its own objects: it may make such atoms, though no success showed it."""
    kinds = {parse_atom(m).name for m in missing}
    out: dict[str, bool] = {}
    for success in successes:
        action = parse_atom(success.action)
        objects = named_constants([success.action])
        held = any(parse_atom(f).name in kinds and named_constants([f]) & objects for f in success.state)
        out[action.name] = out.get(action.name, True) and held
    return {name for name, always in out.items() if always}


def trials(
    signatures: Sequence[Signature],
    unknown: set[str],
    slot_types: dict[str, set[str]],
    described: dict[str, set[str]],
    focus: Sequence[str],
    missing: Sequence[str],
    blocking: Sequence[str] = (),
) -> tuple[list[str], list[str]]:
    """The trial actions, best first (see the module docstring): those that may make a missing goal
    atom, and the rest. `blocking`: fluents that stood in a failed action's way (`blockers`)."""
    own = {c for s in signatures for c in s.fixed if c}
    required = [named_constants([m]) for m in missing]
    needed = set().union(*required)
    rarity = Counter(d for ds in described.values() for d in ds)
    scored = []
    for order, sig in enumerate(signatures):
        if sig.name not in unknown:
            continue
        choices = [
            [fixed]
            if fixed
            else _fillers(sig, slot, described, slot_types, focus, own | needed, rarity, needed)
            for slot, fixed in zip(sig.slots, sig.fixed, strict=True)
        ]
        for args in itertools.product(*choices):
            # an action without arguments acts on no object: the focus cannot rule it out
            if len(set(args)) < len(args) or (focus and args and not set(args) & set(focus)):
                continue
            # first the trials that may make a missing goal atom: on its objects, best in its order
            makes = [m for m, r in zip(missing, required, strict=True) if r <= set(args)]
            ordered = any(_in_order(_ordered(m), args) for m in makes)
            alike = any(named_alike(sig.name, parse_atom(m).name) for m in makes)
            unblocks = any(
                named_constants([b]) <= set(args) and named_alike(sig.name, parse_atom(b).name)
                for b in blocking
            )
            fitting = sum(
                _alike(sig, slot, described.get(a, set())) for slot, a in zip(sig.slots, args, strict=True)
            )
            outside = sum(a not in focus and a not in own for a in args)
            atom = f"{sig.name}({','.join(args)})" if args else sig.name
            key = (not (makes and ordered), not alike, not unblocks, -fitting, outside, len(args), order)
            scored.append((*key, atom))
    ranked = sorted(scored)
    makes_first = [atom for key, *_, atom in ranked if not key]
    others = [atom for key, *_, atom in ranked if key]
    return makes_first[:TRIALS], others[:TRIALS]


def blockers(failures: Iterable[str], state: set[str], rules: asp.Program) -> list[str]:
    """Fluents that hold now, are about a failed action's objects, and that a precondition of its kind
    forbids (`:- action(put_back(O,S),T), holds(locked(S),T).`): what stood in the way."""
    out: list[str] = []
    for action in failures:
        atom = parse_atom(action)
        forbidding = set()
        for rule in rules.of_kind(asp.PRECONDITION):
            if rule.action != atom.name:
                continue
            try:
                conditions = parse_rule(rule.text).conditions
            except RuleSyntaxError:
                continue
            forbidding |= {c.fluent.name for c in conditions if not c.negated and c.fluent is not None}
        objects = named_constants([action])
        for fact in sorted(state):
            if parse_atom(fact).name in forbidding and named_constants([fact]) & objects and fact not in out:
                out.append(fact)
    return out


def _ordered(atom: str) -> list[str]:
    return [str(c) for c in constants(parse_atom(atom))]


def _in_order(wanted: list[str], args: Sequence[str]) -> bool:
    positions = [args.index(w) for w in wanted if w in args]
    return positions == sorted(positions)


def _alike(sig: Signature, slot: str, names: Iterable[str]) -> bool:
    """Whether one of a constant's descriptors is named like the action or like the slot it fills."""
    return any(named_alike(sig.name, d) or (slot and named_alike(slot, d)) for d in names)


def _fillers(
    sig: Signature,
    slot: str,
    described: dict[str, set[str]],
    slot_types: dict[str, set[str]],
    focus: Sequence[str],
    own: set[str],
    rarity: Counter,
    needed: set[str],
) -> list[str]:
    """The constants to fill a slot with, best first; those of missing goal atoms always come first."""
    need = slot_types.get(slot, set())
    fits = [c for c in described if (c in needed or c not in own) and need <= described[c]]

    def rank(c: str) -> tuple:
        ds = described[c] - need
        at = focus.index(c) if c in focus else len(focus)
        return (
            c not in needed,
            not _alike(sig, slot, ds),
            at,
            min((rarity[d] for d in ds), default=len(described)),
            c,
        )

    return sorted(fits, key=rank)[:PER_SLOT]


def stagings(
    trial: str,
    signatures: Sequence[Signature],
    unknown: set[str],
    rules: asp.Program,
    slot_types: dict[str, set[str]],
    described: dict[str, set[str]],
) -> list[list[str]]:
    """States to try the trial action in: the positive preconditions of known actions, their arguments
    mapped onto the trial's where the kinds fit, closest first (more arguments mapped, more slot names
    shared)."""
    atom = parse_atom(trial)
    args = [str(a) for a in atom.args]
    mine = next((s for s in signatures if s.name == atom.name), None)
    scored: list[tuple[int, int, int, list[str]]] = []
    for order, (pattern, fluents) in enumerate(_positive_preconditions(rules, unknown | {atom.name})):
        sig = next((s for s in signatures if s.name == pattern.name), None)
        if sig is None or len(sig.slots) != len(pattern.args):
            continue
        for binding, shared in _mappings(pattern, sig, args, mine, slot_types, described):
            goal = sorted({substitute(f, binding) for f in fluents if variables(f) <= binding.keys()})
            if goal and not any(g == goal for *_, g in scored):
                scored.append((-len(binding), -shared, order, goal))
    return [goal for *_, goal in sorted(scored)][:STAGINGS]


def _positive_preconditions(rules: asp.Program, skip: set[str]) -> list[tuple[Term, list[Term]]]:
    """Per known action (its lifted atom in the rules): the fluents its one-literal constraints require."""
    out: dict[str, tuple[Term, list[Term]]] = {}
    for rule in rules.of_kind(asp.PRECONDITION):
        if rule.action in skip:
            continue
        try:
            parsed = parse_rule(rule.text)
        except RuleSyntaxError:
            continue
        action, conditions = parsed.action, parsed.conditions
        if action is None or len(conditions) != 1 or not conditions[0].negated:
            continue
        fluent = conditions[0].fluent
        if fluent is not None and variables(fluent) <= variables(action):
            pattern, fluents = out.setdefault(str(action), (action, []))
            fluents.append(fluent)
    return list(out.values())


def _mappings(
    pattern: Term,
    sig: Signature,
    args: list[str],
    mine: Signature | None,
    slot_types: dict[str, set[str]],
    described: dict[str, set[str]],
) -> list[tuple[dict[str, str], int]]:
    """Bindings of the known action's variables to the trial's arguments whose kinds fit, and how many
    slot names each shares with the trial's."""
    options: list[list[tuple[int, int] | None]] = []
    for position, (var, slot) in enumerate(zip(pattern.args, sig.slots, strict=True)):
        need = slot_types.get(slot, set())
        variable = isinstance(var, Term) and var.is_variable
        fits = [i for i, a in enumerate(args) if variable and need <= described.get(a, set())]
        options.append([(position, i) for i in fits] + [None])
    out = []
    for combination in itertools.product(*options):
        chosen = [c for c in combination if c is not None]
        if len({i for _p, i in chosen}) < len(chosen):
            continue
        binding = {str(pattern.args[p]): args[i] for p, i in chosen}
        shared = sum(mine is not None and mine.slots[i] == sig.slots[p] != "" for p, i in chosen)
        out.append((binding, shared))
    return out
