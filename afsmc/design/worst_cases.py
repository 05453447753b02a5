"""Where a bound's layer model puts each joint's largest error: a plant of the set, the
disturbance's scale and shift, and when.

The bound of a smooth law is the largest over the late samples of its terms at each
(:class:`~afsmc.design.one_shift.OneShift`); the plant and disturbance that make those terms largest are
where the bound is nearest to being met, so :func:`model_worst_cases` hands them to the
falsifier to run first (the model is linear and quasi-static: the simulated worst lies near, not
necessarily at, its own). Several per joint, at shifts at least half the fastest disturbance
sine's period apart: the error ripples with the shift at that sine's period, and the model's
second peak can be the plant's first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from afsmc.design.error_bounds import ErrorBound, SetDynamics
from afsmc.design.layer_bounds import gain_swings, start_errors
from afsmc.design.layer_model import torque_corners
from afsmc.design.loop_model import layer_ratios
from afsmc.design.one_shift import OneShift
from afsmc.design.sizing import Design
from afsmc.model.uncertainty import SHAPE_SINES
from afsmc.model.uncertainty_set import PlantCase

#: The smooth laws (linear in a layer) the layer model predicts.
SMOOTH = ("afsmc", "fsmc", "smc-bl")


@dataclass(frozen=True)
class ModelWorst:
    """One of a joint's largest errors by the layer model.

    Attributes:
        joint: Joint index.
        time: The late sample where it comes [s].
        plant: The corner of the torque set, with the disturbance's scale.
        shift: How late the disturbance comes [s].
        value: The bound's terms there but the constant ones [rad].
    """

    joint: int
    time: float
    plant: PlantCase
    shift: float
    value: float


def model_worst_cases(plan: Design, controller: str, bound: ErrorBound, count: int) -> list[ModelWorst]:
    """Up to ``count`` of each joint's largest errors by ``controller``'s layer model, at shifts
    apart (module docstring); none for a law the layer model does not predict or without a bound."""
    if controller not in SMOOTH or not bound.bounded or bound.gain_range is None or count < 1:
        return []
    dyn = SetDynamics(plan)
    layer = plan.boundary_layer if controller == "smc-bl" else plan.surface_scale
    low, high = bound.gain_range
    middle, spread = layer_ratios(layer, low, high)
    model = dyn.layer
    shifted = OneShift(dyn, middle, spread, gain_swings(dyn, spread, controller == "afsmc"))
    totals = shifted.terms() + model.sampling_errors + start_errors(dyn, layer, low, high)[0]
    gap = math.pi / max(frequency for _, frequency, _ in SHAPE_SINES)
    corners, times = torque_corners(plan.uncertainty_set), model.times[model.late]
    found: list[ModelWorst] = []
    for j in range(plan.robot.nv):
        mine: list[ModelWorst] = []
        for sample in np.argsort(-totals[:, j], kind="stable"):
            corner, scale, shift = shifted.worst_at(int(sample), j)
            if all(abs(shift - other.shift) >= gap for other in mine):
                plant = replace(corners[corner], disturbance_scale=scale)
                mine.append(ModelWorst(j, float(times[sample]), plant, shift, float(totals[sample, j])))
            if len(mine) == count:
                break
        found += mine
    return found
