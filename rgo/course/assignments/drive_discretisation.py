"""Assignment 04, the drive model discretised (§4.8–4.9, eq 4.33–4.36): its graders and its registry entry.

The notebook is ``notebooks/exercises/04_drive_discretisation.ipynb``; :data:`ASSIGNMENT` is what :data:`rgo.course.grade.ASSIGNMENTS` lists for it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ... import driver
from ..grading import Assignment, Part, choice, flat, numeric, pick

# ---------------------------------------------------------------- 04: the drive model, discretised
SERIES = {"A": "it agrees with the exact hold to within 1 %",
          "B": "it is off by more than 1 % but by less than a factor of 10",
          "C": "it is off by orders of magnitude: A Ts is far from small, so four terms are not enough",
          "D": "it is the exact hold itself"}
_SERIES_HINTS = {"D": "four terms of a series are not the matrix exponential unless A Ts is tiny",
                 "A": "look at the largest entry of the difference, not at a typical one",
                 "B": "look at the size of the error: a factor of 10 is the boundary",
                 "C": "the error is smaller than that: compute it"}


@lru_cache(maxsize=16)
def _drive(Kp, Ki, Ts):
    A, B = driver.closed_loop_matrices(Kp, Ki, driver.MotorParameters.thesis(gearbox=True), with_filter=False)
    Ad, Bd = driver.discretise(A, B, Ts)
    As, _ = driver.series_discretise(A, B, Ts, terms=4)
    return A, B, Ad, Bd, As


def _04a(ans, Kp, Ki, Ts):
    A, B, *_ = _drive(Kp, Ki, Ts)
    return numeric(flat(ans, "answer"), np.r_[A.ravel(), B.ravel()], what="A and B",
                   hint="states (I, W, Z); Vt = Kp (Vref - H3 W) + Ki Z; the gearbox's J_eq and B_eq")


def _04b(ans, Kp, Ki, Ts):
    _, _, Ad, Bd, _ = _drive(Kp, Ki, Ts)
    return numeric(flat(ans, "answer"), np.r_[Ad.ravel(), Bd.ravel()], what="A_d and B_d", rtol=1e-4,
                   atol=1e-8, hint="expm of the block matrix [[A, B], [0, 0]] Ts gives A_d and B_d")


def _04c(ans, Kp, Ki, Ts):
    return numeric(ans, np.linalg.eigvals(_drive(Kp, Ki, Ts)[2]), what="the poles", rtol=1e-4,
                   atol=1e-8, unordered=True, hint="the poles of A_d are exp(lambda Ts), lambda those of A")


def _04d(ans, Kp, Ki, Ts):
    _, _, Ad, _, As = _drive(Kp, Ki, Ts)
    err = np.max(np.abs(As - Ad)) / np.max(np.abs(Ad))
    right = "D" if err < 1e-12 else "A" if err <= 0.01 else "B" if err <= 10 else "C"
    return choice(ans, SERIES, right, hints=_SERIES_HINTS,
                  hint="compare rgo.driver.series_discretise(A, B, Ts) with A_d: max |difference| / max |A_d|")


def _draw04(rng):
    return {"Kp": pick(rng, [6.0, 8.0, 10.0, 14.0, 16.0, 20.0]),
            "Ki": pick(rng, [10000.0, 15000.0, 25000.0, 30000.0]),
            "Ts": pick(rng, [0.002, 0.005, 0.01, 0.02])}


ASSIGNMENT = Assignment(
    "04_drive_discretisation", "The drive model, discretised", "§4.8–4.9 (eq 4.33–4.36)", "04b_pi_gains", 40,
    ("write the closed-loop state-space model of the PI-driven motor with gearbox for given gains",
     "discretise it exactly (zero-order hold, matrix exponential) and relate discrete to continuous poles",
     "see why the truncated series of eq 4.36 fails for a stiff model"),
    {"Kp": 10.0, "Ki": 15000.0, "Ts": 0.005},
    {"a": Part("A and B of eq 4.33 for the variant's gains", 2, "numeric", _04a),
     "b": Part("A_d and B_d by the exact zero-order hold at Ts", 2, "numeric", _04b),
     "c": Part("the poles of the discrete model", 2, "numeric", _04c),
     "d": Part("what the four-term series of eq 4.36 gives at Ts (multiple choice)", 1, "choice", _04d,
               SERIES)}, _draw04)
