"""Chapter 3 arithmetic: the ball-screw drive, the lever, and the sizing rules of §4.2.6, §4.7 and §6.7.

Each function is one formula of the thesis, with its units in the argument
names; all of them refuse non-finite and non-positive inputs with a message
naming the argument.
"""

from __future__ import annotations

import math

import numpy as np


def _positive(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v) or v <= 0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return v


def rpm_to_rad_s(speed_rpm):
    """Convert a speed in rpm to rad/s.

    Examples
    --------
    >>> round(float(rpm_to_rad_s(16)), 4)
    1.6755
    """
    return np.asarray(speed_rpm, dtype=float) * 2 * np.pi / 60


def mechanical_ratio(motor_speed_rpm, hip_speed_rpm):
    """Reduction between motor and hip needed for a hip speed (§3.13).

    Examples
    --------
    >>> mechanical_ratio(4450, 16)
    278.125
    """
    return _positive("motor_speed_rpm", motor_speed_rpm) / _positive("hip_speed_rpm", hip_speed_rpm)


def screw_speed_limit(speed_product_rpm_mm, diameter_mm):
    """Maximum screw speed from the N x Dn rating (§3.13 a).

    Examples
    --------
    >>> screw_speed_limit(60000, 10)
    6000.0
    """
    return _positive("speed_product_rpm_mm", speed_product_rpm_mm) / _positive("diameter_mm", diameter_mm)


def screw_theoretical_efficiency(K, diameter_mm, lead_mm):
    """Theoretical direct efficiency rho = 1 / (1 + K Dn / S) of a ball screw (§3.13 b).

    Examples
    --------
    >>> round(screw_theoretical_efficiency(0.02, 10, 2), 4)
    0.9091
    """
    return 1.0 / (1.0 + _positive("K", K) * _positive("diameter_mm", diameter_mm) / _positive("lead_mm", lead_mm))


def screw_axial_force(torque_Nm, lead_mm, efficiency):
    """Axial force on the nut from the screw torque, eq 3.1: F = Tm 2000 pi rho_P / S.

    Parameters
    ----------
    torque_Nm : float
        Torque on the screw.
    lead_mm : float
        Lead (thread) S of the screw.
    efficiency : float
        Practical direct efficiency rho_P as a fraction (0 < rho_P <= 1).

    Examples
    --------
    >>> round(screw_axial_force(0.23, 2, 0.795), 2)
    574.44
    >>> screw_axial_force(0.23, 2, 79.5)
    Traceback (most recent call last):
    ...
    ValueError: efficiency must be a fraction in (0, 1], got 79.5
    """
    eff = _positive("efficiency", efficiency)
    if eff > 1:
        raise ValueError(f"efficiency must be a fraction in (0, 1], got {efficiency!r}")
    return _positive("torque_Nm", torque_Nm) * 2000 * math.pi * eff / _positive("lead_mm", lead_mm)


def buckling_load(constant, root_diameter_mm, length_mm, support_factor=1.0):
    """Maximum compression load of a screw, eq 3.2: F = 34000 b do^4 / L^2 (N, with mm).

    Examples
    --------
    >>> round(buckling_load(34000, 8.3, 150, 1))
    7171
    """
    return (_positive("constant", constant) * _positive("support_factor", support_factor)
            * _positive("root_diameter_mm", root_diameter_mm) ** 4 / _positive("length_mm", length_mm) ** 2)


def hip_torque(force_N, lever_radius_mm):
    """Torque at the hip from the nut force on a lever of radius R (§3.13 d), in N m.

    Examples
    --------
    >>> round(float(hip_torque(574.5, 70)), 2)
    40.22
    """
    r = np.asarray(lever_radius_mm, dtype=float)
    if not np.all(np.isfinite(r)) or np.any(r <= 0):
        raise ValueError(f"lever_radius_mm must be positive and finite, got {lever_radius_mm!r}")
    return _positive("force_N", force_N) * r / 1000.0


def nut_stroke(lever_radius_mm, angle_deg):
    """Nut travel for a hip rotation: the arc R theta of the lever tip, in mm (§3.13 e).

    Returns the arc; the chord 2 R sin(theta/2) is what a straight nut path
    would give exactly, and differs by under 1 mm here.

    Examples
    --------
    >>> round(nut_stroke(70, 35), 2)
    42.76
    """
    return _positive("lever_radius_mm", lever_radius_mm) * math.radians(_positive("angle_deg", angle_deg))


def stroke_time(stroke_mm, lead_mm, motor_speed_rpm):
    """Time for the nut to travel a stroke with the motor at a speed, in s (§3.13 e).

    Examples
    --------
    >>> round(stroke_time(43, 2, 4450), 4)
    0.2899
    """
    revolutions = _positive("stroke_mm", stroke_mm) / _positive("lead_mm", lead_mm)
    return revolutions * 60.0 / _positive("motor_speed_rpm", motor_speed_rpm)


def supply_voltage(nominal_V, no_load_speed_rpm, operating_speed_rpm, gradient_rpm_per_mNm,
                   operating_torque_mNm, driver_drop_V):
    """Driver supply voltage by the Maxon rule of §4.2.6: Vs = Un/n0 (nB + dn/dM MB) + drop.

    Examples
    --------
    >>> round(supply_voltage(18, 4500, 4500, 8.2, 230, 4), 3)
    29.544
    """
    return (_positive("nominal_V", nominal_V) / _positive("no_load_speed_rpm", no_load_speed_rpm)
            * (_positive("operating_speed_rpm", operating_speed_rpm)
               + _positive("gradient_rpm_per_mNm", gradient_rpm_per_mNm)
               * _positive("operating_torque_mNm", operating_torque_mNm))
            + _positive("driver_drop_V", driver_drop_V))


def rc_cutoff_Hz(R_ohm, C_F):
    """Cut-off frequency 1/(2 pi R C) of a first-order RC low-pass filter (§4.7).

    Examples
    --------
    >>> round(rc_cutoff_Hz(56e3, 0.1e-6), 2)
    28.42
    """
    return 1.0 / (2 * math.pi * _positive("R_ohm", R_ohm) * _positive("C_F", C_F))


def pot_gain(supply_V, travel_deg):
    """Gain of a potentiometer across its supply, in V/rad (§6.7).

    Examples
    --------
    >>> round(pot_gain(22, 340), 4)
    3.7074
    """
    return _positive("supply_V", supply_V) / math.radians(_positive("travel_deg", travel_deg))


def gait_frequency_Hz(step_rad, hip_speed_rad_s):
    """Frequency of a gait cycle of one step forward and one back at a hip speed (§6.7).

    Returns
    -------
    (step_time_s, cycle_time_s, frequency_Hz)

    Examples
    --------
    >>> [round(v, 3) for v in gait_frequency_Hz(0.71, 1.8)]
    [0.394, 0.789, 1.268]
    """
    t = _positive("step_rad", step_rad) / _positive("hip_speed_rad_s", hip_speed_rad_s)
    return t, 2 * t, 1.0 / (2 * t)


def fit_force_from_torques(lever_radius_mm, hip_torque_Nm):
    """Least-squares force F of T = F R / 1000 through the origin, from a torque table (N).

    Examples
    --------
    >>> round(fit_force_from_torques([50, 60, 70, 80, 100], [31.2, 37.4, 43.7, 49.9, 62.4]), 1)
    623.9
    """
    r = np.asarray(lever_radius_mm, dtype=float) / 1000.0
    t = np.asarray(hip_torque_Nm, dtype=float)
    if r.shape != t.shape or r.ndim != 1 or r.size == 0:
        raise ValueError(f"lever_radius_mm and hip_torque_Nm must be 1-D of the same length, got {r.shape} and {t.shape}")
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(t))):
        raise ValueError("lever_radius_mm and hip_torque_Nm must be finite")
    (force,), *_ = np.linalg.lstsq(r[:, None], t, rcond=None)
    return float(force)
