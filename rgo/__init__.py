"""rgo: the helper package of the powered-RGO thesis workbook.

Modules, named by what they do:

- :mod:`rgo.data`: finding and reading ``data/`` (transcribed thesis numbers, synthetic recordings)
- :mod:`rgo.ledger`: the claims ledger
- :mod:`rgo.figures`: figures and tables saved under their thesis numbers
- :mod:`rgo.notebook`: checks a notebook runs (papermill parameters)
- :mod:`rgo.mechanics`: Chapter 3 arithmetic (ball screw, lever, sizing rules)
- :mod:`rgo.synthetic`: the generators behind ``make data``
"""

from . import data, figures, ledger, mechanics, notebook
from .ledger import Ledger

__all__ = ["data", "figures", "ledger", "mechanics", "notebook", "Ledger"]
__version__ = "0.1.0"
