"""SVG path data: reading every command of SVG 1.1/2 (``M L H V C S Q T A Z``,
absolute and relative, implicit repeats, compact numbers such as ``1.5.5`` and
``1e-3``, arc flags without separators), the same commands as JSON, and writing
a curved shape back.

Examples
--------
>>> shape = read("M0 0h10v10H0z")
>>> shape.signed_area(), len(shape.all_segments())
(100.0, 4)
>>> read("M0,0 L1.5.5").all_segments()[0].end.tolist()
[1.5, 0.5]
>>> read("M 0 0 L 1 x")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
geom.curves.svg.PathDataError: path data at offset 10 ('x'): expected a number
>>> write(read("M0 0 Q 1 2 2 0 Z"))
'M0 0Q1 2 2 0Z'
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from geom.curves.arc import Arc
from geom.curves.bezier import Bezier, CubicBezier, Line, QuadraticBezier
from geom.curves.points import to_float
from geom.curves.shape import CurvedShape, Segment, Subpath, segment_end
from geom.errors import GeoJSONError

__all__ = ["ARITY", "Command", "PathDataError", "commands", "read", "read_json", "write"]

ARITY = {"M": 2, "L": 2, "H": 1, "V": 1, "C": 6, "S": 4, "Q": 4, "T": 2, "A": 7, "Z": 0}
"""How many numbers each command takes (its implicit repeats take as many again)."""

_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_SEPARATORS = re.compile(r"[ \t\n\r\f,]*")
_NO_MOVETO = "path data must start with a moveto (M or m)"


class PathDataError(GeoJSONError):
    """Path data geom cannot read; ``offset`` is the character (or JSON item) at fault.

    A :class:`~geom.errors.GeoJSONError`, so every front-end reports it as it
    reports malformed GeoJSON.

    Examples
    --------
    >>> error = PathDataError("expected a command", offset=0, text="x")
    >>> error.offset, str(error)
    (0, "path data at offset 0 ('x'): expected a command")
    """

    def __init__(
        self,
        reason: str,
        *,
        offset: int,
        text: str = "",
        path: Sequence[str | int] = (),
        operand: Any = None,
    ) -> None:
        where = f"path data at offset {offset}" + (f" ({text!r})" if text else "")
        super().__init__(f"{where}: {reason}", path=path, operand=operand)
        self.offset = offset


@dataclass(frozen=True, slots=True)
class Command:
    """One command with its numbers, as read (``letter`` keeps its case).

    Examples
    --------
    >>> next(commands("m1 2 3 4"))
    Command(letter='m', numbers=(1.0, 2.0), offset=0)
    """

    letter: str
    numbers: tuple[float, ...]
    offset: int


def _skip(text: str, i: int) -> int:
    return _SEPARATORS.match(text, i).end()  # type: ignore[union-attr]  # matches always


def _near(text: str, i: int) -> str:
    return text[i : i + 8] if i < len(text) else ""


def commands(text: str) -> Iterator[Command]:
    """The commands of path data, implicit repeats made explicit.

    A repeat of ``M``/``m`` is ``L``/``l``, as SVG says.

    Examples
    --------
    >>> [c.letter for c in commands("M0 0 1 1 2 2")]
    ['M', 'L', 'L']
    >>> [c.numbers for c in commands("M0 0a1 1 0 01 2 2")][1]
    (1.0, 1.0, 0.0, 0.0, 1.0, 2.0, 2.0)
    """
    i = _skip(text, 0)
    letter = None
    while i < len(text):
        start = i
        if text[i].upper() in ARITY:
            if letter is None and text[i] not in "Mm":
                raise PathDataError(_NO_MOVETO, offset=i, text=_near(text, i))
            letter = text[i]
            i += 1
        elif letter is None:
            raise PathDataError(_NO_MOVETO, offset=i, text=_near(text, i))
        upper = letter.upper()
        numbers: list[float] = []
        for k in range(ARITY[upper]):
            i = _skip(text, i)
            if upper == "A" and k in (3, 4):
                if i >= len(text) or text[i] not in "01":
                    raise PathDataError(
                        "expected an arc flag (0 or 1)", offset=i, text=_near(text, i)
                    )
                numbers.append(float(text[i]))
                i += 1
                continue
            match = _NUMBER.match(text, i)
            if match is None:
                raise PathDataError("expected a number", offset=i, text=_near(text, i))
            value = float(match.group())
            if not math.isfinite(value):
                raise PathDataError("numbers must be finite", offset=i, text=_near(text, i))
            numbers.append(value)
            i = match.end()
        yield Command(letter, tuple(numbers), start)
        if letter == "M":
            letter = "L"
        elif letter == "m":
            letter = "l"
        i = _skip(text, i)
        if upper == "Z" and i < len(text) and text[i].upper() not in ARITY:
            raise PathDataError("expected a command after Z", offset=i, text=_near(text, i))


def _json_commands(data: Any) -> Iterator[Command]:
    if not isinstance(data, list | tuple):
        raise PathDataError("expected a list of segments", offset=0)
    for index, item in enumerate(data):
        if not (isinstance(item, list | tuple) and item and isinstance(item[0], str)):
            raise PathDataError("a segment is [command, numbers...]", offset=index, path=[index])
        letter = item[0]
        if len(letter) != 1 or letter.upper() not in ARITY:
            raise PathDataError(f"unknown command {letter!r}", offset=index, path=[index])
        if index == 0 and letter not in "Mm":
            raise PathDataError("a path must start with M or m", offset=0, path=[0])
        numbers = item[1:]
        if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in numbers):
            raise PathDataError("segment numbers must be numbers", offset=index, path=[index])
        arity = ARITY[letter.upper()]
        if (arity == 0 and numbers) or (arity and (not numbers or len(numbers) % arity)):
            raise PathDataError(
                f"{letter} takes {arity} numbers (or a multiple), got {len(numbers)}",
                offset=index,
                path=[index],
            )
        for k in range(0, max(len(numbers), 1), max(arity, 1)):
            repeat = letter if k == 0 or letter not in "Mm" else ("L" if letter == "M" else "l")
            yield Command(repeat, tuple(float(v) for v in numbers[k : k + arity]), index)


class _Builder:
    """The SVG path state machine: current point, subpath start, last control point."""

    def __init__(self) -> None:
        self.subpaths: list[Subpath] = []
        self.current: list[Segment] = []
        self.point = np.zeros(2)
        self.start = np.zeros(2)
        self.control: np.ndarray | None = None
        self.last = ""

    def finish(self, closed: bool) -> None:
        if self.current:
            self.subpaths.append(Subpath(self.current, closed))
        self.current = []

    def add(self, segment: Segment) -> None:
        self.current.append(segment)
        self.point = segment_end(segment)

    def run(self, command: Command) -> None:
        letter, n = command.letter, np.array(command.numbers, dtype=np.float64)
        if not np.isfinite(n).all():
            raise PathDataError("numbers must be finite", offset=command.offset)
        upper, relative = letter.upper(), letter.islower()
        base = self.point if relative else np.zeros(2)
        control = None
        if upper == "M":
            self.finish(False)
            self.point = self.start = base + n
        elif upper == "Z":
            self.finish(True)
            self.point = self.start.copy()
        elif upper in "LHV":
            if upper == "H":
                end = np.array([n[0] + (self.point[0] if relative else 0), self.point[1]])
            elif upper == "V":
                end = np.array([self.point[0], n[0] + (self.point[1] if relative else 0)])
            else:
                end = base + n
            self.add(Line(np.array([self.point, end])))
        elif upper in "CS":
            if upper == "C":
                c1, c2, end = base + n[0:2], base + n[2:4], base + n[4:6]
            else:
                c1 = self._reflected("CS")
                c2, end = base + n[0:2], base + n[2:4]
            self.add(CubicBezier(np.array([self.point, c1, c2, end])))
            control = c2
        elif upper in "QT":
            if upper == "Q":
                c1, end = base + n[0:2], base + n[2:4]
            else:
                c1, end = self._reflected("QT"), base + n[0:2]
            self.add(QuadraticBezier(np.array([self.point, c1, end])))
            control = c1
        else:  # A
            end = base + n[5:7]
            self.add(Arc.from_svg(self.point, end, n[0], n[1], n[2], bool(n[3]), bool(n[4])))
        self.control = control
        self.last = upper

    def _reflected(self, family: str) -> np.ndarray:
        # S and T mirror the previous control point when the previous command was
        # of their kind; otherwise the control point is the current point
        if self.control is not None and self.last in family:
            return np.asarray(2 * self.point - self.control)
        return self.point.copy()


def _build(stream: Iterator[Command]) -> CurvedShape:
    builder = _Builder()
    for command in stream:
        builder.run(command)
    builder.finish(False)
    return CurvedShape(builder.subpaths)


def read(text: str, fill_rule: str = "nonzero") -> CurvedShape:
    """The curved shape of SVG path data ``text``.

    Raises :class:`PathDataError` (a ``ValueError``) with the character offset
    of the first thing it cannot read.

    Examples
    --------
    >>> import math
    >>> disc = read("M 1 0 A 1 1 0 0 1 -1 0 A 1 1 0 0 1 1 0 Z")
    >>> round(disc.signed_area() / math.pi, 12)
    1.0
    """
    if not isinstance(text, str):
        raise PathDataError(f"path data must be a string, got {type(text).__name__}", offset=0)
    shape = _build(commands(text))
    return CurvedShape(shape.subpaths, fill_rule)


def read_json(data: Any, fill_rule: str = "nonzero") -> CurvedShape:
    """The curved shape of a JSON list of segments, ``[["M", 0, 0], ["C", ...], ["Z"]]``.

    Each item is an SVG command letter and its numbers; errors give the item's
    index as ``offset`` (and ``path``).

    Examples
    --------
    >>> read_json([["M", 0, 0], ["L", 4, 0, 4, 3], ["Z"]]).signed_area()
    6.0
    """
    shape = _build(_json_commands(data))
    return CurvedShape(shape.subpaths, fill_rule)


def _number(value: float, precision: int | None) -> str:
    if precision is not None:
        value = round(value, precision)
    text = repr(float(value))
    if text.endswith(".0"):
        text = text[:-2]
    return "0" if text == "-0" else text


def _join(values: Any, precision: int | None) -> str:
    return " ".join(_number(float(v), precision) for v in values)


def write(shape: CurvedShape, precision: int | None = None) -> str:
    """SVG path data for ``shape``: ``M``, then ``L``/``Q``/``C``/``A`` per segment, ``Z``.

    Arcs of more than a half turn are written as two ``A`` commands. Béziers
    of degree above 3 have no SVG command and raise ``ValueError``.

    Examples
    --------
    >>> write(read("M0 0 C 1 1 2 1 3 0"), precision=3)
    'M0 0C1 1 2 1 3 0'
    """
    out = []
    for subpath in shape.subpaths:
        if not subpath.segments:
            continue
        first = subpath.segments[0]
        start = to_float(first.start[None])[0] if isinstance(first, Bezier) else first.start
        out.append("M" + _join(start, precision))
        for segment in subpath.segments:
            out.append(_segment(segment, precision))
        if subpath.closed:
            out.append("Z")
    return "".join(out)


def _segment(segment: Segment, precision: int | None) -> str:
    if isinstance(segment, Arc):
        if abs(segment.sweep) > np.pi + 1e-12:
            return "".join(_segment(half, precision) for half in segment.split(0.5))
        large = int(abs(segment.sweep) > np.pi)
        sweep = int(segment.sweep > 0)
        rotation = float(np.degrees(segment.rotation))
        numbers = [segment.rx, segment.ry, rotation]
        return (
            "A" + _join(numbers, precision) + f" {large} {sweep} " + _join(segment.end, precision)
        )
    letter = {1: "L", 2: "Q", 3: "C"}.get(segment.degree)
    if letter is None:
        raise ValueError(f"SVG has no command for a degree-{segment.degree} Bézier")
    return letter + _join(to_float(segment.points[1:]).ravel(), precision)
