"""reachlab.stats.agreement: agreement metrics between curves, optional SPM."""
from __future__ import annotations

import sys
import warnings

import numpy as np
import pytest

from reachlab.errors import ParameterError, ReachlabError
from reachlab.stats import compare_curves, curve_agreement
from reachlab.stats.agreement import spm1d_ttest


def test_curve_agreement_known():
    exp = np.array([0.0, 1.0, 2.0, 3.0])
    sim = exp + 1.0
    out = curve_agreement(sim, exp)
    assert out["rmse"] == pytest.approx(1.0)
    assert out["nrmse"] == pytest.approx(1.0 / 3.0)
    assert out["r"] == pytest.approx(1.0)
    out = curve_agreement(exp[::-1], exp)
    assert out["r"] == pytest.approx(-1.0)
    assert out["rmse"] == pytest.approx(np.sqrt(np.mean((exp[::-1] - exp) ** 2)))


def test_curve_agreement_constant_is_nan_without_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = curve_agreement(np.ones(5), np.arange(5.0))
        assert np.isnan(out["r"]) and out["rmse"] > 0
        out = curve_agreement(np.arange(5.0), np.full(5, 2.0))
        assert np.isnan(out["r"]) and np.isnan(out["nrmse"])


def test_curve_agreement_shape_mismatch():
    with pytest.raises(ReachlabError, match="shape"):
        curve_agreement(np.zeros(3), np.zeros(4))


def test_compare_curves():
    t_exp = np.linspace(0, 0.56, 68)
    t_sim = np.linspace(0, 0.56, 561)
    exp = {"com_x": (t_exp, np.sin(t_exp)), "power": (t_exp, np.column_stack([t_exp, 2 * t_exp]))}
    sim = {"com_x": (t_sim, np.sin(t_sim)), "power": (t_sim, np.column_stack([t_sim, 2 * t_sim + 0.1])),
           "extra": (t_sim, t_sim)}
    df = compare_curves(sim, exp)
    assert list(df.columns) == ["curve", "rmse", "nrmse", "r"]
    assert list(df["curve"]) == ["com_x", "power[0]", "power[1]"]
    assert df.loc[0, "rmse"] < 1e-4 and df.loc[0, "r"] == pytest.approx(1.0)
    assert df.loc[2, "rmse"] == pytest.approx(0.1)
    with pytest.raises(ParameterError, match="missing"):
        compare_curves({"power": sim["power"]}, exp)


def test_spm1d_missing_gives_install_hint(monkeypatch):
    monkeypatch.setitem(sys.modules, "spm1d", None)  # import spm1d -> ImportError
    with pytest.raises(ParameterError, match=r'pip install "reachlab\[spm\]"'):
        spm1d_ttest(np.zeros(101), np.zeros((5, 101)))
