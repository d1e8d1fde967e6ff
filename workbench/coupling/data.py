"""Read the coupling parameter sets of ``data/couplers/*.toml`` into records, with provenance.

Every scalar is ``{ value = ..., unit = "...", source = "..." }``; every
point list has ``units = [x_unit, y_unit]`` and a source. The one reader,
:func:`workbench.params.read_sourced_toml`, converts to SI with
:data:`workbench.params.units.UNITS` and refuses a value without a source. The
file's ``kind`` selects the record: ``screw_coupling`` ->
:class:`~.records.ScrewCouplingSet`, ``centre_coupler`` ->
:class:`~.records.CentreCoupler`, ``overturning_coupler`` ->
:class:`~.records.OverturningCoupler`, ``drawbar`` -> :class:`~.records.Drawbar`,
``articulation`` -> :class:`~.records.Articulation`. Layout and sources:
``data/couplers/README.md``.
"""

from __future__ import annotations

from pathlib import Path

from ..ltd.curves import series
from ..ltd.data import COUPLING, DRAFT_GEAR, draft_gear
from ..params import (DATA_ROOT, DataFileError, Either, ParameterError, Plain, Points, Source, Table, TableOf, Value,
                      choice, data_path, load_toml, read_sourced, read_sourced_toml)
from ..params import available as _available
from .characteristic import Characteristic, RestraintCurve
from .records import (Articulation, ArticulationJoint, Buffer, BufferHeads, CentreCoupler, Drawbar,
                      InterCarbodyDamper, OverturningCoupler, ScrewCoupler, ScrewCouplingGeometry,
                      ScrewCouplingSet)


class CouplingDataError(DataFileError):
    """A coupling file that cannot be used: names the file and the entry."""

    what = "coupling file"
    noun = "coupling set"


def available() -> list[str]:
    """Names of the coupling parameter sets in ``data/couplers/``."""
    return _available("couplers")


_L, _F, _K, _C = Value("length"), Value("force"), Value("stiffness"), Value("damping")
_KR, _ANGLE, _V, _FACTOR = Value("rotational stiffness"), Value("angle"), Value("velocity"), Value("dimensionless")
_TOP = {"title": Plain(str, required=False), "kind": Plain(str)}
# a tabulated characteristic and its end stop, in the table of the element it belongs to
_CHARACTERISTIC = {"name": Plain(str, required=False), "stop_stiffness": _K,
                   "characteristic": Points("length", "force", source="characteristic_source")}
_RESTRAINT = Table({"free_play": _L, "points": Points("length", "force"), "stop_stiffness": _K},
                   record="RestraintCurve")
_BAR = Table({"length": _L, "K_tr": Value("force per angle"), "yaw_free": _ANGLE, "pitch_free": _ANGLE,
              # the slack, or where to read it: { from = "<file under data/>", coupling = "<[couplings.<name>]>" }
              "slack": Either(_L, Table({"from": Plain(str), "coupling": Plain(str)}))}, required=False,
             record="Drawbar")
_SCHEMAS = {
    "screw_coupling": Table({
        **_TOP,
        "coupler": Table({**_CHARACTERISTIC, "damping": _C, "preload": _F, "limit_load": _F}, record="ScrewCoupler"),
        "buffer": Table({**_CHARACTERISTIC, "damping": _C, "stroke": _L, "length": _L}, record="Buffer"),
        "heads": Table({"convex_radius": _L, "half_width": _L, "half_height": _L, "friction": _FACTOR,
                        "slip_velocity": _V}, record="BufferHeads"),
        "geometry": Table({k: _L for k in ("buffer_spacing", "buffer_height", "hook_height", "hook_inset")},
                          record="ScrewCouplingGeometry"),
    }),
    "centre_coupler": Table({
        **_TOP,
        "coupler": Table({"length": _L, "pivot_to_buffer_beam": _L, "yaw_free": _ANGLE, "pitch_free": _ANGLE,
                          "lateral_damping": _C}, record="CentreCoupler"),
        "draw_gear": DRAFT_GEAR, "lateral": TableOf(_RESTRAINT), "vertical": _RESTRAINT,
    }),
    "overturning_coupler": Table({**_TOP, "coupler": Table({
        "k_x": _K, "k_y": _K, "k_z": _K, "k_roll": _KR, "k_pitch": _KR, "k_yaw": _KR, "yaw_free": _ANGLE,
        "swing_arm": _L, "c_x": _C, "c_y": _C, "c_z": _C}, record="OverturningCoupler")}),
    "drawbar": Table({
        **_TOP,
        "draft_gear": Table({"file": Plain(str), "name": Plain(str), "source": Plain(str, required=False)}),
        "drawbar": _BAR, "interlock": _BAR,
    }),
    "articulation": Table({
        **_TOP,
        "joint": Table({**{k: _K for k in ("k_x", "k_y", "k_z")}, **{k: _C for k in ("c_x", "c_y", "c_z")},
                        "height": _L, "gap": _L}, record="ArticulationJoint"),
        "damper": Table({"description": Plain(str, required=False), "c1": _C, "c2": _C, "knee_velocity": _V,
                         "scale": _FACTOR}, record="InterCarbodyDamper"),
        "layout": Table({"units": Plain(str, choices=("m",)), "corners": Plain(list),
                         "corners_source": Plain(str, nonblank=True), "anti_roll_1": Plain(list),
                         "anti_roll_2": Plain(list), "anti_roll_source": Plain(str, nonblank=True)}),
    }),
}
# the parts of another file (a train file of data/freight_3pack_braking) a drawbar takes its gear and slack from
_GEARS = Table({"draft_gears": TableOf(DRAFT_GEAR)}, extra="ignore")
_COUPLINGS = Table({"couplings": TableOf(COUPLING)}, extra="ignore")


class _Read:
    """The values and sources of one file, handed out per section as the records take them."""

    def __init__(self, path: Path, values: dict, sources: dict):
        self.path, self.values, self.sources = path, values, sources

    def _table(self, section: str) -> dict:
        table = self.values
        for part in section.split("."):
            table = table[part]
        return table

    def pick(self, section: str, keys) -> tuple[dict, tuple]:
        """``{key: value}`` and ``((key, Source), ...)`` of ``keys`` of ``[section]`` (a dotted section name)."""
        table = self._table(section)
        return {k: table[k] for k in keys}, tuple((k, Source(self.sources[f"{section}.{k}"])) for k in keys)

    def characteristic(self, name: str, section: str, key: str = "characteristic") -> Characteristic:
        """The points ``key`` of ``[section]`` with the section's ``stop_stiffness``."""
        table = self._table(section)
        pts = table[key]
        return Characteristic(name, pts.x, pts.y, table["stop_stiffness"], Source(pts.source))


def _screw_coupling(f: _Read, name: str) -> ScrewCouplingSet:
    cname = str(f.values["coupler"].get("name", "screw coupler"))
    vals, src = f.pick("coupler", ("damping", "preload", "limit_load"))
    coupler = ScrewCoupler(cname, f.characteristic(cname, "coupler"), sources=src, **vals)
    bname = str(f.values["buffer"].get("name", "buffer"))
    bvals, bsrc = f.pick("buffer", ("damping", "stroke", "length"))
    buffer = Buffer(bname, f.characteristic(bname, "buffer"), sources=bsrc, **bvals)
    hvals, hsrc = f.pick("heads", ("convex_radius", "half_width", "half_height", "friction", "slip_velocity"))
    gvals, gsrc = f.pick("geometry", ("buffer_spacing", "buffer_height", "hook_height", "hook_inset"))
    return ScrewCouplingSet(name, coupler, buffer, BufferHeads(sources=hsrc, **hvals),
                            ScrewCouplingGeometry(sources=gsrc, **gvals))


def _restraint(f: _Read, label: str, section: str) -> RestraintCurve:
    vals, ((_, src),) = f.pick(section, ("free_play",))
    return RestraintCurve(label, vals["free_play"], f.characteristic(f"{label} restraint", section, "points"), src)


def _centre_coupler(f: _Read, name: str, configuration: str) -> CentreCoupler:
    vals, src = f.pick("coupler", ("length", "pivot_to_buffer_beam", "yaw_free", "pitch_free", "lateral_damping"))
    choice("configuration", configuration, tuple(f.values["lateral"]))
    gear = draft_gear(f"{name} draw gears", f.values["draw_gear"])
    return CentreCoupler(name=f"{name} {configuration}", draw_gear=gear,
                         lateral=_restraint(f, configuration, f"lateral.{configuration}"),
                         vertical=_restraint(f, "vertical", "vertical"), sources=src, **vals)


def _overturning(f: _Read, name: str) -> OverturningCoupler:
    keys = ("k_x", "k_y", "k_z", "k_roll", "k_pitch", "k_yaw", "yaw_free", "swing_arm", "c_x", "c_y", "c_z")
    vals, src = f.pick("coupler", keys)
    return OverturningCoupler(name=name, sources=src, **vals)


def _data_file(f: _Read, rel, where: tuple) -> Path:
    p = DATA_ROOT / rel
    if not p.is_file():
        raise CouplingDataError.at(f.path, where, f"{str(p)!r} does not exist", value=rel,
                                   allowed="a file under data/")
    return p


def _drawbar(f: _Read, name: str, configuration: str) -> Drawbar:
    choice("configuration", configuration, ("drawbar", "interlock"))
    if configuration not in f.values:
        raise CouplingDataError.at(f.path, (), f"missing section [{configuration}]")
    ref = f.values["draft_gear"]
    gear_file = _data_file(f, ref["file"], ("draft_gear", "file"))
    gears = read_sourced_toml(gear_file, _GEARS, error=CouplingDataError)[0]["draft_gears"]
    gname = ref["name"]
    if gname not in gears:
        raise ParameterError("draft_gear.name", gname, f"one of the draft gears of {gear_file.name}: {sorted(gears)}")
    gear = draft_gear(gname, gears[gname])
    vals, src = f.pick(configuration, ("length", "K_tr", "yaw_free", "pitch_free"))
    slack = f.values[configuration]["slack"]
    if isinstance(slack, dict):
        sfile = _data_file(f, slack["from"], (configuration, "slack", "from"))
        couplings, csources = read_sourced_toml(sfile, _COUPLINGS, error=CouplingDataError)
        key = slack["coupling"]
        if key not in couplings["couplings"]:
            raise ParameterError(f"{configuration}.slack.coupling", key,
                                 f"one of {sorted(couplings['couplings'])} in {sfile.name}")
        slack = couplings["couplings"][key]["slack"]
        ssrc = Source(f"{sfile.parent.name}/{sfile.name} [couplings.{key}]: {csources[f'couplings.{key}.slack']}")
    else:
        ssrc = Source(f.sources[f"{configuration}.slack"])
    return Drawbar(name=f"{name} {configuration}", draft_gears=series(gear, gear, name=f"{gname}+{gname}"),
                   slack=slack, sources=(*src, ("slack", ssrc),
                                         ("draft_gear", Source(ref.get("source") or "see [draft_gear]"))),
                   **vals)


def _articulation(f: _Read, name: str) -> Articulation:
    jvals, jsrc = f.pick("joint", ("k_x", "k_y", "k_z", "c_x", "c_y", "c_z", "height"))
    dvals, dsrc = f.pick("damper", ("c1", "c2", "knee_velocity", "scale"))
    lay = f.values["layout"]
    corners = lay["corners"]
    if len(corners) != 4:
        raise CouplingDataError.at(f.path, ("layout", "corners"), "must list the 4 corner points", value=corners)
    lsrc = (("corners", Source(lay["corners_source"])),)
    dampers = tuple(InterCarbodyDamper(f"longitudinal {k}", point1=p, point2=p, sources=dsrc + lsrc, **dvals)
                    for k, p in enumerate(corners))
    anti = InterCarbodyDamper("anti-roll", point1=lay["anti_roll_1"], point2=lay["anti_roll_2"],
                              sources=dsrc + (("layout", Source(lay["anti_roll_source"])),), **dvals)
    return Articulation(name, ArticulationJoint(sources=jsrc, **jvals), dampers, anti, f.values["joint"]["gap"],
                        sources=(("gap", Source(f.sources["joint.gap"])),))


def load(name_or_path, configuration: str | None = None):
    """Read a coupling parameter set: ``data/couplers/<name>.toml`` or a path.

    Parameters
    ----------
    name_or_path : str or Path
    configuration : str, optional
        ``x2000_centre_coupler``: ``"Std"`` (default), ``"R1"``, ``"R2"``;
        ``c80_drawbar``: ``"drawbar"`` (default) or ``"interlock"``.

    Returns
    -------
    ScrewCouplingSet, CentreCoupler, OverturningCoupler, Drawbar or Articulation

    Raises
    ------
    CouplingDataError
        Missing file, section, source or unit.
    ParameterError
        A value outside its range (a non-monotonic characteristic, a stroke
        or length that makes the cars overlap, an unknown configuration).
    """
    p = data_path("couplers", name_or_path, error=CouplingDataError)
    doc = load_toml(p, error=CouplingDataError)
    kind = doc.get("kind")
    if kind not in _SCHEMAS:
        raise CouplingDataError.at(p, ("kind",), f"{kind!r} is not a kind of coupling file",
                                   allowed=", ".join(repr(k) for k in _SCHEMAS))
    f = _Read(p, *read_sourced(doc, _SCHEMAS[kind], path=p, error=CouplingDataError))
    name = str(f.values.get("title", p.stem))
    if kind == "screw_coupling":
        return _screw_coupling(f, name)
    if kind == "centre_coupler":
        return _centre_coupler(f, "X2000" if "x2000" in p.stem else p.stem, configuration or "Std")
    if kind == "overturning_coupler":
        return _overturning(f, name)
    if kind == "drawbar":
        return _drawbar(f, "C80" if "c80" in p.stem else p.stem, configuration or "drawbar")
    return _articulation(f, name)
