"""Per-key request rate limits with the `limits` library (Redis storage when the service
has Redis, so several API processes share one count; memory otherwise)."""

from __future__ import annotations

import math
import time

from limits import parse, storage, strategies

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
        self.limiter = strategies.MovingWindowRateLimiter(storage.storage_from_string(uri))

    def hit(self, caller: str) -> None:
        """Count one request of `caller`; raise RateLimited when over the limit."""
        if not self.limiter.hit(self.item, "uavwpt", caller):
            stats = self.limiter.get_window_stats(self.item, "uavwpt", caller)
            raise RateLimited(max(1, math.ceil(stats.reset_time - time.time())), self.text)


def make_limiter(settings: Settings) -> RateLimiter | None:
    return RateLimiter(settings) if settings.rate_limit.strip() else None
