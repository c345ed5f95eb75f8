"""reachlab.body.model: building a body from a subject."""
import pytest

import reachlab as rl


def test_bad_build_options():
    s = rl.Subject(70, 1.7)
    with pytest.raises(rl.ReachlabError, match="end_effector"):
        rl.build_body(s, end_effector="nose")
    with pytest.raises(rl.ReachlabError, match="subject"):
        rl.build_body({"mass_kg": 70})
