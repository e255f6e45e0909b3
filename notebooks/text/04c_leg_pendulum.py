# %% [markdown]
# # Chapter 4c — the leg as a pendulum
#
# Reproduces **§4.10–4.11**: the Lagrange model of the leg (eq 4.37–4.45) with its printed parameters and the
# theoretical matrices of eq 4.46; the initial angle from the hip potentiometer by both of the thesis's methods; inertia
# and friction fitted to a release recording over the first 5 s (the thesis varied them by hand until the decay envelope
# matched, Fig 4.26, and arrived at eq 4.47); the stiction tail; the back-calculated inertia and friction of eq 4.48–4.49;
# and the claim that the linearised model holds up to about 30°.
#
# **The release recording is SYNTHETIC** (`data/synthetic/synthetic_leg_release.csv`, made by `make data`): the
# nonlinear pendulum with the identified eq 4.47 (k = P/M = 14.5 s⁻², c = N/M = 0.7 s⁻¹) plus Coulomb friction and
# stiction, read through a pot with offset, gain and noise at 10 ms; its header gives every setting. Fitting it tests the
# method, and cannot confirm eq 4.47, which generated it.
#
# What you may change, in the parameters cell below: `fit_window_s`, the length of the release fitted, and
# `release_angles_deg`, the angles the small-angle model is tried from. A run with values other than the thesis's is
# marked VARIANT at the top and wherever its numbers appear; its claims are reported beside the printed numbers, not
# enforced.

# %% tags=["parameters"]
output_dir = "../build"  # the thesis build folder
fit_window_s = 5.0  # §4.11 (first 5 s)
release_angles_deg = [5, 10, 15, 20, 30, 40, 50, 60]  # the workbook's choice around §4.11's 30 deg

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import rgo
from rgo import pendulum
from rgo.workbook import figures, ledger, notebook, synthetic

run = notebook.start("04c_leg_pendulum", globals())  # checks every parameter; a thesis run or a variant
output_dir = run.output_dir
L = run.ledger(chapter=4)
q = rgo.data.inputs("chapter4_leg_inputs")
leg = pendulum.Leg(
    m=q["leg_mass_kg"], a1=q["cog_distance_m"], J1=q["leg_inertia_kg_m2"], C1=q["friction_N_Nms"], g=q["gravity_m_s2"]
)

# %% [markdown]
# ## The theoretical model (eq 4.46)
#
# M = J₁ + m a₁², P = m g a₁, N = C₁. The thesis prints m a₁² = 6.94 where 13 × 0.73² = 6.93, and carries it into
# M = 7.79 and 1/M = 0.128; its A-matrix entry −P/M = −11.90 follows from the rounded 93.10 × 0.128 = 11.92, where
# the printed inputs give −11.97. All four lie inside what the rounding of the printed inputs allows (the mass is
# printed to the whole kilogram), so they are reproduced, not slips. The damping entry −0.05 follows from nothing
# printed: with N = 0.283 (the thesis gives N although it calls C₁ unknown), −N/M = −0.036.
#
# Each of these is given the interval that the rounding of its printed inputs allows (m = 13 kg to ±0.5 kg,
# a₁ = 0.73 m to ±0.005 m, J₁, C₁ and g to their last digits), propagated by `ledger.named_spread`.

# %%
leg_in = dict(m=q["leg_mass_kg"], a1=q["cog_distance_m"], J1=q["leg_inertia_kg_m2"], C1=q["friction_N_Nms"],
              g=q["gravity_m_s2"])


def leg_spread(f):
    """How far f(leg) may move over the rounding of the leg's printed inputs."""
    return ledger.named_spread(lambda **v: f(pendulum.Leg(**v)), **leg_in)


spread = {k: leg_spread(f) for k, f in (("ma2", lambda g: g.m * g.a1**2), ("M", lambda g: g.M),
                                        ("Minv", lambda g: 1 / g.M), ("P", lambda g: g.P),
                                        ("am21", lambda g: g.state_space()[0][1, 0]),
                                        ("am22", lambda g: g.state_space()[0][1, 1]))}

# %%
am, bm = leg.state_space()
L.claim(
    "4.11-ma2", spread=spread["ma2"],
    reproduced=leg.m * leg.a1**2,
    note=f"13 x 0.73^2 = {leg.m * leg.a1**2:.4f} from the printed inputs, where 6.94 is printed; a whole-kilogram "
         f"mass allows +- {spread['ma2']:.2f}, so 6.94 may come from the unrounded mass or a1",
)
L.claim(
    "4.11-M", spread=spread["M"],
    reproduced=leg.M,
    note=f"0.849 + {leg.m * leg.a1**2:.4f} = {leg.M:.4f}; 7.79 follows from 6.94, inside the inputs' "
         f"+- {spread['M']:.2f}",
)
L.claim(
    "4.11-Minv", spread=spread["Minv"],
    reproduced=1 / leg.M,
    note=f"1/{leg.M:.4f} = {1 / leg.M:.4f}; 0.128 = 1/7.79, inside the inputs' +- {spread['Minv']:.4f}",
)
L.claim("4.11-P", reproduced=leg.P, spread=spread["P"])
L.claim(
    "4.11-am21", spread=spread["am21"],
    reproduced=am[1, 0],
    note=f"-P/M = {am[1, 0]:.3f} (+- {spread['am21']:.2f} from the inputs' rounding); the printed -11.90 is "
         f"-93.10 x 0.128 = {-93.10 * 0.128:.3f} with the rounded 1/M",
)
L.claim(
    "4.11-am22", spread=spread["am22"],
    reproduced=am[1, 1],
    expect="discrepancy", cause="unknown",
    note=f"-N/M = -0.283/{leg.M:.3f} = {am[1, 1]:.4f} (and -0.283 x 0.128 = {-0.283 * 0.128:.4f}); -0.05 follows from "
         "no printed number",
)
pd.DataFrame(am, columns=["theta", "theta'"], index=["theta'", "theta''"])

# %% [markdown]
# ## The initial angle, by both methods
#
# Method 1: the pot read upright and at the release position, the difference divided by the pot gain. Method 2: the
# first sample of the swing minus the mean of the whole recording, divided by the pot gain. The pot gain is the 3.71 V/rad
# of §6.7. Method 2 is biased when the swing is not centred on the upright reading (here the stiction leaves the leg
# resting off zero) and when the recording includes the hold before the release.

# %%
rel = rgo.data.read_csv(rgo.data.path("synthetic", "synthetic_leg_release.csv"))
up = rgo.data.read_csv(rgo.data.path("synthetic", "synthetic_leg_upright.csv"))
print("\n".join(rel.attrs["comments"]))
gain = float(rgo.data.printed("6.7-pot-gain"))
t, v = rel.t_s.values, rel.pot_V.values
hold, swing_ = t < 0, t >= 0
theta0_m1 = (v[hold].mean() - up.pot_V.mean()) / gain
theta0_m2 = (v[swing_][0] - v[swing_].mean()) / gain
truth = synthetic.TRUTH["leg"]
pd.DataFrame(
    {
        "method [-]": ["1: release - upright", "2: first sample - mean", "generating value"],
        "initial angle [deg]": np.degrees([theta0_m1, theta0_m2, np.radians(truth["theta0_deg"])]),
    }
)

# %% [markdown]
# ## Inertia and friction from the swing (Fig 4.26)
#
# The thesis's procedure, done by least squares: the linear damped model fitted to the first 5 s (release angle, k = P/M,
# c = N/M and the pot offset). Then, beyond the thesis, the model that generated the data (sin θ, viscous and Coulomb
# friction) fitted the same way, which must recover the generating k and c within its 95 % intervals. The linear fit is
# biased: it reads the Coulomb friction's constant-rate decay as extra viscous damping.

# %%
angle = (v - up.pot_V.mean()) / gain
w = (t >= 0) & (t <= fit_window_s)
lin = pendulum.fit_swing(t[w], angle[w], linear=True)
full = pendulum.fit_swing(t[w], angle[w], linear=False, with_coulomb=True)
rows = []
for name in ("k", "c"):
    for label, f in (("linear (thesis)", lin), ("sin + Coulomb", full)):
        rows.append(
            {
                "model [-]": label,
                "parameter [-]": name,
                "fitted [-]": f[name],
                "standard error [-]": f.error(name),
                "generating value [-]": truth[name],
            }
        )
    lo, hi = full[name] - 1.96 * full.error(name), full[name] + 1.96 * full.error(name)
    if not lo <= truth[name] <= hi:
        raise AssertionError(f"the full model does not recover {name}: {truth[name]} outside [{lo:.4g}, {hi:.4g}]")
fits = pd.DataFrame(rows)
figures.save_table(fits, "4.x2", output_dir);

# %% [markdown]
# The linear fit's k and c are the entries of eq 4.47's a_m. Fitted to a recording that eq 4.47 itself generated, they cannot confirm the thesis's numbers, so the ledger records them as unverifiable:

# %%
L.claim(
    "4.11-am21-identified",
    reproduced=-lin["k"],
    expect="unverifiable",
    basis="synthetic: data/synthetic/synthetic_leg_release.csv",
    note="fitted to the SYNTHETIC recording, which eq 4.47 itself generated; the thesis's recording is lost",
)
L.claim(
    "4.11-am22-identified",
    reproduced=-lin["c"],
    expect="unverifiable",
    basis="synthetic: data/synthetic/synthetic_leg_release.csv",
    note="fitted to the SYNTHETIC recording, which eq 4.47 itself generated; the linear fit overestimates c (Coulomb "
         "friction)",
)
fits

# %%
fig, ax = plt.subplots()
ax.plot(t, angle, lw=0.8, label="recording (SYNTHETIC)")
tt = t[t >= 0]
ax.plot(
    tt,
    pendulum.swing(tt, lin["theta0"], lin["k"], lin["c"], linear=True) + lin["offset"],
    "--",
    label=f"linear fit over {fit_window_s:g} s: k = {lin['k']:.2f}, c = {lin['c']:.2f}",
)
k_printed, c_printed = -rgo.data.printed("4.11-am21-identified"), -rgo.data.printed("4.11-am22-identified")
ax.plot(tt, pendulum.swing(tt, lin["theta0"], k_printed, c_printed, linear=True) + lin["offset"], ":", lw=1.2,
        label=f"eq 4.47 as printed (the thesis's model): k = {k_printed:g}, c = {c_printed:g}")
ax.axvline(fit_window_s, color="0.6", lw=0.8)
ax.set(xlabel="t [s]", ylabel="hip angle [rad]",
       title="Fig 4.26: leg released; a consistency check, not a validation:\nthe fit to a SYNTHETIC recording "
             "that eq 4.47's model generated")
ax.legend()
figures.save_figure(fig, "4.26", output_dir);

# %% [markdown]
# ## The stiction tail
#
# After about 5 s the decay is no longer exponential: Coulomb friction takes a fixed amount of amplitude per half-cycle
# and stiction finally holds the leg off centre. The tail is quantified by the time the leg stops, the angle it rests
# at, and the share of the remaining amplitude the linear fit fails to explain after the fit window.

# %%
moving = np.abs(np.gradient(pendulum.swing(tt, full["theta0"], full["k"], full["c"], full["coulomb"]), tt)) > 1e-3
t_stop = tt[np.flatnonzero(moving)[-1]] if moving.any() else 0.0
rest = angle[t > t_stop + 0.5].mean()
late = (t > fit_window_s) & (t < t_stop)
lin_all = pendulum.swing(tt, lin["theta0"], lin["k"], lin["c"], linear=True) + lin["offset"]  # t = 0 is the release
resid = angle[late] - lin_all[late[t >= 0]]
tail = pd.DataFrame(
    {
        "quantity [-]": [
            "leg stops at [s]",
            "resting angle [deg]",
            "Coulomb friction per unit M [rad/s^2]",
            "rms misfit of the linear fit after the window [deg]",
        ],
        "value [-]": [t_stop, np.degrees(rest), full["coulomb"], np.degrees(np.sqrt(np.mean(resid**2)))],
    }
)
tail

# %% [markdown]
# ## Back-calculated inertia and friction (eq 4.48–4.49)
#
# Eq 4.48 sets P/M = 14.5 and eq 4.49 sets N/M = 0.7. From them the thesis quotes an inertia of 1.77 kg m² and a
# friction of 4.73. With P = 93.1, eq 4.48 gives M = 6.42 and so J₁ = M − m a₁² = −0.51 kg m², which is impossible, while
# the b_m = 0.12 of eq 4.47 gives M = 8.33 and J₁ = 1.41: eq 4.47 is not consistent with its own definitions. The friction
# C₁ = 0.7 M is 4.49 or 5.83 N m s/rad by the two M. 1.77 follows from none of these; 4.73 lies within what the
# rounding of the one-decimal 0.7 (and of m, a₁, g and 14.5) allows of the first.

# %%
k47, c47, b47 = (
    -rgo.data.printed("4.11-am21-identified"),
    -rgo.data.printed("4.11-am22-identified"),
    rgo.data.printed("4.11-bm-identified"),
)
M_from_a, M_from_b = leg.P / k47, 1 / b47
back_in = dict(leg_in, k=rgo.data.printed("4.11-am21-identified"), c=rgo.data.printed("4.11-am22-identified"))
back = {name: ledger.named_spread(lambda k, c, f=f, **v: f(pendulum.Leg(**v), -k, -c), **back_in) for name, f in (
    ("inertia", lambda g, k, c: g.P / k - g.m * g.a1**2), ("friction", lambda g, k, c: c * g.P / k),
    ("bm", lambda g, k, c: k / g.P))}  # eq 4.47 prints a_m's entries -14.5 and -0.7
cands = pd.DataFrame(
    {
        "M from [-]": ["eq 4.48 (P/M = 14.5)", "b_m = 0.12"],
        "M [kg m^2]": [M_from_a, M_from_b],
        "J1 = M - m a1^2 [kg m^2]": [M_from_a - leg.m * leg.a1**2, M_from_b - leg.m * leg.a1**2],
        "C1 = 0.7 M [N m s/rad]": [c47 * M_from_a, c47 * M_from_b],
    }
)
L.claim(
    "4.11-inertia-back",
    reproduced=M_from_a - leg.m * leg.a1**2,
    spread=back["inertia"],
    expect="discrepancy", cause="unknown",
    note=f"J1 = P/14.5 - m a1^2 = {M_from_a - leg.m * leg.a1**2:.2f} (negative); with M = 1/0.12, "
         f"{M_from_b - leg.m * leg.a1**2:.2f}; "
    "1.77 follows from neither, and eq 4.47's a_m and b_m imply different M",
)
L.claim(
    "4.11-friction-back",
    reproduced=c47 * M_from_a,
    spread=back["friction"],
    note=f"C1 = 0.7 M = {c47 * M_from_a:.2f} +- {back['friction']:.2f} (M = P/14.5; the one-decimal 0.7 alone allows "
         f"7 %), or {c47 * M_from_b:.2f} with M = 1/0.12: 4.73 is inside the first",
)
L.claim(
    "4.11-bm-identified",
    reproduced=1 / M_from_a,
    spread=back["bm"],
    expect="discrepancy", cause="unknown",
    note=f"if P/M = 14.5 with P = {leg.P:.2f}, then 1/M = {1 / M_from_a:.3f}, not 0.12: eq 4.47 is inconsistent with "
    "P, and which of its numbers is wrong nothing printed shows",
)
cands

# %% [markdown]
# ## How far does the small-angle model hold? (§4.11: "up to about 30°")
#
# The linear and the nonlinear (sin θ) models, both with eq 4.47's k and c and no Coulomb friction, released from each
# angle; the error is the rms difference over the fit window relative to the release angle, and the period error the
# lengthening of the nonlinear swing's first period. "About 30°" is a judgement, not a computation; the numbers say what
# it means.

# %%
tg = np.arange(0, fit_window_s, 0.01)


def first_period(theta):
    # time of the first upward zero crossing (one period after a release from rest), interpolated
    i = np.flatnonzero((theta[:-1] < 0) & (theta[1:] >= 0))[0]
    return tg[i] - theta[i] * (tg[i + 1] - tg[i]) / (theta[i + 1] - theta[i])


rows = []
for a in release_angles_deg:
    lin_s = pendulum.swing(tg, np.radians(a), k47, c47, linear=True)
    non_s = pendulum.swing(tg, np.radians(a), k47, c47)
    rows.append(
        {
            "release angle [deg]": a,
            "rms error / release angle [%]": 100 * np.sqrt(np.mean((lin_s - non_s) ** 2)) / np.radians(a),
            "period lengthening [%]": 100 * (first_period(non_s) / first_period(lin_s) - 1),
        }
    )
small = pd.DataFrame(rows)

# %% [markdown]
# §4.11 takes the linear model as good up to about 30°; how far off it is there:

# %%
e30 = float(np.interp(30, small["release angle [deg]"], small["rms error / release angle [%]"]))
L.claim(
    "4.11-small-angle-limit",
    expect="unverifiable",
    basis="simulation: the linear and the sin-theta leg models (eq 4.47) released from each angle",
    note=f"a judgement: at 30 deg the linear model's rms error over {fit_window_s:g} s is {e30:.1f} % of the release "
         "angle",
);

# %% [markdown]
# Fig 4.x3 draws both measures against the release angle:

# %%
fig, ax = plt.subplots()
ax.plot(small["release angle [deg]"], small["rms error / release angle [%]"], "o-", label="rms error over the window")
ax.plot(small["release angle [deg]"], small["period lengthening [%]"], "s--", label="first-period lengthening")
ax.axvline(30, color="0.6", lw=0.8)
ax.set(xlabel="release angle [deg]", ylabel="[%]", title="Fig 4.x3: linear against nonlinear pendulum")
ax.legend()
figures.save_figure(fig, "4.x3", output_dir)
L.save()
small
