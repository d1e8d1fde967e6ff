"""Obstacle and device parameter files: TOML tables of ``{value, unit, source}`` entries in ``data/obstacles/``.

:func:`read_parameter_sections` reads named sections into records, converting each value to SI by
its unit (:data:`UNIT_FACTORS`) and keeping the source of every value; a file that cannot be used
raises :class:`ObstacleParameterFileError` naming the file and the entry. The obstacle sets
(:func:`~workbench.contact.obstacles.load_obstacle_parameters`) and the guard-rail device
(:func:`workbench.devices.load_guard_rail_parameters`) read their files through it.
"""

from __future__ import annotations

import tomllib
from dataclasses import fields
from pathlib import Path

DATA_DIR = Path(__file__).resolve().parents[3] / "data" / "obstacles"

#: units an obstacle parameter file may use, with their factor to SI
UNIT_FACTORS = {
    "m": 1.0, "mm": 1e-3, "m/s": 1.0, "N/m": 1.0, "MN/m": 1e6, "kN/mm": 1e6, "N s/m": 1.0, "kN s/m": 1e3,
    "N/m^1.5": 1.0, "N/m^3": 1.0, "N/mm^3": 1e9, "kg/m^3": 1.0, "kg": 1.0, "t": 1e3, "kg m^2": 1.0,
    "MPa": 1e6, "-": 1.0,
}


class ObstacleParameterFileError(ValueError):
    """An obstacle parameter file that cannot be used: names the file and the entry."""


def _file_entry(where: str, entry):
    if not isinstance(entry, dict) or "value" not in entry:
        raise ObstacleParameterFileError(f"{where}: expected a table {{ value = ..., unit = ..., source = ... }}, "
                                         f"got {entry!r}")
    src = entry.get("source", "")
    if not isinstance(src, str) or not src.strip():
        raise ObstacleParameterFileError(f"{where}: missing 'source' (a paper and section, a standard, a data "
                                         f"sheet, 'derived: <how>' or 'assumed: <reason>')")
    unknown = set(entry) - {"value", "unit", "source"}
    if unknown:
        raise ObstacleParameterFileError(f"{where}: unknown fields {sorted(unknown)}; allowed: value, unit, source")
    value, unit = entry["value"], entry.get("unit")
    if isinstance(value, str):
        if unit is not None:
            raise ObstacleParameterFileError(f"{where}: a text value takes no unit (got {unit!r})")
        return value, src
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ObstacleParameterFileError(f"{where}: value {value!r} is not a number or text")
    if unit not in UNIT_FACTORS:
        raise ObstacleParameterFileError(f"{where}: unit {unit!r} is not known; use one of {list(UNIT_FACTORS)}")
    return float(value) * UNIT_FACTORS[unit], src


def read_parameter_sections(path: Path, sections: dict) -> tuple:
    """Read ``{section: record class}`` from a TOML file of ``{value, unit, source}`` entries.

    Returns ``(doc, built, sources)``: the raw document, ``{section: record}``
    and the ``('section.key', source)`` pairs. Raises
    :class:`ObstacleParameterFileError` naming the file and entry.
    """
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ObstacleParameterFileError(f"parameter file {str(path)!r} is not valid TOML: {exc}") from None
    built, sources = {}, []
    for section, cls in sections.items():
        if section not in doc or not isinstance(doc[section], dict):
            raise ObstacleParameterFileError(f"parameter file {str(path)!r}: missing section [{section}]")
        allowed = {f.name for f in fields(cls) if f.init}
        kwargs = {}
        for key, entry in doc[section].items():
            if key not in allowed:
                raise ObstacleParameterFileError(f"parameter file {str(path)!r}: [{section}] {key} is not a "
                                                 f"parameter of {cls.__name__}; allowed: {sorted(allowed)}")
            kwargs[key], src = _file_entry(f"parameter file {str(path)!r}, [{section}] {key}", entry)
            sources.append((f"{section}.{key}", src))
        try:
            built[section] = cls(**kwargs)
        except TypeError as exc:
            raise ObstacleParameterFileError(f"parameter file {str(path)!r}: [{section}] {exc}") from None
    return doc, built, tuple(sources)
