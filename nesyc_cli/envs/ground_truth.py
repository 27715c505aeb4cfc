"""The true preconditions and effects of an environment as clingo rules, in DESIGN.md's conventions.

    :- action(pick_up(O,R),T), not holds(at(O,R),T).        precondition over a fluent
    :- action(open(R),T), not openable(R).                  precondition over a static
    holds(holding(O),T+1) :- action(pick_up(O,R),T).        add effect
    -holds(at(O,R),T+1) :- action(pick_up(O,R),T).          delete effect

PDDL types become statics (`item(mug_1)`, renamed by env.yaml's type_statics), so typing is a
precondition too. Conditional and `forall` effects keep their conditions in the body.
"""

from __future__ import annotations

from collections.abc import Sequence

from nesyc_cli.envs.pddl_engine import ROOT_TYPE, Domain, Effect, Lit

KIND_ORDER = {"precondition": 0, "add": 1, "delete": 2}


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
        names = _variables([v for v, _ in schema.params])
        head = _term(name, [names[v] for v, _ in schema.params])
        trigger = f"action({head},T)"
        for var, type_name in schema.params:
            if type_name != ROOT_TYPE:
                rules.append(
                    (name, 0, f":- {trigger}, not {type_names.get(type_name, type_name)}({names[var]}).")
                )
        for lit in schema.pre:
            rules.append((name, 0, f":- {trigger}, {_negated(lit, names, fluents)}."))
        for effect in schema.effects:
            rules.append(_effect_rule(name, trigger, effect, names, fluents, type_names))
    body = [f"{text}" for _, _, text in sorted(set(rules), key=lambda r: (r[0], r[1], r[2]))]
    lines = list(header) + ([""] if header else []) + body
    return "\n".join(lines) + "\n"


def _variables(params: list[str], taken: set[str] | None = None) -> dict[str, str]:
    out, used = {}, set(taken or ())
    for var in params:
        base = "".join(ch for ch in var.lstrip("?").upper() if ch.isalnum() or ch == "_") or "V"
        if not base[0].isalpha():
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


def _effect_rule(
    action: str,
    trigger: str,
    effect: Effect,
    names: dict[str, str],
    fluents: set[str],
    type_names: dict[str, str],
) -> tuple[str, int, str]:
    local = dict(names)
    local.update(_variables([v for v, _ in effect.forall], set(names.values())))
    body = [trigger]
    body += [f"{type_names.get(t, t)}({local[v]})" for v, t in effect.forall if t != ROOT_TYPE]
    body += [_holds(c, local, fluents) for c in effect.when]
    atom = _atom(effect.lit, local)
    if effect.lit.positive:
        return action, KIND_ORDER["add"], f"holds({atom},T+1) :- {', '.join(body)}."
    return action, KIND_ORDER["delete"], f"-holds({atom},T+1) :- {', '.join(body)}."
