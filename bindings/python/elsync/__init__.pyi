"""Type stubs of `elsync` (the functions live in the native module elsync._elsync)."""

import os
from typing import Any, Literal

from . import model as model

GRAPH_DICT_SOURCE: str

class InputError(ValueError):
    """Bad input (a graph, gains, a scenario or model arguments); the CLI exits 2 for it."""

class InternalError(RuntimeError):
    """A numerical or internal failure on valid input; the CLI exits 1 for it."""

def gains(
    graph: dict[str, Any] | str | os.PathLike[str] | None = None,
    *,
    kappa: float | Literal["auto"] | None = None,
    kc1: float = 5.0,
    kc2: float = 6.0,
    kc3: float = 3.0,
    ko1: float = 3.0,
    ko2: float = 5.0,
    zbar0: float | None = None,
    p: Literal["lemma2", "optimal", "both"] = "both",
) -> dict[str, Any]:
    """The dict `elsync gains --json` prints for the same input (schema "elsync-gains/1").

    Raises InputError (a ValueError) with the CLI's message for a bad graph or bad gains,
    InternalError for a numerical failure.
    """

__all__ = ["GRAPH_DICT_SOURCE", "InputError", "InternalError", "gains", "model"]
