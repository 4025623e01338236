"""Jobs behind one interface: Redis + RQ workers, or an in-process pool."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol

from pydantic import BaseModel

Status = Literal["queued", "running", "succeeded", "failed", "cancelled"]
OUTCOMES = ("succeeded", "failed", "cancelled", "lost", "retried")


class Progress(BaseModel):
    stage: str | None = None
    iteration: int | None = None
    best_energy_wh: float | None = None
    best_length_m: float | None = None
    elapsed_s: float | None = None
    hover_points: int | None = None


class JobView(BaseModel):
    job_id: str
    status: Status
    mode: str = "quality"
    mode_reason: str | None = None
    created_at: float | None = None
    started_at: float | None = None
    ended_at: float | None = None
    attempt: int = 0
    worker: str | None = None
    retried: list[str] = []
    progress: Progress | None = None
    plan: dict[str, Any] | None = None
    reason: str | None = None


@dataclass
class JobSpec:
    body: dict[str, Any]
    time_limit_s: float
    mode_reason: str
    idempotency_key: str | None = None
    body_hash: str = field(default="")

    def __post_init__(self) -> None:
        if not self.body_hash:
            self.body_hash = body_hash(self.body)


def body_hash(body: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(body, sort_keys=True, separators=(",", ":"))
                          .encode()).hexdigest()


class QueueUnavailable(RuntimeError):
    """The job queue cannot be reached."""


class IdempotencyConflict(ValueError):
    """The same Idempotency-Key came with another body."""


class JobBackend(Protocol):
    name: str

    def submit(self, spec: JobSpec) -> tuple[JobView, bool]:
        """Queue a job; (view, created). An idempotency hit returns the earlier job."""

    def get(self, job_id: str) -> JobView | None: ...

    def cancel(self, job_id: str) -> JobView | None: ...

    def depth(self) -> dict[str, int]:
        """Jobs by state now: queued and running."""

    def outcomes(self) -> dict[str, int]:
        """Jobs ended so far, by outcome."""

    def ping(self) -> str | None:
        """None when reachable, else the reason."""

    def close(self) -> None: ...
