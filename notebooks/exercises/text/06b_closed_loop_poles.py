# %% [markdown] nbgrader={"grade": false, "grade_id": "intro", "locked": true, "schema_version": 3, "solution": false, "task": false}
# # Assignment — closed-loop roots for a specification
#
# *After §6.6–6.8 of the thesis; the chapter notebook is `06_pole_placement.ipynb`. About 45 minutes, 7 points.*
#
# The thesis chose five closed-loop roots for the orthosis (model 1 of Table 5.3 with an integrator; your variant may name another plant) by the bandwidth and smoothness it wanted (§6.8). Here the specification is faster than the thesis's: its roots do not meet it, and you choose your own. You compute the bandwidth, the 2 % settling time and the overshoot of the closed loop r → y with the chapter's tools in part (a), and use them to choose.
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
import control
import numpy as np

from rgo import design
from rgo.course import explore, grade
from rgo.workbook import notebook

run = notebook.start("exercises/06b_closed_loop_poles", globals())   # checks every parameter
variant = grade.variant("06b_closed_loop_poles", student_id)
print(variant)   # the thesis: about 0.5 Hz, smooth, on model 1
A_m, B, Ts, name = explore.plant_of(variant["model"])   # a Table 5.3 model, or a plant of your teacher's
Ai = design.with_integrator(A_m)
thesis_roots = grade.placeable(grade.THESIS_ROOTS, variant["model"])   # the thesis's five, or those the plant takes
print(f"the design plant: {name} with an integrator, Ts = {Ts} s; it takes {len(thesis_roots)} closed-loop roots")

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-a", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (a) the thesis's roots against the specification  
# *1 point*
#
# Take the thesis's roots 0.86, 0.77, −0.5, 0.6 ± 0.5j (`grade.THESIS_ROOTS`) on the variant's plant: `thesis_roots`, the dominant ones where a plant of your teacher's own takes fewer than five (the setup cell says how many). Design the minimal-order controller (`design.diophantine(Ai, B, T)` with T from `design.poly_from_roots`) and the precompensator H (`design.precompensator(B, T)`), and take the closed loop r → y from `design.closed_loop(Ai, B, F, G, H, Ts, integral=True)["r->y"]` (the loop holds the integrator Ai carries). Its step response over 400 samples (`control.step_response(r_y, T=np.arange(400) * Ts)`) gives the 2 % settling time (`design.settling_time(t, y)`), and its frequency response the bandwidth (`design.bandwidth_Hz(r_y, Ts)`). Answer `(bandwidth_Hz, settling_s)`: the bandwidth is checked to 1 % of its value, the settling time to one sample. Write it as a function of the roots: parts (b) and (d) need it again.
#
# *For discussion (not graded):* which requirement of the specification do the thesis's roots miss, and why did the thesis accept them?

# %% nbgrader={"grade": false, "grade_id": "answer-a", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (a) your answer
answer_a = None   # (bandwidth_Hz, settling_s)
### BEGIN SOLUTION
def metrics(roots):
    """Bandwidth (Hz), 2 % settling time (s) and overshoot (%) of r -> y for closed-loop roots on the plant."""
    T = design.poly_from_roots(roots)
    F, G = design.diophantine(Ai, B, T)
    r_y = design.closed_loop(Ai, B, F, G, design.precompensator(B, T), Ts, integral=True)["r->y"]
    t, y = control.step_response(r_y, T=np.arange(400) * Ts)
    y = np.ravel(y)
    return design.bandwidth_Hz(r_y, Ts), design.settling_time(t, y), max(0.0, 100 * (y.max() - 1))


answer_a = metrics(thesis_roots)[:2]
answer_a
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
# Choose as many roots as the setup cell says the plant takes (five on the thesis's models; complex ones in conjugate pairs, all inside the unit circle) so that the bandwidth is in the variant's band, the closed loop settles within 2 % in the variant's time and overshoots by less than its overshoot. Answer them as a list: numbers, complex numbers or `[re, im]` pairs as the chapters write them.

# %% nbgrader={"grade": false, "grade_id": "answer-b", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (b) your answer
answer_b = None   # [r1, r2, r3, r4, r5], or as many as the plant takes
### BEGIN SOLUTION
candidates = (grade.placeable([r, r - 0.05, -0.5, 0.6 * np.exp(1j * th), 0.6 * np.exp(-1j * th)], variant["model"])
              for r in np.arange(0.85, 0.4, -0.01) for th in (0.3, 0.4, 0.5))
lo, hi = variant["bandwidth_Hz"]
for roots in candidates:
    bw, settle, over = metrics(roots)
    if lo <= bw <= hi and settle <= variant["settling_s"] and over <= variant["overshoot_pct"]:
        break
answer_b = roots
bw, settle, over
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-b", "locked": true, "points": 3, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06b_closed_loop_poles", "b", answer_b, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-c", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (c) what your roots cost  
# *2 points, graded on your roots of part (b)*
#
# Design the minimal-order controller for your roots of part (b) (`design.diophantine` on Â and B above) and give ‖G‖₂, the Euclidean norm of G's coefficients (`design.l2_norm`): the gain from measurement noise to the control signal grows with it. It is checked to 0.1 % of its value, against your own roots of (b), right or not: marks carried forward.
#
# *For discussion (not graded):* compare it with the thesis's roots'.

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
# Take the thesis's roots on the plant (`thesis_roots`) and move the two real dominant roots towards the origin by the variant's `factor` (0.86 → 0.86 × factor, 0.77 → 0.77 × factor). Compute the bandwidth before and after, as in part (a). What happens to it?
#
# - `'falls'`: the bandwidth falls
# - `'same'`: it changes by less than 1 %
# - `'up-10'`: it rises by 1 % to 10 %
# - `'up-30'`: it rises by 10 % to 30 %
# - `'up-more'`: it rises by more than 30 %

# %% nbgrader={"grade": false, "grade_id": "answer-d", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (d) your answer
answer_d = None   # one of the keys above, as a string
### BEGIN SOLUTION
before = metrics(thesis_roots)[0]
after = metrics([variant["factor"] * r if r in (0.86, 0.77) else r for r in thesis_roots])[0]
change = after / before - 1
answer_d = ("falls" if change < -0.01 else "same" if change <= 0.01 else "up-10" if change <= 0.1
            else "up-30" if change <= 0.3 else 'up-more')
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
