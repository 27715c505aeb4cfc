"""A local OpenAI-compatible chat server for tests: real HTTP on 127.0.0.1, scripted behaviour.

Each request takes the next queued Play, or asks the responder (default: an empty reply). The server
is threaded and bounded: a hung request waits at most `hang_limit` seconds and is released when the
server stops, at most `max_requests` requests are served, and it stops itself after `lifetime` seconds.

    python tests/llm_server.py rate_limit      # serve one kind of play to every request, for manual runs
    python tests/llm_server.py competent crafting   # the competent model of an env (or: confused)
"""

from __future__ import annotations

import json
import socket
import sys
import threading
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

KINDS = ("reply", "garbage", "no_choices", "missing_choices", "rate_limit", "server_error", "hang", "drop")


@dataclass(frozen=True)
class Play:
    """What the server does with one request."""

    kind: str = "reply"
    text: str = ""
    retry_after: str = "1"

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown play {self.kind!r}; one of {', '.join(KINDS)}")


def reply(text: str) -> Play:
    return Play("reply", text)


def completion(model: str, text: str, prompt_chars: int) -> dict[str, Any]:
    usage = {"prompt_tokens": prompt_chars // 4, "completion_tokens": len(text) // 4}
    usage["total_tokens"] = usage["prompt_tokens"] + usage["completion_tokens"]
    return {
        "id": "chatcmpl-test",
        "object": "chat.completion",
        "created": 0,
        "model": model,
        "choices": [{"index": 0, "message": {"role": "assistant", "content": text}, "finish_reason": "stop"}],
        "usage": usage,
    }


class LLMServer:
    def __init__(self, lifetime: float = 120.0, max_requests: int = 2000, hang_limit: float = 30.0):
        self.plays: deque[Play] = deque()
        self.responder: Callable[[dict], Play] = lambda _request: reply("")
        self.requests: list[dict] = []
        self.max_requests, self.hang_limit = max_requests, hang_limit
        self.released = threading.Event()
        self._lock = threading.Lock()
        self._httpd = ThreadingHTTPServer(("127.0.0.1", 0), _handler_for(self))
        self._httpd.daemon_threads = True
        self._thread = threading.Thread(target=self._httpd.serve_forever, daemon=True)
        self._timer = threading.Timer(lifetime, self.stop)
        self._timer.daemon = True

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self._httpd.server_address[1]}/v1"

    def start(self) -> LLMServer:
        self._thread.start()
        self._timer.start()
        return self

    def stop(self) -> None:
        self._timer.cancel()
        self.released.set()
        if self._thread.is_alive():
            self._httpd.shutdown()
        self._httpd.server_close()

    def script(self, *plays: Play) -> None:
        self.plays.extend(plays)

    def next_play(self, request: dict) -> Play | None:
        with self._lock:
            self.requests.append(request)
            if len(self.requests) > self.max_requests:
                return None
            return self.plays.popleft() if self.plays else None

    def prompts(self) -> list[str]:
        """The last user message of every request served so far."""
        return [r["messages"][-1]["content"] for r in self.requests if r.get("messages")]


# ---------------------------------------------------------------- scripted models for the baselines


def _split_top(text: str) -> list[str]:
    """Atoms of a comma-separated list, commas inside parentheses kept."""
    out, depth, current = [], 0, ""
    for char in text:
        depth += (char == "(") - (char == ")")
        if char == "," and depth == 0:
            out.append(current.strip())
            current = ""
        else:
            current += char
    return [a for a in [*out, current.strip()] if a and not a.startswith("(")]


class Competent:
    """A model that reads the state from the prompt and answers correctly: it replays the observations of
    the episode's trace through the env's templates, reads the goal from the task, plans with the env's
    expert rules (or the rules in the prompt) and answers in the format the prompt asks for."""

    def __init__(self, env_name: str):
        from nesyc_cli import asp
        from nesyc_cli.envs import load_templates
        from nesyc_cli.envs.ground_truth import expert_rules
        from nesyc_cli.parsers.goal_parser import goal_parser

        self.templates = load_templates(env_name)
        self.expert = asp.load_rules(expert_rules(env_name, "static", 0), "<competent model>")
        self.goals = goal_parser(env_name)

    def __call__(self, request: dict) -> Play:
        return reply(self.answer(request["messages"][-1]["content"]))

    def answer(self, user: str) -> str:
        if "Action rules (ASP" in user:
            return self._model_plan(user)
        if "Complete the program" in user:
            return self._program(user)
        if '"Reflection:' in user:
            return "Reflection: I should check each command's preconditions before I act."
        if '"Verdict: ok"' in user:
            return "Verdict: ok"
        trace = user.split("## Current task\n")[-1].split("\n\n")[0]  # the trace has no blank line
        plan = self._commands(*self._replay(trace))
        if "numbered plan" in user:
            return "\n".join(f"{n}. {c}" for n, c in enumerate(plan, start=1))
        first = plan[0] if plan else "look around"
        if '"Thought:' in user:
            return f"Thought: the next step towards the task is {first}.\nAction: {first}"
        return f"Action: {first}"

    def _replay(self, trace: str) -> tuple[set[str], set[str], str]:
        from nesyc_cli.agent.agent import split_task

        state: set[str] = set()
        statics: set[str] = set()
        task = ""
        for line in trace.strip().splitlines():
            if line.startswith("Your task is to: "):
                task = line[len("Your task is to: ") :]
                continue
            if line.startswith(("> ", "!")) or not line.strip():
                continue
            text, announced = split_task(line.removeprefix("Observation: "))
            parsed = self.templates.apply(text, state, statics)
            state, statics = parsed.state, parsed.statics
            task = announced or task
        return state, statics, task

    def _plan(self, program, state: set[str], statics: set[str], goal: list[str]) -> list[str]:
        from nesyc_cli.planning import planner

        return list(planner.plan(program, state, statics, goal, 30, 20.0).actions) if goal else []

    def _commands(self, state: set[str], statics: set[str], task: str) -> list[str]:
        goal = self.goals.parse(task, state | statics) or []
        actions = self._plan(self.expert, state, statics, goal)
        return [self.templates.render_action(a) or a for a in actions]

    def _program(self, user: str) -> str:
        observation = user.split("What the robot sees now:\n")[1].split("\n\nTask: ")[0]
        task = user.split("\n\nTask: ")[1].split("\n")[0]
        parsed = self.templates.apply(observation, set(), set())
        goal = self.goals.parse(task, parsed.state | parsed.statics) or []
        actions = self._plan(self.expert, parsed.state, parsed.statics, goal)
        if not actions:
            return "    pass"
        # the first call behind an assertion that does not hold yet, so its recovery runs it
        pending = next(g for g in goal if g not in parsed.state)
        lines = [f"    assert({pending}) else: {actions[0]}", *(f"    {a}" for a in actions[1:])]
        return "```python\n" + "\n".join(lines) + "\n```"

    def _model_plan(self, user: str) -> str:
        from nesyc_cli import asp

        def field(name: str) -> list[str]:
            line = next((x for x in user.splitlines() if x.startswith(name + ": ")), "")
            return _split_top(line[len(name) + 2 :])

        rules_text = user.split("\n", 1)[1].split("\nState: ")[0]
        rules_text = "\n".join(x for x in rules_text.splitlines() if x.startswith((":-", "holds", "-holds")))
        state, statics, goal = set(field("State")), set(field("Static facts")), field("Goal")
        actions = (
            self._plan(asp.load_rules(rules_text, "<prompt>"), state, statics, goal) if rules_text else []
        )
        actions = actions or self._plan(self.expert, state, statics, goal)
        return "Let me work through the rules.\nPlan:\n" + "\n".join(actions)


CONFUSED_REPLIES = (
    "I am not sure what to do here.",
    "Thought: maybe fly.\nAction: fly to the moon",
    "1. dance\n2. sing a song",
    "Plan:\nteleport(me)\nfly",
    "```python\n    assert(happy(me)) else: jump(high)\n    wave(hands)\n```",
    "Verdict: revise\nAdvice: do something else",
    "",
)


class Confused:
    """A model that answers wrongly or in a bad format, in turn."""

    def __init__(self) -> None:
        self.count = 0

    def __call__(self, request: dict) -> Play:
        self.count += 1
        return reply(CONFUSED_REPLIES[(self.count - 1) % len(CONFUSED_REPLIES)])


def _handler_for(server: LLMServer) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"

        def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 - the base class's name
            pass

        def do_POST(self) -> None:
            body = self.rfile.read(int(self.headers.get("Content-Length") or 0))
            try:
                request = json.loads(body)
            except json.JSONDecodeError:
                self._send(400, {"error": {"message": "request body is not JSON"}})
                return
            request["_authorization"] = self.headers.get("Authorization", "")
            play = server.next_play(request)
            if play is None and len(server.requests) > server.max_requests:
                self._send(503, {"error": {"message": "test server request cap reached"}})
                return
            self._play(play or server.responder(request), request)

        def _play(self, play: Play, request: dict) -> None:
            prompt_chars = sum(len(str(m.get("content", ""))) for m in request.get("messages", []))
            if play.kind == "reply":
                self._send(200, completion(request.get("model", "test"), play.text, prompt_chars))
            elif play.kind == "garbage":
                self._send(200, b"<html><body>502 Bad Gateway</body></html>")
            elif play.kind == "no_choices":
                self._send(200, {**completion(request.get("model", "test"), "", prompt_chars), "choices": []})
            elif play.kind == "missing_choices":
                self._send(200, {"id": "chatcmpl-test", "object": "chat.completion", "created": 0})
            elif play.kind == "rate_limit":
                error = {"error": {"message": "Rate limit reached", "type": "rate_limit_error"}}
                self._send(429, error, {"Retry-After": play.retry_after})
            elif play.kind == "server_error":
                self._send(500, {"error": {"message": "internal error", "type": "server_error"}})
            elif play.kind == "hang":
                server.released.wait(server.hang_limit)
                self._drop()
            else:
                self._drop()

        def _send(self, status: int, payload: dict | bytes, headers: dict[str, str] | None = None) -> None:
            data = payload if isinstance(payload, bytes) else json.dumps(payload).encode()
            self.send_response(status)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(data)))
            for name, value in (headers or {}).items():
                self.send_header(name, value)
            self.end_headers()
            try:
                self.wfile.write(data)
            except OSError:
                pass  # the client gave up first

        def _drop(self) -> None:
            self.close_connection = True
            try:
                self.connection.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass

    return Handler


def main(argv: list[str]) -> None:
    kind = argv[0] if argv else "reply"
    text = argv[1] if len(argv) > 1 else ""
    server = LLMServer(lifetime=3600.0, hang_limit=3600.0, max_requests=100_000)
    if kind == "competent":
        server.responder = Competent(text or "household")
    elif kind == "confused":
        server.responder = Confused()
    else:
        server.responder = lambda _request: Play(kind, text)
    server.start()
    print(server.url, flush=True)
    server._thread.join()


if __name__ == "__main__":
    main(sys.argv[1:])
