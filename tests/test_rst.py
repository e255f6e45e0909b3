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
    """R u = T r - S y around A y = B u, one sample at a time (R monic, T a constant)."""
    n = len(r)
    y, u = np.zeros(n), np.zeros(n)
    for k in range(n):
        y[k] = -sum(A[i] * y[k - i] for i in range(1, len(A)) if k >= i) + \
            sum(B[i] * u[k - i] for i in range(len(B)) if k >= i and i > 0)
        u[k] = T[0] * r[k] - sum(S[i] * y[k - i] for i in range(len(S)) if k >= i) - \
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
    K = rst.place(plant, roots, Ts=Ts, integral=integral)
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
    K = rst.place(plant, roots, Ts=Ts, n_p=2)
    Gz, Kz = K.plant, K.controller()
    L = Gz * Kz
    w = _grid(K.Ts)
    Aplant = _zinv(K.A, [1.0], K.Ts)                                            # A(z^-1)
    ours = {"S": control.feedback(1, L), "T": control.feedback(L, 1), "KS": control.feedback(Kz, Gz),
            "e->u": control.feedback(Kz, Gz) / Aplant}
    peaks = K.peaks()
    for name, sys in ours.items():
        mag = _mag(sys, w)
        k = int(np.argmax(mag))
        assert peaks[name][0] >= mag[k] * (1 - 1e-9), name                         # no grid point above it
        assert peaks[name][0] == pytest.approx(mag[k], rel=1e-5), name
        assert 2 * np.pi * peaks[name][1] == pytest.approx(w[k], abs=3 * (w[1] - w[0])), name
        f = w[::50] / (2 * np.pi)
        assert np.allclose(K.sensitivity_response(f)[name], _mag(sys, w[::50]), rtol=1e-7), name
        assert np.allclose(_mag(K.sensitivity()[name], w[::50]), _mag(sys, w[::50]), rtol=1e-7), name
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
    assert m["modulus_margin"] == pytest.approx(1 / _mag(ours["S"], w).max(), rel=1e-5)


def test_a_continuous_and_a_discrete_plant_give_one_design_when_they_are_one_plant():
    Kc = rst.place(MOTOR, [0.8, 0.7, 0.6], Ts=0.04)
    Kd = rst.place(control.sample_system(MOTOR, 0.04, "zoh"), [0.8, 0.7, 0.6])
    A, B, Ts = rst.as_plant(MOTOR, 0.04)
    Ka = rst.place((A, B), [0.8, 0.7, 0.6], Ts=Ts)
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
    # the loop's margins are Chapter 7's for the same controller
    assert K.margins()["phase_margin_deg"] == pytest.approx(robust.margins(robust.loop(Ai, B, F, G))["phase_margin_deg"],
                                                            abs=1e-9)


def test_youla_raises_the_order_without_moving_the_roots():
    K0 = rst.place(DISCRETE2, [0.6, 0.5, 0.4])
    for n_p in (0, 1, 3):
        K = rst.place(DISCRETE2, [0.6, 0.5, 0.4], n_p=n_p)
        assert len(K.P) == n_p + 1 and len(K.S) > len(K0.S) - 1
        assert np.allclose(np.sort(np.abs(K.poles())), [0.4, 0.5, 0.6], atol=1e-7)


def test_the_step_is_the_loop_stepped_by_hand_and_u_settles_at_A1_over_B1():
    K = rst.place(NONMIN, [0.7, 0.6, 0.5, 0.4])
    s = K.step()
    y, u = _stepped(K.A, K.B, K.R, K.S, K.T, np.ones(len(s["t"])))
    assert np.allclose(s["y"], y, atol=1e-10) and np.allclose(s["u"], u, atol=1e-10)
    assert u[-1] == pytest.approx(K.A.sum() / K.B.sum(), rel=1e-4) and y[-1] == pytest.approx(1, rel=1e-4)
    assert s["t"][1] == pytest.approx(0.04)
    slow = rst.place(NONMIN, [0.98, 0.6, 0.5, 0.4]).step()           # the horizon follows the slowest root
    assert abs(slow["y"][-1] - 1) < 0.01 and slow["t"][-1] > 10 * s["t"][-1]


def test_the_json_export_carries_Ts_and_the_equation(tmp_path):
    K = rst.place(DISCRETE2, [0.6, 0.5, 0.4], n_p=1)
    rec = json.loads((lambda p: (K.export(p, "k1"), p.read_text())[1])(tmp_path / "k.json"))
    assert rec["Ts_s"] == 0.1 and rec["R"] == K.R.tolist() and rec["S"] == K.S.tolist() and rec["T"] == K.T.tolist()
    assert "R(z^-1) u = T(z^-1) r - S(z^-1) y" in rec["equation"] and "Ts = 0.1 s" in rec["equation"]
    with pytest.raises(ValueError, match="path"):
        K.export(tmp_path / "k.txt")
    with pytest.raises(ValueError, match="name"):
        K.export(tmp_path / "k.h", name="not a name")


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler on this machine")
def test_the_c_header_compiles_and_runs_the_difference_equation(tmp_path):
    K = rst.place(UNSTABLE, [0.7, 0.6, 0.5], n_p=2)
    K.export(tmp_path / "ctl.h", "ctl")
    rng = np.random.default_rng(3)
    r, y = rng.normal(size=40), rng.normal(size=40)
    main = ['#include <stdio.h>', '#include "ctl.h"', "int main(void) {", "  ctl_state s = {{0}};",
            f"  double r[40] = {{{', '.join(repr(float(v)) for v in r)}}}, y[40] = {{{', '.join(repr(float(v)) for v in y)}}};",
            '  for (int k = 0; k < 40; k++) printf("%.17g\\n", ctl_step(&s, r[k], y[k]));',
            '  printf("%.17g\\n", CTL_TS_S);', "  return 0; }"]
    (tmp_path / "main.c").write_text("\n".join(main))
    subprocess.run(["cc", "-std=c99", "-Wall", "-Werror", "-o", str(tmp_path / "main"), str(tmp_path / "main.c")],
                   check=True, cwd=tmp_path)
    out = np.array(subprocess.run([str(tmp_path / "main")], capture_output=True, text=True, check=True).stdout.split(),
                   dtype=float)
    u = np.zeros(40)                          # R u = T r - S y with the measured y given, stepped here
    for k in range(40):
        u[k] = K.T[0] * r[k] - sum(K.S[i] * y[k - i] for i in range(len(K.S)) if k >= i) - \
            sum(K.R[i] * u[k - i] for i in range(1, len(K.R)) if k >= i)
    assert np.allclose(out[:40], u, rtol=1e-12, atol=1e-12) and out[40] == 0.05


def test_the_templates_are_their_closed_forms_and_the_delay_one_is_sufficient():
    f = np.linspace(0.01, 12.5, 500)
    t = rst.templates(f, 0.04, modulus_margin=0.5, delay_margin_s=0.08)
    closed = 1 / (2 * np.abs(np.sin(np.pi * f * 0.08)))          # |1 - e^(-j x)| = 2 |sin(x / 2)|
    assert np.allclose(t["T_delay"], closed) and np.allclose(t["S_modulus"], 2.0)
    assert np.allclose(t["S_delay_upper"], 1 + closed) and np.allclose(t["S_delay_lower"], np.clip(1 - closed, 0, None))
    K = rst.thesis_controller(6)
    # the largest whole-sample delay the |T| template guarantees, and the loop with that delay added: stable
    fine = np.linspace(1e-4, 12.5, 20001)
    Tmag = K.sensitivity_response(fine)["T"]
    ks = [k for k in range(1, 60) if np.all(Tmag < rst.templates(fine, 0.04, delay_margin_s=k * 0.04)["T_delay"])]
    assert ks, "the template guarantees no delay at all for the thesis's loop"
    k = max(ks)
    delayed = design.characteristic(K.A, np.r_[np.zeros(k), K.B], K.R, K.S)
    assert np.max(np.abs(np.roots(delayed))) < 1
    assert k * 0.04 <= K.margins()["delay_margin_s"] + 1e-9     # a sufficient condition: never beyond the true margin


def test_too_many_roots_are_refused_with_the_count_the_plant_allows():
    assert rst.most_roots(MOTOR, 0.04) == 4 and rst.most_roots(MOTOR, 0.04, integral=False) == 3
    with pytest.raises(ValueError, match="allows at most 4"):
        rst.place(MOTOR, [0.5] * 5, Ts=0.04)
    with pytest.raises(ValueError, match="delay"):
        rst.place(control.tf([1.0, 0.5], [1.0, -0.5], 0.1), [0.5])
    with pytest.raises(TypeError, match="plant"):
        rst.place("G", [0.5], Ts=0.1)
    with pytest.raises(ValueError, match="unit circle"):
        rst.place(DISCRETE2, [1.2])


def test_the_sensitivity_figure_draws_each_function_and_its_templates():
    import matplotlib
    matplotlib.use("Agg")
    K = {"min": rst.thesis_controller("min"), "n_p = 6": rst.thesis_controller(6)}
    fig = rst.sensitivity_figure(K)
    axes = fig.axes
    assert [a.get_ylabel().split(" =")[0] for a in axes] == ["|S|", "|T|", "|K S|", "|e -> u|"]
    f, dB = axes[0].lines[1].get_data()
    assert np.allclose(dB, 20 * np.log10(K["n_p = 6"].sensitivity_response(f)["S"]))
    assert any("modulus margin 0.5" in (ln.get_label()) for ln in axes[0].lines)
    assert any("delay margin" in ln.get_label() for ln in axes[1].lines)
    with pytest.raises(ValueError, match="names"):
        rst.sensitivity_figure(K, names=["Q"])
    import matplotlib.pyplot as plt
    plt.close("all")
