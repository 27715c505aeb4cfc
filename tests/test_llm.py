"""The model path: the Client's retries, limits and cache, and the commands that use a model, through real
HTTP to a local OpenAI-compatible server (tests/llm_server.py). The scripted fake covers what needs no server."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from llm_server import Play, reply

from nesyc_cli import asp
from nesyc_cli.cli import app
from nesyc_cli.errors import LLMError, UsageError
from nesyc_cli.formats.records import read_examples
from nesyc_cli.induction.lifting import Schema
from nesyc_cli.induction.llm_generator import MAX_BACKGROUND_CHARS, LLMGenerator
from nesyc_cli.induction.pool import Guidance
from nesyc_cli.llm import MAX_REPLY_CHARS, Client, LLMConfig, extract_code, provider_options

ROOT = Path(__file__).parents[1]
GOLDEN = Path(__file__).parent / "data" / "golden"
EXAMPLES = str(GOLDEN / "examples.jsonl")
EXPERIENCES = str(GOLDEN / "experiences.jsonl")
TEMPLATES = str(GOLDEN / "templates.yaml")
PICK_UP_RULE = ":- action(pick_up(O,L),T), not holds(at(O,L),T)."
MESSAGES = [{"role": "user", "content": "hi"}]


def _script(tmp_path, *replies):
    path = tmp_path / "replies.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in replies))
    return f"scripted:{path}"


def _client(server, tmp_path, **config):
    warnings: list[str] = []
    settings = {"timeout": 1.0, "api_base": server.url, "cache_dir": tmp_path / "cache", **config}
    return Client(LLMConfig(model="openai/test", **settings), warn=warnings.append), warnings


def _llm_args(server, *more):
    return ["--llm", "openai/test", "--api-base", server.url, "--llm-timeout", "1", *more]


def _fenced(*rules):
    return "```asp\n" + "\n".join(rules) + "\n```"


def _last_user_message(request):
    return request["messages"][-1]["content"]


# ---------------------------------------------------------------- offline: scripted and mock replies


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
    # A fresh interpreter: popping litellm from this process's sys.modules lets litellm's own worker
    # threads, still running from earlier tests, import it back mid-test (the flake seen in full runs).
    code = (
        "import sys\n"
        "from nesyc_cli.llm import Client, LLMConfig\n"
        f"client = Client(LLMConfig(model={_script(tmp_path, 'ok')!r}))\n"
        "assert client.complete([{'role': 'user', 'content': 'x'}]) == 'ok'\n"
        "print('litellm' in sys.modules)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert result.stdout == "False\n"


def test_missing_key_is_one_clear_line(tmp_path, monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    client = Client(LLMConfig(model="gpt-4o-mini", cache_dir=tmp_path, num_retries=0, timeout=5))
    with pytest.raises(LLMError) as info:
        client.complete([{"role": "user", "content": "x"}])
    assert str(info.value).startswith("model gpt-4o-mini: no valid API key; set the provider's key")
    assert "\n" not in str(info.value)
    with pytest.raises(LLMError, match="stopped calling the model"):
        client.complete([{"role": "user", "content": "x"}])  # a missing key does not get better
    assert client.requests == 1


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


def test_provider_options_are_json_or_text():
    assert provider_options(["top_p=0.9", 'stop=["```"]', "user=nesyc"]) == {
        "top_p": 0.9,
        "stop": ["```"],
        "user": "nesyc",
    }
    with pytest.raises(UsageError, match="write KEY=VALUE"):
        provider_options(["top_p"])
    with pytest.raises(UsageError, match="--llm-option api_base: nesyc sets this itself"):
        provider_options(["api_base=http://127.0.0.1:1"])


def test_cli_model_defaults_are_the_clients():
    from nesyc_cli.cli import options

    config = LLMConfig(model="m")
    cli = (options.LLM_TIMEOUT.default, options.LLM_MAX_CALLS.default, options.LLM_MAX_SECONDS.default)
    assert cli == (config.timeout, config.max_calls, config.max_seconds)


def test_model_rules_are_checked_without_unbounded_grounding():
    assert asp.check_constraint(PICK_UP_RULE, "pick_up") is None
    assert asp.check_constraint("p(1..30000000).", "pick_up") == "not a precondition constraint of pick_up"
    exploding = ":- action(pick_up(O,L),T), #count{ X: X=1..30000000 } > 0."
    assert asp.check_constraint(exploding, "pick_up").startswith("intervals over 30000000 values;")
    assert asp.check_constraint(":- action(pick_up(O,L),T), X=1..N, n(N).", "pick_up").startswith(
        "unbounded intervals;"
    )
    assert asp.check_constraint(":- action(pick_up(O,L),T), not p(Q).", "pick_up").startswith(
        "unsafe variable Q"
    )


# ---------------------------------------------------------------- the Client over real HTTP


def test_a_good_reply_over_http_is_counted_and_cached(llm_server, tmp_path):
    llm_server.script(reply("fine"))
    client, _ = _client(llm_server, tmp_path, extra={"top_p": 0.5})
    assert client.complete(MESSAGES) == "fine"
    request = llm_server.requests[0]
    assert (request["model"], request["messages"], request["top_p"]) == ("test", MESSAGES, 0.5)
    assert (request["temperature"], request["max_tokens"]) == (0, 2048)
    assert request["_authorization"] == "Bearer dummy"
    assert (client.requests, client.tokens_in, client.tokens_out) == (1, 0, 1)
    again, _ = _client(llm_server, tmp_path, extra={"top_p": 0.5})
    assert again.complete(MESSAGES) == "fine"
    assert (again.cache_hits, len(llm_server.requests)) == (1, 1)


def test_usage_counts_requests_tokens_and_a_known_price(llm_server, tmp_path):
    llm_server.script(reply("x" * 400), reply("y" * 40))
    client, _ = _client(llm_server, tmp_path)
    client.complete([{"role": "user", "content": "z" * 4000}])
    client.complete([{"role": "user", "content": "z" * 4000}])  # from the cache: no request, no tokens
    assert client.usage().to_json() == {
        "model": "openai/test",
        "calls": 2,
        "cache_hits": 1,
        "requests": 1,
        "prompt_tokens": 1000,
        "completion_tokens": 100,
        "cost_usd": None,
    }
    assert client.usage().line() == (
        "model openai/test: 2 calls (1 from cache), 1 requests, 1000 prompt + 100 completion tokens, "
        "cost unknown"
    )
    priced, _ = _client(llm_server, tmp_path, use_cache=False)
    priced.config.model = "openai/gpt-4o-mini"
    priced.complete([{"role": "user", "content": "z" * 4000}])
    both = client.usage() + priced.usage()
    assert (both.requests, both.prompt_tokens, both.completion_tokens) == (2, 2000, 110)
    assert both.cost is not None and both.cost > 0  # litellm's price list knows gpt-4o-mini


def test_the_api_base_is_part_of_the_cache_key(llm_server, tmp_path):
    llm_server.script(reply("from here"), reply("from elsewhere"))
    client, _ = _client(llm_server, tmp_path)
    assert client.complete(MESSAGES) == "from here"
    other, _ = _client(llm_server, tmp_path, api_base=llm_server.url.replace("127.0.0.1", "localhost"))
    assert other.complete(MESSAGES) == "from elsewhere"
    assert len(llm_server.requests) == 2


def test_empty_and_unusable_replies_are_not_cached(llm_server, tmp_path):
    llm_server.script(reply(""), reply("no code here"), reply(_fenced(PICK_UP_RULE)))
    client, _ = _client(llm_server, tmp_path)

    def has_code(text):
        return bool(extract_code(text).strip())

    assert client.complete(MESSAGES, usable=has_code) == ""
    assert client.complete(MESSAGES, usable=has_code) == "no code here"
    assert client.complete(MESSAGES, usable=has_code) == _fenced(PICK_UP_RULE)
    assert client.complete(MESSAGES, usable=has_code) == _fenced(PICK_UP_RULE)
    assert (len(llm_server.requests), client.cache_hits) == (3, 1)


def test_rate_limits_are_retried_after_the_servers_delay(llm_server, tmp_path):
    llm_server.script(Play("rate_limit", retry_after="1"), reply("at last"))
    client, warnings = _client(llm_server, tmp_path)
    assert client.complete(MESSAGES) == "at last"
    assert warnings == [
        f"warning: model openai/test: rate-limited by {llm_server.url} (HTTP 429); wait, or lower the "
        "request rate; retry 1/2 in 1 s"
    ]


@pytest.mark.parametrize(
    ("play", "message"),
    [
        ("rate_limit", "rate-limited by {url} (HTTP 429); wait, or lower the request rate"),
        ("server_error", "{url} failed with HTTP 500; try later or check the server"),
        ("hang", "no reply from {url} within 1 s; raise --llm-timeout or check the server"),
        ("drop", "the connection to {url} dropped before a reply; check the server"),
    ],
)
def test_transient_failures_are_retried_then_one_line(llm_server, tmp_path, play, message):
    llm_server.script(*[Play(play, retry_after="0")] * 3)
    client, warnings = _client(llm_server, tmp_path)
    with pytest.raises(LLMError) as info:
        client.complete(MESSAGES)
    stop = "; stopped calling the model after 3 failed requests in a row"
    assert str(info.value) == "model openai/test: " + message.format(url=llm_server.url) + stop
    assert (
        warnings[0] == f"warning: model openai/test: {message.format(url=llm_server.url)}; retry 1/2 in 0 s"
    )
    assert (len(llm_server.requests), len(warnings)) == (3, 2)


@pytest.mark.parametrize(
    ("play", "message"),
    [
        ("garbage", "malformed reply from {url}: not a chat completion; check that --api-base serves"),
        ("missing_choices", "malformed reply from {url}: not a chat completion; check that --api-base"),
        ("no_choices", "malformed reply: no choices; check that the api base serves an OpenAI-compatible"),
    ],
)
def test_malformed_replies_are_one_line_without_retries(llm_server, tmp_path, play, message):
    llm_server.script(Play(play))
    client, _ = _client(llm_server, tmp_path)
    with pytest.raises(LLMError) as info:
        client.complete(MESSAGES)
    assert str(info.value).startswith("model openai/test: " + message.format(url=llm_server.url))
    assert len(llm_server.requests) == 1
    assert not (tmp_path / "cache").exists()


def test_a_huge_reply_is_refused(llm_server, tmp_path):
    llm_server.script(reply("p. " * MAX_REPLY_CHARS))
    client, _ = _client(llm_server, tmp_path)
    with pytest.raises(LLMError, match=f"the reply has {3 * MAX_REPLY_CHARS} characters, more than the"):
        client.complete(MESSAGES)
    assert not (tmp_path / "cache").exists()


def test_a_refused_connection_is_one_line(llm_server, tmp_path):
    llm_server.stop()
    client, _ = _client(llm_server, tmp_path, num_retries=0)
    with pytest.raises(LLMError) as info:
        client.complete(MESSAGES)
    assert str(info.value) == (
        f"model openai/test: cannot connect to {llm_server.url} (connection refused); check --api-base "
        "and that the server runs"
    )


def test_the_client_stops_after_repeated_failures(llm_server, tmp_path):
    llm_server.script(*[Play("server_error")] * 3)
    client, _ = _client(llm_server, tmp_path, num_retries=0)
    for _ in range(2):
        with pytest.raises(LLMError, match="failed with HTTP 500"):
            client.complete(MESSAGES)
    stop = "failed with HTTP 500; try later or check the server; stopped calling the model after 3 failed"
    with pytest.raises(LLMError, match=stop):
        client.complete(MESSAGES)
    with pytest.raises(LLMError, match=stop):
        client.complete([{"role": "user", "content": "another question"}])
    assert len(llm_server.requests) == 3


def test_budgets_of_calls_and_seconds(llm_server, tmp_path):
    llm_server.script(reply("a"), reply("b"))
    client, _ = _client(llm_server, tmp_path, max_calls=2)
    client.complete([{"role": "user", "content": "1"}])
    client.complete([{"role": "user", "content": "2"}])
    with pytest.raises(
        LLMError, match="the budget of 2 model requests for this command is spent; raise --llm"
    ):
        client.complete([{"role": "user", "content": "3"}])
    llm_server.script(*[Play("hang")] * 3)
    slow, _ = _client(llm_server, tmp_path, max_seconds=1.5)
    with pytest.raises(LLMError) as info:
        slow.complete(MESSAGES)
    assert str(info.value).startswith(
        "model openai/test: the budget of 1.5 s of model time for this command is spent; raise "
        "--llm-max-seconds (last failure: model openai/test: no reply from"
    )
    assert len(llm_server.requests) == 4  # the second try had only the half second left


# ---------------------------------------------------------------- the generator and the commands over HTTP


def _background_or(rules_reply: str, background: str = "1. Objects must be where they are taken from."):
    return lambda request: reply(
        background if "Make background" in _last_user_message(request) else rules_reply
    )


def test_the_generator_checks_replies_unground_and_caps_what_it_carries(llm_server, tmp_path):
    many = [f":- action(pick_up(O,L),T), holds(at(O,l{i}),T)." for i in range(30)]
    exploding = ["p(1..30000000).", ":- action(pick_up(O,L),T), #count{ X: X=1..30000000 } > 0."]
    prose = "The world is large.\n" * 4000
    llm_server.responder = _background_or(_fenced(*exploding, *many), prose)
    client, _ = _client(llm_server, tmp_path)
    examples = read_examples(EXAMPLES)
    generator = LLMGenerator(client, examples)
    generator.propose(Schema("pick_up", 2), "action(pick_up(O,L),T)", examples, Guidance())
    assert generator.rejected[:3] == [
        "the reply had 32 rules; only the first 20 were checked",
        "`p(1..30000000).`: not a precondition or effect rule of pick_up",
        "`:- action(pick_up(O,L),T), #count{ X: X=1..30000000 } > 0.`: intervals over 30000000 values; "
        "a rule may range over at most 10000 values with constant bounds",
    ]
    assert generator.accepted == 18
    hypothesis_prompt = llm_server.prompts()[1]
    assert "The world is large." in hypothesis_prompt
    assert "more characters left out]" in hypothesis_prompt
    assert len(hypothesis_prompt) < len(prose) // 4 + MAX_BACKGROUND_CHARS


def test_induce_with_a_model_over_http(runner, llm_server, tmp_path):
    llm_server.responder = _background_or(_fenced(PICK_UP_RULE))
    out = tmp_path / "rules.lp"
    args = ["induce", EXAMPLES, "-g", "llm", "--itermax", "1", "-o", str(out)]
    result = runner.invoke(app, args + _llm_args(llm_server))
    assert result.exit_code == 0, result.stderr
    assert PICK_UP_RULE in out.read_text()
    # per schema (pick_up, open) prompt 1 and prompt 2, and the repair of open's misdirected rule
    assert "model openai/test: 5 calls (0 from cache), 5 requests, " in result.stderr
    assert " completion tokens, cost unknown\n" in result.stderr


def test_hybrid_induce_keeps_stdout_pure_when_the_model_fails(llm_server, tmp_path):
    llm_server.responder = lambda _request: Play("server_error")
    env = {**os.environ, "PYTHONPATH": str(ROOT), "NESYC_CACHE_DIR": str(tmp_path / "cache")}
    command = [sys.executable, "-m", "nesyc_cli", "induce", EXAMPLES, "-g", "hybrid", "--itermax", "1"]
    result = subprocess.run(command + _llm_args(llm_server), capture_output=True, text=True, env=env)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("% nesyc induce")
    assert "Give Feedback" not in result.stdout and "litellm" not in result.stdout.lower()
    asp.load_rules(result.stdout)
    assert (
        "warning: the model gave no usable rules; these come from the symbolic search alone" in result.stderr
    )
    assert "failed with HTTP 500; try later or check the server; stopped calling the model" in result.stderr
    assert len(llm_server.requests) == 3  # the first call's three tries; then the model is not asked again


def test_induce_gives_up_on_a_hung_model(runner, llm_server, tmp_path):
    llm_server.responder = lambda _request: Play("hang")
    args = ["induce", EXAMPLES, "-g", "llm", "--itermax", "1"]
    result = runner.invoke(app, args + _llm_args(llm_server))
    assert result.exit_code == 1
    assert result.stderr.splitlines()[-1] == (
        "nesyc: error: the model gave no usable rules, so nothing was written (model openai/test: no reply "
        f"from {llm_server.url} within 1 s; raise --llm-timeout or check the server; stopped calling the "
        "model after 3 failed requests in a row)"
    )
    assert len(llm_server.requests) == 3


def _episode_reply(request, state_lines, action):
    """A batched parser reply: `state_lines` under every observation header, `action` under every action."""
    parts = re.findall(r"^(observation|action) (\d+): ", _last_user_message(request), re.M)
    lines = [
        ln
        for kind, n in parts
        for ln in (f"% {kind} {n}", *(state_lines if kind == "observation" else [action]))
    ]
    return reply("```asp\n" + "\n".join(lines) + "\n```")


def test_parse_with_a_model_drops_what_the_env_does_not_know(runner, llm_server):
    state = [
        "robot_at(countertop_1)",
        "fly_to(moon)",
        "holds(at(mug_1,countertop_1),0)",
        "at(X,countertop_1)",
    ]
    state.append("static openable(fridge_1)")
    llm_server.responder = lambda request: _episode_reply(request, state, "pick_up(mug_1,countertop_1)")
    args = ["parse", EXPERIENCES, "--parser", "llm", "--env", TEMPLATES]
    result = runner.invoke(app, args + _llm_args(llm_server))
    assert result.exit_code == 0, result.stderr
    examples = [json.loads(line) for line in result.stdout.splitlines()]
    assert {tuple(e["state"]) for e in examples} == {("robot_at(countertop_1)",)}
    assert {tuple(e["statics"]) for e in examples} == {("openable(fridge_1)",)}
    assert (
        "of the model's atoms for observation 'You are at the countertop 1. On the countertop 1, you see "
        "a...': fly_to(moon) (unknown predicate fly_to/1); holds(at(mug_1,countertop_1),0) (wrapped in "
        "holds/2; give the bare atom); at(X,countertop_1) (not ground (has a variable))"
    ) in result.stderr
    assert len(llm_server.requests) == 2  # one per episode


def test_parse_with_a_model_that_names_an_unknown_action(runner, llm_server):
    llm_server.responder = lambda request: _episode_reply(request, ["robot_at(a)"], "fly_to(moon)")
    args = ["parse", EXPERIENCES, "--parser", "llm", "--env", TEMPLATES]
    result = runner.invoke(app, args + _llm_args(llm_server))
    assert result.exit_code == 1
    assert result.stderr == (
        f"nesyc: error: {EXPERIENCES}:1: episode household/static/0000: trajectory step 0: the model gave "
        "no usable action for command 'take mug 1 from countertop 1' (fly_to(moon) (unknown action fly_to/1))\n"
    )


def test_run_with_a_model_that_gives_nothing_usable_says_so(runner, llm_server):
    llm_server.responder = lambda _request: reply("I see a room. It is nice.")
    args = ["run", "--env", "household", "--episodes", "1", "--parser", "llm"]
    result = runner.invoke(app, args + _llm_args(llm_server))
    assert result.exit_code == 1
    last = result.stderr.splitlines()[-1]
    assert last.startswith(
        "nesyc: error: the model gave no usable atoms for observation 'You are in the middle"
    )
    assert last.endswith("(prose only: 'I see a room. It is nice')")
    assert len(llm_server.requests) == 1
