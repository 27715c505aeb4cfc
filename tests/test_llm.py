import json
import sys

import pytest

from nesyc_cli.errors import LLMError
from nesyc_cli.llm import Client, LLMConfig, describe_failure, extract_code


def _script(tmp_path, *replies):
    path = tmp_path / "replies.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in replies))
    return f"scripted:{path}"


def test_litellm_mock_response_and_disk_cache(tmp_path):
    config = LLMConfig(
        model="gpt-4o-mini", cache_dir=tmp_path / "c", extra={"mock_response": "```asp\np.\n```"}
    )
    first = Client(config)
    assert first.complete([{"role": "user", "content": "hi"}]) == "```asp\np.\n```"
    assert (first.calls, first.cache_hits) == (1, 0)
    again = Client(config)
    assert again.complete([{"role": "user", "content": "hi"}]) == "```asp\np.\n```"
    assert (again.calls, again.cache_hits) == (0, 1)
    fresh = Client(
        LLMConfig(
            model="gpt-4o-mini", cache_dir=tmp_path / "c", use_cache=False, extra={"mock_response": "other"}
        )
    )
    assert fresh.complete([{"role": "user", "content": "hi"}]) == "other"


def test_litellm_is_imported_lazily(tmp_path):
    sys.modules.pop("litellm", None)
    client = Client(LLMConfig(model=_script(tmp_path, "ok")))
    assert client.complete([{"role": "user", "content": "x"}]) == "ok"
    assert "litellm" not in sys.modules


def test_missing_key_is_one_clear_line(tmp_path, monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    client = Client(LLMConfig(model="gpt-4o-mini", cache_dir=tmp_path, num_retries=0, timeout=5))
    with pytest.raises(LLMError) as info:
        client.complete([{"role": "user", "content": "x"}])
    assert str(info.value).startswith("model gpt-4o-mini: no valid API key; set the provider's key")
    assert "\n" not in str(info.value)


def test_scripted_replies_and_timeout(tmp_path):
    client = Client(LLMConfig(model=_script(tmp_path, "one", {"reply": "two"}, {"error": "timeout"})))
    assert client.complete([]) == "one"
    assert client.complete([]) == "two"
    with pytest.raises(LLMError, match="timed out after retries"):
        client.complete([])
    with pytest.raises(LLMError, match="out of replies after 3 calls"):
        client.complete([])


def test_code_is_extracted_from_fences_and_prose():
    reply = "Sure! Here are the rules:\n```asp\n:- action(a(X),T), not p(X).\n```\nHope this helps."
    assert extract_code(reply) == ":- action(a(X),T), not p(X).\n"
    prose = "The rule is\n:- action(a(X),T), not p(X).\nand also\nholds(q(X),T+1) :- action(a(X),T).\n"
    assert extract_code(prose) == ":- action(a(X),T), not p(X).\nholds(q(X),T+1) :- action(a(X),T).\n"


def test_failures_are_described():
    class Timeout(Exception):
        pass

    assert "timed out" in describe_failure("m", Timeout("slow"))
