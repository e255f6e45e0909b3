"""The mutated modules' doctests, run on every mutant by ``make mutation`` (rgo.workbook.mutation).

mutmut copies only the mutated files into its scratch folder, where pytest's own doctest collection cannot import
them as modules of rgo; here each doctest runs from the module as the tests import it (so on the mutant under
test), with the flags of pyproject.toml. mutmut's copies of a function (``x_f__mutmut_3``) carry its docstring:
they are left out, as the function's own doctest already calls the mutant through its name. The file's name keeps
it out of ``make check``, whose ``--doctest-modules`` runs the same doctests on the sources themselves.
"""
import doctest
import importlib

import pytest
from _pytest.doctest import _get_checker  # pytest's checker, which reads its NUMBER flag (pinned pytest)

from rgo.workbook.mutation import MODULES

FLAGS = doctest.NORMALIZE_WHITESPACE | doctest.register_optionflag("NUMBER")


def _find(module_name):
    """The module's doctests (mutmut's copies left out), each with fresh globals: a DocTest's globals are cleared
    when it has run, and mutmut runs the tests several times in one process."""
    module = importlib.import_module(module_name)
    return {t.name: t for t in doctest.DocTestFinder(exclude_empty=True).find(module)
            if t.examples and "__mutmut_" not in t.name}


def _names():
    return [(m, name) for m in ("rgo." + m.replace("/", ".") for m in MODULES) for name in _find(m)]


@pytest.mark.parametrize("module, name", _names(), ids=lambda v: v)
def test_doctest(module, name):
    test = _find(module)[name]
    runner = doctest.DocTestRunner(checker=_get_checker(), optionflags=FLAGS)
    said = []
    runner.run(test, out=said.append)
    assert runner.summarize(verbose=False).failed == 0, "".join(said)
