"""§5.1.2: why 10 ms sampling gave no consistent model and 40 ms did, shown by simulation.

A continuous plant with model 1's poles (each z-pole p mapped to s = ln(p) / 0.04)
and a 40 ms transport delay is driven by a PRBS; the leg's vibration, a lightly
damped mode shaken by random forces, and white pot noise are added to the output;
the 28 Hz RC filter is in front of the sampler.  The same experiment is sampled at
10 ms and at 40 ms, repeated with fresh noise, and identified by the order scan
each time.  What varies from repeat to repeat is what the thesis saw.
"""

from __future__ import annotations

import control
import numpy as np
import pandas as pd
from scipy import signal

from . import data, ident

#: §5.1.2's two sampling times: 10 ms, tried first, and the 40 ms the thesis kept
SAMPLING_TIMES = (float(data.inputs("design_inputs")["first_sampling_time_s"]), data.TS)

FINE_S = 0.002      # integration step of the "continuous" experiment


def _filter(sysd, u):
    """The response of a discrete SISO transfer function to ``u`` from rest, by ``scipy.signal.lfilter``.

    The same difference equation that ``control.forced_response`` steps through one sample at a time, in one call.

    Examples
    --------
    >>> sysd = control.c2d(control.tf([1.0], [1.0, 1.0]), 0.1, "zoh")
    >>> y = _filter(sysd, np.ones(50))
    >>> bool(np.allclose(y, control.forced_response(sysd, T=np.arange(50) * 0.1, U=np.ones(50)).outputs))
    True
    """
    num, den = (np.asarray(v, dtype=float).ravel() for v in control.tfdata(sysd))
    num = np.r_[np.zeros(den.size - num.size), num]      # both in descending powers of z: pad num to den's length
    return signal.lfilter(num, den, np.asarray(u, dtype=float))


def continuous_plant(A, B, Ts=data.TS, delay_s=data.TS):
    """A continuous transfer function with the poles of the discrete model B/A and its DC gain (delay separate).

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.
    Ts : float
        Sampling time (s); default the thesis's 0.04 s (:data:`rgo.data.TS`).
    delay_s : float
        The delay (s), returned separately.

    Returns
    -------
    tuple
        (control.TransferFunction, delay in s).
    """
    zp = np.roots(np.asarray(A, dtype=float))
    zp = zp[np.abs(zp) > 1e-9]
    sp = np.log(zp.astype(complex)) / Ts
    den = np.real(np.poly(sp))
    dc = ident.dc_gain(A, B)
    return control.tf([dc * den[-1]], den), delay_s


def experiment(Ts, seed, *, A, B, duration_s=120.0, amplitude=4.0, clock_s=0.12, vibration_Hz=7.0, vibration_zeta=0.03,
               vibration_V=0.3, noise_V=0.02, filter_Hz=28.4):
    """One synthetic identification run sampled at Ts: returns (u, y) at Ts (SYNTHETIC, not stored).

    Parameters
    ----------
    Ts : float
        Sampling time of the run (s).
    seed : int
        Random seed.
    A, B : array_like
        The discrete model whose poles the plant has.
    duration_s : float
        Length (s).
    amplitude : float
        PRBS amplitude (V).
    clock_s : float
        PRBS clock (s).
    vibration_Hz, vibration_zeta, vibration_V : float
        The leg's vibration mode: frequency, damping, rms (V).
    noise_V : float
        Pot noise (V).
    filter_Hz : float
        RC filter cut-off (Hz).

    Returns
    -------
    tuple of numpy.ndarray
        (u, y) at Ts, SYNTHETIC.
    """
    rng = np.random.default_rng(seed)
    G, delay = continuous_plant(A, B)
    n_fine = int(round(duration_s / FINE_S))
    u = ident.prbs(n_fine, amplitude, clock=int(round(clock_s / FINE_S)), seed=seed)
    d = int(round(delay / FINE_S))
    y = _filter(control.c2d(G, FINE_S, "zoh"), np.r_[np.zeros(d), u[:-d]])
    w = 2 * np.pi * vibration_Hz
    vib = control.c2d(control.tf([w * w], [1, 2 * vibration_zeta * w, w * w]), FINE_S, "zoh")
    shake = _filter(vib, rng.normal(0, 1, n_fine))
    shake = vibration_V * shake / shake.std()
    rc = control.c2d(control.tf([1], [1 / (2 * np.pi * filter_Hz), 1]), FINE_S, "zoh")
    meas = _filter(rc, y + shake)
    step = int(round(Ts / FINE_S))
    return u[::step], meas[::step] + rng.normal(0, noise_V, meas[::step].size)


def repeat_study(A, B, sampling_times=SAMPLING_TIMES, repeats=5, seed=0, na_range=range(1, 7), nb_range=range(1, 7),
                 nk_range=range(1, 6)):
    """Identify repeated runs at each sampling time; report the chosen structure and the model's time constants.

    The dominant pole of each identified model is mapped to a continuous time
    constant, tau = -Ts / ln|p|, so that 10 ms and 40 ms models can be compared.

    Parameters
    ----------
    A, B : array_like
        The model whose poles the plant has.
    sampling_times : tuple of float
        The sampling times compared (s).
    repeats : int
        Runs per sampling time.
    seed : int
        Seed of the first run.
    na_range, nb_range, nk_range : iterable of int
        The structures scanned.

    Returns
    -------
    pandas.DataFrame
        One row per run: the structure chosen, the model's dominant time constant, DC gain, largest pole and fit, and
        the validation loss of the thesis's structure (4, 4, 2) relative to the best of the scan.
    """
    rows = []
    for Ts in sampling_times:
        for r in range(repeats):
            u, y = experiment(Ts, seed + r, A=A, B=B)
            h = len(u) // 2
            scan = ident.order_scan(u[:h], y[:h], u[h:], y[h:], na_range, nb_range, nk_range, Ts=Ts)
            na, nb, nk = ident.select_structure(scan, tolerance=0.02)
            thesis = scan[(scan.na == 4) & (scan.nb == 4) & (scan.nk == 2)].loss_val
            m = ident.arx(u, y, na, nb, nk, Ts=Ts)
            p = np.abs(m.poles())
            p = p[(p > 1e-6) & (p < 1)]
            tau = float(-Ts / np.log(p.max())) if p.size else float("nan")
            rows.append({"Ts [s]": Ts, "repeat [-]": r, "na [-]": na, "nb [-]": nb, "nk [-]": nk,
                         "dominant time constant [s]": tau, "DC gain [-]": m.dcgain() if m.A.sum() != 0 else np.nan,
                         "max |pole| [-]": float(np.abs(m.poles()).max()),
                         "fit on other half [%]": ident.fit_percent(y[h:], ident.simulate(m.A, m.B, u)[h:]),
                         "(4, 4, 2) loss / best loss [-]": float(thesis.iloc[0] / scan.loss_val.min())
                         if len(thesis) else np.nan})
    return pd.DataFrame(rows)
