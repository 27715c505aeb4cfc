import json

from nesyc_cli import asp, scoring
from nesyc_cli.cli import app
from nesyc_cli.formats.records import Example, read_examples
from nesyc_cli.induction import InductionConfig, induce, render
from tests.conftest import GOLDEN, ROOT


def _rules(text):
    return sorted(r.text for r in asp.load_rules(text).rules)


def test_learns_the_golden_preconditions_and_effects(runner, tmp_path):
    out = tmp_path / "rules.lp"
    result = runner.invoke(app, ["induce", str(GOLDEN / "examples.jsonl"), "-o", str(out)])
    assert result.exit_code == 0, result.stderr
    # one failure while holding something is not evidence enough for a rule about any held object; open's
    # two successes, at two receptacles the robot stood at, keep that precondition though no failure shows it
    assert _rules(out.read_text()) == sorted(
        [
            ":- action(open(A),T), not holds(robot_at(A),T).",
            ":- action(pick_up(O,B),T), holds(locked(B),T).",
            ":- action(pick_up(O,B),T), not holds(at(O,B),T).",
            "holds(holding(O),T+1) :- action(pick_up(O,B),T).",
            "-holds(at(O,B),T+1) :- action(pick_up(O,B),T).",
            "holds(opened(A),T+1) :- action(open(A),T).",
        ]
    )
    assert (
        "% hi=0.25 tpr=1.00 fpr=0.50 pos=1 neg=3 rejects=1\n:- action(pick_up(O,B),T), holds(locked(B),T)."
        in out.read_text()
    )
    assert "round 1/8: HI 0.3750 (TPR 1.000, FPR 0.250)" in result.stderr


def test_output_is_byte_identical_across_runs(runner, tmp_path):
    a, b = tmp_path / "a.lp", tmp_path / "b.lp"
    for path in (a, b):
        assert (
            runner.invoke(
                app, ["induce", str(GOLDEN / "examples.jsonl"), "-o", str(path), "--seed", "3"]
            ).exit_code
            == 0
        )
    assert a.read_bytes() == b.read_bytes()
    assert "seed=3" in a.read_text().splitlines()[0]


def test_safe_bias_keeps_every_constraint_no_positive_violates():
    examples = read_examples(str(GOLDEN / "examples.jsonl"))
    general = induce(examples, InductionConfig())
    safe = induce(examples, InductionConfig(bias="safe"))
    pre = lambda res: {r.text for r in res.rules if r.kind == "precondition"}  # noqa: E731
    assert pre(general) < pre(safe)
    assert ":- action(pick_up(O,B),T), not object(O)." in pre(safe)
    assert safe.summary["tpr"] == 1.0


def _noisy_pickups(n, flip):
    """pick_up(o,l) succeeds iff at(o,l) and the hand is empty; every flip-th label is wrong."""
    out = []
    for i in range(n):
        o, loc = f"obj_{i % 5}", f"loc_{i % 3}"
        here = i % 4 != 0
        free = i % 7 != 0
        state = [f"at({o},{loc})" if here else f"at({o},loc_9)"] + ([] if free else ["holding(obj_8)"])
        label = int(here and free)
        if flip and i % flip == 0:
            label = 1 - label
        out.append(Example(f"e{i}", label, f"pick_up({o},{loc})", sorted(state), [f"thing({o})"]))
    return out


def test_one_mislabeled_example_does_not_sink_a_supported_rule():
    result = induce(_noisy_pickups(120, flip=10), InductionConfig())
    texts = {r.text for r in result.rules if r.kind == "precondition"}
    assert texts == {
        ":- action(pick_up(X,B),T), not holds(at(X,B),T).",
        ":- action(pick_up(X,B),T), holds(holding(Y1),T).",
        ":- action(pick_up(X,B),T), not thing(X).",
    }  # the argument's type


def test_continual_mode_drops_refuted_and_keeps_unexercised_rules():
    old = asp.load_rules(
        ":- action(pick_up(O,L),T), holds(locked(L),T).\n:- action(fly(X),T), not wings(X).\n"
    )
    memory = [
        Example(
            "m0", 1, "pick_up(mug_1,drawer_1)", ["at(mug_1,drawer_1)", "locked(drawer_1)"], [], source="M"
        )
    ]
    result = induce(memory, InductionConfig(), old=old)
    assert result.dropped_old == [":- action(pick_up(O,L),T), holds(locked(L),T)."]
    assert ":- action(fly(X),T), not wings(X)." in [r.text for r in result.rules]


def test_refine_prints_a_rule_diff(runner, tmp_path):
    old = tmp_path / "old.lp"
    old.write_text(
        ":- action(pick_up(O,L),T), holds(locked(L),T).\n:- action(pick_up(O,L),T), not holds(at(O,L),T).\n"
    )
    log = tmp_path / "run.jsonl"
    step = {
        "action": "take",
        "affordance": True,
        "state": ["at(mug_1,drawer_1)", "locked(drawer_1)"],
        "action_atom": "pick_up(mug_1,drawer_1)",
        "next_state": ["holding(mug_1)", "locked(drawer_1)"],
    }
    fail = {
        "action": "take",
        "affordance": False,
        "state": ["at(mug_1,desk_1)"],
        "action_atom": "pick_up(mug_1,drawer_1)",
        "next_state": ["at(mug_1,desk_1)"],
    }
    log.write_text(json.dumps({"episode": "run/0", "trajectory": [step, fail]}) + "\n")
    result = runner.invoke(app, ["refine", str(old), str(log), "-o", str(tmp_path / "new.lp")])
    assert result.exit_code == 0, result.stderr
    assert "- :- action(pick_up(O,L),T), holds(locked(L),T)." in result.stderr
    assert "+ holds(holding(O),T+1) :- action(pick_up(O,L),T)." in result.stderr
    assert ":- action(pick_up(O,L),T), not holds(at(O,L),T)." in (tmp_path / "new.lp").read_text()


def test_llm_generator_validates_and_recovers(runner, tmp_path):
    out = tmp_path / "rules.lp"
    result = runner.invoke(
        app,
        [
            "induce",
            str(GOLDEN / "examples.jsonl"),
            "-g",
            "llm",
            "--llm",
            f"scripted:{GOLDEN / 'llm_replies.jsonl'}",
            "--itermax",
            "1",
            "-o",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.stderr
    assert (
        "rejected `:- action(pick_up(O,L),T), holds(flying(O),T).`: unknown fluent flying/1" in result.stderr
    )
    assert "unsafe variable Q" in result.stderr
    assert (
        "rejected `:- action(pick_up(O,L),T), holds(at(O,L),T.`: syntax error, unexpected ." in result.stderr
    )
    assert "argument types do not fit: O is argument 1 of pick_up and argument 2 of at" in result.stderr
    learned = out.read_text()
    assert ":- action(pick_up(O,L),T), not holds(at(O,L),T)." in learned  # paper-style at(O,L,T) rewritten
    assert ":- action(open(R),T), not openable(R)." not in learned  # refuted by the M positive
    asp.load_rules(learned)


def test_llm_generator_that_never_helps_writes_nothing(runner, tmp_path):
    out = tmp_path / "rules.lp"
    out.write_text("% old\n")
    result = runner.invoke(
        app,
        [
            "induce",
            str(GOLDEN / "examples.jsonl"),
            "-g",
            "llm",
            "--llm",
            f"scripted:{GOLDEN / 'llm_broken.jsonl'}",
            "--itermax",
            "1",
            "-o",
            str(out),
        ],
    )
    assert result.exit_code == 1
    assert result.stderr.splitlines()[-1].startswith(
        "nesyc: error: the model gave no usable rules, so nothing was written (model scripted:"
    )
    assert "timed out" in result.stderr
    assert out.read_text() == "% old\n"


def test_hybrid_pools_both(runner, tmp_path):
    result = runner.invoke(
        app,
        [
            "induce",
            str(GOLDEN / "examples.jsonl"),
            "-g",
            "hybrid",
            "--llm",
            f"scripted:{GOLDEN / 'llm_replies.jsonl'}",
            "--itermax",
            "1",
        ],
    )
    assert result.exit_code == 0, result.stderr
    assert "holds(locked(" in result.stdout


def test_render_sections_are_sorted():
    result = induce(read_examples(str(GOLDEN / "examples.jsonl")), InductionConfig())
    text = render(result)
    assert text.index("% ---- open/1") < text.index("% ---- pick_up/2")


def _board(i, label, boarded_before, boarded_after, floor="f1"):
    state = [f"lift_at({floor})"] + (["boarded(p1)"] if boarded_before else [])
    after = [f"lift_at({floor})"] + (["boarded(p1)"] if boarded_after else [])
    return Example(f"b{i}", label, f"board({floor},p1)", state, ["origin(p1,f1)"], after)


def test_contradicted_labels_set_aside_but_real_no_ops_kept():
    from nesyc_cli.induction.labels import contradicted

    moves = [_board(i, 1, False, True) for i in range(3)]
    shown_failure = _board(3, 0, False, True)  # the passenger boarded: it did not fail
    no_change = _board(4, 1, False, False)  # nothing happened and it should have: it did not succeed
    no_op = _board(5, 1, True, True)  # boarding who is on board changes nothing, and may be legal
    assert contradicted([*moves, shown_failure, no_change, no_op]) == [3, 4]
    # where going again to where one is mostly fails, a "success" of it is taken for a failure
    failed_again = [_board(6 + i, 0, True, True) for i in range(2)]
    assert contradicted([*moves, no_op, *failed_again]) == [3]


def test_a_no_op_success_is_kept_where_the_no_op_failures_missed_another_condition():
    from nesyc_cli.induction.labels import contradicted

    moves = [_board(i, 1, False, True) for i in range(3)]
    no_op = _board(3, 1, True, True)
    # boarded already, and the lift elsewhere: each failed for the lift, as the changing successes show
    elsewhere = [_board(4 + i, 0, True, True, floor="f2") for i in range(2)]
    for example in elsewhere:
        example.action = "board(f1,p1)"
    assert contradicted([*moves, no_op, *elsewhere]) == []


def test_trust_labels_keeps_every_example(runner, tmp_path):
    examples = [_board(i, 1, False, True) for i in range(3)] + [_board(3, 0, False, True)]
    path = tmp_path / "ex.jsonl"
    path.write_text("".join(json.dumps(e.to_json()) + "\n" for e in examples))
    kept = runner.invoke(app, ["induce", str(path), "--trust-labels"])
    aside = runner.invoke(app, ["induce", str(path)])
    assert kept.exit_code == 0 and aside.exit_code == 0, aside.stderr
    assert "set_aside" not in kept.stdout
    assert "set_aside=1" in aside.stdout
    assert "set aside 1 examples whose next state contradicts their label: b3" in aside.stderr


def test_effects_of_all_schemas_in_one_solve_are_each_schemas_own():
    from nesyc_cli import scoring
    from nesyc_cli.formats.records import read_episodes
    from nesyc_cli.induction import effects
    from nesyc_cli.induction.lifting import Vocabulary, group_by_schema, variable_names
    from nesyc_cli.parsers import parse_episodes

    path = str(ROOT / "experiences" / "household_complete.jsonl")
    examples = parse_episodes(read_episodes(path), "facts", source_file=path)
    facts = scoring.ExampleSet(examples).facts
    jobs = []
    for schema, members in group_by_schema(examples).items():
        vocabulary = Vocabulary(schema, variable_names(schema, [examples[i] for i in members]))
        for i in members:
            vocabulary.add_example(examples[i])
        jobs.append((vocabulary, [(i, examples[i]) for i in members if examples[i].label]))
    settings = effects.EffectSettings()
    together = effects.learn_all(jobs, facts, settings)
    assert together == [effects.learn(v, positives, facts, settings) for v, positives in jobs]
    assert sum(len(learned) for learned in together) >= 10


def _loads(kinds_allowed=("truck", "van")):
    """load(C,V): fragile cargo rides only on a truck or a van, other cargo on anything; every vehicle
    kind has members of both sizes, so no size stands in for the kind."""
    vehicles = {f"{kind}_{i}": kind for kind in ("truck", "van", "boat", "cart") for i in (1, 2)}
    out = []
    for c in range(6):
        cargo, fragile = f"crate_{c}", c < 3
        for n, (vehicle, kind) in enumerate(sorted(vehicles.items())):
            size = "big" if (n + c) % 2 else "small"
            statics = [f"cargo({cargo})", f"vehicle({vehicle})", f"{kind}({vehicle})", f"{size}({vehicle})"]
            statics += [f"fragile({cargo})"] if fragile else [f"sturdy({cargo})"]
            label = int(not fragile or kind in kinds_allowed)
            state = [f"at({cargo},dock)", f"at({vehicle},dock)"]
            out.append(Example(f"l{c}_{n}", label, f"load({cargo},{vehicle})", state, sorted(statics)))
    return out


TYPES = {":- action(load(C,V),T), not cargo(C).", ":- action(load(C,V),T), not vehicle(V)."}


def test_a_type_of_one_argument_and_two_types_the_other_is_not():
    """No literal or pair separates the failures but one per excluded kind (`fragile(C), boat(V)`, ...):
    the learner writes the conjunction of three, a type of the cargo and the two kinds the vehicle is
    not, which also forbids a kind of vehicle it has never seen."""
    result = induce(_loads(), InductionConfig())
    texts = {r.text for r in result.rules if r.kind == "precondition"}
    assert texts == TYPES | {":- action(load(C,V),T), fragile(C), not truck(V), not van(V)."}
    assert result.summary["tpr"] == 1.0 and result.summary["fpr"] == 0.0
    plane = Example(
        "p", 0, "load(crate_0,plane_1)", [], ["cargo(crate_0)", "fragile(crate_0)", "vehicle(plane_1)"]
    )
    program = asp.Program([r.record for r in result.rules])
    assert not scoring.evaluate(program, scoring.ExampleSet([plane]))[0].admitted


def test_no_triple_where_a_pair_explains_the_failures():
    """Fragile cargo only on trucks: `fragile(C), not truck(V)` says it, and no third literal is added."""
    result = induce(_loads(("truck",)), InductionConfig())
    texts = {r.text for r in result.rules if r.kind == "precondition"}
    assert texts == TYPES | {":- action(load(C,V),T), fragile(C), not truck(V)."}


def test_an_action_without_arguments_learns_a_condition_on_what_is_held():
    """`drop` names nothing, so what the hand holds is the only thing its failures can be about."""
    examples = []
    for i in range(10):
        thing, glass = f"thing_{i}", i % 3 == 0
        statics = [f"item({thing})"] + ([f"glass({thing})"] if glass else [])
        examples.append(Example(f"d{i}", int(not glass), "drop", [f"holding({thing})"], statics))
    result = induce(examples, InductionConfig())
    texts = {r.text for r in result.rules if r.kind == "precondition"}
    assert texts == {":- action(drop,T), holds(holding(Y1),T), glass(Y1)."}


def test_a_failure_beside_a_success_with_another_grip_gives_the_grip_rule_not_a_ban():
    """In M a grasp of a new kind of object failed with a firm grip and succeeded with a light one (the
    agent varied the grip): too little support for the search, and the object's own types would ban
    every grip. The contrast names the failing grip's class, joined with the object's type."""
    grips = {"focus": [], "standard": ["firm_grip(standard)"], "power": ["firm_grip(power)"]}
    statics = [f"grip({g})" for g in grips] + [s for extra in grips.values() for s in extra]

    def grasp(i, label, obj, kind, grip, source="T"):
        state = ["gripper_open", f"clear({obj})"]
        after = [f"holding({obj})", f"clear({obj})"] if label else state
        things = [f"{kind}({obj})", f"object({obj})"]
        return Example(f"{source}{i}", label, f"grasp({obj},{grip})", state, statics + things, after, source)

    seed = [grasp(i, 1, f"c{i % 4}", "cube", g) for i, g in enumerate(list(grips) * 4)]
    seed += [grasp(20 + i, 0, f"b{i}", "box", g) for i, g in enumerate(grips)]
    seed += [grasp(30, 1, "c0", "cube", "focus", "T"), grasp(31, 0, "b0", "box", "standard", "T")]
    old = asp.load_rules(render(induce(seed, InductionConfig())), "<old>")
    memory = [grasp(0, 0, "d1", "disc", "standard", "M"), grasp(1, 1, "d1", "disc", "focus", "M")]
    texts = {r.text for r in asp.load_rules(render(induce(seed + memory, InductionConfig(), old=old))).rules}
    assert ":- action(grasp(O,G),T), disc(O), firm_grip(G)." in texts
    assert ":- action(grasp(O,G),T), disc(O)." not in texts


def test_a_refinement_keeps_an_old_effect_the_transitions_still_show(monkeypatch):
    """Placing adds `in(O,B)` only into a receptacle. A refinement learns effects anew, and only a few
    imprecise candidates get a condition (`effects.MAX_WEAK`): with new transitions other candidates can
    take those places. The old conditional effect, still right on every placement, stays."""
    from nesyc_cli.induction import effects

    def place(i, obj, where, receptacle, source="T"):
        state = [f"holding({obj})"]
        after = [f"in({obj},{where})"] if receptacle else [f"on({obj},{where})"]
        statics = [f"object({obj})", *([f"receptacle({where})"] if receptacle else [])]
        return Example(f"{source}{i}", 1, f"place({obj},{where})", state, statics, after, source)

    seed = [place(i, f"o{i}", "bin" if i % 2 else f"t{i}", bool(i % 2)) for i in range(8)]
    old = asp.load_rules(render(induce(seed, InductionConfig())), "<old>")
    kept = "holds(in(O,B),T+1) :- action(place(O,B),T), receptacle(B)."
    assert kept in {r.text for r in old.rules}
    monkeypatch.setattr(effects, "MAX_WEAK", 0)
    memory = [place(0, "o9", "bin", True, "M")]
    refined = asp.load_rules(render(induce(seed + memory, InductionConfig(), old=old)))
    assert kept in {r.text for r in refined.rules}
