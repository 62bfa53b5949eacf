"""Rate control of a prescription plan in the missions (issue 23): the .plan and .waypoints
loaded with pymavlink, flown item by item, each spray piece held to the speed (rate_control
"speed") or the pump PWM (rate_control "pump") of its rate."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Callable, Dict, List, Tuple

import pytest

import agriplan
from conftest import local_field

os.environ.setdefault("MAVLINK20", "1")
mavwp = pytest.importorskip("pymavlink.mavwp")
mavutil = pytest.importorskip("pymavlink.mavutil")

ORIGIN = (16.0, 48.0)
MAV_CMD_DO_SET_ACTUATOR = 187
INT32_MAX = 2**31 - 1
WIDTH = 5.0
FIELD = local_field([[[0, 0], [120, 0], [120, 80], [0, 80], [0, 0]]])
# 20 L/ha west of x = 40, 40 L/ha to x = 80, 10 L/ha east of it.
ZONES = [("z0", 20.0, -10.0, 40.0), ("z1", 40.0, 40.0, 80.0), ("z2", 10.0, 80.0, 130.0)]
RX = {
    "type": "FeatureCollection",
    "features": [
        {"type": "Feature", "properties": {"name": n, "rate_l_ha": r},
         "geometry": {"type": "Polygon", "coordinates": [[[a, -10], [b, -10], [b, 90], [a, 90], [a, -10]]]}}
        for n, r, a, b in ZONES
    ],
}


def to_local(lat: float, lon: float) -> Tuple[float, float]:
    """Metres east and north of ORIGIN (equirectangular on WGS84: within a millimetre here)."""
    phi = math.radians(ORIGIN[1])
    m_lat = 111132.954 - 559.822 * math.cos(2 * phi) + 1.175 * math.cos(4 * phi)
    m_lon = 111412.84 * math.cos(phi) - 93.5 * math.cos(3 * phi)
    return (lon - ORIGIN[0]) * m_lon, (lat - ORIGIN[1]) * m_lat


def flow_l_min(rate: float, speed: float) -> float:
    return rate * 1e-4 * WIDTH * speed * 60.0


def qgc_items(text: str) -> List[Any]:
    """The .plan's items as pymavlink MISSION_ITEM_INT messages."""
    mav = mavutil.mavlink
    out = []
    for seq, it in enumerate(json.loads(text)["mission"]["items"]):
        p = [float("nan") if v is None else float(v) for v in it["params"]]
        # x/y are integers: an unset (NaN) param 5 or 6 travels as INT32_MAX (MAVLink's "not
        # used" for integer params).
        x, y = (INT32_MAX if math.isnan(v) else round(v * 1e7) for v in (p[4], p[5]))
        out.append(mav.MAVLink_mission_item_int_message(
            1, 1, seq, it["frame"], it["command"], 0, int(it["autoContinue"]),
            p[0], p[1], p[2], p[3], x, y, p[6], 0))
    return out


def wpl_items(path: Path) -> List[Any]:
    """The .waypoints' items as pymavlink loads them, home (item 0) left out."""
    loader = mavwp.MAVWPLoader()
    n = loader.load(str(path))
    return [loader.wp(i) for i in range(1, n)]


def latlon(m: Any) -> Tuple[float, float]:
    # MISSION_ITEM_INT carries 1e-7 degrees, MISSION_ITEM degrees.
    if isinstance(m.x, int):
        return m.x / 1e7, m.y / 1e7
    return m.x, m.y


def fly(items: List[Any], servo: int = 9, pwm_off: float = 1100.0) -> List[Dict[str, Any]]:
    """The legs between waypoints with the speed, nozzles and pump PWM in force on each."""
    mav = mavutil.mavlink
    speed, spray, pwm = float("nan"), False, None
    at = None
    legs: List[Dict[str, Any]] = []
    for m in items:
        if m.command == mav.MAV_CMD_NAV_WAYPOINT:
            here = to_local(*latlon(m))
            if at is not None:
                legs.append({"a": at, "b": here, "speed": speed, "spray": spray, "pwm": pwm})
            at = here
        elif m.command == mav.MAV_CMD_DO_CHANGE_SPEED:
            speed = m.param2
        elif m.command == mav.MAV_CMD_DO_SPRAYER:
            spray = m.param1 != 0
        elif m.command == mav.MAV_CMD_DO_SET_SERVO and int(m.param1) == servo:
            spray = m.param2 != pwm_off
            pwm = m.param2 if spray else None
        elif m.command == MAV_CMD_DO_SET_ACTUATOR:
            # PX4's generic actuator: the one param of 1 to 6 set, the others NaN (unchanged).
            unset = [INT32_MAX] if isinstance(m.x, int) else []
            values = [m.param1, m.param2, m.param3, m.param4, m.x, m.y]
            given = [v for v in values if not (v in unset or math.isnan(v))]
            assert len(given) == 1, values
            spray = given[0] > -1.0
            pwm = given[0] if spray else None
    return legs


def seg_dist(p: Tuple[float, float], a: Tuple[float, float], b: Tuple[float, float]) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    l2 = dx * dx + dy * dy
    t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)


def check_pieces(plan: agriplan.Plan, legs: List[Dict[str, Any]], key: str, want: Callable[[float], float]) -> int:
    """Every spray piece of the plan lies on a spraying leg whose `key` is want(rate)."""
    n = 0
    for f in json.loads(plan.to_geojson())["features"]:
        if f["properties"]["kind"] != "spray":
            continue
        rate = f["properties"]["rate_l_ha"]
        pts = f["geometry"]["coordinates"]
        for a, b in zip(pts, pts[1:]):
            if math.dist(a, b) < 0.5:
                continue
            mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
            leg = min(legs, key=lambda lg: seg_dist(mid, lg["a"], lg["b"]))
            assert seg_dist(mid, leg["a"], leg["b"]) < 0.05, f"no leg through the piece at {mid}"
            assert leg["spray"], f"the leg through {mid} does not spray"
            assert leg[key] == pytest.approx(want(rate), rel=1e-4), (mid, rate, leg)
            n += 1
    return n


def missions(plan: agriplan.Plan, tmp_path: Path, **opts: Any) -> List[Tuple[List[Any], List[Any]]]:
    """Each mission's .plan and .waypoints, written to files and loaded back."""
    out = []
    for (v, s, text), (_, _, wtext) in zip(plan.missions("qgc", **opts), plan.missions("wpl", **opts)):
        p, w = tmp_path / f"m{v}_{s}.plan", tmp_path / f"m{v}_{s}.waypoints"
        p.write_text(text)
        w.write_text(wtext)
        out.append((qgc_items(p.read_text()), wpl_items(w)))
    return out


def test_speed_control_missions_fly_each_piece_at_its_speed(tmp_path: Path) -> None:
    flow = 2.4  # L/min: 40 L/ha at 2 m/s over 5 m
    plan = agriplan.plan(FIELD, local=True, origin=ORIGIN, angle=90.0, prescription=RX, rate_control="speed",
                         flow_l_min=flow, min_speed=2.0, speed=5.0, rate_lead_m=2.0)
    warnings = plan.summary["warnings"]
    # 10 L/ha would need 8 m/s at that flow: flown at 5, over-dosed, the zone named.
    assert any('zone 2 ("z2")' in w and "over-dosed" in w for w in warnings), warnings

    def speed_of(rate: float) -> float:
        return min(5.0, max(2.0, flow / (rate * 1e-4 * WIDTH * 60.0)))

    for plan_items, wpl in missions(plan, tmp_path):
        for items in (plan_items, wpl):
            legs = fly(items)
            assert check_pieces(plan, legs, "speed", speed_of) > 40
            for lg in legs:
                if lg["spray"]:
                    assert 2.0 - 1e-9 <= lg["speed"] <= 5.0 + 1e-9


def test_pump_control_missions_set_each_pieces_pwm(tmp_path: Path) -> None:
    plan = agriplan.plan(FIELD, local=True, origin=ORIGIN, angle=90.0, prescription=RX, rate_control="pump",
                         pump_max_l_min=8.0, speed=5.0, rate_lead_m=3.0)

    def pwm_of(rate: float) -> float:
        return float(round(1100 + 800 * flow_l_min(rate, 5.0) / 8.0))

    assert pwm_of(40.0) == 1700.0
    for plan_items, wpl in missions(plan, tmp_path, sprayer="servo", servo_channel=9, pwm_on=1900, pwm_off=1100):
        for items in (plan_items, wpl):
            legs = fly(items)
            assert check_pieces(plan, legs, "pwm", pwm_of) > 40
            assert all(lg["speed"] == 5.0 for lg in legs if lg["spray"])
    # DO_SPRAYER cannot set a pump: refused, naming the option.
    with pytest.raises(agriplan.InvalidOptionError, match="sprayer= servo"):
        plan.mission("qgc")


def test_pump_control_missions_for_px4_set_each_pieces_actuator(tmp_path: Path) -> None:
    plan = agriplan.plan(FIELD, local=True, origin=ORIGIN, angle=90.0, prescription=RX, rate_control="pump",
                         pump_max_l_min=8.0, speed=5.0, rate_lead_m=3.0)

    def value_of(rate: float) -> float:
        return round(-1.0 + 2.0 * flow_l_min(rate, 5.0) / 8.0, 4)

    assert value_of(40.0) == 0.5
    opts: Dict[str, Any] = {"sprayer": "actuator", "actuator": 3, "autopilot": "px4"}
    for plan_items, wpl in missions(plan, tmp_path, **opts):
        for items in (plan_items, wpl):
            assert any(m.command == MAV_CMD_DO_SET_ACTUATOR for m in items)
            legs = fly(items)
            assert check_pieces(plan, legs, "pwm", value_of) > 40
    # The actuator's value is param 3; ArduPilot refuses the command.
    with pytest.raises(agriplan.InvalidOptionError, match="DO_SET_ACTUATOR"):
        plan.mission("qgc", sprayer="actuator", autopilot="ardupilot")
    with pytest.raises(agriplan.InvalidOptionError, match="actuator="):
        plan.mission("qgc", sprayer="actuator", actuator=5, autopilot="px4")


def test_rates_out_of_reach_are_refused_naming_the_zone() -> None:
    with pytest.raises(agriplan.InvalidOptionError, match=r'zone 1 \("z1"\).*under-dosed'):
        agriplan.plan(FIELD, local=True, prescription=RX, rate_control="pump", pump_max_l_min=5.0)
    with pytest.raises(agriplan.InvalidOptionError, match="rate_control="):
        agriplan.plan(FIELD, local=True, rate_control="speed")
