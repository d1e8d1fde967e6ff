"""Regularisation constants passed as ``eps`` to the generated kernels and the engine's line elements.

They live here, beside the kernel registry, because every layer that calls a
kernel imports :mod:`workbench.kernels` and nothing else in the workbench: the
engine (``workbench.solve``) and the reference evaluation of the couplers
(``workbench.coupling.evaluate``) must pass the same value so that they agree,
and ``solve`` imports ``coupling``, so the value cannot live in either.
"""

#: [m] regularises the length |P2 - P1| of a line element as sqrt(|P2 - P1|^2 + eps^2) (screw coupler, centre
#: coupler, drawbar, articulation damper, traction rod); far below any physical hook, pivot or rod distance
EPS_LENGTH = 1e-9
