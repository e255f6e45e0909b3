# %% [markdown]
# # Chapter 4a — motor calibration
#
# Reproduces **§4.3** (the no-load speeds at 18 V and 30 V; Tables 4.1–4.2, set-point voltage against speed in both
# directions, Fig 4.10), **§4.6** (the straight-line fit and H3, eq 4.17–4.18), **§4.4** and **§4.9** (viscous friction by
# least squares from Tables 4.4 and 4.5, eq 4.5–4.6; the open-loop state-space motor model eq 4.4 from Table 4.3, without
# and with the gearbox) and **§4.12** (Table 4.6, Figs 4.27 and 4.27b; Tables 4.7–4.9 under the PI driver, Figs 4.29–4.34,
# and the claims about the no-load current). All inputs are the thesis's printed tables (`data/thesis/`); no synthetic data.
#
# Nothing here is a setting: every number comes from the thesis's printed tables and inputs, so the parameters cell
# below holds only the folder the chapter writes to.

# %% tags=["parameters"]
output_dir = "../build"  # the thesis build folder

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import rgo
from rgo import motor
from rgo.workbook import figures, ledger, notebook

run = notebook.start("04a_motor_calibration", globals())  # checks every parameter; a thesis run or a variant
output_dir = run.output_dir
L = run.ledger(chapter=4)
m = motor.table_4_3_si()  # Table 4.3 in SI units
p4 = rgo.data.inputs("chapter4_inputs")  # tacho constant, choke, gearbox
Kt = float(p4["tacho_constant_V_per_rad_s"])

# %% [markdown]
# ## §4.3 — no-load speeds
#
# 18 V → 4500 rpm → 471 rad/s, and scaled to the 30 V supply, 7500 rpm → 785 rad/s.

# %%
n18 = m["no_load_speed_rpm"]
n30 = n18 * 30 / m["Vn"]
L.claim("4.3-speed-18V", reproduced=n18 * 2 * np.pi / 60)
L.claim("4.3-speed-30V-rpm", reproduced=n30)
L.claim("4.3-speed-30V", reproduced=n30 * 2 * np.pi / 60);

# %% [markdown]
# ## Tables 4.1–4.2 and Fig 4.10 — set-point voltage against speed
#
# Each speed is W = V_tacho/K_t with K_t = 41.1 mV/(rad/s). The printed speeds are whole rad/s with a ".0" appended
# (Table 4.4 gives the same readings unrounded, e.g. 717.76); each is judged against what the rounding of its
# one-decimal tacho voltage and of K_t allows (about ±2 rad/s at 10 V).

# %%
rows = []
for name, sign in (("table_4_1", 1.0), ("table_4_2", -1.0)):
    t = rgo.data.thesis_table(name)
    W = sign * motor.tacho_speed(t.tacho_V, Kt)
    for v, w, tacho in zip(t.input_V, W, rgo.data.column(name, "tacho_V")):
        L.claim(
            f"table-{name[6:].replace('_', '.')}-W-{v:g}V",
            thesis=rgo.data.cell(name, "speed_rad_s", input_V=v),
            reproduced=w,
            spread=ledger.named_spread(lambda V, Kt: V / Kt, V=tacho, Kt=p4["tacho_constant_V_per_rad_s"]),
        )
    rows.append(pd.DataFrame({"V": t.input_V, "W": W}))
cal = pd.concat(rows, ignore_index=True)
line = motor.fit_line(cal.V, cal.W)
print(
    f"W = {line.slope:.3f} (± {line.slope_se:.3f}) V + {line.intercept:.3g}  rad/s, rms residual "
    f"{line.rms_residual:.2f} rad/s"
)

# %% [markdown]
# The thesis reads the gradient of this line as 72.99 rad/s per volt and takes H3 = 1/72.99 = 0.0137 V/(rad/s)
# (eq 4.18, where the units are printed inverted). Least squares over the twenty points of Tables 4.1–4.2 gives a
# gradient of 72.2 (72.3 from the printed, rounded speeds), and the printed 72.99 is not the gradient of either table
# alone. From the printed gradient, H3 = 1/72.99 = 0.0137 and the 27.4 of eq 4.19 (2000 H3) follow as printed: the
# miss is the gradient's alone (the fitted 72.2 would give H3 = 0.0138 and 27.7).

# %% [markdown]
# How far the rounding of the printed tacho voltages (one decimal) and of K_t (41.1 mV) can move these numbers is
# propagated to each of them (`ledger.named_spread`); the set-point voltages are the settings, exact.

# %%
volts = cal.V.to_numpy()


def gradient(ccw_V, cw_V, Kt):
    return motor.fit_line(volts, np.r_[ccw_V, -cw_V] / Kt).slope


tacho = dict(ccw_V=rgo.data.column("table_4_1", "tacho_V"), cw_V=rgo.data.column("table_4_2", "tacho_V"),
             Kt=p4["tacho_constant_V_per_rad_s"])
spreads = [ledger.named_spread(f, **tacho) for f in (gradient, lambda **v: 1 / gradient(**v))]
print(f"the printed inputs' rounding moves the gradient by up to {spreads[0]:.2f} rad/s per V")

# %%
ccw = motor.fit_line(cal.V[cal.V > 0], cal.W[cal.V > 0]).slope
note = (
    f"least squares over Tables 4.1-4.2 gives {line.slope:.2f} (+- {spreads[0]:.2f} from the printed inputs' "
    f"rounding); the CCW table alone {ccw:.2f}; 72.99 is {(72.99 / line.slope - 1):.1%} above, and neither gives "
    "it: cause unknown"
)
L.claim("4.6-gradient", reproduced=line.slope, expect="discrepancy", cause="unknown", note=note, spread=spreads[0])
# each step judged on the numbers the thesis printed for it: H3 from the printed gradient, the K_P term from the
# printed H3 (the corrected chain, from the fitted gradient, in the notes)
g_printed, H3_printed = rgo.data.printed("4.6-gradient"), rgo.data.printed("4.6-H3")
H3 = 1 / line.slope
L.claim(
    "4.6-H3",
    reproduced=1 / float(g_printed), spread=g_printed.half_ulp / float(g_printed) ** 2,
    note=f"from the printed gradient: 1/72.99 = {1 / float(g_printed):.5f}; the fitted gradient would give "
    f"1/{line.slope:.2f} = {H3:.5f} (the miss is 4.6-gradient's)",
)
L.claim(
    "4.6-Kp-term",
    reproduced=2000 * float(H3_printed), spread=2000 * H3_printed.half_ulp,
    note=f"from the printed H3: 2000 x 0.0137 = {2000 * float(H3_printed):.2f}; the fitted gradient would give "
    f"2000 H3 = {2000 * H3:.2f} (the miss is 4.6-gradient's)",
)
fig, ax = plt.subplots()
ax.plot(cal.V, cal.W, "ko", label="Tables 4.1-4.2 (V_tacho / K_t)")
v = np.linspace(-10, 10, 3)
ax.plot(v, line.slope * v + line.intercept, label=f"least squares: {line.slope:.2f} rad/s per V")
ax.plot(v, 72.99 * v, "--", label="gradient printed in eq 4.18 (72.99)")
ax.set(xlabel="set-point voltage [V]", ylabel="speed W [rad/s]", title="Fig 4.10: set-point voltage against speed")
ax.legend()
figures.save_figure(fig, "4.10", output_dir);

# %% [markdown]
# ## §4.4, §4.9 — viscous friction (eq 4.5–4.6) and Table 4.6
#
# In steady state with no load K·I = B_f·W, so B_f is the least-squares slope of K·I on W: Table 4.4 for the unloaded
# motor, Table 4.5 with the gearbox. §4.4 prints 2.045e-5 and §4.9 prints 2.046e-5 for the same estimate: the fit is
# 2.0457e-5, so §4.9 rounds it and §4.4 truncates it.

# %%
t44, t45 = rgo.data.thesis_table("table_4_4"), rgo.data.thesis_table("table_4_5")
Bf = motor.viscous_friction(t44.current_A, t44.speed_rad_s, m["K"])
Beq = motor.viscous_friction(t45.current_A, t45.speed_rad_s, m["K"])
K_mNm = rgo.data.cell("table_4_3", "value", name="torque_constant")  # 38.2 mN m/A as printed


def friction(current_A, speed, K_mNm):
    return motor.viscous_friction(current_A, speed, K_mNm * 1e-3).slope


unloaded, loaded = ({"current_A": rgo.data.column(t, "current_A"), "speed": rgo.data.column(t, "speed_rad_s"),
                     "K_mNm": K_mNm} for t in ("table_4_4", "table_4_5"))
bf_spread, beq_spread = (ledger.named_spread(friction, **v) for v in (unloaded, loaded))
ratio_spread = ledger.named_spread(lambda i4, w4, i5, w5: friction(i5, w5, 38.2) / friction(i4, w4, 38.2),
                                   i4=unloaded["current_A"], w4=unloaded["speed"], i5=loaded["current_A"],
                                   w5=loaded["speed"])

# %%
L.claim(
    "4.4-Bf",
    reproduced=Bf.slope, spread=bf_spread,
    note=f"the fit is {Bf.slope:.5g} N m s/rad (+- {bf_spread:.2g} from the rounding of Table 4.4's currents and "
         "speeds and of K): 2.045e-5 truncates it, §4.9 prints the rounded 2.046e-5, and both are inside that",
)
L.claim("4.9-Bf", reproduced=Bf.slope, spread=bf_spread)
L.claim("4.9-Beq", reproduced=Beq.slope, spread=beq_spread)
L.claim(
    "4.9-friction-ratio",
    reproduced=Beq.slope / Bf.slope, spread=ratio_spread,
    note=f"{Beq.slope:.3g}/{Bf.slope:.4g} = {Beq.slope / Bf.slope:.2f}, +- {ratio_spread:.2f} from the rounding of "
         "Tables 4.4-4.5 (their currents have two or three digits): 'approximately 3.5' is at the edge of that",
)
fits = pd.DataFrame(
    {
        "parameter [-]": ["Bf unloaded", "Beq with gearbox"],
        "value [N m s/rad]": [Bf.slope, Beq.slope],
        "standard error [N m s/rad]": [Bf.slope_se, Beq.slope_se],
    }
)
figures.save_table(fits, "4.x1", output_dir);

# %% [markdown]
# Table 4.6 is K·I and B·W for every row of Tables 4.4 and 4.5. All forty printed cells come back to their fourth
# decimal except one: the loaded viscous torque at 8 V is printed 0.380 where the row gives 0.0380 (a dropped zero).

# %%
K = m["K"]
t46 = pd.DataFrame(
    {
        "reference voltage [V]": t45.input_V,
        "loaded motor torque [N m]": K * t45.current_A,
        "loaded viscous torque [N m]": Beq.slope * t45.speed_rad_s,
        "unloaded motor torque [N m]": K * t44.current_A,
        "unloaded viscous torque [N m]": Bf.slope * t44.speed_rad_s,
    }
)
columns = dict(
    zip(
        t46.columns[1:],
        ["loaded_torque_Nm", "loaded_viscous_torque_Nm", "unloaded_torque_Nm", "unloaded_viscous_torque_Nm"],
    )
)
volts = t46["reference voltage [V]"]
at_8V = float(t46.loc[volts == 8, "loaded viscous torque [N m]"].iloc[0])
slip = {"table-4.6-loaded_viscous_torque-8V": ("digit slip", f"the row gives {at_8V:.4f}; 0.380 drops the zero after "
                                                 "the point, in printing or in the OCR (the scan cannot tell)")}
# each cell's spread, over the rounding of the table's currents and speeds and of K that it (and the fitted B) is
# computed from
torque = lambda current_A, speed, K_mNm: K_mNm * 1e-3 * current_A  # noqa: E731
viscous = lambda current_A, speed, K_mNm: friction(current_A, speed, K_mNm) * speed  # noqa: E731
cell_spreads = {f"{kind}_{what}_Nm": ledger.named_spread(f, **table)
                for kind, table in (("loaded", loaded), ("unloaded", unloaded))
                for what, f in (("torque", torque), ("viscous_torque", viscous))}
for col, src in columns.items():
    L.claim_table(
        "table_4_6",
        src,
        [({"input_V": v}, x) for v, x in zip(volts, t46[col])],
        f"table-4.6-{src[:-3]}-{{input_V:g}}V",
        discrepancies=slip if src == "loaded_viscous_torque_Nm" else None,
        spreads=cell_spreads[src],
    )
figures.save_table(t46, "4.6", output_dir);

# %% [markdown]
# §4.12 says the motor torque is about three times the viscous torque at the lowest speed; at 1 V the table gives:

# %%
ratio = t46["unloaded motor torque [N m]"][0] / t46["unloaded viscous torque [N m]"][0]
L.claim(
    "4.12-low-speed-torque-ratio",
    reproduced=ratio,
    spread=ledger.named_spread(lambda **v: torque(**v)[0] / viscous(**v)[0], **unloaded),
    expect="discrepancy", cause="unknown",
    note=f"at 1 V the unloaded K I / (Bf W) = {ratio:.2f} (loaded {t46.iloc[0, 1] / t46.iloc[0, 2]:.2f}): 'three "
         "times' understates it, and no printed row gives three",
);

# %% [markdown]
# Figs 4.27 and 4.27b draw both torques against speed, without and with the gearbox:

# %%
for number, t, B, what in (("4.27", t44, Bf, "unloaded motor"), ("4.27b", t45, Beq, "motor with gearbox")):
    fig, ax = plt.subplots()
    ax.plot(t.speed_rad_s, K * t.current_A, "o-", label="torque K·I")
    ax.plot(t.speed_rad_s, B.slope * t.speed_rad_s, "s--", label=f"viscous torque B·W, B = {B.slope:.3g} N m s/rad")
    ax.set(xlabel="speed [rad/s]", ylabel="torque [N m]", title=f"Fig {number}: torque against speed, {what}")
    ax.legend()
    figures.save_figure(fig, number, output_dir)

# %% [markdown]
# ## §4.4, §4.9 — the open-loop motor model (eq 4.4, 4.31–4.32)
#
# With L = L_m + L_c = 0.3 + 0.2 mH and Table 4.3, the matrices are recomputed term by term. The printed A[1][1] of
# §4.4 is **+2.41**: eq 4.3 gives dW/dt = K I/J − B_f W/J, so the entry is −B_f/J = −2.41 (the sign is lost in eq 4.4
# already, and the §4.9 model prints its counterpart with the right sign, −7.811). With the gearbox, J_eq = J_m + J_L/(ηN²).

# %%
Lh = m["Lm"] + p4["choke_mH"] / 1000
A, B, C, D = motor.motor_state_space(m["R"], Lh, m["Ea"], m["K"], m["J"], Bf.slope)
for cid, value in (("4.4-A11", A[0, 0]), ("4.4-A12", A[0, 1]), ("4.4-A21", A[1, 0]), ("4.4-B1", B[0, 0])):
    L.claim(cid, reproduced=value)
L.claim(
    "4.4-A22",
    reproduced=A[1, 1],
    spread=ledger.named_spread(lambda J, **f: -friction(**f) / J,
                               J=rgo.data.cell("table_4_3", "value", name="rotor_inertia"), **unloaded),
    expect="discrepancy", cause="sign slip",
    note=f"-Bf/J = {A[1, 1]:.3f}: the magnitude is right, the printed + sign is not (eq 4.3 has -Bf W/J; §4.9 prints "
         "-7.811)",
)
Jeq = motor.reflected_inertia(m["J"], p4["load_inertia_kg_m2"], p4["gearbox_ratio"], p4["gearbox_efficiency"])
L.claim("4.9-Jeq", reproduced=Jeq)
A9, *_ = motor.motor_state_space(m["R"], Lh, m["Ea"], m["K"], Jeq, Beq.slope)
L.claim("4.9-A21", reproduced=A9[1, 0])
J_printed = rgo.data.cell("table_4_3", "value", name="rotor_inertia")  # 85e-7 kg m^2 as printed
N, eta = float(p4["gearbox_ratio"]), float(p4["gearbox_efficiency"])  # the gearbox's nominal 50:1 and 50 %
a22_spread = ledger.named_spread(
    lambda J, JL, **fit: -friction(**fit) / motor.reflected_inertia(J, JL, N, eta),
    J=J_printed, JL=p4["load_inertia_kg_m2"], **loaded)
L.claim(
    "4.9-A22",
    reproduced=A9[1, 1], spread=a22_spread,
    note=f"-Beq/Jeq = {A9[1, 1]:.4f} with the fitted Beq, {-float(rgo.data.printed('4.9-Beq')) / Jeq:.4f} with the "
    f"printed 6.64e-5: -7.811 truncates -7.8126, well inside the +- {a22_spread:.2f} that the rounding of J_m "
    "(85e-7), J_L and Table 4.5 allows",
)
sys_m = motor.motor_ss(m["R"], Lh, m["Ea"], m["K"], m["J"], Bf.slope)
print(
    "eq 4.4:\n",
    A.round(3),
    "\npoles",
    np.round(sys_m.poles(), 2),
    "1/s; DC gain",
    round(float(sys_m.dcgain()), 2),
    "rad/s per V",
)

# %% [markdown]
# ## §4.12 — Tables 4.7–4.9 under the PI driver (Figs 4.29–4.34)
#
# Through the 50:1 gearbox into a dynamometer, the PI driver holds the speed while the current rises with the load
# torque. The speeds recompute from the tacho voltages as printed (50 × the reading), each to within what the rounding
# of K_t, the step's only rounded input, allows: about ±0.9 rad/s at 29.5 V (the 5 V table prints 364.9 where
# 15.0/K_t = 364.96 rounds to 365.0, inside K_t's ±0.44). The thesis
# notes that the first (no-load) currents, 0.85, 0.6 and 0.38 A, are well above the unloaded currents of Table 4.4 at
# the same voltages and above the "theoretical" 150 mA, which it attributes to the friction the gearbox and coupling
# add. The 150 mA is not derivable from the printed tables (it is a data-sheet value; Appendix D is not transcribed).

# %%
fig_no = {10: ("4.29", "4.30"), 5: ("4.32", "4.31"), 2: ("4.33", "4.34")}
for name in ("table_4_7", "table_4_8", "table_4_9"):
    t = rgo.data.thesis_table(name)
    V, W, label = float(t.input_V[0]), motor.tacho_speed(t.tacho_V, Kt), name[6:].replace("_", ".")
    # the step the thesis took: the tacho voltage it printed (50 x the reading as read: exact) over K_t, whose
    # rounding (41.1 mV, +- 0.05 mV) is the step's only rounded input; the reading's own resolution is the
    # measurement's, not this step's
    spreads = [ledger.named_spread(lambda Kt, V=float(V): V / Kt, Kt=p4["tacho_constant_V_per_rad_s"])
               for V in t.tacho_V]
    L.claim_table(
        name,
        "speed_rad_s",
        [({"torque_Nm": tq}, w) for tq, w in zip(t.torque_Nm, W)],
        f"table-{label}-W-{{torque_Nm:g}}Nm",
        spreads=spreads,
    )
    unloaded = float(t44.current_A[t44.input_V == V].iloc[0])
    print(
        f"{V:g} V: no-load current {t.current_A[0]:.2f} A with gearbox and dynamometer, {unloaded:.2f} A unloaded "
        "(Table 4.4); "
        f"current rises {motor.fit_line(t.torque_Nm, t.current_A).slope:.2f} A per N m of output torque"
    )
    for number, col, lab in sorted(
        ((fig_no[V][0], W, "speed [rad/s]"), (fig_no[V][1], t.current_A, "current [A]")), key=lambda f: float(f[0][2:])
    ):  # in the thesis's order
        fig, ax = plt.subplots()
        ax.plot(t.torque_Nm, col, "o-")
        ax.set(
            xlabel="load torque at the gearbox output [N m]",
            ylabel=lab,
            title=f"Fig {number}: {V:g} V set point (Table {label})",
        )
        figures.save_figure(fig, number, output_dir)
        plt.close(fig)

# %% [markdown]
# The 150 mA "theoretical" no-load current comes from the motor's data sheet, which the thesis does not reproduce:

# %%
L.claim(
    "4.12-no-load-current",
    expect="unverifiable",
    note="a data-sheet value (Appendix D, not transcribed); Table 4.4's unloaded currents at 2-10 V are 0.16-0.34 A",
);

# %% [markdown]
# ## The ledger of this notebook

# %%
L.save()
L.table().status.value_counts()
