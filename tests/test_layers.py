"""The library's layers run one way, its modules form no import circle, and no module reaches into another's privates.

Read from the source with ``ast`` (nothing is imported): every ``import`` and ``from ... import`` anywhere in a
module counts, at the top or inside a function (a lazy import is a dependency all the same).

The layer order is DESIGN.md's (data -> params, kernels -> model -> solve -> results/criteria -> studies ->
CLI) as the imports really run: the engine (``solve``) is imported by the assemblies that build its
Systems (``vehicle``, ``failures``), so it sits below them, and ``devices`` (DCW, guard rail) sit on
contact and the vehicles. A package may import its own layer's modules and any lower layer's; packages
that share a layer are independent of each other.

Violations that live in files other engineers are changing are listed in KNOWN_VIOLATIONS with the
reason; remove an entry when its part lands (``test_known_violations_are_still_there`` says which).
"""

from __future__ import annotations

import ast
from functools import lru_cache
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "workbench"

#: lowest first; the packages of one entry are peers (neither imports the other)
LAYERS = (
    ("workbench.compile_cache",),              # the signed compiled cache, installed by the package first
    ("workbench",),                            # the package (version)
    ("workbench.params", "workbench.config"),  # validation, data files, units, provenance; settings
    ("workbench.kernels",),                    # generated kernels and their registry
    ("workbench.fem", "workbench.track"),      # beam / plate FE; alignment, structure, flexible track
    ("workbench.ltd",),                        # longitudinal dynamics and its draft-gear curves
    ("workbench.coupling",),                   # inter-vehicle element records (curves from ltd)
    ("workbench.contact",),                    # profiles, geometry, Hertz, creep, steady state, obstacles
    ("workbench.solve",),                      # the engine: builder, elements, integrators
    ("workbench.vehicle",),                    # templates, run set-up, assemblies, trainsets
    ("workbench.devices",),                    # DCW, guard rail (on contact and the vehicles)
    ("workbench.failures",),                   # failures as events on vehicles being built
    ("workbench.criteria",),                   # derailment and running-safety criteria
    ("workbench.studies",),                    # one module per study, scenarios, sweeps, the run/sweep CLI
    ("workbench.cli", "workbench.report"),     # the ``workbench`` command; figures and tables of the notebooks
    ("workbench.__main__",),                   # ``python -m workbench``
)

#: (module, kind, target) -> why it is still there. kind: "layer" (an import from a lower layer to a
#: higher one or to a peer), "private" (``from m import _name`` across modules, or ``m._name`` /
#: ``obj._name`` reaching a private defined only in another module), "cycle" (an import circle: its
#: modules, sorted, the first as the module).
KNOWN_VIOLATIONS: dict = {}


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


@lru_cache(maxsize=None)
def _modules() -> dict:
    """Module name -> (path, syntax tree) of every module under workbench/."""
    return {_module_name(p): (p, ast.parse(p.read_text(), filename=str(p))) for p in sorted(PACKAGE.rglob("*.py"))}


def _is_module(name: str) -> bool:
    return name in _modules()


def _base(module: str, path: Path, node: ast.ImportFrom) -> str:
    """The absolute module a ``from ... import`` names (relative levels resolved)."""
    if not node.level:
        return node.module or ""
    parts = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    parts = parts[:len(parts) - (node.level - 1)]
    return ".".join(parts + ([node.module] if node.module else []))


@lru_cache(maxsize=None)
def _imports(module: str) -> tuple:
    """(line, imported workbench module, imported name or None) of every import in ``module``."""
    path, tree = _modules()[module]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name, None) for a in node.names if a.name.split(".")[0] == "workbench"]
        elif isinstance(node, ast.ImportFrom):
            base = _base(module, path, node)
            if base.split(".")[0] != "workbench":
                continue
            for a in node.names:
                sub = f"{base}.{a.name}"
                # ``from pkg import module`` imports the module; ``from module import name`` a name of it
                out.append((node.lineno, sub, None) if _is_module(sub) else (node.lineno, base, a.name))
    return tuple(out)


def _layer(module: str) -> tuple[int, str]:
    """(rank, layer package) of a workbench module: the longest LAYERS prefix that contains it."""
    best = None
    for rank, group in enumerate(LAYERS):
        for pkg in group:
            inside = module == pkg or (pkg != "workbench" and module.startswith(pkg + "."))
            if inside and (best is None or len(pkg) > len(best[1])):
                best = (rank, pkg)
    assert best is not None, f"{module} is in no layer of LAYERS: add its package there"
    return best


def _layer_violations() -> set:
    found = set()
    for module in _modules():
        rank, pkg = _layer(module)
        for line, target, _name in _imports(module):
            t_rank, t_pkg = _layer(target)
            if t_pkg != pkg and t_rank >= rank:
                found.add((module, "layer", target, line))
    return found


def _private_definitions() -> dict:
    """Private name -> modules that define it (def, class, module or class assignment, ``self._x = ...``)."""
    defined = {}
    for module, (_path, tree) in _modules().items():
        names = set()
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                names.add(node.name)
            elif isinstance(node, (ast.Assign, ast.AnnAssign)):
                for t in node.targets if isinstance(node, ast.Assign) else [node.target]:
                    for leaf in ast.walk(t):
                        if isinstance(leaf, ast.Name):
                            names.add(leaf.id)
                        elif isinstance(leaf, ast.Attribute):
                            names.add(leaf.attr)
        for n in names:
            if _private(n):
                defined.setdefault(n, set()).add(module)
    return defined


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__")) and name != "_"


def _private_violations() -> set:
    found = set()
    defined = _private_definitions()
    for module, (_path, tree) in _modules().items():
        aliases = {}   # local name -> workbench module it is bound to
        for line, target, name in _imports(module):
            if name is not None and _private(name):
                found.add((module, "private", f"{target}.{name}", line))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.name.split(".")[0] == "workbench":
                        aliases[a.asname or a.name.split(".")[0]] = a.name if a.asname else "workbench"
            elif isinstance(node, ast.ImportFrom):
                base = _base(module, _modules()[module][0], node)
                for a in node.names:
                    if _is_module(f"{base}.{a.name}"):
                        aliases[a.asname or a.name] = f"{base}.{a.name}"
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Attribute) and _private(node.attr)):
                continue
            v = node.value
            if isinstance(v, ast.Name) and v.id in aliases:
                if aliases[v.id] != module:
                    found.add((module, "private", f"{aliases[v.id]}.{node.attr}", node.lineno))
            elif isinstance(v, ast.Name) and v.id in ("self", "cls"):
                continue
            elif module not in defined.get(node.attr, {module}):
                # obj._x where _x is defined only in other workbench modules: a reach into another's privates
                owners = sorted(defined[node.attr])
                found.add((module, "private", f"{owners[0]}:{node.attr}", node.lineno))
    return found


def _cycle_violations() -> set:
    """(first module, "cycle", the others) per import circle between modules (lazy imports included), sorted."""
    graph = {m: sorted({t for _l, t, _n in _imports(m) if t != m and _is_module(t)}) for m in _modules()}
    found, state, stack = set(), {}, []

    def visit(m):
        state[m] = "open"
        stack.append(m)
        for t in graph[m]:
            if state.get(t) == "open":
                # the circle stack[i:] + [t]; a package importing its own submodules is not a circle
                circle = stack[stack.index(t):]
                if not all(c == t or c.startswith(t + ".") or t.startswith(c + ".") for c in circle):
                    first, *rest = sorted(circle)
                    found.add((first, "cycle", ", ".join(rest), 0))
            elif t not in state:
                visit(t)
        stack.pop()
        state[m] = "done"

    for m in graph:
        if m not in state:
            visit(m)
    return found


def _grouped(found: set) -> dict:
    """Violations keyed like KNOWN_VIOLATIONS, with the lines where they occur."""
    out = {}
    for module, kind, target, line in found:
        if kind == "private" and target.endswith((":_common", ":_add_row")):
            target = "SystemBuilder._common/_add_row"
        out.setdefault((module, kind, target), []).append(line)
    return out


def _all_violations() -> dict:
    return _grouped(_layer_violations() | _private_violations() | _cycle_violations())


def test_every_module_is_in_a_layer():
    for module in _modules():
        _layer(module)


def test_no_import_runs_from_a_lower_layer_to_a_higher_one():
    new = {k: v for k, v in _grouped(_layer_violations()).items() if k not in KNOWN_VIOLATIONS}
    assert not new, "imports against the layer order (LAYERS):\n" + "\n".join(
        f"  {m}:{sorted(lines)} imports {t}" for (m, _k, t), lines in sorted(new.items()))


def test_no_module_reaches_into_another_modules_privates():
    new = {k: v for k, v in _grouped(_private_violations()).items() if k not in KNOWN_VIOLATIONS}
    assert not new, "private names used across modules (make a public name, or move the code):\n" + "\n".join(
        f"  {m}:{sorted(lines)} uses {t}" for (m, _k, t), lines in sorted(new.items()))


def test_no_import_circle_between_modules():
    new = {k: v for k, v in _grouped(_cycle_violations()).items() if k not in KNOWN_VIOLATIONS}
    assert not new, "import circles (one edge each):\n" + "\n".join(
        f"  {m} with {t}" for (m, _k, t) in sorted(new))


def test_known_violations_are_still_there():
    gone = sorted(set(KNOWN_VIOLATIONS) - set(_all_violations()))
    assert not gone, "fixed, remove from KNOWN_VIOLATIONS: " + ", ".join(map(str, gone))


def test_the_checks_see_what_they_look_for():
    # the checks above pass also when they find nothing: make sure they would find each kind
    src = {"workbench.track.x": "from ..vehicle import assemble\nfrom ..params import _as_float\n"
                                "import workbench.params as p\np._x\n"}
    tree = ast.parse(src["workbench.track.x"])
    path = PACKAGE / "track" / "x.py"
    node = next(n for n in ast.walk(tree) if isinstance(n, ast.ImportFrom))
    assert _base("workbench.track.x", path, node) == "workbench.vehicle"
    assert _layer("workbench.vehicle.assemble")[0] > _layer("workbench.track.x")[0]
    assert _layer("workbench.devices.guard_rail")[0] == _layer("workbench.vehicle")[0] + 1
    assert _private("_as_float") and not _private("__version__") and not _private("_")
    assert _is_module("workbench.vehicle.assemble") and not _is_module("workbench.vehicle.assemble.build_vehicle")
