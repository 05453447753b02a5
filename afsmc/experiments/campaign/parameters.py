"""The uncertain parameters a campaign can vary, and how one sample changes a run.

Adding a source of uncertainty is one entry in :data:`PARAMETERS`: a name, its unit, the
values it admits and a function that applies a value to the :class:`RunInputs` of a run
(the scenario, the initial-state offset and the digital loop). Measurement noise enters
through :class:`afsmc.model.digital_loop.DigitalLoop` (``noise_q``, ``noise_dq``), seeded per
sample so that every controller sees the same noise on the same sample.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace

from afsmc.core.exceptions import InvalidParameterError
from afsmc.design.scenario import Scenario
from afsmc.experiments.campaign.sampling import Distribution
from afsmc.model.grasp import Grasp
from afsmc.model.uncertainty import Friction, PaperDisturbance


@dataclass(frozen=True)
class RunInputs:
    """What a sample changes in a run.

    Attributes:
        scenario: The scenario, with the sample's plant parameters.
        q0_offset: Offset of q(0) from the scenario's start rule, per degree of freedom [rad].
        noise_q: Standard deviation of the noise on measured positions [rad]; ``None``
            when not sampled (the ``[loop]`` table's, or 0).
        noise_dq: Standard deviation of the noise on measured velocities [rad/s]; likewise.
    """

    scenario: Scenario
    q0_offset: tuple[float, ...]
    noise_q: float | None = None
    noise_dq: float | None = None


@dataclass(frozen=True)
class UncertainParameter:
    """One source of uncertainty.

    Attributes:
        name: Key in the ``[uncertain]`` table and column name in the results.
        unit: Unit of the values.
        description: One line for docs and ``--help``.
        minimum: Smallest admissible value.
        strict: True when ``minimum`` itself is not admissible.
        per_joint: True when one value is drawn per joint (columns ``name_1 … name_n``).
        apply: ``(inputs, value) -> inputs``; ``None`` for per-joint parameters, which
            :func:`apply_sample` handles by joint index (the initial-state offset).
    """

    name: str
    unit: str
    description: str
    minimum: float = -math.inf
    strict: bool = False
    per_joint: bool = False
    apply: Callable[[RunInputs, float], RunInputs] | None = None

    def check_support(self, distribution: Distribution) -> None:
        """Raise unless every value the distribution can draw is admissible."""
        low, _ = distribution.support()
        bad = low <= self.minimum if self.strict else low < self.minimum
        if bad:
            relation = ">" if self.strict else ">="
            raise InvalidParameterError(
                self.name,
                distribution,
                f"a distribution of values {relation} {self.minimum:g} {self.unit} (bound it with low)",
            )


def _friction(scenario: Scenario) -> Friction:
    return scenario.friction or Friction(viscous=0.0, coulomb=0.0)


def _scenario(change: Callable[[Scenario, float], Scenario]) -> Callable[[RunInputs, float], RunInputs]:
    def apply(inputs: RunInputs, value: float) -> RunInputs:
        return replace(inputs, scenario=change(inputs.scenario, value))

    return apply


def _set_payload(s: Scenario, v: float) -> Scenario:
    return s.with_changes(mismatch=replace(s.mismatch, payload=v))


def _set_grasp(s: Scenario, v: float) -> Scenario:
    return s.with_changes(grasp=replace(s.grasp or Grasp(), mass=v))


def _set_mass_scale(s: Scenario, v: float) -> Scenario:
    return s.with_changes(mismatch=replace(s.mismatch, mass_scale=v))


def _set_viscous(s: Scenario, v: float) -> Scenario:
    return s.with_changes(friction=replace(_friction(s), viscous=v))


def _set_coulomb(s: Scenario, v: float) -> Scenario:
    return s.with_changes(friction=replace(_friction(s), coulomb=v))


def _set_disturbance(s: Scenario, v: float) -> Scenario:
    return s.with_changes(disturbance=replace(s.disturbance or PaperDisturbance(), scale=v))


def _set_noise_q(inputs: RunInputs, v: float) -> RunInputs:
    return replace(inputs, noise_q=v)


def _set_noise_dq(inputs: RunInputs, v: float) -> RunInputs:
    return replace(inputs, noise_dq=v)


#: Parameters a campaign can vary, by name.
PARAMETERS: dict[str, UncertainParameter] = {
    p.name: p
    for p in (
        UncertainParameter(
            "payload", "kg", "point mass at the end effector", 0.0, apply=_scenario(_set_payload)
        ),
        UncertainParameter(
            "grasp_mass",
            "kg",
            "mass of the payload the plant picks up and puts down (the scenario's grasp, or at 3 s and 9 s)",
            0.0,
            apply=_scenario(_set_grasp),
        ),
        UncertainParameter(
            "mass_scale",
            "-",
            "factor on every link's mass and inertia",
            0.0,
            strict=True,
            apply=_scenario(_set_mass_scale),
        ),
        UncertainParameter(
            "friction_viscous",
            "N·m·s/rad",
            "viscous friction f_d of every joint",
            0.0,
            apply=_scenario(_set_viscous),
        ),
        UncertainParameter(
            "friction_coulomb",
            "N·m",
            "Coulomb friction f_s of every joint",
            0.0,
            apply=_scenario(_set_coulomb),
        ),
        UncertainParameter(
            "disturbance_scale",
            "-",
            "factor on the paper's disturbance τ_d(t)",
            0.0,
            apply=_scenario(_set_disturbance),
        ),
        UncertainParameter(
            "q0_offset", "rad", "offset of q(0) from the start rule, per joint", per_joint=True
        ),
        UncertainParameter(
            "noise_q", "rad", "std of the noise on measured positions", 0.0, apply=_set_noise_q
        ),
        UncertainParameter(
            "noise_dq", "rad/s", "std of the noise on measured velocities", 0.0, apply=_set_noise_dq
        ),
    )
}


def apply_sample(scenario: Scenario, values: Mapping[str, float], joints: int) -> RunInputs:
    """The inputs of a run of ``scenario`` with one sample's values.

    Args:
        scenario: The campaign's base scenario.
        values: Column name → value, as in a row of the sample table.
        joints: Degrees of freedom of the robot.
    """
    inputs = RunInputs(scenario, (0.0,) * joints)
    offset = [0.0] * joints
    for column, value in values.items():
        parameter = PARAMETERS.get(column)
        if parameter is not None and parameter.apply is not None:
            inputs = parameter.apply(inputs, float(value))
            continue
        name, _, index = column.rpartition("_")
        if (
            name in PARAMETERS
            and PARAMETERS[name].per_joint
            and index.isdigit()
            and 1 <= int(index) <= joints
        ):
            offset[int(index) - 1] = float(value)
        else:
            raise InvalidParameterError("sample column", column, f"one of {', '.join(PARAMETERS)}")
    return replace(inputs, q0_offset=tuple(offset))
