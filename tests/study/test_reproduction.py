"""What reproduces: the claims per variant, λ₀ in the open, the spread over starts (reachlab.study.reproduction)."""
import numpy as np
import pandas as pd
import pytest

from reachlab.settings import SimulationSettings
from reachlab.simulation.costs import PAPER_LAMBDA0
from reachlab.stats.claims import CLAIM_IDS, claims_matrix
from reachlab.study.compare import CLAIM_VARIANTS, ComparisonSpec, run_comparison


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    out = tmp_path_factory.mktemp("repro")
    settings = ComparisonSpec(simulation=SimulationSettings(starts=2, start_noise_rad=1e-4))
    return run_comparison(settings, out_dir=out, jobs=1), out


def test_claims_under_every_variant(compared):
    res, out = compared
    claims = pd.read_csv(out / "tables" / "claims.csv")
    assert len(claims) == len(CLAIM_VARIANTS) * len(CLAIM_IDS)
    assert set(zip(claims["formulation"], claims["target_plane"])) == set(CLAIM_VARIANTS)
    own = claims[claims["this_configuration"]]
    assert list(own["claim"]) == list(CLAIM_IDS)
    assert set(own["formulation"]) == {"paper"} and set(own["target_plane"]) == {"protocol"}
    # every claim that does not hold says why (as far as established)
    failed = claims[claims["held"] == False]  # noqa: E712
    assert failed["why_not"].fillna("").str.len().gt(20).all()
    # C6: min Error's p6 is exactly zero in every variant (the exact controller)
    assert claims[claims["claim"] == "C6"]["evidence"].str.contains("E 0 ≤").all()
    m = claims_matrix(res.tables["claims"])
    assert list(m["Claim"]) == list(CLAIM_IDS) and len(m.columns) == 2 + len(CLAIM_VARIANTS)
    # C1 cannot hold at a true constrained optimum: min Power has the least power² there
    assert not m.loc[m["Claim"] == "C1", "constrained / protocol"].eq("held").any()


def test_lambda0_table_is_the_rule_at_min_error(compared):
    res, out = compared
    lam = pd.read_csv(out / "tables" / "lambda0.csv")
    assert set(lam["term"]) == {"power", "com"} and len(lam) == 6
    sim = res.sim.set_index(["target", "cost"])
    for r in lam.itertuples(index=False):
        assert r.lambda0_used == pytest.approx(PAPER_LAMBDA0[r.term][r.target])
        # J at the min Error solution by the cost term equals the metric computed from the trajectory
        metric = {"power": "total_power_sq_J2", "com": "final_com_sq_m2"}[r.term]
        assert r.J_min_error == pytest.approx(sim.loc[(r.target, "error"), metric], rel=1e-6)
        assert r.lambda0_rule == pytest.approx(1.0 / r.J_min_error)
        assert r.lambda0_J_min_error == pytest.approx(r.lambda0_used * r.J_min_error)


def test_robustness_tables(compared):
    res, out = compared
    spread = pd.read_csv(out / "tables" / "robustness.csv")
    starts = pd.read_csv(out / "tables" / "starts.csv")
    # both formulations at both default levels (constrained: + the weighted cost per run)
    assert len(spread) == 2 * (3 * 4 * 5 + 3 * 4 * 6) and (spread["n_starts"] == 2).all()
    assert set(zip(spread["formulation"], spread["start_noise_rad"])) == {
        (f, lv) for f in ("paper", "constrained") for lv in (1e-4, 1e-2)}
    # with the default tie-break the constrained min COM is the same from every start
    com = spread[(spread["formulation"] == "constrained") & (spread["cost"] == "com")
                 & (spread["metric"].isin(["total_power_sq_J2", "total_energy_J"]))]
    assert (com["rel_dev"] <= 0.01).all()
    assert sorted(starts["start"].unique()) == [0, 1] and len(starts) == 3 * 4 * 2
    assert "Measured:" in res.tables["robustness"].attrs["caption"]
    # start 0 in metrics is start 0 in starts
    s0 = starts[starts["start"] == 0].set_index(["target", "cost"])["com_ap_mm"]
    got = res.sim.set_index(["target", "cost"])["com_ap_mm"]
    np.testing.assert_allclose(s0.loc[got.index].to_numpy(), got.to_numpy())


def test_no_robustness_table_with_one_start(tmp_path):
    res = run_comparison(ComparisonSpec(), out_dir=tmp_path)
    assert "robustness" not in res.tables and not (tmp_path / "tables" / "robustness.csv").exists()
    assert (tmp_path / "tables" / "claims.csv").exists()


def test_claims_over_starts_held_only_if_held_at_every_start(compared):
    res, out = compared
    claims = pd.read_csv(out / "tables" / "claims.csv")
    own_plane = claims[claims["target_plane"] == "protocol"]
    for level in (1e-4, 1e-2):                         # the default robustness levels, both formulations
        assert own_plane[f"held_share_{level:g}_rad"].notna().all()
    assert claims[claims["target_plane"] == "midsagittal"]["held_share_0.01_rad"].isna().all()
    # held ⇔ held at start 0 and at every start of both levels
    every = own_plane[["held_share_0.0001_rad", "held_share_0.01_rad"]].eq(1.0).all(axis=1) & own_plane["held_start0"]
    assert (own_plane["held"] == every).all()
    # C6 in the paper formulation: min Error leaves p6 where the start put it — held at start 0 only
    c6 = own_plane[(own_plane["claim"] == "C6") & (own_plane["formulation"] == "paper")].iloc[0]
    assert bool(c6["held_start0"]) and not bool(c6["held"])
    assert c6["over_starts"].startswith("held at start 0 only") and c6["held_share_0.01_rad"] == 0.5
    # no claim is shown "held" in the matrix that fails at some start
    m = claims_matrix(res.tables["claims"])
    shown = m.set_index("Claim")["paper / protocol"]
    assert shown["C6"] == "held at start 0 only"
    assert all(shown[c] != "held" for c in own_plane[(own_plane["formulation"] == "paper") & ~own_plane["held"]
                                                     .astype(bool)]["claim"])
