"""ARX identification: exact on noise-free data, honest standard errors on noisy data, clear refusals."""
import numpy as np
import pytest
from conftest import compare_by_state_space, examples
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy import signal

from rgo import design, ident, poly

A1 = np.array([1, -1.7167, 0.7520, 0.3061, -0.3341])      # Table 5.3, model 1
B1 = np.array([0, 0, 0.0743, 0.0285, 0.0291, 0.0432])


def test_prbs_is_binary_zero_mean_and_clocked():
    u = ident.prbs(1270, amplitude=3.0, clock=10, seed=2, register=7)
    assert set(np.unique(u)) == {-3.0, 3.0}
    assert abs(u.mean()) < 3.0 * 2 / 127 + 1e-12          # one bit of imbalance per m-sequence period
    assert np.all(u.reshape(-1, 10) == u.reshape(-1, 10)[:, :1])
    assert not np.array_equal(ident.prbs(100, seed=1), ident.prbs(100, seed=2))
    assert np.array_equal(ident.prbs(100, seed=1), ident.prbs(100, seed=1))


def test_noise_free_arx_gives_coefficients_back():
    u = ident.prbs(600, clock=2, seed=5)
    m = ident.arx(u, ident.simulate(A1, B1, u), 4, 4, 2, 0.04)
    assert np.allclose(m.A, A1, atol=1e-9) and np.allclose(m.B, B1, atol=1e-9)
    assert len(m.B) == m.nk + m.nb and m.B[:2].tolist() == [0, 0] and m.A[0] == 1
    assert m.loss < 1e-20


STABLE_ROOT = st.floats(-0.9, 0.9).filter(lambda r: abs(r) > 0.05)


@st.composite
def stable_systems(draw):
    """A random stable A (na 1-4 real roots, |z| < 0.9), a B of nb 1-4 coefficients behind a delay of 1-3 samples,
    and the seed of a white input of 300 samples (persistently exciting of every order here)."""
    ra = draw(st.lists(STABLE_ROOT, min_size=1, max_size=4))
    rb = draw(st.lists(st.floats(-1.5, 1.5).filter(lambda r: abs(r) > 0.05), min_size=0, max_size=3))
    nk = draw(st.integers(1, 3))
    gain = draw(st.floats(0.2, 3.0)) * draw(st.sampled_from([-1, 1]))
    A = design.poly_from_roots(ra)
    B = np.r_[np.zeros(nk), gain * design.poly_from_roots(rb)]
    gap = min((abs(a - b) for a in ra for b in rb), default=1.0)
    return A, B, nk, gap, draw(st.integers(0, 2**31 - 1))


@settings(max_examples=examples(200))
@given(stable_systems())
def test_arx_recovers_random_stable_systems_exactly_from_noise_free_data(system):
    A, B, nk, gap, seed = system
    assume(gap >= 0.1)              # a near-common root of A and B makes the structure all but unidentifiable
    u = np.random.default_rng(seed).normal(size=300)
    na, nb = A.size - 1, B.size - nk
    m = ident.arx(u, ident.simulate(A, B, u), na, nb, nk, 0.04)
    assert np.allclose(m.A, A, atol=1e-7) and np.allclose(m.B, B, atol=1e-7 * max(1.0, np.abs(B).max()))
    assert m.B[:nk].tolist() == [0.0] * nk and m.loss < 1e-12


def _noisy_fits(seeds, n=1000):
    """ARX(4, 4, 2) fits of model 1 driven by one PRBS, each with its own white equation error (the ARX model is then
    the true structure): (estimates, standard errors, models, validation losses on fresh data of the same input)."""
    u = ident.prbs(n, amplitude=4.0, clock=3, seed=7)
    theta_true = np.r_[A1[1:], B1[2:]]
    est, se, models, val = [], [], [], []
    for seed in seeds:
        rng = np.random.default_rng(seed)
        y = ident.simulate(A1, B1, u) + ident.simulate(A1, [1.0], rng.normal(0, 0.05, n))
        m = ident.arx(u, y, 4, 4, 2, 0.04)
        est.append(m.theta - theta_true)
        se.append(m.se)
        models.append(m)
        y_new = ident.simulate(A1, B1, u) + ident.simulate(A1, [1.0], rng.normal(0, 0.05, n))
        Phi, Y = ident.regressors(u, y_new, 4, 4, 2)
        val.append(np.mean((Y - Phi @ m.theta) ** 2))                     # one-step prediction error, fresh data
    return np.array(est), np.array(se), models, np.array(val)


def test_arx_standard_errors_are_honest_both_ways_over_200_seeds():
    """The spread of the estimates over 200 noise seeds against the standard errors each fit reports: their ratio
    within [0.85, 1.15] for every parameter (a covariance ten times too large or too small fails either side)."""
    est, se, _, _ = _noisy_fits(range(200))
    ratio = est.std(axis=0, ddof=1) / se.mean(axis=0)
    assert np.all((ratio > 0.85) & (ratio < 1.15)), ratio
    assert np.all(np.abs(est.mean(axis=0)) < 4 * se.mean(axis=0) / np.sqrt(200))      # unbiased, to its error


def test_fpe_predicts_the_error_on_fresh_data_and_aic_is_akaikes():
    """FPE is the loss expected on new data (Akaike): averaged over 200 seeds it matches the one-step prediction error
    of each model on a fresh noise realisation, to 3 % (the loss itself is 1 - 2d/N, 1.6 %, lower; N = 200 makes the
    difference 8 %). AIC is N log V + 2 d, that is -2 log L + 2 d less N (1 + log 2 pi) for Gaussian residuals,
    the log-likelihood from scipy's normal density."""
    from scipy import stats
    _, _, models, val = _noisy_fits(range(200), n=200)
    fpe, loss = np.array([m.fpe for m in models]), np.array([m.loss for m in models])
    assert fpe.mean() / val.mean() == pytest.approx(1.0, abs=0.03)
    assert loss.mean() / val.mean() < 0.95                              # the loss alone is optimistic
    m = models[0]
    loglik = stats.norm.logpdf(m.residuals, scale=np.sqrt(m.loss)).sum()
    assert m.aic == pytest.approx(-2 * loglik + 2 * m.n_params - m.n * (1 + np.log(2 * np.pi)), rel=1e-10)


def test_dc_gain_poles_and_frequency_response_through_control():
    g = poly.to_tf(B1, A1, 0.04)
    assert float(g.dcgain()) == pytest.approx(ident.dc_gain(A1, B1))
    assert np.max(np.abs(g.poles())) == pytest.approx(0.9886, abs=1e-4)
    assert g.dt == 0.04


def test_compare_fit_and_residual_test():
    rng = np.random.default_rng(3)
    u = ident.prbs(2000, clock=3, seed=1)
    y = ident.simulate([1, -0.8], [0, 0.5], u) + ident.simulate([1, -0.8], [1.0], rng.normal(0, 0.05, u.size))
    m = ident.arx(u, y, 1, 1, 1, 0.04)
    assert ident.fit_percent(y, m.simulate(u)) > 80
    r = ident.residual_test(m, u, y, level=0.95)
    assert r.band == pytest.approx(1.959964 / np.sqrt(r.lags.size and m.n), rel=1e-3)
    assert r.autocorr[0] == pytest.approx(1.0)
    assert np.mean(np.abs(r.autocorr[1:]) <= r.band) > 0.85
    assert ident.residual_test(m, u, y, level=0.99).band > r.band
    # a model of the wrong order leaves coloured residuals
    wrong = ident.arx(u, ident.simulate([1, -1.5, 0.7], [0, 1.0], u) + rng.normal(0, 0.05, u.size), 1, 1, 1, 0.04)
    assert not ident.residual_test(wrong, u, ident.simulate([1, -1.5, 0.7], [0, 1.0], u), level=0.95).autocorr_ok


def test_order_scan_finds_the_generating_structure():
    rng = np.random.default_rng(8)
    u = ident.prbs(2000, amplitude=3.0, clock=3, seed=4)
    y = ident.simulate(A1, B1, u) + ident.simulate(A1, [1.0], rng.normal(0, 0.01, u.size))
    scan = ident.order_scan(u[:1000], y[:1000], u[1000:], y[1000:], range(1, 7), range(1, 7), range(1, 4), 0.04)
    assert len(scan) == 108
    na, nb, nk = ident.select_structure(scan, tolerance=0.02)
    assert (na, nk) == (4, 2) and nb >= 3


def test_rounding_study_and_typo_search():
    rs = ident.rounding_study(A1, B1, n=2000)
    assert rs.max_pole.between(0.988, 0.990).all()
    A5 = np.array([1, -1.0412, 0.1343, -0.1374, 0.0386])        # Table 5.3 model 5 as printed
    B5 = np.array([0, 0, 0.1209, 0.0649, 0.0400, 0.0282])
    cand = ident.typo_candidates(A5, B5, [0.9793, 0.3943, 0.3943, 0.2535], 11.97, top=1)
    assert cand.loc[1, "coefficient"] == "A[1]" and cand.loc[1, "edited"] == pytest.approx(-1.0143, abs=2e-4)


@pytest.mark.parametrize("A, B", [([1, -1.6, 0.9], [0, 0.5, 0.2]), ([1, -0.7], [0, 0, 0.3, 0.1, 0.05]),
                                  ([1, -1.9, 0.995], [0, 0.02]), ([1, -0.8], [0, 0.4])])
def test_compare_estimates_the_initial_state_as_a_state_space_fit_does(A, B):
    """ident.compare's initial state (free responses from lfilter's initial conditions) gives the output and the fit
    a state-space least squares gives (python-control), to 1e-9: for a model started away from rest, with noise,
    where nb exceeds na, and for a lightly damped one; from rest ("zero") it is lfilter's output."""
    rng = np.random.default_rng(3)
    u = rng.standard_normal(300)
    y = ident.simulate(A, B, np.r_[rng.standard_normal(50), u])[50:] + 0.05 * rng.standard_normal(300)
    yhat, fit = ident.compare(A, B, u, y)
    ref, ref_fit = compare_by_state_space(np.array(A, float), np.array(B, float), u, y)
    assert np.allclose(yhat, ref, rtol=1e-9, atol=1e-9) and fit == pytest.approx(ref_fit, rel=1e-9)
    zero, zero_fit = ident.compare(A, B, u, y, initial="zero")
    assert np.allclose(zero, signal.lfilter(B, A, u), rtol=1e-12, atol=1e-12)
    assert zero_fit < fit < 100


@pytest.mark.parametrize("call, message", [
    (lambda u: ident.arx(u, u[:-1], 1, 1, 1, 0.04), "same length"),
    (lambda u: ident.arx(np.r_[u[:-1], np.nan], u, 1, 1, 1, 0.04), "u holds NaN or inf at sample 99"),
    (lambda u: ident.arx(u, np.r_[u[:-1], np.inf], 1, 1, 1, 0.04), "y holds NaN or inf"),
    (lambda u: ident.arx(u[:5], u[:5], 2, 2, 1, 0.04), "too few samples"),
    (lambda u: ident.arx(u, u, -1, 1, 1, 0.04), "na must be >= 0"),
    (lambda u: ident.arx(u, u, 1, 0, 1, 0.04), "nb must be >= 1"),
    (lambda u: ident.arx(u, u, 1, 1, 0, 0.04), "nk must be >= 1"),
    (lambda u: ident.arx(u, u, 1.5, 1, 1, 0.04), "na must be an integer"),
    (lambda u: ident.arx(np.ones(100), u, 1, 1, 1, 0.04), "u is constant"),
    (lambda u: ident.arx(u, u, 1, 1, 1, Ts=0), "Ts must be"),
    (lambda u: ident.prbs(10, amplitude=-1), "amplitude"),
    (lambda u: ident.residual_test(ident.arx(u, ident.simulate([1, -0.5], [0, 1], u), 1, 1, 1, 0.04), u, u, level=95), "level"),
    (lambda u: ident.fit_percent(u, u[:-1]), "same length"),
    (lambda u: ident.compare([1, -0.5], [0, 1], u, u[:-1]), "same length"),
    (lambda u: ident.compare([1, -0.5], [0, 1], u, u, initial="rest"), "initial must be 'estimate'"),
    (lambda u: ident.dc_gain([1, -1], [0, 1]), "pole at z = 1"),
])
def test_bad_input_is_refused_clearly(call, message):
    u = ident.prbs(100, seed=9) + np.linspace(0, 1, 100)
    with pytest.raises((ValueError, TypeError), match=message):
        call(u)


def test_sampling_study_separates_10ms_from_40ms():
    from rgo import data, sampling
    A, B = data.orthosis_model(1)
    df = sampling.repeat_study(A, B, repeats=1, na_range=range(3, 6), nb_range=range(3, 6), nk_range=range(1, 6))
    fit = df.set_index("Ts [s]")["fit on other half [%]"]
    assert fit[0.04] > 90 and fit[0.01] < fit[0.04] - 20
