"""Jobs on Redis with RQ: the API enqueues, `uavwpt worker` processes run them."""

from __future__ import annotations

import builtins
import contextlib
import functools
import time
import uuid
from datetime import UTC, datetime
from typing import Any, cast
from urllib.parse import urlsplit

from redis import Redis
from redis.exceptions import RedisError
from rq import Callback, Queue, Retry
from rq.command import send_stop_job_command
from rq.exceptions import InvalidJobOperation, NoSuchJobError
from rq.job import Job, JobStatus
from rq.registry import StartedJobRegistry
from rq.serializers import JSONSerializer
from rq.timeouts import TimerDeathPenalty

from ..schema.plan import Plan
from .callbacks import CallbackState, deliver_in_background
from .job_backends import (
    OUTCOMES,
    IdempotencyConflict,
    JobFinished,
    JobSpec,
    JobView,
    Progress,
    QueueUnavailable,
    callback_body,
    make_cursor,
    read_cursor,
)
from .settings import Settings, redact_url
from .tasks import ATTEMPT_PREFIX, OUTCOMES_KEY, on_failure, on_stopped, on_success, rq_plan_job

IDEMPOTENCY_PREFIX = "uavwpt:idempotency:"
CALLBACKS_PREFIX = "uavwpt:callbacks:"  # + queue name: jobs whose callback is not yet sent
CALLBACK_STATE_PREFIX = "uavwpt:callback:"  # + job id: its CallbackState
INDEX_PREFIX = "uavwpt:jobs:"  # + queue name: a sorted set of job ids by creation time
CANCEL_PREFIX = "uavwpt:cancel:"  # + job id: why the API cancelled it
ACTIVE_PREFIX = "uavwpt:active:"  # + owner: job ids maybe still queued or running
LIST_SCAN_MAX = 2000  # jobs one GET /v1/jobs page reads at most (then a cursor goes on)
JOB_TIMEOUT_MARGIN_S = 60
# RQ keeps a running job in its StartedJobRegistry until min(job time left, heartbeat
# interval) + 60 s after the worker's last heartbeat; cleaning up "that far ahead" finds
# jobs whose worker has been silent for heartbeat_timeout_s.
RQ_HEARTBEAT_SLACK_S = 60

_STATUS = {
    JobStatus.QUEUED: "queued",
    JobStatus.DEFERRED: "queued",
    JobStatus.SCHEDULED: "queued",
    JobStatus.STARTED: "running",
    JobStatus.FINISHED: "succeeded",
    JobStatus.FAILED: "failed",
    JobStatus.STOPPED: "cancelled",
    JobStatus.CANCELED: "cancelled",
}


def _ts(dt: datetime | None) -> datetime | None:
    """RQ's times (UTC, naive in some versions) as aware datetimes."""
    if dt is None:
        return None
    return dt if dt.tzinfo is not None else dt.replace(tzinfo=UTC)


class RedisJobs:
    name = "redis"

    def __init__(self, settings: Settings, connection: Redis | None = None) -> None:
        self.settings = settings
        # Any: redis-py types a reply as bytes | str whatever the connection decodes (this
        # one decodes nothing: bytes)
        self.redis: Any = connection or Redis.from_url(
            settings.redis_url or "redis://127.0.0.1:6379",
            socket_connect_timeout=2,
            socket_timeout=5,
        )
        self.queue = Queue(settings.queue_name, connection=self.redis, serializer=JSONSerializer)
        self.index = INDEX_PREFIX + settings.queue_name
        self.where = redact_url(settings.redis_url)
        self.callbacks = CALLBACKS_PREFIX + settings.queue_name

    def _guard(self, fn, *args):
        try:
            return fn(*args)
        except RedisError as exc:
            raise QueueUnavailable(
                f"Redis at {self.where}: {_redacted(exc, self.settings)}"
            ) from exc

    def submit(self, spec: JobSpec) -> tuple[JobView, bool]:
        return self._guard(self._submit, spec)

    def _submit(self, spec: JobSpec) -> tuple[JobView, bool]:
        job_id = uuid.uuid4().hex
        if spec.idempotency_key:
            key = f"{IDEMPOTENCY_PREFIX}{self.settings.queue_name}:{spec.idempotency_key}"
            value = f"{spec.body_hash}:{job_id}"
            if not self.redis.set(key, value, nx=True, ex=self.settings.result_ttl_s):
                old = (self.redis.get(key) or b"").decode()
                old_hash, _, old_id = old.partition(":")
                if old_hash != spec.body_hash:
                    raise IdempotencyConflict("this Idempotency-Key was used with another body")
                for _ in range(40):  # the holder may be between its SET and its enqueue
                    view = self._get(old_id)
                    if view is not None:
                        return view, False
                    time.sleep(0.05)
                self.redis.set(key, value, ex=self.settings.result_ttl_s)  # it never came
        ttl = self.settings.result_ttl_s
        created = time.time()
        self.queue.enqueue_call(
            rq_plan_job,
            kwargs={
                "body": spec.body,
                "time_limit_s": spec.time_limit_s,
                "mode": "quality",
                "mode_reason": spec.mode_reason,
            },
            timeout=int(spec.time_limit_s + JOB_TIMEOUT_MARGIN_S),
            result_ttl=ttl,
            failure_ttl=ttl,
            ttl=ttl,
            job_id=job_id,
            retry=Retry(max=self.settings.job_retries) if self.settings.job_retries else None,
            on_success=Callback(on_success),
            on_failure=Callback(on_failure),
            on_stopped=Callback(on_stopped),
            meta={"mode_reason": spec.mode_reason, "created_at": created, "owner": spec.owner},
            description=f"plan {len(spec.body.get('iotds', []))} IoTDs",
        )
        self.redis.zadd(self.index, {job_id: created})
        self.redis.sadd(ACTIVE_PREFIX + spec.owner, job_id)
        if spec.callback_url:
            self._save_callback(job_id, CallbackState(url=spec.callback_url))
            self.redis.sadd(self.callbacks, job_id)
        view = self.get(job_id)
        assert view is not None
        return view, True

    def sweep_lost(self) -> None:
        """Retry or fail running jobs whose worker stopped sending heartbeats."""
        registry = StartedJobRegistry(queue=self.queue, death_penalty_class=TimerDeathPenalty)
        seconds, micros = self.redis.time()  # Redis's clock, not this host's
        cutoff = (
            seconds
            + micros / 1e6
            + RQ_HEARTBEAT_SLACK_S
            + self.settings.worker_heartbeat_s
            - self.settings.heartbeat_timeout_s
        )
        registry.cleanup(timestamp=cutoff)

    def deliver_ended(self) -> None:
        """Send the callbacks of jobs that have ended. SREM decides which API process sends
        one: exactly one, also with several."""
        for member in self.redis.smembers(self.callbacks):
            job_id = member.decode()
            view = self._get(job_id)
            if view is None:
                self.redis.srem(self.callbacks, member)
            elif (
                view.status in ("succeeded", "failed", "cancelled")
                and view.callback
                and self.redis.srem(self.callbacks, member)
            ):
                body, event = callback_body(view)
                deliver_in_background(
                    view.callback.url,
                    body,
                    event,
                    self.settings,
                    functools.partial(self._save_callback, job_id),
                )

    def _save_callback(self, job_id: str, state: CallbackState) -> None:
        with contextlib.suppress(RedisError):  # a lost state write does not stop the send
            self.redis.set(
                CALLBACK_STATE_PREFIX + job_id,
                state.model_dump_json(),
                ex=self.settings.result_ttl_s,
            )

    def get(self, job_id: str, owner: str | None = None) -> JobView | None:
        return self._guard(self._get, job_id, owner)

    def _fetch(self, job_id: str, owner: str | None) -> Job | None:
        try:
            job = Job.fetch(job_id, connection=self.redis, serializer=JSONSerializer)
        except NoSuchJobError:
            return None
        if owner is not None and (job.meta or {}).get("owner", "anonymous") != owner:
            return None
        return job

    def active(self, owner: str) -> int:
        def count() -> int:
            key = ACTIVE_PREFIX + owner
            n = 0
            for member in self.redis.smembers(key):
                view = self._get(member.decode())
                if view is None or view.status not in ("queued", "running"):
                    self.redis.srem(key, member)
                else:
                    n += 1
            return n

        return self._guard(count)

    def _get(self, job_id: str, owner: str | None = None) -> JobView | None:
        job = self._fetch(job_id, owner)
        if job is None:
            return None
        if job.get_status(refresh=True) == JobStatus.STARTED:
            self.sweep_lost()
        job.refresh()
        return self._view(job, with_plan=True)

    def list(
        self, status: str | None, limit: int, cursor: str | None, owner: str | None = None
    ) -> tuple[builtins.list[JobView], str | None]:
        return self._guard(self._list, status, limit, cursor, owner)

    def _list(
        self, status: str | None, limit: int, cursor: str | None, owner: str | None
    ) -> tuple[builtins.list[JobView], str | None]:
        self.redis.zremrangebyscore(
            self.index, "-inf", time.time() - self.settings.result_ttl_s - 3600
        )
        after = read_cursor(cursor) if cursor else (float("inf"), "")
        top: float | str = after[0] if cursor else "+inf"
        page: builtins.list[tuple[float, JobView]] = []
        expired: builtins.list[bytes] = []
        scanned = 0
        try:
            return self._scan(page, expired, scanned, top, after, cursor, status, limit, owner)
        finally:
            if expired:
                self.redis.zrem(self.index, *expired)

    def _scan(
        self,
        page: builtins.list,
        expired: builtins.list,
        scanned: int,
        top: float | str,
        after: tuple[float, str],
        cursor: str | None,
        status: str | None,
        limit: int,
        owner: str | None,
    ) -> tuple[builtins.list[JobView], str | None]:
        while scanned < LIST_SCAN_MAX:
            chunk = self.redis.zrevrangebyscore(
                self.index, top, "-inf", start=scanned, num=100, withscores=True
            )
            if not chunk:
                return [v for _, v in page], None
            scanned += len(chunk)
            ids = [m.decode() for m, _ in chunk]
            fetched = Job.fetch_many(ids, self.redis, serializer=JSONSerializer)
            for (member, score), job in zip(chunk, fetched, strict=True):
                if job is None:  # expired: dropped after the scan, not to shift its offsets
                    expired.append(member)
                    continue
                if cursor and (score, member.decode()) >= after:
                    continue
                if owner is not None and (job.meta or {}).get("owner", "anonymous") != owner:
                    continue
                view = self._view(job, with_plan=False)
                if status is None or view.status == status:
                    page.append((score, view))
                if len(page) > limit:
                    last = page[limit - 1]
                    return [v for _, v in page[:limit]], make_cursor(last[0], last[1].job_id)
        # scanned LIST_SCAN_MAX: go on from the last one read
        member, score = chunk[-1]
        return [v for _, v in page], make_cursor(score, member.decode())

    def _attempt(self, job_id: str, meta: dict) -> int:
        latest = self.redis.get(ATTEMPT_PREFIX + job_id)
        return int(latest) if latest is not None else int(meta.get("attempt", 0))

    def _view(self, job: Job, with_plan: bool) -> JobView:
        status = job.get_status(refresh=False)
        meta = job.meta or {}
        view = JobView(
            job_id=job.id,
            status=_STATUS.get(status, "queued"),
            mode_reason=meta.get("mode_reason"),
            created_at=meta.get("created_at"),
            started_at=_ts(job.started_at),
            ended_at=_ts(job.ended_at),
            attempt=self._attempt(job.id, meta),
            worker=job.worker_name,
            retried=_retried(meta.get("failures", []), status),
        )
        if meta.get("progress") and view.status in ("running", "succeeded", "failed", "cancelled"):
            view.progress = Progress(**meta["progress"])
        raw = self.redis.get(CALLBACK_STATE_PREFIX + job.id)
        if raw:
            view.callback = CallbackState.model_validate_json(raw)
        if view.status == "succeeded" and with_plan:
            view.plan = Plan.model_validate_json(cast(str, job.return_value()))
        elif view.status == "failed":
            view.reason = meta.get("reason") or _last_line(job)
        elif view.status == "cancelled":
            said = self.redis.get(CANCEL_PREFIX + job.id)
            view.reason = said.decode() if said else meta.get("reason", "cancelled")
        return view

    def cancel(self, job_id: str, owner: str | None = None) -> JobView | None:
        return self._guard(self._cancel, job_id, owner)

    def _cancel(self, job_id: str, owner: str | None) -> JobView | None:
        job = self._fetch(job_id, owner)
        if job is None:
            return None
        status = job.get_status(refresh=True)
        if status not in (
            JobStatus.QUEUED,
            JobStatus.DEFERRED,
            JobStatus.SCHEDULED,
            JobStatus.STARTED,
        ):
            view = self._get(job_id)
            assert view is not None
            raise JobFinished(view)  # the reason it ended with stays as it is
        # the API's word in a key of its own: the worker writes the job's meta meanwhile
        self.redis.set(
            CANCEL_PREFIX + job_id, "cancelled by DELETE /jobs/{id}", ex=self.settings.result_ttl_s
        )
        if status in (JobStatus.QUEUED, JobStatus.DEFERRED, JobStatus.SCHEDULED):
            try:
                job.cancel()
            except InvalidJobOperation:  # cancelled or ended meanwhile (another DELETE)
                view = self._get(job_id)
                assert view is not None
                if view.status in ("queued", "running"):
                    raise
                raise JobFinished(view) from None
            self.redis.hincrby(OUTCOMES_KEY, "cancelled", 1)
        elif status == JobStatus.STARTED:
            with contextlib.suppress(InvalidJobOperation):  # it ended meanwhile
                send_stop_job_command(self.redis, job.id)
            for _ in range(50):  # the worker kills the work horse: wait for the status
                if job.get_status(refresh=True) != JobStatus.STARTED:
                    break
                time.sleep(0.05)
        return self._get(job_id)

    def depth(self) -> dict[str, int]:
        def read() -> dict[str, int]:
            return {
                "queued": self.queue.count,
                "running": StartedJobRegistry(queue=self.queue).count,
            }

        return self._guard(read)

    def outcomes(self) -> dict[str, int]:
        raw = self._guard(self.redis.hgetall, OUTCOMES_KEY)
        counts = {k.decode(): int(v) for k, v in raw.items()}
        return {o: counts.get(o, 0) for o in OUTCOMES}

    def ping(self) -> str | None:
        try:
            self.redis.ping()
            return None
        except RedisError as exc:
            return f"Redis at {self.where} unreachable: {_redacted(exc, self.settings)}"

    def close(self) -> None:
        self.redis.close()


def _redacted(exc: Exception, settings: Settings) -> str:
    """An error's text without the Redis password, should the client library quote it."""
    text = str(exc)
    password = urlsplit(settings.redis_url or "").password
    return text.replace(password, "***") if password else text


def _retried(failures: list[str], status: str) -> list[str]:
    """Why earlier attempts ended: every failure, but a failed job's last is its reason."""
    return list(failures[:-1] if status == JobStatus.FAILED else failures)


def _last_line(job: Job) -> str:
    result = job.latest_result()
    text = (result.exc_string if result is not None else None) or "failed"
    lines = [line for line in text.strip().splitlines() if line.strip()]
    return lines[-1] if lines else "failed"
