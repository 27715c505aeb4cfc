"""The LLM backend of the semantic parser: one model call per observation and per command."""

from __future__ import annotations

import re

import yaml

from nesyc_cli.errors import LLMError
from nesyc_cli.llm import Client, extract_code
from nesyc_cli.logic.terms import TermSyntaxError, parse_atom
from nesyc_cli.templates import TemplateSet


def load_prompt(name: str) -> dict:
    from nesyc_cli.data import data_path

    return yaml.safe_load(data_path("prompts", f"{name}.yaml").read_text(encoding="utf-8"))


def _signatures(patterns: list[str]) -> str:
    sigs = set()
    for p in patterns:
        try:
            atom = parse_atom(re.sub(r"\{[^}]*\}", "x", p))
            sigs.add(f"{atom.name}/{atom.arity}")
        except TermSyntaxError:
            continue
    return ", ".join(sorted(sigs)) or "(not given; infer them)"


class LLMParser:
    def __init__(self, client: Client | None, templates: TemplateSet | None = None):
        if client is None:
            raise LLMError("the llm parser needs a model: pass --llm MODEL")
        self.client = client
        self.prompt = load_prompt("parse")
        obs = [f for t in (templates.observations if templates else []) for f in t.add + t.static]
        acts = [t.atom for t in (templates.actions if templates else []) if t.atom]
        self.predicates, self.actions = _signatures(obs), _signatures(acts)

    def _ask(self, user: str) -> list[str]:
        reply = self.client.complete(
            [{"role": "system", "content": self.prompt["system"]}, {"role": "user", "content": user}]
        )
        lines = [
            ln.strip().rstrip(".")
            for ln in extract_code(reply).splitlines() + ([] if "```" in reply else reply.splitlines())
            if ln.strip() and not ln.strip().startswith("%")
        ]
        return list(dict.fromkeys(lines))

    def read_state(self, text: str, state: set[str], statics: set[str]) -> tuple[set[str], set[str]]:
        shown = "\n".join(sorted(state) + [f"static {s}" for s in sorted(statics)]) or "(nothing yet)"
        user = self.prompt["state"].format(predicates=self.predicates, state=shown, observation=text)
        new_state, new_statics = set(), set(statics)
        for line in self._ask(user):
            is_static = line.startswith("static ")
            atom = line[len("static ") :].strip() if is_static else line
            try:
                parse_atom(atom)
            except TermSyntaxError:
                continue  # prose around the atoms; the atoms themselves are what we keep
            (new_statics if is_static else new_state).add(atom)
        return new_state, new_statics

    def read_action(self, command: str) -> str | None:
        user = self.prompt["action"].format(actions=self.actions, command=command)
        for line in self._ask(user):
            try:
                parse_atom(line)
                return line
            except TermSyntaxError:
                continue
        return None
