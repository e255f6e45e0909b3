# %% [markdown] nbgrader={"grade": false, "grade_id": "intro", "locked": true, "schema_version": 3, "solution": false, "task": false}
# # Assignment — the drive model, discretised
#
# *After §4.8–4.9 (eq 4.33–4.36) of the thesis; the chapter notebook is `04b_pi_gains.ipynb`. About 40 minutes, 7 points.*
#
# The thesis models the motor behind its PI speed driver as a third-order state-space model (states: current I, speed W and the driver's integral state Z; input the set point V_ref), with the gearbox's inertia and friction (eq 4.33), and discretises it (eq 4.34–4.36). Here you do the same for other gains and another sampling time.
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
import scipy.linalg

from rgo import driver
from rgo.course import grade
from rgo.workbook import notebook

run = notebook.start("exercises/04_drive_discretisation", globals())   # checks every parameter
variant = grade.variant("04_drive_discretisation", student_id)
print(variant)   # the thesis: Kp = 12, Ki = 20000 (§4.9), Ts = 0.04 s
Kp, Ki, Ts = variant["Kp"], variant["Ki"], variant["Ts"]
motor = driver.MotorParameters.thesis(gearbox=True)   # R, L (with the choke), Ea, K, J_eq, B_eq, H3, ...
motor

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-a", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (a) the continuous model  
# *2 points*
#
# Write A and B of x' = A x + B V_ref for x = (I, W, Z), with V_t = K_P (V_ref − H3 W) + K_I Z driving the armature (L I' = V_t − R I − E_a W), the torque K I accelerating J_eq against B_eq W, and Z' = V_ref − H3 W. Use `motor`'s constants and the variant's gains. Answer `(A, B)`; each entry is checked to 0.1 % of its value.

# %% nbgrader={"grade": false, "grade_id": "answer-a", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (a) your answer
answer_a = None   # (A, B): A 3 x 3, B 3 x 1
### BEGIN SOLUTION
m = motor
A = np.array([[-m.R / m.L, -(m.Ea + Kp * m.H3) / m.L, Ki / m.L],
              [m.K / m.J, -m.B / m.J, 0.0],
              [0.0, -m.H3, 0.0]])
B = np.array([[Kp / m.L], [0.0], [1.0]])
answer_a = (A, B)
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-a", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("04_drive_discretisation", "a", answer_a, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-b", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (b) the exact zero-order hold  
# *2 points*
#
# Discretise the model exactly at the variant's T_s, as if V_ref is held between samples: A_d = e^{A T_s}, B_d = ∫₀^{T_s} e^{A s} ds B. One matrix exponential of a block matrix gives both (`scipy.linalg.expm`). Answer `(A_d, B_d)`; each entry is checked to 0.01 % of its value (or 1e-8).

# %% nbgrader={"grade": false, "grade_id": "answer-b", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (b) your answer
answer_b = None   # (A_d, B_d)
### BEGIN SOLUTION
n = A.shape[0]
E = scipy.linalg.expm(np.block([[A, B], [np.zeros((1, n + 1))]]) * Ts)
answer_b = (E[:n, :n], E[:n, n:])
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-b", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("04_drive_discretisation", "b", answer_b, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-c", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (c) the discrete poles  
# *2 points*
#
# Give the three poles of the discrete model (any order); each is checked to 0.01 % of its value.
#
# *For discussion (not graded):* check that they are e^{λ T_s} for the eigenvalues λ of A. Why must that be so?

# %% nbgrader={"grade": false, "grade_id": "answer-c", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (c) your answer
answer_c = None   # [z1, z2, z3]
### BEGIN SOLUTION
lam = np.linalg.eigvals(A)
answer_c = np.exp(lam * Ts)
print("eig(A_d):", np.sort_complex(np.linalg.eigvals(answer_b[0])), " exp(lambda Ts):", np.sort_complex(answer_c))
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-c", "locked": true, "points": 2, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("04_drive_discretisation", "c", answer_c, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "task-d", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## (d) the truncated series of eq 4.36  
# *1 point*
#
# The thesis writes the discretisation as the power series A_d = I + A T + A²T²/2 + … (eq 4.36). Keep four terms (`rgo.driver.series_discretise(A, B, Ts, terms=4)`) at the variant's T_s and measure how far it is from the exact A_d: the largest entry of |A_series − A_d| over the largest entry of |A_d|. Which is true?
#
# - `'A'`: it agrees with the exact hold to within 1 %
# - `'B'`: it is off by more than 1 % but by less than a factor of 10
# - `'C'`: it is off by orders of magnitude: A Ts is far from small, so four terms are not enough
# - `'D'`: it is the exact hold itself

# %% nbgrader={"grade": false, "grade_id": "answer-d", "locked": false, "schema_version": 3, "solution": true, "task": false}
# (d) your answer
answer_d = None   # one of 'A', 'B', 'C', 'D'
### BEGIN SOLUTION
As, Bs = driver.series_discretise(A, B, Ts, terms=4)
err = np.abs(As - answer_b[0]).max() / np.abs(answer_b[0]).max()
print(f"largest |A_series - A_d| / largest |A_d| = {err:.3g}; largest |eigenvalue of A Ts| = "
      f"{np.abs(np.linalg.eigvals(A * Ts)).max():.3g}")
answer_d = "D" if err < 1e-12 else "A" if err <= 0.01 else "B" if err <= 10 else 'C'
### END SOLUTION

# %% nbgrader={"grade": true, "grade_id": "test-d", "locked": true, "points": 1, "schema_version": 3, "solution": false, "task": false}
feedback = grade.check("04_drive_discretisation", "d", answer_d, **variant)
print(feedback)
### BEGIN HIDDEN TESTS
assert feedback.ok, str(feedback)
### END HIDDEN TESTS

# %% [markdown] nbgrader={"grade": false, "grade_id": "total-task", "locked": true, "schema_version": 3, "solution": false, "task": false}
# ## Your total
#
# The self-checks above, added up (nbgrader's grade counts the same checks).

# %% nbgrader={"grade": false, "grade_id": "total", "locked": true, "schema_version": 3, "solution": false, "task": false}
print(grade.total("04_drive_discretisation", globals()))
