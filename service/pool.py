"""Request work in worker processes that are killed past their deadline.

The kernel releases the GIL but cannot be interrupted: a thread that has
called it runs to the end however long that takes. So that a request past its
time limit really stops using the CPU, the service does each request's work
(:mod:`service.operations`: parse, validate, compute, serialize) in one of a few
long-lived worker processes: the request thread sends it the body bytes, waits
for the answer until the deadline, and on a timeout kills the process
(``SIGKILL``) and starts a new one in its place.

Workers are forked from a ``forkserver`` that has imported geom once, so a
replacement is ready in milliseconds, and forking never happens in the
multi-threaded server process itself. The cost is one pipe round trip per
call, measured in ``docs/service.md``.

:class:`KernelPool` with ``processes=0`` runs the work in the calling thread
instead (no isolation; the time limit cannot be enforced), which is what the
benchmarks compare against.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import pickle
import queue
import signal
import threading
import time
from collections.abc import Callable
from multiprocessing.connection import Connection
from multiprocessing.process import BaseProcess
from typing import Any

from geom.errors import KernelError

__all__ = ["KernelPool", "KernelTimeout", "PoolClosed"]

log = logging.getLogger("geom.service")

# Forked children share these pages with the forkserver instead of importing again.
_PRELOAD = ["service.operations"]


class KernelTimeout(Exception):
    """The call did not finish by its deadline (it was stopped, or never started)."""

    def __init__(self, message: str, *, started: bool) -> None:
        super().__init__(message)
        self.started = started


class PoolClosed(Exception):
    """The pool is shutting down."""


def _serve(connection: Connection) -> None:
    """Worker main loop: ``(function, args)`` in, ``(ok, value)`` out, until EOF.

    Functions travel by reference (module and name), as pickle sends them.
    """
    # Ctrl-C reaches the whole process group; the server decides when workers end.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    while True:
        try:
            function, args = connection.recv()
        except (EOFError, OSError):
            return
        try:
            reply: tuple[bool, Any] = (True, function(*args))
        except Exception as error:  # returned to the caller, who raises it
            reply = (False, error)
        try:
            connection.send(reply)
        except Exception as error:  # an unpicklable exception: say what it was
            connection.send((False, KernelError(f"{type(error).__name__}: {error}")))


class _Worker:
    __slots__ = ("connection", "jobs", "process")

    def __init__(self, process: BaseProcess, connection: Connection) -> None:
        self.process = process
        self.connection = connection
        self.jobs = 0


class KernelPool:
    """A fixed number of worker processes shared by the request threads.

    Parameters
    ----------
    processes : int
        Number of worker processes; ``0`` runs kernel calls in the calling
        thread (no isolation, no enforced time limit).
    on_restart : callable, optional
        Called with a reason (``"timeout"``, ``"crash"``) whenever a worker is
        replaced; the service counts these in its metrics.
    """

    def __init__(self, processes: int, on_restart: Callable[[str], None] | None = None) -> None:
        if processes < 0:
            raise ValueError(f"processes must be >= 0, got {processes}")
        self.processes = processes
        self._on_restart = on_restart
        self._idle: queue.SimpleQueue[_Worker] = queue.SimpleQueue()
        self._workers: set[_Worker] = set()
        self._lock = threading.Lock()
        self._started = False
        self._closed = False
        self._context = multiprocessing.get_context("forkserver")

    # ------------------------------------------------------------------ lifecycle

    def start(self) -> None:
        """Start the worker processes (idempotent; also done on first use)."""
        with self._lock:
            if self._started or self._closed:
                return
            self._started = True
            if self.processes:
                self._context.set_forkserver_preload(_PRELOAD)
        for _ in range(self.processes):
            self._add_worker()

    def close(self) -> None:
        """Stop every worker; calls in flight fail with :class:`PoolClosed`."""
        with self._lock:
            self._closed = True
            workers = list(self._workers)
            self._workers.clear()
        for worker in workers:
            worker.connection.close()
            worker.process.kill()
        for worker in workers:
            worker.process.join(timeout=5)

    @property
    def ready(self) -> bool:
        """True when the pool is started, open and has at least one live worker."""
        if self._closed:
            return False
        if not self.processes:
            return True
        with self._lock:
            return self._started and any(w.process.is_alive() for w in self._workers)

    def pids(self) -> list[int]:
        """Process ids of the current workers."""
        with self._lock:
            return sorted(w.process.pid for w in self._workers if w.process.pid is not None)

    def _add_worker(self) -> None:
        parent, child = self._context.Pipe(duplex=True)
        process = self._context.Process(
            target=_serve, args=(child,), name="geom-kernel", daemon=True
        )
        process.start()
        child.close()
        worker = _Worker(process, parent)
        with self._lock:
            if self._closed:
                process.kill()
                return
            self._workers.add(worker)
        self._idle.put(worker)

    def _retire(self, worker: _Worker, reason: str) -> None:
        """Kill ``worker`` and start a replacement in the background."""
        with self._lock:
            self._workers.discard(worker)
            closed = self._closed
        worker.process.kill()
        worker.connection.close()
        threading.Thread(target=worker.process.join, daemon=True).start()
        if self._on_restart is not None:
            self._on_restart(reason)
        if not closed:
            threading.Thread(target=self._add_worker, name="geom-kernel-restart").start()

    # ------------------------------------------------------------------ calls

    def call(self, function: Callable[..., Any], args: tuple[Any, ...], deadline: float) -> Any:
        """Run ``function(*args)`` in a worker and return its result.

        ``function`` must be importable by name (a module-level function) and
        ``args`` picklable. ``deadline`` is a :func:`time.monotonic` time.
        Exceptions raised by ``function`` are raised here.

        Raises
        ------
        KernelTimeout
            No worker became free, or the worker did not answer, by the
            deadline; in the second case the worker was killed.
        KernelError
            The worker process died (it is replaced).
        PoolClosed
            The pool was closed.
        """
        if not self.processes:
            return function(*args)
        if not self._started:
            self.start()
        worker = self._checkout(deadline)
        try:
            try:
                worker.connection.send((function, args))
            except (AttributeError, TypeError, ValueError, pickle.PicklingError):
                self._idle.put(worker)  # nothing was sent: a caller's mistake
                raise
            remaining = deadline - time.monotonic()
            if not worker.connection.poll(max(remaining, 0.0)):
                self._retire(worker, "timeout")
                raise KernelTimeout("the kernel did not finish in time", started=True)
            ok, value = worker.connection.recv()
        except (EOFError, OSError) as error:
            if self._closed:
                raise PoolClosed("the service is shutting down") from None
            code = worker.process.exitcode
            self._retire(worker, "crash")
            raise KernelError(
                f"the kernel worker process died (exit code {code}); it has been replaced"
            ) from error
        worker.jobs += 1
        self._idle.put(worker)
        if ok:
            return value
        raise value

    def _checkout(self, deadline: float) -> _Worker:
        while True:
            if self._closed:
                raise PoolClosed("the service is shutting down")
            remaining = deadline - time.monotonic()
            try:
                # wake up now and then to notice a closed pool
                worker = self._idle.get(timeout=max(min(remaining, 1.0), 0.0))
            except queue.Empty:
                if time.monotonic() >= deadline:
                    raise KernelTimeout(
                        "no kernel process became free in time", started=False
                    ) from None
                continue
            if worker.process.is_alive():
                return worker
            self._retire(worker, "crash")


def default_processes() -> int:
    """One worker per CPU this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1
