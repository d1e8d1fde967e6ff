"""The one compile decorator of the engine's hot path.

``@hot`` is ``numba.njit(cache=True, _nrt=False, error_model="numpy")``:

* ``_nrt=False`` compiles without Numba's reference-counting runtime. With
  it, every array argument of a compiled call and every sub-array view gets
  an atomic incref/decref pair, which Numba's pruning pass does not remove
  in loops; measured on the development machine (2-core x86_64 VM) a pair
  costs 15-20 ns, so an element loop spent more time counting references
  than computing forces (10 bumpstops: 1380 ns with NRT, 450 ns without).
  Nothing in the hot path allocates: every array is allocated once per run
  in Python and passed in, which is also what "no allocation per step"
  asks. A function compiled this way cannot create arrays (Numba refuses
  at compile time), so the rule is enforced, not only stated.
  (``_nrt`` is Numba's target option for this, used by Numba's own test
  suite; should it ever go, this line is the only place to change.)
* ``error_model="numpy"``: a division by zero gives inf/NaN instead of a
  Python exception, so a blow-up surfaces as a non-finite state that the
  integrator's divergence check reports with names, rather than as a bare
  ZeroDivisionError from inside compiled code.
* ``cache=True``: compiled once per machine into ``NUMBA_CACHE_DIR``.
"""

from __future__ import annotations

import numba

hot = numba.njit(cache=True, _nrt=False, error_model="numpy")

inline = numba.njit(cache=True, _nrt=False, error_model="numpy", inline="always")
"""``@hot`` for small helpers that return many values (the attachment geometry as a tuple): inlined into the
caller at Numba IR level, so the values stay in registers. Measured (benchmarks/bench546.py): the spring loop
on a 24-value tuple from a separately compiled helper ran 1.5x slower than on shared scratch rows; inlined,
it is faster than both."""
