"""The course: what a teacher hands out and grades.

- :mod:`rgo.course.grade`: the assignments' variants, checks and graders (what the notebooks call)
- :mod:`rgo.course.grading`: the machinery the graders share (feedback, answers, parts, assignments)
- :mod:`rgo.course.assignments`: one module per assignment, its graders beside its registry entry
- :mod:`rgo.course.explore`: the pole-placement explorer
- :mod:`rgo.course.release`: the students' versions of the assignments, and an nbgrader course of them

The thesis's methods (:mod:`rgo.design`, ...) never import from here.
"""

import importlib


def __getattr__(name):
    # the room's modules load on first use: ``rgo.workbook.ledger`` after ``import rgo`` works as ``rgo.design`` does
    try:
        return importlib.import_module(f".{name}", __name__)
    except ModuleNotFoundError as exc:
        if exc.name != f"{__name__}.{name}":
            raise
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
