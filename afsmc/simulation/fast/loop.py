"""The fast loop: compiled kernels between Pinocchio's calls, for one run or a lockstep batch.

Each physics step is at most four kernel calls and two Pinocchio calls: at a control
sample :func:`~afsmc.control.kernels.law.prepare`, the RNEA at a_ref and
:func:`~afsmc.control.kernels.law.react`; then :func:`~afsmc.simulation.fast.step.act`,
the plant's ABA and :func:`~afsmc.simulation.fast.step.advance`. Pinocchio's results are
read where it leaves them (:func:`~afsmc.model.loop_dynamics.torque_buffer`), the log is
allocated before the loop, and
the loop allocates nothing of its own.

A lockstep batch advances runs that share the controller's nominal model together: one
batched RNEA (:class:`~afsmc.model.loop_dynamics.BatchInverseDynamics`) for all their
controllers, one ABA per run on its own plant model. A run that diverges stops there;
the others go on.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial
from typing import Any

import numpy as np

from afsmc.control.controllers.controller import Controller
from afsmc.control.kernels import ControlKernel, law
from afsmc.core.types import Vector
from afsmc.model.loop_dynamics import (
    BatchInverseDynamics,
    acceleration_buffer,
    bound_forward_dynamics,
)
from afsmc.simulation.fast import step
from afsmc.simulation.fast.arrays import LoopArrays, loop_arrays
from afsmc.simulation.loop_settings import LoopSettings
from afsmc.simulation.outcome import TrackingCheck
from afsmc.simulation.plants.plant import Plant
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.trace import Trace, check_divergence, finish
from afsmc.simulation.watch import EVERY, RunWatch


def simulate_fast(
    controller: Controller,
    plant: Plant,
    settings: LoopSettings,
    check: TrackingCheck,
    info: dict[str, Any],
    watch: RunWatch | None = None,
) -> SimulationResult:
    """One run on the fast loop (``simulate(..., engine="fast")`` once the run is covered)."""
    kernel, arrays = _start([controller], [plant], [settings])
    joint = arrays.joint
    forward = bound_forward_dynamics(plant.robot, joint[0, step.Q], joint[0, step.DQ], joint[0, step.LOAD])
    ddq = acceleration_buffer(plant.robot).reshape(1, plant.nv)
    calls = ((kernel.inverse_dynamics, kernel.u_eq), (forward, ddq))
    _loop(kernel, arrays, settings, *calls, lambda: True, watch)
    return _results(kernel, arrays, [plant], [settings], [check], [{"engine": "fast", **info}])[0]


def simulate_batch(
    controllers: Sequence[Controller],
    plants: Sequence[Plant],
    settings: Sequence[LoopSettings],
    checks: Sequence[TrackingCheck],
    infos: Sequence[dict[str, Any]],
) -> list[SimulationResult]:
    """Covered runs on one nominal model with the same step, period and length, in lockstep."""
    kernel, arrays = _start(controllers, plants, settings)
    x, joint = kernel.signals, arrays.joint
    u_eq, ddq = np.zeros_like(x[law.X_Q]), np.zeros_like(x[law.X_Q])
    batch_rnea = BatchInverseDynamics(controllers[0].robot)
    inverse = partial(batch_rnea, x[law.X_Q], x[law.X_DQ], x[law.X_AREF], u_eq)
    running = list(range(len(plants)))
    calls = [
        bound_forward_dynamics(plant.robot, joint[r, step.Q], joint[r, step.DQ], joint[r, step.LOAD])
        for r, plant in enumerate(plants)
    ]

    def forward() -> None:
        for r in running:
            ddq[r] = calls[r]()

    def stopped() -> bool:
        for r in [r for r in running if arrays.run[r, step.STATUS] != step.RUNNING]:
            running.remove(r)
            kernel.stop(r)
        return not running

    _loop(kernel, arrays, settings[0], (inverse, u_eq), (forward, ddq), stopped)
    batch = {"engine": "fast", "lockstep": len(plants)}
    return _results(kernel, arrays, plants, settings, checks, [{**batch, **info} for info in infos])


def _start(
    controllers: Sequence[Controller], plants: Sequence[Plant], settings: Sequence[LoopSettings]
) -> tuple[ControlKernel, LoopArrays]:
    """The kernel and arrays of the runs, with the Python objects reset as the reference does."""
    for controller, plant in zip(controllers, plants, strict=True):
        controller.reset()
        plant.reset_actuators()
    return ControlKernel(controllers), loop_arrays(controllers, plants, settings)


def _loop(
    kernel: ControlKernel,
    arrays: LoopArrays,
    settings: LoopSettings,
    inverse: tuple[Callable[[], object], Vector],
    forward: tuple[Callable[[], object], Vector],
    stopped: Callable[[], bool],
    watch: RunWatch | None = None,
) -> None:
    """Every step of the runs: (RNEA call, where u_eq lands), (ABA call, where q̈ lands)."""
    prepare, react, act, advance = law.prepare, law.react, step.act, step.advance
    (rnea, u_eq), (aba, ddq) = inverse, forward
    cj, cr, cells, x = kernel.joint, kernel.run, kernel.cells, kernel.signals
    pj, pr, series, log = arrays.joint, arrays.run, arrays.series, arrays.log
    dt, hold, steps = settings.dt, settings.hold, settings.steps
    step.measure(pj, pr, series, x)
    for k in range(steps + 1):
        if k % hold == 0:
            t = k * dt
            prepare(t, cj, cr, x)
            rnea()
            react(t, cj, cr, cells, u_eq, x)
        act(k, pj, pr, series, x, log)
        if watch is not None and (not k % EVERY or k == steps):
            watch.time = k * dt
        if k == steps:
            break
        aba()
        if advance(k, pj, pr, series, x, ddq) and stopped():
            break


def _results(
    kernel: ControlKernel,
    arrays: LoopArrays,
    plants: Sequence[Plant],
    settings: Sequence[LoopSettings],
    checks: Sequence[TrackingCheck],
    infos: Sequence[dict[str, Any]],
) -> list[SimulationResult]:
    """Each run's result from the log, its q_d and q̇_d sampled by the kernel as the reference does."""
    log, results = arrays.log, []
    for r, (controller, plant, s) in enumerate(zip(kernel.controllers, plants, settings, strict=True)):
        diverged = arrays.run[r, step.STATUS] == step.DIVERGED
        status, last = ("diverged", int(arrays.run[r, step.LAST])) if diverged else ("ok", s.steps)
        check_divergence(s, status, last)
        keep = last + 1
        q_d, dq_d = log[step.L_QD, r, :keep], log[step.L_DQD, r, :keep]
        law.sample_reference(kernel.joint, kernel.run, r, s.dt, q_d, dq_d)
        signals = (log[field, r, :keep] for field in (step.L_S, step.L_TAU, step.L_GAIN, step.L_UR))
        trace = Trace(s.times[:keep], log[step.L_Q, r, :keep], log[step.L_DQ, r, :keep], q_d, dq_d, *signals)
        results.append(finish(controller, plant, s, trace, status, checks[r], infos[r]))
    return results
