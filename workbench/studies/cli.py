"""``workbench run`` and ``workbench sweep``: one case, or a grid sweep, of a scenario from the command line.

::

    workbench run vehicle_curve --param speed_kmh=120 --param radius_m=400 [--json] [--out FILE.parquet]

    workbench sweep impact_drop --grid e=0.3,0.5,0.7 --grid damping=flores,lankarani_nikravesh \\
        --param mass_kg=20 --out results/impact [--workers 2 | --serial | --cluster tcp://host:8786] [--no-progress]

``run`` prints the summary (one ``key = value`` line each, or one JSON
object with ``--json``) and writes the channels to a parquet (or ``.csv``)
file with ``--out``; an unknown scenario (the message names the registered
ones), an unknown parameter or a bad value prints one line naming it and
exits with status 2; a run that fails (diverges) exits with 3 and, with
``--out``, writes the rows computed before the failure (and says so).

``sweep``: grid values are comma-separated, or ``start:stop:num`` for ``num`` evenly spaced
values from start to stop inclusive (float and int parameters). Values are read
by the parameter's kind (float, int, bool: true/false, str). Prints a JSON
summary (cases, done, failed with the failed cases, skipped, wall time) on stdout.
Exit status 0 when the sweep ran (failed cases are results, listed in the
summary), 2 on bad input.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

__all__ = ["add_run_parser", "cmd_run", "add_sweep_parser", "cmd_sweep", "main"]


def add_run_parser(subparsers) -> argparse.ArgumentParser:
    """Add the ``run`` command to the ``workbench`` sub-command parsers; returns its parser."""
    p = subparsers.add_parser("run", help="run one case of a scenario and print its summary",
                              description="Run one case of a registered scenario (e.g. vehicle_curve).")
    p.add_argument("scenario", help="scenario name (a study key of the workbench.studies registry), or package.module:attribute")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE", help="parameter (repeatable)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--out", metavar="FILE", help="write the channels to FILE (.parquet or .csv)")
    p.set_defaults(func=cmd_run)
    return p


def cmd_run(args) -> int:
    """Run the one case the parsed arguments describe; print its summary, write its channels."""
    from ..params import ParameterError
    from . import scenarios

    try:
        if args.out:
            _check_out(args.out)
        sc = scenarios.resolve(args.scenario)
        params = {}
        for item in args.param:
            key, sep, text = item.partition("=")
            if not sep:
                raise ParameterError("--param", item, "KEY=VALUE")
            sc.check_names([key])
            params[key] = sc.parameters[key].parse(key, text)
    except (ParameterError, KeyError, NotImplementedError) as exc:
        print(f"workbench run: {exc}", file=sys.stderr)
        return 2
    try:
        result = sc(**params)
    except Exception as exc:
        # a failed run keeps what it computed: the channels up to the failure go to --out, and it says so
        partial = _partial_channels(exc)
        if args.out and partial is not None:
            _write_channels(partial, args.out)
            print(f"workbench run: wrote the {len(partial)} rows computed before the failure to {args.out}",
                  file=sys.stderr)
        raise
    summary = {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in result.summary.items()}
    if args.json:
        print(json.dumps(summary))
    else:
        for k, v in summary.items():
            print(f"{k} = {v}")
    if args.out and result.channels is not None:
        _write_channels(result.channels, args.out)
    return 0


def _check_out(path: str) -> None:
    """Refuse an ``--out`` that cannot be written before the run, not after it."""
    import os
    from pathlib import Path

    from ..params import ParameterError

    target = Path(path)
    if target.suffix not in (".parquet", ".csv"):
        raise ParameterError("--out", path, "a file name ending in .parquet or .csv")
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise ParameterError("--out", path, f"a file in an existing folder ({folder} does not exist)")
    if target.is_dir() or not os.access(folder, os.W_OK):
        raise ParameterError("--out", path, "a writable file path")


def _write_channels(channels, path: str) -> None:
    if path.endswith(".csv"):
        channels.to_csv(path, index=False)
    else:
        channels.to_parquet(path)


def _partial_channels(exc: BaseException):
    """The channels a failed run carries (``DivergenceError.channels``), on the error or its causes; else None."""
    seen = 0
    while exc is not None and seen < 10:
        channels = getattr(exc, "channels", None)
        if channels is not None and hasattr(channels, "to_parquet"):
            return channels
        exc, seen = exc.__cause__ or exc.__context__, seen + 1
    return None


def add_sweep_parser(subparsers) -> argparse.ArgumentParser:
    """Add the ``sweep`` subcommand to an ``argparse`` subparsers object."""
    p = subparsers.add_parser("sweep", help="run a parameter sweep of a scenario into a results folder",
                              description=__doc__.strip(),
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario", help="registered scenario name, or package.module:attribute")
    p.add_argument("--grid", action="append", default=[], metavar="KEY=V1,V2,...",
                   help="grid axis (repeatable): values, or start:stop:num")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="parameter fixed for every case (repeatable)")
    p.add_argument("--out", required=True, metavar="DIR", help="results folder (resumes into an existing one)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--cluster", metavar="ADDRESS", help="Dask scheduler address, e.g. tcp://host:8786")
    where.add_argument("--workers", type=int, metavar="N", help="local process pool size (default: all CPUs)")
    where.add_argument("--serial", action="store_true", help="run every case in this process")
    p.add_argument("--cluster-timeout", type=float, default=5.0, metavar="S",
                   help="seconds to wait for the Dask scheduler (default 5)")
    p.add_argument("--retry-failed", action="store_true", help="run again the cases stored as failed")
    p.add_argument("--no-channels", action="store_true", help="do not store channels")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_sweep)
    return p


def _split(item: str, option: str) -> tuple[str, str]:
    key, sep, text = item.partition("=")
    if not sep or not key.strip():
        raise ValueError(f"{option} {item!r}: expected KEY=VALUE")
    return key.strip(), text


def _axis(scenario, key: str, text: str) -> list:
    from ..params import ParameterError

    scenario.check_names([key], "--grid")
    spec = scenario.parameters[key]
    if text.count(":") == 2 and spec.kind in ("float", "int"):
        import numpy as np

        start, stop, num = text.split(":")
        try:
            n = int(num)
        except ValueError:
            raise ParameterError(f"--grid {key}", text, "start:stop:num with an integer num >= 1") from None
        if n < 1:
            raise ParameterError(f"--grid {key}", text, "start:stop:num with an integer num >= 1")
        values = np.linspace(spec.parse(key, start), spec.parse(key, stop), n)
        return [int(round(v)) for v in values] if spec.kind == "int" else [float(v) for v in values]
    values = [v for v in text.split(",") if v.strip()]
    if not values:
        raise ParameterError(f"--grid {key}", text, "a comma-separated list of at least one value")
    return [spec.parse(key, v) for v in values]


def cmd_sweep(args) -> int:
    """Run the sweep the parsed arguments describe; print the JSON summary."""
    from ..params import ParameterError
    from .executors import ClusterUnreachable
    from .scenarios import UnknownScenario, resolve
    from .spaces import Grid
    from .sweep import run_sweep

    try:
        scenario = resolve(args.scenario)
        if not args.grid:
            raise ValueError("give at least one --grid KEY=V1,V2,... (an empty grid has no cases)")
        axes = {}
        for item in args.grid:
            key, text = _split(item, "--grid")
            if key in axes:
                raise ValueError(f"--grid {key} is given twice")
            axes[key] = _axis(scenario, key, text)
        fixed = {}
        for item in args.param:
            key, text = _split(item, "--param")
            scenario.check_names([key], "--param")
            fixed[key] = scenario.parameters[key].parse(key, text)
        executor = "serial" if args.serial else "pool"
        result = run_sweep(scenario, Grid(axes), args.out, fixed=fixed, executor=executor, workers=args.workers,
                           cluster=args.cluster, progress=not args.no_progress, retry_failed=args.retry_failed,
                           save_channels=not args.no_channels, cluster_timeout_s=args.cluster_timeout)
    except (ParameterError, UnknownScenario, ClusterUnreachable, ValueError) as exc:
        print(f"workbench sweep: error: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(result.summary(), indent=2, default=str))
    return 0


def main(argv: list[str] | None = None) -> int:
    """``python -m workbench.studies.cli run|sweep ...`` (the same as ``workbench run|sweep ...``)."""
    parser = argparse.ArgumentParser(prog="workbench")
    sub = parser.add_subparsers(dest="command", required=True)
    add_run_parser(sub)
    add_sweep_parser(sub)
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
