"""`nesyc score`: the hypothesis interpreter Ψ_interp."""

from __future__ import annotations

from typing import TYPE_CHECKING

import typer

from nesyc_cli.cli import options

if TYPE_CHECKING:
    from rich.console import Console

TEXT_WIDTH = 120  # columns of a table written to a file


def score(
    rules: str = typer.Argument(..., metavar="RULES.lp", help="Rule program to evaluate."),
    examples: str = typer.Argument(..., metavar="EXAMPLES", help="Example file (JSONL), or - for stdin."),
    alpha: float = options.ALPHA,
    lam: float = options.LAMBDA,
    as_json: bool = typer.Option(False, "--json", help="Print the scores as one JSON object on stdout."),
    explain: bool = typer.Option(
        False,
        "--explain",
        help="Print the examples each rule wrongly blocks or wrongly admits "
        "(the feedback the LLM generator receives).",
    ),
    exact: bool = typer.Option(
        False, "--exact", help="One clingo solve per example (the slow reference) instead of one batch solve."
    ),
    background: list[str] = typer.Option(
        [],
        "--background",
        "-b",
        metavar="BK.lp",
        help="Background knowledge added to the rules (repeatable).",
    ),
    clingo_option: list[str] = typer.Option(
        [], "--clingo", metavar="OPT", help="Pass an option to clingo, e.g. --clingo=--seed=1 (repeatable)."
    ),
    against: str = typer.Option(
        None,
        "--against",
        metavar="EXPERT.lp",
        help="Also report rule F1 against these reference rules (behavioural match "
        "on the examples), as the paper's Tables 13-14.",
    ),
    output: str = typer.Option(
        None,
        "-o",
        "--output",
        metavar="FILE",
        help="Write here (atomically): the JSON with --json, the explanation with --explain, else the table "
        "(which otherwise goes to stderr).",
    ),
    time_limit: float = options.TIME_LIMIT,
    ground_limit: int = options.GROUND_LIMIT,
) -> None:
    """Score a rule program on examples: HI, TPR/FPR, TP/FP/TN/FN per source and action, effect quality.

    \b
      nesyc score rules/household.lp examples.jsonl
      nesyc parse exp.jsonl | nesyc score rules.lp - --json | jq .hi
      nesyc score learned.lp examples.jsonl --explain
      nesyc score learned.lp examples.jsonl -o scores.txt
    """
    import json

    from nesyc_cli import asp, scoring
    from nesyc_cli.console import err
    from nesyc_cli.errors import UsageError
    from nesyc_cli.formats.records import check_writable, read_examples, write_output

    if rules == "-" and examples == "-":
        raise UsageError("only one input can be - (stdin): give RULES.lp or EXAMPLES as a file")
    check_writable(output)
    options.apply_limits(time_limit, ground_limit)
    program = asp.load_rule_file(rules)
    options.warn_if_no_action_rules(program, "<stdin>" if rules == "-" else rules)
    for path in background:
        program.rules.extend(asp.load_rule_file(path).rules)
    data = read_examples(examples)
    results = scoring.evaluate(program, scoring.ExampleSet(data), exact=exact, options=clingo_option)
    summary = scoring.summarize(data, results, alpha, lam)
    if against:
        from nesyc_cli.compare.f1 import rule_f1

        summary["rule_f1"] = rule_f1(program, asp.load_rule_file(against), data)
    if as_json:
        write_output(output, json.dumps(summary, sort_keys=False) + "\n")
    elif explain:
        write_output(output, scoring.explain(program, data, results))
    if as_json:
        return
    if output is not None and not explain:
        write_output(output, _table_text(summary))
    else:
        _print_table(summary, err)


def _table_text(summary: dict) -> str:
    """The table as plain text, as wide as a log file's stderr."""
    import io

    from rich.console import Console

    buffer = io.StringIO()
    _print_table(summary, Console(file=buffer, width=TEXT_WIDTH, color_system=None, highlight=False))
    return "".join(line.rstrip() + "\n" for line in buffer.getvalue().splitlines())


def _print_table(summary: dict, console: Console) -> None:
    from rich.table import Table

    def fmt(value) -> str:
        return "-" if value is None else (f"{value:.3f}" if isinstance(value, float) else str(value))

    table = Table(
        title=f"HI {summary['hi']:.3f}  (TPR {summary['tpr']:.3f}, FPR {summary['fpr']:.3f}, "
        f"α={summary['alpha']}, λ={summary['lambda']})"
    )
    for column in ("action", "tp", "fp", "tn", "fn", "precision", "recall"):
        table.add_column(column, justify="left" if column == "action" else "right")
    for name, row in summary["by_action"].items():
        table.add_row(name, *(fmt(row[k]) for k in ("tp", "fp", "tn", "fn", "precision", "recall")))
    effects = summary["effects"]
    console.print(table)
    if "rule_f1" in summary:
        f = summary["rule_f1"]
        console.print(
            f"rule F1 {f['f1']:.3f} (precision {f['precision']:.3f}, recall {f['recall']:.3f}; "
            f"{f['matched']} of {f['learned']} learned match {f['reference']} reference rules)",
            markup=False,
        )
    console.print(
        f"effects on {effects['examples']} positives: precision {fmt(effects['precision'])}, "
        f"recall {fmt(effects['recall'])}, exact next state {fmt(effects['exact'])}",
        markup=False,
    )


def register(app: typer.Typer) -> None:
    app.command("score")(score)
