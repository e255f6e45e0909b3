"""Chapter 6: pole-placement design through the Diophantine equation, and Youla's parameterisation.

Polynomials are 1-D arrays of coefficients in ascending powers of z^-1
(``A[0] == 1``; ``B`` carries its delay as leading zeros).  The plant is
B/A, the controller F u = H r - G y, and the closed loop has the
characteristic polynomial A F + B G = T (eq 6.9).  Degrees follow the
thesis: na = deg A, nb = deg B (counting B's delay), and the minimal-order
controller has deg F = nb - 1, deg G = na - 1 (eq 6.13).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import control
import numpy as np

from . import checks, data, poly

_TOL = 1e-4   # relative: a root of multiplicity 3 is only found to about 1e-5 by numpy.roots


def degree(p) -> int:
    """Degree in z^-1 of a coefficient array (trailing zeros ignored).

    Parameters
    ----------
    p : array_like
        Coefficients in ascending powers of z^-1.

    Returns
    -------
    int
        The degree.

    Examples
    --------
    >>> degree([0, 0, 1.0, 2.0, 0.0])
    3
    """
    p = poly.check("p", p)
    nz = np.flatnonzero(p)
    return int(nz[-1]) if nz.size else 0


def roots_z(p) -> np.ndarray:
    """Roots in z of a polynomial in z^-1 (multiply by z^deg; leading zeros give no roots).

    Parameters
    ----------
    p : array_like
        Coefficients in ascending powers of z^-1.

    Returns
    -------
    numpy.ndarray
        The roots in z.

    Examples
    --------
    >>> np.round(np.sort(roots_z([1, -1.065, 0.0833])), 4).tolist()
    [0.0851, 0.9799]
    """
    p = np.trim_zeros(poly.check("p", p), "b")
    p = np.trim_zeros(p, "f")
    return np.roots(p) if p.size > 1 else np.array([])


def check_roots(name, roots, *, pairs=True) -> np.ndarray:
    """Roots in z as a 1-D complex array, refused by ``name`` unless they are finite numbers (and, with ``pairs``,
    complex ones come with their conjugates, as a real polynomial's do).

    Parameters
    ----------
    name : str
        The argument's name, for messages.
    roots : sequence of complex
        The roots.
    pairs : bool
        Require complex roots in conjugate pairs.

    Returns
    -------
    numpy.ndarray
        The roots, complex.

    Examples
    --------
    >>> check_roots("roots", [0.5, 0.3 + 0.2j])
    Traceback (most recent call last):
    ...
    ValueError: roots must come in complex-conjugate pairs: 0.3+0.2j has no conjugate
    >>> check_roots("roots", [0.3 - 0.2j])                   # below the real axis too
    Traceback (most recent call last):
    ...
    ValueError: roots must come in complex-conjugate pairs: 0.3-0.2j has no conjugate
    """
    if isinstance(roots, (str, bytes, dict)) or roots is None:
        raise TypeError(f"{name} must be a sequence of numbers (roots in z), got {roots!r}")
    try:
        r = np.asarray(roots, dtype=complex)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a sequence of numbers (roots in z), got {roots!r}") from None
    if r.ndim != 1 or not np.all(np.isfinite(r)):
        raise ValueError(f"{name} must be a 1-D sequence of finite numbers (roots in z), got {roots!r}")
    if pairs:
        free = [i for i in range(r.size) if abs(r[i].imag) > 1e-12]        # every non-real root, above or below
        while free:
            i = free.pop(0)
            mate = next((j for j in free if abs(r[j] - np.conj(r[i])) <= 1e-9 * max(1.0, abs(r[i]))), None)
            if mate is None:
                raise ValueError(f"{name} must come in complex-conjugate pairs: {r[i]:.4g} has no conjugate")
            free.remove(mate)
    return r


def poly_from_roots(roots) -> np.ndarray:
    """The monic polynomial in z^-1 with the given roots in z (complex roots in conjugate pairs).

    Parameters
    ----------
    roots : array_like
        Roots in z.

    Returns
    -------
    numpy.ndarray
        The polynomial, real.

    Examples
    --------
    >>> poly_from_roots([0.8, 0.6 + 0.4j, 0.6 - 0.4j]).round(4).tolist()
    [1.0, -2.0, 1.48, -0.416]
    >>> poly_from_roots([]).tolist()
    [1.0]
    """
    r = check_roots("roots", roots, pairs=False)
    c = np.atleast_1d(np.poly(r)).astype(complex)         # no roots: the polynomial 1
    if np.max(np.abs(c.imag)) > 1e-9:
        raise ValueError("roots must come in complex-conjugate pairs for a real polynomial")
    return c.real


def common_roots(A, B, tol=_TOL) -> list:
    """The roots (in z) that A and B share, to a relative tolerance.

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.
    tol : float
        Relative tolerance.

    Returns
    -------
    list of complex
        The shared roots.

    Examples
    --------
    >>> common_roots([1, -1.5, 0.5], [0, 1, -0.5])
    [0.5]
    """
    A, B, tol = poly.check("A", A, monic=True), poly.check("B", B), checks.positive("tol", tol)
    ra, rb = roots_z(A), roots_z(B)
    out = []
    for a in ra:
        for b in rb:
            if abs(a - b) <= tol * max(1.0, abs(a)):
                out.append(complex(a) if abs(a.imag) > 0 else float(a.real))
    return out


def _degree_of(name, poly_name, v):
    """A degree given as a non-negative integer, or read off a polynomial (a list or array of coefficients)."""
    if isinstance(v, (list, tuple, np.ndarray)):
        return degree(poly.check(poly_name, v))
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
        raise ValueError(f"{name} must be a non-negative integer or the polynomial {poly_name} itself "
                         f"(coefficients in ascending powers of z^-1), got {v!r}")
    return int(v)


def solution_case(na, nb, nt, nf=None, ng=None) -> dict:
    """The thesis's three cases for A F + B G = T (§6.1), by counting unknowns and equations.

    Each argument is a degree or the polynomial itself (``solution_case(A, B, T)``), whose degree is then read off
    (trailing zeros ignored; B's delay counts).

    Parameters
    ----------
    na, nb, nt : int or array_like
        Degrees of A, B (delay included) and T, or A, B and T themselves.
    nf, ng : int or array_like, optional
        Degrees of F and G, or F and G themselves (default: the minimal order nb - 1, na - 1).

    Returns
    -------
    dict
        ``unknowns`` (nf + ng + 1), ``equations`` (max(na + nf, nb + ng)), ``nf``, ``ng`` and
        ``case``: "approximate", "unique" or "infinitely many".

    Examples
    --------
    >>> solution_case(4, 5, 8)["case"]
    'unique'
    >>> solution_case(4, 5, 8, nf=6, ng=5)["case"]
    'infinitely many'
    >>> solution_case(4, 5, 10)["case"]
    'approximate'
    >>> solution_case([1, -1.065, 0.0833], [0, 1, -0.1], [1, -2, 1.48, -0.416])["case"]   # the worked example of §6.5
    'unique'
    >>> solution_case(2.5, 2, 3)
    Traceback (most recent call last):
    ...
    ValueError: na must be a non-negative integer or the polynomial A itself (coefficients in ascending powers of z^-1), got 2.5
    """
    na, nb, nt = (_degree_of(*x) for x in (("na", "A", na), ("nb", "B", nb), ("nt", "T", nt)))
    nf = nb - 1 if nf is None else _degree_of("nf", "F", nf)
    ng = max(na - 1, 0) if ng is None else _degree_of("ng", "G", ng)
    if nf < 0:
        raise ValueError("nb must be at least 1 (B needs at least one sample of delay) for the minimal order nf = nb - 1")
    unknowns = nf + ng + 1
    equations = max(na + nf, nb + ng)
    if unknowns < equations or nt > equations:
        case = "approximate"
    elif unknowns == equations:
        case = "unique"
    else:
        case = "infinitely many"
    return {"unknowns": unknowns, "equations": equations, "nf": nf, "ng": ng, "case": case}


def sylvester(A, B, nf=None, ng=None) -> np.ndarray:
    """The matrix of A F + B G in the unknowns (f1..f_nf, g0..g_ng), rows the powers z^-1 .. z^-n.

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.
    nf, ng : int, optional
        Degrees of F and G (default: the minimal order).

    Returns
    -------
    numpy.ndarray
        The matrix.

    Examples
    --------
    >>> sylvester([1, -1.065, 0.0833], [0, 1, -0.1]).round(4).tolist()
    [[1.0, 1.0, 0.0], [-1.065, -0.1, 1.0], [0.0833, 0.0, -0.1]]
    """
    A, B = poly.check("A", A, monic=True), poly.check("B", B, strictly_proper=True)
    na, nb = degree(A), degree(B)
    if nb < 1:
        raise ValueError("B must have a non-zero coefficient")
    nf = nb - 1 if nf is None else checks.integer("nf", nf)
    ng = max(na - 1, 0) if ng is None else checks.integer("ng", ng)
    n = max(na + nf, nb + ng)
    M = np.zeros((n, nf + ng + 1))
    for i in range(1, nf + 1):                   # f_i multiplies A shifted by i
        seg = A[: na + 1]
        M[i - 1: i - 1 + seg.size, i - 1] = seg[: n - i + 1]
    for j in range(ng + 1):                      # g_j multiplies B shifted by j
        seg = B[: nb + 1]
        rows = np.arange(seg.size) + j - 1       # row k holds z^-(k+1)
        ok = (rows >= 0) & (rows < n)
        M[rows[ok], nf + j] = seg[ok]
    return M


def check_stable_roots(T, allow_unstable=False):
    """Refuse (or, with ``allow_unstable``, warn about) a closed-loop polynomial T with a root on or outside the
    unit circle: the loop designed from it would be unstable (or marginally stable).

    Parameters
    ----------
    T : array_like
        The closed-loop polynomial, ascending powers of z^-1.
    allow_unstable : bool
        Design it anyway, with a ``UserWarning`` instead of the error.

    Returns
    -------
    numpy.ndarray
        T's roots in z.

    Examples
    --------
    >>> check_stable_roots(poly_from_roots([0.5, 1.2]))
    Traceback (most recent call last):
    ...
    ValueError: T has a root at z = 1.2 (|z| = 1.2), on or outside the unit circle: the closed loop would be unstable; pass allow_unstable=True to design it anyway
    """
    r = roots_z(poly.check("T", T, monic=True))
    allow_unstable = checks.flag("allow_unstable", allow_unstable)
    bad = r[np.abs(r) >= 1 - 1e-12]
    if bad.size:
        z = ", ".join((f"{x.real:.4g}" if abs(x.imag) < 1e-12 else f"{x.real:.4g} ± {abs(x.imag):.4g}j")
                      + f" (|z| = {abs(x):.4g})" for x in bad if x.imag >= 0)
        msg = f"T has a root at z = {z}, on or outside the unit circle: the closed loop would be unstable"
        if not allow_unstable:
            raise ValueError(msg + "; pass allow_unstable=True to design it anyway")
        import warnings
        warnings.warn(msg, UserWarning, stacklevel=3)
    return r


class NearCommonRootWarning(UserWarning):
    """A and B nearly share a root: the design exists, but its Sylvester matrix is ill-conditioned, so the
    controller's coefficients are large and sensitive to the plant's (:func:`diophantine`)."""


#: the column-scaled Sylvester matrix's condition number above which :func:`diophantine` warns (its gains are then
#: large: a pole and a zero about 1e-4 apart, for plants of the thesis's size) ...
WARN_CONDITION = 1e4
#: ... and the reciprocal condition number below which it refuses (``tol``): the solve has lost most of its digits
REFUSE_RCOND = 1e-12


def _nearest_pair(A, B):
    """The roots of A and B (in z) nearest each other, and their distance; (None, inf) where either has none."""
    pairs = [(abs(a - b), a, b) for a in roots_z(A) for b in roots_z(B)]
    if not pairs:
        return None, float("inf")
    dist, a, b = min(pairs, key=lambda p: p[0])
    return (a + b) / 2, float(dist)


def _z_text(z):
    z = complex(z)
    return f"{z.real:.6g}" if abs(z.imag) < 1e-12 else f"{z.real:.6g} ± {abs(z.imag):.6g}j"


def sylvester_condition(A, B) -> float:
    """The condition number of the minimal-order Sylvester matrix of A and B with its columns scaled to unit norm:
    how near A and B are to sharing a root, whatever the size of B's coefficients (inf for a common root).

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.

    Returns
    -------
    float
        The 2-norm condition number (numpy's, from the singular values).

    Examples
    --------
    >>> round(sylvester_condition([1, -1.065, 0.0833], [0, 1, -0.1]), 2)      # the worked example of §6.5
    223.07
    >>> sylvester_condition([1, -1.5, 0.5], [0, 1, -0.5]) > 1e15       # a common root at z = 0.5
    True
    """
    return _scaled_condition(sylvester(A, B))


def _scaled_condition(M) -> float:
    """The 2-norm condition number of M with its columns scaled to unit norm (inf where it is singular)."""
    norms = np.linalg.norm(M, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):         # a singular M: s_max / 0, or 0 / 0 for M = 0
        c = float(np.linalg.cond(M / np.where(norms > 0, norms, 1.0)))
    return c if c == c else float("inf")


def diophantine(A, B, T, tol=REFUSE_RCOND, allow_unstable=False):
    """Minimal-order solution (F monic, deg F = nb - 1, deg G = na - 1) of A F + B G = T (eq 6.9, 6.13).

    Whether A and B are coprime is judged on the Sylvester matrix the solution needs (:func:`sylvester_condition`),
    not on the distance between computed roots: above a condition number of :data:`WARN_CONDITION` the design is
    made with a :class:`NearCommonRootWarning` (A and B nearly share a root; its gains are large), and below a
    reciprocal condition number of ``tol`` it is refused (the roots A and B share are named).

    Parameters
    ----------
    A : array_like
        Plant denominator, monic.
    B : array_like
        Plant numerator with its delay (B[0] == 0).
    T : array_like
        Desired closed-loop polynomial, monic, deg T <= na + nb - 1.
    tol : float
        The reciprocal condition number of the (column-scaled) Sylvester matrix below which A and B are taken to
        share a root and the design is refused (default :data:`REFUSE_RCOND`, 1e-12).
    allow_unstable : bool
        Design from a T with roots on or outside the unit circle (with a warning) instead of refusing it.

    Returns
    -------
    tuple of numpy.ndarray
        (F, G).

    Raises
    ------
    ValueError
        Non-monic A or T, B not strictly proper, empty or non-finite input, T of
        too high a degree, A and B with a common root (named), or a T with a root on
        or outside the unit circle (unless ``allow_unstable``).

    Examples
    --------
    >>> F, G = diophantine([1, -1.065, 0.0833], [0, 1, -0.1], [1, -2, 1.48, -0.416])
    >>> F.round(4).tolist(), G.round(4).tolist()
    ([1.0, 21.6424], [-22.5774, 22.1881])
    >>> diophantine([1, -1.5, 0.5], [0, 1, -0.5], [1, -0.5])
    Traceback (most recent call last):
    ...
    ValueError: A and B have a common root at z = 0.5 (the Sylvester matrix is singular: condition number above 1/tol = 1e+12): A F + B G = T has no solution for a general T (cancel it first)
    """
    A = poly.check("A", A, monic=True)
    B = poly.check("B", B, strictly_proper=True)
    T = poly.check("T", T, monic=True)
    tol = checks.positive("tol", tol)
    check_stable_roots(T, allow_unstable)
    na, nb, nt = degree(A), degree(B), degree(T)
    if nb < 1 or not np.any(B):
        raise ValueError("B must have a non-zero coefficient")
    n_eq = max(na + nb - 1, nb)
    if nt > n_eq:
        raise ValueError(f"T has degree {nt}, more than na + nb - 1 = {n_eq}: no minimal-order solution "
                         "(raise the controller order or lower T's degree)")
    M = sylvester(A, B)
    cond = _scaled_condition(M)
    if not cond * tol < 1:
        near, _ = _nearest_pair(A, B)
        where = f" at z = {_z_text(near)}" if near is not None else ""
        raise ValueError(f"A and B have a common root{where} (the Sylvester matrix is singular: condition number "
                         f"above 1/tol = {1 / tol:.3g}): A F + B G = T has no solution for a general T (cancel it first)")
    if cond > WARN_CONDITION:
        import warnings
        near, dist = _nearest_pair(A, B)
        warnings.warn(f"A and B nearly share a root (z = {_z_text(near)}, {dist:.3g} apart): the Sylvester matrix's "
                      f"condition number is {cond:.3g}, so the controller's gains are large and sensitive to the "
                      "plant's coefficients", NearCommonRootWarning, stacklevel=2)
    n = M.shape[0]
    rhs = np.zeros(n)
    rhs[: nt] = T[1: nt + 1]
    rhs[: na] -= A[1: na + 1]
    x = np.linalg.solve(M, rhs)
    nf = nb - 1
    return np.concatenate([[1.0], x[:nf]]), x[nf:]


def youla(A, B, F0, G0, n_p):
    """Raise the controller order: F = F0 + B P, G = G0 - A P with P of degree n_p minimising ||G||_2 (eq 6.17-6.28).

    The minimisation is linear least squares in P's coefficients (||G0 - A P||_2
    is the Euclidean norm of G's coefficients).

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.
    F0, G0 : array_like
        The minimal-order solution.
    n_p : int
        Degree of P.

    Returns
    -------
    tuple of numpy.ndarray
        (F, G, P).

    Examples
    --------
    >>> A, B = [1, -1.065, 0.0833], [0, 1, -0.1]
    >>> F0, G0 = diophantine(A, B, [1, -2, 1.48, -0.416])
    >>> F, G, P = youla(A, B, F0, G0, 1)
    >>> P.round(3).tolist(), F.round(3).tolist()
    ([-22.542, -1.783], [1.0, -0.899, 0.471, 0.178])
    """
    A = poly.check("A", A, monic=True)
    B = poly.check("B", B, strictly_proper=True)
    F0, G0 = poly.check("F0", F0, monic=True), poly.check("G0", G0)
    if isinstance(n_p, bool) or not isinstance(n_p, (int, np.integer)) or n_p < 0:
        raise ValueError(f"n_p must be a non-negative integer, got {n_p!r}")
    na = degree(A)
    m = max(G0.size, na + n_p + 1)
    C = np.zeros((m, n_p + 1))
    for k in range(n_p + 1):
        C[k: k + na + 1, k] = A[: na + 1]
    g0 = np.pad(G0, (0, m - G0.size))
    P, *_ = np.linalg.lstsq(C, g0, rcond=None)
    G = g0 - C @ P
    F = padd(F0, np.convolve(B, P))
    return F, G, P


def padd(p, q) -> np.ndarray:
    """Sum of two polynomials of different lengths.

    Parameters
    ----------
    p, q : array_like
        The polynomials.

    Returns
    -------
    numpy.ndarray
        p + q.

    Examples
    --------
    >>> padd([1, 2], [0, 0, 3]).tolist()
    [1.0, 2.0, 3.0]
    """
    p, q = poly.check("p", p), poly.check("q", q)
    n = max(p.size, q.size)
    return np.pad(p, (0, n - p.size)) + np.pad(q, (0, n - q.size))


def controller_family(A, B, T, max_np=7, allow_unstable=False, tol=REFUSE_RCOND) -> dict:
    """The minimal-order controller and the L2-optimal ones of n_p = 0..max_np: {"min", "np0", ...} -> (F, G, P).

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.
    T : array_like
        The desired closed-loop polynomial T(z^-1), monic.
    max_np : int
        Highest Youla order designed.
    allow_unstable : bool
        As :func:`diophantine`'s: design from a T with roots on or outside the unit circle.
    tol : float
        As :func:`diophantine`'s: the Sylvester matrix's reciprocal condition number below which A and B count as
        sharing a root.

    Returns
    -------
    dict
        ``{"min": (F, G, P), "np0": ..., ...}``.

    Examples
    --------
    >>> C = controller_family([1, -1.065, 0.0833], [0, 1, -0.1], [1, -2, 1.48, -0.416], max_np=1)
    >>> sorted(C), C["np1"][2].round(3).tolist()
    (['min', 'np0', 'np1'], [-22.542, -1.783])
    """
    max_np = checks.integer("max_np", max_np)
    F0, G0 = diophantine(A, B, T, tol=tol, allow_unstable=allow_unstable)
    out = {"min": (F0, G0, np.array([]))}
    for n_p in range(max_np + 1):
        out[f"np{n_p}"] = youla(A, B, F0, G0, n_p)
    return out


def family_term(family: dict, controller: str, term: str, index: int) -> float:
    """One printed number of a controller family (:func:`controller_family`), as Tables 6.1-6.3 index them.

    Parameters
    ----------
    family : dict
        ``{"min": (F, G, P), "np0": ..., ...}``.
    controller : str
        ``"min"`` or ``"np<k>"``.
    term : {"F", "G", "P", "normG"}
        The coefficient's polynomial (``"normG"``: ||G||_2, :func:`l2_norm`).
    index : int
        The power of z^-1 (0 for ``"normG"``).

    Returns
    -------
    float
        The coefficient (or the norm).

    Raises
    ------
    TypeError
        ``family`` is not a family of (F, G, P) triples.
    ValueError
        ``controller`` is not in the family, ``term`` is not one of the four, or ``index`` is beyond the polynomial.

    Examples
    --------
    >>> C = controller_family([1, -1.065, 0.0833], [0, 1, -0.1], [1, -2, 1.48, -0.416], max_np=1)
    >>> round(family_term(C, "np1", "P", 0), 3), round(family_term(C, "np1", "P", 1), 3)
    (-22.542, -1.783)
    >>> bool(family_term(C, "min", "G", 1) == C["min"][1][1]), family_term(C, "min", "normG", 0) > 0
    (True, True)
    """
    if not isinstance(family, dict) or not family or not all(isinstance(v, tuple) and len(v) == 3
                                                             for v in family.values()):
        raise TypeError(f"family must be a controller_family dict of (F, G, P) triples, got {family!r:.60}")
    if not isinstance(controller, str) or controller not in family:
        raise ValueError(f"controller must be one of {sorted(family)}, got {controller!r}")
    if not isinstance(term, str):
        raise ValueError(f"term must be one of 'F', 'G', 'P', 'normG', got {term!r}")
    F, G, P = family[controller]
    polys = {"F": F, "G": G, "P": P, "normG": np.array([l2_norm(G)])}
    if term not in polys:
        raise ValueError(f"term must be one of {sorted(polys)}, got {term!r}")
    index = checks.integer("index", index)
    if not 0 <= index < len(polys[term]):
        raise ValueError(f"index must be 0..{len(polys[term]) - 1} for {term} of {controller!r}, got {index}")
    return float(polys[term][index])


def family_terms(A, B, T, terms, max_np=7) -> np.ndarray:
    """The printed numbers ``terms`` of the controller family designed for A, B and T, as one array: the function
    of a plant's coefficients whose input rounding :func:`rgo.workbook.ledger.input_spread` propagates.

    Parameters
    ----------
    A, B, T : array_like
        As :func:`controller_family`'s.
    terms : sequence of (str, str, int)
        ``(controller, term, index)`` triples, as :func:`family_term` takes them.
    max_np : int
        Highest Youla order designed.

    Returns
    -------
    numpy.ndarray
        One value per term.

    Examples
    --------
    >>> family_terms([1, -1.065, 0.0833], [0, 1, -0.1], [1, -2, 1.48, -0.416], [("np1", "P", 0)], 1).round(3)
    array([-22.542])
    """
    if isinstance(terms, (str, bytes)) or not hasattr(terms, "__iter__") or not all(
            isinstance(t, (tuple, list)) and len(t) == 3 for t in terms):
        raise TypeError(f"terms must be (controller, term, index) triples, got {terms!r:.60}")
    family = controller_family(A, B, T, max_np)
    out = []
    for i, t in enumerate(terms):
        try:
            out.append(family_term(family, *t))
        except ValueError as exc:
            raise ValueError(f"terms[{i}] = {tuple(t)!r}: {exc}") from None
    return np.array(out)


def with_integrator(A) -> np.ndarray:
    """A (1 - z^-1): the plant seen by a design whose integrator belongs to the controller (§6.8).

    Parameters
    ----------
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.

    Returns
    -------
    numpy.ndarray
        A (1 - z^-1).

    Examples
    --------
    >>> with_integrator([1, -0.5]).tolist()
    [1.0, -1.5, 0.5]
    """
    return np.convolve(poly.check("A", A, monic=True), [1.0, -1.0])


def characteristic(A, B, F, G) -> np.ndarray:
    """A F + B G, the closed-loop polynomial the controller actually gives.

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

    Returns
    -------
    numpy.ndarray
        A F + B G.
    """
    return padd(np.convolve(poly.check("A", A), poly.check("F", F)), np.convolve(poly.check("B", B), poly.check("G", G)))


def characteristic_roots(A, B, F, G, tol=1e-10) -> np.ndarray:
    """Roots in z of A F + B G, with coefficients below ``tol`` (relative) treated as zero (roots at the origin dropped).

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
    tol : float
        Relative size below which a coefficient counts as zero.

    Returns
    -------
    numpy.ndarray
        The roots in z.

    Examples
    --------
    >>> A, B = [1, -1.065, 0.0833], [0, 1, -0.1]
    >>> F, G = diophantine(A, B, [1, -2, 1.48, -0.416])
    >>> np.round(np.sort_complex(characteristic_roots(A, B, F, G)), 4).tolist()
    [(0.6-0.4j), (0.6+0.4j), (0.8+0j)]
    """
    c = characteristic(A, B, F, G)
    tol = checks.positive("tol", tol)
    if not np.any(c):
        raise ValueError("A F + B G is identically zero: it has no roots")
    c = np.where(np.abs(c) < tol * np.abs(c).max(), 0.0, c)
    return roots_z(c)


def precompensator(B, T) -> float:
    """H = T(1) / B(1) for unit DC gain from r to y (eq 6.12).

    Parameters
    ----------
    B : array_like
        B(z^-1), its delay as leading zeros.
    T : array_like
        The desired closed-loop polynomial T(z^-1), monic.

    Returns
    -------
    float
        H.

    Examples
    --------
    >>> round(precompensator([0, 1, -0.1], [1, -2, 1.48, -0.416]), 4)
    0.0711
    """
    B, T = poly.check("B", B), poly.check("T", T)
    if poly.vanishes_at_one(B):
        raise ValueError(f"B(1) = {B.sum():.3g}, zero to rounding: the plant has a zero at z = 1, no precompensator "
                         "gives unit DC gain")
    return float(T.sum() / B.sum())


def integrator_precompensator(G) -> float:
    """H = G(1), the precompensator when the loop holds an integrator (eq 6.12's remark; Appendix A's H = sum G).

    Parameters
    ----------
    G : array_like
        The controller's G(z^-1).

    Returns
    -------
    float
        H = G(1).
    """
    return float(poly.check("G", G).sum())


def l2_norm(p) -> float:
    """Euclidean norm of a polynomial's coefficients, its L2 norm on the unit circle (eq 6.26, Appendix B).

    Parameters
    ----------
    p : array_like
        Coefficients.

    Returns
    -------
    float
        The norm.
    """
    return float(np.linalg.norm(poly.check("p", p)))


def without_integrator(Ai) -> np.ndarray:
    """A from Â = A (1 - z^-1): the plant's own denominator, the design plant's integrator taken out again.

    Parameters
    ----------
    Ai : array_like
        Â(z^-1), monic, with a root at z = 1.

    Returns
    -------
    numpy.ndarray
        A(z^-1), one coefficient shorter.

    Raises
    ------
    ValueError
        Â has no root at z = 1 (it is not a plant with the controller's integrator).

    Examples
    --------
    >>> without_integrator([1.0, -1.5, 0.5]).tolist()
    [1.0, -0.5]
    """
    Ai = poly.check("Ai", Ai, monic=True)
    if Ai.size < 2 or not poly.vanishes_at_one(Ai):
        raise ValueError(f"Ai must be a design plant with the controller's integrator, A (1 - z^-1), with a root at "
                         f"z = 1; got Ai(1) = {Ai.sum():.3g} (for a controller without an integrator pass "
                         "integral=False)")
    return np.cumsum(Ai)[:-1]


def loop_polynomials(A, B, F, G, *, integral) -> dict:
    """The polynomials of a loop in both of the workbook's words: the plant's own denominator, the controller's
    R (S = G) and the characteristic polynomial A R + B S.

    The convention every function of :mod:`rgo.design` and :mod:`rgo.robust` that takes a loop follows: with
    ``integral`` (the thesis's, §6.8), ``A`` is the design plant Â = A (1 - z^-1) and ``F`` the controller's
    polynomial *without* its integrator, so the controller is F (1 - z^-1) u = H r - G y and R = F (1 - z^-1);
    without it, ``A`` is the plant's own denominator and the controller F u = H r - G y (R = F). Either way the
    characteristic polynomial is A F + B G.

    Parameters
    ----------
    A : array_like
        Â(z^-1) with ``integral``, else A(z^-1); monic.
    B : array_like
        B(z^-1), its delay as leading zeros.
    F, G : array_like
        The controller (F monic).
    integral : bool
        Whether the controller holds an integrator that ``A`` carries (see above).

    Returns
    -------
    dict
        ``A`` (the plant's own denominator), ``R`` (the whole controller denominator), ``S`` (= G), ``T``
        (A F + B G as passed, normalised to T[0] = 1) and ``T0``, its first coefficient before that: 1 for a plant
        with delay (B[0] = 0), 1 + B[0] G[0] for one without, by which every closed-loop numerator is divided too.

    Raises
    ------
    ValueError
        A plant without delay whose loop has 1 + B[0] G[0] = 0: u[k] would be needed to compute u[k] (an
        algebraic loop with no solution).

    Examples
    --------
    >>> p = loop_polynomials([1, -1.5, 0.5], [0, 1], [1], [0.25], integral=True)   # Â = (1 - 0.5 z^-1)(1 - z^-1)
    >>> p["A"].tolist(), p["R"].tolist(), p["T"].tolist(), p["T0"]
    ([1.0, -0.5], [1.0, -1.0], [1.0, -1.25, 0.5], 1.0)
    """
    A, B = poly.check("A", A, monic=True), poly.check("B", B)
    F, G = poly.check("F", F, monic=True), poly.check("G", G)
    integral = checks.flag("integral", integral)
    Tc = characteristic(A, B, F, G)
    if integral:
        try:
            plant = without_integrator(A)
        except ValueError as exc:
            raise ValueError(str(exc).replace("Ai must be", "with integral=True, A must be")) from None
        R = np.convolve(F, [1.0, -1.0])
    else:
        plant, R = A, F
    if Tc[0] == 0:
        raise ValueError(f"B[0] G[0] = {B[0] * G[0]:.6g} cancels A[0] F[0] = 1: a plant without delay in this loop "
                         "would need u[k] to compute u[k] (no causal closed loop); give B at least one sample of delay")
    return {"A": plant, "R": R, "S": G, "T": Tc / Tc[0], "T0": float(Tc[0])}


def closed_loop(A, B, F, G, H, Ts, *, integral) -> dict:
    """The four closed-loop transfer functions of eq 6.10-6.11 (python-control, in z).

    The loop follows :func:`loop_polynomials`'s convention: by default (``integral``, the thesis's) ``A`` is the
    design plant Â = A (1 - z^-1) and ``F`` excludes the integrator, the controller being F (1 - z^-1) u = H r - G y;
    with ``integral=False``, ``A`` is the plant's own and the controller F u = H r - G y. With R the whole controller
    denominator and e the equation error of A y = B u + e: r -> y = B H / T, e -> y = R / T, r -> u = A H / T
    (the control signal u itself, not its increment) and e -> u = -G / T, where T = A R + B G. A plant without
    delay (B[0] != 0) is handled exactly: T's first coefficient 1 + B[0] G[0] divides T and every numerator.

    Parameters
    ----------
    A : array_like
        Â(z^-1) = A (1 - z^-1) with ``integral``, else A(z^-1); monic.
    B : array_like
        B(z^-1), its delay as leading zeros.
    F : array_like
        The controller's F(z^-1), monic (without the integrator when ``integral``).
    G : array_like
        The controller's G(z^-1).
    H : float
        The precompensator.
    Ts : float
        Sampling time (s); the thesis's notebooks pass :data:`rgo.data.TS`.
    integral : bool
        Whether the controller holds the integrator that ``A`` carries (the thesis's loops do).

    Returns
    -------
    dict
        ``"r->y"``, ``"e->y"``, ``"r->u"``, ``"e->u"``.

    Examples
    --------
    >>> cl = closed_loop([1, -1.5, 0.5], [0, 1], [1], [0.25], 0.25, Ts=1.0, integral=True)
    >>> round(float(cl["r->y"].dcgain()), 6), round(float(cl["r->u"].dcgain()), 6)     # u settles at A(1)/B(1)
    (1.0, 0.5)
    """
    Ts = checks.positive("Ts", Ts)
    H = checks.real("H", H)
    p = loop_polynomials(A, B, F, G, integral=integral)
    Tc = p["T"]

    def mk(num):
        return poly.to_tf(np.asarray(num) / p["T0"], Tc, Ts)
    return {"r->y": mk(H * poly.check("B", B)), "e->y": mk(p["R"]), "r->u": mk(H * p["A"]), "e->u": mk(-p["S"])}


def settling_time(t, y, band=0.02, final=1.0) -> float:
    """When ``y`` enters and stays within ``band`` (relative) of ``final``.

    Parameters
    ----------
    t, y : array_like
        Sample times and the response.
    band : float
        The relative band (0.02: 2 %).
    final : float
        The final value.

    Returns
    -------
    float
        The time of the first sample after the last one outside the band; ``t[0]`` if no sample is outside;
        ``inf`` if the last sample is still outside (not settled within ``t``).

    Examples
    --------
    >>> settling_time([0, 1, 2, 3], [0.5, 0.9, 0.99, 1.0])
    2.0
    >>> settling_time([0, 1, 2], [0.5, 0.9, 0.95])
    inf
    """
    t, y = checks.array("t", t), checks.array("y", y)
    band, final = checks.positive("band", band), checks.real("final", final)
    if t.shape != y.shape:
        raise ValueError(f"t and y must be 1-D arrays of the same non-zero length, got shapes {t.shape} and {y.shape}")
    outside = np.flatnonzero(np.abs(y - final) > band * abs(final))
    if not outside.size:
        return float(t[0])
    if outside[-1] + 1 >= t.size:
        return float("inf")
    return float(t[outside[-1] + 1])


def bandwidth_Hz(G, Ts=None, f_Hz=None) -> float:
    """The -3 dB frequency of a discrete transfer function: the first frequency where ``|G|`` falls below its DC gain
    ``|G(1)|`` over sqrt(2), found on a grid and refined by root finding (``brentq``).

    Parameters
    ----------
    G : control.TransferFunction or callable
        Evaluated at ``exp(j 2 pi f Ts)`` (and at z = 1 for the DC gain).
    Ts : float, optional
        Sampling time [s]: a transfer function's own ``G.dt`` when left out (a different one is refused); required
        with a callable.
    f_Hz : array_like, optional
        The frequency grid that brackets the crossing (default: 2000 points, log-spaced from 0.01 Hz to Nyquist);
        increasing, positive, up to the Nyquist frequency.

    Returns
    -------
    float
        The frequency in Hz, or ``inf`` if ``|G|`` stays above ``|G(1)|`` / sqrt(2) up to the last frequency.

    Raises
    ------
    ValueError
        A zero, infinite or undefined DC gain (no -3 dB point relative to it), a bad ``Ts`` or grid.

    Examples
    --------
    >>> import control
    >>> round(bandwidth_Hz(control.tf([0.2], [1, -0.8], 0.04)), 3)
    0.892
    >>> round(bandwidth_Hz(control.tf([0.1], [1, -0.8], 0.04)), 3)     # DC gain 0.5: the same -3 dB point
    0.892
    >>> round(bandwidth_Hz(control.tf([0.2], [1, -0.8], 0.1)), 3)      # its own Ts, 0.1 s
    0.357
    """
    from scipy.optimize import brentq
    if not callable(G):
        raise TypeError(f"G must be a python-control transfer function or a callable of z, got {type(G).__name__}")
    if isinstance(G, control.TransferFunction):
        if not (G.isdtime(strict=True) and G.dt is not True):
            raise ValueError("G must be a discrete-time transfer function with a numeric sampling time (G.dt in s)")
        if Ts is None:
            Ts = G.dt
        elif not math.isclose(checks.positive("Ts", Ts), G.dt, rel_tol=1e-12):
            raise ValueError(f"Ts = {Ts!r} s disagrees with G's own sampling time G.dt = {G.dt!r} s: leave Ts out")
    elif Ts is None:
        raise ValueError("Ts must be given with a callable G: the sampling time in s at which z = exp(j 2 pi f Ts)")
    Ts = checks.positive("Ts", Ts)
    nyq = 0.5 / Ts
    if f_Hz is None:
        f_Hz = np.logspace(-2, np.log10(nyq), 2000) if nyq > 0.01 else np.linspace(nyq / 2000, nyq, 2000)
    f_Hz = np.asarray(f_Hz, dtype=float)
    if f_Hz.ndim != 1 or f_Hz.size == 0 or not np.all(np.isfinite(f_Hz)) or f_Hz[0] <= 0 or np.any(np.diff(f_Hz) <= 0) \
            or f_Hz[-1] > nyq * (1 + 1e-12):
        raise ValueError(f"f_Hz must be increasing positive frequencies up to the Nyquist frequency {nyq:g} Hz")
    dc = _dc_gain(G)
    if not np.isfinite(dc) or dc == 0:
        raise ValueError(f"G's DC gain G(1) = {dc:.3g} is {'zero' if dc == 0 else 'not finite'}: it has no -3 dB point "
                         "relative to it")
    mag = lambda f: np.abs(np.asarray(G(np.exp(1j * 2 * np.pi * np.asarray(f) * Ts)))).ravel() / abs(dc)
    below = np.flatnonzero(mag(f_Hz) < 1 / np.sqrt(2))
    if not below.size:
        return float("inf")
    k = below[0]
    lo = f_Hz[k - 1] if k else 0.0
    return float(brentq(lambda f: float(mag(f)[0]) - 1 / np.sqrt(2), lo, f_Hz[k], xtol=1e-12, rtol=1e-12))


def _dc_gain(G) -> complex:
    """G(1): from a transfer function's coefficients (0 or inf where they vanish at z = 1 to rounding), else by a
    call."""
    if isinstance(G, control.TransferFunction):
        if G.ninputs != 1 or G.noutputs != 1:
            raise ValueError(f"G must be SISO, got {G.noutputs} outputs x {G.ninputs} inputs")
        num = np.atleast_1d(np.asarray(G.num[0][0], dtype=float))
        den = np.atleast_1d(np.asarray(G.den[0][0], dtype=float))
        if poly.vanishes_at_one(den):
            return complex(np.inf)
        return 0j if poly.vanishes_at_one(num) else complex(num.sum() / den.sum())
    with np.errstate(all="ignore"):
        return complex(np.ravel(G(1.0 + 0j))[0])


def around(roots, faster=0.87, slower=0.58):
    """Two designs around closed-loop ``roots``, as §6.8 varies T: its two real dominant roots (the two largest real
    roots; without two real ones, the complex pair of largest modulus) moved towards the origin (faster) and towards
    the unit circle (slower), the other roots kept.

    Parameters
    ----------
    roots : sequence of complex
        The closed-loop roots (inside the unit circle), complex ones in conjugate pairs.
    faster : float
        The moved roots' moduli are multiplied by it (0 < faster < 1).
    slower : float
        Their distances from the unit circle are multiplied by it (0 < slower < 1); their angles are kept.

    Returns
    -------
    tuple of numpy.ndarray
        (faster roots, slower roots), complex, in the order given.

    Examples
    --------
    >>> fast, slow = around([0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j])
    >>> fast.real.round(3).tolist()[:2], slow.real.round(3).tolist()[:2]
    ([0.748, 0.67], [0.919, 0.867])
    >>> around([0.5, 0.7 + 0.2j, 0.7 - 0.2j])[0].round(3).tolist()
    [(0.5+0j), (0.609+0.174j), (0.609-0.174j)]
    """
    r = check_roots("roots", roots)
    faster, slower = checks.real("faster", faster), checks.real("slower", slower)
    if r.size < 2 or not np.all(np.abs(r) < 1):
        raise ValueError(f"roots must be two or more closed-loop roots inside the unit circle, got {roots!r}")
    for name, k in (("faster", faster), ("slower", slower)):
        if not 0 < k < 1:
            raise ValueError(f"{name} must be between 0 and 1, got {k!r}")
    real = np.flatnonzero(np.abs(r.imag) < 1e-12)
    if real.size >= 2:
        top = real[np.argsort(-r.real[real], kind="stable")[:2]]
    else:
        pairs = np.flatnonzero(np.abs(r.imag) >= 1e-12)
        first = pairs[np.argmax(np.abs(r[pairs]))]
        top = np.array([first, pairs[np.argmin(np.abs(r[pairs] - np.conj(r[first])))]])
    fast, slow = r.copy(), r.copy()
    fast[top] = r[top] * faster
    m = np.abs(r[top])
    slow[top] = np.where(m > 0, r[top] / np.where(m > 0, m, 1), 1) * (1 - (1 - m) * slower)
    return fast, slow


def comparison(roots, thesis_roots=None) -> dict:
    """The designs Figs 6.3-6.4 compare, by their labels: the thesis's T with the workbook's faster and slower
    versions of its dominant pair (0.75, 0.65 and 0.92, 0.86); or, for another T (``thesis_roots`` given), that T,
    the two :func:`around` it and the thesis's T.

    Parameters
    ----------
    roots : sequence of complex
        The run's closed-loop roots.
    thesis_roots : sequence of complex, optional
        The thesis's roots, when ``roots`` are another T (a variant run).

    Returns
    -------
    dict
        Label -> roots.

    Examples
    --------
    >>> list(comparison([0.9, 0.8, -0.5, 0.6 + 0.5j, 0.6 - 0.5j], [0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j]))
    ['your T (0.9, 0.8, -0.5, 0.6 ± 0.5j)', 'faster (0.783, 0.696, -0.5, 0.6 ± 0.5j)', 'slower (0.942, 0.884, -0.5, 0.6 ± 0.5j)', "the thesis's T (§6.8)"]
    """
    roots = list(check_roots("roots", roots))
    if thesis_roots is None:
        return {"T of §6.8": roots, "faster (0.75, 0.65)": [0.75, 0.65] + roots[2:],
                "slower (0.92, 0.86)": [0.92, 0.86] + roots[2:]}
    fast, slow = around(roots)
    return {f"your T ({roots_text(roots)})": roots, f"faster ({roots_text(fast)})": list(fast),
            f"slower ({roots_text(slow)})": list(slow), "the thesis's T (§6.8)": list(thesis_roots)}


def comparison_responses(designs, A, B, Ts, n=800) -> tuple:
    """What Figs 6.3-6.4 draw for each design: the magnitude of T/Â, and that of B̂ H / T (the reference-to-output
    gain, H = T(1) / B(1)) in dB.

    Parameters
    ----------
    designs : dict
        Label -> closed-loop roots (as :func:`comparison` gives them).
    A : array_like
        Â(z^-1) of the design, with the integrator.
    B : array_like
        B̂(z^-1).
    Ts : float
        Sampling time (s).
    n : int
        Frequencies, from 1e-3 rad/sample to the Nyquist frequency.

    Returns
    -------
    tuple
        (f_Hz, {label: (magnitude of T/Â, magnitude of B̂H/T in dB)}).

    Examples
    --------
    >>> f, curves = comparison_responses({"one root": [0.5]}, [1, -1], [0, 1], 0.04, n=3)
    >>> round(float(curves["one root"][1][0]), 6)     # unit gain at low frequency: 0 dB
    0.0
    """
    A, B = poly.check("A", A, monic=True), poly.check("B", B, strictly_proper=True)
    Ts, n = checks.positive("Ts", Ts), checks.integer("n", n, 2)
    if poly.vanishes_at_one(B):
        raise ValueError("B(1) = 0 to rounding: B H / T has no unit DC gain to draw")
    w = np.linspace(1e-3, np.pi, n)
    ev = lambda p: poly.on_unit_circle(p, w)
    curves = {}
    for name, roots in designs.items():
        T = poly_from_roots(roots)
        curves[name] = (np.abs(ev(T) / ev(A)), 20 * np.log10(np.abs(ev(B) * T.sum() / B.sum() / ev(T))))
    return w / (2 * np.pi * Ts), curves


def roots_text(roots) -> str:
    """Closed-loop roots as the workbook names them: real ones, then each complex pair once as re ± im j.

    Parameters
    ----------
    roots : sequence of complex
        The roots.

    Returns
    -------
    str
        The text.

    Examples
    --------
    >>> roots_text([0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j])
    '0.86, 0.77, -0.5, 0.6 ± 0.5j'
    """
    roots = [complex(r) for r in check_roots("roots", roots)]
    real = [f"{r.real:.3g}" for r in roots if abs(r.imag) < 1e-12]
    pairs = [f"{r.real:.3g} ± {r.imag:.3g}j" for r in roots if r.imag > 1e-12]
    return ", ".join(real + pairs)


def mismatch_condition(A_hat, B_hat, A, B, G, T, n=2048):
    """Both sides of eq 6.23 on the unit circle: ``|G|`` and ``|T/Â| / |B/A - B̂/Â|``.

    The closed loop with the true plant B/A is stable if ``|G|`` < the right-hand side
    at every frequency (with the theorem's other conditions: Ŝ stable, the same
    number of unstable open-loop poles).

    Parameters
    ----------
    A_hat, B_hat : array_like
        The design model.
    A, B : array_like
        The true plant.
    G : array_like
        The controller's G(z^-1).
    T : array_like
        The desired closed-loop polynomial T(z^-1), monic.
    n : int
        Points on the upper half of the unit circle.

    Returns
    -------
    tuple of numpy.ndarray
        (w, lhs, rhs): frequencies in rad/sample on (0, pi] and the two sides of eq 6.23.
    """
    A_hat, A = poly.check("A_hat", A_hat, monic=True), poly.check("A", A, monic=True)
    B_hat, B = poly.check("B_hat", B_hat, strictly_proper=True), poly.check("B", B, strictly_proper=True)
    G, T = poly.check("G", G), poly.check("T", T, monic=True)
    n = checks.integer("n", n, 2)
    w = np.linspace(np.pi / n, np.pi, n)           # from just above 0: an integrator makes both sides infinite at z = 1
    ev = lambda p: poly.on_unit_circle(p, w)
    lhs = np.abs(ev(G))
    err = np.abs(ev(B) / ev(A) - ev(B_hat) / ev(A_hat))
    with np.errstate(divide="ignore"):
        rhs = np.abs(ev(T) / ev(A_hat)) / err
    return w, lhs, rhs


def export_controller(F, G, path, *, name="controller") -> dict:
    """Write a controller in the form the Appendix A C program loads: the F and G arrays and h = sum G.

    The C loop computes e = h r - G[0] y[0] - sum G[i] y[i], w = e - sum F[i] w[i],
    u += w (the integrator), so ``F`` and ``G`` are the design's polynomials with
    the integrator kept out of F.  Writes JSON (``.json``) or CSV (any other suffix).

    Parameters
    ----------
    F : array_like
        The controller's F(z^-1), monic.
    G : array_like
        The controller's G(z^-1).
    path : path-like
        The JSON file to write (a CSV beside it).
    name : str
        The controller's name in the file.

    Returns
    -------
    dict
        What was written.
    """
    F, G = poly.check("F", F, monic=True), poly.check("G", G)
    rec = {"name": name, "F": [float(v) for v in F], "G": [float(v) for v in G], "h": float(G.sum()),
           "note": "Appendix A: e = h*ref - sum G[i] y[i]; w = e - sum_{i>=1} F[i] w[i]; u = u + w, clamped to +-10 V"}
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    if p.suffix == ".json":
        p.write_text(json.dumps(rec, indent=1) + "\n")
    else:
        n = max(F.size, G.size)
        lines = ["index,F,G"] + [f"{i},{F[i] if i < F.size else ''},{G[i] if i < G.size else ''}" for i in range(n)]
        p.write_text("\n".join(lines) + f"\n# h = sum G = {G.sum():.10g}\n")
    data.wrote(p)
    return rec


def reconstruct_plant(A, B, T, F_printed, G_printed, *, half_ulp=5e-5, integrator=True):
    """A plant that rounds to the printed (A, B) and whose minimal-order design gives the printed (F0, G0).

    The thesis designed on its unrounded identified model; Table 5.3 prints it
    to four decimals, and the minimal-order controller is sensitive to that
    rounding.  This finds coefficients within +-``half_ulp`` of the printed ones
    (so that they print the same) whose design reproduces the printed F0 and G0,
    by bounded least squares (scipy).  Higher-order controllers designed on it
    are then predictions, not fits.

    Parameters
    ----------
    A, B : array_like
        The printed model.
    T : array_like
        The desired closed-loop polynomial T(z^-1), monic.
    F_printed, G_printed : array_like
        The printed minimal-order controller.
    half_ulp : float
        Half a unit in the last printed digit of A and B.
    integrator : bool
        The design includes an integrator.

    Returns
    -------
    tuple
        (A_rec, B_rec, info): the reconstructed polynomials and a dict with the residual of the fit
        (``max_misfit``), the shift from the printed model (``shift``) and whether a coefficient reached its
        bound (``at_bound``).
    """
    from scipy.optimize import least_squares
    A = poly.check("A", A, monic=True)
    B = poly.check("B", B, strictly_proper=True)
    T = poly.check("T", T, monic=True)
    Fp, Gp = poly.check("F_printed", F_printed, monic=True), poly.check("G_printed", G_printed)
    ia = np.arange(1, A.size)
    ib = np.flatnonzero(B)
    lim = half_ulp * (1 - 1e-6)

    def build(x):
        a, b = A.copy(), B.copy()
        a[ia] += x[: ia.size]
        b[ib] += x[ia.size:]
        return a, b

    def resid(x):
        a, b = build(x)
        F0, G0 = diophantine(with_integrator(a) if integrator else a, b, T)
        return np.concatenate([F0[1:] - Fp[1:], G0 - Gp, 1e-7 * x / half_ulp])

    n = ia.size + ib.size
    sol = least_squares(resid, np.zeros(n), bounds=(-lim * np.ones(n), lim * np.ones(n)), xtol=1e-15, ftol=1e-15, gtol=1e-15)
    a, b = build(sol.x)
    misfit = float(np.abs(resid(sol.x)[: Fp.size - 1 + Gp.size]).max())
    return a, b, {"max_misfit": misfit, "shift": sol.x, "at_bound": bool(np.any(np.abs(sol.x) > 0.99 * lim))}
