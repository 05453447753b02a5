"""What one closed-loop run is asked to do, validated once for either engine of the simulator."""

from __future__ import annotations

from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller
from afsmc.core.exceptions import InvalidParameterError, UnknownNameError
from afsmc.core.memory import check_run_fits
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint, positive_float, step_count, steps_per_period
from afsmc.model.digital_loop import DigitalLoop
from afsmc.simulation.plants.plant import Plant

Integrator = Literal["euler", "rk4", "native"]
OnDivergence = Literal["raise", "return"]
INTEGRATORS = ("euler", "rk4", "native")


class LoopSettings(NamedTuple):
    """A run's validated settings (see :func:`afsmc.simulate` for each).

    Attributes:
        duration: Simulated time [s].
        dt: Physics step [s].
        control_dt: Control period [s].
        hold: Physics steps per control period.
        steps: Physics steps; the run has ``steps + 1`` samples.
        integrator: ``"euler"``, ``"rk4"`` or ``"native"``.
        max_speed: Speed norm taken for divergence [rad/s].
        on_divergence: ``"raise"`` or ``"return"``.
        q0: Initial configuration (a copy) [rad, m].
        dq0: Initial velocities (a copy) [rad/s].
        digital_loop: The loop between plant and controller as given (``None``: ideal).
    """

    duration: float
    dt: float
    control_dt: float
    hold: int
    steps: int
    integrator: str
    max_speed: float
    on_divergence: str
    q0: Vector
    dq0: Vector
    digital_loop: DigitalLoop | None

    @property
    def sensed(self) -> DigitalLoop | None:
        """The digital loop when it is not ideal (a sensor then stands between plant and controller)."""
        loop = self.digital_loop
        return None if loop is None or loop.is_ideal else loop

    @property
    def times(self) -> Vector:
        """t_k = k·dt of every sample [s]."""
        return np.arange(self.steps + 1, dtype=float) * self.dt


def loop_settings(
    controller: Controller,
    plant: Plant,
    q0: ArrayLike,
    duration: float,
    dt: float = 1e-4,
    control_dt: float | None = None,
    dq0: ArrayLike | None = None,
    integrator: Integrator = "euler",
    max_speed: float = 1e3,
    on_divergence: OnDivergence = "raise",
    digital_loop: DigitalLoop | None = None,
) -> LoopSettings:
    """Validate what :func:`afsmc.simulate` is given (same arguments).

    Raises:
        InvalidParameterError: Bad step sizes, duration or initial state, a controller for
            another number of joints, an integrator the plant has not, or a digital loop on
            continuous joints.
        UnknownNameError: An unknown integrator or divergence policy.
    """
    n = plant.nv
    duration = positive_float("duration", duration)
    dt = positive_float("dt", dt)
    control_dt = dt if control_dt is None else positive_float("control_dt", control_dt)
    hold = steps_per_period(control_dt, dt)
    max_speed = positive_float("max_speed", max_speed)
    if integrator not in INTEGRATORS:
        raise UnknownNameError("integrator", integrator, INTEGRATORS)
    if on_divergence not in ("raise", "return"):
        raise UnknownNameError("on_divergence", on_divergence, ("raise", "return"))
    if controller.robot.nv != n:
        raise InvalidParameterError("controller", controller.robot.nv, f"a controller for {n} joints")
    q = plant.robot.check_configuration("q0", q0).copy()
    dq = np.zeros(n) if dq0 is None else per_joint("dq0", dq0, n, positive=False).copy()
    if integrator == "native" and not plant.has_native_step:
        raise InvalidParameterError(
            "integrator", integrator, f"'euler' or 'rk4' for the {plant.backend} plant (no engine of its own)"
        )
    if digital_loop is not None and not isinstance(digital_loop, DigitalLoop):
        raise InvalidParameterError("digital_loop", digital_loop, "a DigitalLoop or None")
    if digital_loop is not None and not digital_loop.is_ideal and plant.robot.nq != n:
        raise InvalidParameterError(
            "digital_loop", digital_loop, "used on a robot whose q are its joint angles (nq == nv)"
        )
    steps = step_count(duration, dt, minimum=1)  # at most MAX_STEPS, and within the memory free now
    check_run_fits(duration, steps, n)
    settings = (duration, dt, control_dt, hold, steps, integrator, max_speed, on_divergence, q, dq)
    return LoopSettings(*settings, digital_loop)
