"""Engine code generated from the element types by :mod:`workbench.solve.codegen` (committed, drift-checked)."""
