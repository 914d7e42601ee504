"""A progress bar on standard error, shown only when it is a terminal.

Long layer work (overlay, dissolve, ``--each`` on many features) reports
``(done, total)`` to a callback; :func:`bar` gives one that redraws a line such
as ``overlay  [##########..........]  50%  1500/3000`` at most ten times a
second, and ends it with a newline. When standard error is not a terminal (a
pipe, a log file, a test) :func:`bar` gives ``None`` and nothing is written.
"""

from __future__ import annotations

import contextlib
import sys
import time
from collections.abc import Callable, Iterator
from typing import TextIO

__all__ = ["Bar", "bar", "is_terminal"]

WIDTH = 30
INTERVAL = 0.1  # seconds between redraws


def is_terminal() -> bool:
    """Whether standard error is a terminal."""
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):  # closed or replaced by something without isatty
        return False


class Bar:
    """Draws ``label [####....] 42% 420/1000`` on one line of ``stream``.

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> progress = Bar("dissolve", out)
    >>> progress(1, 4); progress(4, 4); progress.close()
    >>> out.getvalue().split("\\r")[-1]
    'dissolve [##############################] 100% 4/4\\n'
    """

    def __init__(self, label: str, stream: TextIO) -> None:
        self.label = label
        self.stream = stream
        self._last = -INTERVAL
        self._drawn = False

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        if done < total and now - self._last < INTERVAL:
            return
        self._last = now
        fraction = done / total if total else 1.0
        filled = round(WIDTH * fraction)
        self.stream.write(
            f"\r{self.label} [{'#' * filled}{'.' * (WIDTH - filled)}] "
            f"{fraction:4.0%} {done}/{total}"
        )
        self.stream.flush()
        self._drawn = True

    def close(self) -> None:
        """End the line, if anything was drawn."""
        if self._drawn:
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = False


@contextlib.contextmanager
def bar(label: str) -> Iterator[Callable[[int, int], None] | None]:
    """A :class:`Bar` on standard error when it is a terminal, else ``None``."""
    if not is_terminal():
        yield None
        return
    progress = Bar(label, sys.stderr)
    try:
        yield progress
    finally:
        progress.close()
