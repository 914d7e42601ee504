"""``POST /v1/batch`` on a real ``geom serve``: one batch of many small pairs, timed.

::

    .venv/bin/python -m benchmarks.batch_service --items 1000 --rounds 5

Starts a server on loopback (one server process, the default kernel worker processes),
posts the same batch ``--rounds`` times over one keep-alive connection and prints the
median time of the whole request, from the first byte sent to the last byte read. Every
answer is checked: status 200, one Feature per item, each with the area computed by
``geom.boolean`` locally. The pairs are two octagons (8 vertices each) overlapping by
half, each pair at its own place.
"""

from __future__ import annotations

import argparse
import http.client
import json
import statistics
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parent.parent
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

import geom  # noqa: E402
from benchmarks.live_server import HOST, LiveServer  # noqa: E402
from benchmarks.small_calls import octagon  # noqa: E402

__all__ = ["BatchTiming", "batch_body", "time_batch"]


def batch_body(op: str, items: int) -> dict[str, Any]:
    """A batch of ``items`` pairs of octagons, the second shifted by one radius.

    >>> body = batch_body("union", 3)
    >>> body["op"], len(body["items"])
    ('union', 3)
    """
    pairs = [{"a": octagon(3.0 * i, 0.0), "b": octagon(3.0 * i + 1.0, 0.0)} for i in range(items)]
    return {"op": op, "items": pairs}


@dataclass(frozen=True)
class BatchTiming:
    """Median and all times (seconds) of one batch request."""

    items: int
    median: float
    seconds: list[float]


def time_batch(url: str, body: dict[str, Any], rounds: int) -> BatchTiming:
    """Post ``body`` to ``url``'s ``/v1/batch`` ``rounds`` times; every answer checked."""
    host, port = url.removeprefix("http://").split(":")
    data = json.dumps(body).encode()
    expected = [geom.boolean(body["op"], item["a"], item["b"]).area for item in body["items"]]
    connection = http.client.HTTPConnection(host, int(port), timeout=600)
    seconds = []
    try:
        for _ in range(rounds):
            started = time.perf_counter()
            connection.request("POST", "/v1/batch", data, {"content-type": "application/json"})
            response = connection.getresponse()
            answer = response.read()
            seconds.append(time.perf_counter() - started)
            if response.status != 200:
                raise RuntimeError(f"status {response.status}: {answer[:300]!r}")
            features = json.loads(answer)["features"]
            areas = [f["properties"].get("area") for f in features]
            if areas != expected:
                raise RuntimeError("the batch's areas differ from geom.boolean's")
    finally:
        connection.close()
    return BatchTiming(len(body["items"]), statistics.median(seconds), seconds)


def main(argv: Sequence[str] | None = None) -> int:
    """Run from the command line; prints one line per run."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.batch_service")
    parser.add_argument("--items", type=int, default=1000)
    parser.add_argument("--op", default="intersection")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument(
        "--processes", type=int, help="GEOM_KERNEL_PROCESSES (default: one per CPU)"
    )
    parser.add_argument("--threads", type=int, help="GEOM_THREADS of the server's workers")
    args = parser.parse_args(argv)
    env = {"GEOM_KERNEL_PROCESSES": str(args.processes)} if args.processes is not None else {}
    if args.threads is not None:
        env["GEOM_THREADS"] = str(args.threads)
    body = batch_body(args.op, args.items)
    with LiveServer(env=env) as server:
        assert server.url.startswith(f"http://{HOST}:")
        time_batch(server.url, body, 1)  # warm: workers forked, code paged in
        timing = time_batch(server.url, body, args.rounds)
    runs = ", ".join(f"{s * 1e3:.0f}" for s in timing.seconds)
    print(
        f"{args.items} {args.op} pairs: median {timing.median * 1e3:.1f} ms "
        f"({timing.median / args.items * 1e6:.0f} us an item); runs ms: {runs}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
