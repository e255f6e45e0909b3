# %% [markdown]
# # Exercise 1 — choose an ARX structure
#
# After §5.1.3 and §5.13 of the thesis. The recording below is the (SYNTHETIC) PRBS experiment 1 of the orthosis, sampled at 40 ms. Estimate ARX models on the first half and judge them on the second, over na, nb in 1…6 and nk in 1…3 (`rgo.ident.order_scan`). Give the structure you would choose as a tuple `(na, nb, nk)`: the smallest one whose validation loss is as good as it gets.
#
# Write your answer in the cell marked **answer**, then run the grader cell. The grader says what is right, what is wrong, and gives a hint; it never shows the answer.

# %% tags=["parameters"]
output_dir = "../../build"
strict = False

# %%

import rgo
from rgo import grade, ident

run = rgo.notebook.start("exercises/05_arx_structure", globals())   # checks every parameter
u, y = grade.exercise_data(1)
print(len(u), 'samples')

# %%
# answer
answer = None   # (na, nb, nk)

# %% tags=["solution"]
half = len(u) // 2
scan = ident.order_scan(u[:half], y[:half], u[half:], y[half:])
answer = ident.select_structure(scan, tolerance=0.02)
scan.head()

# %%
feedback = grade.arx_structure(answer)
print(feedback)
if strict:
    feedback.require()
