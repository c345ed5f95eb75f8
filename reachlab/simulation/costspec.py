"""What a simulation optimises, parsed once: :class:`CostSpec`; and what it does not: :class:`ReferenceMotion`.

A cost specification string (``--cost``, ``[compare] costs``) is a ``+``-joined list of tokens
(:mod:`reachlab.simulation.plugins`): ``"power+com"``, ``"error+jerk"``,
``"error+examples/costs/discomfort.py:JointDiscomfort"``.  :meth:`CostSpec.parse` resolves it
once into a frozen, hashable, picklable value: its terms (name, token, where it came from, the
plug-in file's SHA-256), the λ₀ rule of each term (from the ``lambda0`` setting) and the digest
of its plug-in files.  The runner's cache key and run stem (:class:`reachlab.simulation.runner.RunSpec`),
:func:`reachlab.simulation.simulate.simulate`, the tables and the report all read this one value.

The closed-form minimum-jerk hand path (Flash & Hogan) optimises nothing: it is a
:class:`ReferenceMotion` (``--reference-motion min-jerk``), shown beside the optimised strategies.
``jerk`` is only the hand-jerk cost term (``error+jerk``); the old spelling ``--cost jerk`` is an
error that names the new one.

Units
-----
λ₀ numbers in the unit of 1/J of their term (see :mod:`reachlab.simulation.costs`).
"""
from __future__ import annotations

import hashlib
import re
from collections.abc import Mapping
from dataclasses import asdict, dataclass, replace
from pathlib import Path

from reachlab.errors import ParameterError
from reachlab.simulation.costs import REGISTRY, check_term
from reachlab.simulation.plugins import plugin_file, resolve_token
from reachlab.vocabulary import MIN_JERK, REFERENCE_MOTIONS, STRATEGY_TERMS

#: the formulation shown for a reference motion (computed, not optimised)
CLOSED_FORM = "closed-form"
#: the λ₀ rules a term may name instead of a number (``'auto'`` is the old name of ``'rule'``)
LAMBDA0_RULES = ("paper", "rule", "auto")
#: cost strings that once meant something else, and the one-line error that says the new spelling
OLD_SPELLINGS = {
    "jerk": "cost 'jerk': minimum jerk is a reference motion now, not a cost: write --reference-motion min-jerk "
            "([compare] reference_motions = [\"min-jerk\"]); for the hand-jerk cost term write 'error+jerk'",
    MIN_JERK: "cost 'min-jerk': minimum jerk is a reference motion, not a cost: write --reference-motion min-jerk "
              "([compare] reference_motions = [\"min-jerk\"])",
}


@dataclass(frozen=True)
class TermSpec:
    """One resolved term of a cost: its name, the token that named it, its source and plug-in digest."""

    name: str
    token: str
    source: str          # 'built-in', 'entry point', 'file' or 'module'
    digest: str = ""     # SHA-256 of the plug-in file ('' for the other sources)


@dataclass(frozen=True)
class CostSpec:
    """A cost specification resolved once (see the module docstring); build it with :meth:`parse`.

    Attributes
    ----------
    text : the specification as given (what the run's cache key hashes).
    name : the name shown in tables and records (a plug-in shows as its term's name).
    terms : the physiological terms (none for ``error``).
    lambda0 : ``((term, rule or number), …)``: each term's λ₀ as the ``lambda0`` setting gives it.
    digest : SHA-256 of the plug-in files' bytes, in token order (what the cache key hashes).
    """

    text: str
    name: str
    terms: tuple[TermSpec, ...]
    lambda0: tuple[tuple[str, object], ...]
    digest: str

    closed_form = False

    @classmethod
    def parse(cls, cost: str, /, *, lambda0="paper") -> CostSpec:
        """Resolve ``cost`` (see the module docstring) with the λ₀ setting ``lambda0``.

        Raises
        ------
        ParameterError
            An empty or unknown specification, an old spelling (names the new one), a plug-in that
            cannot be loaded, a term named twice, or a ``lambda0`` table without a value for a term.
        """
        if not isinstance(cost, str) or not cost.strip():
            raise ParameterError(f"cost: expected a name such as 'power+com', got {cost!r}")
        if cost.strip() in OLD_SPELLINGS:
            raise ParameterError(OLD_SPELLINGS[cost.strip()])
        tokens = [cost] if cost in STRATEGY_TERMS else [t.strip() for t in cost.split("+")]
        terms, shown, seen = [], [], set()
        for token in tokens:
            objs = resolve_token(token)
            shown.append(objs[0].name if ":" in token else token)   # a plug-in shows as its own name
            for obj in objs:
                if obj.name in seen:
                    raise ParameterError(f"cost {cost!r}: term {obj.name!r} appears twice")
                seen.add(obj.name)
                terms.append(_term_spec(obj.name, token))
        spec = cls(cost, "+".join(shown), tuple(terms), (), _files_digest(cost))
        return spec.with_lambda0(lambda0)

    @property
    def term_names(self) -> tuple[str, ...]:
        """The terms' names, in order."""
        return tuple(t.name for t in self.terms)

    @property
    def slug(self) -> str:
        """The cost part of a run's file stem: plug-ins by their attribute name, at most 60 characters."""
        shown = "+".join(t.rpartition(":")[2] if ":" in t else t for t in self.text.split("+"))
        return re.sub(r"[^A-Za-z0-9+._-]+", "-", shown)[:60]

    def with_lambda0(self, lambda0) -> CostSpec:
        """The same cost with each term's λ₀ taken from the setting ``lambda0`` (a rule, a number or a table)."""
        return replace(self, lambda0=lambda0_rules(self.term_names, lambda0))

    def objects(self) -> list:
        """The term objects (built once per process; plug-ins loaded from their token)."""
        key = (self.text, self.digest)
        if key not in _OBJECTS:
            _OBJECTS[key] = [obj for token in dict.fromkeys(t.token for t in self.terms)
                             for obj in resolve_token(token)]
        return list(_OBJECTS[key])

    def to_dict(self) -> dict:
        """A JSON-able description (:meth:`from_dict` re-resolves it)."""
        return {"text": self.text, "name": self.name, "terms": [asdict(t) for t in self.terms],
                "lambda0": dict(self.lambda0), "digest": self.digest}

    @classmethod
    def from_dict(cls, d: Mapping) -> CostSpec:
        """The cost of a :meth:`to_dict` (its plug-ins resolved again, so a changed file shows in ``digest``)."""
        lam = d.get("lambda0") or {}
        return cls.parse(d["text"], lambda0=dict(lam) if lam else "paper")


@dataclass(frozen=True)
class ReferenceMotion:
    """A movement computed in closed form, optimising nothing: ``min-jerk`` (Flash & Hogan's hand path).

    Simulated beside the optimised strategies for comparison; hand quantities only (joint angles,
    torques and COM are NaN by design).
    """

    kind: str = MIN_JERK

    closed_form = True
    terms = ()
    term_names = ()
    lambda0 = ()

    def __post_init__(self):
        if self.kind not in REFERENCE_MOTIONS:
            raise ParameterError(f"reference motion: expected one of {list(REFERENCE_MOTIONS)}, got {self.kind!r}")

    @property
    def text(self) -> str:
        return self.kind

    @property
    def name(self) -> str:
        return self.kind

    @property
    def slug(self) -> str:
        return self.kind

    @property
    def digest(self) -> str:
        return hashlib.sha256().hexdigest()


#: the minimum-jerk reference motion
MIN_JERK_MOTION = ReferenceMotion(MIN_JERK)


def parse_strategy(value, /, *, lambda0="paper"):
    """A run's strategy: a :class:`CostSpec` (from a string or itself, λ₀ from ``lambda0``) or a :class:`ReferenceMotion`."""
    if isinstance(value, ReferenceMotion):
        return value
    if isinstance(value, CostSpec):
        return value.with_lambda0(lambda0)
    return CostSpec.parse(value, lambda0=lambda0)


def cost_of_terms(names, /, *, lambda0="paper") -> CostSpec:
    """The cost made of the terms ``names`` alone (``["jerk"]`` → ``error+jerk``, never an old spelling)."""
    text = "+".join(names)
    return CostSpec.parse(f"error+{text}" if text in OLD_SPELLINGS else text, lambda0=lambda0)


def reference_motions(values, /, *, where: str = "--reference-motion") -> tuple[ReferenceMotion, ...]:
    """The reference motions named by ``values`` (``"none"`` = none)."""
    out = []
    for v in values:
        if v == "none":
            continue
        if v not in REFERENCE_MOTIONS:
            raise ParameterError(f"{where}: expected one of {[*REFERENCE_MOTIONS, 'none']}, got {v!r}")
        if v not in [m.kind for m in out]:
            out.append(ReferenceMotion(v))
    return tuple(out)


_OBJECTS: dict[tuple[str, str], list] = {}


def _term_spec(name: str, token: str) -> TermSpec:
    if ":" not in token:
        source = "built-in" if token == "error" or token in STRATEGY_TERMS or token in REGISTRY else "entry point"
        return TermSpec(name, token, source)
    path = plugin_file(token)
    if path is None:
        return TermSpec(name, token, "module")
    return TermSpec(name, token, "file", hashlib.sha256(path.read_bytes()).hexdigest())


def _files_digest(cost: str) -> str:
    """SHA-256 of the bytes of every plug-in file the tokens name, in order (the runs' cache key)."""
    digest = hashlib.sha256()
    for token in cost.split("+"):
        where = token.rpartition(":")[0]
        if where and Path(where).is_file():
            digest.update(Path(where).read_bytes())
    return digest.hexdigest()


def lambda0_rules(names, lambda0) -> tuple[tuple[str, object], ...]:
    """``((term, 'paper' | 'rule' | 'auto' | number), …)``: each term's λ₀ as the setting ``lambda0`` gives it."""
    return tuple((n, _lambda0_of(n, lambda0)) for n in names)


def _lambda0_of(term: str, lambda0):
    value = lambda0
    if isinstance(lambda0, Mapping):
        if term not in lambda0:
            raise ParameterError(f"lambda0: no value for term {term!r} in {dict(lambda0)!r}")
        value = lambda0[term]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if value in LAMBDA0_RULES:
        return value
    raise ParameterError(f"lambda0: expected 'paper', 'rule', a number or a dict, got {value!r}")


def check_terms(terms) -> tuple[str, list]:
    """(name, terms) of a list of term objects given directly (``simulate(cost=[MyTerm()])``)."""
    objs = [check_term(t) for t in terms]
    return "+".join(["error", *(t.name for t in objs)]), objs
