"""Cross-validation and uncertainty of a weight fit (the library level; loops and files are the caller's).

- :func:`held_out_table`: the held-out D of a fitted mix against every single term (weight 1 on
  it) and the paper's four strategies.  The strategies are run in the *constrained*
  formulation as weight vectors over their terms (``power+com`` = equal weights of power and
  com, each normalised by its min Error value); ``error`` is min Error itself (min ‖e_f‖², no
  physiological term).
- :func:`leave_one_target_out`: fit on all targets but one jointly (D summed), predict the one.
- :func:`leave_one_trial_out`: within a target, fit on all trials but one, predict that trial.
- :func:`bootstrap_weights`: weights refitted on trials resampled with replacement (seeded
  numpy Generator), percentile CIs.

Units
-----
Weights dimensionless; D as :mod:`reachlab.inverse.discrepancy`.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.inverse.discrepancy import DiscrepancyWeights, discrepancy
from reachlab.inverse.weight_fit import check_terms, fit_weights
from reachlab.inverse.predict import predicted_discrepancy
from reachlab.inverse.reference import reference_from_processed
from reachlab.settings import SimulationSettings
from reachlab.vocabulary import PAPER_STRATEGIES, STRATEGY_TERMS


def comparators(terms) -> dict[str, dict | None]:
    """``{name: weights}``: each single term, then the paper's strategies (None = min Error)."""
    out: dict[str, dict | None] = {f"single:{t}": {t: 1.0} for t in terms}
    for s in PAPER_STRATEGIES:
        ts = STRATEGY_TERMS[s]
        out[f"paper:{s}"] = {t: 1.0 / len(ts) for t in ts} if ts else None
    return out


def held_out_table(body, fitted_weights: dict, refs, /, *, settings: SimulationSettings | None = None,
                   weights: DiscrepancyWeights = DiscrepancyWeights(), duration: str = "window") -> pd.DataFrame:
    """Held-out D of the fitted mix and of every comparator on each reference in ``refs``.

    ``duration``: as :func:`~reachlab.inverse.weight_fit.fit_weights` (:func:`reachlab.inverse.predict.simulate_reference`).

    Returns
    -------
    DataFrame ``subject, target, model, discrepancy, converged`` (``model`` ``"fitted"``,
    ``"single:<term>"`` or ``"paper:<strategy>"``).

    Units
    -----
    D dimensionless.
    """
    settings = settings or SimulationSettings()
    rows = []
    models = {"fitted": dict(fitted_weights), **comparators(list(fitted_weights))}
    for ref in refs:
        cache: dict = {}
        for name, w in models.items():
            d, sim = predicted_discrepancy(body, ref, w, settings=settings, dweights=weights,
                                           duration=duration, cache=cache)
            rows.append({"subject": ref.subject, "target": ref.target, "model": name, "discrepancy": d,
                         "converged": bool(sim.converged)})
    return pd.DataFrame(rows, columns=["subject", "target", "model", "discrepancy", "converged"])


def leave_one_target_out(body, refs, terms, /, **fit_options) -> pd.DataFrame:
    """Fit on every reference but one (jointly), predict the left-out one, for each in turn.

    Returns
    -------
    The :func:`held_out_table` rows of each left-out target, with ``w_<term>`` of the fit used.
    """
    terms, refs = check_terms(terms), list(refs)
    if len(refs) < 2:
        raise ParameterError(f"refs: leave-one-target-out needs at least 2 targets, got {len(refs)}")
    out = []
    for i, ref in enumerate(refs):
        fit = fit_weights(body, refs[:i] + refs[i + 1:], terms, **fit_options)
        table = held_out_table(body, fit.weights, [ref], settings=fit_options.get("settings"),
                               weights=fit_options.get("weights", DiscrepancyWeights()),
                               duration=fit_options.get("duration", "window"))
        out.append(table.assign(**{f"w_{t}": fit.weights[t] for t in terms}))
    return pd.concat(out, ignore_index=True)


def _trial_ids(processed_dir, subject, target):
    return list(reference_from_processed(processed_dir, subject, target).trial_ids)


def leave_one_trial_out(body, processed_dir, subject, target: str, terms, /, **fit_options) -> pd.DataFrame:
    """Within one target: fit on all trials but one, the held-out D on that trial (needs ≥ 2 trials)."""
    terms, ids = check_terms(terms), _trial_ids(processed_dir, subject, target)
    if len(ids) < 2:
        raise ParameterError(f"subject {subject!r} at {target!r}: leave-one-trial-out needs at least 2 ok "
                             f"trials, got {len(ids)}")
    out = []
    for held in ids:
        train = reference_from_processed(processed_dir, subject, target, trial_ids=[t for t in ids if t != held])
        test = reference_from_processed(processed_dir, subject, target, trial_ids=[held])
        fit = fit_weights(body, train, terms, **fit_options)
        table = held_out_table(body, fit.weights, [test], settings=fit_options.get("settings"),
                               weights=fit_options.get("weights", DiscrepancyWeights()),
                               duration=fit_options.get("duration", "window"))
        out.append(table.assign(trial_id=held, **{f"w_{t}": fit.weights[t] for t in terms}))
    return pd.concat(out, ignore_index=True)


@dataclasses.dataclass(frozen=True)
class BootstrapWeights:
    """Bootstrap of a subject's weights at one target.

    Attributes
    ----------
    samples : DataFrame, one row per resample, ``w_<term>`` columns.
    ci : DataFrame ``term, low, high`` (percentile interval at ``level``).
    level : the confidence level.
    """

    samples: pd.DataFrame
    ci: pd.DataFrame
    level: float


def bootstrap_weights(body, processed_dir, subject, target: str, terms, /, *, n_boot: int = 20, seed: int = 0,
                      level: float = 0.95, **fit_options) -> BootstrapWeights:
    """Refit on ``n_boot`` resamples (with replacement) of the subject's trials at ``target``."""
    terms, ids = check_terms(terms), _trial_ids(processed_dir, subject, target)
    if isinstance(n_boot, bool) or not isinstance(n_boot, int) or n_boot < 2:
        raise ParameterError(f"n_boot: expected an integer ≥ 2, got {n_boot!r}")
    rng = np.random.default_rng(seed)
    rows = []
    for _ in range(n_boot):
        pick = list(rng.choice(ids, size=len(ids), replace=True))
        fit = fit_weights(body, reference_from_processed(processed_dir, subject, target, trial_ids=pick), terms,
                          **fit_options)
        rows.append({f"w_{t}": fit.weights[t] for t in terms})
    samples = pd.DataFrame(rows)
    a = (1.0 - level) / 2.0
    ci = pd.DataFrame([{"term": t, "low": float(samples[f"w_{t}"].quantile(a)),
                        "high": float(samples[f"w_{t}"].quantile(1.0 - a))} for t in terms])
    return BootstrapWeights(samples, ci, float(level))
