"""The frozen settings of a campaign file, each validated at construction."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.validation import MAX_RUNS, choice, integer, positive_float, steps_per_period

#: Integrators a campaign run may use (MuJoCo's own is not offered: campaigns use Pinocchio).
INTEGRATORS = ("euler", "rk4")


@dataclass(frozen=True)
class SimulationSettings:
    """How each run is simulated.

    Attributes:
        robot: Robot name (see ``afsmc robots``) or URDF path.
        joints: Joints to control, the others locked at home; ``None`` for the robot's defaults.
        dt: Physics step [s].
        control_dt: Control period [s]; ``None`` means every physics step.
        integrator: ``"euler"`` or ``"rk4"``.
        loop: The ``[loop]`` table: the controller board every run is designed for and
            measured through (``{}``: the ideal loop).
    """

    robot: str = "planar_3dof"
    joints: tuple[str, ...] | None = None
    dt: float = 1e-4
    control_dt: float | None = None
    integrator: str = "euler"
    loop: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.robot, str) or not self.robot:
            raise InvalidParameterError("robot", self.robot, "a robot name or a URDF path")
        if self.joints is not None and (
            not self.joints or not all(isinstance(j, str) and j for j in self.joints)
        ):
            raise InvalidParameterError("joints", self.joints, "a list of joint names")
        if self.joints is not None and len(set(self.joints)) != len(self.joints):
            raise InvalidParameterError("joints", list(self.joints), "a list without repeats")
        positive_float("dt", self.dt)
        if self.control_dt is not None:
            steps_per_period(positive_float("control_dt", self.control_dt), self.dt)
        choice("integrator", self.integrator, INTEGRATORS)


#: Most worker processes of a LocalCluster (the processes of one machine).
MAX_WORKERS = 1024
#: Longest wait for a scheduler and its workers [s]: a day.
MAX_TIMEOUT = 86_400.0


def timeout(field: str, value: object) -> float:
    """A wait in seconds: > 0 and at most :data:`MAX_TIMEOUT` (longer is a hang)."""
    seconds = positive_float(field, value)
    if seconds > MAX_TIMEOUT:
        raise InvalidParameterError(field, value, f"at most {MAX_TIMEOUT:g} s (a day)")
    return seconds


@dataclass(frozen=True)
class ExecutionSettings:
    """Where and how runs execute.

    Attributes:
        scheduler: Address of an existing Dask scheduler; ``None`` starts a LocalCluster.
        workers: Worker processes of the LocalCluster; ``None`` means one per core.
        batch_size: Runs per Dask task; ``None`` chooses it from the run and worker counts.
        timeout: How long to wait for a scheduler and its workers [s].
    """

    scheduler: str | None = None
    workers: int | None = None
    batch_size: int | None = None
    timeout: float = 10.0

    def __post_init__(self) -> None:
        if self.scheduler is not None and (not isinstance(self.scheduler, str) or not self.scheduler):
            raise InvalidParameterError("scheduler", self.scheduler, "an address like 'tcp://host:8786'")
        for name, largest in (("workers", MAX_WORKERS), ("batch_size", MAX_RUNS)):
            if getattr(self, name) is not None:
                integer(name, getattr(self, name), minimum=1, maximum=largest)
        timeout("timeout", self.timeout)

    def overridden(
        self,
        scheduler: str | None = None,
        workers: int | None = None,
        batch_size: int | None = None,
        timeout: float | None = None,
    ) -> ExecutionSettings:
        """These settings with each value given in place of the own; a falsy one (``None``) keeps the own."""
        return ExecutionSettings(
            scheduler or self.scheduler,
            workers or self.workers,
            batch_size or self.batch_size,
            timeout or self.timeout,
        )
