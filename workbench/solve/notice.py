"""A line on stderr while the compiled engine is being built on first use, so a first run does not look hung.

Numba compiles the engine (the element loops, the right-hand side, the integrators) the first time a run
needs it on a machine, and caches it in ``NUMBA_CACHE_DIR`` for every later process. A cold first run on
the 2-core development machine takes tens of seconds of compiling; a warm one loads the cache in well
under a second. :func:`compiling` wraps a call that may compile: if it has not returned after
``DELAY_S`` seconds, one line says what is happening, and a second line how long it took. Nothing is
printed for a warm start. ``WORKBENCH_QUIET=1`` silences both lines.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from contextlib import contextmanager

DELAY_S = 2.0


def first_call(dispatcher) -> bool:
    """True while a compiled function has no machine code in this process yet (its next call compiles or
    loads it from the cache)."""
    return not getattr(dispatcher, "overloads", None)


@contextmanager
def compiling(what: str):
    """Say on stderr, after DELAY_S s, that ``what`` is compiling; on exit, how long it took."""
    if os.environ.get("WORKBENCH_QUIET"):
        yield
        return
    t0 = time.perf_counter()
    said = threading.Event()

    def notice():
        said.set()
        print(f"workbench: compiling {what} (first use on this machine; cached for later runs in "
              f"{os.environ.get('NUMBA_CACHE_DIR') or 'the __pycache__ folders'}) ...", file=sys.stderr,
              flush=True)

    timer = threading.Timer(DELAY_S, notice)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
        if said.is_set():
            print(f"workbench: {what} ready after {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)
