"""A Numba cache that cannot serve stale machine code: every compiled function is keyed on the hot-path signature.

Numba's ``cache=True`` keys a cached function on its own source file only
(numba/numba#1833). A compiled function inlines what it calls: the engine's
``rhs`` inlines every element module, the creep and Hertz laws, the contact
tables, the track alignment and the generated kernels. Editing one of those
files, or regenerating a kernel, would leave the old machine code running
with no diff anywhere.

Here every compiled function of the workbench carries, next to Numba's own
stamp of its file, the **hot-path signature**: a SHA-256 over the contents of

* every workbench module that defines compiled code (``numba.njit`` or the
  engine's ``@hot``), and every workbench module those import, transitively
  (:data:`HOT_PATH_SOURCES`, found from the import statements when this
  module is imported: about 10 ms, no module is executed), and
* every generated kernel (``workbench/kernels/generated/*.py``, which the
  registry imports by name at run time),

plus the Numba and Python versions. The cache entries of the workbench live in
a folder named by the signature inside Numba's usual cache folder (whatever
``NUMBA_CACHE_DIR`` is set to); entries of another signature are never read
and are deleted when the new folder is first used, before anything compiles
there, and each entry's stamp carries the signature too. Nothing stale can
load, and no manual ``make clean-cache`` is needed.

The hook is a cache locator placed first in Numba's list; it answers for
files inside this package, and for a cached function elsewhere (a test, a
benchmark, a user's script) whose globals refer to compiled workbench code, since
that function inlines the workbench too; it wraps the locator Numba would have
chosen, so other packages' caches are untouched. It is installed by ``workbench/__init__``
before any workbench module is compiled or loaded.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path

import numba
from numba.core import caching as _caching

PACKAGE_ROOT = Path(__file__).resolve().parent
_FROM = re.compile(rb"^[ \t]*from[ \t]+(\.+[\w.]*|workbench(?:\.[\w.]+)?)[ \t]+import[ \t]+(\([^)]*\)|[^\n#]+)",
                   re.MULTILINE)
_IMPORT = re.compile(rb"^[ \t]*import[ \t]+(workbench(?:\.[\w.]+)?)", re.MULTILINE)


def _module_map() -> dict:
    """Dotted module name -> source file, for every module and package of the workbench."""
    out = {}
    for path in PACKAGE_ROOT.rglob("*.py"):
        rel = path.relative_to(PACKAGE_ROOT).with_suffix("")
        parts = ["workbench", *rel.parts]
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def imported_modules(dotted: str, path: Path, source: bytes, modules: dict) -> set[Path]:
    """Workbench source files a module imports (any import statement, at module level or inside a function).

    ``dotted`` is the module's name and ``modules`` the map of :func:`_module_map`.
    ``from pkg import name`` counts ``pkg/name.py`` when it is a module, else
    ``pkg``; the packages on the way are counted too (importing a submodule
    runs them).
    """
    package = dotted if path.name == "__init__.py" else dotted.rpartition(".")[0]
    found = set()

    def add(target):
        parts = target.split(".")
        for k in range(1, len(parts) + 1):
            f = modules.get(".".join(parts[:k]))
            if f is not None:
                found.add(f)

    for m in _FROM.finditer(source):
        target = m.group(1).decode()
        if target.startswith("."):
            dots = len(target) - len(target.lstrip("."))
            base = package.split(".")
            base = base[:len(base) - (dots - 1)] if dots > 1 else base
            target = ".".join(base + ([target.lstrip(".")] if target.lstrip(".") else []))
        add(target)
        names = re.sub(r"#[^\n]*", "", m.group(2).decode()).strip("() \t\n")
        for name in names.split(","):
            name = name.split(" as ")[0].strip()
            if name and f"{target}.{name}" in modules:
                add(f"{target}.{name}")
    for m in _IMPORT.finditer(source):
        add(m.group(1).decode())
    return found


def _hot_path_sources() -> tuple[Path, ...]:
    """Every workbench module with compiled code, what those import (transitively), and the generated kernels."""
    modules = _module_map()
    names = {p: d for d, p in modules.items()}
    sources = {p: p.read_bytes() for p in names}
    todo = [p for p, src in sources.items() if b"njit(" in src or b"@hot" in src]
    todo += [p for p in sources if p.parent.name == "generated" and p.parent.parent.name == "kernels"]
    seen = set()
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        todo.extend(f for f in imported_modules(names[p], p, sources[p], modules) if f not in seen)
    return tuple(sorted(seen))


def _signature(files) -> str:
    h = hashlib.sha256()
    h.update(f"numba {numba.__version__} python {sys.version_info[:3]}\n".encode())
    for f in files:
        h.update(str(f.relative_to(PACKAGE_ROOT)).encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()


#: the source files whose contents key every compiled function of the workbench
HOT_PATH_SOURCES = _hot_path_sources()
#: SHA-256 over HOT_PATH_SOURCES (and the Numba and Python versions)
HOT_PATH_SIGNATURE = _signature(HOT_PATH_SOURCES)
_FOLDER_PREFIX = "workbench-"
#: the folder, inside Numba's cache folder of each source directory, that holds this signature's entries
CACHE_FOLDER = _FOLDER_PREFIX + HOT_PATH_SIGNATURE[:16]


def _inside(py_file) -> bool:
    try:
        return Path(py_file).resolve().is_relative_to(PACKAGE_ROOT)
    except (OSError, ValueError, TypeError):
        return False


def _global_names(code) -> set:
    names = set(code.co_names)
    for const in code.co_consts:
        if hasattr(const, "co_names"):
            names |= _global_names(const)
    return names


def references_workbench(py_func) -> bool:
    """Whether a function outside the package calls compiled workbench code (a test's or a benchmark's loop
    over the engine's right-hand side): a global it names is a workbench module or compiled workbench
    function."""
    glob = getattr(py_func, "__globals__", {})
    code = getattr(py_func, "__code__", None)
    values = [glob.get(name) for name in (_global_names(code) if code is not None else ())]
    for cell in getattr(py_func, "__closure__", None) or ():
        try:
            values.append(cell.cell_contents)
        except ValueError:   # an empty cell
            pass
    for value in values:
        if isinstance(value, type(sys)):
            if value.__name__ == "workbench" or value.__name__.startswith("workbench."):
                return True
            continue
        inner = getattr(value, "py_func", None)
        if inner is not None and _inside(getattr(getattr(inner, "__code__", None), "co_filename", "")):
            return True
    return False


class SignedLocator(_caching._CacheLocator):
    """Numba cache locator for workbench files: Numba's own locator, in a folder named by the signature.

    Entries compiled under another signature live in sibling folders; they are never read (Numba unpickles
    an index before it compares stamps, so a stale index that names a moved class would fail, not miss) and
    are deleted when this folder is first used. The stamp carries the signature as well.
    """

    _fallbacks = ()   # Numba's locator classes, set by install()
    _pruned: set = set()

    def __init__(self, inner):
        self._inner = inner
        self._py_file = inner._py_file if hasattr(inner, "_py_file") else ""
        self._path = os.path.join(inner.get_cache_path(), CACHE_FOLDER)

    def ensure_cache_path(self):
        os.makedirs(self._path, exist_ok=True)
        tempfile.TemporaryFile(dir=self._path).close()   # writable, as Numba checks
        parent = os.path.dirname(self._path)
        if parent not in self._pruned:
            self._pruned.add(parent)
            for entry in os.listdir(parent):
                path = os.path.join(parent, entry)
                if entry.startswith(_FOLDER_PREFIX) and entry != CACHE_FOLDER:
                    shutil.rmtree(path, ignore_errors=True)
                elif entry.endswith((".nbi", ".nbc")):   # unsigned entries of a workbench before the signature
                    try:
                        os.remove(path)
                    except OSError:
                        pass

    def get_cache_path(self):
        return self._path

    def get_source_stamp(self):
        return self._inner.get_source_stamp(), HOT_PATH_SIGNATURE

    def get_disambiguator(self):
        return self._inner.get_disambiguator()

    @classmethod
    def from_function(cls, py_func, py_file):
        if not (_inside(py_file) or references_workbench(py_func)):
            return None
        for fallback in cls._fallbacks:
            inner = fallback.from_function(py_func, py_file)
            if inner is not None:
                return cls(inner)
        return None


def install() -> None:
    """Put :class:`SignedLocator` first in Numba's locator list (idempotent)."""
    impl = getattr(_caching, "CacheImpl", None) or getattr(_caching, "_CacheImpl", None)
    classes = getattr(impl, "_locator_classes", None)
    if not isinstance(classes, list):
        raise RuntimeError(f"numba {numba.__version__}: no CacheImpl._locator_classes to key the workbench's cache "
                           "on its hot-path signature; use the numba version pinned in constraints.txt")
    if os.environ.get("NUMBA_CACHE_LOCATOR_CLASSES"):
        raise RuntimeError("NUMBA_CACHE_LOCATOR_CLASSES is set: it would bypass the workbench's signed cache "
                           "(stale compiled code could run); unset it")
    if SignedLocator not in classes:
        SignedLocator._fallbacks = tuple(classes)
        classes.insert(0, SignedLocator)
