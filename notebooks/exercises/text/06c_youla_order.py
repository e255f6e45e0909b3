# %% [markdown] nbgrader={"grade": false, "grade_id": "intro", "locked": true, "schema_version": 3, "solution": false, "task": false}
# # Assignment — raising the order with Youla's parameterisation
#
# *After §6.3–6.5 and §7.1–7.2 of the thesis; the chapter notebook is `06_pole_placement.ipynb`. About 60 minutes, 8 points.*
#
# Every controller that places the same closed-loop roots is F = F0 + B P, G = G0 − Â P for a polynomial P (Youla's parameterisation, §6.3). The thesis chose P of degree n_p to make ‖G‖₂ as small as possible, worked n_p = 1 by hand for a second-order example (§6.5), and then judged the orthosis controllers by their margins and noise gains (§7.1–7.2). Here you do it for other roots than the thesis's.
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

from rgo import design, robust
from rgo.course import explore, grade
from rgo.workbook import notebook

run = notebook.start("exercises/06c_youla_order", globals())   # checks every parameter
variant = grade.variant("06c_youla_order", student_id)
print(variant)   # the thesis: 0.86, 0.77, -0.5, 0.6 +- 0.5j on model 1, n_p up to 7
A_s, B_s = np.array([1, -1.065, 0.0833]), np.array([0, 1, -0.1])   # the §6.5 example plant
F0_s, G0_s = design.diophantine(A_s, B_s, design.poly_from_roots(variant["small_roots"]))
A_m, B_m, Ts, name = explore.plant_of(variant["model"])   # a Table 5.3 model, or a plant of your teacher's
Ai, T = design.with_integrator(A_m), design.poly_from_roots(grade.placeable(variant["roots"], variant["model"]))
F0, G0 = design.diophantine(Ai, B_m, T)

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-a", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (a) n_p = 1 by the §6.5 algebra  
# *2 points*
#
# For the §6.5 plant and the variant's `small_roots`, F0 and G0 are above. With P = p0 + p1 z⁻¹, write the coefficients of G = G0 − Â P as a linear function of (p0, p1) (the §6.5 plant is designed without an integrator, so Â is its `A_s` here), set the derivatives of their sum of squares to zero, and solve the two normal equations. Answer `[p0, p1]`, worked by hand or with numpy's linear algebra; each is checked to 0.01 % of its value.

# %% nbgrader={"grade": false, "grade_id": "answer-a", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (a) your answer
answer_a = None   # [p0, p1]
### BEGIN SOLUTION
# G = G0 - A P is linear in (p0, p1): G = g - C p, with C's columns A and A shifted by one power
m = max(G0_s.size, A_s.size + 1)
C = np.zeros((m, 2))
C[:A_s.size, 0], C[1:A_s.size + 1, 1] = A_s, A_s
g = np.pad(G0_s, (0, m - G0_s.size))
answer_a = np.linalg.solve(C.T @ C, C.T @ g)     # the normal equations of min ||g - C p||
print("P =", answer_a, " ||G||_2 =", np.linalg.norm(g - C @ answer_a))
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-a", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06c_youla_order", "a", answer_a, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-b", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (b) ‖G‖₂ order by order  
# *2 points*
#
# Now for the orthosis: with `rgo.design.youla(Ai, B_m, F0, G0, n_p)` compute the L2-optimal controllers for n_p = 0 … `max_np` and give ‖G‖₂ of each as a list (each checked to 0.1 % of its value).

# %% nbgrader={"grade": false, "grade_id": "answer-b", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (b) your answer
answer_b = None   # [||G||_2 for n_p = 0, 1, ..., max_np]
### BEGIN SOLUTION
orders = [design.youla(Ai, B_m, F0, G0, k) for k in range(variant["max_np"] + 1)]
answer_b = [design.l2_norm(G) for F, G, P in orders]
answer_b
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-b", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06c_youla_order", "b", answer_b, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-c", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (c) the trend of ‖G‖₂  
# *1 point*
#
# How does ‖G‖₂ move as n_p goes up?
#
# - `'falls'`: it falls at every step up in order
# - `'rises'`: it rises at every step up in order
# - `'falls-then-rises'`: it falls at first, then rises (one turn)
# - `'rises-then-falls'`: it rises at first, then falls (one turn)
# - `'flat'`: it does not change (every step smaller than a millionth of the values)
# - `'other'`: none of these: it stalls at some step, or turns more than once

# %% nbgrader={"grade": false, "grade_id": "answer-c", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (c) your answer
answer_c = None   # one of the keys above, as a string
### BEGIN SOLUTION
def trend(values, rtol=1e-6):
    """How a sequence moves: the key of the options above."""
    steps = np.diff(values)
    signs = np.where(np.abs(steps) <= rtol * np.max(np.abs(values)), 0, np.sign(steps))
    if not signs.any():
        return "flat"
    turns = np.count_nonzero(np.diff(signs))
    if 0 in signs or turns > 1:
        return "other"
    if turns == 0:
        return "falls" if signs[0] < 0 else "rises"
    return "falls-then-rises" if signs[0] < 0 else "rises-then-falls"


answer_c = trend(answer_b)
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-c", "locked": true, "points": 1, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06c_youla_order", "c", answer_c, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-d", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (d) the trends of the margins  
# *2 points*
#
# For each order take the loop's margins (`robust.margins(robust.loop(Ai, B_m, F, G, Ts))`): the gain margin `['gain_margin_dB']` and the phase margin `['phase_margin_deg']` (each the smallest over the loop's crossings) and the modulus margin `['modulus_margin']`. How does each move as n_p goes up? Answer a dict `{'gain': ..., 'phase': ..., 'modulus': ...}` with one of these for each:
#
# - `'falls'`: it falls at every step up in order
# - `'rises'`: it rises at every step up in order
# - `'falls-then-rises'`: it falls at first, then rises (one turn)
# - `'rises-then-falls'`: it rises at first, then falls (one turn)
# - `'flat'`: it does not change (every step smaller than a millionth of the values)
# - `'other'`: none of these: it stalls at some step, or turns more than once

# %% nbgrader={"grade": false, "grade_id": "answer-d", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (d) your answer
answer_d = None   # {'gain': ..., 'phase': ..., 'modulus': ...}
### BEGIN SOLUTION
m = [robust.margins(robust.loop(Ai, B_m, F, G, Ts)) for F, G, P in orders]
margins = {"gain": [x["gain_margin_dB"] for x in m], "phase": [x["phase_margin_deg"] for x in m],
           "modulus": [x["modulus_margin"] for x in m]}
print({k: np.round(v, 2) for k, v in margins.items()})
answer_d = {k: trend(v) for k, v in margins.items()}
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-d", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06c_youla_order", "d", answer_d, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-e", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (e) the trend of the noise gain  
# *1 point*
#
# For each order take the peak of the noise gain |e → u| (`robust.noise_responses(Ai, B_m, F, G, f, Ts, integral=True)['e->u']`) over the upper band, 2–12.5 Hz at T_s = 0.04 s (`f = np.linspace(2.0, 12.49, 400) * 0.04 / Ts`, the same share of the Nyquist band for a plant of another T_s). How does it move as n_p goes up?
#
# *For discussion (not graded):* does a smaller ‖G‖₂ always mean less noise in u?
#
# - `'falls'`: it falls at every step up in order
# - `'rises'`: it rises at every step up in order
# - `'falls-then-rises'`: it falls at first, then rises (one turn)
# - `'rises-then-falls'`: it rises at first, then falls (one turn)
# - `'flat'`: it does not change (every step smaller than a millionth of the values)
# - `'other'`: none of these: it stalls at some step, or turns more than once

# %% nbgrader={"grade": false, "grade_id": "answer-e", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (e) your answer
answer_e = None   # one of the keys above, as a string
### BEGIN SOLUTION
f = np.linspace(2.0, 12.49, 400) * 0.04 / Ts
peak = [np.max(robust.noise_responses(Ai, B_m, F, G, f, Ts, integral=True)["e->u"]) for F, G, P in orders]
print("peak |e -> u| over 2-12.5 Hz:", np.round(peak, 3))
answer_e = trend(peak)
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-e", "locked": true, "points": 1, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("06c_youla_order", "e", answer_e, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "total-task", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## Your total
#
# The self-checks above, added up (nbgrader's grade counts the same checks).

# %% nbgrader={"grade": false, "grade_id": "total", "locked": true, "schema_version": 3, "solution": false, "task": false}
print(grade.total("06c_youla_order", globals()))
