"""The one provenance mixin: source(key) -> Source, assumed() -> dict, for pairs or mappings of str or Source."""

from dataclasses import dataclass
from types import MappingProxyType

import pytest

from workbench.params import ParameterError, Source, Sourced, SourcedRecord


@dataclass(frozen=True)
class _Record(Sourced):
    name: str
    sources: object


@pytest.mark.parametrize("sources", [
    (("a", "paper Table 1"), ("b", "assumed: no value published")),                   # pairs of text
    (("a", Source("paper Table 1")), ("b", Source("assumed: no value published"))),   # pairs of Source
    MappingProxyType({"a": "paper Table 1", "b": "Assumed: no value published"}),     # a mapping
])
def test_source_and_assumed_answer_the_same_for_every_storage(sources):
    r = _Record("r", sources)
    assert r.source("a") == Source("paper Table 1")
    assert r.source("b").assumed
    assert list(r.assumed()) == ["b"] and r.assumed()["b"].lower().startswith("assumed")


def test_unknown_key_lists_the_documented_ones():
    with pytest.raises(KeyError, match=r"_Record 'r': no source for 'c'; documented: \['a', 'b'\]"):
        _Record("r", (("a", "x"), ("b", "y"))).source("c")


def test_the_former_name_is_the_same_mixin():
    assert SourcedRecord is Sourced


def test_a_blank_source_is_refused():
    with pytest.raises(ParameterError, match="'source'"):
        Source("  ")
