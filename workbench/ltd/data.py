"""Read train make-ups and braking cases from ``data/<study>/`` TOML files, with provenance.

Every scalar is ``{ value = ..., unit = "...", source = "..." }`` and every
point list carries ``units = [x_unit, y_unit]`` and a ``source``; the one
reader, :func:`workbench.params.read_sourced_toml`, converts to SI with
:data:`workbench.params.units.UNITS` and refuses a value without a source.
File layout: ``data/freight_3pack_braking/README.md``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..params import (DATA_ROOT, ArrayOf, DataFileError, ParameterError, Plain, Points, Source, Table, TableOf, Value,
                      read_sourced_toml)
from .curves import DraftGearCurve, SpeedCurve
from .model import Controls, CouplingType, DavisResistance, Route, Train, VehicleType

class LtdDataError(DataFileError):
    """A train or braking-case file that cannot be used: names the file and the entry."""

    what = "LTD data file"
    noun = "LTD study"


_DESCRIPTION = Plain(str, required=False)

#: a draft gear: ``[draft_gears.<name>]`` of a train file, ``[draw_gear]`` of a centre-coupler file
DRAFT_GEAR = Table({"description": _DESCRIPTION, "loading": Points("length", "force"),
                    "unloading": Points("length", "force"), "switch_velocity": Value("velocity"),
                    "stop_stiffness": Value("stiffness")}, record="DraftGearCurve")


def draft_gear(name: str, values: dict) -> DraftGearCurve:
    """The :class:`DraftGearCurve` of a table read with :data:`DRAFT_GEAR`."""
    loading, unloading = values["loading"], values["unloading"]
    return DraftGearCurve(name, loading.x, loading.y, unloading.x, unloading.y, values["switch_velocity"],
                          values["stop_stiffness"], Source(loading.source))


#: a coupling type: ``[couplings.<name>]`` of a train file
COUPLING = Table({"description": _DESCRIPTION, "slack": Value("length")}, record="CouplingType")

_TRAIN = Table({
    "title": Plain(str, required=False),
    "vehicle_types": TableOf(Table({
        "description": _DESCRIPTION, "mass": Value("mass"), "length": Value("length"), "draft_gear": Plain(str),
        "davis_a": Value("specific resistance"), "davis_b": Value("specific resistance per speed"),
        "davis_c": Value("specific resistance per speed squared"), "traction": Plain(str, required=False),
        "dynamic_brake": Plain(str, required=False), "air_brake": Plain(str, required=False)},
        record="VehicleType")),
    "draft_gears": TableOf(DRAFT_GEAR),
    "couplings": TableOf(COUPLING),
    "speed_curves": TableOf(Table({"description": _DESCRIPTION, "points": Points("velocity", "force")},
                                  record="SpeedCurve"), required=False),
    "make_up": Table({"coupling_between_units": Plain(str), "units": ArrayOf(Table({
        "vehicles": Plain(list), "count": Plain(int, default=1), "coupling_inside": Plain(str, required=False),
        "coupling_behind": Plain(str, required=False)}))}),
})

_TIME, _NOTCH = Value("time"), Value("dimensionless")
_BRAKING_CASE = Table({
    "title": Plain(str, required=False),
    "train": Plain(str, default="train.toml"),
    "initial": Table({"speed": Value("velocity"), "head_position": Value("length")}),
    "dynamic_brake": Table({"notch": _NOTCH, "start_time": _TIME, "ramp_time": _TIME}),
    "traction": Table({"notch": _NOTCH}),
    "air_brake": Table({"notch": _NOTCH}),
    "route": Table({"grade": Points("length", "dimensionless", units="grade_units", source="grade_source"),
                    "curve_resistance_coefficient": Value("curve resistance coefficient"),
                    "curves": ArrayOf(Table({k: Value("length") for k in ("start", "length", "radius", "transition")}),
                                      required=False)}),
    "run": Table({"duration": _TIME, "output_interval": _TIME, "force_bound": Value("force")}),
})


def _resolve(name_or_path, default_file: str) -> Path:
    p = Path(name_or_path)
    if p.is_dir():
        p = p / default_file
    elif p.suffix != ".toml" and not p.exists():
        p = DATA_ROOT / str(name_or_path) / default_file
        if not p.exists():
            studies = sorted(d.name for d in DATA_ROOT.iterdir() if (d / default_file).is_file())
            raise LtdDataError(f"unknown {LtdDataError.noun} {str(name_or_path)!r}: {str(p)!r} does not exist; "
                               f"studies with a {default_file} in data/: {studies}", path=p)
    if not p.exists():
        raise LtdDataError(f"{LtdDataError.what} {str(p)!r} does not exist", path=p)
    return p


def _ref(p: Path, where: str, key, table: dict, what: str):
    if key not in table:
        raise ParameterError(where, key, f"one of the {what} defined in {p.name}: {sorted(table)}")
    return table[key]


def load_train(name_or_path="freight_3pack_braking") -> Train:
    """Read a train make-up: ``data/<name>/train.toml`` or a path.

    Sections: ``[vehicle_types.<name>]`` (mass, length, draft_gear, davis_a/b/c,
    optional traction / dynamic_brake / air_brake naming a speed curve),
    ``[draft_gears.<name>]`` (loading / unloading point lists, switch_velocity,
    stop_stiffness), ``[couplings.<name>]`` (slack), ``[speed_curves.<name>]``,
    and ``[make_up]`` with ``coupling_between_units`` and a list of
    ``[[make_up.units]]`` (vehicles, count, optional coupling_inside,
    coupling_behind).

    Raises
    ------
    LtdDataError
        For a missing file, section, source or unit.
    ParameterError
        For an unknown vehicle type, gear, curve or coupling name (names the
        entry and lists the known ones) and for values outside their range
        (e.g. a draft-gear curve that is not monotonic, a negative stroke).
    """
    p = _resolve(name_or_path, "train.toml")
    doc, src = read_sourced_toml(p, _TRAIN, error=LtdDataError)
    gears = {k: draft_gear(k, v) for k, v in doc["draft_gears"].items()}
    curves = {k: SpeedCurve(k, v["points"].x, v["points"].y, Source(v["points"].source))
              for k, v in doc["speed_curves"].items()}
    couplings = {k: CouplingType(k, v["slack"], Source(src[f"couplings.{k}.slack"]))
                 for k, v in doc["couplings"].items()}
    types = {}
    for k, v in doc["vehicle_types"].items():
        where = f"vehicle_types.{k}"
        resistance = DavisResistance(v["davis_a"], v["davis_b"], v["davis_c"], Source(src[f"{where}.davis_a"]))
        gear = _ref(p, f"{where}.draft_gear", v["draft_gear"], gears, "draft gears")
        opt = {role: _ref(p, f"{where}.{role}", v[role], curves, "speed curves")
               for role in ("traction", "dynamic_brake", "air_brake") if role in v}
        types[k] = VehicleType(k, v["mass"], v["length"], gear, resistance, sources=(
            ("mass", Source(src[f"{where}.mass"])), ("length", Source(src[f"{where}.length"]))), **opt)
    make_up = doc["make_up"]
    between = _ref(p, "make_up.coupling_between_units", make_up["coupling_between_units"], couplings, "couplings")
    vehicles, kinds = [], []
    for u, unit in enumerate(make_up["units"]):
        names = unit["vehicles"]
        if not names:
            raise ParameterError(f"make_up.units[{u}].vehicles", names, "a non-empty list of vehicle type names")
        members = [_ref(p, f"make_up.units[{u}].vehicles[{k}]", nm, types, "vehicle types")
                   for k, nm in enumerate(names)]
        count = unit["count"]
        if count < 1:
            raise ParameterError(f"make_up.units[{u}].count", count, "a whole number >= 1")
        inside = between
        if len(members) > 1:
            inside = _ref(p, f"make_up.units[{u}].coupling_inside", unit.get("coupling_inside"), couplings, "couplings")
        behind = _ref(p, f"make_up.units[{u}].coupling_behind", unit.get("coupling_behind", make_up["coupling_between_units"]),
                      couplings, "couplings")
        for _ in range(count):
            for k, member in enumerate(members):
                vehicles.append(member)
                kinds.append(inside if k < len(members) - 1 else behind)
    return Train.from_vehicles(vehicles, kinds[:-1], title=str(doc.get("title", p.parent.name)))


@dataclass(frozen=True)
class BrakingCase:
    """A braking run: train, route, controls and run settings, with provenance.

    Attributes
    ----------
    train : Train
    route : Route
    controls : Controls
    initial_speed : float
        [m/s]
    head_position : float
        Lead vehicle's centre on the route at t = 0 [m].
    duration, output_interval : float
        [s]
    force_bound : float
        [N], see :func:`workbench.ltd.integrate.stable_time_step`.
    sources : tuple of (str, Source)
    title : str
    """

    train: Train
    route: Route
    controls: Controls
    initial_speed: float
    head_position: float
    duration: float
    output_interval: float
    force_bound: float
    sources: tuple
    title: str


def load_scenario(name_or_path="freight_3pack_braking") -> BrakingCase:
    """Read ``data/<name>/scenario.toml`` (or a path) and the train file it names.

    Raises
    ------
    LtdDataError, ParameterError
        As :func:`load_train`.
    """
    p = _resolve(name_or_path, "scenario.toml")
    doc, src = read_sourced_toml(p, _BRAKING_CASE, error=LtdDataError)
    train = load_train(p.parent / doc["train"])
    route_sec, dynamic_brake, run = doc["route"], doc["dynamic_brake"], doc["run"]
    curves = [(c["start"], c["length"], c["radius"], c["transition"]) for c in route_sec["curves"]]
    # the route and the controls carry the sources of the initial state, brakes and route; the case adds the run's
    keys = ("initial.speed", "initial.head_position", "dynamic_brake.notch", "dynamic_brake.start_time",
            "dynamic_brake.ramp_time", "traction.notch", "air_brake.notch", "route.grade",
            "route.curve_resistance_coefficient",
            *(f"route.curves[{k}].{key}" for k in range(len(curves)) for key in ("start", "length", "radius",
                                                                                   "transition")))
    sources = tuple((k, Source(src[k])) for k in keys)
    run_sources = tuple((f"run.{k}", Source(src[f"run.{k}"])) for k in ("duration", "output_interval", "force_bound"))
    cs, ck = Route.curvature_profile(curves)
    grade = route_sec["grade"]
    route = Route(grade.x, grade.y, cs, ck, route_sec["curve_resistance_coefficient"], sources)
    controls = Controls(Controls.ramp(doc["traction"]["notch"]),
                        Controls.ramp(dynamic_brake["notch"], dynamic_brake["start_time"], dynamic_brake["ramp_time"]),
                        Controls.ramp(doc["air_brake"]["notch"]), sources=sources)
    return BrakingCase(train=train, route=route, controls=controls, initial_speed=doc["initial"]["speed"],
                       head_position=doc["initial"]["head_position"], duration=run["duration"],
                       output_interval=run["output_interval"], force_bound=run["force_bound"],
                       sources=sources + run_sources, title=str(doc.get("title", p.parent.name)))
