"""The robot model: with `loop_dynamics`, the only module of afsmc that talks to Pinocchio.

A :class:`RobotModel` wraps a Pinocchio model built from a URDF and exposes the terms of
the manipulator equation (eq. 1 of the paper) in the project's notation:

.. math:: B(q)\\ddot q + C(q,\\dot q)\\dot q + g(q) = \\tau
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from afsmc.core.exceptions import InvalidParameterError, ModelLoadError, UnknownNameError
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.urdf_checks import (
    check_model,
    check_xml,
    native_stderr,
    open_empty_ranges,
    parser_reason,
    xml_hint,
)

#: Gravity of the bundled planar arm: its joints turn about z, so "down" is -y [m/s^2].
PLANAR_GRAVITY = (0.0, -9.81, 0.0)


def bundled_urdf(name: str = "planar_3dof") -> Path:
    """Path of a URDF shipped with afsmc (the repository's ``urdf/`` folder)."""
    path = Path(__file__).resolve().parent / "urdf" / f"{name}.urdf"
    if not path.is_file():
        raise ModelLoadError(str(path), "no such bundled URDF")
    return path


class RobotModel:
    """Rigid-body dynamics of a fixed-base manipulator, from a URDF through Pinocchio.

    Args:
        model: A Pinocchio model; use :meth:`from_urdf` to build one from a file.
        source: Where the model came from (shown in messages and reports).
    """

    def __init__(self, model: pin.Model, source: str = "<pinocchio model>", urdf: Path | None = None) -> None:
        if model.nv == 0:
            raise ModelLoadError(source, "the model has no movable joints")
        self.model = model
        #: What loading found and worked around, one line each (e.g. limits not given).
        self.warnings: list[str] = open_empty_ranges(model)
        self.data = model.createData()
        self.source = source
        #: Short name for tables: the registry name, or the URDF's file name without suffix.
        self.name = urdf.stem if urdf is not None else source
        #: URDF the model was built from, if any.
        self.urdf = urdf
        #: Folders searched for ``package://`` meshes.
        self.package_dirs: tuple[Path, ...] = ()
        #: Home configuration [rad, m]; the neutral one unless a loader sets it.
        self.home = np.array(pin.neutral(model), dtype=float)
        #: Frame that carries a payload by default; ``None`` means the last frame.
        self.end_effector: str | None = None
        #: Joints kept and the full configuration the others are locked at, if reduced.
        self.reduction: tuple[tuple[str, ...], Vector] | None = None
        #: Visual geometry for viewers, loaded on demand by :meth:`load_visuals`.
        self.visual_model: pin.GeometryModel | None = None

    @classmethod
    def from_urdf(cls, path: str | Path, gravity: ArrayLike | None = None) -> RobotModel:
        """Load a URDF.

        Args:
            path: URDF file.
            gravity: Gravity vector in the world frame [m/s^2]; ``None`` keeps Pinocchio's
                default (0, 0, -9.81).

        Raises:
            ModelLoadError: The file does not exist or does not parse.
        """
        path = Path(path)
        if not path.is_file():
            raise ModelLoadError(str(path), "no such file")
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise ModelLoadError(str(path), f"not UTF-8 text (byte {exc.start})") from exc
        try:
            root = ElementTree.fromstring(text)
        except ElementTree.ParseError as exc:
            raise ModelLoadError(str(path), f"not valid XML ({exc}){xml_hint(text)}") from exc
        if root.tag != "robot":
            raise ModelLoadError(str(path), f"root element is <{root.tag}>, not <robot>")
        check_xml(path, root)
        with native_stderr() as parser_output:  # urdfdom prints to fd 2: keep it out of our one line
            try:
                model = pin.buildModelFromUrdf(str(path))
            except (RuntimeError, ValueError) as exc:
                failure: Exception | None = exc
            else:
                failure = None
        if failure is not None:
            reason = parser_reason(failure, parser_output)
            raise ModelLoadError(str(path), f"URDF does not parse ({reason})") from failure
        check_model(str(path), model, pin.neutral(model))
        robot = cls(model, str(path), urdf=path)
        if gravity is not None:
            robot.set_gravity(gravity)
        return robot

    @classmethod
    def planar_arm(cls) -> RobotModel:
        """The bundled 3-DOF planar arm of the paper, with in-plane gravity."""
        return cls.from_urdf(bundled_urdf("planar_3dof"), gravity=PLANAR_GRAVITY)

    # -- description -----------------------------------------------------------------

    @property
    def nq(self) -> int:
        """Dimension of the configuration vector."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Number of degrees of freedom (dimension of velocities and torques)."""
        return int(self.model.nv)

    @property
    def joint_names(self) -> list[str]:
        """Names of the movable joints, in the order of q."""
        return [str(name) for name in list(self.model.names)[1:]]

    @property
    def frame_names(self) -> list[str]:
        """Names of all frames (links, joints, fixed frames)."""
        return [str(f.name) for f in self.model.frames]

    @property
    def gravity(self) -> Vector:
        """Gravity vector in the world frame [m/s^2]."""
        return np.array(self.model.gravity.linear, dtype=float)

    def set_gravity(self, gravity: ArrayLike) -> None:
        """Set the gravity vector in the world frame [m/s^2]."""
        g = np.asarray(gravity, dtype=float)
        if g.shape != (3,) or not np.all(np.isfinite(g)):
            raise InvalidParameterError("gravity", gravity, "three finite numbers [m/s^2]")
        self.model.gravity.linear = g

    @property
    def position_limits(self) -> tuple[Vector, Vector]:
        """Lower and upper joint position limits [rad or m]."""
        return (
            np.array(self.model.lowerPositionLimit, dtype=float),
            np.array(self.model.upperPositionLimit, dtype=float),
        )

    @property
    def velocity_limit(self) -> Vector:
        """Joint velocity limits [rad/s or m/s]."""
        return np.array(self.model.velocityLimit, dtype=float)

    @property
    def effort_limit(self) -> Vector:
        """Joint effort limits [N·m or N]."""
        return np.array(self.model.effortLimit, dtype=float)

    def neutral(self) -> Vector:
        """The neutral configuration (zero angles for revolute joints)."""
        return np.array(pin.neutral(self.model), dtype=float)

    # -- dynamics --------------------------------------------------------------------

    def mass_matrix(self, q: Vector) -> Vector:
        """Joint-space inertia matrix B(q) by CRBA, symmetric [kg·m^2]."""
        upper = pin.crba(self.model, self.data, q)
        return np.triu(upper) + np.triu(upper, 1).T

    def nonlinear_effects(self, q: Vector, v: Vector) -> Vector:
        """Coriolis, centrifugal and gravity torques C(q, q̇)q̇ + g(q) [N·m]."""
        return np.array(pin.nonLinearEffects(self.model, self.data, q, v))

    def gravity_torque(self, q: Vector) -> Vector:
        """Gravity torques g(q) [N·m]."""
        return np.array(pin.computeGeneralizedGravity(self.model, self.data, q))

    def inverse_dynamics(self, q: Vector, v: Vector, a: Vector) -> Vector:
        """Torques B(q)a + C(q, q̇)q̇ + g(q) by RNEA [N·m] (a new array, as Pinocchio returns)."""
        return pin.rnea(self.model, self.data, q, v, a)

    def forward_dynamics(self, q: Vector, v: Vector, tau: Vector) -> Vector:
        """Accelerations q̈ = B⁻¹(τ − C q̇ − g) by ABA [rad/s^2] (a new array)."""
        return pin.aba(self.model, self.data, q, v, tau)

    def integrate(self, q: Vector, v: Vector) -> Vector:
        """Configuration reached from q after moving with velocity v for unit time."""
        return np.array(pin.integrate(self.model, q, v))

    def frame_position(self, q: Vector, frame: str) -> Vector:
        """Position of a frame in the world [m]."""
        fid = self.frame_id(frame)
        pin.framesForwardKinematics(self.model, self.data, q)
        return np.array(self.data.oMf[fid].translation, dtype=float)

    def frame_id(self, frame: str) -> int:
        """Index of a frame, with the known names in the error if it does not exist."""
        if not self.model.existFrame(frame):
            raise UnknownNameError("frame", frame, self.frame_names)
        return int(self.model.getFrameId(frame))

    def difference(self, q: Vector, q_target: Vector) -> Vector:
        """Tangent vector from q to q_target (q_target - q for revolute and prismatic joints)."""
        return pin.difference(self.model, q, q_target)

    def reference_configurations(self, srdf: Path) -> dict[str, Vector]:
        """Named postures of an SRDF file, as configurations of this model."""
        pin.loadReferenceConfigurations(self.model, str(srdf), False)
        refs = self.model.referenceConfigurations
        return {str(entry.key()): np.array(entry.data(), dtype=float) for entry in refs}

    def load_visuals(self) -> pin.GeometryModel:
        """Load (once) and return the visual geometry of the URDF, for viewers."""
        if self.visual_model is None:
            if self.urdf is None:
                raise ModelLoadError(self.source, "no URDF to load visual geometry from")
            dirs = [str(d) for d in self.package_dirs]
            self.visual_model = pin.buildGeomFromUrdf(
                self.model, str(self.urdf), pin.VISUAL, package_dirs=dirs
            )
        return self.visual_model

    def reduced(self, joints: Sequence[str], locked_configuration: ArrayLike) -> RobotModel:
        """This robot with only ``joints`` movable, the others locked at a full configuration.

        Raises:
            UnknownNameError: A joint is not a movable joint of the model (the real ones are listed).
        """
        names = self.joint_names
        for name in joints:
            if name not in names:
                raise UnknownNameError("joint", name, names)
        q_locked = self.check_configuration("locked_configuration", locked_configuration)
        lock = [self.model.getJointId(n) for n in names if n not in joints]
        visuals = self.visual_model
        if visuals is not None:
            model, visuals = pin.buildReducedModel(self.model, visuals, lock, q_locked)
        else:
            model = pin.buildReducedModel(self.model, lock, q_locked)
        robot = RobotModel(model, f"{self.source} [{', '.join(joints)}]", urdf=self.urdf)
        robot.visual_model = visuals
        robot.name = self.name
        robot.package_dirs = self.package_dirs
        robot.end_effector = self.end_effector
        robot.reduction = (tuple(joints), q_locked)
        robot.home = np.concatenate([self._joint_slice(self.home, n) for n in robot.joint_names])
        return robot

    def _joint_slice(self, q: Vector, joint: str) -> Vector:
        joint_model = self.model.joints[self.model.getJointId(joint)]
        return q[joint_model.idx_q : joint_model.idx_q + joint_model.nq]

    # -- uncertainty -----------------------------------------------------------------

    def perturbed(self, mismatch: ModelMismatch) -> RobotModel:
        """A copy of this model with scaled link inertias and an added payload."""
        model = self.model.copy()
        for i in range(1, model.njoints):
            inertia = model.inertias[i]
            model.inertias[i] = pin.Inertia(
                mismatch.scaled_mass(str(model.names[i]), inertia.mass),
                inertia.lever,
                inertia.inertia * mismatch.inertia_factor,
            )
        if mismatch.payload > 0.0:
            frame = model.frames[self.frame_id(self.payload_carrier(mismatch.payload_frame))]
            joint = frame.parentJoint
            point = pin.Inertia(mismatch.payload, frame.placement.translation, np.zeros((3, 3)))
            model.inertias[joint] = model.inertias[joint] + point
        robot = RobotModel(model, f"{self.source} ({mismatch.describe()})", urdf=None)
        robot.home, robot.end_effector, robot.reduction = self.home, self.end_effector, self.reduction
        robot.name = self.name
        return robot

    def payload_carrier(self, frame: str | None = None) -> str:
        """The frame a payload goes on: ``frame`` if given, else :attr:`end_effector`, else the last."""
        return frame or self.end_effector or self.frame_names[-1]

    def check_configuration(self, field: str, q: ArrayLike) -> Vector:
        """Return q as a vector of length nq, raising if it has the wrong size."""
        return per_joint(field, q, self.nq, positive=False)
