"""Finding and reading the workbook's data: the thesis's transcribed numbers and the synthetic recordings.

Every file is found through :func:`path`, never through a path relative to a
notebook.  The transcribed thesis data in ``data/thesis/`` are small CSV files:
lines starting with ``#`` say what the file is and where it comes from, the
first other line is the header.  Columns named in :data:`TEXT_COLUMNS` hold
text; every other column must hold a number in every row, and a file that
breaks this is reported by name and line.
"""

from __future__ import annotations

import csv
import math
import os
from functools import lru_cache
from pathlib import Path

import pandas as pd

#: Columns that hold text; all other columns of a thesis CSV must be numeric.
TEXT_COLUMNS = frozenset(
    {"id", "chapter", "quantity", "unit", "source", "note", "name", "kind", "direction",
     "controller", "symbol", "poly", "matrix", "form", "coefficient"}
)


class DataFileError(ValueError):
    """A file in ``data/`` is missing or malformed; the message names the file and line."""


def root() -> Path:
    """Return the workbook's ``data/`` folder.

    The folder beside the installed ``rgo`` package is used (in this working tree: ``data/``; in the wheel
    the live book installs in the browser, :mod:`rgo.workbook.lite`: ``rgo/_data/``, a copy of it), unless the
    environment variable ``RGO_DATA`` names another one.

    Returns
    -------
    pathlib.Path
        The ``data/`` folder of the repository.

    Examples
    --------
    >>> (root() / "thesis").is_dir()
    True
    """
    env = os.environ.get("RGO_DATA")
    packaged = Path(__file__).resolve().parent / "_data"
    base = Path(env) if env else packaged if packaged.is_dir() else Path(__file__).resolve().parent.parent / "data"
    if not base.is_dir():
        raise DataFileError(f"data folder not found: {base} (set RGO_DATA to the workbook's data/ folder)")
    return base


def path(*parts: str) -> Path:
    """Return the path of a file under ``data/``, checking that it exists.

    Parameters
    ----------
    *parts : str
        Path components below ``data/``, e.g. ``("thesis", "table_3_2.csv")``.

    Returns
    -------
    pathlib.Path
        The file's absolute path.

    Examples
    --------
    >>> path("thesis", "table_3_2.csv").name
    'table_3_2.csv'
    >>> path("thesis", "no_such_file.csv")
    Traceback (most recent call last):
    ...
    rgo.data.DataFileError: data file not found: data/thesis/no_such_file.csv
    """
    p = root().joinpath(*parts)
    if not p.is_file():
        raise DataFileError(f"data file not found: data/{'/'.join(parts)}")
    if p not in USED:
        USED.append(p)
    return p


#: Every file of ``data/`` this process found through :func:`path`, in order: a run's inputs (``make`` re-runs a
#: notebook when one of them changes; :func:`rgo.workbook.runner.write_deps`).
USED: list = []
#: Every file a notebook wrote (figures, tables, controllers, its ledger part), recorded by :func:`wrote`.
WRITTEN: list = []
#: The notebook running and, in a variant run, what differs from the thesis (set by :func:`rgo.workbook.notebook.start`),
#: for outputs that say where they were drawn and whose numbers they show.
RUN: dict = {"notebook": None, "variant": None}


def wrote(*paths) -> None:
    """Record files a run wrote, so that ``make`` knows a notebook's outputs and re-runs it when one is deleted.

    Parameters
    ----------
    *paths : str or path-like
        The files written.

    Examples
    --------
    >>> wrote("build/figures/fig_3_7.png")
    >>> WRITTEN[-1].name
    'fig_3_7.png'
    """
    for q in paths:
        q = Path(q).resolve()
        if q not in WRITTEN:
            WRITTEN.append(q)


def _number(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(text)
    return value


class _Shared(tuple):
    """An immutable ``attrs`` entry that pandas need not copy.

    pandas deep-copies a frame's ``attrs`` into every frame derived from it (each column taken, each slice); for a
    recording of thousands of rows, copying its rows' text cost seconds a notebook.
    """

    def __copy__(self):
        return self

    def __deepcopy__(self, memo):
        return self


def read_csv(file: str | os.PathLike, *, display_name: str | None = None) -> pd.DataFrame:
    """Read one transcribed CSV, checking every line.

    Parameters
    ----------
    file : str or path-like
        The CSV file.  Lines starting with ``#`` are comments.
    display_name : str, optional
        The name used in error messages (default: the file's path).

    Returns
    -------
    pandas.DataFrame
        Text columns (:data:`TEXT_COLUMNS`) as ``str``, the others as ``float``.
        ``df.attrs["comments"]`` holds the comment lines, ``df.attrs["lines"]``
        the file line number of each row and ``df.attrs["raw"]`` each row's text.

    Raises
    ------
    DataFileError
        The file is missing, empty, has a row of the wrong length, an empty or
        non-numeric cell in a numeric column, or a duplicated column name.
    """
    p = Path(file)
    name = display_name or str(p)
    if not p.is_file():
        raise DataFileError(f"{name}: file not found")
    st = p.stat()
    return _parsed(str(p.resolve()), name, st.st_mtime_ns, st.st_size).copy(deep=True)


@lru_cache(maxsize=64)
def _parsed(path: str, name: str, mtime_ns: int, size: int) -> pd.DataFrame:
    """:func:`read_csv`'s reading of one file, kept while the file is unchanged (its modification time and size are
    part of the key): the graders and the notebooks read the same recordings many times. The caller gets a copy."""
    p = Path(path)
    comments, header, rows, lines, raw = [], None, [], [], []
    with p.open(newline="", encoding="utf-8") as fh:
        for lineno, fields in enumerate(csv.reader(fh), start=1):
            if not fields or (len(fields) == 1 and not fields[0].strip()):
                continue
            if fields[0].lstrip().startswith("#"):
                comments.append(",".join(fields).lstrip("# ").rstrip())
                continue
            fields = [f.strip() for f in fields]
            if header is None:
                if len(set(fields)) != len(fields):
                    raise DataFileError(f"{name} line {lineno}: duplicated column name in header {fields}")
                header = fields
                continue
            if len(fields) != len(header):
                raise DataFileError(
                    f"{name} line {lineno}: {len(fields)} fields, the header has {len(header)}")
            row = {}
            for col, text in zip(header, fields):
                if col in TEXT_COLUMNS:
                    row[col] = text
                    continue
                try:
                    row[col] = _number(text)
                except ValueError:
                    raise DataFileError(
                        f"{name} line {lineno}: column '{col}' holds {text!r}, which is not a finite number"
                    ) from None
            rows.append(row)
            lines.append(lineno)
            raw.append(fields)
    if header is None:
        raise DataFileError(f"{name}: no header line")
    if not rows:
        raise DataFileError(f"{name}: header but no data rows")
    df = pd.DataFrame(rows, columns=header)
    df.attrs["comments"] = _Shared(comments)
    df.attrs["lines"] = _Shared(lines)
    df.attrs["raw"] = _Shared(tuple(r) for r in raw)   # the cells' text as printed (for the printed-precision tolerance)
    df.attrs["file"] = name
    return df


def thesis_table(name: str) -> pd.DataFrame:
    """Read a transcribed thesis table from ``data/thesis/<name>.csv``.

    Parameters
    ----------
    name : str
        File stem, e.g. ``"table_3_2"`` or ``"chapter3_inputs"``.

    Returns
    -------
    pandas.DataFrame
        The rows as printed, with the file's comments in ``attrs``.

    Examples
    --------
    >>> t = thesis_table("table_3_2")
    >>> list(t.columns)
    ['lever_radius_mm', 'hip_torque_Nm', 'line']
    >>> t.lever_radius_mm.tolist()
    [50.0, 60.0, 70.0, 80.0, 100.0]
    """
    if not isinstance(name, str) or not name:
        raise ValueError(f"name must be a non-empty file stem, got {name!r}")
    return read_csv(path("thesis", f"{name}.csv"), display_name=f"data/thesis/{name}.csv").copy()


class Printed(float):
    """A number as the thesis prints it: a float that remembers its source.

    Parameters
    ----------
    text : str or float
        The number as printed (its digits give the printed precision).
    source : str
        Where the thesis prints it (chapter, section, table or equation; OCR line).
    unit : str
        Its unit as printed (``""`` for none).
    quantity : str
        What the number is.

    Attributes
    ----------
    text : str
        The digits as printed (used for the printed-precision tolerance).
    source : str
        Where the thesis prints it (section, equation or table, and OCR line).
    unit, quantity : str
        Its unit and what it is.

    Examples
    --------
    >>> v = Printed("574.5", source="§3.13 b", unit="N", quantity="axial force")
    >>> float(v), v.half_ulp
    (574.5, 0.05)
    """

    def __new__(cls, text, *, source, unit="", quantity=""):
        obj = super().__new__(cls, _number(str(text)))
        obj.text, obj.source, obj.unit, obj.quantity = str(text).strip(), source, unit, quantity
        return obj

    @property
    def half_ulp(self) -> float:
        """Half a unit in the last printed digit: how far a value may be and still print the same."""
        mantissa = self.text.lower().split("e")[0]
        exp = int(self.text.lower().split("e")[1]) if "e" in self.text.lower() else 0
        decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
        return 0.5 * 10.0 ** (exp - decimals)


@lru_cache(maxsize=None)
def _printed_rows() -> dict:
    file = path("thesis", "printed_values.csv")
    out = {}
    with file.open(newline="", encoding="utf-8") as fh:
        rows = [r for r in csv.reader(fh)]
    header = None
    for lineno, fields in enumerate(rows, start=1):
        if not fields or fields[0].lstrip().startswith("#"):
            continue
        fields = [f.strip() for f in fields]
        if header is None:
            header = fields
            need = {"id", "chapter", "quantity", "value", "unit", "source"}
            if not need <= set(header):
                raise DataFileError(
                    f"data/thesis/printed_values.csv line {lineno}: header lacks {sorted(need - set(header))}")
            continue
        if len(fields) != len(header):
            raise DataFileError(
                f"data/thesis/printed_values.csv line {lineno}: {len(fields)} fields, the header has {len(header)}")
        rec = dict(zip(header, fields))
        try:
            _number(rec["value"])
        except ValueError:
            raise DataFileError(
                f"data/thesis/printed_values.csv line {lineno}: value {rec['value']!r} is not a finite number"
            ) from None
        if rec["id"] in out:
            raise DataFileError(f"data/thesis/printed_values.csv line {lineno}: id {rec['id']!r} repeated")
        rec["file_line"] = lineno
        out[rec["id"]] = rec
    return out


def printed(claim_id: str) -> Printed:
    """Return a scalar the thesis prints, from ``data/thesis/printed_values.csv``.

    Parameters
    ----------
    claim_id : str
        The value's id in that file, e.g. ``"3.13-axial-force"``.

    Returns
    -------
    Printed
        The value with its source, unit and quantity.

    Examples
    --------
    >>> v = printed("3.13-axial-force")
    >>> float(v), v.unit
    (574.5, 'N')
    """
    rows = _printed_rows()
    if claim_id not in rows:
        raise KeyError(f"no printed value with id {claim_id!r} in data/thesis/printed_values.csv")
    r = rows[claim_id]
    return Printed(r["value"], source=r["source"], unit=r["unit"], quantity=r["quantity"])


def printed_ids(chapter: str | int | None = None) -> list[str]:
    """List the ids in ``printed_values.csv`` (of one chapter if given).

    Parameters
    ----------
    chapter : str or int, optional
        Only this chapter's ids.

    Returns
    -------
    list of str
        The ids, in file order.

    Examples
    --------
    >>> "3.13-axial-force" in printed_ids(3)
    True
    """
    rows = _printed_rows()
    return [k for k, r in rows.items() if chapter is None or r["chapter"] == str(chapter)]


def cell(table: str, column: str, **where) -> Printed:
    """Return one printed cell of a transcribed thesis table, as a :class:`Printed`.

    Parameters
    ----------
    table : str
        File stem in ``data/thesis/``.
    column : str
        The column holding the value.
    **where
        Column values that select exactly one row.

    Returns
    -------
    Printed
        The cell's value with its source, unit and quantity.

    Examples
    --------
    >>> v = cell("table_3_2", "hip_torque_Nm", lever_radius_mm=70)
    >>> float(v), v.source
    (43.7, 'Table 3.2 (OCR line 549)')
    """
    df = thesis_table(table)
    if column not in df.columns:
        raise KeyError(f"data/thesis/{table}.csv has no column {column!r}; it has {list(df.columns)}")
    mask = pd.Series(True, index=df.index)
    for k, v in where.items():
        if k not in df.columns:
            raise KeyError(f"data/thesis/{table}.csv has no column {k!r}")
        mask &= df[k] == v
    hits = df.index[mask].tolist()
    if len(hits) != 1:
        raise KeyError(f"data/thesis/{table}.csv: {where} selects {len(hits)} rows, not one")
    at = ", ".join(f"{k}={v:g}" if isinstance(v, (int, float)) else f"{k}={v}" for k, v in where.items())
    return _printed_at(df, table, hits[0], column, f"{column} at {at}")


def _printed_at(df, table, i, column, quantity) -> Printed:
    """Row ``i``'s cell of ``column`` as printed, its source the table's title and the row's OCR line."""
    src = next((c for c in df.attrs["comments"] if c), table).split(":")[0]
    where_line = f" (OCR line {int(df['line'][i])})" if "line" in df.columns else ""
    return Printed(df.attrs["raw"][i][list(df.columns).index(column)], source=f"{src}{where_line}",
                   unit=_unit_of(column), quantity=quantity)


def column(table: str, name: str) -> list:
    """Return a column of a transcribed thesis table as printed: one :class:`Printed` per row, in the table's order.

    Parameters
    ----------
    table : str
        File stem in ``data/thesis/``.
    name : str
        The column.

    Returns
    -------
    list of Printed
        Each row's value with its digits as printed (so its half unit), its source and unit.

    Examples
    --------
    >>> v = column("table_4_4", "current_A")
    >>> float(v[0]), v[0].half_ulp, v[0].source
    (0.14, 0.005, 'Table 4.4 (OCR line 849)')
    """
    df = thesis_table(table)
    if name not in df.columns:
        raise KeyError(f"data/thesis/{table}.csv has no column {name!r}; it has {list(df.columns)}")
    out = []
    for i in range(len(df)):
        try:
            out.append(_printed_at(df, table, i, name, f"{name}, row {i + 1}"))
        except ValueError:
            raise ValueError(f"data/thesis/{table}.csv column {name!r} row {i + 1}: "
                             f"{df.attrs['raw'][i][list(df.columns).index(name)]!r} is not a printed number") from None
    return out


def _unit_of(column: str) -> str:
    units = {"mm": "mm", "Nm": "N m", "N": "N", "rpm": "rpm", "V": "V", "A": "A", "rad_s": "rad/s",
             "s": "s", "Hz": "Hz", "dB": "dB", "deg": "deg", "Nms_rad": "N m s/rad"}
    for suffix, unit in sorted(units.items(), key=lambda kv: -len(kv[0])):
        if column.endswith("_" + suffix):
            return unit
    return ""


def inputs(name: str) -> dict:
    """Read a ``name,value,unit,source,line`` file of thesis inputs into ``{name: Printed}``.

    Parameters
    ----------
    name : str
        File stem in ``data/thesis/`` (``"chapter3_inputs"``).

    Returns
    -------
    dict
        ``{name: Printed}``, one entry per row.

    Examples
    --------
    >>> p = inputs("chapter3_inputs")
    >>> float(p["motor_no_load_speed_rpm"]), p["motor_no_load_speed_rpm"].source
    (4450.0, '§3.13 (EC 040/70/38), OCR line 447')
    """
    df = thesis_table(name)
    missing = {"name", "value", "unit", "source", "line"} - set(df.columns)
    if missing:
        raise DataFileError(f"data/thesis/{name}.csv line 1: header lacks {sorted(missing)}")
    col = list(df.columns).index("value")
    out = {}
    for i, r in df.iterrows():
        if r["name"] in out:
            raise DataFileError(f"data/thesis/{name}.csv line {df.attrs['lines'][i]}: name {r['name']!r} repeated")
        out[r["name"]] = Printed(df.attrs["raw"][i][col], source=f"{r['source']}, OCR line {int(r['line'])}",
                                 unit=r["unit"], quantity=r["name"])
    return out


def closed_loop_roots() -> list:
    """The roots of the closed-loop polynomial T(z^-1) that §6.8 chose: the one home of the design's roots.

    Returns
    -------
    list
        [0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j] as transcribed in ``data/thesis/design_inputs.csv``: the real
        roots as floats, the pair as complex numbers.

    Examples
    --------
    >>> closed_loop_roots()
    [0.86, 0.77, -0.5, (0.6+0.5j), (0.6-0.5j)]
    """
    p = {k: float(v) for k, v in inputs("design_inputs").items()}
    pair = complex(p["T_pair_re"], p["T_pair_im"])
    return [p["T_root_1"], p["T_root_2"], p["T_root_3"], pair, pair.conjugate()]


def sampling_time() -> float:
    """The sampling time of the orthosis models and their controllers, s (§5.1.2: 40 ms).

    Returns
    -------
    float
        0.04, as transcribed in ``data/thesis/design_inputs.csv``.

    Examples
    --------
    >>> sampling_time()
    0.04
    """
    return float(inputs("design_inputs")["sampling_time_s"])


#: The workbook's corrections of Table 5.3's printed models, with the evidence for each (the ledger records the
#: finding under the claim named): only model 5 needs one.
TABLE_5_3_CORRECTIONS = {
    5: {"coefficients": {"a2": -1.0143}, "claim": "table-5.5-model5-pole0",
        "reason": "the printed model 5 is unstable (a pole at 1.0056); with a2 = -1.0143, the printed -1.0412 with two "
                  "digits swapped, its poles and DC gain are exactly those of Table 5.5"},
}


def orthosis_model(exp: int, *, corrected: bool = True):
    """Model ``exp`` (1-5) of Table 5.3 as (A, B): as printed, or with the workbook's correction where it has one.

    The one home of the thesis's orthosis models: the chapters, the explorer, the graders and the synthetic
    recordings (:mod:`rgo.workbook.synthetic`) all take them from here.  The corrections and their reasons are
    :data:`TABLE_5_3_CORRECTIONS`.

    Parameters
    ----------
    exp : int
        The experiment (1-5).
    corrected : bool
        Apply the correction listed for this model (default); ``False`` gives the row exactly as printed.

    Returns
    -------
    tuple of numpy.ndarray
        ``A`` (monic, ascending powers of z^-1) and ``B`` (its two-sample delay as leading zeros).

    Examples
    --------
    >>> float(orthosis_model(5)[0][1]), float(orthosis_model(5, corrected=False)[0][1])
    (-1.0143, -1.0412)
    """
    fix = TABLE_5_3_CORRECTIONS.get(exp)
    return table_5_3_model(exp, fix["coefficients"] if (fix and corrected) else None)


def table_5_3_model(exp: int, corrections: dict | None = None):
    """Model ``exp`` (1-5) of Table 5.3 as (A, B) in the workbook's convention: A = 1 + a2 z^-1 + ..., B = b2 z^-2 + ...

    Parameters
    ----------
    exp : int
        The experiment (1-5).
    corrections : dict, optional
        Coefficients to replace, e.g. ``{"a2": -1.0143}`` (:func:`orthosis_model` applies the workbook's own).

    Returns
    -------
    tuple of numpy.ndarray
        ``A`` and ``B``.

    Examples
    --------
    >>> A, B = table_5_3_model(1)
    >>> A.tolist(), B.tolist()
    ([1.0, -1.7167, 0.752, 0.3061, -0.3341], [0.0, 0.0, 0.0743, 0.0285, 0.0291, 0.0432])
    """
    t = thesis_table("table_5_3")
    if exp not in t.exp.tolist():
        raise ValueError(f"exp must be one of the models of Table 5.3 (1-5), got {exp!r}")
    r = t[t.exp == exp].iloc[0].to_dict()
    r.update(corrections or {})
    import numpy as np
    return (np.array([1.0, r["a2"], r["a3"], r["a4"], r["a5"]]),
            np.array([0.0, 0.0, r["b2"], r["b3"], r["b4"], r["b5"]]))


def printed_controller(name: str):
    """A controller of Tables 6.1-6.3 as printed: (F, G, P) arrays (``name`` "min" or "np0".."np7").

    Entries the OCR lost are NaN.

    Parameters
    ----------
    name : str
        ``"min"`` or ``"np0"`` .. ``"np7"``.

    Returns
    -------
    tuple of numpy.ndarray
        (F, G, P) as printed; P is empty for the minimal order.

    Examples
    --------
    >>> F, G, P = printed_controller("min")
    >>> F.tolist(), P.size
    ([1.0, 0.3867, 0.2367, 0.1606, 0.0957], 0)
    """
    import numpy as np
    t = thesis_table("tables_6_1_to_6_3")
    sub = t[t.controller == name]
    if sub.empty:
        raise ValueError(f"no controller {name!r} in Tables 6.1-6.3 (use 'min' or 'np0'..'np7')")
    out = []
    for poly in ("F", "G", "P"):
        s = sub[sub.poly == poly]
        arr = np.full(int(s["index"].max()) + 1 if len(s) else 0, np.nan)
        arr[s["index"].astype(int).to_numpy()] = s.value.to_numpy()
        out.append(arr)
    return tuple(out)


#: The sampling time of the orthosis models and their controllers, s (§5.1.2; :func:`sampling_time`): the default
#: ``Ts`` of the methods.
TS = sampling_time()
