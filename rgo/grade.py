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
def _family(roots=None, model=1, max_np=7):
    """(Â, B, T, controllers): the §6.8 design, or one for ``roots`` on model ``model`` of Table 5.3."""
    if roots is None:
        return robust.thesis_design()
    A, B = data.orthosis_model(model)
    Ai, T = design.with_integrator(A), design.poly_from_roots(roots)
    return Ai, B, T, design.controller_family(Ai, B, T, max_np=max_np)


def youla_norms(answer, max_np=3, roots=None, model=1) -> Feedback:
    """Exercise 4: ||G||_2 of the L2-optimal controllers n_p = 0..max_np for a design on a Table 5.3 model.

    Parameters
    ----------
    answer : list of float
        ||G||_2 for n_p = 0..max_np.
    max_np : int
        The highest order asked for.
    roots : list of complex, optional
        The closed-loop roots (default: the §6.8 design, on the model Chapter 6 reconstructs).
    model : int
        The design model of Table 5.3 (with ``roots`` only).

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
    Ai, B, T, C = _family(roots, model, max_np)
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


def replay_run(order, replay=None):
    """Model 1 with friction (``sim.FrictionLeg`` at its defaults) replayed under a Tables 6.1-6.3 controller.

    Parameters
    ----------
    order : str
        ``"min"`` or one of ``"np0"`` to ``"np7"``.
    replay : dict, optional
        ``kind``, ``f_Hz``, ``amplitude`` (V) and ``seconds`` of the reference (default :data:`REPLAY`).

    Returns
    -------
    rgo.sim.Run
        The replay.
    """
    r = {**REPLAY, **(replay or {})}
    Ai, B, T, C = robust.thesis_design()
    A1, B1 = data.orthosis_model(1)
    ref = sim.reference(int(r["seconds"] / sim.TS), r["kind"], r["f_Hz"], r["amplitude"])
    return sim.realtime_loop(sim.FrictionLeg(A1, B1), *C[order][:2], ref)


def replay_total_variation(order, replay=None):
    """Total variation of u when model 1 is replayed under a Tables 6.1-6.3 controller.

    Parameters
    ----------
    order : str
        ``"min"`` or one of ``"np0"`` to ``"np7"``.
    replay : dict, optional
        The reference, as :func:`replay_run` takes it.

    Returns
    -------
    float
        The total variation of u over the replay (V).

    """
    return replay_run(order, replay).effort_total_variation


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


# ================================================================ graded parts: generic graders
def _as_array(answer, what):
    try:
        a = np.asarray(answer, dtype=complex)
    except (TypeError, ValueError):
        raise AnswerError(f"{what} must be a number or an array of numbers, got {type(answer).__name__}") from None
    if not np.all(np.isfinite(a)):
        raise AnswerError(f"{what} must hold finite numbers (no NaN or inf)")
    return a


def numeric(answer, expected, *, name, what="the value", rtol=1e-3, atol=1e-9, unordered=False, hint="") -> Feedback:
    """Grade a number or an array of numbers against the value the toolkit computes.

    Parameters
    ----------
    answer : number or array_like or None
        The student's value (``None``: not answered yet).
    expected : number or array_like
        The right value.
    name : str
        The part, as the feedback names it.
    what : str
        What the value is, as the feedback names it.
    rtol, atol : float
        Relative and absolute tolerance, entry by entry.
    unordered : bool
        Compare as a set of numbers (roots, poles): both sorted first.
    hint : str
        A hint given when the value is wrong.

    Returns
    -------
    Feedback
        Right when every entry is within ``atol + rtol |expected|``; otherwise which entries are off, and in which
        direction, but never the expected value.

    Examples
    --------
    >>> print(numeric(2.0001, 2.0, name="(a)", what="the gain"))
    (a): correct
      + the gain is right
    >>> print(numeric([1.0, 3.0], [1.0, 2.0], name="(b)", what="the coefficients", hint="recompute b1"))
    (b): not yet
      - the coefficients: entry [1] is too large
      hint: recompute b1
    """
    if answer is None:
        return _no_answer(name)
    a, e = _as_array(answer, what), np.asarray(expected, dtype=complex)
    fb = Feedback(name, hint=hint)
    if a.size != e.size:
        fb.wrong.append(f"{what}: {a.size} number(s) given, {e.size} expected"
                        + (f" (shape {e.shape})" if e.ndim > 1 else ""))
        return fb
    a, e = a.reshape(e.shape), e
    if unordered:
        a, e = np.sort_complex(a.ravel()), np.sort_complex(e.ravel())
    off = np.abs(a - e) > atol + rtol * np.abs(e)
    if not off.any():
        fb.right.append(f"{what} is right" if e.size == 1 else f"{what}: all {e.size} entries are right")
        return fb
    bad = [tuple(int(i) for i in ix) for ix in np.argwhere(np.atleast_1d(off))]
    words = []
    for ix in bad[:6]:
        d = (a - e)[ix] if e.ndim else a - e
        side = ("too large" if d.real > 0 else "too small") if abs(d.imag) <= abs(d.real) else "off in its imaginary part"
        words.append(f"entry {list(ix)} is {side}" if e.ndim else f"it is {side}")
    more = f" (and {len(bad) - 6} more)" if len(bad) > 6 else ""
    fb.wrong.append(f"{what}: " + ", ".join(words) + more)
    if not np.all(np.abs(e.imag) <= 1e-12) and unordered:
        fb.hint = fb.hint or "complex values come in conjugate pairs"
    return fb


def choice(answer, options, expected, *, name, hint="") -> Feedback:
    """Grade a multiple-choice answer.

    Parameters
    ----------
    answer : str or None
        The key of the option chosen (case-insensitive; ``None``: not answered yet).
    options : dict
        Key -> the option's text.
    expected : str
        The right key.
    name : str
        The part, as the feedback names it.
    hint : str
        A hint given when the choice is wrong.

    Returns
    -------
    Feedback
        The verdict.

    Raises
    ------
    AnswerError
        The answer is not one of the keys.

    Examples
    --------
    >>> print(choice("b", {"A": "it falls", "B": "it rises"}, "B", name="(c)"))
    (c): correct
      + B: it rises
    """
    if answer is None:
        return _no_answer(name)
    keys = {str(k).upper(): k for k in options}
    if str(answer).strip().upper() not in keys:
        raise AnswerError(f"answer must be one of {', '.join(repr(k) for k in options)}, got {answer!r}")
    k = keys[str(answer).strip().upper()]
    fb = Feedback(name, hint=hint)
    (fb.right if k == expected else fb.wrong).append(f"{k}: {options[k]}")
    return fb


TRENDS = {"falls": "it falls at every step up in order", "rises": "it rises at every step up in order",
          "neither": "it does not move one way only"}


def trend(values, rtol=1e-9) -> str:
    """The key of :data:`TRENDS` that describes a sequence.

    Parameters
    ----------
    values : array_like
        The values, in order.
    rtol : float
        Steps smaller than this, relative to the values, count as no move.

    Returns
    -------
    str
        ``"falls"``, ``"rises"`` or ``"neither"``.

    Examples
    --------
    >>> trend([3, 2, 1]), trend([1, 2, 3]), trend([1, 3, 2])
    ('falls', 'rises', 'neither')
    """
    v = np.asarray(values, dtype=float)
    d = np.diff(v)
    scale = rtol * np.max(np.abs(v))
    if np.all(d < -scale):
        return "falls"
    if np.all(d > scale):
        return "rises"
    return "neither"


# ================================================================ the assignments
@dataclass(frozen=True)
class Part:
    """One graded part of an assignment.

    Parameters
    ----------
    task : str
        What the part asks (a line, for the teacher's guide).
    points : int
        Its points (the nbgrader test cell of the part carries the same).
    kind : str
        How it is graded: ``"numeric"``, ``"choice"`` or ``"design"`` (a design checked against a specification).
    grader : callable
        ``grader(answer, **variant) -> Feedback``.
    options : dict, optional
        A multiple-choice part's options (key -> text), as its task cell lists them.
    """

    task: str
    points: int
    kind: str
    grader: object
    options: dict = None


@dataclass(frozen=True)
class Assignment:
    """A graded assignment of the course kit: a notebook of ``notebooks/exercises/`` and its parts.

    Parameters
    ----------
    name : str
        The notebook's stem, also the nbgrader assignment's name.
    title : str
        Its title.
    sections : str
        The thesis sections it follows.
    chapter : str
        The chapter notebook it follows.
    minutes : int
        The expected time.
    goals : tuple of str
        What a student learns.
    variant : dict
        The values this assignment asks about where the thesis printed others (a solution cannot be copied from
        the chapter notebook); the notebook's locked setup cell holds the same.
    parts : dict
        Label -> :class:`Part`.
    """

    name: str
    title: str
    sections: str
    chapter: str
    minutes: int
    goals: tuple
    variant: dict
    parts: dict

    @property
    def points(self) -> int:
        return sum(p.points for p in self.parts.values())


# ---------------------------------------------------------------- 04: the drive model, discretised
def _drive(Kp, Ki, Ts):
    from . import driver
    A, B = driver.closed_loop_matrices(Kp, Ki, driver.MotorParameters.thesis(gearbox=True), with_filter=False)
    Ad, Bd = driver.discretise(A, B, Ts)
    return A, B, Ad, Bd


SERIES = {"A": "it agrees with the exact hold to within 1 %",
          "B": "it is off by more than 1 % but by less than a factor of 10",
          "C": "it is off by orders of magnitude: A Ts is far from small, so four terms are not enough",
          "D": "it is the exact hold itself"}


def _d04(Kp, Ki, Ts):
    from . import driver
    A, B, Ad, Bd = _drive(Kp, Ki, Ts)
    As, _ = driver.series_discretise(A, B, Ts, terms=4)
    err = np.max(np.abs(As - Ad)) / np.max(np.abs(Ad))
    return "D" if err < 1e-12 else "A" if err <= 0.01 else "B" if err <= 10 else "C"


# ---------------------------------------------------------------- 05: ARX identification and validation
def _arx05(exp):
    u, y = exercise_data(exp)
    h = len(u) // 2
    scan = ident.order_scan(u[:h], y[:h], u[h:], y[h:], range(1, 7), range(1, 7), range(1, 4))
    return ident.arx(u[:h], y[:h], *ident.select_structure(scan, 0.02))


def _fits05(exp, others):
    m = _arx05(exp)
    out = {}
    for e in others:
        u, y = exercise_data(e)
        out[e] = ident.fit_percent(y, ident.simulate(m.A, m.B, u))
    return out


def _dict_answer(answer, keys, what):
    if answer is None:
        return None
    if not isinstance(answer, dict) or set(answer) != set(keys):
        raise AnswerError(f"{what} must be a dict with keys {sorted(keys)}, got {answer!r}")
    return [answer[k] for k in sorted(keys)]


# ---------------------------------------------------------------- 06a: Sylvester and Diophantine
def _sizes06a(model):
    A, B = data.orthosis_model(model)
    return design.sylvester(design.with_integrator(A), B).shape


def _fg06a(model, roots):
    A, B = data.orthosis_model(model)
    return design.diophantine(design.with_integrator(A), B, design.poly_from_roots(roots))


def _pair(answer, what):
    if answer is None:
        return None
    try:
        F, G = answer
    except (TypeError, ValueError):
        raise AnswerError(f"{what} must be a pair (F, G) of coefficient arrays") from None
    return np.concatenate([np.ravel(np.asarray(F, dtype=float)), np.ravel(np.asarray(G, dtype=float))]) \
        if np.size(F) + np.size(G) else None


# ---------------------------------------------------------------- 06b: closed-loop roots for a specification
THESIS_ROOTS = [0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j]
DOMINANT = {"rises": "the bandwidth rises", "falls": "the bandwidth falls", "neither": "the bandwidth does not change"}


def _d06b():
    m0 = step_metrics(THESIS_ROOTS)["bandwidth_Hz"]
    m1 = step_metrics([0.9 * r for r in THESIS_ROOTS[:2]] + THESIS_ROOTS[2:])["bandwidth_Hz"]
    return trend([m0, m1], rtol=1e-3)


def _g06b(answer, roots):
    if roots is None:
        return Feedback("(c)", wrong=["answer part (b) first: this part uses its roots"], hint="fill in answer_b")
    T = design.poly_from_roots(roots)
    Ai, B = _design_plant()
    return numeric(answer, design.l2_norm(design.diophantine(Ai, B, T)[1]), name="(c)", what="||G||_2",
                   hint="solve the Diophantine equation for your T with rgo.design.diophantine")


# ---------------------------------------------------------------- 06c: Youla's parameterisation
def _small_youla(roots):
    A, B = np.array([1, -1.065, 0.0833]), np.array([0, 1, -0.1])
    F0, G0 = design.diophantine(A, B, design.poly_from_roots(roots))
    return design.youla(A, B, F0, G0, 1)[2]


def _orders06c(roots, model, max_np):
    Ai, B, T, C = _family(roots, model, max_np)
    f = np.linspace(2.0, 12.49, 400)
    rows = []
    for k in range(max_np + 1):
        F, G, _ = C[f"np{k}"]
        rows.append((design.l2_norm(G), robust.margins(robust.loop(Ai, B, F, G))["gm_dB"][0],
                     float(np.max(robust.noise_responses(Ai, B, F, G, f)["e->u"]))))
    return np.array(rows)


# ---------------------------------------------------------------- 07a: a controller against other plants
MISMATCH = {"A": "raising the order made eq 6.23 hold for every model, and every loop is stable",
            "B": "every loop is stable now, but eq 6.23 still fails for some model: it is only sufficient",
            "C": "some loop is still unstable",
            "D": "nothing changed: the same loops are stable as with the minimal order"}


def _mismatch07a(design_model, order, roots, others):
    A, B = data.orthosis_model(design_model)
    Ai, T = design.with_integrator(A), design.poly_from_roots(roots)
    C = design.controller_family(Ai, B, T, max_np=max(int(order[2:]), 0) if order != "min" else 0)
    F, G, _ = C[order]
    out = {}
    for e in others:
        A_t, B_t = data.orthosis_model(e)
        w, lhs, rhs = design.mismatch_condition(Ai, B, design.with_integrator(A_t), B_t, G, T)
        out[e] = (bool(np.all(lhs < rhs)), robust.max_root_magnitude(A_t, B_t, F, G))
    return out


def _d07a(design_model, order, roots, others):
    lo = _mismatch07a(design_model, "min", roots, others)
    hi = _mismatch07a(design_model, order, roots, others)
    if any(r >= 1 for _, r in hi.values()):
        return "C"
    if all((r < 1) == (r0 < 1) for (_, r), (_, r0) in zip(hi.values(), lo.values())):
        return "D"
    return "A" if all(c for c, _ in hi.values()) else "B"


# ---------------------------------------------------------------- 07b: the real-time loop
FRICTION = {"worse": "the friction leg tracks worse than the linear loop (larger RMS error)",
            "better": "the friction leg tracks better than the linear loop",
            "same": "they track alike (within 1 %)"}


def _d07b(order, replay):
    r = {**REPLAY, **replay}
    Ai, B, T, C = robust.thesis_design()
    A1, B1 = data.orthosis_model(1)
    ref = sim.reference(int(r["seconds"] / sim.TS), r["kind"], r["f_Hz"], r["amplitude"])
    lin = float(np.sqrt(np.mean((sim.linear_response(A1, B1, *C[order][:2], ref) - ref) ** 2)))
    fric = replay_run(order, replay).tracking_rms
    return "same" if abs(fric - lin) <= 0.01 * lin else "worse" if fric > lin else "better"


def _replay_pair(answer, keys, replay, attr, what, hint):
    vals = _dict_answer(answer, keys, what)
    return numeric(vals, [getattr(replay_run(k, replay), attr) for k in sorted(keys)], name="", what=what,
                   rtol=0.01, hint=hint)


ASSIGNMENTS = {a.name: a for a in [
    Assignment(
        "04_drive_discretisation", "The drive model, discretised", "§4.8–4.9 (eq 4.33–4.36)", "04b_pi_gains", 40,
        ("write the closed-loop state-space model of the PI-driven motor with gearbox for given gains",
         "discretise it exactly (zero-order hold, matrix exponential) and relate discrete to continuous poles",
         "see why the truncated series of eq 4.36 fails for a stiff model"),
        {"Kp": 10.0, "Ki": 15000.0, "Ts": 0.005},
        {"a": Part("A and B of eq 4.33 for the variant's gains", 2, "numeric",
                   lambda ans, Kp, Ki, Ts: numeric(None if ans is None else np.concatenate(
                       [np.ravel(np.asarray(m, dtype=float)) for m in ans]),
                       np.concatenate([np.ravel(m) for m in _drive(Kp, Ki, Ts)[:2]]), name="(a)", what="A and B",
                       hint="states (I, W, Z); Vt = Kp (Vref - H3 W) + Ki Z; the gearbox's J_eq and B_eq")),
         "b": Part("A_d and B_d by the exact zero-order hold at Ts", 2, "numeric",
                   lambda ans, Kp, Ki, Ts: numeric(None if ans is None else np.concatenate(
                       [np.ravel(np.asarray(m, dtype=float)) for m in ans]),
                       np.concatenate([np.ravel(m) for m in _drive(Kp, Ki, Ts)[2:]]), name="(b)", what="A_d and B_d",
                       rtol=1e-4, atol=1e-8, hint="expm of the block matrix [[A, B], [0, 0]] Ts gives A_d and B_d")),
         "c": Part("the poles of the discrete model", 2, "numeric",
                   lambda ans, Kp, Ki, Ts: numeric(ans, np.linalg.eigvals(_drive(Kp, Ki, Ts)[2]), name="(c)",
                                                   what="the poles", rtol=1e-4, atol=1e-8, unordered=True,
                                                   hint="the poles of A_d are exp(lambda Ts), lambda those of A")),
         "d": Part("what the four-term series of eq 4.36 gives at Ts (multiple choice)", 1, "choice",
                   lambda ans, Kp, Ki, Ts: choice(ans, SERIES, _d04(Kp, Ki, Ts), name="(d)",
                                                  hint="compare rgo.driver.series_discretise(A, B, Ts) with A_d"), options=SERIES)}),
    Assignment(
        "05_arx_structure", "ARX identification and validation", "§5.1.3, §5.5–5.8", "05b_orthosis_identification",
        45,
        ("choose an ARX structure by its loss on data not used for the estimate",
         "estimate the model by least squares", "validate it on another experiment's recording"),
        {"exp": 2, "others": (1, 3)},
        {"a": Part("the structure (na, nb, nk) by split-half validation", 2, "numeric",
                   lambda ans, exp, others: arx_structure(ans, exp=exp)),
         "b": Part("the coefficients a1..a_na and the b's of that model", 2, "numeric",
                   lambda ans, exp, others: numeric(
                       None if ans is None else np.concatenate([np.ravel(ans[0])[1:], np.trim_zeros(np.ravel(ans[1]), "f")]),
                       np.concatenate([_arx05(exp).A[1:], np.trim_zeros(_arx05(exp).B, "f")]), name="(b)",
                       what="the coefficients", rtol=1e-3, atol=1e-6,
                       hint="rgo.ident.arx on the first half, with the structure of part (a)")),
         "c": Part("the fit (%) of its simulation on the other experiments", 2, "numeric",
                   lambda ans, exp, others: numeric(_dict_answer(ans, others, "answer"),
                                                    [_fits05(exp, others)[e] for e in sorted(others)], name="(c)",
                                                    what="the fits", rtol=0, atol=0.5,
                                                    hint="simulate the model (rgo.ident.simulate) on each recording's "
                                                         "u and compare with its y (rgo.ident.fit_percent)")),
         "d": Part("which other experiment the model explains best", 1, "choice",
                   lambda ans, exp, others: choice(ans, {e: f"experiment {e}" for e in others},
                                                   max(_fits05(exp, others), key=_fits05(exp, others).get),
                                                   name="(d)"))}),
    Assignment(
        "06a_sylvester_by_hand", "The Sylvester matrix and the Diophantine equation", "§6.1–6.2, §6.5, §6.8",
        "06_pole_placement", 45,
        ("write the Sylvester matrix of A F + B G = T by hand for a small plant",
         "solve the Diophantine equation by hand and check it with rgo.design",
         "count unknowns and equations for the thesis's plant and design its controller"),
        {"A": [1.0, -1.3, 0.42], "B": [0.0, 1.0, 0.4], "roots": [0.5, 0.4 + 0.3j, 0.4 - 0.3j], "model": 2},
        {"a": Part("the Sylvester matrix of the small plant", 2, "numeric",
                   lambda ans, A, B, roots, model: sylvester_matrix(ans, np.array(A), np.array(B))),
         "b": Part("f1, g0, g1 solved by hand", 2, "numeric",
                   lambda ans, A, B, roots, model: numeric(ans, np.concatenate(
                       [x[1:] if i == 0 else x for i, x in enumerate(
                           design.diophantine(A, B, design.poly_from_roots(roots)))]), name="(b)",
                       what="(f1, g0, g1)", hint="solve M x = t - a: t holds T's coefficients, a A's, past the 1")),
         "c": Part("the Sylvester matrix's size for the Table 5.3 model with its integrator", 1, "numeric",
                   lambda ans, A, B, roots, model: numeric(ans, _sizes06a(model), name="(c)",
                                                           what="(equations, unknowns)", rtol=0, atol=0,
                                                           hint="deg F = deg B - 1, deg G = deg(A (1 - z^-1)) - 1")),
         "d": Part("F and G for that model and the §6.8 roots, with rgo.design", 2, "numeric",
                   lambda ans, A, B, roots, model: numeric(_pair(ans, "answer"),
                                                           np.concatenate(_fg06a(model, THESIS_ROOTS)), name="(d)",
                                                           what="F and G", rtol=1e-6, atol=1e-9,
                                                           hint="the design plant has the integrator: "
                                                                "rgo.design.with_integrator(A)"))}),
    Assignment(
        "06b_closed_loop_poles", "Closed-loop roots for a specification", "§6.6–6.8", "06_pole_placement", 45,
        ("relate closed-loop roots to bandwidth, settling and overshoot",
         "choose roots that meet a specification, and check it",
         "see what the roots cost in controller gain"),
        {"bandwidth_Hz": (0.8, 1.0), "settling_s": 1.0, "overshoot_pct": 2.0},
        {"a": Part("the bandwidth (Hz) and 2 % settling time (s) of the thesis's roots", 1, "numeric",
                   lambda ans, bandwidth_Hz, settling_s, overshoot_pct: numeric(
                       ans, [step_metrics(THESIS_ROOTS)[k] for k in ("bandwidth_Hz", "settling_s")], name="(a)",
                       what="(bandwidth, settling time)", rtol=0.01, atol=0.01,
                       hint="rgo.grade.step_metrics(roots)")),
         "b": Part("five roots that meet the specification", 3, "design",
                   lambda ans, bandwidth_Hz, settling_s, overshoot_pct: pole_choice(
                       ans, bandwidth_Hz=bandwidth_Hz, settling_s=settling_s, overshoot_pct=overshoot_pct)),
         "c": Part("||G||_2 of the minimal-order controller for those roots", 2, "numeric",
                   lambda ans, bandwidth_Hz, settling_s, overshoot_pct, roots=None: _g06b(ans, roots)),
         "d": Part("what moving the real dominant roots towards the origin does (multiple choice)", 1, "choice",
                   lambda ans, bandwidth_Hz, settling_s, overshoot_pct: choice(ans, DOMINANT, _d06b(), name="(d)"), options=DOMINANT)}),
    Assignment(
        "06c_youla_order", "Raising the order with Youla's parameterisation", "§6.3–6.5, §7.1–7.2",
        "06_pole_placement", 60,
        ("derive the L2-optimal P for n_p = 1 by the §6.5 algebra",
         "raise the order of a controller with rgo.design.youla",
         "judge what the order does to ||G||_2, the gain margin and the noise gain"),
        {"small_roots": [0.7, 0.5 + 0.3j, 0.5 - 0.3j], "roots": [0.8, 0.75, -0.5, 0.6 + 0.4j, 0.6 - 0.4j],
         "model": 1, "max_np": 4},
        {"a": Part("P = (p0, p1) for n_p = 1 on the §6.5 plant, by the normal equations", 2, "numeric",
                   lambda ans, small_roots, roots, model, max_np: numeric(
                       ans, _small_youla(small_roots), name="(a)", what="(p0, p1)", rtol=1e-4,
                       hint="G = G0 - A P: set the derivatives of the sum of G's squared coefficients to zero")),
         "b": Part("||G||_2 for n_p = 0..max_np on the orthosis design", 2, "numeric",
                   lambda ans, small_roots, roots, model, max_np: youla_norms(ans, max_np, roots, model)),
         "c": Part("the trend of ||G||_2 with n_p (multiple choice)", 1, "choice",
                   lambda ans, small_roots, roots, model, max_np: choice(
                       ans, TRENDS, trend(_orders06c(roots, model, max_np)[:, 0]), name="(c)"), options=TRENDS),
         "d": Part("the trend of the (first) gain margin (multiple choice)", 1, "choice",
                   lambda ans, small_roots, roots, model, max_np: choice(
                       ans, TRENDS, trend(_orders06c(roots, model, max_np)[:, 1]), name="(d)",
                       hint="robust.margins(robust.loop(Ai, B, F, G))['gm_dB'][0] for each order"), options=TRENDS),
         "e": Part("the trend of the peak noise gain |e -> u| over 2–12.5 Hz (multiple choice)", 1, "choice",
                   lambda ans, small_roots, roots, model, max_np: choice(
                       ans, TRENDS, trend(_orders06c(roots, model, max_np)[:, 2]), name="(e)",
                       hint="the largest of robust.noise_responses(...)['e->u'] on the band, order by order"),
                   options=TRENDS)}),
    Assignment(
        "07a_model_mismatch", "A controller against other plants", "§6.4 (eq 6.23), §7.3", "07a_robustness", 40,
        ("apply the sufficient condition of eq 6.23 to a model mismatch",
         "decide stability exactly from the closed-loop roots",
         "see what raising the order does to robustness"),
        {"design_model": 4, "order": "np3", "roots": THESIS_ROOTS, "others": (1, 2, 3, 5)},
        {"a": Part("eq 6.23's verdict for the minimal-order controller, model by model", 2, "numeric",
                   lambda ans, design_model, order, roots, others: numeric(
                       _dict_answer(ans, others, "answer"),
                       [c for c, _ in _mismatch07a(design_model, "min", roots, others).values()], name="(a)",
                       what="the verdicts", rtol=0, atol=0, hint="rgo.design.mismatch_condition; holds = lhs < rhs "
                                                                  "at every frequency")),
         "b": Part("whether each closed loop is in fact stable (minimal order)", 2, "numeric",
                   lambda ans, design_model, order, roots, others: numeric(
                       _dict_answer(ans, others, "answer"),
                       [r < 1 for _, r in _mismatch07a(design_model, "min", roots, others).values()], name="(b)",
                       what="the verdicts", rtol=0, atol=0,
                       hint="eq 6.23 is only sufficient; the roots of A (1 - z^-1) F + B G decide")),
         "c": Part("the largest closed-loop root magnitude with the raised order, model by model", 2, "numeric",
                   lambda ans, design_model, order, roots, others: numeric(
                       _dict_answer(ans, others, "answer"),
                       [r for _, r in _mismatch07a(design_model, order, roots, others).values()], name="(c)",
                       what="the root magnitudes", rtol=1e-3, hint="rgo.robust.max_root_magnitude(A, B, F, G)")),
         "d": Part("what raising the order did (multiple choice)", 1, "choice",
                   lambda ans, design_model, order, roots, others: choice(
                       ans, MISMATCH, _d07a(design_model, order, roots, others), name="(d)"), options=MISMATCH)}),
    Assignment(
        "07b_realtime_replay", "A tracking run through the real-time loop", "§7.4–7.6, Appendix A",
        "07b_closed_loop_replay", 40,
        ("run a controller in the sampled, quantised loop of Appendix A around a leg with friction",
         "measure tracking and control effort", "compare with the linear loop of Chapter 6"),
        {"replay": {"kind": "square", "f_Hz": 0.2, "amplitude": 3.0, "seconds": 40.0}, "orders": ("min", "np3")},
        {"a": Part("the total variation of u for each controller", 2, "numeric",
                   lambda ans, replay, orders: _named(_replay_pair(
                       ans, orders, replay, "effort_total_variation", "the total variations",
                       "sum |u(k) - u(k-1)| over the run (rgo.sim.Run.effort_total_variation)"), "(a)")),
         "b": Part("which controller's effort is smoother", 1, "choice",
                   lambda ans, replay, orders: choice(
                       ans, {k: f"the {k} controller" for k in orders},
                       min(orders, key=lambda k: replay_total_variation(k, replay)), name="(b)")),
         "c": Part("the RMS tracking error for each controller", 2, "numeric",
                   lambda ans, replay, orders: _named(_replay_pair(
                       ans, orders, replay, "tracking_rms", "the RMS errors",
                       "sqrt(mean((y - ref)^2)) over the run (rgo.sim.Run.tracking_rms)"), "(c)")),
         "d": Part("friction leg against the linear loop (multiple choice)", 1, "choice",
                   lambda ans, replay, orders: choice(ans, FRICTION, _d07b(orders[-1], replay), name="(d)",
                                                      hint="rgo.sim.linear_response gives the linear loop's y"), options=FRICTION)}),
]}


def _named(fb, name):
    fb.exercise = name
    return fb


def check(assignment, part, answer, **variant) -> Feedback:
    """Grade one part of an assignment: what the notebooks' test cells (and nbgrader's autograder) call.

    Parameters
    ----------
    assignment : str
        A key of :data:`ASSIGNMENTS` (the notebook's stem).
    part : str
        The part's label (``"a"``, ``"b"``, ...).
    answer : object
        The student's answer (``None``: not answered yet).
    **variant
        The assignment's variant, as its notebook's setup cell sets it (defaults: :attr:`Assignment.variant`),
        and for a part that builds on another, that part's answer (``roots=answer_b``).

    Returns
    -------
    Feedback
        The verdict, named by assignment and part.

    Raises
    ------
    KeyError
        No such assignment or part (the message lists the known ones).
    AnswerError
        The answer has a shape that cannot be graded.

    Examples
    --------
    >>> print(check("06a_sylvester_by_hand", "c", (9, 9), model=2))
    06a_sylvester_by_hand (c): correct
      + (equations, unknowns): all 2 entries are right
    >>> check("06a_sylvester_by_hand", "c", None).ok
    False
    """
    if assignment not in ASSIGNMENTS:
        raise KeyError(f"no assignment {assignment!r}; known: {', '.join(ASSIGNMENTS)}")
    a = ASSIGNMENTS[assignment]
    if part not in a.parts:
        raise KeyError(f"assignment {assignment!r} has no part {part!r}; its parts: {', '.join(a.parts)}")
    unknown = set(variant) - set(a.variant) - {"roots"}
    if unknown:
        raise KeyError(f"assignment {assignment!r} has no variant setting {', '.join(sorted(unknown))}; "
                       f"its settings: {', '.join(a.variant)}")
    fb = a.parts[part].grader(answer, **{**a.variant, **variant})
    fb.exercise = f"{assignment} ({part})"
    return fb


def guide():
    """The teacher's guide as a table: one row per graded part, with its assignment, task, kind and points.

    Returns
    -------
    pandas.DataFrame
        Columns ``assignment``, ``part``, ``task``, ``kind``, ``points``.

    Examples
    --------
    >>> g = guide()
    >>> int(g.groupby("assignment").part.count().min()) >= 3
    True
    """
    import pandas as pd
    return pd.DataFrame([{"assignment": a.name, "part": k, "task": p.task, "kind": p.kind, "points": p.points}
                         for a in ASSIGNMENTS.values() for k, p in a.parts.items()])
