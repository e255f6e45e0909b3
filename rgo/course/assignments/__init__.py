"""The assignments, one module each: its graders beside its registry entry, ``ASSIGNMENT``.

A module is named after its notebook's stem without the number (``notebooks/exercises/06b_closed_loop_poles.ipynb``
is :mod:`rgo.course.assignments.closed_loop_poles`); :data:`rgo.course.grade.ASSIGNMENTS` lists them in the
course's order. An assignment of a teacher's own is a module like these: graders built from
:mod:`rgo.course.grading`, and an :class:`rgo.course.grading.Assignment` that names them.
"""
