"""The Dask example (examples/dask_plan.py) plans a folder of fields on a local cluster of worker
processes: every good field is planned as in-process, every broken one gets a documented error,
and the plans are written.

Needs ``dask[distributed]`` besides the wheel.
"""

import importlib.util
import json
import os
import pathlib
import shutil
import sys

import agriplan
import pytest
from distributed import Client, LocalCluster

HERE = pathlib.Path(__file__).resolve().parent
EXAMPLE = HERE.parent / "examples" / "dask_plan.py"
FIELDS = HERE.parents[2] / "fields"

GOOD = ["fiboa_nl_near_0p2ha", "isoxml_js_arezzo_it", "isoxml_net_kiel_pfd22_de", "fiboa_at_withhole_4p0ha"]
LOCAL = '{"type":"Feature","properties":{"crs":"local"},"geometry":{"type":"Polygon","coordinates":[%s]}}'
BROKEN = {
    "broken_not_json": "{ this is not json",
    "broken_bowtie": LOCAL % "[[0,0],[100,100],[100,0],[0,100],[0,0]]",
    "broken_empty": "",
}


def load_example():
    if "dask_plan" in sys.modules:
        return sys.modules["dask_plan"]
    spec = importlib.util.spec_from_file_location("dask_plan", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["dask_plan"] = mod
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def client():
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster, Client(cluster) as c:
        # The workers are other processes, which cannot import the example by name: send it.
        c.upload_file(str(EXAMPLE))
        yield c


@pytest.fixture()
def folder(tmp_path):
    d = tmp_path / "fields"
    d.mkdir()
    for name in GOOD:
        shutil.copy(FIELDS / f"{name}.geojson", d / f"{name}.geojson")
    for name, text in BROKEN.items():
        (d / f"{name}.geojson").write_text(text)
    (d / "notes.txt").write_text("not a field")
    return d


def test_dask_plans_a_folder_with_broken_fields_on_worker_processes(client, folder, tmp_path):
    dask_plan = load_example()
    out = tmp_path / "out"
    rows = dask_plan.plan_folder(client, folder, out, width=5.0)

    names = sorted([f"{n}.geojson" for n in GOOD] + [f"{n}.geojson" for n in BROKEN])
    assert [r["field"] for r in rows] == names
    # The work ran in the worker processes, not here.
    assert all(r["pid"] != os.getpid() for r in rows)

    by_name = {r["field"]: r for r in rows}
    for name in GOOD:
        r = by_name[f"{name}.geojson"]
        assert r["ok"], r
        assert r["coverage_pct"] >= 98.0, r
        assert r["path_length_m"] > 0 and r["n_swaths"] > 0, r
        # The same plan as in this process (the planner is deterministic).
        here = agriplan.plan((folder / f"{name}.geojson").read_text(), width=5.0)
        assert r["n_swaths"] == here.n_swaths
        assert r["path_length_m"] == pytest.approx(here.path_length_m, rel=1e-12)
        assert r["coverage_pct"] == pytest.approx(here.coverage_pct, rel=1e-12)
        plan = json.loads((out / f"{name}.plan.geojson").read_text())
        assert plan["type"] == "FeatureCollection"
        assert any(f["properties"]["kind"] == "spray" for f in plan["features"])
    for name in BROKEN:
        r = by_name[f"{name}.geojson"]
        assert not r["ok"], r
        # Only the documented errors, each with the core's message.
        assert issubclass(getattr(agriplan, r["error_type"]), agriplan.AgriError), r
        assert r["error"], r
        assert not (out / f"{name}.plan.geojson").exists()
    assert sorted(p.name for p in out.iterdir()) == sorted(f"{n}.plan.geojson" for n in GOOD)


def test_dask_example_script_runs_against_a_running_scheduler(client, folder, tmp_path, capsys):
    dask_plan = load_example()
    code = dask_plan.main([str(folder), "-o", str(tmp_path / "out"), "--scheduler", client.scheduler.address])
    lines = capsys.readouterr().out.splitlines()
    assert code == 1  # three broken fields
    assert len(lines) == len(GOOD) + len(BROKEN) + 1
    assert sum(line.startswith("ok ") for line in lines) == len(GOOD)
    assert sum(line.startswith("error broken_") for line in lines) == len(BROKEN)
    assert lines[-1] == f"summary: {len(GOOD) + len(BROKEN)} fields, {len(GOOD)} ok, {len(BROKEN)} failed"
