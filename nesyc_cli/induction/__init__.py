"""Rule reformulation (paper §3.2): learn preconditions and effects as clingo rules from examples.

`loop` runs Algorithm 1 over the candidate `pool`, picked by `search` with the STRIPS `priors`;
`effects` learns add and delete lists; `continual` carries a refined file's old rules; `rendering`
writes the rule file with each rule's provenance.
"""

from nesyc_cli.induction.config import InductionConfig
from nesyc_cli.induction.lifting import schema_of
from nesyc_cli.induction.loop import induce
from nesyc_cli.induction.rendering import InductionResult, render

__all__ = ["InductionConfig", "InductionResult", "induce", "render", "schema_of"]
