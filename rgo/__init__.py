"""rgo: the helper package of the powered-RGO thesis workbook.

Modules, named by what they do:

- :mod:`rgo.data`: finding and reading ``data/`` (transcribed thesis numbers, synthetic recordings)
- :mod:`rgo.ledger`: the claims ledger
- :mod:`rgo.figures`: figures and tables saved under their thesis numbers
- :mod:`rgo.notebook`: checks a notebook runs (papermill parameters)
- :mod:`rgo.mechanics`: Chapter 3 arithmetic (ball screw, lever, sizing rules)
- :mod:`rgo.synthetic`: the generators behind ``make data``
"""

import importlib

__all__ = ["bench", "book", "data", "figures", "ledger", "mechanics", "notebook", "synthetic", "Ledger"]
__version__ = "0.1.0"


def __getattr__(name):
    # submodules load on first use, so `python -m rgo.ledger` and friends run without a double import
    if name == "Ledger":
        return importlib.import_module(".ledger", __name__).Ledger
    if name in __all__:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'rgo' has no attribute {name!r}")
