"""Helpers for the notebooks themselves: rejecting misspelt papermill parameters.

Papermill only warns about a parameter that the notebook does not declare, so
``-p sed 3`` would silently run with the default seed.  Each notebook calls
:func:`check_parameters` in the cell after its ``parameters`` cell; it reads
the kernel's input history, finds the cell papermill injected (it starts with
``# Parameters``) and refuses any name that the ``parameters`` cell (the cell
just before it) does not assign.
"""

from __future__ import annotations

import ast
import difflib


class ParameterError(NameError):
    """A notebook was given a parameter it does not declare."""


def assigned_names(source: str) -> list[str]:
    """Return the names assigned at top level in a cell's source, in order.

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

    Examples
    --------
    >>> check_names(["output_dir", "seed"], ["seed"])
    >>> check_names(["output_dir", "seed"], ["sed"])
    Traceback (most recent call last):
    ...
    rgo.notebook.ParameterError: unknown notebook parameter 'sed' (did you mean 'seed'?); this notebook's parameters are: output_dir, seed
    """
    declared = list(declared)
    for name in given:
        if name not in declared:
            close = difflib.get_close_matches(name, declared, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ParameterError(f"unknown notebook parameter {name!r}{hint}; "
                                 f"this notebook's parameters are: {', '.join(declared)}")


def check_parameters(shell=None) -> list[str]:
    """Refuse papermill parameters that the notebook's ``parameters`` cell does not declare.

    Call it in the cell right after the ``parameters`` cell.  Outside
    papermill (no injected cell) it does nothing.

    Returns
    -------
    list of str
        The names papermill injected (empty when run interactively).
    """
    if shell is None:
        try:
            from IPython import get_ipython
        except ImportError:  # a plain script: nothing was injected
            return []
        shell = get_ipython()
    if shell is None:
        return []
    history = list(shell.user_ns.get("In", []))
    injected = [i for i, src in enumerate(history) if src.lstrip().startswith("# Parameters")]
    if not injected:
        return []
    i = injected[-1]
    given = assigned_names(history[i])
    declared = assigned_names(history[i - 1]) if i > 0 else []
    check_names(declared, given)
    return given
