"""Chapter 4c: the orthosis leg as a pendulum (eq 4.37-4.49).

Lagrange's equation for a leg of mass m, centre of gravity a1 below the hip,
own inertia J1 and viscous friction C1 gives

    M theta'' + N theta' + P sin(theta) = Q,   M = J1 + m a1^2, N = C1, P = m g a1

linearised (sin theta = theta) into x' = am x + bm Q with
am = [[0, 1], [-P/M, -N/M]], bm = [0, 1/M].  Beyond the linear model, a
Coulomb friction torque with stiction (``coulomb``, per unit M, in rad/s^2)
stops the swing for good once the speed is small and gravity cannot beat it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import integrate, optimize

from . import checks, ident

G = 9.81


@dataclass(frozen=True)
class Leg:
    """Physical parameters of the leg (SI).

    Parameters
    ----------
    m : float
        Mass (kg).
    a1 : float
        Centre of gravity below the hip (m).
    J1 : float
        Own inertia (kg m^2).
    C1 : float
        Viscous friction (N m s/rad).
    g : float
        Gravity (m/s^2).

    Examples
    --------
    >>> leg = Leg(m=13, a1=0.73, J1=0.849, C1=0.283)
    >>> round(leg.M, 3), round(leg.P, 2)
    (7.777, 93.1)
    """

    m: float
    a1: float
    J1: float
    C1: float
    g: float = G

    def __post_init__(self):
        for name in ("m", "a1", "J1", "g"):
            checks.positive(name, getattr(self, name))
        if not np.isfinite(self.C1) or self.C1 < 0:
            raise ValueError(f"C1 must be a non-negative finite number, got {self.C1!r}")

    @property
    def M(self) -> float:
        return self.J1 + self.m * self.a1 ** 2

    @property
    def P(self) -> float:
        return self.m * self.g * self.a1

    @property
    def N(self) -> float:
        return self.C1

    def state_space(self):
        """(am, bm) of the linearised model (eq 4.46)."""
        return (np.array([[0.0, 1.0], [-self.P / self.M, -self.N / self.M]]), np.array([[0.0], [1.0 / self.M]]))


def swing(t, theta0, k, c, coulomb=0.0, *, linear=False, omega0=0.0, max_step=0.005):
    """Free swing released from rest at ``theta0`` (rad): theta(t).

    Parameters
    ----------
    t : array_like
        Increasing sample times (s), starting at the release.
    theta0 : float
        Release angle (rad).
    k, c : float
        P/M (1/s^2) and N/M (1/s): the entries -am[1,0] and -am[1,1].
    coulomb : float
        Coulomb (and stiction) friction per unit M (rad/s^2); 0 for none.
    linear : bool
        Use theta for sin(theta) (the thesis's model).
    omega0 : float
        Speed at the release (rad/s).
    max_step : float
        Longest integration step (s).  The default is the one the synthetic recording was generated with;
        :func:`fit_swing` passes ``inf`` (a third of the steps, the same swing to 1e-8 rad).

    Returns
    -------
    numpy.ndarray
        theta at the times t (rad).

    Examples
    --------
    >>> t = np.linspace(0, 1, 5)
    >>> np.allclose(swing(t, 0.1, 14.5, 0.0, linear=True), 0.1 * np.cos(np.sqrt(14.5) * t))
    True
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) <= 0) or not np.all(np.isfinite(t)):
        raise ValueError("t must be a 1-D increasing grid of finite times")
    for name, v in (("k", k), ("c", c), ("coulomb", coulomb)):
        if not np.isfinite(v) or v < 0 or (name == "k" and v == 0):
            raise ValueError(f"{name} must be {'positive' if name == 'k' else 'non-negative'} and finite, got {v!r}")
    if linear and coulomb == 0:
        # closed form of the damped linear oscillator
        wd2 = k - c * c / 4
        if wd2 <= 0:
            raise ValueError("k must exceed c^2/4 (an oscillating leg)")
        wd = np.sqrt(wd2)
        tt = t - t[0]
        return np.exp(-c * tt / 2) * (theta0 * np.cos(wd * tt) + (omega0 + c * theta0 / 2) / wd * np.sin(wd * tt))
    restoring = (lambda th: k * th) if linear else (lambda th: k * np.sin(th))
    eps = 1e-3   # rad/s: below this the leg counts as stopped

    def rhs(_, x):
        th, om = x
        drive = -restoring(th) - c * om
        if abs(om) < eps and abs(drive) <= coulomb:
            return [0.0, -om / 1e-3]   # stuck: stiction holds it
        return [om, drive - coulomb * np.sign(om if abs(om) >= eps else drive)]

    sol = integrate.solve_ivp(rhs, (t[0], t[-1]), [theta0, omega0], t_eval=t, max_step=max_step, rtol=1e-8, atol=1e-10)
    if not sol.success:
        raise RuntimeError(f"the swing simulation failed: {sol.message}")
    return sol.y[0]


@dataclass(frozen=True)
class SwingFit:
    """Fitted swing parameters with standard errors (95 % interval = value +- 1.96 se).

    Parameters
    ----------
    names : tuple of str
        The fitted parameters' names.
    values, se : numpy.ndarray
        Their values and standard errors.
    rms_residual : float
        Root-mean-square residual (rad).
    """

    names: tuple
    values: np.ndarray
    se: np.ndarray
    rms_residual: float

    def __getitem__(self, name):
        return float(self.values[self.names.index(name)])

    def error(self, name):
        return float(self.se[self.names.index(name)])


def _swings(t, params, linear):
    """Free swings for several parameter rows ``(theta0, k, c, coulomb)`` in one integration, shape (rows, len(t)).

    The rows share the integrator's steps, so their differences (a finite-difference Jacobian) carry no step-size
    noise; the model is :func:`swing`'s, written over arrays, integrated as :func:`fit_swing` integrates it (no step
    limit).  :func:`swing` keeps its own scalar right-hand side: through this one a single swing takes twice as long
    (0.75 s against 0.37 s for 10 s of swing), and the two give the same numbers bit for bit.
    """
    p = np.asarray(params, dtype=float)
    th0, k, c, mu = p.T
    m = p.shape[0]
    restoring = (lambda th: k * th) if linear else (lambda th: k * np.sin(th))
    eps = 1e-3

    def rhs(_, x):
        th, om = x[:m], x[m:]
        drive = -restoring(th) - c * om
        slow = np.abs(om) < eps
        stuck = slow & (np.abs(drive) <= mu)
        moving = drive - mu * np.sign(np.where(slow, drive, om))
        return np.concatenate([np.where(stuck, 0.0, om), np.where(stuck, -om / 1e-3, moving)])

    sol = integrate.solve_ivp(rhs, (t[0], t[-1]), np.concatenate([th0, np.zeros(m)]), t_eval=t,
                              rtol=1e-8, atol=1e-10)
    if not sol.success:
        raise RuntimeError(f"the swing simulation failed: {sol.message}")
    return sol.y[:m]


def fit_swing(t, angle, *, linear=True, with_coulomb=False, start=(14.0, 0.5, 0.05)) -> SwingFit:
    """Fit (theta0, k, c[, coulomb]) and an angle offset to a released swing by least squares.

    The thesis's fit is ``linear=True, with_coulomb=False``: the envelope of a
    linear damped oscillator matched over the first seconds.

    Parameters
    ----------
    t : array_like
        Sample times (s), starting at the release.
    angle : array_like
        The hip angle per sample (rad).
    linear : bool
        Fit the linear model (the thesis's).
    with_coulomb : bool
        Also fit Coulomb friction.
    start : tuple of float
        Starting (k, c, coulomb).

    Returns
    -------
    SwingFit
        The fit.

    Raises
    ------
    ValueError
        Mismatched lengths, NaN in the recording, or a fit that does not converge.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(angle, dtype=float)
    if t.shape != y.shape:
        raise ValueError(f"t and angle must have the same length, got {t.size} and {y.size}")
    if not np.all(np.isfinite(y)):
        raise ValueError("angle holds NaN or inf: clean the recording before fitting")
    names = ("theta0", "k", "c", "offset") + (("coulomb",) if with_coulomb else ())
    x0 = [y[0] - y.mean(), start[0], start[1], y.mean()] + ([start[2]] if with_coulomb else [])

    def model(x):
        return swing(t, x[0], x[1], x[2], x[4] if with_coulomb else 0.0, linear=linear, max_step=np.inf) + x[3]

    lo = [-np.pi, 0.1, 0.0, -np.inf] + ([0.0] if with_coulomb else [])
    hi = [np.pi, 1e3, 50.0, np.inf] + ([10.0] if with_coulomb else [])
    jac = "2-point"
    if with_coulomb:
        # forward differences with a relative step of 1e-6, all five columns from one integration (see _swings)
        def jac(x):
            h = 1e-6 * np.where(x >= 0, 1.0, -1.0) * np.maximum(1.0, np.abs(x))
            rows = np.array([x] + [x + h[i] * np.eye(len(x))[i] for i in range(len(x))])
            rows = np.where(rows > np.array(hi), x - (rows - x), rows)   # step backwards at an upper bound
            runs = _swings(t, rows[:, [0, 1, 2, 4]], linear) + rows[:, [3]]
            return ((runs[1:] - runs[0]) / (rows[1:] - x).sum(axis=1)[:, None]).T
    sol = optimize.least_squares(lambda x: model(x) - y, x0, bounds=(lo, hi), x_scale="jac", jac=jac)
    if not sol.success:
        raise ValueError(f"the swing fit did not converge: {sol.message}")
    s2 = sol.fun @ sol.fun / (y.size - len(x0))
    se = np.sqrt(np.diag(s2 * ident.inverse_gram(sol.jac)))     # from the Jacobian's SVD, not J^T J
    return SwingFit(names, sol.x, se, float(np.sqrt(s2)))
