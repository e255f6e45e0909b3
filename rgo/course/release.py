"""The course kit as an nbgrader course: release versions, submissions and autograding (``make course``).

The assignments of ``notebooks/exercises/`` carry nbgrader's cell metadata: the task cells and the setup
cell are locked, each part's answer cell is a solution cell (the solution between ``### BEGIN SOLUTION`` and
``### END SOLUTION``) and each part's check cell is an autograded test cell worth the part's points (its
``assert`` between ``### BEGIN HIDDEN TESTS`` and ``### END HIDDEN TESTS``, so the students' version only prints
the self-check of :func:`rgo.course.grade.check`).  This module lays them out as an nbgrader course directory and runs
nbgrader's own command line on it: ``nbgrader generate_assignment`` for the release versions and
``nbgrader autograde`` for the submissions.  :func:`student_version` gives the same release version without a
course directory or a gradebook (``make exercises``), through the same nbgrader preprocessors.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat

#: What a solution is cut to: the answer cell keeps its ``answer_x = None`` line above it, so a student's
#: unanswered part reports "no answer yet" instead of raising (nbgrader's default stub raises NotImplementedError).
CODE_STUB = {"python": "# YOUR CODE HERE"}
#: nbgrader's configuration of the workbook's course (written to ``nbgrader_config.py`` of the course root); the
#: autograder's timeout leaves room for the graders that replay the real-time loop.
CONFIG = f'''# nbgrader's configuration of the powered-RGO workbook's course (written by python -m rgo course)
c = get_config()
c.CourseDirectory.course_id = "rgo-workbook"
c.ClearSolutions.code_stub = {CODE_STUB!r}
c.Execute.timeout = 300
# the submissions' kernels on Unix sockets (rgo.workbook.kernels): a TCP port taken by another process between
# jupyter_client's choice and the kernel's bind kills the kernel before it runs a cell
c.Execute.kernel_manager_class = "rgo.workbook.kernels.IPCKernelManager"
# nbgrader's gradebook, on SQLAlchemy 2, warns at each autograde that a submission is "not in session" (its own
# autoflush; the grades are stored all the same): kept out of the teacher's terminal
import warnings
warnings.filterwarnings("ignore", message=r"Object of type <\\w+> not in session", module="nbgrader")
'''


def is_assignment(nb) -> bool:
    """Whether a notebook is a graded assignment (it has at least one nbgrader test cell).

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The notebook.

    Returns
    -------
    bool
        True for an assignment, False for the explorer or a chapter.

    Examples
    --------
    >>> is_assignment(nbformat.v4.new_notebook())
    False
    """
    return bool(points(nb))


def assignments(src_dir) -> list[Path]:
    """The assignment notebooks of a folder, in name order.

    Parameters
    ----------
    src_dir : path-like
        The folder (``notebooks/exercises``).

    Returns
    -------
    list of pathlib.Path
        The notebooks that are assignments.
    """
    src_dir = Path(src_dir)
    if not src_dir.is_dir():
        raise FileNotFoundError(f"src_dir: no folder {src_dir}")
    return [p for p in sorted(src_dir.glob("*.ipynb")) if is_assignment(nbformat.read(p, as_version=4))]


def points(nb) -> dict:
    """The points of each test cell of an assignment, by grade id.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The assignment.

    Returns
    -------
    dict
        ``{"test-a": 2, ...}``.
    """
    return {c.metadata.nbgrader.grade_id: c.metadata.nbgrader.points for c in nb.cells
            if c.metadata.get("nbgrader", {}).get("grade")}


def student_version(nb):
    """The students' version of a notebook, as ``nbgrader generate_assignment`` releases it.

    Solutions are cut to the stub, hidden tests removed, outputs cleared and graded cells locked, by nbgrader's
    own preprocessors; a notebook without nbgrader metadata (the explorer) is only cleared of outputs.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        A notebook with its solutions.

    Returns
    -------
    nbformat.NotebookNode
        A copy without them.

    Examples
    --------
    >>> nb = nbformat.v4.new_notebook()
    >>> cell = nbformat.v4.new_code_cell("answer = None\\n### BEGIN SOLUTION\\nanswer = 42\\n### END SOLUTION")
    >>> cell.metadata["nbgrader"] = {"solution": True, "grade": False, "locked": False, "grade_id": "a",
    ...                              "schema_version": 3}
    >>> nb.cells = [cell]
    >>> print(student_version(nb).cells[0].source)
    answer = None
    # YOUR CODE HERE
    """
    from nbgrader.preprocessors import ClearHiddenTests, ClearOutput, ClearSolutions, LockCells

    out, resources = nbformat.from_dict(nb), {}
    for pp in (LockCells(), ClearSolutions(code_stub=CODE_STUB), ClearHiddenTests(), ClearOutput()):
        out, resources = pp.preprocess(out, resources)
    return out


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


def setup(root, src_dir, *, replace=False) -> list[str]:
    """Lay out an nbgrader course directory: its configuration and every assignment under ``source/``.

    A course is the teacher's own: an assignment already under ``source/`` (edited or not) is kept, never
    overwritten, unless ``replace`` names it (or is True for all); only the missing ones are copied from the workbook.

    Parameters
    ----------
    root : path-like
        The course directory (created if missing; it may live anywhere, ``make course COURSE=dir``).
    src_dir : path-like
        Where the workbook's assignments are (``notebooks/exercises``).
    replace : bool or iterable of str
        Copy the workbook's version over these assignments (True: over every one).

    Returns
    -------
    list of str
        The assignments' names.

    Examples
    --------
    >>> import tempfile
    >>> from rgo import data
    >>> with tempfile.TemporaryDirectory() as d:
    ...     names = setup(d, data.root().parent / "notebooks" / "exercises")
    ...     mine = Path(d) / "source" / names[0] / f"{names[0]}.ipynb"
    ...     _ = mine.write_text(mine.read_text() + " ")          # a teacher's edit
    ...     _ = setup(d, data.root().parent / "notebooks" / "exercises")
    ...     mine.read_text().endswith(" ")
    kept your source/04_drive_discretisation (pass --replace 04_drive_discretisation for the workbook's version)
    True
    """
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    (root / "nbgrader_config.py").write_text(CONFIG, encoding="utf-8")
    names = []
    for p in assignments(src_dir):
        d = root / "source" / p.stem
        fresh = replace is True or (not isinstance(replace, bool) and p.stem in set(replace))
        if (d / p.name).is_file() and not fresh:
            if (d / p.name).read_bytes() != p.read_bytes():
                print(f"kept your source/{p.stem} (pass --replace {p.stem} for the workbook's version)")
        else:
            shutil.rmtree(d, ignore_errors=True)
            d.mkdir(parents=True)
            shutil.copy2(p, d / p.name)
        names.append(p.stem)
    return names


def nbgrader(root, *args) -> str:
    """Run nbgrader's command line in a course directory; its output, or an error that carries it.

    Parameters
    ----------
    root : path-like
        The course directory.
    *args : str
        The command and its arguments (``"autograde", "06a_sylvester_by_hand"``).

    Returns
    -------
    str
        What nbgrader printed.

    Raises
    ------
    RuntimeError
        nbgrader failed (the message holds its output).
    """
    bindir = Path(sys.executable).parent
    # nbgrader runs alembic (the gradebook's migrations) from PATH: the venv's own bin comes first
    env = {**os.environ, "PATH": f"{bindir}{os.pathsep}{os.environ.get('PATH', '')}"}
    r = subprocess.run(["nbgrader", *args], cwd=root, capture_output=True, text=True, env=env)
    if r.returncode != 0 or "| ERROR]" in r.stderr:
        raise RuntimeError(f"nbgrader {' '.join(args)} failed ({r.returncode}) in {root}:\n{r.stdout}\n{r.stderr}")
    return r.stdout + r.stderr


def generate(root, name) -> Path:
    """``nbgrader generate_assignment``: the release version of one assignment of the course.

    Parameters
    ----------
    root : path-like
        The course directory (see :func:`setup`).
    name : str
        The assignment.

    Returns
    -------
    pathlib.Path
        The released notebook (``release/<name>/<name>.ipynb``).
    """
    nbgrader(root, "generate_assignment", name, "--force")
    return Path(root) / "release" / name / f"{name}.ipynb"


def generate_all(root) -> dict:
    """``nbgrader generate_assignment "*"``: the release version of every assignment under ``source/``, in one run.

    nbgrader globs the assignment id, and one run costs about what one assignment does.

    Parameters
    ----------
    root : path-like
        The course directory (see :func:`setup`).

    Returns
    -------
    dict
        Assignment name -> its released notebook (``release/<name>/<name>.ipynb``).
    """
    nbgrader(root, "generate_assignment", "*", "--force")
    release = Path(root) / "release"
    return {d.name: d / f"{d.name}.ipynb" for d in sorted(release.iterdir()) if (d / f"{d.name}.ipynb").is_file()}


def autograde(root, name, student=None) -> str:
    """``nbgrader autograde``: execute the submissions of an assignment with the source's tests and score them.

    Parameters
    ----------
    root : path-like
        The course directory.
    name : str
        The assignment.
    student : str, optional
        Only this student's submission (default: all).

    Returns
    -------
    str
        What nbgrader printed.
    """
    args = ["autograde", name, "--force"] + ([f"--student={student}"] if student else [])
    return nbgrader(root, *args)


def autograded(submission, source):
    """The notebook ``nbgrader autograde`` executes for a submission: every cell but the answers from the source.

    nbgrader puts the locked and graded cells back from the source (its ``OverwriteCells``), hidden tests
    included; every cell of the workbook's assignments but the answer cells is locked, so only the answers stay
    the student's.

    Parameters
    ----------
    submission : nbformat.NotebookNode
        The student's notebook (a release version with answers filled in).
    source : nbformat.NotebookNode
        The assignment with its solutions and hidden tests.

    Returns
    -------
    nbformat.NotebookNode
        The notebook to execute.
    """
    originals = {c.metadata.nbgrader.grade_id: c for c in source.cells if c.metadata.get("nbgrader", {}).get("grade_id")}
    out = nbformat.from_dict(submission)
    for c in out.cells:
        meta = c.metadata.get("nbgrader", {})
        if meta.get("grade_id") in originals and not meta.get("solution"):
            c.source = originals[meta["grade_id"]].source
    return out


def execute(submission, source, cwd, student=None) -> tuple[dict, dict]:
    """Run a submission as ``nbgrader autograde`` does, in this process: the points of each test cell, and the
    namespace the run leaves (the answers ``answer_a``, ... among it).

    The cells of :func:`autograded` run in order in one fresh namespace, with ``cwd`` as the working folder and
    their printing discarded; the run goes on past a cell that raises (nbgrader's ``allow_errors``). A test cell
    scores its points when it raised nothing, and nothing otherwise: nbgrader's rule for autograded test cells.

    Parameters
    ----------
    submission : nbformat.NotebookNode
        The student's notebook.
    source : nbformat.NotebookNode
        The assignment with its solutions and hidden tests.
    cwd : path-like
        The folder the notebook runs in (``notebooks/exercises``).
    student : str, optional
        Run it as this student's submission, against this student's variant (as nbgrader grades
        ``submitted/<student>/``; through :data:`rgo.course.grade.STUDENT_ENV`). Default: the id the submission typed,
        or the standard variant.

    Returns
    -------
    tuple of dict
        (grade id -> points scored, the namespace).
    """
    import contextlib
    import io

    from . import grade

    nb = autograded(submission, source)
    namespace = {"__name__": "__main__"}
    result, here, before = {}, os.getcwd(), os.environ.get(grade.STUDENT_ENV)
    try:
        os.chdir(cwd)
        if student is not None:
            os.environ[grade.STUDENT_ENV] = student
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            for i, c in enumerate(nb.cells):
                if c.cell_type != "code":
                    continue
                meta = c.metadata.get("nbgrader", {})
                try:
                    exec(compile(c.source, f"<cell {i}>", "exec"), namespace)
                    ok = True
                except Exception:      # noqa: BLE001 -- an answer may raise anything; the cell scores nothing
                    ok = False
                if meta.get("grade") and meta.get("points"):
                    result[meta["grade_id"]] = float(meta["points"]) if ok else 0.0
    finally:
        os.chdir(here)
        if before is None:
            os.environ.pop(grade.STUDENT_ENV, None)
        else:
            os.environ[grade.STUDENT_ENV] = before
    return result, namespace


def score(submission, source, cwd, student=None) -> dict:
    """Score a submission part by part as ``nbgrader autograde`` does, without a course directory or a gradebook
    (:func:`execute`); ``tests/test_course.py`` checks that the two agree on a full nbgrader round trip.

    Parameters
    ----------
    submission : nbformat.NotebookNode
        The student's notebook.
    source : nbformat.NotebookNode
        The assignment with its solutions and hidden tests.
    cwd : path-like
        The folder the notebook runs in (``notebooks/exercises``).
    student : str, optional
        Grade it as this student's submission, against this student's variant (see :func:`execute`).

    Returns
    -------
    dict
        Grade id -> points scored (``{"test-a": 2.0, "test-b": 0.0, ...}``), like the gradebook's.
    """
    return execute(submission, source, cwd, student)[0]


def guide_rows() -> list[str]:
    """The teacher's guide's summary table (Markdown), one row per assignment; the README carries the same rows.

    Returns
    -------
    list of str
        The header, the rule and one row per assignment of :data:`rgo.course.grade.ASSIGNMENTS`.

    Examples
    --------
    >>> guide_rows()[0]
    '| assignment | follows | chapter notebook | time | parts | points |'
    """
    from . import grade
    rows = ["| assignment | follows | chapter notebook | time | parts | points |", "|---|---|---|---|---|---|"]
    for a in grade.ASSIGNMENTS.values():
        rows.append(f"| `{a.name}`: {a.title} | {a.sections} | `{a.chapter}` | {a.minutes} min | "
                    f"{len(a.parts)} | {a.points} |")
    return rows


def guide_goals() -> list[str]:
    """The teacher's guide's learning goals (Markdown), one bullet per assignment; the README carries the same.

    Returns
    -------
    list of str
        One line per assignment of :data:`rgo.course.grade.ASSIGNMENTS`.

    Examples
    --------
    >>> guide_goals()[0].startswith("- `04_drive_discretisation`: ")
    True
    """
    from . import grade
    return [f"- `{a.name}`: " + "; ".join(a.goals) + "." for a in grade.ASSIGNMENTS.values()]


def how_to() -> str:
    """How to run the kit with nbgrader and without: the README's text between its ``guide:how`` markers.

    Returns
    -------
    str
        Markdown.
    """
    from .. import data
    text = (data.root().parent / "README.md").read_text(encoding="utf-8")
    start, end = "<!-- guide:how -->", "<!-- /guide:how -->"
    if start not in text or end not in text:
        raise ValueError(f"README.md: the teacher's guide's markers {start} ... {end} are missing")
    return text.split(start, 1)[1].split(end, 1)[0].strip() + "\n"


def guide_markdown() -> str:
    """The teacher's guide (the book's page): per assignment its goals, thesis sections, chapter notebook, time,
    parts and points, then how to run the kit with nbgrader and without.

    Returns
    -------
    str
        Markdown.
    """
    from . import grade
    out = ["# Teacher's guide", "",
           f"The course kit is {len(grade.ASSIGNMENTS)} graded assignments that follow the thesis's method from the "
           "drive model to the real-time loop, plus the explorer. Each asks about a *variant*: other gains, "
           "experiments, plants, roots or references than the thesis printed, so the chapter notebooks do not "
           "print its answers, and each student gets a variant of their own, drawn from their student id, against "
           "which nbgrader grades their submission.", ""] + guide_rows() + [""]
    for a in grade.ASSIGNMENTS.values():
        out += [f"## {a.title}", "", f"`{a.name}.ipynb` (the students' version: its page in this book, or "
                f"`make lab-student`), after {a.sections} of the thesis "
                f"(chapter notebook `{a.chapter}.ipynb`); about {a.minutes} minutes, {a.points} points.", "",
                "Learning goals: " + "; ".join(a.goals) + ".", "",
                "Standard variant (each student gets one of their own, drawn from their id; this one when no id is "
                "known): " + ", ".join(f"`{k}` = {v!r}" for k, v in a.variant.items()) + ".", "",
                "| part | task | graded as | points |", "|---|---|---|---|"]
        out += [f"| ({k}) | {p.task} | {p.kind} | {p.points} |" for k, p in a.parts.items()] + [""]
    return "\n".join(out) + "\n## How to run it\n\n" + how_to()


def main(argv=None, prog="python -m rgo course") -> int:
    """Command line: ``python -m rgo course`` (``make course``).

    Parameters
    ----------
    argv : list of str, optional
        The command line (default: ``sys.argv[1:]``).
    prog : str
        The command's name in its help (:mod:`rgo.__main__` runs it).

    Returns
    -------
    int
        The exit status (0 on success).
    """
    p = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    p.add_argument("root", nargs="?", default="build/course", help="the course directory to write")
    p.add_argument("--src", default="notebooks/exercises", help="where the assignments are")
    p.add_argument("--replace", nargs="*", metavar="NAME",
                   help="copy the workbook's version over these assignments' sources (none named: over every one)")
    a = p.parse_args(argv)
    replace = False if a.replace is None else (a.replace or True)
    names = setup(a.root, a.src, replace=replace)
    before = {f.parent.name: f.read_bytes() for f in Path(a.root, "release").glob("*/*.ipynb")}
    for line in release_report(before, generate_all(a.root)):
        print(line)
    print(f"{len(names)} assignments -> {a.root}/source (with solutions) and {a.root}/release (for students)")
    return 0


def release_report(before, released) -> list[str]:
    """What a run of the course command did to ``release/``: one line per assignment released afresh over an older
    release that differed (the students' copy is regenerated from ``source/`` at every run, so an edit made in
    ``release/`` by hand is lost: said, not silent), or released for the first time; unchanged ones in one line.

    Parameters
    ----------
    before : dict
        Assignment name -> the bytes of its released notebook before the run (absent: none was released).
    released : dict
        Assignment name -> its released notebook after the run (:func:`generate_all`).

    Returns
    -------
    list of str
        The lines to print.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     f = Path(d) / "a.ipynb"; _ = f.write_text("new")
    ...     release_report({"a": b"old"}, {"a": f})
    ['rewrote release/a from source/a (it differed: an edit made in release/ is replaced)']
    """
    out, same = [], []
    for name, path in sorted(released.items()):
        if name not in before:
            out.append(f"released release/{name} from source/{name}")
        elif before[name] != Path(path).read_bytes():
            out.append(f"rewrote release/{name} from source/{name} (it differed: an edit made in release/ is replaced)")
        else:
            same.append(name)
    if same:
        out.append(f"release/ unchanged for {', '.join(same)}")
    return out


def exercises_main(argv=None, prog="python -m rgo exercises") -> int:
    """Command line: ``python -m rgo exercises`` (``make exercises``): the students' versions of the exercises.

    Parameters
    ----------
    argv : list of str, optional
        The command line (default: ``sys.argv[1:]``).
    prog : str
        The command's name in its help.

    Returns
    -------
    int
        The exit status (0 on success).
    """
    p = argparse.ArgumentParser(prog=prog, description="The students' versions of the exercise notebooks, without "
                                "their solutions (as nbgrader releases them).")
    p.add_argument("src", nargs="?", default="notebooks/exercises")
    p.add_argument("--out", default="build/exercises")
    a = p.parse_args(argv)
    files = write_student_versions(a.src, a.out)
    print(f"{len(files)} student notebooks -> {a.out}")
    return 0
