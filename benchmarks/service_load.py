"""Load test of the HTTP service: a real ``geom serve`` on 127.0.0.1, bounded loops.

Regenerate the figures in ``docs/service.md`` (about two minutes on 2 cores)::

    .venv/bin/python -m benchmarks.service_load --write docs/service.md

and the small run CI does (``tests/test_service_load.py``, a few seconds)::

    .venv/bin/python -m benchmarks.service_load --quick

What it measures, each against a fresh server:

* **throughput and latency**, with the default limits: requests/s and p50/p99 latency
  of ``POST /v1/boolean`` (intersection of two overlapping ~circles) with ~100 and ~10^4
  input vertices, at concurrency 1, 8 and 64 (one keep-alive connection per client
  thread); every answer is checked (status 200, area as computed locally), so "errors"
  counts wrong answers too;
* **isolation overhead**: the same requests with the work in the request thread
  (``GEOM_KERNEL_PROCESSES=0``), i.e. without the worker processes that make the time
  limit enforceable;
* **memory**: the proportional set size of the server and all its processes over 10^4
  requests;
* **bad requests in the mix**: good requests at concurrency 8 while other clients send
  malformed JSON, invalid geometry, bodies over the byte limit, operands over the vertex
  limit and operations past the time limit (whose worker processes are killed); the good
  ones must all succeed, and each bad one must get its own status.

Only loopback is used; every loop has a fixed number of requests and ends by itself.
Client and server share the machine, so on few cores the client's own CPU use is part
of the figures.
"""

from __future__ import annotations

import argparse
import http.client
import json
import math
import os
import platform
import statistics
import sys
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parent.parent
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

import geom  # noqa: E402
from benchmarks.live_server import LiveServer  # noqa: E402

COMMAND = ".venv/bin/python -m benchmarks.service_load --write docs/service.md"
BEGIN, END = "<!-- service-load:begin -->", "<!-- service-load:end -->"

# the load server's limits: small enough that the bad requests below hit them
TIMEOUT_SECONDS = 3.0
MAX_BODY_BYTES = 4 * 1024 * 1024
MAX_VERTICES = 50_000


# ---------------------------------------------------------------------- requests


def circle(n: int, cx: float, radius: float = 1.0) -> dict[str, Any]:
    """A closed n-gon (n + 1 positions), slightly wavy so that no two edges are collinear."""
    ring = []
    for i in range(n):
        t = 2 * math.pi * i / n
        r = radius * (1 + 0.01 * math.sin(7 * t))
        ring.append([cx + r * math.cos(t), r * math.sin(t)])
    ring.append(ring[0])
    return {"type": "Polygon", "coordinates": [ring]}


def star(n: int, cx: float) -> dict[str, Any]:
    """n/2 spikes: two overlapping stars cross about n^2/4 times. At n=20000 (40000
    vertices, under the vertex limit) that is far past the time limit whatever the
    kernel's speed; at n=6000 a faster kernel once finished inside it."""
    ring = [
        [
            cx + (1.0 if i % 2 == 0 else 0.6) * math.cos(2 * math.pi * i / n),
            (1.0 if i % 2 == 0 else 0.6) * math.sin(2 * math.pi * i / n),
        ]
        for i in range(n)
    ]
    return {"type": "Polygon", "coordinates": [ring]}


@dataclass(frozen=True)
class Request:
    """One request and the answer it must get."""

    name: str
    body: bytes
    status: int
    area: float | None = None  # checked when given
    headers: tuple[tuple[str, str], ...] = ()


def good_request(vertices: int) -> Request:
    """Intersection of two overlapping ~circles with ``vertices`` input vertices in all."""
    half = vertices // 2
    a, b = circle(half - 1, 0.0), circle(half - 1, 0.6)
    body = json.dumps({"op": "intersection", "a": a, "b": b}).encode()
    return Request(f"{vertices} vertices", body, 200, geom.intersection(a, b).area)


def bad_requests() -> list[Request]:
    square = [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]
    ok = {"type": "Polygon", "coordinates": [square]}
    many = circle(MAX_VERTICES + 10, 0.0)  # over the vertex limit, under the byte limit
    return [
        Request("malformed JSON", b'{"op": "union", "a": {', 422),
        Request(
            "invalid GeoJSON",
            json.dumps(
                {"op": "union", "a": ok, "b": {"type": "Polygon", "coordinates": 3}}
            ).encode(),
            422,
        ),
        Request(
            "non-finite coordinate",
            b'{"op":"union","a":{"type":"Polygon","coordinates":[[[0,0],[NaN,0],[1,1]]]},"b":'
            + json.dumps(ok).encode()
            + b"}",
            422,
        ),
        Request("body over the byte limit", b"[" + b"0," * (MAX_BODY_BYTES // 2) + b"0]", 413),
        Request(
            "operands over the vertex limit",
            json.dumps({"op": "union", "a": many, "b": ok}).encode(),
            413,
        ),
        Request(
            "past the time limit",
            json.dumps(
                {"op": "intersection", "a": star(20000, 0.0), "b": star(20000, 0.5)}
            ).encode(),
            504,
        ),
    ]


# ---------------------------------------------------------------------- client


@dataclass
class Outcome:
    latencies: list[float] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def count(self) -> int:
        return len(self.latencies)

    def percentile(self, q: float) -> float:
        ordered = sorted(self.latencies)
        if not ordered:
            return math.nan
        return ordered[min(len(ordered) - 1, math.ceil(q * len(ordered)) - 1)]


def _send(connection: http.client.HTTPConnection, request: Request) -> str | None:
    """Send one request; None when the answer is the expected one, else what was wrong."""
    headers = {"content-type": "application/json", **dict(request.headers)}
    connection.request("POST", "/v1/boolean", body=request.body, headers=headers)
    response = connection.getresponse()
    data = response.read()
    if response.getheader("connection", "").lower() == "close":
        connection.close()  # e.g. after a 413: the server reads no more of that body
    if response.status != request.status:
        return (
            f"{request.name}: status {response.status}, expected {request.status}: {data[:200]!r}"
        )
    if request.area is not None:
        area = json.loads(data)["properties"]["area"]
        if not math.isclose(area, request.area, rel_tol=1e-9):
            return f"{request.name}: area {area}, expected {request.area}"
    return None


def run_clients(
    url: str, clients: int, requests_per_client: int, pick: Callable[[int, int], Request]
) -> Outcome:
    """``clients`` threads, each with one keep-alive connection, sending a fixed count."""
    host, port = url.removeprefix("http://").split(":")
    outcome = Outcome()
    lock = threading.Lock()
    start = threading.Barrier(clients + 1)

    def client(index: int) -> None:
        connection = http.client.HTTPConnection(host, int(port), timeout=60)
        latencies, errors = [], []
        start.wait()
        for i in range(requests_per_client):
            request = pick(index, i)
            began = time.perf_counter()
            try:
                problem = _send(connection, request)
            except (OSError, http.client.HTTPException) as error:
                problem = f"{request.name}: {type(error).__name__}: {error}"
                connection.close()
            latencies.append(time.perf_counter() - began)
            if problem is not None:
                errors.append(problem)
        connection.close()
        with lock:
            outcome.latencies += latencies
            outcome.errors += errors

    threads = [threading.Thread(target=client, args=(i,)) for i in range(clients)]
    for thread in threads:
        thread.start()
    start.wait()
    began = time.perf_counter()
    for thread in threads:
        thread.join()
    outcome.seconds = time.perf_counter() - began
    return outcome


# ---------------------------------------------------------------------- runs


@dataclass
class Row:
    label: str
    concurrency: int
    outcome: Outcome

    def cells(self) -> list[str]:
        o = self.outcome
        return [
            self.label,
            str(self.concurrency),
            str(o.count),
            f"{o.count / o.seconds:,.0f}",
            f"{o.percentile(0.5) * 1e3:.2f}",
            f"{o.percentile(0.99) * 1e3:.2f}",
            str(len(o.errors)),
        ]


@dataclass
class Report:
    settings: dict[str, Any]
    throughput: list[Row] = field(default_factory=list)
    inline: list[Row] = field(default_factory=list)
    overhead: list[tuple[str, float, float, float]] = field(default_factory=list)
    memory: list[tuple[int, int]] = field(default_factory=list)  # (requests done, PSS bytes)
    mix_good: Row | None = None
    mix_bad: dict[str, tuple[int, int]] = field(default_factory=dict)  # name: (sent, right)
    mix_errors: list[str] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def errors(self) -> list[str]:
        found = [e for row in self.throughput + self.inline for e in row.outcome.errors]
        if self.mix_good is not None:
            found += self.mix_good.outcome.errors
        return found + self.mix_errors

    @property
    def memory_growth(self) -> int:
        """Memory at the end minus memory after the warm-up (bytes)."""
        return self.memory[-1][1] - self.memory[0][1] if len(self.memory) > 1 else 0


def server_env(kernel_processes: int | None, *, strict: bool = False) -> dict[str, str]:
    """The load server's environment: default limits, or (``strict``) the mix's small ones."""
    env = {}
    if strict:
        env = {
            "GEOM_TIMEOUT_SECONDS": str(TIMEOUT_SECONDS),
            "GEOM_MAX_BODY_BYTES": str(MAX_BODY_BYTES),
            "GEOM_MAX_VERTICES": str(MAX_VERTICES),
        }
    if kernel_processes is not None:
        env["GEOM_KERNEL_PROCESSES"] = str(kernel_processes)
    return env


def measure_throughput(
    url: str, sizes: Sequence[int], concurrencies: Sequence[int], counts: dict[int, int]
) -> list[Row]:
    rows = []
    for size in sizes:
        request = good_request(size)
        run_clients(url, 2, 5, lambda c, i, r=request: r)  # warm up: connections, caches
        for concurrency in concurrencies:
            per_client = max(1, counts[size] // concurrency)
            outcome = run_clients(url, concurrency, per_client, lambda c, i, r=request: r)
            rows.append(Row(request.name, concurrency, outcome))
            print("  " + " | ".join(rows[-1].cells()), file=sys.stderr)
    return rows


def measure_memory(server: LiveServer, total: int, step: int) -> list[tuple[int, int]]:
    request = good_request(100)
    run_clients(server.url, 8, max(1, step // 8), lambda c, i: request)  # warm up
    samples = [(0, server.memory_bytes())]
    done = 0
    while done < total:
        outcome = run_clients(server.url, 8, step // 8, lambda c, i: request)
        if outcome.errors:
            raise RuntimeError(f"errors during the memory run: {outcome.errors[:3]}")
        done += outcome.count
        samples.append((done, server.memory_bytes()))
    return samples


def measure_mix(
    url: str, good: int, bad_rounds: int
) -> tuple[Row, dict[str, tuple[int, int]], list[str]]:
    """Good requests on 8 clients while 2 more send every kind of bad request in turn."""
    request = good_request(100)
    bad = bad_requests()
    bad_outcomes: list[Outcome] = []

    def bad_client() -> None:
        outcome = run_clients(url, 1, bad_rounds * len(bad), lambda c, i: bad[i % len(bad)])
        bad_outcomes.append(outcome)

    troublemakers = [threading.Thread(target=bad_client) for _ in range(2)]
    for thread in troublemakers:
        thread.start()
    good_outcome = run_clients(url, 8, good // 8, lambda c, i: request)
    for thread in troublemakers:
        thread.join()
    problems = [error for outcome in bad_outcomes for error in outcome.errors]
    tally = {}
    for kind in bad:
        sent = bad_rounds * len(troublemakers)
        wrong = sum(1 for error in problems if error.split(":", 1)[0] == kind.name)
        tally[kind.name] = (sent, sent - wrong)
    return Row(f"{request.name}, with bad requests", 8, good_outcome), tally, problems


def measure_overhead(repeats: dict[int, int]) -> list[tuple[str, float, float, float]]:
    """The request work in the calling thread, through a ready worker, and in a new process.

    No HTTP: :func:`service.operations.boolean` on the same bodies as above, timed one
    way after the other, round after round, so that noise from the machine spreads
    over all three; medians (seconds).
    """
    from service import operations
    from service.pool import KernelPool

    pool = KernelPool(1)
    pool.start()
    rows = []
    try:
        for size, count in repeats.items():
            args = (good_request(size).body, 10**9)
            inline, ready, fresh = [], [], []
            for _ in range(count):
                began = time.perf_counter()
                operations.boolean(*args)
                inline.append(time.perf_counter() - began)
                began = time.perf_counter()
                pool.call(operations.boolean, args, 60)
                ready.append(time.perf_counter() - began)
                began = time.perf_counter()
                single = KernelPool(1)  # a process per request: fork, work, kill
                single.start()
                single.call(operations.boolean, args, 60)
                single.close()
                fresh.append(time.perf_counter() - began)
            rows.append(
                (
                    f"{size} vertices",
                    statistics.median(inline),
                    statistics.median(ready),
                    statistics.median(fresh),
                )
            )
    finally:
        pool.close()
    return rows


def run(quick: bool, workers: int, kernel_processes: int | None) -> Report:
    started = time.perf_counter()
    sizes = [100, 10_000]
    concurrencies = [1, 8] if quick else [1, 8, 64]
    counts = {100: 64, 10_000: 16} if quick else {100: 2000, 10_000: 256}
    load = os.getloadavg()
    report = Report(
        settings={
            "workers": workers,
            "kernel_processes": kernel_processes if kernel_processes is not None else "CPUs",
            "quick": quick,
            "cpus": os.cpu_count(),
            "python": platform.python_version(),
            "machine": platform.machine(),
        }
    )
    print("throughput (worker processes):", file=sys.stderr)
    with LiveServer(workers=workers, env=server_env(kernel_processes)) as server:
        report.throughput = measure_throughput(server.url, sizes, concurrencies, counts)
        print("memory:", file=sys.stderr)
        total, step = (400, 200) if quick else (10_000, 1000)
        report.memory = measure_memory(server, total, step)
        print(f"  {report.memory}", file=sys.stderr)
    print("mix with bad requests:", file=sys.stderr)
    with LiveServer(workers=workers, env=server_env(kernel_processes, strict=True)) as server:
        good, rounds = (80, 1) if quick else (2000, 5)
        report.mix_good, report.mix_bad, report.mix_errors = measure_mix(server.url, good, rounds)
        print("  " + " | ".join(report.mix_good.cells()), report.mix_bad, file=sys.stderr)
    print("throughput (work in the request thread):", file=sys.stderr)
    with LiveServer(workers=workers, env=server_env(0)) as server:
        report.inline = measure_throughput(server.url, [100, 10_000], concurrencies, counts)
    print("isolation overhead, in process:", file=sys.stderr)
    report.overhead = measure_overhead({100: 10, 10_000: 3} if quick else {100: 300, 10_000: 40})
    print(f"  {report.overhead}", file=sys.stderr)
    report.settings["load"] = f"{load[0]:.1f} at the start, {os.getloadavg()[0]:.1f} at the end"
    report.seconds = time.perf_counter() - started
    return report


# ---------------------------------------------------------------------- report


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(row) + " |" for row in rows]


HEADER = ["request", "concurrency", "requests", "requests/s", "p50 ms", "p99 ms", "errors"]


def markdown(report: Report) -> str:
    s = report.settings
    mb = 1024 * 1024
    lines = [
        BEGIN,
        "",
        f"Measured with `{COMMAND}` ({'quick' if s['quick'] else 'full'} run, "
        f"{report.seconds:.0f} s): `geom serve --workers {s['workers']}`, kernel processes: "
        f"{s['kernel_processes']}, on {s['cpus']} CPUs ({s['machine']}, Python {s['python']}), "
        f"the client on the same machine; load average {s['load']} (the machine is shared).",
        "",
        "**Throughput and latency** (`POST /v1/boolean`, intersection of two overlapping",
        "~circles; one keep-alive connection per client; every answer checked):",
        "",
        *_table(HEADER, [row.cells() for row in report.throughput]),
        "",
        "**Without isolation** (`GEOM_KERNEL_PROCESSES=0`: the work in the request thread, the",
        "time limit not enforced), for the cost of the worker processes:",
        "",
        *_table(HEADER, [row.cells() for row in report.inline]),
        "",
        "**The cost of isolation**, without HTTP or client (`service.operations.boolean` on the",
        "same bodies; medians, one way after the other so that the machine's noise spreads",
        "over all three):",
        "",
        *_table(
            [
                "request",
                "in the thread ms",
                "in a ready worker ms",
                "overhead ms",
                "in a new process ms",
            ],
            [
                [
                    label,
                    f"{inline * 1e3:.2f}",
                    f"{ready * 1e3:.2f}",
                    f"{(ready - inline) * 1e3:+.2f}",
                    f"{fresh * 1e3:.2f}",
                ]
                for label, inline, ready, fresh in report.overhead
            ],
        ),
        "",
        "**Memory** (proportional set size of the server and all its processes) over "
        f"{report.memory[-1][0]:,} requests of 100 vertices at concurrency 8:",
        "",
        *_table(
            ["requests done", "PSS MiB"],
            [[f"{done:,}", f"{pss / mb:.1f}"] for done, pss in report.memory],
        ),
        "",
        f"Growth after the warm-up: {report.memory_growth / mb:+.1f} MiB.",
        "",
    ]
    if report.mix_good is not None:
        lines += [
            "**Bad requests in the mix**: good requests on 8 clients while 2 more clients send,",
            "in turn, each kind of bad request below, to a server with small limits",
            f"(`GEOM_TIMEOUT_SECONDS={TIMEOUT_SECONDS:g}`, `GEOM_MAX_BODY_BYTES={MAX_BODY_BYTES}`,",
            f"`GEOM_MAX_VERTICES={MAX_VERTICES}`); each one past the time limit holds a worker",
            f"process for {TIMEOUT_SECONDS:g} s, until it is killed:",
            "",
            *_table(HEADER, [report.mix_good.cells()]),
            "",
            *_table(
                ["bad request", "sent", "answered as expected"],
                [[name, str(sent), str(right)] for name, (sent, right) in report.mix_bad.items()],
            ),
            "",
        ]
    lines += [f"Errors (wrong or failed answers) in all runs: {len(report.errors)}.", "", END]
    return "\n".join(lines)


def write(report: Report, path: Path) -> None:
    text = path.read_text(encoding="utf-8") if path.exists() else f"{BEGIN}\n{END}\n"
    if BEGIN not in text or END not in text:
        raise SystemExit(f"{path} has no {BEGIN} ... {END} section to replace")
    before, rest = text.split(BEGIN, 1)
    _, after = rest.split(END, 1)
    path.write_text(before + markdown(report) + after, encoding="utf-8")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="a small run (CI)")
    parser.add_argument("--workers", type=int, default=1, help="geom serve --workers")
    parser.add_argument(
        "--kernel-processes", type=int, default=None, help="GEOM_KERNEL_PROCESSES (default: CPUs)"
    )
    parser.add_argument("--write", type=Path, help="replace the figures section of this file")
    args = parser.parse_args(argv)
    report = run(args.quick, args.workers, args.kernel_processes)
    text = markdown(report)
    print(text)
    if args.write:
        write(report, args.write)
        print(f"wrote {args.write}", file=sys.stderr)
    if report.errors:
        print(f"{len(report.errors)} errors, e.g. {report.errors[:3]}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
