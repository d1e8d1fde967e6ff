"""Regenerate or check the generated kernels.

    python -m derivations                 write every generated file
    python -m derivations NAME ...        write only these derivations
    python -m derivations dispatch        write only the engine dispatch (workbench/solve/generated/dispatch.py,
                                          printed from the element types by workbench/solve/codegen.py)
    python -m derivations --check         regenerate in memory, exit 1 on any difference
    python -m derivations --check --fast  compare header hashes only (no SymPy needed)
    --out DIR                             generated folder (default workbench/kernels/generated)
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from pathlib import Path

from ._hashing import GENERATED_DIR, derivation_names, read_header_hash, source_hash

#: the engine dispatch: generated from workbench.solve.elements.ELEMENT_TYPES (no SymPy), checked with the kernels
DISPATCH = "dispatch"


def _reexec_with_fixed_hashseed() -> None:
    # SymPy's CSE walks sets in places; a fixed hash seed makes output bytes reproducible.
    if os.environ.get("PYTHONHASHSEED") != "0":
        env = dict(os.environ, PYTHONHASHSEED="0")
        os.execve(sys.executable, [sys.executable, "-m", "derivations", *sys.argv[1:]], env)


def _render(name: str) -> str:
    from ._codegen import render

    module = importlib.import_module(f"derivations.{name}")
    return render(name, module.derive(), module.__doc__)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m derivations", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("names", nargs="*", help="derivation modules (default: all)")
    parser.add_argument("--check", action="store_true", help="fail if committed files differ from the derivations")
    parser.add_argument("--fast", action="store_true", help="with --check: compare header hashes only")
    parser.add_argument("--out", type=Path, default=GENERATED_DIR, help="generated-kernel folder")
    args = parser.parse_args(argv)

    known = derivation_names()
    unknown = [n for n in args.names if n not in known and n != DISPATCH]
    if unknown:
        parser.error(f"unknown derivation(s) {unknown}; known: {known + [DISPATCH]}")
    dispatch = not args.names or DISPATCH in args.names
    names = [n for n in args.names if n != DISPATCH] if args.names else known
    out: Path = args.out
    from workbench.solve import codegen

    if args.check:
        problems = []
        for name in names:
            target = out / f"{name}.py"
            if not target.exists():
                problems.append(f"{target}: missing (run python -m derivations {name})")
                continue
            if read_header_hash(target) != source_hash(name):
                problems.append(f"{target}: header hash differs from derivations/{name}.py")
                continue
            if not args.fast and target.read_text(encoding="utf-8") != _render(name):
                problems.append(f"{target}: content differs from what derivations/{name}.py produces (edited by hand?)")
        if not args.names:
            extra = sorted(p.stem for p in out.glob("*.py") if p.stem not in known and p.name != "__init__.py")
            problems += [f"{out / (e + '.py')}: no derivation produces this file" for e in extra]
        if dispatch:
            problems += codegen.check(fast=args.fast)
        for p in problems:
            print("DRIFT", p)
        what = f"{len(names)} derivation(s)" + (" and the engine dispatch" if dispatch else "")
        print(f"checked {what}: {'OK' if not problems else f'{len(problems)} problem(s)'}")
        return 1 if problems else 0

    out.mkdir(parents=True, exist_ok=True)
    for name in names:
        text = _render(name)
        target = out / f"{name}.py"
        old = target.read_text(encoding="utf-8") if target.exists() else None
        if old != text:
            target.write_text(text, encoding="utf-8")
            print(f"wrote {target}")
        else:
            print(f"unchanged {target}")
    if dispatch:
        print(f"{'wrote' if codegen.write() else 'unchanged'} {codegen.GENERATED}")
    return 0


if __name__ == "__main__":
    if not any(a == "--fast" for a in sys.argv[1:]):
        _reexec_with_fixed_hashseed()
    sys.exit(main())
