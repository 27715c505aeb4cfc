"""Episodes to transition examples: the part of Φ_sem every backend shares.

A backend supplies a state reader (observation text → facts) and an action reader (command → atom),
or the episode carries structured facts; either way each step becomes one `Transition`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from nesyc_cli.errors import InputError, NesycError
from nesyc_cli.formats.records import Episode, Example

StateReader = Callable[[str, set[str], set[str]], tuple[set[str], set[str]]]
ActionReader = Callable[[str], str | None]


@dataclass
class Transition:
    state: list[str]
    statics: list[str]
    action: str
    next_state: list[str]


class UnparsedText(NesycError):
    """A sentence no template or model could read; the caller adds where it was."""


class ParseContext:
    """Where an episode came from, so every complaint names FILE:LINE."""

    def __init__(self, source: str, line: int | None, episode: str):
        self.source, self.line, self.episode = source, line, episode

    def fail(self, reason: str) -> InputError:
        return InputError(f"episode {self.episode}: {reason}", self.source, self.line)


def transitions_from_facts(episode: Episode, ctx: ParseContext) -> list[Transition]:
    out = []
    for index, step in enumerate(episode.trajectory):
        if step.state is None or step.action_atom is None:
            missing = "state" if step.state is None else "action_atom"
            raise ctx.fail(
                f'trajectory step {index} has no "{missing}"; use --parser template, '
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
    episode: Episode, ctx: ParseContext, read_state: StateReader, read_action: ActionReader
) -> list[Transition]:
    """Rebuild each state from the observations so far, sentence by sentence."""
    try:
        state, statics = read_state(episode.initial_observation, set(), set())
    except UnparsedText as exc:
        raise ctx.fail(f"initial observation: {exc}") from None
    out = []
    for index, step in enumerate(episode.trajectory):
        try:
            atom = read_action(step.action)
        except UnparsedText as exc:
            raise ctx.fail(f"trajectory step {index}: {exc}") from None
        if atom is None:
            raise ctx.fail(f"trajectory step {index}: no action template matches {step.action!r}")
        try:
            next_state, next_statics = read_state(step.next_observation, state, statics)
        except UnparsedText as exc:
            raise ctx.fail(f"trajectory step {index}: {exc}") from None
        out.append(Transition(sorted(state), sorted(statics), atom, sorted(next_state)))
        state, statics = next_state, next_statics
    return out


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
