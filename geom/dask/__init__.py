"""geom on Dask: overlay and dissolve of layers larger than one process or machine.

Requires ``pip install 'geom[dask]'`` (dask, distributed, dask-geopandas).

Operations (lazy until ``.compute()``; see :mod:`geom.dask.operations` for the
border rules that make them exact):

:func:`overlay`, :func:`dissolve`
    take dask-geopandas GeoDataFrames and return one, with the answer of
    :func:`geom.overlay` / :func:`geom.dissolve` on the whole layers;
:func:`union_all`
    a Delayed :class:`geom.Shape`;
:func:`clip`, :func:`erase`
    each feature intersected with, or minus, one shape.

Inputs (:mod:`geom.dask.sources`): :func:`read` cuts NDJSON and GeoJSON text
sequences into byte ranges and reads GeoParquet; :func:`from_features` chunks
an iterable of features; :func:`to_files` writes one NDJSON file per partition.

The layers are partitioned spatially (:mod:`geom.dask.partition`: Hilbert order
of box centres, partitions with known boxes), and only partitions whose boxes
meet are joined. Dask's scheduler runs the tasks: its default (threads; the
kernel computes without the GIL) or a ``distributed.Client`` when one exists.

Examples
--------
>>> import geopandas
>>> import geom.dask
>>> from shapely.geometry import box
>>> frame = geopandas.GeoDataFrame(
...     {"zone": ["a", "a"]}, geometry=[box(0, 0, 1, 1), box(1, 0, 2, 1)])
>>> geom.dask.dissolve(frame, by="zone").compute().area.tolist()
[2.0]
"""

from __future__ import annotations

from geom.dask.operations import clip, dissolve, erase, overlay, union_all
from geom.dask.partition import Partitioned, spatial
from geom.dask.sources import from_features, read, to_files

__all__ = [
    "Partitioned",
    "clip",
    "dissolve",
    "erase",
    "from_features",
    "overlay",
    "read",
    "spatial",
    "to_files",
    "union_all",
]
