"""Locust users for `uavwpt bench load`: each asks a fast K=100 plan (500 IoTDs, a 1 s
limit) again and again, 0.1 s after each answer, or after Retry-After when shed, as a
client should. A 429 must carry Retry-After (then counted as shed, not failed); anything
else but 200 is a failure. Run by the bench, not by hand:
`locust -f uavwpt/bench/locustfile.py --headless ...`."""

from __future__ import annotations

import json
import os
from typing import Any

import gevent
from locust import HttpUser, constant, events, task

# the body encoded once: the load generator shares the cores with the service
BODY = os.environ.get("UAVWPT_LOAD_BODY", "{}").encode()
HEADERS = {"Content-Type": "application/json"}
# counts (count, without_retry_after) and latencies in ms (admitted_ms, admitted_server_ms)
SHED: dict[str, Any] = {
    "count": 0,
    "without_retry_after": 0,
    "admitted_ms": [],
    "admitted_server_ms": [],
}


class PlanningUser(HttpUser):
    wait_time = constant(0.1)

    @task
    def plan(self) -> None:
        with self.client.post(
            "/v1/plan", data=BODY, headers=HEADERS, catch_response=True, name="POST /v1/plan"
        ) as r:
            if r.status_code == 200:
                SHED["admitted_ms"].append(r.request_meta["response_time"])
                timing = r.headers.get("Server-Timing", "")  # app;dur=<ms>
                if "dur=" in timing:
                    SHED["admitted_server_ms"].append(float(timing.split("dur=")[1]))
                r.success()
            elif r.status_code == 429:
                SHED["count"] += 1
                wait = r.headers.get("Retry-After")
                if not wait:
                    SHED["without_retry_after"] += 1
                r.success()  # shed, as designed: not a failure
                gevent.sleep(float(wait or 1))
            else:
                r.failure(f"HTTP {r.status_code}")


@events.quitting.add_listener
def _report(environment, **kwargs) -> None:
    with open(os.environ.get("UAVWPT_LOAD_SHED", "/dev/null"), "w") as f:
        json.dump(SHED, f)
