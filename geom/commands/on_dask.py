"""``--dask``, ``--scheduler`` and ``--partitions``: running ``dissolve`` and ``overlay``
on Dask (:mod:`geom.dask`).

With ``--dask`` the inputs are read in chunks (NDJSON and GeoJSON text sequences
by byte ranges, GeoParquet by row groups; a FeatureCollection whole), cut into
``--partitions`` spatial partitions, and computed by Dask's local scheduler
(threads), or by the ``distributed`` scheduler at ``--scheduler ADDRESS``. The
progress bar on standard error is Dask's own (``dask.diagnostics.ProgressBar``
locally, ``distributed.progress`` on a cluster). ``--fill-rule`` and
``--grid-size`` do not apply there: polygons are read with polygon structure on
grids fitted to each operation.

::

    geom dissolve big.ndjson --by zone --dask --scheduler tcp://10.0.0.5:8786 --partitions 64
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable
from typing import Any, TypeVar

import click

from geom import layer
from geom.commands.common import Options, fail

__all__ = ["check", "compute", "dask_options", "features_of", "modules", "read"]

F = TypeVar("F", bound=Callable[..., Any])


def dask_options(function: F) -> F:
    """Add ``--dask``, ``--scheduler`` and ``--partitions`` to a command."""
    options = [
        click.option("--dask", "use_dask", is_flag=True, help="Compute on Dask (geom[dask])."),
        click.option(
            "--scheduler",
            metavar="ADDRESS",
            default=None,
            help="A distributed scheduler (tcp://HOST:PORT) for --dask; default: local threads.",
        ),
        click.option(
            "--partitions",
            type=click.IntRange(min=1),
            default=None,
            metavar="N",
            help="Spatial partitions of each input with --dask (default: one per chunk read).",
        ),
    ]
    for option in reversed(options):
        function = option(function)
    return function


def modules() -> Any:
    """``geom.dask``, or a one-line error when its extra is not installed."""
    try:
        import geom.dask as on_dask
    except ImportError as error:
        fail(f"--dask needs geom[dask] (pip install 'geom[dask]'): {error}", 2)
    return on_dask


def check(options: Options, scheduler: str | None, partitions: int | None, used: bool) -> None:
    """Refuse the options that do not go with (or without) ``--dask``, as usage errors."""
    if not used:
        if scheduler is not None or partitions is not None:
            raise click.UsageError("--scheduler and --partitions go with --dask")
        return
    if options.fill_rule is not None or options.grid_size is not None:
        raise click.UsageError(
            "--dask reads polygon structure on fitted grids: no --fill-rule or --grid-size"
        )


def read(source: str) -> Any:
    """An input file as a lazy Dask layer."""
    if source == "-":
        raise click.UsageError("--dask reads files, not standard input")
    try:
        with open(source, "rb"):
            pass
    except OSError as error:
        fail(f"cannot read {source}: {error.strerror or error}", 2)
    return modules().read(source)


@contextlib.contextmanager
def _client(scheduler: str) -> Any:
    """A distributed Client for the address (the default scheduler while it lives)."""
    import distributed

    try:
        client = distributed.Client(scheduler, timeout=10)
    except OSError as error:
        fail(f"cannot reach the scheduler at {scheduler}: {error}", 1)
    with client:
        yield client


def compute(build: Callable[[], Any], scheduler: str | None) -> Any:
    """Build the lazy result (inside the scheduler's client, so that the partitioning
    pass runs there too) and compute it with Dask's progress bar on standard error."""
    if scheduler is None:
        import dask
        from dask.diagnostics import ProgressBar

        # threads, even where a distributed Client is the default: the option says local
        with dask.config.set(scheduler="threads"):
            lazy = build()
            with ProgressBar(out=sys.stderr):
                return lazy.compute()
    with _client(scheduler) as client:
        lazy = build()
        import distributed

        future = client.compute(lazy)
        with contextlib.redirect_stdout(sys.stderr):  # its text bar writes to stdout
            distributed.progress(future)
        click.echo("", err=True)
        return future.result()


def features_of(frame: Any) -> list[layer.Feature]:
    """A computed GeoDataFrame as result features (nulls for missing values; a float
    column of whole numbers, which is what pandas makes of an integer column with
    nulls, as integers)."""
    from geom import dataframes

    name = frame.geometry.name
    data = frame.drop(columns=name)
    for column in data.columns:
        values = data[column]
        # pandas makes an integer column float where it adds nulls (overlay's other side):
        # write its numbers as the integers they were
        if values.dtype.kind == "f" and (values.dropna() % 1 == 0).all():
            data[column] = values.astype("Int64")
    data = data.astype(object)
    data = data.where(data.notna(), None)
    shapes = dataframes.from_geometries(frame.geometry)
    records = data.to_dict("records")
    features = [
        layer.Feature(k, shape, {str(c): v for c, v in record.items()})
        for k, (shape, record) in enumerate(zip(shapes, records, strict=True))
    ]
    normalized, _ = layer.normalized(features)  # valid already: this orients and packs
    return normalized
