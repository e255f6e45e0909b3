# %% [markdown] nbgrader={"grade": false, "grade_id": "intro", "locked": true, "schema_version": 3, "solution": false, "task": false}
# # Assignment — closed-loop roots for a specification
#
# *After §6.6–6.8 of the thesis; the chapter notebook is `06_pole_placement.ipynb`. About 45 minutes, 7 points.*
#
# The thesis chose five closed-loop roots for the orthosis (model 1 of Table 5.3 with an integrator) by the bandwidth and smoothness it wanted (§6.8). Here the specification is faster than the thesis's: its roots do not meet it, and you choose your own. `grade.step_metrics(roots)` gives the bandwidth (Hz), the 2 % settling time (s) and the overshoot (%) of the closed loop r → y for any five roots.
#
# Each part has an **answer** cell (replace the `None`) and a **check** cell after it: run the check and it says what is right, what is wrong and gives a hint, never the answer. In an nbgrader course the same check cells are the autograder's tests, worth the points shown. The setup cell holds this assignment's variant: values other than the thesis's, so the chapter notebook does not print the answers.

# %% nbgrader={"grade": false, "grade_id": "parameters", "locked": true, "schema_version": 3, "solution": false, "task": false} tags=["parameters"]
output_dir = "../../build"

# %% nbgrader={"grade": false, "grade_id": "setup", "locked": true, "schema_version": 3, "solution": false, "task": false}
import numpy as np

import rgo
from rgo import design, grade

run = rgo.notebook.start("exercises/06b_closed_loop_poles", globals())   # checks every parameter
variant = {"bandwidth_Hz": (0.8, 1.0), "settling_s": 1.0, "overshoot_pct": 2.0}   # the thesis: about 0.5 Hz
Ai, B = design.with_integrator(rgo.data.orthosis_model(1)[0]), rgo.data.orthosis_model(1)[1]
print("the specification:", variant)

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-a", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (a) the thesis's roots against the specification  
# *1 point*
#
# Give the bandwidth (Hz) and the 2 % settling time (s) of the thesis's roots 0.86, 0.77, −0.5, 0.6 ± 0.5j (`grade.THESIS_ROOTS`) as a pair. Which requirement of the specification do they miss?

# %% nbgrader={"grade": false, "grade_id": "answer-a", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (a) your answer
answer_a = None   # (bandwidth_Hz, settling_s)
### BEGIN SOLUTION
m = grade.step_metrics(grade.THESIS_ROOTS)
answer_a = (m["bandwidth_Hz"], m["settling_s"])
m
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-a", "locked": true, "points": 1, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06b_closed_loop_poles", "a", answer_a, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-b", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (b) roots that meet the specification  
# *3 points*
#
# Choose five roots (complex ones in conjugate pairs, all inside the unit circle) so that the bandwidth is in the variant's band, the closed loop settles within 2 % in the variant's time and overshoots by less than its overshoot. Answer them as a list.

# %% nbgrader={"grade": false, "grade_id": "answer-b", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (b) your answer
answer_b = None   # [r1, r2, r3, r4, r5]
### BEGIN SOLUTION
candidates = ([r, r - 0.05, -0.5, 0.6 * np.exp(1j * th), 0.6 * np.exp(-1j * th)]
              for r in np.arange(0.85, 0.4, -0.01) for th in (0.3, 0.4, 0.5))
lo, hi = variant["bandwidth_Hz"]
for roots in candidates:
    m = grade.step_metrics(roots)
    if lo <= m["bandwidth_Hz"] <= hi and m["settling_s"] <= variant["settling_s"] and m["overshoot_pct"] <= variant["overshoot_pct"]:
        break
answer_b = roots
m
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-b", "locked": true, "points": 3, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06b_closed_loop_poles", "b", answer_b, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-c", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (c) what your roots cost  
# *2 points*
#
# Design the minimal-order controller for your roots (`rgo.design.diophantine` on Â and B above) and give ‖G‖₂, the Euclidean norm of G's coefficients (`rgo.design.l2_norm`): the gain from measurement noise to the control signal grows with it. Compare with the thesis's roots.

# %% nbgrader={"grade": false, "grade_id": "answer-c", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (c) your answer
answer_c = None   # ||G||_2 (a number)
### BEGIN SOLUTION
F0, G0 = design.diophantine(Ai, B, design.poly_from_roots(answer_b))
answer_c = design.l2_norm(G0)
answer_c
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-c", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06b_closed_loop_poles", "c", answer_c, roots=answer_b, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-d", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (d) the dominant roots  
# *1 point*
#
# Take the thesis's roots and move the two real dominant roots 10 % closer to the origin (0.86 → 0.774, 0.77 → 0.693). What happens to the bandwidth?
#
# - `'rises'`: the bandwidth rises
# - `'falls'`: the bandwidth falls
# - `'neither'`: the bandwidth does not change

# %% nbgrader={"grade": false, "grade_id": "answer-d", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (d) your answer
answer_d = None   # one of 'rises', 'falls', 'neither'
### BEGIN SOLUTION
slower = grade.step_metrics(grade.THESIS_ROOTS)["bandwidth_Hz"]
faster = grade.step_metrics([0.9 * r for r in grade.THESIS_ROOTS[:2]] + grade.THESIS_ROOTS[2:])["bandwidth_Hz"]
answer_d = "rises" if faster > slower else 'falls'
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-d", "locked": true, "points": 1, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06b_closed_loop_poles", "d", answer_d, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "total-task", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## Your total
#
# The self-checks above, added up (nbgrader's grade counts the same checks).

# %% nbgrader={"grade": false, "grade_id": "total", "locked": true, "schema_version": 3, "solution": false, "task": false}
print(grade.total("06b_closed_loop_poles", globals()))
