"""``afsmc serve-robot``: a run's simulated plant as a robot on a UDP port, for the exported loop.

The robot speaks the two datagrams of ``afsmc_loop.c``: "start" is answered with its state of
sequence 0 at the run's start, the torque of sequence k with its state of sequence k + 1 one
control period later; the "start" of a loop for another joint count is answered with a state's
16-byte header alone (its magic and this robot's joint count), which the loop reports. In
between it steps exactly as :func:`afsmc.simulate` does (the same actuators, semi-implicit
Euler at the physics step, the torque held over the period), and it measures itself as the
run's digital loop would: encoder noise and quantization, the delay of the torque; the
velocity estimate is left to the controller, as on a robot.
"""

from __future__ import annotations

import errno
import gc
import os
import socket
import struct
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import steps_per_period
from afsmc.export.binding import library_loop
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.trajectories import Trajectory, sample
from afsmc.simulation.plants.plant import Plant
from afsmc.simulation.sensor import Sensor

COMMAND_MAGIC = 0x43534641  # 'AFSC'
STATE_MAGIC = 0x53534641  # 'AFSS'
START, TORQUE, STOP = 0, 1, 2
#: Largest joint speed before the robot counts as diverged [rad/s] (the simulator's default).
MAX_SPEED = 1e3


def real_time(priority: int) -> str:
    """Run this process under SCHED_FIFO at ``priority`` where the system allows it; what it runs under.

    The simulated robot has to answer within a control period, every period: on a busy
    machine a process of the default scheduler is put aside for milliseconds at times.
    """
    if priority <= 0 or not hasattr(os, "sched_setscheduler"):
        return "SCHED_OTHER"
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (PermissionError, OSError) as exc:
        return f"SCHED_OTHER (SCHED_FIFO refused: {exc.strerror or exc})"
    return f"SCHED_FIFO {priority}"


@dataclass(frozen=True)
class Session:
    """What one session of the loop did to the robot.

    Attributes:
        commands: Torque commands applied.
        ignored: Datagrams that were not the next command (repeated, out of order, malformed).
        duration: Simulated time at the end [s].
        diverged: True when the robot left the admissible speeds and stopped answering.
        max_error: max |q_d − q| per joint from ``settle`` on, on the true state [rad].
        settle: Time from which ``max_error`` is taken [s] (half the session).
    """

    commands: int
    ignored: int
    duration: float
    diverged: bool
    max_error: Vector
    settle: float


class SimulatedRobot:
    """A plant stepped one control period per command, measured like the run's encoder.

    Args:
        plant: The run's plant.
        q0: Initial configuration [rad] (at rest).
        dt: Physics step [s].
        control_dt: Control period [s], a whole number of physics steps.
        loop: The run's digital loop (``None``: ideal); its velocity estimate is not applied.
        trajectory: The desired motion, for the session's tracking error.
    """

    def __init__(
        self,
        plant: Plant,
        q0: ArrayLike,
        dt: float,
        control_dt: float,
        loop: DigitalLoop | None,
        trajectory: Trajectory,
    ) -> None:
        self.plant = plant
        self.q0 = np.asarray(q0, dtype=float)
        self.dt = dt
        self.hold = steps_per_period(control_dt, dt)
        hardware = library_loop(loop)
        self.sensor = None if hardware is None else Sensor(hardware, plant.robot, control_dt)
        self.trajectory = trajectory
        self._step = 0
        self.q, self.dq = self.q0.copy(), np.zeros(plant.nv)
        self._log: list[tuple[float, Vector]] = []

    @property
    def t(self) -> float:
        """The robot's clock [s] (the simulator's: physics steps times dt)."""
        return self._step * self.dt

    def _measured(self) -> tuple[float, Vector, Vector]:
        self._log.append((self.t, self.q))
        if self.sensor is None:
            return self.t, self.q, self.dq
        q, dq = self.sensor.measure(self.q, self.dq)
        return self.t, q, dq

    def start(self) -> tuple[float, Vector, Vector]:
        """Back to the start at rest; the first state (t [s], q [rad], q̇ [rad/s])."""
        self._step = 0
        self.q, self.dq = self.q0.copy(), np.zeros(self.plant.nv)
        self._log = []
        self.plant.reset_actuators()
        if self.sensor is not None:
            self.sensor.reset(self.q, self.dq)
        return self._measured()

    def advance(self, command: Vector) -> tuple[float, Vector, Vector] | None:
        """Apply a torque command for one control period; the next state, ``None`` if it diverged."""
        plant, dt = self.plant, self.dt
        if self.sensor is not None:
            command = self.sensor.output(plant.saturate(command))
        dynamic = not plant.actuators.is_ideal
        tau = plant.actuate(command, dt)
        for i in range(self.hold):
            if i > 0 and dynamic:
                tau = plant.actuate(command, dt)
            self.dq = self.dq + dt * plant.acceleration(self.t, self.q, self.dq, tau)
            self.q = self.q + dt * self.dq
            self._step += 1
            if not self.dq @ self.dq <= MAX_SPEED * MAX_SPEED:  # also catches NaN
                return None
        return self._measured()

    def tracking(self) -> tuple[float, Vector]:
        """(settle time [s], max |q_d − q| per joint from it on) over the session so far."""
        times = np.array([t for t, _ in self._log])
        q = np.array([q for _, q in self._log])
        settle = 0.5 * float(times[-1])
        late = times >= settle
        q_d = sample(self.trajectory, times[late])[0]
        return settle, np.max(np.abs(q_d - q[late]), axis=0)


def _bind_error(host: str, port: int, error: OSError) -> InvalidParameterError:
    """The option a failed bind names: the port when it is taken or reserved, else the host."""
    why = error.strerror or str(error)
    if error.errno in (errno.EADDRINUSE, errno.EACCES):
        return InvalidParameterError("port", port, f"a UDP port free to listen on at {host} ({why})")
    return InvalidParameterError("host", host, f"an IPv4 address of this machine ({why})")


class RobotServer:
    """A :class:`SimulatedRobot` on a UDP port of 127.0.0.1 (or ``host``).

    Args:
        robot: The robot.
        port: UDP port; 0 lets the system choose (see :attr:`port`).
        host: Address to listen on.
    """

    def __init__(self, robot: SimulatedRobot, port: int = 5005, host: str = "127.0.0.1") -> None:
        self.robot = robot
        self.n = robot.plant.nv
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.socket.bind((host, port))
        except OSError as error:
            self.socket.close()
            raise _bind_error(host, port, error) from None
        #: The port it listens on.
        self.port = int(self.socket.getsockname()[1])
        self._command = struct.Struct(f"=IIQ{self.n}d")
        self._state = struct.Struct(f"=IIQd{2 * self.n}d")
        self._start = struct.pack("=II", COMMAND_MAGIC, START)

    def close(self) -> None:
        """Stop listening."""
        self.socket.close()

    def _foreign_start(self, packet: bytes) -> bool:
        """A "start" command of a loop for another joint count (16 + 8 nv bytes, nv ≥ 1), which gets
        a 16-byte header in answer: smaller than what asked for it, so no amplifier."""
        size = len(packet) - 16
        return size > 0 and size % 8 == 0 and packet[:8] == self._start

    def _send(self, address: tuple[str, int], sequence: int, state: tuple[float, Vector, Vector]) -> None:
        t, q, dq = state
        packet = self._state.pack(STATE_MAGIC, self.n, sequence, t, *q.tolist(), *dq.tolist())
        self.socket.sendto(packet, address)

    def serve(
        self, sessions: int | None = 1, on_session: Callable[[Session], None] | None = None
    ) -> list[Session]:
        """Answer the loop until ``sessions`` sessions have stopped (``None``: for ever).

        A session runs from a "start" to a "stop"; a new "start" begins a new one. The
        garbage collector is paused during a session (its pauses would make the robot late).
        """
        done: list[Session] = []
        expected, ignored, diverged, started = 0, 0, False, False
        while sessions is None or len(done) < sessions:
            packet, address = self.socket.recvfrom(65536)
            if len(packet) != self._command.size:
                ignored += 1
                if self._foreign_start(packet):  # a loop for another joint count: tell it this robot's
                    self.socket.sendto(struct.pack("=IIQ", STATE_MAGIC, self.n, 0), address)
                continue
            magic, kind, sequence, *tau = self._command.unpack(packet)
            if magic != COMMAND_MAGIC:
                ignored += 1
            elif kind == START:
                expected, ignored, diverged, started = 0, 0, False, True
                gc.disable()
                self._send(address, 0, self.robot.start())
            elif kind == TORQUE and started and not diverged and sequence == expected:
                state = self.robot.advance(np.array(tau))
                expected += 1
                if state is None:
                    diverged = True
                else:
                    self._send(address, expected, state)
            elif kind == STOP and started:
                settle, worst = self.robot.tracking()
                session = Session(expected, ignored, self.robot.t, diverged, worst, settle)
                done.append(session)
                started = False
                gc.enable()
                if on_session is not None:
                    on_session(session)
            else:
                ignored += 1
        return done
