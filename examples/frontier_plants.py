"""The frontier supervisor against the fixed-gain frontier on plants it was not designed on.

The supervisor's rules and scales are derived (docs/decisions.md, "The frontier supervisor");
its inputs were chosen on the nominal planar arm and two perturbed ones (the training plants)
and this script checks the result on held-out plants: two other perturbations of the planar
arm, and ur5 and panda with their derived designs. Each row is one plant and setting: how far
below the frontier AFSMC lies in the sums over joints, on its worst joint, and whether it is
strictly outside (docs/results.md defines it).

Run (a few minutes; `python docs_record.py frontier-plants` records the held-out plants for
docs/decisions.md)::

    python examples/frontier_plants.py            # every plant
    python examples/frontier_plants.py h1 panda   # some of them
"""

from __future__ import annotations

import sys

import numpy as np

from afsmc import Friction, Grasp, ModelMismatch, PaperDisturbance, RobotModel, get_scenario, load_robot
from afsmc.design.scenario import Scenario
from afsmc.experiments.frontier import SETTINGS, Frontier, FrontierSetting, run_frontier, verdict

#: Plant → (robot, mass scale [-], friction scale [-], disturbance scale [-], grasp share [-]);
#: the first three are the training plants.
PLANTS = {
    "nominal": ("planar_3dof", 1.0, 1.0, 1.0, 0.15),
    "heavy": ("planar_3dof", 1.2, 0.5, 1.5, 0.25),
    "light": ("planar_3dof", 0.85, 2.0, 0.5, 0.1),
    "h1": ("planar_3dof", 1.1, 1.5, 0.75, 0.2),
    "h2": ("planar_3dof", 0.9, 0.75, 1.25, 0.3),
    "ur5": ("ur5", 1.0, 1.0, 1.0, 0.15),
    "panda": ("panda", 1.0, 1.0, 1.0, 0.15),
}
#: The realistic loop runs the reference engine (the observer): the 6- and 7-joint arms skip it.
PLANAR_ONLY = ("realistic loop, grasp", "realistic loop, tracking")


def perturbed(
    setting: FrontierSetting, mass: float, friction: float, disturbance: float, share: float
) -> Scenario:
    """The setting's scenario on a plant with these scales (the design stays the nominal one)."""
    scenario = get_scenario(setting.scenario)
    changes: dict[str, object] = {"mismatch": ModelMismatch(mass_scale=mass)}
    if scenario.friction is not None:
        changes["friction"] = Friction(scale=friction)
    if scenario.disturbance is not None:
        changes["disturbance"] = PaperDisturbance(scale=disturbance)
    if scenario.grasp is not None:
        changes["grasp"] = Grasp(share=share)
    return scenario.with_changes(**changes)


#: The table's head, as printed.
HEAD = "| plant | setting | below the frontier, Σ [%] | worst joint [%] | outside (Σ) |\n" + "|---" * 5 + "|"


def row(plant: str, frontier: Frontier) -> str:
    """One plant and setting: how far below the frontier AFSMC lies (Σ, worst joint) and whether outside."""
    v = verdict(frontier, "frontier")
    below = 100.0 * (np.exp(v.margin) - 1.0)
    outside = "yes" if v.outside[-1] else "no"
    return f"| {plant} | {frontier.setting.label} | {below[-1]:.3g} | {np.min(below[:-1]):.3g} | {outside} |"


def main(names: list[str]) -> None:
    print(HEAD)
    for name in names or list(PLANTS):
        robot_name, *scales = PLANTS[name]
        robot = RobotModel.planar_arm() if robot_name == "planar_3dof" else load_robot(robot_name)
        for setting in SETTINGS:
            if robot_name != "planar_3dof" and setting.label in PLANAR_ONLY:
                continue
            frontier = run_frontier(
                setting, robot, scenario=perturbed(setting, *scales), supervisors=("frontier",)
            )
            print(row(name, frontier), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
