# %% [markdown]
# # Chapter 7b — the closed-loop experiments, replayed in simulation
#
# Replays **§7.4–7.8**: the orthosis tracking filtered square and sine waves (Figs 7.11–7.18), the controller orders
# compared on one reference (Figs 7.19–7.34), both legs in antiphase (§7.7) and the loaded plants of models 4 and 5 under
# the controller designed on model 1 (§7.8). The experiments themselves cannot be recomputed: **every trace here is a
# SIMULATION**, through `rgo.sim.realtime_loop`, a port of the Appendix A C loop (h = ΣG, the integrator u += w, the
# ±10 V clamp, 40 ms sampling, the reference generator and its u2 = 0.5u2 + 0.5ref filter, 12-bit A/D and D/A), closed
# around model 1 and around `rgo.sim.FrictionLeg`, model 1 with Coulomb friction, stiction, saturation and pot noise.
#
# Reading the printed C code also turned up what the figures cannot show: the square-wave lines read
# `if(ref1>0) refl=4; if(ref1<=0) ref1=-4;`, so as printed the "square" is the positive half of the sine and −4 V
# (`kind="as_printed"` reproduces it); the D/A routine writes `output_voltage * 2048/−10 + 2048`, an inverted output
# that the hardware must have inverted back; and the OCR has merged `u1` and `ul` in the integrator line.
#
# What you may change, in the parameters cell below: `seed`, `duration_s`, `sine_amplitude_V`, `square_amplitude_V`
# and `frequencies_Hz` (the replayed runs), and `coulomb_V`, `stiction_V` and `noise_V` (the simulated rig's friction
# and noise). A run with values other than the thesis's is marked VARIANT at the top and wherever its numbers appear;
# its claims are reported beside the printed numbers, not enforced.

# %% tags=["parameters"]
output_dir = "../build"  # the thesis build folder
seed = 3  # the workbook's fixed seed
duration_s = 60.0  # §7.4 (60 s runs)
sine_amplitude_V = 2.0  # the workbook's choice
square_amplitude_V = 4.0  # the workbook's choice
coulomb_V = 0.15  # the workbook's choice
stiction_V = 0.4  # the workbook's choice
noise_V = 0.002  # the workbook's choice
frequencies_Hz = [0.04, 0.13, 0.25, 0.33]  # Figs 7.11-7.18

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import rgo
from rgo import robust, sim
from rgo.workbook import figures, notebook

run = notebook.start("07b_closed_loop_replay", globals())  # checks every parameter; a thesis run or a variant
output_dir = run.output_dir
L = run.ledger(chapter=7)

# %% [markdown]
# The thesis's design (Chapter 6, as Chapter 7a selects it), model 1 as the plant, the friction leg built on it, and a first check: with ideal converters and no friction the port of the C loop must give the linear closed loop:

# %%
Ai, B, T, C = robust.thesis_design()
A1, B1 = rgo.data.orthosis_model(1)
n = int(round(duration_s / sim.TS))
selected = "np6"  # "7 above the minimal order" (Chapter 7a)
orders = {"minimal": "min", "2+minimal": "np1", "4+minimal": "np3", "selected (7+)": "np6"}
leg = lambda **kw: sim.FrictionLeg(A1, B1, coulomb_V=coulomb_V, stiction_V=stiction_V, noise_V=noise_V, seed=seed, **kw)
ref0 = sim.reference(n, "sine", 0.13, sine_amplitude_V)
check = sim.realtime_loop(sim.ARXPlant(A1, B1), *C[selected][:2], ref0, adc_bits=None, dac_bits=None)
print(
    f"port against the linear closed loop of Chapter 6 (no saturation, ideal converters): "
    f"max difference {np.abs(check.y - sim.linear_response(A1, B1, *C[selected][:2], ref0)).max():.1e} V"
)

# %% [markdown]
# ## Figs 7.11–7.18 — filtered square and sine waves with the selected controller
#
# Each figure: (a) the reference and the output on model 1 and on the friction leg, (b) the control effort.

# %%
rows, fig_no = [], 11
for kind, amp in (("square", square_amplitude_V), ("sine", sine_amplitude_V)):
    for f in frequencies_Hz:
        ref = sim.reference(n, kind, f, amp)
        lin = sim.realtime_loop(sim.ARXPlant(A1, B1), *C[selected][:2], ref)
        fr = sim.realtime_loop(leg(), *C[selected][:2], ref)
        fig = figures.replay_figure(
            ref, {"model 1": lin, "friction leg": fr}, f"Fig 7.{fig_no}: filtered {f:g} Hz {kind} wave (SIMULATION)"
        )
        figures.save_figure(fig, f"7.{fig_no}", output_dir)
        plt.close(fig)
        for plant, r in (("model 1", lin), ("friction leg", fr)):
            rows.append(
                {
                    "figure [-]": f"7.{fig_no}",
                    "reference [-]": f"{kind} {f:g} Hz",
                    "plant [-]": plant,
                    "tracking rms [V]": r.tracking_rms,
                    "max |u| [V]": np.abs(r.u).max(),
                    "u peak to peak [V]": np.ptp(r.u),
                }
            )
        fig_no += 1
runs = pd.DataFrame(rows)
figures.save_table(runs, "7.x3", output_dir);

# %% [markdown]
# §7.4 reports the control effort it measured on the orthosis; the replay's, for comparison:

# %%
sq = runs[runs["reference [-]"].str.startswith("square") & (runs["plant [-]"] == "model 1")]["max |u| [V]"]
L.claim(
    "7.4-control-effort",
    reproduced=float(sq.iloc[0]),
    expect="unverifiable",
    basis="simulation: the Appendix A loop replayed on model 1 (reconstructed) and on the friction leg",
    note=f"a measured effort; replayed on model 1 with a +-{square_amplitude_V:g} V square the effort peaks at "
    f"{sq.min():.2f}-{sq.max():.2f} V, on the friction leg "
    f"{runs[runs['plant [-]'] == 'friction leg']['max |u| [V]'].max():.2f} V at most "
    "(the printed reference amplitudes are not given)",
);

# %% [markdown]
# ## What makes the leg "stick near the peaks"?
#
# The thesis sees the response stick wherever the reference decelerates (the peaks of the sine, the filtered ends of the
# square) and blames misalignment. The slow 0.04 Hz sine is replayed with the friction features switched on one at a
# time. The measure is the share of the samples near the reference's peaks (where it moves at under a fifth of its
# largest speed) at which stiction holds the leg (the plant's own record, so that neither a 12-bit step nor noise can
# pass for a standstill), and the tracking error there.

# %%
ref = sim.reference(n, "sine", 0.04, sine_amplitude_V)
dref = np.abs(np.gradient(ref))
near_peak = dref < 0.2 * dref.max()
variants = {
    "linear model 1": sim.ARXPlant(A1, B1),
    "Coulomb only": sim.FrictionLeg(A1, B1, coulomb_V=coulomb_V, stiction_V=0.0),
    "stiction only": sim.FrictionLeg(A1, B1, coulomb_V=0.0, stiction_V=stiction_V),
    "Coulomb + stiction": sim.FrictionLeg(A1, B1, coulomb_V=coulomb_V, stiction_V=stiction_V),
    "+ saturation at 1 V": sim.FrictionLeg(A1, B1, coulomb_V=coulomb_V, stiction_V=stiction_V, u_max=1.0),
    "+ pot noise": leg(),
}
stick_rows, traces = [], {}
for name, plant in variants.items():
    r = sim.realtime_loop(plant, *C[selected][:2], ref)
    still = np.asarray(
        getattr(plant, "held", np.zeros(n, dtype=bool)), dtype=bool
    )  # the plant's own record of being held
    traces[name] = r
    stick_rows.append(
        {
            "plant [-]": name,
            "stuck near peaks [%]": 100 * np.mean(still[near_peak]),
            "stuck elsewhere [%]": 100 * np.mean(still[~near_peak]),
            "error near peaks rms [V]": float(np.sqrt(np.mean((r.y - ref)[near_peak] ** 2))),
            "effort total variation [V]": r.effort_total_variation,
        }
    )
sticking = pd.DataFrame(stick_rows)
figures.save_table(sticking, "7.x4", output_dir);

# %% [markdown]
# Fig 7.x1 shows the leg's output for each kind of friction:

# %%
fig, ax = plt.subplots()
win = (traces["linear model 1"].t > 5) & (traces["linear model 1"].t < 30)
ax.plot(traces["linear model 1"].t[win], ref[win], "k", lw=0.8, label="reference")
for name in ("linear model 1", "Coulomb only", "stiction only", "Coulomb + stiction"):
    ax.plot(traces[name].t[win], traces[name].y[win], lw=0.9, label=name)
ax.set(
    xlabel="t [s]", ylabel="pot [V]", title="Fig 7.x1: which friction makes the leg stick near the peaks (SIMULATION)"
)
ax.legend(fontsize=7)
figures.save_figure(fig, "7.x1", output_dir)
sticking

# %% [markdown]
# Only stiction makes the leg stand still: with Coulomb friction alone it is never held (it lags, and the controller's
# integrator makes up the lost drive), and saturation and pot noise change nothing here. With stiction, the slow sine
# becomes stick–slip motion, held somewhat more often near the peaks, where the drive the controller asks for is
# smallest; there the integrator must wind the drive up past the breakaway level before the leg jumps, and without
# Coulomb friction to absorb the release the jump overshoots (the largest error near the peaks). That is the
# stick–overshoot–correct pattern of §7.4–7.6: it points to static friction in the mechanism, as the thesis's
# "misalignment" does, not to the controller.
#
# ## Figs 7.19–7.34 — the controller orders on one reference
#
# The same filtered square and sine (0.13 Hz) on the friction leg with the minimal-order, 2+, 4+ and the selected
# controller. The thesis says the effort becomes "much smoother" with the order; the total variation Σ|Δu| and the rms of
# u make that a number.

# %%
cmp_rows = []
nums = {"square": (19, 23), "sine": (27, 31)}
for kind, amp in (("square", square_amplitude_V), ("sine", sine_amplitude_V)):
    ref, figs = sim.reference(n, kind, 0.13, amp), {}
    for k, (label, name) in enumerate(orders.items()):
        r = sim.realtime_loop(leg(), *C[name][:2], ref)
        rl = sim.realtime_loop(sim.ARXPlant(A1, B1), *C[name][:2], ref)
        cmp_rows.append(
            {
                "reference [-]": f"{kind} 0.13 Hz",
                "controller [-]": label,
                "tracking rms [V]": r.tracking_rms,
                "effort rms [V]": r.effort_rms,
                "effort total variation [V]": r.effort_total_variation,
                "effort total variation, model 1 [V]": rl.effort_total_variation,
            }
        )
        for number, series, lab, behind in (
            (nums[kind][0] + k, r.y, "pot [V]", ref),
            (nums[kind][1] + k, r.u, "control effort [V]", None),
        ):
            figs[number] = figures.trace_figure(
                r.t,
                series,
                label,
                lab,
                f"Fig 7.{number}: {label} controller, {kind} (SIMULATION, friction leg)",
                ref=behind,
            )
    for number in sorted(figs):  # the thesis's order: the four responses, then the four efforts
        figures.save_figure(figs[number], f"7.{number}", output_dir)
        plt.close(figs[number])
orders_table = pd.DataFrame(cmp_rows)
figures.save_table(orders_table, "7.x5", output_dir);

# %% [markdown]
# ## §7.7–7.8 — both legs in antiphase, and the loaded plants
#
# The right leg follows −u2; with the same plant on both sides the two legs are mirror images (Fig 7.x2). With a
# volunteer the plant changes: models 4 and 5 of Table 5.3 (5 with its corrected a₂) stand for the loaded orthosis,
# under the controller designed on model 1.

# %%
ref = sim.reference(n, "square", 0.13, square_amplitude_V)
left = sim.realtime_loop(leg(), *C[selected][:2], ref)
right = sim.realtime_loop(
    sim.FrictionLeg(A1, B1, coulomb_V=coulomb_V, stiction_V=stiction_V, noise_V=noise_V, seed=seed + 1),
    *C[selected][:2],
    -ref,
)
fig, ax = plt.subplots()
ax.plot(left.t, left.y, label="left leg")
ax.plot(right.t, right.y, label="right leg")
ax.plot(left.t, ref, "k", lw=0.6, label="left reference")
ax.set(xlabel="t [s]", ylabel="pot [V]", title="Fig 7.x2: both legs in antiphase (SIMULATION)")
ax.legend(fontsize=7)
figures.save_figure(fig, "7.x2", output_dir)
print(
    f"antiphase: left + right outputs differ from a mirror image by {np.abs(left.y + right.y).max():.3f} V at most "
    "(noise, stiction)"
)

# %% [markdown]
# The loaded models of Table 5.3 (experiments 4 and 5, with a volunteer) as the true plant under the selected controller:

# %%
loaded = []
for exp in (1, 4, 5):
    A_t, B_t = rgo.data.orthosis_model(exp)
    r = sim.realtime_loop(
        sim.FrictionLeg(A_t, B_t, coulomb_V=coulomb_V, stiction_V=stiction_V, noise_V=noise_V, seed=seed),
        *C[selected][:2],
        ref,
    )
    loaded.append(
        {
            "plant [-]": f"model {exp}" + (" (loaded)" if exp > 1 else ""),
            "tracking rms [V]": r.tracking_rms,
            "max |u| [V]": np.abs(r.u).max(),
            "closed-loop max |root| [-]": robust.max_root_magnitude(A_t, B_t, *C[selected][:2]),
        }
    )
L.save()
pd.DataFrame(loaded)
