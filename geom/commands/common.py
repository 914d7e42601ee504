"""What the commands share: options, reading inputs, writing outputs, errors.

Inputs are files or ``-`` (standard input, for at most one input of a
command) holding GeoJSON: one text (a Geometry, Feature or FeatureCollection),
an RFC 8142 text sequence (each text after a record separator, ``0x1E``), or
newline-delimited GeoJSON (one text a line). The form is recognized, not
declared. Shapefile, GeoPackage, FlatGeobuf and GeoParquet files (by their
suffix) are read and written through :mod:`geom.formats`.

Outputs go to ``-o FILE`` (``-``, standard output, by default): a layer as one
FeatureCollection, or with ``--seq`` as an RFC 8142 sequence, with
``--ndjson`` one Feature a line. Geometries are MultiPolygons with RFC 7946
winding (shells counter-clockwise, holes clockwise), 3D coordinates kept.

Errors are one line on standard error, ``geom: error: FILE: feature N, ...:
what is wrong`` (in every command, also those that read a file as one shape:
:mod:`geom.commands.locations`), with exit status 2 for bad input and 1 for
anything else;
warnings (rings that bound nothing) are ``geom: warning: ...`` lines. With
``geom --error-format json`` a bad-input error is one JSON object instead, with
the message, the file and the error's fields (``kind``, ``operand``,
``polygon``, ``ring``, ``vertex``, ``path``; see :mod:`geom.errors`).
"""

from __future__ import annotations

import contextlib
import functools
import sys
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any, NoReturn, TypeVar

import click
import cligj
import orjson

import geom
from geom import formats, layer
from geom.commands.locations import feature_location
from geom.errors import GeoJSONError, GeomError, InvalidGeometryError, operand_position
from geom.io import dumps
from geom.layer import Feature

__all__ = [
    "Inputs",
    "Options",
    "bad_input",
    "compute",
    "fail",
    "fail_input",
    "progress_bar",
    "relay_warnings",
    "shared_options",
    "warn",
    "write",
    "write_layer",
]

F = TypeVar("F", bound=Callable[..., Any])

RECORD_SEPARATOR = b"\x1e"


def fail(message: str, code: int) -> NoReturn:
    """Print ``geom: error: message`` (on one line) to standard error and exit."""
    click.echo(f"geom: error: {' '.join(message.split())}", err=True)
    sys.exit(code)


ERROR_FORMATS = ("text", "json")


def fail_input(
    error: GeoJSONError | InvalidGeometryError,
    name: str | None = None,
    text: str | None = None,
) -> NoReturn:
    """Exit 2 for a bad input, naming the file ``name`` it came from.

    One line on standard error: the message (``text`` instead of the error's
    own, where the command words the location itself), or with
    ``--error-format json`` a JSON object ``{"error": message, "file": name,
    "kind": ..., "operand": ..., ...}``.
    """
    text = str(error) if text is None else text
    message = f"{name}: {text}" if name else text
    context = click.get_current_context(silent=True)
    if context is not None and context.find_root().params.get("error_format") == "json":
        record = {"error": message, "file": name, **error.fields()}
        click.echo(orjson.dumps(record).decode(), err=True)
        sys.exit(2)
    fail(message, 2)


def warn(message: str) -> None:
    """Print ``geom: warning: message`` (on one line) to standard error."""
    click.echo(f"geom: warning: {' '.join(message.split())}", err=True)


def display_name(source: str) -> str:
    """How messages name an input: the path, or ``<stdin>`` for ``-``."""
    return "<stdin>" if source == "-" else source


@contextlib.contextmanager
def bad_input(name: str | None = None) -> Iterator[None]:
    """Turn geom's errors into the CLI's: bad input exits 2, the rest 1.

    ``name`` (a file) prefixes the message of bad-input errors. ``ValueError``
    from the layer operations (an unknown property, say) is bad input too.
    """
    prefix = f"{name}: " if name else ""
    try:
        yield
    except (GeoJSONError, InvalidGeometryError) as error:
        fail_input(error, name)
    except GeomError as error:
        fail(str(error), 1)
    except ValueError as error:
        fail(f"{prefix}{error}", 2)


@contextlib.contextmanager
def relay_warnings(name: str | None = None) -> Iterator[None]:
    """Print geom's warnings (degenerate rings) to standard error, after the work."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", geom.DegenerateGeometryWarning)
        yield
    for warning in caught:
        warn(f"{name}: {warning.message}" if name else str(warning.message))


def is_terminal() -> bool:
    """Whether standard error is a terminal (where a progress bar is shown)."""
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):  # closed or replaced by something without isatty
        return False


@contextlib.contextmanager
def progress_bar(label: str) -> Iterator[Callable[[int, int], None] | None]:
    """A ``(done, total)`` callback drawing a :func:`click.progressbar` on standard error
    when it is a terminal; ``None`` otherwise (a pipe, a log file, a test).

    Examples
    --------
    >>> with progress_bar("dissolve") as step:  # standard error is no terminal here
    ...     step is None
    True
    """
    if not is_terminal():
        yield None
        return
    with contextlib.ExitStack() as stack:
        shown = [0]
        bars: list[Any] = []

        def step(done: int, total: int) -> None:
            if not bars:  # the total is known at the first step
                bar = click.progressbar(length=total, label=label, file=sys.stderr)
                bars.append(stack.enter_context(bar))
            bars[0].update(done - shown[0])
            shown[0] = done

        yield step


class Inputs:
    """Reads a command's inputs, allowing ``-`` (standard input) once.

    Remembers the first ``crs`` member an input has (:attr:`crs`, with the
    input it came from), so that the output can keep it.
    """

    def __init__(self) -> None:
        self._stdin_used = False
        self.crs: Any = None
        self.crs_source: str | None = None

    def read(self, source: str) -> bytes:
        """The bytes of a file, or of standard input for ``-``."""
        if source == "-":
            if self._stdin_used:
                fail("only one input can be '-' (standard input)", 2)
            self._stdin_used = True
        try:
            with click.open_file(source, "rb") as file:
                data: bytes = file.read()
                return data
        except OSError as error:
            fail(f"cannot read {source}: {error.strerror or error}", 2)

    def records(self, source: str) -> list[Any]:
        """The GeoJSON texts of an input (see :func:`geom.formats.read_records`); a
        Shapefile, GeoPackage, FlatGeobuf or GeoParquet file is one FeatureCollection."""
        name = display_name(source)
        kind = formats.format_of(source)
        if kind == "GeoJSON":
            data = self.read(source)
            with bad_input(name):
                records = formats.read_records(data)
        else:
            try:
                records = formats.read_layer(source)
            except formats.FormatsMissingError as error:
                fail(f"{name}: {error}", 1)
            except OSError as error:
                fail(f"cannot read {source}: {error.strerror or error}", 2)
            except (GeoJSONError, InvalidGeometryError) as error:
                fail_input(error, name)
            except Exception as error:  # GDAL's own errors (a corrupt file, say)
                fail(f"cannot read {source}: {' '.join(str(error).split())}", 2)
        for record in records:
            if self.crs is None and isinstance(record, dict) and record.get("crs") is not None:
                self.crs, self.crs_source = record["crs"], name
        return records

    def features(self, source: str, options: Options) -> list[Feature]:
        """The features of an input, as read (not normalized)."""
        records = self.records(source)
        with bad_input(display_name(source)):
            return layer.read_features(records, options.fill_rule)

    def layer(self, source: str, options: Options) -> list[Feature]:
        """The normalized features of an input, degenerate rings reported as warnings."""
        name = display_name(source)
        features = self.features(source, options)
        with bad_input(name), progress_bar(f"reading {name}") as step:
            features, messages = layer.normalized(features, options.grid_size, step)
        for message in messages:
            warn(f"{name}: {message}")
        return features

    def objects(self, sources: Sequence[str]) -> list[WholeFile]:
        """Inputs read as one GeoJSON object each (all read before any is parsed)."""
        return [WholeFile(source, self.records(source)) for source in sources]

    def normalized_shape(self, source: str, options: Options) -> geom.Shape:
        """An input read as one shape and normalized, dropped rings reported as warnings."""
        (whole,) = self.objects([source])
        outcome = compute(
            [whole],
            options,
            lambda: geom.union_all_outcome(
                [whole.object], fill_rule=options.fill_rule, grid_size=options.grid_size
            ),
        )
        return outcome.shape


@dataclass(frozen=True, slots=True)
class WholeFile:
    """An input read as one operand: its source and GeoJSON records."""

    source: str
    records: list[Any]

    @property
    def object(self) -> Any:
        """The records as one GeoJSON object (see :func:`one_object`)."""
        return one_object(self.records)

    @property
    def name(self) -> str:
        """How messages name the input."""
        return display_name(self.source)


def compute(
    inputs: Sequence[WholeFile], options: Options, run: Callable[[], geom.Outcome]
) -> geom.Outcome:
    """Run an operation on whole-file operands, its errors and dropped rings located as
    ``FILE: feature N, polygon p, ring r ...`` (see :mod:`geom.commands.locations`).

    ``inputs`` are the operands in the order the operation names them (``a``,
    ``b``, or positions). The error's fields stay those of the operation (the
    operand, and the polygon and path in it), as Python and HTTP report them;
    the message says the place as every command says it.
    """
    shapes: dict[int, geom.Shape | None] = {}

    def shape_of(position: int) -> geom.Shape | None:
        if position not in shapes:
            try:
                shapes[position] = geom.shape(
                    inputs[position].object, fill_rule=options.fill_rule, on_degenerate="ignore"
                )
            except (GeoJSONError, InvalidGeometryError):
                shapes[position] = None
        return shapes[position]

    def where(
        operand: Any, polygon: int | None, ring: int | None, vertex: int | None
    ) -> tuple[str | None, str | None]:
        position = operand_position(operand)
        if position is None or not 0 <= position < len(inputs):
            return None, None
        shape = shape_of(position)
        if shape is None:
            return inputs[position].name, None
        paths = shape.input_layout.polygon_paths
        return inputs[position].name, feature_location(paths, polygon, ring, vertex)

    try:
        outcome = run()
    except (GeoJSONError, InvalidGeometryError) as error:
        fail_input(error, *_feature_message(error, inputs, options, where))
    except GeomError as error:
        fail(str(error), 1)
    warning = outcome.degenerate_warning()
    if warning is not None:
        reason = str(warning).split(" contributed nothing: ")[0]
        total = len(outcome.degenerate_rings())
        dropped: dict[int | None, tuple[str | None, list[str]]] = {}
        for ring in outcome.degenerate_rings():
            name, location = where(ring.operand, ring.polygon, ring.ring, None)
            entry = dropped.setdefault(operand_position(ring.operand), (name, []))
            entry[1].append(location or ring.location())
        for name, locations in dropped.values():
            # the count and noun of the core's wording, for this input's rings
            head = reason.replace(f"{total} ", f"{len(locations)} ", 1)
            if len(locations) == 1:
                head = head.replace(" rings ", " ring ", 1)
            text = f"{head} contributed nothing: {'; '.join(locations)}"
            warn(f"{name}: {text}" if name else text)
    return outcome


def _feature_message(
    error: GeoJSONError | InvalidGeometryError,
    inputs: Sequence[WholeFile],
    options: Options,
    where: Callable[..., tuple[str | None, str | None]],
) -> tuple[str | None, str | None]:
    """The file an operation's error is in, and its message in the layer's wording.

    A feature that is bad on its own is reported as the layer commands report it
    (its features read one by one find the same, first, problem); an error of
    the whole file (a coordinate too large for the grid, features on two
    planes) is placed by the polygon's path.
    """
    position = operand_position(error.operand)
    if position is None or not 0 <= position < len(inputs):
        return None, None
    try:
        layer.read_features(inputs[position].records, options.fill_rule)
    except (GeoJSONError, InvalidGeometryError) as found:
        return inputs[position].name, str(found)
    fields = error.fields()
    name, location = where(error.operand, fields["polygon"], fields["ring"], fields["vertex"])
    if location is None:
        return name, None
    return name, f"{location}: {error.reason}"


def one_object(records: Sequence[Any]) -> Any:
    """The records of a stream as one GeoJSON object (one shape): a FeatureCollection."""
    if len(records) == 1:
        return records[0]
    features = [
        record
        if isinstance(record, dict) and record.get("type") == "Feature"
        else {"type": "Feature", "properties": None, "geometry": record}
        for record in records
    ]
    return {"type": "FeatureCollection", "features": features}


def write(target: str, data: bytes) -> None:
    """Write bytes to a file, or to standard output for ``-``."""
    try:
        with click.open_file(target, "wb") as file:
            file.write(data)
            file.flush()
    except OSError as error:
        fail(f"cannot write {target}: {error.strerror or error}", 1)


@dataclass(frozen=True, slots=True)
class Crs:
    """The coordinate system an output keeps: a GeoJSON ``crs`` member and the input
    it was read from (``member`` None: RFC 7946's WGS 84 longitude/latitude)."""

    member: Any = None
    source: str | None = None

    @staticmethod
    def of(inputs: Inputs) -> Crs:
        """The first ``crs`` member the inputs had."""
        return Crs(inputs.crs, inputs.crs_source)


def write_features(
    target: str,
    features: Sequence[dict[str, Any]],
    stream: str | None,
    single: bool = False,
    crs: Crs = Crs(),
) -> None:
    """Write GeoJSON Feature mappings as a collection, a sequence or lines, or to a
    Shapefile, GeoPackage, FlatGeobuf or GeoParquet file when ``target`` says so.

    ``single``: one result, written as a bare Feature (not in a collection)
    unless a stream form is asked for. ``crs`` is kept as the collection's
    ``crs`` member (or the file's CRS), with a warning when it makes the output
    other than RFC 7946 GeoJSON; a stream or a bare Feature, which have no
    place for it, warn that it is left out.
    """
    kind = formats.format_of(target)
    if kind != "GeoJSON":
        if stream is not None:
            fail(f"--{stream} writes GeoJSON, not {kind} ({target})", 2)
        try:
            formats.write_layer(target, features, crs.member)
        except formats.FormatsMissingError as error:
            fail(str(error), 1)
        except OSError as error:
            fail(f"cannot write {target}: {error.strerror or error}", 1)
        return
    collection = not (stream or (single and len(features) == 1))
    if crs.member is not None:
        name = formats.crs_name(crs.member) or orjson.dumps(crs.member).decode()
        if not collection:
            warn(f"{crs.source}: crs {name} not written: a Feature or a stream has no crs member")
        elif not formats.is_wgs84(crs.member):
            warn(
                f"{crs.source}: crs {name} kept in the output, which is therefore not "
                "RFC 7946 GeoJSON (WGS 84 longitude/latitude, no crs member)"
            )
    if stream == "seq":
        data = b"".join(RECORD_SEPARATOR + dumps(feature) + b"\n" for feature in features)
    elif stream == "ndjson":
        data = b"".join(dumps(feature) + b"\n" for feature in features)
    elif not collection:
        data = dumps(features[0]) + b"\n"
    else:
        out: dict[str, Any] = {"type": "FeatureCollection"}
        if crs.member is not None:
            out["crs"] = crs.member
        out["features"] = list(features)
        data = dumps(out) + b"\n"
    write(target, data)


def write_layer(
    target: str,
    features: Sequence[Feature],
    stream: str | None,
    precision: int | None,
    crs: Crs = Crs(),
) -> None:
    """Write a layer (results) in the form the options ask for; rings that collapse at
    ``precision`` are reported on standard error."""
    with relay_warnings():
        written = [layer.feature_geojson(f, precision) for f in features]
    write_features(target, written, stream, crs=crs)


# --------------------------------------------------------------------------- options


@dataclass(frozen=True, slots=True)
class Options:
    """The shared options of a command, gathered by :func:`shared_options`."""

    output: str = "-"
    fill_rule: str | None = None
    grid_size: float | None = None
    precision: int | None = None
    stream: str | None = None  # None (a collection, or one Feature), "seq" or "ndjson"

    def write_layer(self, features: Sequence[Feature], crs: Crs = Crs()) -> None:
        """Write result features to the output in the form asked for."""
        write_layer(self.output, features, self.stream, self.precision, crs)


_OUTPUT = click.option(
    "-o",
    "--output",
    default="-",
    metavar="FILE",
    help="Write the result here ('-' = standard output, the default).",
)
_GEOMETRY = [
    click.option(
        "--fill-rule",
        type=click.Choice(geom.FILL_RULES),
        default=None,
        help="Read the inputs' rings with this fill rule (default: polygon structure).",
    ),
    click.option(
        "--grid-size",
        type=click.FloatRange(min=0, min_open=True),
        default=None,
        help="Spacing of the integer grid (default: fitted to the inputs).",
    ),
]
_STREAM = [
    click.option(
        "--precision",
        type=click.IntRange(min=0, max=17),
        default=None,
        metavar="N",
        help="Compute the output on the grid 10^-N and write that (valid as written).",
    ),
    click.option(
        "--seq",
        is_flag=True,
        help="Write an RFC 8142 GeoJSON text sequence of Features (fio's --rs is the same).",
    ),
    cligj.use_rs_opt,
    click.option(
        "--ndjson",
        is_flag=True,
        help="Write newline-delimited GeoJSON: one Feature a line.",
    ),
]


def _stream(seq: bool, use_rs: bool, ndjson: bool) -> str | None:
    """The stream form the flags ask for; both forms at once is a usage error."""
    if (seq or use_rs) and ndjson:
        raise click.UsageError("--seq and --ndjson are two forms of output: give one")
    if seq or use_rs:
        return "seq"
    return "ndjson" if ndjson else None


def shared_options(*, output: bool = True, stream: bool = True) -> Callable[[F], F]:
    """Add the shared options to a command; its callback gets them as ``options``.

    ``--fill-rule`` and ``--grid-size`` always; ``-o/--output`` unless
    ``output=False``; ``--precision``, ``--seq`` and ``--ndjson`` unless
    ``stream=False`` (Fiona ``fio`` style: one definition, every command).
    """
    decorators = [*([_OUTPUT] if output else []), *_GEOMETRY, *(_STREAM if stream else [])]
    names = [
        *(["output"] if output else []),
        "fill_rule",
        "grid_size",
        *(["precision"] if stream else []),
    ]

    def decorate(function: F) -> F:
        @functools.wraps(function)
        def callback(**kwargs: Any) -> Any:
            fields = {name: kwargs.pop(name) for name in names}
            if stream:
                flags = (kwargs.pop(name) for name in ("seq", "use_rs", "ndjson"))
                fields["stream"] = _stream(*flags)
            return function(options=Options(**fields), **kwargs)

        wrapped: Any = callback
        for decorator in reversed(decorators):
            wrapped = decorator(wrapped)
        return wrapped  # type: ignore[no-any-return]

    return decorate
