"""Registry of the generated kernels.

``get("beam_stiffness")`` returns a :class:`Kernel` with the compiled function,
its input, parameter and output names, units and the derivation that produced
it. Kernels are plain ``numba.njit`` functions: call ``kernel.function`` from
compiled code, or the :class:`Kernel` itself from Python (which allocates the
array outputs for you).
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from . import generated as _generated


@dataclass(frozen=True)
class Kernel:
    name: str
    function: object
    inputs: tuple
    params: tuple
    array_outputs: dict
    returns: tuple
    units: dict
    doc: str
    source: str

    def parameter_values(self, *records, **given) -> tuple:
        """The kernel's parameters in its order, by name: from ``given``, else the first record with that attribute.

        Records (frozen dataclasses) name their attributes after the kernel's symbols, so no positional
        list of parameters is kept by hand anywhere (``Kernel.params`` is the one order).
        """
        values = []
        for p in self.params:
            if p in given:
                values.append(float(given[p]))
                continue
            holder = next((r for r in records if hasattr(r, p)), None)
            if holder is None:
                raise KeyError(f"{self.name}: no value for parameter {p!r} (records: "
                               f"{', '.join(type(r).__name__ for r in records) or 'none'}; given: {sorted(given)})")
            values.append(float(getattr(holder, p)))
        return tuple(values)

    def __call__(self, *args):
        """Call from Python; array outputs are allocated and returned after any scalars."""
        expected = len(self.inputs) + len(self.params)
        if len(args) != expected:
            raise TypeError(
                f"{self.name} takes {expected} arguments ({', '.join(self.inputs + self.params)}), got {len(args)}"
            )
        outs = [np.zeros(shape) for shape in self.array_outputs.values()]
        result = self.function(*[float(a) for a in args], *outs)
        if not outs:
            return result
        if result is None:
            return outs[0] if len(outs) == 1 else tuple(outs)
        scalars = result if isinstance(result, tuple) else (result,)
        return (*scalars, *outs)


@lru_cache(maxsize=1)
def _table() -> dict:
    table = {}
    for info in sorted(pkgutil.iter_modules(_generated.__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{_generated.__name__}.{info.name}")
        for name, meta in getattr(module, "KERNELS", {}).items():
            if name in table:
                raise RuntimeError(f"kernel {name!r} is generated twice ({table[name].source}, {meta['source']})")
            table[name] = Kernel(name=name, **meta)
    return table


def names() -> list[str]:
    """Names of all generated kernels, sorted."""
    return sorted(_table())


def get(name: str) -> Kernel:
    """The kernel called ``name``; KeyError listing the known names otherwise."""
    try:
        return _table()[name]
    except KeyError:
        raise KeyError(f"no generated kernel {name!r}; known kernels: {', '.join(names())}") from None
