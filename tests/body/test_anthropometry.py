import numpy as np
import pandas as pd
import pytest

import reachlab as rl
from reachlab.body.anthropometry import DE_LEVA_ROW, REFERENCE_STATURE_M

SHARED = "/work/shared/reference/de_leva_1996.csv"


def _published():
    # the packaged copy must equal the published table shipped in shared/
    import importlib.resources as r
    with r.files("reachlab.data").joinpath("de_leva_1996.csv").open() as fh:
        return pd.read_csv(fh)


@pytest.mark.parametrize("sex", ["male", "female"])
def test_segment_masses_are_de_leva_fractions(sex):
    mass = 81.3
    body = rl.build_body(rl.Subject(mass_kg=mass, height_m=1.80, sex=sex))
    tab = _published()
    for seg in body.segments:
        kind = seg.name[2:] if seg.name[:2] in ("r_", "l_") else seg.name
        pct = tab[(tab.segment == DE_LEVA_ROW[kind]) & (tab.sex == sex)].mass_pct.iloc[0]
        factor = 2 if kind in ("thigh", "shank") else 1
        assert seg.mass_kg == pytest.approx(factor * pct / 100 * mass, rel=1e-12)


def test_published_values_spot_check(male_body):
    # de Leva Table 4, male thigh: 14.16 % mass, 422.2 mm at 1741 mm stature; doubled here
    thigh = male_body.segments[1]
    assert thigh.mass_kg == pytest.approx(2 * 0.1416 * 70.0)
    assert thigh.length_m == pytest.approx(0.4222 * 1.75 / 1.741)
    # radius of gyration about the AP axis 32.9 % of length
    assert thigh.inertia_kgm2[0] == pytest.approx(thigh.mass_kg * (0.329 * thigh.length_m) ** 2)


def test_lengths_scale_with_stature():
    a = rl.build_body(rl.Subject(70, 1.60, "female"))
    b = rl.build_body(rl.Subject(70, 1.80, "female"))
    for sa, sb in zip(a.segments, b.segments):
        assert sb.length_m / sa.length_m == pytest.approx(1.80 / 1.60)


def test_mixed_is_7_to_8_weighted():
    m = rl.build_body(rl.Subject(68.59, 1.6912, "male"))
    f = rl.build_body(rl.Subject(68.59, 1.6912, "female"))
    x = rl.build_body(rl.Subject(68.59, 1.6912, "mixed"))
    for sm, sf, sx in zip(m.segments, f.segments, x.segments):
        assert sx.mass_kg == pytest.approx((7 * sm.mass_kg + 8 * sf.mass_kg) / 15)
        assert sx.length_m == pytest.approx((7 * sm.length_m + 8 * sf.length_m) / 15)


def test_total_mass_excludes_feet_only(male_body):
    # 100 % of body mass minus both feet (2 × 1.37 %)
    assert male_body.total_mass_kg == pytest.approx(70.0 * (1 - 2 * 0.0137), rel=1e-9)


def test_standing_com_height_plausible(body, male_body):
    # Standing whole-body COM of adults is ≈ 0.55–0.58 of stature (Winter 2009, ch. 4; Dempster
    # 1955).  The model has no feet (2.7 % of mass at floor level), which raises it by ≈ 0.015 H,
    # and de Leva's chain + Winter's ankle height is ≈ 1–2 % taller than stature: accept 0.55–0.60.
    z = np.zeros((1, 36))
    for b in (body, male_body):
        com = rl.inverse_dynamics(b, z, z, z).com[0]
        assert 0.55 < com[2] / b.subject.height_m < 0.60
        assert abs(com[0]) < 1e-12 and abs(com[1]) < 1e-12


def test_reference_table_matches_shared_copy():
    import os
    if os.path.exists(SHARED):
        pd.testing.assert_frame_equal(_published(), pd.read_csv(SHARED))
    assert set(REFERENCE_STATURE_M) == {"male", "female"}


@pytest.mark.parametrize("kwargs, word", [
    (dict(mass_kg=0, height_m=1.7), "mass_kg"),
    (dict(mass_kg=-3, height_m=1.7), "mass_kg"),
    (dict(mass_kg=70, height_m=0), "height_m"),
    (dict(mass_kg=70, height_m=170), "centimetres"),
    (dict(mass_kg=float("nan"), height_m=1.7), "mass_kg"),
    (dict(mass_kg=70, height_m=1.7, sex="robot"), "sex"),
    (dict(mass_kg=5000, height_m=1.7), r"mass_kg: expected a person's value in kg \(2–500\), got 5000"),
    (dict(mass_kg=0.001, height_m=1.7), r"mass_kg: expected a person's value in kg"),
    (dict(mass_kg=70, height_m=0.2), r"height_m: expected a person's value in m \(0\.4–3\)"),
])
def test_bad_subject(kwargs, word):
    with pytest.raises(rl.ReachlabError, match=word):
        rl.Subject(**kwargs)
    with pytest.raises(ValueError):
        rl.Subject(**kwargs)


@pytest.mark.parametrize("kwargs, word", [(dict(mass_kg=15, height_m=1.7), "mass_kg = 15 kg is implausible"),
                                          (dict(mass_kg=300, height_m=1.7), "mass_kg = 300 kg"),
                                          (dict(mass_kg=70, height_m=0.9), "height_m = 0.9 m is implausible"),
                                          (dict(mass_kg=70, height_m=2.5), "height_m = 2.5 m")])
def test_implausible_subject_warns_and_is_used_as_given(kwargs, word):
    from reachlab.body.anthropometry import PlausibilityWarning

    with pytest.warns(PlausibilityWarning, match=word):
        subj = rl.Subject(**kwargs)
    assert (subj.mass_kg, subj.height_m) == (kwargs["mass_kg"], kwargs["height_m"])


def test_paper_subject_gives_no_warning():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rl.Subject(68.59, 1.6912, "mixed")
