"""Assignment 06b, closed-loop roots for a specification (§6.6–6.8): its graders, :func:`pole_choice` for a
teacher's own notebook, and its registry entry.

The notebook is ``notebooks/exercises/06b_closed_loop_poles.ipynb``; :data:`ASSIGNMENT` is what :data:`rgo.course.grade.ASSIGNMENTS` lists for it.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ... import design, rst
from ..grading import (
    THESIS_ROOTS,
    AnswerError,
    Assignment,
    Feedback,
    Part,
    as_roots,
    choice,
    design_plant,
    hashable,
    no_answer,
    numeric,
    pick,
    placeable,
    plant,
)


@lru_cache(maxsize=256)
def _metrics(roots, model=1):
    """Bandwidth (-3 dB, Hz), 2 % settling time (s) and overshoot (%) of r -> y for closed-loop ``roots`` on
    ``model`` with an integrator, computed with the chapter's own tools (:func:`rgo.design.closed_loop`,
    :func:`rgo.design.settling_time`, :func:`rgo.design.bandwidth_Hz`) over 400 samples. The overshoot is rounded to
    1e-6 %: a step that settles on 1 ends within rounding of it (±1e-14 here, with another sign on a machine whose
    BLAS sums in another order), which is no overshoot."""
    import control
    Ai, B, Ts = design_plant(model)
    T = design.poly_from_roots(list(roots))
    F, G = design.diophantine(Ai, B, T)
    r_y = design.closed_loop(Ai, B, F, G, design.precompensator(B, T), Ts, integral=True)["r->y"]
    t, y = control.step_response(r_y, T=np.arange(400) * Ts)
    y = np.ravel(y)
    return {"bandwidth_Hz": design.bandwidth_Hz(r_y, Ts), "settling_s": design.settling_time(t, y),
            "overshoot_pct": float(max(0.0, round(100 * (float(y.max()) - 1), 6)))}


def _step_metrics(roots, model=1):
    return _metrics(tuple(complex(r) for r in roots), hashable(model))


def pole_choice(answer, bandwidth_Hz=(0.4, 0.6), settling_s=2.0, overshoot_pct=5.0, model=1) -> Feedback:
    """Closed-loop roots (complex in conjugate pairs) for a specification, on a model with an integrator: five, as
    the thesis chose, or as many of them as the plant takes (:func:`rgo.course.grading.placeable`).

    The defaults are the thesis's own design (about 0.5 Hz, smooth); the assignment asks for a faster one.

    Parameters
    ----------
    answer : list
        The roots (complex in conjugate pairs): five, or as many as the plant takes.
    bandwidth_Hz : tuple of float
        Allowed bandwidth range (Hz).
    settling_s : float
        Longest 2 % settling time (s).
    overshoot_pct : float
        Largest overshoot (%).
    model : int or dict
        The plant: a Table 5.3 model (1-5) or ``{"A": [...], "B": [...], "Ts": ...}`` of one's own.

    Returns
    -------
    Feedback
        The verdict.
    """
    name = "closed-loop poles"
    if answer is None:
        return no_answer(name)
    roots = as_roots(answer)
    fb = Feedback(name)
    n = roots_asked(model)
    if roots.size != n:
        fb.wrong.append(f"{roots.size} roots given; deg T must be {n} here ({_why_count(model)})")
        return fb
    if np.any(np.abs(roots) >= 1):
        fb.wrong.append("a root lies on or outside the unit circle: the closed loop would be unstable")
        fb.hint = "all roots of T must satisfy |z| < 1"
        return fb
    if np.any(np.abs(np.sort_complex(roots) - np.sort_complex(roots.conj())) > 1e-9):
        fb.wrong.append("complex roots must come in conjugate pairs (a +- bj): T must have real coefficients")
        return fb
    try:
        m = _step_metrics(roots, model)
    except ValueError as exc:
        fb.wrong.append(str(exc))
        return fb
    lo, hi = bandwidth_Hz
    (fb.right if lo <= m["bandwidth_Hz"] <= hi else fb.wrong).append(
        f"bandwidth {'in' if lo <= m['bandwidth_Hz'] <= hi else 'outside'} the {lo:g}-{hi:g} Hz band")
    (fb.right if m["settling_s"] <= settling_s else fb.wrong).append(
        f"2 % settling {'within' if m['settling_s'] <= settling_s else 'slower than'} {settling_s:g} s")
    (fb.right if m["overshoot_pct"] <= overshoot_pct else fb.wrong).append(
        f"overshoot {'below' if m['overshoot_pct'] <= overshoot_pct else 'above'} {overshoot_pct:g} %")
    if fb.wrong:
        fb.hint = ("roots nearer the origin make the loop faster and widen the bandwidth; complex roots with a large angle "
                   "make it oscillate; the dominant (largest) roots set the speed")
    return fb


def roots_asked(model=1) -> int:
    """How many closed-loop roots part (b) asks for on a plant: the thesis's five, or fewer where the plant with its
    integrator takes fewer (na + nb - 1).

    Parameters
    ----------
    model : int or dict
        The plant.

    Returns
    -------
    int
        The count.

    Examples
    --------
    >>> roots_asked(1), roots_asked({"A": [1, -0.5], "B": [0, 1], "Ts": 0.1})
    (5, 2)
    """
    return len(placeable(THESIS_ROOTS, model))


def _why_count(model):
    most = _most_roots(model)
    return (f"this plant with its integrator takes {most}, na + nb - 1" if most < 5 else
            f"na + nb - 1 allows up to {most}, the thesis used 5")


def _most_roots(model):
    """How many closed-loop roots the plant takes with its integrator (:func:`rgo.rst.most_roots`)."""
    A, B, Ts = plant(model)
    return rst.most_roots((A, B), Ts, integral=True)


def _thesis_roots_on(model):
    """The thesis's roots that the plant takes (all five on the thesis's models)."""
    return placeable(THESIS_ROOTS, model)


def _moved(model, factor):
    """The thesis's roots on the plant, its real dominant ones (0.86 and 0.77, where the plant takes them) moved
    towards the origin by ``factor``."""
    return [factor * r if any(r == t for t in THESIS_ROOTS[:2]) else r for r in _thesis_roots_on(model)]


# ---------------------------------------------------------------- 06b: closed-loop roots for a specification
BANDWIDTH = {"falls": "the bandwidth falls",
             "same": "it changes by less than 1 %",
             "up-10": "it rises by 1 % to 10 %",
             "up-30": "it rises by 10 % to 30 %",
             "up-more": "it rises by more than 30 %"}


def _06b_a(ans, bandwidth_Hz, settling_s, overshoot_pct, model, factor):
    if ans is None:
        return no_answer()
    pair = (isinstance(ans, (tuple, list)) and len(ans) == 2) or (isinstance(ans, np.ndarray) and ans.shape == (2,))
    if not pair:
        raise AnswerError("answer must be a pair (bandwidth_Hz, settling_s) of numbers")
    m = _step_metrics(_thesis_roots_on(model), model)
    Ts = plant(model)[2]
    how = "the closed loop r -> y of the minimal-order design (rgo.design.closed_loop) over 400 samples"
    bw = numeric(ans[0], m["bandwidth_Hz"], what="the bandwidth", rtol=0.01,
                 hint=f"rgo.design.bandwidth_Hz of {how}")
    st = numeric(ans[1], m["settling_s"], what="the settling time", rtol=0, atol=Ts * 1.01, unit="s (one sample)",
                 hint=f"rgo.design.settling_time of the step response of {how}: a time, in seconds")
    return Feedback("", right=bw.right + st.right, wrong=bw.wrong + st.wrong,
                    hint="; ".join(h for h, f in ((bw.hint, bw), (st.hint, st)) if not f.ok))


def _06b_b(ans, bandwidth_Hz, settling_s, overshoot_pct, model, factor):
    return pole_choice(ans, bandwidth_Hz=bandwidth_Hz, settling_s=settling_s, overshoot_pct=overshoot_pct,
                       model=model)


def _06b_c(ans, bandwidth_Hz, settling_s, overshoot_pct, model, factor, roots=None):
    if roots is None:
        return Feedback("", wrong=["answer part (b) first: this part is graded on its roots"],
                        hint="fill in answer_b")
    Ai, B, _ = design_plant(model)
    why = _undesignable(roots, _most_roots(model))
    if why is None:
        try:
            G = design.diophantine(Ai, B, design.poly_from_roots(roots))[1]
        except ValueError as exc:             # said, never raised: Run All goes on to (d) and the total
            why = f"part (b)'s roots cannot be designed for: {exc}"
    if why is not None:
        return Feedback("", wrong=[why], hint="correct part (b) first: this part is graded on its roots")
    return numeric(ans, design.l2_norm(G), what="||G||_2 for your roots of part (b)",
                   hint="solve the Diophantine equation for your T with rgo.design.diophantine")


def _undesignable(roots, most):
    """Why a pole-placement design cannot take these closed-loop roots on a plant that takes at most ``most`` (None
    if it can), in the student's terms."""
    r = np.asarray(roots, dtype=complex)
    if r.size > most:
        return (f"part (b) gave {r.size} roots and this plant takes at most {most}: no controller of the minimal "
                "order places them")
    outside = r[np.abs(r) >= 1]
    if outside.size:
        z = outside[0]
        shown = f"{z.real:g}" if z.imag == 0 else f"{z.real:g} {'+' if z.imag > 0 else '-'} {abs(z.imag):g}j"
        return (f"part (b)'s roots include z = {shown} (|z| = {abs(z):.3g}), on or outside the unit circle: the "
                "closed loop would be unstable, so no controller is designed for it")
    if r.size and np.max(np.abs(np.sort_complex(r) - np.sort_complex(r.conj()))) > 1e-9:
        return "part (b)'s complex roots do not come in conjugate pairs (a +- bj): T would not have real coefficients"
    return None


def _bandwidth_option(ratio):
    """The option of :data:`BANDWIDTH` for the bandwidth after the move over the bandwidth before, minus one."""
    return ("falls" if ratio < -0.01 else "same" if ratio <= 0.01 else "up-10" if ratio <= 0.1
            else "up-30" if ratio <= 0.3 else "up-more")


def _06b_d(ans, bandwidth_Hz, settling_s, overshoot_pct, model, factor):
    before = _step_metrics(_thesis_roots_on(model), model)["bandwidth_Hz"]
    after = _step_metrics(_moved(model, factor), model)["bandwidth_Hz"]
    return choice(ans, BANDWIDTH, _bandwidth_option(after / before - 1),
                  hint="compute both bandwidths as in part (a) and their ratio; do not guess from the roots alone")


def _draw06b(rng):
    """A specification that some roots of the thesis's kind meet and the thesis's roots miss, on a drawn model. The
    roots of the thesis's kind barely overshoot (a hundredth of a percent at most), so the overshoot limit is drawn
    (1, 2 or 5 %), last, and raised above any overshoot those roots have."""
    model = pick(rng, [1, 2, 3, 4, 5])
    thesis = _step_metrics(THESIS_ROOTS, model)
    for _ in range(50):
        r, th = pick(rng, [round(0.55 + 0.01 * i, 2) for i in range(21)]), pick(rng, [0.3, 0.4, 0.5])
        m = _step_metrics([r, r - 0.05, -0.5, 0.6 * np.exp(1j * th), 0.6 * np.exp(-1j * th)], model)
        band = (math.floor(m["bandwidth_Hz"] / 1.1 * 20) / 20, math.ceil(m["bandwidth_Hz"] * 1.1 * 20) / 20)
        spec = {"bandwidth_Hz": band, "settling_s": math.ceil(m["settling_s"] * 1.2 * 10) / 10}
        if not band[0] <= thesis["bandwidth_Hz"] <= band[1] or thesis["settling_s"] > spec["settling_s"]:
            factor = pick(rng, [0.8, 0.85, 0.9, 0.95])
            overshoot = float(max(pick(rng, [1.0, 2.0, 5.0]), math.ceil(m["overshoot_pct"] + 1)))
            return {**spec, "overshoot_pct": overshoot, "model": model, "factor": factor}
    raise RuntimeError(f"no specification found for model {model}")   # pragma: no cover -- every model has one


ASSIGNMENT = Assignment(
    "06b_closed_loop_poles", "Closed-loop roots for a specification", "§6.6–6.8", "06_pole_placement", 45,
    ("relate closed-loop roots to bandwidth, settling and overshoot",
     "choose roots that meet a specification, and check it",
     "see what the roots cost in controller gain"),
    {"bandwidth_Hz": (0.8, 1.0), "settling_s": 1.0, "overshoot_pct": 2.0, "model": 1, "factor": 0.9},
    {"a": Part("the bandwidth (Hz) and 2 % settling time (s) of the thesis's roots", 1, "numeric", _06b_a),
     "b": Part("five roots that meet the specification", 3, "design", _06b_b),
     "c": Part("||G||_2 of the minimal-order controller for those roots (graded on your roots of (b))", 2,
               "numeric", _06b_c, carries="b"),
     "d": Part("what moving the real dominant roots towards the origin does to the bandwidth (multiple choice)",
               1, "choice", _06b_d, BANDWIDTH)},
    _draw06b)
