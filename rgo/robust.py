"""Chapter 7a: robustness of the pole-placement loops: margins, sensitivity, noise, mismatch, Monte Carlo.

The loop is L = B G / (Â F), Â = A (1 - z^-1) the design plant with the
controller's integrator, sampled at Ts = 0.04 s.  Frequencies are returned in
Hz unless a name says otherwise.
"""

from __future__ import annotations

import cmath
from functools import lru_cache

import control
import numpy as np
import pandas as pd
from scipy.optimize import brentq, minimize_scalar

from . import checks, data, design, poly

TS = data.TS   # the one home of the thesis's Ts is rgo.data


def thesis_design():
    """The §6.8 design: (Â, B̂, T, controllers) with controllers {"min", "np0".."np7"} -> (F, G, P).

    Â and B̂ are model 1 of Table 5.3 as reconstructed in Chapter 6 (it prints
    as Table 5.3 and reproduces Tables 6.1-6.3), Â with the integrator. The design is computed once; each call hands
    out a copy of it, so a caller that changes its arrays changes nobody else's.

    Returns
    -------
    tuple
        (Â, B̂, T, controllers), new arrays and a new dict at every call.

    Examples
    --------
    >>> Ai, B, T, C = thesis_design()
    >>> C["np6"][1][:] = 0                       # the caller's copy only
    >>> bool(thesis_design()[3]["np6"][1].any())
    True
    """
    Ai, B, T, C = _thesis_design()
    return Ai.copy(), B.copy(), T.copy(), {k: tuple(np.array(p) for p in v) for k, v in C.items()}


@lru_cache(maxsize=1)
def _thesis_design():
    A1, B1 = data.table_5_3_model(1)
    T = design.poly_from_roots(data.closed_loop_roots())
    pF, pG, _ = data.printed_controller("min")
    A_r, B_r, _ = design.reconstruct_plant(A1, B1, T, pF, pG)
    Ai = design.with_integrator(A_r)
    return Ai, B_r, T, design.controller_family(Ai, B_r, T)


def controller(order):
    """One controller of Tables 6.1-6.3: ``"min"`` (or ``"minimal"``) or n_p = 0..7; returns (F, G, P).

    Parameters
    ----------
    order : str or int
        ``"min"`` or n_p = 0..7.

    Returns
    -------
    tuple of numpy.ndarray
        (F, G, P).

    Examples
    --------
    >>> F, G, P = controller(6)
    >>> len(G), len(P)
    (12, 7)
    >>> controller(9)
    Traceback (most recent call last):
    ...
    ValueError: no controller of order n_p = 9: Tables 6.1-6.3 have the minimal order ('min') and n_p = 0..7
    """
    C = _thesis_design()[3]
    if order in ("min", "minimal"):
        return tuple(np.array(p) for p in C["min"])
    if isinstance(order, (int, np.integer)) and not isinstance(order, bool) and f"np{order}" in C:
        return tuple(np.array(p) for p in C[f"np{order}"])
    raise ValueError(f"no controller of order n_p = {order}: Tables 6.1-6.3 have the minimal order ('min') and n_p = 0..7")


def loop(Ai, B, F, G, Ts) -> control.TransferFunction:
    """The loop gain B G / (Â F) as a python-control transfer function.

    Parameters
    ----------
    Ai : array_like
        The design model with its integrator, A(z^-1) (1 - z^-1).
    B : array_like
        B(z^-1), its delay as leading zeros.
    F : array_like
        The controller's F(z^-1), monic.
    G : array_like
        The controller's G(z^-1).
    Ts : float
        Sampling time (s); the thesis's notebooks pass :data:`rgo.data.TS`.

    Returns
    -------
    control.TransferFunction
        The loop gain.

    Raises
    ------
    ValueError
        A non-proper loop (more zeros than poles in z).
    """
    num = np.convolve(poly.check("B", B), poly.check("G", G))
    den = np.convolve(poly.check("Ai", Ai, monic=True), poly.check("F", F, monic=True))   # den[0] = 1: causal
    return poly.to_tf(num, den, Ts)


def frequency_response(L, f_Hz) -> np.ndarray:
    """L(e^(j 2 pi f Ts)) at the frequencies ``f_Hz`` (Hz): the complex frequency response of a discrete loop.

    Parameters
    ----------
    L : control.TransferFunction
        A discrete loop gain with a numeric sampling time.
    f_Hz : array_like
        Frequencies (Hz).

    Returns
    -------
    numpy.ndarray of complex
        The response, one value per frequency.

    Examples
    --------
    >>> frequency_response(control.tf([0, 1], [1, 0], 1.0), [0.25]).round(6).tolist()    # 1 / z at a quarter turn
    [-1j]
    """
    z = np.exp(1j * 2 * np.pi * checks.array("f_Hz", f_Hz) * _sampling_time(L))
    return np.asarray(L(z)).ravel()



# ---------------------------------------------------------------------------------------------- margins
# The crossings are computed here, not taken from python-control: for discrete loops python-control 0.10.2's
# ``stability_margins(L, returnall=True)`` also returns roots of its crossing polynomials that lie off the unit
# circle (often twice), and its ``nyquist_response(L).count`` gives -1 for some stable loops with an integrator
# (n_p = 3, 4 and 6 of Tables 6.1-6.3), which no stable loop can give.  On the unit circle z = e^(j theta) each
# condition is a trigonometric polynomial, sum_m c_m z^m: every root of z^M sum_m c_m z^m near the unit circle is a
# candidate, and only a sign change that L itself confirms is a crossing.
_CANDIDATE = 0.05     # ||z| - 1| of a root still taken as a candidate (each is then bracketed on L and refined)
_ON_CIRCLE = 1e-7     # ||p| - 1| of an open-loop pole treated as on the unit circle (an integrator)


def _coefficients(L):
    """(n, d): L's numerator and denominator in descending powers of z, padded to one length, d[0] != 0."""
    n = np.trim_zeros(np.atleast_1d(np.asarray(L.num[0][0], dtype=float)), "f")
    d = np.trim_zeros(np.atleast_1d(np.asarray(L.den[0][0], dtype=float)), "f")
    if n.size > d.size:
        raise ValueError("L is not proper (more zeros than poles in z): it has no frequency response to take margins of")
    if n.size == d.size and abs(n[0] + d[0]) <= 1e-12 * abs(d[0]):
        raise ValueError("the loop is ill-posed: L -> -1 as z -> infinity, so the closed loop 1 / (1 + L) is not proper")
    return np.pad(n, (d.size - n.size, 0)) if n.size else np.zeros(d.size), d


def _on_circle(p):
    """theta -> p(e^(j theta)) for coefficients p in descending powers of z: numpy.polyval for arrays, Horner's rule
    in plain complex arithmetic for one theta (the root finders call it one point at a time; polyval's overhead
    there is ten times the arithmetic)."""
    coeffs = [float(c) for c in p]

    def value(th):
        if np.ndim(th):
            return np.polyval(p, np.exp(1j * np.asarray(th)))
        z, acc = cmath.exp(1j * float(th)), 0j
        for c in coeffs:
            acc = acc * z + c
        return np.complex128(acc)            # numpy's: dividing by a zero gives inf, not ZeroDivisionError
    return value


def _laurent(a, b):
    """c with N_a(z) N_b(1/z) = sum_m c[m + M - 1] z^m for N_a(z) = sum_i a_i z^(M-1-i): on the unit circle
    N_a conj(N_b)."""
    return np.convolve(b, a[::-1])


def _circle_angles(c):
    """Candidate angles theta in [0, pi]: those of the roots of sum_j c[j] z^j near the unit circle."""
    c = np.asarray(c, dtype=float)
    big = np.abs(c).max(initial=0.0)
    keep = np.flatnonzero(np.abs(c) > 1e-14 * big)
    if keep.size < 2:
        return np.array([])
    z = np.roots(c[keep[0]: keep[-1] + 1][::-1])            # negligible end terms are rounding: dropped
    return np.unique(np.abs(np.angle(z[np.abs(np.abs(z) - 1) < _CANDIDATE])))


#: a coarse grid of angles added to every candidate list (it only splits brackets further), dense near theta = 0
_GRID = np.r_[np.geomspace(1e-6, 1e-2, 48), np.linspace(1e-2, np.pi, 512, endpoint=False)[1:]]


def _bracketed(candidates, direct, ends):
    """Every sign change of ``direct`` (vectorised) over (0, pi): (theta, sign after it), refined by ``brentq``.

    The brackets' ends lie halfway between neighbouring candidates (with the coarse grid :data:`_GRID` among them),
    away from the roots. ``ends`` gives the sign just inside theta = 0 and pi, where ``direct`` can vanish by
    symmetry; an interior end where ``direct`` is exactly 0 is itself a root.
    """
    c = np.unique(np.r_[candidates, _GRID])
    edges = np.r_[0.0, (c[1:] + c[:-1]) / 2, np.pi]
    v = direct(edges)
    v[0], v[-1] = (v[0] or ends[0]), (v[-1] or ends[1])
    out = []
    f = lambda t: float(direct(t))
    nz = np.flatnonzero(v != 0)
    for i in np.flatnonzero(v == 0):
        nxt = nz[nz > i]
        out.append((float(edges[i]), int(np.sign(v[nxt[0]])) if nxt.size else 0))
    for i, j in zip(nz[:-1], nz[1:]):
        if v[i] * v[j] < 0 and j == i + 1:
            lo, hi = edges[i], edges[j]
            g = lambda t, lo=lo, a=v[i], b=v[j]: f(t) or (a if t == lo else b)     # the ends' signs as found
            out.append((brentq(g, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps), int(np.sign(v[j]))))
    return sorted(out)


def _merge(points, tol=1e-7):
    """Merge crossings closer than ``tol`` rad (one crossing found twice, or a touch that rounding splits in two):
    their directions add up, so a touch counts for nothing in the Nyquist count."""
    out = []
    for th, v, s in sorted(points, key=lambda p: p[0]):
        if out and th - out[-1][0] < tol:
            out[-1] = (out[-1][0], out[-1][1], out[-1][2] + s)
        else:
            out.append((th, v, s))
    return out


def crossings(L) -> dict:
    """Every phase crossing (L real and negative) and gain crossing (``|L| = 1``) of a discrete loop, in frequency order.

    Both conditions are trigonometric polynomials on the unit circle; the roots of each near the circle (all of
    them: none is missed), with a coarse grid, split [0, pi] into brackets; each sign change of the condition
    evaluated on L itself (Im L at a phase crossing, ``log |L|`` at a gain crossing) is refined (``brentq``), and a phase
    crossing also needs Re L < 0.  Points where L is infinite (open-loop poles on the unit circle, such as the
    integrator) or ~0 are not crossings.  theta = 0 and the Nyquist frequency are phase crossings when L is real and
    negative there.  Crossings closer than 1e-7 rad are merged.

    Parameters
    ----------
    L : control.TransferFunction
        A discrete, proper SISO loop gain with a numeric sampling time.

    Returns
    -------
    dict
        ``phase``: list of (f_Hz, L) at each phase crossing; ``gain``: list of (f_Hz, L) at each gain crossing;
        ``phase_direction``: at each phase crossing +1 where Im L goes from negative to positive as the frequency
        rises through it (at theta = 0 and pi: as the unit circle is travelled counter-clockwise), -1 the other way,
        0 where the curve only touches the axis.

    Raises
    ------
    ValueError
        L not discrete, not SISO, not proper, ill-posed (L -> -1 as z -> infinity), real at every frequency or
        all-pass.

    Examples
    --------
    >>> L = control.tf([0, 0, 0.3], [1, -1, 0], 1.0)       # 0.3 / (z (z - 1))
    >>> c = crossings(L)
    >>> [(round(f, 4), round(v.real, 4)) for f, v in c["phase"]], [round(f, 4) for f, v in c["gain"]]
    ([(0.1667, -0.3)], [0.0479])
    """
    Ts = _sampling_time(L)
    n, d = _coefficients(L)
    if not np.any(n):                                              # L = 0: no crossing at all
        return {"phase": [], "phase_direction": [], "gain": []}
    scale = np.abs(d).sum()
    N_at, D_at = _on_circle(n), _on_circle(d)
    ev = lambda th: (N_at(th), D_at(th))

    def sin_angle(th):                       # sin(arg L): the sign of Im L, scaled; 0 where L is 0 or infinite
        N, D = ev(th)
        p = N * np.conj(D)
        with np.errstate(all="ignore"):
            return np.where(np.abs(p) > 0, p.imag / np.abs(p), 0.0)

    def log_gain(th):
        N, D = ev(th)
        with np.errstate(all="ignore"):
            return np.where((np.abs(N) > 0) & (np.abs(D) > 0), np.log(np.abs(N)) - np.log(np.abs(D)), 0.0)

    c = _laurent(n, d)
    h = c - c[::-1]                                                # 2j Im(N conj D) on the circle
    if not np.any(np.abs(h) > 1e-14 * np.abs(c).sum()):
        raise ValueError("L is real at every frequency (a constant gain?): its Nyquist curve lies on the real axis, "
                         "so it has no phase crossings to take margins at")
    m = np.arange(h.size) - (h.size - 1) // 2
    slope = (np.sign(np.sum(m * h)), np.sign(np.sum(m * h * (-1.0) ** np.abs(m))))   # of Im L at theta = 0 and pi
    phase = []
    for th, sign in _bracketed(_circle_angles(h), sin_angle, (slope[0], -slope[1])):
        N, D = ev(th)
        if abs(D) > 1e-9 * scale and abs(N) > 1e-9 * abs(D) and (N / D).real < 0 and 0 < th < np.pi:
            phase.append((th, complex((N / D).real, 0.0), sign))
    for th, rising in ((0.0, slope[0]), (np.pi, slope[1])):       # L is real there by symmetry
        N, D = ev(th)
        if abs(D) > 1e-9 * scale and abs(N) > 1e-9 * abs(D) and (N / D).real < 0:
            phase.append((th, complex((N / D).real, 0.0), int(rising)))
    g = _laurent(n, n) - _laurent(d, d)                            # |N|^2 - |D|^2 on the circle
    if not np.any(np.abs(g) > 1e-14 * (np.abs(_laurent(n, n)).sum() + np.abs(_laurent(d, d)).sum())):
        raise ValueError("|L| = 1 at every frequency (an all-pass loop): every frequency is a gain crossing")
    ends = (float(np.sign(np.sum(g))), float(np.sign(np.sum(g * (-1.0) ** np.abs(m)))))   # |N|^2 - |D|^2 at 0, pi
    gain = [(th, complex(np.divide(*ev(th))), s) for th, s in _bracketed(_circle_angles(g), log_gain, ends)
            if abs(ev(th)[1]) > 1e-9 * scale]
    to_f = lambda th: float(th / (2 * np.pi * Ts))
    phase, gain = _merge(phase), _merge(gain)
    return {"phase": [(to_f(th), v) for th, v, _ in phase], "phase_direction": [int(np.sign(s)) for _, _, s in phase],
            "gain": [(to_f(th), v) for th, v, _ in gain]}


def _sampling_time(L):
    if not isinstance(L, control.TransferFunction) or not L.isdtime(strict=True):
        raise ValueError("L must be a discrete-time python-control TransferFunction")
    if L.ninputs != 1 or L.noutputs != 1:
        raise ValueError(f"L must be SISO, got {L.noutputs} outputs x {L.ninputs} inputs")
    if L.dt is True or not L.dt > 0:
        raise ValueError("L must have a numeric sampling time (L.dt > 0, in s), not an unspecified one")
    return float(L.dt)


def _open_loop_poles(d):
    """(on the unit circle as [(theta, multiplicity, the other roots of d)] for 0 <= theta <= pi, the number outside).

    A multiple root on the circle (two integrators, say) comes back from ``numpy.roots`` split by up to about
    eps^(1/m): roots within 1e-3 of each other whose mean lies on the circle are taken as one pole of multiplicity m.
    """
    r = np.roots(d)
    cluster = [np.flatnonzero(np.abs(r - x) < 1e-3) for x in r]
    on = np.array([abs(abs(r[c].mean()) - 1) < _ON_CIRCLE for c in cluster], dtype=bool)
    poles, seen = [], set()
    for i in np.flatnonzero(on):
        c = tuple(cluster[i])
        centre = r[list(c)].mean()
        if c in seen or centre.imag < -_ON_CIRCLE:
            continue
        seen.add(c)
        th = float(abs(np.angle(centre))) if abs(centre.imag) > _ON_CIRCLE else (0.0 if centre.real > 0 else np.pi)
        poles.append((th, len(c), np.delete(r, list(c))))
    return poles, int(np.sum(~on & (np.abs(r) > 1)))


def nyquist_count(L, phase=None) -> dict:
    """The Nyquist criterion for a discrete loop: unstable open-loop poles, encirclements of -1, closed-loop verdict.

    The encirclements are counted where the Nyquist curve crosses the real axis left of -1, each crossing in the
    direction it is crossed: the crossings of :func:`crossings` with ``|L| > 1`` (those above theta = 0 and below pi
    twice, for the curve's mirror image), and those of the small arc by which the contour passes outside an
    open-loop pole on the unit circle (the integrator; the pole is counted as stable), evaluated on a dense grid of
    the arc.  With P open-loop poles outside the unit circle and W counter-clockwise encirclements, the closed loop
    has Z = P - W roots outside: stable iff Z = 0.

    Parameters
    ----------
    L : control.TransferFunction
        A discrete, proper SISO loop gain.
    phase : list, optional
        ``crossings(L)["phase"]`` and its directions, if already computed: ``(phase, phase_direction)``.

    Returns
    -------
    dict
        ``open_loop_unstable_poles`` (P), ``encirclements`` (W, counter-clockwise), ``closed_loop_unstable_poles``
        (Z) and ``closed_loop_stable``.

    Examples
    --------
    >>> nyquist_count(control.tf([0, 1], [1, -1.5], 1.0))     # 1 / (z - 1.5): P = 1, encircled once
    {'open_loop_unstable_poles': 1, 'encirclements': 1, 'closed_loop_unstable_poles': 0, 'closed_loop_stable': True}
    """
    Ts = _sampling_time(L)
    n, d = _coefficients(L)
    if phase is None:
        c = crossings(L)
        phase = (c["phase"], c["phase_direction"])
    on_circle, P = _open_loop_poles(d)
    W, skip = 0, []
    for th, _, others in on_circle:
        p = np.exp(1j * th)
        near = np.r_[others, np.roots(n + d)] if np.any(n + d) else others
        gap = np.abs(near - p)
        eps = 1e-3 * min(1.0, gap[gap > 1e-9].min(initial=1.0))     # the arc holds no other pole or closed-loop root
        delta = 2 * np.arcsin(eps / 2)                               # the arc meets the unit circle at th +- delta
        skip.append((th, delta))
        psi = np.linspace(-(np.pi + delta) / 2, (np.pi + delta) / 2, 4000)    # even: psi = 0, where L is real, is not on it
        z = p + eps * np.exp(1j * (th + psi))
        with np.errstate(all="ignore"):
            v = np.polyval(n, z) / np.polyval(d, z)
        k = np.flatnonzero((np.sign(v.imag[:-1]) * np.sign(v.imag[1:]) < 0) & (np.minimum(v.real[:-1], v.real[1:]) < -1))
        W += (2 if 1e-12 < th < np.pi - 1e-12 else 1) * int(np.sum(np.where(v.imag[k] > 0, 1, -1)))
    for (f, v), rising in zip(*phase):
        th = 2 * np.pi * f * Ts
        if abs(v) > 1 and not any(abs(th - t) < dl for t, dl in skip):
            interior = 1e-12 < th < np.pi - 1e-12
            W += (2 if interior else 1) * (-rising)        # falling through the ray left of -1: counter-clockwise
    return {"open_loop_unstable_poles": P, "encirclements": int(W), "closed_loop_unstable_poles": int(P - W),
            "closed_loop_stable": bool(P - W == 0)}


def _modulus(n, d):
    """(min |1 + L|, theta there): |1 + L| (evaluated on L) at the stationary points of |N + D|^2 / |D|^2 (the roots
    near the unit circle of its derivative's numerator), on the coarse grid and at theta = 0, pi; the best few
    refined by a bounded search between their neighbours (the roots crowd, and lose accuracy, near an integrator)."""
    A, B = _laurent(n + d, n + d), _laurent(d, d)
    m = np.arange(A.size) - (A.size - 1) // 2
    th = np.unique(np.r_[0.0, np.pi, _GRID, _circle_angles(np.convolve(m * A, B) - np.convolve(A, m * B))])
    with np.errstate(all="ignore"):          # |1 + L| is infinite at a pole on the circle (the integrator)
        N_at, D_at = _on_circle(n), _on_circle(d)
        dist = lambda t: np.abs(1 + N_at(t) / D_at(t))
        values = np.where(np.isfinite(dist(th)), dist(th), np.inf)
        best = [(float(values[k]), float(th[k])) for k in range(th.size)]
        for k in np.argsort(values)[:2]:
            lo, hi = th[max(k - 1, 0)], th[min(k + 1, th.size - 1)]
            res = minimize_scalar(lambda t: float(dist(t)), bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
            if np.isfinite(res.fun):
                best.append((float(res.fun), float(res.x)))
    return min(best)


def margins(L) -> dict:
    """Every gain- and phase-margin crossing of a discrete loop, the smallest margins, the modulus and delay margins
    and the Nyquist verdict.

    The crossings are :func:`crossings`'s (all of them, each checked on L).  As MATLAB's and Octave's ``margin``
    do, the summary margins are the smallest over the crossings: the gain margin nearest 0 dB (a negative one is a
    gain *reduction* that destabilises) and the phase margin nearest 0 deg; ``gain_increase_dB`` and
    ``gain_reduction_dB`` give the nearest on each side.  The delay margin is the smallest delay that destabilises the
    loop: (pm mod 360 deg) / w_c over the gain crossings, or less where ``|L(-1)| > 1`` (a delay flips L(-1): see
    :func:`_delay_margin`, said in ``note``), every whole-sample delay below it checked on the closed loop's roots
    (up to 256 samples).  The modulus margin
    ``min |1 + L| = 1 / ||S||_inf`` is taken over every stationary point of ``|1 + L|``, not a grid.  An open-loop unstable
    loop is judged by :func:`nyquist_count`: its margins are kept when the closed loop is stable (they are then the
    changes that destabilise it) and marked in ``note``; for an unstable closed loop the classical margins are NaN.

    Parameters
    ----------
    L : control.TransferFunction
        A discrete, proper SISO loop gain with a numeric sampling time.

    Returns
    -------
    dict
        ``gm_dB``, ``gm_f_Hz`` (every phase crossing, in frequency order) and ``pm_deg``, ``pm_f_Hz`` (every gain
        crossing); ``gain_margin_dB``, ``gain_margin_f_Hz``, ``phase_margin_deg``, ``phase_margin_f_Hz`` (the
        smallest; inf and NaN where there is no crossing); ``gain_increase_dB`` (the smallest positive gain margin,
        inf if none) and ``gain_reduction_dB`` (the negative one nearest 0 dB, -inf if none);
        ``modulus_margin``, ``modulus_margin_f_Hz``;
        ``delay_margin_s``, ``delay_margin_samples``; the keys of :func:`nyquist_count`; ``note`` (plain words, empty
        for an open-loop stable loop with a stable closed loop).

    Examples
    --------
    >>> m = margins(control.tf([0, 0, 0.3], [1, -1, 0], 1.0))     # 0.3 / (z (z - 1))
    >>> round(m["gain_margin_dB"], 2), round(m["phase_margin_deg"], 1), round(m["delay_margin_samples"], 2)
    (10.46, 64.1, 3.72)
    >>> m["closed_loop_stable"], m["note"]
    (True, '')
    """
    Ts = _sampling_time(L)
    n, d = _coefficients(L)
    c = crossings(L)
    ny = nyquist_count(L, (c["phase"], c["phase_direction"]))
    gm = [(float(-20 * np.log10(abs(v))), f) for f, v in c["phase"]]
    pm = [(float(np.degrees(np.angle(v))) + 180.0, f) for f, v in c["gain"]]
    pm = [(p - 360.0 if p > 180 else p, f) for p, f in pm]
    mm, th_mm = _modulus(n, d)
    delays = [np.radians(p % 360.0) / (2 * np.pi * f) for p, f in pm if f > 0]
    out = {"gm_dB": [g for g, _ in gm], "gm_f_Hz": [f for _, f in gm],
           "pm_deg": [p for p, _ in pm], "pm_f_Hz": [f for _, f in pm],
           "gain_margin_dB": float("inf"), "gain_margin_f_Hz": float("nan"),
           "gain_increase_dB": min((g for g, _ in gm if g > 0), default=float("inf")),
           "gain_reduction_dB": max((g for g, _ in gm if g < 0), default=float("-inf")),
           "phase_margin_deg": float("inf"), "phase_margin_f_Hz": float("nan"),
           "modulus_margin": mm, "modulus_margin_f_Hz": th_mm / (2 * np.pi * Ts),
           "delay_margin_s": float(min(delays)) if delays else float("inf"), **ny, "note": ""}
    notes = []
    if gm:
        out["gain_margin_dB"], out["gain_margin_f_Hz"] = min(gm, key=lambda g: abs(g[0]))
    if pm:
        out["phase_margin_deg"], out["phase_margin_f_Hz"] = min(pm, key=lambda p: abs(p[0]))
    P, Z = ny["open_loop_unstable_poles"], ny["closed_loop_unstable_poles"]
    if not Z:
        samples, why = _delay_margin(n, d, out["delay_margin_s"] / Ts)
        out["delay_margin_s"] = samples * Ts
        if why:
            notes.append(why)
    out["delay_margin_samples"] = out["delay_margin_s"] / Ts
    if Z:
        for k in ("gain_margin_dB", "gain_margin_f_Hz", "gain_increase_dB", "gain_reduction_dB", "phase_margin_deg",
                  "phase_margin_f_Hz", "delay_margin_s", "delay_margin_samples"):
            out[k] = float("nan")
        notes.append(f"the closed loop is unstable ({Z} root{'s' * (Z != 1)} outside the unit circle, by the Nyquist "
                     f"count): gain, phase and delay margins mean nothing here")
    elif P:
        notes.append(f"open-loop unstable ({P} pole{'s' * (P != 1)} outside the unit circle), closed loop stable: the "
                     f"Nyquist curve encircles -1 {P} time{'s' * (P != 1)} counter-clockwise; each margin is the "
                     f"change that destabilises it (gain_increase_dB and gain_reduction_dB: a larger and a smaller "
                     f"gain)")
    out["note"] = "; ".join(notes)
    return out


def _delay_margin(n, d, classical):
    """(the delay margin in samples, why, where not the classical one) of a loop n / d (descending in z) whose closed
    loop is stable.

    The classical margin (pm mod 360 deg) / w_c turns a gain crossing onto -1 by the phase lag e^(-j w tau).  At the
    Nyquist frequency a delay acts otherwise: there L(-1) is real, a whole sample of delay flips its sign, and a
    fraction phi of a sample through a zero-order hold, (1 - phi) + phi z^-1, scales it by 1 - 2 phi.  Where
    |L(-1)| > 1, L(-1) (1 - 2 phi) reaches -1 at phi = (1 + 1 / L(-1)) / 2 (L(-1) > 0) or (1 - 1 / |L(-1)|) / 2
    (L(-1) < 0), within the first sample.  The margin is the smaller of the two; each whole-sample delay below it is
    then checked on the closed loop's characteristic polynomial d z^k + n (Schur-Cohn), and the first that
    destabilises, if any, is the margin.
    """
    margin, why = classical, ""
    dm1, nm1 = float(np.polyval(d, -1.0)), float(np.polyval(n, -1.0))
    if nm1 != 0:
        Lm1 = nm1 / dm1 if dm1 != 0 else float("inf")          # a pole at z = -1: half a sample cancels it
        if abs(Lm1) > 1:
            phi = (1 + 1 / Lm1) / 2 if Lm1 > 0 else (1 - 1 / abs(Lm1)) / 2
            if phi < margin:
                margin = phi
                why = (f"the delay margin is set at the Nyquist frequency, where |L(-1)| = {abs(Lm1):.3g} > 1: a delay of "
                       f"{phi:.3g} samples through a zero-order hold, (1 - phi) + phi z^-1, takes L(-1) to -1 (a whole "
                       f"sample flips its sign)")
    if not np.isfinite(margin):          # no gain crossing and |L| < 1 throughout: no delay destabilises (small gain)
        return float(margin), why
    ks = np.arange(1, int(min(np.ceil(margin * (1 - 1e-9)) - 1, _WHOLE_DELAYS)) + 1)     # k below the margin
    if ks.size:
        rows = np.zeros((ks.size, d.size + ks[-1]))
        for i, k in enumerate(ks):
            rows[i, : d.size + k] = np.polyadd(np.r_[d, np.zeros(k)], n)     # d z^k + n, descending in z
        bad = np.flatnonzero(~schur_cohn_stable(rows))
        if bad.size:
            k = int(ks[bad[0]])
            return float(k), f"{k} whole sample{'s' * (k != 1)} of delay destabilise the closed loop (its roots)"
    return float(margin), why


_WHOLE_DELAYS = 256    # whole-sample delays checked on the closed loop's roots below a delay margin


def margin_summary(Ai, B, controllers, Ts) -> pd.DataFrame:
    """The smallest gain and phase margins, the modulus and delay margins and the Nyquist verdict of each
    controller's loop B G / (Â F), one row each (:func:`margins`).

    The smallest margins are taken over every crossing, as MATLAB's and Octave's ``margin`` do; Table 7.1 prints
    the first (lowest-frequency) crossings, which the 07a notebook takes from ``margins(L)["gm_dB"][0]`` and names
    so.  A controller whose F has a root outside the unit circle makes the loop open-loop unstable: its row keeps
    its margins when the Nyquist count finds the closed loop stable, and says so in ``note [-]``.

    Parameters
    ----------
    Ai, B : array_like
        The design plant with its integrator, Â = A (1 - z^-1), and B̂.
    controllers : dict
        name -> (F, G, P), as :func:`rgo.design.controller_family` returns ((F, G) is enough).
    Ts : float
        The sampling time (s); the thesis's notebooks pass :data:`rgo.data.TS`.

    Returns
    -------
    pandas.DataFrame
        Columns ``controller [-]``, ``gain margin [dB]``, ``gm at [Hz]``, ``phase margin [deg]``, ``pm at [Hz]``,
        ``modulus margin [-]``, ``delay margin [samples]``, ``unstable open-loop poles [-]``, ``closed loop [-]``
        (``stable`` or ``unstable``, by the Nyquist count), ``note [-]``.

    Examples
    --------
    >>> Ai, B, T, C = thesis_design()
    >>> row = margin_summary(Ai, B, {"min": C["min"]}, TS).iloc[0]
    >>> round(float(row["gain margin [dB]"]), 1), round(float(row["phase margin [deg]"]), 1), row["closed loop [-]"]
    (11.7, 47.7, 'stable')
    """
    rows = []
    for name, (F, G) in _controllers(controllers).items():
        m = margins(loop(Ai, B, F, G, Ts))
        rows.append({"controller [-]": name, "gain margin [dB]": m["gain_margin_dB"], "gm at [Hz]": m["gain_margin_f_Hz"],
                     "phase margin [deg]": m["phase_margin_deg"], "pm at [Hz]": m["phase_margin_f_Hz"],
                     "modulus margin [-]": m["modulus_margin"], "delay margin [samples]": m["delay_margin_samples"],
                     "unstable open-loop poles [-]": m["open_loop_unstable_poles"],
                     "closed loop [-]": "stable" if m["closed_loop_stable"] else "unstable", "note [-]": m["note"]})
    return pd.DataFrame(rows)


def noise_responses(Ai, B, F, G, f_Hz, Ts, *, integral) -> dict:
    """``|e -> u| = |G / T|`` and ``|e -> y| = |R / T|`` with T = Â F + B G, on a frequency grid (Hz).

    Here e is the ARX equation error of A y = B u + e. The loop follows :func:`rgo.design.loop_polynomials`'s
    convention, as :func:`rgo.design.closed_loop` does: by default the controller is F (1 - z^-1) u = H r - G y
    (R = F (1 - z^-1)) and ``Ai`` = A (1 - z^-1); with ``integral=False`` ``Ai`` is the plant's own A and R = F.
    The magnitudes are those of :func:`rgo.design.closed_loop`'s "e->u" and "e->y".

    Parameters
    ----------
    Ai : array_like
        The design model with its integrator, A(z^-1) (1 - z^-1).
    B : array_like
        B(z^-1), its delay as leading zeros.
    F : array_like
        The controller's F(z^-1), monic.
    G : array_like
        The controller's G(z^-1).
    f_Hz : array_like
        Frequencies (Hz).
    Ts : float
        Sampling time (s); the thesis's notebooks pass :data:`rgo.data.TS`.
    integral : bool
        Whether the controller holds the integrator that ``Ai`` carries (the thesis's loops do).

    Returns
    -------
    dict
        ``{"e->u": magnitudes, "e->y": magnitudes}``.
    """
    Ts = checks.positive("Ts", Ts)
    p = design.loop_polynomials(poly.check("Ai", Ai, monic=True), B, F, G, integral=integral)
    w = 2 * np.pi * checks.array("f_Hz", f_Hz) * Ts
    ev = lambda q: poly.on_unit_circle(q, w)
    Tc = ev(p["T"]) * p["T0"]                 # A F + B G itself: T0 = 1 + B[0] G[0] for a plant without delay
    return {"e->u": np.abs(ev(p["S"]) / Tc), "e->y": np.abs(ev(p["R"]) / Tc)}


def _controllers(controllers) -> dict:
    """name -> (F, G, ...) checked: a dict of tuples whose first two entries are F (monic) and G."""
    if not isinstance(controllers, dict):
        raise TypeError(f"controllers must be a dict name -> (F, G, P) (or (F, G)), got {type(controllers).__name__}")
    out = {}
    for name, c in controllers.items():
        if not isinstance(c, (tuple, list)) or len(c) < 2:
            raise ValueError(f"controllers[{name!r}] must be (F, G) or (F, G, P), got {c!r:.80}")
        out[name] = (poly.check(f"controllers[{name!r}] F", c[0], monic=True),
                     poly.check(f"controllers[{name!r}] G", c[1]))
    return out



def max_root_magnitude(A, B, F, G) -> float:
    """Largest ``|root|`` of (A (1 - z^-1)) F + B G: the loop with the true plant B/A under a designed controller.

    Parameters
    ----------
    A, B : array_like
        The true plant (without the integrator).
    F : array_like
        The controller's F(z^-1), monic.
    G : array_like
        The controller's G(z^-1).

    Returns
    -------
    float
        The largest root magnitude.

    Examples
    --------
    >>> F, G = design.diophantine([1, -1.5, 0.5], [0, 1], [1, -0.5])     # for 1 / (1 - 0.5 z^-1), with the integrator
    >>> round(max_root_magnitude([1, -0.5], [0, 1], F, G), 6)         # the designed loop: T's root 0.5
    0.5
    >>> round(max_root_magnitude([1, -0.9], [0, 1], F, G), 6)         # pole at 0.9: z^2 - 0.9 z + 0.4, |z| = sqrt(0.4)
    0.632456
    """
    Ai = design.with_integrator(A)
    return float(np.abs(design.characteristic_roots(Ai, B, F, G)).max())


def _stack_conv(P, q):
    """Convolve each row of P (n x k) with the 1-D q."""
    n, k = P.shape
    out = np.zeros((n, k + q.size - 1))
    for j, c in enumerate(q):
        out[:, j:j + k] += c * P
    return out


def _stacked_characteristic(A_stack, B_stack, F, G, integrator=True):
    """Rows of (A_i (1 - z^-1)) F + B_i G (A_i F + B_i G without the integrator), normalised to a leading 1, with
    all-zero trailing columns dropped."""
    A_stack, B_stack = (np.atleast_2d(checks.array(n, v, ndim=(1, 2))) for n, v in (("A_stack", A_stack), ("B_stack", B_stack)))
    F, G = poly.check("F", F, monic=True), poly.check("G", G)
    if A_stack.shape[0] != B_stack.shape[0]:
        raise ValueError(f"A_stack and B_stack must have the same number of rows, got {A_stack.shape[0]} and {B_stack.shape[0]}")
    if not np.allclose(A_stack[:, 0], 1):
        raise ValueError("every A in A_stack must be monic")
    Ai = _stack_conv(A_stack, np.array([1.0, -1.0])) if integrator else A_stack
    c1 = _stack_conv(Ai, F)
    c2 = _stack_conv(B_stack, G)
    m = max(c1.shape[1], c2.shape[1])
    c = np.pad(c1, ((0, 0), (0, m - c1.shape[1]))) + np.pad(c2, ((0, 0), (0, m - c2.shape[1])))
    # drop trailing columns that are zero for every plant (exact roots at the origin)
    nz = np.flatnonzero(np.abs(c).max(axis=0) > 1e-12)
    c = c[:, : nz[-1] + 1]
    return c / c[:, :1]


def stacked_max_roots(A_stack, B_stack, F, G) -> np.ndarray:
    """Largest closed-loop root magnitude for a stack of plants, by companion matrices and one batched ``eigvals``.

    Use it where the largest root itself is wanted; for stable or not, :func:`stacked_stable` needs no eigenvalues.

    Parameters
    ----------
    A_stack : (n, na + 1) array
        Rows monic A (without integrator).
    B_stack : (n, nb + 1) array
        Rows B, with their delay.
    F, G : array_like
        The controller.

    Returns
    -------
    numpy.ndarray of shape (n,)
        The largest root magnitude per plant.
    """
    return _companion_max_roots(_stacked_characteristic(A_stack, B_stack, F, G))


def _companion_max_roots(c):
    """The largest root magnitude of each row of monic characteristic polynomials, by companion matrices."""
    k = c.shape[1] - 1
    comp = np.zeros((c.shape[0], k, k))
    comp[:, 0, :] = -c[:, 1:]
    comp[:, np.arange(1, k), np.arange(k - 1)] = 1.0
    return np.abs(np.linalg.eigvals(comp)).max(axis=1)


def schur_cohn_stable(c) -> np.ndarray:
    """Whether every root of each row's polynomial lies strictly inside the unit circle (Schur-Cohn-Jury test).

    Each row holds c_0 + c_1 z^-1 + ... + c_k z^-k (the workbook's convention), i.e. the polynomial
    c_0 z^k + ... + c_k in z.  The test needs no roots: with the reflection coefficient r = c_k / c_0, the
    polynomial is Schur stable iff ``|r| < 1`` and the degree-(k-1) polynomial (c_0 p(z) - c_k p*(z)) / z (p* the
    reversed polynomial) is Schur stable.  All rows are reduced together, one degree per step.

    Parameters
    ----------
    c : array_like, (n, k + 1) or (k + 1,)
        Polynomial coefficients, ascending powers of z^-1, c_0 != 0.

    Returns
    -------
    numpy.ndarray of bool, shape (n,)
        True where the row's polynomial is Schur stable.

    Examples
    --------
    >>> schur_cohn_stable([[1, -1.5, 0.56], [1, -2.1, 1.1], [1, 0, 0.25]]).tolist()   # 0.7, 0.8 | 1.1, 1.0 | +-0.5j
    [True, False, True]
    """
    c = np.atleast_2d(checks.array("c", c, ndim=(1, 2))).copy()
    if c.shape[1] == 0 or np.any(c[:, 0] == 0) or not np.all(np.isfinite(c)):
        raise ValueError("c: each row needs a non-zero leading coefficient c_0 and finite coefficients")
    stable = np.ones(c.shape[0], dtype=bool)
    while c.shape[1] > 1:
        r = c[:, -1] / c[:, 0]
        stable &= np.abs(r) < 1
        c = (c - r[:, None] * c[:, ::-1])[:, :-1]     # c_0 p - c_k p*, divided by z (its constant term cancels)
        c[~stable] = 1.0                               # rows already unstable: keep them finite
    return stable


def stacked_stable(A_stack, B_stack, F, G) -> np.ndarray:
    """For a stack of plants, whether the closed loop under the controller (F, G) is stable (Schur-Cohn, no eigenvalues).

    Parameters
    ----------
    A_stack : (n, na + 1) array
        Rows monic A (without integrator).
    B_stack : (n, nb + 1) array
        Rows B, with their delay.
    F, G : array_like
        The controller.

    Returns
    -------
    numpy.ndarray of bool, shape (n,)
        True where the closed loop is stable.
    """
    return schur_cohn_stable(_stacked_characteristic(A_stack, B_stack, F, G))


def monte_carlo(theta, cov, controllers, n=10000, seed=0, *, na, nk, integral=None, max_roots=False) -> pd.DataFrame:
    """Fraction of plants drawn from N(theta, cov) (ARX parameters [a.., b..]) that each controller keeps stable.

    Stability is decided by the Schur-Cohn test on the whole stack at once (:func:`stacked_stable`); the roots
    themselves are computed only when ``max_roots`` asks for their median.

    Parameters
    ----------
    theta : array_like
        The ARX parameters [a_1..a_na, b_nk..].
    cov : array_like
        Their covariance.
    controllers : dict
        name -> an :class:`rgo.rst.Controller` (its R and S, as designed, integral or not), or the thesis's
        (F, G, P) as :func:`rgo.design.controller_family` returns them ((F, G) is enough), with ``integral`` said.
    n : int
        Plants drawn.
    seed : int
        The random seed.
    na, nk : int
        Degree of A and delay of B: the identified model's own (the thesis's notebooks pass its 4 and 2).
    integral : bool, optional
        For (F, G) entries, whether the loop puts the integrator 1 - z^-1 in front of F (the thesis's loop:
        R = (1 - z^-1) F, S = G) or not (R = F, S = G); required where an entry is a tuple, unused for a Controller.
    max_roots : bool
        Also report the median of the largest closed-loop root (companion matrices and ``eigvals``; slower).

    Returns
    -------
    pandas.DataFrame
        One row per controller: ``controller``, ``stable_fraction`` (and ``median_max_root``).

    Examples
    --------
    >>> from rgo import rst
    >>> K = rst.rst_design(([1, -0.5], [0, 1.0]), [0.3], integral=False, Ts=0.1)
    >>> t = monte_carlo([-0.5, 1.0], np.diag([1e-4, 1e-4]), {"K": K}, n=200, na=1, nk=1)
    >>> float(t.stable_fraction[0])
    1.0
    >>> monte_carlo([-0.5, 1.0], np.diag([1e-4, 1e-4]), {"K": (K.R, K.S)}, n=200, na=1, nk=1)
    Traceback (most recent call last):
    ...
    ValueError: integral must be True or False where a controller is given as (F, G): whether the loop adds 1 - z^-1 in front of F (the thesis's loop) or not (F, G are then R, S); got None
    """
    theta = checks.array("theta", theta)
    cov = checks.array("cov", cov, ndim=2)
    if cov.shape != (theta.size, theta.size):
        raise ValueError(f"cov must be {theta.size} x {theta.size}, got {cov.shape}")
    if not np.allclose(cov, cov.T) or np.linalg.eigvalsh((cov + cov.T) / 2).min() < -1e-12 * max(1.0, np.abs(cov).max()):
        raise ValueError("cov must be a symmetric positive semi-definite covariance matrix")
    n = checks.integer("n", n, 1)
    na, nk = checks.integer("na", na), checks.integer("nk", nk, 1)
    if na >= theta.size:
        raise ValueError(f"na = {na} leaves no b parameter in theta (of {theta.size})")
    loops = _rs_controllers(controllers, integral)
    rng = np.random.default_rng(seed)
    draws = rng.multivariate_normal(theta, cov, size=n, method="eigh")
    A_stack = np.column_stack([np.ones(n), draws[:, :na]])
    B_stack = np.column_stack([np.zeros((n, nk)), draws[:, na:]])
    rows = []
    for name, (R, S, integrator) in loops.items():
        c = _stacked_characteristic(A_stack, B_stack, R, S, integrator=integrator)
        row = {"controller": name, "stable_fraction": float(np.mean(schur_cohn_stable(c)))}
        if max_roots:
            row["median_max_root"] = float(np.median(_companion_max_roots(c)))
        rows.append(row)
    return pd.DataFrame(rows)


def _rs_controllers(controllers, integral) -> dict:
    """name -> (R or F, S or G, whether the loop adds 1 - z^-1): a Controller's own R and S, or (F, G) with
    ``integral`` said."""
    from .rst import Controller
    if not isinstance(controllers, dict):
        raise TypeError(f"controllers must be a dict name -> rgo.rst.Controller or (F, G), got "
                        f"{type(controllers).__name__}")
    designed = {k: c for k, c in controllers.items() if isinstance(c, Controller)}
    tuples = _controllers({k: c for k, c in controllers.items() if k not in designed})
    if tuples and not isinstance(integral, bool):
        raise ValueError("integral must be True or False where a controller is given as (F, G): whether the loop "
                         "adds 1 - z^-1 in front of F (the thesis's loop) or not (F, G are then R, S); got "
                         f"{integral!r}")
    return {k: (designed[k].R, designed[k].S, False) if k in designed else (*tuples[k], integral)
            for k in controllers}
