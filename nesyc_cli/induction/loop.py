"""Rule reformulation (paper §3.2, Algorithm 1): batches, a hypothesis generator, the interpreter's HI.

Each round samples a batch of k examples (preferring those the last hypothesis got wrong: the
interpreter's feedback), adds their lifted bottom clauses to the candidate pool (symbolic generator)
and/or asks the model for rules (llm generator), picks constraints by HI over all examples, and stops
when HI stops improving or after itermax rounds. Effects are learned from all positive transitions.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence

import numpy as np

from nesyc_cli import asp, scoring
from nesyc_cli.errors import UsageError
from nesyc_cli.formats.records import Example
from nesyc_cli.induction import continual, evidence, priors
from nesyc_cli.induction import effects as effect_learning
from nesyc_cli.induction.config import InductionConfig
from nesyc_cli.induction.labels import contradicted
from nesyc_cli.induction.lifting import Schema, group_by_schema, variable_names
from nesyc_cli.induction.pool import Candidate, Proposer, SchemaState, as_record, grow, hypothesis, mask
from nesyc_cli.induction.rendering import (
    InductionResult,
    LearnedRule,
    effect_comment,
    header,
    precondition_comment,
)
from nesyc_cli.induction.search import EPSILON, Objective, SearchSettings, select

Progress = Callable[[str], None]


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
        s: SchemaState(
            s,
            idx,
            continual.old_variables(s, old) or variable_names(s, [examples[i] for i in idx]),
            config.max_existentials,
        )
        for s, idx in group_by_schema(examples).items()
    }
    objective = Objective(examples, config.alpha, config.lam, [st.members for st in states.values()])
    old_rules = continual.old_preconditions(old, states, example_set, bk_rules)
    settings = SearchSettings(
        bias=config.bias,
        min_support=config.min_support,
        significance=config.significance,
        min_purity=config.min_purity,
    )
    order = _stratified_order(examples, rng)
    extension = priors.static_extension(examples)
    seen: set[int] = set()
    rounds: list[dict] = []
    best_hi, best_choice, feedback = -np.inf, None, ""
    wrong: list[int] = []
    for round_index in range(config.itermax):
        batch = _next_batch(order, seen, wrong, config.batch_size, rng)
        seen.update(batch)
        grow(states, batch, examples, example_set, config.generator, bk_rules, proposer, feedback)
        choice = {
            s: select(
                st.candidates(config.generator),
                objective,
                mask(st.members, len(examples)),
                settings,
                start=old_rules.get(s),
            )
            for s, st in states.items()
        }
        if config.typing and config.bias == "general":
            for s, st in states.items():
                choice[s] = priors.with_typing(choice[s], st, examples, extension)
        program = hypothesis(states, choice, bk_rules)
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
            sch: priors.with_deleted(chosen, states[sch], effects.get(sch, []), objective)
            for sch, chosen in best_choice.items()
        }
        if config.evidence:
            best_choice = evidence.with_evidence(best_choice, states, examples, effects, config.seed)
    if best_choice and old is not None:
        best_choice = {s: _admitting(chosen, states[s], len(examples)) for s, chosen in best_choice.items()}
    learned = _precondition_rules(states, best_choice, examples, config) + effect_rules
    learned += continual.untouched_old_rules(old, states)
    final = asp.Program([r.record for r in learned] + bk_rules)
    results = scoring.evaluate(final, example_set)
    summary = scoring.summarize(examples, results, config.alpha, config.lam)
    return InductionResult(
        sorted(learned, key=lambda r: r.sort_key),
        rounds,
        summary,
        continual.dropped_old_rules(old, learned),
        header(config, examples, summary, len(rounds), len(set_aside)),
        set_aside,
    )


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


def _admitting(chosen: list[Candidate], state: SchemaState, n: int) -> list[Candidate]:
    """A refinement that leaves the action no admissible example in T ∪ M is refused: its new constraints
    forbid the action outright (`O != R` where every example has O != R), which no failure can justify,
    and the agent would never try the action again to find out."""
    members = mask(state.members, n)
    blocked = np.zeros(n, dtype=bool)
    for candidate in chosen:
        blocked |= candidate.covers
    if (members & ~blocked).any():
        return chosen
    return [c for c in chosen if c.old]


def _precondition_rules(
    states: dict[Schema, SchemaState],
    choice: dict[Schema, list[Candidate]] | None,
    examples: Sequence[Example],
    config: InductionConfig,
) -> list[LearnedRule]:
    out = []
    for schema, chosen in (choice or {}).items():
        members = mask(states[schema].members, len(examples))
        for candidate in chosen:
            comment = precondition_comment(candidate, members, examples, config.alpha, config.lam)
            out.append(LearnedRule(candidate.record(states[schema].action), str(schema), comment))
    return out


def _learn_effects(
    states: dict[Schema, SchemaState],
    examples: Sequence[Example],
    example_set: scoring.ExampleSet,
    config: InductionConfig,
    old: asp.Program | None,
) -> tuple[list[LearnedRule], dict]:
    """The effect rules, and per schema the learned effects themselves with their statistics."""
    settings = effect_learning.EffectSettings(min_precision=config.effect_precision)
    out, learned = [], {}
    for schema, state in states.items():
        positives = [(i, examples[i]) for i in state.members if examples[i].label]
        if not any(e.next_state is not None for _, e in positives):
            out += continual.old_effects(old, schema)
            continue
        learned[schema] = effect_learning.learn(state.vocabulary, positives, example_set.facts, settings)
        for candidate, stat in learned[schema]:
            out.append(
                LearnedRule(as_record(candidate.rule(state.action)), str(schema), effect_comment(stat))
            )
    return out, learned
