"""The compiled control step of several controllers that share a number of joints, run by run.

A :class:`ControlKernel` holds, for each run, the numbers :mod:`~afsmc.control.kernels.law`
reads (parameters and state) and the signals it exchanges with its caller. A control
update is :meth:`ControlKernel.desire` (the trajectories that are not analytic, evaluated
in Python), :func:`~afsmc.control.kernels.law.prepare`, the RNEA at a_ref, then
:func:`~afsmc.control.kernels.law.react`; :meth:`ControlKernel.update` does them for one
run, as the fast simulation loop does for many.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from afsmc.control.controllers import Controller, ControlOutput
from afsmc.control.kernels import law
from afsmc.control.kernels.pack import cell_count, pack, unsupported
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.model.loop_dynamics import bound_inverse_dynamics, torque_buffer
from afsmc.model.trajectories import sample


class ControlKernel:
    """Parameters, state and signals of the compiled step for a batch of controllers.

    The kernel copies what it needs from the controllers; stepping it leaves them as
    they are. Its state starts as after :meth:`Controller.reset`.

    Args:
        controllers: One per run, all with a kernel (:func:`unsupported` is ``None``) and
            the same number of degrees of freedom.

    Attributes:
        joint: Per-joint parameters and state, [run, field, joint].
        run: Per-run parameters and state, [run, field].
        cells: Corner outputs of each run's fuzzy grids, [run, system, cell, corner].
        signals: What the caller and the kernel exchange, [signal, run, joint]
            (:data:`~afsmc.control.kernels.law.SIGNALS`).

    Raises:
        InvalidParameterError: A controller without a kernel (the reason is given), no
            controllers, or controllers for different numbers of joints.
    """

    def __init__(self, controllers: Sequence[Controller]) -> None:
        if not controllers:
            raise InvalidParameterError("controllers", controllers, "at least one controller")
        for controller in controllers:
            reason = unsupported(controller)
            if reason is not None:
                raise InvalidParameterError(
                    "controllers", controller.name, f"controllers with a kernel ({reason})"
                )
        n = controllers[0].robot.nv
        if any(c.robot.nv != n for c in controllers):
            raise InvalidParameterError(
                "controllers", [c.robot.nv for c in controllers], "controllers for the same number of joints"
            )
        runs = len(controllers)
        self.controllers = tuple(controllers)
        self.joint = np.zeros((runs, law.JOINT_FIELDS, n))
        self.run = np.zeros((runs, law.RUN_FIELDS))
        self.cells = np.zeros((runs, 2, max(cell_count(c) for c in controllers), 4))
        self.signals = np.zeros((len(law.SIGNALS), runs, n))
        for r, controller in enumerate(controllers):
            pack(controller, r, self.joint, self.run, self.cells)
        #: The runs whose trajectory the kernel does not compute, with that trajectory.
        self.given = [
            (r, c.trajectory) for r, c in enumerate(controllers) if self.run[r, law.TRAJECTORY] == law.GIVEN
        ]
        self.reset()
        robot, x = controllers[0].robot, self.signals
        #: u_eq of the first run, and the RNEA call that fills it from its (q, q̇, a_ref) signals.
        self.u_eq = torque_buffer(robot).reshape(1, n)
        self.inverse_dynamics = bound_inverse_dynamics(robot, x[law.X_Q, 0], x[law.X_DQ, 0], x[law.X_AREF, 0])

    @property
    def runs(self) -> int:
        """Number of runs."""
        return int(self.run.shape[0])

    def reset(self) -> None:
        """Back to the state of freshly reset controllers, every run active."""
        self.joint[:, law.INTEGRAL :] = 0.0
        self.run[:, law.ACTIVE :] = 0.0
        self.run[:, law.ACTIVE] = 1.0

    def stop(self, r: int) -> None:
        """Leave run ``r`` out of the following updates (its state no longer matters)."""
        self.run[r, law.ACTIVE] = 0.0

    def reference(self, r: int, dt: float, steps: int) -> tuple[Vector, Vector]:
        """q_d and q̇_d of run ``r`` at t = 0, dt, ..., (steps − 1)·dt, arrays [step, joint]."""
        n = self.joint.shape[2]
        q_d, dq_d = np.empty((steps, n)), np.empty((steps, n))
        self.sample_reference(r, dt, q_d, dq_d)
        return q_d, dq_d

    def sample_reference(self, r: int, dt: float, q_d: Vector, dq_d: Vector) -> None:
        """Fill q_d and q̇_d [step, joint] of run ``r`` at t = k·dt, as ``trajectories.sample`` gives them."""
        if self.run[r, law.TRAJECTORY] != law.GIVEN:
            law.sample_reference(self.joint, self.run, r, dt, q_d, dq_d)
            return
        times = np.arange(q_d.shape[0], dtype=float) * dt
        q_d[:], dq_d[:], _ = sample(self.controllers[r].trajectory, times)

    def desire(self, t: float) -> None:
        """(q_d, q̇_d, q̈_d) at time ``t`` [s] into the signals of the runs whose trajectory is given."""
        x = self.signals
        for r, trajectory in self.given:
            x[law.X_QD, r], x[law.X_DQD, r], x[law.X_DDQD, r] = trajectory(t)

    def update(self, t: float) -> None:
        """One control update of a one-run kernel at time ``t`` [s] from the (q, q̇) in ``signals``."""
        self.desire(t)
        law.prepare(t, self.joint, self.run, self.signals)
        self.inverse_dynamics()
        law.react(t, self.joint, self.run, self.cells, self.u_eq, self.signals)

    def step(self, t: float, q: Vector, dq: Vector) -> ControlOutput:
        """What :meth:`Controller.step` returns, computed by the kernel (one-run kernels only).

        Args:
            t: Time [s].
            q: Measured positions [rad].
            dq: Measured velocities [rad/s].
        """
        if self.runs != 1:
            raise InvalidParameterError("kernel", self.runs, "a kernel of one run for step()")
        signals = self.signals
        signals[law.X_Q, 0], signals[law.X_DQ, 0] = q, dq
        self.update(t)
        tau, s, gain, u_r = (signals[k, 0].copy() for k in (law.X_COMMAND, law.X_S, law.X_GAIN, law.X_UR))
        return ControlOutput(tau, s, gain, u_r)
