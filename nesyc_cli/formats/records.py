"""The shared file formats: experience files (one episode a line) and example files (one transition a line).

Every reader reports a bad line as FILE:LINE: reason; nothing is skipped silently.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
from collections.abc import Iterable, Iterator
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from nesyc_cli.errors import InputError, OutputError
from nesyc_cli.logic.terms import Term, TermSyntaxError, constants, parse_atom

STDIO = "-"


@dataclass
class Example:
    id: str
    label: int
    action: str
    state: list[str]
    statics: list[str] = field(default_factory=list)
    next_state: list[str] | None = None
    source: str = "T"
    weight: float = 1.0

    def to_json(self) -> dict[str, Any]:
        out = {
            "id": self.id,
            "source": self.source,
            "label": self.label,
            "action": self.action,
            "state": self.state,
        }
        if self.next_state is not None:
            out["next_state"] = self.next_state
        out["statics"] = self.statics
        out["weight"] = self.weight
        return out


@dataclass
class Step:
    observation: str
    action: str
    affordance: bool
    next_observation: str
    state: list[str] | None = None
    action_atom: str | None = None
    next_state: list[str] | None = None
    statics: list[str] | None = None

    def to_json(self) -> dict[str, Any]:
        return {k: v for k, v in asdict(self).items() if v is not None}


@dataclass
class Episode:
    episode: str
    instruction: str
    initial_observation: str
    trajectory: list[Step]
    env: str | None = None
    setting: str | None = None
    goal: list[str] | None = None
    extra: dict[str, Any] = field(default_factory=dict)
    line: int = field(default=0, compare=False)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"episode": self.episode}
        if self.env is not None:
            out["env"] = self.env
        if self.setting is not None:
            out["setting"] = self.setting
        out["instruction"] = self.instruction
        out["initial_observation"] = self.initial_observation
        out["trajectory"] = [s.to_json() for s in self.trajectory]
        if self.goal is not None:
            out["goal"] = self.goal
        out.update(self.extra)
        return out


# ---------------------------------------------------------------- reading


def read_text(path: str) -> str:
    """Read a whole input (a path or '-' for stdin) with a clear error when it is missing."""
    if path == STDIO:
        return sys.stdin.read()
    try:
        return Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("no such file; check the path", path) from None
    except IsADirectoryError:
        raise InputError("is a directory, expected a file", path) from None
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text ({exc.reason})", path) from None
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", path) from None


def source_name(path: str) -> str:
    return "<stdin>" if path == STDIO else path


def iter_json_lines(text: str, source: str) -> Iterator[tuple[int, dict[str, Any]]]:
    """Yield (line number, object) for each non-blank line; an empty input is an error."""
    seen = False
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        seen = True
        try:
            obj = json.loads(line)
        except json.JSONDecodeError as exc:
            raise InputError(f"invalid JSON: {exc.msg} (column {exc.colno})", source, number) from None
        if not isinstance(obj, dict):
            raise InputError(f"expected a JSON object, got {type(obj).__name__}", source, number)
        yield number, obj
    if not seen:
        raise InputError("empty file: expected one JSON object per line", source)


class Fields:
    """Typed field access for one JSON object that names the line on every failure."""

    def __init__(self, obj: dict[str, Any], source: str, line: int, where: str = ""):
        self.obj, self.source, self.line, self.where = obj, source, line, where

    def fail(self, reason: str) -> InputError:
        return InputError(f"{self.where}{reason}", self.source, self.line)

    def get(self, key: str, kind: type | tuple, required: bool = True, default: Any = None) -> Any:
        if key not in self.obj or self.obj[key] is None:
            if required:
                raise self.fail(f'missing field "{key}"')
            return default
        value = self.obj[key]
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, kind) or (isinstance(value, bool) and kind in (int, float)):
            kinds = kind if isinstance(kind, tuple) else (kind,)
            names = " or ".join(_JSON_NAMES.get(k, k.__name__) for k in kinds)
            raise self.fail(f'field "{key}" must be {_article(names)}, got {_json_type(value)}')
        return value

    def atoms(self, key: str, required: bool = True) -> list[str] | None:
        value = self.get(key, list, required=required)
        if value is None:
            return None
        for item in value:
            if not isinstance(item, str):
                raise self.fail(f'field "{key}" must list atoms as strings, got {_json_type(item)}')
            self.check_atom(key, item)
        return list(value)

    def atom(self, key: str, required: bool = True) -> str | None:
        value = self.get(key, str, required=required)
        if value is not None:
            self.check_atom(key, value)
        return value

    def check_atom(self, key: str, text: str) -> None:
        try:
            atom = parse_atom(text)
        except TermSyntaxError as exc:
            raise self.fail(f'field "{key}": {exc}') from None
        variables = [str(c) for c in constants(atom) if isinstance(c, Term) and c.is_variable]
        if variables:
            raise self.fail(
                f'field "{key}": atom {text!r} has the variable {variables[0]}; these atoms are ground: '
                "write names in lowercase, without _"
            )


_JSON_NAMES = {list: "array", dict: "object", str: "string", int: "number", float: "number", bool: "boolean"}


def _article(name: str) -> str:
    return ("an " if name[0] in "aeiou" else "a ") + name


def _json_type(value: Any) -> str:
    return {
        bool: "boolean",
        int: "number",
        float: "number",
        str: "string",
        list: "array",
        dict: "object",
        type(None): "null",
    }.get(type(value), type(value).__name__)


def parse_label(value: Any, fields: Fields, key: str) -> int:
    if value in (True, 1, "1", "true", "True") and not isinstance(value, float):
        return 1
    if value in (False, 0, "0", "false", "False") and not isinstance(value, float):
        return 0
    raise fields.fail(f'unknown {key} {json.dumps(value)}: use 1/0, true/false or "true"/"false"')


def example_from_json(obj: dict[str, Any], source: str, line: int) -> Example:
    f = Fields(obj, source, line)
    if "label" not in obj:
        raise f.fail('missing field "label"')
    origin = f.get("source", str, required=False, default="T")
    if origin not in ("T", "M"):
        raise f.fail(f'field "source" must be "T" or "M", got {json.dumps(origin)}')
    weight = f.get("weight", float, required=False, default=1.0)
    if weight < 0:
        raise f.fail('field "weight" must not be negative')
    return Example(
        id=f.get("id", str),
        label=parse_label(obj["label"], f, "label"),
        action=f.atom("action"),
        state=f.atoms("state"),
        statics=f.atoms("statics", required=False) or [],
        next_state=f.atoms("next_state", required=False),
        source=origin,
        weight=weight,
    )


def read_examples(path: str) -> list[Example]:
    source = source_name(path)
    return [example_from_json(obj, source, n) for n, obj in iter_json_lines(read_text(path), source)]


def _step_from_json(obj: Any, f: Fields, index: str) -> Step:
    if not isinstance(obj, dict):
        raise f.fail(f"trajectory step {index} must be an object, got {_json_type(obj)}")
    s = Fields(obj, f.source, f.line, where=f"trajectory step {index}: ")
    if "affordance" not in obj:
        raise s.fail('missing field "affordance"')
    return Step(
        observation=s.get("observation", str, required=False, default=""),
        action=s.get("action", str),
        affordance=bool(parse_label(obj["affordance"], s, "affordance")),
        next_observation=s.get("next_observation", str, required=False, default=""),
        state=s.atoms("state", required=False),
        action_atom=s.atom("action_atom", required=False),
        next_state=s.atoms("next_state", required=False),
        statics=s.atoms("statics", required=False),
    )


_EPISODE_KEYS = {"episode", "env", "setting", "instruction", "initial_observation", "trajectory", "goal"}


def episode_from_json(obj: dict[str, Any], source: str, line: int) -> Episode:
    f = Fields(obj, source, line)
    raw = f.get("trajectory", (list, dict))
    if isinstance(raw, dict):  # the paper's layout: steps keyed "0", "1", ...
        try:
            keys = sorted(raw, key=int)
        except ValueError:
            raise f.fail('trajectory keys must be step numbers "0", "1", ...') from None
        items = [(k, raw[k]) for k in keys]
    else:
        items = [(str(i), s) for i, s in enumerate(raw)]
    steps = [_step_from_json(s, f, k) for k, s in items]
    episode_id = obj.get("episode", obj.get("id"))
    if episode_id is None:
        raise f.fail('missing field "episode"')
    return Episode(
        episode=str(episode_id),
        instruction=f.get("instruction", str, required=False, default=""),
        initial_observation=f.get(
            "initial_observation", str, required=False, default=steps[0].observation if steps else ""
        ),
        trajectory=steps,
        env=f.get("env", str, required=False),
        setting=f.get("setting", str, required=False),
        goal=f.atoms("goal", required=False),
        extra={k: v for k, v in obj.items() if k not in _EPISODE_KEYS and k != "id"},
        line=line,
    )


def read_episodes(path: str) -> list[Episode]:
    source = source_name(path)
    return [episode_from_json(obj, source, n) for n, obj in iter_json_lines(read_text(path), source)]


# ---------------------------------------------------------------- writing


def check_writable(path: str | None) -> None:
    """Fail before any work is done when an output path cannot be written."""
    if path in (None, STDIO):
        return
    target = Path(path)
    if target.is_dir():
        raise OutputError(f"{path}: is a directory; give a file name with -o")
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise OutputError(f"{path}: directory {parent} does not exist; create it first")
    if not os.access(parent, os.W_OK) or (target.exists() and not os.access(target, os.W_OK)):
        raise OutputError(f"{path}: permission denied; choose a writable path with -o")


def write_output(path: str | None, text: str) -> None:
    """Write all of `text` to a file atomically, or to stdout for None or '-'."""
    if path in (None, STDIO):
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    check_writable(path)
    target = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", dir=target.parent if str(target.parent) else ".")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        if target.exists():
            os.chmod(tmp, target.stat().st_mode & 0o777)
        else:
            os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, target)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise OutputError(f"{path}: cannot write: {exc.strerror}") from None


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def dumps_jsonl(records: Iterable[dict[str, Any]]) -> str:
    return "".join(json.dumps(r, ensure_ascii=False, separators=(", ", ": ")) + "\n" for r in records)
