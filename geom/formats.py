"""Reading and writing layers in the formats GIS tools use, as GeoJSON mappings.

GeoJSON (any file not named as one of the others: ``.geojson``, ``.json``, the
streams ``.geojsons``/``.ndjson``, ``-``) needs nothing beyond geom itself.
Shapefile (``.shp``), GeoPackage (``.gpkg``) and FlatGeobuf (``.fgb``) go through `pyogrio <https://pyogrio.readthedocs.io>`_
(GDAL), GeoParquet (``.parquet``, ``.geoparquet``) through pyarrow with pyogrio
converting its WKB geometries: the extra ``geom[formats]``.

The other formats are converted to and from GeoJSON by GDAL's own GeoJSON
driver, so a layer read from a GeoPackage is the FeatureCollection mapping GDAL
would write for it (properties from the attribute columns, the layer's CRS as a
``crs`` member when it is not WGS 84 longitude/latitude).

Examples
--------
>>> import geom, json, pathlib, tempfile
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> square = {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]]}
>>> _ = (folder / "square.geojson").write_text(json.dumps(square))
>>> geom.read(folder / "square.geojson").area
4.0
>>> format_of("parcels.gpkg")
'GPKG'
"""

from __future__ import annotations

import io
import os
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import orjson

from geom.core import Shape, operations
from geom.errors import GeoJSONError, InvalidGeometryError
from geom.io import dumps

__all__ = [
    "DRIVERS",
    "FormatsMissingError",
    "format_of",
    "is_wgs84",
    "read",
    "read_layer",
    "write_layer",
]

DRIVERS = {
    ".shp": "ESRI Shapefile",
    ".gpkg": "GPKG",
    ".fgb": "FlatGeobuf",
    ".parquet": "GeoParquet",
    ".geoparquet": "GeoParquet",
}
"""The other formats, by file suffix: GDAL driver names (GeoParquet is pyarrow's)."""

_WGS84 = (
    "EPSG:4326",
    "OGC:CRS84",
    "urn:ogc:def:crs:OGC:1.3:CRS84",
    "urn:ogc:def:crs:OGC::CRS84",
    "urn:ogc:def:crs:EPSG::4326",
)


class FormatsMissingError(ImportError):
    """A format other than GeoJSON was asked for without the extra ``geom[formats]``."""


def format_of(path: str | os.PathLike[str]) -> str:
    """The format of a file by its suffix: one of :data:`DRIVERS`' values, else ``"GeoJSON"``
    (text needs no suffix: ``-``, ``/dev/stdin`` and ``out.txt`` are GeoJSON).

    Examples
    --------
    >>> format_of("zones.fgb"), format_of("-"), format_of("a.geojson"), format_of("/dev/null")
    ('FlatGeobuf', 'GeoJSON', 'GeoJSON', 'GeoJSON')
    """
    return DRIVERS.get(Path(path).suffix.lower(), "GeoJSON")


def is_wgs84(crs: Any) -> bool:
    """Whether a GeoJSON ``crs`` member (or a CRS name) is WGS 84 longitude/latitude.

    That is RFC 7946's only coordinate system; a missing member (``None``) is it too.

    Examples
    --------
    >>> is_wgs84(None), is_wgs84("EPSG:4326"), is_wgs84("EPSG:3857")
    (True, True, False)
    >>> is_wgs84({"type": "name", "properties": {"name": "urn:ogc:def:crs:OGC:1.3:CRS84"}})
    True
    """
    return crs is None or crs_name(crs) in _WGS84


def crs_name(crs: Any) -> str | None:
    """The name of a GeoJSON ``crs`` member (``{"type": "name", "properties": {"name": …}}``).

    Examples
    --------
    >>> crs_name({"type": "name", "properties": {"name": "EPSG:2056"}}), crs_name(None)
    ('EPSG:2056', None)
    """
    if isinstance(crs, str):
        return crs
    if isinstance(crs, Mapping):
        properties = crs.get("properties")
        if isinstance(properties, Mapping) and isinstance(properties.get("name"), str):
            return str(properties["name"])
    return None


def read(path: str | os.PathLike[str], *, fill_rule: str | None = None) -> Shape:
    """A file as one :class:`geom.Shape`: all polygons of all its features.

    Parameters
    ----------
    path : str or path-like
        A GeoJSON file, or (with ``geom[formats]``) a Shapefile, GeoPackage,
        FlatGeobuf or GeoParquet file; the format is told by the suffix.
    fill_rule : {None, "evenodd", "nonzero", "positive", "negative"}
        How the rings define the region (see :func:`geom.shape`).

    Returns
    -------
    Shape

    Raises
    ------
    OSError
        The file cannot be read.
    GeoJSONError, InvalidGeometryError
        Its content is not polygonal GeoJSON; the message names the file.
    FormatsMissingError
        A format other than GeoJSON without pyogrio installed.

    Examples
    --------
    >>> import geom, pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "triangle.geojson"
    >>> _ = path.write_text('{"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1]]]}')
    >>> geom.read(path).area
    0.5
    """
    try:
        records = read_layer(path)
        collection = {"type": "FeatureCollection", "features": records}
        obj = records[0] if len(records) == 1 else collection
        return operations.shape(obj, fill_rule).result()
    except (GeoJSONError, InvalidGeometryError) as error:
        error.context = str(path) if error.context is None else f"{path}: {error.context}"
        raise


def read_layer(path: str | os.PathLike[str]) -> list[Any]:
    """The GeoJSON records of a file: for GeoJSON its texts, else one FeatureCollection.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "two.geojsons"
    >>> _ = path.write_bytes(b'{"type": "Polygon", "coordinates": []}\\n{"a": 1}\\n')
    >>> read_layer(path)
    [{'type': 'Polygon', 'coordinates': []}, {'a': 1}]
    """
    kind = format_of(path)
    if kind == "GeoJSON":
        return read_records(Path(path).read_bytes())
    return [_read_other(Path(path), kind)]


def write_layer(
    path: str | os.PathLike[str], features: Sequence[Mapping[str, Any]], crs: Any = None
) -> None:
    """Write GeoJSON Feature mappings to a Shapefile, GeoPackage, FlatGeobuf or GeoParquet file.

    ``crs`` is the layer's coordinate system as a GeoJSON ``crs`` member (None:
    WGS 84 longitude/latitude). GeoJSON files are written by the caller (they
    need nothing but :func:`geom.io.dumps`).

    Examples
    --------
    >>> import pathlib, tempfile  # doctest: +SKIP
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]}
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "out.gpkg"  # doctest: +SKIP
    >>> write_layer(path, [{"type": "Feature", "properties": {"n": 1}, "geometry": square}])
    ... # doctest: +SKIP
    """
    kind = format_of(path)
    if kind == "GeoJSON":
        raise ValueError(f"{path}: GeoJSON is written with geom.io.dumps, not through GDAL")
    raw = _pyogrio(kind)
    collection: dict[str, Any] = {"type": "FeatureCollection", "features": list(features)}
    if not is_wgs84(crs):
        collection["crs"] = crs
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # GDAL's notes on field widths and such
        meta, _, geometries, fields = raw.read(io.BytesIO(dumps(collection)))
    names = list(meta["fields"])
    if kind == "GeoParquet":
        _write_geoparquet(Path(path), geometries, fields, names, meta["crs"])
        return
    options = {"SPATIAL_INDEX": "NO"} if kind == "FlatGeobuf" else {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        raw.write(
            str(path),
            geometries,
            fields,
            names,
            driver=kind,
            crs=meta["crs"] or "EPSG:4326",
            geometry_type="MultiPolygon",
            layer_options=options,
        )


def _pyogrio(kind: str) -> Any:
    try:
        import pyogrio.raw
    except ImportError:
        raise FormatsMissingError(
            f"{kind} files need the formats extra (pyogrio): pip install 'geom[formats]'"
        ) from None
    return pyogrio.raw


def _read_other(path: Path, kind: str) -> Any:
    """A non-GeoJSON file as the FeatureCollection GDAL's GeoJSON driver writes for it."""
    raw = _pyogrio(kind)
    if not path.exists():
        raise FileNotFoundError(2, "No such file or directory", str(path))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if kind == "GeoParquet":
            geometries, fields, names, crs = _read_geoparquet(path)
        else:
            meta, _, geometries, fields = raw.read(str(path))
            names, crs = list(meta["fields"]), meta["crs"]
        out = io.BytesIO()
        raw.write(
            out,
            geometries,
            fields,
            names,
            driver="GeoJSON",
            layer=path.stem,
            crs=crs,
            geometry_type="Unknown",
            # coordinates as stored: GDAL's default would round them to 15 digits
            layer_options={"COORDINATE_PRECISION": "17", "WRITE_NAME": "NO"},
        )
    collection = orjson.loads(out.getvalue())
    if "crs" in collection and is_wgs84(collection["crs"]):
        del collection["crs"]
    return collection


def _read_geoparquet(path: Path) -> tuple[Any, list[Any], list[str], str | None]:
    """WKB geometries, columns, column names and CRS of a GeoParquet file."""
    try:
        import pyarrow.parquet as parquet
    except ImportError:
        raise FormatsMissingError(
            "GeoParquet files need pyarrow: pip install 'geom[formats]'"
        ) from None
    table = parquet.read_table(path)
    metadata = orjson.loads((table.schema.metadata or {}).get(b"geo", b"{}"))
    column = metadata.get("primary_column", "geometry")
    if column not in table.column_names:
        raise GeoJSONError(f"{path}: no geometry column {column!r} (not a GeoParquet file?)")
    crs = metadata.get("columns", {}).get(column, {}).get("crs")
    names = [name for name in table.column_names if name != column]
    fields = [table.column(name).to_numpy(zero_copy_only=False) for name in names]
    geometries = table.column(column).to_numpy(zero_copy_only=False)
    return geometries, fields, names, _crs_text(crs)


def _crs_text(crs: Any) -> str | None:
    """A GeoParquet ``crs`` (PROJJSON, or absent for OGC:CRS84) as text GDAL reads."""
    if crs is None:
        return "OGC:CRS84"
    if isinstance(crs, Mapping):
        identifier = crs.get("id")
        if isinstance(identifier, Mapping) and "authority" in identifier:
            return f"{identifier['authority']}:{identifier['code']}"
        return orjson.dumps(crs).decode()
    return str(crs)


def _write_geoparquet(
    path: Path, geometries: Any, fields: Sequence[Any], names: Sequence[str], crs: str | None
) -> None:
    """GeoParquet 1.1: a WKB ``geometry`` column and the ``geo`` schema metadata."""
    try:
        import pyarrow as arrow
        import pyarrow.parquet as parquet
    except ImportError:
        raise FormatsMissingError(
            "GeoParquet files need pyarrow: pip install 'geom[formats]'"
        ) from None
    columns = {name: arrow.array(values) for name, values in zip(names, fields, strict=True)}
    columns["geometry"] = arrow.array(list(geometries), type=arrow.binary())
    column: dict[str, Any] = {"encoding": "WKB", "geometry_types": ["MultiPolygon"]}
    if crs is not None and not is_wgs84(crs):
        authority, _, code = crs.partition(":")
        number = int(code) if code.isdigit() else code
        column["crs"] = {"id": {"authority": authority, "code": number}}
    geo = {"version": "1.1.0", "primary_column": "geometry", "columns": {"geometry": column}}
    table = arrow.table(columns).replace_schema_metadata({"geo": orjson.dumps(geo)})
    parquet.write_table(table, path)


RECORD_SEPARATOR = b"\x1e"


def read_records(data: bytes) -> list[Any]:
    """The JSON texts in ``data``: one text, an RFC 8142 sequence, or one text a line.

    Raises
    ------
    GeoJSONError
        A text is not valid JSON (the message says which record or line).

    Examples
    --------
    >>> read_records(b'{"type": "Polygon", "coordinates": []}')
    [{'type': 'Polygon', 'coordinates': []}]
    >>> read_records(b'\\x1e{"a": 1}\\n\\x1e{"a": 2}\\n')
    [{'a': 1}, {'a': 2}]
    >>> read_records(b'{"a": 1}\\n{"a": 2}\\n')
    [{'a': 1}, {'a': 2}]
    """
    start = data.lstrip()
    if start.startswith(RECORD_SEPARATOR):
        # RFC 8142: every text follows a record separator and ends with a line feed
        records = []
        for number, chunk in enumerate(start.split(RECORD_SEPARATOR)[1:]):
            if chunk.strip():
                records.append(_loads(chunk, f"record {number}"))
        return records
    try:
        return [orjson.loads(data)]
    except orjson.JSONDecodeError as error:
        whole = error
    lines = [line for line in data.splitlines() if line.strip()]
    if len(lines) > 1:
        try:
            first = orjson.loads(lines[0])
        except orjson.JSONDecodeError:
            first = None
        if isinstance(first, dict):  # newline-delimited, so every line must be a text
            return [first] + [
                _loads(line, f"line {number}") for number, line in enumerate(lines[1:], 2)
            ]
    raise GeoJSONError(f"not valid JSON: {whole}") from None


def _loads(text: bytes, where: str) -> Any:
    try:
        return orjson.loads(text)
    except orjson.JSONDecodeError as error:
        raise GeoJSONError(f"{where}: not valid JSON: {error}") from None
