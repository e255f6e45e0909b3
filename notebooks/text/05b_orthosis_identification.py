# %% [markdown]
# # Chapter 5b — identification of the orthosis
#
# Reproduces **§5.5–5.8** (and the sampling-time story of **§5.1.2**): the five ARX(4,4,2) models of Table 5.3 at
# Ts = 0.04 s; Tables 5.4 and 5.5 (zero and pole magnitudes, DC gains) recomputed from the printed coefficients, with what
# rounding to four decimals can and cannot explain, and a stability check of every printed model; the frequency responses
# of Figs 5.12–5.16 and the "crossover near 1.2 Hz"; synthetic experiments 1–5 identified back with `rgo.ident.arx`,
# with standard errors; the loss-against-order scan behind na = 4, nb = 4, nk = 2; and the cross-validation of model 1
# on experiments 2–5 (Figs 5.17–5.32).
#
# **The orthosis recordings are SYNTHETIC** (`data/synthetic/synthetic_orthosis_exp*.csv`): PRBS at the printed
# amplitudes (4, 3, 2, 2, 3 V), 40 ms sampling, the printed models as ARX truth with equation noise, except model 5,
# which is unstable as printed and is replaced by the corrected model found below.
#
# What you may change, in the parameters cell below: `seed` (the draws of the rounding and sampling studies),
# `rounding_draws` (the rounding study's draws), `confidence_level` (the residual bands) and `sampling_repeats` (the
# sampling study's repeats). A run with values other than the thesis's is marked VARIANT at the top and wherever its
# numbers appear; its claims are reported beside the printed numbers, not enforced.

# %% tags=["parameters"]
output_dir = "../build"  # the thesis build folder
seed = 5  # the workbook's fixed seed
rounding_draws = 20000  # the workbook's choice
confidence_level = 0.95  # §5.7 (95 % bands)
sampling_repeats = 4  # the workbook's choice

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import rgo
from rgo import ident, poly
from rgo.workbook import figures, ledger, notebook

run = notebook.start("05b_orthosis_identification", globals())  # checks every parameter; a thesis run or a variant
output_dir = run.output_dir
L = run.ledger(chapter=5)
t53, t54, t55 = (rgo.data.thesis_table(n) for n in ("table_5_3", "table_5_4", "table_5_5"))
Ts = 0.04


printed_model = rgo.data.table_5_3_model

# %% [markdown]
# ## Table 5.3 — the five models as the thesis prints them
#
# The coefficients of the five ARX(4,4,2) models, one per experiment, transcribed from Table 5.3 (with its source in
# `data/thesis/table_5_3.csv`); everything below starts from these numbers.

# %%
t53

# %% [markdown]
# Table 5.3 in the ledger: model 1's coefficients against the two other places the thesis prints them (§5.7's transfer
# function in z⁻¹ and in z, which give b₅ and a₅ a fifth decimal: each claim's spread is §5.7's own half unit). Nothing
# else prints models 2–5: their coefficients are `input`s, checked through what is computed from them, the poles, zeros
# and DC gains of Tables 5.4–5.5 below.

# %%
for exp in range(1, 6):
    for c in ("a1", "a2", "a3", "a4", "a5", "b2", "b3", "b4", "b5"):
        th, cid = rgo.data.cell("table_5_3", c, exp=exp), f"table-5.3-model{exp}-{c}"
        if exp == 1 and c != "a1":
            for form, suffix in (("z^-1", ""), ("z", "-z")):
                again = rgo.data.cell("section_5_7_model1", "value", form=form, coefficient=c)
                L.claim(cid + suffix, thesis=th, reproduced=float(again), spread=again.half_ulp,
                        basis=f"printed: §5.7's transfer function of model 1, in {form} ({again.source})")
            continue
        L.claim(cid, thesis=th, expect="input",
                note="A's leading coefficient, 1 by the model's form" if c == "a1" else
                f"nothing else prints it; the poles, zeros and DC gain computed from it are claimed below "
                f"(table-5.5-model{exp}-*, table-5.4-model{exp}-*)")

# %% [markdown]
# ## Tables 5.4–5.5 from Table 5.3, and what rounding can do
#
# For each printed model: the pole and zero magnitudes and the DC gain B(1)/A(1), against the printed ones, and a Monte
# Carlo of the coefficients perturbed within their printed precision (±0.00005) showing the range of the largest pole
# and of the DC gain that rounding alone allows. A(1) is a small difference of numbers near 1 (0.0073 for model 1), so
# the DC gain is very sensitive to rounding. Then a search over single-digit typos for the models whose printed poles
# do not follow.

# %%
rows, rng_rows, studies = [], [], {}
for exp in range(1, 6):
    A, B = printed_model(exp)
    g = poly.to_tf(B, A, Ts)
    rs = ident.rounding_study(A, B, n=rounding_draws, seed=seed + exp)
    studies[exp] = rs
    p_pr = np.sort(t55[t55.exp == exp].pole_magnitude.to_numpy())[::-1]
    rng_rows.append(
        {
            "model [-]": exp,
            "A(1) [-]": A.sum(),
            "max pole [-]": np.abs(g.poles()).max(),
            "max pole, rounding range [-]": f"{rs.max_pole.min():.4f}-{rs.max_pole.max():.4f}",
            "printed max pole [-]": p_pr[0],
            "stable [-]": bool(np.abs(g.poles()).max() < 1),
            "DC gain [-]": ident.dc_gain(A, B),
            "DC gain, rounding 1-99 % [-]": f"{rs.dc_gain.quantile(0.01):.2f} to {rs.dc_gain.quantile(0.99):.2f}",
            "printed DC gain [-]": t55[t55.exp == exp].dc_gain.iloc[0],
            "unstable under rounding [%]": 100 * (rs.max_pole >= 1).mean(),
        }
    )
rounding = pd.DataFrame(rng_rows)
figures.save_table(rounding, "5.x1", output_dir);

# %%
typos = {}
for exp in (1, 3, 5):
    A, B = printed_model(exp)
    pm = t55[(t55.exp == exp) & (t55.pole_magnitude > 0)].pole_magnitude.to_numpy()
    typos[exp] = ident.typo_candidates(A, B, pm, t55[t55.exp == exp].dc_gain.iloc[0], top=3)
# model 5: tune the implicated coefficient to the printed poles
A5, B5 = printed_model(5)
best = typos[5].iloc[1]
grid = np.round(best.edited + np.arange(-3, 4) * 1e-4, 4)
target = np.sort(t55[(t55.exp == 5) & (t55.pole_magnitude > 0)].pole_magnitude.to_numpy())[::-1]
miss = [np.abs(np.sort(np.abs(np.roots(np.r_[1, a, A5[2:]])))[::-1] - target).max() for a in grid]
a2_fixed = float(grid[int(np.argmin(miss))])
print(
    f"model 5: best single edit {best.edit} of {best.coefficient}; a2 = {a2_fixed} reproduces the printed poles to "
    f"{min(miss):.1e}"
)
pd.concat(
    {
        f"model {k}": v[["edit", "coefficient", "printed", "edited", "max_pole", "dc_gain", "mismatch"]]
        for k, v in typos.items()
    }
)

# %% [markdown]
# The findings, which the claims below record:
#
# - **Model 5 is unstable as printed** (a pole at 1.0056; A(1) < 0, so its DC gain is negative), whatever rounding did.
#   The typo search implicates a₂: the best single edit swaps two digits (−1.0412 → −1.0142), and tuning a₂ to the
#   printed poles gives −1.0143 ± 0.0001, with which the poles are exactly the printed 0.9793, 0.3943, 0.3943, 0.2535 and
#   the DC gain 11.98 against the printed 11.97. So Table 5.3 misprints a₂ of model 5; Table 5.5 was computed from the
#   right model.
# - **Model 3's** printed poles, zeros and DC gain belong to another model than its Table 5.3 row: no single-digit
#   typo reconciles them (the best edit still misses the poles), so Table 5.5 column 3 and Table 5.3 row 3 do not agree.
# - **DC gains**: B(1)/A(1) is sensitive to the rounding (A(1) is below 0.01), and each gain below carries the
#   first-order interval the rounding of the eight printed coefficients allows. Model 4's 47.59 is inside it (though
#   outside the 1–99 % of uniform rounding draws), but the printed 22.30 (model 1) and 23.82 (model 2) are outside:
#   those gains were probably computed from the unrounded models, or from different models.
# - The zeros of models 1, 2 and 4 differ from the printed ones in the third or fourth decimal, beyond the printed
#   precision of the zero but within what four-decimal rounding of the four B coefficients can move them: each
#   magnitude below carries that spread (`rgo.workbook.ledger.input_spread`), and they reproduce.

# %%
known_cause = {3: "unknown", 5: "digit slip"}  # model 3: no typo reconciles it; model 5: a2's digits swapped
# models 3 and 5: one finding each, at its first pole (every pole, zero and DC gain of the model misses for one reason)
known_finding = {3: "table-5.5-model3-pole0", 5: "table-5.5-model5-pole0"}
known = {
    3: "the printed poles, zeros and DC gain of model 3 are not those of its Table 5.3 row; no single-digit typo "
       "reconciles them",
    5: f"model 5 as printed is unstable (a pole at 1.0056); with a2 = {a2_fixed} for the printed -1.0412 (two digits "
       "swapped gives -1.0142) "
    "the printed poles and DC gain follow",
}
# each magnitude's spread from the rounding of the four printed coefficients it is computed from (model 5: its a2 as
# printed, whose typo the note names)
spreads = {}
for exp in range(1, 6):
    a_in = [rgo.data.cell("table_5_3", c, exp=exp) for c in ("a2", "a3", "a4", "a5")]
    b_in = [rgo.data.cell("table_5_3", c, exp=exp) for c in ("b2", "b3", "b4", "b5")]
    spreads[exp] = (
        ledger.input_spread(lambda v: np.sort(np.abs(np.roots(np.r_[1.0, v])))[::-1], a_in),
        ledger.input_spread(lambda v: np.sort(np.abs(np.roots(v)))[::-1], b_in),
        ledger.input_spread(lambda v: v[4:].sum() / (1.0 + v[:4].sum()), a_in + b_in),  # the DC gain B(1)/A(1)
    )

# %%
rows = []
for exp in range(1, 6):
    A, B = printed_model(exp)
    g, rs, dc = poly.to_tf(B, A, Ts), rounding.iloc[exp - 1], ident.dc_gain(A, B)
    poles, zeros = np.sort(np.abs(g.poles()))[::-1], np.sort(np.abs(g.zeros()[np.abs(g.zeros()) > 1e-9]))[::-1]
    p_at = [
        {"exp": exp, "index": i} for i in t55[t55.exp == exp].sort_values("pole_magnitude", ascending=False)["index"]
    ]
    z_at = [
        {"exp": exp, "index": i} for i in t54[t54.exp == exp].sort_values("zero_magnitude", ascending=False)["index"]
    ]
    p_spread, z_spread, dc_spread = spreads[exp]
    for table, column, what, at, values, spread in (
        ("table_5_5", "pole_magnitude", "pole", p_at, poles, p_spread),
        ("table_5_4", "zero_magnitude", "zero", z_at, zeros, z_spread),
    ):
        printed = [rgo.data.cell(table, column, **w) for w in at[: len(values)]]
        spread = np.r_[spread, np.zeros(len(values) - len(spread))]  # the delay's poles at the origin are exact
        L.claim_table(
            table,
            column,
            list(zip(at, values)),
            f"table-{table[6:].replace('_', '.')}-model{exp}-{what}{{k}}",
            spreads=spread,
            discrepancies={
                f"table-{table[6:].replace('_', '.')}-model{exp}-{what}{k}": (
                    known_cause.get(exp, "unknown"),
                    known.get(
                        exp,
                        f"|{what}| = {values[k]:.5f} +- {spread[k]:.2g} from the printed coefficients and their "
                        f"rounding: the printed {th.text} lies outside (cause unknown)",
                    ),
                    known_finding.get(exp, f"table-{table[6:].replace('_', '.')}-model{exp}-{what}{k}"),
                )
                for k, th in enumerate(printed)
                if ledger.outside(values[k], th, spread[k])
            },
        )
    rows.append(
        {
            "model [-]": exp,
            "|poles| [-]": ", ".join(f"{v:.4f}" for v in poles),
            "|zeros| [-]": ", ".join(f"{v:.4f}" for v in zeros),
            "DC gain [-]": dc,
        }
    )

# %% [markdown]
# Each DC gain against the interval the rounding of its model's eight printed coefficients allows:

# %%
for exp in range(1, 6):
    A, B = printed_model(exp)
    dc, rs, dc_spread = ident.dc_gain(A, B), rounding.iloc[exp - 1], spreads[exp][2]
    dc_th = rgo.data.cell("table_5_5", "dc_gain", exp=exp, index=0)
    dc_off = ledger.outside(dc, dc_th, dc_spread)
    L.claim(
        f"table-5.5-model{exp}-dc-gain",
        thesis=dc_th,
        reproduced=dc,
        spread=dc_spread,
        expect="discrepancy" if dc_off else "reproduced",
        cause=known_cause.get(exp, "unknown") if dc_off else None,
        finding=known_finding.get(exp) if dc_off else None,
        note=known.get(
            exp,
            f"B(1)/A(1) = {dc:.2f} +- {dc_spread:.2f} with A(1) = {A.sum():.4f}, from the rounding of the eight "
            f"printed coefficients (first order; the 1-99 % of uniform draws is {rs['DC gain, rounding 1-99 % [-]']})"
            + (f": the printed {float(dc_th):g} lies outside, cause unknown (no single-digit typo of the row explains "
               "it, and the unrounded model is not printed)" if dc_off else f": the printed {float(dc_th):g} is "
               "inside, though outside the 1-99 % of the draws"),
        ),
    )

# %% [markdown]
# §5.7 quotes model 1's DC gain again; then the reproduced Tables 5.4 and 5.5:

# %%
L.claim(
    "5.7-dc-gain-model1",
    reproduced=ident.dc_gain(*printed_model(1)),
    spread=spreads[1][2],
    expect="discrepancy",
    cause="unknown",
    finding="table-5.5-model1-dc-gain",  # the same printed number, printed again: Table 5.5's finding
    note=f"the same number as Table 5.5: B(1)/A(1) of the printed model 1 is 23.99 +- {spreads[1][2]:.2f}",
)
t_5_5 = pd.DataFrame(rows)
figures.save_table(t_5_5, "5.5", output_dir)
figures.save_table(t_5_5[["model [-]", "|zeros| [-]"]], "5.4", output_dir);

# %% [markdown]
# ## Frequency responses (Figs 5.12–5.16) and the crossover near 1.2 Hz
#
# Bode magnitudes of the five models (model 5 with the corrected a₂), through python-control. The thesis reads a
# crossover of about 1.2 Hz for all, with the Nyquist frequency 12.5 Hz and the sampling frequency 25 Hz. The crossover
# is taken here as the frequency where |G| falls through 1 (0 dB).

# %%
f_Hz = np.logspace(-2, np.log10(12.5), 400)
cross = {}
for exp in range(1, 6):
    A, B = rgo.data.orthosis_model(exp)
    mag, cross[exp] = ident.gain_crossing(A, B, Ts, f_Hz)
    fig, ax = plt.subplots()
    ax.semilogx(f_Hz, 20 * np.log10(mag))
    ax.axhline(0, color="0.5", lw=0.8)
    ax.axvline(cross[exp], color="C3", ls="--", label=f"0 dB at {cross[exp]:.2f} Hz")
    ax.set(
        xlabel="frequency [Hz]",
        ylabel="|G| [dB]",
        title=f"Fig 5.{11 + exp}: frequency response of model {exp}" + (" (a2 corrected)" if exp == 5 else ""),
    )
    ax.legend()
    figures.save_figure(fig, f"5.{11 + exp}", output_dir)
    plt.close(fig)

# %% [markdown]
# The crossover the thesis reads (about 1.2 Hz), and the Nyquist and sampling frequencies of §5.13 and §5.1.2:

# %%
L.claim(
    "5.13-crossover",
    reproduced=cross[1],
    rel_tol=0.25,
    note="'approximately': the 0 dB crossings of the five models are "
    + ", ".join(f"{v:.2f}" for v in cross.values())
    + " Hz",
)
L.claim("5.13-nyquist", reproduced=1 / (2 * Ts))
L.claim("5.13-sampling-frequency", reproduced=1 / Ts)
L.claim("5.1.2-sampling-frequency-10ms", reproduced=1 / 0.01)
L.claim("5.1.2-bandwidth-40ms", reproduced=0.1 / Ts)
cross

# %% [markdown]
# ## Synthetic experiments 1–5, identified back (Figs 5.17–5.32)
#
# Each SYNTHETIC experiment is identified with `arx(u, y, 4, 4, 2)`; the recovered coefficients are set against Table 5.3
# (and against the generating model, which for model 5 is the corrected one) with their standard errors. Model 1,
# identified from experiment 1, then predicts experiments 2–5, as the thesis cross-checked it.

# %%
names = ["a2", "a3", "a4", "a5", "b2", "b3", "b4", "b5"]
exps, coef_rows = {}, []
for exp in range(1, 6):
    d = rgo.data.read_csv(rgo.data.path("synthetic", f"synthetic_orthosis_exp{exp}.csv"))
    m = ident.arx(d.u_V, d.y_V, 4, 4, 2, Ts=Ts)
    exps[exp] = (d, m)
    At, Bt = rgo.data.orthosis_model(exp)
    truth = np.r_[At[1:], Bt[2:]]
    r = t53[t53.exp == exp].iloc[0]
    for name, est, se, tv in zip(names, m.theta, m.se, truth):
        coef_rows.append(
            {
                "model [-]": exp,
                "coefficient [-]": name,
                "Table 5.3 [-]": r[name],
                "generating [-]": tv,
                "identified [-]": est,
                "standard error [-]": se,
                "(identified - generating)/se [-]": (est - tv) / se,
            }
        )

# %% [markdown]
# Every identified coefficient must lie within four standard errors of the one that generated its recording:

# %%
coefs = pd.DataFrame(coef_rows)
worst = coefs["(identified - generating)/se [-]"].abs().max()
if worst > 4:
    raise AssertionError(f"an identified coefficient is {worst:.1f} standard errors from the generating value")
figures.save_table(coefs, "5.x2", output_dir)
coefs.pivot(index="coefficient [-]", columns="model [-]", values="(identified - generating)/se [-]").round(2)

# %% [markdown]
# Then each experiment's figures, in the thesis's order: its PRBS input, its data against its own model and model 1,
# and the residual tests of its own model. Experiment 4, run with a volunteer in the orthosis (loaded), has two more:
# its data against model 4 alone (Fig 5.27) with that model's residual tests (Fig 5.28), then against model 4 and
# model 1 (Fig 5.29) with model 1's residual tests (Fig 5.30). Experiment 5's figures stop at the comparison (Fig 5.32).

# %%
m1 = exps[1][1]
plan = {
    1: (17, "input", 18, "both", 19, "own"),
    2: (20, "input", 21, "both", 22, "own"),
    3: (23, "input", 24, "both", 25, "own"),
    4: (26, "input", 27, "alone", 28, "own", 29, "both", 30, "model 1"),
    5: (31, "input", 32, "both"),
}
cv = []
for exp, (d, m) in exps.items():
    own, by1 = m.simulate(d.u_V), m1.simulate(d.u_V)
    cv.append(
        {
            "experiment [-]": exp,
            "own model fit [%]": ident.fit_percent(d.y_V, own),
            "model 1 fit [%]": ident.fit_percent(d.y_V, by1),
        }
    )
    for number, kind in zip(plan[exp][::2], plan[exp][1::2]):
        fig = figures.experiment_figure(kind, f"5.{number}", exp, d, {"own": m, "model 1": m1}, confidence_level)
        figures.save_figure(fig, f"5.{number}", output_dir)
        plt.close(fig)
pd.DataFrame(cv)

# %% [markdown]
# With the printed models as the truth, model 1 predicts experiment 2 well but experiments 3–5 markedly worse than their
# own models do (the fits above). The thesis's statement that model 1 "also managed to capture the behaviour of the
# Orthosis when it was loaded" is therefore not borne out by its own printed models; it may have held for its real
# recordings, which are lost.

# %% [markdown]
# ## Why na = 4, nb = 4, nk = 2: the loss against the number of parameters
#
# As MATLAB's `arxstruc`/`selstruc`: every structure with na, nb in 1…6 and nk in 1…3, estimated on the first half of
# experiment 1 and scored on the second half. The smallest structure within 2 % of the best validation loss is taken.
# Since the synthetic data were generated by an ARX(4,4,2) model this checks the procedure, not the thesis's choice.

# %%
d, _ = exps[1]
half = len(d) // 2
scan = ident.order_scan(
    d.u_V[:half], d.y_V[:half], d.u_V[half:], d.y_V[half:], range(1, 7), range(1, 7), range(1, 4), Ts=Ts
)
chosen = ident.select_structure(scan, tolerance=0.02)
best_per_n = scan.groupby("n_params")[["loss_est", "loss_val"]].min()
fig, ax = plt.subplots()
ax.semilogy(best_per_n.index, best_per_n.loss_est, "o-", label="estimation half")
ax.semilogy(best_per_n.index, best_per_n.loss_val, "s--", label="validation half")
ax.set(
    xlabel="number of parameters na + nb",
    ylabel="loss [V²]",
    title=f"Fig 5.x1: loss against order, experiment 1 (SYNTHETIC); chosen {chosen}",
)
ax.legend()
figures.save_figure(fig, "5.x1", output_dir)
print("chosen (na, nb, nk):", chosen)
scan.head(8)

# %% [markdown]
# ## §5.1.2 — why 10 ms failed and 40 ms worked
#
# The thesis spent two months failing to find a consistent model at 10 ms and succeeded at 40 ms. `rgo.sampling`
# replays the situation: a continuous plant with model 1's poles and a 40 ms delay, the leg's vibration (a lightly
# damped 7 Hz mode shaken by random forces) and pot noise through the 28 Hz filter, sampled at 10 ms and at 40 ms,
# repeated with fresh noise and identified by the order scan each time (all SYNTHETIC, generated on the fly).

# %%
from rgo import sampling

A1t, B1t = rgo.data.orthosis_model(1)
study = sampling.repeat_study(A1t, B1t, repeats=sampling_repeats, seed=seed)
figures.save_table(study, "5.x3", output_dir)
at40 = study[study["Ts [s]"] == 0.04]
print(
    "at 40 ms the scan chose",
    sorted(set(zip(at40["na [-]"], at40["nb [-]"], at40["nk [-]"]))),
    f"; the thesis's (4, 4, 2) has {at40['(4, 4, 2) loss / best loss [-]'].min():.1f}"
    f"-{at40['(4, 4, 2) loss / best loss [-]'].max():.1f} times the best validation loss",
)
L.save()

# %% [markdown]
# In this simulation the 10 ms models are not so much inconsistent from run to run as consistently wrong: the vibration
# is coloured noise inside the band, and least squares, which assumes white equation error, is biased by it (a DC gain
# near 15 instead of 24, simulation fits near 60 %), and the structure runs to the edge of the scanned orders. At 40 ms
# the same experiment gives the right model every time (fits above 95 %): each sample now carries four times the plant's
# motion against the same noise and vibration, which is the "improved signal-to-noise ratio" the thesis credits. The
# run-to-run scatter the thesis describes needs more than this simulation has (a vibration that changes between runs,
# the leg's nonlinearity); the direction of the effect is the same.
#
# **The structure is not the thesis's, and need not be.** At 40 ms the scan picks a larger structure than the thesis's
# ARX(4,4,2) (the line under the table says which, and how much worse (4, 4, 2) does here). The simulated plant is
# not an ARX(4,4,2) model: it is continuous, with model 1's poles, a 40 ms transport delay, the 28 Hz filter and the
# leg's vibration, and its sampled form needs more terms, and one more sample of delay, to reach the floor of the
# loss. What this section reproduces is the contrast between 10 ms and 40 ms, not the thesis's choice of structure,
# which the section "Why na = 4, nb = 4, nk = 2" above checks on recordings generated by the thesis's own models.
