"""``make html``: the HTML book, built by Sphinx with MyST-NB and the book theme from what ``make figures`` made.

The book renders the executed notebooks of ``build/notebooks/`` (MyST-NB does not run them again), the students'
versions of the exercises (``make exercises``), the reviewer's report, the claims ledger, a figure gallery and the
API reference (Sphinx's autodoc, through numpydoc).  The book's configuration and its index, with the tables of
contents, are files (``rgo/workbook/book_src/conf.py`` and ``index.md``); this module copies them into
``<build>/book/`` and writes there only the pages made from the build (the chapters' pages, the ledger, the
gallery, the API reference, the teacher's guide); Sphinx writes the HTML into ``<build>/html/``.

The chapters are listed by a glob of the chapter-ordered notebook names (``03_mechanics``, ``04a_...``), each
notebook's first heading its title; the assignments by name (a test keeps the list whole); the figures are found
in the build folder with what :func:`rgo.workbook.figures.save_figure` recorded of them, the claims in the ledger
parts.
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
from pathlib import Path

_NB = re.compile(r"^(\d\d)([a-z]?)_(.+)\.ipynb$")

#: The thesis, as a reader holding it cites it (its author is not named in the surviving text).
REFERENCE = ("*Design and implementation of a control system for a powered reciprocating gait orthosis*, "
             "PhD thesis, University of Salford, Salford, UK, 1997 (the author's name is not legible in the "
             "surviving copy)")

#: The API reference's modules, in the order a reader meets them.
#: The API reference: what users call. The thesis's methods, the course (grading, the explorer, the students'
#: versions), and of the machinery only what a notebook calls (its start, its figures and its claims); the build
#: tools (runner, report, book, lite, bench, synthetic) are documented in their modules, not in the book.
API_MODULES = ("rgo.data", "rgo.poly", "rgo.checks", "rgo.mechanics", "rgo.motor", "rgo.driver", "rgo.pendulum", "rgo.recording", "rgo.ident", "rgo.design",
               "rgo.robust", "rgo.rst", "rgo.sim", "rgo.sampling", "rgo.course.grade", "rgo.course.grading", "rgo.course.explore",
               "rgo.course.release", "rgo.workbook.notebook", "rgo.workbook.figures", "rgo.workbook.ledger")

#: the book's checked-in sources: its Sphinx configuration and its index with the tables of contents
BOOK_SRC = Path(__file__).with_name("book_src")


def chapters(notebook_dir) -> list[dict]:
    """List the chapter notebooks in order with their titles.

    Parameters
    ----------
    notebook_dir : path-like
        A folder of notebooks named ``NN[a-z]_title.ipynb``.

    Returns
    -------
    list of dict
        ``stem``, ``chapter`` (int) and ``title`` (the first heading) of each notebook, in name order.

    Examples
    --------
    >>> from rgo import data
    >>> [c["stem"] for c in chapters(data.root().parent / "notebooks")][:1]
    ['03_mechanics']
    """
    import nbformat
    out = []
    for p in sorted(Path(notebook_dir).glob("*.ipynb")):
        m = _NB.match(p.name)
        if not m:
            continue
        nb = nbformat.read(p, as_version=4)
        first = next((c.source for c in nb.cells if c.cell_type == "markdown"), "")
        title = next((ln.lstrip("# ").strip() for ln in first.splitlines() if ln.startswith("#")), p.stem)
        out.append({"stem": p.stem, "chapter": int(m.group(1)), "title": title})
    return out


def _key(name: str):
    parts = re.split(r"[_.]", name)
    return [(0, int(x), "") if x.isdigit() else (1, 0, x) for x in parts]


def figures(build) -> list[dict]:
    """The figures of a build, in thesis order, with what :func:`rgo.workbook.figures.save_figure` recorded of each.

    Parameters
    ----------
    build : path-like
        The build folder of ``make figures``.

    Returns
    -------
    list of dict
        ``number``, ``notebook``, ``title``, ``kind``, ``in_thesis``, ``png`` (the file) and ``anchor``.
    """
    from . import figures as _fig
    out = []
    for png in sorted((Path(build) / "figures").glob("fig_*.png"), key=lambda p: _key(p.stem)):
        meta = png.with_suffix(".json")
        if not meta.is_file():
            raise FileNotFoundError(f"{png} has no {meta.name}: run make figures (rgo.workbook.figures.save_figure writes it)")
        info = json.loads(meta.read_text(encoding="utf-8"))
        info.update(png=png, anchor=_fig.anchor(info["number"]))
        out.append(info)
    return out


def caption(info: dict) -> str:
    """The gallery's caption of a figure, in the workbook's words: what is drawn and what it reproduces.

    Parameters
    ----------
    info : dict
        One entry of :func:`figures`.

    Returns
    -------
    str
        Markdown.

    Examples
    --------
    >>> caption({"number": "4.26", "title": "Fig 4.26: leg released, model against recording", "kind": "SYNTHETIC",
    ...          "in_thesis": True, "notebook": "04c_leg_pendulum"})
    '**Figure 4.26** · SYNTHETIC data. Leg released, model against recording. Redraws the thesis’s Figure 4.26 (Chapter 4).'
    """
    number = info["number"]
    title = re.sub(r"^\s*Fig(ure)?\.?\s*[\dx.]+[a-z]?\s*(\([^)]*\))?\s*[:.,-]?\s*", "", info["title"] or "").strip()
    title = title[:1].upper() + title[1:] if title else "(untitled)"
    kind = {"SYNTHETIC": " · SYNTHETIC data", "SIMULATION": " · SIMULATION"}.get(info["kind"], "")
    ch = number.split(".")[0]
    what = (f"Redraws the thesis’s Figure {number} (Chapter {ch})." if info["in_thesis"]
            else f"Not in the thesis: the workbook’s own figure for Chapter {ch}.")
    return f"**Figure {number}**{kind}. {title.rstrip('.')}. {what}"


def claim_pages(build) -> dict:
    """Where each claim is recorded: claim id -> ``chapters/<notebook>.html#claim-<id>``, from the ledger parts.

    Parameters
    ----------
    build : path-like
        The build folder (with ``ledger.d/``).

    Returns
    -------
    dict
        Claim id -> page and anchor.
    """
    from . import ledger as _ledger
    out = {}
    for part in sorted((Path(build) / "ledger.d").glob("*.csv")):
        for row in _ledger.read(part):
            out[row["id"]] = f"chapters/{part.stem}.html#{_ledger.claim_anchor(row['id'])}"
    return out


def _gallery(build, figs) -> str:
    lines = ["# Figure gallery", "",
             f"Every figure the chapters draw ({len(figs)} of them), under its thesis number, in the order of the "
             "thesis. A thumbnail opens its chapter at the cell that draws it. Figures marked **SYNTHETIC** draw the "
             "synthetic recordings of `data/synthetic/` (the thesis's own recordings are lost); **SIMULATION** marks "
             "a simulation. A number with an `x` is a figure the thesis does not have.", ""]
    chapter = None
    for f in figs:
        ch = f["number"].split(".")[0]
        if ch != chapter:
            chapter = ch
            lines += [f"## Chapter {ch}", ""]
        rel = f"figures/{f['png'].name}"
        lines += [f":::{{figure}} {rel}", f":target: chapters/{f['notebook']}.html#{f['anchor']}",
                  ":figclass: rgo-thumb", f":alt: Figure {f['number']}", "", caption(f), ":::", ""]
    return "\n".join(lines)


#: a note longer than this is folded in the ledger's table (its first words, the rest a click away)
NOTE_FOLD = 90


def _folded(note) -> str:
    import html
    if len(note) <= NOTE_FOLD:
        return html.escape(note)
    head = note[:NOTE_FOLD].rsplit(" ", 1)[0]
    return f"<details><summary>{html.escape(head)} …</summary>{html.escape(note[len(head):])}</details>"


def ledger_table(build, pages) -> str:
    """The ledger's interactive table: itables' DataTables, offline (its bundle inside the page), every claim on one
    page, searchable, with chapter and status panes to filter by, every column sortable, long notes folded.

    Parameters
    ----------
    build : path-like
        The build folder (its ``ledger.csv``).
    pages : dict
        Claim id -> the page and anchor of the cell that records it, relative to the book's root.

    Returns
    -------
    str
        The HTML: the library's offline set-up once, then the table.
    """
    import html

    import itables
    import pandas as pd
    from itables.javascript import generate_init_offline_itables_html
    e = html.escape
    df = pd.read_csv(Path(build) / "ledger.csv", dtype=str, keep_default_na=False)

    def num(text, digits):
        return "" if text == "" else f"{float(text):.{digits}g}"

    table = pd.DataFrame({
        "claim": [f'<a href="{e(pages[i])}">{e(i)}</a>' if i in pages else e(i) for i in df.id],
        "chapter": df.chapter.map(e), "source": df.source.map(e), "quantity": df.quantity.map(e),
        "unit": df.unit.map(e), "thesis": df.thesis_value.map(e),
        "reproduced": df.reproduced_value.map(lambda t: num(t, 6)),
        "error [%]": df.rel_error.map(lambda t: "" if t == "" else f"{100 * float(t):.3g}"),
        "tolerance": df.tolerance.map(e), "status": df.status.map(e), "basis": df.basis.map(e), "cause": df.cause.map(e),
        "finding": df.finding.map(e),
        "note": df.note.map(_folded)})
    columns = list(table.columns)
    body = itables.to_html_datatable(
        table, connected=False, allow_html=True, table_id="ledger", maxBytes=0, paging=False, showIndex=False,
        # createdRow is a DataTables option itables passes on without documenting it: no warning for it
        warn_on_undocumented_option=False,
        classes="display compact rgo-ledger", style="width:100%", order=[], text_in_header_can_be_selected=False,
        # the browser's own table layout sizes the columns (DataTables' measuring of 492 rows took 0.7 s a load), and
        # each pane counts all claims (cascading the panes cost 1.2 s a load and more at every filter and sort)
        autoWidth=False,
        layout={"top1": "searchPanes", "topStart": None, "topEnd": "search", "bottomStart": "info",
                "bottomEnd": None},
        searchPanes={"columns": [columns.index("chapter"), columns.index("status")], "layout": "columns-2",
                     "cascadePanes": False, "initCollapsed": False, "threshold": 1},
        # each row in its status's colour (rgo.css), as the chapters' folds show them
        createdRow=itables.JavascriptFunction(
            f"function (row, data) {{ row.classList.add('rgo-' + String(data[{columns.index('status')}]).trim()); }}"),
        columnDefs=[{"targets": [columns.index("note")], "className": "rgo-note rgo-more"},
                    {"targets": [columns.index(c) for c in ("reproduced", "error [%]")], "type": "num"},
                    # on a phone the key columns only (rgo.css), the others on demand (the button above the table)
                    {"targets": [columns.index(c) for c in columns if c not in KEY_COLUMNS + ("note",)],
                     "className": "rgo-more"}])
    toggle = ('<button type="button" class="rgo-columns" aria-pressed="false" onclick="this.setAttribute('
              "'aria-pressed', document.body.classList.toggle('rgo-all-columns'))\">"
              f"All {len(columns)} columns</button>")
    return generate_init_offline_itables_html(itables.options.dt_bundle) + "\n" + toggle + "\n" + body


#: the ledger's columns a phone shows without sideways scrolling (the rest behind the "All columns" button)
KEY_COLUMNS = ("claim", "thesis", "reproduced", "status")


def _ledger_page(build, pages) -> str:
    import pandas as pd
    df = pd.read_csv(Path(build) / "ledger.csv", dtype=str, keep_default_na=False)
    counts = df.status.value_counts()
    from .ledger import STATUSES, meanings_markdown
    summary = ", ".join(f"{counts.get(s, 0)} {s}" for s in STATUSES if counts.get(s, 0))
    return "\n".join([
        "---", "html_theme.sidebar_primary.remove: true", "html_theme.sidebar_secondary.remove: true", "---", "",
        "# Claims ledger", "",
        f"Every number of the thesis the workbook recomputes: **{len(df)} claims: {summary}**. The thesis value is "
        "as printed (OCR digits kept), the reproduced value to six significant digits, the error relative to the "
        "thesis value. Each claim's source is the thesis's chapter, section, table, equation or figure (the OCR "
        "line after it is a secondary key); its id opens the cell of the chapter that records it. Pick chapters and "
        "statuses in the two panes above the table to filter by them, search, or click a column's header to sort "
        "by it; a long note opens with a click. On a narrow screen the table shows the claim, the thesis's and the "
        "reproduced value and the status; the button above it brings the other columns. The same ledger as "
        "{download}`CSV <_extra/ledger.csv>` and {download}`Markdown <_extra/ledger.md>`.", "",
        *meanings_markdown(),
        "```{raw} html", ledger_table(build, pages), "```", ""])


def _api_page() -> str:
    lines = ["# API reference: the `rgo` package", "",
             "The helper package the notebooks share, from its numpydoc docstrings (whose examples run as doctests "
             "in `make test`).", ""]
    for m in API_MODULES:
        # autodoc writes reStructuredText, so its directive goes through eval-rst (MyST would read it as Markdown)
        lines += [f"## `{m}`", "", "```{eval-rst}", f".. automodule:: {m}", "   :members:", "```", ""]
    return "\n".join(lines)


#: a chapter run a second time on other data (``make figures``' SECOND_RUNS): its page's title and what it shows
SECOND_RUNS = {
    "08_your_recording-exchanger": (
        "Chapter 8, run again — the heat exchanger",
        "This page is Chapter 8 run a second time, on another real recording: DaISy 97-002, a liquid-saturated steam "
        "heat exchanger (contributed by S. Bittanti and L. Piroddi, Politecnico di Milano; input the liquid flow "
        "rate `q`, output the outlet temperature `th` in deg C, 1 s sampling, 4,000 samples). The plant is "
        "nonlinear and drifts, and **the linear model identified here does not validate**: the verdict below says "
        "which tests it fails. The controller designed on it is a design on an unvalidated model, shown for the "
        "method, not as a controller for this plant."),
}


def _page_of(executed, target, second=None):
    """A chapter's page: its executed notebook, less papermill's injected parameters cell (a second parameters cell
    on the page; the run's values are in the parameters cell and the start cell's line), tagged for MyST-NB to
    remove. A second run (``second``: its title and note from :data:`SECOND_RUNS`) gets its own title and says what
    it is; its live link opens the chapter itself."""
    import nbformat
    nb = nbformat.read(executed, as_version=4)
    for cell in nb.cells:
        tags = cell.metadata.get("tags", [])
        if "injected-parameters" in tags and "remove-cell" not in tags:
            cell.metadata["tags"] = [*tags, "remove-cell"]
    name = Path(executed).name
    if second is not None:
        title, note = second
        lines = nb.cells[0].source.splitlines()
        nb.cells[0].source = "\n".join([f"# {title}", *lines[1:]])
        nb.cells.insert(1, nbformat.v4.new_markdown_cell(note))
        name = name.split("-")[0] + ".ipynb"
    nb.cells.insert(1, nbformat.v4.new_markdown_cell(_live_note("chapters", name)))
    nbformat.write(nb, target)


def live_link(folder, name) -> str:
    """The link a page gives to its notebook in the live book (:mod:`rgo.workbook.lite`), relative to the page: its
    Notebook interface (one document, no file browser: it fits a phone), whose address keeps the notebook's path, so
    that a reload or the browser's back and forward come back to it.

    Parameters
    ----------
    folder : str
        The live book's folder of the notebook (``"chapters"`` or ``"exercises"``).
    name : str
        The notebook's file name.

    Returns
    -------
    str
        The URL.

    Examples
    --------
    >>> live_link("chapters", "06_pole_placement.ipynb")
    '../lite/notebooks/index.html?path=chapters/06_pole_placement.ipynb'
    """
    return f"../lite/notebooks/index.html?path={folder}/{name}"


#: what the explorer's page runs in the live book's console to open the explorer with one click
EXPLORER_CODE = "from rgo.course import explore\nexplore.widget()   # the roots of §6.8, n_p = 6, model 1 of Table 5.3"


def live_explorer_link() -> str:
    """The link from the explorer's page to the live explorer: the live book's console (JupyterLite's REPL), which
    runs :data:`EXPLORER_CODE` as it opens, so the sliders and plots come up with no further click.

    Returns
    -------
    str
        The URL, relative to the page.

    Examples
    --------
    >>> live_explorer_link().startswith("../lite/repl/index.html?kernel=python&toolbar=1&code=from%20rgo.course")
    True
    """
    from urllib.parse import quote
    return f"../lite/repl/index.html?kernel=python&toolbar=1&code={quote(EXPLORER_CODE)}"


def _live_note(folder, name) -> str:
    what = "this chapter" if folder == "chapters" else "this notebook"
    return (f'<a class="rgo-live" href="{live_link(folder, name)}"><b>▶ Run {what} in your browser</b></a>: the '
            "live book opens it in Jupyter running in this page (Pyodide), with no install and no server; choose "
            "Run ▸ Run All Cells. Nothing leaves your browser: your edits are saved in this browser's storage for "
            "this site within seconds, and a reload or the back button brings the notebook back as you left it; "
            "File ▸ Download takes your copy home (clearing the site's data in the browser deletes it).")


def _download_note(name) -> str:
    """The line an assignment's page starts with: the students' notebook to download, and where to work on it."""
    if "explorer" in name:
        return (f'<a class="rgo-live" href="{live_explorer_link()}"><b>▶ Open the live explorer</b></a>: its sliders '
                "and plots in this browser (Pyodide), ready when the page has loaded, with no install and no server. "
                f"Or download {{download}}`the notebook <../_extra/students/{name}>` for JupyterLab, or "
                + _live_note("exercises", name))
    return (f"**The students' version** (no solutions): {{download}}`{name} <../_extra/students/{name}>`. Open it in "
            "JupyterLab beside the workbook (`make lab-student` opens every assignment so, without nbgrader's "
            "menus), fill in the answer cells and run each check under them; or run it live: " + _live_note(
                "exercises", name))


def source_tree(build) -> Path:
    """Write the book's Sphinx source into ``<build>/book/`` from the build folder; returns that folder.

    Parameters
    ----------
    build : path-like
        The build folder of ``make figures`` (with ``notebooks/``, ``figures/``, ``ledger.csv``,
        ``REPRODUCING.md``) and ``make exercises`` (``exercises/``).

    Returns
    -------
    pathlib.Path
        ``<build>/book/``.
    """
    from .. import data
    build = Path(build)
    src = build / "book"
    if src.exists():
        shutil.rmtree(src)
    for sub in ("chapters", "exercises", "figures", "_static", "_extra"):
        (src / sub).mkdir(parents=True)
    repo = data.root().parent
    chs = chapters(repo / "notebooks")
    kit = chapters(repo / "notebooks" / "exercises")
    for c in chs:
        nb = build / "notebooks" / f"{c['stem']}.ipynb"
        if not nb.is_file():
            raise FileNotFoundError(f"{nb} is missing: run make figures first")
        _page_of(nb, src / "chapters" / nb.name)
        for again in sorted((build / "notebooks").glob(f"{c['stem']}-*.ipynb")):    # the chapter on other data
            _page_of(again, src / "chapters" / again.name, second=SECOND_RUNS.get(again.stem))
    (src / "_extra" / "students").mkdir()
    for c in kit:
        nb = build / "exercises" / f"{c['stem']}.ipynb"
        if not nb.is_file():
            raise FileNotFoundError(f"{nb} is missing: run make exercises first")
        shutil.copy2(nb, src / "_extra" / "students" / nb.name)          # the download, as make exercises wrote it
        import nbformat
        page = nbformat.read(nb, as_version=4)
        page.cells.insert(1, nbformat.v4.new_markdown_cell(_download_note(nb.name)))
        nbformat.write(page, src / "exercises" / nb.name)
    figs = figures(build)
    for f in figs:
        shutil.copy2(f["png"], src / "figures" / f["png"].name)
    static = Path(__file__).with_name("_static")
    for f in ("ledger.js", "rgo.css", "favicon.png"):
        shutil.copy2(static / f, src / "_static" / f)
    pages = claim_pages(build)
    (src / "_static" / "claims.js").write_text(
        "// claim id -> the cell that records it (rgo.workbook.book)\nwindow.RGO_CLAIMS = "
        + json.dumps(pages, indent=0, sort_keys=True) + ";\n", encoding="utf-8")
    for f in ("ledger.csv", "ledger.md"):
        shutil.copy2(build / f, src / "_extra" / f)
    report = (build / "REPRODUCING.md").read_text(encoding="utf-8")
    (src / "reproducing.md").write_text(report, encoding="utf-8")
    from ..course import release as course
    (src / "teachers.md").write_text(course.guide_markdown(), encoding="utf-8")
    (src / "ledger.md").write_text(_ledger_page(build, pages), encoding="utf-8")
    (src / "gallery.md").write_text(_gallery(build, figs), encoding="utf-8")
    (src / "api.md").write_text(_api_page(), encoding="utf-8")
    for f in ("conf.py", "index.md"):                 # the configuration and the tables of contents: files
        shutil.copy2(BOOK_SRC / f, src / f)
    return src


def write(build, *, jobs: int = 1) -> Path:
    """Write the book's source (:func:`source_tree`) and build it with Sphinx into ``<build>/html/``.

    Parameters
    ----------
    build : path-like
        The build folder of ``make figures``.
    jobs : int
        Sphinx's parallel jobs.

    Returns
    -------
    pathlib.Path
        ``<build>/html/index.html``.

    Raises
    ------
    RuntimeError
        Sphinx failed.
    """
    from sphinx.cmd.build import build_main
    build = Path(build)
    src = source_tree(build)
    out = build / "html"
    if out.exists():
        shutil.rmtree(out)
    status = build_main(["-b", "html", "-q", "-W", "--keep-going", "-j", str(jobs), "-d", str(build / "book-doctrees"), str(src), str(out)])
    if status:
        raise RuntimeError(f"sphinx-build failed with status {status}")
    # the site's own icon where a browser asks for one unasked (the live book's pages do): no 404 on a live open
    shutil.copy2(Path(__file__).parent / "_static" / "favicon.png", out / "favicon.ico")
    return out / "index.html"


def main(argv=None, prog="python -m rgo book") -> int:
    """Command line: ``python -m rgo book`` (``make html``).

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
    p.add_argument("build", nargs="?", default="build")
    p.add_argument("-j", "--jobs", type=int, default=1)
    a = p.parse_args(argv)
    print(f"-> {write(a.build, jobs=a.jobs)}")
    return 0

