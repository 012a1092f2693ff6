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


def frame(tables: list[dict[str, Any]]) -> "pandas.DataFrame":
    """One DataFrame of consecutive chunks' tables: the union of their columns in the order
    they first appear (the order of the table of all cells at once), a column a chunk does
    not have is None there."""
    import pandas as pd

    columns: list[str] = []
    seen: set[str] = set()
    for t in tables:
        for c in t["columns"]:
            if c not in seen:
                seen.add(c)
                columns.append(c)
    data = {c: [v for t in tables for v in t["data"].get(c, [None] * t["cells"])] for c in columns}
    return pd.DataFrame(data, columns=columns)
