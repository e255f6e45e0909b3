# %% [markdown]
# # Chapter 7a — robustness: Bode, Nyquist, margins, noise and modelling errors
#
# Reproduces **§7.1–7.3**: the loop gain B̂G/(ÂF) of each controller of Chapter 6 (integrator included), its Bode plots
# (Figs 7.1–7.2), |G| per order (Fig 7.3), Nyquist plots (Figs 7.4–7.6); **Table 7.1** (gain and phase margins with
# their frequencies) beside *every* crossing of each loop (`rgo.robust.margins`, each crossing checked on the loop
# itself); beyond the thesis, the modulus margin 1/‖S‖∞, the delay margin and the Nyquist count; noise transmission e → u and e → y (Figs 7.7–7.9, with
# the 5 mV quantisation case); the sufficient condition of eq 6.23 with the other models of Table 5.3 as the true
# plant (Fig 7.10) and the exact answer, the largest closed-loop root of every model under every controller; and a Monte
# Carlo study of plants drawn from the identification's parameter covariance.
#
# The controllers are those of the Chapter 6 notebook (`rgo.robust.thesis_design()`: model 1 as reconstructed there,
# which prints as Table 5.3 and reproduces Tables 6.1–6.3). The thesis counts orders "above the minimum": the degree of
# F and G grows by n_p + 1, so "2 above" is n_p = 1 and the selected "7 above" is **n_p = 6**, which the margins confirm.
#
# What you may change, in the parameters cell below: `seed` and `monte_carlo_plants` (the Monte Carlo's draws),
# `covariance_scales` (how far the plants stray from the model) and `quantisation_noise_V` (the noise of §7.2). A run
# with values other than the thesis's is marked VARIANT at the top and wherever its numbers appear; its claims are
# reported beside the printed numbers, not enforced.

# %% tags=["parameters"]
output_dir = "../build"  # the thesis build folder
seed = 7  # the workbook's fixed seed
monte_carlo_plants = 10000  # the workbook's choice
covariance_scales = [1, 10, 30, 60]  # the workbook's choice
quantisation_noise_V = 0.005  # §7.2 (5 mV)

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import rgo
from rgo import design, ident, poly, robust, rst
from rgo.workbook import figures, ledger, notebook

run = notebook.start("07a_robustness", globals())  # checks every parameter; a thesis run or a variant
output_dir = run.output_dir
L = run.ledger(chapter=7)
L.basis = ledger.BASIS_MODEL_1_REFIT  # the loops are those of the controllers designed on it (Chapter 6)
Ai, B, T, C = robust.thesis_design()
above = {"min": 0, **{f"np{k}": k + 1 for k in range(8)}}  # orders above the minimum
loops = {name: robust.loop(Ai, B, F, G, robust.TS) for name, (F, G, P) in C.items()}
f_Hz = np.logspace(-2, np.log10(12.49), 1500)

# %%
fig1, ax1 = plt.subplots()
fig2, ax2 = plt.subplots()
fig3, ax3 = plt.subplots()
for name, Lg in loops.items():
    resp = robust.frequency_response(Lg, f_Hz)
    lab = "minimal" if name == "min" else f"{above[name]}+min (n_p={name[2:]})"
    ax1.semilogx(f_Hz, 20 * np.log10(np.abs(resp)), lw=0.9, label=lab)
    ax2.semilogx(f_Hz, np.degrees(np.unwrap(np.angle(resp))), lw=0.9, label=lab)
    ax3.semilogx(f_Hz, np.abs(poly.on_unit_circle(C[name][1], 2 * np.pi * f_Hz * robust.TS)), lw=0.9, label=lab)
ax1.set(xlabel="frequency [Hz]", ylabel="|B̂G/ÂF| [dB]", title="Fig 7.1: loop gain per controller order")
ax2.set(xlabel="frequency [Hz]", ylabel="phase [deg]", title="Fig 7.2: phase of the loop gain")
ax3.set(xlabel="frequency [Hz]", ylabel="|G| [-]", yscale="log", title="Fig 7.3: |G| per controller order")
for fig, ax, n in ((fig1, ax1, "7.1"), (fig2, ax2, "7.2"), (fig3, ax3, "7.3")):
    ax.legend(fontsize=7, ncol=2)
    figures.save_figure(fig, n, output_dir)

# %% [markdown]
# §7.1 reads the loop's attenuation at high frequency off Fig 7.1 (about −20 dB at the Nyquist frequency):

# %%
hf = {name: float(20 * np.log10(np.abs(robust.frequency_response(Lg, [12.49]))[0])) for name, Lg in loops.items()}
L.claim(
    "7.1-hf-attenuation-min",
    reproduced=hf["min"],
    abs_tol=10,
    note=f"|L| at the Nyquist frequency: {hf['min']:.1f} dB ('approximately -20 dB')",
)
L.claim(
    "7.1-hf-attenuation-selected",
    reproduced=hf["np6"],
    abs_tol=10,
    note=f"|L| at the Nyquist frequency with n_p = 6: {hf['np6']:.1f} dB (n_p = 7: {hf['np7']:.1f} dB)",
)

# %% [markdown]
# §7.1 also says the loop gain rises a little at low frequency as the order rises; Fig 7.1 above says how it moves at
# 0.01 Hz:

# %%
lf = {name: float(20 * np.log10(np.abs(robust.frequency_response(Lg, [0.01]))[0])) for name, Lg in loops.items()}
L.claim(
    "7.1-lf-gain-trend",
    reproduced=float(np.sign(lf["np6"] - lf["min"])),
    spread=0.0,  # a sign of a 4 dB difference: no rounding of the model's coefficients turns it
    expect="discrepancy",
    cause="unknown",
    note="|L| at 0.01 Hz: " + ", ".join(f"{above[n]} above {v:.1f} dB" if n != "min" else f"minimal {v:.1f} dB"
                                       for n, v in lf.items())
    + ": on the reconstructed model the gain falls as the order rises; the thesis's plant is not printed and its "
    "Fig 7.1 is lost, so why its curves rose is unknown",
);

# %% [markdown]
# ## Table 7.1 — every crossing
#
# The thesis read one gain margin and one phase margin per loop off Figs 7.1–7.2: those of the **first**
# (lowest-frequency) crossings of −180° and of 0 dB. The table below lists every crossing of each loop, found as the
# roots of the loop's crossing conditions on the unit circle and checked on the loop itself (python-control 0.10.2's
# `stability_margins` also lists, for discrete loops, points that are not crossings; `rgo.robust` says which). The
# claims below compare Table 7.1 with the first crossings, the thesis's reading. The smallest margins over all
# crossings, which MATLAB's and Octave's `margin` report, are the columns beside them, with the Nyquist count's verdict;
# the line under the table says whether the two readings differ for any of these loops.

# %%
rows = []
for name, Lg in loops.items():
    m = robust.margins(Lg)
    rows.append(
        {
            "controller [-]": name,
            "above minimum [-]": above[name],
            "gain margin, first crossing [dB]": m["gm_dB"][0],
            "at [Hz]": m["gm_f_Hz"][0],
            "phase margin, first crossing [deg]": m["pm_deg"][0],
            "at  [Hz]": m["pm_f_Hz"][0],
            "smallest gain margin [dB]": m["gain_margin_dB"],
            "smallest phase margin [deg]": m["phase_margin_deg"],
            "modulus margin [-]": m["modulus_margin"],
            "delay margin [s]": m["delay_margin_s"],
            "delay margin [samples]": m["delay_margin_samples"],
            "phase crossings (gain margins) [Hz]": " ".join(f"{f:.2f}" for f in m["gm_f_Hz"]),
            "all gain margins [dB]": " ".join(f"{g:.1f}" for g in m["gm_dB"]),
            "gain crossings (phase margins) [Hz]": " ".join(f"{f:.2f}" for f in m["pm_f_Hz"]),
            "closed loop (Nyquist) [-]": "stable" if m["closed_loop_stable"] else "unstable",
        }
    )

# %% [markdown]
# Table 7.1's margins against the first crossings, order by order:

# %%
margin_table = pd.DataFrame(rows)
by_above = margin_table.set_index("above minimum [-]")
for k in (0, 2, 4, 6, 7):
    r = by_above.loc[k]
    for col, tcol, what in (
        ("gain margin, first crossing [dB]", "gain_margin_dB", "gm"),
        ("at [Hz]", "gm_frequency_Hz", "gm-f"),
        ("phase margin, first crossing [deg]", "phase_margin_deg", "pm"),
        ("at  [Hz]", "pm_frequency_Hz", "pm-f"),
    ):
        th = rgo.data.cell("table_7_1", tcol, extra_order=k)
        read_off = what.endswith("f")
        L.claim(
            f"table-7.1-{k}above-{what}",
            thesis=th,
            reproduced=r[col],
            abs_tol=0.05 if read_off else None,
            rel_tol=None if read_off else 0.005,
            note="the thesis read its margins off the Bode plots of Figs 7.1-7.2 ('working out the margins from these "
                 "two "
            "figures'): frequencies to 0.05 Hz on a log axis, margins to 0.5 %; the first crossing",
        )
figures.save_table(margin_table, "7.1", output_dir)
margin_table[
    [
        "controller [-]",
        "above minimum [-]",
        "gain margin, first crossing [dB]",
        "at [Hz]",
        "phase margin, first crossing [deg]",
        "at  [Hz]",
        "smallest gain margin [dB]",
        "modulus margin [-]",
        "delay margin [samples]",
        "phase crossings (gain margins) [Hz]",
        "all gain margins [dB]",
        "closed loop (Nyquist) [-]",
    ]
]

# %%
differ = margin_table[
    (margin_table["smallest gain margin [dB]"] != margin_table["gain margin, first crossing [dB]"])
    | (margin_table["smallest phase margin [deg]"] != margin_table["phase margin, first crossing [deg]"])
]
print(
    "first crossing = smallest margin for every loop"
    if differ.empty
    else f"the smallest margin is not the first crossing's for: {', '.join(differ['controller [-]'])}"
)


# %% [markdown]
# **In which sense does a higher order improve robustness?** The numbers say: the gain margin falls from 11.7 dB to
# 6.6 dB, the phase margin from 47.7° to 39.7°, and the modulus margin from 0.62 to 0.50 (n_p = 6 is just below the
# usual 0.5; n_p = 7 further below): by every classical margin, robustness *degrades* with order, as the thesis's own
# Fig 7.4 shows. What improves is the high-frequency behaviour: |G| and the loop gain at high frequency fall by some
# 60 dB, so the loop tolerates large high-frequency model errors (eq 6.23) and transmits less noise to u; the delay
# margin also grows slightly (from 3.7 to 4.3 samples, all above the one-sample guidance).
#
# ## Nyquist plots (Figs 7.4–7.6)

# %%
def nyq(ax, names):
    for name in names:
        resp = robust.frequency_response(loops[name], f_Hz[f_Hz > 0.05])
        ax.plot(resp.real, resp.imag, lw=0.9, label=name)
        ax.plot(resp.real, -resp.imag, lw=0.5, ls=":", color=ax.lines[-1].get_color())
    ax.plot(-1, 0, "r+", ms=12)
    ax.add_patch(plt.Circle((-1, 0), 0.5, fill=False, ls="--", color="0.5"))
    ax.set(xlim=(-3, 1.5), ylim=(-2.5, 2.5), aspect="equal", xlabel="Re", ylabel="Im")
    ax.legend(fontsize=7)


for number, names, title in (
    ("7.4", list(loops), "all orders"),
    ("7.5", ["np6"], "the selected controller (n_p = 6)"),
    ("7.6", ["min", "np6"], "minimal order against the selected controller"),
):
    fig, ax = plt.subplots(figsize=(6, 5))
    nyq(ax, names)
    ax.set_title(f"Fig {number}: Nyquist plot, {title} (circle: modulus margin 0.5)")
    figures.save_figure(fig, number, output_dir)
    plt.close(fig)

# %% [markdown]
# ## Noise transmission (Figs 7.7–7.9)
#
# e is the ARX equation error; with the controller F(1 − z⁻¹)u = Hr − Gy, e → u is G/T and e → y is F(1 − z⁻¹)/T.
# Fig 7.9 scales e → y by a 5 mV quantisation-noise amplitude for the selected controller.

# %%
fig7, ax7 = plt.subplots()
fig8, ax8 = plt.subplots()
noise = {}
for name, (F, G, _P) in C.items():
    nr = robust.noise_responses(Ai, B, F, G, f_Hz, robust.TS, integral=True)
    noise[name] = nr
    ax7.semilogx(f_Hz, 20 * np.log10(nr["e->u"]), lw=0.9, label=name)
    ax8.semilogx(f_Hz, 20 * np.log10(nr["e->y"]), lw=0.9, label=name)
ax7.set(xlabel="frequency [Hz]", ylabel="|e -> u| [dB]", title="Fig 7.7: noise to the control signal")
ax8.set(xlabel="frequency [Hz]", ylabel="|e -> y| [dB]", title="Fig 7.8: noise to the output, F(1-z^-1)/T")
ax7.legend(fontsize=7, ncol=3)
ax8.legend(fontsize=7, ncol=3)
figures.save_figure(fig7, "7.7", output_dir)
figures.save_figure(fig8, "7.8", output_dir);

# %% [markdown]
# Fig 7.9 scales the n_p = 6 response from noise to output by the converters' quantisation noise:

# %%
fig9, ax9 = plt.subplots()
ax9.semilogx(f_Hz, 1e3 * quantisation_noise_V * noise["np6"]["e->y"])
ax9.set(
    xlabel="frequency [Hz]",
    ylabel="output amplitude [mV]",
    title=f"Fig 7.9: {1e3 * quantisation_noise_V:g} mV noise to the output, n_p = 6",
)
figures.save_figure(fig9, "7.9", output_dir)
pd.DataFrame(
    {
        name: {
            "peak e->u [dB]": 20 * np.log10(v["e->u"].max()),
            "e->u at Nyquist [dB]": 20 * np.log10(v["e->u"][-1]),
            "peak e->y [-]": v["e->y"].max(),
        }
        for name, v in noise.items()
    }
).T

# %% [markdown]
# ## The sensitivity functions (a course's view, not in the thesis)
#
# A pole-placement course judges the same loops on the sensitivity functions, written here in Åström &
# Wittenmark's letters R u = T r − S y, with R = F(1 − z⁻¹), S = G and P = A R + B S (`rgo.rst`; Landau & Zito
# swap R and S): the output sensitivity |d → y| = |A R / P| (1 / the modulus margin at its peak; Landau's S_yp),
# the complementary sensitivity |n → y| = |B S / P| (S_yb), the input sensitivity |d → u| = |A S / P| (S_up) and
# the equation error to the input |e → u| = |S / P| (Fig 7.7's). Dashed: the template of a modulus margin of 0.5;
# dotted: the delay-margin templates of one sample, on |n → y| a sufficient condition, on |d → y| the band it
# implies (necessary, not sufficient).

# %%
K_rst = {name: rst.from_fg(Ai, B, F, G, robust.TS, P) for name, (F, G, P) in C.items() if name in ("min", "np6")}
fig_s = rst.sensitivity_figure(K_rst, f_Hz)
fig_s.suptitle("Fig 7.x3: sensitivity functions, minimal order and n_p = 6 (not in the thesis)", fontsize=10)
figures.save_figure(fig_s, "7.x3", output_dir)
plt.close(fig_s)
peaks = {name: {f"peak {k} [dB]": 20 * np.log10(v[0]) for k, v in K.peaks().items()} for name, K in K_rst.items()}
pd.DataFrame(peaks).T

# %% [markdown]
# §7.1–7.2 say in words what Figs 7.4–7.8 show: each statement, as a sign, against the curves above (the minimal
# order against the selected controller, n_p = 6):

# %%
mm = {name: robust.margins(loops[name])["modulus_margin"] for name in ("min", "np6")}
at3 = {name: abs(1 + robust.frequency_response(loops[name], [3.0])[0]) for name in ("min", "np6")}
u_dB = {name: 20 * np.log10(noise[name]["e->u"]) for name in ("min", "np6")}
peak_y = {name: noise[name]["e->y"].max() for name in ("min", "np6")}
L.claim("7.1-modulus-trend", reproduced=float(np.sign(mm["np6"] - mm["min"])),
        note=f"modulus margin {mm['min']:.3f} (minimal) against {mm['np6']:.3f} (n_p = 6)")
L.claim("7.1-stability-3Hz", reproduced=float(np.sign(at3["np6"] - at3["min"])),
        note=f"|1 + L| at 3.0 Hz: {at3['min']:.3f} (minimal) against {at3['np6']:.3f} (n_p = 6)")
L.claim("7.2-noise-u-min", reproduced=float(np.sign(u_dB["min"].min())),
        note=f"|e -> u| of the minimal order is {u_dB['min'].min():.1f} dB at its smallest, on 0.01-12.49 Hz")
L.claim("7.2-noise-u-hf", reproduced=float(np.sign(u_dB["np6"][-1])),
        note=f"|e -> u| at 12.49 Hz: {u_dB['np6'][-1]:.1f} dB with n_p = 6 ({u_dB['min'][-1]:.1f} dB minimal)")
L.claim("7.2-noise-y-trend", reproduced=float(np.sign(peak_y["np6"] - peak_y["min"])),
        note=f"peak |e -> y|: {peak_y['min']:.2f} (minimal) against {peak_y['np6']:.2f} (n_p = 6)");

# %% [markdown]
# ## Modelling errors (§7.3, Fig 7.10) and the exact answer
#
# The thesis plots eq 6.23 for "one of the models derived for the Orthosis during identification... not used anywhere
# else", and reads that it fails between about 0.8 and 1.7 Hz for the selected controller. That model is not printed, so
# each of the other models of Table 5.3 (model 5 with its corrected a₂) is taken in turn as the true plant; the band
# edges the thesis quotes are therefore `unverifiable`, with the bands each printed model gives in the note. Then the
# exact answer: the largest closed-loop root of each model under each controller.

# %%
bands, fig10 = {}, plt.figure()
ax10 = fig10.gca()
for exp in (2, 3, 4, 5):
    A_t, B_t = rgo.data.orthosis_model(exp)
    w, lhs, rhs = design.mismatch_condition(Ai, B, design.with_integrator(A_t), B_t, C["np6"][1], T)
    f = w / (2 * np.pi * robust.TS)
    fail = f[(lhs >= rhs) & (f > 0)]
    bands[exp] = (fail.min(), fail.max()) if fail.size else (np.nan, np.nan)
    ax10.semilogy(f, rhs, lw=0.9, label=f"|T/Â| / |B/A - B̂/Â|, model {exp}")
ax10.semilogy(f, np.abs(poly.on_unit_circle(C["min"][1], w)), "g", label="|G| minimal order")
ax10.semilogy(f, lhs, "r", label="|G| n_p = 6")
ax10.set(xlabel="frequency [Hz]", ylabel="[-]", title="Fig 7.10: eq 6.23 with models 2-5 as the true plant")
ax10.legend(fontsize=7)
figures.save_figure(fig10, "7.10", output_dir);

# %% [markdown]
# Where eq 6.23 fails for each model, against the band §7.3 gives for its own plant:

# %%
txt = "; ".join(
    f"model {k}: {lo:.2f}-{hi:.2f} Hz" if np.isfinite(lo) else f"model {k}: holds everywhere"
    for k, (lo, hi) in bands.items()
)
L.claim(
    "7.3-band-low",
    expect="unverifiable",
    note=f"the thesis's plant is not printed; with n_p = 6 eq 6.23 fails on {txt}",
)
L.claim(
    "7.3-band-high",
    expect="unverifiable",
    note=f"the thesis's plant is not printed; with n_p = 6 eq 6.23 fails on {txt}",
);

# %% [markdown]
# Eq 6.23 is sufficient, not necessary. Exactly: the largest closed-loop root of each controller with each Table 5.3 model as the true plant:

# %%
roots_table = pd.DataFrame(
    {
        name: {f"model {exp}": robust.max_root_magnitude(*rgo.data.orthosis_model(exp), F, G) for exp in range(1, 6)}
        for name, (F, G, P) in C.items()
    }
)
roots_table.index.name = "true plant"
figures.save_table(
    roots_table.reset_index().rename(
        columns={"true plant": "true plant [-]", **{c: f"{c} max |root| [-]" for c in roots_table.columns}}
    ),
    "7.x1",
    output_dir,
)
roots_table.round(4)

# %% [markdown]
# ## Monte Carlo: plants from the identification's parameter covariance
#
# Model 1 as identified from the (SYNTHETIC) experiment 1 of Chapter 5, with its parameter covariance; 10,000 plants
# drawn from N(θ, cov), and for each controller the fraction whose closed loop is stable (all roots inside the unit
# circle), computed on a stack of companion matrices with one batched `eigvals` per controller (`make bench` times it).
# Since the covariance is that of a synthetic experiment, the fractions show the method and the ordering of the
# controllers, not the thesis's real uncertainty; the standard errors are also scaled up (×10, ×30, ×60) to find where
# plants start to fail and which orders fail first.

# %%
d = rgo.data.read_csv(rgo.data.path("synthetic", "synthetic_orthosis_exp1.csv"))
m1 = ident.arx(d.u_V, d.y_V, 4, 4, 2, robust.TS)
theta = np.r_[m1.A[1:], m1.B[2:]]
studies = []
for scale in covariance_scales:
    mc = robust.monte_carlo(theta, m1.cov * scale**2, C, n=monte_carlo_plants, seed=seed, na=m1.na, nk=m1.nk,
                            integral=True)
    studies.append(mc.assign(**{"standard errors x": scale}))
mc = pd.concat(studies, ignore_index=True)
stable = mc.pivot(index="controller", columns="standard errors x", values="stable_fraction").loc[list(C)]
figures.save_table(
    stable.reset_index().rename(
        columns={"controller": "controller [-]", **{s: f"stable fraction, se x {s:g} [-]" for s in covariance_scales}}
    ),
    "7.x2",
    output_dir,
)
L.save()
stable
