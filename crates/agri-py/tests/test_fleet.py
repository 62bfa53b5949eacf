"""Several aircraft on one field: agriplan.plan(vehicles=K) against the core's fleet rules."""

from __future__ import annotations

import json
import pickle

import pytest

import agriplan
from conftest import SMALL_FIELD, local_field, square


@pytest.fixture(scope="module")
def two() -> agriplan.Plan:
    return agriplan.plan(SMALL_FIELD, width=5.0, vehicles=2)


def test_two_aircraft_share_the_field(two: agriplan.Plan) -> None:
    one = agriplan.plan(SMALL_FIELD, width=5.0)
    assert two.n_vehicles == 2
    rows = two.vehicles
    assert rows is not None and [r["vehicle"] for r in rows] == [0, 1]
    assert all(r["mission_time_s"] > 0 and r["spray_length_m"] > 0 and r["sprayed_area_m2"] > 0 for r in rows)
    # The fleet sprays the single aircraft's strips, each by one aircraft.
    assert abs(sum(r["spray_length_m"] for r in rows) - one.spray_length_m) < 1e-6 * one.spray_length_m
    rep = two.check()
    assert rep["errors"] == [] and rep["vehicles"] == 2
    overlap = rep["inter_vehicle_overlap_pct"]
    assert overlap is not None and overlap <= 0.1
    assert two.coverage_pct >= one.coverage_pct - 0.01
    # Equal time: the last aircraft lands sooner than one aircraft alone.
    s = two.summary
    assert two.makespan_s is not None and two.makespan_s < one.est_time_s
    assert s["makespan_ratio"] == pytest.approx(s["makespan_s"] / s["makespan_lower_bound_s"])
    assert two.min_separation_m is None or two.min_separation_m >= 10.0


def test_every_waypoint_carries_its_vehicle_and_time(two: agriplan.Plan) -> None:
    doc = json.loads(two.to_geojson())
    wps = [f["properties"] for f in doc["features"] if f["properties"]["kind"] == "waypoint"]
    assert {w["vehicle"] for w in wps} == {0, 1}
    for v in (0, 1):
        ts = [w["t_s"] for w in wps if w["vehicle"] == v]
        assert ts == sorted(ts) and len(ts) >= 2


def test_one_mission_per_aircraft(two: agriplan.Plan) -> None:
    a, b = (json.loads(two.mission("qgc", vehicle=v)) for v in (0, 1))
    assert a["mission"]["items"] != b["mission"]["items"]
    with pytest.raises(agriplan.InvalidOptionError, match="vehicle 2"):
        two.mission("qgc", vehicle=2)


def test_one_home_each_and_pickling() -> None:
    field = local_field([square(200)])
    p = agriplan.plan(field, width=5.0, vehicles=3, homes=[(-20, 0), (-20, 100), (-20, 200)], separation=15.0)
    assert p.n_vehicles == 3
    assert p.min_separation_m is None or p.min_separation_m >= 15.0
    q = pickle.loads(pickle.dumps(p))
    assert q.to_geojson() == p.to_geojson() and q.summary == p.summary


def test_one_vehicle_is_the_single_plan() -> None:
    assert agriplan.plan(SMALL_FIELD, vehicles=1).to_geojson() == agriplan.plan(SMALL_FIELD).to_geojson()
