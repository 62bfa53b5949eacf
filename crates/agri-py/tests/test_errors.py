"""Every documented error: its class, the core's message, and the CLI's verdict on the same input."""

from __future__ import annotations

import functools
import json
import pickle
from pathlib import Path
from typing import Any, Dict, List, Tuple

import pytest

import agriplan
from conftest import SMALL_FIELD, cli_spelling, local_field, run_cli, square


def test_hierarchy() -> None:
    classes: Tuple[type, ...] = (
        agriplan.InvalidFieldError,
        agriplan.InvalidOptionError,
        agriplan.PlanningError,
        agriplan.InvalidFieldTypeError,
        agriplan.InvalidOptionTypeError,
    )
    for cls in classes:
        assert issubclass(cls, agriplan.AgriError) and issubclass(cls, ValueError)
        assert cls.__module__ == "agriplan"
        e = cls("invalid field: x at y")
        again = pickle.loads(pickle.dumps(e))
        assert type(again) is cls and str(again) == "invalid field: x at y"
    assert issubclass(agriplan.AgriError, Exception)
    assert not issubclass(agriplan.InvalidFieldError, agriplan.PlanningError)
    # A wrong type is a TypeError too, and still the error of its kind.
    assert issubclass(agriplan.InvalidFieldTypeError, agriplan.InvalidFieldError)
    assert issubclass(agriplan.InvalidOptionTypeError, agriplan.InvalidOptionError)
    for cls in (agriplan.InvalidFieldTypeError, agriplan.InvalidOptionTypeError):
        assert issubclass(cls, TypeError)
    for base in (agriplan.AgriError, agriplan.InvalidFieldError, agriplan.InvalidOptionError, agriplan.PlanningError):
        assert not issubclass(base, TypeError)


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
    # The CLI refuses the same input with exit code 2 and the same message, in its spelling.
    f = tmp_path / "f.geojson"
    f.write_text(agriplan.field_geojson(field))
    r = run_cli(cli, ["plan", str(f), "-o", str(tmp_path / "p.geojson")])
    assert r.returncode == 2, r.stderr
    assert cli_spelling(msg) in r.stderr, (msg, r.stderr)


OPTION_CASES: List[Tuple[Dict[str, Any], str]] = [
    ({"width": 0.0}, "width"),
    ({"width": float("nan")}, "width"),
    ({"width": 500.0}, "width"),  # wider than the field allows
    ({"speed": -1.0}, "speed"),
    ({"transit_speed": 0.0}, "transit_speed"),
    ({"accel": 0.0}, "accel"),
    ({"turn_radius": -2.0}, "turn_radius"),
    ({"clearance": float("inf")}, "clearance"),
    ({"angle": float("nan")}, "angle"),
    ({"headland": 101}, "headland"),
    ({"headland": -1}, "headland"),
    ({"algo": "spiral"}, "algo"),
    ({"direction_cost": "length"}, "direction_cost"),
    ({"div": 0, "algo": "grid"}, "div"),
    ({"vehicles": 0}, "vehicles"),
    ({"vehicles": 65}, "vehicles"),
    ({"vehicles": 2, "separation": float("nan")}, "separation"),
    ({"vehicles": 2, "separation": -1.0}, "separation"),
    ({"vehicles": 3, "homes": [(0.0, 0.0), (10.0, 0.0)]}, "homes"),
    ({"vehicles": 2, "homes": [(0.0, 0.0), (10.0,)]}, "homes"),
    ({"home": (1.0, 2.0, 3.0)}, "home"),
    ({"home": (float("nan"), 0.0)}, "home"),
    ({"origin": "here"}, "origin"),
]


@pytest.mark.parametrize("opts,name", OPTION_CASES)
def test_invalid_option(opts: Dict[str, Any], name: str) -> None:
    with pytest.raises(agriplan.InvalidOptionError) as ei:
        agriplan.plan(local_field(SQ), **opts)
    # The message names the keyword as it is passed, never the CLI's flag.
    assert str(ei.value).startswith(f"invalid option {name}=: "), str(ei.value)
    assert "--" not in str(ei.value), str(ei.value)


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
        assert r.returncode == 2 and cli_spelling(str(ei.value)) in r.stderr, (str(ei.value), r.stderr)


def test_planning_error_on_a_limit(tmp_path: Path, cli: Path) -> None:
    with pytest.raises(agriplan.PlanningError, match=r"limit exceeded: .*\(raise it with max_vertices=\)"):
        agriplan.plan(SMALL_FIELD, max_vertices=10)
    with pytest.raises(agriplan.PlanningError, match="max_rows="):
        agriplan.plan(SMALL_FIELD, max_rows=2)
    r = run_cli(cli, ["plan", str(SMALL_FIELD), "--max-vertices", "10", "-o", str(tmp_path / "p.geojson")])
    assert r.returncode == 2 and "limit exceeded" in r.stderr
    # The waypoint limit, as the CLI's --max-waypoints: the same message, in Python's words.
    with pytest.raises(agriplan.PlanningError, match="max_waypoints=") as ei:
        agriplan.plan(SMALL_FIELD, max_waypoints=10)
    r = run_cli(cli, ["plan", str(SMALL_FIELD), "--max-waypoints", "10", "-o", str(tmp_path / "p.geojson")])
    assert r.returncode == 2 and cli_spelling(str(ei.value)) in r.stderr, (str(ei.value), r.stderr)
    assert agriplan.plan(SMALL_FIELD, max_waypoints=100_000).n_swaths > 0
    with pytest.raises(agriplan.InvalidOptionError, match="max_waypoints="):
        agriplan.plan(SMALL_FIELD, max_waypoints=-1)


def test_time_budget_stops_the_plan_as_the_cli_does(tmp_path: Path, cli: Path) -> None:
    big = Path(__file__).resolve().parents[3] / "fields" / "isoxml_net_edgecase_novosibirsk_662ha_ru.geojson"
    with pytest.raises(agriplan.PlanningError, match=r"^time budget of 0.001 s exceeded at stage "):
        agriplan.plan(big, time_budget_s=0.001)
    r = run_cli(cli, ["plan", str(big), "--time-budget-s", "0.001", "-o", str(tmp_path / "p.geojson")])
    assert r.returncode == 3 and "time budget of 0.001 s exceeded at stage " in r.stderr, r.stderr
    with pytest.raises(agriplan.InvalidOptionError, match="time_budget_s="):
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
        (lambda: p.mission(sprayer="servo", pwm_on=1500, pwm_off=1500), "pwm_on"),
        (lambda: p.mission(sprayer="servo", pwm_on=70000), "pwm_on"),
        (lambda: p.mission(firmware="px4"), "autopilot"),
        (lambda: p.mission(end="crash"), "end"),  # type: ignore[arg-type]
        (lambda: p.mission(vehicle_type="plane"), "vehicle_type"),  # type: ignore[arg-type]
        (lambda: p.render("jpg"), "format"),  # type: ignore[call-overload]
        (lambda: p.render(width=10), "width"),
        (lambda: p.render(height=100_000), "height"),
        (lambda: p.render(width=-5), "width"),
    ]
    for f, name in cases:
        with pytest.raises(agriplan.InvalidOptionError, match=f"invalid option {name}=: "):
            f()
    with pytest.raises(agriplan.AgriError):
        p.check(clearance=-1.0)


def test_type_errors_and_os_errors(tmp_path: Path) -> None:
    for bad in (42, None, 3.5, [1, 2], object()):
        with pytest.raises(agriplan.InvalidFieldTypeError, match=f"got {type(bad).__name__} at field"):
            agriplan.plan(bad)  # type: ignore[arg-type]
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


#: (function, keywords, the keyword named, what the message says was given): a value of the
#: wrong type, in plan() and in the Plan's methods.
WRONG_TYPES: List[Tuple[str, Dict[str, Any], str, str]] = [
    ("plan", {"width": "5"}, "width", "must be a number, not str ('5')"),
    ("plan", {"width": True}, "width", "must be a number, not bool (True)"),
    ("plan", {"div": 2.5}, "div", "must be an integer, not float (2.5)"),
    ("plan", {"vehicles": False}, "vehicles", "not bool (False)"),
    ("plan", {"angle": [90]}, "angle", "not list ([90])"),
    ("plan", {"algo": 5}, "algo", "must be a str, not int (5)"),
    ("plan", {"home": "here"}, "home", "expected two numbers"),
    ("plan", {"home": (True, 50.0)}, "home", "expected two numbers"),
    ("plan", {"homes": 5, "vehicles": 2}, "homes", "expected a sequence of points"),
    ("plan", {"homes": [(8.35, 54.92), "x"], "vehicles": 2}, "homes", "homes[1]: expected two numbers"),
    ("plan", {"prescription": 3}, "prescription", "not int"),
    ("plan", {"aircraft": 5}, "aircraft", "not int (5)"),
    ("mission", {"altitude": True}, "altitude", "must be a number, not bool (True)"),
    ("mission", {"vehicle": 0.0}, "vehicle", "must be an integer, not float (0.0)"),
    ("missions", {"pwm_on": "1900", "sprayer": "servo"}, "pwm_on", "must be an integer, not str"),
    ("render", {"width": True}, "width", "must be an integer, not bool (True)"),
    ("check", {"clearance": "1"}, "clearance", "must be a number, not str ('1')"),
    ("check", {"separation": True}, "separation", "must be a number, not bool (True)"),
]


@pytest.fixture(scope="module")
def small_plan() -> agriplan.Plan:
    return agriplan.plan(SMALL_FIELD)


@pytest.mark.parametrize("function,kwargs,keyword,words", WRONG_TYPES, ids=[f"{f}-{k}" for f, _, k, _ in WRONG_TYPES])
def test_a_wrong_type_is_a_type_error_and_an_option_error(
    small_plan: agriplan.Plan, function: str, kwargs: Dict[str, Any], keyword: str, words: str
) -> None:
    # Issue 25: `width=True` planned at 1 m, and a str where a number is meant raised a bare
    # TypeError that `except ValueError` code missed.
    call = functools.partial(agriplan.plan, SMALL_FIELD) if function == "plan" else getattr(small_plan, function)
    with pytest.raises(agriplan.InvalidOptionTypeError) as ei:
        call(**kwargs)
    e = ei.value
    assert isinstance(e, TypeError) and isinstance(e, ValueError) and isinstance(e, agriplan.InvalidOptionError)
    assert str(e).startswith(f"invalid option {keyword}=: "), str(e)
    assert words in str(e), str(e)


def test_numbers_of_every_kind_are_numbers_but_numpy_bools_are_not() -> None:
    import numpy as np

    p = agriplan.plan(SMALL_FIELD, width=np.float32(5.0), vehicles=np.int64(1), headland=np.int8(1))  # type: ignore[arg-type]
    assert p == agriplan.plan(SMALL_FIELD, width=5, vehicles=1, headland=1)
    with pytest.raises(agriplan.InvalidOptionTypeError, match="not bool"):
        agriplan.plan(SMALL_FIELD, width=np.bool_(True))  # type: ignore[arg-type]
    with pytest.raises(agriplan.InvalidOptionError, match=r"invalid option vehicles=: \d+ is out of range"):
        agriplan.plan(SMALL_FIELD, vehicles=2**70)


def test_corrupt_pickle_state_is_an_error() -> None:
    from agriplan._agriplan import _plan_from_state

    good = agriplan.plan(local_field(SQ)).__reduce__()[1][0]
    for bad in (b"", b"AGRIPLAN", good[:-1], good + b"x", b"X" + good[1:]):
        with pytest.raises(agriplan.InvalidFieldError, match="pickle"):
            _plan_from_state(bad)
