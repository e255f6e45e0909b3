"""Assignment 06a, the Sylvester matrix and the Diophantine equation (§6.1–6.2, §6.5, §6.8): its graders,
:func:`sylvester_matrix` for a teacher's own notebook, and its registry entry.

The notebook is ``notebooks/exercises/06a_sylvester_by_hand.ipynb``; :data:`ASSIGNMENT` is what :data:`rgo.course.grade.ASSIGNMENTS` lists for it.
"""

from __future__ import annotations

import numpy as np

from ... import design
from ..grading import (
    THESIS_ROOTS,
    AnswerError,
    Assignment,
    Feedback,
    Part,
    flat,
    no_answer,
    numeric,
    pick,
    placeable,
    plant,
)


# ---------------------------------------------------------------- the Sylvester matrix by hand (06a, part a)
def sylvester_matrix(answer, A, B) -> Feedback:
    """A student's Sylvester matrix of A F + B G (unknowns f1..f_nf, g0..g_ng, rows z^-1..).

    Parameters
    ----------
    answer : array_like
        The student's matrix.
    A : array_like
        A(z^-1), monic, coefficients in ascending powers of z^-1.
    B : array_like
        B(z^-1), its delay as leading zeros.

    Returns
    -------
    Feedback
        The verdict.
    """
    name = "Sylvester matrix"
    if answer is None:
        return no_answer(name)
    try:
        M = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        raise AnswerError("answer must be a matrix: a list of rows of numbers (or a 2-D numpy array)") from None
    if M.ndim != 2 or not np.all(np.isfinite(M)):
        raise AnswerError(f"answer must be a matrix of finite numbers (a list of rows), got {M.ndim} dimension(s)")
    ref = design.sylvester(A, B)
    fb = Feedback(name)
    if M.shape != ref.shape:
        fb.wrong.append(f"the matrix is {M.shape[0]} x {M.shape[1] if M.ndim > 1 else 1}; count the unknowns and the equations again")
        fb.hint = "unknowns: deg F (without the leading 1) + deg G + 1; equations: the degree of A F + B G"
        return fb
    nf = design.degree(B) - 1
    for j in range(ref.shape[1]):
        label = f"column {j} ({'f' + str(j + 1) if j < nf else 'g' + str(j - nf)})"
        if np.allclose(M[:, j], ref[:, j], atol=1e-9):
            fb.right.append(f"{label} is right")
        else:
            fb.wrong.append(f"{label} is wrong")
    if fb.wrong:
        fb.hint = "column f_i holds A's coefficients shifted down by i - 1 rows, column g_j B's shifted by j - 1 (B has a leading zero)"
    return fb


# ---------------------------------------------------------------- 06a: Sylvester and Diophantine


def _06a_a(ans, A, B, roots, model):
    return sylvester_matrix(ans, np.array(A), np.array(B))


def _06a_b(ans, A, B, roots, model):
    F, G = design.diophantine(A, B, design.poly_from_roots(roots))
    return numeric(ans, np.r_[F[1:], G], what="(f1, g0, g1)",
                   hint="solve M x = t - a: t holds T's coefficients, a A's, past the leading 1")


def _06a_c(ans, A, B, roots, model):
    Am, Bm, _ = plant(model)
    return numeric(ans, design.sylvester(design.with_integrator(Am), Bm).shape,
                   what="(equations, unknowns)", rtol=0, atol=0,
                   hint="deg F = deg B - 1, deg G = deg(A (1 - z^-1)) - 1; count the powers of A F + B G")


def _06a_d(ans, A, B, roots, model):
    Am, Bm, _ = plant(model)
    F, G = design.diophantine(design.with_integrator(Am), Bm, design.poly_from_roots(placeable(THESIS_ROOTS, model)))
    return numeric(flat(ans, "answer"), np.r_[F, G], what="F and G", rtol=1e-6,
                   hint="the design plant has the integrator: rgo.design.with_integrator(A)")


def _draw06a(rng):
    p1 = pick(rng, [0.3, 0.4, 0.5, 0.6])
    p2 = pick(rng, [0.7, 0.8, 0.9])
    re, im = pick(rng, [0.3, 0.4, 0.5, 0.6]), pick(rng, [0.2, 0.3, 0.4])
    return {"A": [1.0, round(-(p1 + p2), 4), round(p1 * p2, 4)], "B": [0.0, 1.0, pick(rng, [0.2, 0.3, 0.4, 0.5])],
            "roots": [pick(rng, [0.2, 0.3, 0.5, 0.6]), complex(re, im), complex(re, -im)],
            "model": pick(rng, [1, 2, 3, 4, 5])}


ASSIGNMENT = Assignment(
    "06a_sylvester_by_hand", "The Sylvester matrix and the Diophantine equation", "§6.1–6.2, §6.5, §6.8",
    "06_pole_placement", 45,
    ("write the Sylvester matrix of A F + B G = T by hand for a small plant",
     "solve the Diophantine equation by hand and check it with rgo.design",
     "count unknowns and equations for the thesis's plant and design its controller"),
    {"A": [1.0, -1.3, 0.42], "B": [0.0, 1.0, 0.4], "roots": [0.5, 0.4 + 0.3j, 0.4 - 0.3j], "model": 2},
    {"a": Part("the Sylvester matrix of the small plant", 2, "numeric", _06a_a),
     "b": Part("f1, g0, g1 solved by hand", 2, "numeric", _06a_b),
     "c": Part("the Sylvester matrix's size for the variant's model with its integrator", 1, "numeric", _06a_c),
     "d": Part("F and G for that model and the §6.8 roots, with rgo.design", 2, "numeric", _06a_d)},
    _draw06a)
