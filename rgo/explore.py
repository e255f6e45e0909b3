"""The interactive pole-placement explorer of the course kit.

:func:`draw` designs a controller for one choice of closed-loop roots, Youla
order and plant model (Table 5.3, 1-5; model 5 with its corrected a2) and draws
the step response, the control effort, the loop's Bode magnitude and Nyquist
plot, with ||G||_2 and the margins.  :class:`Explorer` (also called
``widget``) puts ipywidgets controls in front of it; under papermill only
:func:`draw` needs to run.

The controls redraw one at a time and always end on the design the sliders
show.  In JupyterLab 4.6 with ipykernel 7 a slider's messages can be handled
in another kernel thread (a comm subshell) than the previous slider's, so two
redraws can run at once; the explorer therefore draws on a figure of its own
(never pyplot's shared registry, whose ``show()`` displays and closes every
open figure, another thread's included), holds a lock while it draws, and puts
the plot and the margins line into widgets' values instead of capturing
outputs (an Output widget captures one message at a time).
"""

from __future__ import annotations

import html
import threading
import warnings

import ipywidgets as W
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, NullFormatter

from . import data, design, figures, robust


def design_for(roots, n_p, model):
    """(Ai, B, T, F, G) for closed-loop ``roots``, Youla order ``n_p`` (-1: minimal) and Table 5.3 ``model``.

    Parameters
    ----------
    roots : array_like
        Closed-loop roots in z.
    n_p : int
        Youla order (-1: minimal).
    model : int
        Table 5.3 model (1-5).

    Returns
    -------
    tuple of numpy.ndarray
        (Ai, B, T, F, G).
    """
    if model not in (1, 2, 3, 4, 5):
        raise ValueError(f"model must be one of 1-5 (Table 5.3), got {model!r}")
    if not isinstance(n_p, (int, np.integer)) or n_p < -1:
        raise ValueError(f"n_p must be -1 (minimal order) or a non-negative integer, got {n_p!r}")
    roots = np.asarray([complex(r) for r in roots])
    if np.any(np.abs(roots) >= 1):
        raise ValueError("every closed-loop root must lie inside the unit circle")
    A, B = data.orthosis_model(model)
    Ai = design.with_integrator(A)
    T = design.poly_from_roots(roots)
    F, G = design.diophantine(Ai, B, T)
    if n_p >= 0:
        F, G, _ = design.youla(Ai, B, F, G, n_p)
    return Ai, B, T, F, G


def margins_line(metrics, n_p, model) -> str:
    """The one line the explorer prints under its plots: the design, ||G||_2 and the margins.

    Parameters
    ----------
    metrics : dict
        As returned by :func:`draw`.
    n_p : int
        The Youla order (-1: minimal).
    model : int
        The model of Table 5.3.

    Returns
    -------
    str
        The line.

    Examples
    --------
    >>> margins_line({"||G||_2": 4.5171, "gain margin [dB]": 11.7}, -1, 1)
    'model 1, n_p = minimal: ||G||_2 4.52, gain margin [dB] 11.7'
    """
    return f"model {model}, n_p = {'minimal' if n_p < 0 else n_p}: " + ", ".join(f"{k} {v:.3g}" for k, v in metrics.items())


def roots_text(roots) -> str:
    """Closed-loop roots as the explorer's line names them: real ones, then each complex pair once as re ± im j.

    Parameters
    ----------
    roots : sequence of complex
        The roots.

    Returns
    -------
    str
        The text.

    Examples
    --------
    >>> roots_text([0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j])
    '0.86, 0.77, -0.5, 0.6 ± 0.5j'
    """
    roots = [complex(r) for r in roots]
    real = [f"{r.real:.3g}" for r in roots if abs(r.imag) < 1e-12]
    pairs = [f"{r.real:.3g} ± {r.imag:.3g}j" for r in roots if r.imag > 1e-12]
    return ", ".join(real + pairs)


def draw(roots, n_p=6, model=1, seconds=4.0):
    """Draw the four plots for one design; returns (figure, metrics).

    Parameters
    ----------
    roots : array_like
        Closed-loop roots in z.
    n_p : int
        Youla order (-1: minimal).
    model : int
        Table 5.3 model (1-5).
    seconds : float
        Length of the step response (s).

    Returns
    -------
    tuple
        (matplotlib.figure.Figure, dict of metrics).
    """
    Ai, B, T, F, G = design_for(roots, n_p, model)
    H = design.integrator_precompensator(G)
    cl = design.closed_loop(Ai, B, F, G, H, robust.TS)
    import control
    t = np.arange(0, seconds, robust.TS)
    y = np.asarray(control.step_response(cl["r->y"], T=t).outputs).ravel()
    u = np.asarray(control.step_response(cl["r->u"], T=t).outputs).ravel()
    L = robust.loop(Ai, B, F, G)
    f = np.logspace(-2, np.log10(12.49), 800)
    resp = robust.frequency_response(L, f)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = robust.margin_summary(Ai, B, {"design": (F, G)}).iloc[0]
    none = float("nan") if m["note [-]"] else float("inf")     # nan: not meaningful (unstable F); inf: no crossing
    metrics = {"||G||_2": design.l2_norm(G),
               "gain margin [dB]": none if np.isnan(m["gain margin [dB]"]) else float(m["gain margin [dB]"]),
               "phase margin [deg]": none if np.isnan(m["phase margin [deg]"]) else float(m["phase margin [deg]"]),
               "modulus margin": float(m["modulus margin [-]"]), "delay margin [samples]": float(m["delay margin [samples]"])}
    fig = Figure(figsize=(9, 6))            # not pyplot's: see the module's docstring
    ax = fig.subplots(2, 2)
    ax[0, 0].step(t, y, where="post"); ax[0, 0].set(title="step response r -> y", xlabel="t [s]")
    ax[0, 1].step(t, u, where="post"); ax[0, 1].set(title="control effort r -> u", xlabel="t [s]")
    ax[1, 0].semilogx(f, 20 * np.log10(np.abs(resp))); ax[1, 0].axhline(0, color="0.6", lw=0.8)
    ax[1, 0].set(title="loop gain B G / (Â F)", xlabel="frequency [Hz]", ylabel="[dB]")
    # plain tick labels: the log axis's default ones are mathtext, whose parser (pyparsing) once failed with
    # "exception raised in parse action" in a long-lived kernel; it is not thread-safe, and redraws then could overlap
    ax[1, 0].xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax[1, 0].xaxis.set_minor_formatter(NullFormatter())
    ax[1, 1].plot(resp.real, resp.imag); ax[1, 1].plot(resp.real, -resp.imag, ":", color="C0"); ax[1, 1].plot(-1, 0, "r+")
    ax[1, 1].set(xlim=(-3, 1.5), ylim=(-2.5, 2.5), aspect="equal", title="Nyquist")
    fig.suptitle(margins_line(metrics, n_p, model), fontsize=9)
    fig.tight_layout()
    return fig, metrics


class Explorer(W.VBox):
    """The explorer's controls in front of :func:`draw`: a slider per real root, magnitude and angle per complex
    pair, n_p and the model; its plot (an ``ipywidgets.Image``) and its margins line (an ``ipywidgets.HTML``).

    Every slider move calls :meth:`redraw`, which draws the design the sliders show when it runs: redraws are
    serialised by a lock, and one that finds the sliders at the design already drawn does nothing, so however the
    kernel schedules the moves the plot and the line end on the sliders' last values, together.

    Parameters
    ----------
    roots : sequence of complex
        The starting closed-loop roots (complex ones in conjugate pairs).
    n_p : int
        The starting Youla order (-1: minimal).
    model : int
        The starting model of Table 5.3 (1-5).

    Attributes
    ----------
    sliders : dict
        Name -> control (``r1``..., ``mag1``/``ang1``..., ``n_p``, ``model``).
    plot : ipywidgets.Image
        The four plots, as PNG.
    line : ipywidgets.HTML
        The margins line (``margins: ...``) or why the design failed.
    drawn : tuple or None
        The design (roots, n_p, model) the plot and the line show.
    """

    def __init__(self, roots, n_p=6, model=1):
        roots = [complex(r) for r in roots]
        real = [r.real for r in roots if abs(r.imag) < 1e-12]
        pairs = [r for r in roots if r.imag > 1e-12]
        sliders = {f"r{i + 1}": W.FloatSlider(value=v, min=-0.95, max=0.95, step=0.01, description=f"real root {i + 1}")
                   for i, v in enumerate(real)}
        for k, z in enumerate(pairs, start=1):
            sliders[f"mag{k}"] = W.FloatSlider(value=abs(z), min=0.0, max=0.95, step=0.001, readout_format=".3f",
                                               description=f"pair {k} |z|")
            sliders[f"ang{k}"] = W.FloatSlider(value=float(np.degrees(np.angle(z))), min=0, max=180, step=0.1,
                                               readout_format=".1f", description=f"pair {k} angle")
        sliders["n_p"] = W.IntSlider(value=n_p, min=-1, max=max(7, n_p), description="n_p")
        sliders["model"] = W.Dropdown(options=[1, 2, 3, 4, 5], value=model, description="model")
        self.sliders, self._pairs = sliders, len(pairs)
        self.plot = W.Image(format="png")
        self.line = W.HTML()
        self.drawn = None
        self._lock = threading.Lock()
        super().__init__([*sliders.values(), self.plot, self.line])
        self.add_class("rgo-explorer")
        for s in sliders.values():
            s.observe(self.redraw, names="value")
        self.redraw()

    def design(self) -> tuple:
        """The design the sliders show now.

        Returns
        -------
        tuple
            (roots as a tuple of complex, n_p, model).
        """
        v = {k: s.value for k, s in self.sliders.items()}
        roots = [complex(v[k]) for k in v if k.startswith("r")]
        for k in range(1, self._pairs + 1):
            z = v[f"mag{k}"] * np.exp(1j * np.radians(v[f"ang{k}"]))
            roots += [complex(z), complex(np.conj(z))]
        return tuple(roots), int(v["n_p"]), int(v["model"])

    def redraw(self, change=None) -> None:
        """Draw the design the sliders show, unless it is already drawn (a slider's observer).

        Parameters
        ----------
        change : dict, optional
            The traitlets change that called it (unused: the sliders are read when the lock is held).

        Returns
        -------
        None
            ``plot`` and ``line`` hold the design's plots and margins line.
        """
        with self._lock:
            now = self.design()
            if now == self.drawn:
                return
            roots, n_p, model = now
            try:
                fig, metrics = draw(roots, n_p, model)
            except ValueError as exc:      # a design the toolkit refuses (a common root, say): said, not raised
                self.line.value = f"<pre>no design for these roots: {html.escape(str(exc))}</pre>"
            else:
                self.plot.value = figures.png_bytes(fig)
                self.line.value = (f"<pre>margins: {html.escape(margins_line(metrics, n_p, model))} "
                                   f"(roots {roots_text(roots)})</pre>")
            self.drawn = now


#: The explorer's controls, by the name the notebook calls (``explore.widget(roots, n_p, model)``).
widget = Explorer
