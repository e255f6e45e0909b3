# %% [markdown] nbgrader={"grade": false, "grade_id": "intro", "locked": true, "schema_version": 3, "solution": false, "task": false}
# # Assignment — the Sylvester matrix and the Diophantine equation
#
# *After §6.1–6.2, §6.5 and §6.8 of the thesis; the chapter notebook is `06_pole_placement.ipynb`. About 45 minutes, 7 points.*
#
# Pole placement solves A F + B G = T for the controller polynomials F (monic) and G. Written coefficient by coefficient it is a linear system whose matrix is the Sylvester matrix of A and B (§6.2); the thesis worked a second-order example by hand (§6.5) before designing on the orthosis model (§6.8). Here you do both, for another small plant and another Table 5.3 model.
#
# Each part has an **answer** cell (replace the `None`) and a **check** cell after it: run the check and it says what is right, what is wrong and gives a hint, never the answer. In an nbgrader course the same check cells are the autograder's tests, worth the points shown. The setup cell holds this assignment's variant: values other than the thesis's, so the chapter notebook does not print the answers.

# %% nbgrader={"grade": false, "grade_id": "parameters", "locked": true, "schema_version": 3, "solution": false, "task": false} tags=["parameters"]
output_dir = "../../build"

# %% nbgrader={"grade": false, "grade_id": "setup", "locked": true, "schema_version": 3, "solution": false, "task": false}
import numpy as np

import rgo
from rgo import design, grade

run = rgo.notebook.start("exercises/06a_sylvester_by_hand", globals())   # checks every parameter
variant = {"A": [1.0, -1.3, 0.42], "B": [0.0, 1.0, 0.4], "roots": [0.5, 0.4 + 0.3j, 0.4 - 0.3j], "model": 2}
A, B = np.array(variant["A"]), np.array(variant["B"])       # the §6.5 example has other numbers
T = design.poly_from_roots(variant["roots"])
print("A =", A, " B =", B, " T =", T.round(4))

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-a", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (a) the Sylvester matrix  
# *2 points*
#
# With F = 1 + f1 z⁻¹ and G = g0 + g1 z⁻¹, write A F + B G = T power by power (z⁻¹, z⁻², z⁻³) as M x = t − a for x = (f1, g0, g1). Give M as a nested list, one row per power.

# %% nbgrader={"grade": false, "grade_id": "answer-a", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (a) your answer
answer_a = None   # [[...], [...], [...]]
### BEGIN SOLUTION
answer_a = [[1.0, B[1], 0.0],
            [A[1], B[2], B[1]],
            [A[2], 0.0, B[2]]]
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-a", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06a_sylvester_by_hand", "a", answer_a, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-b", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (b) solve it by hand  
# *2 points*
#
# Solve your system for (f1, g0, g1) and compare with `rgo.design.diophantine(A, B, T)`.

# %% nbgrader={"grade": false, "grade_id": "answer-b", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (b) your answer
answer_b = None   # [f1, g0, g1]
### BEGIN SOLUTION
answer_b = np.linalg.solve(np.array(answer_a), T[1:] - np.r_[A[1:], 0])
print("by hand:", answer_b, " rgo:", design.diophantine(A, B, T))
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-b", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06a_sylvester_by_hand", "b", answer_b, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-c", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (c) the size for the orthosis  
# *1 point*
#
# The orthosis models of Table 5.3 have na = nb = 4 and a delay nk = 2, and the design adds an integrator (Â = A (1 − z⁻¹)). How many equations and unknowns does the Sylvester system have for the variant's model? Answer `(equations, unknowns)`; count first, then check with `rgo.design.sylvester`.

# %% nbgrader={"grade": false, "grade_id": "answer-c", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (c) your answer
answer_c = None   # (equations, unknowns)
### BEGIN SOLUTION
Am, Bm = rgo.data.orthosis_model(variant["model"])
answer_c = design.sylvester(design.with_integrator(Am), Bm).shape
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-c", "locked": true, "points": 1, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06a_sylvester_by_hand", "c", answer_c, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-d", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (d) the controller with rgo.design  
# *2 points*
#
# Design the minimal-order controller for the variant's model (`rgo.data.orthosis_model`, with its integrator) and the thesis's closed-loop roots 0.86, 0.77, −0.5, 0.6 ± 0.5j (`grade.THESIS_ROOTS`). Answer `(F, G)` and check that the closed-loop roots are the ones you asked for.

# %% nbgrader={"grade": false, "grade_id": "answer-d", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (d) your answer
answer_d = None   # (F, G)
### BEGIN SOLUTION
Ai = design.with_integrator(Am)
answer_d = design.diophantine(Ai, Bm, design.poly_from_roots(grade.THESIS_ROOTS))
print("closed-loop roots:", np.sort_complex(design.closed_loop_roots(Ai, Bm, *answer_d)).round(4))
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-d", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06a_sylvester_by_hand", "d", answer_d, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "total-task", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## Your total
#
# The self-checks above, added up (nbgrader's grade counts the same checks).

# %% nbgrader={"grade": false, "grade_id": "total", "locked": true, "schema_version": 3, "solution": false, "task": false}
print(grade.total("06a_sylvester_by_hand", globals()))
