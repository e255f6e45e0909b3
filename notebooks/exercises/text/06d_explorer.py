# %% [markdown]
# # The pole-placement explorer
#
# For §6.3–6.8 and §7.1: choose the closed-loop roots (three real ones, and a complex pair as magnitude and angle), the
# Youla order n_p (−1 for the minimal order) and the plant, and watch the design respond: the step response and the
# control effort, the pole-zero map (plant, controller and closed-loop roots against the unit circle), the loop's Bode
# magnitude and phase with its crossings marked, its Nyquist plot with the modulus-margin circle around −1, and the
# sensitivity functions, each named in words: the output sensitivity |d → y| (d a disturbance at the output), the
# complementary sensitivity |n → y| (n a noise on the measurement) and the input sensitivity |d → u|, against the
# modulus-margin (0.5) and delay-margin (one sample) templates. Under the plots: the margins in words and the controller's coefficients.
#
# The plant is one of the orthosis models of Table 5.3 (1–5), or a plant of your own: set `model = "own"` and give
# `plant_A`, `plant_B` (coefficients in ascending powers of z⁻¹, B with its delay as a leading 0) and `plant_Ts` (s).
# The explorer adds the integrator, so T may have up to deg A + deg B roots; a plant that takes fewer than the sliders
# give keeps the dominant (slowest) ones, leaves the fastest at the origin, greys their sliders out and says so. An
# open-loop unstable plant is fine: the margins line then says how many poles lie outside the unit circle and how
# often the Nyquist curve encircles −1. The step plot's length follows the slowest root, and the first design is the
# given one exactly (the sliders move from it). A slider's number can be typed into: click it, type a value, press
# Enter (the angles are in degrees).
#
# The sliders work wherever this notebook runs with a live kernel: in the live book (this page's "Open the live
# explorer" opens them in your browser with one click) and in JupyterLab. Run without a live kernel, the same plots
# are drawn for the parameter values given (poles as [re, im] pairs), with `live = False` (no sliders, since no one
# is there to move them).

# %% tags=["parameters"]
output_dir = "../../build"  # the thesis build folder
poles = [[0.86, 0], [0.77, 0], [-0.5, 0], [0.6, 0.5], [0.6, -0.5]]  # §6.8
n_p = 6  # §7.2 (the selected controller)
model = 1  # §6.8 (model 1)
plant_A = [1, -1.5, 0.7]  # the workbook's example of a plant of one's own
plant_B = [0, 1, 0.5]  # the workbook's example of a plant of one's own
plant_Ts = 0.1  # the workbook's example of a plant of one's own
live = True  # the sliders (False in a batch run, which has no one to move them)

# %%
from rgo.course import explore
from rgo.workbook import figures, notebook

run = notebook.start("exercises/06d_explorer", globals())   # checks every parameter
roots = run["poles"]   # checked, as complex numbers
own = explore.Plant(plant_A, plant_B, plant_Ts)
plant = own if model == "own" else model

# %% [markdown]
# ## The design for the given parameters

# %%
fig, metrics = explore.draw(roots, n_p, plant)
figures.show(fig)
print(explore.margins_line(metrics, n_p, plant))
print(explore.coefficients_text(metrics["F"], metrics["G"], metrics["H"]))

# %% [markdown]
# ## The controls (live: in your browser or in JupyterLab)
#
# The plant menu offers your plant beside the five models of Table 5.3. Another plant can be typed into the box
# "your plant", as `A=[1, -1.5, 0.7]; B=[0, 1, 0.5]; Ts=0.1` or as a python-control transfer function,
# `tf([12], [0.25, 1, 0]); Ts=0.04` (continuous, sampled through a zero-order hold) or `tf([0.5, 1], [1, -1.6, 0.64],
# 0.1)` (discrete); press Enter and it joins the menu, chosen.

# %%
explore.widget(roots, n_p, plant, plant=own) if live else "live = False: no controls in a batch run"
