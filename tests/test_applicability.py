"""The options table (afsmc.design.applicability) against the runs: a field changes the runs of the
controllers and design modes it lists, and of no other, so refusing it elsewhere loses nothing."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from afsmc.core.exceptions import InvalidParameterError
from afsmc.design import sizing
from afsmc.design.applicability import (
    CONTROLLERS,
    DESIGNS,
    FIELD_USE,
    REQUIRES,
    check_controllers,
    check_design,
    given,
)
from afsmc.design.paper import get_scenario
from afsmc.design.scenario import Scenario
from afsmc.design.sizing import Design, design
from afsmc.experiments.campaign.tuning_space import DEFAULT_SPACE
from afsmc.experiments.runner import CONTROLLERS as RUNNABLE
from afsmc.experiments.runner import run_scenario
from afsmc.model.registry import load_robot

#: A run long enough for every law to act, short enough for 7 controllers x 20 fields x 2 modes.
DURATION = 0.02


def _changes(plan: Design) -> dict[str, object]:
    """Each field at a value away from the design's own (half of it: inside every range)."""
    return {
        "kp": float(plan.gains.kp[0]) / 2,
        "ki": float(plan.gains.ki[0]) / 2,
        "kd": float(plan.gains.kd[0]) / 2,
        "k_r": float(plan.k_r[0]) / 2,
        "k_f": float(plan.k_f[0]) / 2,
        "kf_range": (float(plan.kf_low[0]) / 2, float(plan.kf_high[0]) * 0.9),
        "error_scale": float(plan.error_scale[0]) / 2,
        "error_rate_scale": float(plan.error_rate_scale[0]) / 2,
        "supervisor_scale": "paper",
        "loop_gain": plan.loop_gain_limit / 2,
        "rate_loop_gain": plan.rate_loop_gain / 2,
        "rate_filter_time": plan.rate_filter_time / 2,
    }


def _torques(scenario: Scenario) -> dict[str, np.ndarray]:
    robot = load_robot("planar_3dof")
    return {c: run_scenario(scenario, c, robot).tau for c in RUNNABLE}


@pytest.fixture(scope="module")
def changed() -> dict[str, dict[str, set[str]]]:
    """Field → design mode → the controllers whose torques the field changes."""
    found: dict[str, dict[str, set[str]]] = {}
    for mode in DESIGNS:
        base = get_scenario("tracking").with_changes(duration=DURATION, design=mode)
        nominal = _torques(base)
        for field, value in _changes(design(load_robot("planar_3dof"), base)).items():
            needs = {other: needed for f, other, needed, _ in REQUIRES if f == field}
            start = base.with_changes(**needs)
            reference = _torques(start) if needs else nominal
            torques = _torques(start.with_changes(**{field: value}))
            found.setdefault(field, {})[mode] = {
                c for c in RUNNABLE if not np.array_equal(torques[c], reference[c])
            }
    return found


def test_the_table_names_every_controller_and_design() -> None:
    """The table's controllers are the runner's, and each entry names known controllers and designs."""
    assert CONTROLLERS == RUNNABLE
    for use in FIELD_USE.values():
        assert set(use.controllers) <= set(CONTROLLERS) and set(use.designs) <= set(DESIGNS)


def test_a_field_changes_no_run_of_a_controller_it_does_not_list(
    changed: dict[str, dict[str, set[str]]],
) -> None:
    """In both design modes, a field leaves the run of every controller the table leaves out as it was."""
    for field, modes in changed.items():
        listed = set(FIELD_USE[field].controllers) if field in FIELD_USE else set(CONTROLLERS)
        for mode, controllers in modes.items():
            assert controllers <= listed, (field, mode, controllers - listed)


def test_a_field_changes_the_run_of_every_controller_it_lists(
    changed: dict[str, dict[str, set[str]]],
) -> None:
    """Each controller the table lists for a field has its run changed by it in one design mode at least."""
    for field, modes in changed.items():
        listed = set(FIELD_USE[field].controllers) if field in FIELD_USE else set(CONTROLLERS)
        assert set().union(*modes.values()) == listed, field


@pytest.mark.parametrize("target", [f for f, use in FIELD_USE.items() if use.designs == ("derived",)])
def test_a_target_of_the_derived_design_changes_nothing_in_the_paper_one(
    target: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Without the refusal, a derived-only target would leave the paper design as it was (and it
    does change the derived one, on ur5, whose actuators bound the motion)."""
    robot = load_robot("ur5")
    name = target.removeprefix("targets.")
    monkeypatch.setattr(sizing, "check_design", lambda *_: None)
    values = {}
    for mode in DESIGNS:
        base = get_scenario("tracking").with_changes(duration=0.5, design=mode)
        value = getattr(base.targets, name) or 20.0
        moved = base.with_changes(targets=replace(base.targets, **{name: value * 0.1}))
        values[mode] = [repr(design(robot, s)) for s in (base, moved)]
    assert values["paper"][0] == values["paper"][1]
    assert values["derived"][0] != values["derived"][1]


def test_tuning_searches_only_fields_its_controller_reads() -> None:
    """The default search space of each controller holds only fields the table lets it read."""
    for controller, space in DEFAULT_SPACE.items():
        for name in space:
            field = "kf_range" if name in ("kf_min", "kf_max") else name
            assert field not in FIELD_USE or controller in FIELD_USE[field].controllers, (controller, name)


def test_refusals_name_the_field_the_controllers_and_the_design() -> None:
    """A field outside the table's reach is refused naming it, its readers, or the design it needs."""
    scenario = get_scenario("tracking").with_changes(k_f=5.0, supervisor_scale="paper")
    assert given(scenario) == {"k_f": 5.0, "supervisor_scale": "paper"}
    check_controllers(scenario, ["fsmc", "afsmc"])
    with pytest.raises(
        InvalidParameterError, match=r"^k_f must be left out with controller smc: .*only fsmc"
    ):
        check_controllers(scenario, ["smc"])
    derived = get_scenario("tracking").with_changes(
        targets=replace(get_scenario("tracking").targets, bandwidth=50.0)
    )
    check_design(derived, "derived")
    with pytest.raises(
        InvalidParameterError, match=r"^targets.bandwidth must be left out with the paper design"
    ):
        check_design(derived, "paper")
    with pytest.raises(
        InvalidParameterError, match=r"^targets.bandwidth must be left out with kp \(K_p sets"
    ):
        check_design(derived.with_changes(kp=300.0), "derived")


def test_a_field_read_only_at_another_value_is_refused_elsewhere() -> None:
    """Ė with the frontier supervisor (which reads no ė) is refused naming both; with Table 2 it designs."""
    robot = load_robot("planar_3dof")
    scenario = get_scenario("tracking").with_changes(error_rate_scale=0.5)
    with pytest.raises(InvalidParameterError, match=r"error_rate_scale.*supervisor is 'paper'"):
        design(robot, scenario)
    design(robot, scenario.with_changes(supervisor="paper"))
