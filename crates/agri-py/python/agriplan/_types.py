"""The dicts a `Plan` gives, typed: `Plan.summary`, `Plan.check()`, `Plan.sorties` and
`Plan.vehicles` (the keys as `agri-cli plan --json` and `agri-cli check --json` print them).

Keys a plan has only with some options (several aircraft, sorties, a prescription) are not
required: ``summary.get("makespan_s")``. tests/test_types.py checks these against the dicts
plans really give.
"""

from __future__ import annotations

from typing import List, Optional, TypedDict


class VehicleSummary(TypedDict):
    """One aircraft of a fleet plan (`Plan.vehicles`)."""

    #: Aircraft, 0-based.
    vehicle: int
    #: From take-off to landing, s.
    mission_time_s: float
    #: Length flown with the nozzles on, m.
    spray_length_m: float
    #: Area it sprays, m².
    sprayed_area_m2: float


class Sortie(TypedDict):
    """One sortie, one tank and battery (`Plan.sorties`)."""

    #: Aircraft, 0-based.
    vehicle: int
    #: Sortie of that aircraft, 0-based.
    sortie: int
    #: Volume sprayed, litres.
    volume_l: float
    #: Flight time from take-off to landing, s.
    flight_time_s: float
    #: Distance flown, m.
    distance_m: float


class ZoneSummary(TypedDict):
    """One zone of a prescription (``summary["zones"]``), or ``outside`` them."""

    #: The zone's name, or "outside" for the area outside every zone.
    name: str
    #: The prescribed rate, litres per hectare.
    rate_l_ha: float
    #: The zone's part of the sprayable area, m².
    area_m2: float
    #: Area × rate: what the prescription asks for, litres.
    prescribed_l: float
    #: What the plan sprays inside the zone, litres.
    planned_l: float


class WindSummary(TypedDict):
    """The wind a plan was made for (``summary["wind"]``, with a wind)."""

    #: Where it blows from, degrees clockwise from north.
    from_deg: float
    #: Its speed, m/s.
    speed_mps: float
    #: Share of the spray whose drift lands on ground already sprayed, % (None: nothing sprayed).
    downwind_first_pct: Optional[float]


class BufferCheck(TypedDict):
    """One sensitive area's buffer (``summary["buffers"]["areas"]``, ``check()["buffers"]``)."""

    #: The area, as the field names it.
    area: str
    #: Its buffer, m.
    buffer_m: float
    #: The drift distance, m (0 without a wind).
    drift_m: float
    #: Least distance from the sprayed area, m (None: nothing sprayed).
    least_distance_m: Optional[float]
    #: Least distance from where the spray may drift, m.
    least_drift_distance_m: Optional[float]
    #: The spray's drift keeps the buffer.
    holds: bool


class BufferSummary(TypedDict):
    """The sensitive areas' buffers of a plan (``summary["buffers"]``, with sensitive areas)."""

    #: Buffer of areas without their own, m.
    buffer_m: float
    #: Drift per m/s of wind, m.
    drift_m_per_mps: float
    #: One per sensitive area.
    areas: List[BufferCheck]


class _SummaryFigures(TypedDict):
    field_area_m2: float
    sprayable_area_m2: float
    n_cells: int
    n_swaths: int
    spray_length_m: float
    turn_length_m: float
    transit_length_m: float
    path_length_m: float
    est_time_s: float
    plan_ms: float
    coverage_pct: float
    overlap_pct: float
    outside_spray_pct: float


class Summary(_SummaryFigures, total=False):
    """`Plan.summary`: the plan's figures (always there) and those of some plans only."""

    #: One per aircraft (several aircraft).
    vehicles: List[VehicleSummary]
    #: Until the last aircraft has landed, s (several aircraft).
    makespan_s: float
    makespan_lower_bound_s: float
    makespan_lower_bound_refills_s: float
    makespan_ratio: float
    #: Why some aircraft stay on the ground.
    idle_reason: str
    #: The closest two aircraft come, m.
    min_separation_m: float
    #: The separation the plan keeps, m.
    separation_m: float
    #: The plan's limit on its ground points, m (when not the default 5 km).
    max_ground_distance_m: float
    #: One per sortie (a mission cut into sorties).
    sorties: List[Sortie]
    #: Volume sprayed, litres (with a prescription).
    volume_l: float
    #: The prescription's zones (with a prescription).
    zones: List[ZoneSummary]
    #: The wind and the downwind-first share (with a wind).
    wind: WindSummary
    #: The sensitive areas' buffers (with sensitive areas).
    buffers: BufferSummary
    #: What the reader and the planner want the user to know, a line each.
    warnings: List[str]


class _CheckFigures(TypedDict):

    sprayable_area_m2: float
    coverage_pct: float
    overlap_pct: float
    outside_spray_pct: float
    spray_length_m: float
    turn_length_m: float
    transit_length_m: float
    path_length_m: float
    n_spray_lines: int
    n_turns: int
    #: The closest any line comes to an obstacle, m (None without obstacles).
    min_obstacle_distance_m: Optional[float]
    #: Lines that enter an obstacle.
    obstacle_crossings: int
    #: Path outside the field's boundary, m ...
    outside_field_path_m: float
    #: ... of which on the flights to and from a home or refill point off the field (no error).
    ground_legs_outside_m: float
    vehicles: int
    inter_vehicle_overlap_pct: Optional[float]
    lower_bound_spray_length_m: Optional[float]
    #: The closest two aircraft come while both fly, m (None unless two fly at once).
    min_separation_m: Optional[float]
    #: One line per problem; empty for a good plan.
    errors: List[str]


class CheckReport(_CheckFigures, total=False):
    """`Plan.check()`: the independent checker's report, as ``agri-cli check --json`` gives it
    (its figures always, ``buffers`` with sensitive areas)."""

    #: One per sensitive area: the least distances and whether its buffer holds.
    buffers: List[BufferCheck]


__all__ = [
    "BufferCheck", "BufferSummary", "CheckReport", "Sortie", "Summary", "VehicleSummary", "WindSummary", "ZoneSummary",
]
