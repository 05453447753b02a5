"""``afsmc run --from-sweep FILE --row N`` and ``afsmc run --preset FILE``: one run from a campaign's data.

A sweep row is replayed exactly: the scenario, sample, controller, robot, step sizes and
initial state all come from the results file, whatever the other options of ``run`` say.
A preset only sets scenario fields; the controller and the timing options of ``run`` apply.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from afsmc.core.exceptions import InvalidParameterError
from afsmc.experiments.campaign.presets import read_preset
from afsmc.experiments.campaign.runs import RunSetup, RunSpec, build_run
from afsmc.experiments.campaign.storage import open_store
from afsmc.experiments.scenarios import Scenario
from afsmc.model.robot import RobotModel
from afsmc.simulation.digital_loop import DigitalLoop


@dataclass(frozen=True)
class RunRequest:
    """One run to simulate with :func:`afsmc.run_scenario`.

    Attributes:
        scenario: The scenario.
        controller: Controller name.
        robot: The nominal robot; ``None`` keeps the caller's.
        options: Keyword arguments of ``run_scenario`` (dt, control_dt, integrator, q0, ...).
        label: Short name for output files.
    """

    scenario: Scenario
    controller: str
    robot: RobotModel | None
    options: dict[str, Any]
    label: str


def sweep_run(path: str | Path, run: int) -> RunRequest:
    """The run of a campaign's results file whose ``run`` column is ``run``.

    Raises:
        ResultStoreError: The path is not a campaign's results.
        InvalidParameterError: No such run is recorded.
    """
    store = open_store(path)
    meta = store.read_meta()
    row = store.read().row_of_run(run)
    if row is None:
        raise InvalidParameterError(
            "--row", run, f"a run recorded in {path} (0 to {meta['samples'] * len(meta['controllers']) - 1})"
        )
    raw = dict(meta["setup"])
    setup = RunSetup(**{**raw, "parameters": tuple(raw["parameters"])})
    spec = RunSpec(
        run, int(row["sample"]), str(row["controller"]), tuple((c, float(row[c])) for c in setup.parameters)
    )
    scenario, robot, options = build_run(setup, spec)
    return RunRequest(scenario, spec.controller, robot, options, f"{meta['name']}-run{run}")


def preset_run(path: str | Path, controller: str, duration: float | None = None) -> RunRequest:
    """A run of ``controller`` on a preset's scenario (``duration`` [s] replaces the preset's)."""
    preset = read_preset(path)
    if preset.controller != controller:
        print(f"note: {path} was tuned for {preset.controller}; running {controller}", file=sys.stderr)
    scenario = preset.scenario if duration is None else preset.scenario.with_changes(duration=duration)
    return RunRequest(scenario, controller, None, {}, Path(path).stem)


def resolve_run(
    args: argparse.Namespace, robot: RobotModel, plant_model: RobotModel | None
) -> tuple[RobotModel, Scenario, RobotModel | None, dict[str, Any]]:
    """``afsmc run --from-sweep FILE --row N`` or ``--preset FILE``: what to simulate instead.

    Returns the robot, the scenario, the plant model (``None``: the robot perturbed in
    memory, as campaigns and tuning simulate it) and extra ``run_scenario`` options (q0).
    For a sweep row it also sets the timing, plant and digital-loop options of ``args``
    to the campaign's; in both cases ``args.scenario`` becomes a label for the output
    files and ``args.controller`` the controller that runs.

    Raises:
        InvalidParameterError: ``--row`` without ``--from-sweep`` (or the reverse), or both
            ``--from-sweep`` and ``--preset``.
    """
    from_sweep: str | None = getattr(args, "from_sweep", None)
    row: int | None = getattr(args, "row", None)
    preset: str | None = getattr(args, "preset", None)
    if from_sweep is not None and preset is not None:
        raise InvalidParameterError(
            "--preset", preset, "not combined with --from-sweep (a row has its own fields)"
        )
    if from_sweep is not None and row is None:
        raise InvalidParameterError(
            "--row", row, "given with --from-sweep (the run to replay, as in the summary)"
        )
    if from_sweep is None and row is not None:
        raise InvalidParameterError(
            "--from-sweep", from_sweep, "given with --row (the campaign's results file)"
        )
    if from_sweep is not None and row is not None:
        request = sweep_run(from_sweep, row)
        options = dict(request.options)
        args.dt = options.pop("dt")
        args.control_dt = options.pop("control_dt")
        args.integrator = options.pop("integrator")
        args.plant = "pinocchio"
        loop = options.pop("digital_loop", None) or DigitalLoop()
        for f in fields(loop):  # the loop options of `run` are named like DigitalLoop's fields
            setattr(args, f.name, getattr(loop, f.name))
    elif preset is not None:
        request = preset_run(preset, args.controller, getattr(args, "duration", None))
        options = {}
    else:
        raise InvalidParameterError("--from-sweep", None, "given with --row, or --preset FILE given")
    args.scenario = request.label
    args.controller = request.controller
    return request.robot or robot, request.scenario, None, options
