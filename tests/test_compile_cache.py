"""The compiled cache is keyed on the hot-path signature: complete source list, and no stale machine code."""

from __future__ import annotations

import ast
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numba
import pytest

from workbench import compile_cache

ROOT = compile_cache.PACKAGE_ROOT


def _module_name(path: Path) -> str:
    parts = ["workbench", *path.relative_to(ROOT).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _resolve(module: str, node: ast.ImportFrom | ast.Import, is_package: bool) -> list[str]:
    """Dotted names an import statement may load (the module and, for from-imports, module.name)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    base = module if is_package else module.rpartition(".")[0]
    if node.level:
        parts = base.split(".")
        parts = parts[:len(parts) - (node.level - 1)]
        target = ".".join(parts + ([node.module] if node.module else []))
    else:
        target = node.module or ""
    return [target] + [f"{target}.{a.name}" for a in node.names]


def _ast_closure() -> set[Path]:
    """Files reachable by imports (ast, every statement) from every module that defines compiled functions."""
    files = {_module_name(p): p for p in ROOT.rglob("*.py")}
    trees = {p: ast.parse(p.read_bytes()) for p in files.values()}

    def compiled(tree):
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                for d in node.decorator_list:
                    f = d.func if isinstance(d, ast.Call) else d
                    name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
                    if name in ("njit", "hot", "jit"):
                        return True
        return False

    todo = [p for p, t in trees.items() if compiled(t)]
    seen = set()
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        name = _module_name(p)
        for node in ast.walk(trees[p]):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                for dotted in _resolve(name, node, p.name == "__init__.py"):
                    parts = dotted.split(".")
                    for k in range(1, len(parts) + 1):   # the packages on the way run too
                        f = files.get(".".join(parts[:k]))
                        if f is not None and f not in seen:
                            todo.append(f)
    return seen


def test_signature_covers_every_module_inlined_by_compiled_code():
    listed = set(compile_cache.HOT_PATH_SOURCES)
    missing = sorted(str(p.relative_to(ROOT)) for p in _ast_closure() - listed)
    assert not missing, f"modules reachable from compiled code but not in the signature: {missing}"


def test_signature_covers_every_generated_kernel():
    generated = set((ROOT / "kernels" / "generated").glob("*.py"))
    assert generated and generated <= set(compile_cache.HOT_PATH_SOURCES)


def test_signature_leaves_out_modules_without_compiled_code_below_them():
    # a study module is not reachable from compiled code: editing it must not discard the compiled cache
    listed = {str(p.relative_to(ROOT)) for p in compile_cache.HOT_PATH_SOURCES}
    assert "studies/sweep.py" not in listed and "cli.py" not in listed


def test_every_compiled_function_of_the_workbench_is_signed():
    import workbench.solve  # noqa: F401  (the engine and everything it inlines)
    import workbench.ltd.integrate  # noqa: F401

    dispatchers = []
    for name, mod in list(sys.modules.items()):
        if not name.startswith("workbench"):
            continue
        for obj in vars(mod).values():
            if isinstance(obj, numba.core.registry.CPUDispatcher) and obj._cache is not None \
                    and Path(obj.py_func.__code__.co_filename).resolve().is_relative_to(ROOT):
                dispatchers.append(obj)
    assert len(dispatchers) > 50
    for d in dispatchers:
        locator = getattr(d._cache, "_impl", None) and d._cache._impl._locator
        if locator is None:   # a dispatcher with caching off
            continue
        assert isinstance(locator, compile_cache.SignedLocator), d.py_func.__qualname__
        assert Path(d.py_func.__code__.co_filename).resolve() in compile_cache.HOT_PATH_SOURCES
        assert locator.get_source_stamp()[1] == compile_cache.HOT_PATH_SIGNATURE


def test_a_cached_function_outside_the_package_that_calls_workbench_code_is_signed_too():
    # a test's or a benchmark's compiled loop over workbench code inlines it: keyed on its own file alone, it
    # would keep the old workbench code (benchmarks/_timing.py measured a stale right-hand side this way)
    from workbench.track.alignment import track_state

    def calls_workbench(tables, s, out):
        track_state(tables, s, out)

    def plain(x):
        return x + 1.0

    assert compile_cache.references_workbench(calls_workbench)
    assert not compile_cache.references_workbench(plain)
    here = __file__
    assert isinstance(compile_cache.SignedLocator.from_function(calls_workbench, here), compile_cache.SignedLocator)
    assert compile_cache.SignedLocator.from_function(plain, here) is None


_RUN = textwrap.dedent("""
    from workbench.solve import SystemBuilder, run
    b = SystemBuilder()
    b.add_body("mass", 100.0, (1.0, 1.0, 1.0), r0=(0.0, 0.0, 1.0))
    b.add_spring_damper("spring", "ground", (0.0, 0.0, 0.0), "mass", (0.0, 0.0, 0.0), stiffness=(0.0, 0.0, 1e5),
                        free_offset=(0.0, 0.0, 1.0))
    r = run(b.build(), 0.05, method="rk4", dt=1e-3, output_rate_hz=100.0)
    print(repr(float(r.channels["mass_z_m"].iloc[-1])))
""")


@pytest.mark.slow
def test_engine_result_follows_an_edit_of_an_inlined_module_without_cleaning_the_cache(tmp_path):
    """Copy the package, run, double the spring law in the element module (inlined by rhs.py), run again.

    With Numba's own stamp only, the second run would load rhs/integrate_rk4 from the cache (their files are
    unchanged) and print the old number.
    """
    tree = tmp_path / "tree"
    shutil.copytree(ROOT, tree / "workbench", ignore=shutil.ignore_patterns("__pycache__"))
    env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    env.pop("NUMBA_DISABLE_JIT", None)

    def result():
        out = subprocess.run([sys.executable, "-c", _RUN], env=env, cwd=tmp_path, capture_output=True, text=True,
                             timeout=900)
        assert out.returncode == 0, out.stderr[-2000:]
        return float(out.stdout.strip().splitlines()[-1])

    first = result()
    assert result() == first  # the warm cache gives the same number
    element = tree / "workbench" / "solve" / "elements" / "spring_damper.py"
    src = element.read_text()
    assert src.count("fel = k * u") == 1
    element.write_text(src.replace("fel = k * u", "fel = 2.0 * k * u"))
    edited = result()
    # the mass starts at the spring's free length and sinks under gravity: a doubled spring stops it higher
    assert edited > first + 1e-6
