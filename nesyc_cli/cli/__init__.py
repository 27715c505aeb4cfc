"""The `nesyc` command line: a thin typer shell, one module a subcommand.

Heavy libraries (clingo, litellm, pybullet) are imported inside the commands, so `nesyc --help` is fast.
"""

from __future__ import annotations

import typer
from typer.core import TyperGroup

from nesyc_cli import __version__
from nesyc_cli.errors import NesycError

BENCH_HELP = "Benchmarks: speed ratios from one run, and task tables."
# subcommand groups built only when named: `nesyc bench` declares dozens of options, and every other
# command's start-up (its --help too) would pay for them
LAZY_GROUPS = {"bench": ("nesyc_cli.cli.bench", BENCH_HELP)}


class NesycGroup(TyperGroup):
    """Turns every NesycError raised below into one stderr line and a non-zero exit; builds the lazy
    groups on first use."""

    listing = False  # while the top-level help lists the commands: a lazy group shows its help only

    def list_commands(self, ctx):
        return [*super().list_commands(ctx), *(n for n in LAZY_GROUPS if n not in self.commands)]

    def get_command(self, ctx, cmd_name):
        command = super().get_command(ctx, cmd_name)
        if command is not None or cmd_name not in LAZY_GROUPS:
            return command
        module, help_text = LAZY_GROUPS[cmd_name]
        if self.listing:
            return TyperGroup(name=cmd_name, help=help_text)
        import importlib

        import typer.main

        command = typer.main.get_command(importlib.import_module(module).app)
        command.name = cmd_name
        self.add_command(command, cmd_name)
        return command

    def format_commands(self, ctx, formatter):
        self.listing = True
        try:
            super().format_commands(ctx, formatter)
        finally:
            self.listing = False

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except NesycError as error:
            typer.echo(f"nesyc: error: {_one_line(str(error))}", err=True)
            raise typer.Exit(error.exit_code) from None
        except KeyboardInterrupt:  # caught here, since click would turn it into its own "Aborted!"
            typer.echo("nesyc: interrupted", err=True)
            raise typer.Exit(130) from None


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


def _register() -> None:
    from nesyc_cli.cli import collect, export_rules, induce, parse, plan, refine, report, run, score

    for module in (parse, induce, plan, refine, run, score, collect, export_rules, report):
        module.register(app)


_register()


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
