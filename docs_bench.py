"""What the docs say of the recorded benchmarks (docs/data/recorded/bench-*.txt): each block shows the
recording and the sentences read from it, so no figure in a page is typed by hand."""

from __future__ import annotations

import re

import docs_record
from afsmc.core.markdown import span

#: A time as benchmarks/fuzzy.py prints it, in seconds per unit.
_UNITS = {"s": 1.0, "ms": 1e-3, "µs": 1e-6, "ns": 1e-9}


def _seconds(value: str, unit: str) -> float:
    return float(value) * _UNITS[unit]


def _duration(seconds: float) -> str:
    if seconds >= 120:
        return f"about {seconds / 60:.0f} minutes"
    return f"{seconds:.3g} s" if seconds >= 1 else f"{seconds * 1e3:.3g} ms"


def fuzzy_speed() -> str:
    """fuzzy.md's speed section: the recorded benchmark, its targets, and what AFSMC's step costs."""
    _, text = docs_record.load("bench-fuzzy")
    targets = re.findall(r"^ {3}(.+?) {2,}.*>= ([0-9]+)x (met|NOT met)$", text, re.M)
    missed = [label for label, _, verdict in targets if verdict != "met"]
    row = r"(?m)^ {3}reaching, 1 point, center-average \(compiled grid\)"
    times = _find(row + r" +([0-9.]+) (\S+) +([0-9.]+) (\S+) ", text, "bench-fuzzy")
    ours, theirs = _seconds(*times[:2]), _seconds(*times[2:])
    evaluations = 2 * 3 * 10_000  # a reaching law and a supervisor per joint, 3 joints, 10 kHz
    verdict = (
        f"all {len(targets)} of the benchmark's targets are met"
        if not missed
        else f"{len(targets) - len(missed)} of its {len(targets)} targets are met (not: {'; '.join(missed)})"
    )
    return (
        f"{docs_record.verbatim('bench-fuzzy')}\n\n"
        f"In this recording {verdict}. An AFSMC step of a 3-joint arm evaluates "
        f"six fuzzy systems; at 10 kHz that is {evaluations} evaluations per simulated second: "
        f"{_duration(evaluations * theirs)} with scikit-fuzzy, {_duration(evaluations * ours)} with the "
        "compiled grid (the reaching law's one-point times above)."
    )


def plant_speed() -> str:
    """simulation.md's benchmark: the recorded plant steps and the ratios read from them."""
    _, text = docs_record.load("bench-plants")
    ratios: dict[str, list[float]] = {"mujoco": [], "mujoco native": []}
    for plant, ratio in re.findall(r"^ {3}\S+ +(mujoco native|mujoco) +[0-9.]+ +([0-9.]+)$", text, re.M):
        ratios[plant].append(float(ratio))
    return (
        f"{docs_record.verbatim('bench-plants')}\n\n"
        f"In this recording a MuJoCo step (`mj_forward` and afsmc's Euler "
        f"step) costs {span(ratios['mujoco'], '.2f')} times a Pinocchio step, and `mj_step` "
        f"{span(ratios['mujoco native'], '.2f')} times."
    )


def _find(pattern: str, text: str, name: str) -> tuple[str, ...]:
    found = re.search(pattern, text)
    if found is None:
        raise ValueError(f"{name}: no line matches {pattern!r}")
    return found.groups()


def export_speed() -> str:
    """deploy.md's measurement: the recorded export benchmark and what its two parts say."""
    _, text = docs_record.load("bench-export")
    ratio, met = _find(
        r"panda's C step <= 1 pinocchio\.rnea call: ([0-9.]+), (met|NOT met)", text, "bench-export"
    )
    cycles, misses, share, late = _find(
        r"(\d+) cycles, (\d+) deadline misses \(([0-9.]+) %[^)]*\), (\d+) late", text, "bench-export"
    )
    (where,) = _find(r"\((within|outside)[^()]*the certificate's bound", text, "bench-export")
    verdict = "met" if float(share) <= 0.1 else "not met"
    tracked = (
        "it tracked within the certificate's bound"
        if where == "within"
        else "its error left the certificate's bound"
    )
    return (
        f"{docs_record.verbatim('bench-export')}\n\n"
        f"On that run the C step of panda's AFSMC cost {ratio} "
        f"`pinocchio.rnea` calls from Python on the same model (target ≤ 1: {met}); the loop missed "
        f"{misses} of {cycles} deadlines ({share} %, target ≤ 0.1 %: {verdict}), the robot's state came "
        f"late {late} times, and {tracked}."
    )


def _rows(pattern: str, text: str, name: str) -> list[tuple[str, ...]]:
    rows = re.findall(pattern, text, re.M)
    if not rows:
        raise ValueError(f"{name}: no line matches {pattern!r}")
    return rows


def _verdict(verdicts: list[str]) -> str:
    met = sum(v == "met" for v in verdicts)
    if met in (0, len(verdicts)):
        return "met on every robot" if met else "not met on any robot"
    return f"met on {met} of {len(verdicts)} robots"


def robots_speed() -> str:
    """performance.md's engines: the recorded real-time factors and issue 28's targets on them."""
    _, text = docs_record.load("bench-robots")
    rows = _rows(
        r"^ {3}(\S+)(?: \(\d+ of \d+\))? +[0-9.]+x +[0-9.]+x +([0-9.]+)x +([0-9.]+)x +>= \d+ +(?:met|NOT met)"
        r" +([0-9.]+)x +>= (\d+) +(met|NOT met)$",
        text,
        "bench-robots",
    )
    figures = ", ".join(
        f"{normalized}× on {robot} ({fast}× measured)" for robot, fast, _, normalized, *_ in rows
    )
    targets = ", ".join(f"≥ {target}× on {robot}" for robot, *_, target, _ in rows)
    faster = span([float(row[2]) for row in rows], ".1f")
    return (
        f"{docs_record.verbatim('bench-robots')}\n\n"
        f"In this recording AFSMC tracking at dt = 1e-4 s through the "
        f"API runs at {figures}, normalized to 0.59 µs per `pinocchio.rnea` call; issue 28's targets "
        f"({targets}) are {_verdict([row[-1] for row in rows])}. The compiled loop on the generated C is "
        f"{faster} times as fast as the same kernels calling Pinocchio from Python."
    )


def rivals_speed() -> str:
    """performance.md's comparison: afsmc against a MuJoCo Python loop and Drake's diagram, recorded."""
    _, text = docs_record.load("bench-rivals")
    rows = _rows(r"^ {3}(\S+) +(mujoco|drake) +[0-9.]+x +[0-9.]+x +([0-9.]+)x +(\S+)$", text, "bench-rivals")
    errors = set(re.findall(r"^ {3}\S+ +\w+ +[0-9.]+x +[0-9.]+x +(?:[0-9.]+x +)?(\S+)$", text, re.M))
    ratios = {tool: [f"{r[2]}× ({r[0]})" for r in rows if r[1] == tool] for tool in ("mujoco", "drake")}
    parts = [f"{' and '.join(ratios[t])} faster than {label}" for t, label in _RIVALS.items() if ratios[t]]
    same = (
        "with the same late tracking error to the digits printed"
        if len(errors) == 1
        else "with late tracking errors that differ (see the last column)"
    )
    return f"{docs_record.verbatim('bench-rivals')}\n\nIn this recording afsmc is {'; '.join(parts)}, {same}."


#: The other tools of benchmarks/rivals.py, as the docs name them.
_RIVALS = {"mujoco": "a MuJoCo Python loop", "drake": "Drake's `InverseDynamicsController` diagram"}


def campaign_speed() -> str:
    """performance.md's campaigns: the recorded throughput of each path and its verdicts."""
    _, text = docs_record.load("bench-campaign")
    verdicts = _rows(
        r"^(lockstep, this process|Dask, 1 worker, CPU): ([0-9.]+) sim s per core s "
        r"\(target >= 25: (met|NOT met)\); "
        r"([0-9.]+) at 0.59 µs per rnea \(compiled-dynamics target >= 100: (met|not yet)\)$",
        text,
        "bench-campaign",
    )
    said = "; ".join(
        f"{_PATHS[path]}, {measured} simulated seconds per core-second ({normalized} at 0.59 µs per rnea "
        f"call; issue 28's target ≥ 100: {'met' if verdict == 'met' else 'not met'})"
        for path, measured, _, normalized, verdict in verdicts
    )
    return f"{docs_record.verbatim('bench-campaign')}\n\nIn this recording a campaign does, {said}."


#: benchmarks/campaign.py's paths, as the docs name them.
_PATHS = {
    "lockstep, this process": "in lockstep in one process",
    "Dask, 1 worker, CPU": "on Dask with one worker (CPU time)",
}


def cli_speed() -> str:
    """performance.md's command line: the recorded CLI against the API, on wall and on CPU time, and
    what a run writes."""
    _, text = docs_record.load("bench-cli")
    ratios = _rows(
        r"^ {3}(\S+) +(CLI(?:, this process)? / API(?:, new process)?), marginal RTF on (wall|CPU) time: "
        r"([0-9.]+) \(rounds (-?[0-9.]+)-([0-9.]+); >= ([0-9.]+)\): (met|NOT met|unsettled) ?.*$",
        text,
        "bench-cli",
    )
    (size, met) = _find(r"a 12 s ur5 run writes ([0-9.]+) MB \(<= 5\): (met|NOT met)", text, "bench-cli")
    target = ratios[0][6]
    words = {"met": "met", "NOT met": "not met", "unsettled": "unsettled, its rounds on both sides"}
    clocks = []
    for clock in ("wall", "CPU"):
        rows = [r for r in ratios if r[2] == clock]
        said = "; ".join(f"{r[3]} on {r[0]} ({r[1]}, rounds {r[4]} to {r[5]})" for r in rows)
        verdicts = {word: [f"{r[0]} ({r[1]})" for r in rows if r[7] == key] for key, word in words.items()}
        judged = "; ".join(f"{word} on {', '.join(pairs)}" for word, pairs in verdicts.items() if pairs)
        clocks.append(f"on {clock} time {said} (issue 28's target ≥ {target}: {judged})")
    return (
        f"{docs_record.verbatim('bench-cli')}\n\n"
        f"In this recording `afsmc run`'s marginal real-time factor is, as a share of the API's, "
        f"{'; and '.join(clocks)}; a default 12 s ur5 run writes {size} MB (≤ 5 MB: {met.lower()})."
    )
