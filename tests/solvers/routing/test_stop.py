"""The stopping criteria of the route search (`routing/stop.py`): each fires where it says,
FirstOf names the one that fired, and `iterations_left` is where a counting one will."""

import time

from uavwpt.solvers.routing.stop import (
    FirstOf,
    MaxIterations,
    MaxRuntime,
    NoImprovement,
    iterations_left,
    stopped_by,
)


def test_max_iterations_fires_at_its_count():
    stop = MaxIterations(10)
    assert not stop(9, 1.0) and stop(10, 1.0)
    assert iterations_left(stop, 4) == 6 and stopped_by(stop) == "iterations"


def test_no_improvement_counts_from_the_last_better_plan():
    stop = NoImprovement(5)
    assert not stop(0, 10.0)
    assert not stop(3, 9.0)  # better: counts from 3
    assert iterations_left(stop, 6) == 2
    assert not stop(7, 9.0 - 1e-9)  # within the tolerance: not better, still from 3
    assert stop(8, 9.0) and stopped_by(stop) == "converged"


def test_max_runtime_fires_after_its_seconds():
    stop = MaxRuntime(0.05)
    assert not stop(0, 1.0)
    time.sleep(0.06)
    assert stop(1, 1.0) and iterations_left(stop, 1) is None and stopped_by(stop) == "time_limit"


def test_first_of_names_the_one_that_fired_and_every_one_sees_every_call():
    patience = NoImprovement(3)
    stop = FirstOf(MaxIterations(100), patience)
    assert stopped_by(stop) == "none"
    assert not stop(0, 5.0) and not stop(2, 4.0)  # patience saw the better plan at 2
    assert iterations_left(stop, 3) == 2  # the nearer of 97 and 2
    assert stop(5, 4.0) and stopped_by(stop) == "converged"
    assert FirstOf(FirstOf(MaxIterations(1)))(1, 0.0)
    nested = FirstOf(FirstOf(MaxIterations(1)))
    nested(1, 0.0)
    assert stopped_by(nested) == "iterations"
