"""The settings of one induction run."""

from __future__ import annotations

from dataclasses import dataclass

from nesyc_cli.errors import UsageError
from nesyc_cli.induction.search import SearchSettings
from nesyc_cli.vocabulary import Bias, Generator, choose


@dataclass
class InductionConfig:
    generator: str = "symbolic"
    bias: str = "general"
    alpha: float = 0.5
    lam: float = 0.5
    itermax: int = 8
    batch_size: int = 64
    seed: int = 0
    min_support: int = 1
    min_purity: float = SearchSettings.min_purity
    significance: float = 0.05
    effect_precision: float = 0.9
    max_existentials: int = 1
    # the STRIPS priors of the general bias (induction/priors.py, induction/evidence.py)
    typing: bool = True  # a type for each argument
    deleted: bool = True  # what the action always deletes, it needs
    evidence: bool = True  # add preconditions no failure showed, by their Bayes factor
    trust_labels: bool = False

    def validate(self) -> None:
        choose(Generator, self.generator, "generator")
        choose(Bias, self.bias, "bias")
        if self.itermax < 1 or self.batch_size < 1:
            raise UsageError("--itermax and --batch-size must be at least 1")
