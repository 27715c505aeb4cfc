"""The shared file formats: experience files (one episode a line) and example files (one transition a line).

Every reader reports a bad line as FILE:LINE: reason; nothing is skipped silently.
"""

from __future__ import annotations

import errno
import json
import math
import os
import re
import stat
import sys
import tempfile
from collections.abc import Iterable, Iterator
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Literal, overload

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
    """Read a whole input (a path or '-' for stdin) as UTF-8 text, with newlines as `open` gives them."""
    source = source_name(path)
    data = _read_bytes(path, source)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line_start = data.rfind(b"\n", 0, exc.start) + 1
        raise InputError(
            f"not UTF-8: byte 0x{data[exc.start]:02x} at column {exc.start - line_start + 1}; "
            "save the file as UTF-8",
            source,
            data.count(b"\n", 0, exc.start) + 1,
        ) from None
    return text.replace("\r\n", "\n").replace("\r", "\n")


def cannot_read(source: str, reason: str) -> InputError:
    """The one wording of every failure to read an input."""
    return InputError(f"cannot read: {reason}", source)


def check_readable(path: str) -> None:
    """Fail before any work is done when an input path cannot be read."""
    if path == STDIO:
        if sys.stdin is None:
            raise cannot_read(source_name(path), _STDIN_CLOSED)
        return
    try:  # stat, not open: opening a FIFO to try it would take its data's end of file away
        mode = os.stat(path).st_mode
    except OSError as exc:
        raise cannot_read(path, _os_reason(exc)) from None
    if stat.S_ISDIR(mode):
        raise cannot_read(path, _os_reason(IsADirectoryError()))
    if not os.access(path, os.R_OK):
        raise cannot_read(path, _os_reason(PermissionError()))


_STDIN_CLOSED = "stdin is closed; pipe data in or give a file"


def _read_bytes(path: str, source: str) -> bytes:
    try:
        if path != STDIO:
            return Path(path).read_bytes()
        if sys.stdin is None:
            raise cannot_read(source, _STDIN_CLOSED)
        buffer = getattr(sys.stdin, "buffer", None)
        return buffer.read() if buffer is not None else sys.stdin.read().encode("utf-8", "surrogateescape")
    except OSError as exc:
        raise cannot_read(source, _os_reason(exc)) from None


def _os_reason(exc: OSError) -> str:
    if isinstance(exc, FileNotFoundError):
        return "no such file; check the path"
    if isinstance(exc, IsADirectoryError):
        return "is a directory; give a file"
    if isinstance(exc, PermissionError):
        return "permission denied"
    return (exc.strerror or str(exc)).lower()


def is_file(path: str) -> bool:
    """Path.is_file, but False too for a name the system refuses (an atom too long to be a file name)."""
    try:
        return Path(path).is_file()
    except OSError:
        return False


def source_name(path: str) -> str:
    return "<stdin>" if path == STDIO else path


MAX_JSON_DEPTH = 100


def iter_json_lines(text: str, source: str) -> Iterator[tuple[int, dict[str, Any]]]:
    """Yield (line number, object) for each non-blank line; an empty input is an error."""
    seen = False
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        seen = True
        obj = _json_object(line, source, number)
        yield number, obj
    if not seen:
        raise InputError("empty file: expected one JSON object per line", source)


def _json_object(line: str, source: str, number: int) -> dict[str, Any]:
    too_deep = InputError(f"JSON nested deeper than {MAX_JSON_DEPTH} levels", source, number)
    try:
        obj = json.loads(line)
    except json.JSONDecodeError as exc:
        raise InputError(f"invalid JSON: {exc.msg} (column {exc.colno})", source, number) from None
    except RecursionError:
        raise too_deep from None
    except ValueError as exc:  # e.g. an integer of more digits than Python converts
        raise InputError(f"invalid JSON: {exc}", source, number) from None
    if not isinstance(obj, dict):
        raise InputError(f"expected a JSON object, got {_json_type(obj)}", source, number)
    if _deeper_than(obj, MAX_JSON_DEPTH):
        raise too_deep
    if "\\u" in line and _has_lone_surrogate(obj):
        raise InputError(
            "a string holds a lone surrogate escape (\\ud800-\\udfff), which is not text", source, number
        )
    return obj


def _containers(value: Any) -> Iterable[Any]:
    items = value.values() if isinstance(value, dict) else value if isinstance(value, list) else ()
    return [v for v in items if isinstance(v, (dict, list))]


def _deeper_than(value: Any, limit: int) -> bool:
    level, depth = [value], 1
    while level:
        if depth > limit:
            return True
        level = [child for item in level for child in _containers(item)]
        depth += 1
    return False


def _has_lone_surrogate(value: Any) -> bool:
    stack = [value]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            if any("\ud800" <= c <= "\udfff" for c in item):
                return True
        elif isinstance(item, dict):
            stack.extend(item.keys())
            stack.extend(item.values())
        elif isinstance(item, list):
            stack.extend(item)
    return False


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

    @overload
    def atoms(self, key: str, required: Literal[True] = True) -> list[str]: ...
    @overload
    def atoms(self, key: str, required: bool) -> list[str] | None: ...

    def atoms(self, key: str, required: bool = True) -> list[str] | None:
        value = self.get(key, list, required=required)
        if value is None:
            return None
        for item in value:
            if not isinstance(item, str):
                raise self.fail(f'field "{key}" must list atoms as strings, got {_json_type(item)}')
            self.check_atom(key, item)
        return list(value)

    @overload
    def atom(self, key: str, required: Literal[True] = True) -> str: ...
    @overload
    def atom(self, key: str, required: bool) -> str | None: ...

    def atom(self, key: str, required: bool = True) -> str | None:
        value = self.get(key, str, required=required)
        if value is not None:
            self.check_atom(key, value)
        return value

    def check_atom(self, key: str, text: str) -> None:
        try:
            variable = _first_variable(text)
        except TermSyntaxError as exc:
            raise self.fail(f'field "{key}": {exc}') from None
        if variable is not None:
            raise self.fail(
                f'field "{key}": atom {text!r} has the variable {variable}; these atoms are ground: '
                "write names in lowercase, without _"
            )


@lru_cache(maxsize=200_000)
def _first_variable(text: str) -> str | None:
    """The first variable among an atom's arguments; cached, as examples repeat their statics and most
    of their state."""
    atom = parse_atom(text)
    return next((str(c) for c in constants(atom) if isinstance(c, Term) and c.is_variable), None)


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
    if not math.isfinite(weight) or weight < 0:
        raise f.fail('field "weight" must be a finite number, not negative')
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
    """Fail before any work is done when an output cannot be written: probe it as far as is harmless."""
    if path in (None, STDIO):
        _probe_stdout()
        return
    target = Path(path)
    if target.is_dir():
        raise OutputError(f"{path}: is a directory; give a file name with -o")
    if _writes_in_place(path):
        _probe_in_place(path)
        return
    real = Path(os.path.realpath(path))
    if not real.parent.is_dir():
        parent = real.parent if target.is_symlink() else (target.parent if str(target.parent) else Path("."))
        raise OutputError(f"{path}: directory {parent} does not exist; create it first")
    if real.exists() and not os.access(real, os.W_OK):
        raise cannot_write(path, PermissionError(errno.EACCES, os.strerror(errno.EACCES)))
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{real.name}.", dir=real.parent)
    except OSError as exc:
        raise cannot_write(path, exc) from None
    os.close(fd)
    os.unlink(probe)


def write_output(path: str | None, text: str) -> None:
    """Write all of `text` to stdout for None or '-', through to a device, FIFO or fd link, or else
    atomically to a regular file (through a symlink to its target, which keeps the link)."""
    if path in (None, STDIO):
        _write_stdout(text)
        return
    check_writable(path)
    try:
        if _writes_in_place(path):
            with open(path, "a", encoding="utf-8") as handle:
                handle.write(text)
        else:
            _replace_atomically(Path(os.path.realpath(path)), text)
    except OSError as exc:
        raise cannot_write(path, exc) from None


def _write_stdout(text: str) -> None:
    if sys.stdout is None:
        raise OutputError(_STDOUT_CLOSED)
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except BrokenPipeError:
        raise
    except OSError as exc:
        raise cannot_write("<stdout>", exc) from None


_STDOUT_CLOSED = "<stdout>: cannot write: stdout is closed; give -o FILE or redirect it"


def _probe_stdout() -> None:
    if sys.stdout is None:
        raise OutputError(_STDOUT_CLOSED)
    try:
        fd = sys.stdout.fileno()
    except (OSError, ValueError):  # not a real file (a test runner's buffer): nothing to probe
        return
    try:
        os.write(fd, b"")  # writes nothing, but fails as a real write would on /dev/full or a read-only fd
    except BrokenPipeError:
        return
    except OSError as exc:
        raise cannot_write("<stdout>", exc) from None


_FD_DIRECTORY = re.compile(r"/proc/[^/]+(?:/task/[^/]+)?/fd|/dev/fd")


def _writes_in_place(path: str) -> bool:
    """Devices, FIFOs and fd links (/proc/self/fd/N, /dev/stdout) are written through, never replaced."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return False
    return not stat.S_ISREG(mode) or _through_fd_link(path)


def _through_fd_link(path: str) -> bool:
    current = os.path.abspath(path)
    for _ in range(40):  # the kernel's own limit on links followed
        if _FD_DIRECTORY.fullmatch(os.path.realpath(os.path.dirname(current))):
            return True
        if not os.path.islink(current):
            return False
        current = os.path.join(os.path.dirname(current), os.readlink(current))
    return False


def _probe_in_place(path: str) -> None:
    mode = os.stat(path).st_mode
    if stat.S_ISSOCK(mode):
        raise OutputError(f"{path}: cannot write: is a socket; give a file, device or FIFO")
    if not os.access(path, os.W_OK):
        raise cannot_write(path, PermissionError(errno.EACCES, os.strerror(errno.EACCES)))
    if not stat.S_ISCHR(mode):
        return  # opening a FIFO to probe it would hand its reader an early end of file
    try:
        fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
    except OSError as exc:
        raise cannot_write(path, exc) from None
    try:
        os.write(fd, b"")
    except OSError as exc:
        raise cannot_write(path, exc) from None
    finally:
        os.close(fd)


def _replace_atomically(target: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", dir=target.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        if target.exists():
            os.chmod(tmp, target.stat().st_mode & 0o777)
        else:
            os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def cannot_write(path: str, exc: OSError) -> OutputError:
    reason = {
        errno.ENOSPC: "no space left on device; free some or write elsewhere",
        errno.ENOENT: "no file can be made there; choose another path with -o",
        errno.EACCES: "permission denied; choose a writable path with -o",
        errno.EPERM: "permission denied; choose a writable path with -o",
        errno.EROFS: "read-only file system; choose a writable path with -o",
    }.get(exc.errno or 0, (exc.strerror or str(exc)).lower())
    return OutputError(f"{path}: cannot write: {reason}")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def dumps_jsonl(records: Iterable[dict[str, Any]]) -> str:
    return "".join(json.dumps(r, ensure_ascii=False, separators=(", ", ": ")) + "\n" for r in records)
