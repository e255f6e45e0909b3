# %% [markdown]
# # Exercise 5 — a controller against another plant
#
# After §6.4 and §7.3 of the thesis. Take the selected controller (n_p = 6) designed on model 1, and models 2–5 of Table 5.3 as the true plant. For each, say (a) whether the sufficient condition of eq 6.23 holds at every frequency (`design.mismatch_condition`), and (b) whether the closed loop is in fact stable (the roots of A(1 − z⁻¹)F + BG). Answer as a dict `{2: (holds, stable), 3: ..., 4: ..., 5: ...}`.
#
# Write your answer in the cell marked **answer**, then run the grader cell. The grader says what is right, what is wrong, and gives a hint; it never shows the answer.

# %% tags=["parameters"]
output_dir = "../../build"
strict = False

# %%
import numpy as np

import rgo
from rgo import design, grade, robust

run = rgo.notebook.start("exercises/07a_model_mismatch", globals())   # checks every parameter
Ai, B, T, C = robust.thesis_design()
F, G, _ = C['np6']

# %%
# answer
answer = None   # {2: (True/False, True/False), ...}

# %% tags=["solution"]
answer = {}
for exp in (2, 3, 4, 5):
    A_t, B_t = rgo.data.orthosis_model(exp)
    w, lhs, rhs = design.mismatch_condition(Ai, B, design.with_integrator(A_t), B_t, G, T)
    answer[exp] = (bool(np.all(lhs < rhs)), robust.max_root_magnitude(A_t, B_t, F, G) < 1)
answer

# %%
feedback = grade.mismatch_verdicts(answer)
print(feedback)
if strict:
    feedback.require()
