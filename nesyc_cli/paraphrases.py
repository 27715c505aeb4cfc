"""The paraphrase bank of an environment: instruction phrasings beyond its templates, and the words for its things.

A bank file (YAML, optional, `envs/<env>/paraphrases.yaml`) looks like:

    names:                    # other names for a kind: the words a constant's name starts with
      fridge: [refrigerator]  # "the refrigerator" -> fridge_1, "refrigerator 2" -> fridge_2
    cues:                     # words that say a goal predicate should hold
      is_hot: [hot, heat, warm up]
    tasks:                    # per task type of env.yaml, phrasings with the slots of its goal
      heat_and_place:
        train: ["Heat the {o} and put it in the {r}."]
        held_out: ["Could you warm up the {o} and leave it on the {r}?"]

The static setting keeps the instruction templates; low and high draw their instructions from the held-out
part, which no parser may enumerate: the offline goal parser reads them by filling slots from `names` and
`cues` (nesyc_cli/parsers/goal_parser.py). The train part is what a parser may be shown or tuned on.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import yaml

from nesyc_cli.errors import InputError

PARTS = ("train", "held_out")
FILE_NAME = "paraphrases.yaml"


@dataclass(frozen=True)
class PhraseBank:
    names: dict[str, list[str]] = field(default_factory=dict)
    cues: dict[str, list[str]] = field(default_factory=dict)
    tasks: dict[str, dict[str, list[str]]] = field(default_factory=dict)

    def part(self, task_type: str, part: str) -> list[str]:
        return list(self.tasks.get(task_type, {}).get(part, []))


def read_bank(text: str, source: str) -> PhraseBank:
    try:
        data = yaml.safe_load(text) or {}
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        raise InputError(
            f"bad YAML: {getattr(exc, 'problem', exc)}", source, mark.line + 1 if mark else None
        ) from None
    unknown = set(data) - {"names", "cues", "tasks"}
    if unknown:
        raise InputError(f"unknown sections {sorted(unknown)}; use names, cues and tasks", source)
    tasks = data.get("tasks") or {}
    for name, parts in tasks.items():
        if not isinstance(parts, dict) or set(parts) - set(PARTS):
            raise InputError(f"task {name}: give its phrasings as lists under {' and '.join(PARTS)}", source)
    for section in ("names", "cues", "tasks"):
        for key in data.get(section) or {}:
            if not isinstance(key, str):
                raise InputError(
                    f"{section}: key {key!r} is not a name; quote it (YAML reads on/off/yes/no)", source
                )
    return PhraseBank(
        {str(k): [str(w) for w in v] for k, v in (data.get("names") or {}).items()},
        {str(k): [str(w) for w in v] for k, v in (data.get("cues") or {}).items()},
        {str(k): {p: [str(s) for s in v.get(p) or []] for p in PARTS} for k, v in tasks.items()},
    )


@lru_cache(maxsize=16)
def load_bank(env: str) -> PhraseBank | None:
    """The bank of a built-in env, or None when it ships none (user PDDL, template files)."""
    from nesyc_cli.data import data_path

    if ":" in env or env.endswith((".yaml", ".yml")):
        return None
    path = data_path("envs", env, FILE_NAME)
    if not path.is_file():
        return None
    return read_bank(path.read_text(encoding="utf-8"), str(path))
