"""Robustness campaigns and gain tuning at scale, on Dask.

A campaign runs a list of controllers on N seeded Monte Carlo samples of the uncertain
parameters (payload, link masses, friction, disturbance, initial state), writes one row
per run as it arrives, resumes where it stopped, and summarizes each controller. Tuning
searches scenario fields with Optuna on the same cluster and writes a preset file.

Modules, in the order data flows through them:

- ``toml_files``, ``scenario_table``, ``settings`` and ``config``: the TOML file, validated
  (unknown keys are named).
- ``sampling``: seeded distributions and the sample table.
- ``parameters``: what each uncertain parameter changes in a scenario.
- ``runs``: one run on a worker, from plain data to one row.
- ``lockstep``: the runs of one task simulated together, with the same rows.
- ``execution``: Dask clusters, batching, faults.
- ``storage``: Parquet or CSV, appended as rows arrive.
- ``sweep``: plan and run a campaign; resume.
- ``summary`` and ``plots``: statistics and figures.
- ``tuning_space`` and ``tuning``: what is searched, and Optuna.
- ``preset_files``: the tuned ``[scenario]`` that ``afsmc run --preset`` takes.
- ``replay``: one run of a sweep or a preset, for ``afsmc run``.

Dask, pyarrow and Optuna are optional (``pip install 'afsmc[campaign]'``) and imported
only by the functions that need them.
"""

from afsmc.experiments.campaign.config import CampaignConfig, load_config, parse_config
from afsmc.experiments.campaign.errors import (
    CampaignError,
    ConfigError,
    ResultStoreError,
    SchedulerUnavailableError,
    UnknownKeyError,
)
from afsmc.experiments.campaign.preset_files import Preset, read_preset, write_preset
from afsmc.experiments.campaign.replay import sweep_run
from afsmc.experiments.campaign.scenario_table import scenario_from_table
from afsmc.experiments.campaign.storage import ResultTable, open_store
from afsmc.experiments.campaign.summary import format_summary, summarize
from afsmc.experiments.campaign.sweep import CampaignOutcome, CampaignPlan, plan_campaign, run_campaign
from afsmc.experiments.campaign.tuning import TuningOutcome, tune

__all__ = [
    "CampaignConfig",
    "CampaignError",
    "CampaignOutcome",
    "CampaignPlan",
    "ConfigError",
    "Preset",
    "ResultStoreError",
    "ResultTable",
    "SchedulerUnavailableError",
    "TuningOutcome",
    "UnknownKeyError",
    "format_summary",
    "load_config",
    "open_store",
    "parse_config",
    "plan_campaign",
    "read_preset",
    "run_campaign",
    "scenario_from_table",
    "summarize",
    "sweep_run",
    "tune",
    "write_preset",
]
