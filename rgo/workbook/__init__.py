"""The workbook's machinery: what builds, checks and publishes the chapters, not what they compute.

- :mod:`rgo.workbook.notebook`: a notebook's start (its parameters checked, a thesis run or a variant)
- :mod:`rgo.workbook.ledger`: the claims ledger
- :mod:`rgo.workbook.figures`: figures and tables saved under their thesis numbers
- :mod:`rgo.workbook.rules`: what each notebook parameter's value must be
- :mod:`rgo.workbook.runner`: ``make figures``'s runs of the notebooks (papermill), and the make rules each leaves
- :mod:`rgo.workbook.report`: ``REPRODUCING.md`` from the ledger
- :mod:`rgo.workbook.synthetic`: the generators behind ``make data``
- :mod:`rgo.workbook.book`, :mod:`rgo.workbook.lite`: the HTML book and its live part
- :mod:`rgo.workbook.bench`: ``make bench``
- :mod:`rgo.workbook.mutation`: ``make mutation``

The thesis's methods (:mod:`rgo.design`, ...) never import from here.
"""

import importlib
from pathlib import Path

#: The working tree this package sits in (``rgo/workbook/`` in it): where ``make bench`` runs make and ``make
#: mutation`` copies from. (The notebooks' runs find it from ``data/``, :func:`rgo.data.root`, which ``RGO_DATA`` may
#: move; these two need the Makefile's tree itself.)
REPO = Path(__file__).resolve().parents[2]


def __getattr__(name):
    # the room's modules load on first use: ``rgo.workbook.ledger`` after ``import rgo`` works as ``rgo.design`` does
    try:
        return importlib.import_module(f".{name}", __name__)
    except ModuleNotFoundError as exc:
        if exc.name != f"{__name__}.{name}":
            raise
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
