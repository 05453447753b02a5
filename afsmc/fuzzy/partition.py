"""Uniform partitions of a universe: :func:`uniform_partition` and :func:`automf`.

They build general :class:`~afsmc.fuzzy.variable.Variable` objects, like scikit-fuzzy's
``automf`` and MATLAB's default "mf1, mf2, ..." sets. (The paper's compact form of a
uniform triangular partition is :class:`~afsmc.fuzzy.paper.partition.TriangularPartition`.)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy.membership import Gaussian, MembershipFunction, Triangular
from afsmc.fuzzy.variable import Variable, check_universe

#: Term names by count, for :func:`automf`: signed (NB..PB), scikit-fuzzy's "quality" and "quant".
NAME_STYLES: dict[str, dict[int, tuple[str, ...]]] = {
    "signed": {
        3: ("N", "Z", "P"),
        5: ("NB", "NS", "Z", "PS", "PB"),
        7: ("NB", "NM", "NS", "Z", "PS", "PM", "PB"),
    },
    "quality": {
        3: ("poor", "average", "good"),
        5: ("poor", "mediocre", "average", "decent", "good"),
        7: ("dismal", "poor", "mediocre", "average", "decent", "good", "excellent"),
    },
    "quant": {
        3: ("low", "average", "high"),
        5: ("lower", "low", "average", "high", "higher"),
        7: ("lowest", "lower", "low", "average", "high", "higher", "highest"),
    },
}


def uniform_partition(
    name: str,
    low: float,
    high: float,
    terms: int | Sequence[str],
    shape: Literal["triangle", "gaussian"] = "triangle",
) -> Variable:
    """Sets with uniformly spaced peaks from ``low`` to ``high``, neighbours crossing at 0.5.

    Triangles overlap by half (memberships sum to one); the two outer ones are shoulders,
    ``[low, low, low + w]`` and ``[high - w, high, high]`` with ``w`` the peak spacing.
    Gaussians get ``sigma = w / (2 sqrt(2 ln 2))`` so that neighbours cross at 0.5.

    Args:
        name: Variable name.
        low: Lower edge of the universe, peak of the first set.
        high: Upper edge of the universe, peak of the last set.
        terms: Term names, or a count for MATLAB's default names ``mf1 ... mfN``.
        shape: ``"triangle"`` or ``"gaussian"``.

    Raises:
        InvalidParameterError: Fewer than two terms, repeated names, a bad universe or shape.
    """
    lo, hi = check_universe(name, low, high)
    names = tuple(f"mf{k + 1}" for k in range(terms)) if isinstance(terms, int) else tuple(terms)
    if len(names) < 2:
        raise InvalidParameterError(f"{name}.terms", terms, "at least two terms")
    if len(set(names)) != len(names):
        raise InvalidParameterError(f"{name}.terms", names, "distinct labels")
    peaks = np.linspace(lo, hi, len(names)).tolist()
    w = (hi - lo) / (len(names) - 1)
    sets: dict[str, MembershipFunction] = {}
    for k, term in enumerate(names):
        if shape == "triangle":
            left = peaks[k] if k == 0 else peaks[k - 1]
            right = peaks[k] if k == len(names) - 1 else peaks[k + 1]
            sets[term] = Triangular(left, peaks[k], right)
        elif shape == "gaussian":
            sets[term] = Gaussian(w / (2.0 * math.sqrt(2.0 * math.log(2.0))), peaks[k])
        else:
            raise InvalidParameterError("shape", shape, "'triangle' or 'gaussian'")
    return Variable(name, (lo, hi), sets)


def automf(
    name: str,
    low: float,
    high: float,
    count: int = 7,
    style: Literal["signed", "quality", "quant"] = "signed",
    shape: Literal["triangle", "gaussian"] = "triangle",
) -> Variable:
    """A uniform partition with conventional names, like scikit-fuzzy's ``automf``.

    ``style="signed"`` names 3, 5 or 7 sets N..P (the paper's NB, NM, NS, Z, PS, PM, PB);
    ``"quality"`` (poor..good) and ``"quant"`` (low..high) are scikit-fuzzy's names.

    Raises:
        InvalidParameterError: ``count`` is not 3, 5 or 7, or ``style`` is unknown.
    """
    if style not in NAME_STYLES:
        raise InvalidParameterError("style", style, f"one of {', '.join(NAME_STYLES)}")
    if count not in NAME_STYLES[style]:
        raise InvalidParameterError("count", count, "3, 5 or 7")
    return uniform_partition(name, low, high, NAME_STYLES[style][count], shape)
