"""How ``POST /v1/batch`` runs its items: in chunks, one kernel worker process a chunk.

A chunk is consecutive items that one worker computes together
(:func:`service.operations.batch_items`: one :func:`geom.boolean_each_outcome` call,
kernel threads with the GIL released), so a small item costs one kernel call's share,
not a round trip to a worker of its own. Up to ``processes`` chunks run at once, and
their replies are yielded in item order, each chunk's as soon as it and those before it
are done (the NDJSON answer streams them).

The service's promises hold per item, as when every item was a call of its own:

* **isolation** — the work runs in a worker process that can be killed;
* **the time limit** — a chunk has the time limit of one operation
  (``GEOM_TIMEOUT_SECONDS``), chunks are kept small (:data:`CHUNK_ITEMS` items,
  :data:`CHUNK_VERTICES` input vertices; a larger item is a chunk alone), and a chunk of
  several items that runs past its limit, or whose worker dies, is run again one item
  at a time: the slow or faulty item gets its own 504 or 500, the others their answers;
* **the batch's limit** — nothing starts after ``GEOM_BATCH_TIMEOUT_SECONDS``, and no
  chunk runs past it.

A chunk's kernel call uses the CPUs divided by the chunks that run at once: one thread
each when there are as many workers as CPUs (the default) and chunks for all of them,
every CPU for a batch of one chunk.
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

from service import operations
from service.errors import ServiceError
from service.metrics import Metrics
from service.operations import Reply
from service.pool import KernelPool, default_processes
from service.schemas import BatchRequest
from service.settings import Settings

__all__ = ["CHUNK_ITEMS", "CHUNK_VERTICES", "Chunk", "batch_results", "chunks"]

CHUNK_ITEMS = 64
"""Most items in one chunk: past a few dozen, a kernel call's fixed cost is paid off,
and smaller chunks keep every worker busy and stream sooner."""

CHUNK_VERTICES = 20_000
"""Most input vertices in one chunk (about 20 ms of kernel work on ordinary shapes): a
chunk is one operation's worth of work, so one operation's time limit fits it."""


@dataclass(frozen=True, slots=True)
class Chunk:
    """Consecutive items of a batch: ``(index, item)`` pairs."""

    items: list[tuple[int, Any]]


def chunks(items: list[Any], workers: int) -> list[Chunk]:
    """The batch's items in chunks of at most :data:`CHUNK_ITEMS` items and
    :data:`CHUNK_VERTICES` vertices (an item over that, or one with a Path operand,
    alone), and no more than an even share of the items for each of ``workers``.

    Examples
    --------
    >>> square = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}
    >>> [len(c.items) for c in chunks([{"a": square, "b": square}] * 5, workers=2)]
    [3, 2]
    >>> [len(c.items) for c in chunks([{"a": square, "b": square}] * 200, workers=2)]
    [64, 64, 64, 8]
    """
    share = max(1, min(CHUNK_ITEMS, math.ceil(len(items) / max(1, workers))))
    out: list[Chunk] = []
    current: list[tuple[int, Any]] = []
    vertices = 0
    for index, item in enumerate(items):
        size = _vertices(item)
        alone = size is None or size > CHUNK_VERTICES
        if current and (alone or len(current) >= share or vertices + (size or 0) > CHUNK_VERTICES):
            out.append(Chunk(current))
            current, vertices = [], 0
        current.append((index, item))
        vertices += size or 0
        if alone:
            out.append(Chunk(current))
            current, vertices = [], 0
    if current:
        out.append(Chunk(current))
    return out


def _vertices(item: Any) -> int | None:
    """The item's input vertices; None for an item with a Path operand (its cost is its
    flattening's, unknown here)."""
    if not isinstance(item, dict):
        return 0
    operands = [item.get("a"), item.get("b")]
    if any(isinstance(o, dict) and o.get("type") == "Path" for o in operands):
        return None
    return sum(operations.positions(o) for o in operands)


def batch_results(
    envelope: BatchRequest,
    settings: Settings,
    pool: KernelPool,
    metrics: Metrics,
    call: Callable[..., Any],
) -> Iterator[bytes]:
    """Every item's Feature (bytes), in item order; chunks run on up to ``processes``
    workers. ``call(pool, function, args, limit, deadline)`` runs one chunk in a worker
    and raises :class:`ServiceError` when the call itself fails (time limit, crash,
    busy)."""
    options = envelope.model_dump(include={"fill_rule", "grid_size", "precision"})
    batch_deadline = time.monotonic() + settings.batch_timeout_seconds
    limit = settings.timeout_seconds
    width = max(1, pool.processes)

    def late(index: int) -> Reply:
        error = ServiceError.one(
            504,
            [],
            f"not started: the batch reached its time limit of "
            f"{settings.batch_timeout_seconds:g} s",
            "timeout",
            limit_seconds=settings.batch_timeout_seconds,
        )
        return operations.error_entry(error, index)

    def run(chunk: Chunk, tried: ServiceError | None = None) -> list[Reply]:
        """The chunk's replies; ``tried``: the error of the chunk this item was run in
        first, which it keeps if it cannot be started again (it was tried)."""
        if time.monotonic() >= batch_deadline:
            if tried is not None:
                return [operations.error_entry(tried, index) for index, _ in chunk.items]
            return [late(index) for index, _ in chunk.items]
        args = (envelope.op, options, chunk.items, settings.max_vertices, threads)
        try:
            replies: list[Reply] = call(pool, operations.batch_items, args, limit, batch_deadline)
            return replies
        except ServiceError as error:  # the call itself failed (time limit, crash, busy)
            if tried is not None and error.status == 503:
                error = tried  # no worker in time for the second try
            again = error.status in (500, 504) and time.monotonic() < batch_deadline
            if len(chunk.items) > 1 and again:
                # one item of several was too slow or broke its worker: each on its own
                return [reply for one in _singles(chunk) for reply in run(one, error)]
            return [operations.error_entry(error, index) for index, _ in chunk.items]

    found = chunks(envelope.items, width)
    # no more kernel threads than CPUs: chunks that run side by side share them (on a
    # busy machine a thread more than there are cores can keep a whole chunk waiting)
    threads = max(1, default_processes() // min(width, len(found) or 1))
    pending: deque[Future[list[Reply]]] = deque()
    work = iter(found)
    executor = ThreadPoolExecutor(width, thread_name_prefix="geom-batch")
    try:
        for chunk in work:
            pending.append(executor.submit(run, chunk))
            if len(pending) >= 2 * width:
                break
        while pending:
            done = pending.popleft().result()
            for chunk in work:
                pending.append(executor.submit(run, chunk))
                break
            for reply in done:
                metrics.batch_items.labels(str(reply.status)).inc()
                if reply.error is not None:
                    metrics.error("/v1/batch", reply.error)
                else:
                    metrics.computed(reply.vertices, reply.result_vertices)
                yield reply.body
    finally:
        # a client that went away: drop what has not started
        executor.shutdown(wait=False, cancel_futures=True)


def _singles(chunk: Chunk) -> list[Chunk]:
    return [Chunk([entry]) for entry in chunk.items]
