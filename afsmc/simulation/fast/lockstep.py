"""Many runs at once: those that share a nominal model advance in lockstep on the fast loop.

:func:`simulate_lockstep` is what campaigns and tuning call with the runs of one task (runs
whose observers predict different numbers of samples ahead go in different batches). Runs
the fast loop does not cover run one by one on the reference engine, each result saying
why in ``info["engine_fallback"]``; the results come back in the order of the runs.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

from numpy.typing import ArrayLike

from afsmc.control.controllers.controller import Controller
from afsmc.core.exceptions import InvalidParameterError
from afsmc.model.digital_loop import DigitalLoop
from afsmc.simulation.fast import step
from afsmc.simulation.fast.coverage import observer_delay, unavailable
from afsmc.simulation.fast.loop import simulate_batch, simulate_fast
from afsmc.simulation.loop_settings import Integrator, LoopSettings, loop_settings
from afsmc.simulation.outcome import TrackingCheck
from afsmc.simulation.plants.plant import Plant
from afsmc.simulation.result import SimulationResult

#: Largest log of one lockstep batch [bytes]; bigger groups are split.
LOG_BUDGET = 256 * 2**20


class LockstepRun(NamedTuple):
    """One run of a lockstep batch (see :func:`afsmc.simulate` for each field).

    Attributes:
        controller: The run's controller.
        plant: The run's plant.
        q0: Initial configuration [rad].
        digital_loop: The loop between plant and controller; ``None`` is ideal.
        info: Extra metadata of the run's result.
        dq0: Initial velocities [rad/s]; zero by default.
    """

    controller: Controller
    plant: Plant
    q0: ArrayLike
    digital_loop: DigitalLoop | None = None
    info: dict[str, object] | None = None
    dq0: ArrayLike | None = None


def simulate_lockstep(
    runs: Sequence[LockstepRun],
    duration: float,
    dt: float = 1e-4,
    control_dt: float | None = None,
    integrator: Integrator = "euler",
    max_speed: float = 1e3,
    check: TrackingCheck = TrackingCheck(),
) -> list[SimulationResult]:
    """Simulate the runs, those on one nominal model together; diverged runs stop alone.

    Every result is what ``simulate(run.controller, run.plant, run.q0, duration, dt,
    control_dt, run.dq0, integrator, max_speed, "return", run.info, run.digital_loop,
    check)`` returns, to the bit.

    Raises:
        InvalidParameterError: No runs, or a run :func:`afsmc.simulate` would refuse.
    """
    if not runs:
        raise InvalidParameterError("runs", runs, "at least one run")
    settings = [
        loop_settings(
            run.controller,
            run.plant,
            run.q0,
            duration,
            dt,
            control_dt,
            run.dq0,
            integrator,
            max_speed,
            "return",
            run.digital_loop,
        )
        for run in runs
    ]
    results: dict[int, SimulationResult] = {}
    groups: dict[tuple[int, int], list[int]] = {}
    for i, (run, s) in enumerate(zip(runs, settings, strict=True)):
        if unavailable(run.controller, run.plant, s) is None:
            groups.setdefault((id(run.controller.robot), observer_delay(s)), []).append(i)
        else:
            results[i] = _reference(run, s, check)
    for members in groups.values():
        for chunk in _chunks(members, settings[members[0]], runs[members[0]].plant.nv):
            if len(chunk) == 1:  # the one-run loop is the cheaper
                (i,) = chunk
                results[i] = simulate_fast(
                    runs[i].controller, runs[i].plant, settings[i], check, dict(runs[i].info or {})
                )
                continue
            batch = simulate_batch(
                [runs[i].controller for i in chunk],
                [runs[i].plant for i in chunk],
                [settings[i] for i in chunk],
                [check] * len(chunk),
                [dict(runs[i].info or {}) for i in chunk],
            )
            results.update(zip(chunk, batch, strict=True))
    return [results[i] for i in range(len(runs))]


def _chunks(members: list[int], settings: LoopSettings, n: int) -> list[list[int]]:
    """The group split so that each batch's log stays within :data:`LOG_BUDGET`."""
    per_run = step.LOG_FIELDS * 8 * (settings.steps + 1) * n  # 8 bytes a float
    size = max(1, LOG_BUDGET // per_run)
    return [members[i : i + size] for i in range(0, len(members), size)]


def _reference(run: LockstepRun, settings: LoopSettings, check: TrackingCheck) -> SimulationResult:
    """One run that the fast loop does not cover, as :func:`afsmc.simulate` runs it (saying why)."""
    from afsmc.simulation.simulator import simulate_settings

    return simulate_settings(run.controller, run.plant, settings, check, run.info, "fast")
