"""data/couplers: every file loads with provenance, the tables equal make_curves.py, the paper numbers are there."""

import importlib.util
import math

import numpy as np
import pytest

from workbench import coupling
from workbench.coupling import CouplingDataError
from workbench.params import ParameterError, data_path

DATA = data_path("couplers")


def _make_curves():
    spec = importlib.util.spec_from_file_location("make_curves", DATA / "make_curves.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _mm_kN(points):
    p = np.asarray(points, dtype=float)
    return p[:, 0] * 1e-3, p[:, 1] * 1e3


def test_every_coupling_file_loads_into_its_record():
    kinds = {"etr500_screw_coupling": coupling.ScrewCouplingSet, "x2000_centre_coupler": coupling.CentreCoupler,
             "overturning_coupler": coupling.OverturningCoupler, "c80_drawbar": coupling.Drawbar,
             "kth_articulation": coupling.Articulation}
    assert sorted(kinds) == coupling.available()
    for name, cls in kinds.items():
        assert isinstance(coupling.load(name), cls)
    for cfg in ("Std", "R1", "R2"):
        assert coupling.load("x2000_centre_coupler", configuration=cfg).lateral.name == cfg
    assert coupling.load("c80_drawbar", configuration="interlock").slack == pytest.approx(9.5e-3, rel=1e-15)


def test_tables_equal_what_make_curves_derives():
    mc = _make_curves()
    cs = coupling.load("etr500_screw_coupling")
    for ch, pts in ((cs.coupler.characteristic, mc.draw_gear()), (cs.buffer.characteristic, mc.buffer())):
        x, f = _mm_kN(pts)
        assert ch.deformation == pytest.approx(x, abs=1e-12) and ch.force == pytest.approx(f, abs=1e-6)
    x, f = _mm_kN(mc.centre_draw_gear())
    gear = coupling.load("x2000_centre_coupler").draw_gear
    assert gear.stroke_load == pytest.approx(x, abs=1e-12) and gear.force_load == pytest.approx(f, abs=1e-6)
    for cfg in ("Std", "R1", "R2"):
        free, pts = mc.restraint(cfg)
        lat = coupling.load("x2000_centre_coupler", configuration=cfg).lateral
        x, f = _mm_kN(pts)
        assert lat.free_play == pytest.approx(free * 1e-3, abs=1e-12)
        assert lat.characteristic.deformation == pytest.approx(x, abs=1e-12)
        assert lat.characteristic.force == pytest.approx(f, abs=1e-6)
    free, pts = mc.vertical_restraint()
    assert coupling.load("x2000_centre_coupler").vertical.free_play == pytest.approx(free * 1e-3, abs=1e-12)


def test_centre_coupler_data_reproduce_the_papers_angles_and_contact_deflections():
    # KTH sec. 3.4.1: +-13 deg yaw, +-4 deg pitch; metallic contact at 0.65 / 0.26 / 0.23 m inter-carbody
    for cfg, y_ic in (("Std", 0.65), ("R1", 0.26), ("R2", 0.23)):
        c = coupling.load("x2000_centre_coupler", configuration=cfg)
        # table values are rounded to 1 um in the file: 1e-6 m on the offset, times L0 / l_bb = 2.5
        assert c.intercarbody_deflection(c.lateral.contact_offset) == pytest.approx(y_ic, abs=3e-6)
        assert c.yaw_free == pytest.approx(math.radians(13.0), rel=1e-15)
    std = coupling.load("x2000_centre_coupler")
    assert std.lateral.free_play == pytest.approx(std.pivot_to_buffer_beam * math.sin(std.yaw_free), abs=1e-6)
    assert std.vertical.free_play == pytest.approx(std.pivot_to_buffer_beam * math.sin(std.pitch_free), abs=1e-6)


def test_paper_values_are_read_in_si():
    cs = coupling.load("etr500_screw_coupling")
    assert cs.coupler.preload == 50e3 and cs.buffer.stroke == pytest.approx(0.110, rel=1e-15)
    ov = coupling.load("overturning_coupler")
    assert (ov.k_x, ov.k_y, ov.k_z, ov.k_roll, ov.k_pitch, ov.k_yaw) == (3e6, 40e6, 40e6, 20e6, 20e6, 20e6)
    assert ov.yaw_free == pytest.approx(math.radians(10.0), rel=1e-15)
    db = coupling.load("c80_drawbar")
    assert db.K_tr == 1e8 and db.slack == 0.0
    assert (db.yaw_free, db.pitch_free) == pytest.approx((math.radians(13.0), math.radians(6.0)), rel=1e-15)
    # the drawbar's draft gears are the freight study's MT-2, two in series: twice the 83 mm travel
    assert db.draft_gears.travel == pytest.approx(2 * 0.083, rel=1e-12)


def test_provenance_is_kept_and_assumptions_are_listed():
    cs = coupling.load("etr500_screw_coupling")
    assert "F_h,p = 50 kN" in cs.coupler.source("preload").text
    assert "damping" in cs.buffer.assumed() and "stroke" not in cs.buffer.assumed()
    assert cs.buffer.characteristic.source.assumed
    with pytest.raises(KeyError, match="documented"):
        cs.coupler.source("no_such_value")


def _write_variant(tmp_path, name, old, new):
    text = (DATA / name).read_text()
    assert old in text, "the edit does not apply: fix the test"
    p = tmp_path / name
    p.write_text(text.replace(old, new, 1))
    return p


def test_bad_files_give_clear_errors(tmp_path):
    p = _write_variant(tmp_path, "etr500_screw_coupling.toml", "[25, 71.01]", "[25, 50.0]")
    with pytest.raises(ParameterError, match=r"'ETR500 side buffer\[5\].force' = 50000.0 N.*monotonic"):
        coupling.load(p)
    p = _write_variant(tmp_path, "etr500_screw_coupling.toml",
                       'stroke = { value = 110, unit = "mm", source = ', 'stroke = { value = 110, unit = "mm", nosource = ')
    with pytest.raises(CouplingDataError, match=r"etr500_screw_coupling\.toml', \[buffer\] stroke: missing 'source'"):
        coupling.load(p)
    p = _write_variant(tmp_path, "overturning_coupler.toml", 'unit = "N/m", source = "overturning paper sec. 2: longitudinal',
                       'unit = "lbf/in", source = "overturning paper sec. 2: longitudinal')
    with pytest.raises(CouplingDataError, match="unit 'lbf/in' is not known"):
        coupling.load(p)
    with pytest.raises(ParameterError, match="'configuration' = 'R3'"):
        coupling.load("x2000_centre_coupler", configuration="R3")
    with pytest.raises(CouplingDataError, match="does not exist; available"):
        coupling.load("no_such_coupler")
