from pathlib import Path

import numpy as np
import pytest

import reachlab as rl
from reachlab.simulation import plugins
from reachlab.simulation.costspec import CostSpec
from reachlab.simulation.controller import PolynomialController
from reachlab.simulation.problem import Problem, residual
from reachlab.simulation.quadrature import gauss_legendre
from reachlab.simulation.simulate import simulate

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "costs"
SPECS = [f"{EXAMPLES}/torque_change.py:MinTorqueChange", f"{EXAMPLES}/discomfort.py:JointDiscomfort",
         f"{EXAMPLES}/angular_jerk.py:MinAngularJerk"]


@pytest.mark.parametrize("spec", SPECS)
def test_example_plugins_jacobians(body, spec):
    (term,) = CostSpec.parse(f"error+{spec}").objects()
    ctrl = PolynomialController(0.56, np.zeros(36))
    pb = Problem.create(body, ctrl, rl.target_position(body, "high"), [term], [0.1], gauss_legendre(0.56, 20))
    x = np.random.default_rng(0).normal(scale=0.2, size=72)
    _, J = residual(pb, x)
    cols = []
    for i in range(x.size):
        h = 1e-6 * max(1, abs(x[i]))
        xp, xm = x.copy(), x.copy()
        xp[i] += h
        xm[i] -= h
        cols.append((residual(pb, xp, jacobian=False)[0] - residual(pb, xm, jacobian=False)[0]) / (2 * h))
    Jn = np.stack(cols, axis=1)
    assert np.abs(J - Jn).max() / np.abs(Jn).max() < 1e-5


@pytest.mark.parametrize("spec", SPECS)
def test_example_plugins_simulate(body, spec):
    res = simulate(body, "middle", f"power+com+{spec}")
    assert res.converged, res.message
    assert res.cost.startswith("power+com+") and ":" not in res.cost
    assert set(res.lambda0) == {"power", "com", res.cost.split("+")[-1]}


class _NoPartials:
    name, kind = "hand_height", "integral"

    def u(self, ev):
        return ev.hand[:, 2:3] - 1.0


def test_term_without_partials_is_differentiated_numerically(body):
    ctrl = PolynomialController(0.56, np.zeros(36))
    pb = Problem.create(body, ctrl, rl.target_position(body, "high"), [_NoPartials()], [1.0],
                        gauss_legendre(0.56, 12))
    x = np.random.default_rng(1).normal(scale=0.2, size=72)
    with pytest.warns(UserWarning, match="numerically"):
        _, J = residual(pb, x)

    class WithPartials(_NoPartials):
        def partials(self, ev):
            p = np.zeros((ev.t.size, 1, 3))
            p[:, 0, 2] = 1.0
            return {"hand": p}

    pb2 = Problem.create(body, ctrl, pb.target, [WithPartials()], [1.0], gauss_legendre(0.56, 12))
    _, J2 = residual(pb2, x)
    assert np.abs(J - J2).max() / np.abs(J2).max() < 1e-5


def test_entry_point_and_module_resolution(monkeypatch):
    class EP:
        name = "mine"

        def load(self):
            return _NoPartials

    monkeypatch.setattr(plugins, "entry_points", lambda group: [EP()] if group == "reachlab.costs" else [])
    cost = CostSpec.parse("error+mine")
    assert cost.name == "error+mine" and cost.objects()[0].name == "hand_height"
    assert cost.terms[0].source == "entry point"
    cost = CostSpec.parse("reachlab.simulation.costs:JointTorque")
    assert cost.name == "torque" and cost.objects()[0].name == "torque" and cost.terms[0].source == "module"


@pytest.mark.parametrize("spec, word", [
    ("error+nothing", "unknown term"), ("/no/such/file.py:X", "does not exist"),
    ("reachlab.simulation.costs:Nope", "no attribute"), ("no_such_pkg_zz:X", "cannot import"),
    ("", "expected a name"), ("reachlab.units:deg_to_rad", "missing attribute"),
])
def test_bad_specs(spec, word):
    with pytest.raises(rl.ReachlabError, match=word):
        CostSpec.parse(spec)


PLUGINS = {
    "raises": ("class Boom:\n    name, kind = 'boom', 'integral'\n    def u(self, ev):\n        raise RuntimeError('kaput')\n",
               "Boom", r"cost term 'boom' \(Boom in .*raises\.py\): u\(\) raised RuntimeError: kaput"),
    "nan": ("import numpy as np\nclass N:\n    name, kind = 'nanny', 'integral'\n"
            "    def u(self, ev):\n        return np.full((ev.t.size, 2), np.nan)\n",
            "N", r"cost term 'nanny' \(N in .*nan\.py\): u\(\) returned \d+ non-finite value"),
    "shape": ("import numpy as np\nclass Bad:\n    name, kind = 'bad', 'integral'\n"
              "    def u(self, ev):\n        return np.zeros((3, 2, 2))\n",
              "Bad", r"u\(\) must return shape \(N, m\) with N = \d+ samples of the uniform grid, got shape \(3, 2, 2\)"),
    "partials": ("import numpy as np\nclass P:\n    name, kind = 'pp', 'integral'\n"
                 "    def u(self, ev):\n        return np.zeros((ev.t.size, 1))\n"
                 "    def partials(self, ev):\n        raise KeyError('tau')\n",
                 "P", r"cost term 'pp' \(P in .*partials\.py\): partials\(\) raised KeyError"),
    "syntax": ("class X(:\n", "X", r"cannot load plug-in file .*syntax\.py: SyntaxError"),
    "noname": ("class Nn:\n    kind = 'integral'\n    def u(self, ev):\n        return 0\n", "Nn",
               r"cost term Nn: missing attribute 'name'"),
    "kind": ("class K:\n    name, kind = 'k', 'sometimes'\n    def u(self, ev):\n        return 0\n", "K",
             r"cost term 'k': kind must be 'integral' or 'final', got 'sometimes'"),
    "ctor": ("class C:\n    name, kind = 'c', 'integral'\n    def __init__(self):\n        raise OSError('no licence')\n"
             "    def u(self, ev):\n        return 0\n", "C", r"C\(\) raised OSError: no licence"),
}


@pytest.mark.parametrize("stem", sorted(PLUGINS))
def test_a_broken_plugin_is_one_line_naming_it(body, tmp_path, stem):
    source, cls, match = PLUGINS[stem]
    path = tmp_path / f"{stem}.py"
    path.write_text(source)
    with pytest.raises(rl.ReachlabError, match=match) as info:
        simulate(body, "high", f"error+{path}:{cls}")
    assert "\n" not in str(info.value)
