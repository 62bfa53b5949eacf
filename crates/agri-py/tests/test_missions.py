"""Mission files load in independent loaders and fit the autopilot, on every public field.

Every field in fields/ is planned with `agri-cli plan --mission` (QGroundControl .plan) in three
modes (default options; sorties with a 20 l tank at 20 l/ha and 12 min endurance; three
aircraft), exported again as MAVLink WPL, and every file is loaded:

- WPL with pymavlink's `mavwp.MAVWPLoader`;
- .plan JSON parsed and each mission item and fence vertex rebuilt as pymavlink's
  `MAVLink_mission_item_int_message` and packed (the bytes an upload sends);
- .plan with MAVSDK's `MissionRaw.import_qgroundcontrol_mission`. MAVSDK 4's native binding
  builds plugins on a `System`, which exists only once a vehicle's heartbeat arrives; the import
  itself only parses the file (nothing is sent). A pymavlink heartbeat over UDP loopback stands in
  for the vehicle.

Then `agri-cli check FIELD --mission FILES --json` rebuilds coverage from the files alone: within
0.05 points of the plan's, no obstacle crossed, fences within ArduPilot's budget (255 vertices a
polygon, 69 fence points), every waypoint and home inside the inclusion fence by its margin, no
leg in an exclusion, and every file within ArduPilot's 717 mission items (the budget `plan
--mission` cuts to by default).
The sortie and fleet modes of the fields over 60 ha run only with AGRI_MISSIONS_FULL=1 (run time).
"""

from __future__ import annotations

import json
import os
import socket
import threading
import time
from pathlib import Path
from typing import Any, Dict, Iterator, List, Tuple

import pytest

from conftest import FIELDS, run_cli

# MAVLink 2 messages (MISSION_ITEM_INT's mission_type is a MAVLink 2 extension).
os.environ.setdefault("MAVLINK20", "1")
mavwp = pytest.importorskip("pymavlink.mavwp")
mavutil = pytest.importorskip("pymavlink.mavutil")
mavsdk = pytest.importorskip("mavsdk")

WIDTH = 5.0
MODES: Dict[str, List[str]] = {
    "default": [],
    "sorties": ["--tank-l", "20", "--rate-l-ha", "20", "--endurance-min", "12"],
    "fleet3": ["--vehicles", "3"],
}
# ArduPilot's fence budget as agri-cli's fence builder and checker count it.
# ArduPilot Copter's mission items (agri_core::mission::autopilot), the default budget.
ARDUPILOT_ITEMS = 717
PER_POLYGON = 255
FENCE_POINTS = 69
COVERAGE_TOL = 0.05
FIELD_FILES = sorted(p for p in FIELDS.glob("*.geojson"))
# The sortie and fleet modes of the six fields over 60 ha take most of the run time (about two
# thirds with the debug CLI); they run with AGRI_MISSIONS_FULL=1. Default mode runs on every field.
BIG_HA = 60.0
AREA_HA = {f["name"]: f["area_ha"] for f in json.loads((FIELDS / "index.json").read_text())}
FULL = bool(os.environ.get("AGRI_MISSIONS_FULL"))
CASES = [
    (f, m)
    for f in FIELD_FILES
    for m in sorted(MODES)
    if m == "default" or FULL or AREA_HA.get(f.stem, 0.0) <= BIG_HA
]
# MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION / _EXCLUSION, MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION.
FENCE_INCL, FENCE_EXCL, FENCE_CIRCLE_EXCL = 5001, 5002, 5004
MISSION_TYPE_FENCE = 1


class FakeVehicle:
    """Heartbeats of an ArduCopter on UDP loopback, so that MAVSDK discovers a System."""

    def __init__(self) -> None:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.bind(("127.0.0.1", 0))
            self.port = s.getsockname()[1]
        self._stop = threading.Event()
        self._conn: Any = None

    def start(self) -> None:
        self._conn = mavutil.mavlink_connection(f"udpout:127.0.0.1:{self.port}", source_system=1, source_component=1)
        threading.Thread(target=self._beat, daemon=True).start()

    def _beat(self) -> None:
        while not self._stop.is_set():
            self._conn.mav.heartbeat_send(
                mavutil.mavlink.MAV_TYPE_QUADROTOR, mavutil.mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA, 0, 0, 0
            )
            time.sleep(0.2)

    def stop(self) -> None:
        self._stop.set()


@pytest.fixture(scope="module")
def mission_raw() -> Iterator[Any]:
    from mavsdk.plugins.mission_raw.mission_raw import MissionRaw

    vehicle = FakeVehicle()
    m = mavsdk.Mavsdk(mavsdk.Configuration.create_with_component_type(mavsdk.ComponentType.GROUND_STATION))
    m.add_any_connection(f"udpin://127.0.0.1:{vehicle.port}")
    vehicle.start()
    systems: List[Any] = []
    for _ in range(100):
        systems = m.get_systems()
        if systems:
            break
        time.sleep(0.1)
    assert systems, "MAVSDK saw no heartbeat"
    yield MissionRaw(systems[0])
    vehicle.stop()


def qgc_messages(plan: Dict[str, Any]) -> Tuple[List[Any], List[Any]]:
    """The .plan's mission items and fence items as MISSION_ITEM_INT messages."""
    mav = mavutil.mavlink
    items: List[Any] = []
    for seq, it in enumerate(plan["mission"]["items"]):
        assert it["type"] == "SimpleItem"
        p = [float("nan") if v is None else float(v) for v in it["params"]]
        items.append(
            mav.MAVLink_mission_item_int_message(
                1, 1, seq, it["frame"], it["command"], 0, int(it["autoContinue"]),
                p[0], p[1], p[2], p[3], round(p[4] * 1e7), round(p[5] * 1e7), p[6], 0,
            )
        )
    fence: List[Any] = []
    gf = plan["geoFence"]
    for poly in gf["polygons"]:
        cmd = FENCE_INCL if poly["inclusion"] else FENCE_EXCL
        for lat, lon in poly["polygon"]:
            fence.append(mav.MAVLink_mission_item_int_message(
                1, 1, len(fence), 0, cmd, 0, 1, len(poly["polygon"]), 0, 0, 0,
                round(lat * 1e7), round(lon * 1e7), 0, MISSION_TYPE_FENCE))
    for c in gf["circles"]:
        lat, lon = c["circle"]["center"]
        fence.append(mav.MAVLink_mission_item_int_message(
            1, 1, len(fence), 0, FENCE_CIRCLE_EXCL, 0, 1, c["circle"]["radius"], 0, 0, 0,
            round(lat * 1e7), round(lon * 1e7), 0, MISSION_TYPE_FENCE))
    packer = mav.MAVLink(None, srcSystem=255, srcComponent=190)
    for m in items + fence:
        assert len(m.pack(packer)) > 0
    return items, fence


def plan_field(cli: Path, field: Path, mode: str, out: Path) -> Tuple[Dict[str, Any], List[Path], List[Path]]:
    plan_file = out / "plan.geojson"
    args = ["plan", str(field), "--width", str(WIDTH), *MODES[mode], "-o", str(plan_file),
            "--mission", str(out / "m.plan"), "--json"]
    r = run_cli(cli, args)
    if r.returncode == 3 and "--refill edge" in r.stderr:
        # A field out of reach from one refill point on one tank (exit 3, a valid field that
        # cannot be planned so): refilled along its edge instead, as the message advises.
        r = run_cli(cli, [*args, "--refill", "edge"])
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    plans = sorted(out.glob("m*.plan"))
    r = run_cli(cli, ["export", str(plan_file), "--field", str(field), "-o", str(out / "m.waypoints")])
    assert r.returncode == 0, r.stderr
    wpls = sorted(out.glob("m*.waypoints"))
    assert plans and len(plans) == len(wpls)
    return summary, plans, wpls


@pytest.mark.parametrize("field,mode", CASES, ids=[f"{f.stem}-{m}" for f, m in CASES])
def test_missions_load_fit_and_cover(cli: Path, mission_raw: Any, tmp_path: Path, field: Path, mode: str) -> None:
    summary, plans, wpls = plan_field(cli, field, mode, tmp_path)
    for w in wpls:
        loader = mavwp.MAVWPLoader()
        n = loader.load(str(w))
        lines = [ln for ln in w.read_text().splitlines()[1:] if ln.strip()]
        assert n == len(lines), f"{w.name}: pymavlink loaded {n} of {len(lines)} lines"
        assert loader.wp(0).command == mavutil.mavlink.MAV_CMD_NAV_WAYPOINT
    for p in plans:
        doc = json.loads(p.read_text())
        items, fence = qgc_messages(doc)
        imported = mission_raw.import_qgroundcontrol_mission(str(p))
        # MAVSDK puts the planned home in front of an ArduPilot mission (as ArduPilot stores it).
        assert len(imported.mission_items) in (len(items), len(items) + 1), p.name
        assert len(imported.geofence_items) == len(fence), p.name
        polys = doc["geoFence"]["polygons"]
        assert sum(pl["inclusion"] for pl in polys) == 1, f"{p.name}: one inclusion polygon"
        assert all(len(pl["polygon"]) <= PER_POLYGON for pl in polys)
    args = ["check", str(field), "--mission", *map(str, plans), "--width", str(WIDTH), "--json"]
    args += ["--max-items", str(ARDUPILOT_ITEMS)]
    r = run_cli(cli, args)
    rep = json.loads(r.stdout)
    assert r.returncode == 0 and not rep["errors"], rep["errors"]
    assert rep["obstacle_crossings"] == 0
    assert abs(rep["coverage_pct"] - summary["coverage_pct"]) <= COVERAGE_TOL, (rep["coverage_pct"], summary["coverage_pct"])
    for f in rep["files"]:
        assert f["fence_points"] <= FENCE_POINTS and max(f["fence_polygon_vertices"]) <= PER_POLYGON
        assert f["points_outside_fence"] == 0 and f["points_within_margin"] == 0 and f["legs_in_exclusion"] == 0
    # The WPL files (no fence) rebuild the same coverage.
    r = run_cli(cli, ["check", str(field), "--mission", *map(str, wpls), "--width", str(WIDTH), "--json"])
    wrep = json.loads(r.stdout)
    assert r.returncode == 0, wrep["errors"]
    # WPL writes lat/lon to 1e-8 degrees (about a millimetre), the .plan full doubles.
    assert abs(wrep["coverage_pct"] - rep["coverage_pct"]) < 1e-4
    if os.environ.get("AGRI_MISSION_REPORT"):
        with open(os.environ["AGRI_MISSION_REPORT"], "a") as fh:
            fh.write(json.dumps({"field": field.stem, "mode": mode, "plan_coverage": summary["coverage_pct"],
                                 "mission_coverage": rep["coverage_pct"],
                                 "items": [f["items"] for f in rep["files"]],
                                 "fence_vertices": [f["fence_polygon_vertices"] for f in rep["files"]],
                                 "fence_points": [f["fence_points"] for f in rep["files"]]}) + "\n")
