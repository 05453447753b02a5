"""Closed-loop simulation: fixed-step integration with a sample-and-hold controller.

Two engines run the same loop: ``"reference"``, the numpy code below, and ``"fast"``
(:mod:`afsmc.simulation.fast`: compiled kernels around the same Pinocchio calls, bit for bit
the same numbers). ``"fast"`` is the default; what it does not cover runs on the reference
engine, and the result's ``info["engine_fallback"]`` says why.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller
from afsmc.core.exceptions import UnknownNameError
from afsmc.core.memory import small_pages
from afsmc.core.types import Vector
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import sample
from afsmc.simulation.loop_settings import INTEGRATORS, Integrator, LoopSettings, OnDivergence, loop_settings
from afsmc.simulation.outcome import TrackingCheck
from afsmc.simulation.plants.plant import Plant
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.sensor import Sensor
from afsmc.simulation.trace import Trace, check_divergence, finish
from afsmc.simulation.watch import EVERY, RunWatch

__all__ = ["ENGINES", "INTEGRATORS", "Engine", "Integrator", "OnDivergence", "simulate"]

Engine = Literal["fast", "reference"]
#: The simulator's engines: compiled kernels (with a fallback), or the numpy reference.
ENGINES = ("fast", "reference")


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
    engine: Engine = "fast",
    watch: RunWatch | None = None,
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
        engine: ``"fast"`` (compiled kernels; the reference engine, saying why in
            ``info["engine_fallback"]``, for what they do not cover) or ``"reference"``.
            Both give the same numbers; ``info["engine"]`` says which ran.
        watch: Filled in as the run goes (engine, fallback, simulated time reached), for a
            progress display in another thread.

    Raises:
        InvalidParameterError: Bad step sizes, duration or initial state.
        UnknownNameError: An unknown integrator, divergence policy or engine.
        SimulationDivergedError: The run diverged and ``on_divergence == "raise"``.
    """
    if engine not in ENGINES:
        raise UnknownNameError("engine", engine, ENGINES)
    settings = loop_settings(
        controller,
        plant,
        q0,
        duration,
        dt,
        control_dt,
        dq0,
        integrator,
        max_speed,
        on_divergence,
        digital_loop,
    )
    return simulate_settings(controller, plant, settings, check, info, engine, watch)


@small_pages()
def simulate_settings(
    controller: Controller,
    plant: Plant,
    settings: LoopSettings,
    check: TrackingCheck,
    info: dict[str, object] | None,
    engine: Engine,
    watch: RunWatch | None = None,
) -> SimulationResult:
    """:func:`simulate` once its arguments are validated into ``settings``, its arrays on small
    pages (:func:`~afsmc.core.memory.small_pages`)."""
    extra: dict[str, Any] = {"engine": "reference"}
    if engine == "fast":
        try:
            from afsmc.simulation.fast import simulate_fast, unavailable
        except ImportError as exc:  # numba is a dependency; a broken install falls back
            reason: str | None = f"the compiled kernels cannot be imported ({exc})"
        else:
            reason = unavailable(controller, plant, settings)
            if reason is None:
                if watch is not None:
                    watch.start(settings.steps * settings.dt, "fast", None)
                return simulate_fast(controller, plant, settings, check, dict(info or {}), watch)
        extra["engine_fallback"] = reason
    if watch is not None:
        watch.start(settings.steps * settings.dt, "reference", extra.get("engine_fallback"))
    return _reference(controller, plant, settings, check, {**extra, **(info or {})}, watch)


def _reference(
    controller: Controller,
    plant: Plant,
    settings: LoopSettings,
    check: TrackingCheck,
    info: dict[str, Any],
    watch: RunWatch | None = None,
) -> SimulationResult:
    """The numpy loop: the controller's and the plant's own methods at every step."""
    n = plant.nv
    dt, hold, steps, integrator = settings.dt, settings.hold, settings.steps, settings.integrator
    q, dq = settings.q0, settings.dq0
    advance = _configuration_step(plant.robot)
    loop = settings.sensed
    sensor = None if loop is None else Sensor(loop, controller.robot, settings.control_dt)
    if sensor is not None:
        sensor.reset(q, dq)
    t = settings.times
    qs = np.full((steps + 1, q.size), np.nan)
    dqs, ss, taus, gains, reaching = (np.full((steps + 1, n), np.nan) for _ in range(5))
    controller.reset()
    plant.reset_actuators()
    dynamic = not plant.actuators.is_ideal
    accel = plant.acceleration
    speed_squared = settings.max_speed * settings.max_speed
    status, last = "ok", steps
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
        if watch is not None and (not k % EVERY or k == steps):
            watch.reached(tk)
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
            status, last = "diverged", k
            break
    check_divergence(settings, status, last)
    keep = slice(0, last + 1)
    q_d, dq_d, _ = sample(controller.trajectory, t[keep])
    trace = Trace(t[keep], qs[keep], dqs[keep], q_d, dq_d, ss[keep], taus[keep], gains[keep], reaching[keep])
    return finish(controller, plant, settings, trace, status, check, info)


def _configuration_step(robot: RobotModel) -> Callable[[Vector, Vector], Vector]:
    """q ⊕ δ: plain addition when every joint is revolute or prismatic, else Pinocchio's integrate."""
    if robot.nq == robot.nv:
        return np.add
    return robot.integrate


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
