"""Command line: ``workbench <command>``.

    workbench reproduce [--out DIR] [--study NAME ...]   execute the study notebooks, write reports
    workbench sweep <scenario> --grid k=v1,v2 --out DIR  run a parameter sweep (resumable)
    workbench contact --wheel S1002 --rail 60E1 ...      one wheelset in steady state: contact points and forces
    workbench run <scenario> --param k=v ... [--json]    one case of a scenario: summary, channels to a file
    workbench kernels                                    list the generated kernels
    workbench version

Errors (every command): an error the user can cause (a bad parameter or data file, an unknown name, a
missing or unwritable file) prints one line ``workbench <command>: <message>`` on stderr and exits with
status 2; a run that failed (diverged, no equilibrium, a worker died) exits with 3; anything else is a
bug: one line naming the exception, status 1. ``--debug`` (anywhere on the line) re-raises instead, with
the traceback.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from . import __version__

REPO = Path(__file__).resolve().parent.parent
NOTEBOOKS = REPO / "notebooks"


def _notebook_sources(studies: list[str]) -> list[Path]:
    known = sorted(p.name for p in NOTEBOOKS.iterdir() if p.is_dir() and not p.name.startswith("."))
    unknown = [s for s in studies if s not in known]
    if unknown:
        raise SystemExit(f"workbench reproduce: unknown study {unknown}; known: {known}")
    chosen = studies or known
    return sorted(p for s in chosen for p in (NOTEBOOKS / s).glob("*.py"))


def cmd_reproduce(args) -> int:
    import jupytext
    import nbformat
    from nbclient import NotebookClient

    out = Path(args.out).resolve()
    failures = []
    for src in _notebook_sources(args.study):
        study_out = out / src.parent.name
        study_out.mkdir(parents=True, exist_ok=True)
        nb = jupytext.read(src)
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
        os.environ["WORKBENCH_REPORT_DIR"] = str(study_out)
        t0 = time.perf_counter()
        client = NotebookClient(nb, timeout=args.timeout, kernel_name="python3",
                                resources={"metadata": {"path": str(src.parent)}})
        try:
            client.execute()
            status = "ok"
        except Exception as exc:  # keep what ran: the partly executed notebook is written too
            status = f"FAILED: {type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
            failures.append(src)
        finally:
            os.environ.pop("WORKBENCH_REPORT_DIR", None)
        target = study_out / f"{src.stem}.ipynb"
        nbformat.write(nb, target)
        print(f"{src.relative_to(REPO)} -> {target.relative_to(out.parent) if out.parent in target.parents else target}"
              f"  [{status}, {time.perf_counter() - t0:.1f} s]")
    return 1 if failures else 0


def cmd_kernels(_args) -> int:
    from . import kernels

    for name in kernels.names():
        k = kernels.get(name)
        outs = list(k.returns) + [f"{n}{list(s)}" for n, s in k.array_outputs.items()]
        print(f"{name:32s} ({', '.join(k.inputs + k.params)}) -> {', '.join(outs)}   [{k.source}]")
    return 0


#: exit status of an error the user caused (bad input, unknown name, missing file), and of a failed run
EXIT_USER, EXIT_RUN_FAILED, EXIT_BUG = 2, 3, 1


def _user_errors() -> tuple:
    """Exception classes a user can cause with their input (exit status 2)."""
    from .contact.profiles import ProfileError
    from .criteria.channels import ChannelError
    from .params import DataFileError, ParameterError
    from .params.units import UnitError
    from .studies.executors import ClusterUnreachable
    from .studies.scenarios import UnknownScenario
    from .track.irregularities import IrregularityFileError

    return (ParameterError, DataFileError, UnitError, ProfileError, IrregularityFileError, UnknownScenario,
            ChannelError, ClusterUnreachable, FileNotFoundError, PermissionError, IsADirectoryError,
            NotADirectoryError, NotImplementedError)


def _run_failures() -> tuple:
    """Exception classes of a run that failed on valid input (exit status 3)."""
    from .contact.steady import EquilibriumError
    from .solve.run import DivergenceError
    from .studies.executors import WorkerDied
    from .studies.scenarios import Divergence

    return (DivergenceError, Divergence, EquilibriumError, WorkerDied)


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    argv = [a for a in argv if a != "--debug"]
    parser = argparse.ArgumentParser(prog="workbench", description="Railway derailment dynamics workbench")
    parser.add_argument("--debug", action="store_true", help="show the traceback of an error (anywhere on the line)")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("reproduce", help="execute the study notebooks and write figures and tables")
    p.add_argument("--out", default="reports", help="report folder (default: reports)")
    p.add_argument("--study", action="append", default=[], help="only this study (repeatable)")
    p.add_argument("--timeout", type=int, default=3600, help="per-cell timeout [s]")
    p.set_defaults(func=cmd_reproduce)
    p = sub.add_parser("kernels", help="list the generated kernels")
    p.set_defaults(func=cmd_kernels)
    p = sub.add_parser("version", help="print the version")
    p.set_defaults(func=lambda _a: print(__version__) or 0)
    from .contact.cli import add_contact_parser
    from .studies.cli import add_run_parser, add_sweep_parser

    add_sweep_parser(sub)
    add_contact_parser(sub)
    add_run_parser(sub)
    args = parser.parse_args(argv)
    if debug:
        return args.func(args)
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print(f"workbench {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        return report_error(args.command, exc)


def report_error(command: str, exc: BaseException) -> int:
    """Print ``exc`` as one line on stderr (no traceback) and return its exit status."""
    if isinstance(exc, _user_errors()):
        status, what = EXIT_USER, ""
    elif isinstance(exc, _run_failures()):
        status, what = EXIT_RUN_FAILED, "the run failed: "
    else:
        status, what = EXIT_BUG, f"internal error ({type(exc).__name__}; rerun with --debug for the traceback): "
    text = str(exc).strip() or type(exc).__name__
    print(f"workbench {command}: {what}{text.splitlines()[0] if status != EXIT_USER else text}", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
