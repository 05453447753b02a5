"""Headless Chromium for the browser tests: open a Meshcat page, wait for the scene, read pixels.

Debian's ``chromium`` and ``chromedriver`` (``.ci/run`` installs them with apt) are driven by
Selenium; WebGL needs SwiftShader through ANGLE (``--use-gl=swiftshader`` renders a blank page).
"""

from __future__ import annotations

import io
import os
import shutil
import time
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from numpy.typing import NDArray

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
FLAGS = (
    "--headless=new",
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-dev-shm-usage",
    "--window-size=900,700",
)
#: Visual geometry of each link of the bundled arm and the colour its URDF gives it.
LINKS = {"link1_0": "red", "link2_0": "green", "link3_0": "blue"}


def start_browser() -> Any:
    """A Selenium driver on headless Chromium; skipped when Chromium is absent outside CI."""
    if not (os.path.exists(CHROMIUM) and os.path.exists(CHROMEDRIVER)):
        if os.environ.get("CI"):
            pytest.fail(
                f"Chromium or chromedriver missing ({CHROMIUM}, {CHROMEDRIVER}); .ci/run installs them"
            )
        pytest.skip("apt-get install chromium chromium-driver to run the browser tests")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in FLAGS:
        options.add_argument(flag)
    return webdriver.Chrome(options=options, service=Service(CHROMEDRIVER))


def wait_for(driver: Any, script: str, timeout: float = 30.0) -> Any:
    """Poll a JavaScript expression until it is truthy; return its value."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = driver.execute_script(f"try {{ return {script}; }} catch (e) {{ return null; }}")
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {script}")


def wait_for_visuals(driver: Any, root: str = "robot", count: int = 5) -> None:
    """Wait until ``count`` visual nodes of the arm hold a loaded three.js object."""
    path = f'["meshcat", "afsmc", "{root}", "visuals"]'
    wait_for(
        driver,
        f"Object.values(viewer.scene_tree.find({path}).children)"
        f".filter(n => n.object.children.length > 0).length >= {count}",
    )
    settle(driver)


def settle(driver: Any) -> None:
    """Let the viewer render two more frames."""
    driver.execute_async_script(
        "const done = arguments[0]; viewer.set_dirty();"
        "requestAnimationFrame(() => requestAnimationFrame(() => done(true)));"
    )
    time.sleep(0.2)


def screenshot(driver: Any) -> NDArray[np.uint8]:
    """The viewport as an RGB array [row, column, channel]."""
    from PIL import Image

    image = Image.open(io.BytesIO(driver.get_screenshot_as_png())).convert("RGB")
    return np.asarray(image)


def colour_masks(image: NDArray[np.uint8]) -> dict[str, NDArray[np.bool_]]:
    """Pixels whose hue is clearly red, green or blue (the links' URDF colours, shaded)."""
    r, g, b = (image[..., i].astype(float) for i in range(3))
    return {
        "red": (r > 110) & (r > 1.6 * g) & (r > 1.6 * b),
        "green": (g > 90) & (g > 1.4 * r) & (g > 1.2 * b),
        "blue": (b > 110) & (b > 1.6 * r) & (b > 1.2 * g),
    }


def link_midpoints(robot: Any, q: NDArray[np.float64]) -> dict[str, NDArray[np.float64]]:
    """World position of each link's cylinder centre at ``q`` [m], straight from Pinocchio."""
    visuals = robot.load_visuals()
    data, geometry_data = robot.model.createData(), visuals.createData()
    pin.forwardKinematics(robot.model, data, q)
    pin.updateGeometryPlacements(robot.model, data, visuals, geometry_data)
    return {
        name: np.array(geometry_data.oMg[visuals.getGeometryId(name)].translation, dtype=float)
        for name in LINKS
    }


def project(
    point: NDArray[np.float64], camera: NDArray[np.float64], width: int, height: int, fov: float = 75.0
) -> tuple[float, float]:
    """Pixel (column, row) of a world point seen by a pinhole camera looking at the origin, z up."""
    forward = -camera / np.linalg.norm(camera)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    d = point - camera
    depth = d @ forward
    scale = np.tan(np.radians(fov) / 2.0)
    x_ndc = (d @ right) / (depth * scale * width / height)
    y_ndc = (d @ up) / (depth * scale)
    return (x_ndc + 1.0) / 2.0 * width, (1.0 - y_ndc) / 2.0 * height


def pixels_near(mask: NDArray[np.bool_], column: float, row: float, radius: int = 12) -> int:
    """Number of set pixels of ``mask`` in a square of half-side ``radius`` around a pixel."""
    c, r = round(column), round(row)
    return int(mask[max(0, r - radius) : r + radius + 1, max(0, c - radius) : c + radius + 1].sum())
