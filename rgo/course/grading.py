"""The grading machinery the assignments share: feedback, answers read in any sensible form, graders by comparison
and by choice, the description of an assignment and its parts, and what a variant is drawn from.

Each assignment of ``notebooks/exercises/`` has a module of its own in :mod:`rgo.course.assignments`, holding its
graders beside its registry entry (``ASSIGNMENT``); :mod:`rgo.course.grade` lists them and is what the notebooks
call.  A grader never raises on a wrong answer; it raises :class:`AnswerError` only when the answer has the wrong
shape to be graded at all (and says what shape it wants).
"""

from __future__ import annotations

import hashlib
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import data, design, robust, rst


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


def seed(assignment, student):
    """The seed of a student's variant of an assignment: the same on every machine and in every run.

    Parameters
    ----------
    assignment : str
        The assignment's name.
    student : str
        The student's id.

    Returns
    -------
    int
        A 64-bit seed, from the SHA-256 of ``"<assignment>/<student>"``.

    Examples
    --------
    >>> seed("06b_closed_loop_poles", "s1") == seed("06b_closed_loop_poles", "s1") != seed("06b_closed_loop_poles", "s2")
    True
    """
    return int.from_bytes(hashlib.sha256(f"{assignment}/{student}".encode()).digest()[:8], "little")


def no_answer(name=""):
    """The feedback on a part not answered yet.

    Parameters
    ----------
    name : str, optional
        The part, as the feedback names it (``"(a)"``; :func:`rgo.course.grade.check` names it by assignment and
        part).

    Returns
    -------
    Feedback
        Not ok, with the hint to fill in the answer cell.

    Examples
    --------
    >>> no_answer("(a)").ok
    False
    """
    return Feedback(name, wrong=["no answer yet: fill in the answer cell"], hint="replace the None in the answer cell")


# ---------------------------------------------------------------- the plants the assignments design on
def plant(model, what="model"):
    """The plant of an assignment's variant: a Table 5.3 model or a plant of one's own.

    Parameters
    ----------
    model : int, dict or tuple
        A Table 5.3 model (1-5), or ``{"A": [...], "B": [...], "Ts": ...}`` (:func:`rgo.course.explore.plant_of`),
        or that dict made hashable by :func:`hashable`.
    what : str
        The setting's name, for the message of a plant that is not one.

    Returns
    -------
    tuple
        ``(A, B, Ts)``.

    Raises
    ------
    ValueError
        The plant is not one (the message starts with ``what``).

    Examples
    --------
    >>> A, B, Ts = plant({"A": [1, -0.5], "B": [0, 1], "Ts": 0.1})
    >>> A.tolist(), B.tolist(), Ts
    ([1.0, -0.5], [0.0, 1.0], 0.1)
    """
    from .explore import plant_of
    if isinstance(model, tuple) and model and all(isinstance(kv, tuple) and len(kv) == 2 for kv in model):
        model = dict(model)                       # a variant value made hashable by hashable
    try:
        A, B, Ts, _ = plant_of(model)
    except ValueError as exc:
        raise ValueError(f"{what}: {str(exc).removeprefix('model: ')}") from None
    return A, B, Ts


def design_plant(model=1):
    """The plant with the designs' integrator: ``(A (1 - z^-1), B, Ts)``.

    Parameters
    ----------
    model : int, dict or tuple
        As for :func:`plant`.

    Returns
    -------
    tuple
        ``(Ai, B, Ts)``.

    Examples
    --------
    >>> design_plant({"A": [1, -0.5], "B": [0, 1], "Ts": 0.1})[0].tolist()
    [1.0, -1.5, 0.5]
    """
    A, B, Ts = plant(model)
    return design.with_integrator(A), B, Ts


def placeable(roots, model=1) -> list:
    """The closed-loop roots a plant takes for a design with an integrator: all of them where its order allows,
    else the dominant ones (the fastest go to the origin, a complex pair together: :func:`rgo.rst.fit_roots`), so
    that an assignment asks a first-order plant for fewer roots than the thesis's five.

    Parameters
    ----------
    roots : sequence of complex
        The roots asked for.
    model : int, dict or tuple
        The plant, as for :func:`plant`.

    Returns
    -------
    list of complex
        The roots placed, in the order given.

    Examples
    --------
    >>> placeable(THESIS_ROOTS, {"A": [1, -0.5], "B": [0, 1], "Ts": 0.1})     # a first-order plant: two roots
    [(0.86+0j), (0.77+0j)]
    >>> len(placeable(THESIS_ROOTS, 1))
    5
    """
    A, B, Ts = plant(model)
    return rst.fit_roots(roots, rst.most_roots((A, B), Ts, integral=True))[0]


def family(roots=None, model=1, max_np=7):
    """The controllers of a design, from the minimal order up to ``max_np`` (:func:`rgo.design.controller_family`).

    Parameters
    ----------
    roots : list of complex, optional
        The closed-loop roots (default: the §6.8 design, :func:`rgo.robust.thesis_design`); those the plant can
        take (:func:`placeable`).
    model : int, dict or tuple
        The plant, as for :func:`plant` (with ``roots`` only).
    max_np : int
        The highest Youla order (with ``roots`` only).

    Returns
    -------
    tuple
        ``(Ai, B, T, controllers)``: the plant with its integrator, T, and ``{"min": (F, G, P), "np0": ...}``.

    Examples
    --------
    >>> Ai, B, T, C = family([0.5, 0.4], {"A": [1, -0.5], "B": [0, 1], "Ts": 0.1}, max_np=1)
    >>> sorted(C)
    ['min', 'np0', 'np1']
    """
    if roots is None:
        return robust.thesis_design()
    A, B, _ = plant(model)
    Ai, T = design.with_integrator(A), design.poly_from_roots(placeable(roots, model))
    return Ai, B, T, design.controller_family(Ai, B, T, max_np=max_np)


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
    rgo.course.grading.AnswerError: answer must be a list of closed-loop roots: numbers (0.72), complex numbers (0.5+0.3j, or 0.6 * np.exp(0.4j)) or [re, im] pairs as the chapters' parameters cells write them ([[0.72, 0], [0.5, 0.3], [0.5, -0.3]]); got a str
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


def numeric(answer, expected, *, name="", what="the value", rtol=1e-3, atol=1e-9, unordered=False, hint="",
            unit="") -> Feedback:
    """Grade a number or an array of numbers against the value the toolkit computes.

    Parameters
    ----------
    answer : number or array_like or None
        The student's value (``None``: not answered yet).
    expected : number or array_like
        The right value.
    name : str, optional
        The part, as the feedback names it (:func:`rgo.course.grade.check` names it by assignment and part).
    what : str
        What the value is, as the feedback names it.
    rtol, atol : float
        Relative and absolute tolerance, entry by entry.
    unordered : bool
        Compare as a set of numbers (roots, poles): both sorted first.
    hint : str
        A hint given when the value is wrong.
    unit : str
        The unit of ``atol`` as the feedback names it (``"s"``); the tolerance reads "to 0.1 % of its value",
        "to within 0.04 s" (``rtol=0``) or "exactly" (``rtol=0`` and ``atol`` at most 1e-9).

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
    >>> print(numeric(1.2, 0.4, name="(d)", what="the settling time", rtol=0, atol=0.04, unit="s"))
    (d): not yet
      - the settling time: it is too large (each number is checked to within 0.04 s)
    """
    if answer is None:
        return no_answer(name)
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
    u = f" {unit}" if unit else ""
    tolerance = ("each number is checked exactly" if rtol == 0 and atol <= 1e-9 else
                 f"each number is checked to within {atol:g}{u}" if rtol == 0 else
                 f"each number is checked to {100 * rtol:g} % of its value" + (f" or {atol:g}{u}" if atol > 1e-9 else ""))
    all_near = all((near[ix] if e.ndim else near) for ix in bad)
    fb.wrong.append(f"{what}: " + ", ".join(words) + more + f" ({tolerance})" + (": keep more digits" if all_near else ""))
    if not np.all(np.abs(e.imag) <= 1e-12) and unordered:
        fb.hint = fb.hint or "complex values come in conjugate pairs"
    return fb


def choice(answer, options, expected, *, name="", hint="", hints=None) -> Feedback:
    """Grade a multiple-choice answer; a wrong choice gets a hint (its own, if ``hints`` has one).

    Parameters
    ----------
    answer : str or None
        The key of the option chosen (case-insensitive; ``None``: not answered yet).
    options : dict
        Key -> the option's text.
    expected : str
        The right key.
    name : str, optional
        The part, as the feedback names it (:func:`rgo.course.grade.check` names it by assignment and part).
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
        return no_answer(name)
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
    if np.iscomplexobj(values) and np.any(np.imag(values) != 0):
        raise ValueError("values: complex numbers have no order, so no trend; pass real values (their magnitudes, "
                         "np.abs, for roots)")
    v = np.asarray(np.real(values), dtype=float)
    d = np.diff(v)
    s = np.where(np.abs(d) <= rtol * np.max(np.abs(v)), 0, np.sign(d))    # each step's sign, 0 for no move
    if np.all(s == 0):
        return "flat"
    if np.any(s == 0):
        return "other"
    turns = np.count_nonzero(np.diff(s))
    first = {-1: "falls", 1: "rises"}[s[0]]
    return first if turns == 0 else {"falls": "falls-then-rises", "rises": "rises-then-falls"}[first] \
        if turns == 1 else "other"


def trend_choice(answer, values, *, name="", hint="") -> Feedback:
    """Grade a "trend" part: which of :data:`TRENDS` describes ``values``.

    Parameters
    ----------
    answer : str or None
        A key of :data:`TRENDS`.
    values : array_like
        The sequence, in order.
    name : str, optional
        The part (:func:`rgo.course.grade.check` names it by assignment and part).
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


def flat(answer, what):
    """An answer of several arrays, ``(A, B)`` or ``(F, G)``, as one vector of their entries.

    Parameters
    ----------
    answer : tuple of array_like or None
        The arrays (None: not answered).
    what : str
        The answer's name, for the message.

    Returns
    -------
    numpy.ndarray or None
        The entries, array after array; None for None.

    Raises
    ------
    AnswerError
        The answer is not arrays of numbers.

    Examples
    --------
    >>> flat(([1, 2], [[3]]), "answer").tolist()
    [1.0, 2.0, 3.0]
    """
    if answer is None:
        return None
    try:
        return np.concatenate([np.ravel(np.asarray(m, dtype=float)) for m in answer])
    except (TypeError, ValueError):
        raise AnswerError(f"{what} must be a pair of arrays of numbers") from None


def dict_answer(answer, keys, what="answer"):
    """A dict answer's values in the order of its sorted keys.

    Parameters
    ----------
    answer : dict or None
        The answer (None: not answered).
    keys : iterable
        The keys it must have, exactly.
    what : str
        The answer's name, for the message.

    Returns
    -------
    list or None
        The values; None for None.

    Raises
    ------
    AnswerError
        The answer is not a dict with exactly those keys.

    Examples
    --------
    >>> dict_answer({3: "c", 1: "a"}, (1, 3))
    ['a', 'c']
    """
    if answer is None:
        return None
    if not isinstance(answer, dict) or set(answer) != set(keys):
        raise AnswerError(f"{what} must be a dict with keys {sorted(keys)}, got {answer!r}")
    return [answer[k] for k in sorted(keys)]


def hashable(v):
    """A variant value as something hashable, for the graders' caches: lists and dicts become tuples.

    Parameters
    ----------
    v : object
        The value.

    Returns
    -------
    object
        The value, with every list a tuple and every dict a sorted tuple of ``(key, value)`` pairs.

    Examples
    --------
    >>> hashable({"b": [1, 2], "a": 0})
    (('a', 0), ('b', (1, 2)))
    """
    if isinstance(v, dict):
        return tuple(sorted((k, hashable(x)) for k, x in v.items()))
    if isinstance(v, (list, tuple)):
        return tuple(hashable(x) for x in v)
    return v


# ---------------------------------------------------------------- drawing a student's variant
def pick(rng, values):
    """One of ``values``, drawn by ``rng``, as a plain Python value.

    Parameters
    ----------
    rng : numpy.random.Generator
        The student's generator.
    values : sequence
        The choices.

    Returns
    -------
    object
        One of them (a numpy scalar as a Python one).

    Examples
    --------
    >>> pick(np.random.default_rng(0), [0.1, 0.2, 0.3]) in (0.1, 0.2, 0.3)
    True
    """
    _generator(rng)
    v = values[int(rng.integers(len(values)))]
    return v.item() if isinstance(v, np.generic) else v


def _generator(rng):
    """rng, refused by name unless it is numpy's random Generator."""
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator (numpy.random.default_rng(seed)), got "
                        f"{type(rng).__name__}")
    return rng


def stable_roots(rng):
    """Five closed-loop roots of the thesis's kind: two real dominant ones, one negative real one and a pair.

    Parameters
    ----------
    rng : numpy.random.Generator
        The student's generator.

    Returns
    -------
    list
        Three real roots and a complex pair, all inside the unit circle.

    Examples
    --------
    >>> r = stable_roots(np.random.default_rng(1))
    >>> len(r), max(abs(complex(z)) for z in r) < 1
    (5, True)
    """
    _generator(rng)
    r1 = pick(rng, [0.75, 0.8, 0.85, 0.9])
    re, im = pick(rng, [0.5, 0.6, 0.7]), pick(rng, [0.2, 0.3, 0.4, 0.5])
    return [r1, round(r1 - pick(rng, [0.05, 0.1]), 2), pick(rng, [-0.6, -0.5, -0.4, -0.3]),
            complex(re, im), complex(re, -im)]


THESIS_ROOTS = data.closed_loop_roots()
