"""What a GIS user passes as a field or a zone (issue 25): a GeoDataFrame row, a bare
``(Point, r)`` obstacle, WKT text; and errors that name what the user passed (``obstacles[1]``,
``field.iloc[2]``, ``homes[1]``) rather than the core's feature numbers."""

from __future__ import annotations

import typing

import geopandas as gpd  # type: ignore[import-untyped, unused-ignore]
import numpy as np
import pytest
import shapely.geometry
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import Point, box

import agriplan
from conftest import FIELDS

SAMPLE = FIELDS / "fiboa_at_withhole_4p0ha.geojson"
#: A self-intersecting ring (a bow tie), 10 m across, at x0.
BOWTIE: dict[str, typing.Any] = {"type": "Polygon", "coordinates": [[[0, 0], [10, 10], [10, 0], [0, 10], [0, 0]]]}


def bowtie(x0: float, y0: float) -> dict[str, typing.Any]:
    ring = [[x0 + x, y0 + y] for x, y in BOWTIE["coordinates"][0]]
    return {"type": "Polygon", "coordinates": [ring]}


def same_plan(a: agriplan.Plan, b: agriplan.Plan) -> None:
    assert np.array_equal(a.waypoints, b.waypoints)
    assert (a.coverage_pct, a.n_swaths, a.path_length_m) == (b.coverage_pct, b.n_swaths, b.path_length_m)


def test_a_geodataframe_row_is_a_field_with_its_properties() -> None:
    gdf = gpd.read_file(SAMPLE)
    row = gdf.iloc[0]
    p = agriplan.plan(row, width=5.0)
    same_plan(p, agriplan.plan(SAMPLE, width=5.0))
    assert p.name == row["name"]
    # Rows as iterrows() gives them, and as zones.
    for _, r in gdf.iterrows():
        assert agriplan.plan(r, width=5.0) == p
    field = box(0, 0, 120, 80)
    zones = gpd.GeoDataFrame({"kind": ["shed"]}, geometry=[box(40, 30, 60, 50)])
    with_row = agriplan.plan(field, local=True, obstacles=zones.iloc[0])
    assert with_row == agriplan.plan(field, local=True, obstacles=zones)
    # A row has no CRS: one of a projected frame is refused with the hint, not as a frame of many fields.
    with pytest.raises(agriplan.InvalidFieldError, match=r"latitude \S+ out of range.*\(projected coordinates\? .*\.to_crs\(4326\)") as ei:
        agriplan.plan(gdf.to_crs("EPSG:3857").iloc[0])
    assert "plan_many" not in str(ei.value)
    # A row without a geometry is refused saying so.
    with pytest.raises(agriplan.InvalidFieldTypeError, match="a row needs one geometry.* at field"):
        agriplan.plan(gdf.drop(columns="geometry").iloc[0])


def test_a_bare_point_and_radius_is_one_obstacle() -> None:
    field = box(0, 0, 120, 80)
    bare = agriplan.plan(field, local=True, obstacles=(Point(60, 40), 2.0))
    listed = agriplan.plan(field, local=True, obstacles=[(Point(60, 40), 2.0)])
    assert bare == listed and bare.check()["errors"] == []
    assert bare.sprayable_area_m2 == pytest.approx(120 * 80 - np.pi * 4, rel=1e-3)
    # numpy radii are radii; a bool is not one.
    assert agriplan.plan(field, local=True, obstacles=(Point(60, 40), np.float32(2.0))) == bare  # type: ignore[arg-type]
    with pytest.raises(agriplan.InvalidFieldTypeError, match=r"got bool at obstacles\[1\]"):
        agriplan.plan(field, local=True, obstacles=(Point(60, 40), True))


def test_wkt_text_is_a_field() -> None:
    # Issue 25: WKT gave `OSError: File name too long`.
    gdf = gpd.read_file(SAMPLE)
    polygon = gdf.geometry.iloc[0]
    by_wkt = agriplan.plan(polygon.wkt, width=5.0)
    same_plan(by_wkt, agriplan.plan(polygon, width=5.0))
    assert agriplan.plan(f"SRID=4326;{polygon.wkt}") == by_wkt
    assert agriplan.plan(polygon.wkt.encode()) == by_wkt
    # In local metres, and as zones.
    field = box(0, 0, 120, 80)
    local = agriplan.plan(field.wkt, local=True, obstacles=[box(40, 30, 60, 50).wkt])
    same_plan(local, agriplan.plan(field, local=True, obstacles=[box(40, 30, 60, 50)]))
    with pytest.raises(agriplan.InvalidFieldError, match="WKT: .* at field$"):
        agriplan.plan("POLYGON ((0 0, 1 1")
    with pytest.raises(agriplan.InvalidFieldError, match=r"at obstacles\[0\]$"):
        agriplan.plan(field, local=True, obstacles=["POLYGON ((0 0, 1 1"])
    # Text that is none of the formats, and no file: said, not an OSError.
    with pytest.raises(agriplan.InvalidFieldError, match="none of GeoJSON, WKT, KML or ISOXML"):
        agriplan.plan("a field\nof words " * 400)
    with pytest.raises(FileNotFoundError):
        agriplan.plan("fields/no-such-field.geojson")


@given(st.integers(min_value=1, max_value=6), st.data())
def test_a_bad_zone_is_named_by_its_index_in_what_was_passed(n: int, data: st.DataObject) -> None:
    bad = data.draw(st.integers(min_value=0, max_value=n - 1), label="bad")
    keyword = data.draw(st.sampled_from(["obstacles", "no_spray"]), label="keyword")
    zones: list[typing.Any] = [box(10 + 30 * i, 50, 20 + 30 * i, 60) for i in range(n)]
    zones[bad] = bowtie(10 + 30 * bad, 50)
    kwargs: dict[str, typing.Any] = {keyword: zones}
    with pytest.raises(agriplan.InvalidFieldError) as ei:
        agriplan.plan(box(0, 0, 200, 120), local=True, **kwargs)
    msg = str(ei.value)
    assert f"at {keyword}[{bad}] (" in msg and "feature" not in msg, msg


def test_zones_and_rows_of_a_geodataframe_are_named_by_iloc() -> None:
    field = box(0, 0, 200, 120)
    zones = gpd.GeoDataFrame(geometry=[box(10, 10, 20, 20), shapely.geometry.shape(bowtie(50, 50))])
    with pytest.raises(agriplan.InvalidFieldError, match=r"at obstacles\.iloc\[1\] \(obstacle\)"):
        agriplan.plan(field, local=True, obstacles=zones)
    with pytest.raises(agriplan.InvalidFieldError, match=r"at no_spray\[0\]\.iloc\[1\] \(no_spray\)"):
        agriplan.plan(field, local=True, no_spray=[zones])
    # A frame holding the field and its obstacles: rows by position.
    frame = gpd.GeoDataFrame(
        {"role": ["field", "obstacle"]}, geometry=[field, shapely.geometry.shape(bowtie(50, 50))], index=["a", "b"]
    )
    with pytest.raises(agriplan.InvalidFieldError, match=r"at field\.iloc\[1\] \(obstacle\)"):
        agriplan.plan(frame, local=True)
    # A FeatureCollection of the user's own keeps its feature numbers.
    doc = frame.__geo_interface__
    with pytest.raises(agriplan.InvalidFieldError, match=r"at feature 1 \(obstacle\)"):
        agriplan.plan(doc, local=True)


def test_a_far_home_among_homes_is_named_by_its_index() -> None:
    lon, lat = agriplan.plan(SAMPLE).waypoints[0, :2]
    near, far = (float(lon), float(lat)), (float(lon), float(lat) + 0.2)
    with pytest.raises(agriplan.InvalidOptionError, match=r"^invalid option homes=: homes\[1\] lies 2\d\.\d km from the field"):
        agriplan.plan(SAMPLE, vehicles=2, homes=[near, far])
    with pytest.raises(agriplan.InvalidOptionError, match=r"^invalid option home=: the point lies"):
        agriplan.plan(SAMPLE, home=far)
    assert agriplan.plan(SAMPLE, vehicles=2, homes=[near, near]).n_vehicles == 2
