"""elsync: distributed output-feedback tracking control of networked two-link manipulators.

Python bindings of the Rust toolkit (the same code as the `elsync` CLI):

- `gains(graph, ...)`: the gain report of `elsync gains --json`, as a dict;
- `simulate(scenario)`: the run of `elsync simulate`: its summary and numpy time series;
- `sweep(spec)`: a design sweep (schemas/sweep.schema.json) run locally in parallel, the
  table of `elsync sweep` as a pandas DataFrame (pandas: `pip install elsync[dask]`);
  `elsync.dask.sweep(spec, client, chunk=...)` runs it on a Dask cluster;
- `model`: every generated model function (M, G, C q̇, T, A, D, δ, f, q̈, ...), vectorised
  over numpy arrays of points;
- `InputError` (a `ValueError`) for bad input, with the CLI's message; `InternalError` (a
  `RuntimeError`) for a numerical failure on valid input.
"""

import os
from typing import Any

from . import _elsync, model
from ._elsync import (
    GRAPH_DICT_SOURCE,
    SCENARIO_DICT_SOURCE,
    InputError,
    InternalError,
    gains,
    simulate,
)
from ._frame import frame, spec_text


def sweep(spec: dict[str, Any] | str | os.PathLike[str]) -> Any:
    """Runs the sweep spec (a dict or a path) on this machine: every cell checked first
    (InputError naming the cell and field, nothing runs), then all cells in parallel
    (rayon, GIL released). Returns the table of `elsync sweep` as a pandas DataFrame,
    one row per cell in index order."""
    text, source = spec_text(spec)
    return frame([_elsync.sweep_table(text, source)])


__all__ = [
    "GRAPH_DICT_SOURCE",
    "SCENARIO_DICT_SOURCE",
    "InputError",
    "InternalError",
    "gains",
    "model",
    "simulate",
    "sweep",
]
