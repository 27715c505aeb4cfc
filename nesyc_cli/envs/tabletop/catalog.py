"""The tabletop's objects, grips and scenes as plain data, read from envs/tabletop/objects.yaml."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import yaml

from nesyc_cli.data import data_path
from nesyc_cli.errors import EnvError

MOVABLE = ("cube", "block", "box", "cup", "tile", "disc")
RECEPTACLES = ("tray", "bin")
PLURALS = {
    "cube": "cubes",
    "block": "blocks",
    "box": "boxes",
    "cup": "cups",
    "tile": "tiles",
    "disc": "discs",
    "peg": "pegs",
    "tray": "trays",
    "bin": "bins",
}


@dataclass(frozen=True)
class Grip:
    name: str
    offset: float  # grasp point offset from the centre, as a share of the diameter (Table 9's region)
    force: float
    opening: float  # the finger gap the hand opens to before it closes: how wide a thing it takes
    classes: tuple[str, ...]


@dataclass(frozen=True)
class Spec:
    """One named thing on the table with its physical parameters."""

    name: str
    kind: str
    color: tuple[float, float, float]
    shape: str = "box"
    size: tuple[float, float, float] = (0.0, 0.0, 0.0)  # full extents for boxes and fixtures
    radius: float = 0.0
    height: float = 0.0
    mass: float = 0.0
    friction: float = 0.8
    break_force: float | None = None
    spring_force: float | None = None  # a thin piece squeezed harder springs out of the fingers, unharmed
    fragile: bool = False
    grip: str | None = None
    wall: float = 0.0
    hole: float = 0.0  # radius of the hole of a Hanoi piece, which slides down a peg's rod
    rod: float = 0.0  # radius of a peg's rod
    rod_height: float = 0.0

    @property
    def piece(self) -> bool:
        return self.hole > 0

    @property
    def movable(self) -> bool:
        return self.kind in MOVABLE

    @property
    def receptacle(self) -> bool:
        return self.kind in RECEPTACLES

    @property
    def width(self) -> float:
        """The widest horizontal extent: what the jaws must span."""
        return 2 * self.radius if self.shape == "cylinder" else max(self.size[0], self.size[1])

    @property
    def tall(self) -> float:
        return self.height if self.shape == "cylinder" else self.size[2]

    @property
    def footprint(self) -> float:
        """Radius of a circle around the footprint, for keeping things apart."""
        if self.shape == "cylinder":
            return self.radius
        return 0.5 * (self.size[0] ** 2 + self.size[1] ** 2) ** 0.5


@dataclass(frozen=True)
class Catalog:
    grips: dict[str, Grip]
    specs: dict[str, Spec]
    classes: dict
    layout: dict
    tasks: dict = field(default_factory=dict)

    def spec(self, name: str) -> Spec:
        if name not in self.specs:
            raise EnvError(f"tabletop: unknown object {name!r}")
        return self.specs[name]

    def statics(self, names: list[str]) -> set[str]:
        facts = {f"grip({g})" for g in self.grips}
        facts |= {f"{c}({g.name})" for g in self.grips.values() for c in g.classes}
        for name in names:
            facts |= self.object_statics(self.spec(name))
        pieces = [self.spec(n) for n in names if self.spec(n).piece]
        facts |= {f"smaller({a.name},{b.name})" for a in pieces for b in pieces if a.width < b.width}
        return facts

    def object_statics(self, spec: Spec) -> set[str]:
        facts = {f"{spec.kind}({spec.name})"}
        if spec.receptacle:
            return facts | {f"receptacle({spec.name})"}
        if not spec.movable:
            return facts
        size, weight = self.classes["size"], self.classes["weight"]
        facts.add(f"object({spec.name})")
        facts.add(f"{_band(spec.width, size, 'large')}({spec.name})")
        facts.add(f"{_band(spec.mass, weight, 'very_heavy')}({spec.name})")
        if spec.fragile:
            facts.add(f"fragile({spec.name})")
        if spec.piece:
            facts.add(f"piece({spec.name})")
        if spec.shape == "cylinder":
            facts.add(f"round({spec.name})")
        if spec.tall <= self.classes["thin"]:
            facts.add(f"thin({spec.name})")
        return facts


def _band(value: float, bands: dict[str, float], top: str) -> str:
    for label, limit in bands.items():
        if value < limit:
            return label
    return top


@lru_cache(maxsize=1)
def load_catalog() -> Catalog:
    path = data_path("envs", "tabletop", "objects.yaml")
    try:
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise EnvError(f"{path}: cannot read the tabletop catalogue: {exc}") from None
    grips = {
        name: Grip(
            name,
            (g["region"][0] + g["region"][1]) / 2,
            float(g["force"]),
            float(g["opening"]),
            tuple(g["classes"]),
        )
        for name, g in raw["grips"].items()
    }
    specs = {name: _spec(name, entry, raw) for name, entry in raw["instances"].items()}
    return Catalog(grips, specs, raw["classes"], raw["layout"], raw["tasks"])


def _spec(name: str, entry: dict, raw: dict) -> Spec:
    kind = entry["kind"]
    base = dict(raw["kinds"].get(kind) or raw["fixtures"].get(kind) or {})
    base.update({k: v for k, v in entry.items() if k != "kind"})
    base.pop("receptacle", None)
    if "size" in base:
        size = list(base["size"])
        base["size"] = tuple(size + [base.get("wall", 0.0)] if len(size) == 2 else size)
    base["color"] = tuple(base["color"])
    return Spec(name=name, kind=kind, **base)
