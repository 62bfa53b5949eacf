"""The types a user's code is checked against (issue 25): the TypedDicts of `Plan.summary`,
`Plan.check()`, `Plan.sorties` and `Plan.vehicles` against the dicts plans really give, and
``mypy --strict`` on a small user script, which must pass, and on scripts with a mistake, which
must fail naming it."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import typing
from pathlib import Path

import pytest

import agriplan
from conftest import SMALL_FIELD, local_field, square


def keys_of(td: typing.Any) -> tuple[set[str], set[str]]:
    """(required, optional) keys of a TypedDict."""
    return set(td.__required_keys__), set(td.__optional_keys__)


def assert_fits(value: typing.Mapping[str, typing.Any], td: typing.Any, what: str) -> None:
    required, optional = keys_of(td)
    missing = required - set(value)
    unknown = set(value) - required - optional
    assert not missing, f"{what}: {td.__name__} requires {sorted(missing)}, the plan has none"
    assert not unknown, f"{what}: the plan gives {sorted(unknown)}, which {td.__name__} does not declare (_types.py)"


def sample_plans() -> dict[str, agriplan.Plan]:
    rx = {
        "type": "FeatureCollection",
        "features": [
            {"type": "Feature", "properties": {"rate_l_ha": 30.0}, "geometry": {"type": "Polygon", "coordinates": [square(50)]}}
        ],
    }
    house = {
        "type": "Feature",
        "properties": {"role": "sensitive"},
        "geometry": {"type": "Polygon", "coordinates": [[[105, 40], [115, 40], [115, 50], [105, 50], [105, 40]]]},
    }
    return {
        "plain": agriplan.plan(SMALL_FIELD),
        "fleet": agriplan.plan(SMALL_FIELD, vehicles=2),
        "sorties": agriplan.plan(SMALL_FIELD, vehicles=2, tank_l=5.0, endurance_min=6.0),
        "prescription": agriplan.plan(local_field([square(100)]), local=True, prescription=rx, tank_l=10.0),
        "wind, far limit": agriplan.plan(SMALL_FIELD, wind_from=90.0, wind_mps=2.0, angle=90.0, max_ground_distance_m=6000.0),
        "sensitive area": agriplan.plan(
            {"type": "FeatureCollection", "properties": {"crs": "local"}, "features": [local_field([square(100)]), house]},
            local=True,
            wind_from=270.0,
            wind_mps=2.0,
        ),
    }


@pytest.fixture(scope="module")
def plans() -> dict[str, agriplan.Plan]:
    return sample_plans()


def test_the_typed_dicts_declare_what_plans_give(plans: dict[str, agriplan.Plan]) -> None:
    seen: set[str] = set()
    for what, p in plans.items():
        s = p.summary
        assert_fits(s, agriplan.Summary, f"{what} summary")
        seen |= set(s)
        for v in p.vehicles or []:
            assert_fits(v, agriplan.VehicleSummary, f"{what} vehicles")
        for k in p.sorties or []:
            assert_fits(k, agriplan.Sortie, f"{what} sorties")
        for z in s.get("zones", []):
            assert_fits(z, agriplan.ZoneSummary, f"{what} zones")
        if "wind" in s:
            assert_fits(s["wind"], agriplan.WindSummary, f"{what} wind")
        if "buffers" in s:
            assert_fits(s["buffers"], agriplan.BufferSummary, f"{what} buffers")
            for b in s["buffers"]["areas"]:
                assert_fits(b, agriplan.BufferCheck, f"{what} buffers areas")
        rep = p.check()
        assert_fits(rep, agriplan.CheckReport, f"{what} check()")
        for b in rep.get("buffers", []):
            assert_fits(b, agriplan.BufferCheck, f"{what} check() buffers")
    # The samples reach the optional keys, so that a renamed one is seen.
    required, optional = keys_of(agriplan.Summary)
    assert required | {"vehicles", "sorties", "zones", "volume_l", "makespan_s", "warnings", "wind", "buffers"} <= seen, seen


@pytest.fixture(scope="module")
def mypy_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("mypy-cache")


def run_mypy(folder: Path, cache: Path, code: str) -> subprocess.CompletedProcess[str]:
    script = folder / "user_script.py"
    script.write_text(textwrap.dedent(code))
    # Run where the installed wheel, not the sources, is what `import agriplan` finds.
    env = {k: v for k, v in os.environ.items() if k not in ("MYPYPATH", "PYTHONPATH")}
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--cache-dir", str(cache), "--ignore-missing-imports", script.name],
        capture_output=True, text=True, cwd=folder, env=env, timeout=600,
    )


#: A user's script: fields in every form, the typed dicts read, missions written.
GOOD = '''
    from pathlib import Path
    from typing import Optional

    import agriplan
    from shapely.geometry import Point, box

    def mission_files(path: str, out: Path) -> list[Path]:
        p: agriplan.Plan = agriplan.plan(path, width=5.0, vehicles=2, tank_l=10.0)
        summary: agriplan.Summary = p.summary
        coverage: float = summary["coverage_pct"]
        makespan: Optional[float] = summary.get("makespan_s")
        report: agriplan.CheckReport = p.check()
        if report["errors"] or coverage < 95.0 or makespan is None:
            raise SystemExit("\\n".join(report["errors"]))
        for s in p.sorties or []:
            litres: float = s["volume_l"]
            assert litres <= 10.0
        written = []
        for vehicle, sortie, text in p.missions("qgc", altitude=4.0):
            f = out / f"v{vehicle}_s{sortie}.plan"
            f.write_text(text)
            written.append(f)
        return written

    local = agriplan.plan(box(0, 0, 120, 80), local=True, obstacles=[(Point(60, 40), 2.0), box(10, 10, 20, 20)])
    from_wkt = agriplan.plan("POLYGON ((5 50, 5.001 50, 5.001 50.001, 5 50))", home=(5.0005, 50.0002))
    table = agriplan.plan_many([Path("a.geojson"), {"type": "Polygon", "coordinates": []}], width=6.0)
    try:
        agriplan.plan(local.field_geojson, width=-1.0)
    except ValueError as e:
        print(e)
    print(mission_files("field.geojson", Path(".")), from_wkt.waypoints.shape, local.render()[:4])
'''

#: Lines with one mistake each, and the words mypy's error on the line must have.
BAD = [
    ('agriplan.plan("f.geojson", width="5")', ['Argument "width"', '"str"', '"float"']),
    ('agriplan.plan("f.geojson", algo="spiral")', ['Argument "algo"', "spiral"]),
    ("agriplan.plan(42)", ['Argument 1 to "plan"', '"int"']),
    ('print(agriplan.plan("f.geojson").summary["coverage"])', ['"Summary" has no key "coverage"']),
    ('x: str = agriplan.plan("f.geojson").check()["coverage_pct"]', ['"float"', '"str"']),
    ('n: int = len(agriplan.plan("f.geojson").sorties)', ['"len"', "Sortie", "None"]),
    ('agriplan.plan("f.geojson", obstacles=[(box(0, 0, 1, 1), 2.0, 3.0)])', ['List item 0', '"tuple[Any, float, float]"']),
]


def test_mypy_strict_passes_a_users_script(tmp_path: Path, mypy_cache: Path) -> None:
    r = run_mypy(tmp_path, mypy_cache, GOOD)
    assert r.returncode == 0, r.stdout + r.stderr


def test_mypy_strict_names_each_mistake_of_a_users_script(tmp_path: Path, mypy_cache: Path) -> None:
    head = ["import agriplan", "from shapely.geometry import box"]
    r = run_mypy(tmp_path, mypy_cache, "\n".join(head + [line for line, _ in BAD]) + "\n")
    assert r.returncode == 1, r.stdout + r.stderr
    errors: dict[int, list[str]] = {}
    for out in r.stdout.splitlines():
        parts = out.split(":", 3)
        if len(parts) == 4 and parts[2].strip() == "error":
            errors.setdefault(int(parts[1]), []).append(parts[3])
    for i, (line, words) in enumerate(BAD, start=len(head) + 1):
        found = errors.pop(i, [])
        assert len(found) == 1, f"line {i} {line!r}: {found or 'no error'}\n{r.stdout}"
        for w in words:
            assert w in found[0], f"line {i} {line!r}: {found[0]}"
    assert not errors, errors
