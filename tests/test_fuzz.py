"""Fuzz every reader with malformed, deep, huge and non-UTF-8 inputs.

A broken input must give exactly one `nesyc: error:` line on stderr, a non-zero exit, no traceback, nothing on
stdout, and leave the -o file (and its directory) as it was. Inputs that random text happens to make valid may
exit 0, but must then say nothing on stderr. Hypothesis runs derandomized with a fixed number of examples.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from nesyc_cli.cli import app
from tests.conftest import GOLDEN

FUZZ = settings(
    max_examples=15,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.large_base_example],
)
OLD_OUTPUT = "untouched\n"
STATE_FACTS = "holds(at(mug_1,countertop_1),0).\nholds(robot_at(countertop_1),0).\n"


@dataclass(frozen=True)
class Reader:
    name: str
    base: bytes
    suffix: str
    args: tuple[str, ...]  # IN is the input (a path, or - for stdin), OUT the -o file
    stdin: bool = True
    json: bool = False

    def command(self, source: str, out: str, state: str) -> list[str]:
        swap = {"IN": source, "OUT": out, "STATE": state}
        return [swap.get(a, a) for a in self.args]


def _golden(name: str, lines: int | None = None) -> bytes:
    data = (GOLDEN / name).read_bytes()
    return data if lines is None else b"".join(data.splitlines(keepends=True)[:lines])


RULES = str(GOLDEN / "pickup.lp")
GOAL = ("--goal", "holding(mug_1)", "-o", "OUT")
READERS = [
    Reader("examples", _golden("examples.jsonl"), ".jsonl", ("score", RULES, "IN", "-o", "OUT"), json=True),
    Reader(
        "experiences",
        _golden("experiences.jsonl"),
        ".jsonl",
        ("parse", "IN", "--parser", "facts", "-o", "OUT"),
        json=True,
    ),
    Reader("state-facts", STATE_FACTS.encode(), ".lp", ("plan", "--rules", RULES, "--state", "IN", *GOAL)),
    Reader(
        "state-jsonl",
        _golden("examples.jsonl", lines=1),
        ".jsonl",
        ("plan", "--rules", RULES, "--state", "IN", *GOAL),
        json=True,
    ),
    Reader(
        "goal",
        b"holding(mug_1)\n",
        ".txt",
        ("plan", "--rules", RULES, "--state", "STATE", "--goal", "IN", "-o", "OUT"),
    ),
    Reader(
        "rules", _golden("pickup.lp"), ".lp", ("score", "IN", str(GOLDEN / "examples.jsonl"), "-o", "OUT")
    ),
    Reader(
        "templates",
        _golden("templates.yaml"),
        ".yaml",
        ("parse", str(GOLDEN / "experiences.jsonl"), "--env", "IN", "-o", "OUT"),
        stdin=False,
    ),
]
BY_NAME = {r.name: r for r in READERS}


def _deep(reader: Reader, depth: int) -> bytes:
    """A well-formed input but for nesting `depth` levels deep, past every depth limit."""
    atom = "f(" * depth + "a" + ")" * depth
    if reader.json:
        nest = "[" * depth + "]" * depth
        return reader.base.rstrip(b"\n")[:-1] + f', "extra": {nest}}}\n'.encode()
    if reader.name == "templates":
        return reader.base + f"slots: {'[' * depth}{']' * depth}\n".encode()
    if reader.name == "rules":
        return reader.base + f"p({atom}).\n".encode()
    if reader.name == "goal":
        return f"holding({atom})\n".encode()
    return reader.base + f"holds({atom},0).\n".encode()


def _huge(reader: Reader, size: int) -> bytes:
    """An input whose last line is `size` characters long and never closed."""
    if reader.json:
        return reader.base + b'{"id": "' + b"x" * size + b"\n"
    if reader.name == "templates":
        return reader.base + b"failure: [" + b"x, " * (size // 3) + b"\n"
    return reader.base + b"p(" + b"a," * (size // 2) + b"\n"


@st.composite
def broken(draw, reader: Reader) -> bytes:
    """An input that is invalid by construction."""
    kind = draw(
        st.sampled_from(
            ["non-utf8", "deep", "huge", "truncated"] if reader.json else ["non-utf8", "deep", "huge"]
        )
    )
    if kind == "non-utf8":  # every base is ASCII, so any byte >= 0x80 on its own is not UTF-8
        at = draw(st.integers(0, len(reader.base)))
        return reader.base[:at] + bytes([draw(st.integers(0x80, 0xFF))]) + reader.base[at:]
    if kind == "deep":
        return _deep(reader, draw(st.sampled_from([101, 1_000, 5_000, 100_000])))
    if kind == "huge":
        return _huge(reader, draw(st.integers(10_000, 200_000)))
    lines = reader.base.splitlines(keepends=True)
    index = draw(st.integers(0, len(lines) - 1))
    cut = draw(st.integers(1, len(lines[index].rstrip()) - 1))  # a proper prefix of an object is never JSON
    return b"".join(lines[:index]) + lines[index][:cut] + b"\n" + b"".join(lines[index + 1 :])


def _noisy(alphabet: st.SearchStrategy[str]):
    @st.composite
    def noisy(draw, reader: Reader) -> bytes:
        """The base input with random text put in at a random place: valid or not, never a crash."""
        text = draw(st.text(alphabet, min_size=1, max_size=60)).encode("utf-8")
        at = draw(st.integers(0, len(reader.base)))
        return reader.base[:at] + text + reader.base[at:]

    return noisy


ascii_noise = _noisy(st.characters(min_codepoint=1, max_codepoint=127))
unicode_noise = _noisy(st.characters(min_codepoint=128, exclude_categories=("Cs",)))


@dataclass
class Outcome:
    exit_code: int
    stdout: str
    stderr: str
    untouched: bool = False  # the -o file holds its old text and nothing else appeared beside it


def _run(reader: Reader, data: bytes, via_stdin: bool, isolated: bool = False) -> Outcome:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        source = folder / f"input{reader.suffix}"
        source.write_bytes(data)
        out = folder / "out"
        out.write_text(OLD_OUTPUT)
        state = folder / "state.lp"
        state.write_text(STATE_FACTS)
        args = reader.command("-" if via_stdin else str(source), str(out), str(state))
        outcome = (_in_subprocess if isolated else _in_process)(args, data if via_stdin else None)
        files = sorted(p.name for p in folder.iterdir())
        outcome.untouched = out.read_text() == OLD_OUTPUT and files == sorted(
            [source.name, "out", "state.lp"]
        )
        return outcome


def _in_process(args: list[str], stdin: bytes | None) -> Outcome:
    result = CliRunner().invoke(app, args, input=stdin)
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert "Traceback" not in result.output
    return Outcome(result.exit_code, result.stdout, result.stderr)


def _in_subprocess(args: list[str], stdin: bytes | None) -> Outcome:
    """For inputs that may kill the process (a crash inside clingo), which no in-process check survives."""
    env = dict(os.environ, LITELLM_LOCAL_MODEL_COST_MAP="True")
    done = subprocess.run(
        [sys.executable, "-m", "nesyc_cli", *args], input=stdin, capture_output=True, env=env
    )
    stderr = done.stderr.decode("utf-8", "replace")
    assert "Traceback" not in stderr
    return Outcome(done.returncode, done.stdout.decode("utf-8", "replace"), stderr)


def _assert_one_error_line(outcome: Outcome) -> None:
    assert outcome.exit_code != 0
    assert outcome.stderr.startswith("nesyc: error: "), outcome.stderr[:500]
    assert outcome.stderr.count("\n") == 1 and len(outcome.stderr) < 1_000, outcome.stderr[:500]
    assert outcome.stdout == ""
    assert outcome.untouched


def _assert_no_crash(outcome: Outcome) -> None:
    if outcome.exit_code == 0:
        assert "error" not in outcome.stderr
    else:
        _assert_one_error_line(outcome)


@pytest.mark.parametrize("reader", READERS, ids=lambda r: r.name)
def test_broken_input_is_one_line(reader):
    @FUZZ
    @given(data=broken(reader), via_stdin=st.booleans() if reader.stdin else st.just(False))
    def check(data, via_stdin):
        _assert_one_error_line(_run(reader, data, via_stdin))

    check()


@pytest.mark.parametrize("reader", READERS, ids=lambda r: r.name)
def test_random_ascii_text_never_crashes(reader):
    @FUZZ
    @given(data=ascii_noise(reader))
    def check(data):
        _assert_no_crash(_run(reader, data, False))

    check()


@pytest.mark.parametrize("reader", READERS, ids=lambda r: r.name)
def test_random_unicode_text_never_crashes(reader):
    @FUZZ
    @given(data=unicode_noise(reader))
    def check(data):
        _assert_no_crash(_run(reader, data, False, isolated=reader.name == "rules"))

    check()
