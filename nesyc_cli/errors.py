"""One error hierarchy. Only the CLI edge turns these into a stderr line and an exit code."""

from __future__ import annotations


class NesycError(Exception):
    """Base of every error that nesyc reports to a user instead of a traceback."""

    exit_code = 1


class InputError(NesycError):
    """Bad input data, located as FILE:LINE where possible."""

    def __init__(self, reason: str, source: str | None = None, line: int | None = None):
        self.reason, self.source, self.line = reason, source, line
        where = source if line is None else f"{source}:{line}"
        super().__init__(f"{where}: {reason}" if source else reason)


class RuleError(InputError):
    """A rule program that clingo rejects or that nesyc refuses to run."""


class UsageError(NesycError):
    """Options that do not fit together."""

    exit_code = 2


class OutputError(NesycError):
    """An output that cannot be written."""


class LLMError(NesycError):
    """A model call that failed, or a reply that cannot be used."""


class PlanningError(NesycError):
    """No plan within the limits given."""


class EnvError(NesycError):
    """An environment that cannot be built or used as asked."""


class LimitError(NesycError):
    """A grounding or solving that went past its time or size limit (`kind` is "time" or "size")."""

    def __init__(self, message: str, kind: str = "time"):
        super().__init__(message)
        self.kind = kind

    def __reduce__(self):
        return (type(self), (str(self), self.kind))
