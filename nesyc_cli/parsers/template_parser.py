"""The template backend of the semantic parser: an env's templates.yaml read backwards."""

from __future__ import annotations

from collections.abc import Callable, Iterable

from nesyc_cli.errors import InputError
from nesyc_cli.parsers.transitions import StateReader, UnparsedText
from nesyc_cli.templates import TemplateSet


def template_reader(
    templates: TemplateSet, lenient: bool = False, warn: Callable[[str], None] | None = None
) -> StateReader:
    def read(text: str, state: set[str], statics: set[str]) -> tuple[set[str], set[str]]:
        parsed = templates.apply(text, state, statics)
        if parsed.unmatched:
            message = f"no template matches {parsed.unmatched[0]!r}; add one to the env's templates.yaml"
            if not lenient:
                raise UnparsedText(message)
            if warn:
                warn(message)
        return parsed.state, parsed.statics

    return read


def parse_instruction(text: str, env: str, known: Iterable[str] = (), client=None) -> list[str]:
    """The goal atoms of an instruction: by the model when a client is given, else by the instruction
    templates of `env` and, for a phrasing they do not state, by slot filling over the env's words."""
    from nesyc_cli.parsers.goal_parser import goal_parser

    parser = goal_parser(env)
    goal = parser.parse(text, known, client)
    if goal is None:
        hint = (
            ", nor does a task of the env fit its words; name the objects as the env does, or add words "
            "to the env's paraphrases.yaml"
            if parser.tasks
            else "; rephrase it or add a template to the env's templates.yaml"
        )
        raise InputError(f"no instruction template of env {env} matches {text!r}{hint}")
    return goal
