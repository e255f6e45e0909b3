"""The claims ledger: every thesis number the workbook recomputes, with its status.

A notebook opens one :class:`Ledger`, records each number through
:meth:`Ledger.claim` and writes its part with :meth:`Ledger.save`; ``make
figures`` gathers the parts into ``build/ledger.csv`` and ``build/ledger.md``
with ``python -m rgo ledger gather``.

The thesis value of a claim comes from ``data/thesis/``: by default the row of
``printed_values.csv`` with the claim's id, or a :class:`rgo.data.Printed`
taken from a transcribed table with :func:`rgo.data.cell`.

Status
------
``reproduced``
    the recomputed value agrees with the printed one within what the printing
    allows: the reproduced value's interval (its ``spread``, from the rounding
    of the printed inputs it is computed from, :func:`input_spread`) overlaps
    the printed value's (half a unit in its last printed digit). A claim
    expected to reproduce that does not raises :class:`ClaimError`, so the
    notebook (and ``make figures``, ``make test``) fails.
``approximate``
    it agrees only within a wider tolerance the notebook states (``rel_tol``,
    ``abs_tol``: a value read off a plot, an "approximately" in the text), and
    the note gives the reason; counted apart from the reproductions.
``discrepancy``
    it does not agree, and a note gives the cause and the evidence; a
    claim expected as a discrepancy that does agree also raises, so a stale
    explanation cannot survive a fix.
``unverifiable``
    the thesis states it but nothing it prints allows the number to be
    recomputed (a design choice, a measurement, a data sheet); a note says why.
``input``
    a printed number the workbook uses as an input and cannot check (the
    numbers a reconstruction is fitted to, a coefficient nothing else prints);
    listed, with what uses it, so that no printed number is silently left out.

Every claim also names its ``basis``, what the recomputation rests on
(:data:`BASES`): the printed numbers alone, a named reconstruction, synthetic
data (which file) or a simulation.

Thesis runs and variant runs
----------------------------
The rule for which claims are enforced lives here and nowhere else.  A
notebook run with the thesis's parameter values (a *thesis run*,
:func:`rgo.workbook.notebook.start`) enforces every expectation: a claim that misses it
raises.  A run with the reader's own values (a *variant run*, ``variant``
given) enforces none: each comparison is still made and recorded, its
status worded as the run's number against the printed one (``agrees``,
``differs``, ``unverifiable``: :data:`VARIANT_STATUSES`, never ``reproduced``
or ``discrepancy``, which judge the thesis), its note opens with ``VARIANT`` and the parameters
that differ, and the part is written beside a ``<name>.run.json`` that
:func:`gather` refuses, so a variant can never enter the thesis's ledger.
:meth:`Ledger.require` applies the same rule to a notebook's own checks.
Malformed claims (no source, a non-finite value, a duplicate id) raise in
either kind of run.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import numbers
import re
import sys
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from .. import data as _data

STATUSES = ("reproduced", "approximate", "discrepancy", "unverifiable", "input")
#: A variant run's statuses: the run's own number against the printed one, in words that judge the run, not the
#: thesis (the thesis's own numbers are reproduced or not only in a thesis run).
VARIANT_STATUSES = ("agrees", "agrees approximately", "differs", "unverifiable", "input")
_IN_A_VARIANT = {"reproduced": "agrees", "approximate": "agrees approximately", "discrepancy": "differs",
                 "unverifiable": "unverifiable", "input": "input"}
#: What each status means, in the words the ledger page and the reviewer's report define it with.
STATUS_MEANINGS = {
    "reproduced": "the recomputed value lies within the tolerance: half a unit in the printed value's last digit, "
                  "plus the spread the rounding of the step's printed inputs allows (the `tolerance` column)",
    "approximate": "it agrees only within a wider tolerance the chapter states, for a number its printing cannot "
                   "judge (read off a plot, \"approximately\" in the text); the note gives the reason",
    "discrepancy": "the recomputed value lies outside that tolerance, judged on the numbers the thesis printed for "
                   "that step; `cause` gives its category, `finding` where its error starts, the note the "
                   "computation that shows it",
    "unverifiable": "stated by the thesis, but nothing it prints allows the number to be recomputed (a design "
                    "choice, a lost measurement, a data sheet)",
    "input": "a printed number the workbook uses as an input, so it cannot check it; the note says what uses it",
}
#: What each basis means (a claim's ``basis`` starts with one of them).
BASIS_MEANINGS = {
    "printed": "recomputed from the numbers the thesis prints, and nothing else",
    "reconstruction": "recomputed from a named reconstruction (what it is fitted to follows the colon)",
    "synthetic": "recomputed from a synthetic recording generated from the thesis's own models: a consistency "
                 "check of the method, not a validation of the thesis",
    "simulation": "recomputed from a simulation of the thesis's models",
}
#: How the ``tolerance`` column reads.
TOLERANCE_MEANING = ("half a unit in the printed value's last digit (\"printed precision\"), plus the spread from the "
                     "rounding of the printed inputs of that step (\"rounding of the printed inputs\", or \"inputs "
                     "exact\"), or a wider tolerance a chapter states (\"wider: see note\")")


def meanings_markdown() -> list:
    """The statuses, bases and tolerance defined, as Markdown lines (the ledger page and the report open with them).

    Returns
    -------
    list of str
        The lines.

    Examples
    --------
    >>> lines = meanings_markdown()
    >>> all(any(line.startswith(f"- **{s}**") for line in lines) for s in STATUSES)
    True
    """
    return (["The statuses:", ""] + [f"- **{s}**: {STATUS_MEANINGS[s]};" for s in STATUSES] + [""] +
            ["What a claim rests on (`basis`):", ""] + [f"- **{b}**: {BASIS_MEANINGS[b]};" for b in BASES] + [""] +
            [f"The tolerance: {TOLERANCE_MEANING}.", ""])


#: How a claim line says each status.
STATUS_WORDS = {"approximate": "approximate (within a wider tolerance, see its note)",
                "agrees": "agrees with the printed value",
                "agrees approximately": "agrees with the printed value within a wider tolerance",
                "differs": "differs from the printed value", "input": "used as an input, not checked"}
#: A variant run's statuses counted, as a verb that agrees with its number ("1 agrees", "3 agree")
_COUNTED_VERBS = {"agrees": ("agrees", "agree"), "agrees approximately": ("agrees", "agree"), "differs": ("differs", "differ")}


def counted(n, status) -> str:
    """``n`` claims of a status in words, in plain grammar: "3 reproduced", "1 agrees with the printed value",
    "3 agree with the printed value".

    Parameters
    ----------
    n : int
        How many.
    status : str
        Their status.

    Returns
    -------
    str
        The words.

    Examples
    --------
    >>> counted(3, "agrees"), counted(1, "differs"), counted(2, "reproduced")
    ('3 agree with the printed value', '1 differs from the printed value', '2 reproduced')
    """
    words = STATUS_WORDS.get(status, status)
    if status in _COUNTED_VERBS:
        one, many = _COUNTED_VERBS[status]
        words = words.replace(one, one if n == 1 else many, 1)
    return f"{n} {words}"


#: What a claim's recomputation rests on: its ``basis`` starts with one of these words, then ``:`` and what
#: exactly (``"reconstruction: model 1 refitted to Table 6.1's minimal-order F and G"``,
#: ``"synthetic: data/synthetic/pendulum_release.csv"``); ``"printed"`` alone means the printed numbers as printed.
BASES = ("printed", "reconstruction", "synthetic", "simulation")
#: What a notebook may expect a claim to give (an ``approximate`` agreement meets "reproduced", :meth:`Ledger.claim`)
EXPECTS = ("reproduced", "discrepancy", "unverifiable", "input")
#: What a discrepancy comes from (the note shows the computation, or says what was ruled out). A category is given
#: only where the note's computation establishes it: ``arithmetic``, the thesis's own slip at that step (a wrong
#: input, a reciprocal, a wrong term), shown by the computation that gives the printed number; ``sign slip`` and
#: ``digit slip``, the printed number right but for its sign, or for a digit swapped, lost or added, as the note's
#: computation shows (in the typing or in the OCR's reading: only the scan would tell which); ``misprint, which of the
#: two unknown``, one number printed twice with two values where nothing shows which is right; ``input rounding``,
#: rounded inputs beyond what their printing allows; ``method``, computed or read another way (off a plot, another
#: criterion); ``reconstruction``, the workbook's reconstruction, not the thesis; ``unknown``, nothing computed
#: explains it (the note says what was ruled out).
CAUSES = ("arithmetic", "sign slip", "digit slip", "misprint, which of the two unknown", "input rounding", "method",
          "reconstruction", "unknown")
#: The basis of every number computed from model 1 as Chapter 6 reconstructs it (its refit, one name for it everywhere)
BASIS_MODEL_1_REFIT = ("reconstruction: model 1 of Table 5.3 refitted within its printed digits "
                       "(rgo.design.reconstruct_plant) so that its minimal-order design gives Table 6.1's nine F and G")
COLUMNS = ["id", "chapter", "source", "quantity", "unit", "thesis_value", "reproduced_value",
           "rel_error", "tolerance", "status", "basis", "cause", "note", "finding"]
_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9.\-_]*$")


class ClaimError(AssertionError):
    """A claim does not hold as expected (or is malformed)."""


def _finite_number(value, what: str, claim_id: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        try:
            import numpy as np
            if isinstance(value, np.ndarray) and value.shape == ():
                value = value.item()
            else:
                raise TypeError
        except TypeError:
            raise ClaimError(f"claim {claim_id!r}: {what} must be a real number, got {value!r}") from None
    value = float(value)
    if not math.isfinite(value):
        raise ClaimError(f"claim {claim_id!r}: {what} must be finite, got {value!r}")
    return value


@dataclass
class Claim:
    """One row of the ledger.

    Parameters
    ----------
    id : str
        The ledger id.
    chapter : str
        The thesis chapter.
    source : str
        Where the thesis prints the number.
    quantity : str
        What it is.
    unit : str
        Its unit.
    thesis_value : float
        The number as printed.
    reproduced_value : float or None
        The workbook's value (None when unverifiable).
    rel_error : float or None
        ``|reproduced - thesis| / |thesis|``.
    tolerance : str
        The tolerance applied, in words.
    status : str
        One of :data:`STATUSES` (a variant run: :data:`VARIANT_STATUSES`).
    note : str
        The cause and the evidence, or the reason for a wider tolerance.
    basis : str
        What the recomputation rests on (:data:`BASES`).
    cause : str
        A discrepancy's cause category (:data:`CAUSES`); empty for the other statuses.
    finding : str
        A discrepancy's finding: the id of the claim where the error it shows originates (its own id when it does;
        another's for a printed number that misses for the same reason, or for the same printed number judged again
        on another basis); empty for the other statuses.
    """

    id: str
    chapter: str
    source: str
    quantity: str
    unit: str
    thesis_value: float
    reproduced_value: float | None
    rel_error: float | None
    tolerance: str
    status: str
    note: str = ""
    basis: str = "printed"
    cause: str = ""
    finding: str = ""

    def row(self) -> dict:
        def fmt(x):
            return "" if x is None else f"{x:.10g}"
        return {"id": self.id, "chapter": self.chapter, "source": self.source, "quantity": self.quantity,
                "unit": self.unit, "thesis_value": fmt(self.thesis_value),
                "reproduced_value": fmt(self.reproduced_value), "rel_error": fmt(self.rel_error),
                "tolerance": self.tolerance, "status": self.status, "basis": self.basis, "cause": self.cause, "note": self.note,
                "finding": self.finding}

    def __str__(self):
        rep = "no value" if self.reproduced_value is None else f"reproduced {self.reproduced_value:.6g}"
        return (f"claim {self.id!r} ({self.source}): {STATUS_WORDS.get(self.status, self.status)} "
                f"(thesis {self.thesis_value:.6g}, {rep})")

    def _ipython_display_(self):
        # a claim left as a cell's value shows as its line, not as the dataclass's repr (the cell's claims line
        # under it lists it too)
        from IPython.display import display
        display({"text/plain": str(self)}, raw=True)


@dataclass
class Ledger:
    """The claims of one notebook.

    Parameters
    ----------
    name : str
        The notebook's name (``"03_mechanics"``); names the ledger part.
    chapter : str or int
        The thesis chapter the claims belong to.
    output_dir : str or path-like
        The build folder; the part goes to ``<output_dir>/ledger.d/<name>.csv``.
    claims : list of Claim
        The claims recorded so far (normally left empty).
    variant : dict, optional
        For a variant run, what differs from the thesis's defaults (:meth:`rgo.workbook.notebook.Run.variant`): claims are then reported, not enforced.
    basis : str
        The basis of the claims that do not name their own (:data:`BASES`); a notebook sets it where its claims
        rest on something other than the printed numbers (``L.basis = "synthetic: data/synthetic/..."``).

    Examples
    --------
    >>> L = Ledger("demo", chapter=3, output_dir="unused")
    >>> c = L.claim("3.13-mechanical-ratio", reproduced=4450 / 16)
    >>> c.status, c.thesis_value
    ('reproduced', 278.0)
    >>> L.claim("3.13-screw-speed-limit", reproduced=5000.0)
    Traceback (most recent call last):
    ...
    rgo.workbook.ledger.ClaimError: claim '3.13-screw-speed-limit' (maximum allowable screw speed N, §3.13 a (OCR line 466)): expected to reproduce, but thesis 6000 rpm, reproduced 5000 rpm, |error| 1000 > tolerance 0.5 (printed precision)

    A variant run reports the same comparison without enforcing it:

    >>> V = Ledger("demo", chapter=3, output_dir="unused", variant={"x": {"thesis": 1, "given": 2}})
    >>> c = V.claim("3.13-screw-speed-limit", reproduced=5000.0)
    >>> c.status, c.note
    ('differs', 'VARIANT run, not enforced (x = 2 instead of 1)')
    """

    name: str
    chapter: str | int
    output_dir: str = "build"
    claims: list = field(default_factory=list)
    variant: dict | None = None
    basis: str = "printed"
    _shown: int = field(default=0, init=False, repr=False, compare=False)
    _hooked: bool = field(default=False, init=False, repr=False, compare=False)

    @property
    def enforcing(self) -> bool:
        """True in a thesis run (every expectation enforced), False in a variant run."""
        return not self.variant

    def _variant_note(self) -> str:
        diffs = "; ".join(f"{k} = {json.dumps(v['given'])} instead of {json.dumps(v['thesis'])}"
                          for k, v in self.variant.items())
        return f"VARIANT run, not enforced ({diffs})"

    def require(self, condition: bool, message: str) -> bool:
        """A notebook's own check, under the ledger's rule: raise in a thesis run, report in a variant run.

        Parameters
        ----------
        condition : bool
            What must hold in a thesis run.
        message : str
            What failed, and the evidence.

        Returns
        -------
        bool
            ``condition``.

        Raises
        ------
        ClaimError
            In a thesis run, when ``condition`` is false.

        Examples
        --------
        >>> Ledger("demo", chapter=3).require(1 + 1 == 2, "arithmetic")
        True
        """
        if condition:
            return True
        if self.enforcing:
            raise ClaimError(f"ledger {self.name!r}: {message}")
        print(f"{self._variant_note()}: {message}")
        return False

    def claim(self, claim_id: str, *, reproduced=None, thesis=None, expect: str = "reproduced",
              rel_tol: float | None = None, abs_tol: float | None = None, note: str = "",
              source: str | None = None, unit: str | None = None, quantity: str | None = None,
              spread: float | None = None, basis: str | None = None, cause: str | None = None,
              finding: str | None = None) -> Claim:
        """Record one thesis number and check it.

        Parameters
        ----------
        claim_id : str
            Ledger id (letters, digits, ``.-_``), unique in the notebook.
        reproduced : float, optional
            The workbook's recomputed value (required unless ``expect="unverifiable"``).
        thesis : rgo.data.Printed or float, optional
            The printed value.  Default: the row of ``data/thesis/printed_values.csv``
            with id ``claim_id``.  A plain number needs ``source``.
        expect : {"reproduced", "discrepancy", "unverifiable", "input"}
            What the workbook expects the comparison to give ("reproduced" is met by an ``approximate`` agreement
            too, when a wider tolerance is given).
        rel_tol, abs_tol : float, optional
            A wider tolerance on the relative / absolute error, for a number the printing alone cannot judge (read
            off a plot, "approximately"); the note must give the reason, and a claim that needs it is
            ``approximate``, not ``reproduced``.  The printed precision is always tried first: half a unit in the
            printed value's last digit, plus ``spread``.
        note : str
            Required for discrepancies, approximate, unverifiable and input claims: the cause and the evidence,
            the reason for the wider tolerance, why nothing printed allows a recomputation, what uses the input.
        source, unit, quantity : str, optional
            Override or supply what the printed value carries.
        spread : float, optional
            Half the width of the reproduced value's interval from the rounding of the printed inputs it is
            computed from (:func:`input_spread`). ``0`` says the inputs are exact (a design choice, a definition,
            printed numbers compared as they stand: the note says which), and the tolerance reads ``... (printed
            precision) (inputs exact)``; not given, no propagation is claimed.
        basis : str, optional
            What the recomputation rests on (:data:`BASES`); default: the ledger's ``basis``.
        cause : str, optional
            Required for a discrepancy in a thesis run: its cause category (:data:`CAUSES`), which the note shows.
        finding : str, optional
            For a discrepancy that shows an error found at another claim (a printed number that misses for the same
            reason, the same printed number judged on another basis): that claim's id. Default: its own id.

        Returns
        -------
        Claim

        Raises
        ------
        ClaimError
            The claim is malformed, or its outcome is not the expected one.
        """
        if not isinstance(claim_id, str) or not _ID.match(claim_id):
            raise ClaimError(f"claim id must be a string of letters, digits and .-_, got {claim_id!r}")
        if any(c.id == claim_id for c in self.claims):
            raise ClaimError(f"claim {claim_id!r} recorded twice in ledger {self.name!r}")
        if expect not in EXPECTS:
            raise ClaimError(f"claim {claim_id!r}: expect must be one of {EXPECTS}, got {expect!r}")
        basis = self.basis if basis is None else basis
        if not isinstance(basis, str) or basis.split(":")[0].strip() not in BASES or \
                (basis.strip() != "printed" and not basis.partition(":")[2].strip()):
            raise ClaimError(f"claim {claim_id!r}: basis must be 'printed' or one of {BASES} followed by ': ' and "
                             f"what exactly, got {basis!r}")
        if cause is not None and cause not in CAUSES:
            raise ClaimError(f"claim {claim_id!r}: cause must be one of {CAUSES}, got {cause!r}")
        if finding is not None and (not isinstance(finding, str) or not _ID.match(finding)):
            raise ClaimError(f"claim {claim_id!r}: finding must be the id of the claim the finding starts at, "
                             f"got {finding!r}")
        if finding is not None and expect != "discrepancy":
            raise ClaimError(f"claim {claim_id!r}: only a discrepancy belongs to a finding (expect={expect!r})")
        if spread is not None and (isinstance(spread, bool) or not isinstance(spread, numbers.Real)
                                   or not math.isfinite(spread) or spread < 0):
            raise ClaimError(f"claim {claim_id!r}: spread must be a finite number >= 0, got {spread!r}")
        if thesis is None:
            try:
                thesis = _data.printed(claim_id)
            except KeyError as exc:
                raise ClaimError(f"claim {claim_id!r}: no thesis value given and {exc.args[0]}") from None
        src = source if source is not None else getattr(thesis, "source", None)
        if not src or not str(src).strip():
            raise ClaimError(f"claim {claim_id!r}: a claim needs a source (section, equation or table of the thesis)")
        thesis_value = _finite_number(thesis, "the thesis value", claim_id)
        unit = unit if unit is not None else getattr(thesis, "unit", "")
        quantity = quantity if quantity is not None else getattr(thesis, "quantity", "")
        label = f"claim {claim_id!r} ({quantity}, {src})" if quantity else f"claim {claim_id!r} ({src})"
        if expect != "reproduced" and not note.strip():
            raise ClaimError(f"{label}: a claim expected as {expect!r} needs a note with the likely cause")
        if expect == "discrepancy" and cause is None and self.enforcing:
            raise ClaimError(f"{label}: a discrepancy needs its cause category (cause=, one of {CAUSES})")

        if reproduced is not None and not self.enforcing:
            try:
                _finite_number(reproduced, "the reproduced value", claim_id)
            except ClaimError as exc:   # e.g. a step that does not settle within the simulated time
                note = f"no finite value in this variant ({exc}){'; ' + note if note else ''}"
                reproduced, expect = None, "unverifiable"
        if reproduced is None or expect == "input":
            if reproduced is None and expect not in ("unverifiable", "input"):
                raise ClaimError(f"{label}: no reproduced value; only an 'unverifiable' or 'input' claim may omit it")
            value = None if reproduced is None else _finite_number(reproduced, "the reproduced value", claim_id)
            if not self.enforcing:
                note = self._variant_note() + f": {note}"
            c = Claim(claim_id, str(self.chapter), str(src), quantity, unit, thesis_value, value, None, "",
                      expect, note, basis)   # the same words in both kinds of run
            self.claims.append(c)
            self._recorded()
            return c
        value = _finite_number(reproduced, "the reproduced value", claim_id)
        err = abs(value - thesis_value)
        rel = err / abs(thesis_value) if thesis_value != 0 else None
        for name, tol in (("rel_tol", rel_tol), ("abs_tol", abs_tol)):
            if tol is not None and (isinstance(tol, bool) or not isinstance(tol, numbers.Real) or not tol > 0):
                raise ClaimError(f"{label}: {name} must be a positive number, got {tol!r}")
        wider = rel_tol is not None or abs_tol is not None
        if not wider and not isinstance(thesis, _data.Printed):
            raise ClaimError(f"{label}: give rel_tol or abs_tol (a plain number has no printed precision)")
        w = float(spread or 0.0)
        exact_tol = thesis.half_ulp + w if isinstance(thesis, _data.Printed) else None
        exact_text = "" if exact_tol is None else f"{thesis.half_ulp:g} (printed precision)" + \
            (f" + {w:.2g} (rounding of the printed inputs)" if w else " (inputs exact)" if spread is not None else "")
        exact = exact_tol is not None and not outside(value, thesis, w)
        wide = (rel_tol is not None and rel is not None and rel <= rel_tol) or \
               (abs_tol is not None and err <= abs_tol * (1 + 1e-12))
        within = exact or wide
        if exact or not wider:
            tol_text = exact_text
        else:
            tol_text = " or ".join(t for t in (f"rel {rel_tol:g}" if rel_tol else "",
                                                f"abs {abs_tol:g}" if abs_tol else "") if t) + " (wider: see note)"
        u = f" {unit}" if unit and unit != "-" else ""
        detail = (f"thesis {thesis_value:.6g}{u}, reproduced {value:.6g}{u}, |error| {err:.4g}"
                  + (f" ({rel:.2%})" if rel is not None and rel_tol is not None else ""))
        if self.enforcing and expect == "reproduced" and not within:
            raise ClaimError(f"{label}: expected to reproduce, but {detail} > tolerance {tol_text}")
        if self.enforcing and expect == "discrepancy" and within:
            raise ClaimError(f"{label}: expected a discrepancy, but it reproduces ({detail}, tolerance "
                             f"{tol_text}); update the expectation and its note")
        status = "unverifiable" if expect == "unverifiable" else \
            ("reproduced" if exact else "approximate" if wide else "discrepancy")
        if self.enforcing and status == "approximate" and not note.strip():
            raise ClaimError(f"{label}: agrees only within the wider tolerance {tol_text}; give the reason in a note")
        if not self.enforcing:
            note = self._variant_note() + (f": {note}" if note else "")
            status = _IN_A_VARIANT[status]
        found = status == "discrepancy"            # a variant's difference is the run's, no cause nor finding
        c = Claim(claim_id, str(self.chapter), str(src), quantity, unit, thesis_value, value, rel, tol_text,
                  status, note, basis, (cause or "") if found else "", (finding or claim_id) if found else "")
        self.claims.append(c)
        self._recorded()
        return c

    def _recorded(self) -> None:
        """In a notebook, have the claims of each cell listed under it when the cell ends (see :func:`claims_html`)."""
        if self._hooked:
            return
        try:
            from IPython import get_ipython
        except ImportError:   # pragma: no cover - IPython comes with the kernel
            return
        shell = get_ipython()
        if shell is None or not hasattr(shell, "kernel"):
            return
        shell.events.register("post_run_cell", self._show_new)
        self._hooked = True

    def _show_new(self, *_):
        new, self._shown = self.claims[self._shown:], len(self.claims)
        if new:
            from IPython.display import HTML, display
            display(HTML(claims_html(new)))

    def claim_table(self, table: str, column: str, cells, claim_id: str, *, discrepancies=None, spreads=None,
                    **kwargs) -> list:
        """Check a computed table against a transcribed one, cell by cell: one claim per cell, in order.

        Parameters
        ----------
        table : str
            The transcribed table, a file stem of ``data/thesis/`` (``"table_4_6"``).
        column : str
            The column of that table holding the printed values.
        cells : iterable of (dict, float)
            For each cell, the column values that select its row (as for :func:`rgo.data.cell`) and the reproduced
            value.
        claim_id : str
            The claims' id, a format string over the selecting columns and ``k``, the cell's place in ``cells``
            (``"table-4.6-W-{input_V:g}V"``, ``"table-5.5-model{exp}-pole{k}"``).
        discrepancies : dict, optional
            ``{claim id: (cause, note)}`` or ``(cause, note, finding)``: the cells expected to disagree, each with
            its cause category (:data:`CAUSES`), its note and, where the finding starts at another claim, that
            claim's id; every other cell is expected to reproduce.
        spreads : sequence of float, optional
            Each cell's ``spread`` (:meth:`claim`), in the order of ``cells``.
        **kwargs
            Passed to every :meth:`claim` (``rel_tol``, ``abs_tol``, ``source``, ``note``...).

        Returns
        -------
        list of Claim
            The claims, in the order of ``cells``.

        Examples
        --------
        >>> L = Ledger("demo", chapter=4, output_dir="unused")
        >>> cs = L.claim_table("table_4_6", "loaded_viscous_torque_Nm", [({"input_V": 7}, 0.0336), ({"input_V": 8}, 0.038)],
        ...                    "demo-{input_V:g}V", discrepancies={"demo-8V": ("digit slip", "0.380 drops a zero")})
        >>> [(c.id, c.status) for c in cs]
        [('demo-7V', 'reproduced'), ('demo-8V', 'discrepancy')]
        """
        discrepancies = dict(discrepancies or {})
        cells = list(cells)
        if spreads is not None and len(spreads) < len(cells):
            raise ClaimError(f"claim_table({table!r}): {len(spreads)} spreads for {len(cells)} cells")
        out = []
        for k, (where, value) in enumerate(cells):
            cid = claim_id.format(k=k, **where)
            note = discrepancies.pop(cid, None)
            extra = dict(kwargs)
            if spreads is not None:
                extra["spread"] = float(spreads[k])
            if note is not None:
                if not (isinstance(note, tuple) and len(note) in (2, 3)):
                    raise ClaimError(f"claim_table({table!r}): discrepancies[{cid!r}] must be (cause, note) or "
                                     "(cause, note, finding)")
                extra.update(expect="discrepancy", cause=note[0], note=note[1])
                if len(note) == 3:
                    extra["finding"] = note[2]
            out.append(self.claim(cid, thesis=_data.cell(table, column, **where), reproduced=value, **extra))
        if discrepancies:
            raise ClaimError(f"claim_table({table!r}): expected discrepancies {sorted(discrepancies)} name no cell")
        return out

    def table(self):
        """Return the claims so far as a pandas DataFrame (for display in the notebook)."""
        import pandas as pd
        return pd.DataFrame([c.row() for c in self.claims], columns=COLUMNS)

    def save(self) -> Path:
        """Write ``<output_dir>/ledger.d/<name>.csv`` and return its path.

        A thesis run also removes a ``<name>.run.json`` left in the same folder by an earlier variant run
        (:func:`rgo.workbook.notebook.start` writes it), so the part is again one that :func:`gather` accepts.
        """
        if not self.claims:
            raise ClaimError(f"ledger {self.name!r} has no claims to save")
        out = Path(self.output_dir) / "ledger.d"
        out.mkdir(parents=True, exist_ok=True)
        target = out / f"{self.name}.csv"
        if self.enforcing:
            (out / f"{self.name}.run.json").unlink(missing_ok=True)
        tmp = target.with_suffix(".csv.tmp")
        with tmp.open("w", newline="", encoding="utf-8") as fh:
            w = csv.DictWriter(fh, fieldnames=COLUMNS, lineterminator="\n")
            w.writeheader()
            for c in self.claims:
                w.writerow(c.row())
        tmp.replace(target)
        _data.wrote(target)
        return target


def misprint_kind(value: float, printed) -> str | None:
    """How a reproduced value misses a printed one, when it misses by a printing slip.

    Parameters
    ----------
    value : float
        The reproduced value.
    printed : rgo.data.Printed
        The printed value (its ``half_ulp`` is half a unit in its last printed digit).

    Returns
    -------
    str or None
        ``"sign slip"`` when only the sign differs (the magnitudes agree to the printed digit), ``"last digit"``
        when the value is one unit off in the last printed digit, ``None`` when it reproduces or misses by more.

    Examples
    --------
    >>> from rgo.data import Printed
    >>> misprint_kind(-0.4312, Printed("0.4312", source="demo")), misprint_kind(0.43128, Printed("0.4312", source="demo"))
    ('sign slip', 'last digit')
    >>> misprint_kind(0.43121, Printed("0.4312", source="demo")) is None
    True
    """
    err, h = abs(value - float(printed)), printed.half_ulp
    if err <= h:
        return None
    if abs(abs(value) - abs(float(printed))) <= h:
        return "sign slip"
    return "last digit" if err <= 2 * h + 1e-12 else None


def claim_anchor(claim_id: str) -> str:
    """The HTML id under which a notebook lists a claim (``"claim-" + id``).

    Parameters
    ----------
    claim_id : str
        The ledger id.

    Returns
    -------
    str
        The HTML id.

    Examples
    --------
    >>> claim_anchor("6.2-g0")
    'claim-6.2-g0'
    """
    return f"claim-{claim_id}"


def claims_html(claims) -> str:
    """The claims a cell recorded, as the line under it: counts by status, then each claim (id, status, values).

    Every claim's row carries its anchor (:func:`claim_anchor`), so that the ledger's links land on the claim
    itself: the book's script (``_static/ledger.js``) opens the fold around the row a link names and highlights it
    (and a browser that opens folds for a fragment does so without it).

    Parameters
    ----------
    claims : list of Claim
        The claims one cell recorded.

    Returns
    -------
    str
        HTML: a folded ``<details>`` line with one anchor per claim.

    Examples
    --------
    >>> L = Ledger("demo", chapter=3, output_dir="unused")
    >>> html = claims_html([L.claim("3.13-mechanical-ratio", reproduced=4450 / 16)])
    >>> '<tr id="claim-3.13-mechanical-ratio"' in html, "1 claim recorded: 1 reproduced" in html
    (True, True)
    """
    import html as _html
    e = _html.escape
    counts = Counter(c.status for c in claims)
    what = ", ".join(counted(counts[s], s) for s in dict.fromkeys((*STATUSES, *VARIANT_STATUSES)) if counts[s])
    rows = []
    for c in claims:
        rep = "" if c.reproduced_value is None else f"{c.reproduced_value:.6g}"
        err = "" if c.rel_error is None else f"{100 * c.rel_error:.3g} %"
        rows.append(f'<tr id="{e(claim_anchor(c.id))}" class="rgo-{e(c.status)}"><td><code>{e(c.id)}</code></td>'
                    f"<td>{e(c.status)}</td>"
                    f"<td>{c.thesis_value:.10g}</td><td>{rep}</td><td>{err}</td><td>{e(c.source)}</td></tr>")
    n = len(claims)
    return (f'<details class="rgo-claims"><summary>{n} claim{"s" if n != 1 else ""} recorded: {what}'
            "</summary><table><tr><th>claim</th><th>status</th><th>thesis</th><th>reproduced</th><th>error</th>"
            f"<th>source</th></tr>{''.join(rows)}</table></details>")


def input_spread(fn, inputs, half_units=None):
    """How far the rounding of printed inputs can move a value computed from them: for each output, half the width
    of its interval over the box of inputs that print the same, to first order.

    Each input is moved by half a unit of its last printed digit, down and up, one at a time; the output's spread is
    the sum over the inputs of the larger of the two moves (a linearised interval bound: exact for an ``fn`` linear
    in its inputs over the box, and the first-order term of the bound otherwise).

    Parameters
    ----------
    fn : callable
        The computation: takes a 1-D float array of the inputs, returns a float or an array of floats.
    inputs : sequence of rgo.data.Printed or float
        The inputs as printed.
    half_units : sequence of float, optional
        Each input's half unit; default: each :class:`rgo.data.Printed`'s ``half_ulp`` (needed for plain floats).

    Returns
    -------
    float or numpy.ndarray
        The spread of ``fn``'s value (its shape), >= 0.

    Raises
    ------
    ValueError
        An input is not a finite number, a half unit is missing or negative, or ``fn`` gives a non-finite value.

    Examples
    --------
    The sum of two numbers printed to two decimals may lie 0.005 + 0.005 either side of the sum of the printed ones:

    >>> from rgo.data import Printed
    >>> x, y = Printed("1.25", source="demo"), Printed("0.50", source="demo")
    >>> round(float(input_spread(lambda v: v[0] + v[1], [x, y])), 12)
    0.01
    """
    import numpy as np
    x = []
    for i, v in enumerate(inputs):
        if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(float(v)):
            raise ValueError(f"inputs[{i}] must be a finite number, got {v!r}")
        x.append(float(v))
    x = np.array(x)
    if half_units is None:
        missing = [i for i, v in enumerate(inputs) if not isinstance(v, _data.Printed)]
        if missing:
            raise ValueError(f"inputs {missing} are plain numbers: give half_units (they have no printed digits)")
        h = np.array([v.half_ulp for v in inputs])
    else:
        h = np.asarray(half_units, dtype=float)
        if h.shape != x.shape or not np.all(np.isfinite(h)) or np.any(h < 0):
            raise ValueError(f"half_units must be {x.size} finite numbers >= 0, got {half_units!r}")
    base = np.asarray(fn(x), dtype=float)
    if not np.all(np.isfinite(base)):
        raise ValueError("fn gives a non-finite value at the printed inputs")
    total = np.zeros_like(base)
    for i in range(x.size):
        moves = []
        for sign in (-1.0, 1.0):
            xi = x.copy()
            xi[i] += sign * h[i]
            moves.append(np.abs(np.asarray(fn(xi), dtype=float) - base))
        total = total + np.maximum(*moves)
    if not np.all(np.isfinite(total)):
        raise ValueError("fn gives a non-finite value inside the rounding box of its inputs")
    return float(total) if total.ndim == 0 else total


def outside(value, printed, spread=0.0) -> bool:
    """Whether ``value`` +- ``spread`` misses the interval ``printed`` stands for (its half unit): the test that
    makes a claim a discrepancy, for a notebook that writes its expectation from the numbers.

    Parameters
    ----------
    value : float
        The recomputed value.
    printed : rgo.data.Printed
        The printed value.
    spread : float
        The recomputed value's spread (:func:`input_spread`).

    Returns
    -------
    bool
        True when the two intervals do not overlap.

    Examples
    --------
    >>> from rgo.data import Printed
    >>> outside(0.7912, Printed("0.7906", source="demo"), 0.0005), outside(0.7912, Printed("0.7906", source="demo"))
    (True, True)
    >>> outside(0.7912, Printed("0.7906", source="demo"), 0.001)
    False
    """
    return abs(float(value) - float(printed)) > (printed.half_ulp + float(spread)) * (1 + 1e-12)


def named_spread(fn, **inputs):
    """:func:`input_spread` over named printed inputs, each a :class:`rgo.data.Printed` or a sequence of them (a
    table's column, :func:`rgo.data.column`).

    Parameters
    ----------
    fn : callable
        The computation: called with the same names, each a float (a ``Printed`` given) or a 1-D float array (a
        sequence given); returns a float or an array of floats.
    **inputs : rgo.data.Printed or sequence of rgo.data.Printed
        The inputs as printed.

    Returns
    -------
    float or numpy.ndarray
        The spread of ``fn``'s value, as :func:`input_spread` gives it.

    Raises
    ------
    ValueError
        No input is given, an input is not printed (a plain number has no printed digits), or as
        :func:`input_spread`.

    Examples
    --------
    A product of a printed number and a column printed to one decimal:

    >>> from rgo.data import Printed
    >>> k = Printed("2.0", source="demo")
    >>> xs = [Printed("1.5", source="demo"), Printed("3.0", source="demo")]
    >>> round(float(named_spread(lambda k, xs: k * xs.sum(), k=k, xs=xs)), 12)
    0.425
    """
    if not inputs:
        raise ValueError("named_spread needs at least one printed input")
    flat, shape = [], []
    for name, v in inputs.items():
        many = not isinstance(v, numbers.Real)
        items = list(v) if many else [v]
        if many and not items:
            raise ValueError(f"{name} must hold at least one printed number, got an empty sequence")
        bad = [x for x in items if not isinstance(x, _data.Printed)]
        if bad:
            raise ValueError(f"{name} must be printed numbers (rgo.data.Printed), got {bad[0]!r}")
        flat += items
        shape.append((name, len(items), many))

    def call(x):
        args, k = {}, 0
        for name, n, many in shape:
            args[name] = x[k:k + n] if many else float(x[k])
            k += n
        return fn(**args)
    return input_spread(call, flat)


def thesis_chapter(source: str) -> str:
    """The thesis chapter a claim's source points into, from its first section, table, equation or figure number
    (a notebook may claim numbers of several chapters: Chapter 3's holds §4.2.6 and §6.7).

    Parameters
    ----------
    source : str
        A claim's source (``"§6.7 (OCR line 2552)"``, ``"Tables 6.1-6.3 (OCR line 2580)"``).

    Returns
    -------
    str
        The chapter (``"6"``), or ``""`` when the source names no numbered place.

    Examples
    --------
    >>> thesis_chapter("§4.12 (OCR line 1622)"), thesis_chapter("Tables 6.1-6.3 (OCR line 2580)")
    ('4', '6')
    >>> thesis_chapter("Table 3.1 row 3 (OCR line 423)"), thesis_chapter("eq 4.33"), thesis_chapter("a data sheet")
    ('3', '4', '')
    """
    m = re.search(r"(?:§|\b(?:Tables?|eqs?|Figs?|Example|Appendix)\s*)([0-9]+)\b", str(source))
    return m.group(1) if m else ""


def read(file) -> list[dict]:
    """Read a ledger CSV (a part or the gathered ledger) into a list of rows.

    Parameters
    ----------
    file : path-like
        A ledger CSV.

    Returns
    -------
    list of dict
        One dict per claim, the columns as keys.

    Raises
    ------
    rgo.data.DataFileError
        The file is missing, its header is not the ledger's, or a status is unknown.
    """
    p = Path(file)
    if not p.is_file():
        raise _data.DataFileError(f"{p}: ledger file not found")
    with p.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
        fh.seek(0)
        header = next(csv.reader(fh), [])
    if header != COLUMNS:
        raise _data.DataFileError(f"{p} line 1: not a ledger header: {header}")
    for i, r in enumerate(rows, start=2):
        if r["status"] not in STATUSES + VARIANT_STATUSES:
            raise _data.DataFileError(f"{p} line {i}: unknown status {r['status']!r}")
    return rows


def gather(parts, csv_out, md_out) -> list[dict]:
    """Gather ledger parts into one CSV and one Markdown report.

    Parts are taken in the order of their file names (the chapter-ordered
    notebook names), so a parallel build gives the same ledger as a serial one.

    Parameters
    ----------
    parts : list of path-like
        The notebooks' ledger parts (``ledger.d/<nb>.csv``).
    csv_out : path-like
        The gathered ledger to write.
    md_out : path-like
        Its Markdown report to write.

    Returns
    -------
    list of dict
        The gathered rows.
    """
    rows, seen = [], {}
    for part in sorted(Path(p) for p in parts):
        if part.with_name(part.stem + ".run.json").exists():
            raise ClaimError(f"{part} comes from a variant run (see {part.stem}.run.json): its claims were not "
                             "enforced, so it cannot enter the thesis's ledger; re-run the notebook with the defaults")
        for r in read(part):
            if r["status"] not in STATUSES:
                raise ClaimError(f"{part}: claim {r['id']!r} has the variant status {r['status']!r}: it comes from a "
                                 "variant run and cannot enter the thesis's ledger")
            if r["id"] in seen:
                raise ClaimError(f"claim id {r['id']!r} appears in both {seen[r['id']]} and {part.name}")
            seen[r["id"]] = part.name
            rows.append(r)
    check_findings(rows)
    csv_out, md_out = Path(csv_out), Path(md_out)
    csv_out.parent.mkdir(parents=True, exist_ok=True)
    with csv_out.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    md_out.write_text(markdown(rows), encoding="utf-8")
    return rows


def check_findings(rows) -> None:
    """Every discrepancy's finding names a discrepancy of the ledger that is its own finding (where the error
    starts); no other claim names one.

    Parameters
    ----------
    rows : list of dict
        The ledger's rows.

    Raises
    ------
    ClaimError
        A finding names no discrepancy, or one that points on to another.

    Examples
    --------
    >>> rows = [{"id": "a", "status": "discrepancy", "finding": "a"}, {"id": "b", "status": "discrepancy", "finding": "a"}]
    >>> check_findings(rows)
    >>> check_findings(rows + [{"id": "c", "status": "discrepancy", "finding": "b"}])
    Traceback (most recent call last):
    ...
    rgo.workbook.ledger.ClaimError: claim 'c': its finding 'b' is not a discrepancy that starts a finding
    """
    origins = {r["id"] for r in rows if r["status"] == "discrepancy" and r["finding"] == r["id"]}
    for r in rows:
        if r["status"] != "discrepancy":
            if r["finding"]:
                raise ClaimError(f"claim {r['id']!r}: a {r['status']} claim names the finding {r['finding']!r}")
        elif r["finding"] not in origins:
            raise ClaimError(f"claim {r['id']!r}: its finding {r['finding']!r} is not a discrepancy that starts a "
                             "finding")


def _chapter_key(ch: str):
    return (int(ch), ch) if ch.isdigit() else (10 ** 6, ch)


def markdown(rows: list[dict]) -> str:
    """Render ledger rows as a readable Markdown report with counts per chapter.

    Parameters
    ----------
    rows : list of dict
        Ledger rows (:func:`read`).

    Returns
    -------
    str
        The report.

    Examples
    --------
    >>> print(markdown([]).splitlines()[0])
    # Claims ledger
    """
    chapters = sorted({r["chapter"] for r in rows}, key=_chapter_key)
    count = Counter((r["chapter"], r["status"]) for r in rows)
    out = ["# Claims ledger", "",
           "Every number of the thesis that the workbook recomputes, with its status: "
           "`reproduced` (agrees within what the printing allows: the printed value's last digit and the rounding "
           "of the printed inputs), `approximate` (agrees only within a wider tolerance, whose reason the note "
           "gives), `discrepancy` (does not; the note gives the cause), `unverifiable` (nothing printed allows a "
           "recomputation), `input` (a printed number used as an input, not checked); and its basis, what the "
           "recomputation rests on (the printed numbers, a reconstruction, synthetic data, a simulation).", "",
           "| chapter | " + " | ".join(STATUSES) + " | total |", "|---|" + "---:|" * (len(STATUSES) + 1)]
    for ch in chapters:
        n = [count[(ch, s)] for s in STATUSES]
        out.append(f"| {ch} | " + " | ".join(map(str, n)) + f" | {sum(n)} |")
    n = [sum(count[(ch, s)] for ch in chapters) for s in STATUSES]
    out.append("| **all** | " + " | ".join(map(str, n)) + f" | {sum(n)} |")

    def esc(s):
        return s.replace("|", "\\|").replace("\n", " ")
    for ch in chapters:
        out += ["", f"## Chapter {ch}", "",
                "| id | source | quantity | thesis | reproduced | rel. error | tolerance | status | basis | cause | note |",
                "|---|---|---|---:|---:|---:|---|---|---|---|---|"]
        for r in rows:
            if r["chapter"] != ch:
                continue
            unit = "" if r["unit"] in ("", "-") else " " + r["unit"]
            rel = f"{float(r['rel_error']):.2%}" if r["rel_error"] else ""
            rep = r["reproduced_value"] + unit if r["reproduced_value"] else ""
            out.append(f"| {r['id']} | {esc(r['source'])} | {esc(r['quantity'])} | {r['thesis_value']}{unit} | "
                       f"{rep} | {rel} | {esc(r['tolerance'])} | {r['status']} | {esc(r['basis'])} | {r['cause']} | {esc(r['note'])} |")
    return "\n".join(out) + "\n"


def main(argv=None, prog="python -m rgo ledger") -> int:
    """Command line: ``python -m rgo ledger gather ...``.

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
    sub = p.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("gather", help="gather ledger parts into ledger.csv and ledger.md")
    g.add_argument("parts", nargs="+", help="ledger part CSV files (build/ledger.d/*.csv)")
    g.add_argument("--csv", required=True)
    g.add_argument("--md", required=True)
    g.add_argument("--quiet", action="store_true", help="print nothing on success")
    a = p.parse_args(argv)
    try:
        rows = gather(a.parts, a.csv, a.md)
    except (ClaimError, _data.DataFileError) as exc:
        print(f"rgo.workbook.ledger: {exc}", file=sys.stderr)
        return 1
    c = Counter(r["status"] for r in rows)
    if a.quiet:
        return 0
    print(f"ledger: {len(rows)} claims (" + ", ".join(f"{c[s]} {s}" for s in STATUSES) + f") -> {a.csv}")
    return 0

