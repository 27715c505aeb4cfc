"""Scripted models for tests/llm_server.py: a competent one that reads the prompt and answers right (the
env's true rules for the action asked about, states read with the env's templates), and a confused one
that answers with prose and rules about things that do not exist."""

from __future__ import annotations

import re

from llm_server import Play, reply

from nesyc_cli import asp
from nesyc_cli.envs import load_templates
from nesyc_cli.envs.ground_truth import expert_rules
from nesyc_cli.parsers.goal_parser import goal_parser

BACKGROUND = "1. Only objects can be moved.\n```asp\nthing(X) :- object(X).\n```"


def _fenced(lines: list[str]) -> str:
    return "```asp\n" + "\n".join(lines) + "\n```"


def _user_messages(request: dict) -> list[str]:
    return [m["content"] for m in request["messages"] if m["role"] == "user"]


class Competent:
    def __init__(self, env: str):
        self.templates = load_templates(env)
        self.rules = asp.load_rules(expert_rules(env, "static", 0)).rules
        self.goals = goal_parser(env)
        self.known: set[str] = set()  # the facts of the last observation read: the goal prompt names no types

    def __call__(self, request: dict) -> Play:
        first = _user_messages(request)[0]
        if "Make background knowledge." in first:
            return reply(BACKGROUND)
        target = re.search(r"Target action predicate:\n(\w+)", first)
        if target:
            return reply(_fenced([r.text for r in self.rules if r.action == target.group(1)]))
        if "% observation N" in first:
            return reply(self._episode(first))
        if "List the goal atoms." in first:
            instruction = first.split("Instruction:\n")[1].split("\n\n")[0]
            return reply(_fenced(self.goals.parse(instruction, self.known) or ["nothing"]))
        if "Translate this command into one ground action atom:\n" in first:  # the unbatched parser
            return reply(self.templates.parse_action(first.strip().rsplit("\n", 1)[-1]) or "nothing")
        if "Observation:\n" in first:
            state, statics = _state(
                first.split("The state before this observation was:\n")[1].split("\n\n")[0]
            )
            parsed = self.templates.apply(first.split("Observation:\n")[1], state, statics)
            self.known = parsed.state | parsed.statics
            return reply(_fenced(_atoms(parsed.state, parsed.statics)))
        return reply("I cannot help with that.")

    def _episode(self, prompt: str) -> str:
        state, statics = _state(prompt.split("was:\n")[1].split("\n\nAn agent's episode")[0])
        lines = []
        for kind, number, text in re.findall(r"^(observation|action) (\d+): (.*)$", prompt, re.M):
            lines.append(f"% {kind} {number}")
            if kind == "action":
                lines.append(self.templates.parse_action(text) or "nothing")
            else:
                parsed = self.templates.apply(text, state, statics)
                lines += sorted(parsed.state - state) + [f"-{a}" for a in sorted(state - parsed.state)]
                lines += [f"static {s}" for s in sorted(parsed.statics - statics)]
                state, statics = parsed.state, parsed.statics
        self.known = state | statics
        return _fenced(lines)


def _state(text: str) -> tuple[set[str], set[str]]:
    lines = [ln.strip() for ln in text.splitlines() if ln.strip() and ln.strip() != "(nothing yet)"]
    statics = {ln[len("static ") :] for ln in lines if ln.startswith("static ")}
    return {ln for ln in lines if not ln.startswith("static ")}, statics


def _atoms(state: set[str], statics: set[str]) -> list[str]:
    return sorted(state) + [f"static {s}" for s in sorted(statics)]


def confused(request: dict) -> Play:
    """Prose, an unknown predicate, a wrong arity and a rule about another action, whatever it is asked."""
    return reply(
        "Let me think. The room looks nice.\n```asp\n:- action(fly(X),T), wings(X).\n"
        ":- action(go_to(R),T), holds(robot_at(R,R),T).\nholds(happy,T+1) :- action(sing,T).\n```"
    )
