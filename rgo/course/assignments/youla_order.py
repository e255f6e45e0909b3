"""Assignment 06c, raising the order with Youla's parameterisation (§6.3–6.5, §7.1–7.2): its graders,
:func:`youla_norms` for a teacher's own notebook, and its registry entry.

The notebook is ``notebooks/exercises/06c_youla_order.ipynb``; :data:`ASSIGNMENT` is what :data:`rgo.course.grade.ASSIGNMENTS` lists for it.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ... import data, design, robust
from ..grading import (
    TRENDS,
    AnswerError,
    Assignment,
    Feedback,
    Part,
    family,
    hashable,
    no_answer,
    numeric,
    pick,
    plant,
    stable_roots,
    trend_choice,
)


def youla_norms(answer, max_np=3, roots=None, model=1) -> Feedback:
    """||G||_2 of the L2-optimal controllers n_p = 0..max_np for a design on a Table 5.3 model.

    Parameters
    ----------
    answer : list of float
        ||G||_2 for n_p = 0..max_np.
    max_np : int
        The highest order asked for.
    roots : list of complex, optional
        The closed-loop roots (default: the §6.8 design, on the model Chapter 6 reconstructs).
    model : int or dict
        The design model of Table 5.3, or a plant of one's own ``{"A": [...], "B": [...], "Ts": ...}`` (with
        ``roots`` only).

    Returns
    -------
    Feedback
        The verdict.
    """
    name = "Youla's parameterisation"
    if answer is None:
        return no_answer(name)
    refused = AnswerError(f"answer must be a list of {max_np + 1} real numbers, ||G||_2 for n_p = 0..{max_np}")
    try:
        vals = np.asarray(answer).ravel()
        real = not np.iscomplexobj(vals)
        vals = vals.astype(float) if real else vals
    except (TypeError, ValueError):
        raise refused from None
    if not real:
        raise refused
    fb = Feedback(name)
    if vals.size != max_np + 1:
        fb.wrong.append(f"{vals.size} values given, {max_np + 1} expected (n_p = 0..{max_np})")
        return fb
    Ai, B, T, C = family(roots, model, max_np)
    ref = np.array([design.l2_norm(C[f"np{k}"][1]) for k in range(max_np + 1)])
    g0_norm = design.l2_norm(C["min"][1])
    for k, (v, r) in enumerate(zip(vals, ref)):
        if abs(v - r) <= 1e-3 * r:
            fb.right.append(f"n_p = {k} is right")
        elif abs(v - g0_norm) <= 1e-3 * g0_norm:
            fb.wrong.append(f"n_p = {k}: this is the norm of G0 itself; P has not been optimised")
        else:
            fb.wrong.append(f"n_p = {k} is wrong")
    if fb.wrong:
        fb.hint = "G = G0 - Â P; choose P by least squares so that ||G0 - Â P||_2 is smallest (rgo.design.youla does it)"
    elif np.all(np.diff(vals) <= 0):
        fb.right.append("and the norm falls with the order, as it must")
    return fb


# ---------------------------------------------------------------- 06c: Youla's parameterisation
@lru_cache(maxsize=8)
def _orders06c(roots, model, max_np):
    """One row per n_p = 0..max_np: ||G||_2, the peak |e -> u| over 2-12.5 Hz, and the (smallest) gain margin (dB),
    phase margin (deg) and modulus margin."""
    Ai, B, T, C = family(list(roots), model, max_np)
    Ts = plant(model)[2]
    f = np.linspace(2.0, 12.49, 400) * data.TS / Ts
    rows = []
    for k in range(max_np + 1):
        F, G, _ = C[f"np{k}"]
        m = robust.margins(robust.loop(Ai, B, F, G, Ts))
        rows.append((design.l2_norm(G), float(np.max(robust.noise_responses(Ai, B, F, G, f, Ts, integral=True)["e->u"])),
                     m["gain_margin_dB"], m["phase_margin_deg"], m["modulus_margin"]))
    return np.array(rows)


def _06c_a(ans, small_roots, roots, model, max_np):
    A, B = np.array([1, -1.065, 0.0833]), np.array([0, 1, -0.1])
    F0, G0 = design.diophantine(A, B, design.poly_from_roots(small_roots))
    return numeric(ans, design.youla(A, B, F0, G0, 1)[2], what="(p0, p1)", rtol=1e-4,
                   hint="G = G0 - Â P: set the derivatives of the sum of G's squared coefficients to zero")


def _06c_b(ans, small_roots, roots, model, max_np):
    return youla_norms(ans, max_np, roots, model)


MARGINS = ("gain", "phase", "modulus")


def _06c_d(ans, small_roots, roots, model, max_np):
    if ans is None:
        return no_answer()
    if not isinstance(ans, dict) or set(ans) != set(MARGINS):
        raise AnswerError(f"answer must be a dict with keys {list(MARGINS)}, each one of {list(TRENDS)}")
    rows = _orders06c(hashable(roots), hashable(model), max_np)
    fb = Feedback("", hint="robust.margins(robust.loop(Ai, B, F, G, Ts)): 'gain_margin_dB', 'phase_margin_deg' and "
                              "'modulus_margin', order by order")
    for k, column in zip(MARGINS, (2, 3, 4)):
        one = trend_choice(ans[k], rows[:, column])
        (fb.right if one.ok else fb.wrong).append(f"the {k} margin: " + (one.right or one.wrong)[0])
    return fb


def _06c_c(ans, small_roots, roots, model, max_np):
    return trend_choice(ans, _orders06c(hashable(roots), hashable(model), max_np)[:, 0])


def _06c_e(ans, small_roots, roots, model, max_np):
    return trend_choice(ans, _orders06c(hashable(roots), hashable(model), max_np)[:, 1],
                        hint="the largest of robust.noise_responses(...)['e->u'] on the band, order by order")


def _draw06c(rng):
    r, mod, ang = pick(rng, [0.5, 0.6, 0.7, 0.8]), pick(rng, [0.4, 0.5, 0.6]), pick(rng, [0.4, 0.5, 0.6, 0.7])
    pair = complex(round(mod * math.cos(ang), 3), round(mod * math.sin(ang), 3))
    return {"small_roots": [r, pair, pair.conjugate()], "roots": stable_roots(rng),
            "model": pick(rng, [1, 2, 3, 4, 5]), "max_np": pick(rng, [3, 4, 5])}


ASSIGNMENT = Assignment(
    "06c_youla_order", "Raising the order with Youla's parameterisation", "§6.3–6.5, §7.1–7.2",
    "06_pole_placement", 60,
    ("derive the L2-optimal P for n_p = 1 by the §6.5 algebra",
     "raise the order of a controller with rgo.design.youla",
     "judge what the order does to ||G||_2, the margins and the noise gain"),
    {"small_roots": [0.7, 0.5 + 0.3j, 0.5 - 0.3j], "roots": [0.8, 0.75, -0.5, 0.6 + 0.4j, 0.6 - 0.4j],
     "model": 1, "max_np": 4},
    {"a": Part("P = (p0, p1) for n_p = 1 on the §6.5 plant, by the normal equations", 2, "numeric", _06c_a),
     "b": Part("||G||_2 for n_p = 0..max_np on the orthosis design", 2, "numeric", _06c_b),
     "c": Part("the trend of ||G||_2 with n_p (multiple choice)", 1, "choice", _06c_c, TRENDS),
     "d": Part("the trends of the gain, phase and modulus margins (multiple choice, one per margin)", 2,
               "choice", _06c_d, TRENDS),
     "e": Part("the trend of the peak noise gain |e -> u| over 2–12.5 Hz (multiple choice)", 1, "choice",
               _06c_e, TRENDS)},
    _draw06c)
