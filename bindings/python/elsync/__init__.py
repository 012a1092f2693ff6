"""elsync: distributed output-feedback tracking control of networked two-link manipulators.

Python bindings of the Rust toolkit (the same code as the `elsync` CLI):

- `Scenario` (a scenario checked and prepared once; `vary`, `run`) and `Simulation` (its
  run: numpy arrays, `to_pandas`, `to_xarray`, `plot`, a verdict table in a notebook);
  `simulate(scenario)` is ``Scenario(scenario).run()``;
- `gains(graph, ...)`: the gains Theorem 1 guarantees for a graph, a `Gains` (numpy
  matrices, each P's bound and certificate, ``to_dict()`` for ``elsync gains --json``);
- `sweep(spec)`: a design sweep run locally in parallel, a pandas DataFrame;
  `elsync.dask.sweep(spec, client, chunk=...)` runs it on a Dask cluster;
- `model`: every generated model function (M, G, C q̇, T, A, D, δ, f, q̈, ...), vectorised
  over numpy arrays of points;
- `InputError` (a `ValueError`) for bad input, with the CLI's message; `InternalError` (a
  `RuntimeError`) for a numerical failure on valid input.

Optional extras: ``elsync[plot]`` (matplotlib, pandas, xarray) and ``elsync[dask]``.
"""

import os
from typing import TYPE_CHECKING, Any, Literal

from . import _elsync, model
from ._elsync import GRAPH_DICT_SOURCE, SCENARIO_DICT_SOURCE, InputError, InternalError
from ._frame import frame, spec_text
from ._gains import Certificate, Gains, PAssessment
from ._scenario import Scenario, Source
from ._simulation import Leader, Simulation

if TYPE_CHECKING:
    import pandas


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
) -> Gains:
    """The gains Theorem 1 guarantees for a communication graph (eq. (eq_r2_them)).

    Parameters
    ----------
    graph : dict, str, os.PathLike, networkx graph or None, optional
        None (the paper's Fig. 1), a path to a JSON graph file, a dict in our format
        (``{"leader": 0, "followers": [...], "edges": [{"from", "to", "weight"}]}``) or
        networkx's node-link format (``networkx.node_link_data(G, edges="edges")``), or a
        ``networkx.DiGraph`` itself, read as its node-link data: the leader is its graph
        attribute ``leader`` (``nx.DiGraph(leader=0)``), else node 0, and an edge's
        ``weight`` attribute its weight (default 1); a ``networkx.Graph`` is undirected.
        A networkx graph is accepted wherever a graph goes (a scenario's ``graph``, a
        sweep family's ``of``).
    kappa : float or "auto", optional
        κ > 1 of (cd-02); None or "auto": the κ minimising the k_c2 bound.
    kc1, kc2, kc3, ko1, ko2 : float, optional
        The gains; None: the paper's Sec. V values (5, 6, 3, 3, 5).
    zbar0 : float, optional
        z̄₀ = sup ‖ż₀(t)‖ of Assumption 1, if known (else the paper leader's).
    p : {"lemma2", "corrected", "optimal", "both", "all"}, optional
        Which diagonal P to assess (``--p``); "both" is Lemma 2's and the optimal one.
    gap, max_seconds : float, optional
        The optimal P's relative gap tolerance and time budget (``--gap``,
        ``--max-seconds``); None: the CLI's defaults.

    Returns
    -------
    Gains
        The report: matrices as arrays, each P's bound and certificate.

    Raises
    ------
    InputError
        A bad graph (unreachable followers, a malformed file or dict) or bad gains, with
        the CLI's message.
    InternalError
        A numerical failure.

    Examples
    --------
    >>> import elsync
    >>> g = elsync.gains({"leader": 0, "followers": [1, 2], "edges": [
    ...     {"from": 0, "to": 1}, {"from": 1, "to": 2}, {"from": 2, "to": 1}]}, p="lemma2")
    >>> g.followers, g.h.tolist()
    (['1', '2'], [2.0, 3.0])
    """
    options = dict(kc1=kc1, kc2=kc2, kc3=kc3, ko1=ko1, ko2=ko2, zbar0=zbar0)
    report = _elsync.gains(graph, kappa=kappa, p=p, gap=gap, max_seconds=max_seconds, **options)
    return Gains(report)


def simulate(scenario: Source = None) -> Simulation:
    """Runs a scenario once: ``Scenario(scenario).run()``.

    Parameters
    ----------
    scenario : dict, str, os.PathLike or None, optional
        As `Scenario`'s source (None: the paper's Section V example).

    Returns
    -------
    Simulation

    Raises
    ------
    InputError
        A bad scenario, naming the field (or file, line and column).
    InternalError
        The run diverged or its integrator failed.
    KeyboardInterrupt
        Ctrl-C: the run stops at its next step.

    Examples
    --------
    >>> import elsync
    >>> elsync.simulate({"horizon": 1.0}).t[-1]
    np.float64(1.0)
    """
    return Scenario(scenario).run()


def sweep(spec: dict[str, Any] | str | os.PathLike[str]) -> "pandas.DataFrame":
    """Runs a design sweep on this machine, all cells in parallel (rayon, GIL released).

    Parameters
    ----------
    spec : dict, str or os.PathLike
        A sweep spec (``schemas/sweep.schema.json``, ``docs/sweep.md``) or the path of one.

    Returns
    -------
    pandas.DataFrame
        The table of ``elsync sweep``, one row per cell in index order: ``cell, status,
        error, param.<path>``, and the run's summary flattened
        (``agents.<id>.errors.<name>.tail_max``, ``theorem.assessment.kc2_margin``, ...).

    Raises
    ------
    InputError
        A bad cell (named with its parameters and field; nothing runs), a NaN in a dict
        (its field path), a spec file that is not a regular file of at most 64 MiB, or a
        table over the memory limit.
    KeyboardInterrupt
        Ctrl-C: the sweep stops between cells.

    Examples
    --------
    >>> import elsync
    >>> spec = {"base": {"horizon": 0.5}, "axes": [{"path": "gains.kc2", "values": [6, 40]}]}
    >>> elsync.sweep(spec)["param.gains.kc2"].tolist()
    [6, 40]
    """
    text, source = spec_text(spec)
    return frame([_elsync.sweep_table(text, source)])


__all__ = [
    "GRAPH_DICT_SOURCE",
    "SCENARIO_DICT_SOURCE",
    "Certificate",
    "Gains",
    "InputError",
    "InternalError",
    "Leader",
    "PAssessment",
    "Scenario",
    "Simulation",
    "gains",
    "model",
    "simulate",
    "sweep",
]
