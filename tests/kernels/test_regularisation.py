"""The engine and the reference evaluation of the couplers regularise line lengths with the same eps."""

from workbench.coupling import evaluate
from workbench.kernels.regularisation import EPS_LENGTH
from workbench.solve import layout


def test_every_line_element_uses_the_one_length_regularisation():
    # coupling.evaluate imports it; the engine's copy in solve.layout must equal it until it imports it too
    assert evaluate.EPS_LENGTH is EPS_LENGTH
    assert layout.EPS_LENGTH == EPS_LENGTH == 1e-9
