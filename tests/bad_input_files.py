"""Files for tests/test_bad_inputs.py: broken URDFs, campaign and preset files, earlier results.

:func:`make_inputs` writes them all into one folder; the tests check that no command
changes any of them.
"""

from __future__ import annotations

import dataclasses
import hashlib
from pathlib import Path

from afsmc.experiments.campaign.storage import ResultStore
from afsmc.model.robot import bundled_urdf

ARM = bundled_urdf().read_text(encoding="utf-8")
LINK2_INERTIA = 'ixx="0.06" ixy="0" ixz="0" iyy="0.83" iyz="0" izz="0.83"'
LOOP = (
    '<joint name="loopj" type="revolute"><parent link="link3"/><child link="link1"/>'
    '<axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>'
)
XACRO_ROOT = '<robot name="planar_3dof" xmlns:xacro="http://www.ros.org/wiki/xacro">'

#: Broken copies of the bundled arm, by file stem: (text replaced, replacement).
URDFS = {
    "axis0": ('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>'),
    "axisnan": ('<axis xyz="0 0 1"/>', '<axis xyz="1 nan 0"/>'),
    "xacro": ('<mass value="20"/>', '<mass value="${m}"/>'),
    "xacro_element": ('<robot name="planar_3dof">', XACRO_ROOT + '<xacro:property name="m" value="1"/>'),
    "lastzero": ('<mass value="10"/>', '<mass value="0"/>'),
    "negmass": ('<mass value="15"/>', '<mass value="-15"/>'),
    "nanmass": ('<mass value="15"/>', '<mass value="nan"/>'),
    "neginertia": ('iyy="0.83"', 'iyy="-0.83"'),
    "indefinite": ('ixx="0.06" ixy="0"', 'ixx="0.06" ixy="5"'),
    "triangle": (LINK2_INERTIA, 'ixx="2" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"'),
    "textinertia": ('iyy="0.83"', 'iyy="big"'),
    "loop": ("</robot>", LOOP),
    "nochild": ('<child link="link3"/>', '<child link="link9"/>'),
    "notxml": ("</robot>", ""),
}

CAMPAIGN = """\
[campaign]
name = "bad"
controllers = ["smc"]
samples = 2
seed = 1

[scenario]
base = "tracking"
duration = 0.05

[simulation]
robot = "planar_3dof"
dt = 1e-4

[uncertain.payload]
distribution = "uniform"
low = 0.0
high = 1.0
"""
#: Broken campaign files, by stem: (text replaced, replacement); an empty pattern appends.
CAMPAIGNS = {
    "seedneg": ("seed = 1", "seed = -1"),
    "huge": ("samples = 2", "samples = 1000000000000"),
    "zero": ("samples = 2", "samples = 0"),
    "longrun": ("duration = 0.05", "duration = 1e9"),
    "bigdt": ("dt = 1e-4", "dt = 1.0"),
    "nandt": ("dt = 1e-4", "dt = nan"),
    "badcdt": ("dt = 1e-4", "dt = 1e-4\ncontrol_dt = 1.5e-4"),
    "unknownkey": ("seed = 1", "seed = 1\nsamplez = 3"),
    "pid": ('controllers = ["smc"]', 'controllers = ["pid"]'),
    "lowhigh": ("high = 1.0", "high = -1.0"),
    "norobot": ('robot = "planar_3dof"', 'robot = "nope.urdf"'),
    "syntax": ("seed = 1", "seed = = 1"),
    "campaign_kf": ("duration = 0.05", "duration = 0.05\nk_f = 100.0"),
    "seedhuge": ("seed = 1", "seed = 9223372036854775807"),
}
TUNING = '\n[tuning]\ncontroller = "afsmc"\ntrials = 2\n'
#: Campaign files with a [tuning] table, by stem: the table's extra lines.
TUNINGS = {
    "tuning": "",
    "tuning_kf": "[tuning.space.k_f]\nlow = 1.0\nhigh = 2.0\n",
    "tuning_seed": "seed = -1\n",
}
PRESET = '[preset]\ncontroller = "smc"\n\n[scenario]\nbase = "tracking"\nduration = 0.05\n'
PRESETS = {
    "preset_key": ("duration = 0.05", "duration = 0.05\nspeed = 3"),
    "preset_pid": ('controller = "smc"', 'controller = "pid"'),
    "preset_kp": ("duration = 0.05", "duration = 0.05\nkp = -1.0"),
    "preset_syntax": ("[scenario]", "[scenario"),
    "preset_kf": ("duration = 0.05", "duration = 0.05\nk_f = 100.0"),
    "preset_headless": ('\n\n[scenario]\nbase = "tracking"\nduration = 0.05\n', "\n"),
}
BOARD = """\
[leaderboard]
controllers = ["smc"]
robots = ["planar_3dof"]
perturbations = ["mass_scale"]
points = 2
trials = 0

[scenario]
duration = 0.05
"""
#: Broken leaderboard files, by stem: (text replaced, replacement).
BOARDS = {
    "board_short": ("duration = 0.05", "duration = 0.0005"),
    "board_points": ("points = 2", "points = 1000000000"),
    "board_long": ("duration = 0.05", "duration = 1e9"),
    "board_kf": ("duration = 0.05", "duration = 0.05\nk_f = 100.0"),
    "board_nan": ("trials = 0", "trials = 0\n\n[ranges.mass_scale]\nlow = nan"),
}


def _variant(base: str, old: str, new: str) -> str:
    assert old in base, old
    return base.replace(old, new, 1)


def make_inputs(folder: Path) -> Path:
    """Write every input of the table (and earlier results a command must not touch) into ``folder``."""
    for name, (old, new) in URDFS.items():
        (folder / f"{name}.urdf").write_text(_variant(ARM, old, new), encoding="utf-8")
    (folder / "latin1.urdf").write_bytes(ARM.replace("Three-link", "Three-link caf\xe9").encode("latin-1"))
    (folder / "notrobot.urdf").write_text("<model/>", encoding="utf-8")
    (folder / "campaign.toml").write_text(CAMPAIGN, encoding="utf-8")
    for name, (old, new) in CAMPAIGNS.items():
        (folder / f"{name}.toml").write_text(_variant(CAMPAIGN, old, new), encoding="utf-8")
    (folder / "notuning.toml").write_text(CAMPAIGN, encoding="utf-8")
    (folder / "latin1.toml").write_bytes((CAMPAIGN + "# caf\xe9\n").encode("latin-1"))
    (folder / "preset.toml").write_text(PRESET, encoding="utf-8")
    for name, (old, new) in PRESETS.items():
        (folder / f"{name}.toml").write_text(_variant(PRESET, old, new), encoding="utf-8")
    (folder / "preset_latin1.toml").write_bytes((PRESET + "# caf\xe9\n").encode("latin-1"))
    for name, extra in TUNINGS.items():
        (folder / f"{name}.toml").write_text(CAMPAIGN + TUNING + extra, encoding="utf-8")
    (folder / "board.toml").write_text(BOARD, encoding="utf-8")
    for name, (old_text, new_text) in BOARDS.items():
        (folder / f"{name}.toml").write_text(_variant(BOARD, old_text, new_text), encoding="utf-8")
    (folder / "afile").write_text("a file where a folder is expected\n", encoding="utf-8")
    old = folder / "old"  # earlier results of `run --out old`, one output name taken by a folder
    old.mkdir()
    (old / "planar_3dof_tracking_afsmc.npz").write_bytes(b"earlier result")
    (old / "planar_3dof_tracking_afsmc.json").write_text('{"earlier": true}\n', encoding="utf-8")
    (old / "planar_3dof_tracking_afsmc.png").mkdir()
    (old / "plant.urdf").write_text("<robot/>\n", encoding="utf-8")
    (folder / "plantdir" / "plant.urdf").mkdir(parents=True)
    (folder / "emptydir").mkdir()
    (folder / "reportdir" / "report.md").mkdir(parents=True)
    _campaign_store(folder)
    _truncated_stores(folder)
    _result(folder / "result.npz")
    return folder


def _campaign_store(folder: Path) -> None:
    """``sweep.csv``: a started campaign of ``campaign.toml`` (no rows), and ``junk.csv`` with binary junk."""
    from afsmc.experiments.campaign import load_config
    from afsmc.experiments.campaign.sweep import plan_campaign, prepare_store

    plan = plan_campaign(load_config(folder / "campaign.toml"))
    prepare_store(plan, folder / "sweep.csv", resume=False)
    prepare_store(plan, folder / "junk.csv", resume=False)
    with (folder / "junk.csv").open("ab") as f:
        f.write(b"\x00\xff\xfe junk")


def _truncated(store: ResultStore) -> None:
    """One row appended to ``store``, then its Parquet part cut in half (a damaged disk or copy)."""
    store.append([{"run": 0, "status": "ok"}])
    part = next(store.path.glob("part-*.parquet"))
    part.write_bytes(part.read_bytes()[: part.stat().st_size // 2])


def _truncated_stores(folder: Path) -> None:
    """``trunc.parquet`` (a sweep of ``campaign.toml``) and ``trunc_board`` (a leaderboard of
    ``board.toml``), each with a truncated Parquet part."""
    from afsmc.experiments.campaign import load_config
    from afsmc.experiments.campaign.sweep import open_results, plan_campaign, prepare_store
    from afsmc.experiments.leaderboard import load_config as load_board
    from afsmc.experiments.leaderboard.board import RESULTS, board_meta, plan_leaderboard

    _truncated(
        prepare_store(plan_campaign(load_config(folder / "campaign.toml")), folder / "trunc.parquet", False)
    )
    board = dataclasses.replace(load_board(folder / "board.toml"), folder=str(folder / "trunc_board"))
    plan = plan_leaderboard(board)
    _truncated(open_results(folder / "trunc_board" / RESULTS, board_meta(plan, {}), False))


def _result(path: Path) -> None:
    """A real result of a 2 ms run of the bundled arm, for ``animate``."""
    from afsmc.experiments.runner import run_scenario

    run_scenario("tracking", "afsmc", duration=0.002).save(path)


def snapshot(folder: Path) -> dict[str, str]:
    """Every path under ``folder`` with the SHA-256 of its content (``dir`` for a folder)."""
    return {
        str(p.relative_to(folder)): "dir" if p.is_dir() else hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*"))
    }
