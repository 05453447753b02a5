"""The command line beside the library: `afsmc run`, in this process and as a subprocess, and `run_scenario`.

Run with ``python benchmarks/cli.py``; ``--quick`` is a smoke test.

The same run (AFSMC on the tracking scenario, dt = 1e-4 s, the robot's defaults) goes
seven ways, alternating in each round (order rotated):

- ``API``: ``afsmc.run_scenario(...)`` in this process (imported, numba's cache loaded);
- ``API, again``: the same call again, a path of its own, so that the pair of the same work shows
  how far the machine alone spreads a ratio's rounds;
- ``API + metrics``: the same, then ``compute_metrics`` of its result: the numbers the CLI
  prints and writes, so the work of the CLI but for its files;
- ``CLI, this process``: ``afsmc.cli.main(["run", "--robot", R, ...])`` in this process: the
  command's whole work (request, certificate, run, metrics, files, figure) under the API's
  conditions;
- ``CLI``: ``afsmc run --robot R --duration D --out DIR --quiet`` in a subprocess, the real
  command with its defaults (1 kHz log, compressed .npz, .json, the figure);
- ``API, new process``: ``python -c "import afsmc; afsmc.run_scenario(...)"`` in a subprocess;
- ``API, new process, huge pages``: the same with ``NUMPY_MADVISE_HUGEPAGE=1``, numpy's huge pages
  for the run's arrays as before afsmc asked for small ones (:mod:`afsmc.core.memory`).

Each at a short and a long duration (4 s and 124 s, five rounds), then the pieces of the command
per simulated second, the pieces of one 12 s run on the realistic loop (1 kHz, observer, where
the certificate is the sampled loop's model over every period), and one default 12 s ur5 run
through the CLI whose files are weighed. Each path is timed twice over: wall seconds, the
real-time factor a user sees, and CPU seconds (of this process's threads for the API and the
command in it, of the child for a subprocess: ``resource.getrusage``), the work done. They part
where the command works in threads: it certifies its design beside the run, computes its metrics
and writes its files beside the figure, so its wall time is below its CPU time on a machine of
two cores or more. CPU time is what the machine's other load moves least (on a loaded 2-core
machine the subprocesses' wall times scatter by seconds). The marginal real-time factor,
(long − short) / (time of the long run − that of the short one), is the one the other
benchmarks report: what each simulated second costs, setup left out. The whole-run factor of
the long run (long / its time) includes the start of Python, the imports and the design. The
verdicts are the issue's: the CLI reaches at least 0.8 of the API's real-time factor (on wall
time, and on CPU time), and a 12 s ur5 run writes at most 5 MB by default. The first is judged on the pairs of
:data:`COMPARED`, each under one condition, and on the spread of its rounds (:func:`verdict`): a
subprocess's time moves by tenths of a second with the load, as much as 30 simulated seconds
cost, so one round can decide a median.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from timing import QUICK, median_ratio, settings_from_command_line

import afsmc
from afsmc.analysis.metrics import CUTOFF, _high_fraction, at_log_rate, compute_metrics
from afsmc.analysis.plotting import plot_overview
from afsmc.cli import build_parser
from afsmc.cli import main as afsmc_main
from afsmc.cli.run_options import request_from_arguments
from afsmc.cli.simulation import _certificate, _log_rate  # the command's own steps, timed one by one
from afsmc.core.files import write_figure
from afsmc.core.memory import NUMPY_SWITCH, small_pages
from afsmc.model.registry import load_robot
from afsmc.simulation.result import SimulationResult

ROBOTS = ("planar_3dof", "ur5")
#: The short and long durations [s] of the timed runs, and rounds. 120 s apart: the figure's time,
#: almost all fixed, scatters by a tenth of a second from one run to the next, as much as 10
#: simulated seconds of planar_3dof cost, and the machine's speed moves by half over a second or
#: two (60 s apart, a planar_3dof round's ratio ranged over 0.5-1.4; 30 s apart left most verdicts
#: unsettled). Not 2 s: a run of at most LOOP_STEPS control periods is certified on the sampled
#: loop's model, a loop over every period (about 1.3 s of CPU against 0.1 s at 4 s), which would
#: make the CLI's marginal cost negative.
DURATIONS, QUICK_DURATIONS, ROUNDS = (4.0, 124.0), (0.1, 0.5), 5
#: The run whose files are weighed: the issue's 12 s ur5 run, with run's defaults [s].
WEIGHED = 12.0
#: The library call in a new process with numpy's huge pages (``NUMPY_MADVISE_HUGEPAGE=1``).
HUGE_PAGES = "API, new process, huge pages"
#: The library call again, timed as a path of its own: the same work twice.
AGAIN = "API, again"
PATHS = ("API", AGAIN, "API + metrics", "CLI, this process", "CLI", "API, new process", HUGE_PAGES)
#: The pieces of ``afsmc run`` whose cost grows with the run, timed one by one (:func:`piece_times`,
#: with the figure, a fixed cost, after them): what each simulated second costs in each shows where
#: the command's time goes beyond the library call's (``run``).
PIECES = ("certificate", "run", "metrics and thinning", "save")
#: The part of "metrics and thinning" timed again on its own (:func:`piece_times`): the spectra of
#: the high-frequency fractions, whose FFTs of every full-rate sample are most of it.
SPECTRA = "of it, spectra"
#: The realistic loop of the design's docs (1 kHz, a 16-bit encoder, one period of delay, the
#: observer) and the runs measured on it whole (:func:`print_realistic`).
REALISTIC: tuple[str, ...] = (
    *("--control-dt", "1e-3", "--dt", "1e-3", "--noise-q", "1e-5"),
    *("--quantization", "9.587379924285257e-05", "--delay", "1", "--velocity", "observer"),
)
REALISTIC_RUNS = (("planar_3dof", "tracking"), ("planar_3dof", "pick-place"), ("ur5", "tracking"))
#: The verdicts' pairs, each measured under the same conditions: the command's main() beside the
#: library call in this warm process, and the command beside the library call each in a new process.
#: (The command in a new process against the library in this one would add the start of a process,
#: its first touch of every page of the run's log, to one side only.)
COMPARED = (("CLI, this process", "API"), ("CLI", "API, new process"))
#: The pair of the same work (:data:`AGAIN`): how far the machine alone spreads a ratio's rounds.
SAME_WORK = (AGAIN, "API")
#: Targets: CLI real-time factor over the API's, and bytes a default 12 s ur5 run writes.
RATIO_TARGET, BYTES_TARGET = 0.8, 5e6
#: The library call of the ``API, new process`` path.
SCRIPT = "import afsmc\nfrom afsmc.model.registry import load_robot\n" + (
    "afsmc.run_scenario('tracking', 'afsmc', load_robot({robot!r}), duration={duration!r})"
)


def command_line() -> list[str]:
    """The ``afsmc`` command of this interpreter's environment."""
    script = Path(sys.executable).with_name("afsmc")
    if not script.exists():
        raise SystemExit(f"no afsmc command beside {sys.executable}: install afsmc (pip install -e .)")
    return [str(script)]


#: The clocks each path is timed on: wall (the real-time factor a user sees) and CPU (the work).
CLOCKS = ("wall", "CPU")


def quietly(argv: list[str], env: dict[str, str] | None = None) -> None:
    """Run ``argv`` (in this environment updated with ``env``); its output is shown only if it
    fails (each run's warnings would fill the tables)."""
    environment = None if env is None else {**os.environ, **env}
    done = subprocess.run(argv, capture_output=True, text=True, check=False, env=environment)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} exited {done.returncode}:\n{done.stderr}")


def runner(path: str, robot: str, out: Path) -> Callable[[float], tuple[float, float]]:
    """A function that runs ``path`` for a duration [s] and returns its wall and CPU times [s]."""
    model = load_robot(robot)

    def api(duration: float) -> tuple[float, float]:
        start, cpu = time.perf_counter(), time.process_time()
        result = afsmc.run_scenario("tracking", "afsmc", model, duration=duration)
        if path == "API + metrics":
            afsmc.compute_metrics(result)
        times = time.perf_counter() - start, time.process_time() - cpu
        if result.status != "ok" or result.info["engine"] != "fast":
            raise RuntimeError(f"the API run ended {result.status} on the {result.info['engine']} engine")
        return times

    def process(argv: list[str], env: dict[str, str] | None = None) -> tuple[float, float]:
        before, start = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
        quietly(argv, env)
        wall, after = time.perf_counter() - start, resource.getrusage(resource.RUSAGE_CHILDREN)
        return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)

    def command(duration: float) -> tuple[float, float]:
        argv = ["run", "--robot", robot, "--out", str(out), "--quiet", "--duration", repr(duration)]
        start, cpu = time.perf_counter(), time.process_time()
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            code = afsmc_main(argv)
        times = time.perf_counter() - start, time.process_time() - cpu
        if code != 0:
            raise RuntimeError(f"afsmc {' '.join(argv)} exited {code}")
        return times

    if path.startswith("API") and "process" not in path:
        return api
    if path == "CLI, this process":
        return command
    if path == "CLI":
        base = [*command_line(), "run", "--robot", robot, "--out", str(out), "--quiet"]
        return lambda duration: process([*base, "--duration", repr(duration)])
    env = {NUMPY_SWITCH: "1"} if path == HUGE_PAGES else None
    return lambda duration: process(
        [sys.executable, "-c", SCRIPT.format(robot=robot, duration=duration)], env
    )


def print_rates(
    timed: dict[tuple[str, str, float], list[tuple[float, float]]],
    clock: str,
    short: float,
    long: float,
    rounds: int,
) -> tuple[dict[tuple[str, str], list[float]], dict[tuple[str, str], float]]:
    """The table of every robot and path on ``clock``'s time (one of :data:`CLOCKS`); returns each
    compared pair's ratio per round (:data:`COMPARED` and :data:`SAME_WORK`, by the first path of
    the pair) and each path's median ratio to the API."""
    at = CLOCKS.index(clock)
    print(
        f"\nAFSMC tracking, dt = 1e-4 s, {short:g} s and {long:g} s runs, "
        f"median of {rounds} rounds ({clock} time)"
    )
    header = f"{'marginal RTF':>13} {'vs API':>7} {'whole-run RTF':>14} {'vs API':>7}"
    print(f"   {'robot':<12} {'path':<29} {header}")
    ratios, rounds_of = {}, {}
    for robot in ROBOTS:
        marginal, whole = {}, {}
        for path in PATHS:
            pairs = zip(timed[robot, path, short], timed[robot, path, long], strict=True)
            marginal[path] = [(b[at] - a[at]) / (long - short) for a, b in pairs]
            whole[path] = [w[at] / long for w in timed[robot, path, long]]
        for cli, api in (*COMPARED, SAME_WORK):
            rounds_of[robot, cli] = [a / b for a, b in zip(marginal[api], marginal[cli], strict=True)]
        for path in PATHS:
            ratios[robot, path] = median_ratio(marginal["API"], marginal[path])
            rtf, whole_rtf = (1.0 / statistics.median(x[path]) for x in (marginal, whole))
            whole_ratio = median_ratio(whole["API"], whole[path])
            print(
                f"   {robot:<12} {path:<29} {rtf:>12.1f}x {ratios[robot, path]:>6.2f}x "
                f"{whole_rtf:>13.1f}x {whole_ratio:>6.2f}x"
            )
    return rounds_of, ratios


@small_pages()  # as the command makes its arrays
def piece_times(
    robot: str, duration: float, out: Path, options: tuple[str, ...] = ()
) -> tuple[dict[str, float], SimulationResult, SimulationResult]:
    """CPU time [s] of each piece of ``afsmc run`` (:data:`PIECES`, one after another: the command
    does the certificate beside the run, and the metrics and save beside the figure) for one
    run of ``duration`` [s] with the command's defaults and ``options``, in this process; and the
    run's full-rate and logged results."""
    args = build_parser().parse_args(["run", "--robot", robot, "--duration", repr(duration), *options])
    request = request_from_arguments(args)
    log_rate = _log_rate(args.log_rate)
    times, start = {}, time.process_time()

    def lap(piece: str) -> None:
        nonlocal start
        now = time.process_time()
        times[piece], start = now - start, now

    _certificate(request, request.controller)
    lap("certificate")
    full = request.run(None)
    lap("run")
    compute_metrics(result := at_log_rate(full, log_rate))
    lap("metrics and thinning")
    result.save(out / "pieces.npz")
    lap("save")
    return times, full, result


@small_pages()
def figure_and_spectra(full: SimulationResult, result: SimulationResult, out: Path) -> dict[str, float]:
    """CPU time [s] of the command's figure of the logged ``result``, then of the full-rate spectra
    of ``full`` again on their own (:data:`SPECTRA`)."""
    start = time.process_time()
    write_figure(out / "pieces.png", plot_overview(result), close=True)
    figure = time.process_time() - start
    _high_fraction([full.tau, full.u_r], full, CUTOFF)  # what compute_metrics asks of the spectra
    return {"figure": figure, SPECTRA: time.process_time() - start - figure}


def _all_pieces(robot: str, duration: float, out: Path) -> dict[str, float]:
    """:func:`piece_times` of one run, with its figure's and spectra's (:func:`figure_and_spectra`)."""
    times, full, result = piece_times(robot, duration, out)
    return {**times, **figure_and_spectra(full, result, out)}


def print_pieces(short: float, long: float, rounds: int, out: Path) -> None:
    """The marginal cost of each piece of ``afsmc run`` per simulated second, the ratio to the library
    call that they leave (``run`` over their sum), the figure's time, which is almost all fixed, and
    the spectra's part of the metrics."""
    print(
        f"\nWhere `afsmc run` spends each simulated second (this process, CPU ms, median of {rounds} rounds)"
    )
    print(
        f"   {'robot':<12} " + " ".join(f"{p:>{max(len(p), 7)}}" for p in PIECES) + "  run / all  figure [s]"
        f"  {SPECTRA}"
    )
    for robot in ROBOTS:
        costs: dict[str, list[float]] = {piece: [] for piece in (*PIECES, SPECTRA, "figure")}
        piece_times(robot, short, out)  # warm-up
        for _ in range(rounds):
            first, second = (_all_pieces(robot, d, out) for d in (short, long))
            for piece in (*PIECES, SPECTRA):
                costs[piece].append(1e3 * (second[piece] - first[piece]) / (long - short))
            costs["figure"].append(second["figure"])
        median = {piece: statistics.median(values) for piece, values in costs.items()}
        share = median["run"] / sum(median[p] for p in PIECES)
        cells = " ".join(f"{median[p]:>{max(len(p), 7)}.2f}" for p in PIECES)
        spectra = f"{median[SPECTRA]:>{len(SPECTRA)}.2f}"
        print(f"   {robot:<12} {cells}  {share:>9.2f}  {median['figure']:>10.2f}  {spectra}")


def print_realistic(rounds: int, out: Path, duration: float) -> None:
    """The pieces of one run on the realistic loop (:data:`REALISTIC`), whole: its certificate is the
    sampled loop's model over every period, which does not cost per simulated second as the ideal
    loop's does, and is most of the command there."""
    print(f"\nOne {duration:g} s run on the realistic loop ({' '.join(REALISTIC)}), CPU s, best of {rounds}")
    print(
        f"   {'robot':<12} {'scenario':<11} "
        + " ".join(f"{p:>{max(len(p), 7)}}" for p in PIECES)
        + "  run / all"
    )
    for robot, scenario in REALISTIC_RUNS:
        options = ("--scenario", scenario, *REALISTIC)
        piece_times(robot, duration, out, options)  # warm-up
        best: dict[str, float] = {}
        for _ in range(rounds):
            for piece, cpu in piece_times(robot, duration, out, options)[0].items():
                best[piece] = min(best.get(piece, math.inf), cpu)
        cells = " ".join(f"{best[p]:>{max(len(p), 7)}.3f}" for p in PIECES)
        share = best["run"] / sum(best[p] for p in PIECES)
        print(f"   {robot:<12} {scenario:<11} {cells}  {share:>9.2f}")


def verdict(low: float, high: float, target: float) -> str:
    """``met`` when every round's ratio reaches ``target``, ``NOT met`` when none does, else
    ``unsettled``: on a shared machine one round's load can move a subprocess's CPU time by tens of
    per cent, and a median between the rounds would then decide by chance."""
    if low >= target:
        return "met"
    return "NOT met" if high < target else "unsettled (its rounds straddle the target)"


def written(folder: Path) -> int:
    """Bytes of the files in ``folder``."""
    return sum(f.stat().st_size for f in folder.iterdir() if f.is_file())


def main(argv: list[str] | None = None) -> None:
    """Measure every robot and path, print the tables and the verdicts."""
    settings = settings_from_command_line(
        "afsmc run (a subprocess) beside run_scenario (benchmarks/README.md).", "short runs, one round", argv
    )
    short, long = QUICK_DURATIONS if settings is QUICK else DURATIONS
    out = Path(tempfile.mkdtemp(prefix="afsmc-bench-cli-"))
    try:
        timed: dict[tuple[str, str, float], list[tuple[float, float]]] = {}
        runs = {(robot, path): runner(path, robot, out / robot) for robot in ROBOTS for path in PATHS}
        for run in runs.values():
            run(short)  # warm-up: numba's cache, the design's first calls
        keys = list(runs)
        rounds = 1 if settings is QUICK else ROUNDS
        for round_ in range(rounds):
            shift = round_ % len(keys)
            for key in keys[shift:] + keys[:shift]:
                for duration in (short, long):
                    timed.setdefault((*key, duration), []).append(runs[key](duration))
        spreads = {clock: print_rates(timed, clock, short, long, rounds) for clock in CLOCKS}
        print_pieces(short, long, rounds, out)
        print_realistic(rounds if settings is not QUICK else 1, out, short if settings is QUICK else WEIGHED)
        weighed = out / "weighed"
        duration = short if settings is QUICK else WEIGHED
        base = [*command_line(), "run", "--robot", "ur5", "--out", str(weighed), "--quiet"]
        quietly([*base, "--duration", repr(duration)])
        size = written(weighed)
        print(f"\nFiles of `afsmc run --robot ur5 --duration {duration:g}` (defaults): {size / 1e6:.2f} MB")
        for f in sorted(weighed.iterdir()):
            print(f"   {f.name:<28} {f.stat().st_size / 1e6:>6.2f} MB")
        print("\nVerdicts" + (" (a --quick smoke test: none)" if settings is QUICK else ""))
        if settings is not QUICK:
            for clock, (rounds_of, ratios) in spreads.items():
                for robot in ROBOTS:
                    for cli, api in (*COMPARED, SAME_WORK):
                        spread = rounds_of[robot, cli]  # its median is median_ratio's
                        ratio, low, high = statistics.median(spread), min(spread), max(spread)
                        rounds_text = f"{ratio:.2f} (rounds {low:.2f}-{high:.2f}"
                        if (cli, api) == SAME_WORK:
                            print(
                                f"   {robot:<12} {cli} / {api}, on {clock} time: {rounds_text}; "
                                "the same work: the machine's spread)"
                            )
                            continue
                        print(
                            f"   {robot:<12} {cli} / {api}, marginal RTF on {clock} time: {rounds_text}; "
                            f">= {RATIO_TARGET:g}): {verdict(low, high, RATIO_TARGET)}"
                        )
                    same = ratios[robot, "CLI, this process"] / ratios[robot, "API + metrics"]
                    print(
                        f"   {robot:<12} CLI, this process / API + metrics, on {clock} time: {same:.2f} "
                        "(no target: equal work but the files)"
                    )
            met = "met" if size <= BYTES_TARGET else "NOT met"
            print(f"   a {WEIGHED:g} s ur5 run writes {size / 1e6:.2f} MB (<= {BYTES_TARGET / 1e6:g}): {met}")
    finally:
        shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    main()
