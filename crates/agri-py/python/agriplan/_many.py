"""`plan_many`: one plan per field of a GeoDataFrame, GeoSeries or iterable, in parallel.

The core releases the GIL while it plans, so a thread pool keeps every core busy; a field that
cannot be planned is a row with its error, not an exception that loses the others.
"""

from __future__ import annotations

import concurrent.futures
import typing
from typing import Dict, List, Optional, Tuple

from ._agriplan import AgriError
from ._field import FieldLike, to_wgs84

#: Summary figures copied into each row (the rest stays in ``row["plan"].summary``).
SUMMARY_COLUMNS = (
    "coverage_pct",
    "overlap_pct",
    "outside_spray_pct",
    "sprayable_area_m2",
    "n_cells",
    "n_swaths",
    "path_length_m",
    "est_time_s",
    "plan_ms",
)


def _items(fields: typing.Any, local: bool) -> Tuple[List[Tuple[typing.Any, typing.Any]], Optional[str]]:
    """(key, field) pairs: a GeoDataFrame's or GeoSeries' index and geometries (reprojected to
    WGS84 first), else the position and item of an iterable; and the index's name."""
    if hasattr(fields, "geometry") and hasattr(fields, "iterrows"):  # a GeoDataFrame
        gdf = to_wgs84(fields, "the fields", local)
        return list(gdf.geometry.items()), getattr(gdf.index, "name", None)
    if hasattr(fields, "geom_type") and hasattr(fields, "items"):  # a GeoSeries
        gs = to_wgs84(fields, "the fields", local)
        return list(gs.items()), getattr(gs.index, "name", None)
    if isinstance(fields, (str, bytes)) or hasattr(fields, "__geo_interface__") and not hasattr(fields, "__iter__"):
        return [(0, fields)], None
    return list(enumerate(fields)), None


def plan_many(
    fields: typing.Union[FieldLike, typing.Iterable[FieldLike]],
    *,
    max_workers: Optional[int] = None,
    progress: bool = False,
    **options: typing.Any,
) -> typing.Any:
    """Plan every field of a GeoDataFrame, a GeoSeries or an iterable, in parallel.

    Parameters
    ----------
    fields : GeoDataFrame, GeoSeries or iterable of FieldLike
        One field per row (reprojected to WGS84 from the frame's ``.crs``), or any iterable of
        what `plan` takes as a field (paths, GeoJSON, shapely geometries, rows, ...).
    max_workers : int, optional
        Threads planning at once (default: Python's, from the number of cores). The GIL is
        released while a field is planned.
    progress : bool, default False
        Show a progress bar where tqdm is installed.
    **options
        The keywords of `plan` (``width=5.0``, ``tank_l=20.0``, ...), the same for every field.

    Returns
    -------
    pandas.DataFrame or list of dict
        One row per field, in order, indexed by the frame's index (or the position), with the
        columns ``error`` (None, or the exception's class and message: a field that cannot be
        planned is a row, not an exception), ``plan`` (the `Plan`, or None) and the summary's
        figures ``coverage_pct``, ``overlap_pct``, ``outside_spray_pct``,
        ``sprayable_area_m2``, ``n_cells``, ``n_swaths``, ``path_length_m``, ``est_time_s`` and
        ``plan_ms`` (None where planning failed). Without pandas, a list of dicts with the same
        keys and ``index``.

    Raises
    ------
    InvalidFieldError
        A GeoDataFrame or GeoSeries whose CRS cannot be reprojected to WGS84 (pyproj missing).
        Errors of single fields are not raised: they are in their rows.

    See Also
    --------
    plan : one field.

    Examples
    --------
    >>> import agriplan
    >>> table = agriplan.plan_many(
    ...     ["fields/fiboa_nl_near_0p2ha.geojson", "POLYGON ((0 0, 1 1, 0 1, 1 0, 0 0))"], width=5.0
    ... )
    >>> table["error"].isna().tolist()
    [True, False]
    >>> bool(table.loc[0, "coverage_pct"] > 99.0)
    True
    """
    from . import plan  # the package's plan(), which this module's import would cycle with

    items, index_name = _items(fields, bool(options.get("local", False)))

    def one(item: Tuple[typing.Any, typing.Any]) -> Dict[str, typing.Any]:
        key, field = item
        row: Dict[str, typing.Any] = {"index": key, "error": None, "plan": None}
        row.update({c: None for c in SUMMARY_COLUMNS})
        try:
            p = plan(field, **options)
        except (AgriError, TypeError, OSError) as e:
            row["error"] = f"{type(e).__name__}: {e}"
            return row
        row["plan"] = p
        summary = p.summary
        row.update({c: summary.get(c) for c in SUMMARY_COLUMNS})
        return row

    with concurrent.futures.ThreadPoolExecutor(max_workers=max_workers) as pool:
        results: typing.Iterable[Dict[str, typing.Any]] = pool.map(one, items)
        if progress:
            try:
                from tqdm import tqdm  # type: ignore[import-not-found, import-untyped, unused-ignore]
            except ImportError:
                pass
            else:
                results = tqdm(results, total=len(items), unit="field")
        rows = list(results)
    try:
        import pandas as pd  # type: ignore[import-not-found, import-untyped, unused-ignore]
    except ImportError:
        return rows
    frame = pd.DataFrame(rows).set_index("index")
    frame.index.name = index_name
    return frame
