"""The package's rooms (README, "Layout"): the thesis's methods at the top of ``rgo``, the workbook's machinery in
``rgo.workbook``, the course in ``rgo.course``. The methods import neither room; every import of an ``rgo`` module
names one that exists; ``import rgo`` is a front door to the methods; no notebook reaches into a private name.
"""
import ast
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT

RGO = ROOT / "rgo"
ROOMS = ("rgo.workbook", "rgo.course")


def _module_name(path):
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(source, module, is_package=False):
    """The absolute names of the ``rgo`` modules (or their members) that ``source`` (of ``module``) imports, every
    import counted, those inside functions too."""
    package = module if is_package else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.split(".")[0] == "rgo"}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)]
                where = ".".join(base + ([node.module] if node.module else []))
            else:
                where = node.module or ""
            if where.split(".")[0] == "rgo":
                found |= {f"{where}.{a.name}" for a in node.names}
    return found


def _methods():
    return sorted(p for p in RGO.glob("*.py") if p.name not in ("__init__.py", "__main__.py"))


def test_the_methods_import_neither_the_machinery_nor_the_course():
    assert len(_methods()) >= 10
    wrong = {}
    for path in _methods():
        bad = sorted(n for n in imports(path.read_text(encoding="utf-8"), _module_name(path))
                     if n.startswith(ROOMS) or n.split(".")[1] in ("workbook", "course"))
        if bad:
            wrong[path.name] = bad
    assert not wrong, f"methods importing the machinery or the course: {wrong}"


def test_the_direction_check_can_fail():
    source = "from . import data\nfrom .workbook import ledger\n\ndef f():\n    from .course import grade\n"
    assert imports(source, "rgo.design") == {"rgo.data", "rgo.workbook.ledger", "rgo.course.grade"}
    assert imports("from .. import design\nfrom . import figures\n", "rgo.workbook.book") == \
        {"rgo.design", "rgo.workbook.figures"}


def test_every_import_of_an_rgo_module_names_one_that_exists():
    """After a move, a stale ``from .x import y`` or ``rgo.x`` import fails here, not in a notebook a user runs."""
    import importlib
    modules = {_module_name(p) for p in RGO.rglob("*.py")}
    missing = []
    for path in sorted(RGO.rglob("*.py")):
        for name in imports(path.read_text(encoding="utf-8"), _module_name(path), path.name == "__init__.py"):
            if name in modules:
                continue
            owner, _, member = name.rpartition(".")
            if owner in modules and hasattr(importlib.import_module(owner), member):
                continue
            missing.append(f"{path.relative_to(ROOT)}: {name}")
    assert not missing, "imports of nothing: " + ", ".join(missing)


def _rgo_modules():
    return [k for k in sys.modules if k == "rgo" or k.startswith("rgo.")]


def test_import_rgo_opens_onto_the_methods():
    """``import rgo`` names the methods, and its methods, build machinery and course are reached from it by
    attribute. In this process, with every rgo module imported afresh (the libraries they import stay loaded: a
    process of its own cost 3.8 s, nearly all of it python-control's import; ``python -m rgo`` gets one, below),
    and the session's rgo modules put back after, so that no other test meets a second copy of a class."""
    import importlib
    saved = {k: sys.modules.pop(k) for k in _rgo_modules()}
    try:
        rgo = importlib.import_module("rgo")
        assert rgo is not saved["rgo"] and _rgo_modules() == ["rgo"], "rgo's modules were not imported afresh"
        assert sorted(rgo.__all__) == sorted(["data", "mechanics", "motor", "driver", "pendulum", "ident", "design",
                                              "robust", "rst", "sim", "sampling", "poly", "checks"])
        g = rgo.design.diophantine([1, -0.5], [0, 1], [1, -0.2])[1]
        assert [round(float(x), 12) for x in g] == [0.3]     # (1 - 0.5 z^-1) 1 + z^-1 0.3 = 1 - 0.2 z^-1
        assert (rgo.workbook.ledger.__name__, rgo.course.grade.__name__) == ("rgo.workbook.ledger", "rgo.course.grade")
        assert rgo.design is not saved["rgo.design"]
    finally:
        for k in _rgo_modules():
            del sys.modules[k]
        sys.modules.update(saved)


def test_the_command_line_is_python_m_rgo():
    """``python -m rgo`` itself, in a process of its own: it lists the commands and runs one."""
    r = subprocess.run([sys.executable, "-m", "rgo"], capture_output=True, text=True)
    assert "usage: python -m rgo <command>" in r.stdout + r.stderr and "runner" in r.stdout + r.stderr
    r = subprocess.run([sys.executable, "-m", "rgo", "runner", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "python -m rgo runner" in r.stdout, r.stderr


@pytest.mark.parametrize("command", ["runner", "ledger", "report", "exercises", "course", "book", "lite", "data",
                                     "bench", "parameters", "mutation"])
def test_one_command_line_runs_every_command(command, capsys):
    """Each command answers ``--help`` under its own name, through the command line's dispatch (rgo.__main__.main,
    in this process: a process each cost 0.7 s)."""
    from rgo.__main__ import main
    try:
        status = main([command, "--help"])
    except SystemExit as exc:                # argparse's --help
        status = exc.code
    out = capsys.readouterr().out
    assert status in (0, None) and f"python -m rgo {command}" in out, out


#: the thesis's numbers the issue named, each with its one home in rgo.data (data/thesis/design_inputs.csv): Ts and
#: the §6.8 roots of T
ONE_HOME = {0.04: "the sampling time (rgo.data.TS)", 0.86: "a §6.8 root (rgo.data.closed_loop_roots)",
            0.77: "a §6.8 root (rgo.data.closed_loop_roots)"}
#: literals equal to one of them that are another fact: the slower dominant pair (0.92, 0.86) the workbook sets beside
#: §6.8's T for Figs 6.3-6.4
OTHER_FACTS = {("rgo/design.py", 0.86)}


def typed_numbers(source):
    """The float literals of ``source``'s code, with their lines: docstrings and comments are not code (their
    examples are checked as doctests), so a number written there is not a second home."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Constant) and isinstance(node.value, float):
            found.append((node.value, node.lineno))
    return found


def test_the_thesis_numbers_named_have_one_home_in_rgo_data():
    typed = []
    for path in sorted(RGO.rglob("*.py")):
        rel = path.relative_to(ROOT).as_posix()
        if rel == "rgo/data.py":
            continue
        for value, line in typed_numbers(path.read_text(encoding="utf-8")):
            if value in ONE_HOME and (rel, value) not in OTHER_FACTS:
                typed.append(f"{rel}:{line} types {value} ({ONE_HOME[value]})")
    assert not typed, "thesis numbers typed outside rgo.data:\n" + "\n".join(typed)


def test_the_one_home_check_can_fail():
    assert typed_numbers('"""0.86 in a docstring"""\nTS = 0.04  # 0.77\n') == [(0.04, 2)]


def private_uses(source):
    """The private names (one leading underscore, not a dunder) that ``source`` reaches into: ``mod._helper``
    attributes and ``from mod import _helper``, with their lines. IPython magics are left out before parsing."""
    code = "\n".join("" if line.lstrip().startswith(("%", "!")) else line for line in source.splitlines())
    found = []
    for node in ast.walk(ast.parse(code)):
        names = [node.attr] if isinstance(node, ast.Attribute) else \
            [a.name for a in node.names] if isinstance(node, ast.ImportFrom) else []
        found += [(n, node.lineno) for n in names if n.startswith("_") and not n.startswith("__")]
    return sorted(found, key=lambda u: u[1])


def test_notebooks_call_no_private_function():
    import nbformat
    paths = sorted((ROOT / "notebooks").glob("*.ipynb")) + sorted((ROOT / "notebooks" / "exercises").glob("*.ipynb"))
    assert len(paths) >= 17
    used = []
    for path in paths:
        for i, cell in enumerate(nbformat.read(path, as_version=4).cells):
            if cell.cell_type == "code":
                used += [f"{path.name} cell {i} line {line}: {name}" for name, line in private_uses(cell.source)]
    assert not used, "notebooks reaching into private names:\n" + "\n".join(used)


def test_the_private_use_check_can_fail():
    assert (private_uses("%matplotlib inline\nx = robust._freq(1)\nfrom rgo.design import _poly\ny = a.__name__")
            == [("_freq", 2), ("_poly", 3)])


def test_make_bench_times_the_make_targets_of_this_working_tree():
    """make bench runs make -j2 figures, make html, make test and make check where the Makefile is (it ran them in
    rgo/ once the module had moved into rgo/workbook/, and failed: "No rule to make target 'figures'")."""
    from rgo.workbook import bench
    assert bench.REPO == Path(__file__).resolve().parent.parent
    assert "\nfigures:" in (bench.REPO / "Makefile").read_text(encoding="utf-8")


def test_the_workbook_says_how_to_cite_it_and_the_thesis():
    """LICENSE is the BSD 3-Clause text; CITATION.cff is valid CFF 1.2 (the keys GitHub's citation reader needs)
    and carries the thesis, with its institution and year, as its reference."""
    import yaml
    licence = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert licence.startswith("BSD 3-Clause License") and "Neither the name of the copyright holder" in licence
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    assert cff["cff-version"] == "1.2.0" and cff["license"] == "BSD-3-Clause"
    assert {"message", "title", "authors"} <= set(cff) and all("name" in a for a in cff["authors"])
    thesis = [r for r in cff["references"] if r["type"] == "thesis"]
    assert len(thesis) == 1 and thesis[0]["year"] == 1997 and thesis[0]["institution"]["name"] == "University of Salford"
    assert thesis[0]["title"].lower().startswith("design and implementation of a control system for a powered")


def test_make_figures_starts_the_longest_runs_first_on_an_empty_build(tmp_path):
    """On a fresh clone's empty build, ``make figures`` runs the notebooks that take longest first (the Makefile's
    LONGEST, as make bench measured them), so that make -j2 does not end with one core waiting on a long run started
    last; the second run of Chapter 8 comes last. A dry run (``make -n``) on an empty build folder says the order."""
    out = subprocess.run(["make", "-n", "figures", f"BUILD={tmp_path / 'build'}"], cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout
    runs = [line.split(" runner run ")[1].split()[1] for line in out.splitlines() if " runner run " in line]
    names = [Path(r).stem for r in runs]
    longest = ["05b_orthosis_identification", "07b_closed_loop_replay", "07a_robustness", "06_pole_placement",
               "04b_pi_gains"]
    chapters = sorted(p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]*.ipynb"))
    assert names[:5] == longest and names[-1] == "08_your_recording-exchanger"
    assert sorted(names[:-1]) == chapters, "every chapter runs once, the second run of Chapter 8 besides"
    assert not (tmp_path / "build").exists(), "a dry run built nothing"


#: words that speak to a maintainer (the build, its tools, its tests), not to a student reading a page of the book
MAINTAINER_WORDS = ("nbclient", "papermill", "make figures", "make test", "make html", "make check", "pytest",
                    "mutmut", "jupytext", "build/ledger", "RGO_BUILD")


def test_no_word_meant_for_a_maintainer_on_a_students_page():
    """The book's front page and every chapter's and assignment's prose (their Markdown cells) speak to the
    reader: no build command, build path or test tool in them (README.md and the maintainers' pages say those)."""
    import nbformat
    pages = {"rgo/workbook/book_src/index.md": (ROOT / "rgo" / "workbook" / "book_src" / "index.md").read_text()}
    for nb_path in sorted(ROOT.glob("notebooks/*.ipynb")) + sorted(ROOT.glob("notebooks/exercises/*.ipynb")):
        nb = nbformat.read(nb_path, as_version=4)
        pages[str(nb_path.relative_to(ROOT))] = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    found = [f"{name}: {w!r}" for name, text in pages.items() for w in MAINTAINER_WORDS if w in text]
    assert not found, "maintainers' words on students' pages:\n" + "\n".join(found)


def test_every_chapter_says_near_its_top_what_a_reader_may_change():
    """A chapter's opening cell names its parameters cell and every parameter in it (the folder it writes to
    aside), or says it has nothing to change; the names are the shipped parameters (rgo/workbook/parameters.json)."""
    import json

    import nbformat
    shipped = json.loads((ROOT / "rgo" / "workbook" / "parameters.json").read_text())
    missing = []
    for nb_path in sorted(ROOT.glob("notebooks/[0-9][0-9]*.ipynb")):
        top = nbformat.read(nb_path, as_version=4).cells[0].source
        names = [p["name"] for p in shipped[nb_path.stem] if p["name"] != "output_dir"]
        if "parameters cell" not in top or (not names and "Nothing here is a setting" not in top):
            missing.append(f"{nb_path.name}: no word of its parameters cell at the top")
        missing += [f"{nb_path.name}: `{n}` not named at the top" for n in names if f"`{n}`" not in top]
    assert not missing, "\n".join(missing)
