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
    for name, sub in sorted(command.commands.items()):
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
    bad = runner.invoke(app, ["bench", "speed", "--only", "nope"])
    assert bad.stderr.startswith("nesyc: error: unknown bench entry 'nope': choose from scoring, induction")


def test_bench_tasks_saves_json_markdown_and_a_chart(runner, tmp_path):
    result = runner.invoke(
        app,
        [
            "bench",
            "tasks",
            "--envs",
            "crafting",
            "--settings",
            "static",
            "--methods",
            "clmasp",
            "-n",
            "1",
            "--seeds",
            "1",
            "--out",
            str(tmp_path),
        ],
    )
    assert result.exit_code == 0, result.stderr
    rows = [json.loads(line) for line in result.stdout.splitlines()]
    assert [(r["env"], r["setting"], r["method"], r["episodes"]) for r in rows] == [
        ("crafting", "static", "clmasp", 1)
    ]
    assert json.loads((tmp_path / "table1.json").read_text()) == rows
    assert "| clmasp |" in (tmp_path / "table1.md").read_text()
    assert (tmp_path / "table1.png").read_bytes()[:4] == b"\x89PNG"
