# %% [markdown]
# # The pole-placement explorer
#
# For §6.3–6.8 and §7.1: choose the closed-loop roots (three real ones, and a complex pair as magnitude and angle), the
# Youla order n_p (−1 for the minimal order) and the plant (Table 5.3, models 1–5), and watch the step response, the
# control effort, the loop's Bode magnitude and Nyquist plot, ‖G‖₂ and the gain, phase and modulus margins move.
# Run in JupyterLab (`make lab`) for the sliders; under papermill the same plots are drawn for the parameter values
# given (poles as [re, im] pairs). A batch run passes `-p live False`: it has no one to move the sliders, and
# executing a cell that shows live widgets can hang nbclient (papermill's executor) once in a while.

# %% tags=["parameters"]
output_dir = "../../build"
poles = [[0.86, 0], [0.77, 0], [-0.5, 0], [0.6, 0.5], [0.6, -0.5]]
n_p = 6
model = 1
live = True

# %%
import rgo
from rgo import explore

run = rgo.notebook.start("exercises/06d_explorer", globals())   # checks every parameter
roots = run["poles"]   # checked, as complex numbers

# %% [markdown]
# ## The design for the given parameters

# %%
fig, metrics = explore.draw(roots, n_p, model)
rgo.figures.show(fig)
metrics

# %% [markdown]
# ## The controls (live in JupyterLab)

# %%
explore.widget(roots, n_p, model) if live else "live = False: no controls in a batch run"
