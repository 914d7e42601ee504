"""The service's load test, small: ``benchmarks/service_load.py --quick`` against real
``geom serve`` processes on 127.0.0.1 (figures in docs/service.md come from the full run).

Checks correctness under load, never speed: every answer right at concurrency 1 and 8
with ~100- and ~10^4-vertex requests, and with bad requests in the mix each bad one gets
its own status while the good ones all succeed.
"""

from __future__ import annotations

from benchmarks import service_load


def test_quick_load_run_has_no_errors() -> None:
    report = service_load.run(quick=True, workers=1, kernel_processes=None)
    assert report.errors == []
    assert [(row.label, row.concurrency) for row in report.throughput] == [
        ("100 vertices", 1),
        ("100 vertices", 8),
        ("10000 vertices", 1),
        ("10000 vertices", 8),
    ]
    assert all(row.outcome.count > 0 for row in report.throughput + report.inline)
    assert report.mix_good is not None
    assert report.mix_good.outcome.count == 80
    for name, (sent, right) in report.mix_bad.items():
        assert sent == right, name
    assert len(report.memory) >= 2
