"""What the commands share: options, reading inputs, writing outputs, errors.

Inputs are files or ``-`` (standard input, for at most one input of a
command) holding GeoJSON: one text (a Geometry, Feature or FeatureCollection),
an RFC 8142 text sequence (each text after a record separator, ``0x1E``), or
newline-delimited GeoJSON (one text a line). The form is recognized, not
declared.

Outputs go to ``-o FILE`` (``-``, standard output, by default): a layer as one
FeatureCollection, or with ``--seq`` as an RFC 8142 sequence, with
``--ndjson`` one Feature a line. Geometries are MultiPolygons with RFC 7946
winding (shells counter-clockwise, holes clockwise), 3D coordinates kept.

Errors are one line on standard error, ``geom: error: FILE: feature N, ...:
what is wrong``, with exit status 2 for bad input and 1 for anything else;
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
import orjson

import geom
from geom import layer
from geom.commands.progress import bar as progress_bar
from geom.errors import GeoJSONError, GeomError, InvalidGeometryError
from geom.io import dumps
from geom.layer import Feature

__all__ = [
    "Inputs",
    "Options",
    "bad_input",
    "fail",
    "fail_input",
    "progress_bar",
    "read_records",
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


def fail_input(error: GeoJSONError | InvalidGeometryError, name: str | None = None) -> NoReturn:
    """Exit 2 for a bad input, naming the file ``name`` it came from.

    One line on standard error: the message, or with ``--error-format json`` a JSON
    object ``{"error": message, "file": name, "kind": ..., "operand": ..., ...}``.
    """
    message = f"{name}: {error}" if name else str(error)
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


class Inputs:
    """Reads a command's inputs, allowing ``-`` (standard input) once."""

    def __init__(self) -> None:
        self._stdin_used = False

    def read(self, source: str) -> bytes:
        """The bytes of a file, or of standard input for ``-``."""
        if source == "-":
            if self._stdin_used:
                fail("only one input can be '-' (standard input)", 2)
            self._stdin_used = True
            return sys.stdin.buffer.read()
        try:
            with open(source, "rb") as file:
                return file.read()
        except OSError as error:
            fail(f"cannot read {source}: {error.strerror or error}", 2)

    def records(self, source: str) -> list[Any]:
        """The GeoJSON texts of an input (see :func:`read_records`)."""
        data = self.read(source)
        with bad_input(display_name(source)):
            return read_records(data)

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

    def shape(self, source: str, options: Options, label: str) -> geom.Shape:
        """An input read as one shape (all its features together), normalized."""
        name = display_name(source)
        obj = one_object(self.records(source))
        with bad_input(name):
            shape, message = layer.normalized_shape(
                obj, options.fill_rule, options.grid_size, label
            )
        if message is not None:
            warn(f"{name}: {message}")
        return shape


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
    if target == "-":
        stream = sys.stdout.buffer
        stream.write(data)
        stream.flush()
        return
    try:
        with open(target, "wb") as file:
            file.write(data)
    except OSError as error:
        fail(f"cannot write {target}: {error.strerror or error}", 1)


def write_features(
    target: str, features: Sequence[dict[str, Any]], stream: str | None, single: bool = False
) -> None:
    """Write GeoJSON Feature mappings as a collection, a sequence or lines.

    ``single``: one result, written as a bare Feature (not in a collection)
    unless a stream form is asked for.
    """
    if stream == "seq":
        data = b"".join(RECORD_SEPARATOR + dumps(feature) + b"\n" for feature in features)
    elif stream == "ndjson":
        data = b"".join(dumps(feature) + b"\n" for feature in features)
    elif single and len(features) == 1:
        data = dumps(features[0]) + b"\n"
    else:
        data = dumps({"type": "FeatureCollection", "features": list(features)}) + b"\n"
    write(target, data)


def write_layer(
    target: str, features: Sequence[Feature], stream: str | None, precision: int | None
) -> None:
    """Write a layer (results) in the form the options ask for; rings that collapse at
    ``precision`` are reported on standard error."""
    with relay_warnings():
        written = [layer.feature_geojson(f, precision) for f in features]
    write_features(target, written, stream)


# --------------------------------------------------------------------------- options


@dataclass(frozen=True, slots=True)
class Options:
    """The shared options of a command, gathered by :func:`shared_options`."""

    output: str = "-"
    fill_rule: str | None = None
    grid_size: float | None = None
    precision: int | None = None
    stream: str | None = None  # None (a collection, or one Feature), "seq" or "ndjson"

    def write_layer(self, features: Sequence[Feature]) -> None:
        """Write result features to the output in the form asked for."""
        write_layer(self.output, features, self.stream, self.precision)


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
        "stream",
        flag_value="seq",
        default=None,
        help="Write an RFC 8142 GeoJSON text sequence of Features.",
    ),
    click.option(
        "--ndjson",
        "stream",
        flag_value="ndjson",
        help="Write newline-delimited GeoJSON: one Feature a line.",
    ),
]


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
        *(["precision", "stream"] if stream else []),
    ]

    def decorate(function: F) -> F:
        @functools.wraps(function)
        def callback(**kwargs: Any) -> Any:
            fields = {name: kwargs.pop(name) for name in names}
            return function(options=Options(**fields), **kwargs)

        wrapped: Any = callback
        for decorator in reversed(decorators):
            wrapped = decorator(wrapped)
        return wrapped  # type: ignore[no-any-return]

    return decorate
