"""The package's boundaries, checked on the source: the front-ends (the CLI and the
HTTP service) use only geom's public API, only the core's seam (``geom/core/kernel.py``)
talks to the Rust extension, nothing outside the core uses a private name of it, the
core's modules import one way, and ``import geom`` loads none of the service's
dependencies."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

FRONT_ENDS = sorted(
    [ROOT / "geom" / "cli.py", *(ROOT / "geom" / "commands").glob("*.py")]
    + [*(ROOT / "service").glob("*.py"), *(ROOT / "geom" / "dask").glob("*.py")]
)

SEAM = "geom/core/kernel.py"
"""The one module that may import ``geom._kernel``."""

CORE = ROOT / "geom" / "core"

CORE_ORDER = [
    "kernel",
    "layout",
    "columns",
    "checks",
    "threads",
    "lift",
    "locate",
    "pipeline",
    "degenerate",
    "shape",
    "ragged",
    "problems",
    "operations",
]
"""The core's modules, each importing only those before it (the order of
``geom/core/__init__.py``'s docstring)."""


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def _geom_module(name: str) -> bool:
    return name == "geom" or name.startswith("geom.")


def private_uses(source: str) -> list[str]:
    """Every private name of geom a module imports, and every private attribute it
    reads off anything but ``self``/``cls`` (a Shape's ``_layout``, say).

    >>> private_uses("from geom import _kernel\\nimport geom._kernel\\nx = s._paths")
    ['from geom import _kernel', 'import geom._kernel', 's._paths']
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


def defined_private_names(source: str) -> set[str]:
    """The private names a module defines: top-level and nested functions and classes,
    the attributes it sets or reads on ``self``/``cls``, and ``__slots__`` entries.

    >>> sorted(defined_private_names("class A:\\n  __slots__ = ('_b',)\\n  def _c(self): self._d"))
    ['_b', '_c', '_d']
    """
    names = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef | ast.ClassDef) and _private(node.name):
            names.add(node.name)
        elif isinstance(node, ast.Attribute) and _private(node.attr):
            if isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"):
                names.add(node.attr)
        elif (
            isinstance(node, ast.Constant)
            and isinstance(node.value, str)
            and _private(node.value)
            and node.value.isidentifier()
        ):
            names.add(node.value)
    return names


def core_private_names() -> set[str]:
    """The private names the core defines (a Shape's ``_coords``, ``_operand``, ...)."""
    return set().union(*(defined_private_names(p.read_text()) for p in CORE.glob("*.py")))


def core_private_uses(source: str, private: set[str]) -> list[str]:
    """Every private name of the core a module outside it uses: imported from a core
    module, or read as an attribute (off anything but ``self``/``cls``).

    >>> core_private_uses("from geom.core.shape import _x\\nn = s._coords", {"_coords"})
    ['from geom.core.shape import _x', 's._coords']
    >>> core_private_uses("from geom.core import Shape\\nn = self._coords", {"_coords"})
    []
    """
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom) and node.module:
            if node.module.startswith("geom.core") and (
                any(_private(p) for p in node.module.split("."))
                or any(_private(a.name) for a in node.names)
            ):
                found.append(ast.unparse(node))
        elif isinstance(node, ast.Attribute) and node.attr in private:
            base = node.value
            if not (isinstance(base, ast.Name) and base.id in ("self", "cls")):
                found.append(ast.unparse(node))
    return found


def core_imports(source: str) -> set[str]:
    """The core modules a module imports (by their short names).

    >>> sorted(core_imports("from geom.core import kernel, lift\\nfrom geom.core.shape import S"))
    ['kernel', 'lift', 'shape']
    """
    found = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom) and node.module == "geom.core":
            found |= {alias.name for alias in node.names if alias.name in CORE_ORDER}
        elif isinstance(node, ast.ImportFrom) and node.module:
            if node.module.startswith("geom.core."):
                found.add(node.module.split(".")[2])
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("geom.core."):
                    found.add(alias.name.split(".")[2])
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


def test_only_the_seam_imports_the_kernel() -> None:
    sources = [*(ROOT / "geom").rglob("*.py"), *(ROOT / "service").rglob("*.py")]
    importers = {
        str(path.relative_to(ROOT)) for path in sources if kernel_imports(path.read_text())
    }
    assert importers == {SEAM}  # the check sees the import it is about


OUTSIDE_CORE = sorted(
    path
    for path in [*(ROOT / "geom").rglob("*.py"), *(ROOT / "service").rglob("*.py")]
    if CORE not in path.parents
)


@pytest.mark.parametrize("path", OUTSIDE_CORE, ids=lambda p: str(p.relative_to(ROOT)))
def test_nothing_outside_the_core_uses_its_private_names(path: Path) -> None:
    source = path.read_text()
    # a name the module defines itself is its own (IntervalList._normalized, say)
    private = core_private_names() - defined_private_names(source)
    assert core_private_uses(source, private) == []


def test_the_core_imports_one_way() -> None:
    assert sorted(p.stem for p in CORE.glob("*.py") if p.stem != "__init__") == sorted(CORE_ORDER)
    for position, name in enumerate(CORE_ORDER):
        imported = core_imports((CORE / f"{name}.py").read_text())
        assert imported <= set(CORE_ORDER[:position]), name
    # every import at the top of the module: no lazy import hides a cycle
    for path in CORE.glob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                assert not core_imports(ast.unparse(node)), f"{path.name}: {node.name}"


def test_the_checks_see_a_violation() -> None:
    assert private_uses("from geom._kernel import validate") == [
        "from geom._kernel import validate"
    ]
    assert {"_coords", "_operand", "_normal_form"} <= core_private_names()
    assert core_imports("from geom.core import operations") == {"operations"}
    assert private_uses("n = feature.source._layout()") == ["feature.source._layout"]
    assert kernel_imports("import geom._kernel")


@pytest.mark.parametrize(
    "modules",
    [
        ("fastapi", "uvicorn", "prometheus_client", "starlette", "service", "fastapi_offline"),
        ("pyogrio", "pyarrow"),
        # optional extras: geom.overlay/geom.dissolve and the CLI's --dask import them on use
        (
            "geopandas",
            "pandas",
            "dask",
            "distributed",
            "dask_geopandas",
            "geom.dataframes",
            "geom.batched",
            "geom.dask",
        ),
    ],
    ids=["service", "formats", "geopandas and dask"],
)
def test_import_geom_loads_no_optional_dependency(modules: tuple[str, ...]) -> None:
    code = (
        "import sys, geom, geom.cli\n"
        f"loaded = sorted(m for m in {modules!r} if m in sys.modules)\n"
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


#: The modules the core builds on: they import no part of geom but ``geom.errors``.
FOUNDATIONS = ["geom/errors.py", "geom/io.py", "geom/plane.py", "geom/index.py"]


def geom_imports(source: str) -> set[str]:
    """Every ``geom`` module a module imports, anywhere in it (functions included).

    >>> sorted(geom_imports("from geom.errors import E\\ndef f():\\n import geom.core"))
    ['geom.core', 'geom.errors']
    """
    found = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("geom"):
            found.add(node.module)
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.split(".")[0] == "geom"}
    return found


@pytest.mark.parametrize("path", FOUNDATIONS)
def test_the_foundations_import_nothing_above_them(path: str) -> None:
    assert geom_imports((ROOT / path).read_text()) <= {"geom.errors"}, path


def test_the_curves_subsystem_builds_on_the_public_core() -> None:
    """geom.curves (a subsystem: curve types, flattening, SVG paths) uses the core's
    exported names and geom.errors only: no front-end, no core submodule but
    ``geom.core`` itself, nothing of the package's top level (which imports it)."""
    allowed = {"geom.core", "geom.errors"}
    for path in sorted((ROOT / "geom" / "curves").glob("*.py")):
        imported = geom_imports(path.read_text())
        outside = {m for m in imported if not m.startswith("geom.curves")}
        assert outside <= allowed, (path.name, outside)


#: The 3D helpers under the scenes, with the foundations they may build on.
STANDALONE = {"geom/frames.py": {"geom.plane"}, "geom/intersect.py": set()}


@pytest.mark.parametrize("path", sorted(STANDALONE))
def test_frames_and_intersect_build_on_foundations_only(path: str) -> None:
    assert geom_imports((ROOT / path).read_text()) <= STANDALONE[path], path


def test_scenes_use_no_front_end() -> None:
    """geom.scene sits under the CLI and the service: it imports neither."""
    for path in sorted((ROOT / "geom" / "scene").glob("*.py")):
        imported = geom_imports(path.read_text())
        assert not any(m.startswith("geom.commands") or m == "geom.cli" for m in imported), path
        tree = ast.parse(path.read_text())
        modules = {
            alias.name
            for node in ast.walk(tree)
            if isinstance(node, ast.Import)
            for alias in node.names
        } | {
            node.module
            for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) and node.module
        }
        assert not any(m.split(".")[0] == "service" for m in modules), path
