"""Notebook conventions (each enforced here) and every notebook executed with papermill."""
import ast
import hashlib
import re
from pathlib import Path

import nbformat
import papermill as pm
import pytest

from conftest import NOTEBOOK_DIR, ROOT, chapter_notebooks
from rgo import data, ledger

NOTEBOOKS = chapter_notebooks()
IDS = [str(p.relative_to(NOTEBOOK_DIR)) for p in NOTEBOOKS]
NAME = re.compile(r"^\d\d[a-z]?_[a-z0-9_]+\.ipynb$")
TIMEOUT_S = 600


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
    assert "rgo.notebook.start(" in after.source, \
        "the cell after the parameters cell must call rgo.notebook.start(<notebook>, globals())"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_committed_stripped(path):
    nb = _read(path)
    assert "papermill" not in nb.metadata, "notebook metadata holds papermill data"
    for i, c in enumerate(nb.cells):
        assert set(c.metadata) <= {"tags"}, f"cell {i} carries metadata {sorted(c.metadata)} (strip it)"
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


def _data_digest():
    h = hashlib.sha256()
    for p in sorted(data.root().rglob("*")):
        if p.is_file():
            h.update(str(p.relative_to(data.root())).encode())
            h.update(p.read_bytes())
    return h.hexdigest()


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    """Execute every notebook once with papermill into a temporary build folder."""
    before = _data_digest()
    out = tmp_path_factory.mktemp("build")
    results = {}
    for path in NOTEBOOKS:
        target = out / "notebooks" / path.name
        target.parent.mkdir(parents=True, exist_ok=True)
        declared = pm.inspect_notebook(str(path))
        params = {"output_dir": str(out), **({"strict": True} if "strict" in declared else {})}
        try:
            pm.execute_notebook(str(path), str(target), parameters=params, kernel_name="python3",
                                cwd=str(path.parent), execution_timeout=TIMEOUT_S, progress_bar=False)
            results[path.name] = None
        except pm.PapermillExecutionError as exc:
            results[path.name] = (f"cell {exc.cell_index} (execution count {exc.exec_count}) failed:\n"
                                  f"{exc.source}\n\n{exc.ename}: {exc.evalue}\n" + "".join(exc.traceback))
    return out, results, before


@pytest.mark.parametrize("path", NOTEBOOKS, ids=IDS)
def test_notebook_executes_and_writes_its_ledger(executed, path):
    out, results, _ = executed
    if results[path.name] is not None:
        pytest.fail(f"{path.name}: {results[path.name]}", pytrace=False)
    if path.parent != NOTEBOOK_DIR:
        return       # the course kit's notebooks check answers, not thesis numbers: they keep no ledger
    rows = ledger.read(out / "ledger.d" / f"{path.stem}.csv")
    assert rows, "no claims recorded"
    for r in rows:
        if r["status"] != "reproduced":
            assert r["note"].strip(), f"{r['id']}: a {r['status']} without a note"


def test_executing_notebooks_never_writes_into_data(executed):
    assert _data_digest() == executed[2], "running the notebooks changed data/"


def test_every_printed_value_is_claimed(executed):
    out, results, _ = executed
    failed = [n for n, r in results.items() if r is not None]
    if failed:
        pytest.skip(f"{failed} failed; reported by their own tests")
    ids = {r["id"] for p in (out / "ledger.d").glob("*.csv") for r in ledger.read(p)}
    missing = set(data.printed_ids()) - ids
    assert not missing, f"printed values in data/thesis/printed_values.csv never claimed: {sorted(missing)}"


def test_chapter_3_ledger_covers_the_printed_values(executed):
    out, results, _ = executed
    if results.get("03_mechanics.ipynb") is not None:
        pytest.skip("03_mechanics failed; reported by its own test")
    ids = {r["id"] for r in ledger.read(out / "ledger.d" / "03_mechanics.csv")}
    missing = set(data.printed_ids(3)) - ids
    assert not missing, f"printed Chapter 3 values never claimed: {sorted(missing)}"
    assert {f"table-3.2-R{r}" for r in (50, 60, 70, 80, 100)} <= ids
    assert (out / "tables" / "table_3_2.csv").is_file()
    assert (out / "figures" / "fig_3_7.png").is_file() and (out / "figures" / "fig_3_7.svg").is_file()


def test_misspelt_parameter_is_rejected(tmp_path):
    nb = NOTEBOOK_DIR / "03_mechanics.ipynb"
    with pytest.raises(pm.PapermillExecutionError, match="unknown notebook parameter 'ouput_dir'"):
        pm.execute_notebook(str(nb), str(tmp_path / "out.ipynb"), parameters={"ouput_dir": str(tmp_path)},
                            kernel_name="python3", cwd=str(nb.parent), execution_timeout=TIMEOUT_S,
                            progress_bar=False)


def test_report_lists_every_discrepancy(executed, tmp_path):
    from rgo import report
    out, results, _ = executed
    parts = sorted((out / "ledger.d").glob("*.csv"))
    ledger.gather(parts, tmp_path / "ledger.csv", tmp_path / "ledger.md")
    text = report.write(tmp_path / "ledger.csv", tmp_path / "REPRODUCING.md").read_text()
    rows = ledger.read(tmp_path / "ledger.csv")
    for r in rows:
        if r["status"] == "discrepancy":
            assert f"**{r['id']}**" in text, f"REPRODUCING.md does not list the discrepancy {r['id']}"
    assert "## Environment" in text and "numpy" in text and "SYNTHETIC" in text


def test_readme_chapter_map_lists_every_notebook():
    readme = (ROOT / "README.md").read_text()
    for p in [p for p in NOTEBOOKS if p.parent == NOTEBOOK_DIR]:
        assert p.name in readme, f"README chapter map does not list {p.name}"
    assert "make figures" in readme and "make test" in readme


def test_ci_runs_what_the_readme_says():
    assert "make test" in (ROOT / ".ci" / "run").read_text()
