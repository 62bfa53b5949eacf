"""Every documented error: its class, the core's message, and the CLI's verdict on the same input."""

from __future__ import annotations

import json
import pickle
from pathlib import Path
from typing import Any, Dict, List, Tuple

import pytest

import agriplan
from conftest import SMALL_FIELD, local_field, run_cli, square


def test_hierarchy() -> None:
    for cls in (agriplan.InvalidFieldError, agriplan.InvalidOptionError, agriplan.PlanningError):
        assert issubclass(cls, agriplan.AgriError)
        assert cls.__module__ == "agriplan"
    assert issubclass(agriplan.AgriError, Exception)
    assert not issubclass(agriplan.InvalidFieldError, agriplan.PlanningError)
    e = agriplan.InvalidFieldError("invalid field: x at y")
    assert str(pickle.loads(pickle.dumps(e))) == "invalid field: x at y"


SQ = [square(100)]

#: (field, options, words of the message)
FIELD_CASES: List[Tuple[Any, Dict[str, Any], str]] = [
    ("{not json", {}, "not JSON"),
    ('{"type":"FeatureCollection","features":[]}', {}, "empty FeatureCollection"),
    (local_field([[[0, 0], [100, 0], [100, 100], [0, 100]]]), {}, "ring"),  # unclosed
    (local_field([[[0, 0], [100, 100], [100, 0], [0, 100], [0, 0]]]), {}, "self-intersecting"),
    (local_field([[[0, 0], [100, 0], [0, 0]]]), {}, "vertices"),
    ('{"type":"Polygon","coordinates":[[[0,0],[1,0],[1,NaN],[0,0]]]}', {}, "NaN"),
    ({"type": "Polygon", "coordinates": [[[0, 0], [200, 0], [200, 1], [0, 0]]]}, {}, "lon"),
    ({"type": "Feature", "properties": {"role": "obstacle"}, "geometry": {"type": "Polygon", "coordinates": SQ}}, {}, "field"),
    (local_field([square(100), square(10, 200, 200)]), {}, "outside"),  # hole outside the field
    (local_field([square(100), square(20, 10, 10), square(20, 20, 20)]), {}, "overlap"),
]


@pytest.mark.parametrize("field,opts,words", FIELD_CASES)
def test_invalid_field(field: Any, opts: Dict[str, Any], words: str, tmp_path: Path, cli: Path) -> None:
    with pytest.raises(agriplan.InvalidFieldError) as ei:
        agriplan.plan(field, **opts)
    msg = str(ei.value)
    assert msg.startswith("invalid field: "), msg
    assert words.lower() in msg.lower(), msg
    # The CLI refuses the same input with exit code 2 and the same message.
    f = tmp_path / "f.geojson"
    f.write_text(agriplan.field_geojson(field))
    r = run_cli(cli, ["plan", str(f), "-o", str(tmp_path / "p.geojson")])
    assert r.returncode == 2, r.stderr
    assert msg in r.stderr, (msg, r.stderr)


OPTION_CASES: List[Tuple[Dict[str, Any], str]] = [
    ({"width": 0.0}, "width"),
    ({"width": float("nan")}, "width"),
    ({"width": 500.0}, "width"),  # wider than the field allows
    ({"speed": -1.0}, "speed"),
    ({"transit_speed": 0.0}, "transit-speed"),
    ({"accel": 0.0}, "accel"),
    ({"turn_radius": -2.0}, "turn-radius"),
    ({"clearance": float("inf")}, "clearance"),
    ({"angle": float("nan")}, "angle"),
    ({"headland": 101}, "headland"),
    ({"headland": -1}, "headland"),
    ({"algo": "spiral"}, "algo"),
    ({"direction_cost": "length"}, "direction-cost"),
    ({"div": 0, "algo": "grid"}, "div"),
    ({"vehicles": 0}, "vehicles"),
    ({"vehicles": 65}, "vehicles"),
    ({"vehicles": 2, "separation": float("nan")}, "separation"),
    ({"vehicles": 2, "separation": -1.0}, "separation"),
    ({"vehicles": 3, "homes": [(0.0, 0.0), (10.0, 0.0)]}, "home"),
    ({"home": (1.0, 2.0, 3.0)}, "home"),
    ({"home": (float("nan"), 0.0)}, "home"),
    ({"origin": "here"}, "origin"),
]


@pytest.mark.parametrize("opts,name", OPTION_CASES)
def test_invalid_option(opts: Dict[str, Any], name: str) -> None:
    with pytest.raises(agriplan.InvalidOptionError) as ei:
        agriplan.plan(local_field(SQ), **opts)
    assert f"--{name}" in str(ei.value), str(ei.value)


def test_option_messages_are_the_clis(tmp_path: Path, cli: Path) -> None:
    f = tmp_path / "f.geojson"
    f.write_text(json.dumps(local_field(SQ)))
    cases: List[Tuple[Dict[str, Any], List[str]]] = [
        ({"width": -1.0}, ["--width=-1"]),
        ({"width": 500.0}, ["--width", "500"]),
        ({"headland": 101}, ["--headland", "101"]),
        ({"speed": 0.0}, ["--speed", "0"]),
    ]
    for opts, args in cases:
        with pytest.raises(agriplan.InvalidOptionError) as ei:
            agriplan.plan(f, **opts)
        r = run_cli(cli, ["plan", str(f), "-o", str(tmp_path / "p.geojson"), *args])
        assert r.returncode == 2 and str(ei.value) in r.stderr, (str(ei.value), r.stderr)


def test_planning_error_on_a_limit(tmp_path: Path, cli: Path) -> None:
    with pytest.raises(agriplan.PlanningError, match="limit exceeded: .*max-vertices"):
        agriplan.plan(SMALL_FIELD, max_vertices=10)
    with pytest.raises(agriplan.PlanningError, match="max-rows"):
        agriplan.plan(SMALL_FIELD, max_rows=2)
    r = run_cli(cli, ["plan", str(SMALL_FIELD), "--max-vertices", "10", "-o", str(tmp_path / "p.geojson")])
    assert r.returncode == 2 and "limit exceeded" in r.stderr
    # The waypoint limit, as the CLI's --max-waypoints: the same message.
    with pytest.raises(agriplan.PlanningError, match="max-waypoints") as ei:
        agriplan.plan(SMALL_FIELD, max_waypoints=10)
    r = run_cli(cli, ["plan", str(SMALL_FIELD), "--max-waypoints", "10", "-o", str(tmp_path / "p.geojson")])
    assert r.returncode == 2 and str(ei.value) in r.stderr, (str(ei.value), r.stderr)
    assert agriplan.plan(SMALL_FIELD, max_waypoints=100_000).n_swaths > 0
    with pytest.raises(agriplan.InvalidOptionError, match="max-waypoints"):
        agriplan.plan(SMALL_FIELD, max_waypoints=-1)


def test_time_budget_stops_the_plan_as_the_cli_does(tmp_path: Path, cli: Path) -> None:
    big = Path(__file__).resolve().parents[3] / "fields" / "isoxml_net_edgecase_novosibirsk_662ha_ru.geojson"
    with pytest.raises(agriplan.PlanningError, match=r"^time budget of 0.001 s exceeded at stage "):
        agriplan.plan(big, time_budget_s=0.001)
    r = run_cli(cli, ["plan", str(big), "--time-budget-s", "0.001", "-o", str(tmp_path / "p.geojson")])
    assert r.returncode == 3 and "time budget of 0.001 s exceeded at stage " in r.stderr, r.stderr
    with pytest.raises(agriplan.InvalidOptionError, match="time-budget-s"):
        agriplan.plan(SMALL_FIELD, time_budget_s=0.0)
    # A budget the plan fits in changes no byte.
    roomy = agriplan.plan(SMALL_FIELD, time_budget_s=600.0).to_geojson()
    assert roomy == agriplan.plan(SMALL_FIELD).to_geojson()


def test_output_option_errors() -> None:
    p = agriplan.plan(local_field(SQ), origin=(5.0, 50.0))
    cases = [
        (lambda: p.mission("gpx"), "format"),  # type: ignore[arg-type]
        (lambda: p.mission(vehicle=1), "vehicle"),
        (lambda: p.mission(vehicle=-1), "vehicle"),
        (lambda: p.mission(altitude=0.0), "altitude"),
        (lambda: p.mission(sprayer="servo", pwm_on=1500, pwm_off=1500), "pwm-on"),
        (lambda: p.mission(sprayer="servo", pwm_on=70000), "pwm-on"),
        (lambda: p.mission(firmware="px4"), "autopilot"),
        (lambda: p.mission(end="crash"), "end"),  # type: ignore[arg-type]
        (lambda: p.mission(vehicle_type="plane"), "vehicle-type"),  # type: ignore[arg-type]
        (lambda: p.render("jpg"), "format"),  # type: ignore[call-overload]
        (lambda: p.render(width=10), "width"),
        (lambda: p.render(height=100_000), "height"),
        (lambda: p.render(width=-5), "width"),
    ]
    for f, name in cases:
        with pytest.raises(agriplan.InvalidOptionError, match=f"--{name}"):
            f()
    with pytest.raises(agriplan.AgriError):
        p.check(clearance=-1.0)


def test_type_errors_and_os_errors(tmp_path: Path) -> None:
    for bad in (42, None, 3.5, [1, 2], object()):
        with pytest.raises(TypeError):
            agriplan.plan(bad)
    with pytest.raises(TypeError):
        agriplan.plan(SMALL_FIELD, width="5")  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        agriplan.plan(SMALL_FIELD, div=2.5)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        agriplan.plan(SMALL_FIELD, colour="red")  # type: ignore[call-arg]
    with pytest.raises(FileNotFoundError):
        agriplan.plan(tmp_path / "missing.geojson")
    with pytest.raises(OSError):
        agriplan.plan(str(tmp_path))  # a directory
    for blank in ("", "  \n"):
        with pytest.raises(agriplan.InvalidFieldError, match="empty"):
            agriplan.plan(blank)
    binary = tmp_path / "field.geojson"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(agriplan.InvalidFieldError, match="UTF-8"):
        agriplan.plan(binary)
    with pytest.raises(agriplan.InvalidFieldError, match="UTF-8"):
        agriplan.plan(b"\xff{")


def test_corrupt_pickle_state_is_an_error() -> None:
    from agriplan._agriplan import _plan_from_state

    good = agriplan.plan(local_field(SQ)).__reduce__()[1][0]
    for bad in (b"", b"AGRIPLAN", good[:-1], good + b"x", b"X" + good[1:]):
        with pytest.raises(agriplan.InvalidFieldError, match="pickle"):
            _plan_from_state(bad)
