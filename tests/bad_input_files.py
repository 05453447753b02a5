"""Files for tests/test_bad_inputs.py: broken URDFs, campaign and preset files, earlier results.

:func:`make_inputs` writes them all into one folder; the tests check that no command
changes any of them.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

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
}
PRESET = '[preset]\ncontroller = "smc"\n\n[scenario]\nbase = "tracking"\nduration = 0.05\n'
PRESETS = {
    "preset_key": ("duration = 0.05", "duration = 0.05\nspeed = 3"),
    "preset_pid": ('controller = "smc"', 'controller = "pid"'),
    "preset_kp": ("duration = 0.05", "duration = 0.05\nkp = -1.0"),
    "preset_syntax": ("[scenario]", "[scenario"),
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
    (folder / "afile").write_text("a file where a folder is expected\n", encoding="utf-8")
    old = folder / "old"  # earlier results of `run --out old`, one output name taken by a folder
    old.mkdir()
    (old / "planar_3dof_tracking_afsmc.npz").write_bytes(b"earlier result")
    (old / "planar_3dof_tracking_afsmc.json").write_text('{"earlier": true}\n', encoding="utf-8")
    (old / "planar_3dof_tracking_afsmc.png").mkdir()
    (old / "plant.urdf").write_text("<robot/>\n", encoding="utf-8")
    (folder / "plantdir" / "plant.urdf").mkdir(parents=True)
    (folder / "emptydir").mkdir()
    _campaign_store(folder)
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


def snapshot(folder: Path) -> dict[str, str]:
    """Every path under ``folder`` with the SHA-256 of its content (``dir`` for a folder)."""
    return {
        str(p.relative_to(folder)): "dir" if p.is_dir() else hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*"))
    }
