"""The checks the methods share on what they are given: one home for each, so that a bad argument gets the same
clear message, naming it, wherever it is passed (the polynomials' own check is :func:`rgo.poly.check`)."""

from __future__ import annotations

import math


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
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v) or v <= 0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return v
