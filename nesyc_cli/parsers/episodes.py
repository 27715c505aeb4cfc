"""Φ_sem over a whole experience file: each episode through the chosen backend."""

from __future__ import annotations

from collections.abc import Callable, Iterable

from nesyc_cli.errors import InputError
from nesyc_cli.formats.records import Episode, Example
from nesyc_cli.parsers.template_parser import template_reader
from nesyc_cli.parsers.transitions import (
    ParseContext,
    Transition,
    episode_examples,
    transitions_from_facts,
    transitions_from_text,
)
from nesyc_cli.vocabulary import Parser, choose


def parse_episodes(
    episodes: Iterable[Episode],
    backend: str = "template",
    env: str | None = None,
    source_file: str = "<input>",
    example_source: str = "T",
    lenient: bool = False,
    llm_client=None,
    warn: Callable[[str], None] | None = None,
) -> list[Example]:
    """Turn episodes into examples with the chosen backend."""
    choose(Parser, backend, "parser")
    examples: list[Example] = []
    for episode in episodes:
        ctx = ParseContext(source_file, getattr(episode, "line", 0) or None, episode.episode)
        if backend == "facts":
            transitions = transitions_from_facts(episode, ctx)
        else:
            transitions = _from_text(episode, ctx, backend, env, lenient, llm_client, warn)
        examples.extend(episode_examples(episode, transitions, example_source))
    return examples


def _from_text(
    episode: Episode, ctx: ParseContext, backend, env, lenient, llm_client, warn
) -> list[Transition]:
    from nesyc_cli.envs import load_templates

    name = env or episode_env(episode)
    if backend == "template":
        if not name:
            raise ctx.fail('no "env" field to choose templates; pass --env, or use --parser facts')
        templates = load_templates(name)
        try:
            return transitions_from_text(
                episode, ctx, template_reader(templates, lenient, warn), templates.parse_action
            )
        except InputError as exc:  # a name the templates refuse (to_constant) has no place of its own
            if exc.source is not None:
                raise
            raise ctx.fail(exc.reason) from None
    from nesyc_cli.parsers.llm_parser import LLMParser

    return LLMParser(llm_client, load_templates(name) if name else None, warn).transitions(episode, ctx)


def episode_env(episode: Episode) -> str | None:
    """The env an episode names; a pddl episode names its domain and problem files."""
    files = episode.extra.get("pddl_domain"), episode.extra.get("pddl_problem")
    if episode.env == "pddl" and all(isinstance(f, str) and f for f in files):
        return f"pddl:{files[0]}:{files[1]}"
    return episode.env
