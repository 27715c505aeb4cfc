"""What the LLM baselines share: an episode seen as text (the observations and the commands sent), a
budget of model calls per episode, reading commands out of replies, and the episode's result in the
shape nesyc's own agent reports.

The baselines read only the observation text and the success flag, like the NeSyC agent; `info["goal"]`
and `info["facts"]` are read after the episode, to score it."""

from __future__ import annotations

import re
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

from nesyc_cli import asp
from nesyc_cli.agent.agent import AgentConfig, EpisodeResult, Reporter, split_task
from nesyc_cli.agent.metrics import goal_conditions, step_match
from nesyc_cli.baselines import prompts
from nesyc_cli.baselines.retrieval import Retriever, top_k
from nesyc_cli.errors import LLMError
from nesyc_cli.formats.records import Episode, Step
from nesyc_cli.templates import TemplateSet

HEADER = "## Current task"  # the prompts' marker before the episode's own trace
NO_ACTION = "! Your reply had no line 'Action: <command>'; nothing was executed."
_ACTION = re.compile(r"^\s*(?:>\s*)?(?:action|act)\s*:\s*(.+?)\s*$", re.I | re.M)
_NUMBERED = re.compile(r"^\s*(?:step\s*)?\d+\s*[.):]\s*(.+?)\s*$", re.I | re.M)


class OutOfCalls(Exception):
    """The episode's budget of model calls is spent."""


def clean_command(text: str) -> str:
    """A command as a model may dress it: `> "go to shelf 1".` is go to shelf 1."""
    text = text.strip().rstrip(".").strip("`'\"* ").removeprefix(">").strip()
    return text.rstrip(".").strip("`'\"* ")


def action_line(reply: str) -> str | None:
    """The command of the last `Action: ...` line of a reply, if any."""
    found = [clean_command(m) for m in _ACTION.findall(reply)]
    found = [c for c in found if c]
    return found[-1] if found else None


def numbered_lines(reply: str) -> list[str]:
    """The commands of a numbered plan ("1. go to shelf 1")."""
    return [c for c in (clean_command(m) for m in _NUMBERED.findall(reply)) if c]


def command_forms(templates: TemplateSet) -> str:
    forms = dict.fromkeys(t.pattern for t in templates.actions)
    return "\n".join(f"- {f}" for f in forms)


@dataclass
class Trace:
    """One attempt at a task as the model sees it: the task, the first observation, then each command and
    what the world answered (lines starting with `!` are the harness's notes, not the world's)."""

    instruction: str
    observation: str
    turns: list[tuple[str, str]] = field(default_factory=list)

    def text(self) -> str:
        lines = [f"Your task is to: {self.instruction}", f"Observation: {self.observation}"]
        for command, answer in self.turns:
            lines += [f"> {command}", answer] if command else [answer]
        return "\n".join(lines)

    @property
    def last_observation(self) -> str:
        answers = [a for c, a in self.turns if c]
        return answers[-1] if answers else self.observation


class EpisodeRun:
    """One attempt in the env: every command goes through `step`, which logs it."""

    def __init__(self, env, seed: int, templates: TemplateSet, max_steps: int):
        self.env, self.templates, self.max_steps = env, templates, max_steps
        observation, self.info = env.reset(seed=seed)
        observation, announced = split_task(observation)
        self.trace = Trace(announced or self.info.get("instruction", ""), observation)
        self.task = self.trace.instruction  # the task now: a goal change announces a new one
        self.initial_observation = observation
        self.reference = list(self.info.get("reference_plan_atoms") or [])
        self.steps: list[Step] = []
        self.ended = False
        self.announced = False
        self.failed = 0

    @property
    def done(self) -> bool:
        return self.ended or len(self.steps) >= self.max_steps

    def step(self, command: str) -> bool:
        """Send one command; whether it succeeded."""
        before = self.trace.last_observation
        observation, _reward, terminated, truncated, self.info = self.env.step(command)
        success = bool(self.info.get("success", True))
        _text, announced = split_task(observation)
        atom = self.templates.parse_action(command)
        self.steps.append(Step(before, command, success, observation, action_atom=atom))
        self.trace.turns.append((command, observation))
        self.announced = announced is not None
        self.task = announced or self.task
        self.ended = terminated or truncated
        self.failed += not success
        return success

    def note(self, text: str) -> None:
        self.trace.turns.append(("", text))

    @property
    def succeeded(self) -> bool:
        met, total = goal_conditions(self.info.get("goal", []), self.info.get("facts", []))
        return total > 0 and met == total


class TextAgent:
    """An LLM baseline acting on the observation text. Subclasses write `attempt`."""

    method = ""
    calls_per_step = 1  # model calls one step costs; the episode's budget is this times max_steps, plus slack
    extra_calls = 2
    ended_note = "the model stopped"  # why an episode that neither succeeded nor ran out ended

    def __init__(
        self,
        env_name: str,
        config: AgentConfig,
        client,
        experiences: Sequence[Episode],
        say: Reporter | None = None,
    ):
        from nesyc_cli.envs import load_templates

        self.env_name, self.config, self.client = env_name, config, client
        self.say = say or Reporter()
        self.templates = load_templates(env_name)
        self.retriever = Retriever(experiences, top_k(env_name))
        self.commands = command_forms(self.templates)
        self.rules, self.rules_text = asp.Program([]), ""
        self.calls = 0
        self.budget = 0
        self.replans = 0

    def run_episode(self, env, seed: int, episode_id: str) -> EpisodeResult:
        started = time.perf_counter()
        self.calls, self.replans = 0, 0
        self.budget = self.calls_per_step * self.config.max_steps + self.extra_calls
        run = EpisodeRun(env, seed, self.templates, self.config.max_steps)
        note = ""
        try:
            run = self.attempt(env, seed, run)
        except OutOfCalls:
            note = f"spent its {self.budget} model calls"
        except LLMError as error:
            if self.client.stopped:
                raise
            note = str(error)
        if not run.succeeded and not note:
            note = "the step budget ran out" if len(run.steps) >= run.max_steps else self.ended_note
        return self._result(run, episode_id, seed, started, note)

    def attempt(self, env, seed: int, run: EpisodeRun) -> EpisodeRun:
        raise NotImplementedError

    def ask(self, prompt: str, part: str, **fields: str) -> str:
        if self.calls >= self.budget:
            raise OutOfCalls
        self.calls += 1
        return self.client.complete(prompts.messages(prompt, part, **fields))

    def experiences(self, run: EpisodeRun) -> str:
        return self.retriever.render(f"{run.task} {run.trace.last_observation}")

    def _result(
        self, run: EpisodeRun, episode_id: str, seed: int, started: float, note: str
    ) -> EpisodeResult:
        info = run.info
        met, total = goal_conditions(info.get("goal", []), info.get("facts", []))
        executed = [s.action_atom or s.action for s in run.steps]
        goal = sorted(info.get("goal", []))
        return EpisodeResult(
            episode=episode_id,
            seed=seed,
            success=total > 0 and met == total,
            goal_conditions=met / total if total else 0.0,
            step_score=step_match(executed, run.reference),
            steps=len(run.steps),
            failed_actions=run.failed,
            refinements=0,
            replans=self.replans,
            rules_before=0,
            rules_after=0,
            seconds=time.perf_counter() - started,
            note=note,
            bitten=bool(info.get("bitten", False)),
            log=Episode(
                episode=episode_id,
                instruction=run.task,
                initial_observation=run.initial_observation,
                trajectory=run.steps,
                env=self.env_name,
                goal=goal,
                extra={"method": self.method, "seed": seed},
            ),
        )
