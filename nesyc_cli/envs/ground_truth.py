"""The true preconditions and effects of an environment as clingo rules, in DESIGN.md's conventions.

    :- action(pick_up(O,R),T), not holds(at(O,R),T).        precondition over a fluent
    :- action(open(R),T), not openable(R).                  precondition over a static
    holds(holding(O),T+1) :- action(pick_up(O,R),T).        add effect
    -holds(at(O,R),T+1) :- action(pick_up(O,R),T).          delete effect

PDDL types become statics (`item(mug_1)`, renamed by env.yaml's type_statics), so typing is a
precondition too. Conditional and `forall` effects keep their conditions in the body.

PDDL applies an action's deletes before its adds, so an atom that the action both deletes and adds
stays true (`move(rooma,rooma)`). A delete rule therefore fires only when no add of the same action
makes the same atom: one rule per way the two can differ (an argument, a condition of the add).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence, Set

from nesyc_cli.asp.program import EXAMPLE_VAR
from nesyc_cli.envs.pddl_engine import ROOT_TYPE, Domain, Effect, Lit, Schema
from nesyc_cli.errors import EnvError

KIND_ORDER = {"precondition": 0, "add": 1, "delete": 2}
# variable names the rules and their evaluation use themselves: time, and the example in batch scoring;
# the planner's own variables all start with RESERVED_PREFIX
RESERVED_VARIABLES = frozenset({"T", EXAMPLE_VAR})
RESERVED_PREFIX = "NESYC_"


def expert_rules(name: str, setting: str = "static", seed: int | None = None) -> str:
    """Rule text for env `name`; for the high setting, the precondition shift drawn for `seed`.

    The tabletop has no PDDL domain (physics decides); its expert rules for the original objects ship
    as rules/tabletop.lp."""
    from nesyc_cli.envs import make_env

    if name == "tabletop":
        from nesyc_cli.data import data_path

        return data_path("rules", "tabletop.lp").read_text(encoding="utf-8")

    env = make_env(name, setting, seed=seed, replan=False).unwrapped
    _, info = env.reset(seed=seed)
    header = [f"% ground truth of {name} ({setting} setting, seed {seed})"]
    for shift in (p["detail"] for p in info["perturbations"] if p["kind"] == "precondition_shift"):
        header.append(f"% hidden rule shift: {shift['shift']}: {shift['description']}")
    return domain_rules(
        env.task.domain, env.world.agent_actions, env.world.config.get("type_statics") or {}, header
    )


def domain_rules(
    domain: Domain, actions: list[str], type_names: dict[str, str], header: Sequence[str] = ()
) -> str:
    fluents = domain.fluent_predicates()
    rules: list[tuple[str, int, str]] = []
    for name in sorted(actions):
        schema = domain.schemas[name]
        names = _variables([v for v, _ in schema.params], RESERVED_VARIABLES)
        head = _term(name, [names[v] for v, _ in schema.params])
        trigger = f"action({head},T)"
        typing = [(names[v], type_names.get(t, t)) for v, t in schema.params if t != ROOT_TYPE]
        for var, type_static in typing:
            rules.append((name, 0, f":- {trigger}, not {type_static}({var})."))
        for lit in schema.pre:
            rules.append((name, 0, f":- {trigger}, {_negated(lit, names, fluents)}."))
        known = {f"{t}({v})" for v, t in typing} | {_holds(lit, names, fluents) for lit in schema.pre}
        for effect in schema.effects:
            rules += _effect_rules(schema, trigger, effect, names, fluents, type_names, known)
    body = [f"{text}" for _, _, text in sorted(set(rules), key=lambda r: (r[0], r[1], r[2]))]
    lines = list(header) + ([""] if header else []) + body
    return "\n".join(lines) + "\n"


def _variables(params: list[str], taken: Set[str] = frozenset()) -> dict[str, str]:
    out, used = {}, set(taken)
    for var in params:
        base = "".join(ch for ch in var.lstrip("?").upper() if ch.isalnum() or ch == "_") or "V"
        if not base[0].isalpha() or base.startswith(RESERVED_PREFIX):
            base = "V" + base
        name, n = base, 1
        while name in used:
            n += 1
            name = f"{base}{n}"
        used.add(name)
        out[var] = name
    return out


def _term(pred: str, args: list[str]) -> str:
    return f"{pred}({','.join(args)})" if args else pred


def _atom(lit: Lit, names: dict[str, str]) -> str:
    return _term(lit.pred, [names.get(a, a) for a in lit.args])


def _holds(lit: Lit, names: dict[str, str], fluents: set[str], time: str = "T") -> str:
    """The body literal that is true when `lit` holds."""
    if lit.pred == "=":
        a, b = (names.get(x, x) for x in lit.args)
        return f"{a} = {b}" if lit.positive else f"{a} != {b}"
    atom = _atom(lit, names)
    text = f"holds({atom},{time})" if lit.pred in fluents else atom
    return text if lit.positive else f"not {text}"


def _negated(lit: Lit, names: dict[str, str], fluents: set[str]) -> str:
    """The body literal that is true when precondition `lit` is violated."""
    return _holds(Lit(lit.pred, lit.args, not lit.positive), names, fluents)


def _effect_rules(
    schema: Schema,
    trigger: str,
    effect: Effect,
    names: dict[str, str],
    fluents: set[str],
    type_names: dict[str, str],
    known: set[str],
) -> list[tuple[str, int, str]]:
    local = dict(names)
    local.update(_variables([v for v, _ in effect.forall], set(names.values()) | RESERVED_VARIABLES))
    body = [trigger]
    body += [f"{type_names.get(t, t)}({local[v]})" for v, t in effect.forall if t != ROOT_TYPE]
    body += [_holds(c, local, fluents) for c in effect.when]
    atom = _atom(effect.lit, local)
    if effect.lit.positive:
        return [(schema.name, KIND_ORDER["add"], f"holds({atom},T+1) :- {', '.join(body)}.")]
    guards = _add_guards(schema, effect, local, fluents, type_names, known | set(body))
    return [
        (schema.name, KIND_ORDER["delete"], f"-holds({atom},T+1) :- {', '.join(body + guard)}.")
        for guard in guards
    ]


def _add_guards(
    schema: Schema,
    delete: Effect,
    local: dict[str, str],
    fluents: set[str],
    type_names: dict[str, str],
    known: set[str],
) -> list[list[str]]:
    """The conjunctions, one per rule, under which no add effect of `schema` makes the atom that `delete`
    deletes; `[[]]` when no add can, `[]` when one always does. `known` holds whenever the delete fires."""
    per_add = []
    for add in schema.effects:
        if not add.lit.positive or (add.lit.pred, len(add.lit.args)) != (
            delete.lit.pred,
            len(delete.lit.args),
        ):
            continue
        ways = _ways_to_differ(schema, add, delete, local, fluents, type_names)
        if (
            ways is None
            or any(_variants(w) & known for w in ways)
            or _known_apart(add, delete, local, fluents, known)
        ):
            continue
        ways = [w for w in ways if not (_complements(w) & known)]
        if not ways:
            return []
        per_add.append(ways)
    return [list(combination) for combination in itertools.product(*per_add)]


def _ways_to_differ(
    schema: Schema,
    add: Effect,
    delete: Effect,
    local: dict[str, str],
    fluents: set[str],
    type_names: dict[str, str],
) -> list[str] | None:
    """Body literals each of which keeps `add` from making the deleted atom; None when it never can."""
    bound = {v: t for v, t in add.forall}
    mapping = {k: v for k, v in local.items() if k not in bound}
    ways = []
    for add_arg, delete_arg in zip(add.lit.args, delete.lit.args, strict=True):
        theirs = local.get(delete_arg, delete_arg)
        if add_arg in bound and add_arg not in mapping:
            mapping[add_arg] = theirs
            continue
        ours = mapping.get(add_arg, add_arg)
        if ours == theirs:
            continue
        if not (ours[0].isupper() or theirs[0].isupper()):
            return None  # two different constants
        ways.append(f"{theirs} != {ours}")
    unbound = [v for v in bound if v not in mapping]
    if unbound:
        raise EnvError(
            f"action {schema.name}: a conditional add over {', '.join(unbound)} may undo a delete of "
            f"{delete.lit.pred}; such domains cannot be exported as rules"
        )
    ways += [f"not {type_names.get(t, t)}({mapping[v]})" for v, t in add.forall if t != ROOT_TYPE]
    ways += [_holds(Lit(c.pred, c.args, not c.positive), mapping, fluents) for c in add.when]
    return ways


def _known_apart(
    add: Effect, delete: Effect, local: dict[str, str], fluents: set[str], known: set[str]
) -> bool:
    """Whether the deleted atom is known to hold and the added one known not to (or the reverse)."""
    if add.forall:
        return False
    deleted = Lit(delete.lit.pred, delete.lit.args)
    added = Lit(add.lit.pred, add.lit.args)
    return any(
        {
            _holds(Lit(deleted.pred, deleted.args, sign), local, fluents),
            _holds(Lit(added.pred, added.args, not sign), local, fluents),
        }
        <= known
        for sign in (True, False)
    )


def _variants(literal: str) -> set[str]:
    """The literal and, for an inequality, its mirror image."""
    if " != " in literal:
        a, b = literal.split(" != ")
        return {literal, f"{b} != {a}"}
    return {literal}


def _complements(literal: str) -> set[str]:
    if " != " in literal:
        a, b = literal.split(" != ")
        return {f"{a} = {b}", f"{b} = {a}"}
    return {literal[4:]} if literal.startswith("not ") else {f"not {literal}"}
