"""The outcome of a simulation: named arrays indexed [step, joint], saved as compressed .npz.

A result is logged at every physics step, or at a lower rate (:meth:`SimulationResult.thinned`)
for plots and replay; a thinned result keeps the metrics of the full-rate signals
(:class:`KeptMetrics`), so that nothing computed from them is lost. Files written before
the log rate was recorded load as full-rate results.
"""

from __future__ import annotations

import io
import json
import math
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from afsmc.core.exceptions import ResultFileError
from afsmc.core.files import atomic_file, json_text
from afsmc.core.types import Vector
from afsmc.core.validation import integer

#: Array fields, each indexed [step, joint] except ``t`` which is [step].
ARRAYS = ("t", "q", "dq", "q_d", "dq_d", "e", "s", "tau", "gain", "u_r")
#: zlib level of saved results: level 1 writes about 1.5 times faster than numpy's default
#: for 1 % more bytes.
COMPRESSION_LEVEL = 1
#: An array is deflated when a sample of its bytes (:data:`SAMPLE_BYTES`) shrinks below this
#: share, to where deflating saves a byte for little CPU; one that shrinks by less is stored as it
#: is: a noisy float signal (5-10 % smaller deflated), AFSMC's adaptive gain (13 % on planar_3dof,
#: where deflating it took 0.65 of the 1.15 ms per simulated second of writing the .npz, for 2 % of
#: its bytes), and q_d (41 % on ur5's tracking, where deflating it took 38 of the 83 ms of writing
#: a 64 s run's .npz: 30 ms per MB saved, where t and q̇_d cost 7 ms).
DEFLATED_SHARE, SAMPLE_BYTES = 0.5, 2**16
#: What ``meta["e"]`` says when ``e`` was left out of the file, being q_d - q exactly.
DERIVED_ERROR = "q_d - q"
#: Name prefix, in the .npz, of the full-rate metrics a thinned result keeps.
METRIC_PREFIX = "metric_"


@dataclass(frozen=True)
class KeptMetrics:
    """The metrics of a run's full-rate signals, kept by a result logged at a lower rate.

    Attributes:
        values: Each metric of :class:`afsmc.analysis.metrics.Metrics`, one value per joint.
        sample_time: Sample time of the per-sample sums [s].
        cutoff: Cutoff of the high-frequency fractions [Hz].
    """

    values: dict[str, Vector]
    sample_time: float
    cutoff: float


@dataclass
class SimulationResult:
    """Signals of one closed-loop run, sampled at every physics step or every ``log_every`` steps.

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
        log_every: Physics steps between logged samples (the last sample is always logged).
        kept: The full-rate metrics, when the log is thinned (``None`` at full rate).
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
    log_every: int = 1
    kept: KeptMetrics | None = None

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

    @property
    def log_rate(self) -> float:
        """Logged samples per second [Hz]: from ``info["dt"]``, else the first time step (NaN if none)."""
        dt = self.info.get("dt")
        if isinstance(dt, int | float) and dt > 0:
            return 1.0 / (self.log_every * float(dt))
        step = float(self.t[1] - self.t[0]) if self.t.size > 1 else 0.0
        return 1.0 / step if step > 0.0 else math.nan

    def thinned(self, every: int, kept: KeptMetrics) -> SimulationResult:
        """The result logged every ``every`` samples of this one (and at its last), keeping ``kept``.

        Raises:
            InvalidParameterError: ``every`` is not a whole number >= 1.
        """
        every = integer("every", every, minimum=1)
        rows = np.arange(0, self.t.size, every)
        if rows[-1] != self.t.size - 1:
            rows = np.append(rows, self.t.size - 1)
        # np.take copies whole rows: about 9 times faster here than indexing with ``rows``
        arrays = {name: np.take(getattr(self, name), rows, axis=0) for name in ARRAYS}
        return SimulationResult(
            **arrays,
            info=dict(self.info),
            status=self.status,
            message=self.message,
            log_every=self.log_every * every,
            kept=kept,
        )

    def save(self, path: str | Path) -> Path:
        """Write the result as an .npz file (atomically, arrays that shrink deflated) and return its path.

        The metadata (``meta``: info, status, message, the log rate and the settings of the
        kept metrics) is strict JSON; the signals and kept metrics are arrays. ``e`` is left
        out when it is exactly ``q_d - q`` (no continuous joints), which :meth:`load` recomputes.
        """
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_name(path.name + ".npz")  # what np.savez would write
        meta: dict[str, Any] = {
            "info": self.info,
            "status": self.status,
            "message": self.message,
            "log_every": self.log_every,
            "log_rate": self.log_rate,
        }
        arrays = {name: getattr(self, name) for name in ARRAYS}
        if self.q.shape == self.e.shape and np.array_equal(self.e, self.q_d - self.q):
            meta["e"] = DERIVED_ERROR
            del arrays["e"]
        if self.kept is not None:
            meta["kept_metrics"] = {"sample_time": self.kept.sample_time, "cutoff": self.kept.cutoff}
            arrays.update({METRIC_PREFIX + name: value for name, value in self.kept.values.items()})
        arrays["meta"] = np.array(json_text(meta))
        with atomic_file(path, binary=True) as f, zipfile.ZipFile(f, "w", allowZip64=True) as archive:
            for name, value in arrays.items():
                buffer = io.BytesIO()
                np.lib.format.write_array(buffer, np.asanyarray(value), allow_pickle=False)
                data = buffer.getvalue()
                sample = data[:SAMPLE_BYTES]
                deflate = len(zlib.compress(sample, COMPRESSION_LEVEL)) < DEFLATED_SHARE * len(sample)
                kind = zipfile.ZIP_DEFLATED if deflate else zipfile.ZIP_STORED
                archive.writestr(f"{name}.npy", data, compress_type=kind, compresslevel=COMPRESSION_LEVEL)
        return path

    @classmethod
    def load(cls, path: str | Path) -> SimulationResult:
        """Read a result written by :meth:`save`.

        Raises:
            ResultFileError: The file is missing, is not an afsmc result, its times are not finite
                or go back, or its arrays disagree in length or in joint count.
        """
        path = Path(path)
        if not path.is_file():
            raise ResultFileError(
                str(path), "a folder, not a result's .npz" if path.is_dir() else "no such file"
            )
        try:
            npz = np.load(path, allow_pickle=False)
            if not isinstance(npz, np.lib.npyio.NpzFile):
                raise ResultFileError(str(path), "a single array, not an .npz archive")
            with npz:
                meta = json.loads(str(npz["meta"])) if "meta" in npz.files else {}
                derived = isinstance(meta, dict) and meta.get("e") == DERIVED_ERROR
                stored = [name for name in ARRAYS if not (derived and name == "e")]
                missing = [name for name in (*stored, "meta") if name not in npz.files]
                if missing:
                    raise ResultFileError(str(path), f"missing arrays {', '.join(missing)}")
                arrays = {name: np.array(npz[name]) for name in stored}
                metrics = {
                    name[len(METRIC_PREFIX) :]: np.array(npz[name])
                    for name in npz.files
                    if name.startswith(METRIC_PREFIX)
                }
        except (OSError, EOFError, ValueError, zipfile.BadZipFile, json.JSONDecodeError) as exc:
            raise ResultFileError(str(path), "not a readable .npz file") from exc
        _check_shapes(str(path), arrays)
        if derived:
            arrays["e"] = arrays["q_d"] - arrays["q"]
        if not isinstance(meta, dict) or not all(k in meta for k in ("info", "status", "message")):
            raise ResultFileError(str(path), "its meta entry lacks info, status or message")
        if not isinstance(meta["info"], dict) or not isinstance(meta["status"], str):
            raise ResultFileError(str(path), "its meta entry is not the one afsmc writes")
        return cls(
            **arrays,
            info=meta["info"],
            status=meta["status"],
            message=str(meta["message"]),
            log_every=_log_every(str(path), meta),  # files of before the log rate: every step
            kept=_kept(str(path), meta, metrics, arrays["e"].shape[1]),
        )


def _log_every(path: str, meta: dict[str, Any]) -> int:
    """The file's physics steps per logged sample (1 when it does not say: it predates thinning)."""
    every = meta.get("log_every", 1)
    if isinstance(every, bool) or not isinstance(every, int) or every < 1:
        raise ResultFileError(path, f"its log_every is {every!r}, not a whole number >= 1")
    return every


def _kept(path: str, meta: dict[str, Any], metrics: dict[str, Vector], joints: int) -> KeptMetrics | None:
    """The kept full-rate metrics of a file, ``None`` when it has none."""
    settings = meta.get("kept_metrics")
    if settings is None and not metrics:
        return None
    if not isinstance(settings, dict) or not metrics:
        raise ResultFileError(path, "its kept metrics lack their arrays or their settings")
    for name, value in metrics.items():
        if value.shape != (joints,):
            raise ResultFileError(path, f"its kept metric {name} has shape {value.shape}, not ({joints},)")
    try:
        return KeptMetrics(metrics, float(settings["sample_time"]), float(settings["cutoff"]))
    except (KeyError, TypeError, ValueError) as exc:
        raise ResultFileError(path, "its kept metrics lack sample_time or cutoff") from exc


def first_bad_time(t: Vector, *, strict: bool = False) -> int | None:
    """The first sample of ``t`` that is not finite or goes back (with ``strict``, or repeats the one
    before); ``None`` when there is none. What a result's readers (its file, the viewer, the
    metrics) check its times with."""
    broken = ~np.isfinite(t)
    steps = np.diff(t)
    broken[1:] |= steps <= 0.0 if strict else steps < 0.0
    return int(np.argmax(broken)) if broken.any() else None


def _check_shapes(path: str, arrays: dict[str, np.ndarray]) -> None:
    """Raise unless ``t`` is (steps,) and every signal is (steps, columns) with consistent columns.

    Without ``e`` (left out as q_d - q), q must have one column per joint.
    """
    t = arrays["t"]
    if t.ndim != 1 or t.size == 0 or not np.issubdtype(t.dtype, np.number):
        raise ResultFileError(path, f"t must be a non-empty 1-D array of times; its shape is {t.shape}")
    k = first_bad_time(t)
    if k is not None:
        where = f"sample {k} is {float(t[k])!r}"
        raise ResultFileError(path, f"t must be finite times that do not go back ({where})")
    for name in (name for name in ARRAYS[1:] if name in arrays):
        a = arrays[name]
        if a.ndim != 2 or a.shape[0] != t.size or not np.issubdtype(a.dtype, np.number):
            raise ResultFileError(path, f"{name} has shape {a.shape} of {a.dtype}; t has shape {t.shape}")
    first = "e" if "e" in arrays else "dq"
    joints = arrays[first].shape[1]
    for name in ("dq", "dq_d", "s", "tau", "gain"):
        if arrays[name].shape[1] != joints:
            raise ResultFileError(path, f"{name} has {arrays[name].shape[1]} columns, {first} has {joints}")
    if (
        arrays["q"].shape[1] < joints
        or arrays["q_d"].shape[1] != arrays["q"].shape[1]
        or (first == "dq" and arrays["q"].shape[1] != joints)
    ):
        raise ResultFileError(
            path,
            f"q and q_d have {arrays['q'].shape[1]} and {arrays['q_d'].shape[1]} columns for {joints} joints",
        )
