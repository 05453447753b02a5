"""Campaign configuration: a TOML file, validated once, into frozen settings.

Tables and their keys (see ``docs/campaigns.md`` and ``examples/campaign_tracking.toml``)::

    [campaign]     name, controllers, samples, seed
    [scenario]     base and scenario fields (afsmc.experiments.campaign.scenario_table)
    [uncertainty]  the set the certificate covers (afsmc.model.uncertainty_set.UncertaintySet)
    [simulation]   robot, joints, dt, control_dt, integrator
    [loop]         the digital loop: noise_q, noise_dq, quantization, delay, velocity, ...
    [uncertain.P]  distribution and its parameters, for each uncertain parameter P
    [execution]    scheduler, workers, batch_size, timeout
    [output]       path, plot
    [tuning]       controller, trials, parallel, chattering_weight, worst_case_samples,
                   seed, preset; [tuning.space.F] low, high, log for each tuned field F

Every unknown key is an error that names it and the allowed ones. Relative paths in the
file are relative to the file's folder. The values are checked by the types they build
(settings, distributions, the scenario); this module maps keys to fields.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from afsmc.core.validation import MAX_SEED, integer, replaced, step_count
from afsmc.design.applicability import check_controllers, check_fields
from afsmc.design.scenario import Scenario
from afsmc.experiments.campaign.errors import ConfigError
from afsmc.experiments.campaign.loop_table import loop_from_table
from afsmc.experiments.campaign.sampling import MAX_SAMPLES, Distribution
from afsmc.experiments.campaign.scenario_table import scenario_from_table, with_uncertainty
from afsmc.experiments.campaign.settings import ExecutionSettings, SimulationSettings
from afsmc.experiments.campaign.toml_files import check_keys, load_file, name_list, reading, table
from afsmc.experiments.campaign.tuning_space import TUNABLE, SearchRange, TuningSettings
from afsmc.experiments.campaign.uncertain_tables import uncertain_from_tables
from afsmc.experiments.runner import COMPARED, CONTROLLERS

TABLES: tuple[str, ...] = ("campaign", "scenario", "uncertainty", "simulation", "loop", "uncertain")
TABLES += ("execution", "output", "tuning")
CAMPAIGN_KEYS = ("name", "controllers", "samples", "seed")
SIMULATION_KEYS = ("robot", "joints", "dt", "control_dt", "integrator")
EXECUTION_KEYS = ("scheduler", "workers", "batch_size", "timeout")
OUTPUT_KEYS = ("path", "plot")
TUNING_KEYS: tuple[str, ...] = ("controller", "trials", "parallel", "chattering_weight")
TUNING_KEYS += ("worst_case_samples", "seed", "preset", "space")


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

    def __post_init__(self) -> None:
        with reading(self.source, "campaign"):
            integer("samples", self.samples, minimum=1, maximum=MAX_SAMPLES)
            integer("seed", self.seed, minimum=0, maximum=MAX_SEED)
        with reading(self.source, "scenario"):  # every run: at least 10 steps, at most MAX_STEPS
            if self.simulation.control_dt is not None:
                step_count(self.scenario.duration, self.simulation.control_dt, name="control_dt")
            step_count(self.scenario.duration, self.simulation.dt)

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
                **({"loop": self.simulation.loop} if self.simulation.loop else {}),
            },
        }

    def fingerprint(self) -> str:
        """Hash of :meth:`result_inputs`: equal fingerprints mean the same runs."""
        return inputs_fingerprint(self.result_inputs())

    def with_changes(self, **changes: Any) -> CampaignConfig:
        """A copy with some fields replaced (``samples``, ``seed``, ``execution``, ...), revalidated."""
        return replaced(self, "campaign field", changes)


def inputs_fingerprint(inputs: Mapping[str, Any]) -> str:
    """Hash of a campaign's or a leaderboard's result inputs, which a resume must match."""
    text = json.dumps(inputs, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def config_path(base_dir: Path, value: Any, source: str, field_name: str) -> str:
    """A path of a config file, made absolute: a relative one is relative to ``base_dir``."""
    if not isinstance(value, str) or not value:
        raise ConfigError(source, field_name, f"must be a path; got {value!r}")
    path = Path(value).expanduser()
    return str(path if path.is_absolute() else (base_dir / path).resolve())


def load_config(path: str | Path) -> CampaignConfig:
    """Read and validate a campaign file.

    Raises:
        ConfigError: Missing file, bad TOML, unknown keys or invalid values.
    """
    return load_file(path, parse_config)


def parse_config(
    data: Mapping[str, Any], source: str = "<dict>", base_dir: Path | None = None, name: str = "campaign"
) -> CampaignConfig:
    """Validate a parsed campaign file (see the module docstring for its tables)."""
    base_dir = base_dir or Path.cwd()
    check_keys(source, "", data, TABLES)
    camp = table(source, data, "campaign")
    check_keys(source, "campaign", camp, CAMPAIGN_KEYS)
    if "samples" not in camp:
        raise ConfigError(source, "campaign.samples", "is required (the number of Monte Carlo samples N)")
    out = table(source, data, "output")
    check_keys(source, "output", out, OUTPUT_KEYS)
    campaign_name = camp.get("name", name)
    if not isinstance(campaign_name, str) or not campaign_name:
        raise ConfigError(source, "campaign.name", f"must be a non-empty string; got {campaign_name!r}")
    output_path = (
        config_path(base_dir, out["path"], source, "output.path")
        if "path" in out
        else f"{campaign_name}.parquet"
    )
    plot = out.get("plot", True)
    if not isinstance(plot, bool):
        raise ConfigError(source, "output.plot", f"must be true or false; got {plot!r}")
    scenario_table = with_uncertainty(source, table(source, data, "scenario"), data.get("uncertainty"))
    uncertain, uncertain_tables = uncertain_from_tables(source, table(source, data, "uncertain"))
    config = CampaignConfig(
        source=source,
        name=campaign_name,
        scenario_table=scenario_table,
        scenario=scenario_from_table(scenario_table, source),
        controllers=_controllers(source, camp.get("controllers", list(COMPARED))),
        samples=camp["samples"],
        seed=camp.get("seed", 0),
        uncertain=uncertain,
        uncertain_tables=uncertain_tables,
        simulation=_simulation(
            source, table(source, data, "simulation"), table(source, data, "loop"), base_dir
        ),
        execution=execution_settings(source, table(source, data, "execution")),
        output_path=output_path,
        plot=plot,
    )
    with reading(source, "scenario"):  # a field no controller of the campaign reads changes nothing
        check_controllers(config.scenario, config.controllers, lambda f: f"scenario.{f}")
    if "tuning" in data:
        config = replace(config, tuning=_tuning(source, table(source, data, "tuning"), config, base_dir))
    return config


def _controllers(source: str, controllers: Any) -> tuple[str, ...]:
    return name_list(source, "campaign.controllers", "controller", controllers, CONTROLLERS)


def _simulation(
    source: str, values: dict[str, Any], loop: dict[str, Any], base_dir: Path
) -> SimulationSettings:
    check_keys(source, "simulation", values, SIMULATION_KEYS)
    robot = robot_spec(source, "simulation.robot", values.get("robot", SimulationSettings.robot), base_dir)
    joints = values.get("joints")
    if joints is not None and not isinstance(joints, list):
        raise ConfigError(source, "simulation.joints", f"must be a list of joint names; got {joints!r}")
    with reading(source, "simulation"):
        return SimulationSettings(
            robot=robot,
            joints=None if joints is None else tuple(joints),
            dt=values.get("dt", SimulationSettings.dt),
            control_dt=values.get("control_dt"),
            integrator=values.get("integrator", SimulationSettings.integrator),
            loop=loop if loop_from_table(loop, source) is not None else {},
        )


def robot_spec(source: str, where: str, robot: Any, base_dir: Path) -> Any:
    """A robot name as it is; a URDF path made absolute (see :func:`config_path`) and checked."""
    if not isinstance(robot, str) or not (robot.lower().endswith(".urdf") or "/" in robot):
        return robot
    path = config_path(base_dir, robot, source, where)
    if not Path(path).is_file():
        raise ConfigError(source, where, f"no such URDF file {path!r}")
    return path


def execution_settings(source: str, values: dict[str, Any]) -> ExecutionSettings:
    """The ``[execution]`` table of a campaign or a leaderboard file."""
    check_keys(source, "execution", values, EXECUTION_KEYS)
    with reading(source, "execution"):
        return ExecutionSettings(
            scheduler=values.get("scheduler"),
            workers=values.get("workers"),
            batch_size=values.get("batch_size"),
            timeout=values.get("timeout", ExecutionSettings.timeout),
        )


def _tuning(source: str, values: dict[str, Any], config: CampaignConfig, base_dir: Path) -> TuningSettings:
    check_keys(source, "tuning", values, TUNING_KEYS)
    controller = values.get("controller", "afsmc")
    if controller not in CONTROLLERS:
        raise ConfigError(
            source, "tuning.controller", f"unknown controller {controller!r}; known: {', '.join(CONTROLLERS)}"
        )
    worst = values.get("worst_case_samples", 0)
    with reading(source, "tuning"):
        if integer("worst_case_samples", worst, minimum=0) > config.samples:
            raise ConfigError(
                source,
                "tuning.worst_case_samples",
                f"must be between 0 and campaign.samples = {config.samples}; got {worst}",
            )
    preset = (
        config_path(base_dir, values["preset"], source, "tuning.preset")
        if "preset" in values
        else f"{config.name}-{controller}-preset.toml"
    )
    space_table = values.get("space")
    if space_table is None:
        space = {}  # the design's values decide the default space when tuning starts
    else:
        if not isinstance(space_table, Mapping) or not space_table:
            raise ConfigError(source, "tuning.space", "must be a table of search ranges")
        check_keys(source, "tuning.space", space_table, TUNABLE)
        space = {k: _search_range(source, f"tuning.space.{k}", v) for k, v in space_table.items()}
    with reading(source, "scenario"):  # the tuned controller reads every field given and searched
        check_controllers(config.scenario, (controller,), lambda f: f"scenario.{f}")
    with reading(source, "tuning"):
        for name, searched in space.items():
            field = "kf_range" if name in ("kf_min", "kf_max") else name
            check_fields(
                {field: {"low": searched.low, "high": searched.high}}, (controller,), _space_key(name)
            )
        return TuningSettings(
            controller=controller,
            trials=values.get("trials", 30),
            parallel=values.get("parallel"),
            chattering_weight=values.get("chattering_weight", 1e-7),
            worst_case_samples=worst,
            seed=values.get("seed", config.seed),
            preset=preset,
            space=space,
        )


def _space_key(name: str) -> Callable[[str], str]:
    return lambda _: f"tuning.space.{name}"


def _search_range(source: str, where: str, value: Any) -> SearchRange:
    if not isinstance(value, Mapping):
        raise ConfigError(source, where, f"must be a table {{ low, high, log }}; got {value!r}")
    check_keys(source, where, value, ("low", "high", "log"))
    if "low" not in value or "high" not in value:
        raise ConfigError(source, where, "needs low and high")
    with reading(source, where):
        return SearchRange(value["low"], value["high"], value.get("log", False))
