"""Chapter 4 motor arithmetic: calibration lines, viscous friction, and the open-loop motor model.

The motor is the thesis's DC-motor model (eq 4.1-4.4): states current I and
speed W, input the terminal voltage Vt,

    dI/dt = -R/L I - Ea/L W + Vt/L
    dW/dt =  K/J I - Bf/J W

with L = Lm + Lc (the motor's inductance plus the driver's choke).
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from . import checks, ident


def _vectors(**arrays):
    out = []
    n = None
    for name, a in arrays.items():
        v = np.asarray(a, dtype=float)
        if v.ndim != 1 or v.size == 0:
            raise ValueError(f"{name} must be a non-empty 1-D array, got shape {v.shape}")
        if not np.all(np.isfinite(v)):
            raise ValueError(f"{name} holds NaN or inf")
        if n is not None and v.size != n:
            names = list(arrays)
            raise ValueError(f"{names[0]} and {name} must have the same length, got {n} and {v.size}")
        n = v.size
        out.append(v)
    return out


@dataclass(frozen=True)
class LineFit:
    """A least-squares straight line y = slope x + intercept, with standard errors.

    Parameters
    ----------
    slope, intercept : float
        The line's coefficients.
    slope_se, intercept_se : float
        Their standard errors.
    rms_residual : float
        Root-mean-square residual.
    """

    slope: float
    intercept: float
    slope_se: float
    intercept_se: float
    rms_residual: float


def fit_line(x, y, *, through_origin: bool = False) -> LineFit:
    """Least-squares line through (x, y), optionally through the origin.

    Parameters
    ----------
    x, y : array_like
        1-D, the same length, finite.
    through_origin : bool
        Fit y = slope x (eq 4.6's K I = Bf W is such a line).

    Returns
    -------
    LineFit
        The line with the standard errors of its coefficients.

    Examples
    --------
    >>> f = fit_line([1, 2, 3, 4], [2.0, 4.0, 6.0, 8.0])
    >>> round(f.slope, 6), round(f.intercept, 6)
    (2.0, 0.0)
    >>> round(fit_line([1, 2], [2.0, 4.1], through_origin=True).slope, 4)
    2.04
    >>> fit_line([1, 2, 3], [1, 2])
    Traceback (most recent call last):
    ...
    ValueError: x and y must have the same length, got 3 and 2
    """
    x, y = _vectors(x=x, y=y)
    X = x[:, None] if through_origin else np.column_stack([x, np.ones_like(x)])
    dof = x.size - X.shape[1]
    if dof < 1 or np.linalg.matrix_rank(X) < X.shape[1]:
        raise ValueError(f"x must hold at least {X.shape[1] + 1} points and not be constant to fit a line")
    theta, *_ = np.linalg.lstsq(X, y, rcond=None)
    resid = y - X @ theta
    s2 = resid @ resid / dof
    se = np.sqrt(np.diag(s2 * ident.inverse_gram(X)))
    if through_origin:
        return LineFit(float(theta[0]), 0.0, float(se[0]), 0.0, float(np.sqrt(resid @ resid / x.size)))
    return LineFit(float(theta[0]), float(theta[1]), float(se[0]), float(se[1]), float(np.sqrt(resid @ resid / x.size)))


def tacho_speed(tacho_V, Kt_V_per_rad_s):
    """Speed in rad/s from a tacho voltage, W = V / Kt (Tables 4.1-4.2, 4.7-4.9).

    Parameters
    ----------
    tacho_V : float or array_like
        Tacho voltage (V).
    Kt_V_per_rad_s : float
        Tacho constant (V per rad/s).

    Returns
    -------
    numpy.ndarray
        Speed (rad/s).

    Examples
    --------
    >>> round(float(tacho_speed(29.5, 41.1e-3)), 2)
    717.76
    """
    return np.asarray(tacho_V, dtype=float) / checks.positive("Kt_V_per_rad_s", Kt_V_per_rad_s)


def viscous_friction(current_A, speed_rad_s, torque_constant_Nm_A) -> LineFit:
    """Viscous friction Bf from steady-state currents and speeds, K I = Bf W by least squares (eq 4.5-4.6).

    Parameters
    ----------
    current_A : array_like
        Steady-state currents (A).
    speed_rad_s : array_like
        The matching speeds (rad/s).
    torque_constant_Nm_A : float
        Torque constant K (N m/A).

    Returns
    -------
    LineFit
        The fit through the origin; its slope is Bf (N m s/rad).

    Examples
    --------
    >>> f = viscous_friction([0.1, 0.2], [100.0, 200.0], 0.05)
    >>> f.slope
    5e-05
    """
    K = checks.positive("torque_constant_Nm_A", torque_constant_Nm_A)
    current, W = _vectors(current_A=current_A, speed_rad_s=speed_rad_s)
    return fit_line(W, K * current, through_origin=True)


def reflected_inertia(motor_inertia, load_inertia, ratio, efficiency):
    """Inertia seen by the motor through a gearbox, Jeq = Jm + JL / (eta N^2) (§4.9).

    Parameters
    ----------
    motor_inertia : float
        Jm (kg m^2).
    load_inertia : float
        JL (kg m^2).
    ratio : float
        Gear ratio N.
    efficiency : float
        Gearbox efficiency eta.

    Returns
    -------
    float
        Jeq (kg m^2).

    Examples
    --------
    >>> round(reflected_inertia(85e-7, 2.118e-7, 50, 0.5) * 1e7, 5)
    85.00169
    """
    return (checks.positive("motor_inertia", motor_inertia)
            + checks.positive("load_inertia", load_inertia)
            / (checks.positive("efficiency", efficiency) * checks.positive("ratio", ratio) ** 2))


def motor_state_space(R, L, Ea, K, J, Bf):
    """The open-loop motor model of eq 4.4 (states I, W; input Vt) as (A, B, C, D) arrays.

    C selects the speed W.

    Parameters
    ----------
    R, L : float
        Armature resistance (ohm) and inductance (H).
    Ea : float
        Back-emf constant (V s/rad).
    K : float
        Torque constant (N m/A).
    J : float
        Inertia (kg m^2).
    Bf : float
        Viscous friction (N m s/rad).

    Returns
    -------
    tuple of numpy.ndarray
        (A, B, C, D).

    Examples
    --------
    >>> A, B, C, D = motor_state_space(1.26, 0.5e-3, 38.2e-3, 38.2e-3, 85e-7, 2.045e-5)
    >>> A.round(3).tolist(), B.ravel().tolist()
    ([[-2520.0, -76.4], [4494.118, -2.406]], [2000.0, 0.0])
    """
    R, L, Ea, K, J = (checks.positive(n, v) for n, v in (("R", R), ("L", L), ("Ea", Ea), ("K", K), ("J", J)))
    Bf = float(Bf)
    if not np.isfinite(Bf) or Bf < 0:
        raise ValueError(f"Bf must be a non-negative finite number, got {Bf!r}")
    A = np.array([[-R / L, -Ea / L], [K / J, -Bf / J]])
    B = np.array([[1.0 / L], [0.0]])
    C = np.array([[0.0, 1.0]])
    D = np.zeros((1, 1))
    return A, B, C, D


def motor_ss(R, L, Ea, K, J, Bf) -> control.StateSpace:
    """:func:`motor_state_space` as a python-control StateSpace (input Vt, output W).

    Parameters
    ----------
    R, L : float
        Armature resistance (ohm) and inductance (H).
    Ea : float
        Back-emf constant (V s/rad).
    K : float
        Torque constant (N m/A).
    J : float
        Inertia (kg m^2).
    Bf : float
        Viscous friction (N m s/rad).

    Returns
    -------
    control.StateSpace
        The model.

    Examples
    --------
    >>> sys = motor_ss(1.26, 0.5e-3, 38.2e-3, 38.2e-3, 85e-7, 2.045e-5)
    >>> round(float(sys.dcgain()), 2)
    25.72
    """
    return control.ss(*motor_state_space(R, L, Ea, K, J, Bf))


def table_4_3_si() -> dict:
    """Table 4.3 (the motor's data sheet) in SI units, keyed by the table's symbols.

    Returns
    -------
    dict
        ``R`` (ohm), ``Lm`` (H), ``K`` (N m/A), ``J`` (kg m^2), ``Ea`` (V s/rad),
        ``tau_m`` (s), ``no_load_speed_rpm``, ``Vn`` (V), ``Kb_rpm_per_V``.

    Examples
    --------
    >>> m = table_4_3_si()
    >>> m["R"], m["Lm"], round(m["K"], 6)
    (1.26, 0.0003, 0.0382)
    """
    from . import data
    t = {k: float(v) for k, v in data.thesis_table("table_4_3").set_index("name")["value"].items()}
    return {"Vn": t["nominal_voltage"], "no_load_speed_rpm": t["no_load_speed"], "Kb_rpm_per_V": t["speed_constant"],
            "R": t["terminal_resistance"], "Lm": t["terminal_inductance"] / 1000, "K": t["torque_constant"] * 1e-3,
            "tau_m": t["mechanical_time_constant"] / 1000, "J": t["rotor_inertia"], "Ea": t["back_emf_constant"]}
