"""The generators behind ``make data``: synthetic stand-ins for the thesis's lost recordings.

Each generator is registered in :data:`GENERATORS` under the file it writes in
``data/synthetic/``; ``python -m rgo.synthetic`` (``make data``) runs them all
with their fixed seeds.  Only ``make data`` writes into ``data/``.  No chapter
needs a recording yet (Chapter 3 is arithmetic), so the registry is empty.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import data as _data

#: file name in data/synthetic/ -> function(path) that writes it
GENERATORS: dict = {}


def generate(out_dir=None) -> list[Path]:
    """Run every registered generator into ``out_dir`` (default ``data/synthetic/``).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     generate(d)
    []
    """
    out = Path(out_dir) if out_dir is not None else _data.root() / "synthetic"
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, fn in sorted(GENERATORS.items()):
        target = out / name
        fn(target)
        written.append(target)
    return written


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m rgo.synthetic", description=__doc__.splitlines()[0])
    p.add_argument("--out", default=None, help="folder to write (default: data/synthetic/)")
    a = p.parse_args(argv)
    files = generate(a.out)
    print(f"synthetic data: {len(files)} file(s) written" + "".join(f"\n  {f}" for f in files))
    return 0


if __name__ == "__main__":
    sys.exit(main())
