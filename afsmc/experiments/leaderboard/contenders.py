"""The controllers a leaderboard runs: each one's gains by the board's rule, or at its tuned knobs.

Both tracks build every controller through :func:`afsmc.design.equal_terms.equal_terms`: the
designed track with the rule's own gains, the tuned track with the knobs the tuner found.
A knob is a multiple of what the rule gives (1 is the rule), searched over :data:`SPACE`:

=============  ==========================================================  =============
knob           what it multiplies                                          range
=============  ==========================================================  =============
``bandwidth``  the surface's time scale: K_p × f, K_i × f² (λ × f)         0.5 – 2
``loop``       ρ, the per-period loop gain the layer (and CTC's ω) is      1/8 – 1
               sized for
``gain``       K̄, the torque the law reaches at its layer's edge           1/4 – 1
``low``        AFSMC's K_low (at most its K)                               1/4 – 2
``integral``   STA's β                                                     1/4 – 4
``observer``   the observer's bandwidth ℓ (within the design's cap)        1/4 – 4
=============  ==========================================================  =============

so that a tuned controller stays inside the same torque budget and loop-gain limit.
"""

from __future__ import annotations

from collections.abc import Mapping

from afsmc.control.controllers import Controller, ObserverSlidingModeControl, SuperTwistingControl
from afsmc.design.equal_terms import ComparedGains, Shares, equal_terms
from afsmc.design.sizing import Design, design
from afsmc.experiments.runner import build_controller

#: Each knob's search range (low, high), searched on a log scale.
SPACE: dict[str, tuple[float, float]] = {
    "bandwidth": (0.5, 2.0),
    "loop": (0.125, 1.0),
    "gain": (0.25, 1.0),
    "low": (0.25, 2.0),
    "integral": (0.25, 4.0),
    "observer": (0.25, 4.0),
}
#: The knobs of a controller the table below does not name (a law of K and Φ, like SMC-BL's).
DEFAULT_KNOBS = ("bandwidth", "loop", "gain")
#: The knobs each controller's tuner searches (those its law reads).
KNOBS: dict[str, tuple[str, ...]] = {
    "ctc": ("bandwidth", "loop"),
    "smc": ("bandwidth", "gain"),
    "smc-bl": ("bandwidth", "loop", "gain"),
    "fsmc": ("bandwidth", "loop", "gain"),
    "afsmc": ("bandwidth", "loop", "gain", "low"),
    "smc-sta": ("bandwidth", "loop", "gain", "integral"),
    "smc-dob": ("bandwidth", "loop", "gain", "observer"),
}


def knobs_of(controller: str) -> tuple[str, ...]:
    """The knobs a controller's tuner searches: :data:`KNOBS`, else :data:`DEFAULT_KNOBS`."""
    return KNOBS.get(controller, DEFAULT_KNOBS)


def contender_gains(plan: Design, knobs: Mapping[str, float] | None = None) -> ComparedGains:
    """The rule's gains on the nominal design, or (with ``knobs``) on the design they retune.

    The surface and the loop-gain limit are the design's inputs, so a knob on them designs
    again; the others move the laws inside the rule's limits (:class:`Shares`).
    """
    if not knobs:
        return equal_terms(plan)
    f, g = knobs.get("bandwidth", 1.0), plan.gains
    retuned = plan.scenario.with_changes(
        kp=tuple(f * g.kp),
        ki=tuple(f * f * g.ki),
        kd=tuple(g.kd),
        loop_gain=knobs.get("loop", 1.0) * plan.loop_gain_limit,
    )
    shares = Shares(**{k: float(knobs[k]) for k in ("gain", "low", "integral", "observer") if k in knobs})
    return equal_terms(design(plan.robot, retuned, plan.control_dt), shares)


def build_contender(name: str, gains: ComparedGains) -> Controller:
    """The controller ``name`` with the gains of the rule (see :data:`afsmc.CONTROLLERS`)."""
    plan = gains.plan
    if name == "smc-sta":
        return SuperTwistingControl(plan.tracking(), gains.root_gain, gains.integral_gain)
    if name == "smc-dob":
        o = gains.observer
        return ObserverSlidingModeControl(
            plan.tracking(), gains.observer_gain, gains.observer_layer, o.coefficient, o.bandwidth
        )
    return build_controller(name, plan)
