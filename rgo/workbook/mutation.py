"""``make mutation``: how many deliberate faults in the methods the fast layer's tests catch.

mutmut (pinned in ``environment.txt``) copies the workbook into a scratch folder per group of :data:`GROUPS`
(``build/mutation/work/<group>``), makes many small changes ("mutants") to the
functions of the group's modules (an operator swapped, a number moved by one, an
argument dropped, a string altered), and runs the group's tests on each (the
mutated modules' doctests among them, ``tests/mutation_doctests.py``): a mutant
that makes a test fail is *killed*, one that passes them all *survived*.  The score per module, written to ``build/mutation.csv``, is::

    score = killed / (mutants - equivalent)      (in %)

where a mutant no test reaches counts as survived and a timeout as killed (the
tests noticed that the code went wrong), and *equivalent* counts the survivors
listed in :data:`EQUIVALENTS` (``tests/mutation_equivalents.txt``): mutants that
change the text but not what the code does, each with a one-line reason.  An
entry is honoured only while the mutant it names still makes the change it
records, so a stale entry is reported, not counted.  Every survivor not judged
equivalent is written, with its change, to ``build/mutation-survivors.md``.

The property layer (the ``property`` marker: the margins of 1,020 random loops) is left out, as it is of
``make check``; the fast layer's own hypothesis tests run under the "mutation" profile of
``tests/conftest.py`` (the same examples, no shrinking of a failure found) and pytest stops at the first
failure, which changes how long a caught mutant takes, not whether it is caught.  The notebooks are not run.
"""

from __future__ import annotations

import argparse
import ast
import csv
import difflib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

from . import REPO

#: the fast layer's tests that call the method modules (the property tests are left out: see the module docstring)
TESTS = ("tests/test_design.py", "tests/test_robust.py", "tests/test_ident.py", "tests/test_contracts.py",
         "tests/test_bad_input.py", "tests/test_sim.py", "tests/test_margins.py", "tests/test_details.py",
         "tests/test_rst.py", "tests/test_recording.py", "tests/mutation_doctests.py")

#: the modules mutated together, each group with the tests that judge it (mutmut runs once per group, in a folder
#: of its own): the thesis's methods with the fast layer's tests of them, the RST layer with its own, the course
#: (its grading helpers, every assignment's grader and the explorer's design path) with the kit's and the explorer's
GROUPS = {
    "methods": (("design", "robust", "ident", "poly", "sim"), TESTS),
    "rst": (("rst",), ("tests/test_rst.py", "tests/test_bad_input.py", "tests/mutation_doctests.py")),
    "course": (("course/grading", "course/explore", "course/assignments/closed_loop_poles",
                "course/assignments/youla_order", "course/assignments/sylvester_by_hand",
                "course/assignments/arx_structure", "course/assignments/drive_discretisation",
                "course/assignments/model_mismatch", "course/assignments/realtime_replay"),
               ("tests/test_kit.py", "tests/test_explore.py", "tests/mutation_doctests.py")),
}

#: the modules mutated, in the order of the CSV's rows
MODULES = tuple(m for modules, _ in GROUPS.values() for m in modules)

#: the reviewed list of equivalent mutants, relative to the repository
EQUIVALENTS = Path("tests/mutation_equivalents.txt")

#: what the repository's copy needs besides the sources (read by the tests)
_COPY = ("rgo", "tests", "data", "notebooks", "pyproject.toml")

#: mutmut's exit codes (mutmut.stats.status_by_exit_code) as the CSV counts them
_KILLED = {1, 3, 24, -24, 36, 152, 255, 37}


def _siblings(modules) -> list:
    """The unmutated modules of the subpackages a mutated module lives in, with their own subpackages
    (rgo/course/grade.py and rgo/course/assignments beside a mutated rgo/course/grading.py): mutmut copies only the
    mutated files, and a subpackage needs the rest of itself. A folder holding no mutated module is listed whole
    (mutmut copies a folder with its tree, but a file only into a folder that exists); in one that holds some, its
    other files one by one."""
    mutated = {Path("rgo", f"{m}.py") for m in modules}
    out = []

    def walk(folder):
        for f in sorted((REPO / folder).iterdir()):
            rel = f.relative_to(REPO)
            if f.is_dir() and f.name != "__pycache__" and any((REPO / rel).rglob("*.py")):
                if any(m.is_relative_to(rel) for m in mutated):
                    walk(rel)
                elif str(rel) not in out:
                    out.append(str(rel))
            elif f.suffix == ".py" and rel not in mutated and str(rel) not in out:
                out.append(str(rel))

    for m in modules:
        parts = m.split("/")[:-1]
        if parts:
            walk(Path("rgo", parts[0]))
    return out


def _config(modules, tests) -> str:
    src = ", ".join(f'"rgo/{m}.py"' for m in modules)
    # the mutated modules' own doctests run on every mutant too (tests/mutation_doctests.py)
    sel = ", ".join(f'"{t}"' for t in tests)
    copy = ", ".join(f'"{p}"' for p in ["data", "notebooks", *_siblings(modules)])
    return ("\n[tool.mutmut]\n"
            f"source_paths = [{src}]\n"
            f"pytest_add_cli_args_test_selection = [{sel}]\n"
            f"also_copy = [{copy}]\n"
            '\npytest_add_cli_args = ["-p", "no:cacheprovider", "-m", "not property", "-q", "-x"]\n')


def _check_modules(modules):
    unknown = [m for m in modules if m not in MODULES]
    if unknown:
        raise ValueError(f"modules: {unknown} are not among the mutated method modules {list(MODULES)}")


def prepare(work, modules=GROUPS["methods"][0], tests=TESTS) -> Path:
    """Copy the repository's sources and tests into ``work`` with a mutmut configuration for ``modules``.

    Parameters
    ----------
    work : path-like
        The scratch folder (emptied first).
    modules : sequence of str
        Names of modules of :mod:`rgo` to mutate.
    tests : sequence of str
        The test files run on each mutant.

    Returns
    -------
    pathlib.Path
        ``work``.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     w = prepare(Path(tmp) / "w", ["poly"], ["tests/test_design.py"])
    ...     print((w / "pyproject.toml").read_text().split("[tool.mutmut]")[1].splitlines()[1])
    source_paths = ["rgo/poly.py"]
    """
    _check_modules(modules)
    work = Path(work)
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", "mutants")
    for name in _COPY:
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, work / name, ignore=ignore)
        else:
            shutil.copy2(src, work / name)
    with (work / "pyproject.toml").open("a") as fh:
        fh.write(_config(modules, tests))
    return work


def _functions(path: Path) -> dict:
    """Source of every function of a mutmut-mutated file, by name (methods by mutmut's mangled name)."""
    text = path.read_text()
    lines = text.splitlines()
    out = {}
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and "__mutmut_" in node.name:
            out[node.name] = "\n".join(lines[node.lineno - 1:node.end_lineno])
    return out


def change(functions: dict, key: str) -> str:
    """The line(s) mutant ``key`` changed, as ``old -> new`` (stripped), from the mutated file's functions.

    Parameters
    ----------
    functions : dict
        Function name -> source, of the mutated file.
    key : str
        The mutant's name (``rgo.design.x_degree__mutmut_6``).

    Returns
    -------
    str
        ``"old line -> new line"``; lines joined by `` / `` when several changed.

    Examples
    --------
    >>> f = {"x_f__mutmut_orig": "def x_f__mutmut_orig(a):\\n    return a + 1",
    ...      "x_f__mutmut_1": "def x_f__mutmut_1(a):\\n    return a - 1"}
    >>> change(f, "rgo.poly.x_f__mutmut_1")
    'return a + 1 -> return a - 1'
    """
    name = key.rsplit(".", 1)[-1]
    orig = functions.get(name.rsplit("__mutmut_", 1)[0] + "__mutmut_orig")
    mutant = functions.get(name)
    if orig is None or mutant is None:
        return "(source not found)"
    a = orig.splitlines()[1:]
    b = mutant.splitlines()[1:]
    old, new = [], []
    for tag, i1, i2, j1, j2 in difflib.SequenceMatcher(a=a, b=b, autojunk=False).get_opcodes():
        if tag != "equal":
            old += [s.strip() for s in a[i1:i2]]
            new += [s.strip() for s in b[j1:j2]]
    if not old and not new:                       # only the signature line differs (a default argument)
        base = name.rsplit("__mutmut_", 1)[0]
        old = [orig.splitlines()[0].strip().replace(base + "__mutmut_orig", "")]
        new = [mutant.splitlines()[0].strip().replace(name, "")]
    return " / ".join(old) + " -> " + " / ".join(new)


def read_equivalents(path) -> dict:
    """The reviewed equivalent mutants: mutant name -> (recorded change, reason).

    The file holds one mutant per line, three fields separated by `` | ``: the mutant's name, its change as
    :func:`change` writes it, and why it cannot change what the code does; ``#`` starts a comment.

    Parameters
    ----------
    path : path-like
        The file (a missing file lists none).

    Returns
    -------
    dict
        Name -> (change, reason).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     p = Path(tmp) / "eq.txt"
    ...     _ = p.write_text("# reviewed\\nrgo.poly.x_f__mutmut_1 | a -> b | same value\\n")
    ...     read_equivalents(p)
    {'rgo.poly.x_f__mutmut_1': ('a -> b', 'same value')}
    """
    path = Path(path)
    out = {}
    if not path.exists():
        return out
    for n, line in enumerate(path.read_text().splitlines(), 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        fields = [f.strip() for f in line.split(" | ")]
        if len(fields) != 3 or not all(fields):
            raise ValueError(f"{path}:{n}: expected 'mutant | change | reason', got {line!r}")
        out[fields[0]] = (fields[1], fields[2])
    return out


def tally(work, modules=MODULES, equivalents=None) -> tuple[list[dict], list[dict]]:
    """Count each module's mutants from mutmut's results in ``work``, and list the survivors.

    Parameters
    ----------
    work : path-like
        The folder mutmut ran in.
    modules : sequence of str
        The mutated modules.
    equivalents : dict, optional
        From :func:`read_equivalents` (default: none).

    Returns
    -------
    rows : list of dict
        One per module: ``module, mutants, killed, survived, equivalent, score``.
    survivors : list of dict
        ``module, mutant, change, status, note`` of every survivor not counted equivalent (a stale entry of the
        equivalents list is among them, noted so).
    """
    equivalents = equivalents or {}
    rows, survivors = [], []
    for m in modules:
        src = Path(work) / "mutants" / "rgo" / f"{m}.py"
        meta = json.loads(src.with_name(src.name + ".meta").read_text())["exit_code_by_key"]
        functions = _functions(src)
        killed = survived = equivalent = 0
        for key, code in sorted(meta.items()):
            if code in _KILLED:
                killed += 1
                continue
            survived += 1
            what = change(functions, key)
            status = {0: "survived", 5: "no tests", 33: "no tests", None: "not checked"}.get(code, f"exit {code}")
            note = ""
            if key in equivalents:
                if code == 0 and equivalents[key][0] == what:
                    equivalent += 1
                    continue
                note = f"listed as equivalent, but it now changes {what!r} (the list says {equivalents[key][0]!r})"
            survivors.append({"module": m, "mutant": key, "change": what, "status": status, "note": note})
        n = len(meta)
        score = 100.0 * killed / (n - equivalent) if n > equivalent else float("nan")
        rows.append({"module": m, "mutants": n, "killed": killed, "survived": survived, "equivalent": equivalent,
                     "score": f"{score:.1f}"})
    return rows, survivors


def write(rows, survivors, out_csv, out_md) -> None:
    """Write the scores (``out_csv``) and the survivors with their changes (``out_md``).

    Parameters
    ----------
    rows, survivors : list of dict
        From :func:`tally`.
    out_csv, out_md : path-like
        The files to write.
    """
    out_csv, out_md = Path(out_csv), Path(out_md)
    out_csv.parent.mkdir(parents=True, exist_ok=True)
    with out_csv.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["module", "mutants", "killed", "survived", "equivalent", "score"],
                           lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    lines = ["# Surviving mutants", "",
             "Each survivor of `make mutation` not listed in tests/mutation_equivalents.txt, with its change "
             "(`mutmut show NAME` in build/mutation/work shows the diff).", ""]
    for s in survivors:
        note = f" — {s['note']}" if s["note"] else ""
        lines.append(f"- `{s['mutant']}` ({s['status']}): `{s['change']}`{note}")
    out_md.write_text("\n".join(lines) + "\n")


def _groups(modules):
    """(group name, its modules asked for, its tests) for every group holding one of ``modules``."""
    return [(g, [m for m in ms if m in modules], tests) for g, (ms, tests) in GROUPS.items()
            if any(m in modules for m in ms)]


def _tally_all(work, modules):
    rows, survivors = [], []
    for g, ms, _ in _groups(modules):
        r, s = tally(Path(work) / g, ms, read_equivalents(REPO / EQUIVALENTS))
        rows += r
        survivors += s
    return rows, survivors


def run(work, out_csv, out_md, *, modules=MODULES, max_children=2) -> list[dict]:
    """Prepare a folder of ``work`` per group of :data:`GROUPS`, run mutmut there on the group's modules with its
    tests, and write the scores and the survivors of all.

    Parameters
    ----------
    work : path-like
        The scratch folder (a subfolder per group).
    out_csv, out_md : path-like
        Where :func:`write` writes.
    modules : sequence of str
        The modules mutated (default: all of :data:`MODULES`).
    max_children : int
        mutmut's parallel workers.

    Returns
    -------
    list of dict
        The rows written to ``out_csv``.
    """
    _check_modules(modules)
    mutmut = Path(sys.executable).with_name("mutmut")
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1", RGO_HYPOTHESIS="mutation")
    env.pop("RGO_BUILD", None)
    for g, ms, tests in _groups(modules):
        w = prepare(Path(work) / g, ms, tests)
        cmd = [str(mutmut), "run", "--max-children", str(max_children)]
        done = subprocess.run(cmd, cwd=w, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"mutmut failed on {g} ({done.returncode}): {done.stderr[-2000:]}")
    rows, survivors = _tally_all(work, modules)
    write(rows, survivors, out_csv, out_md)
    return rows


def main(argv=None, prog="python -m rgo mutation") -> int:
    """Command line: ``python -m rgo mutation`` (``make mutation``).

    Parameters
    ----------
    argv : list of str, optional
        The command line (default: ``sys.argv[1:]``).
    prog : str
        The command's name in its help.

    Returns
    -------
    int
        The exit status: 0 when every module scores at least ``--target``, 1 otherwise.
    """
    p = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    p.add_argument("--build", default="build")
    p.add_argument("--modules", nargs="*", default=list(MODULES))
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--target", type=float, default=85.0, help="the least score per module (%%)")
    p.add_argument("--tally", action="store_true", help="only count the last run's results again")
    a = p.parse_args(argv)
    build = Path(a.build)
    work, out_csv, out_md = build / "mutation" / "work", build / "mutation.csv", build / "mutation-survivors.md"
    if a.tally:
        rows, survivors = _tally_all(work, a.modules)
        write(rows, survivors, out_csv, out_md)
    else:
        rows = run(work, out_csv, out_md, modules=a.modules, max_children=a.jobs)
    for r in rows:
        print(f"{r['module']:38s} {r['mutants']:5d} mutants, {r['killed']:5d} killed, {r['survived']:4d} survived "
              f"({r['equivalent']} equivalent): {r['score']} %")
    print(f"-> {out_csv}, {out_md}")
    return 0 if all(float(r["score"]) >= a.target for r in rows) else 1
