"""``make mutation``'s bookkeeping (rgo.workbook.mutation): the score per module from mutmut's results, the
equivalents honoured only while they still make the change they record, and the reviewed list itself well formed.
mutmut is not run here (make mutation does that); its results are written by hand in its own file format."""
import csv
import json
from pathlib import Path

import pytest

from rgo.workbook import bench, mutation

REPO = Path(__file__).resolve().parent.parent

SOURCE = '''def f(a):
    return a

def x_f__mutmut_orig(a):
    return a + 1

def x_f__mutmut_1(a):
    return a - 1

def x_f__mutmut_2(a):
    return a + 2

def x_f__mutmut_3(a):
    return a * 1

def x_f__mutmut_4(a):
    return 1 + a

def x_f__mutmut_5(a):
    return a + 1.0
'''


def _work(tmp_path, codes):
    d = tmp_path / "mutants" / "rgo"
    d.mkdir(parents=True)
    (d / "poly.py").write_text(SOURCE)
    (d / "poly.py.meta").write_text(json.dumps({"exit_code_by_key": {f"rgo.poly.x_f__mutmut_{k}": c
                                                                     for k, c in codes.items()}}))
    return tmp_path


def test_the_score_counts_unreached_mutants_as_survivors_and_timeouts_as_kills(tmp_path):
    work = _work(tmp_path, {1: 1, 2: 0, 3: 33, 4: 36, 5: 0})       # killed, survived, no tests, timeout, survived
    equivalents = {"rgo.poly.x_f__mutmut_5": ("return a + 1 -> return a + 1.0", "the same number"),
                   "rgo.poly.x_f__mutmut_2": ("return a + 1 -> return a + 3", "a stale entry")}
    rows, survivors = mutation.tally(work, ["poly"], equivalents)
    assert rows == [{"module": "poly", "mutants": 5, "killed": 2, "survived": 3, "equivalent": 1, "score": "50.0"}]
    by = {s["mutant"]: s for s in survivors}
    assert set(by) == {"rgo.poly.x_f__mutmut_2", "rgo.poly.x_f__mutmut_3"}
    assert by["rgo.poly.x_f__mutmut_3"]["status"] == "no tests"
    assert by["rgo.poly.x_f__mutmut_2"]["change"] == "return a + 1 -> return a + 2"
    assert "listed as equivalent, but it now changes" in by["rgo.poly.x_f__mutmut_2"]["note"]


def test_an_equivalent_that_no_longer_survives_is_not_counted(tmp_path):
    work = _work(tmp_path, {1: 1, 2: 1, 3: 1, 4: 1, 5: 1})
    rows, survivors = mutation.tally(work, ["poly"], {"rgo.poly.x_f__mutmut_5": ("return a + 1 -> return a + 1.0", "x")})
    assert rows[0]["equivalent"] == 0 and rows[0]["score"] == "100.0" and survivors == []


def test_the_csv_has_the_issues_columns_and_bench_reports_it(tmp_path):
    rows = [{"module": "poly", "mutants": 4, "killed": 3, "survived": 1, "equivalent": 1, "score": "100.0"}]
    mutation.write(rows, [{"module": "poly", "mutant": "m", "change": "a -> b", "status": "survived", "note": ""}],
                   tmp_path / "mutation.csv", tmp_path / "s.md")
    with (tmp_path / "mutation.csv").open(newline="") as fh:
        r = list(csv.DictReader(fh))
    assert list(r[0]) == ["module", "mutants", "killed", "survived", "equivalent", "score"]
    assert "`m` (survived): `a -> b`" in (tmp_path / "s.md").read_text()
    (b,) = bench.mutation_rows(tmp_path / "mutation.csv")
    assert b["what"] == "mutation score rgo/poly.py: 100.0 %" and "3 of 4 mutants killed" in b["note"]
    assert "run make mutation" in bench.mutation_rows(tmp_path / "missing.csv")[0]["note"]


def test_the_reviewed_equivalents_are_well_formed_and_name_the_mutated_modules():
    eq = mutation.read_equivalents(REPO / mutation.EQUIVALENTS)
    for name, (change, reason) in eq.items():
        module = name.split(".x")[0].removeprefix("rgo.").replace(".", "/")
        assert module in mutation.MODULES and "__mutmut_" in name, name
        assert " -> " in change and len(reason) > 10, name


def test_a_malformed_equivalents_line_is_refused_with_its_line_number(tmp_path):
    p = tmp_path / "eq.txt"
    p.write_text("# a comment\nrgo.poly.x_f__mutmut_1 | only two fields\n")
    with pytest.raises(ValueError, match=r"eq\.txt:2: expected 'mutant \| change \| reason'"):
        mutation.read_equivalents(p)


def test_prepare_refuses_a_module_it_does_not_mutate(tmp_path):
    with pytest.raises(ValueError, match=r"^modules: \['data'\] are not among the mutated method modules"):
        mutation.prepare(tmp_path / "w", ["data"])


def test_the_mutation_runs_use_every_test_file_of_the_methods():
    """A test file of the methods left out of the runs would leave its kills uncounted."""
    import re
    uses = {p.name for p in (REPO / "tests").glob("test_*.py")
            if re.search(r"^from rgo import .*\b(design|robust|ident|poly|sim)\b", p.read_text(), re.M)}
    assert uses <= {Path(t).name for t in mutation.TESTS} | {"test_explore.py", "test_kit.py", "test_course.py",
                                                             "test_notebooks.py", "test_parameters.py", "test_lite.py",
                                                             "test_browser.py", "test_figures.py", "test_data.py",
                                                             "test_driver_pendulum.py", "test_mechanics.py",
                                                             "test_motor.py", "test_ledger.py", "test_layout.py"}, uses
    assert all((REPO / t).is_file() for t in mutation.TESTS)


def test_a_default_argument_mutant_is_shown_by_its_signature_for_functions_and_methods():
    f = {"x_f__mutmut_orig": "def x_f__mutmut_orig(a, n=800):\n    return a",
         "x_f__mutmut_1": "def x_f__mutmut_1(a, n=801):\n    return a",
         "xǁCǁm__mutmut_orig": "def xǁCǁm__mutmut_orig(self, k=0):\n    return k",
         "xǁCǁm__mutmut_2": "def xǁCǁm__mutmut_2(self, k=1):\n    return k"}
    assert mutation.change(f, "rgo.design.x_f__mutmut_1") == "def (a, n=800): -> def (a, n=801):"
    assert mutation.change(f, "rgo.sim.xǁCǁm__mutmut_2") == "def (self, k=0): -> def (self, k=1):"


def test_caches_emptied_for_each_test_under_mutmut():
    """The harness's fixture empties every rgo cache (a cached grader's truth computed by the clean run would
    otherwise reach a mutant's run unrecomputed): filled here, emptied by the helper the fixture calls."""
    from conftest import _clear_rgo_caches

    from rgo import robust
    from rgo.course.assignments import realtime_replay
    robust.thesis_design()
    realtime_replay._run07b("min", (("seconds", 1.0),))
    assert robust._thesis_design.cache_info().currsize == 1
    assert realtime_replay._run07b.cache_info().currsize >= 1
    _clear_rgo_caches()
    assert robust._thesis_design.cache_info().currsize == 0
    assert realtime_replay._run07b.cache_info().currsize == 0


def test_a_module_of_a_subpackage_is_tallied_from_its_own_folder(tmp_path):
    """The course's modules live in subpackages (``course/assignments/drive_discretisation``): their results are
    read beside their copy, ``mutants/rgo/course/assignments/drive_discretisation.py.meta``."""
    d = tmp_path / "mutants" / "rgo" / "course" / "assignments"
    d.mkdir(parents=True)
    (d / "poly.py").write_text(SOURCE)
    (d / "poly.py.meta").write_text(json.dumps({"exit_code_by_key": {
        f"rgo.course.assignments.poly.x_f__mutmut_{k}": c for k, c in {1: 1, 2: 0, 3: 1, 4: 1, 5: 1}.items()}}))
    rows, survivors = mutation.tally(tmp_path, ["course/assignments/poly"])
    assert rows == [{"module": "course/assignments/poly", "mutants": 5, "killed": 4, "survived": 1, "equivalent": 0,
                     "score": "80.0"}]
    assert [s["mutant"] for s in survivors] == ["rgo.course.assignments.poly.x_f__mutmut_2"]


def test_a_module_of_a_subpackage_is_run_beside_the_whole_rest_of_its_package():
    """mutmut copies only the mutated files: a run on rgo/course/grading.py alone needs every other module of
    rgo/course, its assignments subpackage among them (grade.py imports it), and none of the mutated one; a folder
    with no mutated module is copied whole, one with some file by file."""
    copied = mutation._siblings(["course/grading"])
    assert "rgo/course/assignments" in copied and "rgo/course/grade.py" in copied
    assert "rgo/course/grading.py" not in copied
    on_disk = {str(p.relative_to(REPO)) for p in (REPO / "rgo" / "course").glob("*.py")}
    assert {c for c in copied if c.endswith(".py")} == on_disk - {"rgo/course/grading.py"}
    both = mutation._siblings(["course/grading", "course/assignments/youla"])
    assert "rgo/course/assignments" not in both and "rgo/course/assignments/youla.py" not in both
    assert "rgo/course/assignments/arx_structure.py" in both
    assert mutation._siblings(["design", "poly"]) == []
