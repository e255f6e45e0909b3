"""Pole placement in a course's own terms: R, S, T controllers of python-control plants, their loops, margins and
sensitivity functions.

A controller here is the two-degree-of-freedom law **R(z^-1) u = T(z^-1) r - S(z^-1) y**, in Åström &
Wittenmark's letters (*Computer-Controlled Systems*), designed by placing the roots of the closed-loop polynomial
P = A R + B S. Landau & Zito (*Digital Control Systems*) write the same law with R and S the other way round,
S u = T r - R y (their S holds the integrator): :meth:`Controller.landau` gives that view, with their names of the
sensitivity functions. The thesis writes it F u = H r - G y with its integrator kept out of F (Chapter 6, eq 6.9;
§6.8): a :class:`Controller` carries R, S, T and the thesis's F, G, H and Youla P as views of one design. The layer
underneath is :mod:`rgo.design` (the Diophantine equation, Youla's parameterisation) and :mod:`rgo.robust` (the
margins); the plant comes in as python-control's ``TransferFunction`` (discrete, or continuous with a ``Ts``,
through a zero-order hold) or as the toolkit's arrays (A, B) in z^-1.

The sensitivity functions (:data:`SENSITIVITIES`), named by the signals they join, each with its sign, for the
loop L = B S / (A R): d is a disturbance added to the output y, n a noise added to the measurement of y, v a
disturbance added to the input u, e the equation error of A y = B u + e:

- ``"d->y"`` = A R / P, the output sensitivity (1 / (1 + L); Landau's S_yp): 1 / its peak is the modulus margin;
- ``"n->y"`` = -B S / P, minus the complementary sensitivity (Landau's S_yb; r -> y is B T / P);
- ``"d->u"`` = -A S / P, the input sensitivity (Landau's S_up; the same from n to u);
- ``"v->y"`` = B R / P, an input disturbance to the output (Landau's S_yv);
- ``"e->u"`` = -S / P, the equation error to u (the noise to input of §7.1, as :meth:`Controller.closed_loop`).

Templates (derived from the loop, not a reading): a modulus margin of at least ``dM`` is ``|d->y| <= 1 / dM``
everywhere. The closed loop stays stable under every delay up to ``tau`` (whole samples, by the small-gain theorem
with z^-k - 1 as a multiplicative perturbation, and a zero-order hold's fractions of one) when
``|n->y| < 1 / (2 sin(min(w tau, pi) / 2))`` at every frequency: a sufficient condition, finite at every frequency above 0 (where a delay does nothing). The
bounds it puts on ``|d->y|`` (as d->y + T = 1) are necessary for it, not sufficient: they are drawn as such.
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import control
import numpy as np

from . import checks, data, design, poly, robust

SENSITIVITIES = ("d->y", "n->y", "d->u", "v->y", "e->u")
"""The names of :meth:`Controller.sensitivity`'s functions (see the module's text)."""

FIGURE_SENSITIVITIES = ("d->y", "n->y", "d->u", "e->u")
"""The functions :func:`sensitivity_figure` draws by default, in its order."""

LANDAU = {"d->y": "S_yp", "n->y": "S_yb", "d->u": "S_up", "v->y": "S_yv"}
"""Landau & Zito's names of the sensitivity functions, same signs (:meth:`Controller.landau`)."""

WORDS = {"d->y": "output sensitivity", "n->y": "complementary sensitivity", "d->u": "input sensitivity",
         "v->y": "input disturbance to output", "e->u": "equation error to input"}
"""Each sensitivity function named in words."""

FORMULA = {"d->y": "A R / P", "n->y": "-B S / P", "d->u": "-A S / P", "v->y": "B R / P", "e->u": "-S / P"}
"""Each sensitivity function as a ratio of the controller's and plant's polynomials, P = A R + B S."""


def as_plant(plant, Ts=None):
    """A plant as the toolkit's polynomials in z^-1, ``(A, B, Ts)``, from a python-control transfer function or
    from arrays.

    Parameters
    ----------
    plant : control.TransferFunction or tuple
        A SISO transfer function (discrete, or continuous sampled at ``Ts`` through a zero-order hold:
        :func:`rgo.poly.from_tf`), or ``(A, B)`` in z^-1 (A monic, B with its delay as leading zeros).
    Ts : float, optional
        The sampling time (s): required with arrays and with a continuous transfer function.

    Returns
    -------
    tuple
        (A, B, Ts), B padded with zeros to at least A's length.

    Examples
    --------
    >>> import control
    >>> A, B, Ts = as_plant(control.tf([0.5], [1, -0.5], 0.1))
    >>> A.tolist(), B.tolist(), Ts
    ([1.0, -0.5], [0.0, 0.5], 0.1)
    >>> as_plant(([1, -0.5], [0, 0.5]))
    Traceback (most recent call last):
    ...
    ValueError: Ts must be given with a plant given as arrays (A, B): the sampling time in s
    """
    if isinstance(plant, control.TransferFunction):
        try:
            A, B, Ts = poly.from_tf(plant, Ts)
        except ValueError as exc:
            if str(exc).startswith("Ts"):
                raise
            raise ValueError(f"plant: {exc}") from None
    elif isinstance(plant, (tuple, list)) and len(plant) == 2:
        try:
            A = poly.check("A", plant[0], monic=True)
            B = poly.check("B", plant[1])
        except (ValueError, TypeError) as exc:
            raise type(exc)(f"plant (A, B): {exc}") from None
        if Ts is None:
            raise ValueError("Ts must be given with a plant given as arrays (A, B): the sampling time in s")
        Ts = checks.positive("Ts", Ts)
    else:
        raise TypeError(f"plant must be a control.TransferFunction or a pair (A, B) of arrays in z^-1, got "
                        f"{type(plant).__name__}")
    n = max(A.size, B.size)
    return A, np.pad(B, (0, n - B.size)), float(Ts)


def _readonly(p) -> np.ndarray:
    a = np.array(p, dtype=float)
    a.flags.writeable = False
    return a


class Controller:
    """An RST controller R u = T r - S y (Åström & Wittenmark's letters) for a plant B/A sampled at Ts: the result
    of :func:`rst_design`.

    Build it with :func:`rst_design` (or :func:`thesis_controller`); it is read-only (its arrays and its
    attributes), so that a controller handed to several users stays the one designed.

    Parameters
    ----------
    A, B : array_like
        The plant's own polynomials in z^-1 (A monic, B with its delay), the controller's integrator not included.
        A plant without delay (B[0] != 0) is taken exactly: P[0] = 1 + B[0] S[0] then divides every closed loop.
    R, S, T : array_like
        The controller: R monic, S, and T the reference polynomial (a constant gain, Landau's P / B(1), or
        Åström's t0 A_o: :func:`rst_design`'s ``reference``).
    Ts : float
        The sampling time (s).
    integral : bool
        Whether R holds an integrator (1 - z^-1) (the thesis's designs).
    P : array_like, optional
        The thesis's Youla polynomial (the RST literature's Q) the design was raised by; empty for a minimal order.
    F : array_like, optional
        The thesis's F as designed (R = F (1 - z^-1) with ``integral``), kept as it is; by default R's quotient by
        (1 - z^-1).

    Attributes
    ----------
    R, S, T : numpy.ndarray
        The RST polynomials.
    F, G, H, P : numpy.ndarray, numpy.ndarray, float, numpy.ndarray
        The thesis's names of the same design: F = R without its integrator (R itself for ``integral=False``),
        G = S, H = T[0] (a constant T only), P the Youla polynomial.
    A, B : numpy.ndarray
        The plant's polynomials.
    Ts : float
        The sampling time.
    integral : bool
        Whether R holds the integrator.
    plant : control.TransferFunction
        B / A, sampled at Ts.

    Examples
    --------
    >>> import control
    >>> K = rst_design(control.tf([0.5], [1, -0.5], 1.0), [0.2, 0.3], integral=True)
    >>> K.R.tolist(), K.S.round(3).tolist(), K.T.round(3).tolist()
    ([1.0, -1.0], [2.0, -0.88], [1.12])
    >>> round(float(K.closed_loop()["r->y"].dcgain()), 12)
    1.0
    >>> K.Ts = 0.5
    Traceback (most recent call last):
    ...
    AttributeError: a Controller is read-only: design another one (rst_design) instead of setting Ts
    """

    def __init__(self, A, B, R, S, T, Ts, integral=True, P=(), F=None):
        put = lambda k, v: object.__setattr__(self, k, v)
        put("A", _readonly(poly.check("A", A, monic=True)))
        put("B", _readonly(poly.check("B", B)))
        put("R", _readonly(poly.check("R", R, monic=True)))
        put("S", _readonly(poly.check("S", S)))
        put("T", _readonly(poly.check("T", T)))
        put("Ts", checks.positive("Ts", Ts))
        put("integral", checks.flag("integral", integral))
        put("P", _readonly(np.asarray(P, dtype=float).ravel()))
        if self.integral and not poly.vanishes_at_one(self.R):
            raise ValueError(f"R must hold the integrator (R(1) = 0) with integral=True, got R(1) = {self.R.sum():.3g}")
        if F is None:
            F = np.cumsum(self.R)[:-1] if self.integral else self.R
        F = poly.check("F", F, monic=True)
        want = np.convolve(F, [1.0, -1.0]) if self.integral else F
        if want.size != self.R.size or not np.allclose(want, self.R, rtol=0, atol=1e-9 * np.abs(self.R).max()):
            raise ValueError("F must be R without its integrator (R = F (1 - z^-1) with integral=True, R = F without)")
        put("_F", _readonly(F))
        if self.characteristic()[0] == 0:
            raise ValueError(f"B[0] S[0] = {self.B[0] * self.S[0]:.6g} cancels R[0] = 1: P = A R + B S has P[0] = 0, so "
                             "u[k] would be needed to compute u[k] (no causal closed loop)")

    def __setattr__(self, key, value):
        raise AttributeError(f"a Controller is read-only: design another one (rst_design) instead of setting {key}")

    def __delattr__(self, key):
        raise AttributeError(f"a Controller is read-only: {key} cannot be deleted")

    # the thesis's views
    @property
    def F(self) -> np.ndarray:
        """The thesis's F: R without its integrator (R itself when the controller has none)."""
        return self._F

    @property
    def G(self) -> np.ndarray:
        """The thesis's G, which is S."""
        return self.S

    @property
    def H(self) -> float:
        """The thesis's H, the constant T (refused for a polynomial T, which the thesis's law has no name for)."""
        if np.any(self.T[1:]):
            raise ValueError(f"H is the thesis's constant reference gain, but this controller's T = {self.T.tolist()} is "
                             "a polynomial: use T")
        return float(self.T[0])

    @property
    def plant(self) -> control.TransferFunction:
        """The plant B / A as python-control's transfer function, sampled at Ts."""
        return poly.to_tf(self.B, self.A, self.Ts)

    def landau(self) -> dict:
        """The same controller in Landau & Zito's letters, S u = T r - R y: their S is this R (with the integrator),
        their R this S; T and P = A S + B R are the same.

        Returns
        -------
        dict
            ``"S"``, ``"R"``, ``"T"``, ``"P"`` (arrays in z^-1), ``"law"`` (the law in their letters).

        Examples
        --------
        >>> K = rst_design(([1, -0.5], [0, 0.5]), [0.2, 0.3], Ts=1.0, integral=True)
        >>> L = K.landau()
        >>> L["S"].tolist() == K.R.tolist(), L["R"].tolist() == K.S.tolist(), L["law"]
        (True, True, 'S(z^-1) u = T(z^-1) r - R(z^-1) y')
        """
        return {"S": self.R.copy(), "R": self.S.copy(), "T": self.T.copy(), "P": self.characteristic(),
                "law": "S(z^-1) u = T(z^-1) r - R(z^-1) y"}

    def characteristic(self) -> np.ndarray:
        """The closed-loop polynomial P = A R + B S in z^-1 (the thesis calls it T).

        Returns
        -------
        numpy.ndarray
            Its coefficients, ascending in z^-1 (P[0] = 1 for a plant with delay).
        """
        return design.characteristic(self.A, self.B, self.R, self.S)

    def poles(self) -> np.ndarray:
        """The closed loop's roots in z (those at the origin left out): the roots of A R + B S.

        Returns
        -------
        numpy.ndarray
            The roots.
        """
        return design.characteristic_roots(self.A, self.B, self.R, self.S)

    def controller(self) -> control.TransferFunction:
        """The feedback part S / R as python-control's transfer function (the K of K S).

        Returns
        -------
        control.TransferFunction
            S / R.
        """
        return poly.to_tf(self.S, self.R, self.Ts)

    def loop(self) -> control.TransferFunction:
        """The loop gain L = B S / (A R) as python-control's transfer function.

        Returns
        -------
        control.TransferFunction
            L.
        """
        return poly.to_tf(np.convolve(self.B, self.S), np.convolve(self.A, self.R), self.Ts)

    def _over_P(self, num) -> control.TransferFunction:
        Pc = self.characteristic()
        return poly.to_tf(np.asarray(num, dtype=float) / Pc[0], Pc / Pc[0], self.Ts)

    def closed_loop(self) -> dict:
        """The closed loop's four transfer functions: r -> y = B T / P, e -> y = R / P, r -> u = A T / P (u itself)
        and e -> u = -S / P, with e the equation error of A y = B u + e and P = A R + B S; T the whole polynomial.

        Returns
        -------
        dict
            ``"r->y"``, ``"e->y"``, ``"r->u"``, ``"e->u"`` (python-control transfer functions).
        """
        return {"r->y": self._over_P(np.convolve(self.B, self.T)), "e->y": self._over_P(self.R),
                "r->u": self._over_P(np.convolve(self.A, self.T)), "e->u": self._over_P(-self.S)}

    def margins(self) -> dict:
        """The loop's margins and Nyquist verdict, :func:`rgo.robust.margins` of :meth:`loop`.

        Returns
        -------
        dict
            As :func:`rgo.robust.margins`.
        """
        return robust.margins(self.loop())

    def sensitivity(self, letters="signals") -> dict:
        """The sensitivity functions (see the module's text), each with its sign, as python-control transfer functions.

        Parameters
        ----------
        letters : str
            ``"signals"`` for the names of :data:`SENSITIVITIES` (``"d->y"``, ...), ``"landau"`` for Landau &
            Zito's S_yp, S_yb, S_up, S_yv (the same functions and signs).

        Returns
        -------
        dict
            name -> control.TransferFunction.
        """
        num = self._numerators()
        if letters == "landau":
            return {LANDAU[k]: self._over_P(num[k]) for k in LANDAU}
        if letters != "signals":
            raise ValueError(f"letters must be 'signals' or 'landau', got {letters!r}")
        return {k: self._over_P(v) for k, v in num.items()}

    def _numerators(self) -> dict:
        """The sensitivity functions' numerators over P = A R + B S, signed (one home for :meth:`sensitivity` and
        :meth:`sensitivity_response`)."""
        return {"d->y": np.convolve(self.A, self.R), "n->y": -np.convolve(self.B, self.S),
                "d->u": -np.convolve(self.A, self.S), "v->y": np.convolve(self.B, self.R), "e->u": -self.S}

    def sensitivity_response(self, f_Hz=None) -> dict:
        """The magnitudes of the sensitivity functions on a frequency grid.

        Parameters
        ----------
        f_Hz : array_like, optional
            Frequencies (Hz) up to the Nyquist frequency; default 1,000 log-spaced over three decades below it.

        Returns
        -------
        dict
            ``"f_Hz"`` and one array of magnitudes per name of :data:`SENSITIVITIES`.
        """
        f_Hz = frequency_grid(self.Ts) if f_Hz is None else _grid("f_Hz", f_Hz, self.Ts)
        w = 2 * np.pi * f_Hz * self.Ts
        ev = lambda q: poly.on_unit_circle(q, w)
        Pc = ev(self.characteristic())
        return {"f_Hz": f_Hz, **{k: np.abs(ev(v) / Pc) for k, v in self._numerators().items()}}

    def peaks(self) -> dict:
        """The peak of each sensitivity function over the unit circle, with its frequency.

        The peak of ``|d->y|`` is 1 / the modulus margin of :func:`rgo.robust.margins` (found at every stationary
        point, not on a grid); the others are taken on a dense grid and refined by a bounded search around its
        largest value.

        Returns
        -------
        dict
            name -> (peak, f_Hz) for every name of :data:`SENSITIVITIES`.
        """
        from scipy.optimize import minimize_scalar
        m = self.margins()
        out = {"d->y": (1.0 / m["modulus_margin"], float(m["modulus_margin_f_Hz"]))}
        nyq = 0.5 / self.Ts
        f = np.linspace(0.0, nyq, 4001)                  # from z = 1 to z = -1
        resp = self.sensitivity_response(f)
        for name in SENSITIVITIES[1:]:
            mags = resp[name]
            k = int(np.nanargmax(mags))
            lo, hi = f[max(k - 1, 0)], f[min(k + 1, f.size - 1)]
            res = minimize_scalar(lambda x, key=name: -float(self.sensitivity_response([x])[key][0]),
                                  bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
            best = (float(mags[k]), float(f[k]))
            if -res.fun > best[0]:
                best = (float(-res.fun), float(res.x))
            out[name] = best
        return out

    def step(self, seconds=None, n=None) -> dict:
        """The response to a unit reference step: y and u, computed from R u = T r - S y and A y = B u.

        Parameters
        ----------
        seconds : float, optional
            The horizon (s); default from the slowest closed-loop root (:func:`horizon`).
        n : int, optional
            The number of samples instead (at least 2).

        Returns
        -------
        dict
            ``"t"`` (s), ``"y"``, ``"u"``.
        """
        from scipy.signal import lfilter
        if n is None:
            seconds = horizon(self.poles(), self.Ts) if seconds is None else checks.positive("seconds", seconds)
            n = max(int(round(seconds / self.Ts)) + 1, 2)
        else:
            n = checks.integer("n", n, minimum=2)
        r = np.ones(n)
        Pc = self.characteristic()
        return {"t": np.arange(n) * self.Ts, "y": lfilter(np.convolve(self.T, self.B), Pc, r),
                "u": lfilter(np.convolve(self.T, self.A), Pc, r)}

    def difference_equation(self) -> str:
        """The law the controller implements, in words a program can follow.

        Returns
        -------
        str
            u[k] as a sum over past samples.
        """
        return ("R(z^-1) u = T(z^-1) r - S(z^-1) y, i.e. u[k] = (sum_i T[i] r[k-i] - sum_i S[i] y[k-i] "
                f"- sum_{{i>=1}} R[i] u[k-i]) / R[0], one step every Ts = {self.Ts:g} s")

    def to_dict(self, name="controller") -> dict:
        """The controller as plain numbers (what :meth:`export` writes as JSON).

        Parameters
        ----------
        name : str
            Its name.

        Returns
        -------
        dict
            ``name``, ``Ts_s``, ``R``, ``S``, ``T``, ``integral``, ``equation``, the plant's ``A`` and ``B``, the
            thesis's ``F``, ``G`` and ``H`` (``H`` None for a polynomial T) and ``convention``.
        """
        fl = lambda p: [float(v) for v in p]
        H = None if np.any(self.T[1:]) else self.H
        return {"name": name, "Ts_s": self.Ts, "R": fl(self.R), "S": fl(self.S), "T": fl(self.T),
                "integral": self.integral, "equation": self.difference_equation(), "A": fl(self.A), "B": fl(self.B),
                "F": fl(self.F), "G": fl(self.G), "H": H,
                "convention": "Astrom & Wittenmark: R u = T r - S y (Landau & Zito swap R and S)"}

    def export(self, path, name="controller") -> dict:
        """Write the controller with its Ts and the difference equation it implements: JSON (``.json``) or a C
        header (``.h``) with the coefficients, a state struct, an initialisation and a step function.

        The header's functions are ``static inline`` (plain ``static __inline__`` for GCC in C89), so it can be
        included in several translation units of one program; ``NAME_init(s, r, y, u)`` fills the past samples
        with the first reading and the command in force, so the first step gives that command again when r and y
        agree and the controller holds an integrator (T(1) = S(1)), or wherever the loop is at rest there (bumpless, as
        Appendix A's loop starts).

        Parameters
        ----------
        path : path-like
            The file to write; its suffix chooses the format.
        name : str
            The controller's name: an ASCII C identifier (letters, digits, _) for a header.

        Returns
        -------
        dict
            What was written (:meth:`to_dict`).
        """
        p = Path(path)
        if p.suffix not in (".json", ".h"):
            raise ValueError(f"path must end in .json or .h (the format), got {p.name!r}")
        if not isinstance(name, str) or not (name.isascii() and name.isidentifier()):
            raise ValueError(f"name must be an ASCII identifier (letters a-z, A-Z, digits, _), got {name!r}")
        rec = self.to_dict(name)
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(json.dumps(rec, indent=1) + "\n" if p.suffix == ".json" else _c_header(rec))
        data.wrote(p)
        return rec

    def __repr__(self):
        r = lambda p: "[" + ", ".join(f"{v:.6g}" for v in p) + "]"
        return (f"Controller(R={r(self.R)}, S={r(self.S)}, T={r(self.T)}, Ts={self.Ts:g}"
                f"{'' if self.integral else ', integral=False'})")


def _c_header(rec) -> str:
    n = rec["name"]
    N = n.upper()
    arr = lambda key: f"static const double {n}_{key}[{len(rec[key])}] = {{" + \
        ", ".join(repr(v) for v in rec[key]) + "};"
    NR, NS, NT = len(rec["R"]), len(rec["S"]), len(rec["T"])
    return "\n".join([
        f"/* {n}: an RST controller written by rgo.rst.Controller.export", f" * {rec['equation']}",
        f" * plant A = {rec['A']}, B = {rec['B']} (ascending powers of z^-1) */",
        f"#ifndef {N}_H", f"#define {N}_H", "",
        "#if defined(__STDC_VERSION__) && __STDC_VERSION__ >= 199901L",
        f"#define {N}_INLINE static inline", "#elif defined(__GNUC__)", f"#define {N}_INLINE static __inline__",
        "#else", f"#define {N}_INLINE static", "#endif", "",
        f"#define {N}_TS_S {rec['Ts_s']!r}", arr("R"), arr("S"), arr("T"), "",
        "/* past samples, newest first */",
        f"typedef struct {{ double r[{NT}]; double y[{NS}]; double u[{NR}]; }} {n}_state;", "",
        "/* before the first step: the first reference r and reading y, and the command u in force (bumpless) */",
        f"{N}_INLINE void {n}_init({n}_state *s, double r, double y, double u)", "{", "    int i;",
        f"    for (i = 0; i < {NT}; i++) s->r[i] = r;", f"    for (i = 0; i < {NS}; i++) s->y[i] = y;",
        f"    for (i = 0; i < {NR}; i++) s->u[i] = u;", "}", "",
        "/* one sample: the new reference r and measurement y in, the control u out */",
        f"{N}_INLINE double {n}_step({n}_state *s, double r, double y)", "{", "    int i;", "    double acc = 0.0;",
        f"    for (i = {NT} - 1; i > 0; i--) s->r[i] = s->r[i - 1];", "    s->r[0] = r;",
        f"    for (i = {NS} - 1; i > 0; i--) s->y[i] = s->y[i - 1];", "    s->y[0] = y;",
        f"    for (i = 0; i < {NT}; i++) acc += {n}_T[i] * s->r[i];",
        f"    for (i = 0; i < {NS}; i++) acc -= {n}_S[i] * s->y[i];",
        f"    for (i = 1; i < {NR}; i++) acc -= {n}_R[i] * s->u[i - 1];",
        f"    for (i = {NR} - 1; i > 0; i--) s->u[i] = s->u[i - 1];",
        f"    s->u[0] = acc / {n}_R[0];", "    return s->u[0];", "}", "", "#endif", ""])


def frequency_grid(Ts, n=1000) -> np.ndarray:
    """A log-spaced frequency grid (Hz) over the three decades below the Nyquist frequency 1 / (2 Ts).

    Parameters
    ----------
    Ts : float
        The sampling time (s).
    n : int
        The number of points.

    Returns
    -------
    numpy.ndarray
        The frequencies, the last the Nyquist frequency.

    Examples
    --------
    >>> f = frequency_grid(0.04, 4)
    >>> f.round(4).tolist()
    [0.0125, 0.125, 1.25, 12.5]
    """
    Ts = checks.positive("Ts", Ts)
    n = checks.integer("n", n, minimum=2)
    nyq = 0.5 / Ts
    return np.logspace(np.log10(nyq) - 3, np.log10(nyq), n)


def _grid(name, f_Hz, Ts):
    f = checks.array(name, f_Hz)
    if np.any(f < 0) or np.any(f > 0.5 / Ts * (1 + 1e-12)):
        raise ValueError(f"{name} must be frequencies from 0 up to the Nyquist frequency {0.5 / Ts:g} Hz")
    return f


def horizon(roots, Ts, settle=0.001, lo=20, hi=20000) -> float:
    """A step plot's horizon (s) from the slowest closed-loop root: the time its mode takes to fall to ``settle``
    of its start, twice over (a double root, a slow overshoot), between ``lo`` and ``hi`` samples.

    Parameters
    ----------
    roots : array_like
        The closed-loop roots in z.
    Ts : float
        The sampling time (s).
    settle : float
        The fraction a mode decays to.
    lo, hi : int
        The fewest and most samples.

    Returns
    -------
    float
        The horizon in s.

    Examples
    --------
    >>> round(horizon([0.5], 0.04), 2)             # 20 samples at the least
    0.8
    >>> round(horizon([0.98, 0.5], 0.04), 2)       # 0.98^n = 0.001: n = 342, twice over
    27.36
    """
    Ts = checks.positive("Ts", Ts)
    roots = design.check_roots("roots", roots)
    r = float(np.max(np.abs(roots))) if roots.size else 0.0
    if not r < 1:
        return hi * Ts
    n = 2 * math.ceil(math.log(settle) / math.log(r)) if r > 0 else lo
    return min(max(n, lo), hi) * Ts


def rst_design(plant, roots, *, integral, Ts=None, n_p=None, reference="gain", observer=None, allow_unstable=False,
               tol=design.REFUSE_RCOND):
    """An RST controller placing the closed-loop roots of a plant: the Diophantine equation A R + B S = P, raised by
    Youla's parameterisation to n_p when asked (:func:`rgo.design.diophantine`, :func:`rgo.design.youla`).

    With ``integral`` (the thesis's, §6.8) R holds an integrator, so the loop has no steady-state error to a step
    and to a constant load: the design plant is A (1 - z^-1). Nothing is taken from the thesis: the sampling time
    comes from the plant (or ``Ts``), the order is the minimal one unless ``n_p`` is given, and ``integral`` is
    always said.

    Parameters
    ----------
    plant : control.TransferFunction or tuple
        As :func:`as_plant`: a SISO transfer function, or ``(A, B)`` with ``Ts``.
    roots : array_like
        The roots of P in z (complex ones with their conjugates), at most :func:`most_roots` of them for the
        minimal order; P's other roots are at the origin.
    integral : bool
        Put an integrator in R.
    Ts : float, optional
        The sampling time (s), as :func:`as_plant` needs it.
    n_p : int, optional
        The Youla polynomial's degree (the thesis's P, minimising ||S||_2); ``None`` for the minimal order.
    reference : str
        The reference polynomial T, each giving r -> y a DC gain of one: ``"gain"`` a constant,
        T = P(1) / B(1) (= S(1) with the integrator; the thesis's H); ``"landau"`` Landau & Zito's T = P / B(1),
        so that r -> y = B / B(1) (the roots of P cancelled; a reference model goes in front); ``"astrom"``
        Åström & Wittenmark's T = t0 A_o, the observer polynomial A_o of the roots named in ``observer`` and
        t0 = A_c(1) / B(1) for P = A_c A_o, so that r -> y = t0 B / A_c.
    observer : array_like, optional
        With ``reference="astrom"``: the roots of P that make A_o (each one of ``roots``).
    allow_unstable, tol
        As :func:`rgo.design.diophantine`'s.

    Returns
    -------
    Controller
        The design.

    Raises
    ------
    ValueError
        A plant without delay (B[0] != 0), roots outside the unit circle (unless ``allow_unstable``), more roots
        than the plant's order allows (the count it allows is named), a plant whose A and B share a root, a B with
        a zero at z = 1 under integral action.

    Examples
    --------
    >>> import control
    >>> motor = control.tf([12], [0.25, 1, 0])                  # a DC motor, G(s) = 12 / (s (0.25 s + 1))
    >>> K = rst_design(motor, [0.8, 0.7, 0.6], Ts=0.04, integral=True)
    >>> np.round(np.sort(K.poles().real), 6).tolist()
    [0.6, 0.7, 0.8]
    >>> Ka = rst_design(motor, [0.8, 0.7, 0.6], Ts=0.04, integral=True, reference="astrom", observer=[0.6])
    >>> round(float(Ka.closed_loop()["r->y"].dcgain()), 12), len(Ka.T)
    (1.0, 2)
    >>> rst_design(motor, [0.8, 0.7, 0.6, 0.5, 0.4], Ts=0.04, integral=True)
    Traceback (most recent call last):
    ...
    ValueError: roots: 5 given, but this plant (n_A = 2, n_B = 2, with the integrator) allows at most 4 for the minimal order; give at most 4 (the rest are at the origin)
    """
    A, B, Ts = as_plant(plant, Ts)
    integral = checks.flag("integral", integral)
    allow_unstable = checks.flag("allow_unstable", allow_unstable)
    tol = checks.positive("tol", tol)
    roots = design.check_roots("roots", roots)
    if reference not in ("gain", "landau", "astrom"):
        raise ValueError(f"reference must be 'gain', 'landau' or 'astrom', got {reference!r}")
    if (observer is not None) != (reference == "astrom"):
        raise ValueError("observer (the roots of A_o) goes with reference='astrom', and only with it")
    if B[0] != 0:
        raise ValueError("plant must have at least one sample of delay (B[0] == 0; a continuous plant through a "
                         "zero-order hold has it)")
    most = most_roots((A, B), Ts, integral=integral)
    if roots.size > most:
        raise ValueError(f"roots: {roots.size} given, but this plant (n_A = {design.degree(A)}, n_B = "
                         f"{design.degree(B)}{', with the integrator' if integral else ''}) allows at most {most} for "
                         f"the minimal order; give at most {most} (the rest are at the origin)")
    outside = roots[np.abs(roots) >= 1 - 1e-12]
    if outside.size and not allow_unstable:
        raise ValueError(f"roots: z = {complex(outside[0]):.4g} (|z| = {abs(outside[0]):.4g}) is on or outside the "
                         "unit circle: the closed loop would be unstable; pass allow_unstable=True to design it anyway")
    if integral and poly.vanishes_at_one(B):
        raise ValueError("B has a zero at z = 1 (B(1) = 0), which cancels R's integrator 1 - z^-1: no controller with "
                         "integral action places these roots (pass integral=False)")
    Ad = design.with_integrator(A) if integral else A
    Pc = design.poly_from_roots(roots)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            F, G = design.diophantine(Ad, B, Pc, tol=tol, allow_unstable=True)
        except ValueError as exc:
            raise ValueError(_rst_letters(str(exc), integral)) from None
    for w in caught:
        if not str(w.message).startswith("T has a root"):         # the roots were checked above, in this layer's words
            warnings.warn(_rst_letters(str(w.message), integral), w.category, stacklevel=2)
    if outside.size:
        warnings.warn(f"roots: z = {complex(outside[0]):.4g} is on or outside the unit circle: the closed loop is "
                      "unstable", UserWarning, stacklevel=2)
    P = np.array([])
    if n_p is not None:
        F, G, P = design.youla(Ad, B, F, G, checks.integer("n_p", n_p))
    R = np.convolve(F, [1.0, -1.0]) if integral else F
    T = _reference(reference, observer, roots, B, G, Pc, integral)
    return Controller(A, B, R, G, T, Ts, integral=integral, P=P, F=F)


def _reference(reference, observer, roots, B, S, Pc, integral):
    """The reference polynomial T of :func:`rst_design`'s ``reference`` (r -> y with a DC gain of one)."""
    if reference == "gain":
        return [design.integrator_precompensator(S) if integral else design.precompensator(B, Pc)]
    if poly.vanishes_at_one(B):
        raise ValueError("B has a zero at z = 1 (B(1) = 0): no reference polynomial gives r -> y a DC gain of one")
    if reference == "landau":
        return Pc / B.sum()
    obs = design.check_roots("observer", observer)
    left = list(roots)                                  # P = A_c A_o: A_c's roots are those left over
    for z in obs:
        k = next((i for i, w in enumerate(left) if abs(w - z) <= 1e-9 * max(1.0, abs(z))), None)
        if k is None:
            raise ValueError(f"observer: z = {complex(z):.4g} is not one of the roots of P (roots)")
        left.pop(k)
    return design.poly_from_roots(obs) * (design.poly_from_roots(left).sum() / B.sum())


def _rst_letters(message, integral) -> str:
    """A message of :mod:`rgo.design` (the thesis's letters: A F + B G = T) in this layer's: A R + B S = P."""
    out = message.replace("A F + B G = T", "A R + B S = P")
    if integral:
        out = out.replace("A and B have a common root", "A (1 - z^-1) (the plant with R's integrator) and B have a "
                          "common root")
    return out


place = rst_design
"""The name this module's design had before :func:`rst_design` (python-control's ``place`` is state feedback)."""


def most_roots(plant, Ts=None, *, integral) -> int:
    """How many closed-loop roots :func:`rst_design` can place for a plant at the minimal order: na + nb - 1 of the
    design plant (A (1 - z^-1) with ``integral``).

    Parameters
    ----------
    plant : control.TransferFunction or tuple
        As :func:`as_plant`.
    Ts : float, optional
        As :func:`as_plant`.
    integral : bool
        Whether R holds an integrator.

    Returns
    -------
    int
        The count.

    Examples
    --------
    >>> most_roots(([1, -0.5], [0, 0.5]), Ts=1.0, integral=True)
    2
    """
    A, B, _ = as_plant(plant, Ts)
    na = design.degree(A) + bool(checks.flag("integral", integral))
    nb = design.degree(B)
    return max(na + nb - 1, nb)


def from_fg(Ai, B, F, G, Ts, P=()) -> Controller:
    """The thesis's controller F (1 - z^-1) u = H r - G y on its design plant Â = A (1 - z^-1) (Chapter 6,
    §6.8) as a :class:`Controller`: R = F (1 - z^-1), S = G, T = H = G(1).

    Parameters
    ----------
    Ai : array_like
        Â(z^-1) = A (1 - z^-1), monic, with its root at z = 1.
    B : array_like
        B(z^-1), its delay as leading zeros.
    F, G : array_like
        The controller (F monic, without the integrator).
    Ts : float
        The sampling time (s).
    P : array_like, optional
        The Youla polynomial it was raised by.

    Returns
    -------
    Controller
        The same controller in R, S, T.

    Examples
    --------
    >>> K = from_fg([1, -1.5, 0.5], [0, 1], [1], [0.25], 1.0)
    >>> K.A.tolist(), K.R.tolist(), K.T.tolist()
    ([1.0, -0.5], [1.0, -1.0], [0.25])
    """
    A = design.without_integrator(Ai)
    F, G = poly.check("F", F, monic=True), poly.check("G", G)
    return Controller(A, B, np.convolve(F, [1.0, -1.0]), G, [G.sum()], Ts, P=P, F=F)


def fit_roots(roots, most) -> tuple:
    """The closed-loop roots a plant can take, at most ``most`` of them: where there are more, the fastest (smallest
    ``|z|``) go to the origin first, a complex pair together, so the dominant roots, which set the speed, stay.

    Parameters
    ----------
    roots : sequence of complex
        The roots asked for (complex ones with their conjugates).
    most : int
        How many the plant allows (:func:`most_roots`).

    Returns
    -------
    tuple
        (kept, dropped), each a list of complex in the order given.

    Examples
    --------
    >>> fit_roots([0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j], 4)
    ([(0.86+0j), (0.77+0j), (0.6+0.5j), (0.6-0.5j)], [(-0.5+0j)])
    >>> fit_roots([0.9, 0.5 + 0.5j, 0.5 - 0.5j], 2)           # a pair cannot be split: the real root stays
    ([(0.9+0j)], [(0.5+0.5j), (0.5-0.5j)])
    """
    roots = [complex(r) for r in design.check_roots("roots", roots)]
    most = checks.integer("most", most)
    groups, used = [], set()
    for i, z in enumerate(roots):
        if i in used:
            continue
        used.add(i)
        mate = next((j for j, w in enumerate(roots) if j not in used and abs(z.imag) > 1e-12
                     and abs(w - z.conjugate()) < 1e-9), None)
        if mate is not None:
            used.add(mate)
        groups.append([i] if mate is None else [i, mate])
    keep, room = set(), most
    for g in sorted(groups, key=lambda g: -abs(roots[g[0]])):        # the slowest first
        if len(g) <= room:
            keep.update(g)
            room -= len(g)
    return [z for i, z in enumerate(roots) if i in keep], [z for i, z in enumerate(roots) if i not in keep]


def thesis_controller(order=6) -> Controller:
    """A controller of Tables 6.1-6.3 (§6.8's design on the reconstructed model 1 of Table 5.3) as a
    :class:`Controller`: ``"min"`` or n_p = 0..7 (the thesis's selected one is n_p = 6).

    Parameters
    ----------
    order : str or int
        As :func:`rgo.robust.controller`.

    Returns
    -------
    Controller
        R = F (1 - z^-1), S = G, T = G(1), at the thesis's Ts.

    Examples
    --------
    >>> K = thesis_controller(6)
    >>> len(K.S), K.Ts
    (12, 0.04)
    """
    Ai, B, _, _ = robust.thesis_design()
    F, G, P = robust.controller(order)
    return from_fg(Ai, B, F, G, data.TS, P)


def sensitivity_figure(controllers, f_Hz=None, *, modulus_margin=0.5, delay_margin_s=None,
                       names=FIGURE_SENSITIVITIES, axes=None, xscale="log"):
    """A teacher's standard plot: the output, complementary and input sensitivities and the equation error to u, in
    dB against frequency, with the modulus-margin and delay-margin templates (see the module's text), one panel per
    function, one line per controller.

    Parameters
    ----------
    controllers : Controller or dict
        One controller, or name -> Controller (all at one Ts).
    f_Hz : array_like, optional
        The frequency grid (default :func:`frequency_grid`, or 0 to f_s / 2 linearly with ``xscale="linear"``).
    modulus_margin : float
        The modulus margin the ``|d->y|`` template asks for (0.5, -6 dB, is a course's usual value).
    delay_margin_s : float, optional
        The delay margin the templates ask for (default one sample, Ts).
    names : sequence of str
        Which functions, from :data:`SENSITIVITIES`.
    axes : sequence of matplotlib.axes.Axes, optional
        One per name; default a new figure.
    xscale : str
        ``"log"`` (python-control's Bode plots) or ``"linear"`` from 0 to f_s / 2 (as Landau & Zito plot them).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    # the lines marked "pragma: no mutate" only style the figure (make mutation leaves them alone); what is drawn
    # is tested, panel by panel
    import matplotlib.pyplot as plt
    Ks = {"controller": controllers} if isinstance(controllers, Controller) else dict(controllers)
    if not Ks or not all(isinstance(K, Controller) for K in Ks.values()):
        raise TypeError("controllers must be a Controller or a non-empty dict name -> Controller")
    Ts = next(iter(Ks.values())).Ts
    if any(not math.isclose(K.Ts, Ts) for K in Ks.values()):
        raise ValueError("controllers must share one sampling time Ts")
    if isinstance(names, str) or not isinstance(names, (list, tuple)):
        raise TypeError(f"names must be a list of some of {SENSITIVITIES}, got {names!r}")
    bad = [n for n in names if n not in SENSITIVITIES]
    if bad or not names:
        raise ValueError(f"names must be some of {SENSITIVITIES}, got {list(names)!r}")
    if xscale not in ("log", "linear"):
        raise ValueError(f"xscale must be 'log' or 'linear', got {xscale!r}")
    if f_Hz is not None:
        f = _grid("f_Hz", f_Hz, Ts)
    else:
        f = frequency_grid(Ts) if xscale == "log" else np.linspace(0.0, 0.5 / Ts, 1000)
    tpl = templates(f, Ts, modulus_margin=modulus_margin, delay_margin_s=delay_margin_s)
    made = axes is None
    if made:
        fig, axes = plt.subplots(len(names), 1, figsize=(7, 2.3 * len(names)), sharex=True, squeeze=False)  # pragma: no mutate
        axes = axes[:, 0]
    fig = axes[0].figure
    db = lambda m: 20 * np.log10(np.maximum(m, 1e-300))
    for name, K in Ks.items():
        resp = K.sensitivity_response(f)
        for ax, key in zip(axes, names):
            ax.plot(f, db(resp[key]), label=name)
    for ax, key in zip(axes, names):
        if key == "d->y":
            ax.plot(f, db(tpl["d->y_modulus"]), "k--", lw=1, label=f"modulus margin {modulus_margin:g}")  # pragma: no mutate
            ax.plot(f, db(tpl["d->y_delay_upper"]), "k:", lw=1,  # pragma: no mutate
                    label=f"delay margin {tpl['delay_margin_s']:g} s (necessary)")
            lower = tpl["d->y_delay_lower"]
            ax.plot(f[lower > 0], db(lower[lower > 0]), "k:", lw=1)  # pragma: no mutate
        elif key == "n->y":
            ax.plot(f, db(tpl["n->y_delay"]), "k:", lw=1, label=f"delay margin {tpl['delay_margin_s']:g} s (sufficient)")  # pragma: no mutate
        ax.set_xscale(xscale)
        ax.set_ylabel(f"{WORDS[key]}\n|{key}| = |{FORMULA[key].lstrip('-')}| [dB]", fontsize=8)  # pragma: no mutate
        ax.grid(True, which="both", alpha=0.3)  # pragma: no mutate
        ax.legend(fontsize=7, loc="best")  # pragma: no mutate
    axes[-1].set_xlabel("frequency [Hz]")  # pragma: no mutate
    if made:
        fig.tight_layout(rect=(0, 0, 1, 0.97))          # pragma: no mutate (room above for a title)
    return fig


def templates(f_Hz, Ts, *, modulus_margin=0.5, delay_margin_s=None) -> dict:
    """The modulus-margin and delay-margin templates on a frequency grid (see the module's text).

    Parameters
    ----------
    f_Hz : array_like
        Frequencies (Hz), up to the Nyquist frequency.
    Ts : float
        The sampling time (s).
    modulus_margin : float
        The modulus margin asked for, in (0, 1].
    delay_margin_s : float, optional
        The delay margin asked for (s); default one sample, Ts.

    Returns
    -------
    dict
        ``"f_Hz"``; ``"d->y_modulus"`` (1 / the modulus margin: sufficient and necessary); ``"n->y_delay"``
        (``1 / (2 sin(min(w tau, pi) / 2))``: ``|n->y|`` below it everywhere is sufficient for every delay up to
        tau, finite above 0 Hz); ``"d->y_delay_upper"`` (1 + that) and ``"d->y_delay_lower"`` (1 - that where
        positive, 0 elsewhere): the band ``|d->y|`` must keep for the ``n->y`` template to hold (necessary, not
        sufficient); ``"delay_margin_s"``.

    Examples
    --------
    >>> t = templates([3.125, 6.25, 12.5], 0.04)    # tau = Ts: w tau = pi at the Nyquist frequency
    >>> t["n->y_delay"].round(4).tolist(), t["d->y_delay_lower"].round(4).tolist()
    ([1.3066, 0.7071, 0.5], [0.0, 0.2929, 0.5])
    """
    Ts = checks.positive("Ts", Ts)
    f = _grid("f_Hz", f_Hz, Ts)
    mm = checks.positive("modulus_margin", modulus_margin)
    if mm > 1:
        raise ValueError(f"modulus_margin must be in (0, 1] (it is a distance to -1 no larger than 1 for a loop "
                         f"gain that vanishes at high frequency), got {modulus_margin!r}")
    tau = Ts if delay_margin_s is None else checks.positive("delay_margin_s", delay_margin_s)
    # the largest |e^(-j w t) - 1| over the delays 0 <= t <= tau: 2 sin(w tau / 2) up to w tau = pi, 2 beyond
    with np.errstate(divide="ignore"):
        tT = 1.0 / (2 * np.sin(np.minimum(2 * np.pi * f * tau, np.pi) / 2))
    return {"f_Hz": f, "d->y_modulus": np.full(f.shape, 1.0 / mm), "n->y_delay": tT, "d->y_delay_upper": 1 + tT,
            "d->y_delay_lower": np.maximum(1 - tT, 0.0), "delay_margin_s": tau}
