"""Options shared by several subcommands, so each reads the same way everywhere."""

from __future__ import annotations

import typer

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
SEED = typer.Option(0, "--seed", help="Seed for every random choice; recorded in the output.")
LLM_MODEL = typer.Option(
    None, "--llm", metavar="MODEL", help="litellm model string (gpt-4o, ollama/llama3, ...) or scripted:FILE."
)
NO_CACHE = typer.Option(False, "--no-cache", help="Call the model even when the same request is cached.")


def llm_client(model: str | None, no_cache: bool = False, timeout: float = 120.0):
    if model is None:
        return None
    from nesyc_cli.llm import Client, LLMConfig

    return Client(LLMConfig(model=model, use_cache=not no_cache, timeout=timeout))


TRUST_LABELS = typer.Option(
    False,
    "--trust-labels",
    help="Use every label as given. By default an example whose next state "
    "contradicts its label (a failure that shows the action's usual effects, "
    "a success that shows none of them) is set aside as mislabelled.",
)
