# %% [markdown] nbgrader={"grade": false, "grade_id": "intro", "locked": true, "schema_version": 3, "solution": false, "task": false}
# # Assignment — a controller against other plants
#
# *After §6.4 (eq 6.23) and §7.3 of the thesis; the chapter notebook is `07a_robustness.ipynb`. About 40 minutes, 7 points.*
#
# A controller is designed on one model but runs on the real leg. Eq 6.23 gives a sufficient condition for the closed loop with another plant B/A to stay stable: |G| below |T/Â| / |B/A − B̂/Â| at every frequency. The thesis designed on model 1 of Table 5.3 and tested the other models (§7.3). Here the design model is another one, and you compare the minimal-order controller with a raised-order one.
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

import rgo
from rgo import design, robust
from rgo.course import explore, grade
from rgo.workbook import notebook

run = notebook.start("exercises/07a_model_mismatch", globals())   # checks every parameter
variant = grade.variant("07a_model_mismatch", student_id)
print(variant)   # the thesis designed on model 1 with the roots 0.86, 0.77, -0.5, 0.6 +- 0.5j
A_h, B_h, Ts, name = explore.plant_of(variant["design_model"])   # a Table 5.3 model, or a plant of your teacher's
Ai, T = design.with_integrator(A_h), design.poly_from_roots(grade.placeable(variant["roots"], variant["design_model"]))
C = design.controller_family(Ai, B_h, T, max_np=int(variant["order"][2:]))
print("controllers:", list(C), "designed on", name)

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-a", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (a) eq 6.23 for the minimal-order controller  
# *2 points*
#
# For each of the other models as the true plant, does eq 6.23 hold at every frequency for the minimal-order controller `C['min']`? (`rgo.design.mismatch_condition` gives both sides.) Answer a dict `{model: True or False}`; each verdict is checked exactly.

# %% nbgrader={"grade": false, "grade_id": "answer-a", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (a) your answer
answer_a = None   # {model: True or False} for every model of variant['others']
### BEGIN SOLUTION
def holds(G, e):
    A_t, B_t = rgo.data.orthosis_model(e)
    w, lhs, rhs = design.mismatch_condition(Ai, B_h, design.with_integrator(A_t), B_t, G, T)
    return bool(np.all(lhs < rhs))

answer_a = {e: holds(C["min"][1], e) for e in variant["others"]}
answer_a
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-a", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("07a_model_mismatch", "a", answer_a, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-b", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (b) stable or not, exactly  
# *2 points*
#
# Eq 6.23 is only sufficient. Decide exactly: is each closed loop with the minimal-order controller stable? The roots of A (1 − z⁻¹) F + B G with the true A and B decide (`rgo.robust.max_root_magnitude(A, B, F, G)`). Answer a dict `{model: True or False}`; each verdict is checked exactly.

# %% nbgrader={"grade": false, "grade_id": "answer-b", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (b) your answer
answer_b = None   # {model: True or False}
### BEGIN SOLUTION
def root(order, e):
    A_t, B_t = rgo.data.orthosis_model(e)
    return robust.max_root_magnitude(A_t, B_t, *C[order][:2])

answer_b = {e: root("min", e) < 1 for e in variant["others"]}
answer_b
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-b", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("07a_model_mismatch", "b", answer_b, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-c", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (c) the raised order  
# *2 points*
#
# Now take the variant's raised-order controller (`C[variant['order']]`, the L2-optimal one of that n_p) and give, for each model, the largest magnitude of the closed-loop roots as a dict (each checked to 0.1 % of its value).

# %% nbgrader={"grade": false, "grade_id": "answer-c", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (c) your answer
answer_c = None   # {model: largest |z|}
### BEGIN SOLUTION
answer_c = {e: root(variant["order"], e) for e in variant["others"]}
answer_c
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-c", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("07a_model_mismatch", "c", answer_c, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-d", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (d) what raising the order did  
# *1 point*
#
# Which is true?
#
# - `'A'`: raising the order made eq 6.23 hold for every model, and every loop is stable
# - `'B'`: every loop is stable now, but eq 6.23 still fails for some model: it is only sufficient
# - `'C'`: some loop is still unstable
# - `'D'`: nothing changed: the same loops are stable as with the minimal order

# %% nbgrader={"grade": false, "grade_id": "answer-d", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (d) your answer
answer_d = None   # one of 'A', 'B', 'C', 'D'
### BEGIN SOLUTION
raised = {e: holds(C[variant["order"]][1], e) for e in variant["others"]}
print("eq 6.23 with the raised order:", raised)
if any(r >= 1 for r in answer_c.values()):
    answer_d = "C"
elif all((answer_c[e] < 1) == answer_b[e] for e in answer_b):
    answer_d = "D"
else:
    answer_d = "A" if all(raised.values()) else 'B'
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-d", "locked": true, "points": 1, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("07a_model_mismatch", "d", answer_d, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "total-task", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## Your total
#
# The self-checks above, added up (nbgrader's grade counts the same checks).

# %% nbgrader={"grade": false, "grade_id": "total", "locked": true, "schema_version": 3, "solution": false, "task": false}
print(grade.total("07a_model_mismatch", globals()))
