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
from afsmc.visualization.framing import (
    View,
    fit_view,
    floor_lines,
    frame_view,
    motion_points,
    plane_normal,
    view_axes,
)
from afsmc.visualization.meshes import viewer_geometry
from afsmc.visualization.payload import PayloadView
from afsmc.visualization.readout import TimeReadout

#: Colour of the ghost arm that follows q_d (RGBA, translucent).
GHOST_COLOR = (0.6, 0.6, 0.65, 0.3)
#: Colours of the traced end-effector paths (0xRRGGBB): actual and desired.
PATH_COLOR = 0xF29900
DESIRED_PATH_COLOR = 0x888888
#: Colour of the floor grid (0xRRGGBB).
FLOOR_COLOR = 0xCCCCCC
ROOT = "afsmc"


def world_to_camera_node(point: ArrayLike) -> list[float]:
    """A Meshcat world point (z up) in the camera node's three.js frame (y up)."""
    x, y, z = (float(c) for c in np.asarray(point, dtype=float))
    return [x, z, -y]


def view_center(robot: RobotModel, q: ArrayLike | None = None, paths: Sequence[ArrayLike] = ()) -> Vector:
    """Point the camera looks at (world frame [m]): the middle of the motion's box (home by default).

    The scene is shifted so that it is the origin. See :func:`~afsmc.visualization.framing.frame_view`.
    """
    return frame_view(robot, q, paths).center


def camera_position(robot: RobotModel, q: ArrayLike | None = None, paths: Sequence[ArrayLike] = ()) -> Vector:
    """Where the camera sits, relative to :func:`view_center` [m]; it looks at that point.

    A planar arm is seen face on with gravity pointing down the screen, any other robot from a
    three-quarter view, +x to the right; from just far enough that the robot over
    configurations ``q`` (home by default) and the ``paths`` lie within the middle 80 % of the
    frame (:data:`~afsmc.visualization.framing.FILL`).
    """
    return frame_view(robot, q, paths).position


class ArmScene:
    """A robot, its ghost and its paths in a Meshcat viewer.

    Args:
        robot: The robot; its visual geometry is loaded if it is not yet (see
            :func:`~afsmc.model.provenance.with_visuals`; :attr:`robot` is the one shown).
        viewer: A ``meshcat.Visualizer`` (e.g. from :meth:`MeshcatServer.visualizer`).
        ghost: Also show a translucent arm at the desired configuration.
        background: Uniform background colour (RGB in [0, 1]).
        grid: Show Meshcat's own grid and axes (at the world origin, 0.5 m cells).
        floor: Show afsmc's grid at the robot's base, sized to the motion (see :meth:`frame`).
    """

    def __init__(
        self,
        robot: RobotModel,
        viewer: Any,
        ghost: bool = True,
        background: Sequence[float] = (1.0, 1.0, 1.0),
        grid: bool = False,
        floor: bool = True,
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
        self.floor = floor
        self.readout: TimeReadout | None = None
        #: The payload of the run shown, when it has a grasp (set by ``show_result``).
        self.payload: PayloadView | None = None
        self.frame()
        self.display(robot.home, robot.home)

    def frame(self, q: ArrayLike | None = None, paths: Sequence[ArrayLike] = ()) -> View:
        """Aim the camera at the robot over configurations ``q`` (rows; home if ``None``) and
        world ``paths`` [m] (see :func:`~afsmc.visualization.framing.frame_view`), and lay the
        floor under them. Returns the view (also in :attr:`view`).
        """
        import meshcat.geometry as mg

        points = motion_points(self.robot, q, paths)
        self.view = fit_view(points, *view_axes(self.robot))
        self.viewer[ROOT].set_transform(_translation(-self.view.center))
        self.set_camera(self.view.position)
        if self.floor:
            lines = floor_lines(points, self.view, self.robot.gravity, plane_normal(self.robot) is not None)
            geometry = mg.PointsGeometry(lines.T.astype(np.float32))
            self.viewer[f"{ROOT}/floor"].set_object(
                mg.LineSegments(geometry, mg.LineBasicMaterial(color=FLOOR_COLOR))
            )
        return self.view

    @property
    def center(self) -> Vector:
        """The point the camera looks at, the scene's origin (world frame) [m]: :attr:`view`'s."""
        return self.view.center

    def set_readout(self, labels: Sequence[str]) -> TimeReadout:
        """The time readout that shows ``labels[k]`` at frame ``k`` (the current one if it does)."""
        if self.readout is None or self.readout.labels != list(labels):
            self.readout = TimeReadout(self.viewer, labels)
        return self.readout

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

    def show(self, robot: bool = True, ghost: bool = True, paths: bool = True, floor: bool = True) -> None:
        """Show or hide the arm, the ghost, the paths and the floor."""
        self.viewer[f"{ROOT}/floor"].set_property("visible", floor)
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
