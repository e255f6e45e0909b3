"""rgo.rst: RST controllers of python-control plants (issue 33).

Every expected value comes from a computation of the test's own: python-control's ``feedback`` and frequency
response, the closed loop stepped one sample at a time, the defining equation A R + B S = P multiplied out, a
compiled C program, or a closed form.
"""
import json
import shutil
import subprocess

import control
import numpy as np
import pytest
from scipy.optimize import brentq

from rgo import design, robust, rst

MOTOR = control.tf([12], [0.25, 1, 0])                      # a DC motor, 12 / (s (0.25 s + 1)), sampled at 0.04 s
UNSTABLE = control.tf([0.2, 0.1], [1, -1.7, 0.6], 0.05)     # a pole at z = 1.2
NONMIN = control.tf([-0.5, 1.0], [1, -1.6, 0.64], 0.04)     # a zero at z = 2
DISCRETE2 = control.tf([0.5, 0.3], [1, -1.2, 0.4], 0.1)


def _grid(Ts, n=20001):
    return np.linspace(1e-6, np.pi / Ts, n)                  # rad/s, 0 to the Nyquist frequency


def _mag(sys, w):
    """|sys(e^jwTs)| by python-control's own frequency response."""
    return np.asarray(control.frequency_response(sys, w).magnitude).ravel()


def _zinv(num, den, dt):
    """num(z^-1) / den(z^-1) as python-control's transfer function in z (both padded to one length)."""
    n = max(len(num), len(den))
    return control.tf(np.pad(np.asarray(num, float), (0, n - len(num))), np.pad(np.asarray(den, float), (0, n - len(den))),
                      dt)


def _stepped(A, B, R, S, T, r):
    """R u = T r - S y around A y = B u, one sample at a time (R monic, T a polynomial, B with its delay)."""
    n = len(r)
    y, u = np.zeros(n), np.zeros(n)
    for k in range(n):
        y[k] = -sum(A[i] * y[k - i] for i in range(1, len(A)) if k >= i) + \
            sum(B[i] * u[k - i] for i in range(len(B)) if k >= i and i > 0)
        u[k] = sum(T[i] * r[k - i] for i in range(len(T)) if k >= i) - \
            sum(S[i] * y[k - i] for i in range(len(S)) if k >= i) - \
            sum(R[i] * u[k - i] for i in range(1, len(R)) if k >= i)
    return y, u


@pytest.mark.parametrize("plant, Ts, roots, integral", [
    (MOTOR, 0.04, [0.8, 0.7, 0.6], True),
    (DISCRETE2, None, [0.6 + 0.2j, 0.6 - 0.2j, 0.5], True),
    (DISCRETE2, None, [0.5, 0.4], False),
    (UNSTABLE, None, [0.7, 0.6, 0.5], True),
    (NONMIN, None, [0.7, 0.6, 0.5, 0.4], True),
])
def test_place_solves_the_closed_loop_python_control_builds(plant, Ts, roots, integral):
    K = rst.rst_design(plant, roots, Ts=Ts, integral=integral)
    Pc = design.poly_from_roots(roots)
    # the defining equation, multiplied out here: A R + B S = P (the rest of its roots at the origin)
    a, b = np.convolve(K.A, K.R), np.convolve(K.B, K.S)
    n = max(len(a), len(b), len(Pc))
    AR_BS = np.pad(a, (0, n - len(a))) + np.pad(b, (0, n - len(b)))
    assert np.allclose(AR_BS, np.pad(Pc, (0, n - len(Pc))), atol=1e-9)
    assert K.R[0] == 1 and (not integral or abs(K.R.sum()) < 1e-12)
    # python-control's own closed loop, built from blocks: y = G (T r - S y) / R, so r -> y = T feedback(G / R, S)
    Gz = plant if plant.isdtime() else control.sample_system(plant, Ts, "zoh")
    cl = K.H * control.feedback(Gz * _zinv([1.0], K.R, Gz.dt), _zinv(K.S, [1.0], Gz.dt))
    cl = control.minreal(cl, tol=1e-9, verbose=False)
    poles = np.array([p for p in control.poles(cl) if abs(p) > 1e-6])
    assert np.allclose(np.sort_complex(poles), np.sort_complex(np.asarray(roots, complex)), atol=1e-6)
    assert float(np.real(control.dcgain(cl))) == pytest.approx(1.0, abs=1e-9)
    # and each of the controller's closed-loop transfer functions equals python-control's on a grid
    w = _grid(K.Ts, 200)
    assert np.allclose(_mag(K.closed_loop()["r->y"], w), _mag(cl, w), rtol=1e-7)


@pytest.mark.parametrize("plant, Ts, roots", [(MOTOR, 0.04, [0.8, 0.7, 0.6]), (DISCRETE2, None, [0.6, 0.5, 0.4]),
                                              (UNSTABLE, None, [0.7, 0.6, 0.5])])
def test_margins_and_sensitivity_peaks_equal_python_controls_feedback_on_a_dense_grid(plant, Ts, roots):
    K = rst.rst_design(plant, roots, Ts=Ts, n_p=2, integral=True)
    Gz, Kz = K.plant, K.controller()
    L = Gz * Kz
    w = _grid(K.Ts)
    Aplant = _zinv(K.A, [1.0], K.Ts)                                            # A(z^-1)
    ours = {"d->y": control.feedback(1, L), "n->y": -control.feedback(L, 1), "d->u": -control.feedback(Kz, Gz),
            "v->y": control.feedback(Gz, Kz), "e->u": -control.feedback(Kz, Gz) / Aplant}
    peaks = K.peaks()
    for name, sys in ours.items():
        mag = _mag(sys, w)
        k = int(np.argmax(mag))
        assert peaks[name][0] >= mag[k] * (1 - 1e-9), name                         # no grid point above it
        assert peaks[name][0] == pytest.approx(mag[k], rel=1e-5), name
        assert 2 * np.pi * peaks[name][1] == pytest.approx(w[k], abs=3 * (w[1] - w[0])), name
        f = w[::50] / (2 * np.pi)
        assert np.allclose(K.sensitivity_response(f)[name], _mag(sys, w[::50]), rtol=1e-7), name
        # the transfer functions themselves, with their signs: the complex responses agree
        ours_c = control.frequency_response(K.sensitivity()[name], w[::50]).complex.ravel()
        ref = control.frequency_response(sys, w[::50]).complex.ravel()
        assert np.allclose(ours_c, ref, rtol=1e-7, atol=1e-6 * np.abs(ref).max()), name
    # the phase margin: where python-control's |L| crosses 1, refined here by brentq on its own response
    m = K.margins()
    lw = _mag(L, w)
    cross = np.flatnonzero(np.diff(np.sign(lw - 1)))
    assert cross.size == len(m["pm_deg"])
    for j, k in enumerate(cross):
        wc = brentq(lambda x: _mag(L, [x])[0] - 1, w[k], w[k + 1], xtol=1e-12)
        pm = np.degrees(np.angle(complex(control.frequency_response(L, [wc]).complex.ravel()[0]))) + 180
        pm = pm - 360 if pm > 180 else pm
        assert m["pm_deg"][j] == pytest.approx(pm, abs=1e-6)
        assert m["pm_f_Hz"][j] == pytest.approx(wc / (2 * np.pi), rel=1e-6)
    assert m["modulus_margin"] == pytest.approx(1 / _mag(ours["d->y"], w).max(), rel=1e-5)
    # Landau & Zito's names are the same functions with the same signs
    landau = K.sensitivity(letters="landau")
    for ours_name, their in rst.LANDAU.items():
        got = control.frequency_response(landau[their], w[::200]).complex.ravel()
        assert np.allclose(got, control.frequency_response(ours[ours_name], w[::200]).complex.ravel(), rtol=1e-7)


def test_a_continuous_and_a_discrete_plant_give_one_design_when_they_are_one_plant():
    Kc = rst.rst_design(MOTOR, [0.8, 0.7, 0.6], Ts=0.04, integral=True)
    Kd = rst.rst_design(control.sample_system(MOTOR, 0.04, "zoh"), [0.8, 0.7, 0.6], integral=True)
    A, B, Ts = rst.as_plant(MOTOR, 0.04)
    Ka = rst.place((A, B), [0.8, 0.7, 0.6], Ts=Ts, integral=True)                 # the old name, kept
    for K in (Kd, Ka):
        assert np.allclose(K.R, Kc.R) and np.allclose(K.S, Kc.S) and np.allclose(K.T, Kc.T) and K.Ts == Kc.Ts


def test_the_thesis_views_are_the_tables_controllers_and_cannot_be_changed():
    K = rst.thesis_controller(6)
    F, G, P = robust.controller(6)
    assert np.array_equal(K.F, F) and np.array_equal(K.G, G) and np.array_equal(K.P, P)
    assert np.allclose(K.R, np.convolve(F, [1, -1])) and K.H == pytest.approx(G.sum()) and K.Ts == 0.04
    Ai, B, _, _ = robust.thesis_design()
    assert np.allclose(np.convolve(K.A, [1, -1]), Ai)
    with pytest.raises(ValueError):
        K.S[0] = 0.0                                      # read-only: the design stays the one made
    for name, value in (("Ts", -5), ("S", [9.0]), ("T", [1.0]), ("integral", False)):
        with pytest.raises(AttributeError, match=f"read-only.*{name}"):
            setattr(K, name, value)                       # nor can an attribute be rebound
    assert K.Ts == 0.04 and np.array_equal(K.S, G)
    # the loop's margins are Chapter 7's for the same controller
    assert K.margins()["phase_margin_deg"] == pytest.approx(robust.margins(robust.loop(Ai, B, F, G, 0.04))["phase_margin_deg"],
                                                            abs=1e-9)


def test_youla_raises_the_order_without_moving_the_roots():
    K0 = rst.rst_design(DISCRETE2, [0.6, 0.5, 0.4], integral=True)
    for n_p in (0, 1, 3):
        K = rst.rst_design(DISCRETE2, [0.6, 0.5, 0.4], n_p=n_p, integral=True)
        assert len(K.P) == n_p + 1 and len(K.S) > len(K0.S) - 1
        assert np.allclose(np.sort(np.abs(K.poles())), [0.4, 0.5, 0.6], atol=1e-7)


def test_the_step_is_the_loop_stepped_by_hand_and_u_settles_at_A1_over_B1():
    K = rst.rst_design(NONMIN, [0.7, 0.6, 0.5, 0.4], integral=True)
    s = K.step()
    y, u = _stepped(K.A, K.B, K.R, K.S, K.T, np.ones(len(s["t"])))
    assert np.allclose(s["y"], y, atol=1e-10) and np.allclose(s["u"], u, atol=1e-10)
    assert u[-1] == pytest.approx(K.A.sum() / K.B.sum(), rel=1e-4) and y[-1] == pytest.approx(1, rel=1e-4)
    assert s["t"][1] == pytest.approx(0.04)
    slow = rst.rst_design(NONMIN, [0.98, 0.6, 0.5, 0.4], integral=True).step()           # the horizon follows the slowest root
    assert abs(slow["y"][-1] - 1) < 0.01 and slow["t"][-1] > 10 * s["t"][-1]


def test_the_json_export_carries_Ts_and_the_equation(tmp_path):
    K = rst.rst_design(DISCRETE2, [0.6, 0.5, 0.4], n_p=1, integral=True)
    rec = json.loads((lambda p: (K.export(p, "k1"), p.read_text())[1])(tmp_path / "k.json"))
    assert rec["Ts_s"] == 0.1 and rec["R"] == K.R.tolist() and rec["S"] == K.S.tolist() and rec["T"] == K.T.tolist()
    assert "R(z^-1) u = T(z^-1) r - S(z^-1) y" in rec["equation"] and "Ts = 0.1 s" in rec["equation"]
    with pytest.raises(ValueError, match="path"):
        K.export(tmp_path / "k.txt")
    with pytest.raises(ValueError, match="name"):
        K.export(tmp_path / "k.h", name="not a name")
    with pytest.raises(ValueError, match="ASCII"):
        K.export(tmp_path / "k.h", name="régulateur")          # a C identifier, and its guard, in ASCII


def _c_run(tmp_path, K, r, y, *, std="c99", init=None, extra_unit=True):
    """Compile the exported header into a program (two translation units: one calls nothing) and run it on r, y."""
    K.export(tmp_path / "ctl.h", "ctl")
    n = len(r)
    start = "ctl_init(&s, r[0], y[0], %r);" % init if init is not None else "memset(&s, 0, sizeof s);"
    main = ['#include <stdio.h>', '#include <string.h>', '#include "ctl.h"', "int other(void);", "int main(void) {",
            "  ctl_state s; int k;",
            f"  double r[{n}] = {{{', '.join(repr(float(v)) for v in r)}}}, y[{n}] = {{{', '.join(repr(float(v)) for v in y)}}};",
            "  " + start, f'  for (k = 0; k < {n}; k++) printf("%.17g\\n", ctl_step(&s, r[k], y[k]));',
            '  printf("%.17g\\n", CTL_TS_S);', "  return other(); }"]
    (tmp_path / "main.c").write_text("\n".join(main) + "\n")
    (tmp_path / "other.c").write_text('#include "ctl.h"\nint other(void) { return 0; }\n')
    units = [str(tmp_path / "main.c")] + ([str(tmp_path / "other.c")] if extra_unit else [])
    subprocess.run(["cc", f"-std={std}", "-pedantic", "-Wall", "-Wextra", "-Werror", "-o", str(tmp_path / "main"),
                    *units], check=True, cwd=tmp_path)
    out = subprocess.run([str(tmp_path / "main")], capture_output=True, text=True, check=True).stdout.split()
    return np.array(out, dtype=float)


def _law(K, r, y, u0=None):
    """R u = T r - S y with the measured y given, stepped here; past samples zero, or (u0) r[0], y[0] and u0."""
    n = len(r)
    pad = 0 if u0 is None else 1
    before = max(len(K.T), len(K.S), len(K.R))
    rr = np.r_[np.full(before, r[0] * pad), r]
    yy = np.r_[np.full(before, y[0] * pad), y]
    uu = np.r_[np.full(before, (u0 or 0.0) * pad), np.zeros(n)]
    for k in range(before, before + n):
        uu[k] = sum(K.T[i] * rr[k - i] for i in range(len(K.T))) - sum(K.S[i] * yy[k - i] for i in range(len(K.S))) - \
            sum(K.R[i] * uu[k - i] for i in range(1, len(K.R)))
    return uu[before:]


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler on this machine")
@pytest.mark.parametrize("std", ["c89", "c99", "c11"])
def test_the_c_header_compiles_in_two_units_and_runs_the_difference_equation(tmp_path, std):
    K = rst.rst_design(UNSTABLE, [0.7, 0.6, 0.5], n_p=2, integral=True)
    rng = np.random.default_rng(3)
    r, y = rng.normal(size=40), rng.normal(size=40)
    out = _c_run(tmp_path, K, r, y, std=std)
    assert np.allclose(out[:40], _law(K, r, y), rtol=1e-12, atol=1e-12) and out[40] == 0.05


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler on this machine")
def test_the_c_header_starts_bumpless_from_the_first_reading(tmp_path):
    K = rst.thesis_controller("min")
    r = y = np.ones(5)                              # at rest at 1 V, the command in force 0 V
    zeroed = _law(K, r, y)
    assert abs(zeroed[0]) > 1                       # a zeroed state kicks: about -2 V for this controller
    out = _c_run(tmp_path, K, r, y, init=0.0)
    assert np.allclose(out[:5], _law(K, r, y, u0=0.0), atol=1e-12) and np.allclose(out[:5], 0.0, atol=1e-9)
    out = _c_run(tmp_path, K, r, y, init=0.7)       # with the integrator, whatever command is in force stays
    assert np.allclose(out[:5], 0.7, atol=1e-9)


POLY_T = ([1, -0.5], [0, 0.5], [1, -1], [1.2, -0.5], [0.4, 0.3], 1.0)


def test_a_polynomial_T_is_honoured_by_the_closed_loop_the_step_and_python_controls_feedback():
    K = rst.Controller(*POLY_T)
    A, B, R, S, T, Ts = (np.asarray(v, float) if not np.isscalar(v) else v for v in POLY_T)
    G = _zinv(B, A, Ts)
    cl_pc = _zinv(T, [1.0], Ts) * control.feedback(G * _zinv([1.0], R, Ts), _zinv(S, [1.0], Ts))
    w = _grid(Ts, 300)
    got = control.frequency_response(K.closed_loop()["r->y"], w).complex.ravel()
    assert np.allclose(got, control.frequency_response(cl_pc, w).complex.ravel(), rtol=1e-9)
    assert float(K.closed_loop()["r->y"].dcgain()) == pytest.approx(B.sum() * T.sum() / 0.35, rel=1e-12)   # 1.0
    s = K.step(n=60)
    y, u = _stepped(A, B, R, S, T, np.ones(60))
    assert np.allclose(s["y"], y, atol=1e-12) and np.allclose(s["u"], u, atol=1e-12)
    with pytest.raises(ValueError, match="polynomial"):
        _ = K.H                                      # the thesis's constant H does not exist for it
    assert K.to_dict()["H"] is None and K.to_dict()["T"] == [0.4, 0.3]


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler on this machine")
def test_a_polynomial_T_gives_the_same_loop_in_the_compiled_header(tmp_path):
    K = rst.Controller(*POLY_T)
    n = 60
    r = np.ones(n)
    # the plant stepped here, the controller in C: feed the C controller the plant's y one sample at a time by
    # computing y first from the same law (R u = T r - S y is causal: y[k] needs u up to k - 1 only)
    y, u = _stepped(K.A, K.B, K.R, K.S, K.T, r)
    out = _c_run(tmp_path, K, r, y)
    assert np.allclose(out[:n], u, atol=1e-12)
    assert y[-1] == pytest.approx(float(K.closed_loop()["r->y"].dcgain()), abs=1e-6)


def test_the_design_gives_landaus_and_astroms_reference_polynomials():
    roots = [0.8, 0.7, 0.6]
    Kl = rst.rst_design(MOTOR, roots, Ts=0.04, integral=True, reference="landau")
    B = Kl.B
    # Landau & Zito: r -> y = B / B(1), the closed loop's roots cancelled
    w = _grid(0.04, 200)
    want = _zinv(B / B.sum(), [1.0], 0.04)
    assert np.allclose(control.frequency_response(Kl.closed_loop()["r->y"], w).complex.ravel(),
                       control.frequency_response(want, w).complex.ravel(), rtol=1e-7)
    Ka = rst.rst_design(MOTOR, roots, Ts=0.04, integral=True, reference="astrom", observer=[0.6])
    Ac = np.convolve([1, -0.8], [1, -0.7])
    want = _zinv(B * Ac.sum() / B.sum(), Ac, 0.04)                  # t0 B / A_c, t0 = A_c(1) / B(1)
    assert np.allclose(control.frequency_response(Ka.closed_loop()["r->y"], w).complex.ravel(),
                       control.frequency_response(want, w).complex.ravel(), rtol=1e-7)
    Kg = rst.rst_design(MOTOR, roots, Ts=0.04, integral=True)
    assert np.allclose(Ka.R, Kg.R) and np.allclose(Ka.S, Kg.S)     # T alone differs: the same feedback
    with pytest.raises(ValueError, match="observer"):
        rst.rst_design(MOTOR, roots, Ts=0.04, integral=True, reference="astrom", observer=[0.5])
    with pytest.raises(ValueError, match="observer"):
        rst.rst_design(MOTOR, roots, Ts=0.04, integral=True, observer=[0.6])
    with pytest.raises(ValueError, match="reference"):
        rst.rst_design(MOTOR, roots, Ts=0.04, integral=True, reference="model")


def test_a_plant_without_delay_gives_the_closed_loop_python_control_gives():
    A, B, F, G = [1, -0.5], [0.5, 0.2], [1.0], [0.3]
    cl = design.closed_loop(A, B, F, G, 1.0, Ts=1, integral=False)
    Gz, Kz = _zinv(B, A, 1), _zinv(G, F, 1)
    fb = control.feedback(Gz, Kz)                          # r -> y with H = 1
    w = _grid(1, 100)
    assert float(np.real(cl["r->y"].dcgain())) == pytest.approx(float(np.real(fb.dcgain())), rel=1e-12)   # 0.986
    for key, want in (("r->y", fb), ("e->u", -control.feedback(Kz, Gz) / _zinv(A, [1.0], 1))):
        assert np.allclose(control.frequency_response(cl[key], w).complex.ravel(),
                           control.frequency_response(want, w).complex.ravel(), rtol=1e-9), key
    nr = robust.noise_responses(A, B, F, G, w / (2 * np.pi), 1, integral=False)
    assert np.allclose(nr["e->u"], _mag(control.feedback(Kz, Gz) / _zinv(A, [1.0], 1), w), rtol=1e-9)
    K = rst.Controller(A, B, F, G, [1.0], 1.0, integral=False)
    assert np.allclose(control.frequency_response(K.closed_loop()["r->y"], w).complex.ravel(),
                       control.frequency_response(fb, w).complex.ravel(), rtol=1e-9)
    with pytest.raises(ValueError, match="causal"):
        design.closed_loop([1, -0.5], [0.5, 0.2], [1.0], [-2.0], 1.0, Ts=1, integral=False)   # 1 + 0.5 (-2) = 0
    with pytest.raises(ValueError, match="causal"):
        rst.Controller([1, -0.5], [0.5, 0.2], [1.0], [-2.0], [1.0], 1.0, integral=False)
    with pytest.raises(ValueError, match="delay"):
        rst.rst_design(control.tf([1.0, 0.5], [1.0, -0.5], 0.1), [0.5], integral=True)


def test_the_bandwidth_takes_the_transfer_functions_own_sample_time():
    G = control.tf([0.2], [1, -0.8], 0.1)
    # |0.2 / (e^jw - 0.8)| = 1 / sqrt 2: 1.64 - 1.6 cos w = 0.08
    want = np.arccos((1.64 - 0.08) / 1.6) / (2 * np.pi * 0.1)
    assert design.bandwidth_Hz(G) == pytest.approx(want, rel=1e-9)          # 0.357 Hz
    assert design.bandwidth_Hz(G, 0.1) == pytest.approx(want, rel=1e-9)
    with pytest.raises(ValueError, match="disagrees"):
        design.bandwidth_Hz(G, 0.04)
    with pytest.raises(ValueError, match="Ts must be given"):
        design.bandwidth_Hz(lambda z: 1 / z)


def test_a_lone_complex_root_is_refused_above_or_below_the_axis():
    for z in (0.3 + 0.2j, 0.3 - 0.2j):
        with pytest.raises(ValueError, match="conjugate"):
            design.check_roots("roots", [z])
    with pytest.raises(ValueError, match="conjugate"):
        design.check_roots("roots", [0.3 + 0.2j, 0.3 + 0.2j, 0.3 - 0.2j])     # one of the two has none
    with pytest.raises(ValueError, match="conjugate"):
        rst.fit_roots([0.3 - 0.2j, 0.5], 2)
    assert design.check_roots("roots", [0.3 - 0.2j, 0.3 + 0.2j]).size == 2


DELAY_LOOP = control.tf([0, -0.214], [1, 0.966], 1.0)      # A = 1 + 0.966 z^-1, B = -0.214 z^-1, R = S = T = 1


def _max_root_with_delay(L, k, phi=0.0):
    """The largest closed-loop root with k whole samples and a zero-order hold's fraction phi of one more."""
    n, d = np.asarray(L.num[0][0], float), np.asarray(L.den[0][0], float)
    m = max(n.size, d.size)
    n, d = np.pad(n, (m - n.size, 0)), np.pad(d, (m - d.size, 0))
    # 1 + L z^-k ((1 - phi) + phi z^-1) = 0  <=>  d z^(k+1) + n ((1 - phi) z + phi) = 0
    c = np.polyadd(np.r_[d, np.zeros(k + 1)], np.convolve(n, [1 - phi, phi]))
    return float(np.max(np.abs(np.roots(c))))


def test_the_delay_margin_of_a_loop_whose_nyquist_point_lies_beyond_one_is_below_a_sample():
    m = robust.margins(DELAY_LOOP)
    assert _max_root_with_delay(DELAY_LOOP, 0) < 1 and _max_root_with_delay(DELAY_LOOP, 1) > 1.15   # one sample: 1.152
    assert m["delay_margin_samples"] < 1 and "Nyquist frequency" in m["note"]
    # the margin is where the fractional delay first destabilises: stable just below it, unstable just above
    phi = m["delay_margin_samples"]
    assert _max_root_with_delay(DELAY_LOOP, 0, phi * (1 - 1e-6)) < 1 < _max_root_with_delay(DELAY_LOOP, 0, phi * (1 + 1e-6))
    # the classical (pm mod 360) / w_c of the same loop, which misses it
    assert m["pm_deg"] and min(np.radians(p % 360) / (2 * np.pi * f) for p, f in zip(m["pm_deg"], m["pm_f_Hz"])) > 1.5


def _random_loop(rng):
    na = int(rng.integers(1, 4))
    A = np.r_[1.0, rng.uniform(-1.2, 1.2, na)]
    nk = int(rng.integers(1, 3))
    B = np.r_[np.zeros(nk), rng.uniform(-1, 1, int(rng.integers(1, 3)))]
    integral = bool(rng.integers(0, 2))
    most = rst.most_roots((A, B), 1.0, integral=integral)
    roots = list(rng.uniform(-0.9, 0.9, int(rng.integers(1, most + 1))))
    K = rst.rst_design((A, B), roots, Ts=1.0, integral=integral)
    return K


def test_every_whole_sample_delay_below_the_margin_keeps_300_random_loops_stable():
    import warnings
    rng = np.random.default_rng(43)
    seen, nyquist = 0, 0
    while seen < 300:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            try:
                K = _random_loop(rng)
            except (ValueError, UserWarning):
                continue                            # a common root, a zero at z = 1: another draw
        L = K.loop()
        m = robust.margins(L)
        assert m["closed_loop_stable"]
        dm = m["delay_margin_samples"]
        for k in range(1, int(min(np.ceil(dm), 40))):
            assert _max_root_with_delay(L, k - 1, 1.0) < 1, (K, k, dm)      # k whole samples
        if np.isfinite(dm) and dm < 40:              # and the margin is a delay that does destabilise
            k = int(np.floor(dm))
            just = [_max_root_with_delay(L, k, dm - k + 1e-6)] if dm - k + 1e-6 < 1 else []
            classical = min((np.radians(p % 360) / (2 * np.pi * f) for p, f in zip(m["pm_deg"], m["pm_f_Hz"]) if f > 0),
                            default=np.inf)
            assert (just and just[0] > 1 - 1e-6) or dm == pytest.approx(classical, rel=1e-9) or dm == int(dm)
        nyquist += "Nyquist frequency" in m["note"]
        seen += 1
    assert nyquist > 0                               # the case the classical margin misses was met


def test_an_open_loop_unstable_loop_reports_the_gain_increase_and_the_reduction_that_destabilise():
    K = rst.rst_design(UNSTABLE, [0.7, 0.6, 0.5], integral=True)
    L = K.loop()
    m = robust.margins(L)
    n, d = np.asarray(L.num[0][0], float), np.asarray(L.den[0][0], float)
    n = np.pad(n, (d.size - n.size, 0))
    worst = lambda g: float(np.max(np.abs(np.roots(d + 10 ** (g / 20) * n)))) - 1
    g = np.linspace(-40, 40, 8001)
    sign = np.sign([worst(x) for x in g])
    edges = [brentq(worst, g[i], g[i + 1], xtol=1e-12) for i in np.flatnonzero(np.diff(sign))]
    up, down = min(e for e in edges if e > 0), max(e for e in edges if e < 0)
    assert m["gain_increase_dB"] == pytest.approx(up, abs=1e-6)
    assert m["gain_reduction_dB"] == pytest.approx(down, abs=1e-6)
    from rgo.course import explore
    line = explore.margins_line({"margins": m, "||G||_2": 1.0}, -1, explore.Plant(K.A, K.B, K.Ts))
    assert f"+{up:.3g} dB" in line and f"{down:.3g} dB" in line


def test_the_templates_are_their_closed_forms_and_the_delay_one_is_sufficient():
    f = np.linspace(0.01, 12.5, 500)
    t = rst.templates(f, 0.04, modulus_margin=0.5, delay_margin_s=0.08)
    x = 2 * np.pi * f * 0.08
    closed = np.where(x < np.pi, 1 / (2 * np.sin(np.minimum(x, np.pi) / 2)), 0.5)   # max over delays up to tau
    assert np.allclose(t["n->y_delay"], closed) and np.allclose(t["d->y_modulus"], 2.0)
    assert np.all(np.isfinite(rst.templates(np.linspace(0.01, 12.5, 2001), 0.04, delay_margin_s=1.0)["n->y_delay"]))
    assert np.allclose(t["d->y_delay_upper"], 1 + closed) and np.allclose(t["d->y_delay_lower"], np.clip(1 - closed, 0, None))
    for K in (rst.thesis_controller(6), rst.rst_design(DELAY_LOOP, [0.5], integral=False, allow_unstable=False)):
        Tmag = K.sensitivity_response(np.linspace(1e-4, 0.5 / K.Ts, 20001))["n->y"]
        grid = np.linspace(1e-4, 0.5 / K.Ts, 20001)
        ks = [k for k in range(1, 40) if np.all(Tmag < rst.templates(grid, K.Ts, delay_margin_s=k * K.Ts)["n->y_delay"])]
        for k in ks:                                  # every delay up to the one guaranteed: stable
            for j in range(1, k + 1):
                assert _max_root_with_delay(K.loop(), j - 1, 1.0) < 1
        assert not ks or max(ks) * K.Ts <= K.margins()["delay_margin_s"] + 1e-9


def test_too_many_roots_are_refused_with_the_count_the_plant_allows():
    assert rst.most_roots(MOTOR, 0.04, integral=True) == 4 and rst.most_roots(MOTOR, 0.04, integral=False) == 3
    with pytest.raises(ValueError, match="allows at most 4"):
        rst.rst_design(MOTOR, [0.5] * 5, Ts=0.04, integral=True)
    with pytest.raises(TypeError, match="plant"):
        rst.rst_design("G", [0.5], Ts=0.1, integral=True)
    with pytest.raises(ValueError, match="unit circle"):
        rst.rst_design(DISCRETE2, [1.2], integral=True)
    with pytest.raises(TypeError, match="integral"):
        rst.rst_design(DISCRETE2, [0.5])                     # the integrator is always said, never assumed


def test_the_rst_layer_names_causes_in_its_own_letters():
    with pytest.raises(ValueError, match=r"^B has a zero at z = 1 .*cancels R's integrator"):
        rst.rst_design(([1, -0.5], [0, 1, -1]), [0.5], Ts=1.0, integral=True)
    with pytest.raises(ValueError, match=r"A and B have a common root at z = 0.5.*A R \+ B S = P"):
        rst.rst_design(([1, -1.5, 0.5], [0, 1, -0.5]), [0.5], Ts=1.0, integral=False)
    with pytest.raises(ValueError, match=r"got A\[0\] = 1.000000000000001"):
        rst.rst_design(([1 + 1e-15, -0.5], [0, 1]), [0.5], Ts=1.0, integral=True)
    with pytest.warns(UserWarning, match=r"^roots: z = 1.1"):
        rst.rst_design(([1, -0.5], [0, 1]), [1.1], Ts=1.0, integral=False, allow_unstable=True)


def test_the_landau_view_swaps_R_and_S_and_keeps_T_and_P():
    K = rst.rst_design(DISCRETE2, [0.6, 0.5, 0.4], integral=True, n_p=1)
    L = K.landau()
    assert np.array_equal(L["S"], K.R) and np.array_equal(L["R"], K.S) and np.array_equal(L["T"], K.T)
    a, b = np.convolve(K.A, L["S"]), np.convolve(K.B, L["R"])         # their P = A S + B R
    n = max(a.size, b.size)
    assert np.allclose(np.pad(a, (0, n - a.size)) + np.pad(b, (0, n - b.size)), np.pad(L["P"], (0, n - L["P"].size)))
    assert L["S"].sum() == pytest.approx(0, abs=1e-12)                  # their S holds the integrator


def test_the_sensitivity_figure_draws_each_function_and_its_templates():
    import matplotlib
    matplotlib.use("Agg")
    K = {"min": rst.thesis_controller("min"), "n_p = 6": rst.thesis_controller(6)}
    fig = rst.sensitivity_figure(K)
    axes = fig.axes
    assert [a.get_ylabel().split("\n")[0] for a in axes] == ["output sensitivity", "complementary sensitivity",
                                                             "input sensitivity", "equation error to input"]
    f, dB = axes[0].lines[1].get_data()
    # |A R / P| for the thesis's n_p = 6 controller, evaluated here from its polynomials
    Kc = K["n_p = 6"]
    z1 = np.exp(-1j * 2 * np.pi * f * Kc.Ts)
    ev = lambda p: np.polyval(np.asarray(p)[::-1], z1)
    P = ev(np.convolve(Kc.A, Kc.R)) + np.pad(ev(np.convolve(Kc.B, Kc.S)), 0)
    assert np.allclose(dB, 20 * np.log10(np.abs(ev(np.convolve(Kc.A, Kc.R)) / P)))
    # every panel: one line per controller, |num / P| of its own function computed here, in the order drawn
    nums = {"d->y": lambda K: np.convolve(K.A, K.R), "n->y": lambda K: np.convolve(K.B, K.S),
            "d->u": lambda K: np.convolve(K.A, K.S), "e->u": lambda K: K.S}
    for ax, key in zip(axes, ["d->y", "n->y", "d->u", "e->u"]):
        for line, (label, Kc) in zip(ax.lines, K.items()):
            f, dB = line.get_data()
            P = np.convolve(Kc.A, Kc.R) + np.convolve(Kc.B, Kc.S)[: len(np.convolve(Kc.A, Kc.R))]
            assert line.get_label() == label
            assert np.allclose(dB, 20 * np.log10(np.abs(_response(nums[key](Kc), P, f, Kc.Ts))), atol=1e-9), key
        assert ax.get_xscale() == "log" and f[-1] == pytest.approx(12.5) and f.size == 1000
    x = np.minimum(2 * np.pi * axes[1].lines[2].get_data()[0] * 0.04, np.pi)
    assert np.allclose(axes[1].lines[2].get_data()[1], 20 * np.log10(1 / (2 * np.sin(x / 2))))   # the delay template
    assert np.allclose(axes[0].lines[2].get_data()[1], 20 * np.log10(2.0))                       # 1 / 0.5
    assert len(axes[2].lines) == 2 and len(axes[3].lines) == 2                                   # no template there
    assert [a.get_ylabel() for a in rst.sensitivity_figure(K, names=["e->u"], delay_margin_s=0.08).axes] == \
        ["equation error to input\n|e->u| = |S / P| [dB]"]
    assert any("modulus margin 0.5" in (ln.get_label()) for ln in axes[0].lines)
    assert any("delay margin" in ln.get_label() and "sufficient" in ln.get_label() for ln in axes[1].lines)
    lin = rst.sensitivity_figure(K, xscale="linear")
    f, _ = lin.axes[0].lines[0].get_data()
    assert lin.axes[0].get_xscale() == "linear" and f[0] == 0 and f[-1] == pytest.approx(12.5)
    with pytest.raises(ValueError, match="names"):
        rst.sensitivity_figure(K, names=["Q"])
    with pytest.raises(ValueError, match="xscale"):
        rst.sensitivity_figure(K, xscale="dB")
    import matplotlib.pyplot as plt
    plt.close("all")


def test_integer_coefficients_give_what_their_float_twins_give():
    """python-control keeps integer coefficients as int64 (the equivalents list's reasons for the dtype=float
    mutants of _dc_gain, _coefficients and _proper rest on this test)."""
    Gi, Gf = control.tf([1, 2], [4, -1, 0], 1.0), control.tf([1.0, 2.0], [4.0, -1.0, 0.0], 1.0)
    assert Gi.num[0][0].dtype.kind == "i"                              # the premise: int64 is kept
    Ai, Bi, _ = rst.as_plant(Gi)
    Af, Bf, _ = rst.as_plant(Gf)
    assert Ai.dtype == Af.dtype == np.float64 and np.array_equal(Ai, Af) and np.array_equal(Bi, Bf)
    Li, Lf = control.tf([3, 1], [10, -5, 1], 1.0), control.tf([3.0, 1.0], [10.0, -5.0, 1.0], 1.0)
    mi, mf = robust.margins(Li), robust.margins(Lf)
    for k in ("gain_margin_dB", "phase_margin_deg", "modulus_margin", "delay_margin_samples", "closed_loop_unstable_poles"):
        assert mi[k] == mf[k] or (np.isnan(mi[k]) and np.isnan(mf[k])), k
    Ci, Cf = control.tf([1], [2, -1], 1.0), control.tf([1.0], [2.0, -1.0], 1.0)
    assert design.bandwidth_Hz(Ci) == design.bandwidth_Hz(Cf)
    assert design._dc_gain(control.tf([1, -1], [1, 3], 1.0)) == 0 and design._dc_gain(control.tf([1], [1, -1], 1.0)) == np.inf


def _response(num, den, f, Ts):
    """num(z^-1) / den(z^-1) at z = e^(j 2 pi f Ts), evaluated here."""
    z1 = np.exp(-1j * 2 * np.pi * np.asarray(f) * Ts)
    ev = lambda p: np.polyval(np.asarray(p, float)[::-1], z1)
    return ev(num) / ev(den)


def test_the_closed_loop_has_four_named_functions_each_with_its_sign():
    K = rst.Controller(*POLY_T)
    cl = K.closed_loop()
    assert set(cl) == {"r->y", "e->y", "r->u", "e->u"}
    P = np.convolve(K.A, K.R) + np.pad(np.convolve(K.B, K.S), (0, 0))
    f = np.array([0.01, 0.1, 0.3, 0.49])
    w = 2 * np.pi * f
    for key, num in (("r->y", np.convolve(K.B, K.T)), ("e->y", K.R), ("r->u", np.convolve(K.A, K.T)), ("e->u", -K.S)):
        got = control.frequency_response(cl[key], w).complex.ravel()
        assert np.allclose(got, _response(num, P, f, 1.0), rtol=1e-12), key


def test_the_controller_as_plain_numbers_and_its_files(tmp_path):
    K = rst.rst_design(DISCRETE2, [0.6, 0.5, 0.4], n_p=1, integral=True)
    rec = K.to_dict()
    assert rec == {"name": "controller", "Ts_s": 0.1, "R": K.R.tolist(), "S": K.S.tolist(), "T": K.T.tolist(),
                   "integral": True, "equation": K.difference_equation(), "A": K.A.tolist(), "B": K.B.tolist(),
                   "F": K.F.tolist(), "G": K.S.tolist(), "H": float(K.T[0]),
                   "convention": "Astrom & Wittenmark: R u = T r - S y (Landau & Zito swap R and S)"}
    assert K.difference_equation().startswith("R(z^-1) u = T(z^-1) r - S(z^-1) y, i.e. u[k] = (sum_i T[i] r[k-i]")
    nested = tmp_path / "a" / "b" / "k.json"                     # folders made as needed
    assert K.export(nested) == rec
    assert nested.read_text() == json.dumps(rec, indent=1) + "\n"
    assert json.loads(nested.read_text())["name"] == "controller"
    h = tmp_path / "c" / "d" / "k.h"
    K.export(h)
    text = h.read_text()
    assert "#ifndef CONTROLLER_H" in text and "controller_step(controller_state *s" in text
    assert "#if defined(__STDC_VERSION__) && __STDC_VERSION__ >= 199901L" in text
    assert "/* past samples, newest first */" in text


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler on this machine")
@pytest.mark.parametrize("std, inline", [("c99", "static inline"), ("c11", "static inline"), ("gnu89", "static __inline__")])
def test_the_header_picks_inline_by_the_language_standard(tmp_path, std, inline):
    K = rst.rst_design(DISCRETE2, [0.6, 0.5, 0.4], integral=True)
    K.export(tmp_path / "k.h", "k")
    (tmp_path / "m.c").write_text('#include "k.h"\n')
    out = subprocess.run(["cc", f"-std={std}", "-E", "-P", str(tmp_path / "m.c")], capture_output=True, text=True,
                         check=True, cwd=tmp_path).stdout
    assert f"{inline} double k_step(k_state *s" in out and f"{inline} void k_init(k_state *s" in out


def test_the_step_takes_seconds_or_samples_and_refuses_them_by_name():
    K = rst.rst_design(DISCRETE2, [0.6, 0.5, 0.4], integral=True)
    assert len(K.step(seconds=1.0)["t"]) == 11 and len(K.step(seconds=0.01)["t"]) == 2
    assert len(K.step(n=2)["t"]) == 2
    with pytest.raises(ValueError, match=r"^seconds"):
        K.step(seconds=-1.0)
    with pytest.raises(ValueError, match=r"^n must be"):
        K.step(n=1)
    with pytest.raises(ValueError, match=r"^letters must be 'signals' or 'landau', got 'x'"):
        K.sensitivity(letters="x")


def test_the_horizon_and_the_grid_keep_their_stated_bounds():
    assert rst.horizon([], 0.5) == 10.0 and rst.horizon([0.0], 0.5) == 10.0          # 20 samples at the least
    assert rst.horizon([0.999999], 1.0) == 20000.0 and rst.horizon([1.0], 0.5) == 10000.0   # at most 20,000
    assert rst.horizon([0.9], 1.0) == 2 * np.ceil(np.log(0.001) / np.log(0.9))     # 0.9^n = 0.001, twice over
    assert rst.horizon([0.7], 1.0, settle=0.01, lo=3, hi=50) == 2 * np.ceil(np.log(0.01) / np.log(0.7))
    f = rst.frequency_grid(0.04)
    assert f.size == 1000 and f[-1] == pytest.approx(12.5) and f[0] == pytest.approx(0.0125)
    assert rst.frequency_grid(0.04, 2).tolist() == pytest.approx([0.0125, 12.5])
    assert rst.thesis_controller().S.tolist() == rst.thesis_controller(6).S.tolist()


def test_the_peaks_and_their_frequencies_to_the_refinement_asked_for():
    K = rst.thesis_controller("min")
    from scipy.optimize import minimize_scalar
    peaks = K.peaks()
    for name in ("n->y", "d->u", "v->y", "e->u"):
        mag = lambda f, name=name: abs(_response(K._numerators()[name], K.characteristic(), [f], K.Ts)[0])
        grid = np.linspace(0, 12.5, 20001)
        k = int(np.argmax(np.abs(_response(K._numerators()[name], K.characteristic(), grid, K.Ts))))
        res = minimize_scalar(lambda x, mag=mag: -mag(x), bounds=(grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]),
                              method="bounded", options={"xatol": 1e-12})
        want = (-res.fun, res.x) if -res.fun > mag(grid[k]) else (mag(grid[k]), grid[k])
        assert peaks[name][0] == pytest.approx(want[0], rel=1e-12), name
        assert peaks[name][1] == pytest.approx(want[1], abs=1e-7), name


def test_messages_with_the_integrator_name_the_design_plant():
    with pytest.raises(ValueError, match=r"^A \(1 - z\^-1\) \(the plant with R's integrator\) and B have a common root at "
                                         r"z = 0\.5 .*A R \+ B S = P has no solution"):
        rst.rst_design(([1, -1.5, 0.5], [0, 1, -0.5]), [0.5], Ts=1.0, integral=True)


def test_every_refusal_of_the_design_says_its_cause_in_full():
    import re
    cases = [
        (dict(plant=control.tf([1.0, 0.5], [1.0, -0.5], 0.1), roots=[0.5], integral=True),
         "plant must have at least one sample of delay (B[0] == 0; a continuous plant through a zero-order hold has it)"),
        (dict(plant=MOTOR, roots=[0.5], Ts=0.04, integral=True, observer=[0.5]),
         "observer (the roots of A_o) goes with reference='astrom', and only with it"),
        (dict(plant=MOTOR, roots=[0.5], Ts=0.04, integral=False, reference="astrom"),
         "observer (the roots of A_o) goes with reference='astrom', and only with it"),
        (dict(plant=DISCRETE2, roots=[1.0], integral=True),
         "roots: z = 1+0j (|z| = 1) is on or outside the unit circle: the closed loop would be unstable; pass "
         "allow_unstable=True to design it anyway"),
        (dict(plant=([1, -0.5], [0, 1, -1]), roots=[0.5], Ts=1.0, integral=True),
         "B has a zero at z = 1 (B(1) = 0), which cancels R's integrator 1 - z^-1: no controller with integral action "
         "places these roots (pass integral=False)"),
        (dict(plant=([1, -0.5], [0, 1, -1]), roots=[0.5], Ts=1.0, integral=False, reference="landau"),
         "B has a zero at z = 1 (B(1) = 0): no reference polynomial gives r -> y a DC gain of one"),
        (dict(plant=MOTOR, roots=[0.5, 0.4], Ts=0.04, integral=True, reference="astrom", observer=[0.3]),
         "observer: z = 0.3+0j is not one of the roots of P (roots)"),
        (dict(plant=DISCRETE2, roots=[0.5] * 4, integral=False),
         "roots: 4 given, but this plant (n_A = 2, n_B = 2) allows at most 3 for the minimal order; give at most 3 (the "
         "rest are at the origin)"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError, match="^" + re.escape(message) + "$"):
            rst.rst_design(**kwargs)
    with pytest.raises(TypeError, match="^observer must be a sequence"):
        rst.rst_design(MOTOR, [0.5], Ts=0.04, integral=True, reference="astrom", observer="z")
    with pytest.raises(ValueError, match=r"^Ts must be given"):
        rst.as_plant(MOTOR)                                # a continuous plant's message, as from_tf says it
    with pytest.warns(UserWarning, match=r"^roots: z = 1.1\+0j is on or outside the unit circle: the closed loop is "
                                         r"unstable$") as seen:
        rst.rst_design(([1, -0.5], [0, 1]), [1.1], Ts=1.0, integral=False, allow_unstable=True)
    assert [w.category for w in seen] == [UserWarning] and seen[0].filename.split("/")[-1] != "rst.py"   # the caller's


def test_a_near_common_root_is_warned_in_the_layers_letters_and_the_tolerance_is_the_callers():
    plant = ([1, -1.5, 0.5], [0, 1, -0.50001])             # A's root 0.5 and B's 0.50001
    with pytest.warns(design.NearCommonRootWarning, match="A and B nearly share a root") as seen:
        K = rst.rst_design(plant, [0.3], Ts=1.0, integral=False)
    assert seen[0].filename.split("/")[-1] not in ("rst.py", "design.py") and K.R[0] == 1
    with pytest.raises(ValueError, match="A and B have a common root"):
        rst.rst_design(plant, [0.3], Ts=1.0, integral=False, tol=1e-3)     # the caller's tolerance refuses it


def test_the_design_keeps_what_it_computed():
    K = rst.rst_design(DISCRETE2, [0.6, 0.5, 0.4], integral=True, n_p=2)
    A, B, _ = rst.as_plant(DISCRETE2)
    Ad = design.with_integrator(A)
    F0, G0 = design.diophantine(Ad, B, design.poly_from_roots([0.6, 0.5, 0.4]))
    F, G, P = design.youla(Ad, B, F0, G0, 2)
    assert np.array_equal(K.F, F) and np.array_equal(K.S, G) and np.array_equal(K.P, P)   # as designed, exactly
    K0 = rst.rst_design(DISCRETE2, [0.6, 0.5, 0.4], integral=True)
    assert isinstance(K0.P, np.ndarray) and K0.P.size == 0                 # the minimal order has no Youla P
    assert repr(K0) == ("Controller(R=[" + ", ".join(f"{v:.6g}" for v in K0.R) + "], S=[" +
                        ", ".join(f"{v:.6g}" for v in K0.S) + "], T=[" + f"{K0.T[0]:.6g}" + "], Ts=0.1)")
    K1 = rst.rst_design(DISCRETE2, [0.5, 0.4], integral=False)
    assert repr(K1).endswith(", Ts=0.1, integral=False)")
    with pytest.raises(AttributeError, match="^a Controller is read-only: S cannot be deleted$"):
        del K1.S


def test_fit_roots_pairs_each_root_with_its_own_conjugate():
    kept, dropped = rst.fit_roots([0.5 + 0.5j, 0.5 + 0.3j, 0.5 - 0.3j, 0.5 - 0.5j], 2)
    assert kept == [0.5 + 0.5j, 0.5 - 0.5j] and dropped == [0.5 + 0.3j, 0.5 - 0.3j]
    kept, dropped = rst.fit_roots([0.5 + 0.5j, 0.5 - 0.5j, 0.9], 3)      # a root after a pair is not lost
    assert kept == [0.5 + 0.5j, 0.5 - 0.5j, 0.9] and dropped == []


def test_the_figure_and_the_templates_refuse_by_name_and_name_what_they_draw():
    import warnings

    import matplotlib
    matplotlib.use("Agg")
    K = rst.thesis_controller("min")
    with pytest.raises(TypeError, match=r"^controllers must be a Controller or a non-empty dict name -> Controller$"):
        rst.sensitivity_figure({"a": K, "b": 1})
    with pytest.raises(TypeError, match=r"^controllers must be a Controller or a non-empty dict name -> Controller$"):
        rst.sensitivity_figure({})
    other = rst.rst_design(DISCRETE2, [0.5, 0.4, 0.3], integral=True)
    with pytest.raises(ValueError, match=r"^controllers must share one sampling time Ts$"):
        rst.sensitivity_figure({"a": K, "b": other})
    fig = rst.sensitivity_figure(K, xscale="linear")
    assert fig.axes[0].lines[0].get_label() == "controller" and fig.axes[0].lines[0].get_xdata().size == 1000
    t = rst.templates([0.0, 1.0], 0.04, modulus_margin=1.0)
    assert t["f_Hz"].tolist() == [0.0, 1.0] and t["d->y_modulus"].tolist() == [1.0, 1.0]
    with warnings.catch_warnings():
        warnings.simplefilter("error")                    # 0 Hz: no bound, and no warning either
        assert rst.templates([0.0, 2.0], 0.04)["n->y_delay"][0] == np.inf
    with pytest.raises(ValueError, match=r"^modulus_margin must be in \(0, 1\] \(it is a distance to -1 no larger than 1 "
                                         r"for a loop gain that vanishes at high frequency\), got 1.5$"):
        rst.templates([1.0], 0.04, modulus_margin=1.5)
    import matplotlib.pyplot as plt
    plt.close("all")


def test_the_sensitivity_response_takes_its_grid_or_the_default_and_refuses_by_name():
    K = rst.rst_design(DISCRETE2, [0.6, 0.5, 0.4], integral=True)
    r = K.sensitivity_response()
    assert r["f_Hz"].size == 1000 and r["f_Hz"][-1] == pytest.approx(5.0) and r["f_Hz"][0] == pytest.approx(0.005)
    assert rst.SENSITIVITIES == tuple(k for k in r if k != "f_Hz")
    assert K.sensitivity_response([5.0])["f_Hz"].tolist() == [5.0]              # the Nyquist frequency itself
    with pytest.raises(ValueError, match=r"^f_Hz must be frequencies from 0 up to the Nyquist frequency 5 Hz$"):
        K.sensitivity_response([5.001])
    with pytest.raises(ValueError, match=r"^f_Hz must be"):
        K.sensitivity_response([-0.1])
    with pytest.raises(ValueError, match=r"^plant \(A, B\): B holds NaN or inf"):
        rst.as_plant(([1, -0.5], [np.nan, 1.0]), Ts=1.0)
    with pytest.raises(TypeError, match=r"got str$"):
        rst.as_plant("G")
    with pytest.warns(UserWarning) as seen:
        rst.rst_design(([1, -0.5], [0, 1]), [1.1], Ts=1.0, integral=False, allow_unstable=True)
    assert seen[0].category is UserWarning
