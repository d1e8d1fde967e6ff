"""Provenance of parameter values: :class:`Source` and the one record mixin :class:`Sourced`."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from .validate import ParameterError


@dataclass(frozen=True)
class Source:
    """Where a parameter value comes from: a paper and table, a standard, a data sheet, or ``assumed``."""

    text: str

    def __post_init__(self):
        if not self.text or not self.text.strip():
            raise ParameterError("source", self.text, "a non-empty description of where the value comes from")

    @property
    def assumed(self) -> bool:
        return self.text.strip().lower().startswith("assumed")


def _as_source(value) -> Source:
    return value if isinstance(value, Source) else Source(str(value))


class Sourced:
    """Mixin for a record whose values each carry a source.

    The record needs ``sources``: ``(key, source)`` pairs or a mapping ``key -> source``, each source a
    :class:`Source` or its text, as the data loaders build them (keys are ``'section.key'`` for a whole
    file, the parameter name for a record read from one section). ``name`` is used in messages.
    """

    def _source_items(self) -> list:
        sources = self.sources
        return list(sources.items()) if isinstance(sources, Mapping) else [tuple(kv) for kv in sources]

    def source(self, key: str) -> Source:
        """Where the value ``key`` comes from; a KeyError listing the documented keys otherwise."""
        for k, s in self._source_items():
            if k == key:
                return _as_source(s)
        raise KeyError(f"{type(self).__name__} {getattr(self, 'name', '')!r}: no source for {key!r}; "
                       f"documented: {[k for k, _ in self._source_items()]}")

    def assumed(self) -> dict:
        """Every value whose source is marked ``assumed`` (key -> source text)."""
        out = {}
        for k, s in self._source_items():
            src = _as_source(s)
            if src.assumed:
                out[k] = src.text
        return out


#: the former name of :class:`Sourced` (``source()`` returned the text, ``assumed()`` a list of keys)
SourcedRecord = Sourced
