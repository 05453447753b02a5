"""The simulated plant of eq. 1, engine-independent: mismatch, friction, disturbance, actuators.

.. math:: B(q)\\ddot q + C(q,\\dot q)\\dot q + F_d \\dot q + F_s(\\dot q) + \\tau_d(t) + g(q) = \\tau

A :class:`Plant` holds what every physics engine shares (the plant's model, the unmodelled
torques, the actuator saturation) and leaves :meth:`Plant.acceleration` to the engine:
:class:`~afsmc.simulation.plants.pinocchio_plant.PinocchioPlant` (ABA) or
:class:`~afsmc.simulation.plants.mujoco_plant.MujocoPlant`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.model.actuators import Actuators
from afsmc.model.grasp import Grasp
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel
from afsmc.model.uncertainty import Friction, PaperDisturbance


class Plant(ABC):
    """The uncertain plant a controller runs against; subclasses supply the engine.

    Args:
        robot: The nominal model; the plant uses ``robot.perturbed(mismatch)``.
        friction: Joint friction; ``None`` for none.
        disturbance: Torque disturbance τ_d; ``None`` for none.
        mismatch: Parameter mismatch between plant and controller model (eq. 4).
        torque_limits: Saturate the applied torque at the URDF's effort limits.
        actuators: Lag and torque noise of the actuators (after saturation).
        model: The plant's own model (e.g. loaded from a perturbed URDF written by
            :func:`afsmc.model.perturbed_urdf.write_perturbed_urdf`); overrides ``mismatch``'s
            in-memory copy.
        grasp: A payload picked up and put down during the run; ``None`` for none.
    """

    #: Name of the physics engine (see :data:`afsmc.simulation.plants.PLANT_BACKENDS`).
    backend = "abstract"
    #: True when the engine has its own integrator (:meth:`native_step`).
    has_native_step = False

    def __init__(
        self,
        robot: RobotModel,
        *,
        friction: Friction | None = Friction(),
        disturbance: PaperDisturbance | None = PaperDisturbance(),
        mismatch: ModelMismatch = ModelMismatch(),
        torque_limits: bool = False,
        actuators: Actuators = Actuators(),
        model: RobotModel | None = None,
        grasp: Grasp | None = None,
    ) -> None:
        if model is not None and model.nv != robot.nv:
            raise InvalidParameterError(
                "model", model.nv, f"a plant model with {robot.nv} degrees of freedom"
            )
        self.robot = model or (robot if mismatch.is_nominal else robot.perturbed(mismatch))
        #: Torque bounds applied to every command [N·m], from the URDF's effort limits (inf on a
        #: joint that states none).
        self.torque_limit = robot.saturation_limit if torque_limits else None
        self.friction = friction
        self.disturbance = disturbance
        self.mismatch = mismatch
        #: The grasp with its mass and frame on this robot (``None`` without one).
        self.grasp = None if grasp is None else grasp.on(robot)
        #: The plant's model while it carries the grasp's payload (``None`` without a grasp).
        self.carrying = None if self.grasp is None else self.grasp.carrying(robot, self.robot)
        self._no_torque = np.zeros(robot.nv)
        if actuators.joints not in (None, robot.nv):
            raise InvalidParameterError(
                "actuators.noise", actuators.noise, f"one value, or one per joint ({robot.nv})"
            )
        self.actuators = actuators
        self._noise = np.broadcast_to(np.asarray(actuators.noise, dtype=float), (robot.nv,))
        self._noisy = bool(np.any(self._noise))  # asked once, not at every physics step
        self._rng = np.random.default_rng(actuators.seed)
        self._applied: Vector | None = None
        for name, value in (("friction", friction), ("disturbance", disturbance)):
            if value is not None and value.joints not in (None, robot.nv):
                raise InvalidParameterError(
                    name, value, f"one value for all joints, or one per joint ({robot.nv})"
                )
        self._prepare(robot, model)

    def _prepare(self, robot: RobotModel, model: RobotModel | None) -> None:  # noqa: B027 - optional hook
        """Set up the engine once the shared parts are in place (nothing for most engines)."""

    def model_at(self, t: float) -> RobotModel:
        """The plant's model at time ``t`` [s]: :attr:`carrying` while the grasp holds its payload."""
        if self.carrying is not None and self.grasp is not None and self.grasp.carried(t):
            return self.carrying
        return self.robot

    @property
    def nv(self) -> int:
        """Number of degrees of freedom."""
        return self.robot.nv

    def external_torque(self, t: float, dq: Vector) -> Vector:
        """Friction plus disturbance, the torques that oppose τ at time t [N·m]."""
        torque = self._no_torque if self.friction is None else self.friction.torque(dq)
        return torque if self.disturbance is None else torque + self.disturbance.value(t)

    def saturate(self, tau: Vector) -> Vector:
        """The torque the actuators can apply for a command τ [N·m]."""
        if self.torque_limit is None:
            return tau
        return np.clip(tau, -self.torque_limit, self.torque_limit)

    def reset_actuators(self) -> None:
        """Restart the actuators' lag and noise (at the start of a run)."""
        self._rng = np.random.default_rng(self.actuators.seed)
        self._applied = None

    def actuate(self, command: Vector, dt: float) -> Vector:
        """The torque applied over the next physics step of ``dt`` for a (held) command [N·m].

        The saturated command passes a first-order lag (starting at the first command) and
        gets the actuators' noise; the result is saturated again.
        """
        target = self.saturate(command)
        lag = self.actuators.lag
        if self._applied is None or lag == 0.0:
            self._applied = target
        else:
            self._applied = self._applied + (dt / (lag + dt)) * (target - self._applied)
        if not self._noisy:
            return self._applied
        return self.saturate(self._applied + self._rng.normal(0.0, 1.0, self.nv) * self._noise)

    @abstractmethod
    def acceleration(self, t: float, q: Vector, dq: Vector, tau: Vector) -> Vector:
        """Joint accelerations q̈ under the applied torque τ [rad/s^2]."""

    def native_step(self, t: float, q: Vector, dq: Vector, tau: Vector, dt: float) -> tuple[Vector, Vector]:
        """One step of ``dt`` seconds with the engine's own integrator (when it has one).

        Raises:
            InvalidParameterError: The engine has no integrator of its own.
        """
        raise InvalidParameterError(
            "integrator", "native", f"'euler' or 'rk4' for the {self.backend} plant (no engine of its own)"
        )

    def describe(self) -> str:
        """One-line description for reports."""
        parts = [self.mismatch.describe()]
        if self.grasp is not None:
            parts.append(f"grasp of a {self.grasp.describe(self.robot)}")
        parts.append("no friction" if self.friction is None else self.friction.describe())
        if self.torque_limit is not None and np.any(np.isfinite(self.torque_limit)):
            parts.append("torque saturation at the effort limits")
        if not self.actuators.is_ideal:
            parts.append(self.actuators.describe())
        parts.append("no disturbance" if self.disturbance is None else self.disturbance.describe())
        return ", ".join(parts)
