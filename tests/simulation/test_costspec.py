"""reachlab.simulation.costspec: a cost parsed once (CostSpec), min jerk as a reference motion, the old spellings."""
import dataclasses
import hashlib
import json
import pickle

import pytest

from reachlab._version import __version__
from reachlab.errors import ReachlabError
from reachlab.settings import SimulationSettings
from reachlab.simulation import costspec
from reachlab.simulation.costspec import MIN_JERK_MOTION, CostSpec, ReferenceMotion, cost_of_terms, parse_strategy
from reachlab.simulation.runner import RunSpec, with_starts

PLUGIN = ("import numpy as np\nclass Lift:\n    name, kind = 'lift', 'integral'\n"
          "    def u(self, ev):\n        return ev.hand[:, 2:3]\n")


def _plugin(tmp_path, text=PLUGIN):
    path = tmp_path / "lift.py"
    path.write_text(text)
    return f"error+power+{path}:Lift"


def test_a_cost_is_resolved_once_per_run_spec(monkeypatch):
    calls = []
    real = costspec.resolve_token
    monkeypatch.setattr(costspec, "resolve_token", lambda token: calls.append(token) or real(token))
    spec = RunSpec(68.59, 1.6912, "mixed", "high", "error+power+com", SimulationSettings(starts=3))
    runs = with_starts([spec])
    [(s.key(), s.stem(), s.formulation) for s in runs]
    assert calls == ["error", "power", "com"]          # once, at the spec; starts, keys and stems re-use it
    assert all(s.cost == spec.cost for s in runs) and isinstance(spec.cost, CostSpec)


def test_terms_names_and_lambda0_per_term():
    c = CostSpec.parse("power+com", lambda0={"power": 1e-3, "com": "paper"})
    assert (c.text, c.name, c.term_names) == ("power+com", "power+com", ("power", "com"))
    assert c.lambda0 == (("power", 1e-3), ("com", "paper"))
    assert [t.source for t in c.terms] == ["built-in", "built-in"] and not c.closed_form
    assert CostSpec.parse("error").terms == () and CostSpec.parse("error+jerk").term_names == ("jerk",)
    with pytest.raises(ReachlabError, match=r"lambda0: no value for term 'com'"):
        CostSpec.parse("power+com", lambda0={"power": 1.0})
    with pytest.raises(ReachlabError, match="appears twice"):
        CostSpec.parse("power+error+power")


def test_equal_costs_are_equal_hashable_picklable_and_round_trip(tmp_path):
    text = _plugin(tmp_path)
    a, b = CostSpec.parse(text, lambda0="rule"), CostSpec.parse(text, lambda0="rule")
    assert a == b and hash(a) == hash(b) and len({a, b}) == 1
    assert pickle.loads(pickle.dumps(a)) == a
    d = json.loads(json.dumps(a.to_dict()))
    assert CostSpec.from_dict(d) == a
    assert CostSpec.from_dict(CostSpec.parse("power").to_dict()) == CostSpec.parse("power")
    assert a != CostSpec.parse(text) and a.with_lambda0("paper") == CostSpec.parse(text)


def test_the_run_key_of_a_plug_in_cost_is_the_one_cached_runs_have(tmp_path):
    """The key as RunSpec computed it before CostSpec (the plug-in file's bytes hashed), so caches stay valid."""
    text = _plugin(tmp_path)
    settings = SimulationSettings()
    spec = RunSpec(68.59, 1.6912, "mixed", "low", text, settings)
    old = {"mass_kg": 68.59, "height_m": 1.6912, "sex": "mixed", "target": "low", "cost": text,
           "initial_posture": None, "start": 0, "settings": settings.run_fields(0),
           "plugins": hashlib.sha256(PLUGIN.encode()).hexdigest(), "version": __version__}
    assert spec.key() == hashlib.sha256(json.dumps(old, sort_keys=True, default=repr).encode()).hexdigest()
    assert spec.stem() == f"low__error+power+Lift__paper__{spec.key()[:12]}"
    assert spec.cost.name == "error+power+lift" and spec.cost.terms[-1].source == "file"


def test_a_changed_plug_in_file_changes_the_key(tmp_path):
    text = _plugin(tmp_path)
    before = RunSpec(68.59, 1.6912, "mixed", "low", text)
    _plugin(tmp_path, PLUGIN + "# a comment is a change too\n")
    after = RunSpec(68.59, 1.6912, "mixed", "low", text)
    assert after.cost.digest != before.cost.digest and after.cost.terms[-1].digest != before.cost.terms[-1].digest
    assert after.key() != before.key()
    assert RunSpec(68.59, 1.6912, "mixed", "low", text).key() == after.key()


@pytest.mark.parametrize("old", ["jerk", " jerk", "min-jerk"])
def test_old_spellings_are_one_line_errors_naming_the_new_one(old):
    with pytest.raises(ReachlabError) as info:
        CostSpec.parse(old)
    text = str(info.value)
    assert "\n" not in text and "--reference-motion min-jerk" in text
    if old.strip() == "jerk":
        assert "'error+jerk'" in text


def test_min_jerk_is_a_reference_motion():
    assert MIN_JERK_MOTION.closed_form and MIN_JERK_MOTION.name == "min-jerk" and MIN_JERK_MOTION.terms == ()
    spec = RunSpec(68.59, 1.6912, "mixed", "high", MIN_JERK_MOTION, SimulationSettings(starts=4, formulation="constrained"))
    assert spec.formulation == "closed-form" and [s.start for s in with_starts([spec])] == [0]
    assert spec.stem().startswith("high__min-jerk__closed-form__")
    assert parse_strategy(MIN_JERK_MOTION) is MIN_JERK_MOTION
    with pytest.raises(ReachlabError, match="reference motion: expected one of"):
        ReferenceMotion("max-jerk")
    # the closed form ignores every optimiser setting
    other = dataclasses.replace(spec, settings=SimulationSettings(formulation="paper", mu0=1.0))
    assert other.key() == spec.key()


def test_a_mix_of_terms_is_never_an_old_spelling():
    assert cost_of_terms(["jerk"]).text == "error+jerk"
    assert cost_of_terms(["power", "jerk"]).text == "power+jerk"
    assert cost_of_terms(["power"]).term_names == ("power",)
