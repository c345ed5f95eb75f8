import numpy as np
import pytest

from reachlab.signals.metrics import movement_metrics
from reachlab.vocabulary import METRIC_NAMES


def test_known_answers():
    t = np.linspace(0, 1, 1001)
    power = np.zeros((t.size, 36))
    power[:, 0] = 2.0          # constant 2 W on one DoF
    power[:, 5] = -3.0 * t     # a DoF absorbing power
    com = np.zeros((t.size, 3))
    com[:, 0] = 0.1 * t        # 100 mm anterior at the end
    com[:, 1] = -0.05 * t**2   # 50 mm to the right
    hand = np.stack([t, 0 * t, 0 * t], axis=1)  # 1 m/s along x
    m = movement_metrics(t, power, com, hand, np.array([1.0, 0.003, 0.004]))
    assert set(m) == set(METRIC_NAMES)
    assert m["movement_time_s"] == pytest.approx(1.0)
    assert m["total_energy_J"] == pytest.approx(2.0 + 1.5, rel=1e-6)
    assert m["total_power_sq_J2"] == pytest.approx(4.0 + 9.0 / 3, rel=1e-5)
    assert m["com_ap_mm"] == pytest.approx(100.0)
    assert m["com_ml_mm"] == pytest.approx(-50.0)
    assert m["final_com_sq_m2"] == pytest.approx(0.1**2 + 0.05**2)
    assert m["final_error_mm"] == pytest.approx(5.0)
    assert m["peak_hand_speed_m_s"] == pytest.approx(1.0)


def test_window_onset_contact():
    t = np.linspace(0, 2, 201)
    power = np.ones((t.size, 2))
    com = np.zeros((t.size, 3)); com[:, 0] = t
    m = movement_metrics(t, power, com, com, np.zeros(3), onset=50, contact=150)
    assert m["movement_time_s"] == pytest.approx(1.0)
    assert m["total_energy_J"] == pytest.approx(2.0)
    assert m["com_ap_mm"] == pytest.approx(1000.0)


def test_paper_final_com_squared_consistent_with_table3():
    # Table 3 min Error high: AP 172.3 mm, ML 73.6 mm → Table 2 prints 0.03509 m²
    t = np.array([0.0, 1.0])
    com = np.array([[0, 0, 0], [0.1723, 0.0736, 0.0]])
    m = movement_metrics(t, np.zeros((2, 1)), com, com, np.zeros(3))
    assert m["final_com_sq_m2"] == pytest.approx(0.03509, rel=1e-3)  # AP, ML printed to 0.1 mm
