"""Options shared by several subcommands, so each reads the same way everywhere.

Choices are the Enums of nesyc_cli.vocabulary: typer lists them in --help and rejects anything else
with one message. Numeric defaults that the library also has (itermax, lambda) are written once here
and checked against the library's in tests/test_cli.py.
"""

from __future__ import annotations

import typer

from nesyc_cli.vocabulary import Bias, Generator, Method, Parser, Setting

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
METHOD = typer.Option(
    Method.NESYC,
    "--method",
    "-m",
    help="nesyc: learn and refine; clmasp: the env's expert static rules, never "
    "refined; norefine: rules learned once from the seed set.",
)
GENERATOR = typer.Option(
    Generator.SYMBOLIC,
    "--generator",
    "-g",
    help="symbolic: ILP search over lifted bottom clauses (offline); llm: the "
    "paper's prompted generator (needs --llm); hybrid: both pooled.",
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


def llm_client(model: str | None, no_cache: bool = False, timeout: float = 120.0):
    if model is None:
        return None
    from nesyc_cli.llm import Client, LLMConfig

    return Client(LLMConfig(model=model, use_cache=not no_cache, timeout=timeout))
