"""The sortie searches' tuning numbers: validated, frozen, and the ones every search of
a state reads."""

import dataclasses

import pytest

from uavwpt.solvers.sorties.sortie_params import DEFAULT_SORTIE, SortieParams


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("max_work", 0),
        ("tries", 0),
        ("spare", 0),
        ("runs", 0),
        ("relax", 2.5),
        ("starts", True),
        ("nearest", 0),
        ("assign_rounds", -1),
        ("search_share", 0.0),
        ("held_share", 1.5),
        ("p_frame", -0.1),
        ("p_sortie", 1.1),
        ("penalty_s", -1.0),
        ("threshold", float("inf")),
        ("eps_s", float("nan")),
        ("gain_m", -1e-9),
        ("step", 0.5),
        ("least_step", 0.0),
        ("max_step", 1.0),
        ("step_growth", 0.5),
        ("ruin", (0, 5)),
        ("ruin", (9, 5)),
        ("chain", ()),
        ("chain", (2, 0)),
    ],
)
def test_a_number_out_of_its_range_is_refused_by_name(field, value):
    with pytest.raises(ValueError, match=field):
        SortieParams(**{field: value})


def test_the_defaults_are_valid_and_frozen():
    assert SortieParams() == DEFAULT_SORTIE
    with pytest.raises(dataclasses.FrozenInstanceError):
        DEFAULT_SORTIE.runs = 3  # type: ignore[misc]
    assert SortieParams(step=0.02, max_step=0.02, least_step=0.02).step == 0.02


def test_the_states_params_reach_the_held_search_and_the_plans_it_reads_out():
    """A state's params are its copies', its held search's (its spare rows) and those of
    the plans that search unpacks."""
    from test_held import captured, start_of
    from test_sortie_plans import body

    from uavwpt.solvers.sorties.held import HeldSearch

    costs, routes, types = captured(body(n=60, k=12, airframes=2, objective="makespan"))
    state = start_of(costs, routes, types)
    assert state.params is DEFAULT_SORTIE
    params = SortieParams(spare=2, runs=1)
    state.params = params
    assert state.copy().params is params
    search = HeldSearch(state)
    assert search.params is params
    packed = search.pack(state)
    assert packed.R.shape[0] == len(state.live()) + params.spare
    got, _ = search.run(state, 1e9, 50)
    assert got.params is params and search.unpack(packed).params is params
