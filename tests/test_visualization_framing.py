"""Framing, floor and time readout of the viewer, without a browser (real Meshcat for the readout)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from browser_support import XZ_ARM_URDF

from afsmc import SimulationResult, run_scenario
from afsmc.core.exceptions import ViewerError
from afsmc.model.registry import load_robot
from afsmc.model.robot import RobotModel
from afsmc.visualization import MeshcatServer, build_scene, frame_samples, record_animation
from afsmc.visualization.framing import (
    CAMERA_FOV,
    FILL,
    View,
    fit_view,
    floor_lines,
    frame_view,
    motion_points,
    view_axes,
)
from afsmc.visualization.readout import PATH, time_labels

#: meshcat's server module imports a deprecated pyzmq name when the viewer is imported.
pytestmark = pytest.mark.filterwarnings("ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning")


@pytest.fixture(scope="module")
def xz_arm(tmp_path_factory: pytest.TempPathFactory) -> RobotModel:
    path = tmp_path_factory.mktemp("urdf") / "xz_arm.urdf"
    path.write_text(XZ_ARM_URDF)
    return load_robot(str(path), visuals=True)


def pinhole(view: View, points: np.ndarray, aspect: float = 1.0) -> np.ndarray:
    """(x, y) of points in the frame, -1 to 1 edge to edge, recomputed from the camera's position."""
    camera = view.center + view.distance * view.direction
    forward, right = -view.direction, np.cross(-view.direction, view.up)
    relative = points - camera
    depth = relative @ forward
    tan_v = math.tan(math.radians(CAMERA_FOV) / 2.0)
    return np.c_[relative @ right / (depth * tan_v * aspect), relative @ view.up / (depth * tan_v)]


def test_planar_arm_is_seen_face_on_with_x_right_and_gravity_down(arm: RobotModel) -> None:
    """The bundled arm (x-y plane, gravity -y) is seen from +z with +x right and +y up."""
    direction, up = view_axes(arm)
    np.testing.assert_allclose(direction, [0.0, 0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(up, [0.0, 1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(np.cross(up, direction), [1.0, 0.0, 0.0], atol=1e-12)


def test_an_arm_in_the_xz_plane_is_seen_from_minus_y_with_x_right(xz_arm: RobotModel) -> None:
    """A 2-link arm turning about y is seen from -y (not +y, which puts +x on the left), z up."""
    direction, up = view_axes(xz_arm)
    np.testing.assert_allclose(direction, [0.0, -1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(np.cross(up, direction), [1.0, 0.0, 0.0], atol=1e-12)


def test_a_spatial_robot_gets_a_three_quarter_view_with_x_right() -> None:
    """The UR5 is seen from the front right and above: +x mostly right, +z mostly up."""
    direction, up = view_axes(load_robot("ur5"))
    right = np.cross(up, direction)
    assert right[0] > 0.7 and up[2] > 0.8 and np.all(np.abs(direction) > 0.3)


def test_the_view_holds_every_point_inside_the_fill_and_reaches_it() -> None:
    """Seeded random points all project within FILL of the frame, and one lies on its edge."""
    rng = np.random.default_rng(7)
    points = rng.normal(size=(400, 3)) * [0.3, 1.2, 0.5] + [2.0, -1.0, 0.4]
    for direction in (np.array([0.6, -0.7, 0.38]), np.array([0.0, -1.0, 0.0])):
        direction = direction / np.linalg.norm(direction)
        up = np.array([0.0, 0.0, 1.0]) - direction[2] * direction
        view = fit_view(points, direction, up / np.linalg.norm(up))
        reach = np.abs(pinhole(view, points)).max()
        assert reach == pytest.approx(FILL, rel=1e-9)


def test_the_camera_on_the_z_axis_is_tilted_toward_minus_up() -> None:
    """Looking down z, the camera leans a hair against the screen-up so that Meshcat keeps the roll."""
    view = View(np.zeros(3), np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0]), 2.0)
    position = view.position
    assert position[2] == pytest.approx(2.0) and -0.01 < position[1] < 0.0 and position[0] == 0.0


def test_motion_points_cover_the_geometry_at_every_configuration(arm: RobotModel) -> None:
    """Stretched along x, then along y, the arm's points reach its 2.4 m plus the 6 cm tool ball."""
    points = motion_points(arm, np.array([[0.0, 0.0, 0.0], [math.pi / 2, 0.0, 0.0]]))
    assert points[:, 0].max() == pytest.approx(2.46) and points[:, 1].max() == pytest.approx(2.46)


def test_paths_are_framed_with_the_robot(arm: RobotModel) -> None:
    """A path point far from the arm moves the view's centre and pushes the camera back."""
    near, far = frame_view(arm), frame_view(arm, paths=[np.array([[0.0, 6.0, 0.0]])])
    assert far.distance > near.distance + 1.0 and far.center[1] > near.center[1] + 2.0


def test_a_configuration_of_nan_cannot_be_framed(arm: RobotModel) -> None:
    """NaN joint angles leave nothing finite to frame: a ViewerError, not a camera at NaN."""
    with pytest.raises(ViewerError, match="no finite points"):
        frame_view(arm, np.full((2, 3), np.nan))


def test_the_floor_lies_across_gravity_at_the_base() -> None:
    """The UR5's floor is level at its base's lowest point, larger than the arm, with a line through x = 0."""
    ur5 = load_robot("ur5", visuals=True)
    points = motion_points(ur5)
    lines = floor_lines(points, frame_view(ur5), ur5.gravity, planar=False)
    assert np.all(lines[:, 2] == points[:, 2].min()) and -0.01 < points[:, 2].min() <= 0.0
    assert np.ptp(lines[:, 0]) > np.ptp(points[:, 0]) and np.ptp(lines[:, 1]) > np.ptp(points[:, 1])
    starts, ends = lines[0::2], lines[1::2]
    assert np.any((starts[:, 0] == 0.0) & (ends[:, 0] == 0.0))


def test_the_floor_drops_to_the_lowest_point_of_the_motion() -> None:
    """When the motion goes below the base, the floor is at its lowest point, not through it."""
    ur5 = load_robot("ur5", visuals=True)
    points = np.vstack([motion_points(ur5), [[0.3, 0.0, -0.25]]])
    assert np.all(floor_lines(points, frame_view(ur5), ur5.gravity, planar=False)[:, 2] == -0.25)


def test_a_planar_arm_gets_its_grid_behind_it(arm: RobotModel) -> None:
    """Seen face on, the bundled arm's grid lies in its plane, farther from the camera than the arm."""
    view, points = frame_view(arm), motion_points(arm)
    depth = floor_lines(points, view, arm.gravity, planar=True) @ view.direction
    assert np.ptp(depth) < 1e-9 and depth.max() < (points @ view.direction).min()


def test_time_labels_share_one_width_and_resolve_the_frame_step() -> None:
    """Labels are right-aligned to the widest time, with 2 decimals at 30 fps and 3 at a quarter speed."""
    t = np.array([0.0, 9.99, 10.0])
    assert time_labels(t, 1 / 30) == ["t =  0.00 s", "t =  9.99 s", "t = 10.00 s"]
    assert time_labels(t[:1], 0.25 / 30) == ["t = 0.000 s"]


@pytest.fixture(scope="module")
def run() -> SimulationResult:
    return run_scenario("tracking", "afsmc", dt=1e-3, duration=0.5)


def test_the_recorded_readout_spells_each_frame_time(arm: RobotModel, run: SimulationResult) -> None:
    """Replaying the readout's visibility keys gives, at every frame, that frame's time label."""
    with MeshcatServer() as server:
        scene = build_scene(server.visualizer(), run, arm)
        animation = record_animation(scene, run, speed=0.5)
    frames = frame_samples(run.t, speed=0.5)
    labels = time_labels(run.t[frames], 0.5 / 30)
    named = {path.lower(): clip for path, clip in animation.clips.items()}  # meshcat's lower() is str()
    clips = {path: clip for path, clip in named.items() if path.startswith(PATH)}
    assert clips and all(
        c.tracks["visible"].frames[0] == 0 and c.tracks["visible"].frames[-1] == frames.size - 1
        for c in clips.values()
    )
    for k, label in enumerate(labels):
        cells = [" "] * len(label)
        for path, clip in clips.items():
            track = clip.tracks["visible"]
            if track.values[int(np.searchsorted(track.frames, k, side="right")) - 1]:
                cell, code = Path(path).name[1:].split("_")
                assert cells[int(cell)] == " ", (k, path)
                cells[int(cell)] = chr(int(code))
        assert "".join(cells) == label
