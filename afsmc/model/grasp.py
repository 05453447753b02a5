"""A payload the plant picks up and puts down during a run, unknown to the controller.

From the pick instant to the place instant the plant's tool frame carries a solid cube;
before and after, the arm is the plant's own. The controller's model never has it: each
grasp and each release is a step in the load the reaching law must take up.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.validation import number, positive_float
from afsmc.model.robot import RobotModel

#: Density of the carried cube [kg/m³] (water): its edge is (m/ρ)^(1/3).
PAYLOAD_DENSITY = 1000.0


@dataclass(frozen=True)
class Grasp:
    """A cube picked up at ``pick`` and released at ``place``, carried at a frame in between.

    The cube's centre is the frame's origin; its inertia about it is ``m a²/6`` about each
    axis, ``a`` its edge.

    Attributes:
        share: Its mass as a share of the arm's, the mass of the bodies the joints move [-].
        mass: Its mass [kg]; replaces ``share`` when given.
        pick: When the gripper closes [s].
        place: When it opens [s], after ``pick``.
        frame: Frame that carries it; ``None``: the robot's end effector (as for a payload).
        density: Density of the cube [kg/m³], which sets its edge.
    """

    share: float = 0.15
    mass: float | None = None
    pick: float = 3.0
    place: float = 9.0
    frame: str | None = None
    density: float = PAYLOAD_DENSITY

    def __post_init__(self) -> None:
        object.__setattr__(self, "share", number("grasp.share", self.share, minimum=0.0))
        if self.mass is not None:
            object.__setattr__(self, "mass", number("grasp.mass", self.mass, minimum=0.0))
        object.__setattr__(self, "pick", number("grasp.pick", self.pick, minimum=0.0))
        place = number("grasp.place", self.place, minimum=0.0)
        if place <= self.pick:
            raise InvalidParameterError("grasp.place", self.place, f"a time after pick = {self.pick:g} s")
        object.__setattr__(self, "place", place)
        object.__setattr__(self, "density", positive_float("grasp.density", self.density))
        if self.frame is not None and (not isinstance(self.frame, str) or not self.frame):
            raise InvalidParameterError("grasp.frame", self.frame, "a frame name")

    def on(self, robot: RobotModel) -> Grasp:
        """This grasp with its mass and frame as they are on ``robot`` (nothing left to resolve)."""
        return replace(self, mass=self.payload(robot), frame=robot.payload_carrier(self.frame))

    def payload(self, robot: RobotModel) -> float:
        """The cube's mass on ``robot`` [kg]: :attr:`mass`, or :attr:`share` of its arm's."""
        return self.mass if self.mass is not None else self.share * arm_mass(robot)

    def edge(self, robot: RobotModel) -> float:
        """The cube's edge on ``robot`` [m]."""
        return float(np.cbrt(self.payload(robot) / self.density))

    def carried(self, t: float) -> bool:
        """Whether the cube is carried at time ``t`` [s]: from ``pick`` (included) to ``place``."""
        return self.pick <= t < self.place

    def carrying(self, robot: RobotModel, plant: RobotModel) -> RobotModel:
        """``plant`` (a model of ``robot``, perhaps perturbed) with the cube at its frame."""
        mass = self.payload(robot)
        frame = plant.model.frames[plant.frame_id(plant.payload_carrier(self.frame))]
        model = plant.model.copy()
        inertia = np.eye(3) * (mass * self.edge(robot) ** 2 / 6.0)
        cube = pin.Inertia(mass, frame.placement.translation, inertia)
        model.inertias[frame.parentJoint] = model.inertias[frame.parentJoint] + cube
        carrying = RobotModel(model, f"{plant.source} (carrying {self.describe(robot)})", urdf=None)
        carrying.home, carrying.end_effector = plant.home, plant.end_effector
        carrying.reduction = plant.reduction
        carrying.name = plant.name
        return carrying

    def describe(self, robot: RobotModel) -> str:
        """One line for reports."""
        where = self.frame or robot.payload_carrier()
        return f"{self.payload(robot):.3g} kg cube at {where} from {self.pick:g} s to {self.place:g} s"

    def record(self, robot: RobotModel) -> dict[str, object]:
        """What a result records of it (the viewer draws the cube from this)."""
        frame = robot.payload_carrier(self.frame)
        mass, edge = self.payload(robot), self.edge(robot)
        return {"mass": mass, "edge": edge, "pick": self.pick, "place": self.place, "frame": frame}


def arm_mass(robot: RobotModel) -> float:
    """Mass of the bodies the joints move (a fixed base is not counted) [kg]."""
    return float(sum(inertia.mass for inertia in robot.model.inertias[1:]))
