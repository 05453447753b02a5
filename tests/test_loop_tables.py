"""The digital loop in TOML files and in every entry point: campaigns, presets, run and reproduce."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from afsmc.cli import build_parser, main
from afsmc.cli.run_options import request_from_arguments
from afsmc.core.exceptions import InvalidParameterError
from afsmc.experiments.campaign import ConfigError, UnknownKeyError, parse_config, read_preset, write_preset
from afsmc.experiments.campaign.runs import RunSpec, build_run
from afsmc.experiments.campaign.sweep import plan_campaign
from afsmc.model.digital_loop import DigitalLoop

BOARD = {"noise_q": 1e-5, "quantization": 1e-4, "delay": 1, "velocity": "observer"}


def _config(**tables: Any) -> dict[str, Any]:
    return {
        "campaign": {"samples": 2, "seed": 3, "controllers": ["afsmc"]},
        "scenario": {"base": "tracking", "duration": 0.05},
        "simulation": {"control_dt": 1e-3},
        **tables,
    }


def test_loop_table_reaches_every_run_with_a_seed_per_sample() -> None:
    """Each run of a campaign with [loop] is measured through that loop, seeded per sample."""
    plan = plan_campaign(parse_config(_config(loop=BOARD)))
    loops = [build_run(plan.setup, spec)[2]["digital_loop"] for spec in plan.specs]
    assert all(loop.delay == 1 and loop.velocity == "observer" and loop.noise_q == 1e-5 for loop in loops)
    assert loops[0].seed != loops[1].seed


def test_sampled_noise_overrides_the_loop_table_and_keeps_the_rest() -> None:
    """An uncertain noise_q replaces the table's level; the delay and encoder stay."""
    config = parse_config(
        _config(loop=BOARD, uncertain={"noise_q": {"distribution": "uniform", "low": 2e-5, "high": 3e-5}})
    )
    plan = plan_campaign(config)
    loop = build_run(plan.setup, plan.specs[0])[2]["digital_loop"]
    assert 2e-5 <= loop.noise_q <= 3e-5 and loop.delay == 1 and loop.quantization == 1e-4


def test_loop_table_changes_the_campaign_identity_only_when_given() -> None:
    """A [loop] table is part of the fingerprint; an empty one is the ideal loop, as before."""
    plain = parse_config(_config())
    assert parse_config(_config(loop={})).fingerprint() == plain.fingerprint()
    assert parse_config(_config(loop=BOARD)).fingerprint() != plain.fingerprint()
    assert "digital_loop" not in build_run(plan_campaign(plain).setup, RunSpec(0, 0, "afsmc", ()))[2]


@pytest.mark.parametrize(
    ("table", "named"),
    [
        ({"dleay": 1}, "dleay"),
        ({"delay": -1}, "loop.delay"),
        ({"velocity": "kalman"}, "loop.velocity"),
        ({"velocity_filter_time": 1e-3}, "loop.velocity_filter_time"),
    ],
)
def test_bad_loop_table_names_the_key(table: dict[str, Any], named: str) -> None:
    """An unknown key or a bad value of [loop] is a config error naming loop.KEY."""
    with pytest.raises((ConfigError, UnknownKeyError), match=named):
        parse_config(_config(loop=table), "c.toml")


def test_filter_time_needs_the_difference_estimator() -> None:
    """A DigitalLoop refuses a setting of an estimator it does not use (it would be ignored)."""
    with pytest.raises(InvalidParameterError, match="observer_bandwidth"):
        DigitalLoop(velocity="difference", observer_bandwidth=100.0)


def test_preset_loop_round_trips_and_flags_win(tmp_path: Path) -> None:
    """A preset's [loop] is read back, becomes the run's loop, and a loop flag replaces its field."""
    path = write_preset(tmp_path / "p.toml", {"base": "tracking"}, "fsmc", {}, BOARD)
    assert read_preset(path).loop == DigitalLoop(**BOARD)  # type: ignore[arg-type]
    parser = build_parser()
    request = request_from_arguments(parser.parse_args(["run", "--preset", str(path)]))
    assert request.digital_loop == DigitalLoop(**BOARD)  # type: ignore[arg-type]
    request = request_from_arguments(parser.parse_args(["run", "--preset", str(path), "--delay", "2"]))
    assert request.digital_loop is not None and request.digital_loop.delay == 2
    assert request.digital_loop.velocity == "observer"


def test_run_records_the_loop_the_design_chose(tmp_path: Path) -> None:
    """`afsmc run` with loop flags writes the loop, with the estimator setting designed, to its JSON."""
    argv = ["run", "--duration", "0.05", "--control-dt", "1e-3", "--noise-q", "1e-5"]
    argv += ["--velocity", "observer", "--delay", "--out", str(tmp_path), "--quiet"]
    assert main(argv) == 0
    record = json.loads((tmp_path / "planar_3dof_tracking_afsmc.json").read_text())["digital_loop"]
    assert "one-sample delay" in record and "observer" in record and "designed" not in record


def test_reproduce_refuses_a_bad_loop_before_running(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`afsmc reproduce` takes the loop flags, and an inconsistent one fails at once, writing nothing."""
    out = tmp_path / "report"
    argv = ["reproduce", "--out", str(out), "--velocity-filter-time", "1e-3", "--quiet"]
    assert main(argv) == 2
    assert "--velocity-filter-time" in capsys.readouterr().err and not out.exists()
