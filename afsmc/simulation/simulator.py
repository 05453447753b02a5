"""Closed-loop simulation: fixed-step integration with a sample-and-hold controller."""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller
from afsmc.core.exceptions import InvalidParameterError, SimulationDivergedError, UnknownNameError
from afsmc.core.files import finite_json
from afsmc.core.types import Vector
from afsmc.core.validation import per_joint, positive_float, step_count, steps_per_period
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import sample
from afsmc.simulation.outcome import TrackingCheck, assess
from afsmc.simulation.plants.plant import Plant
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.sensor import Sensor

Integrator = Literal["euler", "rk4", "native"]
OnDivergence = Literal["raise", "return"]
INTEGRATORS = ("euler", "rk4", "native")


def simulate(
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
    info: dict[str, object] | None = None,
    digital_loop: DigitalLoop | None = None,
    check: TrackingCheck = TrackingCheck(),
) -> SimulationResult:
    """Run the controller against the plant from (q0, q̇0) for ``duration`` seconds.

    The plant advances with step ``dt``; the controller is called every ``control_dt``
    (a whole multiple of ``dt``) and its torque is held in between (zero-order hold).

    Args:
        controller: Any :class:`Controller`; it is reset first.
        plant: The simulated plant.
        q0: Initial configuration (size nq) [rad, m].
        duration: Simulated time [s].
        dt: Physics step [s].
        control_dt: Control period [s]; ``None`` means every physics step.
        dq0: Initial joint velocities [rad/s]; zero by default.
        integrator: ``"euler"`` (semi-implicit: velocity first, then position with the new
            velocity), ``"rk4"`` (classical Runge-Kutta with the torque held over the step) or
            ``"native"`` (the plant's own engine, e.g. MuJoCo's ``mj_step``).
        max_speed: A joint-speed vector whose norm exceeds this [rad/s], or a non-finite
            state, is divergence.
        on_divergence: ``"raise"`` raises :class:`SimulationDivergedError`; ``"return"``
            returns the result up to the failure with ``status="diverged"``.
        info: Extra metadata stored in the result.
        digital_loop: Measurement noise, encoder quantization, computation delay and
            velocity estimation between plant and controller; ``None`` is the ideal loop
            (exact state, torque applied at once). The result records the true state.
        check: What an ``ok`` run must also satisfy (tracking, joint and torque limits);
            a run that reaches its final time without it ends with another status.

    Raises:
        InvalidParameterError: Bad step sizes, duration or initial state.
        SimulationDivergedError: The run diverged and ``on_divergence == "raise"``.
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
    advance = _configuration_step(plant.robot)
    if integrator == "native" and not plant.has_native_step:
        raise InvalidParameterError(
            "integrator", integrator, f"'euler' or 'rk4' for the {plant.backend} plant (no engine of its own)"
        )
    if digital_loop is not None and not isinstance(digital_loop, DigitalLoop):
        raise InvalidParameterError("digital_loop", digital_loop, "a DigitalLoop or None")
    sensor = (
        None
        if digital_loop is None or digital_loop.is_ideal
        else Sensor(digital_loop, controller.robot, control_dt)
    )
    if sensor is not None:
        if plant.robot.nq != n:
            raise InvalidParameterError(
                "digital_loop", digital_loop, "used on a robot whose q are its joint angles (nq == nv)"
            )
        sensor.reset(q, dq)

    steps = step_count(duration, dt, minimum=1)  # at most MAX_STEPS: the log must fit in memory
    t: Vector = np.arange(steps + 1, dtype=float) * dt
    qs = np.full((steps + 1, q.size), np.nan)
    dqs, ss, taus, gains, reaching = (np.full((steps + 1, n), np.nan) for _ in range(5))
    controller.reset()
    plant.reset_actuators()
    dynamic = not plant.actuators.is_ideal
    accel = plant.acceleration
    speed_squared = max_speed * max_speed
    status, message, last = "ok", "", steps
    for k in range(steps + 1):
        tk = float(t[k])
        if k % hold == 0:
            if sensor is None:
                command, s, gain, u_r = controller.step(tk, q, dq)
            else:
                measured = sensor.measure(q, dq)  # the observer's is the state `lead` s ahead
                command, s, gain, u_r = controller.step(tk + sensor.lead, *measured)
                command = sensor.output(plant.saturate(command))
            tau = plant.actuate(command, dt)
        elif dynamic:
            tau = plant.actuate(command, dt)
        qs[k], dqs[k], ss[k], taus[k], gains[k], reaching[k] = q, dq, s, tau, gain, u_r
        if k == steps:
            break
        if integrator == "euler":
            dq = dq + dt * accel(tk, q, dq, tau)
            q = advance(q, dt * dq)
        elif integrator == "rk4":
            q, dq = _rk4_step(plant, advance, tk, q, dq, tau, dt)
        else:
            q, dq = plant.native_step(tk, q, dq, tau, dt)
        if not dq @ dq <= speed_squared:  # also catches NaN
            status = "diverged"
            message = f"joint speed norm beyond {max_speed:g} rad/s or non-finite state"
            last = k
            break
    if status != "ok" and on_divergence == "raise":
        raise SimulationDivergedError(float(t[last + 1]), message)
    keep = slice(0, last + 1)
    q_d, dq_d, _ = sample(controller.trajectory, t[keep])
    e = _tracking_error(plant.robot, qs[keep], q_d)
    if status == "ok":
        outcome = assess(plant.robot, t[keep], qs[keep], e, taus[keep], plant.torque_limit, check)
        status, message = outcome.status, outcome.message
        verdict = finite_json(
            {"saturation_share": outcome.saturation_share, "peak_torque_ratio": outcome.peak_torque_ratio}
        )
    else:
        verdict = {}
    return SimulationResult(
        t=t[keep],
        q=qs[keep],
        dq=dqs[keep],
        q_d=q_d,
        dq_d=dq_d,
        e=e,
        s=ss[keep],
        tau=taus[keep],
        gain=gains[keep],
        u_r=reaching[keep],
        info={
            "controller": controller.name,
            "dt": dt,
            "control_dt": control_dt,
            "integrator": integrator,
            "duration": duration,
            "robot": controller.robot.source,
            "plant": plant.describe(),
            "plant_backend": plant.backend,
            "digital_loop": "ideal" if digital_loop is None else digital_loop.describe(),
            **verdict,
            **(info or {}),
        },
        status=status,
        message=message,
    )


def _configuration_step(robot: RobotModel) -> Callable[[Vector, Vector], Vector]:
    """q ⊕ δ: plain addition when every joint is revolute or prismatic, else Pinocchio's integrate."""
    if robot.nq == robot.nv:
        return np.add
    return robot.integrate


def _tracking_error(robot: RobotModel, q: Vector, q_d: Vector) -> Vector:
    """e = q_d ⊖ q per step: the difference, or Pinocchio's for continuous joints."""
    if robot.nq == robot.nv:
        return q_d - q
    return np.array([robot.difference(a, b) for a, b in zip(q, q_d, strict=True)])


def _rk4_step(
    plant: Plant,
    advance: Callable[[Vector, Vector], Vector],
    t: float,
    q: Vector,
    dq: Vector,
    tau: Vector,
    h: float,
) -> tuple[Vector, Vector]:
    """One classical Runge-Kutta step of (q, q̇) with τ held constant (q moved by ``advance``)."""
    a1 = plant.acceleration(t, q, dq, tau)
    v2 = dq + 0.5 * h * a1
    a2 = plant.acceleration(t + 0.5 * h, advance(q, 0.5 * h * dq), v2, tau)
    v3 = dq + 0.5 * h * a2
    a3 = plant.acceleration(t + 0.5 * h, advance(q, 0.5 * h * v2), v3, tau)
    v4 = dq + h * a3
    a4 = plant.acceleration(t + h, advance(q, h * v3), v4, tau)
    q_next = advance(q, (h / 6.0) * (dq + 2.0 * v2 + 2.0 * v3 + v4))
    dq_next = dq + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    return q_next, dq_next
