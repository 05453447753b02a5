"""The outcome of a simulation: named arrays indexed [step, joint], saved as .npz."""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from afsmc.core.exceptions import ResultFileError
from afsmc.core.files import atomic_file, json_text
from afsmc.core.types import Vector

#: Array fields, each indexed [step, joint] except ``t`` which is [step].
ARRAYS = ("t", "q", "dq", "q_d", "dq_d", "e", "s", "tau", "gain", "u_r")


@dataclass
class SimulationResult:
    """Signals of one closed-loop run, sampled at every physics step.

    Attributes:
        t: Time [s], shape (steps,).
        q: Configuration [rad, m] (nq columns; nq > nv with continuous joints).
        dq: Joint velocities [rad/s].
        q_d: Desired positions [rad].
        dq_d: Desired velocities [rad/s].
        e: Tracking error q_d ⊖ q [rad] (q_d - q, or Pinocchio's difference).
        s: Sliding variable (held between control updates).
        tau: Applied torque [N·m] (held between control updates).
        gain: Reaching gain in effect (K_r, K_f) [N·m].
        u_r: Reaching torque, the controller's command minus u_eq (before saturation) [N·m].
        info: Run metadata: controller, scenario, dt, control_dt, integrator, robot, plant.
        status: ``"ok"`` or ``"diverged"``.
        message: Why the run stopped early, empty when it did not.
    """

    t: Vector
    q: Vector
    dq: Vector
    q_d: Vector
    dq_d: Vector
    e: Vector
    s: Vector
    tau: Vector
    gain: Vector
    u_r: Vector
    info: dict[str, Any] = field(default_factory=dict)
    status: str = "ok"
    message: str = ""

    @property
    def success(self) -> bool:
        """True when the run reached its final time."""
        return self.status == "ok"

    @property
    def joint_count(self) -> int:
        """Number of degrees of freedom (columns of e, q̇, τ; q has nq columns)."""
        return int(self.e.shape[1])

    @property
    def duration(self) -> float:
        """Simulated time span [s]."""
        return float(self.t[-1] - self.t[0]) if self.t.size else 0.0

    def save(self, path: str | Path) -> Path:
        """Write the result as a compressed .npz file (atomically) and return its path."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_name(path.name + ".npz")  # what np.savez would write
        meta = {"info": self.info, "status": self.status, "message": self.message}
        arrays = {name: getattr(self, name) for name in ARRAYS}
        with atomic_file(path, binary=True) as f:
            np.savez_compressed(f, meta=np.array(json_text(meta)), **arrays)  # type: ignore[arg-type]
        return path

    @classmethod
    def load(cls, path: str | Path) -> SimulationResult:
        """Read a result written by :meth:`save`.

        Raises:
            ResultFileError: The file is missing, is not an afsmc result, or its arrays
                disagree in length or in joint count.
        """
        path = Path(path)
        if not path.is_file():
            raise ResultFileError(str(path), "no such file")
        try:
            npz = np.load(path, allow_pickle=False)
            if not isinstance(npz, np.lib.npyio.NpzFile):
                raise ResultFileError(str(path), "a single array, not an .npz archive")
            with npz:
                missing = [name for name in (*ARRAYS, "meta") if name not in npz.files]
                if missing:
                    raise ResultFileError(str(path), f"missing arrays {', '.join(missing)}")
                meta = json.loads(str(npz["meta"]))
                arrays = {name: np.array(npz[name]) for name in ARRAYS}
        except (OSError, EOFError, ValueError, zipfile.BadZipFile, json.JSONDecodeError) as exc:
            raise ResultFileError(str(path), "not a readable .npz file") from exc
        _check_shapes(str(path), arrays)
        if not isinstance(meta, dict) or not all(k in meta for k in ("info", "status", "message")):
            raise ResultFileError(str(path), "its meta entry lacks info, status or message")
        if not isinstance(meta["info"], dict) or not isinstance(meta["status"], str):
            raise ResultFileError(str(path), "its meta entry is not the one afsmc writes")
        return cls(**arrays, info=meta["info"], status=meta["status"], message=str(meta["message"]))


def _check_shapes(path: str, arrays: dict[str, np.ndarray]) -> None:
    """Raise unless ``t`` is (steps,) and every signal is (steps, columns) with consistent columns."""
    t = arrays["t"]
    if t.ndim != 1 or t.size == 0 or not np.issubdtype(t.dtype, np.number):
        raise ResultFileError(path, f"t must be a non-empty 1-D array of times; its shape is {t.shape}")
    for name in ARRAYS[1:]:
        a = arrays[name]
        if a.ndim != 2 or a.shape[0] != t.size or not np.issubdtype(a.dtype, np.number):
            raise ResultFileError(path, f"{name} has shape {a.shape}; t has shape {t.shape}")
    joints = arrays["e"].shape[1]
    for name in ("dq", "dq_d", "s", "tau", "gain"):
        if arrays[name].shape[1] != joints:
            raise ResultFileError(path, f"{name} has {arrays[name].shape[1]} columns, e has {joints}")
    if arrays["q"].shape[1] < joints or arrays["q_d"].shape[1] != arrays["q"].shape[1]:
        raise ResultFileError(
            path,
            f"q and q_d have {arrays['q'].shape[1]} and {arrays['q_d'].shape[1]} columns for {joints} joints",
        )
