"""Observation text. envs/tabletop/templates.yaml inverts every sentence written here back to facts.

The first observation describes the whole scene; later ones give the outcome of the action and then one
sentence per fact that changed, removals first.
"""

from __future__ import annotations

from nesyc_cli.envs.tabletop.catalog import PLURALS, Catalog
from nesyc_cli.logic.terms import parse_atom
from nesyc_cli.templates import to_display

STATIC_GROUPS = [
    ("small", "small objects"),
    ("medium", "medium-sized objects"),
    ("large", "large objects"),
    ("light", "light objects"),
    ("heavy", "heavy objects"),
    ("very_heavy", "very heavy objects"),
    ("fragile", "fragile objects"),
    ("round", "round objects"),
    ("thin", "thin objects"),
    ("piece", "pieces of the Tower of Hanoi"),
]
GRIP_GROUPS = [
    ("gentle_grip", "gentle grips"),
    ("firm_grip", "firm grips"),
    ("strong_grip", "strong grips"),
    ("max_grip", "strongest grips"),
]

ADDED = {
    "on": "The {0} is now on the {1}.",
    "in": "The {0} is now in the {1}.",
    "holding": "You are now holding the {0}.",
    "clear": "The {0} is now clear.",
    "broken": "The {0} is now broken.",
    "tilted": "The {0} has now fallen over.",
    "gripper_above": "The gripper is now above the {0}.",
    "gripper_open": "The gripper is now open.",
    "at_home": "The arm is now in its default pose.",
    "gripper_turned": "The gripper is now turned.",
}
REMOVED = {
    "on": "The {0} is no longer on the {1}.",
    "in": "The {0} is no longer in the {1}.",
    "holding": "You are no longer holding the {0}.",
    "clear": "The {0} is no longer clear.",
    "broken": "The {0} is no longer broken.",
    "tilted": "The {0} is now upright.",
    "gripper_above": "The gripper is no longer above the {0}.",
    "gripper_open": "The gripper is now closed.",
    "at_home": "The arm has left its default pose.",
    "gripper_turned": "The gripper is now straight.",
}

OUTCOMES = {
    "grasp": "You grasp the {0} with the {1} grip.",
    "move_to": "You move the gripper above the {0}.",
    "place": "You place the {0} at the {1}.",
    "open_gripper": "You open the gripper.",
    "back_to_default_pose": "You move the arm back to its default pose.",
    "rotate": "You rotate the gripper {0} by {1} degrees.",
}
FAILURES = {
    "grasp": "The grasp fails.",
    "place": "The placement fails.",
    "move_to": "The move fails.",
    "rotate": "The rotation fails.",
    "open_gripper": "The gripper stays closed.",
}
REASONS = {
    "covered": "Something lies on the {0}.",
    "target_covered": "Something lies on the {1} already.",
    "drops_piece": "The rules of the game forbid dropping a piece.",
    "hand_full": "The gripper is already holding something.",
    "dropped": "The {0} falls out of the gripper on the way.",
    "stalled": "The hand stops short of the {0}.",
    "off_peg": "The rules of the game let the {0} go only onto a peg or a larger piece.",
    "larger_on_smaller": "The rules of the game forbid putting the {0} on the smaller {1}.",
    "too_wide": "The {0} does not fit between the fingers.",
    "closes_on_nothing": "The fingers close on nothing.",
    "slips": "The {0} slips out of the gripper.",
    "breaks": "The {0} gives way under the fingers.",
    "springs_out": "The {0} springs out of the fingers.",
    "not_held": "You are not holding the {0}.",
    "in_hand": "The gripper holds the {0} itself.",
    "misplaced": "The {0} does not stay at the {1}.",
    "unreachable": "The arm cannot reach the {0}.",
    "joint_limit": "The wrist cannot turn any further.",
}
NOTHING = "Nothing happens."
EVENTS = {"moved": "Someone moves the {0}.", "nudged": "Someone nudges the {0}."}


def say(constant: str) -> str:
    return to_display(constant)


def listing(names: list[str]) -> str:
    items = [f"the {say(n)}" for n in names]
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def first_observation(catalog: Catalog, names: list[str], facts: set[str], statics: set[str]) -> str:
    grips = list(catalog.grips)
    out = [
        "You control a robot arm with a two-finger gripper at a table.",
        f"Your grips are {', '.join(grips[:-1])} and {grips[-1]}.",
    ]
    for cls, label in GRIP_GROUPS:
        members = [g for g in grips if f"{cls}({g})" in statics]
        if members:
            out.append(f"The {label} are {_plain(members)}.")
    for kind, plural in PLURALS.items():
        members = [n for n in names if f"{kind}({n})" in statics]
        if members:
            out.append(f"You see these {plural}: {listing(members)}.")
    for cls, label in STATIC_GROUPS:
        members = [n for n in names if f"{cls}({n})" in statics]
        if members:
            out.append(f"The {label} are {listing(members)}.")
    for a in names:
        smaller = [b for b in names if f"smaller({a},{b})" in statics]
        if smaller:
            out.append(f"The {say(a)} is smaller than {listing(smaller)}.")
    out += _scene(names, facts)
    return " ".join(out)


def _plain(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def _scene(names: list[str], facts: set[str]) -> list[str]:
    atoms = [parse_atom(f) for f in sorted(facts)]
    out = []
    for place in ["table", *names]:
        on = [str(a.args[0]) for a in atoms if a.name == "on" and str(a.args[1]) == place]
        inside = [str(a.args[0]) for a in atoms if a.name == "in" and str(a.args[1]) == place]
        if on:
            out.append(f"On the {say(place)}, you see {listing(on)}.")
        if inside:
            out.append(f"In the {say(place)}, you see {listing(inside)}.")
    for atom in atoms:
        if atom.name in ("holding", "broken", "gripper_above", "tilted"):
            out.append(ADDED[atom.name].format(*(say(str(x)) for x in atom.args)).replace(" now ", " "))
    clear = [str(a.args[0]) for a in atoms if a.name == "clear"]
    if clear:
        out.append(f"Nothing is on {listing(clear)}.")
    out.append("The gripper is open." if "gripper_open" in facts else "The gripper is closed.")
    if "at_home" in facts:
        out.append("The arm is in its default pose.")
    if "gripper_turned" in facts:
        out.append("The gripper is turned.")
    return out


def changes(before: set[str], after: set[str]) -> list[str]:
    out = [_sentence(REMOVED, f) for f in sorted(before - after)]
    return out + [_sentence(ADDED, f) for f in sorted(after - before)]


def _sentence(book: dict[str, str], fact: str) -> str:
    atom = parse_atom(fact)
    return book[atom.name].format(*(say(str(a)) for a in atom.args))


def outcome(action: str, args: list[str], ok: bool, reason: str = "") -> list[str]:
    shown = [say(a) for a in args]
    if ok:
        return [OUTCOMES[action].format(*shown)]
    out = [FAILURES.get(action, NOTHING)]
    if reason in REASONS:
        out.append(REASONS[reason].format(*shown))
    return out
