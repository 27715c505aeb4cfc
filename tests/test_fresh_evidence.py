"""Refinement when working memory M's fresh failures are thin evidence (issues 12, 14, 16;
`induction/possibility.py`): the seed set T's successes weigh as old evidence once M saw the action only
fail, no constraint leaves the action impossible everywhere, and one failure does not ban an object
along an argument it never varied."""

from nesyc_cli import asp, scoring
from nesyc_cli.formats.records import Example
from nesyc_cli.induction import InductionConfig, induce, render
from nesyc_cli.induction.search import Objective

CRAFT_STATICS = ["agent(steve)", "log(log_1)", "log(log_2)", "product(p_1)", "product(p_2)", "stick(stick_1)"]


def _example(i, action, label, state, statics, source="T") -> Example:
    return Example(
        f"ep{i}#{source}", label, action, sorted(state), sorted(statics), sorted(state), source=source
    )


def _refine(seed_set: list[Example], memory: list[Example], old: asp.Program | None = None) -> asp.Program:
    old = old or asp.load_rules(render(induce(seed_set, InductionConfig())))
    return asp.load_rules(render(induce(seed_set + memory, InductionConfig(lam=0.3), old=old)))


def _constraints(rules: asp.Program, action: str) -> set[str]:
    return {r.text for r in rules.of_kind(asp.PRECONDITION) if r.action == action}


def _admitted(rules: asp.Program, example: Example) -> bool:
    return scoring.evaluate(rules, scoring.ExampleSet([example]))[0].admitted


def test_working_memory_that_saw_an_action_only_fail_keeps_its_share_of_the_true_positive_rate():
    """f_TPR's M term over no M success is vacuously 1, not dropped: blocking all three of T's successes
    costs α·λ, not α, so fresh failures can outweigh successes of a world that may have changed."""
    seed_set = [_example(i, "a(x)", 1, [], []) for i in range(3)]
    memory = [_example(i, "a(x)", 0, [], [], source="M") for i in range(2)]
    value = Objective(seed_set + memory, alpha=0.5, lam=0.3).value
    assert list(value[:3]) == [-0.5 * 0.3 / 3] * 3
    assert list(Objective(seed_set, alpha=0.5, lam=0.3).value) == [-0.5 / 3] * 3


CRAFT_RULES = """
:- action(craft(A,P,L),T), not agent(A).
:- action(craft(A,P,L),T), not holds(inventory(L),T).
:- action(craft(A,P,L),T), not holds(new(P),T).
:- action(craft(A,P,L),T), not log(L).
:- action(craft(A,P,L),T), not product(P).
"""


def _crafting() -> tuple[list[Example], list[Example]]:
    """craft(A,P,L) turns log L into product P: T saw it succeed with hands free, and once saw a stick
    held with a log at hand. Then the world changed: crafting needs something held, and M saw three
    failures with hands free. Every literal of those failures also held in T's successes."""
    seed_set, i = [], 0
    for product in ("p_1", "p_2"):
        for log in ("log_1", "log_2"):
            ready = {"handsfree(steve)", f"inventory({log})", f"new({product})"}
            seed_set.append(_example(i, f"craft(steve,{product},{log})", 1, ready, CRAFT_STATICS))
            seed_set.append(
                _example(
                    i + 1, f"craft(steve,{product},{log})", 0, ready - {f"inventory({log})"}, CRAFT_STATICS
                )
            )
            seed_set.append(
                _example(
                    i + 2, f"craft(steve,{product},{log})", 0, ready - {f"new({product})"}, CRAFT_STATICS
                )
            )
            i += 3
    # hands were free in nearly every state T saw: no evidence that crafting needs them free
    for j, extra in enumerate(["log_1", "log_2", "p_1", "p_2", "stick_1", "steve"]):
        state = {"handsfree(steve)", "inventory(log_1)", "inventory(log_2)", "new(p_1)", "new(p_2)"}
        seed_set.append(_example(i + j, f"look({extra})", 1, state, CRAFT_STATICS))
    held = {"equipped(stick_1,steve)", "inventory(log_1)", "new(p_1)"}
    seed_set.append(_example(i + 9, "recall(steve,stick_1)", 1, held, CRAFT_STATICS))
    failed = {"handsfree(steve)", "inventory(log_1)", "new(p_1)"}
    memory = [_example(j, "craft(steve,p_1,log_1)", 0, failed, CRAFT_STATICS, source="M") for j in range(3)]
    return seed_set, memory


def test_fresh_failures_of_an_action_t_saw_succeed_teach_the_precondition_a_shift_added():
    seed_set, memory = _crafting()
    rules = _refine(seed_set, memory, asp.load_rules(CRAFT_RULES))
    craft = _constraints(rules, "craft")
    assert any("holds(handsfree(" in text and "not holds(handsfree(" not in text for text in craft), craft
    # nothing that forbids crafting in every state: a comparison of its arguments, or a precondition negated
    assert not any(
        "!=" in text or "holds(new(P),T)." in text.replace("not holds(new(P),T).", "") for text in craft
    )
    ready = _example(
        99,
        "craft(steve,p_1,log_1)",
        1,
        {"equipped(stick_1,steve)", "inventory(log_1)", "new(p_1)"},
        CRAFT_STATICS,
    )
    assert _admitted(rules, ready) and not _admitted(rules, memory[0])


GRASP_STATICS = ["object(c_1)", "cube(c_1)", "object(b_1)", "block(b_1)", "object(d_1)", "disc(d_1)"]
GRASP_STATICS += ["grip(soft)", "gentle(soft)", "grip(firm)", "firm(firm)"]


def _grasps(failed_grips: list[str]) -> tuple[list[Example], list[Example]]:
    """T grasped a cube and a block with every grip, and failed only where something lay on them; M grasped the disc,
    which T never showed, and saw it fail with `failed_grips`."""
    seed_set, i = [], 0
    for cube in ("c_1", "b_1"):
        for grip in ("soft", "firm"):
            seed_set.append(
                _example(i, f"grasp({cube},{grip})", 1, {f"clear({cube})", "open"}, GRASP_STATICS)
            )
            seed_set.append(_example(i + 1, f"grasp({cube},{grip})", 0, {"open"}, GRASP_STATICS))
            i += 2
    state = {"clear(d_1)", "open"}
    memory = [
        _example(j, f"grasp(d_1,{g})", 0, state, GRASP_STATICS, source="M")
        for j, g in enumerate(failed_grips)
    ]
    return seed_set, memory


def test_one_fresh_failure_does_not_ban_an_object_along_an_argument_it_never_varied():
    """After grasp(d_1,firm) failed once, `:- action(grasp(O,G),T), disc(O).` would forbid every grip on
    the disc though one was tried; the gentle grip stays admitted, to be tried next."""
    seed_set, memory = _grasps(["firm"])
    rules = _refine(seed_set, memory)
    assert not any("disc(O)" in text for text in _constraints(rules, "grasp"))
    assert _admitted(rules, _example(99, "grasp(d_1,soft)", 1, {"clear(d_1)", "open"}, GRASP_STATICS))


def test_once_every_grip_failed_the_disc_may_be_banned():
    seed_set, memory = _grasps(["firm", "soft"])
    rules = _refine(seed_set, memory)
    assert not _admitted(rules, _example(99, "grasp(d_1,soft)", 1, {"clear(d_1)", "open"}, GRASP_STATICS))
    assert _admitted(rules, _example(98, "grasp(c_1,soft)", 1, {"clear(c_1)", "open"}, GRASP_STATICS))


def _opening() -> tuple[list[Example], list[Example]]:
    """T: 600 tries of open(O) on ten containers; the successes all but one in ten holding something (the
    expert's habit), the failures all on open ones. M: a closed, locked one fails with free hands."""
    statics = [f"container(c_{i})" for i in range(10)]
    seed_set = []
    for i in range(600):
        box, label = f"c_{i % 10}", i % 2
        state = {f"closed({box})"} if label else set()
        state |= {"hand_empty"} if (i // 2) % 10 == 0 or not label else {"holding(cup_1)"}
        seed_set.append(_example(i, f"open({box})", label, state, statics))
    fresh = _example(600, "open(c_3)", 0, {"closed(c_3)", "locked(c_3)", "hand_empty"}, statics, "M")
    return seed_set, [fresh]


def test_a_refinement_starts_from_what_the_rules_in_use_got_wrong():
    """virtualhome low seed 0 episode 1: a locked cabinet would not open. The first batch of 64 of 301
    examples (here 601) did not hold that failure, so `locked` never entered the pool, and `holds(hand_empty,T)`,
    from T's failures, blocked it instead, at the price of every success with free hands (T's successes
    of a stale action weigh little): the agent then grabbed a plate before each container it opened.
    Algorithm 1 starts from the rules in use, whose feedback (the failure they admitted) leads the batch."""
    seed_set, memory = _opening()
    old = asp.load_rules(render(induce(seed_set, InductionConfig())))
    assert _constraints(old, "open") >= {":- action(open(C),T), not holds(closed(C),T)."}
    rules = _refine(seed_set, memory, old)
    new = _constraints(rules, "open") - _constraints(old, "open")
    assert new == {":- action(open(C),T), holds(locked(C),T)."}


def _picking() -> tuple[list[Example], list[Example]]:
    """T: logs and grass picked up alike, failures where nothing lies. M, after a shift (logs too heavy):
    grass is picked up, every log fails."""
    items = [f"log_{i}" for i in range(5)] + [f"grass_{i}" for i in range(5)]
    statics = [f"moveable({m})" for m in items]
    seed_set = []
    for i, item in enumerate(items * 3):
        kind = {f"is{item.split('_')[0]}({item})"}
        seed_set.append(_example(i, f"pick({item})", 1, {f"lying({item})"} | kind, statics))
        seed_set.append(_example(100 + i, f"pick({item})", 0, kind, statics))
    memory = [_example(200, "pick(grass_1)", 1, {"lying(grass_1)", "isgrass(grass_1)"}, statics, "M")]
    memory += [
        _example(201 + i, f"pick(log_{i})", 0, {f"lying(log_{i})", f"islog(log_{i})"}, statics, "M")
        for i in range(3)
    ]
    return seed_set, memory


def test_fresh_failures_outweigh_old_successes_that_no_success_in_memory_backs():
    """crafting low seed 1 episode 1 (craft_in_place: logs can no longer be picked up): M saw grass picked
    up, so pick is not stale, and T's log picks made `holds(islog(M),T)` impure (18 blocked, 3 of them
    failures): nothing was learned and the agent tried the log for the rest of the episode. A constraint
    that explains every fresh failure and blocks no success M saw is counted without T's successes."""
    seed_set, memory = _picking()
    rules = _refine(seed_set, memory)
    assert _admitted(rules, memory[0])
    assert not any(_admitted(rules, m) for m in memory[1:])


PUT_STATICS = ["thing(s_1)", "thing(m_1)", "thing(m_2)", "box(c_1)", "box(c_2)", "box(c_3)"]
PUT_RULES = """
:- action(put(O,R),T), not holds(holding(O),T).
:- action(put(O,R),T), holds(is_clean(O),T).
"""


def test_a_carried_over_constraint_gives_way_to_a_better_explanation_of_the_same_failures():
    """A put failed twice with a clean sponge into a closed box, and the constraint in use blames the
    sponge. Then the box was opened and the clean sponge went in: the closed box explains both failures
    and blocks no success, so it replaces the constraint carried over, which blocks that success."""
    seed_set = [
        _example(i, f"put({o},{r})", 1, {f"holding({o})"}, PUT_STATICS)
        for i, (o, r) in enumerate([("m_1", "c_2"), ("m_2", "c_3"), ("m_1", "c_3"), ("m_2", "c_2")])
    ]
    seed_set += [_example(9, "put(m_1,c_2)", 0, set(), PUT_STATICS)]
    failed = {"holding(s_1)", "is_clean(s_1)", "is_closed(c_1)"}
    memory = [_example(j, "put(s_1,c_1)", 0, failed, PUT_STATICS, source="M") for j in range(2)]
    memory.append(_example(5, "put(s_1,c_1)", 1, failed - {"is_closed(c_1)"}, PUT_STATICS, source="M"))
    rules = _refine(seed_set, memory, asp.load_rules(PUT_RULES))
    put = _constraints(rules, "put")
    assert ":- action(put(O,R),T), holds(is_closed(R),T)." in put, put
    assert ":- action(put(O,R),T), holds(is_clean(O),T)." not in put
    assert _admitted(rules, memory[2]) and not _admitted(rules, memory[0])
