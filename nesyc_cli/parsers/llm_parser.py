"""The LLM backend of the semantic parser: one model call per observation and per command.

What the model says is checked before it becomes an example: atoms must be ground, bare (no
`holds(..., T)`), and use the env's predicates and actions with the right arity when the env is known.
Whatever fails is dropped and reported; a reply with nothing usable is an error, never an empty state.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable

import yaml

from nesyc_cli.errors import LLMError
from nesyc_cli.llm import Client, extract_code
from nesyc_cli.logic.terms import Term, TermSyntaxError, parse_atom
from nesyc_cli.parsers.transitions import UnparsedText
from nesyc_cli.templates import TemplateSet

MAX_ATOMS_PER_REPLY = 500
MAX_DROPPED_SHOWN = 3
_WRAPPERS = {"holds", "action", "occurs", "does"}


def load_prompt(name: str) -> dict:
    from nesyc_cli.data import data_path

    return yaml.safe_load(data_path("prompts", f"{name}.yaml").read_text(encoding="utf-8"))


def _signatures(patterns: Iterable[str]) -> set[tuple[str, int]]:
    sigs = set()
    for p in patterns:
        try:
            atom = parse_atom(re.sub(r"\{[^}]*\}", "x", p))
        except TermSyntaxError:
            continue
        sigs.add((atom.name, atom.arity))
    return sigs


def _describe(signatures: set[tuple[str, int]]) -> str:
    return ", ".join(f"{name}/{arity}" for name, arity in sorted(signatures)) or "(not given; infer them)"


def _is_ground(term: Term | int) -> bool:
    return isinstance(term, int) or (not term.is_variable and all(_is_ground(a) for a in term.args))


class LLMParser:
    def __init__(
        self,
        client: Client | None,
        templates: TemplateSet | None = None,
        warn: Callable[[str], None] | None = None,
    ):
        if client is None:
            raise LLMError("the llm parser needs a model: pass --llm MODEL")
        self.client = client
        self.prompt = load_prompt("parse")
        obs = [f for t in (templates.observations if templates else []) for f in t.add + t.static]
        acts = [t.atom for t in (templates.actions if templates else []) if t.atom]
        self.predicate_signatures, self.action_signatures = _signatures(obs), _signatures(acts)
        self.predicates, self.actions = (
            _describe(self.predicate_signatures),
            _describe(self.action_signatures),
        )
        self.dropped: list[str] = []
        self._warn = warn

    def _ask(self, user: str) -> list[str]:
        reply = self.client.complete(
            [{"role": "system", "content": self.prompt["system"]}, {"role": "user", "content": user}],
            usable=lambda text: bool(self._lines(text)),
        )
        return self._lines(reply)

    @staticmethod
    def _lines(reply: str) -> list[str]:
        lines = [
            ln.strip().rstrip(".")
            for ln in extract_code(reply).splitlines() + ([] if "```" in reply else reply.splitlines())
            if ln.strip() and not ln.strip().startswith("%")
        ]
        return list(dict.fromkeys(lines))

    def _problem(self, text: str, known: set[tuple[str, int]], kind: str) -> str | None:
        """Why `text` is not a usable ground atom of this env, or None."""
        try:
            atom = parse_atom(text)
        except TermSyntaxError:
            return "not an atom"
        if atom.name in _WRAPPERS and (atom.name, atom.arity) not in known:
            return f"wrapped in {atom.name}/{atom.arity}; give the bare atom"
        if not _is_ground(atom):
            return "not ground (has a variable)"
        if known and (atom.name, atom.arity) not in known:
            return f"unknown {kind} {atom.name}/{atom.arity}"
        return None

    def _drop(self, what: str, dropped: list[str]) -> None:
        if not dropped:
            return
        self.dropped += dropped
        shown = "; ".join(dropped[:MAX_DROPPED_SHOWN]) + (" ..." if len(dropped) > MAX_DROPPED_SHOWN else "")
        message = f"warning: dropped {len(dropped)} of the model's atoms for {what}: {shown}"
        if self._warn is not None:
            self._warn(message)
        else:
            from nesyc_cli.console import info

            info(message)

    def read_state(self, text: str, state: set[str], statics: set[str]) -> tuple[set[str], set[str]]:
        shown = "\n".join(sorted(state) + [f"static {s}" for s in sorted(statics)]) or "(nothing yet)"
        user = self.prompt["state"].format(predicates=self.predicates, state=shown, observation=text)
        new_state: set[str] = set()
        new_statics = set(statics)
        lines = self._ask(user)
        dropped: list[str] = []
        prose: list[str] = []
        for line in lines[:MAX_ATOMS_PER_REPLY]:
            is_static = line.startswith("static ")
            atom = line[len("static ") :].strip() if is_static else line
            problem = self._problem(atom, self.predicate_signatures, "predicate")
            if problem == "not an atom":
                prose.append(line)  # prose around the atoms; the atoms themselves are what we keep
            elif problem:
                dropped.append(f"{atom[:80]} ({problem})")
            else:
                (new_statics if is_static else new_state).add(atom)
        if len(lines) > MAX_ATOMS_PER_REPLY:
            dropped.append(f"{len(lines) - MAX_ATOMS_PER_REPLY} lines past the first {MAX_ATOMS_PER_REPLY}")
        what = f"observation {_quote(text)}"
        if not new_state and not (new_statics - statics):
            why = "; ".join(dropped[:MAX_DROPPED_SHOWN]) or (
                f"prose only: {_quote(' '.join(prose))}" if prose else "an empty reply"
            )
            raise UnparsedText(f"the model gave no usable atoms for {what} ({why})")
        self._drop(what, dropped)
        return new_state, new_statics

    def read_action(self, command: str) -> str | None:
        user = self.prompt["action"].format(actions=self.actions, command=command)
        dropped = []
        for line in self._ask(user):
            problem = self._problem(line, self.action_signatures, "action")
            if problem is None:
                return line
            if problem != "not an atom":
                dropped.append(f"{line[:80]} ({problem})")
        why = "; ".join(dropped[:MAX_DROPPED_SHOWN]) or "no atom in the reply"
        raise UnparsedText(f"the model gave no usable action for command {_quote(command)} ({why})")


def _quote(text: str, limit: int = 60) -> str:
    text = " ".join(text.split())
    return repr(text if len(text) <= limit else text[:limit].rstrip() + "...")
