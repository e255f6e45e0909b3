"""Chapter 4b: the motor behind the closed-box PI speed driver, its gains, and its discretisation.

The driver compares the set point Vref with the encoder's speed signal H3 W
and applies Vt = Kp e + Ki Z, Z the integral of e (eq 4.8-4.13).  States are
(I, W, Z) and, with the tacho's RC filter (eq 4.22), y, the filtered speed;
the tacho reads Kt y.  A second input adds a disturbance (the 50 Hz hum) to
the tacho signal before the filter.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np
from scipy import optimize, signal

from . import checks, ident


@dataclass(frozen=True)
class MotorParameters:
    """The physical constants of the motor + load as the driver model needs them (SI).

    Parameters
    ----------
    R, L : float
        Resistance (ohm) and inductance with the choke (H).
    Ea : float
        Back-emf constant (V s/rad).
    K : float
        Torque constant (N m/A).
    J : float
        Inertia seen by the motor (kg m^2).
    B : float
        Viscous friction (N m s/rad).
    H3 : float
        Tacho feedback gain of the driver.
    Kt : float
        Tacho constant (V per rad/s).
    tau_filter : float
        Time constant of the RC filter (s).
    """

    R: float
    L: float
    Ea: float
    K: float
    J: float
    B: float
    H3: float
    Kt: float
    tau_filter: float

    @classmethod
    def thesis(cls, gearbox: bool = False) -> "MotorParameters":
        """Table 4.3 + the choke, the thesis's friction fits (Tables 4.4/4.5), the printed H3, K_t and R1 C.

        Examples
        --------
        >>> p = MotorParameters.thesis()
        >>> round(p.L * 1e3, 3), round(p.tau_filter * 1e3, 2)
        (0.5, 5.6)
        """
        from . import data, motor
        m = motor.table_4_3_si()
        c3, c4 = data.inputs("chapter3_inputs"), data.inputs("chapter4_inputs")
        t = data.thesis_table("table_4_5" if gearbox else "table_4_4")
        B = motor.viscous_friction(t.current_A, t.speed_rad_s, m["K"]).slope
        J = m["J"]
        if gearbox:
            J = motor.reflected_inertia(m["J"], c4["load_inertia_kg_m2"], c4["gearbox_ratio"], c4["gearbox_efficiency"])
        return cls(R=m["R"], L=m["Lm"] + float(c4["choke_mH"]) / 1000, Ea=m["Ea"], K=m["K"], J=J, B=B,
                   H3=float(data.printed("4.6-H3")), Kt=float(c4["tacho_constant_V_per_rad_s"]),
                   tau_filter=float(c3["filter_R1_ohm"]) * float(c3["filter_C_F"]))


def closed_loop_matrices(Kp, Ki, p: MotorParameters, *, with_filter: bool = True):
    """A, B of the motor + PI driver (eq 4.13, 4.22), states (I, W, Z[, y]), inputs (Vref, hum).

    Parameters
    ----------
    Kp : float
        Proportional gain of the PI driver.
    Ki : float
        Integral gain of the PI driver (1/s).
    p : MotorParameters
        The motor and load constants.
    with_filter : bool
        Include the RC filter state y.

    Returns
    -------
    tuple of numpy.ndarray
        (A, B).

    Examples
    --------
    >>> p = MotorParameters.thesis(gearbox=True)
    >>> A, B = closed_loop_matrices(12, 20000, p, with_filter=False)
    >>> A[0].round(1).tolist(), B[:, 0].tolist()
    ([-2520.0, -405.2, 40000000.0], [24000.0, 0.0, 1.0])
    """
    Kp, Ki = checks.positive("Kp", Kp), checks.positive("Ki", Ki)
    a = 1.0 / p.L
    A = np.array([[-p.R * a, -p.Ea * a - a * Kp * p.H3, a * Ki],
                  [p.K / p.J, -p.B / p.J, 0.0],
                  [0.0, -p.H3, 0.0]])
    B = np.array([[a * Kp, 0.0], [0.0, 0.0], [1.0, 0.0]])
    if not with_filter:
        return A, B[:, :1]
    tf = 1.0 / p.tau_filter
    A = np.block([[A, np.zeros((3, 1))], [np.array([[0.0, tf, 0.0, -tf]])]])
    # the hum adds to the tacho voltage Kt W before the filter: in speed units hum / Kt
    B = np.vstack([B, [[0.0, tf / p.Kt]]])
    return A, B


def closed_loop(Kp, Ki, p: MotorParameters, *, with_filter: bool = True) -> control.StateSpace:
    """The motor + driver (+ filter) as a StateSpace.

    Outputs: current I [A], the control signal Vt [V], speed W [rad/s] and,
    with the filter, the filtered tacho voltage Kt y [V].

    Parameters
    ----------
    Kp : float
        Proportional gain of the PI driver.
    Ki : float
        Integral gain of the PI driver (1/s).
    p : MotorParameters
        The motor and load constants.
    with_filter : bool
        Include the RC filter on the tacho.

    Returns
    -------
    control.StateSpace
        Inputs (Vref, hum); outputs as :func:`simulate`'s.

    Examples
    --------
    >>> sys = closed_loop(12, 20000, MotorParameters.thesis())
    >>> sys.noutputs, sys.ninputs
    (4, 2)
    >>> round(float(sys.dcgain()[2, 0]), 2)   # W / Vref = 1 / H3
    72.99
    """
    A, B = closed_loop_matrices(Kp, Ki, p, with_filter=with_filter)
    n = A.shape[0]
    C = np.zeros((4 if with_filter else 3, n))
    D = np.zeros((C.shape[0], B.shape[1]))
    C[0, 0] = 1.0
    C[1, 1], C[1, 2], D[1, 0] = -Kp * p.H3, Ki, Kp   # Vt = Kp (Vref - H3 W) + Ki Z
    C[2, 1] = 1.0
    if with_filter:
        C[3, 3] = p.Kt
    return control.ss(A, B, C, D)


def simulate(Kp, Ki, p: MotorParameters, t, vref, hum=None, *, method="modal"):
    """Simulate the filtered closed loop on a time grid; returns the outputs (4 x len(t)).

    The inputs are held between samples (exact for set points that switch on the grid).  ``method="modal"``
    (the default) runs the recursion through :func:`ss_response`, vectorised; ``"loop"`` steps through it one
    sample at a time with python-control's ``forced_response``.  The two agree to about 1e-12 of the signal; the
    gain fit uses the loop, because its iterations amplify such differences into the ninth digit of the fitted
    gains that the ledger records.

    Parameters
    ----------
    Kp : float
        Proportional gain of the PI driver.
    Ki : float
        Integral gain of the PI driver (1/s).
    p : MotorParameters
        The motor and load constants.
    t : array_like
        Sample times (s), evenly spaced.
    vref : array_like
        The set-point voltage per sample (V).
    hum : array_like, optional
        Mains hum added to the tacho (V).
    method : {'modal', 'loop'}
        Mode by mode through ``lfilter`` (fast) or python-control's per-sample loop.

    Returns
    -------
    numpy.ndarray
        The outputs (4 x len(t)): current, speed, driver state and filtered tacho.
    """
    t = np.asarray(t, dtype=float)
    vref = np.asarray(vref, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError("t must be a 1-D time grid of at least 2 samples")
    if vref.shape != t.shape:
        raise ValueError(f"vref and t must have the same length, got {vref.size} and {t.size}")
    dt = np.diff(t)
    if np.any(dt <= 0) or not np.allclose(dt, dt[0], rtol=1e-6):
        raise ValueError("t must be uniformly spaced and increasing (a positive sampling time)")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(vref))):
        raise ValueError("t and vref must not hold NaN or inf")
    hum = np.zeros_like(t) if hum is None else np.asarray(hum, dtype=float)
    sysd = control.c2d(closed_loop(Kp, Ki, p), dt[0], "zoh")
    if method == "loop":
        return np.asarray(control.forced_response(sysd, T=np.arange(t.size) * dt[0], U=np.vstack([vref, hum])).outputs)
    if method != "modal":
        raise ValueError(f"method must be 'modal' or 'loop', got {method!r}")
    return ss_response(sysd.A, sysd.B, sysd.C, sysd.D, np.vstack([vref, hum]))


def ss_response(A, B, C, D, U):
    """Response from rest of x[k+1] = A x[k] + B u[k], y = C x + D u to the inputs ``U`` (n_inputs x n_samples).

    The recursion runs mode by mode through ``scipy.signal.lfilter`` (A = V diag(lambda) V^-1): one vectorised
    first-order filter per eigenvalue instead of a Python loop over the samples.  If A is (nearly) defective the
    eigenvectors are ill-conditioned, and the response is computed from the transfer functions instead.

    Parameters
    ----------
    A, B, C, D : array_like
        The discrete state-space matrices.
    U : array_like
        The inputs, one row per input.

    Returns
    -------
    numpy.ndarray
        The outputs, one row per output.

    Examples
    --------
    >>> y = ss_response([[0.5]], [[1.0]], [[1.0]], [[0.0]], [[1.0, 1.0, 1.0, 1.0]])
    >>> y.round(3).tolist()
    [[0.0, 1.0, 1.5, 1.75]]
    """
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (A, B, C, D))
    U = np.atleast_2d(np.asarray(U, dtype=float))
    if U.shape[0] != B.shape[1]:
        raise ValueError(f"U must have one row per input ({B.shape[1]}), got {U.shape[0]}")
    lam, V = np.linalg.eig(A)
    if np.linalg.cond(V) < 1e8:
        f = np.linalg.solve(V, B @ U)
        z = np.zeros_like(f)
        for m in range(lam.size):
            z[m, 1:] = signal.lfilter([1.0], [1.0, -lam[m]], f[m, :-1])
        return np.real(C @ V @ z) + D @ U
    y = np.zeros((C.shape[0], U.shape[1]))
    for i in range(B.shape[1]):
        num, den = signal.ss2tf(A, B, C, D, input=i)
        for j in range(C.shape[0]):
            y[j] += signal.lfilter(num[j], den, U[i])
    return y


@dataclass(frozen=True)
class GainFit:
    """Kp and Ki fitted by nonlinear least squares, with standard errors and 95 % intervals.

    Parameters
    ----------
    Kp, Ki : float
        The fitted gains.
    Kp_se, Ki_se : float
        Their standard errors.
    rms_residual_V : float
        Root-mean-square misfit (V).
    nfev : int
        Model evaluations the fit took.
    """

    Kp: float
    Ki: float
    Kp_se: float
    Ki_se: float
    rms_residual_V: float
    nfev: int

    def interval(self, name: str, z: float = 1.959963984540054):
        value, se = getattr(self, name), getattr(self, f"{name}_se")
        return value - z * se, value + z * se


def fit_gains(t, vref, tacho_V, p: MotorParameters, *, start=(10.0, 15000.0)) -> GainFit:
    """Fit (Kp, Ki) to a filtered tacho recording by nonlinear least squares (scipy).

    The gains are scaled (Kp/10, Ki/10^4) for the optimiser; standard errors come
    from the Jacobian at the optimum, s^2 (J^T J)^-1.

    Parameters
    ----------
    t : array_like
        Sample times (s), evenly spaced.
    vref : array_like
        The set-point voltage per sample (V).
    tacho_V : array_like
        The filtered tacho recording per sample (V).
    p : MotorParameters
        The motor and load constants.
    start : tuple of float
        Starting (Kp, Ki).

    Returns
    -------
    GainFit
        The fit.

    Raises
    ------
    ValueError
        Mismatched lengths, NaN in the recording, or a fit that does not converge.
    """
    y = np.asarray(tacho_V, dtype=float)
    if y.shape != np.shape(vref):
        raise ValueError(f"tacho_V and vref must have the same length, got {y.size} and {np.size(vref)}")
    if not np.all(np.isfinite(y)):
        raise ValueError("tacho_V holds NaN or inf: clean the recording before fitting")
    scale = np.array([10.0, 1e4])

    def resid(theta):
        return simulate(*(theta * scale), p, t, vref, method="loop")[3] - y   # the loop: see simulate

    sol = optimize.least_squares(resid, np.asarray(start, dtype=float) / scale, bounds=([0.1, 0.1], [100, 100]),
                                 x_scale="jac")
    if not sol.success:
        raise ValueError(f"the gain fit did not converge: {sol.message}")
    dof = y.size - 2
    s2 = sol.fun @ sol.fun / dof
    cov = s2 * ident.inverse_gram(sol.jac)          # from the Jacobian's SVD, not by inverting J^T J
    se = np.sqrt(np.diag(cov)) * scale
    Kp, Ki = sol.x * scale
    return GainFit(float(Kp), float(Ki), float(se[0]), float(se[1]), float(np.sqrt(s2)), int(sol.nfev))


def cost(Kp, Ki, p, t, vref, tacho_V) -> float:
    """Root-mean-square misfit (V) of the simulated filtered tacho against a recording.

    Parameters
    ----------
    Kp : float
        Proportional gain of the PI driver.
    Ki : float
        Integral gain of the PI driver (1/s).
    p : MotorParameters
        The motor and load constants.
    t : array_like
        Sample times (s), evenly spaced.
    vref : array_like
        The set-point voltage per sample (V).
    tacho_V : array_like
        The filtered tacho recording per sample (V).

    Returns
    -------
    float
        The rms misfit (V).
    """
    return float(np.sqrt(np.mean((simulate(Kp, Ki, p, t, vref)[3] - np.asarray(tacho_V)) ** 2)))


def discretise(A, B, Ts):
    """Exact zero-order-hold discretisation (scipy) of x' = A x + B u: returns (Ad, Bd).

    Parameters
    ----------
    A : array_like
        The continuous state matrix.
    B : array_like
        The continuous input matrix.
    Ts : float
        Sampling time (s).

    Returns
    -------
    tuple of numpy.ndarray
        (Ad, Bd).

    Examples
    --------
    >>> Ad, Bd = discretise([[-1.0]], [[1.0]], 0.5)
    >>> round(float(Ad[0, 0]), 4), round(float(Bd[0, 0]), 4)
    (0.6065, 0.3935)
    """
    from scipy.signal import cont2discrete
    Ts = checks.positive("Ts", Ts)
    A, B = np.atleast_2d(np.asarray(A, dtype=float)), np.atleast_2d(np.asarray(B, dtype=float))
    n = A.shape[0]
    Ad, Bd, *_ = cont2discrete((A, B, np.zeros((1, n)), np.zeros((1, B.shape[1]))), Ts, method="zoh")
    return Ad, Bd


def series_discretise(A, B, Ts, terms: int = 4):
    """The truncated series of eq 4.36: Ad = I + AT + A^2T^2/2 + ..., Bd = (IT + AT^2/2 + ...) B.

    Parameters
    ----------
    A : array_like
        The continuous state matrix.
    B : array_like
        The continuous input matrix.
    Ts : float
        Sampling time (s).
    terms : int
        Terms of the series kept.

    Returns
    -------
    tuple of numpy.ndarray
        (Ad, Bd).
    """
    A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    Ts = checks.positive("Ts", Ts)
    n = A.shape[0]
    Ad, S, term = np.eye(n), np.eye(n) * Ts, np.eye(n)
    for k in range(1, terms):
        term = term @ A * Ts / k
        Ad = Ad + term
        S = S + term * Ts / (k + 1)
    return Ad, S @ B
