"""Trainsets: an ordered list of vehicle templates and the coupling elements between them, as one System.

::

                                                                   direction of travel  ->
    ... [ vehicle 2 ]==gap 2==[ vehicle 1 ]==gap 1==[ vehicle 0 ]
        s_2 = s_1 - d_2         s_1 = s_0 - d_1         s_0 = s0 (leading vehicle centre)

A trainset file (``data/trainsets/<name>.toml``, read by
:func:`load_trainset`) lists the vehicles from the front, each a template
of ``data/vehicles`` with its orientation and load case, and the coupling
of the gaps (a set of ``data/couplers``), one default for every gap and
per-gap overrides. :func:`build_trainset` builds every vehicle with
:func:`~workbench.vehicle.assemble.build_vehicle` into one builder (names
prefixed ``<vehicle name>_``) and adds the gap elements between the
carbodies (engine element types :mod:`workbench.solve.elements.screw_coupler`,
``buffer_pair``, ``overturning_coupler``, ``centre_coupler``, ``drawbar``). ``single_vehicle=k`` builds
only vehicle k, at the same place and speed: the single-vehicle run of the
same scenario.

Placement: the gap elements start in their static state, so the trainset
starts in equilibrium on tangent track. For a screw-coupled gap
(``ScrewCouplingSet``) the centre distance is ``semi_1 + semi_2 -
delta_p`` with delta_p the buffer pairs' static compression at which the
screw preload is balanced by two equal buffer forces
(:func:`workbench.coupling.static_equilibrium`); the buffer states x2
start at their static deformation and the screw at the length that gives
the preload. For the overturning coupler the coupling points (at x =
+-semi_length, the coupler height above top of rail) coincide: centre
distance ``semi_1 + semi_2`` (the same for the centre coupler and the
drawbar, whose coupling faces meet; an articulation: the bogie centre
distances a_1 + a_2, the joint above the shared bogie). Vehicles are placed by arc length; on a curve
the chord between the car ends is slightly shorter than the arc, and the
run settles to the curved equilibrium (the inner buffers compress more).

Orientation: ``reversed`` is recorded; the vehicle is built with its body
axes along the direction of travel like every other vehicle
(``build_vehicle`` has no reversed placement). The layout ``build_vehicle``
makes is symmetric about the vehicle centre (bogies at +-a, wheelsets at
+-a +-w, CoM at the centre; only the traction rods point rearwards, and a
linear rod acts by its direction alone), so a reversed vehicle is the same
vehicle with its wheelsets numbered from the other end; the names keep the
forward numbering. The element types take ``reversed_1/2`` flags (car-end
frame R diag(-1, -1, 1)) for a body that is built reversed.

Limit load: every screw coupler gets an output event on its force rising
through the limit load (``limit_load="record"``: time only, the paper's
check; ``"break"``: the coupler is switched off).

Centre couplers (X2000) and drawbars / interlock couplers (C80): the
bar's middle is the coupling face at x = +-semi_length, each pivot (tail
centre) half the bar length inside it, at the coupler height.

Articulation (``kind = "articulation"`` gaps, the KTH articulated train):
built by :mod:`workbench.vehicle.articulated`: the car ahead's rear end
carries the shared median bogie (``build_vehicle(ends=, end_loads=)``), the
car behind's front end has no bogie and is held by the ball-and-socket
joint (a ``spring_damper``), with four corner dampers and one anti-roll
damper (``traction_rod`` line dampers); the joint lies above the median
bogie, so the centre distance is ``a_1 + a_2``. ``single_vehicle=k`` of an
articulated car: its carbody on the two bogies under its ends, the absent
neighbours' shares as equivalent loads (see that module).

Numbering: vehicles from 0 (front; ``single_vehicle``), gaps from 1 (gap k
joins vehicle k - 1 and vehicle k; elements ``gap_<k>_...``).

Bad input raises :class:`workbench.params.ParameterError` naming the item:
an unknown template or coupling name, a coupling whose stroke or length
makes the cars overlap (the coupling records check it, and the headstock
gap is checked here), a non-monotonic characteristic (raised by the
coupling loader), a single_vehicle index out of range.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .. import params as _p
from ..coupling import Articulation, CentreCoupler, Drawbar, OverturningCoupler, ScrewCouplingSet
from ..coupling import load as load_coupling
from ..coupling import available as available_couplings
from ..coupling import static_equilibrium
from ..solve import SystemBuilder
from ..track.alignment import Alignment
from . import articulated as _art
from .assemble import build_vehicle
from .setup import RunSetup
from .templates import available_vehicles, load_vehicle

ORIENTATIONS = ("forward", "reversed")


class TrainsetFileError(_p.DataFileError):
    """A trainset file that cannot be used: names the file and the entry."""

    what = "trainset file"
    noun = "trainset"


def available_trainsets() -> list[str]:
    """Names of the trainsets in ``data/trainsets/``."""
    return _p.available("trainsets")


@dataclass(frozen=True)
class TrainsetVehicle:
    """One vehicle of a trainset.

    Attributes
    ----------
    name : str
        Unique in the trainset; prefix of its bodies and elements (``<name>_carbody``).
    template : str
        A name of :func:`workbench.vehicle.available_vehicles`.
    orientation : str
        ``"forward"`` or ``"reversed"`` (see the module docstring).
    load_case : str or None
        A load case of the template (None: its default).
    """

    name: str
    template: str
    orientation: str = "forward"
    load_case: str | None = None


@dataclass(frozen=True)
class Gap:
    """The coupling between vehicle k (ahead) and vehicle k + 1 (behind).

    Attributes
    ----------
    coupling : str
        A name of :func:`workbench.coupling.available` (``data/couplers``) or the path of a coupling file.
    configuration : str or None
        Configuration of that set (centre coupler Std / R1 / R2, drawbar / interlock).
    coupler_height : float or None
        Height of the coupling points above top of rail [m] where the templates give none.
    screw_length : float or None
        Unstretched screw length [m] of a screw coupling (None: tightened to the preload).
    secant_to : float or None
        Linearise a screw coupling: draw gear and buffers replaced by their secants to this deformation [m]
        and re-tightened to the preload (``ScrewCouplingSet.linearised``; the ETR500 paper's lin1 = 50 mm,
        lin2 = 25 mm). None: the tabulated characteristics.
    sources : tuple of (str, str)
        Where the gap's own values come from.
    """

    coupling: str
    configuration: str | None = None
    coupler_height: float | None = None
    screw_length: float | None = None
    secant_to: float | None = None
    sources: tuple = ()


@dataclass(frozen=True)
class Trainset:
    """Ordered vehicles (front first) and the gaps between them (``len(gaps) == len(vehicles) - 1``)."""

    name: str
    title: str
    vehicles: tuple
    gaps: tuple

    def __post_init__(self):
        if not self.vehicles:
            raise _p.ParameterError(f"{self.name}.vehicles", [], "at least one vehicle")
        if len(self.gaps) != len(self.vehicles) - 1:
            raise _p.ParameterError(f"{self.name}.gaps", len(self.gaps),
                                    f"one gap between each pair of vehicles ({len(self.vehicles) - 1})")
        known = set(available_vehicles())
        names = set()
        for k, v in enumerate(self.vehicles):
            if v.template not in known:
                raise _p.ParameterError(f"{self.name}.vehicles[{k}].template", v.template,
                                        f"a template of data/vehicles: {', '.join(sorted(known))}")
            _p.choice(f"{self.name}.vehicles[{k}].orientation", v.orientation, ORIENTATIONS)
            if not isinstance(v.name, str) or not v.name or v.name in names:
                raise _p.ParameterError(f"{self.name}.vehicles[{k}].name", v.name,
                                        "a non-empty name unique in the trainset")
            names.add(v.name)
        couplings = set(available_couplings())
        for k, g in enumerate(self.gaps):
            is_file = g.coupling.endswith(".toml") and Path(g.coupling).is_file()
            if g.coupling not in couplings and not is_file:
                raise _p.ParameterError(f"{self.name}.gaps[{k + 1}].coupling", g.coupling,
                                        f"a coupling set of data/couplers ({', '.join(sorted(couplings))}) or the "
                                        "path of a coupling .toml file")


_GAP_LENGTHS = ("coupler_height", "screw_length", "secant_to")
_GAP = _p.Table({"coupling": _p.Plain(str), "configuration": _p.Plain(str, required=False, default=None),
                 **{k: _p.Value("length", check=_p.positive, required=False, default=None) for k in _GAP_LENGTHS}},
                record="Gap")
_TRAINSET = _p.Table({
    "title": _p.Plain(str, required=False),
    "vehicles": _p.ArrayOf(_p.Table({
        "name": _p.Plain(str, required=False), "template": _p.Plain(str),
        "orientation": _p.Plain(str, default="forward"), "load_case": _p.Plain(str, default=None),
        "count": _p.Plain(int, default=1)}, record="TrainsetVehicle")),
    "gap": _p.Table(_GAP.fields, required=False, record="Gap"),
    "gaps": _p.TableOf(_GAP, required=False, nonempty=False),
})


def load_trainset(name_or_path) -> Trainset:
    """Read ``data/trainsets/<name>.toml`` (or a path) into a :class:`Trainset`.

    File layout::

        title = "..."
        [[vehicles]]                      # front first; `count` repeats an entry (names get _1, _2, ...)
        name = "loco_front"               # optional (default: the template name + position)
        template = "etr500_locomotive"
        orientation = "forward"           # optional
        load_case = "tare"                # optional
        count = 1                         # optional
        [gap]                             # default coupling of every gap
        coupling = "etr500_screw_coupling"
        [gaps.3]                          # optional override of gap 3 (between vehicles 3 and 4, from 1)
        coupling = "..."
    """
    p = _p.data_path("trainsets", name_or_path, error=TrainsetFileError)
    doc, sources = _p.read_sourced_toml(p, _TRAINSET, error=TrainsetFileError)
    name = p.stem
    vehicles = []
    for k, v in enumerate(doc["vehicles"]):
        count = v["count"]
        if count < 1:
            raise _p.ParameterError(f"{name}.vehicles[{k}].count", count, "an integer >= 1")
        for j in range(count):
            base = v.get("name", f"{v['template']}_{len(vehicles) + 1}")
            vname = base if count == 1 else f"{base}_{j + 1}"
            vehicles.append(TrainsetVehicle(vname, v["template"], v["orientation"], v["load_case"]))
    overrides = doc["gaps"]
    gaps = []
    for k in range(len(vehicles) - 1):
        section = f"gaps.{k + 1}" if str(k + 1) in overrides else "gap"
        g = overrides.get(str(k + 1), doc.get("gap"))
        if g is None:
            raise _p.ParameterError(f"{name}.gap", None, f"a [gap] table (or [gaps.{k + 1}]) for gap {k + 1}")
        where = f"{name}.gaps[{k + 1}]"
        gaps.append(Gap(**g, sources=tuple((f"{where}.{key}", sources[f"{section}.{key}"]) for key in _GAP_LENGTHS
                                           if g[key] is not None)))
    bad = [g for g in overrides if not (g.isdigit() and 1 <= int(g) <= len(vehicles) - 1)]
    if bad:
        raise _p.ParameterError(f"{name}.gaps", bad, f"gap numbers 1 .. {len(vehicles) - 1}")
    return Trainset(name=name, title=str(doc.get("title", name)), vehicles=tuple(vehicles), gaps=tuple(gaps))


@dataclass(frozen=True)
class TrainsetNames:
    """What :func:`build_trainset` built.

    Attributes
    ----------
    vehicles : tuple of VehicleNames
        Per built vehicle (one with ``single_vehicle``), front first.
    vehicle_names : tuple of str
        Trainset names of the built vehicles (their prefixes without the ``_``).
    positions_m : tuple of float
        Arc length of each built vehicle's centre [m].
    gaps : tuple of dict
        Per built gap, element role -> element name (``coupler``, ``buffer_left``, ``buffer_right``;
        ``limit_event``: the name of the limit-load event of a screw coupler).
    static : tuple
        Per built gap, its static state (``StaticState`` of a screw coupling, None otherwise).
    """

    vehicles: tuple
    vehicle_names: tuple
    positions_m: tuple
    gaps: tuple = ()
    static: tuple = field(default=(), repr=False)

    @property
    def channel_map(self) -> dict:
        """The union of the vehicles' channel maps (criteria names, prefixed per vehicle)."""
        out = {}
        for v in self.vehicles:
            out.update(v.channel_map)
        return out

    def wheel_channel(self, car, wheel: str, quantity: str) -> str:
        """The criteria channel of ``quantity`` of wheel ``wheel`` (``"11"``) of vehicle ``car``.

        ``car``: the index among the built vehicles (0 leads) or the vehicle's name (``"car_1"``).
        """
        if isinstance(car, str):
            if car not in self.vehicle_names:
                raise KeyError(f"no vehicle {car!r}; built: {', '.join(self.vehicle_names)}")
            car = self.vehicle_names.index(car)
        if isinstance(car, bool) or not isinstance(car, (int, np.integer)) or not 0 <= car < len(self.vehicles):
            raise KeyError(f"no vehicle {car!r}: an index 0 .. {len(self.vehicles) - 1} or a name of "
                           f"{', '.join(self.vehicle_names)}")
        return self.vehicles[car].wheel_channel(wheel, quantity)


def _gap_record(ts: Trainset, k: int):
    g = ts.gaps[k]
    rec = load_coupling(g.coupling, g.configuration) if g.configuration else load_coupling(g.coupling)
    if g.secant_to is not None:
        if not isinstance(rec, ScrewCouplingSet):
            raise _p.ParameterError(f"{ts.name}.gaps[{k + 1}].secant_to", g.secant_to,
                                    f"only for a screw coupling (this gap has a {type(rec).__name__})", "m")
        rec = rec.linearised(g.secant_to)
    if isinstance(rec, ScrewCouplingSet) and g.screw_length is not None:
        try:
            rec = replace(rec, screw_length=g.screw_length)
        except _p.ParameterError as err:
            raise _p.ParameterError(f"{ts.name}.gaps[{k + 1}].screw_length", g.screw_length,
                                    f"a length with a static equilibrium within the buffer stroke ({err})",
                                    "m") from err
    return rec


def _centre_distance(ts: Trainset, k: int, rec, t1, t2):
    """Centre distance [m] of vehicles k and k + 1 (templates t1, t2) with gap k in its static state, and that
    state."""
    semi_1, semi_2 = t1.geometry.semi_length, t2.geometry.semi_length
    where = f"{ts.name}.gaps[{k + 1}]"
    if isinstance(rec, ScrewCouplingSet):
        st = static_equilibrium(rec)
        # the headstocks of the two cars must stay apart: 2 L_buffer - delta > 0
        if st.pair_compression >= 2.0 * rec.buffer.length:
            raise _p.ParameterError(f"{where}.buffer.stroke", rec.buffer.stroke,
                                    f"a static compression below twice the buffer length {2 * rec.buffer.length:g} m "
                                    "(the headstocks would overlap)", "m")
        return st.centre_distance(semi_1, semi_2), st
    if isinstance(rec, Articulation):
        # the joint above the shared median bogie: a_1 + a_2 (workbench.vehicle.articulated)
        return _art.centre_distance(rec, t1, t2), None
    # overturning coupler, centre coupler, drawbar / interlock coupler: the coupling faces meet
    return semi_1 + semi_2, None


def placement(trainset, s0: float) -> tuple:
    """Arc lengths of the vehicle centres [m], front first, with every gap in its static state."""
    ts = load_trainset(trainset) if not isinstance(trainset, Trainset) else trainset
    s = [_p.finite("s0", s0, "m")]
    for k in range(len(ts.gaps)):
        t1 = load_vehicle(ts.vehicles[k].template, ts.vehicles[k].load_case)
        t2 = load_vehicle(ts.vehicles[k + 1].template, ts.vehicles[k + 1].load_case)
        d, _st = _centre_distance(ts, k, _gap_record(ts, k), t1, t2)
        s.append(s[-1] - d)
    return tuple(s)


def _coupler_height(ts: Trainset, k: int, t1, t2) -> float:
    g = ts.gaps[k]
    if g.coupler_height is not None:
        return g.coupler_height
    h = {t.geometry.coupler_height for t in (t1, t2)}
    if None in h or len(h) != 1:
        raise _p.ParameterError(f"{ts.name}.gaps[{k + 1}].coupler_height", None,
                                "a coupler height in the gap (the templates give none, or different ones)", "m")
    return float(h.pop())


def build_trainset(trainset, alignment: Alignment, setup: RunSetup | None = None, *, s0: float,
                   single_vehicle: int | None = None, limit_load: str | None = "record",
                   builder: SystemBuilder | None = None, build: bool = True, templates: dict | None = None,
                   **run):
    """The trainset on the track at its static placement, running at the set-up's speed; or one vehicle of it.

    Parameters
    ----------
    trainset : Trainset or str
        A :class:`Trainset` or a name of :func:`available_trainsets`.
    alignment : Alignment
    setup : RunSetup, optional
        The run set-up (speed, friction, creep model, rail, track, ...), handed unchanged to every
        :func:`~workbench.vehicle.assemble.build_vehicle`; or its fields as keywords (``**run``).
    s0 : float
        Arc length of the LEADING vehicle's centre [m]; the rear vehicle must still be on s >= 0.
    single_vehicle : int, optional
        Build only vehicle ``single_vehicle`` (0 = leading), at its trainset position: the
        single-vehicle run of the same scenario (no gap elements). A car of an articulated section is
        built on the two bogies under its ends, the absent neighbours' shares of the median bogies as
        equivalent loads (:mod:`workbench.vehicle.articulated`).
    limit_load : {"record", "break", None}
        The screw couplers' limit-load check (Santelia et al. 2025: the coupler force is compared with
        its limit at every step): an output event ``gap_<k>_limit_load`` on ``gap_<k>_coupler_force_N``
        rising through the coupler's limit load that records its time (``"record"``, default; the run
        summary's ``events_s``) or also switches the coupler off (``"break"``); None: no event.
    builder : SystemBuilder, optional
        Add to this builder (default a new one on ``alignment``).
    build : bool
        Return the built System (default) or the builder.
    templates : dict, optional
        Template name -> VehicleTemplate used instead of loading that name (e.g. a car with a changed cg
        height for a sensitivity study); every vehicle of that template gets it.
    **run
        Fields of :class:`~workbench.vehicle.setup.RunSetup`, when ``setup`` is not given.

    Returns
    -------
    (System or SystemBuilder, TrainsetNames)

    Gap elements (k = 1 .. n - 1, between vehicle k - 1 and k): ``gap_<k>_coupler`` (screw coupler,
    overturning coupler, centre coupler or drawbar), ``gap_<k>_buffer_left``, ``gap_<k>_buffer_right``
    (buffer pairs of a screw coupling); an articulation: ``gap_<k>_joint``, ``gap_<k>_damper_1`` ..
    ``_4`` (corners), ``gap_<k>_anti_roll`` (:func:`workbench.vehicle.articulated.add_articulation`).
    """
    setup = RunSetup.of(setup, **run)
    ts = load_trainset(trainset) if not isinstance(trainset, Trainset) else trainset
    if not isinstance(alignment, Alignment):
        raise _p.ParameterError("alignment", type(alignment).__name__, "a workbench.track.Alignment")
    n = len(ts.vehicles)
    if single_vehicle is not None and (not isinstance(single_vehicle, (int, np.integer))
                                       or isinstance(single_vehicle, bool) or not 0 <= single_vehicle < n):
        raise _p.ParameterError("single_vehicle", single_vehicle, f"None or a vehicle index 0 .. {n - 1}")
    overrides = {} if templates is None else dict(templates)
    unknown = sorted(set(overrides) - {v.template for v in ts.vehicles})
    if unknown:
        raise _p.ParameterError("templates", unknown, "names of templates in the trainset: "
                                + ", ".join(sorted({v.template for v in ts.vehicles})))
    templates = [overrides.get(v.template) or load_vehicle(v.template, v.load_case) for v in ts.vehicles]
    records = [_gap_record(ts, k) for k in range(n - 1)]
    s = [_p.finite("s0", s0, "m")]
    statics = []
    for k, rec in enumerate(records):
        d, st = _centre_distance(ts, k, rec, templates[k], templates[k + 1])
        statics.append(st)
        s.append(s[-1] - d)
    _art.check_articulated(ts, records, templates)
    art_ends = _art.vehicle_ends(records, templates, single=single_vehicle)   # all conventional without one
    b = SystemBuilder(alignment) if builder is None else builder
    which = range(n) if single_vehicle is None else (int(single_vehicle),)
    built = {}
    for k in which:
        v = ts.vehicles[k]
        ends, end_loads = art_ends[k]
        extra = {} if ends == ("bogie", "bogie") and end_loads == (0.0, 0.0) else {"ends": ends,
                                                                                  "end_loads": end_loads}
        _b, names = build_vehicle(templates[k], alignment, setup, s0=s[k], builder=b, prefix=f"{v.name}_",
                                  build=False, **extra)
        built[k] = names
        if single_vehicle is not None and any(end_loads):   # articulated neighbours' shares (articulated.py)
            _art.add_equivalent_loads(b, v.name, templates[k], names.carbody, end_loads)
    _p.choice("limit_load", limit_load, ("record", "break", None))
    gaps = []
    if single_vehicle is None:
        for k, rec in enumerate(records):
            roles = _add_gap(b, ts, k, rec, statics[k], templates[k], templates[k + 1], built[k].carbody,
                             built[k + 1].carbody)
            if isinstance(rec, ScrewCouplingSet) and limit_load is not None:
                roles["limit_event"] = b.add_event(
                    f"gap_{k + 1}_limit_load", element=roles["coupler"],
                    action="record" if limit_load == "record" else "deactivate",
                    output=(roles["coupler"], "force_N"), threshold=rec.coupler.limit_load, direction=1)
            gaps.append(roles)
    names = TrainsetNames(vehicles=tuple(built[k] for k in which),
                          vehicle_names=tuple(ts.vehicles[k].name for k in which),
                          positions_m=tuple(s[k] for k in which), gaps=tuple(gaps),
                          static=tuple(statics) if single_vehicle is None else ())
    return (b.build() if build else b), names


def _carbody_cg_height(t) -> float:
    """CoM height of the carbody body build_vehicle makes (bolsters lumped on conventional vehicles) [m]."""
    f = getattr(t, "carbody_with_bolsters", None)
    return float(f().cg_height if f is not None else t.carbody.cg_height)


def _add_gap(b: SystemBuilder, ts: Trainset, k: int, rec, st, t1, t2, car1: str, car2: str) -> dict:
    """Add the elements of gap k between carbody car1 (ahead) and car2 (behind); role -> element name."""
    if isinstance(rec, Articulation):
        return _art.add_articulation(b, f"gap_{k + 1}", rec, t1, car1, t2, car2)
    if not isinstance(rec, (ScrewCouplingSet, OverturningCoupler, CentreCoupler, Drawbar)):
        raise NotImplementedError(
            f"{ts.name}.gaps[{k + 1}]: coupling {ts.gaps[k].coupling!r} ({type(rec).__name__}) has no engine element "
            "type yet (screw couplings with buffers, the overturning coupler, the centre coupler, the drawbar / "
            "interlock coupler and the articulation have); single_vehicle=k builds one vehicle of this trainset")
    tag = f"gap_{k + 1}"
    c1, c2 = _carbody_cg_height(t1), _carbody_cg_height(t2)
    semi_1, semi_2 = t1.geometry.semi_length, t2.geometry.semi_length
    if isinstance(rec, ScrewCouplingSet):
        pts = rec.points(semi_1, semi_2, c1, c2)
        c = rec.coupler
        b.add_screw_coupler(f"{tag}_coupler", car1, pts.hook1, car2, pts.hook2, characteristic=c.characteristic,
                            screw_length=rec.screw_length, damping=c.damping, limit_load=c.limit_load)
        b.add_buffer_pair(f"{tag}_buffer_left", car1, pts.buffer1_left, car2, pts.buffer2_left,
                          pair=rec.pair("left"), x2_initial=st.x2)
        b.add_buffer_pair(f"{tag}_buffer_right", car1, pts.buffer1_right, car2, pts.buffer2_right,
                          pair=rec.pair("right"), x2_initial=st.x2)
        return {"coupler": f"{tag}_coupler", "buffer_left": f"{tag}_buffer_left",
                "buffer_right": f"{tag}_buffer_right"}
    h = _coupler_height(ts, k, t1, t2)
    if isinstance(rec, (CentreCoupler, Drawbar)):
        # the bar's middle is the coupling face: each pivot / tail centre half the bar length inside it
        half = 0.5 * rec.length
        p1, p2 = (-(semi_1 - half), 0.0, h - c1), (semi_2 - half, 0.0, h - c2)
        if isinstance(rec, CentreCoupler):
            b.add_centre_coupler(f"{tag}_coupler", car1, p1, car2, p2, coupler=rec)
        else:
            b.add_drawbar(f"{tag}_coupler", car1, p1, car2, p2, drawbar=rec)
        return {"coupler": f"{tag}_coupler"}
    b.add_overturning_coupler(f"{tag}_coupler", car1, (-semi_1, 0.0, h - c1), car2, (semi_2, 0.0, h - c2),
                              coupler=rec)
    return {"coupler": f"{tag}_coupler"}


__all__ = ["Gap", "Trainset", "TrainsetNames", "TrainsetVehicle", "available_trainsets", "build_trainset",
           "load_trainset", "placement", "ORIENTATIONS", "TrainsetFileError"]
