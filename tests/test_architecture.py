"""The boundaries the layout promises: one clingo importer, one litellm importer, a light `--help`."""

import ast
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).parents[1] / "nesyc_cli"


def _importers(module: str) -> set[str]:
    found = set()
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = []
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            if any(name == module or name.startswith(module + ".") for name in names):
                found.add(path.relative_to(PACKAGE).as_posix())
    return found


def test_only_the_asp_package_imports_clingo():
    importers = _importers("clingo")
    assert importers and all(path.startswith("asp/") for path in importers), importers


def test_only_llm_py_imports_litellm():
    assert _importers("litellm") == {"llm.py"}


def test_only_the_tabletop_simulator_imports_pybullet():
    assert _importers("pybullet") == {"envs/tabletop/sim.py"}


def test_subcommand_help_imports_no_heavy_module():
    """`nesyc X --help` must stay fast: no clingo, litellm, pybullet, nor pydantic (typer 0.29 pulls it in)."""
    code = (
        "import sys\n"
        "from typer.testing import CliRunner\n"
        "from nesyc_cli.cli import app\n"
        "for name in ('score', 'plan', 'run', 'induce', 'bench'):\n"
        "    assert CliRunner().invoke(app, [name, '--help']).exit_code == 0, name\n"
        "heavy = ('clingo', 'litellm', 'pybullet', 'pydantic')\n"
        "print(' '.join(m for m in heavy if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
