# %% [markdown]
# # Chapter 5a — identification of the motor bench
#
# Reproduces **§5.2–5.4**: the three bench-test ARX models of Table 5.1 (motor + driver + 50:1 gearbox, PRBS of 1, 4
# and 7 V), recomputed into Tables 5.1–5.2 (poles, zeros, DC gains) from their printed coefficients; synthetic PRBS
# experiments identified back with the thesis's structure (na = 1, nb = 2, nk = 1) with the comparison and residual
# plots of Figs 5.1–5.9; and Fig 5.10, the Chapter 4 theoretical model, the identified model and the data on one input.
#
# **The bench recordings are SYNTHETIC** (`data/synthetic/synthetic_bench_test*.csv`): generated from the Chapter 4
# motor + gearbox + PI driver model with output noise, at 10 ms. The output is the filtered speed signal H3·y, whose DC
# gain is 1 by construction; the thesis's output scaling is not stated, so its models' gains cannot be matched.
#
# What you may change, in the parameters cell below: `confidence_level`, the level of the residual tests' bands, and
# `max_lag`, their largest lag. A run with values other than the thesis's is marked VARIANT at the top and wherever
# its numbers appear; its claims are reported beside the printed numbers, not enforced.

# %% tags=["parameters"]
output_dir = "../build"  # the thesis build folder
confidence_level = 0.95  # §5.3 (95 % bands)
max_lag = 25  # Figs 5.4-5.9

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import rgo
from rgo import driver, ident, poly
from rgo.workbook import figures, ledger, notebook

run = notebook.start("05a_bench_identification", globals())  # checks every parameter; a thesis run or a variant
output_dir = run.output_dir
L = run.ledger(chapter=5)
t51 = rgo.data.thesis_table("table_5_1")

# %% [markdown]
# ## Tables 5.1–5.2 from the printed coefficients
#
# Each model is B(z⁻¹)/A(z⁻¹) with A = 1 + a₁z⁻¹ and B = b₁z⁻¹ + b₂z⁻². Its poles are −a₁ and 0, its zero −b₂/b₁, its DC
# gain B(1)/A(1). The poles and zeros follow (two zeros only once the rounding of b₁ and b₂ is carried into −b₂/b₁). **The printed DC gains do not: they
# are the reciprocals A(1)/B(1)** — 1/0.839 = 1.19, 1/0.904 = 1.11, 1/0.892 = 1.12 — i.e. the gain from output to input.

# %%
rows = []
for test in (1, 2, 3):
    m = t51[t51.test == test]
    A, B = (m[m.poly == p].sort_values("index").value.to_numpy() for p in ("A", "B"))
    g = poly.to_tf(B, A, 1.0)
    poles = np.sort(g.poles().real)[::-1] if test != 2 else np.sort(g.poles().real)
    zero, dc = float(np.real(g.zeros()[np.abs(g.zeros()) > 1e-12][0])), ident.dc_gain(A, B)
    L.claim_table(
        "table_5_1",
        "value",
        [({"test": test, "poly": "pole", "index": k}, p) for k, p in enumerate(poles)],
        "table-5.1-test{test}-pole{index}",
    )
    b_in = [rgo.data.cell("table_5_1", "value", test=test, poly="B", index=k) for k in (1, 2)]
    L.claim(
        f"table-5.2-test{test}-zero",
        thesis=rgo.data.cell("table_5_1", "value", test=test, poly="zero", index=0),
        reproduced=zero,
        spread=ledger.input_spread(lambda v: -v[1] / v[0], b_in),  # -b2/b1 from the two printed B coefficients
        source="Table 5.2 (OCR line 1896)",
    )
    L.claim(
        f"table-5.1-test{test}-dc-gain",
        thesis=rgo.data.cell("table_5_1", "value", test=test, poly="dc_gain", index=0),
        reproduced=dc,
        spread=ledger.input_spread(lambda v: (v[1] + v[2]) / (1 + v[0]),  # B(1)/A(1) from a1, b1, b2 as printed
                                   [rgo.data.cell("table_5_1", "value", test=test, poly="A", index=1)] + b_in),
        expect="discrepancy",
        cause="arithmetic",
        finding="table-5.1-test1-dc-gain",  # the same reciprocal in the three tests: one finding
        note=f"B(1)/A(1) = {dc:.3f}; the printed value is its reciprocal A(1)/B(1) = {1 / dc:.3f}",
    )
    rows.append(
        {
            "test [-]": test,
            "input [V]": m.input_V.iloc[0],
            "poles [-]": ", ".join(f"{p:.4f}" for p in poles),
            "zero [-]": zero,
            "DC gain B(1)/A(1) [-]": dc,
            "A(1)/B(1) [-]": 1 / dc,
        }
    )
table = pd.DataFrame(rows)
figures.save_table(table.drop(columns=["zero [-]"]), "5.1", output_dir)
figures.save_table(table[["test [-]", "input [V]", "zero [-]"]], "5.2", output_dir);

# %% [markdown]
# ## Synthetic bench experiments, identified back (Figs 5.1–5.9)
#
# Each synthetic run is identified with the thesis's structure, simulated on its own input and compared (MATLAB's
# `compare` fit), and its residuals tested: the autocorrelation of the residuals and their cross-correlation with the
# input against the ±z/√N band at the 95 % level the thesis used. Unlike the thesis's, these residual tests fail: the
# synthetic noise is on the output, not an ARX equation error, and the plant is third order, so ARX(1,2,1) residuals are
# coloured. That is what the test is for, and it says the simple structure is not the whole story even though it
# simulates the data well.

# %%
bench, summary = {}, []
for k in (1, 2, 3):
    d = rgo.data.read_csv(rgo.data.path("synthetic", f"synthetic_bench_test{k}.csv"))
    m = ident.arx(d.u_V, d.y_V, 1, 2, 1, Ts=float(d.t_s[1] - d.t_s[0]))
    r = ident.residual_test(m, d.u_V, d.y_V, max_lag=max_lag, level=confidence_level)
    bench[k], fit = (d, m), ident.fit_percent(d.y_V, m.simulate(d.u_V))
    summary.append(
        {
            "test [-]": k,
            "a1 [-]": m.A[1],
            "b1 [-]": m.B[1],
            "b2 [-]": m.B[2],
            "DC gain [-]": m.dcgain(),
            "fit [%]": fit,
            "residuals white [-]": r.autocorr_ok,
            "independent of input [-]": r.crosscorr_ok,
        }
    )
    figs = {
        f"5.{3 * k - 2}": figures.input_figure(
            d.t_s, d.u_V, f"Fig 5.{3 * k - 2}: PRBS input, test {k} (SYNTHETIC)", (0, 1)
        ),
        f"5.{3 * k - 1}": figures.compare_figure(
            d.t_s,
            d.y_V,
            {f"ARX(1,2,1), fit {fit:.1f} %": m.simulate(d.u_V)},
            figures.consistency(f"Fig 5.{3 * k - 1}: data against the model identified from them, test {k}",
                                "Chapter 4's motor and driver"),
            (0, 1),
        ),
        f"5.{3 * k}": figures.residual_plot(r, figures.consistency(f"Fig 5.{3 * k}: residual tests, test {k}",
                                                                  "Chapter 4's motor and driver")),
    }
    for number, fig in figs.items():
        figures.save_figure(fig, number, output_dir)
        plt.close(fig)
pd.DataFrame(summary)

# %% [markdown]
# ## Fig 5.10 — theoretical model, identified model and data
#
# The thesis found that its Chapter 4 model predicts fast transients "almost twice" the measured amplitude, and that the
# second-order identified model matches better. Against synthetic data generated from the Chapter 4 model that claim
# cannot be tested (here the theoretical model *is* the truth); what can be shown is how much of the third-order
# model's transient the ARX(1,2,1) structure at 10 ms misses.

# %%
d, m = bench[3]
p = driver.MotorParameters.thesis(gearbox=True)
theory = driver.simulate(12, 20000, p, d.t_s, d.u_V)[3] * p.H3 / p.Kt
ident_y = m.simulate(d.u_V)
dy = lambda y: np.abs(np.diff(y)).max()
fig, ax = plt.subplots()
ax.plot(d.t_s, d.y_V, lw=0.8, label="data (SYNTHETIC)")
ax.plot(d.t_s, theory, lw=0.8, label=f"Chapter 4 model, fit {ident.fit_percent(d.y_V, theory):.1f} %")
ax.plot(d.t_s, ident_y, lw=0.8, label=f"ARX(1,2,1), fit {ident.fit_percent(d.y_V, ident_y):.1f} %")
ax.set(xlim=(0, 1.5), xlabel="t [s]", ylabel="y [V]",
       title=figures.consistency("Fig 5.10: 7 V test, models against data", "Chapter 4's model drawn"))
ax.legend()
figures.save_figure(fig, "5.10", output_dir)
print(f"largest one-step change: data {dy(d.y_V):.2f} V, Chapter 4 model {dy(theory):.2f} V, ARX {dy(ident_y):.2f} V")
L.save()
L.table().status.value_counts()
