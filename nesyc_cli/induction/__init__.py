"""Rule reformulation (paper §3.2, Algorithm 1): batches, a hypothesis generator, the interpreter's HI.

Each round samples a batch of k examples (preferring those the last hypothesis got wrong: the
interpreter's feedback), adds their lifted bottom clauses to the candidate pool (symbolic generator)
and/or asks the model for rules (llm generator), picks constraints by HI over all examples, and stops
when HI stops improving or after itermax rounds. Effects are learned from all positive transitions.
"""

from __future__ import annotations

import random
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from nesyc_cli import asp, scoring
from nesyc_cli.errors import UsageError
from nesyc_cli.formats.records import Example
from nesyc_cli.induction import effects as effect_learning
from nesyc_cli.induction.labels import contradicted
from nesyc_cli.induction.lifting import Schema, Unit, Vocabulary, group_by_schema, schema_of, variable_names
from nesyc_cli.induction.search import EPSILON, Candidate, Objective, SearchSettings, coverage, select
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
    typing: bool = True
    trust_labels: bool = False

    def validate(self) -> None:
        choose(Generator, self.generator, "generator")
        choose(Bias, self.bias, "bias")
        if self.itermax < 1 or self.batch_size < 1:
            raise UsageError("--itermax and --batch-size must be at least 1")


@dataclass
class LearnedRule:
    text: str
    kind: str
    schema: str
    comment: str

    @property
    def sort_key(self) -> tuple:
        return (self.schema, asp.KIND_ORDER[self.kind], self.text)


@dataclass
class InductionResult:
    rules: list[LearnedRule]
    rounds: list[dict]
    summary: dict
    kept_old: list[str] = field(default_factory=list)
    dropped_old: list[str] = field(default_factory=list)
    header: str = ""
    set_aside: list[str] = field(
        default_factory=list
    )  # ids of examples whose transitions contradict their labels


Proposer = Callable[[Schema, str, list[Example], str], list[str]]
Progress = Callable[[str], None]


class _SchemaState:
    def __init__(
        self,
        schema: Schema,
        members: list[int],
        examples: Sequence[Example],
        max_existentials: int,
        old: asp.Program | None = None,
    ):
        self.schema = schema
        self.members = members
        self.variables = _old_variables(schema, old) or variable_names(schema, [examples[i] for i in members])
        self.vocabulary = Vocabulary(schema, self.variables, max_existentials)
        self.units: dict[str, Candidate] = {}
        self.proposed: dict[str, Candidate] = {}
        self.seen_units: set[Unit] = set()


def _old_variables(schema: Schema, old: asp.Program | None) -> list[str] | None:
    """The argument names the old rules use for this action, so a refined file diffs cleanly."""
    for rule in old.rules if old else []:
        m = re.search(rf"\baction\({re.escape(schema.name)}\(([^()]*)\)\s*,\s*T\)", rule.text)
        if rule.action == schema.name and m:
            names = [n.strip() for n in m.group(1).split(",")]
            if (
                len(names) == schema.arity
                and len(set(names)) == len(names)
                and all(re.fullmatch(r"[A-SU-XZ][A-Za-z0-9_]*", n) for n in names)
            ):
                return names
    return None


def induce(
    examples: Sequence[Example],
    config: InductionConfig,
    old: asp.Program | None = None,
    background: asp.Program | None = None,
    proposer: Proposer | None = None,
    progress: Progress | None = None,
) -> InductionResult:
    """Learn preconditions and effects for every action schema in the examples."""
    config.validate()
    if config.generator != "symbolic" and proposer is None:
        raise UsageError(f"the {config.generator} generator needs a model: pass --llm MODEL")
    say = progress or (lambda _m: None)
    rng = random.Random(config.seed)
    set_aside: list[str] = []
    if not config.trust_labels:
        drop = set(contradicted(examples))
        set_aside = [examples[i].id for i in sorted(drop)]
        examples = [e for i, e in enumerate(examples) if i not in drop]
        if drop:
            say(f"set aside {len(drop)} examples whose next state contradicts their label")
    example_set = scoring.ExampleSet(examples)
    bk_rules = list(background.rules) if background else []
    states = {
        s: _SchemaState(s, idx, examples, config.max_existentials, old)
        for s, idx in group_by_schema(examples).items()
    }
    objective = Objective(examples, config.alpha, config.lam, [st.members for st in states.values()])
    old_rules = _old_preconditions(old, states, example_set, bk_rules)
    settings = SearchSettings(
        bias=config.bias,
        min_support=config.min_support,
        significance=config.significance,
        min_purity=config.min_purity,
    )
    order = _stratified_order(examples, rng)
    extension = _static_extension(examples)
    seen: set[int] = set()
    rounds: list[dict] = []
    best_hi, best_choice, feedback = -np.inf, None, ""
    wrong: list[int] = []
    for round_index in range(config.itermax):
        batch = _next_batch(order, seen, wrong, config.batch_size, rng)
        seen.update(batch)
        _grow_pool(states, batch, examples, example_set, config, bk_rules, proposer, feedback)
        choice = {
            s: select(
                _pool(st, config.generator),
                objective,
                _mask(st.members, len(examples)),
                settings,
                start=old_rules.get(s),
            )
            for s, st in states.items()
        }
        if config.typing and config.bias == "general":
            for s, st in states.items():
                choice[s] = _with_typing(choice[s], st, examples, extension)
        program = _program(states, choice, bk_rules)
        results = scoring.evaluate(program, example_set)
        summary = scoring.summarize(examples, results, config.alpha, config.lam)
        wrong = [
            i for i, (e, r) in enumerate(zip(examples, results, strict=True)) if bool(e.label) != r.admitted
        ]
        rounds.append(
            {
                "round": round_index + 1,
                "batch": len(batch),
                "hi": summary["hi"],
                "tpr": summary["tpr"],
                "fpr": summary["fpr"],
                "rules": sum(len(c) for c in choice.values()),
            }
        )
        say(
            f"round {round_index + 1}/{config.itermax}: HI {summary['hi']:.4f} (TPR {summary['tpr']:.3f}, "
            f"FPR {summary['fpr']:.3f}), {rounds[-1]['rules']} constraints, {len(seen)}/{len(examples)} "
            "examples seen"
        )
        improved = summary["hi"] > best_hi + EPSILON
        if improved:
            best_hi, best_choice = summary["hi"], choice
            feedback = scoring.explain(program, examples, results)
        if (not improved and round_index > 0) or (not wrong and len(seen) == len(examples)):
            break
    effect_rules, effects = _learn_effects(states, examples, example_set, config, old)
    if config.bias == "general" and best_choice:
        best_choice = {
            sch: _with_deleted(chosen, states[sch], effects.get(sch, []), objective)
            for sch, chosen in best_choice.items()
        }
    learned = _precondition_rules(states, best_choice, objective, examples, config) + effect_rules
    learned += _untouched_old_rules(old, states)
    final = asp.load_rules("\n".join(r.text for r in learned) + "\n", "<learned>")
    final.rules.extend(bk_rules)
    results = scoring.evaluate(final, example_set)
    summary = scoring.summarize(examples, results, config.alpha, config.lam)
    kept, dropped = _old_changes(old, learned)
    return InductionResult(
        sorted(learned, key=lambda r: r.sort_key),
        rounds,
        summary,
        kept,
        dropped,
        _header(config, examples, summary, rounds, len(set_aside)),
        set_aside,
    )


# ---------------------------------------------------------------- rounds


def _stratified_order(examples: Sequence[Example], rng: random.Random) -> list[int]:
    """A shuffled order that spreads negatives evenly, so every batch has some of each label."""
    pos = [i for i, e in enumerate(examples) if e.label]
    neg = [i for i, e in enumerate(examples) if not e.label]
    rng.shuffle(pos)
    rng.shuffle(neg)
    out, p, n = [], 0, 0
    while p < len(pos) or n < len(neg):
        if n < len(neg) and (p >= len(pos) or n / max(len(neg), 1) <= p / max(len(pos), 1)):
            out.append(neg[n])
            n += 1
        else:
            out.append(pos[p])
            p += 1
    return out


def _next_batch(
    order: list[int], seen: set[int], wrong: list[int], size: int, rng: random.Random
) -> list[int]:
    """Misclassified examples first (the interpreter's feedback), then unseen ones in order."""
    chosen = [i for i in wrong if i not in seen][: size // 2]
    for i in order:
        if len(chosen) >= size:
            break
        if i not in seen and i not in chosen:
            chosen.append(i)
    if not chosen:
        chosen = rng.sample(order, min(size, len(order)))
    return chosen


def _mask(indices: list[int], n: int) -> np.ndarray:
    mask = np.zeros(n, dtype=bool)
    mask[indices] = True
    return mask


def _grow_pool(
    states: dict[Schema, _SchemaState],
    batch: list[int],
    examples: Sequence[Example],
    example_set: scoring.ExampleSet,
    config: InductionConfig,
    bk_rules: list[asp.Rule],
    proposer: Proposer | None,
    feedback: str,
) -> None:
    texts: list[str] = []
    owners: list[tuple[_SchemaState, str, tuple[Unit, ...] | None]] = []
    for schema, state in states.items():
        members = set(state.members)
        in_batch = [i for i in batch if i in members]
        if config.generator in ("symbolic", "hybrid"):
            for i in in_batch:
                state.vocabulary.add_example(examples[i])
            for unit in state.vocabulary.all_units():
                if unit not in state.seen_units:
                    state.seen_units.add(unit)
                    candidate = Candidate((unit,), np.zeros(0, dtype=bool))
                    texts.append(candidate.text(state.vocabulary.head))
                    owners.append((state, "unit", (unit,)))
        if config.generator in ("llm", "hybrid") and proposer is not None and in_batch:
            for text in proposer(schema, state.vocabulary.head, [examples[i] for i in in_batch], feedback):
                if text not in state.proposed:
                    texts.append(text)
                    owners.append((state, "raw", None))
    for (state, kind, body), covers, text in zip(
        owners, _coverage(texts, example_set, bk_rules), texts, strict=True
    ):
        if kind == "unit":
            state.units[text] = Candidate(body, covers)
        else:
            state.proposed[text] = Candidate((_unit_of(text),), covers, raw=text)


def _coverage(
    texts: list[str], example_set: scoring.ExampleSet, bk_rules: list[asp.Rule]
) -> list[np.ndarray]:
    if not bk_rules:
        return coverage(texts, example_set.facts, len(example_set))
    program = asp.load_rules("\n".join(texts), "<candidates>") if texts else asp.Program()
    outcome = asp.evaluate_batch(bk_rules + program.rules, example_set.facts)
    out = []
    for index in range(len(bk_rules), len(bk_rules) + len(program.rules)):
        covers = np.zeros(len(example_set), dtype=bool)
        covers[list(outcome.violations.get(index, ()))] = True
        out.append(covers)
    return out


def _body_literals(text: str) -> list[str]:
    """The literals of a constraint's body besides the action itself (commas inside terms do not split)."""
    body = text.split(":-", 1)[1].strip().rstrip(".") if ":-" in text else ""
    parts, depth, current = [], 0, ""
    for ch in body:
        if ch in ",;" and depth == 0:
            parts.append(current.strip())
            current = ""
            continue
        depth += ch == "("
        depth -= ch == ")"
        current += ch
    parts.append(current.strip())
    return [p for p in parts if p and not p.startswith("action(")]


def _unit_of(text: str) -> Unit:
    """A rule from outside as one unit: its body (for the search's priors) and its size."""
    literals = _body_literals(text)
    action = re.search(r"action\((.*?)\)\s*,\s*T\s*\)", text)
    bound = set(re.findall(r"\b[A-Z][A-Za-z0-9_]*", action.group(1))) if action else set()
    free = set(re.findall(r"\b[A-Z][A-Za-z0-9_]*", " ".join(literals))) - bound - {"T"}
    return Unit(", ".join(literals), max(1, len(literals)), len(free))


def _pool(state: _SchemaState, generator: str) -> list[Candidate]:
    if generator == "symbolic":
        return list(state.units.values())
    if generator == "llm":
        return list(state.proposed.values())
    return list(state.units.values()) + list(state.proposed.values())


def _program(states, choice, bk_rules) -> asp.Program:
    texts = [c.text(states[s].vocabulary.head) for s, chosen in choice.items() for c in chosen]
    program = asp.load_rules("\n".join(texts) + "\n", "<hypothesis>") if texts else asp.Program()
    program.rules.extend(bk_rules)
    return program


def _static_extension(examples: Sequence[Example]) -> dict[str, set[str]]:
    """The constants each unary static holds of."""
    members: dict[str, set[str]] = {}
    for e in examples:
        for fact in e.statics:
            name, _, rest = fact.partition("(")
            if rest and "," not in rest and "(" not in rest:
                members.setdefault(name, set()).add(rest.rstrip(")"))
    return members


def _with_typing(
    chosen: list[Candidate], state: _SchemaState, examples, extension: dict[str, set[str]]
) -> list[Candidate]:
    """Add a type for each argument: of the unary statics true of it in every admissible example, the
    narrowest that still holds of every constant seen in that position, failures included.

    The most general hypothesis leaves arguments untyped where no failure says otherwise, and a planner
    then flies a package as if it were an airplane. The narrowest static that covers everything tried in
    the position is the best guess at its declared type; a property that some tried constant lacks (say
    `openable` for `open`) is left to the search, which weighs the failures it explains."""
    positives = [examples[i] for i in state.members if examples[i].label]
    if len(positives) < 2:
        return chosen
    out = list(chosen)
    texts = {c.text(state.vocabulary.head) for c in chosen}
    for position, variable in enumerate(state.variables):
        seen = {_argument(examples[i].action, position) for i in state.members}
        common = None
        for e in positives:
            arg = _argument(e.action, position)
            having = {f.partition("(")[0] for f in e.statics if f == f"{f.partition('(')[0]}({arg})"}
            common = having if common is None else common & having
        covering = [n for n in sorted(common or ()) if seen <= extension.get(n, set())]
        if not covering:
            continue
        best = min(covering, key=lambda n: len(extension[n]))
        unit_text = f":- {state.vocabulary.head}, not {best}({variable})."
        candidate = state.units.get(unit_text)
        if candidate is not None and unit_text not in texts:
            out.append(Candidate(candidate.body, candidate.covers, typing=True))
    return out


MIN_DELETE_SUPPORT = 3  # successes that showed the delete, before it counts as evidence of a precondition


def _with_deleted(
    chosen: list[Candidate], state: _SchemaState, effects: list, objective: Objective
) -> list[Candidate]:
    """Add, as a precondition, each fluent over the action's arguments that the action always deletes,
    where no success lacked it, some failure did, and at least three successes showed the delete (one
    could be a delete of what merely happened to hold): in STRIPS an action deletes only what held, so
    `move(F,T2,D)` deleting `at(F)` is itself the evidence that it needs `at(F)`, even where another
    rule happened to reject the same failures first."""
    members = _mask(state.members, len(objective.labels))
    texts = {c.text(state.vocabulary.head) for c in chosen}
    out = list(chosen)
    for effect, stat in effects:
        unconditional = effect.conditions in ((), (f"holds({effect.fluent},T)",))
        if (
            effect.kind != asp.DELETE
            or effect.constants
            or "Y" in effect.fluent
            or not unconditional
            or stat.correct < MIN_DELETE_SUPPORT
        ):
            continue
        unit_text = f":- {state.vocabulary.head}, not holds({effect.fluent},T)."
        candidate = state.units.get(unit_text)
        if candidate is None or unit_text in texts:
            continue
        covers = candidate.covers & members
        if not (covers & objective.labels).any() and (covers & ~objective.labels).any():
            out.append(Candidate(candidate.body, candidate.covers, deleted=True))
    return out


def _argument(action: str, position: int) -> str:
    return action.split("(", 1)[1].rstrip(")").split(",")[position] if "(" in action else ""


# ---------------------------------------------------------------- continual mode


def _old_preconditions(
    old: asp.Program | None, states, example_set, bk_rules
) -> dict[Schema, list[Candidate]]:
    if old is None:
        return {}
    rules = [r for r in old.of_kind(asp.PRECONDITION)]
    covers = _coverage([r.text for r in rules], example_set, bk_rules)
    out: dict[Schema, list[Candidate]] = {}
    by_name = {s.name: s for s in states}
    for rule, cover in zip(rules, covers, strict=True):
        schema = by_name.get(rule.action or "")
        if schema is not None:
            out.setdefault(schema, []).append(
                Candidate((_unit_of(rule.text),), cover, raw=rule.text, old=True)
            )
    return out


def _untouched_old_rules(old: asp.Program | None, states) -> list[LearnedRule]:
    """Rules for actions that no example exercises stay as they were."""
    if old is None:
        return []
    names = {s.name for s in states}
    return [
        LearnedRule(r.text, r.kind, f"{r.action}", r.comment or "% kept: no examples of this action")
        for r in old.rules
        if r.kind != asp.BACKGROUND and r.action not in names
    ]


def _old_changes(old: asp.Program | None, learned: list[LearnedRule]) -> tuple[list[str], list[str]]:
    if old is None:
        return [], []
    new_texts = {_normal(r.text) for r in learned}
    old_rules = [r for r in old.rules if r.kind != asp.BACKGROUND]
    return (
        [r.text for r in old_rules if _normal(r.text) in new_texts],
        [r.text for r in old_rules if _normal(r.text) not in new_texts],
    )


def _normal(text: str) -> str:
    return " ".join(text.replace(" ", "").split())


# ---------------------------------------------------------------- output


def _precondition_rules(states, choice, objective: Objective, examples, config) -> list[LearnedRule]:
    out = []
    for schema, chosen in (choice or {}).items():
        members = _mask(states[schema].members, len(examples))
        for candidate in chosen:
            out.append(
                LearnedRule(
                    candidate.text(states[schema].vocabulary.head),
                    asp.PRECONDITION,
                    str(schema),
                    _precondition_comment(candidate, members, examples, config),
                )
            )
    return out


def _precondition_comment(candidate: Candidate, members: np.ndarray, examples, config) -> str:
    by_source = {s: scoring.Counts() for s in scoring.SOURCES}
    for i in np.flatnonzero(members):
        e = examples[i]
        by_source[e.source].add(e.label, not candidate.covers[i], e.weight)
    hi, tpr, fpr = scoring.hi_score(by_source, config.alpha, config.lam)
    pos = sum(c.positives for c in by_source.values())
    neg = sum(c.negatives for c in by_source.values())
    blocked = sum(c.tn for c in by_source.values())
    origin = (
        " kept"
        if candidate.old
        else (" type" if candidate.typing else (" deleted" if candidate.deleted else ""))
    )
    return (
        f"% hi={hi:.2f} tpr={tpr:.2f} fpr={fpr:.2f} pos={_int(pos)} neg={_int(neg)} "
        f"rejects={_int(blocked)}{origin}"
    )


def _int(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else f"{value:.1f}"


def _learn_effects(
    states, examples, example_set, config, old: asp.Program | None
) -> tuple[list[LearnedRule], dict]:
    """The effect rules, and per schema the learned effects themselves with their statistics."""
    settings = effect_learning.EffectSettings(min_precision=config.effect_precision)
    out, learned = [], {}
    for schema, state in states.items():
        positives = [(i, examples[i]) for i in state.members if examples[i].label]
        if not any(e.next_state is not None for _, e in positives):
            out += _old_effects(old, schema)
            continue
        learned[schema] = effect_learning.learn(state.vocabulary, positives, example_set.facts, settings)
        for candidate, stat in learned[schema]:
            out.append(
                LearnedRule(
                    candidate.text(state.vocabulary.head),
                    candidate.kind,
                    str(schema),
                    f"% precision={stat.precision:.2f} support={stat.correct}",
                )
            )
    return out, learned


def _old_effects(old: asp.Program | None, schema: Schema) -> list[LearnedRule]:
    if old is None:
        return []
    return [
        LearnedRule(r.text, r.kind, str(schema), r.comment or "% kept: no transitions observed")
        for r in old.of_kind(asp.ADD, asp.DELETE)
        if r.action == schema.name
    ]


def _header(
    config: InductionConfig, examples: Sequence[Example], summary: dict, rounds: list[dict], set_aside: int
) -> str:
    pos = sum(e.label for e in examples)
    aside = f" set_aside={set_aside}" if set_aside else ""
    sources = {s: sum(e.source == s for e in examples) for s in scoring.SOURCES}
    return (
        f"% nesyc induce: generator={config.generator} bias={config.bias} alpha={config.alpha} "
        f"lambda={config.lam} itermax={config.itermax} batch={config.batch_size} seed={config.seed}\n"
        f"% examples={len(examples)} (T={sources['T']} M={sources['M']}) positives={pos} "
        f"negatives={len(examples) - pos}; HI={summary['hi']:.4f} TPR={summary['tpr']:.4f} "
        f"FPR={summary['fpr']:.4f} rounds={len(rounds)}{aside}\n"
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


__all__ = ["InductionConfig", "InductionResult", "induce", "render", "schema_of"]
