"""Command line: ``workbench <command>``.

    workbench reproduce [--out DIR] [--study NAME ...]   execute the study notebooks, write reports
    workbench sweep <scenario> --grid k=v1,v2 --out DIR  run a parameter sweep (resumable)
    workbench contact --wheel S1002 --rail 60E1 ...      one wheelset in steady state: contact points and forces
    workbench run <scenario> --param k=v ... [--json]    one case of a scenario: summary, channels to a file
    workbench kernels                                    list the generated kernels
    workbench version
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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="workbench", description="Railway derailment dynamics workbench")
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
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
