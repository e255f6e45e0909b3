"""The checks the methods share on what they are given: one home for each, so that a bad argument gets the same
clear message, naming it, wherever it is passed (the polynomials' own check is :func:`rgo.poly.check`)."""

from __future__ import annotations

import math
import numbers

import numpy as np


def positive(name: str, value) -> float:
    """``value`` as a float, refused by ``name`` unless it is a positive finite number.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : float
        What was given.

    Returns
    -------
    float
        The value.

    Examples
    --------
    >>> positive("R", 2)
    2.0
    >>> positive("R", -1)
    Traceback (most recent call last):
    ...
    ValueError: R must be a positive finite number, got -1
    """
    v = real(name, value, finite=False)
    if not math.isfinite(v) or v <= 0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return v


def real(name: str, value, *, finite=True) -> float:
    """``value`` as a float, refused by ``name`` unless it is a real number (not a string, a bool, a complex number
    or a sequence), and, with ``finite``, finite.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : float
        What was given.
    finite : bool
        Refuse NaN and inf too.

    Returns
    -------
    float
        The value.

    Examples
    --------
    >>> real("H", 2)
    2.0
    >>> real("H", "2")
    Traceback (most recent call last):
    ...
    TypeError: H must be a real number, got '2'
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    v = float(value)
    if finite and not math.isfinite(v):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return v


def integer(name: str, value, minimum: int = 0) -> int:
    """``value`` as an int, refused by ``name`` unless it is a whole number (not a bool, a float or a string) of at
    least ``minimum``.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : int
        What was given.
    minimum : int
        The smallest value allowed.

    Returns
    -------
    int
        The value.

    Examples
    --------
    >>> integer("n", 3, 1)
    3
    >>> integer("n", 0, 1)
    Traceback (most recent call last):
    ...
    ValueError: n must be an integer >= 1, got 0
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def flag(name: str, value) -> bool:
    """``value`` as a bool, refused by ``name`` unless it is True or False.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : bool
        What was given.

    Returns
    -------
    bool
        The value.

    Examples
    --------
    >>> flag("integral", "yes")
    Traceback (most recent call last):
    ...
    TypeError: integral must be True or False, got 'yes'
    """
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def array(name: str, value, *, ndim=1, min_size=1) -> np.ndarray:
    """``value`` as a real float array, refused by ``name`` unless it has ``ndim`` dimensions, at least ``min_size``
    elements and only finite real numbers (complex values are refused, never cast to their real part).

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : array_like
        What was given.
    ndim : int or tuple of int
        The number of dimensions required (or those allowed).
    min_size : int
        The fewest elements allowed (along each dimension).

    Returns
    -------
    numpy.ndarray
        The array.

    Examples
    --------
    >>> array("u", [1, 2]).tolist()
    [1.0, 2.0]
    >>> array("u", [1, 2j])
    Traceback (most recent call last):
    ...
    TypeError: u must hold real numbers, got complex values
    """
    if isinstance(value, (str, bytes, dict)) or value is None:
        raise TypeError(f"{name} must be an array of numbers, got {type(value).__name__}")
    try:
        a = np.asarray(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of numbers") from None
    if a.dtype.kind == "c" or (a.dtype.kind == "O" and any(isinstance(v, complex) for v in a.ravel())):
        raise TypeError(f"{name} must hold real numbers, got complex values")
    if a.dtype.kind not in "biuf":
        try:
            a = a.astype(float)
        except (TypeError, ValueError):
            raise TypeError(f"{name} must be an array of numbers") from None
    a = a.astype(float)
    dims = ndim if isinstance(ndim, tuple) else (ndim,)
    shape = " or ".join(f"{d}-D" for d in dims)
    if a.ndim not in dims or min(a.shape, default=0) < min_size:
        raise ValueError(f"{name} must be a {shape} array with at least {min_size} element{'s' * (min_size != 1)}"
                         f"{' along each axis' if max(dims) > 1 else ''}, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} holds NaN or inf")
    return a
