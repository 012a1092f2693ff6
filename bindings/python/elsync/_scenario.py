"""`elsync.Scenario`: a scenario checked and prepared once, varied and run as often as needed."""

import os
from html import escape
from typing import Any

from . import _elsync
from ._simulation import Simulation

#: What a scenario can be made from.
Source = dict[str, Any] | str | os.PathLike[str] | None


class Scenario:
    """A closed-loop scenario of networked two-link arms, checked and prepared once.

    The graph is parsed, every field checked and the graph's analysis (Theorem 1's P)
    computed when the scenario is made; `vary` re-checks the fields it changes and reuses
    the graph's analysis while the graph and the arms are unchanged; `run` simulates it.

    Parameters
    ----------
    source : dict, str, os.PathLike or None, optional
        A dict of the scenario file's structure (``schemas/scenario.schema.json``; every
        field has the paper's default, so ``{}`` is the paper's example), a path to a
        scenario JSON file, or None (the default): the paper's Section V example.

    Attributes
    ----------
    ids : list of str
        The follower ids in graph order (the order of every follower axis of a run).
    horizon : float
        The simulated time span (s).
    gains : dict of str to float
        The observer and controller gains ``ko1, ko2, kc1, kc2, kc3, kappa``.
    design : dict
        The control law: ``{"kind": "paper"}``, the repaired or the heterogeneous design.
    graph : dict
        The communication graph, in the format of ``elsync gains``.

    Raises
    ------
    InputError
        A bad scenario (a ValueError): the message names the file, line and column, or the
        field by its full path (``scenario field `horizon`: must be finite and > 0, got -1``,
        ``scenario field `gains.kc2`: invalid type: string "x", expected f64``).

    Notes
    -----
    A Scenario pickles as its fields (`to_dict`): unpickling checks and prepares it again.

    See Also
    --------
    Simulation : what `run` returns.
    gains : the gains Theorem 1 guarantees for a graph.

    Examples
    --------
    >>> import elsync
    >>> s = elsync.Scenario({"horizon": 2.0})
    >>> s.ids
    ['1', '2', '3', '4']
    >>> s.vary(gains={"kc2": 40}).gains["kc2"]
    40.0
    >>> s.gains["kc2"]
    6.0
    """

    def __init__(self, source: Source = None) -> None:
        self._prepared = _elsync.Prepared(source)
        self._fields: dict[str, Any] = self._prepared.scenario

    @classmethod
    def _of(cls, prepared: _elsync.Prepared) -> "Scenario":
        made = cls.__new__(cls)
        made._prepared = prepared
        made._fields = prepared.scenario
        return made

    @property
    def ids(self) -> list[str]:
        return self._prepared.ids

    @property
    def horizon(self) -> float:
        return self._fields["horizon"]

    @property
    def gains(self) -> dict[str, float]:
        return dict(self._fields["gains"])

    @property
    def design(self) -> dict[str, Any]:
        return dict(self._fields.get("design", {"kind": "paper"}))

    @property
    def graph(self) -> dict[str, Any]:
        return self._fields["graph"]

    def to_dict(self) -> dict[str, Any]:
        """The scenario as the dict of a scenario file, every field filled in.

        Returns
        -------
        dict
            ``Scenario(s.to_dict())`` is the same scenario.
        """
        return self._prepared.scenario

    def vary(self, **changes: Any) -> "Scenario":
        """This scenario with some fields changed; this one is left as it is.

        Parameters
        ----------
        **changes
            Top-level scenario fields (``horizon``, ``gains``, ``design``, ``initial``,
            ``mode``, ``graph``, ``robots``, ...). A dict whose keys the field already has
            (and that names no other ``kind``) changes those keys, recursively:
            ``gains={"kc2": 40}`` keeps the other gains, ``initial={"seed": 7}`` the scale.
            Any other dict replaces the field (``design={"kind": "repaired", ...}``,
            ``robot={"urdf": "arm.urdf"}``, a networkx graph, ``mode={"kind": "continuous",
            "integrator": {"rtol": 1e-6, "atol": 1e-8}}`` replaces RK4's ``dt``), as does
            any other value.

        Returns
        -------
        Scenario
            The changed scenario, checked; it shares the parsed graph and its analysis with
            this one unless ``graph``, ``robot``, ``robots``, ``controller_robots`` or
            ``leader.robot`` changed.

        Raises
        ------
        InputError
            A changed field is invalid (named in the message), or a value that JSON cannot
            hold (a NaN, named by its field path).

        Examples
        --------
        >>> import elsync
        >>> s = elsync.Scenario({"horizon": 2.0})
        >>> s.vary(horizon=5.0, initial={"seed": 7}).horizon
        5.0
        >>> s.vary(gains={"kc1": 0})
        Traceback (most recent call last):
        ...
        elsync.InputError: scenario field `gains.kc1`: k_c1 must be positive and finite, got 0
        """
        return Scenario._of(self._prepared.vary(changes))

    def run(self) -> Simulation:
        """Simulates the closed loop from the true plant states, as ``elsync simulate``.

        Returns
        -------
        Simulation
            The recorded time series (every ``output.csv_interval`` seconds) and the summary.

        Raises
        ------
        InternalError
            The run diverged or its integrator failed (a RuntimeError).
        KeyboardInterrupt
            Ctrl-C: the run stops at its next step.

        Examples
        --------
        >>> import elsync
        >>> r = elsync.Scenario({"horizon": 1.0}).run()
        >>> r.q.shape  # (time, follower, joint)
        (101, 4, 2)
        """
        return Simulation(self._prepared.run(), self.to_dict())

    def __reduce__(self) -> tuple[type["Scenario"], tuple[dict[str, Any]]]:
        # Pickled as its fields (the dict of a scenario file): unpickling checks and
        # prepares it again, so a pickle never holds an unchecked scenario.
        return (Scenario, (self.to_dict(),))

    def _description(self) -> str:
        mode = self._fields["mode"]
        method = mode.get("integrator", {}).get("kind", "") if mode["kind"] == "continuous" else ""
        return (
            f"{len(self.ids)} followers, {self.design['kind']} design, "
            f"horizon {self.horizon:g} s, {mode['kind']} {method}".rstrip()
        )

    def _repr_html_(self) -> str:
        rows = [
            ("followers", ", ".join(self.ids)),
            ("leader", str(self.graph["leader"])),
            ("edges", str(len(self.graph["edges"]))),
            ("design", self.design["kind"]),
            ("gains", ", ".join(f"{k} = {v:g}" for k, v in self.gains.items())),
            ("horizon", f"{self.horizon:g} s"),
            ("mode", self._description().rsplit(", ", 1)[-1]),
            ("network", "yes" if "network" in self._fields else "none"),
        ]
        body = "".join(f"<tr><th>{escape(k)}</th><td>{escape(v)}</td></tr>" for k, v in rows)
        return f"<p>Scenario</p><table>{body}</table>"

    def __repr__(self) -> str:
        return f"Scenario({self._description()})"
