"""The rules of the notebooks' parameters: the checks a value must pass, and which rule each parameter follows.

:data:`RULES` holds only the rules (a seed is an integer, a root lies inside the unit circle, a list must arrive as a
list); a parameter's name, order, default and source are its notebook's parameters cell's
(:func:`rgo.workbook.notebook.spec` puts the two together). Each check raises :class:`ParameterError` naming the
parameter, the value and what is allowed.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from pathlib import Path


class ParameterError(ValueError):
    """A notebook parameter is unknown or has a value the notebook cannot run with.

    In a Jupyter kernel it shows as its one-line message, not as a traceback through ``rgo``: the message says
    everything (IPython's ``_render_traceback_`` hook).
    """

    def _render_traceback_(self):
        return [f"\x1b[0;31mParameterError\x1b[0m: {self}"]

# ---------------------------------------------------------------------------------------------- the checks
def _fail(name, value, allowed):
    shown = repr(value)
    if len(shown) > 120:
        shown = shown[:117] + "..."
    raise ParameterError(f"parameter {name!r} = {shown}: {allowed}")


def _real(name, value, what="a real number"):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        if isinstance(value, str):
            _fail(name, value, f"must be {what}, got a string (papermill -p passes numbers as numbers; "
                               f"quote nothing, or pass it with -y)")
        _fail(name, value, f"must be {what}, got {type(value).__name__}")
    value = float(value)
    if not math.isfinite(value):
        _fail(name, value, f"must be {what}, finite")
    return value


def _as_list(name, value, what):
    if isinstance(value, str):
        _fail(name, value, f"must be a list ({what}), but arrived as a string: pass lists with -y, "
                           f"e.g. -y \"{name.split('[')[0]}: [...]\" (papermill's -p hands lists over as text)")
    if isinstance(value, tuple):
        value = list(value)
    if not isinstance(value, list):
        _fail(name, value, f"must be a list ({what}), got {type(value).__name__}")
    return value


@dataclass(frozen=True)
class Check:
    """Base of the parameter checks: ``check(name, value)`` returns the value, converted, or raises."""

    def check(self, name, value):  # pragma: no cover - overridden
        """Return ``value`` checked and converted, or raise :class:`ParameterError` naming ``name``."""
        raise NotImplementedError

    def describe(self) -> str:  # pragma: no cover - overridden
        """What the check allows, in words."""
        raise NotImplementedError


@dataclass(frozen=True)
class Text(Check):
    """A non-empty string (a folder, a name).

    Parameters
    ----------
    what : str
        What the string is, for messages.

    Examples
    --------
    >>> Text().check("output_dir", "../build")
    '../build'
    >>> Text().check("output_dir", "")
    Traceback (most recent call last):
    ...
    rgo.workbook.rules.ParameterError: parameter 'output_dir' = '': must be a non-empty string (a folder)
    """

    what: str = "a folder"
    empty: bool = False

    def check(self, name, value):
        """Return the string, or raise :class:`ParameterError`."""
        if not isinstance(value, (str, Path)) or not (self.empty or str(value).strip()):
            _fail(name, value, f"must be a {'' if self.empty else 'non-empty '}string ({self.what})")
        return str(value)

    def describe(self):
        """What the check allows."""
        return f"a {'' if self.empty else 'non-empty '}string ({self.what})"


@dataclass(frozen=True)
class Flag(Check):
    """True or False.

    Examples
    --------
    >>> Flag().check("strict", True)
    True
    >>> Flag().check("strict", "yes")
    Traceback (most recent call last):
    ...
    rgo.workbook.rules.ParameterError: parameter 'strict' = 'yes': must be True or False, got a string (pass -p strict True)
    """

    def check(self, name, value):
        """Return the flag, or raise :class:`ParameterError`."""
        if isinstance(value, str):
            _fail(name, value, f"must be True or False, got a string (pass -p {name} True)")
        if not isinstance(value, bool):
            _fail(name, value, f"must be True or False, got {type(value).__name__}")
        return value

    def describe(self):
        """What the check allows."""
        return "True or False"


@dataclass(frozen=True)
class Integer(Check):
    """An integer in ``[low, high]`` (a whole-valued float such as 5.0 is accepted as 5).

    Parameters
    ----------
    low, high : int, optional
        The bounds, inclusive (None: unbounded).
    what : str
        What the number is, for messages.

    Examples
    --------
    >>> Integer(0, 7, "the Youla order").check("max_np", 3)
    3
    >>> Integer(0, 7, "the Youla order").check("max_np", 9)
    Traceback (most recent call last):
    ...
    rgo.workbook.rules.ParameterError: parameter 'max_np' = 9: must be an integer from 0 to 7 (the Youla order)
    >>> Integer(0, None, "a seed").check("seed", 2.5)
    Traceback (most recent call last):
    ...
    rgo.workbook.rules.ParameterError: parameter 'seed' = 2.5: must be an integer of at least 0 (a seed), not a fraction
    """

    low: int | None = None
    high: int | None = None
    what: str = ""

    def describe(self):
        """What the check allows."""
        if self.low is not None and self.high is not None:
            rng = f"from {self.low} to {self.high}"
        elif self.low is not None:
            rng = f"of at least {self.low}"
        elif self.high is not None:
            rng = f"of at most {self.high}"
        else:
            rng = ""
        return " ".join(p for p in ("an integer", rng, f"({self.what})" if self.what else "") if p)

    def check(self, name, value):
        """Return the integer, or raise :class:`ParameterError`."""
        allowed = f"must be {self.describe()}"
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            extra = ", got a string" if isinstance(value, str) else f", got {type(value).__name__}"
            _fail(name, value, allowed + extra)
        if not math.isfinite(float(value)) or float(value) != int(value):
            _fail(name, value, allowed + ", not a fraction")
        v = int(value)
        if (self.low is not None and v < self.low) or (self.high is not None and v > self.high):
            _fail(name, value, allowed)
        return v


@dataclass(frozen=True)
class Real(Check):
    """A finite real number in an interval; ``open_low``/``open_high`` exclude the ends.

    Parameters
    ----------
    low, high : float, optional
        The bounds (None: unbounded).
    what : str
        What the number is, for messages.
    open_low, open_high : bool
        Exclude the lower / upper bound.
    unit : str
        The unit, for messages.

    Examples
    --------
    >>> Real(0, 1, "a confidence level", open_low=True, open_high=True).check("confidence_level", 0.99)
    0.99
    >>> Real(0, None, "a duration", open_low=True, unit="s").check("duration_s", -1)
    Traceback (most recent call last):
    ...
    rgo.workbook.rules.ParameterError: parameter 'duration_s' = -1: must be a number above 0 s (a duration)
    """

    low: float | None = None
    high: float | None = None
    what: str = ""
    open_low: bool = False
    open_high: bool = False
    unit: str = ""

    def describe(self):
        """What the check allows."""
        u = f" {self.unit}" if self.unit else ""
        lo = None if self.low is None else (f"above {self.low:g}{u}" if self.open_low else f"at least {self.low:g}{u}")
        hi = None if self.high is None else (f"below {self.high:g}{u}" if self.open_high else f"at most {self.high:g}{u}")
        if lo and hi and self.open_low and self.open_high:
            rng = f"strictly between {self.low:g} and {self.high:g}{u}"
        else:
            rng = " and ".join(p for p in (lo, hi) if p)
        return " ".join(p for p in ("a number", rng, f"({self.what})" if self.what else "") if p)

    def check(self, name, value):
        """Return the number as a float, or raise :class:`ParameterError`."""
        v = _real(name, value, self.describe())
        bad = (self.low is not None and (v < self.low or (self.open_low and v == self.low))) or \
              (self.high is not None and (v > self.high or (self.open_high and v == self.high)))
        if bad:
            _fail(name, value, f"must be {self.describe()}")
        return v


@dataclass(frozen=True)
class Sequence(Check):
    """A list of ``min_len`` to ``max_len`` items, each checked by ``item`` (named ``name[i]`` in errors).

    Parameters
    ----------
    item : Check
        The check of each item.
    min_len, max_len : int
        How many items are allowed (max None: no limit).
    what : str
        What the list is, for messages.
    increasing : bool
        Require strictly increasing items.

    Examples
    --------
    >>> Sequence(Real(0, None, open_low=True), 1, 4, "frequencies").check("frequencies_Hz", [0.1, 0.2])
    [0.1, 0.2]
    >>> Sequence(Real(0, None, open_low=True), 1, 4, "frequencies").check("frequencies_Hz", "[0.1, 0.2]")
    Traceback (most recent call last):
    ...
    rgo.workbook.rules.ParameterError: parameter 'frequencies_Hz' = '[0.1, 0.2]': must be a list (frequencies), but arrived as a string: pass lists with -y, e.g. -y "frequencies_Hz: [...]" (papermill's -p hands lists over as text)
    """

    item: Check = None
    min_len: int = 1
    max_len: int | None = None
    what: str = ""
    increasing: bool = False

    def describe(self):
        """What the check allows."""
        n = f"{self.min_len} to {self.max_len}" if self.max_len is not None else f"at least {self.min_len}"
        order = ", in increasing order" if self.increasing else ""
        return f"a list of {n} items ({self.what}{order}), each {self.item.describe()}"

    def check(self, name, value):
        """Return the list with every item checked, or raise :class:`ParameterError`."""
        value = _as_list(name, value, self.what)
        if len(value) < self.min_len or (self.max_len is not None and len(value) > self.max_len):
            _fail(name, value, f"must be {self.describe()}; got {len(value)} items")
        out = [self.item.check(f"{name}[{i}]", v) for i, v in enumerate(value)]
        if self.increasing and any(b <= a for a, b in zip(out, out[1:])):
            _fail(name, value, f"must be {self.describe()}")
        return out


@dataclass(frozen=True)
class Pair(Check):
    """Two numbers, ``[first, second]``, each checked by its own check.

    Parameters
    ----------
    first, second : Check
        The checks of the two numbers.
    what : str
        What the pair is, for messages.

    Examples
    --------
    >>> Pair(Real(0, None, open_low=True), Real(0, None, open_low=True), "[Kp, Ki]").check("trials[0]", [12, 20000])
    [12.0, 20000.0]
    """

    first: Check = None
    second: Check = None
    what: str = "a pair"

    def describe(self):
        """What the check allows."""
        return f"{self.what}: [{self.first.describe()}, {self.second.describe()}]"

    def check(self, name, value):
        """Return the pair as a list of two, or raise :class:`ParameterError`."""
        value = _as_list(name, value, self.what)
        if len(value) != 2:
            _fail(name, value, f"must be {self.what}, two numbers; got {len(value)}")
        return [self.first.check(f"{name}[0]", value[0]), self.second.check(f"{name}[1]", value[1])]


@dataclass(frozen=True)
class Roots(Check):
    """Closed-loop roots in z: a list of ``[re, im]`` pairs (or plain real numbers), returned as complex numbers.

    Every root must lie in the open unit disc, every complex root must come with
    its conjugate, and their number must suit the design's degree.

    Parameters
    ----------
    min_count, max_count : int
        How many roots are allowed (max None: no limit).
    what : str
        What fixes the count, for messages.

    Examples
    --------
    >>> Roots(1, 9).check("closed_loop_roots", [[0.9, 0], [0.6, 0.5], [0.6, -0.5]])
    [(0.9+0j), (0.6+0.5j), (0.6-0.5j)]
    >>> Roots(1, 9).check("closed_loop_roots", [[1.2, 0], [0.5, 0]])
    Traceback (most recent call last):
    ...
    rgo.workbook.rules.ParameterError: parameter 'closed_loop_roots' = [[1.2, 0], [0.5, 0]]: root 0 = 1.2 has |z| = 1.2, outside the open unit disc; every closed-loop root must satisfy |z| < 1 (inside the unit circle) for a stable loop
    >>> Roots(1, 9).check("closed_loop_roots", [[0.6, 0.5]])
    Traceback (most recent call last):
    ...
    rgo.workbook.rules.ParameterError: parameter 'closed_loop_roots' = [[0.6, 0.5]]: root 0 = 0.6+0.5j has no conjugate 0.6-0.5j in the list; complex roots must come in conjugate pairs (a real T)
    """

    min_count: int = 1
    max_count: int | None = None
    what: str = "the design's degree"

    def describe(self):
        """What the check allows."""
        n = f"{self.min_count} to {self.max_count}" if self.max_count is not None else f"at least {self.min_count}"
        return (f"a list of {n} roots ({self.what}) as [re, im] pairs, each with |z| < 1, complex ones in "
                "conjugate pairs")

    def check(self, name, value):
        """Return the roots as a list of complex numbers, or raise :class:`ParameterError`."""
        value = _as_list(name, value, "closed-loop roots as [re, im] pairs")
        if len(value) < self.min_count or (self.max_count is not None and len(value) > self.max_count):
            many = "too few" if len(value) < self.min_count else "too many"
            _fail(name, value, f"{many} roots ({len(value)}): must be {self.describe()}")
        roots = []
        for i, r in enumerate(value):
            if isinstance(r, (list, tuple)):
                if len(r) != 2:
                    _fail(name, value, f"root {i} = {r!r} must be an [re, im] pair (two numbers)")
                re_, im_ = _real(f"{name}[{i}][0]", r[0]), _real(f"{name}[{i}][1]", r[1])
            else:
                re_, im_ = _real(f"{name}[{i}]", r, "a real root or an [re, im] pair"), 0.0
            roots.append(complex(re_, im_))
        for i, z in enumerate(roots):
            if abs(z) >= 1:
                _fail(name, value, f"root {i} = {_show(z)} has |z| = {abs(z):.4g}, outside the open unit disc; every "
                                   "closed-loop root must satisfy |z| < 1 (inside the unit circle) for a stable loop")
        unmatched = [z for z in roots if z.imag != 0]
        for z in list(unmatched):
            if z not in unmatched:
                continue
            unmatched.remove(z)
            partner = next((w for w in unmatched if abs(w - z.conjugate()) <= 1e-9 * max(1.0, abs(z))), None)
            if partner is None:
                i = roots.index(z)
                _fail(name, value, f"root {i} = {_show(z)} has no conjugate {_show(z.conjugate())} in the list; complex "
                                   "roots must come in conjugate pairs (a real T)")
            unmatched.remove(partner)
        return roots


@dataclass(frozen=True)
class OneOf(Check):
    """One of a few allowed values (integers or words), compared exactly.

    Parameters
    ----------
    options : tuple
        The allowed values.
    what : str
        What the value chooses, for messages.

    Examples
    --------
    >>> OneOf((1, 2, 3, 4, 5, "own"), "a model of Table 5.3 or 'own'").check("model", "own")
    'own'
    >>> OneOf((1, 2, 3, 4, 5, "own"), "a model of Table 5.3 or 'own'").check("model", 6)
    Traceback (most recent call last):
    ...
    rgo.workbook.rules.ParameterError: parameter 'model' = 6: must be one of 1, 2, 3, 4, 5, 'own' (a model of Table 5.3 or 'own')
    """

    options: tuple = ()
    what: str = ""

    def describe(self):
        """What the check allows."""
        return f"one of {', '.join(map(repr, self.options))}" + (f" ({self.what})" if self.what else "")

    def check(self, name, value):
        """Return the value, or raise :class:`ParameterError`."""
        for o in self.options:
            if type(o) is type(value) or (isinstance(o, int) and isinstance(value, numbers.Integral)
                                          and not isinstance(value, bool)):
                if value == o:
                    return o
        _fail(name, value, f"must be {self.describe()}")


@dataclass(frozen=True)
class Coefficients(Check):
    """Polynomial coefficients in ascending powers of z^-1: a list of 2 to ``max_len`` finite numbers, optionally
    monic (first coefficient 1) or strictly proper (first coefficient 0, and not all zero).

    Parameters
    ----------
    what : str
        What the polynomial is, for messages.
    monic, strictly_proper : bool
        The rule on the first coefficient.
    max_len : int
        The longest list allowed.

    Examples
    --------
    >>> Coefficients("the plant's B", strictly_proper=True).check("plant_B", [0, 1, 0.5])
    [0.0, 1.0, 0.5]
    >>> Coefficients("the plant's B", strictly_proper=True).check("plant_B", [1, 0.5])
    Traceback (most recent call last):
    ...
    rgo.workbook.rules.ParameterError: parameter 'plant_B' = [1, 0.5]: must start with 0 (the plant's B, strictly proper: at least one sample of delay)
    """

    what: str = ""
    monic: bool = False
    strictly_proper: bool = False
    max_len: int = 9

    def describe(self):
        """What the check allows."""
        rule = ", monic (first coefficient 1)" if self.monic else \
            ", strictly proper (first coefficient 0)" if self.strictly_proper else ""
        return f"a list of 2 to {self.max_len} coefficients in ascending powers of z^-1 ({self.what}{rule})"

    def check(self, name, value):
        """Return the coefficients as floats, or raise :class:`ParameterError`."""
        value = _as_list(name, value, f"coefficients of {self.what}")
        if not 2 <= len(value) <= self.max_len:
            _fail(name, value, f"must be {self.describe()}; got {len(value)} coefficients")
        out = [_real(f"{name}[{i}]", v) for i, v in enumerate(value)]
        if self.monic and out[0] != 1:
            _fail(name, value, f"must start with 1 ({self.what}, monic)")
        if self.strictly_proper and out[0] != 0:
            _fail(name, value, f"must start with 0 ({self.what}, strictly proper: at least one sample of delay)")
        if not any(out[1:]):
            _fail(name, value, f"must have a non-zero coefficient after the first ({self.what})")
        return out


def _show(z: complex) -> str:
    return f"{z.real:g}" if z.imag == 0 else f"{z.real:g}{z.imag:+g}j"

@dataclass(frozen=True)
class Rule:
    """What a notebook parameter's value must be: its check, and whether it changes results.

    A rule holds no name and no default: those are the notebook's parameters cell's (:func:`rgo.workbook.notebook.spec`).

    Parameters
    ----------
    check : Check
        The rule a value must follow.
    results : bool
        Whether the value changes results (a setting such as ``output_dir`` changes where a run writes, not what
        it computes, and does not make a variant run).
    """

    check: Check
    #: False for a setting that changes how a run reports, not what it computes (``output_dir``):
    #: changing it does not make a variant run.
    results: bool = True

#: every notebook's first parameter: where it writes
OUTPUT_DIR = Rule(Text(), results=False)
_MAX_NP = 10
_MAX_ROOTS = 9      # deg T <= deg(A (1 - z^-1)) + deg B - 1 = 5 + 5 - 1 for the Table 5.3 models (na = nb = 4, nk = 2)
_SEED = Rule(Integer(0, 2 ** 32 - 1, "a random seed"))
_POS_V = dict(open_low=True, unit="V")

#: The rules of the notebooks' parameters: notebook -> parameter -> :class:`Rule`. Only the rules: each parameter's
#: name, order, default and source are its notebook's parameters cell's (read by :func:`rgo.workbook.notebook.spec`); ``output_dir``, every
#: notebook's, follows :data:`OUTPUT_DIR`, so a notebook with no other parameter has no entry.
RULES = {
    "04b_pi_gains": {
        "trials": Rule(Sequence(Pair(Real(0, None, "Kp", open_low=True), Real(0, None, "Ki", open_low=True, unit="1/s"),
                                     "[Kp, Ki]"), 1, 12, "the PI gains tried")),
        "contour_points": Rule(Integer(3, 101, "grid points per axis of the misfit contour")),
    },
    "04c_leg_pendulum": {
        "fit_window_s": Rule(Real(2, 15, "the part of the 15 s swing recording fitted, at least one 1.65 s period",
                                  unit="s")),
        "release_angles_deg": Rule(Sequence(Real(0, 90, "a release angle", open_low=True, unit="deg"), 2, 20,
                                            "release angles", increasing=True)),
    },
    "05a_bench_identification": {
        "confidence_level": Rule(Real(0, 1, "the residual tests' confidence level", open_low=True, open_high=True)),
        "max_lag": Rule(Integer(1, 100, "lags of the residual correlations, of 600 samples")),
    },
    "05b_orthosis_identification": {
        "seed": _SEED,
        "rounding_draws": Rule(Integer(10, 10 ** 6, "Monte Carlo draws of the rounding study")),
        "confidence_level": Rule(Real(0, 1, "the residual tests' confidence level", open_low=True, open_high=True)),
        "sampling_repeats": Rule(Integer(1, 50, "repeats of the §5.1.2 sampling study")),
    },
    "06_pole_placement": {
        "closed_loop_roots": Rule(Roots(1, _MAX_ROOTS, f"deg T <= {_MAX_ROOTS} for model 1 with an integrator")),
        "max_np": Rule(Integer(0, _MAX_NP, "the largest Youla order n_p designed")),
    },
    "07a_robustness": {
        "seed": _SEED,
        "monte_carlo_plants": Rule(Integer(1, 10 ** 6, "plants drawn per covariance scale")),
        "covariance_scales": Rule(Sequence(Real(0, 1000, "a factor on the standard errors", open_low=True), 1, 8,
                                           "factors on the standard errors")),
        "quantisation_noise_V": Rule(Real(0, 10, "a noise amplitude", open_low=True, unit="V")),
    },
    "07b_closed_loop_replay": {
        "seed": _SEED,
        "duration_s": Rule(Real(5, 3600, "the length of each replay", unit="s")),
        "sine_amplitude_V": Rule(Real(0, 10, "an amplitude within the +-10 V converters", **_POS_V)),
        "square_amplitude_V": Rule(Real(0, 10, "an amplitude within the +-10 V converters", **_POS_V)),
        "coulomb_V": Rule(Real(0, 10, "a friction level", unit="V")),
        "stiction_V": Rule(Real(0, 10, "a friction level", unit="V")),
        "noise_V": Rule(Real(0, 1, "a noise level", unit="V")),
        "frequencies_Hz": Rule(Sequence(Real(0, 12.5, "a reference frequency below Nyquist", open_low=True,
                                             open_high=True, unit="Hz"), 1, 4,
                                        "reference frequencies, one figure each of Figs 7.11-7.18")),
    },
    "08_your_recording": {
        "recording": Rule(Text("a CSV file: one header line, comma-separated numbers")),
        "columns": Rule(Sequence(Text("a column's name"), 2, 2, "[input column, output column]")),
        "t_column": Rule(Text("the time column's name, or '' where Ts is given", empty=True)),
        "Ts": Rule(Real(0, None, "the sampling time, used where t_column is ''", open_low=True, unit="s")),
        "detrend": Rule(OneOf(("mean", "linear", "none"), "what is removed from u and y")),
        "validation": Rule(Real(0, 1, "the fraction kept for validation, at the end", open_low=True,
                                open_high=True)),
        "orders": Rule(Sequence(Integer(0, 50, "an order"), 0, 3, "[na, nb, nk], or [] for the scan")),
        "scan": Rule(Sequence(Pair(Integer(0, 50, "the least order"), Integer(0, 50, "the largest order"),
                                   "[least, largest]"), 3, 3, "the na, nb and nk ranges scanned")),
        "method": Rule(OneOf(("arx", "oe"), "least-squares ARX or output error")),
        "roots": Rule(Roots(1, None, "the closed-loop roots placed, at most what the identified plant takes")),
        "keep_plant_poles": Rule(Flag()),
        "integral": Rule(Flag()),
        "monte_carlo_plants": Rule(Integer(1, 10 ** 6, "plants drawn from the model's covariance")),
        "seed": _SEED,
    },
    "exercises/06d_explorer": {
        "poles": Rule(Roots(1, _MAX_ROOTS, f"deg T <= {_MAX_ROOTS} for the Table 5.3 models with an integrator")),
        "n_p": Rule(Integer(-1, _MAX_NP, "the Youla order, -1 for the minimal order")),
        "model": Rule(OneOf((1, 2, 3, 4, 5, "own"), "a model of Table 5.3, or 'own' for plant_A, plant_B, plant_Ts")),
        "plant_A": Rule(Coefficients("your plant's A", monic=True)),
        "plant_B": Rule(Coefficients("your plant's B", strictly_proper=True)),
        "plant_Ts": Rule(Real(0, 10, "your plant's sampling time", open_low=True, unit="s")),
        "live": Rule(Flag(), results=False),
    },
}
