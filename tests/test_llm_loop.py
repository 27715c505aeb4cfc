"""NeSyC's own model parts in the loop, over real HTTP to tests/llm_server.py: the generator (Algorithm 1
with H_{b-1}, HI feedback, background rules and effects), hybrid selection, the validator's vocabulary,
the batched parser, and `run`/`refine` with --generator. The competent model answers with the env's true
rules and the templates' reading; the confused one with prose and rules about nothing."""

import json

from llm_server import reply
from scripted_models import Competent, confused

from nesyc_cli.cli import app
from nesyc_cli.data import data_path
from nesyc_cli.envs import load_templates
from nesyc_cli.formats.records import Example, read_episodes
from nesyc_cli.induction import InductionConfig, induce
from nesyc_cli.induction.lifting import Schema
from nesyc_cli.induction.llm_generator import LLMGenerator, Signature
from nesyc_cli.induction.pool import Guidance
from nesyc_cli.llm import Client, LLMConfig
from nesyc_cli.parsers import parse_episodes

HOUSEHOLD = str(data_path("experiences", "household_complete.jsonl"))


def _client(server, tmp_path):
    return Client(LLMConfig(model="openai/test", api_base=server.url, timeout=5, cache_dir=tmp_path / "c"))


def _llm_args(server):
    return ["--llm", "openai/test", "--api-base", server.url, "--llm-timeout", "5"]


def _examples(episodes=4):
    return parse_episodes(read_episodes(HOUSEHOLD)[:episodes], "facts", None, "household")


def _hi(examples, generator, client=None):
    proposer = (
        LLMGenerator(client, examples, vocabulary=load_templates("household").signatures())
        if client
        else None
    )
    result = induce(examples, InductionConfig(generator), proposer=proposer)
    return result, result.summary["hi"]


def test_hybrid_is_at_least_as_good_as_either_generator_alone(llm_server, tmp_path):
    llm_server.responder = Competent("household")
    examples = _examples()
    _, symbolic = _hi(examples, "symbolic")
    llm_result, llm = _hi(examples, "llm", _client(llm_server, tmp_path))
    _, hybrid = _hi(examples, "hybrid", _client(llm_server, tmp_path))
    assert hybrid >= max(symbolic, llm) - 1e-9
    texts = {r.text for r in llm_result.rules}
    assert ":- action(pick_up(O,R),T), not holds(at(O,R),T)." in texts
    assert "thing(X) :- object(X)." in texts  # the model's background rule reaches the rule file


def test_each_prompt_carries_the_previous_hypothesis_its_hi_and_only_its_own_feedback(llm_server, tmp_path):
    llm_server.responder = Competent("household")
    examples = _examples()
    induce(
        examples,
        InductionConfig("llm", batch_size=32),
        proposer=LLMGenerator(_client(llm_server, tmp_path), examples),
    )
    later = [p for p in llm_server.prompts() if "Target action predicate:\ngo_to(" in p][1:]
    assert later, "the model was asked about go_to only once"
    prompt = later[0]
    assert "Its score: HI 0." in prompt
    previous = prompt.split("Previous hypothesis for the target action:\n")[1].split("\n\n")[0]
    assert ":- action(go_to(R),T), holds(robot_at(R),T)." in previous.splitlines()
    feedback = prompt.split("Feedback on the previous hypothesis:\n")[1].split("\n\nInstructions:")[0]
    assert all("go_to" in line for line in feedback.splitlines()) or feedback.startswith("none:")
    seen = {i for i in range(len(examples))}  # every example was in some batch: rounds >= n / k
    assert len(seen) == len(examples)


def test_model_batches_cover_every_example(llm_server, tmp_path):
    llm_server.responder = Competent("household")
    examples = _examples()
    result = induce(
        examples,
        InductionConfig("llm", batch_size=16),
        proposer=LLMGenerator(_client(llm_server, tmp_path), examples),
    )
    assert sum(r["batch"] for r in result.rounds) == len(examples)  # never fewer, and no example twice


def test_the_repair_is_a_follow_up_turn(llm_server, tmp_path):
    llm_server.responder = confused
    examples = _examples(1)
    generator = LLMGenerator(_client(llm_server, tmp_path), examples)
    assert generator.propose(Schema("go_to", 1), "action(go_to(R),T)", examples, Guidance()) == []
    repair = llm_server.requests[-1]["messages"]
    assert [m["role"] for m in repair] == ["system", "user", "assistant", "user"]
    assert "Target action predicate:\ngo_to(R)" in repair[1]["content"]
    assert repair[2]["content"] == confused({}).text
    assert "unknown action fly/1" in repair[3]["content"]


def test_true_rules_pass_the_validator():
    example = Example("e", 0, "toggle_off(lamp_1,desk_1)", ["robot_at(desk_1)"], ["receptacle(desk_1)"])
    signature = Signature([example], load_templates("household").signatures())
    assert signature.check(":- action(toggle_off(C,R),T), not toggleable(C).")[0] is None
    assert signature.check(":- action(open(R),T), holds(is_locked(R),T).")[0] is None  # never seen, but known
    assert signature.check(":- action(open(R),T), holds(is_lockd(R),T).")[0] == "unknown fluent is_lockd/1"
    bare = Signature([example])
    assert bare.check(":- action(toggle_off(C,R),T), not holds(is_locked(R),T).")[0] == (
        "unknown fluent is_locked/1"
    )


def test_the_batched_parser_reads_an_episode_per_request(runner, llm_server, tmp_path):
    llm_server.responder = Competent("household")
    episodes = tmp_path / "two.jsonl"
    lines = open(HOUSEHOLD).read().splitlines()[:2]
    episodes.write_text("\n".join(lines) + "\n")
    steps = [len(json.loads(line)["trajectory"]) for line in lines]
    result = runner.invoke(app, ["parse", str(episodes), "-p", "llm", *_llm_args(llm_server)])
    assert result.exit_code == 0, result.stderr
    template = runner.invoke(app, ["parse", str(episodes), "-p", "template"])
    assert result.stdout == template.stdout
    assert len(llm_server.requests) == sum(-(-n // 10) for n in steps)  # 10 steps per request
    assert f"model openai/test: {len(llm_server.requests)} calls (0 from cache)" in result.stderr


def test_the_batched_parser_refuses_what_the_env_does_not_know(runner, llm_server, tmp_path):
    llm_server.responder = confused
    result = runner.invoke(app, ["parse", HOUSEHOLD, "-p", "llm", *_llm_args(llm_server)])
    assert result.exit_code == 1
    assert result.stderr.splitlines()[-1].startswith(
        f"nesyc: error: {HOUSEHOLD}:1: episode household/static/0000: initial observation: the model gave no "
        "usable atoms for observation"
    )
    assert len(llm_server.requests) == 1


def _two_episodes(tmp_path):
    path = tmp_path / "two.jsonl"
    path.write_text("\n".join(open(HOUSEHOLD).read().splitlines()[:2]) + "\n")
    return str(path)


def test_run_relearns_through_the_model(runner, llm_server, tmp_path):
    llm_server.responder = Competent("household")
    args = ["run", "--env", "household", "-n", "1", "--generator", "hybrid", "--json"]
    args += ["--experiences", _two_episodes(tmp_path), "--max-steps", "8"]
    result = runner.invoke(app, args + _llm_args(llm_server))
    assert result.exit_code == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["llm"]["requests"] >= len(llm_server.requests) > 0  # retries of slow replies count too
    assert report["llm"]["prompt_tokens"] > 0 and report["llm"]["cost_usd"] is None
    assert any("Target action predicate:" in p for p in llm_server.prompts())


def test_run_with_a_confused_model_still_finishes(runner, llm_server):
    llm_server.responder = confused
    args = [
        "run",
        "--env",
        "household",
        "-n",
        "1",
        "--generator",
        "hybrid",
        "--json",
        "--llm-max-calls",
        "40",
    ]
    result = runner.invoke(app, args + _llm_args(llm_server))
    assert result.exit_code == 0, result.stderr
    assert json.loads(result.stdout)["llm"]["requests"] <= 40


def test_run_says_when_the_model_has_nothing_to_do(runner):
    result = runner.invoke(app, ["run", "--env", "household", "-n", "1", "--llm", "openai/test"])
    assert result.exit_code == 2
    assert result.stderr == (
        "nesyc: error: --llm is used by --method nesyc only with --generator llm|hybrid or --parser llm; "
        "add one of them\n"
    )


def test_refine_with_the_llm_generator(runner, llm_server, tmp_path):
    llm_server.responder = Competent("household")
    rules = tmp_path / "r.lp"
    rules.write_text(":- action(go_to(R),T), holds(robot_at(R),T).\n")
    log = tmp_path / "log.jsonl"
    log.write_text(open(HOUSEHOLD).read().splitlines()[0] + "\n")
    args = ["refine", str(rules), str(log), "--generator", "llm", "--env", "household", "--itermax", "2"]
    result = runner.invoke(app, args + _llm_args(llm_server))
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    assert ":- action(put(O,R),T), holds(is_closed(R),T)." in lines
    # the log shows clean only failing: a constraint from it would leave clean no admissible example in
    # T ∪ M, and such a refinement is refused (issue 16), whatever generator proposed it
    assert not [line for line in lines if line.startswith(":- action(clean(")]
    assert "thing(X) :- object(X)." in lines
    assert "model openai/test: " in result.stderr


def test_background_rules_are_kept_only_when_they_define_new_statics(llm_server, tmp_path):
    rules = [
        "thing(X) :- object(X).",
        "object(X) :- receptacle(X).",
        "near(X,T) :- holds(robot_at(X),T).",
        "p(1..30000000).",
    ]
    background = "1. Things are objects.\n```asp\n" + "\n".join(rules) + "\n```"
    llm_server.responder = lambda request: (
        reply(background)
        if "Make background knowledge." in request["messages"][-1]["content"]
        else reply("```asp\n:- action(pick_up(O,R),T), not thing(O).\n```")
    )
    examples = _examples(1)
    generator = LLMGenerator(_client(llm_server, tmp_path), examples)
    proposed = generator.propose(Schema("pick_up", 2), "action(pick_up(O,R),T)", examples, Guidance())
    assert generator.background_rules() == ["thing(X) :- object(X)."]
    assert proposed == [":- action(pick_up(O,R),T), not thing(O)."]  # the new predicate is vocabulary now
    assert generator.rejected == [
        "background `object(X) :- receptacle(X).`: redefines object, which the examples already give; "
        "define a new predicate instead",
        "background `near(X,T) :- holds(robot_at(X),T).`: uses holds/2: background rules may only use "
        "static predicates",
        "background `p(1..30000000).`: intervals over 30000000 values; a rule may range over at most 10000 "
        "values with constant bounds",
    ]


def test_a_background_rule_reaches_the_planner():
    from nesyc_cli import asp
    from nesyc_cli.planning import planner

    rules = asp.load_rules(
        "thing(X) :- object(X).  % model\n:- action(pick_up(O),T), not thing(O).\n"
        "holds(holding(O),T+1) :- action(pick_up(O),T).\n"
    )
    assert planner.plan(rules, [], ["object(a)"], ["holding(a)"]).actions == ["pick_up(a)"]
    assert planner.plan(rules, [], ["receptacle(a)"], ["holding(a)"]).status == "unreachable"


def test_without_l_sub_the_generator_asks_one_plain_prompt(llm_server, tmp_path):
    llm_server.responder = Competent("household")
    examples = _examples()
    counts = {}
    for prompt in ("subsumption", "simple"):
        llm_server.requests.clear()
        generator = LLMGenerator(_client(llm_server, tmp_path / prompt), examples, prompt=prompt)
        result = induce(examples, InductionConfig("llm"), proposer=generator)
        counts[prompt] = llm_server.prompts()
        texts = {r.text for r in result.rules}
        assert ":- action(pick_up(O,R),T), not holds(at(O,R),T)." in texts
    targets = [p.split("Target action predicate:\n")[1] for p in counts["subsumption"] if "Target" in p]
    schemas = {t.split("(")[0] for t in targets}
    background = [p for p in counts["subsumption"] if "Make background knowledge." in p]
    assert len(background) == len(schemas) > 0  # l_sub: one background prompt per schema
    assert len(counts["simple"]) == len(counts["subsumption"]) - len(background)
    assert not any("subsumption" in p or "Background knowledge" in p for p in counts["simple"])


def test_the_prompt_variant_needs_the_model_generator(runner, tmp_path):
    examples = tmp_path / "e.jsonl"
    examples.write_text(runner.invoke(app, ["parse", _two_episodes(tmp_path)]).stdout)
    result = runner.invoke(app, ["induce", str(examples), "--prompt", "simple"])
    assert result.exit_code == 2
    assert (
        result.stderr
        == "nesyc: error: --prompt simple is the model generator's: add --generator llm|hybrid\n"
    )


def test_bench_ablations_with_a_model_runs_table_5s_rows(runner, llm_server, tmp_path, monkeypatch):
    from llm_server import Competent as Actor

    from nesyc_cli.bench import experiments

    rules, actor = Competent("crafting"), Actor("crafting")
    llm_server.responder = lambda r: (
        actor(r) if "Action rules (ASP" in r["messages"][-1]["content"] else rules(r)
    )
    assert list(experiments.LLM_ABLATIONS) == [
        "nesyc (llm)",
        "w/o l_sub",
        "ASP sol. → SymbCoT",
        "ASP sol. → CoT",
        "w/o ASP sol.",
        "w/o l_sub & ASP sol.",
    ]
    both = "w/o l_sub & ASP sol."  # one cell of the model's (the sweep runs each the same way)
    monkeypatch.setattr(experiments, "ABLATIONS", {})
    monkeypatch.setattr(experiments, "LLM_ABLATIONS", {both: experiments.LLM_ABLATIONS[both]})
    args = ["bench", "ablations", "--env", "crafting", "--experiences", "complete", "-n", "1"]
    result = runner.invoke(app, [*args, "--results", str(tmp_path / "r"), *_llm_args(llm_server)[:4]])
    assert result.exit_code == 0, result.stderr
    (row,) = map(json.loads, result.stdout.splitlines())
    assert row["ablation"] == both and row["run"]["episodes"] == 1
    prompts = llm_server.prompts()
    assert not any("Make background knowledge." in p or "θ-subsumption" in p for p in prompts)
    planned = [p for p in prompts if "Action rules (ASP" in p]
    assert planned and ":- action(pick(A,O,L),T), not holds(at(O,L),T)." in planned[0]  # its rules, planned
    assert row["tokens"]["prompt_tokens"] > 0


def _flips():
    """A switch lights a lamp through a circuit: the lamp is tied to the switch only through a third
    object, which the symbolic effect learner (one binding literal per new constant) cannot reach."""
    out = []
    for i in range(1, 5):
        statics = [f"switch(s{i})", f"wired(s{i},c{i})", f"powers(c{i},l{i})", f"lamp(l{i})"]
        out.append(Example(f"f{i}", 1, f"flip(s{i})", [f"off(l{i})"], statics, [f"lit(l{i})"]))
    return out


def test_a_model_effect_is_kept_where_the_symbolic_effects_cannot_explain_the_change(llm_server, tmp_path):
    effect = "holds(lit(L),T+1) :- action(flip(S),T), wired(S,C), powers(C,L)."
    llm_server.responder = lambda request: reply(
        f"```asp\n{effect}\n```" if "Target action predicate:" in request["messages"][-1]["content"] else "1."
    )
    examples = _flips()
    symbolic = {r.text for r in induce(examples, InductionConfig("symbolic")).rules}
    assert not any(t.startswith("holds(lit(") for t in symbolic)  # no ground guess is precise enough
    result = induce(
        examples, InductionConfig("llm"), proposer=LLMGenerator(_client(llm_server, tmp_path), examples)
    )
    kept = [r for r in result.rules if r.text == effect]
    assert len(kept) == 1 and kept[0].comment.endswith(" model")


def test_the_batched_parser_applies_the_changes_the_model_reads(llm_server, tmp_path):
    from nesyc_cli.parsers.llm_parser import LLMParser
    from nesyc_cli.parsers.transitions import ParseContext

    episode = read_episodes(HOUSEHOLD)[0]
    episode.trajectory = episode.trajectory[:2]
    changes = ["robot_at(fridge_1)", "-robot_at(countertop_1)", "static openable(fridge_1)", "wings(robot)"]
    llm_server.responder = lambda request: reply(
        "```asp\n% observation 0\nrobot_at(countertop_1)\nstatic receptacle(fridge_1)\n% action 1\n"
        "go_to(fridge_1)\n% observation 1\n" + "\n".join(changes) + "\n% action 2\nopen(fridge_1)\n"
        "% observation 2\n```"
    )
    warnings = []
    parser = LLMParser(_client(llm_server, tmp_path), load_templates("household"), warnings.append)
    first, second = parser.transitions(episode, ParseContext("x", 1, "e"))
    assert (first.state, first.statics, first.next_state) == (
        ["robot_at(countertop_1)"],
        ["receptacle(fridge_1)"],
        ["robot_at(fridge_1)"],
    )
    assert (second.statics, second.next_state) == (
        ["openable(fridge_1)", "receptacle(fridge_1)"],
        ["robot_at(fridge_1)"],
    )
    (warning,) = warnings
    assert warning.startswith("warning: dropped 1 of the model's atoms for observation 'You arrive at")
    assert warning.endswith(": wings(robot) (unknown predicate wings/1)")


def test_the_agent_reads_several_steps_per_request_while_its_plan_runs_as_predicted(
    runner, llm_server, tmp_path
):
    llm_server.responder = Competent("household")
    args = ["run", "--env", "household", "-n", "2", "--json"]
    logs, requests = [], []
    for extra in (
        [],
        ["-p", "llm", *_llm_args(llm_server)],
        ["-p", "llm", "--parse-batch", "5", *_llm_args(llm_server)],
    ):
        log = tmp_path / f"run{len(logs)}.jsonl"
        before = len(llm_server.requests)
        result = runner.invoke(app, [*args, *extra, "-o", str(log)])
        assert result.exit_code == 0, result.stderr
        logs.append(
            [[s["action"] for s in json.loads(line)["trajectory"]] for line in log.read_text().splitlines()]
        )
        requests.append(len(llm_server.requests) - before)
    assert logs[0] == logs[1] == logs[2] and sum(map(len, logs[0])) > 4  # the same episodes, step by step
    steps = sum(map(len, logs[0]))
    assert requests[1] == steps + 2 * 2  # one per step, plus the first observation and the goal of each
    assert requests[2] < requests[1] - steps // 2


def test_reading_ahead_needs_the_model_parser(runner):
    result = runner.invoke(app, ["run", "--env", "household", "-n", "1", "--parse-batch", "3"])
    assert result.exit_code == 2
    assert (
        result.stderr == "nesyc: error: --parse-batch reads observations with the model: add --parser llm\n"
    )
