"""The engine and the reference evaluation of the couplers regularise line lengths with the same eps."""

from workbench.coupling import evaluate
from workbench.kernels.regularisation import EPS_LENGTH
from workbench.solve import layout
from workbench.solve.elements import _pair


def test_every_line_element_uses_the_one_length_regularisation():
    # coupling.evaluate imports it; the two copies in solve (layout, elements/_pair) must equal it until they go
    assert evaluate.EPS_LENGTH is EPS_LENGTH
    assert layout.EPS_LENGTH == _pair.EPS_LENGTH == EPS_LENGTH == 1e-9
