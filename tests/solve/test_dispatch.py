"""The generated engine dispatch: current, deterministic, hand edits caught; element contracts; a toy element type.

The toy test adds an element type the documented way, as one module and one
entry in ``ELEMENT_TYPES``, regenerates the dispatch and runs it, in a copy of
the package; its result is checked against the closed-form oscillator.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from workbench import coupling, kernels
from workbench.solve import SystemBuilder, codegen
from workbench.solve.elements import ELEMENT_TYPES
from workbench.solve.elements import buffer_pair, centre_coupler, drawbar, overturning_coupler, screw_coupler
from workbench.solve.generated import dispatch

ROOT = Path(codegen.__file__).resolve().parents[1]


def test_committed_dispatch_equals_what_the_element_types_produce():
    assert codegen.check(fast=True) == []
    assert codegen.check() == []


def test_dispatch_is_deterministic():
    assert codegen.render(ELEMENT_TYPES) == codegen.render(ELEMENT_TYPES)


def test_check_catches_a_hand_edit_and_a_stale_header(tmp_path):
    copy = tmp_path / "dispatch.py"
    text = codegen.GENERATED.read_text()
    copy.write_text(text.replace("    energy += e\n", "    energy += 2.0 * e\n", 1))
    assert any("content differs" in p for p in codegen.check(path=copy))
    lines = text.splitlines(keepends=True)
    lines[2] = codegen.HASH_PREFIX + "0" * 64 + "\n"
    copy.write_text("".join(lines))
    assert any("header hash" in p for p in codegen.check(path=copy, fast=True))
    assert codegen.check(path=tmp_path / "missing.py")[0].endswith("missing (run python -m derivations dispatch)")


def test_dispatch_follows_the_list_of_element_types():
    assert dispatch.ELEMENT_KEYS == tuple(t.key for t in ELEMENT_TYPES)
    for t in ELEMENT_TYPES:
        assert f"{t.key}_i" in dispatch.SystemArrays._fields and f"{t.key}_f" in dispatch.SystemArrays._fields
        for name, _annotation, _comment in t.system_arrays:
            assert name in dispatch.SystemArrays._fields
        for name, _annotation, _comment in t.work_arrays:
            assert name in dispatch.Work._fields


def test_a_field_declared_differently_by_two_types_is_refused():
    from dataclasses import replace

    a, b = ELEMENT_TYPES[0], ELEMENT_TYPES[1]
    a2 = replace(a, work_arrays=(("shared", "np.ndarray", "one"),))
    b2 = replace(b, work_arrays=(("shared", "np.ndarray", "two"),))
    with pytest.raises(ValueError, match="'shared' is declared differently"):
        codegen.render((a2, b2))
    with pytest.raises(ValueError, match="not a field of Work"):
        codegen.render((replace(a, evaluate_args=("W.nothing",)),))


@pytest.mark.parametrize("module, kernel", [
    (buffer_pair, "buffer_pair_flat_convex_force"), (overturning_coupler, "overturning_coupler_force"),
    (drawbar, "drawbar_force"), (drawbar, "coupler_pair_force"), (centre_coupler, "centre_coupler_force"),
    (screw_coupler, "screw_coupler_force")])
def test_kernel_parameters_are_float_columns_of_the_same_name(module, kernel):
    # L0 is the common column L0[0] (free length), eps the engine's EPS_LENGTH; the centre coupler's draw gear
    # has no slack
    skip = {"L0", "eps"} | ({"g"} if module is centre_coupler else set())
    for p in kernels.get(kernel).params:
        if p not in skip:
            assert p in module.FLOATS.names, f"{module.__name__}: kernel parameter {p!r} has no column"


def test_rows_hold_the_records_kernel_parameters_by_name():
    cs = coupling.load("etr500_screw_coupling")
    oc = coupling.load("overturning_coupler")
    b = SystemBuilder()
    b.add_body("a", 4e4, (1e5, 1e6, 1e6), r0=(0.0, 0.0, 1.8))
    b.add_body("c", 4e4, (1e5, 1e6, 1e6), r0=(-26.0, 0.0, 1.8))
    b.add_buffer_pair("bp", "a", (-13.0, 0.875, -0.7), "c", (13.0, 0.875, -0.7), pair=cs.pair("left"))
    b.add_overturning_coupler("oc", "a", (-13.0, 0.0, -0.7), "c", (13.0, 0.0, -0.7), coupler=oc)
    system = b.build()
    row = system.arrays.bp_f[system.elements["bp"].row]
    pair = cs.pair("left")
    force = kernels.get(pair.kernel_names[1])
    assert tuple(row[buffer_pair.FLOATS[p]] for p in force.params) == force.parameter_values(pair)
    row = system.arrays.oc_f[system.elements["oc"].row]
    force = kernels.get("overturning_coupler_force")
    assert tuple(row[overturning_coupler.FLOATS[p]] for p in force.params) == force.parameter_values(oc)


def test_parameter_values_name_what_is_missing():
    with pytest.raises(KeyError, match="no value for parameter 'L1'"):
        kernels.get("buffer_pair_flat_convex_force").parameter_values(object())


_TOY = textwrap.dedent('''
    """Toy element type: a linear spring along element axis z (global frame) between two points."""

    from .._jit import hot
    from ..element_type import ElementType, float_columns, int_columns
    from ..kinematics import apply_frame_force_local, attach_local, axis_column, axis_deflection
    from ..layout import OUT

    INTS = int_columns()
    FLOATS = float_columns(k=1)   # stiffness [N/m]
    K = FLOATS["k"]
    TYPE = ElementType("toy_spring", "ts", __name__, INTS, FLOATS, ("force_N",), parameters={"k": K})


    @hot
    def evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout):
        energy = 0.0
        work = 0.0
        for e in range(it.shape[0]):
            (pix, piy, piz, vix, viy, viz, pjx, pjy, pjz, vjx, vjy, vjz, wx, wy, wz,
             e00, e01, e02, e10, e11, e12, e20, e21, e22) = attach_local(it, ft, e, kin, R, TT)
            ex, ey, ez = axis_column(2, e00, e01, e02, e10, e11, e12, e20, e21, e22)
            u, _ = axis_deflection(ft, e, 2, ex, ey, ez, pix, piy, piz, vix, viy, viz, pjx, pjy, pjz,
                                   vjx, vjy, vjz, wx, wy, wz)
            f = ft[e, K] * u
            energy += 0.5 * ft[e, K] * u * u
            eout[it[e, OUT]] = f
            work += apply_frame_force_local(it, e, kin, ex * f, ey * f, ez * f, pix, piy, piz, vix, viy, viz,
                                            pjx, pjy, pjz, wx, wy, wz)
        return energy, 0.0, work


    def add(builder, name, body_i, point_i, body_j, point_j, *, k, free_length):
        row = builder.new_row(TYPE, name, body_i, point_i, body_j, point_j, frame="global")
        row["k"] = k
        row["L0"] = (0.0, 0.0, free_length)
        return builder.append_row(row)
''')

_TOY_RUN = textwrap.dedent('''
    from workbench.solve import SystemBuilder, codegen, run
    from workbench.solve.elements import toy_spring
    b = SystemBuilder()
    b.add_body("mass", 100.0, (1.0, 1.0, 1.0), r0=(0.0, 0.0, 1.0))
    toy_spring.add(b, "toy", "ground", (0.0, 0.0, 0.0), "mass", (0.0, 0.0, 0.0), k=1e5, free_length=1.0)
    r = run(b.build(), 0.5, method="rk4", dt=1e-3, output_rate_hz=10.0)
    c = r.channels
    print(repr((float(c["mass_z_m"].iloc[-1]), float(c["toy_force_N"].iloc[-1]),
                float(c["energy_balance_J"].max() - c["energy_balance_J"].min()))))
''')


@pytest.mark.slow
def test_a_toy_element_type_added_as_one_module_and_one_entry_runs(tmp_path):
    tree = tmp_path / "tree"
    shutil.copytree(ROOT, tree / "workbench", ignore=shutil.ignore_patterns("__pycache__"))
    elements = tree / "workbench" / "solve" / "elements"
    (elements / "toy_spring.py").write_text(_TOY)
    init = elements / "__init__.py"
    src = init.read_text()
    assert src.count("OBSTACLE, FRICTION)") == 1
    init.write_text(src.replace("from . import (", "from . import toy_spring\nfrom . import (", 1)
                    .replace("OBSTACLE, FRICTION)", "OBSTACLE, toy_spring.TYPE, FRICTION)"))
    env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_CACHE_DIR=str(tmp_path / "cache"))

    def python(code):
        out = subprocess.run([sys.executable, "-c", code], env=env, cwd=tmp_path, capture_output=True, text=True,
                             timeout=1200)
        assert out.returncode == 0, out.stderr[-3000:]
        return out.stdout.strip().splitlines()[-1]

    assert python("from workbench.solve import codegen; print(codegen.write())") == "True"
    assert "toy_spring.evaluate" in (tree / "workbench" / "solve" / "generated" / "dispatch.py").read_text()
    z, force, drift = eval(python(_TOY_RUN))
    # m z'' = -k (z - 1) - m g from rest at z = 1: z = 1 - (m g / k) (1 - cos(w t)), w = sqrt(k / m)
    m, k, g0 = 100.0, 1e5, 9.80665
    w = math.sqrt(k / m)
    exact = 1.0 - m * g0 / k * (1.0 - math.cos(w * 0.5))
    # RK4 at w dt = 0.032: phase error ~ (w dt)^4 w t / 120 ~ 1e-7 rad, far below 1e-6 of the 9.8 mm amplitude
    assert z == pytest.approx(exact, abs=1e-8)
    assert force == pytest.approx(k * (z - 1.0), rel=1e-12)
    assert drift < 1e-6   # J; the undamped oscillator conserves its energy (RK4 error ~ 1e-9 J here)
