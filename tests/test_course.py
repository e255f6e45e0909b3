"""The course kit as a teacher runs it: nbgrader generates each assignment, autogrades a full solution and a
typical wrong submission, and the marks come out part by part as expected."""
import nbformat
import pytest
from conftest import NOTEBOOK_DIR, variant_line

from rgo import course, grade, kit

ASSIGNMENTS = course.assignments(NOTEBOOK_DIR / "exercises")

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
         "b": "model = ident.arx(u[:half], y[:half], *answer_a)\nanswer_b = (model.A, model.B)",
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
        {"a": "m = grade.step_metrics(grade.THESIS_ROOTS)\nanswer_a = (m['bandwidth_Hz'], m['settling_s'])",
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
         "b": "answer_b = 'min'",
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


@pytest.mark.parametrize("path", ASSIGNMENTS, ids=[p.stem for p in ASSIGNMENTS])
def test_nbgrader_round_trip(path, tmp_path):
    name = path.stem
    root = tmp_path / "course"
    course.setup(root, NOTEBOOK_DIR / "exercises")
    release = nbformat.read(course.generate(root, name), as_version=4)
    source = nbformat.read(path, as_version=4)

    # nbgrader's release is what make exercises hands out
    ours = kit.student_version(source)
    assert [c.source for c in release.cells] == [c.source for c in ours.cells]
    assert not any("BEGIN SOLUTION" in c.source or "HIDDEN TESTS" in c.source for c in release.cells)

    answers, expected = WRONG[name]
    course.submit(root, "full", name, course.answered(release, source))
    course.submit(root, "wrong", name, course.answered(release, source, answers))
    course.autograde(root, name)

    maximum = {f"test-{k}": p.points for k, p in grade.ASSIGNMENTS[name].parts.items()}
    assert course.scores(root, name, "full") == pytest.approx(maximum), "the full solution must get full marks"
    assert course.scores(root, name, "wrong") == pytest.approx({f"test-{k}": v for k, v in expected.items()})


# another variant per assignment, as a teacher would set it in the setup cell: the solutions must follow it
OTHER = {
    "04_drive_discretisation": {"Kp": 14.0, "Ki": 25000.0, "Ts": 0.002},
    "05_arx_structure": {"exp": 1, "others": (2, 4)},
    "06a_sylvester_by_hand": {"A": [1.0, -1.5, 0.56], "B": [0.0, 0.5, 0.3], "roots": [0.3, 0.6 + 0.2j, 0.6 - 0.2j],
                              "model": 5},
    "06b_closed_loop_poles": {"bandwidth_Hz": (0.6, 0.8), "settling_s": 1.2, "overshoot_pct": 1.0},
    "06c_youla_order": {"small_roots": [0.6, 0.4 + 0.4j, 0.4 - 0.4j], "roots": [0.85, 0.8, -0.3, 0.5 + 0.5j,
                                                                                 0.5 - 0.5j], "model": 2, "max_np": 3},
    "07a_model_mismatch": {"design_model": 1, "order": "np6", "roots": [0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j],
                           "others": (2, 3, 4, 5)},
    "07b_realtime_replay": {"replay": {"kind": "sine", "f_Hz": 0.1, "amplitude": 2.0, "seconds": 30.0},
                            "orders": ("np1", "np6")},
}


def with_variant(nb, variant):
    """The notebook with its setup cell's ``variant = {...}`` replaced (as a teacher edits the source)."""
    out = nbformat.from_dict(nb)
    cell, node = variant_line(out)
    lines = cell.source.splitlines()
    lines[node.lineno - 1: node.end_lineno] = [f"variant = {variant!r}"]
    cell.source = "\n".join(lines)
    return out


@pytest.mark.parametrize("path", ASSIGNMENTS, ids=[p.stem for p in ASSIGNMENTS])
def test_the_solution_follows_another_variant(path, tmp_path):
    from nbclient import NotebookClient
    nb = with_variant(nbformat.read(path, as_version=4), OTHER[path.stem])
    NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}).execute()
    checks = [c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")]
    assert checks and all(": correct" in "".join(o.get("text", "") for o in c.outputs) for c in checks)
    assert f"variant = {OTHER[path.stem]!r}" in nb.cells[2].source
