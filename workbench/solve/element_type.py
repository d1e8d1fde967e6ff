"""What an element type declares to the engine: named table columns, outputs, states, parameters, compiled hooks.

Every module under :mod:`.elements` defines one :class:`ElementType` as
``TYPE`` next to its compiled ``evaluate`` and its public ``add(builder, ...)``;
:data:`.elements.ELEMENT_TYPES` lists them in evaluation order, and the
engine's dispatch (``SystemArrays``, ``Work``, the element loop of the
right-hand side, the energy sums, the accepted-step hooks) is generated from
that list (:mod:`.codegen` -> ``solve/generated/dispatch.py``).

The compiled ``evaluate`` of a type is called as::

    evaluate(it, ft, nodes, index, g0, y, dy, kin, R, TT, geo, eout, *extra)

``it``/``ft`` its int and float tables (rows = elements, common columns of
:mod:`.layout` first, then its own :class:`Columns`), ``nodes, index, g0`` the
curve tables, ``y``/``dy`` the state and its rate (internal states), ``kin``,
``R``, ``TT``, ``geo`` the body kinematics, rotations, track frames and the
attachment scratch, ``eout`` the element outputs; ``extra`` are the fields
named in :attr:`ElementType.evaluate_args` (``"S.<field>"`` of the System
arrays, ``"W.<field>"`` of the run scratch). It adds forces and moments of
both bodies to ``kin`` (equal and opposite), writes its outputs at
``it[e, OUT]`` and returns ``(elastic energy [J], dissipated power [W],
support power [W])``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from .. import params as _p
from .layout import ACTIVE, COMMON_FLOAT_COLUMNS, COMMON_INT_COLUMNS, FLOAT_SPECIFIC, INT_SPECIFIC


@dataclass(frozen=True)
class Columns:
    """Named columns of one element table: the common columns, then the type's own, in declaration order.

    ``Columns.of(INT_SPECIFIC, arrangement=1, flip=2)`` gives ``cols["flip"] == INT_SPECIFIC + 1`` (the
    first of its two columns) and ``cols.n`` the table width.
    """

    common: tuple   # ((name, index, width), ...) of the common columns
    specific: tuple  # ((name, width), ...)
    start: int

    @classmethod
    def of(cls, start: int, common: tuple = (), **widths) -> "Columns":
        for name, w in widths.items():
            if not (isinstance(w, int) and w >= 1):
                raise ValueError(f"column {name!r}: width {w!r} must be an int >= 1")
        return cls(common=tuple(common), specific=tuple(widths.items()), start=start)

    def _table(self) -> dict:
        out = {name: (index, width) for name, index, width in self.common}
        k = self.start
        for name, w in self.specific:
            if name in out:
                raise ValueError(f"column {name!r} is declared twice")
            out[name] = (k, w)
            k += w
        return out

    def __getitem__(self, name: str) -> int:
        try:
            return self._table()[name][0]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.names)}") from None

    def __contains__(self, name) -> bool:
        return name in self._table()

    def width(self, name: str) -> int:
        return self._table()[name][1]

    @property
    def names(self) -> tuple:
        return tuple(self._table())

    @property
    def n(self) -> int:
        """Width of the table [columns]."""
        return self.start + sum(w for _n, w in self.specific)


def int_columns(**widths) -> Columns:
    """The int columns of a type: the common ones (:data:`.layout.COMMON_INT_COLUMNS`) and ``widths``."""
    return Columns.of(INT_SPECIFIC, COMMON_INT_COLUMNS, **widths)


def float_columns(**widths) -> Columns:
    """The float columns of a type: the common ones (:data:`.layout.COMMON_FLOAT_COLUMNS`) and ``widths``."""
    return Columns.of(FLOAT_SPECIFIC, COMMON_FLOAT_COLUMNS, **widths)


@dataclass(frozen=True)
class ElementType:
    """Static description of one element type (Python side).

    Attributes
    ----------
    name : str
        Type name used in messages and ``System.elements``.
    key : str
        Prefix of its tables in the System arrays: ``<key>_i``, ``<key>_f``.
    module : str
        Dotted name of the module holding the compiled ``evaluate`` (and the hooks named below).
    ints, floats : Columns
        Its table columns.
    outputs : tuple of str
        Output names with units (channel ``<element>_<output>``).
    n_states : int
        Internal states per element (integrated with the bodies).
    parameters : dict
        Float columns an event may set, by name (``active`` is added for every type).
    evaluate_args : tuple of str
        Extra arguments of ``evaluate`` after the common twelve: ``"S.<field>"`` or ``"W.<field>"``.
    system_arrays, work_arrays : tuple of (str, str, str)
        Fields (name, annotation, comment with shape and units) this type adds to the System arrays and to
        the run scratch; a field may be shared by several types when declared identically.
    make_system_arrays : callable
        ``(store, rows, slot) -> dict`` of its system arrays at build time: ``store`` the builder's dict
        for this type (:meth:`SystemBuilder.type_store`), ``rows`` its rows ``(ints, floats, element)`` in
        table order, ``slot`` the body slots by name.
    make_work_arrays : callable
        ``(S) -> dict`` of its scratch for one run, from the System arrays.
    shared_work : tuple of str
        Work arrays that carry state from one evaluation to the next (the obstacle contact's impact memory,
        written at accepted steps): an evaluation with a second scratch (the dense-output samples) shares
        them instead of a copy.
    accepted_step : str
        Name of a compiled ``(S, W)`` function of the module, called once per accepted step at the
        accepted state (and at t = 0), before sampling; None: no hook.
    projects_body_j : bool
        Body j of every element is projected onto the track at every evaluation (its ``kin`` track
        columns and ``TT`` are filled by the body pass).
    """

    name: str
    key: str
    module: str
    ints: Columns
    floats: Columns
    outputs: tuple
    n_states: int = 0
    parameters: dict = field(default_factory=dict)
    evaluate_args: tuple = ()
    system_arrays: tuple = ()
    work_arrays: tuple = ()
    make_system_arrays: Callable | None = None
    make_work_arrays: Callable | None = None
    shared_work: tuple = ()
    accepted_step: str | None = None
    projects_body_j: bool = False

    def __post_init__(self):
        for k, v in self.parameters.items():
            if not (isinstance(v, int) and 0 <= v < self.floats.n):
                raise ValueError(f"{self.name}: parameter {k!r} column {v!r} outside the float table")
        for arg in self.evaluate_args:
            if not (isinstance(arg, str) and arg[:2] in ("S.", "W.") and arg[2:].isidentifier()):
                raise ValueError(f"{self.name}: evaluate argument {arg!r} must be 'S.<field>' or 'W.<field>'")

    @property
    def n_int(self) -> int:
        return self.ints.n

    @property
    def n_float(self) -> int:
        return self.floats.n

    @property
    def event_parameters(self) -> dict:
        """Event-settable float columns by name, ``active`` included."""
        return {"active": ACTIVE, **self.parameters}


class Row:
    """One element row being filled by an element's ``add``: columns set by name (see :meth:`SystemBuilder.new_row`).

    ``row["mu"] = 0.3``; a column of width n takes n values (``row["flip"] = (1, 0)``).
    :meth:`fill` sets the columns named after a generated kernel's parameters from a record's attributes
    of the same names, so the parameter order is held by the kernel registry only.
    """

    def __init__(self, etype: ElementType, name: str, body_i: str, body_j: str, ints: list, floats: list):
        self.etype, self.name, self.body_i, self.body_j = etype, name, body_i, body_j
        self.ints, self.floats = ints, floats

    def _where(self, column: str):
        if column in self.etype.floats:
            return self.floats, self.etype.floats, float
        if column in self.etype.ints:
            return self.ints, self.etype.ints, int
        raise _p.ParameterError(f"{self.name}.column", column, "a column of element type "
                                f"{self.etype.name!r}: {', '.join(self.etype.ints.names + self.etype.floats.names)}")

    def __setitem__(self, column: str, value) -> None:
        table, cols, kind = self._where(column)
        k, width = cols[column], cols.width(column)
        values = [value] if width == 1 and not isinstance(value, (tuple, list)) else list(value)
        if len(values) != width:
            raise _p.ParameterError(f"{self.name}.{column}", value, f"{width} values")
        table[k:k + width] = [kind(v) for v in values]

    def __getitem__(self, column: str):
        table, cols, _kind = self._where(column)
        k, width = cols[column], cols.width(column)
        return table[k] if width == 1 else tuple(table[k:k + width])

    def column(self, name: str) -> int:
        """Index of a float column (for ``relax``, which pairs float columns with outputs)."""
        return self.etype.floats[name]

    def fill(self, names, record, skip=()) -> None:
        """Set the float columns ``names`` (a kernel's parameter names) from ``record``'s attributes of those names."""
        for n in names:
            if n in skip:
                continue
            if not hasattr(record, n):
                raise _p.ParameterError(f"{self.name}.{n}", type(record).__name__,
                                        f"a record with an attribute {n!r} (a parameter of the element's kernel)")
            self[n] = getattr(record, n)
