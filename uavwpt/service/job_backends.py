"""Jobs behind one interface: Redis + RQ workers, or an in-process pool."""

from __future__ import annotations

import base64
import hashlib
import json
import math
from dataclasses import dataclass, field
from datetime import UTC, datetime
from typing import Any, Literal, Protocol

from pydantic import AwareDatetime, BaseModel, Field

from ..schema.plan import SCHEMA_VERSION, Plan
from .callbacks import CallbackState

Status = Literal["queued", "running", "succeeded", "failed", "cancelled"]
OUTCOMES = ("succeeded", "failed", "cancelled", "lost", "retried")


def now() -> datetime:
    return datetime.now(UTC)


class Progress(BaseModel):
    stage: str | None = None
    iteration: int | None = None
    best_energy_wh: float | None = None
    best_length_m: float | None = None
    elapsed_s: float | None = Field(None, description="seconds since the job started")
    hover_points: int | None = None
    updated_at: AwareDatetime | None = Field(None, description="RFC 3339")


class JobHead(BaseModel):
    """What every answer about a job starts with."""

    schema_version: str = SCHEMA_VERSION
    job_id: str
    status: Status
    mode: str = "quality"
    mode_reason: str | None = None


class JobView(JobHead):
    created_at: AwareDatetime | None = Field(None, description="RFC 3339")
    started_at: AwareDatetime | None = Field(None, description="RFC 3339")
    ended_at: AwareDatetime | None = Field(None, description="RFC 3339")
    attempt: int = 0
    worker: str | None = None
    retried: list[str] = []
    progress: Progress | None = None
    plan: Plan | None = Field(None, description="when succeeded")
    reason: str | None = Field(None, description="when failed or cancelled")
    callback: CallbackState | None = Field(None, description="the callback_url's delivery")


@dataclass
class JobSpec:
    body: dict[str, Any]
    time_limit_s: float
    mode_reason: str
    idempotency_key: str | None = None
    body_hash: str = field(default="")
    callback_url: str | None = None
    owner: str = "anonymous"  # the API key's name: only it sees the job

    def __post_init__(self) -> None:
        if not self.body_hash:
            self.body_hash = body_hash(self.body)


def body_hash(body: dict[str, Any]) -> str:
    return hashlib.sha256(
        json.dumps(body, sort_keys=True, separators=(",", ":")).encode()
    ).hexdigest()


class InvalidCursor(ValueError):
    """A list cursor this service did not give."""


def make_cursor(created: float, job_id: str) -> str:
    """The position after a job in the newest-first order (created, then job_id)."""
    raw = json.dumps([created, job_id]).encode()
    return base64.urlsafe_b64encode(raw).decode().rstrip("=")


def read_cursor(cursor: str) -> tuple[float, str]:
    try:
        t, job_id = json.loads(base64.urlsafe_b64decode(cursor + "=" * (-len(cursor) % 4)))
        if not math.isfinite(float(t)):
            raise ValueError("not a finite time")
        return float(t), str(job_id)
    except (ValueError, TypeError) as exc:
        raise InvalidCursor(f"cursor {cursor[:40]!r} is not one this service gave") from exc


def page_of(
    views: list[JobView], status: str | None, limit: int, cursor: str | None
) -> tuple[list[JobView], str | None]:
    """Newest first, after the cursor, of one status if given: a page and the next cursor."""

    def key(v: JobView) -> tuple[float, str]:
        return v.created_at.timestamp() if v.created_at else 0.0, v.job_id

    order = sorted(views, key=key, reverse=True)
    if cursor is not None:
        after = read_cursor(cursor)
        order = [v for v in order if key(v) < after]
    if status is not None:
        order = [v for v in order if v.status == status]
    page = order[:limit]
    return page, make_cursor(*key(page[-1])) if len(order) > limit else None


class JobFinished(Exception):
    """DELETE on a job that has ended: nothing to cancel."""

    def __init__(self, view: JobView) -> None:
        self.view = view
        super().__init__(f"job {view.job_id} has already ended: {view.status}")


class QueueUnavailable(RuntimeError):
    """The job queue cannot be reached."""


class IdempotencyConflict(ValueError):
    """The same Idempotency-Key came with another body."""


def callback_body(view: JobView) -> tuple[bytes, str]:
    """The callback's body (the job view, plan included) and its event name."""
    return view.model_dump_json().encode(), f"job.{view.status}"


class JobBackend(Protocol):
    name: str

    def submit(self, spec: JobSpec) -> tuple[JobView, bool]:
        """Queue a job; (view, created). An idempotency hit returns the earlier job."""

    def get(self, job_id: str, owner: str | None = None) -> JobView | None:
        """The job (None: no such job, or owner given and not its owner)."""

    def list(
        self, status: str | None, limit: int, cursor: str | None, owner: str | None = None
    ) -> tuple[list[JobView], str | None]:
        """Jobs newest first without their plans: a page and the cursor of the next."""

    def cancel(self, job_id: str, owner: str | None = None) -> JobView | None:
        """Cancel a queued or running job; JobFinished if it has ended."""

    def active(self, owner: str) -> int:
        """The owner's queued and running jobs."""

    def depth(self) -> dict[str, int]:
        """Jobs by state now: queued and running."""

    def outcomes(self) -> dict[str, int]:
        """Jobs ended so far, by outcome."""

    def ping(self) -> str | None:
        """None when reachable, else the reason."""

    def close(self) -> None: ...
