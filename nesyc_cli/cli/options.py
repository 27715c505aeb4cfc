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
    200, "--llm-max-calls", min=1, help="Most model requests this command makes, retries included."
)
LLM_MAX_SECONDS = typer.Option(
    600.0,
    "--llm-max-seconds",
    min=1.0,
    help="Most seconds this command spends on model requests, waits before retries included.",
)


def llm_client(
    model: str | None,
    no_cache: bool = False,
    timeout: float = 60.0,
    api_base: str | None = None,
    llm_options: list[str] | None = None,
    max_calls: int | None = 200,
    max_seconds: float | None = 600.0,
):
    if model is None:
        return None
    from nesyc_cli.llm import Client, LLMConfig, provider_options

    config = LLMConfig(
        model=model,
        use_cache=not no_cache,
        timeout=timeout,
        api_base=api_base,
        max_calls=max_calls,
        max_seconds=max_seconds,
        extra=provider_options(llm_options or []),
    )
    return Client(config)


TRUST_LABELS = typer.Option(
    False,
    "--trust-labels",
    help="Use every label as given. By default an example whose next state "
    "contradicts its label (a failure that shows the action's usual effects, "
    "a success that shows none of them) is set aside as mislabelled.",
)
