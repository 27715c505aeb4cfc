"""`nesyc refine`: continual refinement of a rule file from a run log, offline."""

from __future__ import annotations

import typer

from nesyc_cli.cli import options
from nesyc_cli.vocabulary import Generator, HypothesisPrompt, Parser


def refine(
    rules: str = typer.Argument(..., metavar="RULES.lp", help="The rules the run used."),
    run_log: str = typer.Argument(..., metavar="RUN.jsonl", help="Run log (an experience file), or -."),
    output: str = options.OUTPUT,
    experiences: list[str] = typer.Option(
        [],
        "--experiences",
        "-e",
        metavar="EXP.jsonl",
        help="The experience set T to learn over with the run log M (repeatable).",
    ),
    parser: Parser = options.parser_option(
        Parser.FACTS, "a run log already holds the states the agent read while acting."
    ),
    env: str = typer.Option(
        None, "--env", help="Templates for --parser template (default: each episode's env)."
    ),
    alpha: float = options.ALPHA,
    lam: float = options.LAMBDA,
    itermax: int = options.ITERMAX,
    generator: Generator = options.GENERATOR,
    prompt: HypothesisPrompt = options.HYPOTHESIS_PROMPT,
    seed: int = options.SEED,
    trust_labels: bool = options.TRUST_LABELS,
    llm: str = options.LLM_MODEL,
    no_cache: bool = options.NO_CACHE,
    llm_timeout: float = options.LLM_TIMEOUT,
    api_base: str = options.API_BASE,
    llm_option: list[str] = options.LLM_OPTIONS,
    llm_max_calls: int = options.LLM_MAX_CALLS,
    llm_max_seconds: float = options.LLM_MAX_SECONDS,
    verbose: int = options.VERBOSE,
    time_limit: float = options.TIME_LIMIT,
    ground_limit: int = options.GROUND_LIMIT,
) -> None:
    """Re-learn rules over T ∪ M from a run log, and print what changed (added, removed, changed, with HI).

    -v also prints every rule kept, with its provenance, as induce does.

    \b
      nesyc refine rules.lp run.jsonl -o rules2.lp
      nesyc refine rules.lp run.jsonl -e experiences/household_complete.jsonl --lambda 0.3 -o rules2.lp
      git diff --no-index rules.lp rules2.lp
      nesyc refine rules.lp run.jsonl --generator llm --llm gpt-4o --env household -o rules2.lp
    """
    from nesyc_cli import asp
    from nesyc_cli.compare import diff as rulediff
    from nesyc_cli.console import info
    from nesyc_cli.envs import load_templates
    from nesyc_cli.formats.records import check_writable, read_episodes, source_name, write_output
    from nesyc_cli.induction import InductionConfig, induce, render
    from nesyc_cli.induction.llm_generator import model_generator
    from nesyc_cli.llm import report_usage
    from nesyc_cli.parsers import parse_episodes

    check_writable(output)
    options.apply_limits(time_limit, ground_limit)
    old = asp.load_rule_file(rules)
    options.warn_if_no_action_rules(old, rules)
    client = options.llm_client(
        llm, no_cache, llm_timeout, api_base, llm_option, llm_max_calls, llm_max_seconds
    )
    examples = []
    for path in experiences:
        examples += parse_episodes(
            read_episodes(path), parser, env, source_name(path), "T", llm_client=client
        )
    examples += parse_episodes(
        read_episodes(run_log), parser, env, source_name(run_log), "M", llm_client=client
    )
    config = InductionConfig(
        generator, alpha=alpha, lam=lam, itermax=itermax, seed=seed, trust_labels=trust_labels
    )
    vocabulary = load_templates(env).signatures() if env and generator != Generator.SYMBOLIC else None
    proposer = model_generator(generator, client, examples, vocabulary, prompt=prompt)
    result = induce(examples, config, old=old, proposer=proposer, progress=info)
    text = render(result)
    write_output(output, text)
    new = asp.load_rules(text, output or "<stdout>")
    if verbose:
        from nesyc_cli.cli.induce import report_rules

        report_rules(result, verbose)
    info(rulediff.render(rulediff.diff(old, new)).rstrip("\n"))
    report_usage(client)


def register(app: typer.Typer) -> None:
    app.command("refine")(refine)
