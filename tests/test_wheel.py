"""The wheel carries the data folders, and the installed tool works from any directory."""

import os
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    work = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--quiet",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(work),
            str(ROOT),
        ],
        check=True,
        capture_output=True,
    )
    wheel = next(work.glob("nesyc-*.whl"))
    venv = work / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    site = next((venv / "lib").glob("python3.*/site-packages"))
    with zipfile.ZipFile(wheel) as archive:
        archive.extractall(site)
        names = archive.namelist()
    # the dependencies come from the development venv; its editable hook is not a site dir here
    (site / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return venv, names


def _run(venv, *args, cwd):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH",)}
    code = "import sys; from nesyc_cli.cli import main; sys.argv = ['nesyc'] + sys.argv[1:]; main()"
    return subprocess.run(
        [str(venv / "bin" / "python"), "-c", code, *args], cwd=cwd, capture_output=True, text=True, env=env
    )


def test_wheel_contains_the_data_folders(installed):
    _, names = installed
    for folder in ("envs", "rules", "experiences", "prompts"):
        assert any(n.startswith(f"nesyc_cli/_data/{folder}/") for n in names), folder
    assert "nesyc_cli/_data/prompts/parse.yaml" in names


def test_installed_tool_runs_from_another_directory(installed, tmp_path):
    venv, _ = installed
    help_run = _run(venv, "--help", cwd=tmp_path)
    assert help_run.returncode == 0 and "Usage: nesyc" in help_run.stdout
    where = subprocess.run(
        [
            str(venv / "bin" / "python"),
            "-c",
            "import nesyc_cli.data as d; print(d.data_path('prompts', 'parse.yaml'))",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=True,
    )
    assert "/site-packages/nesyc_cli/_data/prompts/parse.yaml" in where.stdout
    (tmp_path / "r.lp").write_text(":- action(go(X),T), not holds(free(X),T).\n")
    (tmp_path / "e.jsonl").write_text('{"id": "a", "label": 0, "action": "go(x)", "state": []}\n')
    scored = _run(venv, "score", "r.lp", "e.jsonl", "--json", cwd=tmp_path)
    assert scored.returncode == 0, scored.stderr
    assert '"tn": 1' in scored.stdout
