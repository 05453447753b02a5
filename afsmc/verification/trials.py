"""What the falsifier varies: one point of the uncertainty set, and how the search picks them.

A :class:`Trial` is a plant of the set (its inertia, friction and disturbance), the disturbance's
shift, the sensor's noise (a share of the set's largest, and a seed), the delay and the
actuator lag. The search takes, in order, the corners of the plant's box (each with a random
noise seed, and a shift and lag from strata of their ranges), the plants and shifts where the
bound's own layer model puts each joint's largest error, random points of the whole set,
and then points an optimizer (Optuna's TPE, one study per joint) proposes to make each joint's
ratio |e_j|/bound_j larger.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from afsmc.design.worst_cases import ModelWorst
from afsmc.model.uncertainty_set import PlantCase, StatedSet

#: Share of the budget spent on random points before the optimizer takes over [-].
RANDOM_SHARE = 0.3
#: The entries of a trial that make its plant.
PLANT_ENTRIES = ("mass_scale", "inertia_scale", "payload", "friction_scale", "disturbance_scale")
#: The continuous entries of a trial, each drawn within a range of the set.
CONTINUOUS = (
    "mass_scale",
    "inertia_scale",
    "payload",
    "friction_scale",
    "disturbance_scale",
    "disturbance_shift",
    "noise_share",
    "actuator_lag",
)


@dataclass(frozen=True)
class Trial:
    """One run of the falsifier: a point of the uncertainty set.

    Attributes:
        run: Run index.
        phase: ``"corner"``, ``"model"``, ``"random"`` or ``"search"``.
        mass_scale, inertia_scale: Factors on the links' masses and rotational inertias [-].
        payload: Payload at the end effector [kg].
        friction_scale, disturbance_scale: Factors on the stated friction and disturbance [-].
        disturbance_shift: How late the disturbance comes [s].
        noise_share: Share of the set's largest sensor noise [-].
        noise_seed: Seed of the sensor's noise.
        delay: Computation delay [control periods].
        actuator_lag: Actuator time constant [s].
    """

    run: int
    phase: str
    mass_scale: float
    inertia_scale: float
    payload: float
    friction_scale: float
    disturbance_scale: float
    disturbance_shift: float
    noise_share: float
    noise_seed: int
    delay: int
    actuator_lag: float

    @property
    def plant(self) -> PlantCase:
        """The plant of the set this trial runs."""
        return PlantCase(
            self.mass_scale, self.inertia_scale, self.payload, self.friction_scale, self.disturbance_scale
        )

    def values(self) -> dict[str, Any]:
        """The trial as a row's columns."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


#: (name, type) of a trial's columns.
TRIAL_COLUMNS = tuple(
    (f.name, "int" if f.name in ("run", "noise_seed", "delay") else "str" if f.name == "phase" else "float")
    for f in fields(Trial)
)


def ranges(stated: StatedSet) -> dict[str, tuple[float, float]]:
    """The range of each continuous entry of a trial over the set."""
    return {
        "mass_scale": stated.mass_scale,
        "inertia_scale": stated.inertia_scale,
        "payload": stated.payload,
        "friction_scale": stated.friction_scale,
        "disturbance_scale": stated.disturbance_scale,
        "disturbance_shift": stated.disturbance_shift,
        "noise_share": (0.0, 1.0),
        "actuator_lag": stated.actuator_lag,
    }


def trial(run: int, phase: str, values: dict[str, float], seed: int, delay: int) -> Trial:
    """A trial from its continuous values, noise seed and delay."""
    return Trial(
        run, phase, **{k: float(values[k]) for k in CONTINUOUS}, noise_seed=int(seed), delay=int(delay)
    )


def corner_trials(stated: StatedSet, seed: int, budget: int) -> list[Trial]:
    """The corners of the plant's box (at most ``budget``), each with a random noise seed and delay,
    and a shift and lag drawn from strata of their ranges (:func:`stratified`)."""
    rng = np.random.default_rng([seed, 0])
    box = ranges(stated)
    cases = stated.corners()[:budget]
    times = {name: stratified(rng, box[name], len(cases)) for name in ("disturbance_shift", "actuator_lag")}
    out: list[Trial] = []
    for i, case in enumerate(cases):
        values = {name: getattr(case, name) for name in PLANT_ENTRIES}
        values |= {name: float(drawn[i]) for name, drawn in times.items()}
        values["noise_share"] = 1.0
        delay = int(rng.integers(stated.delay[0], stated.delay[1] + 1))
        out.append(trial(len(out), "corner", values, int(rng.integers(2**31)), delay))
    return out


def model_trials(stated: StatedSet, seed: int, start: int, cases: Sequence[ModelWorst]) -> list[Trial]:
    """The layer model's worst cases (:mod:`afsmc.design.worst_cases`) as trials numbered from
    ``start``: each plant and shift at the set's largest noise, delay and actuator lag."""
    rng = np.random.default_rng([seed, 3])
    out: list[Trial] = []
    for case in cases:
        values = {name: getattr(case.plant, name) for name in PLANT_ENTRIES}
        values |= {
            "disturbance_shift": case.shift,
            "noise_share": 1.0,
            "actuator_lag": stated.actuator_lag[1],
        }
        out.append(trial(start + len(out), "model", values, int(rng.integers(2**31)), stated.delay[1]))
    return out


def stratified(rng: np.random.Generator, bounds: tuple[float, float], count: int) -> np.ndarray:
    """``count`` points of ``bounds``, one in each of ``count`` equal strata, in random order (a Latin
    hypercube's column): the error depends on when the disturbance comes in no smooth way (its steps
    meet different parts of the motion), so the corners see the whole range of shifts rather than
    ``count`` draws that may cluster."""
    low, high = bounds
    return low + (high - low) * (rng.permutation(count) + rng.uniform(size=count)) / max(count, 1)


def random_trials(stated: StatedSet, seed: int, start: int, count: int) -> list[Trial]:
    """``count`` points drawn uniformly over the set, numbered from ``start``."""
    rng = np.random.default_rng([seed, 1])
    box = ranges(stated)
    out: list[Trial] = []
    for i in range(count):
        values = {name: rng.uniform(*box[name]) for name in CONTINUOUS}
        delay = int(rng.integers(stated.delay[0], stated.delay[1] + 1))
        out.append(trial(start + i, "random", values, int(rng.integers(2**31)), delay))
    return out


def plan_budget(stated: StatedSet, runs: int, model: int = 0) -> tuple[int, int, int, int]:
    """(corners, model, random, search): how a budget of ``runs`` is split, with ``model`` of the
    layer model's worst cases offered (they take from the random points' share)."""
    corners = min(len(stated.corners()), runs)
    share = min(runs - corners, max(0, math.ceil(RANDOM_SHARE * runs)))
    model = min(model, share)
    return corners, model, share - model, runs - corners - share
