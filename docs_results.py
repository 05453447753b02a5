"""docs/results.md's numbers: the runs of `afsmc reproduce`, recorded once, and the page's text made
from the record (docs_results_text.py; the blocks of results.md in docs_blocks.py).

    python docs_results.py    # run them again (about 115 runs, minutes), redraw, regenerate the blocks

:func:`record` runs what :func:`afsmc.experiments.reproduction.write_report` runs, with its defaults
(the paper's two comparisons with Table 2's supervisor, the fixed-gain frontier of each setting,
the realistic loops), writes every index to :data:`RECORD` and redraws the page's figures with the
report's own code. The blocks' text comes from the record alone, so that tests/test_docs_blocks.py
can check it exactly and rerun a sample of the runs against the record.
"""

from __future__ import annotations

import json
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent
RECORD = ROOT / "docs" / "data" / "results.json"
IMAGES = ROOT / "docs" / "img"
#: The physics step and the paper's per-sample time of `afsmc reproduce` [s].
DT, SAMPLE_TIME = 1e-4, 1e-3
#: The report's figures that results.md shows (copied from the report's output to docs/img).
FIGURES = ("tracking_error.png", "tracking_gain.png")


def _metrics_entry(metrics: Any, status: str) -> dict[str, Any]:
    return {**metrics.to_dict(), "status": status}


def _point_entry(point: Any) -> dict[str, Any]:
    return {
        "label": point.label,
        "status": point.status,
        **{k: [float(x) for x in getattr(point, k)] for k in ("gain", "iae", "chattering", "saturation")},
    }


def record(progress: Any = None) -> dict[str, Any]:
    """Run the report's paper, frontier and realistic sections (minutes), write :data:`RECORD` and
    the page's figures, and return the record."""
    from afsmc.experiments import realistic
    from afsmc.experiments.comparison import compare
    from afsmc.experiments.frontier import SETTINGS, frontier_section, run_frontier
    from afsmc.experiments.reproduction import paper_scenarios, paper_section, realistic_cases
    from afsmc.model.robot import RobotModel

    robot = RobotModel.planar_arm()
    scenarios = paper_scenarios()
    data: dict[str, Any] = {"paper": {}, "frontier": {}, "realistic": {}}
    statuses: dict[str, str] = {}  # the realistic runs' statuses, by progress label

    def seen(label: str, result: Any) -> None:
        statuses[label] = result.status
        if progress is not None:
            progress(label, result)

    with tempfile.TemporaryDirectory() as scratch:
        out = Path(scratch)
        for name, scenario in scenarios.items():
            comparison = compare(scenario, robot=robot, dt=DT, sample_time=SAMPLE_TIME, progress=progress)
            paper_section(comparison, out)
            data["paper"][name] = {
                c: _metrics_entry(m, comparison.results[c].status) for c, m in comparison.metrics.items()
            }
        frontiers = [run_frontier(s, robot, DT, progress=progress) for s in SETTINGS]
        frontier_section(frontiers, out)
        for frontier in frontiers:
            data["frontier"][frontier.setting.label] = {
                "fixed": [_point_entry(p) for p in frontier.fixed],
                "adaptive": {k: [_point_entry(p) for p in pair] for k, pair in frontier.adaptive.items()},
            }
        for label, scenario, arm in realistic_cases(scenarios):
            loops = realistic.compare_loops(label, scenario, arm, DT, progress=seen)
            data["realistic"][label] = {
                "exact": {
                    c: _metrics_entry(m, statuses[f"{label}, exact state: {c}"])
                    for c, m in loops.exact.items()
                },
                "loops": {
                    loop: {c: _metrics_entry(m, status) for c, (m, status) in runs.items()}
                    for loop, runs in loops.loops.items()
                },
            }
        RECORD.parent.mkdir(exist_ok=True)
        RECORD.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")
        for figure in [*FIGURES, *(p.name for p in out.glob("frontier_*.png"))]:
            shutil.copyfile(out / figure, IMAGES / figure)
    return data


def load() -> dict[str, Any]:
    """The recorded runs."""
    data: dict[str, Any] = json.loads(RECORD.read_text(encoding="utf-8"))
    return data


# ------------------------------------------------------------------ the record as the report's objects


def metrics(entry: dict[str, Any]) -> Any:
    """A recorded run's :class:`~afsmc.analysis.metrics.Metrics`."""
    from dataclasses import fields

    from afsmc.analysis.metrics import Metrics

    return Metrics(**{f.name: np.array(entry[f.name], dtype=float) for f in fields(Metrics)})


def comparison(data: dict[str, Any], name: str) -> Any:
    """A recorded paper comparison (its metrics; no time series)."""
    from afsmc.experiments.comparison import Comparison
    from afsmc.experiments.reproduction import paper_scenarios

    runs = data["paper"][name]
    return Comparison(
        paper_scenarios()[name], DT, DT, {}, {c: metrics(e) for c, e in runs.items()}, SAMPLE_TIME
    )


def _point(entry: dict[str, Any]) -> Any:
    from afsmc.experiments.frontier import FrontierPoint

    arrays = {k: np.array(entry[k], dtype=float) for k in ("gain", "iae", "chattering", "saturation")}
    return FrontierPoint(entry["label"], status=entry["status"], **arrays)


def frontiers(data: dict[str, Any]) -> list[Any]:
    """The recorded frontiers, in the report's order."""
    from afsmc.experiments.frontier import SETTINGS, Frontier

    result = []
    for setting in SETTINGS:
        entry = data["frontier"][setting.label]
        adaptive = {k: (_point(a), _point(b)) for k, (a, b) in entry["adaptive"].items()}
        result.append(Frontier(setting, tuple(_point(p) for p in entry["fixed"]), adaptive))
    return result


def loop_comparisons(data: dict[str, Any]) -> list[Any]:
    """The recorded realistic comparisons."""
    from afsmc.experiments.realistic import LoopComparison

    return [
        LoopComparison(
            label,
            {c: metrics(e) for c, e in entry["exact"].items()},
            {
                loop: {c: (metrics(e), e["status"]) for c, e in runs.items()}
                for loop, runs in entry["loops"].items()
            },
        )
        for label, entry in data["realistic"].items()
    ]


def main() -> int:
    """Record the runs (minutes), then regenerate results.md's blocks from the record."""
    import docs_blocks

    record(progress=lambda label, result: print(f"{label}: {result.status}", file=sys.stderr, flush=True))
    return docs_blocks.main(
        [name for name, block in docs_blocks.BLOCKS.items() if block.page == "results.md"]
    )


if __name__ == "__main__":
    sys.exit(main())
