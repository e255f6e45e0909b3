import os
import sys
from pathlib import Path

import pytest

# headless figures, and the venv's own kernelspec first (papermill -k python3)
os.environ.setdefault("MPLBACKEND", "Agg")
os.environ["JUPYTER_PATH"] = str(Path(sys.prefix) / "share" / "jupyter") + os.pathsep + os.environ.get("JUPYTER_PATH", "")

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK_DIR = ROOT / "notebooks"


def chapter_notebooks():
    return sorted(p for p in NOTEBOOK_DIR.rglob("*.ipynb") if ".ipynb_checkpoints" not in p.parts)


@pytest.fixture(scope="session")
def root():
    return ROOT
