"""The container, checked by reading (the machines the tests run on have no Docker
engine): the Dockerfile and .dockerignore agree, what the image installs is pinned, the
crates are fetched before the sources come in, and the health check asks the port the
server listens on."""

from __future__ import annotations

import fnmatch
import http.server
import importlib.util
import re
import threading
import tomllib
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import pytest
from packaging.requirements import Requirement
from packaging.version import Version

ROOT = Path(__file__).resolve().parent.parent
DOCKERFILE = (ROOT / "Dockerfile").read_text()
LINES = [line.strip() for line in DOCKERFILE.splitlines()]


def instructions() -> list[str]:
    """The Dockerfile's instructions, continuation lines joined, comments left out."""
    out, pending = [], ""
    for line in LINES:
        if line.startswith("#") and not pending:
            continue
        pending = f"{pending} {line.rstrip(chr(92))}" if pending else line.rstrip(chr(92))
        if not line.endswith("\\"):
            if pending.strip():
                out.append(pending.strip())
            pending = ""
    return out


def copied_sources() -> list[str]:
    """The build-context paths the COPY instructions read."""
    sources = []
    for instruction in instructions():
        words = instruction.split()
        if words[0] == "COPY" and not any(w.startswith("--from") for w in words):
            sources.extend(words[1:-1])
    return sources


def ignored(path: str, patterns: list[str]) -> bool:
    """Whether .dockerignore leaves ``path`` out: the last pattern that matches it, or
    one of its folders, decides (``!`` includes again)."""
    parts = path.split("/")
    verdict = False
    for pattern in patterns:
        negated = pattern.startswith("!")
        body = pattern[1:] if negated else pattern
        for depth in range(1, len(parts) + 1):
            prefix = "/".join(parts[:depth])
            if fnmatch.fnmatchcase(prefix, body) or (
                body.startswith("**/") and fnmatch.fnmatchcase(parts[depth - 1], body[3:])
            ):
                verdict = not negated
                break
    return verdict


PATTERNS = [
    line.strip()
    for line in (ROOT / ".dockerignore").read_text().splitlines()
    if line.strip() and not line.startswith("#")
]


def test_dockerignore_is_an_allow_list_of_what_the_dockerfile_copies() -> None:
    assert PATTERNS[0] == "*"
    sources = copied_sources()
    assert "crates" in sources
    for source in sources:
        target = ROOT / source
        assert target.exists(), source
        files = [target] if target.is_file() else [p for p in target.rglob("*") if p.is_file()]
        sent = [p for p in files if not ignored(str(p.relative_to(ROOT)), PATTERNS)]
        assert sent, f"nothing of {source} reaches the build"
    # what the build does not read stays out, built files in the sources too
    for path in [
        "tests/test_api.py",
        "benchmarks/run.py",
        ".git/HEAD",
        "target/release",
        "docs/service.md",
        "crates/geom-kernel/fuzz/Cargo.toml",
        "geom/_kernel.abi3.so",
        "geom/__pycache__/io.cpython-311.pyc",
    ]:
        assert ignored(path, PATTERNS), path
    for path in [
        "geom/io.py",
        "crates/geom-kernel/src/lib.rs",
        "crates/geom-kernel/benches/families.rs",
        "docker/service.lock",
        "service/static/viewer.js",
    ]:
        assert not ignored(path, PATTERNS), path


def test_base_images_are_tagged_to_a_minor_version_and_nothing_else_is_pulled() -> None:
    images = [i.split()[1] for i in instructions() if i.startswith("FROM ")]
    assert len(images) == 2
    for image in images:
        assert re.search(r":\d+\.\d+-", image), image
    assert not any(line.startswith("# syntax=") for line in DOCKERFILE.splitlines())


def test_the_crates_are_fetched_from_the_manifests_alone() -> None:
    order = instructions()
    fetch = next(i for i, text in enumerate(order) if "cargo fetch --locked" in text)
    sources = next(i for i, text in enumerate(order) if text.startswith("COPY crates "))
    assert fetch < sources
    copied_before = [text.split()[1] for text in order[:fetch] if text.startswith("COPY ")]
    assert all(path.endswith(("Cargo.toml", "Cargo.lock")) for path in copied_before[1:])
    # the stand-ins cover every target the manifests declare
    manifest = tomllib.loads((ROOT / "crates/geom-kernel/Cargo.toml").read_text())
    for bench in manifest.get("bench", []):
        assert f"crates/geom-kernel/benches/{bench['name']}.rs" in order[fetch]


def test_the_kernel_is_stripped() -> None:
    assert any("maturin build" in i and "--strip" in i for i in instructions())


def lock() -> dict[str, tuple[Version, int]]:
    """Each locked package: its version and how many file hashes it lists."""
    text = (ROOT / "docker/service.lock").read_text()
    found = {}
    for block in re.split(r"\n(?=\S)", text):
        head = re.match(r"([A-Za-z0-9_.-]+)==([^ \\\n;]+)", block)
        if head:
            name = head.group(1).lower().replace("_", "-")
            found[name] = (Version(head.group(2)), block.count("--hash=sha256:"))
    return found


def test_the_lock_pins_every_dependency_of_the_image_with_hashes() -> None:
    assert "pip install --require-hashes --no-deps -r /tmp/service.lock" in DOCKERFILE
    locked = lock()
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    wanted = [*project["dependencies"], *project["optional-dependencies"]["service"]]
    for text in wanted:
        requirement = Requirement(text)
        name = requirement.name.lower().replace("_", "-")
        assert name in locked, f"{name} is not in docker/service.lock"
        version, hashes = locked[name]
        assert requirement.specifier.contains(version), (name, version)
        assert hashes >= 1
    assert all(hashes >= 1 for _, hashes in locked.values())


def healthcheck() -> ModuleType:
    spec = importlib.util.spec_from_file_location("healthcheck", ROOT / "docker/healthcheck.py")
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class Healthz(http.server.BaseHTTPRequestHandler):
    def do_GET(self) -> None:
        self.send_response(200 if self.path == "/healthz" else 404)
        self.end_headers()

    def log_message(self, *args: object) -> None:
        pass


@pytest.fixture
def server() -> Iterator[int]:
    httpd = http.server.HTTPServer(("127.0.0.1", 0), Healthz)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield httpd.server_address[1]
    httpd.shutdown()
    httpd.server_close()


def test_the_health_check_asks_the_port_given_as_an_argument(
    server: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``docker run geom --port N`` with GEOM_PORT still 8000: the check asks port N."""
    check = healthcheck()
    cmdline = tmp_path / "cmdline"
    cmdline.write_bytes(b"\0".join([b"tini", b"--", b"geom", b"serve", b"--port", b"%d" % server]))
    assert check.command_line(str(cmdline))[-1] == str(server)
    monkeypatch.setenv("GEOM_PORT", "8000")
    read = check.command_line
    monkeypatch.setattr(check, "command_line", lambda: read(str(cmdline)))
    assert check.main() == 0
    cmdline.write_bytes(b"\0".join([b"tini", b"--", b"geom", b"serve"]))  # GEOM_PORT: nobody
    assert check.main() == 1
    monkeypatch.setenv("GEOM_PORT", str(server))
    assert check.main() == 0
    assert 'CMD ["python", "/usr/local/lib/geom-healthcheck.py"]' in DOCKERFILE
