"""`nesyc bench`: measured speed and task performance."""

from __future__ import annotations

import json

import typer

from nesyc_cli.cli import options

app = typer.Typer(no_args_is_help=True, help="Benchmarks: speed ratios from one run, and task tables.")

ENTRIES = ("scoring", "induction", "envs", "planning", "tabletop")


@app.command("speed")
def speed(
    only: list[str] = typer.Option(
        [], "--only", metavar="ENTRY", help=f"Run only these entries (repeatable): {', '.join(ENTRIES)}."
    ),
    examples: int = typer.Option(2000, "--examples", min=1, help="Generated examples for the scoring entry."),
    rules: int = typer.Option(40, "--rules", min=1, help="Generated rules for the scoring entry."),
    seed: int = options.SEED,
    output: str = options.OUTPUT,
) -> None:
    """Measure speed in one run and print ratios; JSON lines on stdout, a table on stderr.

    \b
      nesyc bench speed
      nesyc bench speed --only scoring --examples 5000 -o speed.jsonl
    """
    from nesyc_cli.console import status
    from nesyc_cli.errors import UsageError
    from nesyc_cli.formats.records import check_writable, write_output

    unknown = set(only) - set(ENTRIES)
    if unknown:
        raise UsageError(f"unknown bench entry {sorted(unknown)[0]!r}: choose from {', '.join(ENTRIES)}")
    check_writable(output)
    chosen = [e for e in ENTRIES if not only or e in only]
    lines = []
    for entry in chosen:
        with status(f"bench {entry}"):
            result = _measure(entry, examples, rules, seed)
        lines.append(json.dumps({"entry": entry, "seed": seed, **result}))
    write_output(output, "\n".join(lines) + "\n")


def _measure(entry: str, examples: int, rules: int, seed: int) -> dict:
    from nesyc_cli.bench import speed
    from nesyc_cli.console import info

    if entry == "scoring":
        r = speed.scoring_speed(examples, rules, seed=seed)
        info(
            f"scoring: {r['rules']} rules x {r['examples']} examples: batch {r['batch_pairs_per_s']:,} pairs/s, "
            f"one solve per example {r['exact_pairs_per_s']:,} pairs/s, ratio {r['ratio']}x "
            f"(agreement {r['agreement']:.3f})"
        )
        return r
    if entry == "induction":
        r = speed.induction_speed(seed)
        for name, row in r.items():
            info(
                f"induction: {name}: {row['examples']} examples -> {row['rules']} rules in {row['seconds']:.2f} s"
            )
        return {"seed_sets": r}
    if entry == "envs":
        r = speed.env_speed(seed)
        info("env steps/s: " + ", ".join(f"{k} {v:,}" for k, v in r.items()))
        return {"steps_per_s": r}
    if entry == "planning":
        from nesyc_cli.bench.planning import bench_planning

        r = bench_planning(seed=seed)
        r.pop("per_task", None)
        info(
            f"planning: {r['solved']}/{r['tasks']} tasks, nesyc median {r['nesyc']['median_s'] * 1000:.1f} ms "
            f"p95 {r['nesyc']['p95_s'] * 1000:.1f} ms; {r['reference']['planner']} median "
            f"{r['reference']['median_s'] * 1000:.1f} ms; ratio (reference/nesyc) {r['ratio']} median, "
            f"{r['ratio_p95']} p95; same plan length {r['same_length']}/{r['tasks']}"
        )
        return r
    from nesyc_cli.bench.tabletop import bench

    r = bench(seed=seed)
    info(
        f"tabletop: {r['sim_steps_per_s']:,} sim steps/s; pick-and-place {r['pick_and_place_s']:.3f} s; "
        + ", ".join(f"{k} {v:.3f} s" for k, v in r["seconds_per_skill"].items())
    )
    return r


@app.command("tasks")
def tasks(
    envs: str = typer.Option(
        "household,virtualhome,crafting", "--envs", help="Comma-separated environments."
    ),
    settings: str = typer.Option("static,low,high", "--settings", help="Comma-separated settings."),
    methods: str = typer.Option("nesyc,clmasp,norefine", "--methods", help="Comma-separated methods."),
    episodes: int = typer.Option(5, "--episodes", "-n", min=1, help="Episodes per seed and cell."),
    seeds: int = typer.Option(3, "--seeds", min=1, help="Seeds per cell; std is over seeds."),
    seed: int = options.SEED,
    out: str = typer.Option(
        "bench-tasks", "--out", metavar="DIR", help="Folder for table1.json, table1.md and table1.png."
    ),
) -> None:
    """Lay out the paper's Table 1 (SR/GC/Step ± std over seeds) and save JSON, markdown and a PNG chart.

    \b
      nesyc bench tasks --episodes 5 --seeds 3
      nesyc bench tasks --envs household --settings high --methods nesyc,clmasp --out results/
    """
    from pathlib import Path

    from nesyc_cli.bench import tasks
    from nesyc_cli.console import info
    from nesyc_cli.formats.records import dumps_jsonl, write_output

    rows = tasks.run_table(_split(envs), _split(settings), _split(methods), episodes, seeds, seed, say=info)
    for path in tasks.save(rows, Path(out)):
        info(f"wrote {path}")
    info(tasks.markdown(rows))
    write_output(None, dumps_jsonl(rows))


def _split(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]
