"""shapely and GeoJSON interop: geometries in, geometries out."""

from __future__ import annotations

import json
from typing import Any, Dict

import pytest
import shapely
from shapely.geometry import MultiPolygon, Point, Polygon, box, mapping, shape

import agriplan
from conftest import SMALL_FIELD, local_field


class GeoThing:
    """Any object with __geo_interface__ (as GeoPandas, ArcPy, PySAL objects have)."""

    def __init__(self, gi: Dict[str, Any]) -> None:
        self.__geo_interface__ = gi


def test_shapely_polygon_equals_geojson_field() -> None:
    doc = json.loads(SMALL_FIELD.read_text())
    poly = shape(doc["geometry"])
    assert isinstance(poly, Polygon) and len(poly.interiors) > 0
    a = agriplan.plan(poly, width=5.0)
    b = agriplan.plan({"type": "Feature", "properties": {}, "geometry": doc["geometry"]}, width=5.0)
    assert a.to_geojson() == b.to_geojson()
    assert a.field_area_m2 == pytest.approx(b.field_area_m2)


def test_shapely_multipolygon_and_geo_interface_objects() -> None:
    mp = MultiPolygon([box(0, 0, 60, 40), box(100, 0, 150, 50)])
    p = agriplan.plan(mp, width=5.0, local=True)
    assert len(p.angles_deg) == 2
    assert p.field_area_m2 == pytest.approx(mp.area)
    q = agriplan.plan(GeoThing(mapping(mp)), width=5.0, local=True)
    assert q.to_geojson() == p.to_geojson()
    fc = {"type": "FeatureCollection", "properties": {"crs": "local"},
          "features": [{"type": "Feature", "properties": {}, "geometry": mapping(mp)}]}
    assert agriplan.plan(GeoThing(fc), width=5.0).to_geojson() == p.to_geojson()


def test_obstacles_and_no_spray_keywords_equal_features() -> None:
    field = box(0, 0, 150, 100)
    shed = box(40, 30, 70, 60)
    pond = box(100, 60, 130, 90)
    pole = Point(120, 20)
    p = agriplan.plan(field, width=5.0, local=True, obstacles=[shed, (pole, 1.5)], no_spray=pond)
    fc = {
        "type": "FeatureCollection",
        "properties": {"crs": "local"},
        "features": [
            {"type": "Feature", "properties": {}, "geometry": mapping(field)},
            {"type": "Feature", "properties": {"role": "obstacle"}, "geometry": mapping(shed)},
            {"type": "Feature", "properties": {"role": "obstacle", "radius_m": 1.5}, "geometry": mapping(pole)},
            {"type": "Feature", "properties": {"role": "no_spray"}, "geometry": mapping(pond)},
        ],
    }
    q = agriplan.plan(json.dumps(fc), width=5.0)
    assert json.loads(p.to_geojson()) == json.loads(q.to_geojson())
    assert p.sprayable_area_m2 == pytest.approx(field.area - shed.area - pond.area - pole.buffer(1.5).area, rel=1e-3)
    # A Point obstacle as a Feature with radius_m works too, and a FeatureCollection of zones.
    pole_feature = {"type": "Feature", "properties": {"radius_m": 1.5}, "geometry": mapping(pole)}
    zones = {"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, "geometry": mapping(shed)}, pole_feature]}
    r = agriplan.plan(field, width=5.0, local=True, obstacles=zones, no_spray=[pond])
    assert json.loads(r.to_geojson()) == json.loads(q.to_geojson())


def test_plan_geometry_in_shapely() -> None:
    field = box(0, 0, 150, 100)
    shed = box(40, 30, 70, 60)
    p = agriplan.plan(field, width=5.0, local=True, obstacles=[shed], clearance=1.0)
    feats = p.__geo_interface__["features"]
    lines = [shape(f["geometry"]) for f in feats if f["properties"]["kind"] in ("spray", "turn", "transit")]
    assert lines
    keep_out = shed.buffer(1.0 - 0.05)
    widened = field.buffer(0.01)
    for ln in lines:
        assert widened.contains(ln), "the path stays in the field"
        assert not ln.intersects(keep_out), "and away from the shed"
    sprayed = shapely.union_all(
        [shape(f["geometry"]).buffer(2.5, cap_style="flat") for f in feats if f["properties"]["kind"] == "spray"]
    )
    sprayable = field.difference(shed)
    # Same figure as the core's checker, from shapely (the reference checker's library).
    assert sprayed.intersection(sprayable).area / sprayable.area * 100 == pytest.approx(p.coverage_pct, abs=0.5)
    cells = [shape(f["geometry"]) for f in feats if f["properties"]["kind"] == "cell"]
    assert len(cells) == p.n_cells


def test_geojson_of_a_lonlat_field_round_trips_through_shapely() -> None:
    p = agriplan.plan(SMALL_FIELD, width=5.0)
    field = shape(json.loads(SMALL_FIELD.read_text())["geometry"])
    wp = p.waypoints
    pts = shapely.points(wp[:, 0], wp[:, 1])
    # Every waypoint is inside the field (a hair of tolerance for the boundary).
    assert shapely.contains(field.buffer(1e-7), pts).all()


def test_numpy_coordinates_are_accepted() -> None:
    import numpy as np

    ring = np.array([[0.0, 0.0], [80.0, 0.0], [80.0, 50.0], [0.0, 50.0], [0.0, 0.0]])
    gi = {"type": "Polygon", "coordinates": [ring]}
    p = agriplan.plan(GeoThing(gi), width=5.0, local=True)
    assert p.field_area_m2 == pytest.approx(4000.0)
    gi2 = {"type": "Polygon", "coordinates": [[[np.float32(x), np.int64(y)] for x, y in ring]]}
    assert agriplan.plan(GeoThing(gi2), width=5.0, local=True).to_geojson() == p.to_geojson()


def test_local_flag_keeps_collection_properties() -> None:
    feature = local_field([[[0, 0], [50, 0], [50, 50], [0, 50], [0, 0]]])
    feature["properties"] = {}
    fc = {"type": "FeatureCollection", "properties": {"name": "plot 7"}, "features": [feature]}
    p = agriplan.plan(fc, local=True, obstacles=[box(20, 20, 25, 25)])
    assert p.name == "plot 7" and p.crs == "local"
