"""agriplan: coverage path planning for agricultural spraying drones.

>>> import agriplan
>>> p = agriplan.plan("fields/fiboa_nl_near_0p2ha.geojson", width=5.0)   # doctest: +SKIP
>>> p.coverage_pct, p.est_time_s                                          # doctest: +SKIP

`plan()` plans a field (GeoJSON text or dict, a path, a shapely Polygon/MultiPolygon, or any
object with ``__geo_interface__``) and returns a `Plan`: the summary as attributes,
``to_geojson()``, ``__geo_interface__``, ``waypoints`` (a numpy array of lon, lat, t_s, spray, vehicle, sortie),
``check()``, ``mission()``, ``missions()`` and ``render()``. Errors are `AgriError` and its subclasses
`InvalidFieldError`, `InvalidOptionError` and `PlanningError`, with the core's message. The GIL is
released while planning, so a thread pool plans many fields at once.
"""

from __future__ import annotations

# Any and Sequence are spelt with their module: stubtest on Python 3.9 checks names imported
# into a module as if they were the module's own.
import functools
import inspect
import os
import typing
from typing import Literal, Optional, Union

from ._agriplan import (
    _aircraft,
    _read_prescription,
    AgriError,
    InvalidFieldError,
    InvalidOptionError,
    Plan,
    PlanningError,
    __version__,
    plan_geojson,
)
from ._field import FieldLike, field_geojson, pair
from ._many import plan_many

__all__ = [
    "AgriError",
    "FieldLike",
    "InvalidFieldError",
    "InvalidOptionError",
    "Plan",
    "PlanningError",
    "__version__",
    "aircraft_options",
    "field_geojson",
    "plan",
    "plan_many",
    "read_prescription",
]

#: The keywords of `plan()` that take a number: a bool there is a mistake (True is not 1 m).
_NUMBERS = (
    "width", "vehicles", "speed", "transit_speed", "accel", "turn_radius", "clearance", "angle", "div",
    "headland", "max_vertices", "max_rows", "separation", "tank_l", "rate_l_ha", "endurance_min", "reserve",
    "refill_s", "crew_speed", "max_waypoints", "max_items", "fence_max_vertices", "path_tolerance", "time_budget_s",
    "max_ground_distance_m",
    "wind_from", "wind_mps", "max_wind_mps", "crosswind_tolerance", "buffer_m", "drift_m_per_mps",
    "rate_min_piece_m",
)


def _prescription_text(rx: typing.Any) -> Optional[str]:
    """The prescription as GeoJSON text: text as it is, a dict or a ``__geo_interface__`` as JSON,
    a path (`os.PathLike`, or a string that is not JSON) read and converted as `read_prescription`
    reads it (GeoJSON, a Shapefile, an ISOXML task)."""
    import json

    if rx is None:
        return None
    if isinstance(rx, os.PathLike) or (isinstance(rx, str) and not rx.lstrip().startswith(("{", "["))):
        return _read_prescription(path=os.fspath(rx))
    if isinstance(rx, str):
        return rx
    if isinstance(rx, dict):
        return json.dumps(rx)
    if hasattr(rx, "__geo_interface__"):
        return json.dumps(rx.__geo_interface__)
    raise TypeError(f"prescription= must be GeoJSON text or a dict, a path, or a GeoDataFrame, not {type(rx).__name__}")


def read_prescription(
    source: typing.Any,
    *,
    rate_attribute: Optional[str] = None,
    product_density_kg_l: Optional[float] = None,
    task: Optional[str] = None,
    partfield: Optional[str] = None,
    local: bool = False,
) -> dict[str, typing.Any]:
    """A prescription map as the GeoJSON dict ``plan(prescription=)`` takes, read as
    ``agri-cli plan --prescription`` reads it: `source` is a path (GeoJSON, a Shapefile with its
    .dbf, an ISOXML TASKDATA.XML, its folder or zip; the format from the content), GeoJSON text,
    a dict, or a GeoDataFrame (any ``__geo_interface__``).

    `rate_attribute` names the attribute with the rate in litres per hectare (default
    ``rate_l_ha``); `product_density_kg_l` converts an ISOXML mass per area (kg/ha) to L/ha;
    `task` chooses the ISOXML task, else the one on `partfield`; `local`: a Shapefile without
    .prj is in the field's local metres. A bad prescription raises `InvalidOptionError` naming
    the zone.

    >>> rx = read_prescription({"type": "FeatureCollection", "features": [{"type": "Feature",
    ...     "properties": {"rate": 40}, "geometry": {"type": "Polygon",
    ...     "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]}}]}, rate_attribute="rate")
    >>> rx["features"][0]["properties"]["rate_l_ha"]
    40
    """
    import json

    path: Optional[str] = None
    given: Optional[str] = None
    if isinstance(source, os.PathLike) or (isinstance(source, str) and not source.lstrip().startswith(("{", "["))):
        path = os.fspath(source)
    else:
        given = _prescription_text(source)
    text = _read_prescription(
        path=path,
        text=given,
        rate_attribute=rate_attribute,
        product_density_kg_l=product_density_kg_l,
        task=task,
        partfield=partfield,
        local=local,
    )
    out: dict[str, typing.Any] = json.loads(text)
    return out


def aircraft_options(
    name: Union[str, "os.PathLike[str]"], of: Optional[typing.Callable[..., typing.Any]] = None
) -> dict[str, typing.Any]:
    """The options of the aircraft profile `name` as keywords (``{"width": 11.0, ...}``).

    `name` is a built-in profile ("small-multirotor", "large-multirotor", "helicopter"), a
    profile in the user's folder (``$XDG_CONFIG_HOME/agri/aircraft/NAME.toml``, else
    ``~/.config/agri/aircraft/``) or a path to a TOML file, as ``agri-cli --aircraft`` takes it.
    The values are floats, ints or strs of each option's kind.
    With `of` (a function such as ``Plan.mission``) only the keywords it takes are returned, so
    ``p.mission(**{**aircraft_options("helicopter", of=Plan.mission), "altitude": 4.0})`` gives
    the profile's mission options with one of them overridden. ``plan(aircraft=...)`` applies a
    profile itself. A profile that cannot be found or read, or with a bad key or value, raises
    `InvalidOptionError` naming the profile and the key.
    """
    options = dict(_aircraft(os.fspath(name)))
    if of is None:
        return options
    takes = inspect.signature(of).parameters
    return {k: v for k, v in options.items() if k in takes}


_Function = typing.TypeVar("_Function", bound=typing.Callable[..., typing.Any])


def _with_aircraft(function: _Function) -> _Function:
    """`function` with its `aircraft=` keyword applied: each option of the profile that the
    function takes and the call does not give is added to the call, so the options given win."""
    signature = inspect.signature(function)

    @functools.wraps(function)
    def call(*args: typing.Any, **kwargs: typing.Any) -> typing.Any:
        name = kwargs.get("aircraft")
        if name is not None:
            if not isinstance(name, (str, os.PathLike)):
                raise TypeError(f"aircraft= must be a profile name or a path, not {type(name).__name__}")
            given = signature.bind_partial(*args, **kwargs).arguments
            for key, value in aircraft_options(name, of=function).items():
                if key not in given:
                    kwargs[key] = value
        return function(*args, **kwargs)

    return typing.cast(_Function, call)


@_with_aircraft
def plan(
    field: FieldLike,
    width: float = 5.0,
    algo: Literal["boustrophedon", "grid"] = "boustrophedon",
    vehicles: int = 1,
    *,
    obstacles: typing.Any = None,
    no_spray: typing.Any = None,
    local: bool = False,
    speed: float = 5.0,
    transit_speed: float = 8.0,
    accel: float = 2.0,
    turn_radius: float = 0.0,
    clearance: float = 1.0,
    angle: Optional[float] = None,
    direction_cost: Literal["time", "eq21"] = "time",
    div: int = 2,
    headland: int = 1,
    route_effort: Literal["fast", "default", "thorough"] = "default",
    home: Optional[typing.Sequence[float]] = None,
    origin: Optional[typing.Sequence[float]] = None,
    max_vertices: int = 200_000,
    max_rows: int = 50_000,
    homes: Optional[typing.Sequence[typing.Sequence[float]]] = None,
    separation: float = 10.0,
    tank_l: Optional[float] = None,
    rate_l_ha: float = 20.0,
    endurance_min: Optional[float] = None,
    reserve: float = 0.2,
    refill_s: float = 120.0,
    refill: Union[typing.Sequence[float], Literal["edge"], None] = None,
    crew_speed: float = 3.0,
    max_waypoints: int = 1_000_000,
    autopilot: Optional[Literal["ardupilot", "px4", "generic"]] = None,
    max_items: Optional[int] = None,
    fence_max_vertices: Optional[int] = None,
    path_tolerance: float = 0.05,
    time_budget_s: Optional[float] = None,
    max_ground_distance_m: float = 5000.0,
    wind_from: Optional[float] = None,
    wind_mps: Optional[float] = None,
    max_wind_mps: float = 4.5,
    crosswind_tolerance: float = 30.0,
    buffer_m: float = 10.0,
    drift_m_per_mps: float = 2.0,
    prescription: typing.Any = None,
    outside_zones: Literal["rate", "skip"] = "rate",
    rate_min_piece_m: float = 3.0,
    aircraft: Union[str, "os.PathLike[str]", None] = None,
) -> Plan:
    """Plans a spray mission over `field` and returns the `Plan`.

    `field`: GeoJSON text or dict (a Feature, FeatureCollection, Polygon or MultiPolygon with the
    roles "field", "obstacle", "no_spray" of the GeoJSON input contract), a path to a GeoJSON
    file, a shapely Polygon/MultiPolygon, or any object with ``__geo_interface__`` (a GeoPandas
    GeoDataFrame, ...). `obstacles` and `no_spray`: extra zones, one geometry or a sequence (a
    Point obstacle as ``(point, radius_m)``). `local=True`: coordinates are metres (x east, y
    north) rather than WGS84 lon/lat.

    The options are those of ``agri-cli plan``, with its defaults: `width` spray width (m),
    `algo` "boustrophedon" or "grid", `vehicles` number of aircraft (1 to 64; they share
    the field in bands and take off staggered so that no two come closer than `separation` m,
    default 10; 0 keeps no separation), `speed` and
    `transit_speed` (m/s), `accel` (m/s²: speeding up, slowing down and cornering in the time
    model), `turn_radius` (m; 0 stops and turns on the spot), `clearance` from
    obstacles (m), `angle` fixed driving direction (degrees clockwise from north; None searches),
    `direction_cost` "time" or "eq21", `div` the grid planner's accuracy, `headland` passes,
    `route_effort` "fast" (nearest cell first), "default" or "thorough" (how hard the order of
    the cells is optimised),
    `home` take-off and landing point every aircraft shares, or `homes` one per aircraft, and
    `origin` of the local frame (lon, lat), `max_vertices`,
    `max_rows` and `max_waypoints` work limits.

    Sorties: with `tank_l` (tank capacity, litres, at `rate_l_ha` litres per hectare, default
    20) or `endurance_min` (flight time per battery, minutes, of which the share `reserve`,
    default 0.2, stays in the battery) the mission is cut into sorties that each fit; `refill_s`
    is the time on the ground between two (default 120 s), and `refill` (lon, lat; x, y for a
    local field) the point every sortie takes off from and lands at (default: `home`, else the
    mission start), or ``"edge"``: anywhere on the field's edge, a ground crew driving along it
    behind the aircraft at `crew_speed` m/s (default 3); each sortie then lands at the edge point
    nearest where it stops and the next one takes off there. A `refill` without `tank_l` or `endurance_min` is an `InvalidOptionError`,
    as on the command line. The plan's `sorties` lists every sortie, and
    ``mission(vehicle=, sortie=)`` or ``missions()`` give each one's mission.

    Mission budgets: with `autopilot` ("ardupilot", "px4" or "generic") or `max_items` the plan
    is cut into consecutive sorties wherever a mission would have more items than the autopilot
    stores (ArduPilot 717, PX4 500, or `max_items`), counted after dropping the waypoints within
    `path_tolerance` m (default 0.05) of the flown line, as ``agri-cli plan --mission`` does; a
    budget that cannot be met raises `PlanningError`. `fence_max_vertices` is the fence budget
    (per polygon and in all).

    `max_ground_distance_m`: the farthest a `home`, `homes`, `refill` point or `origin` may lie
    from the field's boundary, m (default 5000): one farther is an `InvalidOptionError` (a
    mistake, such as lon and lat swapped, or ``home=(0, 0)``).

    `aircraft`: an aircraft profile (a built-in name, a name in the user's folder or a TOML
    file, as ``agri-cli --aircraft``; see `aircraft_options`): each of its options that `plan`
    takes and the call does not give is taken from it, so the keywords given win.
    Variable rate: `prescription` is a prescription map, GeoJSON text or dict, a path (GeoJSON,
    a Shapefile, an ISOXML task, read as `read_prescription` reads it: use that function for a
    rate attribute of another name, a product density or the ISOXML task), or any object with
    ``__geo_interface__`` (a GeoDataFrame): polygons in the
    field's coordinates, each with the property ``rate_l_ha`` (litres per hectare; 0: not
    sprayed). Spray lines are split at the zone boundaries, each piece at its zone's rate (in the
    plan GeoJSON as ``rate_l_ha``); the area outside every zone gets `rate_l_ha`, or nothing
    with ``outside_zones="skip"``; pieces shorter than `rate_min_piece_m` (default 3 m) join the
    neighbour of the higher rate. Sorties are cut by the real volumes, and the summary gives the
    volume in all (``volume_l``) and per zone (``zones``). A bad prescription (overlapping zones
    with different rates, a negative, NaN or missing rate) is an `InvalidOptionError` naming the
    zone.

    `time_budget_s`: the wall-clock time planning may take, s (default: no budget); past it
    planning stops with a `PlanningError` "time budget of … s exceeded at stage …".

    Wind: `wind_from` (degrees clockwise from north, where it blows from) with `wind_mps` (m/s):
    swaths are flown within `crosswind_tolerance` degrees (default 30) of perpendicular to the
    wind, and a wind above `max_wind_mps` (default 4.5, about 10 mph) is an `InvalidOptionError`
    naming both speeds. A fixed `angle` off crosswind is flown as given, with a warning in
    ``summary["warnings"]``. Without a wind the plan is the windless one (docs/wind.md).
    Features with the role "sensitive" (Polygons or LineStrings, inside or outside the field) are
    kept `buffer_m` (default 10; a feature's own ``buffer_m`` wins) from any spray, and a further
    `drift_m_per_mps` × `wind_mps` on their upwind side.

    Raises `InvalidFieldError` (the field), `InvalidOptionError` (an option's value),
    `PlanningError` (nothing can be planned, or a limit is reached), `AgriError` (anything else
    of ours), `TypeError` (an argument of the wrong type) and `OSError` (a path that cannot be
    read).
    """
    given = locals()
    for name in _NUMBERS:
        if isinstance(given[name], bool):
            raise TypeError(f"{name}= must be a number, not bool ({given[name]!r})")
    text = field_geojson(field, obstacles=obstacles, no_spray=no_spray, local=local)
    try:
        return plan_geojson(
            text,
            width=width,
            algo=algo,
            vehicles=vehicles,
            speed=speed,
            transit_speed=transit_speed,
            accel=accel,
            turn_radius=turn_radius,
            clearance=clearance,
            angle=angle,
            direction_cost=direction_cost,
            div=div,
            headland=headland,
            home=pair(home, "home"),
            origin=pair(origin, "origin"),
            max_vertices=max_vertices,
            max_rows=max_rows,
            homes=None if homes is None else [p for h in homes if (p := pair(h, "homes")) is not None],
            separation=separation,
            tank_l=tank_l,
            rate_l_ha=rate_l_ha,
            endurance_min=endurance_min,
            reserve=reserve,
            refill_s=refill_s,
            refill=refill if isinstance(refill, str) else pair(refill, "refill"),
            crew_speed=crew_speed,
            max_waypoints=max_waypoints,
            autopilot=autopilot,
            max_items=max_items,
            fence_max_vertices=fence_max_vertices,
            path_tolerance=path_tolerance,
            time_budget_s=time_budget_s,
            max_ground_distance_m=max_ground_distance_m,
            wind_from=wind_from,
            wind_mps=wind_mps,
            max_wind_mps=max_wind_mps,
            crosswind_tolerance=crosswind_tolerance,
            buffer_m=buffer_m,
            drift_m_per_mps=drift_m_per_mps,
            route_effort=route_effort,
            prescription=_prescription_text(prescription),
            outside_zones=outside_zones,
            rate_min_piece_m=rate_min_piece_m,
        )
    except InvalidFieldError as e:
        rows = len(typing.cast(typing.Sized, field)) if hasattr(field, "geometry") and hasattr(field, "__len__") else 0
        if rows > 1:
            raise InvalidFieldError(
                f"{e} (the {rows} rows of the GeoDataFrame were planned as one field: agriplan.plan_many plans "
                "one field per row)"
            ) from None
        raise
