"""Scenes, goals and reference plans for the four tabletop tasks: pick & place, clean up, stack, Hanoi.

Everything random is drawn from the generator handed in, so a seed fixes the scene.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from nesyc_cli.envs.tabletop.catalog import Catalog
from nesyc_cli.envs.tabletop.sim import TABLE_Z, Placement
from nesyc_cli.errors import EnvError
from nesyc_cli.logic.terms import parse_atom

LAYOUT_DRAWS = 50  # whole layouts drawn before giving up on fitting the objects on the table

TASKS = ("pick_place", "clean_up", "stack", "hanoi")
CLEARANCE = 0.025


@dataclass
class Scenario:
    task: str
    placements: list[Placement]
    goal: list[str]
    slots: dict = field(default_factory=dict)

    @property
    def names(self) -> list[str]:
        return [p.name for p in self.placements]


def make_scenario(catalog: Catalog, task: str, setting: str, rng: np.random.Generator) -> Scenario:
    if task not in TASKS:
        raise EnvError(f"tabletop: unknown task {task!r}: choose one of {', '.join(TASKS)}")
    conf = catalog.tasks[task]
    high = setting == "high"
    placements = _fixtures(catalog, conf["fixtures"], rng)
    if task == "hanoi":
        tower = conf["high_tower" if high else "tower"]
        placements += _tower(catalog, tower, placements[0])
        target, aux = ("peg_3", "peg_2") if rng.random() < 0.5 else ("peg_2", "peg_3")
        loose = list(conf["objects"])
    else:
        loose = list(conf["objects"]) + (list(conf.get("high_objects", [])) if high else [])
    placements += _scatter(catalog, loose, placements, rng)
    names = [p.name for p in placements]
    if task == "pick_place":
        targets = [t for t in conf["high_targets" if high else "targets"] if t in names]
        obj = str(rng.choice(targets))
        receptacle = "goal_tray" if rng.random() < 0.7 else "trash_bin"
        return Scenario(task, placements, [f"in({obj},{receptacle})"], {"o": obj, "r": receptacle})
    if task == "clean_up":
        cups = sorted(n for n in names if catalog.spec(n).kind == "cup")
        return Scenario(
            task, placements, [f"in({c},trash_bin)" for c in cups], {"cups": cups, "r": "trash_bin"}
        )
    if task == "stack":
        cubes = [n for n in names if catalog.spec(n).kind == "cube"]
        a, b, c = (str(x) for x in rng.permutation(cubes)[:3])
        return Scenario(task, placements, [f"on({a},{b})", f"on({b},{c})"], {"a": a, "b": b, "c": c})
    small, mid, large = tower
    return Scenario(
        task,
        placements,
        hanoi_goal(tower, target),
        {"a": small, "b": mid, "c": large, "p": target, "aux": aux},
    )


def hanoi_goal(tower: list[str], peg: str) -> list[str]:
    small, mid, large = tower
    return [f"on({large},{peg})", f"on({mid},{large})", f"on({small},{mid})"]


def _fixtures(catalog: Catalog, names: list[str], rng) -> list[Placement]:
    jitter = catalog.layout["jitter"]
    out = []
    for name in names:
        x, y = catalog.layout[name]
        out.append(
            Placement(name, x + rng.uniform(-jitter, jitter), y + rng.uniform(-jitter, jitter), TABLE_Z)
        )
    return out


def _tower(catalog: Catalog, tower: list[str], peg: Placement) -> list[Placement]:
    z = TABLE_Z + catalog.spec(peg.name).height
    out = []
    for name in reversed(tower):
        out.append(Placement(name, peg.x, peg.y, z + 0.001))
        z += catalog.spec(name).tall + 0.001
    return out


def _scatter(catalog: Catalog, names: list[str], taken: list[Placement], rng) -> list[Placement]:
    """Random free spots, largest objects first; the whole layout is redrawn when one does not fit."""
    area = catalog.layout["area"]
    order = sorted(names, key=lambda n: -catalog.spec(n).footprint)
    for _ in range(LAYOUT_DRAWS):
        placed = list(taken)
        for name in order:
            for _ in range(100):
                x, y = float(rng.uniform(*area["x"])), float(rng.uniform(*area["y"]))
                if free_at(catalog, name, x, y, placed):
                    placed.append(Placement(name, x, y, TABLE_Z, float(rng.uniform(-0.3, 0.3))))
                    break
            else:
                break
        else:
            spots = {p.name: p for p in placed[len(taken) :]}
            return [spots[n] for n in names]
    raise EnvError(f"tabletop: no free layout for {', '.join(names)} on the table")


def free_at(catalog: Catalog, name: str, x: float, y: float, others) -> bool:
    """True when an object set at (x, y) keeps its distance from every (name, x, y) in `others`."""
    mine = catalog.spec(name).footprint
    for other in others:
        if other.name == name:
            continue
        if math.hypot(other.x - x, other.y - y) < mine + catalog.spec(other.name).footprint + CLEARANCE:
            return False
    return True


# ---------------------------------------------------------------- reference plans


def reference_plan(
    catalog: Catalog, facts: set[str], goal: list[str], tower_pegs: tuple | None = None
) -> list[str]:
    """An expert plan from `facts` to `goal`, with each object's expert grip."""
    plan: list[str] = []
    held = next((str(parse_atom(f).args[0]) for f in facts if f.startswith("holding(")), None)
    if held is not None:
        plan.append(f"place({held},table)")
    elif "gripper_open" not in facts:
        plan.append("open_gripper")
    if tower_pegs is not None:
        return plan + _hanoi_plan(catalog, facts, goal, tower_pegs)
    pending = [parse_atom(g) for g in goal if g not in facts]
    done: set[str] = set()
    while pending:
        ready = [
            g for g in pending if g.name == "in" or str(g.args[1]) in done or not _is_goal_object(g, pending)
        ]
        step = ready[0] if ready else pending[0]
        pending.remove(step)
        obj, place = str(step.args[0]), str(step.args[1])
        plan += [f"grasp({obj},{catalog.spec(obj).grip})", f"place({obj},{place})"]
        done.add(obj)
    return plan


def _is_goal_object(goal, pending) -> bool:
    below = str(goal.args[1])
    return any(str(g.args[0]) == below for g in pending)


def _hanoi_plan(catalog: Catalog, facts: set[str], goal: list[str], pegs: tuple) -> list[str]:
    """The shortest legal sequence of moves (breadth first over where each piece is) from the pieces'
    pegs in `facts` to the tower of `goal` on its peg."""
    if all(g in facts for g in goal):
        return []
    tower = [str(parse_atom(g).args[0]) for g in reversed(goal)]  # small, mid, large
    peg_list = list(pegs)
    found = [_peg_of(p, facts, peg_list) for p in tower]
    if None in found:
        return []
    start: tuple = tuple(found)
    target = tuple([str(parse_atom(goal[0]).args[1])] * len(tower))
    previous: dict[tuple, tuple | None] = {start: None}
    frontier = [start]
    while frontier and target not in previous:
        reached = []
        for here in frontier:
            for after in _moves(here, peg_list):
                if after not in previous:
                    previous[after] = here
                    reached.append(after)
        frontier = reached
    plan: list[str] = []
    state: tuple | None = target if target in previous else None
    while state is not None and (before := previous[state]) is not None:
        moved = next(i for i, (a, b) in enumerate(zip(before, state, strict=True)) if a != b)
        below = [i for i in range(moved + 1, len(tower)) if state[i] == state[moved]]
        onto = tower[below[0]] if below else state[moved]
        disc = tower[moved]
        plan[:0] = [f"grasp({disc},{catalog.spec(disc).grip})", f"place({disc},{onto})"]
        state = before
    return plan


def _moves(state: tuple, pegs: list[str]) -> list[tuple]:
    """Legal Hanoi moves: a piece with no smaller one on its peg goes to a peg without smaller ones."""
    out = []
    for i, peg in enumerate(state):
        if any(state[j] == peg for j in range(i)):
            continue
        for to in pegs:
            if to != peg and not any(state[j] == to for j in range(i)):
                out.append(state[:i] + (to,) + state[i + 1 :])
    return out


def _peg_of(piece: str, facts: set[str], pegs: list[str]) -> str | None:
    """The peg under a piece, down the chain of on(...) facts."""
    below = {str(a.args[0]): str(a.args[1]) for a in map(parse_atom, facts) if a.name == "on"}
    seen = piece
    for _ in range(len(below) + 1):
        seen = below.get(seen, "")
        if seen in pegs:
            return seen
    return None
