"""Varying the state around an action that keeps failing though the rules admit it.

After a shift the rules may explain a failure by something that does not matter, while the cause (a
fluent that held at every failure, say a hot mug or hands that hold a tool) is one they never speak
of, for the seed set never showed it mattering. The agent then treats each fluent that all of the
action's failures in this episode shared, about the action's own objects and not required by the rules'
preconditions of the action, as a suspect: it ends it (plans to the effects of an action the rules say
ends it) and tries the action again; a replan before the suspect is ended (an observation showed more
than the rules expected, say) plans to the same ending again. Success or failure, the transitions go
to working memory, and the refinement that follows learns from the contrast.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Callable, Iterable, Sequence

from nesyc_cli import asp
from nesyc_cli.formats.records import Example
from nesyc_cli.logic.terms import named_constants, parse_atom, substitute, unify, variables

FAILURES_BEFORE_VARYING = 2  # failures of one ground action in an episode before its suspects are tried
ENDERS_PER_SUSPECT = 12  # ground actions considered that may end one suspect fluent
_ACTION = re.compile(r"action\((\w+(?:\([^()]*\))?),\s*T\)")
_REQUIRED = re.compile(r"not\s+holds\((\w+)\(")


def stubborn(actions: Iterable[str], memory: Sequence[Example]) -> list[tuple[str, set[str]]]:
    """(action, the fluents every one of its failures shared) for the actions of a plan that failed at
    least FAILURES_BEFORE_VARYING times in this episode."""
    out = []
    for action in dict.fromkeys(actions):
        states = [set(m.state) for m in memory if not m.label and m.action == action]
        if len(states) >= FAILURES_BEFORE_VARYING:
            out.append((action, set.intersection(*states)))
    return out


def suspects(action: str, shared: set[str], rules: asp.Program, goal: Iterable[str]) -> list[str]:
    """Fluents of every failure that are about the action's objects, are no goal, and of a predicate
    that no precondition of the action requires (ending one of those would not let it succeed)."""
    name = parse_atom(action).name
    named = {
        p for r in rules.of_kind(asp.PRECONDITION) if r.action == name for p in _REQUIRED.findall(r.text)
    }
    objects, goal = named_constants([action]), set(goal)
    return sorted(
        f
        for f in shared
        if f not in goal and named_constants([f]) & objects and parse_atom(f).name not in named
    )


def enders(
    fluent: str,
    rules: asp.Program,
    constants: Callable[[str, int, int], list[str]],
) -> list[str]:
    """Ground actions whose delete rules end `fluent`; `constants(action, arity, position)` fills the
    argument positions the fluent leaves open."""
    target = parse_atom(fluent)
    out: list[str] = []
    for rule in rules.of_kind(asp.DELETE):
        found = _ACTION.search(rule.text)
        binding: dict[str, str] = {}
        if rule.fluent is None or found is None or not unify(parse_atom(rule.fluent), target, binding):
            continue
        pattern = parse_atom(found.group(1))
        choices = []
        for position, arg in enumerate(pattern.args):
            free = sorted(variables(arg) - binding.keys())
            options = constants(pattern.name, pattern.arity, position) if free else [""]
            choices.append([(v, c) for v in free[:1] for c in options] or [("", "")])
        for combination in itertools.islice(itertools.product(*choices), ENDERS_PER_SUSPECT):
            ground = substitute(pattern, binding | {v: c for v, c in combination if v})
            if not variables(parse_atom(ground)) and ground not in out:
                out.append(ground)
    return out


def touching(
    fluent: str,
    signatures: Iterable[tuple[str, int]],
    constants: Callable[[str, int, int], list[str]],
    skip: str,
) -> list[str]:
    """Ground actions (of other kinds than `skip`) on the fluent's objects: what may end it when no
    rule says what does, for the seed set may never have shown it ending."""
    objects = sorted(named_constants([fluent]))
    out: list[str] = []
    for name, arity in signatures:
        if name == skip or not arity:
            continue
        options = [constants(name, arity, position) for position in range(arity)]
        grounds = [
            f"{name}({','.join(args)})" for args in itertools.product(*options) if set(objects) <= set(args)
        ]
        out += grounds[:ENDERS_PER_SUSPECT]
    return out


def _lifted(fluent: str, arguments: list[str]) -> tuple | None:
    """The fluent with the action's arguments as their positions; None when it names none of them."""
    atom = parse_atom(fluent)
    names = [str(a) for a in atom.args]
    if not set(names) & set(arguments):
        return None
    return atom.name, tuple(arguments.index(n) if n in arguments else n for n in names)


def other_causes(failure: Example, successes: Sequence[Example], tested: Iterable[str]) -> set[str]:
    """Fluents about the failed action's objects, of no predicate in `tested`, that held at the failure
    and, lifted to the action's argument positions, at no success of its kind: what else may have made
    it fail."""
    kind, arguments = parse_atom(failure.action).name, [str(a) for a in parse_atom(failure.action).args]
    seen = set()
    for success in successes:
        action = parse_atom(success.action)
        if action.name == kind:
            names = [str(a) for a in action.args]
            seen |= {_lifted(f, names) for f in success.state}
    tested = set(tested)
    return {
        f
        for f in failure.state
        if parse_atom(f).name not in tested and (lifted := _lifted(f, arguments)) and lifted not in seen
    }
