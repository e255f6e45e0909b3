"""Every notebook off its defaults: valid variants run to the end, invalid values are refused clearly.

Three layers:

- the checks of :mod:`rgo.workbook.notebook` themselves, value by value (fast);
- every parameter of every notebook given one invalid value, executed in a real kernel (one kernel for all
  notebooks: each value runs the parameters cell, papermill's injected cell and the setup cell), and the error
  must be a ``ParameterError`` naming the parameter and saying what is allowed;
- every notebook run to the end with every parameter changed (small values, to keep it short), as papermill runs
  it (the parameters injected after the parameters cell) in a kernel that serves every run of a worker, each from
  an empty namespace: it must complete, write its figures and ledger part to its own folder, record which
  parameters differed, and leave the thesis build alone.
"""
import json
import os
from pathlib import Path

import nbformat
import pytest
from conftest import NOTEBOOK_DIR, chapter_notebooks, data_digest, run_in_kernel, shared_kernel
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError
from papermill.translators import PythonTranslator

from rgo.course import release
from rgo.workbook import ledger, notebook, rules
from rgo.workbook.kernels import IPCKernelManager
from rgo.workbook.notebook import ParameterError

NOTEBOOKS = chapter_notebooks()
KEYS = {str(p.relative_to(NOTEBOOK_DIR).with_suffix("")): p for p in NOTEBOOKS}
TIMEOUT_S = 600

# one run per notebook with every parameter changed (output_dir always is: each run writes to its own folder), to the
# smallest values the rules allow where a value sets an amount of work (draws, points, lags, seconds, figures)
VARIANTS = {
    "03_mechanics": {},
    "04a_motor_calibration": {},
    "04b_pi_gains": {"trials": [[11, 19000]], "contour_points": 3},
    "04c_leg_pendulum": {"fit_window_s": 4.0, "release_angles_deg": [10, 45]},
    "05a_bench_identification": {"confidence_level": 0.99, "max_lag": 5},
    "05b_orthosis_identification": {"seed": 11, "rounding_draws": 10, "confidence_level": 0.9, "sampling_repeats": 1},
    "06_pole_placement": {"closed_loop_roots": [[0.9, 0], [0.8, 0], [-0.5, 0], [0.6, 0.5], [0.6, -0.5]], "max_np": 3},
    "07a_robustness": {"seed": 8, "monte_carlo_plants": 20, "covariance_scales": [1, 40], "quantisation_noise_V": 0.01},
    "07b_closed_loop_replay": {"seed": 4, "duration_s": 5.0, "sine_amplitude_V": 1.5, "square_amplitude_V": 3.0,
                               "coulomb_V": 0.1, "stiction_V": 0.3, "noise_V": 0.003, "frequencies_Hz": [0.5]},
    "08_your_recording": {"recording": "../data/recordings/robot-arm.csv", "columns": ["u", "y"], "t_column": "",
                          "Ts": 0.01, "detrend": "linear", "validation": 0.4, "orders": [4, 4, 1],
                          "scan": [[1, 2], [1, 2], [1, 1]], "method": "oe", "roots": [[0.5, 0]],
                          "keep_plant_poles": False, "integral": False, "monte_carlo_plants": 10, "seed": 5},
    # the assignments have no parameter but output_dir (their variant is in their locked setup cell); they run in
    # tests/test_course.py, with another variant (and every hidden test)
    "exercises/04_drive_discretisation": {},
    "exercises/05_arx_structure": {},
    "exercises/06a_sylvester_by_hand": {},
    "exercises/06b_closed_loop_poles": {},
    "exercises/06c_youla_order": {},
    # live=False: a batch run has no one to move the sliders, and nbclient can hang on a live interactive cell
    # (jupyter/nbclient#312); the browser test drives the live controls
    # a plant of one's own (open-loop unstable); the Table 5.3 models other than 1 are drawn in tests/test_explore.py
    "exercises/06d_explorer": {"poles": [[0.8, 0], [0.7, 0], [0.5, 0.3], [0.5, -0.3]], "n_p": 2, "model": "own",
                               "plant_A": [1, -2.5, 1.2], "plant_B": [0, 1, 0.5, 0.2], "plant_Ts": 0.05, "live": False},
    "exercises/07a_model_mismatch": {},
    "exercises/07b_realtime_replay": {},
}

# one invalid value (at least) per parameter: (parameter, value, a phrase the error must contain)
INVALID = {
    "output_dir": [("output_dir", "", "non-empty string")],
    "trials": [("trials", "[[10, 15000]]", "pass lists with -y"), ("trials", [[10, -5]], "above 0")],
    "contour_points": [("contour_points", 2.5, "not a fraction")],
    "fit_window_s": [("fit_window_s", -1.0, "at least 2 s"), ("fit_window_s", 1.0, "at least 2 s")],
    "release_angles_deg": [("release_angles_deg", [30, 10], "increasing order")],
    "confidence_level": [("confidence_level", 1.5, "strictly between 0 and 1")],
    "max_lag": [("max_lag", 0, "from 1 to 100")],
    "seed": [("seed", 1.5, "not a fraction"), ("seed", "7", "an integer")],
    "rounding_draws": [("rounding_draws", -3, "from 10 to")],
    "sampling_repeats": [("sampling_repeats", 0, "from 1 to 50")],
    "closed_loop_roots": [("closed_loop_roots", [[1.2, 0], [0.8, 0]], "unit circle"),
                          ("closed_loop_roots", [[0.6, 0.5], [0.5, 0]], "conjugate"),
                          ("closed_loop_roots", [[0.5, 0]] * 10, "too many roots"),
                          ("closed_loop_roots", [], "too few roots"),
                          ("closed_loop_roots", "[[0.86, 0], [0.77, 0]]", "pass lists with -y"),
                          ("closed_loop_roots", [[0.5, 0, 0]], "[re, im] pair")],
    "max_np": [("max_np", 11, "from 0 to 10"), ("max_np", -1, "from 0 to 10")],
    "monte_carlo_plants": [("monte_carlo_plants", 0, "from 1 to")],
    "recording": [("recording", "", "non-empty string")],
    "columns": [("columns", ["u"], "2"), ("columns", ["u", ""], "non-empty string")],
    "t_column": [("t_column", 3, "string")],
    "Ts": [("Ts", 0.0, "above 0")],
    "detrend": [("detrend", "quadratic", "one of")],
    "validation": [("validation", 1.0, "strictly between 0 and 1")],
    "orders": [("orders", [1, 2, 3, 4], "0 to 3 items")],
    "scan": [("scan", [[1, 2]], "3")],
    "method": [("method", "iv", "one of")],
    "roots": [("roots", [[1.2, 0]], "unit circle")],
    "keep_plant_poles": [("keep_plant_poles", "yes", "True or False")],
    "integral": [("integral", 1, "True or False")],
    "covariance_scales": [("covariance_scales", "[1, 10]", "pass lists with -y"), ("covariance_scales", [1, 0], "above 0")],
    "quantisation_noise_V": [("quantisation_noise_V", 0, "above 0 V")],
    "duration_s": [("duration_s", 0, "at least 5 s")],
    "sine_amplitude_V": [("sine_amplitude_V", -2.0, "above 0 V")],
    "square_amplitude_V": [("square_amplitude_V", 0.0, "above 0 V")],
    "coulomb_V": [("coulomb_V", -0.1, "at least 0 V")],
    "stiction_V": [("stiction_V", float("nan"), "finite")],
    "noise_V": [("noise_V", -0.001, "at least 0 V")],
    "frequencies_Hz": [("frequencies_Hz", [20.0], "between 0 and 12.5 Hz"), ("frequencies_Hz", [0.1] * 5, "1 to 4 items")],
    "poles": [("poles", [[1.0, 0]], "unit circle")],
    "live": [("live", "yes", "True or False")],
    "n_p": [("n_p", -2, "from -1 to 10")],
    "model": [("model", 6, "one of 1, 2, 3, 4, 5, 'own'"), ("model", "mine", "one of 1, 2, 3, 4, 5, 'own'")],
    "plant_A": [("plant_A", [2, -1], "must start with 1"), ("plant_A", "[1, -1]", "pass lists with -y")],
    "plant_B": [("plant_B", [1, 0.5], "must start with 0"), ("plant_B", [0, 0], "non-zero coefficient")],
    "plant_Ts": [("plant_Ts", 0, "above 0 s")],
}


def _parameters_index(nb):
    return next(i for i, c in enumerate(nb.cells) if "parameters" in c.metadata.get("tags", []))


# ------------------------------------------------------------------------------------------ the specification
def test_the_shipped_parameters_are_the_parameters_cells():
    """rgo/workbook/parameters.json is what papermill reads from every notebook's parameters cell (make sync writes
    it), and each notebook's next cell starts the run under the notebook's own name."""
    assert set(KEYS) == set(notebook.notebooks()), "rgo/workbook/parameters.json and notebooks/ disagree: make sync"
    assert notebook.read_cells(NOTEBOOK_DIR) == notebook.shipped(), \
        "a parameters cell changed and rgo/workbook/parameters.json did not follow: run make sync"
    for key, path in KEYS.items():
        nb = nbformat.read(path, as_version=4)
        setup = nb.cells[_parameters_index(nb) + 1].source
        assert f'notebook.start("{key}", globals())' in setup, \
            f"{key}: the cell after the parameters cell must call notebook.start({key!r}, globals())"


def test_every_parameter_has_a_rule_and_every_rule_a_parameter(monkeypatch):
    for key in KEYS:
        params = notebook.spec(key)
        assert list(params)[0] == "output_dir", key
        assert all(p.source for p in params.values()), key
    table = {**rules.RULES, "06_pole_placement": dict(rules.RULES["06_pole_placement"])}
    del table["06_pole_placement"]["max_np"]
    monkeypatch.setattr(rules, "RULES", table)
    with pytest.raises(KeyError, match="'max_np' of notebook '06_pole_placement' has no rule"):
        notebook.spec("06_pole_placement")
    table["06_pole_placement"] = {"closed_loop_roots": rules.Rule(rules.Roots(1, 9)),
                                  "max_np": rules.Rule(rules.Integer(0, 9)), "max_n": rules.Rule(rules.Integer(0, 9))}
    with pytest.raises(KeyError, match=r"rules for \['max_n'\], which its parameters cell does not assign"):
        notebook.spec("06_pole_placement")


def test_the_cells_roots_are_the_thesis_roots_of_rgo_data():
    """The §6.8 roots a reader sees in the parameters cells are rgo.data's (their one home in rgo)."""
    from rgo import data
    for key, name in (("06_pole_placement", "closed_loop_roots"), ("exercises/06d_explorer", "poles")):
        p = notebook.spec(key)[name]
        assert p.check.check(name, p.default) == data.closed_loop_roots() and p.source == "§6.8", key


def test_a_parameter_line_needs_a_literal_and_a_comment(tmp_path):
    def cell(source):
        nb = nbformat.v4.new_notebook(metadata={"kernelspec": {"name": "python3", "language": "python",
                                                               "display_name": "Python 3"}})
        nb.cells = [nbformat.v4.new_code_cell(source, metadata={"tags": ["parameters"]})]
        path = tmp_path / "x.ipynb"
        nbformat.write(nb, path)
        return path
    assert notebook.read_cell(cell('output_dir = "b"  # the build\nseed = 2  # mine')) == [
        {"name": "output_dir", "default": "b", "source": "the build"}, {"name": "seed", "default": 2, "source": "mine"}]
    with pytest.raises(ParameterError, match="'seed': its line in the parameters cell needs a comment"):
        notebook.read_cell(cell('output_dir = "b"  # the build\nseed = 2'))
    with pytest.raises(ParameterError, match="'seed': the parameters cell holds values only"):
        notebook.read_cell(cell('output_dir = "b"  # the build\nseed = 2 * 3  # mine'))


def test_every_parameter_has_a_variant_and_an_invalid_value():
    for key in KEYS:
        spec = notebook.spec(key)
        for name in spec:
            assert name in INVALID, f"{key}: no invalid value tested for {name}"
            if name != "output_dir":
                assert name in VARIANTS[key], f"{key}: no changed value tested for {name}"
        for name, value in VARIANTS[key].items():
            notebook.check_values(key, {**{k: p.default for k, p in spec.items()}, name: value})


def test_defaults_make_a_thesis_run_and_any_change_a_variant(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "build").mkdir()
    (tmp_path / "nb").mkdir()
    monkeypatch.chdir(tmp_path / "nb")
    spec = notebook.spec("06_pole_placement")
    values = {k: p.default for k, p in spec.items()}
    run = notebook.start("06_pole_placement", dict(values))
    assert run.thesis and run.output_dir == "../build" and run.ledger(6).enforcing
    # the same roots written differently are still the thesis's
    run = notebook.start("06_pole_placement", {**values, "closed_loop_roots": [[0.86, 0.0], [0.77, 0], [-0.5, 0],
                                                                              [0.6, 0.5], [0.6, -0.5]]})
    assert run.thesis
    run = notebook.start("06_pole_placement", {**values, "max_np": 3})
    assert not run.thesis and run.changed == {"max_np": (7, 3)}
    assert Path(run.output_dir) == Path("../build/variants/06_pole_placement"), "a variant must not write the thesis build"
    info = json.loads((tmp_path / "build" / "variants" / "06_pole_placement" / "ledger.d" /
                       "06_pole_placement.run.json").read_text())
    assert info["changed"] == {"max_np": {"thesis": 7, "given": 3, "source": spec["max_np"].source}}
    L = run.ledger(6)
    assert not L.enforcing
    c = L.claim("6.8-bandwidth", reproduced=0.9)        # would raise in a thesis run
    assert c.status == "differs" and c.note.startswith("VARIANT run, not enforced (max_np = 3 instead of 7)")
    assert L.require(False, "a check of the notebook's own") is False
    part = L.save()
    with pytest.raises(ledger.ClaimError, match="comes from a variant run"):
        ledger.gather([part], tmp_path / "l.csv", tmp_path / "l.md")


@pytest.mark.parametrize("value, phrase", [
    ([[0.5, 0], [0.2, 0.1], [0.2, -0.1]], None),
    ([0.5, 0.2], None),
    ([[0.999999, 0]], None),
    ([[1.0, 0]], "outside the open unit disc"),
    ([[0, 1.0], [0, -1.0]], "outside the open unit disc"),
    ([[0.2, 0.1], [0.2, 0.1]], "no conjugate"),
    ([[0.2, 0.1], [0.2, -0.1], [0.2, 0.1]], "no conjugate"),
    ([["a", 0]], "must be a real number"),
    ([[True, 0]], "must be a real number"),
    ("0.5", "pass lists with -y"),
    (0.5, "must be a list"),
])
def test_roots_check(value, phrase):
    check = rules.Roots(1, 9)
    if phrase is None:
        roots = check.check("closed_loop_roots", value)
        assert all(isinstance(r, complex) for r in roots)
    else:
        with pytest.raises(ParameterError, match="closed_loop_roots") as exc:
            check.check("closed_loop_roots", value)
        assert phrase in str(exc.value)


@pytest.mark.parametrize("check, value, expected", [
    (rules.Integer(0, 7), 5.0, 5),
    (rules.Integer(0, 7), True, ParameterError),
    (rules.Integer(0, 7), float("inf"), ParameterError),
    (rules.Real(0, 1, open_low=True, open_high=True), 0.0, ParameterError),
    (rules.Real(0, 1, open_low=True, open_high=True), 1, ParameterError),
    (rules.Real(0, None, open_low=True), 3, 3.0),
    (rules.Flag(), 1, ParameterError),
    (rules.Sequence(rules.Real(0, None), 1, 2), (1, 2), [1.0, 2.0]),
    (rules.Sequence(rules.Real(0, None), 1, 2), [1, 2, 3], ParameterError),
    (rules.Pair(rules.Real(), rules.Real()), [1], ParameterError),
])
def test_scalar_and_list_checks(check, value, expected):
    if expected is ParameterError:
        with pytest.raises(ParameterError, match="'x'"):
            check.check("x", value)
    else:
        assert check.check("x", value) == expected


def test_missing_and_unknown_parameters_are_named():
    with pytest.raises(ParameterError, match="max_np.*missing"):
        notebook.check_values("06_pole_placement", {"output_dir": "x", "closed_loop_roots": [[0.5, 0]]})
    with pytest.raises(ParameterError, match="unknown notebook parameter 'max_n'"):
        notebook.check_values("06_pole_placement", {"output_dir": "x", "closed_loop_roots": [[0.5, 0]], "max_np": 1,
                                                    "max_n": 2})
    with pytest.raises(ParameterError, match="no parameters cell known for notebook '99_nothing'"):
        notebook.check_values("99_nothing", {})


# ------------------------------------------------------------------------------------------ invalid values, in a kernel
def _invalid_cases():
    for key, path in KEYS.items():
        for name in notebook.spec(key):
            for pname, value, phrase in INVALID[name]:
                yield key, path, pname, value, phrase
    # and a misspelt name, which papermill itself would only warn about
    yield "03_mechanics", KEYS["03_mechanics"], "ouput_dir", "x", "unknown notebook parameter 'ouput_dir' (did you mean"


@pytest.mark.notebook
def test_every_invalid_value_is_refused_clearly():
    """Each invalid value runs its notebook's parameters cell, papermill's injected cell and the setup cell.

    One kernel serves every case (the setup cell stops at rgo.workbook.notebook.start, before any computation); the error
    must be a ParameterError that names the parameter and says what is allowed.
    """
    shell = nbformat.v4.new_notebook()
    client = NotebookClient(shell, kernel_name="python3", timeout=120, kernel_manager_class=IPCKernelManager,
                            resources={"metadata": {"path": str(NOTEBOOK_DIR)}})
    problems, n = [], 0
    with client.setup_kernel():
        # the error's name and message are what is checked; IPython's verbose traceback of each refusal (source
        # lines highlighted, five frames through rgo) cost more than the case itself
        shell.cells = [nbformat.v4.new_code_cell("%xmode Minimal")]
        client.execute_cell(shell.cells[0], 0)
        for key, path, name, value, phrase in _invalid_cases():
            n += 1
            nb = nbformat.read(path, as_version=4)
            i = _parameters_index(nb)
            injected = nbformat.v4.new_code_cell(PythonTranslator.codify({name: value}))   # as papermill injects it
            cells = [nb.cells[i], injected, nb.cells[i + 1]]
            shell.cells = cells
            error = None
            for k, cell in enumerate(cells):
                try:
                    client.execute_cell(cell, k)
                except CellExecutionError as exc:
                    error = exc
                    break
            case = f"{key}: {name} = {value!r}"
            if error is None:
                problems.append(f"{case} was accepted")
            elif error.ename != "ParameterError":
                problems.append(f"{case} gave {error.ename}: {error.evalue}")
            elif f"'{name}" not in error.evalue or phrase not in error.evalue:
                problems.append(f"{case}: the error does not name {name!r} or say {phrase!r}: {error.evalue}")
    assert n > 40
    assert not problems, f"{len(problems)} of {n} invalid values not refused clearly:\n" + "\n".join(problems)


# ------------------------------------------------------------------------------------------ variants, run to the end
# the assignments, whose only parameter is output_dir, run with another variant and their own folder in
# tests/test_course.py (test_the_solution_follows_another_variant): not twice
ASSIGNMENTS = {f"exercises/{p.stem}" for p in release.assignments(NOTEBOOK_DIR / "exercises")}


@pytest.fixture(scope="module")
def kernel():
    """One kernel for the variant runs of a worker, each from an empty namespace in its notebook's folder."""
    with shared_kernel(NOTEBOOK_DIR, TIMEOUT_S) as client:
        yield client


@pytest.mark.notebook
@pytest.mark.parametrize("key", [k for k in KEYS if k not in ASSIGNMENTS])
def test_variant_runs_to_the_end_in_its_own_folder(key, kernel, tmp_path):
    path = KEYS[key]
    folder = tmp_path / "out"
    folder.mkdir()
    before = data_digest()
    params = {"output_dir": str(folder), **VARIANTS[key]}
    try:
        nbformat.write(run_in_kernel(kernel, nbformat.read(path, as_version=4), params, path.parent),
                       folder / "run.ipynb")
    except CellExecutionError as exc:
        pytest.fail(f"{key} with {VARIANTS[key]}: {exc}", pytrace=False)
    assert data_digest() == before, f"running {key} changed data/"
    assert not (folder / "variants").exists(), "a run given its own output_dir must write there, not to variants/"
    stem = key.split("/")[-1]
    run_json = folder / "ledger.d" / f"{stem}.run.json"
    # what the run records is what differs from the default (08's columns are the only ones its shipped file has)
    changed = {k: v for k, v in VARIANTS[key].items()
               if notebook.spec(key)[k].results and v != notebook.spec(key)[k].default}
    if changed:
        info = json.loads(run_json.read_text())
        assert set(info["changed"]) == set(changed), f"{run_json.name} records {sorted(info['changed'])}"
        for name, value in changed.items():
            assert info["changed"][name]["given"] == json.loads(json.dumps(notebook._plain(
                notebook.spec(key)[name].check.check(name, value))))
    else:
        assert not run_json.exists(), "a run with the thesis's values is a thesis run"
    if key.startswith("exercises/"):
        return              # the explorer keeps no ledger and saves no figure
    if key in notebook.OWN_DATA:        # a recording of another rig: no thesis claim, its exports in its own folder
        assert not (folder / "ledger.d" / f"{stem}.csv").exists() and (folder / "recording" / "model.json").is_file()
        assert sorted(f.name for f in (folder / "figures").glob("fig_*.png")) == ["fig_8_x1.png", "fig_8_x2.png"]
        return
    rows = ledger.read(folder / "ledger.d" / f"{stem}.csv")
    assert rows
    figures = sorted((folder / "figures").glob("fig_*.json"))
    assert figures, "no figure written to the run's own folder"
    if changed:
        assert all(r["note"].startswith("VARIANT run, not enforced (") for r in rows)
        assert {r["status"] for r in rows} <= set(ledger.VARIANT_STATUSES), "a variant's status judges the thesis"
        for name in changed:
            assert name in rows[0]["note"], f"the ledger part does not say that {name} differs"
        unmarked = [f.stem for f in figures if not json.loads(f.read_text()).get("variant")]
        assert not unmarked, f"figures of a variant run that do not say VARIANT: {unmarked}"
    if key == "06_pole_placement":       # the reader's T is drawn as theirs, the thesis's beside it as the thesis's
        labels = [label for f in figures for label in json.loads(f.read_text())["legend"]]
        text = (folder / "run.ipynb").read_text(encoding="utf-8")
        assert not [x for x in labels if "§6.8" in x and not x.startswith("the thesis's")], labels
        assert "the thesis's T (§6.8)" in labels and any(x.startswith("your T (0.9, 0.8") for x in labels), labels
        assert "T of §6.8" not in text and "(0.75, 0.65)" not in text and "n_p = 0...3" in text


@pytest.mark.notebook
def test_variants_leave_the_thesis_build_alone(root):
    build = Path(os.environ.get("RGO_BUILD", root / "build")) / "ledger.d"
    for key in KEYS:
        stem = key.split("/")[-1]
        assert not (build / f"{stem}.run.json").exists(), f"a variant run of {key} wrote into the thesis build"


class _Shell:
    """A kernel's shell as rgo.workbook.notebook sees it: the sources of the cells run so far, the current one last."""

    def __init__(self, *cells):
        self.user_ns = {"In": ["", *cells]}


START = "run = rgo.workbook.notebook.start('06_pole_placement', globals())"
ROOTS = "[[0.86, 0], [0.77, 0], [-0.5, 0], [0.6, 0.5], [0.6, -0.5]]"


def test_jupyterlab_refuses_a_misspelt_parameter_as_papermill_does(tmp_path):
    cell = f"output_dir = {str(tmp_path)!r}\nclosed_loop_roots = {ROOTS}\nmax_n_p = 3"
    namespace = {"output_dir": str(tmp_path), "closed_loop_roots": eval(ROOTS), "max_np": 7, "max_n_p": 3}
    with pytest.raises(notebook.ParameterError, match=r"unknown notebook parameter 'max_n_p' \(did you mean 'max_np'\?\)"):
        notebook.start("06_pole_placement", namespace, shell=_Shell(cell, START))


def test_jupyterlab_never_uses_a_value_left_in_the_kernel(tmp_path, capsys):
    """max_np deleted from the parameters cell: refused by name, though an earlier run left max_np = 7 in the
    kernel; and a value the kernel holds other than the cell's (a later cell set it) gives way to the cell's."""
    gone = f"output_dir = {str(tmp_path)!r}\nclosed_loop_roots = {ROOTS}"
    stale = {"output_dir": str(tmp_path), "closed_loop_roots": eval(ROOTS), "max_np": 7}
    with pytest.raises(notebook.ParameterError, match="'max_np' missing from the parameters cell.*not used"):
        notebook.start("06_pole_placement", stale, shell=_Shell(gone, START))
    cell = gone + "\nmax_np = 3"
    run = notebook.start("06_pole_placement", {**stale, "max_np": 7}, shell=_Shell(cell, "max_np = 7", START))
    assert run.values["max_np"] == 3 and not run.thesis
    with pytest.raises(notebook.ParameterError, match="no parameters cell has run"):
        notebook.start("06_pole_placement", stale, shell=_Shell(START))


def test_a_refused_parameter_shows_as_one_line_in_a_kernel():
    err = notebook.ParameterError("parameter 'max_np' = 11: must be an integer from 0 to 10")
    lines = err._render_traceback_()
    assert len(lines) == 1 and "ParameterError" in lines[0] and "max_np" in lines[0]
