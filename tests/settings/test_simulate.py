"""reachlab.settings.simulate: the one simulation settings object (validated, round-tripped, hashed into the
run keys exactly as before) and the simulated subject."""
import dataclasses

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import reachlab as rl
from reachlab.settings import SimulationSettings, SubjectSettings
from reachlab.simulation.runner import RunSpec
from tests.conftest import CHANGES
from reachlab.simulation.costspec import MIN_JERK_MOTION


@pytest.mark.parametrize("kwargs, word", [
    (dict(damping="levenberg"), "damping"), (dict(target_plane="coronal"), "target_plane"),
    (dict(starts=0), "starts"), (dict(start_noise_rad=-1e-3), "start_noise_rad"), (dict(seed=-1), "seed"),
    (dict(mu0=0.0), "mu0"), (dict(dt_s="fast"), "dt_s"), (dict(lambda0="best"), "lambda0"),
])
def test_bad_settings(kwargs, word):
    with pytest.raises(rl.ReachlabError, match=word):
        SimulationSettings(**kwargs)


def test_settings_round_trip():
    s = SimulationSettings(lambda0={"power": 1e-3, "com": "paper"}, starts=4, damping="marquardt")
    assert SimulationSettings.from_dict(s.to_dict()) == s
    with pytest.raises(rl.ReachlabError, match="unknown"):
        SimulationSettings.from_dict({"dampng": "identity"})


def test_settings_repr_shows_only_what_differs_and_evaluates_back():
    assert repr(SimulationSettings()) == "SimulationSettings()"
    s = SimulationSettings(formulation="constrained", lambda0={"power": 1e-3}, starts=4)
    assert repr(s) == "SimulationSettings(lambda0={'power': 0.001}, formulation='constrained', starts=4)"


@settings(max_examples=30, deadline=None)
@given(st.dictionaries(st.sampled_from(sorted(CHANGES)), st.booleans()))
def test_settings_repr_round_trips(chosen):
    s = SimulationSettings(**{k: CHANGES[k] for k, use in chosen.items() if use})
    assert eval(repr(s), {"SimulationSettings": SimulationSettings}) == s
    assert repr(s).count("=") == sum(chosen.values())


def test_run_keys_are_those_of_existing_caches():
    """The keys of runs cached before the settings layer (reachlab 8e04d18): a changed key recomputes every run."""
    changed = SimulationSettings(lambda0={"power": 1e-3, "com": "paper"}, starts=3, start_noise_rad=1e-3, seed=2,
                                 mu0=3, formulation="constrained", tie_break="none")
    keys = [RunSpec(68.59, 1.6912, "mixed", "high", "power", s, None, start).key()[:16]
            for s in (SimulationSettings(), changed) for start in (0, 1)]
    assert keys == ["712abecf332bf412", "461df85eced78588", "e2c02e350228a642", "188325318abf0495"]
    jerk = RunSpec(70, 1.7, "male", "low", MIN_JERK_MOTION, changed, (0.1,) * 36, 0).key()[:16]
    # deliberately changed with issue 25 (min jerk is the reference motion 'min-jerk', no longer the cost 'jerk':
    # the key hashes the new name; it was fdf75769e3362b84); a closed-form run costs milliseconds to recompute
    assert jerk == "a6687a3815494816"
    # the default tie-break (nearest_start) changes constrained runs' keys only, deliberately
    tied = dataclasses.replace(changed, tie_break="nearest_start")
    assert RunSpec(68.59, 1.6912, "mixed", "high", "power", tied).key()[:16] != keys[2]


def test_run_fields_follow_the_declared_cache():
    s = SimulationSettings(starts=4, initial_posture="zero", seed=3)
    assert {"starts", "initial_posture", "start_noise_rad", "seed"}.isdisjoint(s.run_fields(0))
    assert s.run_fields(2)["seed"] == 3 and "starts" not in s.run_fields(2)
    assert SimulationSettings(lambda0={"com": 2, "power": 1}).run_fields()["lambda0"] == [("com", 2.0), ("power", 1.0)]


def test_numbers_are_numbers():
    assert SimulationSettings(mu0=3).mu0 == 3.0 and isinstance(SimulationSettings(mu0=3).mu0, float)
    assert SimulationSettings(lambda0=1).lambda0 == 1.0
    for bad in (dict(starts=1.5), dict(starts=True), dict(xtol=float("nan")), dict(lambda0=-1),
                dict(lambda0={"power": "best"}), dict(initial_posture="")):
        with pytest.raises(rl.ReachlabError, match=next(iter(bad))):
            SimulationSettings(**bad)


def test_subject_settings():
    s = SubjectSettings()
    assert (s.mass_kg, s.height_m, s.sex) == (68.59, 1.6912, "mixed")
    for bad, match in ((dict(mass_kg=0), r"simulate\.mass_kg: expected a number > 0\.0, got 0"),
                       (dict(sex="other"), r"simulate\.sex: expected one of male, female, mixed, got 'other'")):
        with pytest.raises(rl.ReachlabError, match=match):
            SubjectSettings(**bad)
