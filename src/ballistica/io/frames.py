"""Tables of many flights: pandas DataFrames, Parquet and CSV files.

A table is a mapping of equal-length columns with a unit per column ('' for none)
and metadata (what it was computed from).  :func:`to_dataframe` makes a DataFrame
whose ``attrs`` hold ``units`` and ``metadata``; :func:`write_table` writes Parquet
(pyarrow; the units and metadata go into the file's schema metadata under the key
``ballistica``, so :func:`read_table` gives them back) or CSV (floats in repr
precision, so they read back to the same bits; the unit is in each column's name).
pandas and pyarrow are optional dependencies, imported here on first use.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import InputError

__all__ = ["to_dataframe", "write_table", "read_table", "check_writable", "TABLE_FORMATS"]

TABLE_FORMATS = (".parquet", ".csv")
_KEY = b"ballistica"


def _pandas():
    try:
        import pandas as pd
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError('tables of flights need pandas: pip install "ballistica[sweep]"') from exc
    return pd


def to_dataframe(columns: Mapping[str, np.ndarray], units: Mapping[str, str] | None = None,
                 metadata: Mapping[str, Any] | None = None):
    """A DataFrame of the columns; text columns become pandas strings."""
    pd = _pandas()
    data = {}
    for name, col in columns.items():
        arr = np.asarray(col)
        data[name] = arr.astype(object) if arr.dtype.kind == "U" else arr
        if arr.dtype.kind in "UO" and name in ("status", "ended_by"):
            data[name] = pd.Categorical(data[name])  # few distinct values: small, fast
    df = pd.DataFrame(data)
    df.attrs["units"] = {k: v for k, v in (units or {}).items() if k in df.columns}
    df.attrs["metadata"] = dict(metadata or {})
    return df


def _format(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in TABLE_FORMATS:
        raise InputError("--out", str(path), "a file ending in " + " or ".join(TABLE_FORMATS))
    return suffix


def check_writable(path: str | Path, field: str = "path") -> Path:
    """Refuse, before any work, an output ``path`` that cannot be written: a directory,
    an existing file without write permission, or a place whose nearest existing
    directory cannot take new entries (missing directories below it are made when
    the file is written).  InputError names ``field``."""
    path = Path(path)
    if path.is_dir():
        raise InputError(field, str(path), "a file path", "it is a directory")
    if path.exists():
        if not os.access(path, os.W_OK):
            raise InputError(field, str(path), "a file you may write", "permission denied")
        return path
    parent = path.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(field, str(path), "a file in a directory you may write",
                         f"{parent} cannot take new files")
    return path


def write_table(df: Any, path: str | Path, field: str = "path") -> Path:
    """Write a DataFrame made by :func:`to_dataframe` as Parquet or CSV (by suffix);
    an OS error (no space, a read-only file system) is an InputError naming ``field``."""
    path = Path(path)
    suffix = _format(path)
    try:
        return _write(df, path, suffix)
    except OSError as exc:
        raise InputError(field, str(path), "a file that can be written",
                         exc.strerror or str(exc)) from None


def _write(df: Any, path: Path, suffix: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".csv":
        df.to_csv(path, index=False, float_format="%.17g")
        return path
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError('Parquet files need pyarrow: pip install "ballistica[sweep]"') from exc
    table = pa.Table.from_pandas(df, preserve_index=False)
    info = json.dumps({"units": df.attrs.get("units", {}),
                       "metadata": df.attrs.get("metadata", {})}, default=str)
    table = table.replace_schema_metadata({**(table.schema.metadata or {}), _KEY: info.encode()})
    pq.write_table(table, path)
    return path


def read_table(path: str | Path):
    """Read a table written by :func:`write_table` (units and metadata back in attrs)."""
    pd = _pandas()
    path = Path(path)
    if _format(path) == ".csv":
        return pd.read_csv(path)
    import pyarrow.parquet as pq

    table = pq.read_table(path)
    df = table.to_pandas()
    raw = (table.schema.metadata or {}).get(_KEY)
    if raw:
        info = json.loads(raw)
        df.attrs["units"] = info.get("units", {})
        df.attrs["metadata"] = info.get("metadata", {})
    return df
