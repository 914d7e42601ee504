"""Request and response models of the HTTP API (they also drive the OpenAPI docs).

Request bodies are validated with these models by :mod:`service.operations`, in
the kernel worker processes, straight from the JSON bytes
(``model_validate_json``): the server process never parses GeoJSON itself.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    SkipValidation,
    WithJsonSchema,
)

from geom.scene import SceneStats

Operation = Literal["union", "intersection", "difference", "xor", "symmetric_difference"]
"""geom.OPERATIONS and the keys of geom.ALIASES, spelled out for the OpenAPI schema
(tests/test_service.py holds them equal)."""
FillRule = Literal["evenodd", "nonzero", "positive", "negative"]

BEYOND_SCHEMA = (
    "mixed_dimensions",
    "different_dimensions",
    "not_coplanar",
    "different_planes",
    "no_plane",
    "too_large",
    "too_wide",
    "degenerate",
)
"""The ``ctx.kind`` of the 422s (``type: invalid_geometry``) that a request the schema
allows can still get: what JSON Schema cannot say (every position of a request with the
same number of coordinates, 3D rings on one plane, coordinates within the grid's reach,
a scene's faces each spanning a plane and bounding something on the grid)."""

_OPERAND = (
    "A GeoJSON Polygon, MultiPolygon, GeometryCollection of those, Feature or "
    "FeatureCollection. Rings may be open or closed, in any winding. Every position of a "
    "request has the same number of coordinates (2, or 3 on one plane), and coordinates "
    "fit the grid (at most 2^60 grid units from the origin): otherwise the answer is a 422 "
    f"of type invalid_geometry, ctx.kind one of {', '.join(BEYOND_SCHEMA)}."
)

# --------------------------------------------------------------------------- GeoJSON operands
# What the operands may be, for the OpenAPI document: the request models take them as
# plain objects (geom's parser reads them, in the kernel processes, and says where a
# problem is), and declare this schema for them.

Position = Annotated[
    list[float],
    Field(min_length=2, max_length=3, description="x, y (and z): finite numbers."),
]
Ring = Annotated[list[Position], Field(description="A ring: open or closed.")]


class _GeoJSON(BaseModel):
    """Foreign members (``bbox``, ...) are allowed, as RFC 7946 allows them."""

    model_config = ConfigDict(extra="allow")


class Polygon(_GeoJSON):
    """A GeoJSON Polygon: the exterior ring, then the holes."""

    type: Literal["Polygon"]
    coordinates: list[Ring]


class MultiPolygon(_GeoJSON):
    """A GeoJSON MultiPolygon: its polygons' rings."""

    type: Literal["MultiPolygon"]
    coordinates: list[list[Ring]]


class GeometryCollection(_GeoJSON):
    """A GeoJSON GeometryCollection of polygonal geometries (nested at most 64 deep)."""

    type: Literal["GeometryCollection"]
    geometries: list[
        Annotated[Polygon | MultiPolygon | GeometryCollection, Field(discriminator="type")]
    ]


Geometry = Annotated[Polygon | MultiPolygon | GeometryCollection, Field(discriminator="type")]


class Feature(_GeoJSON):
    """A GeoJSON Feature with a polygonal geometry, or none."""

    type: Literal["Feature"]
    geometry: Geometry | None
    properties: Any = Field(default=None, description="Not read: any value.")
    id: Any = Field(default=None, description="Not read: any value.")


class FeatureCollection(_GeoJSON):
    """A GeoJSON FeatureCollection: all its features' polygons are one operand."""

    type: Literal["FeatureCollection"]
    features: list[Feature]


# --------------------------------------------------------------------------- 3D scene operands
# The scene routes' operands are the models above with 3D positions (and a Feature's id and
# properties as a face carries them); unlike the 2D operands they are validated with these
# models (strictly: a number is a JSON number), then read by geom.scene.

PositionZ = Annotated[
    list[float], Field(min_length=3, max_length=3, description="x, y, z: finite numbers.")
]
RingZ = Annotated[list[PositionZ], Field(description="A ring: open or closed.")]
_STRICT_GEOJSON = ConfigDict(extra="allow", strict=True)


class PolygonZ(Polygon):
    """A GeoJSON Polygon with 3D positions: one planar face, its exterior ring then holes."""

    model_config = _STRICT_GEOJSON

    coordinates: list[RingZ]


class MultiPolygonZ(MultiPolygon):
    """A GeoJSON MultiPolygon with 3D positions: one face per polygon."""

    model_config = _STRICT_GEOJSON

    coordinates: list[list[RingZ]]


GeometryZ = Annotated[PolygonZ | MultiPolygonZ, Field(discriminator="type")]


class FeatureZ(Feature):
    """A GeoJSON Feature of faces (a Polygon Z or MultiPolygon Z), or none."""

    model_config = _STRICT_GEOJSON

    geometry: GeometryZ | None
    properties: dict[str, Any] | None = Field(
        default=None, description="Carried to the faces made from this Feature."
    )
    id: str | int | float | None = Field(
        default=None,
        description="Names the faces (``id.k`` for the k-th polygon of a MultiPolygon); "
        "without it, the position in the scene.",
    )


class FeatureCollectionZ(_GeoJSON):
    """A GeoJSON FeatureCollection of faces."""

    model_config = _STRICT_GEOJSON

    type: Literal["FeatureCollection"]
    features: list[FeatureZ]


SceneItem = Annotated[
    PolygonZ | MultiPolygonZ | FeatureZ | FeatureCollectionZ, Field(discriminator="type")
]
SceneOperand = SceneItem | list[SceneItem]
"""A 3D scene as the scene routes take it: one item or a list of them."""


class PathOperand(BaseModel):
    """A curved operand: SVG path data (``d``) or its JSON form (``segments``), flattened
    to the request's ``tolerance`` before the operation. The path grammar is beyond this
    schema: data that does not read as a path is a 422 of type ``invalid_path`` whose
    ``ctx.offset`` is the character (or segment) that could not be read."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "anyOf": [
                {"required": ["d"], "properties": {"d": {"type": "string"}}},
                {"required": ["segments"], "properties": {"segments": {"type": "array"}}},
            ]
        },
    )

    type: Literal["Path"]
    d: str | None = Field(default=None, description="SVG path data, e.g. 'M0 0 C 0 2 2 2 2 0 Z'.")
    segments: list[list[Any]] | None = Field(
        default=None, description='The JSON form: [["M", 0, 0], ["L", 1, 0], ["Z"]].'
    )
    fill_rule: Literal["nonzero", "evenodd"] = "nonzero"


GEOJSON_MODELS: list[type[BaseModel]] = [
    Polygon,
    MultiPolygon,
    GeometryCollection,
    Feature,
    FeatureCollection,
]
"""The GeoJSON kinds of operand, one model each, told apart by ``type``: the
``GeoJSONOperand`` of the OpenAPI document (what ``/v1/union_all`` takes) is their union."""

OPERAND_MODELS: list[type[BaseModel]] = [*GEOJSON_MODELS, PathOperand]
"""Every kind of operand of the binary operations (``/v1/boolean``, ``/v1/batch``): the
``Operand`` of the OpenAPI document is their union (a new kind of operand is one more
model here)."""

REFERENCE_MARK = "x-geom-ref"
"""Marks where the OpenAPI document references a component by name: pydantic resolves a
``$ref`` it is given against its own definitions, so the document puts it in instead."""

Operand = Annotated[dict[str, Any], WithJsonSchema({REFERENCE_MARK: "Operand"})]
"""An operand of a binary operation as the request models take it: any object, declared
as ``Operand`` (GeoJSON or a Path)."""

GeoJSONOperand = Annotated[dict[str, Any], WithJsonSchema({REFERENCE_MARK: "GeoJSONOperand"})]
"""An operand of ``/v1/union_all``: any object, declared as ``GeoJSONOperand``."""


def operand_schemas() -> dict[str, Any]:
    """The OpenAPI components of the operands: each model, ``Operand`` (the union of
    every kind) and ``GeoJSONOperand`` (the union of the GeoJSON kinds).

    Examples
    --------
    >>> schemas = operand_schemas()
    >>> [one["$ref"] for one in schemas["Operand"]["oneOf"]][:2]
    ['#/components/schemas/Polygon', '#/components/schemas/MultiPolygon']
    >>> sorted(schemas["GeoJSONOperand"]["discriminator"]["mapping"])
    ['Feature', 'FeatureCollection', 'GeometryCollection', 'MultiPolygon', 'Polygon']
    """
    components: dict[str, Any] = {}
    for model in OPERAND_MODELS:
        schema = model.model_json_schema(ref_template="#/components/schemas/{model}")
        components.update(schema.pop("$defs", {}))
        components[model.__name__] = schema
    components["Operand"] = _union(OPERAND_MODELS)
    components["GeoJSONOperand"] = _union(GEOJSON_MODELS)
    return components


def _union(models: list[type[BaseModel]]) -> dict[str, Any]:
    """The ``oneOf`` of ``models``' components, told apart by their ``type``."""
    refs = [{"$ref": f"#/components/schemas/{model.__name__}"} for model in models]
    mapping = {
        model.model_fields["type"].annotation.__args__[0]: ref["$ref"]  # type: ignore[union-attr]
        for model, ref in zip(models, refs, strict=True)
    }
    return {
        "oneOf": refs,
        "discriminator": {"propertyName": "type", "mapping": mapping},
        "description": _OPERAND,
    }


# the examples of the OpenAPI docs
_A: Any = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]]}
_B: Any = {"type": "Polygon", "coordinates": [[[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1], [0.5, 0]]]}


def _integral(value: Any) -> Any:
    """A float with no fraction (``10.0``) is the integer JSON Schema says it is."""
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


class Options(BaseModel):
    """Options shared by every operation.

    Strict, as the OpenAPI document says: ``"precision": false`` or ``"2"`` is a 422,
    not a number.
    """

    model_config = ConfigDict(extra="forbid", strict=True)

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
    precision: Annotated[int, Field(ge=0, le=17), BeforeValidator(_integral)] | None = Field(
        default=None,
        description=(
            "Compute the output on the grid 10^-precision and write it with that many"
            " decimals: valid as written; area and vertices are those written."
        ),
    )


class BooleanRequest(Options):
    """``POST /v1/boolean``: apply ``op`` to ``a`` and ``b``."""

    model_config = ConfigDict(
        extra="forbid",
        strict=True,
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
    a: Operand
    b: Operand
    tolerance: float | None = Field(
        default=None,
        gt=0,
        allow_inf_nan=False,
        description="For Path operands (see PathOperand): the largest distance between a "
        "curve and its chords, in coordinate units; null = 1e-3.",
    )
    keep_curves: bool = Field(
        default=False,
        description="With a Path operand: also return the answer as SVG path data "
        "(properties.path), its edges that lie on one input curve fitted back onto it.",
    )
    chords: Literal["on_curve", "balanced"] = Field(
        default="on_curve",
        description="For Path operands: the chords' vertices on the curves, or 'balanced': "
        "moved off them, within the tolerance, so that the chords' area errors cancel.",
    )


class UnionAllRequest(Options):
    """``POST /v1/union_all``: the union of every shape, in one pass."""

    model_config = ConfigDict(
        extra="forbid",
        strict=True,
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

    shapes: list[GeoJSONOperand] = Field(description="The operands (GeoJSON; no Path).")


class BatchItem(BaseModel):
    """One pair of operands of a batch."""

    model_config = ConfigDict(extra="forbid")

    a: Operand
    b: Operand


class BatchRequest(Options):
    """``POST /v1/batch``: apply ``op`` to every item's ``a`` and ``b``.

    The items are validated one by one (``SkipValidation`` here), so that a bad
    item is reported in its own result and does not fail the batch.
    """

    model_config = ConfigDict(
        extra="forbid",
        strict=True,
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
    items: list[
        Annotated[
            SkipValidation[BatchItem],
            WithJsonSchema(
                {
                    "anyOf": [
                        {REFERENCE_MARK: "BatchItem"},
                        {"description": "Anything else: the item's Feature is an error."},
                    ]
                }
            ),
        ]
    ] = Field(
        description="The pairs of operands. Each is read on its own: one that is not a "
        "BatchItem, or that fails, is answered by an error Feature in its place, and the "
        "others still run."
    )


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
    path: str | None = Field(
        default=None,
        description="With keep_curves and a Path operand: the answer as SVG path data, "
        "runs of edges on one input curve written as that curve's piece (M L Q C A Z).",
    )


class ResultGeometry(BaseModel):
    """A result's geometry: a MultiPolygon (none, one or more parts), RFC 7946 winding."""

    type: Literal["MultiPolygon"]
    coordinates: list[list[list[list[float]]]]


class BooleanResponse(BaseModel):
    """The result: a GeoJSON Feature (media type ``application/geo+json``).

    The geometry is always a MultiPolygon (one part or none included), shells
    counter-clockwise and holes clockwise (RFC 7946).
    """

    type: Literal["Feature"]
    geometry: ResultGeometry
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
    """Why an item has no result, as the error response of that item alone would say."""

    status: int = Field(description="The HTTP status the item alone would have had.")
    detail: list[ErrorItem]


class BatchResultProperties(ResultProperties):
    """A result's properties, with the position of its item."""

    index: int = Field(description="The item's position in ``items``.")


class BatchErrorProperties(BaseModel):
    """The properties of an item that has no result."""

    index: int = Field(description="The item's position in ``items``.")
    error: BatchError


class BatchResultFeature(BaseModel):
    """An item's result: the Feature ``/v1/boolean`` returns, ``id`` its index."""

    type: Literal["Feature"]
    id: int
    geometry: ResultGeometry
    properties: BatchResultProperties


class BatchErrorFeature(BaseModel):
    """An item that failed (bad operands, over a limit, past the time limit): a Feature
    without geometry, the error in its properties; the other items still run."""

    type: Literal["Feature"]
    id: int
    geometry: None
    properties: BatchErrorProperties


BatchFeature = BatchResultFeature | BatchErrorFeature
"""One item's Feature (also each line of the NDJSON answer)."""


class BatchResponse(BaseModel):
    """A FeatureCollection, one Feature per item in item order (media type
    ``application/geo+json``; NDJSON lines of the same Features with
    ``Accept: application/x-ndjson``)."""

    type: Literal["FeatureCollection"]
    features: list[BatchFeature]


class Health(BaseModel):
    status: Literal["ok"]
    version: str


class Readiness(BaseModel):
    status: Literal["ready", "not ready"]
    kernel_processes: int = Field(description="Live kernel worker processes (0: in-process).")


class ScenePlaneJSON(BaseModel):
    """A result face's plane: ``normal . x = offset``, ``index`` numbering the planes."""

    index: int
    normal: PositionZ
    offset: float


class SceneFaceProperties(BaseModel):
    """The face's properties as read (``faces``, or ``a`` and ``b``: the ids of the faces
    it came from, when an operation made it), with its plane and facing."""

    model_config = ConfigDict(extra="allow")

    plane: ScenePlaneJSON
    facing: Literal[1, -1] = Field(description="1: the face's winding is the plane's normal.")


class SceneFaceGeometry(BaseModel):
    """A face's geometry: a MultiPolygon of 3D positions on its plane."""

    type: Literal["MultiPolygon"]
    coordinates: list[list[list[PositionZ]]]


class SceneFace(BaseModel):
    """One face of the result scene."""

    type: Literal["Feature"]
    id: str | int | float | None
    geometry: SceneFaceGeometry
    properties: SceneFaceProperties


class SceneResponse(BaseModel):
    """The result scene: a GeoJSON FeatureCollection of faces (media type
    ``application/geo+json``) with the foreign member ``stats``, what the operation
    computed and skipped."""

    type: Literal["FeatureCollection"]
    features: list[SceneFace]
    stats: SceneStats
