"""Subcommands ``fis export``, ``eval``, ``explain`` and ``plot``: the paper's fuzzy systems, .fis files."""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from collections.abc import Callable
from pathlib import Path

from afsmc.core.exceptions import InvalidParameterError
from afsmc.fuzzy import (
    PAPER_SYSTEMS,
    MamdaniSystem,
    SugenoOutput,
    SugenoSystem,
    Variable,
    paper_system,
    read_fis,
    write_fis,
)
from afsmc.fuzzy.defuzzify import MAMDANI_METHODS, SUGENO_METHODS

DEFUZZ_CHOICES = (*MAMDANI_METHODS, *SUGENO_METHODS)


def _finite(text: str) -> float:
    """An ``--input`` value: a finite number (argparse prints the message and exits 2 otherwise)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return value


def _system(source: str, defuzz: str | None) -> MamdaniSystem | SugenoSystem:
    """A paper system by name (on the general engine) or a .fis file, optionally re-defuzzified."""
    system = paper_system(source).to_mamdani() if source in PAPER_SYSTEMS else read_fis(source)
    if defuzz is None:
        return system
    if isinstance(system, MamdaniSystem) and defuzz in SUGENO_METHODS:
        raise InvalidParameterError("--defuzz", defuzz, f"a Mamdani method ({', '.join(MAMDANI_METHODS)})")
    if isinstance(system, SugenoSystem) and defuzz not in SUGENO_METHODS:
        raise InvalidParameterError("--defuzz", defuzz, f"a Sugeno method ({', '.join(SUGENO_METHODS)})")
    return system.replace(defuzzification=defuzz)


def _reporting_warnings(handler: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
    """Run a command, then print each warning it raised as one ``afsmc: warning:`` line on stderr."""

    def run(args: argparse.Namespace) -> int:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            code = handler(args)
        for w in caught:
            print(f"afsmc: warning: {w.message}", file=sys.stderr)
        return code

    return run


def _cmd_export(args: argparse.Namespace) -> int:
    if args.defuzz in SUGENO_METHODS:
        raise InvalidParameterError("--defuzz", args.defuzz, f"one of {', '.join(MAMDANI_METHODS)}")
    system = paper_system(args.system).to_mamdani(args.defuzz)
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


def _cmd_explain(args: argparse.Namespace) -> int:
    print(_system(args.file, args.defuzz).explain(args.input))
    return 0


def _output_names(system: MamdaniSystem | SugenoSystem) -> list[str]:
    outputs: tuple[Variable | SugenoOutput, ...] = system.outputs
    return [v.name for v in outputs]


def _cmd_plot(args: argparse.Namespace) -> int:
    from afsmc.core.files import check_folder, output_folder
    from afsmc.fuzzy.plotting import plot_explanation, save_figure, save_system_figures

    system = _system(args.system, args.defuzz)
    out = check_folder(args.out, "--out")
    stem = args.system if args.system in PAPER_SYSTEMS else Path(args.system).stem
    explanation = None if args.input is None else system.explain(args.input)  # a bad --input before any file
    with output_folder(out, "--out"):
        if explanation is None:
            paths = save_system_figures(system, out, stem)
        else:
            paths = [
                save_figure(plot_explanation(explanation, o), out / f"{stem}_decision_{name}.png")
                for o, name in enumerate(_output_names(system))
            ]
    for path in paths:
        print(f"wrote {path}")
    return 0


def _add_input(parser: argparse.ArgumentParser, required: bool, what: str) -> None:
    parser.add_argument(
        "--input", type=_finite, nargs="+", required=required, metavar="X", help=f"one value per input{what}"
    )


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``fis export``, ``fis eval``, ``fis explain`` and ``fis plot`` to the ``afsmc`` parser."""
    fis = sub.add_parser("fis", help="the fuzzy systems: export, evaluate, explain and plot (.fis files)")
    # type(fis) is the afsmc parser class: one-line errors, and "--input -2e-3" read as a number.
    commands = fis.add_subparsers(dest="fis_command", required=True, parser_class=type(fis))
    names = list(PAPER_SYSTEMS)

    export = commands.add_parser("export", help="write the paper's reaching law or supervisor as a .fis file")
    export.add_argument("system", choices=names)
    export.add_argument("file", help="output .fis file")
    export.add_argument(
        "--defuzz",
        choices=MAMDANI_METHODS,
        default="center-average",
        help="center-average (the paper's; written as the equivalent Sugeno system) or a Mamdani method",
    )
    export.set_defaults(handler=_cmd_export)

    for name, handler, text in (
        ("eval", _cmd_eval, "evaluate a .fis file (or one of the paper's systems) at one point"),
        ("explain", _cmd_explain, "print which rules fire at one point, how strongly, and the value"),
    ):
        command = commands.add_parser(name, help=text)
        command.add_argument("file", help=f".fis file, or one of the paper's systems: {', '.join(names)}")
        _add_input(command, True, "")
        command.add_argument("--defuzz", choices=DEFUZZ_CHOICES, help="override the file's defuzzification")
        command.set_defaults(handler=_reporting_warnings(handler))

    plot = commands.add_parser(
        "plot", help="write the sets and the control surface, or (--input) a decision, as PNGs"
    )
    plot.add_argument("system", help=f"one of the paper's systems ({', '.join(names)}) or a .fis file")
    plot.add_argument("--out", default="afsmc-fis", help="output folder (default afsmc-fis)")
    plot.add_argument("--defuzz", choices=DEFUZZ_CHOICES, help="defuzzification of the surface")
    _add_input(plot, False, ": draw the aggregated output set there, its value marked")
    plot.set_defaults(handler=_reporting_warnings(_cmd_plot))
