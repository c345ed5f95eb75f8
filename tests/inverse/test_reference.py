import numpy as np
import pandas as pd
import pytest

from reachlab.errors import ParameterError
from reachlab.ingest.layout import TRIALS_FILE, trajectory_path, trials_table, write_trajectory
from reachlab.inverse.reference import reference_from_processed, reference_from_simulation
from reachlab.vocabulary import DOF_NAMES


@pytest.fixture(scope="module")
def processed(tmp_path_factory, truth):
    """A processed folder holding the true simulation twice as S01's middle-target trials, padded with
    stationary samples before onset and after contact (so the cut onset → contact matters)."""
    root = tmp_path_factory.mktemp("processed")
    sim = truth[1].trajectory
    rows = []
    for k, pad in ((1, 20), (2, 35)):
        df = pd.concat([sim.iloc[[0] * pad], sim, sim.iloc[[-1] * 10]], ignore_index=True)
        df["time_s"] = np.arange(len(df)) * 1e-3
        tid = f"S01_middle_{k}"
        write_trajectory(df, trajectory_path(root, tid), subject="S01", synthetic=True)
        row = {"subject": "S01", "target": "middle", "trial": k, "source": f"{tid}.txt", "ok": True,
               "movement": "reach", "onset_idx": pad, "contact_idx": pad + len(sim) - 1, "trial_id": tid,
               "onset_s": pad * 1e-3, "contact_s": (pad + len(sim) - 1) * 1e-3,
               "zero_joints": "" if k == 1 else "cervical"}
        row.update({f"q0_{n}": float(sim[f"q_{n}"].iloc[0]) for n in DOF_NAMES})
        rows.append(row)
    trials_table(rows).to_parquet(root / TRIALS_FILE)
    return root


def test_reference_from_processed_is_the_simulation(processed, true_reference):
    ref = reference_from_processed(processed, "S01", "middle")
    assert ref.trial_ids == ("S01_middle_1", "S01_middle_2")
    np.testing.assert_allclose(ref.q_rad, true_reference.q_rad, atol=1e-12)
    np.testing.assert_allclose(ref.hand_m, true_reference.hand_m, atol=1e-12)
    np.testing.assert_allclose(ref.com_m, true_reference.com_m, atol=1e-12)
    np.testing.assert_allclose(ref.q0_rad, true_reference.q0_rad, atol=1e-12)
    assert ref.duration_s == pytest.approx(true_reference.duration_s, abs=1e-9)
    one = reference_from_processed(processed, "S01", "middle", trial_ids=["S01_middle_2"])
    assert one.trial_ids == ("S01_middle_2",)
    # a joint held at 0 in any of the trials is unmeasured in their mean
    cervical = ("cervical_flex", "cervical_abd", "cervical_rot")
    assert ref.unmeasured == one.unmeasured == cervical and ref.measured.sum() == 33
    assert reference_from_processed(processed, "S01", "middle", trial_ids=["S01_middle_1"]).unmeasured == ()


def test_measured_mask_from_joint_names():
    from reachlab.inverse.reference import measured_mask

    m = measured_mask("cervical,r_wrist, l_wrist")
    assert m.sum() == 27 and not m[DOF_NAMES.index("l_wrist_rot")] and m[DOF_NAMES.index("l_elbow_flex")]
    assert measured_mask(["r_wrist"]).sum() == 33 and measured_mask("").all() and measured_mask(()).all()
    with pytest.raises(ParameterError, match=r"zero_joints: expected joint names of the model, got \['neck'\]"):
        measured_mask("neck,r_wrist")


def test_reference_measured_mask_checked(truth):
    ref = reference_from_simulation(truth[1], n_points=11)
    assert ref.measured.all() and ref.unmeasured == ()
    for bad in (np.zeros(36, dtype=bool), np.ones(35, dtype=bool), np.ones(36)):
        with pytest.raises(ParameterError, match="Reference.measured: expected a \\(36,\\) boolean mask"):
            reference_from_simulation(truth[1], n_points=11, measured=bad)


def test_reference_from_simulation_shapes(truth):
    ref = reference_from_simulation(truth[1], n_points=51)
    assert ref.q_rad.shape == (51, 36) and ref.hand_m.shape == (51, 3) and ref.pct[-1] == 100.0
    np.testing.assert_allclose(ref.hand_m[-1], truth[1].trajectory[["hand_x_m", "hand_y_m", "hand_z_m"]].iloc[-1])


@pytest.mark.parametrize("subject, target, ids, match", [
    ("S02", "middle", None, "subject 'S02' has no ok reach trials"),
    ("S01", "high", None, "no processed data at target 'high'"),
    ("S01", "middle", ["S01_middle_9"], "S01_middle_9"),
    ("S01", "top", None, "top"),
])
def test_bad_selection_is_a_one_line_error(processed, subject, target, ids, match):
    with pytest.raises(ParameterError, match=match) as exc:
        reference_from_processed(processed, subject, target, trial_ids=ids)
    assert "\n" not in str(exc.value)
