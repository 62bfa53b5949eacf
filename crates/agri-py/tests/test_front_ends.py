"""The three front ends give the same plan bytes: Python (`agriplan.plan`), C (`agri_plan` of
`libagri_capi.so`, called through ctypes) and the CLI (`agri-cli plan -o`), for options typed
out and for an aircraft profile (`aircraft=`, `"aircraft"`, `--aircraft`), where the options
given win over the profile's."""

from __future__ import annotations

import ctypes
import json
import os
from pathlib import Path
from typing import Any, Dict, List, Tuple

import agriplan
import pytest

from conftest import FIELDS, REPO, run_cli


def capi_path() -> Path:
    """libagri_capi.so: $AGRI_CAPI_LIB (set by scripts/test-python.sh), else target/debug."""
    env = os.environ.get("AGRI_CAPI_LIB")
    return Path(env) if env else REPO / "target" / "debug" / "libagri_capi.so"


@pytest.fixture(scope="module")
def capi() -> ctypes.CDLL:
    path = capi_path()
    if not path.is_file():
        if os.environ.get("AGRI_CAPI_LIB"):
            pytest.fail(f"AGRI_CAPI_LIB={path} does not exist")
        pytest.skip("libagri_capi.so is not built (cargo build -p agri-capi, or set AGRI_CAPI_LIB)")
    lib = ctypes.CDLL(str(path))
    lib.agri_plan.argtypes = [
        ctypes.c_char_p,
        ctypes.c_char_p,
        ctypes.POINTER(ctypes.c_void_p),
        ctypes.POINTER(ctypes.c_void_p),
    ]
    lib.agri_plan.restype = ctypes.c_int
    lib.agri_free.argtypes = [ctypes.c_void_p]
    lib.agri_free.restype = None
    return lib


def c_plan(lib: ctypes.CDLL, field: str, options: Dict[str, Any]) -> Tuple[int, str]:
    """(exit code, plan GeoJSON or the error message) of `agri_plan`."""
    out, err = ctypes.c_void_p(), ctypes.c_void_p()
    code = lib.agri_plan(field.encode(), json.dumps(options).encode(), ctypes.byref(out), ctypes.byref(err))
    ptr = out if code == 0 else err
    text = ctypes.string_at(ptr.value).decode() if ptr.value else ""
    lib.agri_free(out)
    lib.agri_free(err)
    return code, text


def cli_plan(cli: Path, field: Path, args: List[str], tmp_path: Path) -> str:
    out = tmp_path / "cli.geojson"
    r = run_cli(cli, ["plan", str(field), "-o", str(out), *args])
    assert r.returncode == 0, r.stderr
    return out.read_text()


CASES: List[Tuple[str, Dict[str, Any], List[str]]] = [
    ("fiboa_at_withhole_4p0ha", {"width": 6.0, "headland": 2}, ["--width", "6", "--headland", "2"]),
    ("fiboa_de_sh_maxholes_0p9ha", {"width": 4.0, "vehicles": 2}, ["--width", "4", "--vehicles", "2"]),
    (
        "fiboa_at_withhole_4p0ha",
        {"tank_l": 10.0, "refill": "edge", "autopilot": "ardupilot"},
        ["--tank-l", "10", "--refill", "edge", "--autopilot", "ardupilot"],
    ),
]


@pytest.mark.parametrize("name,options,flags", CASES)
def test_python_c_and_the_cli_give_the_same_plan_bytes(
    capi: ctypes.CDLL, cli: Path, tmp_path: Path, name: str, options: Dict[str, Any], flags: List[str]
) -> None:
    field = FIELDS / f"{name}.geojson"
    py = agriplan.plan(field, **options).to_geojson()
    code, c = c_plan(capi, field.read_text(), options)
    assert code == 0, c
    assert c == py, f"{name} {options}: C and Python differ"
    assert cli_plan(cli, field, flags, tmp_path) == py, f"{name} {flags}: the CLI and Python differ"


def test_an_aircraft_profile_plans_the_same_in_every_front_end(capi: ctypes.CDLL, cli: Path, tmp_path: Path) -> None:
    field = FIELDS / "fiboa_at_withhole_4p0ha.geojson"
    typed = agriplan.aircraft_options("large-multirotor", of=agriplan.plan)
    assert typed["width"] == 11.0 and typed["tank_l"] == 40.0 and typed["autopilot"] == "ardupilot"
    assert "altitude" not in typed, "a mission option is not plan()'s"
    by_profile = agriplan.plan(field, aircraft="large-multirotor")
    assert by_profile == agriplan.plan(field, **typed), "the profile plans differently from its options typed out"
    assert by_profile.width_m == 11.0 and by_profile.sorties is not None and len(by_profile.sorties) > 1
    code, c = c_plan(capi, field.read_text(), {"aircraft": "large-multirotor"})
    assert code == 0, c
    assert c == by_profile.to_geojson(), "C's profile plan differs from Python's"
    assert cli_plan(cli, field, ["--aircraft", "large-multirotor"], tmp_path) == c

    # A keyword given wins over the profile's, in every front end.
    wide = agriplan.plan(field, aircraft="large-multirotor", width=9.0)
    assert wide.width_m == 9.0 and wide == agriplan.plan(field, **{**typed, "width": 9.0})
    code, c9 = c_plan(capi, field.read_text(), {"aircraft": "large-multirotor", "width": 9.0})
    assert code == 0 and c9 == wide.to_geojson()
    assert cli_plan(cli, field, ["--aircraft", "large-multirotor", "--width", "9"], tmp_path) == c9


def test_a_profile_file_and_its_mission_options(tmp_path: Path) -> None:
    own = tmp_path / "own.toml"
    own.write_text("width = 7\nspeed = 4.5\naltitude = 6.5\nvehicle_type = \"hexa\"\n")
    field = FIELDS / "fiboa_nl_near_0p2ha.geojson"
    p = agriplan.plan(field, aircraft=own)
    assert p == agriplan.plan(field, width=7.0, speed=4.5)
    m = agriplan.aircraft_options(own, of=agriplan.Plan.mission)
    assert m == {"altitude": 6.5, "vehicle_type": "hexa"}
    doc = json.loads(p.mission(**m))
    assert doc["mission"]["vehicleType"] == 13, "hexa"
    alts = {i["params"][6] for i in doc["mission"]["items"] if i.get("command") == 16}
    assert alts == {6.5}


def test_broken_profiles_name_the_key_and_the_file(capi: ctypes.CDLL, tmp_path: Path) -> None:
    bad = tmp_path / "broken.toml"
    bad.write_text('wdth = 5\n')
    with pytest.raises(agriplan.InvalidOptionError, match=r"broken\.toml.*key wdth"):
        agriplan.plan(FIELDS / "fiboa_nl_near_0p2ha.geojson", aircraft=bad)
    code, e = c_plan(capi, (FIELDS / "fiboa_nl_near_0p2ha.geojson").read_text(), {"aircraft": str(bad)})
    assert code == 2 and "broken.toml" in e and "key wdth" in e, e
    with pytest.raises(agriplan.InvalidOptionError, match="no such profile"):
        agriplan.aircraft_options("zeppelin")
    with pytest.raises(TypeError, match="aircraft="):
        agriplan.plan(FIELDS / "fiboa_nl_near_0p2ha.geojson", aircraft=5)  # type: ignore[arg-type]
