"""Subcommands ``fis export``, ``fis eval`` and ``fis plot``: the paper's fuzzy systems and .fis files."""

from __future__ import annotations

import argparse
from pathlib import Path

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy import (
    PRESETS,
    MamdaniSystem,
    SugenoOutput,
    SugenoSystem,
    Variable,
    preset,
    read_fis,
    write_fis,
)
from afsmc.fuzzy.defuzzify import MAMDANI_METHODS, SUGENO_METHODS

DEFUZZ_CHOICES = (*MAMDANI_METHODS, *SUGENO_METHODS)


def _system(source: str, defuzz: str | None) -> MamdaniSystem | SugenoSystem:
    """A preset by name (as a general system) or a .fis file, with an optional defuzzifier."""
    system = preset(source).to_mamdani() if source in PRESETS else read_fis(source)
    if defuzz is None:
        return system
    if isinstance(system, MamdaniSystem) and defuzz in SUGENO_METHODS:
        raise InvalidParameterError("--defuzz", defuzz, f"a Mamdani method ({', '.join(MAMDANI_METHODS)})")
    if isinstance(system, SugenoSystem) and defuzz not in SUGENO_METHODS:
        raise InvalidParameterError("--defuzz", defuzz, f"a Sugeno method ({', '.join(SUGENO_METHODS)})")
    return system.replace(defuzzification=defuzz)


def _cmd_export(args: argparse.Namespace) -> int:
    if args.defuzz in SUGENO_METHODS:
        raise InvalidParameterError("--defuzz", args.defuzz, f"one of {', '.join(MAMDANI_METHODS)}")
    system = preset(args.system).to_mamdani(args.defuzz)
    if args.defuzz == "center-average":
        path = write_fis(system.to_sugeno(), args.file)
        note = "zero-order Sugeno, wtaver: the exact equivalent of center-average"
    else:
        path = write_fis(system, args.file)
        note = f"Mamdani, {args.defuzz}"
    print(f"wrote {path} ({args.system}: {note})")
    return 0


def _cmd_eval(args: argparse.Namespace) -> int:
    system = _system(args.file, args.defuzz)
    values = system.evaluate_point(args.input)
    for name, value in zip(_output_names(system), values, strict=True):
        print(f"{name} = {value:.12g}")
    return 0


def _output_names(system: MamdaniSystem | SugenoSystem) -> list[str]:
    outputs: tuple[Variable | SugenoOutput, ...] = system.outputs
    return [v.name for v in outputs]


def _cmd_plot(args: argparse.Namespace) -> int:
    from afsmc.fuzzy.plotting import save_system_figures

    system = _system(args.system, args.defuzz)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    stem = args.system if args.system in PRESETS else Path(args.system).stem
    for path in save_system_figures(system, out, stem):
        print(f"wrote {path}")
    return 0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``fis export``, ``fis eval`` and ``fis plot`` to the ``afsmc`` parser."""
    fis = sub.add_parser("fis", help="the fuzzy systems: export, evaluate and plot (MATLAB .fis files)")
    commands = fis.add_subparsers(dest="fis_command", required=True, parser_class=type(fis))
    presets = list(PRESETS)

    export = commands.add_parser("export", help="write the paper's reaching law or supervisor as a .fis file")
    export.add_argument("system", choices=presets)
    export.add_argument("file", help="output .fis file")
    export.add_argument(
        "--defuzz",
        choices=MAMDANI_METHODS,
        default="center-average",
        help="center-average (the paper's; written as the equivalent Sugeno system) or a Mamdani method",
    )
    export.set_defaults(handler=_cmd_export)

    evaluate = commands.add_parser("eval", help="evaluate a .fis file (or a preset) at one point")
    evaluate.add_argument("file", help=f".fis file, or a preset: {', '.join(presets)}")
    evaluate.add_argument(
        "--input", type=float, nargs="+", required=True, metavar="X", help="one value per input"
    )
    evaluate.add_argument("--defuzz", choices=DEFUZZ_CHOICES, help="override the file's defuzzification")
    evaluate.set_defaults(handler=_cmd_eval)

    plot = commands.add_parser("plot", help="write the membership functions and the control surface as PNGs")
    plot.add_argument("system", help=f"a preset ({', '.join(presets)}) or a .fis file")
    plot.add_argument("--out", default="afsmc-fis", help="output folder (default afsmc-fis)")
    plot.add_argument("--defuzz", choices=DEFUZZ_CHOICES, help="defuzzification of the surface")
    plot.set_defaults(handler=_cmd_plot)
