"""The viewer page at ``/``, in real headless Chromium against a real ``geom serve``.

Uses Debian's ``chromium`` and ``chromium-driver`` through selenium (no browser
download); ``.ci/run`` installs both. Without them the tests skip and say so, except
under CI (``CI`` set), where that is a failure.
"""

from __future__ import annotations

import json
import os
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
    """Type GeoJSON into an operand's text box, as a user pasting it would."""
    from selenium.webdriver.common.by import By

    box = driver.find_element(By.ID, f"{name}-input")
    box.clear()
    box.send_keys(json.dumps(obj))
    driver.find_element(By.TAG_NAME, "h1").click()  # leave the box: its change event fires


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
