"""The grasp's payload in a scene: a cube where it waits, at the tool while carried, then where it was put.

A result of a run with a grasp records it (``info["grasp"]``: mass, edge, pick and place
times, the carrying frame); :func:`payload_view` draws the cube for such a result.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from afsmc.core.types import Vector
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult

#: Colour of the payload cube (0xRRGGBB).
PAYLOAD_COLOR = 0x3B7DD8
#: Its node under the scene's root.
PAYLOAD_NODE = "payload"


class PayloadView:
    """The cube of a run's grasp, placed sample by sample.

    Args:
        viewer: The scene's ``meshcat.Visualizer``.
        root: The scene's root node (the cube is ``root/payload``).
        robot: The robot shown.
        result: A run whose ``info["grasp"]`` records the grasp.
    """

    def __init__(self, viewer: Any, root: str, robot: RobotModel, result: SimulationResult) -> None:
        import meshcat.geometry as mg

        record = result.info["grasp"]
        self.robot, self.q = robot, result.q
        self.frame = robot.frame_id(str(record["frame"]))
        last = result.t.size - 1
        self.pick = min(int(np.searchsorted(result.t, float(record["pick"]))), last)
        self.place = min(int(np.searchsorted(result.t, float(record["place"]))), last)
        self.viewer, self.path = viewer, f"{root}/{PAYLOAD_NODE}"
        edge = float(record["edge"])
        viewer[self.path].set_object(mg.Box([edge] * 3), mg.MeshLambertMaterial(color=PAYLOAD_COLOR))

    def pose(self, k: int) -> Vector:
        """World transform of the cube at sample ``k`` (4 x 4): waiting, carried, or put down."""
        held = min(max(k, self.pick), self.place)
        pin.framesForwardKinematics(self.robot.model, self.robot.data, self.q[held])
        return np.array(self.robot.data.oMf[self.frame].homogeneous)

    def show(self, k: int, target: Any = None) -> None:
        """Place the cube for sample ``k`` in the live viewer, or in an animation frame ``target``."""
        (self.viewer if target is None else target)[self.path].set_transform(self.pose(k))


def payload_view(viewer: Any, root: str, robot: RobotModel, result: SimulationResult) -> PayloadView | None:
    """The cube of ``result``'s grasp, or ``None`` (and no cube in the viewer) for a run without one."""
    if "grasp" not in result.info:
        viewer[f"{root}/{PAYLOAD_NODE}"].delete()
        return None
    return PayloadView(viewer, root, robot, result)
