"""Planning problems of growing size for the planner benchmark, from generators of our own.

Each generator returns a pddl_engine.Problem of a domain in envs/planning/ (blocksworld, gripper,
logistics, miconic, sokoban) or of the household env (its scenes scaled by k, with m objects to move).
Every draw comes from the `random.Random` passed in, so a seed gives the same problems.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass, replace

from nesyc_cli.envs.pddl_engine import Problem


@dataclass(frozen=True)
class Generated:
    domain: str  # a domain of envs/planning/, or "household"
    size: str  # the generator's parameters, e.g. "blocks=8"
    problem: Problem
    label: str = ""  # a problem's name where it stands for one named elsewhere (TABLE)


def random_towers(blocks: list[str], rng: random.Random) -> list[list[str]]:
    """The blocks shuffled into towers, bottom first."""
    order = blocks[:]
    rng.shuffle(order)
    towers: list[list[str]] = []
    for b in order:
        if towers and rng.random() < 0.6:
            rng.choice(towers).append(b)
        else:
            towers.append([b])
    return towers


def tower_facts(towers: list[list[str]]) -> list[str]:
    """Blocksworld facts of the towers: ontable, on and clear."""
    facts = []
    for tower in towers:
        facts.append(f"ontable({tower[0]})")
        facts += [f"on({upper},{lower})" for lower, upper in zip(tower, tower[1:], strict=False)]
        facts.append(f"clear({tower[-1]})")
    return facts


def blocksworld(n: int, rng: random.Random) -> Generated:
    """n blocks in random towers, to be rebuilt into other random towers (the goal's on/2 atoms)."""
    blocks = [f"b{i}" for i in range(n)]
    while True:
        init = {*tower_facts(random_towers(blocks, rng)), "handempty"}
        goal = sorted(a for a in tower_facts(random_towers(blocks, rng)) if a.startswith("on("))
        if goal and not set(goal) <= init:
            break
    return Generated(
        "blocksworld", f"blocks={n}", Problem(f"bw{n}", dict.fromkeys(blocks, "block"), init, goal)
    )


def gripper(n: int, rng: random.Random) -> Generated:
    """The classic gripper task: n balls in one room, all to be carried to the other."""
    balls = [f"ball{i}" for i in range(n)]
    objects = {"rooma": "room", "roomb": "room", "left": "gripper", "right": "gripper"}
    objects |= dict.fromkeys(balls, "ball")
    init = {"at_robby(rooma)", "free(left)", "free(right)"} | {f"at({b},rooma)" for b in balls}
    return Generated(
        "gripper", f"balls={n}", Problem(f"gripper{n}", objects, init, [f"at({b},roomb)" for b in balls])
    )


def logistics(cities: int, packages: int, rng: random.Random) -> Generated:
    """Cities with an airport and one other place each, a truck per city, one airplane, random packages."""
    objects: dict[str, str] = {"apn1": "airplane"}
    init: set[str] = set()
    places = []
    for c in range(1, cities + 1):
        objects |= {f"cit{c}": "city", f"apt{c}": "airport", f"pos{c}": "location", f"tru{c}": "truck"}
        init |= {
            f"in_city(apt{c},cit{c})",
            f"in_city(pos{c},cit{c})",
            f"at(tru{c},{rng.choice(['apt', 'pos'])}{c})",
        }
        places += [f"apt{c}", f"pos{c}"]
    init.add(f"at(apn1,apt{rng.randint(1, cities)})")
    goal = []
    for p in range(1, packages + 1):
        start, end = rng.sample(places, 2)
        objects[f"obj{p}"] = "package"
        init.add(f"at(obj{p},{start})")
        goal.append(f"at(obj{p},{end})")
    return Generated(
        "logistics",
        f"cities={cities},packages={packages}",
        Problem(f"log{cities}-{packages}", objects, init, goal),
    )


def miconic(floors: int, passengers: int, rng: random.Random) -> Generated:
    """An elevator over `floors` floors serving passengers with random origins and destinations."""
    names = [f"f{i}" for i in range(floors)]
    objects = dict.fromkeys(names, "floor")
    init = {f"above({a},{b})" for i, a in enumerate(names) for b in names[i + 1 :]}
    init.add(f"lift_at({rng.choice(names)})")
    goal = []
    for p in range(passengers):
        start, end = rng.sample(names, 2)
        objects[f"p{p}"] = "passenger"
        init |= {f"origin(p{p},{start})", f"destin(p{p},{end})"}
        goal.append(f"served(p{p})")
    return Generated(
        "miconic",
        f"floors={floors},passengers={passengers}",
        Problem(f"mic{floors}-{passengers}", objects, init, goal),
    )


_DIRECTIONS = {"dir_up": (-1, 0), "dir_down": (1, 0), "dir_left": (0, -1), "dir_right": (0, 1)}


def sokoban(side: int, stones: int, pulls: int, rng: random.Random) -> Generated:
    """An open side x side room; stones start on their goals and are pulled backwards `pulls` times by a
    random walk, so the task (push them back) is solvable by construction."""
    cells = [(r, c) for r in range(side) for c in range(side)]
    name = {cell: f"pos_{cell[0]}_{cell[1]}" for cell in cells}
    goals = rng.sample(cells, stones)
    stone_at = {f"stone{i}": cell for i, cell in enumerate(goals)}
    robot = rng.choice([c for c in cells if c not in goals])
    for _ in range(pulls * 4):
        dr, dc = rng.choice(list(_DIRECTIONS.values()))
        ahead, back = (robot[0] + dr, robot[1] + dc), (robot[0] - dr, robot[1] - dc)
        if back not in name or back in stone_at.values():
            continue
        pulled = [s for s, at in stone_at.items() if at == ahead]
        if pulled and rng.random() < 0.7:
            stone_at[pulled[0]] = robot
        robot = back
    objects = {name[c]: "location" for c in cells} | dict.fromkeys(_DIRECTIONS, "direction")
    objects |= dict.fromkeys(stone_at, "stone")
    occupied = set(stone_at.values()) | {robot}
    init = {f"at_robot({name[robot]})"} | {f"at({s},{name[c]})" for s, c in stone_at.items()}
    init |= {f"clear({name[c]})" for c in cells if c not in occupied}
    init |= {f"is_goal({name[c]})" if c in goals else f"is_nongoal({name[c]})" for c in cells}
    init |= {f"at_goal({s})" for s, c in stone_at.items() if c in goals}
    for (r, c), (d, (dr, dc)) in ((cell, move) for cell in cells for move in _DIRECTIONS.items()):
        if (r + dr, c + dc) in name:
            init.add(f"move_dir({name[(r, c)]},{name[(r + dr, c + dc)]},{d})")
    goal = [f"at_goal({s})" for s in stone_at]
    return Generated(
        "sokoban",
        f"side={side},stones={stones},pulls={pulls}",
        Problem(f"sok{side}-{stones}-{pulls}", objects, init, goal),
    )


def household(k: int, m: int, rng: random.Random) -> Generated:
    """A household kitchen with k times the receptacles and objects, and m objects to move elsewhere."""
    import numpy as np

    from nesyc_cli.envs import text
    from nesyc_cli.envs.generators import scene_generator

    config = dict(text.load_world("household").config)
    room = dict(config["rooms"]["kitchen"])
    room["receptacles"] = {r: [lo * k, hi * k] for r, (lo, hi) in room["receptacles"].items()}
    room["objects"] = {o: [lo * k, hi * k] for o, (lo, hi) in room["objects"].items()}
    room["min_objects"] = room.get("min_objects", 0) * k
    config["rooms"] = {"kitchen": room}
    scene = scene_generator(config, np.random.default_rng(rng.randrange(2**32)))
    init = set(scene.init) | {f"robot_at({_first_receptacle(scene)})"}
    items = sorted(o for o in scene.objects if f"pickupable({o})" in init)
    receptacles = sorted(o for o, t in scene.objects.items() if t == "receptacle")
    goal = []
    for item in rng.sample(items, m):
        here = {a for a in init if a.startswith(f"at({item},")}
        goal.append(rng.choice([f"at({item},{r})" for r in receptacles if f"at({item},{r})" not in here]))
    return Generated(
        "household", f"k={k},m={m}", Problem(f"house{k}-{m}", dict(scene.objects), init, sorted(goal))
    )


def _first_receptacle(scene) -> str:
    return sorted(o for o, t in scene.objects.items() if t == "receptacle")[0]


SUITE: dict[str, tuple[Callable[..., Generated], list[tuple[int, ...]]]] = {
    "blocksworld": (blocksworld, [(4,), (6,), (8,), (10,)]),
    "gripper": (gripper, [(2,), (4,), (6,), (8,)]),
    "logistics": (logistics, [(2, 1), (2, 2), (2, 3), (3, 3)]),
    "miconic": (miconic, [(3, 2), (4, 3), (5, 4), (6, 5)]),
    "sokoban": (sokoban, [(4, 1, 4), (5, 1, 8), (5, 2, 8), (6, 2, 12)]),
    "household": (household, [(1, 1), (1, 2), (1, 4), (2, 3), (4, 1), (8, 1), (8, 2)]),
}


def suite(
    seed: int = 0,
    domains: tuple[str, ...] = tuple(SUITE),
    sizes: dict[str, list[tuple[int, ...]]] | None = None,
) -> list[Generated]:
    """The benchmark's problems, in growing size per domain (`sizes` replaces a domain's sizes)."""
    out = []
    for name in domains:
        generate, default = SUITE[name]
        rng = random.Random(f"{seed}:{name}")
        out += [generate(*size, rng) for size in (sizes or {}).get(name, default)]
    return out


# The problems of issue #17's tables (label: domain, generator size, draw), at the sizes and plan lengths
# there: gripper prob03 is the IPC shape (8 balls in rooma, all to roomb); the others are draws of our
# generators whose shortest plans (Fast Downward, A* with LM-cut) have the table's lengths. Each has its own
# random.Random, so they do not change with the bench's seed.
TABLE: dict[str, tuple[str, tuple[int, ...], int]] = {
    "miconic, 17 steps": ("miconic", (10, 5), 0),
    "sokoban, 35 steps": ("sokoban", (8, 3, 300), 19),
    "gripper prob03, 23 steps": ("gripper", (8,), 0),
    "logistics p21, 12 steps": ("logistics", (6, 3), 5),
    "blocks 10 (20 steps)": ("blocksworld", (10,), 12),
    "blocks 12 (24 steps)": ("blocksworld", (12,), 4),
}


def table_steps(label: str) -> int:
    """The shortest plan's length that a TABLE label names."""
    return int(label.split(" steps")[0].split()[-1].lstrip("("))


def table() -> list[Generated]:
    """Issue #17's table problems, labelled with its names."""
    out = []
    for label, (name, size, draw) in TABLE.items():
        generated = SUITE[name][0](*size, random.Random(f"table:{name}:{draw}"))
        out.append(replace(generated, label=label))
    return out
