"""Chapter 4 motor helpers: known parameters recovered from noise-free data, bad input refused."""
import numpy as np
import pytest

from rgo import motor


def test_friction_recovered_from_noise_free_data():
    W = np.linspace(50, 700, 10)
    K, Bf = 0.0382, 2.1e-5
    fit = motor.viscous_friction(Bf * W / K, W, K)
    assert fit.slope == pytest.approx(Bf, rel=1e-12) and fit.slope_se < 1e-15


def test_line_fit_standard_errors_cover_the_truth_on_noisy_data():
    rng = np.random.default_rng(4)
    x = np.linspace(-10, 10, 200)
    y = 72.0 * x + 1.0 + rng.normal(0, 2.0, x.size)
    f = motor.fit_line(x, y)
    assert abs(f.slope - 72.0) < 3 * f.slope_se and abs(f.intercept - 1.0) < 3 * f.intercept_se


def test_state_space_matches_the_equations():
    A, B, C, D = motor.motor_state_space(1.0, 0.5, 0.1, 0.2, 0.01, 0.001)
    assert np.allclose(A, [[-2.0, -0.2], [20.0, -0.1]]) and B.ravel().tolist() == [2.0, 0.0]
    # DC gain of W/Vt is K / (R Bf + K Ea)
    assert float(motor.motor_ss(1.0, 0.5, 0.1, 0.2, 0.01, 0.001).dcgain()) == pytest.approx(0.2 / (0.001 + 0.02))


@pytest.mark.parametrize("call, message", [
    (lambda: motor.fit_line([1, 2, 3], [1, 2]), "same length"),
    (lambda: motor.fit_line([1, np.nan, 3], [1, 2, 3]), "x holds NaN"),
    (lambda: motor.fit_line([2, 2, 2], [1, 2, 3]), "not be constant"),
    (lambda: motor.fit_line([], []), "non-empty"),
    (lambda: motor.viscous_friction([0.1], [1.0], -1), "torque_constant_Nm_A"),
    (lambda: motor.tacho_speed(1.0, 0), "Kt_V_per_rad_s"),
    (lambda: motor.motor_state_space(1, 0, 1, 1, 1, 0), "L must be"),
    (lambda: motor.motor_state_space(1, 1, 1, 1, 1, -1), "Bf must be"),
    (lambda: motor.reflected_inertia(1e-6, 1e-7, 50, 0), "efficiency"),
])
def test_bad_input_is_named(call, message):
    with pytest.raises(ValueError, match=message):
        call()
