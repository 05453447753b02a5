"""Every "`name` = value" a page states of a setting is the code's default for it."""

from __future__ import annotations

import inspect
import re

import pytest
from docs_pages import DOCS, ROOT

#: Units the pages give settings in, as factors to the code's SI values.
UNITS = {"": 1.0, "s": 1.0, "ms": 1e-3, "Hz": 1.0, "rad/s": 1.0, "rad/s²": 1.0}
STATED = re.compile(r"`([A-Za-z_.]+)` \$?=\s?([0-9]+(?:\.[0-9]+)?)\$?(?: (ms|s|Hz|rad/s²|rad/s)\b)?")


def _defaults() -> dict[str, float]:
    """The defaults the pages may state, by the name they give them."""
    from afsmc import run_scenario
    from afsmc.analysis.metrics import compute_metrics
    from afsmc.analysis.spectrum import TAPER_CYCLES
    from afsmc.design.sizing import RATE_LOOP_GAIN
    from afsmc.design.targets import DesignTargets
    from afsmc.model.fitted_motion import LIMIT_MARGIN
    from afsmc.model.grasp import Grasp
    from afsmc.simulation.simulator import simulate

    targets = {k: v for k, v in vars(DesignTargets()).items() if isinstance(v, float)}
    metrics = inspect.signature(compute_metrics).parameters
    return {
        **targets,
        "pick": Grasp().pick,
        "place": Grasp().place,
        "rate_loop_gain": RATE_LOOP_GAIN,
        "LIMIT_MARGIN": LIMIT_MARGIN,
        "sample_time": metrics["sample_time"].default,
        "cutoff": metrics["cutoff"].default,
        "TAPER_CYCLES": TAPER_CYCLES,
        "dt": inspect.signature(run_scenario).parameters["dt"].default,
        "max_speed": inspect.signature(simulate).parameters["max_speed"].default,
    }


def _stated() -> list[tuple[str, str, float]]:
    """(page, name, value in SI units) of every "`name` = value" in docs/ and README.md."""
    found = []
    for path in [*sorted(DOCS.glob("*.md")), ROOT / "README.md"]:
        text = re.sub(r"\s+", " ", path.read_text(encoding="utf-8"))
        for name, number, unit in STATED.findall(text):
            found.append((path.name, name, float(number) * UNITS[unit]))
    return found


def test_the_pages_state_settings() -> None:
    """The pattern finds the settings decisions.md states (so the test below checks something)."""
    names = {name for page, name, _ in _stated() if page == "decisions.md"}
    assert {"sliding_margin", "noise_fraction", "rate_loop_gain", "sample_time", "max_speed"} <= names


@pytest.mark.parametrize(("page", "name", "value"), _stated(), ids=lambda x: str(x))
def test_a_stated_setting_is_the_codes_default(page: str, name: str, value: float) -> None:
    """The value a page gives a named setting is the code's default (a new name needs its source
    added to ``_defaults``)."""
    defaults = _defaults()
    assert name in defaults, f"{page}: `{name}` = {value:g} names a setting the test does not know"
    assert value == pytest.approx(defaults[name], rel=1e-12), (page, name)
