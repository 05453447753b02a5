"""What ``afsmc tune`` searches: the tunable scenario fields, their ranges and the defaults."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.validation import MAX_RUNS, MAX_SEED, choice, count, flag, integer, number, positive_float
from afsmc.design.sizing import Design
from afsmc.experiments.runner import CONTROLLERS

#: Scenario fields that ``afsmc tune`` can search; kf_min and kf_max are the ends of kf_range.
TUNABLE = ("kp", "ki", "kd", "k_r", "k_f", "loop_gain", "rate_loop_gain", "kf_min", "kf_max", "error_scale")
#: Fields searched by default, per controller (each over [value/2, 2·value], log scale).
DEFAULT_SPACE = {
    "ctc": ("kp", "ki", "kd"),
    "smc": ("kp", "ki", "kd", "k_r"),
    "smc-bl": ("kp", "ki", "kd", "k_r", "loop_gain"),
    "fsmc": ("kp", "ki", "kd", "loop_gain", "rate_loop_gain", "k_f"),
    "afsmc": ("kp", "ki", "kd", "loop_gain", "rate_loop_gain", "kf_min", "kf_max"),
    "smc-sta": ("kp", "ki", "kd"),
    "smc-dob": ("kp", "ki", "kd", "k_r", "loop_gain"),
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
        space: Tuned field → search range; empty: :func:`default_space` of the design.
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
        integer("trials", self.trials, minimum=1, maximum=MAX_RUNS)
        if self.parallel is not None:
            count("parallel", self.parallel)
        number("chattering_weight", self.chattering_weight, minimum=0.0)
        integer("worst_case_samples", self.worst_case_samples, minimum=0)
        integer("seed", self.seed, minimum=0, maximum=MAX_SEED)
        for name in self.space:
            choice("space field", name, TUNABLE)


def design_values(plan: Design) -> dict[str, float]:
    """The tunable fields as the design sets them, one number each (the mean over joints)."""
    return {
        "kp": float(np.mean(plan.gains.kp)),
        "ki": float(np.mean(plan.gains.ki)),
        "kd": float(np.mean(plan.gains.kd)),
        "k_r": float(np.mean(plan.k_r)),
        "k_f": float(np.mean(plan.k_f)),
        "kf_min": max(float(np.mean(plan.kf_low)), 1e-9),
        "kf_max": float(np.mean(plan.kf_high)),
        "loop_gain": plan.loop_gain_limit,
        "rate_loop_gain": plan.rate_loop_gain,
        "error_scale": float(np.mean(plan.error_scale)),
    }


def default_space(values: Mapping[str, float], controller: str) -> dict[str, SearchRange]:
    """[value/2, 2·value] on a log scale for each field the controller uses (one value for all joints)."""
    return {k: SearchRange(values[k] / 2.0, values[k] * 2.0, True) for k in DEFAULT_SPACE[controller]}
