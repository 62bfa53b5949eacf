"""A Plan pickles: every attribute and output survives, bit for bit, across processes too."""

from __future__ import annotations

import copy
import pickle
from concurrent.futures import ProcessPoolExecutor
import multiprocessing

import numpy as np
import pytest

import agriplan
from conftest import SMALL_FIELD, local_field, square
from test_api import SUMMARY_KEYS


def same(a: agriplan.Plan, b: agriplan.Plan) -> None:
    assert a.to_geojson() == b.to_geojson()
    assert a.summary == b.summary
    for k in SUMMARY_KEYS + ["algorithm", "width_m", "angles_deg", "home", "origin", "crs", "name", "field_geojson"]:
        assert getattr(a, k) == getattr(b, k), k
    assert np.array_equal(a.waypoints, b.waypoints)
    assert a.check() == b.check()
    # The generic autopilot's budget holds this mission whole (a plan made without a budget).
    assert a.mission("qgc", autopilot="generic") == b.mission("qgc", autopilot="generic")


@pytest.mark.parametrize("protocol", range(2, pickle.HIGHEST_PROTOCOL + 1))
def test_round_trip(protocol: int) -> None:
    p = agriplan.plan(SMALL_FIELD, width=5.0, home=(8.3514, 54.9206), turn_radius=2.0)
    q = pickle.loads(pickle.dumps(p, protocol=protocol))
    assert type(q) is agriplan.Plan
    same(p, q)
    assert q.render() == p.render()


def test_local_field_and_copies() -> None:
    p = agriplan.plan(local_field([square(90), square(10, 30, 30)]), width=4.0, origin=(7.0, 51.0))
    same(p, pickle.loads(pickle.dumps(p)))
    same(p, copy.deepcopy(p))
    same(p, copy.copy(p))


def _plan_in_worker(path: str) -> agriplan.Plan:
    return agriplan.plan(path, width=5.0)


def test_plans_come_back_from_worker_processes() -> None:
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=1, mp_context=ctx) as ex:
        q = ex.submit(_plan_in_worker, str(SMALL_FIELD)).result(timeout=300)
    p = agriplan.plan(SMALL_FIELD, width=5.0)
    assert q.to_geojson() == p.to_geojson()
