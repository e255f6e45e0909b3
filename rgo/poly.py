"""Polynomials in the backward shift operator z^-1, the workbook's one convention for them.

A polynomial is a 1-D numpy array of coefficients in ascending powers of z^-1: ``A[0] == 1`` for a monic one,
``B`` with its delay as leading zeros. :func:`check` validates one (naming it in every error), :func:`to_tf` makes
python-control's transfer function of a ratio, and :func:`on_unit_circle` evaluates one at z = e^(j w), which the
frequency responses of :mod:`rgo.design`, :mod:`rgo.robust` and the chapters share.
"""

from __future__ import annotations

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
    ValueError: A must be monic (A[0] == 1), got A[0] = 2
    """
    try:
        p = checks.array(name, p)
    except ValueError as exc:
        if "NaN" in str(exc):
            raise
        raise ValueError(f"{name} must be a non-empty 1-D array of coefficients (ascending powers of z^-1)") from None
    if monic and p[0] != 1:
        raise ValueError(f"{name} must be monic ({name}[0] == 1), got {name}[0] = {p[0]:g}")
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
