"""Options shared by several subcommands, so each reads the same way everywhere.

Choices are the Enums of nesyc_cli.vocabulary: typer lists them in --help and rejects anything else
with one message. Numeric defaults that the library also has (itermax, lambda) are written once here
and checked against the library's in tests/test_cli.py.
"""

from __future__ import annotations

import typer

from nesyc_cli.vocabulary import (
    Bias,
    Generator,
    HypothesisPrompt,
    Method,
    Observability,
    Parser,
    PlanMode,
    Setting,
)

OUTPUT = typer.Option(
    None, "-o", "--output", metavar="FILE", help="Write here (atomically) instead of stdout."
)
ALPHA = typer.Option(
    0.5,
    "--alpha",
    min=0.0,
    max=1.0,
    help="HI weight of the true-positive rate against the false-positive rate (paper eq. 5).",
)
LAMBDA = typer.Option(
    0.5,
    "--lambda",
    min=0.0,
    max=1.0,
    help="Weight of the experience set T against the working memory M (paper app. C.1).",
)
ITERMAX = typer.Option(8, "--itermax", min=1, help="Most rounds of generate-and-interpret.")
SEED = typer.Option(0, "--seed", help="Seed for every random choice; recorded in the output.")
VERBOSE = typer.Option(0, "--verbose", "-v", count=True, help="Say more on stderr (repeat for more: -vv).")
LLM_MODEL = typer.Option(
    None, "--llm", metavar="MODEL", help="litellm model string (gpt-4o, ollama/llama3, ...) or scripted:FILE."
)
NO_CACHE = typer.Option(False, "--no-cache", help="Call the model even when the same request is cached.")
LLM_TIMEOUT = typer.Option(
    60.0, "--llm-timeout", min=0.1, metavar="SECONDS", help="Seconds to wait for one model reply."
)
API_BASE = typer.Option(
    None,
    "--api-base",
    metavar="URL",
    help="Base URL of the model's API, e.g. http://127.0.0.1:8000/v1 for a local OpenAI-compatible "
    "server (use a model string like openai/NAME); part of the cache key.",
)
LLM_OPTIONS = typer.Option(
    [],
    "--llm-option",
    metavar="KEY=VALUE",
    help="Extra litellm/provider argument (repeatable; VALUE is read as JSON when it is JSON), "
    "e.g. top_p=0.9 or max_tokens=4096; part of the cache key.",
)
LLM_MAX_CALLS = typer.Option(
    1000,
    "--llm-max-calls",
    min=1,
    metavar="N",
    help="Most model requests this command makes, retries included.",
)
LLM_MAX_SECONDS = typer.Option(
    600.0,
    "--llm-max-seconds",
    min=1.0,
    metavar="SECONDS",
    help="Most seconds this command spends on model requests, waits before retries included.",
)
TRUST_LABELS = typer.Option(
    False,
    "--trust-labels",
    help="Use every label as given. By default an example whose next state "
    "contradicts its label (a failure that shows the action's usual effects, "
    "a success that shows none of them) is set aside as mislabelled.",
)

ENV_HELP = "household, virtualhome, crafting, tabletop or pddl:DOMAIN.pddl:PROBLEM.pddl."
SETTING = typer.Option(
    Setting.STATIC,
    "--setting",
    help="static; low: objects move during the episode; high: also rule shifts and new tasks.",
)
PLAN_MODE = typer.Option(
    PlanMode.OPTIMAL,
    "--mode",
    help="optimal: a shortest plan, or none within --timeout; anytime: a first plan of a growing horizon, "
    "shortened until --timeout; auto: optimal for half of --timeout, then anytime. The stderr line says "
    "whether the plan was proved shortest.",
)
OBSERVABILITY = typer.Option(
    Observability.FULL,
    "--observability",
    help="full: every observation says the whole state; partial: only what is in view (household, "
    "virtualhome, crafting), so the agent searches.",
)
METHOD = typer.Option(
    Method.NESYC,
    "--method",
    "-m",
    help="nesyc: learn and refine; clmasp: the env's expert static rules, never "
    "refined; norefine: rules learned once from the seed set. With --llm: the paper's baselines "
    "llm-planner, react, reflexion, autogen (expert knowledge), progprompt (expert knowledge), and "
    "nesyc-naive, nesyc-cot, nesyc-symbcot (Table 5: a model plans in place of the ASP solver).",
)
GENERATOR = typer.Option(
    Generator.SYMBOLIC,
    "--generator",
    "-g",
    help="symbolic: ILP search over lifted bottom clauses (offline); llm: the "
    "paper's prompted generator (needs --llm; the typing, deletion and evidence priors pick from the "
    "symbolic pool, so they add nothing here); hybrid: both pooled, the priors included.",
)
HYPOTHESIS_PROMPT = typer.Option(
    HypothesisPrompt.SUBSUMPTION,
    "--prompt",
    help="The model generator's prompt: subsumption (the paper's l_sub: background knowledge first, "
    "then θ-subsumption steps) or simple (Table 5's 'w/o l_sub': one plain request for rules).",
)
BIAS = typer.Option(
    Bias.GENERAL,
    "--bias",
    help="general: the fewest constraints that reject the failures (most general); "
    "safe: every constraint no admissible example violates (most specific, as SAM).",
)
PARSER_HELP = (
    "How to read the logs: facts: the structured fields; template: invert the env's text "
    "templates; llm: ask the model given by --llm."
)


def parser_option(default: Parser, why: str) -> Parser:
    """--parser/-p; commands differ in default (each says why), so it is built per command."""
    return typer.Option(
        default, "--parser", "-p", help=f"{PARSER_HELP} {default.value} by default here, on purpose: {why}"
    )


def llm_client(
    model: str | None,
    no_cache: bool = False,
    timeout: float | None = None,
    api_base: str | None = None,
    llm_options: list[str] | None = None,
    max_calls: int | None = None,
    max_seconds: float | None = None,
):
    """The model client for --llm and its options; limits left as None keep LLMConfig's defaults."""
    if model is None:
        return None
    from nesyc_cli.llm import Client, LLMConfig, provider_options

    config = LLMConfig(
        model=model, use_cache=not no_cache, api_base=api_base, extra=provider_options(llm_options or [])
    )
    if timeout is not None:
        config.timeout = timeout
    if max_calls is not None:
        config.max_calls = max_calls
    if max_seconds is not None:
        config.max_seconds = max_seconds
    return Client(config)


TIME_LIMIT = typer.Option(
    120.0,
    "--time-limit",
    metavar="S",
    min=0.0,
    help="Seconds clingo may spend grounding and solving any one program; 0 for no limit.",
)
GROUND_LIMIT = typer.Option(
    2_000_000,
    "--ground-limit",
    metavar="N",
    min=0,
    help="Ground rules any one program may have (each costs about 100-200 bytes); 0 for no limit.",
)


def apply_limits(seconds: float, ground_rules: int) -> None:
    """Bound every grounding and solving of this command (0 means no limit)."""
    from nesyc_cli.asp import limits

    limits.set_current(limits.Limits(seconds or None, ground_rules or None))


def warn_if_no_action_rules(program, source: str) -> None:
    """A rule file that says nothing about actions admits every action and predicts no change: say so."""
    from nesyc_cli import asp
    from nesyc_cli.console import info

    if not program.of_kind(asp.PRECONDITION, asp.ADD, asp.DELETE):
        info(
            f"warning: {source}: no rule is about an action (none has action(A,T) in its body), so every "
            "action is admitted and none changes anything"
        )
