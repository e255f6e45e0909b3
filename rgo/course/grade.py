"""The course kit's assignments (``notebooks/exercises/``) and their graders.

:data:`ASSIGNMENTS` lists every assignment with its thesis sections, goals, time, variant and graded parts;
:func:`check` grades one part, and is what each part's check cell (and nbgrader's autograder, through the same
cell) calls.  Each grader takes a student's answer, recomputes what it should be with the workbook's own toolkit
for the assignment's variant, and returns :class:`Feedback`: what is right, what is wrong, and a hint, without
printing the expected answer.  A grader never raises on a wrong answer; it raises :class:`AnswerError` only when
the answer has the wrong shape to be graded at all (and says what shape it wants).  Besides the generic
:func:`numeric` and :func:`choice`, the graders of parts that need more than a comparison (an ARX structure, a
Sylvester matrix, a design against a specification, Youla norms) are public for teachers' own notebooks.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from .. import data, design, ident, robust, sim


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
        """Raise AssertionError unless the answer is right (for a teacher's own checks; the assignments' hidden
        tests assert ``feedback.ok``)."""
        if not self.ok:
            raise AssertionError(str(self))
        return self


# ---------------------------------------------------------------- whose variant: one per student
#: The environment variable a grader of one's own sets to grade a submission as a given student's
#: (:func:`rgo.course.release.score` does); nbgrader's autograder needs none (see :func:`student_id`).
STUDENT_ENV = "RGO_STUDENT"


def student_id(given=None):
    """The student whose variant a notebook asks about, or None for the assignment's standard variant.

    In the order tried: the student nbgrader's autograder is grading (it runs each submission in
    ``autograded/<student>/<assignment>/``, so a submission is always graded against its own student's
    variant, whatever id was typed into it); the id in the environment variable :data:`STUDENT_ENV`; the id the
    student typed in the notebook (``given``); JupyterHub's user name (``JUPYTERHUB_USER``, the id nbgrader's
    exchange submits under). Without any of them: None.

    Parameters
    ----------
    given : str, optional
        The id typed in the notebook's student cell (``student_id = "s1234"``).

    Returns
    -------
    str or None
        The id.

    Raises
    ------
    ValueError
        ``given`` is not a string of letters, digits, ``.``, ``_``, ``-`` or ``@``.

    Examples
    --------
    >>> student_id("s1234")
    's1234'
    >>> student_id(1234)
    Traceback (most recent call last):
    ...
    ValueError: student_id must be your id as a string ("s1234") or None, got 1234
    """
    if os.environ.get("NBGRADER_EXECUTION") == "autograde":
        here = Path.cwd()
        if here.parent.parent.name == "autograded":
            return here.parent.name
    for sid in (os.environ.get(STUDENT_ENV), given, os.environ.get("JUPYTERHUB_USER")):
        if sid is None or sid == "":
            continue
        if not isinstance(sid, str) or not re.fullmatch(r"[A-Za-z0-9._@-]+", sid.strip()):
            raise ValueError(f'student_id must be your id as a string ("s1234") or None, got {sid!r}')
        return sid.strip()
    return None


class Variant(dict):
    """An assignment's variant (a dict of its settings) that knows whose it is: ``print(variant)`` says so.

    Parameters
    ----------
    values : dict
        The settings.
    student : str or None
        The student it was drawn for (None: the standard variant).
    """

    def __init__(self, values, student=None):
        super().__init__(values)
        self.student = student

    def __str__(self):
        settings = "; ".join(f"{k} = {v!r}" for k, v in self.items())
        if self.student is None:
            return (f"the standard variant (no student id: type yours into student_id above, or your course's "
                    f"grader will grade you on your own variant, not this one): {settings}")
        return f"the variant of student {self.student!r}: {settings}"


def _seed(assignment, student):
    import hashlib
    return int.from_bytes(hashlib.sha256(f"{assignment}/{student}".encode()).digest()[:8], "little")


def variant(assignment, student=None) -> Variant:
    """The variant an assignment asks a student about: drawn from the student's id, so that each student of a
    class gets one of their own and nbgrader grades each submission against its student's.

    A notebook's setup cell calls ``variant = grade.variant(NAME, student_id)``. A teacher who wants one variant
    for the whole class writes it there instead (``variant = {...}``; the standard one is
    :attr:`Assignment.variant`).

    Parameters
    ----------
    assignment : str
        A key of :data:`ASSIGNMENTS`.
    student : str, optional
        The id typed in the notebook (see :func:`student_id` for the ids that take precedence).

    Returns
    -------
    Variant
        The settings; the standard variant when no id is known.

    Examples
    --------
    >>> v = variant("06b_closed_loop_poles", "s1234")
    >>> v == variant("06b_closed_loop_poles", "s1234") != variant("06b_closed_loop_poles", "s1235")
    True
    >>> v.student, sorted(v) == sorted(ASSIGNMENTS["06b_closed_loop_poles"].variant)
    ('s1234', True)
    """
    if assignment not in ASSIGNMENTS:
        raise KeyError(f"assignment: no assignment {assignment!r}; known: {', '.join(ASSIGNMENTS)}")
    a = ASSIGNMENTS[assignment]
    sid = student_id(student)
    if sid is None:
        return Variant(a.variant)
    return Variant(a.draw(np.random.default_rng(_seed(assignment, sid))), sid)


def _no_answer(name):
    return Feedback(name, wrong=["no answer yet: fill in the answer cell"], hint="replace the None in the answer cell")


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
    from .. import data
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
        return _no_answer(name)
    try:
        if any(isinstance(v, (complex, np.complexfloating)) for v in answer):
            raise TypeError("complex")
        na, nb, nk = (int(v) for v in answer)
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
        return _no_answer(name)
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


# ---------------------------------------------------------------- closed-loop roots for a specification (06b, b)
def _plant(model, what="model"):
    """(A, B, Ts) of a Table 5.3 model (1-5) or of a plant of one's own, ``{"A": [...], "B": [...], "Ts": 0.04}``
    (:func:`rgo.course.explore.plant_of`)."""
    from .explore import plant_of
    if isinstance(model, tuple) and model and all(isinstance(kv, tuple) and len(kv) == 2 for kv in model):
        model = dict(model)                       # a variant value made hashable by _key
    try:
        A, B, Ts, _ = plant_of(model)
    except ValueError as exc:
        raise ValueError(f"{what}: {str(exc).removeprefix('model: ')}") from None
    return A, B, Ts


def _design_plant(model=1):
    A, B, Ts = _plant(model)
    return design.with_integrator(A), B, Ts


@lru_cache(maxsize=256)
def _metrics(roots, model=1):
    """Bandwidth (-3 dB, Hz), 2 % settling time (s) and overshoot (%) of r -> y for closed-loop ``roots`` on
    ``model`` with an integrator, computed with the chapter's own tools (:func:`rgo.design.closed_loop`,
    :func:`rgo.design.settling_time`, :func:`rgo.design.bandwidth_Hz`) over 400 samples."""
    import control
    Ai, B, Ts = _design_plant(model)
    T = design.poly_from_roots(list(roots))
    F, G = design.diophantine(Ai, B, T)
    r_y = design.closed_loop(Ai, B, F, G, design.precompensator(B, T), Ts)["r->y"]
    t, y = control.step_response(r_y, T=np.arange(400) * Ts)
    y = np.ravel(y)
    return {"bandwidth_Hz": design.bandwidth_Hz(r_y, Ts), "settling_s": design.settling_time(t, y),
            "overshoot_pct": float(max(0.0, 100 * (y.max() - 1)))}


def _step_metrics(roots, model=1):
    return _metrics(tuple(complex(r) for r in roots), _key(model))


def pole_choice(answer, bandwidth_Hz=(0.4, 0.6), settling_s=2.0, overshoot_pct=5.0, model=1) -> Feedback:
    """Five closed-loop roots (complex in conjugate pairs) for a specification, on a model with an integrator.

    The defaults are the thesis's own design (about 0.5 Hz, smooth); the assignment asks for a faster one.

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
    model : int or dict
        The plant: a Table 5.3 model (1-5) or ``{"A": [...], "B": [...], "Ts": ...}`` of one's own.

    Returns
    -------
    Feedback
        The verdict.
    """
    name = "closed-loop poles"
    if answer is None:
        return _no_answer(name)
    roots = as_roots(answer)
    fb = Feedback(name)
    if roots.size != 5:
        fb.wrong.append(f"{roots.size} roots given; deg T must be 5 here (na + nb - 1 allows up to 9, the thesis used 5)")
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


# ---------------------------------------------------------------- Youla order and ||G|| (06c, part b)
def _family(roots=None, model=1, max_np=7):
    """(Â, B, T, controllers): the §6.8 design, or one for ``roots`` on model ``model`` of Table 5.3."""
    if roots is None:
        return robust.thesis_design()
    A, B, _ = _plant(model)
    Ai, T = design.with_integrator(A), design.poly_from_roots(roots)
    return Ai, B, T, design.controller_family(Ai, B, T, max_np=max_np)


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
        return _no_answer(name)
    try:
        vals = np.asarray(answer).ravel()
        if np.iscomplexobj(vals):
            raise TypeError("complex")
        vals = vals.astype(float)
    except (TypeError, ValueError):
        raise AnswerError(f"answer must be a list of {max_np + 1} real numbers, ||G||_2 for n_p = 0..{max_np}") from None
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


# ---------------------------------------------------------------- replays of the real-time loop (07b)
_REPLAY = {"kind": "square", "f_Hz": 0.13, "amplitude": 4.0, "seconds": 60.0}


def _replay_run(order, replay=None):
    """Model 1 with friction (``sim.FrictionLeg`` at its defaults) replayed under a Tables 6.1-6.3 controller
    ``order`` (``"min"``, ``"np0"``..``"np7"``) for ``replay`` (``kind``, ``f_Hz``, ``amplitude`` (V), ``seconds``)."""
    r = {**_REPLAY, **(replay or {})}
    Ai, B, T, C = robust.thesis_design()
    A1, B1 = data.orthosis_model(1)
    ref = sim.reference(int(r["seconds"] / sim.TS), r["kind"], r["f_Hz"], r["amplitude"])
    return sim.realtime_loop(sim.FrictionLeg(A1, B1), *C[order][:2], ref)


# ================================================================ graded parts: generic graders
ROOT_FORMATS = ("numbers (0.72), complex numbers (0.5+0.3j, or 0.6 * np.exp(0.4j)) or [re, im] pairs as the "
                "chapters' parameters cells write them ([[0.72, 0], [0.5, 0.3], [0.5, -0.3]])")


def as_roots(answer, what="answer") -> np.ndarray:
    """Closed-loop roots in any format the chapters use, as complex numbers: numbers, complex numbers, ``[re, im]``
    pairs (Chapter 6's parameters cells) or an n x 2 array of them, mixed as one likes.

    Parameters
    ----------
    answer : sequence
        The roots.
    what : str
        What the answer is, for the message.

    Returns
    -------
    numpy.ndarray of complex
        The roots.

    Raises
    ------
    AnswerError
        Anything else, with what is expected.

    Examples
    --------
    >>> as_roots([[0.72, 0], 0.5 + 0.3j, [0.5, -0.3]]).tolist()
    [(0.72+0j), (0.5+0.3j), (0.5-0.3j)]
    >>> as_roots("0.7, 0.6")
    Traceback (most recent call last):
    ...
    rgo.course.grade.AnswerError: answer must be a list of closed-loop roots: numbers (0.72), complex numbers (0.5+0.3j, or 0.6 * np.exp(0.4j)) or [re, im] pairs as the chapters' parameters cells write them ([[0.72, 0], [0.5, 0.3], [0.5, -0.3]]); got a str
    """
    import numbers
    wrong = AnswerError(f"{what} must be a list of closed-loop roots: {ROOT_FORMATS}; got a {type(answer).__name__}")
    if isinstance(answer, np.ndarray) and answer.ndim == 2 and answer.shape[1] == 2 and not np.iscomplexobj(answer):
        answer = answer.tolist()
    if not isinstance(answer, (list, tuple, np.ndarray)) or (isinstance(answer, np.ndarray) and answer.ndim == 0):
        raise wrong
    out = []
    for r in answer:
        if isinstance(r, (list, tuple, np.ndarray)) and len(r) == 2 and all(
                isinstance(x, numbers.Real) and not isinstance(x, bool) for x in r):
            out.append(complex(float(r[0]), float(r[1])))
        elif isinstance(r, numbers.Number) and not isinstance(r, bool):
            out.append(complex(r))
        else:
            raise AnswerError(f"{what} must be a list of closed-loop roots: {ROOT_FORMATS}; item {len(out)} is {r!r}")
    roots = np.asarray(out, dtype=complex)
    if not np.all(np.isfinite(roots)):
        raise AnswerError(f"{what} must hold finite roots (no NaN or inf)")
    return roots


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
        Right when every entry is within ``atol + rtol |expected|``; otherwise which entries are off, in which
        direction and whether they are close (within ten times the tolerance: a rounding, not a method, to fix),
        and the tolerance, but never the expected value.

    Examples
    --------
    >>> print(numeric(2.0001, 2.0, name="(a)", what="the gain"))
    (a): correct
      + the gain is right
    >>> print(numeric([1.0, 3.0], [1.0, 2.0], name="(b)", what="the coefficients", hint="recompute b1"))
    (b): not yet
      - the coefficients: entry [1] is too large (each number is checked to 0.1 % of its value)
      hint: recompute b1
    >>> print(numeric(2.005, 2.0, name="(c)", what="the gain"))
    (c): not yet
      - the gain: it is close, but too large (each number is checked to 0.1 % of its value): keep more digits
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
    near = np.abs(a - e) <= 10 * (atol + rtol * np.abs(e))
    words = []
    for ix in bad[:6]:
        d = (a - e)[ix] if e.ndim else a - e
        side = ("too large" if d.real > 0 else "too small") if abs(d.imag) <= abs(d.real) else "off in its imaginary part"
        close = "close, but " if (near[ix] if e.ndim else near) else ""
        words.append(f"entry {list(ix)} is {close}{side}" if e.ndim else f"it is {close}{side}")
    more = f" (and {len(bad) - 6} more)" if len(bad) > 6 else ""
    tolerance = f"each number is checked to {100 * rtol:g} % of its value" + (f" or {atol:g}" if atol > 1e-9 else "")
    all_near = all((near[ix] if e.ndim else near) for ix in bad)
    fb.wrong.append(f"{what}: " + ", ".join(words) + more + f" ({tolerance})" + (": keep more digits" if all_near else ""))
    if not np.all(np.abs(e.imag) <= 1e-12) and unordered:
        fb.hint = fb.hint or "complex values come in conjugate pairs"
    return fb


def choice(answer, options, expected, *, name, hint="", hints=None) -> Feedback:
    """Grade a multiple-choice answer; a wrong choice gets a hint (its own, if ``hints`` has one).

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
        The hint given when the choice is wrong (what to compute to decide).
    hints : dict, optional
        Key -> a hint of its own for that wrong choice (why it is tempting, what it misses), given before ``hint``.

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
    >>> print(choice("A", {"A": "it falls", "B": "it rises"}, "B", name="(c)", hint="compute it",
    ...              hints={"A": "look at the last step"}))
    (c): not yet
      - A: it falls
      hint: look at the last step; compute it
    """
    if answer is None:
        return _no_answer(name)
    keys = {str(k).upper(): k for k in options}
    if not isinstance(answer, (str, int)) or isinstance(answer, bool) or str(answer).strip().upper() not in keys:
        raise AnswerError(f"answer must be one of {', '.join(repr(k) for k in options)}, got {answer!r}")
    k = keys[str(answer).strip().upper()]
    own = (hints or {}).get(k, "") if k != expected else ""
    fb = Feedback(name, hint="; ".join(h for h in (own, hint) if h))
    (fb.right if k == expected else fb.wrong).append(f"{k}: {options[k]}")
    return fb


#: How a sequence moves with the order (the options of every "trend" part).
TRENDS = {"falls": "it falls at every step up in order",
          "rises": "it rises at every step up in order",
          "falls-then-rises": "it falls at first, then rises (one turn)",
          "rises-then-falls": "it rises at first, then falls (one turn)",
          "flat": "it does not change (every step smaller than a millionth of the values)",
          "other": "none of these: it stalls at some step, or turns more than once"}
_TREND_HINTS = {"falls": "a step goes up somewhere: compare each value with the one before it",
                "rises": "a step goes down somewhere: compare each value with the one before it",
                "falls-then-rises": "count the turns: where do the steps change sign?",
                "rises-then-falls": "count the turns: where do the steps change sign?",
                "flat": "the values do change: look at more digits",
                "other": "the steps change sign at most once and none is zero"}


def _trend(values, rtol=1e-6) -> str:
    """The key of :data:`TRENDS` that describes a sequence (steps smaller than ``rtol`` of its largest value: no
    move)."""
    v = np.asarray(values, dtype=float)
    d = np.diff(v)
    s = np.where(np.abs(d) <= rtol * np.max(np.abs(v)), 0, np.sign(d)).astype(int)
    if np.all(s == 0):
        return "flat"
    if np.any(s == 0):
        return "other"
    turns = np.flatnonzero(np.diff(s))
    if turns.size == 0:
        return "falls" if s[0] < 0 else "rises"
    if turns.size == 1:
        return "falls-then-rises" if s[0] < 0 else "rises-then-falls"
    return "other"


def trend_choice(answer, values, *, name, hint="") -> Feedback:
    """Grade a "trend" part: which of :data:`TRENDS` describes ``values``.

    Parameters
    ----------
    answer : str or None
        A key of :data:`TRENDS`.
    values : array_like
        The sequence, in order.
    name : str
        The part.
    hint : str
        What to compute to decide.

    Returns
    -------
    Feedback
        The verdict, with a hint for the wrong choice.

    Examples
    --------
    >>> trend_choice("falls", [3, 2, 2.5], name="(c)").ok
    False
    >>> trend_choice("falls-then-rises", [3, 2, 2.5], name="(c)").ok
    True
    """
    return choice(answer, TRENDS, _trend(values), name=name, hint=hint, hints=_TREND_HINTS)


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
        How it is graded: ``"numeric"``, ``"choice"``, ``"ranking"`` or ``"design"`` (a design checked against a
        specification).
    grader : callable
        ``grader(answer, **variant) -> Feedback``.
    options : dict, optional
        A multiple-choice part's options (key -> text), as its task cell lists them.
    carries : str
        The earlier part whose answer this one is graded on (its check cell passes it as ``roots=``), or "".
    """

    task: str
    points: int
    kind: str
    grader: object
    options: dict = None
    carries: str = ""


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
    draw : callable
        ``draw(rng) -> dict``: a student's variant, drawn by a numpy Generator seeded from the student's id
        (:func:`variant`); every variant it draws is one the solutions solve.
    """

    name: str
    title: str
    sections: str
    chapter: str
    minutes: int
    goals: tuple
    variant: dict
    parts: dict
    draw: object

    @property
    def points(self) -> int:
        return sum(p.points for p in self.parts.values())


def _flat(answer, what):
    """A tuple of arrays (A, B), (F, G), ... as one vector of their entries (None stays None)."""
    if answer is None:
        return None
    try:
        return np.concatenate([np.ravel(np.asarray(m, dtype=float)) for m in answer])
    except (TypeError, ValueError):
        raise AnswerError(f"{what} must be a pair of arrays of numbers") from None


def _dict_answer(answer, keys, what="answer"):
    """A dict answer's values in key order (None stays None); refuses other keys."""
    if answer is None:
        return None
    if not isinstance(answer, dict) or set(answer) != set(keys):
        raise AnswerError(f"{what} must be a dict with keys {sorted(keys)}, got {answer!r}")
    return [answer[k] for k in sorted(keys)]


def _key(v):
    """A variant value as something hashable (lists and dicts to tuples), for the caches."""
    if isinstance(v, dict):
        return tuple(sorted((k, _key(x)) for k, x in v.items()))
    if isinstance(v, (list, tuple)):
        return tuple(_key(x) for x in v)
    return v


# ---------------------------------------------------------------- drawing a student's variant
def _pick(rng, values):
    """One of ``values``, drawn by ``rng``, as a plain Python value."""
    v = values[int(rng.integers(len(values)))]
    return v.item() if isinstance(v, np.generic) else v


def _stable_roots(rng):
    """Five closed-loop roots of the thesis's kind: two real dominant ones, one negative real one and a pair."""
    r1 = _pick(rng, [0.75, 0.8, 0.85, 0.9])
    re, im = _pick(rng, [0.5, 0.6, 0.7]), _pick(rng, [0.2, 0.3, 0.4, 0.5])
    return [r1, round(r1 - _pick(rng, [0.05, 0.1]), 2), _pick(rng, [-0.6, -0.5, -0.4, -0.3]),
            complex(re, im), complex(re, -im)]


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
    from .. import driver
    A, B = driver.closed_loop_matrices(Kp, Ki, driver.MotorParameters.thesis(gearbox=True), with_filter=False)
    Ad, Bd = driver.discretise(A, B, Ts)
    As, _ = driver.series_discretise(A, B, Ts, terms=4)
    return A, B, Ad, Bd, As


def _04a(ans, Kp, Ki, Ts):
    A, B, *_ = _drive(Kp, Ki, Ts)
    return numeric(_flat(ans, "answer"), np.r_[A.ravel(), B.ravel()], name="(a)", what="A and B",
                   hint="states (I, W, Z); Vt = Kp (Vref - H3 W) + Ki Z; the gearbox's J_eq and B_eq")


def _04b(ans, Kp, Ki, Ts):
    _, _, Ad, Bd, _ = _drive(Kp, Ki, Ts)
    return numeric(_flat(ans, "answer"), np.r_[Ad.ravel(), Bd.ravel()], name="(b)", what="A_d and B_d", rtol=1e-4,
                   atol=1e-8, hint="expm of the block matrix [[A, B], [0, 0]] Ts gives A_d and B_d")


def _04c(ans, Kp, Ki, Ts):
    return numeric(ans, np.linalg.eigvals(_drive(Kp, Ki, Ts)[2]), name="(c)", what="the poles", rtol=1e-4,
                   atol=1e-8, unordered=True, hint="the poles of A_d are exp(lambda Ts), lambda those of A")


def _04d(ans, Kp, Ki, Ts):
    _, _, Ad, _, As = _drive(Kp, Ki, Ts)
    err = np.max(np.abs(As - Ad)) / np.max(np.abs(Ad))
    right = "D" if err < 1e-12 else "A" if err <= 0.01 else "B" if err <= 10 else "C"
    return choice(ans, SERIES, right, name="(d)", hints=_SERIES_HINTS,
                  hint="compare rgo.driver.series_discretise(A, B, Ts) with A_d: max |difference| / max |A_d|")


def _draw04(rng):
    return {"Kp": _pick(rng, [6.0, 8.0, 10.0, 14.0, 16.0, 20.0]),
            "Ki": _pick(rng, [10000.0, 15000.0, 25000.0, 30000.0]),
            "Ts": _pick(rng, [0.002, 0.005, 0.01, 0.02])}


# ---------------------------------------------------------------- 05: ARX identification and validation
@lru_cache(maxsize=16)
def _scan05(exp, split):
    u, y = exercise_data(exp)
    h = int(split * len(u))
    return ident.order_scan(u[:h], y[:h], u[h:], y[h:], range(1, 7), range(1, 7), range(1, 4))


@lru_cache(maxsize=16)
def _arx05(exp, split):
    u, y = exercise_data(exp)
    h = int(split * len(u))
    return ident.arx(u[:h], y[:h], *ident.select_structure(_scan05(exp, split), 0.02))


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
    return numeric(coeffs, np.r_[m.A[1:], np.trim_zeros(m.B, "f")], name="(b)", what="the coefficients",
                   atol=1e-6, hint="rgo.ident.arx on the estimation part, with the structure of part (a)")


def _05c(ans, exp, others, split):
    fits = _fits05(exp, tuple(others), split)
    return numeric(_dict_answer(ans, others), [fits[e] for e in sorted(others)], name="(c)", what="the fits",
                   rtol=0, atol=0.5, hint="simulate the model (rgo.ident.simulate) on each recording's u and "
                                          "compare with its y (rgo.ident.fit_percent)")


def _05d(ans, exp, others, split):
    fits = _fits05(exp, tuple(others), split)
    return choice(ans, {e: f"experiment {e}" for e in others}, max(fits, key=fits.get), name="(d)",
                  hint="the experiment whose fit of part (c) is the largest")


def _draw05(rng):
    exp = _pick(rng, [2, 3, 4, 5])                # not the thesis's own experiment 1
    return {"exp": exp, "others": tuple(e for e in range(1, 6) if e != exp), "split": _pick(rng, [0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7])}


# ---------------------------------------------------------------- 06a: Sylvester and Diophantine
THESIS_ROOTS = data.closed_loop_roots()


def _06a_a(ans, A, B, roots, model):
    return sylvester_matrix(ans, np.array(A), np.array(B))


def _06a_b(ans, A, B, roots, model):
    F, G = design.diophantine(A, B, design.poly_from_roots(roots))
    return numeric(ans, np.r_[F[1:], G], name="(b)", what="(f1, g0, g1)",
                   hint="solve M x = t - a: t holds T's coefficients, a A's, past the leading 1")


def _06a_c(ans, A, B, roots, model):
    Am, Bm, _ = _plant(model)
    return numeric(ans, design.sylvester(design.with_integrator(Am), Bm).shape, name="(c)",
                   what="(equations, unknowns)", rtol=0, atol=0,
                   hint="deg F = deg B - 1, deg G = deg(A (1 - z^-1)) - 1; count the powers of A F + B G")


def _06a_d(ans, A, B, roots, model):
    Am, Bm, _ = _plant(model)
    F, G = design.diophantine(design.with_integrator(Am), Bm, design.poly_from_roots(THESIS_ROOTS))
    return numeric(_flat(ans, "answer"), np.r_[F, G], name="(d)", what="F and G", rtol=1e-6,
                   hint="the design plant has the integrator: rgo.design.with_integrator(A)")


def _draw06a(rng):
    p1 = _pick(rng, [0.3, 0.4, 0.5, 0.6])
    p2 = _pick(rng, [0.7, 0.8, 0.9])
    re, im = _pick(rng, [0.3, 0.4, 0.5, 0.6]), _pick(rng, [0.2, 0.3, 0.4])
    return {"A": [1.0, round(-(p1 + p2), 4), round(p1 * p2, 4)], "B": [0.0, 1.0, _pick(rng, [0.2, 0.3, 0.4, 0.5])],
            "roots": [_pick(rng, [0.2, 0.3, 0.5, 0.6]), complex(re, im), complex(re, -im)],
            "model": _pick(rng, [1, 2, 3, 4, 5])}


# ---------------------------------------------------------------- 06b: closed-loop roots for a specification
BANDWIDTH = {"falls": "the bandwidth falls",
             "same": "it changes by less than 1 %",
             "up-10": "it rises by 1 % to 10 %",
             "up-30": "it rises by 10 % to 30 %",
             "up-more": "it rises by more than 30 %"}


def _06b_a(ans, bandwidth_Hz, settling_s, overshoot_pct, model, factor):
    if ans is None:
        return _no_answer("(a)")
    pair = (isinstance(ans, (tuple, list)) and len(ans) == 2) or (isinstance(ans, np.ndarray) and ans.shape == (2,))
    if not pair:
        raise AnswerError("answer must be a pair (bandwidth_Hz, settling_s) of numbers")
    m = _step_metrics(THESIS_ROOTS, model)
    Ts = _plant(model)[2]
    how = "the closed loop r -> y of the minimal-order design (rgo.design.closed_loop) over 400 samples"
    bw = numeric(ans[0], m["bandwidth_Hz"], name="(a)", what="the bandwidth", rtol=0.01,
                 hint=f"rgo.design.bandwidth_Hz of {how}")
    st = numeric(ans[1], m["settling_s"], name="(a)", what="the settling time", rtol=0, atol=Ts * 1.01,
                 hint=f"rgo.design.settling_time of the step response of {how}: a time, in seconds")
    return Feedback("(a)", right=bw.right + st.right, wrong=bw.wrong + st.wrong,
                    hint="; ".join(h for h, f in ((bw.hint, bw), (st.hint, st)) if not f.ok))


def _06b_b(ans, bandwidth_Hz, settling_s, overshoot_pct, model, factor):
    return pole_choice(ans, bandwidth_Hz=bandwidth_Hz, settling_s=settling_s, overshoot_pct=overshoot_pct,
                       model=model)


def _06b_c(ans, bandwidth_Hz, settling_s, overshoot_pct, model, factor, roots=None):
    if roots is None:
        return Feedback("(c)", wrong=["answer part (b) first: this part is graded on its roots"],
                        hint="fill in answer_b")
    Ai, B, _ = _design_plant(model)
    return numeric(ans, design.l2_norm(design.diophantine(Ai, B, design.poly_from_roots(roots))[1]), name="(c)",
                   what="||G||_2 for your roots of part (b)",
                   hint="solve the Diophantine equation for your T with rgo.design.diophantine")


def _06b_d(ans, bandwidth_Hz, settling_s, overshoot_pct, model, factor):
    before = _step_metrics(THESIS_ROOTS, model)["bandwidth_Hz"]
    after = _step_metrics([factor * r for r in THESIS_ROOTS[:2]] + THESIS_ROOTS[2:], model)["bandwidth_Hz"]
    ratio = after / before - 1
    right = ("falls" if ratio < -0.01 else "same" if ratio <= 0.01 else "up-10" if ratio <= 0.1
             else "up-30" if ratio <= 0.3 else "up-more")
    return choice(ans, BANDWIDTH, right, name="(d)",
                  hint="compute both bandwidths as in part (a) and their ratio; do not guess from the roots alone")


def _draw06b(rng):
    """A specification that some roots of the thesis's kind meet and the thesis's roots miss, on a drawn model."""
    model = _pick(rng, [1, 2, 3, 4, 5])
    thesis = _step_metrics(THESIS_ROOTS, model)
    for _ in range(50):
        r, th = _pick(rng, [round(0.55 + 0.01 * i, 2) for i in range(21)]), _pick(rng, [0.3, 0.4, 0.5])
        m = _step_metrics([r, r - 0.05, -0.5, 0.6 * np.exp(1j * th), 0.6 * np.exp(-1j * th)], model)
        band = (math.floor(m["bandwidth_Hz"] / 1.1 * 20) / 20, math.ceil(m["bandwidth_Hz"] * 1.1 * 20) / 20)
        spec = {"bandwidth_Hz": band, "settling_s": math.ceil(m["settling_s"] * 1.2 * 10) / 10,
                "overshoot_pct": float(max(1, math.ceil(m["overshoot_pct"] + 1)))}
        if not band[0] <= thesis["bandwidth_Hz"] <= band[1] or thesis["settling_s"] > spec["settling_s"]:
            return {**spec, "model": model, "factor": _pick(rng, [0.8, 0.85, 0.9, 0.95])}
    raise RuntimeError(f"no specification found for model {model}")   # pragma: no cover -- every model has one


# ---------------------------------------------------------------- 06c: Youla's parameterisation
@lru_cache(maxsize=8)
def _orders06c(roots, model, max_np):
    """One row per n_p = 0..max_np: ||G||_2, the peak |e -> u| over 2-12.5 Hz, and the (smallest) gain margin (dB),
    phase margin (deg) and modulus margin."""
    Ai, B, T, C = _family(list(roots), model, max_np)
    Ts = _plant(model)[2]
    f = np.linspace(2.0, 12.49, 400) * data.TS / Ts
    rows = []
    for k in range(max_np + 1):
        F, G, _ = C[f"np{k}"]
        m = robust.margins(robust.loop(Ai, B, F, G, Ts))
        rows.append((design.l2_norm(G), float(np.max(robust.noise_responses(Ai, B, F, G, f, Ts)["e->u"])),
                     m["gain_margin_dB"], m["phase_margin_deg"], m["modulus_margin"]))
    return np.array(rows)


def _06c_a(ans, small_roots, roots, model, max_np):
    A, B = np.array([1, -1.065, 0.0833]), np.array([0, 1, -0.1])
    F0, G0 = design.diophantine(A, B, design.poly_from_roots(small_roots))
    return numeric(ans, design.youla(A, B, F0, G0, 1)[2], name="(a)", what="(p0, p1)", rtol=1e-4,
                   hint="G = G0 - Â P: set the derivatives of the sum of G's squared coefficients to zero")


def _06c_b(ans, small_roots, roots, model, max_np):
    return youla_norms(ans, max_np, roots, model)


MARGINS = ("gain", "phase", "modulus")


def _06c_d(ans, small_roots, roots, model, max_np):
    if ans is None:
        return _no_answer("(d)")
    if not isinstance(ans, dict) or set(ans) != set(MARGINS):
        raise AnswerError(f"answer must be a dict with keys {list(MARGINS)}, each one of {list(TRENDS)}")
    rows = _orders06c(_key(roots), _key(model), max_np)
    fb = Feedback("(d)", hint="robust.margins(robust.loop(Ai, B, F, G)): 'gain_margin_dB', 'phase_margin_deg' and "
                              "'modulus_margin', order by order")
    for k, column in zip(MARGINS, (2, 3, 4)):
        one = trend_choice(ans[k], rows[:, column], name="(d)")
        (fb.right if one.ok else fb.wrong).append(f"the {k} margin: " + (one.right or one.wrong)[0])
    return fb


def _06c_trend(column, label, hint=""):
    def grader(ans, small_roots, roots, model, max_np):
        return trend_choice(ans, _orders06c(_key(roots), _key(model), max_np)[:, column], name=f"({label})",
                            hint=hint)
    return grader


def _draw06c(rng):
    r, mod, ang = _pick(rng, [0.5, 0.6, 0.7, 0.8]), _pick(rng, [0.4, 0.5, 0.6]), _pick(rng, [0.4, 0.5, 0.6, 0.7])
    pair = complex(round(mod * math.cos(ang), 3), round(mod * math.sin(ang), 3))
    return {"small_roots": [r, pair, pair.conjugate()], "roots": _stable_roots(rng),
            "model": _pick(rng, [1, 2, 3, 4, 5]), "max_np": _pick(rng, [3, 4, 5])}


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
    Ai, B, T, C = _family(list(roots), design_model, int(order[2:]) if order != "min" else 0)
    F, G, _ = C[order]
    out = {}
    for e in others:
        A_t, B_t = data.orthosis_model(e)
        w, lhs, rhs = design.mismatch_condition(Ai, B, design.with_integrator(A_t), B_t, G, T)
        out[e] = (bool(np.all(lhs < rhs)), robust.max_root_magnitude(A_t, B_t, F, G))
    return out


def _07a(column, raised, label, what, hint, rtol=0.0):
    """A grader of one column (eq 6.23 holds, stable, root magnitude) for the minimal or the raised order."""
    def grader(ans, design_model, order, roots, others):
        res = _mismatch07a(_key(design_model), order if raised else "min", _key(roots), tuple(others))
        truth = [(res[e][0], res[e][1] < 1, res[e][1])[column] for e in sorted(others)]
        return numeric(_dict_answer(ans, others), truth, name=f"({label})", what=what, rtol=rtol,
                       atol=0 if column < 2 else 1e-9, hint=hint)
    return grader


def _07a_d(ans, design_model, order, roots, others):
    lo = _mismatch07a(_key(design_model), "min", _key(roots), tuple(others))
    hi = _mismatch07a(_key(design_model), order, _key(roots), tuple(others))
    if any(r >= 1 for _, r in hi.values()):
        right = "C"
    elif all((hi[e][1] < 1) == (lo[e][1] < 1) for e in others):
        right = "D"
    else:
        right = "A" if all(c for c, _ in hi.values()) else "B"
    return choice(ans, MISMATCH, right, name="(d)", hints=_MISMATCH_HINTS,
                  hint="decide from your answers to (a)-(c) and eq 6.23 for the raised order")


def _draw07a(rng):
    model = _pick(rng, [1, 2, 3, 4, 5])
    return {"design_model": model, "order": _pick(rng, ["np2", "np3", "np4", "np5"]), "roots": _stable_roots(rng),
            "others": tuple(e for e in range(1, 6) if e != model)}


# ---------------------------------------------------------------- 07b: the real-time loop
FRICTION = {"worse-more": "the friction leg tracks worse than the linear loop, by more than 10 % (RMS error)",
            "worse": "the friction leg tracks worse, by 1 % to 10 %",
            "same": "they track alike (within 1 %)",
            "better": "the friction leg tracks better, by 1 % to 10 %",
            "better-more": "the friction leg tracks better, by more than 10 %"}


@lru_cache(maxsize=16)
def _run07b(order, replay):
    return _replay_run(order, dict(replay))


def _07b_measure(attr, label, what, hint):
    def grader(ans, replay, orders):
        truth = [getattr(_run07b(k, _key(replay)), attr) for k in sorted(orders)]
        return numeric(_dict_answer(ans, orders), truth, name=f"({label})", what=what, rtol=0.01, hint=hint)
    return grader


def _07b_b(ans, replay, orders):
    if ans is None:
        return _no_answer("(b)")
    if (not isinstance(ans, (list, tuple)) or not all(isinstance(k, str) for k in ans)
            or sorted(k.strip() for k in ans) != sorted(orders)):
        raise AnswerError(f"answer must be a list of the controllers {list(orders)}, each once, smoothest first")
    tv = {k: _run07b(k, _key(replay)).effort_total_variation for k in orders}
    right = sorted(orders, key=tv.get)
    fb = Feedback("(b)", hint="the total variations of part (a): the smallest is the smoothest")
    for i, (k, r) in enumerate(zip((k.strip() for k in ans), right)):
        (fb.right if k == r else fb.wrong).append(f"place {i + 1} ({k}) is {'right' if k == r else 'wrong'}")
    return fb


def _07b_d(ans, replay, orders):
    order = orders[-1]
    run = _run07b(order, _key(replay))
    Ai, B, T, C = robust.thesis_design()
    A1, B1 = data.orthosis_model(1)
    linear = float(np.sqrt(np.mean((sim.linear_response(A1, B1, *C[order][:2], run.ref) - run.ref) ** 2)))
    change = run.tracking_rms / linear - 1
    right = ("worse-more" if change > 0.1 else "worse" if change > 0.01 else "same" if change >= -0.01
             else "better" if change >= -0.1 else "better-more")
    return choice(ans, FRICTION, right, name="(d)",
                  hint="rgo.sim.linear_response gives the linear loop's y: compare the two RMS errors' ratio")


def _draw07b(rng):
    return {"replay": {"kind": _pick(rng, ["square", "sine"]), "f_Hz": _pick(rng, [0.1, 0.15, 0.2, 0.25]),
                       "amplitude": _pick(rng, [2.0, 3.0, 4.0]), "seconds": 40.0},
            "orders": ("min", f"np{_pick(rng, [1, 2, 3])}", f"np{_pick(rng, [4, 5, 6, 7])}")}


ASSIGNMENTS = {a.name: a for a in [
    Assignment(
        "04_drive_discretisation", "The drive model, discretised", "§4.8–4.9 (eq 4.33–4.36)", "04b_pi_gains", 40,
        ("write the closed-loop state-space model of the PI-driven motor with gearbox for given gains",
         "discretise it exactly (zero-order hold, matrix exponential) and relate discrete to continuous poles",
         "see why the truncated series of eq 4.36 fails for a stiff model"),
        {"Kp": 10.0, "Ki": 15000.0, "Ts": 0.005},
        {"a": Part("A and B of eq 4.33 for the variant's gains", 2, "numeric", _04a),
         "b": Part("A_d and B_d by the exact zero-order hold at Ts", 2, "numeric", _04b),
         "c": Part("the poles of the discrete model", 2, "numeric", _04c),
         "d": Part("what the four-term series of eq 4.36 gives at Ts (multiple choice)", 1, "choice", _04d,
                   SERIES)}, _draw04),
    Assignment(
        "05_arx_structure", "ARX identification and validation", "§5.1.3, §5.5–5.8", "05b_orthosis_identification",
        45,
        ("choose an ARX structure by its loss on data not used for the estimate",
         "estimate the model by least squares", "validate it on another experiment's recording"),
        {"exp": 2, "others": (1, 3, 4, 5), "split": 0.5},
        {"a": Part("the structure (na, nb, nk) by validation on the part not used for the estimate", 2, "numeric", _05a),
         "b": Part("the coefficients a1..a_na and the b's of that model", 2, "numeric", _05b),
         "c": Part("the fit (%) of its simulation on the other experiments", 2, "numeric", _05c),
         "d": Part("which other experiment the model explains best (multiple choice)", 1, "choice", _05d)},
        _draw05),
    Assignment(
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
        _draw06a),
    Assignment(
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
        _draw06b),
    Assignment(
        "06c_youla_order", "Raising the order with Youla's parameterisation", "§6.3–6.5, §7.1–7.2",
        "06_pole_placement", 60,
        ("derive the L2-optimal P for n_p = 1 by the §6.5 algebra",
         "raise the order of a controller with rgo.design.youla",
         "judge what the order does to ||G||_2, the margins and the noise gain"),
        {"small_roots": [0.7, 0.5 + 0.3j, 0.5 - 0.3j], "roots": [0.8, 0.75, -0.5, 0.6 + 0.4j, 0.6 - 0.4j],
         "model": 1, "max_np": 4},
        {"a": Part("P = (p0, p1) for n_p = 1 on the §6.5 plant, by the normal equations", 2, "numeric", _06c_a),
         "b": Part("||G||_2 for n_p = 0..max_np on the orthosis design", 2, "numeric", _06c_b),
         "c": Part("the trend of ||G||_2 with n_p (multiple choice)", 1, "choice", _06c_trend(0, "c"), TRENDS),
         "d": Part("the trends of the gain, phase and modulus margins (multiple choice, one per margin)", 2,
                   "choice", _06c_d, TRENDS),
         "e": Part("the trend of the peak noise gain |e -> u| over 2–12.5 Hz (multiple choice)", 1, "choice",
                   _06c_trend(1, "e", "the largest of robust.noise_responses(...)['e->u'] on the band, order by "
                                      "order"), TRENDS)},
        _draw06c),
    Assignment(
        "07a_model_mismatch", "A controller against other plants", "§6.4 (eq 6.23), §7.3", "07a_robustness", 40,
        ("apply the sufficient condition of eq 6.23 to a model mismatch",
         "decide stability exactly from the closed-loop roots",
         "see what raising the order does to robustness"),
        {"design_model": 4, "order": "np3", "roots": THESIS_ROOTS, "others": (1, 2, 3, 5)},
        {"a": Part("eq 6.23's verdict for the minimal-order controller, model by model", 2, "numeric", _07a(
             0, False, "a", "the verdicts",
             "rgo.design.mismatch_condition; holds = lhs < rhs at every frequency")),
         "b": Part("whether each closed loop is in fact stable (minimal order)", 2, "numeric", _07a(
             1, False, "b", "the verdicts",
             "eq 6.23 is only sufficient; the roots of A (1 - z^-1) F + B G with the true A and B decide")),
         "c": Part("the largest closed-loop root magnitude with the raised order, model by model", 2, "numeric",
                   _07a(2, True, "c", "the root magnitudes",
                        "rgo.robust.max_root_magnitude(A, B, F, G)", rtol=1e-3)),
         "d": Part("what raising the order did (multiple choice)", 1, "choice", _07a_d, MISMATCH)},
        _draw07a),
    Assignment(
        "07b_realtime_replay", "A tracking run through the real-time loop", "§7.4–7.6, Appendix A",
        "07b_closed_loop_replay", 40,
        ("run a controller in the sampled, quantised loop of Appendix A around a leg with friction",
         "measure tracking and control effort", "compare with the linear loop of Chapter 6"),
        {"replay": {"kind": "square", "f_Hz": 0.2, "amplitude": 3.0, "seconds": 40.0},
         "orders": ("min", "np3", "np6")},
        {"a": Part("the total variation of u for each controller", 2, "numeric", _07b_measure(
             "effort_total_variation", "a", "the total variations",
             "sum |u(k) - u(k-1)| over the run (rgo.sim.Replay.effort_total_variation)")),
         "b": Part("the controllers ranked by the smoothness of their effort", 1, "ranking", _07b_b),
         "c": Part("the RMS tracking error for each controller", 2, "numeric", _07b_measure(
             "tracking_rms", "c", "the RMS errors", "sqrt(mean((y - ref)^2)) over the run (rgo.sim.Replay.tracking_rms)")),
         "d": Part("friction leg against the linear loop (multiple choice)", 1, "choice", _07b_d, FRICTION)},
        _draw07b),
]}


def _check_plants(variant):
    """A plant of the teacher's own in a variant must be a plant, and take the five closed-loop roots of §6.8."""
    for key in ("model", "design_model"):
        if key in variant and not isinstance(variant[key], int):
            A, B, _ = _plant(variant[key], f"variant setting {key}")
            room = design.degree(A) + 1 + design.degree(B) - 1
            if room < 5:
                raise ValueError(f"variant setting {key}: the assignment places five closed-loop roots, so the plant "
                                 f"with its integrator needs deg A + 1 + deg B - 1 >= 5; this one allows {room} "
                                 f"(deg A = {design.degree(A)}, deg B = {design.degree(B)})")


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
        No such assignment or part (the message lists the known ones): the notebook's mistake, not the student's.
    ValueError
        A variant's plant of the teacher's own is not a plant, or too small for the assignment (the message names
        the setting).
        An answer of a shape that cannot be graded is never raised: the feedback says what the part expects.

    Examples
    --------
    >>> print(check("06a_sylvester_by_hand", "c", (9, 9), model=2))
    06a_sylvester_by_hand (c): correct
      + (equations, unknowns): all 2 entries are right
    >>> check("06a_sylvester_by_hand", "c", None).ok
    False
    >>> print(check("06b_closed_loop_poles", "b", "rise"))     # doctest: +ELLIPSIS
    06b_closed_loop_poles (b): not yet
      - this answer cannot be graded: answer must be a list of closed-loop roots: ...
      hint: the part asks for ...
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
    _check_plants({**a.variant, **variant})
    task = a.parts[part].task
    try:
        if variant.get("roots") is not None:      # an earlier part's answer, carried forward: any root format
            try:
                variant = {**variant, "roots": as_roots(variant["roots"], "the earlier part's answer").tolist()}
            except AnswerError as exc:
                fb = Feedback(f"({part})", wrong=[f"this part uses an earlier part's roots, which cannot be read: {exc}"],
                              hint="answer the earlier part with a list of roots first")
                fb.exercise = f"{assignment} ({part})"
                return fb
        fb = a.parts[part].grader(answer, **{**a.variant, **variant})
    except AnswerError as exc:                     # an answer of the wrong shape: said, never raised (Run All goes on)
        fb = Feedback(f"({part})", wrong=[f"this answer cannot be graded: {exc}"], hint=f"the part asks for {task}")
    fb.exercise = f"{assignment} ({part})"
    return fb


def total(assignment, namespace) -> str:
    """The line an assignment ends with: the points its self-checks give, part by part (nbgrader's hidden tests
    assert the same checks, so its grade is this total).

    Parameters
    ----------
    assignment : str
        A key of :data:`ASSIGNMENTS`.
    namespace : dict
        The notebook's ``globals()``: its ``variant`` and the ``answer_<part>`` values.

    Returns
    -------
    str
        ``"<assignment>: <n> of <N> points from the self-checks (a 1/1, b 0/3, ...)"``.

    Examples
    --------
    >>> total("06b_closed_loop_poles", {"variant": ASSIGNMENTS["06b_closed_loop_poles"].variant})
    '06b_closed_loop_poles: 0 of 7 points from the self-checks (a 0/1, b 0/3, c 0/2, d 0/1); unanswered: a, b, c, d'
    """
    a = ASSIGNMENTS[assignment]
    variant = namespace.get("variant", a.variant)
    got, parts, empty = 0, [], []
    for k, p in a.parts.items():
        answer = namespace.get(f"answer_{k}")
        extra = {"roots": namespace.get(f"answer_{p.carries}")} if p.carries else {}
        ok = answer is not None and check(assignment, k, answer, **extra, **variant).ok
        got += p.points if ok else 0
        parts.append(f"{k} {p.points if ok else 0}/{p.points}")
        if answer is None:
            empty.append(k)
    line = f"{assignment}: {got} of {a.points} points from the self-checks ({', '.join(parts)})"
    return line + (f"; unanswered: {', '.join(empty)}" if empty else "")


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
