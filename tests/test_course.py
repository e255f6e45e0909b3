"""The course kit as a teacher runs it: nbgrader releases every assignment, one assignment goes through nbgrader's
whole round trip (generate, autograde a full and a typical wrong submission, marks from the gradebook), and every
assignment's full and wrong submissions are scored part by part through the same graders without nbgrader's
gradebook (:func:`rgo.course.release.score`, checked against nbgrader on the round trip). Each assignment also runs with
another variant in its setup cell and its own output folder, in one kernel that serves every assignment: its
solutions must follow."""
import nbformat
import numpy as np
import pytest
from conftest import (
    NOTEBOOK_DIR,
    answered,
    data_digest,
    run_in_kernel,
    scores,
    shared_kernel,
    solution_answers,
    submit,
    variant_line,
)
from nbclient.exceptions import CellExecutionError

from rgo.course import grade, release

pytestmark = pytest.mark.course

ASSIGNMENTS = release.assignments(NOTEBOOK_DIR / "exercises")
IDS = [p.stem for p in ASSIGNMENTS]
#: the assignment that goes through nbgrader's whole round trip with three students' own variants: numeric parts, a
#: ranking and a multiple choice (the assignments that take a plant go through it with a teacher's plant)
ROUND_TRIP = "07b_realtime_replay"
# a typical wrong submission of each assignment: part -> what the student wrote in its answer cell (a part left
# out stays unanswered), and the marks it must get, part by part
WRONG = {
    "04_drive_discretisation": (
        {"a": "A, B = driver.closed_loop_matrices(Kp, Ki, motor, with_filter=False)\nanswer_a = (A, B)",
         "b": "answer_b = (np.eye(3) + A * Ts, B * Ts)           # Euler, not the exact hold",
         "c": "answer_c = np.linalg.eigvals(A)                   # the continuous poles",
         },                                                 # (d) left unanswered
        {"a": 2, "b": 0, "c": 0, "d": 0}),
    "05_arx_structure": (
        {"a": "answer_a = (4, 4, 2)",
         "b": "model = ident.arx(u[:n], y[:n], *answer_a, Ts)\nanswer_b = (model.A, model.B)",
         "c": "answer_c = {e: float(np.mean((grade.exercise_data(e)[1] - ident.simulate(*answer_b, "
              "grade.exercise_data(e)[0])) ** 2)) for e in variant['others']}   # the loss, not the fit",
         "d": "answer_d = 4"},
        {"a": 2, "b": 2, "c": 0, "d": 0}),
    "06a_sylvester_by_hand": (
        {"a": "answer_a = np.array([[1.0, A[1], A[2]], [1.0, B[2], 0.0], [0.0, B[1], B[2]]])   # transposed",
         "b": "answer_b = np.linalg.solve(answer_a, T[1:] - np.r_[A[1:], 0])",
         "c": "Am, Bm = rgo.data.orthosis_model(variant['model'])\n"
              "answer_c = design.sylvester(Am, Bm).shape          # without the integrator",
         "d": "Ai = design.with_integrator(Am)\nanswer_d = design.diophantine(Ai, Bm, "
              "design.poly_from_roots(grade.THESIS_ROOTS))"},
        {"a": 0, "b": 0, "c": 0, "d": 2}),
    "06b_closed_loop_poles": (
        {"a": "T = design.poly_from_roots(grade.THESIS_ROOTS)\nF, G = design.diophantine(Ai, B, T)\n"
              "r_y = design.closed_loop(Ai, B, F, G, design.precompensator(B, T), Ts, integral=True)['r->y']\n"
              "t, y = control.step_response(r_y, T=np.arange(400) * Ts)\n"
              "answer_a = (design.bandwidth_Hz(r_y, Ts), design.settling_time(t, np.ravel(y)))",
         "b": "answer_b = grade.THESIS_ROOTS                      # copied from the chapter",
         "c": "answer_c = design.l2_norm(design.diophantine(Ai, B, design.poly_from_roots(answer_b))[1])",
         "d": "answer_d = 'falls'"},
        {"a": 1, "b": 0, "c": 2, "d": 0}),
    "06c_youla_order": (
        {"a": "answer_a = design.youla(A_s, B_s, *design.diophantine(A_s, B_s, [1, -2, 1.48, -0.416]), 1)[2]"
              "   # the thesis's T",
         "b": "answer_b = [design.l2_norm(G0)] * (variant['max_np'] + 1)   # P never optimised",
         "c": "answer_c = 'falls'",
         "d": "answer_d = {'gain': 'rises', 'phase': 'falls', 'modulus': 'falls'}",
         "e": "answer_e = 'falls'"},
        {"a": 0, "b": 0, "c": 1, "d": 0, "e": 0}),
    "07a_model_mismatch": (
        {"a": "def holds(G, e):\n    A_t, B_t = rgo.data.orthosis_model(e)\n"
              "    w, lhs, rhs = design.mismatch_condition(Ai, B_h, design.with_integrator(A_t), B_t, G, T)\n"
              "    return bool(np.all(lhs < rhs))\n\nanswer_a = {e: holds(C['min'][1], e) for e in variant['others']}",
         "b": "answer_b = {e: robust.max_root_magnitude(A_h, B_h, *C['min'][:2]) < 1 for e in variant['others']}"
              "   # the design model, not the true plant",
         "c": "answer_c = {e: robust.max_root_magnitude(*rgo.data.orthosis_model(e), *C[variant['order']][:2]) "
              "for e in variant['others']}",
         "d": "answer_d = 'B'"},
        {"a": 2, "b": 0, "c": 2, "d": 0}),
    "07b_realtime_replay": (
        {"a": "runs = {k: sim.realtime_loop(sim.FrictionLeg(A1, B1), *C[k][:2], ref) for k in variant['orders']}\n"
              "answer_a = {k: float(np.std(run.u)) for k, run in runs.items()}   # the RMS, not the total variation",
         "b": "answer_b = ['min', 'np3', 'np6']                # the order of the list, not of smoothness",
         "c": "answer_c = {k: run.tracking_rms for k, run in runs.items()}",
         },                                                 # (d) left unanswered
        {"a": 0, "b": 0, "c": 2, "d": 0}),
}


def test_every_assignment_has_a_typical_wrong_submission():
    assert {p.stem for p in ASSIGNMENTS} == set(WRONG) == set(grade.ASSIGNMENTS)
    for name, (_answers, marks) in WRONG.items():
        assert set(marks) == set(grade.ASSIGNMENTS[name].parts), name
        assert 0 < sum(marks.values()) < grade.ASSIGNMENTS[name].points, f"{name}: the wrong submission must lose " \
                                                                          "some points and keep some"


@pytest.fixture(scope="module")
def released(tmp_path_factory):
    """A course with every assignment, released by one ``nbgrader generate_assignment "*"``: the four that take a
    plant with a teacher's own in the setup cell (:data:`ROUND_TRIP_ORDERS`), the others as the workbook has them.
    Returns the course, the released notebooks and the course's sources."""
    root = tmp_path_factory.mktemp("nbgrader") / "course"
    names = release.setup(root, NOTEBOOK_DIR / "exercises")
    sources = {}
    for name in names:
        p = root / "source" / name / f"{name}.ipynb"
        sources[name] = nbformat.read(p, as_version=4)
        if name in ROUND_TRIP_ORDERS:
            sources[name] = with_variant(sources[name], teacher_variant(name, ROUND_TRIP_ORDERS[name]))
            nbformat.write(sources[name], p)
    out = release.generate_all(root)
    assert sorted(out) == sorted(names) == IDS
    return root, {name: nbformat.read(path, as_version=4) for name, path in out.items()}, sources


@pytest.mark.xdist_group("nbgrader")      # one course directory, on one worker
def test_nbgrader_releases_every_assignment_as_make_exercises_does(released):
    _, out, sources = released
    for path in ASSIGNMENTS:
        ours = release.student_version(sources[path.stem])
        assert [c.source for c in out[path.stem].cells] == [c.source for c in ours.cells], path.stem
        assert not any("BEGIN SOLUTION" in c.source or "HIDDEN TESTS" in c.source for c in out[path.stem].cells)


#: the teacher's plant each assignment that takes one has in the round trip: first and second order
ROUND_TRIP_ORDERS = {"06a_sylvester_by_hand": 1, "06c_youla_order": 1, "06b_closed_loop_poles": 2,
                     "07a_model_mismatch": 2}
#: a wrong submission of each of them on the teacher's plant (parts left out are the solution's)
PLANT_WRONG = {"06a_sylvester_by_hand": {"a": "answer_a = np.eye(3)", "c": "answer_c = (9, 9)"},
               "06b_closed_loop_poles": {"b": "answer_b = [0.5, 0.4]", "d": "answer_d = 'falls'"},
               "06c_youla_order": {"b": "answer_b = [design.l2_norm(G0)] * (variant['max_np'] + 1)",
                                   "c": "answer_c = 'rises'"},
               "07a_model_mismatch": {"d": "answer_d = 'B'"}}


@pytest.fixture(scope="module")
def graded(released):
    """One ``nbgrader autograde "*"`` of the course: three students of the class hand in :data:`ROUND_TRIP` (alice
    the full solution for her own variant, carol alice's numbers copied, dave a typical wrong submission); fred, on
    the teacher's plant of each assignment that takes one, the solution in every part but those of
    :data:`PLANT_WRONG`, which are wrong (one notebook per assignment shows both what a right part and what a wrong
    part gets; the solution of every part on a teacher's plant is scored in
    ``test_the_solution_follows_a_teachers_plant_of_any_order``, by :func:`rgo.course.release.score`, which the round
    trip shows agrees with nbgrader). Returns what the tests read."""
    root, out, sources = released
    path = NOTEBOOK_DIR / "exercises" / f"{ROUND_TRIP}.ipynb"
    copied = {k: f"answer_{k} = {_literal(v)}" for k, v in solution_answers(path, "alice").items()}
    submissions = {"alice": answered(out[ROUND_TRIP], sources[ROUND_TRIP]),
                   "carol": answered(out[ROUND_TRIP], sources[ROUND_TRIP], copied),
                   "dave": answered(out[ROUND_TRIP], sources[ROUND_TRIP], WRONG[ROUND_TRIP][0])}
    for student, nb in submissions.items():
        submit(root, student, ROUND_TRIP, nb)
    for name in ROUND_TRIP_ORDERS:
        submit(root, "fred", name, _with_wrong(out[name], sources[name], PLANT_WRONG[name]))
    printed = release.nbgrader(root, "autograde", "*", "--force")
    return root, sources, submissions, printed


def _with_wrong(released_nb, source, wrong):
    """A submission with the solution in every answer cell but the parts of ``wrong``, which hold its code."""
    solutions = {c.metadata.nbgrader.grade_id[len("answer-"):]: c.source for c in source.cells
                 if c.metadata.get("nbgrader", {}).get("solution") and
                 c.metadata.nbgrader.grade_id.startswith("answer-")}
    return answered(released_nb, source, {**solutions, **wrong})


def _expected(name):
    return ({f"test-{k}": p.points for k, p in grade.ASSIGNMENTS[name].parts.items()},
            {f"test-{k}": v for k, v in WRONG[name][1].items()})


def _literal(v):
    """Python source for a value as a student would type it in (arrays as lists, numpy numbers as floats)."""
    if isinstance(v, np.ndarray):
        return repr(v.tolist())
    if isinstance(v, np.generic):
        return repr(v.item())
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k!r}: {_literal(x)}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        inner = ", ".join(_literal(x) for x in v)
        return f"({inner},)" if isinstance(v, tuple) else f"[{inner}]"
    return repr(v)


@pytest.mark.xdist_group("nbgrader")
def test_nbgrader_round_trip(graded):
    """Generate, submit, autograde, read the gradebook, with three students of the class: alice hands in the full
    solution, run for her own variant; carol hands in alice's numbers, copied; dave a typical wrong submission.
    nbgrader grades each submission against its own student's variant (it runs them in ``autograded/<student>/``,
    and the released notebooks take the student from there): alice gets full marks, carol loses every numeric part,
    dave some. :func:`rgo.course.release.score` agrees with nbgrader on all three."""
    root, sources, submissions, printed = graded
    path = NOTEBOOK_DIR / "exercises" / f"{ROUND_TRIP}.ipynb"
    variants = {s: grade.variant(ROUND_TRIP, s) for s in ("alice", "carol", "dave")}
    assert len({repr(v) for v in variants.values()}) == 3, "each student must get a variant of their own"
    assert "SAWarning" not in printed and "Autograding" in printed, "the terminal shows nbgrader's own lines only"
    full, _ = _expected(ROUND_TRIP)
    numeric = [f"test-{k}" for k, p in grade.ASSIGNMENTS[ROUND_TRIP].parts.items() if p.kind == "numeric"]
    assert scores(root, ROUND_TRIP, "alice") == pytest.approx(full), "a full solution gets full marks"
    carol = scores(root, ROUND_TRIP, "carol")
    assert all(carol[t] == 0 for t in numeric), f"alice's numbers, copied, must not pass carol's variant: {carol}"
    assert release.score(submissions["carol"], sources[ROUND_TRIP], path.parent, student="alice") == \
        pytest.approx(full), "carol's copy is alice's right answers"
    dave = scores(root, ROUND_TRIP, "dave")
    assert 0 < sum(dave.values()) < sum(full.values())
    for student, nb in submissions.items():
        assert release.score(nb, sources[ROUND_TRIP], path.parent, student=student) == \
            scores(root, ROUND_TRIP, student), f"rgo.course.release.score and nbgrader disagree on {student}'s submission"


@pytest.mark.xdist_group("nbgrader")
@pytest.mark.parametrize("name", sorted(ROUND_TRIP_ORDERS))
def test_nbgrader_grades_a_teachers_plant(graded, name):
    """The assignments that take a plant, with the teacher's first- or second-order plant in the setup cell: the
    submission wrong in the parts of :data:`PLANT_WRONG` loses them (and the parts built on them), nbgrader's score of each
    part is :func:`rgo.course.release.score`'s (which gives the solution on such a plant full marks:
    ``test_the_solution_follows_a_teachers_plant_of_any_order``), and no check cell raises (a wrong answer fails its
    assertion)."""
    root, sources, _, _ = graded
    fred = scores(root, name, "fred")
    full = {f"test-{k}": p.points for k, p in grade.ASSIGNMENTS[name].parts.items()}
    assert set(fred) == set(full), f"{name}: nbgrader graded other cells: {sorted(fred)}"
    assert all(fred[f"test-{k}"] == 0 for k in PLANT_WRONG[name]), f"{name}: a wrong part scored: {fred}"
    assert sum(fred.values()) < sum(full.values()), f"{name}: {fred}"
    submitted = nbformat.read(root / "submitted" / "fred" / name / f"{name}.ipynb", as_version=4)
    assert release.score(submitted, sources[name], NOTEBOOK_DIR / "exercises", student="fred") == fred, \
        f"{name}: rgo.course.release.score and nbgrader disagree on the teacher's plant"
    done = nbformat.read(root / "autograded" / "fred" / name / f"{name}.ipynb", as_version=4)
    errors = [o for c in done.cells if c.metadata.get("nbgrader", {}).get("grade") for o in c.get("outputs", [])
              if o.get("output_type") == "error" and o.get("ename") != "AssertionError"]
    assert not errors, f"{name}: a check cell raised {errors[0]['ename']}: {errors[0]['evalue']}"


#: the class whose variants the solutions must solve, assignment by assignment
CLASS = [f"s{i:04d}" for i in range(16)]


@pytest.mark.parametrize("path", ASSIGNMENTS, ids=IDS)
def test_each_student_gets_a_variant_of_their_own_that_the_solution_solves(path):
    """A class of 16: their variants differ (a few may coincide by chance, never most), and the solution, run for
    the first eight students' variants as the autograder runs it, gets full marks in every one (300 variants' shapes
    and three variants' tolerances are checked in tests/test_kit.py)."""
    source = nbformat.read(path, as_version=4)
    submission = answered(release.student_version(source), source)
    full, _ = _expected(path.stem)
    variants = {s: repr(grade.variant(path.stem, s)) for s in CLASS}
    assert len(set(variants.values())) >= len(CLASS) // 2, f"{path.stem}: too few distinct variants"
    for s in CLASS[:8]:
        assert release.score(submission, source, path.parent, student=s) == pytest.approx(full), \
            f"{path.stem}: the solution fails {s}'s variant {variants[s]}"


@pytest.mark.parametrize("path", ASSIGNMENTS, ids=IDS)
def test_full_and_wrong_submissions_score_part_by_part(path):
    """Every assignment's full solution gets every point and its typical wrong submission exactly the listed marks,
    through the graders and the hidden tests, scored as nbgrader scores (:func:`rgo.course.release.score`)."""
    source = nbformat.read(path, as_version=4)
    students = release.student_version(source)      # nbgrader's release of it (test above)
    full, wrong = _expected(path.stem)
    assert release.score(answered(students, source), source, path.parent) == pytest.approx(full), \
        "the full solution must get full marks"
    assert release.score(answered(students, source, WRONG[path.stem][0]), source, path.parent) == \
        pytest.approx(wrong)


# another variant per assignment, as a teacher would set it in the setup cell: the solutions must follow it
OTHER = {
    "04_drive_discretisation": {"Kp": 14.0, "Ki": 25000.0, "Ts": 0.002},
    "05_arx_structure": {"exp": 1, "others": (2, 4), "split": 0.6},    # the thesis's own experiment, as a teacher may fix it
    "06a_sylvester_by_hand": {"A": [1.0, -1.5, 0.56], "B": [0.0, 0.5, 0.3], "roots": [0.3, 0.6 + 0.2j, 0.6 - 0.2j],
                              "model": 5},
    "06b_closed_loop_poles": {"bandwidth_Hz": (0.6, 0.8), "settling_s": 1.2, "overshoot_pct": 1.0,
                              "model": {"A": [1.0, -1.9, 1.18, -0.24], "B": [0.0, 0.0, 0.1, 0.05], "Ts": 0.05},
                              "factor": 0.8},                      # a plant of the teacher's own
    "06c_youla_order": {"small_roots": [0.6, 0.4 + 0.4j, 0.4 - 0.4j], "roots": [0.85, 0.8, -0.3, 0.5 + 0.5j,
                                                                                 0.5 - 0.5j], "model": 2, "max_np": 3},
    "07a_model_mismatch": {"design_model": 1, "order": "np6", "roots": [0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j],
                           "others": (2, 3, 4, 5)},
    "07b_realtime_replay": {"replay": {"kind": "sine", "f_Hz": 0.1, "amplitude": 2.0, "seconds": 30.0},
                            "orders": ("np1", "np6")},   # two controllers, as a teacher may fix it
}


def with_variant(nb, variant):
    """The notebook with its setup cell's ``variant = {...}`` replaced (as a teacher edits the source)."""
    out = nbformat.from_dict(nb)
    cell, node = variant_line(out)
    lines = cell.source.splitlines()
    lines[node.lineno - 1: node.end_lineno] = [f"variant = {variant!r}"]
    cell.source = "\n".join(lines)
    return out


@pytest.fixture(scope="module")
def kernel():
    """One kernel for the assignments' runs (as for the variants and the invalid values in test_parameters)."""
    with shared_kernel(NOTEBOOK_DIR / "exercises") as client:
        yield client


@pytest.mark.parametrize("path", ASSIGNMENTS, ids=IDS)
def test_the_solution_follows_another_variant(path, kernel, tmp_path):
    """Run as a teacher's copy would be: another variant in the setup cell, its own output folder (the assignments'
    only parameter, injected as papermill does). Every check must say correct and every hidden test pass (a failing
    cell raises), and data/ is left alone."""
    nb = with_variant(nbformat.read(path, as_version=4), OTHER[path.stem])
    before = data_digest()
    try:
        out = run_in_kernel(kernel, nb, {"output_dir": str(tmp_path)}, path.parent)
    except CellExecutionError as exc:
        pytest.fail(f"{path.stem} under {OTHER[path.stem]}: {exc.ename}: {exc.evalue}", pytrace=False)
    assert data_digest() == before, f"running {path.stem} changed data/"
    checks = [c for c in out.cells if c.metadata.get("nbgrader", {}).get("grade")]
    assert checks and all(": correct" in "".join(o.get("text", "") for o in c.outputs) for c in checks)
    assert any(f"variant = {OTHER[path.stem]!r}" in c.source for c in out.cells)
    assert not (tmp_path / "ledger.d").exists(), "an assignment keeps no ledger"


# ------------------------------------------------------------------ a teacher's plant of any order (issue 33)
#: plants of a teacher's own, of first, second and third order: with the controller's integrator they take 2, 4
#: and (of the thesis's five) 5 closed-loop roots
TEACHER_PLANTS = {1: {"A": [1.0, -0.8], "B": [0.0, 0.5], "Ts": 0.1},
                  2: {"A": [1.0, -1.5, 0.7], "B": [0.0, 1.0, 0.5], "Ts": 0.1},
                  3: {"A": [1.0, -1.9, 1.18, -0.24], "B": [0.0, 0.0, 0.1, 0.05], "Ts": 0.05}}
#: the assignments whose variant names a plant, and the setting that does
WITH_PLANT = {"06a_sylvester_by_hand": "model", "06b_closed_loop_poles": "model", "06c_youla_order": "model",
              "07a_model_mismatch": "design_model"}


def _spec_on(plant):
    """A 06b specification that roots of the solution's kind meet on ``plant``: the bandwidth, settling and
    overshoot of its candidate r = 0.7 widened by 10 to 20 % (computed here by the loop's own step response)."""
    import control

    from rgo import design
    roots = grade.placeable([0.7, 0.65, -0.5, 0.6 * np.exp(0.4j), 0.6 * np.exp(-0.4j)], plant)
    A, B, Ts = np.array(plant["A"]), np.array(plant["B"]), plant["Ts"]
    Ai, T = design.with_integrator(A), design.poly_from_roots(roots)
    F, G = design.diophantine(Ai, B, T)
    r_y = design.closed_loop(Ai, B, F, G, design.precompensator(B, T), Ts, integral=True)["r->y"]
    t, y = control.step_response(r_y, T=np.arange(400) * Ts)
    y = np.ravel(y)
    bw = design.bandwidth_Hz(r_y, Ts)
    return {"bandwidth_Hz": (round(bw / 1.15, 3), round(bw * 1.15, 3)),
            "settling_s": round(design.settling_time(t, y) * 1.2 + Ts, 3),
            "overshoot_pct": float(np.ceil(max(0.0, 100 * (y.max() - 1)) + 1)), "factor": 0.85}


def teacher_variant(name, order):
    """The standard variant of an assignment with the teacher's plant of ``order`` in it."""
    plant = TEACHER_PLANTS[order]
    extra = _spec_on(plant) if name == "06b_closed_loop_poles" else {}
    return {**grade.ASSIGNMENTS[name].variant, **extra, WITH_PLANT[name]: plant}


def test_the_assignments_that_take_a_plant_are_those_whose_variant_names_one():
    named = {n for n, a in grade.ASSIGNMENTS.items() if {"model", "design_model"} & set(a.variant)}
    assert named == set(WITH_PLANT)


@pytest.mark.parametrize("name, order", [(n, k) for n in sorted(WITH_PLANT) for k in sorted(TEACHER_PLANTS)])
def test_the_solution_follows_a_teachers_plant_of_any_order(name, order, kernel, tmp_path):
    """The solution, with a teacher's plant of first, second or third order in the setup cell, runs to the end
    (no cell raises) and every check says correct; the setup cell of 06b says how many roots the plant takes.
    (The nbgrader round trip grades, on its pair of each, a submission wrong in some parts.)"""
    path = NOTEBOOK_DIR / "exercises" / f"{name}.ipynb"
    variant = teacher_variant(name, order)
    nb = with_variant(nbformat.read(path, as_version=4), variant)
    try:
        out = run_in_kernel(kernel, nb, {"output_dir": str(tmp_path)}, path.parent)
    except CellExecutionError as exc:
        pytest.fail(f"{name} with a plant of order {order}: {exc.ename}: {exc.evalue}", pytrace=False)
    checks = [c for c in out.cells if c.metadata.get("nbgrader", {}).get("grade")]
    said = ["".join(o.get("text", "") for o in c.outputs) for c in checks]
    assert checks and all(": correct" in s for s in said), "\n".join(s for s in said if ": correct" not in s)
    if name == "06b_closed_loop_poles":
        takes = {1: 2, 2: 4, 3: 5}[order]
        assert any(f"it takes {takes} closed-loop roots" in "".join(o.get("text", "") for o in c.outputs)
                   for c in out.cells if c.cell_type == "code")


#: answers of every kind a student may hand in, right shape or not
ODD = [None, "abc", 3, [0.5], [[1.0, 2.0], [3.0]], {"x": 1}, (1.0, 2.0), [0.5, 1.5], [0.5 + 0.2j], float("nan")]


@pytest.mark.parametrize("order", sorted(TEACHER_PLANTS))
@pytest.mark.parametrize("name", sorted(WITH_PLANT))
def test_no_check_raises_on_a_teachers_plant_whatever_the_answer(name, order):
    variant = teacher_variant(name, order)
    for k, part in grade.ASSIGNMENTS[name].parts.items():
        for answer in ODD:
            extra = {"roots": [0.5, 0.4]} if part.carries else {}
            fb = grade.check(name, k, answer, **extra, **variant)      # raises nothing
            assert not fb.ok or answer is not None, (k, answer)
            assert str(fb).startswith(f"{name} ({k}): ")


def test_a_variant_whose_plant_is_not_one_is_said_in_every_check():
    fb = grade.check("06b_closed_loop_poles", "a", (0.5, 1.0), model={"A": [2.0, -0.5], "B": [0.0, 1.0], "Ts": 0.1})
    assert not fb.ok and "this variant cannot be graded: variant setting model" in str(fb) and "monic" in str(fb)
    fb = grade.check("06c_youla_order", "b", [1.0] * 5, model={"A": [1.0, -0.5], "B": [0.0, 1.0, -0.5], "Ts": 0.1})
    assert not fb.ok and "cannot be graded on this variant" in str(fb) and "common root at z = 0.5" in str(fb)
