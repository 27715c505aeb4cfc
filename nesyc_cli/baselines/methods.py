"""The LLM baselines of the paper's Tables 1 and 2 (appendix "Baselines"): LLM-planner, ReAct, Reflexion,
AutoGen and ProgPrompt, each an `attempt` at one episode over the text of the env."""

from __future__ import annotations

import re

from nesyc_cli.baselines.text_agent import NO_ACTION, EpisodeRun, TextAgent, action_line, numbered_lines
from nesyc_cli.logic.terms import TermSyntaxError, parse_atom

REFLEXION_TRIALS = 3
SHOWN_REFLECTIONS = 3


class LLMPlanner(TextAgent):
    """A whole plan at once; a new plan after a failed command, a new task, or a plan that ran out."""

    method = "llm-planner"

    def attempt(self, env, seed: int, run: EpisodeRun) -> EpisodeRun:
        plan: list[str] = []
        while not run.done:
            if not plan:
                self.replans += 1
                reply = self.ask(
                    "llm_planner",
                    "plan",
                    commands=self.commands,
                    experiences=self.experiences(run),
                    trace=run.trace.text(),
                )
                plan = numbered_lines(reply)
                if not plan:
                    run.note("! Your reply had no numbered plan; nothing was executed.")
                continue
            if not run.step(plan.pop(0)) or run.announced:
                plan = []
        return run


class ReAct(TextAgent):
    """A thought and one command per model call."""

    method = "react"

    def attempt(self, env, seed: int, run: EpisodeRun, reflections: str = "") -> EpisodeRun:
        while not run.done:
            reply = self.ask(
                "react",
                "act",
                commands=self.commands,
                experiences=self.experiences(run),
                reflections=reflections,
                trace=run.trace.text(),
            )
            command = action_line(reply)
            if command is None:
                run.note(NO_ACTION)
            else:
                run.step(command)
        return run


class Reflexion(ReAct):
    """ReAct attempts at the same task (the env reset with the same seed); after each failed attempt the
    model reflects on it, and the reflections go into the next attempt's prompt."""

    method = "reflexion"
    calls_per_step = REFLEXION_TRIALS
    extra_calls = REFLEXION_TRIALS

    def attempt(self, env, seed: int, run: EpisodeRun, reflections: str = "") -> EpisodeRun:
        from nesyc_cli.baselines import prompts

        memory: list[str] = []
        for trial in range(REFLEXION_TRIALS):
            if trial:
                run = EpisodeRun(env, seed, self.templates, self.config.max_steps)
            shown = "\n".join(f"- {m}" for m in memory[-SHOWN_REFLECTIONS:])
            text = prompts.load("reflexion")["memory"].format(reflections=shown) if memory else ""
            run = super().attempt(env, seed, run, text)
            if run.succeeded or trial == REFLEXION_TRIALS - 1:
                break
            reply = self.ask("reflexion", "reflect", trace=run.trace.text())
            memory.append(_reflection(reply))
            self.replans += 1
        return run


def _reflection(reply: str) -> str:
    match = re.search(r"reflection\s*:\s*(.+)", reply, re.I | re.S)
    text = " ".join((match.group(1) if match else reply).split())
    return text[:600] or "(no reflection)"


class AutoGen(TextAgent):
    """Per step, a reasoner proposes, a grounding agent holding the expert knowledge checks, and an actor
    names the command."""

    method = "autogen"
    calls_per_step = 3

    def __init__(self, *args, knowledge: str = "", **kwargs):
        super().__init__(*args, **kwargs)
        self.knowledge = knowledge

    def attempt(self, env, seed: int, run: EpisodeRun) -> EpisodeRun:
        while not run.done:
            trace = run.trace.text()
            proposal = self.ask(
                "autogen",
                "reasoner",
                commands=self.commands,
                experiences=self.experiences(run),
                trace=trace,
            ).strip()
            verdict = self.ask(
                "autogen", "grounding", knowledge=self.knowledge, trace=trace, proposal=proposal
            ).strip()
            final = self.ask("autogen", "actor", trace=trace, proposal=proposal, verdict=verdict)
            command = action_line(final) or action_line(proposal)
            if command is None:
                run.note(NO_ACTION)
            else:
                run.step(command)
        return run


class ProgPrompt(TextAgent):
    """One program for the task, run line by line: `assert(F) else: A` runs A first when F does not hold in
    the state the observations describe. No re-planning: a failed call is passed over."""

    method = "progprompt"
    calls_per_step = 0
    extra_calls = 1
    ended_note = "the program ended before the goal"

    def __init__(self, *args, skills: str = "", **kwargs):
        super().__init__(*args, **kwargs)
        self.skills = skills

    def attempt(self, env, seed: int, run: EpisodeRun) -> EpisodeRun:
        reply = self.ask(
            "progprompt",
            "program",
            skills=self.skills,
            examples=self._examples(run),
            observation=run.trace.observation,
            task=run.task,
            function=_function_name(run.task),
        )
        self.replans = 1
        state, statics = self._read(run.trace.observation, set(), set())
        for line in program_lines(reply):
            if run.done:
                break
            kind, call, recovery = line
            if kind == "assert":
                if _holds(call, state | statics) or not recovery:
                    continue
                call = recovery
            run.step(self.templates.render_action(call) or call)
            state, statics = self._read(run.trace.last_observation, state, statics)
        return run

    def _read(self, text: str, state: set[str], statics: set[str]) -> tuple[set[str], set[str]]:
        parsed = self.templates.apply(text, state, statics)
        return parsed.state, parsed.statics

    def _examples(self, run: EpisodeRun) -> str:
        out = []
        for episode in self.retriever.retrieve(f"{run.task} {run.trace.observation}"):
            calls = [
                s.action_atom or self.templates.parse_action(s.action) or s.action
                for s in episode.trajectory
                if s.affordance
            ]
            body = "\n".join(f"    {c}" for c in calls) or "    pass"
            out.append(f"def {_function_name(episode.instruction)}():\n{body}")
        return "\n\n".join(out) or "(none)"


def _function_name(task: str) -> str:
    return "_".join(re.findall(r"[a-z0-9]+", task.lower())) or "task"


_ASSERT = re.compile(r"^assert\s*\(?\s*(.+?)\s*\)?\s*(?:else\s*:\s*(.+))?$")


def program_lines(reply: str) -> list[tuple[str, str, str]]:
    """(kind, atom, recovery) per line of the program in a reply: "assert" lines and "call" lines."""
    blocks = re.findall(r"```[a-zA-Z]*\s*\n(.*?)```", reply, re.S)
    out = []
    for raw in ("\n".join(blocks) if blocks else reply).splitlines():
        line = raw.split("#", 1)[0].strip().rstrip(";")
        if not line or line.startswith("def "):
            continue
        match = _ASSERT.match(line)
        if match:
            out.append(("assert", _balanced(match.group(1)), (match.group(2) or "").strip()))
        elif _is_atom(line):
            out.append(("call", line, ""))
    return out


def _balanced(text: str) -> str:
    """`at(o,r)` from the regex's lazy capture, which may leave a `)` off or on."""
    while text.count("(") > text.count(")"):
        text += ")"
    while text.count(")") > text.count("(") and text.endswith(")"):
        text = text[:-1]
    return text


def _is_atom(text: str) -> bool:
    try:
        parse_atom(text)
    except TermSyntaxError:
        return False
    return True


def _holds(fact: str, facts: set[str]) -> bool:
    negated = fact.startswith("not ")
    text = fact[4:].strip() if negated else fact
    try:
        canonical = str(parse_atom(text))
    except TermSyntaxError:
        return False
    return (canonical in facts) != negated
