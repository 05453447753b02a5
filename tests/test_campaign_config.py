"""Campaign files: validation that names what is wrong, presets, and the example config."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from afsmc.experiments.campaign import (
    ConfigError,
    UnknownKeyError,
    load_config,
    parse_config,
    read_preset,
    write_preset,
)
from afsmc.experiments.campaign.scenario_table import scenario_from_table

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "campaign_tracking.toml"


def _config(**tables: Any) -> dict[str, Any]:
    base: dict[str, Any] = {"campaign": {"samples": 4, "seed": 1}, "scenario": {"base": "tracking"}}
    for name, value in tables.items():
        base[name] = {**base.get(name, {}), **value}
    return base


def test_example_config_is_valid() -> None:
    """The shipped example parses: 200 samples of three controllers, and a tuning space."""
    config = load_config(EXAMPLE)
    assert config.samples == 200 and config.controllers == ("smc", "fsmc", "afsmc")
    assert config.tuning is not None and "kf_max" in config.tuning.space


def test_unknown_top_level_key_is_named_with_the_allowed_ones() -> None:
    """An unknown table names itself and lists the allowed tables."""
    with pytest.raises(UnknownKeyError) as exc:
        parse_config({**_config(), "campain": {}}, "c.toml")
    message = str(exc.value)
    assert "'campain'" in message and "campaign, execution, loop, output" in message
    assert exc.value.key == "campain" and "uncertain" in exc.value.allowed


def test_unknown_key_in_a_table_is_named() -> None:
    """A misspelt key of [campaign] is named, with the keys [campaign] accepts."""
    with pytest.raises(
        UnknownKeyError, match=r"unknown key 'sampels' in \[campaign\]; allowed: controllers, name"
    ):
        parse_config(_config(campaign={"sampels": 3}), "c.toml")


def test_unknown_uncertain_parameter_lists_the_known_ones() -> None:
    """An unknown uncertain parameter lists every parameter a campaign can vary."""
    with pytest.raises(UnknownKeyError) as exc:
        parse_config(_config(uncertain={"payloud": {"distribution": "uniform", "low": 0, "high": 1}}))
    assert {"payload", "mass_scale", "q0_offset", "noise_q"} <= set(exc.value.allowed)


def test_unknown_distribution_parameter_is_named() -> None:
    """A key that the chosen distribution does not take is named."""
    with pytest.raises(UnknownKeyError, match="'sigma'"):
        parse_config(_config(uncertain={"payload": {"distribution": "normal", "mean": 1, "sigma": 1}}))


@pytest.mark.parametrize(
    "spec, field, words",
    [
        ({"distribution": "uniform", "low": 2.0, "high": 1.0}, "uncertain.payload.high", "greater than low"),
        (
            {"distribution": "normal", "mean": 1.0, "std": 0.0, "low": 0.0},
            "uncertain.payload.std",
            "positive",
        ),
        ({"distribution": "normal", "mean": 1.0, "std": 0.1}, "uncertain.payload", ">= 0 kg"),
        ({"distribution": "loguniform", "low": 0.0, "high": 1.0}, "uncertain.payload.low", "positive"),
        ({"distribution": "uniform", "low": 0.0}, "uncertain.payload", "missing high"),
        ({"distribution": "beta", "a": 1}, "uncertain.payload.distribution", "uniform"),
        ({"distribution": "uniform", "low": "x", "high": 1.0}, "uncertain.payload.low", "finite number"),
        (
            {"distribution": "normal", "mean": 0.0, "std": 1.0, "low": 50.0},
            "uncertain.payload.low",
            "probability",
        ),
    ],
)
def test_invalid_distribution_parameters_are_refused(spec: dict[str, Any], field: str, words: str) -> None:
    """Invalid distribution parameters raise a ConfigError naming the entry and the rule."""
    with pytest.raises(ConfigError) as exc:
        parse_config(_config(uncertain={"payload": spec}), "c.toml")
    assert exc.value.field == field
    assert words in str(exc.value)


def test_mass_scale_must_stay_positive() -> None:
    """A mass-scale distribution that can draw 0 is refused (the bound is strict)."""
    with pytest.raises(ConfigError, match="> 0"):
        parse_config(_config(uncertain={"mass_scale": {"distribution": "uniform", "low": 0.0, "high": 1.0}}))


@pytest.mark.parametrize("samples", [0, -3, 2.5, True, "10"])
def test_sample_count_must_be_a_positive_integer(samples: object) -> None:
    """N <= 0, fractions, booleans and strings are refused for campaign.samples."""
    with pytest.raises(ConfigError, match=r"campaign\.samples: must be a (positive )?whole number"):
        parse_config(_config(campaign={"samples": samples}))


def test_missing_sample_count_is_named() -> None:
    """A campaign without samples says that campaign.samples is required."""
    with pytest.raises(ConfigError, match=r"campaign\.samples: is required"):
        parse_config({"campaign": {"seed": 1}})


def test_with_changes_revalidates_the_sample_count() -> None:
    """Overriding N (as --samples does) with 0 is refused."""
    config = parse_config(_config())
    with pytest.raises(ConfigError, match="positive whole number"):
        config.with_changes(samples=0)


def test_unknown_controller_lists_the_known_ones() -> None:
    """An unknown controller is named with the known controllers."""
    known = "ctc, smc, smc-bl, fsmc, afsmc, smc-sta, smc-dob"
    with pytest.raises(ConfigError, match=f"unknown controller 'pid'; known: {known}"):
        parse_config(_config(campaign={"controllers": ["smc", "pid"]}))


def test_a_controller_that_is_not_a_name_is_a_config_error() -> None:
    """A table in the controller list is refused by name, not by a TypeError."""
    with pytest.raises(ConfigError, match=r"campaign.controllers: unknown controller \{'a': 1\}"):
        parse_config(_config(campaign={"controllers": [{"a": 1}]}))


def test_control_period_must_be_a_multiple_of_dt() -> None:
    """A control period that is not a whole multiple of dt is refused at load time."""
    with pytest.raises(ConfigError, match="whole multiple"):
        parse_config(_config(simulation={"dt": 1e-4, "control_dt": 1.5e-4}))


def test_bad_toml_is_one_error_naming_the_file(tmp_path: Path) -> None:
    """A file that is not TOML raises a ConfigError naming the file."""
    path = tmp_path / "bad.toml"
    path.write_text("[campaign\nsamples = 3")
    with pytest.raises(ConfigError, match=r"bad\.toml: not valid TOML"):
        load_config(path)


def test_scenario_table_overrides_fields_and_refuses_unknown_ones() -> None:
    """A scenario table sets fields of its base and names an unknown key."""
    scenario = scenario_from_table(
        {
            "base": "tracking",
            "kp": 100,
            "kd": [1.0, 2.0, 3.0],
            "friction": False,
            "mismatch": {"payload": 1.5},
        }
    )
    assert scenario.kp == 100.0 and scenario.kd == (1.0, 2.0, 3.0)
    assert scenario.friction is None and scenario.mismatch.payload == 1.5
    with pytest.raises(UnknownKeyError, match="'kq'"):
        scenario_from_table({"kq": 1.0})
    with pytest.raises(ConfigError, match=r"kf_range: must be \[low, high\] with low < high"):
        scenario_from_table({"kf_range": [5.0, 1.0]})


def test_fingerprint_changes_with_inputs_not_with_execution() -> None:
    """The campaign's identity follows its samples and runs, not where they execute."""
    a = parse_config(_config())
    assert a.fingerprint() == parse_config(_config(execution={"workers": 7, "batch_size": 3})).fingerprint()
    assert a.fingerprint() != parse_config(_config(campaign={"seed": 2})).fingerprint()


def test_preset_round_trips(tmp_path: Path) -> None:
    """A preset written with write_preset reads back to the same scenario fields."""
    table = {"base": "tracking", "kp": 123.5, "kf_range": [3000.0, 9000.0], "loop_gain": 0.7}
    path = write_preset(tmp_path / "p.toml", table, "afsmc", {"objective": 0.5, "note": "x"})
    preset = read_preset(path)
    assert preset.controller == "afsmc" and preset.info["objective"] == 0.5
    assert preset.scenario.kp == 123.5 and preset.scenario.kf_range == (3000.0, 9000.0)
    assert preset.scenario.loop_gain == 0.7


def test_tuning_space_refuses_unknown_fields() -> None:
    """A tuned field that is not tunable is named with the tunable ones."""
    with pytest.raises(UnknownKeyError, match=r"'mass'.*kf_max"):
        parse_config(_config(tuning={"space": {"mass": {"low": 1.0, "high": 2.0}}}))
