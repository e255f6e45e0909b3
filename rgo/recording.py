"""A recording of one's own rig, read and checked: the way into Chapter 5's identification from a CSV file.

The thesis identified its models from PRBS tests on the orthosis (Chapter 5); its recordings are lost, and the
chapters use synthetic ones. This module reads a real one: a CSV file (pandas) with an input column and an output
column and either a time column or a given sampling time, each fault refused by name with the row or column it is
in. Offsets (or linear trends) are removed, as MATLAB's ``detrend`` does, and kept with the recording so that a model,
a design and an exported controller can undo them; :meth:`Recording.split` gives the estimation and validation parts
(the last part for validation, as MATLAB's examples take it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from . import checks, ident

__all__ = ["Recording", "RecordingError", "read", "from_arrays", "locate", "identify", "Identification", "JITTER",
           "FIT_MIN_PERCENT", "LEVEL"]

#: the least fit (MATLAB ``compare``'s, on the validation part, its initial state estimated as compare does) a validated model reaches
FIT_MIN_PERCENT = 70.0

#: the confidence level of the residual tests a validated model passes (each p-value at least 1 - LEVEL)
LEVEL = 0.95

#: the relative spread of the time steps still taken as uniform sampling (a logger's rounding of its clock)
JITTER = 0.01

#: the fewest samples a recording must have (an ARX structure needs more: :meth:`Recording.check_structure`)
MIN_SAMPLES = 20


class RecordingError(ValueError):
    """A recording that cannot be used as it is: the message names the file, the row or column and the problem."""


@dataclass(frozen=True)
class Recording:
    """Input and output samples of one experiment, uniformly sampled, with what was removed from them.

    Parameters
    ----------
    u, y : numpy.ndarray
        The input and the output, offsets (or trends) removed.
    Ts : float
        The sampling time (s).
    t : numpy.ndarray
        The sample times (s), from 0.
    offsets : dict
        ``{"u": ..., "y": ...}``: the means removed (the trends' values at t = 0 with ``detrend="linear"``), what a
        controller adds back (an operating point).
    slopes : dict
        ``{"u": ..., "y": ...}``: the trends removed (per second), 0 unless ``detrend="linear"``.
    detrend : str
        ``"mean"``, ``"linear"`` or ``"none"``.
    source : str
        Where the samples came from (a file's name).
    columns : dict
        ``{"u": name, "y": name, "t": name or None}``: the file's columns.
    """

    u: np.ndarray
    y: np.ndarray
    Ts: float
    t: np.ndarray
    offsets: dict = field(default_factory=dict)
    slopes: dict = field(default_factory=dict)
    detrend: str = "mean"
    source: str = ""
    columns: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        """The number of samples."""
        return int(self.u.size)

    def split(self, validation):
        """The estimation part (the first samples) and the validation part (the last ``validation`` of them).

        Parameters
        ----------
        validation : float
            The fraction kept for validation, in (0, 1).

        Returns
        -------
        tuple of Recording
            (estimation, validation), each with this recording's Ts, offsets and columns.

        Examples
        --------
        >>> r = from_arrays(np.arange(30.0), np.arange(30.0) ** 2, Ts=0.5)
        >>> est, val = r.split(0.3)
        >>> est.n, val.n, float(val.t[0])
        (21, 9, 10.5)
        """
        v = checks.real("validation", validation)
        if not 0 < v < 1:
            raise ValueError(f"validation must be a fraction in (0, 1) of the samples, got {validation!r}")
        k = self.n - int(round(v * self.n))
        if k < 2 or k > self.n - 2:
            raise ValueError(f"validation = {v:g} of {self.n} samples leaves {k} for estimation and {self.n - k} for "
                             "validation: each part needs at least 2")
        part = lambda s: Recording(self.u[s], self.y[s], self.Ts, self.t[s], dict(self.offsets), dict(self.slopes),
                                   self.detrend, self.source, dict(self.columns))
        return part(slice(0, k)), part(slice(k, None))

    def check_structure(self, na, nb, nk):
        """Refuse a structure the recording has too few samples for (more parameters than equations).

        Parameters
        ----------
        na, nb, nk : int
            The ARX structure.

        Returns
        -------
        int
            The number of equations the structure gives.
        """
        start = max(na, nk + nb - 1)
        eqs = self.n - start
        if eqs <= 2 * (na + nb):
            raise RecordingError(f"{self.source or 'the recording'}: {self.n} samples are too few for ARX({na}, {nb}, "
                                 f"{nk}): {eqs} equations for {na + nb} parameters (at least twice as many needed)")
        return eqs


def locate(name) -> Path:
    """A recording's file: ``name`` as given where it exists (a file of one's own, an upload in the live book), else
    the workbook's copy under ``data/`` (``"recordings/robot-arm.csv"``), which the live book ships inside ``rgo``.

    Parameters
    ----------
    name : str or path-like
        The file.

    Returns
    -------
    pathlib.Path
        Its path.

    Raises
    ------
    RecordingError
        Neither exists.

    Examples
    --------
    >>> locate("recordings/robot-arm.csv").name
    'robot-arm.csv'
    """
    from . import data
    p = Path(name)
    if p.is_file():
        return p
    try:
        return data.path(*p.parts)
    except data.DataFileError:
        raise RecordingError(f"{name}: no such file (neither here, {Path.cwd()}, nor under the workbook's data/)") \
            from None


def _fail(source, what):
    raise RecordingError(f"{source}: {what}")


def read(path, *, u, y, t=None, Ts=None, detrend="mean", jitter=JITTER) -> Recording:
    """Read a recording from a CSV file: one header line, comma-separated numbers.

    Parameters
    ----------
    path : path-like
        The file.
    u, y : str
        The names of the input and the output columns.
    t : str, optional
        The name of the time column (s): the sampling time is its step, which must be uniform within ``jitter``.
    Ts : float, optional
        The sampling time (s), where the file has no time column; exactly one of ``t`` and ``Ts``.
    detrend : str
        ``"mean"`` (remove each column's mean; the default), ``"linear"`` (a straight line fitted by least squares,
        as MATLAB's ``detrend``) or ``"none"``.
    jitter : float
        The relative spread of the time steps still taken as uniform.

    Returns
    -------
    Recording
        The samples, their offsets removed.

    Raises
    ------
    RecordingError
        The file is empty, not comma-separated, of uneven width, or has a missing or non-numeric value (its row and
        column named), an unknown column (those there are listed), a time column that does not increase or is not
        uniform, a constant input, or too few samples.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     p = Path(tmp) / "rig.csv"
    ...     _ = p.write_text("time,v,w\\n0.0,1,2\\n0.1,-1,2.5\\n" + "".join(f"{0.1 * k:.1f},{(-1) ** k},{k}\\n"
    ...                                                            for k in range(2, 30)))
    ...     r = read(p, u="v", y="w", t="time")
    ...     print(r.Ts, r.n, round(r.offsets["y"], 3))
    ...     read(p, u="v", y="speed", t="time")
    Traceback (most recent call last):
    ...
    rgo.recording.RecordingError: rig.csv: no column 'speed' (y); the file's columns are 'time', 'v', 'w'
    """
    p = Path(path)
    src = p.name
    if not isinstance(u, str) or not isinstance(y, str) or (t is not None and not isinstance(t, str)):
        raise TypeError("u, y (and t) must be the names of the file's columns, as strings")
    if (t is None) == (Ts is None):
        raise ValueError("give exactly one of t (the name of the time column) and Ts (the sampling time in s)")
    if not p.is_file():
        _fail(src, f"no such file ({p})")
    text = p.read_text(encoding="utf-8", errors="replace")
    if not text.strip():
        _fail(src, "the file is empty (a header line and rows of numbers were expected)")
    header = text.splitlines()[0]
    if "," not in header and ";" in header:
        _fail(src, f"the header line {header!r} is separated by ';': a comma-separated file was expected "
                   "(save it as CSV with ',' between values and '.' as the decimal point)")
    try:
        frame = pd.read_csv(p, skipinitialspace=True)
    except pd.errors.ParserError as exc:
        line = str(exc).split("line", 1)[-1].strip() if "line" in str(exc) else str(exc)
        _fail(src, f"a row of the wrong width: {('line ' + line) if line else exc} (every row needs as many values as "
                   "the header has names)")
    except pd.errors.EmptyDataError:
        _fail(src, "the file is empty (a header line and rows of numbers were expected)")
    names = [str(c) for c in frame.columns]
    listed = ", ".join(repr(c) for c in names)
    wanted = {"u": u, "y": y, **({"t": t} if t is not None else {})}
    for role, col in wanted.items():
        if col not in names:
            _fail(src, f"no column {col!r} ({role}); the file's columns are {listed}")
    if len(set(wanted.values())) < len(wanted):
        raise ValueError(f"u, y and t must name different columns, got {wanted}")
    if frame.shape[0] == 0:
        _fail(src, "the file has a header but no rows of numbers")
    values = {}
    for role, col in wanted.items():
        raw = frame[col]
        num = pd.to_numeric(raw, errors="coerce")
        bad = np.flatnonzero(num.isna().to_numpy() | ~np.isfinite(num.to_numpy(dtype=float, na_value=np.nan)))
        if bad.size:
            row = int(bad[0])
            what = raw.iloc[row]
            kind = "missing" if (isinstance(what, float) and math.isnan(what)) or str(what).strip() == "" \
                else f"not a number ({str(what)!r})"
            _fail(src, f"row {row + 2} (the header is row 1), column {col!r}: the value is {kind}"
                       f"{f'; {bad.size} such rows in all' if bad.size > 1 else ''}")
        values[role] = num.to_numpy(dtype=float)
    if t is not None:
        tt = values["t"]
        if tt.size >= 2:
            step = np.diff(tt)
            back = np.flatnonzero(step <= 0)
            if back.size:
                k = int(back[0])
                _fail(src, f"column {t!r} does not increase: row {k + 3} has t = {tt[k + 1]:g} after t = {tt[k]:g} in "
                           f"row {k + 2}")
            Ts_ = float(np.median(step))
            off = np.flatnonzero(np.abs(step - Ts_) > checks.positive("jitter", jitter) * Ts_)
            if off.size:
                k = int(off[0])
                _fail(src, f"column {t!r} is not uniformly sampled: the step from row {k + 2} to row {k + 3} is "
                           f"{step[k]:g} s where the median step is {Ts_:g} s (more than {100 * jitter:g} % apart); "
                           "resample the recording first")
            Ts = Ts_
        else:
            Ts = None
    return _finish(values["u"], values["y"], Ts, detrend, src, {"u": u, "y": y, "t": t})


def from_arrays(u, y, *, Ts, detrend="mean", source="arrays") -> Recording:
    """A recording from arrays already in memory (the same checks as :func:`read`).

    Parameters
    ----------
    u, y : array_like
        Input and output samples.
    Ts : float
        The sampling time (s).
    detrend : str
        As :func:`read`.
    source : str
        How messages name it.

    Returns
    -------
    Recording
        The samples, their offsets removed.

    Examples
    --------
    >>> r = from_arrays([1.0, 2.0, 1.0, 2.0] * 6, [5.0, 6.0, 5.5, 6.5] * 6, Ts=0.1)
    >>> r.offsets["u"], r.offsets["y"], float(r.u.mean())
    (1.5, 5.75, 0.0)
    """
    u = checks.array("u", u)
    y = checks.array("y", y)
    if u.shape != y.shape:
        raise ValueError(f"u and y must have the same length, got {u.size} and {y.size}")
    return _finish(u, y, checks.positive("Ts", Ts), detrend, source, {"u": "u", "y": "y", "t": None})


def _finish(u, y, Ts, detrend, src, columns) -> Recording:
    if detrend not in ("mean", "linear", "none"):
        raise ValueError(f"detrend must be 'mean', 'linear' or 'none', got {detrend!r}")
    n = u.size
    if n < MIN_SAMPLES:
        _fail(src, f"{n} samples are too few: a recording needs at least {MIN_SAMPLES} (and more than twice as many as "
                   "the model has parameters)")
    Ts = checks.positive("Ts", Ts)
    if np.ptp(u) == 0:
        _fail(src, f"the input column {columns['u']!r} is constant ({u[0]:g} throughout): it cannot excite the plant")
    t = np.arange(n) * Ts
    offsets, slopes, out = {}, {}, {}
    for key, x in (("u", u), ("y", y)):
        if detrend == "mean":
            offsets[key], slopes[key] = float(x.mean()), 0.0
        elif detrend == "linear":
            slope, intercept = np.polyfit(t, x, 1)
            offsets[key], slopes[key] = float(intercept), float(slope)
        else:
            offsets[key], slopes[key] = 0.0, 0.0
        out[key] = x - offsets[key] - slopes[key] * t
    return Recording(out["u"], out["y"], float(Ts), t, offsets, slopes, detrend, src, columns)


@dataclass(frozen=True)
class Identification:
    """A model identified from a recording and judged on its validation part.

    Parameters
    ----------
    model : rgo.ident.ARXModel
        The model, fitted to the estimation part.
    estimation, validation : Recording
        The two parts.
    scan : pandas.DataFrame or None
        :func:`rgo.ident.order_scan`'s table where the structure was chosen by a scan, else None.
    fit_percent : float
        MATLAB ``compare``'s fit ``100 (1 - ||y - y_sim|| / ||y - mean(y)||)`` on the validation part, the model
        simulated with its initial state estimated, as ``compare`` does by default (:func:`rgo.ident.compare`).
    simulated : numpy.ndarray
        That simulation.
    residuals : rgo.ident.ResidualTest
        The residual tests on the validation part.
    fit_min_percent, level : float
        The thresholds the verdict used.
    """

    model: ident.ARXModel
    estimation: Recording
    validation: Recording
    scan: object
    fit_percent: float
    simulated: np.ndarray
    residuals: ident.ResidualTest
    fit_min_percent: float
    level: float

    @property
    def validated(self) -> bool:
        """True when the fit reaches :attr:`fit_min_percent` and the residuals pass both portmanteau tests (whiteness
        and independence of the input) at :attr:`level`."""
        return bool(self.fit_percent >= self.fit_min_percent and self.residuals.white and self.residuals.independent)

    def verdict(self) -> str:
        """One sentence: validated or not, and which test failed."""
        r, fails = self.residuals, []
        if self.fit_percent < self.fit_min_percent:
            fails.append(f"its fit {self.fit_percent:.1f} % is below {self.fit_min_percent:g} %")
        if not r.white:
            fails.append(f"its residuals are not white (Ljung-Box p = {r.whiteness_p:.2g} < {1 - r.level:.2g})")
        if not r.independent:
            fails.append(f"its residuals depend on the input (p = {r.independence_p:.2g} < {1 - r.level:.2g})")
        m = self.model
        name = f"{m.method.upper()}({m.na}, {m.nb}, {m.nk})"
        if not fails:
            return (f"{name} is validated: fit {self.fit_percent:.1f} % >= {self.fit_min_percent:g} %, whiteness p = "
                    f"{r.whiteness_p:.2g}, independence p = {r.independence_p:.2g} (both >= {1 - r.level:.2g})")
        return f"{name} is NOT validated: " + "; ".join(fails)

    def export(self, path) -> dict:
        """Write :meth:`record` as ``model.json`` (indented JSON), as :meth:`rgo.rst.Controller.export` writes a
        controller, and register the file among the run's outputs.

        Parameters
        ----------
        path : path-like
            The file (``.json``).

        Returns
        -------
        dict
            What was written.
        """
        import json

        from . import data
        p = Path(path)
        if p.suffix != ".json":
            raise ValueError(f"path must end in .json, got {p.name!r}")
        rec = self.record()
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(json.dumps(rec, indent=1, allow_nan=False) + "\n")
        data.wrote(p)
        return rec

    def record(self) -> dict:
        """The model as plain numbers: what ``model.json`` holds.

        Returns
        -------
        dict
            ``A``, ``B``, ``Ts``, ``na``, ``nb``, ``nk``, ``method``, ``detrend``, ``offsets`` and ``slopes`` (``u``,
            ``y``), ``cov``, ``fit_percent``, ``validation_fraction``, ``residuals`` (``whiteness_p``,
            ``independence_p``, ``white``, ``independent``, ``level``), ``fit_min_percent``, ``validated``,
            ``verdict``, ``source`` and ``columns``.
        """
        m, r, est, val = self.model, self.residuals, self.estimation, self.validation
        fl = lambda v: [float(x) for x in np.ravel(v)]
        return {"A": fl(m.A), "B": fl(m.B), "Ts": float(m.Ts), "na": m.na, "nb": m.nb, "nk": m.nk,
                "method": m.method, "detrend": est.detrend, "offsets": dict(est.offsets), "slopes": dict(est.slopes),
                "cov": [fl(row) for row in np.atleast_2d(m.cov)], "fit_percent": float(self.fit_percent),
                "validation_fraction": val.n / (est.n + val.n), "estimation_samples": est.n,
                "validation_samples": val.n,
                "residuals": {"whiteness_p": float(r.whiteness_p), "independence_p": float(r.independence_p),
                              "white": r.white, "independent": r.independent, "level": float(r.level)},
                "fit_min_percent": float(self.fit_min_percent), "validated": self.validated,
                "verdict": self.verdict(), "source": est.source, "columns": dict(est.columns)}


def identify(rec, *, validation, orders=None, na_range=None, nb_range=None, nk_range=None, method="arx",
             fit_min_percent=FIT_MIN_PERCENT, level=LEVEL, max_lag=25) -> Identification:
    """Identify a model from a recording and judge it on its validation part: Chapter 5's chain on one's own data.

    The structure is the one given (``orders``), or chosen by a scan of ARX structures on the validation part's
    one-step loss (:func:`rgo.ident.order_scan`, :func:`rgo.ident.select_structure`, FPE and AIC beside it); the
    model is fitted to the estimation part by least squares (``"arx"``) or as an output-error model (``"oe"``,
    consistent under output noise); the validation part gives the fit in simulation and the residual tests.

    Parameters
    ----------
    rec : Recording
        The recording (:func:`read`).
    validation : float
        The fraction of the samples, at the end, kept for validation.
    orders : tuple of int, optional
        ``(na, nb, nk)``; without it, the ranges are scanned.
    na_range, nb_range, nk_range : iterable of int, optional
        The scan's structures (all three needed without ``orders``).
    method : str
        ``"arx"`` or ``"oe"`` (its F in the model's A, ``na`` its degree).
    fit_min_percent, level : float
        The verdict's thresholds (:data:`FIT_MIN_PERCENT`, :data:`LEVEL`).
    max_lag : int
        Lags of the residual tests.

    Returns
    -------
    Identification
        The model, the parts, the scan, the fit, the residual tests and the verdict.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> u = rng.choice([-1.0, 1.0], 600)
    >>> A, B = [1, -0.7], [0, 0, 0.5]                   # A y = B u + e: an ARX plant with one sample of extra delay
    >>> y = ident.simulate(A, B, u) + ident.simulate(A, [1], 0.05 * rng.standard_normal(600))
    >>> res = identify(from_arrays(u, y, Ts=0.1), validation=0.3, na_range=range(1, 3), nb_range=range(1, 3),
    ...                nk_range=range(1, 4))
    >>> (res.model.na, res.model.nb, res.model.nk), round(res.fit_percent), res.validated
    ((1, 1, 2), 89, True)
    """
    if not isinstance(rec, Recording):
        raise TypeError(f"rec must be a Recording (rgo.recording.read or from_arrays), got {type(rec).__name__}")
    if method not in ("arx", "oe"):
        raise ValueError(f"method must be 'arx' (least squares) or 'oe' (output error), got {method!r}")
    fit_min = checks.real("fit_min_percent", fit_min_percent)
    est, val = rec.split(validation)
    scan = None
    if orders is None:
        if na_range is None or nb_range is None or nk_range is None:
            raise ValueError("orders must be (na, nb, nk), or na_range, nb_range and nk_range all given for a scan")
        ranges = [list(r) for r in (na_range, nb_range, nk_range)]
        if not all(ranges):
            raise ValueError("na_range, nb_range and nk_range must each hold at least one order")
        est.check_structure(*(max(r) for r in ranges))                 # the largest structure scanned
        scan = ident.order_scan(est.u, est.y, val.u, val.y, *ranges, rec.Ts)
        orders = ident.select_structure(scan)
    if not isinstance(orders, (tuple, list)) or len(orders) != 3:
        raise ValueError(f"orders must be (na, nb, nk), got {orders!r}")
    na, nb, nk = (checks.integer(k, v, lo) for k, v, lo in zip(("na", "nb", "nk"), orders, (0, 1, 1)))
    est.check_structure(na, nb, nk)
    model = ident.arx(est.u, est.y, na, nb, nk, rec.Ts) if method == "arx" else \
        ident.oe(est.u, est.y, nb, na, nk, rec.Ts)
    sim, fit = ident.compare(model.A, model.B, val.u, val.y, initial="estimate")
    return Identification(model, est, val, scan, fit, sim,
                          ident.residual_test(model, val.u, val.y, max_lag=max_lag, level=level), fit_min, level)


def identification_figure(res):
    """The identification at a glance: the recording with its two parts, the validation part against the model's
    simulation (MATLAB ``compare``), and the residual correlations with their band (MATLAB ``resid``).

    Parameters
    ----------
    res : Identification
        :func:`identify`'s result.

    Returns
    -------
    matplotlib.figure.Figure
        Four axes: input, output, comparison, correlations.
    """
    import matplotlib.pyplot as plt

    if not isinstance(res, Identification):
        raise TypeError(f"res must be an Identification (rgo.recording.identify), got {type(res).__name__}")
    est, val, m, r = res.estimation, res.validation, res.model, res.residuals
    fig, ax = plt.subplots(4, 1, figsize=(8, 9), constrained_layout=True)  # pragma: no mutate
    for a, key, label in ((ax[0], "u", "input"), (ax[1], "y", "output")):
        a.plot(est.t, getattr(est, key), lw=0.8, label=f"estimation ({est.n} samples)")
        a.plot(val.t, getattr(val, key), lw=0.8, label=f"validation ({val.n} samples)")
        a.set(ylabel=f"{label} {est.columns.get(key, key)} (offset removed)")  # pragma: no mutate
    ax[0].legend(loc="upper right", fontsize=8)  # pragma: no mutate
    ax[0].set_title(f"{est.source}: the recording, Ts = {est.Ts:g} s")  # pragma: no mutate
    ax[2].plot(val.t, val.y, "k", lw=0.8, label="measured (validation part)")
    ax[2].plot(val.t, res.simulated, "C3--", lw=0.8,
               label=f"{m.method.upper()}({m.na}, {m.nb}, {m.nk}) simulated (initial state estimated): fit {res.fit_percent:.1f} %")
    ax[2].set(xlabel="t [s]", ylabel="output")  # pragma: no mutate
    ax[2].legend(loc="upper right", fontsize=8)  # pragma: no mutate
    ax[3].stem(r.lags, r.autocorr, linefmt="C0-", markerfmt="C0.", basefmt=" ",
               label=f"residual autocorrelation (Ljung-Box p = {r.whiteness_p:.2g})")
    ax[3].stem(r.cross_lags + 0.3, r.crosscorr, linefmt="C1-", markerfmt="C1.", basefmt=" ",
               label=f"residual-input cross-correlation (p = {r.independence_p:.2g})")
    ax[3].axhspan(-r.band, r.band, color="0.85", label=f"{100 * r.level:g} % band")
    ax[3].set(xlabel="lag [samples]", ylabel="correlation")  # pragma: no mutate
    ax[3].legend(loc="upper right", fontsize=8)  # pragma: no mutate
    return fig


def replay(K, ref, u_limit=None) -> dict:
    """The loop of a controller on its own design plant, through the port of Appendix A's loop, beside the
    controller's closed loop B T / P computed from its polynomials.

    Parameters
    ----------
    K : rgo.rst.Controller
        A design with integral action and a constant T (Appendix A's loop adds the integrator and multiplies the
        reference by h = G(1)).
    ref : array_like
        The reference, per sample.
    u_limit : float, optional
        The loop's clamp on u (none by default: a linear replay).

    Returns
    -------
    dict
        ``t``, ``r``, ``y``, ``u`` of the replay, ``linear`` (B T / P applied to r) and ``difference``, the largest
        gap between the replay's output and it.

    Examples
    --------
    >>> from rgo import rst
    >>> K = rst.rst_design(([1, -0.9], [0, 0.5]), [0.5, 0.4], integral=True, Ts=0.1)
    >>> bool(replay(K, np.ones(30))["difference"] < 1e-12)
    True
    """
    from scipy.signal import lfilter

    from . import rst, sim
    if not isinstance(K, rst.Controller):
        raise TypeError(f"K must be an rgo.rst.Controller, got {type(K).__name__}")
    if not K.integral or np.any(K.T[1:]) or not np.isclose(K.T[0], np.sum(K.G)):
        raise ValueError("K must hold an integrator and T = S(1) (reference='gain'): Appendix A's loop is that loop")
    ref = checks.array("ref", ref, min_size=2)
    limit = np.finfo(float).max if u_limit is None else checks.positive("u_limit", u_limit)
    r = sim.realtime_loop(sim.ARXPlant(K.A, K.B), K.F, K.G, ref, u_limit=limit, adc_bits=None, dac_bits=None,
                          Ts=K.Ts)
    linear = lfilter(np.convolve(K.B, K.T), K.characteristic(), ref)
    return {"t": r.t, "r": ref, "y": r.y, "u": r.u, "linear": linear,
            "difference": float(np.max(np.abs(r.y - linear)))}
