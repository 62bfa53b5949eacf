"""Variable rate from a prescription map: agriplan.plan(prescription=...)."""

from __future__ import annotations

import json
import pickle
from pathlib import Path
from typing import Any, Dict, List

import pytest

import agriplan
from conftest import local_field

FIELD = local_field([[[0, 0], [120, 0], [120, 80], [0, 80], [0, 0]]])


def zone(name: str, rate: Any, x0: float, x1: float) -> Dict[str, Any]:
    ring = [[x0, -10], [x1, -10], [x1, 90], [x0, 90], [x0, -10]]
    return {"type": "Feature", "properties": {"name": name, "rate_l_ha": rate}, "geometry": {"type": "Polygon", "coordinates": [ring]}}


def rx(*zones: Dict[str, Any]) -> Dict[str, Any]:
    return {"type": "FeatureCollection", "features": list(zones)}


def spray_rates(p: agriplan.Plan) -> List[float]:
    doc = json.loads(p.to_geojson())
    return [f["properties"]["rate_l_ha"] for f in doc["features"] if f["properties"]["kind"] == "spray"]


def test_dict_text_and_path_plan_alike(tmp_path: Path) -> None:
    m = rx(zone("low", 10, 0, 40), zone("high", 40, 40, 80), zone("off", 0, 80, 100))
    a = agriplan.plan(FIELD, local=True, prescription=m, tank_l=8.0)
    path = tmp_path / "rx.geojson"
    path.write_text(json.dumps(m))
    for other in (json.dumps(m), path, str(path)):
        assert agriplan.plan(FIELD, local=True, prescription=other, tank_l=8.0).to_geojson() == a.to_geojson()
    rates = spray_rates(a)
    assert {10.0, 40.0, 20.0} <= set(rates) and 0.0 not in rates
    s = a.summary
    assert [z["name"] for z in s["zones"]] == ["low", "high", "off", "outside"]
    assert s["zones"][2]["planned_l"] == 0.0
    assert sum(r["volume_l"] for r in s["sorties"]) == pytest.approx(s["volume_l"], rel=1e-9)
    # The rates survive pickling.
    assert spray_rates(pickle.loads(pickle.dumps(a))) == rates


def test_outside_skipped_and_bad_maps_named() -> None:
    p = agriplan.plan(FIELD, local=True, prescription=rx(zone("mid", 30, 40, 80)), outside_zones="skip")
    assert set(spray_rates(p)) == {30.0}
    for bad, words in [
        (rx(zone("a", 10, 0, 60), zone("b", 20, 50, 120)), ['zone 0 ("a")', 'zone 1 ("b")', "overlap"]),
        (rx(zone("neg", -3, 0, 60)), ['zone 0 ("neg")', "rate_l_ha is -3"]),
        (rx(zone("word", "ten", 0, 60)), ['zone 0 ("word")', "not a number"]),
    ]:
        with pytest.raises(agriplan.InvalidOptionError) as e:
            agriplan.plan(FIELD, local=True, prescription=bad)
        for w in words:
            assert w in str(e.value), str(e.value)
    with pytest.raises(agriplan.InvalidOptionError, match="outside_zones="):
        agriplan.plan(FIELD, local=True, outside_zones="skip")
    with pytest.raises(TypeError):
        agriplan.plan(FIELD, local=True, prescription=3)  # type: ignore[arg-type]


RAW = Path(__file__).resolve().parents[3] / "fields" / "raw"


def test_isoxml_fertilizer_map_reads_with_a_density_and_plans() -> None:
    fm = RAW / "isoxml-py__v4_farmdoc_fertilizer_map_1__TASKDATA.XML"
    # A mass per area without a density: refused naming the zone and the DDI.
    with pytest.raises(agriplan.InvalidOptionError) as e:
        agriplan.plan(fm, prescription=fm)
    assert "treatment zone 3" in str(e.value) and "DDI 6" in str(e.value), str(e.value)
    m = agriplan.read_prescription(fm, product_density_kg_l=1.3)
    rates = {f["properties"]["name"]: f["properties"]["rate_l_ha"] for f in m["features"]}
    # TZN 3: PDV B=16000 mg/m² = 160 kg/ha; at 1.3 kg/L, 123.08 L/ha.
    assert rates["TSK1 zone 3"] == pytest.approx(16000 * 0.01 / 1.3, rel=1e-12)
    assert len(rates) == 32
    p = agriplan.plan(fm, prescription=m)
    assert {z["name"] for z in p.summary["zones"]} >= set(rates)
    allowed = list(rates.values()) + [20.0]
    for r in spray_rates(p):
        assert any(r == pytest.approx(z, rel=1e-12) for z in allowed), r


def test_isoxml_seeding_map_reads_with_the_seed_volume_and_plans() -> None:
    afe = RAW / "isoxml-dotnet__ExternalFiles_AFE.zip"
    # A count per area (seeds/m²) without the seeds' volume: refused naming the keyword's flag.
    with pytest.raises(agriplan.InvalidOptionError) as e:
        agriplan.read_prescription(afe, task="TSK3")
    assert "DDI 11" in str(e.value) and "ml-per-1000" in str(e.value), str(e.value)
    m = agriplan.read_prescription(afe, task="TSK3", product_ml_per_1000=50.0)
    rates = sorted(f["properties"]["rate_l_ha"] for f in m["features"])
    # The densest cell: 92858 × 0.001 seeds/m² × 50 ml ÷ 100 = 46.429 L/ha.
    assert rates[-1] == pytest.approx(92858 * 0.001 * 50 / 100, rel=1e-12)
    # plan() has no partfield= (the zip holds four fields): the field as the CLI reads it.
    field = agriplan._agriplan._field_file_text(afe, partfield="PFD33")
    assert field is not None
    p = agriplan.plan(field, prescription=m)
    assert p.summary["volume_l"] > 0
    for r in spray_rates(p):
        assert any(r == pytest.approx(z, rel=1e-12) for z in rates + [20.0]), r


def test_geodataframe_with_a_rate_column(tmp_path: Path) -> None:
    gpd = pytest.importorskip("geopandas")
    shapely_geometry = pytest.importorskip("shapely.geometry")
    gdf = gpd.GeoDataFrame(
        {"name": ["west", "east"], "dose": [10.0, 40.0]},
        geometry=[shapely_geometry.box(-10, -10, 60, 90), shapely_geometry.box(60, -10, 130, 90)],
    )
    with pytest.raises(agriplan.InvalidOptionError, match="rate_l_ha"):
        agriplan.plan(FIELD, local=True, prescription=gdf)
    m = agriplan.read_prescription(gdf, rate_attribute="dose")
    p = agriplan.plan(FIELD, local=True, prescription=m)
    assert set(spray_rates(p)) == {10.0, 40.0}
    assert [z["name"] for z in p.summary["zones"]][:2] == ["west", "east"]
    with pytest.raises(agriplan.InvalidOptionError, match="dose"):
        agriplan.read_prescription(rx(zone("a", 10, 0, 60)), rate_attribute="dose")
