"""The work of a quality job, shared by the RQ worker and the in-process pool."""

from __future__ import annotations

import contextlib
import functools
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

from redis.exceptions import RedisError

from ..schema.request import parse_layout
from ..solvers.pipeline import plan_layout
from ..solvers.planners import needs

if TYPE_CHECKING:  # types only: the back ends and the SLM load when a job needs them
    from rq.job import Job

    from ..solvers.agentic.backends import Backend
    from ..solvers.slm.runtime import SlmRuntime
    from .settings import Settings

OUTCOMES_KEY = "uavwpt:job_outcomes"
ATTEMPT_PREFIX = "uavwpt:attempt:"  # + job id: the number of its latest attempt
_MY_ATTEMPT: dict[str, int] = {}  # job id -> the attempt this work horse runs
Report = Callable[[dict[str, Any]], None]


class ThrottledProgress:
    """Turns pipeline progress into a dict for the job, at most every `every_s`."""

    def __init__(self, report: Report, every_s: float = 0.5) -> None:
        self.report = report
        self.every_s = every_s
        self.start = time.monotonic()
        self.last = 0.0
        self.state: dict[str, Any] = {}

    def __call__(self, stage: str, info: dict[str, Any]) -> None:
        self.state.update(info)
        self.state["stage"] = stage
        self.state["elapsed_s"] = round(time.monotonic() - self.start, 3)
        self.state["updated_at"] = datetime.now(UTC).isoformat()
        now = time.monotonic()
        if stage != "route" or now - self.last >= self.every_s:
            self.last = now
            self.report(dict(self.state))


def plan_job(
    body: dict[str, Any],
    time_limit_s: float,
    mode: str,
    mode_reason: str,
    report: Report | None = None,
) -> str:
    """Plan a validated body; returns the plan JSON."""
    from .settings import get_settings

    req = parse_layout(body)
    settings = get_settings()
    progress = ThrottledProgress(report) if report else None
    hold_while(settings.test_hold_file)
    method = req.method or settings.quality_method
    plan = plan_layout(
        req,
        method=method,
        time_limit_s=time_limit_s,
        progress=progress,
        llm=llm_backend(settings) if needs(method) == "llm" else None,
        slm=slm_runtime(str(settings.models_dir)) if needs(method) == "slm" else None,
        mode=(mode, mode_reason),
    )
    if progress:  # the last word: what the plan reached
        progress(
            "done",
            {
                "best_energy_wh": round(plan.summary.total_energy_wh, 6),
                "best_length_m": round(plan.summary.total_length_m, 3),
                "iteration": plan.summary.solver.iterations,
            },
        )
    return plan.model_dump_json()


def hold_while(path: Path | None, poll_s: float = 0.05) -> None:
    """Wait while `path` exists (the tests' hook for a job that is surely still running
    when they cancel it; unset in a deployment)."""
    while path is not None and path.exists():
        time.sleep(poll_s)


@functools.cache
def slm_runtime(models_dir: str) -> SlmRuntime | None:
    """The default SLM of the worker's models directory (UAVWPT_MODELS_DIR), loaded once
    per worker process."""
    from ..registry import runtime_for_request

    return runtime_for_request(Path(models_dir))


def llm_backend(settings: Settings) -> Backend | None:
    """The agents' back end from the settings (None: offline)."""
    if settings.llm_backend != "openai" or not settings.llm_base_url:
        return None
    from ..solvers.agentic.backends import OpenAIBackend, OpenAISettings

    return OpenAIBackend(
        OpenAISettings(
            base_url=settings.llm_base_url,
            model=settings.llm_model,
            api_key=settings.llm_api_key,
            output_method=settings.llm_output_method,
            max_calls=settings.llm_max_calls,
            timeout_s=settings.llm_timeout_s,
        )
    )


# --- RQ: the function a worker runs, and the callbacks that count outcomes in Redis


def rq_plan_job(body: dict[str, Any], time_limit_s: float, mode: str, mode_reason: str) -> str:
    from rq import get_current_job

    job = get_current_job()

    def report(state: dict[str, Any]) -> None:
        if job is not None and not superseded(job):
            job.meta["progress"] = state
            with contextlib.suppress(RedisError):  # a lost progress write is no failure
                job.save_meta()

    if job is not None:
        # the attempt's number in a key of its own (INCR: atomic), not in the meta that a
        # stale attempt's progress writes could set back
        job.meta["attempt"] = _MY_ATTEMPT[job.id] = int(
            job.connection.incr(ATTEMPT_PREFIX + job.id)
        )
        job.connection.expire(ATTEMPT_PREFIX + job.id, 7 * 24 * 3600)
        job.meta.pop("progress", None)
        with contextlib.suppress(RedisError):  # the view's copy; the key is what counts
            job.save_meta()
    return plan_job(body, time_limit_s, mode, mode_reason, report)


def on_success(job, connection, result, *args, **kwargs) -> None:
    if not superseded(job):
        connection.hincrby(OUTCOMES_KEY, "succeeded", 1)


def on_failure(job, connection, exc_type=None, exc_value=None, tb=None, *args, **kwargs) -> None:
    from rq.exceptions import AbandonedJobError

    if superseded(job):  # a later attempt owns the job's meta and outcome
        return
    lost = exc_type is AbandonedJobError or isinstance(exc_value, AbandonedJobError)
    reason = (
        "the worker running it stopped sending heartbeats (killed or lost)"
        if lost
        else f"{getattr(exc_type, '__name__', 'error')}: {exc_value}"
    )
    job.meta.setdefault("failures", []).append(reason)
    if not lost:  # a plan that failed fails again: retries are for lost workers only
        job.retries_left = 0
    will_retry = bool(job.retries_left and job.retries_left > 0)
    job.meta["reason"] = reason
    job.meta["retrying"] = will_retry
    job.save_meta()
    outcome = (
        ("retried" if will_retry else "lost") if lost else ("retried" if will_retry else "failed")
    )
    connection.hincrby(OUTCOMES_KEY, outcome, 1)


def on_stopped(job, connection, *args, **kwargs) -> None:
    connection.hincrby(OUTCOMES_KEY, "cancelled", 1)


def superseded(job: Job) -> bool:
    """Has a later attempt of this job started (after this one's worker was judged lost)?
    Only a work horse that ran the job knows its attempt; elsewhere: no."""
    mine = _MY_ATTEMPT.get(job.id)
    if mine is None:
        return False
    try:
        latest = job.connection.get(ATTEMPT_PREFIX + job.id)
    except RedisError:
        return False
    return latest is not None and int(latest) != int(mine)
