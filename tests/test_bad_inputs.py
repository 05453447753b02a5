"""Bad inputs across every command: exit code 2, one stderr line naming the field and the value, no
traceback, and nothing on disk created, changed or removed (issue 15)."""

from __future__ import annotations

import shlex
from collections.abc import Iterator
from pathlib import Path

import pytest
from bad_input_files import make_inputs, snapshot

from afsmc.cli import main

# (argv with {fx} for the inputs folder, words the one error line must contain: field and value)
RUN = [
    ("run --duration 1e308", "duration", "1e+308"),
    ("run --duration 1e6 --dt 1e-9", "duration", "1000000.0"),
    ("run --duration 1e-9", "duration", "1e-09"),
    ("run --dt 0.5 --duration 0.3", "duration", "0.3"),
    ("run --duration nan", "duration", "nan"),
    ("run --duration -1", "duration", "-1.0"),
    ("run --duration inf", "duration", "inf"),
    ("run --dt 0", "dt", "0.0"),
    ("run --dt nan", "dt", "nan"),
    ("run --dt -1e-4", "dt", "-0.0001"),
    ("run --dt inf", "dt", "inf"),
    ("run --dt 1e308", "dt = 1e+308", "4.0"),
    ("run --control-dt 1.5e-4", "--control-dt", "0.00015"),
    ("run --control-dt nan", "--control-dt", "nan"),
    ("run --control-dt 0", "--control-dt", "0.0"),
    ("run --control-dt 1e308", "--control-dt", "1e+308"),
    ("run --control-dt -1e-3", "--control-dt", "-0.001"),
    ("run --payload -1", "payload", "-1.0"),
    ("run --payload nan", "payload", "nan"),
    ("run --payload inf", "payload", "inf"),
    ("run --mass-scale 0", "--mass-scale", "0.0"),
    ("run --mass-scale nan", "--mass-scale", "nan"),
    ("run --mass-scale -2", "--mass-scale", "-2.0"),
    ("run --mass-scale 1e308", "--mass-scale", "1e+308"),
    ("run --payload-frame nope", "--payload-frame", "nope"),
    ("run --payload 1 --payload-frame nope", "payload link", "nope"),
    ("run --kp nan", "kp", "nan"),
    ("run --kp 1,2", "--kp must be a scalar or 3 values", "(1.0, 2.0)"),
    ("run --kp abc", "--kp", "abc"),
    ("run --kp -5", "kp", "-5.0"),
    ("run --ki inf", "ki", "inf"),
    ("run --kd 0", "kd", "0.0"),
    ("run --k-f nan", "--k-f", "nan"),
    ("run --kf-range 6500", "--kf-range", "6500"),
    ("run --kf-range 6500,x", "--kf-range", "6500,x"),
    ("run --kf-range 7500,6500", "--kf-range", "(7500.0, 6500.0)"),
    ("run --controller smc --k-r 1,2,3,4", "--k-r", "(1.0, 2.0, 3.0, 4.0)"),
    ("run --noise-q -1", "--noise-q", "-1.0"),
    ("run --noise-q nan", "--noise-q", "nan"),
    ("run --noise-dq inf", "--noise-dq", "inf"),
    ("run --quantization -1", "quantization", "-1.0"),
    ("run --velocity difference --velocity-filter-time nan", "--velocity-filter-time", "nan"),
    ("run --observer-bandwidth 50", "--observer-bandwidth", "50.0"),
    ("run --velocity observer --observer-bandwidth -5", "--observer-bandwidth", "-5.0"),
    ("run --velocity telepathy", "--velocity", "telepathy"),
    ("run --delay -1", "delay", "-1"),
    ("run --delay 1.5", "--delay", "1.5"),
    ("run --velocity-filter-time 0.01", "--velocity-filter-time", "0.01"),
    ("run --seed 3", "--seed", "3"),
    ("run --noise-q 0.01 --seed -1", "seed", "-1"),
    ("run --velocity difference --noise-dq 0.1", "--noise-dq", "0.1"),
    ("run --integrator native", "integrator", "native"),
    ("run --integrator leapfrog", "--integrator", "leapfrog"),
    ("run --plant bullet", "--plant", "bullet"),
    ("run --scenario bogus", "--scenario", "bogus"),
    ("run --controller pid", "--controller", "pid"),
    ("run --joints joint1,joint1", "joints", "'joint1', 'joint1'"),
    ("run --joints ''", "joints", "''"),
    ("run --joints nope", "joint", "nope"),
    ("run --joints joint1,", "joints", "'joint1', ''"),
    ("run --out ''", "--out", "''"),
    ("run --out {fx}/afile/sub", "--out", "afile"),
    ("run --out {fx}/old --duration 0.05", "--out", "planar_3dof_tracking_afsmc.png"),
    ("run --out {fx}/plantdir --payload 1 --duration 0.05", "--out", "plant.urdf"),
    ("run --out {fx}/old --payload 1 --control-dt 1.5e-4", "--control-dt", "0.00015"),
]
ROBOTS = [
    ("run --robot missing.urdf", "missing.urdf", "no such file"),
    ("run --robot nope", "robot", "nope"),
    ("run --robot ur55", "robot", "did you mean 'ur5'"),
    ("run --robot ''", "robot", "''"),
    ("run --robot {fx}", "robot", "fx"),
    ("run --robot {fx}/axis0.urdf", "joint1", "0 0 0"),
    ("run --robot {fx}/axisnan.urdf", "joint1", "1 nan 0"),
    ("run --robot {fx}/xacro.urdf", "xacro.urdf", "xacro"),
    ("run --robot {fx}/xacro_element.urdf", "xacro_element.urdf", "xacro"),
    ("run --robot {fx}/lastzero.urdf", "joint3", "moves no mass"),
    ("run --robot {fx}/negmass.urdf", "link2", "-15"),
    ("run --robot {fx}/nanmass.urdf", "link2", "'nan'"),
    ("run --robot {fx}/neginertia.urdf", "link2", "iyy=-0.83"),
    ("run --robot {fx}/indefinite.urdf", "link2", "ixy=5"),
    ("run --robot {fx}/triangle.urdf", "link2", "ixx=2"),
    ("run --robot {fx}/textinertia.urdf", "link2", "'big'"),
    ("run --robot {fx}/loop.urdf", "link1", "loopj"),
    ("run --robot {fx}/nochild.urdf", "joint3", "link9"),
    ("run --robot {fx}/notxml.urdf", "notxml.urdf", "not valid XML"),
    ("run --robot {fx}/latin1.urdf", "latin1.urdf", "not UTF-8"),
    ("run --robot {fx}/notrobot.urdf", "notrobot.urdf", "<model>"),
    ("compare --robot {fx}/negmass.urdf", "link2", "-15"),
    ("validate-plant --robot {fx}/lastzero.urdf", "joint3", "moves no mass"),
]
REPLAY = [
    ("run --preset missing.toml", "--preset", "an existing preset file"),
    ("run --preset {fx}/preset_latin1.toml", "preset_latin1.toml", "not UTF-8"),
    ("run --preset {fx}/preset_key.toml", "preset_key.toml", "speed"),
    ("run --preset {fx}/preset_pid.toml", "preset.controller", "pid"),
    ("run --preset {fx}/preset_kp.toml", "scenario.kp", "-1.0"),
    ("run --preset {fx}/preset_syntax.toml", "preset_syntax.toml", "not valid TOML"),
    ("run --preset {fx}/preset.toml --scenario tracking", "--scenario", "tracking"),
    ("run --preset {fx}/preset.toml --kp nan", "kp", "nan"),
    ("run --preset {fx}/campaign.toml", "campaign.toml", "campaign"),
    ("run --row 3", "--row must be given with --from-sweep", "3"),
    ("run --meshcat --speed 1e-9 --duration 0.1", "--speed must be at least 0.000167", "1e-09"),
    ("design --kp 1,2", "--kp must be a scalar or 3 values", "(1.0, 2.0)"),
    ("run --uncertainty payload=1,0", "--uncertainty payload must be [low, high]", "(1.0, 0.0)"),
    ("reproduce --noise-q -1", "--noise-q must be", "-1.0"),
    ("run --meshcat tcp://127.0.0.1:99999", "argument --meshcat: must be tcp://HOST:PORT", "99999"),
    ("run --speed 2 --duration 0.1", "--speed must be given with --meshcat", "2.0"),
    ("matrix --robots planar_3dof, --duration 0.6", "--robots must be robot names", "planar_3dof,"),
    ("animate {fx}/emptydir", "is not an afsmc result: a folder", "emptydir"),
    ("animate {fx}/result.npz --html {fx}/x.html --hold 5", "--hold must be left out with --html", "5.0"),
    ("animate {fx}/result.npz --meshcat notaurl", "argument --meshcat", "notaurl"),
    ("design --bandwidth -3", "--bandwidth must be a positive number", "-3"),
    ("compare --kf-range 7500,4000 --out {fx}/c", "--kf-range must be [low, high] with low < high", "7500"),
    ("run --payload -1 --out {fx}/r", "--payload must be a non-negative number", "-1"),
    ("design --duration 0.0005", "--duration must be at least 10 steps", "0.0005"),
    ("falsify --kf-range 7500,4000 --out {fx}/f", "--kf-range must be [low, high]", "7500"),
    ("run --bandwidth -3 --duration 0.1", "--bandwidth must be a positive number", "-3"),
    ("falsify --replay 1 --seed 4 --out {fx}/nofalsify", "--seed must be left out with falsify", "4"),
    ("falsify --replay 1 --out {fx}/nofalsify", "--out must be the folder of an earlier search", "nofalsify"),
    (
        "falsify --replay 1 --out {fx}/nofalsify --robot panda",
        "--robot must be left out with --replay",
        "panda",
    ),
    ("falsify --replay 1 --out {fx}/nofalsify --runs 3", "--runs must be left out with --replay", "3"),
    (
        "leaderboard --out {fx}/lb --replay 1 --scheduler tcp://1.2.3.4:1",
        "--scheduler must be left out",
        "1.2.3.4",
    ),
    ("falsify --replay 1 --out {fx}/old", "old/results.parquet", "no such file"),
    ("sweep {fx}/old", "old: a folder", "not a TOML file"),
    ("run --preset {fx}/old", "--preset must be an existing preset file", "old'"),
    ("robots --joints ''", "--joints must be given with a robot", "''"),
    ("robots ur5 --joints elbow_joint,elbow_joint", "--joints must be joint names without repeats", "elbow"),
    ("run --from-sweep {fx}/sweep.csv", "--from-sweep must be given with --row N", "sweep.csv"),
    ("export --prefix 9bad --out {fx}/exp", "--prefix must be a lower-case C identifier", "9bad"),
    ("run --from-sweep {fx}/sweep.csv --row 99", "--row", "99"),
    ("run --from-sweep {fx}/sweep.csv --row 0 --payload 1", "--payload", "1.0"),
    ("run --from-sweep {fx}/sweep.csv --row 0 --kp 500", "--kp", "500"),
    ("run --from-sweep {fx}/missing.csv --row 0", "missing.csv", "no such file"),
    ("run --from-sweep {fx}/junk.csv --row 0", "junk.csv", "line 2"),
]
COMPARE = [
    ("compare --json ''", "--json", "''"),
    ("compare --json {fx}/emptydir", "--json", "emptydir"),
    ("compare --json {fx}/afile/c.json", "--json", "afile"),
    ("compare --json {fx}/plantdir/c.json --payload 1", "--json", "plant.urdf"),
    ("compare --json {fx}/old/c.json --payload 1 --control-dt 1.5e-4", "--control-dt", "0.00015"),
    ("compare --kp nan", "kp", "nan"),
    ("compare --dt nan", "dt", "nan"),
    ("compare --duration 1e308", "duration", "1e+308"),
    ("compare --robot nope", "robot", "nope"),
    ("compare --scenario nope", "--scenario", "nope"),
    ("compare --payload 1 --payload-frame nope --json {fx}/old/c.json", "payload link", "nope"),
]
REPRODUCE = [
    ("reproduce --dt nan", "dt", "nan"),
    ("reproduce --dt 0", "dt", "0.0"),
    ("reproduce --dt 1e308", "dt = 1e+308", "4.0"),
    ("reproduce --dt 1e-9", "duration", "4.0"),
    ("reproduce --control-dt 1.5e-4", "--control-dt", "0.00015"),
    ("reproduce --control-dt nan", "--control-dt", "nan"),
    ("reproduce --out ''", "--out", "''"),
    ("reproduce --out {fx}/afile", "--out", "afile"),
]
VALIDATE = [
    ("validate-plant --states 0", "--states", "0"),
    ("validate-plant --states -1", "--states", "-1"),
    ("validate-plant --states 10000000", "--states", "10000000"),
    ("validate-plant --states 1.5", "--states", "1.5"),
    ("validate-plant --seed -1", "--seed", "-1"),
    ("validate-plant --dt nan", "--dt", "nan"),
    ("validate-plant --dt 0", "--dt", "0.0"),
    ("validate-plant --dt 1e308", "--dt must be between 2e-08 and 0.1 s", "1e+308"),
    ("validate-plant --dt 0.5 --skip-closed-loop", "--dt must be between", "0.5"),
    ("validate-plant --duration 1e-9", "--duration", "1e-09"),
    ("validate-plant --duration 1e308", "--duration", "1e+308"),
    ("validate-plant --duration nan", "--duration", "nan"),
    ("validate-plant --robot nope", "robot", "nope"),
]
CAMPAIGNS = [
    ("sweep {fx}/missing.toml", "missing.toml", "no such file"),
    ("sweep {fx}/latin1.toml", "latin1.toml", "not UTF-8"),
    ("sweep {fx}/syntax.toml", "syntax.toml", "not valid TOML"),
    ("sweep {fx}/seedneg.toml", "campaign.seed", "-1"),
    ("sweep {fx}/huge.toml", "campaign.samples", "1000000000000"),
    ("sweep {fx}/zero.toml", "campaign.samples", "0"),
    ("sweep {fx}/longrun.toml --quiet", "scenario.duration", "1000000000.0"),
    ("sweep {fx}/bigdt.toml", "scenario.duration", "dt = 1 s"),
    ("sweep {fx}/nandt.toml", "simulation.dt", "nan"),
    ("sweep {fx}/badcdt.toml", "simulation.control_dt", "0.00015"),
    ("sweep {fx}/unknownkey.toml", "unknownkey.toml", "samplez"),
    ("sweep {fx}/pid.toml", "campaign.controllers", "pid"),
    ("sweep {fx}/lowhigh.toml", "uncertain.payload", "-1.0"),
    ("sweep {fx}/norobot.toml", "simulation.robot", "nope.urdf"),
    ("sweep {fx}/campaign.toml --samples 0", "--samples must be", "0"),
    ("sweep {fx}/campaign.toml --out {fx}/x.csv/", "--out must be a .csv file, or a folder", "x.csv/"),
    ("sweep {fx}/campaign.toml --workers 2 --scheduler tcp://127.0.0.1:1", "--workers must be left out", "2"),
    ("falsify --workers 2 --scheduler tcp://127.0.0.1:1 --out {fx}/f", "--workers must be left out", "2"),
    (
        "sweep {fx}/campaign.toml --out {fx}/s.parquet --plot {fx}/s.jpgx",
        "--plot must be a figure file",
        "s.jpgx",
    ),
    (
        "sweep {fx}/campaign.toml --out {fx}/s.parquet --json {fx}/campaign.toml",
        "--json must be another",
        "campaign",
    ),
    (
        "tune {fx}/tuning.toml --out {fx}/tuning.toml",
        "--out must be another file than the command's input",
        "tuning",
    ),
    (
        "tune {fx}/tuning.toml --out {fx}/campaign.toml",
        "--out must be a new file or an earlier preset",
        "campaign",
    ),
    ("sweep {fx}/campaign.toml --timeout nan", "--timeout", "nan"),
    ("sweep {fx}/campaign.toml --timeout inf", "--timeout", "inf"),
    ("sweep {fx}/campaign.toml --timeout -1", "--timeout", "-1.0"),
    ("sweep {fx}/campaign.toml --workers 0", "--workers", "0"),
    ("sweep {fx}/campaign.toml --batch-size 0", "--batch-size", "0"),
    ("sweep {fx}/campaign.toml --samples -3", "--samples must be", "-3"),
    ("sweep {fx}/campaign.toml --seed -3", "--seed must be", "-3"),
    ("sweep {fx}/campaign.toml --out ''", "--out", "''"),
    ("sweep {fx}/campaign.toml --out {fx}/r.csv --json ''", "--json", "''"),
    ("sweep {fx}/campaign.toml --out {fx}/r.csv --json {fx}/emptydir", "--json", "emptydir"),
    ("sweep {fx}/campaign.toml --out {fx}/r.csv --plot {fx}/emptydir", "--plot", "emptydir"),
    ("sweep {fx}/campaign.toml --out {fx}/sweep.csv", "sweep.csv", "--resume"),
    ("sweep {fx}/campaign.toml --out {fx}/junk.csv --resume", "junk.csv", "line 2"),
    ("sweep {fx}/seedneg.toml --out {fx}/sweep.csv --resume", "campaign.seed", "-1"),
    ("tune {fx}/campaign.toml --trials 0", "--trials", "0"),
    ("tune {fx}/notuning.toml", "tuning", "[tuning]"),
    ("tune {fx}/campaign.toml --timeout nan", "--timeout", "nan"),
    ("tune {fx}/huge.toml", "campaign.samples", "1000000000000"),
]
DESIGN = [
    ("design --dt 0", "dt", "0.0"),
    ("design --dt nan", "dt", "nan"),
    ("design --dt 1e308", "dt = 1e+308", "4.0"),
    ("design --control-dt 1e308", "--control-dt", "1e+308"),
    ("design --duration 1e-9", "duration", "1e-09"),
    ("design --json ''", "--json", "''"),
    ("design --json {fx}/emptydir", "--json", "emptydir"),
    ("design --robot {fx}/triangle.urdf", "link2", "ixx=2"),
]
# Issue 29. An option that does not apply is refused, naming it and why; gains given directly
# meet the limits derived ones meet.
OPTIONS = [
    ("run --controller smc --k-f 1", "--k-f", "fsmc"),
    ("run --controller ctc --k-r 5", "--k-r", "5.0"),
    ("run --controller fsmc --k-r 5", "--k-r", "smc-bl"),
    ("run --controller smc --supervisor-scale paper", "--supervisor-scale", "paper"),
    ("run --controller ctc --kf-range 6500,7500", "--kf-range", "(6500.0, 7500.0)"),
    ("run --preset {fx}/preset_kf.toml", "preset_kf.toml: scenario.k_f", "100.0"),
    ("run --bandwidth 50", "--bandwidth", "paper design"),
    ("compare --bandwidth 50", "--bandwidth", "50.0"),
    ("design --bandwidth 1e9", "--bandwidth", "1000000000.0"),
    ("run --design derived --bandwidth 50 --kp 300", "--bandwidth", "--kp"),
    ("design --seed 3 --noise-q 1e-5", "--seed", "design"),
    ("animate {fx}/result.npz --joints joint1", "--joints", "--robot"),
    ("animate {fx}/result.npz --package-dir {fx}", "--package-dir", "--robot"),
    ("design --design derived --kp 1e6", "kp", "at most 1800"),
    ("run --design derived --kp 1e6", "kp", "1000000.0"),
    ("design --ki 1e12", "ki", "1000000000000.0"),
    ("run --kd 1e-9", "kd", "1e-09"),
    ("run --controller smc --k-r 1e9", "k_r", "torque budget"),
    ("sweep {fx}/campaign_kf.toml", "scenario.k_f", "100.0"),
    ("tune {fx}/tuning_kf.toml", "tuning.space.k_f", "afsmc"),
    ("leaderboard {fx}/board_kf.toml", "scenario.k_f", "100.0"),
]
# Numbers whose squares, products or quotients the code cannot take: refused with the option.
OVERFLOW = [
    ("run --quantization 1e308", "quantization", "1e+308"),
    ("run --noise-q 1e308", "--noise-q", "1e+308"),
    ("run --noise-dq 1e308", "--noise-dq", "1e+308"),
    ("compare --noise-q 1e308", "--noise-q", "1e+308"),
    ("design --quantization 1e308", "quantization", "1e+308"),
    ("reproduce --quantization 1e308", "quantization", "1e+308"),
    ("run --quantization 5e-324", "quantization", "5e-324"),
    ("run --kp 1e308", "kp", "1e+308"),
    ("run --kd 1e308", "kd", "1e+308"),
    ("run --design derived --kd 1e154", "kd", "1e+154"),
    ("run --controller fsmc --k-f 1e308", "--k-f", "1e+308"),
    ("run --velocity difference --velocity-filter-time 1e99", "velocity_filter_time", "1e+99"),
    ("run --velocity observer --observer-bandwidth 5e-324", "observer_bandwidth", "5e-324"),
    ("run --payload 1e20", "payload", "1e+20"),
    ("run --mass-scale 1e-300", "--mass-scale", "1e-300"),
]
# The uncertainty set, the certificate's tolerance and the control period, found by a review of
# design, run, compare and falsify: each was a traceback, a kill for memory, or accepted.
CERTIFIED = [
    ("design --duration 0.5 --uncertainty payload=0,1e20", "uncertainty.payload", "1e+20"),
    ("compare --duration 0.5 --uncertainty payload=0,1e300", "uncertainty.payload", "1e+300"),
    ("design --duration 0.5 --uncertainty disturbance_shift=0,1e6", "disturbance_shift", "1000000.0"),
    ("run --duration 0.5 --uncertainty disturbance_shift=5,10", "disturbance_shift", "10.0"),
    ("design --duration 0.5 --uncertainty actuator_lag=1e300", "actuator_lag", "1e+300"),
    ("design --duration 0.5 --uncertainty noise_q=1e300", "--uncertainty noise_q", "1e+300"),
    ("run --duration 0.5 --control-dt 1", "control_dt = 1 s", "0.5"),
    ("design --duration 0.5 --control-dt 0.1", "control_dt = 0.1 s", "0.5"),
    ("falsify --duration 0.5 --control-dt 1 --out {fx}/f", "control_dt = 1 s", "0.5"),
    ("design --duration 0.5 --kf-range -100,5000", "--kf-range", "-100.0"),
    ("design --duration 0.5 --tolerance 1e300", "--tolerance", "1e+300"),
    ("falsify --duration 0.5 --runs 10000000 --out {fx}/f", "--runs", "10000000"),
    ("run --out {fx}/old --no-plot --duration 0.5 --kf-range 30000,40000", "kf_range", "30000.0"),
]
# Found by a review of the other commands: a traceback (a seed Optuna cannot take), defaults run
# from a preset without its scenario, repeated rows, an option export ignored, a NaN range run.
OTHERS = [
    ("tune {fx}/seedhuge.toml", "campaign.seed", "9223372036854775807"),
    ("tune {fx}/tuning_seed.toml", "tuning.seed", "-1"),
    ("run --preset {fx}/preset_headless.toml", "scenario", "[scenario]"),
    ("matrix --robots planar_3dof,planar_3dof --duration 0.6", "--robots", "planar_3dof,planar_3dof"),
    ("matrix --controllers afsmc,AFSMC --duration 0.6", "--controllers", "afsmc,afsmc"),
    ("export --out {fx}/exported --grasp 2", "--grasp", "2.0"),
    ("leaderboard {fx}/board_nan.toml", "ranges.mass_scale", "nan"),
    ("reproduce --control-dt 0.5", "control_dt = 0.5 s", "4.0"),
    # a second review: a wrong field named, an empty folder left, a missing folder accepted
    ("sweep {fx}/campaign.toml --out {fx}/emptydir --resume", "emptydir", "no _campaign.json"),
    ("fis plot reaching --out {fx}/afile", "--out", "afile"),
    ("fis plot reaching --input 0.1 --out {fx}/fisout", "inputs", "0.1"),
    ("run --package-dir {fx}/nope --duration 0.05", "--package-dir must be", "nope"),
    ("export --package-dir {fx}/nope --out {fx}/exported", "--package-dir must be", "nope"),
    ("validate-plant --package-dir {fx}/nope", "--package-dir must be", "nope"),
    ("reproduce --out {fx}/reportdir", "--out", "report.md"),
    ("robots nope", "robot", "nope"),
    ("robots {fx}/negmass.urdf", "link2", "-15"),
    ("validate-plant --skip-closed-loop --native", "--native", "--skip-closed-loop"),
    ("validate-plant --skip-closed-loop --duration 2", "--duration", "2.0"),
    ("validate-plant --skip-closed-loop --controller smc", "--controller", "smc"),
    # a scheduler that does not answer: the store made for it is removed (a rerun was refused)
    (
        "sweep {fx}/campaign.toml --out {fx}/dead.parquet --scheduler tcp://127.0.0.1:1 --timeout 1 --quiet",
        "127.0.0.1:1",
        "1 s",
    ),
    (
        "sweep {fx}/campaign.toml --out {fx}/dead.csv --scheduler tcp://127.0.0.1:1 --timeout 1 --quiet",
        "127.0.0.1:1",
        "1 s",
    ),
    (
        "leaderboard {fx}/board.toml --out {fx}/deadboard --scheduler tcp://127.0.0.1:1 --timeout 1 --quiet",
        "127.0.0.1:1",
        "1 s",
    ),
    (
        "falsify --duration 0.5 --runs 4 --out {fx}/deadf --scheduler tcp://127.0.0.1:1 --timeout 1 --quiet",
        "127.0.0.1:1",
        "1 s",
    ),
]
# Every command on the contract: outputs that cannot be written are found before anything runs
# and named as given; the leaderboard, matrix and stores hold what run holds.
CONTRACT = [
    ("run --out /proc/x", "--out", "/proc/x"),
    ("compare --json /proc/x.json", "--json", "/proc/x.json"),
    ("design --json /proc/x.json", "--json", "/proc/x.json"),
    ("reproduce --out /proc/x", "--out", "/proc/x"),
    ("animate {fx}/result.npz --html /proc/x.html", "--html", "/proc/x.html"),
    ("sweep {fx}/campaign.toml --out /proc/x.csv", "--out", "/proc/x.csv"),
    ("sweep {fx}/campaign.toml --out {fx}/r.csv --json /proc/x.json", "--json", "/proc/x.json"),
    ("tune {fx}/tuning.toml --out /proc/x.toml", "--out", "/proc/x.toml"),
    ("leaderboard {fx}/board.toml --out /proc/x", "--out", "/proc/x"),
    ("matrix --robots planar_3dof --markdown /proc/x.md", "--markdown", "/proc/x.md"),
    ("sweep {fx}/campaign.toml --out {fx}/trunc.parquet --resume", "trunc.parquet", "part-000000.parquet"),
    ("leaderboard {fx}/board.toml --out {fx}/trunc_board --resume", "results.parquet", "part-000000.parquet"),
    ("leaderboard {fx}/board_short.toml", "scenario.duration", "0.0005"),
    ("leaderboard {fx}/board_points.toml", "leaderboard.points", "1000000000"),
    ("leaderboard {fx}/board_long.toml --quiet", "scenario.duration", "1000000000.0"),
    ("matrix --duration 0.2", "--duration", "0.2"),
    ("matrix --duration 1e308", "--duration", "1e+308"),
    ("matrix --robots nope", "robot", "nope"),
    ("matrix --robots {fx}/negmass.urdf", "link2", "-15"),
    ("matrix --controllers pid", "controller", "pid"),
    ("sweep {fx}/campaign.toml --timeout 1e308", "--timeout", "1e+308"),
    ("sweep {fx}/campaign.toml --workers 100000000", "--workers", "100000000"),
    ("tune {fx}/tuning.toml --trials 1000000000000", "--trials", "1000000000000"),
    ("leaderboard {fx}/board.toml --timeout 1e9", "--timeout", "1000000000.0"),
]
CASES = (
    RUN
    + ROBOTS
    + REPLAY
    + COMPARE
    + REPRODUCE
    + VALIDATE
    + CAMPAIGNS
    + DESIGN
    + OPTIONS
    + OVERFLOW
    + CERTIFIED
    + OTHERS
    + CONTRACT
)


@pytest.fixture(scope="module")
def fx(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The folder of inputs and earlier results (shared: no test may change it)."""
    return make_inputs(tmp_path_factory.mktemp("fx"))


@pytest.fixture
def workdir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """An empty current folder, where default outputs (afsmc-out, ...) would appear."""
    monkeypatch.chdir(tmp_path)
    yield tmp_path


def test_the_table_covers_at_least_100_inputs_of_every_command() -> None:
    """The table holds at least 100 distinct bad inputs, for every command that takes input."""
    commands = {argv.split()[0] for argv, *_ in CASES}
    assert len({argv for argv, *_ in CASES}) == len(CASES) >= 100
    assert commands >= {"run", "compare", "reproduce", "validate-plant", "sweep", "tune", "design"}
    assert commands >= {"leaderboard", "matrix", "animate"}


@pytest.mark.parametrize(("argv", "field", "value"), CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_one_line_exit_2_and_touches_no_file(
    argv: str, field: str, value: str, fx: Path, workdir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A bad input exits 2 with one stderr line naming the field and the value, and writes nothing."""
    before = (snapshot(fx), snapshot(workdir))
    try:
        code = main(shlex.split(argv.replace("{fx}", str(fx))))
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert code == 2, err
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("afsmc"), lines[0]
    assert field in lines[0] and value in lines[0], lines[0]
    assert (snapshot(fx), snapshot(workdir)) == before
