"""Observation text from state changes, written with the same templates the parser reads.

The `render` section of a templates.yaml says which observation templates may describe a state:

    render:
      articles: true                     # "a mug 1, an apple 2" in lists
      describe: ["...", "..."]           # templates for the scene and for unexplained changes, by priority
      conditions: {"In the {r}, you see {items}.": ["container({r})"]}   # statics a template needs
      outcomes:                          # what the agent sees after an action or an event, by schema name
        go_to: {say: "You arrive at the {r}.", also: ["The {r} is closed."]}

`say` is filled from the action's parameters (slot = PDDL parameter name); each `also` entry (a pattern
or a list of alternatives, the first that fits wins) is added when it restates the new state exactly.
An alternative may rename slots to parameters: `{pattern: "On the {s}, there is {xs}.", bind: {s: x}}`.
Whatever change is still unexplained is described with `describe` templates, chosen greedily so that
each sentence moves the parsed state towards the true one and never away from it. So parsing the text
always rebuilds the true facts, and a change no template can express is an error, never silent.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from nesyc_cli.errors import EnvError
from nesyc_cli.logic.terms import Term, parse_atom, unify
from nesyc_cli.templates import SLOT, Template, TemplateSet, to_display

_MARK = "SLOT__"


def _lift(pattern: str) -> Term:
    return parse_atom(SLOT.sub(lambda m: _MARK + m.group(1), pattern))


def _slot(arg) -> str | None:
    return arg.name[len(_MARK) :] if isinstance(arg, Term) and arg.name.startswith(_MARK) else None


def _slot_binding(pattern: Term, atom: Term, binding: dict, extend: bool = True) -> dict | None:
    """`binding` (slot -> its values) extended by what `terms.unify` matches in `atom`, or None; with
    `extend` False every slot must be bound already."""
    found: dict[str, str] = {}
    if not unify(pattern, atom, found):
        return None
    out = dict(binding)
    for variable, value in found.items():
        slot = _slot(Term(variable))
        if slot is None:
            continue  # not a slot: a variable the template wrote, which matches anything
        known = out.get(slot)
        if known is None and extend:
            out[slot] = [value]
        elif known is None or value not in known:
            return None
    return out


def _ground(pattern: Term, binding: dict[str, list[str]]) -> list[str]:
    combos: list[list[str]] = [[]]
    for arg in pattern.args:
        slot = _slot(arg)
        values = binding.get(slot, []) if slot is not None else [str(arg)]
        combos = [c + [v] for c in combos for v in values]
    return [f"{pattern.name}({','.join(c)})" if pattern.args else pattern.name for c in combos]


@dataclass
class Compiled:
    template: Template
    add: list[Term]
    remove: list[Term]
    static: list[Term]
    needs: list[Term]

    @property
    def slots(self) -> list[str]:
        return list(dict.fromkeys(self.template.slots))

    def apply(self, state: set[str], statics: set[str], binding) -> tuple[set[str], set[str]]:
        state = set(state)
        for pattern in self.remove:
            if any(isinstance(a, Term) and a.name == "_" for a in pattern.args):
                for atom in [
                    a
                    for a in state
                    if _slot_binding(pattern, parse_atom(a), binding, extend=False) is not None
                ]:
                    state.discard(atom)
            else:
                state.difference_update(_ground(pattern, binding))
        for pattern in self.add:
            state.update(_ground(pattern, binding))
        return state, statics | {a for p in self.static for a in _ground(p, binding)}

    def text(self, binding, articles: bool) -> str:
        def fill(m: re.Match) -> str:
            values = binding[m.group(1)]
            if m.group(1) in self.template.lists:
                return _join([_with_article(v, articles) for v in values])
            return to_display(values[0])

        return SLOT.sub(fill, self.template.pattern)


def _with_article(constant: str, articles: bool) -> str:
    text = to_display(constant)
    if not articles:
        return text
    return ("an " if text[:1] in "aeiou" else "a ") + text


def _join(items: list[str]) -> str:
    if len(items) <= 2:
        return " and ".join(items)
    return ", ".join(items[:-1]) + ", and " + items[-1]


class Renderer:
    """Writes observations for one template set; `render` is the templates.yaml `render` section."""

    def __init__(self, templates: TemplateSet, render: dict):
        self.templates = templates
        self.articles = bool(render.get("articles", True))
        by_pattern = {t.pattern: t for t in templates.observations}
        conditions = render.get("conditions") or {}

        def compiled(pattern: str) -> Compiled:
            if pattern not in by_pattern:
                raise EnvError(
                    f"{templates.source}: render names {pattern!r}, which is no observation template"
                )
            t = by_pattern[pattern]
            return Compiled(
                t,
                [_lift(p) for p in t.add],
                [_lift(p) for p in t.remove],
                [_lift(p) for p in t.static],
                [_lift(p) for p in conditions.get(pattern, [])],
            )

        self.describe = [compiled(p) for p in render.get("describe") or []]

        def alternative(entry) -> tuple[Compiled, dict[str, str]]:
            if isinstance(entry, str):
                return compiled(entry), {}
            return compiled(entry["pattern"]), dict(entry.get("bind") or {})

        self.outcomes: dict[str, tuple[Compiled | None, list]] = {}
        for name, spec in (render.get("outcomes") or {}).items():
            spec = {"say": spec} if isinstance(spec, str) else spec
            say = compiled(spec["say"]) if spec.get("say") else None
            also = [
                [alternative(e) for e in (a if isinstance(a, list) else [a])] for a in spec.get("also", [])
            ]
            self.outcomes[name] = (say, also)
        self._rank = self._predicate_rank()

    def _predicate_rank(self) -> dict[tuple[str, str], int]:
        rank: dict[tuple[str, str], int] = {}
        for i, c in enumerate(self.describe):
            for role, patterns in (("add", c.add), ("static", c.static), ("del", c.remove)):
                for p in patterns:
                    rank.setdefault((role, p.name), i)
        return rank

    # ---------------------------------------------------------------- outcomes

    def outcome(
        self, name: str, params: dict[str, str], state: set[str], statics: set[str], after: set[str]
    ) -> tuple[list[str], set[str]]:
        """Sentences for an action or event of schema `name` (bound to `params`) and the parsed state."""
        say, also = self.outcomes.get(name, (None, []))
        sentences: list[str] = []
        if say is not None:
            binding = {k: [v] for k, v in params.items()}
            missing = [s for s in say.slots if s not in binding]
            if missing:
                raise EnvError(f"outcome {say.template.pattern!r} of {name} uses unknown slots {missing}")
            sentences.append(say.text(binding, self.articles))
            state, _ = say.apply(state, statics, binding)
        for alternatives in also:
            for c, bind in alternatives:
                names = {
                    slot: params[bind.get(slot, slot)] for slot in c.slots if bind.get(slot, slot) in params
                }
                binding = self._restating(c, names, after, statics)
                if binding is not None:
                    sentences.append(c.text(binding, self.articles))
                    state, _ = c.apply(state, statics, binding)
                    break
        return sentences, state

    def _restating(self, c: Compiled, params, state: set[str], statics: set[str]):
        binding = {k: [v] for k, v in params.items() if k in c.slots}
        for slot in c.slots:
            if slot in binding:
                continue
            if slot not in c.template.lists:
                return None
            values = self._list_values(c, slot, binding, state, statics)
            if not values:
                return None
            binding[slot] = values
        if not self._conditions(c, binding, statics):
            return None
        new_state, new_statics = c.apply(state, statics, binding)
        return binding if new_state == state and new_statics <= statics else None

    @staticmethod
    def _conditions(c: Compiled, binding, statics: set[str]) -> bool:
        return all(a in statics for p in c.needs for a in _ground(p, binding))

    @staticmethod
    def _list_values(c: Compiled, slot: str, binding, state: set[str], statics: set[str]) -> list[str]:
        values = None
        for pattern in c.add + c.static:
            if slot not in {_slot(a) for a in pattern.args}:
                continue
            pool = state if pattern in c.add else statics
            found = set()
            for atom in pool:
                b = _slot_binding(pattern, parse_atom(atom), {k: v for k, v in binding.items() if k != slot})
                if b is not None:
                    found.update(b[slot])
            values = found if values is None else values & found
        return sorted(values or ())

    def contents(self, place: str, state: set[str], statics: set[str]) -> list[str]:
        """Sentences that state all there is at `place` ("In the drawer 1, you see nothing."): per
        predicate, the first `describe` template that retracts `pred(_,{slot})` and restates `state`."""
        sentences, said = [], set()
        for c in self.describe:
            for pattern in c.remove:
                slots = [_slot(a) for a in pattern.args]
                if pattern.name in said or len(slots) != 2 or slots[0] is not None:
                    continue
                if str(pattern.args[0]) != "_" or slots[1] is None or slots[1] in c.template.lists:
                    continue
                binding = self._restating(c, {slots[1]: place}, state, statics)
                if binding is not None:
                    sentences.append(c.text(binding, self.articles))
                    said.add(pattern.name)
        return sentences

    # ---------------------------------------------------------------- describing differences

    def describe_changes(
        self, state: set[str], statics: set[str], target: set[str], target_statics: set[str]
    ) -> list[str]:
        """Sentences that take the parsed (state, statics) to (target, target_statics)."""
        sentences: list[str] = []
        state, statics = set(state), set(statics)
        while True:
            pending = self._pending(state, statics, target, target_statics)
            if not pending:
                return sentences
            for role, atom in pending:
                step = self._fix(role, atom, state, statics, target, target_statics)
                if step is not None:
                    sentence, state, statics = step
                    sentences.append(sentence)
                    break
            else:
                role, atom = pending[0]
                raise EnvError(
                    f"{self.templates.source}: no render template can express "
                    f"{'that ' + atom + ' stops' if role == 'del' else atom}"
                )

    def _pending(self, state, statics, target, target_statics) -> list[tuple[str, str]]:
        items = (
            [("add", a) for a in target - state]
            + [("del", a) for a in state - target]
            + [("static", a) for a in target_statics - statics]
        )

        def key(item):
            role, atom = item
            return self._rank.get((role, parse_atom(atom).name), len(self.describe)), atom

        return sorted(items, key=key)

    def _fix(self, role, atom, state, statics, target, target_statics):
        term = parse_atom(atom)
        before = len(state ^ target) + len(target_statics - statics)
        for c in self.describe:
            patterns = c.remove if role == "del" else (c.add if role == "add" else c.static)
            for pattern in patterns:
                seed = _slot_binding(pattern, term, {})
                if seed is None:
                    continue
                for binding in self._complete(c, seed, state, statics, target, target_statics):
                    if not self._conditions(c, binding, target_statics):
                        continue
                    new_state, new_statics = c.apply(state, statics, binding)
                    if not new_statics <= target_statics or not (new_state ^ target) <= (state ^ target):
                        continue
                    if len(new_state ^ target) + len(target_statics - new_statics) < before:
                        return c.text(binding, self.articles), new_state, new_statics
        return None

    def _complete(self, c: Compiled, binding, state, statics, target, target_statics):
        """Bindings for every slot of `c`: unify with pending atoms; lists take every fitting value."""
        partial = [binding]
        for slot in c.slots:
            if slot in c.template.lists:
                continue
            nxt = []
            for b in partial:
                if slot in b:
                    nxt.append(b)
                    continue
                nxt.extend(self._candidates(c, slot, b, state, statics, target, target_statics))
            partial = nxt
        for b in partial:
            b = dict(b)
            for slot in c.template.lists:
                values = self._list_values(c, slot, b, target, target_statics)
                if not values:
                    break
                b[slot] = values
            else:
                yield b

    @staticmethod
    def _candidates(c, slot, binding, state, statics, target, target_statics):
        out = []
        pools = [(c.add, target - state), (c.static, target_statics - statics), (c.remove, state - target)]
        for patterns, pool in pools:
            for pattern in patterns:
                if slot not in {_slot(a) for a in pattern.args}:
                    continue
                for atom in sorted(pool):
                    b = _slot_binding(pattern, parse_atom(atom), binding)
                    if b is not None and b not in out:
                        out.append(b)
        return out
