"""Helpers for the notebooks themselves: their parameters, checked up front, and the kind of run.

Every notebook calls :func:`start` in the cell right after its ``parameters``
cell::

    run = rgo.workbook.notebook.start("06_pole_placement", globals())
    output_dir = run.output_dir
    L = run.ledger(chapter=6)

:func:`start` does three things, in one place for every notebook:

1. it refuses a parameter the notebook does not declare (papermill only warns
   about one, so ``-p sed 3`` would silently run with the default seed), by
   reading the kernel's input history for the cell papermill injected;
2. it checks every parameter against its rule (:data:`RULES`; the names, defaults and sources are the
   parameters cell's own, :func:`spec`)
   and raises :class:`ParameterError` naming the parameter, the value and what
   is allowed (a root outside the unit disc, a list that arrived as a string,
   a count that is not an integer...);
3. it compares the values with the defaults, which are the thesis's values (or
   the workbook's own choice where the thesis has none, e.g. a seed).  With the
   defaults the run is a **thesis run**: every claim is enforced.  With any
   other value it is a **variant run**: the notebook runs to the end with the
   reader's numbers, its ledger reports every comparison with the thesis but
   enforces none (:class:`rgo.workbook.ledger.Ledger` with ``variant``), and its outputs
   never go to the thesis build: a variant run left on the default
   ``output_dir`` writes to ``<output_dir>/variants/<notebook>/`` instead.
"""

from __future__ import annotations

import ast
import difflib
import json
import math
import numbers
import sys
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from .. import data as _data

#: Where a notebook run in the reader's browser (the live book, Pyodide) writes when left on its default output
#: folder: the page's in-memory file system, gone when the page closes (the drive JupyterLite keeps is slow to
#: write to, and nothing there needs keeping).
BROWSER_BUILD = "/tmp/rgo-build"


class ParameterError(ValueError):
    """A notebook parameter is unknown or has a value the notebook cannot run with.

    In a Jupyter kernel it shows as its one-line message, not as a traceback through ``rgo``: the message says
    everything (IPython's ``_render_traceback_`` hook).
    """

    def _render_traceback_(self):
        return [f"\x1b[0;31mParameterError\x1b[0m: {self}"]


# ---------------------------------------------------------------------------------------------- reading the cells
def assigned_names(source: str) -> list[str]:
    """Return the names assigned at top level in a cell's source, in order.

    Parameters
    ----------
    source : str
        The cell's code.

    Returns
    -------
    list of str
        The names, first assignment first.

    Examples
    --------
    >>> assigned_names("output_dir = '../build'\\nseed = 1")
    ['output_dir', 'seed']
    """
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return []
    names = []
    for node in tree.body:
        targets = node.targets if isinstance(node, ast.Assign) else \
            [node.target] if isinstance(node, (ast.AnnAssign, ast.AugAssign)) else []
        for t in targets:
            for n in ast.walk(t):
                if isinstance(n, ast.Name) and n.id not in names:
                    names.append(n.id)
    return names


def check_names(declared, given) -> None:
    """Raise :class:`ParameterError` if ``given`` holds a name not in ``declared``.

    Parameters
    ----------
    declared : iterable of str
        The names the notebook's parameters cell assigns.
    given : iterable of str
        The names papermill injected.

    Examples
    --------
    >>> check_names(["output_dir", "seed"], ["seed"])
    >>> check_names(["output_dir", "seed"], ["sed"])
    Traceback (most recent call last):
    ...
    rgo.workbook.notebook.ParameterError: unknown notebook parameter 'sed' (did you mean 'seed'?); this notebook's parameters are: output_dir, seed
    """
    declared = list(declared)
    for name in given:
        if name not in declared:
            close = difflib.get_close_matches(name, declared, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ParameterError(f"unknown notebook parameter {name!r}{hint}; "
                                 f"this notebook's parameters are: {', '.join(declared)}")


def _parameters_cell(history):
    """The source of the parameters cell among the cells run before the current one (the last of ``history``):
    the latest that assigns ``output_dir``, the first parameter of every notebook; None if none has run."""
    for src in reversed(history[:-1]):
        if "output_dir" in assigned_names(src):
            return src
    return None


def _literal_values(source):
    """The parameters cell's values, read from its source (every value there is a literal)."""
    values = {}
    for node in ast.parse(source).body:
        if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
            try:
                values[node.targets[0].id] = ast.literal_eval(node.value)
            except ValueError:
                raise ParameterError(f"parameter {node.targets[0].id!r}: the parameters cell holds values only "
                                     f"(numbers, strings, lists), got {ast.unparse(node.value)!r}") from None
    return values


def check_parameters(shell=None, name=None) -> dict:
    """Refuse parameters that the notebook's ``parameters`` cell, or the notebook, does not declare.

    :func:`start` calls it. Under papermill, a parameter papermill injected that the parameters cell does not
    assign is refused. In JupyterLab (no injected cell), when ``name`` is given, the parameters cell last run
    must assign exactly the notebook's parameters (a misspelt name is refused with a "did you mean" hint, a
    missing one by name), and its values are read from that cell, so a value an earlier run left in the kernel is
    never used in place of the cell's.

    Parameters
    ----------
    shell : IPython.core.interactiveshell.InteractiveShell, optional
        The kernel's shell (default: the running one).
    name : str, optional
        The notebook (one of :func:`notebooks`), for the check in JupyterLab.

    Returns
    -------
    dict
        Under papermill, the names it injected -> None; in JupyterLab, the parameters cell's values; outside a
        kernel, empty.

    Examples
    --------
    >>> class Shell:                         # a kernel whose parameters cell was run, then this one
    ...     user_ns = {"In": ["", "output_dir = '../build'\\nclosed_loop_roots = [[0.5, 0]]\\nmax_n_p = 3",
    ...                       "run = rgo.workbook.notebook.start(...)"]}
    >>> check_parameters(Shell(), "06_pole_placement")
    Traceback (most recent call last):
    ...
    rgo.workbook.notebook.ParameterError: unknown notebook parameter 'max_n_p' (did you mean 'max_np'?); this notebook's parameters are: output_dir, closed_loop_roots, max_np
    """
    if shell is None:
        try:
            from IPython import get_ipython
        except ImportError:  # a plain script: nothing was injected
            return {}
        shell = get_ipython()
    if shell is None:
        return {}
    history = list(shell.user_ns.get("In", []))
    injected = [i for i, src in enumerate(history) if src.lstrip().startswith("# Parameters")]
    if injected:
        i = injected[-1]
        given = assigned_names(history[i])
        declared = assigned_names(history[i - 1]) if i > 0 else []
        check_names(declared, given)
        return dict.fromkeys(given)
    if name is None or name not in shipped():
        return {}
    cell = _parameters_cell(history)
    if cell is None:
        raise ParameterError("no parameters cell has run in this kernel: run the notebook from its first cell "
                             "(Run All), or run its parameters cell before this one")
    declared = list(spec(name))
    assigned = assigned_names(cell)
    check_names(declared, assigned)
    missing = [k for k in declared if k not in assigned]
    if missing:
        raise ParameterError(f"parameter(s) {', '.join(repr(k) for k in missing)} missing from the parameters cell: "
                             f"put them back (their defaults: "
                             + ", ".join(f"{k} = {spec(name)[k].default!r}" for k in missing)
                             + "); a value left in the kernel from an earlier run is not used")
    return _literal_values(cell)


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
    rgo.workbook.notebook.ParameterError: parameter 'output_dir' = '': must be a non-empty string (a folder)
    """

    what: str = "a folder"

    def check(self, name, value):
        """Return the string, or raise :class:`ParameterError`."""
        if not isinstance(value, (str, Path)) or not str(value).strip():
            _fail(name, value, f"must be a non-empty string ({self.what})")
        return str(value)

    def describe(self):
        """What the check allows."""
        return f"a non-empty string ({self.what})"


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
    rgo.workbook.notebook.ParameterError: parameter 'strict' = 'yes': must be True or False, got a string (pass -p strict True)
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
    rgo.workbook.notebook.ParameterError: parameter 'max_np' = 9: must be an integer from 0 to 7 (the Youla order)
    >>> Integer(0, None, "a seed").check("seed", 2.5)
    Traceback (most recent call last):
    ...
    rgo.workbook.notebook.ParameterError: parameter 'seed' = 2.5: must be an integer of at least 0 (a seed), not a fraction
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
    rgo.workbook.notebook.ParameterError: parameter 'duration_s' = -1: must be a number above 0 s (a duration)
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
    rgo.workbook.notebook.ParameterError: parameter 'frequencies_Hz' = '[0.1, 0.2]': must be a list (frequencies), but arrived as a string: pass lists with -y, e.g. -y "frequencies_Hz: [...]" (papermill's -p hands lists over as text)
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
    rgo.workbook.notebook.ParameterError: parameter 'closed_loop_roots' = [[1.2, 0], [0.5, 0]]: root 0 = 1.2 has |z| = 1.2, outside the open unit disc; every closed-loop root must satisfy |z| < 1 (inside the unit circle) for a stable loop
    >>> Roots(1, 9).check("closed_loop_roots", [[0.6, 0.5]])
    Traceback (most recent call last):
    ...
    rgo.workbook.notebook.ParameterError: parameter 'closed_loop_roots' = [[0.6, 0.5]]: root 0 = 0.6+0.5j has no conjugate 0.6-0.5j in the list; complex roots must come in conjugate pairs (a real T)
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
    rgo.workbook.notebook.ParameterError: parameter 'model' = 6: must be one of 1, 2, 3, 4, 5, 'own' (a model of Table 5.3 or 'own')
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
    rgo.workbook.notebook.ParameterError: parameter 'plant_B' = [1, 0.5]: must start with 0 (the plant's B, strictly proper: at least one sample of delay)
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


# ---------------------------------------------------------------------------------------------- the notebooks' parameters
@dataclass(frozen=True)
class Rule:
    """What a notebook parameter's value must be: its check, and whether it changes results.

    A rule holds no name and no default: those are the notebook's parameters cell's (:func:`spec`).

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


@dataclass(frozen=True)
class Parameter:
    """One notebook parameter as a run checks it: its rule, and its default and source from the parameters cell.

    Parameters
    ----------
    check : Check
        The rule a value must follow (from :data:`RULES`).
    default : object
        The value in the notebook's parameters cell (the thesis's value where it has one).
    source : str
        Where the default comes from: the cell's comment on its line (the thesis's section, or the workbook's
        choice).
    results : bool
        Whether the value changes results (from :data:`RULES`).
    """

    check: Check
    default: object
    source: str = "the workbook's choice"
    results: bool = True


#: every notebook's first parameter: where it writes
OUTPUT_DIR = Rule(Text(), results=False)
_MAX_NP = 10
_MAX_ROOTS = 9      # deg T <= deg(A (1 - z^-1)) + deg B - 1 = 5 + 5 - 1 for the Table 5.3 models (na = nb = 4, nk = 2)
_SEED = Rule(Integer(0, 2 ** 32 - 1, "a random seed"))
_POS_V = dict(open_low=True, unit="V")

#: The rules of the notebooks' parameters: notebook -> parameter -> :class:`Rule`. Only the rules: each parameter's
#: name, order, default and source are its notebook's parameters cell's (read by :func:`spec`); ``output_dir``, every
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

#: The notebooks' parameters cells as the workbook ships them: notebook -> ``[{"name", "default", "source"}]``, in
#: the cell's order, written by ``python -m rgo parameters`` (``make sync``) from the cells with papermill's
#: ``inspect_notebook``. A run compares its values with these, not with the notebook file it runs from: a reader's
#: edit of the parameters cell, saved by JupyterLab's autosave (or kept in the live book's browser drive), must
#: make a variant run, not move the thesis's defaults. ``make test`` checks that it matches the cells.
PARAMETERS_FILE = Path(__file__).with_name("parameters.json")


def read_cell(path) -> list[dict]:
    """A notebook's parameters as papermill reads its ``parameters`` cell: name, default and the line's comment.

    Parameters
    ----------
    path : str or path-like
        The notebook (``.ipynb``).

    Returns
    -------
    list of dict
        ``{"name", "default", "source"}`` per parameter, in the cell's order; the default is the literal's value,
        the source is the comment that ends its line.

    Raises
    ------
    ParameterError
        A value is not a literal, or a line has no comment saying where its default comes from.

    Examples
    --------
    >>> from rgo import data
    >>> [p["name"] for p in read_cell(data.root().parent / "notebooks" / "06_pole_placement.ipynb")]
    ['output_dir', 'closed_loop_roots', 'max_np']
    """
    import papermill as pm
    out = []
    for name, p in pm.inspect_notebook(str(path)).items():
        try:
            default = ast.literal_eval(p["default"])
        except (ValueError, SyntaxError):
            raise ParameterError(f"{path}: parameter {name!r}: the parameters cell holds values only (numbers, "
                                 f"strings, lists), got {p['default']!r}") from None
        if not p["help"].strip():
            raise ParameterError(f"{path}: parameter {name!r}: its line in the parameters cell needs a comment "
                                 f"saying where its default comes from ('# §6.8', \"# the workbook's choice\")")
        out.append({"name": name, "default": default, "source": p["help"].strip()})
    return out


def read_cells(notebook_dir) -> dict:
    """Every notebook's parameters, read from its parameters cell (:func:`read_cell`).

    Parameters
    ----------
    notebook_dir : str or path-like
        The ``notebooks/`` folder: its chapters and its ``exercises/``.

    Returns
    -------
    dict
        Notebook (its path under ``notebooks/`` without ``.ipynb``) -> its parameters.

    Examples
    --------
    >>> from rgo import data
    >>> cells = read_cells(data.root().parent / "notebooks")
    >>> cells == shipped()
    True
    """
    d = Path(notebook_dir)
    paths = sorted(d.glob("[0-9][0-9]*.ipynb")) + sorted((d / "exercises").glob("[0-9][0-9]*.ipynb"))
    return {p.relative_to(d).with_suffix("").as_posix(): read_cell(p) for p in paths}


def write_shipped(notebook_dir, out=PARAMETERS_FILE) -> Path:
    """Write :data:`PARAMETERS_FILE` from the notebooks' parameters cells (``python -m rgo parameters``).

    Parameters
    ----------
    notebook_dir : str or path-like
        The ``notebooks/`` folder.
    out : path-like
        Where to write (default: :data:`PARAMETERS_FILE`).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    out = Path(out)
    blocks = [f" {json.dumps(nb)}: [\n" + ",\n".join(f"  {json.dumps(p, ensure_ascii=False)}" for p in params) + "\n ]"
              for nb, params in read_cells(notebook_dir).items()]         # one line per parameter, as in its cell
    out.write_text("{\n" + ",\n".join(blocks) + "\n}\n", encoding="utf-8")
    shipped.cache_clear()
    return out


@lru_cache(maxsize=1)
def shipped() -> dict:
    """The notebooks' parameters as the workbook ships them (:data:`PARAMETERS_FILE`).

    Returns
    -------
    dict
        Notebook -> ``[{"name", "default", "source"}]``.

    Examples
    --------
    >>> [p["default"] for p in shipped()["06_pole_placement"]][2]
    7
    """
    return json.loads(PARAMETERS_FILE.read_text(encoding="utf-8"))


def notebooks() -> list[str]:
    """The notebooks with a parameters cell, chapters first, as :func:`spec` knows them.

    Returns
    -------
    list of str
        Their paths under ``notebooks/`` without ``.ipynb``.

    Examples
    --------
    >>> notebooks()[0], "exercises/06d_explorer" in notebooks()
    ('03_mechanics', True)
    """
    return list(shipped())


def spec(name: str) -> dict:
    """A notebook's parameters: the names, defaults and sources of its parameters cell, each with its rule.

    Parameters
    ----------
    name : str
        The notebook, as its path under ``notebooks/`` without ``.ipynb``.

    Returns
    -------
    dict
        Parameter name -> :class:`Parameter`, in the cell's order.

    Raises
    ------
    ParameterError
        The notebook has no parameters cell the workbook knows.
    KeyError
        A parameter of the cell has no rule in :data:`RULES`, or a rule names no parameter of the cell (the
        workbook's mistake, not the reader's).

    Examples
    --------
    >>> p = spec("06_pole_placement")["max_np"]
    >>> p.default, p.source, p.check.describe()
    (7, 'Tables 6.1-6.3 (n_p from 0 to 7)', 'an integer from 0 to 10 (the largest Youla order n_p designed)')
    """
    if name not in shipped():
        raise ParameterError(f"no parameters cell known for notebook {name!r} (rgo/workbook/parameters.json, written "
                             f"by make sync); known: {', '.join(shipped())}")
    rules = RULES.get(name, {})
    cell = shipped()[name]
    extra = set(rules) - {p["name"] for p in cell}
    if extra:
        raise KeyError(f"rgo.workbook.notebook.RULES[{name!r}] has rules for {sorted(extra)}, which its parameters "
                       f"cell does not assign")
    out = {}
    for p in cell:
        rule = OUTPUT_DIR if p["name"] == "output_dir" else rules.get(p["name"])
        if rule is None:
            raise KeyError(f"parameter {p['name']!r} of notebook {name!r} has no rule in rgo.workbook.notebook.RULES")
        out[p["name"]] = Parameter(rule.check, p["default"], p["source"], rule.results)
    return out


def main(argv=None, prog="python -m rgo parameters") -> int:
    """Command line: ``python -m rgo parameters`` (``make sync``): write :data:`PARAMETERS_FILE` from the cells.

    Parameters
    ----------
    argv : list of str, optional
        The command line (default: ``sys.argv[1:]``).
    prog : str
        The command's name in its help (:mod:`rgo.__main__` runs it).

    Returns
    -------
    int
        The exit status: 0, or 1 with ``--check`` when the shipped file differs from the cells.
    """
    import argparse
    a = argparse.ArgumentParser(prog=prog, description="write rgo/workbook/parameters.json, the notebooks' "
                                                       "parameters as the workbook ships them, from their cells")
    a.add_argument("notebook_dir", nargs="?", default="notebooks")
    a.add_argument("--check", action="store_true", help="only compare, and fail if the file is not up to date")
    args = a.parse_args(argv)
    if args.check:
        if read_cells(args.notebook_dir) != shipped():
            print(f"{PARAMETERS_FILE} differs from the notebooks' parameters cells: run make sync")
            return 1
        return 0
    print(f"-> {write_shipped(args.notebook_dir)}")
    return 0


def _plain(value):
    """A value as JSON-able plain data (complex roots back to [re, im] pairs)."""
    if isinstance(value, complex):
        return [value.real, value.imag]
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


def _same(a, b) -> bool:
    return json.dumps(_plain(a)) == json.dumps(_plain(b))


@dataclass
class Run:
    """One run of a notebook: its checked parameters and whether they are the thesis's.

    Parameters
    ----------
    name : str
        The notebook, as its path under ``notebooks/`` without ``.ipynb``.
    values : dict
        The checked parameter values.
    changed : dict
        ``{name: (default, given)}`` for every result parameter off its default.
    output_dir : str
        Where this run writes.

    Attributes
    ----------
    name : str
        The notebook (``"06_pole_placement"``).
    values : dict
        Every parameter, checked and converted (roots as complex numbers).
    changed : dict
        ``name -> (default, given)`` for every parameter that differs from its default (settings such as
        ``output_dir`` excepted: it changes where a run reports, not what it computes).
    output_dir : str
        Where this run writes: the given folder, or ``<folder>/variants/<name>`` for a variant run left on
        the thesis build folder.
    """

    name: str
    values: dict
    changed: dict = field(default_factory=dict)
    output_dir: str = "../build"

    @property
    def thesis(self) -> bool:
        """True when every parameter has its default (the thesis's) value: every claim is enforced."""
        return not self.changed

    def __getitem__(self, key):
        return self.values[key]

    def default(self, key):
        """The default (the thesis's) value of parameter ``key``, converted like ``values``."""
        return _default(self.name, key)

    def variant(self) -> dict | None:
        """``name -> {"thesis", "given", "source"}`` for each parameter that differs (JSON-able), or None."""
        return {k: {"thesis": _plain(d), "given": _plain(g), "source": spec(self.name)[k].source}
                for k, (d, g) in self.changed.items()} or None

    def describe(self) -> str:
        """One paragraph saying what kind of run this is."""
        # an assignment of the course kit: every parameter a setting (the explorer has parameters of its own)
        if self.thesis and self.name.startswith("exercises/") and not any(p.results for p in spec(self.name).values()):
            return f"{self.name}: parameters checked (an assignment: it records no claim and writes no file)"
        if self.name.startswith("exercises/"):      # a lecture's view: what the values are, not how a run is checked
            if self.thesis:
                return f"{self.name}: parameters checked; these are the thesis's values"
            diffs = "; ".join(f"{k} = {_fmt(g)} (default {_fmt(d)}: {spec(self.name)[k].source})"
                              for k, (d, g) in self.changed.items())
            return f"{self.name}: parameters checked; your values: {diffs}"
        if self.thesis:
            return (f"{self.name}: thesis run (every parameter at its default, the thesis's value); every claim "
                    f"and check is enforced; outputs to {self.output_dir}")
        diffs = "; ".join(f"{k} = {_fmt(g)} instead of {_fmt(d)} ({spec(self.name)[k].source})"
                          for k, (d, g) in self.changed.items())
        return (f"{self.name}: VARIANT run ({diffs}). Every comparison with the thesis is reported, none is "
                f"enforced; outputs to {self.output_dir} (never the thesis build's ledger)")

    def describe_changes(self) -> str:
        """What differs from the thesis's values, in one line (``"max_np = 3 instead of 7"``); "" in a thesis run.

        Examples
        --------
        >>> Run("06_pole_placement", {"max_np": 3}, {"max_np": (7, 3)}).describe_changes()
        'max_np = 3 instead of 7'
        """
        return "; ".join(f"{k} = {_fmt(g)} instead of {_fmt(d)}" for k, (d, g) in self.changed.items())

    def _repr_markdown_(self):
        return self.describe()

    def ledger(self, chapter):
        """The notebook's :class:`rgo.workbook.ledger.Ledger`, enforcing its claims only in a thesis run."""
        from .ledger import Ledger
        return Ledger(self.name.split("/")[-1], chapter=chapter, output_dir=self.output_dir, variant=self.variant())


def _default(name, key):
    p = spec(name)[key]
    return p.check.check(key, p.default)


def _fmt(v) -> str:
    return json.dumps(_plain(v))


def check_values(name: str, values: dict) -> dict:
    """Check every parameter of notebook ``name`` (one of :func:`notebooks`) and return them converted.

    Parameters
    ----------
    name : str
        The notebook, as its path under ``notebooks/`` without ``.ipynb`` (``"exercises/06d_explorer"``).
    values : dict
        Parameter name -> value; every parameter of the notebook must be present.

    Returns
    -------
    dict
        Every parameter's value, converted (roots as complex numbers).

    Raises
    ------
    ParameterError
        A parameter is missing, unknown or has a value outside what is allowed.

    Examples
    --------
    >>> check_values("06_pole_placement", {"output_dir": "x", "closed_loop_roots": [[0.5, 0]], "max_np": 2})["closed_loop_roots"]
    [(0.5+0j)]
    >>> check_values("06_pole_placement", {"output_dir": "x", "closed_loop_roots": [[0.5, 0]], "max_np": 11})
    Traceback (most recent call last):
    ...
    rgo.workbook.notebook.ParameterError: parameter 'max_np' = 11: must be an integer from 0 to 10 (the largest Youla order n_p designed)
    """
    params = spec(name)
    check_names(params, values)
    missing = [k for k in params if k not in values]
    if missing:
        raise ParameterError(f"notebook {name!r}: parameter(s) {', '.join(missing)} missing from the parameters cell")
    return {k: p.check.check(k, values[k]) for k, p in params.items()}


def start(name: str, namespace: dict, *, shell=None) -> Run:
    """Check a notebook's parameters and say what kind of run this is; call it right after the parameters cell.

    Parameters
    ----------
    name : str
        The notebook, as its path under ``notebooks/`` without ``.ipynb``.
    namespace : dict
        The notebook's ``globals()``, where the parameters cell (and papermill) put the values.
    shell : IPython shell, optional
        For :func:`check_parameters` (default: the running kernel's).

    Returns
    -------
    Run
        The run: its values, what differs from the thesis's defaults, where it writes.

    Raises
    ------
    ParameterError
        A parameter is misspelt, missing, or its value is not allowed (the message names it, the value and what
        is allowed).

    Examples
    --------
    >>> run = start("03_mechanics", {"output_dir": "../build"})
    03_mechanics: thesis run (every parameter at its default, the thesis's value); every claim and check is enforced; outputs to ../build
    >>> run.thesis
    True
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     run = start("07a_robustness", {"output_dir": d, "seed": 7, "monte_carlo_plants": 200,
    ...                                    "covariance_scales": [1, 10, 30, 60], "quantisation_noise_V": 0.005})
    ...     print(run.thesis, run.changed)  # doctest: +ELLIPSIS
    07a_robustness: VARIANT run (monte_carlo_plants = 200 instead of 10000 (the workbook's choice)). ...
    False {'monte_carlo_plants': (10000, 200)}
    """
    # the workbook's figure style (rgo.workbook.figures sets it on import), before the notebook draws its first figure
    from . import figures  # noqa: F401

    from_cell = check_parameters(shell, name)
    params = spec(name)
    given = {k: namespace[k] for k in params if k in namespace}
    if from_cell and not all(v is None for v in from_cell.values()):     # JupyterLab: the cell's own values
        given = {k: from_cell[k] for k in params}
    values = check_values(name, given)
    changed = {k: (_default(name, k), values[k]) for k, p in params.items()
               if p.results and not _same(_default(name, k), values[k])}
    out = values["output_dir"]
    on_default = Path(out).resolve() == Path(params["output_dir"].default).resolve()
    if sys.platform == "emscripten" and on_default:
        out = BROWSER_BUILD        # the live book: outputs stay in the page's memory, not in the browser's drive
    if changed and on_default:
        out = str(Path(out) / "variants" / name.split("/")[-1])
    run = Run(name, values, changed, out)
    _data.RUN["notebook"] = name
    _data.RUN["variant"] = run.describe_changes() if changed else None      # every figure of a variant says so
    if changed:
        Path(out).mkdir(parents=True, exist_ok=True)
        _write_run(run)
    print(run.describe())
    return run


def _write_run(run: Run) -> Path:
    """Write ``<output_dir>/ledger.d/<notebook>.run.json``: the parameters that differ from the thesis's."""
    d = Path(run.output_dir) / "ledger.d"
    d.mkdir(parents=True, exist_ok=True)
    p = d / f"{run.name.split('/')[-1]}.run.json"
    p.write_text(json.dumps({"notebook": run.name, "run": "variant", "enforced": False, "changed": run.variant()},
                            ensure_ascii=False) + "\n", encoding="utf-8")
    return p


# ---------------------------------------------------------------------------------------------- what a run used and made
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
    import sys

    from .. import data
    repo = Path(repo).resolve() if repo is not None else data.root().resolve().parent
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
    lines = [f"# {name}: what its last run imported, read and wrote (rgo.workbook.notebook.write_deps); included by the Makefile",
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
