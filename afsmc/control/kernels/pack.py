"""What the compiled step reads of a controller: its kind, gains, fuzzy grids and motion, as numbers.

:func:`unsupported` says why a controller has no kernel (``None`` when it has one);
:func:`pack` writes one supported controller into row ``r`` of the kernel's arrays
(:mod:`afsmc.control.kernels.law` names the fields). A controller is supported when it is
exactly one of the seven classes of :data:`KINDS` (a subclass may change the law), its fuzzy
systems are the compiled grid and its robot has no continuous joints. Its trajectory is
computed in the kernel when it is one of the analytic motions of
:mod:`afsmc.model.trajectories` (cosine, pick-and-place, quintic), possibly around home and
scaled; any other is ``GIVEN``: evaluated by the caller, as the reference controller does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.control.controllers import (
    AdaptiveFuzzySlidingModeControl,
    BoundaryLayerSlidingModeControl,
    ComputedTorque,
    Controller,
    FuzzySlidingModeControl,
    ObserverSlidingModeControl,
    SlidingModeControl,
    SuperTwistingControl,
)
from afsmc.control.kernels import law
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.fuzzy import FuzzySystem
from afsmc.model.fitted_motion import AroundHome, ScaledOffsets
from afsmc.model.trajectories import CosineTrajectory, QuinticTrajectory, TanhPickPlace, Trajectory

#: The controller classes the kernel runs, by kind.
KINDS: dict[type[Controller], int] = {
    ComputedTorque: law.CTC,
    SlidingModeControl: law.SMC,
    BoundaryLayerSlidingModeControl: law.SMC_BL,
    FuzzySlidingModeControl: law.FSMC,
    AdaptiveFuzzySlidingModeControl: law.AFSMC,
    SuperTwistingControl: law.STA,
    ObserverSlidingModeControl: law.DOB,
}


@dataclass(frozen=True)
class Motion:
    """A trajectory as numbers: q_d = home + factor · (offset + amplitude · m(t)), or given.

    Attributes:
        kind: :data:`~afsmc.control.kernels.law.COSINE`, ``TANH``, ``QUINTIC`` or ``GIVEN``
            (not analytic: the caller evaluates it, and the other fields are unused).
        home: Home configuration, ``None`` when the motion is not around home [rad].
        factor: Factor on each joint's offsets [-] (1 when not scaled).
        amplitude: Amplitude [rad] (goal − start for the quintic).
        offset: Offset [rad] (the start for the quintic).
        scalars: (ω [rad/s], k [-]), the cosine's k unused; (duration, t0) [s] of the quintic.
    """

    kind: int
    home: Vector | None
    factor: Vector
    amplitude: Vector
    offset: Vector
    scalars: tuple[float, float]


def motion(trajectory: Trajectory, n: int) -> Motion:
    """The trajectory as a :class:`Motion`: analytic when the kernel knows it, else ``GIVEN``."""
    home, factor, inner = None, np.ones(n), trajectory
    if type(inner) is AroundHome and inner.robot.nq == inner.robot.nv:
        home, inner = inner.home, inner.offsets
    if type(inner) is ScaledOffsets:
        factor, inner = inner.factor, inner.offsets
    if type(inner) is CosineTrajectory:
        return Motion(law.COSINE, home, factor, inner.amplitude, inner.offset, (inner.omega, 0.0))
    if type(inner) is TanhPickPlace:
        shape = (inner.amplitude, inner.offset, (inner.omega, inner.sharpness))
        return Motion(law.TANH, home, factor, *shape)
    if type(inner) is QuinticTrajectory and inner.start.size == n:
        shape = (inner.goal - inner.start, inner.start, (inner.duration, inner.t0))
        return Motion(law.QUINTIC, home, factor, *shape)
    return Motion(law.GIVEN, None, np.ones(n), np.zeros(n), np.zeros(n), (0.0, 0.0))


def _systems(controller: Controller) -> tuple[object, ...]:
    """The fuzzy systems the controller evaluates: reaching law first, then supervisor."""
    if isinstance(controller, AdaptiveFuzzySlidingModeControl):
        return controller.reaching_law.system, controller.supervisor.system
    if isinstance(controller, FuzzySlidingModeControl):
        return (controller.reaching_law.system,)
    return ()


def unsupported(controller: Controller) -> str | None:
    """Why the compiled step cannot run ``controller``, or ``None`` when it can."""
    name = type(controller).__name__
    if type(controller) not in KINDS:
        return f"controller {controller.name!r} ({name}), which has no kernel"
    if controller.robot.nq != controller.robot.nv:
        return f"controller {controller.name!r} on continuous joints (nq > nv)"
    for system in _systems(controller):
        if type(system) is not FuzzySystem:
            kind = type(system).__name__
            return f"controller {controller.name!r} with a {kind} (kernels run FuzzySystem grids)"
    return None


def cell_count(controller: Controller) -> int:
    """Largest number of grid cells among the controller's fuzzy systems (1 without any)."""
    grids = [system for system in _systems(controller) if isinstance(system, FuzzySystem)]
    return max((grid.compiled[1].shape[0] for grid in grids), default=1)


def pack(controller: Controller, r: int, joint: Vector, run: Vector, cells: Vector) -> None:
    """Write a supported controller's parameters into row ``r`` of the kernel's arrays."""
    reason = unsupported(controller)
    if reason is not None:
        raise InvalidParameterError("controller", controller.name, f"one with a kernel, not {reason}")
    found = motion(controller.trajectory, controller.robot.nv)
    gains = controller.gains
    joint[r, law.KP], joint[r, law.KI], joint[r, law.KD] = gains.kp, gains.ki, gains.kd
    joint[r, law.FACTOR], joint[r, law.AMPLITUDE] = found.factor, found.amplitude
    joint[r, law.OFFSET] = found.offset
    if found.home is not None:
        joint[r, law.HOME] = found.home
    run[r, law.KIND] = KINDS[type(controller)]
    run[r, law.TRAJECTORY] = found.kind
    run[r, law.HOMED] = found.home is not None
    run[r, law.MOTION_A], run[r, law.MOTION_B] = found.scalars
    run[r, law.RATE_FILTER] = controller.surface.rate_filter_time
    if isinstance(controller, ComputedTorque):
        joint[r, law.GAIN] = controller.feedback
    if isinstance(controller, SlidingModeControl | BoundaryLayerSlidingModeControl):
        joint[r, law.GAIN] = controller.k_r
    if isinstance(controller, BoundaryLayerSlidingModeControl | ObserverSlidingModeControl):
        joint[r, law.INV_LAYER] = 1.0 / controller.boundary_layer
    if isinstance(controller, ObserverSlidingModeControl):
        joint[r, law.GAIN] = controller.k_r
        joint[r, law.BANDWIDTH] = controller.observer_bandwidth
        joint[r, law.INJECTION] = controller.observer_bandwidth / controller.coefficient
    if isinstance(controller, SuperTwistingControl):
        joint[r, law.GAIN] = controller.root_gain
        joint[r, law.INTEGRAL_GAIN] = controller.integral_gain
    if isinstance(controller, FuzzySlidingModeControl):
        joint[r, law.GAIN] = controller.k_f
    if isinstance(controller, FuzzySlidingModeControl | AdaptiveFuzzySlidingModeControl):
        joint[r, law.INV_S] = 1.0 / controller.reaching_law.surface_scale
        joint[r, law.INV_RATE] = 1.0 / controller.reaching_law.rate_scale
    if isinstance(controller, AdaptiveFuzzySlidingModeControl):
        supervisor = controller.supervisor
        joint[r, law.INV_E] = 1.0 / supervisor.error_scale
        joint[r, law.INV_DE] = 1.0 / supervisor.error_rate_scale
        if supervisor.chattering_scale is not None:
            joint[r, law.INV_C] = 1.0 / supervisor.chattering_scale
            run[r, law.CHATTER_FILTER] = supervisor.chattering_filter_time
        joint[r, law.LOW] = supervisor.gain_low
        joint[r, law.SPAN] = supervisor.gain_high - supervisor.gain_low
        run[r, law.GAIN_FILTER] = supervisor.filter_time
    bases = {law.REACHING: law.REACHING_GRID, law.SUPERVISOR: law.SUPERVISOR_GRID}
    for index, system in enumerate(_systems(controller)):
        if isinstance(system, FuzzySystem):  # always, once unsupported() is None
            grid, corners = system.compiled
            run[r, bases[index] : bases[index] + 6] = grid
            cells[r, index, : corners.shape[0]] = corners
