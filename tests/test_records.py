import io
import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from nesyc_cli.cli import app
from nesyc_cli.errors import InputError, OutputError
from nesyc_cli.formats.records import check_writable, read_episodes, read_examples, read_text, write_output
from nesyc_cli.logic.terms import TermSyntaxError, parse_atom
from tests.conftest import GOLDEN


def test_reads_both_experience_layouts():
    episodes = read_episodes(str(GOLDEN / "experiences.jsonl"))
    assert [len(e.trajectory) for e in episodes] == [2, 1]
    paper = episodes[1]
    assert paper.trajectory[0].affordance is True
    assert paper.trajectory[0].action_atom == "open(fridge_1)"
    assert episodes[0].trajectory[1].affordance is False
    assert episodes[0].line == 1 and paper.line == 2


def test_examples_round_trip():
    examples = read_examples(str(GOLDEN / "examples.jsonl"))
    lines = (GOLDEN / "examples.jsonl").read_text().splitlines()
    assert [json.loads(line) for line in lines] == [e.to_json() for e in examples]


@pytest.mark.parametrize(
    "line, message",
    [
        (
            '{"id": "a", "label": 1, "action": "p(a)", "state": [',
            "bad.jsonl:2: invalid JSON: Expecting value (column 53)",
        ),
        ('{"id": "a", "action": "p(a)", "state": []}', 'bad.jsonl:2: missing field "label"'),
        ('{"id": "a", "label": 1, "action": "p(a)"}', 'bad.jsonl:2: missing field "state"'),
        (
            '{"id": "a", "label": 1, "action": "p(a)", "state": "at(a,b)"}',
            'bad.jsonl:2: field "state" must be an array, got string',
        ),
        (
            '{"id": "a", "label": 2, "action": "p(a)", "state": []}',
            'bad.jsonl:2: unknown label 2: use 1/0, true/false or "true"/"false"',
        ),
        (
            '{"id": "a", "label": 1, "action": "p(a", "state": []}',
            "bad.jsonl:2: field \"action\": unexpected end of atom 'p(a'",
        ),
        (
            '{"id": "a", "label": 1, "action": "p(a)", "state": [], "source": "X"}',
            'bad.jsonl:2: field "source" must be "T" or "M", got "X"',
        ),
        ("[1, 2]", "bad.jsonl:2: expected a JSON object, got array"),
    ],
)
def test_bad_example_lines_name_file_and_line(tmp_path, line, message):
    good = '{"id": "g", "label": 0, "action": "p(a)", "state": []}'
    path = tmp_path / "bad.jsonl"
    path.write_text(good + "\n" + line + "\n")
    with pytest.raises(InputError) as info:
        read_examples(str(path))
    assert str(info.value).replace(str(tmp_path) + "/", "") == message


def test_empty_file_is_an_error(tmp_path):
    path = tmp_path / "empty.jsonl"
    path.write_text("\n\n")
    with pytest.raises(InputError, match="empty.jsonl: empty file: expected one JSON object per line"):
        read_examples(str(path))


def test_bad_trajectory_step_is_located(tmp_path):
    path = tmp_path / "exp.jsonl"
    path.write_text(
        json.dumps({"episode": "e", "trajectory": [{"action": "go", "affordance": "maybe"}]}) + "\n"
    )
    with pytest.raises(InputError) as info:
        read_episodes(str(path))
    assert str(info.value).endswith(
        'exp.jsonl:1: trajectory step 0: unknown affordance "maybe": use 1/0, true/false or "true"/"false"'
    )


def test_atomic_write_keeps_old_file_on_failure(tmp_path):
    target = tmp_path / "out.lp"
    target.write_text("old\n")
    write_output(str(target), "new\n")
    assert target.read_text() == "new\n"
    with pytest.raises(OutputError, match="directory .* does not exist"):
        write_output(str(tmp_path / "missing" / "x.lp"), "x")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.lp"]


# ---------------------------------------------------------------- files and devices (issue 11)


def _char_device(tmp_path, name: str, system: str) -> Path:
    """A character device to write to: a private copy of /dev/null or /dev/full when root (so a regression
    replaces the copy, not the machine's), else the real one, which a non-root user cannot replace."""
    if os.geteuid() != 0:
        return Path(system)
    device = tmp_path / name
    os.mknod(device, 0o666 | stat.S_IFCHR, os.stat(system).st_rdev)
    return device


def test_a_device_is_written_through_not_replaced(tmp_path):
    null = _char_device(tmp_path, "null", "/dev/null")
    write_output(str(null), "p.\n")
    assert stat.S_ISCHR(os.lstat(null).st_mode)


def test_a_full_device_fails_before_any_work(tmp_path):
    full = _char_device(tmp_path, "full", "/dev/full")
    with pytest.raises(OutputError) as info:
        check_writable(str(full))
    assert str(info.value) == f"{full}: cannot write: no space left on device; free some or write elsewhere"
    assert stat.S_ISCHR(os.lstat(full).st_mode)


def test_a_symlink_is_kept_and_its_target_written(tmp_path):
    target, link = tmp_path / "target.lp", tmp_path / "link.lp"
    target.write_text("old\n")
    link.symlink_to(target)
    write_output(str(link), "new\n")
    assert link.is_symlink() and target.read_text() == "new\n"
    dangling = tmp_path / "dangling.lp"
    dangling.symlink_to(tmp_path / "created.lp")
    write_output(str(dangling), "x.\n")
    assert dangling.is_symlink() and (tmp_path / "created.lp").read_text() == "x.\n"


def test_a_fifo_is_written_through(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)  # a reader is there, so opening to write won't wait
    try:
        write_output(str(fifo), "p.\n")
        received = os.read(reader, 100)
    finally:
        os.close(reader)
    assert received == b"p.\n" and stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_a_proc_fd_link_is_written_through(tmp_path):
    with open(tmp_path / "out.lp", "w") as handle:
        write_output(f"/proc/self/fd/{handle.fileno()}", "p.\n")
    assert (tmp_path / "out.lp").read_text() == "p.\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.lp"]


def test_an_output_where_no_file_can_be_made_fails_before_any_work(runner):
    result = runner.invoke(app, ["induce", str(GOLDEN / "examples.jsonl"), "-o", "/proc/x.lp"])
    # induce reports each round on stderr, so one line means it never started
    assert result.exit_code == 1
    assert (
        result.stderr
        == "nesyc: error: /proc/x.lp: cannot write: no file can be made there; choose another path with -o\n"
    )


def _nesyc(command: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, LITELLM_LOCAL_MODEL_COST_MAP="True")
    return subprocess.run(
        f"{sys.executable} -m nesyc_cli {command}", shell=True, capture_output=True, text=True, env=env
    )


@pytest.mark.parametrize(
    "command, message",
    [
        (
            "export-rules --env household > /dev/full",
            "<stdout>: cannot write: no space left on device; free some or write elsewhere",
        ),
        (
            "export-rules --env household >&-",
            "<stdout>: cannot write: stdout is closed; give -o FILE or redirect it",
        ),
        ("induce - <&-", "<stdin>: cannot read: stdin is closed; pipe data in or give a file"),
    ],
)
def test_closed_and_full_standard_streams_are_one_line(command, message):
    done = _nesyc(command)
    assert (done.returncode, done.stderr) == (1, f"nesyc: error: {message}\n")


# ---------------------------------------------------------------- reading (issue 11)


def test_a_non_utf8_byte_is_located_by_line(tmp_path, monkeypatch):
    path = tmp_path / "bad.jsonl"
    path.write_bytes((GOLDEN / "examples.jsonl").read_bytes() + b'{"id": "\xff"}\n')
    lines = len((GOLDEN / "examples.jsonl").read_bytes().splitlines())
    reason = "not UTF-8: byte 0xff at column 9; save the file as UTF-8"
    with pytest.raises(InputError) as info:
        read_examples(str(path))
    assert str(info.value) == f"{path}:{lines + 1}: {reason}"
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(path.read_bytes())))
    with pytest.raises(InputError) as info:
        read_text("-")
    assert str(info.value) == f"<stdin>:{lines + 1}: {reason}"


def _scripted(path: str) -> None:
    from nesyc_cli.llm import Client, LLMConfig

    Client(LLMConfig(model=f"scripted:{path}")).complete([{"role": "user", "content": "x"}])


READERS = {
    "examples": read_examples,
    "experiences": read_episodes,
    "rules": lambda p: __import__("nesyc_cli.asp", fromlist=["asp"]).load_rule_file(p),
    "templates": lambda p: __import__("nesyc_cli.templates", fromlist=["t"]).TemplateSet.load(p),
    "scripted replies": _scripted,
}


@pytest.mark.parametrize("reader", READERS.values(), ids=READERS.keys())
def test_every_reader_words_cannot_read_alike(tmp_path, reader):
    for path, reason in [
        (tmp_path / "missing", "no such file; check the path"),
        (tmp_path, "is a directory; give a file"),
    ]:
        with pytest.raises(InputError) as info:
            reader(str(path))
        assert str(info.value) == f"{path}: cannot read: {reason}"


@pytest.mark.parametrize(
    "extra, message",
    [
        ("[" * 99 + "]" * 99, None),  # the line's object is the first level
        ("[" * 100 + "]" * 100, "JSON nested deeper than 100 levels"),
        ("[" * 1000 + "]" * 1000, "JSON nested deeper than 100 levels"),
        ("[" * 100_000 + "]" * 100_000, "JSON nested deeper than 100 levels"),
        (
            "1" * 5000,
            "invalid JSON: Exceeds the limit (4300 digits) for integer string conversion: value has 5000 digits; use sys.set_int_max_str_digits() to increase the limit",
        ),
        ('"\\ud800"', "a string holds a lone surrogate escape (\\ud800-\\udfff), which is not text"),
    ],
)
def test_json_depth_and_oddities(tmp_path, extra, message):
    path = tmp_path / "x.jsonl"
    path.write_text('{"id": "a", "label": 1, "action": "p(a)", "state": [], "x": ' + extra + "}\n")
    if message is None:
        assert len(read_examples(str(path))) == 1
        return
    with pytest.raises(InputError) as info:
        read_examples(str(path))
    assert str(info.value) == f"{path}:1: {message}"


def test_weight_must_be_finite(tmp_path):
    path = tmp_path / "x.jsonl"
    path.write_text('{"id": "a", "label": 1, "action": "p(a)", "state": [], "weight": NaN}\n')
    with pytest.raises(InputError, match='x.jsonl:1: field "weight" must be a finite number, not negative'):
        read_examples(str(path))


@pytest.mark.parametrize(
    "atom, message",
    [
        ("f(" * 99 + "a" + ")" * 99, None),
        ("f(" * 100 + "a" + ")" * 100, "atom nested deeper than 100 levels: 'f(f(f(f("),
        ("f(" * 5000 + "a" + ")" * 5000, "atom nested deeper than 100 levels: 'f(f(f(f("),
        ("p(12345678901)", "number '12345678901' is out of clingo's range in atom 'p(12345678901)'"),
        (
            "at(café_1,table_1)",
            "non-ASCII character 'é' in atom 'at(café_1,table_1)': names must be ASCII letters, digits and _ "
            "(as clingo's are); write it in ASCII",
        ),
    ],
)
def test_atom_depth_range_and_non_ascii_names(atom, message):
    if message is None:
        assert str(parse_atom(atom)) == atom
        return
    with pytest.raises(TermSyntaxError) as info:
        parse_atom(atom)
    assert str(info.value).startswith(message) and len(str(info.value)) < 200


def test_rule_text_nested_too_deep_is_refused_before_clingo(tmp_path):
    from nesyc_cli import asp

    path = tmp_path / "deep.lp"
    path.write_text(
        "p(a).\n% (((((\np(" + "f(" * 20_000 + "a" + ")" * 20_000 + ").\n"
    )  # clingo dies at 20000
    with pytest.raises(InputError) as info:
        asp.load_rule_file(str(path))
    assert str(info.value) == f"{path}:3: terms nested deeper than 100 levels"


def test_non_ascii_object_names_in_observations_are_refused(runner, tmp_path):
    episode = json.loads((GOLDEN / "experiences.jsonl").read_text().splitlines()[0])
    path = tmp_path / "exp.jsonl"
    path.write_text(json.dumps(episode, ensure_ascii=False).replace("mug 1", "café 1") + "\n")
    result = runner.invoke(app, ["parse", str(path), "--env", str(GOLDEN / "templates.yaml")])
    assert result.exit_code == 1 and result.stdout == ""
    assert result.stderr == (
        f"nesyc: error: {path}:1: episode {episode['episode']}: object name 'café 1' is not ASCII; "
        "clingo names must be, so write it in ASCII\n"
    )


def test_a_multi_line_reason_is_one_line(runner, tmp_path):
    path = tmp_path / "t.yaml"
    path.write_bytes(b"slots: {}\n\x1f\n")
    result = runner.invoke(app, ["parse", str(GOLDEN / "experiences.jsonl"), "--env", str(path)])
    assert result.stderr == f"nesyc: error: {path}:2: bad YAML: special characters are not allowed\n"


def test_run_checks_the_env_before_any_work(runner):
    experiences = str(Path(__file__).parents[1] / "experiences" / "household_complete.jsonl")
    result = runner.invoke(app, ["run", "--env", "bogus", "--experiences", experiences, "-n", "1"])
    assert result.exit_code == 1
    assert result.stderr == (
        "nesyc: error: unknown env 'bogus': choose one of household, virtualhome, crafting, tabletop "
        "or pddl:DOMAIN.pddl:PROBLEM.pddl\n"
    )


def test_a_goal_too_long_to_be_a_file_name_is_read_as_atoms(runner, tmp_path):
    state = tmp_path / "state.lp"
    state.write_text("holds(robot_at(countertop_1),0).\n")
    goal = "f(" * 5000 + "a" + ")" * 5000
    result = runner.invoke(
        app, ["plan", "--rules", str(GOLDEN / "pickup.lp"), "--state", str(state), "--goal", goal]
    )
    assert result.exit_code == 1
    assert result.stderr.startswith("nesyc: error: --goal:1: atom nested deeper than 100 levels: 'f(f(f(")
    assert result.stderr.count("\n") == 1
