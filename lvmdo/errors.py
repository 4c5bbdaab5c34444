"""Errors lvmdo reports to users.

Input errors carry the file, the dotted field and the allowed range so the CLI can print one
line ``file:field: problem (allowed: ...)`` and exit with code 2.
"""


class LvmdoError(Exception):
    """Base class of every error lvmdo raises on purpose."""


class StudyError(LvmdoError, ValueError):
    """Bad input in a study file (or a ``--set`` override)."""

    def __init__(self, field: str, problem: str, allowed: str | None = None, file: str | None = None):
        self.field = field
        self.problem = problem
        self.allowed = allowed
        self.file = file
        super().__init__(self.one_line())

    def one_line(self) -> str:
        where = ":".join(p for p in (self.file, self.field) if p)
        tail = f" (allowed: {self.allowed})" if self.allowed else ""
        return f"{where}: {self.problem}{tail}" if where else f"{self.problem}{tail}"

    def with_file(self, file: str) -> "StudyError":
        return StudyError(self.field, self.problem, self.allowed, file)

    def under(self, prefix: str) -> "StudyError":
        """The same error with its field placed under a dotted ``prefix``."""
        field = f"{prefix}.{self.field}" if self.field else prefix
        return StudyError(field, self.problem, self.allowed, self.file)
