"""The package's boundaries, checked on the source: the front-ends (the CLI and the
HTTP service) use only geom's public API, only the core talks to the Rust extension,
and ``import geom`` loads none of the service's dependencies."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

FRONT_ENDS = sorted(
    [ROOT / "geom" / "cli.py", *(ROOT / "geom" / "commands").glob("*.py")]
    + [*(ROOT / "service").glob("*.py")]
)

CORE = {"geom/_overlay.py", "geom/shape.py", "geom/intervals.py"}
"""The modules that may import ``geom._kernel``: the operations and validation
(``_overlay``, ``shape``) and the 1-D interval booleans (``intervals``)."""


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def _geom_module(name: str) -> bool:
    return name == "geom" or name.startswith("geom.")


def private_uses(source: str) -> list[str]:
    """Every private name of geom a module imports, and every private attribute it
    reads off anything but ``self``/``cls`` (a Shape's ``_layout``, say).

    >>> private_uses("from geom import _overlay\\nimport geom._kernel\\nx = s._paths")
    ['from geom import _overlay', 'import geom._kernel', 's._paths']
    >>> private_uses("from geom.io import dumps\\nself._cache = 1\\nx = a.__class__")
    []
    """
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom) and node.module and _geom_module(node.module):
            parts = node.module.split(".")
            if any(_private(p) for p in parts) or any(_private(a.name) for a in node.names):
                found.append(ast.unparse(node))
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if _geom_module(alias.name) and any(_private(p) for p in alias.name.split(".")):
                    found.append(ast.unparse(node))
        elif isinstance(node, ast.Attribute) and _private(node.attr):
            base = node.value
            if not (isinstance(base, ast.Name) and base.id in ("self", "cls")):
                found.append(ast.unparse(node))
    return found


def kernel_imports(source: str) -> bool:
    """Whether a module imports ``geom._kernel``.

    >>> kernel_imports("from geom import _kernel"), kernel_imports("import geom")
    (True, False)
    """
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom) and node.module:
            if node.module == "geom._kernel" or (
                node.module == "geom" and any(a.name == "_kernel" for a in node.names)
            ):
                return True
        elif isinstance(node, ast.Import) and any(a.name == "geom._kernel" for a in node.names):
            return True
    return False


@pytest.mark.parametrize("path", FRONT_ENDS, ids=lambda p: str(p.relative_to(ROOT)))
def test_front_ends_use_only_the_public_api(path: Path) -> None:
    assert private_uses(path.read_text()) == []


def test_only_the_core_imports_the_kernel() -> None:
    sources = [*(ROOT / "geom").rglob("*.py"), *(ROOT / "service").rglob("*.py")]
    importers = {
        str(path.relative_to(ROOT)) for path in sources if kernel_imports(path.read_text())
    }
    assert importers <= CORE
    assert "geom/_overlay.py" in importers  # the check sees the imports it is about


def test_the_checks_see_a_violation() -> None:
    assert private_uses("from geom._overlay import Problem") == [
        "from geom._overlay import Problem"
    ]
    assert private_uses("n = feature.source._layout()") == ["feature.source._layout"]
    assert kernel_imports("import geom._kernel")


def test_import_geom_loads_no_service_dependency() -> None:
    code = (
        "import sys, geom, geom.cli\n"
        "loaded = sorted(m for m in ('fastapi', 'uvicorn', 'prometheus_client', 'starlette',"
        " 'service') if m in sys.modules)\n"
        "print(','.join(loaded))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert out.stdout.strip() == ""


def test_benchmarks_do_not_import_the_tests() -> None:
    """The tests may use the benchmarks' oracle and cases, not the other way round."""
    for path in sorted((ROOT / "benchmarks").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            modules = []
            if isinstance(node, ast.ImportFrom) and node.module:
                modules = [node.module]
            elif isinstance(node, ast.Import):
                modules = [alias.name for alias in node.names]
            for module in modules:
                assert module.split(".")[0] != "tests", f"{path.name}: {ast.unparse(node)}"
