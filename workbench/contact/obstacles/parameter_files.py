"""Obstacle and device parameter files: TOML tables of ``{value, unit, source}`` entries in ``data/obstacles/``.

:func:`read_parameter_sections` reads named sections into records through the workbench's one reader
(:func:`workbench.params.read_sourced_toml`): each record class names the quantity of each of its
fields in ``FILE_QUANTITIES``, every value is converted to SI by the one unit table, and the source of
every value is kept. A file that cannot be used raises :class:`ObstacleParameterFileError` naming the
file, section, key, value and what is allowed. The obstacle sets
(:func:`~workbench.contact.obstacles.load_obstacle_parameters`) and the guard-rail device
(:func:`workbench.devices.load_guard_rail_parameters`) read their files through it.
"""

from __future__ import annotations

from pathlib import Path

from ... import params as _p

KIND = "obstacles"   # the data folder: data/obstacles


class ObstacleParameterFileError(_p.DataFileError):
    """An obstacle parameter file that cannot be used: names the file and the entry."""

    what = "obstacle parameter file"
    noun = "obstacle parameter set"


def parameter_file(name_or_path) -> Path:
    """``data/obstacles/<name>.toml`` or a path (ObstacleParameterFileError listing the sets if missing)."""
    return _p.data_path(KIND, name_or_path, error=ObstacleParameterFileError)


def read_parameter_sections(path, sections: dict, *, top: tuple = ("title",), others: str = "error") -> tuple:
    """Read ``{section: record class}`` from a TOML file of ``{value, unit, source}`` entries.

    ``top`` names the plain top-level keys the file may hold besides the sections (texts); any other
    top-level key or section is an error, unless ``others="ignore"`` (a file of several sets read one
    at a time). Returns ``(doc, built, sources)``: the raw document,
    ``{section: record}`` and the ``('section.key', source)`` pairs in file order.
    """
    path = Path(path)
    schema = _p.Table({**{k: _p.Plain(str, required=False) for k in top},
                       **{s: _p.record_table(cls, cls.FILE_QUANTITIES) for s, cls in sections.items()}},
                      extra=others)
    doc = _p.load_toml(path, error=ObstacleParameterFileError)
    values, sources = _p.read_sourced(doc, schema, path=path, error=ObstacleParameterFileError)
    built = {}
    for section, cls in sections.items():
        try:
            built[section] = cls(**values[section])
        except TypeError as exc:
            raise ObstacleParameterFileError.at(path, (section,), str(exc), table=True) from None
    return doc, built, tuple(sources.items())
