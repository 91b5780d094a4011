"""The ``gearlib`` command line: thin wrappers that parse arguments and call the library.

Every command validates its input before any work starts; a bad value exits with status 2 and
a message naming the parameter and its allowed range, and no output file is written. A value
given by a flag is named by the flag, in the flag's unit (`_QUANTITY_FLAGS`).
"""

from __future__ import annotations

import argparse
import json
import os
import sys

from gearlib import __version__
from gearlib.core.parameters import ParameterError

# Flags that give a library parameter in the user's unit: parameter -> (flag, its unit, that unit
# in the parameter's SI unit, e.g. 1 mm = 1e-3 m). The library's range error on the parameter
# carries its parts (ParameterError.name, .value, .allowed), so it is said again in the flag's terms.
_QUANTITY_FLAGS = {
    "crack_depth_m": ("--crack-depth", "mm", 1e-3),
    "input_torque_Nm": ("--torque", "N·m", 1.0),
    "speed_rpm": ("--speed", "rpm", 1.0),
    "duration_s": ("--duration", "s", 1.0),
    "fs_hz": ("--fs", "Hz", 1.0),
}


def _add_quantity(p: argparse.ArgumentParser, parameter: str, help: str, **kwargs) -> None:
    """Add the flag of a library parameter (`_QUANTITY_FLAGS`), stored under the parameter's name."""
    flag, unit, _ = _QUANTITY_FLAGS[parameter]
    p.add_argument(flag, dest=parameter, type=float, metavar=unit.replace("·", "").upper(),
                   help=f"{help} [{unit}]", **kwargs)


def _si(args: argparse.Namespace, parameter: str) -> float | None:
    """The value of a parameter's flag in the library's SI unit (None if not given)."""
    value = getattr(args, parameter)
    return None if value is None else value * _QUANTITY_FLAGS[parameter][2]


def _in_flag_terms(err: ParameterError, args: argparse.Namespace) -> str:
    """The message of ``err``, in the flag's name and unit if it refuses a value the user gave by a flag."""
    if err.allowed is None or err.name not in _QUANTITY_FLAGS or getattr(args, err.name, None) is None:
        return str(err)
    flag, unit, scale = _QUANTITY_FLAGS[err.name]
    message = f"{flag} {err.value / scale:g} {unit} is outside {err.allowed.format(scale)} {unit}"
    return f"{message}: {err.reason}" if err.reason else message


def _add_stiffness(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("stiffness", help="mesh stiffness over one pinion revolution")
    _add_quantity(p, "crack_depth_m", "crack depth q at the pinion's pitch circle", required=True)
    p.add_argument("--method", choices=("pem", "fem"), default=None,
                   help="crack model: potential energy (pem) or finite elements (fem); default stiffness.method")
    p.add_argument("--config", default=None, metavar="FILE", help="YAML overriding the defaults")
    p.add_argument("--out", required=True, metavar="FILE.parquet", help="output table")
    p.set_defaults(func=_run_stiffness)


def _run_stiffness(args: argparse.Namespace) -> int:
    from gearlib.physics.stiffness_table import write_stiffness_table

    path = write_stiffness_table(args.out, crack_depth_m=_si(args, "crack_depth_m"), config_path=args.config,
                                 method=args.method)
    print(path)
    return 0


def _add_simulate(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("simulate", help="time response of the 12-DOF gear-rotor-bearing model")
    _add_quantity(p, "crack_depth_m", "crack depth q", required=True)
    _add_quantity(p, "input_torque_Nm", "input torque T_p", required=True)
    _add_quantity(p, "speed_rpm", "pinion speed", required=True)
    _add_quantity(p, "duration_s", "recorded duration after the transient", required=True)
    _add_quantity(p, "fs_hz", "output sampling rate (default: the config's)")
    p.add_argument("--config", default=None, metavar="FILE", help="YAML overriding the defaults")
    p.add_argument("--out", required=True, metavar="FILE.parquet", help="output time series")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_run_simulate)


def _run_simulate(args: argparse.Namespace) -> int:
    from gearlib.dynamics.signal_file import write_simulation

    path = write_simulation(
        args.out,
        crack_depth_m=_si(args, "crack_depth_m"),
        input_torque_Nm=_si(args, "input_torque_Nm"),
        speed_rpm=_si(args, "speed_rpm"),
        duration_s=_si(args, "duration_s"),
        fs_hz=_si(args, "fs_hz"),
        config_path=args.config,
        progress=not args.quiet,
    )
    print(path)
    return 0


def _add_modes(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("modes", help="natural frequencies and mode shapes at the mean mesh stiffness")
    p.add_argument("--config", default=None, metavar="FILE", help="YAML overriding the defaults")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_run_modes)


def _run_modes(args: argparse.Namespace) -> int:
    from gearlib.dynamics.modes import modes_report

    print(modes_report(config_path=args.config, as_json=args.json))
    return 0


def _add_bench(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="RK4 engine against scipy's solve_ivp, side by side")
    p.add_argument("--json", action="store_true", help="print JSON")
    what = p.add_mutually_exclusive_group()
    what.add_argument("--pipeline", action="store_true",
                      help="the workflow's simulate and features jobs: start-up against work, per job layout")
    what.add_argument("--batch", action="store_true",
                      help="runs per second of the batch engine against the same runs one by one")
    what.add_argument("--mesh-angle", action="store_true",
                      help="the angle-indexed RK4 kernel against the constant-speed one, interleaved in one process")
    what.add_argument("--assembly", action="store_true",
                      help="peak RSS of the dataset assembly of N and 8N synthetic runs, each in a fresh interpreter")
    what.add_argument("--grid-cost", metavar="RUN_DIR",
                      help="wall time of the grid of --target on N nodes, projected from the benchmark files of a "
                           "finished run in RUN_DIR (of --config)")
    p.add_argument("--runs", type=int, default=20, metavar="N", help="runs of the smaller assembly (--assembly)")
    p.add_argument("--target", metavar="FILE", help="the grid to cost (--grid-cost), e.g. config/huge.yaml")
    p.add_argument("--reference", nargs=2, metavar=("RUN_DIR", "FILE"),
                   help="a smaller finished run and its config, for each job's growth exponent (--grid-cost)")
    p.add_argument("--nodes", type=int, nargs="+", default=[1, 10, 100], help="numbers of 2-core nodes (--grid-cost)")
    p.add_argument("--config", default=None, metavar="FILE",
                   help="YAML overriding the defaults (--pipeline, --batch, --assembly; --grid-cost: the run's)")
    p.set_defaults(func=_run_bench)


def _run_bench(args: argparse.Namespace) -> int:
    from gearlib import bench

    if args.pipeline:
        result, text = bench.run_pipeline_benchmark(args.config), bench.format_pipeline_benchmark
    elif args.batch:
        result, text = bench.run_batch_benchmark(args.config), bench.format_batch_benchmark
    elif args.mesh_angle:
        result, text = bench.run_kernel_benchmark(), bench.format_kernel_benchmark
    elif args.grid_cost:
        if not args.target:
            raise ParameterError("--grid-cost needs --target FILE, the configuration of the grid to cost")
        reference = args.reference or (None, None)
        result = bench.grid_cost(args.grid_cost, args.config, args.target, args.nodes, *reference)
        text = bench.format_grid_cost
    elif args.assembly:
        result, text = bench.run_assembly_benchmark(args.config, args.runs), bench.format_assembly_benchmark
    else:
        result, text = bench.run_benchmark(), bench.format_benchmark
    print(json.dumps(result, indent=2) if args.json else text(result))
    return 0


def _add_features(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("features", help="condition indicators of a simulated time series")
    p.add_argument("signals", metavar="SIGNALS.parquet", help="a file written by `gearlib simulate`")
    p.add_argument("--channel", default=None, metavar="NAME", help="only this channel")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_run_features)


def _run_features(args: argparse.Namespace) -> int:
    from gearlib.signals.features import features_report

    print(features_report(args.signals, channel=args.channel, as_json=args.json))
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``gearlib`` command."""
    parser = argparse.ArgumentParser(
        prog="gearlib",
        description="Spur gear pair with a pinion tooth crack: mesh stiffness, time response of the "
                    "12-DOF model, condition indicators, natural modes.",
        epilog="Each command checks its input before any work: a bad value exits with status 2, "
               "naming the flag and its allowed range, and writes nothing. "
               "`gearlib COMMAND --help` lists a command's options.",
    )
    parser.add_argument("--version", action="version", version=f"gearlib {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for add in (_add_stiffness, _add_simulate, _add_modes, _add_bench, _add_features):
        add(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``gearlib`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ParameterError as err:
        print(f"gearlib {args.command}: error: {_in_flag_terms(err, args)}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # the reader left (`gearlib features s.parquet | head`): no traceback, and nothing more
        # to flush at exit (the Python documentation's recipe, "Note on SIGPIPE")
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    sys.exit(main())
