"""Segment anthropometrics from body mass, stature and sex (de Leva 1996).

Sources
-------
- de Leva P. (1996) Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters.
  J Biomech 29(9):1223-1230, Table 4 (packaged as ``reachlab/data/de_leva_1996.csv``).
  Reference subjects: male 1741 mm / 73.0 kg, female 1735 mm / 61.9 kg; segment lengths
  scale with stature, masses with body mass.
- Dimensions not in de Leva are taken from Drillis & Contini (1966) as reproduced in
  Winter DA (2009) *Biomechanics and Motor Control of Human Movement*, 4th ed., Fig. 4.1:
  ankle joint height 0.039·H and shoulder width (between the shoulder joints) 0.259·H.

The paper's averaged simulation subject ("mixed": 7 men and 8 women) uses the two tables
weighted 7:8 (every relative parameter — length/stature, mass fraction, COM fraction, radii of
gyration — is averaged with those weights).

Units
-----
kg, m, kg·m².
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.limits import HEIGHT_LIMITS_M, HEIGHT_PLAUSIBLE_M, MASS_LIMITS_KG, MASS_PLAUSIBLE_KG
from reachlab.units import MM_PER_M
from reachlab.vocabulary import SEXES

REFERENCE_STATURE_M = {"male": 1.741, "female": 1.735}
MIXED_WEIGHTS = {"male": 7 / 15, "female": 8 / 15}  # the paper's 7 men, 8 women
ANKLE_HEIGHT_PER_STATURE = 0.039  # Winter 2009, Fig. 4.1 (Drillis & Contini 1966)
SHOULDER_WIDTH_PER_STATURE = 0.259  # Winter 2009, Fig. 4.1 (Drillis & Contini 1966)

#: reachlab segment → de Leva row (endpoints): the chain ankle-knee-hip-OMPH-XYPH-C7-vertex.
DE_LEVA_ROW = {
    "shank": "shank2",          # KJC-AJC
    "thigh": "thigh",           # HJC-KJC
    "pelvis": "lower_trunk",    # OMPH-MIDH
    "abdomen": "middle_trunk",  # XYPH-OMPH
    "thorax": "upper_trunk2",   # CERV-XYPH (cervical joint at C7)
    "head": "head2",            # VERT-CERV
    "upper_arm": "upper_arm",   # SJC-EJC
    "forearm": "forearm",       # EJC-WJC
    "hand": "hand2",            # WJC-DAC3 (fingertip end-effector)
}
#: The one-leg model carries both legs' thigh and shank (paper, Discussion).
DOUBLED = ("shank", "thigh")


class PlausibilityWarning(UserWarning):
    """A value that is possible but unlikely for an adult (it is used as given)."""


#: outside these a value is not a person's to model (an error; the upper bounds are the reader's,
#: :mod:`reachlab.limits`); outside the plausible ranges there, a warning
POSSIBLE_MASS_KG = (2.0, MASS_LIMITS_KG[1])
POSSIBLE_HEIGHT_M = (0.4, HEIGHT_LIMITS_M[1])


@dataclass(frozen=True)
class Subject:
    """A person to model.

    Parameters
    ----------
    mass_kg : body mass, kg (2–500, else an error; a warning outside 20–250).
    height_m : stature, m (0.4–3, else an error; a warning outside 1.0–2.3).
    sex : ``"male"``, ``"female"`` or ``"mixed"`` (the paper's 7:8 average).

    Examples
    --------
    >>> import reachlab as rl
    >>> rl.Subject(mass_kg=68.59, height_m=1.6912, sex="mixed")   # the paper's averaged subject
    Subject(mass_kg=68.59, height_m=1.6912, sex='mixed')
    """

    mass_kg: float
    height_m: float
    sex: str = "mixed"

    def __post_init__(self):
        for name in ("mass_kg", "height_m"):
            v = getattr(self, name)
            if not isinstance(v, (int, float, np.floating, np.integer)) or not np.isfinite(v) or v <= 0:
                raise ParameterError(f"Subject.{name}: expected a positive finite number, got {v!r}")
        if self.height_m > HEIGHT_LIMITS_M[1]:
            raise ParameterError(f"Subject.height_m: expected metres (0 < h ≤ {HEIGHT_LIMITS_M[1]:g}), got "
                                 f"{self.height_m!r} (centimetres?)")
        for name, (lo, hi), (plo, phi), unit in (("mass_kg", POSSIBLE_MASS_KG, MASS_PLAUSIBLE_KG, "kg"),
                                                 ("height_m", POSSIBLE_HEIGHT_M, HEIGHT_PLAUSIBLE_M, "m")):
            v = float(getattr(self, name))
            if not lo <= v <= hi:
                raise ParameterError(f"Subject.{name}: expected a person's value in {unit} ({lo:g}–{hi:g}), got {v!r}")
            if not plo <= v <= phi:
                warnings.warn(f"Subject.{name} = {v:g} {unit} is implausible for an adult (expected {plo:g}–{phi:g} "
                              f"{unit}); the model is scaled from it as given", PlausibilityWarning, stacklevel=3)
        if not isinstance(self.sex, str) or self.sex.lower() not in SEXES:
            raise ParameterError(f"Subject.sex: expected one of {SEXES}, got {self.sex!r}")
        object.__setattr__(self, "sex", self.sex.lower())
        object.__setattr__(self, "mass_kg", float(self.mass_kg))
        object.__setattr__(self, "height_m", float(self.height_m))


@lru_cache(maxsize=1)
def de_leva_table() -> pd.DataFrame:
    """The packaged de Leva (1996) Table 4 (percentages, mm), one row per segment × sex."""
    with resources.files("reachlab.data").joinpath("de_leva_1996.csv").open("r", encoding="utf-8") as fh:
        return pd.read_csv(fh)


def _relative_params(row: str, sex: str) -> dict[str, float]:
    """Relative parameters of one de Leva row: length/stature and fractions (0–1)."""
    tab = de_leva_table()
    weights = MIXED_WEIGHTS if sex == "mixed" else {sex: 1.0}
    out = dict.fromkeys(("length_rel", "mass_frac", "com_frac", "r_sag", "r_trans", "r_long"), 0.0)
    for s, w in weights.items():
        r = tab[(tab["segment"] == row) & (tab["sex"] == s)].iloc[0]
        out["length_rel"] += w * r["length_mm"] / MM_PER_M / REFERENCE_STATURE_M[s]
        out["mass_frac"] += w * r["mass_pct"] / 100
        out["com_frac"] += w * r["com_pct"] / 100
        out["r_sag"] += w * r["r_sagittal_pct"] / 100
        out["r_trans"] += w * r["r_transverse_pct"] / 100
        out["r_long"] += w * r["r_longitudinal_pct"] / 100
    return out


@dataclass(frozen=True)
class SegmentInertia:
    """Mass properties of one segment type (before any doubling)."""

    name: str
    length_m: float
    mass_kg: float
    com_frac: float  # COM position, fraction of length from de Leva's first endpoint
    inertia_kgm2: tuple[float, float, float]  # about the COM: x (AP), y (ML), z (longitudinal)


def segment_inertia(subject: Subject, kind: str, *, length_m: float | None = None) -> SegmentInertia:
    """Length, mass, COM fraction and principal inertia of a segment type for ``subject``.

    ``kind`` is a key of :data:`DE_LEVA_ROW` (``"upper_arm"`` etc. without side).  The de Leva
    "sagittal" radius is read as the radius about the antero-posterior (x) axis, "transverse"
    about the medio-lateral (y) axis (the common reading, see the reference notes).
    Thigh and shank are doubled for the one-leg model.  ``length_m`` replaces the stature-scaled
    length (a measured segment, e.g. between two joint centres of a static marker trial); the COM
    fraction and the radii of gyration stay de Leva's fractions of the length, the mass de Leva's
    fraction of body mass.
    """
    p = _relative_params(DE_LEVA_ROW[kind], subject.sex)
    length = p["length_rel"] * subject.height_m if length_m is None else float(length_m)
    mass = p["mass_frac"] * subject.mass_kg
    factor = 2.0 if kind in DOUBLED else 1.0
    inertia = tuple(factor * mass * (r * length) ** 2 for r in (p["r_sag"], p["r_trans"], p["r_long"]))
    return SegmentInertia(kind, length, factor * mass, p["com_frac"], inertia)


def ankle_height_m(subject: Subject) -> float:
    """Ankle joint centre height above the floor, m (Winter 2009: 0.039·H)."""
    return ANKLE_HEIGHT_PER_STATURE * subject.height_m


def shoulder_width_m(subject: Subject) -> float:
    """Distance between the shoulder joint centres, m (Winter 2009: 0.259·H)."""
    return SHOULDER_WIDTH_PER_STATURE * subject.height_m


def suprasternale_drop_m(subject: Subject) -> float:
    """Vertical distance C7 → suprasternale (shoulder-joint level), m.

    de Leva gives the upper trunk both as CERV-XYPH and SUPR-XYPH; the difference places the
    shoulder joints at suprasternale height below the cervical joint.
    """
    a = _relative_params("upper_trunk2", subject.sex)["length_rel"]
    b = _relative_params("upper_trunk", subject.sex)["length_rel"]
    return (a - b) * subject.height_m
