"""What a search found: the worst run per joint, how tight the bound is, whether any run broke it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from afsmc.experiments.campaign.result_store import ResultTable

#: Below this worst error [rad] the tightness of a joint's bound is not judged (numerical floor).
TIGHTNESS_FLOOR = 1e-4


@dataclass(frozen=True)
class JointFinding:
    """The worst run the search found for one joint.

    Attributes:
        joint: Joint name.
        bound: The certificate's bound [rad].
        worst: The largest |e| after the settling time over the runs [rad].
        run: The run that gave it (``-1``: none finished).
        phase: How that run was chosen.
    """

    joint: str
    bound: float
    worst: float
    run: int
    phase: str

    @property
    def tightness(self) -> float:
        """bound / worst [-] (inf when no run moved the joint)."""
        return self.bound / self.worst if self.worst > 0 else float("inf")

    @property
    def broken(self) -> bool:
        """True when a run went past the bound."""
        return not self.worst <= self.bound


def findings(table: ResultTable, joints: tuple[str, ...], bound: tuple[float, ...]) -> list[JointFinding]:
    """The worst run of each joint."""
    out = []
    for j, name in enumerate(joints):
        errors = np.asarray(table[f"error_{j + 1}"], dtype=float)
        errors = np.where(np.isnan(errors), np.inf, errors)  # an error row is not a pass
        if errors.size == 0:
            out.append(JointFinding(name, bound[j], float("nan"), -1, ""))
            continue
        k = int(np.argmax(errors))
        out.append(
            JointFinding(name, bound[j], float(errors[k]), int(table["run"][k]), str(table["phase"][k]))
        )
    return out


def broken_runs(table: ResultTable) -> list[int]:
    """Runs whose error went past the bound on some joint, or that could not be run."""
    ratio = np.asarray(table["worst_ratio"], dtype=float)
    bad = ~(ratio <= 1.0) | (np.asarray(table["status"]) == "error")
    return [int(r) for r in np.asarray(table["run"])[bad]]


def statuses(table: ResultTable) -> dict[str, int]:
    """How many runs ended with each status that is not ``ok``."""
    names, counts = np.unique(np.asarray(table["status"]), return_counts=True)
    return {str(k): int(c) for k, c in zip(names, counts, strict=True) if k != "ok"}


def format_findings(rows: list[JointFinding], runs: int, broken: list[int], replay: str) -> str:
    """The table of the worst run per joint, with the replay command."""
    width = max(16, *(len(r.joint) for r in rows))
    lines = [
        f"{'joint':<{width}} {'bound [rad]':>12} {'worst [rad]':>12} {'bound/worst':>12} {'run':>6}  phase"
    ]
    for r in rows:
        tight = "-" if r.worst < TIGHTNESS_FLOOR else f"{r.tightness:.3g}"
        mark = "  BROKEN" if r.broken else ""
        lines.append(
            f"{r.joint:<{width}} {r.bound:12.4g} {r.worst:12.4g} {tight:>12} {r.run:>6}  {r.phase}{mark}"
        )
    verdict = (
        f"no run of {runs} broke a bound"
        if not broken
        else f"{len(broken)} run(s) of {runs} broke a bound: {', '.join(map(str, broken[:10]))}"
    )
    lines += [verdict, f"replay a run: {replay}"]
    return "\n".join(lines)


def findings_json(rows: list[JointFinding], runs: int, broken: list[int]) -> dict[str, Any]:
    """The findings as plain data (``falsify.json``)."""
    return {
        "runs": runs,
        "broken_runs": broken,
        "tightness_floor": TIGHTNESS_FLOOR,
        "joints": [
            {
                "joint": r.joint,
                "bound": r.bound,
                "worst": r.worst,
                "bound_over_worst": r.tightness if r.worst >= TIGHTNESS_FLOOR else None,
                "run": r.run,
                "phase": r.phase,
            }
            for r in rows
        ],
    }
