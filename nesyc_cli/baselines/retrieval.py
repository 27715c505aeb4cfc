"""Offline retrieval of task-agnostic experiences from the seed set: Okapi BM25 over whole episodes.

The paper gives the baselines the top-k experiences of a general set, not task-specific demonstrations
(appendix "Baselines", LLM-based planning approach): k = 3 for household and crafting, 5 for
virtualhome, 10 for the tabletop.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from collections.abc import Sequence

from nesyc_cli.formats.records import Episode

TOP_K = {"household": 3, "crafting": 3, "virtualhome": 5, "tabletop": 10}
DEFAULT_TOP_K = 3
# an experience shows at most this many steps, each observation cut to this many characters
SHOWN_STEPS, SHOWN_CHARS = 16, 240
BM25_K1, BM25_B = 1.5, 0.75


def top_k(env_name: str) -> int:
    return TOP_K.get(env_name, DEFAULT_TOP_K)


def tokens(text: str) -> list[str]:
    return re.findall(r"[a-z]+|\d+", text.lower())


class BM25:
    """Okapi BM25 over a fixed list of documents; ties go to the earlier document."""

    def __init__(self, documents: Sequence[str]):
        self.docs = [Counter(tokens(d)) for d in documents]
        self.lengths = [sum(d.values()) for d in self.docs]
        self.average = (sum(self.lengths) / len(self.docs)) if self.docs else 0.0
        frequency = Counter(t for d in self.docs for t in d)
        n = len(self.docs)
        self.idf = {t: math.log(1 + (n - f + 0.5) / (f + 0.5)) for t, f in frequency.items()}

    def scores(self, query: str) -> list[float]:
        terms = tokens(query)
        out = []
        for doc, length in zip(self.docs, self.lengths, strict=True):
            norm = BM25_K1 * (1 - BM25_B + BM25_B * length / (self.average or 1.0))
            out.append(
                sum(
                    self.idf.get(t, 0.0) * doc[t] * (BM25_K1 + 1) / (doc[t] + norm) for t in terms if t in doc
                )
            )
        return out

    def top(self, query: str, k: int) -> list[int]:
        scores = self.scores(query)
        return sorted(range(len(scores)), key=lambda i: (-scores[i], i))[:k]


def document(episode: Episode) -> str:
    """What an experience is found by: its task and the commands tried in it."""
    return " ".join([episode.instruction, *(s.action for s in episode.trajectory)])


class Retriever:
    def __init__(self, episodes: Sequence[Episode], k: int):
        self.episodes, self.k = list(episodes), k
        self.index = BM25([document(e) for e in self.episodes])

    def retrieve(self, query: str) -> list[Episode]:
        return [self.episodes[i] for i in self.index.top(query, self.k)]

    def render(self, query: str) -> str:
        shown = [render_experience(e, n) for n, e in enumerate(self.retrieve(query), start=1)]
        return "\n\n".join(shown) or "(no experiences)"


def render_experience(episode: Episode, number: int) -> str:
    lines = [f"Experience {number}. Task: {episode.instruction}"]
    for step in episode.trajectory[:SHOWN_STEPS]:
        lines += [f"> {step.action}", _cut(step.next_observation)]
    return "\n".join(lines)


def _cut(text: str) -> str:
    text = " ".join(text.split())
    return text if len(text) <= SHOWN_CHARS else text[: SHOWN_CHARS - 3] + "..."


def seed_episodes(env_name: str, path: str | None = None) -> list[Episode]:
    """The seed experience set as episodes (text): the shipped complete set, a given file, or for a PDDL
    env one collected now like `nesyc run` does."""
    from nesyc_cli.data import data_path
    from nesyc_cli.errors import UsageError
    from nesyc_cli.formats.records import read_episodes

    if path is None and env_name.startswith("pddl:"):
        from nesyc_cli.agent.runner import PDDL_SEED_EPISODES, PDDL_SEED_FAIL_RATE
        from nesyc_cli.envs.collect import collect

        return collect(env_name, "static", PDDL_SEED_EPISODES, 0, fail_rate=PDDL_SEED_FAIL_RATE)
    if path is None:
        candidate = data_path("experiences", f"{env_name}_complete.jsonl")
        if not candidate.is_file():
            raise UsageError(f"no seed experience set for env {env_name!r}; pass --experiences FILE")
        path = str(candidate)
    return read_episodes(path)
