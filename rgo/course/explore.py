"""The interactive pole-placement explorer of the course kit.

:func:`draw` designs a controller for one choice of closed-loop roots, Youla
order and plant (a model of Table 5.3, 1-5, model 5 with its corrected a2, or a
:class:`Plant` of one's own) and draws six plots: the step response, the
control effort, the pole-zero map with the unit circle, the loop's Bode
magnitude and phase with its crossings marked, and its Nyquist plot, fitted to
the curve around -1, with the modulus-margin circle.  :func:`margins_line` says
the margins in plain words and :func:`coefficients_text` gives the controller.
:class:`Explorer` (also called ``widget``) puts ipywidgets controls in front
of it, and shows the figure cut into its seven panels (:data:`PANELS`, with the
sensitivity functions under the six), an image each, so that a narrow screen
stacks them; under papermill only :func:`draw` needs to run.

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
import math
import threading
from dataclasses import dataclass

import control
import ipywidgets as W
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from matplotlib.ticker import FuncFormatter, NullFormatter

from .. import data, design, poly, robust, rst
from ..workbook import figures


@dataclass(frozen=True)
class Plant:
    """A plant of one's own for the explorer: B(z^-1) / A(z^-1) sampled at Ts (the explorer adds the integrator).

    Parameters
    ----------
    A : sequence of float
        A(z^-1), monic, ascending powers of z^-1.
    B : sequence of float
        B(z^-1), its delay as leading zeros (B[0] == 0).
    Ts : float
        The sampling time (s).
    name : str
        How the explorer names it.

    Examples
    --------
    >>> Plant([1, -1.5, 0.7], [0, 1, 0.5], Ts=0.1).Ts
    0.1
    >>> Plant([1, -1.5, 0.7], [1, 0.5], Ts=0.1)
    Traceback (most recent call last):
    ...
    ValueError: B must be strictly proper (B[0] == 0: at least one sample of delay)
    """

    A: tuple
    B: tuple
    Ts: float
    name: str = "your plant"

    def __post_init__(self):
        A = poly.check("A", self.A, monic=True)
        B = poly.check("B", self.B, strictly_proper=True)
        if not np.any(B):
            raise ValueError("B must have a non-zero coefficient")
        if isinstance(self.Ts, bool) or not isinstance(self.Ts, (int, float)) or not math.isfinite(self.Ts) or self.Ts <= 0:
            raise ValueError(f"Ts must be a positive number of seconds, got {self.Ts!r}")
        object.__setattr__(self, "A", tuple(float(a) for a in A))
        object.__setattr__(self, "B", tuple(float(b) for b in B))
        object.__setattr__(self, "Ts", float(self.Ts))

    def __str__(self):
        return self.name


def plant_of(model):
    """(A, B, Ts, name) of a Table 5.3 model (1-5) or of a :class:`Plant`.

    Parameters
    ----------
    model : int or Plant or dict
        The model of Table 5.3 (1-5), or a plant of one's own: a :class:`Plant` or the dict of its fields
        (``{"A": [...], "B": [...], "Ts": 0.1}``, as an assignment's variant names one).

    Returns
    -------
    tuple
        (A, B, Ts, name).

    Examples
    --------
    >>> A, B, Ts, name = plant_of(1)
    >>> len(A), len(B), Ts, name
    (5, 6, 0.04, 'model 1')
    >>> plant_of({"A": [1, -1.5, 0.7], "B": [0, 1, 0.5], "Ts": 0.1})[2:]
    (0.1, 'your plant')
    """
    if isinstance(model, dict):
        fields = {"A", "B", "Ts", "name"}
        if not {"A", "B", "Ts"} <= set(model) or set(model) - fields:
            raise ValueError(f"model: a plant of your own is a dict with keys 'A', 'B' and 'Ts' (and 'name'), "
                             f"got keys {sorted(model)}")
        model = Plant(**model)
    if isinstance(model, Plant):
        return np.array(model.A), np.array(model.B), model.Ts, model.name
    if isinstance(model, bool) or model not in (1, 2, 3, 4, 5):
        raise ValueError(f"model must be one of 1-5 (Table 5.3) or an explore.Plant of your own, got {model!r}")
    A, B = data.orthosis_model(model)
    return A, B, robust.TS, f"model {model}"


#: the sensitivity functions the explorer draws (:data:`rgo.rst.SENSITIVITIES`)
_SENS = ("d->y", "n->y", "d->u")

#: the roots a plant can take (the dominant ones): :func:`rgo.rst.fit_roots`
fit_roots = rst.fit_roots


def design_for(roots, n_p, model):
    """(Ai, B, T, F, G) for closed-loop ``roots``, Youla order ``n_p`` (-1: minimal) and plant ``model``.

    Parameters
    ----------
    roots : array_like
        Closed-loop roots in z, at most :func:`rgo.rst.most_roots` of them (:func:`fit_roots` chooses those that fit).
    n_p : int
        Youla order (-1: minimal).
    model : int or Plant
        Table 5.3 model (1-5), or a plant of one's own.

    Returns
    -------
    tuple of numpy.ndarray
        (Ai, B, T, F, G), Ai = A (1 - z^-1): the controller has an integrator.
    """
    K = controller_for(roots, n_p, model)
    return design.with_integrator(K.A), K.B, design.poly_from_roots(roots), K.F, K.G


def controller_for(roots, n_p, model) -> rst.Controller:
    """The explorer's design as an RST controller (:func:`rgo.rst.rst_design`, with an integrator).

    Parameters
    ----------
    roots : array_like
        Closed-loop roots in z (at most :func:`rgo.rst.most_roots`).
    n_p : int
        Youla order (-1: minimal).
    model : int or Plant
        Table 5.3 model (1-5), or a plant of one's own.

    Returns
    -------
    rgo.rst.Controller
        The design.
    """
    A, B, Ts, _ = plant_of(model)
    return _controller(A, B, Ts, roots, n_p)


def youla_order(n_p, model) -> int:
    """The Youla order the explorer designs at: ``n_p`` as given, or when it is None the thesis's 6 for a model of
    Table 5.3 and the minimal order (-1) for a plant of one's own.

    Parameters
    ----------
    n_p : int or None
        Youla order (-1: minimal), or None.
    model : int or Plant
        The plant.

    Returns
    -------
    int
        The order.

    Examples
    --------
    >>> youla_order(None, 1), youla_order(None, Plant([1, -0.5], [0, 0.5], Ts=0.1)), youla_order(0, 1)
    (6, -1, 0)
    """
    if n_p is not None:
        return n_p
    return -1 if isinstance(model, (Plant, dict)) else THESIS_NP


#: the thesis's selected Youla order (§6.8, Tables 6.1-6.3), the explorer's for a model of Table 5.3
THESIS_NP = 6


def _controller(A, B, Ts, roots, n_p) -> rst.Controller:
    if isinstance(n_p, bool) or not isinstance(n_p, (int, np.integer)) or n_p < -1:
        raise ValueError(f"n_p must be -1 (minimal order) or a non-negative integer, got {n_p!r}")
    roots = np.asarray([complex(r) for r in roots])
    if np.any(np.abs(roots) >= 1):
        raise ValueError("every closed-loop root must lie inside the unit circle")
    return rst.rst_design((A, B), roots, Ts=Ts, integral=True, n_p=None if n_p < 0 else int(n_p))


def _order(n_p):
    return "minimal order" if n_p < 0 else f"n_p = {n_p}"


def margins_line(metrics, n_p, model) -> str:
    """The one line the explorer prints under its plots: the design and its margins, in plain words.

    Parameters
    ----------
    metrics : dict
        As returned by :func:`draw` (a ``margins`` dict of :func:`rgo.robust.margins` and ``||G||_2``); any other
        mapping of names to numbers is listed as it is.
    n_p : int
        The Youla order (-1: minimal).
    model : int or Plant
        The plant.

    Returns
    -------
    str
        The line.

    Examples
    --------
    >>> margins_line({"||G||_2": 4.5171}, -1, 1)
    'model 1, minimal order: ||G||_2 4.52'
    """
    where = f"{plant_of(model)[3]}, {_order(n_p)}: "
    m = metrics.get("margins")
    if m is None:
        return where + ", ".join(f"{k} {v:.3g}" for k, v in metrics.items())
    at = lambda f: f" at {f:.3g} Hz" if np.isfinite(f) else ""
    if not m["closed_loop_stable"]:
        return where + f"||G||_2 {metrics['||G||_2']:.3g}; {m['note']}"
    gm = ("no phase crossing: the gain margin is infinite" if not np.isfinite(m["gain_margin_dB"]) else
          f"gain margin {m['gain_margin_dB']:.3g} dB{at(m['gain_margin_f_Hz'])}")
    if np.isfinite(m["gain_increase_dB"]) and np.isfinite(m["gain_reduction_dB"]):
        gm = (f"gain margins +{m['gain_increase_dB']:.3g} dB (an increase) and {m['gain_reduction_dB']:.3g} dB "
              f"(a reduction) destabilise")
    pm = ("no gain crossing: the phase margin is infinite" if not np.isfinite(m["phase_margin_deg"]) else
          f"phase margin {m['phase_margin_deg']:.3g} deg{at(m['phase_margin_f_Hz'])}")
    nyquist = " (set at the Nyquist frequency, |L(-1)| > 1)" if "Nyquist frequency" in m["note"] else ""
    text = (f"{gm}, {pm}, modulus margin {m['modulus_margin']:.3g}, delay margin {m['delay_margin_samples']:.3g} "
            f"samples{nyquist}; ||G||_2 {metrics['||G||_2']:.3g}; closed loop stable")
    P = m["open_loop_unstable_poles"]
    if P:
        text += (f" although the loop is open-loop unstable ({P} pole{'s' * (P != 1)} outside the unit circle, "
                 f"encircled {m['encirclements']} time{'s' * (m['encirclements'] != 1)} counter-clockwise)")
    return where + text + _dropped_text(metrics)


def _dropped_text(metrics) -> str:
    dropped = metrics.get("dropped") or []
    if not dropped:
        return ""
    n = len(metrics.get("roots", []))
    return (f"; this plant places at most {n} root{'s' * (n != 1)} (na + nb - 1 with the integrator): "
            f"{design.roots_text(dropped)} left at the origin")


def coefficients_text(F, G, H) -> str:
    """The controller F (1 - z^-1) u = H r - G y as the explorer shows it, coefficients in ascending powers of z^-1.

    Parameters
    ----------
    F, G : array_like
        The controller's polynomials (F monic; the integrator is separate).
    H : float
        The precompensator, G(1).

    Returns
    -------
    str
        Three lines.

    Examples
    --------
    >>> print(coefficients_text([1, 0.5], [2, -1], 1.0))
    F = [1, 0.5]
    G = [2, -1]
    H = 1   (controller: F (1 - z^-1) u = H r - G y)
    """
    fmt = lambda p: "[" + ", ".join(f"{c:.4g}" for c in np.asarray(p, dtype=float)) + "]"
    return f"F = {fmt(F)}\nG = {fmt(G)}\nH = {H:.4g}   (controller: F (1 - z^-1) u = H r - G y)"


# The drawing and the widgets, from here to parse_plant, are left out of make mutation (rgo.workbook.mutation
# mutates the explorer's design path: the plant, the design, the line and the coefficients; the browser and widget
# tests judge what is drawn).
# pragma: no mutate start
def _nice(seconds) -> float:
    """The next of 1, 2, 5, 10, 20 ... s at or above ``seconds``: a step plot's horizon that a slider's small steps
    leave as it is."""
    k = math.floor(math.log10(seconds))
    return float(next(m * 10.0 ** k for m in (1, 2, 5, 10) if m * 10.0 ** k >= seconds * (1 - 1e-12)))


def _plain_log_ticks(ax):
    # plain tick labels: the log axis's default ones are mathtext, whose parser (pyparsing) once failed with
    # "exception raised in parse action" in a long-lived kernel; it is not thread-safe, and redraws then could overlap
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.xaxis.set_minor_formatter(NullFormatter())


def _nyquist_limits(f, resp, m):
    """Axes that fit the part of the Nyquist curve that matters: above a quarter of the first gain crossing's
    frequency (below it an integrator's curve runs off to infinity), with -1, the origin and the modulus circle."""
    low = min(m["pm_f_Hz"]) / 4 if m["pm_f_Hz"] else f[0]
    keep = (f >= low) & (np.abs(resp) <= 100)
    r = m["modulus_margin"]
    pts = np.r_[resp[keep], -1 - r, -1 + r, 0j, -1 + 1j * r, -1 - 1j * r]
    pts = np.r_[pts, np.conj(pts)]
    x0, x1, y0, y1 = pts.real.min(), pts.real.max(), pts.imag.min(), pts.imag.max()
    pad = 0.08 * max(x1 - x0, y1 - y0, 1.0)
    return (x0 - pad, x1 + pad), (y0 - pad, y1 + pad)


def _span(*values, pad=0.05):
    """(low, high) of the finite values, widened by ``pad`` of the range on each side (as matplotlib's margins)."""
    v = np.concatenate([np.ravel(np.asarray(x, dtype=float)) for x in values])
    v = v[np.isfinite(v)]
    lo, hi = (v.min(), v.max()) if v.size else (-1.0, 1.0)
    d = hi - lo if hi > lo else max(abs(hi), 1.0)
    return lo - pad * d, hi + pad * d


def _keeps(old, new):
    """Whether axes limits ``old`` still serve data wanting ``new``: they hold it, and it fills over a third of
    them (so a slider's small steps keep the axes, and the picture's frame, still)."""
    return (old is not None and old[0] <= new[0] and new[1] <= old[1]
            and (new[1] - new[0]) > (old[1] - old[0]) / 3)


def _segments(values, other=(0.0, 1.0)):
    """One line through ``values`` as separate segments (NaN between them): x or y of vertical or horizontal lines
    drawn in axes coordinates across the plot (``other``)."""
    a = np.repeat(np.asarray(values, dtype=float), 3)
    b = np.tile([other[0], other[1], np.nan], len(values))
    a[2::3] = np.nan
    return a, b


class Picture:
    """The explorer's six plots as one figure whose lines are updated in place, design after design.

    A design's plots: the step response and the control effort, the pole-zero map with the unit circle, the loop's
    Bode magnitude and phase with its crossings marked, its Nyquist plot, fitted to the curve around -1, with
    the modulus-margin circle, and the output, complementary and input sensitivities (``|d->y|``, ``|n->y|``, ``|d->u|``) with the modulus-margin (0.5) and
    delay-margin (one sample) templates (:mod:`rgo.rst`). The figure, its axes and their text are made once. With ``sticky`` (the explorer's
    sliders) an axis keeps its limits while the new design fits them well enough; then only the curves are drawn
    again over the frame already drawn (matplotlib's blitting), which is most of a slider's moves: drawing the
    frame's text is what makes a picture slow.

    Parameters
    ----------
    dpi : float
        The picture's resolution (its size is 11 x 8.6 in).
    sticky : bool
        Keep axis limits that still fit, and redraw only the curves (the explorer); otherwise every design gets
        the limits that fit it (:func:`draw`).

    Examples
    --------
    >>> pic = Picture(sticky=True)
    >>> metrics = pic.show([0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j], 6, 1)
    >>> pic.png()[:4] == b"\\x89PNG", pic.redrawn
    (True, True)
    >>> metrics = pic.show([0.85, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j], 6, 1)
    >>> _ = pic.png(); pic.redrawn          # a small step: the frame stays, only the curves are drawn
    False
    """

    def __init__(self, dpi=80, sticky=False):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        self.sticky, self.redrawn, self._frame, self._stale, self._tiles = bool(sticky), True, None, True, None
        self.fig = fig = Figure(figsize=(11, 8.6), dpi=dpi)       # not pyplot's: see the module's docstring
        FigureCanvasAgg(fig)
        grid = fig.add_gridspec(3, 3)
        ax = np.array([[fig.add_subplot(grid[i, j]) for j in range(3)] for i in range(2)])
        self.axes = {"y": ax[0, 0], "u": ax[0, 1], "pz": ax[0, 2], "mag": ax[1, 0], "ph": ax[1, 1], "ny": ax[1, 2],
                     "sens": fig.add_subplot(grid[2, :])}
        a = self.axes
        line = lambda key, *args, **kw: a[key].plot([], [], *args, **kw)[0]
        self.lines = {"y": line("y", drawstyle="steps-post"), "u": line("u", drawstyle="steps-post")}
        a["y"].set(title="step response r -> y", xlabel="t [s]")
        a["u"].set(title="control effort u (r -> u)", xlabel="t [s]")
        a["pz"].add_patch(Circle((0, 0), 1, fill=False, color="0.5", lw=0.8))
        for key, style, label in (("poles", dict(marker="x", color="C0"), "plant poles"),
                                  ("zeros", dict(marker="o", mfc="none", color="C0"), "plant zeros"),
                                  ("controller", dict(marker="x", color="C1"), "controller poles"),
                                  ("roots", dict(marker="*", color="C3", ms=9), "closed-loop roots")):
            self.lines[key] = line("pz", ls="none", label=label, **style)
        a["pz"].set(title="pole-zero map (unit circle)", aspect="equal", xlabel="Re z", ylabel="Im z")
        a["pz"].legend(fontsize=6, loc="lower left")
        a["mag"].set_xscale("log")
        a["ph"].set_xscale("log")
        self.lines["mag"] = line("mag")
        a["mag"].axhline(0, color="0.6", lw=0.8)
        self.lines["ph"] = line("ph")
        self.lines["turns"] = a["ph"].plot([], [], color="0.6", lw=0.8, transform=a["ph"].get_yaxis_transform())[0]
        for key in ("mag", "ph"):                       # gain crossings (o, |L| = 1), phase crossings (s, -180 deg)
            self.lines[key + "_gc"] = line(key, "o", color="C2", ms=5)
            self.lines[key + "_pc"] = line(key, "s", color="C3", ms=4)
        self.lines["ph_gc_at"] = a["ph"].plot([], [], color="C2", lw=0.6, ls=":",
                                              transform=a["ph"].get_xaxis_transform())[0]
        self.lines["mag_pc_at"] = a["mag"].plot([], [], color="C3", lw=0.6, ls=":",
                                                transform=a["mag"].get_xaxis_transform())[0]
        a["mag"].set(title="loop gain |B G / (Â F)|", xlabel="frequency [Hz]", ylabel="[dB]")
        a["ph"].set(title="phase of the loop gain\n(o: |L| = 1, s: -180°)", xlabel="frequency [Hz]", ylabel="[deg]")
        for key in ("mag", "ph"):
            _plain_log_ticks(a[key])
        self.lines["ny"] = line("ny", color="C0")
        self.lines["ny_mirror"] = line("ny", ":", color="C0")
        a["ny"].plot(-1, 0, "r+", ms=10)
        self.circle = Circle((-1, 0), 0.5, fill=False, ls="--", color="C3", lw=0.8)
        a["ny"].add_patch(self.circle)
        a["ny"].set(aspect="equal", xlabel="Re L", ylabel="Im L")
        a["sens"].set_xscale("log")
        for key in _SENS:
            self.lines["sens_" + key] = line("sens", label=f"{rst.WORDS[key]} |{key}|")
        self.lines["sens_mm"] = line("sens", "k--", lw=0.8, label="output sensitivity's template: modulus margin 0.5")
        self.lines["sens_dm"] = line("sens", "k:", lw=0.8, label="complementary's template: delay margin 1 sample")
        a["sens"].set(title="sensitivity functions (d: at the output, n: on the measurement)", xlabel="frequency [Hz]",
                      ylabel="[dB]")
        a["sens"].legend(fontsize=6, loc="lower right", ncol=2)
        _plain_log_ticks(a["sens"])
        # a fixed layout: tight_layout's measuring of every label took longer than designing and drawing together
        fig.subplots_adjust(left=0.06, right=0.985, bottom=0.06, top=0.965, wspace=0.32, hspace=0.45)
        self._moving = [*self.lines.values(), self.circle, a["ny"].title]
        for artist in self._moving:
            artist.set_animated(self.sticky)

    def _limit(self, key, x, y):
        """Set the limits of axes ``key`` to those that fit (x, y); with ``sticky``, keep the ones that still do, or
        else give the data room to move in (15 % of its range each side; not the time and frequency axes, whose
        range is fixed)."""
        ax = self.axes[key]
        for axis, lim in (("x", x), ("y", y)):
            if self.sticky and self._frame is not None and _keeps(getattr(ax, f"get_{axis}lim")(), lim):
                continue
            if self.sticky and not (axis == "x" and key in ("y", "u", "mag", "ph", "sens")):
                d = 0.15 * (lim[1] - lim[0])
                lim = (lim[0] - d, lim[1] + d)
            getattr(ax, f"set_{axis}lim")(*lim)
            self._stale = True

    def show(self, roots, n_p=None, model=1, seconds=None) -> dict:
        """Put one design's plots in the picture.

        Parameters
        ----------
        roots : array_like
            Closed-loop roots in z; where the plant allows fewer, the fastest go to the origin (:func:`fit_roots`).
        n_p : int, optional
            Youla order (-1: minimal); by default :func:`youla_order`'s (the thesis's 6 for its models, the minimal
            order for a plant of one's own).
        model : int or Plant
            Table 5.3 model (1-5), or a plant of one's own.
        seconds : float, optional
            Length of the step response (s); by default it follows the slowest root (:func:`rgo.rst.horizon`).

        Returns
        -------
        dict
            The design's metrics: ``||G||_2``, ``margins`` (:func:`rgo.robust.margins`), ``F``, ``G``, ``H``,
            ``roots`` (those placed) and ``dropped`` (those the plant could not take, left at the origin).
        """
        A, B, Ts, _ = plant_of(model)
        n_p = youla_order(n_p, model)
        kept, dropped = fit_roots(roots, rst.most_roots((A, B), Ts, integral=True))
        K = _controller(A, B, Ts, kept, n_p)
        F, G, H, B = K.F, K.G, K.H, K.B
        T = design.poly_from_roots(kept)
        seconds = _nice(rst.horizon(kept, Ts)) if seconds is None else seconds
        if self.sticky and self._frame is not None and _keeps(self.axes["y"].get_xlim(), (0, seconds)):
            seconds = self.axes["y"].get_xlim()[1]     # the time axis stays: the curves reach its end
        step = K.step(seconds=seconds)                  # u itself: the controller holds the integrator
        t, y, u = step["t"], step["y"], step["u"]
        L = K.loop()
        m = robust.margins(L)
        nyq = 0.5 / Ts
        f = np.logspace(np.log10(nyq) - 3.5, np.log10(nyq * 0.999), 800)
        resp = robust.frequency_response(L, f)
        lines, set_ = self.lines, (lambda key, x, y: self.lines[key].set_data(x, y))
        set_("y", t, y)
        set_("u", t, u)
        self._limit("y", (0, t[-1]), _span(y))
        self._limit("u", (0, t[-1]), _span(u))
        roots_of = {"poles": design.roots_z(A), "zeros": design.roots_z(B),
                    "controller": design.roots_z(K.R), "roots": design.roots_z(T)}
        for key, r in roots_of.items():
            set_(key, np.real(r), np.imag(r))
        every = np.r_[[complex(v) for r in roots_of.values() for v in np.ravel(r)], 1, -1, 1j, -1j]
        self._limit("pz", _span(every.real), _span(every.imag))
        gain = 20 * np.log10(np.abs(resp))
        phase = np.degrees(np.unwrap(np.angle(resp)))
        set_("mag", f, gain)
        set_("ph", f, phase)
        turns = [180 + 360 * k for k in range(int(np.ceil((phase.min() - 180) / 360)),
                                              int(np.floor((phase.max() - 180) / 360)) + 1)]
        lines["turns"].set_data(*_segments(turns)[::-1])         # -180 deg (and its other turns) where the phase goes
        gc = np.asarray(m["pm_f_Hz"], dtype=float)                # gain crossings: |L| = 1
        pc = [(fp, g) for fp, g in zip(m["gm_f_Hz"], m["gm_dB"]) if fp > f[0]]   # phase crossings: L real < 0
        fp = np.asarray([p[0] for p in pc], dtype=float)
        set_("mag_gc", gc, np.zeros_like(gc))
        set_("ph_gc", gc, np.interp(gc, f, phase))
        set_("mag_pc", fp, -np.asarray([p[1] for p in pc], dtype=float))
        set_("ph_pc", fp, np.interp(fp, f, phase))
        lines["ph_gc_at"].set_data(*_segments(gc))
        lines["mag_pc_at"].set_data(*_segments(fp))
        self._limit("mag", (f[0], f[-1]), _span(gain, 0, lines["mag_pc"].get_ydata()))
        self._limit("ph", (f[0], f[-1]), _span(phase, turns))
        lines["ny"].set_data(resp.real, resp.imag)
        lines["ny_mirror"].set_data(resp.real, -resp.imag)
        self.circle.set_radius(m["modulus_margin"])
        self.axes["ny"].set_title(f"Nyquist (circle: modulus margin {m['modulus_margin']:.2f})")
        self._limit("ny", *_nyquist_limits(f, resp, m))
        sens = K.sensitivity_response(f)
        tpl = rst.templates(f, Ts)
        db = lambda v: 20 * np.log10(np.maximum(v, 1e-12))
        for key in _SENS:
            set_("sens_" + key, f, db(sens[key]))
        set_("sens_mm", f, db(tpl["d->y_modulus"]))
        set_("sens_dm", f, db(tpl["n->y_delay"]))
        self._limit("sens", (f[0], f[-1]), _span(np.clip(db(np.r_[tuple(sens[k] for k in _SENS)]), -80, None), 6))
        return {"||G||_2": design.l2_norm(G), "margins": m, "F": F, "G": G, "H": H, "roots": kept, "dropped": dropped,
                "peaks_dB": {k: float(db(sens[k]).max()) for k in _SENS}}

    def _pixels(self) -> np.ndarray:
        """The picture drawn: its pixels (rows from the top, RGBA), a view of the canvas's buffer. With ``sticky``
        the frame is drawn again only where an axis changed its limits, and then its panels' tiles are measured
        again (:meth:`tiles`)."""
        canvas = self.fig.canvas
        self.redrawn = not self.sticky or self._stale or self._frame is None
        if self.redrawn:
            canvas.draw()                       # sticky: the frame (axes, ticks, labels, static lines) only
            self._tiles = None
        if self.sticky:
            if self.redrawn:
                self._frame, self._stale = canvas.copy_from_bbox(self.fig.bbox), False
            else:
                canvas.restore_region(self._frame)
            for artist in self._moving:
                self.fig.draw_artist(artist)
        return np.asarray(canvas.buffer_rgba())

    def png(self) -> bytes:
        """The picture as PNG: with ``sticky``, the frame drawn again only where an axis changed its limits.

        Returns
        -------
        bytes
            The PNG.
        """
        if not self.sticky:
            return figures.png_bytes(self.fig, crop=False)
        return _png(self._pixels())

    def tiles(self) -> dict:
        """Where each plot lies in the picture, with its title, tick labels and axis labels: the picture cut into
        :data:`PANELS`' rows at the top of each row's titles, and each row at the right edge of each plot's frame
        or of its last tick label (a plot's other labels sit to its left and below it). The tiles cover the
        picture, each pixel once.

        Returns
        -------
        dict
            Plot's key -> (top, bottom, left, right) in pixels, rows from the picture's top.

        Examples
        --------
        >>> pic = Picture(sticky=True)
        >>> _ = pic.show([0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j], 6, 1)
        >>> _ = pic.panel_pngs()
        >>> t = pic.tiles()
        >>> list(t) == [k for row in PANELS for k in row]
        True
        >>> sum((bottom - top) * (right - left) for top, bottom, left, right in t.values()) == 880 * 688
        True
        """
        if self._tiles is None:
            width, height = self.fig.canvas.get_width_height()
            renderer = self.fig.canvas.get_renderer()
            tops = [0] + [min(height - self.axes[k].title.get_window_extent(renderer).y1 for k in row) - 2
                          for row in PANELS[1:]] + [height]
            tiles = {}
            for (top, bottom), row in zip(zip(tops, tops[1:]), PANELS):
                cuts = [0] + [max(self.axes[k].get_window_extent(renderer).x1,
                                  self.axes[k].xaxis.get_tightbbox(renderer).x1) + 2 for k in row[:-1]] + [width]
                for (left, right), key in zip(zip(cuts, cuts[1:]), row):
                    tiles[key] = tuple(int(round(v)) for v in (top, bottom, left, right))
            self._tiles = tiles
        return self._tiles

    def panel_pngs(self) -> dict:
        """The picture drawn, as one PNG per plot (:meth:`tiles`): a narrow screen stacks them, a wide one sets
        them side by side as the picture has them.

        Returns
        -------
        dict
            Plot's key (:data:`PANELS`) -> PNG.
        """
        pixels = self._pixels()
        return {k: _png(pixels[top:bottom, left:right]) for k, (top, bottom, left, right) in self.tiles().items()}


#: the picture's plots, row by row as it sets them: step response, effort, pole-zero map; loop gain, its phase,
#: Nyquist; the sensitivity functions (the whole width)
PANELS = (("y", "u", "pz"), ("mag", "ph", "ny"), ("sens",))


def _png(pixels) -> bytes:
    """RGBA pixels (rows from the top) as an RGB PNG, quickly (zlib's fastest level: a slider's redraw waits for
    it)."""
    import io

    from PIL import Image
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(pixels[..., :3])).save(buf, format="png", compress_level=1)
    return buf.getvalue()


def draw(roots, n_p=None, model=1, seconds=None):
    """Draw the six plots for one design; returns (figure, metrics).

    Parameters
    ----------
    roots : array_like
        Closed-loop roots in z.
    n_p : int, optional
        Youla order (-1: minimal); by default :func:`youla_order`'s.
    model : int or Plant
        Table 5.3 model (1-5), or a plant of one's own.
    seconds : float, optional
        Length of the step response (s); by default it follows the slowest root.

    Returns
    -------
    tuple
        (matplotlib.figure.Figure, metrics): ``||G||_2``, ``margins`` (:func:`rgo.robust.margins`), ``F``, ``G``,
        ``H``.
    """
    pic = Picture(dpi=100)
    metrics = pic.show(roots, n_p, model, seconds)
    return pic.fig, metrics


#: the line's box: wrapped at spaces, not inside a number (a <pre> in JupyterLab breaks anywhere)
_PRE = "<pre style='white-space: pre-wrap; word-break: normal; overflow-wrap: break-word'>"


#: The explorer's plots: each at its own size, a row of the picture side by side, wrapped onto the next line where
#: the area is narrower than the row; so on a narrow screen (a phone) they stack, one below another, each at its
#: size (its labels as readable as on a desktop), and the sensitivities' plot, the picture's whole width, scrolls
#: sideways in a box of its own rather than shrink; the output's prompt column gives them its width there, and the
#: plant box's example keeps within the screen. (The last child of the explorer, an HTML widget.)
LAYOUT_CSS = ("<style>.rgo-explorer .rgo-plots-row { flex-flow: row wrap; } "
             ".rgo-explorer .rgo-plots-row img.widget-image { flex: 0 0 auto; max-width: 100%; height: auto; "
             "margin: 0; } "
             "@media (max-width: 700px) { .jp-OutputArea-child:has(.rgo-explorer) > .jp-OutputPrompt { display: none; } "
             ".rgo-explorer .rgo-plots-wide { overflow-x: auto; } "
             ".rgo-explorer .rgo-plots-wide img.widget-image { max-width: none; } "
             ".rgo-explorer .widget-text input { min-width: 0; } }</style>")


class Explorer(W.VBox):
    """The explorer's controls in front of :func:`draw`: a slider per real root, magnitude and angle per complex
    pair, n_p and the plant; its plots (an ``ipywidgets.Image`` each), its margins line and the controller's
    coefficients (``ipywidgets.HTML``).

    Every slider move calls :meth:`redraw`, which draws the design the sliders show when it runs: redraws are
    serialised by a lock, and one that finds the sliders at the design already drawn does nothing, so however the
    kernel schedules the moves the plot and the line end on the sliders' last values, together.

    Parameters
    ----------
    roots : sequence of complex, optional
        The starting closed-loop roots (complex ones in conjugate pairs); by default those of §6.8.
    n_p : int, optional
        The starting Youla order (-1: minimal); by default :func:`youla_order`'s.
    model : int or Plant
        The starting plant: a model of Table 5.3 (1-5) or a plant of one's own.
    plant : Plant, optional
        A plant of one's own offered beside the five models (``model`` may then stay a model number).

    Attributes
    ----------
    sliders : dict
        Name -> control (``r1``..., ``mag1``/``ang1``..., ``n_p``, ``model``).
    plot : ipywidgets.VBox
        The plots, a row of the picture each (:data:`PANELS`), side by side or stacked as the screen allows.
    panels : dict
        Plot's key -> its ``ipywidgets.Image`` (PNG, :meth:`Picture.panel_pngs`).
    picture : Picture
        The figure behind it, whose axes stay still while a slider's steps fit them.
    line : ipywidgets.HTML
        The margins line (``margins: ...``) or why the design failed.
    coefficients : ipywidgets.HTML
        The controller's F, G and H.
    drawn : tuple or None
        The design (roots, n_p, model) the plot and the line show.
    """

    def __init__(self, roots=None, n_p=None, model=1, plant=None):
        roots = data.closed_loop_roots() if roots is None else roots
        n_p = youla_order(n_p, model)
        plant = model if isinstance(model, Plant) else plant
        if plant is not None and not isinstance(plant, Plant):
            raise ValueError(f"plant must be an explore.Plant (A, B, Ts), got {type(plant).__name__}")
        plant_of(model)                                   # refuses a bad model by name
        roots = [complex(r) for r in roots]
        real = [r.real for r in roots if abs(r.imag) < 1e-12]
        pairs = [r for r in roots if r.imag > 1e-12]
        # a track as wide as the area (a root's step of 0.01 is then a few pixels, not a third of one), the name
        # in full beside it; a slider's number is typed into (ipywidgets' readout takes a value), the angle in degrees
        def wide():
            return dict(layout=W.Layout(width="95%"), style={"description_width": "8em"})
        sliders = {f"r{i + 1}": W.FloatSlider(value=v, min=-ROOT_MAX, max=ROOT_MAX, step=0.01,
                                              description=f"real root {i + 1}", **wide()) for i, v in enumerate(real)}
        for k, z in enumerate(pairs, start=1):
            sliders[f"mag{k}"] = W.FloatSlider(value=abs(z), min=0.0, max=ROOT_MAX, step=0.001, readout_format=".3f",
                                               description=f"pair {k} |z|", **wide())
            sliders[f"ang{k}"] = W.FloatSlider(value=float(np.degrees(np.angle(z))), min=0, max=180, step=0.1,
                                               readout_format=".1f", description=f"pair {k} angle (°)", **wide())
        sliders["n_p"] = W.IntSlider(value=n_p, min=-1, max=max(7, n_p), description="n_p", **wide())
        options = ([(plant.name, plant)] if plant is not None else []) + [(f"model {k}", k) for k in range(1, 6)]
        sliders["model"] = W.Dropdown(options=options, value=model, description="plant",
                                      layout=W.Layout(width="95%", max_width="30em"), style={"description_width": "8em"})
        self.sliders, self._pairs = sliders, len(pairs)
        # the given design, exactly: a slider stands for its given value until it is moved off the step it was
        # rounded to (the slider's own value is rounded to its step, in the browser too)
        self._given = {**{f"r{i + 1}": complex(v) for i, v in enumerate(real)},
                       **{f"pair{k}": z for k, z in enumerate(pairs, start=1)}}
        self._at = {k: s.value for k, s in sliders.items()}
        self.own = W.Text(value="", placeholder="A=[1, -1.5, 0.7]; B=[0, 1, 0.5]; Ts=0.1   or   tf([12], [0.25, 1, 0]); Ts=0.04",
                          description="your plant", continuous_update=False, **wide())
        self.own.observe(self._own_plant, names="value")
        self.panels = {k: W.Image(format="png") for row in PANELS for k in row}
        rows = [W.HBox([self.panels[k] for k in row]) for row in PANELS]
        for row in rows:
            row.add_class("rgo-plots-row")
        rows[-1].add_class("rgo-plots-wide")
        self.plot = W.VBox(rows)
        self.plot.add_class("rgo-plots")
        self.picture = Picture(sticky=True)
        self.line = W.HTML()
        self.coefficients = W.HTML()
        self.drawn = None
        self._lock = threading.Lock()
        super().__init__([*sliders.values(), self.own, self.plot, self.line, self.coefficients, W.HTML(LAYOUT_CSS)])
        self.add_class("rgo-explorer")
        for s in sliders.values():
            s.observe(self.redraw, names="value")
        self.redraw()

    def _own_plant(self, change) -> None:
        """The plant typed in: offered in the plant menu and chosen, or why it cannot be (in the margins line)."""
        text = change["new"].strip()
        if not text:
            return
        try:
            plant = parse_plant(text)
        except (ValueError, TypeError, SyntaxError) as exc:
            self.line.value = f"{_PRE}your plant: {html.escape(str(exc))}</pre>"
            return
        menu = self.sliders["model"]
        menu.options = [(plant.name, plant)] + [o for o in menu.options if not isinstance(o[1], Plant)
                                                or o[1].name != plant.name]
        menu.value = plant

    def design(self) -> tuple:
        """The design the sliders show now: a slider still on the step its given value was rounded to stands for
        the given value itself (the first design is the given one exactly, and stays so when the browser's slider
        sends back the given value rounded to its step).

        Returns
        -------
        tuple
            (roots as a tuple of complex, n_p, model).
        """
        v = {k: s.value for k, s in self.sliders.items()}

        def still(k):             # on the given value, or on the step the browser's slider rounded it to
            step = getattr(self.sliders[k], "step", None) if isinstance(self.sliders[k], W.FloatSlider) else None
            return v[k] == self._at[k] or (step is not None and abs(v[k] - self._at[k]) <= 0.5 * step * (1 + 1e-9))
        roots = [self._given[k] if still(k) else complex(v[k]) for k in v if k.startswith("r")]
        for k in range(1, self._pairs + 1):
            if still(f"mag{k}") and still(f"ang{k}"):
                z = self._given[f"pair{k}"]
            else:
                z = complex(v[f"mag{k}"] * np.exp(1j * np.radians(v[f"ang{k}"])))
            roots += [z, z.conjugate()]
        return tuple(roots), int(v["n_p"]), v["model"]

    def redraw(self, change=None) -> None:
        """Draw the design the sliders show, unless it is already drawn (a slider's observer).

        Parameters
        ----------
        change : dict, optional
            The traitlets change that called it (unused: the sliders are read when the lock is held).

        Returns
        -------
        None
            ``plot``, ``line`` and ``coefficients`` hold the design's plots, margins line and controller.
        """
        with self._lock:
            now = self.design()
            if now == self.drawn:
                return
            roots, n_p, model = now
            try:
                metrics = self.picture.show(roots, n_p, model)
            except ValueError as exc:      # a design the toolkit refuses (a common root, say): said, not raised
                self.line.value = f"{_PRE}no design for these roots: {html.escape(str(exc))}</pre>"
                self.coefficients.value = ""
            else:
                self._offer(metrics.get("dropped", []))
                for key, png in self.picture.panel_pngs().items():
                    self.panels[key].value = png
                self.line.value = (f"{_PRE}margins: {html.escape(margins_line(metrics, n_p, model))} "
                                   f"(roots {design.roots_text(roots)})</pre>")
                if "F" in metrics:
                    text = coefficients_text(metrics["F"], metrics["G"], metrics["H"])
                    self.coefficients.value = f"<pre class='rgo-coefficients'>{html.escape(text)}</pre>"
            self.drawn = now


    def _offer(self, dropped) -> None:
        """Grey out the sliders of the roots the plant cannot take (they are left at the origin)."""
        out = {complex(z) for z in dropped}
        roots = self.design()[0]                     # the real roots in slider order, then each pair, z and conj(z)
        reals = [k for k in self.sliders if k.startswith("r")]
        for k, sl in self.sliders.items():
            if k in reals:
                sl.disabled = roots[reals.index(k)] in out
            elif k.startswith(("mag", "ang")):
                sl.disabled = roots[len(reals) + 2 * (int(k[3:]) - 1)] in out


#: the largest ``|z|`` the sliders reach
ROOT_MAX = 0.99
# pragma: no mutate end


def parse_plant(text) -> Plant:
    """A plant typed in: ``A=[...]; B=[...]; Ts=...`` (z^-1, B with its delay), or a python-control transfer
    function ``tf(num, den)`` with ``Ts=...`` (continuous, sampled through a zero-order hold) or ``tf(num, den, Ts)``
    (discrete). Only numbers and lists are read (no code is run).

    Parameters
    ----------
    text : str
        What was typed.

    Returns
    -------
    Plant
        The plant, named after what was typed.

    Examples
    --------
    >>> parse_plant("A=[1, -1.5, 0.7]; B=[0, 1, 0.5]; Ts=0.1").A
    (1.0, -1.5, 0.7)
    >>> p = parse_plant("tf([12], [0.25, 1, 0]); Ts=0.04")
    >>> [round(b, 5) for b in p.B], p.Ts
    ([0.0, 0.03643, 0.03454], 0.04)
    >>> parse_plant("A=[1, -0.5]; Ts=0.1")
    Traceback (most recent call last):
    ...
    ValueError: your plant: give A=[...]; B=[...]; Ts=... or tf(num, den); Ts=... (got no B)
    """
    import ast
    if not isinstance(text, str):
        raise TypeError(f"text must be a string, got {type(text).__name__}")
    fields, tf_args = {}, None
    for part in [p.strip() for p in text.replace("\n", ";").split(";") if p.strip()]:
        if part.startswith("tf(") and part.endswith(")"):
            try:
                tf_args = ast.literal_eval("(" + part[3:-1] + ",)")
            except (ValueError, SyntaxError):
                raise ValueError(f"your plant: {part!r} is not tf(num, den) or tf(num, den, Ts) with numbers") from None
            continue
        key, eq, value = part.partition("=")
        key = key.strip()
        if not eq or key not in ("A", "B", "Ts"):
            raise ValueError(f"your plant: {part!r} is not A=[...], B=[...], Ts=... or tf(...)")
        try:
            fields[key] = ast.literal_eval(value.strip())
        except (ValueError, SyntaxError):
            raise ValueError(f"your plant: {key} = {value.strip()!r} is not a number or a list of numbers") from None
    Ts = fields.get("Ts")
    if tf_args is not None:
        if not 2 <= len(tf_args) <= 3 or set(fields) - {"Ts"}:
            raise ValueError("your plant: give tf(num, den); Ts=... or tf(num, den, Ts), without A or B")
        sys = control.tf(*tf_args)
        A, B, Ts = poly.from_tf(sys, Ts)
        return Plant(tuple(A), tuple(B), Ts, name=text.strip())
    missing = [k for k in ("A", "B", "Ts") if k not in fields]
    if missing:
        raise ValueError(f"your plant: give A=[...]; B=[...]; Ts=... or tf(num, den); Ts=... (got no {missing[0]})")
    return Plant(fields["A"], fields["B"], fields["Ts"], name=text.strip())


#: The explorer's controls, by the name the notebook calls (``explore.widget(roots, n_p, model)``).
widget = Explorer
