"""Random fields (hypothesis): only documented exceptions, and the same results as the CLI.

The CLI comparison runs the agri-cli binary on the very text `plan()` planned, with the same
options, and wants the same plan GeoJSON bytes, or the same refusal (exit code and message).
"""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
from hypothesis import given, note, strategies as st

import agriplan
from conftest import SAMPLE_FIELDS, cli_path, cli_spelling, run_cli

import pytest

#: What plan() may raise on any input (documented in its docstring).
DOCUMENTED = (agriplan.AgriError, TypeError, OSError)


@st.composite
def star(draw: Any, cx: float, cy: float, rmax: float, max_n: int = 40) -> List[List[float]]:
    """A closed star-shaped ring around (cx, cy), counter-clockwise: n >= 5 vertices at jittered,
    evenly spaced angles (gaps under 108 degrees) and radii from 0.35 to 1 of `rmax`, so that the
    ring holds the disc of radius 0.2 `rmax` around its centre."""
    n = draw(st.integers(5, max_n))
    ring = []
    for i in range(n):
        a = (i + draw(st.floats(0.0, 0.5))) / n * 2 * math.pi
        r = draw(st.floats(0.35, 1.0)) * rmax
        ring.append([round(cx + r * math.cos(a), 3), round(cy + r * math.sin(a), 3)])
    ring.append(ring[0])
    return ring


@st.composite
def fields(draw: Any) -> Dict[str, Any]:
    """A field in local metres or lon/lat: a star-shaped boundary, holes, point obstacles,
    no-spray zones."""
    R = draw(st.floats(25, 300))
    rings = [draw(star(0.0, 0.0, R))]
    features: List[Dict[str, Any]] = []
    # Holes and zones inside the disc of radius 0.2 R that the boundary holds (they may overlap
    # each other: the core refuses overlapping holes, which the test accepts as documented).
    for _ in range(draw(st.integers(0, 3))):
        a, d = draw(st.floats(0, 2 * math.pi)), draw(st.floats(0, 0.1 * R))
        rings.append(draw(star(d * math.cos(a), d * math.sin(a), draw(st.floats(0.02, 0.08)) * R, 12)))
    for _ in range(draw(st.integers(0, 2))):
        a, d = draw(st.floats(0, 2 * math.pi)), draw(st.floats(0, 0.17 * R))
        features.append({"type": "Feature", "properties": {"role": "obstacle", "radius_m": draw(st.floats(0.2, 3.0))},
                         "geometry": {"type": "Point", "coordinates": [d * math.cos(a), d * math.sin(a)]}})
    if draw(st.booleans()):
        a, d = draw(st.floats(0, 2 * math.pi)), draw(st.floats(0, 0.1 * R))
        features.append({"type": "Feature", "properties": {"role": "no_spray"},
                         "geometry": {"type": "Polygon", "coordinates": [draw(star(d * math.cos(a), d * math.sin(a), 0.08 * R, 8))]}})
    field = {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": rings}}
    doc: Dict[str, Any] = {"type": "FeatureCollection", "properties": {}, "features": [field, *features]}
    if draw(st.booleans()):
        doc["properties"]["crs"] = "local"
    else:
        lon0, lat0 = draw(st.floats(-170, 170)), draw(st.floats(-60, 60))
        kx, ky = 1 / (111_320 * math.cos(math.radians(lat0))), 1 / 110_540

        def to_ll(c: List[float]) -> List[float]:
            return [round(lon0 + c[0] * kx, 9), round(lat0 + c[1] * ky, 9)]

        for f in doc["features"]:
            g = f["geometry"]
            if g["type"] == "Point":
                g["coordinates"] = to_ll(g["coordinates"])
            else:
                g["coordinates"] = [[to_ll(c) for c in r] for r in g["coordinates"]]
    return doc


@st.composite
def options(draw: Any) -> Dict[str, Any]:
    o: Dict[str, Any] = {"width": draw(st.floats(1.0, 20.0))}
    if draw(st.booleans()):
        o["angle"] = draw(st.floats(-360, 360))
    o["headland"] = draw(st.integers(0, 2))
    if draw(st.booleans()):
        o["turn_radius"] = draw(st.floats(0.0, 6.0))
    o["clearance"] = draw(st.floats(0.0, 3.0))
    o["algo"] = draw(st.sampled_from(["boustrophedon", "boustrophedon", "boustrophedon", "grid"]))
    if draw(st.booleans()):
        o["direction_cost"] = "eq21"
    return o


def cli_args(o: Dict[str, Any]) -> List[str]:
    args = []
    for k, v in o.items():
        args.append(f"--{k.replace('_', '-')}={v!r}" if isinstance(v, float) else f"--{k.replace('_', '-')}={v}")
    return args


def invariants(p: agriplan.Plan) -> None:
    s: Dict[str, Any] = dict(p.summary)
    for k, v in s.items():
        assert v is None or isinstance(v, (list, dict)) or math.isfinite(v), k
    assert -1e-9 <= p.coverage_pct <= 100.0 + 1e-6
    assert p.outside_spray_pct >= 0.0 and p.path_length_m > 0.0
    wp = p.waypoints
    assert wp.shape == (sum(1 for f in p.__geo_interface__["features"] if f["properties"]["kind"] == "waypoint"), 6)
    assert np.isfinite(wp).all()
    # The core's guarantees, seen through the binding: the checker finds nothing wrong.
    assert p.outside_spray_pct <= 0.5
    assert p.check()["errors"] == []


@given(fields(), options())
def test_random_fields_raise_only_documented_errors(doc: Dict[str, Any], o: Dict[str, Any]) -> None:
    try:
        p = agriplan.plan(doc, **o)
    except DOCUMENTED as e:
        note(f"refused: {type(e).__name__}: {e}")
        assert str(e)
        return
    invariants(p)


@pytest.mark.skipif(cli_path() is None, reason="agri-cli is not built")
@given(fields(), options())
def test_random_fields_match_the_cli(doc: Dict[str, Any], o: Dict[str, Any]) -> None:
    cli = cli_path()
    assert cli is not None
    text = agriplan.field_geojson(doc)
    with tempfile.TemporaryDirectory() as d:
        f, out = Path(d) / "field.geojson", Path(d) / "plan.geojson"
        f.write_text(text)
        r = run_cli(cli, ["plan", str(f), "-o", str(out), "--json", *cli_args(o)])
        try:
            p = agriplan.plan(text, **o)
        except agriplan.AgriError as e:
            if type(e) is agriplan.AgriError:
                expected = 70  # an internal error
            elif isinstance(e, agriplan.PlanningError) and not str(e).startswith("limit exceeded"):
                expected = 3
            else:
                expected = 2
            assert r.returncode == expected, (str(e), r.stderr)
            assert cli_spelling(str(e)) in r.stderr, (str(e), r.stderr)
            return
        assert r.returncode == 0, r.stderr
        assert out.read_text() == p.to_geojson()
        s = json.loads(r.stdout)
        mine: Dict[str, Any] = dict(p.summary)
        s.pop("plan_ms"), mine.pop("plan_ms")
        assert s == mine


@given(st.recursive(
    st.none() | st.booleans() | st.floats() | st.integers() | st.text(max_size=8),
    lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.sampled_from(["type", "features", "geometry", "coordinates", "properties", "role", "crs"]), kids, max_size=4),
    max_leaves=30,
))
def test_junk_geojson_raises_only_documented_errors(junk: Any) -> None:
    for field in (junk, {"type": "Feature", "geometry": junk}, {"type": "Polygon", "coordinates": junk}):
        try:
            agriplan.plan(field if isinstance(field, dict) else json.dumps(field))
        except DOCUMENTED:
            pass


@pytest.mark.parametrize("path", SAMPLE_FIELDS, ids=lambda p: p.stem)
def test_sample_fields_match_the_cli(path: Path, tmp_path: Path) -> None:
    cli = cli_path()
    if cli is None:
        pytest.skip("agri-cli is not built")
    for o in ({}, {"width": 7.5, "headland": 2, "turn_radius": 3.0}, {"algo": "grid", "width": 6.0}):
        out = tmp_path / "p.geojson"
        r = run_cli(cli, ["plan", str(path), "-o", str(out), *cli_args(o)])
        assert r.returncode == 0, r.stderr
        p = agriplan.plan(path, **o)
        assert out.read_text() == p.to_geojson(), o
