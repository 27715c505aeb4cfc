"""The baselines' prompts: `prompts/baselines/NAME.yaml`, one mapping of part -> {system, user}."""

from __future__ import annotations

from functools import lru_cache

import yaml

from nesyc_cli.llm import Message


@lru_cache(maxsize=16)
def load(name: str) -> dict:
    from nesyc_cli.data import data_path

    return yaml.safe_load(data_path("prompts", "baselines", f"{name}.yaml").read_text(encoding="utf-8"))


def messages(name: str, part: str, **fields: str) -> list[Message]:
    """The system and user message of one part of a prompt file, its placeholders filled."""
    prompt = load(name)[part]
    return [
        {"role": "system", "content": prompt["system"].format(**fields).strip()},
        {"role": "user", "content": prompt["user"].format(**fields).strip()},
    ]
