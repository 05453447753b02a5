"""The wild-URDF set: arm files from published packages, copied without their meshes (tests/data/wild).

Each file of ``tests/data/wild/SOURCES.toml`` is run as ``afsmc run --robot FILE --scenario
tracking`` runs it with the defaults (AFSMC, derived design, effort limits, the ideal 10 kHz
loop; ``--balance-inertia`` where the entry says so), for :data:`DURATION` seconds. Run as a
script it prints the Markdown table of docs/byo_robot.md::

    python tests/wild_set.py [DURATION]
"""

from __future__ import annotations

import re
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
        late_errors: max |e| after SETTLE, per joint [rad or m].
        torque_ratio: max |τ| / effort limit over the joints (NaN without limits) [-].
        bounds: The certificate's bound on each joint's late error, none when it gives none [rad or m].
        certified: The certificate is ``ok`` (every condition holds, every bound within the tolerance).
        failures: The certificate's failed lines.
        reason: The one line of a refusal, or the run's message.
        warnings: What loading warned about.
    """

    entry: Entry
    loaded: bool
    dof: int = 0
    status: str = ""
    late_errors: tuple[float, ...] = ()
    torque_ratio: float = float("nan")
    bounds: tuple[float, ...] | None = None
    certified: bool = False
    failures: tuple[str, ...] = ()
    reason: str = ""
    warnings: tuple[str, ...] = ()

    @property
    def late_error(self) -> float:
        """max |e| after SETTLE over the joints [rad or m] (NaN when it did not run)."""
        return max(self.late_errors, default=float("nan"))

    @property
    def within_bound(self) -> bool:
        """The certificate gives a bound and the late error is under it on every joint."""
        return self.bounds is not None and all(
            e <= b for e, b in zip(self.late_errors, self.bounds, strict=True)
        )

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
    bound = certificate.bounds.get("afsmc")
    bounded = bound is not None and bound.bounded
    ratios = [r for r in result.info.get("peak_torque_ratio", []) if r is not None and np.isfinite(r)]
    return Row(
        entry,
        loaded=True,
        dof=robot.nv,
        status=result.status,
        late_errors=tuple(float(x) for x in late),
        torque_ratio=float(max(ratios)) if ratios else float("nan"),
        bounds=tuple(float(x) for x in bound.total) if bound is not None and bounded else None,
        certified=certificate.verdict("afsmc"),
        failures=tuple(certificate.failures("afsmc")),
        reason=result.message,
        warnings=tuple(robot.warnings),
    )


def verdict(row: Row) -> str:
    """One phrase: tracks, runs but above the tolerance (with or without a bound), or why not."""
    if not row.loaded:
        return f"refused: {row.reason}"
    if row.tracks:
        return "tracks"
    if row.status == "ok":
        bound = "within its certificate's bound" if row.within_bound else "its certificate gives no bound"
        return f"ok, above {TOLERANCE:g} rad: {bound}"
    return f"{row.status}: {row.reason}" if row.reason else row.status


def _names(rows: list[Row]) -> str:
    return ", ".join(Path(r.entry.file).name for r in rows) or "none"


#: What --balance-inertia says of a link it balanced: the link and how short I1 + I2 fell of I3.
_BALANCED = re.compile(r"link '([^']+)': inertia violated .*short of I3 by ([0-9.]+) %")


def _balanced(row: Row) -> str:
    links = [_BALANCED.match(w) for w in row.warnings]
    shortfalls = ", ".join(f"`{m[1]}` {m[2]} %" for m in links if m)
    return f"{Path(row.entry.file).name} ({shortfalls})"


def markdown(rows: list[Row]) -> str:
    """The table of docs/byo_robot.md, and what it says (counted from the rows)."""
    head = ["robot", "source", "loads?", "DOF", f"tracks (≤ {TOLERANCE:g} rad)?"]
    head += [f"max |e| after {SETTLE:g} s", "certificate", "largest bound", "|e| ≤ bound"]
    head += ["peak |τ|/effort", "verdict / reason"]
    cells = []
    for row in rows:
        e = row.entry
        ratio = "no limits" if np.isnan(row.torque_ratio) else f"{row.torque_ratio:.2f}"
        loaded = ("yes (`--balance-inertia`)" if e.balance else "yes") if row.loaded else "no"
        bound = "none" if row.bounds is None else f"{max(row.bounds):.3g}"
        within = "✓" if row.within_bound else ("-" if row.bounds is None else "✗")
        cells.append(
            [
                Path(e.file).name,
                f"{e.package} {e.version}",
                loaded,
                row.dof or "-",
                "✓" if row.tracks else "✗",
                *(
                    [f"{row.late_error:.3g}", "ok" if row.certified else "✗", bound, within, ratio]
                    if row.loaded
                    else ["-"] * 5
                ),
                verdict(row),
            ]
        )
    loaded = [r for r in rows if r.loaded]
    tracking = [r for r in loaded if r.tracks]
    bounded = [r for r in loaded if r.bounds is not None]
    ratios = [r.torque_ratio for r in tracking if not np.isnan(r.torque_ratio)]
    packages = len({r.entry.package for r in rows})
    findings = [
        f"- {len(loaded)} of {len(rows)} files from {packages} packages load without their meshes; "
        f"{len(tracking)} track within {TOLERANCE:g} rad after {SETTLE:g} s "
        f"({sum(r.entry.balance for r in tracking)} with `--balance-inertia`), using at most "
        f"{100 * max(ratios):.0f} % of any effort limit.",
        f"- The certificate is `ok` on {sum(r.certified for r in loaded)} of the {len(loaded)}; it bounds "
        f"AFSMC's error on {len(bounded)}, and {sum(r.within_bound for r in bounded)} of these runs stay "
        f"within their bound. No bound on: {_names([r for r in loaded if r.bounds is None])}.",
        f"- Run `ok` but above {TOLERANCE:g} rad: "
        f"{_names([r for r in loaded if r.status == 'ok' and not r.tracks])}.",
        "- Need `--balance-inertia` (the link, and by how much I1 + I2 fell short of I3): "
        + ("; ".join(_balanced(r) for r in loaded if r.entry.balance) or "none")
        + ".",
        f"- Refused, in one line each: {_names([r for r in rows if not r.loaded])}.",
    ]
    return "\n".join([*markdown_table(head, cells), "", *findings])


if __name__ == "__main__":
    print(markdown([evaluate(e, float(sys.argv[1]) if len(sys.argv) > 1 else DURATION) for e in entries()]))
