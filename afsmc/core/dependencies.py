"""Optional dependencies, imported where they are needed with an install hint."""

from __future__ import annotations

import importlib
from types import ModuleType

from afsmc.core.exceptions import MissingDependencyError


def optional_import(module: str, feature: str, install: str) -> ModuleType:
    """Import ``module``, or raise :class:`MissingDependencyError` saying what to install.

    Args:
        module: Dotted module name (``"matplotlib.pyplot"``).
        feature: What needs it, for the message (``"afsmc sweep"``).
        install: What to give ``pip install`` (``"'afsmc[campaign]'"``).
    """
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise MissingDependencyError(module.split(".")[0], feature, install) from exc
