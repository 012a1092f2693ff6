"""elsync: distributed output-feedback tracking control of networked two-link manipulators.

Python bindings of the Rust toolkit (the same code as the `elsync` CLI):

- `gains(graph, ...)`: the gain report of `elsync gains --json`, as a dict;
- `simulate(scenario)`: the run of `elsync simulate`: its summary and numpy time series;
- `model`: every generated model function (M, G, C q̇, T, A, D, δ, f, q̈, ...), vectorised
  over numpy arrays of points;
- `InputError` (a `ValueError`) for bad input, with the CLI's message; `InternalError` (a
  `RuntimeError`) for a numerical failure on valid input.
"""

from . import model
from ._elsync import (
    GRAPH_DICT_SOURCE,
    SCENARIO_DICT_SOURCE,
    InputError,
    InternalError,
    gains,
    simulate,
)

__all__ = [
    "GRAPH_DICT_SOURCE",
    "SCENARIO_DICT_SOURCE",
    "InputError",
    "InternalError",
    "gains",
    "model",
    "simulate",
]
