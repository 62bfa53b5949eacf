"""agriplan.plan() and the Plan's attributes and outputs."""

from __future__ import annotations

import csv
import io
import json
import typing
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any, Dict

import numpy as np
import pytest

import agriplan
from conftest import SMALL_FIELD, square, local_field

SUMMARY_KEYS = [
    "field_area_m2",
    "sprayable_area_m2",
    "n_cells",
    "n_swaths",
    "spray_length_m",
    "turn_length_m",
    "transit_length_m",
    "path_length_m",
    "est_time_s",
    "plan_ms",
    "coverage_pct",
    "overlap_pct",
    "outside_spray_pct",
]


@pytest.fixture(scope="module")
def small() -> agriplan.Plan:
    return agriplan.plan(SMALL_FIELD, width=5.0)


def test_every_field_form_gives_the_same_plan(small: agriplan.Plan) -> None:
    text = SMALL_FIELD.read_text()
    forms: list[Any] = [str(SMALL_FIELD), SMALL_FIELD, text, text.encode(), json.loads(text)]
    for f in forms:
        p = agriplan.plan(f, width=5.0)
        assert p.to_geojson() == small.to_geojson(), type(f)


def test_text_is_planned_byte_for_byte() -> None:
    text = SMALL_FIELD.read_text()
    assert agriplan.field_geojson(text) == text
    assert agriplan.plan(text).field_geojson == text


def test_summary_attributes_match_the_summary_dict(small: agriplan.Plan) -> None:
    s: Dict[str, Any] = dict(small.summary)
    for k in SUMMARY_KEYS:
        assert getattr(small, k) == s[k], k
    assert isinstance(small.n_cells, int) and small.n_cells > 1
    assert small.coverage_pct > 98.0
    assert small.outside_spray_pct < 0.5
    assert abs(small.path_length_m - (small.spray_length_m + small.turn_length_m + small.transit_length_m)) < 1e-6
    assert small.plan_ms > 0.0
    assert small.makespan_s is None and small.vehicles is None and small.sorties is None
    assert small.min_separation_m is None
    assert small.n_vehicles == 1
    assert small.algorithm == "boustrophedon" and small.width_m == 5.0
    assert small.crs == "lonlat" and small.name == "fiboa_de_sh_maxholes_0p9ha"
    assert small.origin is not None and len(small.angles_deg) == 1
    assert "boustrophedon" in repr(small) and "coverage" in repr(small)


def test_geojson_and_geo_interface(small: agriplan.Plan) -> None:
    doc = json.loads(small.to_geojson())
    assert doc == small.__geo_interface__
    assert doc["type"] == "FeatureCollection"
    kinds = {f["properties"]["kind"] for f in doc["features"]}
    assert kinds == {"spray", "turn", "transit", "waypoint", "cell"}
    props = doc["properties"]
    assert props["algorithm"] == "boustrophedon" and props["width_m"] == 5.0
    assert "plan_ms" not in props["summary"]
    assert props["summary"]["n_cells"] == small.n_cells


def test_waypoints_array(small: agriplan.Plan) -> None:
    wp = small.waypoints
    assert isinstance(wp, np.ndarray) and wp.dtype == np.float64
    assert wp.ndim == 2 and wp.shape[1] == 6 and wp.shape[0] > 10
    assert wp.flags.writeable
    feats = [f for f in small.__geo_interface__["features"] if f["properties"]["kind"] == "waypoint"]
    assert len(feats) == wp.shape[0]
    for row, f in zip(wp, feats):
        lon, lat = f["geometry"]["coordinates"]
        assert abs(row[0] - lon) < 1e-8 and abs(row[1] - lat) < 1e-8
        assert abs(row[2] - f["properties"]["t_s"]) < 1e-3
        assert row[3] == (1.0 if f["properties"]["spray"] else 0.0)
    assert np.all(np.diff(wp[:, 2]) >= 0), "times grow along the route"
    assert set(np.unique(wp[:, 3])) <= {0.0, 1.0}
    assert wp[:, 2].max() == pytest.approx(small.est_time_s)


def test_options_pass_through() -> None:
    base = agriplan.plan(SMALL_FIELD, width=5.0)
    fixed = agriplan.plan(SMALL_FIELD, width=5.0, angle=30.0)
    assert fixed.angles_deg == [30.0]
    wide = agriplan.plan(SMALL_FIELD, width=10.0)
    assert wide.n_swaths < base.n_swaths
    slow = agriplan.plan(SMALL_FIELD, width=5.0, speed=3.0, transit_speed=4.0)
    assert slow.est_time_s > base.est_time_s
    assert slow.path_length_m == pytest.approx(base.path_length_m)
    sluggish = agriplan.plan(SMALL_FIELD, width=5.0, angle=30.0, accel=0.5)
    assert sluggish.est_time_s > fixed.est_time_s
    assert sluggish.path_length_m == pytest.approx(fixed.path_length_m)
    no_headland = agriplan.plan(SMALL_FIELD, width=5.0, headland=0)
    assert no_headland.to_geojson() != base.to_geojson()
    grid = agriplan.plan(SMALL_FIELD, width=5.0, algo="grid", div=3)
    assert grid.algorithm == "grid"
    eq21 = agriplan.plan(SMALL_FIELD, width=5.0, direction_cost="eq21")
    assert eq21.coverage_pct > 95.0
    arcs = agriplan.plan(SMALL_FIELD, width=5.0, turn_radius=2.5)
    assert arcs.turn_length_m != base.turn_length_m
    far = agriplan.plan(SMALL_FIELD, width=5.0, clearance=3.0)
    assert far.check(clearance=3.0)["obstacle_crossings"] == 0


def test_home_and_origin() -> None:
    p0 = agriplan.plan(SMALL_FIELD)
    lon, lat = p0.waypoints[0, 0], p0.waypoints[0, 1]
    p = agriplan.plan(SMALL_FIELD, home=[lon, lat], origin=(lon, lat))
    assert p.origin == (lon, lat)
    assert p.home is not None and p.home == pytest.approx((lon, lat), abs=1e-9)
    wp = p.waypoints
    assert wp[0, :2] == pytest.approx([lon, lat], abs=1e-9)
    assert wp[-1, :2] == pytest.approx([lon, lat], abs=1e-9), "the plan ends at home"


def test_local_field(rect_local: Dict[str, Any]) -> None:
    p = agriplan.plan(rect_local, width=5.0)
    assert p.crs == "local" and p.origin is None
    assert p.field_area_m2 == pytest.approx(120 * 80)
    assert p.coverage_pct > 99.0
    wp = p.waypoints
    assert wp[:, 0].min() >= 0 and wp[:, 0].max() <= 120
    # Local metres need an origin for a mission; with one, the mission is in lon/lat near it.
    with pytest.raises(agriplan.InvalidOptionError, match="origin"):
        p.mission("qgc")
    q = agriplan.plan(rect_local, width=5.0, origin=(10.0, 50.0))
    m = json.loads(q.mission("qgc"))
    items = m["mission"]["items"]
    lats = [i["params"][4] for i in items if i["command"] == 16]
    assert lats and all(abs(v - 50.0) < 0.01 for v in lats)


def test_check(small: agriplan.Plan) -> None:
    rep = small.check()
    assert rep["errors"] == [] and rep["obstacle_crossings"] == 0
    assert rep["coverage_pct"] == pytest.approx(small.coverage_pct)
    closest = rep["min_obstacle_distance_m"]
    assert closest is not None and closest >= 0.95, "the plan keeps its 1 m clearance (5 cm tolerance)"
    assert small.check(clearance=1.0)["obstacle_crossings"] == 0
    assert small.check(clearance=50.0)["obstacle_crossings"] > 0, "the checker can fail"


def test_check_a_home_beside_the_field() -> None:
    # A home about 100 m off the 4 ha sample field: the flights to and from it leave the field,
    # reported apart and not as errors (as `agri-cli check` does).
    field = SMALL_FIELD.parent / "fiboa_at_withhole_4p0ha.geojson"
    rep = agriplan.plan(field, width=5.0, home=(15.0460, 48.2672)).check()
    assert rep["errors"] == []
    assert rep["outside_field_path_m"] > 150.0
    assert rep["ground_legs_outside_m"] == pytest.approx(rep["outside_field_path_m"])


def test_missions(small: agriplan.Plan) -> None:
    n = small.waypoints.shape[0]
    # The plan was made without an item budget: the generic autopilot's holds its mission whole.
    exact = json.loads(small.mission(autopilot="generic", path_tolerance=0.0))["mission"]["items"]
    n_exact = sum(1 for i in exact if i["command"] == 16)
    # Every waypoint, but those that fall on the one before at MAVLink's 1e-7 degrees.
    assert n - 5 <= n_exact <= n
    qgc = json.loads(small.mission(autopilot="generic"))
    assert qgc["fileType"] == "Plan"
    items = qgc["mission"]["items"]
    nav = sum(1 for i in items if i["command"] == 16)
    # Within --path-tolerance (5 cm) of the planned path with fewer waypoints.
    assert 0 < nav < n_exact
    assert any(i["command"] == 216 for i in items), "DO_SPRAYER"
    assert qgc["geoFence"]["polygons"], "the field is the geofence"
    wpl = small.mission("wpl", altitude=5.0, autopilot="generic")
    lines = wpl.splitlines()
    assert lines[0] == "QGC WPL 110"
    assert sum(1 for ln in lines[1:] if ln.split("\t")[3] == "16") == nav + 1  # home line + waypoints
    servo = small.mission("wpl", sprayer="servo", servo_channel=7, pwm_on=2000, pwm_off=1000, autopilot="generic")
    assert any(ln.split("\t")[3] == "183" for ln in servo.splitlines()[1:])
    px4 = json.loads(small.mission("qgc", sprayer="relay", autopilot="px4", max_items=2000, vehicle_type="hexa", end="rtl"))
    assert px4["mission"]["firmwareType"] == 12 and px4["mission"]["vehicleType"] == 13
    assert px4["mission"]["items"][-1]["command"] == 20
    rows = list(csv.reader(io.StringIO(small.mission("csv", autopilot="generic"))))
    assert len(rows) == nav + 1
    kml = ET.fromstring(small.mission("kml", autopilot="generic"))
    assert kml.tag.endswith("kml")


def test_mission_fence_options(small: agriplan.Plan) -> None:
    # fence_margin moves the inclusion fence out; fence_max_vertices bounds every polygon and the
    # points in all (a polygon of n vertices costs n + 1, as ArduPilot stores it).
    def fence(**kw: typing.Any) -> typing.Any:
        return json.loads(small.mission(autopilot="generic", **kw))["geoFence"]

    def inclusion_area(gf: typing.Any) -> float:
        ring = next(p["polygon"] for p in gf["polygons"] if p["inclusion"])
        xs = [v[1] * 74_000.0 for v in ring]  # lon to metres at 48° N (enough to compare two fences)
        ys = [v[0] * 111_200.0 for v in ring]
        return abs(sum(xs[i] * ys[i - 1] - xs[i - 1] * ys[i] for i in range(len(xs)))) / 2.0

    near, far = inclusion_area(fence(fence_margin=5.0)), inclusion_area(fence(fence_margin=20.0))
    assert far > near * 1.05, (near, far)
    small_fence = fence(fence_max_vertices=24)
    sizes = [len(p["polygon"]) for p in small_fence["polygons"]]
    assert max(sizes) <= 24
    assert sum(n + 1 for n in sizes) + 2 * len(small_fence["circles"]) <= 24
    with pytest.raises(agriplan.InvalidOptionError, match="fence_margin="):
        small.mission(fence_margin=0.0)
    with pytest.raises(agriplan.InvalidOptionError, match="fence_max_vertices="):
        small.mission(fence_max_vertices=3)


def test_render(small: agriplan.Plan) -> None:
    svg = small.render()
    assert isinstance(svg, str) and svg.startswith("<svg") and svg.rstrip().endswith("</svg>")
    assert "fiboa_de_sh_maxholes_0p9ha" in svg
    assert "My title" in small.render(title="My title")
    png = small.render("png", width=640, height=480)
    assert isinstance(png, bytes) and png[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert (w, h) == (640, 480)


def test_plan_is_immutable(small: agriplan.Plan) -> None:
    with pytest.raises(AttributeError):
        small.coverage_pct = 1.0  # type: ignore[misc]
    with pytest.raises(TypeError):
        agriplan.Plan()  # type: ignore[call-arg]


def test_multipolygon_field_is_planned_part_by_part() -> None:
    mp = {
        "type": "Feature",
        "properties": {"crs": "local"},
        "geometry": {"type": "MultiPolygon", "coordinates": [[square(60)], [square(60, 100, 0)]]},
    }
    p = agriplan.plan(mp, width=5.0)
    assert len(p.angles_deg) == 2
    assert p.coverage_pct > 98.0
    assert p.transit_length_m >= 40.0, "a transit joins the parts"


def test_version() -> None:
    assert isinstance(agriplan.__version__, str) and agriplan.__version__.count(".") == 2


def test_plan_in_a_path_with_pathlib(tmp_path: Path) -> None:
    f = tmp_path / "field.geojson"
    f.write_text(json.dumps(local_field([square(50)])))
    assert agriplan.plan(f, width=5.0).field_area_m2 == pytest.approx(2500.0)
