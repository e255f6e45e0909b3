"""Polynomials in the backward shift operator z^-1, the workbook's one convention for them.

A polynomial is a 1-D numpy array of coefficients in ascending powers of z^-1: ``A[0] == 1`` for a monic one,
``B`` with its delay as leading zeros. :func:`check` validates one (naming it in every error), :func:`to_tf` makes
python-control's transfer function of a ratio, and :func:`on_unit_circle` evaluates one at z = e^(j w), which the
frequency responses of :mod:`rgo.design`, :mod:`rgo.robust` and the chapters share.
"""

from __future__ import annotations

import math

import control
import numpy as np

from . import checks


def check(name, p, *, monic=False, strictly_proper=False):
    """Validate a polynomial in z^-1 (1-D, non-empty, finite; optionally monic or strictly proper), naming it in errors.

    Parameters
    ----------
    name : str
        The polynomial's name, for messages.
    p : array_like
        Its coefficients.
    monic : bool
        Require p[0] == 1.
    strictly_proper : bool
        Require p[0] == 0.

    Returns
    -------
    numpy.ndarray
        p as a float array.

    Examples
    --------
    >>> check("A", [2, 1], monic=True)
    Traceback (most recent call last):
    ...
    ValueError: A must be monic (A[0] == 1), got A[0] = 2.0
    """
    try:
        p = checks.array(name, p)
    except ValueError as exc:
        if "NaN" in str(exc):
            raise
        raise ValueError(f"{name} must be a non-empty 1-D array of coefficients (ascending powers of z^-1)") from None
    if monic and p[0] != 1:
        raise ValueError(f"{name} must be monic ({name}[0] == 1), got {name}[0] = {float(p[0])!r}")
    if strictly_proper and p[0] != 0:
        raise ValueError(f"{name} must be strictly proper ({name}[0] == 0: at least one sample of delay)")
    return p


def to_tf(num, den, Ts) -> control.TransferFunction:
    """The transfer function num(z^-1) / den(z^-1) sampled at ``Ts``, as python-control's ``TransferFunction``.

    Parameters
    ----------
    num, den : array_like
        Numerator and denominator, in python-control's order, as coefficients in ascending powers of z^-1 (padded
        to the same length: z^-1 is then z^(n-1) / z^n); a plant B/A is ``to_tf(B, A, Ts)``.
    Ts : float
        The sampling time (s).

    Returns
    -------
    control.TransferFunction
        The same ratio in positive powers of z.

    Examples
    --------
    >>> g = to_tf([0, 0.5], [1, -0.5], 0.04)
    >>> float(g.dcgain())
    1.0
    """
    num, den = check("num", num), check("den", den)
    if den[0] == 0:
        raise ValueError("den must have a non-zero first coefficient den[0] (ascending powers of z^-1): with den[0] = 0 "
                         "the ratio is not causal")
    Ts = checks.positive("Ts", Ts)
    n = max(num.size, den.size)
    return control.tf(np.pad(num, (0, n - num.size)), np.pad(den, (0, n - den.size)), Ts)


def from_tf(sys, Ts=None):
    """A plant given as python-control's transfer function, as the toolkit's polynomials in z^-1: ``(A, B, Ts)``.

    The inverse of :func:`to_tf`. A discrete transfer function is read as it is; a continuous one is sampled at
    ``Ts`` through a zero-order hold (python-control's ``sample_system``, the DAC holding each sample as the
    thesis's drive does).

    Parameters
    ----------
    sys : control.TransferFunction
        A single-input single-output plant, discrete (its ``dt`` the sampling time) or continuous.
    Ts : float, optional
        The sampling time (s): required for a continuous plant, and for a discrete one whose ``dt`` is ``True``
        (unspecified); for a discrete one with a ``dt`` of its own it may be given only equal to it.

    Returns
    -------
    A : numpy.ndarray
        The denominator, monic, ascending in z^-1.
    B : numpy.ndarray
        The numerator over the same power of z, ascending in z^-1: its delay as leading zeros (``B[0] == 0`` for a
        strictly proper plant, as the designs need).
    Ts : float
        The sampling time.

    Raises
    ------
    TypeError
        ``sys`` is not a python-control transfer function (a ``StateSpace`` is converted with ``control.ss2tf``).
    ValueError
        ``sys`` is not SISO, is improper (more zeros than poles), or ``Ts`` is missing, not positive, or differs
        from the plant's own ``dt``.

    Examples
    --------
    >>> import control
    >>> A, B, Ts = from_tf(control.tf([0.5, 1.0], [1, -1.6, 0.64], 0.1))
    >>> A.tolist(), B.tolist(), Ts
    ([1.0, -1.6, 0.64], [0.0, 0.5, 1.0], 0.1)
    >>> A, B, Ts = from_tf(control.tf([1], [1, 1]), Ts=0.1)     # 1/(s + 1) through a zero-order hold
    >>> A.round(4).tolist(), B.round(4).tolist()
    ([1.0, -0.9048], [0.0, 0.0952])
    """
    if not isinstance(sys, control.TransferFunction):
        raise TypeError(f"sys must be a control.TransferFunction (control.ss2tf converts a StateSpace), got "
                        f"{type(sys).__name__}")
    if sys.ninputs != 1 or sys.noutputs != 1:
        raise ValueError(f"sys must be single-input single-output, got {sys.noutputs} outputs x {sys.ninputs} inputs")
    _proper(sys)
    if sys.isctime():
        if Ts is None:
            raise ValueError("Ts must be given for a continuous sys: the sampling time of its zero-order hold")
        Ts = checks.positive("Ts", Ts)
        sys = control.sample_system(sys, Ts, method="zoh")
    else:
        own = None if sys.dt is True else float(sys.dt)
        if Ts is None and own is None:
            raise ValueError("Ts must be given: sys is discrete with an unspecified sampling time (dt=True)")
        Ts = own if Ts is None else checks.positive("Ts", Ts)
        if own is not None and not math.isclose(Ts, own, rel_tol=1e-12):
            raise ValueError(f"Ts = {Ts:g} differs from sys's own sampling time dt = {own:g}")
    num, den = _proper(sys)
    A = den / den[0]
    B = np.r_[np.zeros(den.size - num.size), num / den[0]]
    return A, B, float(Ts)


def _proper(sys):
    """The numerator and denominator of a SISO transfer function, leading zeros dropped; refused if improper."""
    num = np.trim_zeros(np.atleast_1d(np.asarray(sys.num[0][0], dtype=float)), "f")
    den = np.trim_zeros(np.atleast_1d(np.asarray(sys.den[0][0], dtype=float)), "f")
    if num.size == 0:
        num = np.zeros(1)
    if num.size > den.size:
        raise ValueError(f"sys must be proper: its numerator has degree {num.size - 1}, its denominator "
                         f"{den.size - 1}")
    return num, den


def vanishes_at_one(p) -> bool:
    """Whether p(1), the sum of the coefficients, is zero to within the rounding of that sum.

    A sum of n coefficients is computed with an error of up to about n eps times the sum of their magnitudes; a value within a few times
    that is zero (p has a root at z = 1), whatever the coefficients' size. Exact equality with 0 would take
    B = [0, 0.1, 0.2, -0.3], whose computed sum is 5.6e-17, for a polynomial without that root.

    Parameters
    ----------
    p : array_like
        Coefficients in ascending powers of z^-1.

    Returns
    -------
    bool
        True where p(1) is zero to rounding.

    Examples
    --------
    >>> vanishes_at_one([0, 0.1, 0.2, -0.3]), vanishes_at_one([1, -0.5])
    (True, False)
    """
    p = check("p", p)
    return bool(abs(p.sum()) <= 4 * p.size * np.finfo(float).eps * np.abs(p).sum())


def on_unit_circle(p, w) -> np.ndarray:
    """p(z^-1) at z = e^(j w): the polynomial's frequency response at the normalised frequencies ``w`` (rad/sample).

    Parameters
    ----------
    p : array_like
        Coefficients in ascending powers of z^-1.
    w : array_like
        Normalised frequencies, rad per sample (2 pi f Ts).

    Returns
    -------
    numpy.ndarray
        Complex values, one per frequency.

    Examples
    --------
    >>> on_unit_circle([1, -0.5], [0.0, np.pi]).real.tolist()
    [0.5, 1.5]
    """
    z1 = np.exp(-1j * checks.array("w", w))
    return np.polyval(check("p", p)[::-1], z1)
