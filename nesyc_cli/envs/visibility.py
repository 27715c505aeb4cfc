"""What an agent sees under partial observability (ALFWorld-style), from env.yaml `observability`:

    observability:
      located: ["at({o},{r})"]                         # facts that place a thing at a place
      carried: ["holding({o})"]                        # facts that put a thing in the agent's hands
      in_view: ["robot_at({r})", "not is_closed({r})"] # when the things at a place can be seen

A thing that is ever placed somewhere can be out of sight. It is in sight while it is at a place in view,
carried, or handled by the agent's last action. A fact is observable when it places something at a place in view, or when every thing it
names is in sight; facts that name no such thing (the rooms, the receptacles and their doors) and the
facts of where the agent is (the positive `in_view` predicates: what it is close to, out of sight or
not) are always observable. The agent's view keeps what it saw last of everything else, so a
thing moved out of sight stays where it was seen, until the agent looks there again.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from nesyc_cli.envs.pddl_engine import split_atom
from nesyc_cli.errors import EnvError
from nesyc_cli.templates import SLOT


def _pattern(text: str, source: str) -> tuple[str, tuple[str, ...]]:
    pred, args = split_atom(SLOT.sub(lambda m: m.group(1).upper() + "SLOT", text))
    return pred, tuple(a[: -len("SLOT")].lower() if a.endswith("SLOT") else a for a in args)


@dataclass(frozen=True)
class Sensor:
    located: tuple[str, ...]  # predicates pred(thing, place)
    carried: tuple[tuple[str, int], ...]  # (predicate, position of the thing)
    in_view: tuple[tuple[str, bool], ...]  # unary predicates over the place, and whether they must hold

    @classmethod
    def from_config(cls, spec: dict | None, source: str) -> Sensor:
        if not spec or not spec.get("located") or not spec.get("in_view"):
            raise EnvError(
                f"{source}: partial observability needs an `observability` section with `located` and "
                "`in_view` (see docs/environments.md); use observability='full'"
            )
        located, carried, in_view = [], [], []
        for text in spec["located"]:
            pred, args = _pattern(text, source)
            if args != ("o", "r"):
                raise EnvError(f"{source}: observability.located {text!r} must read pred({{o}},{{r}})")
            located.append(pred)
        for text in spec.get("carried") or []:
            pred, args = _pattern(text, source)
            if "o" not in args:
                raise EnvError(f"{source}: observability.carried {text!r} must name the thing {{o}}")
            carried.append((pred, args.index("o")))
        for text in spec["in_view"]:
            positive = not text.strip().startswith("not ")
            pred, args = _pattern(text.strip().removeprefix("not "), source)
            if args != ("r",):
                raise EnvError(f"{source}: observability.in_view {text!r} must read [not] pred({{r}})")
            in_view.append((pred, positive))
        return cls(tuple(located), tuple(carried), tuple(in_view))

    def things(self, facts: Iterable[str]) -> set[str]:
        """The things placed somewhere in these facts: those that can be out of sight."""
        return {args[0] for pred, args in map(split_atom, facts) if pred in self.located}

    def places_in_view(self, facts: set[str]) -> set[str]:
        candidates = set()
        for pred, args in map(split_atom, facts):
            if pred in self.located:
                candidates.add(args[1])
            elif len(args) == 1 and any(pred == p and positive for p, positive in self.in_view):
                candidates.add(args[0])
        return {
            place
            for place in candidates
            if all((f"{pred}({place})" in facts) == positive for pred, positive in self.in_view)
        }

    def in_sight(self, facts: set[str], places: set[str]) -> set[str]:
        seen = set()
        for pred, args in map(split_atom, facts):
            if pred in self.located and args[1] in places:
                seen.add(args[0])
            for name, position in self.carried:
                if pred == name and position < len(args):
                    seen.add(args[position])
        return seen

    def view(
        self,
        facts: set[str],
        statics: set[str],
        seen: set[str],
        seen_statics: set[str],
        hideable: set[str],
        handled: Iterable[str] = (),
    ) -> tuple[set[str], set[str]]:
        """What the agent knows now: the observable truth, and what it saw last of the rest. The things
        `handled` by the agent's last action count as in sight (it knows where it put them)."""
        places = self.places_in_view(facts)
        visible = self.in_sight(facts, places) | set(handled)
        position = {pred for pred, positive in self.in_view if positive}

        def observable(atom: str) -> bool:
            pred, args = split_atom(atom)
            if pred in position or (pred in self.located and args[1] in places):
                return True  # where the agent is, and what is at a place in view
            return all(a in visible or a not in hideable for a in args)

        fluents = {f for f in seen if not observable(f)} | {f for f in facts if observable(f)}
        return fluents, seen_statics | {s for s in statics if observable(s)}
