"""Saving figures and tables under their thesis numbers, byte-identical on re-run.

Figures go to ``<output_dir>/figures/fig_<chapter>_<n>.png`` and ``.svg``;
tables to ``<output_dir>/tables/table_<chapter>_<n>.csv``.  A number is the
thesis's (``"4.27"``, ``"4.27b"``); a figure or table the thesis does not have
takes the chapter and an ``x`` label (``"3.x1"``).
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import matplotlib

from .. import data as _data

matplotlib.rcParams["svg.hashsalt"] = "rgo-workbook"   # fixed ids in SVG output
matplotlib.rcParams["figure.dpi"] = 100
matplotlib.rcParams["savefig.dpi"] = 100
matplotlib.rcParams["figure.figsize"] = (7.0, 4.0)
matplotlib.rcParams["axes.grid"] = True

_NUMBER = re.compile(r"^(\d+)\.(x?\d+[a-z]?)$")
_UNIT_COLUMN = re.compile(r"^.+ \[[^\[\]]+\]$")
_METADATA = {"png": {"Software": None},
             "svg": {"Date": None, "Creator": None, "Format": None, "Type": None}}


#: the second title line of a figure that sets a SYNTHETIC recording against the model that generated it (or models
#: identified from it): the agreement checks the workbook's code, not the thesis's model
CONSISTENCY = "a consistency check, not a validation: SYNTHETIC data from {what}"


def consistency(title: str, what: str) -> str:
    """A figure's title with :data:`CONSISTENCY` as its second line.

    Parameters
    ----------
    title : str
        The first line ("Fig 4.24: motor + gearbox, model against recording").
    what : str
        What generated the recording ("the model drawn", "Table 5.3's model 1").

    Returns
    -------
    str
        The two-line title.

    Examples
    --------
    >>> consistency("Fig 4.24: model against recording", "the model drawn")
    'Fig 4.24: model against recording\\na consistency check, not a validation: SYNTHETIC data from the model drawn'
    """
    if not title or not what:
        raise ValueError(f"title and what must be non-empty, got {title!r} and {what!r}")
    return f"{title}\n{CONSISTENCY.format(what=what)}"


def _stem(kind: str, number: str) -> str:
    if not isinstance(number, str) or not _NUMBER.match(number):
        what = {"fig": "figure"}.get(kind, kind)
        raise ValueError(f"number must look like a thesis {what} number, e.g. '4.27', '4.27b' or '3.x1', got {number!r}")
    ch, n = _NUMBER.match(number).groups()
    return f"{kind}_{ch}_{n}"


def formats() -> tuple[str, ...]:
    """The formats :func:`save_figure` writes: PNG always, SVG too when the environment sets ``RGO_SVG=1``.

    Each format costs a full rendering (SVG about as much as PNG); the book, the notebooks and a reviewer comparing
    with the thesis need the PNG, so SVG is written only on request (``make figures SVG=1``).

    Returns
    -------
    tuple of str
        ``("png",)`` or ``("png", "svg")``.

    Examples
    --------
    >>> formats()[0]
    'png'
    """
    return ("png", "svg") if os.environ.get("RGO_SVG") == "1" else ("png",)


def save_figure(fig, number: str, output_dir) -> list[Path]:
    """Save a matplotlib figure as ``fig_<chapter>_<n>.png`` (and ``.svg`` with ``RGO_SVG=1``, see :func:`formats`).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    number : str
        Thesis figure number (``"3.7"``) or an extra one (``"3.x1"``).
    output_dir : str or path-like
        The build folder.

    Returns
    -------
    list of pathlib.Path
        The files written.

    Examples
    --------
    >>> import tempfile, matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots(); _ = ax.plot([0, 1], [0, 1])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     [p.name for p in save_figure(fig, "3.x1", d)][0]
    'fig_3_x1.png'
    >>> save_figure(fig, "Figure 3", "build")
    Traceback (most recent call last):
    ...
    ValueError: number must look like a thesis figure number, e.g. '4.27', '4.27b' or '3.x1', got 'Figure 3'
    """
    stem = _stem("fig", number)
    _stamp_variant(fig)
    out = Path(output_dir) / "figures"
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{stem}.png"]
    png = png_bytes(fig)
    paths[0].write_bytes(png)
    if "svg" in formats():
        paths.append(out / f"{stem}.svg")
        fig.savefig(paths[1], format="svg", metadata=_METADATA["svg"], bbox_inches="tight")
    info = describe_figure(fig, number)
    paths.append(out / f"{stem}.json")
    paths[-1].write_text(json.dumps(info, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    _data.wrote(*paths)
    _show(fig, png, info)
    return paths


def _stamp_variant(fig):
    """In a variant run (:func:`rgo.workbook.notebook.start` notes it in ``rgo.data.RUN``), write VARIANT and what differs
    across the top of the figure, once: a figure of the reader's numbers never passes for the thesis's."""
    note = _data.RUN.get("variant")
    if not note or getattr(fig, "_rgo_variant", False):
        return
    import textwrap
    text = "\n".join(textwrap.wrap(f"VARIANT run: {note}", 110))       # wrapped, never cut: every change shows
    fig.text(0.995, 0.998, text, ha="right", va="top", fontsize=7, color="#b22222", fontweight="bold")
    fig._rgo_variant = True


def anchor(number: str) -> str:
    """The HTML id of a figure where its notebook draws it (``"4.26"`` -> ``"fig-4-26"``).

    Parameters
    ----------
    number : str
        Thesis figure number or an extra one.

    Returns
    -------
    str
        The HTML id.

    Examples
    --------
    >>> anchor("4.27b")
    'fig-4-27b'
    """
    return _stem("fig", number).replace("_", "-")


def describe_figure(fig, number: str) -> dict:
    """What the gallery says of a figure: its number, the notebook that drew it, its title and its kind.

    The kind is ``"SYNTHETIC"`` when the figure's own text says it draws synthetic data, ``"SIMULATION"`` when it
    says it draws a simulation, and ``""`` otherwise; a figure number with an ``x`` is not in the thesis.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    number : str
        Thesis figure number (``"4.26"``) or an extra one (``"4.x3"``).

    Returns
    -------
    dict
        ``number``, ``notebook``, ``title``, ``kind``, ``in_thesis``, ``legend`` (its legends' labels) and, in a
        variant run, ``variant`` (what differs from the thesis).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots(); _ = ax.plot([0, 1], label="recording (SYNTHETIC)"); _ = ax.legend()
    >>> _ = ax.set_title("Fig 4.26: leg released")
    >>> d = describe_figure(fig, "4.26"); d["title"], d["kind"], d["in_thesis"]
    ('Fig 4.26: leg released', 'SYNTHETIC', True)
    """
    from matplotlib.text import Text
    texts = [t.get_text() for t in fig.findobj(Text) if t.get_text().strip()]
    titles = [t for t in [fig.get_suptitle()] + [ax.get_title() for ax in fig.axes] if t]
    joined = " ".join(texts)
    kind = "SYNTHETIC" if "SYNTHETIC" in joined else ("SIMULATION" if "simulat" in joined.lower() else "")
    legends = [leg for leg in [fig.legends, *[[ax.get_legend()] for ax in fig.axes]] for leg in leg if leg]
    info = {"number": number, "notebook": _data.RUN["notebook"], "title": " · ".join(titles), "kind": kind,
            "in_thesis": "x" not in number.split(".")[1],
            "legend": [t.get_text() for leg in legends for t in leg.get_texts()]}
    if getattr(fig, "_rgo_variant", False):
        info["variant"] = _data.RUN.get("variant")
    return info


def _in_kernel() -> bool:
    """Whether this runs in a notebook kernel (where a figure can be displayed)."""
    try:
        from IPython import get_ipython
    except ImportError:   # pragma: no cover - IPython comes with the kernel
        return False
    shell = get_ipython()
    return shell is not None and hasattr(shell, "kernel")


def show(fig) -> None:
    """In a notebook kernel, display a figure as PNG and close it, whatever the backend (Agg in batch runs).

    Under papermill (``MPLBACKEND=Agg``) a figure that is not saved would not appear in the executed notebook;
    the explorer shows its plots through this. Outside a kernel it does nothing.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.

    Returns
    -------
    None
        The figure is displayed (in a kernel) and closed.
    """
    if not _in_kernel():
        return
    import matplotlib.pyplot as plt
    from IPython.display import Image, display
    display(Image(data=png_bytes(fig), format="png"))
    plt.close(fig)


def _show(fig, png: bytes, info: dict) -> None:
    """In a notebook, show the figure exactly as saved, under its number, and close it (no second rendering)."""
    if not _in_kernel():
        return
    import html

    import matplotlib.pyplot as plt
    from IPython.display import HTML, Image, display
    number = info["number"]
    tag = f" · {info['kind']}" if info["kind"] else ""
    display(HTML(f'<p id="{anchor(number)}" class="rgo-figure"><b>Figure {html.escape(number)}</b>'
                 f'{"" if info["in_thesis"] else " (not in the thesis)"}{tag} · saved as {_stem("fig", number)}.png</p>'))
    display(Image(data=png, format="png"))
    plt.close(fig)


def png_bytes(fig, *, dpi=None, crop=True) -> bytes:
    """The figure as PNG, cropped to its tight bounding box: the bytes :func:`save_figure` writes.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    dpi : float, optional
        The resolution (default: matplotlib's ``savefig.dpi``, which the workbook sets to 100).
    crop : bool
        Crop to the tight bounding box. The explorer does not: the crop's extra layout pass adds a third to a redraw.

    Returns
    -------
    bytes
        Byte-identical from run to run (no date or software tag).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots(); _ = ax.plot([0, 1], [0, 1])
    >>> png_bytes(fig)[:8] == b"\\x89PNG\\r\\n\\x1a\\n"
    True
    >>> png_bytes(fig) == png_bytes(fig)
    True
    """
    import io
    buf = io.BytesIO()
    extra = {"dpi": dpi} if dpi else {}
    fig.savefig(buf, format="png", metadata=_METADATA["png"], bbox_inches="tight" if crop else None, **extra)
    return buf.getvalue()


def save_table(df, number: str, output_dir) -> Path:
    """Write a reproduced table as ``table_<chapter>_<n>.csv``, with units in the column names.

    Parameters
    ----------
    df : pandas.DataFrame
        Every column named ``"<what> [<unit>]"`` (``[-]`` for a pure number).
    number : str
        Thesis table number (``"3.2"``) or an extra one (``"3.x1"``).
    output_dir : str or path-like
        The build folder.

    Returns
    -------
    pathlib.Path
        The file written.

    Examples
    --------
    >>> import pandas as pd, tempfile
    >>> df = pd.DataFrame({"lever radius [mm]": [50.0], "hip torque [N m]": [28.7]})
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_table(df, "3.2", d).name
    'table_3_2.csv'
    >>> save_table(pd.DataFrame({"radius": [1]}), "3.2", "build")
    Traceback (most recent call last):
    ...
    ValueError: table 3.2: column 'radius' has no unit; name columns '<what> [<unit>]' ('[-]' for a pure number)
    """
    stem = _stem("table", number)
    for col in df.columns:
        if not isinstance(col, str) or not _UNIT_COLUMN.match(col):
            raise ValueError(f"table {number}: column {col!r} has no unit; name columns "
                             "'<what> [<unit>]' ('[-]' for a pure number)")
    out = Path(output_dir) / "tables"
    out.mkdir(parents=True, exist_ok=True)
    p = out / f"{stem}.csv"
    df.to_csv(p, index=False, float_format="%.10g", lineterminator="\n")
    _data.wrote(p)
    _show_table(df, number)
    return p


def _show_table(df, number: str) -> None:
    """In a notebook, show the table as saved, under its number, with its anchor (``table-6-1``)."""
    if not _in_kernel():
        return
    import html

    from IPython.display import HTML, display
    extra = "x" in number.split(".", 1)[-1]
    display(HTML(f'<p id="{anchor(number).replace("fig-", "table-", 1)}" class="rgo-figure"><b>Table '
                 f'{html.escape(number)}</b>{" (not in the thesis)" if extra else ""} · saved as '
                 f'{_stem("table", number)}.csv</p>'))
    import pandas as pd
    with pd.option_context("display.max_colwidth", None):      # polynomials in full, no index column
        display({"text/html": df.to_html(index=False, classes="dataframe", border=0, na_rep=""),
                 "text/plain": df.to_string(index=False, na_rep="")}, raw=True)


def input_figure(t, u, title: str, xlim):
    """An identification experiment's input as a staircase (Figs 5.1, 5.4, 5.17...).

    Parameters
    ----------
    t, u : array_like
        Sample times (s) and the input (V).
    title : str
        The figure's title.
    xlim : tuple of float
        The time window shown (s).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, for :func:`save_figure`.
    """
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.step(t, u, where="post")
    ax.set(xlim=xlim, xlabel="t [s]", ylabel="u [V]", title=title)
    return fig


def compare_figure(t, y, models: dict, title: str, xlim, *, legend_fontsize=None):
    """A recording against the outputs of models simulated on its input (Figs 5.2, 5.18...).

    Parameters
    ----------
    t, y : array_like
        Sample times (s) and the recorded output (V), drawn as "data (SYNTHETIC)".
    models : dict
        ``{label: simulated output}``, drawn in order.
    title : str
        The figure's title.
    xlim : tuple of float
        The time window shown (s).
    legend_fontsize : float, optional
        The legend's font size (default: matplotlib's).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, for :func:`save_figure`.
    """
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.plot(t, y, lw=0.8, label="data (SYNTHETIC)")
    for label, series in models.items():
        ax.plot(t, series, lw=0.8, label=label)
    ax.set(xlim=xlim, xlabel="t [s]", ylabel="y [V]", title=title)
    if legend_fontsize is None:
        ax.legend()
    else:
        ax.legend(fontsize=legend_fontsize)
    return fig


def replay_figure(ref, runs: dict, title: str):
    """Replays of the real-time loop: the reference and each run's output above, each run's control effort below.

    Parameters
    ----------
    ref : array_like
        The reference (V), drawn in black.
    runs : dict
        ``{label: rgo.sim.Replay}``, drawn in order; the first gives the time axis.
    title : str
        The upper panel's title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, for :func:`save_figure`.
    """
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    first = next(iter(runs.values()))
    a.plot(first.t, ref, "k", lw=0.8, label="reference")
    for label, run in runs.items():
        a.plot(run.t, run.y, lw=0.9, label=label)
    for run in runs.values():
        b.plot(run.t, run.u, lw=0.8)
    a.set(ylabel="pot [V]", title=title)
    a.legend(fontsize=7)
    b.set(xlabel="t [s]", ylabel="control effort [V]")
    return fig


def trace_figure(t, series, label: str, ylabel: str, title: str, *, ref=None):
    """One signal of a replay against time, with the reference behind it when given.

    Parameters
    ----------
    t, series : array_like
        Sample times (s) and the signal.
    label, ylabel, title : str
        The signal's legend entry, the axis label and the title.
    ref : array_like, optional
        The reference, drawn in black first.

    Returns
    -------
    matplotlib.figure.Figure
        The figure, for :func:`save_figure`.
    """
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    if ref is not None:
        ax.plot(t, ref, "k", lw=0.8, label="reference")
    ax.plot(t, series, lw=0.9, label=label)
    ax.set(xlabel="t [s]", ylabel=ylabel, title=title)
    ax.legend(fontsize=7)
    return fig


def experiment_figure(kind: str, number: str, exp: int, recording, models: dict, level: float):
    """One of an identification experiment's figures (Figs 5.17-5.32), by kind, titled with its number.

    Parameters
    ----------
    kind : {"input", "both", "alone", "own", "model 1"}
        The PRBS input; the data against the experiment's own model and model 1 ("both"; the own model only for
        experiment 1) or against its own model alone; the residual tests of its own model or of model 1.
    number : str
        The thesis's figure number (``"5.27"``).
    exp : int
        The experiment.
    recording : pandas.DataFrame
        Its SYNTHETIC recording (``t_s``, ``u_V``, ``y_V``).
    models : dict
        ``{"own": ..., "model 1": ...}``, each an :class:`rgo.ident.ARXModel`.
    level : float
        The residual tests' confidence level.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    from .. import ident
    t, u, y = recording.t_s, recording.u_V, recording.y_V
    if kind == "input":
        return input_figure(t, u, f"Fig {number}: PRBS input, experiment {exp} (SYNTHETIC)", (0, 10))
    if kind in ("both", "alone"):
        sims = {f"model {exp}": models["own"].simulate(u)}
        if kind == "both" and exp > 1:
            sims["model 1"] = models["model 1"].simulate(u)
        labelled = {f"{k}, fit {ident.fit_percent(y, v):.1f} %": v for k, v in sims.items()}
        loaded = " (loaded)" if kind == "alone" else ""
        title = f"Fig {number}: experiment {exp}{loaded}, data against model {exp}, identified from it" + (
            ", and model 1" if len(sims) > 1 else "")
        return compare_figure(t, y, labelled, consistency(title, f"Table 5.3's model {exp}"), (0, 30),
                              legend_fontsize=8)
    if kind in ("own", "model 1"):
        which = f"model {exp}" if kind == "own" else "model 1"
        return residual_plot(ident.residual_test(models[kind], u, y, level=level),
                             consistency(f"Fig {number}: residual tests of {which}, experiment {exp} ({level:.0%} "
                                         "band)", f"Table 5.3's model {exp}"))
    raise ValueError(f"kind must be one of 'input', 'both', 'alone', 'own', 'model 1', got {kind!r}")


def residual_plot(test, title: str):
    """The two panels of MATLAB's ``resid``: residual autocorrelation and input cross-correlation with the band.

    Parameters
    ----------
    test : rgo.ident.ResidualTest
        The residual test to draw.
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        The two-panel figure.
    """
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7.0, 5.0))
    a1.stem(test.lags, test.autocorr, basefmt=" ")
    a2.stem(test.cross_lags, test.crosscorr, basefmt=" ")
    for ax, what in ((a1, "autocorrelation of residuals"), (a2, "cross-correlation of input and residuals")):
        ax.axhspan(-test.band, test.band, color="C1", alpha=0.2, label=f"{test.level:.0%} band")
        ax.set(ylabel="[-]", title=what)
    a2.set(xlabel="lag [samples]")
    a1.legend(loc="upper right", fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    return fig
