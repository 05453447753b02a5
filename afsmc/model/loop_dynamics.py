"""Dynamics for compiled loops: Pinocchio's calls bound to arrays, and the RNEA of a batch of states.

A loop that updates its arrays in place calls :func:`bound_inverse_dynamics` and
:func:`bound_forward_dynamics` with no arguments and reads the results where Pinocchio
leaves them (:func:`torque_buffer`, :func:`acceleration_buffer`).

Lockstep batches (:func:`afsmc.simulation.fast.simulate_lockstep`) advance many runs on
the same nominal model; their equivalent controls are one call here instead of one
``pin.rnea`` per run. Pinocchio's batched RNEA gives the same bits as ``pin.rnea``
(``tests/test_robot.py`` checks it). Its batched ABA does not: ``abaInParallel`` works in
the WORLD convention and ``pin.aba`` (the plant's call) in the LOCAL one, which differ in
the last bits, so plants keep one ``forward_dynamics`` call per run (docs/performance.md).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial

import pinocchio as pin

from afsmc.core.types import Vector
from afsmc.model.robot import RobotModel


def torque_buffer(robot: RobotModel) -> Vector:
    """Where ``robot.inverse_dynamics`` leaves its torques: a view that each call updates [N·m]."""
    return robot.data.tau


def acceleration_buffer(robot: RobotModel) -> Vector:
    """Where ``robot.forward_dynamics`` leaves its accelerations: a view that each call updates."""
    return robot.data.ddq


def bound_inverse_dynamics(robot: RobotModel, q: Vector, v: Vector, a: Vector) -> Callable[[], Vector]:
    """A call that computes ``robot.inverse_dynamics`` at the current values of q, v and a."""
    return partial(pin.rnea, robot.model, robot.data, q, v, a)


def bound_forward_dynamics(robot: RobotModel, q: Vector, v: Vector, tau: Vector) -> Callable[[], Vector]:
    """A call that computes ``robot.forward_dynamics`` at the current values of q, v and τ."""
    return partial(pin.aba, robot.model, robot.data, q, v, tau)


class BatchInverseDynamics:
    """RNEA of a batch of states on one model, through a :class:`pinocchio.ModelPool`.

    Args:
        robot: The model (copied into the pool: later changes to it are not seen).
    """

    def __init__(self, robot: RobotModel) -> None:
        self.robot = robot
        self._pool = pin.ModelPool(robot.model, 1) if hasattr(pin, "rneaInParallel") else None

    def __call__(self, q: Vector, v: Vector, a: Vector, tau: Vector) -> None:
        """``tau[r] = B(q[r]) a[r] + C(q[r], v[r]) v[r] + g(q[r])``, C-ordered arrays [run, joint] [N·m]."""
        if self._pool is not None:
            pin.rneaInParallel(1, self._pool, q.T, v.T, a.T, tau.T)
            return
        model, data = self.robot.model, self.robot.data
        for r in range(q.shape[0]):
            tau[r] = pin.rnea(model, data, q[r], v[r], a[r])
