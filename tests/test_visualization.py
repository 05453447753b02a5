"""The Meshcat viewer without a browser: frames, camera, robot records, the server, the HTML file."""

from __future__ import annotations

import os
import re
import socket
import sys
from pathlib import Path

import numpy as np
import pytest

from afsmc import InvalidParameterError, SimulationResult, run_scenario
from afsmc.core.exceptions import ViewerError
from afsmc.model.provenance import INFO_KEY, robot_from_record, robot_record, with_visuals
from afsmc.model.registry import load_robot
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import ARRAYS
from afsmc.visualization import ArmScene, MeshcatServer, frame_samples, result_robot, static_html

#: meshcat's server module imports a deprecated pyzmq name when the viewer is imported.
pytestmark = pytest.mark.filterwarnings("ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning")


@pytest.fixture(scope="module")
def short_run() -> SimulationResult:
    return run_scenario("tracking", "afsmc", dt=1e-3, duration=0.5)


def pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"


def test_real_time_frames_sample_the_run_every_frame_period() -> None:
    """At speed 1, frame k shows the sample at k/30 s; at speed 0.5 there are twice the frames."""
    t = np.arange(2001) * 1e-3
    frames = frame_samples(t, fps=30.0, speed=1.0)
    assert frames.size == 61
    np.testing.assert_allclose(t[frames], np.arange(61) / 30.0, atol=5e-4)
    assert frame_samples(t, fps=30.0, speed=0.5).size == 121


def test_playback_speed_must_be_positive() -> None:
    """A zero speed is refused with the field named in the message."""
    with pytest.raises(InvalidParameterError, match="speed must be a positive number"):
        frame_samples(np.arange(10) * 0.1, speed=0.0)


def test_playback_is_limited_to_max_frames() -> None:
    """A 4 s run fits MAX_FRAMES frames at the slowest speed the message names, not below it."""
    from afsmc.visualization import MAX_FRAMES

    t = np.arange(4001) * 1e-3
    with pytest.raises(InvalidParameterError, match=r"speed must be at least 0\.00667 .*; got 1e-07"):
        frame_samples(t, speed=1e-7)
    assert frame_samples(t, speed=4.0 * 30 / (MAX_FRAMES - 1)).size == MAX_FRAMES


@pytest.mark.parametrize(
    ("field", "row", "message"),
    [("q", 3, "q must be finite"), ("q_d", 0, "q_d must be finite"), ("t", 7, "t must be finite")],
)
def test_a_result_with_a_non_finite_sample_cannot_be_shown(
    arm: RobotModel, short_run: SimulationResult, field: str, row: int, message: str
) -> None:
    """A NaN in t, q or q_d is refused with the field, the value and the sample named."""
    from afsmc.visualization import check_result

    bad = SimulationResult(**{k: np.array(getattr(short_run, k)) for k in ARRAYS})
    getattr(bad, field)[row] = np.nan
    expected = rf"^{message} at every sample \(sample {row} is not\); got nan$"
    with pytest.raises(InvalidParameterError, match=expected):
        check_result(arm, bad)


def test_a_failed_export_leaves_the_existing_file_alone(
    arm: RobotModel, short_run: SimulationResult, tmp_path: Path
) -> None:
    """write_html on a result that cannot be shown raises and leaves the old page and no temporary file."""
    from afsmc.visualization import write_html

    page = tmp_path / "run.html"
    page.write_text("old page")
    bad = SimulationResult(**{k: np.array(getattr(short_run, k)) for k in ARRAYS})
    bad.q[5] = np.inf
    with pytest.raises(InvalidParameterError):
        write_html(bad, page, robot=arm)
    assert page.read_text() == "old page" and [p.name for p in tmp_path.iterdir()] == ["run.html"]


def test_results_record_the_robot_they_were_computed_with(
    short_run: SimulationResult, tmp_path: Path
) -> None:
    """A saved result names the bundled arm portably and rebuilds it with its visual geometry."""
    record = SimulationResult.load(short_run.save(tmp_path / "run.npz")).info[INFO_KEY]
    assert record["spec"] == "planar_3dof" and record["joints"] == ["joint1", "joint2", "joint3"]
    robot = robot_from_record(record)
    assert robot.nq == 3 and robot.visual_model is not None and robot.visual_model.ngeoms == 5


def test_a_reduced_robot_is_rebuilt_with_reduced_visuals() -> None:
    """Panda (7 arm joints, fingers locked) loaded without visuals gets reduced visual geometry."""
    panda = load_robot("panda")
    record = robot_record(panda)
    assert record is not None and record["locked"] is not None and len(record["joints"]) == 7
    shown = with_visuals(panda)
    assert shown.nq == 7 and shown.visual_model is not None and shown.visual_model.ngeoms > 7


def test_a_result_without_a_robot_record_names_the_fix(short_run: SimulationResult) -> None:
    """Replaying a result that does not record its robot says to pass one."""
    bare = SimulationResult(
        **{k: getattr(short_run, k) for k in ("t", "q", "dq", "q_d", "dq_d", "e", "s", "tau", "gain", "u_r")}
    )
    with pytest.raises(ViewerError, match="pass the robot"):
        result_robot(bare)


def test_server_is_stopped_by_its_pid() -> None:
    """A server serves on 127.0.0.1 and its process is gone after stop()."""
    with MeshcatServer() as server:
        assert server.web_url.startswith("http://127.0.0.1:") and pid_alive(server.pid)
    assert not server.running and not pid_alive(server.pid)


def test_server_exits_when_the_process_that_started_it_is_killed() -> None:
    """A server outlives no SIGKILLed parent: it notices and exits, freeing its ports."""
    import signal
    import subprocess
    import time

    code = "from afsmc.visualization import MeshcatServer as M; s = M(); print(s.pid, flush=True); input()"
    parent = subprocess.Popen(
        [sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    assert parent.stdout is not None
    server = int(parent.stdout.readline())
    assert pid_alive(server)
    os.kill(parent.pid, signal.SIGKILL)
    parent.wait()
    deadline = time.monotonic() + 5.0
    while pid_alive(server) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not pid_alive(server)


def listening_addresses(pid: int) -> set[str]:
    """Local IP addresses of the TCP sockets a process listens on (from /proc)."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        target = os.readlink(fd)
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    addresses = set()
    for table, width in (("tcp", 8), ("tcp6", 32)):
        for line in Path(f"/proc/net/{table}").read_text().splitlines()[1:]:
            fields = line.split()
            if fields[3] == "0A" and fields[9] in inodes:  # 0A: LISTEN
                raw = bytes.fromhex(fields[1].split(":")[0][:width])
                words = [raw[i : i + 4][::-1] for i in range(0, len(raw), 4)]
                addresses.add(
                    socket.inet_ntop(socket.AF_INET if width == 8 else socket.AF_INET6, b"".join(words))
                )
    return addresses


def test_server_listens_on_loopback_only() -> None:
    """The ZeroMQ and web sockets of a server are bound to 127.0.0.1, not to every interface."""
    with MeshcatServer() as server:
        assert listening_addresses(server.pid) == {"127.0.0.1"}


def test_server_on_a_port_in_use_is_a_viewer_error(busy_port: int) -> None:
    """Binding the ZeroMQ socket on a busy port fails with one line, and no process is left."""
    with pytest.raises(ViewerError, match="could not start") as exc:
        MeshcatServer(f"tcp://127.0.0.1:{busy_port}")
    assert "\n" not in str(exc.value)


def test_missing_meshcat_gives_the_install_hint(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without meshcat, starting a server raises ImportError with the pip command."""
    monkeypatch.setitem(sys.modules, "meshcat", None)
    with pytest.raises(ImportError, match="pip install meshcat"):
        MeshcatServer()


def test_static_html_is_self_contained(short_run: SimulationResult) -> None:
    """The exported page inlines the viewer's JavaScript and loads nothing from the network."""
    html = static_html(short_run)
    assert "MeshCat.Viewer" in html and len(html) > 500_000
    assert not re.search(r"<script[^>]*\ssrc=", html)
    assert not re.search(r"""(src|href)=["']https?://""", html)


def test_scene_with_meshes_loads_for_ur5_and_panda() -> None:
    """UR5 and panda scenes (mesh files) load into a server and export with their meshes inlined."""
    sizes = {}
    for name in ("ur5", "panda"):
        robot = load_robot(name, visuals=True)
        with MeshcatServer() as server:
            viewer = server.visualizer()
            scene = ArmScene(robot, viewer)
            scene.display(robot.home, robot.home)
            sizes[name] = len(viewer.static_html())
    assert all(size > 1_500_000 for size in sizes.values()), sizes


def test_live_playback_runs_at_the_requested_speed(arm: RobotModel, short_run: SimulationResult) -> None:
    """Playing 0.5 s of simulated time at speed 2 shows 8 frames at 30 fps, in about 0.27 s."""
    import time

    from afsmc.visualization import LiveViewer

    with LiveViewer(arm) as live:
        start = time.monotonic()
        shown = live.play(short_run, speed=2.0)
        elapsed = time.monotonic() - start
    assert shown == 8
    assert 0.2 < elapsed < 2.0


def test_recorded_animation_has_one_key_per_frame(arm: RobotModel, short_run: SimulationResult) -> None:
    """The recorded animation moves every arm and ghost part once per frame, at the frame's pose."""
    from afsmc.visualization import build_scene, record_animation

    with MeshcatServer() as server:
        scene = build_scene(server.visualizer(), short_run, arm)
        animation = record_animation(scene, short_run, speed=0.5)
    frames = frame_samples(short_run.t, speed=0.5)
    clips = {clip_path.lower(): clip for clip_path, clip in animation.clips.items()}
    link3 = clips["/meshcat/afsmc/robot/visuals/link3_0"].tracks["position"]
    arm_clips = [name for name in clips if name.startswith("/meshcat/afsmc/")]
    assert len(arm_clips) == 10 and len(link3.frames) == frames.size == 31
    expected = arm.frame_position(short_run.q[frames[-1]], "link3")
    tool = arm.frame_position(short_run.q[frames[-1]], "tool")
    np.testing.assert_allclose(link3.values[-1], (expected + tool) / 2.0, atol=1e-9)


def test_the_payload_of_a_grasp_waits_is_carried_and_stays_put(arm: RobotModel) -> None:
    """The cube sits at the pick pose before the pick, moves with the tool, and stays where it was placed."""
    from afsmc import get_scenario
    from afsmc.model.grasp import Grasp
    from afsmc.visualization import build_scene, record_animation

    scenario = get_scenario("pick-place-grasp").with_changes(grasp=Grasp(pick=0.2, place=0.6))
    result = run_scenario(scenario, "afsmc", dt=1e-3, duration=1.0)
    with MeshcatServer() as server:
        scene = build_scene(server.visualizer(), result, arm)
        animation = record_animation(scene, result)
    clips = {clip_path.lower(): clip for clip_path, clip in animation.clips.items()}
    cube = np.array(clips["/meshcat/afsmc/payload"].tracks["position"].values)
    frames = frame_samples(result.t)
    tool = np.array([arm.frame_position(result.q[i], "tool") for i in frames])
    t = result.t[frames]
    carried = (t >= 0.2) & (t < 0.6)
    np.testing.assert_allclose(cube[carried], tool[carried], atol=1e-12)
    pick, place = (arm.frame_position(result.q[np.searchsorted(result.t, x)], "tool") for x in (0.2, 0.6))
    np.testing.assert_allclose(cube[t < 0.2], np.broadcast_to(pick, cube[t < 0.2].shape), atol=1e-12)
    np.testing.assert_allclose(cube[t >= 0.6], np.broadcast_to(place, cube[t >= 0.6].shape), atol=1e-12)
    assert not np.allclose(tool[t >= 0.6], place, atol=1e-4)  # the tool moves on without it
