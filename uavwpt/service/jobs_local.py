"""Jobs without Redis: a small pool of worker processes owned by the API process.

Each slot is one spawned process that plans one job at a time; a cancel terminates the
slot's process (a real stop) and starts a fresh one. Jobs live in memory: they are lost
when the API stops (use Redis for durability).
"""

from __future__ import annotations

import functools
import multiprocessing as mp
import multiprocessing.connection
import threading
import time
import uuid
from collections import deque
from dataclasses import dataclass, field
from multiprocessing.connection import Connection
from typing import Any, cast

from ..schema.plan import Plan
from .callbacks import CallbackState, deliver_in_background
from .job_backends import (
    OUTCOMES,
    IdempotencyConflict,
    JobFinished,
    JobSpec,
    JobView,
    Progress,
    callback_body,
    now,
    page_of,
)
from .settings import Settings


def _slot_main(conn: Connection) -> None:
    from ..solvers.warmup import warm_up
    from .tasks import plan_job

    warm_up()
    conn.send(("ready", None, None))
    while True:
        msg = conn.recv()
        if msg is None:
            return
        job_id, body, time_limit_s, mode_reason = msg
        try:
            plan = plan_job(
                body,
                time_limit_s,
                "quality",
                mode_reason,
                functools.partial(_send_progress, conn, job_id),
            )
            conn.send(("done", job_id, plan))
        except Exception as exc:  # a failed plan ends the job, not the slot
            conn.send(("error", job_id, f"{type(exc).__name__}: {exc}"))


def _send_progress(conn: Connection, job_id: str, state: Any) -> None:
    conn.send(("progress", job_id, state))


@dataclass
class _Record:
    view: JobView
    spec: JobSpec
    plan_json: str | None = None


@dataclass
class _Slot:
    process: Any
    conn: Connection
    job_id: str | None = None
    ready: bool = False
    started: float = field(default_factory=time.time)


WATCHDOG_SLACK = 0.2  # a job may overrun its limit by job_grace_s plus this share of it


class LocalJobs:
    name = "local"

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.ctx = mp.get_context("spawn")
        self.lock = threading.RLock()
        self.jobs: dict[str, _Record] = {}
        self.idempotency: dict[str, tuple[str, str]] = {}
        self.pending: deque[str] = deque()
        self.counts = dict.fromkeys(OUTCOMES, 0)
        self.slots = [self._spawn() for _ in range(settings.local_workers)]
        self.stopping = False
        self.thread = threading.Thread(target=self._loop, name="local-jobs", daemon=True)
        self.thread.start()

    def _spawn(self) -> _Slot:
        parent, child = self.ctx.Pipe()
        process = self.ctx.Process(target=_slot_main, args=(child,), daemon=True)
        process.start()
        child.close()
        return _Slot(process, parent)

    # --- the interface

    def submit(self, spec: JobSpec) -> tuple[JobView, bool]:
        with self.lock:
            if spec.idempotency_key:
                known = self.idempotency.get(spec.idempotency_key)
                if known is not None:
                    if known[0] != spec.body_hash:
                        raise IdempotencyConflict("this Idempotency-Key was used with another body")
                    if known[1] in self.jobs:
                        return self.jobs[known[1]].view.model_copy(), False
            job_id = uuid.uuid4().hex
            view = JobView(
                job_id=job_id,
                status="queued",
                mode_reason=spec.mode_reason,
                created_at=now(),
                callback=CallbackState(url=spec.callback_url) if spec.callback_url else None,
            )
            self.jobs[job_id] = _Record(view, spec)
            if spec.idempotency_key:
                self.idempotency[spec.idempotency_key] = (spec.body_hash, job_id)
            self.pending.append(job_id)
            return view.model_copy(), True

    def get(self, job_id: str, owner: str | None = None) -> JobView | None:
        with self.lock:
            rec = self.jobs.get(job_id)
            if rec is None or (owner is not None and rec.spec.owner != owner):
                return None
            view = rec.view.model_copy(deep=True)
            if view.status == "succeeded" and rec.plan_json is not None:
                view.plan = Plan.model_validate_json(rec.plan_json)
            return view

    def list(
        self, status: str | None, limit: int, cursor: str | None, owner: str | None = None
    ) -> tuple[list[JobView], str | None]:
        with self.lock:
            views = [
                r.view.model_copy(deep=True)
                for r in self.jobs.values()
                if owner is None or r.spec.owner == owner
            ]
        return page_of(views, status, limit, cursor)

    def active(self, owner: str) -> int:
        with self.lock:
            return sum(
                1
                for r in self.jobs.values()
                if r.spec.owner == owner and r.view.status in ("queued", "running")
            )

    def cancel(self, job_id: str, owner: str | None = None) -> JobView | None:
        with self.lock:
            rec = self.jobs.get(job_id)
            if rec is None or (owner is not None and rec.spec.owner != owner):
                return None
            if rec.view.status not in ("queued", "running"):
                raise JobFinished(rec.view.model_copy(deep=True))
            if rec.view.status == "queued":
                self.pending.remove(job_id)
                self._end(rec, "cancelled", "cancelled by DELETE /jobs/{id}")
            elif rec.view.status == "running":
                for i, slot in enumerate(self.slots):
                    if slot.job_id == job_id:
                        slot.process.terminate()
                        slot.process.join(5)
                        self.slots[i] = self._spawn()
                self._end(rec, "cancelled", "cancelled by DELETE /jobs/{id}")
        return self.get(job_id)

    def depth(self) -> dict[str, int]:
        with self.lock:
            return {
                "queued": len(self.pending),
                "running": sum(1 for s in self.slots if s.job_id is not None),
            }

    def outcomes(self) -> dict[str, int]:
        with self.lock:
            return dict(self.counts)

    def ping(self) -> str | None:
        alive = sum(1 for s in self.slots if s.process.is_alive())
        return None if alive else "no local worker process is alive"

    def close(self) -> None:
        self.stopping = True
        self.thread.join(5)
        for slot in self.slots:
            slot.process.terminate()
            slot.process.join(5)

    # --- the dispatcher thread

    def _end(
        self, rec: _Record, status: str, reason: str | None = None, outcome: str | None = None
    ) -> None:
        rec.view.status = status  # type: ignore[assignment]
        rec.view.ended_at = now()
        rec.view.reason = reason
        self.counts[outcome or status] += 1
        if rec.view.callback is not None:
            view = self.get(rec.view.job_id)
            assert view is not None
            body, event = callback_body(view)
            deliver_in_background(
                rec.view.callback.url,
                body,
                event,
                self.settings,
                functools.partial(self._set_callback, rec),
            )

    def _set_callback(self, rec: _Record, state: CallbackState) -> None:
        with self.lock:
            rec.view.callback = state.model_copy()

    def _loop(self) -> None:
        while not self.stopping:
            with self.lock:
                self._reap()
                self._watch()
                self._dispatch()
                self._expire()
            conns = [s.conn for s in self.slots]
            for conn in cast(list[Connection], mp.connection.wait(conns, timeout=0.05)):
                try:
                    kind, job_id, payload = conn.recv()
                except (EOFError, OSError):
                    continue  # the slot died: _reap handles it
                with self.lock:
                    self._on_message(conn, kind, job_id, payload)

    def _on_message(self, conn: Connection, kind: str, job_id: str | None, payload: Any) -> None:
        slot = next((s for s in self.slots if s.conn is conn), None)
        if slot is None:
            return
        if kind == "ready":
            slot.ready = True
            return
        rec = self.jobs.get(job_id or "")
        if rec is None or rec.view.status != "running" or slot.job_id != job_id:
            return
        if kind == "progress":
            rec.view.progress = Progress(**payload)
        elif kind == "done":
            rec.plan_json = payload
            slot.job_id = None
            self._end(rec, "succeeded")
        elif kind == "error":
            slot.job_id = None
            self._end(rec, "failed", payload)

    def _reap(self) -> None:
        for i, slot in enumerate(self.slots):
            if slot.process.is_alive():
                continue
            if slot.job_id is not None and slot.job_id in self.jobs:
                rec = self.jobs[slot.job_id]
                if rec.view.status == "running":
                    why = f"the worker process died (exit code {slot.process.exitcode})"
                    if len(rec.view.retried) < self.settings.job_retries:
                        rec.view.retried.append(why)
                        rec.view.status = "queued"
                        self.counts["retried"] += 1
                        self.pending.appendleft(slot.job_id)
                    else:
                        self._end(rec, "failed", why, outcome="lost")
            self.slots[i] = self._spawn()

    def _watch(self) -> None:
        """A job past its time limit plus grace is killed and failed with the reason."""
        t = now()
        for i, slot in enumerate(self.slots):
            rec = self.jobs.get(slot.job_id or "")
            if rec is None or rec.view.started_at is None:
                continue
            limit = rec.spec.time_limit_s
            grace = self.settings.job_grace_s + WATCHDOG_SLACK * limit
            if (t - rec.view.started_at).total_seconds() > limit + grace:
                slot.process.terminate()
                slot.process.join(5)
                self.slots[i] = self._spawn()
                self._end(
                    rec,
                    "failed",
                    f"ran past its time limit of {limit:g} s plus "
                    f"{grace:g} s of grace: stopped by the watchdog",
                )

    def _dispatch(self) -> None:
        for slot in self.slots:
            if not self.pending:
                return
            if slot.job_id is not None or not slot.ready:
                continue
            job_id = self.pending.popleft()
            rec = self.jobs[job_id]
            rec.view.status = "running"
            rec.view.started_at = now()
            rec.view.attempt += 1
            rec.view.worker = f"local-{self.slots.index(slot)}"
            slot.job_id = job_id
            slot.conn.send((job_id, rec.spec.body, rec.spec.time_limit_s, rec.spec.mode_reason))

    def _expire(self) -> None:
        t = now()
        ttl = self.settings.result_ttl_s
        old = [
            j
            for j, r in self.jobs.items()
            if r.view.ended_at is not None and (t - r.view.ended_at).total_seconds() > ttl
        ]
        for j in old:
            del self.jobs[j]
        if old:
            self.idempotency = {k: v for k, v in self.idempotency.items() if v[1] in self.jobs}
