"""Assignment 07a, a controller against other plants (§6.4 eq 6.23, §7.3): its graders and its registry entry.

The notebook is ``notebooks/exercises/07a_model_mismatch.ipynb``; :data:`ASSIGNMENT` is what :data:`rgo.course.grade.ASSIGNMENTS` lists for it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ... import data, design, robust
from ..grading import THESIS_ROOTS, Assignment, Part, choice, dict_answer, family, hashable, numeric, pick, stable_roots

# ---------------------------------------------------------------- 07a: a controller against other plants
MISMATCH = {"A": "raising the order made eq 6.23 hold for every model, and every loop is stable",
            "B": "every loop is stable now, but eq 6.23 still fails for some model: it is only sufficient",
            "C": "some loop is still unstable",
            "D": "nothing changed: the same loops are stable as with the minimal order"}
_MISMATCH_HINTS = {"A": "check eq 6.23 again for the raised order, model by model",
                   "B": "eq 6.23 may hold everywhere now: check it for the raised order",
                   "C": "check the largest root magnitudes of part (c) against 1",
                   "D": "compare the stable loops of part (b) with those of part (c)"}


@lru_cache(maxsize=16)
def _mismatch07a(design_model, order, roots, others):
    """{model: (eq 6.23 holds, largest closed-loop root magnitude)} for one controller designed on design_model."""
    Ai, B, T, C = family(list(roots), design_model, int(order[2:]) if order != "min" else 0)
    F, G, _ = C[order]
    out = {}
    for e in others:
        A_t, B_t = data.orthosis_model(e)
        w, lhs, rhs = design.mismatch_condition(Ai, B, design.with_integrator(A_t), B_t, G, T)
        out[e] = (bool(np.all(lhs < rhs)), robust.max_root_magnitude(A_t, B_t, F, G))
    return out


def _07a_column(ans, design_model, order, roots, others, *, column, raised, what, hint, rtol):
    """Grade one column (eq 6.23 holds, stable, root magnitude) for the minimal or the raised order."""
    res = _mismatch07a(hashable(design_model), order if raised else "min", hashable(roots), tuple(others))
    truth = [(res[e][0], res[e][1] < 1, res[e][1])[column] for e in sorted(others)]
    return numeric(dict_answer(ans, others), truth, what=what, rtol=rtol,
                   atol=0 if column < 2 else 1e-9, hint=hint)


def _07a_a(ans, design_model, order, roots, others):
    return _07a_column(ans, design_model, order, roots, others, column=0, raised=False, what="the verdicts",
                       hint="rgo.design.mismatch_condition; holds = lhs < rhs at every frequency", rtol=0.0)


def _07a_b(ans, design_model, order, roots, others):
    return _07a_column(ans, design_model, order, roots, others, column=1, raised=False, what="the verdicts",
                       hint="eq 6.23 is only sufficient; the roots of A (1 - z^-1) F + B G with the true A and B decide",
                       rtol=0.0)


def _07a_c(ans, design_model, order, roots, others):
    return _07a_column(ans, design_model, order, roots, others, column=2, raised=True, what="the root magnitudes",
                       hint="rgo.robust.max_root_magnitude(A, B, F, G)", rtol=1e-3)


def _mismatch_option(lo, hi):
    """The option of :data:`MISMATCH` that the loops say: ``lo`` and ``hi`` map each model to (eq 6.23 holds,
    largest closed-loop root magnitude) with the minimal-order and the raised-order controller."""
    if any(r >= 1 for _, r in hi.values()):
        return "C"
    if all((hi[e][1] < 1) == (lo[e][1] < 1) for e in hi):
        return "D"
    return "A" if all(c for c, _ in hi.values()) else "B"


def _07a_d(ans, design_model, order, roots, others):
    lo = _mismatch07a(hashable(design_model), "min", hashable(roots), tuple(others))
    hi = _mismatch07a(hashable(design_model), order, hashable(roots), tuple(others))
    return choice(ans, MISMATCH, _mismatch_option(lo, hi), hints=_MISMATCH_HINTS,
                  hint="decide from your answers to (a)-(c) and eq 6.23 for the raised order")


def _draw07a(rng):
    model = pick(rng, [1, 2, 3, 4, 5])
    return {"design_model": model, "order": pick(rng, ["np2", "np3", "np4", "np5"]), "roots": stable_roots(rng),
            "others": tuple(e for e in range(1, 6) if e != model)}


ASSIGNMENT = Assignment(
    "07a_model_mismatch", "A controller against other plants", "§6.4 (eq 6.23), §7.3", "07a_robustness", 40,
    ("apply the sufficient condition of eq 6.23 to a model mismatch",
     "decide stability exactly from the closed-loop roots",
     "see what raising the order does to robustness"),
    {"design_model": 4, "order": "np3", "roots": THESIS_ROOTS, "others": (1, 2, 3, 5)},
    {"a": Part("eq 6.23's verdict for the minimal-order controller, model by model", 2, "numeric", _07a_a),
     "b": Part("whether each closed loop is in fact stable (minimal order)", 2, "numeric", _07a_b),
     "c": Part("the largest closed-loop root magnitude with the raised order, model by model", 2, "numeric", _07a_c),
     "d": Part("what raising the order did (multiple choice)", 1, "choice", _07a_d, MISMATCH)},
    _draw07a)
