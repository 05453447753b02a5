"""What ``afsmc tune`` searches: the tunable scenario fields, their ranges and the defaults."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.validation import choice, count, flag, integer, number, positive_float
from afsmc.design.scenario import Scenario
from afsmc.experiments.runner import CONTROLLERS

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
class SearchRange:
    """The interval a tuned field is searched over (log scale when ``log``)."""

    low: float
    high: float
    log: bool = False

    def __post_init__(self) -> None:
        positive_float("low", self.low)
        if positive_float("high", self.high) <= self.low:
            raise InvalidParameterError("high", self.high, f"greater than low = {self.low:g}")
        flag("log", self.log)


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
    preset: str | Path
    space: dict[str, SearchRange]

    def __post_init__(self) -> None:
        choice("controller", self.controller, CONTROLLERS)
        count("trials", self.trials)
        if self.parallel is not None:
            count("parallel", self.parallel)
        number("chattering_weight", self.chattering_weight, minimum=0.0)
        integer("worst_case_samples", self.worst_case_samples, minimum=0)
        integer("seed", self.seed)
        if not self.space:
            raise InvalidParameterError("space", self.space, "a table of search ranges")
        for name in self.space:
            choice("space field", name, TUNABLE)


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
