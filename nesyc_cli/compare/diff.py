"""A readable diff of two rule programs: rules added, removed and changed, with their provenance."""

from __future__ import annotations

from dataclasses import dataclass

from nesyc_cli import asp
from nesyc_cli.logic import rules


@dataclass
class RuleChange:
    kind: str  # added, removed, changed
    old: asp.Rule | None
    new: asp.Rule | None

    @property
    def rule(self) -> asp.Rule:
        """The new rule, or the old one where it was removed."""
        rule = self.new or self.old
        assert rule is not None
        return rule


def _body(rule: asp.Rule) -> set[str]:
    """The body's literals, printed; a rule outside the plain subset counts as one literal."""
    try:
        return {str(literal) for literal in rules.parse_rule(rule.text).body}
    except rules.RuleSyntaxError:
        return {rules.canonical(rule.text)}


def _same(a: asp.Rule, b: asp.Rule) -> bool:
    return rules.canonical(a.text) == rules.canonical(b.text)


def diff(old: asp.Program, new: asp.Program) -> list[RuleChange]:
    olds = [r for r in old.rules if r.kind != asp.BACKGROUND]
    news = [r for r in new.rules if r.kind != asp.BACKGROUND]
    removed = [r for r in olds if not any(_same(r, n) for n in news)]
    added = [r for r in news if not any(_same(r, o) for o in olds)]
    changes: list[RuleChange] = []
    for rule in list(removed):
        partner = _closest(rule, added)
        if partner is not None:
            changes.append(RuleChange("changed", rule, partner))
            removed.remove(rule)
            added.remove(partner)
    changes += [RuleChange("removed", r, None) for r in removed] + [
        RuleChange("added", None, r) for r in added
    ]
    return sorted(changes, key=lambda c: c.rule.sort_key)


def _closest(rule: asp.Rule, pool: list[asp.Rule]) -> asp.Rule | None:
    best, best_score = None, 0.5
    for other in pool:
        if (other.action, other.kind, other.fluent) != (rule.action, rule.kind, rule.fluent):
            continue
        a, b = _body(rule), _body(other)
        score = len(a & b) / len(a | b) if a | b else 1.0
        if score >= best_score:
            best, best_score = other, score
    return best


def render(changes: list[RuleChange]) -> str:
    if not changes:
        return "no rule changed\n"
    lines = []
    for change in changes:
        if change.old is not None:
            lines.append(f"- {change.old.text}  {change.old.comment}".rstrip())
        if change.new is not None:
            lines.append(f"+ {change.new.text}  {change.new.comment}".rstrip())
    counts = {k: sum(c.kind == k for c in changes) for k in ("added", "removed", "changed")}
    lines.append(f"{counts['added']} added, {counts['removed']} removed, {counts['changed']} changed")
    return "\n".join(lines) + "\n"
