"""The paper's two test cases (section VI) with its gains and its results (Tables 3 and 4), and
a pick-and-place that picks.

The gains are the ``paper`` design: they apply on the paper's arm (the bundled
``planar_3dof``) by default, and on any robot with ``design="paper"``. The paper's
pick-and-place carries nothing; ``pick-place-grasp`` is the same task with a payload picked
up at 3 s and put down at 9 s (:class:`~afsmc.model.grasp.Grasp`), with the paper's
pick-and-place gains and no table of the paper's to compare with.
"""

from __future__ import annotations

from dataclasses import replace

from afsmc.core.exceptions import UnknownNameError
from afsmc.design.scenario import PaperValues, Scenario, paper_values
from afsmc.model.fitted_motion import cosine_around_home, pick_place_around_home
from afsmc.model.grasp import Grasp

SCENARIOS: dict[str, Scenario] = {
    "tracking": Scenario(
        name="tracking",
        duration=4.0,
        trajectory=cosine_around_home,
        start="on-trajectory",
        paper=PaperValues(
            kp=300.0,
            ki=250.0,
            kd=20.0,
            k_r=15000.0,
            k_f=5000.0,
            kf_range=(4000.0, 7500.0),
            iae={"smc": (3.92, 3.62, 5.01), "fsmc": (0.54, 0.54, 0.54), "afsmc": (0.17, 0.16, 0.17)},
            itae={"smc": (16.81, 11.41, 17.4), "fsmc": (2.51, 2.52, 2.52), "afsmc": (0.76, 0.74, 0.75)},
        ),
    ),
    "pick-place": Scenario(
        name="pick-place",
        duration=12.0,
        trajectory=pick_place_around_home,
        start="home",
        paper=PaperValues(
            kp=20.0,
            ki=15.0,
            kd=5.0,
            k_r=20000.0,
            k_f=5500.0,
            kf_range=(4000.0, 7500.0),
            iae={
                "smc": (1395.7, 1194.0, 1336.7),
                "fsmc": (723.8, 725.8, 728.6),
                "afsmc": (446.6, 452.3, 461.4),
            },
            itae={
                "smc": (3235.9, 1829.9, 2293.0),
                "fsmc": (508.8, 531.9, 552.2),
                "afsmc": (298.7, 360.3, 420.8),
            },
        ),
    ),
}
SCENARIOS["pick-place-grasp"] = replace(
    SCENARIOS["pick-place"],
    name="pick-place-grasp",
    start="on-trajectory",
    grasp=Grasp(),
    paper=replace(paper_values(SCENARIOS["pick-place"]), iae={}, itae={}),
)
#: The scenarios the paper reports (Tables 3 and 4).
PAPER_SCENARIOS = ("tracking", "pick-place")


def get_scenario(name: str) -> Scenario:
    """A paper scenario by name."""
    try:
        return SCENARIOS[name]
    except KeyError:
        raise UnknownNameError("scenario", name, list(SCENARIOS)) from None
