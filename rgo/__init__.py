"""rgo: the helper package of the powered-RGO thesis workbook.

The thesis's methods, what a chapter, a teacher or a student calls:

- :mod:`rgo.data`: the thesis's numbers (transcribed tables and values, with their sources) and the synthetic
  recordings, found through one function
- :mod:`rgo.mechanics`: Chapter 3's arithmetic (ball screw, lever, sizing rules)
- :mod:`rgo.motor`, :mod:`rgo.driver`, :mod:`rgo.pendulum`: Chapter 4's motor, PI driver and leg pendulum
- :mod:`rgo.ident`: Chapter 5's ARX identification
- :mod:`rgo.design`: Chapter 6's pole placement (Diophantine equation, Youla parameterisation)
- :mod:`rgo.robust`: Chapter 7's margins, Bode and Nyquist
- :mod:`rgo.rst`: the same methods in a course's terms: R, S, T controllers of python-control plants, their
  closed loops, margins, sensitivity functions and export
- :mod:`rgo.sim`: the closed loop in discrete time (Chapter 7's replays)
- :mod:`rgo.sampling`: the sampling-time study of §5.1.2
- :mod:`rgo.poly`, :mod:`rgo.checks`: what they share: polynomials in z^-1 and the checks on their arguments

Two rooms of their own: :mod:`rgo.workbook`, the machinery that builds and checks the book (notebook runs, the
ledger, figures, the book), and :mod:`rgo.course`, the course (grading, the explorer, the students' versions).
``python -m rgo`` is the command line.

Examples
--------
>>> import rgo
>>> rgo.design.poly_from_roots([0.5]).tolist()
[1.0, -0.5]
"""

import importlib

__all__ = ["data", "mechanics", "motor", "driver", "pendulum", "ident", "design", "robust", "rst", "sim", "sampling",
           "poly", "checks"]
__version__ = "0.1.0"
_ROOMS = ("workbook", "course")


def __getattr__(name):
    # modules load on first use (``import rgo`` stays light), then stay as attributes of the package
    if name in __all__ or name in _ROOMS:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'rgo' has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *__all__, *_ROOMS])
