"""The LLM backend of the semantic parser: one model call per episode (per MAX_STEPS_PER_REQUEST steps
for long ones) reads every observation and command of it, and answers with each observation's changes
(added atoms, `-` removed ones, new statics), so the reply grows with what happens, not with the state;
the agent, which sees one observation at a time, asks once per observation for the whole state.

What the model says is checked before it becomes an example: atoms must be ground, bare (no
`holds(..., T)`), and use the env's predicates and actions with the right arity when the env is known.
Whatever fails is dropped and reported; a reply with nothing usable is an error, never an empty state.
"""

from __future__ import annotations

import re
from collections.abc import Callable

import yaml

from nesyc_cli.errors import LLMError
from nesyc_cli.formats.records import Episode
from nesyc_cli.llm import Client, extract_code
from nesyc_cli.logic.terms import Term, TermSyntaxError, parse_atom
from nesyc_cli.parsers.transitions import ParseContext, Transition, UnparsedText
from nesyc_cli.templates import TemplateSet

MAX_ATOMS_PER_REPLY = 500  # per observation
MAX_STEPS_PER_REQUEST = 10  # commands (and the observations after them) read in one request
_HEADER = re.compile(r"^%\s*(observation|action)\s+(\d+)\s*:?\s*$")
MAX_DROPPED_SHOWN = 3
_WRAPPERS = {"holds", "action", "occurs", "does"}


def load_prompt(name: str) -> dict:
    from nesyc_cli.data import data_path

    return yaml.safe_load(data_path("prompts", f"{name}.yaml").read_text(encoding="utf-8"))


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
        vocabulary = templates.signatures() if templates else {}
        self.predicate_signatures = {
            (name, arity) for kind in ("fluent", "static") for name, arity in vocabulary.get(kind, {}).items()
        }
        self.action_signatures = set(vocabulary.get("action", {}).items())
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
        """The state after one observation (one request)."""
        user = self.prompt["state"].format(
            predicates=self.predicates, state=_shown_state(state, statics), observation=text
        )
        return self._state_from(self._ask(user), text, statics)

    def _state_from(self, lines: list[str], text: str, statics: set[str]) -> tuple[set[str], set[str]]:
        new_state: set[str] = set()
        new_statics = set(statics)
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

    def _changes_from(
        self, lines: list[str], text: str, state: set[str], statics: set[str], first: bool
    ) -> tuple[set[str], set[str]]:
        """The state after an observation from the changes the model read in it (the first
        observation's changes are the whole state, so it must say something)."""
        removed = [line[1:].strip() for line in lines if line.startswith("-")]
        added = [line.removeprefix("+").strip() for line in lines if not line.startswith("-")]
        if first:
            return self._state_from(added, text, statics)
        new_state, new_statics = set(state), set(statics)
        dropped = []
        for line in added[:MAX_ATOMS_PER_REPLY] + [f"-{atom}" for atom in removed[:MAX_ATOMS_PER_REPLY]]:
            is_static, gone = line.startswith("static "), line.startswith("-")
            atom = line.removeprefix("static ").removeprefix("-").strip()
            problem = self._problem(atom, self.predicate_signatures, "predicate")
            if problem == "not an atom":
                continue  # prose around the atoms
            if problem:
                dropped.append(f"{atom[:80]} ({problem})")
            elif gone:
                new_state.discard(atom)
            else:
                (new_statics if is_static else new_state).add(atom)
        self._drop(f"observation {_quote(text)}", dropped)
        return new_state, new_statics

    def _action_from(self, lines: list[str], command: str) -> str:
        dropped = []
        for line in lines:
            problem = self._problem(line, self.action_signatures, "action")
            if problem is None:
                return line
            if problem != "not an atom":
                dropped.append(f"{line[:80]} ({problem})")
        why = "; ".join(dropped[:MAX_DROPPED_SHOWN]) or "no atom in the reply"
        raise UnparsedText(f"the model gave no usable action for command {_quote(command)} ({why})")

    def transitions(self, episode: Episode, ctx: ParseContext) -> list[Transition]:
        """Every transition of an episode, from one request per MAX_STEPS_PER_REQUEST steps."""
        steps = episode.trajectory
        state: set[str] = set()
        statics: set[str] = set()
        out: list[Transition] = []
        for start in range(0, max(len(steps), 1), MAX_STEPS_PER_REQUEST):
            chunk = steps[start : start + MAX_STEPS_PER_REQUEST]
            texts = ([(0, "observation", episode.initial_observation)] if start == 0 else []) + [
                (start + i + 1, kind, text)
                for i, step in enumerate(chunk)
                for kind, text in (("action", step.action), ("observation", step.next_observation))
            ]
            sections = self._ask_sections(state, statics, texts)
            for number, kind, text in texts:
                where = "initial observation" if number == 0 else f"trajectory step {number - 1}"
                try:
                    if kind == "action":
                        action = self._action_from(sections.get((kind, number), []), text)
                        continue
                    next_state, next_statics = self._changes_from(
                        sections.get((kind, number), []), text, state, statics, number == 0
                    )
                except UnparsedText as exc:
                    raise ctx.fail(f"{where}: {exc}") from None
                if number > 0:
                    out.append(Transition(sorted(state), sorted(statics), action, sorted(next_state)))
                state, statics = next_state, next_statics
        return out

    def read_steps(
        self, state: set[str], statics: set[str], steps: list[tuple[str, str]]
    ) -> list[tuple[set[str], set[str]]]:
        """The state after each (command, observation) of an agent's steps, from one request."""
        texts = [
            (i + 1, kind, text)
            for i, (command, observation) in enumerate(steps)
            for kind, text in (("action", command), ("observation", observation))
        ]
        sections = self._ask_sections(state, statics, texts)
        out = []
        for number, kind, text in texts:
            if kind == "observation":
                state, statics = self._changes_from(
                    sections.get((kind, number), []), text, state, statics, False
                )
                out.append((state, statics))
        return out

    def _ask_sections(
        self, state: set[str], statics: set[str], texts: list[tuple[int, str, str]]
    ) -> dict[tuple[str, int], list[str]]:
        user = self.prompt["episode"].format(
            predicates=self.predicates,
            actions=self.actions,
            state=_shown_state(state, statics),
            steps="\n".join(f"{kind} {number}: {' '.join(text.split())}" for number, kind, text in texts),
        )
        wanted = {(kind, number) for number, kind, _ in texts}
        reply = self.client.complete(
            [{"role": "system", "content": self.prompt["system"]}, {"role": "user", "content": user}],
            usable=lambda text: wanted <= set(_sections(text)),
        )
        return _sections(reply)


def _sections(reply: str) -> dict[tuple[str, int], list[str]]:
    """The reply's lines under each `% observation N` / `% action N` header."""
    out: dict[tuple[str, int], list[str]] = {}
    current: list[str] | None = None
    body = extract_code(reply) if "```" in reply else reply
    for raw in body.splitlines():
        line = raw.strip()
        header = _HEADER.match(line)
        if header:
            current = out.setdefault((header.group(1), int(header.group(2))), [])
        elif line and not line.startswith("%") and current is not None:
            current.append(line.rstrip("."))
    return out


def _shown_state(state: set[str], statics: set[str]) -> str:
    return "\n".join(sorted(state) + [f"static {s}" for s in sorted(statics)]) or "(nothing yet)"


def _quote(text: str, limit: int = 60) -> str:
    text = " ".join(text.split())
    return repr(text if len(text) <= limit else text[:limit].rstrip() + "...")
