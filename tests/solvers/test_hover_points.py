"""Hover points: K honoured with splits only for clusters that break a UAV alone, explicit
points kept as given, auto K chosen by estimated energy."""

import numpy as np

from uavwpt.schema.params import UavParams
from uavwpt.schema.request import ExplicitHoverPoint, HoverPointSpec, Iotd
from uavwpt.solvers.hover_points import auto_k_candidates, choose_hover_points
from uavwpt.solvers.prepare import layout_of


def test_count_is_honoured_when_clusters_fit(small_layout):
    req = small_layout.model_copy(update={"hover_points": HoverPointSpec(count=15)})
    hp = choose_hover_points(layout_of(req))
    assert hp.xy.shape[0] == 15 and hp.source == "ls-fcm"
    assert (hp.labels >= 0).all() and not hp.unassigned


def test_a_cluster_over_the_storage_is_split(small_layout):
    data = sum(d.data_mb for d in small_layout.iotds)
    uav = UavParams(storage_mb=data / 3)  # one hover point for all would break storage
    req = small_layout.model_copy(update={"hover_points": HoverPointSpec(count=1), "uav": uav})
    hp = choose_hover_points(layout_of(req))
    assert hp.xy.shape[0] >= 3
    per = np.bincount(
        hp.labels[hp.labels >= 0],
        weights=[d.data_mb for d, lab in zip(req.iotds, hp.labels, strict=True) if lab >= 0],
    )
    assert per.max() <= uav.storage_mb
    assert any("split" in n for n in hp.notes)


def test_explicit_points_are_kept_and_iotds_go_to_the_best_channel(small_layout):
    pts = [ExplicitHoverPoint(id="a", x=0.0, y=0.0), ExplicitHoverPoint(id="b", x=1000.0, y=1000.0)]
    iotds = [Iotd(id=1, x=10.0, y=5.0, data_mb=0.3), Iotd(id=2, x=990.0, y=995.0, data_mb=0.3)]
    req = small_layout.model_copy(
        update={"iotds": iotds, "hover_points": HoverPointSpec(points=pts)}
    )
    hp = choose_hover_points(layout_of(req))
    assert hp.ids == ["a", "b"] and hp.labels.tolist() == [0, 1]


def test_auto_k_tries_the_candidates_and_says_which(small_layout):
    assert auto_k_candidates(60) == [6, 12, 20]
    req = small_layout.model_copy(update={"hover_points": None})
    hp = choose_hover_points(layout_of(req))
    assert hp.source == "ls-fcm-auto" and "chose K=" in hp.notes[0]
