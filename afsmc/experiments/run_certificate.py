"""What a run knows of its design's certificate: the verdict, the bound and the set, one warning line.

``afsmc run``, ``compare`` and ``matrix`` certify the design they run for the controller they
run (:func:`run_certificate`), record it in the result (:func:`certificate_record`) and print
one warning line when it fails or when the run's own plant lies outside the certified set
(:func:`certificate_warnings`).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from afsmc.design.certificate import Certificate, certify
from afsmc.design.error_bounds import BOUNDED
from afsmc.design.scenario import Scenario
from afsmc.design.sizing import Design
from afsmc.experiments.runner import checked_design
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.robot import RobotModel
from afsmc.model.uncertainty import Friction, PaperDisturbance
from afsmc.model.uncertainty_set import plant_case


def run_certificate(
    scenario: Scenario, controller: str, robot: RobotModel, control_dt: float, loop: DigitalLoop | None
) -> tuple[Certificate, Design] | None:
    """The certificate of the run's design for its controller (``None`` for one the certificate
    does not bound)."""
    if controller not in BOUNDED:
        return None
    plan = checked_design(robot, scenario, control_dt, loop)
    return certify(plan, controller, only=True), plan


def certificate_record(certificate: Certificate) -> dict[str, Any]:
    """The verdict, the bound, the settling time and the set, as a result records them."""
    bound = certificate.bounds[certificate.controller]
    record: dict[str, Any] = {
        "controller": certificate.controller,
        "ok": certificate.ok,
        "failures": certificate.failures(),
        "tolerance": certificate.tolerance,
        "settle_time": certificate.settle_time,
        "uncertainty": certificate.uncertainty.record(),
    }
    if bound.bounded:
        record["bound"] = bound.total.tolist()
    else:
        record["reason"] = bound.reason
    return record


def _scale(given: Friction | PaperDisturbance | None, stated: Friction | PaperDisturbance) -> float:
    """How many times the stated friction or disturbance a run's is, at most over the joints [-]."""
    if given is None:
        return 0.0
    if isinstance(given, Friction) and isinstance(stated, Friction):
        ratios = [
            np.divide(a, b, out=np.zeros_like(b), where=b > 0)
            for a, b in zip(
                (np.atleast_1d(x) for x in given.coefficients),
                (np.atleast_1d(x) for x in stated.coefficients),
                strict=True,
            )
        ]
        return float(max(np.max(r) for r in ratios))
    if isinstance(given, PaperDisturbance) and isinstance(stated, PaperDisturbance):
        ratio = np.divide(np.atleast_1d(given.weight), np.atleast_1d(stated.weight))
        return float(np.max(np.where(np.isfinite(ratio), ratio, 0.0)))
    return 0.0


def outside_set(plan: Design, scenario: Scenario) -> list[str]:
    """The entries of a run's plant (mismatch, friction, disturbance) that lie outside the certified set;
    its payload is the mismatch's and, while carried, a grasp's (picked before the run ends)."""
    grasp = scenario.grasp
    held = grasp.payload(plan.robot) if grasp is not None and grasp.pick < scenario.duration else 0.0
    case = plant_case(
        replace(scenario.mismatch, payload=scenario.mismatch.payload + held),
        _scale(plan.friction, plan.stated_friction),
        _scale(plan.disturbance, plan.stated_disturbance),
    )
    shift = 0.0 if plan.disturbance is None else plan.disturbance.delay
    return plan.uncertainty_set.outside(case, shift)


def certificate_warnings(certificate: Certificate, plan: Design, scenario: Scenario) -> list[str]:
    """At most one line on the certificate (the first failure and how many there are) and one on a
    plant outside the set."""
    lines = []
    failures = certificate.failures()
    if failures:
        more = f" (and {len(failures) - 1} more: afsmc design)" if len(failures) > 1 else ""
        lines.append(f"certificate of {certificate.controller} fails: {failures[0]}{more}")
    outside = outside_set(plan, scenario)
    if outside:
        lines.append(f"this run's plant lies outside the certified set: {'; '.join(outside)}")
    return lines
