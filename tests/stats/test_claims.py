"""reachlab.stats.claims: the paper's claims C1–C8 on its own numbers, and each claim flipping."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from reachlab.errors import ParameterError
from reachlab.stats import CLAIM_IDS, CLAIM_STATEMENTS, claims_summary, compare_to_reference, paper_claims

TARGETS = ("high", "middle", "low")
COSTS = ("error", "power", "com", "power+com")
# Sha & Thomas Tables 2-4 (and ‖p6‖ from the Discussion), per target: error, power, com, power+com
PAPER = {
    "total_power_sq_J2": {"high": (3436, 320.2, 285.7, 130), "middle": (5608, 1023, 1672, 353.4),
                          "low": (11167, 8638, 13940, 3705)},
    "final_com_sq_m2": {"high": (0.03509, 0.01309, 0.000453, 0.00784),
                        "middle": (0.05101, 0.02597, 0.00047, 0.003058),
                        "low": (0.09823, 0.0917, 0.00155, 0.01258)},
    "com_ap_mm": {"high": (172.3, 113.6, 2, 49.1), "middle": (219.7, 160.3, 17.9, 60.2),
                  "low": (311.2, 299, 39.2, 112)},
    "com_ml_mm": {"high": (73.6, 13.3, 21.2, 2.1), "middle": (52.5, 16.8, 12.3, 5),
                  "low": (37.3, 47.9, 3.7, 5)},
    "total_energy_J": {"high": (52.98, 21.06, 29.03, 15.21), "middle": (61.64, 35.46, 56.24, 32.59),
                       "low": (115.9, 104.5, 155.4, 90.38)},
    "p6_norm": {"high": (1.9275e-5, np.nan, np.nan, 0.0578), "middle": (3.9119e-5, np.nan, np.nan, 0.1341),
                "low": (5.4586e-5, np.nan, np.nan, 0.4489)},
}
DURATION = {"high": 0.56, "middle": 0.575, "low": 0.68}


def paper_sim() -> pd.DataFrame:
    rows = []
    for t in TARGETS:
        for i, c in enumerate(COSTS):
            rows.append(dict(target=t, cost=c, formulation="paper", converged=True,
                             **{m: float(PAPER[m][t][i]) for m in PAPER}))
    return pd.DataFrame(rows)


def set_value(sim, target, cost, metric, value):
    out = sim.copy()
    out.loc[(out.target == target) & (out.cost == cost), metric] = value
    return out


def min_jerk(tau):
    return 10 * tau**3 - 15 * tau**4 + 6 * tau**5


def trajectory(duration, *, curved=False, double_peak=False, n=561):
    """Hand path from (0,0,0) to (0.5,0.3,-0.4) m; speed from the path's derivative."""
    t = np.linspace(0.0, duration, n)
    tau = t / duration
    s = min_jerk(tau)
    if double_peak:  # two humps: s' ∝ sin²(2πτ)
        s = tau - np.sin(4 * np.pi * tau) / (4 * np.pi)
    end = np.array([0.5, 0.3, -0.4])
    hand = np.outer(s, end)
    if curved:
        hand[:, 2] += 0.1 * np.sin(np.pi * s)
    vel = np.gradient(hand, t, axis=0)
    return pd.DataFrame(dict(time_s=t, hand_x_m=hand[:, 0], hand_y_m=hand[:, 1], hand_z_m=hand[:, 2],
                             hand_speed_m_s=np.linalg.norm(vel, axis=1)))


def paper_trajectories():
    trajs = {(t, c): trajectory(DURATION[t], curved=True) for t in TARGETS for c in COSTS}
    trajs.update({(t, "min-jerk"): trajectory(DURATION[t]) for t in TARGETS})
    return trajs


@pytest.fixture
def inputs():
    sim = paper_sim()
    return sim, compare_to_reference(sim, "paper"), paper_trajectories()


def held(df, claim):
    return df.set_index("claim").loc[claim, "held"]


def evidence(df, claim):
    return df.set_index("claim").loc[claim, "evidence"]


def test_all_claims_hold_on_the_papers_numbers(inputs):
    out = paper_claims(*inputs)
    assert list(out.columns) == ["claim", "statement", "held", "evidence"]
    assert tuple(out["claim"]) == CLAIM_IDS and list(out["statement"]) == [CLAIM_STATEMENTS[c] for c in CLAIM_IDS]
    assert str(out["held"].dtype) == "boolean"
    assert out["held"].tolist() == [True] * 8, out[["claim", "evidence"]].to_string()
    assert claims_summary(out) == "8 of 8 claims held"
    assert "high: P+C 130 < min(E 3436, P 320.2, C 285.7)" in evidence(out, "C1") and "J²" in evidence(out, "C1")
    assert "low: E 311.2 > max(P 299" in evidence(out, "C4")
    assert "172.3 < 219.7 < 311.2 mm" in evidence(out, "C4")
    assert "E 52.98 < 61.64 < 115.9" in evidence(out, "C8")
    assert "1e-03" not in CLAIM_STATEMENTS["C6"] and "0.001" in CLAIM_STATEMENTS["C6"]


@pytest.mark.parametrize("claim, target, cost, metric, value", [
    ("C1", "high", "power+com", "total_power_sq_J2", 400.0),   # P+C no longer smallest
    ("C2", "middle", "com", "final_com_sq_m2", 0.1),
    ("C3", "low", "power", "total_power_sq_J2", 12000.0),      # min Power above min Error
    ("C4", "low", "power", "com_ap_mm", 320.0),                # min Error no longer largest at low
    ("C4", "middle", "error", "com_ap_mm", 400.0),             # largest, but no longer rising
    ("C6", "high", "error", "p6_norm", 2e-3),                  # min Error ‖p6‖ not tiny
    ("C6", "low", "power+com", "p6_norm", 1e-3),               # ratio 18× < 100×
    ("C8", "low", "com", "total_energy_J", 50.0),
])
def test_each_sim_claim_flips(inputs, claim, target, cost, metric, value):
    sim, comp, trajs = inputs
    out = paper_claims(set_value(sim, target, cost, metric, value), comp, trajs)
    assert held(out, claim) is not pd.NA and not held(out, claim)
    others = out[out.claim != claim]
    assert others["held"].fillna(False).all(), others.to_string()
    assert "≥" in evidence(out, claim) or "≤" in evidence(out, claim) or "<" in evidence(out, claim)


def test_c5_flips_with_a_significant_comparison(inputs):
    sim, _, trajs = inputs
    bad = set_value(sim, "middle", "power+com", "com_ml_mm", 52.5)
    out = paper_claims(bad, compare_to_reference(bad, "paper"), trajs)
    assert not held(out, "C5") and "significant: middle/com_ml_mm" in evidence(out, "C5")
    assert claims_summary(out) == "7 of 8 claims held; failed: C5"


def test_c5_uses_p_adj_and_the_given_alpha(inputs):
    sim, comp, trajs = inputs
    p = comp.loc[(comp.cost == "power+com") & comp.metric.isin(["com_ap_mm", "com_ml_mm"]), "p_adj"]
    assert held(paper_claims(sim, comp, trajs, alpha=0.05), "C5")
    assert not held(paper_claims(sim, comp, trajs, alpha=float(p.min()) + 1e-9), "C5")
    comp2 = comp.copy()
    comp2.loc[(comp2.cost == "power+com") & (comp2.metric == "com_ap_mm") & (comp2.target == "low"), "p_adj"] = 0.01
    assert not held(paper_claims(sim, comp2, trajs), "C5")


def test_c7_double_peaked_speed_flips(inputs):
    sim, comp, trajs = inputs
    trajs = dict(trajs)
    trajs[("middle", "power")] = trajectory(DURATION["middle"], curved=True, double_peak=True)
    out = paper_claims(sim, comp, trajs)
    assert not held(out, "C7") and "middle/power 2 maxima" in evidence(out, "C7")


def test_c7_curved_min_jerk_path_flips(inputs):
    sim, comp, trajs = inputs
    trajs = dict(trajs)
    trajs[("low", "min-jerk")] = trajectory(DURATION["low"], curved=True)
    out = paper_claims(sim, comp, trajs)
    assert not held(out, "C7") and "low" in evidence(out, "C7")
    ok = paper_claims(sim, comp, paper_trajectories())
    assert held(ok, "C7") and "(straight if ≤ 1e-06)" in evidence(ok, "C7")


def test_not_evaluable_claims_are_na_with_reasons(inputs):
    sim, comp, trajs = inputs
    trajs = {k: v for k, v in trajs.items() if k != ("high", "min-jerk")}
    out = paper_claims(sim.drop(columns="p6_norm"), None, trajs)
    for claim, reason in (("C5", "no comparisons given"), ("C6", "no column 'p6_norm'"),
                          ("C7", "missing trajectories for high/min-jerk")):
        assert held(out, claim) is pd.NA and reason in evidence(out, claim)
    assert claims_summary(out) == "5 of 8 claims held; not evaluable: C5, C6, C7"
    assert held(paper_claims(sim, comp, None), "C7") is pd.NA


def test_missing_rows_and_nan_values_make_claims_na(inputs):
    sim, comp, trajs = inputs
    out = paper_claims(sim[~((sim.target == "low") & (sim.cost == "com"))], comp, trajs)
    assert held(out, "C1") is pd.NA and "no row for low/com" in evidence(out, "C1")
    assert held(out, "C3") is not pd.NA and held(out, "C3")  # C3 does not need min COM
    out = paper_claims(set_value(sim, "high", "error", "total_energy_J", np.nan), comp, trajs)
    assert held(out, "C8") is pd.NA and "non-finite for high/error" in evidence(out, "C8")
    nan_traj = dict(trajs)
    nan_traj[("high", "error")] = trajs[("high", "error")].assign(hand_speed_m_s=np.nan)
    assert held(paper_claims(sim, comp, nan_traj), "C7") is pd.NA


def test_non_converged_runs_are_flagged_but_evaluated(inputs):
    sim, comp, trajs = inputs
    sim = set_value(sim, "high", "power", "converged", False)
    out = paper_claims(sim, comp, trajs)
    assert out["held"].tolist() == [True] * 8
    assert evidence(out, "C1").endswith("(not converged: high/power)")
    assert "not converged" not in evidence(out, "C5") and "not converged" not in evidence(out, "C6")


def test_other_costs_are_ignored(inputs):
    sim, comp, trajs = inputs
    extra = pd.DataFrame([dict(target="high", cost="min-jerk", formulation="paper", converged=True,
                               total_power_sq_J2=np.nan, total_energy_J=1.0)])
    out = paper_claims(pd.concat([sim, extra], ignore_index=True), comp, trajs)
    assert out["held"].tolist() == [True] * 8


def test_bad_inputs_raise(inputs):
    sim, comp, trajs = inputs
    with pytest.raises(ParameterError, match="converged"):
        paper_claims(sim.drop(columns="converged"), comp, trajs)
    with pytest.raises(ParameterError, match="duplicate"):
        paper_claims(pd.concat([sim, sim.iloc[:1]]), comp, trajs)
    with pytest.raises(ParameterError, match="ONE configuration"):
        paper_claims(pd.concat([sim, sim.assign(formulation="other")]), comp, trajs)
    with pytest.raises(ParameterError, match="alpha"):
        paper_claims(sim, comp, trajs, alpha=1.5)
    with pytest.raises(ParameterError, match="p_adj"):
        paper_claims(sim, comp.drop(columns="p_adj"), trajs)
    with pytest.raises(ParameterError, match="hand_speed_m_s"):
        paper_claims(sim, comp, {**trajs, ("high", "error"): trajs[("high", "error")].drop(columns="hand_speed_m_s")})
    with pytest.raises(ParameterError, match="sim"):
        paper_claims([1, 2], comp, trajs)
    with pytest.raises(ParameterError, match="df"):
        claims_summary(pd.DataFrame({"x": [1]}))

