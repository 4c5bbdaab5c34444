"""One result type for every study kind."""
from __future__ import annotations

from dataclasses import dataclass, field

#: statuses that count as a success (exit code 0)
SUCCESS = ("optimal", "acceptable")
STATUSES = ("optimal", "acceptable", "not_converged", "failed")


@dataclass
class Result:
    kind: str
    status: str
    summary: dict
    #: extra objects a report needs (solution arrays, problem, ...), never written as JSON
    data: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"unknown status {self.status!r}")
        self.summary.setdefault("status", self.status)

    @property
    def converged(self) -> bool:
        return self.status in SUCCESS
