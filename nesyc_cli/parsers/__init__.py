"""The semantic parser Φ_sem: experiences → transition examples, instructions → goals.

Backends: `facts` reads the structured fields, `template` inverts an environment's text templates,
`llm` asks a model (prompt in prompts/parse.yaml).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from nesyc_cli.errors import InputError, NesycError, UsageError
from nesyc_cli.formats.records import Episode, Example
from nesyc_cli.templates import TemplateSet

BACKENDS = ("facts", "template", "llm")


@lru_cache(maxsize=32)
def load_templates(env: str) -> TemplateSet:
    """The template set of a built-in environment, a pddl:DOMAIN:PROBLEM env, or a YAML file path."""
    from nesyc_cli.data import data_path

    if env.startswith("pddl:"):
        from nesyc_cli.envs import pddl_templates

        return pddl_templates(env)
    if env.endswith((".yaml", ".yml")):
        return TemplateSet.load(env)
    path = data_path("envs", env, "templates.yaml")
    if not path.is_file():
        known = sorted(p.name for p in Path(data_path("envs")).iterdir() if (p / "templates.yaml").is_file())
        raise UsageError(
            f"no templates for env {env!r}; known: {', '.join(known) or 'none'} "
            "(or pass a templates.yaml path to --env)"
        )
    return TemplateSet.load(path)


@dataclass
class Transition:
    state: list[str]
    statics: list[str]
    action: str
    next_state: list[str]


StateReader = Callable[[str, set[str], set[str]], tuple[set[str], set[str]]]


class ParseContext:
    """Where an episode came from, so every complaint names FILE:LINE."""

    def __init__(self, source: str, line: int, episode: str):
        self.source, self.line, self.episode = source, line, episode

    def fail(self, reason: str) -> InputError:
        return InputError(f"episode {self.episode}: {reason}", self.source, self.line)


def transitions_from_facts(episode: Episode, ctx: ParseContext) -> list[Transition]:
    out = []
    for index, step in enumerate(episode.trajectory):
        missing = [k for k in ("state", "action_atom") if getattr(step, k) is None]
        if missing:
            raise ctx.fail(
                f'trajectory step {index} has no "{missing[0]}"; use --parser template, '
                "or collect experiences with structured fields"
            )
        next_state = step.next_state
        if next_state is None:
            next_state = step.state if not step.affordance else None
        if next_state is None:
            raise ctx.fail(f'trajectory step {index} has no "next_state"')
        out.append(
            Transition(sorted(step.state), sorted(step.statics or []), step.action_atom, sorted(next_state))
        )
    return out


def transitions_from_text(
    episode: Episode, ctx: ParseContext, read_state: StateReader, read_action: Callable[[str], str | None]
) -> list[Transition]:
    """Rebuild each state from the observations so far, sentence by sentence."""
    try:
        state, statics = read_state(episode.initial_observation, set(), set())
    except _Unparsed as exc:
        raise ctx.fail(f"initial observation: {exc}") from None
    out = []
    for index, step in enumerate(episode.trajectory):
        atom = read_action(step.action)
        if atom is None:
            raise ctx.fail(f"trajectory step {index}: no action template matches {step.action!r}")
        try:
            next_state, next_statics = read_state(step.next_observation, state, statics)
        except _Unparsed as exc:
            raise ctx.fail(f"trajectory step {index}: {exc}") from None
        out.append(Transition(sorted(state), sorted(statics), atom, sorted(next_state)))
        state, statics = next_state, next_statics
    return out


class _Unparsed(NesycError):
    pass


def template_reader(
    templates: TemplateSet, lenient: bool = False, warn: Callable[[str], None] | None = None
) -> StateReader:
    def read(text: str, state: set[str], statics: set[str]) -> tuple[set[str], set[str]]:
        parsed = templates.apply(text, state, statics)
        if parsed.unmatched:
            message = f"no template matches {parsed.unmatched[0]!r}; add one to the env's templates.yaml"
            if not lenient:
                raise _Unparsed(message)
            if warn:
                warn(message)
        return parsed.state, parsed.statics

    return read


def episode_examples(episode: Episode, transitions: list[Transition], source: str = "T") -> list[Example]:
    return [
        Example(
            id=f"{episode.episode}#{i}",
            source=source,
            label=int(step.affordance),
            action=t.action,
            state=t.state,
            statics=t.statics,
            next_state=t.next_state,
        )
        for i, (step, t) in enumerate(zip(episode.trajectory, transitions, strict=True))
    ]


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
    if backend not in BACKENDS:
        raise UsageError(f"unknown parser {backend!r}: choose {', '.join(BACKENDS)}")
    examples: list[Example] = []
    for episode in episodes:
        ctx = ParseContext(source_file, getattr(episode, "line", 0) or None, episode.episode)
        if backend == "facts":
            transitions = transitions_from_facts(episode, ctx)
        elif backend == "template":
            name = env or episode.env
            if not name:
                raise ctx.fail('no "env" field to choose templates; pass --env, or use --parser facts')
            templates = load_templates(name)
            try:
                transitions = transitions_from_text(
                    episode, ctx, template_reader(templates, lenient, warn), templates.parse_action
                )
            except InputError as exc:
                if exc.source is not None:
                    raise
                raise ctx.fail(exc.reason) from None
        else:
            from nesyc_cli.parsers.llm_parser import LLMParser

            parser = LLMParser(
                llm_client, load_templates(env or episode.env) if (env or episode.env) else None
            )
            transitions = transitions_from_text(episode, ctx, parser.read_state, parser.read_action)
        examples.extend(episode_examples(episode, transitions, example_source))
    return examples


def parse_instruction(text: str, env: str, known: Iterable[str] = ()) -> list[str]:
    templates = load_templates(env)
    goal = templates.parse_instruction(text, known)
    if goal is None:
        raise InputError(
            f"no instruction template of env {env} matches {text!r}; rephrase it or add a "
            "template to the env's templates.yaml"
        )
    return goal
