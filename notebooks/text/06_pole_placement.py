# %% [markdown]
# # Chapter 6 — pole placement, Youla's parameterisation and the controller tables
#
# Reproduces **§6.1–6.2** (the degree bookkeeping of A F + B G = T and the minimal-order example's Sylvester matrix),
# **§6.4** (the stability-under-mismatch theorem and corollary, eq 6.20–6.23, as a function on the unit circle),
# **§6.5–6.6** (the worked example: F0, G0, the L2-optimal P, the high-order controller, the closed loops with the plant
# gain 10 % high, eq 6.29–6.37, and the cancellations at the origin), **§6.7** (the 0.5 Hz bandwidth, recomputed in the
# Chapter 3 notebook) and **§6.8** (model 1 of Table 5.3 with an integrator and T with roots 0.86, 0.77, −0.5,
# 0.6 ± 0.5j: the step response of Fig 6.6, Tables 6.1–6.3 for the minimal-order controller and n_p = 0…7, Figs 6.3–6.5).
# Everything is computed with `rgo.design` from the printed numbers; no recordings are involved.
#
# What you may change, in the parameters cell below: `closed_loop_roots`, the roots of T as [re, im] pairs, and
# `max_np`, the highest Youla order of the tables. A run with values other than the thesis's is marked VARIANT at the
# top and wherever its numbers appear; its claims are reported beside the printed numbers, not enforced.

# %% tags=["parameters"]
output_dir = "../build"  # the thesis build folder
closed_loop_roots = [[0.86, 0], [0.77, 0], [-0.5, 0], [0.6, 0.5], [0.6, -0.5]]  # §6.8
max_np = 7  # Tables 6.1-6.3 (n_p from 0 to 7)

# %%
import control
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import rgo
from rgo import design, poly, robust
from rgo.workbook import figures, ledger, notebook

run = notebook.start("06_pole_placement", globals())  # checks every parameter; a thesis run or a variant
output_dir = run.output_dir
L = run.ledger(chapter=6)
Ts = 0.04
roots = run["closed_loop_roots"]  # checked, as complex numbers (papermill passes [re, im] pairs)

# %% [markdown]
# ## §6.1–6.2 — degrees, the three cases, and the Sylvester matrix
#
# For the §6.2 model (deg A = 4, deg B = 5 with its four-sample delay) the minimal-order controller has deg F0 = 4,
# deg G0 = 3 and accepts any T of degree up to 8. The printed 8 × 8 matrix is compared row by row with the one
# `rgo.design.sylvester` builds. The printed matrix has lost a row and repeated another: its row 4 repeats row 3, so every
# row from there on sits one place low, and the row z⁻⁶ (0, 0.2446, −1.2444, 2.5753, 0, 1.5332e-3, 1.177e-3, 0) is missing
# altogether; its last rows also read 1.77e-3 for 1.177e-3 and −1.244 for −1.2444, and A's last coefficient is 0.2446 in
# the model and 0.2448 in the matrix.

# %%
ex = rgo.data.thesis_table("example_6_2")
A62 = np.zeros(5)
B62 = np.zeros(6)
for _, r in ex.iterrows():
    (A62 if r.poly == "A" else B62)[int(r["index"])] = r.value
case = design.solution_case(design.degree(A62), design.degree(B62), 8)
L.claim("6.2-nf", reproduced=case["nf"])
L.claim("6.2-ng", reproduced=case["ng"])
L.claim("6.2-nt-max", reproduced=case["equations"]);

# %% [markdown]
# The printed matrix against the one `rgo.design.sylvester` builds, row by row (rows counted from 1, as in the text:
# row k holds z⁻ᵏ):

# %%
M = design.sylvester(A62, B62)
printed = rgo.data.thesis_table("sylvester_6_2")[[f"c{k}" for k in range(8)]].to_numpy()
match = []
for i, row in enumerate(printed, start=1):
    d = np.abs(M - row).max(axis=1)
    j = int(np.argmin(d)) + 1
    match.append(
        {"printed row [-]": i, "best matching true row [-]": j, "max difference [-]": d[j - 1],
         "same position [-]": i == j}
    )
missing = sorted(set(range(1, 9)) - {m["best matching true row [-]"] for m in match})
print(case, "\ntrue rows never printed:", missing)
pd.DataFrame(match).set_index("printed row [-]")

# %% [markdown]
# The row-by-row comparison is a finding about the printed matrix, so it goes into the ledger too: how many of the
# true matrix's eight rows the printed one contains, and the three printed entries that differ from the model's
# coefficients.

# %%
src = "§6.2 Sylvester matrix (OCR line 2239)"
syl = dict(source=src, unit="-", expect="discrepancy", spread=0.0)  # the matrix against the printed model, as printed
repeated = [m["printed row [-]"] for m in match if not m["same position [-]"] and m["max difference [-]"] == 0]
L.claim(
    "6.2-sylvester-rows",
    reproduced=len({m["best matching true row [-]"] for m in match}),
    spread=0.0,  # a count
    expect="discrepancy",
    cause="arithmetic",
    note=f"counting rows from 1 (row k holds z^-k): printed row {repeated[0]} repeats row {repeated[0] - 1} and the "
    f"row of z^-{missing[0]} is missing, so the rows after the repeat sit one place low",
)
L.claim(
    "6.2-sylvester-b4",
    reproduced=B62[4],
    thesis=rgo.data.cell("sylvester_6_2", "c7", row=6),
    **syl,
    quantity="b4 in the matrix (row 6, column g3)",
    cause="digit slip",
    note="1.77e-3 in the matrix for the model's 1.177e-3 (§6.2): a digit lost, in the typing or in the OCR (only the "
    "scan would tell)",
)
L.claim(
    "6.2-sylvester-a4",
    reproduced=A62[4],
    thesis=rgo.data.cell("sylvester_6_2", "c0", row=5),
    **syl,
    quantity="a4 in the matrix (row 5, column f1)",
    cause="misprint, which of the two unknown",
    note="0.2448 in the matrix and the expansion, 0.2446 in the model: the thesis prints the coefficient two ways, "
    "and nothing printed shows which is the misprint",
)
L.claim(
    "6.2-sylvester-a3",
    reproduced=A62[3],
    thesis=rgo.data.cell("sylvester_6_2", "c3", row=6),
    source=src,
    unit="-",
    quantity="a3 in the matrix (row 6, column f4)",
    note="printed -1.244 where the model has -1.2444: one digit fewer, the same number",
);

# %% [markdown]
# ## §6.4 — stability under model mismatch (eq 6.20–6.23)
#
# `rgo.design.mismatch_condition` evaluates both sides of eq 6.23, |G| against |T/Â|/|B/A − B̂/Â|, on the unit circle.
# The corollary is only sufficient. It is shown here on the §6.5 example with the true plant's gain 10 % higher,
# where the exact closed-loop poles (eq 6.36–6.37) say which controller really is stable.

# %% [markdown]
# ## §6.5–6.6 — the worked example
#
# B̂/Â = (z⁻¹ − 0.1z⁻²)/(1 − 1.065z⁻¹ + 0.0833z⁻²) and T with roots 0.8, 0.6 ± 0.4j. The minimal-order controller is
# F0 = 1 + 21.64z⁻¹ and G0 = g0 + 22.1881z⁻¹ with **g0 = −22.5774**, not the printed −222.577: the printed value does not
# satisfy A F0 + B G0 = T (its z⁻¹ coefficient would be −202 instead of −2). The typo then runs through the cost
# expression: its constant 50032.8 = 222.577² + 22.1881², and its P0 coefficient 492.4, are the typo's; the expansion
# of G0 − ÂP also loses the z⁻³ term and gets two signs wrong, which is where the P0P1 coefficient 4.40 (and, nearly,
# the P1 coefficient: 91.6 for the printed 92.7) comes from; the printed P0² = 2.137 and P1² = 3.20 follow from neither
# (exactly, both are 2.141). The high-order F2 of eq 6.33 (printed with its z⁻¹ term as "z⁻³") corresponds to P = −22.51 − 1.73z⁻¹, close to
# but not the L2 optimum.

# %%
Ah, Bh = np.array([1, -1.065, 0.0833]), np.array([0, 1, -0.1])
T5 = design.poly_from_roots([0.8, 0.6 + 0.4j, 0.6 - 0.4j])
F0, G0 = design.diophantine(Ah, Bh, T5)
L.claim("6.5-F0-f1", reproduced=F0[1])
L.claim("6.5-G0-g1", reproduced=G0[1])
G0_printed = {k: rgo.data.printed(f"6.5-G0-{k}") for k in ("g0", "g1")}  # eq 6.31 as printed
typo = np.array([float(G0_printed["g0"]), float(G0_printed["g1"])])
L.claim(
    "6.5-G0-g0",
    reproduced=G0[0],
    spread=0.0,  # the worked example's plant and T are its own definitions: exact
    expect="discrepancy", cause="arithmetic",
    note=f"A F0 + B G0 = T needs g0 = {G0[0]:.4f}; with the printed -222.577 the z^-1 coefficient of A F0 + B G0 is "
    f"{design.characteristic(Ah, Bh, F0, typo)[1]:.2f}, not -2: an extra 2",
)
for cid, value in (("6.6-T-t1", T5[1]), ("6.6-T-t2", T5[2]), ("6.6-T-t3", T5[3])):
    L.claim(cid, reproduced=value)
L.claim(
    "6.6-T-t2-z",
    reproduced=T5[2],
    spread=0.0,  # T's roots are the example's choice: exact
    expect="discrepancy", cause="digit slip",
    note="0.8 x 1.2 + 0.52 = 1.48 exactly; 1.482 adds a digit (eq 6.34 itself prints 1.48 a line above)",
);


# %% [markdown]
# §6.5 then expands the cost ‖G0 − ÂP‖² by hand into a constant, linear and quadratic terms in P0 and P1. The terms computed exactly by polynomial algebra, and by the thesis's own expansion:

# %%
def cost_terms(g):
    # ||g - A P||^2 = c + l0 P0 + l1 P1 + q00 P0^2 + q11 P1^2 + q01 P0 P1: the coefficients by exact polynomial algebra
    Cm = np.zeros((4, 2))
    Cm[:3, 0] = Ah
    Cm[1:, 1] = Ah
    gp = np.pad(g, (0, 2))
    Q = Cm.T @ Cm
    return {
        "constant": gp @ gp,
        "P0": -2 * gp @ Cm[:, 0],
        "P1": -2 * gp @ Cm[:, 1],
        "P0P0": Q[0, 0],
        "P1P1": Q[1, 1],
        "P0P1": 2 * Q[0, 1],
    }


def thesis_expansion(g):
    # the printed expansion: (g0 - P0)^2 + (g1 + 1.065 P0 + P1 + 1.065 P1)^2 + (0.0833 P0 + 0.0833 P1)^2
    lin = np.array([[1, 0], [-1.065, -2.065], [-0.0833, -0.0833]])
    gv = np.array([g[0], g[1], 0.0])
    Q = lin.T @ lin
    return {
        "constant": gv @ gv,
        "P0": -2 * gv @ lin[:, 0],
        "P1": -2 * gv @ lin[:, 1],
        "P0P0": Q[0, 0],
        "P1P1": Q[1, 1],
        "P0P1": 2 * Q[0, 1],
    }


# %% [markdown]
# Each printed term against the exact one with the right g0, the exact one with the printed g0, and the printed
# expansion with the printed g0. Each term is judged on the numbers printed for this step, the printed G0 (its
# g0 = -222.577 among them) and Â: the constant and the P0 term follow from them exactly, so their miss is g0's alone;
# the other four miss at this step, and the printed expansion (which drops A's z^-3 term and turns −P1 into
# +2.065 P1) comes near two of them without giving their digits.

# %%
right, with_typo, theirs = cost_terms(G0), cost_terms(typo), thesis_expansion(typo)
costs = pd.DataFrame(
    {
        "term [-]": list(right),
        "printed [-]": [float(rgo.data.printed(f"6.5-cost-{k}")) for k in right],
        "exact, right g0 [-]": list(right.values()),
        "exact, printed g0 [-]": list(with_typo.values()),
        "printed expansion, printed g0 [-]": list(theirs.values()),
    }
)
# the spread of each term from the rounding of the printed g0 and g1 (the example's plant is its own definition)
cost_spread = ledger.named_spread(lambda g0, g1: np.array(list(cost_terms(np.array([g0, g1])).values())),
                                  **G0_printed)
for (k, value), w in zip(with_typo.items(), cost_spread):
    th = rgo.data.printed(f"6.5-cost-{k}")
    follows = not ledger.outside(value, th, w)
    L.claim(
        f"6.5-cost-{k}",
        reproduced=value,
        spread=w,
        expect="reproduced" if follows else "discrepancy",
        cause=None if follows else "unknown",
        finding=None if follows or k == "P1" else "6.5-cost-P1",  # one expansion: one finding
        note=f"from the printed G0 (g0 = -222.577, g1 = 22.1881): {value:.4g}; with the right g0: {right[k]:.4g}"
        + (" (the miss is 6.5-G0-g0's)" if follows else
           f"; the printed (faulty) expansion with the printed g0 gives {theirs[k]:.4g}, not the printed digits "
           "either: how the printed term arose is unknown"),
    )
costs

# %%
F2, G2, P2 = design.youla(Ah, Bh, F0, G0, 1)
P_printed = np.array(
    [rgo.data.printed("6.6-F2-f1") - F0[1], -10 * rgo.data.printed("6.6-F2-f3")]
)  # f1 = 21.64 + p0, f3 = -0.1 p1
F2p = design.padd(F0, np.convolve(Bh, P_printed))
G2p = design.padd(G0, -np.convolve(Ah, P_printed))
for k, cid in ((1, "6.6-F2-f1"), (2, "6.6-F2-f2"), (3, "6.6-F2-f3")):
    L.claim(
        cid,
        reproduced=F2[k],
        spread=0.0,  # the example's plant, exact
        expect="discrepancy",
        cause="unknown",
        finding=None if k == 1 else "6.6-F2-f1",  # one P behind the three: one finding
        note=f"the L2-optimal P = {P2[0]:.3f} {P2[1]:+.3f} z^-1 gives F2 = {np.round(F2, 3).tolist()}; the printed F2 "
             "is that of "
        f"P = {P_printed[0]:.2f} {P_printed[1]:+.2f} z^-1 (its f2 = {F2p[2]:.3f} checks), close to but not the "
        "optimum; how that P was found is not printed (the thesis prints no P), so the cause is unknown",
    )

# %% [markdown]
# With the plant gain 10 % high (B = 1.1 B̂), the closed-loop poles under F0, G0 (eq 6.36) and under the printed F2, G2 (eq 6.37):

# %%
true_B = 1.1 * Bh
cl0 = np.sort_complex(design.roots_z(design.characteristic(Ah, true_B, F0, G0)))
cl2 = design.roots_z(design.characteristic(Ah, true_B, F2p, G2p))
cl2_opt = design.roots_z(design.characteristic(Ah, true_B, F2, G2))
for k, cid in enumerate(("6.6-pole-F0-1", "6.6-pole-F0-2", "6.6-pole-F0-3")):
    L.claim(cid, reproduced=sorted(cl0.real, reverse=True)[k])
big = sorted(cl2, key=lambda z: -abs(z))
pair = [z for z in big if z.imag > 1e-9]
L.claim("6.6-pole-F2-re1", reproduced=pair[0].real)
L.claim("6.6-pole-F2-im1", reproduced=pair[0].imag)
L.claim("6.6-pole-F2-real", reproduced=[z for z in big if abs(z.imag) < 1e-9][0].real)
L.claim("6.6-pole-F2-re2", reproduced=pair[1].real)
L.claim("6.6-pole-F2-im2", reproduced=pair[1].imag)
pd.DataFrame(
    {
        "F0, G0 (eq 6.36)": pd.Series([f"{z:.3f}" for z in cl0]),
        "printed F2, G2 (eq 6.37)": pd.Series([f"{z:.3f}" for z in np.sort_complex(cl2)]),
        "L2-optimal F2, G2": pd.Series([f"{z:.3f}" for z in np.sort_complex(cl2_opt)]),
    }
).fillna("").set_axis(range(1, 1 + max(len(cl0), len(cl2), len(cl2_opt)))).rename_axis("pole")

# %% [markdown]
# Both high-order controllers keep the mismatched loop stable where the minimal-order one does not (a pole at 3.03),
# and the plant model's 2 poles plus the controller's own add up to the 4 (minimal) and 6 (n_p = 1) poles of A F + B G
# that are left after the cancellations at the origin the thesis describes. The sufficient condition of eq 6.23 on the
# unit circle:

# %%
fig, ax = plt.subplots()
for name, G in (("G0 (minimal order)", G0), ("G2 (n_p = 1, L2-optimal)", G2)):
    w, lhs, rhs = design.mismatch_condition(Ah, Bh, Ah, true_B, G, T5)
    ax.semilogy(
        w / np.pi,
        lhs,
        label=f"|{name.split()[0]}|, condition {'holds' if np.all(lhs < rhs) else 'fails'} everywhere"
        if np.all(lhs < rhs)
        else f"|{name.split()[0]}|: condition fails on {np.mean(lhs >= rhs):.0%} of the band",
    )
ax.semilogy(w / np.pi, rhs, "k--", label="|T/Â| / |B/A - B̂/Â| (eq 6.23)")
ax.set(
    xlabel="frequency [x pi rad/sample]", ylabel="magnitude [-]", title="Eq 6.23 for the §6.5 example, plant gain +10 %"
)
ax.legend(fontsize=8)
figures.save_figure(fig, "6.x1", output_dir);

# %% [markdown]
# ## §6.8 — model 1 with an integrator: Tables 6.1–6.3
#
# The design plant is B̂/Â with Â = A(1 − z⁻¹), A and B model 1 of Table 5.3, and T has the roots above. Designed on the
# printed four-decimal model, the minimal-order G0 comes out within 1.5·10⁻³ of Table 6.1 but not digit for digit: the
# controller is sensitive to the rounding of the model, whose A(1) is only 0.0073. The thesis designed on its unrounded
# identified model. `rgo.design.reconstruct_plant` finds a model that prints exactly as Table 5.3's row 1 (every
# coefficient within ±0.00005) and whose minimal-order design gives the printed F0 and G0; those nine numbers (ten
# entries of Table 6.1 with F0's leading 1) are then *used*, and recorded as `input` (used, not checked). The reconstruction concerns the plant, so it always uses the thesis's T; the
# controllers are then designed for the roots of the parameters cell (the thesis's, unless you changed them). Everything else in Tables 6.1–6.3 — the Youla parameters P, F, G and ‖G‖₂
# for n_p = 0…7 and ‖G0‖₂, 195 printed numbers — is *predicted* from that model and checked to the printed digit and the
# rounding of the nine numbers it is fitted to.

# %%
A1, B1 = rgo.data.table_5_3_model(1)
T = design.poly_from_roots(roots)  # your design
T_thesis = design.poly_from_roots(run.default("closed_loop_roots"))  # the design the printed controller came from
pF, pG, _ = rgo.data.printed_controller("min")
literal = design.diophantine(design.with_integrator(A1), B1, T_thesis)
A_r, B_r, info = design.reconstruct_plant(A1, B1, T_thesis, pF, pG)
assert np.array_equal(np.round(A_r, 4), A1) and np.array_equal(np.round(B_r, 4), B1), (
    "the reconstruction must print as Table 5.3"
)
Ai = design.with_integrator(A_r)
controllers = design.controller_family(Ai, B_r, T, max_np)
F0, G0, _ = controllers["min"]
tab = rgo.data.thesis_table("tables_6_1_to_6_3")
pd.DataFrame(
    {
        "printed model": np.r_[A1[1:], B1[2:]],
        "reconstructed": np.r_[A_r[1:], B_r[2:]],
        "shift / 0.00005": (np.r_[A_r[1:], B_r[2:]] - np.r_[A1[1:], B1[2:]]) / 5e-5,
    },
    index=["a2", "a3", "a4", "a5", "b2", "b3", "b4", "b5"],
).assign(**{"literal G0 misfit": np.abs(literal[1] - pG).max()})

# %% [markdown]
# The nine numbers the reconstruction is fitted to are printed to four decimals, so each predicted number carries the
# interval their rounding allows: each of the nine moved half a unit down and up, the model refitted and the family
# designed again (`ledger.input_spread`, a first-order bound).

# %%
compared = tab[tab.controller.isin(list(controllers))]  # the printed orders this run designed
terms = [(r.controller, r.poly, int(r["index"])) for _, r in compared.iterrows()]
fitted_to = [rgo.data.cell("tables_6_1_to_6_3", "value", controller="min", poly=p_, index=k)
             for p_, k in [("F", 1), ("F", 2), ("F", 3), ("F", 4), ("G", 0), ("G", 1), ("G", 2), ("G", 3), ("G", 4)]]


def refitted(v):  # the nine printed F0, G0 -> every printed term of Tables 6.1-6.3, through the reconstruction
    A_, B_, _ = design.reconstruct_plant(A1, B1, T_thesis, np.r_[1.0, v[:4]], v[4:])
    return design.family_terms(design.with_integrator(A_), B_, T, terms, max_np)


refit_spread = dict(zip(terms, ledger.input_spread(refitted, fitted_to)))

# %%
slips = []
for _, r in compared.iterrows():
    value = design.family_term(controllers, r.controller, r.poly, int(r["index"]))
    cid, th = (
        f"table-6-{r.controller}-{r.poly}{int(r['index'])}",
        rgo.data.cell("tables_6_1_to_6_3", "value", controller=r.controller, poly=r.poly, index=r["index"]),
    )
    if r.controller == "min" and r.poly in ("F", "G"):  # the calibration: the reconstruction fits these
        L.claim(
            cid,
            thesis=th,
            reproduced=value,
            expect="input",
            basis=ledger.BASIS_MODEL_1_REFIT,
            note=f"the reconstruction is fitted to it (and gives {value:.5f}); designed on the printed model it is "
            f"claimed as table-6-printed-min-{r.poly}{int(r['index'])}",
        )
        continue
    w = refit_spread[(r.controller, r.poly, int(r["index"]))]
    kind = ledger.misprint_kind(value, th) if ledger.outside(value, th, w) else None
    note = {
        "sign slip": f"sign slip: the magnitude {abs(value):.4f} is right, the sign is not (in the typing or in the "
                     "OCR's reading of a trailing +/-: only the scan would tell); the same printed number on the "
                     "printed model is its finding",
        "last digit": f"{value:.5f} +- {w:.2g}: one unit off in the last printed digit, outside the rounding of the "
        "nine numbers the reconstruction is fitted to",
    }.get(kind, "")
    L.claim(cid, thesis=th, reproduced=value, expect="discrepancy" if kind else "reproduced", note=note, spread=w,
            basis=ledger.BASIS_MODEL_1_REFIT, cause={"last digit": "reconstruction"}.get(kind, kind),
            finding=cid.replace("table-6-", "table-6-printed-", 1) if kind == "sign slip" else None)
    if kind:
        slips.append(
            {
                "controller [-]": r.controller,
                "term [-]": f"{r.poly}{int(r['index'])}",
                "printed [-]": float(th),
                "reproduced [-]": value,
                "kind [-]": kind,
            }
        )
pd.DataFrame(slips)

# %% [markdown]
# The same numbers designed on Table 5.3's model 1 *as printed*, with nothing fitted: each carries the interval the
# rounding of the model's eight printed coefficients (±0.00005 each) allows it, from `rgo.workbook.ledger.input_spread`
# (each coefficient moved half a unit down and up, one at a time, the moves added: a first-order interval bound). A
# number reproduces when that interval overlaps the printed number's own half unit. Side by side with the claims
# above, a reader sees what the printed model alone supports and what needs the reconstruction.

# %%
coefficients = ["a2", "a3", "a4", "a5", "b2", "b3", "b4", "b5"]
inputs = [rgo.data.cell("table_5_3", c, exp=1) for c in coefficients]


def table_6(x):  # the eight coefficients -> every printed term of Tables 6.1-6.3
    return design.family_terms(design.with_integrator(np.r_[1.0, x[:4]]), np.r_[0.0, 0.0, x[4:]], T, terms, max_np)


on_printed, spread = table_6(np.array(inputs, dtype=float)), ledger.input_spread(table_6, inputs)

# %%
printed_slips = []
for (name, p_, k), value, w in zip(terms, on_printed, spread):
    th = rgo.data.cell("tables_6_1_to_6_3", "value", controller=name, poly=p_, index=k)
    off = ledger.outside(value, th, w)
    slip = off and abs(abs(value) - abs(th)) <= th.half_ulp + w
    via = design.family_term(controllers, name, p_, k)
    note = "" if not off else (
        f"sign slip: the magnitude {abs(value):.4f} is right within the rounding, the sign is not (in the typing or "
        "in the OCR's reading: only the scan would tell)"
        if slip else f"outside the printed model's rounding interval ({value:.5f} +- {w:.2g}); the reconstruction, "
        f"which prints as Table 5.3, gives {via:.5f}"
    )
    L.claim(f"table-6-printed-{name}-{p_}{k}", thesis=th, reproduced=value, spread=w,
            expect="discrepancy" if off else "reproduced", note=note,
            cause=("sign slip" if slip else "unknown") if off else None,
            basis="printed: Table 5.3 model 1 as printed (its eight coefficients to four decimals)")
    if off:
        printed_slips.append((name, f"{p_}{k}", "sign slip" if slip else "outside"))
pd.DataFrame(printed_slips, columns=["controller [-]", "term [-]", "kind [-]"])

# %% [markdown]
# The comparison above classifies each disagreement from the numbers themselves (a sign slip when the magnitude agrees
# to the printed digit, a last-digit miss when the difference is within one unit of it). The expectations are therefore
# written down below as well, so that a change in the design that moved any of them would fail this notebook.

# %%
expected_slips = {
    ("np3", "G1"),
    ("np4", "G1"),
    ("np4", "G2"),
    ("np7", "G2"),
    ("np7", "G3"),
    ("np7", "G4"),
    ("np7", "G7"),
}
found_slips = {(s["controller [-]"], s["term [-]"]) for s in slips if s["kind [-]"] == "sign slip"}
L.require(
    found_slips == expected_slips, f"sign slips changed: found {sorted(found_slips)}, expected {sorted(expected_slips)}"
)
n_last = sum(s["kind [-]"] == "last digit" for s in slips)
L.require(n_last <= 12, f"{n_last} last-digit misses: the reconstruction no longer reproduces Tables 6.1-6.3")
predicted = [c for c in L.claims if c.id.startswith("table-6-") and not c.id.startswith("table-6-printed-")
             and c.status != "input"]
n_match = sum(c.status in ("reproduced", "agrees") for c in predicted)
print(
    f"{len(predicted)} predicted numbers: {n_match} to the printed digit, {len(found_slips)} sign slips, {n_last} "
    "last-digit misses"
    + (
        ""
        if L.enforcing
        else f", {len(predicted) - n_match - len(slips)} other differences: your design is not the thesis's"
    )
)

# %%
out_rows = []
nonzero_roots = np.array([r for r in roots if r != 0])  # roots at the origin are dropped like those of A F + B G
for name, (F, G, P) in controllers.items():
    out_rows.append(
        {
            "controller [-]": name,
            "n_p [-]": -1 if name == "min" else int(name[2:]),
            "P [-]": " ".join(f"{v:.4f}" for v in P),
            "F [-]": " ".join(f"{v:.4f}" for v in F),
            "G [-]": " ".join(f"{v:.4f}" for v in G),
            "||G||_2 [-]": design.l2_norm(G),
            "H = G(1) [-]": design.integrator_precompensator(G),
            "max |A F + B G - T| [-]": np.abs(design.padd(design.characteristic(Ai, B_r, F, G), -T)).max(),
            "max |closed-loop root - T root| [-]": np.abs(
                np.sort_complex(design.characteristic_roots(Ai, B_r, F, G)) - np.sort_complex(nonzero_roots)
            ).max(),
        }
    )
    design.export_controller(F, G, f"{output_dir}/controllers/controller_{name}.json", name=name)
    design.export_controller(F, G, f"{output_dir}/controllers/controller_{name}.csv", name=name)
table = pd.DataFrame(out_rows)
for number, lo, hi in (("6.1", -1, 2), ("6.2", 3, 5), ("6.3", 6, max_np)):  # the thesis's split of the orders
    part = table[(table["n_p [-]"] >= lo) & (table["n_p [-]"] <= hi)]
    if len(part):
        figures.save_table(part, number, output_dir)
table[
    ["controller [-]", "||G||_2 [-]", "H = G(1) [-]", "max |A F + B G - T| [-]", "max |closed-loop root - T root| [-]"]
]

# %% [markdown]
# The margins of these controllers follow at once. Chapter 7 reads the thesis's off its Bode plots (Table 7.1,
# reproduced in the 07a notebook); here they are computed for whatever T the parameters cell holds, so a changed design
# shows its robustness beside its ‖G‖₂ (`rgo.robust.margin_summary`): the smallest gain and phase margins over every
# crossing, the modulus margin 1/‖S‖∞, the delay margin and the Nyquist verdict. A controller whose F has a root
# outside the unit circle makes the loop open-loop unstable; its row counts the unstable poles and says what its
# margins mean.

# %%
margin_table = robust.margin_summary(Ai, B_r, controllers, Ts)
figures.save_table(margin_table, "6.x1", output_dir);

# %% [markdown]
# Every controller gives the same closed-loop polynomial, T (the last two columns: Â F + B̂ G − T and its roots against
# T's, to rounding): the higher orders add nothing but zero coefficients, i.e. roots at the origin, as §6.6 says.
#
# ## The step response: settling time, overshoot and bandwidth (Fig 6.6, drawn after Figs 6.3–6.5 below)
#
# With the integrator in the loop H = G(1), and r → y is B̂H/T whatever the order. The thesis reads a steady state after
# 1.7 s, no overshoot, and calls it the 0.5 Hz design. Settling is taken as entering and staying within 2 % of the final
# value; the bandwidth is the −3 dB frequency of B̂H/T.

# %%
cl = design.closed_loop(Ai, B_r, F0, G0, design.integrator_precompensator(G0), Ts, integral=True)["r->y"]
t = np.arange(0, 4, Ts)
resp = control.step_response(cl, T=t)
y = np.asarray(resp.outputs).ravel()
t_settle = design.settling_time(t, y, 0.02)  # inf if it has not settled within the 4 s
overshoot = max(0.0, 100 * (y.max() - 1))
f_bw = design.bandwidth_Hz(cl, Ts)
settle = {band: design.settling_time(t, y, band) for band in (0.05, 0.02, 0.01, 0.005, 0.001)}
L.claim(
    "6.8-settling-time",
    reproduced=t_settle,
    rel_tol=0.1,
    expect="discrepancy", cause="method",
    note="read off a figure with no criterion stated; settling into "
    + ", ".join(f"{100 * b:g} %: {v:.2f} s" for b, v in settle.items()),
)
L.claim("6.8-overshoot", reproduced=overshoot, abs_tol=1.0, note=f"peak {y.max():.4f}: {overshoot:.2f} %")
L.claim("6.8-bandwidth", reproduced=f_bw, note="the -3 dB frequency of B H / T");

# %% [markdown]
# ## Figs 6.3–6.5 — |T/Â|, B̂H/T for several T, and |G| per order
#
# The thesis varies T by moving its two real dominant roots (0.86 and 0.77 in its design) towards and away from the
# origin, which changes the bandwidth, and Fig 6.5 draws |G(e^{jω})| for the minimal-order controller and each n_p
# up to its seven. A run with other roots moves the dominant roots of *its* T the same way (`design.around`: the
# two largest in modulus, by 0.87 towards the origin and to 0.58 of their distance from the unit circle), draws the
# thesis's T beside them, and draws the orders up to its `max_np`; the line under the cell says what is drawn.

# %%
# the thesis's T and two around it; a variant's T, two around it and the thesis's beside them
designs = design.comparison(roots, run.default("closed_loop_roots") if "closed_loop_roots" in run.changed else None)
f_Hz, curves = design.comparison_responses(designs, Ai, B_r, Ts)
fig3, ax3 = plt.subplots()
fig4, ax4 = plt.subplots()
for name, (t_over_a, tracking_dB) in curves.items():
    style = {"color": "0.4", "ls": "--"} if name.startswith("the thesis") else {}
    ax3.semilogy(f_Hz, t_over_a, label=name, **style)
    ax4.semilogx(f_Hz, tracking_dB, label=name, **style)
ax3.set(xlabel="frequency [Hz]", ylabel="|T/Â| [-]", title="Fig 6.3: |T/Â| for several T")
ax4.set(xlabel="frequency [Hz]", ylabel="|B̂H/T| [dB]", title="Fig 6.4: B̂H/T for several T", ylim=(-60, 5))
for fig, ax, number in ((fig3, ax3, "6.3"), (fig4, ax4, "6.4")):
    ax.legend()
    figures.save_figure(fig, number, output_dir)
print("Figs 6.3-6.4 draw:", "; ".join(designs), f"| Fig 6.5: the minimal-order controller and n_p = 0...{max_np}")

# %% [markdown]
# Fig 6.5 draws |G| on the unit circle for each controller order; ‖G‖₂ must not rise with the order:

# %%
w = np.linspace(1e-3, np.pi, 800)
fig5, ax5 = plt.subplots()
for name, (_F, G, _P) in controllers.items():
    ax5.semilogy(w / (2 * np.pi * Ts), np.abs(poly.on_unit_circle(G, w)), lw=0.9, label=name)
ax5.set(xlabel="frequency [Hz]", ylabel="|G| [-]", title="Fig 6.5: |G| per controller order")
ax5.legend(ncol=3, fontsize=7)
figures.save_figure(fig5, "6.5", output_dir)
norms = [design.l2_norm(c[1]) for c in controllers.values()]
assert all(a >= b for a, b in zip(norms, norms[1:])), "||G||_2 must not increase with the order"

# %% [markdown]
# Last, Fig 6.6 draws the step response computed above, with its 2 % settling time (the thesis's figures run
# 6.3–6.6):

# %%
fig, ax = plt.subplots()
ax.step(t, y, where="post")
ax.axhline(1, color="0.6", lw=0.8)
if np.isfinite(t_settle):
    ax.axvline(t_settle, color="C3", ls="--", label=f"2 % settling {t_settle:.2f} s")
else:
    ax.plot([], [], " ", label=f"not within 2 % by t = {t[-1]:.2f} s")
ax.set(xlabel="t [s]", ylabel="y [-]", title="Fig 6.6: step response of B̂H/T (model 1 with integrator)")
ax.legend()
figures.save_figure(fig, "6.6", output_dir)
L.save()
L.table().status.value_counts()
