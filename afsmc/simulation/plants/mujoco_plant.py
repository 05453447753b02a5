"""The MuJoCo plant: the same URDF, friction, disturbance and payload, an independent engine.

:class:`MujocoPlant` is a :class:`~afsmc.simulation.plants.plant.Plant` whose accelerations come from MuJoCo
(``mj_forward``) instead of Pinocchio's ABA. Friction and disturbance are applied as
generalized forces (``qfrc_applied = τ − friction − τ_d``), the payload and mass scale as
changes of the MuJoCo bodies. The simulator steps it with its own integrator ("euler" or
"rk4", so that the two plants are compared at the same step) or with MuJoCo's
(``integrator="native"``: ``mj_step`` with MuJoCo's semi-implicit Euler).

The Pinocchio model of the plant (``plant.robot``) is kept for the configuration space
only: sizes, joint names and the configuration step of joints with nq != nv.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from afsmc.core.exceptions import InvalidParameterError, ModelLoadError
from afsmc.core.types import Vector
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel
from afsmc.simulation.plants.mujoco_model import import_mujoco, joint_angles, mujoco_model, urdf_joint_types
from afsmc.simulation.plants.plant import Plant


class MujocoPlant(Plant):
    """B(q)q̈ + C(q,q̇)q̇ + F_d q̇ + F_s(q̇) + τ_d(t) + g(q) = τ, solved for q̈ by MuJoCo.

    Takes the arguments of :class:`~afsmc.simulation.plants.plant.Plant`. MuJoCo compiles
    the URDF of ``model`` if given (and ``mismatch`` is not applied again), else the
    nominal robot's URDF with ``mismatch`` applied to the MuJoCo bodies.

    Raises:
        MissingDependencyError: mujoco is not installed (the message has the install hint).
        ModelLoadError: MuJoCo cannot compile the URDF, or its joints differ from the robot's.
        InvalidParameterError: A grasp (only the Pinocchio plant picks payloads up).
    """

    backend = "mujoco"
    has_native_step = True

    def _prepare(self, robot: RobotModel, model: RobotModel | None) -> None:
        if self.grasp is not None:
            raise InvalidParameterError(
                "grasp", self.grasp, "no grasp on the mujoco plant (the pinocchio one has it)"
            )
        self._mj = import_mujoco()
        source = model or robot
        self.mj_model = mujoco_model(source, ModelMismatch() if model is not None else self.mismatch)
        self.mj_data = self._mj.MjData(self.mj_model)
        self._qpos, self._dof, self._continuous = _joint_map(self.mj_model, source)
        self._flat = self.robot.nq == self.robot.nv

    # -- state in and out ------------------------------------------------------------

    def _load(self, q: Vector, dq: Vector) -> Any:
        """Write (q, q̇) into MuJoCo's data (converting Pinocchio's cos/sin joints)."""
        data = self.mj_data
        if self._flat:
            data.qpos[self._qpos] = q
        else:
            data.qpos[self._qpos] = joint_angles(q, self._continuous)
        data.qvel[self._dof] = dq
        return data

    def _unload_configuration(self, qpos: Vector) -> Vector:
        """Pinocchio's configuration vector for MuJoCo's qpos."""
        if self._flat:
            return np.array(qpos[self._qpos])
        angles = np.array(qpos[self._qpos])
        q = np.empty(self.robot.nq)
        cursor = 0
        for j, angle in enumerate(angles):
            if self._continuous[j]:
                q[cursor : cursor + 2] = (np.cos(angle), np.sin(angle))
                cursor += 2
            else:
                q[cursor] = angle
                cursor += 1
        return q

    # -- dynamics --------------------------------------------------------------------

    def acceleration(self, t: float, q: Vector, dq: Vector, tau: Vector) -> Vector:
        """Joint accelerations q̈ under the applied torque τ, from MuJoCo [rad/s^2]."""
        data = self._load(q, dq)
        data.time = t
        data.qfrc_applied[self._dof] = tau - self.external_torque(t, dq)
        self._mj.mj_forward(self.mj_model, data)
        return data.qacc[self._dof].copy()  # type: ignore[no-any-return]

    def native_step(self, t: float, q: Vector, dq: Vector, tau: Vector, dt: float) -> tuple[Vector, Vector]:
        """One ``mj_step`` of ``dt`` seconds (friction and disturbance held from time t)."""
        data = self._load(q, dq)
        data.time = t
        data.qfrc_applied[self._dof] = tau - self.external_torque(t, dq)
        self.mj_model.opt.timestep = dt
        self._mj.mj_step(self.mj_model, data)
        return self._unload_configuration(data.qpos), np.array(data.qvel[self._dof])

    def mass_matrix(self, q: Vector) -> Vector:
        """MuJoCo's joint-space inertia matrix B(q) (``mj_fullM``) [kg·m^2]."""
        data = self._load(q, np.zeros(self.robot.nv))
        self._mj.mj_forward(self.mj_model, data)
        full = np.zeros((self.mj_model.nv, self.mj_model.nv))
        try:  # mujoco >= 4: mj_fullM(m, d, dst)
            self._mj.mj_fullM(self.mj_model, data, full)
        except TypeError:  # mujoco 3: mj_fullM(m, dst, qM)
            self._mj.mj_fullM(self.mj_model, full, data.qM)
        return full[np.ix_(self._dof, self._dof)]

    def bias_forces(self, q: Vector, dq: Vector) -> Vector:
        """MuJoCo's C(q, q̇)q̇ + g(q) (``qfrc_bias``) [N·m]."""
        data = self._load(q, dq)
        self._mj.mj_forward(self.mj_model, data)
        return np.array(data.qfrc_bias[self._dof])

    def describe(self) -> str:
        """One-line description for reports."""
        return f"MuJoCo {self._mj.__version__}: {super().describe()}"


def _joint_map(model: Any, robot: RobotModel) -> tuple[Any, Any, list[bool]]:
    """MuJoCo qpos and dof indices of the robot's joints, in the robot's order, by name.

    Also returns, per joint, whether Pinocchio stores it as (cos, sin): a URDF
    ``continuous`` joint (nq = 2, nv = 1), which MuJoCo stores as one angle.
    """
    names = [model.joint(i).name for i in range(model.njnt)]
    if sorted(names) != sorted(robot.joint_names):
        raise ModelLoadError(
            robot.source, f"MuJoCo's joints {names} differ from Pinocchio's {robot.joint_names}"
        )
    ids = [names.index(name) for name in robot.joint_names]
    qpos = np.array([model.jnt_qposadr[i] for i in ids], dtype=np.intp)
    dof = np.array([model.jnt_dofadr[i] for i in ids], dtype=np.intp)
    kinds = urdf_joint_types(robot)
    continuous = [robot.nq != robot.nv and kinds.get(name) == "continuous" for name in robot.joint_names]
    return qpos, dof, continuous
