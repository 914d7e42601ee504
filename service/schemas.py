"""Request and response models of the HTTP API (they also drive the OpenAPI docs).

Request bodies are validated with these models by :mod:`service.operations`, in
the kernel worker processes, straight from the JSON bytes
(``model_validate_json``): the server process never parses GeoJSON itself.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, SkipValidation

Operation = Literal["union", "intersection", "difference", "xor", "symmetric_difference"]
"""geom.OPERATIONS and the keys of geom.ALIASES, spelled out for the OpenAPI schema
(tests/test_service.py holds them equal)."""
FillRule = Literal["evenodd", "nonzero", "positive", "negative"]

_OPERAND = (
    "A GeoJSON Polygon, MultiPolygon, GeometryCollection of those, Feature or "
    "FeatureCollection (2D, or coplanar 3D positions). Rings may be open or closed."
)
# the examples of the OpenAPI docs
_A: Any = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]]}
_B: Any = {"type": "Polygon", "coordinates": [[[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1], [0.5, 0]]]}


class Options(BaseModel):
    """Options shared by every operation."""

    model_config = ConfigDict(extra="forbid")

    fill_rule: FillRule | None = Field(
        default=None,
        description="How the operands' rings define their regions; null = polygon structure "
        "(exterior minus holes, any winding).",
    )
    grid_size: float | None = Field(
        default=None,
        gt=0,
        allow_inf_nan=False,
        description="Spacing of the integer grid; null = fitted to the operands.",
    )
    precision: int | None = Field(
        default=None,
        ge=0,
        le=17,
        description=(
            "Compute the output on the grid 10^-precision and write it with that many"
            " decimals: valid as written; area and vertices are those written."
        ),
    )


class PathOperand(BaseModel):
    """A curved operand: SVG path data (``d``) or its JSON form (``segments``), flattened
    to the request's ``tolerance`` before the operation."""

    model_config = ConfigDict(extra="forbid")

    type: Literal["Path"]
    d: str | None = Field(default=None, description="SVG path data, e.g. 'M0 0 C 0 2 2 2 2 0 Z'.")
    segments: list[list[Any]] | None = Field(
        default=None, description='The JSON form: [["M", 0, 0], ["L", 1, 0], ["Z"]].'
    )
    fill_rule: Literal["nonzero", "evenodd"] = "nonzero"


class BooleanRequest(Options):
    """``POST /v1/boolean``: apply ``op`` to ``a`` and ``b``."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {
                    "op": "intersection",
                    "a": _A,
                    "b": _B,
                }
            ]
        },
    )

    op: Operation
    a: dict[str, Any] = Field(description=_OPERAND)
    b: dict[str, Any] = Field(description=_OPERAND)
    tolerance: float | None = Field(
        default=None,
        gt=0,
        allow_inf_nan=False,
        description="For Path operands (see PathOperand): the largest distance between a "
        "curve and its chords, in coordinate units; null = 1e-3.",
    )


class UnionAllRequest(Options):
    """``POST /v1/union_all``: the union of every shape, in one pass."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {
                    "shapes": [
                        _A,
                        _B,
                    ]
                }
            ]
        },
    )

    shapes: list[dict[str, Any]] = Field(description=f"The operands. {_OPERAND}")


class BatchItem(BaseModel):
    """One pair of operands of a batch."""

    model_config = ConfigDict(extra="forbid")

    a: dict[str, Any] = Field(description=_OPERAND)
    b: dict[str, Any] = Field(description=_OPERAND)


class BatchRequest(Options):
    """``POST /v1/batch``: apply ``op`` to every item's ``a`` and ``b``.

    The items are validated one by one (``SkipValidation`` here), so that a bad
    item is reported in its own result and does not fail the batch.
    """

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {
                    "op": "union",
                    "items": [
                        {
                            "a": _A,
                            "b": _B,
                        }
                    ],
                }
            ]
        },
    )

    op: Operation
    items: list[SkipValidation[BatchItem]]


class ResultProperties(BaseModel):
    """Properties of the result Feature."""

    op: Literal["union", "intersection", "difference", "xor", "union_all"]
    area: float = Field(description="Area of the result (in its plane for 3D input).")
    vertices: int = Field(description="Number of vertices of the result (rings open).")
    grid_unit: float = Field(description="Spacing of the grid the result was computed on.")
    warnings: list[str] | None = Field(
        default=None, description="Present when input rings were dropped as degenerate."
    )
    degenerate_rings: list[dict[str, Any]] | None = Field(
        default=None,
        description="The dropped rings: operand, polygon, ring, and their JSON location.",
    )


class MultiPolygon(BaseModel):
    type: Literal["MultiPolygon"]
    coordinates: list[list[list[list[float]]]]


class BooleanResponse(BaseModel):
    """The result: a GeoJSON Feature (media type ``application/geo+json``).

    The geometry is always a MultiPolygon (one part or none included), shells
    counter-clockwise and holes clockwise (RFC 7946).
    """

    type: Literal["Feature"]
    geometry: MultiPolygon
    properties: ResultProperties


class ErrorItem(BaseModel):
    loc: list[str | int]
    msg: str
    type: str
    ctx: dict[str, Any] | None = None


class ErrorResponse(BaseModel):
    """Every error: where and what, in FastAPI's validation-error shape."""

    detail: list[ErrorItem]


class BatchError(BaseModel):
    status: int = Field(description="The HTTP status the item alone would have had.")
    detail: list[ErrorItem]


class BatchResult(BaseModel):
    """One item's result: a Feature as ``/v1/boolean`` returns it, or an error."""

    index: int
    type: Literal["Feature"] | None = None
    geometry: MultiPolygon | None = None
    properties: ResultProperties | None = None
    error: BatchError | None = None


class BatchResponse(BaseModel):
    """Results aligned with the items (as NDJSON lines with ``Accept: application/x-ndjson``)."""

    results: list[BatchResult]


class Health(BaseModel):
    status: Literal["ok"]
    version: str


class Readiness(BaseModel):
    status: Literal["ready", "not ready"]
    kernel_processes: int = Field(description="Live kernel worker processes (0: in-process).")
