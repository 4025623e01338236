"""Callback delivery on its own: the signature, giving up after the configured tries, no
redirects followed, and the address check."""

import socket

import pytest

from uavwpt.service.callbacks import CallbackNotAllowed, check_url, deliver, signature, verify
from uavwpt.service.settings import Settings


def settings(**kw) -> Settings:
    return Settings(callback_secret="s3cret", callback_allowed_hosts="127.0.0.1",
                    callback_attempts=3, callback_backoff_s=0.5, callback_timeout_s=1, **kw)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_signature_checks_secret_body_and_age():
    body = b'{"job_id": "x"}'
    import time

    t = int(time.time())
    header = f"t={t},v1={signature('k', t, body)}"
    assert verify("k", header, body)
    assert not verify("k", header, body + b" ")
    assert not verify("other", header, body)
    old = t - 3600
    assert not verify("k", f"t={old},v1={signature('k', old, body)}", body)
    assert not verify("k", "garbage", body)


def test_an_unreachable_receiver_is_tried_then_given_up_with_doubling_waits():
    waits, updates = [], []
    state = deliver(f"http://127.0.0.1:{free_port()}/hook", b"{}", "job.succeeded",
                    settings(), updates.append, sleep=waits.append)
    assert state.status == "failed" and state.attempts == 3
    assert waits == [0.5, 1.0]
    assert state.last_error and [u.attempts for u in updates] == [1, 2, 3, 3]
    assert [u.status for u in updates] == ["pending"] * 3 + ["failed"]


def test_addresses_outside_the_allowed_ones_are_refused():
    s = settings()
    check_url("http://127.0.0.1:8080/x", s)  # allowed by name/network
    for url in ("http://10.0.0.1/x", "http://[::1]/x", "http://169.254.169.254/x",
                "file:///etc/passwd", "http://no-such-host.invalid/x"):
        with pytest.raises(CallbackNotAllowed):
            check_url(url, s)
    with pytest.raises(CallbackNotAllowed, match="UAVWPT_CALLBACK_SECRET"):
        check_url("http://127.0.0.1/x", Settings(callback_allowed_hosts="127.0.0.1"))
    check_url("http://10.9.8.7/x", settings().model_copy(
        update={"callback_allowed_hosts": "10.0.0.0/8"}))
