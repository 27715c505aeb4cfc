"""Labels that contradict their own transitions.

A failed action leaves the world as it was, and a successful one shows its effects. So where an
experience records the next state, the observed change can overrule a mislabelled affordance:

- a "failure" whose next state shows every change that the action's successes usually make (its core
  changes) in fact succeeded;
- a "success" that shows none of the core changes, where the action's successes do show them, most
  likely failed. Where the state already was as the core changes would leave it, the success may be a
  real no-op (boarding a passenger who is on board); it is kept unless most such attempts failed (going
  to where one already is). Only attempts that meet every condition (fact over the action's arguments)
  that the changing successes all met are compared: a near miss that found the instrument calibrated
  but pointed elsewhere failed for that, not because calibrating would change nothing, and a no-op
  "success" that misses such a condition most likely failed.

Only changes to facts over the action's own arguments count, so an exogenous event elsewhere is never
taken for an effect. Contradicted examples are set aside, not flipped: a success whose effects already
held is kept, but one with other effects still can look like a failure, and dropping it costs little.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from nesyc_cli.formats.records import Example
from nesyc_cli.induction.lifting import group_by_schema, lift_fact
from nesyc_cli.logic.terms import Term, parse_atom, substitute

MIN_POSITIVES = 3
CORE_SHARE = 0.5


def contradicted(examples: Sequence[Example]) -> list[int]:
    """Indices of examples whose label the observed transition contradicts."""
    out: list[int] = []
    for members in group_by_schema(examples).values():
        observed = [i for i in members if examples[i].next_state is not None]
        changes = {i: _changes(examples[i]) for i in observed}
        positives = [i for i in observed if examples[i].label]
        if len(positives) < MIN_POSITIVES:
            continue
        counts = Counter(c for i in positives for c in changes[i])
        core = {c for c, n in counts.items() if n > CORE_SHARE * len(positives)}
        if not core:
            continue
        # where the state already is as the action would leave it, do such attempts mostly fail? Only
        # attempts that meet every condition the successes that changed something met are compared: one
        # that misses such a condition failed for that reason (calibrating while pointing elsewhere),
        # and a "success" that misses it most likely failed too
        needed = _shared(examples, [i for i in positives if changes[i] & core])
        already = {i for i in observed if _already_so(examples[i], core)}
        met = {i for i in already if _meets(examples[i], needed)}
        noop_fails = sum(not examples[i].label for i in met) >= sum(examples[i].label for i in met)
        for i in observed:
            if examples[i].label and not changes[i] & core and (i not in met or noop_fails):
                out.append(i)
            elif not examples[i].label and core <= changes[i]:
                out.append(i)
    return sorted(out)


def _changes(example: Example) -> frozenset[tuple[str, Term]]:
    """The changed facts that mention only the action's arguments, lifted to argument positions."""
    before, after = set(example.state), set(example.next_state or ())
    return frozenset(
        (sign, lifted)
        for sign, facts in (("+", after - before), ("-", before - after))
        for lifted in _lifted(example, facts)
    )


def _lifted(example: Example, facts) -> frozenset[Term]:
    """The facts that mention only the action's arguments, lifted to argument positions."""
    binding: dict[str, str] = {}
    for position, constant in enumerate(str(a) for a in parse_atom(example.action).args):
        binding.setdefault(constant, f"A{position}")
    out = set()
    for fact in facts:
        fresh: list[str] = []
        lifted = lift_fact(fact, binding, fresh)
        if not fresh:
            out.add(lifted)
    return frozenset(out)


def _lifted_facts(example: Example) -> frozenset[Term]:
    return _lifted(example, [*example.state, *example.statics])


def _meets(example: Example, needed: frozenset[Term]) -> bool:
    """Whether every lifted fact holds of the example's arguments (one constant may fill two positions)."""
    binding = {f"A{i}": str(a) for i, a in enumerate(parse_atom(example.action).args)}
    facts = {*example.state, *example.statics}
    return all(substitute(fact, binding) in facts for fact in needed)


def _shared(examples: Sequence[Example], indices: list[int]) -> frozenset[Term]:
    """The lifted facts (fluents and statics) that held before every one of these examples."""
    facts = [_lifted_facts(examples[i]) for i in indices]
    return frozenset.intersection(*facts) if facts else frozenset()


def _already_so(example: Example, core: set[tuple[str, Term]]) -> bool:
    """Whether the state before already had every core change of the action in place."""
    binding = {f"A{i}": str(a) for i, a in enumerate(parse_atom(example.action).args)}
    state = set(example.state)
    added = {substitute(lifted, binding) for sign, lifted in core if sign == "+"}
    for sign, lifted in core:
        fact = substitute(lifted, binding)
        # deletes apply before adds (PDDL): a fact both deleted and added stays (`move(a,a)`)
        if (fact in state) != (sign == "+" or fact in added):
            return False
    return True
