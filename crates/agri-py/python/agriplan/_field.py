"""Field input: everything `agriplan.plan()` accepts as a field, turned into one GeoJSON text.

The text is what `agri-cli plan FIELD` would read from a file, so the core's parser validates it
and names every problem (feature, ring, vertex) the same way for Python as for the CLI.
"""

from __future__ import annotations

import json
import numbers
import os
import re
# Any, Mapping and Iterable are spelt with their module: stubtest on Python 3.9 checks names
# imported into a module as if they were the module's own.
import collections.abc
import typing
from typing import Dict, List, Optional, Tuple, Union

from ._agriplan import (
    InvalidFieldError,
    InvalidFieldTypeError,
    InvalidOptionTypeError,
    _field_file_text,
    _field_text,
)

#: GeoJSON geometry types.
_GEOMETRY_TYPES = frozenset(
    ["Point", "MultiPoint", "LineString", "MultiLineString", "Polygon", "MultiPolygon", "GeometryCollection"]
)


@typing.runtime_checkable
class GeoInterface(typing.Protocol):
    """Anything with ``__geo_interface__`` (a shapely geometry, a GeoDataFrame or GeoSeries, ...)."""

    @property
    def __geo_interface__(self) -> typing.Mapping[str, typing.Any]: ...


class SeriesLike(typing.Protocol):
    """A row of a GeoDataFrame (a pandas Series, ``gdf.iloc[0]``): its geometry and properties."""

    def items(self) -> typing.Iterable[Tuple[typing.Any, typing.Any]]: ...


#: What may be given as a field (see `plan()`): GeoJSON text or a dict, WKT text, a path, a
#: shapely geometry, a GeoDataFrame or GeoSeries, or one row of a GeoDataFrame.
FieldLike = Union[str, bytes, "os.PathLike[str]", typing.Mapping[str, typing.Any], GeoInterface, SeriesLike]

#: An obstacle or no-spray zone: what a field may be, or a Point with its radius, m
#: (``(Point(x, y), 1.5)``; the Point as shapely's or a GeoJSON dict).
ZoneLike = Union[FieldLike, Tuple[Union[GeoInterface, typing.Mapping[str, typing.Any]], float]]

#: What `obstacles=` and `no_spray=` take: one zone or a sequence of them.
Zones = Union[ZoneLike, typing.Sequence[ZoneLike]]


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


def _read_text(path: "os.PathLike[str] | str", local: bool) -> str:
    data = open(path, "rb").read()  # OSError (FileNotFoundError, ...) as Python raises it
    # Any file `agri-cli import` takes (ISOXML, KML/KMZ, Shapefile, WKT), detected from the
    # content as `agri-cli plan` detects it; GeoJSON (None) is read here as it is.
    imported = _field_file_text(path, local=local)
    if imported is not None:
        return imported
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise InvalidFieldError(f"invalid field: the file is not UTF-8 text (not GeoJSON) at {os.fspath(path)}") from None


def _looks_like_json(s: str) -> bool:
    return s.lstrip()[:1] in ("{", "[")


def _is_file(s: str) -> bool:
    try:
        return os.path.exists(s)
    except (OSError, ValueError):  # a name too long, or with a NUL: not a file
        return False


def _text(s: str, what: str, local: bool, may_be_path: bool) -> str:
    """GeoJSON text from a string: GeoJSON as it is, the content of an existing file, or WKT
    (as shapely's ``.wkt``), KML or ISOXML text converted; a string that is none of these is
    a path when it may be one (`open` then says why not)."""
    if not s.strip():
        # Neither GeoJSON nor a path: an empty file's text, read by the caller.
        raise InvalidFieldError(f"invalid field: the text is empty (no GeoJSON) at {what}")
    if _looks_like_json(s):
        return s
    if may_be_path and _is_file(s):
        return _read_text(s, local)
    imported = _field_text(s, local=local, at=what)
    if imported is not None:
        return imported
    if may_be_path and "\n" not in s and len(s) < 4096:
        return _read_text(s, local)
    raise InvalidFieldError(f"invalid field: the text is none of GeoJSON, WKT, KML or ISOXML, nor a file name at {what}")


def _scalar(v: typing.Any) -> typing.Tuple[bool, typing.Any]:
    """(True, `v` as a JSON scalar) for a property value of a row, else (False, None): numpy
    scalars become Python's, NaN (pandas' missing value) and other objects are left out."""
    if hasattr(v, "item") and not isinstance(v, (str, bytes)):
        try:
            v = v.item()
        except (TypeError, ValueError):
            return False, None
    if v is None or isinstance(v, (str, bool, int)):
        return True, v
    if isinstance(v, float):
        return (v == v and abs(v) != float("inf")), v
    return False, None


def _is_frame(obj: typing.Any) -> bool:
    """A GeoDataFrame or GeoSeries: features by position (``.iloc``)."""
    return hasattr(obj, "iloc") and hasattr(obj, "__geo_interface__")


def _is_row(obj: typing.Any) -> bool:
    """A row of a GeoDataFrame: a pandas Series (entries by label), not a geometry or a mapping."""
    return hasattr(obj, "items") and hasattr(obj, "index") and not hasattr(obj, "__geo_interface__")


def _row_feature(row: typing.Any, what: str) -> Dict[str, typing.Any]:
    """The Feature of a GeoDataFrame row (a pandas Series): its geometry (the entry
    ``geometry``, else its one geometry) and its other entries as properties."""
    entries = [(str(k), v) for k, v in row.items()]
    geometries = [k for k, v in entries if isinstance(v, GeoInterface)]
    key = "geometry" if "geometry" in geometries else (geometries[0] if len(geometries) == 1 else None)
    if key is None:
        found = ", ".join(geometries) if geometries else "none"
        raise InvalidFieldTypeError(
            f"invalid field: a row needs one geometry (a 'geometry' entry), it has {found} at {what}"
        )
    props: Dict[str, typing.Any] = {}
    geometry: typing.Any = None
    for k, v in entries:
        if k == key:
            geometry = v.__geo_interface__
        elif k not in geometries:
            keep, value = _scalar(v)
            if keep:
                props[k] = value
    return {"type": "Feature", "properties": props, "geometry": geometry}


def _text_or_mapping(obj: typing.Any, what: str, local: bool = False) -> Union[str, typing.Mapping[str, typing.Any]]:
    """GeoJSON text, or a mapping: from text, bytes, a path, a mapping, `__geo_interface__` or
    a GeoDataFrame row."""
    if isinstance(obj, str):
        return _text(obj, what, local, may_be_path=True)
    if isinstance(obj, (bytes, bytearray, memoryview)):
        try:
            text = bytes(obj).decode("utf-8")
        except UnicodeDecodeError:
            raise InvalidFieldError(f"invalid field: the bytes are not UTF-8 text (not GeoJSON) at {what}") from None
        return _text(text, what, local, may_be_path=False)
    if isinstance(obj, os.PathLike):
        return _read_text(obj, local)
    if isinstance(obj, collections.abc.Mapping):
        return obj
    gi = getattr(obj, "__geo_interface__", None)
    if gi is not None:
        gi = gi() if callable(gi) else gi
        if isinstance(gi, collections.abc.Mapping):
            return gi
        raise InvalidFieldTypeError(f"invalid field: __geo_interface__ of {type(obj).__name__} is not a mapping at {what}")
    if _is_row(obj):
        return _row_feature(obj, what)
    raise InvalidFieldTypeError(
        f"invalid field: expected GeoJSON text or a dict, WKT text, a path, a shapely geometry, a GeoDataFrame "
        f"or a row of one, or an object with __geo_interface__, got {type(obj).__name__} at {what}"
    )


def _as_mapping(obj: typing.Any, what: str, local: bool = False) -> typing.Mapping[str, typing.Any]:
    v = _text_or_mapping(obj, what, local)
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


def _point_radius(item: typing.Any) -> Optional[Tuple[typing.Any, float]]:
    """A point obstacle given as ``(point, radius_m)`` (a shapely Point, a GeoJSON Point or a
    Feature of one, and a number that is not a bool): the pair, else None."""
    if not (isinstance(item, tuple) and len(item) == 2):
        return None
    geometry, radius = item
    if not isinstance(radius, numbers.Real) or isinstance(radius, bool):
        return None
    doc = geometry if isinstance(geometry, collections.abc.Mapping) else getattr(geometry, "__geo_interface__", None)
    if isinstance(doc, collections.abc.Mapping) and doc.get("type") == "Feature":
        doc = doc.get("geometry")
    if not (isinstance(doc, collections.abc.Mapping) and doc.get("type") == "Point"):
        return None
    return geometry, float(radius)


def _zone_features(items: typing.Any, role: str, keyword: str, local: bool) -> List[Tuple[Dict[str, typing.Any], str]]:
    """Obstacle or no-spray features from one item or a sequence of them, each with what the
    user calls it: ``obstacles[1]`` (the second of a sequence), ``obstacles`` (a single one),
    ``obstacles.iloc[3]`` (a row of a GeoDataFrame), ``obstacles[0], feature 2``."""
    if items is None:
        return []
    single = (
        isinstance(items, (str, bytes, collections.abc.Mapping, os.PathLike))
        or hasattr(items, "__geo_interface__")
        or _is_row(items)
        or _point_radius(items) is not None
    )
    seq: typing.Iterable[typing.Any] = [items] if single else items
    out: List[Tuple[Dict[str, typing.Any], str]] = []
    for i, item in enumerate(seq):
        what = keyword if single else f"{keyword}[{i}]"
        radius: Optional[float] = None
        pr = _point_radius(item)
        if pr is not None:
            item, radius = pr
        item = to_wgs84(item, what, local)
        feats = _features(_as_mapping(item, what, local), what)
        for j, f in enumerate(feats):
            if not isinstance(f, collections.abc.Mapping):
                raise InvalidFieldError(f"invalid field: a feature is not an object at {what}")
            props = dict(f.get("properties") or {})
            props["role"] = role
            if radius is not None:
                props["radius_m"] = radius
            label = what if len(feats) == 1 else (f"{what}.iloc[{j}]" if _is_frame(item) else f"{what}, feature {j}")
            out.append(({"type": "Feature", "properties": props, "geometry": f.get("geometry")}, label))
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
    if local or isinstance(obj, (str, bytes, collections.abc.Mapping)) or not hasattr(obj, "__geo_interface__"):
        return obj  # (a pandas Series row has no CRS, and `.crs` would read its entry "crs")
    crs = getattr(obj, "crs", None)
    if crs is None:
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


def field_document(
    field: FieldLike,
    *,
    obstacles: typing.Optional[Zones] = None,
    no_spray: typing.Optional[Zones] = None,
    local: bool = False,
) -> Tuple[str, Dict[int, str]]:
    """`field_geojson`'s text, and what the user calls each feature the core numbers in it
    (``{1: "obstacles[0]"}``) where that is not the feature's own number: a zone given with
    `obstacles` or `no_spray`, a row of a GeoDataFrame (``field.iloc[2]``)."""
    field = to_wgs84(field, "the field", local)
    extras = _zone_features(obstacles, "obstacle", "obstacles", local) + _zone_features(no_spray, "no_spray", "no_spray", local)
    base = _text_or_mapping(field, "field", local)
    # The features of a GeoDataFrame or GeoSeries are its rows, by position.
    rows = _is_frame(field)
    if not extras and not local:
        text = base if isinstance(base, str) else _dumps(base)
        n = len(typing.cast(typing.Sized, field)) if rows else 0
        return text, {j: f"field.iloc[{j}]" for j in range(n)}
    doc = _as_mapping(base, "field", local)
    props: Dict[str, typing.Any] = {}
    if doc.get("type") == "FeatureCollection" and isinstance(doc.get("properties"), collections.abc.Mapping):
        props = dict(doc["properties"])
    if local:
        props["crs"] = "local"
    own = _features(doc, "field")
    labels = {j: f"field.iloc[{j}]" for j in range(len(own) if rows else 0)}
    labels.update({len(own) + k: label for k, (_, label) in enumerate(extras)})
    features = own + [f for f, _ in extras]
    return _dumps({"type": "FeatureCollection", "properties": props, "features": features}), labels


def field_geojson(
    field: FieldLike,
    *,
    obstacles: typing.Optional[Zones] = None,
    no_spray: typing.Optional[Zones] = None,
    local: bool = False,
) -> str:
    """The GeoJSON text `agriplan.plan()` plans: `field` (GeoJSON text or dict, WKT text, a
    path, a shapely Polygon/MultiPolygon, a GeoDataFrame or a row of one, or any object with
    `__geo_interface__`) with the `obstacles` and `no_spray` zones added as features of role
    "obstacle" and "no_spray" (one geometry or a sequence; a Point obstacle is given as
    `(point, radius_m)` or as a Feature with `properties.radius_m`). `local=True` says the
    coordinates are metres (x east, y north), as `properties.crs = "local"` does. A GeoDataFrame
    or GeoSeries in a CRS other than WGS84 is reprojected to it first (see `to_wgs84`).

    Text given without extras is passed on unchanged, byte for byte.
    """
    return field_document(field, obstacles=obstacles, no_spray=no_spray, local=local)[0]


#: "feature N" in a core message: the N-th feature of the text planned ("plan feature N" is a
#: plan file's).
_FEATURE = re.compile(r"(?<!plan )\bfeature (\d+)\b")


def relabel(message: str, labels: typing.Mapping[int, str]) -> str:
    """`message` with each feature the core numbers called what the user calls it."""
    if not labels:
        return message
    return _FEATURE.sub(lambda m: labels.get(int(m.group(1)), m.group(0)), message)


def pair(value: typing.Any, name: str, label: Optional[str] = None) -> Optional[Tuple[float, float]]:
    """`home` / `origin` as two floats: a sequence of two numbers or a Point (`__geo_interface__`).
    An error names the keyword `name`, and `label` (``homes[1]``) where given."""
    if value is None:
        return None
    gi = getattr(value, "__geo_interface__", None)
    if isinstance(gi, collections.abc.Mapping) and gi.get("type") == "Point":
        value = gi.get("coordinates")
    try:
        x, y = value
        if isinstance(x, bool) or isinstance(y, bool) or isinstance(value, (str, bytes)):
            raise TypeError
        return (float(x), float(y))
    except (TypeError, ValueError):
        raise InvalidOptionTypeError(
            f"invalid option {name}=: {label + ': ' if label else ''}expected two numbers (lon, lat or x, y) "
            f"or a shapely Point, got {value!r}"
        ) from None
