"""The toolkit's contracts with a user who brings a plant of their own (issue 31's "wrong results a user sees").

Every expected value here comes from a computation that shares nothing with the code under test: a loop stepped
sample by sample, a closed form, a textbook formula, or an invariance the right answer must have.
"""
import warnings
from fractions import Fraction

import control
import numpy as np
import pytest

from rgo import design, ident, motor, poly, robust, sim
from rgo.course import explore, grading

A2, B2 = np.array([1, -1.6, 0.64]), np.array([0, -0.5, 1.0])       # no integrator; A(1) / B(1) = 0.08
ROOTS2 = [0.7, 0.6, 0.5, 0.4]


def stepped_loop(A, B, R, S, H, n):
    """The loop R u = H r - S y around A y = B u for a unit step r, one sample at a time (R monic)."""
    y, u = np.zeros(n), np.zeros(n)
    for k in range(n):
        y[k] = (-sum(A[i] * y[k - i] for i in range(1, len(A)) if k - i >= 0)
                + sum(B[i] * u[k - i] for i in range(1, len(B)) if k - i >= 0))
        u[k] = (H - sum(S[i] * y[k - i] for i in range(len(S)) if k - i >= 0)
                - sum(R[i] * u[k - i] for i in range(1, len(R)) if k - i >= 0))
    return y, u


def integral_design(A, B, roots):
    Ai = design.with_integrator(A)
    F, G = design.diophantine(Ai, B, design.poly_from_roots(roots))
    return Ai, F, G


# ---------------------------------------------------------------------------------------- the control effort
def test_the_explorers_control_effort_is_u_itself_not_its_increment():
    plant = explore.Plant(A2, B2, Ts=0.04)
    pic = explore.Picture()
    metrics = pic.show(ROOTS2, -1, plant, seconds=8.0)
    t, u_drawn = pic.lines["u"].get_data()
    R = np.convolve(metrics["F"], [1.0, -1.0])
    y, u = stepped_loop(A2, B2, R, metrics["G"], metrics["H"], len(t))
    assert np.allclose(u_drawn, u, atol=1e-9 * np.abs(u).max())
    assert u[-1] == pytest.approx(0.08, rel=1e-3)                     # settles at A(1) / B(1), not at 0
    assert np.allclose(pic.lines["y"].get_data()[1], y, atol=1e-9)


def test_closed_loop_has_one_convention_for_an_integral_design():
    Ai, F, G = integral_design(A2, B2, ROOTS2)
    H = design.integrator_precompensator(G)
    R = np.convolve(F, [1.0, -1.0])
    thesis = design.closed_loop(Ai, B2, F, G, H, 0.04, integral=True)                     # (Â, F): the default, integral
    general = design.closed_loop(A2, B2, R, G, H, 0.04, integral=False)      # (A, R): the general form
    f = np.linspace(0.01, 12.4, 50)
    for key in ("r->y", "e->y", "r->u", "e->u"):
        assert np.allclose(robust.frequency_response(thesis[key], f), robust.frequency_response(general[key], f)), key
    y, u = stepped_loop(A2, B2, R, G, H, 200)
    t = np.arange(200) * 0.04
    assert np.allclose(np.ravel(control.step_response(thesis["r->u"], T=t).outputs), u, atol=1e-9)
    noise = robust.noise_responses(Ai, B2, F, G, f, 0.04, integral=True)
    assert np.allclose(noise["e->y"], np.abs(robust.frequency_response(general["e->y"], f)))
    assert np.allclose(noise["e->u"], np.abs(robust.frequency_response(general["e->u"], f)))


def test_an_integral_design_needs_a_plant_with_the_integrator():
    with pytest.raises(ValueError, match="with integral=True, A must be a design plant with the controller's integrator"):
        design.closed_loop(A2, B2, [1, 0.5], [1.0, 0.2], 1.0, 0.04, integral=True)


# ---------------------------------------------------------------------------------------- the cached design
def test_the_thesis_design_is_handed_out_as_copies():
    before = [np.array(p, copy=True) for p in robust.controller(6)]
    F, G, P = robust.controller(6)
    G *= 0
    Ai, B, T, C = robust.thesis_design()
    C["np6"][1][:] = 0
    Ai[:] = 0
    C.clear()
    for got, want in zip(robust.controller(6), before):
        assert np.array_equal(got, want)
    assert robust.thesis_design()[0][0] == 1 and np.array_equal(robust.thesis_design()[3]["np6"][1], before[1])
    assert np.array_equal(grading.family()[3]["np6"][1], before[1])


# ---------------------------------------------------------------------------------------- bandwidth
def first_order_bandwidth(b, a, Ts):
    """The -3 dB frequency of b / (1 - a z^-1) relative to its DC gain: |1 - a e^-jw|^2 = 2 (1 - a)^2."""
    return np.arccos((1 + a ** 2 - 2 * (1 - a) ** 2) / (2 * a)) / (2 * np.pi * Ts)


@pytest.mark.parametrize("b", [0.2, 0.1, 5.0])
def test_bandwidth_is_relative_to_the_dc_gain_and_refined(b):
    G = control.tf([b, 0], [1, -0.8], 0.04)
    assert design.bandwidth_Hz(G, 0.04) == pytest.approx(first_order_bandwidth(b, 0.8, 0.04), rel=1e-9)


@pytest.mark.parametrize("G, word", [(control.tf([1, -1], [1, 0], 0.04), "zero"),
                                     (control.tf([1, 0], [1, -1], 0.04), "not finite")])
def test_bandwidth_refuses_a_zero_or_infinite_dc_gain(G, word):
    with pytest.raises(ValueError, match=f"DC gain .* is {word}"):
        design.bandwidth_Hz(G, 0.04)


# ---------------------------------------------------------------------------------------- equality guards
def test_a_zero_at_one_is_seen_through_rounding():
    B = np.array([0, 0.1, 0.2, -0.3])
    assert B.sum() != 0                                                  # 5.6e-17: exact equality would miss it
    with pytest.raises(ValueError, match="B\\(1\\) = .* zero to rounding"):
        design.precompensator(B, [1, -0.5])
    A = np.array([1.0, -0.3, -0.6, -0.1])
    assert A.sum() != 0
    with pytest.raises(ValueError, match="A\\(1\\) = .* zero to rounding"):
        ident.dc_gain(A, [0, 1.0])


# ---------------------------------------------------------------------------------------- coprimality
def pole_zero_plant(gap):
    return design.poly_from_roots([0.9, 0.5]), np.r_[0, design.poly_from_roots([0.9 + gap])]


def test_a_close_pole_and_zero_are_designed_with_a_warning_and_solved_accurately():
    A, B = pole_zero_plant(9e-5)
    T = design.poly_from_roots([0.6, 0.5])
    with pytest.warns(design.NearCommonRootWarning, match="nearly share a root"):
        F, G = design.diophantine(A, B, T)
    assert np.allclose(design.characteristic(A, B, F, G)[: T.size], T, atol=1e-9)
    A, B = pole_zero_plant(2e-4)
    with pytest.warns(design.NearCommonRootWarning, match="condition number is"):
        F, G = design.diophantine(A, B, T)
    assert np.abs(G).max() > 1e3                                        # the gains the warning speaks of


def test_a_well_separated_plant_gets_no_warning_and_an_exact_common_root_is_refused():
    T = design.poly_from_roots([0.6, 0.5])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        design.diophantine(*pole_zero_plant(0.2), T)
    with pytest.raises(ValueError, match="common root at z = 0.5 "):
        design.diophantine([1, -1.5, 0.5], [0, 1, -0.5], [1, -0.5])


def test_controller_family_passes_tol_through():
    A, B = pole_zero_plant(1e-2)                                        # condition number 1.4e3
    T = design.poly_from_roots([0.6, 0.5])
    assert set(design.controller_family(A, B, T, max_np=1)) == {"min", "np0", "np1"}
    with pytest.raises(ValueError, match="common root"):
        design.controller_family(A, B, T, max_np=1, tol=1e-3)


# ---------------------------------------------------------------------------------------- sampling time
def test_the_realtime_loop_counts_time_in_its_own_sampling_time():
    run = sim.realtime_loop(sim.ARXPlant([1, -0.5], [0, 0.5]), [1], [0.5], np.ones(5), Ts=0.01)
    assert run.t == pytest.approx([0, 0.01, 0.02, 0.03, 0.04])


# ---------------------------------------------------------------------------------------- covariances
def exact_inverse_gram(Phi):
    """(Phi^T Phi)^-1 in exact rational arithmetic (every float is a fraction): Gauss-Jordan on fractions.Fraction."""
    d = Phi.shape[1]
    cols = [[Fraction(float(v)) for v in col] for col in Phi.T]
    M = [[sum((a * b for a, b in zip(cols[i], cols[j])), Fraction(0)) for j in range(d)]
         + [Fraction(int(i == j)) for j in range(d)] for i in range(d)]
    for c in range(d):
        p = next(r for r in range(c, d) if M[r][c] != 0)
        M[c], M[p] = M[p], M[c]
        M[c] = [v / M[c][c] for v in M[c]]
        for r in range(d):
            if r != c and M[r][c] != 0:
                M[r] = [a - M[r][c] * b for a, b in zip(M[r], M[c])]
    return np.array([[float(v) for v in row[d:]] for row in M])


def test_arx_standard_errors_are_right_for_an_ill_conditioned_regressor():
    """An input that barely moves (1 + 3e-9 PRBS) makes u(t-1) and u(t-2) all but collinear, cond(Phi) ~ 1e9: the
    normal equations' inverse then gives standard errors 2.5 times too small; the exact inverse is the reference."""
    rng = np.random.default_rng(4)
    u = 1 + 3e-9 * ident.prbs(1000, seed=2)
    y = ident.simulate([1, -0.5], [0, 1.0, 0.5], u) + rng.normal(0, 0.01, u.size)
    m = ident.arx(u, y, 1, 2, 1, 0.04)
    Phi, Y = ident.regressors(u, y, 1, 2, 1)
    assert np.linalg.cond(Phi) > 1e9
    resid = Y - Phi @ m.theta
    want = np.sqrt(np.diag(resid @ resid / (Y.size - 3) * exact_inverse_gram(Phi)))
    assert m.se == pytest.approx(want, rel=1e-4)


def test_line_fit_standard_errors_are_the_textbook_ones_far_from_the_origin():
    rng = np.random.default_rng(1)
    x = 1e6 + np.linspace(0, 1, 30)                                     # cond(X) ~ 1e8
    y = 2 * x + rng.normal(0, 0.1, x.size)
    fit = motor.fit_line(x, y)
    resid = y - fit.slope * x - fit.intercept
    s = np.sqrt(resid @ resid / (x.size - 2))
    sxx = np.sum((x - x.mean()) ** 2)
    assert fit.slope_se == pytest.approx(s / np.sqrt(sxx), rel=1e-6)
    assert fit.intercept_se == pytest.approx(s * np.sqrt(1 / x.size + x.mean() ** 2 / sxx), rel=1e-6)


# ---------------------------------------------------------------------------------------- small contracts
def test_monte_carlo_takes_what_margin_summary_takes():
    Ai, F, G = integral_design([1, -0.7], [0, 1.0, 0.5], [0.5, 0.3])
    pairs = robust.monte_carlo([-0.7, 1.0, 0.5], np.zeros((3, 3)), {"c": (F, G)}, n=20, na=1, nk=1, integral=True)
    assert pairs.stable_fraction.iloc[0] == 1.0
    assert robust.margin_summary(Ai, [0, 1.0, 0.5], {"c": (F, G)}, 0.04)["closed loop [-]"].iloc[0] == "stable"


def test_typo_candidates_names_its_coefficients_as_asked():
    A5, B5 = np.array([1, -1.0412, 0.1343, -0.1374, 0.0386]), np.array([0, 0, 0.1209, 0.0649, 0.0400, 0.0282])
    names = ["a1", "a2", "a3", "a4"] + [f"b{i}" for i in range(6)]
    cand = ident.typo_candidates(A5, B5, [0.9793, 0.3943, 0.3943, 0.2535], 11.97, names=names, top=1)
    assert cand.loc[1, "coefficient"] == "a1"
    with pytest.raises(ValueError, match="names must be 10 strings"):
        ident.typo_candidates(A5, B5, [0.9793], 11.97, names=["a1"])


def test_one_to_tf_in_one_order_and_one_meaning_per_name():
    g = poly.to_tf([0, 2.0], [1, -0.5], 0.04)                           # num, den: python-control's order
    assert g.poles() == pytest.approx([0.5]) and float(g.dcgain()) == pytest.approx(4.0)
    assert not hasattr(ident, "to_tf"), "ident.to_tf(A, B) took the plant's polynomials in the other order"
    assert not hasattr(design, "closed_loop_roots"), "design.closed_loop_roots was a computation beside data's constant"
    u = ident.prbs(200, seed=1)
    assert ident.arx(u, ident.simulate([1, -0.5], [0, 2.0], u), 1, 1, 1, 0.04).tf().poles() == pytest.approx([0.5])


# ---------------------------------------------------------------------- a plant of one's own from python-control
def test_a_continuous_python_control_plant_is_sampled_as_scipy_samples_it():
    """The lecturer's DC motor G(s) = 12/(s(0.25 s + 1)) at Ts = 0.04 s: A and B equal scipy's zero-order-hold
    discretisation (cont2discrete, not python-control's) read in z^-1, and the pair is a plant the designs take."""
    from scipy.signal import cont2discrete
    G = control.tf([12.0], [0.25, 1.0, 0.0])
    A, B, Ts = poly.from_tf(G, Ts=0.04)
    numd, dend, _ = cont2discrete(([12.0], [0.25, 1.0, 0.0]), 0.04, method="zoh")
    numd = np.trim_zeros(np.ravel(numd), "f") / dend[0]
    assert Ts == 0.04 and np.allclose(A, dend / dend[0], rtol=0, atol=1e-12)
    assert B[0] == 0 and np.allclose(B, np.r_[np.zeros(len(dend) - len(numd)), numd], rtol=1e-9, atol=1e-14)
    assert np.isclose(A.sum(), 0, atol=1e-12), "the integrator: a pole at z = 1"
    F, Gc = design.diophantine(A, B, design.poly_from_roots([0.8, 0.7, 0.6]))
    assert np.allclose(design.characteristic(A, B, F, Gc)[:4], design.poly_from_roots([0.8, 0.7, 0.6]), atol=1e-12)


def test_a_discrete_python_control_plant_keeps_its_response_and_its_delay():
    """An open-loop unstable discrete plant with two samples of delay: the same frequency response as the object
    handed in, at frequencies of the test's choosing, and B's delay as two leading zeros."""
    G = control.tf([0.3, -0.2], [1.0, -1.5, 0.2, 0.0], 0.05)          # (0.3 z - 0.2)/(z^3 - 1.5 z^2 + 0.2 z)
    A, B, Ts = poly.from_tf(G)
    assert Ts == 0.05 and A.tolist() == [1.0, -1.5, 0.2, 0.0] and B.tolist() == [0.0, 0.0, 0.3, -0.2]
    z = np.exp(1j * 2 * np.pi * np.array([0.1, 1.0, 3.7]) * Ts)
    mine = np.polyval(B[::-1], 1 / z) / np.polyval(A[::-1], 1 / z)   # B(z^-1)/A(z^-1) summed by hand
    assert np.allclose(mine, G(z), rtol=1e-12)
    assert poly.from_tf(control.tf([0.3, -0.2], [1.0, -1.5, 0.2, 0.0], True), Ts=0.05)[2] == 0.05
    with pytest.raises(ValueError, match="differs from sys's own sampling time"):
        poly.from_tf(G, Ts=0.1)
    with pytest.raises(ValueError, match="Ts must be given for a continuous sys"):
        poly.from_tf(control.tf([1.0], [1.0, 1.0]))
    with pytest.raises(ValueError, match="unspecified sampling time"):
        poly.from_tf(control.tf([1.0], [1.0, -0.5], True))


def test_a_python_control_plant_is_read_exactly_at_its_edges():
    """The denominator's leading coefficient divided out, a biproper plant read (B[0] != 0: the designs then refuse
    it), a zero or constant numerator, and each refusal's exact words."""
    A, B, _ = poly.from_tf(control.tf([1.0], [2.0, -1.0], 0.1))                     # 1/(2z - 1)
    assert A.tolist() == [1.0, -0.5] and B.tolist() == [0.0, 0.5]
    A, B, _ = poly.from_tf(control.tf([1.0, 0.5], [1.0, -0.5], 0.1))                 # biproper: no delay
    assert A.tolist() == [1.0, -0.5] and B.tolist() == [1.0, 0.5]
    A, B, _ = poly.from_tf(control.tf([0.0], [1.0, -0.5], 0.1))                    # python-control keeps 0/1
    assert A.tolist() == [1.0] and B.tolist() == [0.0]
    assert poly.from_tf(control.tf([3.0], [1.0, -0.5, 0.1], 0.1))[1].tolist() == [0.0, 0.0, 3.0]
    assert poly.from_tf(control.tf([1.0, 0.0], [1.0, -0.5, 0.1], 0.1))[1].tolist() == [0.0, 1.0, 0.0]   # z/(z^2 ...)
    with pytest.raises(ValueError, match=r"^sys must be proper: its numerator has degree 2, its denominator 1$"):
        poly.from_tf(control.tf([1.0, 2.0, 3.0], [1.0, 1.0]))
    with pytest.raises(ValueError, match=r"^Ts must be given: sys is discrete with an unspecified sampling time "
                                         r"\(dt=True\)$"):
        poly.from_tf(control.tf([1.0], [1.0, -0.5], True))
    with pytest.raises(ValueError, match=r"^Ts must be "):
        poly.from_tf(control.tf([1.0], [1.0, -0.5], 0.1), Ts=0)
    with pytest.raises(TypeError, match=r"got float$"):
        poly.from_tf(1.0)
    with pytest.raises(ValueError, match="differs"):                                # the same Ts to 1e-12, not 1e-9
        poly.from_tf(control.tf([1.0], [1.0, -0.5], 0.1), Ts=0.1 * (1 + 1e-10))
