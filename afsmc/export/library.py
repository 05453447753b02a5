"""The files of an exported controller: C sources, headers, build files, the loop and a manifest.

:func:`export_controller` assembles them in memory (:class:`ExportedLibrary`); ``afsmc
export`` writes them through the one output writer. The templates are in ``afsmc/export/c/``:
``afsmc.c`` (the control step), ``afsmc.h`` (the API; its ``$`` fields are filled here),
``afsmc_loop.c`` (the fixed-rate UDP loop), ``CMakeLists.txt`` and ``Makefile``; the design's
numbers are :func:`~afsmc.export.design_data.design_header` and the robot's dynamics
:func:`afsmc.codegen.generate`. A prefix other than ``afsmc`` renames every symbol and file.
"""

from __future__ import annotations

import re
import zlib
from dataclasses import asdict, dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from string import Template
from typing import Any

import numpy as np

from afsmc.codegen import generate
from afsmc.control.controllers import Controller
from afsmc.core.exceptions import InvalidParameterError
from afsmc.design.certificate import certify
from afsmc.design.sizing import Design
from afsmc.export.design_data import Sensing, design_header
from afsmc.model.digital_loop import DigitalLoop

TEMPLATES = Path(__file__).parent / "c"
#: Layout of ``afsmc_state``: raised whenever its fields change.
STATE_VERSION = 3
#: The library's own sources (the loop program has a ``main`` and is not part of it).
LIBRARY_SOURCES = ("afsmc.c", "afsmc_dynamics.c")
#: The manifest's file name.
MANIFEST = "afsmc_export.json"
_PREFIX = re.compile(r"[a-z][a-z0-9_]*")


def afsmc_version() -> str:
    """The installed afsmc's version (``unknown`` when run from a source tree that is not installed)."""
    try:
        return version("afsmc")
    except PackageNotFoundError:
        return "unknown"


@dataclass(frozen=True)
class ExportedLibrary:
    """An exported controller, in memory.

    Attributes:
        prefix: Prefix of every symbol and file (``afsmc``: ``afsmc_step``, ``afsmc.h``).
        files: File name -> text.
        manifest: What was exported, for ``afsmc run --controller-library`` (written as
            :data:`MANIFEST`).
    """

    prefix: str
    files: dict[str, str]
    manifest: dict[str, Any]

    def library_files(self) -> dict[str, str]:
        """The sources and headers of the library alone (no loop program, no build files)."""
        names = [renamed(self.prefix, name) for name in LIBRARY_SOURCES]
        return {n: t for n, t in self.files.items() if n in names or n.endswith(".h")}


def renamed(prefix: str, text: str) -> str:
    """``text`` with the prefix ``afsmc`` of symbols and files (and ``AFSMC`` of macros) replaced."""
    if prefix == "afsmc":
        return text
    text = re.sub(r"afsmc(?=[_.])", prefix, text)
    return re.sub(r"\bAFSMC_", f"{prefix.upper()}_", text)


def _comment(lines: list[str]) -> str:
    return "\n".join(f" * {line}".rstrip() for line in lines).replace("*/", "* /")


def _per_joint(values: np.ndarray) -> str:
    return ", ".join(f"{float(v):.6g}" for v in np.atleast_1d(values))


def _origin(plan: Design) -> str:
    """The robot's name and its URDF's file name (no path: the files do not depend on the machine)."""
    urdf = plan.robot.urdf
    return plan.robot.name if urdf is None else f"{plan.robot.name} ({urdf.name})"


def design_lines(plan: Design, controller: Controller, loop: DigitalLoop | None) -> list[str]:
    """The header's account of the design: motion, loop, gains, then the certificate's table."""
    gains = plan.gains
    lines = [
        f"robot {_origin(plan)}, joints {', '.join(plan.robot.joint_names)}",
        f"scenario {plan.scenario.name}, design {plan.mode}, controller {controller.name}, "
        f"control period {plan.control_dt:g} s",
        f"loop: {(loop or DigitalLoop()).describe()}",
        f"K_p {_per_joint(gains.kp)}; K_i {_per_joint(gains.ki)}; K_d {_per_joint(gains.kd)}",
        f"K_r {_per_joint(plan.k_r)} N m; K_f {_per_joint(plan.k_f)} N m; "
        f"supervisor range [{_per_joint(plan.kf_low)}] .. [{_per_joint(plan.kf_high)}] N m",
        f"S {_per_joint(plan.surface_scale)}; S' {_per_joint(plan.rate_scale)}; "
        f"E {_per_joint(plan.error_scale)} rad; E' {_per_joint(plan.error_rate_scale)} rad/s",
        "",
        *certify(plan).format().splitlines(),
    ]
    return lines


def check_prefix(prefix: str) -> str:
    """``prefix``, once it is a lower-case C identifier: what every symbol and file name starts with.

    Raises:
        InvalidParameterError: It is not.
    """
    if not _PREFIX.fullmatch(prefix):
        raise InvalidParameterError("prefix", prefix, "a lower-case C identifier (a-z, 0-9, _)")
    return prefix


def export_controller(
    controller: Controller,
    plan: Design,
    loop: DigitalLoop | None,
    start: np.ndarray,
    prefix: str = "afsmc",
    request: dict[str, Any] | None = None,
) -> ExportedLibrary:
    """The files of a designed controller with a kernel.

    Args:
        controller: The controller (built from ``plan``; one of the seven with a kernel).
        plan: Its design (for the header's account and certificate, the effort limits).
        loop: The design's digital loop (``None``: the ideal one): its velocity estimate and
            delay are compiled in.
        start: The run's initial configuration, where :c:func:`afsmc_reset` starts by default [rad].
        prefix: Prefix of symbols and files, a lower-case C identifier.
        request: What the manifest records of how it was asked for (the command's options).

    Raises:
        InvalidParameterError: A controller without a kernel, or a bad prefix.
    """
    check_prefix(prefix)
    sensing = Sensing.of(loop, controller, plan.control_dt)
    limits = plan.robot.saturation_limit if plan.torque_limits else None
    start = np.asarray(start, dtype=float)
    certificate = certify(plan)
    design = design_header(controller, sensing, start, limits)
    dynamics = generate(plan.robot, "afsmc", origin=_origin(plan))
    fields = {
        "title": f"{controller.name} controller for {plan.robot.name}: {plan.scenario.name}, "
        f"T = {plan.control_dt:g} s",
        "about": _comment(design_lines(plan, controller, loop)),
        "version": afsmc_version(),
        "state_version": str(STATE_VERSION),
        "library": str(zlib.crc32("\n".join([prefix, design, *dynamics.files.values()]).encode())),
        "robot": plan.robot.name,
        "controller": controller.name,
        "scenario": plan.scenario.name,
        "control_dt": repr(float(plan.control_dt)),
        "delay": str(sensing.delay),
        "slots": str(sensing.delay + 1),
        "certified": str(int(certificate.ok)),
    }
    files = {
        "afsmc.h": Template((TEMPLATES / "afsmc.h").read_text(encoding="utf-8")).substitute(fields),
        "afsmc_design.h": design,
        **dynamics.files,
        **{name: (TEMPLATES / name).read_text(encoding="utf-8") for name in ("afsmc.c", "afsmc_loop.c")},
        **{name: (TEMPLATES / name).read_text(encoding="utf-8") for name in ("CMakeLists.txt", "Makefile")},
    }
    manifest = {
        "afsmc_version": afsmc_version(),
        "prefix": prefix,
        "state_version": STATE_VERSION,
        "robot": plan.robot.name,
        "nv": plan.robot.nv,
        "controller": controller.name,
        "scenario": plan.scenario.name,
        "control_dt": plan.control_dt,
        "loop": None if loop is None else asdict(loop),
        "start": start.tolist(),
        "sources": [renamed(prefix, name) for name in LIBRARY_SOURCES],
        "certificate": certificate.to_json(),
        "request": request or {},
    }
    renamed_files = {renamed(prefix, name): renamed(prefix, text) for name, text in files.items()}
    return ExportedLibrary(prefix, renamed_files, manifest)
