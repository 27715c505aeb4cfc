"""`nesyc parse`: the semantic parser Φ_sem."""

from __future__ import annotations

import typer

from nesyc_cli.cli import options
from nesyc_cli.vocabulary import Parser, Source


def parse(
    experiences: str = typer.Argument(
        None, metavar="EXPERIENCES", help="Experience file (one episode a line), or - for stdin."
    ),
    output: str = options.OUTPUT,
    parser: Parser = options.parser_option(
        Parser.TEMPLATE, "experiences are text first; reading it is what the parser is for."
    ),
    env: str = typer.Option(
        None,
        "--env",
        help="Environment whose templates to use (default: each episode's env field); "
        "also a templates.yaml path or pddl:DOMAIN:PROBLEM.",
    ),
    source: Source = typer.Option(
        Source.T, "--source", help="Mark examples as T (experience set) or M (working memory)."
    ),
    instruction: str = typer.Option(
        None,
        "--instruction",
        metavar="TEXT",
        help="Parse this instruction into goal atoms instead (needs --env).",
    ),
    lenient: bool = typer.Option(
        False, "--lenient", help="Warn about sentences no template matches instead of failing."
    ),
    llm: str = options.LLM_MODEL,
    no_cache: bool = options.NO_CACHE,
    llm_timeout: float = options.LLM_TIMEOUT,
    api_base: str = options.API_BASE,
    llm_option: list[str] = options.LLM_OPTIONS,
    llm_max_calls: int = options.LLM_MAX_CALLS,
    llm_max_seconds: float = options.LLM_MAX_SECONDS,
) -> None:
    """Turn experiences into transition examples (JSONL), or an instruction into goal atoms.

    \b
      nesyc parse experiences/household_complete.jsonl -o examples.jsonl
      nesyc parse exp.jsonl --parser facts | nesyc score rules.lp -
      nesyc parse --instruction "Put a clean mug in the coffeemachine 1." --env household
    """
    import json

    from nesyc_cli.console import info
    from nesyc_cli.errors import UsageError
    from nesyc_cli.formats.records import (
        check_writable,
        dumps_jsonl,
        read_episodes,
        source_name,
        write_output,
    )
    from nesyc_cli.llm import report_usage
    from nesyc_cli.parsers import parse_episodes, parse_instruction

    check_writable(output)
    if instruction is not None:
        if env is None:
            raise UsageError("--instruction needs --env to know the templates")
        client = options.llm_client(llm, no_cache)
        goal = parse_instruction(instruction, env, client=client)
        report_usage(client)
        write_output(output, json.dumps({"instruction": instruction, "env": env, "goal": goal}) + "\n")
        return
    if experiences is None:
        raise UsageError("give an EXPERIENCES file (or - for stdin), or --instruction TEXT")
    episodes = read_episodes(experiences)
    client = options.llm_client(
        llm, no_cache, llm_timeout, api_base, llm_option, llm_max_calls, llm_max_seconds
    )
    examples = parse_episodes(
        episodes,
        parser,
        env,
        source_name(experiences),
        source,
        lenient,
        client,
        warn=lambda m: info(f"warning: {m}"),
    )
    write_output(output, dumps_jsonl(e.to_json() for e in examples))
    positives = sum(e.label for e in examples)
    info(
        f"parsed {len(episodes)} episodes into {len(examples)} examples "
        f"({positives} admissible, {len(examples) - positives} failed)"
    )
    report_usage(client)


def register(app: typer.Typer) -> None:
    app.command("parse")(parse)
