"""Type stubs of `elsync` (the functions live in the native module elsync._elsync)."""

import os
from typing import Any, Literal, NotRequired, TypedDict

import numpy as np
from numpy.typing import NDArray

from . import model as model

GRAPH_DICT_SOURCE: str
SCENARIO_DICT_SOURCE: str

class InputError(ValueError):
    """Bad input (a graph, gains, a scenario or model arguments); the CLI exits 2 for it."""

class InternalError(RuntimeError):
    """A numerical or internal failure on valid input; the CLI exits 1 for it."""

def gains(
    graph: dict[str, Any] | str | os.PathLike[str] | None = None,
    *,
    kappa: float | Literal["auto"] | None = None,
    kc1: float | None = None,
    kc2: float | None = None,
    kc3: float | None = None,
    ko1: float | None = None,
    ko2: float | None = None,
    zbar0: float | None = None,
    p: Literal["lemma2", "corrected", "optimal", "both", "all"] = "both",
    gap: float | None = None,
    max_seconds: float | None = None,
) -> dict[str, Any]:
    """The dict `elsync gains --json` prints for the same input (schema "elsync-gains/2").

    gap, max_seconds: the optimal P's relative gap tolerance and wall-time budget (the CLI's
    `--gap`, `--max-seconds`; None: its defaults); its value, certified upper bound and gap
    are in the optimal P's entry of `result["p"]`, under `["sdp"]["solve"]`.

    A gain left at None is the paper's Sec. V value (k_c1 = 5, k_c2 = 6, k_c3 = 3, k_o1 = 3,
    k_o2 = 5, the Rust `Gains::default()`).

    Raises InputError (a ValueError) with the CLI's message for a bad graph or bad gains,
    InternalError for a numerical failure.
    """

class LeaderSeries(TypedDict):
    q: NDArray[np.float64]  # (T, 2)
    qd: NDArray[np.float64]  # (T, 2)
    x: NDArray[np.float64]  # (T, 2)
    z: NDArray[np.float64]  # (T, 2)

class Simulation(TypedDict):
    summary: dict[str, Any]
    ids: list[str]
    t: NDArray[np.float64]  # (T,)
    leader: LeaderSeries
    q: NDArray[np.float64]  # (T, N, 2)
    qd: NDArray[np.float64]  # (T, N, 2)
    x: NDArray[np.float64]  # (T, N, 2)
    z: NDArray[np.float64]  # (T, N, 2)
    xhat: NDArray[np.float64]  # (T, N, 2)
    zhat: NDArray[np.float64]  # (T, N, 2)
    tau: NDArray[np.float64]  # (T, N, 2)
    w: NotRequired[NDArray[np.float64]]  # (T, N, 2), the repaired design only
    errors: dict[str, NDArray[np.float64]]  # name -> (T, N)
    units: dict[str, Any]  # array name -> unit per component; "errors" -> {name: unit}
    csv: str

def simulate(scenario: dict[str, Any] | str | os.PathLike[str] | None = None) -> Simulation:
    """Runs `elsync simulate` on the scenario (None: the paper's Section V example).

    Returns the summary (the dict `elsync simulate --json` prints) and every recorded
    quantity as arrays: t (T,), leader q/qd/x/z (T, 2), q, qd, x, z, xhat, zhat, tau
    (T, N, 2) in the order of ids (and w, the correction, with the repaired design),
    errors {position, velocity, x, z, x_observer, z_observer: (T, N)}, their units, and the
    csv text (timeseries.csv). Raises InputError (a ValueError) with the CLI's message for a
    bad scenario, InternalError if the run diverges.
    """

def sweep(spec: dict[str, Any] | str | os.PathLike[str]) -> Any:
    """Runs the sweep spec (schemas/sweep.schema.json) locally, every cell checked first.

    Returns a pandas.DataFrame, one row per cell: cell, status, error, param.<path>, and
    the summary of `elsync simulate --json` flattened (agents.<id>.errors.<name>.tail_max,
    theorem.assessment.kc2_margin, stats.steps, ...). Raises InputError naming the cell and
    field for a bad cell, a NaN's field in a dict, a spec file that is not a regular file of
    at most 64 MiB, or a table over the memory limit (docs/sweep.md).
    """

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
