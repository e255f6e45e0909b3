"""Chapter 4b/4c helpers: the driver model, the gain fit, the pendulum and its fits."""
import numpy as np
import pytest

from rgo import driver, pendulum
from rgo.workbook import synthetic


@pytest.fixture(scope="module")
def p():
    return driver.MotorParameters.thesis()


def test_closed_loop_dc_gain_is_one_over_H3(p):
    sys = driver.closed_loop(12, 20000, p)
    assert float(sys.dcgain()[2, 0]) == pytest.approx(1 / p.H3, rel=1e-9)
    assert float(sys.dcgain()[3, 0]) == pytest.approx(p.Kt / p.H3, rel=1e-9)   # filtered tacho


def test_gain_fit_recovers_noise_free_gains_exactly(p):
    t = np.arange(0, 0.3, 0.5e-3)
    vref = synthetic.square_wave(t, 2.0, 5.0)
    y = driver.simulate(11.0, 17000.0, p, t, vref)[3]
    f = driver.fit_gains(t, vref, y, p)
    assert f.Kp == pytest.approx(11.0, rel=1e-6) and f.Ki == pytest.approx(17000.0, rel=1e-6)


def test_gain_fit_interval_covers_truth_on_noisy_data(p):
    rng = np.random.default_rng(7)
    t = np.arange(0, 0.3, 0.5e-3)
    vref = synthetic.square_wave(t, 2.0, 5.0)
    y = driver.simulate(12.0, 20000.0, p, t, vref)[3] + rng.normal(0, 0.02, t.size)
    f = driver.fit_gains(t, vref, y, p)
    for name, truth in (("Kp", 12.0), ("Ki", 20000.0)):
        lo, hi = f.interval(name)
        assert lo <= truth <= hi


def test_zoh_discretisation_matches_expm(p):
    from scipy.linalg import expm
    A, B = driver.closed_loop_matrices(12, 20000, p, with_filter=False)
    Ad, Bd = driver.discretise(A, B, 0.04)
    assert np.allclose(Ad, expm(A * 0.04))
    # for a slow system the truncated series converges to the same thing
    As, Bs = driver.series_discretise([[-1.0]], [[1.0]], 0.01, terms=8)
    Ae, Be = driver.discretise([[-1.0]], [[1.0]], 0.01)
    assert np.allclose(As, Ae) and np.allclose(Bs, Be)


@pytest.mark.parametrize("call, message", [
    (lambda p: driver.closed_loop(-1, 20000, p), "Kp must be"),
    (lambda p: driver.simulate(12, 20000, p, [0, 1e-3, 2e-3], [1, 1]), "same length"),
    (lambda p: driver.simulate(12, 20000, p, [0, 0, 0], [1, 1, 1]), "positive sampling time"),
    (lambda p: driver.simulate(12, 20000, p, [0, 1e-3, 2e-3], [1, np.nan, 1]), "NaN"),
    (lambda p: driver.fit_gains([0, 1e-3, 2e-3], [1, 1, 1], [1, np.nan, 1], p), "NaN"),
    (lambda p: driver.discretise([[-1.0]], [[1.0]], 0), "Ts must be"),
])
def test_driver_bad_input(p, call, message):
    with pytest.raises(ValueError, match=message):
        call(p)


def test_swing_fit_recovers_noise_free_linear_parameters():
    t = np.arange(0, 5, 0.01)
    y = pendulum.swing(t, 0.3, 14.5, 0.7, linear=True) + 0.01
    f = pendulum.fit_swing(t, y)
    assert f["k"] == pytest.approx(14.5, rel=1e-6) and f["c"] == pytest.approx(0.7, rel=1e-5)
    assert f["offset"] == pytest.approx(0.01, abs=1e-7)


def test_linear_swing_closed_form_matches_integration():
    t = np.linspace(0, 3, 301)
    closed = pendulum.swing(t, 0.2, 12.0, 0.5, linear=True)
    numeric = pendulum.swing(t, 0.2, 12.0, 0.5, 1e-12, linear=True)
    assert np.allclose(closed, numeric, atol=1e-5)


def test_leg_model_definitions():
    leg = pendulum.Leg(m=2.0, a1=0.5, J1=0.1, C1=0.2)
    am, bm = leg.state_space()
    assert leg.M == pytest.approx(0.6) and leg.P == pytest.approx(2 * 9.81 * 0.5)
    assert am[1, 0] == pytest.approx(-leg.P / 0.6) and am[1, 1] == pytest.approx(-0.2 / 0.6) and bm[1, 0] == pytest.approx(1 / 0.6)


@pytest.mark.parametrize("call, message", [
    (lambda: pendulum.Leg(m=-1, a1=0.5, J1=0.1, C1=0.2), "m must be"),
    (lambda: pendulum.swing([0, 1, 0.5], 0.1, 14, 0.7), "increasing"),
    (lambda: pendulum.swing([0, 1], 0.1, 0, 0.7), "k must be"),
    (lambda: pendulum.fit_swing([0, 1, 2], [0.1, 0.2]), "same length"),
    (lambda: pendulum.fit_swing([0, 1, 2], [0.1, np.nan, 0.2]), "NaN"),
])
def test_pendulum_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_make_data_is_byte_reproducible(tmp_path):
    from rgo import data
    written = synthetic.generate(tmp_path)
    assert written, "no synthetic generators registered"
    for f in written:
        committed = data.root() / "synthetic" / f.name
        assert committed.is_file(), f"{f.name} is generated but not committed (run make data)"
        assert f.read_bytes() == committed.read_bytes(), f"{f.name} differs from the committed file: run make data"
        assert f.read_text().startswith("# SYNTHETIC"), f"{f.name} is not headed as synthetic"


def test_batched_swings_are_the_same_model_as_swing():
    # the fit's Jacobian integrates the friction model over arrays (pendulum._swings); swing keeps a scalar copy
    t = np.arange(0, 8, 0.01)
    rows = [[0.35, 14.5, 0.7, 0.06], [0.2, 12.0, 0.5, 0.0]]
    batched = pendulum._swings(t, rows, False)
    for row, b in zip(rows, batched):
        single = pendulum._swings(t, [row], False)[0]
        assert np.array_equal(single, pendulum.swing(t, *row, max_step=np.inf))
        assert np.abs(b - single).max() < 1e-6
