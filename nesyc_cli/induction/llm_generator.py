"""The paper's LLM hypothesis generator Φ_hyp: prompt 1 derives background knowledge, prompt 2 proposes
constraints and effect rules from a batch of examples, the predicates, the previous hypothesis H_{b-1},
its HI and the interpreter's feedback.

Every rule the model returns is checked before it is scored: clingo must accept it (syntax, safety,
nothing executable) and it must fit the vocabulary (the env's templates when known, and the predicates
seen in the examples: known predicates, right arity, argument types that the examples allow, judged on
positive literals only). Rules that fail go back to the model once more, as a follow-up turn of the same
conversation; what is still broken is reported and dropped, never written. Background knowledge comes
back as text for later prompts and as ASP rules: those that only define new static predicates (so they
change nothing the examples already say) are kept, up to a budget, and reach the scorer and the planner.

`prompt="simple"` is the paper's "w/o l_sub" ablation (Table 5): no background-knowledge prompt and no
θ-subsumption steps, one plain request per schema and round.
"""

from __future__ import annotations

import re
from collections import defaultdict
from collections.abc import Sequence

import yaml

from nesyc_cli import asp
from nesyc_cli.console import info
from nesyc_cli.errors import LLMError, UsageError
from nesyc_cli.formats.records import Example
from nesyc_cli.induction.lifting import Schema
from nesyc_cli.induction.pool import Guidance
from nesyc_cli.llm import Client, Message, extract_code
from nesyc_cli.logic import rules
from nesyc_cli.logic.rules import TIME
from nesyc_cli.logic.terms import Term, constant_names, parse_atom
from nesyc_cli.vocabulary import HypothesisPrompt, choose

MAX_EXAMPLES_SHOWN = 12
REPAIR_ATTEMPTS = 1
MAX_RULES_PER_REPLY = 20
MAX_BACKGROUND_CHARS = 4_000  # background text carried into each hypothesis prompt
MAX_FEEDBACK_CHARS = 2_000
MAX_RULE_SHOWN = 200  # characters of a rejected rule quoted in reports and repair prompts
MAX_BACKGROUND_RULES = 8  # background rules kept per schema's prompt 1
MAX_BACKGROUND_RULE_CHARS = 300
RULE_KINDS = (asp.PRECONDITION, asp.ADD, asp.DELETE)


def _load_prompts() -> dict:
    from nesyc_cli.data import data_path

    return yaml.safe_load(data_path("prompts", "hypothesis.yaml").read_text(encoding="utf-8"))


class Signature:
    """Predicates of the env's vocabulary (`vocabulary`, from its templates: kind -> name -> arity) and
    seen in the examples, their arities, and the constants seen at each argument."""

    def __init__(self, examples: Sequence[Example], vocabulary: dict[str, dict[str, int]] | None = None):
        vocabulary = vocabulary or {}
        self.fluents: dict[str, int] = dict(vocabulary.get("fluent", {}))
        self.statics: dict[str, int] = dict(vocabulary.get("static", {}))
        self.actions: dict[str, int] = dict(vocabulary.get("action", {}))
        self.values: dict[tuple[str, int], set[str]] = defaultdict(set)
        for e in examples:
            for table, atoms in (
                (self.fluents, [*e.state, *(e.next_state or ())]),
                (self.statics, e.statics),
                (self.actions, [e.action]),
            ):
                for atom in atoms:
                    term = parse_atom(atom)
                    table[term.name] = term.arity
                    for i, arg in enumerate(term.args):
                        self.values[(term.name, i)].add(str(arg))

    def describe(self) -> str:
        parts = [f"holds({n}/{a}, T)" if a else f"holds({n}, T)" for n, a in sorted(self.fluents.items())]
        parts += [f"{n}/{a} (static)" for n, a in sorted(self.statics.items())]
        parts += [f"action({n}/{a}, T)" for n, a in sorted(self.actions.items())]
        return "\n".join(parts)

    def check(self, rule_text: str) -> tuple[str | None, str]:
        """(reason the rule does not fit, or None; the rule with paper-style fluents rewritten).

        A rule beyond the plain subset read here (an aggregate, a syntax error) is left to asp."""
        try:
            parsed = rules.parse_rule(rule_text)
        except rules.RuleSyntaxError:
            return None, rule_text
        lifted = self._lift_time_arguments(parsed)
        rewritten = str(lifted) if lifted != parsed else rule_text
        uses: dict[str, list[tuple[str, int]]] = defaultdict(list)
        for literal in (*lifted.body, *([lifted.head] if lifted.head is not None else [])):
            if literal.is_comparison:
                continue
            atom = _unsigned(literal.atom)
            if atom.name in ("holds", "action") and atom.arity == 2 and isinstance(atom.args[0], Term):
                inner, table = atom.args[0], self.fluents if atom.name == "holds" else self.actions
            else:
                inner, table = atom, self.statics
            if inner.name not in table:
                kind = {id(self.fluents): "fluent", id(self.actions): "action"}.get(id(table), "predicate")
                return f"unknown {kind} {inner.name}/{inner.arity}", rewritten
            if table[inner.name] != inner.arity:
                return (f"{inner.name} takes {table[inner.name]} arguments, not {inner.arity}"), rewritten
            if literal is lifted.head or literal.negated:
                continue  # `not p(X)` says nothing about the type of X, nor an effect the examples never show
            for i, arg in enumerate(inner.args):
                if isinstance(arg, Term) and arg.is_variable and arg.name != "_":
                    uses[arg.name].append((inner.name, i))
        for variable, places in uses.items():
            for (p1, i1), (p2, i2) in zip(places, places[1:], strict=False):
                a, b = self.values.get((p1, i1), set()), self.values.get((p2, i2), set())
                if a and b and not a & b:
                    return (
                        f"argument types do not fit: {variable} is argument {i1 + 1} of {p1} and argument "
                        f"{i2 + 1} of {p2}, which never share a value in the examples"
                    ), rewritten
        return None, rewritten

    def _lift_time_arguments(self, rule: rules.Rule) -> rules.Rule:
        """`at(O,L,T)` (the paper's own style) becomes `holds(at(O,L),T)` when at/2 is a known fluent."""

        def lift(literal: rules.Literal) -> rules.Literal:
            if literal.is_comparison:
                return literal
            atom = _unsigned(literal.atom)
            time = atom.args[-1] if atom.args else None
            if atom.name not in self.fluents or atom.arity != self.fluents[atom.name] + 1 or time != TIME:
                return literal
            fluent = Term(atom.name, atom.args[:-1])
            lifted = Term("holds", (fluent, TIME))
            classical = literal.atom is not atom
            return rules.Literal(Term("-", (lifted,)) if classical else lifted, literal.negated)

        head = lift(rule.head) if rule.head is not None else None
        return rules.Rule(head, tuple(lift(literal) for literal in rule.body))


def _unsigned(atom: Term) -> Term:
    """The atom under a classical negation `-a`."""
    inner = atom.args[0] if atom.name == "-" and len(atom.args) == 1 else atom
    return inner if isinstance(inner, Term) else atom


def split_rules(code: str) -> list[str]:
    """Statements of a code block, one rule each (comments dropped)."""
    code = re.sub(r"%[^\n]*", "", code)
    return [s.strip() + "." for s in re.split(r"\.(?=\s|$)", code) if s.strip()]


def clip(text: str, limit: int) -> str:
    """`text` cut to `limit` characters at a line end, saying so, so a runaway reply cannot fill a prompt."""
    if len(text) <= limit:
        return text
    cut = text.rfind("\n", 0, limit)
    return text[: cut if cut > 0 else limit] + f"\n[... {len(text) - limit} more characters left out]"


def _shown(statement: str) -> str:
    return statement if len(statement) <= MAX_RULE_SHOWN else statement[:MAX_RULE_SHOWN] + " ..."


def format_examples(examples: Sequence[Example], limit: int = MAX_EXAMPLES_SHOWN) -> str:
    lines = []
    for e in list(examples)[:limit]:
        args = {str(a) for a in parse_atom(e.action).args}
        relevant = [f for f in [*e.state, *e.statics] if args & constant_names(f)] or e.state[:8]
        sign = "E+" if e.label else "E-"
        lines.append(f"{sign} {e.id}: action {e.action} in {{{', '.join(sorted(relevant))}}}")
    return "\n".join(lines)


def _own_feedback(schema: Schema, guidance: Guidance, with_effects: bool) -> str:
    """The feedback lines about this schema's rules and examples, and about its effects only when the
    hypothesis had effect rules of the model's to judge."""
    name = schema.name
    lines = []
    for line in guidance.feedback.splitlines():
        if line.startswith("Effects of "):
            if with_effects and line.startswith(f"Effects of {name}("):
                lines.append(line)
        elif f"`{name}`" in line or f"action({name}(" in line:
            lines.append(line)
    return clip(
        "\n".join(lines) or "none: the hypothesis fits every example of this action", MAX_FEEDBACK_CHARS
    )


class LLMGenerator:
    """Proposes constraints and effect rules for one action schema per call; the interpreter decides what
    stays."""

    def __init__(
        self,
        client: Client,
        examples: Sequence[Example],
        background: asp.Program | None = None,
        vocabulary: dict[str, dict[str, int]] | None = None,
        prompt: str = HypothesisPrompt.SUBSUMPTION,
    ):
        if client is None:
            raise LLMError("the llm generator needs a model: pass --llm MODEL")
        self.client = client
        self.prompt = choose(HypothesisPrompt, prompt, "prompt")
        self.prompts = _load_prompts()
        self.signature = Signature(examples, vocabulary)
        self.background: dict[str, str] = {}
        self.rejected: list[str] = []
        self.failures: list[str] = []
        self.accepted = 0
        self.bk_rules = background.text if background else ""
        self.bk_learned: list[str] = []

    def _ask(self, messages: list[Message], wants_code: bool = True) -> str:
        return self.client.complete(
            [{"role": "system", "content": self.prompts["system"]}, *messages],
            usable=(lambda reply: bool(extract_code(reply).strip())) if wants_code else None,
        )

    def background_rules(self) -> list[str]:
        """The model's background rules that passed the checks, in the order it gave them."""
        return list(self.bk_learned)

    def _background(self, schema: Schema, examples: Sequence[Example]) -> str:
        if schema.name not in self.background:
            prompt = self.prompts["background"].format(
                lfi_concept=self.prompts["lfi_concept"],
                predicates=self.signature.describe(),
                examples=format_examples(examples),
                max_rules=MAX_BACKGROUND_RULES,
            )
            reply = self._ask([{"role": "user", "content": prompt}], wants_code=False)
            self._keep_background(reply)
            self.background[schema.name] = clip((self.bk_rules + "\n" + reply).strip(), MAX_BACKGROUND_CHARS)
        return self.background[schema.name]

    def _keep_background(self, reply: str) -> None:
        """Keep the reply's background rules that define new static predicates, up to the budget."""
        if "```" not in reply:
            return
        reserved = set(self.signature.fluents) | set(self.signature.statics) | set(self.signature.actions)
        for statement in split_rules(extract_code(reply))[:MAX_BACKGROUND_RULES]:
            if len(statement) > MAX_BACKGROUND_RULE_CHARS or statement in self.bk_learned:
                continue
            reason = asp.check_background(statement, reserved - _defined(self.bk_learned))
            if reason is not None:
                self.rejected.append(f"background `{_shown(statement)}`: {reason}")
                continue
            self.bk_learned.append(statement)
            head = parse_atom(statement.split(":-")[0].strip().rstrip("."))
            self.signature.statics.setdefault(head.name, head.arity)

    def propose(self, schema: Schema, head: str, examples: list[Example], guidance: Guidance) -> list[str]:
        try:
            return self._propose(schema, head, examples, guidance)
        except LLMError as exc:
            self.failures.append(str(exc))
            info(f"warning: {exc}; going on without proposals for {schema} this round")
            return []

    def _propose(self, schema: Schema, head: str, examples: list[Example], guidance: Guidance) -> list[str]:
        target = head.replace("action(", "", 1).rsplit(",T)", 1)[0]
        previous = guidance.previous.get(schema, [])
        with_effects = any(":-" in r and not r.lstrip().startswith(":-") for r in previous)
        score = "none yet" if guidance.hi is None else f"HI {guidance.hi:.4f} over all examples (at most 1)"
        fields = dict(
            predicates=self.signature.describe(),
            previous="\n".join(previous) or "none yet",
            score=score,
            feedback=_own_feedback(schema, guidance, with_effects) if guidance.hi is not None else "none yet",
            examples=format_examples(examples),
            target=target,
        )
        if self.prompt == HypothesisPrompt.SIMPLE:
            prompt = self.prompts["simple"].format(**fields)
        else:
            prompt = self.prompts["hypothesis"].format(
                lfi_concept=self.prompts["lfi_concept"],
                background_knowledge=self._background(schema, examples),
                **fields,
            )
        turns: list[Message] = [{"role": "user", "content": prompt}]
        reply = self._ask(turns)
        good, bad = self._validate(reply, schema)
        self.rejected += bad
        for _ in range(REPAIR_ATTEMPTS):
            if not bad:
                break
            turns += [
                {"role": "assistant", "content": reply},
                {
                    "role": "user",
                    "content": self.prompts["repair"].format(errors="\n".join(bad), target=target),
                },
            ]
            reply = self._ask(turns)
            more, bad = self._validate(reply, schema)
            self.rejected += bad
            good += [r for r in more if r not in good]
        self.accepted += len(good)
        return good

    def _validate(self, reply: str, schema: Schema) -> tuple[list[str], list[str]]:
        code = extract_code(reply)
        if not code.strip():
            return [], ["the reply had no rules; answer with rules in one ```asp code block"]
        good, bad = [], []
        statements = split_rules(code)
        if len(statements) > MAX_RULES_PER_REPLY:
            bad.append(
                f"the reply had {len(statements)} rules; only the first {MAX_RULES_PER_REPLY} were checked"
            )
        for statement in statements[:MAX_RULES_PER_REPLY]:
            reason, rule = self.signature.check(statement)
            if reason is None:
                reason = asp.check_constraint(rule, schema.name, "rule", RULE_KINDS)
            if reason is None:
                good.append(rule)
            else:
                bad.append(f"`{_shown(statement)}`: {reason}")
        return good, bad


def model_generator(
    generator: str,
    client: Client | None,
    examples: Sequence[Example],
    vocabulary: dict[str, dict[str, int]] | None = None,
    background: asp.Program | None = None,
    prompt: str = HypothesisPrompt.SUBSUMPTION,
) -> LLMGenerator | None:
    """The model-backed generator that `--generator` asks for (None for symbolic)."""
    check_prompt(generator, prompt)
    if generator == "symbolic":
        return None
    if client is None:
        raise UsageError(f"--generator {generator} needs a model: pass --llm MODEL")
    return LLMGenerator(client, examples, background, vocabulary, prompt)


def check_prompt(generator: str, prompt: str) -> None:
    """Refuse a prompt variant that nothing would send."""
    if choose(HypothesisPrompt, prompt, "prompt") != HypothesisPrompt.SUBSUMPTION and generator == "symbolic":
        raise UsageError(f"--prompt {prompt} is the model generator's: add --generator llm|hybrid")


def _defined(statements: list[str]) -> set[str]:
    return {parse_atom(s.split(":-")[0].strip().rstrip(".")).name for s in statements}
