"""Chapter 3 arithmetic: the ball-screw drive, the lever, and the sizing rules of §4.2.6, §4.7 and §6.7.

Each function is one formula of the thesis, with its units in the argument
names; all of them refuse non-finite and non-positive inputs with a message
naming the argument.
"""

from __future__ import annotations

import math

import numpy as np

from . import checks


def rpm_to_rad_s(speed_rpm):
    """Convert a speed in rpm to rad/s.

    Parameters
    ----------
    speed_rpm : float or array_like
        Speed (rpm).

    Returns
    -------
    numpy.ndarray
        Speed (rad/s).

    Examples
    --------
    >>> round(float(rpm_to_rad_s(16)), 4)
    1.6755
    """
    return np.asarray(speed_rpm, dtype=float) * 2 * np.pi / 60


def mechanical_ratio(motor_speed_rpm, hip_speed_rpm):
    """Reduction between motor and hip needed for a hip speed (§3.13).

    Parameters
    ----------
    motor_speed_rpm : float
        Motor speed (rpm).
    hip_speed_rpm : float
        Hip speed (rpm).

    Returns
    -------
    float
        The reduction ratio.

    Examples
    --------
    >>> mechanical_ratio(4450, 16)
    278.125
    """
    return checks.positive("motor_speed_rpm", motor_speed_rpm) / checks.positive("hip_speed_rpm", hip_speed_rpm)


def screw_speed_limit(speed_product_rpm_mm, diameter_mm):
    """Maximum screw speed from the N x Dn rating (§3.13 a).

    Parameters
    ----------
    speed_product_rpm_mm : float
        The rated N x Dn product (rpm mm).
    diameter_mm : float
        Nominal diameter Dn (mm).

    Returns
    -------
    float
        The maximum screw speed (rpm).

    Examples
    --------
    >>> screw_speed_limit(60000, 10)
    6000.0
    """
    return checks.positive("speed_product_rpm_mm", speed_product_rpm_mm) / checks.positive("diameter_mm", diameter_mm)


def screw_theoretical_efficiency(K, diameter_mm, lead_mm):
    """Theoretical direct efficiency rho = 1 / (1 + K Dn / S) of a ball screw (§3.13 b).

    Parameters
    ----------
    K : float
        The screw's friction constant.
    diameter_mm : float
        Nominal diameter Dn (mm).
    lead_mm : float
        Lead S (mm).

    Returns
    -------
    float
        The efficiency (between 0 and 1).

    Examples
    --------
    >>> round(screw_theoretical_efficiency(0.02, 10, 2), 4)
    0.9091
    """
    return 1.0 / (1.0 + checks.positive("K", K) * checks.positive("diameter_mm", diameter_mm) / checks.positive("lead_mm", lead_mm))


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

    Returns
    -------
    float
        The axial force (N).

    Examples
    --------
    >>> round(screw_axial_force(0.23, 2, 0.795), 2)
    574.44
    >>> screw_axial_force(0.23, 2, 79.5)
    Traceback (most recent call last):
    ...
    ValueError: efficiency must be a fraction in (0, 1], got 79.5
    """
    eff = checks.positive("efficiency", efficiency)
    if eff > 1:
        raise ValueError(f"efficiency must be a fraction in (0, 1], got {efficiency!r}")
    return checks.positive("torque_Nm", torque_Nm) * 2000 * math.pi * eff / checks.positive("lead_mm", lead_mm)


def buckling_load(constant, root_diameter_mm, length_mm, support_factor=1.0):
    """Maximum compression load of a screw, eq 3.2: F = 34000 b do^4 / L^2 (N, with mm).

    Parameters
    ----------
    constant : float
        The constant of eq 3.2 (34000).
    root_diameter_mm : float
        Root diameter of the screw do (mm).
    length_mm : float
        Unsupported length L (mm).
    support_factor : float
        End-support factor b.

    Returns
    -------
    float
        The buckling load (N).

    Examples
    --------
    >>> round(buckling_load(34000, 8.3, 150, 1))
    7171
    """
    return (checks.positive("constant", constant) * checks.positive("support_factor", support_factor)
            * checks.positive("root_diameter_mm", root_diameter_mm) ** 4 / checks.positive("length_mm", length_mm) ** 2)


def hip_torque(force_N, lever_radius_mm):
    """Torque at the hip from the nut force on a lever of radius R (§3.13 d), in N m.

    Parameters
    ----------
    force_N : float
        Nut force (N).
    lever_radius_mm : float
        Lever radius R (mm).

    Returns
    -------
    float
        Hip torque (N m).

    Examples
    --------
    >>> round(float(hip_torque(574.5, 70)), 2)
    40.22
    """
    r = np.asarray(lever_radius_mm, dtype=float)
    if not np.all(np.isfinite(r)) or np.any(r <= 0):
        raise ValueError(f"lever_radius_mm must be positive and finite, got {lever_radius_mm!r}")
    return checks.positive("force_N", force_N) * r / 1000.0


def nut_stroke(lever_radius_mm, angle_deg):
    """Nut travel for a hip rotation: the arc R theta of the lever tip, in mm (§3.13 e).

    Returns the arc; the chord 2 R sin(theta/2) is what a straight nut path
    would give exactly, and differs by under 1 mm here.

    Parameters
    ----------
    lever_radius_mm : float
        Lever radius R (mm).
    angle_deg : float
        Hip rotation (deg).

    Returns
    -------
    float
        The nut travel (mm).

    Examples
    --------
    >>> round(nut_stroke(70, 35), 2)
    42.76
    """
    return checks.positive("lever_radius_mm", lever_radius_mm) * math.radians(checks.positive("angle_deg", angle_deg))


def stroke_time(stroke_mm, lead_mm, motor_speed_rpm):
    """Time for the nut to travel a stroke with the motor at a speed, in s (§3.13 e).

    Parameters
    ----------
    stroke_mm : float
        Nut travel (mm).
    lead_mm : float
        Lead S (mm).
    motor_speed_rpm : float
        Motor speed (rpm).

    Returns
    -------
    float
        The time (s).

    Examples
    --------
    >>> round(stroke_time(43, 2, 4450), 4)
    0.2899
    """
    revolutions = checks.positive("stroke_mm", stroke_mm) / checks.positive("lead_mm", lead_mm)
    return revolutions * 60.0 / checks.positive("motor_speed_rpm", motor_speed_rpm)


def supply_voltage(nominal_V, no_load_speed_rpm, operating_speed_rpm, gradient_rpm_per_mNm,
                   operating_torque_mNm, driver_drop_V):
    """Driver supply voltage by the Maxon rule of §4.2.6: Vs = Un/n0 (nB + dn/dM MB) + drop.

    Parameters
    ----------
    nominal_V : float
        Nominal voltage Un (V).
    no_load_speed_rpm : float
        No-load speed n0 (rpm).
    operating_speed_rpm : float
        Operating speed nB (rpm).
    gradient_rpm_per_mNm : float
        Speed-torque gradient dn/dM (rpm/mN m).
    operating_torque_mNm : float
        Operating torque MB (mN m).
    driver_drop_V : float
        Voltage lost in the driver (V).

    Returns
    -------
    float
        The supply voltage (V).

    Examples
    --------
    >>> round(supply_voltage(18, 4500, 4500, 8.2, 230, 4), 3)
    29.544
    """
    return (checks.positive("nominal_V", nominal_V) / checks.positive("no_load_speed_rpm", no_load_speed_rpm)
            * (checks.positive("operating_speed_rpm", operating_speed_rpm)
               + checks.positive("gradient_rpm_per_mNm", gradient_rpm_per_mNm)
               * checks.positive("operating_torque_mNm", operating_torque_mNm))
            + checks.positive("driver_drop_V", driver_drop_V))


def rc_cutoff_Hz(R_ohm, C_F):
    """Cut-off frequency 1/(2 pi R C) of a first-order RC low-pass filter (§4.7).

    Parameters
    ----------
    R_ohm : float
        Resistance (ohm).
    C_F : float
        Capacitance (F).

    Returns
    -------
    float
        The cut-off frequency (Hz).

    Examples
    --------
    >>> round(rc_cutoff_Hz(56e3, 0.1e-6), 2)
    28.42
    """
    return 1.0 / (2 * math.pi * checks.positive("R_ohm", R_ohm) * checks.positive("C_F", C_F))


def pot_gain(supply_V, travel_deg):
    """Gain of a potentiometer across its supply, in V/rad (§6.7).

    Parameters
    ----------
    supply_V : float
        Supply across the potentiometer (V).
    travel_deg : float
        Its electrical travel (deg).

    Returns
    -------
    float
        The gain (V/rad).

    Examples
    --------
    >>> round(pot_gain(22, 340), 4)
    3.7074
    """
    return checks.positive("supply_V", supply_V) / math.radians(checks.positive("travel_deg", travel_deg))


def gait_frequency_Hz(step_rad, hip_speed_rad_s):
    """Frequency of a gait cycle of one step forward and one back at a hip speed (§6.7).

    Parameters
    ----------
    step_rad : float
        Hip rotation of one step (rad).
    hip_speed_rad_s : float
        Hip speed (rad/s).

    Returns
    -------
    tuple of float
        (step time in s, cycle time in s, gait frequency in Hz).

    Examples
    --------
    >>> [round(v, 3) for v in gait_frequency_Hz(0.71, 1.8)]
    [0.394, 0.789, 1.268]
    """
    t = checks.positive("step_rad", step_rad) / checks.positive("hip_speed_rad_s", hip_speed_rad_s)
    return t, 2 * t, 1.0 / (2 * t)


def fit_force_from_torques(lever_radius_mm, hip_torque_Nm):
    """Least-squares force F of T = F R / 1000 through the origin, from a torque table (N).

    Parameters
    ----------
    lever_radius_mm : array_like
        Lever radii R (mm).
    hip_torque_Nm : array_like
        Hip torques T (N m).

    Returns
    -------
    float
        The force F (N).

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
