"""The simulated robot of `afsmc serve-robot`, alone and in a loopback run of the exported fixed-rate loop."""

from __future__ import annotations

import json
import re
import socket
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from functools import partial
from pathlib import Path

import numpy as np
import pytest
from bounded import returned_within

from afsmc import get_scenario, load_robot
from afsmc.cli import main
from afsmc.codegen import find_compiler
from afsmc.core.exceptions import CompilerError
from afsmc.design.certificate import certify
from afsmc.experiments.runner import checked_design, prepare_run
from afsmc.export.robot_server import SimulatedRobot
from afsmc.model.digital_loop import TYPICAL, DigitalLoop
from afsmc.simulation.simulator import simulate

DT, CONTROL_DT = 1e-4, 1e-3
#: Share of a loopback run's cycles that may miss their deadline or step on a late state for the
#: certificate's bound (which takes the loop on time) to be held to: on a quiet machine 0-3 in 1000,
#: and a run with 29 misses still tracked within it.
ON_TIME_SLACK = 0.05


@pytest.mark.parametrize("loop", [None, TYPICAL], ids=["ideal", "noise-quantization-delay"])
def test_robot_steps_as_the_simulator(loop: DigitalLoop | None, monkeypatch: pytest.MonkeyPatch) -> None:
    """Driven by the Python controller, the robot's states are simulate()'s at the samples, bit for bit
    (both on Pinocchio's dynamics: the simulator's generated C agrees to 1e-12, not to the bit)."""
    monkeypatch.setenv("AFSMC_DYNAMICS", "pinocchio")
    run = prepare_run("tracking", "afsmc", load_robot("ur5"), DT, CONTROL_DT, 0.3, digital_loop=loop)
    result = simulate(
        run.controller, run.plant, run.q0, run.duration, DT, CONTROL_DT, digital_loop=run.digital_loop
    )
    robot = SimulatedRobot(run.plant, run.q0, DT, CONTROL_DT, run.digital_loop, run.controller.trajectory)
    controller = run.controller
    controller.reset()
    t, q, dq = robot.start()
    states = [robot.q]
    for _ in range(round(run.duration / CONTROL_DT)):
        state = robot.advance(controller.step(t, q, dq).tau)
        assert state is not None
        t, q, dq = state
        states.append(robot.q)
    np.testing.assert_array_equal(np.array(states), result.q[:: round(CONTROL_DT / DT)])


def _built_loop(flags: list[str], out: Path) -> Path:
    """The exported loop program of ``flags`` (``export``'s options), built in ``out``."""
    try:
        find_compiler()
    except CompilerError as exc:
        pytest.skip(f"no C compiler to build the loop: {exc}")
    assert main(["export", *flags, "--out", str(out)]) == 0
    subprocess.run(["make", "-s", "-C", str(out)], check=True, capture_output=True)
    return out / "afsmc_loop"


@contextmanager
def _robot_server(flags: list[str]) -> Iterator[tuple[subprocess.Popen[str], str]]:
    """``afsmc serve-robot`` with ``flags`` on a free port: the process and its port."""
    server = subprocess.Popen(
        [str(Path(sys.executable).parent / "afsmc"), "serve-robot", *flags, "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert server.stdout is not None
        banner = server.stdout.readline()
        found = re.search(r"udp 127\.0\.0\.1:(\d+)", banner)
        assert found, banner + (server.stderr.read() if server.stderr else "")
        yield server, found.group(1)
    finally:
        server.kill()


def test_loopback_run_of_the_fixed_rate_loop(tmp_path: Path) -> None:
    """The exported ur5 loop runs 1 s at 1 kHz against serve-robot on loopback and tracks within the bound."""
    flags = ["--robot", "ur5", "--control-dt", str(CONTROL_DT)]
    program = _built_loop(flags, tmp_path / "ur5")
    with _robot_server(flags) as (server, port):
        loop = subprocess.run(
            [str(program), "--port", port, "--duration", "1"], capture_output=True, text=True, timeout=60
        )
        assert loop.returncode == 0, loop.stderr
        assert server.stdout is not None
        session = server.stdout.readline()
        assert server.wait(timeout=30) == 0
    report = json.loads(loop.stdout.splitlines()[-1])
    assert report["cycles"] == 1000 and report["period_ns"] == 1_000_000
    for name in ("wake_ns", "wait_ns", "step_ns", "cycle_ns"):
        times = report[name]
        assert 0 <= times["p50"] <= times["p99"] <= times["max"]
    assert "p50" in loop.stderr and "deadline misses" in loop.stderr
    assert session.startswith("session: 1000 commands, 0 ignored"), session
    errors = re.search(r"\[rad\]: ([^(]*)\(", session)
    assert errors, session
    if max(report["misses"], report["late_states"]) > ON_TIME_SLACK * report["cycles"]:
        # the bound is the loop's on time; a shared machine that stalled the loop (40 % of its
        # deadlines missed in 1 run of 10 here, wake-ups late by 10 ms) voids it, not the code
        pytest.skip(
            f"the machine stalled the loop: {report['misses']} deadline misses, "
            f"{report['late_states']} late states in {report['cycles']} cycles"
        )
    plan = checked_design(load_robot("ur5"), get_scenario("tracking"), CONTROL_DT, None)
    bound = np.array([j.error_bounds["afsmc"] for j in certify(plan).joints])
    assert np.all(np.array([float(x) for x in errors.group(1).split()]) <= bound), session


@pytest.mark.parametrize(
    ("robot", "period", "words"),
    [
        ("ur5", CONTROL_DT, "the robot at 127.0.0.1:{port} has 6 joints; this controller has 3"),
        ("planar_3dof", 1e-4, "the robot steps 0.0001 s per command; this controller's period is 0.001 s"),
    ],
    ids=["other joint count", "other period"],
)
def test_the_loop_stops_on_a_robot_it_was_not_exported_for(
    robot: str, period: float, words: str, tmp_path: Path
) -> None:
    """The planar arm's 1 kHz loop against a robot of another joint count, or of another period,
    exits 1 naming both (it took the first for a robot that did not answer, and ran the second)."""
    program = _built_loop(["--control-dt", str(CONTROL_DT)], tmp_path / "planar")
    with _robot_server(["--robot", robot, "--control-dt", str(period)]) as (_, port):
        loop = subprocess.run(
            [str(program), "--port", port, "--duration", "0.5", "--priority", "0"],
            capture_output=True,
            text=True,
            timeout=60,
        )
    assert loop.returncode == 1 and words.format(port=port) in loop.stderr, loop.stderr


def test_the_robot_answers_a_start_of_another_joint_count_with_less_than_it_got() -> None:
    """A "start" for 6 joints gets this 3-joint robot's 16-byte header; a 4-byte packet with the
    command's magic, or a torque of another size, gets nothing (no amplifier on an open port)."""
    import socket
    import struct

    from afsmc.export.robot_server import COMMAND_MAGIC, START, STATE_MAGIC, TORQUE

    with (
        _robot_server(["--control-dt", str(CONTROL_DT)]) as (_, port),
        socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as udp,
    ):
        udp.settimeout(0.5)
        udp.connect(("127.0.0.1", int(port)))
        for packet in (
            struct.pack("=I", COMMAND_MAGIC),
            struct.pack("=IIQ6d", COMMAND_MAGIC, TORQUE, 0, *[0.0] * 6),
        ):
            udp.send(packet)
            with pytest.raises(TimeoutError):
                udp.recv(64)
        start = struct.pack("=IIQ6d", COMMAND_MAGIC, START, 0, *[0.0] * 6)
        udp.send(start)
        answer = udp.recv(64)
    assert len(answer) == 16 < len(start) and struct.unpack("=IIQ", answer) == (STATE_MAGIC, 3, 0)


@pytest.mark.parametrize(
    ("option", "value"), [("--port", "70000"), ("--sessions", "-1"), ("--priority", "100")]
)
def test_serve_robot_refuses_bad_options(option: str, value: str, capsys: pytest.CaptureFixture[str]) -> None:
    """A port, session count or priority out of range is one line naming it, exit 2, before anything runs."""
    assert main(["serve-robot", option, value]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and option in err and value in err


def test_serve_robot_names_the_host_or_the_port_it_cannot_listen_on(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A host that is no address of this machine, or a port another server holds, is one line naming
    the option and the value, exit 2 (it was the system's message alone: "Address already in use")."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        port = str(taken.getsockname()[1])
        for option, value, why in (
            ("--host", "999.1.1.1", "an IPv4 address"),
            ("--port", port, "a UDP port free"),
        ):
            assert (
                returned_within(60.0, partial(main, ["serve-robot", option, value, "--sessions", "1"])) == 2
            )
            err = capsys.readouterr().err
            assert (
                err.count("\n") == 1
                and err.startswith(f"afsmc: error: {option} must be {why}")
                and value in err
            )
