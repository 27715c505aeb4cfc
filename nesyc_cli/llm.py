"""The one module that talks to litellm (imported lazily, on the first real call).

One call path for any litellm model string, temperature 0 by default, a disk cache keyed by the full
request, and litellm's own retries and timeouts. A model string `scripted:FILE` replays replies from a
file instead (one JSON string, or {"error": "timeout"}, a line), for tests and offline demos.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from nesyc_cli.errors import InputError, LLMError
from nesyc_cli.formats.records import read_text

Message = dict[str, str]


def default_cache_dir() -> Path:
    root = os.environ.get("NESYC_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "nesyc"
    )
    return Path(root) / "llm"


@dataclass
class LLMConfig:
    model: str
    temperature: float = 0.0
    max_tokens: int | None = 2048
    timeout: float = 120.0
    num_retries: int = 2
    use_cache: bool = True
    cache_dir: Path = field(default_factory=default_cache_dir)
    extra: dict[str, Any] = field(default_factory=dict)

    def params(self) -> dict[str, Any]:
        out = {"temperature": self.temperature, **self.extra}
        if self.max_tokens is not None:
            out["max_tokens"] = self.max_tokens
        return out


def request_key(model: str, messages: list[Message], params: dict[str, Any]) -> str:
    blob = json.dumps({"model": model, "messages": messages, "params": params}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()


class Client:
    """Calls a model; repeated identical requests are answered from the disk cache."""

    def __init__(self, config: LLMConfig):
        self.config = config
        self.calls = 0
        self.cache_hits = 0
        self._script = (
            _Script(config.model[len("scripted:") :]) if config.model.startswith("scripted:") else None
        )

    def complete(self, messages: list[Message]) -> str:
        params = self.config.params()
        key = request_key(self.config.model, messages, params)
        cached = self._cache_path(key)
        if self.config.use_cache and self._script is None and cached.is_file():
            self.cache_hits += 1
            return json.loads(cached.read_text(encoding="utf-8"))["reply"]
        self.calls += 1
        reply = self._script.next() if self._script else self._call_litellm(messages, params)
        if self.config.use_cache and self._script is None:
            cached.parent.mkdir(parents=True, exist_ok=True)
            tmp = cached.with_suffix(".tmp")
            tmp.write_text(
                json.dumps(
                    {"model": self.config.model, "messages": messages, "params": params, "reply": reply}
                ),
                encoding="utf-8",
            )
            os.replace(tmp, cached)
        return reply

    def _cache_path(self, key: str) -> Path:
        return self.config.cache_dir / key[:2] / f"{key}.json"

    def _call_litellm(self, messages: list[Message], params: dict[str, Any]) -> str:
        os.environ.setdefault("LITELLM_LOCAL_MODEL_COST_MAP", "True")
        import litellm

        try:
            response = litellm.completion(
                model=self.config.model,
                messages=messages,
                timeout=self.config.timeout,
                num_retries=self.config.num_retries,
                **params,
            )
        except Exception as exc:  # litellm raises many provider-specific types; all become one line
            raise LLMError(describe_failure(self.config.model, exc)) from None
        content = response.choices[0].message.content
        return content or ""


def describe_failure(model: str, exc: Exception) -> str:
    name = type(exc).__name__
    text = " ".join(str(exc).split())[:300]
    if "AuthenticationError" in name or "api_key" in text.lower() or "api key" in text.lower():
        return (
            f"model {model}: no valid API key; set the provider's key (e.g. OPENAI_API_KEY) "
            f"or use a local model such as ollama/llama3 ({name})"
        )
    if "BadRequestError" in name and "provider" in text.lower():
        return f"model {model}: litellm does not know this provider; use a string like openai/gpt-4o ({text})"
    if "Timeout" in name:
        return f"model {model}: the request timed out after retries; raise --llm-timeout or try later"
    if "APIConnectionError" in name or "ConnectionError" in name:
        return f"model {model}: cannot reach the provider ({text}); check the network or the api base"
    return f"model {model}: {name}: {text}"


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
