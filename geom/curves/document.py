"""SVG documents: the filled shapes of an SVG file as an operand, and an answer
written back as an SVG file.

Read: ``<path>`` (its ``d`` and ``fill-rule``, as an attribute or in ``style``),
``<rect>`` (rounded corners too), ``<circle>``, ``<ellipse>`` and ``<polygon>``,
anywhere in the document. Elements are filled each on its own, so a document of
several is the union of their flattenings. Transforms are not applied: an element
with a ``transform`` (or inside a group with one) is an error, not silently
misplaced; other elements (text, images, strokes-only lines) fill nothing and are
reported in a warning.

Examples
--------
>>> svg = '<svg xmlns="http://www.w3.org/2000/svg"><circle cx="0" cy="0" r="1"/></svg>'
>>> disc = read_svg(svg, tolerance=1e-3)
>>> round(disc.signed_area(), 12) == round(3.141592653589793, 12)
True
"""

from __future__ import annotations

import warnings
import xml.etree.ElementTree as ElementTree

import numpy as np

from geom.core import Shape, operations
from geom.curves.shape import CurvedShape
from geom.curves.svg import PathDataError, read
from geom.errors import GeoJSONError

__all__ = ["element_paths", "read_svg", "svg_document"]

_FILLED = {"path", "rect", "circle", "ellipse", "polygon"}
_SILENT = {"svg", "g", "defs", "title", "desc", "metadata", "style"}


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _number(element: ElementTree.Element, name: str, default: float = 0.0) -> float:
    text = element.get(name)
    if text is None:
        return default
    try:
        return float(text.strip().removesuffix("px"))
    except ValueError:
        raise GeoJSONError(f"<{_local(element.tag)}> {name}={text!r} is not a number") from None


def _fill_rule(element: ElementTree.Element) -> str:
    rule = element.get("fill-rule")
    for item in (element.get("style") or "").split(";"):
        key, _, value = item.partition(":")
        if key.strip() == "fill-rule":
            rule = value.strip()
    return "evenodd" if rule == "evenodd" else "nonzero"


def _element_data(element: ElementTree.Element) -> str | None:
    kind = _local(element.tag)
    if kind == "path":
        return element.get("d", "")
    if kind == "polygon":
        numbers = (element.get("points") or "").replace(",", " ").split()
        if len(numbers) < 6:
            return None
        return "M" + " ".join(numbers) + "Z"
    if kind in ("circle", "ellipse"):
        cx, cy = _number(element, "cx"), _number(element, "cy")
        rx = _number(element, "r") if kind == "circle" else _number(element, "rx")
        ry = _number(element, "r") if kind == "circle" else _number(element, "ry")
        if rx <= 0 or ry <= 0:
            return None
        arc = f"A{rx!r} {ry!r} 0 0 1"
        return f"M{cx + rx!r} {cy!r}{arc} {cx - rx!r} {cy!r}{arc} {cx + rx!r} {cy!r}Z"
    # rect, with SVG's corner radii rules: a missing radius copies the other, both
    # clamped to half the side
    x, y = _number(element, "x"), _number(element, "y")
    w, h = _number(element, "width"), _number(element, "height")
    if w <= 0 or h <= 0:
        return None
    given_rx: float | None = _number(element, "rx") if element.get("rx") is not None else None
    given_ry: float | None = _number(element, "ry") if element.get("ry") is not None else None
    rxv, ryv = given_rx, given_ry
    rxv = rxv if rxv is not None else (ryv or 0.0)
    ryv = ryv if ryv is not None else rxv
    rxv, ryv = min(rxv, w / 2), min(ryv, h / 2)
    if rxv <= 0 or ryv <= 0:
        return f"M{x!r} {y!r}H{x + w!r}V{y + h!r}H{x!r}Z"
    a = f"A{rxv!r} {ryv!r} 0 0 1"
    return (
        f"M{x + rxv!r} {y!r}H{x + w - rxv!r}{a} {x + w!r} {y + ryv!r}V{y + h - ryv!r}"
        f"{a} {x + w - rxv!r} {y + h!r}H{x + rxv!r}{a} {x!r} {y + h - ryv!r}"
        f"V{y + ryv!r}{a} {x + rxv!r} {y!r}Z"
    )


def element_paths(text: str | bytes) -> list[CurvedShape]:
    """Every filled element of an SVG document, as a curved shape each.

    Examples
    --------
    >>> svg = '<svg><rect width="2" height="1"/><path d="M0 0 L1 1 L0 1 Z"/></svg>'
    >>> [s.signed_area() for s in element_paths(svg)]
    [2.0, 0.5]
    """
    try:
        root = ElementTree.fromstring(text)
    except ElementTree.ParseError as error:
        raise GeoJSONError(f"not an SVG document: {error}") from None
    shapes, ignored = [], set()

    def visit(element: ElementTree.Element) -> None:
        kind = _local(element.tag)
        if element.get("transform") is not None:
            raise GeoJSONError(f"<{kind}> has a transform, which geom does not apply")
        if kind in _FILLED:
            data = _element_data(element)
            if data:
                try:
                    shapes.append(read(data, _fill_rule(element)))
                except PathDataError as error:
                    error.path = [f"<{kind}>", *error.path]
                    raise
        elif kind not in _SILENT:
            ignored.add(kind)
        for child in element:
            visit(child)

    visit(root)
    if ignored:
        names = ", ".join(f"<{k}>" for k in sorted(ignored))
        warnings.warn(f"SVG elements that fill nothing were ignored: {names}", stacklevel=2)
    return shapes


def read_svg(text: str | bytes, tolerance: float) -> CurvedShape | Shape:
    """The region an SVG document fills: its one element as a curved shape, or the
    union of its elements flattened to ``tolerance`` (a Shape).

    Examples
    --------
    >>> svg = '<svg><rect width="2" height="2"/><rect x="1" width="2" height="2"/></svg>'
    >>> read_svg(svg, 1e-3).area
    6.0
    """
    shapes = element_paths(text)
    if len(shapes) == 1:
        return shapes[0]
    flat = [s.flatten(tolerance) for s in shapes]
    return operations.union_all(flat, None, None, "warn").result(depth=1)


def svg_document(shape: Shape | CurvedShape, precision: int | None = None) -> str:
    """An SVG file holding ``shape`` as one path, its view box fitted.

    Examples
    --------
    >>> from geom.curves.shape import polygon_shape
    >>> square = polygon_shape([np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])], "nonzero")
    >>> svg_document(square)  # doctest: +ELLIPSIS
    '<svg ... viewBox="0 0 1 1"><path d="M0 0L1 0L1 1L0 1Z"/></svg>\\n'
    """
    bounds: tuple[float, ...]
    if isinstance(shape, CurvedShape):
        data = shape.to_svg_path(precision)
        box = shape.bounds() if shape.all_segments() else None
        bounds = (box.xmin, box.ymin, box.xmax, box.ymax) if box else (0, 0, 0, 0)
    else:
        data = _polygon_data(shape, precision)
        bounds = shape.bounds if not shape.is_empty else (0, 0, 0, 0)
    x0, y0, x1, y1 = (float(v) for v in bounds)
    view = f"{_g(x0)} {_g(y0)} {_g(x1 - x0)} {_g(y1 - y0)}"
    return f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{view}"><path d="{data}"/></svg>\n'


def _g(value: float) -> str:
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def _polygon_data(shape: Shape, precision: int | None) -> str:
    coords, offsets = shape.coords, shape.ring_offsets
    out = []
    for r in range(len(offsets) - 1):
        ring = coords[offsets[r] : offsets[r + 1]]
        if precision is not None:
            ring = np.round(ring, precision)
        points = [f"{_g(x)} {_g(y)}" for x, y in ring[:, :2]]
        out.append("M" + "L".join(points) + "Z")
    return "".join(out)
