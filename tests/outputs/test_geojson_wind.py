"""A plan whose steps carry airspeeds gives each route feature its legs' `airspeeds_mps` (one
per segment of its line, null where unknown); a plan without them gives the GeoJSON as
before, the key absent."""

import json
import math

from geojson_pydantic import FeatureCollection
from geoplans import geographic_plan
from windplans import LEG_AIRSPEEDS, airspeed_plan, still_plan

from uavwpt.outputs.geojson import plan_feature_collection


def routes_of(plan):
    """The route features' properties as a client reads them (JSON, no NaN)."""
    text = json.dumps(plan_feature_collection(plan).model_dump(mode="json"), allow_nan=False)
    doc = json.loads(text)
    FeatureCollection.model_validate(doc)
    return [f for f in doc["features"] if f["properties"]["kind"] == "route"]


def test_each_route_carries_one_airspeed_per_leg_of_its_line():
    (feature,) = routes_of(airspeed_plan())
    airspeeds = feature["properties"]["airspeeds_mps"]
    assert airspeeds == list(LEG_AIRSPEEDS)  # as the steps give them, null where unknown
    assert len(airspeeds) == len(feature["geometry"]["coordinates"]) - 1


def test_an_airspeed_that_is_not_finite_is_null():
    (feature,) = routes_of(airspeed_plan([12.0, math.nan, 13.0, math.inf, None, 9.5]))
    assert feature["properties"]["airspeeds_mps"] == [12.0, None, 13.0, None, None, 9.5]


def test_a_route_without_airspeeds_in_a_plan_with_them_has_nulls():
    plan = geographic_plan()
    first = plan.routes[0]
    steps = [s.model_copy(update={"airspeed_mps": 11.0 + k}) for k, s in enumerate(first.steps)]
    steps[-1] = first.steps[-1]  # the end step leaves no leg
    routes = [first.model_copy(update={"steps": steps}), *plan.routes[1:]]
    props = [f["properties"] for f in routes_of(plan.model_copy(update={"routes": routes}))]
    assert props[0]["airspeeds_mps"] == [11.0 + k for k in range(len(steps) - 1)]
    assert props[1]["airspeeds_mps"] == [None] * (len(plan.routes[1].steps) - 1)


def test_without_airspeeds_the_geojson_is_as_before():
    still = plan_feature_collection(still_plan()).model_dump(mode="json")
    assert all("airspeeds_mps" not in f["properties"] for f in still["features"])
    # a wind in the summary alone adds nothing
    windy = airspeed_plan([None] * len(LEG_AIRSPEEDS))
    assert windy.summary.wind is not None
    assert plan_feature_collection(windy).model_dump(mode="json") == still
    # with airspeeds, only the routes' airspeeds_mps is new
    flown = plan_feature_collection(airspeed_plan()).model_dump(mode="json")
    for f in flown["features"]:
        f["properties"].pop("airspeeds_mps", None)
    assert flown == still
