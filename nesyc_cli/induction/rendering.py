"""The learned rule file: a header, then a section per action, each rule under its provenance comment."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from nesyc_cli import asp, scoring
from nesyc_cli.formats.records import Example
from nesyc_cli.induction.config import InductionConfig
from nesyc_cli.induction.effects import EffectStats
from nesyc_cli.induction.pool import Candidate
from nesyc_cli.logic.rules import print_comment


@dataclass
class LearnedRule:
    record: asp.Rule
    schema: str
    comment: str

    @property
    def text(self) -> str:
        return self.record.text

    @property
    def kind(self) -> str:
        return self.record.kind

    @property
    def sort_key(self) -> tuple:
        return (self.schema, asp.KIND_ORDER[self.kind], self.text)


@dataclass
class InductionResult:
    rules: list[LearnedRule]
    rounds: list[dict]
    summary: dict
    dropped_old: list[str] = field(default_factory=list)
    header: str = ""
    set_aside: list[str] = field(
        default_factory=list
    )  # ids of examples whose transitions contradict their labels


def precondition_comment(
    candidate: Candidate, members: np.ndarray, examples: Sequence[Example], alpha: float, lam: float
) -> str:
    """`% hi=... tpr=... fpr=... pos=... neg=... rejects=...`, flagged `kept`, `type`, `deleted` or `evidence`."""
    by_source = {s: scoring.Counts() for s in scoring.SOURCES}
    for i in np.flatnonzero(members):
        e = examples[int(i)]
        by_source[e.source].add(e.label, not candidate.covers[i], e.weight)
    hi, tpr, fpr = scoring.hi_score(by_source, alpha, lam)
    fields = {
        "hi": f"{hi:.2f}",
        "tpr": f"{tpr:.2f}",
        "fpr": f"{fpr:.2f}",
        "pos": _count(sum(c.positives for c in by_source.values())),
        "neg": _count(sum(c.negatives for c in by_source.values())),
        "rejects": _count(sum(c.tn for c in by_source.values())),
    }
    flags = (
        ("kept", candidate.old),
        ("type", candidate.typing),
        ("deleted", candidate.deleted),
        ("evidence", candidate.evidence),
    )
    origin = next((name for name, flag in flags if flag), "")
    if origin:
        fields[origin] = ""
    return print_comment(fields)


def effect_comment(stat: EffectStats) -> str:
    return print_comment({"precision": f"{stat.precision:.2f}", "support": str(stat.correct)})


def _count(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else f"{value:.1f}"


def header(
    config: InductionConfig, examples: Sequence[Example], summary: dict, rounds: int, set_aside: int
) -> str:
    pos = sum(e.label for e in examples)
    aside = f" set_aside={set_aside}" if set_aside else ""
    sources = {s: sum(e.source == s for e in examples) for s in scoring.SOURCES}
    return (
        f"% nesyc induce: generator={config.generator} bias={config.bias} alpha={config.alpha} "
        f"lambda={config.lam} itermax={config.itermax} batch={config.batch_size} seed={config.seed}\n"
        f"% examples={len(examples)} (T={sources['T']} M={sources['M']}) positives={pos} "
        f"negatives={len(examples) - pos}; HI={summary['hi']:.4f} TPR={summary['tpr']:.4f} "
        f"FPR={summary['fpr']:.4f} rounds={rounds}{aside}\n"
    )


def render(result: InductionResult) -> str:
    """The learned rule file: header, then a section per action, each rule under its provenance."""
    lines = [result.header.rstrip("\n")]
    current = None
    for rule in result.rules:
        if rule.schema != current:
            current = rule.schema
            lines += ["", f"% ---- {current}"]
        lines += [rule.comment, rule.text]
    return "\n".join(lines) + "\n"
