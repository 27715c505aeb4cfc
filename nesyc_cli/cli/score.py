"""`nesyc score`: the hypothesis interpreter Ψ_interp."""

from __future__ import annotations

import json

import typer

from nesyc_cli.cli import options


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
    output: str = options.OUTPUT,
) -> None:
    """Score a rule program on examples: HI, TPR/FPR, TP/FP/TN/FN per source and action, effect quality.

    \b
      nesyc score rules/household.lp examples.jsonl
      nesyc parse exp.jsonl | nesyc score rules.lp - --json | jq .hi
      nesyc score learned.lp examples.jsonl --explain
    """
    from nesyc_cli import asp, scoring
    from nesyc_cli.formats.records import check_writable, read_examples, write_output

    check_writable(output)
    program = asp.load_rule_file(rules)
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
    if not as_json:
        _print_table(summary)


def _print_table(summary: dict) -> None:
    from rich.table import Table

    from nesyc_cli.console import err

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
    err.print(table)
    if "rule_f1" in summary:
        f = summary["rule_f1"]
        err.print(
            f"rule F1 {f['f1']:.3f} (precision {f['precision']:.3f}, recall {f['recall']:.3f}; "
            f"{f['matched']} of {f['learned']} learned match {f['reference']} reference rules)",
            markup=False,
        )
    err.print(
        f"effects on {effects['examples']} positives: precision {fmt(effects['precision'])}, "
        f"recall {fmt(effects['recall'])}, exact next state {fmt(effects['exact'])}",
        markup=False,
    )


def register(app: typer.Typer) -> None:
    app.command("score")(score)
