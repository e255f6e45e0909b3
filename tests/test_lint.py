"""The code reads like code: ruff is clean, each notebook's text twin matches it, every public function is documented.

ruff lints ``rgo/``, ``tests/`` and the notebooks (natively) with the rules in ``pyproject.toml``. The text twins
(``notebooks/text/*.py``, jupytext's percent format) are what a review reads; they must say what the notebooks say
(``make sync`` brings a pair in step).
"""
import shutil
import subprocess
import sys

import jupytext
import pytest
from conftest import NOTEBOOK_DIR, ROOT, chapter_notebooks
from jupytext.config import load_jupytext_config


def test_ruff_is_clean():
    r = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", "."], cwd=ROOT, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stdout + r.stderr


@pytest.mark.parametrize("path", chapter_notebooks(), ids=lambda p: str(p.relative_to(NOTEBOOK_DIR)))
def test_notebook_and_its_text_twin_say_the_same(path):
    twin = path.parent / "text" / f"{path.stem}.py"
    assert twin.is_file(), f"{twin.relative_to(ROOT)} is missing: run make sync"
    config = load_jupytext_config(str(path.parent))
    expected = jupytext.writes(jupytext.read(path), fmt="py:percent", config=config)
    assert twin.read_text(encoding="utf-8") == expected, (
        f"{path.name} and {twin.relative_to(ROOT)} differ: run make sync (the one edited last wins)")


# numpydoc's checks that make a docstring document its function: every parameter listed (PR01), none that does not
# exist (PR02), each with a description (PR07), a Returns section when the function returns something (RT01), each
# return value described (RT03), and a docstring at all (GL08)
DOC_CHECKS = {"PR01", "PR02", "PR07", "RT01", "RT03", "GL08"}


def _public_objects():
    import importlib
    import inspect

    from rgo.workbook.book import API_MODULES
    for m in API_MODULES:
        mod = importlib.import_module(m)
        for name, obj in inspect.getmembers(mod):
            if not name.startswith("_") and getattr(obj, "__module__", None) == mod.__name__ and \
                    (inspect.isfunction(obj) or inspect.isclass(obj)):
                yield f"{m}.{name}"


def test_every_public_function_documents_its_parameters_and_returns():
    from numpydoc.validate import validate
    names = list(_public_objects())
    assert len(names) > 150
    problems = [f"{n}: {code} {msg}" for n in names for code, msg in validate(n)["errors"] if code in DOC_CHECKS]
    assert not problems, f"{len(problems)} docstring problems:\n" + "\n".join(problems[:30])


def test_the_docstring_check_can_fail():
    from numpydoc.validate import validate

    def undocumented(a, b):
        """Add."""
        return a + b

    import types
    mod = types.ModuleType("rgo_doc_probe")
    mod.undocumented = undocumented
    undocumented.__module__ = "rgo_doc_probe"
    sys.modules["rgo_doc_probe"] = mod
    try:
        codes = {code for code, _ in validate("rgo_doc_probe.undocumented")["errors"]}
    finally:
        del sys.modules["rgo_doc_probe"]
    assert {"PR01", "RT01"} <= codes


def _statements(source: str) -> int:
    """The statements of a cell's code, as its syntax tree has them: every statement counts, those inside a loop, a
    condition or a ``with`` too, however they are laid out (semicolons, long lines, a call over several lines)."""
    import ast
    return sum(isinstance(node, ast.stmt) for node in ast.walk(ast.parse(source)))


@pytest.mark.parametrize("path", chapter_notebooks(), ids=lambda p: str(p.relative_to(NOTEBOOK_DIR)))
def test_no_code_cell_has_more_than_15_statements(path):
    nb = jupytext.read(path)
    long = [(i, n) for i, c in enumerate(nb.cells) if c.cell_type == "code" and (n := _statements(c.source)) > 15]
    assert not long, f"{path.name}: cells {long} (index, statements) hold more than 15 statements: move the plumbing into rgo"


def test_statements_are_counted_from_the_syntax_tree():
    assert _statements("x = f(1,\n      2)\ny = 3\n# a comment\n") == 2
    assert _statements("a = 1; b = 2; c = 3") == 3                       # semicolons do not hide statements
    assert _statements("for k in range(3):\n    x = k\n    y = k\n") == 3  # the loop and its body


def test_ruff_checks_the_notebooks_for_long_lines_and_semicolons(tmp_path):
    """The notebooks' lint can fail: a cell with a line over 120 characters and two statements joined by a
    semicolon is refused (the rules of pyproject.toml, applied to a notebook beside the workbook's)."""
    import nbformat
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("x = 1; y = 2\nz = '" + "a" * 130 + "'\n")])
    (tmp_path / "notebooks").mkdir()
    nbformat.write(nb, tmp_path / "notebooks" / "probe.ipynb")
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    r = subprocess.run([sys.executable, "-m", "ruff", "check", "--no-cache", "--output-format", "concise", "."],
                       cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 1 and "E702" in r.stdout and "E501" in r.stdout, r.stdout + r.stderr
