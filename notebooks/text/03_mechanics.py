# %% [markdown]
# # Chapter 3 — the mechanical design of the drive
#
# Reproduces **§3.11** (Table 3.1, the hip's range and speed), **§3.13 a–e** (the mechanical ratio, the ball-screw
# speed limit, its efficiency and axial force, eq 3.1; the buckling load, eq 3.2, and its safety factor; the hip
# torque per lever radius, Table 3.2; the nut stroke time and the hip's angular velocity), and three pieces of
# the same kind of arithmetic from later chapters: the supply-voltage rule of **§4.2.6**, the anti-aliasing filter
# cut-off of **§4.7**, and the potentiometer gain, step angle and gait frequency of the bandwidth selection of **§6.7**.
#
# Every number goes to the claims ledger. The inputs are read from `data/thesis/chapter3_inputs.csv`, the printed
# results from `data/thesis/printed_values.csv` and `data/thesis/table_3_2.csv`; nothing printed is typed here.
# Several printed numbers do not follow from their own inputs; each is recorded as a `discrepancy` with its likely cause.
#
# Nothing here is a setting: every number is the thesis's arithmetic on its printed inputs, so the parameters cell
# below holds only the folder the chapter writes to.

# %% tags=["parameters"]
output_dir = "../build"  # the thesis build folder

# %%
import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import rgo
from rgo import mechanics as m
from rgo.workbook import figures, ledger, notebook

run = notebook.start("03_mechanics", globals())  # checks every parameter; a thesis run or a variant
output_dir = run.output_dir
L = run.ledger(chapter=3)
p = rgo.data.inputs("chapter3_inputs")  # the thesis's inputs, each with its source
# a discrepancy's interval: the rounding of the printed inputs it is computed from, each to its last digit; a
# dimension or a choice (the 2 mm lead, the 10 mm diameter, the lever radii, the 150 mm bearing distance, b = 1, the
# hip's 15 and 20 degrees) is exact, a catalogue coefficient or a reading (K, E, the motor's torque and speed) rounded
spread = ledger.named_spread
S, Dn = float(p["screw_lead_mm"]), float(p["screw_diameter_mm"])
pd.DataFrame(
    {
        "value": {k: float(v) for k, v in p.items()},
        "unit": {k: v.unit for k, v in p.items()},
        "source": {k: v.source for k, v in p.items()},
    }
)

# %% [markdown]
# ## §3.11 — Table 3.1: range and speed of the hip
#
# The hip moves 15° into extension and 20° into flexion, 35° in all. Its maximum angular velocity is given as
# "1.3 to 1.8 rad/sec (11–16 rpm)". The two ranges are not the same range: 11–16 rpm is 1.15–1.68 rad/s, and
# 1.3–1.8 rad/s is 12.4–17.2 rpm.

# %%
L.claim("3.11-hip-range", reproduced=p["hip_extension_deg"] + p["hip_flexion_deg"])
low, high = m.rpm_to_rad_s([p["hip_speed_low_rpm"], p["hip_speed_high_rpm"]])
inverse = [float(v) * 60 / (2 * math.pi) for v in (p["hip_speed_low_rad_s"], p["hip_speed_high_rad_s"])]
why = (
    f"Table 3.1 gives the speed range twice, in rpm and rad/s, and they disagree: 11-16 rpm = {low:.2f}-{high:.2f} "
    "rad/s, "
    f"1.3-1.8 rad/s = {inverse[0]:.1f}-{inverse[1]:.1f} rpm; no rounding of either gives the other, and which "
    "one the design used is not said"
)
for k, v in (("low", low), ("high", high)):
    L.claim(f"3.11-hip-speed-{k}", reproduced=v, expect="discrepancy", cause="misprint, which of the two unknown",
            note=why, finding="3.11-hip-speed-low",  # one range printed twice: one finding
            spread=spread(lambda rpm: float(m.rpm_to_rad_s(rpm)), rpm=p[f"hip_speed_{k}_rpm"]))

# %% [markdown]
# ## §3.13 — mechanical ratio and the ball screw's speed limit
#
# "MR = 4450/16 = 278", with the motor's no-load speed taken as 4450 rpm. Table 4.3 and §4.2.6 give the same motor's
# no-load speed as 4500 rpm, so the thesis disagrees with itself about its input. The SKF SH screw is rated
# N × Dn = 60000, so N = 6000 rpm for Dn = 10 mm.

# %%
MR = m.mechanical_ratio(p["motor_no_load_speed_rpm"], p["hip_speed_high_rpm"])
L.claim("3.13-mechanical-ratio", reproduced=MR)
n0_table = rgo.data.cell("table_4_3", "value", name="no_load_speed")
L.claim(
    "3.13-no-load-speed",
    reproduced=n0_table,
    spread=0.0,  # two printed numbers compared as they stand
    expect="discrepancy", cause="misprint, which of the two unknown",
    note=f"§3.13 takes 4450 rpm, but Table 4.3 (OCR line 784) and §4.2.6 give n0 = {n0_table:g} rpm for the same "
         "motor; "
    f"with {n0_table:g} rpm the ratio would be {m.mechanical_ratio(n0_table, p['hip_speed_high_rpm']):.1f}, not 278. "
    "A different line of the data sheet (a speed under load) or a slip: which of the two is meant, nothing printed "
    "shows",
)
N_max = m.screw_speed_limit(p["screw_speed_product_rpm_mm"], p["screw_diameter_mm"])
L.claim("3.13-screw-speed-limit", reproduced=N_max)
print(
    f"MR = {MR:.3f}; screw limit {N_max:.0f} rpm, {N_max / p['motor_no_load_speed_rpm']:.2f} x the motor's 4450 rpm "
    "(the thesis calls that margin too low)"
)

# %% [markdown]
# ## §3.13 b — efficiency and axial force (eq 3.1)
#
# ρ = 1/(1 + K·Dn/S) = 0.91, then "ρP = 0.875/100 × 0.91 = 0.975 %", and eq 3.1 is evaluated with ρP = 0.795,
# giving F = 574.5 N. The product 0.875 × 0.909 is 0.795 (79.5 %): the printed "0.975 %" is a slip (two digits swapped,
# and a percent sign left over from E's percent form); the very next line uses the right 0.795.

# %%
rho = m.screw_theoretical_efficiency(p["screw_friction_K"], p["screw_diameter_mm"], p["screw_lead_mm"])
rho_P = p["screw_efficiency_E"] * rho
L.claim("3.13-theoretical-efficiency", reproduced=rho)
screw_in = dict(E=p["screw_efficiency_E"], K=p["screw_friction_K"])
L.claim(
    "3.13-practical-efficiency",
    reproduced=100 * rho_P,
    spread=spread(lambda E, K: 100 * E * m.screw_theoretical_efficiency(K, Dn, S), **screw_in),
    rel_tol=0.01,
    expect="discrepancy", cause="digit slip",
    note=f"E x rho = {p['screw_efficiency_E']:g} x {rho:.4f} = {rho_P:.4f}, i.e. {100 * rho_P:.1f} %; the printed "
         "'0.975 %' "
    "swaps two digits of 0.795 (which eq 3.1 then uses) and keeps a stray '%'",
)
L.claim("3.13-practical-efficiency-used", reproduced=rho_P)
F = m.screw_axial_force(p["motor_torque_Nm"], p["screw_lead_mm"], rho_P)
F_rounded = m.screw_axial_force(p["motor_torque_Nm"], p["screw_lead_mm"], 0.795)
L.claim(
    "3.13-axial-force",
    reproduced=F,
    spread=spread(lambda E, K, torque: m.screw_axial_force(torque, S, E * m.screw_theoretical_efficiency(K, Dn, S)),
                  torque=p["motor_torque_Nm"], **screw_in),
    note=f"with rho_P unrounded F = {F:.2f} N; with the printed rho_P = 0.795, {F_rounded:.2f} N (the thesis's own "
         "rounding of rho_P moves the last digit); the two-digit torque 0.23 N m alone allows 2 %",
)
print(f"rho = {rho:.4f}, rho_P = {rho_P:.4f}, F = {F:.2f} N")

# %% [markdown]
# ## §3.13 c — buckling load (eq 3.2) and its safety factor
#
# F = 34000·b·do⁴/L² with do = 8.3 mm, L = 150 mm, b = 1 gives 7171 N, which the thesis compares with the 574.5 N
# axial force: "an effective safety factor of 7171/574.5 = 41". The quotient is 12.5. Even counting the factor 3 that
# eq 3.2 already contains, it is 37; 41 is what 7171/174.5 gives, a keying slip.

# %%
F_buckle = m.buckling_load(
    p["buckling_constant"], p["screw_root_diameter_mm"], p["bearing_distance_mm"], p["support_factor_b"]
)
L.claim("3.13-buckling-load", reproduced=F_buckle)
sf = F_buckle / F


def force(E, K, torque):  # eq 3.1 from the printed screw data
    return m.screw_axial_force(torque, S, E * m.screw_theoretical_efficiency(K, Dn, S))


force_in = dict(screw_in, torque=p["motor_torque_Nm"])
buckle_in = dict(c=p["buckling_constant"], do=p["screw_root_diameter_mm"])
L.claim(
    "3.13-buckling-safety-factor",
    reproduced=sf,
    spread=spread(lambda c, do, **f: m.buckling_load(c, do, p["bearing_distance_mm"], p["support_factor_b"])
                  / force(**f), **buckle_in, **force_in),
    expect="discrepancy", cause="arithmetic",
    note=f"7171/574.5 = {F_buckle / 574.5:.2f}, not 41 (x3 for the factor inside eq 3.2: {3 * F_buckle / 574.5:.1f}); "
    f"41 is what 7171/174.5 = {F_buckle / 174.5:.1f} gives: a keying slip. The screw is still safe (12.5x)",
)
print(f"buckling load {F_buckle:.1f} N, safety factor {sf:.2f}")

# %% [markdown]
# ## §3.13 d — hip torque per lever radius (Table 3.2)
#
# "Given an axial force of 574.5 N on the end of the lever", T_H = F·R. Table 3.2 does not follow from 574.5 N: every
# row is about 8.6 % high. A least-squares fit of T_H = F·R through the five printed rows gives the force the table was
# computed with; the practical efficiency that force implies, and the E that goes with it, are computed below.
# With that efficiency every printed row comes back to its last digit, so the table was most likely computed with
# E = 0.95 (a screw's quoted efficiency rather than the 0.875 "for a new screw" of §3.13 b).

# %%
t32 = rgo.data.thesis_table("table_3_2")
F_table = m.fit_force_from_torques(t32.lever_radius_mm, t32.hip_torque_Nm)
rho_P_implied = F_table / m.screw_axial_force(p["motor_torque_Nm"], p["screw_lead_mm"], 1.0)
E_implied = rho_P_implied / rho
F_E = m.screw_axial_force(p["motor_torque_Nm"], p["screw_lead_mm"], round(E_implied, 2) * rho)
why = (
    f"the table follows from F = {F_table:.1f} N (least squares over its 5 rows), not 574.5 N; that force means rho_P "
    "= "
    f"{rho_P_implied:.4f}, E = {E_implied:.3f}; with E = {round(E_implied, 2):g} (F = {F_E:.1f} N) all 5 rows round "
    "to the printed digits"
)
table = pd.DataFrame(
    {
        "lever radius [mm]": t32.lever_radius_mm,
        "thesis hip torque [N m]": t32.hip_torque_Nm,
        "hip torque from F of eq 3.1 [N m]": m.hip_torque(F, t32.lever_radius_mm),
        f"hip torque from E = {round(E_implied, 2):g} [N m]": m.hip_torque(F_E, t32.lever_radius_mm),
    }
)
# each row judged on the step's own input, the printed 574.5 N (its rounding alone in the spread); the text's
# 43.7 N m is the table's 70 mm row, read off it
F_printed = rgo.data.printed("3.13-axial-force")
for R in t32.lever_radius_mm:
    L.claim(
        f"table-3.2-R{R:g}",
        thesis=rgo.data.cell("table_3_2", "hip_torque_Nm", lever_radius_mm=R),
        reproduced=m.hip_torque(float(F_printed), R),
        spread=m.hip_torque(F_printed.half_ulp, R),
        expect="discrepancy",
        cause="arithmetic",
        note=why,
        finding="table-3.2-R50",  # one force behind every row: one finding
    )
L.claim(
    "3.13-hip-torque-chosen",
    reproduced=rgo.data.cell("table_3_2", "hip_torque_Nm", lever_radius_mm=p["lever_radius_mm"]),
    spread=0.0,  # the printed row, read as it stands
    note=f"the 70 mm row of Table 3.2 as printed; from the printed 574.5 N it would be "
    f"{m.hip_torque(float(F_printed), p['lever_radius_mm']):.1f} N m (the miss is Table 3.2's)",
)
figures.save_table(table, "3.2", output_dir);

# %%
all_round = np.allclose(np.round(m.hip_torque(F_E, t32.lever_radius_mm), 1), t32.hip_torque_Nm)
print(f"E = {round(E_implied, 2):g} reproduces every printed row of Table 3.2: {all_round}")
R = np.linspace(40, 110, 50)
fig, ax = plt.subplots()
ax.plot(t32.lever_radius_mm, t32.hip_torque_Nm, "ko", label="Table 3.2 (printed)")
ax.plot(R, m.hip_torque(F, R), label=f"F = {F:.1f} N (eq 3.1, E = {float(p['screw_efficiency_E']):g})")
ax.plot(R, m.hip_torque(F_E, R), "--", label=f"F = {F_E:.1f} N (E = {round(E_implied, 2):g})")
ax.axvline(p["lever_radius_mm"], color="0.6", lw=0.8)
ax.set(
    xlabel="lever radius R [mm]", ylabel="hip torque $T_H$ [N m]", title="Table 3.2: hip torque against lever radius"
)
ax.legend()
figures.save_figure(fig, "3.x1", output_dir);

# %% [markdown]
# ## §3.13 e — nut stroke, stroke time and hip velocity
#
# With a 70 mm lever the nut travels 43 mm for 35° of hip ("determined by geometry": the arc R·θ is 42.8 mm, the chord
# 42.1 mm). The thesis then writes "Time = 70·60/2·4450 = 0.47": it puts the **lever radius** (70 mm) where the
# **stroke** (43 mm) belongs. 43 mm at 2 mm per turn is 21.5 turns, 0.29 s at 4450 rpm, and the hip's speed is then
# 2.1 rad/s; the printed 1.3 rad/s follows from the printed 0.47 s, so the miss is the stroke time's alone. Both are
# mean speeds over the stroke, not maxima.
# Fig 3.7 is redrawn as the geometry of this calculation.

# %%
theta = p["hip_extension_deg"] + p["hip_flexion_deg"]
stroke = m.nut_stroke(p["lever_radius_mm"], theta)
L.claim("3.13-nut-stroke", reproduced=stroke)
t_stroke = m.stroke_time(rgo.data.printed("3.13-nut-stroke"), p["screw_lead_mm"], p["motor_no_load_speed_rpm"])
t_slip = m.stroke_time(p["lever_radius_mm"], p["screw_lead_mm"], p["motor_no_load_speed_rpm"])
time_in = dict(stroke_mm=rgo.data.printed("3.13-nut-stroke"), motor_speed_rpm=p["motor_no_load_speed_rpm"])
L.claim(
    "3.13-stroke-time",
    reproduced=t_stroke,
    spread=spread(lambda **t: m.stroke_time(lead_mm=S, **t), **time_in),
    expect="discrepancy", cause="arithmetic",
    note=f"43 mm / 2 mm per turn at 4450 rpm takes {t_stroke:.3f} s; the printed formula uses the lever radius 70 mm "
         "in place "
    f"of the 43 mm stroke: 70*60/(2*4450) = {t_slip:.3f} s",
)
omega = math.radians(theta) / t_stroke
t_printed = rgo.data.printed("3.13-stroke-time")  # the step's input as the thesis printed it
L.claim(
    "3.13-hip-velocity",
    reproduced=math.radians(theta) / float(t_printed),
    spread=math.radians(theta) / float(t_printed) ** 2 * t_printed.half_ulp,
    note=f"from the printed stroke time: 35 deg in 0.47 s is {math.radians(theta) / float(t_printed):.2f} rad/s; "
    f"with the stroke time its inputs give ({t_stroke:.3f} s) it would be {omega:.2f} rad/s (the miss is "
    "3.13-stroke-time's); either is a mean, not a maximum, speed",
)
print(
    f"stroke {stroke:.2f} mm (chord {2 * p['lever_radius_mm'] * math.sin(math.radians(theta) / 2):.2f} mm), "
    f"time {t_stroke:.3f} s, hip speed {omega:.2f} rad/s"
)

# %%
r = float(p["lever_radius_mm"])
fig, ax = plt.subplots(figsize=(5, 5))
for ang, style, lab in (
    (-float(p["hip_extension_deg"]), "C0-", "full extension (-15°)"),
    (0.0, "0.6", "neutral"),
    (float(p["hip_flexion_deg"]), "C1-", "full flexion (+20°)"),
):
    a = math.radians(ang)
    ax.plot([0, r * math.cos(a)], [0, r * math.sin(a)], style, lw=2, label=lab)
arc = np.radians(np.linspace(-float(p["hip_extension_deg"]), float(p["hip_flexion_deg"]), 60))
ax.plot(r * np.cos(arc), r * np.sin(arc), "k:", label=f"lever tip path, arc {stroke:.1f} mm")
ax.plot(0, 0, "ko")
ax.set(aspect="equal", xlabel="[mm]", ylabel="[mm]", title=f"Fig 3.7 (redrawn): {r:g} mm lever through {theta:g}°")
ax.legend(loc="lower left", fontsize=8)
figures.save_figure(fig, "3.7", output_dir);

# %% [markdown]
# ## §4.2.6, §4.7 — supply voltage and filter cut-off
#
# The Maxon rule Vs = Un/n0·(nB + Δn/ΔM·MB) + 4 V gives 29.5 V (30 V chosen); the RC filter with R1 = 56 kΩ and
# C = 0.1 µF cuts off at "approximately 28 Hz".

# %%
Vs = m.supply_voltage(
    p["supply_nominal_voltage_V"],
    p["supply_no_load_speed_rpm"],
    p["supply_operating_speed_rpm"],
    p["supply_speed_torque_gradient_rpm_per_mNm"],
    p["supply_operating_torque_mNm"],
    p["supply_driver_drop_V"],
)
L.claim("4.2.6-supply-voltage", reproduced=Vs)
fc = m.rc_cutoff_Hz(p["filter_R1_ohm"], p["filter_C_F"])
L.claim("4.7-filter-cutoff", reproduced=fc)
print(f"Vs = {Vs:.3f} V, filter cut-off {fc:.2f} Hz")

# %% [markdown]
# ## §6.7 — potentiometer gain, step angle and gait frequency
#
# The pot gain is computed as 22/(340·π/180) = 3.71 V/rad, but the step of 2.4 V is then converted with **3.37**
# V/rad (no rearrangement of 3.71's digits; how it arose is unknown) to 0.71 rad, and the chain goes on from it as
# printed: 0.394 s per step, 0.788 s per cycle, 1.3 Hz, each right for the number before it. The slip is one finding,
# at 3.37; with the gain the thesis itself computed, the step would be 0.65 rad and the gait frequency 1.39 Hz. The chosen 0.5 Hz bandwidth, "about a third of normal walking speed", is a
# third of either, rounded.

# %%
k_pot = m.pot_gain(p["pot_supply_V"], p["pot_travel_deg"])
L.claim("6.7-pot-gain", reproduced=k_pot)
L.claim(
    "6.7-pot-gain-used",
    reproduced=k_pot,
    spread=spread(lambda supply: m.pot_gain(supply, p["pot_travel_deg"]), supply=p["pot_supply_V"]),
    expect="discrepancy", cause="unknown",
    note=f"the gain computed two lines earlier is {k_pot:.3f} V/rad, and the chain below uses 3.37; 3.37 is no "
    "rearrangement of 3.707's digits (ruled out: a swap, a lost or an added digit), and how it arose is unknown",
)
step = p["step_pot_V"] / k_pot
t_step, t_cycle, f_gait = m.gait_frequency_Hz(step, p["hip_speed_high_rad_s"])
# each step of the chain judged on the numbers printed for it: the step from 2.4 V and the printed 3.37 V/rad, the
# step time from the printed 0.71 rad at 1.8 rad/s, the cycle from the printed step time, the frequency from the
# printed cycle
printed = {cid: rgo.data.printed(cid) for cid in ("6.7-pot-gain-used", "6.7-step-angle", "6.7-step-time",
                                                  "6.7-cycle-time")}
steps = {
    "6.7-step-angle": (lambda V, k: V / k, dict(V=p["step_pot_V"], k=printed["6.7-pot-gain-used"])),
    "6.7-step-time": (lambda a, w: m.gait_frequency_Hz(a, w)[0],
                      dict(a=printed["6.7-step-angle"], w=p["hip_speed_high_rad_s"])),
    "6.7-cycle-time": (lambda t: 2 * t, dict(t=printed["6.7-step-time"])),
    "6.7-gait-frequency": (lambda T: 1 / T, dict(T=printed["6.7-cycle-time"])),
}
corrected = dict(zip(steps, (step, t_step, t_cycle, f_gait)))
chain = m.gait_frequency_Hz(p["step_pot_V"] / printed["6.7-pot-gain-used"], p["hip_speed_high_rad_s"])
for cid, (f, inputs) in steps.items():
    L.claim(cid, reproduced=f(**{k: float(v) for k, v in inputs.items()}), spread=spread(f, **inputs),
            note=f"from the printed inputs of this step; with the computed {k_pot:.3f} V/rad the chain would give "
            f"{corrected[cid]:.3g} (the miss is 6.7-pot-gain-used's)")
L.claim(
    "6.7-bandwidth",
    reproduced=f_gait / 3,
    note=f"a design choice: a third of {f_gait:.2f} Hz is {f_gait / 3:.2f} Hz, which rounds to 0.5 Hz "
    f"(a third of the printed chain's {chain[2]:.2f} Hz would be {chain[2] / 3:.2f} Hz)",
)
print(f"pot gain {k_pot:.4f} V/rad, step {step:.3f} rad, {t_step:.3f} s, cycle {t_cycle:.3f} s, {f_gait:.3f} Hz")

# %% [markdown]
# ## The ledger of this chapter
#
# Every claim above, with its status; with the other chapters' claims it makes the claims ledger.

# %%
L.save()
L.table()[["id", "thesis_value", "reproduced_value", "rel_error", "status"]]
