"""Robustness helpers: stacked roots against numpy.roots, Schur-Cohn, Monte Carlo, refusals (margins: test_margins)."""
import numpy as np
import pytest
from conftest import examples
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from rgo import design, robust


def test_stacked_roots_match_numpy_roots():
    rng = np.random.default_rng(0)
    F, G = design.diophantine(design.with_integrator([1, -0.7]), [0, 1.0, 0.5], [1, -0.5, 0.06])
    A = np.column_stack([np.ones(5), rng.uniform(-0.9, 0.9, 5)])
    B = np.column_stack([np.zeros(5), rng.uniform(0.5, 1.5, (5, 2))])
    got = robust.stacked_max_roots(A, B, F, G)
    want = [robust.max_root_magnitude(a, b, F, G) for a, b in zip(A, B)]
    assert np.allclose(got, want)


@st.composite
def polynomials(draw):
    """c_0 + c_1 z^-1 + ... + c_k z^-k, k 1-8: from random roots (inside and outside the unit circle, complex ones
    with their conjugates) scaled by a random c_0, or from random coefficients."""
    if draw(st.booleans()):
        k = draw(st.integers(1, 8))
        return np.r_[draw(st.floats(0.1, 10.0)) * draw(st.sampled_from([-1, 1])),
                     draw(st.lists(st.floats(-2.0, 2.0), min_size=k, max_size=k))]
    roots = []
    for _ in range(draw(st.integers(1, 4))):
        r, angle = draw(st.floats(0.0, 1.4)), draw(st.floats(0.0, np.pi))
        roots += [r * np.exp(1j * angle), r * np.exp(-1j * angle)] if draw(st.booleans()) else [r * np.cos(angle)]
    return draw(st.floats(0.1, 10.0)) * design.poly_from_roots(roots)


@settings(max_examples=examples(300))
@given(polynomials())
def test_schur_cohn_agrees_with_numpy_roots(c):
    c = c[: np.flatnonzero(c)[-1] + 1]          # a zero last coefficient is a root at z = 0: drop it
    largest = np.abs(np.roots(c)).max() if c.size > 1 else 0.0
    assume(abs(largest - 1) > 1e-6)             # on the circle either answer is within rounding
    assert robust.schur_cohn_stable(c)[0] == (largest < 1), f"{c}: largest |root| {largest}"


def test_monte_carlo_fraction_is_one_without_uncertainty():
    F, G = design.diophantine(design.with_integrator([1, -0.7]), [0, 1.0, 0.5], [1, -0.5, 0.06])
    df = robust.monte_carlo([-0.7, 1.0, 0.5], np.zeros((3, 3)), {"c": (F, G, None)}, n=50, na=1, nk=1, integral=True)
    assert df.stable_fraction.iloc[0] == 1.0


@pytest.mark.parametrize("call, message", [
    (lambda: robust.monte_carlo([1, 2], np.eye(3), {}, n=10, na=1, nk=1), "cov must be 2 x 2"),
    (lambda: robust.stacked_max_roots(np.ones((2, 2)), np.ones((3, 2)), [1], [1]), "same number of rows"),
    (lambda: robust.loop([2, 1], [0, 1], [1], [1], 0.04), "Ai must be monic"),
])
def test_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def _roots_stable(A, B, F, G):
    """The closed loop (A (1 - z^-1)) F + B G stable, by numpy.roots of a characteristic polynomial built here."""
    c = np.polyadd(np.convolve(np.convolve(A, [1.0, -1.0]), F)[::-1], np.convolve(B, G)[::-1])[::-1]
    c = np.trim_zeros(c, "b")
    return bool(np.all(np.abs(np.roots(c)) < 1))


def test_stacked_stability_and_monte_carlo_agree_with_numpy_roots_plant_by_plant():
    """Plants spread so wide that about half of them are lost: the verdict on each must be numpy.roots', and the
    Monte Carlo fraction the fraction of those verdicts over the same draws."""
    F, G = design.diophantine(design.with_integrator([1, -0.7]), [0, 1.0, 0.5], [1, -0.5, 0.06])
    theta, cov = np.array([-0.7, 1.0, 0.5]), np.diag([0.5, 1.0, 1.0]) ** 2
    draws = np.random.default_rng(3).multivariate_normal(theta, cov, size=400, method="eigh")
    A = np.column_stack([np.ones(400), draws[:, :1]])
    B = np.column_stack([np.zeros(400), draws[:, 1:]])
    want = np.array([_roots_stable(a, b, F, G) for a, b in zip(A, B)])
    assert 0.2 < want.mean() < 0.8
    assert np.array_equal(robust.stacked_stable(A, B, F, G), want)
    df = robust.monte_carlo(theta, cov, {"c": (F, G, None)}, n=400, seed=3, na=1, nk=1, integral=True)
    assert df.stable_fraction.iloc[0] == pytest.approx(want.mean())
