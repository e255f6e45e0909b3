# %% [markdown]
# # Chapter 4b — PI gain fitting and the discretised drive model
#
# Reproduces **§4.5** (the closed loop of motor and PI driver as a function of K_P and K_I, eq 4.8–4.13), **§4.7–4.8**
# (the tacho's RC filter in the model, eq 4.22–4.23; the hand trials of Figs 4.14–4.19; the control signal and current of
# Figs 4.20–4.21; the 20 Hz and 30 Hz checks of Figs 4.22–4.23; the FFT that found the 50 Hz hum) and **§4.9** (the model
# with the gearbox, eq 4.24–4.33, its discretisation, eq 4.34–4.36, and Fig 4.24).
#
# **The recordings used here are SYNTHETIC.** The thesis's recordings are lost; `make data` generated stand-ins from the
# thesis's own model (K_P = 12, K_I = 20000, the values the thesis chose) with 50 Hz hum and white noise, sampled at
# 0.5 ms through the 28 Hz filter (`data/synthetic/synthetic_tacho_*.csv`, whose headers give every setting). So the
# trials below show how the thesis's procedure behaves, and the least-squares fit is checked against the generating
# gains; neither can confirm the thesis's gains against its real motor.
#
# What you may change, in the parameters cell below: `trials`, the (K_P, K_I) pairs simulated for Figs 4.14–4.18, and
# `contour_points`, the grid of the gain contours. A run with values other than the thesis's is marked VARIANT at the
# top and wherever its numbers appear; its claims are reported beside the printed numbers, not enforced.

# %% tags=["parameters"]
output_dir = "../build"  # the thesis build folder
trials = [[10, 15000], [10, 18000], [10, 20000], [12, 18000], [12, 20000]]  # Figs 4.14-4.18
contour_points = 17  # the workbook's choice

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy import signal

import rgo
from rgo import driver
from rgo.workbook import figures, notebook, synthetic

run = notebook.start("04b_pi_gains", globals())  # checks every parameter; a thesis run or a variant
output_dir = run.output_dir
L = run.ledger(chapter=4)
p = driver.MotorParameters.thesis()  # unloaded motor, H3 = 0.0137, filter 1/(R1 C)
rec = rgo.data.read_csv(rgo.data.path("synthetic", "synthetic_tacho_square_2Hz.csv"))
print("\n".join(rec.attrs["comments"]))
t, vref, raw, tacho = rec.t_s.values, rec.vref_V.values, rec.tacho_raw_V.values, rec.tacho_filtered_V.values

# %% [markdown]
# ## The 50 Hz line (§4.7)
#
# The thesis found mains hum in the raw tacho signal by FFT, and built the RC filter against it. The spectrum of the raw
# (unfiltered) synthetic recording shows the line; the filter attenuates 50 Hz by the factor printed in the legend.

# %%
f, P = signal.periodogram(raw - raw.mean(), fs=1 / (t[1] - t[0]))
f_line = f[(f > 40) & (f < 60)][np.argmax(P[(f > 40) & (f < 60)])]
att = 1 / np.sqrt(1 + (2 * np.pi * 50 * p.tau_filter) ** 2)
fig, ax = plt.subplots()
ax.semilogy(f, P, lw=0.8)
ax.axvline(f_line, color="C3", ls="--", label=f"line at {f_line:.0f} Hz; the RC filter passes {att:.2f} of it")
ax.set(
    xlim=(0, 200),
    xlabel="frequency [Hz]",
    ylabel="power [V²/Hz]",
    title="Fig 4.x1: spectrum of the raw tacho (SYNTHETIC)",
)
ax.legend()
figures.save_figure(fig, "4.x1", output_dir);

# %% [markdown]
# ## The thesis's trials (Figs 4.14–4.19)
#
# The thesis simulated its model for five (K_P, K_I) pairs and judged the overshoot, the phase and the decay of the
# oscillations by eye; it settled on K_P = 12, K_I = 20000. Each trial is drawn against the recording and scored by its
# root-mean-square misfit. Fig 4.19 repeats the chosen pair "after filtering the signals": here the recording with a
# 50 Hz notch applied.

# %%
score = []
for i, (kp, ki) in enumerate(trials):
    y = driver.simulate(kp, ki, p, t, vref)
    score.append({"Kp [-]": kp, "Ki [1/s]": ki, "rms misfit [V]": driver.cost(kp, ki, p, t, vref, tacho)})
    if i < 5:
        fig, ax = plt.subplots()
        ax.plot(t, tacho, lw=0.8, label="recording (SYNTHETIC)")
        ax.plot(t, y[3], lw=1.0, label=f"model, Kp = {kp:g}, Ki = {ki:g}")
        ax.set(xlim=(0.2, 0.35), xlabel="t [s]", ylabel="filtered tacho [V]",
               title=figures.consistency(f"Fig 4.{14 + i}: trial {i + 1}", "the model at Kp = 12, Ki = 20000"))
        ax.legend(loc="lower right")
        figures.save_figure(fig, f"4.{14 + i}", output_dir)
        plt.close(fig)
pd.DataFrame(score)

# %% [markdown]
# Fig 4.19 repeats the chosen pair with the 50 Hz hum notched out of the recording:

# %%
b, a = signal.iirnotch(50.0, 5.0, fs=1 / (t[1] - t[0]))
fig, ax = plt.subplots()
ax.plot(t, signal.filtfilt(b, a, tacho), lw=0.8, label="recording, 50 Hz notch (SYNTHETIC)")
ax.plot(t, driver.simulate(12, 20000, p, t, vref)[3], label="model, Kp = 12, Ki = 20000")
ax.set(xlim=(0.2, 0.35), xlabel="t [s]", ylabel="filtered tacho [V]",
       title=figures.consistency("Fig 4.19: chosen gains, signals filtered", "the model drawn"))
ax.legend(loc="lower right")
figures.save_figure(fig, "4.19", output_dir);

# %% [markdown]
# ## Beyond the thesis: the gains by nonlinear least squares
#
# scipy's `least_squares` fits (K_P, K_I) to the whole recording; the standard errors come from the Jacobian at the
# optimum. The residual is dominated by the filtered hum, which the model does not contain, so the intervals are, if
# anything, optimistic. The fit must recover the generating gains within its 95 % intervals (the notebook stops if not).
# The contour of the misfit over (K_P, K_I) shows what trial and error was up against: the valley around the optimum is
# elongated along K_P, i.e. the recording fixes K_I more tightly (relative to its size) than K_P.

# %%
fit = driver.fit_gains(t, vref, tacho, p)
truth = synthetic.TRUTH["tacho"]
fitted = pd.DataFrame(
    {
        "parameter [-]": ["Kp", "Ki"],
        "fitted [-]": [fit.Kp, fit.Ki],
        "standard error [-]": [fit.Kp_se, fit.Ki_se],
        "95% low [-]": [fit.interval("Kp")[0], fit.interval("Ki")[0]],
        "95% high [-]": [fit.interval("Kp")[1], fit.interval("Ki")[1]],
        "generating value [-]": [truth["Kp"], truth["Ki"]],
    }
)
for name in ("Kp", "Ki"):
    lo, hi = fit.interval(name)
    if not lo <= truth[name] <= hi:
        raise AssertionError(
            f"the fit does not recover the generating {name}: {truth[name]} outside [{lo:.4g}, {hi:.4g}]"
        )
figures.save_table(fitted, "4.x3", output_dir)
for name in ("Kp", "Ki"):
    L.claim(
        f"4.8-{name}",
        reproduced=getattr(fit, name),
        expect="unverifiable",
        basis="synthetic: data/synthetic/synthetic_tacho_square_2Hz.csv",
        note="chosen by eye against the lost recording; the SYNTHETIC recording was generated with these gains, so "
             "the fit "
        f"({getattr(fit, name):.5g} +- {1.96 * getattr(fit, name + '_se'):.2g}) tests the method only",
    )
fitted

# %%
kps = np.linspace(8, 14, contour_points)
kis = np.linspace(12000, 24000, contour_points)
J = np.array([[driver.cost(kp, ki, p, t, vref, tacho) for kp in kps] for ki in kis])
fig, ax = plt.subplots()
cs = ax.contour(kps, kis, J, levels=np.quantile(J, [0.02, 0.05, 0.1, 0.2, 0.4, 0.7]))
ax.clabel(cs, fmt="%.2f V", fontsize=7)
ax.plot(*np.array(trials).T, "ks", label="thesis trials (Figs 4.14-4.18)")
ax.errorbar(fit.Kp, fit.Ki, xerr=1.96 * fit.Kp_se, yerr=1.96 * fit.Ki_se, fmt="r*", ms=10, label="least squares, 95 %")
ax.set(xlabel="Kp", ylabel="Ki [1/s]", title="Fig 4.x2: rms misfit over (Kp, Ki), SYNTHETIC recording")
ax.legend(fontsize=8)
figures.save_figure(fig, "4.x2", output_dir);

# %% [markdown]
# ## Control signal and current at the chosen gains (Figs 4.20–4.21)
#
# The thesis says the control signal stays within the 30 V supply and the current exceeds the ±10 A dynamic limit for
# about 0.025 s. Both depend on the size of the set-point step, which the thesis does not give, so they are
# `unverifiable`; for the ±2 V square of the synthetic run the linear model gives the figures below, and its control
# signal peaks far beyond 30 V on every edge: the linear model ignores the driver's own saturation and current limit.

# %%
y = driver.simulate(12, 20000, p, t, vref)
dt = t[1] - t[0]
over = np.abs(y[0]) > 10
edges = np.flatnonzero(np.diff(vref) != 0) + 1
per_edge = [over[e : e + int(0.1 / dt)].sum() * dt for e in edges]
L.claim(
    "4.8-current-overrun-time",
    reproduced=float(np.mean(per_edge)),
    expect="unverifiable",
    basis="simulation: the linear driver model (eq 4.33) on the synthetic run's +-2 V square",
    note="depends on the unprinted step size; a 4 V step of the synthetic run keeps |I| > 10 A for "
         f"{np.mean(per_edge) * 1e3:.1f} ms per edge "
    f"(peak {np.abs(y[0]).max():.0f} A) and drives Vt to {np.abs(y[1]).max():.0f} V, beyond the 30 V supply",
)
for number, row, lab in (("4.20", 1, "control signal Vt [V]"), ("4.21", 0, "motor current I [A]")):
    fig, ax = plt.subplots()
    ax.plot(t, y[row])
    if row == 0:
        ax.axhline(10, color="C3", ls="--")
        ax.axhline(-10, color="C3", ls="--")
    ax.set(
        xlim=(0.24, 0.30),
        xlabel="t [s]",
        ylabel=lab,
        title=f"Fig {number}: Kp = 12, Ki = 20000 (model, SYNTHETIC set point)",
    )
    figures.save_figure(fig, number, output_dir)
    plt.close(fig)

# %%
for number, name in (("4.22", "synthetic_tacho_square_20Hz.csv"), ("4.23", "synthetic_tacho_square_30Hz.csv")):
    r = rgo.data.read_csv(rgo.data.path("synthetic", name))
    ys = driver.simulate(12, 20000, p, r.t_s, r.vref_V)[3]
    fig, ax = plt.subplots()
    ax.plot(r.t_s, r.tacho_filtered_V, lw=0.8, label="recording (SYNTHETIC)")
    ax.plot(r.t_s, ys, label=f"model, rms misfit {np.sqrt(np.mean((ys - r.tacho_filtered_V) ** 2)):.3f} V")
    ax.set(
        xlabel="t [s]",
        ylabel="filtered tacho [V]",
        title=figures.consistency(f"Fig {number}: {name.split('_')[-1][:-4]} square wave, Kp = 12, Ki = 20000",
                                  "the model drawn"),
    )
    ax.legend(loc="lower right")
    figures.save_figure(fig, number, output_dir)
    plt.close(fig)

# %% [markdown]
# ## §4.9 — the model with gearbox (eq 4.33) and its discretisation (eq 4.34–4.36)
#
# With the gearbox's J_eq and B_eq and K_P = 12, K_I = 20000, eq 4.33 has −76.4 − 2000 K_P H3 = −405.2, 2000 K_I = 40·10⁶
# and 2000 K_P = 24000. The text says the model "has to be discretized at 10 ms" and writes the discretisation as a
# truncated power series (eq 4.36). Neither produced the printed A_d and B_d. They are, to every printed digit, the
# **exact zero-order hold at T = 0.04 s** (scipy's `cont2discrete`, i.e. `expm`) of eq 4.33 **as printed**, with its
# rounded −7.811 and 4494.028: with the unrounded B_eq/J_eq the fourth decimals of A_d[0][2] and A_d[1][2] move. At 10 ms
# the exact A_d is quite different, and the four-term series of eq 4.36 diverges (‖AT‖ ≫ 1). The text also calls the
# state X = [I W]ᵀ, but A_d is 3 × 3: the integrator state Z is in it. The printed poles are the eigenvalues of A_d; the
# printed zeros [−0.0086, 0] are those of the transfer function to Z; and no output of the model has a DC gain of 0.90
# (W/V_ref is 1/H3 = 73.0, H3·W/V_ref is 1).

# %%
pg = driver.MotorParameters.thesis(gearbox=True)
A, B = driver.closed_loop_matrices(12, 20000, pg, with_filter=False)
L.claim("4.9-A12-loaded", reproduced=A[0, 1])
L.claim("4.9-A13-loaded", reproduced=A[0, 2])
L.claim("4.9-B1-loaded", reproduced=B[0, 0]);

# %% [markdown]
# The printed A_d and B_d of eq 4.36 against the candidates: the exact zero-order hold of eq 4.33 as printed, at 0.04 s and at 10 ms, and the truncated series of eq 4.36 at 10 ms:

# %%
A_printed = A.copy()
A_printed[1, 0], A_printed[1, 1] = rgo.data.printed("4.9-A21"), rgo.data.printed("4.9-A22")
Ad, Bd = driver.discretise(A_printed, B, 0.04)
Ad_fit, _ = driver.discretise(A, B, 0.04)
Ad_10ms, _ = driver.discretise(A_printed, B, 0.01)
Ad_series, _ = driver.series_discretise(A_printed, B, 0.01)
e436 = rgo.data.thesis_table("eq_4_36")
for _, r in e436[e436.matrix.isin(["Ad", "Bd"])].iterrows():
    i, j = int(r.row), int(r.col)
    mine = (Ad if r.matrix == "Ad" else Bd)[i, j]
    L.claim(
        f"4.9-{r.matrix}{i}{j}",
        thesis=rgo.data.cell("eq_4_36", "value", matrix=r.matrix, row=i, col=j),
        reproduced=mine,
        note="exact ZOH at Ts = 0.04 s of eq 4.33 as printed (not 10 ms, not the series of eq 4.36)",
    )
pd.DataFrame(
    {
        "printed A_d row 0": e436.value[:3].values,
        "ZOH 0.04 s, printed A": Ad[0],
        "ZOH 0.04 s, unrounded Beq/Jeq": Ad_fit[0],
        "ZOH 10 ms": Ad_10ms[0],
        "eq 4.36 series, 10 ms": Ad_series[0],
    }
)

# %%
import control

poles = np.sort_complex(np.linalg.eigvals(Ad))
pc = poles[np.abs(poles.imag) > 0]
for k, z in enumerate(sorted(pc, key=lambda z: -z.imag)):
    L.claim(f"4.9-pole{k}-re", thesis=rgo.data.cell("eq_4_36", "value", matrix="pole_re", row=k), reproduced=z.real)
    L.claim(f"4.9-pole{k}-im", thesis=rgo.data.cell("eq_4_36", "value", matrix="pole_im", row=k), reproduced=z.imag)
L.claim(
    "4.9-pole2-re",
    thesis=rgo.data.cell("eq_4_36", "value", matrix="pole_re", row=2),
    reproduced=poles[np.abs(poles.imag) == 0][0].real,
)
to_Z = control.ss(Ad, Bd, [[0, 0, 1]], 0, 0.04)
zeros = sorted(np.real(to_Z.zeros()))
for k, z in enumerate(zeros):
    L.claim(
        f"4.9-zero{k}",
        thesis=rgo.data.cell("eq_4_36", "value", matrix="zero", row=k),
        reproduced=z,
        note="the zeros of the transfer function from Vref to the integrator state Z",
    )
gains = {
    name: float(control.ss(Ad, Bd, [c], 0, 0.04).dcgain())
    for name, c in (
        ("I", [1, 0, 0]),
        ("W", [0, 1, 0]),
        ("Z", [0, 0, 1]),
        ("H3 W", [0, pg.H3, 0]),
        ("Kt W", [0, pg.Kt, 0]),
    )
}
L.claim(
    "4.9-dc-gain",
    reproduced=gains["H3 W"],
    spread=0.0,  # the integral action makes H3 W's DC gain exactly 1, whatever the printed gains
    expect="discrepancy", cause="unknown",
    note="no output gives 0.90: DC gains to " + ", ".join(f"{k} {v:.4g}" for k, v in gains.items())
    + " (H3 W is exactly 1 by the integral action: no rounding moves it)",
)
gains

# %% [markdown]
# ## Fig 4.24 — theoretical model against the recording
#
# The thesis found its theoretical model too fast in places (a larger velocity between 0.3–0.7 s and 1–1.5 s). The
# synthetic gearbox recording was generated from that same model, so here the comparison only shows the noise; the
# thesis's observation about its real data cannot be checked.

# %%
r = rgo.data.read_csv(rgo.data.path("synthetic", "synthetic_tacho_gearbox_2Hz.csv"))
ys = driver.simulate(12, 20000, pg, r.t_s, r.vref_V)
fig, ax = plt.subplots()
ax.plot(r.t_s, r.tacho_filtered_V / pg.Kt, lw=0.8, label="recording (SYNTHETIC), K_t y")
ax.plot(r.t_s, ys[2], label="theoretical model (eq 4.33), W")
ax.set(xlabel="t [s]", ylabel="speed [rad/s]",
       title=figures.consistency("Fig 4.24: motor + gearbox, model against recording", "the model drawn"))
ax.legend(loc="lower right")
figures.save_figure(fig, "4.24", output_dir)
L.save()
L.table().status.value_counts()
