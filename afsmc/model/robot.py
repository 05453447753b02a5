"""The robot model: with `loop_dynamics`, the only module of afsmc that talks to Pinocchio.

A :class:`RobotModel` wraps a Pinocchio model built from a URDF and exposes the terms of
the manipulator equation (eq. 1 of the paper) in the project's notation:

.. math:: B(q)\\ddot q + C(q,\\dot q)\\dot q + g(q) = \\tau
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from afsmc.core.exceptions import InvalidParameterError, ModelLoadError, UnknownNameError
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint
from afsmc.model.inertial_checks import check_inertials
from afsmc.model.joint_roles import JointRoles, joint_roles
from afsmc.model.meshes import visual_urdf
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.urdf_checks import check_model, check_structure, native_stderr, parser_reason
from afsmc.model.urdf_text import read_urdf

LOCK_HINT = "lock it by naming the others in --joints"
#: Gravity of the bundled planar arm: its joints turn about z, so "down" is -y [m/s^2].
PLANAR_GRAVITY = (0.0, -9.81, 0.0)
#: How far from 1 the norm of a continuous joint's (cos, sin) in a given configuration may be [-]:
#: a pair typed to four digits (bravo7's home, 0.0388 and 0.9992: 0.99995) is one.
UNIT_PAIR_TOLERANCE = 1e-3


def bundled_urdf(name: str = "planar_3dof") -> Path:
    """Path of a URDF shipped with afsmc (the repository's ``urdf/`` folder)."""
    path = Path(__file__).resolve().parent / "urdf" / f"{name}.urdf"
    if not path.is_file():
        raise ModelLoadError(str(path), "no such bundled URDF")
    return path


def _open_placeholder_limits(model: pin.Model, roles: JointRoles) -> list[str]:
    """Read the joints whose ``<limit>`` is all zeros as unlimited (in ``model``); the warning, if any."""
    joints = [name for name in roles.placeholder if model.existJointName(name)]
    if not joints:
        return []
    low, high = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    for name in joints:
        joint = model.joints[model.getJointId(name)]
        low[joint.idx_q : joint.idx_q + joint.nq] = -np.inf
        high[joint.idx_q : joint.idx_q + joint.nq] = np.inf
    model.lowerPositionLimit, model.upperPositionLimit = low, high
    return [
        f"joints {', '.join(joints)} give lower = upper = effort = velocity = 0 (no limit set, as CAD "
        "exporters write): read as no position, velocity or effort limit"
    ]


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
        #: What loading found and worked around, one line each (e.g. tool extensions ignored).
        self.warnings: list[str] = []
        #: The roles of the URDF's joints (grippers, mimic, immobile); empty without a URDF.
        self.roles = JointRoles()
        #: The URDF's text as Pinocchio loaded it (tool extensions removed, inertias balanced).
        self.urdf_text: str | None = None
        #: Inertias that violate the triangle inequality were balanced (``--balance-inertia``).
        self.balance_inertia = False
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
    def from_urdf(
        cls, path: str | Path, gravity: ArrayLike | None = None, balance_inertia: bool = False
    ) -> RobotModel:
        """Load a URDF, checking it in the order that names the real problem.

        The file, its XML and xacro (:func:`~afsmc.model.urdf_text.read_urdf`), its structure
        (:func:`~afsmc.model.urdf_checks.check_structure`), its dynamics
        (:func:`~afsmc.model.inertial_checks.check_inertials`, then the mass matrix). Meshes are
        not read: only a viewer needs them (:meth:`load_visuals`).

        Args:
            path: URDF file.
            gravity: Gravity vector in the world frame [m/s^2]; ``None`` keeps Pinocchio's
                default (0, 0, -9.81).
            balance_inertia: Repair inertias that violate the triangle inequality (MuJoCo's
                ``balanceinertia``) instead of refusing them; each is named in :attr:`warnings`.

        Raises:
            ModelLoadError: The file does not exist, does not parse, or is not physical.
        """
        path = Path(path)
        urdf = read_urdf(path)
        check_structure(path, urdf.root)
        balanced = check_inertials(path, urdf.root, balance_inertia)
        text = ElementTree.tostring(urdf.root, encoding="unicode") if balanced else urdf.text
        with native_stderr() as parser_output:  # urdfdom prints to fd 2: keep it out of our one line
            try:
                model = pin.buildModelFromXML(text)
            except (RuntimeError, ValueError) as exc:
                failure: Exception | None = exc
            else:
                failure = None
        if failure is not None:
            reason = parser_reason(failure, parser_output)
            raise ModelLoadError(str(path), f"URDF does not parse ({reason})") from failure
        roles = joint_roles(urdf.root)
        warnings = [*urdf.warnings, *balanced, *_open_placeholder_limits(model, roles)]
        check_model(str(path), model, pin.neutral(model))
        robot = cls(model, str(path), urdf=path)
        robot.warnings, robot.roles, robot.urdf_text = warnings, roles, text
        robot.balance_inertia = balance_inertia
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
    def joint_units(self) -> list[str]:
        """Unit of each degree of freedom's position: ``"m"`` for prismatic joints, ``"rad"`` otherwise."""
        units = []
        for joint in self.model.joints[1:]:
            prismatic = joint.shortname().startswith("JointModelP") and "Planar" not in joint.shortname()
            units += ["m" if prismatic else "rad"] * joint.nv
        return units

    def coordinate_joints(self) -> list[str | None]:
        """For each entry of q, the joint whose position it is; ``None`` for a (cos, sin) pair or a
        multi-DOF joint's entries, which are not positions with a range."""
        names: list[str | None] = []
        for name, joint in zip(self.joint_names, self.model.joints[1:], strict=True):
            names += [name if joint.nq == joint.nv == 1 else None] * joint.nq
        return names

    def check_one_dof(self) -> None:
        """Refuse a model with a joint of several degrees of freedom (planar, floating): one line naming it.

        Raises:
            ModelLoadError: Naming the joint and the way out (lock it with ``--joints``).
        """
        for name, joint in zip(self.joint_names, self.model.joints[1:], strict=True):
            if joint.nv != 1:
                raise ModelLoadError(
                    self.source,
                    f"joint {name!r} has {joint.nv} degrees of freedom ({joint.shortname()}): afsmc "
                    f"controls one-DOF joints (revolute, continuous, prismatic); {LOCK_HINT}",
                )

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
        """Joint effort limits [N·m or N], as the URDF gives them (0 where it states none)."""
        return np.array(self.model.effortLimit, dtype=float)

    @property
    def saturation_limit(self) -> Vector:
        """The effort each actuator saturates at [N·m or N]: the URDF's limit where it states one
        (> 0 and finite), else inf: a joint that states no limit does not saturate."""
        effort = self.effort_limit
        return np.where((effort > 0.0) & np.isfinite(effort), effort, np.inf)

    def neutral(self) -> Vector:
        """The neutral configuration (zero angles for revolute joints)."""
        return np.array(pin.neutral(self.model), dtype=float)

    # -- dynamics --------------------------------------------------------------------

    def mass_matrix(self, q: Vector) -> Vector:
        """Joint-space inertia matrix B(q) by CRBA, symmetric [kg·m^2]."""
        return self.mass_matrices(np.asarray(q, dtype=float)[None, :])[0]

    def mass_matrices(self, q: np.ndarray) -> np.ndarray:
        """B(q) at each configuration (a row of ``q``) [kg·m^2], indexed (configuration, i, j): CRBA
        fills the upper triangle, mirrored below in one pass over the stack."""
        upper = np.empty((len(q), self.nv, self.nv))
        for k, x in enumerate(q):
            try:
                upper[k] = pin.crba(self.model, self.data, x)
            except ValueError as error:
                raise self._size_error(error, q=x) from None
        below = np.tril(np.ones((self.nv, self.nv), dtype=bool), -1)
        # + 0.0 makes -0 into 0, as the sum triu(U) + triu(U, 1)ᵀ of the single matrix does
        return np.where(below, upper.swapaxes(1, 2), upper) + 0.0

    def nonlinear_effects(self, q: Vector, v: Vector) -> Vector:
        """Coriolis, centrifugal and gravity torques C(q, q̇)q̇ + g(q) [N·m]."""
        try:
            return np.array(pin.nonLinearEffects(self.model, self.data, q, v))
        except ValueError as error:
            raise self._size_error(error, q=q, v=v) from None

    def gravity_torque(self, q: Vector) -> Vector:
        """Gravity torques g(q) [N·m]."""
        try:
            return np.array(pin.computeGeneralizedGravity(self.model, self.data, q))
        except ValueError as error:
            raise self._size_error(error, q=q) from None

    def inverse_dynamics(self, q: Vector, v: Vector, a: Vector) -> Vector:
        """Torques B(q)a + C(q, q̇)q̇ + g(q) by RNEA [N·m] (a new array, as Pinocchio returns)."""
        try:
            return pin.rnea(self.model, self.data, q, v, a)
        except ValueError as error:
            raise self._size_error(error, q=q, v=v, a=a) from None

    def inverse_dynamics_along(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """:meth:`inverse_dynamics` at each row (a state) of q, v and a [N·m], in one call where
        Pinocchio has ``rneaInParallel`` (its results are ``pin.rnea``'s bits)."""
        from afsmc.model.loop_dynamics import BatchInverseDynamics  # it builds on this module

        q, v, a = (np.ascontiguousarray(x, dtype=float) for x in (q, v, a))
        tau = np.empty((len(q), self.nv))
        BatchInverseDynamics(self)(q, v, a, tau)
        return tau

    def inverse_dynamics_slopes(self, q: Vector, v: Vector, a: Vector) -> tuple[Vector, Vector]:
        """(∂τ/∂q, ∂τ/∂q̇) of the inverse dynamics, analytic (Pinocchio's RNEA derivatives)
        [N·m/rad, N·m·s/rad]."""
        dq, dv, _ = pin.computeRNEADerivatives(self.model, self.data, q, v, a)
        return np.array(dq), np.array(dv)

    def forward_dynamics(self, q: Vector, v: Vector, tau: Vector) -> Vector:
        """Accelerations q̈ = B⁻¹(τ − C q̇ − g) by ABA [rad/s^2] (a new array)."""
        try:
            return pin.aba(self.model, self.data, q, v, tau)
        except ValueError as error:
            raise self._size_error(error, q=q, v=v, tau=tau) from None

    def integrate(self, q: Vector, v: Vector) -> Vector:
        """Configuration reached from q after moving with velocity v for unit time."""
        return np.array(pin.integrate(self.model, q, v))

    def frame_position(self, q: Vector, frame: str) -> Vector:
        """Position of a frame in the world [m]."""
        fid = self.frame_id(frame)
        try:
            pin.framesForwardKinematics(self.model, self.data, q)
        except ValueError as error:
            raise self._size_error(error, q=q) from None
        return np.array(self.data.oMf[fid].translation, dtype=float)

    def _size_error(self, error: ValueError, **vectors: ArrayLike) -> Exception:
        """What a Pinocchio call's refusal means: the first of ``vectors`` (q of nq values, the
        others of nv) of another size, as :class:`InvalidParameterError`; else the error itself."""
        for name, value in vectors.items():
            size, expected = np.size(value), self.nq if name == "q" else self.nv
            if size != expected:
                what = "nq" if name == "q" else "nv"
                return InvalidParameterError(
                    name, value, f"a vector of {what} = {expected} values, not {size}"
                )
        return error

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

    def urdf_root(self) -> ElementTree.Element:
        """The ``<robot>`` element of the URDF as loaded (tool extensions removed, inertias balanced);
        for a model built from a Pinocchio model beside its file, the file as read.

        Raises:
            ModelLoadError: The robot has no URDF, or its file cannot be read.
        """
        if self.urdf_text is not None:
            return ElementTree.fromstring(self.urdf_text)
        if self.urdf is None:
            raise ModelLoadError(self.source, "no URDF to read")
        return read_urdf(self.urdf).root

    def load_visuals(self) -> pin.GeometryModel:
        """Load (once) and return the visual geometry of the URDF, for viewers.

        A mesh that is missing or cannot be read is drawn from the link's collision geometry
        or as its inertia box (:func:`~afsmc.model.meshes.visual_urdf`), with a line in
        :attr:`warnings`.

        Raises:
            ModelLoadError: The robot has no URDF, or Pinocchio cannot build its geometry.
        """
        if self.visual_model is None:
            if self.urdf is None or self.urdf_text is None:
                raise ModelLoadError(self.source, "no URDF to load visual geometry from")
            text, warnings = visual_urdf(self.urdf_root(), self.urdf, self.package_dirs)
            with native_stderr() as parser_output:
                try:
                    self.visual_model = pin.buildGeomFromUrdfString(self.model, text, pin.VISUAL)
                except (RuntimeError, ValueError) as exc:
                    reason = parser_reason(exc, parser_output)
                    raise ModelLoadError(self.source, f"cannot build its visual geometry ({reason})") from exc
            self.warnings += [w for w in warnings if w not in self.warnings]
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
        self._hand_down(robot)
        robot.visual_model = visuals
        robot.package_dirs = self.package_dirs
        robot.reduction = (tuple(joints), q_locked)
        robot.home = np.concatenate([self._joint_slice(self.home, n) for n in robot.joint_names])
        return robot

    def twin(self) -> RobotModel:
        """This robot with Pinocchio data of its own, the model shared: for work in another thread
        (Pinocchio's algorithms write their results into the data they are given)."""
        twin = copy.copy(self)
        twin.data = self.model.createData()
        return twin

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
        self._hand_down(robot)
        robot.home, robot.reduction = self.home, self.reduction
        return robot

    def _hand_down(self, robot: RobotModel) -> None:
        """Give a model made from this one (reduced, perturbed) what loading found about the file."""
        robot.name, robot.end_effector = self.name, self.end_effector
        robot.warnings, robot.roles = list(self.warnings), self.roles
        robot.urdf_text, robot.balance_inertia = self.urdf_text, self.balance_inertia

    def payload_carrier(self, frame: str | None = None) -> str:
        """The frame a payload goes on: ``frame`` if given, else :attr:`end_effector`, else the last."""
        return frame or self.end_effector or self.frame_names[-1]

    def check_configuration(self, field: str, q: ArrayLike) -> Vector:
        """Return q as a vector of length nq, raising if it has the wrong size, or (on a model with
        continuous joints) if a joint's (cos, sin) pair is not of norm 1."""
        q = per_joint(field, q, self.nq, positive=False)
        if self.nq != self.nv and not pin.isNormalized(self.model, q, UNIT_PAIR_TOLERANCE):
            raise InvalidParameterError(
                field, q.tolist(), "a configuration whose (cos, sin) pairs have norm 1"
            )
        return q
