"""The course kit's assignments (``notebooks/exercises/``): what their notebooks call to grade and to draw variants.

:data:`ASSIGNMENTS` lists every assignment with its thesis sections, goals, time, variant and graded parts; each
comes from its own module of :mod:`rgo.course.assignments`, where its graders stand beside its entry.
:func:`check` grades one part, and is what each part's check cell (and nbgrader's autograder, through the same
cell) calls.  Each grader takes a student's answer, recomputes what it should be with the workbook's own toolkit
for the assignment's variant, and returns :class:`Feedback`: what is right, what is wrong, and a hint, without
printing the expected answer.  Besides the generic :func:`numeric` and :func:`choice` (from
:mod:`rgo.course.grading`), the graders of parts that need more than a comparison (an ARX structure, a Sylvester
matrix, a design against a specification, Youla norms) are here for teachers' own notebooks.
"""

from __future__ import annotations

import numpy as np

from .assignments import arx_structure as _arx
from .assignments import closed_loop_poles as _poles
from .assignments import drive_discretisation as _drive
from .assignments import model_mismatch as _mismatch
from .assignments import realtime_replay as _replay
from .assignments import sylvester_by_hand as _sylvester
from .assignments import youla_order as _youla
from .assignments.arx_structure import arx_structure, exercise_data
from .assignments.closed_loop_poles import pole_choice
from .assignments.sylvester_by_hand import sylvester_matrix
from .assignments.youla_order import youla_norms

# handed on from the machinery, for the check cells and teachers' notebooks that call them as grade.<name>
from .grading import (  # noqa: F401
    ROOT_FORMATS,
    STUDENT_ENV,
    THESIS_ROOTS,
    TRENDS,
    AnswerError,
    Assignment,
    Feedback,
    Part,
    Variant,
    as_roots,
    choice,
    numeric,
    placeable,
    student_id,
    trend_choice,
)
from .grading import plant as _plant
from .grading import seed as _seed

#: what this module documents: the registry and what the notebooks call, and the graders a teacher's own notebook may
#: call; the machinery it also hands on (Feedback, numeric, choice, as_roots, ...) is documented in rgo.course.grading
__all__ = ["ASSIGNMENTS", "check", "total", "variant", "guide", "placeable", "exercise_data", "arx_structure",
           "sylvester_matrix", "pole_choice", "youla_norms"]

#: Every assignment, by name (its notebook's stem), in the course's order: each one's ``ASSIGNMENT``.
ASSIGNMENTS = {m.ASSIGNMENT.name: m.ASSIGNMENT for m in (_drive, _arx, _sylvester, _poles, _youla, _mismatch,
                                                        _replay)}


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



def _check_plants(variant):
    """A plant of the teacher's own in a variant must be a plant (any order: the roots it takes follow from it,
    :func:`placeable`)."""
    for key in ("model", "design_model"):
        if key in variant and not isinstance(variant[key], int):
            _plant(variant[key], f"variant setting {key}")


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
        Nothing else is raised: an answer of a shape that cannot be graded, and a variant whose plant is not one or
        cannot be designed for (a teacher's setting), are said in the feedback, so that Run All goes on.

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
    task = a.parts[part].task
    try:
        _check_plants({**a.variant, **variant})
    except ValueError as exc:                     # the teacher's setting, not the student's answer: said, not raised
        fb = Feedback(f"({part})", wrong=[f"this variant cannot be graded: {exc}"],
                      hint="the variant's plant comes from the setup cell: ask your teacher")
        fb.exercise = f"{assignment} ({part})"
        return fb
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
    except ValueError as exc:                      # the variant's plant refused by the design (a common root, say)
        fb = Feedback(f"({part})", wrong=[f"this part cannot be graded on this variant: {exc}"],
                      hint="the variant comes from the setup cell: ask your teacher")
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
