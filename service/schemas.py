"""Request and response models of the HTTP API (they also drive the OpenAPI docs)."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

Operation = Literal["union", "intersection", "difference", "xor", "symmetric_difference"]
FillRule = Literal["evenodd", "nonzero", "positive", "negative"]

_OPERAND = (
    "A GeoJSON Polygon, MultiPolygon, GeometryCollection of those, Feature or "
    "FeatureCollection (2D, or coplanar 3D positions). Rings may be open or closed."
)


class BooleanRequest(BaseModel):
    """``POST /v1/boolean``: apply ``op`` to ``a`` and ``b``."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {
                    "op": "intersection",
                    "a": {
                        "type": "Polygon",
                        "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]],
                    },
                    "b": {
                        "type": "Polygon",
                        "coordinates": [[[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1], [0.5, 0]]],
                    },
                }
            ]
        },
    )

    op: Operation
    a: dict[str, Any] = Field(description=_OPERAND)
    b: dict[str, Any] = Field(description=_OPERAND)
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
        default=None, ge=0, le=17, description="Round output coordinates to this many decimals."
    )


class ResultProperties(BaseModel):
    """Properties of the result Feature."""

    op: Literal["union", "intersection", "difference", "xor"]
    area: float = Field(description="Area of the result (in its plane for 3D input).")
    vertices: int = Field(description="Number of vertices of the result (rings open).")
    grid_unit: float = Field(description="Spacing of the grid the result was computed on.")
    warnings: list[str] | None = Field(
        default=None, description="Present when input rings were dropped as degenerate."
    )


class MultiPolygon(BaseModel):
    type: Literal["MultiPolygon"]
    coordinates: list[list[list[list[float]]]]


class BooleanResponse(BaseModel):
    """The result: a GeoJSON Feature (media type ``application/geo+json``)."""

    type: Literal["Feature"]
    geometry: MultiPolygon
    properties: ResultProperties


class ErrorItem(BaseModel):
    loc: list[str | int]
    msg: str
    type: str
    ctx: dict[str, Any] | None = None


class ErrorResponse(BaseModel):
    """422: where and what is wrong, in FastAPI's validation-error shape."""

    detail: list[ErrorItem]


class Health(BaseModel):
    status: Literal["ok"]
    version: str
