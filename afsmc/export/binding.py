"""An exported controller compiled and called from Python (ctypes), and run as the simulator's controller.

:class:`ControllerLibrary` compiles a folder written by ``afsmc export`` (its library sources,
at first use, into the cache of :mod:`afsmc.codegen.build`) and calls its C API.
:class:`LibraryController` is a :class:`~afsmc.control.controllers.Controller` whose step is
the library's ``afsmc_step``: the velocity estimate, the delay prediction, the control law
and the saturation all in C. :func:`library_loop` is the digital loop the simulator then
keeps for itself: the encoder (noise, quantization) and the delay of the torque, as a
robot's hardware would, while the estimate it would have made is the library's.
"""

from __future__ import annotations

import ctypes
import json
import re
from dataclasses import replace
from itertools import zip_longest
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from afsmc.codegen import load_library, shared_library
from afsmc.control.controllers import Controller, ControlOutput
from afsmc.core.exceptions import FileContentError, InvalidParameterError
from afsmc.core.types import Vector
from afsmc.export.design_data import Sensing, design_header
from afsmc.export.library import MANIFEST, STATE_VERSION, renamed
from afsmc.model.digital_loop import DigitalLoop

#: The names of the vectors a step takes, in order (for the messages).
_SIGNALS = ("q", "dq", "q_d", "dq_d", "ddq_d")
#: AFSMC_ERROR_INPUT: a step given values that are not finite (it did nothing).
INPUT_ERROR = -2
_DOUBLES = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")


def read_manifest(folder: Path) -> dict[str, Any]:
    """The manifest of an exported folder.

    Raises:
        FileContentError: The folder has no readable manifest of this afsmc's state layout.
    """
    path = folder / MANIFEST
    if not path.is_file():
        raise FileContentError(str(folder), f"no {MANIFEST}: not a folder written by afsmc export")
    try:
        manifest: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise FileContentError(str(path), f"not an afsmc export manifest ({exc})") from exc
    if manifest.get("state_version") != STATE_VERSION:
        raise FileContentError(
            str(path), f"state layout {manifest.get('state_version')!r}; export again with this afsmc"
        )
    return manifest


class ControllerLibrary:
    """The C API of an exported folder, compiled and loaded, with one state.

    Args:
        folder: A folder written by ``afsmc export``.

    Raises:
        FileContentError: Not an exported folder, or a source is missing.
        CompilerError: No compiler, or it refused the sources.
    """

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        self.manifest = read_manifest(self.folder)
        prefix = self.manifest["prefix"]
        files = {}
        for path in sorted(self.folder.iterdir()):
            if path.suffix == ".h" or path.name in self.manifest["sources"]:
                files[path.name] = path.read_text(encoding="utf-8")
        missing = [s for s in self.manifest["sources"] if s not in files]
        if missing:
            raise FileContentError(str(self.folder), f"missing {', '.join(missing)}")
        self.path = shared_library(prefix, files)
        library = load_library(self.path)
        self.nv = int(self.manifest["nv"])
        self._functions: dict[str, Any] = {}
        for name, arguments, result in (
            ("init", [ctypes.c_void_p], ctypes.c_int),
            ("reset", [ctypes.c_void_p, _DOUBLES, _DOUBLES], None),
            ("state_size", [], ctypes.c_size_t),
            ("lead", [ctypes.c_void_p], ctypes.c_double),
            ("reference", [ctypes.c_double, _DOUBLES, _DOUBLES, _DOUBLES], None),
            *(
                (kind, [ctypes.c_void_p, ctypes.c_double, _DOUBLES, _DOUBLES, _DOUBLES], ctypes.c_int)
                for kind in ("step", "control")
            ),
            *(
                (kind, [ctypes.c_void_p, ctypes.c_double, *[_DOUBLES] * 6], ctypes.c_int)
                for kind in ("step_reference", "control_reference")
            ),
        ):
            function = getattr(library, f"{prefix}_{name}")
            function.argtypes, function.restype = arguments, result
            self._functions[name] = function
        self._state = ctypes.create_string_buffer(int(self._functions["state_size"]()))
        self._output = np.zeros((4, self.nv))
        if self._functions["init"](self._state) != 0:
            raise FileContentError(str(self.folder), "afsmc_init refused its state")

    def _vector(self, field: str, value: ArrayLike) -> Vector:
        vector = np.ascontiguousarray(value, dtype=float)
        if vector.shape != (self.nv,):
            raise InvalidParameterError(field, vector.shape, f"a vector of {self.nv} numbers")
        return vector

    def reset(self, q0: ArrayLike | None = None, dq0: ArrayLike | None = None) -> None:
        """``afsmc_reset``: estimators from (q0 [rad], q̇0 [rad/s]); ``None``: the design's start, at rest."""
        start = self.manifest["start"] if q0 is None else q0
        self._functions["reset"](
            self._state,
            self._vector("q0", start),
            self._vector("dq0", np.zeros(self.nv) if dq0 is None else dq0),
        )

    def _call(self, name: str, t: float, *vectors: ArrayLike) -> ControlOutput:
        arrays = [self._vector(field, v) for field, v in zip(_SIGNALS, vectors, strict=False)]
        if self._functions[name](self._state, t, *arrays, self._output) == INPUT_ERROR:
            given = ", ".join(_SIGNALS[: len(arrays)])
            raise InvalidParameterError(f"t, {given}", t, f"finite values (afsmc_{name} refused them)")
        tau, s, gain, u_r = self._output.copy()
        return ControlOutput(tau, s, gain, u_r)

    def step(self, t: float, q: ArrayLike, dq: ArrayLike) -> ControlOutput:
        """``afsmc_step``: estimator, control law at t + lead, saturation (t [s], q [rad], q̇ [rad/s])."""
        return self._call("step", t, q, dq)

    def control(self, t: float, q: ArrayLike, dq: ArrayLike) -> ControlOutput:
        """``afsmc_control``: the control law alone, the Python controller's ``step``."""
        return self._call("control", t, q, dq)

    def control_reference(
        self, t: float, q: ArrayLike, dq: ArrayLike, q_d: ArrayLike, dq_d: ArrayLike, ddq_d: ArrayLike
    ) -> ControlOutput:
        """``afsmc_control_reference``: the control law with the caller's reference."""
        return self._call("control_reference", t, q, dq, q_d, dq_d, ddq_d)

    def step_reference(
        self, t: float, q: ArrayLike, dq: ArrayLike, q_d: ArrayLike, dq_d: ArrayLike, ddq_d: ArrayLike
    ) -> ControlOutput:
        """``afsmc_step_reference``: :meth:`step` with the caller's reference."""
        return self._call("step_reference", t, q, dq, q_d, dq_d, ddq_d)

    def reference(self, t: float) -> tuple[Vector, Vector, Vector]:
        """``afsmc_reference``: the scenario's (q_d, q̇_d, q̈_d) at t [s]."""
        q_d, dq_d, ddq_d = (np.zeros(self.nv) for _ in range(3))
        self._functions["reference"](t, q_d, dq_d, ddq_d)
        return q_d, dq_d, ddq_d

    def lead(self) -> float:
        """``afsmc_lead`` [s]."""
        return float(self._functions["lead"](self._state))


def library_loop(loop: DigitalLoop | None) -> DigitalLoop | None:
    """What the simulator keeps of a digital loop when the library estimates: encoder and delay."""
    if loop is None or not loop.estimate_velocity:
        return loop
    kept = replace(loop, velocity="measured", velocity_filter_time=None, observer_bandwidth=None)
    return None if kept.is_ideal else kept


class LibraryController(Controller):
    """A controller whose whole step is an exported library's ``afsmc_step``.

    Built beside the Python controller of the same design (its model and motion, for the
    simulator's records). Simulate it with the loop :func:`library_loop` gives.

    Args:
        library: The compiled library.
        like: The Python controller it replaces.
        q0: The run's initial configuration, where the estimators start [rad].
        loop: The design's digital loop (``None``: ideal): a difference starts from the
            encoder's reading of q0, as the simulator's sensor does.
    """

    def __init__(
        self, library: ControllerLibrary, like: Controller, q0: ArrayLike, loop: DigitalLoop | None
    ) -> None:
        super().__init__(like.tracking)
        self.name = like.name
        self.library = library
        start = np.asarray(q0, dtype=float)
        if loop is not None and loop.velocity == "difference" and loop.quantization > 0.0:
            start = loop.quantization * np.round(start / loop.quantization)
        self._start = start

    def reset(self) -> None:
        """The library's state back to its first step, its estimators at the run's start at rest."""
        super().reset()
        self.library.reset(self._start, np.zeros(self.robot.nv))

    def step(self, t: float, q: Vector, dq: Vector) -> ControlOutput:
        """The library's ``afsmc_step`` at the sample time t [s] from the measured (q, q̇)."""
        return self.library.step(t, q, dq)

    def reaching(self, t: float, s: Vector, s_rate: Vector, e: Vector, de: Vector) -> tuple[Vector, Vector]:
        """Not separable: the library computes the whole step in :meth:`step`."""
        raise TypeError("an exported library computes the whole step: call step()")


def library_controller(
    folder: str | Path,
    like: Controller,
    q0: ArrayLike,
    loop: DigitalLoop | None,
    control_dt: float,
    effort: Vector | None,
) -> tuple[LibraryController, DigitalLoop | None]:
    """The exported library in ``folder`` as the controller of a run, and the loop to simulate it with.

    The library must be the one ``afsmc export`` writes for this run's design: its
    ``afsmc_design.h`` is compared with the one the run's controller gives.

    Args:
        folder: A folder written by ``afsmc export``.
        like: The run's Python controller.
        q0: The run's initial configuration [rad].
        loop: The run's digital loop (``None``: ideal).
        control_dt: The run's control period [s].
        effort: The plant's torque limits (``None``: none) [N·m].

    Raises:
        FileContentError: Not an exported folder.
        InvalidParameterError: A library exported for another design (controller, robot,
            gains, motion, loop or start).
        CompilerError: No compiler, or it refused the sources.
    """
    library = ControllerLibrary(folder)
    manifest = library.manifest
    expected = renamed(
        manifest["prefix"],
        design_header(like, Sensing.of(loop, like, control_dt), np.asarray(q0, dtype=float), effort),
    )
    found_path = library.folder / renamed(manifest["prefix"], "afsmc_design.h")
    found = found_path.read_text(encoding="utf-8") if found_path.is_file() else ""
    if (manifest["controller"], manifest["robot"], manifest["nv"]) != (
        like.name,
        like.robot.name,
        like.robot.nv,
    ):
        what = f"{manifest['controller']} on {manifest['robot']} ({manifest['nv']} joints)"
        raise InvalidParameterError("controller library", str(folder), f"exported for this run, not {what}")
    if found != expected:
        where, given = _first_difference(found, expected), _exported_with(manifest)
        duration = "" if "--duration" in given else ", --duration included"  # the motion's length designs too
        raise InvalidParameterError(
            "controller library",
            str(folder),
            f"exported for this run's design (afsmc_design.h differs first at {where}; it was exported "
            f"with {given} and every other option at its default{duration}: run with just those, or "
            "export again with the run's options)",
        )
    return LibraryController(library, like, q0, loop), library_loop(loop)


#: Options an export's manifest records that are not its design's: where and when it wrote.
_NOT_DESIGN = ("command", "out", "prefix", "started")
_ENTRY = re.compile(r"^\s*(?:#define|static const double)\s+(\w+)")


def _first_difference(found: str, expected: str) -> str:
    """The name of the first entry (``#define`` or array) where two design headers differ."""
    for a, b in zip_longest(found.splitlines(), expected.splitlines(), fillvalue=""):
        if a != b:
            named = _ENTRY.match(a) or _ENTRY.match(b)
            return named.group(1) if named else repr(a or b)
    return "its end"


def _exported_with(manifest: dict[str, Any]) -> str:
    """The design's options the export was given, as flags (``the defaults`` for none)."""
    request = manifest.get("request", {})
    flags = [
        f"--{name.replace('_', '-')}" + ("" if value is True else f" {value}")
        for name, value in sorted(request.items() if isinstance(request, dict) else [])
        if name not in _NOT_DESIGN and value not in (False, None, [], "")
    ]
    return " ".join(flags) or "the defaults"
