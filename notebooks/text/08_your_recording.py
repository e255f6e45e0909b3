# %% [markdown]
# # Chapter 8 — the thesis's chain on a recording of your own
#
# Follows **§5.1–§5.13** (PRBS identification, least-squares ARX, structure by loss, FPE and AIC, residual tests),
# **§6.8** (pole placement with integral action) and **§7.2–§7.3** and **Appendix A** (margins, Monte Carlo
# robustness, the real-time loop), on a recording that is not the thesis's. The thesis identified its models from PRBS tests on the orthosis (Chapter 5), placed the closed-loop poles by the
# Diophantine equation (Chapter 6) and judged the loops by their margins and by Monte Carlo draws of the identified
# parameters (Chapter 7). Its recordings are lost, so the other chapters identify from **synthetic** data that the
# thesis's own models made. This chapter runs the same chain on a **real** recording from another rig:
#
# 1. the CSV read and checked (uniform sampling, no missing value, an input that moves), its offsets removed;
# 2. the ARX structure chosen on the validation part (its one-step loss, with FPE and AIC beside it), the model
#    fitted to the estimation part, judged by MATLAB `compare`'s fit in simulation and by two portmanteau residual
#    tests (Ljung–Box whiteness, and independence of the input) at a stated level;
# 3. an RST controller placed on the identified model, its margins and sensitivity functions, and a Monte Carlo over
#    the identification's own covariance;
# 4. the model and the controller exported (`model.json`, `controller.json`, `controller.h`) and the loop replayed on
#    the identified model through the port of Appendix A's loop.
#
# The recording shipped is DaISy 96-009, a flexible robot arm (KU Leuven; B. De Moor, P. De Gersem, B. De Schutter,
# W. Favoreel, "DAISY: A database for identification of systems", Journal A 38(3), 1997): input the reaction torque
# of the structure on the ground, output the arm's acceleration, a periodic sine sweep. The database gives no sampling
# time, so the chapter counts time in samples (Ts = 1) and says so. Nothing of the thesis is assumed: every setting
# below is this chapter's parameter, and `python -m rgo recording FILE ...` runs it on a file of your own. In the live
# book, upload your CSV beside this notebook (the file browser's Upload button: File ▸ Open…), set `recording` to its
# name and `columns`, `t_column` or `Ts` to its own, and run all cells. The parameters cell below holds the rest:
# `detrend` (the offsets removed), `validation` (the fraction kept at the end for validation), `orders` or the `scan`
# of ARX structures, `method` (`"arx"` or `"oe"`), the closed-loop `roots`, `keep_plant_poles` and `integral` for
# the design, and `monte_carlo_plants` and `seed` for the Monte Carlo.
#
# A model is called **validated** only when its fit reaches the stated threshold *and* both residual tests pass; a
# model that fails says which test failed, and its controller is then a design on an unvalidated model.

# %% tags=["parameters"]
output_dir = "../build"  # the build folder
recording = "recordings/robot-arm.csv"  # DaISy 96-009 (data/recordings)
columns = ["u", "y"]  # the input and output columns
t_column = ""  # no time column in this file: Ts below
Ts = 1.0  # not given by DaISy: 1 sample
detrend = "mean"  # MATLAB detrend's constant
validation = 0.5  # the last half for validation
orders = []  # none given: the scan below chooses
scan = [[2, 6], [2, 6], [1, 2]]  # na, nb and nk ranges scanned
method = "arx"  # least-squares ARX
roots = [0.8, 0.7]  # this chapter's choice
keep_plant_poles = True  # the model's own poles kept among the roots
integral = True  # integral action, as §6.8
monte_carlo_plants = 2000  # this chapter's choice
seed = 0  # the workbook's fixed seed

# %%
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from rgo import recording as rec_mod
from rgo import robust, rst
from rgo.workbook import figures, notebook

pd.set_option("display.float_format", "{:.4g}".format)  # tables on screen to 4 digits; the exported files keep all
run = notebook.start("08_your_recording", globals())  # checks every parameter; the shipped recording or yours
output_dir = run.output_dir
rec = rec_mod.read(rec_mod.locate(recording), u=columns[0], y=columns[1], t=t_column or None,
                   Ts=None if t_column else Ts, detrend=detrend)
pd.DataFrame({"value": [rec.source, rec.n, rec.Ts, rec.detrend, f"{rec.offsets['u']:.4g}", f"{rec.offsets['y']:.4g}"]},
             index=["file", "samples", "Ts [s]", "detrend", "offset removed from u", "offset removed from y"])

# %% [markdown]
# ## Identification: the structure, the fit and the residuals
#
# Without `orders`, every ARX structure of the scan's ranges is fitted to the estimation part and scored by its
# one-step prediction loss on the validation part; the smallest structure within 5 % of the best is taken
# (`rgo.ident.select_structure`). The fit is `compare`'s: the model simulated over the validation part, its initial
# state estimated as `compare` does by default (from rest, a lightly damped model's own transient would be scored).

# %%
res = rec_mod.identify(
    rec, validation=validation, orders=tuple(orders) or None, method=method,
    na_range=range(scan[0][0], scan[0][1] + 1), nb_range=range(scan[1][0], scan[1][1] + 1),
    nk_range=range(scan[2][0], scan[2][1] + 1),
)
print(res.verdict())
fig = rec_mod.identification_figure(res)
figures.save_figure(fig, "8.x1", output_dir)
res.scan.head(8) if res.scan is not None else None

# %% [markdown]
# The verdict above is the chapter's finding for this recording, whatever it is. A fit far above the threshold with
# residuals that fail the whiteness test is common on nearly noise-free laboratory data: the residuals are then
# dominated by what the linear model of this order leaves out, not by noise, and no ARX order removes that colour.
# The design below is then a design on an **unvalidated** model, and says so.

# %% [markdown]
# ## Design on the identified model: an RST controller and its robustness
#
# `rgo.rst.rst_design` places the roots given (fewer than the plant takes: the rest at the origin) on the identified
# A and B, with integral action as asked; the margins are python-control's, checked in `rgo.robust.margins`. A
# flexible arm has lightly damped modes (poles near the unit circle): moving them takes large gains and leaves
# almost no margin, so by default the model's own poles are kept among the closed-loop roots (`keep_plant_poles`)
# and the roots given are added to them.

# %%
plant = (res.model.A, res.model.B)
placed = [*(np.roots(res.model.A) if keep_plant_poles else []), *run["roots"]]
K = rst.rst_design(plant, placed, integral=integral, Ts=rec.Ts)
m = K.margins()
status = "validated" if res.validated else "NOT validated"
print(f"on the {status} model: modulus margin {m['modulus_margin']:.3f}, gain margin {m['gain_margin_dB']:.2f} dB, "
      f"phase margin {m['phase_margin_deg']:.1f} deg, delay margin {m['delay_margin_s']:.3g} s")
fig = rst.sensitivity_figure({"designed": K})
fig.suptitle(f"sensitivity functions on the {status} model of {Path(recording).name}")
figures.save_figure(fig, "8.x2", output_dir);

# %% [markdown]
# The Monte Carlo draws plants from the identification's own covariance (its orders from the model) and counts the
# fraction the controller, as designed, keeps stable.

# %%
mc = robust.monte_carlo(res.model.theta, res.model.cov, {"designed": K}, n=monte_carlo_plants, seed=seed,
                        na=res.model.na, nk=res.model.nk, max_roots=True)
mc

# %% [markdown]
# ## The controller exported, and the loop replayed through Appendix A's
#
# `model.json` holds the model, its offsets, its fit and residual tests and the verdict; `controller.json` and
# `controller.h` the controller with its Ts (the header's `_init` starts it bumpless). The replay runs the
# identified model in the port of Appendix A's loop (ideal converters, no clamp) with a square-wave reference; with
# integral action the port is the thesis's loop exactly, and it must give the controller's own closed loop.

# %%
out = Path(output_dir) / "recording"
out.mkdir(parents=True, exist_ok=True)
res.export(out / "model.json")
K.export(out / "controller.json", "controller")
K.export(out / "controller.h", "controller")
ref = np.repeat([1.0, -1.0, 1.0, -1.0], 100) * float(np.std(rec.y))
replay = rec_mod.replay(K, ref) if integral else None          # Appendix A's loop holds an integrator
print(f"replay through Appendix A's loop against R u = T r - S y closed on the model: max difference "
      f"{replay['difference']:.1e}" if replay else "no replay: Appendix A's loop is a loop with integral action")

# %%
if replay:  # the loop replayed, drawn
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(8, 5), constrained_layout=True)
    ax[0].plot(replay["t"], replay["r"], "k:", label="reference")
    ax[0].plot(replay["t"], replay["y"], label=f"output, the {status} model in the loop")
    ax[1].plot(replay["t"], replay["u"], "C1", label="control signal")
    ax[0].set(ylabel="y", title="the designed loop replayed (a SIMULATION on the identified model)")
    ax[1].set(xlabel="t [s]", ylabel="u")
    for a in ax:
        a.legend(loc="upper right", fontsize=8)
    figures.save_figure(fig, "8.x3", output_dir)
