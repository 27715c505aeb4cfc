"""Instructions → goal atoms: the exact instruction templates first, then slot filling over the env's words.

Slot filling reads a phrasing no template states ("Could you chill the apple and leave it on the shelf?"):
it finds the mentions of known constants (by their names and the bank's `names`), the cue words of goal
predicates (the bank's `cues`: "chill" -> is_cool), and picks the task type of env.yaml whose goal
predicates the cues say and whose slots the mentions fill, within the slots' `type`, `where`, `unless`
and `same_kind`. Nothing here knows an env's predicates: they all come from its data.
With an LLM client the model reads the instruction instead (prompts/goal.yaml).
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from functools import lru_cache

import yaml

from nesyc_cli.errors import InputError
from nesyc_cli.logic.terms import TermSyntaxError, named_constants, parse_atom
from nesyc_cli.paraphrases import PhraseBank, load_bank
from nesyc_cli.templates import SLOT, TemplateSet, fill_slots

_FILLER = frozenset("a an the some it them this that these those its their your my please".split())


def _tokens(text: str) -> list[str]:
    return re.findall(r"[a-z0-9]+", text.lower())


def _stem(word: str) -> str:
    """A crude stem, the same for a cue and the text: heated, heats, heating -> heat."""
    for suffix in ("ing", "ed", "es", "s"):
        if word.endswith(suffix) and len(word) - len(suffix) >= 3:
            word = word[: -len(suffix)]
            break
    if len(word) > 3 and word[-1] == word[-2] and word[-1] not in "lsz":
        word = word[:-1]  # equipped -> equipp -> equip
    return word[:-1] if len(word) > 3 and word.endswith("e") else word


def _kind(constant: str) -> str:
    return re.sub(r"_\d+$", "", constant)


def _predicate(pattern: str) -> str:
    return pattern.partition("(")[0].strip()


@dataclass(frozen=True)
class Mention:
    start: int
    end: int
    constants: tuple[str, ...]


@dataclass(frozen=True)
class _Fit:
    key: tuple
    goal: list[str]


class GoalParser:
    """The goal parser of one env: its instruction templates, task types (env.yaml) and paraphrase bank."""

    def __init__(
        self,
        templates: TemplateSet,
        tasks: dict | None = None,
        bank: PhraseBank | None = None,
        type_statics: dict[str, str] | None = None,
        kinds: Iterable[str] = (),
    ):
        self.templates = templates
        self.tasks = tasks or {}
        self.bank = bank or PhraseBank()
        self.type_statics = type_statics or {}
        self.kinds = sorted(set(kinds))  # constants to look for when nothing is known yet
        self.cues: dict[tuple[str, ...], set[str]] = {}
        for predicate, words in self.bank.cues.items():
            for phrase in words:
                key = tuple(_stem(t) for t in _tokens(phrase) if t not in _FILLER)
                self.cues.setdefault(key, set()).add(predicate)

    def parse(self, text: str, known: Iterable[str] = (), client=None) -> list[str] | None:
        known = list(known)
        if client is not None:
            return self.ask_model(client, text, known)
        goal = self.templates.parse_instruction(text, known)
        constants = named_constants(known)
        if goal is not None and (not constants or named_constants(goal) <= constants):
            return goal
        filled = self.fill_slots(text, known)
        return filled if filled is not None else goal

    # ------------------------------------------------------------ slot filling

    def fill_slots(self, text: str, known: Iterable[str]) -> list[str] | None:
        facts = set(known)
        tokens = _tokens(text)
        named = named_constants(facts)
        # a thing not seen yet (partial observability) counts when the text spells it in full: "mug 1"
        mentions = self._mentions(tokens, sorted(named | self._spelled(tokens)) or self.kinds)
        best: _Fit | None = None
        for order, task in enumerate(self.tasks.values()):
            predicates = {_predicate(g) for g in task["goal"]}
            for binding, used, disorder in self._bindings(task.get("slots") or {}, mentions, facts):
                # a name that fills no slot may still be a cue ("microwave the apple")
                hits = self._cue_hits(tokens, {i for m in used for i in range(m.start, m.end)})
                said = {p for h in hits for p in h}
                missing = sum(1 for p in predicates if p in self.bank.cues and p not in said)
                unexplained = sum(1 for h in hits if not h & predicates)
                unused = len(mentions) - len(used)
                key = (missing + unexplained, unused, -len(predicates & said), disorder, order)
                if best is None or key < best.key:
                    best = _Fit(key, sorted(set(_filled(task["goal"], binding))))
        return best.goal if best else None

    def _spelled(self, tokens: list[str]) -> set[str]:
        """Constants the text names by a known kind and its number ("mug 1" -> mug_1)."""
        out = set()
        for k in self.kinds:
            words = k.split("_")
            for i in range(len(tokens) - len(words)):
                if tokens[i : i + len(words)] != words:
                    continue
                digits = list(itertools.takewhile(str.isdigit, tokens[i + len(words) :]))
                if digits:
                    out.add("_".join([*words, *digits]))
        return out

    def _forms(self, constants: list[str]) -> dict[tuple[str, ...], set[str]]:
        """Each way the text may name a constant -> the constants it may mean."""
        forms: dict[tuple[str, ...], set[str]] = {}
        for constant in constants:
            words = constant.split("_")
            cut = next((i for i, w in enumerate(words) if w.isdigit()), len(words))
            head, tail = words[:cut], tuple(words[cut:])
            if not head:
                continue
            names = [tuple(head)] + [tuple(_tokens(n)) for n in self.bank.names.get("_".join(head), [])]
            for name in names:
                forms.setdefault(name + tail, set()).add(constant)
                forms.setdefault(name, set()).add(constant)
        return forms

    def _mentions(self, tokens: list[str], constants: list[str]) -> list[Mention]:
        forms = self._forms(constants)
        longest = max((len(f) for f in forms), default=0)
        mentions, i = [], 0
        while i < len(tokens):
            for size in range(min(longest, len(tokens) - i), 0, -1):
                found = forms.get(tuple(tokens[i : i + size]))
                if found:
                    mentions.append(Mention(i, i + size, tuple(sorted(found))))
                    i += size
                    break
            else:
                i += 1
        return mentions

    def _cue_hits(self, tokens: list[str], covered: set[int]) -> list[set[str]]:
        words = [_stem(t) for i, t in enumerate(tokens) if i not in covered and t not in _FILLER]
        longest = max((len(c) for c in self.cues), default=0)
        hits, i = [], 0
        while i < len(words):
            for size in range(min(longest, len(words) - i), 0, -1):
                found = self.cues.get(tuple(words[i : i + size]))
                if found:
                    hits.append(found)
                    i += size
                    break
            else:
                i += 1
        return hits

    def _bindings(
        self, slots: dict, mentions: list[Mention], facts: set[str]
    ) -> Iterator[tuple[dict[str, str], list[Mention], int]]:
        names = list(slots)
        predicates = {_predicate(f) for f in facts}
        known = named_constants(facts)

        def fits(slot: str, constant: str, binding: dict[str, str]) -> bool:
            spec = slots[slot] or {}
            trial = {**binding, slot: constant}
            if constant not in known:  # nothing known of it (not seen yet) rules it out
                trial = {k: v for k, v in trial.items() if v in known}
            type_static = self.type_statics.get(spec.get("type", ""), spec.get("type", ""))
            if type_static in predicates and constant in known and f"{type_static}({constant})" not in facts:
                return False
            if facts and not all(a in facts for a in _filled(spec.get("where", []), trial)):
                return False
            if any(a in facts for a in _filled(spec.get("unless", []), trial)):
                return False
            other = spec.get("same_kind")
            return not other or other not in binding or _kind(binding[other]) == _kind(constant)

        def walk(
            k: int, binding: dict[str, str], used: list[int]
        ) -> Iterator[tuple[dict[str, str], list[int]]]:
            if k == len(names):
                yield dict(binding), list(used)
                return
            for index, mention in enumerate(mentions):
                if index in used:
                    continue
                for constant in mention.constants:
                    if constant not in binding.values() and fits(names[k], constant, binding):
                        yield from walk(k + 1, {**binding, names[k]: constant}, [*used, index])

        for binding, used in walk(0, {}, []):
            disorder = sum(1 for a, b in zip(used, used[1:], strict=False) if a > b)
            yield binding, [mentions[i] for i in used], disorder

    # ------------------------------------------------------------ the model

    def ask_model(self, client, text: str, known: list[str]) -> list[str]:
        from nesyc_cli.data import data_path
        from nesyc_cli.llm import extract_code

        prompt = yaml.safe_load(data_path("prompts", "goal.yaml").read_text(encoding="utf-8"))
        user = prompt["user"].format(
            predicates=", ".join(self._goal_signatures()) or "(not given; infer them)",
            constants=", ".join(sorted(named_constants(known))) or "(none seen yet)",
            examples="\n".join(self._examples()) or "(none)",
            instruction=text,
        )
        reply = client.complete(
            [{"role": "system", "content": prompt["system"]}, {"role": "user", "content": user}]
        )
        lines = extract_code(reply).splitlines() + ([] if "```" in reply else reply.splitlines())
        goal = set()
        for line in lines:
            atom = line.strip().rstrip(".")
            try:
                parse_atom(atom)
            except TermSyntaxError:
                continue  # prose around the atoms
            goal.add(atom)
        if not goal:
            raise InputError(f"the model gave no goal atoms for {text!r}; try again or drop --llm")
        return sorted(goal)

    def _goal_signatures(self) -> list[str]:
        patterns = [g for t in self.tasks.values() for g in t["goal"]] or [
            g for t in self.templates.instructions for g in t.goal
        ]
        out = set()
        for pattern in patterns:
            try:
                atom = parse_atom(SLOT.sub("x", pattern))
            except TermSyntaxError:
                continue
            out.add(f"{atom.name}/{atom.arity}")
        return sorted(out)

    def _examples(self) -> list[str]:
        """One train phrasing per task type, with its goal in slot form."""
        out = []
        for name, task in self.tasks.items():
            shown = self.bank.part(name, "train")[:1]
            for phrasing in shown:
                out.append(f"{phrasing} -> {', '.join(task['goal'])}")
        return out


def _filled(patterns: Iterable[str], binding: dict[str, str]) -> list[str]:
    out = []
    for pattern in patterns:
        slots = SLOT.findall(pattern)
        if all(s in binding for s in slots):
            out.append(fill_slots(pattern, binding))
    return out


@lru_cache(maxsize=32)
def goal_parser(env: str) -> GoalParser:
    """The goal parser of an env name (built-in, pddl:..., or a templates.yaml path)."""
    from nesyc_cli.data import data_path
    from nesyc_cli.envs import ENV_IDS, load_templates

    templates = load_templates(env)
    if env not in ENV_IDS:
        return GoalParser(templates)
    path = data_path("envs", env, "env.yaml")
    config = (yaml.safe_load(path.read_text(encoding="utf-8")) or {}) if path.is_file() else {}
    bank = load_bank(env)
    kinds = [k for section in ("objects", "receptacles", "items") for k in config.get(section) or {}]
    return GoalParser(templates, config.get("tasks"), bank, config.get("type_statics"), kinds)
