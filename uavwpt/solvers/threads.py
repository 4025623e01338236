"""The planner's worker threads: one small pool per process (made again in a forked child,
whose copy of the parent's threads does not run), for kernels that release the GIL."""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")

# the pool's threads: UAVWPT_SOLVER_THREADS, 2 by default (the machine the project is
# measured on has 2 cores)
THREADS_ENV = "UAVWPT_SOLVER_THREADS"


def pool_threads() -> int:
    """The pool's size, from the environment (ValueError for a count below 1)."""
    raw = os.environ.get(THREADS_ENV, "2")
    try:
        n = int(raw)
    except ValueError:
        n = 0
    if n < 1:
        raise ValueError(f"{THREADS_ENV}={raw!r}: give a whole number of threads >= 1")
    return n


_pool: ThreadPoolExecutor | None = None
_lock = threading.Lock()
_local = threading.local()


def _mark() -> None:
    _local.in_pool = True


def _pool_now() -> ThreadPoolExecutor:
    global _pool
    with _lock:
        if _pool is None:
            _pool = ThreadPoolExecutor(
                pool_threads(), thread_name_prefix="uavwpt-worker", initializer=_mark
            )
        return _pool


def _after_fork() -> None:  # rq's work horses fork: the parent's threads are not theirs
    global _pool, _lock
    _pool, _lock = None, threading.Lock()


os.register_at_fork(after_in_child=_after_fork)


def run_all(fn: Callable[[T], R], items: Iterable[T]) -> list[R]:
    """fn over items, results in order: the first in the calling thread, the others on
    the pool's threads. All in the calling thread when the caller is itself a pool thread
    (a task that waited on tasks queued behind it could wait forever)."""
    items = list(items)
    if len(items) <= 1 or getattr(_local, "in_pool", False):
        return [fn(x) for x in items]
    pool = _pool_now()
    rest = [pool.submit(fn, x) for x in items[1:]]
    try:
        first = fn(items[0])
    finally:  # the others finish before the caller goes on (their inputs are its own)
        done = [f.result() for f in rest]
    return [first, *done]
