"""The certificate as text: the conditions per joint, each controller's bound, the verdict."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from afsmc.design.certificate import Certificate

MARK = {True: "✓", False: "✗"}


def format_certificate(c: Certificate) -> str:
    """Conditions of the certified controller with ✓/✗, every controller's bound, then the failures."""
    width = max(16, *(len(j.name) for j in c.joints))
    head = f"{'joint':<{width}} {'effort':>9} {'budget':>9} {'K_low':>9} {'Δ̄':>9} {'margin':>8}  "
    head += f"{'noise':>8}  {'e bound [rad]':>13}"
    lines = [
        f"design of {c.scenario} on {c.robot} ({c.mode}), verdict for {c.controller}",
        f"uncertainty set: {c.uncertainty.describe()}",
        head,
    ]
    for j in c.joints:
        sliding = j.smallest_gain >= (1.0 + c.required_margin) * j.uncertainty
        budget = not j.effort_stated or j.motion_torque + j.reaching_gain <= j.effort_limit * (1 + 1e-9)
        quiet = j.noise_torque <= j.noise_limit * (1.0 + 1e-6)
        effort = (
            f"{j.effort_limit:9.4g}" if j.effort_stated else f"{'(' + format(j.effort_limit, '.3g') + ')':>9}"
        )
        bound = "none" if j.error_bound == float("inf") else f"{j.error_bound:.3g}"
        within = j.error_bound <= c.tolerance
        lines.append(
            f"{j.name:<{width}} {effort} {j.torque_budget:9.4g}{MARK[budget]}{j.smallest_gain:9.4g} "
            f"{j.uncertainty:9.4g} {j.sliding_margin:7.2f}{MARK[sliding]} "
            f"{j.noise_torque:8.2g}{MARK[quiet]} {bound:>12}{MARK[within]}"
        )
    lines.append(f"error bound of each controller after {_settle(c)} [rad], noise at 99.7 % over the run:")
    for name, each in c.bounds.items():
        values = "none: " + each.reason if not each.bounded else " ".join(f"{x:.3g}" for x in each.total)
        lines.append(f"  {name:<8} {MARK[c.verdict(name)]} {values}")
    margin = "unstable" if c.delay_margin < 0 else f"stable with {c.delay_margin} more sample(s)"
    loop = c.joints[0].loop_gain if c.joints else 0.0
    lines.append(
        f"loop of {c.controller}: gain {loop:.3g} on the lightest plant, {c.delay} sample(s) of delay not "
        f"predicted away: {margin}; sliding margin needed μ = {c.required_margin:g}"
    )
    lines += [f"warning: {w}" for w in c.warnings]
    failures = c.failures()
    verdict = f"certificate: ok (tracks within {c.tolerance:g} rad on every plant of the set)"
    lines.append(verdict if not failures else f"certificate: {len(failures)} condition(s) fail")
    lines += [f"  {f}" for f in failures]
    return "\n".join(lines)


def _settle(c: Certificate) -> str:
    return "the settling time" if c.settle_time is None else f"{c.settle_time:g} s"
