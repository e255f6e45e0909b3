"""Graders for the course exercises (``notebooks/exercises/``).

Each grader takes a student's answer, recomputes what it should be with the
workbook's own toolkit, and returns :class:`Feedback`: what is right, what is
wrong, and a hint, without printing the expected answer.  A grader never raises
on a wrong answer; it raises :class:`AnswerError` only when the answer has the
wrong shape to be graded at all (and says what shape it wants).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import data, design, ident, robust, sim


class AnswerError(TypeError):
    """The answer cannot be graded: wrong type or shape (the message says what is expected)."""


@dataclass
class Feedback:
    """A grader's verdict.

    Parameters
    ----------
    exercise : str
        The exercise.
    right, wrong : list of str
        What was right and wrong.
    hint : str
        A hint for the next try.
    """

    exercise: str
    right: list = field(default_factory=list)
    wrong: list = field(default_factory=list)
    hint: str = ""

    @property
    def ok(self) -> bool:
        return bool(self.right) and not self.wrong

    def __str__(self):
        lines = [f"{self.exercise}: {'correct' if self.ok else 'not yet'}"]
        lines += [f"  + {r}" for r in self.right] + [f"  - {w}" for w in self.wrong]
        if not self.ok and self.hint:
            lines.append(f"  hint: {self.hint}")
        return "\n".join(lines)

    def _repr_markdown_(self):
        return "\n\n".join(["**" + str(self).splitlines()[0] + "**"] + [f"`{ln.strip()}`" for ln in str(self).splitlines()[1:]])

    def require(self):
        """Raise AssertionError unless the answer is right (the solution notebooks call this under test)."""
        if not self.ok:
            raise AssertionError(str(self))
        return self


def _no_answer(name):
    return Feedback(name, wrong=["no answer yet: fill in the answer cell"], hint="replace the None in the answer cell")


# ---------------------------------------------------------------- exercise 1: choose an ARX structure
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
    from . import data
    d = data.read_csv(data.path("synthetic", f"synthetic_orthosis_exp{exp}.csv"))
    return d.u_V.to_numpy(), d.y_V.to_numpy()


def arx_structure(answer, exp=1, tolerance=0.02) -> Feedback:
    """Exercise 1: an ARX structure (na, nb, nk) for the recording, judged on its second half.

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

    Returns
    -------
    Feedback
        The verdict.
    """
    name = "Exercise 1 (ARX structure)"
    if answer is None:
        return _no_answer(name)
    try:
        na, nb, nk = (int(v) for v in answer)
    except (TypeError, ValueError):
        raise AnswerError("answer must be a tuple (na, nb, nk) of integers") from None
    u, y = exercise_data(exp)
    h = len(u) // 2
    scan = ident.order_scan(u[:h], y[:h], u[h:], y[h:], range(1, 7), range(1, 7), range(1, 4))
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


# ---------------------------------------------------------------- exercise 2: the Sylvester matrix by hand
def sylvester_matrix(answer, A, B) -> Feedback:
    """Exercise 2: the student's Sylvester matrix of A F + B G (unknowns f1..f_nf, g0..g_ng, rows z^-1..).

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
    name = "Exercise 2 (Sylvester matrix)"
    if answer is None:
        return _no_answer(name)
    M = np.asarray(answer, dtype=float)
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


# ---------------------------------------------------------------- exercise 3: choose closed-loop poles
def _design_plant():
    A1, B1 = data.orthosis_model(1)
    return design.with_integrator(A1), B1


def step_metrics(roots, Ts=0.04):
    """Bandwidth (-3 dB, Hz), 2 % settling time (s) and overshoot (%) of B H / T for model 1 with an integrator.

    Parameters
    ----------
    roots : array_like
        Closed-loop roots in z.
    Ts : float
        Sampling time (s).

    Returns
    -------
    dict
        ``bandwidth_Hz``, ``settling_s`` and ``overshoot_pct``.
    """
    Ai, B = _design_plant()
    T = design.poly_from_roots(roots)
    H = design.precompensator(B, T)
    num, den = H * B, T
    n = 400
    y = ident.simulate(np.asarray(den) / den[0], num, np.ones(n))
    outside = np.flatnonzero(np.abs(y - 1) > 0.02)
    settle = (outside[-1] + 1) * Ts if outside.size else 0.0
    f = np.logspace(-3, np.log10(0.5 / Ts * 0.999), 3000)
    z1 = np.exp(-1j * 2 * np.pi * f * Ts)
    mag = np.abs(np.polyval(num[::-1], z1) / np.polyval(den[::-1], z1))
    below = np.flatnonzero(mag < 1 / np.sqrt(2))
    bw = float(f[below[0]]) if below.size else float("inf")
    return {"bandwidth_Hz": bw, "settling_s": float(settle), "overshoot_pct": float(max(0.0, 100 * (y.max() - 1)))}


def pole_choice(answer, bandwidth_Hz=(0.4, 0.6), settling_s=2.0, overshoot_pct=5.0) -> Feedback:
    """Exercise 3: five closed-loop roots (complex in conjugate pairs) for a 0.5 Hz, smooth design on model 1.

    Parameters
    ----------
    answer : list
        Five roots (complex in conjugate pairs).
    bandwidth_Hz : tuple of float
        Allowed bandwidth range (Hz).
    settling_s : float
        Longest 2 % settling time (s).
    overshoot_pct : float
        Largest overshoot (%).

    Returns
    -------
    Feedback
        The verdict.
    """
    name = "Exercise 3 (closed-loop poles)"
    if answer is None:
        return _no_answer(name)
    try:
        roots = np.asarray([complex(r) for r in answer])
    except (TypeError, ValueError):
        raise AnswerError("answer must be a list of 5 closed-loop roots (numbers or complex numbers)") from None
    fb = Feedback(name)
    if roots.size != 5:
        fb.wrong.append(f"{roots.size} roots given; deg T must be 5 here (na + nb - 1 allows up to 9, the thesis used 5)")
        return fb
    if np.any(np.abs(roots) >= 1):
        fb.wrong.append("a root lies on or outside the unit circle: the closed loop would be unstable")
        fb.hint = "all roots of T must satisfy |z| < 1"
        return fb
    try:
        m = step_metrics(roots)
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


# ---------------------------------------------------------------- exercise 4: Youla order and ||G||
def youla_norms(answer, max_np=3) -> Feedback:
    """Exercise 4: ||G||_2 of the L2-optimal controllers n_p = 0..max_np for the §6.8 design.

    Parameters
    ----------
    answer : list of float
        ||G||_2 for n_p = 0..max_np.
    max_np : int
        The highest order asked for.

    Returns
    -------
    Feedback
        The verdict.
    """
    name = "Exercise 4 (Youla's parameterisation)"
    if answer is None:
        return _no_answer(name)
    try:
        vals = np.asarray(answer, dtype=float).ravel()
    except (TypeError, ValueError):
        raise AnswerError(f"answer must be a list of {max_np + 1} numbers, ||G||_2 for n_p = 0..{max_np}") from None
    fb = Feedback(name)
    if vals.size != max_np + 1:
        fb.wrong.append(f"{vals.size} values given, {max_np + 1} expected (n_p = 0..{max_np})")
        return fb
    Ai, B, T, C = robust.thesis_design()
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


# ---------------------------------------------------------------- exercise 5: a controller against other plants
def mismatch_verdicts(answer, controller="np6") -> Feedback:
    """Exercise 5: for models 2-5 as the true plant, (does eq 6.23 hold everywhere?, is the closed loop stable?).

    Parameters
    ----------
    answer : dict
        ``{model: (holds, stable)}`` for models 2-5.
    controller : str
        The controller (``"min"``, ``"np0"``..).

    Returns
    -------
    Feedback
        The verdict.
    """
    name = "Exercise 5 (model mismatch)"
    if answer is None:
        return _no_answer(name)
    if not isinstance(answer, dict) or set(answer) != {2, 3, 4, 5}:
        raise AnswerError("answer must be a dict {2: (condition_holds, stable), 3: ..., 4: ..., 5: ...}")
    Ai, B, T, C = robust.thesis_design()
    F, G, _ = C[controller]
    fb = Feedback(name)
    for exp, given in sorted(answer.items()):
        try:
            cond, stable = (bool(v) for v in given)
        except (TypeError, ValueError):
            raise AnswerError("each value must be a pair of booleans (condition_holds, stable)") from None
        A_t, B_t = data.orthosis_model(exp)
        w, lhs, rhs = design.mismatch_condition(Ai, B, design.with_integrator(A_t), B_t, G, T)
        true_cond = bool(np.all(lhs < rhs))
        true_stable = robust.max_root_magnitude(A_t, B_t, F, G) < 1
        if cond == true_cond:
            fb.right.append(f"model {exp}: the sufficient condition verdict is right")
        else:
            fb.wrong.append(f"model {exp}: the sufficient condition verdict is wrong")
        if stable == true_stable:
            fb.right.append(f"model {exp}: the stability verdict is right")
        else:
            fb.wrong.append(f"model {exp}: the stability verdict is wrong"
                            + (" (a failed sufficient condition proves nothing)" if not true_cond and not stable else ""))
    if fb.wrong:
        fb.hint = "eq 6.23 is only sufficient; to know, compute the roots of A (1 - z^-1) F + B G for the true A and B"
    return fb


# ---------------------------------------------------------------- exercise 6: replay and the control effort
REPLAY = {"kind": "square", "f_Hz": 0.13, "amplitude": 4.0, "seconds": 60.0}


def replay_total_variation(order):
    """Total variation of u when model 1 is replayed under a Tables 6.1-6.3 controller.

    Parameters
    ----------
    order : str or int
        ``"min"`` or n_p.

    Returns
    -------
    float
        The total variation of u over the replay (V).

    """
    Ai, B, T, C = robust.thesis_design()
    A1, B1 = data.orthosis_model(1)
    n = int(REPLAY["seconds"] / sim.TS)
    ref = sim.reference(n, REPLAY["kind"], REPLAY["f_Hz"], REPLAY["amplitude"])
    run = sim.realtime_loop(sim.FrictionLeg(A1, B1), *C[order][:2], ref)
    return run.effort_total_variation


def replay_effort(answer) -> Feedback:
    """Exercise 6: the total variation of u for the minimal-order and the n_p = 6 controller, and which is smoother.

    Parameters
    ----------
    answer : dict
        Total variations and the smoother controller.

    Returns
    -------
    Feedback
        The verdict.
    """
    name = "Exercise 6 (real-time loop replay)"
    if answer is None:
        return _no_answer(name)
    if not isinstance(answer, dict) or not {"min", "np6", "smoother"} <= set(answer):
        raise AnswerError("answer must be a dict with keys 'min', 'np6' (total variation of u, V) and 'smoother' ('min' or 'np6')")
    fb = Feedback(name)
    ref = {k: replay_total_variation(k) for k in ("min", "np6")}
    for k in ("min", "np6"):
        v = float(answer[k])
        if abs(v - ref[k]) <= 0.01 * ref[k]:
            fb.right.append(f"the total variation for {k} is right")
        else:
            fb.wrong.append(f"the total variation for {k} is wrong")
            fb.hint = "total variation is sum |u(k) - u(k-1)| over the run, with rgo.sim.FrictionLeg(A1, B1) at its defaults"
    smoother = min(ref, key=ref.get)
    (fb.right if answer["smoother"] == smoother else fb.wrong).append("the verdict on which effort is smoother")
    return fb
