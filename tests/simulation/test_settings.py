"""reachlab.simulation.settings: the one settings object, validated and round-tripped."""
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import reachlab as rl
from reachlab.simulation.settings import SimulationSettings
from tests.conftest import CHANGES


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
