# %% [markdown]
# # Exercise 3 — choose the closed-loop poles
#
# After §6.7–6.8 of the thesis. Model 1 of Table 5.3 with an integrator is the design plant. Choose five closed-loop roots (a list; complex ones in conjugate pairs) so that the closed loop r → y has a bandwidth between 0.4 and 0.6 Hz, settles within 2 % in under 2 s, and overshoots by less than 5 %. `rgo.grade.step_metrics(roots)` tells you the three numbers for any choice.
#
# Write your answer in the cell marked **answer**, then run the grader cell. The grader says what is right, what is wrong, and gives a hint; it never shows the answer.

# %% tags=["parameters"]
output_dir = "../../build"
strict = False

# %%

import rgo
from rgo import grade

run = rgo.notebook.start("exercises/06b_closed_loop_poles", globals())   # checks every parameter
print(grade.step_metrics([0.9, 0.9, -0.5, 0.6 + 0.5j, 0.6 - 0.5j]))

# %%
# answer
answer = None   # [r1, r2, r3, r4, r5]

# %% tags=["solution"]
answer = [0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j]   # the thesis's choice
print(grade.step_metrics(answer))

# %%
feedback = grade.pole_choice(answer)
print(feedback)
if strict:
    feedback.require()
