"""The GIL is released while planning: threads plan at once, and Python keeps running meanwhile."""

from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import agriplan
from conftest import SAMPLE_FIELDS, FIELDS

#: A field that takes a while to plan (about 1,300 vertices).
SLOW_FIELD = FIELDS / "isoxml_net_plugfest_nafta_117ha_834v_us.geojson"


def test_thread_pool_gives_the_serial_results() -> None:
    serial = [agriplan.plan(f, width=5.0).to_geojson() for f in SAMPLE_FIELDS]
    with ThreadPoolExecutor(max_workers=4) as ex:
        pooled = list(ex.map(lambda f: agriplan.plan(f, width=5.0).to_geojson(), SAMPLE_FIELDS * 2))
    assert pooled == serial * 2


def test_python_runs_while_a_field_is_planned() -> None:
    done = threading.Event()
    result: list[agriplan.Plan] = []

    def work() -> None:
        result.append(agriplan.plan(SLOW_FIELD, width=5.0))
        done.set()

    t0 = time.perf_counter()
    t = threading.Thread(target=work)
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1  # pure Python: runs only while the planner does not hold the GIL
        time.sleep(0)
    t.join()
    elapsed = time.perf_counter() - t0
    assert result and result[0].coverage_pct > 95.0
    # Planning takes well over 10 ms; with the GIL held the loop could not spin meanwhile.
    assert elapsed > 0.01
    assert ticks > 100, (ticks, elapsed)
