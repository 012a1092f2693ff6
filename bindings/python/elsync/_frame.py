"""The pandas DataFrame of a sweep's tables (one per chunk of cells), shared by
`elsync.sweep` and `elsync.dask.sweep` so that both build it the same way."""

import os
from typing import TYPE_CHECKING, Any

from . import _elsync

if TYPE_CHECKING:
    import pandas


def spec_text(spec: dict[str, Any] | str | os.PathLike[str]) -> tuple[str, str]:
    """The spec's JSON text and the name that messages give it: a path is read here (so
    every worker parses the same text), a dict is serialised once. InputError for a file
    that is not a regular file of at most 64 MiB, or a NaN in the dict (its field named)."""
    return _elsync.sweep_spec_text(spec)


# The pandas dtype of each column type the spec fixes (as the npz's): float64 with NaN for a
# missing number, the nullable boolean for verdicts, int64, and object for text.
DTYPES = {"float": "float64", "int": "int64", "bool": "boolean", "text": "object"}


def frame(tables: list[dict[str, Any]]) -> "pandas.DataFrame":
    """One DataFrame of consecutive chunks' tables: the union of their columns in the order
    they first appear (the order of the table of all cells at once), a column a chunk does
    not have is missing there; each column's dtype is its type's (``DTYPES``), whatever the
    results, so an all-missing number column is float64 of NaN and a verdict column is
    pandas' nullable ``boolean``."""
    import pandas as pd

    columns: dict[str, str] = {}
    for t in tables:
        for c, kind in zip(t["columns"], t["types"], strict=True):
            columns.setdefault(c, DTYPES[kind])
    data = {
        c: pd.array([v for t in tables for v in t["data"].get(c, [None] * t["cells"])], dtype=dtype)
        for c, dtype in columns.items()
    }
    return pd.DataFrame(data, columns=list(columns))
