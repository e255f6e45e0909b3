"""The workbook's one command line, ``python -m rgo <command> [options]``: what the Makefile runs.

``python -m rgo`` alone lists the commands; ``python -m rgo <command> --help`` gives a command's options.
"""

from __future__ import annotations

import importlib
import sys

#: command -> (module, its function, what it does)
COMMANDS = {
    "runner": ("rgo.workbook.runner", "main", "run one notebook with papermill, or sum the runs (make figures)"),
    "ledger": ("rgo.workbook.ledger", "main", "gather the notebooks' claims into the ledger (make figures)"),
    "report": ("rgo.workbook.report", "main", "write REPRODUCING.md from the ledger (make figures)"),
    "exercises": ("rgo.course.release", "exercises_main", "the students' versions of the exercises (make exercises)"),
    "course": ("rgo.course.release", "main", "an nbgrader course directory of the assignments (make course)"),
    "book": ("rgo.workbook.book", "main", "the HTML book (make html)"),
    "lite": ("rgo.workbook.lite", "main", "the live book in build/html/lite (make html)"),
    "data": ("rgo.workbook.synthetic", "main", "regenerate data/synthetic/ (make data)"),
    "parameters": ("rgo.workbook.notebook", "main", "ship the notebooks' parameters cells as rgo/workbook/parameters.json "
                                                    "(make sync)"),
    "recording": ("rgo.workbook.runner", "recording_main", "run Chapter 8 (identification, design, export) on a CSV recording"),
    "bench": ("rgo.workbook.bench", "main", "time the workbook against a trivial notebook (make bench)"),
    "mutation": ("rgo.workbook.mutation", "main", "mutation-test the method modules (make mutation)"),
}


def usage() -> str:
    """The list of commands ``python -m rgo`` prints.

    Returns
    -------
    str
        One line per command.

    Examples
    --------
    >>> print(usage().splitlines()[0])
    usage: python -m rgo <command> [options]   (python -m rgo <command> --help for its options)
    """
    width = max(map(len, COMMANDS))
    return "\n".join(["usage: python -m rgo <command> [options]   (python -m rgo <command> --help for its options)",
                      "", "commands:"] + [f"  {c:<{width}}  {what}" for c, (_, _, what) in COMMANDS.items()])


def main(argv=None) -> int:
    """Run ``python -m rgo <command> ...``.

    Parameters
    ----------
    argv : list of str, optional
        The command line (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The command's exit status; 2 for an unknown command (0 for ``--help``).

    Examples
    --------
    >>> main(["no-such-command"])
    Traceback (most recent call last):
    ...
    SystemExit: python -m rgo: unknown command 'no-such-command' (one of runner, ledger, report, exercises, course, book, lite, data, parameters, bench, mutation)
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(usage())
        return 0 if argv else 2
    command, rest = argv[0], argv[1:]
    if command not in COMMANDS:
        raise SystemExit(f"python -m rgo: unknown command {command!r} (one of {', '.join(COMMANDS)})")
    module, function, _ = COMMANDS[command]
    return getattr(importlib.import_module(module), function)(rest, prog=f"python -m rgo {command}")


if __name__ == "__main__":
    sys.exit(main())
