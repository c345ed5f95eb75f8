"""reachlab.simulation.settings: the one settings object, validated and round-tripped."""
import pytest

import reachlab as rl
from reachlab.simulation.settings import SimulationSettings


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
