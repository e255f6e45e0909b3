"""``make bench``: wall times of the notebooks and of the timings later issues name.

For each notebook it records the time under papermill (kernel start-up and
cell-by-cell execution included) beside the time of the same code run as a
plain Python script, and then every timing registered in :data:`TIMINGS`
(a callable and the target it is held against).  Results go to a CSV
(``build/bench.csv``).  This is a benchmark, not a test: nothing fails on a
slow machine.
"""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from . import REPO

#: name -> (callable taking no argument, target in seconds, what it measures)
TIMINGS: dict = {}


def timing(name, target_s, note):
    """Register a timing for ``make bench`` (a decorator).

    Parameters
    ----------
    name : str
        The row's name in bench.csv.
    target_s : float
        The target (s).
    note : str
        Where the target comes from.

    Returns
    -------
    callable
        The decorator.
    """
    def deco(fn):
        TIMINGS[name] = (fn, target_s, note)
        return fn
    return deco


def _arx_data(n, seed=1):
    from .. import data, ident
    A, B = data.table_5_3_model(1)
    u = ident.prbs(n, seed=seed)
    rng = __import__("numpy").random.default_rng(seed)
    return u, ident.simulate(A, B, u) + ident.simulate(A, [1.0], rng.normal(0, 0.02, n))


@timing("arx, 100000 samples, na = nb = 4, nk = 2", 0.05, "issue: rgo.ident.arx under 50 ms")
def _bench_arx():
    from .. import data, ident
    if not hasattr(_bench_arx, "data"):
        _bench_arx.data = _arx_data(100_000)
    ident.arx(*_bench_arx.data, 4, 4, 2, data.TS)


@timing("numpy.linalg.lstsq of the same ARX regression, 100000 samples", 0.05,
        "issue 44: the arx row at most 2x this one (the regression built outside the timing)")
def _bench_lstsq():
    import numpy as np

    from .. import ident
    if not hasattr(_bench_lstsq, "data"):
        _bench_lstsq.data = ident.regressors(*_arx_data(100_000), 4, 4, 2)
    np.linalg.lstsq(*_bench_lstsq.data, rcond=None)


@timing("order scan, 2000 samples, na, nb 1-6, nk 1-3", 2.0, "issue: rgo.ident.order_scan under 2 s")
def _bench_scan():
    from .. import data, ident
    if not hasattr(_bench_scan, "data"):
        _bench_scan.data = _arx_data(2000)
    u, y = _bench_scan.data
    ident.order_scan(u[:1000], y[:1000], u[1000:], y[1000:], range(1, 7), range(1, 7), range(1, 4), data.TS)


def notebook_script(nb_path, output_dir) -> str:
    """Return a notebook's code cells as one script, with ``output_dir`` set after the parameters cell.

    IPython magics are not allowed in the workbook's notebooks, so the code runs as plain Python.

    Parameters
    ----------
    nb_path : path-like
        The notebook.
    output_dir : str
        Its output folder.

    Returns
    -------
    str
        The script.
    """
    import nbformat
    nb = nbformat.read(nb_path, as_version=4)
    parts = []
    for c in nb.cells:
        if c.cell_type != "code":
            continue
        parts.append(c.source)
        if "parameters" in c.metadata.get("tags", []):
            parts.append(f"output_dir = {str(output_dir)!r}")
    return "\n\n".join(parts) + "\n"


def _timed(cmd, cwd, env) -> float:
    t0 = time.perf_counter()
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")
    return dt


def best_of(fn, repeat=5) -> float:
    """Best wall time of ``repeat`` calls of ``fn`` (seconds).

    Parameters
    ----------
    fn : callable
        What to time.
    repeat : int
        Calls.

    Returns
    -------
    float
        Seconds.

    Examples
    --------
    >>> best_of(lambda: sum(range(10)), repeat=2) >= 0
    True
    """
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def trivial_notebook(path) -> Path:
    """Write the floor notebook T0 is timed on: a parameters cell and one cell importing what every chapter imports.

    Parameters
    ----------
    path : path-like
        Where to write it.

    Returns
    -------
    pathlib.Path
        The notebook written.
    """
    import nbformat
    nb = nbformat.v4.new_notebook()
    params = nbformat.v4.new_code_cell('output_dir = "../build"')
    params.metadata["tags"] = ["parameters"]
    nb.cells = [params, nbformat.v4.new_code_cell("import numpy\nimport scipy\nimport pandas\nimport matplotlib.pyplot\n"
                                                  "import control\n\nimport rgo")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    path = Path(path)
    nbformat.write(nb, path)
    return path


def _time_notebook(nb, out, env):
    t_pm = _timed([sys.executable, "-m", "papermill", "-k", "python3", "--cwd", str(nb.parent),
                   "--no-progress-bar", "--log-level", "WARNING", "--execution-timeout", "900",
                   str(nb), str(out / "executed.ipynb"), "-p", "output_dir", str(out / "pm")], nb.parent, env)
    script = out / "script.py"
    script.write_text(notebook_script(nb, out / "script"))
    t_py = _timed([sys.executable, str(script)], nb.parent, env)
    return t_pm, t_py


def _row(what, seconds, t0, *, script="", target="", note=""):
    return {"what": what, "seconds": f"{seconds:.3f}", "T0_multiple": f"{seconds / t0:.2f}",
            "script_seconds": script, "target_seconds": target, "note": note}


def run(notebooks, out_csv, *, make_targets=True) -> list[dict]:
    """Time everything ``make bench`` reports and write it to ``out_csv``; every time also as a multiple of T0.

    T0 is the trivial notebook (:func:`trivial_notebook`) under papermill, timed first in the same run, so that
    numbers from different machines can be compared. Then each notebook under papermill beside the same code as
    a plain script; with ``make_targets``, ``make -j2 figures`` from an empty build folder, ``make html`` and
    ``make test`` after it (the reviewer's two commands, the venv present), the live book's start times in Chromium
    (:func:`live_rows`, on the book ``make html`` built) and ``make check`` (the fast layer); and the timings
    registered in :data:`TIMINGS`.

    Parameters
    ----------
    notebooks : list of path-like
        The chapter notebooks.
    out_csv : path-like
        The CSV to write.
    make_targets : bool
        Also time ``make -j2 figures``, ``make html``, ``make test`` and ``make check`` (a few minutes).

    Returns
    -------
    list of dict
        The rows written to ``out_csv``.
    """
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("MAKEFLAGS", None)
    env.pop("MFLAGS", None)
    env.pop("MAKELEVEL", None)
    repo = REPO                                   # the working tree whose Makefile is timed
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        t0_dir = tmp / "t0"
        t0_dir.mkdir()
        t0_nb = trivial_notebook(t0_dir / "t0.ipynb")
        runs = [_time_notebook(t0_nb, t0_dir, env) for _ in range(3)]
        t0, t0_py = min(r[0] for r in runs), min(r[1] for r in runs)
        rows.append(_row("T0: trivial notebook (parameters cell + imports of numpy, scipy, pandas, matplotlib, "
                         "control, rgo)", t0, t0, script=f"{t0_py:.3f}", note="papermill, best of 3; the unit"))
        print(f"T0 = {t0:.2f} s under papermill ({t0_py:.2f} s as a script)")
        total_pm = total_py = 0.0
        worst = ("", 0.0)
        for nb in notebooks:
            nb = Path(nb).resolve()
            out = tmp / nb.stem
            out.mkdir(parents=True)
            t_pm, t_py = _time_notebook(nb, out, env)
            total_pm, total_py = total_pm + t_pm, total_py + t_py
            worst = max(worst, (nb.name, t_pm), key=lambda w: w[1])
            rows.append(_row(f"notebook {nb.name}", t_pm, t0, script=f"{t_py:.3f}", target=f"{2.5 * t0:.3f}",
                             note="papermill vs the same code as a plain script; target 2.5 T0"))
            print(f"{nb.name}: papermill {t_pm:.2f} s = {t_pm / t0:.2f} T0, script {t_py:.2f} s")
        if notebooks:
            rows.append(_row("all notebooks, papermill total", total_pm, t0, script=f"{total_py:.3f}",
                             note=f"papermill / script = {total_pm / total_py:.2f} (target 1.5); slowest {worst[0]}"))
            print(f"papermill total {total_pm:.1f} s, script total {total_py:.1f} s: ratio {total_pm / total_py:.2f}")
        if make_targets:
            build = tmp / "build"
            t_fig = _timed(["make", "-s", "-j2", "figures", f"BUILD={build}"], repo, env)
            rows.append(_row("make -j2 figures, empty build, venv present", t_fig, t0, target=f"{7 * t0:.3f}",
                             note="target 7 T0"))
            print(f"make -j2 figures: {t_fig:.1f} s = {t_fig / t0:.2f} T0")
            t_html = _timed(["make", "-s", "html", f"BUILD={build}"], repo, env)
            rows.append(_row("make html, after make figures", t_html, t0,
                             note="the book: make exercises, then Sphinx on the executed notebooks (not run again)"))
            print(f"make html: {t_html:.1f} s = {t_html / t0:.2f} T0")
            rows += live_rows(build / "html", t0)
            t_test = _timed(["make", "-s", "test", f"BUILD={build}"], repo, env)
            rows.append(_row("make test, after make figures and make html, venv present", t_test, t0,
                             target=f"{45 * t0:.3f}",
                             note="target 45 T0 (issue 31); every layer: the fast one, the off-default and invalid-value runs, "
                                  "the course kit, the JupyterLab and the book browser tests"))
            print(f"make test: {t_test:.1f} s = {t_test / t0:.2f} T0")
            t_check = _timed(["make", "-s", "check"], repo, env)
            rows.append(_row("make check, the fast layer (no notebook runs, no build)", t_check, t0,
                             target=f"{6 * t0:.3f}",
                             note="target 6 T0; unit tests, doctests, property tests, ruff, docstring validation"))
            print(f"make check: {t_check:.1f} s = {t_check / t0:.2f} T0")
    for name, (fn, target, note) in TIMINGS.items():
        t = best_of(fn)
        rows.append(_row(name, t, t0, target=f"{target:g}", note=note))
        print(f"{name}: {t:.4f} s (target {target:g} s)")
    scores = mutation_rows(Path(out_csv).parent / "mutation.csv")
    for r in scores:
        print(r["what"])
    rows += scores
    _write(rows, out_csv)
    return rows


def _write(rows, out_csv):
    out_csv = Path(out_csv)
    out_csv.parent.mkdir(parents=True, exist_ok=True)
    with out_csv.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["what", "seconds", "T0_multiple", "script_seconds", "target_seconds", "note"],
                           lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    print(f"-> {out_csv}")


#: the live book's three start times (issue 34): what is clicked, what is waited for, the target on a quiet machine
#: (the notebook's execution indicator says idle before a kernel exists: the kernel is ready when it says idle
#: after it has said anything else, the kernel's start)
KERNEL_IDLE = """(() => {
    const s = (document.querySelector('.jp-Notebook-ExecutionIndicator') || {getAttribute: () => null})
        .getAttribute('data-status');
    if (s && s !== 'idle') window.rgoKernelStarting = true;
    return s === 'idle' && window.rgoKernelStarting === true;
})()"""
LIVE = {
    "kernel": ("chapters/06_pole_placement.html", KERNEL_IDLE, 10.0),
    "explorer": ("exercises/06d_explorer.html", "document.querySelector('.jp-CodeConsole .rgo-explorer img')", 12.0),
}
LIVE_WARM_TARGET_S = 6.0


def _live_click(context, base, page_path, ready_js, limit_s=300.0) -> float:
    """Seconds from the click on the page's live link to ``ready_js`` holding, in a new page of ``context``."""
    page = context.new_page()
    try:
        page.goto(base + page_path)
        link = page.locator("a.rgo-live").first
        t0 = time.perf_counter()
        link.click()
        page.wait_for_function(f"() => !!{ready_js}", timeout=limit_s * 1000, polling=50)
        return time.perf_counter() - t0
    finally:
        page.close()


#: run one cell's code on the live notebook's kernel; its status and seconds (window.jupyterapp: exposeAppInBrowser)
_RUN_ONE = """async ([code]) => { const k = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
    const t0 = performance.now(); const reply = await k.requestExecute({code, store_history: false}).done;
    return [reply.content.status, (performance.now() - t0) / 1000]; }"""


def _first_cell(context, base, limit_s=300.0) -> float:
    """Seconds Chapter 6's first computing cell (its imports) takes in the live book once the stack has loaded (the
    console's "imported in" line of the site's start of Pyodide), its parameters cell run before it."""
    import nbformat

    from .lite import expose_app
    code = [c.source for c in nbformat.read(REPO / "notebooks" / "06_pole_placement.ipynb", as_version=4).cells
            if c.cell_type == "code"][:2]
    page = context.new_page()
    try:
        page.route("**/jupyter-lite.json", expose_app)
        said = []
        page.on("console", lambda m: said.append(m.text) if m.text.startswith("rgo: ") else None)
        page.goto(base + "lite/notebooks/index.html?path=chapters/06_pole_placement.ipynb")
        deadline = time.monotonic() + limit_s
        while not any(" imported in " in t or " failed" in t for t in said):
            if time.monotonic() > deadline:
                raise RuntimeError("the live book's stack did not load")
            page.wait_for_timeout(100)
        page.wait_for_function("() => window.jupyterapp.shell.currentWidget.sessionContext.kernelDisplayStatus "
                               "=== 'idle'", timeout=limit_s * 1000)
        status, _ = page.evaluate(_RUN_ONE, [code[0]])
        status2, seconds = page.evaluate(_RUN_ONE, [code[1]])
        if (status, status2) != ("ok", "ok"):
            raise RuntimeError(f"Chapter 6's first cells failed live: {status}, {status2}")
        return seconds
    finally:
        page.close()


def live_times(html, runs=3) -> dict:
    """The live book's start times in Debian's Chromium (Playwright), the book served from 127.0.0.1.

    Each run starts a browser profile of its own (an empty cache): the click on Chapter 6's live link to its kernel
    idle (``kernel``), then the same click again in the same profile (``warm``: a second visit, the cache warm),
    then, in another fresh profile, the click on the explorer's page to the live explorer's first picture
    (``explorer``); then, in a third, Chapter 6's first computing cell once the stack has loaded (``first``,
    :func:`_first_cell`; issue 46's target: 2 T0).

    Parameters
    ----------
    html : path-like
        The built book (``build/html``, with ``lite/``).
    runs : int
        Runs of each.

    Returns
    -------
    dict
        ``kernel``, ``warm``, ``explorer``, ``first``: lists of seconds.

    Raises
    ------
    RuntimeError
        Playwright or Chromium is missing, or the live book is not built (the message says which).
    """
    import functools
    import http.server
    import shutil
    import threading
    html = Path(html)
    if not (html / "lite" / "static" / "pyodide" / "pyodide-lock.json").is_file():
        raise RuntimeError(f"no live book in {html}/lite (make html builds it)")
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        raise RuntimeError("Chromium is not installed (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    class Server(http.server.ThreadingHTTPServer):
        def handle_error(self, request, client_address):       # a page closed while it loaded: nothing to say
            pass

    server = Server(("127.0.0.1", 0), functools.partial(Quiet, directory=str(html)))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    base = f"http://127.0.0.1:{server.server_address[1]}/"
    times = {"kernel": [], "warm": [], "explorer": [], "first": []}
    try:
        with sync_playwright() as p, tempfile.TemporaryDirectory() as tmp:
            def profile(name):
                return p.chromium.launch_persistent_context(Path(tmp, name), executable_path=chromium,
                                                            args=["--no-sandbox"], viewport={"width": 1300, "height": 900})
            for i in range(runs):
                ctx = profile(f"kernel{i}")
                page_path, ready, _ = LIVE["kernel"]
                times["kernel"].append(_live_click(ctx, base, page_path, ready))
                times["warm"].append(_live_click(ctx, base, page_path, ready))
                ctx.close()
                ctx = profile(f"explorer{i}")
                page_path, ready, _ = LIVE["explorer"]
                times["explorer"].append(_live_click(ctx, base, page_path, ready))
                ctx.close()
                ctx = profile(f"first{i}")
                times["first"].append(_first_cell(ctx, base))
                ctx.close()
    finally:
        server.shutdown()
    return times


def live_rows(html, t0, runs=3) -> list[dict]:
    """The live book's start times (:func:`live_times`) on a quiet machine and with the other core busy (a second
    process spinning), as rows of bench.csv: the median of ``runs`` with every run in the note, and the target
    (issue 34: kernel ready 10 s, the explorer's first picture 12 s, a warm second visit 6 s; issue 46: Chapter 6's
    first cell once the stack has loaded 2 T0; twice that busy).

    Parameters
    ----------
    html : path-like
        The built book.
    t0 : float
        T0 (s).
    runs : int
        Runs of each.

    Returns
    -------
    list of dict
        Rows of bench.csv; one row saying why where the live book cannot be measured.
    """
    import statistics
    names = {"kernel": "live: kernel ready, from the click on Chapter 6's live link",
             "warm": "live: kernel ready, a second visit (the browser's cache warm)",
             "explorer": "live: the explorer's first picture, from the click on its page",
             "first": "live: Chapter 6's first computing cell (its imports), the stack loaded"}
    targets = {"kernel": LIVE["kernel"][2], "warm": LIVE_WARM_TARGET_S, "explorer": LIVE["explorer"][2],
               "first": 2 * t0}
    rows = []
    for busy in (False, True):
        spinner = subprocess.Popen([sys.executable, "-c", "while True: pass"]) if busy else None
        try:
            times = live_times(html, runs)
        except Exception as exc:                  # a benchmark: one row says why, the others stand
            return rows + [_row("live book start times", 0.0, t0, note=f"not measured: {exc}")]
        finally:
            if spinner is not None:
                spinner.kill()
                spinner.wait()
        for key, name in names.items():
            median = statistics.median(times[key])
            target = targets[key] * (2 if busy else 1)
            runs_text = ", ".join(f"{x:.2f}" if key == "first" else f"{x:.1f}" for x in times[key])
            rows.append(_row(f"{name}, {'the other core busy' if busy else 'quiet'}", median, t0,
                             target=f"{target:.3g}", note=f"median of {len(times[key])} runs ({runs_text} s) in "
                             f"Chromium; target {target:.3g} s (issue {46 if key == 'first' else 34})"))
            print(f"{rows[-1]['what']}: {median:.2f} s = {median / t0:.2f} T0 (runs {runs_text} s; "
                  f"target {target:.3g} s)")
    return rows


def mutation_rows(path) -> list[dict]:
    """The last ``make mutation``'s scores (``build/mutation.csv``) as rows of bench.csv, one per module.

    ``make bench`` does not run the mutation tester (half an hour); it reports what the last run found, or one
    row saying that there is none.

    Parameters
    ----------
    path : path-like
        ``build/mutation.csv``.

    Returns
    -------
    list of dict
        Rows of bench.csv (``what``, ``seconds`` empty, ``note`` with the counts).
    """
    path = Path(path)
    if not path.is_file():
        return [{"what": "mutation score", "seconds": "", "T0_multiple": "", "script_seconds": "",
                 "target_seconds": "", "note": "no build/mutation.csv: run make mutation"}]
    with path.open(newline="") as fh:
        return [{"what": f"mutation score rgo/{r['module']}.py: {r['score']} %", "seconds": "", "T0_multiple": "",
                 "script_seconds": "", "target_seconds": "",
                 "note": f"make mutation: {r['killed']} of {r['mutants']} mutants killed, {r['survived']} survived, "
                         f"{r['equivalent']} of them equivalent; target 85 %"} for r in csv.DictReader(fh)]


def main(argv=None, prog="python -m rgo bench") -> int:
    """Command line: ``python -m rgo bench`` (``make bench``).

    Parameters
    ----------
    argv : list of str, optional
        The command line (default: ``sys.argv[1:]``).
    prog : str
        The command's name in its help (:mod:`rgo.__main__` runs it).

    Returns
    -------
    int
        The exit status (0 on success).

    """
    p = argparse.ArgumentParser(prog=prog, description=__doc__.splitlines()[0])
    p.add_argument("notebooks", nargs="*")
    p.add_argument("--out", default="build/bench.csv")
    p.add_argument("--no-make", action="store_true", help="skip timing make -j2 figures, html, test and check")
    p.add_argument("--live-only", metavar="HTML", help="time T0 and the live book's start times on the book built "
                                                      "in HTML (build/html) only")
    a = p.parse_args(argv)
    if a.live_only:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = min(_time_notebook(trivial_notebook(Path(tmp, "t0.ipynb")), Path(tmp), dict(os.environ))[0]
                     for _ in range(3))
        print(f"T0 = {t0:.2f} s under papermill")
        rows = [_row("T0: trivial notebook", t0, t0, note="papermill, best of 3; the unit")] + live_rows(a.live_only, t0)
        _write(rows, a.out)
        return 0
    run(a.notebooks, a.out, make_targets=not a.no_make)
    return 0


@timing("explorer: one slider move redrawn natively (design, the picture, cut into its seven panels' PNGs)", 0.15,
        "issue 23: a redraw in at most 150 ms natively (the live book's browser figure: tests/test_lite.py)")
def _bench_explorer():
    # what Explorer.redraw does: the next design of a slider's small steps into the explorer's picture
    from .. import data
    from ..course import explore
    if not hasattr(_bench_explorer, "picture"):
        _bench_explorer.picture, _bench_explorer.k = explore.Picture(sticky=True), 0
    _bench_explorer.k = (_bench_explorer.k + 1) % 5                      # another root at every move
    roots = data.closed_loop_roots()
    _bench_explorer.picture.show([roots[0] - 0.01 * _bench_explorer.k, *roots[1:]], 6, 1)
    _bench_explorer.picture.panel_pngs()


@timing("design the 8 controllers of Tables 6.1-6.3", 0.01, "issue: minimal order + n_p = 0..7 under 10 ms")
def _bench_design():
    from .. import data, design
    if not hasattr(_bench_design, "plant"):
        A1, B = data.table_5_3_model(1)
        _bench_design.plant = (design.with_integrator(A1), B, design.poly_from_roots(data.closed_loop_roots()))
    design.controller_family(*_bench_design.plant)


@timing("Monte Carlo, 10000 plants x 9 controllers", 5.0, "issue: 10,000 plants under 5 s (Schur-Cohn, no eigenvalues)")
def _bench_monte_carlo():
    import numpy as np

    from .. import data, robust
    Ai, B, T, C = robust.thesis_design()
    A1, B1 = data.table_5_3_model(1)
    theta = np.r_[A1[1:], B1[2:]]
    robust.monte_carlo(theta, np.diag((theta * 0.01) ** 2), C, n=10000, seed=0, na=4, nk=2, integral=True)

