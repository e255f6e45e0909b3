import contextlib
import os
import shutil
import sys
from pathlib import Path

import pytest

# headless figures, and the venv's own kernelspec first (papermill -k python3)
os.environ.setdefault("MPLBACKEND", "Agg")
os.environ["JUPYTER_PATH"] = str(Path(sys.prefix) / "share" / "jupyter") + os.pathsep + os.environ.get("JUPYTER_PATH", "")

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK_DIR = ROOT / "notebooks"


def _import_every_rgo_module():
    """Hypothesis (6.13x) draws some examples from the literal constants of the local modules loaded when a test
    runs, and rgo, installed editable, is local: without this, which rgo modules earlier tests on the same worker had
    imported (xdist hands tests out as workers come free) changed the examples of a derandomized test from run to
    run. With every rgo module loaded first, each test draws the same examples in every run and every selection."""
    import importlib
    import pkgutil

    import rgo
    for m in pkgutil.walk_packages(rgo.__path__, "rgo."):
        importlib.import_module(m.name)


def _clear_rgo_caches():
    """Every ``functools`` cache of the loaded rgo modules, and of the test modules, emptied."""
    for name, mod in list(sys.modules.items()):
        if name == "rgo" or name.startswith(("rgo.", "test_")):
            for obj in list(vars(mod).values()):
                if callable(getattr(obj, "cache_clear", None)) and hasattr(obj, "cache_info"):
                    obj.cache_clear()


@pytest.fixture(autouse=True)
def _fresh_caches_under_mutmut():
    """Under ``make mutation`` (mutmut sets ``MUTANT_UNDER_TEST`` in its runs) each test starts with rgo's caches,
    and the tests' own (test_kit's solutions), empty. mutmut forks every mutant's run from the process that ran the clean tests, so a cached result (a
    grader's truth, the thesis's design) computed there by the unmutated code would be handed to the mutant's run
    unrecomputed, and mutmut would record only the first test that computed it as reaching the function: a mutant
    of a cached function would survive unexercised. Outside mutmut the caches stay (make test is not slowed)."""
    if "MUTANT_UNDER_TEST" in os.environ:
        _clear_rgo_caches()
    yield


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    """Each phase's report kept on the test (``item.rep_setup``, ``item.rep_call``), for fixtures that tidy up
    differently after a failure (``test_browser.lab_page``)."""
    report = yield
    setattr(item, f"rep_{report.when}", report)
    return report


def pytest_configure(config):
    """Every rgo module imported before any test is collected, in each process that runs tests: not in pytest-xdist's
    controller, which only hands the tests out (importing there cost make check's start about 3 s)."""
    if getattr(config.option, "numprocesses", None) and not hasattr(config, "workerinput"):
        return
    _import_every_rgo_module()


# Hypothesis's profiles. "stable" (make check, make test): derandomized, the same examples on every run, so a run
# cannot turn red by chance and a red run is a bug to find. "deep" (make test-deep, RGO_HYPOTHESIS=deep): fresh
# examples on every run, DEEP times as many, and a database under build/ that replays a failure found. "mutation"
# (make mutation): the stable profile's examples without the shrinking phase, which only makes a failure smaller
# to read; whether a mutant is caught does not change, only how long a caught one takes.
DEEP = 10


def _hypothesis_profiles():
    from hypothesis import settings
    from hypothesis.database import DirectoryBasedExampleDatabase
    settings.register_profile("stable", derandomize=True, database=None, deadline=None)
    settings.register_profile("deep", derandomize=False, deadline=None,
                              database=DirectoryBasedExampleDatabase(str(ROOT / "build" / "hypothesis")))
    from hypothesis import Phase
    settings.register_profile("mutation", derandomize=True, database=None, deadline=None,
                              phases=[Phase.explicit, Phase.reuse, Phase.generate])
    profile = os.environ.get("RGO_HYPOTHESIS", "stable")
    if profile not in ("stable", "deep", "mutation"):
        raise RuntimeError(f"RGO_HYPOTHESIS must be 'stable', 'deep' or 'mutation', got {profile!r}")
    settings.load_profile(profile)
    return profile


PROFILE = _hypothesis_profiles()


def examples(n):
    """A property test's number of examples: n under the stable profile, DEEP n under the deep one."""
    return n * DEEP if PROFILE == "deep" else n


def variant_line(nb):
    """An assignment's setup cell and the ``variant = {...}`` statement in it (an ast.Assign node)."""
    import ast
    cell = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "setup")
    node = next(n for n in ast.parse(cell.source).body if isinstance(n, ast.Assign) and n.targets[0].id == "variant")
    return cell, node


def compare_by_state_space(A, B, u, y):
    """MATLAB compare's estimated initial state, computed another way: python-control's state-space realisation of
    B/A, its free response C A^k x0 stacked into an observability matrix, x0 by numpy's least squares, the forced
    response by control.forced_response."""
    import control
    import numpy as np
    n = max(len(A), len(B)) - 1
    num, den = np.r_[B, np.zeros(n + 1 - len(B))], np.r_[A, np.zeros(n + 1 - len(A))]
    plant = control.ss(control.tf(num, den, 1.0))
    forced = control.forced_response(plant, T=np.arange(u.size), U=u).outputs
    obs = np.vstack([plant.C @ np.linalg.matrix_power(plant.A, k) for k in range(u.size)])
    x0 = np.linalg.lstsq(obs, y - forced, rcond=None)[0]
    yhat = forced + obs @ x0
    return yhat, 100 * (1 - np.linalg.norm(y - yhat) / np.linalg.norm(y - y.mean()))


def chapter_notebooks():
    return sorted(p for p in NOTEBOOK_DIR.rglob("*.ipynb") if ".ipynb_checkpoints" not in p.parts)


@pytest.fixture(scope="session")
def root():
    return ROOT


def data_digest():
    """One hash of every file under data/ (a run must leave it as it found it)."""
    import hashlib

    from rgo import data
    h = hashlib.sha256()
    for p in sorted(data.root().rglob("*")):
        if p.is_file():
            h.update(str(p.relative_to(data.root())).encode())
            h.update(p.read_bytes())
    return h.hexdigest()


# Debian's Chromium (apt-get install chromium), which every browser test drives through Playwright
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
REQUIRED = os.environ.get("RGO_REQUIRE_BROWSER") == "1"    # set by .ci/run: in CI a missing browser is a failure
if CHROMIUM is None and REQUIRED:
    raise RuntimeError("RGO_REQUIRE_BROWSER=1 but Chromium is not installed (apt-get install chromium)")
# how the machine's notes say Chromium runs here: headless, as root, with no background traffic
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]


@pytest.fixture(scope="session")
def chromium():
    """One Chromium for every browser test of a worker (JupyterLab's and the book's: one xdist group); without
    Chromium every test that asks for it is skipped, and the skip says why."""
    if CHROMIUM is None:
        pytest.skip("browser test skipped: Chromium is not installed (apt-get install chromium); .ci/run installs it "
                    "in CI")
    from playwright.sync_api import sync_playwright
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield browser
        browser.close()


@contextlib.contextmanager
def shared_kernel(path, timeout_s=600):
    """One kernel (``python3``, the venv's) for many notebook runs by :func:`run_in_kernel`, started in ``path``: the
    runs share its imported modules, not their namespaces. A kernel's start and the imports cost a papermill run
    about 4.5 s of its own before its work; the thesis runs (``make figures``) still get a fresh kernel each."""
    import nbformat
    from nbclient import NotebookClient

    from rgo.workbook.kernels import IPCKernelManager
    client = NotebookClient(nbformat.v4.new_notebook(), kernel_name="python3", timeout=timeout_s,
                            kernel_manager_class=IPCKernelManager, resources={"metadata": {"path": str(path)}})
    with client.setup_kernel():
        yield client


def run_in_kernel(client, nb, parameters, cwd):
    """Execute ``nb`` in a :func:`shared_kernel` as papermill would: its cells in order, the parameters injected (as
    papermill's translator writes them) after the parameters cell, from an empty namespace (``%reset -f``) in
    ``cwd``; returns the executed notebook. A failing cell raises nbclient's ``CellExecutionError``."""
    import nbformat
    from papermill.translators import PythonTranslator
    reset = nbformat.v4.new_code_cell(f"%reset -f\nimport os\nos.chdir({str(cwd)!r})")
    injected = nbformat.v4.new_code_cell(PythonTranslator.codify(parameters))
    if nb.nbformat_minor < 5:                 # the notebook's own format: cell ids came with 4.5
        del reset["id"], injected["id"]
    cells = [reset]
    for c in nb.cells:
        cells.append(c)
        if "parameters" in c.metadata.get("tags", []):
            cells.append(injected)
    client.nb.nbformat_minor, client.nb.metadata, client.nb.cells = nb.nbformat_minor, nb.metadata, cells
    for i, c in enumerate(cells):
        if c.cell_type == "code":
            client.execute_cell(c, i)
    return client.nb


def solution_answers(path, student=None):
    """The answers (``answer_a``, ...) of an assignment's own solution, run in this process as the autograder runs it
    (for ``student``'s variant, or the standard one); every check of the run must pass."""
    import nbformat

    from rgo.course import grade, release
    source = nbformat.read(path, as_version=4)
    points, namespace = release.execute(answered(release.student_version(source), source), source, path.parent,
                                       student)
    assert sum(points.values()) == grade.ASSIGNMENTS[path.stem].points, f"{path.stem}'s solution fails: {points}"
    return {k[len("answer_"):]: v for k, v in namespace.items() if k.startswith("answer_")}


# the nbgrader round trip's harness: what a student hands in, and what the gradebook then holds

def submit(root, student, name, nb) -> Path:
    """Put a student's notebook where ``nbgrader autograde`` looks for it (as ``nbgrader collect`` would).

    Parameters
    ----------
    root : path-like
        The course directory.
    student : str
        The student's id.
    name : str
        The assignment.
    nb : nbformat.NotebookNode
        The student's notebook.

    Returns
    -------
    pathlib.Path
        The submitted file.
    """
    import nbformat

    d = Path(root) / "submitted" / student / name
    d.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, d / f"{name}.ipynb")
    return d / f"{name}.ipynb"



def scores(root, name, student) -> dict:
    """A student's autograded score for each test cell of an assignment, from the course's gradebook.

    Parameters
    ----------
    root : path-like
        The course directory.
    name : str
        The assignment.
    student : str
        The student.

    Returns
    -------
    dict
        Grade id -> points scored (``{"test-a": 2.0, "test-b": 0.0, ...}``).
    """
    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{Path(root).resolve() / 'gradebook.db'}") as gb:
        sub = gb.find_submission_notebook(name, name, student)
        return {g.name: float(g.score) for g in sub.grades if g.cell.max_score}



def answered(students, source, answers=None):
    """A submission: the release version with its answer cells filled in.

    Parameters
    ----------
    students : nbformat.NotebookNode
        The students' version.
    source : nbformat.NotebookNode
        The assignment with its solutions.
    answers : dict, optional
        Part label -> the code a student wrote in that part's answer cell. Without it, every answer cell gets the
        solution's code (a full-marks submission); a part left out stays unanswered.

    Returns
    -------
    nbformat.NotebookNode
        The submission.
    """
    import nbformat

    from rgo.course import release
    solutions = {c.metadata.nbgrader.grade_id: c.source for c in source.cells
                 if c.metadata.get("nbgrader", {}).get("solution")}
    out = nbformat.from_dict(students)
    for c in out.cells:
        if not c.metadata.get("nbgrader", {}).get("solution"):
            continue
        gid = c.metadata.nbgrader.grade_id
        label = gid.removeprefix("answer-")
        if answers is None:
            c.source = "\n".join(ln for ln in solutions[gid].splitlines() if "### " not in ln)
        elif label in answers:
            c.source = c.source.replace(release.CODE_STUB["python"], answers[label].strip())
    return out
