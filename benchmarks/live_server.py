"""A real ``geom serve`` process on loopback, for the tests and the load benchmark.

::

    with LiveServer(workers=1, env={"GEOM_TIMEOUT_SECONDS": "5"}) as server:
        urllib.request.urlopen(server.url + "/healthz")

The server binds 127.0.0.1 on a free port and is ready (``/readyz`` answers
200) when the ``with`` block starts; it is stopped with SIGTERM (then SIGKILL)
when the block ends. Only loopback is ever used.
"""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path
from types import TracebackType
from typing import BinaryIO

REPO = Path(__file__).resolve().parent.parent
HOST = "127.0.0.1"


def free_port() -> int:
    """A port that was free a moment ago on 127.0.0.1."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind((HOST, 0))
        port: int = probe.getsockname()[1]
        return port


class LiveServer:
    """``python -m geom.cli serve`` in a subprocess (its own process group)."""

    def __init__(
        self,
        *,
        workers: int = 1,
        env: dict[str, str] | None = None,
        startup_timeout: float = 60.0,
    ) -> None:
        self.workers = workers
        self.env = env or {}
        self.startup_timeout = startup_timeout
        self.port = 0
        self.process: subprocess.Popen[bytes] | None = None
        self.log_path: Path | None = None
        self.output = ""
        self.leftovers: list[int] = []

    @property
    def url(self) -> str:
        return f"http://{HOST}:{self.port}"

    def start(self) -> LiveServer:
        environment = {**os.environ, **self.env}
        environment.pop("PROMETHEUS_MULTIPROC_DIR", None)  # geom serve makes its own
        for attempt in range(3):
            self.port = free_port()
            log = self._open_log()
            command = [sys.executable, "-m", "geom.cli", "serve", "--host", HOST]
            command += ["--port", str(self.port), "--workers", str(self.workers)]
            self.process = subprocess.Popen(
                command,
                cwd=REPO,
                env=environment,
                stdout=log,
                stderr=subprocess.STDOUT,
                start_new_session=True,
            )
            log.close()
            if self._wait_ready():
                return self
            self.stop()
            if attempt == 2:
                break
        raise RuntimeError(f"geom serve did not become ready; log: {self.log()}")

    def _open_log(self) -> BinaryIO:
        if self.log_path is not None:
            self.log_path.unlink(missing_ok=True)
        handle, path = tempfile.mkstemp(prefix="geom-serve-", suffix=".log")
        self.log_path = Path(path)
        return os.fdopen(handle, "wb")

    def log(self) -> str:
        """What the server printed."""
        if self.log_path is None or not self.log_path.exists():
            return ""
        return self.log_path.read_text(errors="replace")

    def _wait_ready(self) -> bool:
        assert self.process is not None
        deadline = time.monotonic() + self.startup_timeout
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                return False  # e.g. the port was taken meanwhile
            try:
                with urllib.request.urlopen(self.url + "/readyz", timeout=2) as response:
                    if response.status == 200:
                        return True
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                pass
            time.sleep(0.1)
        return False

    def pids(self) -> list[int]:
        """The server's process and all its descendants (uvicorn workers, kernel processes)."""
        assert self.process is not None
        found = [self.process.pid]
        index = 0
        while index < len(found):
            # children are listed by the thread that started them
            for children in Path(f"/proc/{found[index]}/task").glob("*/children"):
                with contextlib.suppress(OSError):
                    found += [int(pid) for pid in children.read_text().split()]
            index += 1
        return found

    def memory_bytes(self) -> int:
        """Memory of the server and all its descendants: the sum of their proportional set
        sizes (a page shared by k processes counts 1/k in each), so that pages the kernel
        workers share with their forkserver are not counted once per worker."""
        total = 0
        for pid in self.pids():
            try:
                rollup = Path(f"/proc/{pid}/smaps_rollup").read_text()
            except OSError:
                continue
            for line in rollup.splitlines():
                if line.startswith("Pss:"):
                    total += int(line.split()[1]) * 1024
                    break
        return total

    def stop(self) -> int | None:
        """SIGTERM the server (as ``docker stop`` does), SIGKILL after 15 s; its exit code.

        Afterwards ``output`` holds what the server printed and ``leftovers`` the
        processes of the server that outlived it by 5 s (then killed): none, when
        it shuts down cleanly.
        """
        process = self.process
        if process is None:
            return None
        before = self.pids() if process.poll() is None else []
        if process.poll() is None:
            process.send_signal(signal.SIGTERM)
            try:
                process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait(timeout=5)
        deadline = time.monotonic() + 5
        remaining = [pid for pid in before if alive(pid)]
        while remaining and time.monotonic() < deadline:
            time.sleep(0.05)
            remaining = [pid for pid in remaining if alive(pid)]
        self.leftovers = remaining
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(process.pid, signal.SIGKILL)  # the session's stragglers, if any
        self.output = self.log()
        if self.log_path is not None:
            self.log_path.unlink(missing_ok=True)
            self.log_path = None
        return process.returncode

    def __enter__(self) -> LiveServer:
        return self.start()

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.stop()


def alive(pid: int) -> bool:
    """True for a running process (a zombie is not)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state != "Z"
