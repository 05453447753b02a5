"""The numbers the fast loop reads of each run: plant, actuators, sensor, initial state, noise draws.

The noise is drawn before the loop from the same seeded generators, in the order the
reference engine draws it (one ``normal`` per actuation for the actuators; per control
sample, positions then velocities for the sensor), so that it is the same numbers.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from afsmc.control.controllers.controller import Controller
from afsmc.core.types import Vector
from afsmc.simulation.fast import step
from afsmc.simulation.loop_settings import LoopSettings
from afsmc.simulation.plants.plant import Plant
from afsmc.simulation.sensor import Sensor


@dataclass(frozen=True)
class LoopArrays:
    """The arrays of :mod:`afsmc.simulation.fast.step` for a batch of runs (fields named there).

    Attributes:
        joint: Per-joint parameters and state (the true state too), [run, field, joint].
        run: Per-run settings and state, [run, field].
        series: Noise draws, then the delay queue, [run, row, joint].
        log: Recorded signals, [field, run, step, joint].
    """

    joint: Vector
    run: Vector
    series: Vector
    log: Vector


def loop_arrays(
    controllers: Sequence[Controller], plants: Sequence[Plant], settings: Sequence[LoopSettings]
) -> LoopArrays:
    """The arrays of runs that share the loop's step, period and length (settings[0]'s)."""
    n, runs, steps = plants[0].nv, len(plants), settings[0].steps
    controls = steps // settings[0].hold + 1
    rows = [_rows(plant, s, controls) for plant, s in zip(plants, settings, strict=True)]
    series = np.zeros((runs, max(sum(r) for r in rows), n))
    joint = np.zeros((runs, step.JOINT_FIELDS, n))
    run = np.zeros((runs, step.RUN_FIELDS))
    for r, (controller, plant, s) in enumerate(zip(controllers, plants, settings, strict=True)):
        actuator_rows, sensor_rows, _ = rows[r]
        run[r, step.SENSOR_ROWS], run[r, step.QUEUE_ROWS] = actuator_rows, actuator_rows + sensor_rows
        run[r, step.DT], run[r, step.HOLD], run[r, step.STEPS] = s.dt, s.hold, s.steps
        run[r, step.SPEED_SQUARED] = s.max_speed * s.max_speed
        joint[r, step.Q], joint[r, step.DQ] = s.q0, s.dq0
        _plant(plant, r, joint, run, series)
        _sensor(controller, s, r, joint, run, series, controls)
    return LoopArrays(joint, run, series, np.empty((step.LOG_FIELDS, runs, steps + 1, n)))


def _rows(plant: Plant, settings: LoopSettings, controls: int) -> tuple[int, int, int]:
    """Rows of ``series`` for the actuator draws, the sensor draws and the delay queue."""
    actuator = settings.steps + 1 if np.any(plant.actuators.noise) else 0
    loop = settings.sensed
    if loop is None:
        return actuator, 0, 0
    return actuator, controls * _channels(settings), loop.delay + 1


def _channels(settings: LoopSettings) -> int:
    """How many vectors the sensor draws at each sample (positions, then velocities, when noisy)."""
    loop = settings.sensed
    if loop is None:
        return 0
    return int(loop.noise_q > 0.0) + int(loop.velocity == "measured" and loop.noise_dq > 0.0)


def _plant(plant: Plant, r: int, joint: Vector, run: Vector, series: Vector) -> None:
    """Friction, disturbance, saturation and actuators of run r, and the actuators' draws."""
    if plant.friction is not None:
        run[r, step.FRICTION] = 1.0
        joint[r, step.VISCOUS], joint[r, step.COULOMB] = plant.friction.coefficients
    if plant.disturbance is not None:
        run[r, step.DISTURBANCE], run[r, step.DISTURBANCE_DELAY] = 1.0, plant.disturbance.delay
        joint[r, step.WEIGHT] = plant.disturbance.weight
    if plant.torque_limit is not None:
        run[r, step.LIMITED] = 1.0
        joint[r, step.LIMIT] = plant.torque_limit
    actuators = plant.actuators
    run[r, step.LAG], run[r, step.DYNAMIC] = actuators.lag, not actuators.is_ideal
    noise = np.broadcast_to(np.asarray(actuators.noise, dtype=float), (plant.nv,))
    if np.any(noise):
        run[r, step.ACTUATOR_NOISE] = 1.0
        joint[r, step.NOISE] = noise
        draws = int(run[r, step.STEPS]) + 1
        series[r, :draws] = np.random.default_rng(actuators.seed).standard_normal((draws, plant.nv))


def _sensor(
    controller: Controller,
    settings: LoopSettings,
    r: int,
    joint: Vector,
    run: Vector,
    series: Vector,
    controls: int,
) -> None:
    """The digital loop of run r (none when ideal), its initial estimates and its draws."""
    loop = settings.sensed
    if loop is None:
        return
    sensor = Sensor(loop, controller.robot, settings.control_dt)
    run[r, step.SENSOR], run[r, step.PERIOD] = 1.0, settings.control_dt
    run[r, step.NOISE_Q], run[r, step.NOISE_DQ] = loop.noise_q, loop.noise_dq
    run[r, step.QUANTIZATION], run[r, step.DELAY] = loop.quantization, loop.delay
    run[r, step.DIFFERENCE] = loop.velocity == "difference"
    run[r, step.OBSERVER] = loop.velocity == "observer"
    joint[r, step.ALPHA] = sensor.alpha
    joint[r, step.PREVIOUS] = sensor.encoder(np.asarray(settings.q0, dtype=float))
    joint[r, step.VELOCITY] = settings.dq0
    joint[r, step.GAIN_Q : step.GAIN_RATE + 1] = sensor.gain
    joint[r, step.EST_Q], joint[r, step.EST_V] = settings.q0, settings.dq0  # as Sensor.reset
    channels = _channels(settings)
    run[r, step.CHANNELS] = channels
    if channels:
        draws = np.random.default_rng(loop.seed).standard_normal((controls, channels, controller.robot.nv))
        start = int(run[r, step.SENSOR_ROWS])
        series[r, start : start + controls * channels] = draws.reshape(controls * channels, -1)
