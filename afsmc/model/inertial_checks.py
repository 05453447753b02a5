"""The masses and inertias of a URDF: physically possible, or refused naming the link (or balanced).

A rigid body's inertia tensor is positive semi-definite and its principal moments satisfy
the triangle inequality I₁ + I₂ >= I₃ (each is a sum of two of the three second moments of
the mass distribution). CAD exports often break the inequality by a rounding error; such a
tensor is refused by default, and with ``balance=True`` repaired as MuJoCo's
``balanceinertia`` does: the three principal moments are set to their mean, trace/3 (the
tensor becomes trace/3 · I, rotation-invariant), and a warning names the link and the change.
"""

from __future__ import annotations

import math
from pathlib import Path
from xml.etree import ElementTree

import numpy as np

from afsmc.core.exceptions import ModelLoadError
from afsmc.model.urdf_checks import numbers

#: Relative tolerance of the inertia checks (URDF values are often rounded to a few digits).
INERTIA_TOLERANCE = 1e-6
INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
BALANCE_HINT = (
    "fix the file, or pass --balance-inertia (balance_inertia=True) to set the moments to their mean"
)


def check_inertials(path: Path, root: ElementTree.Element, balance: bool = False) -> list[str]:
    """Refuse a negative mass, an indefinite inertia and (unless ``balance``) a triangle violation.

    With ``balance``, each tensor that violates the triangle inequality is replaced in ``root``
    by its balanced one.

    Returns:
        One warning line per balanced link.

    Raises:
        ModelLoadError: Naming the link and the offending value.
    """
    warnings = []
    for link in root.findall("link"):
        warning = _check_link(path, link, balance)
        if warning:
            warnings.append(warning)
    return warnings


def _check_link(path: Path, link: ElementTree.Element, balance: bool) -> str | None:
    name = link.get("name")
    mass_element = link.find("inertial/mass")
    if mass_element is not None:
        mass = numbers(mass_element.get("value")) or [math.nan]
        if mass[0] < 0.0:
            raise ModelLoadError(
                str(path),
                f"link {name!r}: mass must be a finite number >= 0 [kg]; got {mass_element.get('value')!r}",
            )
    element = link.find("inertial/inertia")
    if element is None:
        return None
    v = {key: (numbers(element.get(key, "0")) or [0.0])[0] for key in INERTIA_KEYS}
    tensor = np.array(
        [[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]], [v["ixz"], v["iyz"], v["izz"]]]
    )
    moments = np.linalg.eigvalsh(tensor)
    tolerance = INERTIA_TOLERANCE * max(float(np.max(np.abs(moments))), 1e-300)
    shown = ", ".join(f"{key}={v[key]:g}" for key in INERTIA_KEYS)
    principal = ", ".join(f"{m:.4g}" for m in moments)
    if moments[0] < -tolerance:
        raise ModelLoadError(
            str(path),
            f"link {name!r}: inertia must be positive semi-definite (principal moments "
            f"{principal} kg·m²); got {shown}",
        )
    if moments[0] + moments[1] >= moments[2] - tolerance:
        return None
    if not balance:
        raise ModelLoadError(
            str(path),
            f"link {name!r}: inertia violates the triangle inequality I1 + I2 >= I3 (principal moments "
            f"{principal} kg·m², short by {moments[2] - moments[0] - moments[1]:.3g}); got {shown}: "
            + BALANCE_HINT,
        )
    mean = float(np.trace(tensor)) / 3.0
    for key in INERTIA_KEYS:
        element.set(key, repr(mean) if key in ("ixx", "iyy", "izz") else "0")
    return (
        f"link {name!r}: inertia violated the triangle inequality (principal moments {principal} kg·m², "
        f"I1 + I2 short of I3 by {100 * (moments[2] - moments[0] - moments[1]) / moments[2]:.2g} %): "
        f"balanced to {mean:.4g} kg·m² about every axis (--balance-inertia)"
    )
