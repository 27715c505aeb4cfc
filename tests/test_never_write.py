"""Rules the learner must never write (issue 16, part 2), each on the case that showed it.

- README's `nesyc refine household.lp run.jsonl`: effects over constants from an event in the same step
  (`holds(at(key_chain_1,garbage_can_1),T+1) :- action(clean(O,R),T), ...`, support 1), and a constraint
  that forbids an action outright (`:- action(toggle_on(O,R),T), O != R.`);
- `make run`'s failed episode: a fluent that happened to hold in every success (a plugged-in fridge).
"""

from nesyc_cli import asp, scoring
from nesyc_cli.formats.records import Example
from nesyc_cli.induction import InductionConfig, induce, render

STATICS = ["object(soap_bar_1)", "object(cloth_1)", "receptacle(sink_1)", "receptacle(garbage_can_1)"]
STATICS += ["receptacle(countertop_1)", "receptacle(toaster_1)"]


def _step(index, action, label, state, next_state=None, source="T", statics=STATICS):
    after = next_state if next_state is not None else state
    return Example(f"ep#{index}", label, action, sorted(state), sorted(statics), sorted(after), source=source)


def _rules(examples, old=None, **config) -> asp.Program:
    return asp.load_rules(render(induce(examples, InductionConfig(**config), old=old)))


def _clean_steps(exogenous: bool) -> list[Example]:
    """clean(O,R) makes O clean; in two of its steps the soap bar also falls into the garbage can."""
    out = []
    for i, (o, r) in enumerate([("cloth_1", "sink_1"), ("soap_bar_1", "sink_1"), ("cloth_1", "sink_1")]):
        state = {f"holding({o})", f"robot_at({r})", "at(key_chain_1,countertop_1)"}
        after = state | {f"is_clean({o})"}
        if exogenous and i < 2:
            after = (after - {"at(key_chain_1,countertop_1)"}) | {"at(key_chain_1,garbage_can_1)"}
        out.append(_step(i, f"clean({o},{r})", 1, state, after))
    out.append(_step(9, "clean(cloth_1,sink_1)", 0, {"robot_at(sink_1)", "at(key_chain_1,countertop_1)"}))
    return out


def _effects(rules: asp.Program, action: str) -> set[str]:
    return {r.text for r in rules.of_kind(asp.ADD, asp.DELETE) if r.action == action}


def test_a_change_over_none_of_the_actions_objects_is_not_its_effect():
    rules = _rules(_clean_steps(exogenous=True))
    assert _effects(rules, "clean") == {"holds(is_clean(O),T+1) :- action(clean(O,R),T)."}
    assert _effects(rules, "clean") == _effects(_rules(_clean_steps(exogenous=False)), "clean")


def test_a_single_observation_is_not_evidence_enough_for_an_effect_bound_through_the_state():
    """move_to(R) drops what the gripper held (Y1, bound by holds(holding(Y1),T)): seen once, it may be the
    block slipping on its own; seen twice, it is the action's. A change of R itself counts from once."""
    statics = ["receptacle(bowl_1)", "receptacle(plate_1)", "object(block_1)"]

    def move(i, r):
        state = {"holding(block_1)"}
        return _step(i, f"move_to({r})", 1, state, {f"above({r})"}, statics=statics)

    bound = "-holds(holding(Y1),T+1) :- action(move_to(R),T), holds(holding(Y1),T)."
    own = "holds(above(R),T+1) :- action(move_to(R),T)."
    once = _effects(_rules([move(0, "bowl_1")]), "move_to")
    assert own in once and bound not in once
    assert bound in _effects(_rules([move(0, "bowl_1"), move(1, "plate_1")]), "move_to")


def test_a_refinement_that_forbids_an_action_outright_is_refused():
    """The run log holds one failed toggle_on and nothing else of it: any constraint that rejects it
    rejects every toggle_on the data hold. The old rules stay as they were."""
    old = asp.load_rules(
        ":- action(toggle_on(O,R),T), not holds(robot_at(R),T).\n"
        "holds(is_on(O),T+1) :- action(toggle_on(O,R),T).\n"
    )
    failed = _step(0, "toggle_on(toaster_1,countertop_1)", 0, {"robot_at(countertop_1)"}, source="M")
    worked = _step(1, "go_to(sink_1)", 1, {"robot_at(countertop_1)"}, {"robot_at(sink_1)"}, source="M")
    again = _step(2, "go_to(countertop_1)", 1, {"robot_at(sink_1)"}, {"robot_at(countertop_1)"}, source="M")
    rules = _rules([failed, worked, again], old=old)
    toggle = {r.text for r in rules.of_kind(asp.PRECONDITION) if r.action == "toggle_on"}
    assert toggle == {":- action(toggle_on(O,R),T), not holds(robot_at(R),T)."}
    # without old rules (a fresh induce) the same failure is still explained, as before
    assert _rules([failed, worked, again]).of_kind(asp.PRECONDITION)


def _use_steps(successes: int, inexplicable: int) -> list[Example]:
    """use(O) succeeds on o1..oN; one failure has f(O) false; `inexplicable` failures look like successes."""
    objects = [f"o{i}" for i in range(successes + inexplicable + 1)]
    statics = [f"thing({o})" for o in objects]
    out = []
    for i, o in enumerate(objects):
        state = {f"f({x})" for x in objects if x != objects[-1]}
        if i < successes:
            out.append(_step(i, f"use({o})", 1, state, state | {f"used({o})"}, statics=statics))
        else:
            out.append(_step(i, f"use({o})", 0, state, statics=statics))
    return out


def test_a_fluent_literal_needs_significance_once_the_data_allow_it():
    """With two successes and one failure, `not f(X)` is accepted on its HI gain; with thirty successes and
    nine failures that nothing explains, the one failure it rejects is a coincidence (Fisher p = 0.25)."""
    rule = ":- action(use(X),T), not holds(f(X),T)."
    thin = {r.text for r in _rules(_use_steps(2, 0), evidence=False).of_kind(asp.PRECONDITION)}
    assert rule in thin
    plenty = {r.text for r in _rules(_use_steps(30, 9), evidence=False).of_kind(asp.PRECONDITION)}
    assert rule not in plenty


PLACE_STATICS = [
    "object(block_1)",
    "object(block_2)",
    "peg(peg_1)",
    "peg(peg_2)",
    "peg(peg_3)",
    "surface(table)",
]


def _placements(count: int = 24) -> list[Example]:
    """place(O,B) onto a peg, which must be clear, or onto the table, where `clear(table)` never holds; one
    peg in turn is covered."""
    examples = []
    for i in range(count):
        block, peg = f"block_{1 + i % 2}", f"peg_{1 + i % 3}"
        target = "table" if i % 2 else peg
        state = {f"holding({block})", *(f"clear(peg_{p})" for p in (1, 2, 3) if p != 1 + (i // 3) % 3)}
        if target != "table":
            state.add(f"clear({target})")
        after = (state - {f"holding({block})", f"clear({target})"}) | {f"on({block},{target})"}
        examples.append(_step(i, f"place({block},{target})", 1, state, after, statics=PLACE_STATICS))
    return examples


COVERED = {"holding(block_1)", "clear(peg_2)", "clear(peg_3)", "on(block_2,peg_1)"}


def test_a_literal_many_clean_successes_contradict_is_no_precondition():
    """The tabletop's `:- place(O,B), not holds(clear(B),T).`: onto a peg, `clear(peg)` held every time and
    varied, but 12 placements onto the table, where `clear(table)` never holds, succeeded all the same.
    Merged into one witness those 12 looked like one mislabelled success; each is a contradiction."""
    examples = [*_placements(), _step(30, "place(block_1,peg_1)", 0, COVERED, statics=PLACE_STATICS)]
    rules = asp.load_rules(render(induce(examples, InductionConfig())))
    texts = {r.text for r in rules.of_kind(asp.PRECONDITION)}
    assert ":- action(place(O,B),T), not holds(clear(B),T)." not in texts
    results = scoring.evaluate(rules, scoring.ExampleSet(examples))
    assert all(r.admitted for r, e in zip(results, examples, strict=True) if e.label)


def test_a_literal_that_holds_wherever_its_argument_has_a_type_is_a_precondition_of_that_type():
    """No failure shows it, and the table's placements contradict `clear(B)`, but every placement onto a peg
    had it, though other pegs were often covered: the learner writes it guarded by `peg(B)`. The rules
    admit every placement the data hold and refuse one onto a covered peg."""
    examples = _placements()
    rules = asp.load_rules(render(induce(examples, InductionConfig())))
    texts = {r.text for r in rules.of_kind(asp.PRECONDITION)}
    assert ":- action(place(O,B),T), peg(B), not holds(clear(B),T)." in texts
    covered = _step(30, "place(block_1,peg_1)", 1, COVERED, statics=PLACE_STATICS)
    results = scoring.evaluate(rules, scoring.ExampleSet([*examples, covered]))
    assert [r.admitted for r in results] == [True] * len(examples) + [False]
