"""All service settings, from the environment (prefix UAVWPT_)."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Literal
from urllib.parse import urlsplit, urlunsplit

from pydantic import Field, SecretStr, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

from ..registry import DEFAULT_MODELS_DIR
from ..schema.request import DEFAULT_TIME_LIMIT_S, MAX_BODY_BYTES, Method
from ..view.basemap import Basemap, tile_source


class Settings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="UAVWPT_", extra="ignore")

    redis_url: str | None = Field(None, description="redis://host:port/db; unset: in-process jobs")
    api_keys: SecretStr | None = Field(
        None,
        description="comma-separated `key` or `name=key`; unset (and no file): the API is open",
    )
    api_keys_file: Path | None = Field(
        None, description="one `name:sha256-hex` per line (`uavwpt hash-key` makes them)"
    )
    rate_limit: str = Field(
        "", description="per API key, e.g. `600/minute` (the `limits` notation); empty: none"
    )
    max_queued_jobs: int = Field(
        1000, ge=1, description="quality jobs waiting at most; beyond: 429"
    )
    max_queued_jobs_per_key: int = Field(
        100, ge=1, description="queued or running quality jobs of one API key at most; beyond: 429"
    )
    fast_queue: int = Field(
        1,
        ge=0,
        description="fast plans waiting for a planning thread "
        "at most; beyond: 429 (an admitted plan waits at most about one "
        "plan's time, and its deadline counts from its arrival)",
    )
    max_work: int = Field(
        5_000_000,
        ge=1,
        description="IoTDs x hover points of one request "
        "at most (the clustering's size); beyond: 422",
    )
    queue_name: str = "uavwpt"
    max_iotds: int = Field(5000, ge=1, description="more IoTDs in a request: 422")
    max_zone_vertices: int = Field(
        2000,
        ge=0,
        description="no-fly zone vertices of one "
        "request at most, all zones together; beyond: 422 (the "
        "zones' corner graph: 1000 vertices 0.7 s, 2000 2.6 s and "
        "0.5 GB, 5000 21 s and 2 GB on 2 cores)",
    )
    max_body_bytes: int = Field(MAX_BODY_BYTES, ge=1024, description="larger body: 413")
    fast_time_limit_s: float = Field(
        DEFAULT_TIME_LIMIT_S,
        gt=0,
        description="cap on the "
        "routing time of a fast plan that names none (the "
        "search stops when it has converged, usually well "
        "before)",
    )
    fast_max_time_s: float = Field(5.0, gt=0, description="cap on a fast plan's time limit")
    quality_time_limit_s: float = Field(10.0, gt=0, description="default for quality jobs")
    max_job_time_s: float = Field(600.0, gt=0, description="cap on a job's time limit")
    result_ttl_s: int = Field(24 * 3600, ge=1, description="how long finished jobs are kept")
    job_retries: int = Field(1, ge=0, description="retries of a failed job (e.g. its worker died)")
    heartbeat_timeout_s: float = Field(
        10.0, gt=0, description="a running job with no worker heartbeat this long is lost"
    )
    worker_heartbeat_s: int = Field(
        2, ge=1, description="how often a worker reports a running job alive"
    )
    local_workers: int = Field(1, ge=1, description="processes for jobs without Redis")
    job_grace_s: float = Field(
        30.0,
        ge=0,
        description="in-process jobs: one still running "
        "this long (plus 20%) past its time limit is killed and "
        "failed",
    )
    fast_threads: int = Field(2, ge=1, description="threads planning fast requests")
    retry_after_s: int = Field(2, ge=1, description="Retry-After on 202 and running jobs")
    models_dir: Path = DEFAULT_MODELS_DIR
    fast_planner: Literal["heuristic", "slm"] = Field(
        "heuristic",
        description="fast mode's planner when a request names none (slm: the "
        "registry's default model)",
    )
    quality_method: Method = Field("agentic", description="planner of quality jobs that name none")
    llm_backend: Literal["offline", "openai"] = Field("offline", description="the agents' LLM")
    llm_base_url: str | None = Field(
        None, description="OpenAI-compatible endpoint, e.g. http://127.0.0.1:8080/v1"
    )
    llm_model: str = "gpt-4o-mini"
    llm_api_key: str = "none"
    llm_output_method: Literal["json_schema", "tool_call", "json_object", "prompted"] = Field(
        "json_object", description="how the OpenAI back end asks for structured output"
    )
    llm_max_calls: int = Field(40, ge=0, description="LLM calls per quality job at most")
    llm_timeout_s: float = Field(30.0, gt=0, description="per LLM call")
    callback_secret: SecretStr | None = Field(
        None, description="HMAC key that signs job callbacks; unset: callback_url is refused"
    )
    callback_allowed_hosts: str = Field(
        "",
        description="comma-separated host names, IPs or "
        "networks a callback may reach besides public "
        "addresses (e.g. 10.0.0.0/8, hooks.internal)",
    )
    callback_attempts: int = Field(5, ge=1, le=20, description="tries per callback")
    callback_backoff_s: float = Field(
        1.0, gt=0, description="wait after the first failed try, doubled after each"
    )
    callback_timeout_s: float = Field(5.0, gt=0, description="per callback try")
    tile_url: str | None = Field(
        None,
        description="the operator's view (GET /v1/view, "
        "uavwpt view): a raster tile URL template with {z}, {x}, "
        "{y} (and {s} as the host's first label), e.g. "
        "https://tile.example.org/{z}/{x}/{y}.png; unset: a plain "
        "background with a metric grid, no request leaves the page",
    )
    tile_attribution: str = Field(
        "",
        max_length=500,
        description="the tiles' attribution (their licence asks for it), shown on the map as text",
    )
    test_hold_file: Path | None = Field(
        None,
        description="for tests: a quality job that "
        "starts while this file exists waits (running, "
        "cancellable) until it is removed, then plans",
    )

    @field_validator("tile_url")
    @classmethod
    def _tile_url_usable(cls, url: str | None) -> str | None:
        if url:
            tile_source(url)  # InvalidTileUrl (a ValueError) names what is wrong
        return url or None

    @property
    def basemap(self) -> Basemap | None:
        """The view's tiles, or None for the plain metric background."""
        return Basemap(self.tile_url, self.tile_attribution) if self.tile_url else None


def redact_url(url: str | None) -> str:
    """A URL fit to print: any password replaced by ***."""
    if not url:
        return ""
    parts = urlsplit(url)
    if parts.password is None:
        return url
    user = f"{parts.username}:" if parts.username else ":"
    host = parts.hostname or ""
    netloc = f"{user}***@{host}" + (f":{parts.port}" if parts.port else "")
    return urlunsplit(parts._replace(netloc=netloc))


@lru_cache
def get_settings() -> Settings:
    return Settings()
