"""The template semantic parser: inverts observation, action and instruction templates declared as data.

A template file (YAML, one per environment, `envs/<env>/templates.yaml`) looks like:

    observations:
      - pattern: "You arrive at {r}."
        remove: ["robot_at(_)"]          # fluents to drop first; _ matches anything
        add: ["robot_at({r})"]           # fluents to add
      - pattern: "On the {r}, you see {items}."
        lists: [items]                   # "a mug 1, an apple 2 and a knife 1" -> one fact per item
        remove: ["in(_,{r})"]
        add: ["in({items},{r})"]
        static: ["receptacle({r})"]      # static facts (no time)
    actions:
      - pattern: "take {o} from {r}"
        atom: "pick_up({o},{r})"
    instructions:
      - pattern: "Put a clean {o} in {r}."
        goal: ["in({o},{r})", "is_clean({o})"]
    slots:                               # optional: a regex per slot name (default: lazy .+?)
      n: "\\d+"

Names in text become constants: articles dropped, lower case, spaces to underscores ("mug 1" -> mug_1).
A name without a number ("the tomato") resolves to the one known constant tomato_N, if there is one.
Sentences are split at '.', '!' or '?' followed by a space; each must match one observation pattern
(the first that matches wins) or the parser reports it.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from functools import cached_property, partial
from pathlib import Path
from typing import Any

import yaml

from nesyc_cli.errors import InputError
from nesyc_cli.formats.records import read_text
from nesyc_cli.logic.terms import Term, TermSyntaxError, named_constants, parse_atom, unify

SLOT = re.compile(r"\{([A-Za-z_][A-Za-z0-9_]*)\}")  # `{name}`, the one slot syntax of every pattern
_SENTENCE_END = re.compile(r"(?<=[.!?])\s+")
_ARTICLE = re.compile(r"^(?:a|an|the|some)\s+", re.I)
_WILDCARD = Term("_")
_LIST_SPLIT = re.compile(r"\s*,\s*(?:and\s+)?|\s+and\s+")


def to_constant(text: str) -> str:
    if any(c.isalnum() and not c.isascii() for c in text):  # else they would vanish: "café 1" -> caf_1
        raise InputError(
            f"object name {_ARTICLE.sub('', text.strip())!r} is not ASCII; clingo names must be, so write it in ASCII"
        )
    if re.fullmatch(r"\s*-?\d+\s*", text):
        return text.strip()  # a number stays a number: rotate(left,90)
    words = re.sub(r"[^a-z0-9]+", " ", _ARTICLE.sub("", text.strip()).lower()).split()
    name = "_".join(words)
    return name if not name[:1].isdigit() else f"n{name}"


def to_display(constant: str) -> str:
    return constant.replace("_", " ")


@dataclass
class Template:
    pattern: str
    add: list[str] = field(default_factory=list)
    remove: list[str] = field(default_factory=list)
    static: list[str] = field(default_factory=list)
    lists: list[str] = field(default_factory=list)
    atom: str | None = None
    goal: list[str] = field(default_factory=list)
    slot_patterns: dict[str, str] = field(default_factory=dict)

    @property
    def action_atom(self) -> str:
        """The atom pattern of an action template (only action templates have one)."""
        if self.atom is None:
            raise InputError(f"template {self.pattern!r} has no atom; action templates need `atom:`")
        return self.atom

    @cached_property
    def slots(self) -> list[str]:
        return SLOT.findall(self.pattern)

    @cached_property
    def regex(self) -> re.Pattern:
        parts, last = [], 0
        for m in SLOT.finditer(self.pattern):
            parts.append(re.escape(self.pattern[last : m.start()]))
            parts.append(f"(?P<{m.group(1)}>{self.slot_patterns.get(m.group(1), '.+?')})")
            last = m.end()
        parts.append(re.escape(self.pattern[last:]))
        return re.compile("".join(parts).replace(r"\ ", r"\s+"), re.I)

    def match(self, text: str) -> dict[str, list[str]] | None:
        m = self.regex.fullmatch(text.strip())
        if m is None:
            return None
        values: dict[str, list[str]] = {}
        for slot, raw in m.groupdict().items():
            if slot in self.lists:
                items = [i for i in _LIST_SPLIT.split(raw.strip()) if i]
                values[slot] = [to_constant(i) for i in items]
            else:
                values[slot] = [to_constant(raw)]
        return values


def _fill(patterns: Iterable[str], values: dict[str, list[str]]) -> list[str]:
    out: list[str] = []
    for pattern in patterns:
        combos: list[dict[str, str]] = [{}]
        for slot in dict.fromkeys(SLOT.findall(pattern)):
            combos = [dict(c, **{slot: v}) for c in combos for v in values.get(slot, [])]
        out += [fill_slots(pattern, combo) for combo in combos]
    return out


@dataclass
class ParsedObservation:
    state: set[str]
    statics: set[str]
    unmatched: list[str]
    failed: bool


class TemplateSet:
    """All templates of one environment."""

    def __init__(self, data: dict, source: str = "<templates>"):
        self.source = source
        slots = data.get("slots") or {}
        self.observations = [self._template(t, slots) for t in data.get("observations") or []]
        self.actions = [self._template(t, slots) for t in data.get("actions") or []]
        self.instructions = [self._template(t, slots) for t in data.get("instructions") or []]
        self.failure = [s.strip() for s in data.get("failure") or ["Nothing happens."]]
        self.ignore = [re.compile(p, re.I) for p in data.get("ignore") or []]

    def _template(self, raw: dict, slots: dict) -> Template:
        if not isinstance(raw, dict) or "pattern" not in raw:
            raise InputError(f"each template needs a 'pattern', got {raw!r}", self.source)
        known = {"pattern", "add", "remove", "static", "lists", "atom", "goal"}
        unknown = set(raw) - known
        if unknown:
            raise InputError(f"template {raw['pattern']!r}: unknown keys {sorted(unknown)}", self.source)
        return Template(slot_patterns=slots, **{k: raw[k] for k in known if k in raw})

    @classmethod
    def load(cls, path: str | Path) -> TemplateSet:
        path = Path(path)
        text = read_text(str(path))
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise _yaml_error(exc, text, str(path)) from None
        except RecursionError:
            raise InputError("YAML nested too deeply", str(path)) from None
        _check_layout(data or {}, str(path))
        templates = cls(data or {}, str(path))
        for template in [*templates.observations, *templates.actions, *templates.instructions]:
            _compiles(partial(getattr, template, "regex"), f"template {template.pattern!r}", str(path))
        return templates

    # ------------------------------------------------------------ observations

    def sentences(self, text: str) -> list[str]:
        return [s.strip() for s in _SENTENCE_END.split(text.strip()) if s.strip()]

    def apply(self, text: str, state: set[str], statics: set[str] | None = None) -> ParsedObservation:
        """Update a copy of `state` by every sentence of an observation."""
        state, statics = set(state), set(statics or ())
        unmatched: list[str] = []
        failed = False
        for sentence in self.sentences(text):
            if any(sentence.lower() == f.lower() for f in self.failure):
                failed = True
                continue
            if any(p.fullmatch(sentence) for p in self.ignore):
                continue
            for template in self.observations:
                values = template.match(sentence)
                if values is None:
                    continue
                self._retract(state, _fill(template.remove, values))
                state.update(_fill(template.add, values))
                statics.update(_fill(template.static, values))
                break
            else:
                unmatched.append(sentence)
        return ParsedObservation(state, statics, unmatched, failed)

    def closures(self, text: str) -> set[str]:
        """The wildcard facts an observation states in full, e.g. `at(_,drawer_1)` for "In the drawer 1,
        you see nothing.": every sentence that retracts a pattern with `_` says all that fits it."""
        out: set[str] = set()
        for sentence in self.sentences(text):
            for template in self.observations:
                values = template.match(sentence)
                if values is not None:
                    out.update(p for p in _fill(template.remove, values) if _WILDCARD in parse_atom(p).args)
                    break
        return out

    @staticmethod
    def _retract(state: set[str], patterns: list[str]) -> None:
        for pattern in patterns:
            if "_" not in pattern:
                state.discard(pattern)
                continue
            lifted = parse_atom(pattern)
            for atom in [a for a in state if unify(lifted, parse_atom(a), {})]:
                state.discard(atom)

    # ------------------------------------------------------------ actions and instructions

    def parse_action(self, command: str) -> str | None:
        for template in self.actions:
            values = template.match(command)
            if values is not None:
                return _fill([template.action_atom], values)[0]
        return None

    def render_action(self, atom: str) -> str | None:
        """The command text for an action atom: the first action template whose atom fits."""
        try:
            target = parse_atom(atom)
        except TermSyntaxError:
            return None
        for template in self.actions:
            lifted = parse_atom(_lift_slots(template.action_atom))
            binding: dict[str, str] = {}
            if unify(lifted, target, binding):
                # a command written as the atom itself keeps constants as they are
                verbatim = template.pattern.replace(" ", "") == template.action_atom.replace(" ", "")
                shown = {s: _shown(binding[s.upper() + "SLOT"], verbatim) for s in template.slots}
                return fill_slots(template.pattern, shown)
        return None

    def action_slots(self) -> dict[tuple[str, int], list[str]]:
        """For every action the templates can say, (name, arity) -> the slot name of each argument."""
        return {sig: [slot for slot, _ in args] for sig, args in self.action_arguments().items()}

    def action_arguments(self) -> dict[tuple[str, int], list[tuple[str, str | None]]]:
        """(name, arity) -> (slot name, None) for each slot argument, ("", constant) where the template fixes one."""
        out: dict[tuple[str, int], list[tuple[str, str | None]]] = {}
        for template in self.actions:
            lifted = parse_atom(_lift_slots(template.action_atom)).args
            plain = parse_atom(unbrace(template.action_atom))
            args: list[tuple[str, str | None]] = [
                (str(a)[: -len("SLOT")].lower(), None) if str(a).endswith("SLOT") else ("", str(c))
                for a, c in zip(lifted, plain.args, strict=True)
            ]
            out.setdefault(plain.signature, args)
        return out

    def signatures(self) -> dict[str, dict[str, int]]:
        """The env's vocabulary: name -> arity of every fluent, static and action the templates write."""
        kinds: dict[str, list[str]] = {
            "fluent": [f for t in self.observations for f in (*t.add, *t.remove)],
            "static": [f for t in self.observations for f in t.static],
            "action": [t.action_atom for t in self.actions],
        }
        out: dict[str, dict[str, int]] = {}
        for kind, patterns in kinds.items():
            out[kind] = {}
            for pattern in patterns:
                try:
                    atom = parse_atom(_lift_slots(pattern))
                except TermSyntaxError:
                    continue
                out[kind].setdefault(atom.name, atom.arity)
        return out

    def parse_instruction(self, text: str, known: Iterable[str] = ()) -> list[str] | None:
        """Goal atoms of an instruction, resolving bare names against known constants."""
        text = text.strip()
        for template in self.instructions:
            values = template.match(text) or template.match(text.rstrip(".!") + ".")
            if values is not None:
                resolved = {k: [resolve_name(v, known) for v in vs] for k, vs in values.items()}
                return sorted(set(_fill(template.goal, resolved)))
        return None


def fill_slots(pattern: str, values: dict[str, str]) -> str:
    """`at({o},{r})` with values {"o": "mug_1", "r": "sink_1"} -> `at(mug_1,sink_1)`."""
    return SLOT.sub(lambda m: values[m.group(1)], pattern)


def unbrace(pattern: str) -> str:
    """`pick_up({object},{place})` -> `pick_up(object,place)`: each slot as the plain word it names."""
    return SLOT.sub(lambda m: m.group(1), pattern)


def _lift_slots(pattern: str) -> str:
    """`pick_up({object},{place})` -> `pick_up(OBJECT_SLOT,PLACE_SLOT)`, a term with one variable per slot."""
    return SLOT.sub(lambda m: m.group(1).upper() + "SLOT", pattern)


def _yaml_error(exc: yaml.YAMLError, text: str, source: str) -> InputError:
    if isinstance(exc, yaml.reader.ReaderError):  # a character YAML does not allow
        return InputError(f"bad YAML: {exc.reason}", source, text.count("\n", 0, exc.position) + 1)
    mark = getattr(exc, "problem_mark", None)
    reason = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    return InputError(f"bad YAML: {reason}", source, mark.line + 1 if mark else None)


_TEMPLATE_KINDS = ("observations", "actions", "instructions")
_ATOM_LISTS = ("add", "remove", "static", "goal")


def _check_layout(data: Any, source: str) -> None:
    """Refuse a templates file the loader would trip over, saying which key is wrong."""
    if not isinstance(data, dict):
        raise InputError(
            f"expected a mapping (slots, observations, actions, ...), got {type(data).__name__}", source
        )
    slots = data.get("slots") or {}
    if not isinstance(slots, dict) or not all(isinstance(v, str) for v in slots.values()):
        raise InputError("slots must map each slot name to a regular expression", source)
    for key in ("failure", "ignore"):
        _strings(data.get(key) or [], key, source)
    for pattern in [*slots.values(), *(data.get("ignore") or [])]:
        _compiles(partial(re.compile, pattern), f"regular expression {pattern!r}", source)
    for kind in _TEMPLATE_KINDS:
        if not isinstance(data.get(kind) or [], list):
            raise InputError(f"{kind} must be a list of templates", source)
        for raw in data.get(kind) or []:
            _check_template(raw, source)


def _check_template(raw: Any, source: str) -> None:
    if not isinstance(raw, dict) or not isinstance(raw.get("pattern"), str):
        raise InputError(f"each template needs a 'pattern' string, got {str(raw)[:60]!r}", source)
    where = f"template {raw['pattern']!r}"
    _strings(raw.get("lists") or [], f"{where}: lists", source)
    atoms = raw.get("atom")
    if atoms is not None and not isinstance(atoms, str):
        raise InputError(f"{where}: atom must be a string", source)
    for key in _ATOM_LISTS:
        _strings(raw.get(key) or [], f"{where}: {key}", source)
    for atom in [a for k in _ATOM_LISTS for a in raw.get(k) or []] + ([atoms] if atoms else []):
        try:
            parse_atom(SLOT.sub("x", atom))
        except TermSyntaxError as exc:
            raise InputError(f"{where}: {exc}", source) from None


def _strings(value: Any, what: str, source: str) -> None:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise InputError(f"{what} must be a list of strings", source)


def _compiles(compile_it: Callable[[], Any], what: str, source: str) -> None:
    try:
        compile_it()
    except (re.error, RecursionError, OverflowError) as exc:
        raise InputError(f"{what} is not a valid regular expression: {exc}", source) from None


def _shown(constant: str, verbatim: bool) -> str:
    return constant if verbatim else to_display(constant)


def resolve_name(name: str, known: Iterable[str]) -> str:
    """`tomato` -> `tomato_1` when exactly one known constant is tomato_<number>."""
    names = named_constants(known)
    if name in names:
        return name
    candidates = sorted(n for n in names if re.fullmatch(re.escape(name) + r"_\d+", n))
    return candidates[0] if len(candidates) == 1 else name
