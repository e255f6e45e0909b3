"""The course kit: graders that reject typical wrong answers, student versions without solutions, the book index."""
import nbformat
import numpy as np
import pytest
from conftest import NOTEBOOK_DIR

from rgo import book, design, grade, kit

EXERCISES = sorted(p for p in (NOTEBOOK_DIR / "exercises").glob("*.ipynb") if "explorer" not in p.name)
A_EX, B_EX = np.array([1, -1.065, 0.0833]), np.array([0, 1, -0.1])


def test_there_are_six_to_eight_exercises():
    assert 6 <= len(EXERCISES) <= 8


@pytest.mark.parametrize("path", EXERCISES, ids=[p.name for p in EXERCISES])
def test_each_exercise_has_an_answer_cell_a_solution_and_a_grader(path):
    nb = nbformat.read(path, as_version=4)
    tags = [c.metadata.get("tags", []) for c in nb.cells]
    assert sum("solution" in t for t in tags) == 1
    assert any(c.source.startswith("# answer") and "answer = None" in c.source for c in nb.cells)
    assert any("grade." in c.source and "feedback" in c.source for c in nb.cells)


def test_student_versions_have_no_solutions(tmp_path):
    written = kit.write_student_versions(NOTEBOOK_DIR / "exercises", tmp_path)
    assert len(written) == len(list((NOTEBOOK_DIR / "exercises").glob("*.ipynb")))
    for src, out in zip(sorted((NOTEBOOK_DIR / "exercises").glob("*.ipynb")), written):
        full, student = nbformat.read(src, as_version=4), nbformat.read(out, as_version=4)
        solutions = [c.source for c in full.cells if "solution" in c.metadata.get("tags", [])]
        assert not any("solution" in c.metadata.get("tags", []) for c in student.cells)
        for sol in solutions:
            assert all(sol not in c.source for c in student.cells), f"{out.name} still contains its solution"
        assert any("grade." in c.source for c in student.cells) or "explorer" in out.name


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
    (lambda a: grade.mismatch_verdicts(a), {2: (True, True), 3: (False, False), 4: (False, False), 5: (True, True)},
     "stability verdict is wrong"),
    (lambda a: grade.replay_effort(a), {"min": 1.0, "np6": 2.0, "smoother": "min"}, "total variation for min is wrong"),
])
def test_every_grader_rejects_a_typical_wrong_answer(grader, wrong, says):
    fb = grader(wrong)
    assert not fb.ok and says in str(fb), str(fb)
    with pytest.raises(AssertionError):
        fb.require()
    assert "hint" in str(fb) or fb.hint == ""


def test_grader_refuses_an_ungradable_answer():
    with pytest.raises(grade.AnswerError, match="tuple"):
        grade.arx_structure("four, four, two")
    with pytest.raises(grade.AnswerError, match="dict"):
        grade.mismatch_verdicts([True, False])


def test_book_index_lists_everything_in_order():
    from conftest import NOTEBOOK_DIR
    chs, kit = book.chapters(NOTEBOOK_DIR), book.chapters(NOTEBOOK_DIR / "exercises")
    index = book._index(chs, kit, [], 0)
    entries = [ln for ln in index.splitlines() if ln.startswith(("chapters/", "exercises/")) or ln in
               ("reproducing", "ledger", "gallery", "api")]
    assert entries == ([f"chapters/{c['stem']}" for c in chs]
                       + [f"exercises/{c['stem']}" for c in kit if "explorer" not in c["stem"]]
                       + ["exercises/06d_explorer", "reproducing", "ledger", "gallery", "api"])
    assert "University of Salford" in index and "1997" in index


def test_book_api_page_documents_every_module():
    from conftest import ROOT
    modules = {p.stem for p in (ROOT / "rgo").glob("*.py") if not p.stem.startswith("_")}
    assert modules == set(book.API_MODULES)
    assert "automodule:: rgo.design" in book._api_page()
