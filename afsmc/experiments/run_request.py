"""One run, fully specified and validated before anything is simulated or written."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.memory import check_run_fits
from afsmc.core.validation import choice, positive_float, replaced, step_count, steps_per_period
from afsmc.design.scenario import Scenario
from afsmc.experiments.runner import CONTROLLERS, run_scenario
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.perturbed_urdf import check_mismatch
from afsmc.model.robot import RobotModel
from afsmc.simulation.plants import PLANT_BACKENDS, plant_class
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.simulator import INTEGRATORS, OnDivergence
from afsmc.simulation.watch import RunWatch


@dataclass(frozen=True)
class RunRequest:
    """What one ``afsmc run`` simulates: a scenario, a controller, a robot and the loop's timing.

    It is built once (by the command line from its flags, a preset file or a sweep's row)
    and validated here, so that a mistake is reported before any file is written.

    Attributes:
        scenario: The scenario, with every change applied.
        controller: Controller name.
        robot: The nominal robot (the controller's model).
        dt: Physics step [s].
        control_dt: Control period [s]; ``None`` means every physics step.
        integrator: ``"euler"``, ``"rk4"`` or ``"native"``.
        plant_backend: Physics engine of the plant.
        digital_loop: Sensor and delay between plant and controller; ``None`` is ideal.
        q0: Initial configuration [rad]; ``None`` applies the scenario's start rule.
        q0_offset: Offset of q(0) from the start rule [rad] (a campaign sample's).
        label: Stem of the output files.
        controller_library: A folder written by ``afsmc export`` whose library is the
            controller (``None``: the Python controller).
    """

    scenario: Scenario
    controller: str
    robot: RobotModel = field(compare=False)
    dt: float = 1e-4
    control_dt: float | None = None
    integrator: str = "euler"
    plant_backend: str = "pinocchio"
    digital_loop: DigitalLoop | None = None
    q0: tuple[float, ...] | None = None
    q0_offset: tuple[float, ...] | None = None
    label: str = ""
    controller_library: str | None = None

    def __post_init__(self) -> None:
        choice("controller", self.controller, CONTROLLERS)
        choice("integrator", self.integrator, INTEGRATORS)
        choice("plant", self.plant_backend, PLANT_BACKENDS)
        if self.integrator == "native" and not plant_class(self.plant_backend).has_native_step:
            raise InvalidParameterError(
                "integrator", self.integrator, f"'euler' or 'rk4' for the {self.plant_backend} plant"
            )
        dt = positive_float("dt", self.dt)
        if self.control_dt is not None:
            steps_per_period(positive_float("control_dt", self.control_dt), dt)
        check_run_fits(self.scenario.duration, step_count(self.scenario.duration, dt), self.robot.nv)
        self.scenario.check_joints(self.robot.nv)
        if not self.scenario.mismatch.is_nominal:
            check_mismatch(self.robot, self.scenario.mismatch)
        if self.q0 is not None:
            self.robot.check_configuration("q0", self.q0)
        if not self.label:
            object.__setattr__(self, "label", self.scenario.name)
        if self.controller_library is not None:
            from afsmc.export.binding import read_manifest  # numba (the kernels) only when asked

            read_manifest(Path(self.controller_library))

    def with_changes(self, **changes: object) -> RunRequest:
        """A copy with some fields replaced, validated again."""
        return replaced(self, "run request field", changes)

    def run(
        self,
        plant_model: RobotModel | None = None,
        on_divergence: OnDivergence = "return",
        watch: RunWatch | None = None,
    ) -> SimulationResult:
        """Simulate the request (on ``plant_model``, e.g. a perturbed URDF, when given; ``watch``: see
        :class:`~afsmc.simulation.watch.RunWatch`)."""
        return run_scenario(
            self.scenario,
            self.controller,
            self.robot,
            dt=self.dt,
            control_dt=self.control_dt,
            integrator=self.integrator,  # type: ignore[arg-type]
            on_divergence=on_divergence,
            q0=None if self.q0 is None else list(self.q0),
            q0_offset=None if self.q0_offset is None else list(self.q0_offset),
            plant_model=plant_model,
            plant_backend=self.plant_backend,
            digital_loop=self.digital_loop,
            watch=watch,
            controller_library=self.controller_library,
        )
