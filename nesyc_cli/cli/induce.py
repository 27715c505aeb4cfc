"""`nesyc induce`: rule reformulation (paper Algorithm 1)."""

from __future__ import annotations

import typer

from nesyc_cli.cli import options
from nesyc_cli.vocabulary import Bias, Generator, HypothesisPrompt


def induce(
    examples: str = typer.Argument(
        ..., metavar="EXAMPLES", help="Example file (JSONL) from `nesyc parse`, or -."
    ),
    output: str = options.OUTPUT,
    generator: Generator = options.GENERATOR,
    prompt: HypothesisPrompt = options.HYPOTHESIS_PROMPT,
    rules: str = typer.Option(
        None,
        "--rules",
        metavar="OLD.lp",
        help="Continual mode: start from these rules; keep what holds, drop what the "
        "examples refute, add what is missing.",
    ),
    background: list[str] = typer.Option(
        [], "--background", "-b", metavar="BK.lp", help="Background knowledge used when scoring (repeatable)."
    ),
    alpha: float = options.ALPHA,
    lam: float = options.LAMBDA,
    itermax: int = options.ITERMAX,
    batch_size: int = typer.Option(64, "--batch-size", "-k", min=1, help="Examples sampled per round (k)."),
    seed: int = options.SEED,
    bias: Bias = options.BIAS,
    min_support: int = typer.Option(
        1, "--min-support", min=1, help="Failed examples a new constraint must reject to be kept."
    ),
    significance: float = typer.Option(
        0.05,
        "--significance",
        min=0.0,
        max=1.0,
        help="A new constraint backed only by the experience set must beat "
        "chance at this level (one-sided Fisher test); 1 turns the test off.",
    ),
    effect_precision: float = typer.Option(
        0.9,
        "--effect-precision",
        min=0.0,
        max=1.0,
        help="Share of right predicted changes an effect rule needs.",
    ),
    trust_labels: bool = options.TRUST_LABELS,
    env: str = typer.Option(
        None,
        "--env",
        help="With a model: the env whose templates name every fluent, static and action the model's "
        "rules may use (default: only the predicates the examples show).",
    ),
    llm: str = options.LLM_MODEL,
    no_cache: bool = options.NO_CACHE,
    llm_timeout: float = options.LLM_TIMEOUT,
    api_base: str = options.API_BASE,
    llm_option: list[str] = options.LLM_OPTIONS,
    llm_max_calls: int = options.LLM_MAX_CALLS,
    llm_max_seconds: float = options.LLM_MAX_SECONDS,
    report: bool = typer.Option(True, "--report/--no-report", help="Print kept rules and why on stderr."),
    verbose: int = options.VERBOSE,
    time_limit: float = options.TIME_LIMIT,
    ground_limit: int = options.GROUND_LIMIT,
) -> None:
    """Learn preconditions and effects as clingo rules from examples.

    Prints each round's HI and the kept rules on stderr; -v lists every rejected model rule and every
    example set aside, not only the first few.

    \b
      nesyc parse experiences/household_complete.jsonl | nesyc induce - -o household.lp
      nesyc induce examples.jsonl --bias safe --seed 1 -o safe.lp
      nesyc induce new.jsonl --rules household.lp -o household2.lp
      nesyc induce examples.jsonl --generator hybrid --llm gpt-4o -o rules.lp
    """
    from nesyc_cli import asp
    from nesyc_cli.console import info
    from nesyc_cli.formats.records import check_writable, read_examples, write_output
    from nesyc_cli.induction import InductionConfig, render
    from nesyc_cli.induction import induce as run_induction

    check_writable(output)
    config = InductionConfig(
        generator=generator,
        bias=bias,
        alpha=alpha,
        lam=lam,
        itermax=itermax,
        batch_size=batch_size,
        seed=seed,
        min_support=min_support,
        significance=significance,
        effect_precision=effect_precision,
        trust_labels=trust_labels,
    )
    config.validate()
    options.apply_limits(time_limit, ground_limit)
    data = read_examples(examples)
    old = asp.load_rule_file(rules) if rules else None
    if old is not None:
        options.warn_if_no_action_rules(old, rules)
    bk = (
        asp.Program([r for path in background for r in asp.load_rule_file(path).rules])
        if background
        else None
    )
    model = None
    if generator != "symbolic" or prompt != HypothesisPrompt.SUBSUMPTION:
        from nesyc_cli.envs import load_templates
        from nesyc_cli.induction.llm_generator import model_generator

        client = options.llm_client(
            llm, no_cache, llm_timeout, api_base, llm_option, llm_max_calls, llm_max_seconds
        )
        model = model_generator(
            generator, client, data, load_templates(env).signatures() if env else None, bk, prompt
        )
    result = run_induction(data, config, old=old, background=bk, proposer=model, progress=info)
    if model is not None:
        _check_model_output(model, generator, verbose)
    write_output(output, render(result))
    if report:
        report_rules(result, verbose)


# without -v, lists on stderr stop after this many items
SHOWN_WITHOUT_VERBOSE = 5


def _shown(items: list[str], verbose: int) -> list[str]:
    return items if verbose else items[:SHOWN_WITHOUT_VERBOSE]


def _check_model_output(model, generator: str, verbose: int) -> None:
    from nesyc_cli.console import info
    from nesyc_cli.errors import LLMError
    from nesyc_cli.llm import report_usage

    info(f"model: {model.accepted} rules accepted, {len(model.rejected)} rejected")
    report_usage(model.client)
    for reason in _shown(model.rejected, verbose):
        info(f"  rejected {reason}")
    if model.accepted == 0:
        why = model.failures[-1] if model.failures else (model.rejected[-1] if model.rejected else "no reply")
        if generator == "llm":
            raise LLMError(f"the model gave no usable rules, so nothing was written ({why})")
        info(f"warning: the model gave no usable rules; these come from the symbolic search alone ({why})")


def report_rules(result, verbose: int = 0) -> None:
    """The learned rules with their provenance, on stderr."""
    from nesyc_cli.console import info

    summary = result.summary
    info(
        f"learned {len(result.rules)} rules: HI {summary['hi']:.4f}, TPR {summary['tpr']:.4f}, "
        f"FPR {summary['fpr']:.4f} on {summary['examples']} examples"
    )
    for rule in result.rules:
        info(f"  {rule.text}  {rule.comment}")
    if result.set_aside:
        shown = ", ".join(_shown(result.set_aside, verbose))
        shown += ", ..." if len(result.set_aside) > len(_shown(result.set_aside, verbose)) else ""
        info(f"set aside {len(result.set_aside)} examples whose next state contradicts their label: {shown}")
    if result.dropped_old:
        info(f"dropped {len(result.dropped_old)} old rules the evidence refutes:")
        for text in result.dropped_old:
            info(f"  - {text}")


def register(app: typer.Typer) -> None:
    app.command("induce")(induce)
