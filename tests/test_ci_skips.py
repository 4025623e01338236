"""A skip for a missing extra fails under CI and stays a skip elsewhere; other skips stay
skips everywhere."""

import pytest

pytest_plugins = ["pytester"]

TESTS = """
import pytest

def test_needs_an_extra():
    pytest.importorskip("no_such_extra_module")

@pytest.mark.skipif(True, reason="needs Redis at redis://127.0.0.1:1/0")
def test_needs_redis():
    pass

def test_found_nothing():
    pytest.skip("PyVRP found no feasible plan in 2 s")
"""
WHOLE_MODULE = """
import pytest

pytest.importorskip("no_such_extra_module")

def test_never_runs():
    pass
"""


@pytest.mark.parametrize("ci", ["true", "1"])
def test_a_missing_extra_fails_under_ci(pytester: pytest.Pytester, monkeypatch, ci: str):
    monkeypatch.setenv("CI", ci)
    pytester.makepyfile(test_some=TESTS)
    result = pytester.runpytest("-p", "ci_skips", "-rA")
    result.assert_outcomes(failed=1, errors=1, skipped=1)  # a skipif fails in its setup
    result.stdout.fnmatch_lines(["*CI must run this, but it skipped: could not import*"])


def test_a_module_that_skips_whole_fails_to_collect_under_ci(
    pytester: pytest.Pytester, monkeypatch
):
    monkeypatch.setenv("CI", "true")
    pytester.makepyfile(test_whole=WHOLE_MODULE)
    result = pytester.runpytest("-p", "ci_skips")
    result.assert_outcomes(errors=1)
    assert result.ret != 0


@pytest.mark.parametrize("ci", [None, "", "false", "0"])
def test_local_runs_skip(pytester: pytest.Pytester, monkeypatch, ci: str | None):
    if ci is None:
        monkeypatch.delenv("CI", raising=False)
    else:
        monkeypatch.setenv("CI", ci)
    pytester.makepyfile(test_some=TESTS, test_whole=WHOLE_MODULE)
    result = pytester.runpytest("-p", "ci_skips")
    result.assert_outcomes(skipped=4)
    assert result.ret == 0
