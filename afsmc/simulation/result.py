"""The outcome of a simulation: named arrays indexed [step, joint], saved as .npz."""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from afsmc.core.exceptions import ResultFileError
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
        """Write the result as a compressed .npz file and return its path."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_name(path.name + ".npz")  # what np.savez would write
        meta = {"info": self.info, "status": self.status, "message": self.message}
        arrays = {name: getattr(self, name) for name in ARRAYS}
        np.savez_compressed(path, meta=np.array(json.dumps(meta, default=_plain)), **arrays)  # type: ignore[arg-type]
        return path

    @classmethod
    def load(cls, path: str | Path) -> SimulationResult:
        """Read a result written by :meth:`save`.

        Raises:
            ResultFileError: The file is missing or is not an afsmc result.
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
        t = arrays["t"]
        for name, array in arrays.items():
            if array.ndim != (1 if name == "t" else 2) or array.shape[0] != t.shape[0]:
                raise ResultFileError(str(path), f"{name} has shape {array.shape}; t has shape {t.shape}")
        return cls(**arrays, info=meta["info"], status=meta["status"], message=meta["message"])


def _plain(value: Any) -> Any:
    """JSON form of numpy scalars and arrays found in ``info``."""
    return value.tolist() if isinstance(value, np.generic | np.ndarray) else str(value)
