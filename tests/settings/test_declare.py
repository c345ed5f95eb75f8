"""reachlab.settings.declare: one declaration per setting gives its type check, bounds, choices, messages,
repr, dict form, cache fields and Methods rows."""
from __future__ import annotations

import dataclasses

import pytest
from hypothesis import given
from hypothesis import strategies as st

from reachlab.errors import ParameterError
from reachlab.settings.declare import SettingError, Settings, odd, setting


class Demo(Settings, section="demo"):
    """A settings class of every kind."""

    count: int = setting(3, "how many", unit="samples", ge=1, le=9)
    width: int = setting(5, "odd width", ge=3, check=odd)
    rate: float = setting(0.5, "a rate", unit="1/s", gt=0.0, lt=1.0, flag="--rate")
    name: str = setting("a", "a name", choices=("a", "b"), flag="--name")
    on: bool = setting(True, "a switch", flag="--on")
    names: tuple = setting(("x",), "some names", flag="--names")
    table: dict | None = setting(None, "a table", example={"k": 1.0})
    path: str | None = setting(None, "a file", example="f.txt", cache="none")
    raw: object = setting("r", "anything the stage reads", cache="perturbed")

    def check(self):
        if self.count > self.width:
            raise self.invalid("count", f"≤ width ({self.width})")


def test_defaults_and_conversions():
    d = Demo()
    assert (d.count, d.rate, d.names, d.table, d.path) == (3, 0.5, ("x",), None, None)
    c = Demo(rate=0.25, names=["  p ", "q"], table={"k": 2}, path="")
    assert c.names == ("p", "q") and c.table == {"k": 2.0} and c.path is None and isinstance(c.rate, float)
    with pytest.raises(dataclasses.FrozenInstanceError):
        d.count = 4


@pytest.mark.parametrize("kwargs, message", [
    (dict(count=0), "demo.count: expected an integer in [1, 9], got 0"),
    (dict(count=2.0), "demo.count: expected an integer in [1, 9], got 2.0"),
    (dict(count=True), "demo.count: expected an integer in [1, 9], got True"),
    (dict(width=4), "demo.width: expected an odd number of samples, got 4"),
    (dict(width=1), "demo.width: expected an integer ≥ 3, got 1"),
    (dict(rate=1.0), "demo.rate: expected a number in (0.0, 1.0), got 1.0"),
    (dict(rate=float("inf")), "demo.rate: expected a number in (0.0, 1.0), got inf"),
    (dict(rate="0.5"), "demo.rate: expected a number in (0.0, 1.0), got '0.5'"),
    (dict(name="c"), "demo.name: expected one of a, b, got 'c'"),
    (dict(on=1), "demo.on: expected true or false, got 1"),
    (dict(names="x"), "demo.names: expected a list of strings, got 'x'"),
    (dict(names=["x", ""]), "demo.names: expected a list of strings, got ['x', '']"),
    (dict(table={"k": "1"}), "demo.table: expected a table of numbers, got {'k': '1'}"),
    (dict(name=None), "demo.name: expected one of a, b, got None"),
    (dict(count=7), "demo.count: expected ≤ width (5), got 7"),
])
def test_messages_name_the_key_what_was_expected_and_what_came(kwargs, message):
    with pytest.raises(SettingError) as err:
        Demo(**kwargs)
    assert str(err.value) == message and isinstance(err.value, ParameterError)
    assert err.value.key == next(iter(kwargs)) or err.value.key == "count"
    assert str(err.value.at("--x")) == "--x" + message[message.index(":"):]


def test_bounds_words():
    class B(Settings):
        a: float = setting(1.0, "a", gt=0.0)
        b: float = setting(1.0, "b", le=2.0)
        c: int = setting(1, "c", ge=1)
        d: float = setting(-1.0, "d", lt=0.0)
    decl = B.declarations()
    assert [decl[k].expected() for k in "abcd"] == ["a number > 0.0", "a number ≤ 2.0", "an integer ≥ 1",
                                                   "a number < 0.0"]
    assert B.section is None and decl["a"].key == "a"


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_a_number_is_accepted_exactly_inside_its_bounds(v):
    inside = 0.0 < v < 1.0
    try:
        Demo(rate=v)
        assert inside
    except SettingError:
        assert not inside


def test_dict_form_repr_rows_and_cache_fields():
    d = Demo(count=4, name="b", path="p.txt")
    assert Demo.from_dict(d.to_dict()) == d
    with pytest.raises(ParameterError, match=r"demo settings: unknown keys \['cnt'\]"):
        Demo.from_dict({"cnt": 1})
    assert repr(d) == "Demo(count=4, name='b', path='p.txt')" and repr(Demo()) == "Demo()"
    assert eval(repr(d), {"Demo": Demo}) == d
    assert d.rows()[0] == ("demo.count", 4, "samples", "how many")
    assert "path" not in d.cache_fields() and "raw" in d.cache_fields()
    assert "raw" not in d.cache_fields(perturbed=False)
    assert d.where("count") == "demo.count"


def test_declaration_mistakes_are_caught_when_the_class_is_made():
    with pytest.raises(TypeError, match="declare it with"):
        class NoSetting(Settings):
            a: int = 3
    with pytest.raises(TypeError, match="none of"):
        class BadType(Settings):
            a: list = setting((), "a")
    with pytest.raises(ValueError, match="cache must be one of"):
        setting(1, "a", cache="sometimes")
    with pytest.raises(TypeError, match=r"needs='nothing' is not a setting"):
        class BadNeeds(Settings):
            a: int = setting(1, "a", needs="nothing")


class Needs(Settings, section="n"):
    """A setting that only means something when another is set."""

    source: str | None = setting(None, "a source", example="s")
    level: float = setting(0.0, "a level of the source", needs="source")


def test_a_setting_that_needs_another_keeps_its_default_without_it():
    assert Needs().level == 0.0 and Needs(source="s", level=2.0).level == 2.0
    with pytest.raises(SettingError, match=r"^n\.level: expected the default \(0\.0\) unless source is set, "
                                           r"got 2\.0$"):
        Needs(level=2.0)


def test_a_choice_is_named_in_any_letter_case():
    assert Demo(name="B").name == "b" and Demo(name="a").name == "a"
    with pytest.raises(SettingError, match="expected one of a, b, got 'AB'"):
        Demo(name="AB")
