"""The `nesyc` command line: a thin typer shell, one module a subcommand.

Heavy libraries (clingo, litellm, pybullet) are imported inside the commands, so `nesyc --help` is fast.
"""

from __future__ import annotations

import click
import typer
from typer.core import TyperGroup

from nesyc_cli import __version__
from nesyc_cli.errors import NesycError


class _ReportedError(click.ClickException):
    def __init__(self, error: NesycError):
        super().__init__(str(error))
        self.exit_code = error.exit_code

    def show(self, file=None) -> None:
        click.echo(f"nesyc: error: {self.message}", err=True)


class NesycGroup(TyperGroup):
    """Turns every NesycError raised below into one stderr line and a non-zero exit."""

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except NesycError as error:
            raise _ReportedError(error) from None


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
def _root(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="Print the version and exit.")) -> None:
    pass


def _register() -> None:
    from nesyc_cli.cli import bench, parse, score

    for module in (parse, score):
        module.register(app)
    app.add_typer(bench.app, name="bench")


_register()


def main() -> None:
    app()
