"""Ψ_plan, the task planner: learned rules + state + goal -> the shortest plan, by incremental clingo solving.

The encoding (DESIGN.md, "ASP conventions"):

- `#program base.`  statics, the state as `holds(F,0).`, the goal as `__goal(F).`, the action argument
  domain `__dom(C).` (every constant of state, statics and goal), and the rules that carry no time.
- `#program step(t).`  every rule that mentions time, with its time variable bound so that its
  `action(_,T)` is `action(_,t-1)` (so `holds(F,T+1)` is `holds(F,t)`); rules without an action are
  bound so that their latest time is t (and, when they speak of one time only, also at time 0 in base).
  A delete's head `-holds(F,t)` becomes `__del(F,t)`, and `-holds(F,t) :- __del(F,t), not holds(F,t).`
  lets an add of the same fluent win, as PDDL applies deletes before adds. The planner adds inertia
  `holds(F,t) :- holds(F,t-1), not -holds(F,t), not __del(F,t).` and the choice of exactly one action
  per step among the candidates `__cand(A,t-1)`.
- `#program check(t).`  `#external query(t).` and `:- query(t), __goal(F), not holds(F,t).`

Action candidates are generated per action signature found in the rules. A precondition
`:- action(a(X,Y),T), not L.` says L is necessary, so L (a static, or a fluent at t-1) goes positively into
the generator's body; only the argument positions no such literal binds range over the constant domain.
Every precondition stays a constraint as well; the generator only keeps the grounding small.

Before the steps, the base program computes the delete relaxation of the rules once, over all times
(`__rh` reachable fluents, `__ra` reachable actions with their adds and deletes), and the relevant actions
`__rela`; only those are candidates. When the rules are STRIPS-like, an add of a fluent the relevant actions only
need true then counts only for the actions that may follow a relevant deleter of it (planning/restore.py; the
actions of this relevance, `__relb`, are the candidates then). A goal count gives the first horizon solved: a step makes at most
`__gk` goal atoms true. Redundant constraints, which every shortest plan meets, make the proofs of the
horizons without a plan cheaper: groups of fluents of which no reachable state holds two
(planning/mutex.py, `#program mutex(t).`), and, with `no_return`, no step back to the state of two steps
before (`#program no_return(t).`). Both come on once the solves have taken _REDUNDANT_FROM choices and
conflicts.

Horizons grow one step at a time until the goal holds, so the first plan found is a shortest one. The grounder
computes the delete-relaxed reachable atoms on the way (the atoms it instantiates at step t are those that an
action sequence may make true ignoring deletes and non-necessary preconditions); when a goal atom is missing
from a grounding that no longer grows, the goal is unreachable and the planner says so without searching on.
Plans are deterministic: facts and rules are sorted and clingo runs with fixed options (one thread, its
default seed), so the same rules, state and goal, as sets, give the same plan.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache, partial
from typing import TYPE_CHECKING

from nesyc_cli.errors import InputError, LimitError, PlanningError, UsageError
from nesyc_cli.logic.terms import Term, TermSyntaxError, constants, parse_atom
from nesyc_cli.planning import bounds, forward, mutex, restore, symmetry
from nesyc_cli.vocabulary import PlanMode

if TYPE_CHECKING:
    from nesyc_cli.asp.limits import Limits

DEFAULT_MAX_HORIZON = 30
OPTIMAL, ANYTIME, AUTO = PlanMode.OPTIMAL.value, PlanMode.ANYTIME.value, PlanMode.AUTO.value
MODES = (OPTIMAL, ANYTIME, AUTO)
_PROVE_SHARE = 0.5  # auto mode: the share of the time limit spent proving horizons before the anytime search
_JUMP = 1.5  # anytime mode: the next horizon tried is this many times the last
_WALL_PER_CPU = 20  # cpu_clock: the wall-time safety net, in multiples of the CPU time limit
_EXTRA_RELAXED_STEPS = 20  # after the horizon: grounding-only steps spent deciding unreachability
# jumpy restarts measured 0.23x (miconic 6/5), 0.72x (blocks 8), 0.87x (household k2 m3) of clingo's default
# SatELite-like preprocessing (jumpy's, but skipped above 200k clauses instead of 4M): on household k8 m1
# it took 12 of the 12.4 s of a satisfiable solve with 238 choices; smaller programs keep it
_SOLVER_OPTIONS = ("-t", "1", "--configuration=jumpy", "--sat-prepro=2,iter=20,occ=25,time=240,size=200")

FOUND, UNREACHABLE, HORIZON, TIMEOUT, INCONSISTENT, EMPTY_STATE, UNKNOWN_OBJECT = (
    "found",
    "unreachable",
    "horizon",
    "timeout",
    "inconsistent",
    "empty-state",
    "unknown-object",
)


@dataclass
class PlanResult:
    """A plan (`actions`, one action atom a step) or the reason there is none.

    `horizon` is the plan length when found, else the largest horizon proved to have no plan.
    """

    actions: list[str]
    horizon: int
    seconds: float
    status: str = FOUND
    reason: str = ""
    unreachable: list[str] = field(default_factory=list)
    optimal: bool = True  # False for an anytime plan whose improvement ran out of time

    @property
    def found(self) -> bool:
        return self.status == FOUND

    def to_json(self) -> dict:
        return {
            "status": self.status,
            "actions": self.actions,
            "horizon": self.horizon,
            "seconds": round(self.seconds, 6),
            "reason": self.reason,
            "unreachable": self.unreachable,
            "optimal": self.optimal,
        }


# ---------------------------------------------------------------- translation (cached per rule set)


@dataclass(frozen=True)
class Translation:
    base: str
    step: str
    check: str
    fluents: frozenset[tuple[str, int]]
    actions: tuple[tuple[str, int], ...]
    pinned: frozenset[str] | None = None  # the constants the rules name; None when rules order terms
    first_use: str = ""  # the symmetry reduction's step part, grounded only for tasks with symmetric objects
    sources: dict[str, tuple[str, str]] = field(default_factory=dict, compare=False)  # -> (FILE:LINE, rule)
    bounded: bool = False  # actions are the only way to make fluents true, so the horizon bounds hold
    landmark_part: str = ""  # grounded only for the LM-cut bound
    mutex_part: str = ""  # grounded only for the mutexes: needed fluents, sure deletes; "" when not bounded
    restore_part: str = ""  # grounded (after mutex_part) only for the restorers: sure adds; "" when unfit
    restored_base: str = ""  # the relevance of the restorers (_restored_relevance), with their facts
    quick_base: str = ""  # the quick actions of the anytime search (_QUICK_RELEVANCE); "" without relaxation
    plain_base: str = ""  # the base without the relaxation, for the quick search's own solver

    @property
    def idle_step(self) -> str:
        """The step part of the anytime search: the step may be idle."""
        return self.step.replace(_CHOICE, _IDLE_CHOICE).replace(_MUST_CHANGE, _IDLE_MAY_KEEP) + _GOAL_FIRST

    @property
    def quick_step(self) -> str:
        """The idle step whose candidates are the quick actions."""
        return self.idle_step.replace(":- __rela(", ":- __srela(")


_CHECK = "#external query(t).\n:- query(t), __goal(F), not holds(F,t).\n"
# delete heads go to __del (asp.delete_to_aux): an add of the same fluent wins, as in PDDL
_INERTIA = "holds(F,t) :- holds(F,t-1), not -holds(F,t), not __del(F,t), not __derived(F,t)."
_ADD_WINS = "-holds(F,t) :- __del(F,t), not holds(F,t)."
_CHOICE = "1 { action(A,t-1) : __cand(A,t-1) } 1."
# the anytime search's steps (idle_step): a step may be idle, idle steps come last, and every action costs 1.
# Steps grounded before (auto mode's proof) all act, so a plan's idle steps are all among these.
_IDLE_CHOICE = (
    "0 { action(A,t-1) : __cand(A,t-1) } 1.\n__acted(t-1) :- action(A,t-1).\n"
    "__idle(t-1) :- not __acted(t-1).\n:- __acted(t-1), __idle(t-2).\n:~ __acted(t-1). [1@0,t]"
)
_MUST_CHANGE = ":- not __changed(t)."
# the anytime search: clingo's domain heuristic tries goal atoms true first, the latest steps first
_GOAL_FIRST = "#heuristic holds(F,t) : __goal(F). [t, true]\n"
_IDLE_MAY_KEEP = ":- __acted(t-1), not __changed(t)."
# a step that leaves the state as it was (`move(a,a)`) is never part of a shortest plan; without this, a
# no-op could stall a plan until an action forbidden at the first step is allowed again
# symmetry reduction (planning/symmetry.py): of interchangeable objects, __symnext(P,O) says P comes before
# O, and O is first an action's argument no earlier than P is
_FIRST_USE = (
    "__touched(O,t-1) :- __touch(O,t-1).",
    "__touched(O,t-1) :- __touched(O,t-2).",
    ":- __touch(O,t-1), __symnext(P,O), not __touched(P,t-1).",
)
# the state reduction of symmetry (planning/symmetry.py): a step touches O and not P, its neighbour before
# it in a class (__alike: of those a candidate may touch), only where the state tells them apart (__swap
# gives the fluent pairs that swapping them exchanges)
_ALIKE = (
    "__unlike(P,O,t-1) :- __swap(P,O,F,G), holds(F,t-1), not holds(G,t-1).\n"
    ":- __touch(O,t-1), __alike(P,O), not __touch(P,t-1), not __unlike(P,O,t-1).\n"
)
# the mutexes' task: the relevant actions' adds and sure deletes (__ddel, an add of the same fluent wins)
_MUTEX_TASK = [
    "__madd(A,F) :- __rela(A), __radd(A,F).",
    "__mdel(A,F) :- __ddel(A,F), not __radd(A,F).",
]
# planning/mutex.py: a group of fluents of which no state holds two
_MUTEX = ":- __mxs(G), 2 { holds(F,t) : __mxg(G,F) }.\n"
# a step back to the state of two steps before (pick up, put back) is never part of a shortest plan either:
# without the two steps the plan is shorter and still a plan (a step that acts follows steps that act)
_NO_RETURN = (
    "__acts(t-1) :- action(A,t-1).",
    "__changed2(t) :- holds(F,t), not holds(F,t-2).",
    "__changed2(t) :- holds(F,t-2), not holds(F,t).",
    ":- __acts(t-1), not __changed2(t), t > 1.",
)
# the redundant constraints come on once the solves have taken this many choices and conflicts together
# (clingo's counts: unlike time, they do not depend on the machine's load, so neither does the plan).
# Below it the proofs are quick, and finding the mutexes and grounding both families costs more than they
# save. Measured (CPU s, median of 3) on the 27 planning-scale problems and the 21 tasks of `bench speed
# --only planning`: 15 of the 48 pass 1,000 (12 pass 2,000); blocks 8, miconic 6/5, household k1 m4 and
# k2 m3 then grow 2-3x a horizon and take 4.71, 4.11, 2.95 and 2.16 s with the constraints never on,
# 0.41, 0.22, 0.82 and 1.21 s from 1,000, 0.50, 0.28, 0.79 and 1.28 s from 2,000 (gripper 8: 2.92, 1.50,
# 2.40); the 3 small tasks between 1,000 and 2,000 lose 0.01 s each; the 15 in sum: 37.1, 24.6, 25.1 s
_REDUNDANT_FROM = 1000
# the restorers' cut (planning/restore.py) only from this many relevant actions: below it the steps ground
# fast, and finding the cut costs more than it saves (sokoban 6x6: 312 actions, none cut, 0.10 -> 0.22 CPU s;
# household k1 m2: 473 actions, 99 kept, 0.58 -> 0.30 s)
_RESTORE_FROM = 400
_PROGRESS = (
    "__changed(t) :- holds(F,t), not holds(F,t-1).",
    "__changed(t) :- holds(F,t-1), not holds(F,t).",
    ":- not __changed(t).",
)


def _where(rule) -> str:
    return f"{rule.origin}:{rule.line}" if rule.line else rule.origin


def _time_bound(rule, shape) -> tuple[list[str], list[str]]:
    """The rule's step(t) text and base text, with its time variable bound."""
    from nesyc_cli import asp

    variables = sorted({v for v, _ in shape.time_refs if v is not None})
    if not variables:
        return [], [rule.text]
    if len(variables) > 1:
        raise PlanningError(
            f"{_where(rule)}: rule uses several time variables ({', '.join(variables)}); "
            "the planner needs one, e.g. T and T+1"
        )
    var = variables[0]
    offsets = [o for v, o in shape.time_refs if v == var]
    heads = [o for v, o in shape.head_refs if v == var]
    acts = [o for v, o in shape.action_refs if v == var]
    low, high = min(offsets), max(offsets)
    if acts:
        if len(set(acts)) > 1:
            raise PlanningError(
                f"{_where(rule)}: rule speaks of actions at two times; the planner takes one action per step"
            )
        act = acts[0]
        if high > act + 1 or any(h != act + 1 for h in heads):
            raise PlanningError(
                f"{_where(rule)}: an effect must be at the time after its action "
                f"({var}+1 for action(_,{var}))"
            )
        shift = 1 + act  # var + act = t-1
    else:
        if any(h != high for h in heads):
            raise PlanningError(f"{_where(rule)}: the head must be at the rule's latest time")
        shift = high
    # times before 0 are simply never true, as when the same rule scores a transition example
    step = [asp.substitute(rule.text, {var: f"t-{shift}" if shift else "t"}, rule.origin)]
    base = []
    if not acts and low == high:
        base.append(asp.substitute(rule.text, {var: str(-high)}, rule.origin))
    return step, base


@lru_cache(maxsize=4096)
def _rule_parts(rule):
    """One rule's shape and time-bound texts (cached per rule, so rule sets that share rules are cheap)."""
    from nesyc_cli import asp

    shape = asp.rule_shape(rule)
    if shape.statement != "rule":
        return shape, (), ()
    step, base = _time_bound(rule, shape)
    if rule.kind == asp.DELETE:
        step = [asp.delete_to_aux(text, rule.origin) for text in step]
    if rule.kind in (asp.ADD, asp.DELETE):
        step = [line for text in step for line in asp.project_action(text, rule.origin)]
    return shape, tuple(step), tuple(base)


@lru_cache(maxsize=4096)
def _relax(rule):
    from nesyc_cli import asp

    return asp.relax(rule, "__rh")


@lru_cache(maxsize=4096)
def _rule_symbols(rule):
    from nesyc_cli import asp

    return asp.rule_symbols(rule)


@lru_cache(maxsize=64)
def _translate(rules: tuple) -> Translation:
    from nesyc_cli import asp

    base: list[str] = []
    step: list[str] = []
    fluents: set[tuple[str, int]] = set()
    signatures: set[tuple[str, int]] = set()
    necessary: dict[tuple[str, int], set[str]] = {}
    bound: dict[tuple[str, int], set[int]] = {}
    derived: set[tuple[str, int]] = set()
    effects: set[tuple[str, int]] = set()
    acting: set[tuple[str, int]] = set()  # actions with at least one effect rule
    sources: dict[str, tuple[str, str]] = {}
    relaxed: list[str] | None = []  # None once a rule does not fit the relaxation
    free_heads = False  # fluents made true without an action (derived or by a timed rule)
    pinned: set[str] | None = set()
    touches: list[str] = []
    needs: list[str] = []  # the LM-cut bound's part: each relevant action's precondition fluents
    definite: list[str] = []  # the mutexes' part: the deletes each relevant action surely makes
    sure_adds: list[str] = []  # the restorers' part: the adds each relevant action surely makes
    free_deletes = False  # fluents made false without an action
    for rule in rules:
        shape, rule_step, rule_base = _rule_parts(rule)
        symbols = _rule_symbols(rule)
        pinned = None if pinned is None or symbols.ordered else pinned | symbols.constants
        if shape.statement == "show":
            continue
        if shape.statement == "rule" and relaxed is not None:
            relaxed_rule = _relaxed_rules(rule)
            relaxed = None if relaxed_rule is None else relaxed + relaxed_rule
            free_heads |= relaxed_rule is not None and _makes_true_freely(rule)
            surely = _definite_effect(rule)
            definite += [surely] if surely and surely.startswith("__ddel(") else []
            sure_adds += [surely] if surely and surely.startswith("__dadd(") else []
            free_deletes |= relaxed_rule is not None and _deletes_freely(rule)
        for statement in (*rule_step, *rule_base) if shape.statement == "rule" else (rule.text,):
            sources[statement] = (_where(rule), rule.text)
        if shape.statement == "other":
            base.append(rule.text)
            continue
        fluents.update(shape.fluents)
        signatures.update(shape.actions)
        if rule.kind in (asp.ADD, asp.DELETE):
            acting.update(shape.actions)
        step += rule_step
        base += rule_base
        if rule_base and rule_step:  # a same-time rule: its head fluents are derived, not inert
            derived.update(shape.head_fluents)
        elif shape.action_refs:
            effects.update(shape.head_fluents)
        if rule.kind == asp.PRECONDITION and shape.necessary is not None:
            name, args, tvar, atom, binds = shape.necessary
            same_time = all(o == 0 for v, o in shape.time_refs if v == tvar)
            fluent_literal = re.match(r"-?holds\(", atom) is not None
            if same_time and (fluent_literal or not re.search(rf"\b{re.escape(tvar)}\b", atom)):
                mapping = {a: f"NESYC_A{i}" for i, a in enumerate(args)}
                mapping[tvar] = "t-1"
                key = (name, len(args))
                necessary.setdefault(key, set()).add(asp.substitute_literal(atom, mapping))
                bound.setdefault(key, set()).update(i for i, a in enumerate(args) if a in binds)
    # an action that changes nothing can never shorten a plan, so it is not even a candidate
    for name, arity in sorted(signatures & acting):
        variables = [f"NESYC_A{i}" for i in range(arity)]
        term = f"{name}({','.join(variables)})" if arity else name
        touches += [f"__touch({v},t-1) :- action({term},t-1), __sym({v})." for v in variables]
        body = sorted(necessary.get((name, arity), ()))
        domain = [f"__dom({v})" for i, v in enumerate(variables) if i not in bound.get((name, arity), ())]
        if relaxed is None:
            step.append(
                f"__cand({term},t-1) :- {', '.join(body + domain)}."
                if body + domain
                else f"__cand({term},t-1)."
            )
            continue
        relaxed_body = [_RELAXED_HOLDS.sub(r"__rh(\1)", literal) for literal in body]
        relaxed_body = [literal for literal in relaxed_body if "holds(" not in literal] + domain
        relaxed.append(f"__ra({term}) :- {', '.join(relaxed_body)}." if relaxed_body else f"__ra({term}).")
        fluent_body = [literal for literal in body if "holds(" in literal]  # __rela binds the rest
        needs += [f"__rpre({term},{f}) :- __rela({term})." for f in _needed_fluents(body, variables)]
        step.append(f"__cand({term},t-1) :- {', '.join([f'__rela({term})', *fluent_body])}.")
    bounded = relaxed is not None and not free_heads and not derived
    if relaxed is not None:
        relaxed += _RELEVANCE + (_GOAL_COUNT if bounded else [])
    quick = [
        line.replace("__rel", "__srel") for line in relaxed or () if line.startswith(("__relp(", "__reln("))
    ]
    for name, arity in sorted(derived - effects):
        fluent = f"{name}({','.join(f'NESYC_A{i}' for i in range(arity))})" if arity else name
        step.append(f"__derived({fluent},t) :- holds({fluent},t-1).")
    step += [_INERTIA, _ADD_WINS, _CHOICE, *_PROGRESS]
    return Translation(
        base="\n".join(sorted(base + (relaxed or []))) + "\n#show action/2.\n",
        step="\n".join(sorted(step)) + "\n",
        check=_CHECK,
        fluents=frozenset(fluents),
        actions=tuple(sorted(signatures)),
        pinned=None if pinned is None else frozenset(pinned),
        first_use="\n".join(sorted(touches + list(_FIRST_USE))) + "\n",
        sources=sources,
        bounded=bounded,
        landmark_part="\n".join(sorted(needs)) + "\n",
        mutex_part="\n".join(sorted(needs + definite) + _MUTEX_TASK) + "\n" if bounded else "",
        restore_part="\n".join([*sorted(sure_adds), _RELEVANT_DELETES]) + "\n"
        if bounded and not free_deletes
        else "",
        restored_base="\n".join(_restored_relevance(relaxed)) + "\n" if relaxed is not None else "",
        quick_base="\n".join(sorted(quick) + _QUICK_RELEVANCE) + "\n" if relaxed is not None else "",
        plain_base="\n".join(sorted(base)) + "\n#show action/2.\n",
    )


def _needed_fluents(body: Iterable[str], variables: Sequence[str]) -> list[str]:
    """The fluents a precondition needs true, of those the action's own arguments name (for the bound)."""
    out = []
    for literal in body:
        match = _RELAXED_HOLDS.match(literal)
        if match and set(re.findall(r"\b[A-Z_][A-Za-z0-9_]*", match[1])) <= set(variables):
            out.append(match[1])
    return out


_RELAXED_HOLDS = re.compile(r"^holds\((.*),\(?t-1\)?\)$")
# the delete relaxation over all times at once: __rh reachable fluents, __ra reachable actions with their
# adds and deletes; __rela the actions that touch a fluent that the goal, or a relevant action, depends on.
# A shortest plan uses relevant actions only: without the others, the relevant ones meet the same
# conditions and have the same effects on every fluent that matters.
_RELEVANCE = [
    "__rh(F) :- holds(F,0).",
    "__relp(F) :- __goal(F).",
    "__rela(A) :- __radd(A,F), __relp(F).",
    "__rela(A) :- __rdel(A,F), __reln(F).",
]
# the quick actions (__srela), a subset of the relevant ones: those that make true a needed fluent that is
# false in the state, or false a needed one that is true; a fluent the state already has as needed is
# taken to stay so. A plan that must restore such a fluent (a hand emptied again) may use none but
# relevant actions, so the quick search is only a first try of the anytime search.
# the relevant actions' deletes, and (few, so cheap to read) the adds and deletes that are not sure
_RELEVANT_DELETES = (
    "__mrdel(A,F) :- __rela(A), __rdel(A,F).\n__munsure(A,F) :- __madd(A,F), not __dadd(A,F).\n"
    "__mundel(A,F) :- __mrdel(A,F), not __mdel(A,F)."
)
_RESTORED = [
    "__relb(A) :- __rela(A), __radd(A,F), __relq(F), not __rstore(F).",
    "__relb(A) :- __rela(A), __rdel(A,F), __relm(F).",
    "__rfrom(F,S) :- __rqof(F,D,S), __relb(D).",
    "__relb(A) :- __rfrom(F,S), __relq(F), __rcomp(S,A).",
]
_QUICK_RELEVANCE = [
    "__srela(A) :- __radd(A,F), __srelp(F), not holds(F,0).",
    "__srela(A) :- __rdel(A,F), __sreln(F), holds(F,0).",
]
# a lower bound on the horizon: a step makes at most __gk goal atoms true (actions are the only way), so a
# plan has at least (false goal atoms) / __gk steps; horizons below it are not solved
_GOAL_COUNT = [
    "__gadd(A,N) :- __rela(A), N = #count { F : __radd(A,F), __goal(F) }.",
    "__gk(K) :- K = #max { N,A : __gadd(A,N) }, K > 0.",
]


def _relaxed_rules(rule) -> list[str] | None:
    """The rule's part of the relaxed program (reachability and relevance), None when it does not fit.

    Relevance has a sign: __relp(F) when a relevant action or the goal needs F true, __reln(F) when one
    needs F false. A precondition's `not holds(F)` needs F true and its `holds(F)` needs F false; the
    fluents of an effect's condition, and of rules without an action, must keep their exact value, so
    they count both ways (an effect's test of its own fluent, `-holds(F)` when `holds(F)`, changes nothing).
    """

    r = _relax(rule)
    if r is None:
        return None
    needs: list[tuple[str, str]] = []
    if r.action and r.head is None:
        needs = [("__relp", f) for f in r.negative] + [("__reln", f) for f in r.positive]
    else:
        own = r.head if r.action else None
        exact = [
            f for f in (*r.positive, *r.negative, *([r.head] if r.head and not r.action else [])) if f != own
        ]
        exact += [own] if own is not None and own in (r.negative if r.deletes else r.positive) else []
        needs = [(sign, f) for f in exact for sign in ("__relp", "__reln")]
    condition = f"__rela({r.action})" if r.action else None
    out = [f"{sign}({f}) :- {', '.join(c for c in (condition, f'__rh({f})') if c)}." for sign, f in needs]
    if r.head is None or (r.deletes and not r.action):
        return out
    body = ", ".join([f"__ra({r.action})", *r.body] if r.action else r.body)
    if r.action:
        out.append(f"__r{'del' if r.deletes else 'add'}({r.action},{r.head}) :- {body}.")
    if not r.deletes:
        out.append(f"__rh({r.head}) :- {body}." if body else f"__rh({r.head}).")
    return out


def _definite_effect(rule) -> str | None:
    """The rule's part of the sure deletes (__ddel) or sure adds (__dadd), for an effect whose
    conditions are statics, the action's needed fluents (__rpre) and, for a delete, its own fluent (a
    delete of F when F holds leaves F false either way; an add of F when F holds does not make F true);
    None for any other rule."""

    r = _relax(rule)
    if r is None or not (r.action and r.head) or r.negative:
        return None
    body = [f"__rela({r.action})", *(b for b in r.body if not b.startswith("__rh("))]
    body += [f"__rh({f})" if f == r.head and r.deletes else f"__rpre({r.action},{f})" for f in r.positive]
    return f"__d{'del' if r.deletes else 'add'}({r.action},{r.head}) :- {', '.join(body)}."


def _deletes_freely(rule) -> bool:
    r = _relax(rule)
    return r is not None and r.head is not None and r.deletes and r.action is None


def _restored_relevance(relaxed: list[str]) -> list[str]:
    """The relevance of the restorers (planning/restore.py): __relb the actions relevant when an add of a
    fluent of __rstore counts only for the adders that may follow a relevant deleter of it (__rcomp of
    the set __rqof gives the deleter), __relq and __relm the fluents they need true and false."""
    needs = [
        line.replace("__rela(", "__relb(").replace("__relp(", "__relq(").replace("__reln(", "__relm(")
        for line in relaxed
        if line.startswith(("__relp(", "__reln("))
    ]
    return sorted(needs) + _RESTORED


def _makes_true_freely(rule) -> bool:
    r = _relax(rule)
    return r is not None and r.head is not None and not r.deletes and r.action is None


def translate(program) -> Translation:
    """The incremental encoding of a rule program (cached: repeated plans with one rule set are cheap)."""
    return _translate(tuple(sorted(program.rules, key=lambda r: (r.text, r.origin, r.line))))


# ---------------------------------------------------------------- atoms


def _ground_atom(text: str, what: str) -> Term:
    try:
        term = parse_atom(text)
    except TermSyntaxError as exc:
        raise InputError(f"{what}: {exc}") from None
    if any(isinstance(c, Term) and c.is_variable for c in constants(term)):
        raise InputError(f"{what}: atom {text!r} is not ground; use constants only")
    return term


def _facts(state: Iterable[str], statics: Iterable[str], goal: Iterable[str]) -> str:
    state, statics, goal = sorted(set(state)), sorted(set(statics)), sorted(set(goal))
    domain: set[str] = set()
    for atoms in (state, statics, goal):
        for atom in atoms:
            domain.update(str(c) for c in constants(parse_atom(atom)))
    lines = [f"holds({f},0)." for f in state] + [f"{s}." for s in statics] + [f"__goal({g})." for g in goal]
    lines += [f"__dom({c})." for c in sorted(domain)]
    return "\n".join(lines) + "\n"


@lru_cache(maxsize=8)
def _classes(state: tuple, statics: tuple, goal: tuple, pinned: frozenset[str]) -> list[list[str]]:
    """symmetry.classes of a task (asked twice a plan: for the first uses and for the state reduction)."""
    return symmetry.classes((state, statics, goal), pinned)


def _symmetry_facts(
    tr: Translation, state: Sequence[str], statics: Sequence[str], goal: Sequence[str]
) -> str:
    if tr.pinned is None:
        return ""
    lines = []
    for names in _classes(tuple(state), tuple(statics), tuple(goal), tr.pinned):
        lines += [f"__sym({n})." for n in names]
        lines += [f"__symnext({a},{b})." for a, b in zip(names, names[1:], strict=False)]
    return "\n".join(lines) + "\n" if lines else ""


# ---------------------------------------------------------------- planning


def plan(
    program,
    state: Iterable[str],
    statics: Iterable[str],
    goal: Iterable[str],
    max_horizon: int = DEFAULT_MAX_HORIZON,
    timeout: float | None = None,
    options: Sequence[str] = (),
    ground_limit: int | None = None,
    mode: str = OPTIMAL,
    timeout_option: str = "--timeout",
    isolate: bool = False,
    symmetry: bool = True,
    cpu_clock: bool = False,
    landmarks: bool = False,
    quick: bool = True,
    mutexes: bool = True,
    no_return: bool = False,
    restore: bool = True,
) -> PlanResult:
    """The shortest plan from `state` (fluents) and `statics` to a state where every `goal` atom holds.

    `timeout_option` is the caller's name for `timeout`, for the hints in messages. `mode` "anytime" trades
    the proof of optimality for speed: it tries horizons that grow by half each time (a plan may end early,
    with idle steps), then shortens the first plan found by optimization until the time limit; it
    starts from the forward search's plan (planning/forward.py) where that applies and the rules accept
    it, and with `quick` it searches the quick actions first (_QUICK_RELEVANCE), then proves or shortens
    their plan over every relevant action. "auto"
    proves horizons one at a time as "optimal" does for half the time limit, then goes on as "anytime"
    from the last horizon proved. The result says `optimal` when the optimization finished, or when the
    plan is one step longer than a horizon proved to have none.

    Never raises for an unsolvable task: the result's status says which limit was hit (`reason` is the
    message for a user). `timeout` bounds grounding and solving together (default: the time limit in
    force, see asp.limits), `ground_limit` the ground rules (default: the size limit in force). `options`
    go to clingo after the planner's own (`-t 1`, jumpy), and replace those of the same name. Raises InputError for atoms that do not parse or an
    empty goal, PlanningError for rules the planner cannot place in time, and LimitError past the
    ground limit.
    `isolate` runs the search in a forked child that is ended at the deadline: a
    grounding that outputs nothing cannot be stopped from inside, and the agent must go on (a timeout)
    where a one-shot command may end.
    `mutexes` adds the groups of fluents no state holds two of (planning/mutex.py), `no_return` forbids a
    step back to the state of two steps before (off by default: on the bench table it won nothing beside
    the mutexes, 27.94 against 27.95 CPU s in sum, and alone it lost, 55.8 against 51.3); plans stay
    shortest.
    `restore` counts an add of a fluent that the relevant actions only need true only for the actions that
    may follow a relevant deleter of it (planning/restore.py: on household k8 m2, 787 of 26,463 relevant
    actions); every shortest plan keeps its actions.
    `symmetry` keeps one plan of each set that differs only by a permutation of interchangeable objects,
    and, where a state treats two of them alike, by swapping them in the rest of the plan
    (planning/symmetry.py: gripper 8 1.51 -> 1.14 CPU s); plans stay shortest.
    `landmarks` starts at the LM-cut bound of the relaxed task (planning/bounds.py), not only at the
    goal count; plans stay shortest. It is off by default: the proofs of the horizons it skips teach the
    solver what the later proofs need, and LM-cut costs seconds on big scenes (measured: blocks 8 4.7 ->
    3.2 s, but gripper 8 3.6 -> 5.9 s and blocks 10 1.8 -> 3.1 s, household k8 m2 2.1 s for the bound).
    `cpu_clock` counts `timeout` in this process's CPU seconds (as a benchmark under a CPU limit does);
    the wall clock then allows _WALL_PER_CPU times as much, as a safety net.
    """

    started = time.perf_counter()
    state, statics, goal = sorted(set(state)), sorted(set(statics)), sorted(set(goal))
    for atoms, what in ((state, "state"), (statics, "statics"), (goal, "goal")):
        for atom in atoms:
            _ground_atom(atom, what)
    if max_horizon < 0:
        raise UsageError("--max-horizon must be 0 or more")
    if timeout is not None and timeout <= 0:
        raise UsageError(f"{timeout_option} must be more than 0 seconds")
    if not goal:
        raise InputError('the goal is empty: give at least one goal atom, e.g. --goal "on(a,b)"')
    if mode not in MODES:
        raise UsageError(f"unknown planning mode {mode!r}: choose {', '.join(MODES[:-1])} or {MODES[-1]}")
    tr = translate(program)
    if set(goal) <= set(state):
        return PlanResult([], 0, time.perf_counter() - started)
    unfit = _unfit_task(state, statics, goal)
    if unfit is not None:
        return PlanResult([], 0, time.perf_counter() - started, *unfit)
    clock = time.process_time if cpu_clock else time.perf_counter
    wall = timeout * _WALL_PER_CPU if cpu_clock and timeout is not None else timeout
    limits = _limits(wall, ground_limit, timeout_option)
    timeout = timeout if cpu_clock else limits.seconds
    deadline = None if timeout is None else clock() + timeout
    mode = OPTIMAL if mode == AUTO and timeout is None else mode  # with no time to run out, a proof

    def result(status: str, horizon: int, reason: str, unreachable: Sequence[str] = ()) -> PlanResult:
        if status != TIMEOUT and not _consistent(tr, state, statics, options):
            status, horizon, unreachable = INCONSISTENT, 0, ()
            reason = (
                "the state violates the rules' constraints at time 0 (no answer set even without the "
                "goal); check the state and the background rules"
            )
            if not _consistent(tr, (), (), options):
                reason = (
                    "the rules have no answer set whatever the state (a constraint such as `:- a.` always "
                    "fires); check the rules' constraints and facts"
                )
        return PlanResult([], horizon, time.perf_counter() - started, status, reason, list(unreachable))

    try:
        search = _Search(tr, mode, deadline, limits, started, result, symmetry, clock, timeout)
        search.landmarks, search.quick_first, search.mutexes = landmarks, quick, mutexes
        search.no_return, search.restorers = no_return, restore
        if isolate and deadline is not None:
            from nesyc_cli.asp.limits import run_in_child

            run = partial(search.run_forked, state, statics, goal, max_horizon, options)
            left = (limits.seconds or 0) if cpu_clock else deadline - clock()
            return run_in_child(run, time.monotonic() + left, limits)
        return search.run(state, statics, goal, max_horizon, options)
    except LimitError as exc:
        if exc.kind != "time":
            raise
        return result(
            TIMEOUT,
            0,
            f"no plan found within {timeout_option} {timeout:g}s (grounding or solving was still running); "
            f"raise {timeout_option}",
        )


def _limits(timeout: float | None, ground_limit: int | None, timeout_option: str):
    from nesyc_cli import asp

    limits = asp.limits.current()
    if timeout is not None:
        limits = replace(limits, seconds=timeout, time_option=timeout_option)
    if ground_limit is not None:
        limits = replace(limits, ground_rules=ground_limit)
    return limits


def _unfit_task(state: Sequence[str], statics: Sequence[str], goal: Sequence[str]) -> tuple[str, str] | None:
    """(status, reason) when no plan can start: an empty state, or a goal about objects nothing mentions."""
    if not state and not statics:
        return EMPTY_STATE, "the state is empty (no fluents and no statics): give the facts to plan from"
    known = {c for atom in (*state, *statics) for c in constants(parse_atom(atom)) if not isinstance(c, int)}
    unknown = sorted(
        {str(c) for atom in goal for c in constants(parse_atom(atom)) if not isinstance(c, int)}
        - {str(c) for c in known}
    )
    if unknown:
        return UNKNOWN_OBJECT, (
            f"the goal names {', '.join(unknown)}, which no state or static fact mentions; "
            "check the spelling (a plan can only use objects of the state)"
        )
    return None


@dataclass
class _Search:
    """The incremental search of plan(); `result` builds the answers that are not plans."""

    tr: Translation
    mode: str
    deadline: float | None  # on `clock`
    limits: Limits
    started: float
    result: Callable[..., PlanResult]
    symmetry: bool = True
    clock: Callable[[], float] = time.perf_counter
    timeout: float | None = None
    known: int = 0  # the largest horizon known to have no plan
    satisficing: bool = False  # idle steps allowed: the anytime search (auto mode's second phase)
    symmetry_part: bool = False  # the task has symmetric objects, so the first_use part is grounded
    alike: str | None = None  # the __swap facts of the state reduction of symmetry; "" when it is off
    landmarks: bool = False  # the LM-cut bound on the first horizon (planning/bounds.py)
    quick_first: bool = True  # the anytime search tries the quick actions first (_QUICK_RELEVANCE)
    best: PlanResult | None = None  # the quick search's plan, while the search over all actions goes on
    mutexes: bool = True  # the redundant constraints of the pairs no state reaches (planning/mutex.py)
    no_return: bool = False  # no step returns to the state of two steps before (_NO_RETURN)
    mutex_facts: str = ""  # __mxg and __mxs facts, found once, added to every solver of the task
    main: object = None  # the solver of every relevant action, whose base the mutexes are read from
    effort: int = 0  # the choices and conflicts of every solve so far (Solver.search_counts)
    redundant: bool = False  # the redundant constraints are on (once the effort reached _REDUNDANT_FROM)
    covered: dict = field(default_factory=dict)  # id(solver) -> the last step grounded with them
    restorers: bool = True  # an add counts for relevance only where it may restore (planning/restore.py)
    relevant: set[str] | None = None  # the relevant actions of that cut, when it cuts any
    ground_task: restore.GroundTask | None = None  # the relaxed task of the main solver, once read

    def timed_out(self, horizon: int) -> PlanResult:
        if self.best is not None:
            return replace(self.best, seconds=time.perf_counter() - self.started)
        return self.result(
            TIMEOUT,
            horizon,
            f"no plan found within {self.limits.time_option} {self.timeout:g}s (searched up to "
            f"horizon {horizon}); raise {self.limits.time_option}",
        )

    def remaining(self, share: float = 1.0) -> float | None:
        """Seconds left on `clock`, up to the point `share` of the time limit."""
        if self.deadline is None or self.timeout is None:
            return None
        return max(self.deadline - (1 - share) * self.timeout - self.clock(), 0.001)

    def solve(self, solver, models: int, share: float = 1.0):
        outcome = solver.solve(models=models, timeout=self.remaining(share), clock=self.clock)
        counts = solver.search_counts()
        self.effort += counts["choices"] + counts["conflicts"]
        return outcome

    def ground_step(self, solver, step: str, t: int) -> None:
        """Ground step t of `solver` (`step` its step part), with the check, the symmetry part and, once
        on, the redundant constraints (also for the steps grounded before they came on)."""
        symmetric = ["first_use", *(["alike"] if self.alike else [])] if self.symmetry_part else []
        parts = [(part, [t]) for part in (step, "check", *symmetric)]
        solver.ground(parts + self.redundant_parts(solver, t), origin="<planner step>")

    def redundant_parts(self, solver, t: int) -> list[tuple[str, list[int]]]:
        if not self.redundant:
            return []
        done, self.covered[id(solver)] = self.covered.get(id(solver), 0), t
        first: list[tuple[str, list[int]]] = []
        if done == 0 and self.mutex_facts:
            solver.add(self.mutex_facts, "mutex_facts", origin="<planner mutexes>")
            first = [("mutex_facts", [])]
        names = (["mutex"] if self.mutex_facts else []) + (["no_return"] if self.no_return else [])
        return first + [(name, [k]) for k in range(done + 1, t + 1) for name in names]

    def proved(self, solver, t: int) -> None:
        """After a horizon proved to have no plan: once the solves have taken _REDUNDANT_FROM choices and
        conflicts, the redundant constraints come on (tasks whose proofs are quick do not pay for them)."""
        if self.redundant or not (self.mutexes or self.no_return) or self.effort < _REDUNDANT_FROM:
            return
        if self.main is None:  # a search run on its own (a test's quick search): no base to read them from
            return
        if self.deadline is not None and self.clock() >= self.deadline:
            return
        self.redundant = True
        if self.mutexes and self.tr.mutex_part:
            self.mutex_facts = self.find_mutexes(self.main)
        solver.ground(self.redundant_parts(solver, t), origin="<planner step>")

    def run_forked(self, state, statics, goal, max_horizon, options) -> PlanResult:
        """`run` in a forked child, whose CPU clock starts at 0: a CPU deadline is set again there."""
        if self.clock is time.process_time and self.timeout is not None:
            self.deadline = self.clock() + self.timeout
        return self.run(state, statics, goal, max_horizon, options)

    def run(self, state, statics, goal, max_horizon, options) -> PlanResult:
        solver = self.main = self.solver(state, statics, goal, options)
        goal_atoms = [f"holds({g},{{t}})" for g in goal]
        if all(solver.grounded_atoms([a.format(t=0) for a in goal_atoms])):
            solver.set_external("query(0)", True)
            if solver.solve(models=1).satisfiable:
                return PlanResult([], 0, time.perf_counter() - self.started)
        if self.mode == ANYTIME:
            self.satisfice()
        count, growth = solver.grounded_count(), None
        t, target = 0, self.lower_bound(solver, state, goal)
        self.known = max(target - 1, 0)
        task = (state, statics, goal, max_horizon, options)
        if self.satisficing:
            found = self.anytime(solver, task, target)
            if isinstance(found, PlanResult):
                return found
            target = found
        missing: list[str] = list(goal)
        spent = 0.0  # the last step's grounding, on `clock`
        while t < max_horizon + (_EXTRA_RELAXED_STEPS if missing else 0):
            if self.best is not None and len(self.best.actions) <= self.known + 1:
                return replace(self.best, seconds=time.perf_counter() - self.started, optimal=True)
            if self.deadline is not None and self.clock() >= self.deadline:
                if t >= max_horizon:
                    break
                return self.timed_out(t)
            if self.mode == AUTO and not self.satisficing and (self.remaining(_PROVE_SHARE) or 1) <= 0.001:
                # the proof's share went on grounding
                found = self.anytime(solver, task, max(t + 1, int(t * _JUMP + 0.5), target))
                if isinstance(found, PlanResult):
                    return found
                target = found
                continue
            if self.best is not None and (self.remaining() or 0) < spent:
                return self.timed_out(t)  # the next step would not be grounded in time: the quick plan
            t += 1
            step = "idle_step" if self.satisficing else "step"
            spent = self.clock()
            self.ground_step(solver, step, t)
            spent = self.clock() - spent
            solver.set_external(f"query({t - 1})", None)
            present = solver.grounded_atoms([a.format(t=t) for a in goal_atoms])
            missing = [g for g, ok in zip(goal, present, strict=True) if not ok]
            new_count = solver.grounded_count()
            new_growth, count = new_count - count, new_count
            if missing and new_growth == growth and _settled(solver, t):
                return self.result(
                    UNREACHABLE,
                    min(t, max_horizon),
                    f"goal atoms unreachable from this state under these rules: {', '.join(missing)}",
                    missing,
                )
            growth = new_growth
            if missing and t <= max_horizon:
                self.known = max(self.known, t)
            if t > max_horizon:
                if not missing:
                    break
                continue
            if missing or (t < target and t < max_horizon):
                continue
            solver.set_external(f"query({t})", True)
            proving = self.mode == AUTO and not self.satisficing
            outcome = self.solve(solver, 1, _PROVE_SHARE if proving else 1.0)
            if outcome.timed_out and proving:
                found = self.anytime(solver, task, max(t + 1, int(t * _JUMP + 0.5)))
                if isinstance(found, PlanResult):
                    return found
                target = found
                continue
            if outcome.timed_out:
                return self.timed_out(self.known)
            if outcome.satisfiable:
                if self.satisficing:
                    return self.improve(solver, outcome.models[0])
                return PlanResult(_actions(outcome.models[0]), t, time.perf_counter() - self.started)
            self.known = t
            self.proved(solver, t)
            target = max(t + 1, int(t * _JUMP + 0.5)) if self.satisficing else 0
            if self.best is not None:
                target = min(target, len(self.best.actions) - 1)
        if self.best is not None:
            return self.best
        return self.result(
            HORIZON, max_horizon, f"no plan within --max-horizon {max_horizon} steps; raise it"
        )

    def find_mutexes(self, solver) -> str:
        """The facts of the groups of fluents of which no state holds two (__mxg), from the pairs no number
        of steps makes true together. (The pairs first reachable at a later step only constrain the short
        horizons, which are quick to prove anyway: on household k2 m3 they cost 11 s of grounding.)"""
        found = _mutex_task(solver, self.tr, mutex.never, self.relevant, self.ground_task)
        groups = mutex.groups(found or ())
        lines = [f"__mxg({i},{f})." for i, group in enumerate(groups) for f in group]
        return "\n".join(lines + [f"__mxs({i})." for i in range(len(groups))]) + "\n" if lines else ""

    def lower_bound(self, solver, state, goal) -> int:
        """The first horizon worth solving: a step makes at most __gk goal atoms true, and LM-cut on the
        relaxed task of the relevant actions."""
        if not self.tr.bounded:
            return 0
        per_step = max(solver.grounded_numbers("__gk"), default=0)
        count = -(-len(set(goal) - set(state)) // per_step) if per_step else 0
        if not self.landmarks:
            return count
        solver.add(self.tr.landmark_part, "landmarks", origin="<planner bound>")
        solver.ground([("landmarks", [])], origin="<planner bound>")
        pre: dict[str, list[str]] = {a: [] for (a,) in solver.grounded_args("__rela", 1)}
        add: dict[str, list[str]] = {}
        for action, fluent in solver.grounded_args("__rpre", 2):
            pre[action].append(fluent)
        for action, fluent in solver.grounded_args("__radd", 2):
            if action in pre:
                add.setdefault(action, []).append(fluent)
        init = solver.grounded_at("holds", 2, 0)
        goals = [g for (g,) in solver.grounded_args("__goal", 1) if g not in init]
        return max(count, bounds.lm_cut(init, goals, pre, add) or 0)

    def anytime(self, solver, task: tuple, target: int) -> int | PlanResult:
        """Go on as the anytime search, the quick actions first: the horizon the search over all actions
        solves next (one below the quick plan, to prove it shortest), or the answer."""
        self.satisfice()
        if self.best is None and (first := self.forward_plan(task)) is not None:
            self.best, task = first, (*task[:3], min(task[3], len(first.actions) - 1), task[4])
        found = self.quick(solver, task, target) if task[3] > 0 else None
        if found is None:
            return target if self.best is None else len(self.best.actions) - 1
        if found.optimal or not found.found:
            return found
        self.best = found
        return len(found.actions) - 1

    def quick(self, full, task: tuple, start: int) -> PlanResult | None:
        """The anytime search over the quick actions only (read from `full`, the solver of all relevant
        actions), from horizon `start`, until the time limit; None when it has no plan up to the horizon
        limit. Its plans are shortest only next to a horizon proved."""
        if not (self.quick_first and self.tr.quick_base) or self.deadline is None:
            return None
        state, statics, goal, max_horizon, options = task
        solver = self.solver(state, statics, goal, options, self.quick_actions(full))
        goal_atoms = [f"holds({g},{{t}})" for g in goal]
        t, target = 0, start
        while t < max_horizon:
            if self.clock() >= self.deadline:
                return self.timed_out(self.known)
            t += 1
            self.ground_step(solver, "idle_step", t)
            solver.set_external(f"query({t - 1})", None)
            if not all(solver.grounded_atoms([a.format(t=t) for a in goal_atoms])):
                if _settled(solver, t):
                    return None
                continue
            if t < target and t < max_horizon:
                continue
            solver.set_external(f"query({t})", True)
            outcome = self.solve(solver, 1)
            if outcome.satisfiable:
                return self.improve(solver, outcome.models[0], proved=False)
            if outcome.timed_out:
                return self.timed_out(self.known)
            self.proved(solver, t)
            target = max(t + 1, int(t * _JUMP + 0.5))
        return None

    def forward_plan(self, task: tuple) -> PlanResult | None:
        """A first plan by greedy forward search (planning/forward.py) where the ground task is exact about
        effects, checked against the rules by a solve with its actions fixed; None otherwise."""
        from nesyc_cli import asp

        state, statics, goal, max_horizon, options = task
        if not self.tr.restore_part or self.main is None:
            return None
        ground = self.ground_task or _read_task(self.main, self.tr)
        found = forward.plan(ground, goal) if forward.exact(ground) else None
        if not found or len(found) > max_horizon:
            return None
        base = self.tr.plain_base + "".join(f"__srela({a}).\n" for a in sorted(set(found)))
        solver = asp.Solver(_solver_options(_SOLVER_OPTIONS, options), self.limits)
        step, check, left = self.tr.quick_step, self.tr.check, self.remaining()
        if not forward.holds(solver, base + _facts(state, statics, goal), step, check, found, left):
            return None
        return PlanResult(found, len(found), time.perf_counter() - self.started, optimal=False)

    def quick_actions(self, full) -> list[str]:
        """The quick actions of the task of `full`, a solver of all relevant actions."""
        full.add(self.tr.quick_base, "quick", origin="<planner quick>")
        full.ground([("quick", [])], origin="<planner quick>")
        quick = (a for (a,) in full.grounded_args("__srela", 1))
        return sorted(a for a in quick if self.relevant is None or a in self.relevant)

    def solver(self, state, statics, goal, options, quick: Sequence[str] | None = None):
        """A Solver with the encoding's parts added and the base grounded (with `quick`, the idle step
        over these actions only)."""
        from nesyc_cli import asp

        tr = self.tr
        heuristic = () if self.mode == OPTIMAL else ("--heuristic=Domain",)
        solver = asp.Solver(_solver_options((*_SOLVER_OPTIONS, *heuristic), options), self.limits)
        base = tr.base if quick is None else tr.plain_base + "".join(f"__srela({a}).\n" for a in quick)
        base += _facts(state, statics, goal)
        symmetric = _symmetry_facts(tr, state, statics, goal) if self.symmetry else ""
        base += symmetric
        solver.add(
            base, "base", origin="<planner base>", describe=_describer(base, tr.sources, "<planner base>")
        )
        solver.add(tr.check, "check", ["t"], origin="<planner check>")
        solver.ground([("base", []), ("check", [0])], origin="<planner base>")
        steps: tuple[tuple[str, str], ...] = (
            (("step", tr.step), ("idle_step", tr.idle_step))
            if quick is None
            else (("idle_step", tr.quick_step),)
        )
        if quick is None and self.restorers and tr.restore_part and self.worth_cutting(solver):
            self.ground_task = _read_task(solver, tr)
            self.relevant = _restored(solver, tr, self.ground_task)
        if quick is None and self.relevant is not None:  # candidates: the relevant actions of the cut
            steps = tuple((name, step.replace(":- __rela(", ":- __relb(")) for name, step in steps)
        for name, step in steps:
            solver.add(
                step,
                name,
                ["t"],
                origin="<planner step>",
                describe=_describer(step, tr.sources, "<planner step>"),
                lazy=True,
            )
        solver.add(_MUTEX, "mutex", ["t"], origin="<planner mutexes>", lazy=True)
        solver.add("\n".join(_NO_RETURN) + "\n", "no_return", ["t"], origin="<planner no return>", lazy=True)
        self.symmetry_part = bool(symmetric)
        if symmetric:
            solver.add(tr.first_use, "first_use", ["t"], origin="<planner symmetry>")
            if self.alike is None:
                classes = _classes(tuple(state), tuple(statics), tuple(goal), tr.pinned or frozenset())
                self.alike = _alike_facts(solver, classes, self.relevant)
            if self.alike:
                solver.add(self.alike, "alike_facts", origin="<planner symmetry>")
                solver.add(_ALIKE, "alike", ["t"], origin="<planner symmetry>")
                solver.ground([("alike_facts", [])], origin="<planner symmetry>")
        return solver

    def worth_cutting(self, solver) -> bool:
        """Whether the restorers' cut is worth finding: time is left and the task is not small."""
        if self.deadline is not None and self.clock() >= self.deadline:
            return False
        return solver.grounded_size("__rela", 1) >= _RESTORE_FROM

    def satisfice(self) -> None:
        """The steps grounded from here on may be idle, and goal atoms are tried true first (the anytime
        search)."""
        self.satisficing = True

    def improve(self, solver, first: Sequence[str], proved: bool = True) -> PlanResult:
        """Shorten the plan by optimization (one cost per action) until the time runs out; the plan is
        shortest when the optimization finished (over all actions: `proved`) or no shorter horizon has a
        plan."""
        outcome = self.solve(solver, 0)
        best = _actions(outcome.models[-1] if outcome.models else first)
        optimal = (proved and not outcome.timed_out) or len(best) == self.known + 1
        return PlanResult(best, len(best), time.perf_counter() - self.started, optimal=optimal)


def _alike_facts(solver, classes: list[list[str]], candidates: Iterable[str] | None) -> str:
    """The __alike and __swap facts of the state reduction of symmetry, over the fluents the relaxation
    reaches in `solver`'s base (every fluent a state may hold), for the neighbours in a class whose second
    a candidate action names (all when `candidates` is None); "" without the relaxation."""
    named = None if candidates is None else {c for a in candidates for c in _NAMES.findall(a)}
    neighbours = (p for names in classes for p in zip(names, names[1:], strict=False))
    pairs = [p for p in neighbours if named is None or p[1] in named]
    fluents = [f for (f,) in solver.grounded_args("__rh", 1)] if pairs else []
    if not fluents:
        return ""
    lines = [f"__alike({a},{b}).\n" for a, b in pairs]
    return "".join(lines + [f"__swap({a},{b},{f},{g}).\n" for a, b, f, g in symmetry.swaps(pairs, fluents)])


_NAMES = re.compile(r"[a-z][A-Za-z0-9_]*")


def _ground_task(solver, tr: Translation, restore: bool = False) -> None:
    """Ground the mutexes' task (and with `restore` the sure adds) in `solver`'s base, once."""
    for name, text in (("mutex_task", tr.mutex_part), ("restore_task", tr.restore_part if restore else "")):
        if text and not solver.grounded_part(name):
            solver.add(text, name, origin="<planner mutexes>")
            solver.ground([(name, [])], origin="<planner mutexes>")


def _read_task(solver, tr: Translation) -> restore.GroundTask:
    """The ground relaxed task of the relevant actions in `solver`'s base, with its sure adds."""
    _ground_task(solver, tr, restore=True)
    adds, deletes = (solver.grounded_args(name, 2) for name in ("__madd", "__mrdel"))
    unsure, undeleted = (set(solver.grounded_args(name, 2)) for name in ("__munsure", "__mundel"))
    needs = restore.by_action(solver.grounded_args("__rpre", 2))
    return restore.GroundTask(
        init=frozenset(solver.grounded_at("holds", 2, 0)),
        # a relevant action adds or deletes a fluent (and has __rpre facts only when relevant)
        actions=sorted({a for a, _ in adds} | {a for a, _ in deletes} | set(needs)),
        needs=needs,
        adds=restore.by_action(adds),
        sure_adds=restore.by_action(r for r in adds if r not in unsure),
        deletes=restore.by_action(deletes),
        sure_deletes=restore.by_action(r for r in deletes if r not in undeleted),
        needed_true=frozenset(f for (f,) in solver.grounded_args("__relp", 1)),
        needed_false=frozenset(f for (f,) in solver.grounded_args("__reln", 1)),
    )


def _restored(solver, tr: Translation, task: restore.GroundTask) -> set[str] | None:
    """The relevant actions when adds count only where they may restore (planning/restore.py), with
    that relevance grounded in `solver` (__relb); None when it cuts no action or does not apply."""
    found = restore.restorers(task)
    if found is None:
        return None
    solver.add(restore.facts(found) + tr.restored_base, "restored", origin="<planner restorers>")
    solver.ground([("restored", [])], origin="<planner restorers>")
    kept = {a for (a,) in solver.grounded_args("__relb", 1)}
    return kept if len(kept) < len(task.actions) else None


def _mutex_task(
    solver,
    tr: Translation,
    find: Callable,
    relevant: set[str] | None = None,
    task: restore.GroundTask | None = None,
):
    """`find` (planning/mutex.py: first_layers or never) on the ground relaxed task of the relevant actions
    in `solver`'s base (only those of `relevant`, when given: the states their plans reach; `task`, that
    task when read already); None when it is too big."""
    actions = [a for (a,) in solver.grounded_args("__rela", 1)] if task is None else task.actions
    actions = [a for a in actions if relevant is None or a in relevant]
    if mutex.too_big(len(actions), solver.grounded_size("__rh", 1)):
        return None
    if task is None:
        _ground_task(solver, tr)
        rows = [solver.grounded_args(n, 2, facts=n == "__mdel") for n in ("__rpre", "__madd", "__mdel")]
        maps: list[Mapping[str, Sequence[str]]] = [restore.by_action(r) for r in rows]
    else:
        maps = [task.needs, task.adds, task.sure_deletes]
    pre, add, sure = ({a: list(m.get(a, ())) for a in actions} for m in maps)
    return find(solver.grounded_at("holds", 2, 0), pre, add, sure)


def restored_actions(program, state, statics, goal) -> tuple[set[str], set[str] | None]:
    """(the relevant actions, those the restorers' cut keeps or None when it keeps all or does not
    apply), as the planner finds them for this task."""
    from nesyc_cli import asp

    tr = translate(program)
    solver = asp.Solver(_SOLVER_OPTIONS)
    solver.add(tr.base + _facts(state, statics, goal), "base", origin="<planner base>")
    solver.ground([("base", [])], origin="<planner base>")
    relevant = {a for (a,) in solver.grounded_args("__rela", 1)}
    return relevant, _restored(solver, tr, _read_task(solver, tr)) if tr.restore_part else None


def mutex_layers(program, state, statics, goal) -> dict[tuple[str, str], int] | None:
    """The first step at which each pair of fluents may hold together (mutex.NEVER: no step), as the
    planner finds them for this task; None when the rules are not STRIPS-like or the task too big."""
    from nesyc_cli import asp

    tr = translate(program)
    if not tr.mutex_part:
        return None
    solver = asp.Solver(_SOLVER_OPTIONS)
    solver.add(tr.base + _facts(state, statics, goal), "base", origin="<planner base>")
    solver.ground([("base", [])], origin="<planner base>")
    return _mutex_task(solver, tr, mutex.first_layers)


def _describer(text: str, sources: dict[str, tuple[str, str]], origin: str):
    """(FILE:LINE, rule) of the rule behind a line of the encoding, for limit messages."""
    lines = text.splitlines()

    def describe(line: int) -> tuple[str, str]:
        statement = lines[line - 1].strip() if 0 < line <= len(lines) else "?"
        return sources.get(statement) or (f"{origin}:{line}", statement)

    return describe


def _consistent(
    tr: Translation, state: Sequence[str], statics: Sequence[str], options: Sequence[str]
) -> bool:
    from nesyc_cli import asp

    solver = asp.Solver(_solver_options(_SOLVER_OPTIONS, options))
    solver.add(tr.base + _facts(state, statics, ()), "base", origin="<planner base>")
    solver.ground([("base", [])], origin="<planner base>")
    return bool(solver.solve(models=1).satisfiable)


def _solver_options(own: Sequence[str], options: Sequence[str]) -> list[str]:
    """The planner's clingo options, then the caller's, which replace the planner's of the same name."""
    names = {o.split("=")[0] for o in options}
    return [o for o in own if o.split("=")[0] not in names] + list(options)


def _settled(solver, t: int) -> bool:
    """Whether step t grounded the same atoms as step t-1, so no later step can reach more."""

    if t < 2:
        return False
    for name, positive in (("holds", True), ("holds", False)):
        if solver.grounded_at(name, 2, t, positive) != solver.grounded_at(name, 2, t - 1, positive):
            return False
    return solver.grounded_at("action", 2, t - 1) == solver.grounded_at("action", 2, t - 2)


def _actions(model: Sequence[str]) -> list[str]:
    steps = []
    for text in model:
        term = parse_atom(text)
        if term.name == "action" and len(term.args) == 2 and isinstance(term.args[1], int):
            steps.append((term.args[1], str(term.args[0])))
    return [a for _, a in sorted(steps)]


# ---------------------------------------------------------------- reading state and goal

_OPEN, _CLOSE = "(", ")"


def split_atoms(text: str, source: str) -> list[tuple[int, str]]:
    """Atoms of a facts text, as (line, atom): separated by '.', ',', ';' or newlines outside brackets.

    `%` starts a comment to the end of the line. Quoted strings are kept whole.
    """
    out: list[tuple[int, str]] = []
    current: list[str] = []
    depth, line, start_line, quoted, i = 0, 1, 1, False, 0

    def flush() -> None:
        item = "".join(current).strip()
        if item:
            out.append((start_line, item))
        current.clear()

    while i < len(text):
        ch = text[i]
        if quoted:
            current.append(ch)
            if ch == "\\" and i + 1 < len(text):
                current.append(text[i + 1])
                i += 1
            elif ch == '"':
                quoted = False
        elif ch == '"':
            quoted = True
            current.append(ch)
        elif ch == "%":
            while i < len(text) and text[i] != "\n":
                i += 1
            continue
        elif ch == "\n":
            if depth:
                raise InputError("unbalanced parentheses; write one atom per line", source, start_line)
            flush()
            line += 1
        elif ch in _OPEN:
            depth += 1
            current.append(ch)
        elif ch in _CLOSE:
            depth -= 1
            if depth < 0:
                raise InputError("unbalanced parentheses", source, line)
            current.append(ch)
        elif depth == 0 and ch in ".,;":
            flush()
        else:
            if not current:  # the line cannot change inside an item, so its first character dates it
                start_line = line
            current.append(ch)
        i += 1
    if depth:
        raise InputError("unbalanced parentheses", source, start_line)
    flush()
    return out


def _unwrap_holds(term: Term, source: str, line: int, state: bool) -> tuple[Term, bool]:
    """(fluent, explicit) for holds(F,N); explicit is False for a plain atom."""
    if term.name == "holds" and len(term.args) == 2 and isinstance(term.args[0], Term):
        if state and term.args[1] != 0:
            raise InputError(f"state facts are at time 0, got {term}", source, line)
        if not isinstance(term.args[1], int):
            raise InputError(f"time must be a number in {term}", source, line)
        return term.args[0], True
    return term, False


def _checked(text: str, source: str, line: int) -> Term:
    try:
        term = parse_atom(text)
    except TermSyntaxError as exc:
        raise InputError(str(exc), source, line) from None
    if any(isinstance(c, Term) and c.is_variable for c in constants(term)):
        raise InputError(f"atom {text!r} is not ground; use constants only", source, line)
    return term


@dataclass
class PlanningTask:
    state: list[str]
    statics: list[str]
    goal: list[str] | None = None
    instruction: str | None = None


def read_facts(text: str, source: str, fluents: Iterable[tuple[str, int]]) -> PlanningTask:
    """A facts text: `holds(F,0).` is fluent F; any other atom is a fluent when the rules use its
    predicate inside holds/2, and a static otherwise."""
    fluents = set(fluents)
    state, statics = set(), set()
    for line, item in split_atoms(text, source):
        term = _checked(item, source, line)
        fluent, explicit = _unwrap_holds(term, source, line, state=True)
        if explicit or fluent.signature in fluents:
            state.add(str(fluent))
        else:
            statics.add(str(fluent))
    return PlanningTask(sorted(state), sorted(statics))


def read_goal(text: str, source: str) -> list[str]:
    """Goal atoms from text: `at(a,b), clear(c)`, one a line, or `holds(F,T).` facts."""
    goal = set()
    for line, item in split_atoms(text, source):
        fluent, _ = _unwrap_holds(_checked(item, source, line), source, line, state=False)
        goal.add(str(fluent))
    return sorted(goal)


def read_state(
    text: str, source: str, fluents: Iterable[tuple[str, int]], line: int | None = None, start: bool = True
) -> PlanningTask:
    """A state from a facts text or a JSONL line (an example line or an experience line).

    Example lines give `state`, `statics` and, when present, `goal`. Experience lines give the first step's
    `state` (with `start`) or the last step's `next_state` (without), the union of the steps' `statics`, and
    the episode's `goal` and `instruction`.
    """
    from nesyc_cli.formats import records

    if not text.lstrip().startswith("{"):
        if line is not None:
            raise UsageError("--line applies to a JSONL state file only")
        return read_facts(text, source, fluents)
    rows = list(records.iter_json_lines(text, source))
    if line is None:
        if len(rows) > 1:
            raise UsageError(f"{source} has {len(rows)} lines; choose one with --line N")
        number, obj = rows[0]
    else:
        chosen = [r for r in rows if r[0] == line]
        if not chosen:
            raise UsageError(f"{source} has no JSON object on line {line}")
        number, obj = chosen[0]
    if "trajectory" in obj:
        episode = records.episode_from_json(obj, source, number)
        steps = episode.trajectory
        if not steps:
            raise InputError("the episode has no steps, so no state", source, number)
        step = steps[0] if start else steps[-1]
        atoms = step.state if start else step.next_state
        if atoms is None:
            key = "state" if start else "next_state"
            index = 0 if start else len(steps) - 1
            raise InputError(
                f'trajectory step {index} has no "{key}"; add structured states with nesyc parse',
                source,
                number,
            )
        statics = sorted({s for st in steps for s in st.statics or ()})
        return PlanningTask(sorted(set(atoms)), statics, episode.goal, episode.instruction or None)
    fields = records.Fields(obj, source, number)
    if "state" not in obj:
        raise InputError(
            'expected a "state" field (an example line) or a "trajectory" (an experience line)',
            source,
            number,
        )
    instruction = fields.get("instruction", str, required=False)
    return PlanningTask(
        sorted(set(fields.atoms("state") or ())),
        sorted(set(fields.atoms("statics", required=False) or ())),
        fields.atoms("goal", required=False),
        instruction,
    )
