"""docs/results.md's text, made from the recorded runs of `afsmc reproduce` (docs_results.py): the
blocks ``table-3``, ``table-4``, ``frontier-setup``, ``frontier``, ``frontier-findings`` and
``realistic`` of docs_blocks.py. Every number comes from the record or from the code that ran it.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

import numpy as np

from afsmc.core.markdown import markdown_table, span
from docs_results import comparison, frontiers, loop_comparisons


def _joints(indices: Any) -> str:
    """``joint 1`` / ``joints 1, 3`` / ``every joint``-free list of 0-based ``indices``."""
    names = [str(int(j) + 1) for j in indices]
    return ("joint " if len(names) == 1 else "joints ") + ", ".join(names)


def _pct(values: Any) -> str:
    return ", ".join(f"{x:.2g}" for x in values)


def paper_text(data: dict[str, Any], name: str) -> str:
    """A paper table (ours, with Table 2's supervisor) and what it says: orderings, chattering, ratios."""
    comp = comparison(data, name)
    m, paper = comp.metrics, comp.scenario.paper
    n = m["smc"].iae.size
    head = ["", *[f"IAE j{j + 1}" for j in range(n)], *[f"ITAE j{j + 1}" for j in range(n)]]
    rows = [[c.upper(), *[f"{x:.4g}" for x in (*m[c].iae, *m[c].itae)]] for c in ("smc", "fsmc", "afsmc")]
    checks = comp.orderings()
    missed = [(index, j) for index, j, holds in checks if not holds]
    if missed:
        order = [
            f"{index.upper()} of joint {j + 1}: "
            + " < ".join(c.upper() for c in sorted(m, key=lambda c: getattr(m[c], index)[j]))
            for index, j in missed
        ]
        verdict = (
            f"AFSMC < FSMC < SMC holds for {len(checks) - len(missed)} of {len(checks)}; not for "
            + "; ".join(order)
        )
    else:
        verdict = "AFSMC < FSMC < SMC holds on every joint for IAE and ITAE"
    ratios = comp.chattering_ratios()
    worst = 100 * max(max(ratios[c]) for c in ("fsmc", "afsmc"))
    ours = m["afsmc"].iae / m["fsmc"].iae
    theirs = np.array(paper.iae["afsmc"]) / np.array(paper.iae["fsmc"])
    lines = [
        *markdown_table(head, rows),
        "",
        f"{verdict} (IAE [rad·s], ITAE [rad·s²], {len(checks)} orderings). The chattering index of FSMC "
        f"and AFSMC is at most {worst:.2g} % of SMC's on every joint (the requirement: at most 5 %). "
        f"AFSMC/FSMC IAE is {span(ours, '.2f')} here against {span(theirs, '.2f')} in the paper.",
    ]
    smc_first = [j for index, j in missed if index == "iae" and m["smc"].iae[j] < m["fsmc"].iae[j]]
    if smc_first:
        from afsmc.model.robot import RobotModel

        robot = RobotModel.planar_arm()
        trajectory = comp.scenario.trajectory(robot)
        start = float(np.max(np.abs(trajectory(0.0)[0] - comp.scenario.initial_state(robot, trajectory))))
        itae_lost = all(m["smc"].itae[j] > max(m["fsmc"].itae[j], m["afsmc"].itae[j]) for j in range(n))
        lines += [
            "",
            f"Where SMC wins ({_joints(smc_first)}, IAE), the arm starts at {comp.scenario.start}, "
            f"{start:.2g} rad from $q_d(0)$: while $s$ is brought to zero, SMC's {paper.k_r:g} N·m relay "
            f"({paper.k_r / paper.k_f:.2g} times FSMC's {paper.k_f:g} N·m output gain, and the fuzzy law "
            "saturates at $K_f$) reaches the surface sooner. "
            + ("SMC still loses on ITAE on every joint." if itae_lost else "It wins on ITAE there too."),
        ]
    return "\n".join(lines)


def _below(frontier: Any, supervisor: str) -> Any:
    """How far below the frontier [%], per joint and then for the sums (> 0: below)."""
    from afsmc.experiments.frontier import verdict

    return 100.0 * (np.exp(verdict(frontier, supervisor).margin) - 1.0)


def _outside_cell(frontier: Any, supervisor: str) -> str:
    from afsmc.experiments.frontier import verdict

    v = verdict(frontier, supervisor)
    joints = np.flatnonzero(v.outside[:-1])
    where = "every joint" if joints.size == v.outside.size - 1 else _joints(joints)
    return f"yes ({where})" if v.outside[-1] else ("no" if not joints.size else f"no (but {where})")


def _ratio_cell(values: Any) -> str:
    """Ratios per joint, those at least 5 % below 1 in bold."""
    from afsmc.experiments.frontier.report import MEAN_GAIN_ADVANTAGE

    return ", ".join(f"**{x:.3g}**" if x <= 1 - MEAN_GAIN_ADVANTAGE else f"{x:.3g}" for x in values)


def frontier_tables(data: dict[str, Any]) -> str:
    """Where each AFSMC lies against the fixed gains, and against FSMC at its own mean gain."""
    from afsmc.experiments.frontier import verdict

    found = frontiers(data)
    sups = ("frontier", "paper")
    head = ["setting"]
    for sup in ("frontier supervisor", "Table 2"):
        head += [f"{sup}: below the frontier, joints; Σ [%]", "outside (Σ)"]
    rows = []
    for f in found:
        row = [f.setting.label]
        for sup in sups:
            below = _below(f, sup)
            row += [f"{_pct(below[:-1])}; {below[-1]:.2g}", _outside_cell(f, sup)]
        rows.append(row)
    ratios = []
    for f in found:
        row = [f.setting.label]
        for sup in sups:
            v = verdict(f, sup)
            row.append(f"{_ratio_cell(v.iae_ratio)}; {_ratio_cell(v.chattering_ratio)}")
        ratios.append(row)
    saturated = max(float(np.nanmax(p.saturation)) for f in found for p in f.fixed_gains)
    return "\n".join(
        [
            *markdown_table(head, rows),
            "",
            f"The largest saturation share of any run is {100 * saturated:.2g} %. Against FSMC held at "
            "its own mean gain (IAE ratio; chattering ratio, per joint; in bold where at least 5 % below 1):",
            "",
            *markdown_table(["setting", "frontier supervisor", "Table 2"], ratios),
        ]
    )


def _setting(found: list[Any], label: str) -> Any:
    return next(f for f in found if f.setting.label == label)


def frontier_findings(data: dict[str, Any]) -> str:
    """The frontier's findings, each number computed from the record."""
    from afsmc.experiments.frontier import verdict

    found = frontiers(data)
    v = {f.setting.label: verdict(f, "frontier") for f in found}
    below = {f.setting.label: _below(f, "frontier") for f in found}
    out = [f.setting.label for f in found if v[f.setting.label].outside[-1]]
    inside = [f"{label} ({below[label][-1]:.2g} %)" for label in v if label not in out]
    beats = [label for label in v if v[label].beats_its_mean_gain]
    nearest = min(v, key=lambda label: float(np.max(v[label].iae_ratio)))
    near = v[nearest]
    lines = [
        f"* **The frontier supervisor is strictly outside the frontier in {len(out)} settings of "
        f"{len(found)}**, in the sums over joints: "
        + "; ".join(
            f"{label} ({below[label][-1]:.2g} % less IAE than the frontier at its chattering)"
            for label in out
        )
        + (f". It is not outside it in {', '.join(inside)}." if inside else ".")
        + (
            f" {len(beats)} settings meet the other bar (at least 5 % less IAE on every joint than FSMC "
            "at its own mean gain, at no more chattering)"
            if beats
            else " No setting meets the other bar (at least 5 % less IAE on every joint than FSMC at its "
            "own mean gain, at no more chattering)"
        )
        + f"; the nearest is {nearest}: IAE ratios {_pct(near.iae_ratio)} at chattering ratios "
        f"{_pct(near.chattering_ratio)}.",
    ]
    grasp = _setting(found, "pick-and-place with the grasp")
    table2 = _below(grasp, "paper")
    k_low, k_high = grasp.fixed[0].gain, grasp.fixed[-1].gain
    share = 100 * np.mean((grasp.adaptive["paper"][0].gain - k_low) / (k_high - k_low))
    lines.append(
        "* **With the grasp** FSMC's chattering is a friction limit cycle at rest, worst at the extended "
        "arm after the release, where more gain buys almost no error; while the arm moves, more gain cuts "
        "the error at no extra chattering. The frontier supervisor sees its own chattering and spends the "
        f"gain accordingly: {below[grasp.setting.label][-1]:.2g} % below the frontier in the sums "
        f"({span(below[grasp.setting.label][:-1], '.2g')} % per joint). Table 2 sees only $e$, $\\dot e$; "
        f"its mean gain sits at {share:.0f} % of the range, {table2[-1]:.2g} % from the frontier in the sums."
    )
    pick = _setting(found, "pick-and-place")
    iae, chattering = (np.array([getattr(p, k) for p in pick.fixed]) for k in ("iae", "chattering"))
    moves = 100 * (iae.max(axis=0) / iae.min(axis=0) - 1)
    point, _ = pick.adaptive["frontier"]
    gaining = np.flatnonzero(v["pick-and-place"].outside[:-1])
    if gaining.size:
        to_top = 100 * (point.iae[gaining] / iae[-1, gaining] - 1)
        saved = 100 * (1 - point.chattering[gaining] / chattering[-1, gaining])
        mean_iae = 100 * (1 - v["pick-and-place"].iae_ratio[gaining])
        mean_chat = 100 * (1 - v["pick-and-place"].chattering_ratio[gaining])
        lines.append(
            "* **Pick-and-place: a chattering saving more than an error saving.** The error is the start "
            "far from $q_d(0)$, whose IAE the surface's own bandwidth sets: IAE moves "
            f"{_pct(moves)} % over the whole gain range, per joint. The supervisor runs a high gain while "
            f"the error is large and a low one in the holds: on {_joints(gaining)}, within "
            f"{float(np.max(np.abs(to_top))):.2g} % of the IAE of $K_{{\\text{{high}}}}$ at "
            f"{span(saved, '.2g')} % less "
            f"chattering, and {span(mean_iae, '.2g')} % less IAE at {span(mean_chat, '.2g')} % less "
            "chattering than FSMC at its own mean gain."
        )
    track = _setting(found, "tracking")
    iae, chattering = (np.array([getattr(p, k) for p in track.fixed]) for k in ("iae", "chattering"))
    gains = np.array([p.gain for p in track.fixed])
    power = np.log(iae[-1] / iae[0]) / np.log(gains[-1] / gains[0])
    spread = 100 * (chattering.max(axis=0) / chattering.min(axis=0) - 1)
    point, _ = track.adaptive["frontier"]
    lines.append(
        "* **Tracking with the exact state has little to trade.** Over the whole range the chattering of "
        f"$u_r$ moves {span(spread, '.2g')} % per joint while the IAE goes like $K^{{-p}}$, p = "
        f"{span(-power, '.2f')}: "
        "the top of the range is nearly the best constant gain, and a supervisor can at best match it. The "
        f"frontier supervisor runs at mean gains {span(point.gain, '.0f')} N·m (the range: "
        f"{span(gains[0], '.0f')}–{span(gains[-1], '.0f')}) and is {below['tracking'][-1]:.2g} % from the "
        "frontier in the sums."
    )
    for label in ("realistic loop, grasp", "realistic loop, tracking"):
        r = v[label]
        traded = [
            f"joint {j + 1}: {100 * (r.iae_ratio[j] - 1):.2g} % more IAE for "
            f"{100 * (1 - r.chattering_ratio[j]):.2g} % less chattering"
            for j in range(r.iae_ratio.size)
            if r.iae_ratio[j] > 1 and r.chattering_ratio[j] < 1
        ]
        lines.append(
            f"* **{label[0].upper()}{label[1:]}**: against FSMC at its own mean gain, IAE ratios "
            f"{span(r.iae_ratio, '.3g')} and chattering ratios {span(r.chattering_ratio, '.3g')}"
            + (f" (it trades on {'; '.join(traded)})" if traded else "")
            + f"; {below[label][-1]:.2g} % from the frontier in the sums, "
            f"{_pct(below[label][:-1])} % per joint."
        )
    table2 = [verdict(f, "paper") for f in found]
    iae_all = np.concatenate([t.iae_ratio for t in table2])
    chat_all = np.concatenate([t.chattering_ratio for t in table2])
    worst = max(
        (
            (f.setting.label, j, float(t.iae_ratio[j]))
            for f, t in zip(found, table2, strict=True)
            for j in range(t.iae_ratio.size)
        ),
        key=lambda w: abs(w[2] - 1),
    )
    lines.append(
        "* **Table 2 is close to the constant gain it averages to**: against FSMC at its own mean gain its "
        f"IAE ratios span {span(iae_all, '.3g')} and its chattering ratios {span(chat_all, '.3g')} over "
        f"every setting and joint; the farthest from 1 is joint {worst[1] + 1} of {worst[0]} "
        f"({worst[2]:.3g})."
    )
    return "\n".join(lines)


def setup_text(data: dict[str, Any]) -> str:
    """What the frontier's settings are, from the code that runs them."""
    from afsmc.design.paper import get_scenario
    from afsmc.experiments.frontier import SETTINGS, SWEEP_POINTS
    from afsmc.experiments.frontier.report import OUTSIDE_MARGIN
    from afsmc.model.grasp import arm_mass
    from afsmc.model.robot import RobotModel

    robot = RobotModel.planar_arm()
    grasp = get_scenario("pick-place-grasp").grasp
    loops = {s.loop.describe() for s in SETTINGS if s.loop is not None}
    periods = {s.control_dt for s in SETTINGS if s.control_dt is not None}
    return (
        f"An AFSMC is **strictly outside** the frontier when, given {100 * OUTSIDE_MARGIN:g} % more IAE and "
        f"{100 * OUTSIDE_MARGIN:g} % more chattering, it would still lie below the frontier and no fixed "
        'gain would be as good in both; "below the frontier" is how much less IAE it has than the frontier '
        f"at its own chattering. In each setting FSMC runs at {SWEEP_POINTS} fixed gains evenly over the "
        "supervisor's range. "
        "Settings: the paper's tracking and pick-and-place, the pick-and-place with the grasp (a "
        f"{grasp.payload(robot):.3g} kg cube, {100 * grasp.share:.0f} % of the arm's "
        f"{arm_mass(robot):.3g} kg, picked up at {grasp.pick:g} s and put down at {grasp.place:g} s), and "
        f"the grasp and tracking on the realistic loop ({', '.join(f'{1 / p:g} Hz' for p in periods)}; "
        f"{'; '.join(loops)})."
    )


def realistic_text(data: dict[str, Any]) -> str:
    """The observer loop's ratios to the exact state, the requirement, and what the other loops did."""
    from afsmc.experiments import realistic

    found = loop_comparisons(data)
    smooth = ("fsmc", "afsmc")
    rows, largest = [], []
    for comp in found:
        for c in smooth:
            m, status = comp.loops[realistic.REQUIRED_LOOP][c]
            iae, chat = m.iae / comp.exact[c].iae, m.chattering / comp.exact[c].chattering
            rows.append([comp.label, c.upper(), f"{_ratios(iae)}", f"{_ratios(chat)}", status])
            largest += [(float(iae[j]), float(chat[j]), comp.label, j, c) for j in range(iae.size)]
    verdicts = [realistic.requirement_holds(comp, c) for comp in found for c in smooth]
    top_iae, top_chat = max(largest), max(largest, key=lambda x: x[1])
    read, difference = (label for label in realistic.LOOPS if label != realistic.REQUIRED_LOOP)

    def other(loop: str) -> tuple[Any, Any, list[str]]:
        iae, chat, lost = [], [], []
        for comp in found:
            for c in smooth:
                m, status = comp.loops[loop][c]
                iae.append(m.iae / comp.exact[c].iae)
                chat.append(m.chattering / comp.exact[c].chattering)
                if status != "ok":
                    lost.append(f"{status} for {c.upper()} on {comp.label}")
        return np.concatenate(iae), np.concatenate(chat), lost

    read_iae, read_chat, read_lost = other(read)
    diff_iae, _, diff_lost = other(difference)
    smc = []
    for comp in found:
        runs = [data["realistic"][comp.label]["exact"]["smc"]["status"]]
        runs += [comp.loops[loop]["smc"][1] for loop in comp.loops]
        failed = Counter(status for status in runs if status != "ok")
        if failed:
            counts = ", ".join(f"{status} in {k}" for status, k in failed.items())
            smc.append(f"{comp.label}: {counts} of its {len(runs)} runs")
    tracked = [comp.label for comp in found if not any(comp.label in line for line in smc)]
    rate = f"{1 / realistic.CONTROL_DT:g} Hz"
    relay = "; ".join(smc) or "it tracks everywhere"
    described = "; ".join(f"{label}: {loop.describe()}" for label, loop in realistic.LOOPS.items())
    return "\n".join(
        [
            f"The loops, at {rate}: {described}. Ratios noisy/exact, per joint, on "
            f"the loop {realistic.REQUIRED_LOOP}:",
            "",
            *markdown_table(
                ["robot, scenario", "controller", "IAE ratio", "chattering ratio", "status"], rows
            ),
            "",
            f"The project's target (IAE at most {realistic.IAE_LIMIT:g}×, chattering at most "
            f"{realistic.CHATTERING_LIMIT:g}× the exact-state loop's, every joint, no divergence) **holds in "
            f"{sum(map(bool, verdicts))} of {len(verdicts)} runs**: the largest IAE ratio is "
            f"{_where(top_iae, 0)} and the largest chattering ratio {_where(top_chat, 1)}.",
            "",
            f"With a read velocity ({read}) the IAE ratios are {span(read_iae, '.2g')}× with chattering "
            f"≤ {float(np.max(read_chat)):.2g}×"
            + (f", and {', '.join(read_lost)}" if read_lost else "")
            + f"; the filtered difference gives IAE ratios up to {float(np.nanmax(diff_iae)):.2g}×"
            + (f" and {', '.join(diff_lost)}" if diff_lost else "")
            + f", which is why the observer exists. SMC's relay at {rate}, the exact state included: {relay}"
            + (f"; it tracks on {' and '.join(tracked)}" if smc and tracked else "")
            + ": a relay needs a fast loop. The full tables, SMC and all three estimators, are in the "
            "report.",
        ]
    )


def _ratios(values: Any) -> str:
    return ", ".join(f"{x:.3g}" for x in values)


def _where(entry: tuple[float, float, str, int, str], index: int) -> str:
    """A ratio of (IAE ratio, chattering ratio, case, joint, controller) and where it is."""
    return f"{entry[index]:.3g} ({entry[2]}, joint {entry[3] + 1}, {entry[4].upper()})"


def gain_spread(data: dict[str, Any]) -> str:
    """decisions.md's sentence on the paper's tracking task: how little the fixed gains' chattering
    differs, and which gain has the least IAE (the frontier's recorded runs)."""
    fixed = _setting(frontiers(data), "tracking").fixed
    total = [float(p.chattering.sum()) for p in fixed]
    joints = np.array([p.chattering for p in fixed])
    spread = 100 * (max(total) / min(total) - 1)
    joint_spread = 100 * float(np.max(joints.max(axis=0) / joints.min(axis=0) - 1))
    best = min(fixed, key=lambda p: float(p.iae.sum()))
    top = "the top of the range" if best is fixed[-1] else f"{best.label}, not the top of the range"
    return (
        "On the paper's tracking task with the exact state neither happens (the chattering of every gain "
        f"of the frontier's sweep is within {spread:.2g} % of the others' in the sum over joints, "
        f"{joint_spread:.2g} % on a joint), so the constant gain of least IAE is {top} and no supervisor "
        "can do better than match it."
    )
