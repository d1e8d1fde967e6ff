"""Data files: where they live, and the one reader of their ``{ value, unit, source }`` entries.

Every parameter file under ``data/`` is TOML whose numbers are tables
``{ value = ..., unit = "...", source = "..." }``. :func:`read_sourced_toml`
reads a file against a *schema*, a tree of the nodes below, and returns the
values in SI with the source of each::

    schema = Table({
        "title": Plain(str, required=False),
        "sleeper": Table({"spacing": Value("length", check=positive),
                          "inclination": Value("dimensionless", text=True, required=False)}),
    })
    values, sources = read_sourced_toml(path, schema, error=TrackParameterFileError)
    values["sleeper"]["spacing"]        # float [m]
    sources["sleeper.spacing"]          # its source text

=================  ==========================================================  ==========================
node               in the file                                                 read as
=================  ==========================================================  ==========================
``Value(q)``       ``{ value = 1435, unit = "mm", source = "..." }``           float in SI (text with
                                                                               ``text=True``)
``Text()``         ``{ value = "S1002", source = "..." }``                     str
``Plain(type)``    ``kind = "drawbar"`` (no unit, no source)                   the TOML value
``Points(x, y)``   ``points = [[0, 0], [10, 27.2]]`` with ``units = ["mm",     :class:`PointList`
                   "kN"]`` and ``source = "..."`` beside it
``Tabulated``      ``{ velocity = [...], velocity_unit = "m/s", force = [...],  dict (x_name, x, y_name,
                   force_unit = "N", symmetry = "odd", source = "..." }``      y, symmetry, source)
``Table``          a table of named fields                                     dict
``TableOf``        ``[draft_gears.<name>]``: tables keyed by a name            dict name -> dict
``ArrayOf``        ``[[route.curves]]``: an array of tables                    list of dict
``Either``         the first of several nodes that reads                       its value
=================  ==========================================================  ==========================

Source keys are dotted paths: ``'sleeper.spacing'``, ``'dampers.yaw.damping'``,
``'route.curves[0].start'``. Units come from the one table
:data:`workbench.params.units.UNITS` and must be of the field's quantity.

A problem raises the loader's subclass of :class:`DataFileError`, whose
message names the file, the section, the key, the value found and what is
allowed; a value outside the range a field's ``check`` allows raises
:class:`DataParameterError` (a :class:`~workbench.params.ParameterError`
naming the file as well).
"""

from __future__ import annotations

import tomllib
from dataclasses import MISSING, dataclass, fields
from pathlib import Path

import numpy as np

from .units import SI_UNIT, UnitError, describe, to_si, units_of
from .validate import ParameterError

#: The repository's ``data/`` folder, the one place the shipped parameter sets are looked up.
DATA_ROOT = Path(__file__).resolve().parents[2] / "data"

_NOTHING = object()  # no value to show in a message (None is a value)
_SOURCE_KINDS = "a paper and table, a standard, a data sheet, 'derived: <how>' or 'assumed: <reason>'"


# ---------------------------------------------------------------------------------------------------------------
# errors


def _dotted(parts) -> str:
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def _section_name(parts) -> str:
    """``[a.b]`` of a table, ``[[a.b]][2]`` of an element of an array of tables."""
    idx = [i for i, p in enumerate(parts) if isinstance(p, int)]
    if not idx:
        return f"[{_dotted(parts)}]"
    i = idx[-1]
    rest = _dotted(parts[i + 1:])
    return f"[[{_dotted(parts[:i])}]][{parts[i]}]" + (f".{rest}" if rest else "")


class DataFileError(ValueError):
    """A data file that cannot be used; the message names the file, section, key, value and what is allowed.

    Layers subclass it to name their files: ``what`` names a file in messages, ``noun`` a set looked up
    by name, ``range_error`` is raised for a value outside the range a schema ``check`` allows.

    Attributes
    ----------
    path : str or None
    section : str or None
        ``'[sleeper]'``, ``'[[route.curves]][0]'``; None for the file as a whole or a top-level key.
    key : str or None
    value : object
        What the file holds there (absent: the attribute is None).
    allowed : str or None
    """

    what = "data file"
    noun = "data set"
    range_error = None  # set to DataParameterError below

    def __init__(self, message: str, *, path=None, section=None, key=None, value=None, allowed=None):
        super().__init__(message)
        self.path = None if path is None else str(path)
        self.section, self.key, self.value, self.allowed = section, key, value, allowed

    @classmethod
    def at(cls, path, parts=(), problem: str = "", *, table: bool = False, value=_NOTHING, allowed=None):
        """The error for one place of a file.

        Parameters
        ----------
        path : str or Path
        parts : tuple
            Where: ``("sleeper", "spacing")`` for a key, ``("route", "curves", 0, "start")`` inside an array
            of tables, ``()`` for the whole file.
        problem : str
        table : bool
            ``parts`` names a table (``[sleeper]``) rather than a key in one.
        value : object, optional
            What the file holds there, shown as ``got ...``.
        allowed : str, optional
            What is allowed, shown as ``allowed: ...``.
        """
        parts = tuple(parts)
        section = key = None
        if table and parts:
            section = _section_name(parts)
            where = section
        elif parts:
            key = str(parts[-1])
            section = _section_name(parts[:-1]) if len(parts) > 1 else None
            where = f"{section} {key}" if section else f"top-level key {key!r}"
        else:
            where = ""
        message = f"{cls.what} {str(path)!r}" + (f", {where}" if where else "") + f": {problem}"
        if value is not _NOTHING:
            message += f"; got {value!r}"
        if allowed:
            message += f"; allowed: {allowed}"
        return cls(message, path=path, section=section, key=key,
                   value=None if value is _NOTHING else value, allowed=allowed)


class DataParameterError(ParameterError):
    """A value outside its physical range in a data file: a ParameterError whose message names the file too."""

    what = "data file"

    def __init__(self, path, err: ParameterError, what: str | None = None):
        super().__init__(err.name, err.value, err.allowed)
        self.path = str(path)
        self.args = (f"{what or self.what} {self.path!r}: {err}",)


DataFileError.range_error = DataParameterError


# ---------------------------------------------------------------------------------------------------------------
# where the files are


def data_path(kind: str, name_or_path=None, *, error: type = DataFileError) -> Path:
    """A shipped data file, ``data/<kind>/<name>.toml``, or a file given by its path.

    Parameters
    ----------
    kind : str
        Folder under ``data/`` (``"vehicles"``, ``"track"``, ``"freight_3pack_braking"``).
    name_or_path : str or Path, optional
        A name (``"x2000_power_car"``, ``"train"``: ``.toml`` is added), or a path: a
        :class:`~pathlib.Path`, or a str that ends in ``.toml`` or holds a ``/``.
        None: the folder ``data/<kind>`` itself.
    error : type
        The :class:`DataFileError` subclass to raise.

    Raises
    ------
    DataFileError
        The file does not exist; for a name, the message lists the sets in ``data/<kind>``.
    """
    folder = DATA_ROOT / kind
    if name_or_path is None:
        return folder
    if isinstance(name_or_path, Path) or (isinstance(name_or_path, str) and
                                          (name_or_path.endswith(".toml") or "/" in name_or_path)):
        p = Path(name_or_path)
        if not p.is_file():
            raise error(f"{error.what} {str(p)!r} does not exist; available in data/{kind}: {available(kind)}",
                        path=p, value=str(name_or_path))
        return p
    if not isinstance(name_or_path, str) or not name_or_path:
        raise error(f"{error.noun} {name_or_path!r} is not a name or a path; available in data/{kind}: "
                    f"{available(kind)}", value=name_or_path)
    p = folder / f"{name_or_path}.toml"
    if not p.is_file():
        raise error(f"unknown {error.noun} {name_or_path!r}: {str(p)!r} does not exist; available in data/{kind}: "
                    f"{available(kind)}", path=p, value=name_or_path, allowed=", ".join(available(kind)))
    return p


def available(kind: str, suffix: str = ".toml") -> list:
    """Names (file stems) of the ``*<suffix>`` files in ``data/<kind>``, sorted."""
    return sorted(p.stem for p in (DATA_ROOT / kind).glob(f"*{suffix}"))


def load_toml(path, *, error: type = DataFileError) -> dict:
    """The parsed TOML document of ``path``; ``error`` names the file when it is missing or not valid TOML."""
    p = Path(path)
    try:
        return tomllib.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise error(f"{error.what} {str(p)!r} does not exist", path=p) from None
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{error.what} {str(p)!r} is not valid TOML: {exc}", path=p) from None


# ---------------------------------------------------------------------------------------------------------------
# the reader


class _Context:
    def __init__(self, path, error: type):
        self.path, self.error, self.sources = Path(path), error, {}

    def fail(self, parts, problem: str, **kw):
        raise self.error.at(self.path, parts, problem, **kw)

    def check(self, check, parts, x: float, unit: str) -> float:
        try:
            return check(_dotted(parts), x, unit)
        except ParameterError as err:
            range_error = self.error.range_error or DataParameterError
            raise range_error(self.path, err, self.error.what) from None

    def source(self, parts, entry: dict, key: str = "source") -> str:
        src = entry.get(key)
        if not isinstance(src, str) or not src.strip():
            self.fail(parts, f"missing {key!r} ({_SOURCE_KINDS})", value=entry)
        return src.strip()


class _Node:
    required = True
    default = _NOTHING

    def siblings(self) -> tuple:
        """Keys of the enclosing table this node reads besides its own."""
        return ()

    def read(self, ctx: _Context, raw, parts: tuple, table: dict):
        raise NotImplementedError


def _quantity_si(quantity) -> str:
    return SI_UNIT[quantity if isinstance(quantity, str) else quantity[0]]


class Value(_Node):
    """A number with its unit and source, ``{ value = ..., unit = "...", source = "..." }``, read in SI.

    Parameters
    ----------
    quantity : str or tuple of str
        A quantity of :data:`~workbench.params.units.UNITS` (``"length"``), or several that are all
        accepted (a contact law's K is a stiffness or a Hertz constant).
    check : callable, optional
        ``check(name, value_si, si_unit)`` returning the value or raising ParameterError, e.g.
        :func:`~workbench.params.positive`; ``name`` is the dotted key.
    units : tuple of str, optional
        Only these spellings (``("Pa",)`` for a file kept in SI).
    text : bool
        A text value (``{ value = "1:40", source = "..." }``, no unit) is allowed too.
    also : tuple of str
        Further fields the entry may carry beside value, unit and source (``status``), not read.
    required : bool
        A default makes the key optional.
    default : object, optional
        Returned when the key is absent (absent and no default: the key is left out of the values).
    """

    def __init__(self, quantity, *, check=None, units: tuple | None = None, text: bool = False,
                 also: tuple = (), required: bool = True, default=_NOTHING):
        units_of(quantity)  # an unknown quantity fails here, when the schema is written
        self.quantity, self.check, self.units, self.text, self.also = quantity, check, units, text, tuple(also)
        self.required, self.default = required and default is _NOTHING, default

    def read(self, ctx, raw, parts, table):
        if not isinstance(raw, dict) or "value" not in raw:
            ctx.fail(parts, 'expected a table { value = ..., unit = "...", source = "..." }', value=raw)
        src = ctx.source(parts, raw)
        known = ("value", "unit", "source") + self.also
        extra = [k for k in raw if k not in known]
        if extra:
            ctx.fail(parts, f"unknown fields {extra}", allowed=", ".join(known))
        value, unit = raw["value"], raw.get("unit")
        if isinstance(value, str) and self.text:
            if "unit" in raw:
                ctx.fail(parts, f"a text value takes no unit (got unit {unit!r})", value=value)
            ctx.sources[_dotted(parts)] = src
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            ctx.fail(parts, f"value {value!r} is not a number" + (" or text" if self.text else ""),
                     allowed=f"{describe(self.quantity)} with its unit")
        if "unit" not in raw:
            ctx.fail(parts, f"numeric value {value!r} needs a 'unit'",
                     allowed=f"units for {describe(self.quantity)}: {list(self.units or units_of(self.quantity))}")
        if self.units is not None and unit not in self.units:
            ctx.fail(parts, f"unit {unit!r} is not one this file may use", allowed=f"{list(self.units)}")
        try:
            x = to_si(value, unit, self.quantity)
        except UnitError as err:
            ctx.fail(parts, str(err))
        if self.check is not None:
            x = ctx.check(self.check, parts, x, _quantity_si(self.quantity))
        ctx.sources[_dotted(parts)] = src
        return x


class Text(_Node):
    """A text with its source, ``{ value = "...", source = "..." }``, read as the str."""

    def __init__(self, *, required: bool = True, default=_NOTHING):
        self.required, self.default = required and default is _NOTHING, default

    def read(self, ctx, raw, parts, table):
        if not isinstance(raw, dict) or not isinstance(raw.get("value"), str):
            ctx.fail(parts, 'expected a table { value = "...", source = "..." }', value=raw)
        extra = [k for k in raw if k not in ("value", "source")]
        if extra:
            ctx.fail(parts, f"unknown fields {extra} for a text value", allowed="value, source")
        ctx.sources[_dotted(parts)] = ctx.source(parts, raw)
        return raw["value"]


_TYPE_NAMES = {str: "a string", int: "a whole number", float: "a number", list: "an array", dict: "a table",
               bool: "true or false"}


class Plain(_Node):
    """A bare TOML value with neither unit nor source: a name, a title, a count, a reference to another file.

    Parameters
    ----------
    kind : type or tuple of type
        ``str``, ``int`` (true/false is not a whole number), ``list``, ...
    choices : tuple, optional
        The values allowed.
    nonblank : bool
        A str must hold more than white space.
    required : bool
    default : object, optional
    """

    def __init__(self, kind=str, *, choices: tuple | None = None, nonblank: bool = False, required: bool = True,
                 default=_NOTHING):
        self.kind = kind if isinstance(kind, tuple) else (kind,)
        self.choices, self.nonblank = choices, nonblank
        self.required, self.default = required and default is _NOTHING, default

    def read(self, ctx, raw, parts, table):
        ok = isinstance(raw, self.kind) and not (isinstance(raw, bool) and bool not in self.kind)
        if not ok:
            ctx.fail(parts, "wrong type", value=raw, allowed=" or ".join(_TYPE_NAMES.get(k, k.__name__)
                                                                          for k in self.kind))
        if self.nonblank and isinstance(raw, str) and not raw.strip():
            ctx.fail(parts, "is blank", value=raw, allowed="a non-empty text")
        if self.choices is not None and raw not in self.choices:
            ctx.fail(parts, f"{raw!r} is not one of {list(self.choices)}", value=raw,
                     allowed=", ".join(repr(c) for c in self.choices))
        return raw


@dataclass(frozen=True)
class PointList:
    """Points read by :class:`Points`: abscissae and ordinates in SI (float arrays) and their source text."""

    x: np.ndarray
    y: np.ndarray
    source: str


class Points(_Node):
    """A list of ``[x, y]`` pairs whose units and source are keys beside it in the same table.

    Parameters
    ----------
    x, y : str
        Quantities of the abscissa and the ordinate.
    units : str
        Key of ``[x_unit, y_unit]`` (shared by all point lists of the table).
    source : str
        Key of the source text of the points.
    required : bool
    """

    def __init__(self, x: str, y: str, *, units: str = "units", source: str = "source", required: bool = True):
        units_of(x), units_of(y)
        self.x, self.y, self.units, self.source, self.required = x, y, units, source, required

    def siblings(self):
        return (self.units, self.source)

    def read(self, ctx, raw, parts, table):
        src = table.get(self.source)
        if not isinstance(src, str) or not src.strip():
            ctx.fail(parts, f"has no {self.source!r} beside it ({_SOURCE_KINDS})", value=src if src else _NOTHING)
        units = table.get(self.units)
        hint = (f"{self.units} = [x_unit, y_unit]: x units for {describe(self.x)}: {units_of(self.x)}, "
                f"y units for {describe(self.y)}: {units_of(self.y)}")
        if not isinstance(units, list) or len(units) != 2:
            ctx.fail(parts[:-1] + (self.units,), f"needs {self.units} = [x_unit, y_unit] for "
                                                 f"{parts[-1]}", value=units if units is not None else _NOTHING,
                     allowed=hint)
        try:
            fx, fy = to_si(1.0, units[0], self.x), to_si(1.0, units[1], self.y)
        except UnitError as err:
            ctx.fail(parts[:-1] + (self.units,), str(err), value=units)
        try:
            arr = np.asarray(raw, dtype=float)
        except (TypeError, ValueError):
            arr = None
        if arr is None or arr.ndim != 2 or arr.shape[1] != 2:
            ctx.fail(parts, "must be a list of [x, y] pairs", value=raw)
        ctx.sources[_dotted(parts)] = src.strip()
        return PointList(arr[:, 0] * fx, arr[:, 1] * fy, src.strip())


class Tabulated(_Node):
    """A tabulated law as one inline table: ``{ <x> = [...], <x>_unit = "...", <y> = [...], <y>_unit = "...",
    symmetry = "...", source = "..." }`` with exactly one abscissa and one ordinate of the names given.

    Parameters
    ----------
    x, y : dict
        Allowed abscissa / ordinate names -> quantity (``{"velocity": "velocity"}``, ``{"force": "force"}``).

    Returns (when read) a dict with ``x_name, x, y_name, y`` (tuples of floats in SI), ``symmetry`` and
    ``source``.
    """

    def __init__(self, x: dict, y: dict, *, required: bool = True, default=_NOTHING):
        for q in (*x.values(), *y.values()):
            units_of(q)
        self.x, self.y = dict(x), dict(y)
        self.required, self.default = required and default is _NOTHING, default

    def read(self, ctx, raw, parts, table):
        x0, y0 = next(iter(self.x)), next(iter(self.y))
        if not isinstance(raw, dict):
            ctx.fail(parts, f"expected a curve table {{ {x0} = [...], {x0}_unit = ..., {y0} = [...], "
                            f"{y0}_unit = ..., symmetry = ..., source = ... }}", value=raw)
        names = []
        for axis, options in (("abscissa", self.x), ("ordinate", self.y)):
            given = [a for a in options if a in raw]
            if len(given) != 1:
                ctx.fail(parts, f"a curve needs exactly one {axis} of {list(options)}, got {given}")
            names.append(given[0])
        xn, yn = names
        allowed = [xn, f"{xn}_unit", yn, f"{yn}_unit", "symmetry", "source"]
        missing = [k for k in allowed if k not in raw]
        if missing:
            ctx.fail(parts, f"curve is missing {missing}", allowed=", ".join(allowed))
        extra = [k for k in raw if k not in allowed]
        if extra:
            ctx.fail(parts, f"unknown fields {extra}", allowed=", ".join(allowed))
        src = ctx.source(parts, raw)
        points = {}
        for name, quantity in ((xn, self.x[xn]), (yn, self.y[yn])):
            try:
                f = to_si(1.0, raw[f"{name}_unit"], quantity)
            except UnitError as err:
                ctx.fail(parts + (f"{name}_unit",), str(err))
            values = raw[name]
            if not isinstance(values, list) or any(isinstance(v, bool) or not isinstance(v, (int, float))
                                                   for v in values):
                ctx.fail(parts + (name,), "expected a list of numbers", value=values)
            points[name] = tuple(float(v) * f for v in values)
        ctx.sources[_dotted(parts)] = src
        return {"x_name": xn, "x": points[xn], "y_name": yn, "y": points[yn], "symmetry": raw["symmetry"],
                "source": src}


class Table(_Node):
    """A table of named fields (a ``[section]``, an inline table, or the whole file).

    Parameters
    ----------
    fields : dict
        Key -> node.
    required : bool
    extra : {"error", "ignore"}
        What a key that is not a field does: an error naming it (default), or nothing (the file holds
        other things this reader does not need).
    record : str, optional
        Name of the record the table fills, for messages.
    """

    def __init__(self, fields: dict, *, required: bool = True, extra: str = "error", record: str | None = None):
        if extra not in ("error", "ignore"):
            raise ValueError(f"extra = {extra!r}: 'error' or 'ignore'")
        self.fields, self.required, self.extra, self.record = dict(fields), required, extra, record

    def _known(self) -> list:
        known = list(self.fields)
        for node in self.fields.values():
            known += [k for k in node.siblings() if k not in known]
        return known

    def read(self, ctx, raw, parts, table=None):
        if not isinstance(raw, dict):
            ctx.fail(parts, "expected a table", table=True, value=raw)
        here = _section_name(parts) if parts else "the file"
        unknown = [k for k in raw if k not in self._known()] if self.extra == "error" else []
        for name, node in self.fields.items():
            if name in raw or not node.required:
                continue
            problem = f"(required in {here}: {', '.join(k for k, n in self.fields.items() if n.required)})"
            if unknown:  # most often the missing key is there, misspelt
                problem += f"; not keys of {here}: {unknown}"
            if isinstance(node, (Table, TableOf, ArrayOf)):
                ctx.fail(parts, f"missing section [{_dotted(parts + (name,))}] {problem}", table=True)
            ctx.fail(parts + (name,), f"missing {problem}")
        if unknown:
            what = f"a key of {here}" + (f" (a {self.record})" if self.record else "")
            ctx.fail(parts + (unknown[0],), f"not {what}", allowed=", ".join(sorted(self._known())))
        out = {}
        for name in raw:
            node = self.fields.get(name)
            if node is not None:
                out[name] = node.read(ctx, raw[name], parts + (name,), raw)
        for name, node in self.fields.items():
            if name not in out and node.default is not _NOTHING:
                out[name] = node.default
        return out


class TableOf(_Node):
    """Tables keyed by a name, ``[draft_gears.<name>]``: read as ``{name: values}`` in file order."""

    def __init__(self, table: Table, *, required: bool = True, nonempty: bool = True):
        self.table, self.required, self.nonempty = table, required, nonempty
        self.default = {} if not required else _NOTHING

    def read(self, ctx, raw, parts, table=None):
        if not isinstance(raw, dict):
            ctx.fail(parts, "expected tables [" + _dotted(parts) + ".<name>]", table=True, value=raw)
        if self.nonempty and not raw:
            ctx.fail(parts, f"needs at least one [{_dotted(parts)}.<name>]", table=True)
        return {name: self.table.read(ctx, sub, parts + (name,)) for name, sub in raw.items()}


class ArrayOf(_Node):
    """An array of tables, ``[[route.curves]]``: read as a list of values."""

    def __init__(self, table: Table, *, required: bool = True, nonempty: bool = True):
        self.table, self.required, self.nonempty = table, required, nonempty
        self.default = [] if not required else _NOTHING

    def read(self, ctx, raw, parts, table=None):
        if not isinstance(raw, list) or (self.nonempty and not raw):
            ctx.fail(parts, f"needs an array of tables [[{_dotted(parts)}]]", table=True, value=raw)
        return [self.table.read(ctx, sub, parts + (k,)) for k, sub in enumerate(raw)]


class Either(_Node):
    """The first of several nodes that reads the entry (e.g. a value, or a reference to another file)."""

    def __init__(self, *options: _Node, required: bool = True, default=_NOTHING):
        self.options = options
        self.required, self.default = required and default is _NOTHING, default

    def read(self, ctx, raw, parts, table):
        first = None
        for node in self.options:
            saved = dict(ctx.sources)
            try:
                return node.read(ctx, raw, parts, table)
            except DataFileError as err:
                ctx.sources = saved
                first = first or err
        raise first


def record_table(cls, quantities: dict, *, checks: dict | None = None, text: tuple = (), **options) -> Table:
    """A :class:`Table` of the init fields of a dataclass, each a :class:`Value` of the quantity given.

    A field with a default may be left out of the file (the record's default applies). Every init field
    needs a quantity, so adding a field to the record without saying its quantity fails at import.

    Parameters
    ----------
    cls : type
        A dataclass.
    quantities : dict
        Field -> quantity (or tuple of quantities); None for a field that is only a text with a source
        (a :class:`Text`, e.g. a contact law's ``kind = { value = "flores", source = ... }``).
    checks : dict, optional
        Field -> ``check`` (see :class:`Value`); the record's own ``__post_init__`` usually checks.
    text : tuple of str
        Fields that may be text (``inclination = { value = "1:40", source = ... }``).
    **options
        Passed to :class:`Table` (``required``, ``extra``); ``record`` defaults to the class name.
    """
    names = [f.name for f in fields(cls) if f.init and not f.name.startswith("_")]
    if set(quantities) != set(names):
        raise KeyError(f"quantities of {cls.__name__}: missing {sorted(set(names) - set(quantities))}, "
                       f"not fields {sorted(set(quantities) - set(names))}")
    defaults = {f.name for f in fields(cls) if f.default is not MISSING or f.default_factory is not MISSING}
    checks = checks or {}
    options.setdefault("record", cls.__name__)
    def node(n):
        if quantities[n] is None:
            return Text(required=n not in defaults)
        return Value(quantities[n], check=checks.get(n), text=n in text, required=n not in defaults)

    return Table({n: node(n) for n in names}, **options)


def read_sourced(doc: dict, schema: Table, *, path, error: type = DataFileError) -> tuple[dict, dict]:
    """:func:`read_sourced_toml` for a document already parsed (e.g. after reading its ``kind``)."""
    ctx = _Context(path, error)
    values = schema.read(ctx, doc, ())
    return values, ctx.sources


def read_sourced_toml(path, schema: Table, *, error: type = DataFileError) -> tuple[dict, dict]:
    """Read a TOML file of ``{ value, unit, source }`` entries against a schema.

    Parameters
    ----------
    path : str or Path
    schema : Table
        The whole file (see the module docstring).
    error : type
        The :class:`DataFileError` subclass to raise (its ``what`` names the file in messages).

    Returns
    -------
    values : dict
        As the schema: floats in SI for :class:`Value`, nested dicts and lists for the tables.
    sources : dict
        Dotted key (``'sleeper.spacing'``) -> source text, in the order read.

    Raises
    ------
    DataFileError
        (``error``) missing file, invalid TOML, missing or unknown section, key or field, missing source,
        unknown unit or a unit of the wrong quantity, wrong type: names the file, section, key, the value
        found and what is allowed.
    DataParameterError
        (``error.range_error``) a value a ``check`` refuses.
    """
    return read_sourced(load_toml(path, error=error), schema, path=path, error=error)
