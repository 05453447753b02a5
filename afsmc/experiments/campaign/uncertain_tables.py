"""The ``[uncertain.P]`` tables of a campaign file: one distribution per uncertain parameter.

::

    [uncertain.payload]
    distribution = "uniform"
    low = 0.0
    high = 2.0      # [kg]
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from afsmc.experiments.campaign.errors import ConfigError
from afsmc.experiments.campaign.parameters import PARAMETERS
from afsmc.experiments.campaign.sampling import DISTRIBUTIONS, PARAMETERS_OF, Distribution
from afsmc.experiments.campaign.toml_files import check_keys, reading


def uncertain_from_tables(
    source: str, tables: dict[str, Any]
) -> tuple[dict[str, Distribution], dict[str, dict[str, Any]]]:
    """The distribution of each ``[uncertain.P]`` table, and the tables as plain data.

    Raises:
        ConfigError: An unknown parameter or distribution, a missing or unknown key, or a
            distribution that reaches values the parameter does not admit.
    """
    distributions: dict[str, Distribution] = {}
    check_keys(source, "uncertain", tables, tuple(PARAMETERS))
    for name, spec in tables.items():
        where = f"uncertain.{name}"
        if not isinstance(spec, Mapping):
            raise ConfigError(source, where, f"must be a table with a distribution; got {spec!r}")
        kind = spec.get("distribution")
        if kind not in DISTRIBUTIONS:
            raise ConfigError(
                source, f"{where}.distribution", f"must be one of {', '.join(DISTRIBUTIONS)}; got {kind!r}"
            )
        required, optional = PARAMETERS_OF[kind]
        check_keys(source, where, spec, ("distribution", *required, *optional))
        missing = [k for k in required if k not in spec]
        if missing:
            raise ConfigError(
                source, where, f"{kind} needs {', '.join(required)}; missing {', '.join(missing)}"
            )
        with reading(source, where):
            distribution = DISTRIBUTIONS[kind](**{k: v for k, v in spec.items() if k != "distribution"})
            PARAMETERS[name].check_support(distribution)
        distributions[name] = distribution
    return distributions, {name: dict(spec) for name, spec in tables.items()}
