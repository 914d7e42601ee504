"""Aggregating the properties of the features a dissolve merges.

One table of aggregations serves ``geom dissolve --agg`` (on GeoJSON
properties, in plain Python) and :func:`geom.dissolve` (on GeoDataFrame
columns, through pandas). The names and their meaning are pandas' own, as
``GeoDataFrame.dissolve(aggfunc=...)`` applies them, so the CLI and geopandas
agree on what a dissolve writes:

``first``
    the first value that is not null (null when all are);
``sum``, ``mean``, ``min``, ``max``
    of the values that are not null (``sum`` of none is 0, the others null);
``count``
    how many values are not null;
``list``
    every value, nulls included, in the features' order.

Examples
--------
>>> spec = Aggregation.parse(["sum", "zone=first"])
>>> spec.name_for("pop"), spec.name_for("zone")
('sum', 'first')
>>> aggregate("mean", [1, None, 4])
2.5
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

__all__ = ["AGGREGATIONS", "Aggregation", "aggregate", "for_pandas"]

AGGREGATIONS = ("first", "sum", "mean", "min", "max", "count", "list")
"""The aggregation names, as ``--agg`` and ``aggfunc`` take them."""


@dataclass(frozen=True, slots=True)
class Aggregation:
    """How each property is aggregated: a default name and per-property names.

    Attributes
    ----------
    default : str
        The aggregation of every property not in ``columns``.
    columns : dict of str to str
        Per-property aggregations.
    """

    default: str = "first"
    columns: dict[str, str] = field(default_factory=dict)

    @classmethod
    def parse(cls, specs: Iterable[str]) -> Aggregation:
        """The aggregation that ``--agg`` options describe: ``NAME`` sets the
        default, ``PROPERTY=NAME`` one property's (the property name may hold
        ``=``: the last one splits).

        Raises
        ------
        ValueError
            A name is not one of :data:`AGGREGATIONS`, or the property is empty.

        Examples
        --------
        >>> Aggregation.parse(["pop=sum", "max"])
        Aggregation(default='max', columns={'pop': 'sum'})
        >>> Aggregation.parse(["pop=median"])
        Traceback (most recent call last):
        ...
        ValueError: --agg pop=median: median is not one of first, sum, mean, min, max, count, list
        """
        default = "first"
        columns: dict[str, str] = {}
        for spec in specs:
            column, _, name = spec.rpartition("=")
            if name not in AGGREGATIONS:
                raise ValueError(f"--agg {spec}: {name} is not one of {', '.join(AGGREGATIONS)}")
            if "=" in spec and not column:
                raise ValueError(f"--agg {spec}: the property name is empty")
            if column:
                columns[column] = name
            else:
                default = name
        return cls(default, columns)

    def name_for(self, column: str) -> str:
        """The aggregation of property ``column``."""
        return self.columns.get(column, self.default)


def _present(values: Iterable[Any]) -> list[Any]:
    """The values that are not null (None, or a float NaN as pandas reads it)."""
    return [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]


def _numbers(name: str, values: list[Any]) -> list[Any]:
    for value in values:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ValueError(f"{name} needs numbers, got {value!r}")
    return values


def _sum(values: list[Any]) -> Any:
    return sum(_numbers("sum", values))


def _mean(values: list[Any]) -> Any:
    return sum(_numbers("mean", values)) / len(values) if values else None


def _extreme(pick: Callable[[list[Any]], Any]) -> Callable[[list[Any]], Any]:
    def extreme(values: list[Any]) -> Any:
        if not values:
            return None
        try:
            return pick(values)
        except TypeError:
            kinds = sorted({type(v).__name__ for v in values})
            raise ValueError(f"values of different types cannot be ordered: {kinds}") from None

    return extreme


_OF_PRESENT: dict[str, Callable[[list[Any]], Any]] = {
    "first": lambda values: values[0] if values else None,
    "sum": _sum,
    "mean": _mean,
    "min": _extreme(min),
    "max": _extreme(max),
    "count": len,
}


def aggregate(name: str, values: Sequence[Any]) -> Any:
    """The aggregation ``name`` of ``values`` (a group's values of one property).

    Raises
    ------
    ValueError
        ``name`` is unknown; ``sum`` or ``mean`` of a value that is not a
        number; ``min`` or ``max`` of values that cannot be ordered.

    Examples
    --------
    >>> aggregate("first", [None, "b", "c"]), aggregate("count", [None, 0, 1])
    ('b', 2)
    >>> aggregate("sum", []), aggregate("max", [None]), aggregate("list", [1, None])
    (0, None, [1, None])
    """
    if name == "list":
        return list(values)
    if name not in _OF_PRESENT:
        raise ValueError(f"aggregation must be one of {', '.join(AGGREGATIONS)}; got {name!r}")
    return _OF_PRESENT[name](_present(values))


def for_pandas(aggfunc: Any) -> Any:
    """``aggfunc`` as pandas' ``groupby(...).agg`` takes it: the names of
    :data:`AGGREGATIONS` that pandas does not know (``list``) become functions,
    alone, in a list or as the values of a mapping; anything else is passed on.

    Examples
    --------
    >>> for_pandas("sum"), for_pandas({"a": "list", "b": "mean"})
    ('sum', {'a': <class 'list'>, 'b': 'mean'})
    """
    if isinstance(aggfunc, str):
        return list if aggfunc == "list" else aggfunc
    if isinstance(aggfunc, Mapping):
        return {column: for_pandas(value) for column, value in aggfunc.items()}
    if isinstance(aggfunc, list | tuple):
        return [for_pandas(value) for value in aggfunc]
    return aggfunc
