"""Section ``[compare]``: the settings of ``reachlab compare`` (:class:`CompareSettings`).

``costs`` names cost functions that the simulation stage resolves (built-ins, entry points,
``file.py:Name``) as :class:`reachlab.simulation.costspec.CostSpec`; ``reference_motions``
are computed in closed form beside them (min jerk); ``reference`` is ``"paper"`` or an ingest output directory, read by the stage.

Units
-----
``equivalence_margins`` in the units of their metrics (mm, J); ``alpha`` dimensionless.
"""
from __future__ import annotations

from reachlab.settings.declare import Invalid, Settings, setting
from reachlab.vocabulary import MIN_JERK, PAPER_METRICS, REFERENCE_MOTIONS

#: multiple-comparison corrections of a table of tests
CORRECTIONS = ("none", "holm", "fdr")


def _reference(v: str) -> str:
    if not v.strip():
        raise Invalid("'paper' or an ingest output directory")
    return v


def _costs(v: tuple) -> tuple:
    if "jerk" in v or MIN_JERK in v:   # the old spelling of the min-jerk reference motion
        raise Invalid("costs to optimise: minimum jerk is a reference motion now (reference_motions = [\"min-jerk\"], "
                      "--reference-motion min-jerk); the hand-jerk cost term is 'error+jerk'")
    return v


def _motions(v: tuple) -> tuple:
    if not set(v) <= {*REFERENCE_MOTIONS, "none"}:
        raise Invalid(f"reference motions among {[*REFERENCE_MOTIONS, 'none']}")
    return v


def _margins(v: dict) -> dict:
    if not all(m > 0 for m in v.values()):
        raise Invalid("a table metric = positive margin")
    return v


def parse_margins(text: str) -> dict:
    """``"com_ap_mm=20,total_energy_J=10"`` → ``{"com_ap_mm": 20.0, "total_energy_J": 10.0}``."""
    out = {}
    for item in text.split(","):
        name, sep, value = item.partition("=")
        try:
            margin = float(value)
        except ValueError:
            sep = ""
        if not sep or not margin > 0:
            raise Invalid("METRIC=MARGIN with a positive margin, e.g. com_ap_mm=20")
        out[name.strip()] = margin
    return out


def _noise_levels(v) -> tuple:
    """A non-empty list of start-noise levels > 0 (rad), as a tuple of floats."""
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        v = (v,)
    ok = isinstance(v, (list, tuple)) and len(v) > 0 and all(
        isinstance(x, (int, float)) and not isinstance(x, bool) and 0 < x < float("inf") for x in v)
    if not ok:
        raise Invalid("a list of start-noise levels > 0 in rad, e.g. [1e-4, 1e-2]")
    return tuple(dict.fromkeys(float(x) for x in v))


def parse_noise_levels(text: str) -> tuple:
    """``"1e-4,1e-2"`` → ``(1e-4, 1e-2)``."""
    try:
        return tuple(float(x) for x in text.split(","))
    except ValueError:
        raise Invalid("comma-separated start-noise levels in rad, e.g. 1e-4,1e-2") from None


class CompareSettings(Settings, section="compare"):
    """Settings of ``reachlab compare`` (section ``[compare]``)."""

    reference: str = setting("paper", "experimental reference: an ingest output directory, or 'paper' (the paper's "
                                      "published mean ± SEM)", check=_reference, flag="--reference")
    costs: tuple = setting((), "extra costs compared with the paper's four (built-in, entry point, file.py:Name or "
                               "module:Name), e.g. [\"error+examples/costs/discomfort.py:JointDiscomfort\"]",
                           check=_costs, flag="--cost")
    reference_motions: tuple = setting((MIN_JERK,), "reference motions computed in closed form (no cost optimised) "
                                                    "and shown beside the strategies: 'min-jerk' (Flash & Hogan's "
                                                    "hand path; hand quantities only) or 'none'",
                                       check=_motions, flag="--reference-motion")
    correction: str = setting("none", "multiple-comparison correction per table: 'none', 'holm' or 'fdr'",
                              choices=CORRECTIONS, flag="--correction")
    alpha: float = setting(0.05, "significance level of the t-tests", gt=0.0, lt=1.0)
    metrics: tuple = setting(PAPER_METRICS, "metrics tested against the reference (any per-trial metric, e.g. "
                                            "peak_hand_speed_m_s, with an ingest reference)", flag="--metric")
    equivalence_margins: dict | None = setting(None, "equivalence tests (TOST) with these margins per metric, in the "
                                                     "metrics' units (command line: METRIC=MARGIN,…); unset = none",
                                               check=_margins, flag="--tost", parse=parse_margins,
                                               example={"com_ap_mm": 20.0, "com_ml_mm": 20.0, "total_energy_J": 10.0})
    robustness_noise_rad: object = setting((1e-4, 1e-2), "start-noise levels of the robustness runs: with "
                                                         "[simulate] starts > 1, the paper's strategies are run from "
                                                         "those starts at each level in both formulations, and each "
                                                         "claim is reported with its share of starts held",
                                           unit="rad", check=_noise_levels, flag="--robustness-noise",
                                           parse=parse_noise_levels)
