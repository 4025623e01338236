"""Callback delivery on its own: the signature, giving up after the configured tries, no
redirects followed, and the address check."""

import socket

import pytest

from uavwpt.service.callbacks import CallbackNotAllowed, check_url, deliver, signature, verify
from uavwpt.service.settings import Settings


def settings(**kw) -> Settings:
    return Settings(
        callback_secret="s3cret",
        callback_allowed_hosts="127.0.0.1",
        callback_attempts=3,
        callback_backoff_s=0.5,
        callback_timeout_s=1,
        **kw,
    )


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
    state = deliver(
        f"http://127.0.0.1:{free_port()}/hook",
        b"{}",
        "job.succeeded",
        settings(),
        updates.append,
        sleep=waits.append,
    )
    assert state.status == "failed" and state.attempts == 3
    assert waits == [0.5, 1.0]
    assert state.last_error and [u.attempts for u in updates] == [1, 2, 3, 3]
    assert [u.status for u in updates] == ["pending"] * 3 + ["failed"]


def test_addresses_outside_the_allowed_ones_are_refused():
    s = settings()
    check_url("http://127.0.0.1:8080/x", s)  # allowed by name/network
    for url in (
        "http://10.0.0.1/x",
        "http://[::1]/x",
        "http://169.254.169.254/x",
        "file:///etc/passwd",
        "http://no-such-host.invalid/x",
    ):
        with pytest.raises(CallbackNotAllowed):
            check_url(url, s)
    with pytest.raises(CallbackNotAllowed, match="UAVWPT_CALLBACK_SECRET"):
        check_url("http://127.0.0.1/x", Settings(callback_allowed_hosts="127.0.0.1"))
    check_url(
        "http://10.9.8.7/x", settings().model_copy(update={"callback_allowed_hosts": "10.0.0.0/8"})
    )


def test_a_callback_connects_to_the_address_it_checked():
    """The try goes to the approved address with the URL's host kept in the Host header
    and the TLS name: a name re-resolving between check and connection changes nothing."""
    from uavwpt.service.callbacks import _pinned

    s = settings()
    address = check_url(
        "http://localhost:8080/hook", s.model_copy(update={"callback_allowed_hosts": "localhost"})
    )
    assert address in ("127.0.0.1", "::1")
    url, host, tls = _pinned("https://hooks.example:8443/x?y=1", "203.0.113.7")
    assert url == "https://203.0.113.7:8443/x?y=1"
    assert host == {"Host": "hooks.example:8443"} and tls == {"sni_hostname": "hooks.example"}
    assert _pinned("http://h/x", "2001:db8::1")[0] == "http://[2001:db8::1]/x"
    for bad in ("http://h:abc/", "http://" + "a" * 70 + ".example/"):
        with pytest.raises(CallbackNotAllowed):
            check_url(bad, s)


def test_api_keys_with_base64_padding_are_bare_keys():
    from uavwpt.service.auth import load_keys

    ring = load_keys(Settings(api_keys="abcDEF012==,alice=s3cr3t"))
    assert ring.identify("Bearer abcDEF012==") == "key1"
    assert ring.identify("Bearer s3cr3t") == "alice"
    from uavwpt.service.auth import Unauthorized

    with pytest.raises(Unauthorized):
        ring.identify("Bearer =")


def test_a_non_finite_cursor_is_refused():
    import base64

    from uavwpt.service.job_backends import InvalidCursor, read_cursor

    forged = base64.urlsafe_b64encode(b'[NaN, "x"]').decode().rstrip("=")
    with pytest.raises(InvalidCursor):
        read_cursor(forged)
