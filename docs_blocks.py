"""The numbers quoted in docs/ are generated: each block of a page between the lines
``<!-- generated: NAME -->`` and ``<!-- end generated: NAME -->`` is what a command prints.

    python docs_blocks.py             # regenerate every block (the slow ones take minutes)
    python docs_blocks.py NAME ...    # only these blocks
    python docs_blocks.py --check     # exit 1 naming each fast block whose text is not the command's

The tests (tests/test_docs_blocks.py) regenerate the fast blocks and compare them with the pages,
timings aside. For the slow ones they recompute a sample of the runs and compare it with the page
(the robot matrix's rows of two robots, three samples of the example campaign against its recorded
rows, a sample of results.md's recorded runs of `afsmc reproduce`: docs_results.py), and derive
the findings again from the table the page shows, so that neither a change of behaviour nor a
sentence can leave a stale number. What depends on the machine or takes minutes (benchmarks, the
held-out plants, the leaderboard) is a recording made by its command (docs_record.py); its blocks
show it with its date, commit and load, and compute every number their sentences quote from it.
A number a page writes by hand, outside the blocks, is compared with the code by
tests/test_docs_numbers.py.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import re
import sys
import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import docs_bench
import docs_record
import docs_reference
import docs_results
from afsmc.core.markdown import factor, span

ROOT = Path(__file__).resolve().parent
DOCS = ROOT / "docs"
#: The example campaign's rows (the columns its summary uses), recorded by the `campaign` block.
CAMPAIGN_ROWS = DOCS / "data" / "campaign_tracking.csv"
MATRIX_ROWS = DOCS / "data" / "robot_matrix.json"
CAMPAIGN_FIGURE = DOCS / "img" / "campaign_tracking_summary.png"
CAMPAIGN_COLUMNS = ("run", "sample", "controller", "status", "iae", "itae", "chattering")
#: What changes from one machine or one run to the next: masked when blocks are compared.
VOLATILE = (
    re.compile(r"simulated in [0-9.]+ s"),
    re.compile(r"the command took [0-9.]+ ?[a-z0-9]*"),
)
#: What a run prints only now and then (a cold numba cache's preparation): left out when compared.
OCCASIONAL = (re.compile(r" \([0-9.]+ s of it preparing the engine: a first run\)"),)


@dataclass(frozen=True)
class Block:
    """A generated block: the page it is in, what makes its text, and whether that takes minutes."""

    page: str
    produce: Callable[[], str]
    slow: bool = False


@contextlib.contextmanager
def _in_scratch() -> Iterator[Path]:
    """Run in an empty folder (outputs named as a user would see them), then come back."""
    here = Path.cwd()
    with tempfile.TemporaryDirectory() as folder:
        os.chdir(folder)
        try:
            yield Path(folder)
        finally:
            os.chdir(here)


def afsmc(*argv: str, errors: bool = False) -> str:
    """What ``afsmc ARGV`` prints on standard output (and after it, with ``errors``, on standard
    error), run in this process, progress off."""
    from afsmc.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        main(list(argv))
    return (out.getvalue() + (err.getvalue() if errors else "")).rstrip("\n")


def console(command: str, text: str, fence: str = "console") -> str:
    """A fenced block showing ``$ command`` and what it printed."""
    return f"```{fence}\n$ {command}\n{text}\n```"


def excerpt(text: str, head: int, tail: int) -> str:
    """The first ``head`` and last ``tail`` lines of ``text`` with ``...`` between."""
    lines = text.splitlines()
    return "\n".join([*lines[:head], "...", *lines[-tail:]]) if len(lines) > head + tail else text


def masked(text: str) -> str:
    """``text`` without :data:`OCCASIONAL`'s notes, and the timings of :data:`VOLATILE` replaced by ``…``."""
    for pattern in OCCASIONAL:
        text = pattern.sub("", text)
    for pattern in VOLATILE:
        text = pattern.sub("…", text)
    return text


# ---------------------------------------------------------------------------------- the blocks


def run_ur5() -> str:
    command = "afsmc run --robot ur5 --duration 0.5"
    with _in_scratch():
        return console(command, afsmc(*command.split()[1:]), "text")


def design(robot: str, tail: int) -> Callable[[], str]:
    def produce() -> str:
        command = f"afsmc design --robot {robot}"
        return console(command, excerpt(afsmc(*command.split()[1:]), 4, tail))

    return produce


def shown(command: str, errors: bool = False) -> Callable[[], str]:
    """``$ command`` and what it prints, run in the repository (its paths are the repository's)."""

    def produce() -> str:
        here = Path.cwd()
        os.chdir(ROOT)
        try:
            return console(command, afsmc(*command.split()[1:], errors=errors), "text")
        finally:
            os.chdir(here)

    return produce


def design_failure() -> str:
    """verification.md's failed certificate: the lines `design` prints from its verdict on."""
    command = "afsmc design --robot ur5 --control-dt 1e-3 --noise-q 1e-3 --noise-dq 0.1 --delay 1"
    lines = afsmc(*command.split()[1:]).splitlines()
    verdict = next(i for i, line in enumerate(lines) if line.startswith("certificate:"))
    return console(command, "\n".join(["...", *lines[verdict:]]), "text")


def robots() -> str:
    return console("afsmc robots", afsmc("robots"))


def _compact_json(value: Any, indent: int = 0) -> str:
    """JSON with lists on one line, objects one key a line."""
    if isinstance(value, dict):
        pad = "  " * (indent + 1)
        items = [f"{pad}{json.dumps(k)}: {_compact_json(v, indent + 1)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + "  " * indent + "}"
    return json.dumps(value)


def compare_json() -> str:
    """`compare --json`'s file on a short tracking run, afsmc's entry abbreviated."""
    with _in_scratch() as folder:
        afsmc("compare", "--scenario", "tracking", "--duration", "0.3", "--json", "x.json", "--quiet")
        data = json.loads((folder / "x.json").read_text())
    afsmc_entry = data["controllers"]["afsmc"]
    data["controllers"]["afsmc"] = {
        "iae": afsmc_entry["iae"],
        "...": "the same keys as smc and fsmc",
        "status": afsmc_entry["status"],
    }
    return "```json\n" + _compact_json(data) + "\n```"


def compare_ur5() -> str:
    """`compare` on ur5 with a payload, and what its numbers say."""
    command = "afsmc compare --robot ur5 --scenario tracking --payload 2 --json ur5-compare/compare.json"
    with _in_scratch() as folder:
        text = afsmc(*command.split()[1:])
        data = json.loads((folder / "ur5-compare" / "compare.json").read_text())["controllers"]
    iae = {name: data[name]["iae"] for name in ("smc", "fsmc", "afsmc")}
    chattering = {name: data[name]["chattering"] for name in ("smc", "fsmc", "afsmc")}
    n = len(iae["smc"])
    gain = [100 * (1 - a / f) for a, f in zip(iae["afsmc"], iae["fsmc"], strict=True)]
    better = [f / s for f, s in zip(iae["fsmc"], iae["smc"], strict=True)]
    relay_chattering = [s / f for s, f in zip(chattering["smc"], chattering["fsmc"], strict=True)]
    below = sum(g > 0 for g in gain)
    where = "every joint" if below == n else f"{below} of {n} joints"
    fuzzy_iae = zip(iae["fsmc"], iae["afsmc"], iae["smc"], strict=True)
    smc_wins = sum(min(f, a) > s for f, a, s in fuzzy_iae)  # better than both fuzzy laws
    relay = "every joint" if smc_wins == n else f"{smc_wins} of {n} joints"
    return (
        console(command, text)
        + "\n\n"
        + f"AFSMC's IAE is {span(gain, '.2g')} % below FSMC's on {where}. SMC's relay tracks better "
        f"than the fuzzy laws on {relay} (FSMC's IAE is {span(better, '.2g')} times SMC's) and pays "
        f"with {span(relay_chattering, factor)} times FSMC's chattering."
    )


def _page_code(page: str, before: str) -> str:
    """The last ```python block of ``page`` that comes before the block ``before``."""
    text = (DOCS / page).read_text(encoding="utf-8")
    head = text[: text.index(f"<!-- generated: {before} -->")]
    return re.findall(r"```python\n(.*?)```", head, re.S)[-1]


def python_panda() -> str:
    """The output of byo_robot.md's Python example, and what the design it prints says."""
    namespace: dict[str, Any] = {}
    out = io.StringIO()
    with _in_scratch(), contextlib.redirect_stdout(out):
        exec(compile(_page_code("byo_robot.md", "python-panda"), "byo_robot.md", "exec"), namespace)
    plan, robot = namespace["plan"], namespace["robot"]
    groups = {}
    for effort in sorted(set(robot.effort_limit), reverse=True):
        joints = [j for j, e in enumerate(robot.effort_limit) if e == effort]
        low = min(plan.kf_low[j] for j in joints)
        high = max(plan.kf_high[j] for j in joints)
        groups[effort] = f"{low:.2g}–{high:.2g} N·m on the {len(joints)} joints of {effort:g} N·m"
    return (
        "```text\n" + out.getvalue().rstrip("\n") + "\n```\n\n"
        f"The motion is shrunk to {span([100 * a for a in plan.amplitude], '.2g')} % of the paper's "
        "amplitude so that it uses at most half of each actuator; the supervisor's range is a share of "
        f"each joint's own budget ({'; '.join(groups.values())})."
    )


def matrix() -> str:
    """`afsmc matrix` (minutes): every robot, every controller, and its findings; its rows recorded."""
    from dataclasses import asdict

    from afsmc.experiments.robot_matrix import matrix_text, robot_matrix
    from afsmc.model.uncertainty_set import UncertaintySet

    rows = robot_matrix(uncertainty=UncertaintySet())  # as `afsmc matrix` runs it
    records = [{**asdict(r), "late_error": [float(x) for x in r.late_error]} for r in rows]
    MATRIX_ROWS.write_text(json.dumps(records, indent=1) + "\n", encoding="utf-8")
    return matrix_text(read_matrix_rows())


def read_matrix_rows() -> list[Any]:
    """The recorded rows of the robot matrix (docs/data/robot_matrix.json)."""
    import numpy as np

    from afsmc.experiments.robot_matrix import MatrixRow

    records = json.loads(MATRIX_ROWS.read_text(encoding="utf-8"))
    return [MatrixRow(**{**r, "late_error": np.array(r["late_error"], dtype=float)}) for r in records]


def campaign_rows(table: Any) -> list[dict[str, Any]]:
    """The rows of a campaign's table, with the columns the docs keep."""
    return [{k: row[k] for k in CAMPAIGN_COLUMNS} for row in table.sorted().rows()]


def read_campaign_rows(path: Path = CAMPAIGN_ROWS) -> Any:
    """The recorded rows as a campaign table."""
    import numpy as np

    from afsmc.experiments.campaign.storage import ResultTable

    with path.open(newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    columns = {
        "run": np.array([int(r["run"]) for r in rows]),
        "sample": np.array([int(r["sample"]) for r in rows]),
        "controller": np.array([r["controller"] for r in rows]),
        "status": np.array([r["status"] for r in rows]),
    }
    for name in CAMPAIGN_COLUMNS[4:]:
        columns[name] = np.array([float(r[name]) for r in rows])
    return ResultTable(columns)


def campaign_text(table: Any) -> str:
    """The example campaign's summary table and what it says, from its rows."""
    import numpy as np

    from afsmc.experiments.campaign.summary import format_summary, summarize

    summaries = {s.controller: s for s in summarize(table)}
    names = table["controller"]
    ok = table["status"] == "ok"
    diverged = int(np.sum(table["status"] == "diverged"))

    def values(controller: str, metric: str) -> Any:
        return table[metric][(names == controller) & ok].astype(float)

    smc_chattering = values("smc", "chattering")
    fold = [summaries["smc"].stats["iae"].mean / summaries[c].stats["iae"].mean for c in ("fsmc", "afsmc")]
    change = 100 * (summaries["afsmc"].stats["iae"].mean / summaries["fsmc"].stats["iae"].mean - 1)
    median = {c: summaries[c].stats["chattering"].median for c in ("fsmc", "afsmc")}
    worst = {c: float(values(c, "chattering").max()) for c in ("fsmc", "afsmc")}
    wilder = max(worst, key=worst.__getitem__)
    lines = [
        f"{len(table)} runs ({len(table) // 3} samples x 3 controllers), {diverged} diverged.",
        "",
        "```text",
        format_summary(list(summaries.values())),
        "```",
        "",
        f"- SMC's switching term gives {span(list(smc_chattering), '.3g')} N·m/s of torque variation "
        f"over the samples; the fuzzy reaching laws take the mean IAE down {span(fold, '.3g')}-fold.",
        f"- AFSMC's mean IAE is {abs(change):.2g} % {'below' if change < 0 else 'above'} FSMC's, for "
        f"{median['afsmc'] / median['fsmc']:.2g} times its median chattering ({median['afsmc']:.3g} "
        f"against {median['fsmc']:.3g} N·m/s); the most chattering run, {worst[wilder]:.3g} N·m/s, is "
        f"{wilder.upper()}'s (the worst run of each is replayed by the commands `sweep` prints).",
    ]
    return "\n".join(lines)


def campaign() -> str:
    """Run the example campaign (minutes), record its rows and figure, and summarize it."""
    from afsmc.experiments.campaign import load_config, run_campaign
    from afsmc.experiments.campaign.plots import save_summary_plot

    config = load_config(ROOT / "examples" / "campaign_tracking.toml")
    with _in_scratch() as folder:
        outcome = run_campaign(config, output=folder / "tracking.parquet", progress=sys.stderr)
    rows = campaign_rows(outcome.table)
    CAMPAIGN_ROWS.parent.mkdir(exist_ok=True)
    with CAMPAIGN_ROWS.open("w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, CAMPAIGN_COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows({k: repr(v) if isinstance(v, float) else v for k, v in r.items()} for r in rows)
    recorded = read_campaign_rows()
    save_summary_plot(recorded, CAMPAIGN_FIGURE, title=config.name)
    return campaign_text(recorded)


def wild() -> str:
    """The wild-URDF set (tests/data/wild), each file run as `afsmc run --robot FILE` runs it (4 s)."""
    sys.path.insert(0, str(ROOT / "tests"))
    try:
        import wild_set
    finally:
        sys.path.remove(str(ROOT / "tests"))
    from afsmc.design.paper import get_scenario

    duration = get_scenario("tracking").duration
    return wild_set.markdown([wild_set.evaluate(entry, duration) for entry in wild_set.entries()])


def robot_inertia() -> str:
    """robot.md's inertia at q = 0: what its Python example prints, and the whole B(0)."""
    return docs_reference.robot_inertia(_page_code("robot.md", "robot-inertia"))


def options_table() -> str:
    """The options table: which option applies to which command, controller and design."""
    from afsmc.cli import build_parser
    from afsmc.cli.option_table import markdown

    return markdown(build_parser())


def results(text: Callable[[dict[str, Any]], str]) -> Callable[[], str]:
    """A block of results.md: ``text`` of the recorded runs of `afsmc reproduce` (docs_results.py)."""

    def produce() -> str:
        return text(docs_results.load())

    return produce


def _results_blocks() -> dict[str, Block]:
    import docs_results_text as text

    return {
        "table-3": Block("results.md", results(lambda data: text.paper_text(data, "tracking"))),
        "table-4": Block("results.md", results(lambda data: text.paper_text(data, "pick-place"))),
        "frontier-setup": Block("results.md", results(text.setup_text)),
        "frontier": Block("results.md", results(text.frontier_tables)),
        "frontier-findings": Block("results.md", results(text.frontier_findings)),
        "realistic": Block("results.md", results(text.realistic_text)),
        "gain-spread": Block("decisions.md", results(text.gain_spread)),
    }


BLOCKS: dict[str, Block] = {
    "options-table": Block("cli.md", options_table),
    "run-ur5": Block("cli.md", run_ur5),
    "compare-json": Block("cli.md", compare_json),
    "design-ur5": Block("cli.md", design("ur5", 3)),
    "design-failure": Block("verification.md", design_failure),
    "robots": Block("byo_robot.md", robots),
    "design-panda": Block("byo_robot.md", design("panda", 1)),
    "compare-ur5": Block("byo_robot.md", compare_ur5),
    "python-panda": Block("byo_robot.md", python_panda),
    "matrix": Block("byo_robot.md", matrix, slow=True),
    "campaign": Block("campaigns.md", campaign, slow=True),
    "wild": Block("byo_robot.md", wild, slow=True),
    "robot-inertia": Block("robot.md", robot_inertia),
    "robot-magnitudes": Block("robot.md", docs_reference.robot_magnitudes),
    "defuzzifiers": Block("fuzzy.md", docs_reference.defuzzifiers),
    "explain-supervisor": Block("fuzzy.md", shown("afsmc fis explain supervisor --input 0.004 -0.002")),
    "explain-gap": Block(
        "fuzzy.md", shown("afsmc fis explain tests/data/layouts/gap_service.fis --input 5 2", errors=True)
    ),
    "frontier-plants": Block("decisions.md", docs_record.frontier_plants),
    "bench-plants": Block("simulation.md", docs_bench.plant_speed),
    "bench-fuzzy": Block("fuzzy.md", docs_bench.fuzzy_speed),
    "bench-export": Block("deploy.md", docs_bench.export_speed),
    "bench-robots": Block("performance.md", docs_bench.robots_speed),
    "bench-rivals": Block("performance.md", docs_bench.rivals_speed),
    "bench-campaign": Block("performance.md", docs_bench.campaign_speed),
    "bench-cli": Block("performance.md", docs_bench.cli_speed),
    "bench-metrics": Block("performance.md", lambda: docs_record.verbatim("bench-metrics")),
    "bench-certificate": Block("performance.md", lambda: docs_record.verbatim("bench-certificate")),
    "falsify-ur5": Block("verification.md", lambda: docs_record.verbatim("falsify-ur5")),
    "leaderboard-run": Block("leaderboard.md", docs_record.leaderboard_run),
    "leaderboard-indices": Block("leaderboard.md", docs_record.leaderboard_indices),
    **_results_blocks(),
}

# ------------------------------------------------------------------------------------ the pages


def _pattern(name: str) -> re.Pattern[str]:
    return re.compile(
        rf"(<!-- generated: {re.escape(name)} -->\n)(.*?)(\n<!-- end generated: {re.escape(name)} -->)", re.S
    )


def page_block(name: str) -> str:
    """The text of block ``name`` as its page has it now."""
    block = BLOCKS[name]
    match = _pattern(name).search((DOCS / block.page).read_text(encoding="utf-8"))
    if match is None:
        raise KeyError(f"{block.page} has no generated block {name!r}")
    return match.group(2)


def write_block(name: str, text: str) -> None:
    """Put ``text`` in place of block ``name`` in its page."""
    path = DOCS / BLOCKS[name].page
    page = path.read_text(encoding="utf-8")
    if not _pattern(name).search(page):
        raise KeyError(f"{path.name} has no generated block {name!r}")
    path.write_text(_pattern(name).sub(lambda m: m.group(1) + text + m.group(3), page), encoding="utf-8")


def stale(names: list[str]) -> list[str]:
    """The blocks among ``names`` whose page text differs from a fresh run of their command."""
    return [name for name in names if masked(BLOCKS[name].produce()) != masked(page_block(name))]


def main(argv: list[str]) -> int:
    check = "--check" in argv
    names = [a for a in argv if a != "--check"] or [n for n, b in BLOCKS.items() if not (check and b.slow)]
    unknown = [n for n in names if n not in BLOCKS]
    if unknown:
        print(f"unknown blocks: {', '.join(unknown)}; known: {', '.join(BLOCKS)}", file=sys.stderr)
        return 2
    if check:
        old = stale(names)
        for name in old:
            print(f"{BLOCKS[name].page}: block {name} is stale (python docs_blocks.py {name})")
        return 1 if old else 0
    for name in names:
        print(f"generating {name} ({BLOCKS[name].page})", file=sys.stderr, flush=True)
        write_block(name, BLOCKS[name].produce())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
