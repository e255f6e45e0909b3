"""Margins of discrete loops against an independent computation, crossing by crossing, on random loops.

rgo.robust finds the crossings as the real roots of Chebyshev series (algebra on the coefficients). The reference
here shares none of that: it evaluates L(e^(j theta)) directly (numpy.polyval of the transfer function's own
numerator and denominator) on a dense grid, finds every sign change of Im L / |L| and of log |L| and every dip of
either that touches zero between grid points, and refines each with scipy's brentq; the modulus margin is the grid's
minimum of |1 + L| refined by a bounded search around every local minimum that could hold it; the Nyquist verdict
is checked against the closed-loop roots (numpy.roots of the numerator plus the denominator).

The loops: the explorer's whole space (Table 5.3 models 1-5, three real roots and a pair, n_p -1 ... 7), designs
for random plants (stable and unstable, with and without the integrator) and raw random loops whose closed loop may
be unstable. 1,020 passing examples in all, derandomized under the stable profile (the same loops on every run;
make test-deep draws ten times as many, afresh: tests/conftest.py).
"""
import cmath
import copy
import warnings

import control
import numpy as np
import pytest
from conftest import examples
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq, minimize_scalar

from rgo import design, robust
from rgo.course import explore

SETTINGS = settings(suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
GRID = 6000


# ------------------------------------------------------------------------------------------------ the reference
def _evaluator(L):
    """theta -> L(e^(j theta)), from the transfer function's own numerator and denominator (numpy.polyval on arrays;
    for one theta, as brentq asks, the same sums in plain complex arithmetic, which is ten times faster there)."""
    num = np.atleast_1d(np.asarray(L.num[0][0], dtype=float))
    den = np.atleast_1d(np.asarray(L.den[0][0], dtype=float))
    cn, cd = num.tolist(), den.tolist()

    def horner(coeffs, z):
        acc = 0j
        for c in coeffs:
            acc = acc * z + c
        return np.complex128(acc)

    def ev(th):
        if np.ndim(th):
            z = np.exp(1j * np.asarray(th))
            return np.polyval(num, z) / np.polyval(den, z)
        z = cmath.exp(1j * th)
        return horner(cn, z) / horner(cd, z)
    return ev


def _zeros(f, th):
    """Every zero of f on the grid th: sign changes, and pairs hidden between grid points (a dip that crosses)."""
    v = f(th)
    out = [brentq(f, th[k], th[k + 1], xtol=1e-15) for k in np.flatnonzero(v[:-1] * v[1:] < 0)]
    a = np.abs(v)
    for k in np.flatnonzero((a[1:-1] < a[:-2]) & (a[1:-1] < a[2:]) & (v[:-2] * v[2:] > 0) & (v[:-2] * v[1:-1] > 0)):
        s = np.sign(v[k + 1])
        r = minimize_scalar(lambda t, s=s: s * f(t), bounds=(th[k], th[k + 2]), method="bounded", options={"xatol": 1e-14})
        if s * f(r.x) < 0:                               # the dip crosses zero: two zeros either side of it
            out += [brentq(f, th[k], r.x, xtol=1e-15), brentq(f, r.x, th[k + 2], xtol=1e-15)]
    return np.sort(np.asarray(out))


def reference(L):
    """Phase crossings (f, L), gain crossings (f, L) and the modulus margin of L, from L evaluated directly."""
    Ts, ev = L.dt, _evaluator(L)
    th = np.unique(np.r_[np.geomspace(1e-7, 1e-2, 400), np.linspace(1e-2, np.pi - 1e-9, GRID)])
    with np.errstate(all="ignore"):
        phase = [t for t in _zeros(lambda t: np.imag(ev(t)) / np.abs(ev(t)), th)
                 if 1e-9 < abs(ev(t)) < 1e9 and ev(t).real < 0]
        for t in (0.0, np.pi):                           # L is real at theta = 0 and pi
            v = ev(t)
            if np.isfinite(v) and v.real < 0 and 1e-9 < abs(v) < 1e9:      # not at a pole (the integrator)
                phase.append(t)
        gain = [t for t in _zeros(lambda t: np.log(np.abs(ev(t))), th) if abs(abs(ev(t)) - 1) < 1e-9]
        dist = np.abs(1 + ev(th))
        lows = np.flatnonzero(np.r_[True, dist[1:-1] <= np.minimum(dist[:-2], dist[2:]), True])
        # refined from the lowest up: a local minimum of the grid whose bracket cannot hold a value below the best
        # found so far is passed over (between grid points |1 + L| falls at most by its steepest step between
        # neighbours, taken twice); refining every one cost the random loops 7 s of their 10
        slack = 2 * float(np.max(np.abs(np.diff(dist))))
        mm = min(float(dist.min()), float(abs(1 + ev(np.pi))))
        for k in lows[np.argsort(dist[lows], kind="stable")]:
            if dist[k] - slack > mm:
                break
            bracket = (th[max(k - 1, 0)], th[min(k + 1, th.size - 1)])
            mm = min(mm, minimize_scalar(lambda t: abs(1 + ev(t)), bounds=bracket, method="bounded",
                                         options={"xatol": 1e-13}).fun)
    f = lambda t: t / (2 * np.pi * Ts)
    return ([(f(t), ev(t)) for t in sorted(phase)], [(f(t), ev(t)) for t in sorted(gain)], mm)


def _merged(points, tol=1e-9):
    """Drop a crossing found twice (two sign changes closer than tol apart are one crossing of the reference)."""
    out = []
    for f, v in points:
        if not out or abs(f - out[-1][0]) > tol:
            out.append((f, v))
    return out


def _rounding(L, f_Hz):
    """The rounding error of L = n/d evaluated on the unit circle at ``f_Hz``, from Horner's forward error bound
    (each polynomial's error at most about deg * eps * the sum of its coefficients' magnitudes, |z| = 1): where
    |L| is tiny beside its coefficients no computation of it, rgo's or the reference's, is closer than this."""
    n = np.atleast_1d(np.asarray(L.num[0][0], dtype=float))
    d = np.atleast_1d(np.asarray(L.den[0][0], dtype=float))
    z = np.exp(2j * np.pi * f_Hz * L.dt)
    gamma = 4 * max(n.size, d.size) * np.finfo(float).eps
    dz = abs(np.polyval(d, z))
    return gamma * (np.abs(n).sum() + abs(np.polyval(n, z)) / dz * np.abs(d).sum()) / dz


def _margins_and_crossings(L):
    """``robust.margins(L)`` and ``robust.crossings(L)``, the crossings those margins were computed from (recorded as
    margins calls crossings; computed afresh if it no longer does): finding them twice cost this layer a fifth of
    its time."""
    seen, original = [], robust.crossings

    def recording(*args, **kwargs):
        out = original(*args, **kwargs)
        seen.append(copy.deepcopy(out))          # as crossings gave them, whatever margins does with its own
        return out
    robust.crossings = recording
    try:
        m = robust.margins(L)
    finally:
        robust.crossings = original
    return m, seen[0] if len(seen) == 1 else robust.crossings(L)


def check_against_reference(L, skip_marginal=assume):
    m, c = _margins_and_crossings(L)
    phase, gain, mm = reference(L)
    phase, gain = _merged(phase), _merged(gain)
    nyq = 1 / (2 * L.dt)
    ev = _evaluator(L)
    touches = [f for (f, v), s in zip(c["phase"], c["phase_direction"]) if s == 0]
    for f in touches:                    # the curve only touches the axis there: real, but no sign change to find
        w = ev(2 * np.pi * f * L.dt)
        assert abs(w.imag) <= 1e-9 * abs(w) and w.real < 0, f"a touch of the negative real axis at {f} Hz: L = {w}"
    ours_phase = [(f, v) for (f, v), s in zip(c["phase"], c["phase_direction"]) if s != 0]
    phase = [(f, v) for f, v in phase if not any(abs(f - t) < 1e-6 * nyq for t in touches)]
    for what, ours, ref in (("phase", ours_phase, phase), ("gain", c["gain"], gain)):
        got, want = [f for f, _ in ours], [f for f, _ in ref]
        assert len(got) == len(want), f"{what} crossings: rgo {np.round(got, 6)} Hz, reference {np.round(want, 6)} Hz"
        assert np.allclose(got, want, rtol=0, atol=1e-7 * nyq), f"{what} crossings: {got} against {want}"
        for (f, v), (_, w) in zip(ours, ref):
            assert abs(v - w) <= 1e-6 * max(1, abs(w)), f"{what} crossing at {f} Hz: L = {v} against {w}"
            if what == "phase":              # (+ the rounding of L there: it counts where |L| is tiny)
                assert v.real < 0 and abs(w.imag) <= 1e-6 * abs(w) + _rounding(L, f)
            else:
                assert abs(abs(w) - 1) < 1e-8
    # every listed margin is the crossing's own; the smallest is the one nearest instability
    for g, (f, w) in zip([g for g, (f, _) in zip(m["gm_dB"], c["phase"]) if f not in touches], phase):
        # |L|'s rounding is 1e-6 dB where |L| ~ 1e-8 beside coefficients of order 1; relative to |L|, in dB
        tol = 1e-6 + 20 / np.log(10) * _rounding(L, f) / abs(w)
        assert abs(g + 20 * np.log10(abs(w))) <= tol, f"gain margin {g} dB against |L| = {abs(w)}"
    pm = [(np.degrees(np.angle(w)) + 180 + 180) % 360 - 180 for _, w in gain]
    turn = lambda d: (np.asarray(d, dtype=float) + 180) % 360 - 180          # an angle's difference, on the circle
    assert len(m["pm_deg"]) == len(pm) and np.all(np.abs(turn(np.subtract(m["pm_deg"], pm))) <= 1e-6), (m["pm_deg"], pm)
    assert m["modulus_margin"] == pytest.approx(mm, rel=1e-7, abs=1e-9), "modulus margin"
    # the Nyquist verdict against the closed-loop roots
    n = np.atleast_1d(np.asarray(L.num[0][0], dtype=float))
    d = np.atleast_1d(np.asarray(L.den[0][0], dtype=float))
    closed = np.abs(np.roots(np.pad(n, (d.size - n.size, 0)) + d))
    skip_marginal(np.all(np.abs(closed - 1) > 1e-6))     # a closed-loop root on the circle: either verdict is rounding
    poles = np.abs(np.roots(d))
    if not np.any((poles > 1 + 1e-7) & (poles < 1 + 1e-4)):    # a multiple pole on the circle splits by eps^(1/m)
        assert m["open_loop_unstable_poles"] == int(np.sum(poles > 1 + 1e-7))
    assert m["closed_loop_unstable_poles"] == int(np.sum(closed > 1)), (
        f"Nyquist count {m['encirclements']} with P = {m['open_loop_unstable_poles']}; closed-loop |roots| {np.sort(closed)}")
    if m["closed_loop_stable"]:
        # the summary margins from the reference's own crossings: the gain margin nearest 0 dB over every phase
        # crossing (touches included, read off L there), the phase margin nearest 0 deg, the smallest delay margin
        gm_ref = [-20 * np.log10(abs(w)) for _, w in phase] + [-20 * np.log10(abs(ev(2 * np.pi * f * L.dt))) for f in touches]
        if gm_ref:
            assert abs(m["gain_margin_dB"]) == pytest.approx(min(abs(g) for g in gm_ref), rel=1e-6, abs=1e-6)
        else:
            assert m["gain_margin_dB"] == np.inf
        if pm:
            assert abs(m["phase_margin_deg"]) == pytest.approx(min(abs(p) for p in pm), abs=1e-6)
        delays = [np.radians(p % 360) / (2 * np.pi * f) / L.dt for p, (f, _) in zip(pm, gain) if f > 0]
        # and at the Nyquist frequency: the fraction phi of a sample, through a zero-order hold ((1 - phi) + phi
        # z^-1, z = -1 there: 1 - 2 phi), that puts a closed-loop root at z = -1, found on the characteristic
        # polynomial d + n (1 - 2 phi) evaluated at -1 by brentq, where it changes sign in (0, 1)
        at = lambda phi: np.polyval(d, -1.0) + np.polyval(n, -1.0) * (1 - 2 * phi)
        if np.sign(at(0.0)) != np.sign(at(1.0)) and abs(np.polyval(n, -1.0)) > abs(np.polyval(d, -1.0)):
            delays.append(brentq(at, 0.0, 1.0, xtol=1e-14))
        want = min(delays) if delays else np.inf
        assert m["delay_margin_samples"] == pytest.approx(want, rel=1e-6)
        # and no whole-sample delay below it destabilises: the closed loop's roots with k samples more
        for k in range(1, int(min(np.ceil(want), 30))):
            if k < want * (1 - 1e-9):
                assert np.max(np.abs(np.roots(np.polyadd(np.r_[d, np.zeros(k)], np.pad(n, (d.size - n.size, 0)))))) < 1
    return m


# ------------------------------------------------------------------------------------------------ the loops
unit = st.floats(-0.95, 0.95)


@st.composite
def explorer_loops(draw):
    """A loop of the explorer's space: model 1-5, three real roots and a pair, n_p -1 ... 7."""
    pair = draw(st.floats(0.0, 0.95)) * np.exp(1j * np.radians(draw(st.floats(0.0, 180.0))))
    roots = [draw(unit), draw(unit), draw(unit), pair, np.conj(pair)]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", design.NearCommonRootWarning)
            Ai, B, T, F, G = explore.design_for(roots, draw(st.integers(-1, 7)), draw(st.integers(1, 5)))
    except ValueError as exc:
        refused(exc)
    return robust.loop(Ai, B, F, G, 0.04)


#: the refusals of the design functions that a random draw may meet, and only those
REFUSALS = ("common root", "more than na + nb - 1", "on or outside the unit circle")


def refused(exc):
    """Discard a draw the design functions refused by name (:data:`REFUSALS`); any other ValueError is a failure."""
    if not any(r in str(exc) for r in REFUSALS):
        raise exc
    assume(False)


@st.composite
def plant_loops(draw):
    """A design for a random plant: A with roots anywhere in |z| < 1.6 (unstable ones included), B with a delay,
    random stable closed-loop roots, with or without the integrator, minimal order or raised by Youla."""
    def roots(k, r_max):
        out = []
        while len(out) < k:
            r, a = draw(st.floats(0.0, r_max)), draw(st.floats(0.0, np.pi))
            out += [r * np.exp(1j * a), r * np.exp(-1j * a)] if draw(st.booleans()) and len(out) + 2 <= k else [r * np.cos(a)]
        return out
    A = design.poly_from_roots(roots(draw(st.integers(1, 3)), 1.6))
    zeros = roots(draw(st.integers(0, 2)), 1.2)
    B = np.r_[0.0, draw(st.floats(0.2, 2.0)) * (design.poly_from_roots(zeros) if zeros else np.ones(1))]
    Ai = design.with_integrator(A) if draw(st.booleans()) else A
    nt = design.degree(Ai) + design.degree(B) - 1
    T = design.poly_from_roots(roots(nt, 0.9))
    Ts = draw(st.sampled_from([0.01, 0.04, 0.1, 1.0]))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            F, G = design.diophantine(Ai, B, T)
            n_p = draw(st.integers(-1, 4))
            if n_p >= 0:
                F, G, _ = design.youla(Ai, B, F, G, n_p)
    except ValueError as exc:
        refused(exc)
    assume(np.all(np.isfinite(G)) and 1e-6 < np.abs(G).max() < 1e6)       # G ~ 0: T ~ A F, no loop to speak of
    return robust.loop(Ai, B, F, G, Ts)


@st.composite
def raw_loops(draw):
    """A random proper loop K z^-k B(z^-1) / A(z^-1), its closed loop stable or not."""
    k = draw(st.integers(1, 6))
    den = np.r_[1.0, draw(st.lists(st.floats(-1.5, 1.5), min_size=k, max_size=k))]
    if draw(st.booleans()):
        den = np.convolve(den, [1.0, -1.0])                       # an integrator
    num = np.r_[np.zeros(draw(st.integers(0, 2))), draw(st.lists(st.floats(-2, 2), min_size=1, max_size=k))]
    num = num * draw(st.floats(0.01, 5.0))
    assume(np.abs(num).max() > 1e-3)
    n = max(num.size, den.size)
    padded = np.pad(num, (0, n - num.size)), np.pad(den, (0, n - den.size))
    assume(not np.allclose(np.outer(*padded), np.outer(*padded[::-1])))      # not a constant gain
    return control.tf(*padded, draw(st.sampled_from([0.04, 1.0])))


@pytest.mark.property
@settings(SETTINGS, max_examples=examples(420))
@given(explorer_loops())
def test_margins_of_the_explorers_loops_match_the_reference(L):
    check_against_reference(L)


@pytest.mark.property
@settings(SETTINGS, max_examples=examples(300))
@given(plant_loops())
def test_margins_of_designs_for_random_plants_match_the_reference(L):
    check_against_reference(L)


@pytest.mark.property
@settings(SETTINGS, max_examples=examples(300))
@given(raw_loops())
def test_margins_of_random_loops_match_the_reference(L):
    try:
        check_against_reference(L)
    except ValueError as exc:                # refused by name (tests below): an all-pass or ill-posed loop
        assume(not any(s in str(exc) for s in ("real at every frequency", "all-pass", "ill-posed")))
        raise


# ------------------------------------------------------------------------------------------------ named loops
def check(L):
    """check_against_reference for a loop chosen by hand (its closed loop has no root on the circle)."""
    def marginal(ok):
        assert ok, "a named loop with a closed-loop root on the unit circle"
    return check_against_reference(L, marginal)


def _integral_design(A, B, roots, n_p, Ts):
    Ai = design.with_integrator(A)
    F, G = design.diophantine(Ai, B, design.poly_from_roots(roots))
    if n_p >= 0:
        F, G, _ = design.youla(Ai, B, F, G, n_p)
    return robust.loop(Ai, B, F, G, Ts)


def test_the_smallest_gain_margin_is_taken_over_every_real_crossing():
    """The loop of issue 20: python-control lists 13.41 dB at 0.6014 Hz twice, where L = -0.0207 - 0.1505j; the
    gain margin is 12.58 dB at 1.443 Hz (Octave's margin gives 12.583 dB at 1.4429 Hz)."""
    L = _integral_design([1, -1.5, 0.7], [0, 1, 0.5], [0.7, 0.6, 0.4 + 0.3j, 0.4 - 0.3j], 3, 0.1)
    m = check(L)
    assert m["gain_margin_dB"] == pytest.approx(12.583, abs=5e-4) and m["gain_margin_f_Hz"] == pytest.approx(1.4429, abs=1e-4)
    assert not any(abs(f - 0.6014) < 1e-3 for f in m["gm_f_Hz"]), "0.6014 Hz is no phase crossing"


def test_thesis_loops_have_one_gain_crossing_each_and_table_7_1s_first_crossings():
    Ai, B, T, C = robust.thesis_design()
    for name, (F, G, _) in C.items():
        m = check(robust.loop(Ai, B, F, G, 0.04))
        assert len(m["pm_f_Hz"]) == 1, f"{name}: gain crossings at {m['pm_f_Hz']} Hz"
        assert m["gain_margin_dB"] == m["gm_dB"][0] and m["phase_margin_deg"] == m["pm_deg"][0], name
        assert m["closed_loop_stable"] and m["encirclements"] == 0 and m["note"] == "", name
    m = robust.margins(robust.loop(Ai, B, *C["np6"][:2], 0.04))
    assert m["gm_dB"][0] == pytest.approx(6.59, abs=0.05) and m["pm_deg"][0] == pytest.approx(39.73, abs=0.05)


def test_an_open_loop_unstable_plant_is_judged_by_the_nyquist_count():
    L = _integral_design([1, -2.5, 1.2], [0, 1, 0.5], [0.7, 0.6, 0.4 + 0.3j, 0.4 - 0.3j], -1, 0.1)
    m = check(L)
    assert (m["open_loop_unstable_poles"], m["encirclements"], m["closed_loop_stable"]) == (1, 1, True)
    assert 0 < m["modulus_margin"] < 1 and "open-loop unstable" in m["note"]
    assert m["gain_margin_dB"] < 0, "a gain reduction destabilises it first"


def test_a_triple_pole_at_one_is_on_the_circle_not_outside_it():
    """Two plant integrators and the controller's, deadbeat: numpy.roots splits the triple pole at z = 1 into
    1.0000027 +- 4.7e-6j and 0.9999945 (eps^(1/3)); they are one pole on the circle, passed by the contour's arc."""
    L = control.tf([2.25, -0.75, -1.25, 0.75], [1, -2.25, 0.75, 1.25, -0.75], 0.01)
    m = check(L)
    assert m["open_loop_unstable_poles"] == 0 and m["closed_loop_stable"]


def test_an_unstable_closed_loop_has_no_classical_margins():
    L = control.tf([0, 0, 3.0], [1, -1, 0], 1.0)       # 3 / (z (z - 1)): the gain margin of 0.3 / (z (z - 1)) exceeded
    m = check(L)
    assert not m["closed_loop_stable"] and np.isnan(m["gain_margin_dB"]) and "unstable" in m["note"]


def test_a_simple_loop_by_hand():
    """0.3 / (z (z - 1)): on the unit circle e^(j theta) - 1 has modulus 1 and angle 120 deg at theta = 60 deg, so
    L = 0.3 / e^(j 180 deg) = -0.3 there: a phase crossing at f = 1/6 Hz (Ts = 1 s) with a gain margin of 1/0.3."""
    m = robust.margins(control.tf([0, 0, 0.3], [1, -1, 0], 1.0))
    assert m["gm_f_Hz"] == pytest.approx([1 / 6]) and m["gain_margin_dB"] == pytest.approx(20 * np.log10(1 / 0.3))


@pytest.mark.parametrize("L, message", [
    (control.tf([1], [1, 1]), "discrete-time"),
    (control.tf([1, 0, 0], [1, -0.5], 1.0), "not proper"),
    (control.tf([1], [1, -0.5], True), "numeric sampling time"),
    (control.tf([-2, 0], [1, 0], 1.0), "real at every frequency"),
    (control.tf([0, -1], [1, 0], 1.0), "all-pass"),
    (control.tf([-1, 0], [1, 1.5], 1.0), "ill-posed"),
])
def test_bad_loops_are_refused_by_name(L, message):
    with pytest.raises(ValueError, match=message):
        robust.margins(L)


# ------------------------------------------------------------------------------------------------ a zoo of named loops
_p = lambda *roots: np.real(np.poly(roots))
#: name -> (numerator, denominator in z, Ts, (open-loop unstable poles, encirclements, stable)): poles on the unit
#: circle at 1, -1 and +-j (single and double), open-loop unstable plants, a non-minimum-phase zero, a conditionally
#: stable loop, pure delays; verdicts as the closed-loop roots give them (check_against_reference asserts that too)
ZOO = {
    "integrator": ([0.3], _p(0, 1), 1.0, (0, 0, True)),
    "double integrator with a lead": (0.05 * _p(0.8), _p(1, 1, 0.2), 0.04, (0, 0, True)),
    "a pole at -1": ([0.3], _p(-1, 0.5), 1.0, (0, 0, True)),
    "poles at +-j": (0.2 * _p(0.5), _p(1j, -1j, 0.2), 0.1, (0, -2, False)),
    "poles at +-j and an integrator": (0.1 * _p(0.5), _p(1j, -1j, 1), 1.0, (0, -2, False)),
    "one unstable pole": ([1.0], _p(1.5), 1.0, (1, 1, True)),
    "two unstable poles": ([2.0, 0.3], _p(1.2, 1.1, 0.1), 0.04, (2, 0, False)),
    "a zero outside": (0.2 * _p(2.0), _p(0.9, 0.5), 1.0, (0, -1, False)),
    "conditionally stable": (0.5 * _p(0.9, 0.9), _p(0.95, 0.6, 0.3), 0.04, (0, 0, True)),
    "too much gain": ([3.0], _p(0, 1), 1.0, (0, -2, False)),
    "a resonance": (0.05 * _p(-0.9), _p(0.95 * np.exp(0.3j), 0.95 * np.exp(-0.3j), 1), 0.01, (0, -2, False)),
    "a gain crossing near Nyquist": ([-0.9, 0.0], _p(-0.2, 0.1), 1.0, (0, 0, True)),
    "a triple integrator": (0.01 * _p(0.9, 0.9), _p(1, 1, 1, 0.1), 1.0, (0, -2, False)),
    "a double pole at -1": (0.1 * _p(0.2), _p(-1, -1, 0.3), 1.0, (0, -2, False)),
    "five samples of delay": ([0.2], _p(1, 0, 0, 0, 0, 0), 0.04, (0, 0, True)),
    "no gain crossing": ([0.85], _p(0.1), 1.0, (0, 0, True)),
    "three lags, a crossing left of -1 at 0.27 rad": ([0.5], _p(0.9, 0.8, 0.7), 1.0, (0, -2, False)),
    "three lags, low gain": ([0.002], _p(0.9, 0.8, 0.7), 0.04, (0, 0, True)),
    "poles on the circle at 0.5 rad": (0.05 * _p(0.5), _p(np.exp(0.5j), np.exp(-0.5j), 0.3), 1.0, (0, -2, False)),
    "an integrator and three lags": ([0.2], _p(1, 0.9, 0.8, 0.5), 1.0, (0, -2, False)),
    "unstable, with an integrator": (0.5 * _p(0.5), _p(1, 1.3), 1.0, (1, -1, False)),
    "a negative gain and an unstable pole": ([-1.0001], _p(2.0), 1.0, (1, 0, False)),
    "two gain and two phase crossings": ([0.3787, -0.2227], [1.0, -0.3095, 0.2257, -0.5167, 0.0677, 0.0393], 0.04,
                                         (0, 0, True)),
}


@pytest.mark.parametrize("name", list(ZOO))
def test_margins_of_named_loops_match_the_reference(name):
    num, den, Ts, (P, W, stable) = ZOO[name]
    m = check(control.tf(np.atleast_1d(num), den, Ts))
    assert (m["open_loop_unstable_poles"], m["encirclements"], m["closed_loop_stable"]) == (P, W, stable)
    assert m["closed_loop_unstable_poles"] == P - W
    assert all(-180 < p <= 180 for p in m["pm_deg"]), m["pm_deg"]
    assert m["delay_margin_samples"] == pytest.approx(m["delay_margin_s"] / Ts, nan_ok=True)
    # the modulus margin's frequency: where |1 + L| is least on a dense grid (to the grid's spacing)
    ev = _evaluator(control.tf(np.atleast_1d(num), den, Ts))
    th = np.linspace(1e-6, np.pi, 50_001)
    with np.errstate(all="ignore"):
        dist = np.abs(1 + ev(th))
    k = int(np.nanargmin(dist))
    assert m["modulus_margin"] == pytest.approx(dist[k], rel=1e-6, abs=1e-9)
    if dist[k] < 0.999 * np.sort(dist)[min(2000, dist.size - 1)]:       # a distinct minimum: its frequency is defined
        assert m["modulus_margin_f_Hz"] == pytest.approx(th[k] / (2 * np.pi * Ts), abs=np.pi / 50_000 / (2 * np.pi * Ts))


def test_merge_adds_the_directions_of_crossings_closer_than_its_tolerance():
    pts = [(0.3, 3j, 1), (0.1, 1j, 1), (0.1 + 5e-8, 2j, -1), (0.2, 4j, -1), (0.2 + 1e-7 * 1.01, 5j, -1)]
    assert robust._merge(pts) == [(0.1, 1j, 0), (0.2, 4j, -1), (0.2 + 1e-7 * 1.01, 5j, -1), (0.3, 3j, 1)]
    assert robust._merge([(0.5, 1, 1), (0.5 + 1e-3, 2, 1)], tol=2e-3) == [(0.5, 1, 2)]
    assert robust._merge([]) == []


def test_open_loop_poles_on_the_circle_with_their_multiplicities():
    d = _p(1, 1, -1, 1j, -1j, 1.5, 0.3)
    on, outside = robust._open_loop_poles(d)
    assert outside == 1
    got = sorted((round(th, 9), mult, sorted(np.round(np.abs(o), 6))) for th, mult, o in on)
    assert got == [(0.0, 2, [0.3, 1.0, 1.0, 1.0, 1.5]), (round(np.pi / 2, 9), 1, [0.3, 1.0, 1.0, 1.0, 1.0, 1.5]),
                   (round(np.pi, 9), 1, [0.3, 1.0, 1.0, 1.0, 1.0, 1.5])]
    assert robust._open_loop_poles(_p(0.5, 1.2, -1.3)) == ([], 2)


def test_circle_angles_are_those_of_roots_near_the_circle():
    c = np.real(np.poly([np.exp(0.5j), np.exp(-0.5j), 0.5, 3.0, 1.04, 1.06]))[::-1]     # ascending powers of z
    assert np.allclose(robust._circle_angles(c), [0.0, 0.5])
    # negligible end terms (rounding) are dropped before the roots are taken
    padded = np.r_[1e-17, c, 1e-17]
    assert np.allclose(robust._circle_angles(padded), [0.0, 0.5])
    assert robust._circle_angles([1.0]).size == 0 and robust._circle_angles([0.0, 0.0]).size == 0
    assert np.allclose(robust._circle_angles([1.0, 1.0]), [np.pi])                      # 1 + z: its root is -1


def test_bracketed_finds_each_sign_change_with_its_direction():
    f = lambda th: np.sin(th) - 0.5
    got = robust._bracketed(np.array([]), f, (-1.0, -1.0))
    assert [(round(t, 12), s) for t, s in got] == [(round(np.pi / 6, 12), 1), (round(5 * np.pi / 6, 12), -1)]
    # a function exactly zero at theta = 0 and pi takes the signs it is given just inside them
    g = lambda th: np.where((np.asarray(th) == 0) | (np.asarray(th) == np.pi), 0.0, np.sin(th) * (np.cos(th) - 0.5))
    got = robust._bracketed(np.array([]), g, (1.0, 1.0))
    assert [s for _, s in got] == [-1, 1] and got[0][0] == pytest.approx(np.pi / 3) and got[1][0] == pytest.approx(np.pi)
    got = robust._bracketed(np.array([]), g, (-1.0, -1.0))
    assert [s for _, s in got] == [1, -1] and got[0][0] == pytest.approx(0, abs=1e-12)
    assert got[1][0] == pytest.approx(np.pi / 3)
    # an interior edge where the function is exactly 0 is a root itself, with the sign that follows it
    c = np.unique(robust._GRID)
    edge = ((c[1:] + c[:-1]) / 2)[99]
    assert robust._bracketed(np.array([]), lambda th: np.asarray(th) - edge, (-1.0, 1.0)) == [(edge, 1)]
    assert robust._bracketed(np.array([]), lambda th: edge - np.asarray(th), (1.0, -1.0)) == [(edge, -1)]
