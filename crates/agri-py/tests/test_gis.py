"""agriplan as a GIS user expects it: CRS honoured, plan_many over a GeoDataFrame or a list, waypoints
with vehicle and sortie columns, errors that are ValueErrors, bools refused, plans that compare by
content and show themselves in a notebook."""

from __future__ import annotations

import json
import math
import pickle
import typing

import geopandas as gpd  # type: ignore[import-untyped, unused-ignore]
import numpy as np
import pytest
import shapely.geometry

import agriplan
from conftest import FIELDS, SMALL_FIELD

SAMPLE = FIELDS / "fiboa_at_withhole_4p0ha.geojson"


def field_frame(path: typing.Any = SAMPLE) -> gpd.GeoDataFrame:
    doc = json.loads(path.read_text(encoding="utf-8"))
    feats = doc["features"] if doc.get("type") == "FeatureCollection" else [doc]
    return gpd.GeoDataFrame.from_features(feats[:1], crs="EPSG:4326")


def test_errors_are_value_errors_and_bools_are_refused() -> None:
    assert issubclass(agriplan.AgriError, ValueError)
    for cls in (agriplan.InvalidFieldError, agriplan.InvalidOptionError, agriplan.PlanningError):
        assert issubclass(cls, ValueError) and issubclass(cls, agriplan.AgriError)
    with pytest.raises(ValueError, match="width"):
        agriplan.plan(SMALL_FIELD, width=-1.0)
    for kw in ("width", "vehicles", "tank_l", "headland"):
        kwargs: dict[str, typing.Any] = {kw: True}
        with pytest.raises(agriplan.InvalidOptionTypeError, match=f"invalid option {kw}=: must be an? (number|integer), not bool"):
            agriplan.plan(SMALL_FIELD, **kwargs)


@pytest.mark.parametrize("crs", ["EPSG:3857", "EPSG:32633"])  # web mercator, UTM 33N (the field is at 15° E)
def test_a_projected_geodataframe_plans_as_the_same_field_in_wgs84(crs: str) -> None:
    wgs = field_frame()
    ref = agriplan.plan(wgs, width=5.0)
    projected = wgs.to_crs(crs)
    p = agriplan.plan(projected, width=5.0)
    a, b = ref.waypoints, p.waypoints
    assert a.shape == b.shape
    # Within a centimetre: 1e-7 degrees of latitude is 1.1 cm.
    lat = math.radians(float(a[0, 1]))
    dx = (a[:, 0] - b[:, 0]) * 111_320.0 * math.cos(lat)
    dy = (a[:, 1] - b[:, 1]) * 110_574.0
    assert float(np.max(np.hypot(dx, dy))) < 0.01
    assert p.coverage_pct == pytest.approx(ref.coverage_pct, abs=1e-6)
    # A GeoSeries too.
    assert agriplan.plan(projected.geometry, width=5.0).n_swaths == ref.n_swaths


def test_a_crs_that_cannot_be_reprojected_is_refused_naming_it() -> None:
    class Projected:
        crs = "EPSG:3857 (no to_crs)"

        @property
        def __geo_interface__(self) -> dict[str, typing.Any]:
            return shapely.geometry.box(1_674_000, 6_149_000, 1_674_200, 6_149_200).__geo_interface__

    with pytest.raises(agriplan.InvalidFieldError, match=r"EPSG:3857.*to_crs\(4326\)"):
        agriplan.plan(Projected())
    # local=True takes the coordinates as metres.
    assert agriplan.plan(Projected(), local=True).n_swaths > 0


def test_plan_many_plans_every_public_field_and_reports_a_broken_one() -> None:
    paths = sorted(FIELDS.glob("*.geojson"))
    assert len(paths) >= 50
    broken = '{"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [0, 1], [1, 0], [0, 0]]]}'
    items: list[typing.Any] = [*paths[:10], broken, *paths[10:]]
    rows = agriplan.plan_many(items, width=5.0, max_workers=2)
    table = rows.to_dict("records") if hasattr(rows, "to_dict") else rows
    assert len(table) == len(items)
    # (pandas shows a missing error as NaN.)
    errors = [r for r in table if isinstance(r["error"], str)]
    assert len(errors) == 1 and "InvalidFieldError" in errors[0]["error"], errors
    assert "self-intersect" in errors[0]["error"] or "cross" in errors[0]["error"], errors[0]["error"]
    for r in table:
        if not isinstance(r["error"], str):
            assert isinstance(r["plan"], agriplan.Plan) and r["coverage_pct"] > 90.0
    # Each row is the plan plan() makes.
    first = next(r for r in table if not isinstance(r["error"], str))
    assert first["plan"] == agriplan.plan(paths[0], width=5.0)


def test_plan_many_shows_progress_where_tqdm_is_installed(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys
    import types

    bars: list[dict[str, typing.Any]] = []

    def tqdm(iterable: typing.Iterable[typing.Any], **kwargs: typing.Any) -> typing.Iterator[typing.Any]:
        bars.append(kwargs)
        yield from iterable

    monkeypatch.setitem(sys.modules, "tqdm", types.SimpleNamespace(tqdm=tqdm))
    paths = [SAMPLE, SMALL_FIELD]
    assert len(agriplan.plan_many(paths, progress=True)) == 2
    assert bars == [{"total": 2, "unit": "field"}]
    agriplan.plan_many(paths)
    assert len(bars) == 1, "no bar unless asked for"
    monkeypatch.setitem(sys.modules, "tqdm", None)  # not installed: planned without a bar
    assert len(agriplan.plan_many(paths, progress=True)) == 2


def test_plan_many_over_a_geodataframe_keeps_its_index() -> None:
    frames = [field_frame(p) for p in sorted(FIELDS.glob("fiboa_*0p*ha.geojson"))[:4]]
    gdf = gpd.GeoDataFrame(
        {"parcel": [f"P{i}" for i in range(len(frames))]},
        geometry=[f.geometry.iloc[0] for f in frames],
        crs="EPSG:4326",
    ).set_index("parcel")
    out = agriplan.plan_many(gdf.to_crs("EPSG:3857"), width=5.0)
    assert list(out.index) == list(gdf.index) and out.index.name == "parcel"
    assert out["error"].isna().all() and (out["n_swaths"] > 0).all()
    # plan() of several far-apart rows points to plan_many.
    far = gpd.GeoDataFrame(geometry=[field_frame(SAMPLE).geometry.iloc[0], field_frame(SMALL_FIELD).geometry.iloc[0]], crs=4326)
    with pytest.raises(agriplan.InvalidFieldError, match="plan_many"):
        agriplan.plan(far)


def test_waypoints_carry_vehicle_and_sortie() -> None:
    p = agriplan.plan(SAMPLE, width=5.0, vehicles=2)
    wp = p.waypoints
    assert wp.shape[1] == 6
    assert set(np.unique(wp[:, 4])) == {0.0, 1.0}
    for v in (0.0, 1.0):
        t = wp[wp[:, 4] == v, 2]
        assert np.all(np.diff(t) >= 0.0), "time rises within each aircraft"
    s = agriplan.plan(SAMPLE, width=5.0, tank_l=10.0).waypoints
    assert set(np.unique(s[:, 5])) == set(float(k) for k in range(int(s[:, 5].max()) + 1)) and s[:, 5].max() >= 1


def test_plans_compare_by_content_and_show_themselves() -> None:
    a = agriplan.plan(SMALL_FIELD, width=5.0)
    b = pickle.loads(pickle.dumps(a))
    assert a == b and hash(a) == hash(b) and len({a, b}) == 1
    c = agriplan.plan(SMALL_FIELD, width=6.0)
    assert a != c and a != "plan"
    r = repr(a)
    assert "fiboa_de_sh_maxholes_0p9ha" in r or "ha," in r
    assert "1 aircraft" in r and " ha" in r
    assert "2 aircraft" in repr(agriplan.plan(SMALL_FIELD, vehicles=2))
    svg = a._repr_svg_()
    assert svg.startswith("<svg") and svg.rstrip().endswith("</svg>")


def test_to_geodataframe_has_a_row_per_feature_and_the_crs() -> None:
    p = agriplan.plan(SAMPLE, width=5.0, vehicles=2)
    gdf = p.to_geodataframe()
    assert len(gdf) == len(p.__geo_interface__["features"])
    assert gdf.crs is not None and gdf.crs.to_epsg() == 4326
    for col in ("kind", "vehicle", "seq", "spray", "t_s"):
        assert col in gdf.columns, col
    wps = gdf[gdf["kind"] == "waypoint"]
    assert len(wps) == p.waypoints.shape[0]
    assert set(wps["vehicle"].astype(int)) == {0, 1}
    local = agriplan.plan(shapely.geometry.box(0, 0, 60, 40), local=True).to_geodataframe()
    assert local.crs is None and (local["kind"] == "spray").any()


def test_a_home_far_from_the_field_is_refused_naming_it_and_the_distance() -> None:
    # Issue 25: home=(0, 0) planned a 12,272 km transit and check() said nothing.
    with pytest.raises(agriplan.InvalidOptionError, match=r"home.*the point lies [0-9.]+ km from the field") as ei:
        agriplan.plan(SAMPLE, home=(0, 0))
    assert isinstance(ei.value, ValueError) and "raise the limit with max_ground_distance_m=" in str(ei.value)
    lon, lat = agriplan.plan(SAMPLE).waypoints[0, :2]
    with pytest.raises(agriplan.InvalidOptionError, match="home"):
        agriplan.plan(SAMPLE, home=(float(lat), float(lon)))  # lon and lat swapped
    with pytest.raises(agriplan.InvalidOptionError, match="origin"):
        agriplan.plan(SAMPLE, origin=(float(lon), float(lat) + 0.1))  # 11 km north
    with pytest.raises(agriplan.InvalidOptionError, match="refill"):
        agriplan.plan(SAMPLE, tank_l=10.0, refill=(float(lon) + 0.2, float(lat)))
    # 7 km south plans with the limit raised; the plan's check() holds it to its own limit, and
    # it pickles with it.
    far = (float(lon), float(lat) - 0.063)
    with pytest.raises(agriplan.InvalidOptionError, match="home"):
        agriplan.plan(SAMPLE, home=far)
    p = agriplan.plan(SAMPLE, home=far, max_ground_distance_m=8000.0)
    assert p.summary["max_ground_distance_m"] == 8000.0
    assert p.check()["errors"] == []
    assert pickle.loads(pickle.dumps(p)) == p
    # Without the option the summary says nothing of it (default plans keep their bytes).
    assert "max_ground_distance_m" not in agriplan.plan(SAMPLE).summary
