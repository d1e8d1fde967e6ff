"""Parameters: read from the data files, validated, with the source of every value.

DESIGN's first step, ``data/*.toml --> params (load, validate, provenance)``:

- :mod:`.validate`: ``ParameterError`` and the checks every constructor calls
  (``finite``, ``positive``, ``non_negative``, ``in_range``, ``choice``, ``real``);
- :mod:`.units`: the one table of unit spellings, ``to_si(value, unit, quantity)``;
- :mod:`.sourced`: ``Source`` and the record mixin ``Sourced`` (``source(key)``, ``assumed()``);
- :mod:`.files`: ``DATA_ROOT``, ``data_path(kind, name)``, ``available(kind)`` and the one reader
  ``read_sourced_toml(path, schema) -> (values, sources)`` with its schema nodes.
"""

from .files import (
    DATA_ROOT,
    ArrayOf,
    DataFileError,
    DataParameterError,
    Either,
    Plain,
    PointList,
    Points,
    Table,
    TableOf,
    Tabulated,
    Text,
    Value,
    available,
    data_path,
    load_toml,
    read_sourced,
    read_sourced_toml,
    record_table,
)
from .sourced import Source, Sourced, SourcedRecord
from .units import SI_UNIT, UNITS, UnitError, to_si
from .validate import ParameterError, choice, finite, in_range, non_negative, positive, real


__all__ = [
    "ParameterError", "choice", "finite", "in_range", "non_negative", "positive", "real",
    "Source", "Sourced", "SourcedRecord",
    "SI_UNIT", "UNITS", "UnitError", "to_si",
    "DATA_ROOT", "DataFileError", "DataParameterError", "available", "data_path", "load_toml",
    "read_sourced", "read_sourced_toml", "record_table",
    "ArrayOf", "Either", "Plain", "PointList", "Points", "Table", "TableOf", "Tabulated", "Text", "Value",
]
