"""The code reads like code: ruff is clean, each notebook's text twin matches it, every public function is documented.

ruff lints ``rgo/``, ``tests/`` and the notebooks (natively) with the rules in ``pyproject.toml``. The text twins
(``notebooks/text/*.py``, jupytext's percent format) are what a review reads; they must say what the notebooks say
(``make sync`` brings a pair in step).
"""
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
