"""The one module that talks to litellm (imported lazily, on the first real call).

One call path for any litellm model string, temperature 0 by default, and a disk cache keyed by the full
request (api base included). Retries are our own, not litellm's: rate limits, server errors, dropped
connections and timeouts are retried with backoff (honouring Retry-After); every failure becomes one
line. A Client also keeps a budget (requests and seconds per command) and stops calling the model after
three failed requests in a row, so a hung or broken model costs one call's retries, not every call's. A model string `scripted:FILE` replays replies
from a file instead (one JSON string, or {"error": "timeout"}, a line), for tests and offline demos.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from nesyc_cli.errors import InputError, LLMError, UsageError
from nesyc_cli.formats.records import read_text

Message = dict[str, str]

MAX_REPLY_CHARS = 100_000  # ~25k tokens: far above any max_tokens we ask for, far below what hurts
FAILED_REQUESTS_BEFORE_STOP = 3  # in a row, across calls: the model is down, not unlucky
_RESERVED_OPTIONS = {"model", "messages", "timeout", "num_retries", "max_retries", "api_base", "stream"}


def default_cache_dir() -> Path:
    root = os.environ.get("NESYC_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "nesyc"
    )
    return Path(root) / "llm"


def default_backoff() -> float:
    """Seconds before the first retry (then doubled); NESYC_LLM_BACKOFF overrides, e.g. 0 in tests."""
    try:
        return max(0.0, float(os.environ.get("NESYC_LLM_BACKOFF", "1")))
    except ValueError:
        raise UsageError("NESYC_LLM_BACKOFF must be a number of seconds") from None


@dataclass
class LLMConfig:
    model: str
    temperature: float = 0.0
    max_tokens: int | None = 2048
    timeout: float = 60.0
    num_retries: int = 2
    backoff: float = field(default_factory=default_backoff)
    max_wait: float = 30.0
    api_base: str | None = None
    max_calls: int | None = 1000
    max_seconds: float | None = 600.0
    use_cache: bool = True
    cache_dir: Path = field(default_factory=default_cache_dir)
    extra: dict[str, Any] = field(default_factory=dict)

    def params(self) -> dict[str, Any]:
        out = {"temperature": self.temperature, **self.extra}
        if self.max_tokens is not None:
            out.setdefault("max_tokens", self.max_tokens)
        return out


def provider_options(pairs: list[str]) -> dict[str, Any]:
    """KEY=VALUE strings as litellm keyword arguments; VALUE is read as JSON when it is JSON."""
    out: dict[str, Any] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        key = key.strip()
        if not sep or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", key):
            raise UsageError(f"--llm-option {pair!r}: write KEY=VALUE, e.g. --llm-option top_p=0.9")
        if key in _RESERVED_OPTIONS:
            raise UsageError(f"--llm-option {key}: nesyc sets this itself; use its own option instead")
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value
    return out


def request_key(
    model: str, messages: list[Message], params: dict[str, Any], api_base: str | None = None
) -> str:
    request: dict[str, Any] = {"model": model, "messages": messages, "params": params}
    if api_base is not None:
        request["api_base"] = api_base
    blob = json.dumps(request, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()


@dataclass
class Usage:
    """What a command's model calls cost: requests sent, replies from the cache, tokens and, where
    litellm knows the model's price, dollars (None when it does not)."""

    model: str = ""
    calls: int = 0
    cache_hits: int = 0
    requests: int = 0
    prompt_tokens: int = 0
    completion_tokens: int = 0
    cost: float | None = None

    def __add__(self, other: Usage) -> Usage:
        costs = [c for c in (self.cost, other.cost) if c is not None]
        return Usage(
            self.model or other.model,
            self.calls + other.calls,
            self.cache_hits + other.cache_hits,
            self.requests + other.requests,
            self.prompt_tokens + other.prompt_tokens,
            self.completion_tokens + other.completion_tokens,
            sum(costs) if costs else None,
        )

    def to_json(self) -> dict[str, Any]:
        """The `"llm"` object of a command's --json output."""
        return {
            "model": self.model,
            "calls": self.calls,
            "cache_hits": self.cache_hits,
            "requests": self.requests,
            "prompt_tokens": self.prompt_tokens,
            "completion_tokens": self.completion_tokens,
            "cost_usd": None if self.cost is None else round(self.cost, 6),
        }

    def line(self) -> str:
        """One line for stderr: `model M: 3 calls (1 from cache), 2 requests, 900 prompt + 40 completion
        tokens, $0.0012` (or `cost unknown` when litellm has no price for the model)."""
        price = "cost unknown" if self.cost is None else f"${self.cost:.4f}"
        return (
            f"model {self.model}: {self.calls} calls ({self.cache_hits} from cache), {self.requests} "
            f"requests, {self.prompt_tokens} prompt + {self.completion_tokens} completion tokens, {price}"
        )


def report_usage(client: Client | None) -> dict[str, Any] | None:
    """Say what the client's calls cost on stderr; the same as JSON (None without a model)."""
    if client is None:
        return None
    from nesyc_cli.console import info

    usage = client.usage()
    info(usage.line())
    return usage.to_json()


class _Failure(Exception):
    """One failed request: its one-line description and whether trying again may help."""

    def __init__(self, message: str, transient: bool, fatal: bool = False, wait: float | None = None):
        super().__init__(message)
        self.transient, self.fatal, self.wait = transient, fatal, wait


class Client:
    """Calls a model; repeated identical requests are answered from the disk cache."""

    def __init__(self, config: LLMConfig, warn: Callable[[str], None] | None = None):
        self.config = config
        self.calls = 0
        self.cache_hits = 0
        self.requests = 0
        self.tokens_in = 0
        self.tokens_out = 0
        self.cost: float | None = None
        self.seconds = 0.0
        self.failed_in_a_row = 0
        self.stopped: str | None = None
        self._warn = warn
        self._script = (
            _Script(config.model[len("scripted:") :]) if config.model.startswith("scripted:") else None
        )

    def complete(self, messages: list[Message], usable: Callable[[str], bool] | None = None) -> str:
        """The reply to `messages`; it is cached only when it is non-empty and `usable` accepts it."""
        params = self.config.params()
        key = request_key(self.config.model, messages, params, self.config.api_base)
        cached = self._cache_path(key)
        caching = self.config.use_cache and self._script is None
        if caching and cached.is_file():
            self.cache_hits += 1
            return json.loads(cached.read_text(encoding="utf-8"))["reply"]
        if self.stopped:
            raise LLMError(self.stopped)
        self.calls += 1
        reply = self._script.next() if self._script else self._call_with_retries(messages, params)
        if caching and reply.strip() and (usable is None or usable(reply)):
            self._store(cached, messages, params, reply)
        return reply

    def usage(self) -> Usage:
        """Requests, tokens and cost so far (see Usage)."""
        return Usage(
            self.config.model,
            self.calls + self.cache_hits,
            self.cache_hits,
            self.requests,
            self.tokens_in,
            self.tokens_out,
            self.cost,
        )

    def _store(self, path: Path, messages: list[Message], params: dict[str, Any], reply: str) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        record = {"model": self.config.model, "api_base": self.config.api_base, "messages": messages}
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps({**record, "params": params, "reply": reply}), encoding="utf-8")
        os.replace(tmp, path)

    def _cache_path(self, key: str) -> Path:
        return self.config.cache_dir / key[:2] / f"{key}.json"

    def _call_with_retries(self, messages: list[Message], params: dict[str, Any]) -> str:
        last = self.config.num_retries
        for attempt in range(last + 1):
            self._check_budget()
            started = time.monotonic()
            try:
                reply = self._request(messages, params)
            except _Failure as failure:
                self.seconds += time.monotonic() - started
                self.failed_in_a_row += 1
                if failure.fatal or self.failed_in_a_row >= FAILED_REQUESTS_BEFORE_STOP:
                    why = "" if failure.fatal else f" after {self.failed_in_a_row} failed requests in a row"
                    self.stopped = f"{failure}; stopped calling the model{why}"
                    raise LLMError(self.stopped) from None
                if not failure.transient or attempt == last:
                    raise LLMError(str(failure)) from None
                delay = self._delay(failure, attempt)
                self._check_budget(delay, str(failure))
                self._say(f"warning: {failure}; retry {attempt + 1}/{last} in {delay:g} s")
                time.sleep(delay)
                self.seconds += delay
                continue
            self.seconds += time.monotonic() - started
            self.failed_in_a_row = 0
            return reply
        raise AssertionError("unreachable: the last attempt returns or raises")

    def _delay(self, failure: _Failure, attempt: int) -> float:
        if failure.wait is not None:
            return min(failure.wait, self.config.max_wait)
        return min(self.config.backoff * 2**attempt, self.config.max_wait)

    def _check_budget(self, upcoming: float = 0.0, last_failure: str | None = None) -> None:
        limit_calls, limit_seconds = self.config.max_calls, self.config.max_seconds
        if limit_calls is not None and self.requests >= limit_calls:
            spent = (
                f"the budget of {limit_calls} model requests for this command is spent; raise --llm-max-calls"
            )
        elif limit_seconds is not None and self.seconds + upcoming >= limit_seconds:
            spent = (
                f"the budget of {limit_seconds:g} s of model time for this command is spent; "
                "raise --llm-max-seconds"
            )
        else:
            return
        self.stopped = f"model {self.config.model}: {spent}" + (
            f" (last failure: {last_failure})" if last_failure else ""
        )
        raise LLMError(self.stopped)

    def _timeout(self) -> float:
        if self.config.max_seconds is None:
            return self.config.timeout
        return max(0.1, min(self.config.timeout, self.config.max_seconds - self.seconds))

    def _say(self, message: str) -> None:
        if self._warn is not None:
            self._warn(message)
        else:
            from nesyc_cli.console import info

            info(message)

    def _request(self, messages: list[Message], params: dict[str, Any]) -> str:
        os.environ.setdefault("LITELLM_LOCAL_MODEL_COST_MAP", "True")
        import litellm

        litellm.suppress_debug_info = True  # its "Give Feedback" banner goes to stdout, which is data
        options = {"api_base": self.config.api_base} if self.config.api_base else {}
        timeout = self._timeout()
        self.requests += 1
        try:
            with contextlib.redirect_stdout(sys.stderr):
                response = litellm.completion(
                    model=self.config.model,
                    messages=messages,
                    timeout=timeout,
                    num_retries=0,
                    max_retries=0,
                    **options,
                    **params,
                )
        except Exception as exc:  # litellm raises many provider-specific types; each becomes one line
            raise classify_failure(self.config.model, self.config.api_base, timeout, exc) from None
        return self._content(response)

    def _content(self, response: Any) -> str:
        model = self.config.model
        usage = getattr(response, "usage", None)
        self.tokens_in += int(getattr(usage, "prompt_tokens", 0) or 0)
        self.tokens_out += int(getattr(usage, "completion_tokens", 0) or 0)
        self._add_cost(response)
        choices = getattr(response, "choices", None) or []
        if not choices:
            raise _Failure(
                f"model {model}: malformed reply: no choices; check that the api base serves an "
                "OpenAI-compatible chat API",
                transient=False,
            )
        content = getattr(getattr(choices[0], "message", None), "content", None) or ""
        if len(content) > MAX_REPLY_CHARS:
            raise _Failure(
                f"model {model}: the reply has {len(content)} characters, more than the {MAX_REPLY_CHARS} "
                "nesyc reads; lower max_tokens or check the model",
                transient=False,
            )
        return content

    def _add_cost(self, response: Any) -> None:
        import litellm

        try:
            cost = float(litellm.completion_cost(completion_response=response))
        except Exception:  # litellm raises for any model it has no price for; the cost stays unknown
            return
        self.cost = (self.cost or 0.0) + cost


def _chain(exc: BaseException) -> list[BaseException]:
    out: list[BaseException] = []
    current: BaseException | None = exc
    while current is not None and len(out) < 10:
        out.append(current)
        current = current.__cause__ or current.__context__
    return out


def _retry_after(exc: BaseException) -> float | None:
    for error in _chain(exc):
        headers = getattr(error, "litellm_response_headers", None) or getattr(
            getattr(error, "response", None), "headers", None
        )
        value = headers.get("retry-after") if headers is not None else None
        if value is not None:
            try:
                return max(0.0, float(value))
            except ValueError:
                return None  # an HTTP date; the normal backoff is close enough
    return None


def classify_failure(model: str, api_base: str | None, timeout: float, exc: Exception) -> _Failure:
    """One line for a failed request, and whether it is worth retrying."""
    names = {type(e).__name__ for e in _chain(exc)}
    text = " ".join(str(exc).split())[:300]
    where = api_base or "the provider"
    status = getattr(exc, "status_code", None)
    lowered = text.lower()
    if "AuthenticationError" in names or "api_key" in lowered or "api key" in lowered:
        return _Failure(
            f"model {model}: no valid API key; set the provider's key (e.g. OPENAI_API_KEY) "
            f"or use a local model such as ollama/llama3 ({type(exc).__name__})",
            transient=False,
            fatal=True,
        )
    if "BadRequestError" in names and "provider" in lowered:
        return _Failure(
            f"model {model}: litellm does not know this provider; use a string like openai/gpt-4o ({text})",
            transient=False,
            fatal=True,
        )
    if names & {"Timeout", "APITimeoutError", "TimeoutException", "ReadTimeout", "ConnectTimeout"}:
        return _Failure(
            f"model {model}: no reply from {where} within {timeout:g} s; raise --llm-timeout or check "
            "the server",
            transient=True,
        )
    if "RateLimitError" in names or status == 429:
        return _Failure(
            f"model {model}: rate-limited by {where} (HTTP 429); wait, or lower the request rate",
            transient=True,
            wait=_retry_after(exc),
        )
    if names & {"ConnectionRefusedError", "ConnectError"}:
        return _Failure(
            f"model {model}: cannot connect to {where} (connection refused); check --api-base and that "
            "the server runs",
            transient=True,
        )
    if names & {"APIConnectionError", "RemoteProtocolError", "ConnectionResetError", "ReadError"}:
        return _Failure(
            f"model {model}: the connection to {where} dropped before a reply; check the server",
            transient=True,
        )
    if "JSONDecodeError" in names or "no 'choices'" in text:
        return _Failure(
            f"model {model}: malformed reply from {where}: not a chat completion; check that --api-base "
            "serves an OpenAI-compatible chat API",
            transient=False,
        )
    if isinstance(status, int) and status >= 500:
        return _Failure(
            f"model {model}: {where} failed with HTTP {status}; try later or check the server",
            transient=True,
        )
    if "NotFoundError" in names or status == 404:
        return _Failure(
            f"model {model}: {where} does not serve this model or path (HTTP 404); check the model "
            "string and --api-base",
            transient=False,
            fatal=True,
        )
    return _Failure(f"model {model}: {type(exc).__name__}: {text}", transient=False)


class _Script:
    """Replies read from a file: JSONL of strings or {"reply": ...}/{"error": "timeout"|"..."} objects."""

    def __init__(self, path: str):
        self.path = path
        lines = read_text(path).splitlines()
        self.replies: list[Any] = []
        for number, line in enumerate(lines, start=1):
            if not line.strip():
                continue
            try:
                self.replies.append(json.loads(line))
            except json.JSONDecodeError as exc:
                raise InputError(f"invalid JSON: {exc.msg}", path, number) from None
        self.position = 0

    def next(self) -> str:
        if self.position >= len(self.replies):
            raise LLMError(f"scripted model {self.path}: out of replies after {self.position} calls")
        reply = self.replies[self.position]
        self.position += 1
        if isinstance(reply, dict) and "error" in reply:
            kind = reply["error"]
            if kind == "timeout":
                raise LLMError(
                    f"model scripted:{self.path}: the request timed out after retries; "
                    "raise --llm-timeout or try later"
                )
            raise LLMError(f"model scripted:{self.path}: {kind}")
        if isinstance(reply, dict):
            reply = reply.get("reply", "")
        if not isinstance(reply, str):
            raise LLMError(f"scripted model {self.path}: reply {self.position} is not a string")
        return reply


def extract_code(reply: str) -> str:
    """The ASP code in a reply: fenced blocks when there are any, otherwise the lines that look like rules."""
    blocks = re.findall(r"```[a-zA-Z]*\s*\n(.*?)```", reply, re.S)
    if blocks:
        return "\n".join(b.strip() for b in blocks) + "\n"
    keep = [
        line
        for line in reply.splitlines()
        if re.match(r"^\s*(:-|-?[a-z_][A-Za-z0-9_]*\(.*\)\s*(:-|\.)|%)", line)
    ]
    return "\n".join(keep) + ("\n" if keep else "")
