"""The details of the methods a mutation run found unchecked (``make mutation``): boundaries (a value on a band's
edge, a grid's first point), defaults, keys and labels, every element of a result rather than one, and the messages
a refusal gives. Every expected value is computed here independently of the code under test: by hand, from a
closed form, or with numpy built differently (convolution matrices, polyval, brute force).
"""
import json
import re
import sys
import tempfile
import warnings
from pathlib import Path

import control
import numpy as np
import pytest

from rgo import design, poly

#: under make mutation, mutmut's trampoline stands between a caller and each mutated function: one more frame, so
#: where a warning's stacklevel points cannot be checked there (the check runs in make check and make test)
UNDER_MUTMUT = "mutmut" in sys.modules


def _zinv(p, w):
    """p(e^{-jw}) by numpy's polyval (p ascending in z^-1)."""
    z1 = np.exp(-1j * np.asarray(w, dtype=float))
    return np.polyval(np.asarray(p, dtype=float)[::-1], z1)


def _conv_matrix(p, ncols, nrows):
    """Columns: p shifted by 0..ncols-1 samples (np.convolve of unit vectors), nrows rows."""
    M = np.zeros((nrows, ncols))
    for k in range(ncols):
        e = np.zeros(ncols)
        e[k] = 1.0
        c = np.convolve(p, e)[:nrows]
        M[: c.size, k] = c
    return M


def _solve(A, B, T, nf, ng):
    """F (monic, degree nf) and G (degree ng) of A F + B G = T by least squares on convolution matrices."""
    n = max(len(A) - 1 + nf, len(B) - 1 + ng) + 1
    MA = _conv_matrix(A, nf + 1, n)
    MB = _conv_matrix(B, ng + 1, n)
    rhs = np.zeros(n)
    rhs[: len(T)] = T
    rhs -= MA[:, 0]                                   # f0 = 1
    x = np.linalg.lstsq(np.hstack([MA[:, 1:], MB]), rhs, rcond=None)[0]
    return np.concatenate([[1.0], x[:nf]]), x[nf:]


# ------------------------------------------------------------------------------------------------ settling time
def test_settling_time_boundaries_and_defaults():
    # on the band's edge is inside (|y - final| > band |final| is outside): 2.5 is 0.5 = 0.25 * 2 from 2
    assert design.settling_time([0.0, 1.0], [2.5, 2.0], band=0.25, final=2.0) == 0.0
    assert design.settling_time([0.0, 1.0], [2.5001, 2.0], band=0.25, final=2.0) == 1.0
    # the band is relative to |final|: a negative final value
    assert design.settling_time([0.0, 1.0, 2.0], [0.0, -1.0, -1.01], band=0.1, final=-1.0) == 1.0
    # the last sample but one outside: settles at the last sample; the last one outside: never
    assert design.settling_time([0.0, 1.0, 2.0], [1.0, 0.0, 1.0]) == 2.0
    assert design.settling_time([0.0, 1.0, 2.0], [1.0, 1.0, 0.0]) == float("inf")
    # times are returned, not indices; one sample inside is settled at once
    assert design.settling_time([10.0, 11.0, 12.0], [0.0, 1.0, 1.0]) == 11.0
    assert design.settling_time([5.0], [1.0]) == 5.0
    # the defaults: 2 % of 1
    assert design.settling_time([0.0, 1.0, 2.0], [0.97, 0.985, 1.0]) == 1.0
    assert design.settling_time([0.0, 1.0], [1.021, 1.0]) == 1.0
    assert design.settling_time([0.0, 1.0], [1.019, 1.0]) == 0.0
    with pytest.raises(ValueError, match=r"^t and y must be 1-D arrays of the same non-zero length, got shapes"):
        design.settling_time([0.0, 1.0], [1.0])
    with pytest.raises(ValueError, match=r"^t must be a 1-D array with at least 1 element"):
        design.settling_time([], [])


# ------------------------------------------------------------------------------------------------ bandwidth
def _first_order_bw(a, Ts):
    """-3 dB point of b / (1 - a z^-1) relative to its DC gain: cos w = (1 + a^2 - 2 (1 - a)^2) / (2 a)."""
    return np.arccos((1 + a * a - 2 * (1 - a) ** 2) / (2 * a)) / (2 * np.pi * Ts)


def test_bandwidth_on_grids_of_ones_own_and_callables():
    G = control.tf([0.2], [1, -0.8], 0.04)
    want = _first_order_bw(0.8, 0.04)
    # a grid whose first point is already past the crossing: refined from 0
    assert design.bandwidth_Hz(G, 0.04, [5.0, 6.25, 12.5]) == pytest.approx(want, abs=1e-9)
    assert design.bandwidth_Hz(G, 0.04, [0.5, 1.0, 12.5]) == pytest.approx(want, abs=1e-9)
    # the default grid, and G's own sampling time
    assert design.bandwidth_Hz(G) == pytest.approx(want, abs=1e-9)          # G's own Ts
    # another Ts, a callable, and a loop that stays above -3 dB to the last frequency
    G2 = control.tf([0.5], [1, -0.5], 0.01)
    assert design.bandwidth_Hz(G2, 0.01) == pytest.approx(_first_order_bw(0.5, 0.01), abs=1e-9)
    assert design.bandwidth_Hz(lambda z: 0.2 / (1 - 0.8 / z), 0.04) == pytest.approx(want, abs=1e-9)
    assert design.bandwidth_Hz(G, 0.04, [0.01, 0.1, 0.5]) == float("inf")
    # a grid may end at Nyquist (12.5 Hz here) but not beyond it, nor start at 0, nor fall
    for bad in ([0.0, 1.0], [1.0, 0.5], [1.0, 12.6], [], [[1.0, 2.0]], [1.0, float("nan")]):
        with pytest.raises(ValueError, match=r"f_Hz must be increasing positive frequencies up to the Nyquist "
                                             r"frequency 12\.5 Hz"):
            design.bandwidth_Hz(G, 0.04, bad)
    with pytest.raises(ValueError, match=r"G's DC gain G\(1\) = 0\+0j is zero: it has no -3 dB point relative to it"):
        design.bandwidth_Hz(control.tf([1, -1], [1, -0.5], 0.04))
    with pytest.raises(ValueError, match=r"is not finite"):
        design.bandwidth_Hz(control.tf([1], [1, -1], 0.04))
    with pytest.raises(ValueError, match="G must be SISO, got 2 outputs x 1 inputs"):
        design.bandwidth_Hz(control.tf([[[0.2]], [[0.2]]], [[[1, -0.8]], [[1, -0.8]]], 0.04))
    with pytest.raises(TypeError, match="G must be a python-control transfer function or a callable of z, got str"):
        design.bandwidth_Hz("G")


def test_bandwidth_of_a_slow_sampling_time_uses_a_linear_grid():
    # Ts = 100 s: Nyquist 0.005 Hz, below the default grid's 0.01 Hz start
    G = control.tf([0.2], [1, -0.8], 100.0)
    assert design.bandwidth_Hz(G, 100.0) == pytest.approx(_first_order_bw(0.8, 100.0), rel=1e-9)


# ------------------------------------------------------------------------------------------------ around, comparison
def test_around_moves_the_two_largest_real_roots_by_its_factors():
    r = [0.3, 0.9, -0.95, 0.8]                      # largest by value, not by modulus: 0.9 and 0.8
    fast, slow = design.around(r, faster=0.5, slower=0.25)
    assert np.allclose(fast, [0.3, 0.45, -0.95, 0.4])
    assert np.allclose(slow, [0.3, 1 - 0.1 * 0.25, -0.95, 1 - 0.2 * 0.25])
    fast, slow = design.around(r)                   # the defaults 0.87 and 0.58
    assert np.allclose(fast, [0.3, 0.9 * 0.87, -0.95, 0.8 * 0.87])
    assert np.allclose(slow, [0.3, 1 - 0.1 * 0.58, -0.95, 1 - 0.2 * 0.58])
    # a root at the origin keeps no angle: it moves along the positive real axis
    fast, slow = design.around([0.0, -0.5], slower=0.5)
    assert np.allclose(fast, [0.0, -0.5 * 0.87]) and np.allclose(slow, [0.5, -(1 - 0.5 * 0.5)])


def test_around_moves_the_complex_pair_of_largest_modulus_without_two_real_roots():
    p, q = 0.5 + 0.5j, 0.2 + 0.1j
    r = [p, q, 0.1, np.conj(q), np.conj(p)]
    fast, slow = design.around(r, faster=0.5, slower=0.5)
    m = abs(p)
    want_slow = p / m * (1 - (1 - m) * 0.5)
    assert np.allclose(fast, [p * 0.5, q, 0.1, np.conj(q), np.conj(p) * 0.5])
    assert np.allclose(slow, [want_slow, q, 0.1, np.conj(q), np.conj(want_slow)])
    for k in (0.0, 1.0, -0.5, 1.5):
        with pytest.raises(ValueError, match=f"faster must be between 0 and 1, got {k!r}"):
            design.around([0.5, 0.4], faster=k)
        with pytest.raises(ValueError, match=f"slower must be between 0 and 1, got {k!r}"):
            design.around([0.5, 0.4], slower=k)
    for bad in ([0.5], [0.5, 1.0], [0.5, -1.2]):
        with pytest.raises(ValueError, match="roots must be two or more closed-loop roots inside the unit circle"):
            design.around(bad)


def test_comparison_labels_and_roots():
    thesis = [0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j]
    c = design.comparison(thesis)
    assert list(c) == ["T of §6.8", "faster (0.75, 0.65)", "slower (0.92, 0.86)"]
    assert np.allclose(c["T of §6.8"], thesis)
    assert np.allclose(c["faster (0.75, 0.65)"], [0.75, 0.65] + thesis[2:])
    assert np.allclose(c["slower (0.92, 0.86)"], [0.92, 0.86] + thesis[2:])
    mine = [0.9, 0.8, 0.1]
    c = design.comparison(mine, thesis)
    assert list(c) == ["your T (0.9, 0.8, 0.1)", "faster (0.783, 0.696, 0.1)", "slower (0.942, 0.884, 0.1)",
                       "the thesis's T (§6.8)"]
    assert np.allclose(c["faster (0.783, 0.696, 0.1)"], [0.9 * 0.87, 0.8 * 0.87, 0.1])
    assert np.allclose(c["slower (0.942, 0.884, 0.1)"], [1 - 0.1 * 0.58, 1 - 0.2 * 0.58, 0.1])
    assert np.allclose(c["the thesis's T (§6.8)"], thesis)


def test_comparison_responses_axes_and_curves():
    A, B, Ts = [1.0, -1.5, 0.5], [0.0, 0.3, 0.1], 0.05
    designs = {"a": [0.5, 0.2], "b": [0.3 + 0.2j, 0.3 - 0.2j]}
    f, curves = design.comparison_responses(designs, A, B, Ts, n=5)
    w = np.linspace(1e-3, np.pi, 5)
    assert np.allclose(f, w / (2 * np.pi * Ts)) and f[-1] == pytest.approx(0.5 / Ts)
    for name, roots in designs.items():
        T = np.real(np.poly(roots))
        mag, db = curves[name]
        assert np.allclose(mag, np.abs(_zinv(T, w) / _zinv(A, w)))
        assert np.allclose(db, 20 * np.log10(np.abs(_zinv(B, w) * T.sum() / sum(B) / _zinv(T, w))))
    assert design.comparison_responses(designs, A, B, Ts)[0].size == 800
    with pytest.raises(ValueError, match=r"^B\(1\) = 0 to rounding"):
        design.comparison_responses(designs, A, [0.0, 1.0, -1.0], Ts)


def test_roots_text_and_z_text():
    assert design.roots_text([0.5 + 0.25j, 0.5 - 0.25j, -0.125]) == "-0.125, 0.5 ± 0.25j"
    assert design.roots_text([0.123456, 1e-13j + 0.5]) == "0.123, 0.5"
    assert design._z_text(0.25) == "0.25" and design._z_text(0.25 - 0.5j) == "0.25 ± 0.5j"
    assert design._z_text(0.25 + 5e-13j) == "0.25" and design._z_text(0.25 + 2e-12j) == "0.25 ± 2e-12j"


# ------------------------------------------------------------------------------------------------ mismatch, export
def test_mismatch_condition_both_sides_on_its_grid():
    Ah, Bh, A, B = [1.0, -0.9], [0.0, 0.5], [1.0, -0.85], [0.0, 0.55]
    G, T = [0.8, -0.3], [1.0, -0.6, 0.08]
    w, lhs, rhs = design.mismatch_condition(Ah, Bh, A, B, G, T, n=4)
    assert np.allclose(w, [np.pi / 4, np.pi / 2, 3 * np.pi / 4, np.pi])
    assert np.allclose(lhs, np.abs(_zinv(G, w)))
    err = np.abs(_zinv(B, w) / _zinv(A, w) - _zinv(Bh, w) / _zinv(Ah, w))
    assert np.allclose(rhs, np.abs(_zinv(T, w) / _zinv(Ah, w)) / err)
    assert design.mismatch_condition(Ah, Bh, A, B, G, T)[0].size == 2048
    with warnings.catch_warnings():
        warnings.simplefilter("error")                 # the model itself: err = 0, rhs infinite, without a warning
        assert np.all(np.isinf(design.mismatch_condition(Ah, Bh, Ah, Bh, G, T, n=3)[2]))


def test_export_controller_writes_what_it_returns(tmp_path):
    F, G = [1.0, -0.25], [2.0, -1.5, 0.25]
    p = tmp_path / "deep" / "er" / "c.json"
    rec = design.export_controller(F, G, p)
    want = {"name": "controller", "F": [1.0, -0.25], "G": [2.0, -1.5, 0.25], "h": 0.75}
    assert {k: rec[k] for k in want} == want
    assert "u = u + w" in rec["note"] and "10 V" in rec["note"]
    assert json.loads(p.read_text()) == rec and p.read_text().endswith("}\n")
    rec = design.export_controller(F, G, tmp_path / "c.csv", name="np3")
    assert rec["name"] == "np3"
    lines = (tmp_path / "c.csv").read_text().splitlines()
    assert lines == ["index,F,G", "0,1.0,2.0", "1,-0.25,-1.5", "2,,0.25", "# h = sum G = 0.75"]


# ------------------------------------------------------------------------------------------------ reconstruction
def _printed_case(integrator):
    A_true = np.array([1.0, -1.41237, 0.49681])
    B_true = np.array([0.0, 0.0412, 0.03369])
    T = np.real(np.poly([0.8, 0.7, 0.5]))
    Ad = np.convolve(A_true, [1, -1]) if integrator else A_true
    F, G = _solve(Ad, B_true, T, 1, Ad.size - 2)
    return np.round(A_true, 4), np.round(B_true, 4), T, np.round(F, 4), np.round(G, 4)


@pytest.mark.parametrize("integrator", [True, False])
def test_reconstruct_plant_rounds_to_the_printed_model_and_designs_the_printed_controller(integrator):
    A, B, T, Fp, Gp = _printed_case(integrator)
    a, b, info = design.reconstruct_plant(A, B, T, Fp, Gp, integrator=integrator)
    assert np.all(np.abs(a - A) < 5e-5) and np.all(np.abs(b - B) < 5e-5) and a[0] == 1.0 and b[0] == 0.0
    ad = np.convolve(a, [1, -1]) if integrator else a
    F, G = _solve(ad, b, T, 1, ad.size - 2)
    misfit = max(np.abs(F[1:] - Fp[1:]).max(), np.abs(G - Gp).max())
    assert misfit < 5e-5                                # prints as the thesis's controller
    assert info["max_misfit"] == pytest.approx(misfit, abs=1e-9)
    assert np.allclose(info["shift"], np.concatenate([a[1:] - A[1:], b[1:] - B[1:]]), atol=1e-15)
    assert info["at_bound"] is (not integrator)         # without the integrator the fit needs the whole rounding
    # the printed model itself designs another controller: the reconstruction moved it
    F0, G0 = _solve(np.convolve(A, [1, -1]) if integrator else A, B, T, 1, ad.size - 2)
    assert max(np.abs(F0[1:] - Fp[1:]).max(), np.abs(G0 - Gp).max()) > misfit


def test_reconstruct_plant_stays_inside_a_coarser_rounding_and_reports_a_bound():
    A, B, T, Fp, Gp = _printed_case(True)
    a, b, info = design.reconstruct_plant(A, B, T, Fp + [0, 0.05], Gp, half_ulp=5e-4)  # a controller no plant nearby gives
    assert np.all(np.abs(a - A) < 5e-4) and np.all(np.abs(b - B) < 5e-4)
    assert info["at_bound"] is True and info["max_misfit"] > 1e-3


# ------------------------------------------------------------------------------------------------ Sylvester, cases
def test_sylvester_matrix_against_convolution_matrices():
    A, B = [1.0, -1.2, 0.35, 0.1], [0.0, 0.0, 0.5, -0.2]
    for nf, ng in ((None, None), (1, 2), (3, 4), (0, 0), (4, 1)):
        nf_, ng_ = (2 if nf is None else nf), (2 if ng is None else ng)     # nb = 3 counts the delay
        n = max(3 + nf_, 3 + ng_)
        MA = _conv_matrix(A, nf_ + 1, n + 1)[1:, 1:]
        MB = _conv_matrix(B, ng_ + 1, n + 1)[1:]
        assert np.array_equal(design.sylvester(A, B, nf, ng), np.hstack([MA, MB])), (nf, ng)
    with pytest.raises(ValueError, match="^B must have a non-zero coefficient$"):
        design.sylvester(A, [0.0, 0.0])


@pytest.mark.parametrize("na, nb, nt, nf, ng, unknowns, equations, case", [
    (2, 1, 2, None, None, 2, 2, "unique"),          # nf = 0, ng = 1: 2 unknowns, max(2, 2) equations
    (2, 3, 4, None, None, 4, 4, "unique"),
    (2, 3, 5, None, None, 4, 4, "approximate"),     # T of too high a degree
    (3, 2, 4, 4, 3, 8, 7, "infinitely many"),
    (3, 2, 4, 0, 2, 3, 4, "approximate"),           # too few unknowns
    (0, 2, 1, None, None, 2, 2, "unique"),          # na = 0: ng = 0, not -1
    (1, 4, 2, 1, 0, 2, 4, "approximate"),           # nb + ng counts
])
def test_solution_case_counts(na, nb, nt, nf, ng, unknowns, equations, case):
    got = design.solution_case(na, nb, nt, nf, ng)
    want_nf = nb - 1 if nf is None else nf
    want_ng = max(na - 1, 0) if ng is None else ng
    assert got == {"unknowns": unknowns, "equations": equations, "nf": want_nf, "ng": want_ng, "case": case}


def test_solution_case_reads_degrees_off_polynomials_and_names_what_is_wrong():
    assert design.solution_case([1, 0.5], [0, 0, 1.0], [1, 0.1, 0.2], [1, 0.3], [2.0]) == \
        design.solution_case(1, 2, 2, 1, 0)
    with pytest.raises(ValueError, match=r"^nb must be at least 1 \(B needs at least one sample of delay\)"):
        design.solution_case(2, 0, 1)
    for args, word in (((2, 1, -1), "nt"), ((2, 1, 1, -1), "nf"), ((2, 1, 1, 0, 1.5), "ng"), ((2, 1, 1, "x"), "nf")):
        with pytest.raises(ValueError, match=rf"^{word} must be a non-negative integer or the polynomial "
                                             rf"{word[1].upper()} itself"):
            design.solution_case(*args)


# ------------------------------------------------------------------------------------------------ roots
def test_common_roots_to_its_relative_tolerance():
    A = np.real(np.poly([0.5, 2.0]))
    assert design.common_roots(A, [0.0, *np.real(np.poly([0.5]))]) == [0.5]
    # 2 and 2.0003 are 1.5e-4 apart relative to 2: inside the default 1e-4? no: 3e-4 > 1e-4 * 2
    assert design.common_roots(A, [0.0, *np.real(np.poly([2.0003]))]) == []
    assert design.common_roots(A, [0.0, *np.real(np.poly([2.0001]))]) == [pytest.approx(2.0)]
    # below 1 the tolerance is absolute
    assert design.common_roots(A, [0.0, *np.real(np.poly([0.50009]))]) == [pytest.approx(0.5)]
    assert design.common_roots(A, [0.0, *np.real(np.poly([0.50011]))]) == []
    assert design.common_roots(A, [0.0, *np.real(np.poly([0.5009]))], tol=1e-3) == [pytest.approx(0.5)]
    # opposite roots are not common; complex ones come back complex, real ones as floats
    assert design.common_roots(np.real(np.poly([0.5, 0.3])), [0.0, 1.0, 0.5]) == []
    c = design.common_roots(np.real(np.poly([0.3 + 0.4j, 0.3 - 0.4j])), [0.0, *np.real(np.poly([0.3 + 0.4j, 0.3 - 0.4j]))])
    assert sorted(c, key=lambda z: z.imag) == [pytest.approx(0.3 - 0.4j), pytest.approx(0.3 + 0.4j)]
    assert all(type(z) is complex for z in c)
    assert all(type(z) is float for z in design.common_roots(A, [0.0, 1.0, -0.5]))


def test_check_roots_pairs_and_types():
    r = design.check_roots("roots", [0.5, 0.25 + 0.5j, 0.25 - 0.5j])
    assert r.dtype == complex and np.array_equal(r, [0.5, 0.25 + 0.5j, 0.25 - 0.5j])
    assert design.check_roots("roots", [1]).dtype == complex
    # a conjugate to 1e-9 relative to |z| (or absolute below 1) counts as a pair
    z = 3.0 + 4.0j
    design.check_roots("r", [z, np.conj(z) + 4e-9])
    with pytest.raises(ValueError, match=r"^r must come in complex-conjugate pairs: 3\+4j has no conjugate"):
        design.check_roots("r", [z, np.conj(z) + 6e-9])
    design.check_roots("r", [0.1 + 0.1j, 0.1 - 0.1j + 9e-10])
    with pytest.raises(ValueError, match="no conjugate"):
        design.check_roots("r", [0.1 + 0.1j, 0.1 - 0.1j + 2e-9])
    with pytest.raises(ValueError, match="no conjugate"):
        design.check_roots("r", [0.1 + 0.1j, -0.1 - 0.1j])
    design.check_roots("r", [0.5 + 1e-12j])                 # 1e-12 is real to the check
    design.check_roots("r", [0.5 + 0.2j], pairs=False)
    for bad in (None, "ab", b"ab", {"a": 1}):
        with pytest.raises(TypeError, match=r"^r must be a sequence of numbers \(roots in z\), got"):
            design.check_roots("r", bad)
    with pytest.raises(TypeError, match=r"^r must be a sequence of numbers"):
        design.check_roots("r", [object()])


def test_poly_from_roots_refuses_unpaired_complex_roots_by_its_own_rule():
    assert np.allclose(design.poly_from_roots([0.5 + 0.5j, 0.5 - 0.5j]), [1.0, -1.0, 0.5])
    with pytest.raises(ValueError, match="^roots must come in complex-conjugate pairs for a real polynomial$"):
        design.poly_from_roots([0.5 + 0.5j])
    # an imaginary part of 1e-9 in a coefficient is let through (rounding), 1e-8 is not
    assert np.allclose(design.poly_from_roots([0.5 + 0.5j, 0.5 - 0.5j + 1e-10j]), [1.0, -1.0, 0.5])
    with pytest.raises(ValueError, match="conjugate pairs"):
        design.poly_from_roots([0.5 + 0.5j, 0.5 - 0.5j + 1e-8j])


def test_roots_z_trims_both_ends():
    assert np.allclose(np.sort(design.roots_z([0.0, 0.0, 1.0, -0.75, 0.125, 0.0])), [0.25, 0.5])
    assert design.roots_z([0.0, 2.0, 0.0]).size == 0 and design.roots_z([3.0]).size == 0
    assert np.allclose(design.roots_z([1.0, -0.5]), [0.5])


def test_check_stable_roots_on_the_circle_and_its_message():
    with pytest.raises(ValueError, match=r"^T has a root at z = 1 \(\|z\| = 1\), on or outside the unit circle: the "
                                         r"closed loop would be unstable; pass allow_unstable=True to design it "
                                         r"anyway$"):
        design.check_stable_roots([1.0, -1.0])
    with pytest.raises(ValueError, match=r"z = 0\.6 ± 0\.8j \(\|z\| = 1\), on or outside"):
        design.check_stable_roots(np.real(np.poly([0.6 + 0.8j, 0.6 - 0.8j])))
    with pytest.raises(ValueError, match=r"z = -2 \(\|z\| = 2\), 1\.5 \(\|z\| = 1\.5\), on or"):
        design.check_stable_roots(np.real(np.poly([1.5, -2.0])))      # np.roots's order
    assert np.allclose(design.check_stable_roots([1.0, -(1 - 1e-9)]), [1 - 1e-9])
    with pytest.warns(UserWarning, match="T has a root at z = 1.2") as rec:
        design.check_stable_roots([1.0, -1.2], allow_unstable=True)
    assert rec[0].category is UserWarning


def test_characteristic_roots_drop_tiny_coefficients_relative_to_the_largest():
    # A F + B G = 1 - 0.5 z^-1 + 1e-12 z^-2: the last coefficient is rounding, no root at 5e11 or near 0
    A, B, F, G = [1.0, -0.5], [0.0, 0.0, 1e-12], [1.0, 0.0], [1.0]
    assert np.allclose(design.characteristic_roots(A, B, F, G), [0.5])
    assert design.characteristic_roots(A, B, F, G, tol=1e-13).size == 2
    # relative: the same with every coefficient times 1e6
    assert np.allclose(design.characteristic_roots([1.0, -0.5], [0.0, 0.0, 1e-6], [1e6, 0.0], [1.0]), [0.5])
    with pytest.raises(ValueError, match="^A F \\+ B G is identically zero: it has no roots$"):
        design.characteristic_roots([1.0], [0.0], [0.0], [0.0])


# ------------------------------------------------------------------------------------------------ solves
def test_diophantine_against_convolution_matrices_for_plants_of_several_orders():
    rng = np.random.default_rng(3)
    for na, nb in ((1, 1), (2, 3), (3, 2), (4, 4), (1, 4)):
        A = np.real(np.poly(rng.uniform(-0.9, 0.9, na)))
        B = np.concatenate([[0.0], rng.uniform(0.1, 1.0, nb)])
        T = np.real(np.poly(rng.uniform(-0.5, 0.9, na + nb - 1)))
        F, G = design.diophantine(A, B, T)
        Fw, Gw = _solve(A, B, T, nb - 1, na - 1)
        assert F.size == nb and G.size == na and np.allclose(F, Fw) and np.allclose(G, Gw), (na, nb)
        # a T of lower degree is padded: its missing coefficients are zeros
        T2 = np.real(np.poly([0.5]))
        assert np.allclose(design.diophantine(A, B, T2)[1], _solve(A, B, T2, nb - 1, na - 1)[1])
    with pytest.raises(ValueError, match=r"^T has degree 4, more than na \+ nb - 1 = 3: no minimal-order solution "
                                         r"\(raise the controller order or lower T's degree\)$"):
        design.diophantine([1, -0.5, 0.1], [0, 1, 0.5], np.real(np.poly([0.1, 0.2, 0.3, 0.4])))


def test_diophantine_names_the_common_root_and_warns_near_one():
    with pytest.raises(ValueError, match=r"^A and B have a common root at z = 0\.5 \(the Sylvester matrix is "
                                         r"singular: condition number above 1/tol = 1e\+12\)"):
        design.diophantine([1, -1.5, 0.5], [0, 1, -0.5], [1, -0.5])
    A, B = np.real(np.poly([0.9, 0.2])), [0.0, *np.real(np.poly([0.9002]))]
    with pytest.warns(design.NearCommonRootWarning, match=r"^A and B nearly share a root \(z = 0\.9001, 0\.0002 "
                                                          r"apart\): the Sylvester matrix's condition number is "
                                                          r"[0-9.e+]+, so the controller's gains are large and "
                                                          r"sensitive to the plant's coefficients$") as rec:
        F, G = design.diophantine(A, B, [1.0, -0.5])
    assert UNDER_MUTMUT or rec[0].filename == __file__  # the warning points at the caller's line
    assert np.allclose(np.convolve(A, F)[:3] + np.pad(np.convolve(B, G), (0, 0))[:3], [1.0, -0.5, 0.0])
    # a looser tol refuses it
    with pytest.raises(ValueError, match=r"common root at z = 0\.9001 .*1/tol = 1e\+04"):
        design.diophantine(A, B, [1.0, -0.5], tol=1e-4)


def test_nearest_pair_is_the_closest_and_its_midpoint():
    mid, dist = design._nearest_pair(np.real(np.poly([0.9, -0.3])), [0.0, *np.real(np.poly([0.5, -0.35]))])
    assert mid == pytest.approx(-0.325) and dist == pytest.approx(0.05)
    assert design._nearest_pair([1.0], [0.0, 1.0]) == (None, float("inf"))


def test_scaled_condition_scales_columns_and_keeps_zero_columns():
    M = np.array([[1.0, 0.0], [0.0, 1e-6]])
    assert design._scaled_condition(M) == pytest.approx(1.0)
    M = np.array([[1.0, 1.0], [1.0, 2.0]]) * [1.0, 1e3]
    N = np.array([[1.0, 1.0], [1.0, 2.0]]) / [np.sqrt(2), np.sqrt(5)]
    s = np.linalg.svd(N, compute_uv=False)
    assert design._scaled_condition(M) == pytest.approx(s[0] / s[-1])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert design._scaled_condition(np.array([[1.0, 0.0], [2.0, 0.0]])) > 1e15


def test_youla_family_against_least_squares_by_hand():
    A, B = [1.0, -1.065, 0.0833], [0.0, 1.0, -0.1]
    T = [1.0, -2.0, 1.48, -0.416]
    F0, G0 = design.diophantine(A, B, T)
    fam = design.controller_family(A, B, T, max_np=2)
    assert list(fam) == ["min", "np0", "np1", "np2"] and fam["min"][2].size == 0
    for n_p in (0, 1, 2):
        m = max(G0.size, 2 + n_p + 1)
        C = _conv_matrix(A, n_p + 1, m)
        P = np.linalg.lstsq(C, np.pad(G0, (0, m - G0.size)), rcond=None)[0]
        F, G, Pg = fam[f"np{n_p}"]
        assert np.allclose(Pg, P)
        assert np.allclose(F, design.padd(F0, np.convolve(B, P)))
        assert np.allclose(G, design.padd(G0, -np.convolve(A, P)))
    assert list(design.controller_family(A, B, T)) == ["min"] + [f"np{k}" for k in range(8)]
    assert list(design.controller_family(A, B, T, max_np=0)) == ["min", "np0"]


def test_loop_polynomials_and_closed_loop_in_both_conventions():
    A, B, F, G = [1.0, -0.5], [0.0, 0.25], [1.0, 0.2], [0.8, -0.3]
    Ai = np.convolve(A, [1, -1])
    p = design.loop_polynomials(Ai, B, F, G, integral=True)
    assert np.allclose(p["A"], A) and np.allclose(p["R"], [1.0, -0.8, -0.2]) and np.allclose(p["S"], G)
    Tc = np.convolve(Ai, F) + np.pad(np.convolve(B, G), (0, 1))
    assert np.allclose(p["T"], Tc)
    q = design.loop_polynomials(A, B, F, G, integral=False)
    assert np.allclose(q["A"], A) and np.allclose(q["R"], F)
    with pytest.raises(ValueError, match=r"^with integral=True, A must be a design plant"):
        design.loop_polynomials(A, B, F, G, integral=True)
    cl = design.closed_loop(Ai, B, F, G, 2.0, 0.1, integral=True)
    for k, num in (("r->y", 2.0 * np.array(B)), ("e->y", p["R"]), ("r->u", 2.0 * np.array(A)), ("e->u", -np.array(G))):
        w = np.array([0.3, 1.1])
        got = np.array([complex(cl[k](np.exp(1j * x))) for x in w])
        assert np.allclose(got, _zinv(num, w) / _zinv(Tc, w)), k
        assert cl[k].dt == 0.1
    with pytest.raises(TypeError, match="Ts"):
        design.closed_loop(Ai, B, F, G, 1.0, integral=True)          # no thesis sampling time taken unasked


def test_without_integrator_and_with_integrator_are_inverse():
    assert np.allclose(design.without_integrator([1.0, -1.0]), [1.0])
    assert np.allclose(design.without_integrator(np.convolve([1, -0.5, 0.06], [1, -1])), [1, -0.5, 0.06])
    for bad in ([1.0], [1.0, -0.5]):
        with pytest.raises(ValueError, match=r"^Ai must be a design plant with the controller's integrator, A \(1 - "
                                             r"z\^-1\), with a root at z = 1; got Ai\(1\) = .* \(for a controller "
                                             r"without an integrator pass integral=False\)$"):
            design.without_integrator(bad)


def test_precompensator_message():
    assert design.precompensator([0.0, 0.5, 0.25], [1.0, -0.25]) == pytest.approx(1.0)
    with pytest.raises(ValueError, match=r"^B\(1\) = .*, zero to rounding: the plant has a zero at z = 1, no "
                                         r"precompensator gives unit DC gain$"):
        design.precompensator([0.0, 0.1, 0.2, -0.3], [1.0, -0.5])


def test_messages_name_the_argument_as_it_is_spelt():
    for call, word in ((lambda: design.characteristic_roots([1.0], [0.0, 1.0], [1.0], [0.5], tol=0), "tol"),
                       (lambda: design.closed_loop([1.0, -1.0], [0.0, 1.0], [1.0], [0.5], "h", 1.0, integral=True), "H"),
                       (lambda: design.controller_family([1.0, -0.5], [0.0, 1.0], [1.0, -0.2], max_np=-1), "max_np")):
        with pytest.raises((ValueError, TypeError)) as exc:
            call()
        assert re.match(rf"^{word}\b", str(exc.value)), str(exc.value)


# ------------------------------------------------------------------------------------------------ poly
def test_on_unit_circle_is_p_at_e_to_the_minus_jw_with_its_phase():
    from rgo import poly as P
    p, w = [1.0, -0.5, 0.25], np.array([0.0, 0.4, 2.0])
    want = 1 - 0.5 * np.exp(-1j * w) + 0.25 * np.exp(-2j * w)
    assert np.allclose(P.on_unit_circle(p, w), want)
    assert np.allclose(P.on_unit_circle([0.0, 1.0], [np.pi / 2]), [-1j])          # z^-1 at w = pi/2 is -j


# ------------------------------------------------------------------------------------------------ sim: friction
def _friction_reference(A, B, us, coulomb, stiction, rest, umax):
    """The friction leg stepped by hand: lists of past outputs and drives, the rules of the class's docstring."""
    ys, uhist, stuck, out, held = [0.0] * len(A), [0.0] * len(B), True, [], []
    for u in us:
        u = min(max(u, -umax), umax)
        if stuck and abs(u) <= stiction:
            uhist = [0.0] * len(B)
            ys = [ys[0]] * len(A)
            out.append(ys[0])
            held.append(True)
            continue
        ue = np.sign(u) * max(abs(u) - coulomb, 0.0)
        uhist = [ue] + uhist[:-1]
        ynew = -sum(A[i] * ys[i - 1] for i in range(1, len(A))) + sum(B[i] * uhist[i - 1] for i in range(1, len(B)))
        stuck = abs(ynew - ys[0]) < rest
        ys = [ynew] + ys[:-1]
        out.append(ynew)
        held.append(False)
    return out, held


def test_friction_leg_against_a_hand_stepped_reference():
    from rgo import sim
    A, B = [1.0, -1.2, 0.36], [0.0, 0.05, 0.03]
    us = [0.3, 0.4, 0.45, 2.0, 2.0, -0.5, 0.2, 0.0, 0.0, 0.0, 0.41, 15.0, -15.0, 0.0, 0.1]
    for coulomb, stiction, rest, umax in ((0.15, 0.4, 1e-3, 10.0), (0.3, 0.44, 0.02, 1.5), (0.0, 0.0, 0.0, 10.0)):
        leg = sim.FrictionLeg(np.array(A), np.array(B), coulomb_V=coulomb, stiction_V=stiction, rest_V=rest,
                              u_max=umax)
        got = [leg.step(u) for u in us]
        want, held = _friction_reference(A, B, us, coulomb, stiction, rest, umax)
        assert np.allclose(got, want, atol=1e-15), (coulomb, stiction, rest, umax)
        assert leg.held == held and leg.stuck_samples == sum(held)
        assert leg.output() == pytest.approx(want[-1], abs=1e-15)
    d = sim.FrictionLeg(np.array(A), np.array(B))
    assert (d.coulomb_V, d.stiction_V, d.rest_V, d.u_max, d.noise_V, d.seed) == (0.15, 0.4, 1e-3, 10.0, 0.0, 0)
    assert d.stuck is True


def test_friction_leg_noise_is_on_the_reading_with_its_seed():
    from rgo import sim
    A, B = np.array([1.0, -0.5]), np.array([0.0, 1.0])
    leg = sim.FrictionLeg(A, B, noise_V=0.1, seed=7)
    leg.step(2.0)
    clean = 2.0 - 0.15
    draws = np.random.default_rng(7).normal(0, 0.1, 3)
    assert [leg.output() for _ in range(3)] == pytest.approx(list(clean + draws), abs=1e-15)
    assert sim.FrictionLeg(A, B, noise_V=0.1).output() == pytest.approx(np.random.default_rng(0).normal(0, 0.1))


# ------------------------------------------------------------------------------------------------ ident: crossing
def test_gain_crossing_first_fall_through_one():
    from rgo import ident
    # |1 / (1 - 0.5 z^-1)| = 1 / sqrt(1.25 - cos w): above 1 until cos w = 0.25
    A, B, Ts = [1.0, -0.5], [0.0, 1.0], 0.04
    f = np.array([0.0, 1.0, 2.0, 5.0, 5.2, 6.0, 12.0])
    mag, fc = ident.gain_crossing(A, B, Ts, f)
    w = 2 * np.pi * f * Ts
    assert np.allclose(mag, 1 / np.abs(1 - 0.5 * np.exp(-1j * w)))
    w_c = np.arccos(0.25) / (2 * np.pi * Ts)                       # 5.24 Hz
    assert fc == f[f < w_c][-1] == 5.2
    # exactly 1 at a grid point counts as not yet below; a gain that never reaches 1 has no crossing
    assert np.isnan(ident.gain_crossing([1.0, -0.5], [0.0, 0.25], Ts, f)[1])
    m, fc = ident.gain_crossing([1.0], [0.0, 1.0, 0.0], Ts, [0.0, 1.0])
    assert np.isnan(fc) and np.allclose(m, 1.0)
    m, fc = ident.gain_crossing([1.0], [0.0, 1.0, 0.5], Ts, [0.0, 6.25, 12.5])        # 1.5, |1 - 0.5j|, 0.5
    assert np.allclose(m, [1.5, abs(1 - 0.5j), 0.5]) and fc == 6.25
    for bad in ([1.0, 0.5], [-1.0, 1.0], [1.0, 1.0]):
        with pytest.raises(ValueError, match=r"^f_Hz must be increasing non-negative frequencies \(Hz\)$"):
            ident.gain_crossing(A, B, Ts, bad)


# ------------------------------------------------------------------------------------------------ ident: residuals
def test_residual_test_against_correlations_by_hand():
    from scipy import stats

    from rgo import ident
    rng = np.random.default_rng(5)
    u = ident.prbs(300, seed=2)
    y = ident.simulate([1.0, -0.7], [0.0, 0.5, 0.2], u) + 0.3 * rng.normal(size=300) + 0.4
    m = ident.arx(u, y, 1, 2, 1, 0.04)
    for max_lag, level in ((25, 0.95), (7, 0.99)):
        r = ident.residual_test(m, u, y, max_lag=max_lag, level=level) if (max_lag, level) != (25, 0.95) \
            else ident.residual_test(m, u, y)
        # the residuals by hand: y(k) + a1 y(k-1) - b1 u(k-1) - b2 u(k-2), from k = 2
        a1, b1, b2 = m.theta
        e = np.array([y[k] + a1 * y[k - 1] - b1 * u[k - 1] - b2 * u[k - 2] for k in range(2, 300)])
        uu = u[2:]
        e0, u0 = e - e.mean(), uu - uu.mean()
        N = e.size
        auto = [np.sum(e0[k:] * e0[: N - k]) / np.sum(e0 * e0) for k in range(max_lag + 1)]
        cross = [np.sum(e0[max(k, 0): N + min(k, 0)] * u0[max(-k, 0): N - max(k, 0)]) /
                 np.sqrt(np.sum(e0 * e0) * np.sum(u0 * u0)) for k in range(-max_lag, max_lag + 1)]
        assert np.array_equal(r.lags, np.arange(max_lag + 1)) and np.array_equal(r.cross_lags,
                                                                                 np.arange(-max_lag, max_lag + 1))
        assert np.allclose(r.autocorr, auto) and np.allclose(r.crosscorr, cross)
        assert r.band == pytest.approx(stats.norm.isf((1 - level) / 2) / np.sqrt(N)) and r.level == level
    with pytest.raises(ValueError, match=r"^level must be in \(0, 1\), got 1\.0$"):
        ident.residual_test(m, u, y, level=1.0)
    with pytest.raises(ValueError, match=r"^max_lag must be below the number of residuals, got 298$"):
        ident.residual_test(m, u, y, max_lag=298)          # 298 residuals (N - max(na, nk + nb - 1))
    assert ident.residual_test(m, u, y, max_lag=297).lags.size == 298
    with pytest.raises(TypeError, match=r"^model must be an ARXModel \(as arx returns\), got dict$"):
        ident.residual_test({}, u, y)


# ------------------------------------------------------------------------------------------------ robust: summary
def test_margin_summary_columns_hold_each_margin():
    from rgo import robust
    Ai, B, T, C = robust.thesis_design()
    table = robust.margin_summary(Ai, B, {"min": C["min"], "np3": C["np3"][:2]}, Ts=0.04)
    assert list(table.columns) == ["controller [-]", "gain margin [dB]", "gm at [Hz]", "phase margin [deg]",
                                   "pm at [Hz]", "modulus margin [-]", "delay margin [samples]",
                                   "unstable open-loop poles [-]", "closed loop [-]", "note [-]"]
    for row, name in zip(table.itertuples(index=False), ("min", "np3")):
        m = robust.margins(robust.loop(Ai, B, *C[name][:2], 0.04))
        assert row[0] == name
        assert list(row[1:8]) == [m["gain_margin_dB"], m["gain_margin_f_Hz"], m["phase_margin_deg"],
                                  m["phase_margin_f_Hz"], m["modulus_margin"], m["delay_margin_samples"],
                                  m["open_loop_unstable_poles"]]
        assert row[8] == "stable" and row[9] == m["note"]
    # an unstable closed loop says so: the minimal design on a gain 20 times too high
    bad = robust.margin_summary(Ai, 20 * np.asarray(B), {"min": C["min"]}, 0.04)
    assert bad["closed loop [-]"].tolist() == ["unstable"]


def test_scaled_condition_of_a_zero_matrix_is_infinite_without_a_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert design._scaled_condition(np.zeros((2, 2))) == float("inf")


def test_an_unstable_t_designed_anyway_warns_at_the_callers_line():
    with pytest.warns(UserWarning, match=r"^T has a root at z = 1\.2 \(\|z\| = 1\.2\), on or outside the unit circle: "
                                         r"the closed loop would be unstable$") as rec:
        F, G = design.diophantine([1.0, -0.5], [0.0, 1.0], [1.0, -1.2], allow_unstable=True)
    assert UNDER_MUTMUT or rec[0].filename == __file__
    assert np.allclose(design.characteristic([1.0, -0.5], [0.0, 1.0], F, G), [1.0, -1.2])
    with pytest.raises(ValueError, match="^B must have a non-zero coefficient$"):
        design.diophantine([1.0, -0.5], [0.0, 0.0], [1.0, -0.2])


# ------------------------------------------------------------------------------------------------ sim: signals
def _reference_by_hand(n, kind, f, amp, Ts, filtered):
    out, u2 = [], 0.0
    for k in range(n):
        s = amp * np.sin(2 * np.pi * f * k * Ts)
        if kind == "square":
            s = amp if s > 0 else -amp
        elif kind == "as_printed":
            s = s if s > 0 else -4.0
        u2 = 0.5 * u2 + 0.5 * s
        out.append(u2 if filtered else s)
    return np.array(out)


def test_reference_kinds_defaults_and_nyquist():
    from rgo import sim
    for kind in ("sine", "square", "as_printed"):
        for f, amp, Ts, filtered in ((0.13, 2.0, 0.04, True), (3.0, 0.5, 0.01, False), (0.7, 5.0, 0.1, True)):
            got = sim.reference(60, kind, f_Hz=f, amplitude=amp, Ts=Ts, filtered=filtered)
            assert np.allclose(got, _reference_by_hand(60, kind, f, amp, Ts, filtered), atol=1e-12), (kind, f)
    assert np.allclose(sim.reference(200), _reference_by_hand(200, "sine", 0.13, 2.0, 0.04, True), atol=1e-12)
    assert sim.reference(1).tolist() == [0.0]
    assert np.allclose(sim.reference(5, f_Hz=12.49), _reference_by_hand(5, "sine", 12.49, 2.0, 0.04, True))
    with pytest.raises(ValueError, match=r"^f_Hz must be in \(0, 12\.5\) Hz for Ts = 0\.04 s, got 12\.5$"):
        sim.reference(5, f_Hz=12.5)
    with pytest.raises(ValueError, match=r"^kind must be 'sine', 'square' or 'as_printed', got 'saw'$"):
        sim.reference(5, "saw")


def _quantised(v, bits, fs=10.0):
    lsb = 2 * fs / 2 ** bits
    code = min(max(round(v / lsb) + 2 ** (bits - 1), 0), 2 ** bits - 1)
    return (code - 2 ** (bits - 1)) * lsb


def test_quantise_codes_range_and_scalars():
    from rgo import sim
    vals = [0.0, 0.004, 0.0025, 1.0, -1.0, 9.99, 10.0, -10.0, 12.0, -12.0, 3.14159]
    assert np.allclose(sim.quantise(vals), [_quantised(v, 12) for v in vals])
    assert np.allclose(sim.quantise(vals, 8, 5.0), [_quantised(v, 8, 5.0) for v in vals])
    assert sim.quantise(5.0, 1).tolist() == 0.0 and sim.quantise(-7.0, 1).tolist() == -10.0
    assert np.allclose(sim.quantise(np.array([1, -3])), [_quantised(1, 12), _quantised(-3, 12)])   # integers
    assert sim.quantise(float("inf")) == pytest.approx(2047 * 20 / 4096)
    assert sim.quantise(float("-inf")) == -10.0
    for v in vals:
        assert sim._quantise_scalar(v, 12) == sim.quantise(v).item() == pytest.approx(_quantised(v, 12))
        assert sim._quantise_scalar(v, 9) == pytest.approx(_quantised(v, 9))
    assert sim._quantise_scalar(float("inf"), 12) == pytest.approx(2047 * 20 / 4096)
    assert sim._quantise_scalar(float("-inf"), 10) == -10.0
    with pytest.raises(ValueError, match=r"^v holds NaN \(a converter reads a voltage; inf is clipped to its range\)$"):
        sim.quantise([1.0, float("nan")])
    with pytest.raises(TypeError, match=r"^v must be a voltage or an array of them, got None$"):
        sim.quantise(None)
    with pytest.raises(TypeError, match=r"^v must hold real numbers, got complex128 values$"):
        sim.quantise([1j])


def _loop_by_hand(A, B, F, G, ref, u_limit, adc_bits, dac_bits):
    """The Appendix A loop around A y = B u, written out with lists (the C program's variable names)."""
    q = (lambda v, b: _quantised(v, b) if b else v)
    ys, us = [0.0] * len(A), [0.0] * len(B)
    h = sum(G)
    yl = [q(ys[0], adc_bits)] * len(G)
    wl = [0.0] * len(F)
    u, Y, U, sat = 0.0, [], [], 0
    for r in ref:
        yl[0] = q(ys[0], adc_bits)
        e = h * r - sum(G[i] * yl[i] for i in range(len(G)))
        wl[0] = e - sum(F[i] * wl[i] for i in range(1, len(F)))
        u += wl[0]
        if abs(u) > u_limit:
            sat += 1
            u = min(max(u, -u_limit), u_limit)
        Y.append(yl[0])
        U.append(u)
        us = [q(u, dac_bits)] + us[:-1]
        ynew = -sum(A[i] * ys[i - 1] for i in range(1, len(A))) + sum(B[i] * us[i - 1] for i in range(1, len(B)))
        ys = [ynew] + ys[:-1]
        wl = [wl[0]] + wl[:-1]
        yl = [yl[0]] + yl[:-1]
    return np.array(Y), np.array(U), sat


def test_realtime_loop_against_the_loop_written_out():
    from rgo import sim
    A, B = [1.0, -1.2, 0.36], [0.0, 0.5, 0.3]
    F, G = [1.0, 0.4], [2.0, -1.5, 0.3]
    ref = np.r_[np.zeros(3), 4.0 * np.ones(20), -6.0 * np.ones(20)]
    for u_limit, adc, dac in ((10.0, 12, 12), (2.0, None, None), (1.5, 8, 10), (3.0, 12, None)):
        kw = {} if (u_limit, adc, dac) == (10.0, 12, 12) else {"u_limit": u_limit, "adc_bits": adc, "dac_bits": dac}
        r = sim.realtime_loop(sim.ARXPlant(A, B), F, G, ref, **kw)
        Y, U, sat = _loop_by_hand(A, B, F, G, ref, u_limit, adc, dac)
        assert np.allclose(r.y, Y, atol=1e-12) and np.allclose(r.u, U, atol=1e-12), (u_limit, adc, dac)
        assert r.saturated == sat and (sat > 1 or u_limit == 10.0)
        assert np.array_equal(r.ref, ref) and np.allclose(r.t, np.arange(ref.size) * 0.04)
    assert np.allclose(sim.realtime_loop(sim.ARXPlant(A, B), F, G, ref[:2], Ts=0.5).t, [0.0, 0.5])

    class OutputOnly:
        def output(self):
            return 0.0
    with pytest.raises(TypeError, match=r"^plant must have output\(\) and step\(u\) \(an ARXPlant or a FrictionLeg\), "
                                        r"got OutputOnly$"):
        sim.realtime_loop(OutputOnly(), F, G, ref)


# ------------------------------------------------------------------------------------------------ ident: typos
def test_digit_edits_of_a_short_number():
    from rgo import ident
    got = ident._digit_edits(-0.5, 1)
    want = [("sign flip", 0.5), ("digits 05 swapped", -5.0)]
    want += [(f"digit 0 -> {d}", -(d + 0.5)) for d in range(1, 10)]
    want += [(f"digit 5 -> {d}", -d / 10) for d in range(10) if d != 5]
    assert got == sorted(want)
    assert ("digit 0 -> 5", 5.0) in ident._digit_edits(0.0, 1)           # zero keeps a plus sign
    assert len(ident._digit_edits(0.1234)) == 1 + 4 + 5 * 9               # four decimals by default
    assert ("digits 11 swapped", 0.11) not in ident._digit_edits(0.11, 2)  # equal digits: no swap


def test_typo_candidates_finds_a_swapped_pair_and_names_its_coefficient():
    from rgo import ident
    A_true, B = np.real(np.poly([0.8, 0.7])), np.array([0.0, 0.1, 0.05])
    A = A_true.copy()
    A[2] = 0.65                                                    # printed 0.65 for 0.56
    names = ["a1", "a2", "b0", "b1", "b2"]
    t = ident.typo_candidates(A, B, [0.7, 0.8], 2.5, names=names, top=3)
    assert list(t.columns) == ["edit", "coefficient", "printed", "edited", "pole_mismatch", "dc_mismatch", "max_pole",
                               "dc_gain", "mismatch"]
    assert len(t) == 4 and len(ident.typo_candidates(A, B, [0.7, 0.8], 2.5)) == 6
    p = np.sort(np.abs(np.roots(A)))[::-1]
    first = t.iloc[0]
    assert first["edit"] == "as printed" and first["coefficient"] == "" and np.isnan(first["printed"])
    assert first["pole_mismatch"] == pytest.approx(np.max(np.abs(p - [0.8, 0.7]) / [0.8, 0.7]))
    assert first["dc_mismatch"] == pytest.approx(abs(B.sum() / A.sum() - 2.5) / 2.5)
    assert first["max_pole"] == pytest.approx(p[0]) and first["dc_gain"] == pytest.approx(B.sum() / A.sum())
    best = t.iloc[1]
    assert (best["edit"], best["coefficient"], best["printed"], best["edited"]) == ("digits 65 swapped", "a2", 0.65, 0.56)
    assert best["mismatch"] < 1e-9 and best["max_pole"] == pytest.approx(0.8) and best["dc_gain"] == pytest.approx(2.5)
    assert list(t["mismatch"].iloc[1:]) == sorted(t["mismatch"].iloc[1:])
    assert set(t["coefficient"].iloc[1:]) <= {"a1", "a2", "b1", "b2"}           # B's delay is never edited
    with pytest.raises(ValueError, match="^dc_gain_printed must be non-zero: the DC mismatch is relative to it$"):
        ident.typo_candidates(A, B, [0.7, 0.8], 0.0)
    with pytest.raises(ValueError, match=r"^names must be 5 strings, one per coefficient A\[1\]\.\.A\[2\], "
                                         r"B\[0\]\.\.B\[2\], got \['x'\]$"):
        ident.typo_candidates(A, B, [0.7, 0.8], 2.5, names=["x"])
    # a printed pole magnitude of 0 is compared absolutely (against 1e-3), not divided by zero
    t0 = ident.typo_candidates([1.0, -0.5], [0.0, 0.5], [0.0], 1.0, top=1)
    assert t0.iloc[0]["pole_mismatch"] == pytest.approx(0.5 / 1e-3)


# ------------------------------------------------------------------------------------------------ ident: fits, scans
def test_fit_percent_by_hand():
    from rgo import ident
    y, yhat = np.array([3.0, 5.0, 4.0, 8.0]), np.array([3.5, 4.5, 4.0, 7.0])
    want = 100 * (1 - np.sqrt(0.25 + 0.25 + 0 + 1) / np.sqrt(4 + 0 + 1 + 9))
    assert ident.fit_percent(y, yhat) == pytest.approx(want)
    assert ident.fit_percent([1.0, 3.0], [1.0, 3.0]) == 100.0
    with pytest.raises(ValueError, match="^y is constant: the fit is measured against its variation$"):
        ident.fit_percent([2.0, 2.0], [1.0, 3.0])


def test_order_scan_and_selection():
    from rgo import ident
    rng = np.random.default_rng(4)
    u = ident.prbs(400, seed=3)
    y = ident.simulate([1.0, -0.6], [0.0, 0.0, 0.8], u) + 0.01 * rng.normal(size=400)
    ue, ye, uv, yv = u[:200], y[:200], u[200:], y[200:]
    scan = ident.order_scan(ue, ye, uv, yv, na_range=range(1, 3), nb_range=range(1, 3), nk_range=range(1, 3), Ts=0.04)
    assert list(scan.columns) == ["na", "nb", "nk", "n_params", "loss_est", "loss_val", "fpe", "aic"]
    assert len(scan) == 8 and list(scan.index) == list(range(8))
    assert list(scan["n_params"]) == list(scan["na"] + scan["nb"])
    order = sorted(zip(scan["loss_val"], scan["n_params"]))
    assert list(zip(scan["loss_val"], scan["n_params"])) == order
    for r in scan.itertuples():
        m = ident.arx(ue, ye, r.na, r.nb, r.nk, 0.04)
        Phi, Y = ident.regressors(uv, yv, r.na, r.nb, r.nk)
        e = Y - Phi @ m.theta
        assert r.loss_est == pytest.approx(m.loss) and r.loss_val == pytest.approx(np.mean(e ** 2))
        d, N = r.na + r.nb, m.n                        # FPE and AIC of the estimation fit, Akaike's formulas here
        assert r.fpe == pytest.approx(m.loss * (N + d) / (N - d)) and r.aic == pytest.approx(N * np.log(m.loss) + 2 * d)
    # the tolerance: within 5 % of the best by default, inclusive; the fewest parameters win, then the lower loss
    import pandas as pd
    s = pd.DataFrame({"na": [2, 1, 1], "nb": [2, 1, 2], "nk": [1, 1, 1], "n_params": [4, 2, 3],
                      "loss_val": [1.0, 1.05, 1.04]})
    assert ident.select_structure(s) == (1, 1, 1)
    assert ident.select_structure(s, tolerance=0.045) == (1, 2, 1)
    assert ident.select_structure(s, tolerance=0.0) == (2, 2, 1)


def test_rounding_study_against_draws_by_hand():
    from rgo import ident
    A, B = np.array([1.0, -1.5, 0.56]), np.array([0.0, 0.5, 0.0, 0.2])
    n, h = 40, 5e-4
    got = ident.rounding_study(A, B, half_ulp=h, n=n, seed=9)
    rng = np.random.default_rng(9)
    dA = rng.uniform(-h, h, (n, 2))
    dB = rng.uniform(-h, h, (n, 2))
    assert list(got.columns) == ["max_pole", "dc_gain", "zero0", "zero1"] and len(got) == n
    for k in range(n):
        a = np.r_[1.0, A[1:] + dA[k]]
        b = np.array([0.0, 0.5 + dB[k, 0], 0.0, 0.2 + dB[k, 1]])
        assert got["max_pole"][k] == pytest.approx(np.abs(np.roots(a)).max(), rel=1e-12)
        assert got["dc_gain"][k] == pytest.approx(b.sum() / a.sum(), rel=1e-12)
        z = np.sort(np.abs(np.roots(b[1:])))[::-1]
        assert [got["zero0"][k], got["zero1"][k]] == pytest.approx(list(z), rel=1e-12)
    d = ident.rounding_study(A, [0.0, 0.5, 0.2])
    assert len(d) == 20000 and list(d.columns) == ["max_pole", "dc_gain", "zero0"]
    rng = np.random.default_rng(0)
    dA = rng.uniform(-5e-5, 5e-5, (20000, 2))
    assert d["max_pole"][:5].tolist() == pytest.approx([np.abs(np.roots(np.r_[1.0, A[1:] + x])).max() for x in dA[:5]])
    assert list(ident.rounding_study(A, [0.0, 0.5], n=3).columns) == ["max_pole", "dc_gain"]   # one coefficient: no zero
    with pytest.raises(ValueError, match=r"^A must have at least one coefficient after its leading 1 \(a pole to "
                                         r"perturb\)$"):
        ident.rounding_study([1.0], B)


def test_dc_gain_refuses_an_integrator_by_name():
    from rgo import ident
    assert ident.dc_gain([1.0, -0.5], [0.0, 1.0]) == pytest.approx(2.0)
    with pytest.raises(ValueError, match=r"^A\(1\) = 0, zero to rounding: the model has a pole at z = 1 \(an "
                                         r"integrator\), no finite DC gain$"):
        ident.dc_gain([1.0, -1.0], [0.0, 1.0])


# ------------------------------------------------------------------------------------------------ robust: stacks
def test_stacked_characteristic_normalises_and_drops_shared_zero_columns():
    from rgo import robust
    A = np.array([[1.0, -0.5], [1.0, -0.2]])
    B = np.array([[0.3, 0.1], [0.2, 0.4]])                 # a direct term: the leading coefficient is not 1
    F, G = [1.0, 0.0], [0.5, 0.0]
    c = robust._stacked_characteristic(A, B, F, G)
    for i in range(2):
        want = np.polymul(np.convolve(A[i], [1.0, -1.0]), F)
        want = np.pad(want, (0, 1)) if want.size < 4 else want
        want = np.r_[want[:4]] + np.pad(np.convolve(B[i], G), (0, 1))[:4]
        want = np.trim_zeros(want, "b")
        assert np.allclose(c[i, : want.size], want / want[0]), i
    assert c.shape[1] == 3                                # z^-3 is zero for both plants: dropped
    assert np.allclose(c[:, 0], 1.0)
    with pytest.raises(ValueError, match=r"^A_stack and B_stack must have the same number of rows, got 2 and 1$"):
        robust._stacked_characteristic(A, B[:1], F, G)
    with pytest.raises(ValueError, match=r"^every A in A_stack must be monic$"):
        robust._stacked_characteristic(2 * A, B, F, G)


def _stable_by_roots(theta_draws, na, nk, F, G):
    """Stable fraction and median largest root of (A (1 - z^-1)) F + B G over the draws, from the eigenvalues of
    stacked companion matrices (numpy.linalg.eigvals on all draws at once)."""
    n = theta_draws.shape[0]
    A = np.column_stack([np.ones(n), theta_draws[:, :na]])
    B = np.column_stack([np.zeros((n, nk)), theta_draws[:, na:]])
    rows = [np.polyadd(np.convolve(np.convolve(a, [1.0, -1.0]), F)[::-1], np.convolve(b, G)[::-1])[::-1]
            for a, b in zip(A, B)]
    m = max(r.size for r in rows)
    c = np.array([np.pad(r, (0, m - r.size)) for r in rows])
    c = c[:, : np.flatnonzero(np.abs(c).max(axis=0) > 0)[-1] + 1] / c[:, :1]
    k = c.shape[1] - 1
    comp = np.zeros((n, k, k))
    comp[:, 0, :] = -c[:, 1:]
    comp[:, np.arange(1, k), np.arange(k - 1)] = 1.0
    r = np.abs(np.linalg.eigvals(comp)).max(axis=1)
    return np.mean(r < 1), np.median(r)


def test_monte_carlo_against_draws_judged_by_their_roots():
    from rgo import robust
    theta = np.array([-1.2, 0.3, 0.05, -0.02, 0.4, 0.2])              # na = 4 a's, then the b's (nk = 2)
    cov = np.diag([4e-3, 3e-3, 1e-3, 1e-3, 2e-3, 2e-3])
    Ai = np.convolve(np.r_[1.0, theta[:4]], [1.0, -1.0])
    F, G = design.diophantine(Ai, np.r_[0.0, 0.0, theta[4:]], design.poly_from_roots([0.8, 0.7, 0.6, 0.5, 0.3, 0.2]))
    t = robust.monte_carlo(theta, cov, {"c": (F, G)}, na=4, nk=2, integral=True)
    assert list(t.columns) == ["controller", "stable_fraction"] and t["controller"].tolist() == ["c"]
    draws = np.random.default_rng(0).multivariate_normal(theta, cov, size=10000, method="eigh")
    frac, med = _stable_by_roots(draws, 4, 2, F, G)
    assert 0.05 < frac < 0.95 and t["stable_fraction"][0] == pytest.approx(frac)
    t = robust.monte_carlo(theta[1:], cov[1:, 1:], {"c": (F, G, None)}, n=300, seed=5, na=3, nk=1, integral=True,
                           max_roots=True)
    draws = np.random.default_rng(5).multivariate_normal(theta[1:], cov[1:, 1:], size=300, method="eigh")
    frac, med = _stable_by_roots(draws, 3, 1, F, G)
    assert list(t.columns) == ["controller", "stable_fraction", "median_max_root"]
    assert t["stable_fraction"][0] == pytest.approx(frac) and t["median_max_root"][0] == pytest.approx(med)
    assert robust.monte_carlo(theta, cov, {"c": (F, G)}, n=1, na=4, nk=2, integral=True)["stable_fraction"][0] in (0.0, 1.0)
    assert robust.monte_carlo(theta, cov, {"c": (F, G)}, n=5, na=0, nk=1, integral=True)["stable_fraction"].size == 1
    with pytest.raises(ValueError, match=r"^na = 6 leaves no b parameter in theta \(of 6\)$"):
        robust.monte_carlo(theta, cov, {"c": (F, G)}, na=6, nk=2, integral=True)
    for bad in (np.diag([1.0, 1, 1, 1, 1, -1e-3]), np.triu(np.ones((6, 6)))):
        with pytest.raises(ValueError, match=r"^cov must be a symmetric positive semi-definite covariance matrix$"):
            robust.monte_carlo(theta, bad, {"c": (F, G)}, na=4, nk=2, integral=True)
    robust.monte_carlo(theta, np.diag([1.0, 1, 1, 1, 1, -1e-13]), {"c": (F, G)}, n=2, na=4, nk=2,
                       integral=True)   # rounding: accepted


def test_controller_by_order():
    from rgo import robust
    C = robust.thesis_design()[3]
    for order, key in (("min", "min"), ("minimal", "min"), (0, "np0"), (np.int64(7), "np7")):
        got = robust.controller(order)
        assert len(got) == len(C[key]) and all(np.array_equal(a, b) for a, b in zip(got, C[key])), order
    for bad in (True, 8, -1, "np3", 1.0):
        with pytest.raises(ValueError, match=r"^no controller of order n_p = .*: Tables 6\.1-6\.3 have the minimal "
                                             r"order \('min'\) and n_p = 0\.\.7$"):
            robust.controller(bad)


def test_bandwidth_of_a_callable_with_a_pole_at_one_is_refused_without_a_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=r"G's DC gain G\(1\) = .* is not finite"):
            design.bandwidth_Hz(lambda z: 1.0 / (1.0 - 1.0 / np.complex128(z)), 0.04)


def test_vanishes_at_one_to_the_rounding_of_the_sum():
    eps = np.finfo(float).eps
    assert poly.vanishes_at_one([0.0]) and poly.vanishes_at_one([0.0, 0.0])          # exactly zero
    assert poly.vanishes_at_one([1.0, -1.0 + 12 * eps])          # |p(1)| = 12 eps <= 4 * 2 * eps * (2 - 12 eps)
    assert not poly.vanishes_at_one([1.0, -1.0 + 18 * eps])      # 18 eps > 16 eps
    assert poly.vanishes_at_one(1024 * np.array([1.0, -1.0 + 12 * eps]))                # relative to the size
    assert not poly.vanishes_at_one([1e-20, 1e-20])


def test_to_tf_pads_both_to_one_length_in_z():
    g = poly.to_tf([0.0, 0.5], [1.0, -0.5, 0.06], 0.1)
    h = poly.to_tf([0.0, 0.2, 0.1], [1.0, 0.0], 1.0)             # den[1] = 0 is fine
    assert g.dt == 0.1 and h.dt == 1.0
    for z in (0.3 + 0.4j, -2.0, 1.5j):
        assert complex(g(z)) == pytest.approx(0.5 / z / (1 - 0.5 / z + 0.06 / z ** 2))
        assert complex(h(z)) == pytest.approx(0.2 / z + 0.1 / z ** 2)
    with pytest.raises(ValueError, match=r"^den must have a non-zero first coefficient den\[0\] \(ascending powers of "
                                         r"z\^-1\): with den\[0\] = 0 the ratio is not causal$"):
        poly.to_tf([1.0], [0.0, 1.0], 1.0)


# ------------------------------------------------------------------------------------------------ ident: PRBS
def test_prbs_is_a_maximum_length_sequence_of_the_smallest_register_that_holds_it():
    from rgo import ident
    for r in (6, 7, 8):
        period = 2 ** r - 1
        x = ident.prbs(2 * period, register=r, seed=3)
        assert np.array_equal(x[:period], x[period:])              # periodic, period 2^r - 1
        assert x[:period].sum() == 1                                # 2^(r-1) ones, 2^(r-1) - 1 minus ones
        for lag in (1, 2, 5, period // 2):                          # two-valued autocorrelation of an m-sequence
            assert x[:period] @ np.roll(x[:period], lag) == -1, (r, lag)
    for n, r in ((10, 6), (63, 6), (64, 7), (127, 7), (128, 8), (300, 9)):
        assert np.array_equal(ident.prbs(n), ident.prbs(2 ** r - 1, register=r)[:n]), n
    # the clock holds each bit for `clock` samples; the amplitude scales; the default seed is 0
    assert np.array_equal(ident.prbs(12, amplitude=2.5, clock=3), np.repeat(2.5 * ident.prbs(4, register=6), 3))
    assert np.array_equal(ident.prbs(20), ident.prbs(20, seed=0)) and not np.array_equal(ident.prbs(20),
                                                                                         ident.prbs(20, seed=1))
    assert np.array_equal(ident.prbs(20, clock=1), ident.prbs(20))
    assert ident.prbs(1).size == 1 and set(ident.prbs(50)) == {-1.0, 1.0}
    with pytest.raises(ValueError, match=r"^register must be one of \[2, 3, 4, .*18\], got 19$"):
        ident.prbs(10, register=19)


def test_prbs_from_a_seed_whose_register_starts_at_zero():
    from rgo import ident
    # a seed whose first draw of the register is all zeros: the register is started at 1 0 0 ... instead
    seed = next(s for s in range(10_000) if not np.random.default_rng(s).integers(0, 2, 2).any())
    x = ident.prbs(6, register=2, seed=seed)                     # register 2: period 3, state (1, 0) first
    assert x.tolist() == [-1.0, 1.0, 1.0, -1.0, 1.0, 1.0]


# ------------------------------------------------------------------------------------------------ robust: margins
def test_margins_without_crossings_and_of_an_unstable_closed_loop():
    from rgo import robust
    m = robust.margins(control.tf([0.5, 0.0], [1.0, -0.5], 1.0))          # 0.5 z / (z - 0.5): L never real negative
    assert m["gm_dB"] == [] and m["gain_margin_dB"] == float("inf") and np.isnan(m["gain_margin_f_Hz"])
    m = robust.margins(control.tf([0.85], [1.0, -0.1], 1.0))                # |L| < 1 everywhere
    assert m["pm_deg"] == [] and m["phase_margin_deg"] == float("inf") and np.isnan(m["phase_margin_f_Hz"])
    assert m["delay_margin_s"] == float("inf") and m["delay_margin_samples"] == float("inf")
    m = robust.margins(control.tf([3.0], [1.0, -1.0, 0.0], 0.5))            # 3 / (z (z - 1)): Z = 2
    for k in ("gain_margin_dB", "gain_margin_f_Hz", "phase_margin_deg", "phase_margin_f_Hz", "delay_margin_s",
              "delay_margin_samples"):
        assert np.isnan(m[k]), k
    assert m["gm_dB"] == [pytest.approx(-20 * np.log10(3.0))]             # the crossings themselves are kept
    assert m["note"] == ("the closed loop is unstable (2 roots outside the unit circle, by the Nyquist count): gain, "
                         "phase and delay margins mean nothing here")
    m = robust.margins(control.tf([0.5, -0.25], [1.0, -1.3, 0.0], 1.0))     # 0.5 (z - 0.5) / (z (z - 1.3)): Z = 1
    assert m["note"].startswith("the closed loop is unstable (1 root outside the unit circle")


def test_the_note_of_an_open_loop_unstable_loop_counts_its_poles():
    from rgo import robust
    m = robust.margins(control.tf([1.0], [1.0, -1.5], 1.0))
    assert m["note"] == ("open-loop unstable (1 pole outside the unit circle), closed loop stable: the Nyquist curve "
                         "encircles -1 1 time counter-clockwise; each margin is the change that destabilises it "
                         "(gain_increase_dB and gain_reduction_dB: a larger and a smaller gain)")
    # two unstable poles, stabilised: 2 poles, 2 times
    L = control.tf(np.r_[0.0, 2.9, -1.2], np.real(np.poly([1.2, 1.1])), 1.0)
    m = robust.margins(L)
    if m["closed_loop_stable"]:
        assert "(2 poles outside the unit circle)" in m["note"] and "encircles -1 2 times" in m["note"]
    else:
        pytest.fail(f"the two-pole loop is unstable: {m['note']}")


def test_margins_take_the_smallest_phase_margin_over_every_gain_crossing():
    from rgo import robust
    L = control.tf([0.3787, -0.2227], [1.0, -0.3095, 0.2257, -0.5167, 0.0677, 0.0393], 0.04)
    m = robust.margins(L)
    assert len(m["pm_deg"]) == 2 and abs(m["pm_deg"][1]) < abs(m["pm_deg"][0])
    assert (m["phase_margin_deg"], m["phase_margin_f_Hz"]) == (m["pm_deg"][1], m["pm_f_Hz"][1])
    assert (m["gain_margin_dB"], m["gain_margin_f_Hz"]) == (m["gm_dB"][1], m["gm_f_Hz"][1])
    # a phase margin just past 180 deg is wrapped to just past -180 (the same angle)
    m = robust.margins(control.tf([-1.0001], [1.0, -2.0], 1.0))
    w = complex(control.tf([-1.0001], [1.0, -2.0], 1.0)(np.exp(2j * np.pi * m["pm_f_Hz"][0])))
    assert m["pm_deg"][0] == pytest.approx(np.degrees(np.angle(w)) + 180 - 360) and m["pm_deg"][0] < -179


def test_crossings_of_a_zero_loop_and_the_refusals_of_a_loop():
    from rgo import robust
    assert robust.crossings(control.tf([0.0], [1.0, -0.5], 1.0)) == {"phase": [], "phase_direction": [], "gain": []}
    with pytest.raises(ValueError, match=r"^L must be a discrete-time python-control TransferFunction$"):
        robust.margins(control.tf([1.0], [1.0, -0.5], None))
    # ill-posed to 1e-12 relative to d[0]: n[0] = -d[0] (1 - 1e-13) is; -d[0] (1 - 1e-11) is not
    d = np.array([1000.0, 1e-3, 0.5])
    with pytest.raises(ValueError, match=r"^the loop is ill-posed: L -> -1 as z -> infinity, so the closed loop 1 / "
                                         r"\(1 \+ L\) is not proper$"):
        robust.margins(control.tf([-1000.0 * (1 - 1e-13), 0.3, 0.0], d, 1.0))
    robust.crossings(control.tf([-1000.0 * (1 - 1e-11), 0.3, 0.0], d, 1.0))
    with pytest.raises(ValueError, match=r"^L is not proper \(more zeros than poles in z\): it has no frequency response "
                                         r"to take margins of$"):
        robust.margins(control.tf([1.0, 0.0, 0.0], [1.0, -0.5], 1.0))
    with pytest.raises(ValueError, match=r"^L is real at every frequency \(a constant gain\?\): its Nyquist curve lies "
                                         r"on the real axis, so it has no phase crossings to take margins at$"):
        robust.margins(control.tf([-2.0, 0.0], [1.0, 0.0], 1.0))
    with pytest.raises(ValueError, match=r"^\|L\| = 1 at every frequency \(an all-pass loop\): every frequency is a "
                                         r"gain crossing$"):
        robust.margins(control.tf([0.0, -1.0], [1.0, 0.0], 1.0))


def test_merge_keeps_equal_angles_in_order_and_merges_below_its_tolerance_only():
    from rgo import robust
    assert robust._merge([(0.1, 1j, 1), (0.1, 2j, -1)]) == [(0.1, 1j, 0)]        # a tie: complex values not compared
    assert robust._merge([(0.0, 1, 1), (1e-7, 2, 1)]) == [(0.0, 1, 1), (1e-7, 2, 1)]     # exactly tol apart: two


def test_schur_cohn_a_root_on_the_circle_is_not_stable():
    from rgo import robust
    assert robust.schur_cohn_stable([[1.0, -1.0], [1.0, -0.5]]).tolist() == [False, True]
    assert robust.schur_cohn_stable([[1.0, 0.0, 1.0], [1.0, 0.0, 0.25]]).tolist() == [False, True]
    # a row found unstable early stays unstable whatever the later steps give
    assert robust.schur_cohn_stable([[1.0, 0.0, 2.0], [1.0, -2.5, 1.0]]).tolist() == [False, False]


def test_stacked_stability_of_one_plant_given_as_1d_arrays():
    from rgo import robust
    A, B = [1.0, -0.5], [0.0, 1.0]
    F, G = design.diophantine(np.convolve(A, [1.0, -1.0]), B, [1.0, -0.6, 0.08])
    assert robust.stacked_stable(A, B, F, G).tolist() == [True]
    assert robust.stacked_max_roots(A, B, F, G) == pytest.approx([0.4])


def test_monte_carlo_accepts_a_covariance_negative_by_rounding_only():
    from rgo import robust
    theta = np.array([-0.5, 1.0])
    F, G = design.diophantine([1.0, -1.5, 0.5], [0.0, 1.0], [1.0, -0.6, 0.08])
    ok = robust.monte_carlo(theta, np.diag([1e-4, -4e-13]), {"c": (F, G)}, n=3, na=1, nk=1, integral=True)
    assert ok["stable_fraction"].tolist() == [1.0]


def test_a_non_monic_design_plant_is_refused_even_with_a_root_at_one():
    with pytest.raises(ValueError, match=r"^Ai must be monic \(Ai\[0\] == 1\), got Ai\[0\] = 2.0$"):
        design.without_integrator([2.0, -2.0])
    with pytest.raises(ValueError, match=r"^A must be monic \(A\[0\] == 1\), got A\[0\] = 2.0$"):
        design.loop_polynomials([2.0, -2.0], [0.0, 1.0], [1.0], [0.5], integral=True)
    with pytest.raises(ValueError, match=r"^A must be monic"):
        design.diophantine([2.0, -1.0], [0.0, 1.0], [1.0, -0.5])
    with pytest.raises(ValueError, match=r"^F must be monic \(F\[0\] == 1\), got F\[0\] = 2.0$"):
        design.export_controller([2.0, 0.5], [1.0], Path(tempfile.gettempdir()) / "rgo-details" / "c.json")


# ------------------------------------------------------------------------------------------------ more boundaries
def test_more_boundaries_of_ident():
    from rgo import ident
    with pytest.raises(ValueError, match=r"^y must be a 1-D array with at least 2 elements"):
        ident.fit_percent([1.0], [1.0, 2.0])
    with pytest.raises(ValueError, match=r"^yhat must be a 1-D array with at least 2 elements"):
        ident.fit_percent([1.0, 2.0], [1.0])
    # a gain exactly 1 at a grid point that falls after it crosses there; a gain that rises through 1 first
    assert ident.gain_crossing([1.0, -0.5], [0.0, 0.5], 0.04, [0.0, 1.0, 2.0])[1] == 0.0
    A = np.real(np.poly([0.9 * np.exp(0.5j), 0.9 * np.exp(-0.5j)]))
    B = np.array([0.0, 0.5 * A.sum()])                          # DC gain 0.5, a resonance near 0.5 rad above 1
    f = np.linspace(0.0, 12.5, 2001)
    mag, fc = ident.gain_crossing(A, B, 0.04, f)
    m = np.abs(0.5 * A.sum() * np.exp(-1j * 2 * np.pi * f * 0.04) / np.polyval(A[::-1], np.exp(-1j * 2 * np.pi * f * 0.04)))
    assert m[0] < 1 and m.max() > 1
    k = np.flatnonzero((m[:-1] >= 1) & (m[1:] < 1))[0]
    assert fc == f[k] and np.allclose(mag, m)
    # max_lag 1 is the least; a longer shortest structure
    u = ident.prbs(100, seed=1)
    y = ident.simulate([1.0, -0.5], [0.0, 1.0], u) + 0.01 * np.random.default_rng(2).normal(size=100)
    assert ident.residual_test(ident.arx(u, y, 1, 1, 1, 0.04), u, y, max_lag=1).lags.tolist() == [0, 1]


def test_more_of_rounding_study_and_the_selection():
    import pandas as pd

    from rgo import ident
    A, B = np.array([1.0, -1.5, 0.56]), np.array([0.0, 0.5, 0.4, 0.06, 0.0])   # a trailing zero: no zero at 0
    got = ident.rounding_study(A, B, half_ulp=1e-3, n=1, seed=4)
    assert list(got.columns) == ["max_pole", "dc_gain", "zero0", "zero1"] and len(got) == 1
    rng = np.random.default_rng(4)
    rng.uniform(-1e-3, 1e-3, (1, 2))                            # the draw of A comes first
    dB = rng.uniform(-1e-3, 1e-3, (1, 3))
    z = np.sort(np.abs(np.roots(B[1:4] + dB[0])))[::-1]
    assert [got["zero0"][0], got["zero1"][0]] == pytest.approx(list(z)) and z[0] > z[1]
    with pytest.raises(ValueError, match=r"^B must have a non-zero coefficient \(a gain to perturb\)$"):
        ident.rounding_study(A, [0.0, 0.0])
    s = pd.DataFrame({"na": [2, 1, 1, 1], "nb": [2, 1, 2, 0], "nk": [1, 1, 1, 1], "n_params": [4, 2, 3, 1],
                      "loss_val": [1.0, 1.05, 1.04, 1.5]})
    assert ident.select_structure(s) == (1, 1, 1)               # n_params 1 is 50 % worse: out


def test_typo_candidates_edits_every_coefficient_and_ranks_them_all():
    from rgo import ident
    A, B = np.real(np.poly([0.8, 0.7])), np.array([0.0, 0.1, 0.05])
    A[2] = 0.65
    n_edits = sum(len(ident._digit_edits(v)) for v in (A[1], A[2], B[1], B[2]))
    t = ident.typo_candidates(A, B, [0.7, 0.8], 2.5, top=10 ** 6)
    assert len(t) == 1 + n_edits
    assert set(t["coefficient"].iloc[1:]) == {"A[1]", "A[2]", "B[1]", "B[2]"}


def test_prbs_from_a_known_register_state():
    from rgo import ident
    # a seed whose register of 3 starts 1 0 0; taps (3, 2): the output is the last stage, fed back from stages 3, 2
    seed = next(s for s in range(10_000) if np.random.default_rng(s).integers(0, 2, 3).tolist() == [1, 0, 0])
    assert ident.prbs(7, register=3, seed=seed).tolist() == [-1.0, -1.0, 1.0, -1.0, 1.0, 1.0, 1.0]


def test_more_boundaries_of_sim():
    from rgo import sim
    assert sim._quantise_scalar(float("inf"), 9) == sim.quantise(float("inf"), 9) == pytest.approx(255 * 20 / 512)
    with pytest.raises(TypeError, match=r"^v must be a voltage or an array of them, got \[\[1\.0, 2\.0\], \[3\.0\]\]$"):
        sim.quantise([[1.0, 2.0], [3.0]])
    # u exactly at the limit is not clipped: not counted as saturated
    r = sim.realtime_loop(sim.ARXPlant([1.0, -0.5], [0.0, 0.1]), [1.0], [2.0], [5.0, 0.0], adc_bits=None, dac_bits=None)
    assert r.u[0] == 10.0 and r.saturated == 0


def test_a_friction_leg_that_sticks_again_after_moving():
    from rgo import sim
    A, B = [1.0, -1.2, 0.36], [0.0, 0.05, 0.03]
    us = [2.0, 2.0, 2.0] + [0.0] * 40 + [0.3, 0.3, 0.45, 0.0]
    for rest in (1e-3, 0.02):
        leg = sim.FrictionLeg(np.array(A), np.array(B), rest_V=rest)
        got = [leg.step(u) for u in us]
        want, held = _friction_reference(A, B, us, 0.15, 0.4, rest, 10.0)
        assert held[3:].count(True) > 0 and np.allclose(got, want, atol=1e-15) and leg.held == held, rest


def test_monte_carlo_takes_controllers_as_designed_integral_or_not():
    """Issue 44: an integral=False design, a design with the integrator, and (F, G) tuples with ``integral`` said,
    each judged on the same draws by the roots of A R + B S computed here plant by plant with numpy.roots."""
    from rgo import robust, rst
    theta, cov = np.array([-1.5, 0.7, 0.5, 0.3]), np.diag([0.04] * 4)                  # ARX(2, 2, 1)
    A, B = np.r_[1.0, theta[:2]], np.r_[0.0, theta[2:]]
    roots = [0.5, 0.4, 0.3, 0.2]
    K0 = rst.rst_design((A, B), roots[:3], integral=False, Ts=0.1)
    K1 = rst.rst_design((A, B), roots, integral=True, Ts=0.1)
    draws = np.random.default_rng(3).multivariate_normal(theta, cov, size=400, method="eigh")

    def by_roots(R, S):
        # A R + B S in ascending powers of z^-1: its coefficients are the z-polynomial's, highest power first
        c = [np.polyadd(np.convolve(np.r_[1.0, d[:2]], R)[::-1], np.convolve(np.r_[0.0, d[2:]], S)[::-1])[::-1]
             for d in draws]
        return np.mean([np.abs(np.roots(p)).max() < 1 for p in c])
    t = robust.monte_carlo(theta, cov, {"P": K0, "PI": K1}, n=400, seed=3, na=2, nk=1)
    assert t.stable_fraction.tolist() == pytest.approx([by_roots(K0.R, K0.S), by_roots(K1.R, K1.S)])
    assert 0.5 < t.stable_fraction[0] < 1 and 0.5 < t.stable_fraction[1] < 1     # the draws reach instability
    as_tuples = robust.monte_carlo(theta, cov, {"P": (K0.R, K0.S), "PI": (K1.F, K1.G)}, n=400, seed=3, na=2, nk=1,
                                   integral=False)
    assert as_tuples.stable_fraction[0] == t.stable_fraction[0]
    assert as_tuples.stable_fraction[1] == pytest.approx(by_roots(K1.F, K1.G))
    with_integrator = robust.monte_carlo(theta, cov, {"PI": (K1.F, K1.G)}, n=400, seed=3, na=2, nk=1, integral=True)
    assert with_integrator.stable_fraction[0] == t.stable_fraction[1]
    with pytest.raises(ValueError, match="^integral must be True or False where a controller is given as"):
        robust.monte_carlo(theta, cov, {"PI": (K1.F, K1.G)}, n=4, na=2, nk=1)
    with pytest.raises(TypeError, match="^controllers must be a dict"):
        robust.monte_carlo(theta, cov, [K1], n=4, na=2, nk=1)
