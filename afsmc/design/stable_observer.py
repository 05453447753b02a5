"""An observer fast enough for the sampled loop: the slowest bandwidth that keeps it stable over the set.

The design picks each joint's observer bandwidth by the error it predicts (lag and noise,
:class:`afsmc.design.estimation.ErrorPrediction`). That prediction does not see the loop the
observer closes through the torque it predicts with the model's inertia: with a payload the
model does not have, that loop can grow (panda and user_arm.urdf on the realistic loop,
docs/decisions.md). :func:`stable_observer` finds the slowest uniform bandwidth of the ones the
design tries, faster than the design's slowest joint's, with which the sampled loop's model
(:func:`afsmc.design.loop_model.loop_radius`) is stable at every reaching slope the design's
laws use, on every plant of the set.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.loop_model import layer_ratios, loop_radius
from afsmc.design.noise import observer_bandwidths
from afsmc.design.sizing import Design


def reaching_slopes(plan: Design) -> tuple[Vector, ...]:
    """K/S of the design's laws: FSMC's k_f, and AFSMC's largest gain and the middle of its layer
    S/K over the supervisor's range (what the certificate takes the loop at), per joint."""
    layer = plan.surface_scale
    middle = layer_ratios(layer, plan.kf_low, plan.kf_high)[0]
    return plan.k_f / layer, 1.0 / middle, plan.kf_high / layer


def loop_is_stable(plan: Design, slopes: tuple[Vector, ...]) -> bool:
    """True when the sampled loop's one-period map has a spectral radius below 1 at every slope."""
    return all(loop_radius(plan, slope)[0] < 1.0 for slope in slopes)


def stable_observer(
    plan: Design,
    redesign: Callable[[float], Design] | None = None,
    slopes: tuple[Vector, ...] | None = None,
) -> Design | None:
    """The design with the slowest uniform observer bandwidth, of those the design tries above its
    slowest joint's, whose loop is stable (:func:`loop_is_stable`); ``None`` if none is.

    Args:
        plan: A design whose loop runs an observer.
        redesign: The design made again with a bandwidth [rad/s] (it sizes its own layer); without
            it, the bandwidth replaces the design's with the layer kept.
        slopes: The slopes to hold the loop stable at; by default the design's laws'
            (:func:`reaching_slopes`, of each design tried).
    """
    slowest = float(np.min(np.asarray(plan.loop.observer_bandwidth, dtype=float)))
    for width in sorted(w for w in observer_bandwidths(plan.control_dt, slowest) if w > slowest):
        if redesign is None:
            faster = replace(plan, loop=replace(plan.loop, observer_bandwidth=width))
        else:
            faster = redesign(width)
        if loop_is_stable(faster, slopes or reaching_slopes(faster)):
            return faster
    return None
