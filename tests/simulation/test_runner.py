"""reachlab.simulation.runner: run specs (the cache key of the one settings object, the starts)."""
import dataclasses

from reachlab.simulation.settings import SimulationSettings
from reachlab.simulation.runner import RunSpec, with_starts


def _spec(**settings):
    return RunSpec(68.59, 1.6912, "mixed", "high", "power", SimulationSettings(**settings))


def test_every_setting_that_matters_changes_the_run_key():
    base = _spec()
    changed = dict(lambda0="rule", formulation="constrained", damping="marquardt", mu0=0.5, jacobian="fd",
                   target_plane="midsagittal", error_tol_m=0.001, xtol=1e-7, ftol=1e-7, kkt_tol=1e-5, max_iter=50,
                   order=7, n_nodes=20, dt_s=2e-3)
    fields = {f.name for f in dataclasses.fields(SimulationSettings)}
    assert set(changed) | {"starts", "initial_posture", "start_noise_rad", "seed"} == fields
    for name, value in changed.items():
        assert _spec(**{name: value}).key() != base.key(), name
    # the number of starts and the (resolved elsewhere) posture option do not change one run
    assert _spec(starts=5).key() == base.key() and _spec(initial_posture="zero").key() == base.key()
    # start 0 ignores noise and seed; a perturbed start does not
    assert _spec(start_noise_rad=1e-2, seed=3).key() == base.key()
    one = dataclasses.replace(base, start=1)
    assert dataclasses.replace(_spec(seed=3), start=1).key() != one.key()
    assert dataclasses.replace(_spec(start_noise_rad=1e-2), start=1).key() != one.key()


def test_with_starts_expands_each_spec():
    spec = _spec(starts=3)
    jerk = dataclasses.replace(spec, cost="jerk")
    got = with_starts([spec, jerk])
    assert [s.start for s in got] == [0, 1, 2, 0]
    assert len({s.key() for s in got}) == 4
