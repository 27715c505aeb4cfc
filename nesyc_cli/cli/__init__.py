"""The `nesyc` command line: a thin typer shell, one module a subcommand.

Heavy libraries (clingo, litellm, pybullet) are imported inside the commands, so `nesyc --help` is fast.
"""

from __future__ import annotations

import typer
from typer.core import TyperGroup

from nesyc_cli import __version__
from nesyc_cli.errors import NesycError


class NesycGroup(TyperGroup):
    """Turns every NesycError raised below into one stderr line and a non-zero exit."""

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
    from nesyc_cli.cli import bench, collect, export_rules, induce, parse, plan, refine, report, run, score

    for module in (parse, induce, plan, refine, run, score, collect, export_rules, report):
        module.register(app)
    app.add_typer(bench.app, name="bench")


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
