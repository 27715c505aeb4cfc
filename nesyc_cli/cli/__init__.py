"""The `nesyc` command line: a thin typer shell, one module a subcommand.

Each subcommand's module is imported, and its options declared, only when the command is named (COMMANDS),
and heavy libraries (clingo, litellm, pybullet) only inside the commands, so every `--help` is fast.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from functools import partial
from typing import Any

import typer
from typer.core import TyperCommand, TyperGroup

from nesyc_cli import __version__
from nesyc_cli.errors import NesycError

BENCH_HELP = "Benchmarks: speed ratios from one run, and task tables."
# name -> (module, first sentence of its help). The listing of `nesyc --help` shows these sentences, so
# no command has to be built for it; tests/test_cli.py holds them to the commands' docstrings.
COMMANDS = {
    "parse": (
        "nesyc_cli.cli.parse",
        "Turn experiences into transition examples (JSONL), or an instruction into goal atoms.",
    ),
    "induce": ("nesyc_cli.cli.induce", "Learn preconditions and effects as clingo rules from examples."),
    "plan": (
        "nesyc_cli.cli.plan",
        "Find a shortest plan with the rules, from a state to a goal, by incremental clingo solving.",
    ),
    "refine": (
        "nesyc_cli.cli.refine",
        "Re-learn rules over T ∪ M from a run log, and print what changed (added, removed, changed, with HI).",
    ),
    "run": (
        "nesyc_cli.cli.run",
        "Run the NeSyC agent (or a baseline) and report SR, GC and Step (paper Table 1).",
    ),
    "score": (
        "nesyc_cli.cli.score",
        "Score a rule program on examples: HI, TPR/FPR, TP/FP/TN/FN per source and action, effect quality.",
    ),
    "collect": (
        "nesyc_cli.cli.collect",
        "Write experience episodes (JSONL, one a line) of an expert that follows the reference plan and "
        "sometimes tries an action that fails.",
    ),
    "export-rules": (
        "nesyc_cli.cli.export_rules",
        "Write the ground-truth rules (expert knowledge for CLMASP, reference for rule F1), sorted by "
        "action, then kind (precondition, add, delete), then text.",
    ),
    "report": (
        "nesyc_cli.cli.report",
        "Write every table, plot, rendered episode and rule diff of a results folder into one HTML page "
        "that opens offline (pictures inline, no server, no CDN), with the commands, commits, seeds, "
        "timings and token costs the runs recorded.",
    ),
    "bench": ("nesyc_cli.cli.bench", BENCH_HELP),
}


Lazy = dict[str, tuple[Callable[[], Any], str]]  # name -> (build the command, its help)


class LazyGroup(TyperGroup):
    """A group that builds a command only when it is named, from `lazy`: name -> (build, help). While
    its --help lists the commands, it shows a stand-in with that help instead, so listing builds none."""

    def __init__(self, *, lazy: Lazy | None = None, **attrs: Any):
        super().__init__(**attrs)
        self.lazy = lazy or {}
        self.listing = False

    def list_commands(self, ctx):
        return [*super().list_commands(ctx), *(n for n in self.lazy if n not in self.commands)]

    def get_command(self, ctx, cmd_name):
        command = super().get_command(ctx, cmd_name)
        if command is not None or cmd_name not in self.lazy:
            return command
        build, help_text = self.lazy[cmd_name]
        if self.listing:
            return TyperCommand(name=cmd_name, help=help_text)
        command = build()
        self.add_command(command, cmd_name)
        return command

    def format_commands(self, ctx, formatter):
        self.listing = True
        try:
            super().format_commands(ctx, formatter)
        finally:
            self.listing = False


class NesycGroup(LazyGroup):
    """The top level: the commands of COMMANDS, and every NesycError raised below turned into one
    stderr line and a non-zero exit."""

    def __init__(self, **attrs: Any):
        lazy: Lazy = {
            name: (partial(_build, module, name), text) for name, (module, text) in COMMANDS.items()
        }
        super().__init__(lazy=lazy, **attrs)

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except NesycError as error:
            typer.echo(f"nesyc: error: {_one_line(str(error))}", err=True)
            raise typer.Exit(error.exit_code) from None
        except KeyboardInterrupt:  # caught here, since click would turn it into its own "Aborted!"
            typer.echo("nesyc: interrupted", err=True)
            raise typer.Exit(130) from None


def _build(module_name: str, name: str) -> Any:
    """The command of a module under nesyc_cli/cli/: what its register() declares, or its app (a group
    of commands, built lazily too)."""
    import typer.main

    module = importlib.import_module(module_name)
    if hasattr(module, "register"):
        single = typer.Typer(add_completion=False, rich_markup_mode=None)
        module.register(single)
        return typer.main.get_command(single)
    return lazy_group(module.app, name)


def lazy_group(sub: typer.Typer, name: str) -> LazyGroup:
    """A typer app of plain commands (no callback, no groups) as a LazyGroup."""
    import inspect

    import typer.main

    assert not (sub.registered_callback or sub.registered_groups), f"{name}: only commands are built lazily"

    def build(info):
        return typer.main.get_command_from_info(
            info, pretty_exceptions_short=sub.pretty_exceptions_short, rich_markup_mode=sub.rich_markup_mode
        )

    lazy: Lazy = {
        info.name or typer.main.get_command_name(info.callback.__name__): (  # type: ignore[union-attr]
            partial(build, info),
            info.help or inspect.getdoc(info.callback) or "",
        )
        for info in sub.registered_commands
    }
    return LazyGroup(
        name=name,
        lazy=lazy,
        help=inspect.cleandoc(_given(sub.info.help) or ""),
        no_args_is_help=_given(sub.info.no_args_is_help),
        rich_markup_mode=sub.rich_markup_mode,
    )


def _given(value: Any) -> Any:
    """A typer setting, or its default when the app left it unset."""
    return getattr(value, "value", value)


def _one_line(message: str) -> str:
    return " ".join(part.strip() for part in message.splitlines() if part.strip())


app = typer.Typer(
    cls=NesycGroup,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    help="Learn action preconditions and effects as clingo rules, plan with them, and re-learn them "
    "when the world changes (NeSyC, ICLR 2025).\n\n"
    "Stages read a file or - (stdin) and write -o FILE (default stdout), so they compose:\n\n"
    "  nesyc parse experiences.jsonl | nesyc score rules.lp -",
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"nesyc {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    pass


def main() -> None:
    try:
        app()
    except KeyboardInterrupt:
        typer.echo("nesyc: interrupted", err=True)
        raise SystemExit(130) from None
    except BrokenPipeError:  # the reader of a pipe went away (e.g. `| head`): not an error of ours
        _drop_stdout()
        raise SystemExit(0) from None
    except SystemExit as done:
        _flush_stdout(report=not done.code)
        raise


def _flush_stdout(report: bool) -> None:
    """Flush before Python exits, so a write error is one line of ours (or none, if already reported)."""
    import sys

    if sys.stdout is None:
        return
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        _drop_stdout()
    except OSError as exc:
        _drop_stdout()
        if report:
            # imported on error only: every exit, --help too, passes here
            from nesyc_cli.formats.records import cannot_write

            typer.echo(f"nesyc: error: {cannot_write('<stdout>', exc)}", err=True)
            raise SystemExit(1) from None


def _drop_stdout() -> None:
    import os
    import sys

    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
