"""Assignment 05, ARX identification and validation (§5.1.3, §5.5–5.8): its graders, :func:`arx_structure` for a
teacher's own notebook, and its registry entry.

The notebook is ``notebooks/exercises/05_arx_structure.ipynb``; :data:`ASSIGNMENT` is what :data:`rgo.course.grade.ASSIGNMENTS` lists for it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ... import data, ident
from ..grading import AnswerError, Assignment, Feedback, Part, choice, dict_answer, no_answer, numeric, pick


# ---------------------------------------------------------------- an ARX structure (05, part a)
def exercise_data(exp=1):
    """The SYNTHETIC PRBS recording of orthosis experiment ``exp`` (Chapter 5): (u, y).

    Parameters
    ----------
    exp : int
        The experiment (1-5).

    Returns
    -------
    tuple of numpy.ndarray
        (u, y).
    """
    if isinstance(exp, bool) or exp not in (1, 2, 3, 4, 5):
        raise ValueError(f"exp must be one of the five experiments 1-5, got {exp!r:.60}")
    d = data.read_csv(data.path("synthetic", f"synthetic_orthosis_exp{exp}.csv"))
    return d.u_V.to_numpy(), d.y_V.to_numpy()


def arx_structure(answer, exp=1, tolerance=0.02, split=0.5) -> Feedback:
    """An ARX structure (na, nb, nk) for a recording, estimated on its first ``split`` and judged on the rest.

    Right when its validation loss is within ``tolerance`` of the best structure
    of the scan (na, nb in 1..6, nk in 1..3) and it uses no more parameters than
    needed to get there (at most one more than the smallest such structure).

    Parameters
    ----------
    answer : tuple of int
        (na, nb, nk).
    exp : int
        The experiment (1-5).
    tolerance : float
        Allowed relative excess of validation loss.
    split : float
        The share of the recording the models are estimated on (0 < split < 1).

    Returns
    -------
    Feedback
        The verdict.
    """
    name = "ARX structure"
    if answer is None:
        return no_answer(name)
    try:
        values = list(answer)
        if any(isinstance(v, (complex, np.complexfloating)) for v in values):
            values = None                                     # refused below, as any other answer of no integers
        na, nb, nk = (int(v) for v in values)
    except (TypeError, ValueError):
        raise AnswerError("answer must be a tuple (na, nb, nk) of integers") from None
    scan = _scan05(exp, split)
    best = scan.loss_val.min()
    smallest = ident.select_structure(scan, tolerance)
    fb = Feedback(name)
    row = scan[(scan.na == na) & (scan.nb == nb) & (scan.nk == nk)]
    if row.empty:
        fb.wrong.append("the structure is outside the scanned grid (na, nb in 1..6, nk in 1..3)")
        fb.hint = "scan na, nb in 1..6 and nk in 1..3 with rgo.ident.order_scan"
        return fb
    loss = float(row.loss_val.iloc[0])
    if loss <= best * (1 + tolerance):
        fb.right.append(f"its validation loss is within {tolerance:.0%} of the best structure's")
    else:
        fb.wrong.append(f"its validation loss is {loss / best - 1:.0%} above the best structure's")
        fb.hint = "look at the validation loss against the number of parameters: where does it stop falling?"
    if na + nb > sum(smallest[:2]) + 1:
        fb.wrong.append("it uses more parameters than the data justify")
        fb.hint = "the loss barely improves past a certain size: take the smallest structure that reaches the floor"
    elif loss <= best * (1 + tolerance):
        fb.right.append("and it is not over-parameterised")
    if nk != smallest[2]:
        fb.wrong.append("the delay nk does not match what the data show")
        fb.hint = "compare the loss for nk = 1, 2, 3 at the same na, nb"
    return fb


# ---------------------------------------------------------------- 05: ARX identification and validation
@lru_cache(maxsize=16)
def _scan05(exp, split):
    u, y = exercise_data(exp)
    h = int(split * len(u))
    return ident.order_scan(u[:h], y[:h], u[h:], y[h:], range(1, 7), range(1, 7), range(1, 4), data.TS)


@lru_cache(maxsize=16)
def _arx05(exp, split):
    u, y = exercise_data(exp)
    h = int(split * len(u))
    return ident.arx(u[:h], y[:h], *ident.select_structure(_scan05(exp, split), 0.02), data.TS)


@lru_cache(maxsize=16)
def _fits05(exp, others, split):
    m = _arx05(exp, split)
    return {e: ident.fit_percent(exercise_data(e)[1], ident.simulate(m.A, m.B, exercise_data(e)[0]))
            for e in others}


def _05a(ans, exp, others, split):
    return arx_structure(ans, exp=exp, split=split)


def _05b(ans, exp, others, split):
    m = _arx05(exp, split)
    if ans is not None and (not isinstance(ans, (tuple, list)) or len(ans) != 2):
        raise AnswerError("answer must be a pair (A, B) of coefficient arrays")
    coeffs = None if ans is None else np.r_[np.ravel(ans[0])[1:], np.trim_zeros(np.ravel(ans[1]), "f")]
    return numeric(coeffs, np.r_[m.A[1:], np.trim_zeros(m.B, "f")], what="the coefficients",
                   atol=1e-6, hint="rgo.ident.arx on the estimation part, with the structure of part (a)")


def _05c(ans, exp, others, split):
    fits = _fits05(exp, tuple(others), split)
    return numeric(dict_answer(ans, others), [fits[e] for e in sorted(others)], what="the fits",
                   rtol=0, atol=0.5, unit="percentage points", hint="simulate the model (rgo.ident.simulate) on each recording's u and "
                                          "compare with its y (rgo.ident.fit_percent)")


def _05d(ans, exp, others, split):
    fits = _fits05(exp, tuple(others), split)
    return choice(ans, {e: f"experiment {e}" for e in others}, max(fits, key=fits.get),
                  hint="the experiment whose fit of part (c) is the largest")


def _draw05(rng):
    exp = pick(rng, [2, 3, 4, 5])                # not the thesis's own experiment 1
    return {"exp": exp, "others": tuple(e for e in range(1, 6) if e != exp), "split": pick(rng, [0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7])}


ASSIGNMENT = Assignment(
    "05_arx_structure", "ARX identification and validation", "§5.1.3, §5.5–5.8", "05b_orthosis_identification",
    45,
    ("choose an ARX structure by its loss on data not used for the estimate",
     "estimate the model by least squares", "validate it on another experiment's recording"),
    {"exp": 2, "others": (1, 3, 4, 5), "split": 0.5},
    {"a": Part("the structure (na, nb, nk) by validation on the part not used for the estimate", 2, "numeric", _05a),
     "b": Part("the coefficients a1..a_na and the b's of that model", 2, "numeric", _05b),
     "c": Part("the fit (%) of its simulation on the other experiments", 2, "numeric", _05c),
     "d": Part("which other experiment the model explains best (multiple choice)", 1, "choice", _05d)},
    _draw05)
