# %% [markdown]
# # Exercise 4 — raise the order with Youla's parameterisation
#
# After §6.3–6.5 and §7.1–7.2 of the thesis. Starting from the minimal-order controller of §6.8 (`robust.thesis_design()`), compute the L2-optimal controllers for n_p = 0, 1, 2, 3 and give ‖G‖₂ for each as a list. Then look at what else moves: the gain and phase margins (`robust.margins`) and the high-frequency noise gain to u (`robust.noise_responses`). Which way does each go?
#
# Write your answer in the cell marked **answer**, then run the grader cell. The grader says what is right, what is wrong, and gives a hint; it never shows the answer.

# %% tags=["parameters"]
output_dir = "../../build"
strict = False

# %%

import rgo
from rgo import design, grade, robust

run = rgo.notebook.start("exercises/06c_youla_order", globals())   # checks every parameter
Ai, B, T, C = robust.thesis_design()
F0, G0, _ = C['min']

# %%
# answer
answer = None   # [||G|| for n_p = 0, 1, 2, 3]

# %% tags=["solution"]
answer = []
for n_p in range(4):
    F, G, P = design.youla(Ai, B, F0, G0, n_p)
    m = robust.margins(robust.loop(Ai, B, F, G))
    hf = robust.noise_responses(Ai, B, F, G, [12.4])['e->u'][0]
    answer.append(design.l2_norm(G))
    print(f'n_p={n_p}: ||G||={answer[-1]:.4f}  GM={m["gm_dB"][0]:.2f} dB  PM={m["pm_deg"][0]:.1f} deg  |e->u| at 12.4 Hz={hf:.3g}')

# %%
feedback = grade.youla_norms(answer)
print(feedback)
if strict:
    feedback.require()
