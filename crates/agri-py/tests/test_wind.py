"""The wind and sensitive areas from Python (issue 22): the summary's wind and buffers, check()'s
buffer rows, wind_order, and a bad wind_order refused as a ValueError."""

from __future__ import annotations

from typing import Any, Dict

import pytest

import agriplan
from conftest import local_field

FIELD = local_field([[[0, 0], [100, 0], [100, 60], [0, 60], [0, 0]]])
HOUSE: Dict[str, Any] = {
    "type": "Feature",
    "properties": {"role": "sensitive"},
    "geometry": {"type": "Polygon", "coordinates": [[[105, 25], [115, 25], [115, 35], [105, 35], [105, 25]]]},
}
WITH_HOUSE = {"type": "FeatureCollection", "properties": {"crs": "local"}, "features": [FIELD, HOUSE]}


def test_the_summary_records_the_wind_and_each_buffer_and_check_agrees() -> None:
    p = agriplan.plan(WITH_HOUSE, local=True, wind_from=270, wind_mps=3)
    wind = p.summary["wind"]
    assert (wind["from_deg"], wind["speed_mps"]) == (270.0, 3.0)
    share = wind["downwind_first_pct"]
    assert share is not None and 50.0 < share <= 100.0
    area = p.summary["buffers"]["areas"][0]
    assert area["holds"] and area["drift_m"] == pytest.approx(6.0)
    d = area["least_drift_distance_m"]
    assert d is not None and d >= 10.0 - 0.05
    rep = p.check()
    assert rep["errors"] == []
    assert rep["buffers"][0]["least_drift_distance_m"] == pytest.approx(d)
    # Without a wind the summary has no wind, and the buffer's distance has no drift.
    calm = agriplan.plan(WITH_HOUSE, local=True)
    assert "wind" not in calm.summary
    b = calm.summary["buffers"]["areas"][0]
    assert b["drift_m"] == 0.0 and b["least_distance_m"] == b["least_drift_distance_m"]


def test_wind_order_shortest_is_the_windless_order_and_a_bad_one_is_refused() -> None:
    down = agriplan.plan(FIELD, local=True, wind_from=0, wind_mps=2)
    short = agriplan.plan(FIELD, local=True, wind_from=0, wind_mps=2, wind_order="shortest")
    a, b = down.summary["wind"]["downwind_first_pct"], short.summary["wind"]["downwind_first_pct"]
    assert a is not None and b is not None and a >= b
    with pytest.raises(ValueError, match="wind-order|wind_order"):
        agriplan.plan(FIELD, local=True, wind_from=0, wind_mps=2, wind_order="upwind")  # type: ignore[arg-type]
