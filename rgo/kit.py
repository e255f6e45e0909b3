"""``make exercises``: the students' versions of the exercise notebooks, without their solutions.

Each assignment's solutions are cut to the stub and its hidden tests removed, as ``nbgrader
generate_assignment`` releases it (:func:`rgo.course.student_version`, nbgrader's own preprocessors, no course
directory needed); the answer cells (``answer_a = None``) and the self-check cells stay.  The output is written
to ``build/exercises/``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import nbformat

from .course import student_version


def write_student_versions(src_dir, out_dir) -> list[Path]:
    """Write every notebook of ``src_dir`` to ``out_dir`` without its solutions; returns the files written.

    Parameters
    ----------
    src_dir : path-like
        The exercises.
    out_dir : path-like
        Where to write.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    src_dir, out_dir = Path(src_dir), Path(out_dir)
    if not src_dir.is_dir():
        raise FileNotFoundError(f"no exercise folder {src_dir}")
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for p in sorted(src_dir.glob("*.ipynb")):
        target = out_dir / p.name
        nbformat.write(student_version(nbformat.read(p, as_version=4)), target)
        written.append(target)
    return written


def main(argv=None) -> int:
    """Command line: ``python -m rgo.kit`` (``make exercises``).

    Parameters
    ----------
    argv : list of str, optional
        The command line (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status (0 on success).

    """
    p = argparse.ArgumentParser(prog="python -m rgo.kit", description=__doc__.splitlines()[0])
    p.add_argument("src", nargs="?", default="notebooks/exercises")
    p.add_argument("--out", default="build/exercises")
    a = p.parse_args(argv)
    files = write_student_versions(a.src, a.out)
    print(f"{len(files)} student notebooks -> {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
