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
2. it checks every parameter against its rule (:data:`rgo.workbook.rules.RULES`; the names, defaults and sources are the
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
import sys
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from .. import data as _data
from . import rules as _rules
from .rules import Check, ParameterError

__all__ = ["ParameterError", "Parameter", "Run", "check_names", "check_parameters", "check_values", "notebooks",
           "read_cell", "read_cells", "shipped", "spec", "start"]

#: Where a notebook run in the reader's browser (the live book, Pyodide) writes when left on its default output
#: folder: the page's in-memory file system, gone when the page closes (the drive JupyterLite keeps is slow to
#: write to, and nothing there needs keeping).
BROWSER_BUILD = "/tmp/rgo-build"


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
    rgo.workbook.rules.ParameterError: unknown notebook parameter 'sed' (did you mean 'seed'?); this notebook's parameters are: output_dir, seed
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
    rgo.workbook.rules.ParameterError: unknown notebook parameter 'max_n_p' (did you mean 'max_np'?); this notebook's parameters are: output_dir, closed_loop_roots, max_np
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


# ---------------------------------------------------------------------------------------------- the notebooks' parameters
@dataclass(frozen=True)
class Parameter:
    """One notebook parameter as a run checks it: its rule, and its default and source from the parameters cell.

    Parameters
    ----------
    check : Check
        The rule a value must follow (from :data:`rgo.workbook.rules.RULES`).
    default : object
        The value in the notebook's parameters cell (the thesis's value where it has one).
    source : str
        Where the default comes from: the cell's comment on its line (the thesis's section, or the workbook's
        choice).
    results : bool
        Whether the value changes results (from :data:`rgo.workbook.rules.RULES`).
    """

    check: Check
    default: object
    source: str
    results: bool = True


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
    >>> [p["name"] for p in cells["exercises/06d_explorer"]][:3]
    ['output_dir', 'poles', 'n_p']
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
        A parameter of the cell has no rule in :data:`rgo.workbook.rules.RULES`, or a rule names no parameter of the cell (the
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
    rules = _rules.RULES.get(name, {})
    cell = shipped()[name]
    extra = set(rules) - {p["name"] for p in cell}
    if extra:
        raise KeyError(f"rgo.workbook.rules.RULES[{name!r}] has rules for {sorted(extra)}, which its parameters "
                       f"cell does not assign")
    out = {}
    for p in cell:
        rule = _rules.OUTPUT_DIR if p["name"] == "output_dir" else rules.get(p["name"])
        if rule is None:
            raise KeyError(f"parameter {p['name']!r} of notebook {name!r} has no rule in rgo.workbook.rules.RULES")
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
        The exit status (0 on success).
    """
    import argparse
    a = argparse.ArgumentParser(prog=prog, description="write rgo/workbook/parameters.json, the notebooks' "
                                                       "parameters as the workbook ships them, from their cells")
    a.add_argument("notebook_dir", nargs="?", default="notebooks")
    args = a.parse_args(argv)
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
        if self.name in OWN_DATA:                   # a recording of another rig: nothing of the thesis to compare
            if self.thesis:
                return (f"{self.name}: the shipped recording, every parameter at its default (this chapter's, not "
                        f"the thesis's); it records no thesis claim; outputs to {self.output_dir}")
            diffs = "; ".join(f"{k} = {_fmt(g)} (default {_fmt(d)})" for k, (d, g) in self.changed.items())
            return f"{self.name}: your run ({diffs}); it records no thesis claim; outputs to {self.output_dir}"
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


#: the chapter notebooks that run on a recording of another rig, not on the thesis's numbers: their defaults are
#: their own and they record no claim in the thesis's ledger
OWN_DATA = ("08_your_recording",)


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
    rgo.workbook.rules.ParameterError: parameter 'max_np' = 11: must be an integer from 0 to 10 (the largest Youla order n_p designed)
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
