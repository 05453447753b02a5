"""Leaderboard configuration: a TOML file (or the defaults), validated once, into a frozen value.

Tables and their keys (see ``docs/leaderboard.md`` and ``examples/leaderboard.toml``)::

    [leaderboard]   name, controllers, robots, perturbations, points, seeds, trials, seed, tolerance
    [ranges.P]      low, high: the range of perturbation P (default: the protocol's)
    [scenario]      the nominal scenario (afsmc.experiments.campaign.scenario_table)
    [simulation]    dt, control_dt, integrator
    [execution]     scheduler, workers, batch_size, timeout
    [output]        folder

Every key is optional: an empty file is the default leaderboard (every controller on the
planar arm, ur5 and panda, every perturbation over its range). Unknown keys and bad values
are errors that name the key.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from afsmc.core.validation import MAX_RUNS, integer, positive_float, step_count
from afsmc.design.applicability import check_controllers
from afsmc.experiments.campaign.config import config_path, execution_settings, inputs_fingerprint, robot_spec
from afsmc.experiments.campaign.errors import ConfigError
from afsmc.experiments.campaign.scenario_table import scenario_from_table
from afsmc.experiments.campaign.settings import ExecutionSettings, SimulationSettings
from afsmc.experiments.campaign.toml_files import check_keys, load_file, name_list, reading, table
from afsmc.experiments.leaderboard.protocol import PERTURBATIONS, TOLERANCE
from afsmc.experiments.runner import CONTROLLERS

TABLES = ("leaderboard", "ranges", "scenario", "simulation", "execution", "output")
BOARD_KEYS = (
    "name",
    "controllers",
    "robots",
    "perturbations",
    "points",
    "seeds",
    "trials",
    "seed",
    "tolerance",
)
SIMULATION_KEYS = ("dt", "control_dt", "integrator")
#: The default robots.
ROBOTS = ("planar_3dof", "ur5", "panda")
#: The default nominal scenario: the paper's tracking task, 2 s (both steps of τ_d).
SCENARIO = {"base": "tracking", "duration": 2.0}
#: Points per range by default, and the physics step and nominal control period [s]: four
#: physics steps per control period (the smooth laws' settled errors are those of 0.1 ms
#: steps within 1 %, docs/leaderboard.md).
POINTS, DT, CONTROL_DT = 5, 2.5e-4, 1e-3
#: Seeds per point, and Optuna trials per controller and robot for the tuned track (0: none).
SEEDS, TRIALS = 3, 60
#: What ``--quick`` changes: two points per range and two seeds, 0.6 s runs (the first step of
#: τ_d), six trials.
QUICK_POINTS, QUICK_SEEDS, QUICK_TRIALS, QUICK_DURATION = 2, 2, 6, 0.6


@dataclass(frozen=True)
class LeaderboardConfig:
    """A validated leaderboard.

    Attributes:
        source: The file it was read from (``"<defaults>"`` without one).
        name: Its name.
        controllers, robots, perturbations: What is run, in the order of the tables.
        points: Points per range (the delay's range is whole samples: at most its length).
        ranges: Perturbation → (low, high).
        seeds: Runs per point, each with its own draw (protocol.draw).
        trials: Optuna trials per controller and robot of the tuned track (0: no tuned track).
        seed: Seed of the noise, the draws and the tuner.
        tolerance: Largest |e| of a joint over the second half of a run for it to pass, as a
            share of that joint's amplitude [-].
        scenario_table: The nominal ``[scenario]`` table.
        simulation: Physics step, nominal control period, integrator.
        execution: The cluster.
        folder: Where the results, the tables and the figures go.
    """

    source: str
    name: str
    controllers: tuple[str, ...]
    robots: tuple[str, ...]
    perturbations: tuple[str, ...]
    points: int
    ranges: dict[str, tuple[float, float]]
    seeds: int
    trials: int
    seed: int
    tolerance: float
    scenario_table: dict[str, Any]
    simulation: SimulationSettings
    execution: ExecutionSettings = ExecutionSettings()
    folder: str = "leaderboard"

    def result_inputs(self) -> dict[str, Any]:
        """Everything the rows depend on, as plain data (the tolerance only changes the scores)."""
        sim = self.simulation
        return {
            "scenario": self.scenario_table,
            "controllers": list(self.controllers),
            "robots": list(self.robots),
            "perturbations": list(self.perturbations),
            "points": self.points,
            "ranges": {k: list(v) for k, v in self.ranges.items()},
            "seeds": self.seeds,
            "trials": self.trials,
            "seed": self.seed,
            "simulation": {"dt": sim.dt, "control_dt": sim.control_dt, "integrator": sim.integrator},
        }

    def fingerprint(self) -> str:
        """Hash of :meth:`result_inputs`: equal fingerprints mean the same runs."""
        return inputs_fingerprint(self.result_inputs())

    def tuning_inputs(self) -> dict[str, Any]:
        """Everything the tuned track's trials depend on, as plain data."""
        inputs = self.result_inputs()
        return {k: inputs[k] for k in ("scenario", "controllers", "robots", "trials", "seed", "simulation")}

    @property
    def tracks(self) -> tuple[str, ...]:
        """``("designed", "tuned")``, or the designed track alone without trials."""
        return ("designed", "tuned") if self.trials else ("designed",)

    def quickened(self) -> LeaderboardConfig:
        """The same leaderboard with the ``QUICK_*`` points, seeds, trials and run length."""
        return replace(
            self,
            points=min(self.points, QUICK_POINTS),
            seeds=min(self.seeds, QUICK_SEEDS),
            trials=min(self.trials, QUICK_TRIALS),
            scenario_table={**self.scenario_table, "duration": QUICK_DURATION},
            folder=f"{self.folder}-quick",
        )


def load_config(path: str | Path | None = None) -> LeaderboardConfig:
    """Read and validate a leaderboard file; ``None`` gives the default leaderboard.

    Raises:
        ConfigError: Missing file, bad TOML, unknown keys or invalid values.
    """
    if path is None:
        return parse_config({}, "<defaults>", Path.cwd(), "leaderboard")
    return load_file(path, parse_config)


def parse_config(
    data: Mapping[str, Any], source: str = "<dict>", base_dir: Path | None = None, name: str = "leaderboard"
) -> LeaderboardConfig:
    """Validate a parsed leaderboard file (see the module docstring for its tables)."""
    check_keys(source, "", data, TABLES)
    board = table(source, data, "leaderboard")
    check_keys(source, "leaderboard", board, BOARD_KEYS)
    board_name = _text(source, "leaderboard.name", board.get("name", name))
    controllers = _names(source, "controllers", board.get("controllers", list(CONTROLLERS)), CONTROLLERS)
    perturbations = _names(
        source, "perturbations", board.get("perturbations", list(PERTURBATIONS)), tuple(PERTURBATIONS)
    )
    base_dir = base_dir or Path.cwd()
    robots = tuple(
        robot_spec(source, "leaderboard.robots", r, base_dir)
        for r in _names(source, "robots", board.get("robots", list(ROBOTS)), None)
    )
    with reading(source, "leaderboard"):
        points = integer("points", board.get("points", POINTS), minimum=1, maximum=MAX_RUNS)
        seeds = integer("seeds", board.get("seeds", SEEDS), minimum=1, maximum=MAX_RUNS)
        trials = integer("trials", board.get("trials", TRIALS), minimum=0, maximum=MAX_RUNS)
        seed = integer("seed", board.get("seed", 0), minimum=0)
        tolerance = positive_float("tolerance", board.get("tolerance", TOLERANCE))
    runs = len(robots) * len(perturbations) * points * seeds * len(controllers)
    if runs > MAX_RUNS:  # before a single range is laid out
        raise ConfigError(
            source,
            "leaderboard.points",
            f"must keep robots × perturbations × points × seeds × controllers at most {MAX_RUNS}; "
            f"got {points} points and {seeds} seeds "
            f"({runs} runs)",
        )
    scenario_table = {**SCENARIO, **table(source, data, "scenario")}
    scenario = scenario_from_table(scenario_table, source)
    with reading(source, "scenario"):  # a field no controller of the board reads changes nothing
        check_controllers(scenario, controllers, lambda f: f"scenario.{f}")
    ranges = _ranges(source, table(source, data, "ranges"), perturbations)
    simulation = _simulation(source, table(source, data, "simulation"))
    _check_steps(source, scenario.duration, simulation, ranges)
    return LeaderboardConfig(
        source=source,
        name=board_name,
        controllers=controllers,
        robots=robots,
        perturbations=perturbations,
        points=points,
        ranges=ranges,
        seeds=seeds,
        trials=trials,
        seed=seed,
        tolerance=tolerance,
        scenario_table=scenario_table,
        simulation=simulation,
        execution=execution_settings(source, table(source, data, "execution")),
        folder=_folder(source, table(source, data, "output"), base_dir, board_name),
    )


def _check_steps(
    source: str, duration: float, simulation: SimulationSettings, ranges: dict[str, tuple[float, float]]
) -> None:
    """Every run takes at least 10 and at most MAX_STEPS steps of dt and of its control period, as
    ``afsmc run`` requires (the longest period is the ``control_period`` range's top)."""
    period = simulation.control_dt or simulation.dt
    longest = period * ranges.get("control_period", (1.0, 1.0))[1]
    with reading(source, "scenario"):
        for step in (simulation.dt, period, longest):
            step_count(duration, step)


def _text(source: str, where: str, value: Any) -> str:
    if not isinstance(value, str) or not value:
        raise ConfigError(source, where, f"must be a non-empty string; got {value!r}")
    return value


def _names(source: str, key: str, value: Any, known: tuple[str, ...] | None) -> tuple[str, ...]:
    return name_list(source, f"leaderboard.{key}", key[:-1], value, known)


def _ranges(source: str, tables: dict[str, Any], used: tuple[str, ...]) -> dict[str, tuple[float, float]]:
    check_keys(source, "ranges", tables, tuple(PERTURBATIONS))
    unused = [name for name in tables if name not in used]
    if unused:  # a range of a perturbation the board does not apply would be ignored
        raise ConfigError(
            source,
            f"ranges.{unused[0]}",
            f"is the range of a perturbation the board does not apply (leaderboard.perturbations: "
            f"{', '.join(used)}); add it there or leave the range out",
        )
    ranges = {}
    for name in used:
        p = PERTURBATIONS[name]
        spec = tables.get(name, {})
        where = f"ranges.{name}"
        if not isinstance(spec, Mapping):
            raise ConfigError(source, where, f"must be a table {{ low, high }}; got {spec!r}")
        check_keys(source, where, spec, ("low", "high"))
        low, high = spec.get("low", p.low), spec.get("high", p.high)
        for key, value in (("low", low), ("high", high)):
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ConfigError(source, f"{where}.{key}", f"must be a number; got {value!r}")
        with reading(source, where):
            p.check_range(float(low), float(high))
        ranges[name] = (float(low), float(high))
    return ranges


def _simulation(source: str, values: dict[str, Any]) -> SimulationSettings:
    check_keys(source, "simulation", values, SIMULATION_KEYS)
    with reading(source, "simulation"):
        return SimulationSettings(
            dt=values.get("dt", DT),
            control_dt=values.get("control_dt", CONTROL_DT),
            integrator=values.get("integrator", "euler"),
        )


def _folder(source: str, values: dict[str, Any], base_dir: Path, name: str) -> str:
    check_keys(source, "output", values, ("folder",))
    return config_path(
        base_dir, _text(source, "output.folder", values.get("folder", name)), source, "output.folder"
    )
