"""`elsync.Simulation`: one run of a scenario, as arrays, tables and plots."""

from html import escape
from typing import TYPE_CHECKING, Any, Literal, NamedTuple

import numpy as np
from numpy.typing import NDArray

from . import _elsync

if TYPE_CHECKING:
    import matplotlib.figure
    import pandas
    import xarray

Array = NDArray[np.float64]

#: The joints, the labels of a run's last axis.
JOINTS = (1, 2)


class Leader(NamedTuple):
    """The leader's trajectory at the recorded instants, each of shape (T, 2)."""

    q: Array  #: q₀ (rad)
    qd: Array  #: q̇₀ (rad/s)
    x: Array  #: x₀ (errata's x-maps at q₀)
    z: Array  #: z₀ = T(q₀) q̇₀


def _optional(name: str, feature: str, extra: str) -> Any:
    """The module `name`, which `feature` needs (``pip install elsync[extra]``)."""
    import importlib

    try:
        return importlib.import_module(name)
    except ImportError as e:
        raise ImportError(f"{feature} needs {name}: pip install elsync[{extra}]") from e


class Simulation:
    """One run of a `Scenario`: its time series as numpy arrays and its summary.

    Arrays hold the recorded instants (every ``output.csv_interval`` seconds): T instants,
    N followers in the order of `ids`, the last axis the two joints (or the two components
    of x, z).

    Attributes
    ----------
    ids : list of str
        The follower ids (the follower axis).
    t : ndarray, shape (T,)
        Time (s).
    leader : Leader
        The leader's ``q, qd, x, z``, each of shape (T, 2).
    q, qd : ndarray, shape (T, N, 2)
        Joint angles (rad) and velocities (rad/s), from the true plant states.
    x, z : ndarray, shape (T, N, 2)
        The paper's coordinates x (errata's path-integral x-maps) and z = T(q) q̇.
    xhat, zhat : ndarray, shape (T, N, 2)
        The observers' estimates of x and z.
    tau : ndarray, shape (T, N, 2)
        Joint torques (N·m).
    w : ndarray, shape (T, N, 2), or None
        The repaired design's correction of x (rp-01); None in the paper's design.
    sigma, q0hat : ndarray, shape (T, N, 2), or None
        The heterogeneous design's integral state (rp-10, rad) and each follower's estimate
        of the leader's angles (hd-02, rad); None in the other designs.
    errors : dict of str to ndarray, shape (T, N)
        Error norms: ``position`` ‖q − q₀‖, ``velocity``, ``x`` ‖x − w − x₀‖, ``z``,
        ``x_observer`` ‖x̂ − x‖, ``z_observer`` ‖ẑ − z‖.
    units : dict of str to str or list of str
        The unit of every array (``units["q"] == ["rad", "rad"]``, ``units["error_x"]``).
    summary : dict
        The summary ``elsync simulate --json`` prints (per follower: final value, peak,
        tail maximum and convergence of every error; the theorem's check; step counts).
    scenario : dict
        The scenario that ran, every field filled in.

    See Also
    --------
    Scenario.run : what makes one.

    Examples
    --------
    >>> import elsync
    >>> r = elsync.Scenario({"horizon": 1.0}).run()
    >>> r.errors["position"].shape
    (101, 4)
    >>> list(r.to_pandas().columns[:4])
    ['time', 'follower', 'joint', 'q']
    """

    def __init__(self, run: _elsync.Run, scenario: dict[str, Any]) -> None:
        self._run = run
        arrays = run.arrays()
        self.scenario = scenario
        self.summary: dict[str, Any] = run.summary
        self.ids: list[str] = arrays["ids"]
        self.t: Array = arrays["t"]
        self.leader = Leader(**arrays["leader"])
        self._vectors: dict[str, Array] = arrays["followers"]
        self.q, self.qd = self._vectors["q"], self._vectors["qd"]
        self.x, self.z = self._vectors["x"], self._vectors["z"]
        self.xhat, self.zhat = self._vectors["xhat"], self._vectors["zhat"]
        self.tau = self._vectors["tau"]
        self.w: Array | None = self._vectors.get("w")
        self.sigma: Array | None = self._vectors.get("sigma")
        self.q0hat: Array | None = self._vectors.get("q0hat")
        self.errors: dict[str, Array] = arrays["errors"]
        self.units: dict[str, Any] = arrays["units"]

    def to_csv(self) -> str:
        """The text of ``elsync simulate``'s ``timeseries.csv`` for this run.

        Returns
        -------
        str
            A header line, then one line per recorded instant.
        """
        return self._run.to_csv()

    def to_pandas(self, what: Literal["joints", "errors"] = "joints") -> "pandas.DataFrame":
        """The run as a tidy table (``pip install elsync[plot]`` for pandas).

        Parameters
        ----------
        what : {"joints", "errors"}, optional
            ``"joints"`` (the default): one row per (time, follower, joint) with columns
            ``time, follower, joint``, every vector quantity (``q, qd, x, z, xhat, zhat,
            tau``, and ``w``, ``sigma``, ``q0hat`` where the design has them) and the
            leader's at that time and joint (``leader_q, ...``). ``"errors"``: one row per
            (time, follower) with one column per error norm.

        Returns
        -------
        pandas.DataFrame

        Raises
        ------
        InputError
            `what` is neither "joints" nor "errors".
        ImportError
            pandas is not installed.

        Examples
        --------
        >>> import elsync
        >>> r = elsync.Scenario({"horizon": 1.0}).run()
        >>> r.to_pandas().shape
        (808, 14)
        >>> r.to_pandas("errors").columns[2]
        'position'
        """
        pd = _optional("pandas", "to_pandas", "plot")
        n = len(self.ids)
        if what == "joints":
            names = ["time", "follower", "joint"]
            index = pd.MultiIndex.from_product([self.t, self.ids, JOINTS], names=names)
            data = {name: a.reshape(-1) for name, a in self._vectors.items()}
            for name, a in self.leader._asdict().items():
                data[f"leader_{name}"] = np.repeat(a[:, None, :], n, axis=1).reshape(-1)
        elif what == "errors":
            index = pd.MultiIndex.from_product([self.t, self.ids], names=["time", "follower"])
            data = {name: a.reshape(-1) for name, a in self.errors.items()}
        else:
            raise _elsync.InputError(f'what must be "joints" or "errors", got {what!r}')
        return pd.DataFrame(data, index=index).reset_index()

    def to_xarray(self) -> "xarray.Dataset":
        """The run as an xarray Dataset with dimensions time, follower and joint.

        Returns
        -------
        xarray.Dataset
            Every vector quantity over (time, follower, joint), ``error_<name>`` over
            (time, follower), ``leader_<name>`` over (time, joint); each variable's unit
            in its ``attrs["units"]``.

        Raises
        ------
        ImportError
            xarray is not installed.
        """
        xr = _optional("xarray", "to_xarray", "plot")
        joint, errors = ("time", "follower", "joint"), ("time", "follower")
        variables = {
            name: (joint, a, {"units": ", ".join(self.units[name])})
            for name, a in self._vectors.items()
        }
        for name, a in self.errors.items():
            variables[f"error_{name}"] = (errors, a, {"units": self.units[f"error_{name}"]})
        for name, a in self.leader._asdict().items():
            variables[f"leader_{name}"] = (("time", "joint"), a)
        coords = {"time": ("time", self.t, {"units": "s"}), "follower": self.ids}
        return xr.Dataset(variables, coords={**coords, "joint": list(JOINTS)})

    def plot(self, *, log: bool = True) -> "matplotlib.figure.Figure":
        """Plots the error norms and the torques of every follower against time.

        Parameters
        ----------
        log : bool, optional
            Error norms on a logarithmic axis (the default) or a linear one.

        Returns
        -------
        matplotlib.figure.Figure
            Six panels: position, x and z errors, the two observer errors, and the torques
            (τ₁ solid, τ₂ dashed); one colour per follower.

        Raises
        ------
        ImportError
            matplotlib is not installed (``pip install elsync[plot]``).
        """
        plt = _optional("matplotlib.pyplot", "plot", "plot")
        fig, axes = plt.subplots(2, 3, figsize=(12, 6), sharex=True, layout="constrained")
        names = ["position", "x", "z", "x_observer", "z_observer"]
        colours = [f"C{i}" for i in range(len(self.ids))]
        for ax, name in zip(axes.flat, names, strict=False):
            for i, follower in enumerate(self.ids):
                ax.plot(self.t, self.errors[name][:, i], colours[i], label=follower)
            ax.set_yscale("log" if log else "linear")
            ax.set_title(f"{name} error ({self.units[f'error_{name}']})")
        torque = axes.flat[5]
        for i in range(len(self.ids)):
            torque.plot(self.t, self.tau[:, i, 0], colours[i])
            torque.plot(self.t, self.tau[:, i, 1], colours[i], linestyle="--")
        torque.set_title("torques τ₁, τ₂ (N·m)")
        axes.flat[0].legend(title="follower")
        for ax in axes[1]:
            ax.set_xlabel("t (s)")
        return fig

    def _verdicts(self) -> list[tuple[str, dict[str, Any]]]:
        return [(a["id"], a["errors"]) for a in self.summary["agents"]]

    def _header(self) -> str:
        s = self.summary
        theorem = s["theorem"]["assessment"]["satisfied"]
        return (
            f"{self.summary['design']['kind']} design, {len(self.ids)} followers, "
            f"horizon {s['horizon']:g} s, {s['stats']['steps']} steps; Theorem 1's conditions "
            f"{'hold' if theorem else 'do not hold'}"
        )

    def _repr_html_(self) -> str:
        names = list(self.errors)
        head = "".join(f"<th>{escape(n)}</th>" for n in names)
        rows = []
        for follower, errors in self._verdicts():
            cells = "".join(
                f"<td>{'✓' if errors[n]['converged'] else '✗'} {errors[n]['tail_max']:.3g}</td>"
                for n in names
            )
            rows.append(f"<tr><th>{escape(follower)}</th>{cells}</tr>")
        return (
            f"<p>Simulation: {escape(self._header())}. Each error's maximum over the last "
            f"tenth of the horizon; ✓ below {self.summary['converged_threshold']:g}.</p>"
            f"<table><tr><th>follower</th>{head}</tr>{''.join(rows)}</table>"
        )

    def __repr__(self) -> str:
        converged = {
            f: [n for n, e in errors.items() if e["converged"]] for f, errors in self._verdicts()
        }
        lines = [f"Simulation({self._header()})"]
        lines += [
            f"  follower {f}: converged {', '.join(c) or 'none'}" for f, c in converged.items()
        ]
        return "\n".join(lines)
