"""The paper's LLM baselines and Table 5 planners, over real HTTP against tests/llm_server.py: a competent
model reaches the goal in every env, a confused one fails within the method's budget."""

import json

import pytest
from conftest import DATA
from llm_server import Competent, Confused, Play, reply

from nesyc_cli.agent.agent import AgentConfig
from nesyc_cli.agent.runner import RunConfig, run
from nesyc_cli.baselines import MODEL_METHODS, PLANNER_METHODS, TEXT_METHODS, methods
from nesyc_cli.baselines.knowledge import skills
from nesyc_cli.baselines.retrieval import BM25, Retriever, seed_episodes, top_k
from nesyc_cli.baselines.text_agent import action_line, numbered_lines
from nesyc_cli.cli import app
from nesyc_cli.envs import load_templates, make_env
from nesyc_cli.envs.ground_truth import expert_rules
from nesyc_cli.llm import Client, LLMConfig

BLOCKS = f"pddl:{DATA}/blocksworld/domain.pddl:{DATA}/blocksworld/problem.pddl"


def _run(server, env: str, method: str, episodes: int = 1, max_steps: int = 40):
    # no cache: a pddl env's episodes are one problem, and a cached reply is no request
    client = Client(LLMConfig(model="openai/test", api_base=server.url, use_cache=False))
    config = RunConfig(env, "static", episodes, agent=AgentConfig(method=method, max_steps=max_steps))
    return run(config, llm_client=client)


def _replays_to_goal(env_name: str, result) -> bool:
    """The logged commands, sent again to a fresh env under the episode's seed, reach its goal."""
    env = make_env(env_name)
    try:
        env.reset(seed=result.seed)
        info = {}
        for step in result.log.trajectory:
            _obs, _reward, _terminated, _truncated, info = env.step(step.action)
        return bool(info) and set(info["goal"]) <= set(info["facts"])
    finally:
        env.close()


@pytest.mark.parametrize("method", [m.value for m in MODEL_METHODS])
def test_each_method_reaches_the_goal_with_a_competent_model(llm_server, method):
    llm_server.responder = Competent("household")
    report = _run(llm_server, "household", method, episodes=2)
    assert [e.success for e in report.episodes] == [True, True]
    assert all(_replays_to_goal("household", e) for e in report.episodes)
    # each episode counts its own requests; together they are every request the server saw
    assert sum(e.requests for e in report.episodes) == len(llm_server.requests)
    assert all(e.requests > 0 and e.prompt_tokens > 0 for e in report.episodes)
    assert report.summary()["requests"] == len(llm_server.requests)


@pytest.mark.parametrize(
    ("env", "episodes"), [("virtualhome", 2), ("crafting", 2), ("tabletop", 1), (BLOCKS, 2)]
)
def test_every_text_baseline_runs_in_every_env(llm_server, env, episodes):
    llm_server.responder = Competent(env)
    for method in TEXT_METHODS:
        report = _run(llm_server, env, method, episodes=episodes)
        for result in report.episodes:
            if method == "progprompt":
                # one program, never re-planned: it succeeds when the expert rules' plan holds
                assert result.requests == 1
                assert result.success or result.note == "the program ended before the goal"
            else:
                assert result.success, (env, method, result.note)


def test_the_table5_planners_run_in_another_env(llm_server):
    llm_server.responder = Competent("crafting")
    for method in PLANNER_METHODS:
        (result,) = _run(llm_server, "crafting", method).episodes
        assert result.success and _replays_to_goal("crafting", result)
        assert result.rules_before > 0  # NeSyC's learned rules, planned over by the model


def _budget(method: str, max_steps: int) -> int:
    if method in PLANNER_METHODS:
        return max_steps + 1
    kind = {
        "llm-planner": methods.LLMPlanner,
        "react": methods.ReAct,
        "reflexion": methods.Reflexion,
        "autogen": methods.AutoGen,
        "progprompt": methods.ProgPrompt,
    }[method]
    return kind.calls_per_step * max_steps + kind.extra_calls


@pytest.mark.parametrize("method", [m.value for m in MODEL_METHODS])
def test_a_confused_model_fails_gracefully_within_the_budget(llm_server, method):
    llm_server.responder = Confused()
    report = _run(llm_server, "household", method, max_steps=5)
    (result,) = report.episodes
    assert not result.success
    assert 1 <= result.requests == len(llm_server.requests) <= _budget(method, 5)
    assert result.steps <= 5
    assert result.note in (
        f"spent its {_budget(method, 5)} model calls",
        "the step budget ran out",
        "the program ended before the goal",
        "the model gave no plan of known actions",
    )


def test_reflexion_retries_the_task_with_its_reflection(llm_server):
    competent = Competent("household")
    wrong = [Play("reply", "Thought: hm.\nAction: fly to the moon")] * 6
    llm_server.script(*wrong)
    llm_server.responder = competent
    (result,) = _run(llm_server, "household", "reflexion", max_steps=6).episodes
    assert result.success
    prompts = llm_server.prompts()
    assert prompts[6].startswith("## Failed attempt") and prompts[6].count("> fly to the moon") == 6
    assert "I should check each command's preconditions" in prompts[7]
    # the log is the successful attempt alone
    assert "fly to the moon" not in [s.action for s in result.log.trajectory]


def test_the_llm_planner_replans_after_a_failed_command(llm_server):
    llm_server.script(reply("1. take book 1 from sofa 1\n2. go to shelf 1"))
    llm_server.responder = Competent("household")
    (result,) = _run(llm_server, "household", "llm-planner").episodes
    assert result.success and result.replans == 2 and result.failed_actions == 1
    assert "> take book 1 from sofa 1\nNothing happens." in llm_server.prompts()[1]


def test_autogen_grounding_agent_holds_the_expert_knowledge_and_react_does_not(llm_server):
    llm_server.responder = Competent("household")
    _run(llm_server, "household", "autogen")
    systems = [r["messages"][0]["content"] for r in llm_server.requests]
    knowing = [s for s in systems if "`take O from R` (pick_up(O,R)): needs " in s]
    assert knowing and len(knowing) == len(systems) // 3
    llm_server.requests.clear()
    _run(llm_server, "household", "react")
    assert not any(
        "pick_up(O,R)" in r["messages"][0]["content"] + r["messages"][1]["content"]
        for r in llm_server.requests
    )


def test_the_retriever_finds_the_experiences_of_the_nearest_task():
    bm25 = BM25(["take mug from table", "open the fridge door", "take book from shelf"])
    assert bm25.top("take a book", 2) == [2, 0]
    assert bm25.scores("fridge")[1] > 0 == bm25.scores("fridge")[0]
    episodes = seed_episodes("household")
    retriever = Retriever(episodes, top_k("household"))
    task = episodes[4].instruction
    found = retriever.retrieve(task + " " + " ".join(s.action for s in episodes[4].trajectory))
    assert len(found) == 3 and found[0] is episodes[4]
    assert [top_k(e) for e in ("household", "crafting", "virtualhome", "tabletop")] == [3, 3, 5, 10]


def test_replies_are_read_for_commands_plans_and_programs():
    assert action_line("Thought: go.\nAction: `go to shelf 1`.") == "go to shelf 1"
    assert action_line("Thought: nothing to do") is None
    assert numbered_lines("Plan:\n1. go to shelf 1\n2) take book 1 from shelf 1\nDone.") == [
        "go to shelf 1",
        "take book 1 from shelf 1",
    ]
    program = (
        "```python\ndef f():\n    # walk first\n    assert(robot_at(shelf_1)) else: go_to(shelf_1)\n"
        "    pick_up(book_1,shelf_1)\n    print('hi there')\n```"
    )
    assert methods.program_lines(program) == [
        ("assert", "robot_at(shelf_1)", "go_to(shelf_1)"),
        ("call", "pick_up(book_1,shelf_1)", ""),
    ]


def test_expert_knowledge_says_what_the_expert_rules_say():
    (take,) = [
        s
        for s in skills(expert_rules("household"), load_templates("household"))
        if s.action == "pick_up(O,R)"
    ]
    assert take.command == "take O from R"
    assert {"at(O,R)", "robot_at(R)", "hand_empty"} <= set(take.requires)
    assert "is_closed(R)" in take.forbids
    assert "holding(O)" in take.adds and "at(O,R)" in take.deletes


def test_a_baseline_without_a_model_says_how_to_give_one(runner):
    result = runner.invoke(app, ["run", "--env", "crafting", "--method", "react"])
    assert result.exit_code == 2
    assert result.stderr == (
        "nesyc: error: --method react acts with a model: add --llm MODEL, e.g. --llm openai/gpt-4o\n"
    )


def test_run_json_has_the_same_shape_for_a_baseline_and_clmasp(llm_server, runner):
    llm_server.responder = Competent("crafting")
    model = ["--llm", "openai/test", "--api-base", llm_server.url]
    shapes = []
    for method, more in (("autogen", model), ("clmasp", [])):
        result = runner.invoke(
            app, ["run", "--env", "crafting", "-n", "1", "--method", method, "--json", *more]
        )
        assert result.exit_code == 0, result.stderr
        out = json.loads(result.stdout)
        shapes.append((sorted(out), sorted(out["summary"]), sorted(out["episodes"][0])))
        assert out["summary"]["sr"]["mean"] == 100.0
    assert shapes[0] == shapes[1]


def test_bench_tasks_runs_the_baselines_and_nesyc_end_to_end(llm_server, runner, tmp_path):
    llm_server.responder = Competent("household")
    methods_list = "llm-planner,react,reflexion,autogen,progprompt,nesyc,clmasp"
    result = runner.invoke(
        app,
        [
            "bench",
            "tasks",
            "--env",
            "household",
            "--setting",
            "static",
            "--observability",  # the scripted model reads the whole scene from the first observation
            "full",
            "--methods",
            methods_list,
            "--llm",
            "openai/test",
            "--api-base",
            llm_server.url,
            "--episodes",
            "1",
            "--seeds",
            "1",
            "--tables",
            str(tmp_path / "tables"),
            "-o",
            str(tmp_path / "rows.jsonl"),
        ],
    )
    assert result.exit_code == 0, result.stderr
    rows = [json.loads(line) for line in (tmp_path / "rows.jsonl").read_text().splitlines()]
    assert [r["method"] for r in rows] == methods_list.split(",")
    assert all(r["sr"]["mean"] == 100.0 for r in rows)
    offline = {r["method"]: r["requests"] for r in rows if r["method"] in ("nesyc", "clmasp")}
    assert offline == {"nesyc": 0, "clmasp": 0}
    assert sum(r["requests"] for r in rows) == len(llm_server.requests)
    assert "| react |" in (tmp_path / "tables" / "table1.md").read_text()


def _prompts(server) -> str:
    return "\n".join(m["content"] for r in server.requests for m in r["messages"])


def test_table2_gives_progprompt_expert_knowledge_of_matching_quality(llm_server, runner, tmp_path):
    llm_server.responder = Competent("crafting")
    seen = {}
    for quality in ("complete", "imperfect"):
        llm_server.requests.clear()
        result = runner.invoke(
            app,
            [
                "bench",
                "robustness",
                "--env",
                "crafting",
                "-m",
                "progprompt",
                "--experiences",
                quality,
                "--llm",
                "openai/test",
                "--api-base",
                llm_server.url,
                "--no-cache",
                "-n",
                "1",
                "--seeds",
                "1",
                "--results",
                str(tmp_path / "results"),
                "-o",
                str(tmp_path / f"{quality}.jsonl"),
            ],
        )
        assert result.exit_code == 0, result.stderr
        (row,) = [json.loads(line) for line in (tmp_path / f"{quality}.jsonl").read_text().splitlines()]
        assert (row["method"], row["experiences"]) == ("progprompt", quality)
        assert row["requests"] == len(llm_server.requests) > 0
        seen[quality] = _prompts(llm_server)
    # the imperfect crafting set never shows craftplank or recall succeeding, so the expert knows nothing of them
    assert "def craftplank(" in seen["complete"] and "def recall(" in seen["complete"]
    assert "def craftplank(" not in seen["imperfect"] and "def recall(" not in seen["imperfect"]
    assert "def equip(A,O):" in seen["imperfect"]
