"""Per-key request rate limits with the `limits` library (Redis storage when the service
has Redis, so several API processes share one count; memory otherwise)."""

from __future__ import annotations

import math
import time

from limits import parse, storage, strategies
from redis.exceptions import RedisError

from .job_backends import QueueUnavailable
from .settings import Settings


class RateLimited(Exception):
    def __init__(self, retry_after_s: int, limit: str) -> None:
        self.retry_after_s = retry_after_s
        super().__init__(f"over the rate limit of {limit} for this API key")


class RateLimiter:
    def __init__(self, settings: Settings) -> None:
        self.text = settings.rate_limit
        self.item = parse(settings.rate_limit)
        uri = settings.redis_url or "memory://"
        options = {"socket_timeout": 2, "socket_connect_timeout": 2} if settings.redis_url else {}
        self.limiter = strategies.MovingWindowRateLimiter(
            storage.storage_from_string(uri, **options)
        )

    def hit(self, caller: str) -> None:
        """Count one request of `caller`; raise RateLimited when over the limit, and
        QueueUnavailable when Redis does not answer."""
        try:
            allowed = self.limiter.hit(self.item, "uavwpt", caller)
        except RedisError as exc:
            raise QueueUnavailable(f"the rate limiter's Redis: {type(exc).__name__}") from exc
        if not allowed:
            stats = self.limiter.get_window_stats(self.item, "uavwpt", caller)
            raise RateLimited(max(1, math.ceil(stats.reset_time - time.time())), self.text)


def make_limiter(settings: Settings) -> RateLimiter | None:
    return RateLimiter(settings) if settings.rate_limit.strip() else None
