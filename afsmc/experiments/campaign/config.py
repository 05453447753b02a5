"""Campaign configuration: a TOML file, validated once, into frozen settings.

Tables and their keys (see ``docs/campaigns.md`` and ``examples/campaign_tracking.toml``)::

    [campaign]     name, controllers, samples, seed
    [scenario]     base and scenario fields (afsmc.experiments.campaign.presets)
    [simulation]   robot, joints, dt, control_dt, integrator
    [uncertain.P]  distribution and its parameters, for each uncertain parameter P
    [execution]    scheduler, workers, batch_size, timeout
    [output]       path, plot
    [tuning]       controller, trials, parallel, chattering_weight, worst_case_samples,
                   seed, preset; [tuning.space.F] low, high, log for each tuned field F

Every unknown key is an error that names it and the allowed ones. Relative paths in the
file are relative to the file's folder.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from afsmc.core.exceptions import InvalidParameterError
from afsmc.experiments.campaign.errors import ConfigError
from afsmc.experiments.campaign.parameters import PARAMETERS
from afsmc.experiments.campaign.presets import check_keys, number, read_toml, scenario_from_table
from afsmc.experiments.campaign.sampling import DISTRIBUTIONS, PARAMETERS_OF, Distribution
from afsmc.experiments.scenarios import COMPARED, CONTROLLERS, Scenario

TABLES = ("campaign", "scenario", "simulation", "uncertain", "execution", "output", "tuning")
CAMPAIGN_KEYS = ("name", "controllers", "samples", "seed")
SIMULATION_KEYS = ("robot", "joints", "dt", "control_dt", "integrator")
EXECUTION_KEYS = ("scheduler", "workers", "batch_size", "timeout")
OUTPUT_KEYS = ("path", "plot")
TUNING_KEYS = (
    "controller",
    "trials",
    "parallel",
    "chattering_weight",
    "worst_case_samples",
    "seed",
    "preset",
    "space",
)
#: Scenario fields that ``afsmc tune`` can search; kf_min and kf_max are the ends of kf_range.
TUNABLE = ("kp", "ki", "kd", "k_r", "k_f", "loop_gain", "rate_loop_gain", "kf_min", "kf_max", "error_range")
#: Fields searched by default, per controller (each over [value/2, 2·value], log scale).
DEFAULT_SPACE = {
    "ctc": ("kp", "ki", "kd"),
    "smc": ("kp", "ki", "kd", "k_r"),
    "fsmc": ("kp", "ki", "kd", "loop_gain", "rate_loop_gain", "k_f"),
    "afsmc": ("kp", "ki", "kd", "loop_gain", "rate_loop_gain", "kf_min", "kf_max"),
}


@dataclass(frozen=True)
class SimulationSettings:
    """How each run is simulated.

    Attributes:
        robot: Robot name (see ``afsmc robots``) or URDF path.
        joints: Joints to control, the others locked at home; ``None`` for the robot's preset.
        dt: Physics step [s].
        control_dt: Control period [s]; ``None`` means every physics step.
        integrator: ``"euler"`` or ``"rk4"``.
    """

    robot: str = "planar_3dof"
    joints: tuple[str, ...] | None = None
    dt: float = 1e-4
    control_dt: float | None = None
    integrator: str = "euler"


@dataclass(frozen=True)
class ExecutionSettings:
    """Where and how runs execute.

    Attributes:
        scheduler: Address of an existing Dask scheduler; ``None`` starts a LocalCluster.
        workers: Worker processes of the LocalCluster; ``None`` means one per core.
        batch_size: Runs per Dask task; ``None`` chooses it from the run and worker counts.
        timeout: How long to wait for a scheduler and its workers [s].
    """

    scheduler: str | None = None
    workers: int | None = None
    batch_size: int | None = None
    timeout: float = 10.0


@dataclass(frozen=True)
class SearchRange:
    """The interval a tuned field is searched over (log scale when ``log``)."""

    low: float
    high: float
    log: bool = False


@dataclass(frozen=True)
class TuningSettings:
    """What ``afsmc tune`` optimizes.

    Attributes:
        controller: The controller whose fields are tuned.
        trials: Number of Optuna trials.
        parallel: Trials evaluated at once; ``None`` means one per worker.
        chattering_weight: w in the objective ΣIAE + w·Σchattering [rad·s per N·m/s].
        worst_case_samples: 0 evaluates the base scenario; M > 0 the worst of the
            campaign's first M Monte Carlo samples.
        seed: Seed of the Optuna sampler.
        preset: Path of the preset file written with the best fields.
        space: Tuned field → search range.
    """

    controller: str
    trials: int
    parallel: int | None
    chattering_weight: float
    worst_case_samples: int
    seed: int
    preset: str
    space: dict[str, SearchRange]


@dataclass(frozen=True)
class CampaignConfig:
    """A validated campaign file.

    Attributes:
        source: The file it was read from.
        name: Campaign name (default: the file's stem).
        scenario_table: The ``[scenario]`` table, as data for the workers.
        scenario: The base scenario it describes.
        controllers: Controllers run on every sample.
        samples: N, the number of Monte Carlo samples.
        seed: Seed of the sample generators.
        uncertain: Parameter name → distribution; ``uncertain_tables`` keeps the tables.
        simulation, execution: Settings of each run and of the cluster.
        output: Results path and whether to draw the summary plot.
        tuning: ``None`` when the file has no ``[tuning]``.
    """

    source: str
    name: str
    scenario_table: dict[str, Any]
    scenario: Scenario
    controllers: tuple[str, ...]
    samples: int
    seed: int
    uncertain: dict[str, Distribution]
    uncertain_tables: dict[str, dict[str, Any]]
    simulation: SimulationSettings = SimulationSettings()
    execution: ExecutionSettings = ExecutionSettings()
    output_path: str = "campaign.parquet"
    plot: bool = True
    tuning: TuningSettings | None = field(default=None)

    def result_inputs(self) -> dict[str, Any]:
        """Everything the results depend on, as plain data (the campaign's identity)."""
        return {
            "scenario": self.scenario_table,
            "controllers": list(self.controllers),
            "samples": self.samples,
            "seed": self.seed,
            "uncertain": self.uncertain_tables,
            "simulation": {
                "robot": self.simulation.robot,
                "joints": self.simulation.joints,
                "dt": self.simulation.dt,
                "control_dt": self.simulation.control_dt,
                "integrator": self.simulation.integrator,
            },
        }

    def fingerprint(self) -> str:
        """Hash of :meth:`result_inputs`: equal fingerprints mean the same runs."""
        text = json.dumps(self.result_inputs(), sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def with_changes(self, **changes: Any) -> CampaignConfig:
        """A copy with some fields replaced (``samples``, ``seed``, ``execution``, ...), revalidated."""
        config = replace(self, **changes)
        _positive_int(config.source, "campaign.samples", config.samples)
        _integer(config.source, "campaign.seed", config.seed)
        return config


def _integer(source: str, field_name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(source, field_name, f"must be a whole number; got {value!r}")
    return value


def _positive_int(source: str, field_name: str, value: Any) -> int:
    if _integer(source, field_name, value) <= 0:
        raise ConfigError(source, field_name, f"must be a positive whole number; got {value!r}")
    return int(value)


def _table(source: str, data: Mapping[str, Any], key: str) -> dict[str, Any]:
    value = data.get(key, {})
    if not isinstance(value, Mapping):
        raise ConfigError(source, key, f"must be a table; got {value!r}")
    return dict(value)


def _path(base_dir: Path, value: Any, source: str, field_name: str) -> str:
    if not isinstance(value, str) or not value:
        raise ConfigError(source, field_name, f"must be a path; got {value!r}")
    path = Path(value).expanduser()
    return str(path if path.is_absolute() else (base_dir / path).resolve())


def load_config(path: str | Path) -> CampaignConfig:
    """Read and validate a campaign file.

    Raises:
        ConfigError: Missing file, bad TOML, unknown keys or invalid values.
    """
    path = Path(path)
    return parse_config(read_toml(path), str(path), path.resolve().parent, path.stem)


def parse_config(
    data: Mapping[str, Any], source: str = "<dict>", base_dir: Path | None = None, name: str = "campaign"
) -> CampaignConfig:
    """Validate a parsed campaign file (see the module docstring for its tables)."""
    base_dir = base_dir or Path.cwd()
    check_keys(source, "", data, TABLES)
    camp = _table(source, data, "campaign")
    check_keys(source, "campaign", camp, CAMPAIGN_KEYS)
    controllers = camp.get("controllers", list(COMPARED))
    if not isinstance(controllers, list) or not controllers or len(set(controllers)) != len(controllers):
        raise ConfigError(
            source, "campaign.controllers", f"must be a non-empty list without repeats; got {controllers!r}"
        )
    for c in controllers:
        if c not in CONTROLLERS:
            raise ConfigError(
                source, "campaign.controllers", f"unknown controller {c!r}; known: {', '.join(CONTROLLERS)}"
            )
    if "samples" not in camp:
        raise ConfigError(source, "campaign.samples", "is required (the number of Monte Carlo samples N)")
    samples = _positive_int(source, "campaign.samples", camp["samples"])
    seed = _integer(source, "campaign.seed", camp.get("seed", 0))
    scenario_table = _table(source, data, "scenario")
    scenario = scenario_from_table(scenario_table, source)
    uncertain, uncertain_tables = _uncertain(source, _table(source, data, "uncertain"))
    simulation = _simulation(source, _table(source, data, "simulation"), base_dir)
    execution = _execution(source, _table(source, data, "execution"))
    out = _table(source, data, "output")
    check_keys(source, "output", out, OUTPUT_KEYS)
    campaign_name = camp.get("name", name)
    if not isinstance(campaign_name, str) or not campaign_name:
        raise ConfigError(source, "campaign.name", f"must be a non-empty string; got {campaign_name!r}")
    output_path = (
        _path(base_dir, out["path"], source, "output.path") if "path" in out else f"{campaign_name}.parquet"
    )
    plot = out.get("plot", True)
    if not isinstance(plot, bool):
        raise ConfigError(source, "output.plot", f"must be true or false; got {plot!r}")
    config = CampaignConfig(
        source=source,
        name=campaign_name,
        scenario_table=scenario_table,
        scenario=scenario,
        controllers=tuple(controllers),
        samples=samples,
        seed=seed,
        uncertain=uncertain,
        uncertain_tables=uncertain_tables,
        simulation=simulation,
        execution=execution,
        output_path=output_path,
        plot=plot,
    )
    if "tuning" in data:
        tuning = _tuning(source, _table(source, data, "tuning"), config, base_dir)
        config = replace(config, tuning=tuning)
    return config


def _uncertain(
    source: str, table: dict[str, Any]
) -> tuple[dict[str, Distribution], dict[str, dict[str, Any]]]:
    distributions: dict[str, Distribution] = {}
    tables: dict[str, dict[str, Any]] = {}
    check_keys(source, "uncertain", table, tuple(PARAMETERS))
    for name, spec in table.items():
        where = f"uncertain.{name}"
        if not isinstance(spec, Mapping):
            raise ConfigError(source, where, f"must be a table with a distribution; got {spec!r}")
        kind = spec.get("distribution")
        if kind not in DISTRIBUTIONS:
            raise ConfigError(
                source, f"{where}.distribution", f"must be one of {', '.join(DISTRIBUTIONS)}; got {kind!r}"
            )
        required, optional = PARAMETERS_OF[kind]
        check_keys(source, where, spec, ("distribution", *required, *optional))
        missing = [k for k in required if k not in spec]
        if missing:
            raise ConfigError(
                source, where, f"{kind} needs {', '.join(required)}; missing {', '.join(missing)}"
            )
        kwargs = {k: v for k, v in spec.items() if k != "distribution"}
        try:
            distribution = DISTRIBUTIONS[kind](**kwargs)
            PARAMETERS[name].check_support(distribution)
        except InvalidParameterError as exc:
            field_name = where if exc.field == name else f"{where}.{exc.field}"
            raise ConfigError(source, field_name, f"must be {exc.expected}; got {exc.value!r}") from exc
        distributions[name] = distribution
        tables[name] = dict(spec)
    return distributions, tables


def _simulation(source: str, table: dict[str, Any], base_dir: Path) -> SimulationSettings:
    check_keys(source, "simulation", table, SIMULATION_KEYS)
    robot = table.get("robot", "planar_3dof")
    if not isinstance(robot, str) or not robot:
        raise ConfigError(source, "simulation.robot", f"must be a robot name or a URDF path; got {robot!r}")
    if robot.lower().endswith(".urdf") or "/" in robot:
        robot = _path(base_dir, robot, source, "simulation.robot")
        if not Path(robot).is_file():
            raise ConfigError(source, "simulation.robot", f"no such URDF file {robot!r}")
    joints = table.get("joints")
    if joints is not None:
        if not isinstance(joints, list) or not joints or not all(isinstance(j, str) and j for j in joints):
            raise ConfigError(source, "simulation.joints", f"must be a list of joint names; got {joints!r}")
        joints = tuple(joints)
    dt = number(source, "simulation.dt", table.get("dt", 1e-4), positive=True)
    control_dt = None
    if "control_dt" in table:
        control_dt = number(source, "simulation.control_dt", table["control_dt"], positive=True)
        ratio = control_dt / dt
        if round(ratio) < 1 or abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio):
            raise ConfigError(source, "simulation.control_dt", f"must be a whole multiple of dt = {dt:g} s")
    integrator = table.get("integrator", "euler")
    if integrator not in ("euler", "rk4"):
        raise ConfigError(source, "simulation.integrator", f"must be 'euler' or 'rk4'; got {integrator!r}")
    return SimulationSettings(robot, joints, dt, control_dt, integrator)


def _execution(source: str, table: dict[str, Any]) -> ExecutionSettings:
    check_keys(source, "execution", table, EXECUTION_KEYS)
    scheduler = table.get("scheduler")
    if scheduler is not None and (not isinstance(scheduler, str) or not scheduler):
        raise ConfigError(
            source, "execution.scheduler", f"must be an address like 'tcp://host:8786'; got {scheduler!r}"
        )
    workers = _positive_int(source, "execution.workers", table["workers"]) if "workers" in table else None
    batch = (
        _positive_int(source, "execution.batch_size", table["batch_size"]) if "batch_size" in table else None
    )
    timeout = number(source, "execution.timeout", table.get("timeout", 10.0), positive=True)
    return ExecutionSettings(scheduler, workers, batch, timeout)


def _tuning(source: str, table: dict[str, Any], config: CampaignConfig, base_dir: Path) -> TuningSettings:
    check_keys(source, "tuning", table, TUNING_KEYS)
    controller = table.get("controller", "afsmc")
    if controller not in CONTROLLERS:
        raise ConfigError(
            source, "tuning.controller", f"unknown controller {controller!r}; known: {', '.join(CONTROLLERS)}"
        )
    trials = _positive_int(source, "tuning.trials", table.get("trials", 30))
    parallel = _positive_int(source, "tuning.parallel", table["parallel"]) if "parallel" in table else None
    weight = number(source, "tuning.chattering_weight", table.get("chattering_weight", 1e-7), minimum=0.0)
    worst = _integer(source, "tuning.worst_case_samples", table.get("worst_case_samples", 0))
    if not 0 <= worst <= config.samples:
        raise ConfigError(
            source,
            "tuning.worst_case_samples",
            f"must be between 0 and campaign.samples = {config.samples}; got {worst}",
        )
    seed = _integer(source, "tuning.seed", table.get("seed", config.seed))
    preset = (
        _path(base_dir, table["preset"], source, "tuning.preset")
        if "preset" in table
        else f"{config.name}-{controller}-preset.toml"
    )
    space_table = table.get("space")
    if space_table is None:
        space = default_space(config.scenario, controller)
    else:
        if not isinstance(space_table, Mapping) or not space_table:
            raise ConfigError(source, "tuning.space", "must be a table of search ranges")
        check_keys(source, "tuning.space", space_table, TUNABLE)
        space = {k: _search_range(source, f"tuning.space.{k}", v) for k, v in space_table.items()}
    return TuningSettings(controller, trials, parallel, weight, worst, seed, preset, space)


def _search_range(source: str, where: str, value: Any) -> SearchRange:
    if not isinstance(value, Mapping):
        raise ConfigError(source, where, f"must be a table {{ low, high, log }}; got {value!r}")
    check_keys(source, where, value, ("low", "high", "log"))
    if "low" not in value or "high" not in value:
        raise ConfigError(source, where, "needs low and high")
    low = number(source, f"{where}.low", value["low"], positive=True)
    high = number(source, f"{where}.high", value["high"], positive=True)
    if high <= low:
        raise ConfigError(source, f"{where}.high", f"must be greater than low = {low:g}; got {high:g}")
    log = value.get("log", False)
    if not isinstance(log, bool):
        raise ConfigError(source, f"{where}.log", f"must be true or false; got {log!r}")
    return SearchRange(low, high, log)


def scalar_value(value: float | tuple[float, ...]) -> float:
    """A scenario gain as one number: itself, or the mean of its per-joint values."""
    return float(value) if isinstance(value, int | float) else float(sum(value) / len(value))


def default_space(scenario: Scenario, controller: str) -> dict[str, SearchRange]:
    """[value/2, 2·value] on a log scale for each field the controller uses (gains shared by all joints)."""
    fields = ("kp", "ki", "kd", "k_r", "k_f", "loop_gain", "rate_loop_gain")
    current = {k: scalar_value(getattr(scenario, k)) for k in fields}
    current["kf_min"] = max(float(scenario.kf_range[0]), 1.0)
    current["kf_max"] = float(scenario.kf_range[1])
    return {k: SearchRange(current[k] / 2.0, current[k] * 2.0, True) for k in DEFAULT_SPACE[controller]}
