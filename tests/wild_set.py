"""The wild-URDF set: arm files from published packages, copied without their meshes (tests/data/wild).

Each file of ``tests/data/wild/SOURCES.toml`` is run as ``afsmc run --robot FILE --scenario
tracking`` runs it with the defaults (AFSMC, derived design, effort limits, the ideal 10 kHz
loop; ``--balance-inertia`` where the entry says so), for :data:`DURATION` seconds. Run as a
script it prints the Markdown table of docs/byo_robot.md::

    python tests/wild_set.py [DURATION]
"""

from __future__ import annotations

import sys

try:
    import tomllib
except ImportError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from afsmc.core.exceptions import AfsmcError
from afsmc.core.markdown import markdown_table
from afsmc.design.certificate import certify
from afsmc.design.paper import get_scenario
from afsmc.design.sizing import design
from afsmc.experiments.runner import run_scenario
from afsmc.model.registry import load_robot

WILD = Path(__file__).resolve().parent / "data" / "wild"
#: Simulated time of each run in the tests [s]; the error is measured after SETTLE [s].
DURATION, SETTLE = 1.0, 0.5
#: The tracking requirement [rad].
TOLERANCE = 0.01


@dataclass(frozen=True)
class Entry:
    """One file of the set, as SOURCES.toml describes it."""

    file: str
    package: str
    version: str
    path: str
    license: str
    expect: str
    reason: str = ""
    balance: bool = False

    @property
    def urdf(self) -> Path:
        return WILD / self.file


@dataclass(frozen=True)
class Row:
    """What the run of one entry gave.

    Attributes:
        entry: The file.
        loaded: It loaded (and was designed); otherwise ``reason`` says why not.
        dof: Joints controlled.
        status: The run's status.
        late_error: max |e| after SETTLE over the joints [rad or m].
        torque_ratio: max |τ| / effort limit over the joints (NaN without limits) [-].
        within_bound: The late error is under the certificate's bound on every joint.
        reason: The one line of a refusal, or the run's message.
        warnings: What loading warned about.
    """

    entry: Entry
    loaded: bool
    dof: int = 0
    status: str = ""
    late_error: float = float("nan")
    torque_ratio: float = float("nan")
    within_bound: bool = False
    reason: str = ""
    warnings: tuple[str, ...] = ()

    @property
    def tracks(self) -> bool:
        """ok and within the tolerance after the settling time."""
        return self.status == "ok" and self.late_error <= TOLERANCE


def entries() -> list[Entry]:
    """The files of the set, in SOURCES.toml's order."""
    with (WILD / "SOURCES.toml").open("rb") as f:
        return [Entry(**item) for item in tomllib.load(f)["urdf"]]


def evaluate(entry: Entry, duration: float = DURATION) -> Row:
    """Load, design and run one entry with the defaults."""
    scenario = get_scenario("tracking").with_changes(duration=duration)
    try:
        robot = load_robot(entry.urdf, balance_inertia=entry.balance)
        certificate = certify(design(robot, scenario))
    except AfsmcError as exc:
        return Row(entry, loaded=False, reason=str(exc).replace(f"'{entry.urdf}'", Path(entry.file).name))
    result = run_scenario(scenario, "afsmc", robot)
    late = np.abs(result.e[result.t >= SETTLE]).max(axis=0)
    bound = np.array([j.error_bounds.get("afsmc", np.inf) for j in certificate.joints])
    ratios = [r for r in result.info.get("peak_torque_ratio", []) if r is not None and np.isfinite(r)]
    return Row(
        entry,
        loaded=True,
        dof=robot.nv,
        status=result.status,
        late_error=float(late.max()),
        torque_ratio=float(max(ratios)) if ratios else float("nan"),
        within_bound=bool(np.all(late <= bound)),
        reason=result.message,
        warnings=tuple(robot.warnings),
    )


def verdict(row: Row) -> str:
    """One phrase: tracks, tracks within its bound only, or why not."""
    if not row.loaded:
        return f"refused: {row.reason}"
    if row.tracks:
        return "tracks"
    if row.status == "ok" and row.within_bound:
        return "within its certificate's bound, not 0.01 rad"
    return f"{row.status}: {row.reason}" if row.reason else row.status


def markdown(rows: list[Row]) -> str:
    """The table of docs/byo_robot.md, and what it says (counted from the rows)."""
    head = ["robot", "source", "loads?", "DOF", f"tracks (≤ {TOLERANCE:g} rad)?"]
    head += [f"max |e| after {SETTLE:g} s", "|e| ≤ bound", "peak |τ|/effort", "verdict / reason"]
    cells = []
    for row in rows:
        e = row.entry
        ratio = "no limits" if np.isnan(row.torque_ratio) else f"{row.torque_ratio:.2f}"
        loaded = ("yes (`--balance-inertia`)" if e.balance else "yes") if row.loaded else "no"
        cells.append(
            [
                Path(e.file).name,
                f"{e.package} {e.version}",
                loaded,
                row.dof or "-",
                "✓" if row.tracks else "✗",
                f"{row.late_error:.3g}" if row.loaded else "-",
                ("✓" if row.within_bound else "✗") if row.loaded else "-",
                ratio if row.loaded else "-",
                verdict(row),
            ]
        )
    loaded = [r for r in rows if r.loaded]
    tracking = [r for r in loaded if r.tracks]
    ratios = [r.torque_ratio for r in tracking if not np.isnan(r.torque_ratio)]
    packages = len({r.entry.package for r in rows})
    bounded = [r for r in loaded if not r.tracks]
    findings = [
        f"- {len(loaded)} of {len(rows)} files from {packages} packages load without their meshes; "
        f"{len(tracking)} track within {TOLERANCE:g} rad after {SETTLE:g} s "
        f"({sum(r.entry.balance for r in tracking)} with `--balance-inertia`), "
        f"{sum(r.within_bound for r in tracking)} of them within their certificate's bound, using at most "
        f"{100 * max(ratios):.0f} % of any effort limit.",
        f"- `ok` and within the certificate's bound, not within {TOLERANCE:g} rad: "
        + (
            ", ".join(Path(r.entry.file).name for r in bounded if r.within_bound and r.status == "ok")
            or "none"
        )
        + ".",
        "- Refused, in one line each: "
        + (", ".join(Path(r.entry.file).name for r in rows if not r.loaded) or "none")
        + ".",
    ]
    return "\n".join([*markdown_table(head, cells), "", *findings])


if __name__ == "__main__":
    print(markdown([evaluate(e, float(sys.argv[1]) if len(sys.argv) > 1 else DURATION) for e in entries()]))
