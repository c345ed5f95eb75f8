"""Declaring a setting once: :func:`setting` and the :class:`Settings` base that checks it.

A stage lists its settings as the fields of one class::

    class IngestSettings(Settings, section="ingest"):
        window: int = setting(61, "Savitzky-Golay window length (odd)", unit="samples", ge=3, check=odd)

The field's name is the key (``[ingest] window`` in ``reachlab.toml``), its annotation the type —
``int``, ``float``, ``str``, ``bool``, ``tuple`` (a list of strings), ``dict`` (a table of
numbers), ``X | None`` for a setting that may stay unset, ``object`` for a value only its
``check`` (or the stage) interprets — and :func:`setting` says the rest: default, one-line doc,
unit, bounds (``gt``/``ge``/``lt``/``le``), ``choices``, a ``check``, the command-line ``flag``,
and which cache keys hash it.  The class becomes a frozen dataclass; building one checks every
value against its declaration (:class:`SettingError` names ``section.key``, what was expected and
what came), then the class's :meth:`Settings.check` for rules between settings.

Everything else is generated from these declarations: the ``reachlab.toml`` reader and the
commented file of ``reachlab init`` (:mod:`reachlab.settings.config`), the command-line options
and their help (``reachlab/cli/options.py``), the cache keys (:meth:`Settings.cache_fields`) and
the report's table of settings (:meth:`Settings.rows`).

Units
-----
Each setting's :attr:`Setting.unit` (SI; ``""`` = dimensionless); names carry units where ambiguous.
"""
from __future__ import annotations

import dataclasses
import math
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

from reachlab.errors import ParameterError

#: which cache keys hash a setting: every run's, only a perturbed start's, none (it changes no result)
CACHE = ("run", "perturbed", "none")
#: the value types a setting may have (its annotation, without ``| None``)
KINDS = (int, float, str, bool, tuple, dict, object)
_WORDS = {int: "an integer", float: "a number", str: "a string", bool: "true or false",
          tuple: "a list of strings", dict: "a table of numbers", object: "a value"}


class Invalid(Exception):
    """Raised by a ``check`` or ``parse`` function: ``Invalid("an odd number of samples")`` (what was expected)."""


class SettingError(ParameterError):
    """A setting's value is wrong: ``<where>: expected <expected>, got <got>``.

    ``where`` is ``section.key``, ``<file>: section.key`` or the command-line flag; :meth:`at`
    says the same of another place.
    """

    def __init__(self, where: str, expected: str, got, *, key: str = ""):
        super().__init__(f"{where}: expected {expected}, got {got!r}")
        self.where, self.expected, self.got, self.key = where, expected, got, key

    def at(self, where: str) -> "SettingError":
        """The same error, named at ``where``."""
        return SettingError(where, self.expected, self.got, key=self.key)


@dataclass(frozen=True)
class Setting:
    """Everything declared of one setting; ``name``, ``section``, ``kind``, ``optional`` come from its class."""

    default: Any
    doc: str
    unit: str = ""
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None
    choices: tuple = ()
    check: Callable | None = None
    flag: str | None = None
    parse: Callable | None = None
    example: Any = None
    cache: str = "run"
    needs: str | None = None
    name: str = ""
    section: str | None = None
    kind: type = object
    optional: bool = False

    @property
    def key(self) -> str:
        """``section.name`` (how messages and the report name it)."""
        return f"{self.section}.{self.name}" if self.section else self.name

    def expected(self) -> str:
        """What a value must be, in words: ``an integer ≥ 3``, ``one of a, b``, ``a number in (0.0, 1.0)``."""
        if self.choices:
            return "one of " + ", ".join(map(str, self.choices))
        word = _WORDS[self.kind]
        lo = (self.gt, "(", ">") if self.gt is not None else (self.ge, "[", "≥")
        hi = (self.lt, ")", "<") if self.lt is not None else (self.le, "]", "≤")
        if lo[0] is not None and hi[0] is not None:
            return f"{word} in {lo[1]}{lo[0]}, {hi[0]}{hi[1]}"
        bound = lo if lo[0] is not None else hi
        return f"{word} {bound[2]} {bound[0]}" if bound[0] is not None else word

    def validate(self, value):
        """``value`` checked against the declaration (and converted: an int to float, a list to a tuple).

        Raises
        ------
        SettingError
            Naming :attr:`key`, what was expected and what came.
        """
        try:
            return self._value(value)
        except Invalid as exc:
            raise SettingError(self.key, str(exc) or self.expected(), value, key=self.name) from None

    def _value(self, v):
        if v is None or (self.optional and isinstance(v, str) and v == ""):
            if self.optional:
                return None
            raise Invalid(self.expected())
        v = _typed(self.kind, v, self.expected())
        if self.choices and v not in self.choices:
            v = _choice(v, self.choices)
            if v is None:
                raise Invalid(self.expected())
        if self.kind in (int, float) and not _inside(self, v):
            raise Invalid(self.expected())
        return self.check(v) if self.check is not None else v


def _choice(v, choices):
    """The choice ``v`` names, whatever its letter case (``"MOT"`` → ``"mot"``); ``None``: none."""
    if not isinstance(v, str):
        return None
    found = [c for c in choices if isinstance(c, str) and c.casefold() == v.casefold()]
    return found[0] if len(found) == 1 else None


def _typed(kind: type, v, expected: str):
    """``v`` as a ``kind`` (bool never counts as a number; numbers finite; lists of non-empty strings)."""
    if kind is bool:
        ok = isinstance(v, bool)
    elif kind is int:
        ok = isinstance(v, int) and not isinstance(v, bool)
    elif kind is float:
        ok = _number(v)
        v = float(v) if ok else v
    elif kind is str:
        ok = isinstance(v, str)
    elif kind is tuple:
        ok = isinstance(v, (list, tuple)) and all(isinstance(s, str) and s.strip() for s in v)
        v = tuple(s.strip() for s in v) if ok else v
    elif kind is dict:
        ok = isinstance(v, Mapping) and all(isinstance(k, str) and _number(x) for k, x in v.items())
        v = {k: float(x) for k, x in v.items()} if ok else v
    else:
        ok = True
    if not ok:
        raise Invalid(expected)
    return v


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _inside(s: Setting, v) -> bool:
    return ((s.gt is None or v > s.gt) and (s.ge is None or v >= s.ge) and (s.lt is None or v < s.lt)
            and (s.le is None or v <= s.le))


def setting(default, doc: str, /, *, unit: str = "", gt=None, ge=None, lt=None, le=None, choices=(),
            check: Callable | None = None, flag: str | None = None, parse: Callable | None = None,
            example=None, cache: str = "run", needs: str | None = None):
    """Declare one setting (a dataclass field of a :class:`Settings` class).

    Parameters
    ----------
    default : the value when nothing sets it (``None``: unset; a list default is given as a tuple).
    doc : one line: what it is (rendered in ``reachlab.toml``, ``--help`` and the report).
    unit : SI unit, e.g. ``"s"``, ``"rad"``, ``"samples"`` (``""``: dimensionless).
    gt, ge, lt, le : bounds of a number (> ≥ < ≤).
    choices : the allowed values.
    check : ``check(value) -> value``, raising :class:`Invalid` with what was expected.
    flag : the command-line spelling (``"--start-noise"``; a bool gets ``--x/--no-x``); none: TOML only.
    parse : ``parse(text) -> value`` of the flag's text (default: as the type says).
    example : shown, commented out, in ``reachlab.toml`` for a setting unset by default.
    cache : ``"run"`` (hashed into every cache key), ``"perturbed"`` (only a perturbed start's) or
        ``"none"`` (it changes no single result).
    needs : another setting of the same class that must be set (not ``None``) for this one to leave its default.
    """
    if cache not in CACHE:
        raise ValueError(f"setting {doc!r}: cache must be one of {CACHE}, got {cache!r}")
    spec = Setting(default, doc, unit, gt, ge, lt, le, tuple(choices), check, flag, parse, example, cache, needs)
    return field(default=default, metadata={"setting": spec})


def odd(v: int) -> int:
    """A check: ``v`` is odd."""
    if v % 2 == 0:
        raise Invalid("an odd number of samples")
    return v


@typing.dataclass_transform(field_specifiers=(setting,))
class Settings:
    """Base of every stage's settings: ``class XSettings(Settings, section="x")`` with :func:`setting` fields.

    The subclass becomes a frozen dataclass whose construction checks each value (see the module
    docstring); ``section`` is its ``reachlab.toml`` table (``None``: no table).  Several classes may
    share a section (``[simulate]`` holds the simulation settings and the simulated subject).
    """

    section: ClassVar[str | None] = None
    _declared: ClassVar[dict[str, Setting]] = {}

    def __init_subclass__(cls, /, section: str | None = None, **kwargs):
        super().__init_subclass__(**kwargs)
        cls.section = section
        dataclass(frozen=True, repr=False)(cls)
        hints = typing.get_type_hints(cls)
        cls._declared = {f.name: _declaration(cls, f, hints[f.name]) for f in dataclasses.fields(cls)}
        for d in cls._declared.values():
            if d.needs is not None and d.needs not in cls._declared:
                raise TypeError(f"{cls.__name__}.{d.name}: needs={d.needs!r} is not a setting of the class")

    def __post_init__(self):
        for name, decl in self._declared.items():
            object.__setattr__(self, name, decl.validate(getattr(self, name)))
        for name, decl in self._declared.items():
            if decl.needs and getattr(self, decl.needs) is None and getattr(self, name) != decl.default:
                raise self.invalid(name, f"the default ({decl.default!r}) unless {decl.needs} is set")
        self.check()

    def check(self) -> None:
        """Rules between settings (override; raise with :meth:`invalid`)."""

    def invalid(self, name: str, expected: str) -> SettingError:
        """The error to raise for setting ``name``: ``raise self.invalid("order", "< window (61)")``."""
        return SettingError(self._declared[name].key, expected, getattr(self, name), key=name)

    @classmethod
    def declarations(cls) -> dict[str, Setting]:
        """``{name: Setting}`` in declaration order."""
        return dict(cls._declared)

    def to_dict(self) -> dict:
        """``{name: value}`` of every setting (JSON-serialisable)."""
        return {name: getattr(self, name) for name in self._declared}

    @classmethod
    def from_dict(cls, d: Mapping):
        """Inverse of :meth:`to_dict` (unknown keys → :class:`ParameterError`)."""
        unknown = sorted(set(d) - set(cls._declared))
        if unknown:
            raise ParameterError(f"{cls.section or cls.__name__} settings: unknown keys {unknown}: expected among "
                                 f"{sorted(cls._declared)}")
        return cls(**d)

    def cache_fields(self, *, perturbed: bool = True) -> dict:
        """The settings a cache key hashes: those declared ``cache="run"``, and ``"perturbed"`` ones if ``perturbed``."""
        keep = ("run", "perturbed") if perturbed else ("run",)
        return {name: getattr(self, name) for name, d in self._declared.items() if d.cache in keep}

    def rows(self) -> list[tuple[str, Any, str, str]]:
        """``[(section.key, value, unit, doc), ...]``: the settings as the report's Methods table lists them."""
        return [(d.key, getattr(self, name), d.unit, d.doc) for name, d in self._declared.items()]

    def where(self, name: str) -> str:
        """Where setting ``name`` came from, for a stage's message about it: ``--flag (section.key)`` if given on
        the command line, else ``<file>: section.key`` if read from a file, else ``section.key``."""
        origin, key = getattr(self, "_origin", {}), self._declared[name].key
        if name in origin.get("flags", ()):
            return f"{self._declared[name].flag} ({key})"
        return f"{origin['file']}: {key}" if origin.get("file") else key

    def __repr__(self) -> str:
        """Only the settings that differ from the defaults, e.g. ``SimulationSettings(formulation='constrained')``
        (``eval`` of it gives the same settings)."""
        changed = [f"{n}={getattr(self, n)!r}" for n, d in self._declared.items() if getattr(self, n) != d.default]
        return f"{type(self).__name__}({', '.join(changed)})"


def _declaration(cls, f: dataclasses.Field, hint) -> Setting:
    spec = f.metadata.get("setting")
    if spec is None:
        raise TypeError(f"{cls.__name__}.{f.name}: declare it with reachlab.settings.setting(...)")
    args = typing.get_args(hint) if typing.get_origin(hint) in (typing.Union, type(int | None)) else ()
    optional = type(None) in args
    kinds = [a for a in args if a is not type(None)] if args else [hint]
    kind = typing.get_origin(kinds[0]) or kinds[0] if len(kinds) == 1 else object
    if kind not in KINDS:
        raise TypeError(f"{cls.__name__}.{f.name}: type {hint!r} is none of {[k.__name__ for k in KINDS]}")
    return dataclasses.replace(spec, name=f.name, section=cls.section, kind=kind, optional=optional)
