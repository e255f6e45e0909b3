"""``make figures``'s notebook runner: one notebook through papermill, quietly, with what it made and used.

``python -m rgo runner run NOTEBOOK TARGET --build BUILD`` executes ``NOTEBOOK`` with papermill (kernel
``python3``, working directory the notebook's folder, ``output_dir`` the build folder) into ``TARGET``, written
under a temporary name and renamed only on success.  It adds one last cell to the run that writes
``BUILD/deps/<name>.mk`` (:func:`rgo.workbook.runner.write_deps`: the ``rgo`` modules the run imported, the data it read,
the files it wrote) and removes that cell again from the executed notebook.  The kernel's own chatter on stderr
(the interrupt it logs while shutting down) is kept out of the terminal; on success the runner
prints one line, on failure the failing cell's traceback and whatever the kernel printed.

``python -m rgo runner summary BUILD`` prints the totals over every notebook run recorded in ``BUILD/runs/``.

``python -m rgo recording FILE ...`` (:func:`recording_main`) runs Chapter 8's notebook through papermill on a recording
of one's own. Every kernel runs on Unix sockets (:mod:`rgo.workbook.kernels`).
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import os
import re
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

from .. import data

MANIFEST_TAG = "rgo-manifest"
_ANSI = re.compile(r"\x1b\[[0-9;]*m")
#: kernel stderr lines that say nothing about the notebook (ipykernel's notices on a local TCP kernel)
_NOISE = ("Kernel is running over TCP without encryption", "KeyboardInterrupt caught in kernel")


def _manifest_cell(name, target, build, repo):
    import nbformat
    src = (f"# {MANIFEST_TAG}: added by rgo.workbook.runner and removed from the executed notebook\n"
           "import rgo.workbook.runner as _rgo_runner\n"
           f"_rgo_runner.write_deps({name!r}, {str(target)!r}, {str(Path(build) / 'deps')!r}, {str(repo)!r})\n")
    cell = nbformat.v4.new_code_cell(src)
    cell.metadata["tags"] = [MANIFEST_TAG]
    return cell


def _claims(part: Path) -> Counter:
    if not part.is_file():
        return Counter()
    with part.open(newline="", encoding="utf-8") as fh:
        return Counter(r["status"] for r in csv.DictReader(fh))


def describe(name, seconds, outputs, claims) -> str:
    """The one line ``make`` prints for a notebook that ran.

    Parameters
    ----------
    name : str
        The notebook.
    seconds : float
        Its wall time.
    outputs : list of str
        The files it wrote.
    claims : collections.Counter
        Its claims by status.

    Returns
    -------
    str
        The line.

    Examples
    --------
    >>> describe("03_mechanics", 3.21, ["build/figures/fig_3_7.png", "build/tables/table_3_2.csv"],
    ...          Counter(reproduced=30, discrepancy=20))
    '03_mechanics            3.2 s   1 figure, 1 table, 50 claims (30 reproduced, 20 discrepancy)'
    """
    figs = sum(1 for o in outputs if "/figures/" in o and o.endswith(".png"))
    tabs = sum(1 for o in outputs if "/tables/" in o)
    ctrl = sum(1 for o in outputs if "/controllers/" in o and o.endswith(".json"))
    parts = [f"{figs} figure{'s' * (figs != 1)}", f"{tabs} table{'s' * (tabs != 1)}"]
    if ctrl:
        parts.append(f"{ctrl} controllers")
    n = sum(claims.values())
    if n:
        parts.append(f"{n} claims (" + ", ".join(f"{claims[s]} {s}" for s in _ledger_statuses()
                                                if claims[s]) + ")")
    return f"{name:<22} {seconds:5.1f} s   " + ", ".join(parts)


def _ledger_statuses():
    from .ledger import STATUSES
    return STATUSES


def reproducible(nb):
    """Drop what makes an executed notebook differ from run to run: papermill's and the kernel's timestamps.

    Kept: the outputs, execution counts, the parameters papermill injected and their defaults; the cells' ids
    are made from their place and source.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        An executed notebook, changed in place.

    Returns
    -------
    nbformat.NotebookNode
        The same notebook.

    Examples
    --------
    >>> import nbformat
    >>> nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("1")])
    >>> nb.cells[0].metadata["execution"] = {"iopub.status.busy": "2026-12-13T05:08:43Z"}
    >>> nb.metadata["papermill"] = {"duration": 2.5, "parameters": {"output_dir": "../build"}}
    >>> nb = reproducible(nb)
    >>> dict(nb.cells[0].metadata), dict(nb.metadata["papermill"])
    ({}, {'parameters': {'output_dir': '../build'}})
    """
    for i, cell in enumerate(nb.cells):
        cell.metadata.pop("execution", None)
        cell.metadata.pop("papermill", None)
        # nbformat gives a notebook read without cell ids random ones: here they follow from the cell
        cell.id = hashlib.sha1(f"{i}\n{cell.cell_type}\n{cell.source}".encode()).hexdigest()[:12]
    pm_meta = nb.metadata.get("papermill")
    if pm_meta is not None:
        for key in list(pm_meta):
            if key not in ("parameters", "default_parameters", "version"):
                del pm_meta[key]
    return nb


def run(notebook, target, build, *, timeout=900, parameters=None) -> int:
    """Execute one notebook for ``make``; returns the exit status (0 on success).

    Parameters
    ----------
    notebook : path-like
        The committed notebook.
    target : path-like
        The executed notebook to write.
    build : path-like
        The build folder (the notebook's ``output_dir``).
    timeout : int
        Seconds a cell may take.
    parameters : dict, optional
        Parameters besides ``output_dir`` (a second run of a chapter on other data: the book's heat exchanger).

    Returns
    -------
    int
        0 on success, 1 on a failed notebook.
    """
    import nbformat
    import papermill as pm

    from .kernels import IPCKernelManager
    notebook, target, build = Path(notebook).resolve(), Path(target).resolve(), Path(build).resolve()
    repo = _repo()
    name = target.stem if parameters else notebook.stem     # a second run is named by its target
    part = build / "ledger.d" / f"{notebook.stem}.csv"
    from .notebook import OWN_DATA
    # a chapter on another rig's recording has no part in the thesis's ledger: the gathered ledger stays
    ledger_files = () if notebook.stem in OWN_DATA else (build / "ledger.csv", build / "ledger.md")
    for stale in (target, part, *ledger_files):
        stale.unlink(missing_ok=True)
    target.parent.mkdir(parents=True, exist_ok=True)
    nb = nbformat.read(notebook, as_version=4)
    nb.cells.append(_manifest_cell(name, target, build, repo))
    tmp = target.with_name(target.name + ".tmp.ipynb")
    output_dir = os.path.relpath(build, notebook.parent)
    t0 = time.perf_counter()
    error = None
    with tempfile.TemporaryFile(mode="w+b") as err:
        saved = os.dup(2)
        os.dup2(err.fileno(), 2)           # the kernel inherits this stderr
        try:
            pm.execute_notebook(nb, str(tmp), parameters={"output_dir": output_dir, **(parameters or {})},
                                kernel_name="python3", kernel_manager_class=IPCKernelManager,
                                cwd=str(notebook.parent), execution_timeout=timeout, progress_bar=False,
                                log_output=False, request_save_on_cell_execute=False)
        except pm.PapermillExecutionError as exc:
            error = exc
        except Exception as exc:           # a kernel that died, a timeout: report it the same way
            error = exc
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        err.seek(0)
        kernel_err = [ln for ln in err.read().decode("utf-8", "replace").splitlines()
                      if ln.strip() and not any(n in ln for n in _NOISE)]
    seconds = time.perf_counter() - t0
    if error is not None:
        tmp.unlink(missing_ok=True)
        part.unlink(missing_ok=True)
        print(f"FAILED {name} after {seconds:.1f} s", file=sys.stderr)
        if isinstance(error, pm.PapermillExecutionError):
            print(f"cell {error.cell_index} (execution count {error.exec_count}):\n{error.source}\n", file=sys.stderr)
            print(_ANSI.sub("", "\n".join(error.traceback)), file=sys.stderr)
        else:
            print(f"{type(error).__name__}: {error}", file=sys.stderr)
        if kernel_err:
            print("kernel stderr:\n" + "\n".join(kernel_err), file=sys.stderr)
        return 1
    out = nbformat.read(tmp, as_version=4)
    out.cells = [c for c in out.cells if MANIFEST_TAG not in c.get("metadata", {}).get("tags", [])]
    nbformat.write(reproducible(out), tmp)
    tmp.replace(target)
    rec = json.loads((build / "deps" / f"{name}.json").read_text(encoding="utf-8"))
    claims = _claims(part)
    runs = build / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    (runs / f"{name}.json").write_text(json.dumps({"notebook": name, "seconds": round(seconds, 3),
                                                   "outputs": rec["outputs"], "claims": dict(claims)}, indent=1) + "\n")
    print(describe(name, seconds, rec["outputs"], claims), flush=True)
    for ln in kernel_err:                  # a successful run that printed to stderr: show it, it is news
        print(f"  {name} stderr: {ln}")
    return 0


def summary(build) -> str:
    """One paragraph over every run recorded in ``<build>/runs/``: notebooks, figures, tables, claims.

    Parameters
    ----------
    build : path-like
        The build folder.

    Returns
    -------
    str
        The paragraph.
    """
    recs = [json.loads(p.read_text()) for p in sorted(Path(build, "runs").glob("*.json"))]
    outputs = [o for r in recs for o in r["outputs"]]
    claims = Counter()
    for r in recs:
        claims.update(r["claims"])
    line = describe(f"{len(recs)} notebooks", sum(r["seconds"] for r in recs), outputs, claims)
    return line.replace(" s   ", " s of notebook time   ", 1)


def main(argv=None, prog="python -m rgo runner") -> int:
    """Command line: ``python -m rgo runner run|summary`` (``make figures``).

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
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="execute one notebook for make")
    r.add_argument("notebook")
    r.add_argument("target")
    r.add_argument("--build", required=True)
    r.add_argument("--timeout", type=int, default=900)
    r.add_argument("--set", action="append", default=[], metavar="NAME=JSON",
                   help="a parameter besides output_dir, its value in JSON (repeatable)")
    s = sub.add_parser("summary", help="totals over the runs recorded in BUILD/runs")
    s.add_argument("build")
    a = p.parse_args(argv)
    if a.cmd == "run":
        try:
            given = {k: json.loads(v) for k, _, v in (item.partition("=") for item in a.set)}
        except json.JSONDecodeError as exc:
            print(f"{prog}: --set takes NAME=JSON: {exc}", file=sys.stderr)
            return 2
        return run(a.notebook, a.target, a.build, timeout=a.timeout, parameters=given or None)
    print(summary(a.build))
    return 0


# ---------------------------------------------------------------------------------------------- what a run used and made
def _repo() -> Path:
    """The repository: the folder that holds ``data/``."""
    return data.root().resolve().parent


def _repo_path(p, repo: Path) -> str:
    p = Path(p).resolve()
    try:
        return p.relative_to(repo).as_posix()
    except ValueError:
        return p.as_posix()


def run_record(target, repo=None) -> dict:
    """What this process's notebook run imported from ``rgo``, read from ``data/`` and wrote, as repository paths.

    Parameters
    ----------
    target : str or path-like
        The executed notebook that ``make`` builds from this run.
    repo : path-like, optional
        The repository's top folder (default: the parent of ``data/``).

    Returns
    -------
    dict
        ``target``, ``modules`` (the ``rgo`` source files in ``sys.modules``, so those imported through other
        ``rgo`` modules too), ``inputs`` (the files found through :func:`rgo.data.path`) and ``outputs``.

    Examples
    --------
    >>> rec = run_record("build/notebooks/x.ipynb")
    >>> "rgo/workbook/notebook.py" in rec["modules"], "rgo/data.py" in rec["modules"]
    (True, True)
    """
    repo = Path(repo).resolve() if repo is not None else _repo()
    pkg = Path(__file__).resolve().parent.parent          # the rgo package, with its rooms
    modules = sorted({_repo_path(m.__file__, repo) for name, m in list(sys.modules.items())
                      if (name == "rgo" or name.startswith("rgo.")) and getattr(m, "__file__", None)
                      and pkg in Path(m.__file__).resolve().parents})
    return {"target": _repo_path(target, repo), "modules": modules,
            "inputs": [_repo_path(p, repo) for p in data.USED],
            "outputs": [_repo_path(p, repo) for p in data.WRITTEN]}


def write_deps(name: str, target, deps_dir, repo=None) -> Path:
    """Write ``<deps_dir>/<name>.mk``: the make rules that tie a notebook's executed copy to what its run used and made.

    The executed notebook depends on the ``rgo`` modules the run actually imported (directly or through other
    ``rgo`` modules), the data files it read and ``pyproject.toml``; and on ``FORCE`` whenever one of the files it
    wrote is missing, so that deleting a figure and running ``make figures`` brings it back.  Every prerequisite also
    gets an empty rule, so that a deleted module or data file re-runs the notebook instead of stopping make (as
    ``gcc -MP`` does).

    Parameters
    ----------
    name : str
        The notebook's name (its file name without ``.ipynb``).
    target : str or path-like
        The executed notebook make builds.
    deps_dir : str or path-like
        Where to write (``build/deps``).
    repo : path-like, optional
        The repository's top folder.

    Returns
    -------
    pathlib.Path
        The ``.mk`` file written.
    """
    rec = run_record(target, repo)
    var = "OUTPUTS_" + "".join(c if c.isalnum() else "_" for c in name)
    prereqs = rec["modules"] + rec["inputs"] + ["pyproject.toml"]
    lines = [f"# {name}: what its last run imported, read and wrote (rgo.workbook.runner.write_deps); included by the Makefile",
             f"{rec['target']}: " + " ".join(prereqs),
             f"{var} := " + " ".join(rec["outputs"]),
             f"{rec['target']}: $(if $(filter-out $(wildcard $({var})),$({var})),FORCE)",
             " ".join(prereqs) + ":"]
    d = Path(deps_dir)
    d.mkdir(parents=True, exist_ok=True)
    p = d / f"{name}.mk"
    tmp = p.with_suffix(".mk.tmp")
    tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")
    tmp.replace(p)
    (d / f"{name}.json").write_text(json.dumps(rec, indent=1) + "\n", encoding="utf-8")
    return p


def recording_main(argv=None, prog="python -m rgo recording") -> int:
    """``python -m rgo recording FILE --u COL --y COL (--t COL | --Ts SECONDS) ...``: run Chapter 8 on a recording.

    The recording is read and checked first (a fault: one line naming the file, the row or column and the problem,
    exit status 2); then ``notebooks/08_your_recording.ipynb`` runs through papermill with the options as its
    parameters, and writes into ``--out``: the executed notebook, its figures (``figures/``), ``model.json``,
    ``controller.json`` and ``controller.h``.

    Parameters
    ----------
    argv : list of str, optional
        The command line after ``recording`` (default: ``sys.argv[1:]``).
    prog : str
        The command's name, for its messages.

    Returns
    -------
    int
        0 when the chapter ran; 2 for a recording or an option refused; 1 when the chapter stopped (its one line).
    """
    import argparse
    import sys

    from .. import recording

    p = argparse.ArgumentParser(prog=prog, description="the thesis's chain (Chapters 5-7) on a recording of yours")
    p.add_argument("file", help="a CSV file: one header line, comma-separated numbers")
    p.add_argument("--u", required=True, help="the input column")
    p.add_argument("--y", required=True, help="the output column")
    when = p.add_mutually_exclusive_group(required=True)
    when.add_argument("--t", help="the time column (s)")
    when.add_argument("--Ts", type=float, help="the sampling time (s), where the file has no time column")
    p.add_argument("--orders", type=int, nargs=3, metavar=("NA", "NB", "NK"), help="the ARX structure (default: "
                   "a scan of na, nb in 2..6 and nk in 1..2, chosen on the validation part)")
    p.add_argument("--validation", type=float, default=0.5, help="the fraction kept for validation (default 0.5)")
    p.add_argument("--roots", type=float, nargs="+", help="real closed-loop roots added to the model's own poles "
                   "(default 0.8 0.7)")
    p.add_argument("--method", choices=("arx", "oe"), default="arx")
    p.add_argument("--detrend", choices=("mean", "linear", "none"), default="mean")
    p.add_argument("--no-integral", action="store_true", help="design without integral action")
    p.add_argument("--out", default="recording-out", help="the folder written (default recording-out)")
    a = p.parse_args(argv)
    try:
        recording.read(a.file, u=a.u, y=a.y, t=a.t, Ts=a.Ts, detrend=a.detrend)
    except (recording.RecordingError, ValueError, TypeError, OSError) as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    import papermill

    from .kernels import IPCKernelManager
    notebooks = Path(__file__).resolve().parents[2] / "notebooks"
    out = Path(a.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    params = {"output_dir": str(out), "recording": str(Path(a.file).resolve()), "columns": [a.u, a.y],
              "t_column": a.t or "", "Ts": a.Ts or 1.0, "detrend": a.detrend,
              "validation": a.validation, "orders": list(a.orders or []), "method": a.method,
              "integral": not a.no_integral}
    if a.roots:
        params["roots"] = list(a.roots)
    try:
        papermill.execute_notebook(str(notebooks / "08_your_recording.ipynb"), str(out / "08_your_recording.ipynb"),
                                   parameters=params, cwd=str(notebooks), kernel_name="python3", progress_bar=False,
                                   kernel_manager_class=IPCKernelManager)
    except papermill.PapermillExecutionError as exc:
        print(f"{prog}: {a.file}: {exc.ename}: {str(exc.evalue).splitlines()[0] if exc.evalue else ''}",
              file=sys.stderr)
        return 1
    for f in ("model.json", "controller.json", "controller.h"):     # the chapter's exports, into the folder itself
        (out / "recording" / f).replace(out / f)
    (out / "recording").rmdir()
    print(f"{prog}: {a.file}: the chapter ran; {', '.join(sorted(f.name for f in out.iterdir() if f.is_file()))} "
          f"in {out}")
    return 0
