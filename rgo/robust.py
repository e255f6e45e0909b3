"""Chapter 7a: robustness of the pole-placement loops: margins, sensitivity, noise, mismatch, Monte Carlo.

The loop is L = B G / (Â F), Â = A (1 - z^-1) the design plant with the
controller's integrator, sampled at Ts = 0.04 s.  Frequencies are returned in
Hz unless a name says otherwise.
"""

from __future__ import annotations

from functools import lru_cache

import control
import numpy as np
import pandas as pd

from . import design

TS = 0.04


@lru_cache(maxsize=1)
def thesis_design():
    """The §6.8 design: (Â, B̂, T, controllers) with controllers {"min", "np0".."np7"} -> (F, G, P).

    Â and B̂ are model 1 of Table 5.3 as reconstructed in Chapter 6 (it prints
    as Table 5.3 and reproduces Tables 6.1-6.3), Â with the integrator.
    """
    from . import data
    A1, B1 = data.table_5_3_model(1)
    T = design.poly_from_roots([0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j])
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
    C = thesis_design()[3]
    if order in ("min", "minimal"):
        return C["min"]
    if isinstance(order, (int, np.integer)) and not isinstance(order, bool) and f"np{order}" in C:
        return C[f"np{order}"]
    raise ValueError(f"no controller of order n_p = {order}: Tables 6.1-6.3 have the minimal order ('min') and n_p = 0..7")


def loop(Ai, B, F, G, Ts=TS) -> control.TransferFunction:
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
        Sampling time (s).

    Returns
    -------
    control.TransferFunction
        The loop gain.

    Raises
    ------
    ValueError
        A non-proper loop (more zeros than poles in z).
    """
    num = np.convolve(design._poly("B", B), design._poly("G", G))
    den = np.convolve(design._poly("Ai", Ai, monic=True), design._poly("F", F, monic=True))
    if num[0] != 0 and den[0] == 0:
        raise ValueError("the loop B G / (A F) is not proper")
    return design._tf(num, den, Ts)


def _freq(L, f_Hz):
    z = np.exp(1j * 2 * np.pi * np.asarray(f_Hz) * L.dt)
    return np.asarray(L(z)).ravel()


def margins(L, f_Hz=None) -> dict:
    """Every gain- and phase-margin crossing of a discrete loop, plus modulus and delay margins.

    Uses python-control's ``stability_margins(L, returnall=True)`` for the
    crossings (dropping the phase crossing at w = 0 that an integrator produces); the modulus margin 1/||S||_inf is computed on a dense grid up to
    the Nyquist frequency, and the delay margin is min(pm / wc) over the
    gain crossings (in seconds and samples).

    Parameters
    ----------
    L : control.TransferFunction
        A discrete loop gain.
    f_Hz : array_like, optional
        The frequency grid (Hz) for the modulus margin.

    Returns
    -------
    dict
        ``gm_dB``, ``gm_f_Hz`` (lists), ``pm_deg``, ``pm_f_Hz`` (lists),
        ``modulus_margin``, ``delay_margin_s``, ``delay_margin_samples``.
    """
    if not isinstance(L, control.TransferFunction) or not L.isdtime(strict=True):
        raise ValueError("L must be a discrete-time python-control TransferFunction")
    poles = L.poles()
    if np.any(np.abs(poles) > 1 + 1e-9):
        raise ValueError("the loop has open-loop poles outside the unit circle: margins are not meaningful here")
    import warnings
    with warnings.catch_warnings():   # python-control falls back to its 'frd' method near integrators; that is fine here
        warnings.simplefilter("ignore", UserWarning)
        gm, pm, sm, wpc, wgc, wms = control.stability_margins(L, returnall=True)
    Ts = L.dt
    gm, pm, wpc, wgc = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (gm, pm, wpc, wgc))
    keep_g = np.isfinite(gm) & (gm > 0) & (wpc > 1e-6)     # a phase crossing at w = 0 is an integrator's artefact
    keep_p = np.isfinite(pm)
    f = np.linspace(1e-4, 0.5 / Ts, 20000) if f_Hz is None else np.asarray(f_Hz)
    S = 1 / (1 + _freq(L, f))
    pm_rad = np.radians(pm[keep_p])
    wc = wgc[keep_p]
    dm = pm_rad / wc
    dm = dm[dm > 0]
    dms = float(dm.min()) if dm.size else float("inf")
    return {"gm_dB": (20 * np.log10(gm[keep_g])).tolist(), "gm_f_Hz": (wpc[keep_g] / (2 * np.pi)).tolist(),
            "pm_deg": pm[keep_p].tolist(), "pm_f_Hz": (wgc[keep_p] / (2 * np.pi)).tolist(),
            "modulus_margin": float(1 / np.abs(S).max()), "delay_margin_s": dms, "delay_margin_samples": dms / Ts}


def margin_summary(Ai, B, controllers) -> pd.DataFrame:
    """The first gain and phase crossings, modulus and delay margins of each controller's loop, one row each.

    For a reader's own design: a controller whose F has a root outside the unit circle makes the loop open-loop
    unstable, and the classical margins are then not meaningful (python-control's crossings say nothing about the
    encirclements the Nyquist criterion needs); such a row keeps its modulus margin and says why the rest is empty.

    Parameters
    ----------
    Ai, B : array_like
        The design plant with its integrator, Â = A (1 - z^-1), and B̂.
    controllers : dict
        name -> (F, G, P), as :func:`rgo.design.controller_family` returns.

    Returns
    -------
    pandas.DataFrame
        Columns ``controller [-]``, ``gain margin [dB]``, ``gm at [Hz]``, ``phase margin [deg]``, ``pm at [Hz]``,
        ``modulus margin [-]``, ``delay margin [samples]``, ``note [-]``.

    Examples
    --------
    >>> Ai, B, T, C = thesis_design()
    >>> row = margin_summary(Ai, B, {"min": C["min"]}).iloc[0]
    >>> round(float(row["gain margin [dB]"]), 1), round(float(row["phase margin [deg]"]), 1)
    (11.7, 47.7)
    """
    rows = []
    for name, (F, G, *_) in controllers.items():
        L = loop(Ai, B, F, G)
        row = {"controller [-]": name, "gain margin [dB]": np.nan, "gm at [Hz]": np.nan, "phase margin [deg]": np.nan,
               "pm at [Hz]": np.nan, "modulus margin [-]": np.nan, "delay margin [samples]": np.nan, "note [-]": ""}
        unstable = np.abs(design.roots_z(F)).max(initial=0.0) >= 1
        if unstable:
            f = np.linspace(1e-4, 0.5 / TS, 20000)
            row["modulus margin [-]"] = float(1 / np.abs(1 / (1 + _freq(L, f))).max())
            row["note [-]"] = "F has a root outside the unit circle: open-loop unstable, classical margins not meaningful"
        else:
            m = margins(L)
            if m["gm_dB"]:
                row["gain margin [dB]"], row["gm at [Hz]"] = m["gm_dB"][0], m["gm_f_Hz"][0]
            if m["pm_deg"]:
                row["phase margin [deg]"], row["pm at [Hz]"] = m["pm_deg"][0], m["pm_f_Hz"][0]
            row["modulus margin [-]"], row["delay margin [samples]"] = m["modulus_margin"], m["delay_margin_samples"]
        rows.append(row)
    return pd.DataFrame(rows)


def noise_responses(Ai, B, F, G, f_Hz, Ts=TS) -> dict:
    """``|e -> u| = |G / T|`` and ``|e -> y| = |F (1 - z^-1) / T|`` with T = Â F + B G, on a frequency grid (Hz).

    Here e is the ARX equation error of A y = B u + e and the controller is
    F (1 - z^-1) u = H r - G y, so Â F = A (1 - z^-1) F.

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
        Sampling time (s).

    Returns
    -------
    dict
        ``{"e->u": magnitudes, "e->y": magnitudes}``.
    """
    z1 = np.exp(-1j * 2 * np.pi * np.asarray(f_Hz) * Ts)
    ev = lambda p: np.polyval(np.asarray(p, dtype=float)[::-1], z1)
    Tc = ev(design.characteristic(Ai, B, F, G))
    Fint = np.convolve(F, [1.0, -1.0])
    return {"e->u": np.abs(ev(G) / Tc), "e->y": np.abs(ev(Fint) / Tc)}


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
    >>> F, G = design.diophantine([1, -0.5], [0, 1], [1, -0.2])
    >>> round(max_root_magnitude([1], [0, 1], F, G), 3) >= 0
    True
    """
    Ai = design.with_integrator(A)
    return float(np.abs(design.closed_loop_roots(Ai, B, F, G)).max())


def _stack_conv(P, q):
    """Convolve each row of P (n x k) with the 1-D q."""
    n, k = P.shape
    out = np.zeros((n, k + q.size - 1))
    for j, c in enumerate(q):
        out[:, j:j + k] += c * P
    return out


def _stacked_characteristic(A_stack, B_stack, F, G):
    """Rows of (A_i (1 - z^-1)) F + B_i G, normalised to a leading 1, with all-zero trailing columns dropped."""
    A_stack, B_stack = np.atleast_2d(np.asarray(A_stack, dtype=float)), np.atleast_2d(np.asarray(B_stack, dtype=float))
    if A_stack.shape[0] != B_stack.shape[0]:
        raise ValueError(f"A_stack and B_stack must have the same number of rows, got {A_stack.shape[0]} and {B_stack.shape[0]}")
    if not np.allclose(A_stack[:, 0], 1):
        raise ValueError("every A in A_stack must be monic")
    Ai = _stack_conv(A_stack, np.array([1.0, -1.0]))
    c1 = _stack_conv(Ai, np.asarray(F, dtype=float))
    c2 = _stack_conv(B_stack, np.asarray(G, dtype=float))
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
    c = _stacked_characteristic(A_stack, B_stack, F, G)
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
    c = np.atleast_2d(np.asarray(c, dtype=float)).copy()
    if c.shape[1] == 0 or np.any(c[:, 0] == 0) or not np.all(np.isfinite(c)):
        raise ValueError("each row needs a non-zero leading coefficient c_0 and finite coefficients")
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


def monte_carlo(theta, cov, controllers, n=10000, seed=0, na=4, nk=2, max_roots=False) -> pd.DataFrame:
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
        name -> (F, G, P).
    n : int
        Plants drawn.
    seed : int
        The random seed.
    na, nk : int
        Degree of A and delay of B.
    max_roots : bool
        Also report the median of the largest closed-loop root (companion matrices and ``eigvals``; slower).

    Returns
    -------
    pandas.DataFrame
        One row per controller: ``controller``, ``stable_fraction`` (and ``median_max_root``).
    """
    theta, cov = np.asarray(theta, dtype=float), np.asarray(cov, dtype=float)
    if cov.shape != (theta.size, theta.size):
        raise ValueError(f"cov must be {theta.size} x {theta.size}, got {cov.shape}")
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    rng = np.random.default_rng(seed)
    draws = rng.multivariate_normal(theta, cov, size=n, method="eigh")
    A_stack = np.column_stack([np.ones(n), draws[:, :na]])
    B_stack = np.column_stack([np.zeros((n, nk)), draws[:, na:]])
    rows = []
    for name, (F, G, _) in controllers.items():
        row = {"controller": name, "stable_fraction": float(np.mean(stacked_stable(A_stack, B_stack, F, G)))}
        if max_roots:
            row["median_max_root"] = float(np.median(stacked_max_roots(A_stack, B_stack, F, G)))
        rows.append(row)
    return pd.DataFrame(rows)
