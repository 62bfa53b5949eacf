"""Field input: everything `agriplan.plan()` accepts as a field, turned into one GeoJSON text.

The text is what `agri-cli plan FIELD` would read from a file, so the core's parser validates it
and names every problem (feature, ring, vertex) the same way for Python as for the CLI.
"""

from __future__ import annotations

import json
import os
# Any, Mapping and Iterable are spelt with their module: stubtest on Python 3.9 checks names
# imported into a module as if they were the module's own.
import collections.abc
import typing
from typing import Dict, List, Optional, Tuple, Union

from ._agriplan import InvalidFieldError, InvalidOptionError, _field_file_text

#: GeoJSON geometry types.
_GEOMETRY_TYPES = frozenset(
    ["Point", "MultiPoint", "LineString", "MultiLineString", "Polygon", "MultiPolygon", "GeometryCollection"]
)

#: What may be given as a field, an obstacle or a no-spray zone (see `plan()`).
FieldLike = Union[str, bytes, "os.PathLike[str]", typing.Mapping[str, typing.Any], typing.Any]


def _json_default(o: typing.Any) -> typing.Any:
    """numpy scalars and arrays (as GeoPandas and shapely may hand them over) to plain numbers."""
    if hasattr(o, "tolist"):
        return o.tolist()
    if hasattr(o, "item"):
        return o.item()
    raise TypeError(f"{type(o).__name__} is not a GeoJSON value")


def _dumps(doc: typing.Any) -> str:
    # NaN and Infinity are written as the bare tokens so that the core's parser names them.
    return json.dumps(doc, default=_json_default, allow_nan=True)


def _read_text(path: "os.PathLike[str] | str") -> str:
    data = open(path, "rb").read()  # OSError (FileNotFoundError, ...) as Python raises it
    # Any file `agri-cli import` takes (ISOXML, KML/KMZ, Shapefile, WKT), detected from the
    # content as `agri-cli plan` detects it; GeoJSON (None) is read here as it is.
    imported = _field_file_text(path)
    if imported is not None:
        return imported
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise InvalidFieldError(f"invalid field: the file is not UTF-8 text (not GeoJSON) at {os.fspath(path)}") from None


def _looks_like_json(s: str) -> bool:
    return s.lstrip()[:1] in ("{", "[")


def _text_or_mapping(obj: typing.Any, what: str) -> Union[str, typing.Mapping[str, typing.Any]]:
    """GeoJSON text, or a mapping: from text, bytes, a path, a mapping or `__geo_interface__`."""
    if isinstance(obj, str):
        if not obj.strip():
            # Neither GeoJSON nor a path: an empty file's text, read by the caller.
            raise InvalidFieldError(f"invalid field: the text is empty (no GeoJSON) at {what}")
        return obj if _looks_like_json(obj) else _read_text(obj)
    if isinstance(obj, (bytes, bytearray, memoryview)):
        try:
            return bytes(obj).decode("utf-8")
        except UnicodeDecodeError:
            raise InvalidFieldError(f"invalid field: the bytes are not UTF-8 text (not GeoJSON) at {what}") from None
    if isinstance(obj, os.PathLike):
        return _read_text(obj)
    if isinstance(obj, collections.abc.Mapping):
        return obj
    gi = getattr(obj, "__geo_interface__", None)
    if gi is not None:
        gi = gi() if callable(gi) else gi
        if isinstance(gi, collections.abc.Mapping):
            return gi
        raise TypeError(f"{what}: __geo_interface__ of {type(obj).__name__} is not a mapping")
    raise TypeError(
        f"{what}: expected GeoJSON text or dict, a path, a shapely geometry or an object with "
        f"__geo_interface__, got {type(obj).__name__}"
    )


def _as_mapping(obj: typing.Any, what: str) -> typing.Mapping[str, typing.Any]:
    v = _text_or_mapping(obj, what)
    if isinstance(v, collections.abc.Mapping):
        return v
    try:
        doc = json.loads(v)
    except ValueError as e:
        raise InvalidFieldError(f"invalid field: not JSON: {e} at {what}") from None
    if not isinstance(doc, collections.abc.Mapping):
        raise InvalidFieldError(f"invalid field: not a GeoJSON object at {what}")
    return doc


def _features(doc: typing.Mapping[str, typing.Any], what: str) -> List[Dict[str, typing.Any]]:
    """The features of a GeoJSON object (a bare geometry becomes one feature)."""
    t = doc.get("type")
    if t == "FeatureCollection":
        feats = doc.get("features")
        if not isinstance(feats, list):
            raise InvalidFieldError(f"invalid field: features is not a list at {what}")
        return [dict(f) if isinstance(f, collections.abc.Mapping) else f for f in feats]
    if t == "Feature":
        return [dict(doc)]
    if t in _GEOMETRY_TYPES:
        return [{"type": "Feature", "properties": {}, "geometry": dict(doc)}]
    raise InvalidFieldError(f"invalid field: {t!r} is not a GeoJSON Feature, FeatureCollection or geometry at {what}")


def _zone_features(items: typing.Any, role: str) -> List[Dict[str, typing.Any]]:
    """Obstacle or no-spray features from one item or a sequence of them."""
    if items is None:
        return []
    single = isinstance(items, (str, bytes, collections.abc.Mapping, os.PathLike)) or hasattr(items, "__geo_interface__")
    seq: typing.Iterable[typing.Any] = [items] if single else items
    out: List[Dict[str, typing.Any]] = []
    for i, item in enumerate(seq):
        what = f"{role} {i}"
        radius: Optional[float] = None
        if isinstance(item, tuple) and len(item) == 2 and isinstance(item[1], (int, float)):
            item, radius = item[0], float(item[1])
        for f in _features(_as_mapping(item, what), what):
            if not isinstance(f, collections.abc.Mapping):
                raise InvalidFieldError(f"invalid field: a feature is not an object at {what}")
            props = dict(f.get("properties") or {})
            props["role"] = role
            if radius is not None:
                props["radius_m"] = radius
            out.append({"type": "Feature", "properties": props, "geometry": f.get("geometry")})
    return out


def _crs_name(crs: typing.Any) -> str:
    try:
        return str(crs.to_string())
    except Exception:  # noqa: BLE001 - any CRS-like object: its plain text then
        return str(crs)


def to_wgs84(obj: typing.Any, what: str, local: bool) -> typing.Any:
    """`obj` in WGS84 lon/lat: a GeoDataFrame or GeoSeries (an object with `.crs`) in another CRS is
    reprojected with its own ``to_crs(4326)`` (pyproj, which GeoPandas brings); one that cannot be
    is refused naming the CRS and the fix. Objects without a CRS, in EPSG:4326, or with
    `local=True` (metres) are returned as they are."""
    crs = getattr(obj, "crs", None)
    if crs is None or local or isinstance(obj, (str, bytes, collections.abc.Mapping)):
        return obj
    try:
        epsg = crs.to_epsg()
    except Exception:  # noqa: BLE001 - a CRS-like object without to_epsg: not known to be WGS84
        epsg = None
    if epsg == 4326:
        return obj
    to_crs = getattr(obj, "to_crs", None)
    fix = "reproject it with .to_crs(4326), or pass local=True if its coordinates are metres of a local frame"
    if not callable(to_crs):
        raise InvalidFieldError(f"invalid field: {what} is in {_crs_name(crs)}, not WGS84 lon/lat: {fix}")
    try:
        return to_crs(4326)
    except Exception as e:  # noqa: BLE001 - pyproj missing or the CRS unknown: said, with the fix
        raise InvalidFieldError(
            f"invalid field: {what} is in {_crs_name(crs)}, not WGS84 lon/lat, and could not be reprojected ({e}): {fix}"
        ) from None


def field_geojson(
    field: FieldLike,
    *,
    obstacles: typing.Any = None,
    no_spray: typing.Any = None,
    local: bool = False,
) -> str:
    """The GeoJSON text `agriplan.plan()` plans: `field` (GeoJSON text or dict, a path, a shapely
    Polygon/MultiPolygon or any object with `__geo_interface__`) with the `obstacles` and
    `no_spray` zones added as features of role "obstacle" and "no_spray" (one geometry or a
    sequence; a Point obstacle is given as `(point, radius_m)` or as a Feature with
    `properties.radius_m`). `local=True` says the coordinates are metres (x east, y north), as
    `properties.crs = "local"` does. A GeoDataFrame or GeoSeries in a CRS other than WGS84 is
    reprojected to it first (see `to_wgs84`).

    Text given without extras is passed on unchanged, byte for byte.
    """
    field = to_wgs84(field, "the field", local)
    obstacles = to_wgs84(obstacles, "obstacles", local)
    no_spray = to_wgs84(no_spray, "no_spray", local)
    extras = _zone_features(obstacles, "obstacle") + _zone_features(no_spray, "no_spray")
    base = _text_or_mapping(field, "field")
    if not extras and not local:
        return base if isinstance(base, str) else _dumps(base)
    doc = _as_mapping(base, "field")
    props: Dict[str, typing.Any] = {}
    if doc.get("type") == "FeatureCollection" and isinstance(doc.get("properties"), collections.abc.Mapping):
        props = dict(doc["properties"])
    if local:
        props["crs"] = "local"
    coll: Dict[str, typing.Any] = {"type": "FeatureCollection", "properties": props, "features": _features(doc, "field") + extras}
    return _dumps(coll)


def pair(value: typing.Any, name: str) -> Optional[Tuple[float, float]]:
    """`home` / `origin` as two floats: a sequence of two numbers or a Point (`__geo_interface__`)."""
    if value is None:
        return None
    gi = getattr(value, "__geo_interface__", None)
    if isinstance(gi, collections.abc.Mapping) and gi.get("type") == "Point":
        value = gi.get("coordinates")
    try:
        x, y = value
        return (float(x), float(y))
    except (TypeError, ValueError):
        raise InvalidOptionError(f"invalid option --{name}: expected two numbers (lon, lat or x, y), got {value!r}") from None
