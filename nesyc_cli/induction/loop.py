"""Rule reformulation (paper §3.2, Algorithm 1): batches, a hypothesis generator, the interpreter's HI.

Each round samples a batch of k examples (preferring those the last hypothesis got wrong: the
interpreter's feedback), adds their lifted bottom clauses to the candidate pool (symbolic generator)
and/or asks the model for rules (llm generator), and picks constraints by HI over all examples.
The model sees the best hypothesis so far (H_{b-1}), its HI, and the feedback about what it asked for.

Stopping rule: the symbolic generator stops at the first round that does not raise HI (its pool only
grows with the examples it has seen, and a round without gain rarely brings one later); a model-backed
generator goes on until every example has been in a batch, since each batch is new evidence in its
prompt, and then stops at the first round without gain. Both stop when nothing is misclassified and
every example was seen, and after itermax rounds. With `hybrid`, each schema keeps the best of the
union, the symbolic pool alone and the model's pool alone (HI is a sum over schemas, so this is the
best of the three overall). Effects are learned from all positive transitions; the model's add and
delete rules join them where they predict changes the learned ones miss, precisely enough.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np

from nesyc_cli import asp, scoring
from nesyc_cli.errors import UsageError
from nesyc_cli.formats.records import Example
from nesyc_cli.induction import continual, evidence, possibility, priors
from nesyc_cli.induction import effects as effect_learning
from nesyc_cli.induction.config import InductionConfig
from nesyc_cli.induction.contrast import with_contrasts
from nesyc_cli.induction.labels import contradicted
from nesyc_cli.induction.lifting import Schema, group_by_schema, variable_names
from nesyc_cli.induction.pool import (
    MODEL_BACKGROUND,
    Candidate,
    Guidance,
    Proposer,
    SchemaState,
    as_record,
    grow,
    hypothesis,
    mask,
)
from nesyc_cli.induction.rendering import (
    InductionResult,
    LearnedRule,
    effect_comment,
    header,
    precondition_comment,
)
from nesyc_cli.induction.search import (
    EPSILON,
    Objective,
    SearchSettings,
    rule_set_value,
    select,
    without_redundant,
)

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
    tables = {
        s: possibility.Possible(st, example_set, config.seed)
        for s, st in states.items()
        if possibility.fresh(st, examples)
    }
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
    best_hi, best_choice, guidance = -np.inf, None, Guidance()
    # a refinement starts from the rules in use (H_0): the first batch brings what they got wrong, the
    # fresh surprises, into the pool (else a literal from T that happens to block them can stand in
    # for the one that explains them)
    wrong = _misclassified(old, examples, example_set) if old is not None else []
    for round_index in range(config.itermax):
        batch = _next_batch(order, seen, wrong, config.batch_size, rng)
        seen.update(batch)
        grow(states, batch, examples, example_set, config.generator, bk_rules, proposer, guidance)
        choice = {
            s: _select(
                st,
                config.generator,
                objective,
                mask(st.members, len(examples)),
                settings,
                old_rules,
                tables.get(s),
            )
            for s, st in states.items()
        }
        if config.typing and config.bias == "general":
            for s, st in states.items():
                choice[s] = priors.with_typing(choice[s], st, examples, extension)
        program = hypothesis(states, choice, bk_rules)
        results = scoring.evaluate(program, example_set)
        summary = scoring.summarize(examples, results, config.alpha, config.lam)
        wrong = _misclassified(program, examples, example_set, results)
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
            if proposer is not None:
                guidance = _guidance(states, choice, bk_rules, example_set, summary["hi"])
        all_seen = len(seen) == len(examples)
        patient = config.generator != "symbolic" and not all_seen
        if (not improved and round_index > 0 and not patient) or (not wrong and all_seen):
            break
    effect_rules, effects = _learn_effects(states, examples, example_set, config, old)
    effect_rules += _model_effects(states, examples, example_set, config, effects)
    effect_rules += _old_effects_still_shown(states, examples, example_set, config, effects, old)
    if config.bias == "general" and best_choice:
        if config.deleted:
            best_choice = {
                sch: priors.with_deleted(chosen, states[sch], effects.get(sch, []), objective)
                for sch, chosen in best_choice.items()
            }
        if config.evidence:
            best_choice = evidence.with_evidence(best_choice, states, example_set, effects, config.seed)
            labels = np.array([bool(e.label) for e in examples])
            best_choice = {
                s: evidence.without_success(chosen, states[s], labels) for s, chosen in best_choice.items()
            }
            best_choice = {
                s: without_redundant(
                    chosen, objective, mask(states[s].members, len(examples)), states[s].simple()
                )
                for s, chosen in best_choice.items()
            }
            best_choice = {
                s: possibility.with_way_out(chosen, tables[s]) if s in tables else chosen
                for s, chosen in best_choice.items()
            }
    if best_choice and old is not None:
        best_choice = {s: with_contrasts(chosen, states[s], example_set) for s, chosen in best_choice.items()}
        best_choice = {
            s: _admitting(chosen, states[s], len(examples), tables.get(s))
            for s, chosen in best_choice.items()
        }
    learned = _precondition_rules(states, best_choice, examples, config) + effect_rules
    learned += continual.untouched_old_rules(old, states)
    learned += [LearnedRule(r, "background", "% model") for r in bk_rules if r.origin == MODEL_BACKGROUND]
    final = asp.Program([r.record for r in learned] + [r for r in bk_rules if r.origin != MODEL_BACKGROUND])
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


def _select(
    state: SchemaState,
    generator: str,
    objective: Objective,
    members: np.ndarray,
    settings: SearchSettings,
    old_rules: dict,
    table: possibility.Possible | None = None,
) -> list[Candidate]:
    """The constraints of one schema; for hybrid the best of the union and of each pool alone."""
    pools = [state.candidates(generator)]
    if generator == "hybrid":
        pools += [state.candidates("symbolic"), state.candidates("llm")]
    settings = replace(settings, objects=state.schema.arity > 0)
    options = [
        select(pool, objective, members, settings, start=old_rules.get(state.schema), possible=table)
        for pool in pools
    ]
    return max(options, key=lambda chosen: rule_set_value(chosen, objective, members))  # the union on ties


def _guidance(
    states: dict[Schema, SchemaState],
    choice: dict[Schema, list[Candidate]],
    bk_rules: list[asp.Rule],
    example_set: scoring.ExampleSet,
    hi: float,
) -> Guidance:
    """H_b for the next prompt: its constraints per schema with the model's effect rules so far, its HI,
    and the feedback about exactly that program (effect lines only where the model proposed effects)."""
    effects = [r for st in states.values() for r in st.proposed_effects.values()]
    program = asp.Program(list(hypothesis(states, choice, bk_rules).rules) + effects)
    results = scoring.evaluate(program, example_set)
    previous = {
        s: [c.record(states[s].action).text for c in chosen]
        + [r.text for r in states[s].proposed_effects.values()]
        for s, chosen in choice.items()
    }
    return Guidance(hi, scoring.explain(program, example_set.examples, results), previous)


def _misclassified(
    program: asp.Program,
    examples: Sequence[Example],
    example_set: scoring.ExampleSet,
    results: Sequence[scoring.ExampleResult] | None = None,
) -> list[int]:
    """The examples whose label the program's admission gets wrong."""
    results = scoring.evaluate(program, example_set) if results is None else results
    return [i for i, (e, r) in enumerate(zip(examples, results, strict=True)) if bool(e.label) != r.admitted]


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


def _admitting(
    chosen: list[Candidate], state: SchemaState, n: int, table: possibility.Possible | None
) -> list[Candidate]:
    """A refinement that leaves the action no admissible example in T ∪ M is refused: its new constraints
    forbid the action outright (`O != R` where every example has O != R), which no failure can justify,
    and the agent would never try the action again to find out. For an action that M saw only fail
    after T saw it succeed, a sampled grounding it admits will do (`induction/possibility.py`)."""
    members = mask(state.members, n)
    blocked = np.zeros(n, dtype=bool)
    for candidate in chosen:
        blocked |= candidate.covers
    if (members & ~blocked).any() or (
        table is not None and table.stale and possibility.possible(chosen, table)
    ):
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
    positives = {s: [(i, examples[i]) for i in st.members if examples[i].label] for s, st in states.items()}
    observed = [s for s, p in positives.items() if any(e.next_state is not None for _, e in p)]
    jobs = [(states[s].vocabulary, positives[s]) for s in observed]
    learned = dict(zip(observed, effect_learning.learn_all(jobs, example_set.facts, settings), strict=True))
    out = []
    for schema, state in states.items():
        if schema not in learned:
            out += continual.old_effects(old, schema)
            continue
        for candidate, stat in learned[schema]:
            out.append(
                LearnedRule(as_record(candidate.rule(state.action)), str(schema), effect_comment(stat))
            )
    return out, learned


def _model_effects(
    states: dict[Schema, SchemaState],
    examples: Sequence[Example],
    example_set: scoring.ExampleSet,
    config: InductionConfig,
    learned: dict,
) -> list[LearnedRule]:
    """The model's add and delete rules that predict right changes the learned effects miss, each with
    the precision learned effects need."""
    proposed = {s: list(st.proposed_effects.values()) for s, st in states.items()}
    return _missed_effects(proposed, states, examples, example_set, config, learned, " model")


def _old_effects_still_shown(
    states: dict[Schema, SchemaState],
    examples: Sequence[Example],
    example_set: scoring.ExampleSet,
    config: InductionConfig,
    learned: dict,
    old: asp.Program | None,
) -> list[LearnedRule]:
    """A refinement keeps an old add or delete rule of an observed action that predicts right changes the
    learned effects miss, as precisely as they must: new transitions bring new imprecise candidates, and
    the few that get a condition (`effects.MAX_WEAK`) may then leave out an effect the evidence still
    shows (`in(O,B)` where `B` is a receptacle)."""
    if old is None:
        return []
    effects = old.of_kind(asp.ADD, asp.DELETE)
    carried = {s: [r for r in effects if r.action == s.name] for s in states if s in learned}
    return _missed_effects(carried, states, examples, example_set, config, learned, " kept")


def _missed_effects(
    records: dict[Schema, list[asp.Rule]],
    states: dict[Schema, SchemaState],
    examples: Sequence[Example],
    example_set: scoring.ExampleSet,
    config: InductionConfig,
    learned: dict,
    note: str,
) -> list[LearnedRule]:
    """Of each schema's `records`, those that predict right changes the learned effects miss, each with
    the precision learned effects need."""
    out = []
    for schema, state in states.items():
        given = records.get(schema, [])
        if not given:
            continue
        positives = [(i, examples[i]) for i in state.members if examples[i].label and examples[i].next_state]
        explained = {hit for _, stat in learned.get(schema, []) for hit in stat.hits}
        for record, stat in zip(
            given, effect_learning.evaluate_rules(given, example_set.facts, positives), strict=True
        ):
            if stat.precision >= config.effect_precision and stat.hits - explained:
                explained |= stat.hits
                out.append(LearnedRule(record, str(schema), effect_comment(stat) + note))
    return out
