# %% [markdown]
# # Exercise 2 — the Sylvester matrix by hand
#
# After §6.1–6.2 of the thesis. For the plant B/A = (z⁻¹ − 0.1z⁻²)/(1 − 1.065z⁻¹ + 0.0833z⁻²) of §6.5, write the matrix M of A F + B G = T in the unknowns (f1, g0, g1), one row per power z⁻¹, z⁻², z⁻³, as a nested list. Then solve M x = t − a for T with roots 0.8, 0.6 ± 0.4j and check your F and G against `rgo.design.diophantine`.
#
# Write your answer in the cell marked **answer**, then run the grader cell. The grader says what is right, what is wrong, and gives a hint; it never shows the answer.

# %% tags=["parameters"]
output_dir = "../../build"
strict = False

# %%
import numpy as np

import rgo
from rgo import design, grade

run = rgo.notebook.start("exercises/06a_sylvester_by_hand", globals())   # checks every parameter
A = np.array([1, -1.065, 0.0833])
B = np.array([0, 1, -0.1])

# %%
# answer
answer = None   # [[...], [...], [...]]

# %% tags=["solution"]
answer = [[1.0, 1.0, 0.0], [-1.065, -0.1, 1.0], [0.0833, 0.0, -0.1]]
T = design.poly_from_roots([0.8, 0.6 + 0.4j, 0.6 - 0.4j])
x = np.linalg.solve(np.array(answer), T[1:] - np.r_[A[1:], 0])
print('by hand:', x, ' rgo:', design.diophantine(A, B, T))

# %%
feedback = grade.sylvester_matrix(answer, A, B)
print(feedback)
if strict:
    feedback.require()
