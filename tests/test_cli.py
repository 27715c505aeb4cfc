import json
import os
import subprocess
import sys

import pytest

from nesyc_cli.cli import app
from tests.conftest import GOLDEN


def _commands(group, prefix=()):
    import typer.main

    command = typer.main.get_command(group) if not hasattr(group, "commands") else group
    for name in sorted(command.list_commands(None)):
        sub = command.get_command(None, name)
        yield (*prefix, name), sub
        if hasattr(sub, "commands"):
            yield from _commands(sub, (*prefix, name))


def test_every_subcommand_has_help_text_and_examples(runner):
    commands = list(_commands(app))
    assert {c[0] for c, _ in commands} >= {"parse", "score", "bench"}
    for path, command in commands:
        result = runner.invoke(app, [*path, "--help"])
        assert result.exit_code == 0, path
        assert command.help and len(command.help.strip()) > 20, path
        if not hasattr(command, "commands"):
            assert "nesyc " in command.help, f"{path} has no shell example in its docstring"
            for param in command.params:
                if param.name != "help" and getattr(param, "param_type_name", "") == "option":
                    assert param.help, f"{path}: option {param.name} has no help"


def test_help_does_not_import_heavy_libraries():
    code = (
        "import sys; from nesyc_cli.cli import app; from typer.testing import CliRunner; "
        "r = CliRunner().invoke(app, ['--help']); assert r.exit_code == 0; "
        "print(sorted(m for m in ('litellm', 'pybullet', 'clingo', 'gymnasium') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_bench_is_built_only_when_named():
    code = (
        "import sys; from nesyc_cli.cli import app; from typer.testing import CliRunner; "
        "r = CliRunner().invoke(app, ['score', '--help']); assert r.exit_code == 0; "
        "print('nesyc_cli.cli.bench' in sys.modules, 'bench' in CliRunner().invoke(app, ['--help']).stdout, "
        "'nesyc_cli.cli.bench' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "True", "False"]


# what a --help must not import: each costs its own milliseconds of start-up (pydantic: typer 0.29)
HEAVY = (
    "clingo",
    "litellm",
    "pybullet",
    "gymnasium",
    "numpy",
    "yaml",
    "pydantic",
    "rich",
    "matplotlib",
    "PIL",
)
HELP_IMPORTS = (
    "import sys; from nesyc_cli.cli import app; from typer.testing import CliRunner; "
    "r = CliRunner().invoke(app, [*sys.argv[1:], '--help']); assert r.exit_code == 0, r.output; "
    f"print(*sorted(m for m in sys.modules if m.split('.')[0] in {set(HEAVY)} or m.startswith('nesyc_cli.cli.')))"
)


@pytest.mark.parametrize("path", [(), *(path for path, _ in _commands(app))], ids=" ".join)
def test_each_help_imports_its_own_command_module_only_and_no_heavy_library(path):
    out = subprocess.run(
        [sys.executable, "-c", HELP_IMPORTS, *path], capture_output=True, text=True, check=True
    )
    own = {"nesyc_cli.cli.options", f"nesyc_cli.cli.{path[0].replace('-', '_')}"} if path else set()
    assert set(out.stdout.split()) <= own, path


def test_the_listings_show_each_command_s_own_first_sentence():
    """The top-level listing reads cli.COMMANDS, so that it builds no command: its sentences must be the
    commands' own."""
    import typer.main

    root = typer.main.get_command(app)
    for group in (root, typer.main.get_command(app).get_command(None, "bench")):
        for name in group.list_commands(None):
            group.listing = True
            stand_in = group.get_command(None, name)
            group.listing = False
            real = group.get_command(None, name)
            assert stand_in is not real, name
            assert stand_in.get_short_help_str(10_000) == real.get_short_help_str(10_000), name
    assert set(root.list_commands(None)) == {
        "parse",
        "induce",
        "plan",
        "refine",
        "run",
        "score",
        "collect",
        "export-rules",
        "report",
        "bench",
    }


def test_bench_startup_times_each_help_in_a_fresh_process():
    from nesyc_cli.bench import speed

    assert set(speed.help_commands()) == {path for path, _ in _commands(app)}
    result = speed.startup_speed(runs=1, commands=[("score",)])
    assert [c["command"] for c in result["commands"]] == ["nesyc --help", "nesyc score --help"]
    assert all(c["cpu_ms"] > 0 and c["wall_ms"] > 0 for c in [result["floor"], *result["commands"]])
    with pytest.raises(subprocess.CalledProcessError):  # a help that fails is no time
        speed.startup_speed(runs=1, commands=[("no-such-command",)])


def test_errors_are_one_line_and_leave_output_untouched(runner, tmp_path):
    target = tmp_path / "out.json"
    target.write_text("keep me\n")
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"id": "a", "label": 1}\n')
    result = runner.invoke(app, ["score", str(GOLDEN / "pickup.lp"), str(bad), "--json", "-o", str(target)])
    assert result.exit_code == 1
    assert result.stderr == f'nesyc: error: {bad}:1: missing field "action"\n'
    assert target.read_text() == "keep me\n"


def test_unwritable_output_is_refused_before_work(runner, tmp_path):
    result = runner.invoke(
        app,
        [
            "score",
            str(GOLDEN / "pickup.lp"),
            str(GOLDEN / "examples.jsonl"),
            "--json",
            "-o",
            str(tmp_path / "nope" / "out.json"),
        ],
    )
    assert result.exit_code == 1
    assert result.stderr == (
        f"nesyc: error: {tmp_path}/nope/out.json: directory {tmp_path}/nope does not exist; create it first\n"
    )


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write anywhere")
def test_read_only_output_is_refused(runner, tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    result = runner.invoke(
        app,
        [
            "score",
            str(GOLDEN / "pickup.lp"),
            str(GOLDEN / "examples.jsonl"),
            "--json",
            "-o",
            str(locked / "x.json"),
        ],
    )
    assert "permission denied" in result.stderr


def test_missing_input_file(runner, tmp_path):
    result = runner.invoke(app, ["score", str(GOLDEN / "pickup.lp"), str(tmp_path / "nope.jsonl")])
    assert (
        result.stderr == f"nesyc: error: {tmp_path}/nope.jsonl: cannot read: no such file; check the path\n"
    )


def test_real_pipe_parse_into_score():
    env = dict(os.environ, LITELLM_LOCAL_MODEL_COST_MAP="True")
    nesyc = [sys.executable, "-m", "nesyc_cli"]
    parse = subprocess.Popen(
        [*nesyc, "parse", str(GOLDEN / "experiences.jsonl"), "--parser", "facts"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
    )
    score = subprocess.run(
        [*nesyc, "score", str(GOLDEN / "pickup.lp"), "-", "--json"],
        stdin=parse.stdout,
        capture_output=True,
        text=True,
        env=env,
    )
    parse.stdout.close()
    assert parse.wait() == 0
    assert score.returncode == 0, score.stderr
    summary = json.loads(score.stdout)
    assert (summary["tp"], summary["fn"], summary["fp"], summary["tn"]) == (2, 0, 1, 0)
    assert "HI" not in score.stdout


def test_version(runner):
    result = runner.invoke(app, ["--version"])
    assert result.stdout.startswith("nesyc ")


def test_bench_speed_prints_the_ratio_as_json(runner):
    result = runner.invoke(app, ["bench", "speed", "--only", "scoring", "--examples", "200", "--rules", "10"])
    assert result.exit_code == 0, result.stderr
    row = json.loads(result.stdout)
    assert row["entry"] == "scoring" and row["agreement"] == 1.0
    assert row["examples"] == 200 and row["rules"] == 10 and row["ratio"] > 1
    assert "pairs/s" in result.stderr


def test_bench_tasks_saves_json_markdown_and_a_chart(runner, tmp_path):
    rows_file = tmp_path / "rows.jsonl"
    args = ["bench", "tasks", "--env", "crafting", "--setting", "static", "-m", "clmasp", "-n", "1"]
    result = runner.invoke(app, [*args, "--seeds", "1", "--tables", str(tmp_path), "-o", str(rows_file)])
    assert result.exit_code == 0, result.stderr
    assert result.stdout == ""
    rows = [json.loads(line) for line in rows_file.read_text().splitlines()]
    assert [(r["env"], r["observability"], r["setting"], r["method"], r["episodes"]) for r in rows] == [
        ("crafting", "partial", "static", "clmasp", 1)  # Table 1 is the paper's POMDP unless told
    ]
    assert json.loads((tmp_path / "table1.json").read_text()) == rows
    assert "### crafting, partial observability" in (tmp_path / "table1.md").read_text()
    assert "| clmasp |" in (tmp_path / "table1.md").read_text()
    assert (tmp_path / "table1.png").read_bytes()[:4] == b"\x89PNG"


# ---------------------------------------------------------------- one vocabulary


def _leaves():
    return [(path, command) for path, command in _commands(app) if not hasattr(command, "commands")]


def test_every_command_writes_its_data_with_dash_o():
    for path, command in _leaves():
        names = {name for param in command.params for name in getattr(param, "opts", ())}
        assert {"-o", "--output"} <= names, f"{' '.join(path)} has no -o/--output"


LONG_COMMANDS = [("run",), ("collect",), ("induce",), ("refine",), ("bench", "speed"), ("bench", "tasks")]


@pytest.mark.parametrize("path", LONG_COMMANDS, ids=" ".join)
def test_every_long_command_takes_v(path):
    command = dict(_leaves())[path]
    assert any("-v" in getattr(param, "opts", ()) for param in command.params), path


METHODS = (
    "'nesyc', 'clmasp', 'norefine', 'llm-planner', 'react', 'reflexion', 'autogen', 'progprompt', "
    "'nesyc-naive', 'nesyc-cot', 'nesyc-symbcot'"
)


@pytest.mark.parametrize(
    "args, label, choices",
    [
        (["run", "--setting"], "'--setting'", "'static', 'low', 'high'"),
        (["collect", "--env", "household", "--setting"], "'--setting'", "'static', 'low', 'high'"),
        (["export-rules", "--env", "household", "--setting"], "'--setting'", "'static', 'low', 'high'"),
        (["bench", "tasks", "--setting"], "'--setting'", "'static', 'low', 'high'"),
        (["run", "--method"], "'--method' / '-m'", METHODS),
        (["bench", "tasks", "-m"], "'--method' / '-m'", METHODS),
        (["induce", "x.jsonl", "--generator"], "'--generator' / '-g'", "'symbolic', 'llm', 'hybrid'"),
        (["induce", "x.jsonl", "--bias"], "'--bias'", "'general', 'safe'"),
        (["parse", "x.jsonl", "--parser"], "'--parser' / '-p'", "'facts', 'template', 'llm'"),
        (["refine", "r.lp", "x.jsonl", "--parser"], "'--parser' / '-p'", "'facts', 'template', 'llm'"),
        (["parse", "x.jsonl", "--source"], "'--source'", "'T', 'M'"),
        (
            ["bench", "speed", "--only"],
            "'--only'",
            "'scoring', 'induction', 'scale', 'envs', 'planning', 'planning-scale', 'planning-table', 'tabletop', 'startup'",
        ),
    ],
)
def test_choices_reject_other_values_with_one_message(runner, args, label, choices):
    result = runner.invoke(app, [*args, "nope"])
    assert result.exit_code == 2
    assert (
        result.stderr.splitlines()[-1] == f"Error: Invalid value for {label}: 'nope' is not one of {choices}."
    )


def test_the_library_names_the_same_choices():
    from nesyc_cli.agent.agent import AgentConfig
    from nesyc_cli.envs import make_env
    from nesyc_cli.errors import EnvError, UsageError
    from nesyc_cli.induction import InductionConfig

    with pytest.raises(EnvError) as setting:
        make_env("household", "nope")
    assert str(setting.value) == "unknown setting 'nope': choose one of static, low, high"
    with pytest.raises(UsageError) as method:
        AgentConfig(method="nope").validate()
    assert str(method.value) == "unknown method 'nope': choose one of " + METHODS.replace("'", "")
    with pytest.raises(UsageError) as bias:
        InductionConfig(bias="nope").validate()
    assert str(bias.value) == "unknown bias 'nope': choose one of general, safe"


def test_shared_options_agree_across_commands_or_say_why():
    from collections import defaultdict

    defaults: dict[str, dict] = defaultdict(dict)
    for path, command in _leaves():
        for param in command.params:
            default = param.default
            if param.param_type_name != "option" or param.hidden or isinstance(default, bool | list | None):
                continue
            defaults[max(param.opts, key=len)][path] = (default, "on purpose" in (param.help or ""))
    shared = {name: seen for name, seen in defaults.items() if len(seen) > 1}
    assert {"--lambda", "--alpha", "--seed", "--itermax", "--max-horizon", "--parser"} <= set(shared)
    for name, seen in shared.items():
        unexplained = {default for default, explained in seen.values() if not explained}
        assert len(unexplained) <= 1, f"{name} has defaults {seen} and no help says why they differ"


def test_cli_defaults_are_the_librarys():
    from nesyc_cli.agent.agent import AgentConfig
    from nesyc_cli.cli import options
    from nesyc_cli.induction import InductionConfig
    from nesyc_cli.induction.search import SearchSettings
    from nesyc_cli.planning.planner import DEFAULT_MAX_HORIZON

    leaves = dict(_leaves())

    def default(path, name):
        return next(p.default for p in leaves[path].params if name in getattr(p, "opts", ()))

    assert options.ITERMAX.default == InductionConfig().itermax == AgentConfig().itermax
    assert options.LAMBDA.default == InductionConfig().lam
    assert InductionConfig().min_purity == SearchSettings().min_purity
    assert default(("run",), "--lambda") == AgentConfig().lam
    assert default(("run",), "--max-horizon") == AgentConfig().max_horizon
    assert default(("plan",), "--max-horizon") == DEFAULT_MAX_HORIZON


def test_score_o_without_json_writes_the_table(runner, tmp_path):
    target = tmp_path / "scores.txt"
    rules, examples = str(GOLDEN / "pickup.lp"), str(GOLDEN / "examples.jsonl")
    result = runner.invoke(app, ["score", rules, examples, "-o", str(target)])
    assert result.exit_code == 0, result.stderr
    assert result.stdout == ""
    summary = json.loads(runner.invoke(app, ["score", rules, examples, "--json"]).stdout)
    lines = target.read_text().splitlines()
    assert lines[0].strip() == "HI 0.000  (TPR 0.500, FPR 0.500, α=0.5, λ=0.5)"
    for name, row in summary["by_action"].items():
        cells = [name, *(str(row[k]) for k in ("tp", "fp", "tn", "fn"))]
        assert cells in [_cells(line)[:5] for line in lines], name
    assert lines[-1] == "effects on 3 positives: precision 1.000, recall 1.000, exact next state 1.000"


def _cells(line: str) -> list[str]:
    return [cell.strip() for cell in line.strip("│").split("│")]
