# %% [markdown] nbgrader={"grade": false, "grade_id": "intro", "locked": true, "schema_version": 3, "solution": false, "task": false}
# # Assignment — a tracking run through the real-time loop
#
# *After §7.4–7.6 and Appendix A of the thesis; the chapter notebook is `07b_closed_loop_replay.ipynb`. About 40 minutes, 6 points.*
#
# The thesis ran its controllers on the orthosis in a sampled loop (Appendix A): 12-bit converters, the control law in its difference-equation form, and a leg with friction. `rgo.sim.realtime_loop` is a port of that loop and `rgo.sim.FrictionLeg` a leg model with stiction and Coulomb friction. Every run here is a SIMULATION, for another reference than the thesis's runs.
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
from rgo import robust, sim
from rgo.course import grade
from rgo.workbook import notebook

run = notebook.start("exercises/07b_realtime_replay", globals())   # checks every parameter
variant = grade.variant("07b_realtime_replay", student_id)
print(variant)
Ai, B, T, C = robust.thesis_design()          # the thesis's controllers (Tables 6.1-6.3)
A1, B1 = rgo.data.orthosis_model(1)
r = variant["replay"]                         # the thesis: 0.13 Hz, 4 V, 60 s
ref = sim.reference(int(r["seconds"] / sim.TS), r["kind"], r["f_Hz"], r["amplitude"])

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-a", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (a) the control effort  
# *2 points*
#
# Replay the reference `ref` through the real-time loop around `sim.FrictionLeg(A1, B1)` (its defaults), once with each controller of the variant (`C['min'][:2]` is its F and G). Give the total variation Σ|u(k) − u(k−1)| of each run's control signal as a dict `{controller: total variation}` (each checked to 1 % of its value).

# %% nbgrader={"grade": false, "grade_id": "answer-a", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (a) your answer
answer_a = None   # {controller: total variation} for every controller of variant['orders']
### BEGIN SOLUTION
runs = {k: sim.realtime_loop(sim.FrictionLeg(A1, B1), *C[k][:2], ref) for k in variant["orders"]}
answer_a = {k: float(np.abs(np.diff(run.u)).sum()) for k, run in runs.items()}
answer_a
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-a", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("07b_realtime_replay", "a", answer_a, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-b", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (b) the smoother effort  
# *1 point*
#
# Rank the variant's controllers by the smoothness of their effort: answer their names as a list, the smoothest (the smallest total variation) first. Each place is checked.

# %% nbgrader={"grade": false, "grade_id": "answer-b", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (b) your answer
answer_b = None   # e.g. ['np3', 'min', 'np6']: the smoothest first
### BEGIN SOLUTION
answer_b = sorted(answer_a, key=answer_a.get)
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-b", "locked": true, "points": 1, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("07b_realtime_replay", "b", answer_b, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-c", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (c) the tracking error  
# *2 points*
#
# Give the RMS tracking error √mean((y − r)²) of each run as a dict `{controller: RMS error}` (each checked to 1 % of its value).
#
# *For discussion (not graded):* what did the smoother effort cost?

# %% nbgrader={"grade": false, "grade_id": "answer-c", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (c) your answer
answer_c = None   # {controller: RMS error}
### BEGIN SOLUTION
answer_c = {k: float(np.sqrt(np.mean((run.y - run.ref) ** 2))) for k, run in runs.items()}
answer_c
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-c", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("07b_realtime_replay", "c", answer_c, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-d", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (d) friction against the linear loop  
# *1 point*
#
# For the highest-order controller of the variant (its last), compare with the linear closed loop of Chapter 6 on the same reference (`rgo.sim.linear_response(A1, B1, F, G, ref)`): how much larger or smaller is the friction leg's RMS error than the linear loop's? Which is true?
#
# - `'worse-more'`: the friction leg tracks worse than the linear loop, by more than 10 % (RMS error)
# - `'worse'`: the friction leg tracks worse, by 1 % to 10 %
# - `'same'`: they track alike (within 1 %)
# - `'better'`: the friction leg tracks better, by 1 % to 10 %
# - `'better-more'`: the friction leg tracks better, by more than 10 %

# %% nbgrader={"grade": false, "grade_id": "answer-d", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (d) your answer
answer_d = None   # one of the keys above, as a string
### BEGIN SOLUTION
k = variant["orders"][-1]
linear = float(np.sqrt(np.mean((sim.linear_response(A1, B1, *C[k][:2], ref) - ref) ** 2)))
print("RMS error, linear loop:", linear, " friction leg:", answer_c[k])
change = answer_c[k] / linear - 1
answer_d = ("worse-more" if change > 0.1 else "worse" if change > 0.01 else "same" if change >= -0.01
            else "better" if change >= -0.1 else 'better-more')
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-d", "locked": true, "points": 1, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("07b_realtime_replay", "d", answer_d, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "total-task", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## Your total
#
# The self-checks above, added up (nbgrader's grade counts the same checks).

# %% nbgrader={"grade": false, "grade_id": "total", "locked": true, "schema_version": 3, "solution": false, "task": false}
print(grade.total("07b_realtime_replay", globals()))
