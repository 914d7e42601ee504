"""Every command in the README's shell blocks runs as written from the repository root.

The ``geom`` commands run one after the other in a scratch folder that sees the
repository's ``tests/`` (so what one writes, the next can read, and nothing lands in
the source tree); the ``curl`` examples are sent to the service's app; the rest
(building and serving, the container) are listed below with the reason they are not
run here, and a command in none of these groups fails the test."""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"

NOT_RUN = {
    "scripts/serve": "serves until stopped (geom serve is tested in test_cli.py)",
    "scripts/test": "runs this test suite",
    "docker": "no Docker engine on the machines the tests run on",
}
"""Command words the test does not run, and why."""


def shell_commands(markdown: str) -> list[str]:
    """The commands of the ``sh`` blocks, a command with an open quote joined to the
    lines that close it (comments are left for the shell).

    >>> shell_commands("```sh\\ngeom info x  # say\\ncurl -d '{\\n}'\\n```\\n")
    ['geom info x  # say', "curl -d '{\\n}'"]
    """
    commands = []
    for block in re.findall(r"```(?:sh|bash)\n(.*?)```", markdown, flags=re.S):
        pending = ""
        for line in block.splitlines():
            text = f"{pending}\n{line}" if pending else line
            try:
                words = shlex.split(text, comments=True)
            except ValueError:  # an open quote: the command goes on
                pending = text
                continue
            pending = ""
            if words:
                commands.append(text)
    return commands


COMMANDS = shell_commands(README.read_text())


def kind(command: str) -> str:
    first = command.split()[0]
    if first == "geom":
        return "geom"
    if first == "curl":
        return "curl"
    if first in NOT_RUN:
        return "not run"
    return "unknown"


def test_every_command_is_run_or_said_why_not() -> None:
    assert [c for c in COMMANDS if kind(c) == "unknown"] == []
    assert sum(kind(c) == "geom" for c in COMMANDS) >= 10
    assert any(kind(c) == "curl" for c in COMMANDS)


def test_the_geom_commands_run_as_written(tmp_path: Path) -> None:
    (tmp_path / "tests").symlink_to(ROOT / "tests")
    # the geom of this interpreter's environment, as an installed geom would be found
    path = f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"
    environment = {**os.environ, "PATH": path}
    for command in (c for c in COMMANDS if kind(c) == "geom"):
        done = subprocess.run(
            ["bash", "-o", "pipefail", "-c", command],
            cwd=tmp_path,
            env=environment,
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert done.returncode == 0, f"{command}\n{done.stderr}"
        assert "Traceback" not in done.stderr, command
    # what they wrote is what they say
    wet = json.loads((tmp_path / "wet.geojson").read_text())
    assert wet["properties"]["op"] == "intersection"
    assert wet["properties"]["area"] > 0
    assert (tmp_path / "zones.gpkg").stat().st_size > 0
    assert (tmp_path / "map.svg").read_text().startswith("<svg")
    assert (tmp_path / "dry.ndjson").read_text().count("\n") > 100


@pytest.mark.parametrize("command", [c for c in COMMANDS if kind(c) == "curl"])
def test_the_curl_examples_answer(command: str) -> None:
    pytest.importorskip("fastapi")
    from fastapi.testclient import TestClient

    from service.main import create_app
    from service.settings import Settings

    words = shlex.split(command)
    url = next(w for w in words[1:] if not w.startswith("-") and "localhost" in w)
    path = "/" + url.split("/", 1)[1]
    headers = dict(
        words[i + 1].split(": ", 1) for i, word in enumerate(words) if word in ("-H", "--header")
    )
    body = next(words[i + 1] for i, word in enumerate(words) if word in ("-d", "--data"))
    with TestClient(create_app(Settings(kernel_processes=0))) as client:
        response = client.post(path, content=body, headers=headers)
    assert response.status_code == 200, response.text
    if response.headers["content-type"].startswith("application/x-ndjson"):
        lines = [json.loads(line) for line in response.text.splitlines()]
        assert lines
        assert all(line["type"] == "Feature" for line in lines)
    else:
        assert response.json()["type"] in ("Feature", "FeatureCollection")
