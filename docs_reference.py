"""The generated blocks of the reference pages (docs_blocks.py registers them): robot.md's inertia
and magnitudes of the planar arm, fuzzy.md's comparison of the defuzzifiers. Each number is what
the code gives now; each block takes well under a second but robot-magnitudes (a 1 s run).
"""

from __future__ import annotations

import contextlib
import io
from typing import Any

from afsmc.core.markdown import markdown_table, span

#: The mass scale of robot.md's lighter planar arm (every link's mass and inertia) [-].
LIGHTER = 0.1


def robot_inertia(code: str) -> str:
    """What robot.md's Python example prints, and the whole B(0) it computes."""
    namespace: dict[str, Any] = {}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "robot.md", "exec"), namespace)
    rows = [" & ".join(f"{x:.4f}".rstrip("0").rstrip(".") for x in row) for row in namespace["B"]]
    return (
        "```text\n" + out.getvalue().rstrip("\n") + "\n```\n\nThe full $B(0)$ is\n\n"
        r"$$B(0) = \begin{bmatrix} " + r" \\ ".join(rows) + r" \end{bmatrix}\ \text{[kg·m²]}.$$"
    )


def robot_magnitudes() -> str:
    """robot.md's magnitudes of the planar arm: g(0), the relay's speed step, SMC on a lighter arm."""
    import numpy as np

    from afsmc import ModelMismatch, run_scenario
    from afsmc.design.normalization import inverse_inertias, spectral_loop_gain
    from afsmc.design.paper import get_scenario
    from afsmc.design.sizing import design
    from afsmc.model.robot import RobotModel
    from afsmc.model.trajectories import sample

    robot, home = RobotModel.planar_arm(), np.zeros(3)
    scenario = get_scenario("tracking")
    paper, period = scenario.paper, 1e-4
    step = paper.k_r * np.diag(np.linalg.inv(robot.mass_matrix(home))) * period
    gravity = robot.gravity_torque(home)
    lighter = robot.perturbed(ModelMismatch(mass_scale=LIGHTER))
    plan = design(robot, scenario, control_dt=period)
    postures = [*sample(plan.trajectory, np.linspace(0.0, scenario.duration, 201))[0], plan.start]
    loop = [
        spectral_loop_gain(
            inverse_inertias(r, postures), plan.gains.kd, paper.k_f, plan.surface_scale, period
        )
        for r in (robot, lighter)
    ]
    short = scenario.with_changes(duration=1.0)
    error = [float(np.abs(run_scenario(short, "smc", robot=r).e[:, 2]).max()) for r in (robot, lighter)]
    gains = [k / gravity[0] for k in (*paper.kf_range, paper.k_r)]
    return (
        f"Here $g(0) = ({', '.join(f'{x:.0f}' for x in gravity)})$ N·m, and the paper's tracking gains "
        f"($K_f$ {paper.kf_range[0]:g}–{paper.kf_range[1]:g}, $K_r$ {paper.k_r:g} N·m) are "
        f"{span(gains, '.2g')} times $g_1(0)$. At the {1 / period:g} Hz step SMC's relay ($K_r$ = "
        f"{paper.k_r:g} N·m) changes the joint speeds by {', '.join(f'{x:.2g}' for x in step)} rad/s per "
        "period at $q = 0$. Measured on the tracking task (1 s): SMC's largest $|e_3|$ is "
        f"{error[0]:.2g} rad on this arm and {error[1]:.2g} rad with every link mass and inertia scaled by "
        f"{LIGHTER:g} (`robot.perturbed(afsmc.ModelMismatch(mass_scale={LIGHTER:g}))` passed as `robot=` to "
        "`run_scenario`). With the tracking design's $S$ (sized for gains up to $K_{high}$ = "
        f"{max(plan.kf_high):g} N·m), FSMC's sampled loop at $K_f$ = {paper.k_f:g} N·m has the gain "
        f"{loop[0]:.2g} on this arm and {loop[1]:.2g} on the lighter one (the spectral radius of $M$ "
        "over the motion: [decisions.md](decisions.md#normalization-of-the-fuzzy-inputs-and-the-loop-gain))."
    )


#: The points s_n = ṡ_n of the defuzzifier table, with their labels.
DEFUZZ_POINTS = (("0.1", 0.1), ("0.25", 0.25), ("0.5", 0.5), ("2/3", 2 / 3), ("1", 1.0))
DEFUZZ_METHODS = ("centroid", "bisector", "mom")
#: Points per axis of the grid on [-1, 1]² whose largest output the table's last row gives.
DEFUZZ_GRID = 61


def _value(x: float) -> str:
    return f"{round(x)}" if abs(x - round(x)) < 1e-9 else f"{x:.3f}"


def defuzzifiers() -> str:
    """fuzzy.md's table of the paper's reaching law under each defuzzifier, and what it implies."""
    import numpy as np

    from afsmc.design.paper import get_scenario
    from afsmc.fuzzy.paper.systems import reaching_law, supervisor

    law = reaching_law()
    systems = [law.evaluate_scalar, *(law.to_mamdani(m).evaluate_scalar for m in DEFUZZ_METHODS)]
    rows = [[label, *(_value(f(x, x)) for f in systems)] for label, x in DEFUZZ_POINTS]
    axis = np.linspace(-1.0, 1.0, DEFUZZ_GRID)
    grid = np.array([(s, d) for s in axis for d in axis])
    largest = [float(np.max(law.evaluate(grid[:, 0], grid[:, 1])))]
    largest += [float(np.max(law.to_mamdani(m).evaluate(grid))) for m in DEFUZZ_METHODS]
    shown = [_value(v) for v in largest]
    shown[:2] = [f"**{shown[0]}**", f"**{shown[1]} (8/9)**" if abs(largest[1] - 8 / 9) < 1e-9 else shown[1]]
    rows.append(["largest over $[-1, 1]^2$", *shown])
    head = [r"$s_n = \dot s_n$", "center-average", "centroid", "bisector", "mom"]
    table = "\n".join(markdown_table(head, rows))
    centroid, h = law.to_mamdani("centroid"), 1e-6
    slope = (centroid.evaluate_scalar(h, 0.0) - centroid.evaluate_scalar(-h, 0.0)) / (2 * h)
    paper = supervisor()
    gains = paper.to_mamdani("centroid").evaluate(grid * [paper.x.high, paper.y.high])
    k_f = get_scenario("tracking").paper.k_f
    return (
        f"{table}\n\nThe centroid never exceeds $8/9 \\approx 0.889$: at saturation only PB fires, and the "
        "centroid of PB, the half triangle from 2/3 to 1 that the universe leaves, is "
        "$2/3 + (1/3)(2/3) = 8/9$. Center-average uses PB's center, 1. So with the centroid the largest "
        f"reaching torque is $\\frac{{8}}{{9}} K_f$ ({largest[1] * k_f:.0f} N·m for the paper's $K_f = "
        f"{k_f:g}$), and near the surface the law is steeper: $\\partial u_f / \\partial s_n = {slope:.2g}$ "
        "at the origin against 1 for center-average, which multiplies the small-signal loop gain used to "
        f"choose $S$ and $\\dot S$ ([decisions.md](decisions.md)) by {slope:.2g}. The supervisor's centroid "
        f"likewise spans only $[{gains.min():.0f}, {gains.max():.0f}]$ N·m of its "
        f"$[{paper.output_range[0]:g}, {paper.output_range[1]:g}]$."
    )
