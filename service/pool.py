"""Request work in worker processes that are killed past their time limit.

The kernel releases the GIL but cannot be interrupted: a thread that has
called it runs to the end however long that takes. So that a request past its
time limit really stops using the CPU, the service does each request's work
(:mod:`service.operations`: parse, validate, compute, serialize) in a worker
process: the request thread sends it the body bytes, waits for the answer
until the time limit, and then kills the process (``SIGKILL``).

Waiting for a free worker is bounded by the same limit, but apart: a call that
gets no worker in that time fails with :class:`PoolBusy` (the service answers
503, retry later), and one that gets a worker has the whole limit for its work.

The pool keeps ``processes`` workers ready. When all are busy, a call waits
for one, unless one of them has spent ``grow_after`` seconds of CPU time on
its task (20 ms; a 10^4-vertex request needs about 10): then the work in the
way is slow, and the call starts a new worker
(up to ``max_processes``), so that a few slow requests cannot hold up quick
ones (the operating system shares the CPUs among the busy workers). Quick
requests contending for the CPUs do not grow the pool (CPU time, unlike
elapsed time, does not grow with contention): more processes than CPUs cost
memory and throughput. (Lowering the priority of the slow workers was tried: quick
requests gained little, and a legitimate heavy request could be starved into
its time limit.) Workers beyond ``processes`` stop after being idle for
``idle_seconds``; killed or crashed workers are replaced up to ``processes``.

Workers are forked from a ``forkserver`` that has imported geom once, so a new
one is ready in milliseconds, and forking never happens in the multi-threaded
server process itself. A new worker is handed work only once it has said it is
ready: its start-up after the fork (multiprocessing runs the main module again in
the child) used to be counted as CPU time on its first task, and on a loaded machine
made quick work look slow and grow the pool. The cost is one pipe round trip per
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
import signal
import threading
import time
from collections import deque
from collections.abc import Callable
from multiprocessing.connection import Connection
from multiprocessing.process import BaseProcess
from typing import Any

from geom.errors import KernelError

__all__ = ["KernelPool", "KernelTimeout", "PoolBusy", "PoolClosed", "default_processes"]

log = logging.getLogger("geom.service")

# Forked children share these pages with the forkserver instead of importing again.
_PRELOAD = ["service.operations"]

# A worker's first message, once it is ready for work; how long to wait for it.
_READY = "ready"
_START_SECONDS = 60.0


class KernelTimeout(Exception):
    """The work did not finish in time; its worker process was killed."""


class PoolBusy(Exception):
    """No worker became free in time; the work was not started."""


class PoolClosed(Exception):
    """The pool is shutting down."""


def default_processes() -> int:
    """One worker per CPU this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _serve(connection: Connection) -> None:
    """Worker main loop: ``(function, args)`` in, ``(ok, value)`` out, until EOF.

    Functions travel by reference (module and name), as pickle sends them.
    """
    # Ctrl-C reaches the whole process group; the server decides when workers end.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # Started: the pool measures a worker's CPU time on a task only from here on, so
    # that its start-up after the fork (multiprocessing runs the main module again) is
    # not mistaken for slow work.
    connection.send(_READY)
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


_TICKS = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100


def _cpu_seconds(pid: int | None) -> float:
    """CPU time a process's main thread has used (where the work runs); -1 where /proc
    cannot tell.

    The scheduler's own count (``/proc/PID/schedstat``, nanoseconds) where there is one:
    user and system time in ``/proc/PID/stat`` are sampled at clock ticks (10 ms), and
    on a virtual machine whose CPU the host takes away now and then, a worker that ran
    for a few microseconds around a tick was charged the whole tick — twice in one quick
    task was enough to look slow and grow the pool.
    """
    try:
        with open(f"/proc/{pid}/schedstat", "rb") as file:
            return int(file.read().split()[0]) / 1e9
    except (OSError, IndexError, ValueError):
        pass
    try:
        with open(f"/proc/{pid}/stat", "rb") as file:
            fields = file.read().rsplit(b")", 1)[1].split()
    except (OSError, IndexError):
        return -1.0
    return (int(fields[11]) + int(fields[12])) / _TICKS  # utime, stime (fields 14, 15)


class _Worker:
    __slots__ = ("connection", "last_used", "process")

    def __init__(self, process: BaseProcess, connection: Connection) -> None:
        self.process = process
        self.connection = connection
        self.last_used = time.monotonic()


class KernelPool:
    """Worker processes shared by the request threads.

    Parameters
    ----------
    processes : int
        Workers kept ready; ``0`` runs the work in the calling thread (no
        isolation, no enforced time limit).
    max_processes : int, optional
        Most workers at once (default ``max(processes + 2, 2 * processes)``:
        room for as many slow tasks as there are ready workers; more processes
        than that on the CPUs cost 25-50 % of throughput, measured with
        uniformly heavy requests, for nothing); a call that
        finds them all busy waits for one (see :meth:`call`).
    grow_after : float
        A call that finds every worker busy starts another one only once some
        worker has spent this much CPU time (seconds) on its task.
    idle_seconds : float
        Workers beyond ``processes`` stop after this long unused.
    on_restart : callable, optional
        Called with a reason (``"timeout"``, ``"crash"``) whenever a worker is
        killed or found dead; the service counts these in its metrics.
    """

    def __init__(
        self,
        processes: int,
        max_processes: int | None = None,
        *,
        grow_after: float = 0.02,
        idle_seconds: float = 60.0,
        on_restart: Callable[[str], None] | None = None,
    ) -> None:
        if processes < 0:
            raise ValueError(f"processes must be >= 0, got {processes}")
        self.processes = processes
        default = max(processes + 2, 2 * processes)
        self.max_processes = max(processes, max_processes or default)
        self.grow_after = grow_after
        self.idle_seconds = idle_seconds
        self._on_restart = on_restart
        self._idle: deque[_Worker] = deque()  # most recently used on the right
        self._workers: set[_Worker] = set()
        self._busy: dict[_Worker, tuple[float, float]] = {}  # since: (elapsed, CPU) time
        self._size = 0  # workers alive or being started
        self._condition = threading.Condition()
        self._started = False
        self._closed = False
        self._context = multiprocessing.get_context("forkserver")

    # ------------------------------------------------------------------ lifecycle

    def start(self) -> None:
        """Start the ready workers (idempotent; also done on first use)."""
        with self._condition:
            if self._started or self._closed:
                return
            self._started = True
            if not self.processes:
                return
            self._context.set_forkserver_preload(_PRELOAD)
            self._size += self.processes
        for _ in range(self.processes):
            self._release(self._spawn())

    def close(self) -> None:
        """Stop every worker; calls in flight fail with :class:`PoolClosed`."""
        with self._condition:
            self._closed = True
            workers = list(self._workers)
            self._workers.clear()
            self._idle.clear()
            self._condition.notify_all()
        for worker in workers:
            worker.connection.close()
            worker.process.kill()
        for worker in workers:
            worker.process.join(timeout=5)

    @property
    def ready(self) -> bool:
        """True when the pool is started, open and has a live worker (or needs none)."""
        if self._closed:
            return False
        if not self.processes:
            return True
        with self._condition:
            return self._started and any(w.process.is_alive() for w in self._workers)

    def pids(self) -> list[int]:
        """Process ids of the current workers."""
        with self._condition:
            return sorted(w.process.pid for w in self._workers if w.process.pid is not None)

    def _spawn(self) -> _Worker:
        """Start one worker (its slot in ``_size`` is already taken)."""
        process: BaseProcess | None = None
        try:
            parent, child = self._context.Pipe(duplex=True)
            process = self._context.Process(
                target=_serve, args=(child,), name="geom-kernel", daemon=True
            )
            process.start()
            child.close()
            # Ready before it counts: see _serve.
            try:
                started = parent.poll(_START_SECONDS) and parent.recv() == _READY
            except (EOFError, OSError):
                started = False
            if not started:
                raise KernelError(
                    f"a kernel worker process did not start (exit code {process.exitcode})"
                )
        except BaseException:
            if process is not None and process.pid is not None:
                process.kill()
                process.join(timeout=5)
            with self._condition:
                self._size -= 1
                self._condition.notify()
            raise
        worker = _Worker(process, parent)
        with self._condition:
            closed = self._closed
            if not closed:
                self._workers.add(worker)
        if closed:
            process.kill()
            process.join(timeout=5)
            raise PoolClosed("the service is shutting down")
        return worker

    def _release(self, worker: _Worker) -> None:
        """Make ``worker`` idle again; stop extra workers idle for too long."""
        now = time.monotonic()
        worker.last_used = now
        stale: list[_Worker] = []
        with self._condition:
            self._busy.pop(worker, None)
            if self._closed:
                return
            self._idle.append(worker)
            while (
                self._size > self.processes
                and len(self._idle) > 1
                and now - self._idle[0].last_used > self.idle_seconds
            ):
                old = self._idle.popleft()
                self._workers.discard(old)
                self._size -= 1
                stale.append(old)
            self._condition.notify()
        for old in stale:
            old.connection.close()  # it sees EOF and exits
            threading.Thread(target=old.process.join, daemon=True).start()

    def _retire(self, worker: _Worker, reason: str) -> None:
        """Kill ``worker``; start a replacement if fewer than ``processes`` remain."""
        with self._condition:
            self._busy.pop(worker, None)
            if worker in self._workers:
                self._workers.discard(worker)
                self._size -= 1
            replace = not self._closed and self._size < self.processes
            if replace:
                self._size += 1
            self._condition.notify()
        worker.process.kill()
        worker.connection.close()
        threading.Thread(target=worker.process.join, daemon=True).start()
        if self._on_restart is not None:
            self._on_restart(reason)
        if replace:
            threading.Thread(target=self._replace, name="geom-kernel-restart").start()

    def _replace(self) -> None:
        try:
            self._release(self._spawn())
        except PoolClosed:
            pass
        except Exception:  # pragma: no cover - the next call spawns one instead
            log.exception("could not start a kernel worker process")

    # ------------------------------------------------------------------ calls

    def call(
        self,
        function: Callable[..., Any],
        args: tuple[Any, ...],
        timeout: float,
        deadline: float | None = None,
    ) -> Any:
        """Run ``function(*args)`` in a worker and return its result.

        ``function`` must be importable by name (a module-level function) and
        ``args`` picklable. The call waits at most ``timeout`` seconds for a
        free worker, and then gives the work ``timeout`` seconds; ``deadline``
        (a :func:`time.monotonic` time) caps both. Exceptions raised by
        ``function`` are raised here.

        Raises
        ------
        PoolBusy
            No worker became free in time (nothing was started).
        KernelTimeout
            The work did not finish in time; its worker was killed.
        KernelError
            The worker process died (it is replaced).
        PoolClosed
            The pool was closed.
        """
        if not self.processes:
            return function(*args)
        if not self._started:
            self.start()
        now = time.monotonic()
        cap = float("inf") if deadline is None else deadline
        worker = self._checkout(min(now + timeout, cap))
        stop = min(time.monotonic() + timeout, cap)
        try:
            try:
                worker.connection.send((function, args))
            except (AttributeError, TypeError, ValueError, pickle.PicklingError):
                self._release(worker)  # nothing was sent: a caller's mistake
                raise
            if not worker.connection.poll(max(stop - time.monotonic(), 0.0)):
                self._retire(worker, "timeout")
                raise KernelTimeout("the work did not finish in time and was stopped")
            ok, value = worker.connection.recv()
        except (EOFError, OSError) as error:
            if self._closed:
                raise PoolClosed("the service is shutting down") from None
            worker.process.join(timeout=1)
            code = worker.process.exitcode
            self._retire(worker, "crash")
            raise KernelError(
                f"the kernel worker process died (exit code {code}); it has been replaced"
            ) from error
        self._release(worker)
        if ok:
            return value
        raise value

    def _slow_workers(self, now: float) -> list[_Worker]:
        """Busy workers that have used ``grow_after`` of CPU time on their task.

        Elapsed time decides instead only where /proc cannot tell CPU time (then
        ten times as much), never on a loaded machine: there more processes would
        not help.
        """
        slow = []
        for worker, (since, cpu) in self._busy.items():
            elapsed = now - since
            if elapsed < self.grow_after:
                continue  # CPU time cannot exceed elapsed time
            used = _cpu_seconds(worker.process.pid)
            if used < 0 or cpu < 0:
                if elapsed >= 10 * self.grow_after:
                    slow.append(worker)
            elif used - cpu >= self.grow_after:
                slow.append(worker)
        return slow

    def _checkout(self, deadline: float) -> _Worker:
        """An idle worker; a new one if all are busy, one for long, and there is room."""
        while True:
            dead: list[_Worker] = []
            found: _Worker | None = None
            spawn = False
            with self._condition:
                while True:
                    if self._closed:
                        raise PoolClosed("the service is shutting down")
                    while self._idle and found is None:
                        candidate = self._idle.pop()
                        if candidate.process.is_alive():
                            found = candidate
                        else:
                            dead.append(candidate)
                    if found is not None or dead:
                        break
                    now = time.monotonic()
                    pause = 1.0
                    if self._size < self.max_processes and self._busy:
                        if self._slow_workers(now):
                            self._size += 1
                            spawn = True
                            break
                        # look again soon: a busy worker may become slow meanwhile
                        pause = self.grow_after / 2
                    remaining = deadline - now
                    if remaining <= 0:
                        raise PoolBusy("no kernel process became free in time")
                    self._condition.wait(min(remaining, pause))
                if found is not None:
                    self._busy[found] = (time.monotonic(), _cpu_seconds(found.process.pid))
            for worker in dead:
                self._retire(worker, "crash")
            if found is not None:
                return found
            if spawn:
                worker = self._spawn()
                with self._condition:
                    self._busy[worker] = (time.monotonic(), _cpu_seconds(worker.process.pid))
                return worker
