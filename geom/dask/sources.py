"""Layers for Dask from files read in chunks and from iterables of features, and
results written one file per partition.

:func:`read` makes a dask-geopandas GeoDataFrame of a file without loading it:
newline-delimited GeoJSON and GeoJSON text sequences (RFC 8142) are cut into
byte ranges, each partition parsing the records that start in its range (a
record belongs to the range holding its first byte, so every record is read
exactly once); GeoParquet is read by dask-geopandas (needs pyarrow). A GeoJSON
FeatureCollection is one JSON text and cannot be cut: it is parsed once and
split into partitions. :func:`from_features` does the same for an iterable of
GeoJSON features, consumed in chunks. :func:`to_files` writes each partition
of a result as its own NDJSON file.

Examples
--------
>>> import json, tempfile, pathlib
>>> square = lambda x: {"type": "Feature", "properties": {"x": x}, "geometry": {
...     "type": "Polygon", "coordinates": [[[x, 0], [x + 1, 0], [x + 1, 1], [x, 1], [x, 0]]]}}
>>> path = pathlib.Path(tempfile.mkdtemp()) / "squares.ndjson"
>>> _ = path.write_text("".join(json.dumps(square(x)) + "\\n" for x in range(5)))
>>> layer = read(path, blocksize=200)
>>> layer.npartitions > 1, layer.compute()["x"].tolist()
(True, [0, 1, 2, 3, 4])
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator
from itertools import islice
from pathlib import Path
from typing import Any

import dask
import dask.dataframe as dd
import geopandas
import orjson

from geom.errors import GeoJSONError
from geom.io import dumps

__all__ = ["BLOCKSIZE", "from_features", "read", "to_files"]

BLOCKSIZE = 64 * 2**20
"""Bytes of NDJSON or a text sequence per partition by default."""

_CHUNK = 50_000
"""Features per partition of a FeatureCollection or an iterable, by default."""

RECORD_SEPARATOR = b"\x1e"


def _frame(features: list[Any], where: str) -> Any:
    """A GeoDataFrame of GeoJSON features (or bare geometries: no properties)."""
    rows = []
    for k, feature in enumerate(features):
        if not isinstance(feature, dict):
            raise GeoJSONError(f"{where}, record {k}: expected a GeoJSON object")
        if feature.get("type") != "Feature":
            feature = {"type": "Feature", "properties": {}, "geometry": feature}
        rows.append(feature)
    if not rows:
        return geopandas.GeoDataFrame({"geometry": geopandas.GeoSeries([])})
    return geopandas.GeoDataFrame.from_features(rows)


def _records(data: bytes, separator: bytes) -> Iterator[bytes]:
    for text in data.split(separator):
        if text.strip():
            yield text


def _read_range(path: str, start: int, stop: int, separator: bytes) -> Any:
    """The records that start in bytes ``[start, stop)`` of the file: a range begins
    after the first separator at or after ``start - 1`` (unless it starts the file)
    and takes the record running past ``stop``."""
    with open(path, "rb") as file:
        if start > 0:
            file.seek(start - 1)
            head = file.read(stop - start + 1)
            cut = head.find(separator)
            if cut < 0:
                return _frame([], path)
            data = head[cut + 1 :]
        else:
            data = file.read(stop - start)
        if not data.endswith(separator):
            rest = bytearray()
            while True:
                block = file.read(1 << 16)
                if not block:
                    break
                cut = block.find(separator)
                if cut >= 0:
                    rest += block[:cut]
                    break
                rest += block
            data += bytes(rest)
    features = []
    for k, text in enumerate(_records(data, separator)):
        try:
            features.append(orjson.loads(text))
        except orjson.JSONDecodeError as error:
            raise GeoJSONError(
                f"{path}: bytes {start}..{stop}, record {k}: not valid JSON: {error}"
            ) from None
    return _frame(features, f"{path}: bytes {start}..{stop}")


def _kind(path: Path) -> str:
    if path.suffix.lower() in (".parquet", ".geoparquet"):
        return "parquet"
    with path.open("rb") as file:
        head = file.read(1 << 16).lstrip()
    if head.startswith(RECORD_SEPARATOR):
        return "sequence"
    first_line = head.split(b"\n", 1)[0]
    try:
        first = orjson.loads(first_line)
    except orjson.JSONDecodeError:
        return "text"
    return "text" if first.get("type") == "FeatureCollection" else "ndjson"


def read(path: str | os.PathLike[str], *, blocksize: int = BLOCKSIZE) -> Any:
    """A file as a dask-geopandas GeoDataFrame, read in chunks when its form allows.

    Parameters
    ----------
    path : str or path
        NDJSON (one Feature or geometry a line), an RFC 8142 text sequence, a
        GeoJSON text (a FeatureCollection is parsed whole), or GeoParquet
        (``.parquet``).
    blocksize : int
        Bytes per partition of NDJSON and text sequences.

    Raises
    ------
    GeoJSONError
        When a partition is computed: a record is not valid JSON (the message
        names the file, the byte range and the record).
    """
    file = Path(path)
    kind = _kind(file)
    if kind == "parquet":
        import dask_geopandas

        return dask_geopandas.read_parquet(str(file))
    if kind == "text":
        data = orjson.loads(file.read_bytes())
        members = data["features"] if data.get("type") == "FeatureCollection" else [data]
        return from_features(members)
    separator = RECORD_SEPARATOR if kind == "sequence" else b"\n"
    size = file.stat().st_size
    ranges = [(start, min(start + blocksize, size)) for start in range(0, max(size, 1), blocksize)]
    parts = [dask.delayed(_read_range)(str(file), a, b, separator) for a, b in ranges]
    meta = _read_range(str(file), 0, min(size, 1 << 16), separator).iloc[:0]
    return dd.from_delayed(parts, meta=meta, verify_meta=False)


def from_features(features: Iterable[Any], *, chunk: int = _CHUNK) -> Any:
    """An iterable of GeoJSON features as a dask-geopandas GeoDataFrame, ``chunk``
    features a partition (the iterable is consumed now, a chunk at a time).

    Examples
    --------
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]]}
    >>> layer = from_features(({"type": "Feature", "properties": {"k": k}, "geometry": square}
    ...                        for k in range(5)), chunk=2)
    >>> layer.npartitions, layer.compute()["k"].tolist()
    (3, [0, 1, 2, 3, 4])
    """
    iterator = iter(features)
    frames: list[Any] = []
    while batch := list(islice(iterator, chunk)):
        frames.append(_frame(batch, f"features {len(frames) * chunk}.."))
    if not frames:
        frames = [_frame([], "features")]
    meta = frames[0].iloc[:0]
    return dd.from_delayed([dask.delayed(f) for f in frames], meta=meta, verify_meta=False)


def _write(frame: Any, path: str) -> str:
    with open(path, "wb") as file:
        for _, row in frame.iterrows():
            properties = {k: _plain(v) for k, v in row.items() if k != frame.geometry.name}
            geometry = row[frame.geometry.name]
            feature = {
                "type": "Feature",
                "properties": properties,
                "geometry": None if geometry is None else geometry.__geo_interface__,
            }
            file.write(dumps(feature) + b"\n")
    return path


def _plain(value: Any) -> Any:
    """A cell as JSON takes it: NaN and NA as null, numpy scalars as Python ones."""
    if value is None:
        return None
    try:
        if value != value:  # NaN, NA
            return None
    except (TypeError, ValueError):
        pass
    return value.item() if hasattr(value, "item") else value


def to_files(result: Any, directory: str | os.PathLike[str]) -> list[str]:
    """Write each partition of a Dask GeoDataFrame as ``part-00000.ndjson`` (and so
    on) in ``directory``, computing the partitions as they are written.

    Returns the paths written.
    """
    folder = Path(directory)
    folder.mkdir(parents=True, exist_ok=True)
    tasks = [
        dask.delayed(_write)(part, str(folder / f"part-{k:05d}.ndjson"))
        for k, part in enumerate(result.to_delayed())
    ]
    (paths,) = dask.compute(tasks)
    return list(paths)
