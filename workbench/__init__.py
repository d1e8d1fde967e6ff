"""Railway derailment dynamics workbench.

Layers (data flows one way, a lower layer never imports a higher one)::

    params      load and validate parameter sets, with provenance
    kernels     SymPy-generated Numba kernels, reached through kernels.get(name)
    fem         assembly of structural element matrices (beams, plates, supports)
    track, contact, vehicle, coupling, devices, failures   (model layers)
    solve       compiled integrator, events, output channels
    criteria, studies, cli

SI units inside (m, s, kg, N, rad); x forward along the track, y to the left,
z up. See ``../shared/DESIGN.md`` for the full picture.
"""

__version__ = "0.1.0"

# before any workbench module compiles or loads compiled code: key Numba's cache on the hot-path signature
from . import compile_cache as _compile_cache  # noqa: E402

_compile_cache.install()
