"""Notebook conventions (each enforced here) and the thesis runs of every chapter notebook checked."""
import ast
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import numpy as np
import pytest
from conftest import NOTEBOOK_DIR, ROOT, chapter_notebooks

from rgo import data
from rgo.workbook import ledger, notebook

NOTEBOOKS = chapter_notebooks()
IDS = [str(p.relative_to(NOTEBOOK_DIR)) for p in NOTEBOOKS]
NAME = re.compile(r"^\d\d[a-z]?_[a-z0-9_]+\.ipynb$")


def _read(p):
    return nbformat.read(p, as_version=4)


def _parameters_cells(nb):
    return [i for i, c in enumerate(nb.cells) if "parameters" in c.metadata.get("tags", [])]


def test_there_are_notebooks():
    assert NOTEBOOKS, "no notebooks found"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_file_name_is_chapter_ordered(path):
    assert NAME.match(path.name), f"{path.name}: name notebooks NN[a-z]_title.ipynb (e.g. 03_mechanics.ipynb)"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_first_cell_names_the_sections_reproduced(path):
    first = _read(path).cells[0]
    assert first.cell_type == "markdown", "the first cell must be markdown"
    assert first.source.startswith("# "), "the first cell must open with the chapter's title"
    assert re.search(r"§\s?\d+(\.\d+)*", first.source), "the first cell must name the thesis sections reproduced (§...)"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_one_parameters_cell_of_literals(path):
    nb = _read(path)
    idx = _parameters_cells(nb)
    assert len(idx) == 1, f"{len(idx)} cells tagged 'parameters'; exactly one is required"
    cell = nb.cells[idx[0]]
    assert cell.cell_type == "code"
    names = []
    for node in ast.parse(cell.source).body:
        assert isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name), \
            f"parameters cell may only assign literals to names: {ast.unparse(node)}"
        ast.literal_eval(node.value)   # raises if not a literal
        names.append(node.targets[0].id)
    assert "output_dir" in names
    code = "\n".join(c.source for c in nb.cells if c.cell_type == "code")
    if re.search(r"random|default_rng|seed", code.replace(cell.source, "")):
        assert "seed" in names, "a notebook that uses randomness takes `seed` as a parameter"
    after = nb.cells[idx[0] + 1]
    assert "notebook.start(" in after.source, \
        "the cell after the parameters cell must call notebook.start(<notebook>, globals()) (rgo.workbook.notebook)"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_committed_stripped(path):
    nb = _read(path)
    assert "papermill" not in nb.metadata, "notebook metadata holds papermill data"
    for i, c in enumerate(nb.cells):
        # tags (papermill's parameters cell) and, in the assignments only, nbgrader's cell metadata
        allowed = {"tags", "nbgrader"} if path.parent.name == "exercises" else {"tags"}
        assert set(c.metadata) <= allowed, f"cell {i} carries metadata {sorted(c.metadata)} (strip it)"
        assert "injected-parameters" not in c.metadata.get("tags", []), f"cell {i} is a papermill injected cell"
        if c.cell_type == "code":
            assert not c.outputs, f"cell {i} has outputs: commit notebooks stripped"
            assert c.execution_count is None, f"cell {i} has an execution count"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_no_absolute_paths_magics_or_typed_thesis_values(path):
    for i, c in enumerate(_read(path).cells):
        if c.cell_type != "code":
            continue
        assert not re.search(r"""["'](/|~|[A-Za-z]:\\)""", c.source), f"cell {i}: absolute path in a string"
        assert not re.search(r"^\s*[%!]", c.source, re.M), f"cell {i}: IPython magic or shell escape"
        assert not re.search(r"thesis\s*=\s*[-+]?[\d.]", c.source), \
            f"cell {i}: a thesis value typed in; take it from rgo.data"
        assert "sys.path" not in c.source, f"cell {i}: sys.path hack"


def test_no_two_notebooks_write_the_same_figure_or_table():
    seen = {}
    for path in NOTEBOOKS:
        src = "\n".join(c.source for c in _read(path).cells if c.cell_type == "code")
        for kind, number in re.findall(r"save_(figure|table)\([^\n]*?\"(\d+\.x?\d+[a-z]?)\"", src):
            key = (kind, number)
            assert key not in seen or seen[key] == path.name, f"{kind} {number} is written by {seen.get(key)} and {path.name}"
            seen[key] = path.name
    assert ("table", "3.2") in seen and ("figure", "3.7") in seen   # literal numbers only; loops are checked by their names


@pytest.fixture(scope="session")
def executed(tmp_path_factory):
    """The thesis runs of the chapter notebooks: those of `make figures` (RGO_BUILD), or run here if there are none.

    `make test` runs `make figures` first, so the tests check its build instead of paying for every notebook twice.
    Run alone (`pytest` without make), the fixture executes the chapter notebooks itself with rgo.workbook.runner, as make
    does, into a temporary build folder. The course kit's notebooks are run by tests/test_parameters.py.
    """
    build = os.environ.get("RGO_BUILD")
    chapters = [p for p in NOTEBOOKS if p.parent == NOTEBOOK_DIR]
    results = {}
    if build and all((Path(build) / "notebooks" / p.name).is_file() for p in chapters):
        out = Path(build)
        for p in chapters:
            results[p.name] = None
        return out, results
    out = tmp_path_factory.mktemp("build")
    for p in chapters:
        r = subprocess.run([sys.executable, "-m", "rgo.workbook.runner", "run", str(p), str(out / "notebooks" / p.name),
                            "--build", str(out)], capture_output=True, text=True)
        results[p.name] = None if r.returncode == 0 else r.stdout + r.stderr
    return out, results


@pytest.mark.notebook
@pytest.mark.parametrize("path", [p for p in NOTEBOOKS if p.parent == NOTEBOOK_DIR],
                         ids=[p.name for p in NOTEBOOKS if p.parent == NOTEBOOK_DIR])
def test_notebook_executes_and_writes_its_ledger(executed, path):
    out, results = executed
    if results[path.name] is not None:
        pytest.fail(f"{path.name}: {results[path.name]}", pytrace=False)
    nb = nbformat.read(out / "notebooks" / path.name, as_version=4)
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors, f"{path.name}: the executed notebook holds an error: {errors[0].ename}"
    assert not (out / "ledger.d" / f"{path.stem}.run.json").exists(), "the build holds a variant run"
    if path.stem in notebook.OWN_DATA:      # another rig's recording: no thesis claim, and no ledger part
        assert not (out / "ledger.d" / f"{path.stem}.csv").exists(), f"{path.stem} wrote a part of the thesis's ledger"
        return
    rows = ledger.read(out / "ledger.d" / f"{path.stem}.csv")
    assert rows, "no claims recorded"
    for r in rows:
        if r["status"] != "reproduced":
            assert r["note"].strip(), f"{r['id']}: a {r['status']} without a note"
        assert not r["note"].startswith("VARIANT"), f"{r['id']}: a variant claim in the thesis build"


@pytest.mark.notebook
def test_runs_write_nothing_into_data(executed, root):
    out, results = executed
    for p in sorted((out / "deps").glob("*.json")):
        rec = json.loads(p.read_text())
        inside = [o for o in rec["outputs"] if Path(o).parts[:1] == ("data",) or o.startswith(str(root / "data"))]
        assert not inside, f"{p.stem} wrote into data/: {inside}"
        assert rec["outputs"], f"{p.stem} recorded no outputs"


@pytest.mark.notebook
def test_each_run_records_what_make_must_rebuild_it_on(executed, root):
    """The make rules of each run name files that exist, by their paths in the repository: the rgo modules it
    imported (those of the methods at the top as well as the rooms') and the data it read. A module named by a
    wrong path would make every notebook run again at every make, and an edit of rgo/design.py none."""
    out, results = executed
    records = {p.stem: json.loads(p.read_text()) for p in sorted((out / "deps").glob("*.json"))}
    assert records, "no run records"
    for name, rec in records.items():
        for f in rec["modules"] + rec["inputs"]:
            assert not Path(f).is_absolute() and (root / f).is_file(), f"{name}: {f} is not a file of the repository"
    assert {"rgo/design.py", "rgo/poly.py", "rgo/workbook/ledger.py"} <= set(records["06_pole_placement"]["modules"])


@pytest.mark.notebook
def test_every_printed_value_is_claimed(executed):
    out, results = executed
    failed = [n for n, r in results.items() if r is not None]
    if failed:
        pytest.skip(f"{failed} failed; reported by their own tests")
    ids = {r["id"] for p in (out / "ledger.d").glob("*.csv") for r in ledger.read(p)}
    missing = set(data.printed_ids()) - ids
    assert not missing, f"printed values in data/thesis/printed_values.csv never claimed: {sorted(missing)}"


#: the OCR text the transcriptions were read from (not part of the repository: the workbook carries the thesis's
#: numbers, not its prose); RGO_THESIS_TEXT names another copy
THESIS_TEXT = Path(os.environ.get("RGO_THESIS_TEXT", ROOT.parent / "shared" / "thesis" / "000_0157d48d50bd08c6.txt"))
#: a number as the OCR writes it: digits with thousands commas or a decimal point
_NUMBER = re.compile(r"\d[\d,]*\.?\d*|\.\d+")


def _significant(digits: str) -> str:
    """The significant digits of a number's text (no sign, point, commas, leading or trailing zeros): the same for
    0.0550 and 0.055, for 40 in "40 * 10^{6}" and 40000000."""
    return digits.replace(",", "").replace(".", "").strip("0") or "0"


@pytest.mark.notebook
@pytest.mark.skipif(not THESIS_TEXT.is_file(), reason=f"the thesis's OCR text is not at {THESIS_TEXT} (RGO_THESIS_TEXT)")
def test_every_claim_cites_the_line_that_prints_its_number(executed):
    """A reader holding the thesis finds each number on the OCR line its claim cites: the line holds a number with
    the printed value's significant digits, or, for a value the thesis says in words, the words the claim's
    quantity quotes ('no overshoots')."""
    out, results = executed
    ocr = THESIS_TEXT.read_text(encoding="utf-8", errors="replace").split("\n")
    rows = [r for p in sorted((out / "ledger.d").glob("*.csv")) for r in ledger.read(p)]
    assert rows, "no claims in the build"
    astray = []
    for r in rows:
        cited = re.findall(r"OCR lines? (\d+)(?:-(\d+))?", r["source"])
        assert cited, f"{r['id']}: its source {r['source']!r} cites no OCR line"
        first, last = int(cited[0][0]), int(cited[0][1] or cited[0][0])
        text = " ".join(ocr[first - 1:last])
        mantissa = f"{abs(float(r['thesis_value'])):.10g}".split("e")[0]
        words = re.findall(r"'([^']+)'", r["quantity"])
        if _significant(mantissa) not in {_significant(n) for n in _NUMBER.findall(text)} and \
                not any(w in text for w in words):
            astray.append(f"{r['id']} ({r['thesis_value']}, {r['source']})")
    assert not astray, f"{len(astray)} claims cite a line without their number: {astray[:8]}"


def _claims_of(executed, *stems):
    """The built ledger's claims of these notebooks, by id; the test skipped if one of them failed (its own test
    reports that)."""
    out, results = executed
    for stem in stems:
        if results.get(f"{stem}.ipynb") is not None:
            pytest.skip(f"{stem} failed; reported by its own test")
    return {r["id"]: r for stem in stems for r in ledger.read(out / "ledger.d" / f"{stem}.csv")}


@pytest.mark.notebook
def test_table_6_on_the_printed_model_is_judged_by_the_corners_of_its_rounding_box(executed):
    """Independently of the ledger's first-order interval (``input_spread``): every corner of the box of models that
    print as Table 5.3's model 1 (its eight coefficients +- 0.00005: 2^8 models) is designed, and a claim on the
    printed model reproduces exactly when its number's range over the corners meets the printed number's half
    unit; the ledger's interval holds that range."""
    import itertools

    import numpy as np

    from rgo import design
    rows = _claims_of(executed, "06_pole_placement")
    tab = data.thesis_table("tables_6_1_to_6_3")
    terms = [(r.controller, r.poly, int(r["index"])) for _, r in tab.iterrows()]
    T = design.poly_from_roots(data.closed_loop_roots())
    x0 = np.array([float(data.cell("table_5_3", c, exp=1)) for c in ("a2", "a3", "a4", "a5", "b2", "b3", "b4", "b5")])
    corners = np.array([design.family_terms(design.with_integrator(np.r_[1.0, x[:4]]), np.r_[0.0, 0.0, x[4:]], T,
                                            terms, 7)
                        for x in (x0 + 5e-5 * np.array(s) for s in itertools.product((-1, 1), repeat=8))])
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    wrong = []
    for (name, p_, k), a, b in zip(terms, lo, hi):
        r = rows[f"table-6-printed-{name}-{p_}{k}"]
        th = data.cell("tables_6_1_to_6_3", "value", controller=name, poly=p_, index=k)
        meets = a <= th + th.half_ulp + 1e-12 and b >= th - th.half_ulp - 1e-12
        spread = float(re.search(r"\+ ([0-9.e-]+) \(rounding", r["tolerance"]).group(1)) if "rounding" in r["tolerance"] \
            else 0.0
        value = float(r["reproduced_value"])
        # the ledger's interval (its spread printed to two digits) holds the corners' range
        assert value - 1.05 * spread - 1e-9 <= a and b <= value + 1.05 * spread + 1e-9, (r["id"], a, b, value, spread)
        if meets != (r["status"] == "reproduced"):
            wrong.append(f"{r['id']}: {r['status']}, corners {a:.5f}..{b:.5f}, printed {th.text}")
    assert not wrong, f"{len(wrong)} verdicts the corners contradict: {wrong[:5]}"
    assert sum(r["status"] == "discrepancy" for i, r in rows.items() if i.startswith("table-6-printed-")) == 7


def _extreme_corners(f, x0, h):
    """f at the two corners of the box x0 +- h that move every input with (and against) f's slope there: the extremes
    of f over the box when f is monotone in each input, found without the ledger's one-at-a-time sum."""
    import numpy as np
    x0, h = np.asarray(x0, dtype=float), np.asarray(h, dtype=float)
    slope = np.array([f(x0 + h * e) - f(x0 - h * e) for e in np.eye(x0.size)])
    up = np.sign(slope)
    return sorted((f(x0 - h * up), f(x0 + h * up)))


def _judged_by_corners(rows, cases):
    """Each case (claim id, f, printed inputs) against the ledger: reproduced exactly when the value's range over the
    extreme corners meets the printed value's half unit, and the ledger's spread as wide as that range."""
    import re
    wrong = []
    for cid, f, inputs in cases:
        r = rows[cid]
        th = data.printed(cid) if cid in data.printed_ids() else None
        th_value = float(r["thesis_value"])
        half = th.half_ulp if th is not None else float(re.match(r"([0-9.e-]+) \(printed", r["tolerance"]).group(1))
        lo, hi = _extreme_corners(f, [float(v) for v in inputs], [v.half_ulp for v in inputs])
        meets = lo <= th_value + half + 1e-12 and hi >= th_value - half - 1e-12
        spread = float(re.search(r"\+ ([0-9.e-]+) \(rounding", r["tolerance"]).group(1))
        if meets != (r["status"] == "reproduced") or not 0.9 * spread <= (hi - lo) / 2 <= 1.1 * spread:
            wrong.append(f"{cid}: {r['status']}, corners {lo:.6g}..{hi:.6g}, printed {th_value:g} +- {half:g}, "
                         f"ledger spread {spread:g}")
    return wrong


@pytest.mark.notebook
def test_chapter_4s_fits_and_leg_model_are_judged_by_the_corners_of_their_rounding_boxes(executed):
    """The claims of Chapter 4 computed from printed tables and inputs, recomputed here from their own formulas (the
    friction a through-origin least-squares slope, the leg's eq 4.46 by hand), at the corners of the box of inputs
    that print the same."""
    import numpy as np
    rows = _claims_of(executed, "04a_motor_calibration", "04c_leg_pendulum")
    q = data.inputs("chapter4_leg_inputs")
    leg = [q[k] for k in ("leg_mass_kg", "cog_distance_m", "leg_inertia_kg_m2", "gravity_m_s2")]

    def M(x):
        return x[2] + x[0] * x[1] ** 2
    cases = [("4.11-ma2", lambda x: x[0] * x[1] ** 2, leg), ("4.11-M", M, leg), ("4.11-Minv", lambda x: 1 / M(x), leg),
             ("4.11-P", lambda x: x[0] * x[3] * x[1], leg), ("4.11-am21", lambda x: -x[0] * x[3] * x[1] / M(x), leg)]
    i4, w4, i5, w5 = (data.column(t, c) for t in ("table_4_4", "table_4_5") for c in ("current_A", "speed_rad_s"))
    K = data.cell("table_4_3", "value", name="torque_constant")
    n4, n5 = len(i4), len(i5)

    def slope(i, w, k):             # K I = B W through the origin, least squares
        return (k * 1e-3) * np.dot(i, w) / np.dot(w, w)
    p4 = data.inputs("chapter4_inputs")
    J, JL = data.cell("table_4_3", "value", name="rotor_inertia"), p4["load_inertia_kg_m2"]
    cases += [("4.4-Bf", lambda x: slope(x[:n4], x[n4:2 * n4], x[-1]), i4 + w4 + [K]),
              ("4.9-Beq", lambda x: slope(x[:n5], x[n5:2 * n5], x[-1]), i5 + w5 + [K]),
              ("4.9-friction-ratio", lambda x: slope(x[2 * n4:2 * n4 + n5], x[2 * n4 + n5:], 1)
               / slope(x[:n4], x[n4:2 * n4], 1), i4 + w4 + i5 + w5),
              ("4.9-A22", lambda x: -slope(x[:n5], x[n5:2 * n5], x[2 * n5]) / (x[-2] + x[-1] / (0.5 * 50 ** 2)),
               i5 + w5 + [K, J, JL])]
    Kt = p4["tacho_constant_V_per_rad_s"]
    # Tables 4.7-4.9: the printed tacho voltage (50 x the reading as read) over K_t, K_t the step's only rounded input
    for name in ("table_4_7", "table_4_8", "table_4_9"):
        t = data.thesis_table(name)
        for tq, V in zip(t.torque_Nm, t.tacho_V):
            cases.append((f"table-{name[6:].replace('_', '.')}-W-{tq:g}Nm", lambda x, V=V: V / x[0], [Kt]))
    # eq 4.48-4.49 backwards: M = P/14.5, J1 = M - m a1^2, C1 = 0.7 M, b_m = 1/M (a_m printed as -14.5 and -0.7)
    back = leg[:2] + [q["gravity_m_s2"], data.printed("4.11-am21-identified"), data.printed("4.11-am22-identified")]

    def M_back(x):
        return x[0] * x[2] * x[1] / -x[3]
    cases += [("4.11-inertia-back", lambda x: M_back(x) - x[0] * x[1] ** 2, back),
              ("4.11-friction-back", lambda x: -x[4] * M_back(x), back),
              ("4.11-bm-identified", lambda x: 1 / M_back(x), back)]
    wrong = _judged_by_corners(rows, cases)
    assert not wrong, f"{len(wrong)} verdicts the corners contradict: {wrong[:4]}"
    assert all(rows[c]["status"] == "reproduced" for c in ("4.11-ma2", "4.4-Bf", "4.9-A22", "table-4.8-W-0Nm",
                                                            "4.11-friction-back"))


@pytest.mark.notebook
def test_dc_gains_chapter_3_and_section_6_7_are_judged_by_the_corners_of_their_rounding_boxes(executed):
    """B(1)/A(1) of each printed model over its eight coefficients' rounding; §6.7's step and cycle times and gait
    frequency, each over the rounding of the printed numbers of its own step (the printed step angle and 1.8 rad/s,
    the printed step time, the printed cycle time); and Chapter 3's arithmetic, each step on its printed inputs (Table
    3.2 on the printed 574.5 N, the hip velocity on the printed 0.47 s): each recomputed here by hand."""
    import math
    rows = _claims_of(executed, "05b_orthosis_identification", "03_mechanics")
    cases = [(f"table-5.5-model{exp}-dc-gain", lambda x: sum(x[4:]) / (1 + sum(x[:4])),
              [data.cell("table_5_3", c, exp=exp) for c in ("a2", "a3", "a4", "a5", "b2", "b3", "b4", "b5")])
             for exp in range(1, 6)]
    p = data.inputs("chapter3_inputs")
    cases += [("6.7-step-time", lambda x: x[0] / x[1], [data.printed("6.7-step-angle"), p["hip_speed_high_rad_s"]]),
              ("6.7-cycle-time", lambda x: 2 * x[0], [data.printed("6.7-step-time")]),
              ("6.7-gait-frequency", lambda x: 1 / x[0], [data.printed("6.7-cycle-time")])]
    # Chapter 3 by the thesis's formulas (eq 3.1: F = 2000 pi Tm E rho / S, rho = 1/(1 + K Dn/S); eq 3.2: 34000 b
    # do^4 / L^2; a stroke of x mm at S mm per turn and n rpm takes 60 x / (S n) s), the 2 mm lead, 10 mm diameter,
    # lever radii, 150 mm, b = 1 and the hip's 35 degrees exact
    screw = [p["screw_efficiency_E"], p["screw_friction_K"], p["motor_torque_Nm"]]

    def force(x):
        return 2000 * math.pi * x[2] * x[0] / (1 + x[1] * 10 / 2) / 2
    for R in (50, 60, 70, 80, 100):
        cases.append((f"table-3.2-R{R}", lambda x, R=R: x[0] * R / 1000, [data.printed("3.13-axial-force")]))
    cases += [("3.13-buckling-safety-factor", lambda x: 34000 * x[3] ** 4 / 150 ** 2 / force(x),
               screw + [p["screw_root_diameter_mm"]]),
              ("3.13-stroke-time", lambda x: 60 * x[0] / (2 * x[1]), [data.printed("3.13-nut-stroke"),
                                                                     p["motor_no_load_speed_rpm"]]),
              ("3.13-hip-velocity", lambda x: math.radians(35) / x[0], [data.printed("3.13-stroke-time")]),
              ("3.11-hip-speed-low", lambda x: x[0] * 2 * math.pi / 60, [p["hip_speed_low_rpm"]])]
    wrong = _judged_by_corners(rows, cases)
    assert not wrong, f"{len(wrong)} verdicts the corners contradict: {wrong[:4]}"
    assert [rows[c]["status"] for c in ("table-5.5-model4-dc-gain", "6.7-gait-frequency", "6.7-cycle-time")] == \
        ["reproduced", "reproduced", "reproduced"]
    assert [rows[c]["status"] for c in ("table-3.2-R70", "3.13-stroke-time")] == ["discrepancy", "discrepancy"]


@pytest.mark.notebook
def test_table_6_through_the_reconstruction_is_judged_by_the_corners_of_its_fitted_numbers(executed):
    """Where the reconstruction's number misses the printed one by more than its half unit, the verdict rests on the
    rounding of the nine printed F0, G0 it is fitted to: here the model is refitted at the two corners of that box
    that move the number most (from the slopes of all nine), and the verdict is reproduced exactly when the range
    meets the printed half unit."""
    import re

    import numpy as np

    from rgo import design
    rows = _claims_of(executed, "06_pole_placement")
    A1, B1 = data.table_5_3_model(1)
    T = design.poly_from_roots(data.closed_loop_roots())
    nine = [data.cell("tables_6_1_to_6_3", "value", controller="min", poly=p_, index=k)
            for p_, k in [("F", 1), ("F", 2), ("F", 3), ("F", 4), ("G", 0), ("G", 1), ("G", 2), ("G", 3), ("G", 4)]]
    tab = data.thesis_table("tables_6_1_to_6_3")
    decided = []
    for _, r in tab.iterrows():
        row = rows.get(f"table-6-{r.controller}-{r.poly}{int(r['index'])}")
        th = data.cell("tables_6_1_to_6_3", "value", controller=r.controller, poly=r.poly, index=r["index"])
        if row and row["status"] != "input" and abs(float(row["reproduced_value"]) - th) > th.half_ulp:
            decided.append(((r.controller, r.poly, int(r["index"])), th, row))
    assert len(decided) == 16, [d[2]["id"] for d in decided]
    terms = [d[0] for d in decided]

    def refit(x):
        A_, B_, _ = design.reconstruct_plant(A1, B1, T, np.r_[1.0, x[:4]], x[4:])
        return design.family_terms(design.with_integrator(A_), B_, T, terms, 7)
    x0, h = np.array(nine, dtype=float), np.array([v.half_ulp for v in nine])
    slopes = np.array([refit(x0 + h * e) - refit(x0 - h * e) for e in np.eye(9)])   # (input, term)
    wrong = []
    for j, (_, th, row) in enumerate(decided):
        ends = sorted(refit(x0 + sign * h * np.sign(slopes[:, j]))[j] for sign in (-1, 1))
        meets = ends[0] <= th + th.half_ulp + 1e-12 and ends[1] >= th - th.half_ulp - 1e-12
        spread = float(re.search(r"\+ ([0-9.e-]+) \(rounding", row["tolerance"]).group(1))
        # the ledger's interval holds the corners' range (a refit is not linear: the one-at-a-time sum may exceed it)
        if meets != (row["status"] == "reproduced") or (ends[1] - ends[0]) / 2 > 1.05 * spread:
            wrong.append(f"{row['id']}: {row['status']}, corners {ends[0]:.5f}..{ends[1]:.5f}, printed {th.text}, "
                         f"spread {spread:g}")
    assert not wrong, f"{len(wrong)} verdicts the corners contradict: {wrong[:4]}"
    assert sum(d[2]["status"] == "discrepancy" for d in decided) == 7, "the seven sign slips"


@pytest.mark.notebook
def test_tables_5_4_and_5_5_are_judged_by_the_corners_of_their_rounding_boxes(executed):
    """Each model's pole (zero) magnitudes over the 2^4 corners of its four printed A (B) coefficients +- 0.00005,
    from numpy's roots here: a Table 5.4-5.5 claim reproduces exactly when its number's range over the corners meets
    the printed number's half unit (the poles at the origin, the delay's, are exact)."""
    import itertools

    import numpy as np
    rows = _claims_of(executed, "05b_orthosis_identification")
    t53 = data.thesis_table("table_5_3")
    wrong, checked = [], 0
    for exp in range(1, 6):
        row = t53[t53.exp == exp].iloc[0]
        for table, column, what, coeffs, lead in (("table_5_5", "pole_magnitude", "pole", ("a2", "a3", "a4", "a5"), [1.0]),
                                                  ("table_5_4", "zero_magnitude", "zero", ("b2", "b3", "b4", "b5"), [])):
            x0 = np.array([row[c] for c in coeffs])
            mags = np.array([np.sort(np.abs(np.roots(np.r_[lead, x0 + 5e-5 * np.array(s)])))[::-1]
                             for s in itertools.product((-1, 1), repeat=4)])
            printed = data.thesis_table(table)
            printed = printed[printed.exp == exp].sort_values(column, ascending=False)
            for k, idx in enumerate(printed["index"][: mags.shape[1]]):
                r = rows[f"table-{table[6:].replace('_', '.')}-model{exp}-{what}{k}"]
                th = data.cell(table, column, exp=exp, index=idx)
                meets = mags[:, k].min() <= th + th.half_ulp + 1e-12 and mags[:, k].max() >= th - th.half_ulp - 1e-12
                checked += 1
                if meets != (r["status"] == "reproduced"):
                    wrong.append(f"{r['id']}: {r['status']}, corners {mags[:, k].min():.5f}..{mags[:, k].max():.5f}, "
                                 f"printed {th.text}")
    assert checked >= 30 and not wrong, f"{len(wrong)} of {checked} verdicts the corners contradict: {wrong[:5]}"


@pytest.mark.notebook
def test_every_claim_says_what_it_rests_on_and_each_status_carries_its_evidence(executed):
    """The ledger as the README defines it: a basis of one of the four kinds on every claim, a synthetic basis naming
    a file of data/synthetic/; an approximate claim its wider tolerance and its reason, an input what uses it, an
    unverifiable claim why, a discrepancy its cause category (and only a discrepancy one) and its note."""
    out, results = executed
    rows = [r for p in sorted((out / "ledger.d").glob("*.csv")) for r in ledger.read(p)]
    assert rows, "no claims in the build"
    bad = []
    for r in rows:
        kind, _, what = r["basis"].partition(":")
        if kind not in ledger.BASES or (r["basis"] != "printed" and not what.strip()):
            bad.append(f"{r['id']}: basis {r['basis']!r}")
        elif kind == "synthetic" and not (ROOT / what.strip()).is_file():
            bad.append(f"{r['id']}: basis names {what.strip()}, which is not a file")
        if (r["status"] == "discrepancy") != bool(r["cause"]) or (r["cause"] and r["cause"] not in ledger.CAUSES):
            bad.append(f"{r['id']}: {r['status']} with the cause {r['cause']!r}")
        if r["status"] != "reproduced" and not r["note"].strip():
            bad.append(f"{r['id']}: {r['status']} without a note")
        if r["status"] == "approximate" and "(wider" not in r["tolerance"]:
            bad.append(f"{r['id']}: approximate, but its tolerance {r['tolerance']!r} is not marked wider")
        if r["status"] == "reproduced" and "printed precision" not in r["tolerance"]:
            bad.append(f"{r['id']}: reproduced with the tolerance {r['tolerance']!r}, not the printing's")
        # a discrepancy says it lies outside what the rounding of its inputs allows: the spread propagated, or its
        # inputs exact (a choice, a definition, printed numbers as they stand), or a wider tolerance of its own
        if r["status"] == "discrepancy" and not re.search(r"rounding of the printed inputs|\(inputs exact\)|\(wider",
                                                          r["tolerance"]):
            bad.append(f"{r['id']}: a discrepancy whose inputs' rounding is not judged ({r['tolerance']!r})")
    assert not bad, f"{len(bad)} claims break the ledger's definitions: {bad[:6]}"
    assert {r["basis"].partition(":")[0] for r in rows} == set(ledger.BASES)


@pytest.mark.notebook
def test_a_figure_setting_synthetic_data_against_a_model_says_it_is_a_consistency_check(executed):
    """A SYNTHETIC recording drawn against a model (the one that generated it, or one identified from it), and the
    residual tests of a model identified from one, are consistency checks: the title's second line says so, and
    what generated the data."""
    import json
    out, _ = executed
    seen, missing = 0, []
    for f in sorted((out / "figures").glob("fig_*.json")):
        info = json.loads(f.read_text(encoding="utf-8"))
        legend = info.get("legend", [])
        compares = (any("SYNTHETIC" in x for x in legend) and len(legend) >= 2) or "residual tests" in info["title"]
        if compares:
            seen += 1
            if "a consistency check, not a validation" not in info["title"]:
                missing.append(f"{f.stem}: {info['title']!r}")
    assert seen >= 28, f"only {seen} figures set synthetic data against a model"
    assert not missing, f"{len(missing)} figures do not say they are consistency checks: {missing[:4]}"


@pytest.mark.notebook
def test_table_5_3_is_in_the_ledger_against_every_other_printing(executed):
    """Each of Table 5.3's 45 printed numbers has a claim: model 1's eight coefficients against each of §5.7's two
    printings (an interval overlap, so the fifth decimals of b5 and a5 agree), the others listed as inputs."""
    out, results = executed
    rows = {r["id"]: r for r in ledger.read(out / "ledger.d" / "05b_orthosis_identification.csv")}
    t53 = data.thesis_table("table_5_3")
    coeffs = [c for c in t53.columns if c[0] in "ab"]
    assert len(coeffs) * len(t53) == 45
    for exp in t53.exp.astype(int):
        for c in coeffs:
            r = rows[f"table-5.3-model{exp}-{c}"]
            if exp == 1 and c != "a1":
                assert r["status"] == "reproduced" and r["basis"].startswith("printed: §5.7"), r["id"]
                assert rows[f"table-5.3-model1-{c}-z"]["status"] == "reproduced"
            else:
                assert r["status"] == "input" and r["note"], r["id"]


@pytest.mark.notebook
def test_chapter_3_ledger_covers_the_printed_values(executed):
    out, results = executed
    if results.get("03_mechanics.ipynb") is not None:
        pytest.skip("03_mechanics failed; reported by its own test")
    ids = {r["id"] for r in ledger.read(out / "ledger.d" / "03_mechanics.csv")}
    missing = set(data.printed_ids(3)) - ids
    assert not missing, f"printed Chapter 3 values never claimed: {sorted(missing)}"
    assert {f"table-3.2-R{r}" for r in (50, 60, 70, 80, 100)} <= ids
    assert (out / "tables" / "table_3_2.csv").is_file()
    assert (out / "figures" / "fig_3_7.png").is_file()


@pytest.mark.notebook
def test_report_lists_every_discrepancy(executed, tmp_path):
    from rgo.workbook import report
    out, results = executed
    parts = sorted((out / "ledger.d").glob("*.csv"))
    ledger.gather(parts, tmp_path / "ledger.csv", tmp_path / "ledger.md")
    text = report.write(tmp_path / "ledger.csv", tmp_path / "REPRODUCING.md").read_text()
    rows = ledger.read(tmp_path / "ledger.csv")
    for r in rows:
        if r["status"] == "discrepancy":
            assert f"**{r['id']}**" in text, f"REPRODUCING.md does not list the discrepancy {r['id']}"
    assert "## Environment" in text and "numpy" in text and "SYNTHETIC" in text
    # it leads with the findings, then the counts per thesis chapter, which add up to the ledger
    heads = [line for line in text.splitlines() if line.startswith("## ")]
    assert heads[:4] == ["## Key findings", "## Claims per thesis chapter", "## Findings by cause",
                         "## Environment"], heads[:4]
    assert text.count("\n1. **") == 1 and len(report.FINDINGS) >= 5
    table = text.split("## Claims per thesis chapter")[1].split("## Findings by cause")[0]
    causes = text.split("## Findings by cause")[1].split("## Environment")[0]
    # the cause table counts findings: the discrepancies that start one, each counted by the test from the rows
    origins = {r["finding"] for r in rows if r["status"] == "discrepancy"}
    assert sum(int(line.rsplit("|", 2)[1]) for line in causes.splitlines()
               if line.startswith("| ") and line.split("|")[1].strip() in ledger.CAUSES) == len(origins)
    # the headline: distinct printed numbers (a reconstruction twin is the same printed line and value as its
    # finding, judged on another basis) and findings
    by_id = {r["id"]: r for r in rows}
    twin = [r for r in rows if r["status"] == "discrepancy" and r["finding"] != r["id"] and
            by_id[r["finding"]]["basis"] != r["basis"] and
            (by_id[r["finding"]]["source"], by_id[r["finding"]]["thesis_value"]) == (r["source"], r["thesis_value"])]
    misses = sum(r["status"] == "discrepancy" for r in rows) - len(twin)
    assert f"{misses} distinct printed numbers miss, in {len(origins)} findings" in text.split("## Key findings")[0]
    totals = [int(line.rsplit("|", 2)[1]) for line in table.splitlines() if re.match(r"^\| \d+ \|", line)]
    assert sum(totals) == len(rows) and len(totals) == 5, totals
    for cid in {c for _, ids in report.FINDINGS for c in ids}:
        assert f"`{cid}`" in text


def test_readme_chapter_map_lists_every_notebook():
    readme = (ROOT / "README.md").read_text()
    for p in [p for p in NOTEBOOKS if p.parent == NOTEBOOK_DIR]:
        assert p.name in readme, f"README chapter map does not list {p.name}"
    assert "make figures" in readme and "make test" in readme


def test_ci_runs_what_the_readme_says():
    assert "make test" in (ROOT / ".ci" / "run").read_text()


@pytest.mark.notebook
def test_every_figure_is_shown_in_its_notebook_exactly_as_saved(executed):
    """Each figure appears in the executed notebook at the cell that draws it, under its number, as the PNG file."""
    import base64
    out, results = executed
    shown = {}
    for p in sorted((out / "notebooks").glob("*.ipynb")):
        nb = nbformat.read(p, as_version=4)
        for c in nb.cells:
            outs = [o for o in c.get("outputs", []) if o.output_type == "display_data"]
            for label, image in zip(outs, outs[1:]):
                m = re.search(r'id="fig-([0-9a-z-]+)"', label.data.get("text/html", ""))
                if m and "image/png" in image.data:
                    shown[f"fig_{m.group(1).replace('-', '_')}"] = (p.stem, base64.b64decode(image.data["image/png"]))
    saved = sorted((out / "figures").glob("fig_*.png"))
    assert len(saved) >= 90
    for png in saved:
        meta = json.loads(png.with_suffix(".json").read_text(encoding="utf-8"))
        assert png.stem in shown, f"{png.name} is not shown in {meta['notebook']}"
        where, data = shown[png.stem]
        assert where == meta["notebook"] and data == png.read_bytes(), f"{png.name} differs from what {where} shows"


@pytest.mark.notebook
def test_executed_notebooks_carry_no_timestamps(executed):
    out, results = executed
    for p in sorted((out / "notebooks").glob("*.ipynb")):
        text = p.read_text(encoding="utf-8")
        assert '"start_time"' not in text and "iopub.status.busy" not in text, f"{p.name} holds run timestamps"


@pytest.mark.notebook
def test_no_output_shows_a_raw_object_representation(executed):
    """No cell of an executed notebook prints the repr of one of rgo's objects (a Claim left as a cell's value, a
    dataclass): outputs are tables, figures, text and the claims line."""
    import re
    out, results = executed
    raw = re.compile(r"\b(Claim|Ledger|Run|Feedback|Plant)\(\w+=")
    for p in sorted((out / "notebooks").glob("*.ipynb")):
        nb = json.loads(p.read_text(encoding="utf-8"))
        for c in nb["cells"]:
            for o in c.get("outputs", []):
                text = "".join(o.get("text", "")) + "".join(o.get("data", {}).get("text/plain", ""))
                assert not raw.search(text), f"{p.name}: an output shows {raw.search(text).group(0)}...: {text[:200]}"


@pytest.mark.notebook
def test_figures_appear_in_the_thesiss_order(executed):
    """In each executed notebook the thesis's figures appear in the order of their numbers (4.27 before 4.27b
    before 4.29, the workbook's own 'x' figures anywhere)."""
    import re
    out, results = executed

    def key(number):
        chapter, rest = number.split(".")
        n = re.match(r"(\d+)([a-z]?)", rest)
        return int(chapter), int(n.group(1)), n.group(2)

    for p in sorted((out / "notebooks").glob("*.ipynb")):
        shown = [m for c in json.loads(p.read_text(encoding="utf-8"))["cells"] for o in c.get("outputs", [])
                 for m in re.findall(r"<b>Figure ([\d.]+[a-z]?)</b>", "".join(o.get("data", {}).get("text/html", "")))]
        late = [(a, b) for a, b in zip(shown, shown[1:]) if key(b) < key(a)]
        assert not late, f"{p.name}: figures out of the thesis's order: {late}"


# ------------------------------------------------------------------------------ each claim on its own step's inputs
def _first_order_spread(f, values, halves):
    """The test's own first-order bound: each printed input moved half a unit down and up, one at a time, the largest
    move of each output summed over the inputs."""
    base = np.atleast_1d(np.asarray(f(np.array(values, dtype=float)), dtype=float))
    total = np.zeros_like(base)
    for i, h in enumerate(halves):
        if h == 0:
            continue
        moves = []
        for s in (-1, 1):
            v = np.array(values, dtype=float)
            v[i] += s * h
            moves.append(np.abs(np.atleast_1d(np.asarray(f(v), dtype=float)) - base))
        total += np.maximum(*moves)
    return base, total


def _half(p):
    return float(p.half_ulp)


def _recomputed_from_their_steps() -> dict:
    """Claims recomputed here from the numbers the thesis printed for their own step, each with the spread of that
    step's rounded inputs: {claim id: (value, spread)}. The arithmetic is the test's own (numpy on the printed
    values of rgo.data), not the notebooks'."""
    out = {}
    p4 = data.inputs("chapter4_inputs")
    Kt = p4["tacho_constant_V_per_rad_s"]
    # Tables 4.7-4.9: each speed is the printed tacho voltage over K_t (K_t the step's only rounded input)
    for name in ("table_4_7", "table_4_8", "table_4_9"):
        t = data.thesis_table(name)
        for tq, V in zip(t.torque_Nm, t.tacho_V):
            out[f"table-{name[6:].replace('_', '.')}-W-{tq:g}Nm"] = (V / float(Kt), V * _half(Kt) / float(Kt) ** 2)
    # §4.6: H3 = 1/printed gradient; the K_P term 2000 x printed H3
    g, h3 = data.printed("4.6-gradient"), data.printed("4.6-H3")
    out["4.6-H3"] = (1 / float(g), _half(g) / float(g) ** 2)
    out["4.6-Kp-term"] = (2000 * float(h3), 2000 * _half(h3))
    # Table 3.2: T = F R with the printed 574.5 N; the text's 43.7 N m read off its 70 mm row
    F = data.printed("3.13-axial-force")
    for R in data.thesis_table("table_3_2").lever_radius_mm:
        out[f"table-3.2-R{R:g}"] = (float(F) * R / 1000, _half(F) * R / 1000)
    out["3.13-hip-torque-chosen"] = (float(data.cell("table_3_2", "hip_torque_Nm", lever_radius_mm=70)), 0.0)
    # §3.13 e: 35 degrees in the printed stroke time
    t_s = data.printed("3.13-stroke-time")
    out["3.13-hip-velocity"] = (np.deg2rad(35) / float(t_s), np.deg2rad(35) * _half(t_s) / float(t_s) ** 2)
    # §6.7's chain, each link from the printed number before it
    p3 = data.inputs("chapter3_inputs")
    V, k, w = p3["step_pot_V"], data.printed("6.7-pot-gain-used"), p3["hip_speed_high_rad_s"]
    out["6.7-step-angle"] = _first_order_spread(lambda x: x[0] / x[1], [float(V), float(k)], [_half(V), _half(k)])
    a = data.printed("6.7-step-angle")
    out["6.7-step-time"] = _first_order_spread(lambda x: x[0] / x[1], [float(a), float(w)], [_half(a), _half(w)])
    ts, tc = data.printed("6.7-step-time"), data.printed("6.7-cycle-time")
    out["6.7-cycle-time"] = (2 * float(ts), 2 * _half(ts))
    out["6.7-gait-frequency"] = (1 / float(tc), _half(tc) / float(tc) ** 2)
    # §6.5: ||G0 - A P||^2 with the printed G0 (g0 = -222.577) and A: G = G0 - A P is linear in (P0, P1)
    A = np.array([1, -1.065, 0.0833])
    G0 = np.array([float(data.printed("6.5-G0-g0")), float(data.printed("6.5-G0-g1")), 0, 0])
    M = np.zeros((4, 2))
    M[:3, 0], M[1:, 1] = A, A                         # the coefficients of P0 and P1 in A P
    Q = M.T @ M
    cost = {"constant": G0 @ G0, "P0": -2 * G0 @ M[:, 0], "P1": -2 * G0 @ M[:, 1], "P0P0": Q[0, 0],
            "P1P1": Q[1, 1], "P0P1": 2 * Q[0, 1]}
    g0, g1 = data.printed("6.5-G0-g0"), data.printed("6.5-G0-g1")
    # the terms in g: constant g.g, P0 -2 (g0 - 1.065 g1), P1 -2 g1, the quadratic ones free of g
    _, w = _first_order_spread(lambda x: np.array([x[0] ** 2 + x[1] ** 2, -2 * (x[0] - 1.065 * x[1]), -2 * x[1]]),
                               [float(g0), float(g1)], [_half(g0), _half(g1)])
    spreads = dict(zip(("constant", "P0", "P1"), w))
    out.update({f"6.5-cost-{key}": (v, spreads.get(key, 0.0)) for key, v in cost.items()})
    # Tables 5.4 and 5.5: poles, zeros and DC gain of each printed model of Table 5.3 (the delay's poles at the
    # origin left out); Table 5.1: B(1)/A(1) of each printed model
    for exp in range(1, 6):
        a_p = [data.cell("table_5_3", c, exp=exp) for c in ("a2", "a3", "a4", "a5")]
        b_p = [data.cell("table_5_3", c, exp=exp) for c in ("b2", "b3", "b4", "b5")]
        poles = _first_order_spread(lambda x: np.sort(np.abs(np.roots(np.r_[1, x])))[::-1],
                                    [float(x) for x in a_p], [_half(x) for x in a_p])
        zeros = _first_order_spread(lambda x: np.sort(np.abs(np.roots(x)))[::-1],
                                    [float(x) for x in b_p], [_half(x) for x in b_p])
        dc = _first_order_spread(lambda x: x[4:].sum() / (1 + x[:4].sum()),
                                 [float(x) for x in a_p + b_p], [_half(x) for x in a_p + b_p])
        for j in range(4):
            out[f"table-5.5-model{exp}-pole{j}"] = (poles[0][j], poles[1][j])
        for j in range(3):
            out[f"table-5.4-model{exp}-zero{j}"] = (zeros[0][j], zeros[1][j])
        out[f"table-5.5-model{exp}-dc-gain"] = (dc[0][0], dc[1][0])
    for test in (1, 2, 3):
        A_ = [data.cell("table_5_1", "value", test=test, poly="A", index=1)]
        B_ = [data.cell("table_5_1", "value", test=test, poly="B", index=i) for i in (1, 2)]
        dc = _first_order_spread(lambda x: (x[1] + x[2]) / (1 + x[0]), [float(x) for x in A_ + B_],
                                 [_half(x) for x in A_ + B_])
        out[f"table-5.1-test{test}-dc-gain"] = (dc[0][0], dc[1][0])
    return out


def _ledger_spread(tolerance: str) -> float:
    m = re.search(r"\+ ([0-9.e+-]+) \(rounding of the printed inputs\)", tolerance)
    return float(m.group(1)) if m else 0.0


@pytest.mark.notebook
def test_a_sample_of_claims_is_judged_on_the_printed_inputs_of_its_own_step(executed):
    """Forty claims drawn (seeded) from those the test recomputes itself from the numbers the thesis printed for
    their own step (:func:`_recomputed_from_their_steps`): each one's value is the ledger's, its spread (from that
    step's rounded inputs only) the ledger's to the two digits it prints, and its status what the printed digits
    and that spread give: reproduced within them, a discrepancy outside."""
    out, _ = executed
    rows = {r["id"]: r for p in sorted((out / "ledger.d").glob("*.csv")) for r in ledger.read(p)}
    pool = _recomputed_from_their_steps()
    assert len(pool) >= 75 and set(pool) <= set(rows), sorted(set(pool) - set(rows))
    ids = sorted(np.random.default_rng(45).choice(sorted(pool), size=40, replace=False))
    wrong = []
    for cid in ids:
        value, spread = (float(x) for x in pool[cid])
        r = rows[cid]
        thesis = data.printed(cid) if cid in data.printed_ids() else None
        half = float(thesis.half_ulp) if thesis is not None else None
        if half is None:                                   # a table's cell: its digits as transcribed
            text = r["thesis_value"]
            half = 0.5 * 10.0 ** -len(text.split(".")[1]) if "." in text else 0.5
        status = "reproduced" if abs(value - float(r["thesis_value"])) <= half + spread else "discrepancy"
        if not np.isclose(float(r["reproduced_value"]), value, rtol=1e-8, atol=1e-12):
            wrong.append(f"{cid}: the ledger has {r['reproduced_value']}, its step's printed inputs give {value:.10g}")
        if not np.isclose(_ledger_spread(r["tolerance"]), spread, rtol=0.06, atol=1e-12 + 0.06 * spread):
            wrong.append(f"{cid}: the ledger's spread is {r['tolerance']!r}, its step's inputs give {spread:.3g}")
        if r["status"] != status:
            wrong.append(f"{cid}: {r['status']} in the ledger, {status} on its step's printed inputs")
    assert not wrong, "\n".join(wrong)


def test_the_runners_kernel_talks_over_unix_sockets(tmp_path):
    """``make figures``'s runner starts each notebook's kernel on Unix sockets named after its own connection file
    (rgo.workbook.kernels): on TCP, a port another process takes between jupyter_client's choice and the kernel's
    bind killed the kernel ("Address already in use") when two notebooks started at once."""
    from rgo.workbook import kernels, runner
    nb = nbformat.v4.new_notebook()
    params = nbformat.v4.new_code_cell('output_dir = "."')
    params.metadata["tags"] = ["parameters"]
    nb.cells = [params, nbformat.v4.new_code_cell(
        "import json, ipykernel.connect\n"
        "info = json.load(open(ipykernel.connect.get_connection_file()))\n"
        "print(info['transport'], info['ip'])")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    src = tmp_path / "transport.ipynb"
    nbformat.write(nb, src)
    assert runner.run(src, tmp_path / "build" / "notebooks" / "transport.ipynb", tmp_path / "build") == 0
    out = nbformat.read(tmp_path / "build" / "notebooks" / "transport.ipynb", as_version=4)
    out.cells = [c for c in out.cells if "import json" in c.source]
    transport, ip = out.cells[-1].outputs[0]["text"].split()
    assert transport == kernels.TRANSPORT == "ipc"
    assert Path(ip).name.startswith("rgo-kernel-") and ip.endswith("-ipc")


#: Every sentence of a chapter that states a status (or a count) of claims, and what the ledger must then hold:
#: (notebook, a phrase of the sentence, the claims it speaks of (a regular expression on the id, or a chapter's
#: claims other than its reproduced ones: "chapter N, not reproduced"), the status each of them has, their number)
STATED = [
    ("03_mechanics", "each is recorded as a `discrepancy` with its likely cause", "chapter 3, not reproduced",
     "discrepancy", None),
    ("04b_pi_gains", "so they are\n`unverifiable`", r"4\.8-current-overrun-time", "unverifiable", 1),
    ("04c_leg_pendulum", "so the ledger records them as unverifiable", r"4\.11-am2[12]-identified", "unverifiable", 2),
    ("05b_orthosis_identification", "their coefficients are `input`s", r"table-5\.3-model[2-5]-", "input", 36),
    ("06_pole_placement", "recorded as `input` (used, not checked)", r"table-6-min-[FG]\d$", "input", 10),
    ("06_pole_placement", "195 printed numbers — is *predicted*",
     r"table-6-(np\d-[PFG]\d+|np\d-normG|min-normG)\d*$", ("reproduced", "discrepancy"), 195),
    ("07a_robustness", "edges the thesis quotes are therefore `unverifiable`", r"7\.3-band-(low|high)$",
     "unverifiable", 2),
]
_STATUS_WORDS = re.compile(r"`(reproduced|approximate|discrepancy|unverifiable|input)`s?|records? (them|it|\w+) as "
                           r"(reproduced|approximate|a discrepancy|discrepancy|unverifiable|input)|\b\d+ printed numbers")


def _stated_markdown(stem):
    return [" ".join(c.source.split()) for c in _read(NOTEBOOK_DIR / f"{stem}.ipynb").cells if c.cell_type == "markdown"]


@pytest.mark.notebook
def test_every_status_a_chapter_states_is_the_ledgers(executed):
    """A chapter that says in words what the ledger records of some claims (their status, how many) says what the
    ledger of its thesis run holds: each such sentence is listed in :data:`STATED` with the claims it speaks of, and
    a chapter's sentence naming a status in backticks, "records them as ..." or a count of printed numbers that is
    not listed fails too, so that a new one is checked from the start."""
    out, _ = executed
    rows = [r for p in sorted((out / "ledger.d").glob("*.csv")) if not p.name.endswith(".run.csv")
            for r in ledger.read(p)]
    by_stem = {}
    for stem, phrase, which, status, count in STATED:
        by_stem.setdefault(stem, []).append(" ".join(phrase.split()))
        text = " ".join(_stated_markdown(stem))
        assert " ".join(phrase.split()) in text, f"{stem}: no longer says {phrase!r}"
        if which.startswith("chapter "):
            chapter = which.split()[1].rstrip(",")
            chosen = [r for r in rows if r["chapter"] == chapter and r["status"] != "reproduced"]
        else:
            chosen = [r for r in rows if re.match(which, r["id"])]
        assert chosen, f"{stem}: no claim matches {which!r}"
        statuses = (status,) if isinstance(status, str) else status
        wrong = [(r["id"], r["status"]) for r in chosen if r["status"] not in statuses]
        assert not wrong, f"{stem} says {phrase!r}, but the ledger has {wrong[:5]}"
        if status == "discrepancy":
            assert all(r["cause"] for r in chosen), f"{stem}: a discrepancy without a cause"
        if count is not None:
            assert len(chosen) == count, f"{stem} says {phrase!r} of {count} claims; the ledger has {len(chosen)}"
    for p in NOTEBOOKS:
        if p.parent != NOTEBOOK_DIR:
            continue
        for cell in _stated_markdown(p.stem):
            if _STATUS_WORDS.search(cell):
                assert any(ph in cell for ph in by_stem.get(p.stem, [])), \
                    f"{p.stem} states a status the test does not check (add it to STATED): {cell[:200]!r}"
