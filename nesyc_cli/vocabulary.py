"""The choices users name on the command line, each defined once.

The CLI types its options with these Enums (typer rejects other values with one message); the library
checks the same names with `choose`, so a caller that bypasses the CLI gets the same list.
"""

from __future__ import annotations

from enum import StrEnum
from typing import TypeVar

from nesyc_cli.errors import NesycError, UsageError


class Setting(StrEnum):
    STATIC = "static"
    LOW = "low"
    HIGH = "high"


class Observability(StrEnum):
    FULL = "full"
    PARTIAL = "partial"


class Method(StrEnum):
    NESYC = "nesyc"
    CLMASP = "clmasp"
    NOREFINE = "norefine"
    LLM_PLANNER = "llm-planner"
    REACT = "react"
    REFLEXION = "reflexion"
    AUTOGEN = "autogen"
    PROGPROMPT = "progprompt"
    NESYC_NAIVE = "nesyc-naive"
    NESYC_COT = "nesyc-cot"
    NESYC_SYMBCOT = "nesyc-symbcot"


class Generator(StrEnum):
    SYMBOLIC = "symbolic"
    LLM = "llm"
    HYBRID = "hybrid"


class HypothesisPrompt(StrEnum):
    SUBSUMPTION = "subsumption"  # the paper's l_sub: background knowledge, then θ-subsumption CoT
    SIMPLE = "simple"  # Table 5's "w/o l_sub": one plain request for rules


class Bias(StrEnum):
    GENERAL = "general"
    SAFE = "safe"


class Parser(StrEnum):
    FACTS = "facts"
    TEMPLATE = "template"
    LLM = "llm"


class PlanMode(StrEnum):
    OPTIMAL = "optimal"  # horizons one at a time: the first plan is a shortest one
    ANYTIME = "anytime"  # horizons that grow by half, then the plan shortened until the time limit
    AUTO = "auto"  # optimal for half the time limit, then anytime from the last horizon proved


class Source(StrEnum):
    T = "T"
    M = "M"


SETTINGS = tuple(s.value for s in Setting)
OFFLINE_METHODS = (Method.NESYC, Method.CLMASP, Method.NOREFINE)  # the methods that need no model


Choice = TypeVar("Choice", bound=StrEnum)


def choose(kind: type[Choice], value: str, what: str, error: type[NesycError] = UsageError) -> Choice:
    """`value` as a member of `kind`, or `error` naming the choices."""
    try:
        return kind(value)
    except ValueError:
        choices = ", ".join(member.value for member in kind)
        raise error(f"unknown {what} {value!r}: choose one of {choices}") from None
