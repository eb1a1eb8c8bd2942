"""CSV text of the library's writers into numpy arrays or pandas DataFrames.

The numbers are written with 17 significant digits, so every float read back here is
the double the C++ side held. An empty numeric field (a quantity that does not exist
at that point) becomes NaN.
"""

import csv
import io

import numpy as np

try:  # pandas is optional: without it tables are numpy structured arrays
    import pandas as _pd
except ImportError:  # pragma: no cover - depends on the installation
    _pd = None


def _column(values):
    """A column as float64 when every non-empty field is a number, else as str."""
    try:
        return np.array([float(v) if v != "" else np.nan for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=object if not values else str)


def columns(text):
    """CSV text -> (header list, dict name -> numpy array)."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return [], {}
    header, body = rows[0], rows[1:]
    return header, {name: _column([r[i] if i < len(r) else "" for r in body]) for i, name in enumerate(header)}


def structured(text):
    """CSV text -> numpy structured array (one field per column)."""
    header, cols = columns(text)
    n = len(next(iter(cols.values()))) if cols else 0
    dtype = []
    for name in header:
        c = cols[name]
        dtype.append((name, c.dtype if c.dtype.kind == "f" else object))
    out = np.empty(n, dtype=dtype)
    for name in header:
        out[name] = cols[name]
    return out


def table(text):
    """CSV text -> pandas DataFrame when pandas is installed, else a structured array."""
    if _pd is not None:
        header, cols = columns(text)
        return _pd.DataFrame({name: cols[name] for name in header}, columns=header)
    return structured(text)
