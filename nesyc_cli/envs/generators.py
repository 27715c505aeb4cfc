"""Seeded scene, task and precondition-shift generators, configured by `envs/<env>/env.yaml`.

Every draw comes from the numpy Generator passed in (the env's `np_random`), over sorted candidates,
so one seed gives one episode on every machine.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from collections.abc import Set as AbstractSet
from dataclasses import dataclass, field, replace

import numpy as np

from nesyc_cli.envs.pddl_engine import Domain, Effect, Lit, Problem, split_atom
from nesyc_cli.errors import EnvError
from nesyc_cli.templates import SLOT, fill_slots, to_display


def kind(constant: str) -> str:
    """`mug_2` -> `mug`; constants without a number are their own kind."""
    return re.sub(r"_\d+$", "", constant)


def choice(rng: np.random.Generator, items: list):
    if not items:
        raise EnvError("nothing to choose from")
    return items[int(rng.integers(len(items)))]


def count(rng: np.random.Generator, bounds) -> int:
    lo, hi = (bounds, bounds) if isinstance(bounds, int) else bounds
    return int(rng.integers(lo, hi + 1))


@dataclass
class Scene:
    objects: dict[str, str]  # constant -> PDDL type
    init: set[str]  # statics and fluents
    room: str = ""


@dataclass
class TaskSpec:
    task_type: str
    binding: dict[str, str]
    goal: list[str]
    slots: list[str] = field(default_factory=list)


# ---------------------------------------------------------------- scenes


def scene_generator(config: dict, rng: np.random.Generator) -> Scene:
    """Rooms with receptacles and objects (household, virtualhome)."""
    room_name = choice(rng, sorted(config["rooms"]))
    room = config["rooms"][room_name]
    objects: dict[str, str] = {}
    init = set(config.get("agent_init", []))
    receptacles = _instances(room["receptacles"], rng)
    items = _instances(room["objects"], rng)
    pool = sorted(room["objects"])
    while len(items) < room.get("min_objects", 0):
        extra = choice(rng, pool)
        items.append(f"{extra}_{1 + sum(kind(i) == extra for i in items)}")
    kinds = config["receptacles"] | config["objects"]
    places = [r for r in receptacles if kind(r) in room.get("places", sorted(room["receptacles"]))]
    for name in receptacles:
        objects[name] = config.get("receptacle_type", "receptacle")
    for name in sorted(items):
        objects[name] = config.get("object_type", "item")
    for name in receptacles + sorted(items):
        spec = kinds[kind(name)] or {}
        init.update(f"{p}({name})" for p in spec.get("statics", []))
        for fluent, chance in sorted((spec.get("init") or {}).items()):
            if rng.random() < chance:
                init.add(f"{fluent}({name})")
    placement = config.get("placement", {})
    for name in sorted(items):
        own = (kinds[kind(name)] or {}).get("places")
        where = [r for r in receptacles if kind(r) in own] if own else []
        where = where or [r for r in places if _can_hold(placement, r, init)] or places
        target = choice(rng, where)
        init.add(fill_slots(_place_predicate(placement, target, init), {"o": name, "r": target}))
    if config.get("room_type"):
        objects[room_name] = config["room_type"]
        for name in receptacles + sorted(items):
            init.add(fill_slots(config["room_relation"], {"x": name, "room": room_name}))
    for rel in config.get("relations", []):
        targets = [r for r in receptacles if kind(r) == rel["b"]]
        for a in [r for r in receptacles if kind(r) == rel["a"]]:
            if targets:
                init.add(f"{rel['pred']}({a},{choice(rng, targets)})")
    return Scene(objects, init, room_name)


def _place_predicate(placement: dict, receptacle: str, init: set[str]) -> str:
    for rule in placement.get("rules", []):
        if fill_slots(rule["if"], {"r": receptacle}) in init:
            return rule["atom"]
    return placement.get("default", "at({o},{r})")


def _can_hold(placement: dict, receptacle: str, init: set[str]) -> bool:
    needs = placement.get("requires_any")
    return not needs or any(fill_slots(n, {"r": receptacle}) in init for n in needs)


def _instances(counts: dict, rng: np.random.Generator) -> list[str]:
    out: list[str] = []
    for name in sorted(counts):
        out.extend(f"{name}_{i}" for i in range(1, count(rng, counts[name]) + 1))
    return out


def grid_generator(config: dict, rng: np.random.Generator) -> Scene:
    """A grid world with items at cells and hypothetical items to craft (crafting)."""
    rows, cols = count(rng, config["grid"]["rows"]), count(rng, config["grid"]["cols"])
    cells = [f"loc_{r}_{c}" for r in range(rows) for c in range(cols)]
    objects = {cell: config["grid"]["type"] for cell in cells}
    init = set(config.get("agent_init", []))
    init.add(fill_slots(config["grid"]["agent_at"], {"l": choice(rng, cells)}))
    for item_kind, spec in sorted(config["items"].items()):
        for i in range(count(rng, spec["count"])):
            name = f"{item_kind}_{i}"
            objects[name] = spec["type"]
            binding = {"o": name, "l": choice(rng, cells)}
            init.update(fill_slots(p, binding) for p in spec.get("init", []))
    return Scene(objects, init)


GENERATORS = {"scene": scene_generator, "grid": grid_generator}


# ---------------------------------------------------------------- tasks


def sample_task(
    config: dict,
    scene: Scene,
    types_of,
    rng: np.random.Generator,
    known: set[str],
    avoid: list[str] | None = None,
) -> TaskSpec | None:
    """A task whose goal does not hold in `known` (facts and statics); None when none fits."""
    tasks = config["tasks"]
    order = [sorted(tasks)[i] for i in rng.permutation(len(tasks))]
    for name in order:
        for _ in range(8):
            binding = _bind_slots(tasks[name]["slots"], scene, types_of, known, rng)
            if binding is None:
                break
            goal = [fill_slots(g, binding) for g in tasks[name]["goal"]]
            if all(g in known for g in goal) or sorted(goal) == sorted(avoid or []):
                continue
            return TaskSpec(name, binding, goal, list(tasks[name]["slots"]))
    return None


def _bind_slots(slots: dict, scene: Scene, types_of, known: set[str], rng) -> dict[str, str] | None:
    binding: dict[str, str] = {}
    for slot, spec in slots.items():
        pool = []
        for c in sorted(scene.objects):
            if spec.get("type") and spec["type"] not in types_of(c) or c in binding.values():
                continue
            trial = binding | {slot: c}
            if not all(fill_slots(w, trial) in known for w in spec.get("where", [])):
                continue
            if any(
                fill_slots(w, trial) in known for w in spec.get("unless", []) + spec.get("not_holding", [])
            ):
                continue
            if "same_kind" in spec and kind(c) != kind(binding[spec["same_kind"]]):
                continue
            pool.append(c)
        if not pool:
            return None
        binding[slot] = choice(rng, pool)
    return binding


def instruction_text(
    templates, task: TaskSpec, goal_patterns: list[str], objects: list[str], rng: np.random.Generator
) -> str:
    """One of the instruction templates (or paraphrases) whose goal is this task's goal."""
    fitting = [t for t in templates.instructions if sorted(t.goal) == sorted(goal_patterns)]
    if not fitting:
        raise EnvError(f"{templates.source}: no instruction template has goal {goal_patterns}")
    return phrasing_text(choice(rng, fitting).pattern, task, objects)


def phrasing_text(pattern: str, task: TaskSpec, objects: list[str]) -> str:
    """A phrasing with the task's constants named as a person would: "the mug" when it is the only one."""
    kinds = [kind(o) for o in objects]
    names = {
        slot: (to_display(kind(c)) if kinds.count(kind(c)) == 1 and kind(c) != c else to_display(c))
        for slot, c in task.binding.items()
    }
    return fill_slots(pattern, names)


# ---------------------------------------------------------------- rule shifts


def parse_literal(text: str) -> Lit:
    """`not is_locked(?r)` -> Lit("is_locked", ("?r",), False)."""
    text = text.strip()
    positive = not text.startswith("not ")
    body = re.sub(r"\?([A-Za-z_]\w*)", r"V__\1", text if positive else text[4:])
    pred, args = split_atom(body)
    return Lit(pred, tuple("?" + a[3:] if a.startswith("V__") else a for a in args), positive)


def _literals(spec: dict, key: str) -> dict[str, list[Lit]]:
    return {
        action: [parse_literal(p) for p in items] for action, items in sorted((spec.get(key) or {}).items())
    }


def shifted_domain(domain: Domain, spec: dict) -> Domain:
    """The domain with a shift's rules: added preconditions (over fluents or statics), removed
    preconditions (the old rules become over-cautious) and added effects."""
    added, removed, effects = (
        _literals(spec, k) for k in ("preconditions", "remove_preconditions", "effects")
    )
    unknown = (set(added) | set(removed) | set(effects)) - set(domain.schemas)
    if unknown:
        raise EnvError(f"a rule shift names unknown actions: {', '.join(sorted(unknown))}")
    schemas = {}
    for name, schema in domain.schemas.items():
        pre = tuple(lit for lit in schema.pre if lit not in removed.get(name, ()))
        pre += tuple(lit for lit in added.get(name, ()) if lit not in pre)
        extra = tuple(Effect(lit) for lit in effects.get(name, ()) if Effect(lit) not in schema.effects)
        schemas[name] = replace(schema, pre=pre, effects=schema.effects + extra)
    return replace(domain, schemas=schemas)


def _matches(pattern: str, constant: str, facts: AbstractSet[str]) -> set[str]:
    """Facts of `pattern` with {x} = constant; any other slot matches any argument."""
    parts = SLOT.split(pattern)  # text, slot name, text, ...
    regex = "".join(
        re.escape(part) if i % 2 == 0 else (re.escape(constant) if part == "x" else "[^,()]+")
        for i, part in enumerate(parts)
    )
    return {f for f in facts if re.fullmatch(regex, f)}


def shift_pool(
    spec: dict,
    scene: Scene,
    facts: AbstractSet[str] | None = None,
    statics: AbstractSet[str] | None = None,
    goal: Sequence[str] = (),
) -> list[str]:
    """Constants a shift's setup could change (before a task is drawn, judged on the scene alone)."""
    if "setup" not in spec:
        return ["*"]
    setup = spec["setup"]
    pattern = setup.get("add") or setup.get("remove")
    adding = "add" in setup
    facts = scene.init if facts is None else facts
    known = set(facts) | set(statics or ())
    goal_constants = {a for g in goal for a in split_atom(g)[1]}
    return [
        c
        for c in sorted(scene.objects)
        if not (setup.get("avoid_goal") and c in goal_constants)
        and not (setup.get("goal_only") and c not in goal_constants)
        and all(fill_slots(w, {"x": c}) in known for w in setup.get("where", []))
        and not any(fill_slots(w, {"x": c}) in known for w in setup.get("unless", []))
        and ("kinds" not in setup or kind(c) in setup["kinds"])
        and bool(_matches(pattern, c, facts)) != adding
    ]


def shift_setup(
    spec: dict,
    scene: Scene,
    facts: AbstractSet[str],
    statics: AbstractSet[str],
    prefer: list[str],
    goal: list[str],
    rng: np.random.Generator,
) -> tuple[set[str], set[str], list[str]]:
    """Fluents to add and to remove so that the shift matters, and the constants affected."""
    if "setup" not in spec:
        return set(), set(), []
    setup = spec["setup"]
    pattern = setup.get("add") or setup.get("remove")
    pool = shift_pool(spec, scene, facts, statics, goal)
    if not pool:
        return set(), set(), []
    shuffled = [pool[i] for i in rng.permutation(len(pool))]
    ranked = [c for c in shuffled if c in prefer] + [c for c in shuffled if c not in prefer]
    chosen = sorted(ranked[: count(rng, setup.get("count", 1))])
    if "add" in setup:
        return {fill_slots(pattern, {"x": c}) for c in chosen}, set(), chosen
    return set(), set().union(*(_matches(pattern, c, facts) for c in chosen)), chosen


def problem_of(scene: Scene, goal: list[str], name: str) -> Problem:
    return Problem(name, dict(scene.objects), set(scene.init), list(goal))
