# %% [markdown] nbgrader={"grade": false, "grade_id": "intro", "locked": true, "schema_version": 3, "solution": false, "task": false}
# # Assignment — ARX identification and validation
#
# *After §5.1.3 and §5.5–5.8 of the thesis; the chapter notebook is `05b_orthosis_identification.ipynb`. About 45 minutes, 7 points.*
#
# The thesis identified ARX models of the orthosis from PRBS experiments, chose their structure by the loss against the number of parameters, and compared the models of different experiments. Here you do it for another experiment than the one the thesis designed on, and validate the model on the other recordings. The thesis ran experiments 1–3 with the orthosis unloaded, at different PRBS amplitudes, and 4 and 5 with a person in it (§5.5). The recordings are SYNTHETIC: generated from the thesis's Table 5.3 models with documented noise (`make data`), since the thesis's own recordings are not available.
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

from rgo import ident
from rgo.course import grade
from rgo.workbook import notebook

run = notebook.start("exercises/05_arx_structure", globals())   # checks every parameter
variant = grade.variant("05_arx_structure", student_id)
print(variant)   # the thesis designed on experiment 1
u, y = grade.exercise_data(variant["exp"])   # SYNTHETIC PRBS recording
Ts = 0.04   # its sampling time (s), the thesis's
n = int(variant["split"] * len(u))   # the models are estimated on u[:n], y[:n] and judged on the rest
print(f"{len(u)} samples of experiment {variant['exp']}, u from {np.min(u):g} to {np.max(u):g} V; the first {n} to "
      "estimate")

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-a", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (a) choose the structure  
# *2 points*
#
# Estimate ARX models on the first `n` samples of the recording (the variant's `split` of it) and judge them by their loss on the rest, over na, nb in 1…6 and nk in 1…3 (`rgo.ident.order_scan(u_est, y_est, u_val, y_val, range(1, 7), range(1, 7), range(1, 4), Ts)`, with the recording's sampling time `Ts`). Give the smallest structure whose validation loss is within 2 % of the best as a tuple `(na, nb, nk)`. It is checked against the scan: its loss within 2 % of the best, at most one parameter more than the smallest such structure, and the delay the data show.

# %% nbgrader={"grade": false, "grade_id": "answer-a", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (a) your answer
answer_a = None   # (na, nb, nk)
### BEGIN SOLUTION
scan = ident.order_scan(u[:n], y[:n], u[n:], y[n:], range(1, 7), range(1, 7), range(1, 4), Ts)
answer_a = ident.select_structure(scan, tolerance=0.02)
scan.sort_values("loss_val").head()
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-a", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("05_arx_structure", "a", answer_a, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-b", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (b) estimate the model  
# *2 points*
#
# Estimate that structure by least squares on the first `n` samples (`rgo.ident.arx(u, y, na, nb, nk, Ts)`, or the normal equations of §5.1.3 yourself). Answer `(A, B)`: A with its leading 1, B with its delay as leading zeros. Each coefficient is checked to 0.1 % of its value (or 1e-6).

# %% nbgrader={"grade": false, "grade_id": "answer-b", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (b) your answer
answer_b = None   # (A, B) as arrays in powers of z^-1
### BEGIN SOLUTION
model = ident.arx(u[:n], y[:n], *answer_a, Ts)
answer_b = (model.A, model.B)
model.A.round(4), model.B.round(5)
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-b", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("05_arx_structure", "b", answer_b, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-c", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (c) validate on the other experiments  
# *2 points*
#
# Simulate the model (from rest, `rgo.ident.simulate`) on the input of each other experiment of the variant and give its fit to that experiment's output, 100 (1 − ‖y − ŷ‖ / ‖y − ȳ‖) (`rgo.ident.fit_percent`), as a dict `{experiment: fit}`; each fit is checked to 0.5 percentage points.

# %% nbgrader={"grade": false, "grade_id": "answer-c", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (c) your answer
answer_c = None   # {experiment: fit %, ...} for every experiment of variant['others']
### BEGIN SOLUTION
answer_c = {}
for e in variant["others"]:
    ue, ye = grade.exercise_data(e)
    answer_c[e] = ident.fit_percent(ye, ident.simulate(answer_b[0], answer_b[1], ue))
answer_c
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-c", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("05_arx_structure", "c", answer_c, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-d", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (d) what the validation says  
# *1 point*
#
# Which of the other experiments does the model explain best? Answer its number (one of `variant['others']`).
#
# *For discussion (not graded):* what do the poorer fits tell you about designing one controller for the orthosis with and without a person in it?

# %% nbgrader={"grade": false, "grade_id": "answer-d", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (d) your answer
answer_d = None   # an experiment number
### BEGIN SOLUTION
answer_d = max(answer_c, key=answer_c.get)
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-d", "locked": true, "points": 1, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("05_arx_structure", "d", answer_d, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "total-task", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## Your total
#
# The self-checks above, added up (nbgrader's grade counts the same checks).

# %% nbgrader={"grade": false, "grade_id": "total", "locked": true, "schema_version": 3, "solution": false, "task": false}
print(grade.total("05_arx_structure", globals()))
