"""symflight.io.schema, the validator under the deck and study schemas, and what a cold
command loads."""

from __future__ import annotations

import pickle
import subprocess
import sys
from typing import Any

import pytest

from symflight.io.deck import DeckSpec, ThrottleRange, load_deck
from symflight.io.schema import Field, SchemaError, Strict, model_validator

A310 = "aircraft/a310.yaml"


class _Inner(Strict):
    n: int = 0
    s: str | None = None


class _Outer(Strict):
    first: _Inner
    mapping: dict[str, Any] = {}
    items: list[int] = []
    klass: str = Field("I", alias="class")

    @model_validator(mode="after")
    def _small(self) -> _Outer:
        if self.first.n > 10:
            raise ValueError("expected at most 10")
        return self


def _errors(tree: Any) -> list[tuple[tuple, str]]:
    with pytest.raises(SchemaError) as info:
        _Outer.model_validate(tree)
    return info.value.errors


def test_whole_numbers_as_pydantic_took_them():
    for given, expected in [(5, 5), (5.0, 5), ("5", 5), (" 7 ", 7), ("-5.00", -5)]:
        assert _Outer.model_validate({"first": {"n": given}}).first.n == expected
    for given in [5.5, "1e3", "abc", None, [1]]:
        assert _errors({"first": {"n": given}})[0][1].startswith("expected a whole number")
    # booleans are not numbers (as a Quantity refuses them): issue 17's times: {q_hat: true}
    assert _errors({"first": {"n": True}})[0][1] == "expected a whole number, found true"
    assert _errors({"first": {"n": float("inf")}})[0][1] == (
        "input should be a finite number, found inf"
    )


def test_every_error_is_collected_with_its_key_path():
    errors = _errors({"first": {"n": "x", "zz": 1, "s": 3}, "items": [1, "b"], "klass": "II"})
    assert errors == [
        (("first", "n"), "expected a whole number, found 'x'"),
        (("first", "s"), "expected a string, found 3"),
        (("first", "zz"), "unknown key; expected one of: n, s"),
        (("items", 1), "expected a whole number, found 'b'"),
        (("klass",), "unknown key; did you mean 'class'?"),
    ]
    assert _errors({}) == [(("first",), "missing required key")]
    assert _errors([]) == [((), "expected a mapping of keys, found a list")]
    assert _errors({"first": {"n": 11}}) == [((), "expected at most 10")]


def test_instances_are_frozen_comparable_and_pickle():
    one = _Outer.model_validate({"first": {"n": 1}, "class": "II", "mapping": {"a": [1]}})
    assert one.klass == "II" and one.mapping == {"a": [1]}
    assert one.model_dump(by_alias=True)["class"] == "II"
    with pytest.raises(TypeError):
        one.klass = "III"  # type: ignore[misc]
    assert pickle.loads(pickle.dumps(one)) == one
    assert _Outer.model_validate({"first": {}}).mapping == {}  # defaults are not shared
    assert (
        _Outer.model_validate({"first": {}}).mapping is not _Outer.model_fields["mapping"].default
    )
    with pytest.raises(ValueError, match="expected"):
        ThrottleRange(min=1.0, max=0.0)


def test_a_deck_pickles_and_its_spec_compares():
    deck = load_deck(A310, {"mass.m": "130 t"})
    again = pickle.loads(pickle.dumps(deck))
    assert again == deck and again.spec == deck.spec and again["mass.m"] == 130000.0
    assert isinstance(deck.spec, DeckSpec) and hash(deck.spec.mass) == hash(again.spec.mass)


def test_a_cold_linearize_loads_no_plotting_table_study_or_schema_library():
    code = (
        "import sys, io, contextlib; from symflight.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    main(['linearize', {A310!r}, '-c', 'V=250', '-c', 'H=4000'])\n"
        "heavy = ('matplotlib', 'pyarrow', 'pandas', 'scipy', 'dask', 'pydantic', 'tqdm', "
        "'symflight.study', 'symflight.report', 'symflight.analysis.simulate', "
        "'symflight.criteria', 'difflib', 'json')\n"
        "print(sorted(m for m in heavy if m in sys.modules))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"
