"""Chapter 3 formulas, against hand-worked values and their own inverses."""
import math

import numpy as np
import pytest

from rgo import mechanics as m


def test_axial_force_inverts_eq_3_1():
    F = m.screw_axial_force(0.23, 2, 0.795)
    # eq 3.1 as the thesis writes it: Tm = F S / (2000 pi rho_P)
    assert F * 2 / (2000 * math.pi * 0.795) == pytest.approx(0.23)


def test_buckling_scales_with_diameter_to_the_fourth():
    assert m.buckling_load(34000, 16.6, 150) / m.buckling_load(34000, 8.3, 150) == pytest.approx(16)


def test_hip_torque_is_linear_in_radius_and_fit_recovers_force():
    R = np.array([50, 60, 70, 80, 100.0])
    T = m.hip_torque(600.0, R)
    assert T.tolist() == pytest.approx([30, 36, 42, 48, 60])
    assert m.fit_force_from_torques(R, T) == pytest.approx(600.0)


def test_stroke_time_and_arc():
    # worked by hand: 43 mm at 2 mm a turn is 21.5 turns; 4450 rpm is 74.1667 turns a second
    assert m.stroke_time(43, 2, 4450) == pytest.approx(0.289888, abs=1e-6)
    assert m.nut_stroke(70, 180) == pytest.approx(70 * math.pi)


def test_sizing_rules():
    # §4.2.6 prints Vs = 29.5 V from these inputs (one decimal: half a unit of it)
    assert m.supply_voltage(18, 4500, 4500, 8.2, 230, 4) == pytest.approx(29.5, abs=0.05)
    assert m.supply_voltage(18, 4500, 4500, 8.2, 0.001, 4) == pytest.approx(22.0, abs=1e-4)   # no load: Un + drop
    assert m.rc_cutoff_Hz(1.0, 1 / (2 * math.pi)) == pytest.approx(1.0)
    assert m.pot_gain(2 * math.pi, 360) == pytest.approx(1.0)
    t, tc, f = m.gait_frequency_Hz(1.0, 2.0)
    assert (t, tc, f) == pytest.approx((0.5, 1.0, 1.0))


@pytest.mark.parametrize("call, name", [
    (lambda: m.mechanical_ratio(4450, 0), "hip_speed_rpm"),
    (lambda: m.screw_axial_force(-0.23, 2, 0.8), "torque_Nm"),
    (lambda: m.buckling_load(34000, float("nan"), 150), "root_diameter_mm"),
    (lambda: m.hip_torque(574.5, [50, -1]), "lever_radius_mm"),
    (lambda: m.stroke_time(43, 0, 4450), "lead_mm"),
    (lambda: m.rc_cutoff_Hz(56e3, float("inf")), "C_F"),
    (lambda: m.fit_force_from_torques([50, 60], [31.2]), "same length"),
])
def test_bad_input_names_the_argument(call, name):
    with pytest.raises((ValueError, TypeError), match=name):
        call()


def test_non_number_refused():
    with pytest.raises(TypeError, match="motor_speed_rpm must be a real number"):
        m.mechanical_ratio("fast", 16)
