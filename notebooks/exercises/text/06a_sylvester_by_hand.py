# %% [markdown] nbgrader={"grade": false, "grade_id": "intro", "locked": true, "schema_version": 3, "solution": false, "task": false}
# # Assignment — the Sylvester matrix and the Diophantine equation
#
# *After §6.1–6.2, §6.5 and §6.8 of the thesis; the chapter notebook is `06_pole_placement.ipynb`. About 45 minutes, 7 points.*
#
# Pole placement solves A F + B G = T for the controller polynomials F (monic) and G. Written coefficient by coefficient it is a linear system whose matrix is the Sylvester matrix of A and B (§6.2); the thesis worked a second-order example by hand (§6.5) before designing on the orthosis model (§6.8). Here you do both, for another small plant and another Table 5.3 model.
#
# Each part has an **answer** cell (replace the `None`) and a **check** cell after it: run the check and it says what is right, what is wrong and gives a hint, never the answer. In an nbgrader course the same check cells are the autograder's tests, worth the points shown. The setup cell draws your **variant** from your student id: values other than the thesis's (so the chapter notebook does not print the answers) and other than your classmates'.

# %% [markdown] nbgrader={"grade": false, "grade_id": "student-task", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## Your variant
#
# Type your student id into the cell below as your course knows you (a string, for example `"s1234"`), then run the setup cell below: it draws your variant from the id. On the course's JupyterHub, `None` takes your user name. When nbgrader grades your notebook it uses the variant of the id you submitted under, whatever this cell says, so answer the variant the setup cell prints for your own id.

# %% nbgrader={"grade": false, "grade_id": "student", "locked": false, "schema_version": 3, "solution": true, "task": false}
student_id = None   # your student id, as a string: "s1234"
### BEGIN SOLUTION
### END SOLUTION

# %% nbgrader={"grade": false, "grade_id": "parameters", "locked": true, "schema_version": 3, "solution": false, "task": false} tags=["parameters"]
output_dir = "../../build"  # the thesis build folder

# %% nbgrader={"grade": false, "grade_id": "setup", "locked": true, "schema_version": 3, "solution": false, "task": false}
import numpy as np

from rgo import design
from rgo.course import explore, grade
from rgo.workbook import notebook

run = notebook.start("exercises/06a_sylvester_by_hand", globals())   # checks every parameter
variant = grade.variant("06a_sylvester_by_hand", student_id)
print(variant)
A, B = np.array(variant["A"]), np.array(variant["B"])       # the §6.5 example has other numbers
T = design.poly_from_roots(variant["roots"])
# for (c) and (d): a Table 5.3 model, or a plant of your teacher's
Am, Bm, Ts, name = explore.plant_of(variant["model"])
print("A =", A, " B =", B, " T =", T.round(4), f" and {name} for (c) and (d)")

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-a", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (a) the Sylvester matrix  
# *2 points*
#
# With F = 1 + f1 z⁻¹ and G = g0 + g1 z⁻¹, write A F + B G = T power by power (z⁻¹, z⁻², z⁻³) as M x = t − a for x = (f1, g0, g1). Give M as a nested list, one row per power (each entry checked to 0.001 % of its value).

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
# Solve your system for (f1, g0, g1); each is checked to 0.1 % of its value. Check it yourself: with your F and G, A F + B G must give T's coefficients (`np.convolve` multiplies polynomials).

# %% nbgrader={"grade": false, "grade_id": "answer-b", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (b) your answer
answer_b = None   # [f1, g0, g1]
### BEGIN SOLUTION
answer_b = np.linalg.solve(np.array(answer_a), T[1:] - np.r_[A[1:], 0])
F, G = np.r_[1, answer_b[0]], answer_b[1:]
print("A F + B G =", np.convolve(A, F) + np.convolve(B, G)[:4], " T =", T)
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
# The design adds an integrator to the variant's model (`Am`, `Bm` above: Â = A (1 − z⁻¹)); the orthosis models of Table 5.3 have na = nb = 4 and a delay nk = 2. How many equations and unknowns does the Sylvester system of Â F + B G = T have, for the minimal-order controller? Count them from the degrees and answer `(equations, unknowns)` (checked exactly).

# %% nbgrader={"grade": false, "grade_id": "answer-c", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (c) your answer
answer_c = None   # (equations, unknowns)
### BEGIN SOLUTION
Ai = design.with_integrator(Am)
n_f, n_g = design.degree(Bm) - 1, design.degree(Ai) - 1        # F monic: f1..f_nf; G: g0..g_ng
answer_c = (design.degree(Ai) + n_f, n_f + n_g + 1)            # the powers z^-1..z^-(deg T); the unknowns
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
# Design the minimal-order controller for the variant's model (`Am`, `Bm`, with its integrator) and the thesis's closed-loop roots 0.86, 0.77, −0.5, 0.6 ± 0.5j (`grade.THESIS_ROOTS`) with `rgo.design`; a plant of your teacher's own that takes fewer roots takes the dominant ones (`grade.placeable(grade.THESIS_ROOTS, variant["model"])`, the rest at the origin). Answer `(F, G)`; each coefficient is checked to 1e-4 % of its value. Check that the closed-loop roots are the ones you asked for.

# %% nbgrader={"grade": false, "grade_id": "answer-d", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (d) your answer
answer_d = None   # (F, G)
### BEGIN SOLUTION
answer_d = design.diophantine(Ai, Bm, design.poly_from_roots(grade.placeable(grade.THESIS_ROOTS, variant["model"])))
print("closed-loop roots:", np.sort_complex(design.characteristic_roots(Ai, Bm, *answer_d)).round(4))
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
