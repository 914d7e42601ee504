"""The service's pages without the internet: /docs and /redoc load their scripts from
the service itself, ``HEAD /`` is answered, and ``/favicon.ico`` is served."""

from __future__ import annotations

import re
import struct
from collections.abc import Iterator

import pytest
from fastapi.testclient import TestClient

from service.main import create_app
from service.settings import Settings


@pytest.fixture
def client() -> Iterator[TestClient]:
    with TestClient(create_app(Settings(kernel_processes=0))) as test_client:
        yield test_client


def assets(page: str) -> list[str]:
    """Every script, stylesheet and icon a page loads."""
    return re.findall(r"""(?:src|href)\s*=\s*["']([^"']+)["']""", page)


@pytest.mark.parametrize("path", ["/docs", "/redoc"])
def test_the_docs_load_with_no_network(client: TestClient, path: str) -> None:
    page = client.get(path)
    assert page.status_code == 200
    loaded = assets(page.text)
    assert loaded, "the page loads its scripts"
    for url in loaded:
        # nothing from another host: a CDN is the blank page the issue saw offline
        assert url.startswith("/"), url
        assert not url.startswith("//"), url
        answer = client.get(url)
        assert answer.status_code == 200, url
        assert len(answer.content) > 0
    scripts = [url for url in loaded if url.endswith(".js")]
    assert scripts
    assert "openapi.json" in page.text


def test_swagger_ui_is_one_that_reads_openapi_3_1(client: TestClient) -> None:
    """FastAPI writes OpenAPI 3.1, which Swagger UI renders from version 5 on."""
    page = client.get("/docs").text
    (script,) = [url for url in assets(page) if url.endswith("swagger-ui-bundle.js")]
    bundle = client.get(script).text
    (major,) = re.findall(r'PACKAGE_VERSION:"(\d+)\.\d+\.\d+"', bundle)
    assert client.get("/openapi.json").json()["openapi"].startswith("3.1")
    assert int(major) >= 5


def test_head_of_the_viewer_page(client: TestClient) -> None:
    head = client.head("/")
    assert head.status_code == 200
    assert head.headers["content-type"].startswith("text/html")
    assert head.content == b""
    assert int(head.headers["content-length"]) == len(client.get("/").content)


def test_favicon(client: TestClient) -> None:
    icon = client.get("/favicon.ico")
    assert icon.status_code == 200
    assert icon.headers["content-type"] == "image/vnd.microsoft.icon"
    reserved, kind, count = struct.unpack("<HHH", icon.content[:6])
    assert (reserved, kind, count) == (0, 1, 1)  # an ICO file of one image
    width, height = icon.content[6], icon.content[7]
    assert (width, height) == (32, 32)
    assert icon.content[22:30] == b"\x89PNG\r\n\x1a\n"
    assert client.head("/favicon.ico").status_code == 200
    assert '<link rel="icon" href="/favicon.ico">' in client.get("/").text
