"""The viewer page at ``/``, in real headless Chromium against a real ``geom serve``.

Uses Debian's ``chromium`` and ``chromium-driver`` through selenium (no browser
download); ``.ci/run`` installs both. Without them the tests skip and say so, except
under CI (``CI`` set), where that is a failure.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from benchmarks.live_server import LiveServer

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"

MISSING = not (Path(CHROMIUM).exists() and Path(CHROMEDRIVER).exists())
REASON = (
    "headless Chromium is not installed: apt-get install chromium chromium-driver (.ci/run does)"
)

CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-dev-shm-usage",
    "--window-size=1280,900",  # a laptop's screen: the status line must be in sight
]


@pytest.fixture(scope="module")
def server() -> Iterator[LiveServer]:
    with LiveServer(env={"GEOM_KERNEL_PROCESSES": "1"}) as live:
        yield live


@pytest.fixture(scope="module")
def downloads(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("downloads")


@pytest.fixture(scope="module")
def browser(downloads: Path) -> Iterator[Any]:
    if MISSING:
        if os.environ.get("CI"):  # .ci/run installs them: absent there is a broken setup
            pytest.fail(REASON)
        pytest.skip(REASON)
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in CHROMIUM_FLAGS:
        options.add_argument(flag)
    options.add_experimental_option(
        "prefs",
        {"download.default_directory": str(downloads), "download.prompt_for_download": False},
    )
    driver = webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=options)
    try:
        yield driver
    finally:
        driver.quit()


@pytest.fixture
def page(browser: Any, server: LiveServer) -> Any:
    browser.get(server.url + "/")
    wait_for_run(browser, 0)
    return browser


def run_state(driver: Any) -> tuple[int, str, str]:
    run_id, status, text = driver.execute_script(
        "const s = document.getElementById('status');"
        "return [state.runId, s.dataset.state, s.textContent];"
    )
    return int(run_id), str(status), str(text)


def wait_for_run(driver: Any, after: int, timeout: float = 20) -> str:
    """Wait until a run newer than ``after`` has finished; its status ("done"/"error")."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        run_id, status, _ = run_state(driver)
        if run_id > after and status in ("done", "error"):
            return status
        time.sleep(0.05)
    raise AssertionError(f"no run finished: {run_state(driver)}")


def text_of(driver: Any, element_id: str) -> str:
    from selenium.webdriver.common.by import By

    return str(driver.find_element(By.ID, element_id).text)


def in_fill(driver: Any, path_id: str, x: float, y: float) -> bool:
    """Whether the data point (x, y) is inside the drawn path, by the path's own fill rule."""
    return bool(
        driver.execute_script(
            "const [sx, sy] = toScreen(state.view, [arguments[1], arguments[2]]);"
            "return document.getElementById(arguments[0]).isPointInFill(new DOMPoint(sx, sy));",
            path_id,
            x,
            y,
        )
    )


def set_operand(driver: Any, name: str, obj: Any) -> None:
    """Type GeoJSON (or SVG path data, a string) into an operand's text box, as a user
    pasting it would."""
    set_text(driver, f"{name}-input", obj if isinstance(obj, str) else json.dumps(obj))


def set_text(driver: Any, element_id: str, text: str) -> None:
    """Type text into a box and leave it, so that its change event fires."""
    from selenium.webdriver.common.by import By

    box = driver.find_element(By.ID, element_id)
    box.clear()
    box.send_keys(text)
    driver.find_element(By.TAG_NAME, "h1").click()


def choose(driver: Any, select_id: str, value: str) -> int:
    """Pick an option (which starts a run); the run id before it."""
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.select import Select

    before = run_state(driver)[0]
    Select(driver.find_element(By.ID, select_id)).select_by_value(value)
    return before


def test_example_union_is_drawn_with_its_hole(page: Any) -> None:
    # A: a 4x4 square with a 2x2 hole; B: [2, 6] x [-1, 5]
    assert run_state(page)[1] == "done", run_state(page)
    assert text_of(page, "a-area") == "12"
    assert text_of(page, "b-area") == "24"
    assert text_of(page, "result-area") == "30"
    assert text_of(page, "result-vertices") == "12"
    assert text_of(page, "a-vertices") == "8"
    path = page.find_element("id", "result-path")
    assert path.get_attribute("fill-rule") == "evenodd"
    assert path.get_attribute("d").count("M") == 2  # the shell and the hole
    assert in_fill(page, "result-path", 0.5, 0.5)
    assert in_fill(page, "result-path", 5.0, 4.5)
    assert not in_fill(page, "result-path", 1.5, 2.0)  # the hole shows through
    assert in_fill(page, "result-path", 2.5, 2.0)  # B covers the rest of A's hole
    assert "1 polygon, 1 hole" in run_state(page)[2]


@pytest.mark.parametrize(
    ("op", "area", "inside", "outside"),
    [
        ("intersection", "6", (3.5, 0.5), (1.5, 2.0)),
        ("difference", "6", (0.5, 0.5), (3.5, 0.5)),
        ("xor", "24", (5.0, 0.0), (3.5, 0.5)),
    ],
)
def test_operations(
    page: Any, op: str, area: str, inside: tuple[float, float], outside: tuple[float, float]
) -> None:
    before = choose(page, "op", op)
    assert wait_for_run(page, before) == "done"
    assert text_of(page, "result-area") == area
    assert in_fill(page, "result-path", *inside)
    assert not in_fill(page, "result-path", *outside)


def test_fill_rule_is_respected(page: Any) -> None:
    # two overlapping counter-clockwise squares in one operand: a hole under evenodd only
    squares = {
        "type": "MultiPolygon",
        "coordinates": [
            [[[0, 0], [2, 0], [2, 2], [0, 2], [0, 0]]],
            [[[1, 1], [3, 1], [3, 3], [1, 3], [1, 1]]],
        ],
    }
    far = {"type": "Polygon", "coordinates": [[[10, 10], [11, 10], [11, 11], [10, 11]]]}
    set_operand(page, "a", squares)
    set_operand(page, "b", far)
    before = choose(page, "fill-rule", "evenodd")
    assert wait_for_run(page, before) == "done"
    assert text_of(page, "a-area") == "6"
    assert text_of(page, "result-area") == "7"
    assert not in_fill(page, "a-path", 1.5, 1.5)
    assert not in_fill(page, "result-path", 1.5, 1.5)
    assert in_fill(page, "result-path", 0.5, 0.5)
    before = choose(page, "fill-rule", "nonzero")
    assert wait_for_run(page, before) == "done"
    assert text_of(page, "a-area") == "7"
    assert text_of(page, "result-area") == "8"
    assert in_fill(page, "result-path", 1.5, 1.5)
    before = choose(page, "fill-rule", "negative")  # counter-clockwise counts +1: nothing
    assert wait_for_run(page, before) == "done"
    assert text_of(page, "a-area") == "0"


def test_errors_are_shown_with_their_location(page: Any) -> None:
    from selenium.webdriver.common.by import By

    # what only the service can tell: 2D and 3D positions mixed
    bad = {"type": "Polygon", "coordinates": [[[0, 0], [1, 0, 0], [1, 1]]]}
    before = run_state(page)[0]
    set_operand(page, "b", bad)
    page.find_element(By.ID, "run").click()
    assert wait_for_run(page, before) == "error"
    message = run_state(page)[2]
    assert "422" in message
    assert "mixes 2D and 3D positions" in message
    assert "body.b.coordinates.0.1" in message
    assert page.find_element(By.ID, "download").get_attribute("disabled") is not None
    assert_status_in_sight(page)


def paths(driver: Any) -> dict[str, str]:
    """The ``d`` of every path of the drawing."""
    return dict(
        driver.execute_script(
            "return [...document.querySelectorAll('#canvas path')]"
            ".map((p) => [p.id, p.getAttribute('d') || '']);"
        )
    )


def assert_status_in_sight(driver: Any) -> None:
    """The status line is within the window as the page opens (scrolled to the top)."""
    top, bottom, height, scrolled = driver.execute_script(
        "window.scrollTo(0, 0);"
        "const r = document.getElementById('status').getBoundingClientRect();"
        "return [r.top, r.bottom, window.innerHeight, window.scrollY];"
    )
    assert scrolled == 0
    assert 0 <= top < bottom <= height, (top, bottom, height)


def test_the_status_line_is_in_sight_at_1280_by_900(page: Any) -> None:
    width, height = page.execute_script("return [window.outerWidth, window.outerHeight];")
    assert (width, height) == (1280, 900)
    assert_status_in_sight(page)
    assert run_state(page)[2]  # the example's result is described there


@pytest.mark.parametrize(
    ("position", "message"),
    [
        ([1, "x"], 'B: coordinates[0][1][1]: expected a number, got "x"'),
        ([1, None], "B: coordinates[0][1][1]: expected a number, got null"),
        ([1], "B: coordinates[0][1]: a position has 2 or 3 numbers, got 1"),
    ],
)
def test_a_bad_coordinate_is_an_error_never_nan(page: Any, position: Any, message: str) -> None:
    from selenium.webdriver.common.by import By

    bad = {"type": "Polygon", "coordinates": [[[0, 0], position, [1, 1]]]}
    before = run_state(page)[0]
    set_operand(page, "b", bad)
    assert run_state(page)[1] == "error"
    assert run_state(page)[2] == message
    page.find_element(By.ID, "run").click()
    assert wait_for_run(page, before) == "error"
    assert run_state(page)[2] == message
    drawn = paths(page)
    assert drawn["a-rings"]  # A is still drawn
    assert not any("NaN" in d for d in drawn.values()), drawn
    assert_status_in_sight(page)


def drawing(driver: Any) -> bool:
    return bool(driver.execute_script("return state.drawing !== null;"))


def click_canvas(driver: Any, fractions: list[tuple[float, float]]) -> None:
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    canvas = driver.find_element(By.ID, "canvas")
    size = canvas.size
    actions = ActionChains(driver)
    for fx, fy in fractions:
        dx, dy = round((fx - 0.5) * size["width"]), round((fy - 0.5) * size["height"])
        actions.move_to_element_with_offset(canvas, dx, dy).click().pause(0.1)
    actions.perform()


def test_enter_and_run_end_drawing(page: Any) -> None:
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    triangle = [(0.3, 0.3), (0.6, 0.3), (0.3, 0.6)]
    # Enter closes the ring, ends drawing and runs
    page.find_element(By.ID, "a-clear").click()
    page.find_element(By.ID, "a-draw").click()
    assert drawing(page)
    before = run_state(page)[0]
    click_canvas(page, triangle)
    ActionChains(page).send_keys(Keys.ENTER).perform()
    assert wait_for_run(page, before) == "done"
    assert not drawing(page)
    assert page.find_element(By.ID, "drawing-help").get_attribute("hidden") is not None
    assert "active" not in (page.find_element(By.ID, "a-draw").get_attribute("class") or "")
    ((ring,),) = json.loads(page.find_element(By.ID, "a-input").get_attribute("value"))[
        "coordinates"
    ]
    assert len(ring) == 4
    # Run closes the ring in progress and ends drawing too
    page.find_element(By.ID, "b-clear").click()
    page.find_element(By.ID, "b-draw").click()
    click_canvas(page, [(0.5, 0.5), (0.8, 0.5), (0.5, 0.8)])
    before = run_state(page)[0]
    page.find_element(By.ID, "run").click()
    assert wait_for_run(page, before) == "done"
    assert not drawing(page)
    b = json.loads(page.find_element(By.ID, "b-input").get_attribute("value"))
    assert len(b["coordinates"]) == 1
    assert float(text_of(page, "b-area")) > 0


def screen_box(driver: Any, path_id: str) -> tuple[float, float]:
    """Width and height of a drawn path on the screen."""
    box = driver.execute_script(
        "const b = document.getElementById(arguments[0]).getBBox(); return [b.width, b.height];",
        path_id,
    )
    return float(box[0]), float(box[1])


def test_longitude_latitude_is_drawn_at_the_aspect_of_its_latitude(page: Any) -> None:
    """A 1 x 1 degree cell at 46-47 N is cos(46.5 deg) as wide as high on the screen, as on
    the ground; the same square in metres stays square."""
    import math

    cell = {"type": "Polygon", "coordinates": [[[7, 46], [8, 46], [8, 47], [7, 47], [7, 46]]]}
    metres = {
        "type": "Polygon",
        "coordinates": [
            [
                [2600000, 1200000],
                [2601000, 1200000],
                [2601000, 1201000],
                [2600000, 1201000],
                [2600000, 1200000],
            ]
        ],
    }
    for shape, aspect in [(cell, math.cos(math.radians(46.5))), (metres, 1.0)]:
        before = run_state(page)[0]
        set_operand(page, "a", shape)
        set_operand(page, "b", shape)
        page.find_element("id", "run").click()
        assert wait_for_run(page, before) == "done"
        width, height = screen_box(page, "result-path")
        assert width / height == pytest.approx(aspect, rel=1e-3)
        # and a point drawn there maps back to where it is
        x, y = page.execute_script("return toData(state.view, toScreen(state.view, [7.25, 46.5]));")
        assert (x, y) == pytest.approx((7.25, 46.5))


def test_upload_draw_and_download(page: Any, tmp_path: Path, downloads: Path) -> None:
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys

    # upload B
    square = {"type": "Polygon", "coordinates": [[[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]]]}
    upload = tmp_path / "square.geojson"
    upload.write_text(json.dumps(square))
    before = run_state(page)[0]
    page.find_element(By.ID, "b-file").send_keys(str(upload))
    assert wait_for_run(page, before) == "done"
    assert json.loads(page.find_element(By.ID, "b-input").get_attribute("value")) == square

    # draw A: a triangle of three clicks on the canvas, closed by clicking its first vertex
    page.find_element(By.ID, "a-clear").click()
    page.find_element(By.ID, "a-draw").click()
    canvas = page.find_element(By.ID, "canvas")
    size = canvas.size
    points = [(0.5, 0.5), (0.8, 0.5), (0.5, 0.2)]  # fractions of the canvas, y down
    offsets = [
        (round((fx - 0.5) * size["width"]), round((fy - 0.5) * size["height"])) for fx, fy in points
    ]
    before = run_state(page)[0]
    actions = ActionChains(page)
    for dx, dy in [*offsets, offsets[0]]:
        actions.move_to_element_with_offset(canvas, dx, dy).click().pause(0.1)
    actions.perform()
    assert wait_for_run(page, before) == "done"
    drawn = json.loads(page.find_element(By.ID, "a-input").get_attribute("value"))
    assert drawn["type"] == "MultiPolygon"
    ((ring,),) = drawn["coordinates"]
    assert len(ring) == 4
    assert ring[0] == ring[-1]
    assert text_of(page, "a-vertices") == "3"
    assert float(text_of(page, "a-area")) > 0
    ActionChains(page).send_keys(Keys.ESCAPE).perform()  # stop drawing
    assert page.find_element(By.ID, "drawing-help").get_attribute("hidden") is not None

    # download the result: the Feature the page drew
    page.find_element(By.ID, "download").click()
    expected = page.execute_script("return state.result;")
    deadline = time.monotonic() + 10
    files: list[Path] = []
    while time.monotonic() < deadline:
        files = [f for f in downloads.glob("geom-*.geojson") if f.stat().st_size]
        if files:
            break
        time.sleep(0.1)
    (saved,) = files
    assert json.loads(saved.read_text()) == expected
    assert expected["type"] == "Feature"
    assert expected["properties"]["area"] == float(text_of(page, "result-area"))


# a circle of radius 1 about (2, 2), as four cubic Beziers (k = 4/3 (sqrt 2 - 1))
K = 0.5522847498
CIRCLE = (
    f"M 3 2 C 3 {2 + K} {2 + K} 3 2 3 C {2 - K} 3 1 {2 + K} 1 2 "
    f"C 1 {2 - K} {2 - K} 1 2 1 C {2 + K} 1 3 {2 - K} 3 2 Z"
)
# the Bezier circle's area: pi r^2 (1 + about 1.9e-5); its radius errs by 2.7e-4 at most
CIRCLE_AREA = math.pi


def circle_segments() -> list[list[Any]]:
    """CIRCLE in the JSON form of a Path: [["M", 3, 2], ["C", ...], ..., ["Z"]]."""
    parts = re.findall(r"[MCZ][^MCZ]*", CIRCLE)
    return [[part[0], *(float(v) for v in part[1:].split())] for part in parts]


def result_geometry(driver: Any) -> dict[str, Any]:
    """The drawn result's geometry, checked valid by geom's validator and by shapely."""
    import shapely.geometry

    import geom

    geometry: dict[str, Any] = driver.execute_script("return state.result.geometry;")
    assert not geom.validate(geometry, rfc7946=True)
    assert shapely.geometry.shape(geometry).is_valid
    return geometry


@pytest.mark.parametrize(
    "operand",
    [CIRCLE, {"type": "Path", "d": CIRCLE}, {"type": "Path", "segments": circle_segments()}],
    ids=["path-data", "path-json", "path-segments"],
)
def test_a_curved_operand_is_drawn_as_its_curves(page: Any, operand: Any) -> None:
    before = run_state(page)[0]
    set_operand(page, "a", operand)
    page.find_element("id", "run").click()
    assert wait_for_run(page, before) == "done", run_state(page)
    rings = page.find_element("id", "a-rings")
    d = rings.get_attribute("d")
    assert d.count("C") == 4  # the curves themselves
    assert "L" not in d  # not chords
    assert "curved" in rings.get_attribute("class")
    # drawn through the view's transform: its box in data units is the circle's, and on
    # the screen it is where toScreen puts the circle's box
    box, screen, corners = page.execute_script(
        "const p = document.getElementById('a-rings'), b = p.getBBox();"
        "const m = p.getCTM(), q = (x, y) => new DOMPoint(x, y).matrixTransform(m);"
        "const lo = q(b.x, b.y), hi = q(b.x + b.width, b.y + b.height);"
        "return [[b.x, b.y, b.width, b.height], [lo.x, lo.y, hi.x, hi.y],"
        " [...toScreen(state.view, [1, 1]), ...toScreen(state.view, [3, 3])]];"
    )
    assert box == pytest.approx([1, 1, 2, 2], abs=1e-4)
    assert screen == pytest.approx(corners, abs=0.05)
    # filled as the kernel reads it (flattened at the default tolerance)
    assert float(text_of(page, "a-area")) == pytest.approx(CIRCLE_AREA, rel=1e-3)
    assert int(text_of(page, "a-vertices")) > 16
    assert in_fill(page, "a-path", 2.0, 2.0)
    assert not in_fill(page, "a-path", 1.1, 1.1)  # in the circle's box, outside the circle
    assert not any("NaN" in value for value in paths(page).values())
    assert "NaN" not in rings.get_attribute("transform")


def test_a_circle_path_and_a_square_give_a_drawn_result(page: Any) -> None:
    square = {"type": "Polygon", "coordinates": [[[2, 2], [4, 2], [4, 4], [2, 4], [2, 2]]]}
    set_operand(page, "a", CIRCLE)
    set_operand(page, "b", square)
    before = choose(page, "op", "intersection")
    assert wait_for_run(page, before) == "done", run_state(page)
    # the quarter of the circle in [2, 4]^2
    assert float(text_of(page, "result-area")) == pytest.approx(CIRCLE_AREA / 4, rel=1e-3)
    assert in_fill(page, "result-path", 2.3, 2.3)
    assert not in_fill(page, "result-path", 2.9, 2.9)  # in the square, outside the circle
    assert not in_fill(page, "result-path", 1.5, 1.5)  # in the circle, outside the square
    fine = int(text_of(page, "result-vertices"))
    geometry = result_geometry(page)
    ((ring,),) = geometry["coordinates"]
    assert all(math.hypot(x - 2, y - 2) <= 1 + 1e-3 for x, y in ring)
    # a coarser tolerance reaches the service: fewer chords, and the area within it
    before = run_state(page)[0]
    set_text(page, "tolerance", "0.05")
    assert wait_for_run(page, before) == "done", run_state(page)
    assert int(text_of(page, "result-vertices")) < fine
    assert float(text_of(page, "result-area")) == pytest.approx(CIRCLE_AREA / 4, abs=0.05)
    result_geometry(page)
    # a tolerance that is not a positive number is said so, and nothing is sent
    before = run_state(page)[0]
    set_text(page, "tolerance", "-1")
    page.find_element("id", "run").click()
    assert run_state(page)[1:] == ("error", 'tolerance: expected a positive number, got "-1"')
    set_text(page, "tolerance", "")


@pytest.mark.parametrize(
    ("d", "message"),
    [
        # the grammar: only the service reads it, its 422 says where
        ("M 0 0 L 1 Z", "422: operand b: path data at offset 10 ('Z'): expected a number"),
        ("L 0 0 1 1 Z", "422: operand b: path data at offset 0 ('L 0 0 1 ')"),
        # what could put NaN into the drawing: the page stops it, and says where
        ("M 0 0 L NaN 1 L 1 1 Z", "B: path data at offset 8 ('NaN 1 L '): expected a command"),
        ("M 0 0 L 1e999 1 L 1 1 Z", "B: path data at offset 8 ('1e999 1 '): expected a command"),
    ],
)
def test_a_bad_path_shows_its_error_and_offset(page: Any, d: str, message: str) -> None:
    before = run_state(page)[0]
    set_operand(page, "b", d)
    page.find_element("id", "run").click()
    assert wait_for_run(page, before) == "error"
    assert message in run_state(page)[2], run_state(page)
    assert page.find_element("id", "download").get_attribute("disabled") is not None
    drawn = paths(page)
    assert drawn["a-rings"]  # A is still drawn
    assert not drawn["result-path"]
    assert not any("NaN" in value for value in drawn.values()), drawn
    transform = page.find_element("id", "b-rings").get_attribute("transform") or ""
    assert "NaN" not in transform
    assert_status_in_sight(page)


def test_drawing_never_replaces_path_data_unasked(page: Any) -> None:
    set_operand(page, "a", CIRCLE)
    page.find_element("id", "a-draw").click()
    assert not drawing(page)
    assert run_state(page)[1:] == ("error", "A holds path data: Clear it to draw A.")
    assert page.find_element("id", "a-input").get_attribute("value") == CIRCLE


SVG_FILE = """<?xml version="1.0"?>
<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">
  <defs><circle cx="50" cy="50" r="40"/></defs>
  <circle cx="2" cy="2" r="1"/>
  <rect x="4" y="0" width="2" height="2" rx="0.5"/>
  <path d="M 7 0 L 9 0 L 9 2 Z"/>
  <text x="0" y="9">ignored</text>
</svg>
"""


def test_an_svg_file_upload_is_a_curved_operand(page: Any, tmp_path: Path) -> None:
    from selenium.webdriver.common.by import By

    upload = tmp_path / "shapes.svg"
    upload.write_text(SVG_FILE)
    before = run_state(page)[0]
    page.find_element(By.ID, "a-file").send_keys(str(upload))
    assert wait_for_run(page, before) == "done", run_state(page)
    operand = json.loads(page.find_element(By.ID, "a-input").get_attribute("value"))
    assert operand["type"] == "Path"
    assert "fill_rule" not in operand
    # the circle and the rounded rectangle are arcs, the path its own; the defs' circle
    # (r = 40) is not drawn
    assert operand["d"].count("A") == 2 + 4
    assert "40" not in operand["d"]
    rings = page.find_element(By.ID, "a-rings")
    assert "curved" in rings.get_attribute("class")
    rounded = 2 * 2 - (4 - math.pi) * 0.25
    expected = math.pi + rounded + 2
    assert float(text_of(page, "a-area")) == pytest.approx(expected, rel=1e-3)
    assert in_fill(page, "a-path", 2.0, 2.0)
    assert not in_fill(page, "a-path", 4.05, 0.05)  # the rounded corner's cut
    # a fill rule the elements share is kept; a transform is refused, never misplaced
    evenodd = SVG_FILE.replace("<svg ", '<svg fill-rule="evenodd" ')
    upload.write_text(evenodd)
    before = run_state(page)[0]
    page.find_element(By.ID, "b-file").send_keys(str(upload))
    assert wait_for_run(page, before) == "done", run_state(page)
    assert json.loads(page.find_element(By.ID, "b-input").get_attribute("value"))["fill_rule"] == (
        "evenodd"
    )
    moved = SVG_FILE.replace('<circle cx="2"', '<circle transform="scale(2)" cx="2"')
    upload.write_text(moved)
    page.find_element(By.ID, "b-file").send_keys(str(upload))
    deadline = time.monotonic() + 10
    while run_state(page)[1] != "error" and time.monotonic() < deadline:
        time.sleep(0.05)
    assert run_state(page)[1:] == (
        "error",
        "shapes.svg: <circle> is under a transform, which the viewer does not apply",
    )


def test_a_curved_result_comes_back_as_curves(page: Any) -> None:
    square = {"type": "Polygon", "coordinates": [[[2, 2], [4, 2], [4, 4], [2, 4], [2, 2]]]}
    set_operand(page, "a", CIRCLE)
    set_operand(page, "b", square)
    before = choose(page, "op", "intersection")
    assert wait_for_run(page, before) == "done", run_state(page)
    curves = page.find_element("id", "result-curves")
    d = curves.get_attribute("d")
    # the quarter circle: its cubic piece (fitted back) and the square's two sides
    assert d.count("C") == 1, d
    assert "NaN" not in (curves.get_attribute("transform") or "x")
    box = page.execute_script(
        "const b = document.getElementById('result-curves').getBBox();"
        "return [b.x, b.y, b.width, b.height];"
    )
    assert box == pytest.approx([2, 2, 1, 1], abs=1e-3)
    # a polygonal answer has none
    set_operand(page, "a", square)
    page.find_element("id", "run").click()
    assert wait_for_run(page, before + 1) == "done", run_state(page)
    assert not page.find_element("id", "result-curves").get_attribute("d")
