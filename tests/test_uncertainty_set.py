"""The uncertainty set: its defaults, its corners, its record, and how files and flags state it."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc.cli import main
from afsmc.cli.uncertainty_options import uncertainty_from_options
from afsmc.core.exceptions import InvalidParameterError, UnknownNameError
from afsmc.design.paper import get_scenario
from afsmc.design.sizing import design
from afsmc.design.torque_set import torque_basis
from afsmc.experiments.campaign.errors import ConfigError
from afsmc.experiments.campaign.preset_files import read_preset
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import sample
from afsmc.model.uncertainty_set import UncertaintySet, arm_mass


@pytest.fixture(scope="module")
def arm() -> RobotModel:
    return RobotModel.planar_arm()


def test_the_default_set_is_a_tenth_of_the_arms_mass_and_masses_within_ten_percent(arm: RobotModel) -> None:
    """By default the payload goes up to 10 % of the moving links' mass, the masses ±10 %."""
    stated = UncertaintySet().resolve(arm, 4.0, None)
    assert arm_mass(arm) == pytest.approx(45.0)
    assert stated.payload == pytest.approx((0.0, 4.5))
    assert stated.mass_scale == (0.9, 1.1)
    assert stated.friction_scale == (0.0, 1.0) and stated.disturbance_scale == (0.0, 1.0)
    assert stated.disturbance_shift == (0.0, 4.0)
    assert stated.lightest_inertia == pytest.approx(0.9)


def test_the_corners_are_every_vertex_of_the_plant_box_once(arm: RobotModel) -> None:
    """Mass, payload, friction and disturbance ranges give 2⁴ corners; a fixed entry adds none."""
    corners = UncertaintySet().resolve(arm, 4.0, None).corners()
    assert len(corners) == 16
    assert {c.payload for c in corners} == {0.0, 4.5}
    assert {c.inertia_scale for c in corners} == {1.0}


def test_the_record_gives_every_range_with_its_unit(arm: RobotModel) -> None:
    """The certificate's record holds each entry as [low, high] (or a largest value) beside its unit."""
    loop = DigitalLoop(noise_q=1e-5, delay=1)
    record = UncertaintySet(noise_q=2e-5, delay=2).resolve(arm, 4.0, loop).record()
    assert record["payload"] == pytest.approx([0.0, 4.5]) and record["units"]["payload"] == "kg"
    assert record["noise_q"] == 2e-5 and record["units"]["noise_q"] == "rad"
    assert record["delay"] == [1, 2] and record["units"]["delay"] == "control periods"
    assert set(record["units"]) >= set(record) - {"units"}


def test_the_inverse_dynamics_of_a_corner_is_the_combination_of_the_basis(arm: RobotModel) -> None:
    """ID_plant − ID_model of a perturbed plant equals (a−1) ID + a(b−1) ID_rot + m ID_1kg (linearity)."""
    plan = design(arm, get_scenario("tracking").with_changes(duration=1.0))
    times = np.linspace(0.0, 1.0, 11)
    basis = torque_basis(arm, plan.trajectory, times, plan.stated_friction, plan.stated_disturbance)
    case = UncertaintySet(inertia_scale=(0.8, 1.3)).resolve(arm, 1.0, None).corners()[-1]
    plant = arm.perturbed(case.mismatch)
    q, dq, ddq = sample(plan.trajectory, times)
    direct = np.array(
        [plant.inverse_dynamics(*x) - arm.inverse_dynamics(*x) for x in zip(q, dq, ddq, strict=True)]
    )
    np.testing.assert_allclose(basis.inertia_torque(case), direct, rtol=1e-6, atol=1e-6)


def test_bad_ranges_are_refused_naming_the_entry() -> None:
    """A range upside down, a negative payload or a zero mass scale is refused naming its entry."""
    with pytest.raises(InvalidParameterError, match=r"uncertainty\.mass_scale"):
        UncertaintySet(mass_scale=(1.1, 0.9))
    with pytest.raises(InvalidParameterError, match=r"uncertainty\.payload"):
        UncertaintySet(payload=(-1.0, 2.0))
    with pytest.raises(InvalidParameterError, match=r"uncertainty\.mass_scale"):
        UncertaintySet(mass_scale=(0.0, 1.0))


def test_a_set_cannot_promise_less_delay_than_the_loop_has(arm: RobotModel) -> None:
    """The design predicts the loop's delay; a set whose largest delay is below it is refused."""
    with pytest.raises(InvalidParameterError, match=r"uncertainty\.delay"):
        UncertaintySet(delay=0).resolve(arm, 1.0, DigitalLoop(delay=2))


def test_the_flags_change_the_entries_they_name() -> None:
    """--uncertainty KEY=LOW,HIGH sets a range, KEY=VALUE a largest value; unknown keys are named."""
    changed = uncertainty_from_options(["payload_share=0,0.2", "noise_q=1e-4"], UncertaintySet())
    assert changed.payload_share == (0.0, 0.2) and changed.noise_q == 1e-4
    with pytest.raises(UnknownNameError, match="payload_fraction"):
        uncertainty_from_options(["payload_fraction=0,1"], UncertaintySet())
    with pytest.raises(InvalidParameterError, match="LOW,HIGH"):
        uncertainty_from_options(["mass_scale=0.9"], UncertaintySet())


def test_a_bad_flag_is_one_line_and_exit_code_two(capsys: pytest.CaptureFixture[str]) -> None:
    """`afsmc design --uncertainty mass_scale=2,1` says which entry and exits 2, no traceback."""
    assert main(["design", "--duration", "0.5", "--uncertainty", "mass_scale=2,1"]) == 2
    err = capsys.readouterr().err
    assert "--uncertainty mass_scale must be" in err and "Traceback" not in err


def test_a_preset_files_uncertainty_table_reaches_the_scenario(tmp_path: object) -> None:
    """A top-level [uncertainty] table of a preset file is the scenario's set; given twice it is refused."""
    from pathlib import Path

    path = Path(str(tmp_path)) / "preset.toml"
    path.write_text('[scenario]\nbase = "tracking"\n\n[uncertainty]\npayload_share = [0.0, 0.3]\n')
    assert read_preset(path).scenario.uncertainty.payload_share == (0.0, 0.3)
    path.write_text(
        '[scenario]\nbase = "tracking"\nuncertainty = { mass_scale = [1.0, 1.0] }\n\n'
        "[uncertainty]\npayload_share = [0.0, 0.3]\n"
    )
    with pytest.raises(ConfigError, match="given twice"):
        read_preset(path)


def test_the_set_changes_the_design_it_is_stated_for(arm: RobotModel) -> None:
    """A wider set raises Δ̄ (the payload's torque) and lowers the loop-gain rule (a lighter plant)."""
    scenario = get_scenario("tracking").with_changes(duration=1.0, design="derived")
    narrow = design(arm, scenario.with_changes(uncertainty=UncertaintySet(payload_share=(0.0, 0.0))))
    wide = design(arm, scenario.with_changes(uncertainty=UncertaintySet(mass_scale=(0.7, 1.1))))
    assert np.all(wide.uncertainty.total > narrow.uncertainty.total)
    assert wide.loop_gain_limit == pytest.approx(0.7) and narrow.loop_gain_limit == pytest.approx(0.9)
