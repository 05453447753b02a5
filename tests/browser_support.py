"""Headless Chromium for the browser tests: open a Meshcat page, wait for the scene, read pixels.

Debian's ``chromium`` and ``chromedriver`` (``.ci/run`` installs them with apt) are driven by
Selenium, offline, with a fresh profile; WebGL needs SwiftShader through ANGLE
(``--use-gl=swiftshader`` renders a blank page). Points are projected through the page's own
camera (its three.js view and projection matrices), not through a model of it.
"""

from __future__ import annotations

import io
import os
import shutil
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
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
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-dev-shm-usage",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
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

    profile = tempfile.mkdtemp(prefix="afsmc-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in (*FLAGS, f"--user-data-dir={profile}"):
        options.add_argument(flag)
    driver = webdriver.Chrome(options=options, service=Service(CHROMEDRIVER))
    driver.afsmc_profile = profile
    return driver


def stop_browser(driver: Any) -> None:
    """Quit the browser and remove its profile folder."""
    driver.quit()
    shutil.rmtree(driver.afsmc_profile, ignore_errors=True)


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


@dataclass(frozen=True)
class PageCamera:
    """The camera a page renders with: three.js view and projection matrices, canvas size [px]."""

    view: NDArray[np.float64]
    projection: NDArray[np.float64]
    width: int
    height: int

    def ndc(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Normalized device coordinates (x right, y up; the canvas is [-1, 1]²) of scene points."""
        xyz = np.asarray(points, dtype=float).reshape(-1, 3)
        clip = np.c_[xyz, np.ones(len(xyz))] @ (self.projection @ self.view).T
        assert np.all(clip[:, 3] > 0.0), "a point is behind the camera"
        return clip[:, :2] / clip[:, 3:]

    def pixels(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Pixel (column, row) of scene points on the canvas."""
        x, y = self.ndc(points).T
        return np.c_[(x + 1.0) / 2.0 * self.width, (1.0 - y) / 2.0 * self.height]


def _matrix(elements: Sequence[float]) -> NDArray[np.float64]:
    """A three.js Matrix4 (column-major elements) as a 4x4 array."""
    return np.asarray(elements, dtype=float).reshape(4, 4).T


def page_camera(driver: Any) -> PageCamera:
    """The camera the page renders with, as last rendered."""
    view, projection, width, height = driver.execute_script(
        "const c = viewer.camera; c.updateMatrixWorld(true);"
        "const canvas = viewer.renderer.domElement;"
        "return [c.matrixWorldInverse.elements, c.projectionMatrix.elements,"
        "        canvas.clientWidth, canvas.clientHeight];"
    )
    return PageCamera(_matrix(view), _matrix(projection), int(width), int(height))


def to_scene(driver: Any, points: NDArray[np.float64], path: Sequence[str] = ("meshcat", "afsmc")) -> Any:
    """Robot-world points [m] in the page's scene frame (through the node that holds the robot)."""
    elements = driver.execute_script(
        "const o = viewer.scene_tree.find(arguments[0]).object; o.updateMatrixWorld(true);"
        "return o.matrixWorld.elements;",
        list(path),
    )
    xyz = np.asarray(points, dtype=float).reshape(-1, 3)
    return (np.c_[xyz, np.ones(len(xyz))] @ _matrix(elements).T)[:, :3]


#: The corners of every mesh's bounding box (or the points of every line) under the given
#: nodes, in the scene frame, after seeking the animation to each of the given times.
_GEOMETRY = """
const [paths, times, lines] = arguments;
const apply = (m, x, y, z) => [0, 1, 2].map(i => m[i] * x + m[4 + i] * y + m[8 + i] * z + m[12 + i]);
const frames = [];
for (const time of times) {
  if (time !== null) { viewer.animator.pause(); viewer.animator.seek(time); }
  viewer.scene.updateMatrixWorld(true);
  const points = [];
  for (const path of paths) {
    viewer.scene_tree.find(path).object.traverse(o => {
      const m = o.matrixWorld.elements;
      if (o.isMesh && !lines) {
        o.geometry.computeBoundingBox();
        const [a, b] = [o.geometry.boundingBox.min, o.geometry.boundingBox.max];
        for (const x of [a.x, b.x]) for (const y of [a.y, b.y]) for (const z of [a.z, b.z])
          points.push(apply(m, x, y, z));
      } else if (o.isLine && lines) {
        const p = o.geometry.attributes.position.array;
        for (let i = 0; i < p.length; i += 3) points.push(apply(m, p[i], p[i + 1], p[i + 2]));
      }
    });
  }
  frames.push(points);
}
return frames;
"""


def mesh_corners(driver: Any, paths: Sequence[Sequence[str]], times: Sequence[float | None]) -> list[Any]:
    """For each animation time [s] (``None``: as shown), the scene points (n, 3) of the corners
    of the bounding boxes of the meshes under the scene nodes ``paths``."""
    frames = driver.execute_script(_GEOMETRY, [list(p) for p in paths], list(times), False)
    return [np.asarray(points, dtype=float).reshape(-1, 3) for points in frames]


def line_points(driver: Any, paths: Sequence[Sequence[str]]) -> Any:
    """The scene points (n, 3) of the lines under the scene nodes ``paths``, as shown."""
    (points,) = driver.execute_script(_GEOMETRY, [list(p) for p in paths], [None], True)
    return np.asarray(points, dtype=float).reshape(-1, 3)


def pixels_near(mask: NDArray[np.bool_], column: float, row: float, radius: int = 12) -> int:
    """Number of set pixels of ``mask`` in a square of half-side ``radius`` around a pixel."""
    c, r = round(column), round(row)
    return int(mask[max(0, r - radius) : r + radius + 1, max(0, c - radius) : c + radius + 1].sum())


#: A two-link arm whose joints turn about y: it moves in the x-z plane, gravity -z.
XZ_ARM_URDF = """<?xml version="1.0"?>
<robot name="xz_arm">
  <link name="base"><visual><geometry><box size="0.2 0.2 0.1"/></geometry></visual></link>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/><origin xyz="0 0 0.05"/><axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="50" velocity="5"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0.25 0 0"/><mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual><origin xyz="0.25 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.03" length="0.5"/></geometry>
      <material name="red"><color rgba="0.8 0.1 0.1 1"/></material></visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="50" velocity="5"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.2 0 0"/><mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="0.2 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.025" length="0.4"/></geometry>
      <material name="blue"><color rgba="0.1 0.1 0.8 1"/></material></visual>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/><child link="tool"/><origin xyz="0.4 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
"""
