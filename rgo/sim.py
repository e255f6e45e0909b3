"""Chapter 7b: a Python port of the Appendix A real-time control loop, and plants to close it around.

The port follows the C program's difference equations line by line:

    yl[0] = A/D reading (12 bits over +-10 V)
    e     = h ref - G[0] yl[0] - sum_{i>=1} G[i] yl[i]        (h = sum G)
    w[0]  = e - sum_{i>=1} F[i] w[i]
    u     = u + w[0]                                          (the integrator)
    u     = clamp(u, -10, 10);  D/A output (12 bits)
    shift the y and w histories

and the reference generator: ``ref1 = 2 sin(xref)`` (or a square wave),
``xref += dx`` per 40 ms sample, ``u2 = 0.5 u2 + 0.5 ref1``; the left leg
follows ``u2`` and the right leg ``-u2`` (antiphase).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import signal

from . import checks, data, design, poly

TS = data.TS   # the one home of the thesis's Ts is rgo.data
FULL_SCALE_V = 10.0


def quantise(v, bits=12, full_scale=FULL_SCALE_V):
    """A bipolar converter's reading: v rounded to ``2 full_scale / 2^bits`` and clipped to its range (C's 0..4095).

    Parameters
    ----------
    v : float or array_like
        Voltage (V).
    bits : int
        Converter resolution.
    full_scale : float
        Range +-full_scale (V).

    Returns
    -------
    float or numpy.ndarray
        The reading (V).

    Examples
    --------
    >>> float(quantise(1.0)), float(quantise(20.0))
    (1.0009765625, 9.9951171875)
    """
    bits, full_scale = checks.integer("bits", bits, 1), checks.positive("full_scale", full_scale)
    if isinstance(v, (str, bytes)) or v is None:
        raise TypeError(f"v must be a voltage or an array of them, got {v!r}")
    try:
        x = np.asarray(v)
    except (TypeError, ValueError):
        raise TypeError(f"v must be a voltage or an array of them, got {v!r}") from None
    if x.dtype.kind not in "biuf":
        raise TypeError(f"v must hold real numbers, got {x.dtype} values")
    if np.any(np.isnan(x)):
        raise ValueError("v holds NaN (a converter reads a voltage; inf is clipped to its range)")
    lsb = 2 * full_scale / 2 ** bits
    code = np.clip(np.round(x.astype(float) / lsb) + 2 ** (bits - 1), 0, 2 ** bits - 1)
    return (code - 2 ** (bits - 1)) * lsb


def _quantise_scalar(v: float, bits: int) -> float:
    """:func:`quantise` of one finite number with plain floats (the loop calls it twice a sample).

    Python's ``round`` rounds half to even like ``np.round``, and the other steps are the same float operations,
    so the result is the same number.
    """
    if not math.isfinite(v):
        return float(quantise(v, bits))
    lsb = 2 * FULL_SCALE_V / 2 ** bits
    code = min(max(round(v / lsb) + 2 ** (bits - 1), 0), 2 ** bits - 1)
    return (code - 2 ** (bits - 1)) * lsb


def reference(n, kind="sine", f_Hz=0.13, amplitude=2.0, Ts=TS, filtered=True):
    """The Appendix A reference: a sine (``2 sin(xref)``) or square wave, then the u2 = 0.5 u2 + 0.5 ref filter.

    Parameters
    ----------
    kind : {"sine", "square", "as_printed"}
        ``"as_printed"`` reproduces the printed C lines literally: ``if(ref1<=0) ref1=-4`` replaces the
        negative half of the sine by -4 (the printed code assigns ``ref1`` where ``refl`` was meant).
    f_Hz : float
        Frequency; the C program's increment per sample is dx = 2 pi f Ts.
    n : int
        Samples.
    Ts : float
        Sampling time (s); default the thesis's 0.04 s (:data:`rgo.data.TS`).
    amplitude : float
        Amplitude (V).
    filtered : bool
        Apply the C program's first-order filter.

    Returns
    -------
    numpy.ndarray
        The left leg's reference (the right leg's is its negative).

    Examples
    --------
    >>> r = reference(4, "square", f_Hz=1.0, amplitude=4.0, Ts=0.1)
    >>> r.tolist()
    [-2.0, 1.0, 2.5, 3.25]
    """
    n = checks.integer("n", n, 1)
    Ts, amplitude, f_Hz = checks.positive("Ts", Ts), checks.positive("amplitude", amplitude), checks.positive("f_Hz", f_Hz)
    if kind not in ("sine", "square", "as_printed"):
        raise ValueError(f"kind must be 'sine', 'square' or 'as_printed', got {kind!r}")
    if f_Hz >= 0.5 / Ts:
        raise ValueError(f"f_Hz must be in (0, {0.5 / Ts:g}) Hz for Ts = {Ts:g} s, got {f_Hz!r}")
    xref = np.mod(np.arange(n) * 2 * np.pi * f_Hz * Ts, 2 * np.pi)
    ref1 = amplitude * np.sin(xref)
    if kind == "square":
        ref1 = np.where(ref1 > 0, amplitude, -amplitude)
    elif kind == "as_printed":
        ref1 = np.where(ref1 > 0, ref1, -4.0)
    if not filtered:
        return ref1
    # u2 = 0.5 u2 + 0.5 ref1, updated before use: u2(k) = 0.5 u2(k-1) + 0.5 ref1(k)
    return signal.lfilter([0.5], [1.0, -0.5], ref1)


class ARXPlant:
    """A linear ARX plant A y = B u (no noise), stepped one sample at a time.

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), strictly proper.
    y0 : float
        The output at rest.
    """

    def __init__(self, A, B, y0=0.0):
        self.A = poly.check("A", A, monic=True)
        self.B = poly.check("B", B, strictly_proper=True)
        self.y = np.full(self.A.size, checks.real("y0", y0))
        self.u = np.zeros(self.B.size)

    def output(self) -> float:
        return float(self.y[0])

    def step(self, u: float) -> float:
        """Apply u(k); return y(k+1)."""
        self.u[1:] = self.u[:-1]   # shifted in place: np.r_ cost more than the arithmetic
        self.u[0] = u
        ynew = -self.A[1:] @ self.y[: self.A.size - 1] + self.B[1:] @ self.u[: self.B.size - 1]
        self.y[1:] = self.y[:-1]
        self.y[0] = ynew
        return float(ynew)


@dataclass
class FrictionLeg:
    """Model 1's dynamics with friction in the mechanism, saturation and measurement noise.

    The drive voltage u is limited to +-``u_max``; while the leg moves, Coulomb
    friction takes ``coulomb_V`` off the drive; once it is at rest (its output
    changed by less than ``rest_V`` in a sample), stiction holds it where it is
    until ``|u|`` exceeds ``stiction_V``.  The pot reading gets white noise of
    ``noise_V``.  Voltages are in the plant's input units (the drive command).

    Parameters
    ----------
    A, B : numpy.ndarray
        The linear model (model 1).
    coulomb_V, stiction_V : float
        Coulomb friction and breakaway drive (V).
    rest_V : float
        Output change below which the leg counts as at rest (V).
    u_max : float
        Drive saturation (V).
    noise_V : float
        Pot noise (V).
    seed : int
        Random seed of the noise.
    """

    A: np.ndarray
    B: np.ndarray
    coulomb_V: float = 0.15
    stiction_V: float = 0.4
    rest_V: float = 1e-3
    u_max: float = 10.0
    noise_V: float = 0.0
    seed: int = 0
    stuck: bool = field(default=True, init=False)

    def __post_init__(self):
        for name in ("coulomb_V", "stiction_V", "rest_V", "u_max", "noise_V"):
            v = checks.real(name, getattr(self, name))
            if v < 0:
                raise ValueError(f"{name} must be a non-negative finite number, got {v!r}")
        self._lin = ARXPlant(self.A, self.B)
        self._rng = np.random.default_rng(self.seed)
        self.stuck_samples = 0
        self.held = []          # per step: True when stiction held the leg

    def output(self) -> float:
        return self._lin.output() + (self._rng.normal(0, self.noise_V) if self.noise_V else 0.0)

    def step(self, u: float) -> float:
        u = min(max(float(u), -self.u_max), self.u_max)
        if self.stuck and abs(u) <= self.stiction_V:
            # stiction holds the leg: the output and the plant's memory stay where they are
            self._lin.u[:] = 0.0                     # no drive gets through
            self._lin.y[:] = self._lin.y[0]          # at rest where it stands
            self.stuck_samples += 1
            self.held.append(True)
            return self._lin.output()
        u_eff = np.sign(u) * max(abs(u) - self.coulomb_V, 0.0)
        before = self._lin.output()
        after = self._lin.step(u_eff)
        self.stuck = abs(after - before) < self.rest_V
        self.held.append(False)
        return after


@dataclass
class Replay:
    """One replay of the real-time loop.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times (s).
    ref : numpy.ndarray
        The reference.
    y : numpy.ndarray
        The measured output (V).
    u : numpy.ndarray
        The control signal (V).
    saturated : int
        Samples where u was clipped.
    """

    t: np.ndarray
    ref: np.ndarray
    y: np.ndarray
    u: np.ndarray
    saturated: int

    @property
    def tracking_rms(self) -> float:
        return float(np.sqrt(np.mean((self.y - self.ref) ** 2)))

    @property
    def effort_rms(self) -> float:
        return float(np.sqrt(np.mean((self.u - self.u.mean()) ** 2)))

    @property
    def effort_total_variation(self) -> float:
        return float(np.abs(np.diff(self.u)).sum())


def realtime_loop(plant, F, G, ref, *, u_limit=10.0, adc_bits=12, dac_bits=12, Ts=TS):
    """Run the Appendix A loop around ``plant`` for the reference ``ref`` (one leg).

    Parameters
    ----------
    plant : object with ``output()`` and ``step(u)``
        e.g. :class:`ARXPlant` or :class:`FrictionLeg`.
    F, G : array_like
        The controller arrays FL, GL of the C program (F monic, integrator not included).
    ref : array_like
        The reference per sample.
    adc_bits, dac_bits : int or None
        Converter resolution; None for an ideal converter.
    u_limit : float
        Saturation of u (V).
    Ts : float
        The loop's sampling time (s), which the replay's time axis counts in; default the thesis's 0.04 s
        (:data:`rgo.data.TS`).

    Returns
    -------
    Replay
        The replay: times, reference, output, control signal and saturated samples.

    Examples
    --------
    >>> r = realtime_loop(ARXPlant([1, -0.5], [0, 0.5]), [1], [0.5], np.ones(4), Ts=0.01, adc_bits=None, dac_bits=None)
    >>> r.t.tolist(), r.y.round(4).tolist()
    ([0.0, 0.01, 0.02, 0.03], [0.0, 0.25, 0.5625, 0.8281])
    """
    Ts = checks.positive("Ts", Ts)
    F, G = poly.check("F", F, monic=True), poly.check("G", G)
    try:
        ref = checks.array("ref", ref, min_size=2)
    except ValueError as exc:
        raise ValueError(f"ref must be a finite 1-D reference of at least 2 samples ({exc})") from None
    if not (callable(getattr(plant, "output", None)) and callable(getattr(plant, "step", None))):
        raise TypeError(f"plant must have output() and step(u) (an ARXPlant or a FrictionLeg), got {type(plant).__name__}")
    u_limit = checks.positive("u_limit", u_limit)
    adc = (lambda v: _quantise_scalar(float(v), adc_bits)) if adc_bits else float
    dac = (lambda v: _quantise_scalar(float(v), dac_bits)) if dac_bits else float
    h = float(G.sum())
    d1 = adc(plant.output())
    yl = np.full(G.size, d1)                  # "the same value in t=0 and all the previous values"
    wl = np.zeros(F.size)
    u = 0.0
    n = ref.size
    Y, U = np.zeros(n), np.zeros(n)
    sat = 0
    for k in range(n):
        yl[0] = adc(plant.output())
        fdbck = G[1:] @ yl[1:]
        fdfwd = F[1:] @ wl[1:]
        e = h * ref[k] - G[0] * yl[0] - fdbck
        wl[0] = e - fdfwd
        u = u + wl[0]
        if abs(u) > u_limit:
            sat += 1
            u = min(max(u, -u_limit), u_limit)
        Y[k], U[k] = yl[0], u
        plant.step(dac(u))
        wl[1:] = wl[:-1].copy()
        yl[1:] = yl[:-1].copy()
    return Replay(np.arange(n) * Ts, ref, Y, U, sat)


def linear_response(A, B, F, G, ref):
    """The linear closed loop of Chapter 6 for the same reference: y = B h / (A (1 - z^-1) F + B G) r, h = sum G.

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.
    F : array_like
        The controller's F(z^-1), monic.
    G : array_like
        The controller's G(z^-1).
    ref : array_like
        The reference.

    Returns
    -------
    numpy.ndarray
        y.
    """
    Ai = design.with_integrator(A)
    B, F, G = poly.check("B", B), poly.check("F", F, monic=True), poly.check("G", G)
    Tc = design.characteristic(Ai, B, F, G)
    h = float(np.sum(G))
    return signal.lfilter(h * B, Tc, checks.array("ref", ref))
