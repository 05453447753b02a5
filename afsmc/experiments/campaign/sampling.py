"""Seeded distributions of uncertain parameters, and the sample table drawn from them.

Each parameter draws from its own generator, seeded by the campaign seed and the
parameter's name, so adding a parameter to a campaign leaves the others' values as they
were, and the same seed always gives the same samples.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from statistics import NormalDist

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import integer, number


@dataclass(frozen=True)
class Distribution:
    """Base class: a distribution of one real number."""

    def support(self) -> tuple[float, float]:
        """Smallest and largest value it can draw (infinite when unbounded)."""
        raise NotImplementedError

    def draw(self, rng: np.random.Generator, size: int) -> Vector:
        """``size`` values drawn with ``rng``."""
        raise NotImplementedError


@dataclass(frozen=True)
class Constant(Distribution):
    """Always ``value``."""

    value: float

    def __post_init__(self) -> None:
        number("value", self.value)

    def support(self) -> tuple[float, float]:
        """The single value, twice."""
        return self.value, self.value

    def draw(self, rng: np.random.Generator, size: int) -> Vector:
        """``size`` copies of the value."""
        return np.full(size, float(self.value))


@dataclass(frozen=True)
class Uniform(Distribution):
    """Uniform on [low, high)."""

    low: float
    high: float

    def __post_init__(self) -> None:
        number("low", self.low)
        if number("high", self.high) <= self.low:
            raise InvalidParameterError("high", self.high, f"greater than low = {self.low:g}")

    def support(self) -> tuple[float, float]:
        """[low, high]."""
        return self.low, self.high

    def draw(self, rng: np.random.Generator, size: int) -> Vector:
        """``size`` uniform values."""
        return rng.uniform(self.low, self.high, size)


@dataclass(frozen=True)
class LogUniform(Distribution):
    """log(x) uniform on [log low, log high), for scale factors spanning decades."""

    low: float
    high: float

    def __post_init__(self) -> None:
        if number("low", self.low) <= 0.0:
            raise InvalidParameterError("low", self.low, "a positive number (log-uniform)")
        if number("high", self.high) <= self.low:
            raise InvalidParameterError("high", self.high, f"greater than low = {self.low:g}")

    def support(self) -> tuple[float, float]:
        """[low, high]."""
        return self.low, self.high

    def draw(self, rng: np.random.Generator, size: int) -> Vector:
        """``size`` log-uniform values."""
        return np.exp(rng.uniform(math.log(self.low), math.log(self.high), size))


@dataclass(frozen=True)
class Normal(Distribution):
    """Gaussian N(mean, std²), truncated to [low, high] when either bound is given.

    Truncation uses the inverse CDF (no rejection loop), so the draw count never depends
    on the values.
    """

    mean: float
    std: float
    low: float = -math.inf
    high: float = math.inf

    def __post_init__(self) -> None:
        number("mean", self.mean)
        number("std", self.std, positive=True)
        for name in ("low", "high"):
            value = getattr(self, name)
            if not (isinstance(value, float) and math.isinf(value)):
                number(name, value)
        if self.high <= self.low:
            raise InvalidParameterError("high", self.high, f"greater than low = {self.low:g}")
        if self._mass() < 1e-12:
            raise InvalidParameterError(
                "low", (self.low, self.high), "such that [low, high] holds some probability of the normal"
            )

    def _mass(self) -> float:
        dist = NormalDist(self.mean, self.std)
        lo = 0.0 if self.low == -math.inf else dist.cdf(self.low)
        hi = 1.0 if self.high == math.inf else dist.cdf(self.high)
        return hi - lo

    def support(self) -> tuple[float, float]:
        """[low, high], infinite when not truncated."""
        return self.low, self.high

    def draw(self, rng: np.random.Generator, size: int) -> Vector:
        """``size`` Gaussian values, inside [low, high]."""
        if self.low == -math.inf and self.high == math.inf:
            return rng.normal(self.mean, self.std, size)
        dist = NormalDist(self.mean, self.std)
        lo = 0.0 if self.low == -math.inf else dist.cdf(self.low)
        hi = 1.0 if self.high == math.inf else dist.cdf(self.high)
        u = rng.uniform(lo, hi, size)
        eps = 1e-300
        x = np.array([dist.inv_cdf(min(max(p, eps), 1.0 - 1e-16)) for p in u])
        return np.clip(x, self.low, self.high)


#: Largest number of Monte Carlo samples of one campaign.
MAX_SAMPLES = 1_000_000
#: Distribution kinds by their name in a config file, with their parameters.
DISTRIBUTIONS: dict[str, type[Distribution]] = {
    "constant": Constant,
    "uniform": Uniform,
    "loguniform": LogUniform,
    "normal": Normal,
}
PARAMETERS_OF: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    # kind: (required, optional)
    "constant": (("value",), ()),
    "uniform": (("low", "high"), ()),
    "loguniform": (("low", "high"), ()),
    "normal": (("mean", "std"), ("low", "high")),
}


def generator(seed: int, name: str) -> np.random.Generator:
    """The generator of one parameter: seeded by the campaign seed and the parameter's name."""
    return np.random.default_rng([seed, zlib.crc32(name.encode())])


@dataclass(frozen=True)
class SampleTable:
    """N samples of the uncertain parameters: one column per scalar (``q0_offset_1``, ...).

    Attributes:
        columns: Column name → values, shape (N,), in a fixed order.
    """

    columns: dict[str, Vector]

    @property
    def size(self) -> int:
        """Number of samples N."""
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def row(self, i: int) -> dict[str, float]:
        """Parameter values of sample ``i``."""
        return {name: float(values[i]) for name, values in self.columns.items()}


def draw_samples(
    distributions: Mapping[str, Distribution], widths: Mapping[str, int], samples: int, seed: int
) -> SampleTable:
    """Draw ``samples`` values of each parameter.

    Args:
        distributions: Parameter name → its distribution.
        widths: Parameter name → number of scalars per sample (1, or the joint count for
            per-joint parameters, which get columns ``name_1 … name_n`` drawn independently).
        samples: N, the number of samples.
        seed: Campaign seed.
    """
    integer("samples", samples, minimum=1, maximum=MAX_SAMPLES)
    columns: dict[str, Vector] = {}
    for name in sorted(distributions):
        width = widths.get(name, 1)
        values = distributions[name].draw(generator(seed, name), samples * width)
        if width == 1:
            columns[name] = values
        else:
            grid = values.reshape(samples, width)
            for j in range(width):
                columns[f"{name}_{j + 1}"] = grid[:, j].copy()
    return SampleTable(columns)
