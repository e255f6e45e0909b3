import os
import sys
from pathlib import Path

import pytest

# headless figures, and the venv's own kernelspec first (papermill -k python3)
os.environ.setdefault("MPLBACKEND", "Agg")
os.environ["JUPYTER_PATH"] = str(Path(sys.prefix) / "share" / "jupyter") + os.pathsep + os.environ.get("JUPYTER_PATH", "")

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK_DIR = ROOT / "notebooks"


def variant_line(nb):
    """An assignment's setup cell and the ``variant = {...}`` statement in it (an ast.Assign node)."""
    import ast
    cell = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "setup")
    node = next(n for n in ast.parse(cell.source).body if isinstance(n, ast.Assign) and n.targets[0].id == "variant")
    return cell, node


def chapter_notebooks():
    return sorted(p for p in NOTEBOOK_DIR.rglob("*.ipynb") if ".ipynb_checkpoints" not in p.parts)


@pytest.fixture(scope="session")
def root():
    return ROOT
