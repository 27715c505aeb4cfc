"""Expert knowledge for the baselines that the paper gives it to: the env's expert rules, said in natural
language for AutoGen's grounding agent and as skill functions with assertions for ProgPrompt.

Both are read off the rules as data (preconditions and effects per action), so they say what the rules
say for any env, with the env's own command phrasing from its action templates."""

from __future__ import annotations

from dataclasses import dataclass, field

from nesyc_cli.logic.rules import Literal, parse_rule
from nesyc_cli.logic.terms import Term
from nesyc_cli.templates import TemplateSet


@dataclass
class Skill:
    """One action of the expert rules: what must and must not hold before it, what it makes true and false."""

    action: str  # the lifted atom, e.g. pick_up(O,R)
    command: str  # its command form, e.g. "take O from R"
    requires: list[str] = field(default_factory=list)
    forbids: list[str] = field(default_factory=list)
    adds: list[str] = field(default_factory=list)
    deletes: list[str] = field(default_factory=list)


def _inner(literal: Literal) -> str:
    if literal.is_comparison:
        return str(Literal(literal.atom))
    fluent = literal.fluent
    return str(fluent if fluent is not None else literal.atom)


def _conditions(literals: tuple[Literal, ...]) -> str:
    return ", ".join(("not " if lit.negated else "") + _inner(lit) for lit in literals)


def skills(rules_text: str, templates: TemplateSet) -> list[Skill]:
    """The skills of a rule file, in the order their actions first appear."""
    out: dict[str, Skill] = {}
    for line in rules_text.splitlines():
        line = line.strip()
        if not line or line.startswith("%"):
            continue
        rule = parse_rule(line)
        action = rule.action
        if action is None:
            continue
        key = str(action)
        skill = out.setdefault(key, Skill(key, _command(action, templates)))
        conditions = rule.conditions
        if rule.head is None:
            _precondition(skill, conditions)
            continue
        head = rule.head.atom.args[0] if rule.deletes else rule.head.atom
        fluent = Literal(head).fluent
        effect = str(fluent if fluent is not None else head)
        if conditions:
            effect += f" if {_conditions(conditions)}"
        (skill.deletes if rule.deletes else skill.adds).append(effect)
    return list(out.values())


def _precondition(skill: Skill, conditions: tuple[Literal, ...]) -> None:
    """A constraint forbids the action where its conditions hold: one condition is a requirement (or a
    prohibition when it is positive), several are a combination that must not hold together."""
    if len(conditions) == 1:
        (only,) = conditions
        if only.is_comparison:
            skill.forbids.append(str(only))
        elif only.negated:
            skill.requires.append(_inner(only))
        else:
            skill.forbids.append(_inner(only))
        return
    skill.forbids.append(f"({_conditions(conditions)})")


def _command(action: Term, templates: TemplateSet) -> str:
    """The command form, its arguments shown as the rule's variables: `take O from R`."""
    placeholders = {f"zqx{chr(97 + i)}": str(a) for i, a in enumerate(action.args)}
    ground = Term(action.name, tuple(Term(p) for p in placeholders))
    text = templates.render_action(str(ground))
    if not text:
        return str(action)
    for placeholder, variable in placeholders.items():
        text = text.replace(placeholder, variable)
    return text


def natural_language(items: list[Skill]) -> str:
    """For AutoGen's grounding agent: a paragraph per action."""
    out = []
    for s in items:
        parts = [f"- `{s.command}` ({s.action})"]
        if s.requires:
            parts.append(f"needs {'; '.join(s.requires)}")
        if s.forbids:
            parts.append(f"is impossible when {'; or '.join(s.forbids)}")
        if s.adds:
            parts.append(f"makes true {'; '.join(s.adds)}")
        if s.deletes:
            parts.append(f"makes false {'; '.join(s.deletes)}")
        out.append(": ".join(parts[:1]) + (": " + ", ".join(parts[1:]) if parts[1:] else "") + ".")
    return "\n".join(out)


def program(items: list[Skill]) -> str:
    """For ProgPrompt: each action as a skill function whose assertions are its preconditions."""
    out = []
    for s in items:
        out.append(f"def {s.action}:  # {s.command}")
        out += [f"    assert({r})" for r in s.requires]
        out += [f"    assert(not {f})" for f in s.forbids]
        out += [f"    # then {a}" for a in s.adds] + [f"    # then not {d}" for d in s.deletes]
    return "\n".join(out)
