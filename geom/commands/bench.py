"""``geom bench [OPTIONS...]``: the benchmark, quick mode unless told otherwise.

Every option is handed to ``benchmarks.run.main`` (the benchmark of the source
tree: ``--families``, ``--ops``, ``--engines``, ``--sizes``, ``--repeats``,
``--output DIR``...; ``geom bench --help-benchmark`` lists them); ``--quick``
is added unless ``--quick`` or ``--full`` is given. The ``benchmarks`` package
lives next to ``geom`` in the repository and is not installed with it, so the
command works from a checkout (an editable install) and says so otherwise.

::

    geom bench --ops intersection --repeats 3
"""

from __future__ import annotations

import importlib
from typing import Any

import click

from geom.commands.common import fail

__all__ = ["bench"]


def _benchmark_main() -> Any:
    try:
        module = importlib.import_module("benchmarks.run")
    except ImportError as error:
        fail(
            f"the benchmark is not available ({error}): run geom bench from a geom "
            "source checkout (pip install -e .), where benchmarks/run.py lives",
            1,
        )
    main = getattr(module, "main", None)
    if not callable(main):
        fail("benchmarks.run has no main(argv) to call", 1)
    return main


@click.command(context_settings={"ignore_unknown_options": True, "allow_extra_args": True})
@click.option("--help-benchmark", is_flag=True, help="List the benchmark's own options.")
@click.argument("options", nargs=-1, type=click.UNPROCESSED)
def bench(help_benchmark: bool, options: tuple[str, ...]) -> None:
    """Run the benchmark (benchmarks/run.py), --quick unless --full is given."""
    main = _benchmark_main()
    argv = list(options)
    if help_benchmark:
        argv = ["--help"]
    elif "--quick" not in argv and "--full" not in argv:
        argv.insert(0, "--quick")
    try:
        status = main(argv)
    except SystemExit as exit_:  # argparse exits 2 on a bad option, 0 after --help
        code = exit_.code
        if isinstance(code, str):
            fail(code, 2)
        raise SystemExit(code or 0) from None
    raise SystemExit(int(status or 0))
