"""Meshcat rendered by a real headless Chromium: the arm is drawn where it should be."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from browser_support import (
    LINKS,
    colour_masks,
    link_midpoints,
    page_camera,
    pixels_near,
    screenshot,
    settle,
    start_browser,
    stop_browser,
    to_scene,
    wait_for,
    wait_for_visuals,
)

from afsmc import SimulationResult, run_scenario
from afsmc.model.registry import load_robot
from afsmc.model.robot import RobotModel
from afsmc.visualization import FPS, LiveViewer, frame_samples, write_html

#: meshcat's server module imports a deprecated pyzmq name when the viewer is imported.
pytestmark = pytest.mark.filterwarnings("ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning")

#: A pose that spreads the three links apart on screen [rad].
POSE = np.array([0.5, -1.3, 1.1])
#: Pixels of a link's colour required around its projected midpoint.
MIN_PIXELS = 20


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    driver = start_browser()
    yield driver
    stop_browser(driver)


@pytest.fixture(scope="module")
def planar() -> RobotModel:
    return load_robot("planar_3dof", visuals=True)


@pytest.fixture(scope="module")
def exported(planar: RobotModel, tmp_path_factory: pytest.TempPathFactory) -> tuple[SimulationResult, Path]:
    result = run_scenario("tracking", "afsmc", robot=planar, dt=1e-3, duration=2.0)
    return result, write_html(result, tmp_path_factory.mktemp("html") / "run.html", robot=planar)


def link_centres(browser: Any, robot: RobotModel, q: np.ndarray) -> np.ndarray:
    """Pixel (column, row) of each link's midpoint at ``q``, through the page's own camera."""
    midpoints = np.array(list(link_midpoints(robot, q).values()))
    return page_camera(browser).pixels(to_scene(browser, midpoints))


def link_pixels(browser: Any, image: np.ndarray, robot: RobotModel, q: np.ndarray) -> dict[str, int]:
    """Pixels of each link's colour around where its midpoint projects."""
    masks = colour_masks(image)
    return {
        name: pixels_near(masks[colour], *centre)
        for (name, colour), centre in zip(LINKS.items(), link_centres(browser, robot, q), strict=True)
    }


def total_link_pixels(image: np.ndarray) -> int:
    return int(sum(mask.sum() for mask in colour_masks(image).values()))


def test_live_server_draws_each_link_near_its_projected_midpoint(browser: Any, planar: RobotModel) -> None:
    """In a live Meshcat server, each link's colour covers pixels around its projected midpoint."""
    with LiveViewer(planar) as live:
        live.scene.display(POSE, POSE)
        browser.get(live.url)
        wait_for_visuals(browser)
        counts = link_pixels(browser, screenshot(browser), planar, POSE)
    assert all(n >= MIN_PIXELS for n in counts.values()), counts


def test_live_server_with_robot_hidden_draws_no_link_pixels(browser: Any, planar: RobotModel) -> None:
    """Negative control: with the arm hidden (ghost still shown), no pixel has a link's colour."""
    with LiveViewer(planar) as live:
        live.scene.display(POSE, POSE)
        browser.get(live.url)
        wait_for_visuals(browser)
        assert total_link_pixels(screenshot(browser)) > 3 * MIN_PIXELS
        live.scene.show(robot=False)
        wait_for(browser, 'viewer.scene_tree.find(["meshcat", "afsmc", "robot"]).object.visible === false')
        settle(browser)
        assert total_link_pixels(screenshot(browser)) == 0


def test_exported_html_shows_the_run_at_a_known_frame(
    browser: Any, planar: RobotModel, exported: tuple[SimulationResult, Path]
) -> None:
    """The HTML file, opened by file://, draws the arm at the pose of the frame it is sought to."""
    result, path = exported
    browser.get(path.as_uri())
    wait_for_visuals(browser)
    wait_for(browser, "viewer.animator.duration > 0")
    frames = frame_samples(result.t)
    for k in (0, frames.size // 2):
        browser.execute_script(f"viewer.animator.pause(); viewer.animator.seek({k / FPS});")
        settle(browser)
        counts = link_pixels(browser, screenshot(browser), planar, result.q[frames[k]])
        assert all(n >= MIN_PIXELS for n in counts.values()), (k, counts)


def test_exported_frames_differ_enough_for_the_frame_check_to_matter(
    browser: Any, planar: RobotModel, exported: tuple[SimulationResult, Path]
) -> None:
    """Between the first and middle frames the third link's midpoint moves more than 60 px on screen."""
    result, path = exported
    browser.get(path.as_uri())
    wait_for_visuals(browser)
    frames = frame_samples(result.t)
    first, middle = (link_centres(browser, planar, result.q[frames[k]])[2] for k in (0, frames.size // 2))
    assert np.linalg.norm(middle - first) > 60.0


def test_exported_html_with_robot_hidden_has_no_link_pixels(
    browser: Any, exported: tuple[SimulationResult, Path]
) -> None:
    """Negative control for the file: hiding the arm's node leaves no pixel of a link's colour."""
    _, path = exported
    browser.get(path.as_uri())
    wait_for_visuals(browser)
    assert total_link_pixels(screenshot(browser)) > 3 * MIN_PIXELS
    browser.execute_script('viewer.set_property(["meshcat", "afsmc", "robot"], "visible", false);')
    settle(browser)
    assert total_link_pixels(screenshot(browser)) == 0


def test_ur5_meshes_are_drawn_whole(browser: Any) -> None:
    """Every UR5 link mesh reaches the browser with a drawable material for each of its parts."""
    ur5 = load_robot("ur5", visuals=True)
    with LiveViewer(ur5, ghost=False) as live:
        browser.get(live.url)
        wait_for_visuals(browser, count=ur5.load_visuals().ngeoms)
        broken = browser.execute_script(
            'const visuals = viewer.scene_tree.find(["meshcat", "afsmc", "robot", "visuals"]);'
            "return Object.entries(visuals.children).filter(([name, node]) => node.object.children.some("
            "  o => [].concat(o.material).some(m => !m || !m.isMaterial))).map(([name]) => name);"
        )
        image = screenshot(browser)
    assert broken == []
    assert int((image.sum(axis=2) < 600).sum()) > 5000  # the arm covers a good part of the view
