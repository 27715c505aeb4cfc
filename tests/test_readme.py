"""Every shell command in README.md runs as written, in order, from a copy of the repository's data.

The commands run in a temporary directory that holds copies of the shipped data folders and
tests/data, so the ones that regenerate shipped files (`-o experiences/...`, `-o rules/...`) write
into the copy; those files are deleted from the copy first and must come back byte-identical.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]
SHIPPED = ("envs", "rules", "experiences", "prompts")
SKIPPED = {
    "make": "make builds .venv in the checkout and `make test` would run this suite inside itself; "
    "`make run` is `nesyc run` as tested by tests/test_agent.py",
}
# git diff reports differences by its exit status; 1 means the two rule files differ, not a failure.
ALLOWED_STATUS = {"git": (0, 1)}


def readme_commands() -> list[tuple[int, str]]:
    """(line number, command) of every line of every ```sh block; bash itself drops the `# ...` notes."""
    out, in_block = [], False
    for number, line in enumerate((ROOT / "README.md").read_text(encoding="utf-8").splitlines(), 1):
        if line.startswith("```"):
            in_block = not in_block and line.strip() == "```sh"
        elif in_block and line.strip() and not line.lstrip().startswith("#"):
            out.append((number, line.strip()))
    return out


COMMANDS = readme_commands()


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    work = tmp_path_factory.mktemp("readme")
    for folder in SHIPPED:
        shutil.copytree(ROOT / folder, work / folder)
    shutil.copytree(ROOT / "tests" / "data", work / "tests" / "data")
    return work


def _environment(work: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env["LITELLM_LOCAL_MODEL_COST_MAP"] = "True"
    env["NESYC_CACHE_DIR"] = str(work / ".cache")
    return env


def _shipped_outputs(command: str) -> list[str]:
    """Paths under a shipped data folder that the command writes."""
    paths = re.findall(r"(?:-o\s+|write_seed_set\(')(\S+?)['\s)]", command + " ")
    return [p for p in paths if p.split("/")[0] in SHIPPED]


def test_the_readme_has_commands_and_names_no_path_outside_the_repo():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(COMMANDS) > 20
    assert "../" not in text and not re.search(r"[`(]/\w", text), "a path outside the repository"


@pytest.mark.parametrize(("number", "command"), COMMANDS, ids=[f"README.md:{n}" for n, _ in COMMANDS])
def test_readme_command_runs_as_written(number, command, workspace):
    program = command.split()[0]
    if program in SKIPPED:
        pytest.skip(SKIPPED[program])
    written = _shipped_outputs(command)
    for path in written:
        (workspace / path).unlink()
    result = subprocess.run(
        ["bash", "-o", "pipefail", "-c", command],
        cwd=workspace,
        env=_environment(workspace),
        capture_output=True,
        text=True,
        stdin=subprocess.DEVNULL,
    )
    allowed = ALLOWED_STATUS.get(program, (0,))
    assert result.returncode in allowed, f"README.md:{number}: {command}\n{result.stderr[-2000:]}"
    assert "Traceback" not in result.stderr
    for path in written:
        assert (workspace / path).read_bytes() == (ROOT / path).read_bytes(), f"{path} did not regenerate"
