"""The Meshcat scene of a run: the arm, a translucent ghost on q_d, end-effector paths, a camera.

Built on ``pinocchio.visualize.MeshcatVisualizer`` (imported here, only when a scene is made).
Coordinates are Meshcat's world frame (z up); the camera node lives in three.js's y-up frame,
so a world point (x, y, z) is the camera-node point (x, z, -y).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.types import Vector
from afsmc.model.provenance import with_visuals
from afsmc.model.robot import RobotModel
from afsmc.visualization.meshes import viewer_geometry

#: Vertical field of view of Meshcat's default camera [deg].
CAMERA_FOV = 75.0
#: Colour of the ghost arm that follows q_d (RGBA, translucent).
GHOST_COLOR = (0.6, 0.6, 0.65, 0.3)
#: Colours of the traced end-effector paths (0xRRGGBB): actual and desired.
PATH_COLOR = 0xF29900
DESIRED_PATH_COLOR = 0x888888
ROOT = "afsmc"


def world_to_camera_node(point: ArrayLike) -> list[float]:
    """A Meshcat world point (z up) in the camera node's three.js frame (y up)."""
    x, y, z = (float(c) for c in np.asarray(point, dtype=float))
    return [x, z, -y]


def plane_normal(robot: RobotModel, q: ArrayLike | None = None) -> Vector | None:
    """Common axis of every joint when all are revolute about parallel axes, else ``None``.

    That is a planar arm: it moves in the plane through the base normal to the axis.
    """
    import pinocchio as pin

    q = robot.home if q is None else np.asarray(q, dtype=float)
    data = robot.model.createData()
    jacobian = pin.computeJointJacobians(robot.model, data, q)
    axes = np.asarray(jacobian[3:, :], dtype=float).T
    norms = np.linalg.norm(axes, axis=1)
    if axes.shape[0] == 0 or np.any(norms < 1e-9):
        return None
    axes = axes / norms[:, None]
    if np.all(np.abs(axes @ axes[0]) > 1.0 - 1e-9):
        return np.array(axes[0], dtype=float)
    return None


def frame_positions(robot: RobotModel, q: ArrayLike | None = None) -> Vector:
    """World positions of every frame at ``q`` (home by default), shape (frames, 3) [m]."""
    import pinocchio as pin

    q = robot.home if q is None else np.asarray(q, dtype=float)
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    return np.array([placement.translation for placement in data.oMf], dtype=float)


def view_center(robot: RobotModel) -> Vector:
    """Point the camera looks at (world frame [m]): the base of a planar arm, else the middle
    of the box around the frames at home. The scene is shifted so that it is the origin.
    """
    if plane_normal(robot) is not None:
        return np.zeros(3)
    points = frame_positions(robot)
    return np.asarray(0.5 * (points.min(axis=0) + points.max(axis=0)), dtype=float)


def camera_position(robot: RobotModel, margin: float | None = None) -> Vector:
    """Where the camera sits, relative to :func:`view_center` [m]; it looks at that point.

    A planar arm is seen face on, from across its plane, with gravity pointing down on the
    screen; any other robot from a three-quarter view. The distance fits a sphere around the
    view centre through the farthest frame at home (times ``margin``: by default 1.2 for a
    planar arm, whose links are thin, and 2 for other robots, whose meshes reach past their
    frames) in the field of view.
    """
    normal = plane_normal(robot)
    margin = (1.2 if normal is not None else 2.0) if margin is None else margin
    radius = float(np.max(np.linalg.norm(frame_positions(robot) - view_center(robot), axis=1)))
    distance = margin * max(radius, 0.3) / np.tan(np.radians(CAMERA_FOV) / 2.0)
    gravity = robot.gravity
    if normal is None:
        return distance * np.array([1.0, 0.8, 0.6]) / np.linalg.norm([1.0, 0.8, 0.6])
    if normal[2] < 0.0:
        normal = -normal
    down = gravity - (gravity @ normal) * normal
    # A camera exactly on three.js's up axis has no defined roll: tilt it a hair so that
    # the in-plane "up" (against gravity, else +y) is up on the screen.
    up = -down / np.linalg.norm(down) if np.linalg.norm(down) > 1e-9 else np.array([0.0, 1.0, 0.0])
    return distance * normal - 1e-3 * distance * up


class ArmScene:
    """A robot, its ghost and its paths in a Meshcat viewer.

    Args:
        robot: The robot; its visual geometry is loaded if it is not yet (see
            :func:`~afsmc.model.provenance.with_visuals`; :attr:`robot` is the one shown).
        viewer: A ``meshcat.Visualizer`` (e.g. from :meth:`MeshcatServer.visualizer`).
        ghost: Also show a translucent arm at the desired configuration.
        background: Uniform background colour (RGB in [0, 1]).
        grid: Show Meshcat's floor grid and axes.
    """

    def __init__(
        self,
        robot: RobotModel,
        viewer: Any,
        ghost: bool = True,
        background: Sequence[float] = (1.0, 1.0, 1.0),
        grid: bool = False,
    ) -> None:
        from pinocchio.visualize import MeshcatVisualizer

        robot = with_visuals(robot)
        self.robot = robot
        self.viewer = viewer
        visuals = viewer_geometry(robot.load_visuals())
        self.arm = MeshcatVisualizer(robot.model, None, visuals)
        self.arm.initViewer(viewer=viewer)
        self.arm.loadViewerModel(rootNodeName=f"{ROOT}/robot")
        self.ghost = None
        if ghost:
            ghost_visuals = visuals.copy()
            for obj in ghost_visuals.geometryObjects:
                obj.overrideMaterial = True
                obj.meshColor = np.array(GHOST_COLOR)
            self.ghost = MeshcatVisualizer(robot.model, None, ghost_visuals)
            self.ghost.initViewer(viewer=viewer)
            self.ghost.loadViewerModel(rootNodeName=f"{ROOT}/ghost", visual_color=list(GHOST_COLOR))
        viewer["/Background"].set_property("top_color", list(background))
        viewer["/Background"].set_property("bottom_color", list(background))
        viewer["/Grid"].set_property("visible", grid)
        viewer["/Axes"].set_property("visible", grid)
        self.center = view_center(robot)
        viewer[ROOT].set_transform(_translation(-self.center))
        self.camera = camera_position(robot)
        self.set_camera(self.camera)
        self.display(robot.home, robot.home)

    def set_camera(self, position: ArrayLike) -> None:
        """Put the camera at a position relative to :attr:`center` [m], looking at it."""
        self.camera = np.asarray(position, dtype=float)
        node = self.viewer["/Cameras/default/rotated/<object>"]
        node.set_property("position", world_to_camera_node(self.camera))

    def display(self, q: ArrayLike, q_d: ArrayLike | None = None, target: Any = None) -> None:
        """Place the arm at ``q`` and the ghost at ``q_d`` [rad, m].

        Args:
            q: Configuration of the arm.
            q_d: Configuration of the ghost; ``None`` leaves it where it is.
            target: Where to write the transforms: ``None`` for the live viewer, or an
                animation frame (``meshcat.animation.Animation.at_frame``).
        """
        pairs = [(self.arm, q)] if self.ghost is None or q_d is None else [(self.arm, q), (self.ghost, q_d)]
        for viz, config in pairs:
            if target is not None:
                viz.viewer = target
            try:
                viz.display(np.asarray(config, dtype=float))
            finally:
                viz.viewer = self.viewer

    def set_path(self, points: ArrayLike, desired: bool = False) -> None:
        """Draw a polyline through world points of shape (n, 3) [m] (the traced path)."""
        import meshcat.geometry as mg

        xyz = np.asarray(points, dtype=np.float32)
        name = "desired_path" if desired else "path"
        if xyz.shape[0] < 2:
            self.viewer[f"{ROOT}/{name}"].delete()
            return
        color = DESIRED_PATH_COLOR if desired else PATH_COLOR
        line = mg.Line(mg.PointsGeometry(xyz.T), mg.LineBasicMaterial(color=color, linewidth=2))
        self.viewer[f"{ROOT}/{name}"].set_object(line)

    def show(self, robot: bool = True, ghost: bool = True, paths: bool = True) -> None:
        """Show or hide the arm, the ghost and the paths."""
        self.viewer[f"{ROOT}/robot"].set_property("visible", robot)
        self.viewer[f"{ROOT}/ghost"].set_property("visible", ghost and self.ghost is not None)
        self.viewer[f"{ROOT}/path"].set_property("visible", paths)
        self.viewer[f"{ROOT}/desired_path"].set_property("visible", paths)


def _translation(offset: Vector) -> Vector:
    transform = np.eye(4)
    transform[:3, 3] = offset
    return transform


def end_effector_path(robot: RobotModel, q: ArrayLike, frame: str | None = None) -> Vector:
    """World positions [m] of the end effector along configurations ``q`` (one per row)."""
    name = frame or robot.end_effector or robot.frame_names[-1]
    return np.array([robot.frame_position(np.asarray(qk, dtype=float), name) for qk in np.asarray(q)])
