"""Ground and lifted atoms as plain Python data, parsed without clingo.

`at(mug_1,countertop_1)` becomes `Term("at", (Term("mug_1"), Term("countertop_1")))`.
Numbers become ints; quoted strings and variables keep their text as the name.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from functools import lru_cache

_TOKEN = re.compile(r'\s*(?:(-?\d+)|("(?:[^"\\]|\\.)*")|([A-Za-z_][A-Za-z0-9_\']*)|(.))')
# arithmetic in rules (`T+1`, `-holds(F,T+1)`): the operator is the name, printed infix, by precedence
INFIX = {"+": 1, "-": 1, "*": 2, "/": 2, "\\": 2, "**": 3}


@dataclass(frozen=True, slots=True)
class Term:
    name: str
    args: tuple = ()

    def __str__(self) -> str:
        if not self.args:
            return self.name
        if self.name in INFIX:
            return _infix(self)
        return f"{self.name}({','.join(str(a) for a in self.args)})"

    @property
    def arity(self) -> int:
        return len(self.args)

    @property
    def signature(self) -> tuple[str, int]:
        return self.name, len(self.args)

    @property
    def is_variable(self) -> bool:
        return not self.args and (self.name[:1].isupper() or self.name.startswith("_"))


_UNARY = max(INFIX.values()) + 1


def _infix(term: Term) -> str:
    if len(term.args) == 1:
        return f"{term.name}{_operand(term.args[0], _UNARY)}"
    left, right = term.args
    level = INFIX[term.name]
    return f"{_operand(left, level)}{term.name}{_operand(right, level + 1)}"


def _operand(term: Term | int, level: int) -> str:
    """An operand, in parentheses where its operator binds less tightly than `level`."""
    if isinstance(term, Term) and len(term.args) == 2 and INFIX.get(term.name, level) < level:
        return f"({term})"
    return str(term)


class TermSyntaxError(ValueError):
    pass


MAX_DEPTH = 100


def shown(text: str, limit: int = 80) -> str:
    """An atom's text for a message: quoted, and cut short when long."""
    return repr(text if len(text) <= limit else text[: limit - 3] + "...")


@lru_cache(maxsize=200_000)
def parse_term(text: str) -> Term | int:
    """Parse one term; raise TermSyntaxError with a short reason."""
    tokens = [m for m in _TOKEN.finditer(text) if m.group(0).strip()]
    pos = 0

    def take() -> re.Match:
        nonlocal pos
        if pos >= len(tokens):
            raise TermSyntaxError(f"unexpected end of atom {shown(text)}")
        pos += 1
        return tokens[pos - 1]

    def term(depth: int) -> Term | int:
        if depth > MAX_DEPTH:
            raise TermSyntaxError(f"atom nested deeper than {MAX_DEPTH} levels: {shown(text)}")
        tok = take()
        number, string, name, other = tok.groups()
        if number is not None:
            if len(number.lstrip("-")) > 10 or not -(2**31) <= int(number) < 2**31:
                raise TermSyntaxError(
                    f"number {shown(number, 20)} is out of clingo's range in atom {shown(text)}"
                )
            return int(number)
        if string is not None:
            return Term(string)
        if name is None:
            raise TermSyntaxError(f"unexpected {other!r} in atom {shown(text)}")
        if pos < len(tokens) and tokens[pos].group(4) == "(":
            take()
            args = [term(depth + 1)]
            while (sep := take().group(4)) == ",":
                args.append(term(depth + 1))
            if sep != ")":
                raise TermSyntaxError(f"expected ',' or ')' in atom {shown(text)}")
            return Term(name, tuple(args))
        return Term(name)

    if not text.strip():
        raise TermSyntaxError("empty atom")
    foreign = next((t.group(4) for t in tokens if t.group(4) and not t.group(4).isascii()), None)
    if foreign is not None:
        raise TermSyntaxError(
            f"non-ASCII character {foreign!r} in atom {shown(text)}: names must be ASCII letters, "
            "digits and _ (as clingo's are); write it in ASCII"
        )
    result = term(1)
    if pos != len(tokens):
        raise TermSyntaxError(f"unexpected {shown(tokens[pos].group(0).strip())} after atom {shown(text)}")
    return result


_BRACKETS = re.compile(r'"(?:[^"\\\n]|\\.)*"|%\*.*?\*%|%[^\n]*|[(\[{]|[)\]}]', re.S)


def too_deep_line(text: str, limit: int = MAX_DEPTH) -> int | None:
    """The line where rule text first nests brackets deeper than `limit` (strings and comments aside).

    Deep enough nesting overflows the C stack of clingo's parser, so it is refused before clingo sees it.
    """
    if sum(text.count(c) for c in "([{") <= limit:
        return None
    depth = 0
    for match in _BRACKETS.finditer(text):
        token = match.group()
        if token in ("(", "[", "{"):
            depth += 1
            if depth > limit:
                return text.count("\n", 0, match.start()) + 1
        elif token in (")", "]", "}"):
            depth = max(depth - 1, 0)
    return None


def parse_atom(text: str) -> Term:
    """Parse a predicate atom (not a bare number or variable)."""
    result = parse_term(text)
    if isinstance(result, int) or result.is_variable or result.name.startswith('"'):
        raise TermSyntaxError(f"{shown(text)} is not an atom")
    return result


def constants(term: Term | int) -> list[Term | int]:
    """The constant arguments of an atom, depth first, in order of appearance."""
    out: list[Term | int] = []

    def walk(t: Term | int, top: bool) -> None:
        if isinstance(t, int) or not t.args:
            if not top:
                out.append(t)
            return
        for a in t.args:
            walk(a, False)

    walk(term, True)
    return out


def constant_names(atom_text: str) -> set[str]:
    """The names of the constants in an atom's arguments: `at(mug_1,c(2))` -> {"mug_1", "2"}."""
    return {str(c) for c in constants(parse_atom(atom_text))}


def named_constants(atoms: Iterable[str]) -> set[str]:
    """The names of the non-numeric constants in the atoms' arguments; atoms that do not parse are skipped."""
    out: set[str] = set()
    for atom in atoms:
        try:
            out.update(c.name for c in constants(parse_atom(atom)) if isinstance(c, Term))
        except TermSyntaxError:
            continue
    return out


def unify(pattern: Term | int, term: Term | int, binding: dict[str, str]) -> bool:
    """Match a pattern with variables against a ground term, extending `binding` (variable -> text).

    `_` matches anything and binds nothing. On failure `binding` may hold part of the match."""
    if isinstance(pattern, int) or isinstance(term, int):
        return str(pattern) == str(term)
    if pattern.is_variable:
        return pattern.name == "_" or binding.setdefault(pattern.name, str(term)) == str(term)
    if pattern.name != term.name or len(pattern.args) != len(term.args):
        return False
    return all(unify(a, b, binding) for a, b in zip(pattern.args, term.args, strict=True))


def substitute(term: Term | int, binding: dict[str, str]) -> str:
    """The term's text with its variables replaced as `binding` says (others kept as they are)."""
    if isinstance(term, int):
        return str(term)
    if term.is_variable:
        return binding.get(term.name, term.name)
    if not term.args:
        return term.name
    return f"{term.name}({','.join(substitute(a, binding) for a in term.args)})"


def variables(term: Term | int) -> set[str]:
    """The names of the variables in a term (`_` included)."""
    if isinstance(term, int):
        return set()
    if term.is_variable:
        return {term.name}
    return set().union(*(variables(a) for a in term.args)) if term.args else set()


def rename(term: Term | int, mapping: dict[str, Term | int]) -> Term | int:
    """The term with the variables in `mapping` replaced by their terms."""
    if isinstance(term, int):
        return term
    if term.is_variable:
        return mapping.get(term.name, term)
    if not term.args:
        return term
    return Term(term.name, tuple(rename(a, mapping) for a in term.args))
