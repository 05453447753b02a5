"""One run of a campaign's results, as a :class:`~afsmc.experiments.run_request.RunRequest`.

A sweep row is replayed exactly: the scenario, sample, controller, robot, step sizes,
initial state and measurement noise all come from the results file (``afsmc run
--from-sweep FILE --row N``). Presets (``afsmc run --preset FILE``) are read by
:func:`~afsmc.experiments.campaign.preset_files.read_preset`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.experiments.campaign.runs import RunSetup, RunSpec, build_run
from afsmc.experiments.campaign.storage import open_store
from afsmc.experiments.run_request import RunRequest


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
        last = meta["samples"] * len(meta["controllers"]) - 1
        raise InvalidParameterError("--row", run, f"a run recorded in {path} (0 to {last})")
    raw = dict(meta["setup"])
    setup = RunSetup(**{**raw, "parameters": tuple(raw["parameters"])})
    spec = RunSpec(
        run, int(row["sample"]), str(row["controller"]), tuple((c, float(row[c])) for c in setup.parameters)
    )
    scenario, robot, options = build_run(setup, spec)
    offset = options.get("q0_offset")
    return RunRequest(
        scenario,
        spec.controller,
        robot,
        dt=options["dt"],
        control_dt=options["control_dt"],
        integrator=options["integrator"],
        digital_loop=options.get("digital_loop"),
        q0_offset=None if offset is None else tuple(float(x) for x in np.asarray(offset)),
        label=f"{meta['name']}-run{run}",
    )
