"""`nesyc report`: one self-contained HTML page of a results folder."""

from __future__ import annotations

import typer


def report(
    results: str = typer.Argument(
        ..., metavar="RESULTS_DIR", help="Folder an experiment wrote (--results, --tables)."
    ),
    output: str = typer.Option(
        None,
        "-o",
        "--output",
        metavar="FILE",
        help="The HTML page to write (atomically); default RESULTS_DIR/report.html. Never stdout: it is not JSONL.",
    ),
    render: list[str] = typer.Option(
        [],
        "--render",
        metavar="DIR",
        help="Also show the contact sheets and GIFs of this `run --render` folder (repeatable).",
    ),
) -> None:
    """Write every table, plot, rendered episode and rule diff of a results folder into one HTML page
    that opens offline (pictures inline, no server, no CDN), with the commands, commits, seeds, timings
    and token costs the runs recorded.

    \b
      nesyc bench tasks --tables results/ && nesyc report results/ -o report.html
      nesyc report results/ --render renders/ -o report.html
    """
    from pathlib import Path

    from nesyc_cli import report as page
    from nesyc_cli.console import info
    from nesyc_cli.formats.records import check_writable, write_output

    target = output or str(Path(results) / "report.html")
    if target == "-":
        from nesyc_cli.errors import UsageError

        raise UsageError("the report is HTML, not data: give a file with -o FILE.html")
    check_writable(target)
    write_output(target, page.build(Path(results), [Path(r) for r in render]))
    info(f"wrote {target}")


def register(app: typer.Typer) -> None:
    app.command("report")(report)
