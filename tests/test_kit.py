"""The course kit: assignments of several graded parts in nbgrader's format, graders that reject typical wrong
answers, student versions without solutions, the book index."""
import ast
import copy
import functools
import re

import nbformat
import numpy as np
import pytest
from conftest import NOTEBOOK_DIR, solution_answers, variant_line

from rgo import data, design, robust
from rgo.course import explore, grade, grading, release
from rgo.workbook import book

EXERCISES = release.assignments(NOTEBOOK_DIR / "exercises")
A_EX, B_EX = np.array([1, -1.065, 0.0833]), np.array([0, 1, -0.1])


def _nbg(cell):
    return cell.metadata.get("nbgrader", {})


def test_every_exercise_but_the_explorer_is_a_graded_assignment():
    names = {p.stem for p in (NOTEBOOK_DIR / "exercises").glob("*.ipynb")}
    assert {p.stem for p in EXERCISES} == names - {"06d_explorer"} == set(grade.ASSIGNMENTS)
    assert 6 <= len(EXERCISES) <= 8


@pytest.mark.parametrize("path", EXERCISES, ids=[p.stem for p in EXERCISES])
def test_each_assignment_has_graded_parts_in_nbgraders_format(path):
    nb, a = nbformat.read(path, as_version=4), grade.ASSIGNMENTS[path.stem]
    assert len(a.parts) >= 3
    ids = [_nbg(c).get("grade_id") for c in nb.cells]
    assert all(ids) and len(set(ids)) == len(ids), "every cell needs a unique nbgrader grade_id"
    assert release.points(nb) == {f"test-{k}": p.points for k, p in a.parts.items()}, \
        "the test cells' points must be rgo.course.grade.ASSIGNMENTS's"
    for k, part in a.parts.items():
        i = ids.index(f"answer-{k}")
        task, answer, test = nb.cells[i - 1], nb.cells[i], nb.cells[i + 1]
        assert _nbg(task)["locked"] and task.cell_type == "markdown" and f"*{part.points} point" in task.source
        assert _nbg(answer)["solution"] and not _nbg(answer)["locked"]
        assert f"answer_{k} = None" in answer.source and "### BEGIN SOLUTION" in answer.source
        assert _nbg(test)["grade"] and _nbg(test)["locked"] and _nbg(test)["grade_id"] == f"test-{k}"
        assert f'grade.check("{path.stem}", "{k}", answer_{k}' in test.source
        assert "### BEGIN HIDDEN TESTS\nassert feedback.ok" in test.source
    for c in nb.cells:
        if not _nbg(c)["solution"]:
            assert _nbg(c)["locked"], f"{_nbg(c)['grade_id']}: every cell but the answers is locked"


@pytest.mark.parametrize("path", EXERCISES, ids=[p.stem for p in EXERCISES])
def test_the_notebooks_variant_is_the_graders_and_its_choices_are_listed(path, monkeypatch):
    """The setup cell draws the variant of the id in the student cell (the standard one without an id)."""
    monkeypatch.delenv("JUPYTERHUB_USER", raising=False)
    monkeypatch.delenv(grade.STUDENT_ENV, raising=False)
    nb, a = nbformat.read(path, as_version=4), grade.ASSIGNMENTS[path.stem]
    _, node = variant_line(nb)
    assert ast.unparse(node) == f"variant = grade.variant('{path.stem}', student_id)"
    student = next(c for c in nb.cells if _nbg(c)["grade_id"] == "student")
    assert _nbg(student)["solution"] and "student_id = None" in student.source
    value = compile(ast.Expression(node.value), "setup", "eval")
    assert eval(value, {"grade": grade, "student_id": None}) == a.variant
    assert eval(value, {"grade": grade, "student_id": "s1"}) == a.draw(np.random.default_rng(grading.seed(path.stem, "s1")))
    for k, part in a.parts.items():
        if part.options:
            task = next(c.source for c in nb.cells if _nbg(c)["grade_id"] == f"task-{k}")
            assert all(f"`{o!r}`: {text}" in task for o, text in part.options.items()), f"{k}: options not listed"


def test_student_versions_have_no_solutions(tmp_path):
    written = release.write_student_versions(NOTEBOOK_DIR / "exercises", tmp_path)
    assert len(written) == len(list((NOTEBOOK_DIR / "exercises").glob("*.ipynb")))
    for src, out in zip(sorted((NOTEBOOK_DIR / "exercises").glob("*.ipynb")), written):
        full, student = nbformat.read(src, as_version=4), nbformat.read(out, as_version=4)
        assert len(full.cells) == len(student.cells)
        for f, s in zip(full.cells, student.cells):
            if _nbg(f).get("solution"):
                solution = f.source.split("### BEGIN SOLUTION")[1].split("### END SOLUTION")[0].strip()
                assert (not solution or solution not in s.source) and s.source.endswith(release.CODE_STUB["python"])
                assert s.source.startswith(f.source.split("### BEGIN SOLUTION")[0])
            assert "BEGIN SOLUTION" not in s.source and "HIDDEN TESTS" not in s.source and not s.get("outputs")
        assert any("grade." in c.source for c in student.cells) or "explorer" in out.name


def test_the_parts_build_on_the_checks_not_on_printing():
    assert "no answer yet" in str(grade.check("06b_closed_loop_poles", "a", None))
    fb = grade.check("06b_closed_loop_poles", "c", 1.0)
    assert not fb.ok and "answer part (b) first" in str(fb)
    with pytest.raises(KeyError, match="no part 'z'"):
        grade.check("06b_closed_loop_poles", "z", 1)
    with pytest.raises(KeyError, match="no variant setting Kq"):
        grade.check("04_drive_discretisation", "a", None, Kq=3)
    fb = grade.check("06b_closed_loop_poles", "d", "up")          # said, not raised: Run All goes on
    assert not fb.ok and "one of 'falls', 'same', 'up-10', 'up-30', 'up-more'" in str(fb)


@pytest.mark.parametrize("roots, says", [
    ([0.5, 0.4, 0.3, 0.2, 1.5], "z = 1.5 (|z| = 1.5), on or outside the unit circle"),
    ([0.5, 0.4, 0.3, 0.6 + 0.9j, 0.6 - 0.9j], "z = 0.6 + 0.9j (|z| = 1.08), on or outside the unit circle"),
    ([0.5, 0.4, 0.3, 0.2 + 0.1j, 0.5], "do not come in conjugate pairs"),
    ([0.5, 0.4, 0.3, 0.2, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1], "gave 11 roots and this plant takes at most 9"),
])
def test_part_c_says_why_part_bs_roots_cannot_be_designed_for_and_never_raises(roots, says):
    """Seen in the live book (issue 33): with part (b)'s roots invalid, part (c)'s check cell raised a ValueError whose
    message suggested allow_unstable=True, and Run All stopped before (d) and the total."""
    fb = grade.check("06b_closed_loop_poles", "c", 1.0, roots=roots)
    assert not fb.ok and says in str(fb) and "correct part (b) first" in str(fb), str(fb)
    assert "allow_unstable" not in str(fb)
    variant = dict(grade.ASSIGNMENTS["06b_closed_loop_poles"].variant)
    assert "c 0/2" in grade.total("06b_closed_loop_poles", {"variant": variant, "answer_b": roots, "answer_c": 1.0})



def test_part_c_grades_valid_roots_against_a_sylvester_solve_of_its_own():
    """The same part with valid roots: graded against A F + B G = T solved here from the Sylvester matrix by numpy."""
    import numpy as np

    from rgo.course.grading import design_plant
    roots = [0.5, 0.4, 0.3, 0.2 + 0.1j, 0.2 - 0.1j]
    Ai, B, _ = design_plant(1)
    na, nb = len(Ai) - 1, len(B) - 1
    T = np.real(np.poly(roots))                                 # ascending in z^-1: the roots' monic polynomial
    n = na + nb - 1                                              # unknowns f1..f_{nb-1}, g0..g_{na-1}; rows z^-1..z^-n
    M = np.zeros((n, n))
    for j in range(nb - 1):                                      # f_{j+1} multiplies A shifted by j + 1
        M[j:j + na + 1, j] = Ai
    for j in range(na):                                          # g_j multiplies B shifted by j
        M[j:j + nb, nb - 1 + j] = B[1:]
    rhs = np.pad(T, (0, n + 1 - len(T)))[1:] - np.pad(Ai, (0, n + 1 - len(Ai)))[1:]
    g = np.linalg.solve(M, rhs)[nb - 1:]
    assert grade.check("06b_closed_loop_poles", "c", float(np.sqrt(np.sum(g ** 2))), roots=roots).ok
    assert not grade.check("06b_closed_loop_poles", "c", 1.1 * float(np.sqrt(np.sum(g ** 2))), roots=roots).ok


def test_numeric_grader_says_where_and_which_way_without_the_value():
    fb = grade.numeric([1.0, 2.5, 3.0], [1.0, 2.0, 3.0], name="(x)", what="the vector")
    assert not fb.ok and "entry [1] is too large" in str(fb) and "2.0" not in str(fb)
    assert grade.numeric([2, 1], [1, 2], name="(x)", unordered=True).ok
    assert "2 number(s) given, 3 expected" in str(grade.numeric([1, 2], [1, 2, 3], name="(x)"))
    with pytest.raises(grade.AnswerError, match="finite"):
        grade.numeric([np.nan], [1.0], name="(x)")


def test_the_thesis_answers_are_not_the_assignments():
    """A variant's solution cannot be copied from the chapter notebook: the thesis's printed answer fails."""
    assert not grade.check("06b_closed_loop_poles", "b", grade.THESIS_ROOTS).ok
    assert not grade.check("05_arx_structure", "b", data.orthosis_model(1)).ok
    A1, B1 = data.orthosis_model(1)
    Ai = design.with_integrator(A1)
    assert not grade.check("06a_sylvester_by_hand", "d",
                           design.diophantine(Ai, B1, design.poly_from_roots(grade.THESIS_ROOTS))).ok
    thesis = robust.thesis_design()[3]
    assert not grade.check("06c_youla_order", "b", [design.l2_norm(thesis[f"np{k}"][1]) for k in range(5)]).ok


def test_unanswered_exercise_says_so():
    fb = grade.arx_structure(None)
    assert not fb.ok and "no answer yet" in str(fb)


@pytest.mark.parametrize("grader, wrong, says", [
    (lambda a: grade.arx_structure(a), (1, 1, 1), "validation loss"),
    (lambda a: grade.arx_structure(a), (6, 6, 2), "more parameters"),
    (lambda a: grade.sylvester_matrix(a, A_EX, B_EX), design.sylvester(A_EX, B_EX).T, "column"),
    (lambda a: grade.sylvester_matrix(a, A_EX, B_EX), np.eye(2), "count the unknowns"),
    (lambda a: grade.pole_choice(a), [0.98, 0.97, 0.5, 0.9 + 0.05j, 0.9 - 0.05j], "bandwidth outside"),
    (lambda a: grade.pole_choice(a), [1.1, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j], "unit circle"),
    (lambda a: grade.youla_norms(a), [4.517] * 4, "P has not been optimised"),
    (lambda a: grade.check("07a_model_mismatch", "b", a), {1: True, 2: True, 3: True, 5: True}, "entry [0]"),
    (lambda a: grade.check("07b_realtime_replay", "a", a), {"min": 1.0, "np3": 2.0, "np6": 3.0}, "the total variations"),
    (lambda a: grade.check("04_drive_discretisation", "c", a), [-1.0, -2.0, -3.0], "the poles"),
    (lambda a: grade.check("07a_model_mismatch", "d", a), "D", "nothing changed"),
])
def test_every_grader_rejects_a_typical_wrong_answer(grader, wrong, says):
    fb = grader(wrong)
    assert not fb.ok and says in str(fb), str(fb)
    with pytest.raises(AssertionError):
        fb.require()
    assert "hint" in str(fb) or fb.hint == ""


def test_a_grader_function_refuses_an_ungradable_answer_by_raising_but_check_says_it():
    """The public graders (for teachers' own notebooks) raise AnswerError; the check cells' grade.check turns it
    into feedback that names what the part expects, so Run All goes on."""
    with pytest.raises(grade.AnswerError, match="tuple"):
        grade.arx_structure("four, four, two")
    fb = grade.check("07a_model_mismatch", "b", [True, False])
    assert not fb.ok and "cannot be graded" in str(fb) and "dict" in str(fb) and "the part asks for" in str(fb)
    assert "keys" in str(grade.check("07a_model_mismatch", "a", {1: True}))


ROOTS_CHAPTER_6 = [[0.72, 0], [0.7, 0], [-0.5, 0], [0.5, 0.3], [0.5, -0.3]]     # the parameters cells' format
ODD_ANSWERS = [None, "rise", "falls ", 3, 2.5, -1, True, float("nan"), [], [None], (1, 2, 3), [1, 2], [[1, 2, 3]],
               [[0.5, "a"]], {"gain": "falls"}, {"x": 1}, "[0.7, 0.6]", object(), np.array(0.5),
               ROOTS_CHAPTER_6, np.array(ROOTS_CHAPTER_6), [0.72, 0.7, -0.5, 0.5 + 0.3j, 0.5 - 0.3j],
               [[0.72, 0], 0.7, -0.5, [0.5, 0.3], 0.5 - 0.3j]]


@pytest.mark.parametrize("assignment, part", [(a, p) for a, spec in grade.ASSIGNMENTS.items() for p in spec.parts])
def test_no_answer_crashes_a_check(assignment, part):
    """Every part, typed every root format the chapters use and a wrong type of every kind, answers with feedback;
    nothing raises (a check cell that raised would stop a student's Run All)."""
    for answer in ODD_ANSWERS:
        fb = grade.check(assignment, part, answer)
        assert isinstance(fb, grade.Feedback) and str(fb).startswith(f"{assignment} ({part}): "), (answer, str(fb))
        if not fb.ok:
            assert fb.wrong, f"{assignment} ({part}) with {answer!r}: not yet, and no reason given"


def test_every_root_format_reads_the_same_roots():
    want = np.array([0.72, 0.7, -0.5, 0.5 + 0.3j, 0.5 - 0.3j])
    for answer in ODD_ANSWERS[-4:]:
        assert np.allclose(grade.as_roots(answer), want)
    fb = [str(grade.check("06b_closed_loop_poles", "b", a)) for a in ODD_ANSWERS[-4:]]
    assert len(set(fb)) == 1, "the four formats of the same roots are graded differently"
    carried = [str(grade.check("06b_closed_loop_poles", "c", 1.0, roots=a)) for a in ODD_ANSWERS[-4:]]
    assert len(set(carried)) == 1 and "cannot be read" not in carried[0]
    assert "cannot be read" in str(grade.check("06b_closed_loop_poles", "c", 1.0, roots="0.7, 0.6"))


def test_the_guide_counts_every_part():
    g = grade.guide()
    assert len(g) == sum(len(a.parts) for a in grade.ASSIGNMENTS.values())
    assert g.groupby("assignment").points.sum().to_dict() == {n: a.points for n, a in grade.ASSIGNMENTS.items()}


def test_book_index_lists_everything_in_order():
    """The checked-in index (rgo/workbook/book_src/index.md): the chapters by a glob, in file order, and every
    assignment by name, so that an assignment added to notebooks/exercises/ and not to the index fails here."""
    from conftest import NOTEBOOK_DIR
    kit = book.chapters(NOTEBOOK_DIR / "exercises")
    index = (book.BOOK_SRC / "index.md").read_text(encoding="utf-8")
    entries = [ln for ln in index.splitlines() if ln.startswith(("chapters/", "exercises/")) or ln in
               ("teachers", "reproducing", "ledger", "gallery", "api")]
    assert entries == (["chapters/*", "teachers"]
                       + [f"exercises/{c['stem']}" for c in kit if "explorer" not in c["stem"]]
                       + ["exercises/06d_explorer", "reproducing", "ledger", "gallery", "api"])
    assert ":glob:" in index.split("chapters/*")[0].rsplit("```{toctree}", 1)[1]
    assert "University of Salford" in index and "1997" in index and book.REFERENCE in index


def test_book_api_page_documents_what_users_call_and_not_the_build_tools():
    """Every method module and every course module is documented; of the machinery, only what a notebook calls."""
    from rgo.workbook import REPO as ROOT  # the repository's own files (not a mutation run's copy)
    users = {f"rgo.{p.stem}" for p in (ROOT / "rgo").glob("*.py") if not p.stem.startswith("_")}
    users |= {f"rgo.course.{p.stem}" for p in (ROOT / "rgo" / "course").glob("*.py") if not p.stem.startswith("_")}
    users |= {"rgo.workbook.notebook", "rgo.workbook.figures", "rgo.workbook.ledger"}
    assert users == set(book.API_MODULES)
    page = book._api_page()
    assert "automodule:: rgo.design" in page
    for tool in ("runner", "report", "book", "lite", "bench", "synthetic"):
        assert f"rgo.workbook.{tool}" not in page, f"the API reference documents the build tool {tool}"


def test_the_readme_carries_the_guides_table_and_how_to():
    from rgo.workbook import REPO as ROOT
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    for row in release.guide_rows() + release.guide_goals():
        assert row in readme, f"README.md's teacher's guide lacks the line {row!r} (rgo.course.release.guide_rows/_goals)"
    guide = release.guide_markdown()
    assert "nbgrader autograde" in guide and "make exercises" in guide
    for a in grade.ASSIGNMENTS.values():
        assert f"## {a.title}" in guide and all(g in guide for g in a.goals)


def test_a_teachers_course_keeps_its_edited_sources(tmp_path, capsys):
    """`make course COURSE=dir` twice: a variant the teacher edited in source/ survives; --replace brings the
    workbook's version back."""
    src = NOTEBOOK_DIR / "exercises"
    names = release.setup(tmp_path, src)
    mine = tmp_path / "source" / "06b_closed_loop_poles" / "06b_closed_loop_poles.ipynb"
    edited = mine.read_text().replace('grade.variant(\\"06b_closed_loop_poles\\", student_id)',    # in the JSON
                                      '{\\"bandwidth_Hz\\": [0.6, 0.8], \\"settling_s\\": 1.5}', 1)
    assert edited != mine.read_text()
    mine.write_text(edited)
    assert release.setup(tmp_path, src) == names and mine.read_text() == edited
    assert "kept your source/06b_closed_loop_poles" in capsys.readouterr().out
    release.setup(tmp_path, src, replace=["06b_closed_loop_poles"])
    assert mine.read_text() == (src / mine.name).read_text()


@pytest.mark.parametrize("path", EXERCISES, ids=[p.stem for p in EXERCISES])
def test_each_assignment_ends_with_the_students_total(path):
    nb, a = nbformat.read(path, as_version=4), grade.ASSIGNMENTS[path.stem]
    assert nb.cells[-1].source == f'print(grade.total("{path.stem}", globals()))' and _nbg(nb.cells[-1])["locked"]
    ns = {"variant": a.variant}
    assert grade.total(path.stem, ns).startswith(f"{path.stem}: 0 of {a.points} points")
    for k, part in a.parts.items():           # a right choice counts its points, and only those
        right = [o for o in (part.options or {}) if grade.check(path.stem, k, o, **a.variant).ok]
        if right:                             # (a part answered by one option; 06c (d) takes a dict of them)
            assert f"{part.points} of {a.points} points" in grade.total(path.stem, {**ns, f"answer_{k}": right[0]})


# ---------------------------------------------------------------- checks that teach and cannot be gamed
#: the ids whose variants the tests below look at, besides the standard variant
SOME_STUDENTS = ("s0001", "s0002", "alice")


def _variants(name):
    return [grade.ASSIGNMENTS[name].variant] + [grade.variant(name, s) for s in SOME_STUDENTS]


def _plain(v):
    """A value as a student would type it: arrays as lists, numpy scalars as Python numbers."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return type(v)(_plain(x) for x in v)
    return v


def _candidates(value):
    """A helper's output and the pieces of it a student could hand in: itself, its items, its dict's values, and
    every pair of them."""
    import itertools
    out = [value]
    items = list(value.values()) if isinstance(value, dict) else list(value) if isinstance(value, (list, tuple)) else []
    out += items + ([items] if isinstance(value, dict) else [])
    if len(items) <= 8:
        out += [pair for pair in itertools.permutations(items, 2)]
    return [_plain(v) for v in out]


def _harvest(name, variant, given):
    """What every public function of rgo.course.grade and rgo.course.grading returns when a student calls it with nothing, with a setting of the
    variant, one of rgo.course.grade's own values (the §6.8 roots, ...) or an answer they already have (``given``), alone,
    after the assignment's name, or with the whole variant as keywords."""
    import inspect
    values = [v for m in (grade, grading) for k, v in vars(m).items()
              if not k.startswith("_") and isinstance(v, (list, tuple))]
    pool = [*variant.values(), *values, *given]
    found = []
    for attr, f in [(a, getattr(m, a)) for m in (grade, grading) for a in dir(m)]:
        if attr.startswith("_") or not callable(f) or inspect.isclass(f) or attr in ("check", "total") \
                or not getattr(f, "__module__", "").startswith("rgo.") \
                or "__mutmut_" in attr:        # not a name imported from elsewhere, nor make mutation's copies
            continue
        calls = [(), *[(v,) for v in pool], *[(name, v) for v in pool]]
        for args in calls:
            for kwargs in ({}, variant):
                try:
                    value = f(*args, **kwargs)
                except (ValueError, TypeError, KeyError):   # refused by name (an unknown name: KeyError): nothing
                    continue
                if isinstance(value, (grade.Feedback, type(None))) or any(_echo(value, g) for g in args):
                    continue
                found += [c for c in _candidates(value) if not any(_same(c, g) for g in args)]
    return found


def _leaves(v):
    """The numbers and strings in a nested value, sorted: what it holds, whatever its shape and order."""
    if isinstance(v, dict):
        v = list(v.values())
    if isinstance(v, (list, tuple, np.ndarray)):
        return sorted((x for e in v for x in _leaves(e)), key=repr)
    return [repr(complex(v)) if isinstance(v, (int, float, complex, np.number)) and not isinstance(v, bool) else repr(v)]


def _echo(value, arg):
    """Whether a helper handed back what it was given, reshaped or reordered (a hashable copy of the variant's
    controllers, an answer flattened): a student who has the argument has that already."""
    return _leaves(value) == _leaves(arg)


def _same(a, b):
    """Whether a helper merely handed back what it was given (as_roots of an answer is that answer)."""
    if isinstance(a, str) or isinstance(b, str):
        return isinstance(a, str) and isinstance(b, str) and a == b
    try:
        x, y = np.asarray(a, dtype=complex), np.asarray(b, dtype=complex)
        return x.shape == y.shape and bool(np.allclose(x, y))
    except (TypeError, ValueError):
        return False


@pytest.mark.parametrize("name", list(grade.ASSIGNMENTS))
def test_no_part_is_answered_by_a_graders_helper(name):
    """Call every public function of rgo.course.grade every way a student might and hand in what it returns, and its
    pieces, to every part: none is right. The parts' answers come from the chapters' tools, not the grader's."""
    a = grade.ASSIGNMENTS[name]
    given = list(solution_answers(NOTEBOOK_DIR / "exercises" / f"{name}.ipynb").values())
    for variant in _variants(name)[:1]:
        found = _harvest(name, variant, given) + _candidates(dict(variant))
        assert found, "the harvest must find something to hand in"
        for k, part in a.parts.items():
            extra = {"roots": THESIS} if part.carries else {}
            for answer in found:
                fb = grade.check(name, k, answer, **extra, **variant)
                assert not fb.ok, f"{name} ({k}) is answered by a helper's output {answer!r}"


@pytest.mark.parametrize("path", EXERCISES, ids=[p.stem for p in EXERCISES])
def test_solutions_and_tasks_use_no_grader_helper(path):
    """The solutions and the task texts use the chapters' tools; of rgo.course.grade only the check, the total, the
    variant and the data (the recordings and the §6.8 roots, and ``placeable``, which of those roots a teacher's
    plant takes) appear, so that nothing a student imports from the grader answers a part. No hint points at a
    grader's helper either."""
    import re
    allowed = {"check", "total", "variant", "exercise_data", "THESIS_ROOTS", "TRENDS", "placeable"}
    nb = nbformat.read(path, as_version=4)
    for c in nb.cells:
        used = set(re.findall(r"\bgrade\.(\w+)", c.source))
        assert used <= allowed, f"{_nbg(c)['grade_id']} uses rgo.course.grade's {sorted(used - allowed)}"
    for k in grade.ASSIGNMENTS[path.stem].parts:
        for answer in ODD_ANSWERS:
            fb = grade.check(path.stem, k, answer)
            assert "grade." not in fb.hint and "step_metrics" not in fb.hint, (k, fb.hint)


THESIS = [0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j]


@pytest.mark.parametrize("name", list(grade.ASSIGNMENTS))
def test_every_wrong_choice_gets_a_hint_and_guessing_does_not_pay(name):
    """A multiple-choice part has at least four options (or asks for a ranking of three or more); each wrong one
    gets a hint; exactly one is right, in every variant looked at."""
    a = grade.ASSIGNMENTS[name]
    for variant in _variants(name):
        for k, part in a.parts.items():
            if part.kind == "ranking":
                assert len(variant["orders"]) >= 3, (name, k, variant)
                continue
            if part.kind != "choice":
                continue
            options = part.options or {e: None for e in variant["others"]}
            assert len(options) >= 4, f"{name} ({k}): {len(options)} options: guessing pays"
            if k == "d" and name == "06c_youla_order":        # three trends at once, one dict
                continue
            verdicts = {o: grade.check(name, k, o, **variant) for o in options}
            assert sum(fb.ok for fb in verdicts.values()) == 1, (name, k, variant)
            assert all(fb.hint for fb in verdicts.values() if not fb.ok), (name, k)


def _paragraphs(md):
    return [p.strip() for p in md.split("\n\n") if p.strip()]


@pytest.mark.parametrize("path", EXERCISES, ids=[p.stem for p in EXERCISES])
def test_every_question_is_graded_or_marked_for_discussion(path):
    """In each part's task, the questions stand in one paragraph, the one the answer cell answers; any other
    question is in a paragraph marked *For discussion (not graded)*. Each numeric part states how it is checked."""
    nb = nbformat.read(path, as_version=4)
    a = grade.ASSIGNMENTS[path.stem]
    for k, part in a.parts.items():
        task = next(c.source for c in nb.cells if _nbg(c)["grade_id"] == f"task-{k}")
        asked = [p for p in _paragraphs(task) if "?" in p and not p.startswith("*For discussion (not graded):*")]
        assert len(asked) <= 1, f"({k}): questions in {len(asked)} paragraphs, only one is graded: {asked}"
        if part.kind == "numeric":
            assert "checked" in task, f"({k}): the task does not say how the answer is checked"


def test_the_course_command_says_what_it_did_to_release(tmp_path, monkeypatch, capsys):
    """Re-running `make course` regenerates release/ from source/: a release edited by hand is said to be replaced,
    a new one said to be released, the unchanged ones listed in one line (issue 33: it rewrote release/ silently)."""
    rel = tmp_path / "release"
    for name, text in (("a", "same"), ("b", "edited by hand")):
        (rel / name).mkdir(parents=True)
        (rel / name / f"{name}.ipynb").write_text(text)

    def generate_all(root):                      # what nbgrader writes: a unchanged, b from its source, c new
        (rel / "b" / "b.ipynb").write_text("from source")
        (rel / "c").mkdir()
        (rel / "c" / "c.ipynb").write_text("new")
        return {n: rel / n / f"{n}.ipynb" for n in "abc"}
    monkeypatch.setattr(release, "setup", lambda root, src, replace=False: ["a", "b", "c"])
    monkeypatch.setattr(release, "generate_all", generate_all)
    assert release.main([str(tmp_path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[:3] == ["rewrote release/b from source/b (it differed: an edit made in release/ is replaced)",
                       "released release/c from source/c", "release/ unchanged for a"], out
    assert out[3].startswith("3 assignments -> ")


def test_06b_a_checks_the_bandwidth_to_one_percent_and_the_settling_time_to_one_sample():
    """The loop of part (a) built here with python-control's feedback, its -3 dB point and 2 % settling time found
    here: an answer 0.5 % off is right, 3 % off is wrong (a tolerance widened to 10 % would let it through)."""
    import control
    from scipy.optimize import brentq

    from rgo import data, design
    A, B = data.orthosis_model(1)
    Ts = 0.04
    T = np.real(np.poly(grade.THESIS_ROOTS))
    Ai = np.convolve(A, [1, -1])
    F, G = design.diophantine(Ai, B, T)
    zinv = lambda num, den: control.tf(*(np.pad(np.asarray(p, float), (0, max(len(num), len(den)) - len(p)))
                                         for p in (num, den)), Ts)
    cl = (sum(T) / sum(B)) * control.feedback(zinv(B, A) * zinv([1.0], np.convolve(F, [1, -1])), zinv(G, [1.0]))
    mag = lambda w: float(np.abs(control.frequency_response(cl, [w]).complex.ravel()[0]))
    dc = mag(1e-9)
    w = np.linspace(1e-6, np.pi / Ts, 4000)
    k = next(i for i, x in enumerate(w) if mag(x) < dc / np.sqrt(2))
    bw = brentq(lambda x: mag(x) - dc / np.sqrt(2), w[k - 1], w[k], xtol=1e-12) / (2 * np.pi)
    t, y = control.step_response(cl, T=np.arange(400) * Ts)
    y = np.ravel(y)
    out = np.flatnonzero(np.abs(y - 1) > 0.02)
    settle = t[out[-1] + 1]
    assert grade.check("06b_closed_loop_poles", "a", (bw * 1.005, settle)).ok
    assert not grade.check("06b_closed_loop_poles", "a", (bw * 1.03, settle)).ok
    assert not grade.check("06b_closed_loop_poles", "a", (bw * 0.97, settle)).ok
    assert grade.check("06b_closed_loop_poles", "a", (bw, settle + 0.9 * Ts)).ok
    assert not grade.check("06b_closed_loop_poles", "a", (bw, settle + 1.5 * Ts)).ok


# ---------------------------------------------------------------- each part holds to what its task says
#: a task's stated relative tolerance ("each checked to 0.1 % of its value")
_STATED = re.compile(r"checked to ([0-9.e-]+) % of its value")


def _task_text(path, part):
    nb = nbformat.read(path, as_version=4)
    return " ".join(next(c.source for c in nb.cells if _nbg(c).get("grade_id") == f"task-{part}").split())


@functools.lru_cache(maxsize=None)
def _answers(path, student):
    return {k: _plain(v) for k, v in solution_answers(path, student).items()}


def _solution(path, student=None):
    """The solution's answers as plain Python (``conftest.solution_answers``, which asserts full marks), run once
    per notebook and student in this process; a deep copy each time, so a test cannot change another's."""
    return copy.deepcopy(_answers(path, student))


def _scaled(v, factor):
    """Every number of an answer times ``factor`` (booleans, strings and dict keys as they are)."""
    if isinstance(v, (bool, np.bool_, str)) or v is None:
        return v
    if isinstance(v, dict):
        return {k: _scaled(x, factor) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return type(v)(_scaled(x, factor) for x in v)
    return (np.asarray(v) * factor).tolist() if isinstance(v, np.ndarray) else v * factor


def _changed(v):
    """An exact answer changed in every entry: each boolean negated, each count one more."""
    if isinstance(v, dict):
        return {k: _changed(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return type(v)(_changed(x) for x in v)
    if isinstance(v, (bool, np.bool_)):
        return not v
    return v + 1 if isinstance(v, int) else v


@pytest.mark.parametrize("name", list(grade.ASSIGNMENTS))
def test_each_students_solution_scores_and_each_part_holds_to_the_tolerance_its_task_states(name):
    """For the standard variant and two students' own: the solution, run as the autograder runs it, scores every
    point (``solution_answers`` asserts it), and each part graded alone takes it. A part whose task states a
    relative tolerance takes the answer moved by half of it and refuses it moved by three times it; a part checked
    exactly refuses the answer with every entry changed (verdicts turned round, counts one more); a choice refuses
    every other option."""
    path, a = NOTEBOOK_DIR / "exercises" / f"{name}.ipynb", grade.ASSIGNMENTS[name]
    tasks = {k: _task_text(path, k) for k in a.parts}
    for student in (None, *SOME_STUDENTS[:2]):
        answers = _solution(path, student)
        variant = grade.variant(name, student)
        for k, part in a.parts.items():
            extra = {"roots": answers[part.carries]} if part.carries else {}

            def verdict(answer, k=k, extra=extra, variant=variant):
                return grade.check(name, k, answer, **extra, **variant)
            right = verdict(answers[k])
            assert right.ok, f"{name} ({k}) for {student}: the solution's answer is refused: {right}"
            stated = _STATED.search(tasks[k])
            if stated:
                rtol = float(stated.group(1)) / 100
                near, far = verdict(_scaled(answers[k], 1 + rtol / 2)), verdict(_scaled(answers[k], 1 + 3 * rtol))
                assert near.ok, f"{name} ({k}) for {student}: refused within half its stated {stated.group(1)} %"
                assert not far.ok and far.hint, f"{name} ({k}) for {student}: took three times its stated tolerance"
            elif "checked exactly" in tasks[k]:
                wrong = verdict(_changed(answers[k]))
                assert not wrong.ok and "entr" in str(wrong), f"{name} ({k}): took every entry changed"
            elif part.kind == "choice" and part.options:        # one option, or one for each of several things
                given = answers[k] if isinstance(answers[k], dict) else {None: answers[k]}
                for thing, right_option in given.items():
                    for o in set(part.options) - {right_option}:
                        other = o if thing is None else {**given, thing: o}
                        assert not verdict(other).ok, f"{name} ({k}) for {student}: took {other!r} too"


#: the Table 5.3 models a variant may design on, and the ids whose variants are drawn below
_MODELS = set(range(1, 6))
_MANY = [f"s{i:04d}" for i in range(300)]


@pytest.mark.parametrize("name", list(grade.ASSIGNMENTS))
def test_the_variants_drawn_for_many_students_vary_and_keep_their_shape(name):
    """300 students' variants: each has the standard variant's settings and their types, a model is one of Table
    5.3's five and every one of them is drawn, the models compared against are the other four, roots are inside
    the unit circle in conjugate pairs, and every setting takes at least two values over the class."""
    a = grade.ASSIGNMENTS[name]
    drawn = [grade.variant(name, s) for s in _MANY]
    assert grade.variant(name, _MANY[0]) == drawn[0], "the same id must draw the same variant"
    for v in drawn:
        assert set(v) == set(a.variant), f"{name}: a variant with settings {sorted(v)}"
        for key, value in v.items():
            assert type(value) is type(a.variant[key]) or {type(value), type(a.variant[key])} <= {int, float}, key
            if "roots" in key:
                z = np.array(value, dtype=complex)
                assert np.all(np.abs(z) < 1), f"{name}: {key} {value} not inside the unit circle"
                assert np.allclose(np.sort_complex(z), np.sort_complex(z.conj())), f"{name}: {key} not in pairs"
        model = next((v[k] for k in ("model", "design_model", "exp") if k in v), None)
        if "others" in v:
            assert set(v["others"]) == _MODELS - {model} and list(v["others"]) == sorted(v["others"])
    for key in a.variant:
        values = {repr(grading.hashable(v[key])) for v in drawn}
        assert len(values) >= 2, f"{name}: every student gets {key} = {values}"
    for key in ("model", "design_model"):
        if key in a.variant:
            assert {v[key] for v in drawn} == _MODELS, f"{name}: the models drawn are {sorted({v[key] for v in drawn})}"


@pytest.mark.parametrize("values, trend", [
    ([1, 2, 3], "rises"), ([3, 2, 1], "falls"), ([1, 3, 2], "rises-then-falls"), ([3, 1, 2], "falls-then-rises"),
    ([1, 3, 2, 4], "other"), ([2, 2, 2], "flat"), ([1, 2, 2, 3], "other"), ([1, 1 + 1e-9, 1 - 1e-9], "flat"),
    ([1, 1 + 1e-5, 1 + 2e-5], "rises"), ([-3, -2, -1], "rises"), ([5, 1, 1.5, 2, 2.5], "falls-then-rises"),
    ([1, 1, 2], "other"), ([2, 1, 1], "other"), ([3, 2, 1, 2, 1], "other"), ([1, 2, 1, 2], "other"),
    ([100, 100 + 1e-4, 100 + 2e-4], "flat"), ([100, 100 + 2e-4, 100 + 4e-4], "rises"),
])
def test_a_trend_is_read_from_the_signs_of_its_steps(values, trend):
    """Sequences read by eye: a step below a millionth of the largest magnitude is no move."""
    assert grading.trend_choice(trend, values, name="(t)").ok
    for other in set(grading.TRENDS) - {trend}:
        fb = grading.trend_choice(other, values, name="(t)")
        assert not fb.ok and fb.hint, (values, other)


def test_a_trend_of_complex_values_is_refused_by_name_and_a_real_one_kept_in_complex_dtype():
    """Complex values (roots) have no order: a teacher's trend part on them is refused, naming ``values``, where the
    imaginary parts were dropped without a word; complex-typed values with no imaginary part are read as real."""
    with pytest.raises(ValueError, match=r"^values: complex numbers have no order"):
        grading.trend_choice("rises", [0.5 + 0.1j, 0.6 + 0.1j, 0.7])
    assert grading.trend_choice("falls", np.array([3, 2, 1], dtype=complex)).ok


# ---------------------------------------------------------------- what the feedback says, in the task's words
def _words(text):
    """A text's words, case kept, a plural's s dropped, the joining words (and, the, of, for) left out."""
    return {w[:-1] if w.endswith("s") and len(w) > 2 else w for w in re.findall(r"[A-Za-z][A-Za-z_']*", text)} - {
        "and", "the", "of", "for"}


#: a numeric part's line on a right answer: "A and B: all 12 entries are right", "the bandwidth is right"
_SUBJECT = re.compile(r"^(.+?): all \d+ entries are right$|^(the [\w ]+) is right$")


@pytest.mark.parametrize("name", list(grade.ASSIGNMENTS))
def test_the_feedback_names_what_it_checked_in_the_words_of_the_task(name):
    """Each numeric part's feedback on the solution's answer names what it checked ("A and B", "the poles") in
    words the student's task cell uses, so a student can tell which of their numbers a line is about."""
    path, a = NOTEBOOK_DIR / "exercises" / f"{name}.ipynb", grade.ASSIGNMENTS[name]
    answers = _solution(path)
    seen = 0
    for k, part in a.parts.items():
        extra = {"roots": answers[part.carries]} if part.carries else {}
        task = _words(_task_text(path, k))
        for line in grade.check(name, k, answers[k], **extra).right:
            m = _SUBJECT.match(line)
            if m:
                subject = m.group(1) or m.group(2)
                assert _words(subject) <= task, f"{name} ({k}): '{subject}' is not in the task's words"
                seen += 1
    assert seen or not any(p.kind == "numeric" for p in a.parts.values()), f"{name}: no line named what it checked"


_RGO_NAME = re.compile(r"(?<![\w.])rgo(?:\.\w+)+")


def _resolves(dotted):
    import importlib
    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for attr in parts[i:]:
            obj = getattr(obj, attr)
        return obj


@pytest.mark.parametrize("name", list(grade.ASSIGNMENTS))
def test_a_wrong_answer_gets_a_hint_and_every_function_a_hint_names_exists(name):
    """A numeric part's answer moved by half of itself is refused with a hint; every ``rgo.…`` name in a hint
    (and in a choice's hints) is a function or attribute the package has, spelled as the package spells it."""
    path, a = NOTEBOOK_DIR / "exercises" / f"{name}.ipynb", grade.ASSIGNMENTS[name]
    answers = _solution(path)
    for k, part in a.parts.items():
        extra = {"roots": answers[part.carries]} if part.carries else {}
        hints = []
        if part.kind == "numeric" and not isinstance(answers[k], (bool, np.bool_)):
            wrong = grade.check(name, k, _scaled(answers[k], 1.5), **extra)
            if not wrong.ok:
                assert wrong.hint, f"{name} ({k}): refused without a hint"
                hints.append(wrong.hint)
        if part.kind == "choice" and part.options and not isinstance(answers[k], dict):
            for o in set(part.options) - {answers[k]}:
                hints.append(grade.check(name, k, o, **extra).hint)
        for hint in hints:
            for dotted in _RGO_NAME.findall(hint):
                assert _resolves(dotted) is not None, f"{name} ({k}): the hint names {dotted}, which rgo lacks"


@pytest.mark.parametrize("Ts, verdict", [(1e-9, "D"), (1e-4, "A"), (2e-4, "A"), (3e-4, "B"), (1e-3, "B"),
                                         (2e-3, "B"), (5e-3, "C"), (2e-2, "C")])
def test_04d_reads_the_four_term_series_error_as_computed_here(Ts, verdict):
    """Part (d)'s verdict on eq 4.36's four terms, across T_s: the relative error of I + M + M²/2 + M³/6
    (M = A T_s) against scipy's expm, computed here, falls in the option the grader takes, and only there
    (below 1e-12 the exact hold, to 1 % agreement, to a factor of 10 off, beyond that orders of magnitude)."""
    from scipy.linalg import expm

    from rgo import driver
    Kp, Ki = 10.0, 15000.0
    A, _ = driver.closed_loop_matrices(Kp, Ki, driver.MotorParameters.thesis(gearbox=True), with_filter=False)
    M = A * Ts
    series, exact = np.eye(3) + M + M @ M / 2 + M @ M @ M / 6, expm(M)
    err = np.max(np.abs(series - exact)) / np.max(np.abs(exact))
    assert verdict == ("D" if err < 1e-12 else "A" if err <= 0.01 else "B" if err <= 10 else "C")
    for option in "ABCD":
        assert grade.check("04_drive_discretisation", "d", option, Kp=Kp, Ki=Ki, Ts=Ts).ok == (option == verdict)


@pytest.mark.parametrize("name", list(grade.ASSIGNMENTS))
def test_a_students_variant_stays_the_one_recorded_at_release(name):
    """A student keeps their variant for the term: an update of the workbook draws, for 80 students' ids, the very
    variants recorded in ``tests/recorded_variants.json`` when the assignments were released (a changed list of
    settings, or a changed draw, would grade a student's handed-in answers against another plant). A deliberate
    change of the variants is a new release: record them again (the file's own ids, ``repr(grading.hashable(
    grade.variant(name, id)))``) and say so in the release's notes."""
    import json
    recorded = json.loads((NOTEBOOK_DIR.parent / "tests" / "recorded_variants.json").read_text())[name]
    drawn = {s: repr(grading.hashable(grade.variant(name, s))) for s in recorded}
    assert drawn == recorded


@pytest.mark.parametrize("scale", [1 - 1e-14, 1 + 1e-14])
def test_a_06b_variant_does_not_hang_on_the_rounding_of_a_step_that_settles_on_one(monkeypatch, scale):
    """06b's specification is drawn from a step response's overshoot; a step that settles on 1 ends within rounding
    of it, above on one machine and below on another (their BLAS sums in other orders). Every step response scaled
    by 1 +- 1e-14 (that rounding) must draw the same variants for the first 20 recorded students: a draw that read
    the noise gave a recorded student (s0037) another overshoot limit on one machine than on the one that recorded
    it."""
    import json

    import control

    from rgo.course.assignments import closed_loop_poles
    name = "06b_closed_loop_poles"
    students = sorted(json.loads((NOTEBOOK_DIR.parent / "tests" / "recorded_variants.json").read_text())[name])[:20]
    clean = {s: repr(grading.hashable(grade.variant(name, s))) for s in students}
    step = control.step_response

    def noisy(*args, **kwargs):
        t, y = step(*args, **kwargs)
        return t, np.asarray(y) * scale
    monkeypatch.setattr(control, "step_response", noisy)
    closed_loop_poles._metrics.cache_clear()
    try:
        assert {s: repr(grading.hashable(grade.variant(name, s))) for s in students} == clean
    finally:
        closed_loop_poles._metrics.cache_clear()


def test_a_ranking_says_place_by_place_which_are_right_and_which_are_not():
    """07b (b) on the solution's ranking with its first two swapped: places 1 and 2 are said to be wrong, each with
    the controller the student put there, the rest right, and the hint points back to part (a); an answer that is
    not the controllers, each once, says what the part asks for."""
    path = NOTEBOOK_DIR / "exercises" / "07b_realtime_replay.ipynb"
    ranking = list(_solution(path)["b"])
    swapped = [ranking[1], ranking[0], *ranking[2:]]
    fb = grade.check("07b_realtime_replay", "b", swapped)
    assert fb.wrong == [f"place 1 ({ranking[1]}) is wrong", f"place 2 ({ranking[0]}) is wrong"]
    assert fb.right == [f"place {i + 1} ({k}) is right" for i, k in enumerate(ranking) if i >= 2]
    assert "part (a)" in fb.hint and not fb.ok
    refused = grade.check("07b_realtime_replay", "b", ranking[:-1])
    assert "each once, smoothest first" in str(refused) and not refused.ok


# ---------------------------------------------------------------- the feedback a student reads, as reviewed
RECORDED_FEEDBACK = NOTEBOOK_DIR.parent / "tests" / "recorded_feedback.txt"


def feedback_text(name):
    """What a student of the standard variant reads from each part of assignment ``name``: on no answer, on the
    solution's answer, on it moved by half of itself (a numeric part), on each other option (a choice) and on the
    first two places swapped (a ranking)."""
    path, a = NOTEBOOK_DIR / "exercises" / f"{name}.ipynb", grade.ASSIGNMENTS[name]
    answers = _solution(path)
    out = []
    for k, part in a.parts.items():
        extra = {"roots": answers[part.carries]} if part.carries else {}
        cases = [("no answer", None), ("the solution", answers[k])]
        if part.kind == "numeric" and not isinstance(answers[k], (bool, np.bool_)):
            cases.append(("the solution x 1.5", _scaled(answers[k], 1.5)))
        if part.kind == "choice" and part.options and not isinstance(answers[k], dict):
            cases += [(f"option {o}", o) for o in sorted(set(part.options) - {answers[k]})]
        if part.kind == "ranking":
            cases.append(("first two swapped", [answers[k][1], answers[k][0], *answers[k][2:]]))
        out += [f"### {name} ({k}), {case}\n{grade.check(name, k, ans, **extra)}\n" for case, ans in cases]
        out += [f"### {name} ({k}), {case}\n{grade.check(name, k, answers[k], **carried)}\n"
                for case, carried in _CARRIED.get((name, k), ())]
        out += [f"### {name} ({k}), {case}\n{grade.check(name, k, ans, **extra, **setting)}\n"
                for case, ans, setting in _ANSWERS.get((name, k), ())]
    return "".join(out)


#: answers of the kinds a student gives that a part must say something particular about
_ANSWERS = {
    ("05_arx_structure", "a"): [("outside the grid", (7, 1, 1), {}), ("text", "na=2", {}),
                                ("complex orders", (2 + 0j, 2, 1), {})],
    ("05_arx_structure", "b"): [("a single array", [1.0, 2.0], {})],
    ("06b_closed_loop_poles", "a"): [("a single number", 1.0, {}), ("a triple", [1.0, 2.0, 3.0], {}),
                                     ("a numpy triple", np.array([1.0, 2.0, 3.0]), {})],
    ("06b_closed_loop_poles", "b"): [
        ("four roots", [0.5, 0.4, 0.3, 0.2], {}),
        ("a root outside the unit circle", [0.5, 0.4, 0.3, 0.2, 1.1], {}),
        ("complex roots not in pairs", [0.5, 0.4, 0.3, 0.2 + 0.1j, 0.3], {}),
        ("three roots on a plant of one's own that takes two", [0.5, 0.4, 0.3],
         {"model": {"A": [1, -0.5], "B": [0, 1], "Ts": 0.1}})],
}


#: a part graded on an earlier part's answer, on earlier answers it cannot be graded on
_CARRIED = {("06b_closed_loop_poles", "c"): [
    ("part (b) not answered", {"roots": None}),
    ("a root of part (b) on the unit circle", {"roots": [0.5, 0.4, 0.3, 0.2, 1.0]}),
    ("a complex root of part (b) outside it, below the axis first", {"roots": [0.5, 0.4, 0.3, 0.6 - 0.9j, 0.6 + 0.9j]}),
    ("part (b)'s roots not in conjugate pairs", {"roots": [0.5, 0.4, 0.3, 0.2 + 0.1j, 0.5]}),
    ("part (b)'s roots one more than the plant takes", {"roots": [0.5, 0.4, 0.3, 0.2, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}),
    ("part (b)'s roots as many as the plant takes", {"roots": [0.5, 0.4, 0.3, 0.2, 0.1, 0.1, 0.1, 0.1, 0.1]}),
]}


def _direct_calls():
    """The graders a teacher's notebook may call on their own (``rgo.course.grade.__all__``), each on the answers
    whose feedback differs: (label, call)."""
    M = design.sylvester(A_EX, B_EX)
    changed = M.copy()
    changed[0, 1] += 1
    return [
        ("sylvester_matrix(None)", lambda: grade.sylvester_matrix(None, A_EX, B_EX)),
        ("sylvester_matrix(the matrix)", lambda: grade.sylvester_matrix(M, A_EX, B_EX)),
        ("sylvester_matrix(a row short)", lambda: grade.sylvester_matrix(M[:-1], A_EX, B_EX)),
        ("sylvester_matrix(a vector)", lambda: grade.sylvester_matrix(M[0], A_EX, B_EX)),
        ("sylvester_matrix(one entry off)", lambda: grade.sylvester_matrix(changed, A_EX, B_EX)),
        ("sylvester_matrix(within 1e-10)", lambda: grade.sylvester_matrix(M + 1e-10, A_EX, B_EX)),
        ("sylvester_matrix(its zeros 5e-9 off)", lambda: grade.sylvester_matrix(M + 5e-9 * (M == 0), A_EX, B_EX)),
        ("sylvester_matrix(text)", lambda: grade.sylvester_matrix([["a", "b"]], A_EX, B_EX)),
        ("youla_norms(None)", lambda: grade.youla_norms(None, max_np=3, roots=None, model=1)),
        ("youla_norms(two values)", lambda: grade.youla_norms([1.0, 2.0], max_np=3, roots=None, model=1)),
        ("youla_norms(four values)", lambda: grade.youla_norms([4.0, 3.0, 2.0, 1.0], max_np=3, roots=None, model=1)),
        ("youla_norms(complex values)", lambda: grade.youla_norms([1j, 2, 3, 4], max_np=3, roots=None, model=1)),
        ("pole_choice(None)", lambda: grade.pole_choice(None, (0.4, 0.6), 2.0, 5.0, model=1)),
        ("pole_choice(the thesis's roots)", lambda: grade.pole_choice(list(data.closed_loop_roots()), (0.4, 0.6), 2.0,
                                                                      5.0, model=1)),
        ("arx_structure(None)", lambda: grade.arx_structure(None, exp=1, tolerance=0.02, split=0.5)),
        ("arx_structure((1, 1, 1))", lambda: grade.arx_structure((1, 1, 1), exp=1, tolerance=0.02, split=0.5)),
    ]


def direct_text():
    """What each of :func:`_direct_calls` gives: its feedback, or the error it raises (an answer of a shape it
    cannot grade: grade.check says it instead)."""
    out = []
    for label, call in _direct_calls():
        try:
            got = str(call())
        except grading.AnswerError as exc:
            got = f"raises AnswerError: {exc}"
        out.append(f"### direct: {label}\n{got}\n")
    return "".join(out)


def record_feedback():
    """Write :data:`RECORDED_FEEDBACK` again, after a reviewed change of the feedback (a maintainer's step:
    ``.venv/bin/python -c 'import sys; sys.path.insert(0, "tests"); import test_kit; test_kit.record_feedback()'``)."""
    RECORDED_FEEDBACK.write_text("".join(feedback_text(n) for n in grade.ASSIGNMENTS) + direct_text(),
                                 encoding="utf-8")


def test_the_graders_called_on_their_own_say_the_reviewed_text():
    """A teacher's notebook calling a grader of ``rgo.course.grade`` itself reads the feedback named by the grader
    (not by an assignment's part), or the error an ungradable answer raises, as reviewed."""
    import difflib
    recorded = RECORDED_FEEDBACK.read_text(encoding="utf-8")
    want = "".join(block for block in re.split(r"(?m)^(?=### )", recorded) if block.startswith("### direct: "))
    got = direct_text()
    assert got == want, "".join(difflib.unified_diff(want.splitlines(True), got.splitlines(True), "recorded", "now"))


@pytest.mark.parametrize("name", list(grade.ASSIGNMENTS))
def test_the_feedback_a_student_reads_is_the_reviewed_text(name):
    """Every line a student reads from a part (verdict, the lines naming what is right and wrong, the hint) for
    typical answers, exactly as reviewed in ``tests/recorded_feedback.txt``: a hint dropped, a label misspelt or a
    verdict turned round is a change of the course, reviewed and recorded again (``record_feedback``), never a
    silent one."""
    import difflib
    recorded = RECORDED_FEEDBACK.read_text(encoding="utf-8")
    want = "".join(block for block in re.split(r"(?m)^(?=### )", recorded) if block.startswith(f"### {name} ("))
    got = feedback_text(name)
    assert got == want, "".join(difflib.unified_diff(want.splitlines(True), got.splitlines(True), "recorded", "now"))[:3000]


@pytest.mark.parametrize("change, option", [(0.2, "worse-more"), (0.1 + 1e-12, "worse-more"), (0.1, "worse"),
                                            (0.05, "worse"), (0.01 + 1e-12, "worse"), (0.01, "same"), (0.0, "same"),
                                            (-0.01, "same"), (-0.01 - 1e-12, "better"), (-0.1, "better"),
                                            (-0.1 - 1e-12, "better-more"), (-0.5, "better-more")])
def test_07b_d_reads_the_rms_ratio_as_its_options_say(change, option):
    """07b (d)'s options in words: more than 10 % worse, 1 % to 10 % worse (10 % itself among them), within 1 %
    (1 % itself), and the same the other way; the ratio minus one of the two RMS errors, given here."""
    from rgo.course.assignments import realtime_replay
    assert realtime_replay._friction_option(change) == option


def _loops(*rows):
    return {e: row for e, row in enumerate(rows, start=1)}


@pytest.mark.parametrize("lo, hi, option", [
    (_loops((False, 1.2), (True, 0.9)), _loops((True, 0.95), (True, 0.8)), "A"),      # all stable and eq 6.23 holds
    (_loops((False, 1.2), (True, 0.9)), _loops((False, 0.95), (True, 0.8)), "B"),     # stable, eq 6.23 fails once
    (_loops((False, 1.2), (True, 0.9)), _loops((True, 1.0), (True, 0.8)), "C"),       # a root on the unit circle
    (_loops((False, 1.2), (True, 0.9)), _loops((True, 1.5), (True, 0.8)), "C"),
    (_loops((False, 0.9), (True, 0.9)), _loops((True, 0.95), (True, 0.8)), "D"),      # the same loops stable
    (_loops((False, 1.0), (True, 0.9)), _loops((True, 0.95), (True, 0.8)), "A"),      # 1.0 was unstable before
])
def test_07a_d_reads_the_loops_as_its_options_say(lo, hi, option):
    """07a (d) from the two controllers' loops (eq 6.23's verdict, the largest root magnitude per model), made up
    here: some loop still unstable (a root of magnitude 1 or more) is C; the same loops stable as before is D;
    otherwise A where eq 6.23 holds for every model, else B."""
    from rgo.course.assignments import model_mismatch
    assert model_mismatch._mismatch_option(lo, hi) == option


def test_feedback_shows_in_a_notebook_as_its_verdict_in_bold_and_a_paragraph_per_line():
    """What a check cell shows (Jupyter renders ``_repr_markdown_``): the verdict line in bold, then each line of
    the feedback as a paragraph of its own, in code type so that a formula shows as typed."""
    fb = grading.Feedback("06b (c)", right=["the bandwidth is right"], wrong=["the settling time: it is too large"],
                          hint="step the loop")
    assert fb._repr_markdown_() == ("**06b (c): not yet**\n\n`+ the bandwidth is right`\n\n"
                                    "`- the settling time: it is too large`\n\n`hint: step the loop`")
    assert grading.Feedback("(a)", right=["F and G: all 10 entries are right"])._repr_markdown_() == \
        "**(a): correct**\n\n`+ F and G: all 10 entries are right`"


@pytest.mark.parametrize("ratio, option", [(-0.5, "falls"), (-0.01 - 1e-12, "falls"), (-0.01, "same"), (0.0, "same"),
                                           (0.01, "same"), (0.01 + 1e-12, "up-10"), (0.1, "up-10"),
                                           (0.1 + 1e-12, "up-30"), (0.3, "up-30"), (0.3 + 1e-12, "up-more"),
                                           (2.0, "up-more")])
def test_06b_d_reads_the_bandwidth_ratio_as_its_options_say(ratio, option):
    """06b (d)'s options in words: falls (by more than 1 %), changes by less than 1 %, rises by 1 % to 10 %, 10 % to
    30 %, more than 30 %, each boundary in the band below it; the ratio minus one of the two bandwidths, given here."""
    from rgo.course.assignments import closed_loop_poles
    assert closed_loop_poles._bandwidth_option(ratio) == option



@pytest.mark.parametrize("model", [1, {"A": [1, -0.5], "B": [0, 1], "Ts": 0.1}])
def test_06b_d_moves_only_the_two_real_dominant_roots(model):
    """06b (d)'s move: of the thesis's closed-loop roots (rgo.data, §6.8) that the plant takes, the two real
    dominant ones, 0.86 and 0.77, are scaled by the factor and no other root moves."""
    from rgo.course.assignments import closed_loop_poles as c
    thesis = list(data.closed_loop_roots())
    taken = c._thesis_roots_on(model)
    moved = c._moved(model, 0.5)
    assert len(moved) == len(taken) and set(taken) <= set(thesis)
    for before, after in zip(taken, moved):
        assert after == (0.5 * before if before in (0.86, 0.77) else before)
    assert sum(a != b for a, b in zip(taken, moved)) == sum(r in (0.86, 0.77) for r in taken)


def test_require_passes_a_right_answer_and_raises_the_feedback_itself_on_a_wrong_one():
    """``Feedback.require`` (a teacher's own checks): a right answer's feedback comes back as it is; a wrong one
    raises an AssertionError whose message is the feedback the student would read."""
    right = grading.numeric(2.0, 2.0, what="the gain")
    assert right.require() is right
    wrong = grading.numeric(3.0, 2.0, what="the gain", hint="recompute it")
    with pytest.raises(AssertionError) as raised:
        wrong.require()
    assert str(raised.value) == str(wrong) and "the gain: it is too large" in str(raised.value)


def test_a_plant_setting_is_read_from_its_hashable_form_and_refused_by_its_own_name():
    """grading.plant: a variant's plant made hashable (grading.hashable: a tuple of (key, value) pairs) is the plant
    its dict gives; a plant that is not one is refused under the setting's name, explore.plant_of's own 'model: '
    prefix replaced by it ('model' when no name is given)."""
    own = {"A": [1, -0.5], "B": [0, 1], "Ts": 0.1}
    A, B, Ts = grading.plant(grading.hashable(own))
    assert (A.tolist(), B.tolist(), Ts) == ([1.0, -0.5], [0.0, 1.0], 0.1)
    bad = {"A": [1], "B": [0]}
    with pytest.raises(ValueError) as exc:
        explore.plant_of(bad)
    told = str(exc.value)
    assert told.startswith("model: ")
    with pytest.raises(ValueError) as exc:
        grading.plant(bad, what="design_model")
    assert str(exc.value) == "design_model: " + told[len("model: "):]
    with pytest.raises(ValueError) as exc:
        grading.plant(grading.hashable(bad))
    assert str(exc.value) == told
    with pytest.raises(ValueError) as exc:
        grading.plant(7, what="design_model")
    assert str(exc.value) == "design_model: model must be one of 1-5 (Table 5.3) or an explore.Plant of your own, got 7"


def test_roots_are_read_in_every_format_and_anything_else_is_named_with_its_item():
    """grading.as_roots: an n x 2 float array is [re, im] pairs; a pair holding a bool, an n x 2 array of bools or
    of complex numbers, and a NaN are refused, each with the item or the reason named."""
    head = f"answer must be a list of closed-loop roots: {grading.ROOT_FORMATS}"
    assert grading.as_roots(np.array([[0.5, 0.2], [0.7, 0.0]])).tolist() == [0.5 + 0.2j, 0.7 + 0j]
    assert grading.as_roots(np.array([[1, 0], [0, 1]])).tolist() == [1 + 0j, 1j]     # integers, as pairs
    cases = [([[True, 0.5]], f"{head}; item 0 is [True, 0.5]"),
             (np.array([[True, False]]), f"{head}; item 0 is [True, False]"),
             (np.array([[0.5 + 0j, 0.2]]), f"{head}; item 0 is array([0.5+0.j, 0.2+0.j])"),
             ([0.5, "x"], f"{head}; item 1 is 'x'"),
             ([float("nan"), 0.5], "answer must hold finite roots (no NaN or inf)")]
    for answer, told in cases:
        with pytest.raises(grading.AnswerError) as exc:
            grading.as_roots(answer)
        assert str(exc.value) == told, answer


#: what the grading helpers say when called directly, as reviewed (a teacher's own check cell calls them so): each
#: call, and its text (or its error's)
DIRECT_FEEDBACK = [
    (lambda: grading.numeric(1.0, 1.0), ": correct\n  + the value is right"),
    (lambda: grading.numeric(None, 1.0, name="(a)"),
     "(a): not yet\n  - no answer yet: fill in the answer cell\n  hint: replace the None in the answer cell"),
    (lambda: grading.no_answer(),
     ": not yet\n  - no answer yet: fill in the answer cell\n  hint: replace the None in the answer cell"),
    (lambda: grading.numeric("x", 1.0, what="the gain"), "the gain must be a number or an array of numbers, got str"),
    (lambda: grading.numeric([1, 2, 3], [[1, 2], [3, 4]]),
     ": not yet\n  - the value: 3 number(s) given, 4 expected (shape (2, 2))"),
    (lambda: grading.numeric([1, 2], [1, 3]), ": not yet\n  - the value: entry [1] is too small (each number is "
                                              "checked to 0.1 % of its value)"),
    (lambda: grading.numeric([1, 2, 3, 4], [[1, 2], [3, 4]]), ": correct\n  + the value: all 4 entries are right"),
    # ten times the tolerance is still close; a little more is not
    (lambda: grading.numeric(2.0, 1.0, rtol=0, atol=0.1), ": not yet\n  - the value: it is close, but too large "
                                                          "(each number is checked to within 0.1): keep more digits"),
    (lambda: grading.numeric(2.05, 1.0, rtol=0, atol=0.1),
     ": not yet\n  - the value: it is too large (each number is checked to within 0.1)"),
    (lambda: grading.numeric([-1.0], [-2.0]),
     ": not yet\n  - the value: entry [0] is too large (each number is checked to 0.1 % of its value)"),
    (lambda: grading.numeric(2 + 1j, 1 + 0j),      # as far off in both parts: said by its real part
     ": not yet\n  - the value: it is too large (each number is checked to 0.1 % of its value)"),
    (lambda: grading.numeric(list(range(10, 16)), list(range(6))),
     ": not yet\n  - the value: entry [0] is too large, entry [1] is too large, entry [2] is too large, entry [3] is "
     "too large, entry [4] is too large, entry [5] is too large (each number is checked to 0.1 % of its value)"),
    (lambda: grading.numeric(list(range(10, 17)), list(range(7))),
     ": not yet\n  - the value: entry [0] is too large, entry [1] is too large, entry [2] is too large, entry [3] is "
     "too large, entry [4] is too large, entry [5] is too large (and 1 more) (each number is checked to 0.1 % of its "
     "value)"),
    (lambda: grading.numeric([0.5 + 0.1j, 0.5 - 0.1j], [0.5 + 0.2j, 0.5 - 0.2j], unordered=True),
     ": not yet\n  - the value: entry [0] is off in its imaginary part, entry [1] is off in its imaginary part (each "
     "number is checked to 0.1 % of its value)\n  hint: complex values come in conjugate pairs"),
    (lambda: grading.numeric([0.5 + 0.1j, 0.5 - 0.1j], [0.5 + 0.2j, 0.5 - 0.2j]),
     ": not yet\n  - the value: entry [0] is off in its imaginary part, entry [1] is off in its imaginary part (each "
     "number is checked to 0.1 % of its value)"),
    (lambda: grading.numeric([0.5, 0.4], [0.5, 0.6], unordered=True),     # sorted first: 0.4 0.5 against 0.5 0.6
     ": not yet\n  - the value: entry [0] is too small, entry [1] is too small (each number is checked to 0.1 % of "
     "its value)"),
    (lambda: grading.trend_choice(None, [1, 2, 3], name="(d)"),
     "(d): not yet\n  - no answer yet: fill in the answer cell\n  hint: replace the None in the answer cell"),
    (lambda: grading.trend_choice("rises", [1, 2, 3], name="(d)"),
     "(d): correct\n  + rises: it rises at every step up in order"),
    (lambda: grading.trend_choice("rises", [1, 2, 3]), ": correct\n  + rises: it rises at every step up in order"),
    (lambda: grading.flat("x", "answer"), "answer must be a pair of arrays of numbers"),
    (lambda: grading.dict_answer(5, ["a"]), "answer must be a dict with keys ['a'], got 5"),
    (lambda: str(grading.Variant({"model": 2, "roots": [0.5]}, student="alice")),
     "the variant of student 'alice': model = 2; roots = [0.5]"),
]


@pytest.mark.parametrize("k", range(len(DIRECT_FEEDBACK)))
def test_the_grading_helpers_called_directly_say_the_reviewed_text(k):
    call, said = DIRECT_FEEDBACK[k]
    try:
        out = str(call())
    except (grading.AnswerError, ValueError, TypeError) as exc:
        out = str(exc)
    assert out == said


def test_pick_gives_a_python_number_and_the_plant_defaults_are_model_1():
    """grading.pick hands back a Python float, not a numpy scalar (a variant's value prints as the student typed
    it); the design plant and the family default to model 1 of Table 5.3, with n_p up to 7."""
    rng = np.random.default_rng(0)
    assert type(grading.pick(rng, np.array([0.1, 0.2]))) is float
    A, B, Ts = grading.design_plant()
    A1, B1 = data.table_5_3_model(1)
    assert np.allclose(A, np.convolve(A1, [1, -1])) and np.allclose(B, B1) and Ts == 0.04
    roots = data.closed_loop_roots()
    assert grading.placeable(roots) == grading.placeable(roots, 1)
    Ai, B_, T, controllers = grading.family(roots)
    assert list(controllers) == ["min"] + [f"np{k}" for k in range(8)] == list(grading.family(roots, 1, 7)[3])
    assert np.allclose(Ai, np.convolve(A1, [1, -1]))
