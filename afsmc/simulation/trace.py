"""What a loop records of a run, and how either engine turns it into a :class:`SimulationResult`."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from afsmc.control.controllers.controller import Controller
from afsmc.core.exceptions import SimulationDivergedError
from afsmc.core.files import finite_json
from afsmc.core.types import Vector
from afsmc.model.robot import RobotModel
from afsmc.simulation.loop_settings import LoopSettings
from afsmc.simulation.outcome import TrackingCheck, assess
from afsmc.simulation.plants.plant import Plant
from afsmc.simulation.result import SimulationResult


class Trace(NamedTuple):
    """The signals of a run up to its last step kept, each [step, joint] (see :class:`SimulationResult`)."""

    t: Vector
    q: Vector
    dq: Vector
    q_d: Vector
    dq_d: Vector
    s: Vector
    tau: Vector
    gain: Vector
    u_r: Vector


def divergence_message(settings: LoopSettings) -> str:
    """Why a run stopped early."""
    return f"joint speed norm beyond {settings.max_speed:g} rad/s or non-finite state"


def check_divergence(settings: LoopSettings, status: str, last: int) -> None:
    """Raise :class:`SimulationDivergedError` for a diverged run when the policy is to raise."""
    if status != "ok" and settings.on_divergence == "raise":
        raise SimulationDivergedError((last + 1) * settings.dt, divergence_message(settings))


def finish(
    controller: Controller,
    plant: Plant,
    settings: LoopSettings,
    trace: Trace,
    status: str,
    check: TrackingCheck,
    info: dict[str, Any],
) -> SimulationResult:
    """The result of a run: its outcome when it reached the end, its metadata, its signals.

    Args:
        controller: The controller that ran.
        plant: The plant it ran against.
        settings: The run's settings.
        trace: What the loop recorded.
        status: ``"ok"`` when the run reached its final time, ``"diverged"`` otherwise.
        check: What an ``ok`` run must also satisfy.
        info: Metadata added after the simulator's own (the engine's, then the caller's).
    """
    e = _tracking_error(plant.robot, trace.q, trace.q_d)
    message = "" if status == "ok" else divergence_message(settings)
    verdict: dict[str, Any] = {}
    if status == "ok":
        outcome = assess(plant.robot, trace.t, trace.q, e, trace.tau, plant.torque_limit, check)
        status, message = outcome.status, outcome.message
        verdict = finite_json(
            {"saturation_share": outcome.saturation_share, "peak_torque_ratio": outcome.peak_torque_ratio}
        )
    loop = settings.digital_loop
    return SimulationResult(
        **trace._asdict(),
        e=e,
        info={
            "controller": controller.name,
            "dt": settings.dt,
            "control_dt": settings.control_dt,
            "integrator": settings.integrator,
            "duration": settings.duration,
            "robot": controller.robot.source,
            "plant": plant.describe(),
            "plant_backend": plant.backend,
            "digital_loop": "ideal" if loop is None else loop.describe(),
            **verdict,
            **({} if plant.grasp is None else {"grasp": plant.grasp.record(plant.robot)}),
            **info,
        },
        status=status,
        message=message,
    )


def _tracking_error(robot: RobotModel, q: Vector, q_d: Vector) -> Vector:
    """e = q_d ⊖ q per step: the difference, or Pinocchio's for continuous joints."""
    if robot.nq == robot.nv:
        return q_d - q
    return np.array([robot.difference(a, b) for a, b in zip(q, q_d, strict=True)])
