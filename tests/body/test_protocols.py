"""reachlab.body.protocols: the Pinocchio wrapper implements BodyBackend member by member."""
from __future__ import annotations

import inspect

from reachlab.body import pinocchio_backend
from reachlab.body.protocols import BodyBackend


def _members():
    return [n for n, v in vars(BodyBackend).items() if callable(v) and not n.startswith("_")]


def test_the_pinocchio_backend_is_a_body_backend():
    assert isinstance(pinocchio_backend, BodyBackend)
    assert len(_members()) >= 10


def test_parameters_match_the_protocol():
    for name in _members():
        want = list(inspect.signature(getattr(BodyBackend, name)).parameters)[1:]  # without self
        got = list(inspect.signature(getattr(pinocchio_backend, name)).parameters)
        assert got == want, name


def test_an_engine_missing_a_member_is_not_a_backend():
    class Partial:
        def rnea(self, model, data, q, v, a):
            return q
    assert not isinstance(Partial(), BodyBackend)
